//! Case files (TOML): every parameter of a coupled run, with the
//! representative case of docs/model.md, the representative case as the default. Unknown keys are
//! an error; values are checked with messages that name the key.

use std::collections::BTreeMap;
use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::error::check;
use crate::film::cavitation::CavitationModel;
use crate::film::qp::{QpMethod, QpSettings};
use crate::film2d::{Film2dParams, Film2dSettings};
use crate::stroke::cylinder::Compressor;
use crate::stroke::machine::Settings;
use crate::stroke::simulation::{check_run_settings, OutputMode, RunSettings, StrokeMethod};
use crate::stroke::valve::{RuptureCriterion, Side, Tilt, ValveData};
use crate::study::dist::Distribution;
use crate::study::montecarlo::MAX_SEED;
use crate::{ElementOrder, FilmParams, FilmSettings, Seat, SolverError};

/// `[compressor]`: geometry, speed and gas (SI).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CompressorCase {
    /// Bore D, m.
    pub bore_m: f64,
    /// Stroke S, m.
    pub stroke_m: f64,
    /// lambda = L/S.
    pub rod_ratio: f64,
    /// alpha = clearance volume / swept volume.
    pub clearance_ratio: f64,
    /// Crank speed, rpm.
    pub speed_rpm: f64,
    /// P_s, Pa.
    pub suction_pressure_pa: f64,
    /// P_d, Pa (> P_s).
    pub discharge_pressure_pa: f64,
    /// n.
    pub polytropic_exponent: f64,
    /// T_s, K.
    pub suction_temperature_k: f64,
    /// R_g, J/(kg K).
    pub gas_constant_j_kg_k: f64,
}

impl Default for CompressorCase {
    fn default() -> Self {
        Self {
            bore_m: 0.040,
            stroke_m: 0.032,
            rod_ratio: 2.0,
            clearance_ratio: 0.05,
            speed_rpm: 1750.0,
            suction_pressure_pa: 0.2e6,
            discharge_pressure_pa: 0.5e6,
            polytropic_exponent: 1.16,
            suction_temperature_k: 253.0,
            gas_constant_j_kg_k: 85.2,
        }
    }
}

/// A number, or `"auto"`: derived from other keys (the derivation is in
/// the key's documentation).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Auto {
    #[default]
    Auto,
    Value(f64),
}

impl Auto {
    /// The value, or `derived` for `"auto"`.
    pub fn or(self, derived: f64) -> f64 {
        match self {
            Self::Auto => derived,
            Self::Value(v) => v,
        }
    }
}

impl Serialize for Auto {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Auto => s.serialize_str("auto"),
            Self::Value(v) => s.serialize_f64(*v),
        }
    }
}

