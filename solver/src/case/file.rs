//! Case files (TOML): every parameter of a coupled run, with the
//! representative case of docs/model.md, the representative case as the default. Unknown keys are
//! an error; values are checked with messages that name the key.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::cylinder::real::GasModel;
use crate::cylinder::Compressor;
use crate::error::check;
use crate::film::cavitation::CavitationModel;
use crate::film::jfo::JfoScheme;
use crate::film::oil::{yokozeki, Walther};
use crate::film::qp::{QpMethod, QpSettings};
use crate::film2d::{Film2dParams, Film2dSettings};
use crate::gas::real::RealGas;
use crate::machine::output::OutputMode;
use crate::machine::{check_run_settings, RunSettings, Settings, StrokeMethod};
use crate::study::dist::Distribution;
use crate::study::montecarlo::MAX_SEED;
use crate::valve::{RuptureCriterion, Side, Tilt, ValveData};
use crate::{ElementOrder, FilmParams, FilmSettings, Seat, SolverError};

pub use super::tables::*;

pub use crate::gas::real::UNIVERSAL_GAS_CONSTANT;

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
    pub discharge_valve: DischargeValveCase,
    pub cycle: CycleCase,
    pub gas: GasCase,
    /// The suction reed (`valve.kind = "reed"`).
    pub reed: super::ReedCase,
    /// The discharge reed (`discharge_valve.kind = "reed"`).
    pub discharge_reed: super::ReedCase,
}

/// How the film force is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FilmForceKind {
    Fem,
    ClosedForm,
    Fem2d,
}

