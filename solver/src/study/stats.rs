//! Statistics of one metric over the runs of a study that succeeded: count,
//! mean, standard deviation (with `n - 1`), standard error `sd / sqrt(n)`
//! and the 5 / 50 / 95 % quantiles by linear interpolation between order
//! statistics (numpy's default, "linear": the `q` quantile of the sorted
//! `x_0 <= ... <= x_{n-1}` is at position `q (n - 1)`).

use serde::Serialize;

/// The statistics of one metric.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stats {
    /// Runs that succeeded and gave a finite value.
    pub n: usize,
    /// Runs that failed (their value takes no part).
    pub failed: usize,
    pub mean: Option<f64>,
    /// Sample standard deviation (`n - 1`); None below two values.
    pub sd: Option<f64>,
    /// Standard error of the mean, `sd / sqrt(n)`.
    pub se: Option<f64>,
    pub q05: Option<f64>,
    pub q50: Option<f64>,
    pub q95: Option<f64>,
}

/// The `q` quantile (`0 <= q <= 1`) of sorted values, numpy's "linear".
pub fn quantile(sorted: &[f64], q: f64) -> Option<f64> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let pos = q.clamp(0.0, 1.0) * (n - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    let frac = pos - lo as f64;
    Some(sorted[lo] + frac * (sorted[hi] - sorted[lo]))
}

impl Stats {
    /// The statistics of `values` (the finite ones) with `failed` failed runs.
    pub fn of(values: &[f64], failed: usize) -> Self {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let mean = (n > 0).then(|| v.iter().sum::<f64>() / n as f64);
        let sd = match (mean, n) {
            (Some(m), n) if n >= 2 => {
                Some((v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt())
            }
            _ => None,
        };
        Self {
            n,
            failed,
            mean,
            sd,
            se: sd.map(|s| s / (n as f64).sqrt()),
            q05: quantile(&v, 0.05),
            q50: quantile(&v, 0.5),
            q95: quantile(&v, 0.95),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_follow_numpy_linear() {
        // numpy.quantile([1, 2, 3, 4], [0.05, 0.5, 0.95]) = [1.15, 2.5, 3.85];
        // numpy.quantile([7, 1, 3], 0.05) = 1.2, 0.95 = 6.6.
        let s = Stats::of(&[4.0, 1.0, 3.0, 2.0], 0);
        for (a, b) in [(s.q05, 1.15), (s.q50, 2.5), (s.q95, 3.85)] {
            assert!((a.unwrap() - b).abs() < 1e-12, "{a:?} vs {b}");
        }
        let s = Stats::of(&[7.0, 1.0, 3.0], 2);
        assert!((s.q05.unwrap() - 1.2).abs() < 1e-12 && (s.q95.unwrap() - 6.6).abs() < 1e-12);
        assert_eq!((s.n, s.failed), (3, 2));
    }

    #[test]
    fn moments_with_n_minus_one() {
        // mean 5, sample variance 32/7 of 2, 4, 4, 4, 5, 5, 7, 9.
        let s = Stats::of(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0, f64::NAN], 0);
        assert_eq!(s.n, 8);
        assert!((s.mean.unwrap() - 5.0).abs() < 1e-15);
        assert!((s.sd.unwrap() - (32.0f64 / 7.0).sqrt()).abs() < 1e-15);
        assert!((s.se.unwrap() - (32.0f64 / 7.0).sqrt() / 8f64.sqrt()).abs() < 1e-15);
        let one = Stats::of(&[3.0], 0);
        assert_eq!((one.mean, one.sd, one.q50), (Some(3.0), None, Some(3.0)));
        let none = Stats::of(&[], 4);
        assert_eq!((none.n, none.failed, none.mean), (0, 4, None));
    }
}
