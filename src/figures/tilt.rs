//! The figures of the film under a tilting valve (`film.model = "fem2d"`):
//!
//! * Fig. 13: the 2-D film pressure at four crank angles of a tilted
//!   coupled run with `reynolds` cavitation, the cavity outlined;
//! * Fig. 14: the opening delay and the growth of the tilt until rupture
//!   against the rest tilt `a_0`, full film, `reynolds` and `jfo`.

use std::path::Path;

use rayon::prelude::*;
use stiction_solver::case::Case;
use stiction_solver::stroke::Summary;

use super::common::{csv_error, flush, heat_fields, nearest_record, trace, with};
use crate::plot::{
    heat_map, stacked_chart, HeatPanel, Marker, Panel, Series, SeriesLabelPosition, NO_LEGEND,
};
use crate::run_cmd::simulate;
use crate::CliError;

/// The rest tilt of Fig. 13, rad: a third of the gap at the rim
/// (`R_o a_0 / h_0 = 0.33`), which the full film would pin to the seat.
const MAP_TILT: f64 = 1e-3;

/// Crank angles of Fig. 13, degrees: from the first cavity (29.3 deg in
/// this run) to just before rupture (35.3 deg).
const MAP_ANGLES: [f64; 4] = [29.5, 30.5, 32.0, 34.0];

/// The sets of a coupled 2-D run on an `n_r x n_phi` mesh.
fn fem2d(n_r: usize, n_phi: usize, cavitation: &str, tilt: f64) -> Vec<String> {
    let mut s = vec![
        "film.model=fem2d".to_string(),
        format!("film.nr={n_r}"),
        format!("film.nphi={n_phi}"),
        format!("film.initial_tilt_rad={tilt:e}"),
    ];
    if cavitation != "none" {
        s.extend([
            format!("film.cavitation={cavitation}"),
            "film.qp=active-set".into(),
        ]);
    }
    s
}

/// Fig. 13: the film pressure over the unrolled land (angle from the
/// thick side across, radius up) at [`MAP_ANGLES`], the cavity (the nodes
/// at `p_cav`, over their lumped areas) outlined.
pub fn pressure_maps(dir: &Path, base: &Case, quick: bool) -> Result<(), CliError> {
    let (n_r, n_phi) = if quick { (8, 32) } else { (20, 120) };
    let mut case = with(base, &fem2d(n_r, n_phi, "reynolds", MAP_TILT))?;
    case.run.profile_angles_deg = MAP_ANGLES.to_vec();
    let t = trace(&case)?;
    let path = dir.join("fig13_film_pressure_2d.csv");
    let err = csv_error(&path);
    let mut w = csv::Writer::from_path(&path).map_err(&err)?;
    w.write_record([
        "crank_deg",
        "r_m",
        "phi_rad",
        "x_m",
        "y_m",
        "p_pa",
        "cavitated",
    ])
    .map_err(&err)?;
    let mut fields = Vec::new();
    for (deg, p) in &t.profiles {
        // Crank angles to 1e-6 degree, as in profiles.csv.
        let deg_text = format!("{}", (deg * 1e6).round() / 1e6);
        for k in 0..p.radii.len() {
            let (r, phi) = (p.radii[k], p.phi[k]);
            w.write_record([
                deg_text.clone(),
                format!("{r:e}"),
                format!("{phi:e}"),
                format!("{:e}", r * phi.cos()),
                format!("{:e}", r * phi.sin()),
                format!("{:e}", p.pressure[k]),
                format!("{}", u8::from(p.theta[k] == 0.0)),
            ])
            .map_err(&err)?;
        }
        // The state at the angle, for the caption.
        let caption = match nearest_record(&t, *deg) {
            Some(r) => format!(
                "{deg:.1} deg: centre gap {:.1} um, a_x {:.3} mrad, cavity {:.1} % of the land",
                r.film_gap * 1e6,
                r.tilt_x * 1e3,
                100.0 * r.cavity_fraction
            ),
            None => format!("{deg:.1} deg"),
        };
        let (rings, kpa, cavity) = heat_fields(p, n_phi);
        fields.push((caption, rings, kpa, cavity));
    }
    flush(&mut w, &path)?;
    let panels: Vec<HeatPanel> = fields
        .iter()
        .map(|(caption, rings, kpa, cavity)| HeatPanel {
            caption: caption.clone(),
            radii: rings,
            n_phi,
            value: kpa,
            outlined: cavity,
        })
        .collect();
    heat_map(
        &dir.join("fig13_film_pressure_2d"),
        &format!(
            "Fig. 13: film pressure under a tilted valve (a_0 = {MAP_TILT} rad, reynolds), cavity outlined"
        ),
        (
            "angle from the thick side, phi (deg)",
            "radius (mm)",
            "p (kPa)",
        ),
        &panels,
    )
}

