//! A case's compressor cycle with the films its keys ask for (the film
//! models of [`crate::closed_form_film::film_for_case`] for both valves),
//! shared by `stiction cycle`, the studies, the Python package, the
//! validation suite and the benchmarks.

use std::time::Instant;

use stiction_solver::case::{Case, DischargeKind};
use stiction_solver::cycle::{Cycle, CycleRun};
use stiction_solver::valve::coupling::FilmForceModel;
use stiction_solver::SolverError;

use crate::closed_form_film::film_for_case;

/// The default case without output rows and profiles, with `--set`
/// overrides: the case the benchmarks, the tests and the suite time and
/// compare.
pub fn quiet_case(sets: &[&str]) -> Result<Case, SolverError> {
    let mut c = Case::default();
    c.run.output = "none".into();
    c.run.profile_angles_deg.clear();
    for s in sets {
        c.set(s)?;
    }
    Ok(c)
}

/// What a cycle run produced: the run (its cycles so far when it failed),
/// the film models of the two valves, the failure, the wall time.
pub struct CycleOutcome {
    pub run: CycleRun,
    pub suction_model: String,
    pub discharge_model: String,
    /// The films' viscosities (the dynamic ones over the oil's density),
    /// cSt: suction, discharge (None without a dynamic discharge valve).
    pub viscosity_cst: [Option<f64>; 2],
    /// `gas.model` and the fluid (None for the perfect gas).
    pub gas_model: String,
    pub gas_fluid: Option<String>,
    pub error: Option<SolverError>,
    pub wall_time_s: f64,
}

/// The films of a case's two valves (None: no film; the discharge one also
/// for the ideal discharge).
pub type CycleFilms = (
    Option<Box<dyn FilmForceModel>>,
    Option<Box<dyn FilmForceModel>>,
);

/// The films of the suction and the discharge valve of a case.
pub fn cycle_films(case: &Case) -> Result<CycleFilms, SolverError> {
    let suction = film_for_case(case)?;
    let discharge = match case.discharge_kind()? {
        DischargeKind::Dynamic => film_for_case(&case.discharge_view()?)?,
        DischargeKind::Ideal => None,
    };
    Ok((suction, discharge))
}

/// A boxed film as the film model a valve borrows.
pub fn as_dyn(f: &mut Option<Box<dyn FilmForceModel>>) -> Option<&mut dyn FilmForceModel> {
    f.as_deref_mut().map(|f| f as &mut dyn FilmForceModel)
}

fn model_name(m: &Option<Box<dyn FilmForceModel>>) -> String {
    m.as_ref()
        .map_or("none (zero viscosity)", |m| m.name())
        .to_string()
}

/// Runs a case's cycle; `progress` hears of each cycle's end (index,
/// residual). An error here is a case that cannot start; a cycle that
/// fails part way is an outcome with the error.
pub fn run_cycle(
    case: &Case,
    progress: &mut dyn FnMut(usize, f64),
) -> Result<CycleOutcome, SolverError> {
    case.validate_cycle()?;
    let (mut suction, mut discharge) = cycle_films(case)?;
    let suction_model = model_name(&suction);
    let discharge_model = match case.discharge_kind()? {
        DischargeKind::Dynamic => model_name(&discharge),
        DischargeKind::Ideal => "ideal".into(),
    };
    let cst = |c: &Case| {
        c.viscosity()
            .ok()
            .map(|mu| mu / c.film.oil_density_kg_m3 * 1e6)
    };
    let viscosity_cst = [
        cst(case),
        match case.discharge_kind()? {
            DischargeKind::Dynamic => cst(&case.discharge_view()?),
            DischargeKind::Ideal => None,
        },
    ];
    let start = Instant::now();
    let mut cycle = Cycle::from_case(case, as_dyn(&mut suction), as_dyn(&mut discharge))?;
    let (run, result) = cycle.run_partial(progress);
    Ok(CycleOutcome {
        run,
        suction_model,
        discharge_model,
        viscosity_cst,
        gas_model: case.gas.model.clone(),
        gas_fluid: (case.gas.model == "coolprop").then(|| case.gas.fluid.clone()),
        error: result.err(),
        wall_time_s: start.elapsed().as_secs_f64(),
    })
}
