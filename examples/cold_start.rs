//! The cost of a process's first stroke against a warm one: the default
//! case (FEM film, 200 P1 elements, `run.output = "none"`) run `1 + N`
//! times in this process, each from a fresh film model as `stiction run`
//! builds it; prints the first stroke's wall time, the median of the next
//! `N`, and their ratio, with the first stroke's film set-up and
//! integration apart.
//!
//! Run: `cargo run --release --example cold_start [N]` (N = 10). Run it as
//! a fresh process each time: a second measurement in the same process is
//! warm by construction. `COLD_START_FAULTS=1` prints each stroke's minor
//! page faults (set-up, integration); `COLD_START_PROFILES=1` keeps the
//! case's profile angles (the profiles go nowhere).

use std::time::Instant;

use stiction_solver::case::Case;
use stiction_solver::stroke::Simulation;
use stiction_validation::closed_form_film::film_for_case;

/// Minor page faults of this process so far.
fn faults() -> i64 {
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: getrusage writes the struct it is given.
    unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) };
    u.ru_minflt
}

/// One stroke: `(set-up s, integration s, rupture deg)`.
fn stroke(case: &Case) -> (f64, f64, f64) {
    let f0 = faults();
    let t0 = Instant::now();
    let mut model = film_for_case(case).expect("a valid case").expect("a film");
    let mut sim = Simulation::from_case(case, Some(model.as_mut())).expect("a valid case");
    let t1 = Instant::now();
    let f1 = faults();
    let s = sim
        .run(|_| Ok(()), |_, _| Ok(()))
        .expect("the run succeeds");
    let t2 = Instant::now();
    if std::env::var_os("COLD_START_FAULTS").is_some() {
        eprintln!(
            "page faults: set-up {}, integration {}",
            f1 - f0,
            faults() - f1
        );
    }
    (
        (t1 - t0).as_secs_f64(),
        (t2 - t1).as_secs_f64(),
        s.rupture_deg.unwrap_or(f64::NAN),
    )
}

fn main() {
    let warm: usize = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("N, a whole number"))
        .unwrap_or(10);
    let mut case = Case::default();
    case.run.output = "none".into();
    if std::env::var_os("COLD_START_PROFILES").is_none() {
        case.run.profile_angles_deg.clear();
    }
    let (setup0, run0, rupture0) = stroke(&case);
    let mut times: Vec<(f64, f64)> = (0..warm)
        .map(|_| {
            let (s, r, rupture) = stroke(&case);
            assert_eq!(
                rupture.to_bits(),
                rupture0.to_bits(),
                "a warm stroke differs"
            );
            (s, r)
        })
        .collect();
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        let n = v.len();
        if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        }
    };
    let mut total: Vec<f64> = times.iter().map(|(s, r)| s + r).collect();
    let mut setup: Vec<f64> = times.iter().map(|t| t.0).collect();
    times.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut run: Vec<f64> = times.iter().map(|t| t.1).collect();
    let (wt, ws, wr) = (median(&mut total), median(&mut setup), median(&mut run));
    let first = setup0 + run0;
    println!("| | total (ms) | film set-up (ms) | integration (ms) |");
    println!("|---|---|---|---|");
    println!(
        "| first stroke | {:.3} | {:.3} | {:.3} |",
        first * 1e3,
        setup0 * 1e3,
        run0 * 1e3
    );
    println!(
        "| warm median of {warm} | {:.3} | {:.3} | {:.3} |",
        wt * 1e3,
        ws * 1e3,
        wr * 1e3
    );
    println!(
        "| first / warm | {:.2} | {:.2} | {:.2} |",
        first / wt,
        setup0 / ws,
        run0 / wr
    );
    println!("rupture {rupture0:.9} deg (every stroke the same to the bit)");
}
