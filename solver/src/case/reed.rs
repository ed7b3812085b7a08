//! The reed valve's case keys (docs/model.md, the reed valve): `[reed]`
//! for the suction valve with `valve.kind = "reed"`, `[discharge_reed]`
//! for the discharge valve with `discharge_valve.kind = "reed"`; the
//! plate's keys refused beside a reed and the reed's beside a plate, so
//! that no key is silently unused.

use serde::{Deserialize, Serialize};

use super::file::Case;
use super::tables::ValveCase;
use crate::valve::reed::{Reed, ReedKeys};
use crate::valve::{Body, ReedBody, Side};
use crate::SolverError;

/// Where the stop bears: `"tip"` (`x_s = L`) or a position, m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum StopPosition {
    #[default]
    Tip,
    At(f64),
}

impl Serialize for StopPosition {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Tip => s.serialize_str("tip"),
            Self::At(v) => s.serialize_f64(*v),
        }
    }
}

impl<'de> Deserialize<'de> for StopPosition {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = StopPosition;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a position in m or \"tip\"")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<StopPosition, E> {
                Ok(StopPosition::At(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<StopPosition, E> {
                Ok(StopPosition::At(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<StopPosition, E> {
                Ok(StopPosition::At(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<StopPosition, E> {
                match v {
                    "tip" => Ok(StopPosition::Tip),
                    other => Err(E::custom(format!(
                        "expected a position in m or \"tip\", got {other:?}"
                    ))),
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// `[reed]` and `[discharge_reed]`: a cantilever strip clamped at `x = 0`,
/// the port's centre on its centre line at `port_position_m`; the port
/// and land, `C_d`, `C_F` and the restitution are the valve table's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReedCase {
    /// Free length L, m.
    pub length_m: f64,
    /// Width b, m.
    pub width_m: f64,
    /// Thickness t_r, m.
    pub thickness_m: f64,
    /// E, Pa.
    pub youngs_modulus_pa: f64,
    /// rho_r, kg/m^3.
    pub density_kg_m3: f64,
    /// x_p, m.
    pub port_position_m: f64,
    /// Euler-Bernoulli modes N (1 to 12).
    pub modes: usize,
    /// Structural damping ratio zeta_s of every mode.
    pub damping_ratio: f64,
    /// The stop's height above the seat plane, m (0: no stop).
    pub stop_height_m: f64,
    /// Where the stop bears: "tip" or x_s, m.
    pub stop_position_m: StopPosition,
    /// The stop's stiffness, N/m.
    pub stop_stiffness_n_m: f64,
    /// The gap under the reed on the 2-D film: "full" (h_0 + w(x)) or
    /// "linear" (w linearised about x_p; a validation option).
    pub gap: String,
}

impl Default for ReedCase {
    fn default() -> Self {
        let k = ReedKeys::representative();
        Self {
            length_m: k.length,
            width_m: k.width,
            thickness_m: k.thickness,
            youngs_modulus_pa: k.youngs_modulus,
            density_kg_m3: k.density,
            port_position_m: k.port_position,
            modes: k.modes,
            damping_ratio: k.damping_ratio,
            stop_height_m: k.stop_height,
            stop_position_m: StopPosition::Tip,
            stop_stiffness_n_m: k.stop_stiffness,
            gap: "full".into(),
        }
    }
}

impl ReedCase {
    /// The keys in SI, unchecked.
    pub fn keys(&self) -> ReedKeys {
        ReedKeys {
            length: self.length_m,
            width: self.width_m,
            thickness: self.thickness_m,
            youngs_modulus: self.youngs_modulus_pa,
            density: self.density_kg_m3,
            port_position: self.port_position_m,
            modes: self.modes,
            damping_ratio: self.damping_ratio,
            stop_height: self.stop_height_m,
            stop_position: match self.stop_position_m {
                StopPosition::Tip => None,
                StopPosition::At(x) => Some(x),
            },
            stop_stiffness: self.stop_stiffness_n_m,
        }
    }

    /// The first key that differs from the default, with its value.
    fn first_set(&self) -> Option<(&'static str, String)> {
        let d = Self::default();
        let t = |v: &toml::Value| v.to_string();
        let mine = toml::Table::try_from(self).ok()?;
        let theirs = toml::Table::try_from(&d).ok()?;
        KEYS.iter()
            .find(|k| mine.get(**k) != theirs.get(**k))
            .map(|k| (*k, mine.get(*k).map(t).unwrap_or_default()))
    }
}

/// The keys of a reed table, in the order they are checked.
const KEYS: [&str; 12] = [
    "length_m",
    "width_m",
    "thickness_m",
    "youngs_modulus_pa",
    "density_kg_m3",
    "port_position_m",
    "modes",
    "damping_ratio",
    "stop_height_m",
    "stop_position_m",
    "stop_stiffness_n_m",
    "gap",
];

/// The plate's keys of a valve table, with their values and defaults: a
/// reed does not use them.
fn plate_keys(v: &ValveCase) -> Vec<(&'static str, String, String)> {
    let d = ValveCase::default();
    let show = |x: f64| crate::decimal(x);
    let auto = |a: super::tables::Auto| match a {
        super::tables::Auto::Auto => "\"auto\"".to_string(),
        super::tables::Auto::Value(x) => show(x),
    };
    vec![
        ("mass_kg", show(v.mass_kg), show(d.mass_kg)),
        ("k1_n_m", show(v.k1_n_m), show(d.k1_n_m)),
        ("k2_n_m", show(v.k2_n_m), show(d.k2_n_m)),
        (
            "stop_height_m",
            show(v.stop_height_m),
            show(d.stop_height_m),
        ),
        ("preload_n", show(v.preload_n), show(d.preload_n)),
        (
            "inertia_kg_m2",
            auto(v.inertia_kg_m2),
            auto(d.inertia_kg_m2),
        ),
        (
            "tilt_stiffness_n_m_rad",
            auto(v.tilt_stiffness_n_m_rad),
            auto(d.tilt_stiffness_n_m_rad),
        ),
    ]
}

impl Case {
    /// Whether the suction valve is a reed (`valve.kind`).
    pub fn suction_is_reed(&self) -> Result<bool, SolverError> {
        match self.valve.kind.as_str() {
            "plate" => Ok(false),
            "reed" => Ok(true),
            other => Err(SolverError::Case(format!(
                "valve.kind must be \"plate\" or \"reed\", got {other:?}"
            ))),
        }
    }

    /// The suction valve's body: the plate, or the reed of `[reed]`,
    /// checked (its keys, the plate's keys left unset, the film it runs on).
    pub fn suction_body(&self) -> Result<Body, SolverError> {
        let reed = self.suction_is_reed()?;
        self.body_of(
            reed,
            Side::Suction,
            &self.reed,
            &plate_keys(&self.valve),
            self.valve.hardware(),
        )
    }

    /// The discharge valve's body (`discharge_valve.kind = "reed"`: the
    /// reed of `[discharge_reed]`).
    pub fn discharge_body(&self) -> Result<Body, SolverError> {
        let reed = self.discharge_valve.kind == "reed";
        let view = ValveCase::from(&self.discharge_valve);
        let mut plate = plate_keys(&view);
        // The discharge table has no tilt keys.
        plate.truncate(5);
        self.body_of(
            reed,
            Side::Discharge,
            &self.discharge_reed,
            &plate,
            view.hardware(),
        )
    }

    fn body_of(
        &self,
        reed: bool,
        side: Side,
        keys: &ReedCase,
        plate: &[(&'static str, String, String)],
        port: crate::valve::ValveData,
    ) -> Result<Body, SolverError> {
        let outer_radius = port.outer_radius();
        let (valve_table, reed_table, kind) = match side {
            Side::Suction => ("valve", "reed", "valve.kind = \"reed\""),
            Side::Discharge => (
                "discharge_valve",
                "discharge_reed",
                "discharge_valve.kind = \"reed\"",
            ),
        };
        if !reed {
            if let Some((k, v)) = keys.first_set() {
                return Err(SolverError::Case(format!(
                    "{reed_table}.{k} = {v} has no effect on a plate valve: set {kind} for a \
                     reed, or leave [{reed_table}] at its defaults"
                )));
            }
            return Ok(Body::Plate);
        }
        for (k, v, d) in plate {
            if v != d {
                return Err(SolverError::Case(format!(
                    "{valve_table}.{k} = {v} is the plate's and has no effect with {kind} (the \
                     reed's mass and stiffness come from [{reed_table}]): leave it at {d}"
                )));
            }
        }
        let fem2d = self.film.model == "fem2d";
        match (keys.gap.as_str(), fem2d) {
            ("linear", true) | ("full", false) => {}
            ("linear", false) => {
                return Err(SolverError::Case(format!(
                    "{reed_table}.gap = \"linear\" is the gap of the 2-D film under the reed \
                     (film.model = \"fem2d\"); the level films (film.model = {:?}) see the port's \
                     lift alone: leave {reed_table}.gap = \"full\"",
                    self.film.model
                )))
            }
            ("full", true) => {}
            (other, _) => {
                return Err(SolverError::Case(format!(
                    "{reed_table}.gap must be \"full\" or \"linear\", got {other:?}"
                )))
            }
        }
        let r = Reed::new(reed_table, &keys.keys(), outer_radius)?;
        let mut body = ReedBody::new(r);
        if fem2d {
            body.over_land(outer_radius, keys.gap == "full");
        }
        if fem2d && keys.gap == "full" {
            body.bend_over_port(port.port_radius);
        }
        Ok(Body::Reed(Box::new(body)))
    }
}
