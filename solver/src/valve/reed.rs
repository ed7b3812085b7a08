//! The reed valve's beam (docs/model.md, the reed valve): a uniform steel
//! strip clamped at `x = 0` and free at `x = L`, its clamped-free
//! Euler–Bernoulli modes, and what a valve needs of them: the frequencies,
//! the mode shapes and slopes at the port, the stop and the tip, the static
//! deflection of a modal sum, and the plate one mode on a level film is.
//!
//! Modes: `phi_n(x) = cosh(k x) - cos(k x) - sigma_n (sinh(k x) - sin(k x))`,
//! `k = beta_n / L`, `cos(beta_n) cosh(beta_n) = -1`, `sigma_n = (cosh
//! beta_n + cos beta_n)/(sinh beta_n + sin beta_n)`; so normalised
//! `int_0^L phi_n^2 dx = L` and `phi_n(L) = 2 (-1)^(n+1)`. Each mode obeys
//! `m_r (q_n'' + 2 zeta_s omega_n q_n' + omega_n^2 q_n) = Q_n` with
//! `omega_n = beta_n^2 sqrt(EI / (m' L^4))`, `EI = E b t^3 / 12`, `m' =
//! rho b t`, `m_r = m' L`.
//!
//! The printed form loses digits to cancellation as the modes rise (`cosh`
//! and `sigma sinh` both near `e^(beta)/2`: 3e-9 at mode 6, 0.22 at mode 12
//! against 50-digit arithmetic): the shapes are
//! evaluated with `cosh y - sigma sinh y = (1 - sigma) e^y / 2 + (1 + sigma)
//! e^-y / 2` and `(1 - sigma) e^beta / 2` in a form without cancellation.

use crate::error::check_key as check;
use crate::SolverError;

/// Modes a reed may have, at most (the twelfth is at 1.9 MHz for the
/// representative reed: beyond it the film, not the beam, sets the time
/// scale).
pub const MAX_MODES: usize = 12;

/// `beta_n`, the `n`-th positive root (n >= 1) of `cos(b) cosh(b) = -1`,
/// by Newton's method on `cos(b) + 1/cosh(b)` (the same roots, without the
/// growth of `cosh`) from `(2n - 1) pi / 2` (1.875 for the first).
pub fn beta(n: usize) -> f64 {
    let mut b = if n <= 1 {
        1.875
    } else {
        (2.0 * n as f64 - 1.0) * std::f64::consts::FRAC_PI_2
    };
    for _ in 0..50 {
        let sech = 1.0 / b.cosh();
        let g = b.cos() + sech;
        let dg = -b.sin() - sech * b.tanh();
        let step = g / dg;
        b -= step;
        if step.abs() <= 1e-16 * b {
            break;
        }
    }
    b
}

/// One clamped-free mode: its root `beta_n` and what its shape needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    pub beta: f64,
    /// `sigma_n`.
    pub sigma: f64,
    /// `(1 - sigma_n) e^beta / 2`, the growing exponential's coefficient
    /// (`1 - sigma` alone cancels to nothing as `beta` grows).
    grow: f64,
}

impl Mode {
    /// The `n`-th mode (n >= 1).
    pub fn new(n: usize) -> Self {
        let b = beta(n);
        // 1 - sigma = (sinh b + sin b - cosh b - cos b)/(sinh b + sin b)
        // = (sin b - cos b - e^-b)/(sinh b + sin b), and 2 (sinh b + sin b)
        // e^-b = 1 - e^-2b + 2 sin b e^-b: no cancellation, no overflow.
        let e = (-b).exp();
        Mode {
            beta: b,
            sigma: (b.cosh() + b.cos()) / (b.sinh() + b.sin()),
            grow: (b.sin() - b.cos() - e) / (1.0 - e * e + 2.0 * b.sin() * e),
        }
    }

