//! The one float formatter: every number a file or report of the workspace writes (JSON,
//! YAML, CSV, messages) goes through [`write_f64`], so a value reads back the same from
//! every format.
//!
//! The rule is Rust's shortest round-trip text (`{:?}`): the fewest digits that parse back
//! to the same bits, a pure integer algorithm, so identical bits give identical text
//! natively and on wasm32. It always reads as a float (`1.0`, not `1`, which a ROS 2
//! parameter file would take for an integer), and it switches to exponent form below 1e-4
//! and from 1e16 in magnitude (`1e-300`, not 302 characters of zeros). Non-finite values
//! print as `NaN`, `inf` and `-inf`; the JSON writer writes `null` for them instead.

use alloc::string::String;
use core::fmt::Write;

/// Appends `x`'s shortest round-trip text to `out` (`0.5`, `100.0`, `1e-7`).
pub fn write_f64(out: &mut String, x: f64) {
    // Writing to a String cannot fail.
    let _ = write!(out, "{x:?}");
}

/// `x`'s shortest round-trip text (`0.5`, `100.0`, `1e-7`): parsing it gives back the
/// same bits, on every platform.
pub fn fmt_f64(x: f64) -> String {
    let mut out = String::new();
    write_f64(&mut out, x);
    out
}

#[cfg(test)]
mod tests {
    use super::fmt_f64;

    /// The forms the module doc promises, and every one parses back to the same bits.
    #[test]
    fn shortest_round_trip_forms() {
        let cases: [(f64, &str); 12] = [
            (0.5, "0.5"),
            (100.0, "100.0"),
            (1.0, "1.0"),
            (-0.0, "-0.0"),
            (0.0001, "0.0001"),
            (0.00001, "1e-5"),
            (-2.5e-8, "-2.5e-8"),
            (1e-300, "1e-300"),
            (1e15, "1000000000000000.0"),
            (1e16, "1e16"),
            (0.1 + 0.2, "0.30000000000000004"),
            (f64::MIN_POSITIVE, "2.2250738585072014e-308"),
        ];
        for (x, text) in cases {
            assert_eq!(fmt_f64(x), text);
            let back: f64 = text.parse().unwrap();
            assert_eq!(back.to_bits(), x.to_bits(), "{text}");
        }
        assert_eq!(fmt_f64(f64::NAN), "NaN");
        assert_eq!(fmt_f64(f64::NEG_INFINITY), "-inf");
    }
}
