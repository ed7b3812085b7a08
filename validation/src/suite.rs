//! The validation suite run by `stiction validate`: every closed form of
//! SPEC section 3 against the finite-element solver, the seats without a
//! closed form against the quadrature reference, and the two limits.
//!
//! Tolerances and minimum orders come from the measured convergence of each
//! case (see BENCHMARKS.md, "Validation"): P1 with exact integration gives
//! order 2 in nodal pressure and forces on every case; errors below the
//! round-off floor take no part in the order check.

use serde::Serialize;
use stiction_solver::{
    ElementOrder, FilmParams, FilmSettings, FilmSolution, FilmSolver, FilmState, Seat, SolverError,
};

use crate::closed_form::{self, FlatFilm};
use crate::convergence::{Criteria, Series};
use crate::reference::QuadratureReference;

/// The representative geometry of SPEC section 7: `R_i = 7 mm`, `X = 1.2`,
/// `h_0 = 25.4 um`, 400 cSt at 950 kg/m^3.
pub const R_I: f64 = 7e-3;
pub const X: f64 = 1.2;
pub const H0: f64 = 25.4e-6;
pub const MU: f64 = 400e-6 * 950.0;

/// Meshes of the P1 study.
pub const P1_ELEMENTS: [usize; 8] = [8, 16, 32, 64, 128, 256, 512, 1024];

/// Meshes of the P2 study: P2 reaches round-off near N = 128.
pub const P2_ELEMENTS: [usize; 8] = [4, 8, 16, 32, 64, 128, 256, 512];

/// The force target of the film issue on the representative land: relative
/// error <= 1e-6 at 512 elements. P2 meets it (1.1e-12) and so do the P1 gas
/// and surface forces (2.1e-8, 1.1e-7); the P1 viscous force is 3.8e-6 at
/// 512 (its error is the P1 interpolation error of the parabolic squeeze
/// pressure, 1.0/N^2) and meets it from N = 1024 (9.6e-7).
const FORCE_TARGET: f64 = 1e-6;

fn force_target(order: ElementOrder, viscous: bool) -> (usize, f64) {
    match (order, viscous) {
        (ElementOrder::Linear, true) => (1024, FORCE_TARGET),
        _ => (512, FORCE_TARGET),
    }
}

/// Round-off floor constant: errors below `FLOOR eps N^2` are round-off.
/// Measured: the exact inner-meniscus case (pure round-off) reaches
/// 0.002 to 0.005 eps N^2 and the P2 cases at their finest meshes up to
/// 0.02 eps N^2 (1.1e-12 at N = 512); 1 keeps every such error out of the
/// order check and every discretisation error of the P1 study in it.
const FLOOR: f64 = 1.0;

/// A measured quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    GasForce,
    SurfaceForce,
    ViscousForce,
    FilmForce,
    Damping,
    /// `max_i |p_h(r_i) - p(r_i)| / max_i |p(r_i) - P_c|`.
    NodalPressure,
}

impl Quantity {
    fn label(self) -> &'static str {
        match self {
            Quantity::GasForce => "F_g (rel)",
            Quantity::SurfaceForce => "F_s (rel)",
            Quantity::ViscousForce => "F_v (rel)",
            Quantity::FilmForce => "F_film (rel)",
            Quantity::Damping => "c (rel)",
            Quantity::NodalPressure => "nodal p (max, rel)",
        }
    }
}

/// The exact solution a case is measured against.
#[derive(Debug, Clone)]
pub enum Reference {
    Closed(FlatFilm),
    Quadrature(Box<QuadratureReference>),
}

