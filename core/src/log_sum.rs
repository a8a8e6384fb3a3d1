//! A sum of log densities kept as one logarithm of a product (F1's mean NLL, Chapter 10's
//! scan log-likelihood): `n` beams cost one `log` instead of `n`.

/// `ln 2` split as `libm` splits it: the high part has 21 trailing zero bits, so
/// `k * LN_2_HI` is exact for `|k| < 2^21`, and the low part carries the rest.
const LN_2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
/// The remainder `ln 2 - LN_2_HI`.
const LN_2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);

/// A sum of log densities kept mostly as a product: densities are multiplied into a
/// mantissa whose binary exponent is moved aside exactly whenever it leaves
/// `[2^-500, 2^500]`, so `n` beams cost one `vmath::log` instead of `n` (F1's NLL; the scan
/// log-likelihood of Chapter 10). Equal to the plain sum of `ln` up to rounding;
/// deterministic (integer exponent arithmetic, a fixed order), so native and wasm32 agree
/// bit for bit.
///
/// A density in `[1e-150, 1e150]` takes the product route; anything else (and any log
/// handed over by [`LogDensitySum::add_log`]) is added to a plain sum, so NaN and
/// `-inf` propagate as they would in a sum of logs. Moving powers of two aside is exact
/// and every product stays a normal number, so when the exponent is moved does not change
/// a single bit of the result; doing it rarely keeps the multiplication chain short.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogDensitySum {
    /// Product of the densities so far, with a power of two taken out; within
    /// `[2^-500, 2^500]` between calls (1 when empty).
    mantissa: f64,
    /// The power of two taken out of the product.
    exponent: i64,
    /// The plain sum of the logs that did not take the product route.
    direct: f64,
}

impl Default for LogDensitySum {
    fn default() -> LogDensitySum {
        LogDensitySum::new()
    }
}

impl LogDensitySum {
    /// The empty sum (value 0).
    pub const fn new() -> LogDensitySum {
        LogDensitySum {
            mantissa: 1.0,
            exponent: 0,
            direct: 0.0,
        }
    }

    /// Adds `ln(density)`.
    #[inline]
    pub fn add_density(&mut self, density: f64) {
        /// 2^-500 and 2^500: a mantissa within them times a factor within [1e-150, 1e150]
        /// (inside [2^-499, 2^499]) is a normal number in [2^-999, 2^999].
        const MANTISSA_MIN: f64 = f64::from_bits((1023 - 500) << 52);
        const MANTISSA_MAX: f64 = f64::from_bits((1023 + 500) << 52);
        if (1e-150..=1e150).contains(&density) {
            self.mantissa *= density;
            if !(MANTISSA_MIN..=MANTISSA_MAX).contains(&self.mantissa) {
                self.normalize();
            }
        } else {
            self.direct += crate::vmath::log(density);
        }
    }

    /// Moves the mantissa's power of two into the exponent, leaving it in [1, 2): its
    /// exponent field is rewritten to 1023 (exact; the mantissa is a positive normal
    /// number). A mantissa of exactly 1 is left as it is.
    fn normalize(&mut self) {
        let bits = self.mantissa.to_bits();
        let biased = ((bits >> 52) & 0x7ff) as i64;
        self.exponent += biased - 1023;
        self.mantissa = f64::from_bits((bits & !(0x7ff << 52)) | (1023 << 52));
    }

    /// Adds a log density as it is (for models that state only the log).
    #[inline]
    pub fn add_log(&mut self, log_density: f64) {
        self.direct += log_density;
    }

