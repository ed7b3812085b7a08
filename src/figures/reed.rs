//! The reed valve's figures (docs/model.md, the reed valve):
//!
//! * Fig. 20: the reed's shape `w(x)` at crank angles through lift-off,
//!   the peeling of its film and rupture (the level `fem` film);
//! * Fig. 21: the 2-D film's pressure over the land under the bending reed
//!   (`fem2d`, the gap `h_0 + w(x)`, `reynolds` cavitation) from lift-off
//!   to just before rupture, the cavity outlined;
//! * Fig. 22: the opening delay against the oil's viscosity for the reed
//!   and for the plate of the same static stiffness at the port;
//! * Fig. 23: as Fig. 21 on the full film (no cavitation).

use std::path::Path;

use rayon::prelude::*;
use stiction_solver::case::Case;
use stiction_solver::valve::reed::{Reed, ReedKeys};

use super::common::{
    csv_error, flush, heat_fields, nearest_record, trace, trace_with_shapes, with, write_series_csv,
};
use crate::plot::{heat_map, line_chart_legend_below, HeatPanel, Series};
use crate::CliError;

/// Fig. 20: the default reed's shape from lift-off (25.46 deg) to just
/// past rupture (51.94 deg), in micrometres over the reed's length.
pub fn shapes(dir: &Path, base: &Case) -> Result<(), CliError> {
    let mut case = with(base, &["valve.kind=reed".into()])?;
    case.run.profile_angles_deg = vec![27.0, 35.0, 45.0, 50.0, 51.9, 53.0];
    let (t, shapes) = trace_with_shapes(&case)?;
    let rupture = t.summary.rupture_deg.unwrap_or(f64::NAN);
    let series: Vec<(String, Vec<(f64, f64)>)> = shapes
        .iter()
        .map(|(deg, s)| {
            let state = if *deg < rupture {
                "on the film"
            } else {
                "ruptured"
            };
            (
                format!("{deg:.1} deg ({state})"),
                s.x.iter()
                    .zip(&s.w)
                    .map(|(x, w)| (x * 1e3, w * 1e6))
                    .collect(),
            )
        })
        .collect();
    let (x, y) = (
        "x from the clamp (mm; the port at 20 mm)",
        "deflection w (um)",
    );
    write_series_csv(dir, "fig20_reed_shape", x, y, &series)?;
    let s: Vec<Series> = series.iter().map(|(l, p)| Series::solid(l, p)).collect();
    // The legend below: the ruptured reed's bulge fills the top right.
    line_chart_legend_below(
        &dir.join("fig20_reed_shape"),
        &format!(
            "Fig. 20: the reed's deflection, lift-off to rupture ({rupture:.2} deg), level film"
        ),
        x,
        y,
        &s,
    )
}

/// Figs. 21 and 23: the film's pressure over the land under the bending
/// reed on the 2-D film (the gap `h_0 + w(x)`), with `reynolds`
/// cavitation and without, from just after lift-off to just before
/// rupture.
pub fn pressure_under_reed(dir: &Path, base: &Case, quick: bool) -> Result<(), CliError> {
    pressure_maps(dir, base, quick, Map::Reynolds)?;
    pressure_maps(dir, base, quick, Map::FullGap)
}

/// The two maps of the film under the reed.
#[derive(Clone, Copy, PartialEq)]
enum Map {
    /// Fig. 21: the full gap, `reynolds` cavitation.
    Reynolds,
    /// Fig. 23: the full gap `h_0 + w(x)`, the full film.
    FullGap,
}

fn pressure_maps(dir: &Path, base: &Case, quick: bool, map: Map) -> Result<(), CliError> {
    let (n_r, n_phi) = if quick { (8, 32) } else { (16, 96) };
    let mut sets = vec![
        "valve.kind=reed".to_string(),
        "film.model=fem2d".into(),
        format!("film.nr={n_r}"),
        format!("film.nphi={n_phi}"),
    ];
    let (name, title) = match map {
        Map::Reynolds => {
            sets.extend([
                "film.cavitation=reynolds".into(),
                "film.qp=active-set".into(),
            ]);
            (
                "fig21_reed_film_pressure_2d",
                "Fig. 21: film under the bending reed (fem2d, gap h_0 + w(x), reynolds",
            )
        }
        Map::FullGap => (
            "fig23_reed_film_pressure_full_gap",
            "Fig. 23: film under the bending reed (fem2d, gap h_0 + w(x), full film",
        ),
    };
    let mut case = with(base, &sets)?;
    // Lift-off and rupture of this run (25.46 and 34.4 deg with the
    // cavity, 49.8 deg without), a first run to find them.
    let mut probe = case.clone();
    probe.run.output = "none".into();
    probe.run.profile_angles_deg.clear();
    let s = trace(&probe)?.summary;
    let (Some(lift_off), Some(rupture)) = (s.lift_off_deg, s.rupture_deg) else {
        return Err(CliError::Input(
            "the reed's film did not lift and rupture".into(),
        ));
    };
    case.run.profile_angles_deg = vec![lift_off + 0.5, 0.5 * (lift_off + rupture), rupture - 0.3];
    let (t, _) = trace_with_shapes(&case)?;
    let mut panels_data = Vec::new();
    let path = dir.join(format!("{name}.csv"));
    let csv_err = csv_error(&path);
    let mut w = csv::Writer::from_path(&path).map_err(&csv_err)?;
    w.write_record(["crank_deg", "r_m", "phi_rad", "p_pa", "cavitated"])
        .map_err(&csv_err)?;
    for (deg, p) in &t.profiles {
        for k in 0..p.radii.len() {
            w.write_record([
                format!("{}", (deg * 1e6).round() / 1e6),
                format!("{:e}", p.radii[k]),
                format!("{:e}", p.phi[k]),
                format!("{:e}", p.pressure[k]),
                format!("{}", u8::from(p.theta[k] == 0.0)),
            ])
            .map_err(&csv_err)?;
        }
        let caption = match nearest_record(&t, *deg) {
            Some(r) => format!(
                "{deg:.1} deg: w(x_p) {:.1} um, w'(x_p) {:.0} urad, cavity {:.1} %",
                r.lift * 1e6,
                r.tilt_x * 1e6,
                100.0 * r.cavity_fraction
            ),
            None => format!("{deg:.1} deg"),
        };
        let (rings, kpa, cavity) = heat_fields(p, n_phi);
        panels_data.push((caption, rings, kpa, cavity));
    }
    flush(&mut w, &path)?;
    let panels: Vec<HeatPanel> = panels_data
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
        &dir.join(name),
        &format!("{title}; rupture {rupture:.2} deg)"),
        (
            "angle from the tip side, phi (deg)",
            "radius (mm)",
            "p (kPa)",
        ),
        &panels,
    )
}

