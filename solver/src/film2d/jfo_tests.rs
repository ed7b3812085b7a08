use super::*;
use crate::{CavitatingFilm, FilmParams, FilmSettings, FilmState, QpSettings, SolverError};

const H0: f64 = 25.4e-6;
const P: f64 = 1e5;
const P_CAV: f64 = 3e4;

fn film(n_r: usize, n_phi: usize, scheme: JfoScheme) -> Result<Jfo2dFilm, SolverError> {
    Jfo2dFilm::new(
        Film2dParams::default(),
        Film2dSettings {
            n_r,
            n_phi,
            ..Default::default()
        },
        P_CAV,
        QpMethod::ActiveSet,
        scheme,
    )
}

/// The 100 Hz squeeze `h = h_0 (1 + 0.5 sin 2 pi f t)`: it opens (the film
/// cavitates) and closes again (it re-forms).
fn gap(t: f64) -> f64 {
    H0 * (1.0 + 0.5 * (2.0 * PI * 100.0 * t).sin())
}

fn pose(t: f64, tilt: f64) -> Pose {
    Pose {
        gap: gap(t),
        tilt_x: tilt * (2.0 * PI * 100.0 * t).cos(),
        tilt_y: 0.5 * tilt * (2.0 * PI * 100.0 * t).sin(),
        p_suction: P,
        p_cylinder: P,
        ..Default::default()
    }
}

/// A level valve: the 2-D film is the 1-D `jfo` film on every ray, step
/// for step, through the cavity's opening and its re-forming.
#[test]
fn a_level_valve_is_the_one_dimensional_film_on_every_ray() -> Result<(), SolverError> {
    let (n_r, n_phi) = (12, 16);
    let mut f2 = film(n_r, n_phi, JfoScheme::Bdf2)?;
    let mut f1 = CavitatingFilm::new(
        FilmParams::new(7e-3, 8.4e-3, 0.38),
        FilmSettings::default().elements(n_r),
        P_CAV,
        QpSettings {
            method: QpMethod::ActiveSet,
            ..Default::default()
        },
    )?;
    f2.reset_full_film(&pose(0.0, 0.0))?;
    f1.reset_full_film(H0)?;
    let dt = 1e-2 / 200.0;
    let mut cavitated = false;
    for k in 1..=200 {
        let t = k as f64 * dt;
        let s2 = f2.step(&pose(t, 0.0), dt)?.clone();
        let s1 = f1.step_jfo(&FilmState::new(gap(t), 0.0, P, P), dt)?.clone();
        f2.commit();
        f1.commit();
        cavitated |= s1.cavitated_nodes > 0;
        for i in 0..=n_r {
            for j in 0..n_phi {
                let m = i * n_phi + j;
                assert!(
                    (s2.pressure[m] - s1.pressure[i]).abs() < 1e-9 * P,
                    "step {k} ring {i}: {} vs {}",
                    s2.pressure[m],
                    s1.pressure[i]
                );
                assert!(
                    (s2.theta[m] - s1.theta[i]).abs() < 1e-9,
                    "step {k} ring {i}"
                );
            }
        }
        assert!((s2.force / s1.f_film - 1.0).abs() < 1e-9, "step {k}");
        assert!(
            (s2.oil_volume / s1.oil_volume - 1.0).abs() < 1e-12,
            "step {k}"
        );
        assert_eq!(s2.step_order, s1.step_order);
    }
    assert!(cavitated, "the squeeze must cavitate");
    Ok(())
}

