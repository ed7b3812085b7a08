//! The closed forms of SPEC section 3 as a film force law for the coupled
//! run (`film.model = "closed-form"`): flat seat, full film.

use stiction_solver::case::{Case, FilmForceKind};
use stiction_solver::stroke::film_model::{FemFilm, FilmForce, FilmForceModel, Profile};
use stiction_solver::{FilmParams, SolverError};

use crate::closed_form::FlatFilm;

/// The film model a case asks for: the FEM film (`film.model = "fem"`, with
/// its cavitation model) or the closed forms; None for zero viscosity (no
/// film: ruptured from TDC).
pub fn film_for_case(case: &Case) -> Result<Option<Box<dyn FilmForceModel>>, SolverError> {
    if case.viscosity()? == 0.0 {
        return Ok(None);
    }
    let (params, settings) = case.film()?;
    Ok(Some(match case.film_kind()? {
        FilmForceKind::Fem => {
            let (cav, p_cav, qp) = case.cavitation()?;
            Box::new(FemFilm::new(params, settings, cav, p_cav, qp)?)
        }
        FilmForceKind::ClosedForm => Box::new(ClosedFormFilm::new(params)?),
    }))
}

/// `F = F_g + F_s + F_v` from Eqs. 13–15 at the instantaneous gap.
#[derive(Debug, Clone)]
pub struct ClosedFormFilm {
    params: FilmParams,
}

impl ClosedFormFilm {
    /// A flat-seat film; other seats have no closed form.
    pub fn new(params: FilmParams) -> Result<Self, SolverError> {
        params.validate()?;
        if !params.seat.is_flat() {
            return Err(SolverError::Case(format!(
                "film.model = \"closed-form\" needs a flat seat, got {}",
                params.seat
            )));
        }
        Ok(Self { params })
    }

    fn flat(&self, gap: f64, gap_rate: f64, p_s: f64, p_c: f64) -> FlatFilm {
        let p = &self.params;
        FlatFilm {
            r_inner: p.r_inner,
            land_ratio: p.land_ratio(),
            viscosity: p.viscosity,
            gap,
            gap_rate,
            p_suction: p_s,
            p_cylinder: p_c,
            delta_outer: p.meniscus_jump(gap),
            delta_inner: if p.inner_meniscus {
                p.meniscus_jump(gap)
            } else {
                0.0
            },
        }
    }
}

impl FilmForceModel for ClosedFormFilm {
    fn force(
        &mut self,
        gap: f64,
        gap_rate: f64,
        p_s: f64,
        p_c: f64,
    ) -> Result<FilmForce, SolverError> {
        let f = self.flat(gap, gap_rate, p_s, p_c);
        let (g, s, v) = (f.gas_force(), f.surface_force(), f.viscous_force());
        Ok(FilmForce {
            f_gas: g,
            f_surface: s,
            f_viscous: v,
            f_film: g + s + v,
            cavity_fraction: 0.0,
        })
    }

    fn damping(&mut self, gap: f64) -> Result<f64, SolverError> {
        Ok(self.flat(gap, 0.0, 1e5, 1e5).damping())
    }

    fn profile(
        &mut self,
        gap: f64,
        gap_rate: f64,
        p_s: f64,
        p_c: f64,
    ) -> Result<Option<Profile>, SolverError> {
        let f = self.flat(gap, gap_rate, p_s, p_c);
        let (ri, ro) = (self.params.r_inner, self.params.r_outer);
        let radii: Vec<f64> = (0..=100)
            .map(|k| ri + (ro - ri) * k as f64 / 100.0)
            .collect();
        let pressure = radii.iter().map(|r| f.pressure(*r)).collect();
        Ok(Some(Profile {
            theta: vec![1.0; radii.len()],
            radii,
            pressure,
        }))
    }

    fn name(&self) -> &'static str {
        "closed-form"
    }
}