/// Fig. 22: the opening delay against the oil's viscosity, the reed (3
/// modes) on the level film and on the 2-D film (the gap linearised about
/// the port, and the full gap under the bending reed), and the plate of its static stiffness at the port `k_p`,
/// with the mass of its first mode there, `m_r / phi_1(x_p)^2` (the
/// plate's other keys the case's).
pub fn delay_against_viscosity(dir: &Path, base: &Case, quick: bool) -> Result<(), CliError> {
    let viscosities: Vec<f64> = if quick {
        vec![100.0, 400.0, 1000.0]
    } else {
        vec![50.0, 100.0, 200.0, 400.0, 700.0, 1000.0, 1500.0, 2000.0]
    };
    let reed = Reed::new(
        "reed",
        &ReedKeys::representative(),
        base.valve.hardware().outer_radius(),
    )?;
    let body = stiction_solver::valve::ReedBody::new(reed.clone());
    let (mass, _) = reed.equivalent_plate();
    let k_p = body.port_stiffness();
    let plate = vec![
        format!("valve.mass_kg={mass:e}"),
        format!("valve.k1_n_m={k_p:e}"),
    ];
    let reed_sets = vec!["valve.kind=reed".to_string()];
    let (n_r, n_phi) = if quick { (8, 32) } else { (16, 64) };
    let reed_2d = vec![
        "valve.kind=reed".to_string(),
        "film.model=fem2d".into(),
        "reed.gap=linear".into(),
        format!("film.nr={n_r}"),
        format!("film.nphi={n_phi}"),
    ];
    let mut reed_full = reed_2d.clone();
    reed_full[2] = "reed.gap=full".into();
    let jobs: Vec<(usize, f64, Vec<String>)> = viscosities
        .iter()
        .flat_map(|nu| {
            [(0, &reed_sets), (1, &plate), (2, &reed_2d), (3, &reed_full)].map(|(k, sets)| {
                let mut s = sets.clone();
                s.push(format!("film.viscosity_cst={nu}"));
                s.push("run.output=none".into());
                (k, *nu, s)
            })
        })
        .collect();
    // (series, viscosity, delay) of each run.
    type Delay = (usize, f64, Option<f64>);
    let delays: Vec<Result<Delay, CliError>> = jobs
        .par_iter()
        .map(|(k, nu, sets)| {
            let mut c = with(base, sets)?;
            c.run.profile_angles_deg.clear();
            Ok((*k, *nu, trace(&c)?.summary.delay_deg))
        })
        .collect();
    let mut series = vec![
        ("reed (3 modes)".to_string(), Vec::new()),
        (
            format!("plate (k_1 = {k_p:.0} N/m; m = {:.3} g)", mass * 1e3),
            Vec::new(),
        ),
        (
            format!("reed on the 2-D film (linear gap; {n_r} x {n_phi})"),
            Vec::new(),
        ),
        (
            format!("reed on the 2-D film (full gap h_0 + w(x); {n_r} x {n_phi})"),
            Vec::new(),
        ),
    ];
    for d in delays {
        let (k, nu, delay) = d?;
        if let Some(delay) = delay {
            series[k].1.push((nu, delay));
        }
    }
    let (name, x, y) = (
        "fig22_delay_reed_and_plate",
        "viscosity (cSt)",
        "opening delay (deg)",
    );
    write_series_csv(dir, name, x, y, &series)?;
    let s: Vec<Series> = series.iter().map(|(l, p)| Series::solid(l, p)).collect();
    line_chart_legend_below(
        &dir.join(name),
        "Fig. 22: opening delay, the reed and the plate of its port stiffness",
        x,
        y,
        &s,
    )
}
