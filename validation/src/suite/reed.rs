//! The reed's beam (docs/model.md, the reed valve): its clamped-free
//! modes against roots found independently, their orthonormality, and the
//! modal sum's static deflection against the cantilever's closed form.

use stiction_mesh::quadrature::GaussLegendre;
use stiction_solver::case::Case;
use stiction_solver::stroke::{Simulation, Summary};
use stiction_solver::valve::coupling::FilmForceModel;
use stiction_solver::valve::reed::{Reed, ReedKeys, MAX_MODES};
use stiction_solver::SolverError;

use crate::cavity::bisect;
use crate::closed_form_film::film_for_case;
use crate::convergence::{Criteria, Series};

/// The representative reed with every mode this program allows, over the
/// representative land (`R_o` = 8.4 mm).
fn reed() -> Result<Reed, SolverError> {
    let keys = ReedKeys {
        modes: MAX_MODES,
        ..ReedKeys::representative()
    };
    Reed::new("reed", &keys, 8.4e-3)
}

/// The `n`-th root of `cos b cosh b = -1` by bisection on `cos b + 1/cosh
/// b` in `[(n - 1) pi, n pi]` (one root each), an algorithm of its own
/// beside the solver's Newton iteration.
fn bisected_beta(n: usize) -> f64 {
    let pi = std::f64::consts::PI;
    bisect((n as f64 - 1.0) * pi + 1e-9, n as f64 * pi, |b| {
        b.cos() + 1.0 / b.cosh()
    })
}

/// The reed's series: frequencies against the bisected roots, the modes'
/// orthonormality, the static deflection at the port as modes are added.
pub fn reed_series() -> Result<Vec<Series>, SolverError> {
    let r = reed()?;
    let l = r.keys.length;
    let scale = (r.bending_stiffness() / (r.mass_per_length() * l.powi(4))).sqrt();
    let frequencies: Vec<(usize, f64, f64)> = (1..=MAX_MODES)
        .map(|n| {
            let b = bisected_beta(n);
            let expect = b * b * scale;
            (n, 1.0 / n as f64, (r.omega(n - 1) / expect - 1.0).abs())
        })
        .collect();
    // <phi_m, phi_n> / L against delta_mn, the worst pair among the first N
    // modes, by 20-point Gauss-Legendre on 32 panels.
    let rule = GaussLegendre::new(20);
    let panels = 32;
    let inner = |m: usize, n: usize| -> f64 {
        (0..panels)
            .map(|j| {
                let (a, b) = (
                    l * j as f64 / panels as f64,
                    l * (j + 1) as f64 / panels as f64,
                );
                rule.points(a, b)
                    .map(|(x, w)| w * r.shape(m, x).0 * r.shape(n, x).0)
                    .sum::<f64>()
            })
            .sum::<f64>()
            / l
    };
    let mut worst = 0.0f64;
    let orthonormal: Vec<(usize, f64, f64)> = (0..MAX_MODES)
        .map(|n| {
            for m in 0..=n {
                let delta = if m == n { 1.0 } else { 0.0 };
                worst = worst.max((inner(m, n) - delta).abs());
            }
            (n + 1, 1.0 / (n + 1) as f64, worst)
        })
        .collect();
    let exact = r.keys.port_position.powi(3) / (3.0 * r.bending_stiffness());
    let statics: Vec<(usize, f64, f64)> = (1..=MAX_MODES)
        .map(|n| {
            let w = r.static_deflection(1.0, r.keys.port_position, r.keys.port_position, n);
            (n, 1.0 / n as f64, (w / exact - 1.0).abs())
        })
        .collect();
    Ok(vec![
        Series::new(
            "reed-modes (N=mode n)",
            "omega_n against bisected beta_n (rel)",
            &frequencies,
            Criteria::exact(1e-12),
        ),
        Series::new(
            "reed-modes (N=modes)",
            "max |<phi_m, phi_n>/L - delta_mn|",
            &orthonormal,
            Criteria::exact(1e-12),
        ),
        Series::new(
            "reed-static (N=modes)",
            "w(x_p) against P x_p^3/(3 EI) (rel)",
            &statics,
            Criteria::fitted(2.5),
        ),
    ])
}

/// A stroke of the case with the overrides `sets` (no rows), its summary.
fn stroke(sets: &[String]) -> Result<Summary, SolverError> {
    let mut c = Case::default();
    for s in sets {
        c.set(s)?;
    }
    c.run.output = "none".into();
    c.run.profile_angles_deg.clear();
    c.validate()?;
    let mut film = film_for_case(&c)?;
    let film = film.as_deref_mut().map(|f| f as &mut dyn FilmForceModel);
    Simulation::from_case(&c, film)?.run(|_| Ok(()), |_, _| Ok(()))
}

