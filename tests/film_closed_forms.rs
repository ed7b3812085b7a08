//! The finite-element film against the closed forms of docs/model.md, closed forms on
//! random flat-seat inputs, exact linearity, and the non-flat seats.

use proptest::prelude::*;
use stiction_solver::{
    ElementOrder, FilmParams, FilmSettings, FilmSolution, FilmSolver, FilmState, Seat,
};
use stiction_validation::closed_form::FlatFilm;
use stiction_validation::reference::QuadratureReference;

fn closed_form(params: &FilmParams, state: &FilmState, sol: &FilmSolution) -> FlatFilm {
    FlatFilm::matching(params, state, sol)
}

fn rel(a: f64, b: f64) -> f64 {
    if b == 0.0 {
        a.abs()
    } else {
        ((a - b) / b).abs()
    }
}

/// Worst relative force errors measured over 2000 random inputs of the
/// ranges below (the worst cases are at X -> 4, the widest land):
/// P1, N = 256: gas 6.0e-6, surface 3.1e-6, viscous 1.8e-5;
/// P2, N = 64:  gas 4.8e-9, surface 2.5e-9, viscous 8.4e-9.
/// The tolerances leave a factor of about 1.7 to 2.4 over those.
const P1_TOL: f64 = 3e-5;
const P2_TOL: f64 = 2e-8;

fn inputs() -> impl Strategy<Value = (FilmParams, FilmState)> {
    (
        1.01f64..4.0,  // X
        -6.0f64..-3.0, // log10 h: 1 um .. 1 mm
        4.0f64..7.0,   // log10 P_s
        4.0f64..7.0,   // log10 P_c
        -1.0f64..1.0,  // hdot, m/s
        0.0f64..0.1,   // sigma, N/m
        0.0f64..180.0, // beta, deg
        any::<bool>(), // inner meniscus
        1e-3f64..2e-2, // R_i
        0.01f64..1.0,  // mu
    )
        .prop_map(|(x, lh, lps, lpc, hdot, sigma, beta, inner, ri, mu)| {
            let params = FilmParams::new(ri, x * ri, mu)
                .meniscus(sigma, beta)
                .inner_meniscus(inner);
            let state = FilmState {
                gap: 10f64.powf(lh),
                gap_rate: hdot,
                p_suction: 10f64.powf(lps),
                p_cylinder: 10f64.powf(lpc),
            };
            (params, state)
        })
}