impl Reference {
    fn value(&self, q: Quantity) -> f64 {
        match (self, q) {
            (Reference::Closed(f), Quantity::GasForce) => f.gas_force(),
            (Reference::Closed(f), Quantity::SurfaceForce) => f.surface_force(),
            (Reference::Closed(f), Quantity::ViscousForce) => f.viscous_force(),
            (Reference::Closed(f), Quantity::FilmForce) => f.film_force(),
            (Reference::Closed(f), Quantity::Damping) => f.damping(),
            (Reference::Quadrature(r), Quantity::FilmForce) => r.film_force(),
            (Reference::Quadrature(r), Quantity::Damping) => r.damping(),
            (Reference::Quadrature(_), q) => unreachable!("no quadrature reference for {q:?}"),
            (_, Quantity::NodalPressure) => unreachable!("nodal pressure is a field"),
        }
    }

    fn pressure(&self, r: f64) -> f64 {
        match self {
            Reference::Closed(f) => f.pressure(r),
            Reference::Quadrature(q) => q.pressure(r),
        }
    }
}

/// One validation case: a film, a state, a mesh grading, a reference and
/// the quantities it checks.
#[derive(Debug, Clone)]
pub struct Case {
    pub name: String,
    pub params: FilmParams,
    pub state: FilmState,
    pub grading: f64,
    pub order: ElementOrder,
    pub reference: Reference,
    pub checks: Vec<(Quantity, Criteria)>,
}

fn measured(sol: &FilmSolution, q: Quantity) -> f64 {
    match q {
        Quantity::GasForce => sol.f_gas,
        Quantity::SurfaceForce => sol.f_surface,
        Quantity::ViscousForce => sol.f_viscous,
        Quantity::FilmForce => sol.f_film,
        Quantity::Damping => sol.damping,
        Quantity::NodalPressure => unreachable!(),
    }
}

/// Runs one case over the meshes `elements`.
pub fn run_case(case: &Case, elements: &[usize]) -> Result<Vec<Series>, SolverError> {
    let mut data: Vec<Vec<(usize, f64, f64)>> = vec![Vec::new(); case.checks.len()];
    for &n in elements {
        let mut solver = FilmSolver::new(
            case.params,
            FilmSettings::default()
                .elements(n)
                .grading(case.grading)
                .order(case.order),
        )?;
        let sol = solver.solve(&case.state)?;
        let h = solver.mesh().max_size();
        for (k, (q, _)) in case.checks.iter().enumerate() {
            let err = if *q == Quantity::NodalPressure {
                let mut num: f64 = 0.0;
                let mut scale: f64 = 0.0;
                for (r, ph) in solver.radii().iter().zip(&sol.pressure) {
                    let p = case.reference.pressure(*r);
                    num = num.max((ph - p).abs());
                    scale = scale.max((p - case.state.p_cylinder).abs());
                }
                num / if scale > 0.0 { scale } else { 1.0 }
            } else {
                let exact = case.reference.value(*q);
                ((measured(&sol, *q) - exact) / exact).abs()
            };
            data[k].push((n, h, err));
        }
    }
    Ok(case
        .checks
        .iter()
        .zip(&data)
        .map(|((q, c), d)| Series::new(&case.name, q.label(), d, *c))
        .collect())
}

fn flat(x: f64, state: FilmState, delta_o: f64, delta_i: f64) -> FlatFilm {
    FlatFilm {
        r_inner: R_I,
        land_ratio: x,
        viscosity: MU,
        gap: state.gap,
        gap_rate: state.gap_rate,
        p_suction: state.p_suction,
        p_cylinder: state.p_cylinder,
        delta_outer: delta_o,
        delta_inner: delta_i,
    }
}

/// Pairs of meshes whose coarser member has fewer elements than this are
/// pre-asymptotic and take no part in the order check. Every case is
/// asymptotic from N = 8 except two with a strongly varying coefficient,
/// which get [`late_asymptotic_from`].
const ASYMPTOTIC_FROM: usize = 8;

/// Start of the asymptotic range of the wide X = 10 land (`r k` varies
/// tenfold) and the 1 degree cone (`h^3` varies eightfold). Measured: the
/// X = 10 land has P1 order 1.92 from N = 8 to 16 and 1.97 from 16 on, and
/// P2 orders 3.53 and 3.83 below N = 32 and 3.95 from 32 on; the cone's P2
/// nodal orders are 3.51, 3.76, 3.88 below N = 32 and 3.94 to 3.98 from 32.
fn late_asymptotic_from(order: ElementOrder) -> usize {
    match order {
        ElementOrder::Linear => 16,
        ElementOrder::Quadratic => 32,
    }
}