/// The reed on the film in the stroke: one mode on the level film (no
/// structural damping, no stop) against `stiction run` of its equivalent
/// plate as `run.rtol` tightens (N = -log10 rtol; they agree to the
/// integration's error and, at the last, to the event tolerance 1e-10 s =
/// 1.05e-6 deg), and the 2-D film with the gap linearised about the port
/// and with the full gap under the bending reed: the rupture's change from
/// one mesh to the next finer (N = n_r), and the change of their
/// difference.
pub fn reed_stroke_series() -> Result<Vec<Series>, SolverError> {
    let keys = ReedKeys {
        modes: 1,
        ..ReedKeys::representative()
    };
    let (m, k) = Reed::new("reed", &keys, 8.4e-3)?.equivalent_plate();
    let plate = [
        format!("valve.mass_kg={m:e}"),
        format!("valve.k1_n_m={k:e}"),
        format!("valve.k2_n_m={k:e}"),
        "valve.stop_height_m=1".into(),
    ];
    let reed = [
        "valve.kind=reed".to_string(),
        "reed.modes=1".into(),
        "reed.damping_ratio=0".into(),
        "reed.stop_height_m=0".into(),
    ];
    let (mut rupture, mut impact, mut eta) = (Vec::new(), Vec::new(), Vec::new());
    for rtol in [1e-6, 1e-8, 1e-10] {
        let with = |base: &[String]| {
            let mut s = base.to_vec();
            s.push(format!("run.rtol={rtol:e}"));
            stroke(&s)
        };
        let (a, b) = (with(&reed)?, with(&plate)?);
        let n = (-f64::log10(rtol)).round() as usize;
        let d = |x: Option<f64>, y: Option<f64>| match (x, y) {
            (Some(x), Some(y)) => (x - y).abs(),
            _ => f64::INFINITY,
        };
        rupture.push((n, rtol, d(a.rupture_deg, b.rupture_deg)));
        impact.push((n, rtol, d(a.first_impact_deg, b.first_impact_deg)));
        eta.push((
            n,
            rtol,
            (a.volumetric_efficiency - b.volumetric_efficiency).abs(),
        ));
    }
    // The rupture on the 2-D film, the gap linearised and full, n_r = 8,
    // 16, 32, and the mass-conserving film under the full gap, n_r = 4, 8,
    // 16 (its 32 x 128 stroke alone takes a minute; 34.427 deg there,
    // measured, continues the series at order 2.3) (n_phi = 4 n_r).
    let mut ruptures = [Vec::new(), Vec::new(), Vec::new()];
    let films = [
        ("linear", "none", 8),
        ("full", "none", 8),
        ("full", "jfo", 4),
    ];
    for (g, (gap, cavitation, coarsest)) in films.iter().enumerate() {
        for nr in [*coarsest, 2 * coarsest, 4 * coarsest] {
            let nphi = 4 * nr;
            let s = stroke(&[
                "valve.kind=reed".into(),
                "film.model=fem2d".into(),
                format!("reed.gap={gap}"),
                format!("film.cavitation={cavitation}"),
                format!("film.nr={nr}"),
                format!("film.nphi={nphi}"),
            ])?;
            let r = s
                .rupture_deg
                .ok_or_else(|| SolverError::Case("the reed's 2-D film did not rupture".into()))?;
            ruptures[g].push((nr, r));
        }
    }
    let changes = |r: &[(usize, f64)]| -> Vec<(usize, f64, f64)> {
        r.windows(2)
            .map(|w| (w[0].0, 1.0 / w[0].0 as f64, (w[1].1 - w[0].1).abs()))
            .collect()
    };
    let mesh = changes(&ruptures[0]);
    let full = changes(&ruptures[1]);
    let jfo = changes(&ruptures[2]);
    // The full gap against the linear one: the difference's change from
    // one mesh to the next (it converges: it is the curvature's).
    let difference: Vec<(usize, f64)> = ruptures[0]
        .iter()
        .zip(&ruptures[1])
        .map(|(l, f)| (l.0, l.1 - f.1))
        .collect();
    let difference = changes(&difference);
    // Measured: rupture 8.5e-8, 2.0e-9, 5.1e-7 deg (the last at the event
    // tolerance); first impact 2.7e-9, 3.5e-8, 2.8e-7 deg; eta_v 1.2e-5
    // (the closing's chatter follows the integration error at 1e-6),
    // 4.4e-7, 5.1e-9.
    Ok(vec![
        Series::new(
            "reed-stroke plate rupture (N=-log10 rtol)",
            "|rupture, 1 mode - equivalent plate| (deg)",
            &rupture,
            Criteria::exact(2.1e-6),
        ),
        Series::new(
            "reed-stroke plate impact (N=-log10 rtol)",
            "|first impact, 1 mode - equivalent plate| (deg)",
            &impact,
            Criteria::exact(2.1e-6),
        ),
        Series::new(
            "reed-stroke plate eta_v (N=-log10 rtol)",
            "|eta_v, 1 mode - equivalent plate|",
            &eta,
            Criteria::exact(2e-5).with_tolerance_at(10, 5e-8),
        ),
        Series::new(
            "reed-stroke fem2d-linear (N=n_r, n_phi=4 n_r)",
            "|rupture(N) - rupture(2N)| (deg)",
            &mesh,
            Criteria::fitted(1.5),
        ),
        Series::new(
            "reed-stroke fem2d-full (N=n_r, n_phi=4 n_r)",
            "|rupture(N) - rupture(2N)| (deg)",
            &full,
            Criteria::fitted(1.5),
        ),
        Series::new(
            "reed-stroke fem2d-full jfo (N=n_r, n_phi=4 n_r)",
            "|rupture(N) - rupture(2N)| (deg)",
            &jfo,
            Criteria::fitted(1.5),
        ),
        Series::new(
            "reed-stroke full-linear (N=n_r, n_phi=4 n_r)",
            "change of rupture(linear) - rupture(full) from N to 2N (deg)",
            &difference,
            Criteria::fitted(1.5),
        ),
    ])
}
