//! The figures of `stiction cycle --plot`: the last cycle's p–V diagram on
//! log–log axes with the ideal polytropic cycle dashed (`pv`), and the
//! cylinder pressure with both valves' lifts over the cycle (`cycle`).

use std::path::Path;

use stiction_solver::case::Case;
use stiction_solver::cycle::CycleRun;

use crate::plot::{log_log_chart, stacked_chart, Panel, Series, SeriesLabelPosition};
use crate::CliError;

/// The ideal cycle of docs/model.md (metrics): re-expansion from `P_d` at
/// `V_c` to `P_s`, suction at `P_s` to BDC, compression to `P_d`, delivery
/// at `P_d` back to `V_c`; `(V cm^3, P bar)`.
pub fn ideal_cycle(case: &Case) -> Result<Vec<(f64, f64)>, CliError> {
    let c = case.compressor()?;
    let n = c.exponent;
    let (p_s, p_d) = (c.p_suction, c.p_discharge);
    let (v_c, v_b) = (c.volume(0.0), c.volume(std::f64::consts::PI));
    let v1 = v_c * (p_d / p_s).powf(1.0 / n);
    let v2 = v_b * (p_s / p_d).powf(1.0 / n);
    let steps = 60;
    let mut pts = Vec::with_capacity(2 * steps + 4);
    let geometric = |a: f64, b: f64, i: usize| a * (b / a).powf(i as f64 / steps as f64);
    for i in 0..=steps {
        let v = geometric(v_c, v1, i);
        pts.push((v, p_d * (v_c / v).powf(n)));
    }
    pts.push((v_b, p_s));
    for i in 0..=steps {
        let v = geometric(v_b, v2, i);
        pts.push((v, p_s * (v_b / v).powf(n)));
    }
    pts.push((v_c, p_d));
    Ok(pts.into_iter().map(|(v, p)| (v * 1e6, p * 1e-5)).collect())
}

/// The figures `--plot` draws, each as PNG and SVG: the p-V diagram and
/// the cylinder pressure with both lifts.
pub const FIGURES: [&str; 2] = ["pv", "cycle"];

/// Writes `pv.png/svg` and `cycle.png/svg` into `out`.
pub fn draw(out: &Path, case: &Case, run: &CycleRun) -> Result<(), CliError> {
    let deg0 = 360.0 * run.cycles.len().saturating_sub(1) as f64;
    let pv: Vec<(f64, f64)> = run
        .rows
        .iter()
        .map(|r| (r.volume * 1e6, r.p_cyl * 1e-5))
        .collect();
    let ideal = ideal_cycle(case)?;
    log_log_chart(
        &out.join(FIGURES[0]),
        "p–V diagram of the periodic cycle",
        "cylinder volume (cm^3)",
        "cylinder pressure (bar)",
        &[
            Series {
                label: "cycle",
                points: &pv,
                dashed: false,
                marked: false,
            },
            Series {
                label: "ideal polytropic cycle",
                points: &ideal,
                dashed: true,
                marked: false,
            },
        ],
        SeriesLabelPosition::UpperRight,
    )?;
    let pick = |f: &dyn Fn(&stiction_solver::machine::output::Row) -> f64| -> Vec<(f64, f64)> {
        run.rows
            .iter()
            .map(|r| (r.crank_deg - deg0, f(r)))
            .collect()
    };
    let p = pick(&|r| r.p_cyl * 1e-5);
    let lift_s = pick(&|r| r.valves[0].lift * 1e3);
    let lift_d = pick(&|r| r.valves[1].lift * 1e3);
    // A reed's tip beside its port's lift.
    let tip_s = pick(&|r| r.valves[0].tip * 1e3);
    let tip_d = pick(&|r| r.valves.get(1).map_or(0.0, |v| v.tip) * 1e3);
    let reed_s = case.suction_is_reed()?;
    let reed_d = case.discharge_valve.kind == "reed";
    let ends = [0.0, 360.0];
    let level = |x: f64| -> Vec<(f64, f64)> { ends.iter().map(|&a| (a, x * 1e-5)).collect() };
    let (p_s, p_d) = (
        level(case.compressor.suction_pressure_pa),
        level(case.compressor.discharge_pressure_pa),
    );
    let curve = |label, points| Series {
        label,
        points,
        dashed: false,
        marked: false,
    };
    let dashed = |label, points| Series {
        label,
        points,
        dashed: true,
        marked: false,
    };
    stacked_chart(
        &out.join(FIGURES[1]),
        "The periodic cycle",
        "crank angle from TDC (deg)",
        &[
            Panel {
                secondary: None,
                y_label: "pressure (bar)",
                series: vec![
                    curve("cylinder", &p),
                    dashed("suction", &p_s),
                    dashed("discharge", &p_d),
                ],
                legend: SeriesLabelPosition::UpperMiddle,
            },
            Panel {
                secondary: None,
                y_label: "suction lift (mm)",
                series: match reed_s {
                    true => vec![
                        curve("suction reed, port lift w(x_p)", &lift_s),
                        curve("tip deflection w(L)", &tip_s),
                    ],
                    false => vec![curve("suction valve", &lift_s)],
                },
                legend: SeriesLabelPosition::UpperRight,
            },
            Panel {
                secondary: None,
                y_label: "discharge lift (mm)",
                series: match reed_d {
                    true => vec![
                        curve("discharge reed, port lift w(x_p)", &lift_d),
                        curve("tip deflection w(L)", &tip_d),
                    ],
                    false => vec![curve("discharge valve", &lift_d)],
                },
                legend: SeriesLabelPosition::UpperLeft,
            },
        ],
        &[],
    )
}
