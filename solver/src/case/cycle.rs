//! The cycle's case data, checked with messages that name the key: the
//! discharge valve (dynamic on its film, or ideal), the film memory and the
//! periodicity test.

use super::file::Case;
use super::tables::{Auto, ValveCase};
use crate::error::check;
use crate::valve::{FilmReform, Side, ValveData};
use crate::SolverError;

/// `discharge_valve.kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DischargeKind {
    /// A valve of its own on its own film.
    Dynamic,
    /// No valve: the cylinder delivers at `P_d` while it would exceed it.
    Ideal,
}

impl Case {
    /// `discharge_valve.kind`.
    pub fn discharge_kind(&self) -> Result<DischargeKind, SolverError> {
        match self.discharge_valve.kind.as_str() {
            "dynamic" | "reed" => Ok(DischargeKind::Dynamic),
            "ideal" => Ok(DischargeKind::Ideal),
            other => Err(SolverError::Case(format!(
                "discharge_valve.kind must be \"dynamic\" (a plate), \"reed\" or \"ideal\", \
                 got {other:?}"
            ))),
        }
    }

    /// The discharge valve's hardware, checked.
    pub fn discharge_valve(&self) -> Result<ValveData, SolverError> {
        let v = &self.discharge_valve;
        let out = ValveData {
            orifice_smoothing: self.orifice_smoothing()?,
            ..ValveCase::from(v).hardware()
        };
        out.validate(Side::Discharge)?;
        check(
            "discharge_valve.film_thickness_m",
            v.film_thickness_m,
            "finite and > 0",
            |x| x > 0.0,
        )?;
        check(
            "discharge_valve.viscosity_cst",
            v.viscosity_cst,
            "finite and >= 0",
            |x| x >= 0.0,
        )?;
        Ok(out)
    }

    /// The case as the discharge valve's film sees it: `[valve]`, the film
    /// thickness and the viscosity replaced by `[discharge_valve]`'s, level
    /// at rest; the other film settings, the rupture criterion and the run
    /// settings are the case's. Its film model and tilt come from it as the
    /// suction valve's come from the case.
    pub fn discharge_view(&self) -> Result<Case, SolverError> {
        let d = &self.discharge_valve;
        self.discharge_valve()?;
        let mut view = self.clone();
        view.valve = ValveCase::from(d);
        // The discharge reed is the view's reed.
        if d.kind == "reed" {
            view.valve.kind = "reed".into();
        }
        view.reed = self.discharge_reed.clone();
        view.film.initial_thickness_m = d.film_thickness_m;
        view.film.viscosity_cst = d.viscosity_cst;
        view.film.initial_tilt_rad = 0.0;
        // The same oil, at the discharge plenum's temperature unless given
        // (a real gas's: the isentropic discharge state's).
        if view.film.oil_temperature_k == Auto::Auto {
            let c = self.compressor()?;
            let t_d = match self.gas_model()?.cylinder(&c)? {
                Some(real) => real.plenums.discharge.t,
                None => c.t_discharge(),
            };
            view.film.oil_temperature_k = Auto::Value(t_d);
        }
        Ok(view)
    }

    /// `cycle.film_reform`.
    pub fn film_reform(&self) -> Result<FilmReform, SolverError> {
        match self.cycle.film_reform.as_str() {
            "fixed" => Ok(FilmReform::Fixed),
            "squeeze" => {
                if self.film.cavitation == "none" {
                    return Err(SolverError::Case(
                        "cycle.film_reform = \"squeeze\" needs film.cavitation = \"reynolds\" or \
                         \"jfo\", got \"none\": a full film's pull on opening is unbounded and \
                         returns the whole closing impulse (the default compressor would lock \
                         shut after two cycles)"
                            .into(),
                    ));
                }
                Ok(FilmReform::Squeeze {
                    roughness: self.film.roughness_m,
                })
            }
            other => Err(SolverError::Case(format!(
                "cycle.film_reform must be \"fixed\" or \"squeeze\", got {other:?}"
            ))),
        }
    }

    /// Checks what the cycle adds to a run's case: the discharge valve and
    /// its film, the film memory, the periodicity test.
    pub fn validate_cycle(&self) -> Result<(), SolverError> {
        self.validate()?;
        let squeeze = matches!(self.film_reform()?, FilmReform::Squeeze { .. });
        let floor_below = |key: &str, h: f64| {
            if squeeze && self.film.roughness_m >= h {
                return Err(SolverError::Case(format!(
                    "film.roughness_m = {:e} must be below {key} = {h:e}: a squeezed film stops \
                     thinning at the roughness floor",
                    self.film.roughness_m
                )));
            }
            Ok(())
        };
        floor_below("film.initial_thickness_m", self.film.initial_thickness_m)?;
        if self.discharge_kind()? == DischargeKind::Ideal {
            // A discharge reed's keys do nothing without a discharge valve.
            self.discharge_body()?;
        }
        if self.discharge_kind()? == DischargeKind::Dynamic {
            self.discharge_valve()?;
            self.discharge_body()?;
            floor_below(
                "discharge_valve.film_thickness_m",
                self.discharge_valve.film_thickness_m,
            )?;
            self.discharge_view()?.validate().map_err(|e| {
                SolverError::Case(format!(
                    "the discharge valve's film ([film] with discharge_valve.film_thickness_m \
                     and viscosity_cst): {e}"
                ))
            })?;
        }
        let c = &self.cycle;
        check("cycle.tolerance", c.tolerance, "in (0, 1e-3]", |v| {
            v > 0.0 && v <= 1e-3
        })?;
        if c.tolerance < 10.0 * self.run.rtol {
            return Err(SolverError::Case(format!(
                "cycle.tolerance = {:e} must be at least 10 run.rtol = {:e}: the TDC state cannot \
                 repeat more closely than the integration error; raise cycle.tolerance or lower \
                 run.rtol",
                c.tolerance,
                10.0 * self.run.rtol
            )));
        }
        if c.max_cycles == 0 {
            return Err(SolverError::Case(
                "cycle.max_cycles must be a whole number >= 1, got 0".into(),
            ));
        }
        Ok(())
    }
}
