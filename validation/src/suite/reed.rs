//! The reed's beam (docs/model.md, the reed valve): its clamped-free
//! modes against roots found independently, their orthonormality, and the
//! modal sum's static deflection against the cantilever's closed form.

use stiction_mesh::quadrature::GaussLegendre;
use stiction_solver::valve::reed::{Reed, ReedKeys, MAX_MODES};
use stiction_solver::SolverError;

use crate::cavity::bisect;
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
