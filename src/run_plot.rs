//! `run --plot`: the stroke's figure, `run.png` / `run.svg`. Lift (with the
//! micron-scale lift on the film on a second axis), velocity, cylinder and
//! suction pressure, the force on the valve and, for a valve that tilts,
//! its tilt, stacked on one crank-angle axis with the film's rupture
//! marked across them.

use std::path::Path;

use stiction_solver::stroke::Record;

use crate::plot::{stacked_chart, Marker, Panel, Secondary, Series, SeriesLabelPosition};
use crate::CliError;

/// The rows of the figure, gathered as the stroke is integrated.
#[derive(Default)]
pub struct Trace {
    crank_deg: Vec<f64>,
    lift_mm: Vec<f64>,
    /// The lift while the film is intact, um (NaN after: no curve).
    film_lift_um: Vec<f64>,
    velocity: Vec<f64>,
    p_cyl_bar: Vec<f64>,
    force_n: Vec<f64>,
    tilt_x_mrad: Vec<f64>,
    tilt_y_mrad: Vec<f64>,
    /// A reed's tip deflection, mm (the lift is then its port's).
    tip_mm: Vec<f64>,
    /// Whether the valve is a reed.
    pub reed: bool,
}

impl Trace {
    pub fn push(&mut self, rec: &Record) {
        self.crank_deg.push(rec.crank_deg);
        self.lift_mm.push(rec.lift * 1e3);
        self.film_lift_um.push(if rec.film_intact {
            rec.lift * 1e6
        } else {
            f64::NAN
        });
        self.velocity.push(rec.velocity);
        self.p_cyl_bar.push(rec.p_cyl * 1e-5);
        // The force on the valve: the film's while it is intact, the gas
        // force C_F A_p (P_s - P_c) after rupture.
        self.force_n.push(if rec.film_intact {
            rec.f_gas + rec.f_surface + rec.f_viscous
        } else {
            rec.f_gas
        });
        self.tilt_x_mrad.push(rec.tilt_x * 1e3);
        self.tilt_y_mrad.push(rec.tilt_y * 1e3);
        self.tip_mm.push(rec.tip * 1e3);
    }

    fn against_crank(&self, y: &[f64]) -> Vec<(f64, f64)> {
        self.crank_deg
            .iter()
            .copied()
            .zip(y.iter().copied())
            .collect()
    }
}

/// Writes `base.png` and `base.svg`. `p_suction` in Pa; `rupture_deg` the
/// film's rupture (marked if the film ruptured); `tilting` adds the tilt
/// panel.
pub fn plot_run(
    base: &Path,
    trace: &Trace,
    p_suction: f64,
    rupture_deg: Option<f64>,
    tilting: bool,
) -> Result<(), CliError> {
    let lift = trace.against_crank(&trace.lift_mm);
    let film_lift = trace.against_crank(&trace.film_lift_um);
    let velocity = trace.against_crank(&trace.velocity);
    let p_cyl = trace.against_crank(&trace.p_cyl_bar);
    let force = trace.against_crank(&trace.force_n);
    let (tilt_x, tilt_y) = (
        trace.against_crank(&trace.tilt_x_mrad),
        trace.against_crank(&trace.tilt_y_mrad),
    );
    let ends = [
        trace.crank_deg.first().copied().unwrap_or(0.0),
        trace.crank_deg.last().copied().unwrap_or(0.0),
    ];
    let p_s: Vec<(f64, f64)> = ends.iter().map(|&x| (x, p_suction * 1e-5)).collect();
    // On the millimetre axis the lift on the film (microns) is a flat
    // line: it gets the right-hand axis, over the film phase only.
    let lifts_on_film = film_lift.iter().any(|p| p.1.is_finite() && p.1 > 0.0);
    let tip = trace.against_crank(&trace.tip_mm);
    let mut panels = lift_and_velocity(&lift, lifts_on_film.then_some(&film_lift[..]), &velocity);
    if trace.reed {
        // The reed's port lift beside its tip's deflection.
        panels[0].series = vec![
            Series::solid("port lift w(x_p)", &lift),
            Series::solid("tip deflection w(L)", &tip),
        ];
    }
    panels.extend([
        Panel {
            y_label: "pressure (bar)",
            series: vec![
                Series::solid("cylinder", &p_cyl),
                Series {
                    label: "suction",
                    points: &p_s,
                    dashed: true,
                    marked: false,
                },
            ],
            legend: SeriesLabelPosition::UpperRight,
            secondary: None,
        },
        Panel {
            y_label: "force on the valve (N)",
            series: vec![Series::solid("film (intact), then gas (ruptured)", &force)],
            legend: SeriesLabelPosition::UpperRight,
            secondary: None,
        },
    ]);
    if tilting {
        panels.push(Panel {
            y_label: "tilt (mrad)",
            series: vec![
                Series::solid("tilt a_x", &tilt_x),
                Series::solid("tilt a_y", &tilt_y),
            ],
            legend: SeriesLabelPosition::UpperRight,
            secondary: None,
        });
    }
    let label = rupture_label(rupture_deg);
    let markers = rupture_marker(rupture_deg, &label);
    stacked_chart(
        base,
        "Suction stroke",
        "crank angle (deg)",
        &panels,
        &markers,
    )
}

/// The stroke's lift (mm; with the micron lift on the film, when given, on
/// a right-hand axis: on the millimetre axis it is a flat line) and
/// velocity panels, for `run --plot` and Fig. 3.
pub(crate) fn lift_and_velocity<'a>(
    lift: &'a [(f64, f64)],
    film_lift_um: Option<&'a [(f64, f64)]>,
    velocity: &'a [(f64, f64)],
) -> Vec<Panel<'a>> {
    vec![
        Panel {
            y_label: "lift (mm)",
            series: vec![Series::solid("lift", lift)],
            legend: SeriesLabelPosition::UpperRight,
            secondary: film_lift_um.map(|points| Secondary {
                y_label: "lift on the film (um)",
                series: vec![Series::solid("lift on the film (right axis, um)", points)],
            }),
        },
        Panel {
            y_label: "velocity (m/s)",
            series: vec![Series::solid("velocity", velocity)],
            legend: SeriesLabelPosition::UpperRight,
            secondary: None,
        },
    ]
}

/// The legend text of the rupture marker.
pub(crate) fn rupture_label(rupture_deg: Option<f64>) -> Option<String> {
    rupture_deg.map(|d| format!("rupture {d:.2} deg"))
}

/// The rupture marked across a stack (none if the film did not rupture).
pub(crate) fn rupture_marker<'a>(
    rupture_deg: Option<f64>,
    label: &'a Option<String>,
) -> Vec<Marker<'a>> {
    rupture_deg
        .iter()
        .zip(label)
        .map(|(&x, label)| Marker { x, label })
        .collect()
}
