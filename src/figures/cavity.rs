//! Fig. 19: the 2-D mass-conserving film's cavity under a valve that
//! squeezes and tilts (`stiction squeeze --film2d`): the pressure and the
//! film fraction over the unrolled land at four instants of one period,
//! the cavity (`theta_f < 1`) outlined: it opens with the gap, shrinks
//! and re-forms as the gap closes, and opens again on the side the tilt
//! lifts.

use std::f64::consts::PI;
use std::path::Path;

use stiction_solver::film2d::{Film2dParams, Film2dSettings, Jfo2dFilm, Pose};
use stiction_solver::{JfoScheme, QpMethod};

use super::common::{csv_error, flush};
use crate::plot::{heat_map, HeatPanel};
use crate::CliError;

/// Instants of the figure, ms: opening, shrinking, nearly re-formed, and
/// the cavity the tilt opens while the gap closes.
const INSTANTS_MS: [f64; 4] = [0.5, 2.5, 3.5, 7.5];

/// The motion: `h = 25.4 um (1 + 0.6 sin 2 pi 100 t)`,
/// `a_x = 1 mrad cos(2 pi 100 t)`, P_s 0.2 MPa, P_c 0.18 MPa, p_cav 30 kPa.
fn pose(t: f64) -> Pose {
    let w = 2.0 * PI * 100.0;
    Pose {
        gap: 25.4e-6 * (1.0 + 0.6 * (w * t).sin()),
        tilt_x: 1e-3 * (w * t).cos(),
        p_suction: 2e5,
        p_cylinder: 1.8e5,
        ..Default::default()
    }
}

/// Fig. 19 (`fig19_jfo_cavity_pressure`, `fig19_jfo_cavity_fraction`, and
/// the CSV `t_s, r_m, phi_rad, p_pa, theta_f` of every node at each
/// instant).
pub fn cavity_maps(dir: &Path, quick: bool) -> Result<(), CliError> {
    let (n_r, n_phi, steps) = if quick { (8, 32, 200) } else { (24, 96, 2000) };
    let mut film = Jfo2dFilm::new(
        Film2dParams::default(),
        Film2dSettings {
            n_r,
            n_phi,
            ..Default::default()
        },
        30e3,
        QpMethod::ActiveSet,
        JfoScheme::Bdf2,
    )?;
    let dt = 1e-2 / steps as f64;
    film.reset_full_film(&pose(0.0))?;
    let mut shots = Vec::new();
    for k in 1..=steps {
        let t = k as f64 * dt;
        let s = film.step(&pose(t), dt)?.clone();
        film.commit();
        let near = INSTANTS_MS
            .iter()
            .any(|ms| ((ms * 1e-3 - t) / dt).abs() < 0.5);
        if near {
            shots.push((t, s));
        }
    }
    let path = dir.join("fig19_jfo_cavity_2d.csv");
    let csv_err = csv_error(&path);
    let mut w = csv::Writer::from_path(&path).map_err(&csv_err)?;
    w.write_record(["t_s", "r_m", "phi_rad", "p_pa", "theta_f"])
        .map_err(&csv_err)?;
    let mesh = film.solver().mesh();
    for (t, s) in &shots {
        for m in 0..mesh.nodes() {
            let (r, phi) = mesh.position(m);
            w.write_record([
                format!("{t:e}"),
                format!("{r:e}"),
                format!("{phi:e}"),
                format!("{:e}", s.pressure[m]),
                format!("{:e}", s.theta[m]),
            ])
            .map_err(&csv_err)?;
        }
    }
    flush(&mut w, &path)?;
    let rings: Vec<f64> = mesh.radii().iter().map(|r| r * 1e3).collect();
    // Per instant: caption, pressure (kPa), film fraction, the cavity.
    type Maps = (String, Vec<f64>, Vec<f64>, Vec<bool>);
    let fields: Vec<Maps> = shots
        .iter()
        .map(|(t, s)| {
            let p = pose(*t);
            (
                format!(
                    "{:.1} ms: gap {:.1} um, a_x {:.2} mrad, cavity {:.1} % of the land",
                    t * 1e3,
                    p.gap * 1e6,
                    p.tilt_x * 1e3,
                    100.0 * s.cavitated_area_fraction
                ),
                s.pressure.iter().map(|v| v * 1e-3).collect(),
                s.theta.clone(),
                s.theta.iter().map(|t| *t < 1.0 - 1e-9).collect(),
            )
        })
        .collect();
    let panels = |k: usize| -> Vec<HeatPanel> {
        fields
            .iter()
            .map(|(caption, p, theta, cavity)| HeatPanel {
                caption: caption.clone(),
                radii: &rings,
                n_phi,
                value: if k == 0 { p } else { theta },
                outlined: cavity,
            })
            .collect()
    };
    let title = "jfo, h 25.4 um +- 60 %, a_x 1 mrad cos, 100 Hz";
    heat_map(
        &dir.join("fig19_jfo_cavity_pressure"),
        &format!("Fig. 19a: film pressure ({title})"),
        (
            "angle from the +x axis, phi (deg)",
            "radius (mm)",
            "p (kPa)",
        ),
        &panels(0),
    )?;
    heat_map(
        &dir.join("fig19_jfo_cavity_fraction"),
        &format!("Fig. 19b: film fraction ({title})"),
        (
            "angle from the +x axis, phi (deg)",
            "radius (mm)",
            "theta_f",
        ),
        &panels(1),
    )
}
