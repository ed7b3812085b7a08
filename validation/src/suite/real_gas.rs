//! Real refrigerants and the oil (docs/model.md, real refrigerants and the
//! oil's viscosity): the ASTM D341 line of a POE 32, Yokozeki's rule at
//! its ends, nitrogen at low pressure against the perfect gas, the
//! entropy of an R404A stroke's closed phases, and the energy balance of
//! the R404A cycle.

use stiction_solver::film::oil::{yokozeki, Walther, CELSIUS_ZERO_K};
use stiction_solver::gas::real::RealGas;
use stiction_solver::stroke::{Record, Simulation, Summary};
use stiction_solver::SolverError;

use crate::closed_form_film::film_for_case;
use crate::convergence::{Criteria, Series};
use crate::cycle_run::{quiet_case, run_cycle, CycleOutcome};

/// Every series of the real gas and the oil.
pub fn real_gas_series() -> Result<Vec<Series>, SolverError> {
    let mut out = vec![d341_vector()?, mixture_ends()];
    out.extend(nitrogen_against_perfect()?);
    out.push(closed_phase_entropy()?);
    out.push(r404a_cycle_energy()?);
    Ok(out)
}

/// The POE 32's Walther line (32 and 5.4 cSt at 40 and 100 C): A =
/// 9.53082, B = 3.74658, 8.533 cSt at 80 C and 2291 cSt at -20 C, each
/// error in half-units of the value's last digit (1: the value rounds to
/// what is published).
fn d341_vector() -> Result<Series, SolverError> {
    let w = Walther::from_data_sheet(32.0, 5.4)?;
    let off = |a: f64, published: f64, unit: f64| (a - published).abs() / (0.5 * unit);
    let data = [
        (0, 1.0, off(w.a, 9.53082, 1e-5)),
        (1, 1.0, off(w.b, 3.74658, 1e-5)),
        (2, 1.0, off(w.nu(80.0 + CELSIUS_ZERO_K), 8.533, 1e-3)),
        (3, 1.0, off(w.nu(-20.0 + CELSIUS_ZERO_K), 2291.0, 1.0)),
    ];
    Ok(Series::new(
        "oil-astm-d341",
        "POE 32: A, B, nu(80 C), nu(-20 C) (N: which), error in half-units of the last digit",
        &data,
        Criteria::exact(1.0),
    ))
}

/// Yokozeki's rule returns the oil at w = 0 and the refrigerant at w = 1.
fn mixture_ends() -> Series {
    let (mu_o, mu_r) = (2.2, 2.313e-4);
    let data = [
        (
            0,
            1.0,
            (yokozeki(mu_o, mu_r, 0.0, 0.570, 0.0976) / mu_o - 1.0).abs(),
        ),
        (
            1,
            1.0,
            (yokozeki(mu_o, mu_r, 1.0, 0.570, 0.0976) / mu_r - 1.0).abs(),
        ),
    ];
    Series::new(
        "oil-mixture-ends",
        "Yokozeki's rule at w = 0 (the oil) and w = 1 (the refrigerant), relative error",
        &data,
        Criteria::exact(1e-14),
    )
}

/// The stroke of the default case with `sets`, its rows on the grid when
/// `rows`.
pub(super) fn stroke(sets: &[&str], rows: bool) -> Result<(Summary, Vec<Record>), SolverError> {
    let mut c = quiet_case(sets)?;
    if rows {
        c.run.output = "grid".into();
    }
    let mut film = film_for_case(&c)?
        .ok_or_else(|| SolverError::Case("the default case has a film".into()))?;
    let mut out = Vec::new();
    let s = Simulation::from_case(&c, Some(film.as_mut()))?.run(
        |r| {
            out.push(*r);
            Ok(())
        },
        |_, _| Ok(()),
    )?;
    Ok((s, out))
}

