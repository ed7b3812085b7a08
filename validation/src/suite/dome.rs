//! The vapour dome (docs/model.md, the vapour dome): the cylinder's
//! mixture when a viscous film holds the suction valve shut long enough
//! for the clearance gas to re-expand past the dew line, for the pure
//! R134a (the exact HEM) and the pseudo-pure blend R404A.
//!
//! * the sealed rows keep the suction entropy through the dome;
//! * the first law of the closed mixture, `dP/dv = (dP/dv)_u - P (dP/du)_v`
//!   integrated by RK4 from the dew point, against the isentrope (exact for
//!   a pure fluid; for a blend the lever rule on its glide is not quite
//!   `T ds = du + P dv`: the figure is the model's, not an error);
//! * the dome's entry angle against an independent scan of CoolProp's dew
//!   line (its `(T, Q = 1)` flashes and the slider-crank alone);
//! * the run with the saturation tables against the run with every state
//!   flashed;
//! * the energy balance of a cycle whose first cycle enters the dome.

use stiction_fluid::{Input, Output, State};
use stiction_solver::cylinder::real::RealPlenums;
use stiction_solver::gas::real::RealGas;
use stiction_solver::stroke::{Record, Summary};
use stiction_solver::SolverError;

use crate::convergence::{Criteria, Series};
use crate::cycle_run::{quiet_case, run_cycle};

/// The viscosity that holds the default suction valve shut into the dome
/// (entry at 64.96 deg, rupture at 83.77 deg for R404A), cSt.
pub const DOME_VISCOSITY_CST: &str = "film.viscosity_cst=1200";

/// The two fluids' cases: R404A at the default plenums, R134a from 1.5 bar
/// and 263 K against 5 bar.
fn fluid_case(fluid: &str) -> Vec<&'static str> {
    let mut sets = vec!["gas.model=coolprop", DOME_VISCOSITY_CST];
    if fluid == "R134a" {
        sets.extend([
            "gas.fluid=R134a",
            "compressor.suction_pressure_pa=150000",
            "compressor.suction_temperature_k=263",
        ]);
    }
    sets
}

fn stroke(sets: &[&str]) -> Result<(Summary, Vec<Record>), SolverError> {
    super::real_gas::stroke(sets, true)
}

/// Every series of the dome.
pub fn dome_series() -> Result<Vec<Series>, SolverError> {
    let mut out = Vec::new();
    for fluid in ["R134a", "R404A"] {
        out.push(sealed_entropy(fluid)?);
        out.push(first_law(fluid)?);
        out.push(entry_angle(fluid)?);
    }
    out.push(tables_against_flashes()?);
    out.push(cycle_energy()?);
    Ok(out)
}

/// The sealed rows' entropy from their `(rho, P)` (the mixture's inside
/// the dome) against the suction entropy, relative; N: rows inside.
fn sealed_entropy(fluid: &str) -> Result<Series, SolverError> {
    let sets = fluid_case(fluid);
    let case = quiet_case(&sets)?;
    let c = case.compressor()?;
    let (_, rows) = stroke(&sets)?;
    let mut gas = RealGas::new(fluid, "HEOS")?;
    let s_s = gas.at_p_t(c.p_suction, c.t_suction)?.s;
    let (mut worst, mut inside) = (0.0f64, 0);
    for r in rows.iter().filter(|r| r.film_intact) {
        let v = c.volume(r.crank_deg.to_radians());
        let g = gas.at_rho_p(r.m_cyl / v, r.p_cyl, r.t_cyl)?;
        inside += usize::from(g.two_phase());
        worst = worst.max((g.s / s_s - 1.0).abs());
    }
    Ok(Series::new(
        &format!("dome-sealed-entropy-{fluid}"),
        &format!(
            "{fluid} at 1200 cSt: max |s - s_s|/s_s over the sealed rows (N: rows in the dome)"
        ),
        &[(inside, 1.0, worst)],
        Criteria::exact(1e-12),
    ))
}