/// One curve of Fig. 14: a film and a rest film thickness, its rest tilts.
struct Family {
    /// The CSV's name of the film.
    name: &'static str,
    label: &'static str,
    /// The marker of its first edge contact.
    contact_label: &'static str,
    /// `film.cavitation`.
    cavitation: &'static str,
    /// `film.initial_thickness_m`, m (None: the case's).
    rest_film: Option<f64>,
    tilts: Vec<f64>,
}

/// The curves of Fig. 14: the full film and `reynolds` at the case's rest
/// film, up to the largest rest tilt the seat allows
/// (`(h_0 - h_r)/R_o`, 2.964e-3 rad here), `jfo` to 2.5e-3 rad (near the
/// limit a `jfo` stroke takes minutes: 247 s at 2.9e-3, where it ruptures
/// without contact), and the full film on a rest film half as thick,
/// where the thin edge reaches the seat sooner.
fn families(quick: bool) -> Vec<Family> {
    let decades = [1e-5, 2e-5, 5e-5, 1e-4, 2e-4, 5e-4, 1e-3];
    let (tilts, jfo, thin): (Vec<f64>, Vec<f64>, Vec<f64>) = if quick {
        (vec![5e-5, 1e-3, 2.8e-3], vec![5e-5, 1e-3], vec![5e-5, 1e-3])
    } else {
        let mut t = decades.to_vec();
        t.extend([1.5e-3, 2e-3, 2.5e-3, 2.6e-3, 2.8e-3, 2.9e-3, 2.95e-3]);
        let mut j = decades.to_vec();
        j.extend([1.5e-3, 2e-3, 2.5e-3]);
        let mut h = decades.to_vec();
        h.extend([1.2e-3, 1.3e-3, 1.4e-3, 1.44e-3]);
        (t, j, h)
    };
    vec![
        Family {
            name: "full film",
            label: "full film",
            contact_label: "edge lands: full film",
            cavitation: "none",
            rest_film: None,
            tilts: tilts.clone(),
        },
        Family {
            name: "reynolds",
            label: "reynolds (p_cav 30 kPa)",
            contact_label: "edge lands: reynolds",
            cavitation: "reynolds",
            rest_film: None,
            tilts,
        },
        Family {
            name: "jfo",
            label: "jfo (p_cav 30 kPa)",
            contact_label: "edge lands: jfo",
            cavitation: "jfo",
            rest_film: None,
            tilts: jfo,
        },
        Family {
            name: "full film",
            label: "full film, h_0 12.7 um",
            contact_label: "edge lands: h_0 12.7 um",
            cavitation: "none",
            rest_film: Some(12.7e-6),
            tilts: thin,
        },
    ]
}

