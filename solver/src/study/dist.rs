//! The distributions of a Monte Carlo study, written `NAME:P1:P2...`:
//!
//! | string | density | support |
//! |---|---|---|
//! | `uniform:LO:HI` | `1 / (HI - LO)` | `[LO, HI)` |
//! | `normal:MEAN:SD` | `N(MEAN, SD^2)` | the real line |
//! | `lognormal:MEDIAN:S` | `ln X ~ N(ln MEDIAN, S^2)` | `(0, inf)` |
//! | `truncnormal:MEAN:SD:LO:HI` | `N(MEAN, SD^2)` restricted to `[LO, HI]` | `[LO, HI]` |
//!
//! Uniform, normal and lognormal values come from `rand_distr`. The
//! truncated normal is drawn by inversion, `x = MEAN + SD Phi^-1(Phi(a) +
//! u (Phi(b) - Phi(a)))` with `a, b` the standardised bounds and `u` uniform
//! on (0, 1): one uniform per value whatever the window, so a window far in
//! a tail (where rejection would almost never accept) costs the same as any
//! other.

use std::fmt;
use std::str::FromStr;

use rand_chacha::rand_core::Rng;
use rand_distr::{Distribution as _, LogNormal, Normal, Open01, Uniform};

use crate::SolverError;

/// One distribution of a drawn key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    Uniform {
        lo: f64,
        hi: f64,
    },
    Normal {
        mean: f64,
        sd: f64,
    },
    LogNormal {
        median: f64,
        s: f64,
    },
    TruncNormal {
        mean: f64,
        sd: f64,
        lo: f64,
        hi: f64,
    },
}

/// The smallest and largest values a distribution can draw, and whether
/// each end is itself drawable (`[LO, HI)` is `(LO, true)`, `(HI, false)`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Support {
    pub lo: f64,
    pub lo_closed: bool,
    pub hi: f64,
    pub hi_closed: bool,
}

impl fmt::Display for Support {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let end = |v: f64| {
            if v.is_infinite() {
                if v < 0.0 {
                    "-inf".into()
                } else {
                    "inf".into()
                }
            } else {
                format!("{v:e}")
            }
        };
        write!(
            f,
            "{}{}, {}{}",
            if self.lo_closed { '[' } else { '(' },
            end(self.lo),
            end(self.hi),
            if self.hi_closed { ']' } else { ')' }
        )
    }
}

impl Distribution {
    /// The set of values it draws.
    pub fn support(&self) -> Support {
        match *self {
            Self::Uniform { lo, hi } => Support {
                lo,
                lo_closed: true,
                hi,
                hi_closed: false,
            },
            Self::Normal { .. } => Support {
                lo: f64::NEG_INFINITY,
                lo_closed: false,
                hi: f64::INFINITY,
                hi_closed: false,
            },
            Self::LogNormal { .. } => Support {
                lo: 0.0,
                lo_closed: false,
                hi: f64::INFINITY,
                hi_closed: false,
            },
            Self::TruncNormal { lo, hi, .. } => Support {
                lo,
                lo_closed: true,
                hi,
                hi_closed: true,
            },
        }
    }

    /// One value from `rng`.
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        // The parameters were checked when parsed, so the constructors
        // cannot fail; the fallbacks only keep the type total.
        match *self {
            Self::Uniform { lo, hi } => Uniform::new(lo, hi).map_or(lo, |d| d.sample(rng)),
            Self::Normal { mean, sd } => Normal::new(mean, sd).map_or(mean, |d| d.sample(rng)),
            Self::LogNormal { median, s } => {
                LogNormal::new(median.ln(), s).map_or(median, |d| d.sample(rng))
            }
            Self::TruncNormal { mean, sd, lo, hi } => {
                let u: f64 = Open01.sample(rng);
                truncated_normal(mean, sd, lo, hi, u)
            }
        }
    }

    /// The mean, in closed form (for tests and for the docs).
    pub fn mean(&self) -> f64 {
        match *self {
            Self::Uniform { lo, hi } => 0.5 * (lo + hi),
            Self::Normal { mean, .. } => mean,
            Self::LogNormal { median, s } => median * (0.5 * s * s).exp(),
            Self::TruncNormal { mean, sd, lo, hi } => {
                let (a, b) = ((lo - mean) / sd, (hi - mean) / sd);
                let z = if a + b > 0.0 {
                    norm_cdf(-a) - norm_cdf(-b)
                } else {
                    norm_cdf(b) - norm_cdf(a)
                };
                mean + sd * (norm_pdf(a) - norm_pdf(b)) / z
            }
        }
    }
}

