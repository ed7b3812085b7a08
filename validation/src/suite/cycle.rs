//! The compressor cycle (docs/model.md, the compressor cycle): the energy
//! and mass balances of every cycle, the residual falling cycle by cycle,
//! cycle 0's suction stroke against the stroke of `stiction run`, the ideal
//! limits approached as the suction valve's port and spring grow with no
//! film and an ideal discharge, and the squeeze closed form on a flat seat.
//!
//! The rows of these series are indexed by what varies in the table's `N`
//! column: the cycle, `-log10 rtol`, the size factor.

use stiction_solver::case::Case;
use stiction_solver::cycle::CycleRun;
use stiction_solver::film::{FilmSolver, FilmState};
use stiction_solver::stroke::Simulation;
use stiction_solver::SolverError;

use crate::closed_form_film::film_for_case;
use crate::convergence::{Criteria, Series};
use crate::cycle_run::run_cycle;

use crate::cycle_run::quiet_case as case;

/// A case's cycle, which must not fail.
fn cycle(c: &Case) -> Result<CycleRun, SolverError> {
    let o = run_cycle(c, &mut |_, _| {})?;
    match o.error {
        Some(e) => Err(e),
        None => Ok(o.run),
    }
}

/// Every series of the cycle.
pub fn cycle_series() -> Result<Vec<Series>, SolverError> {
    let default = cycle(&case(&[])?)?;
    let mut out = balances(&default);
    out.push(energy_against_tolerance()?);
    out.push(cycle0_against_run(&default)?);
    out.extend(ideal_limits()?);
    out.push(squeeze_closed_form()?);
    Ok(out)
}

/// The energy balance and the conservation of mass every cycle, the mass
/// balance at periodic steady state and the residual's fall (measured:
/// energy 4.7e-8, conservation 5e-14, `|M_s - M_d|/M_cl` 6.9e-6 at the
/// residual 6.9e-6, residuals falling by 0.03–0.11 a cycle).
fn balances(run: &CycleRun) -> Vec<Series> {
    let rows =
        |f: &dyn Fn(&stiction_solver::cycle::CycleMetrics) -> f64| -> Vec<(usize, f64, f64)> {
            run.cycles.iter().map(|m| (m.cycle, 1.0, f(m))).collect()
        };
    let last = run.cycles.last().map_or(1.0, |m| m.mass_imbalance.abs());
    let residuals: Vec<(usize, f64, f64)> = run
        .cycles
        .iter()
        .skip(1)
        .map(|m| (m.cycle, 0.5f64.powi(m.cycle as i32), m.residual))
        .collect();
    vec![
        Series::new(
            "cycle-energy-balance",
            "|W_i - (H_out - H_in + U_end - U_start)| / (H_in + H_out), default cycle",
            &rows(&|m| m.energy_balance_error),
            Criteria::exact(1e-6),
        ),
        Series::new(
            "cycle-mass-conservation",
            "|M_end - M_start - (M_s - M_d)| / M_cl, default cycle",
            &rows(&|m| m.mass_balance_error),
            Criteria::exact(1e-12),
        ),
        Series::new(
            "cycle-mass-balance-pss",
            "|M_s - M_d| / M_cl of the periodic cycle (<= cycle.tolerance)",
            &[(run.cycles.len(), 1.0, last)],
            Criteria::exact(1e-5),
        ),
        Series::new(
            "cycle-residual",
            "residual by cycle (h = 2^-k: order = log2 of the fall per cycle)",
            &residuals,
            Criteria::fitted(2.0),
        ),
    ]
}

/// The energy balance against `run.rtol` (an integration error only: it
/// falls with the tolerance, irregularly: measured 9.6e-7, 5.1e-8, 1.6e-8,
/// 3.6e-10 at 1e-5, 1e-6, 1e-8, 1e-10, a fitted order 0.6 in rtol).
fn energy_against_tolerance() -> Result<Series, SolverError> {
    let mut data = Vec::new();
    for rtol in [1e-5f64, 1e-6, 1e-8, 1e-10] {
        let c = case(&[
            &format!("run.rtol={rtol:e}"),
            "cycle.tolerance=1e-3",
            "cycle.max_cycles=3",
        ])?;
        let r = cycle(&c)?;
        let worst = r
            .cycles
            .iter()
            .map(|m| m.energy_balance_error)
            .fold(0.0, f64::max);
        data.push(((-rtol.log10()).round() as usize, rtol, worst));
    }
    Ok(Series::new(
        "cycle-energy-rtol",
        "energy balance error against run.rtol (h = rtol)",
        &data,
        Criteria::fitted(0.5),
    ))
}

/// Cycle 0's suction stroke against `stiction run` to 360 deg: lift-off,
/// rupture, first impact and closing (deg) and the impacts, bit for bit.
fn cycle0_against_run(run: &CycleRun) -> Result<Series, SolverError> {
    let mut c = case(&["run.end_deg=360"])?;
    c.run.output = "none".into();
    let mut film = film_for_case(&c)?
        .ok_or_else(|| SolverError::Case("the default case has a film".into()))?;
    let s = Simulation::from_case(&c, Some(film.as_mut()))?.run(|_| Ok(()), |_, _| Ok(()))?;
    let m = run
        .cycles
        .first()
        .ok_or_else(|| SolverError::Case("no cycle ran".into()))?
        .suction;
    let d = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => (a - b).abs(),
        _ => f64::INFINITY,
    };
    let data = [
        (0, 1.0, d(m.lift_off_deg, s.lift_off_deg)),
        (1, 1.0, d(m.rupture_deg, s.rupture_deg)),
        (2, 1.0, d(m.closing_deg, s.closing_deg)),
        (
            3,
            1.0,
            m.impacts
                .map_or(f64::INFINITY, |n| n.abs_diff(s.impacts) as f64),
        ),
    ];
    Ok(Series::new(
        "cycle0-run",
        "cycle 0 against run: lift-off, rupture, closing (deg), impacts",
        &data,
        Criteria::exact(0.0),
    ))
}

