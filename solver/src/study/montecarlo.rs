//! A Monte Carlo study's definition: how many samples, the seed, and the
//! distribution of each drawn case key.
//!
//! Sample `i` is a function of `(seed, i)` alone: its values come from a
//! ChaCha12 stream whose key is expanded from `seed` and whose stream number
//! is `i`, drawn in the order of the keys' names. A shard, a resumed study
//! and one whole run therefore draw the same sample `i`, whatever ran
//! before it or on which thread.

use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha12Rng;

use crate::case::Case;
use crate::study::dist::{Distribution, Support};
use crate::SolverError;

/// The largest seed: seeds are stored in TOML case files, whose integers are
/// signed 64-bit.
pub const MAX_SEED: u64 = i64::MAX as u64;

/// The definition of a Monte Carlo study.
#[derive(Debug, Clone, PartialEq)]
pub struct MonteCarlo {
    samples: usize,
    seed: u64,
    /// Sorted by key: the order values are drawn in.
    dists: Vec<(String, Distribution)>,
}

impl MonteCarlo {
    /// Checks the definition: at least one sample and one distribution,
    /// keys of the form `table.key`, each key once, the seed in [0, 2^63).
    pub fn new(
        samples: usize,
        seed: u64,
        mut dists: Vec<(String, Distribution)>,
    ) -> Result<Self, SolverError> {
        if samples == 0 {
            return Err(SolverError::Case(
                "montecarlo.samples must be at least 1, got 0".into(),
            ));
        }
        if seed > MAX_SEED {
            return Err(SolverError::Case(format!(
                "montecarlo.seed must be in [0, {MAX_SEED}], got {seed}"
            )));
        }
        if dists.is_empty() {
            return Err(SolverError::Case(
                "a Monte Carlo study needs at least one distribution (--dist table.key=DIST or [montecarlo.dist])".into(),
            ));
        }
        for (key, _) in &dists {
            let ok = key
                .split_once('.')
                .is_some_and(|(t, k)| !t.is_empty() && !k.is_empty() && !k.contains('.'));
            if !ok {
                return Err(SolverError::Case(format!(
                    "a drawn key must be table.key, got {key:?}"
                )));
            }
        }
        dists.sort_by(|a, b| a.0.cmp(&b.0));
        if let Some(w) = dists.windows(2).find(|w| w[0].0 == w[1].0) {
            return Err(SolverError::Case(format!(
                "{} has two distributions: {} and {}",
                w[0].0, w[0].1, w[1].1
            )));
        }
        Ok(Self {
            samples,
            seed,
            dists,
        })
    }

    pub fn samples(&self) -> usize {
        self.samples
    }

    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The drawn keys and their distributions, in drawing order.
    pub fn dists(&self) -> &[(String, Distribution)] {
        &self.dists
    }

    /// The values of sample `i`, one per drawn key in [`Self::dists`] order.
    pub fn draw(&self, i: usize) -> Vec<f64> {
        let mut rng = ChaCha12Rng::seed_from_u64(self.seed);
        rng.set_stream(i as u64);
        self.dists.iter().map(|(_, d)| d.sample(&mut rng)).collect()
    }

    /// `base` with sample `i`'s values set, and the values as the strings
    /// that were set (shortest round-trip), checked.
    pub fn case(&self, base: &Case, i: usize) -> Result<(Vec<String>, Case), SolverError> {
        let mut case = base.clone();
        let values: Vec<String> = self.draw(i).iter().map(|&v| crate::decimal(v)).collect();
        for ((key, _), v) in self.dists.iter().zip(&values) {
            case.set(&format!("{key}={v}"))?;
        }
        case.validate().map_err(|e| {
            SolverError::Case(format!("sample {i} ({}): {e}", self.describe(&values)))
        })?;
        Ok((values, case))
    }