fn check_against_closed_form(
    params: FilmParams,
    state: FilmState,
    order: ElementOrder,
    n: usize,
    tol: f64,
) {
    let mut solver =
        FilmSolver::new(params, FilmSettings::default().elements(n).order(order)).unwrap();
    let sol = solver.solve(&state).unwrap();
    let cf = closed_form(&params, &state, &sol);
    assert!(
        rel(sol.f_gas, cf.gas_force()) <= tol,
        "F_g {} vs {}",
        sol.f_gas,
        cf.gas_force()
    );
    assert!(
        rel(sol.f_surface, cf.surface_force()) <= tol,
        "F_s {} vs {}",
        sol.f_surface,
        cf.surface_force()
    );
    assert!(
        rel(sol.f_viscous, cf.viscous_force()) <= tol,
        "F_v {} vs {}",
        sol.f_viscous,
        cf.viscous_force()
    );
    assert!(rel(sol.damping, cf.damping()) <= tol);
    assert!(sol.pressure.iter().all(|p| p.is_finite()));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn p1_forces_match_the_closed_forms((params, state) in inputs()) {
        check_against_closed_form(params, state, ElementOrder::Linear, 256, P1_TOL);
    }

    #[test]
    fn p2_forces_match_the_closed_forms((params, state) in inputs()) {
        check_against_closed_form(params, state, ElementOrder::Quadratic, 64, P2_TOL);
    }

    /// The force is affine in hdot and in P_s - P_c at a given gap; the
    /// solver computes it from one factorisation, so doubling either moves
    /// the force by exactly its part, to round-off.
    #[test]
    fn force_is_linear_in_hdot_and_pressure_difference((params, state) in inputs(), k in -3.0f64..3.0) {
        let mut solver = FilmSolver::new(params, FilmSettings::default().elements(64)).unwrap();
        let base = solver.solve(&state).unwrap();
        let scaled_rate = solver.solve(&FilmState { gap_rate: k * state.gap_rate, ..state }).unwrap();
        let f_v = base.f_viscous;
        let scale = base.f_gas.abs() + base.f_surface.abs() + f_v.abs() * (1.0 + k.abs());
        prop_assert!((scaled_rate.f_viscous - k * f_v).abs() <= 1e-14 * f_v.abs().max(1e-300) * (1.0 + k.abs()));
        prop_assert!((scaled_rate.f_film - (base.f_film + (k - 1.0) * f_v)).abs() <= 4.0 * f64::EPSILON * scale);
        let dp = state.p_suction - state.p_cylinder;
        let p_s2 = state.p_cylinder + k.abs() * dp;
        prop_assume!(p_s2 > 0.0);
        let scaled_dp = solver.solve(&FilmState { p_suction: p_s2, ..state }).unwrap();
        // The difference the solver sees is p_s2 - P_c as rounded, not |k| dp:
        // when P_c >> dp the two differ by eps P_c / dp relative.
        let ratio = (p_s2 - state.p_cylinder) / dp;
        prop_assert!((scaled_dp.f_gas - ratio * base.f_gas).abs() <= 1e-13 * base.f_gas.abs().max(1e-300));
    }
}

fn representative() -> FilmParams {
    FilmParams::new(7e-3, 8.4e-3, 0.38)
}

fn squeeze() -> FilmState {
    FilmState {
        gap: 25.4e-6,
        gap_rate: 1e-3,
        p_suction: 2e5,
        p_cylinder: 1.8e5,
    }
}

#[test]
fn representative_case_at_512_elements() {
    // docs/model.md, the representative case geometry, hdot = 1 mm/s. P1: the viscous force error is
    // the P1 interpolation error of the parabolic squeeze pressure, 1.0/N^2
    // (measured 3.823e-6 at N = 512, 9.558e-7 at N = 1024); the gas force is
    // far better (2.1e-8). P2 is at round-off (measured 1.1e-12).
    let state = squeeze();
    for (order, tol_v, tol_g) in [
        (ElementOrder::Linear, 4e-6, 3e-8),
        (ElementOrder::Quadratic, 1e-10, 1e-10),
    ] {
        let mut s = FilmSolver::new(
            representative(),
            FilmSettings::default().elements(512).order(order),
        )
        .unwrap();
        let sol = s.solve(&state).unwrap();
        let cf = closed_form(s.params(), &state, &sol);
        assert!(
            rel(sol.f_viscous, cf.viscous_force()) <= tol_v,
            "{order}: {}",
            rel(sol.f_viscous, cf.viscous_force())
        );
        assert!(
            rel(sol.f_gas, cf.gas_force()) <= tol_g,
            "{order}: {}",
            rel(sol.f_gas, cf.gas_force())
        );
    }
    // P1 reaches 1e-6 from N = 1024.
    let mut s = FilmSolver::new(representative(), FilmSettings::default().elements(1024)).unwrap();
    let sol = s.solve(&state).unwrap();
    assert!(
        rel(
            sol.f_viscous,
            closed_form(s.params(), &state, &sol).viscous_force()
        ) <= 1e-6
    );
}

#[test]
fn zero_angle_cone_is_the_flat_seat_bit_for_bit() {
    let state = squeeze();
    for order in [ElementOrder::Linear, ElementOrder::Quadratic] {
        let settings = FilmSettings::default().elements(100).order(order);
        let flat = FilmSolver::new(representative(), settings)
            .unwrap()
            .solve(&state)
            .unwrap();
        let cone = FilmSolver::new(
            representative().seat(Seat::Cone { angle_deg: 0.0 }),
            settings,
        )
        .unwrap()
        .solve(&state)
        .unwrap();
        assert_eq!(flat, cone);
    }
}