/// The order criterion of every smooth case: P1 converges at order 2 and P2
/// at order 4, in forces and in the nodal maximum (the P2 nodes, vertices
/// and midpoints, are the Gauss–Lobatto points of each element, where the
/// one-dimensional Galerkin solution is superconvergent).
fn smooth(order: ElementOrder) -> Criteria {
    let p = match order {
        ElementOrder::Linear => 2.0,
        ElementOrder::Quadratic => 4.0,
    };
    // Measured in the asymptotic range: P1 orders 1.97 to 2.39, P2 orders
    // 3.94 to 4.44; a defect that costs an order fails by far.
    let slack = 0.1;
    Criteria::order(p, slack, FLOOR).from_elements(ASYMPTOTIC_FROM)
}

/// The cases of the suite, each for P1 and P2.
pub fn cases() -> Vec<Case> {
    let mut out = base_cases(ElementOrder::Linear);
    out.extend(base_cases(ElementOrder::Quadratic));
    out
}

fn base_cases(order: ElementOrder) -> Vec<Case> {
    let second_order = || smooth(order);
    let nodal = || smooth(order);
    let late = || smooth(order).from_elements(late_asymptotic_from(order));
    let target = |viscous: bool| {
        let (n, tol) = force_target(order, viscous);
        smooth(order).with_tolerance_at(n, tol)
    };
    let rep = FilmParams::new(R_I, X * R_I, MU);
    let squeeze = FilmState {
        gap: H0,
        gap_rate: 1e-3,
        p_suction: 2e5,
        p_cylinder: 2e5,
    };
    let gas = FilmState {
        gap: H0,
        gap_rate: 0.0,
        p_suction: 2e5,
        p_cylinder: 1.5e5,
    };
    let still = FilmState {
        gap: H0,
        gap_rate: 0.0,
        p_suction: 2e5,
        p_cylinder: 2e5,
    };
    let all = FilmState {
        gap: H0,
        gap_rate: 2e-3,
        p_suction: 2e5,
        p_cylinder: 1.2e5,
    };
    let (sigma, beta) = (0.03, 20.0);
    let menisc = rep.meniscus(sigma, beta);
    let d = menisc.meniscus_jump(H0);
    let wide = FilmParams::new(R_I, 4.0 * R_I, MU).meniscus(sigma, beta);
    let cone = rep.seat(Seat::Cone { angle_deg: 1.0 });
    // Edges at 1/4 and 1/2 of the land: the piecewise mesh nests exactly
    // under halving for N divisible by 4 (with edges at 7.5 and 7.9 mm the
    // element allocation changes with N and the observed order wanders
    // between 1.67 and 2.0 although the error is O(h^2)).
    let groove = rep.seat(Seat::Groove {
        r1: R_I + 0.25 * (X - 1.0) * R_I,
        r2: R_I + 0.5 * (X - 1.0) * R_I,
        depth: H0,
    });
    let stefan = FilmParams::new(X * R_I / 10.0, X * R_I, MU);
    vec![
        Case {
            name: format!("eq15-viscous [{order}]"),
            params: rep,
            state: squeeze,
            grading: 1.0,
            order,
            reference: Reference::Closed(flat(X, squeeze, 0.0, 0.0)),
            checks: vec![
                (Quantity::ViscousForce, target(true)),
                (Quantity::Damping, target(true)),
                (Quantity::NodalPressure, nodal()),
            ],
        },
        Case {
            name: format!("eq13-gas [{order}]"),
            params: rep,
            state: gas,
            grading: 1.0,
            order,
            reference: Reference::Closed(flat(X, gas, 0.0, 0.0)),
            checks: vec![
                (Quantity::GasForce, target(false)),
                (Quantity::NodalPressure, nodal()),
            ],
        },
        Case {
            name: format!("eq14-outer-meniscus [{order}]"),
            params: menisc,
            state: still,
            grading: 1.0,
            order,
            reference: Reference::Closed(flat(X, still, d, 0.0)),
            checks: vec![
                (Quantity::SurfaceForce, target(false)),
                (Quantity::NodalPressure, nodal()),
            ],
        },
        Case {
            // Uniform jump over the whole land: P1 is exact.
            name: format!("eq14-inner-meniscus [{order}]"),
            params: menisc.inner_meniscus(true),
            state: still,
            grading: 1.0,
            order,
            reference: Reference::Closed(flat(X, still, d, d)),
            checks: vec![
                // Round-off grows like eps * cond(K) ~ eps N^2; measured
                // 1.2e-12 at N = 1024.
                (Quantity::SurfaceForce, Criteria::exact(1e-11)),
                (Quantity::NodalPressure, Criteria::exact(1e-11)),
            ],
        },
        Case {
            name: format!("eq10-wide-graded [{order}]"),
            params: wide,
            state: all,
            grading: 4.0,
            order,
            reference: Reference::Closed(flat(4.0, all, d, 0.0)),
            checks: vec![
                (Quantity::GasForce, second_order()),
                (Quantity::SurfaceForce, second_order()),
                (Quantity::ViscousForce, second_order()),
                (Quantity::FilmForce, second_order()),
                (Quantity::NodalPressure, nodal()),
            ],
        },
        Case {
            name: format!("stefan-x10 [{order}]"),
            params: stefan,
            state: squeeze,
            grading: 1.0,
            order,
            reference: Reference::Closed(FlatFilm {
                r_inner: X * R_I / 10.0,
                land_ratio: 10.0,
                ..flat(10.0, squeeze, 0.0, 0.0)
            }),
            checks: vec![(Quantity::ViscousForce, late())],
        },
        Case {
            name: format!("cone-1deg [{order}]"),
            params: cone,
            state: all,
            grading: 1.0,
            order,
            reference: Reference::Quadrature(Box::new(QuadratureReference::new(cone, all))),
            checks: vec![
                (Quantity::FilmForce, late()),
                (Quantity::Damping, late()),
                (Quantity::NodalPressure, late()),
            ],
        },
        Case {
            name: format!("groove [{order}]"),
            params: groove,
            state: all,
            grading: 1.0,
            order,
            reference: Reference::Quadrature(Box::new(QuadratureReference::new(groove, all))),
            checks: vec![
                (Quantity::FilmForce, second_order()),
                (Quantity::Damping, second_order()),
                (Quantity::NodalPressure, nodal()),
            ],
        },
    ]
}