    /// `(phi(y), dphi/dy)` at `y = beta x / L` in `[0, beta]`.
    fn at(&self, y: f64) -> (f64, f64) {
        let s = self.sigma;
        // (1 - sigma) e^y / 2 = grow e^(y - beta).
        let grow = self.grow * (y - self.beta).exp();
        let decay = 0.5 * (1.0 + s) * (-y).exp();
        let phi = grow + decay - y.cos() + s * y.sin();
        let dphi = grow - decay + y.sin() + s * y.cos();
        (phi, dphi)
    }
}

/// The reed (`[reed]` or `[discharge_reed]`, docs/model.md, the reed
/// valve): its keys, checked, the stop's position resolved, and its modes.
#[derive(Debug, Clone, PartialEq)]
pub struct Reed {
    pub keys: ReedKeys,
    /// Where the stop bears, `x_s` in `(0, L]` (the tip unless given), m.
    pub stop_position: f64,
    /// The modes, `keys.modes` of them.
    pub modes: Vec<Mode>,
}

/// The keys of a reed (SI units), for building one with checks that name
/// them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReedKeys {
    /// Free length `L` from the clamp, m.
    pub length: f64,
    /// Width `b`, m.
    pub width: f64,
    /// Thickness `t_r`, m.
    pub thickness: f64,
    /// Young's modulus `E`, Pa.
    pub youngs_modulus: f64,
    /// Density `rho_r`, kg/m^3.
    pub density: f64,
    /// Port centre `x_p` on the centre line, m.
    pub port_position: f64,
    /// Modes `N`, 1 to [`MAX_MODES`].
    pub modes: usize,
    /// Structural damping ratio `zeta_s` of every mode.
    pub damping_ratio: f64,
    /// Stop height above the seat plane (0: no stop), m.
    pub stop_height: f64,
    /// Where the stop bears, m; None: the tip.
    pub stop_position: Option<f64>,
    /// Stiffness of the stop's stage, N/m.
    pub stop_stiffness: f64,
}

impl ReedKeys {
    /// The representative reed (docs/model.md): 30 x 20 x 0.3 mm valve
    /// steel, the port at 20 mm, three modes, 2 % damping, a stop 2 mm
    /// above the seat at the tip.
    pub fn representative() -> Self {
        ReedKeys {
            length: 0.030,
            width: 0.020,
            thickness: 3.0e-4,
            youngs_modulus: 2.07e11,
            density: 7850.0,
            port_position: 0.020,
            modes: 3,
            damping_ratio: 0.02,
            stop_height: 2.0e-3,
            stop_position: None,
            stop_stiffness: 60000.0,
        }
    }
}

impl Reed {
    /// The reed of `keys` over a land of outer radius `outer_radius` (m),
    /// checked; messages name `table.key` (`table` is `reed` or
    /// `discharge_reed`).
    pub fn new(table: &str, keys: &ReedKeys, outer_radius: f64) -> Result<Self, SolverError> {
        let k = |key: &str| format!("{table}.{key}");
        let positive = |name: &str, v: f64| -> Result<f64, SolverError> {
            check(&k(name), v, "finite and > 0", |v| v > 0.0)
        };
        let length = positive("length_m", keys.length)?;
        let width = positive("width_m", keys.width)?;
        positive("thickness_m", keys.thickness)?;
        positive("youngs_modulus_pa", keys.youngs_modulus)?;
        positive("density_kg_m3", keys.density)?;
        let port_position = positive("port_position_m", keys.port_position)?;
        if 2.0 * outer_radius > width {
            return Err(SolverError::Case(format!(
                "{} = {} is narrower than the land it must cover (2 R_o = {} m: valve.port_radius_m times valve.land_ratio, twice)",
                k("width_m"),
                crate::decimal(width),
                crate::decimal(2.0 * outer_radius)
            )));
        }
        if port_position + outer_radius > length {
            return Err(SolverError::Case(format!(
                "the land runs past the reed's tip: {} + R_o = {} m > {} = {}",
                k("port_position_m"),
                crate::decimal(port_position + outer_radius),
                k("length_m"),
                crate::decimal(length)
            )));
        }
        if keys.modes == 0 || keys.modes > MAX_MODES {
            return Err(SolverError::Case(format!(
                "{} must be a whole number in [1, {MAX_MODES}], got {}",
                k("modes"),
                keys.modes
            )));
        }
        check(&k("damping_ratio"), keys.damping_ratio, "in [0, 1)", |v| {
            (0.0..1.0).contains(&v)
        })?;
        check(
            &k("stop_height_m"),
            keys.stop_height,
            "finite and >= 0 (0: no stop)",
            |v| v >= 0.0,
        )?;
        let stop_position = match keys.stop_position {
            None => length,
            Some(x) => check(&k("stop_position_m"), x, "in (0, length_m]", |v| {
                v > 0.0 && v <= length
            })?,
        };
        positive("stop_stiffness_n_m", keys.stop_stiffness)?;
        Ok(Reed {
            keys: *keys,
            stop_position,
            modes: (1..=keys.modes).map(Mode::new).collect(),
        })
    }

