//! Numbers as a person would write them in a message: rounded to ten significant digits (so
//! `29.999999999999996` reads `30`, `119.99999999999999` reads `120`), plain decimals between 1e-4
//! and 1e15, scientific notation (`1e300`, `2.5e-7`) outside, and lists as `[0, 120, 240]`.

/// Significant digits kept: enough for any value a person types, few enough to hide the binary
/// round-off of unit conversions.
const DIGITS: usize = 10;

/// `v` rounded to ten significant digits, written without trailing zeros: `30`, `12.18`, `1e300`,
/// `-2.5e-7`, `NaN`, `inf`.
pub fn human_number(v: f64) -> String {
    if !v.is_finite() {
        return v.to_string();
    }
    if v == 0.0 {
        return "0".to_string();
    }
    // `{:e}` with DIGITS − 1 decimals rounds to DIGITS significant digits; reading it back and
    // printing with Display gives the shortest text of the rounded value
    let rounded: f64 = format!("{:.*e}", DIGITS - 1, v).parse().unwrap_or(v);
    let magnitude = rounded.abs();
    if (1e-4..1e15).contains(&magnitude) {
        rounded.to_string()
    } else {
        format!("{rounded:e}")
    }
}

/// A list of numbers as `[a, b, c]`, each by [`human_number`].
pub fn human_list(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|&v| human_number(v)).collect();
    format!("[{}]", items.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_off_of_conversions_is_hidden() {
        assert_eq!(human_number(29.999999999999996), "30");
        assert_eq!(human_number(119.99999999999999), "120");
        assert_eq!(human_number(239.99999999999997), "240");
        assert_eq!(human_number(12.18), "12.18");
        assert_eq!(human_number(-12.18), "-12.18");
    }

    #[test]
    fn extremes_use_scientific_notation() {
        assert_eq!(human_number(1e300), "1e300");
        assert_eq!(human_number(-1e-300), "-1e-300");
        assert_eq!(human_number(2.5e-7), "2.5e-7");
        assert_eq!(human_number(3e9), "3000000000");
        assert_eq!(human_number(f64::NAN), "NaN");
        assert_eq!(human_number(f64::NEG_INFINITY), "-inf");
        assert_eq!(human_list(&[0.0, 0.0, 0.0]), "[0, 0, 0]");
    }
}