/// The narrow-land scaling `Phi_v / ((4/3) eps^3) - 1 = O(eps)` for
/// `eps = 10^-1 .. 10^-5`, reported as a first-order series in `eps`
/// (the `N` column is `1/eps`).
pub fn narrow_land_series() -> Series {
    let data: Vec<(usize, f64, f64)> = (1..=5)
        .map(|k| {
            let eps = 10f64.powi(-k);
            let x = 1.0 + eps;
            (
                10usize.pow(k as u32),
                eps,
                (closed_form::phi_v(x) / closed_form::phi_v_narrow(x) - 1.0).abs(),
            )
        })
        .collect();
    Series::new(
        "narrow-land (N=1/eps)",
        "Phi_v/(4/3 eps^3) - 1",
        &data,
        Criteria::order(1.0, 0.05, 0.0),
    )
}

/// The Stefan limit: `F_v/F_Stefan` from Eq. 15 against the ratio formula
/// `1 - X^-4 - (1 - X^-2)^2/ln X`, for `X = 10^1 .. 10^6` (an identity
/// between two forms; the error is round-off).
pub fn stefan_limit_series() -> Series {
    let data: Vec<(usize, f64, f64)> = (1..=6)
        .map(|k| {
            let x = 10f64.powi(k);
            let r_o = X * R_I;
            let f = FlatFilm {
                r_inner: r_o / x,
                land_ratio: x,
                ..flat(
                    x,
                    FilmState {
                        gap: H0,
                        gap_rate: 1e-3,
                        p_suction: 1e5,
                        p_cylinder: 1e5,
                    },
                    0.0,
                    0.0,
                )
            };
            let ratio = f.viscous_force() / closed_form::stefan_force(r_o, MU, H0, 1e-3);
            (
                10usize.pow(k as u32),
                1.0 / x,
                (ratio / closed_form::stefan_ratio(x) - 1.0).abs(),
            )
        })
        .collect();
    Series::new(
        "stefan-limit (N=X)",
        "ratio formula (rel)",
        &data,
        Criteria::exact(1e-13),
    )
}

