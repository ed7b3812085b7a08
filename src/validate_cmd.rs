use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use stiction_validation::convergence::{table, Series};
use stiction_validation::suite::{self, Report};

use crate::plot::{line_chart_at, line_chart_legend_below, Series as Curve};
use crate::CliError;
use plotters::prelude::SeriesLabelPosition;

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Print the report as one JSON object instead of the table.
    #[arg(long)]
    json: bool,
    /// Also write a Markdown report to REPORT.md with one log-log
    /// convergence figure per case family (PNG and SVG) in REPORT/:
    /// `--report docs/validation` regenerates docs/validation.md.
    #[arg(long, value_name = "REPORT")]
    report: Option<PathBuf>,
}

pub fn run(args: &ValidateArgs) -> Result<ExitCode, CliError> {
    let report = suite::run()?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{}", table(&report.series));
        let failed = report.series.iter().filter(|s| !s.passed).count();
        println!(
            "\n{} series, {} passed, {} failed",
            report.series.len(),
            report.series.len() - failed,
            failed
        );
    }
    if let Some(base) = &args.report {
        write_report(&report, base)?;
    }
    Ok(if report.passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The case families of the report, in order: (title, file stem, what they check).
const FAMILIES: [(&str, &str, &str); 11] = [
    (
        "Closed forms, P1 elements",
        "closed_forms_p1",
        "Eqs. 10, 13, 14 and 15 (corrected) on flat seats, the wide graded land and the X = 10 land: order 2 in every force and in the nodal pressure.",
    ),
    (
        "Closed forms, P2 elements",
        "closed_forms_p2",
        "The same cases with statically condensed quadratic elements: order 4.",
    ),
    (
        "Seats without a closed form",
        "seats",
        "A 1 degree cone and a relief groove against the quadrature solution of the radial Reynolds equation.",
    ),
    (
        "Limits of the closed forms",
        "limits",
        "The narrow land (order 1 in X - 1 of the series) and the Stefan disc (an identity to round-off).",
    ),
    (
        "Cavitation, reynolds",
        "cavitation",
        "The Swift-Stieber film against the semi-analytic free boundary (both QP solvers), and the full film's return below its minimum pressure.",
    ),
    (
        "Cavitation, jfo",
        "jfo",
        "The mass-conserving film on a squeeze with reformation: oil balance per step under the step's weights, the oil volume at second order in time (BDF2: at 2 ms, and its largest error over a ramp and over a whole period of the sine) and first (Euler), the force at first order for both (it jumps where a node refills).",
    ),
    (
        "The compressor cycle",
        "cycle",
        "The default cycle: its energy balance and mass conservation every cycle, the mass balance at periodic steady state, the residual falling cycle by cycle (N is the cycle, h = 2^-N), the energy balance against run.rtol (N = -log10 rtol); cycle 0's suction stroke against stiction run; the ideal limits approached as the suction valve's port and spring grow with no film and an ideal discharge (N is the size factor); the squeeze closed form h^-2 = h_0^-2 + (2/K') integral W dt on a flat seat.",
    ),
    (
        "The film under a tilting valve (2-D)",
        "film2d",
        "Q1 on exact polar cells, n_phi = 4 n_r: the level valve against the closed forms (F, C_11, C_22), a tilted valve with a pressure difference and meniscus against 256 x 1024 cells, the symmetry of the damping matrix, the exact reduction to the 1-D solver, and a cavitating (reynolds) tilted film against 128 x 512 cells. N is n_r.",
    ),
    (
        "The reed's beam",
        "reed",
        "The clamped-free Euler-Bernoulli modes of the representative reed: the frequencies against roots of cos b cosh b = -1 found by bisection (N is the mode), the modes' orthonormality by quadrature and the static deflection at the port of the modal sum against the cantilever's P x_p^3/(3 EI) (N is the number of modes: order about 3, the tail of sum phi_n(x_p)^2/beta_n^4).",
    ),
    (
        "The reed on its film",
        "reed_stroke",
        "The reed in the stroke. One mode on the level film (no structural damping, no stop) against stiction run of its equivalent plate (mass m_r/phi_1(x_p)^2, stiffness m_r omega_1^2/phi_1(x_p)^2, one stage) as run.rtol tightens (N = -log10 rtol): the two integrations agree to their error and, at 1e-10, to the event tolerance (1e-10 s = 1.05e-6 deg), so no order is claimed there. The 2-D film with the gap linearised about the port and with the full gap h_0 + w(x) under the bending reed: the rupture's change from n_r = N to 2N (order 2), the same with the mass-conserving jfo film under the bending reed (its cavity ruptures the film at 34.4 deg, 17 deg before the full film), and the change of their difference (it converges: the full gap ruptures 1.76 deg before the linear one, the curvature's difference, not the mesh's).",
    ),
    (
        "Real refrigerants and the vapour dome",
        "real_gas",
        "The oil's ASTM D341 line and Yokozeki's rule at its ends; nitrogen at low pressure against the perfect gas; the sealed rows of an R404A stroke on their isentrope and the energy balance of the R404A cycle. The vapour dome, for the pure R134a and the blend R404A held shut at 1200 cSt: the sealed rows' entropy through the dome (N: rows inside), the closed mixture's first law integrated by RK4 from the dew point against the isentrope (N: steps; exact for the pure fluid, the lever rule on the blend's glide otherwise), the entry angle against a scan of CoolProp's (T, Q = 1) flashes and the slider-crank alone, the saturation tables against every state flashed, and the energy balance of a cycle whose cycle 0 passes through the dome.",
    ),
];

/// The family (index into [`FAMILIES`]) of a validation case.
fn family(case: &str) -> usize {
    if case.starts_with("cone") || case.starts_with("groove") {
        2
    } else if case.starts_with("narrow-land") || case.starts_with("stefan-limit") {
        3
    } else if case.starts_with("reynolds-") {
        4
    } else if case.starts_with("jfo-") {
        5
    } else if case.starts_with("cycle") || case.starts_with("squeeze-closed-form") {
        6
    } else if case.starts_with("film2d") {
        7
    } else if case.starts_with("reed-stroke") {
        9
    } else if case.starts_with("reed-") {
        8
    } else if ["oil-", "nitrogen-", "r404a-", "dome-"]
        .iter()
        .any(|p| case.starts_with(p))
    {
        10
    } else if case.contains("[p2]") {
        1
    } else {
        0
    }
}

/// `log10 N` against `log10 error` of a series, and its fitted line (slope
/// `-p` for `error ~ h^p`, `h ~ 1/N`, through the centroid of the rows the
/// fit used), or None when nothing converges to fit.
type Lines = (Vec<(f64, f64)>, Option<Vec<(f64, f64)>>);

fn log_lines(s: &Series) -> Lines {
    let data: Vec<(f64, f64)> = s
        .rows
        .iter()
        .filter(|r| r.error > 0.0)
        .map(|r| ((r.elements as f64).log10(), r.error.log10()))
        .collect();
    let fit = s.fitted_order.and_then(|p| {
        let used: Vec<(f64, f64)> = s
            .rows
            .iter()
            .filter(|r| r.error > s.criteria.floor_at(r.elements) && r.error > 0.0)
            .map(|r| ((r.elements as f64).log10(), r.error.log10()))
            .collect();
        if used.len() < 2 {
            return None;
        }
        let n = used.len() as f64;
        let (mx, my) = (
            used.iter().map(|u| u.0).sum::<f64>() / n,
            used.iter().map(|u| u.1).sum::<f64>() / n,
        );
        let (x0, x1) = (used[0].0, used[used.len() - 1].0);
        Some(vec![(x0, my - p * (x0 - mx)), (x1, my - p * (x1 - mx))])
    });
    (data, fit)
}

fn write_report(report: &Report, base: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(base).map_err(|source| CliError::Write {
        path: base.display().to_string(),
        source,
    })?;
    let dir_name = base
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_else(|| "validation".into());
    let md_path = base.with_extension("md");
    let failed = report.series.iter().filter(|s| !s.passed).count();
    let mut md = String::new();
    let _ = writeln!(md, "# Validation report\n");
    let _ = writeln!(
        md,
        "Generated by `stiction validate --report docs/{dir_name}`: every closed form of the \
         [model](model.md) against the finite-element film, the seats without a closed form \
         against a quadrature reference, the limits, and the two cavitation models, each over a \
         sequence of meshes (or time steps) with the observed order between successive ones and \
         the order fitted by least squares over the errors above the round-off floor. \
         Regenerate it whenever results change; the method is in [numerics](numerics.md).\n"
    );
    let _ = writeln!(
        md,
        "**{} series, {} passed, {} failed.**\n",
        report.series.len(),
        report.series.len() - failed,
        failed
    );
    for (i, (title, stem, what)) in FAMILIES.iter().enumerate() {
        let members: Vec<&Series> = report
            .series
            .iter()
            .filter(|s| family(&s.case) == i)
            .collect();
        if members.is_empty() {
            continue;
        }
        let _ = writeln!(md, "## {title}\n\n{what}\n");
        let lines: Vec<(String, Lines)> = members
            .iter()
            .map(|s| {
                let fit = s
                    .fitted_order
                    .map(|p| format!(" (fit {p:.2})"))
                    .unwrap_or_default();
                (format!("{} {}{fit}", s.case, s.quantity), log_lines(s))
            })
            .collect();
        let mut curves: Vec<Curve> = Vec::new();
        for ((label, (data, fit)), s) in lines.iter().zip(&members) {
            // Round-off checks (no order claimed) have nothing to draw.
            let claims_order =
                s.criteria.expected_order.is_some() || s.criteria.fitted_min.is_some();
            if data.len() < 2 || !claims_order {
                continue;
            }
            curves.push(Curve {
                label,
                points: data,
                dashed: false,
                marked: false,
            });
            if let Some(f) = fit {
                curves.push(Curve {
                    label: "",
                    points: f,
                    dashed: true,
                    marked: false,
                });
            }
        }
        if !curves.is_empty() {
            let (x_label, y_label) = ("log10 N (elements, 1/(X - 1) or time steps)", "log10 error");
            let chart = &base.join(stem);
            // Errors fall to the right, so the lower left is clear; the
            // 2-D family's many long labels, and the jfo family's curves
            // down to the lower right, would be covered inside, so their
            // legends go under the chart.
            if matches!(*stem, "film2d" | "jfo") {
                line_chart_legend_below(chart, title, x_label, y_label, &curves)?;
            } else {
                line_chart_at(
                    chart,
                    title,
                    x_label,
                    y_label,
                    &curves,
                    SeriesLabelPosition::LowerLeft,
                )?;
            }
            let _ = writeln!(md, "![{title}: error against N]({dir_name}/{stem}.png)\n");
            let _ = writeln!(
                md,
                "Solid: the measured errors; dashed, in the same colour: the fitted slope over \
                 the rows above the round-off floor (the order in the legend). Series checked to \
                 round-off only are in the table, not the figure. Also as \
                 [SVG]({dir_name}/{stem}.svg).\n"
            );
        }
        let _ = writeln!(md, "| case | quantity | N | error | order | check |");
        let _ = writeln!(md, "|---|---|---|---|---|---|");
        for s in &members {
            for r in s.table_rows() {
                // A `|` in a quantity (`max |C_ij - C_ji|`) would end its cell.
                let _ = writeln!(
                    md,
                    "| {} | {} | {} | {:.3e} | {} | {} |",
                    r.case,
                    r.quantity.replace('|', "\\|"),
                    r.elements,
                    r.error,
                    r.order,
                    r.check
                );
            }
        }
        md.push('\n');
    }
    std::fs::write(&md_path, md).map_err(|source| CliError::Write {
        path: md_path.display().to_string(),
        source,
    })?;
    println!(
        "report: {} and its figures in {}",
        md_path.display(),
        base.display()
    );
    Ok(())
}
