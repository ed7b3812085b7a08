//! Limits of the closed forms: the narrow land and the Stefan disc.

use stiction_solver::FilmState;

use super::film_cases::flat;
use super::{H0, MU, R_I, X};
use crate::closed_form::{self, FlatFilm};
use crate::convergence::{Criteria, Series};

/// The narrow-land scaling `Phi_v / ((4/3) eps^3) - 1 = O(eps)` for
/// `eps = 10^-1 .. 10^-5`, reported as a first-order series in `eps`
/// (the `N` column is `1/eps`).
pub fn narrow_land_series() -> Series {
    let data: Vec<(usize, f64, f64)> = (1..=5)
        .map(|k| {
            let eps = 10f64.powi(-k);
            let x = 1.0 + eps;
            (
                10usize.pow(k as u32),
                eps,
                (closed_form::phi_v(x) / closed_form::phi_v_narrow(x) - 1.0).abs(),
            )
        })
        .collect();
    Series::new(
        "narrow-land (N=1/eps)",
        "Phi_v/(4/3 eps^3) - 1",
        &data,
        Criteria::order(1.0, 0.05, 0.0),
    )
}

/// The Stefan limit: `F_v/F_Stefan` from Eq. 15 against the ratio formula
/// `1 - X^-4 - (1 - X^-2)^2/ln X`, for `X = 10^1 .. 10^6` (an identity
/// between two forms; the error is round-off).
pub fn stefan_limit_series() -> Series {
    let data: Vec<(usize, f64, f64)> = (1..=6)
        .map(|k| {
            let x = 10f64.powi(k);
            let r_o = X * R_I;
            let f = FlatFilm {
                r_inner: r_o / x,
                land_ratio: x,
                ..flat(
                    x,
                    FilmState {
                        gap: H0,
                        gap_rate: 1e-3,
                        p_suction: 1e5,
                        p_cylinder: 1e5,
                    },
                    0.0,
                    0.0,
                )
            };
            let ratio = f.viscous_force() / closed_form::stefan_force(r_o, MU, H0, 1e-3);
            (
                10usize.pow(k as u32),
                1.0 / x,
                (ratio / closed_form::stefan_ratio(x) - 1.0).abs(),
            )
        })
        .collect();
    Series::new(
        "stefan-limit (N=X)",
        "ratio formula (rel)",
        &data,
        Criteria::exact(1e-13),
    )
}
