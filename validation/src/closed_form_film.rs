//! The closed forms of docs/model.md, closed forms as a film force law for the coupled
//! run (`film.model = "closed-form"`): flat seat, full film.

use stiction_solver::case::{Case, FilmForceKind};
use stiction_solver::valve::coupling::fem2d::{Cavitation2dModel, Fem2dFilm};
use stiction_solver::valve::coupling::{FemFilm, FilmForce, FilmForceModel, Profile};
use stiction_solver::CavitationModel;
use stiction_solver::{FilmParams, SolverError};

use crate::closed_form::FlatFilm;

/// The film model a case asks for: the FEM film (`film.model = "fem"`, with
/// its cavitation model), the closed forms or the 2-D film under a tilting
/// valve (`"fem2d"`); None for zero viscosity (no
/// film: ruptured from TDC).
pub fn film_for_case(case: &Case) -> Result<Option<Box<dyn FilmForceModel>>, SolverError> {
    if case.viscosity()? == 0.0 {
        return Ok(None);
    }
    let (params, settings) = case.film()?;
    Ok(Some(match case.film_kind()? {
        FilmForceKind::Fem => {
            let (cav, p_cav, qp) = case.cavitation()?;
            Box::new(
                FemFilm::new(params, settings, cav, p_cav, qp)?.with_jfo_scheme(case.jfo_scheme()?),
            )
        }
        FilmForceKind::ClosedForm => Box::new(ClosedFormFilm::new(params)?),
        FilmForceKind::Fem2d => {
            let (params2d, settings2d) = case.film2d()?;
            let (cav, p_cav, qp) = case.cavitation()?;
            let method = qp.method;
            let cavitation = match cav {
                CavitationModel::None => Cavitation2dModel::None,
                CavitationModel::Reynolds => Cavitation2dModel::Reynolds { p_cav, method },
                CavitationModel::Jfo => Cavitation2dModel::Jfo {
                    p_cav,
                    method,
                    scheme: case.jfo_scheme()?,
                },
            };
            Box::new(Fem2dFilm::new(params2d, settings2d, cavitation)?)
        }
    }))
}

/// `F = F_g + F_s + F_v` from Eqs. 13–15 at the instantaneous gap.
///
/// The forces are linear in `P_s - P_c`, in the meniscus jumps and (for
/// the damping) in `h^-3`, with shape factors that depend on `X` alone: they
/// are evaluated once, so that a force costs a few flops, not the logarithms
/// and series of the closed forms.
#[derive(Debug, Clone)]
pub struct ClosedFormFilm {
    params: FilmParams,
    /// F_g per Pa of P_s - P_c.
    gas_per_pa: f64,
    /// F_s per Pa of the rim and of the port jump.
    outer_per_pa: f64,
    inner_per_pa: f64,
    /// c h^3, N s m^2.
    damping_h3: f64,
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
        let unit = |p_s: f64, d_o: f64, d_i: f64| FlatFilm {
            r_inner: params.r_inner,
            land_ratio: params.land_ratio(),
            viscosity: params.viscosity,
            gap: 1.0,
            gap_rate: 0.0,
            p_suction: p_s,
            p_cylinder: 0.0,
            delta_outer: d_o,
            delta_inner: d_i,
        };
        Ok(Self {
            params,
            gas_per_pa: unit(1.0, 0.0, 0.0).gas_force(),
            outer_per_pa: unit(0.0, 1.0, 0.0).surface_force(),
            inner_per_pa: unit(0.0, 0.0, 1.0).surface_force(),
            damping_h3: unit(0.0, 0.0, 0.0).damping(),
        })
    }

    /// The port-edge jump (0 without `inner_meniscus`), Pa.
    fn inner_jump(&self, gap: f64) -> f64 {
        if self.params.inner_meniscus {
            self.params.meniscus_jump(gap)
        } else {
            0.0
        }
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
            delta_inner: self.inner_jump(gap),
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
        check_gap(gap, gap_rate)?;
        let g = self.gas_per_pa * (p_s - p_c);
        let s = self.outer_per_pa * self.params.meniscus_jump(gap)
            + self.inner_per_pa * self.inner_jump(gap);
        let v = -self.damping_h3 / gap.powi(3) * gap_rate;
        Ok(FilmForce {
            f_gas: g,
            f_surface: s,
            f_viscous: v,
            f_film: g + s + v,
            cavity_fraction: 0.0,
        })
    }

    fn damping(&mut self, gap: f64) -> Result<f64, SolverError> {
        check_gap(gap, 0.0)?;
        Ok(self.damping_h3 / gap.powi(3))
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
            phi: Vec::new(),
        }))
    }

    fn name(&self) -> &'static str {
        "closed-form"
    }

    fn rate_derivative(
        &mut self,
        gap: f64,
        _gap_rate: f64,
        _p_s: f64,
        _p_c: f64,
    ) -> Result<Option<f64>, SolverError> {
        Ok(Some(-self.damping(gap)?))
    }
}

/// A gap and rate the closed forms can take (the FEM film checks the same).
fn check_gap(gap: f64, gap_rate: f64) -> Result<(), SolverError> {
    if !(gap.is_finite() && gap > 0.0) {
        return Err(SolverError::Parameter {
            name: "film gap h (m)",
            requirement: "finite and > 0",
            value: gap,
        });
    }
    if !gap_rate.is_finite() {
        return Err(SolverError::Parameter {
            name: "gap rate hdot (m/s)",
            requirement: "finite",
            value: gap_rate,
        });
    }
    Ok(())
}