/// The closed mixture's first law from the dew point of the suction
/// isentrope to 40 % more volume, 400 RK4 steps in `v`, against the
/// isentrope's pressure there, relative.
fn first_law(fluid: &str) -> Result<Series, SolverError> {
    let case = quiet_case(&fluid_case(fluid))?;
    let c = case.compressor()?;
    let mut gas = RealGas::new(fluid, "HEOS")?;
    let s_s = gas.at_p_t(c.p_suction, c.t_suction)?.s;
    // The dew point of the isentrope: its saturated vapour, by bisection
    // on the density of the gas states (outside the dome, above it).
    let (mut lo, mut hi) = (0.1, gas.at_p_t(c.p_suction, c.t_suction)?.rho);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        // Past the equation of state's limit counts as inside.
        let inside = match gas.on_isentrope(mid, s_s, 250.0) {
            Ok(g) => g.two_phase(),
            Err(SolverError::FluidRange { .. }) => true,
            Err(e) => return Err(e),
        };
        match inside {
            true => lo = mid,
            false => hi = mid,
        }
    }
    let start = gas.on_isentrope(hi, s_s, 250.0)?;
    let (v0, v1) = (1.0 / start.rho, 1.4 / start.rho);
    let steps = 400;
    let h = (v1 - v0) / steps as f64;
    let mut rate = |v: f64, p: f64| -> Result<f64, SolverError> {
        let g = gas
            .mixture_at_rho_p(1.0 / v, p, true)?
            .ok_or_else(|| SolverError::Case(format!("{fluid}: left the dome at v = {v}")))?;
        // (dP/dv)_u = -rho^2 (dP/drho)_u; du/dv = -P.
        Ok(-g.rho * g.rho * g.dp_drho_u - g.p * g.dp_du_rho)
    };
    let mut p = start.p;
    // From the dew point itself (the mixture's side of the kink: a
    // quality within 1e-6 of 1 is taken as the mixture).
    let mut v = v0;
    for _ in 0..steps {
        let k1 = rate(v, p)?;
        let k2 = rate(v + 0.5 * h, p + 0.5 * h * k1)?;
        let k3 = rate(v + 0.5 * h, p + 0.5 * h * k2)?;
        let k4 = rate(v + h, p + h * k3)?;
        p += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        v += h;
    }
    let end = gas.on_isentrope(1.0 / v, s_s, start.t)?;
    let (crit, what) = match fluid {
        // Measured 1.9e-13 (RK4 has converged at 100 steps): CoolProp's
        // saturation obeys Clapeyron to round-off.
        "R134a" => (Criteria::exact(1e-11), "the exact HEM"),
        // Measured 3.57e-5, the same at 100 to 800 steps: the lever rule
        // on the blend's glide.
        _ => (Criteria::exact(1e-4), "the blend's lever rule"),
    };
    Ok(Series::new(
        &format!("dome-first-law-{fluid}"),
        &format!(
            "{fluid}, {what}: closed first law from the dew point to 1.4 v against the isentrope, \
             |dP|/P (N: RK4 steps)"
        ),
        &[(steps, 1.0, (p / end.p - 1.0).abs())],
        crit,
    ))
}