/// The value at probability `u` in (0, 1) of `N(mean, sd^2)` restricted to
/// `[lo, hi]`. A window above the mean is mirrored below it, where `Phi` is
/// small and carries full relative precision.
fn truncated_normal(mean: f64, sd: f64, lo: f64, hi: f64, u: f64) -> f64 {
    let (a, b) = ((lo - mean) / sd, (hi - mean) / sd);
    let (a, b, sign) = if a + b > 0.0 {
        (-b, -a, -1.0)
    } else {
        (a, b, 1.0)
    };
    let (pa, pb) = (norm_cdf(a), norm_cdf(b));
    let z = norm_inv(pa + u * (pb - pa)).clamp(a, b);
    (mean + sign * sd * z).clamp(lo, hi)
}

/// Standard normal density.
pub fn norm_pdf(z: f64) -> f64 {
    (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt()
}

/// Standard normal distribution function, `Phi(z) = erfc(-z / sqrt 2) / 2`.
pub fn norm_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z / std::f64::consts::SQRT_2)
}

/// The inverse of [`norm_cdf`] on (0, 1): Acklam's rational approximation
/// (relative error 1.2e-9) and one Halley step on `Phi(x) - p`, which takes
/// it to the precision of `erfc`.
pub fn norm_inv(p: f64) -> f64 {
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    let x = if p < 0.02425 {
        tail((-2.0 * p.ln()).sqrt())
    } else if p > 1.0 - 0.02425 {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    };
    let e = norm_cdf(x) - p;
    let u = e * (2.0 * std::f64::consts::PI).sqrt() * (0.5 * x * x).exp();
    x - u / (1.0 + 0.5 * x * u)
}

impl FromStr for Distribution {
    type Err = SolverError;

    fn from_str(s: &str) -> Result<Self, SolverError> {
        let forms =
            "uniform:LO:HI, normal:MEAN:SD, lognormal:MEDIAN:S or truncnormal:MEAN:SD:LO:HI";
        let bad = |why: String| SolverError::Case(format!("distribution {s:?}: {why}"));
        let mut parts = s.trim().split(':');
        let name = parts.next().unwrap_or_default().trim();
        let nums = parts
            .map(|t| {
                t.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| bad(format!("{:?} is not a finite number", t.trim())))
            })
            .collect::<Result<Vec<f64>, _>>()?;
        let (params, expected) = match name {
            "uniform" => ("LO:HI", 2),
            "normal" => ("MEAN:SD", 2),
            "lognormal" => ("MEDIAN:S", 2),
            "truncnormal" => ("MEAN:SD:LO:HI", 4),
            other => {
                return Err(bad(format!(
                    "unknown distribution {other:?}; expected {forms}"
                )))
            }
        };
        if nums.len() != expected {
            return Err(bad(format!(
                "{name} takes {params} ({expected} numbers), got {}",
                nums.len()
            )));
        }
        let positive = |what: &str, v: f64| {
            if v > 0.0 {
                Ok(v)
            } else {
                Err(bad(format!("{what} must be > 0, got {v}")))
            }
        };
        let ordered = |lo: f64, hi: f64| {
            if lo < hi {
                Ok(())
            } else {
                Err(bad(format!("LO must be < HI, got {lo} and {hi}")))
            }
        };
        Ok(match name {
            "uniform" => {
                ordered(nums[0], nums[1])?;
                Self::Uniform {
                    lo: nums[0],
                    hi: nums[1],
                }
            }
            "normal" => Self::Normal {
                mean: nums[0],
                sd: positive("SD", nums[1])?,
            },
            "lognormal" => Self::LogNormal {
                median: positive("MEDIAN", nums[0])?,
                s: positive("S", nums[1])?,
            },
            _ => {
                ordered(nums[2], nums[3])?;
                Self::TruncNormal {
                    mean: nums[0],
                    sd: positive("SD", nums[1])?,
                    lo: nums[2],
                    hi: nums[3],
                }
            }
        })
    }
}