/// Fig. 14: the opening delay, beside the level valve's, and the tilt's
/// growth from rest to rupture, against the rest tilt `a_0` (log), for
/// the full film and `reynolds`, and the full film on a thinner rest
/// film, up to the largest rest tilt the seat allows. With the rupture
/// rule's gap cap a tilted plate peels open earlier than a level one; a
/// plate whose thin edge lands on the seat pivots on it until rupture
/// (the first rest tilt with a contact marked).
pub fn delay_against_tilt(dir: &Path, base: &Case, quick: bool) -> Result<(), CliError> {
    let (n_r, n_phi) = if quick { (8, 32) } else { (16, 64) };
    let fams = families(quick);
    // (family, rest tilt): the level run of each family first.
    let mut jobs: Vec<(usize, f64)> = (0..fams.len()).map(|f| (f, 0.0)).collect();
    for (f, fam) in fams.iter().enumerate() {
        jobs.extend(fam.tilts.iter().map(|a| (f, *a)));
    }
    let cases = jobs
        .iter()
        .map(|&(f, a)| {
            let mut sets = fem2d(n_r, n_phi, fams[f].cavitation, a);
            if let Some(h) = fams[f].rest_film {
                sets.push(format!("film.initial_thickness_m={h:e}"));
            }
            with(base, &sets)
        })
        .collect::<Result<Vec<_>, _>>()?;
    // A run that fails is kept as such in the table, left out of the curves.
    let outcomes: Vec<Result<Summary, String>> = cases
        .par_iter()
        .map(|c| {
            let mut c = c.clone();
            c.run.output = "none".into();
            c.run.profile_angles_deg.clear();
            let o = simulate(&c, |_| Ok(()), |_, _| Ok(())).map_err(|e| e.to_string())?;
            match o.error {
                Some(e) => Err(e.to_string()),
                None => Ok(o.summary),
            }
        })
        .collect();
    let levels = (0..fams.len())
        .map(|f| {
            jobs.iter()
                .zip(&outcomes)
                .find(|((g, a), _)| *g == f && *a == 0.0)
                .and_then(|(_, o)| o.as_ref().ok())
                .and_then(|s| s.delay_deg)
                .ok_or_else(|| {
                    CliError::Input(format!("the level {} run of fig14 failed", fams[f].label))
                })
        })
        .collect::<Result<Vec<f64>, _>>()?;
    let path = dir.join("fig14_delay_vs_initial_tilt.csv");
    let err = csv_error(&path);
    let mut w = csv::Writer::from_path(&path).map_err(&err)?;
    w.write_record([
        "film",
        "initial_thickness_m",
        "initial_tilt_rad",
        "delay_deg",
        "delay_over_level_deg",
        "tilt_at_rupture_rad",
        "edge_contact_deg",
        "pivot_time_s",
        "pivot_release_deg",
        "error",
    ])
    .map_err(&err)?;
    let mut curves: [Vec<Vec<(f64, f64)>>; 2] =
        [vec![Vec::new(); fams.len()], vec![Vec::new(); fams.len()]];
    // Per family, the first rest tilt whose thin edge landed on the seat.
    let mut contact: Vec<Option<f64>> = vec![None; fams.len()];
    let rest = base.film.initial_thickness_m;
    for ((f, a0), outcome) in jobs.iter().zip(&outcomes) {
        let fam = &fams[*f];
        let o = |v: Option<f64>| v.map(|x| format!("{x:e}")).unwrap_or_default();
        let (s, error) = match outcome {
            Ok(s) => (Some(s), String::new()),
            Err(e) => (None, e.clone()),
        };
        let delay = s.and_then(|s| s.delay_deg);
        let tilt = s.and_then(|s| s.tilt_at_rupture);
        let touched = s.and_then(|s| s.edge_contact_deg);
        if touched.is_some() && *a0 > 0.0 && contact[*f].is_none_or(|c| *a0 < c) {
            contact[*f] = Some(*a0);
        }
        w.write_record([
            fam.name.to_string(),
            format!("{:e}", fam.rest_film.unwrap_or(rest)),
            format!("{a0:e}"),
            o(delay),
            o(delay.map(|d| d - levels[*f])),
            o(tilt),
            o(touched),
            s.map(|s| format!("{:e}", s.pivot_time)).unwrap_or_default(),
            o(s.and_then(|s| s.pivot_release_deg)),
            error,
        ])
        .map_err(&err)?;
        if let (Some(delay), Some(tilt)) = (delay, tilt) {
            if *a0 > 0.0 {
                curves[0][*f].push((a0.log10(), delay));
                curves[1][*f].push((a0.log10(), (tilt / a0).log10()));
            }
        }
    }
    flush(&mut w, &path)?;
    // The level valves' delays across the range, dashed.
    let span = |m: usize| -> Vec<(f64, f64)> {
        let xs = curves[0][m].iter().map(|p| p.0);
        let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
            (l.min(x), h.max(x))
        });
        if lo.is_finite() {
            vec![(lo, levels[m]), (hi, levels[m])]
        } else {
            Vec::new()
        }
    };
    let level_lines: Vec<_> = (0..fams.len()).map(span).collect();
    // Each family's curve, then (top panel) its level valve's delay dashed
    // in its colour (a companion: no legend entry of its own).
    let series = |k: usize| {
        let mut s = Vec::new();
        for (m, fam) in fams.iter().enumerate() {
            s.push(Series {
                label: fam.label,
                points: &curves[k][m],
                dashed: false,
                marked: true,
            });
            if k == 0 {
                s.push(Series {
                    label: "",
                    points: &level_lines[m],
                    dashed: true,
                    marked: false,
                });
            }
        }
        s
    };
    // The first contact of each family, a dashed vertical line across
    // both panels.
    let markers: Vec<Marker> = contact
        .iter()
        .zip(&fams)
        .filter_map(|(a, f)| {
            a.map(|a| Marker {
                x: a.log10(),
                label: f.contact_label,
            })
        })
        .collect();
    stacked_chart(
        &dir.join("fig14_delay_vs_initial_tilt"),
        &format!(
            "Fig. 14: delay against the rest tilt (dashed: level valves, {})",
            levels
                .iter()
                .map(|l| format!("{l:.2}"))
                .collect::<Vec<_>>()
                .join(", ")
                + " deg"
        ),
        "log10 a_0 (rad)",
        &[
            Panel {
                secondary: None,
                y_label: "opening delay (crank deg)",
                series: series(0),
                legend: NO_LEGEND,
            },
            Panel {
                secondary: None,
                y_label: "log10 (tilt at rupture / a_0)",
                series: series(1),
                legend: SeriesLabelPosition::UpperRight,
            },
        ],
        &markers,
    )
}