/// With no film, an ideal discharge and the suction valve's port radius,
/// spring and stop scaled by `f` (`R_i f`, `k_1 f^2`, `h_s f`), the
/// volumetric efficiency and the indicated work approach the ideal cycle's
/// (measured: eta_v -6.8, -2.8, -1.6, -1.0 %, W_i 19, 7.6, 5.1, 3.3 % at
/// f = 1, 2, 4, 8; the closing after BDC, shortening, remains).
fn ideal_limits() -> Result<Vec<Series>, SolverError> {
    let (mut eta, mut work) = (Vec::new(), Vec::new());
    for f in [1.0f64, 2.0, 4.0, 8.0] {
        let c = case(&[
            "film.viscosity_cst=0",
            "discharge_valve.kind=ideal",
            &format!("valve.port_radius_m={:e}", 7e-3 * f),
            &format!("valve.k1_n_m={:e}", 5000.0 * f * f),
            &format!("valve.stop_height_m={:e}", 1.5e-3 * f),
        ])?;
        let r = cycle(&c)?;
        let m = r
            .cycles
            .last()
            .ok_or_else(|| SolverError::Case("no cycle ran".into()))?;
        let n = f as usize;
        let e = (m.volumetric_efficiency / r.ideal_volumetric_efficiency - 1.0).abs();
        eta.push((n, 1.0 / f, e));
        work.push((n, 1.0 / f, (m.indicated_work / r.ideal_work - 1.0).abs()));
    }
    Ok(vec![
        Series::new(
            "cycle-ideal-eta",
            "|eta_v / (1 - alpha ((P_d/P_s)^(1/n) - 1)) - 1|, port x f (h = 1/f)",
            &eta,
            Criteria::fitted(0.6).with_tolerance_at(8, 0.015),
        ),
        Series::new(
            "cycle-ideal-work",
            "|W_i / W_ideal - 1|, port x f (h = 1/f)",
            &work,
            Criteria::fitted(0.5).with_tolerance_at(8, 0.04),
        ),
    ])
}

/// The discharge valve landing on its squeezed film and lifting off again
/// in the periodic cycle (reynolds, flat seat): `h^-2 = h_0^-2 + (2/K')
/// integral W dt` from landing to lift-off with `c(h) = K'/h^3` of the same
/// FEM film; `W` the net closing force of the rows, integrated by the
/// trapezoid rule on a 0.01 degree grid (measured 2.0e-8).
fn squeeze_closed_form() -> Result<Series, SolverError> {
    let mut c = case(&[
        "cycle.film_reform=squeeze",
        "film.cavitation=reynolds",
        "film.qp=active-set",
        "cycle.max_cycles=2",
        "cycle.tolerance=1e-3",
        "run.output=grid",
        "run.output_step_deg=0.01",
    ])?;
    c.run.profile_angles_deg.clear();
    let r = cycle(&c)?;
    let d = c.discharge_view()?;
    let (params, settings) = d.film()?;
    let h0 = d.film.initial_thickness_m;
    let k_prime = FilmSolver::new(params, settings)?
        .solve(&FilmState::new(h0, 0.0, 1e5, 1e5))?
        .damping
        * h0.powi(3);
    let m = r
        .cycles
        .last()
        .ok_or_else(|| SolverError::Case("no cycle ran".into()))?;
    let h_lift = m
        .discharge
        .film_thickness_at_lift_off_m
        .ok_or_else(|| SolverError::Case("the discharge valve did not lift off".into()))?;
    // From the landing (the first row on the re-formed film after the
    // ruptured ones) to the lift-off (the row at the lift-off event: the
    // gap the summary reports).
    let rows = &r.rows;
    let land = (1..rows.len())
        .find(|&k| rows[k].valves[1].film_intact && !rows[k - 1].valves[1].film_intact)
        .ok_or_else(|| SolverError::Case("no landing in the last cycle".into()))?;
    let lift = rows
        .iter()
        .skip(land)
        .position(|row| row.valves[1].film_gap == h_lift)
        .map(|k| land + k)
        .ok_or_else(|| SolverError::Case("no lift-off row".into()))?;
    let preload = c.discharge_valve.preload_n;
    let w = |k: usize| {
        let v = &rows[k].valves[1];
        v.f_spring + preload - v.f_gas - v.f_surface
    };
    let impulse: f64 = (land + 1..=lift)
        .map(|k| 0.5 * (w(k) + w(k - 1)) * (rows[k].t - rows[k - 1].t))
        .sum();
    let predicted = h0.powi(-2) + 2.0 * impulse / k_prime;
    let error = (h_lift.powi(-2) / predicted - 1.0).abs();
    Ok(Series::new(
        "squeeze-closed-form",
        "|h_lift^-2 / (h_0^-2 + (2/K') integral W dt) - 1|, discharge valve",
        &[(1, 1.0, error)],
        Criteria::exact(1e-6),
    ))
}