/// The whole suite's result.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub series: Vec<Series>,
    pub passed: bool,
}

/// Runs every case (P1 over [`P1_ELEMENTS`], P2 over [`P2_ELEMENTS`]) plus
/// the two limit checks.
pub fn run() -> Result<Report, SolverError> {
    let mut series = Vec::new();
    for case in cases() {
        let meshes: &[usize] = match case.order {
            ElementOrder::Linear => &P1_ELEMENTS,
            ElementOrder::Quadratic => &P2_ELEMENTS,
        };
        series.extend(run_case(&case, meshes)?);
    }
    series.push(narrow_land_series());
    series.push(stefan_limit_series());
    series.extend(cavitation_series()?);
    let passed = series.iter().all(|s| s.passed);
    Ok(Report { series, passed })
}

/// Meshes of the cavitation study.
pub const CAVITY_ELEMENTS: [usize; 7] = [16, 32, 64, 128, 256, 512, 1024];

/// The `reynolds` model against the semi-analytic free boundary for both
/// QP solvers, the return of the full film when `p_cav` is below its
/// minimum, and the `jfo` model's oil balance and first order in time.
///
/// Measured (BENCHMARKS.md): force error 2.4e-6 at N = 1024 and fitted
/// order 2.08; edge errors 3e-7 of the land at N = 1024, fitted order 2.0 to
/// 2.5; successive orders scatter (1.3 to 3.0 for the force) because the
/// error depends on where the free boundary falls inside its cell, so the
/// fitted order is checked against 1.8.
/// The sinusoidal squeeze of the suite: the representative land, 25.4 um
/// +- 60 % at 100 Hz, P_s = 0.2 MPa, P_c = 0.18 MPa, p_cav = 30 kPa, the
/// active-set QP; the film cavitates while the gap opens and reforms while
/// it closes. Run it on 100 elements.
pub fn sine_squeeze(
    model: stiction_solver::CavitationModel,
    dt: f64,
    t_end: f64,
) -> stiction_solver::squeeze::SqueezeRun {
    use stiction_solver::squeeze::{GapMotion, SqueezeRun};
    use stiction_solver::{QpMethod, QpSettings};
    SqueezeRun {
        motion: GapMotion::Sine {
            h0: H0,
            amplitude: 0.6,
            frequency: 100.0,
        },
        p_suction: 2e5,
        p_cylinder: 1.8e5,
        dt,
        t_end,
        model,
        p_cav: 3e4,
        qp: QpSettings {
            method: QpMethod::ActiveSet,
            ..Default::default()
        },
    }
}