/// Nitrogen between 1 and 5 bar at 300 K against the perfect gas with R_g
/// = 296.8 and n = kappa(P_s, T_s) = 1.4012: relative differences of the
/// pressures, masses, the peak velocity and spring force and the loss
/// (below 1e-3), and of the angles in degrees (measured 0.0155 to 0.028:
/// kappa falls from 1.4012 to 1.3957 between 300 and 474 K).
fn nitrogen_against_perfect() -> Result<Vec<Series>, SolverError> {
    let common = [
        "compressor.suction_pressure_pa=1e5",
        "compressor.discharge_pressure_pa=5e5",
        "compressor.suction_temperature_k=300",
    ];
    let with = |more: &[&str]| -> Result<Summary, SolverError> {
        let mut s = common.to_vec();
        s.extend_from_slice(more);
        Ok(stroke(&s, false)?.0)
    };
    let r = with(&["gas.model=coolprop", "gas.fluid=Nitrogen"])?;
    let p = with(&[
        "compressor.gas_constant_j_kg_k=296.8",
        "compressor.polytropic_exponent=1.4012",
    ])?;
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    let opt = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => (a - b).abs(),
        _ => f64::INFINITY,
    };
    let bdc = |s: &Summary| s.cylinder_pressure_at_bdc.unwrap_or(f64::NAN);
    let values = [
        (
            0,
            1.0,
            rel(r.min_cylinder_pressure, p.min_cylinder_pressure),
        ),
        (1, 1.0, rel(bdc(&r), bdc(&p))),
        (2, 1.0, rel(r.clearance_mass, p.clearance_mass)),
        (3, 1.0, rel(r.inducted_mass, p.inducted_mass)),
        (
            4,
            1.0,
            rel(r.max_velocity_first_opening, p.max_velocity_first_opening),
        ),
        (5, 1.0, rel(r.max_spring_force, p.max_spring_force)),
        (6, 1.0, rel(r.suction_loss, p.suction_loss)),
    ];
    let angles = [
        (0, 1.0, (r.ideal_opening_deg - p.ideal_opening_deg).abs()),
        (1, 1.0, opt(r.lift_off_deg, p.lift_off_deg)),
        (2, 1.0, opt(r.rupture_deg, p.rupture_deg)),
        (3, 1.0, opt(r.first_impact_deg, p.first_impact_deg)),
        (4, 1.0, opt(r.closing_deg, p.closing_deg)),
    ];
    Ok(vec![
        Series::new(
            "nitrogen-values",
            "N2 at 1-5 bar, 300 K vs perfect gas: min P, P(BDC), M_cl, M_ind, peak v, peak F_k, \
             loss (N), relative",
            &values,
            Criteria::exact(1e-3),
        ),
        Series::new(
            "nitrogen-angles",
            "N2 vs perfect gas: ideal opening, lift-off, rupture, first impact, closing (N), deg",
            &angles,
            Criteria::exact(0.03),
        ),
    ])
}

/// The entropy of the rows of an R404A stroke while the cylinder is
/// sealed (the film intact), against the suction entropy `s_s` of the
/// discharge plenum's isentrope, relative (exact law: round-off).
fn closed_phase_entropy() -> Result<Series, SolverError> {
    let (_, rows) = stroke(&["gas.model=coolprop"], true)?;
    let c = quiet_case(&[])?.compressor()?;
    let mut gas = RealGas::new("R404A", "HEOS")?;
    let s_s = gas.at_p_t(c.p_suction, c.t_suction)?.s;
    let mut worst: f64 = 0.0;
    for r in rows.iter().filter(|r| r.film_intact) {
        let v = c.volume(r.crank_deg.to_radians());
        let g = gas.at_rho_t(r.m_cyl / v, r.t_cyl)?;
        worst = worst.max((g.s / s_s - 1.0).abs());
    }
    Ok(Series::new(
        "r404a-closed-entropy",
        "R404A stroke: max |s - s_s| / s_s over the sealed rows",
        &[(rows.len(), 1.0, worst)],
        Criteria::exact(1e-12),
    ))
}

/// The energy balance of every cycle of the default cycle with R404A.
fn r404a_cycle_energy() -> Result<Series, SolverError> {
    let o = run_cycle(&quiet_case(&["gas.model=coolprop"])?, &mut |_, _| {})?;
    energy_balance(
        o,
        "r404a-cycle-energy-balance",
        "R404A cycle: |W_i - (H_out - H_in + dU)| / (H_in + H_out) by cycle",
    )
}

/// The energy balance of each cycle of `o`, below 1e-6.
pub(super) fn energy_balance(
    o: CycleOutcome,
    case: &str,
    quantity: &str,
) -> Result<Series, SolverError> {
    if let Some(e) = o.error {
        return Err(e);
    }
    let data: Vec<(usize, f64, f64)> = o
        .run
        .cycles
        .iter()
        .map(|m| (m.cycle, 1.0, m.energy_balance_error))
        .collect();
    Ok(Series::new(case, quantity, &data, Criteria::exact(1e-6)))
}