impl fmt::Display for Distribution {
    /// The canonical string: parameters as shortest round-trip numbers.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Uniform { lo, hi } => write!(f, "uniform:{lo:e}:{hi:e}"),
            Self::Normal { mean, sd } => write!(f, "normal:{mean:e}:{sd:e}"),
            Self::LogNormal { median, s } => write!(f, "lognormal:{median:e}:{s:e}"),
            Self::TruncNormal { mean, sd, lo, hi } => {
                write!(f, "truncnormal:{mean:e}:{sd:e}:{lo:e}:{hi:e}")
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_chacha::rand_core::SeedableRng;
    use rand_chacha::ChaCha12Rng;

    #[test]
    fn parses_and_prints_canonically() {
        let d: Distribution = "truncnormal:400:100:1e2:1000".parse().unwrap();
        assert_eq!(
            d,
            Distribution::TruncNormal {
                mean: 400.0,
                sd: 100.0,
                lo: 100.0,
                hi: 1000.0
            }
        );
        assert_eq!(d.to_string(), "truncnormal:4e2:1e2:1e2:1e3");
        assert_eq!(d.to_string().parse::<Distribution>().unwrap(), d);
    }

    #[test]
    fn malformed_strings_say_what_is_wrong() {
        let err = |s: &str| s.parse::<Distribution>().unwrap_err().to_string();
        assert!(err("normal:400").contains("normal takes MEAN:SD (2 numbers), got 1"));
        assert!(err("gauss:1:2").contains("unknown distribution \"gauss\""));
        assert!(err("uniform:2:1").contains("LO must be < HI"));
        assert!(err("lognormal:-1:0.5").contains("MEDIAN must be > 0"));
        assert!(err("normal:1:x").contains("\"x\" is not a finite number"));
        assert!(err("normal:1:inf").contains("is not a finite number"));
        assert!(err("normal:1:0").contains("SD must be > 0"));
    }

    #[test]
    fn inverse_normal_inverts_the_distribution_function() {
        // Up to x = 3: above it 1 - Phi(x) < 1.4e-3 loses digits in p itself,
        // which is why windows above the mean are mirrored below it.
        let mut worst: f64 = 0.0;
        for i in 0..=2000 {
            let x = -37.0 + 40.0 * i as f64 / 2000.0;
            let p = norm_cdf(x);
            worst = worst.max((norm_inv(p) - x).abs() / x.abs().max(1.0));
        }
        assert!(worst < 1e-13, "worst relative error {worst:e}");
    }

    /// Sample means within 4 standard errors of the closed-form means, with
    /// every value inside the support; the tail window [5, 6] sd is drawn as
    /// easily as any other.
    #[test]
    fn sample_means_match_the_closed_forms() {
        let cases = [
            "uniform:100:1000",
            "normal:400:50",
            "lognormal:25.4e-6:0.3",
            "truncnormal:400:200:100:1000",
            "truncnormal:0:1:5:6",
            "truncnormal:0:1:-6:-5",
        ];
        for s in cases {
            let d: Distribution = s.parse().unwrap();
            let mut rng = ChaCha12Rng::seed_from_u64(11);
            let n = 200_000;
            let xs: Vec<f64> = (0..n).map(|_| d.sample(&mut rng)).collect();
            let mean = xs.iter().sum::<f64>() / n as f64;
            let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
            let se = (var / n as f64).sqrt();
            assert!(
                (mean - d.mean()).abs() < 4.0 * se,
                "{s}: mean {mean} vs {} (se {se:e})",
                d.mean()
            );
            let sup = d.support();
            assert!(xs.iter().all(|&x| x >= sup.lo && x <= sup.hi), "{s}");
        }
    }
}