/// The operator is an M-matrix at a cell aspect ratio far above sqrt 2
/// (off the diagonal only negative couplings, each row's diagonal the sum
/// of its conductances), and a tilting squeeze keeps `theta_f` in [0, 1]
/// with the oil balance to round-off every step.
#[test]
fn a_tilting_squeeze_keeps_the_film_fraction_in_range_and_balances_the_oil(
) -> Result<(), SolverError> {
    // dr = 0.35 mm, R_o dphi = 0.1 mm: aspect 3.4 (Q1 fails at 1.41).
    let mut f = film(4, 512, JfoScheme::Bdf2)?;
    let tilt = 0.5 * H0 / 8.4e-3;
    f.reset_full_film(&pose(0.0, tilt))?;
    f.assemble(&pose(2.5e-3, tilt))?;
    let s = &f.solver;
    for c in 0..s.n {
        let mut row = f.rim[c][0] + f.rim[c][1];
        for k in s.col_ptr[c]..s.col_ptr[c + 1] {
            let r = s.row_idx[k];
            if r != c {
                assert!(s.values[k] <= 0.0, "K[{r}, {c}] = {}", s.values[k]);
                row -= s.values[k];
            }
        }
        // Lower-triangle entries of column c are the upper ones of rows > c.
        for c2 in c + 1..s.n {
            for k in s.col_ptr[c2]..s.col_ptr[c2 + 1] {
                if s.row_idx[k] == c {
                    row -= s.values[k];
                }
            }
        }
        let diag = s.values[s.col_ptr[c + 1] - 1];
        assert!(
            (diag - row).abs() <= 1e-12 * diag,
            "row {c}: {diag} vs {row}"
        );
        if c > 64 {
            break;
        }
    }
    let dt = 1e-2 / 400.0;
    let (mut worst, mut cavity) = (0.0f64, 0.0f64);
    for k in 1..=400 {
        let s = f.step(&pose(k as f64 * dt, tilt), dt)?.clone();
        f.commit();
        assert!(s.theta_min >= -1e-12, "step {k}: theta {}", s.theta_min);
        assert!(s.theta.iter().all(|t| *t <= 1.0 + 1e-12));
        worst = worst.max(s.balance_error.abs() / s.oil_volume);
        cavity = cavity.max(s.cavitated_area_fraction);
    }
    assert!(cavity > 0.05, "{cavity}");
    assert!(worst < 1e-13, "balance {worst:e}");
    Ok(())
}

/// A full film holds `h_v` times the land's area, rims included (the
/// tilt's wedge integrates to zero over the annulus); the interior
/// control volumes alone would miss the rims' half cells, `1/n_r` of it.
#[test]
fn a_full_film_holds_the_gap_times_the_whole_land() -> Result<(), SolverError> {
    let params = Film2dParams::default();
    let area = PI * (params.r_outer.powi(2) - params.r_inner.powi(2));
    for (n_r, n_phi) in [(8, 32), (32, 128)] {
        let mut f = film(n_r, n_phi, JfoScheme::Bdf2)?;
        for tilt in [0.0, 1e-3] {
            let p = Pose {
                tilt_x: tilt,
                ..pose(0.0, 0.0)
            };
            f.reset_full_film(&p)?;
            let s = f.solve_quasi_static(&p)?;
            let rel = s.oil_volume / (p.gap * area) - 1.0;
            assert!(rel.abs() < 1e-13, "{n_r} x {n_phi}, tilt {tilt}: {rel:e}");
            let interior = f.committed_oil_volume() / (p.gap * area);
            assert!(interior < 1.0 - 0.5 / n_r as f64, "{interior}");
        }
    }
    Ok(())
}