#[test]
fn opening_cone_lowers_damping_and_matches_the_quadrature_reference() {
    let state = squeeze();
    let flat = FilmSolver::new(representative(), FilmSettings::default().elements(256))
        .unwrap()
        .solve(&state)
        .unwrap();
    let params = representative().seat(Seat::Cone { angle_deg: 0.5 });
    let cone = FilmSolver::new(
        params,
        FilmSettings::default()
            .elements(256)
            .order(ElementOrder::Quadratic),
    )
    .unwrap()
    .solve(&state)
    .unwrap();
    let q = QuadratureReference::new(params, state);
    assert!(rel(cone.damping, q.damping()) < 1e-10);
    assert!(cone.damping < flat.damping);
}

/// Damping of a groove over the middle quarter of the land (edges at 3/8
/// and 5/8 of it) as a fraction of the flat seat's, for increasing depth.
fn groove_ratio(depth: f64, n: usize, order: ElementOrder) -> f64 {
    let state = squeeze();
    let settings = FilmSettings::default().elements(n).order(order);
    let flat = FilmSolver::new(representative(), settings)
        .unwrap()
        .solve(&state)
        .unwrap();
    let seat = Seat::Groove {
        r1: 7e-3 + 0.375 * 1.4e-3,
        r2: 7e-3 + 0.625 * 1.4e-3,
        depth,
    };
    let g = FilmSolver::new(representative().seat(seat), settings)
        .unwrap()
        .solve(&state)
        .unwrap();
    g.damping / flat.damping
}

/// Measured c_groove/c_flat (P2 reference): 0.99229 at depth h0/4, 0.98617
/// at h0, 0.98431 at 4 h0, 0.98419 at 12 h0. A groove over the middle of the
/// land sits where the squeeze flux is small (the pressure peak), so it takes
/// at most 1.6 % off the damping and saturates once its gap no longer
/// resists flow.
#[test]
fn deeper_groove_lowers_damping_by_the_reference_amount() {
    // Reference: P2 on 64 elements and, independently, the quadrature
    // solution. Measured P2 error against quadrature at N = 16, 32, 64:
    // 7e-9, 4e-10, (1.7 to 3.7)e-11 for all four depths (order 4); finer
    // meshes only add round-off, which grows like eps N^2 times the
    // coefficient contrast (1 + depth/h)^3 (3e-10 at N = 128, depth 12 h0).
    let h0 = 25.4e-6;
    let mut previous = 1.0;
    for depth in [0.25 * h0, h0, 4.0 * h0, 12.0 * h0] {
        let reference = groove_ratio(depth, 64, ElementOrder::Quadratic);
        let seat = Seat::Groove {
            r1: 7e-3 + 0.375 * 1.4e-3,
            r2: 7e-3 + 0.625 * 1.4e-3,
            depth,
        };
        let q = QuadratureReference::new(representative().seat(seat), squeeze());
        let q_flat = QuadratureReference::new(representative(), squeeze());
        let q_ratio = q.damping() / q_flat.damping();
        assert!(
            rel(reference, q_ratio) < 1e-10,
            "P2 {reference} vs quadrature {q_ratio}"
        );
        // P1 on 128 elements is second order with an error constant of
        // about 0.2 (measured 5e-6 to 1.3e-5 relative over these depths).
        let p1 = groove_ratio(depth, 128, ElementOrder::Linear);
        assert!(
            rel(p1, reference) < 3e-5,
            "depth {depth}: P1 {p1} vs reference {reference}"
        );
        assert!(reference < previous, "deeper groove must lower damping");
        println!("groove depth {depth:e} m: c/c_flat = {reference:.8} (P1 N=128: {p1:.8}, quadrature {q_ratio:.8})");
        previous = reference;
    }
}