    /// The sum: `ln(mantissa) + exponent ln 2 + direct`. With nothing but
    /// [`LogDensitySum::add_log`] calls it is exactly the plain sum of those logs.
    pub fn value(&self) -> f64 {
        let mut whole = *self;
        whole.normalize();
        let (k, mantissa) = (whole.exponent as f64, whole.mantissa);
        // k * LN_2_HI is exact while |k| < 2^21 (each density moves the exponent by at
        // most about 500, each floored one by about 40); beyond that it is rounded once,
        // as any product is.
        (k * LN_2_HI + (k * LN_2_LO + crate::vmath::log(mantissa))) + self.direct
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::model::{DENSITY_FLOOR, LOG_DENSITY_FLOOR};
    use crate::rng::Rng;
    use alloc::vec::Vec;

    /// The diff_kf-style reference: normalize to [0.5, 1) after every product.
    fn log_sum_normalizing_every_step(densities: &[f64]) -> f64 {
        let (mut mantissa, mut exponent, mut direct) = (1.0f64, 0i64, 0.0);
        for &x in densities {
            if (1e-150..=1e150).contains(&x) {
                let bits = (mantissa * x).to_bits();
                exponent += ((bits >> 52) & 0x7ff) as i64 - 1022;
                mantissa = f64::from_bits((bits & !(0x7ff << 52)) | (1022 << 52));
            } else {
                direct += crate::vmath::log(x);
            }
        }
        // Back to [1, 2) for the same final split as LogDensitySum.
        let (mantissa, exponent) = (mantissa * 2.0, exponent - 1);
        let k = exponent as f64;
        (k * LN_2_HI + (k * LN_2_LO + crate::vmath::log(mantissa))) + direct
    }

    #[test]
    fn log_density_sum_is_the_sum_of_logs() {
        // Densities log-uniform over 1e-200 .. 1e200, so both routes (product and direct
        // log) and many exponent moves are exercised.
        let mut rng = Rng::seed_from_u64(7);
        for n in [1usize, 2, 16, 1200, 20_000] {
            let densities: Vec<f64> = (0..n)
                .map(|_| crate::vmath::exp(rng.uniform(-460.0, 460.0)))
                .collect();
            let mut sum = LogDensitySum::new();
            for &d in &densities {
                sum.add_density(d);
            }
            let logs: f64 = densities.iter().map(|&d| crate::vmath::log(d)).sum();
            let scale: f64 = densities.iter().map(|&d| crate::vmath::log(d).abs()).sum();
            assert!(
                (sum.value() - logs).abs() <= 1e-15 * scale + 1e-15,
                "n = {n}: {} vs {logs}",
                sum.value()
            );
            // When the exponent is moved aside changes no bit.
            assert_eq!(
                sum.value().to_bits(),
                log_sum_normalizing_every_step(&densities).to_bits()
            );
        }
        // ln 2 split: its parts add up to ln 2, and the high part has 21 spare bits.
        assert_eq!(LN_2_HI + LN_2_LO, core::f64::consts::LN_2);
        assert_eq!(LN_2_HI.to_bits() & ((1 << 21) - 1), 0);
    }

    #[test]
    fn log_density_sum_edge_cases() {
        assert_eq!(LogDensitySum::new().value(), 0.0);
        assert_eq!(LogDensitySum::default(), LogDensitySum::new());
        // Only logs handed over: exactly the plain sum, in order.
        let logs = [-0.3, 1.7, -27.631_021_115_928_547, 0.1];
        let mut sum = LogDensitySum::new();
        for &l in &logs {
            sum.add_log(l);
        }
        let plain = ((0.0 + logs[0] + logs[1]) + logs[2]) + logs[3];
        assert_eq!(sum.value().to_bits(), plain.to_bits());
        // A zero density is -inf, a NaN stays NaN, as in a sum of logs.
        let mut zero = LogDensitySum::new();
        zero.add_density(0.5);
        zero.add_density(0.0);
        assert_eq!(zero.value(), f64::NEG_INFINITY);
        let mut nan = LogDensitySum::new();
        nan.add_density(f64::NAN);
        nan.add_density(2.0);
        assert!(nan.value().is_nan());
        // 4000 floored densities: a long way below f64's range as a product, fine as a sum.
        let mut tiny = LogDensitySum::new();
        for _ in 0..4000 {
            tiny.add_density(DENSITY_FLOOR);
        }
        assert!((tiny.value() - 4000.0 * LOG_DENSITY_FLOOR).abs() < 1e-10);
    }
}
