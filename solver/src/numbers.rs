//! Numbers as the program writes them for people: study tables and
//! messages.

/// `x` as a table or a message writes it: the shortest decimal that reads
/// back to the same number, without an exponent (`33.219381366599535`,
/// `0`, `240`, `0.0000469`), as `summary.json` has it; with one only where
/// plain digits would run long (below 1e-5 or from 1e16: `1e-300`, not 300
/// digits).
pub fn decimal(x: f64) -> String {
    let a = x.abs();
    if x.is_finite() && a != 0.0 && !(1e-5..1e16).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// `x` rounded to `digits` significant digits, as [`decimal`] writes it:
/// a state in a message (`P = 53071.4 Pa`), where the last digits of a
/// double would only hide the magnitude.
pub fn significant(x: f64, digits: usize) -> String {
    let rounded: f64 = format!("{:.*e}", digits.max(1) - 1, x).parse().unwrap_or(x);
    decimal(rounded)
}

#[cfg(test)]
mod tests {
    use super::{decimal, significant};

    #[test]
    fn significant_digits_round_then_print_short() {
        assert_eq!(significant(53071.42212795641, 6), "53071.4");
        assert_eq!(significant(215.1513268664636, 6), "215.151");
        assert_eq!(significant(200000.0, 6), "200000");
        assert_eq!(significant(1.0000004e-7, 6), "1e-7");
        assert_eq!(significant(f64::NAN, 6), "NaN");
    }

    #[test]
    fn numbers_are_plain_shortest_decimals() {
        for (x, text) in [
            (33.219381366599535, "33.219381366599535"),
            (0.0, "0"),
            (240.0, "240"),
            (-1.0, "-1"),
            (0.9, "0.9"),
            (4.690806090069234e-5, "0.00004690806090069234"),
            (-1e-300, "-1e-300"),
            (-2.5e20, "-2.5e20"),
        ] {
            assert_eq!(decimal(x), text);
            assert_eq!(decimal(x).parse::<f64>(), Ok(x), "{text} reads back");
        }
        assert_eq!(decimal(f64::NAN), "NaN");
        assert_eq!(decimal(f64::INFINITY), "inf");
    }
}