    fn describe(&self, values: &[String]) -> String {
        self.dists
            .iter()
            .zip(values)
            .map(|((k, _), v)| format!("{k} = {v}"))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Checks, before anything runs, that every value each distribution can
    /// draw is a valid value of its key (the other keys as in `base`): the
    /// case must validate at both ends of the support, an open end probed
    /// at the nearest value inside it and an infinite one at +-f64::MAX.
    /// The valid values of every key are an interval, so its ends suffice.
    pub fn check_support(&self, base: &Case) -> Result<(), SolverError> {
        for (key, dist) in &self.dists {
            if base.takes_integer(key) {
                return Err(SolverError::Case(format!(
                    "{key} = {dist}: {key} takes whole numbers and the distributions draw real \
                     ones; vary it with stiction sweep --vary {key}=V1,V2,... instead"
                )));
            }
            let s = dist.support();
            for probe in probes(&s) {
                let mut case = base.clone();
                let result = case
                    .set(&format!("{key}={probe:e}"))
                    .and_then(|_| case.validate());
                if let Err(e) = result {
                    return Err(SolverError::Case(format!(
                        "{key} = {dist}: the distribution draws values in {s}, which leaves \
                         the valid range of {key}: at {probe:e}, {e}"
                    )));
                }
            }
        }
        Ok(())
    }
}

/// The drawable values nearest to each end of a support.
fn probes(s: &Support) -> [f64; 2] {
    let inside = |v: f64, closed: bool, up: bool| {
        if v.is_infinite() {
            if v > 0.0 {
                f64::MAX
            } else {
                f64::MIN
            }
        } else if closed {
            v
        } else {
            next_toward(v, up)
        }
    };
    [
        inside(s.lo, s.lo_closed, true),
        inside(s.hi, s.hi_closed, false),
    ]
}

/// The neighbouring f64 of a finite `v`, above it if `up`.
fn next_toward(v: f64, up: bool) -> f64 {
    if v == 0.0 {
        let tiny = f64::from_bits(1);
        return if up { tiny } else { -tiny };
    }
    let bits = v.to_bits();
    let away_from_zero = up == (v > 0.0);
    f64::from_bits(if away_from_zero { bits + 1 } else { bits - 1 })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mc(dists: &[(&str, &str)]) -> MonteCarlo {
        MonteCarlo::new(
            100,
            7,
            dists
                .iter()
                .map(|(k, d)| (k.to_string(), d.parse().unwrap()))
                .collect(),
        )
        .unwrap()
    }

    #[test]
    fn a_sample_depends_on_seed_and_index_alone() {
        let a = mc(&[
            ("film.viscosity_cst", "uniform:100:1000"),
            ("film.initial_thickness_m", "lognormal:25.4e-6:0.2"),
        ]);
        // The same keys given in another order draw the same samples.
        let b = mc(&[
            ("film.initial_thickness_m", "lognormal:25.4e-6:0.2"),
            ("film.viscosity_cst", "uniform:100:1000"),
        ]);
        assert_eq!(a.draw(41), b.draw(41));
        assert_ne!(a.draw(41), a.draw(42));
        let other_seed = MonteCarlo::new(100, 8, a.dists().to_vec()).unwrap();
        assert_ne!(a.draw(41), other_seed.draw(41));
        // Drawing sample 99 first changes nothing about sample 41.
        let _ = a.draw(99);
        assert_eq!(a.draw(41), b.draw(41));
    }

    #[test]
    fn supports_outside_a_keys_range_are_rejected_by_name() {
        let base = Case::default();
        let err = mc(&[("film.viscosity_cst", "normal:400:50")])
            .check_support(&base)
            .unwrap_err()
            .to_string();
        assert!(err.contains("film.viscosity_cst = normal:4e2:5e1"), "{err}");
        assert!(err.contains("(-inf, inf)"), "{err}");
        assert!(
            err.contains("film.viscosity_cst must be finite and >= 0"),
            "{err}"
        );
        let err = mc(&[("valve.restitution", "uniform:0.2:1.5")])
            .check_support(&base)
            .unwrap_err()
            .to_string();
        assert!(err.contains("valve.restitution"), "{err}");
        // Within range: lognormal on a positive key, a truncated normal.
        mc(&[("film.initial_thickness_m", "lognormal:25.4e-6:0.3")])
            .check_support(&base)
            .unwrap();
        mc(&[("film.viscosity_cst", "truncnormal:400:200:0:2000")])
            .check_support(&base)
            .unwrap();
        let err = mc(&[("film.nonsense", "uniform:1:2")])
            .check_support(&base)
            .unwrap_err()
            .to_string();
        assert!(err.contains("unknown key film.nonsense"), "{err}");
    }

    #[test]
    fn bad_definitions_are_errors() {
        let d: Distribution = "uniform:1:2".parse().unwrap();
        let e = |r: Result<MonteCarlo, SolverError>| r.unwrap_err().to_string();
        assert!(e(MonteCarlo::new(0, 1, vec![("a.b".into(), d)])).contains("at least 1"));
        assert!(e(MonteCarlo::new(5, 1, vec![])).contains("at least one distribution"));
        assert!(e(MonteCarlo::new(5, 1, vec![("ab".into(), d)])).contains("table.key"));
        assert!(e(MonteCarlo::new(
            5,
            1,
            vec![("a.b".into(), d), ("a.b".into(), d)]
        ))
        .contains("two distributions"));
        assert!(
            e(MonteCarlo::new(5, u64::MAX, vec![("a.b".into(), d)])).contains("montecarlo.seed")
        );
    }

    #[test]
    fn sample_cases_carry_the_drawn_values() {
        let m = mc(&[("film.viscosity_cst", "uniform:100:1000")]);
        let (values, case) = m.case(&Case::default(), 3).unwrap();
        let v: f64 = values[0].parse().unwrap();
        assert_eq!(v, m.draw(3)[0]);
        assert_eq!(case.film.viscosity_cst, v);
        assert!((100.0..1000.0).contains(&v));
    }
}