    /// `EI = E b t^3 / 12`, N m^2.
    pub fn bending_stiffness(&self) -> f64 {
        self.keys.youngs_modulus * self.keys.width * self.keys.thickness.powi(3) / 12.0
    }

    /// `m' = rho b t`, kg/m.
    pub fn mass_per_length(&self) -> f64 {
        self.keys.density * self.keys.width * self.keys.thickness
    }

    /// `m_r = m' L`, kg.
    pub fn mass(&self) -> f64 {
        self.mass_per_length() * self.keys.length
    }

    /// `omega_n = beta_n^2 sqrt(EI / (m' L^4))` of mode `n` (0-based), rad/s.
    pub fn omega(&self, n: usize) -> f64 {
        let b = self.modes[n].beta;
        b * b
            * (self.bending_stiffness() / (self.mass_per_length() * self.keys.length.powi(4)))
                .sqrt()
    }

    /// `(phi_n(x), phi_n'(x))` of mode `n` (0-based) at `x` in `[0, L]`
    /// (1, 1/m).
    pub fn shape(&self, n: usize, x: f64) -> (f64, f64) {
        let m = &self.modes[n];
        let k = m.beta / self.keys.length;
        let (phi, dphi) = m.at(k * x);
        (phi, k * dphi)
    }

    /// The deflection `w(x) = sum_n q_n phi_n(x)` of modal coordinates `q`, m.
    pub fn deflection(&self, q: &[f64], x: f64) -> f64 {
        q.iter()
            .enumerate()
            .map(|(n, qn)| qn * self.shape(n, x).0)
            .sum()
    }

    /// The static deflection at `x` of the first `modes` modes under a
    /// point load `load` (N) at `x_load`: `sum_n load phi_n(x_load)
    /// phi_n(x) / (m_r omega_n^2)`, m (the modal sum of the cantilever's
    /// `load x^3 / (3 EI)` at `x = x_load`).
    pub fn static_deflection(&self, load: f64, x_load: f64, x: f64, modes: usize) -> f64 {
        let m_r = self.mass();
        (0..modes.min(self.modes.len()))
            .map(|n| {
                let w = self.omega(n);
                load * self.shape(n, x_load).0 * self.shape(n, x).0 / (m_r * w * w)
            })
            .sum()
    }

    /// The beam's static stiffness at the port, `3 EI / x_p^3`, N/m.
    pub fn port_stiffness(&self) -> f64 {
        3.0 * self.bending_stiffness() / self.keys.port_position.powi(3)
    }

