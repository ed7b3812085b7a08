//! The edge contact of a tilting plate (docs/model.md, edge contact): the
//! pivot's kinematics on two coupled `fem2d` strokes at 16 x 64 cells, the
//! full film at `a_0 = 2.8e-3` (it pivots until rupture) and a case that
//! releases (50 cSt, `k_t = 20 N m/rad`, `zeta_r = 0.5`, `a_0 = 2.9e-3`).
//!
//! While pivoting the lift is computed from the tilts, so the contact gap
//! holds to round-off (measured 5.4e-21 m); the contact force is
//! non-negative up to the release, where the event leaves it zero to the
//! event tolerance (measured `-6.9e-14 N` of a 36.1 N peak).

use stiction_solver::case::Case;
use stiction_solver::stroke::{Record, Simulation, Summary};
use stiction_solver::SolverError;

use super::{R_I, X};
use crate::closed_form_film::film_for_case;
use crate::convergence::{Criteria, Series};

/// A coupled stroke of the default case with `sets`, its rows and summary.
fn stroke(sets: &[&str]) -> Result<(Summary, Vec<Record>), SolverError> {
    let mut case = Case::default();
    case.run.profile_angles_deg.clear();
    for s in sets {
        case.set(s)?;
    }
    let mut film = film_for_case(&case)?
        .ok_or_else(|| SolverError::Case("the default case has a film".into()))?;
    let mut sim = Simulation::from_case(&case, Some(film.as_mut()))?;
    let mut rows = Vec::new();
    let summary = sim.run(
        |r| {
            rows.push(*r);
            Ok(())
        },
        |_, _| Ok(()),
    )?;
    Ok((summary, rows))
}

/// A case whose pivot ends by the contact force falling through zero: a
/// thinner oil (50 cSt) under a stiffer tilt spring (20 N m/rad), rupture
/// at `zeta_r = 0.5`, rest tilt 2.9e-3 rad (measured: the thin edge lands
/// at 37.95 deg, the tilt spring lifts it off at 44.25, rupture at 45.02).
pub const RELEASE_CASE: &[&str] = &[
    "film.model=fem2d",
    "film.initial_tilt_rad=2.9e-3",
    "film.viscosity_cst=50",
    "rupture.damping_ratio=0.5",
    "valve.tilt_stiffness_n_m_rad=20",
];

/// The thin edge's gap above `h_r` in a row, m.
fn clearance(r: &Record, r_o: f64, h_r: f64) -> f64 {
    r.film_gap - r_o * r.tilt_x.hypot(r.tilt_y) - h_r
}

/// The pivot's kinematics: `|g - h_r|` while pivoting, m; the contact
/// force's most negative value over its peak; on the releasing case the
/// release itself before rupture.
pub fn contact_series() -> Result<Vec<Series>, SolverError> {
    let (r_o, h_r) = (X * R_I, Case::default().film.roughness_m);
    let cases: [(&str, &[&str]); 2] = [
        (
            "pinned",
            &["film.model=fem2d", "film.initial_tilt_rad=2.8e-3"],
        ),
        ("release", RELEASE_CASE),
    ];
    let size = (X - 1.0) * R_I / 16.0;
    let mut out = Vec::new();
    for (name, sets) in cases {
        let (s, rows) = stroke(sets)?;
        let pinned: Vec<&Record> = rows.iter().filter(|r| r.contact_force != 0.0).collect();
        if s.edge_contact_deg.is_none() || pinned.is_empty() {
            return Err(SolverError::Case(format!(
                "edge-contact [{name}]: the thin edge never landed"
            )));
        }
        let gap = pinned
            .iter()
            .map(|r| clearance(r, r_o, h_r).abs())
            .fold(0.0, f64::max);
        let peak = pinned.iter().map(|r| r.contact_force).fold(0.0, f64::max);
        let low = pinned.iter().map(|r| r.contact_force).fold(0.0, f64::min);
        out.push(Series::new(
            &format!("edge-contact [{name}]"),
            "max |g - h_r| pivoting (m)",
            &[(16, size, gap)],
            Criteria::exact(1e-18),
        ));
        out.push(Series::new(
            &format!("edge-contact [{name}]"),
            "max(-lambda)/max lambda",
            &[(16, size, (-low).max(0.0) / peak)],
            Criteria::exact(1e-9),
        ));
        if name == "release" {
            // Released, and before the rupture: 1 when it is not.
            let released = match (s.pivot_release_deg, s.rupture_deg) {
                (Some(r), Some(up)) if r < up => 0.0,
                _ => 1.0,
            };
            out.push(Series::new(
                "edge-contact [release]",
                "no release before rupture (0/1)",
                &[(16, size, released)],
                Criteria::exact(0.5),
            ));
        }
    }
    Ok(out)
}