impl<'de> Deserialize<'de> for Auto {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = Auto;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number or \"auto\"")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Auto, E> {
                Ok(Auto::Value(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Auto, E> {
                Ok(Auto::Value(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Auto, E> {
                Ok(Auto::Value(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Auto, E> {
                match v {
                    "auto" => Ok(Auto::Auto),
                    other => Err(E::custom(format!(
                        "expected a number or \"auto\", got {other:?}"
                    ))),
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// `[valve]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ValveCase {
    /// R_i, m.
    pub port_radius_m: f64,
    /// X = R_o/R_i.
    pub land_ratio: f64,
    /// m, kg.
    pub mass_kg: f64,
    /// k_1 (up to the stop), N/m.
    pub k1_n_m: f64,
    /// k_2 (beyond the stop), N/m.
    pub k2_n_m: f64,
    /// h_s, m.
    pub stop_height_m: f64,
    /// F_0, N.
    pub preload_n: f64,
    /// C_d.
    pub discharge_coefficient: f64,
    /// C_F.
    pub force_coefficient: f64,
    /// e.
    pub restitution: f64,
    /// J, the moment of inertia about a diameter (film.model = "fem2d"),
    /// kg m^2; "auto": a thin disc, m R_o^2 / 4.
    pub inertia_kg_m2: Auto,
    /// k_t, the tilt stiffness (film.model = "fem2d"), N m/rad; "auto":
    /// springs spread evenly on a ring of radius R_o, k_1 R_o^2 / 2.
    pub tilt_stiffness_n_m_rad: Auto,
}

impl Default for ValveCase {
    fn default() -> Self {
        Self {
            port_radius_m: 7e-3,
            land_ratio: 1.2,
            mass_kg: 1.5e-3,
            k1_n_m: 5000.0,
            k2_n_m: 60000.0,
            stop_height_m: 1.5e-3,
            preload_n: 0.0,
            discharge_coefficient: 0.7,
            force_coefficient: 1.0,
            restitution: 0.3,
            inertia_kg_m2: Auto::Auto,
            tilt_stiffness_n_m_rad: Auto::Auto,
        }
    }
}

/// `[film]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FilmCase {
    /// h_0, m.
    pub initial_thickness_m: f64,
    /// Kinematic viscosity, cSt (0: no film, ruptured from TDC).
    pub viscosity_cst: f64,
    /// Oil density, kg/m^3 (mu = nu rho).
    pub oil_density_kg_m3: f64,
    /// sigma, N/m.
    pub surface_tension_n_m: f64,
    /// beta, degrees.
    pub contact_angle_deg: f64,
    /// Meniscus jump at the port edge too.
    pub inner_meniscus: bool,
    /// "fem" (the PDE), "closed-form" (docs/model.md, closed forms) or
    /// "fem2d" (the 2-D film under a tilting valve, flat seat).
    pub model: String,
    /// Elements of the FEM film.
    pub elements: usize,
    /// Radial and angular cells of the 2-D film (film.model = "fem2d").
    pub nr: usize,
    pub nphi: usize,
    /// a_0, the slope along x the valve rests at on its film (fem2d), rad;
    /// the rest pose must clear the seat, h_0 > R_o |a_0|.
    pub initial_tilt_rad: f64,
    /// Grading ratio G >= 1.
    pub grading: f64,
    /// "p1" or "p2".
    pub order: String,
    /// "flat", "cone:DEG" or "groove:R1:R2:DEPTH".
    pub seat: String,
    /// "none", "reynolds" or "jfo" (its film state advances with the accepted steps).
    pub cavitation: String,
    /// p_cav, Pa.
    pub cavitation_pressure_pa: f64,
    /// "clarabel" or "active-set".
    pub qp: String,
}

impl Default for FilmCase {
    fn default() -> Self {
        Self {
            initial_thickness_m: 25.4e-6,
            viscosity_cst: 400.0,
            oil_density_kg_m3: 950.0,
            surface_tension_n_m: 0.0,
            contact_angle_deg: 0.0,
            inner_meniscus: false,
            model: "fem".into(),
            elements: 200,
            nr: 16,
            nphi: 64,
            initial_tilt_rad: 0.0,
            grading: 1.0,
            order: "p1".into(),
            seat: "flat".into(),
            cavitation: "none".into(),
            cavitation_pressure_pa: 30e3,
            qp: "clarabel".into(),
        }
    }
}

/// `[rupture]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RuptureCase {
    /// "damping-ratio", "gap" or "never".
    pub criterion: String,
    /// zeta_r of the damping-ratio criterion.
    pub damping_ratio: f64,
    /// Gap of the gap criterion, m.
    pub gap_m: f64,
}

impl Default for RuptureCase {
    fn default() -> Self {
        Self {
            criterion: "damping-ratio".into(),
            damping_ratio: 5.0,
            gap_m: 100e-6,
        }
    }
}

/// `[run]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunCase {
    /// End of the run, crank degrees from TDC (<= 360).
    pub end_deg: f64,
    /// Crank angles of film pressure profiles, degrees.
    pub profile_angles_deg: Vec<f64>,
    /// Relative tolerance of the integrator's local error.
    pub rtol: f64,
    /// Event location tolerance, s.
    pub event_tolerance_s: f64,
    /// Largest step, crank degrees.
    pub max_step_deg: f64,
    /// Relative tolerance of the film phase when the film has a history
    /// (`film.cavitation = "jfo"`): its implicit-Euler film is first order
    /// in the step, so the valve cannot be more accurate than it.
    pub jfo_rtol: f64,
    /// Integrators: "radau5-dopri5" (Radau IIA(5) on the film, Dopri5 after
    /// rupture), "radau5" or "sdirk2" (the former order-2 method).
    pub method: String,
    /// Rows of timeseries.csv: "grid" (every output_step_deg and every
    /// event), "steps" (every accepted step and event) or "none".
    pub output: String,
    /// Crank-angle spacing of the grid output, degrees.
    pub output_step_deg: f64,
    /// Step attempts (accepted and rejected) before a run fails.
    pub max_steps: f64,
}

impl Default for RunCase {
    fn default() -> Self {
        Self {
            end_deg: 240.0,
            // During the dilation of the film, between lift-off (25.5 deg)
            // and rupture (51.9 deg) in the default case.
            profile_angles_deg: vec![30.0, 40.0, 45.0, 50.0],
            rtol: 1e-6,
            jfo_rtol: 1e-4,
            event_tolerance_s: 1e-10,
            max_step_deg: 5.0,
            method: "radau5-dopri5".into(),
            output: "grid".into(),
            output_step_deg: 0.05,
            max_steps: 1e6,
        }
    }
}

/// `[montecarlo]`: the study `stiction montecarlo` runs on this case
/// (its flags override these).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MonteCarloCase {
    /// Number of samples.
    pub samples: usize,
    /// Seed of the sample streams, in [0, 2^63).
    pub seed: u64,
    /// `"table.key" = "DIST"`, DIST as `uniform:LO:HI`, `normal:MEAN:SD`,
    /// `lognormal:MEDIAN:S` or `truncnormal:MEAN:SD:LO:HI`.
    pub dist: BTreeMap<String, String>,
}

impl Default for MonteCarloCase {
    fn default() -> Self {
        Self {
            samples: 1000,
            seed: 0,
            dist: BTreeMap::new(),
        }
    }
}

/// A whole case file.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Case {
    pub compressor: CompressorCase,
    pub valve: ValveCase,
    pub film: FilmCase,
    pub rupture: RuptureCase,
    pub run: RunCase,
    pub montecarlo: MonteCarloCase,
}

/// How the film force is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FilmForceKind {
    Fem,
    ClosedForm,
    Fem2d,
}

impl Case {
    /// Parses TOML; unknown keys and wrong types are errors naming the key.
    pub fn from_toml(text: &str) -> Result<Self, SolverError> {
        toml::from_str(text).map_err(|e| SolverError::Case(e.to_string()))
    }

    /// The case as TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Sets `table.key` to `value`, a TOML value; a bare word that is not
    /// valid TOML is taken as a string (`film.model=fem` and
    /// `film.model="fem"` agree).
    pub fn set(&mut self, assignment: &str) -> Result<(), SolverError> {
        crate::case::overrides::set(self, assignment)
    }

    /// Crank speed Omega, rad/s.
    pub fn omega(&self) -> f64 {
        2.0 * PI * self.compressor.speed_rpm / 60.0
    }

    /// The compressor data, checked.
    pub fn compressor(&self) -> Result<Compressor, SolverError> {
        let c = &self.compressor;
        check("compressor.speed_rpm", c.speed_rpm, "finite and > 0", |v| {
            v > 0.0
        })?;
        let out = Compressor {
            bore: c.bore_m,
            stroke: c.stroke_m,
            rod_ratio: c.rod_ratio,
            clearance_ratio: c.clearance_ratio,
            omega: self.omega(),
            p_suction: c.suction_pressure_pa,
            p_discharge: c.discharge_pressure_pa,
            exponent: c.polytropic_exponent,
            t_suction: c.suction_temperature_k,
            gas_constant: c.gas_constant_j_kg_k,
        };
        out.validate()?;
        Ok(out)
    }

    /// The valve data, checked.
    pub fn valve(&self) -> Result<ValveData, SolverError> {
        let v = &self.valve;
        let out = ValveData {
            port_radius: v.port_radius_m,
            land_ratio: v.land_ratio,
            mass: v.mass_kg,
            k1: v.k1_n_m,
            k2: v.k2_n_m,
            stop_height: v.stop_height_m,
            preload: v.preload_n,
            discharge_coefficient: v.discharge_coefficient,
            force_coefficient: v.force_coefficient,
            restitution: v.restitution,
        };
        out.validate(Side::Suction)?;
        Ok(out)
    }

    /// Dynamic viscosity mu = nu rho, Pa s.
    pub fn viscosity(&self) -> Result<f64, SolverError> {
        let f = &self.film;
        check(
            "film.viscosity_cst",
            f.viscosity_cst,
            "finite and >= 0",
            |v| v >= 0.0,
        )?;
        check(
            "film.oil_density_kg_m3",
            f.oil_density_kg_m3,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        Ok(f.viscosity_cst * 1e-6 * f.oil_density_kg_m3)
    }

    /// Film parameters and FEM settings, checked (viscosity must be > 0).
    pub fn film(&self) -> Result<(FilmParams, FilmSettings), SolverError> {
        let f = &self.film;
        let v = self.valve()?;
        check(
            "film.initial_thickness_m",
            f.initial_thickness_m,
            "finite and > 0",
            |x| x > 0.0,
        )?;
        let seat: Seat = f.seat.parse()?;
        let order: ElementOrder = f
            .order
            .parse()
            .map_err(|e: String| SolverError::Case(format!("film.order: {e}")))?;
        let params = FilmParams::new(v.port_radius, v.outer_radius(), self.viscosity()?)
            .seat(seat)
            .meniscus(f.surface_tension_n_m, f.contact_angle_deg)
            .inner_meniscus(f.inner_meniscus);
        params.validate()?;
        let settings = FilmSettings::default()
            .elements(f.elements)
            .grading(f.grading)
            .order(order);
        Ok((params, settings))
    }

    /// The 2-D film of `film.model = "fem2d"`: its parameters and mesh,
    /// checked (a flat seat; `reynolds` or no cavitation).
    pub fn film2d(&self) -> Result<(Film2dParams, Film2dSettings), SolverError> {
        let (p, _) = self.film()?;
        let f = &self.film;
        if !p.seat.is_flat() {
            return Err(SolverError::Case(format!(
                "film.model = \"fem2d\" needs a flat seat (film.seat = \"flat\"), got {}",
                p.seat
            )));
        }
        if f.cavitation == "jfo" {
            return Err(SolverError::Case(
                "film.model = \"fem2d\" takes film.cavitation = \"none\" or \"reynolds\", got \"jfo\""
                    .into(),
            ));
        }
        check("film.nr", f.nr as f64, "a whole number >= 2", |v| v >= 2.0)?;
        check("film.nphi", f.nphi as f64, "a whole number >= 8", |v| {
            v >= 8.0
        })?;
        let params = Film2dParams {
            r_inner: p.r_inner,
            r_outer: p.r_outer,
            viscosity: p.viscosity,
            surface_tension: f.surface_tension_n_m,
            contact_angle_deg: f.contact_angle_deg,
            inner_meniscus: f.inner_meniscus,
        };
        let settings = Film2dSettings {
            n_r: f.nr,
            n_phi: f.nphi,
            grading: f.grading,
            ..Default::default()
        };
        Ok((params, settings))
    }

    /// The tilt of the valve on a 2-D film, with "auto" resolved.
    pub fn tilt(&self) -> Result<Tilt, SolverError> {
        let v = self.valve()?;
        let disc = Tilt::thin_disc(&v);
        Ok(Tilt {
            inertia: self.valve.inertia_kg_m2.or(disc.inertia),
            stiffness: self.valve.tilt_stiffness_n_m_rad.or(disc.stiffness),
            initial: self.film.initial_tilt_rad,
        })
    }

    /// The film force model kind.
    pub fn film_kind(&self) -> Result<FilmForceKind, SolverError> {
        match self.film.model.as_str() {
            "fem" => Ok(FilmForceKind::Fem),
            "closed-form" => Ok(FilmForceKind::ClosedForm),
            "fem2d" => Ok(FilmForceKind::Fem2d),
            other => Err(SolverError::Case(format!(
                "film.model must be \"fem\", \"closed-form\" or \"fem2d\", got {other:?}"
            ))),
        }
    }

    /// Cavitation model and QP settings.
    pub fn cavitation(&self) -> Result<(CavitationModel, f64, QpSettings), SolverError> {
        let m: CavitationModel = self
            .film
            .cavitation
            .parse()
            .map_err(|e: String| SolverError::Case(format!("film.cavitation: {e}")))?;
        let q: QpMethod = self
            .film
            .qp
            .parse()
            .map_err(|e: String| SolverError::Case(format!("film.qp: {e}")))?;
        Ok((
            m,
            self.film.cavitation_pressure_pa,
            QpSettings {
                method: q,
                ..Default::default()
            },
        ))
    }

    /// The rupture criterion.
    pub fn rupture(&self) -> Result<RuptureCriterion, SolverError> {
        let r = &self.rupture;
        match r.criterion.as_str() {
            "damping-ratio" => {
                check(
                    "rupture.damping_ratio",
                    r.damping_ratio,
                    "finite and > 0",
                    |v| v > 0.0,
                )?;
                Ok(RuptureCriterion::DampingRatio(r.damping_ratio))
            }
            "gap" => {
                check(
                    "rupture.gap_m",
                    r.gap_m,
                    "finite and > film.initial_thickness_m",
                    |v| v > self.film.initial_thickness_m,
                )?;
                Ok(RuptureCriterion::Gap(r.gap_m))
            }
            "never" => Ok(RuptureCriterion::Never),
            other => Err(SolverError::Case(format!(
                "rupture.criterion must be \"damping-ratio\", \"gap\" or \"never\", got {other:?}"
            ))),
        }
    }

    /// The integrators of the run.
    pub fn method(&self) -> Result<StrokeMethod, SolverError> {
        self.run
            .method
            .parse()
            .map_err(|e: String| SolverError::Case(format!("run.{e}")))
    }

    /// The integration settings of `[run]`.
    pub fn settings(&self) -> Result<Settings, SolverError> {
        let r = &self.run;
        Ok(Settings {
            rtol: r.rtol,
            jfo_rtol: r.jfo_rtol,
            event_tolerance: r.event_tolerance_s,
            max_step_deg: r.max_step_deg,
            method: self.method()?,
            max_steps: self.max_steps()?,
        })
    }

    /// The output rows of the run.
    pub fn output(&self) -> Result<OutputMode, SolverError> {
        self.run
            .output
            .parse()
            .map_err(|e: String| SolverError::Case(format!("run.{e}")))
    }

    /// The step budget, a whole number >= 1.
    pub fn max_steps(&self) -> Result<usize, SolverError> {
        let v = check(
            "run.max_steps",
            self.run.max_steps,
            "a whole number in [1, 1e12]",
            |v| (1.0..=1e12).contains(&v) && v.fract() == 0.0,
        )?;
        Ok(v as usize)
    }

    /// The distributions of `[montecarlo.dist]`, parsed.
    pub fn montecarlo_dists(&self) -> Result<Vec<(String, Distribution)>, SolverError> {
        self.montecarlo
            .dist
            .iter()
            .map(|(k, d)| {
                d.parse()
                    .map(|d| (k.clone(), d))
                    .map_err(|e| SolverError::Case(format!("montecarlo.dist.\"{k}\": {e}")))
            })
            .collect()
    }

    /// Checks everything that can be checked before a run.
    pub fn validate(&self) -> Result<(), SolverError> {
        self.compressor()?;
        self.valve()?;
        self.film_kind()?;
        self.cavitation()?;
        self.rupture()?;
        let tilt = self.tilt()?;
        if self.viscosity()? > 0.0 {
            self.film()?;
            if self.film_kind()? == FilmForceKind::Fem2d {
                self.film2d()?;
                tilt.validate(self.film.initial_thickness_m, self.valve()?.outer_radius())?;
            }
        }
        if tilt.initial != 0.0 && self.film_kind()? != FilmForceKind::Fem2d {
            return Err(SolverError::Case(format!(
                "film.initial_tilt_rad = {:e} needs film.model = \"fem2d\" (the 1-D films keep the valve level)",
                tilt.initial
            )));
        }
        let r = &self.run;
        check_run_settings(&RunSettings {
            end_deg: r.end_deg,
            rtol: r.rtol,
            jfo_rtol: r.jfo_rtol,
            output_step_deg: r.output_step_deg,
            event_tolerance_s: r.event_tolerance_s,
            max_step_deg: r.max_step_deg,
        })?;
        self.method()?;
        self.output()?;
        self.max_steps()?;
        self.montecarlo_dists()?;
        check(
            "montecarlo.seed",
            self.montecarlo.seed as f64,
            "in [0, 2^63)",
            |v| v <= MAX_SEED as f64,
        )?;
        for a in &r.profile_angles_deg {
            check("run.profile_angles_deg (each)", *a, "in [0, 360]", |v| {
                (0.0..=360.0).contains(&v)
            })?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_round_trips_through_toml() {
        let c = Case::default();
        let back = Case::from_toml(&c.to_toml()).unwrap();
        assert_eq!(c, back);
        c.validate().unwrap();
        assert!((c.viscosity().unwrap() - 0.38).abs() < 1e-15);
    }

    #[test]
    fn set_accepts_toml_values_and_bare_words() {
        let mut c = Case::default();
        c.set("film.model=closed-form").unwrap();
        assert_eq!(c.film.model, "closed-form");
        c.set("film.model=\"fem\"").unwrap();
        assert_eq!(c.film.model, "fem");
        c.set("film.viscosity_cst=1000").unwrap();
        assert_eq!(c.film.viscosity_cst, 1000.0);
        c.set("run.profile_angles_deg=[10, 20.5]").unwrap();
        assert_eq!(c.run.profile_angles_deg, vec![10.0, 20.5]);
        assert!(c
            .set("film.nonsense=1")
            .unwrap_err()
            .to_string()
            .contains("unknown key film.nonsense"));
        assert!(c
            .set("nowhere.x=1")
            .unwrap_err()
            .to_string()
            .contains("unknown table [nowhere]"));
        assert!(c
            .set("valve.mass_kg=heavy")
            .unwrap_err()
            .to_string()
            .contains("mass_kg"));
        assert!(c.set("novalue").is_err());
    }

    #[test]
    fn bad_values_name_the_key() {
        let e = |toml: &str| {
            Case::from_toml(toml)
                .and_then(|c| c.validate())
                .unwrap_err()
                .to_string()
        };
        assert!(e("[valve]\nland_ratio = 0.9")
            .contains("valve.land_ratio must be finite and > 1, got 0.9"));
        assert!(e("[compressor]\nclearance_ratio = 0").contains("compressor.clearance_ratio"));
        assert!(e("[compressor]\nspeed_rpm = -1750")
            .contains("compressor.speed_rpm must be finite and > 0, got -1750"));
        assert!(e("[compressor]\ndischarge_pressure_pa = 2e5")
            .contains("discharge_pressure_pa must be finite and > suction_pressure_pa"));
        assert!(e("[valve]\nmass = 1").contains("unknown field `mass`"));
        assert!(e("[film]\nelements = \"many\"").contains("elements"));
        assert!(e("[film]\nmodel = \"magic\"").contains("film.model"));
    }
}