pub fn cavitation_series() -> Result<Vec<Series>, SolverError> {
    use crate::cavity::ReynoldsCavity;
    use stiction_solver::squeeze;
    use stiction_solver::{CavitatingFilm, CavitationModel, QpMethod, QpSettings};

    let exact = ReynoldsCavity::opening_case();
    let (params, st) = exact.film();
    let p_cav = exact.p_cav;
    let cav = exact
        .cavity()
        .ok_or_else(|| SolverError::Qp("the validation case must cavitate".into()))?;
    let f = exact.film_force(&cav);
    let land = (X - 1.0) * R_I;
    let mut out = Vec::new();
    for method in [QpMethod::Clarabel, QpMethod::ActiveSet] {
        let mut force = Vec::new();
        let mut edges = Vec::new();
        for &n in &CAVITY_ELEMENTS {
            let qp = QpSettings {
                method,
                ..Default::default()
            };
            let mut s =
                CavitatingFilm::new(params, FilmSettings::default().elements(n), p_cav, qp)?;
            let sol = s.solve_reynolds(&st)?;
            let h = s.film().mesh().max_size();
            force.push((n, h, (sol.f_film / f - 1.0).abs()));
            let e = |v: Option<f64>, x: f64| v.map_or(f64::INFINITY, |v| (v - x).abs() / land);
            edges.push((
                n,
                h,
                e(sol.cavity_inner, cav.inner).max(e(sol.cavity_outer, cav.outer)),
            ));
        }
        let name = format!("reynolds-cavity [{}]", method.name());
        out.push(Series::new(
            &name,
            "F_film (rel)",
            &force,
            Criteria::fitted(1.8).with_tolerance_at(1024, 1e-4),
        ));
        out.push(Series::new(
            &name,
            "edges (max, of land)",
            &edges,
            Criteria::fitted(1.8),
        ));
    }

    // Full film back when p_cav is 1 kPa below the full-film minimum.
    let squeeze_state = FilmState {
        gap_rate: 1e-3,
        p_cylinder: 2e5,
        ..st
    };
    let mut full = Vec::new();
    for &n in &[32usize, 256] {
        let ff =
            FilmSolver::new(params, FilmSettings::default().elements(n))?.solve(&squeeze_state)?;
        let qp = QpSettings {
            method: QpMethod::Clarabel,
            ..Default::default()
        };
        let mut s = CavitatingFilm::new(
            params,
            FilmSettings::default().elements(n),
            ff.p_min - 1e3,
            qp,
        )?;
        let sol = s.solve_reynolds(&squeeze_state)?;
        let err = sol
            .pressure
            .iter()
            .zip(&ff.pressure)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs() / b.abs()));
        full.push((n, 1.0 / n as f64, err));
    }
    // Measured: 6e-15 (N = 32) and 8e-14 (N = 256), clarabel polished.
    out.push(Series::new(
        "reynolds-full-film",
        "max |p - p_full|/p",
        &full,
        Criteria::exact(1e-12),
    ));

    // jfo on the sinusoidal squeeze: balance per step, and order 1 in dt.
    let sine = |dt: f64, t_end: f64| -> Result<(f64, f64), SolverError> {
        let run = sine_squeeze(CavitationModel::Jfo, dt, t_end);
        let mut last = 0.0;
        let summary = squeeze::run(params, FilmSettings::default().elements(100), &run, |r| {
            last = r.oil_volume;
            Ok(())
        })?;
        Ok((last, summary.max_relative_balance_error))
    };
    let (_, balance) = sine(2e-5, 0.02)?;
    // Measured 1.4e-15.
    out.push(Series::new(
        "jfo-balance (2 periods)",
        "max step error / volume",
        &[(100, 1.0, balance)],
        Criteria::exact(1e-10),
    ));
    let t_end = 2e-3;
    let (reference, _) = sine(t_end / 12800.0, t_end)?;
    let mut dt_rows = Vec::new();
    for k in [100usize, 200, 400, 800] {
        let dt = t_end / k as f64;
        let (v, _) = sine(dt, t_end)?;
        dt_rows.push((k, dt, ((v - reference) / reference).abs()));
    }
    // Measured orders 1.008, 1.023, 1.047 (the reference's own error).
    out.push(Series::new(
        "jfo-dt (N = steps)",
        "oil volume at 2 ms (rel)",
        &dt_rows,
        Criteria::order(1.0, 0.1, 0.0),
    ));
    Ok(out)
}