/// The run's `dome_entry_deg` against an independent scan: the dew
/// point `T*` where CoolProp's saturated vapour `(T, Q = 1)` has the
/// suction entropy (bisection on `T`), its density `rho_v(T*)`, and the
/// crank angle where the clearance mass `rho_d V_c` fills `V = M/rho_v`
/// (bisection on the slider-crank), degrees.
fn entry_angle(fluid: &str) -> Result<Series, SolverError> {
    let sets = fluid_case(fluid);
    let case = quiet_case(&sets)?;
    let c = case.compressor()?;
    let (summary, _) = stroke(&sets)?;
    let run = summary
        .dome
        .entry_deg
        .ok_or_else(|| SolverError::Case(format!("{fluid}: the run did not enter the dome")))?;
    let mut gas = RealGas::new(fluid, "HEOS")?;
    let plenums = RealPlenums::new(&mut gas, c.p_suction, c.t_suction, c.p_discharge)?;
    let s_s = plenums.suction.s;
    let mass = plenums.discharge.rho * c.volume(0.0);
    let fail = |e: stiction_fluid::FluidError| SolverError::Case(e.to_string());
    let mut st = State::new(fluid, "HEOS").map_err(fail)?;
    let mut dew = |t: f64| -> Result<(f64, f64), SolverError> {
        st.update(Input::QT, 1.0, t).map_err(fail)?;
        Ok((
            st.get(Output::Smass).map_err(fail)?,
            st.get(Output::Dmass).map_err(fail)?,
        ))
    };
    // s_v(T) falls with T on these fluids' dew lines near 200-250 K.
    let (mut lo, mut hi) = (205.0, 260.0);
    let rising = dew(hi)?.0 > dew(lo)?.0;
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        let above = dew(mid)?.0 > s_s;
        if above == rising {
            hi = mid
        } else {
            lo = mid
        }
    }
    let rho_star = dew(0.5 * (lo + hi))?.1;
    let v_star = mass / rho_star;
    let (mut a, mut b) = (0.0, std::f64::consts::PI);
    for _ in 0..100 {
        let mid = 0.5 * (a + b);
        if c.volume(mid) < v_star {
            a = mid
        } else {
            b = mid
        }
    }
    let scan = (0.5 * (a + b)).to_degrees();
    Ok(Series::new(
        &format!("dome-entry-{fluid}"),
        &format!(
            "{fluid}: dome entry, the run ({run:.6} deg) against the scan of the dew line \
             ({scan:.6} deg), deg"
        ),
        &[(1, 1.0, (run - scan).abs())],
        // The event tolerance and the dew line's interpolation.
        Criteria::exact(1e-5),
    ))
}

/// The R404A run at 1200 cSt with the saturation tables against every
/// state flashed: rupture, dome entry, dome exit, closing (deg), lowest
/// quality and `eta_v` (N: which), absolute.
fn tables_against_flashes() -> Result<Series, SolverError> {
    let with = |on: &str| -> Result<Summary, SolverError> {
        let mut sets = fluid_case("R404A");
        sets.push(on);
        Ok(stroke(&sets)?.0)
    };
    let (a, b) = (
        with("gas.interpolate=true")?,
        with("gas.interpolate=false")?,
    );
    let d = |x: Option<f64>, y: Option<f64>| match (x, y) {
        (Some(x), Some(y)) => (x - y).abs(),
        _ => f64::INFINITY,
    };
    let data = [
        (0, 1.0, d(a.rupture_deg, b.rupture_deg)),
        (1, 1.0, d(a.dome.entry_deg, b.dome.entry_deg)),
        (2, 1.0, d(a.dome.exit_deg, b.dome.exit_deg)),
        (3, 1.0, d(a.closing_deg, b.closing_deg)),
        (4, 1.0, (a.dome.min_quality - b.dome.min_quality).abs()),
        (
            5,
            1.0,
            (a.volumetric_efficiency - b.volumetric_efficiency).abs(),
        ),
    ];
    Ok(Series::new(
        "dome-tables",
        "R404A at 1200 cSt, interpolated against flashed states: rupture, entry, exit, closing \
         (deg), min quality, eta_v (N: which)",
        &data,
        // Measured below 7.2e-10 (the dome's exit).
        Criteria::exact(1e-5),
    ))
}

/// The R404A cycle at 1800 cSt: cycle 0 enters the dome from the
/// isentropic discharge state; the energy balance of every cycle.
fn cycle_energy() -> Result<Series, SolverError> {
    let o = run_cycle(
        &quiet_case(&["gas.model=coolprop", "film.viscosity_cst=1800"])?,
        &mut |_, _| {},
    )?;
    let entered = o
        .run
        .cycles
        .first()
        .is_some_and(|m| m.dome.entry_deg.is_some());
    if o.error.is_none() && !entered {
        return Err(SolverError::Case(
            "the R404A cycle at 1800 cSt no longer enters the dome in cycle 0".into(),
        ));
    }
    super::real_gas::energy_balance(
        o,
        "dome-cycle-energy-balance",
        "R404A cycle at 1800 cSt (cycle 0 through the dome): |W_i - (H_out - H_in + dU)| / \
         (H_in + H_out) by cycle",
    )
}