    /// The plate that one mode on a level film is: the mass
    /// `m_r / phi_1(x_p)^2` (kg) and the stiffness `m_r omega_1^2 /
    /// phi_1(x_p)^2` (N/m) that give the port lift `z = q_1 phi_1(x_p)`
    /// the plate's equation `m z'' + k z = F`.
    pub fn equivalent_plate(&self) -> (f64, f64) {
        let p = self.shape(0, self.keys.port_position).0;
        let m = self.mass() / (p * p);
        let w = self.omega(0);
        (m, m * w * w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn representative(modes: usize) -> Reed {
        let keys = ReedKeys {
            modes,
            ..ReedKeys::representative()
        };
        Reed::new("reed", &keys, 8.4e-3).unwrap()
    }

    /// `int_0^L f dx` by 64-point Gauss–Legendre on 16 panels.
    fn integral(l: f64, f: impl Fn(f64) -> f64) -> f64 {
        let rule = stiction_mesh::quadrature::GaussLegendre::new(20);
        let panels = 16;
        (0..panels)
            .map(|j| {
                let (a, b) = (
                    l * j as f64 / panels as f64,
                    l * (j + 1) as f64 / panels as f64,
                );
                rule.points(a, b).map(|(x, w)| w * f(x)).sum::<f64>()
            })
            .sum()
    }

    #[test]
    fn roots_solve_the_frequency_equation_and_match_the_printed_values() {
        for (n, printed) in [(1, 1.8751041), (2, 4.6940911), (3, 7.8547574)] {
            assert!((beta(n) - printed).abs() < 1e-7, "beta_{n} = {}", beta(n));
        }
        for n in 1..=MAX_MODES {
            let b = beta(n);
            // cos b cosh b + 1 relative to cosh b (its size): zero to the
            // rounding of cos near its zero, an ulp of b (2 b eps).
            let residual = (b.cos() + 1.0 / b.cosh()).abs();
            assert!(residual <= 2.0 * b * f64::EPSILON, "beta_{n}: {residual:e}");
            if n > 1 {
                assert!(b > beta(n - 1) + 2.0, "roots in order");
            }
        }
    }

    #[test]
    fn modes_are_orthonormal_and_end_at_two() {
        let r = representative(MAX_MODES);
        let l = r.keys.length;
        for m in 0..MAX_MODES {
            let tip = r.shape(m, l).0;
            let expect = if m % 2 == 0 { 2.0 } else { -2.0 };
            assert!((tip - expect).abs() < 1e-12, "phi_{}(L) = {tip}", m + 1);
            let (root, slope) = r.shape(m, 0.0);
            assert!(
                root.abs() < 1e-14 && slope.abs() < 1e-9,
                "clamped: {root} {slope}"
            );
            for n in m..MAX_MODES {
                let ip = integral(l, |x| r.shape(m, x).0 * r.shape(n, x).0) / l;
                let expect = if m == n { 1.0 } else { 0.0 };
                assert!(
                    (ip - expect).abs() < 1e-12,
                    "<phi_{}, phi_{}> = {ip}",
                    m + 1,
                    n + 1
                );
            }
        }
    }

    #[test]
    fn slopes_are_the_shapes_derivatives() {
        let r = representative(MAX_MODES);
        for n in 0..MAX_MODES {
            for x in [0.003, 0.0137, 0.02, 0.0299] {
                let d = 1e-7;
                let fd = (r.shape(n, x + d).0 - r.shape(n, x - d).0) / (2.0 * d);
                let slope = r.shape(n, x).1;
                let scale = r.modes[n].beta / r.keys.length;
                assert!(
                    (fd - slope).abs() < 1e-6 * scale,
                    "mode {}: {fd} vs {slope}",
                    n + 1
                );
            }
        }
    }

    #[test]
    fn the_representative_reed() {
        let r = representative(3);
        let f1 = r.omega(0) / (2.0 * std::f64::consts::PI);
        assert!((f1 - 276.5).abs() < 0.05, "f_1 = {f1}");
        let p = r.shape(0, r.keys.port_position).0;
        assert!((p - 1.0939).abs() < 5e-5, "phi_1(x_p) = {p}");
        assert!(
            (r.port_stiffness() - 3493.0).abs() < 0.5,
            "{}",
            r.port_stiffness()
        );
        assert!((r.mass() - 1.413e-3).abs() < 1e-6, "{}", r.mass());
        let (m, k) = r.equivalent_plate();
        assert!((k / m - r.omega(0).powi(2)).abs() < 1e-9 * k / m);
    }

    #[test]
    fn static_deflection_converges_to_the_cantilever_at_third_order() {
        let r = representative(MAX_MODES);
        let exact = 1.0 * r.keys.port_position.powi(3) / (3.0 * r.bending_stiffness());
        let err: Vec<f64> = (1..=MAX_MODES)
            .map(|n| {
                (r.static_deflection(1.0, r.keys.port_position, r.keys.port_position, n) / exact
                    - 1.0)
                    .abs()
            })
            .collect();
        assert!(err[0] < 0.05, "one mode {}", err[0]);
        // Fitted order over N = 4..12 (the sum's tail ~ sum beta_n^-4
        // phi_n(x_p)^2 ~ N^-3).
        let xs: Vec<f64> = (4..=MAX_MODES).map(|n| (n as f64).ln()).collect();
        let ys: Vec<f64> = (4..=MAX_MODES).map(|n| err[n - 1].ln()).collect();
        let (mx, my) = (
            xs.iter().sum::<f64>() / xs.len() as f64,
            ys.iter().sum::<f64>() / ys.len() as f64,
        );
        let slope = xs
            .iter()
            .zip(&ys)
            .map(|(x, y)| (x - mx) * (y - my))
            .sum::<f64>()
            / xs.iter().map(|x| (x - mx).powi(2)).sum::<f64>();
        assert!((-slope - 3.0).abs() < 0.5, "order {}: {err:?}", -slope);
    }

    #[test]
    fn bad_keys_are_refused_by_name() {
        let base = ReedKeys::representative();
        for (keys, r_o, name) in [
            (
                ReedKeys {
                    width: 0.015,
                    ..base
                },
                8.4e-3,
                "reed.width_m",
            ),
            (
                ReedKeys {
                    port_position: 0.025,
                    ..base
                },
                8.4e-3,
                "reed.port_position_m",
            ),
            (
                ReedKeys {
                    length: -0.03,
                    ..base
                },
                8.4e-3,
                "reed.length_m",
            ),
            (
                ReedKeys {
                    thickness: 0.0,
                    ..base
                },
                8.4e-3,
                "reed.thickness_m",
            ),
            (
                ReedKeys {
                    youngs_modulus: f64::NAN,
                    ..base
                },
                8.4e-3,
                "reed.youngs_modulus_pa",
            ),
            (
                ReedKeys {
                    density: -1.0,
                    ..base
                },
                8.4e-3,
                "reed.density_kg_m3",
            ),
            (ReedKeys { modes: 0, ..base }, 8.4e-3, "reed.modes"),
            (
                ReedKeys {
                    modes: MAX_MODES + 1,
                    ..base
                },
                8.4e-3,
                "reed.modes",
            ),
            (
                ReedKeys {
                    damping_ratio: 1.0,
                    ..base
                },
                8.4e-3,
                "reed.damping_ratio",
            ),
            (
                ReedKeys {
                    damping_ratio: -0.1,
                    ..base
                },
                8.4e-3,
                "reed.damping_ratio",
            ),
            (
                ReedKeys {
                    stop_position: Some(0.031),
                    ..base
                },
                8.4e-3,
                "reed.stop_position_m",
            ),
            (
                ReedKeys {
                    stop_position: Some(0.0),
                    ..base
                },
                8.4e-3,
                "reed.stop_position_m",
            ),
        ] {
            let e = Reed::new("reed", &keys, r_o).unwrap_err().to_string();
            assert!(e.contains(name), "{name}: {e}");
        }
        let e = Reed::new(
            "discharge_reed",
            &ReedKeys {
                width: 0.01,
                ..base
            },
            8.4e-3,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("discharge_reed.width_m"), "{e}");
    }
}