/// A reed mode with no curvature, `phi(x) = 1 + 40 (x - x_p)`: the bent
/// film is the tilting plate's at the pose `(h_0 + q, 40 q)` (its
/// conductances and volumes by quadrature against the closed forms), step
/// for step through the cavity's opening and re-forming, and its modal
/// load is `F phi(x_p) + M_x phi'(x_p)`.
#[test]
fn a_straight_mode_bends_the_film_as_the_tilting_plate() -> Result<(), SolverError> {
    let x_p = 0.02;
    let shapes = |x: f64| crate::film2d::bend::straight_mode(x_p, x);
    let (mut bent, mut plate) = (film(8, 32, JfoScheme::Bdf2)?, film(8, 32, JfoScheme::Bdf2)?);
    bent.set_bend(&shapes, x_p, 1)?;
    let q = |t: f64| gap(t) - H0;
    let at = |t: f64| Pose {
        gap: gap(t),
        tilt_x: 40.0 * q(t),
        p_suction: P,
        p_cylinder: P,
        ..Default::default()
    };
    bent.reset_full_film(&BentState {
        q: &[q(0.0)],
        rate: &[0.0],
        ..r0_state()
    })?;
    plate.reset_full_film(&at(0.0))?;
    let dt = 1e-2 / 100.0;
    let (mut worst, mut cavitated) = (0.0f64, false);
    for k in 1..=100 {
        let t = k as f64 * dt;
        let b = step_reed(&mut bent, &[q(t)], dt)?;
        let p = plate.step(&at(t), dt)?.clone();
        bent.commit();
        plate.commit();
        let scale = p.force.abs().max(1e-3);
        worst = worst
            .max((b.force - p.force).abs() / scale)
            .max((b.modal[0] - (p.force + 40.0 * p.moment_x)).abs() / scale)
            .max((b.oil_volume / p.oil_volume - 1.0).abs());
        for (tb, tp) in b.theta.iter().zip(&p.theta) {
            worst = worst.max((tb - tp).abs());
        }
        cavitated |= p.cavitated_area_fraction > 0.1;
    }
    assert!(cavitated);
    // Measured 2.3e-10 at 8 x 32: the 3-point rule's error in the angle
    // over strips of 0.2 rad (of order dphi^6; 2.6e-11 with 4 points).
    assert!(worst < 1e-9, "{worst}");
    Ok(())
}

/// A bent reed of three clamped-free modes, the land's ends moving apart:
/// the operator stays an M-matrix (`theta_f` in `[0, 1]`) and the oil
/// balances the rims' flow to round-off every step.
#[test]
fn a_bending_reed_keeps_the_film_fraction_in_range_and_balances_the_oil() -> Result<(), SolverError>
{
    use crate::valve::reed::{Reed, ReedKeys};
    let reed = Reed::new("reed", &ReedKeys::representative(), 8.4e-3)?;
    let shapes = |x: f64| {
        let (mut phi, mut dphi) = ([0.0; MAX_BEND_MODES], [0.0; MAX_BEND_MODES]);
        for k in 0..3 {
            (phi[k], dphi[k]) = reed.shape(k, x);
        }
        (phi, dphi)
    };
    let mut f = film(8, 32, JfoScheme::Bdf2)?;
    f.set_bend(&shapes, 0.02, 3)?;
    let w = 2.0 * PI * 100.0;
    let q = |t: f64| {
        [
            12e-6 * (w * t).sin(),
            4e-6 * (w * t).sin(),
            -2e-6 * (2.0 * w * t).sin(),
        ]
    };
    f.reset_full_film(&BentState {
        q: &q(0.0),
        rate: &[0.0; 3],
        ..r0_state()
    })?;
    let dt = 1e-2 / 100.0;
    let (mut worst, mut theta_min, mut cavitated) = (0.0f64, 1.0f64, 0.0f64);
    for k in 1..=100 {
        let s = step_reed(&mut f, &q(k as f64 * dt), dt)?;
        f.commit();
        worst = worst.max(s.balance_error.abs() / s.oil_volume);
        theta_min = theta_min.min(s.theta_min);
        cavitated = cavitated.max(s.cavitated_area_fraction);
        assert!(s.p_min >= P_CAV - 1e-9 * P, "{}", s.p_min);
    }
    // Measured: 2.8e-15, theta_f down to 0.31 on 87 % of the land.
    assert!(cavitated > 0.1, "{cavitated}");
    assert!(theta_min >= -1e-12, "{theta_min}");
    assert!(worst < 1e-12, "{worst}");
    Ok(())
}

/// A step of `dt` to the reed at modal coordinates `q` (the rates are
/// not a step's).
fn step_reed(f: &mut Jfo2dFilm, q: &[f64], dt: f64) -> Result<Jfo2dSolution, SolverError> {
    let rate = [0.0; MAX_BEND_MODES];
    let s = BentState {
        q,
        rate: &rate[..q.len()],
        ..r0_state()
    };
    Ok(f.step(&s, dt)?.clone())
}

/// The reed's pressures and rest film of these tests, no shape.
fn r0_state() -> BentState<'static> {
    BentState {
        h_0: H0,
        q: &[],
        rate: &[],
        p_s: P,
        p_c: P,
    }
}
