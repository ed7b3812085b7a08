//! The tables of a case file and their defaults: the representative case
//! of docs/model.md, with the discharge valve and the cycle's settings.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::valve::ValveData;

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
    /// "plate" (a rigid disc on springs) or "reed" (the cantilever of
    /// `[reed]`; the plate's mass, springs, stop, preload and tilt keys are
    /// then not used).
    pub kind: String,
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
            kind: "plate".into(),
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

impl ValveCase {
    /// The hardware these keys describe (unchecked).
    pub fn hardware(&self) -> ValveData {
        ValveData {
            port_radius: self.port_radius_m,
            land_ratio: self.land_ratio,
            mass: self.mass_kg,
            k1: self.k1_n_m,
            k2: self.k2_n_m,
            stop_height: self.stop_height_m,
            preload: self.preload_n,
            discharge_coefficient: self.discharge_coefficient,
            force_coefficient: self.force_coefficient,
            restitution: self.restitution,
            orifice_smoothing: 0.0, // set from run.orifice_smoothing by the case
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
    /// the rest pose must clear the seat's roughness at the thin edge,
    /// h_0 - R_o |a_0| > film.roughness_m.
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
    /// "active-set" (default: exact, fast) or "clarabel" (the interior-point
    /// reference, polished on its active set).
    pub qp: String,
    /// The `jfo` film's time scheme: "bdf2" (default, second order, its
    /// local error under the integrator's control at run.rtol) or "euler"
    /// (first order, for comparison).
    pub jfo_scheme: String,
    /// The roughness floor h_r, m: a film squeezed by a closed valve stops
    /// thinning there (asperity contact carries the load); >= 0 and below
    /// every film thickness.
    pub roughness_m: f64,
    /// "fixed" (viscosity_cst) or "astm-d341" (the oil's Walther line
    /// through viscosity_40c_cst and viscosity_100c_cst at
    /// oil_temperature_k, diluted by the refrigerant).
    pub viscosity_model: String,
    /// The data sheet's kinematic viscosities at 40 and 100 C, cSt.
    pub viscosity_40c_cst: f64,
    pub viscosity_100c_cst: f64,
    /// The oil's temperature, K; "auto": the suction temperature for the
    /// suction valve's film, the discharge plenum's for the discharge valve's.
    pub oil_temperature_k: Auto,
    /// Mass fraction of refrigerant dissolved in the oil, in [0, 1).
    pub dilution: f64,
    /// The oil's molar mass, kg/mol (a POE: 0.570).
    pub oil_molar_mass_kg_mol: f64,
    /// The refrigerant's saturated-liquid viscosity at the oil temperature,
    /// Pa s, used with dilution; "auto": from CoolProp (`gas.model =
    /// "coolprop"`); the perfect gas needs a number.
    pub refrigerant_liquid_viscosity_pa_s: Auto,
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
            qp: "active-set".into(),
            jfo_scheme: "bdf2".into(),
            roughness_m: 0.5e-6,
            viscosity_model: "fixed".into(),
            viscosity_40c_cst: 32.0,
            viscosity_100c_cst: 5.4,
            oil_temperature_k: Auto::Auto,
            dilution: 0.0,
            oil_molar_mass_kg_mol: 0.570,
            refrigerant_liquid_viscosity_pa_s: Auto::Auto,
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
    /// Integrators: "radau5-dopri5" (Radau IIA(5) on the film, Dopri5 after
    /// rupture), "radau5" or "sdirk2" (the former order-2 method).
    pub method: String,
    /// Rows of timeseries.csv: "grid" (every output_step_deg and every
    /// event), "steps" (every accepted step and event) or "none".
    pub output: String,
    /// Crank-angle spacing of the grid output, degrees.
    pub output_step_deg: f64,
    /// Step attempts (accepted and rejected) before a run fails: a whole
    /// number, written as one (a case file's `1e6` or `1000000.0` is read
    /// as the whole number it is).
    #[serde(deserialize_with = "step_budget")]
    pub max_steps: u64,
    /// The valves' orifice law smoothed within this fraction of the
    /// upstream pressure of equal pressures (the square root's infinite
    /// slope there); 0 is Eq. 20 exactly.
    pub orifice_smoothing: f64,
}

impl Default for RunCase {
    fn default() -> Self {
        Self {
            end_deg: 240.0,
            // During the dilation of the film, between lift-off (25.5 deg)
            // and rupture (51.9 deg) in the default case.
            profile_angles_deg: vec![30.0, 40.0, 45.0, 50.0],
            rtol: 1e-6,
            event_tolerance_s: 1e-10,
            max_step_deg: 5.0,
            method: "radau5-dopri5".into(),
            output: "grid".into(),
            output_step_deg: 0.05,
            max_steps: 1_000_000,
            orifice_smoothing: 1e-4,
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

/// `[discharge_valve]`: the cycle's discharge valve (docs/model.md, the
/// discharge valve): the keys of `[valve]` without the tilt, on its own
/// film; the other film settings are `[film]`'s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DischargeValveCase {
    /// "dynamic" (a plate valve on its film), "reed" (the reed of
    /// `[discharge_reed]` on its film) or "ideal" (no valve: P_c never
    /// exceeds P_d; the cylinder delivers at P_d while it would).
    pub kind: String,
    /// R_i,d, m.
    pub port_radius_m: f64,
    /// X = R_o/R_i.
    pub land_ratio: f64,
    /// m, kg.
    pub mass_kg: f64,
    /// k_1, k_2, N/m.
    pub k1_n_m: f64,
    pub k2_n_m: f64,
    /// h_s, m.
    pub stop_height_m: f64,
    /// F_0, N.
    pub preload_n: f64,
    /// C_d, C_F, e.
    pub discharge_coefficient: f64,
    pub force_coefficient: f64,
    pub restitution: f64,
    /// h_0 of its film, m.
    pub film_thickness_m: f64,
    /// Its oil's kinematic viscosity, cSt (0: no film).
    pub viscosity_cst: f64,
}

impl Default for DischargeValveCase {
    fn default() -> Self {
        // The suction valve's hardware on a film of hotter, thinner oil.
        let v = ValveCase::default();
        Self {
            kind: "dynamic".into(),
            port_radius_m: v.port_radius_m,
            land_ratio: v.land_ratio,
            mass_kg: v.mass_kg,
            k1_n_m: v.k1_n_m,
            k2_n_m: v.k2_n_m,
            stop_height_m: v.stop_height_m,
            preload_n: v.preload_n,
            discharge_coefficient: v.discharge_coefficient,
            force_coefficient: v.force_coefficient,
            restitution: v.restitution,
            film_thickness_m: 25.4e-6,
            viscosity_cst: 100.0,
        }
    }
}

/// `[gas]`: the working gas (docs/model.md, real refrigerants).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GasCase {
    /// "perfect" (compressor.gas_constant_j_kg_k and polytropic_exponent)
    /// or "coolprop" (the fluid's equation of state; those two keys are
    /// then not used).
    pub model: String,
    /// Any CoolProp fluid name ("R404A", "R134a", "R290", "CO2",
    /// "Nitrogen"), with gas.model = "coolprop".
    pub fluid: String,
    /// CoolProp's backend: "HEOS" (the Helmholtz equation of state) or a
    /// tabular one over it ("BICUBIC&HEOS", "TTSE&HEOS": tables built at
    /// the first use, then cached by CoolProp).
    pub backend: String,
    /// The cylinder's single-phase states interpolated on Chebyshev
    /// patches in (ln rho, T), built from the backend's states on first use
    /// and shared by the process (within the equation of state's
    /// round-off, 2e-15 measured, at a fraction of its cost); false: every
    /// state from the backend.
    pub interpolate: bool,
}

impl Default for GasCase {
    fn default() -> Self {
        Self {
            model: "perfect".into(),
            fluid: "R404A".into(),
            backend: "HEOS".into(),
            interpolate: true,
        }
    }
}

/// `[cycle]`: the compressor cycle at periodic steady state (`stiction cycle`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CycleCase {
    /// Film memory: "fixed" (a valve that comes to rest after rupture is on
    /// a whole film at its h_0 again) or "squeeze" (it lands on a film
    /// re-formed at h_0 and squeezes it while held shut, down to
    /// film.roughness_m; needs film.cavitation other than "none").
    pub film_reform: String,
    /// Periodic when every change of the TDC state over a cycle is below
    /// this; in (0, 1e-3] and at least 10 run.rtol.
    pub tolerance: f64,
    /// Cycles before the run ends unsettled (periodic = false).
    pub max_cycles: usize,
}

impl Default for CycleCase {
    fn default() -> Self {
        Self {
            film_reform: "fixed".into(),
            tolerance: 1e-5,
            max_cycles: 50,
        }
    }
}

impl From<&DischargeValveCase> for ValveCase {
    /// The discharge valve's keys as a `[valve]` table, level (the tilt
    /// keys "auto").
    fn from(d: &DischargeValveCase) -> Self {
        Self {
            port_radius_m: d.port_radius_m,
            land_ratio: d.land_ratio,
            mass_kg: d.mass_kg,
            k1_n_m: d.k1_n_m,
            k2_n_m: d.k2_n_m,
            stop_height_m: d.stop_height_m,
            preload_n: d.preload_n,
            discharge_coefficient: d.discharge_coefficient,
            force_coefficient: d.force_coefficient,
            restitution: d.restitution,
            ..Default::default()
        }
    }
}

/// `run.max_steps` from a TOML integer or a float without a fraction
/// (`1e6`), refused by name otherwise.
fn step_budget<'de, D: serde::Deserializer<'de>>(d: D) -> Result<u64, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Number {
        Integer(u64),
        Float(f64),
    }
    match Number::deserialize(d)? {
        Number::Integer(n) => Ok(n),
        Number::Float(f) if f >= 0.0 && f.fract() == 0.0 && f < 2f64.powi(53) => Ok(f as u64),
        Number::Float(f) => Err(serde::de::Error::custom(format!(
            "run.max_steps must be a whole number in [1, 1e12], got {}",
            crate::decimal(f)
        ))),
    }
}
