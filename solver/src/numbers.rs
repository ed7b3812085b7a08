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

#[cfg(test)]
mod tests {
    use super::decimal;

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