impl Case {
    /// Parses TOML; unknown keys and wrong types are errors naming the key
    /// (a key that was removed says what replaced it).
    pub fn from_toml(text: &str) -> Result<Self, SolverError> {
        if let Ok(tree) = toml::from_str::<toml::Table>(text) {
            super::removed::refuse_any(&tree)?;
        }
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

    /// Whether `table.key` takes whole numbers (`film.elements`).
    pub fn takes_integer(&self, key: &str) -> bool {
        crate::case::overrides::holds_integer(self, key)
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
        let out = ValveData {
            orifice_smoothing: self.orifice_smoothing()?,
            ..self.valve.hardware()
        };
        out.validate(Side::Suction)?;
        Ok(out)
    }

    /// `run.orifice_smoothing`, checked.
    pub fn orifice_smoothing(&self) -> Result<f64, SolverError> {
        check(
            "run.orifice_smoothing",
            self.run.orifice_smoothing,
            "in [0, 0.1) (a fraction of the upstream pressure)",
            |v| (0.0..0.1).contains(&v),
        )
    }

    /// The film's dynamic viscosity, Pa s: `viscosity_cst` times the
    /// oil's density (`"fixed"`), or the oil's Walther line at its
    /// temperature diluted by the refrigerant (`"astm-d341"`; docs/model.md,
    /// the oil's viscosity). 0 means no film.
    pub fn viscosity(&self) -> Result<f64, SolverError> {
        let f = &self.film;
        let rho = check(
            "film.oil_density_kg_m3",
            f.oil_density_kg_m3,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        match f.viscosity_model.as_str() {
            "fixed" => {
                let nu = check(
                    "film.viscosity_cst",
                    f.viscosity_cst,
                    "finite and >= 0",
                    |v| v >= 0.0,
                )?;
                Ok(nu * 1e-6 * rho)
            }
            "astm-d341" => {
                let t = check(
                    "film.oil_temperature_k",
                    f.oil_temperature_k
                        .or(self.compressor.suction_temperature_k),
                    "finite and > 0",
                    |v| v > 0.0,
                )?;
                let line = Walther::from_data_sheet(f.viscosity_40c_cst, f.viscosity_100c_cst)?;
                let nu = line.nu(t);
                if !(nu.is_finite() && nu > 0.0) {
                    return Err(SolverError::Case(format!(
                        "film.oil_temperature_k = {t} K is outside the oil's Walther line \
                         (the viscosity there would be {nu} cSt)"
                    )));
                }
                let w = check("film.dilution", f.dilution, "in [0, 1)", |v| {
                    (0.0..1.0).contains(&v)
                })?;
                let mu_o = nu * 1e-6 * rho;
                if w == 0.0 {
                    return Ok(mu_o);
                }
                let m_o = check(
                    "film.oil_molar_mass_kg_mol",
                    f.oil_molar_mass_kg_mol,
                    "finite and > 0",
                    |v| v > 0.0,
                )?;
                let (mu_r, m_r) = self.refrigerant_liquid(t)?;
                Ok(yokozeki(mu_o, mu_r, w, m_o, m_r))
            }
            other => Err(SolverError::Case(format!(
                "film.viscosity_model must be \"fixed\" or \"astm-d341\", got {other:?}"
            ))),
        }
    }

    /// The refrigerant's saturated-liquid viscosity (Pa s) at the oil
    /// temperature `t` and its molar mass (kg/mol), for the dilution.
    fn refrigerant_liquid(&self, t: f64) -> Result<(f64, f64), SolverError> {
        let f = &self.film;
        let given = match f.refrigerant_liquid_viscosity_pa_s {
            Auto::Value(v) => Some(check(
                "film.refrigerant_liquid_viscosity_pa_s",
                v,
                "finite and > 0",
                |v| v > 0.0,
            )?),
            Auto::Auto => None,
        };
        if let GasModel::CoolProp { fluid, backend, .. } = self.gas_model()? {
            // The fluid's own liquid (its range checked) unless a value is given.
            let mut gas = RealGas::new(&fluid, &backend)?;
            let key = match f.oil_temperature_k {
                Auto::Auto => "film.oil_temperature_k (auto: the suction temperature)",
                Auto::Value(_) => "film.oil_temperature_k",
            };
            let mu_r = match given {
                Some(v) => v,
                None => gas.saturated_liquid_viscosity(t, key)?,
            };
            return Ok((mu_r, gas.molar_mass()));
        }
        let mu_r = given.ok_or_else(|| {
            SolverError::Case(format!(
                "film.dilution = {} needs film.refrigerant_liquid_viscosity_pa_s (the \
                 refrigerant's saturated-liquid viscosity at the oil temperature {t} K, Pa s) \
                 with the perfect gas",
                f.dilution
            ))
        })?;
        let r_g = check(
            "compressor.gas_constant_j_kg_k",
            self.compressor.gas_constant_j_kg_k,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        Ok((mu_r, UNIVERSAL_GAS_CONSTANT / r_g))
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
        // The mesh's keys here, before anything is written (the mesh itself
        // is built with the film, after the outputs are opened): a grading
        // far above 1e6 leaves elements of no width (the factorisation
        // fails at 1e300).
        check(
            "film.grading",
            f.grading,
            "in [1, 1e6] (largest / smallest element)",
            |g| (1.0..=1e6).contains(&g),
        )?;
        if f.elements < 2 {
            return Err(SolverError::Case(format!(
                "film.elements must be at least 2, got {}",
                f.elements
            )));
        }
        let settings = FilmSettings::default()
            .elements(f.elements)
            .grading(f.grading)
            .order(order);
        Ok((params, settings))
    }

    /// The 2-D film of `film.model = "fem2d"`: its parameters and mesh,
    /// checked (a flat seat).
    pub fn film2d(&self) -> Result<(Film2dParams, Film2dSettings), SolverError> {
        let (p, _) = self.film()?;
        let f = &self.film;
        if !p.seat.is_flat() {
            return Err(SolverError::Case(format!(
                "film.model = \"fem2d\" needs a flat seat (film.seat = \"flat\"), got {}",
                p.seat
            )));
        }
        check("film.nr", f.nr as f64, "a whole number >= 2", |v| v >= 2.0)?;
        check("film.nphi", f.nphi as f64, "a whole number >= 8", |v| {
            v >= 8.0
        })?;
        let params = Film2dParams::from(&p);
        let settings = Film2dSettings {
            n_r: f.nr,
            n_phi: f.nphi,
            grading: f.grading,
            ..Default::default()
        };
        Ok((params, settings))
    }

    /// Keys that are valid alone but not together: the closed form has no
    /// cavitation (it would silently run the full film), and the
    /// cavitating films are P1 (the M-matrix property of their QP).
    /// The oil's data-sheet keys with `viscosity_model = "fixed"`: the
    /// film is then `viscosity_cst` alone, and a dilution or a data sheet
    /// other than the default would be silently ignored (a study over
    /// them returns identical samples). Refused naming both keys.
    fn check_unused_oil_keys(&self) -> Result<(), SolverError> {
        let f = &self.film;
        if f.viscosity_model != "fixed" {
            return Ok(());
        }
        let d = FilmCase::default();
        for (key, v, default) in [
            ("film.dilution", f.dilution, d.dilution),
            (
                "film.viscosity_40c_cst",
                f.viscosity_40c_cst,
                d.viscosity_40c_cst,
            ),
            (
                "film.viscosity_100c_cst",
                f.viscosity_100c_cst,
                d.viscosity_100c_cst,
            ),
        ] {
            if v != default {
                return Err(SolverError::Case(format!(
                    "{key} = {} has no effect with film.viscosity_model = \"fixed\" (the film's \
                     viscosity is film.viscosity_cst): set film.viscosity_model = \"astm-d341\" \
                     for the oil's data sheet, temperature and dilution, or leave {key} at {}",
                    crate::decimal(v),
                    crate::decimal(default)
                )));
            }
        }
        Ok(())
    }

    fn check_film_combinations(&self) -> Result<(), SolverError> {
        let f = &self.film;
        if f.cavitation == "none" {
            return Ok(());
        }
        if f.model == "closed-form" {
            return Err(SolverError::Case(format!(
                "film.model = \"closed-form\" is the full film, without cavitation: it takes \
                 film.cavitation = \"none\", got {:?} (film.model = \"fem\" resolves the \
                 cavitating film)",
                f.cavitation
            )));
        }
        if f.order.parse() == Ok(ElementOrder::Quadratic) && f.model == "fem" {
            return Err(SolverError::Case(format!(
                "film.order = {:?} (P2) takes film.cavitation = \"none\", got {:?} (the \
                 cavitating film is P1: the M-matrix property of its QP; set film.order = \"p1\")",
                f.order, f.cavitation
            )));
        }
        Ok(())
    }

    /// The tilt of the valve on a 2-D film, with "auto" resolved.
    pub fn tilt(&self) -> Result<Tilt, SolverError> {
        let v = self.valve()?;
        let disc = Tilt::thin_disc(&v, self.film.roughness_m);
        Ok(Tilt {
            inertia: self.valve.inertia_kg_m2.or(disc.inertia),
            stiffness: self.valve.tilt_stiffness_n_m_rad.or(disc.stiffness),
            initial: self.film.initial_tilt_rad,
            ..disc
        })
    }

    /// The working gas.
    pub fn gas_model(&self) -> Result<GasModel, SolverError> {
        let g = &self.gas;
        match g.model.as_str() {
            "perfect" => Ok(GasModel::Perfect),
            "coolprop" => {
                if g.fluid.trim().is_empty() || g.backend.trim().is_empty() {
                    return Err(SolverError::Case(format!(
                        "gas.model = \"coolprop\" needs gas.fluid and gas.backend, got {:?} and {:?}",
                        g.fluid, g.backend
                    )));
                }
                Ok(GasModel::CoolProp {
                    fluid: g.fluid.clone(),
                    backend: g.backend.clone(),
                    interpolate: g.interpolate,
                })
            }
            other => Err(SolverError::Case(format!(
                "gas.model must be \"perfect\" or \"coolprop\", got {other:?}"
            ))),
        }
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

    /// The `jfo` film's time scheme (`film.jfo_scheme`).
    pub fn jfo_scheme(&self) -> Result<JfoScheme, SolverError> {
        self.film
            .jfo_scheme
            .parse()
            .map_err(|e: String| SolverError::Case(format!("film.jfo_scheme: {e}")))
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
            self.run.max_steps as f64,
            "a whole number in [1, 1e12]",
            |v| (1.0..=1e12).contains(&v),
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
        self.suction_body()?;
        self.cavitation()?;
        self.rupture()?;
        let tilt = self.tilt()?;
        // The tilt's values are refused whatever the film model, so that
        // a case does not change meaning when film.model changes.
        check("valve.inertia_kg_m2", tilt.inertia, "finite and > 0", |v| {
            v > 0.0
        })?;
        check(
            "valve.tilt_stiffness_n_m_rad",
            tilt.stiffness,
            "finite and >= 0",
            |v| v >= 0.0,
        )?;
        self.check_film_combinations()?;
        self.check_unused_oil_keys()?;
        // Checked whatever the cavitation model, so that no key is refused
        // only after the outputs are opened.
        self.jfo_scheme()?;
        // A real gas's fluid, backend and plenum states are checked here,
        // before anything is written (the first CoolProp state of a
        // process loads its fluid library: about 1.5 s).
        self.gas_model()?.cylinder(&self.compressor()?)?;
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
        check(
            "film.roughness_m",
            self.film.roughness_m,
            "finite and >= 0",
            |v| v >= 0.0,
        )?;
        let r = &self.run;
        check_run_settings(&RunSettings {
            end_deg: r.end_deg,
            rtol: r.rtol,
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
