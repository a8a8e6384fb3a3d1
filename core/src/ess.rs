//! Effective sample size from log-weights, and the ESS lemma of F3.
//!
//! A particle filter weights particle `i` by `w_i ∝ exp(kappa * l_i)`, with `l_i` its
//! log-likelihood. The effective sample size `(sum w)^2 / sum w^2` says how many
//! equally weighted particles the cloud is worth. F3 Step 4 shows that for Gaussian
//! log-likelihoods of spread `s` the surviving fraction is about `exp(-kappa^2 s^2)`:
//! the mean cancels, and tempering enters squared inside an exponential.
//!
//! Everything here works from log-weights. A 1000-beam scan easily has log-likelihoods
//! near -5000, whose exponentials are exactly zero in f64; subtracting the largest
//! log-weight first makes the biggest weight exactly 1 and loses nothing, because ESS
//! and normalized weights are invariant to a common factor.
//!
//! A log-weight of `-inf` is accepted and means a weight of exactly zero (a likelihood
//! that vanished). NaN and `+inf` are rejected, and at least one log-weight must be
//! finite.

use alloc::vec::Vec;

use crate::dispatch::dispatched;
use crate::error::{Error, Result};

/// Checks a log-weight slice (F3) and returns its largest finite element. One pass
/// without branches finds the maximum and whether any element is NaN or `+inf` (four
/// lanes, so that it vectorizes); only then is the error chosen.
fn max_log_weight(log_w: &[f64]) -> Result<f64> {
    if log_w.is_empty() {
        return Err(Error::Empty { what: "log_w" });
    }
    let (mut max, mut bad) = ([f64::NEG_INFINITY; 4], [false; 4]);
    let mut quads = log_w.chunks_exact(4);
    for q in &mut quads {
        for lane in 0..4 {
            let l = q[lane];
            bad[lane] |= l.is_nan() | (l == f64::INFINITY);
            max[lane] = if l > max[lane] { l } else { max[lane] };
        }
    }
    for (lane, &l) in quads.remainder().iter().enumerate() {
        bad[lane] |= l.is_nan() | (l == f64::INFINITY);
        max[lane] = if l > max[lane] { l } else { max[lane] };
    }
    if bad.iter().any(|&b| b) {
        return Err(Error::NonFinite { what: "log_w" });
    }
    let max = max.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if max == f64::NEG_INFINITY {
        return Err(Error::Invalid {
            what: "log_w",
            why: "every log-weight is -inf, so every weight is zero and there is nothing to normalize"
                .into(),
        });
    }
    Ok(max)
}

/// ESS = (sum w)^2 / sum w^2 computed from log-weights by max-subtraction: no underflow
/// even for 1000-beam scans whose log-likelihoods are -5000 (F3, Step 3).
///
/// The shifted weights `exp(l_i - max)` lie in [0, 1] with at least one equal to 1, so
/// both sums are at least 1 and the ratio is exact up to rounding. The result lies in
/// [1, M].
///
/// ```
/// use inloop_core::ess_from_log_weights;
///
/// // Weights 1, 1, 2 (log-weights near -5000, far below exp's range): (1+1+2)^2 / (1+1+4)
/// // = 8/3 particles.
/// let log_w = [-5000.0, -5000.0, -5000.0 + 2f64.ln()];
/// assert!((ess_from_log_weights(&log_w).unwrap() - 8.0 / 3.0).abs() < 1e-12);
/// ```
pub fn ess_from_log_weights(log_w: &[f64]) -> Result<f64> {
    let max = max_log_weight(log_w)?;
    // Every w_i = exp(l_i - max) by vmath's slice kernel, summed in four fixed lanes.
    let (sum_w, sum_w2) = crate::vmath::exp_shifted_sums(log_w, max);
    Ok(sum_w * sum_w / sum_w2)
}

/// ESS = (sum w)^2 / sum w^2 from plain weights, for a cloud whose weights are already
/// exponentiated (F3, Step 3): no `exp` per particle, which makes it the cheap check
/// before every resample.
///
/// One pass validates and sums; only if the squares overflowed or underflowed (weights
/// beyond about 1e154 or below 1e-140) is the sum redone with the weights divided by
/// their largest. Errors: empty, NaN or infinite, negative, all zero (for a set with
/// several bad weights, the first one names the error).
///
/// ```
/// use inloop_core::ess_from_weights;
///
/// // Equal weights: every particle counts; one non-zero weight: one particle.
/// assert!((ess_from_weights(&[0.25; 4]).unwrap() - 4.0).abs() < 1e-12);
/// assert_eq!(ess_from_weights(&[0.0, 3.0, 0.0]).unwrap(), 1.0);
/// ```
pub fn ess_from_weights(weights: &[f64]) -> Result<f64> {
    if weights.is_empty() {
        return Err(Error::Empty { what: "weights" });
    }
    let (mut sum_w, mut sum_w2, all_valid) = weight_sums(weights, 1.0);
    if !all_valid {
        // Only now look for the first bad weight, to name it.
        for &w in weights {
            if !(0.0..=f64::MAX).contains(&w) {
                return Err(if w.is_finite() {
                    Error::OutOfRange {
                        what: "weight",
                        value: w,
                        min: 0.0,
                        max: f64::INFINITY,
                    }
                } else {
                    Error::NonFinite { what: "weights" }
                });
            }
        }
    }
    if sum_w == 0.0 {
        return Err(Error::Invalid {
            what: "weights",
            why: "every weight is zero, so the effective sample size is undefined".into(),
        });
    }
    if !(sum_w.is_finite() && sum_w2.is_finite() && sum_w2 >= 1e-280) {
        let max = weights.iter().copied().fold(0.0, f64::max);
        (sum_w, sum_w2, _) = weight_sums(weights, 1.0 / max);
    }
    // sum_w * (sum_w / sum_w2) rather than sum_w^2 / sum_w2: no overflow of the square.
    Ok(sum_w * (sum_w / sum_w2))
}

dispatched! {
    /// `sum (s w)` and `sum (s w)^2` for `s = scale` (F3, Step 3's two sums), and whether
    /// every weight is finite and `>= 0`, in one branch-free pass in four interleaved lanes
    /// (weight `k` into lane `k mod 4`, combined as `(l0 + l1) + (l2 + l3)`): a fixed order,
    /// with four independent chains of additions instead of one.
    ///
    /// The check rides on the sums: a NaN or infinite weight makes the sum non-finite, and a
    /// negative one makes the lanes' minimum negative. Only a sum that is not finite (a bad
    /// weight, or an overflow of good ones) costs a second pass to tell which.
    ///
    /// Dispatched ([`crate::dispatch`]): the same bits on every path.
    fn weight_sums(weights: &[f64], scale: f64) -> (f64, f64, bool) = weight_sums_imp;
}

#[inline(always)]
fn weight_sums_imp(weights: &[f64], scale: f64) -> (f64, f64, bool) {
    let (mut sum_w, mut sum_w2, mut lowest) = ([0.0; 4], [0.0; 4], [0.0f64; 4]);
    let mut add = |w: [f64; 4]| {
        for lane in 0..4 {
            let scaled = w[lane] * scale;
            sum_w[lane] += scaled;
            sum_w2[lane] += scaled * scaled;
            lowest[lane] = if w[lane] < lowest[lane] {
                w[lane]
            } else {
                lowest[lane]
            };
        }
    };
    let mut chunks = weights.chunks_exact(4);
    for chunk in &mut chunks {
        add([chunk[0], chunk[1], chunk[2], chunk[3]]);
    }
    // The tail fills the first lanes; zeros add nothing and lower no minimum.
    let mut tail = [0.0; 4];
    tail[..chunks.remainder().len()].copy_from_slice(chunks.remainder());
    add(tail);
    let combine = |l: [f64; 4]| (l[0] + l[1]) + (l[2] + l[3]);
    let (sum_w, sum_w2) = (combine(sum_w), combine(sum_w2));
    let no_negative = lowest.iter().all(|&l| l >= 0.0);
    let all_valid = no_negative
        && (sum_w.is_finite() || weights.iter().all(|&w| (0.0..=f64::MAX).contains(&w)));
    (sum_w, sum_w2, all_valid)
}

/// ESS / M: the fraction of the cloud still doing work after the update, in (0, 1]
/// (F3, Step 3: the left-hand side of the lemma).
pub fn ess_fraction_from_log_weights(log_w: &[f64]) -> Result<f64> {
    Ok(ess_from_log_weights(log_w)? / log_w.len() as f64)
}

/// The normalized weights `w_i / sum w` from log-weights, by max-subtraction; they sum
/// to 1 up to rounding (F3; the first line of `soft_resample`).
pub fn normalized_weights_from_log(log_w: &[f64]) -> Result<Vec<f64>> {
    let max = max_log_weight(log_w)?;
    let mut weights: Vec<f64> = log_w.iter().map(|&l| l - max).collect();
    crate::vmath::exp_in_place(&mut weights);
    let total: f64 = weights.iter().sum();
    for w in weights.iter_mut() {
        *w /= total;
    }
    Ok(weights)
}

/// F3 Step 4: the predicted surviving fraction exp(-kappa^2 s^2).
///
/// `kappa` is the tempering exponent and `s` the spread of the per-particle
/// log-likelihoods (see [`log_likelihood_spread`]). Non-finite inputs give NaN or 0.
///
/// ```
/// use inloop_core::predicted_ess_fraction;
///
/// // F3, Step 4: a spread of 2 nats at kappa = 1 leaves e^-4 = 1.8% of the cloud.
/// assert!((predicted_ess_fraction(1.0, 2.0) - 0.0183).abs() < 1e-4);
/// ```
pub fn predicted_ess_fraction(kappa: f64, s: f64) -> f64 {
    crate::vmath::exp(-(kappa * kappa) * (s * s))
}

/// s: sample standard deviation (n-1) of per-particle log-likelihoods within a cloud
/// (the `s` of the notation table and of F3 Step 3).
///
/// Two passes (mean, then squared deviations) so that a cloud whose log-likelihoods are
/// all near -5000 does not lose its spread to cancellation. Needs at least two finite
/// values.
///
/// ```
/// use inloop_core::log_likelihood_spread;
///
/// // -3001, -3000, -2999: mean -3000, squared deviations 1 + 0 + 1 over n - 1 = 2.
/// assert!((log_likelihood_spread(&[-3001.0, -3000.0, -2999.0]).unwrap() - 1.0).abs() < 1e-12);
/// ```
pub fn log_likelihood_spread(log_lik: &[f64]) -> Result<f64> {
    crate::error::check_all_finite("log_lik", log_lik)?;
    if log_lik.len() < 2 {
        return Err(Error::Invalid {
            what: "log_lik",
            why: "a spread needs at least two particles".into(),
        });
    }
    let n = log_lik.len() as f64;
    let mean = log_lik.iter().sum::<f64>() / n;
    let sum_sq: f64 = log_lik.iter().map(|&l| (l - mean) * (l - mean)).sum();
    Ok(libm::sqrt(sum_sq / (n - 1.0)))
}

/// F3's effective sample size as the derivation writes it, `(sum w)^2 / sum w^2`, with
/// the two sums taken one weight after another. The fast [`ess_from_weights`] sums in four
/// interleaved lanes (a fixed order, four independent chains) and must agree to within the
/// rounding of an `M`-term sum of non-negative numbers, `M eps` relative (the tests check
/// it); the lanes change the order of the additions, not the arithmetic.
pub mod textbook {
    use alloc::vec::Vec;

    use crate::error::{Error, Result};

    /// `(sum w)^2 / sum w^2` with `w_i = exp(l_i - max l)` (F3, Step 3), one weight after
    /// another with the scalar `vmath::exp`: the fast [`super::ess_from_log_weights`]
    /// takes the same weights from the slice kernel (the same bits) and sums them in four
    /// lanes (a different order).
    pub fn ess_from_log_weights(log_w: &[f64]) -> Result<f64> {
        if log_w.is_empty() {
            return Err(Error::Empty { what: "log_w" });
        }
        if log_w.iter().any(|l| l.is_nan() || *l == f64::INFINITY) {
            return Err(Error::NonFinite { what: "log_w" });
        }
        let max = log_w.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if max == f64::NEG_INFINITY {
            return Err(Error::Invalid {
                what: "log_w",
                why: "every log-weight is -inf".into(),
            });
        }
        let (mut sum_w, mut sum_w2) = (0.0, 0.0);
        for &l in log_w {
            let w = crate::vmath::exp(l - max);
            sum_w += w;
            sum_w2 += w * w;
        }
        Ok(sum_w * sum_w / sum_w2)
    }

    /// The normalized weights `exp(l_i - max l) / sum_j exp(l_j - max l)`, one at a time
    /// with the scalar `vmath::exp`; the fast [`super::normalized_weights_from_log`] gives
    /// the same bits from the slice kernel.
    pub fn normalized_weights_from_log(log_w: &[f64]) -> Result<Vec<f64>> {
        ess_from_log_weights(log_w)?;
        let max = log_w.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let weights: Vec<f64> = log_w.iter().map(|&l| crate::vmath::exp(l - max)).collect();
        let total: f64 = weights.iter().sum();
        Ok(weights.iter().map(|&w| w / total).collect())
    }

    /// `(sum w)^2 / sum w^2` over finite, non-negative weights, not all zero.
    pub fn ess_from_weights(weights: &[f64]) -> Result<f64> {
        if weights.is_empty() {
            return Err(Error::Empty { what: "weights" });
        }
        if weights.iter().any(|w| !(0.0..=f64::MAX).contains(w)) {
            return Err(Error::NonFinite { what: "weights" });
        }
        // Divided by the largest so neither sum can overflow or underflow.
        let max = weights.iter().copied().fold(0.0, f64::max);
        if max == 0.0 {
            return Err(Error::Invalid {
                what: "weights",
                why: "every weight is zero, so the effective sample size is undefined".into(),
            });
        }
        let (mut sum_w, mut sum_w2) = (0.0, 0.0);
        for &w in weights {
            let w = w / max;
            sum_w += w;
            sum_w2 += w * w;
        }
        Ok(sum_w * sum_w / sum_w2)
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::rng::Rng;

    /// ESS from weights and from log-weights gives the same bits on every kernel path the
    /// machine has (`crate::dispatch`), on a cloud long enough for every lane and a tail.
    #[test]
    fn every_kernel_path_gives_the_same_ess() {
        use crate::dispatch::{with_kernel_path, KernelPath};
        let mut rng = Rng::seed_from_u64(31);
        let log_w: Vec<f64> = (0..10_007).map(|_| rng.gaussian(-50.0, 3.0)).collect();
        let w: Vec<f64> = log_w.iter().map(|&l| crate::vmath::exp(l + 50.0)).collect();
        let on = |path| {
            with_kernel_path(path, || {
                (
                    ess_from_weights(&w).unwrap().to_bits(),
                    ess_from_log_weights(&log_w).unwrap().to_bits(),
                )
            })
        };
        let build = on(KernelPath::Build).expect("the build's path always runs");
        for path in KernelPath::ALL {
            if let Some(got) = on(path) {
                assert_eq!(got, build, "path {}", path.name());
            }
        }
    }

    #[test]
    fn ess_of_hand_made_weights() {
        // Equal weights: ESS = M.
        let ess = ess_from_log_weights(&[0.3; 4]).unwrap();
        assert!((ess - 4.0).abs() < 1e-12);
        // Weights (1, 1, 2): (4)^2 / (1 + 1 + 4) = 16/6.
        let log_w = [0.0, 0.0, crate::vmath::log(2.0)];
        assert!((ess_from_log_weights(&log_w).unwrap() - 16.0 / 6.0).abs() < 1e-12);
        assert!((ess_fraction_from_log_weights(&log_w).unwrap() - 16.0 / 18.0).abs() < 1e-12);
        let w = normalized_weights_from_log(&log_w).unwrap();
        assert!((w[0] - 0.25).abs() < 1e-15 && (w[2] - 0.5).abs() < 1e-15);
        // A zero weight (log -inf) counts as absent: ESS of (1, 0, 1) is 2.
        let ess = ess_from_log_weights(&[0.0, f64::NEG_INFINITY, 0.0]).unwrap();
        assert!((ess - 2.0).abs() < 1e-12);
    }

    #[test]
    fn ess_survives_log_likelihoods_near_minus_5000() {
        // exp(-5000) is 0 in f64, so a naive ESS would be 0/0. Max-subtraction must give
        // exactly what the same weights shifted to near 0 give.
        let mut rng = Rng::seed_from_u64(11);
        let shifted: Vec<f64> = (0..1000).map(|_| rng.gaussian(0.0, 3.0)).collect();
        let deep: Vec<f64> = shifted.iter().map(|l| l - 5000.0).collect();
        assert_eq!(crate::vmath::exp(deep[0]), 0.0);
        let a = ess_from_log_weights(&shifted).unwrap();
        let b = ess_from_log_weights(&deep).unwrap();
        assert!(a.is_finite() && (1.0..=1000.0).contains(&a));
        assert!((a - b).abs() <= 1e-9 * a, "{a} vs {b}");
        let wa = normalized_weights_from_log(&shifted).unwrap();
        let wb = normalized_weights_from_log(&deep).unwrap();
        let total: f64 = wb.iter().sum();
        assert!((total - 1.0).abs() < 1e-12);
        for (x, y) in wa.iter().zip(&wb) {
            assert!((x - y).abs() < 1e-12);
        }
    }

    #[test]
    fn ess_from_weights_agrees_with_the_log_route() {
        let mut rng = Rng::seed_from_u64(12);
        let log_w: Vec<f64> = (0..500).map(|_| rng.gaussian(0.0, 1.5)).collect();
        let w: Vec<f64> = log_w.iter().map(|&l| crate::vmath::exp(l)).collect();
        let a = ess_from_log_weights(&log_w).unwrap();
        let b = ess_from_weights(&w).unwrap();
        assert!((a - b).abs() < 1e-10 * a, "{a} vs {b}");
        // Scale-free, even where squares would overflow or underflow: (1, 1, 2) times
        // 1e200 and times 1e-200.
        for scale in [1e200, 1e-200, 1.0] {
            let ess = ess_from_weights(&[scale, scale, 2.0 * scale]).unwrap();
            assert!((ess - 16.0 / 6.0).abs() < 1e-12, "{scale}: {ess}");
        }
        assert!(ess_from_weights(&[f64::MAX, f64::MAX]).is_ok());
        assert!(ess_from_weights(&[1.0, f64::NAN]).is_err());
        assert!(ess_from_weights(&[1.0, f64::INFINITY]).is_err());
        assert!(ess_from_weights(&[1.0, -1.0]).is_err());
        assert!(ess_from_weights(&[0.0, 0.0]).is_err());
        assert!(ess_from_weights(&[]).is_err());
    }

    #[test]
    fn lanes_agree_with_the_textbook_sums() {
        let mut rng = Rng::seed_from_u64(13);
        for n in [1usize, 2, 3, 5, 8, 1000, 100_000] {
            let w: Vec<f64> = (0..n)
                .map(|_| crate::vmath::exp(rng.gaussian(-3.0, 2.0)))
                .collect();
            let fast = ess_from_weights(&w).unwrap();
            let plain = textbook::ess_from_weights(&w).unwrap();
            let bound = 4.0 * n as f64 * f64::EPSILON * plain;
            assert!((fast - plain).abs() <= bound, "n = {n}: {fast} vs {plain}");
        }
        assert!(textbook::ess_from_weights(&[0.0, 0.0]).is_err());
        assert!(textbook::ess_from_weights(&[1.0, f64::NAN]).is_err());
    }

    #[test]
    fn log_weight_paths_equal_the_textbook() {
        // The weights are bit for bit the scalar exp's; the ESS differs only by the order
        // of two M-term sums of non-negative numbers (four lanes against one chain).
        let mut rng = Rng::seed_from_u64(14);
        for n in [1usize, 2, 3, 5, 63, 64, 65, 1000, 100_003] {
            let mut log_w: Vec<f64> = (0..n).map(|_| rng.gaussian(-3000.0, 2.0)).collect();
            if n > 10 {
                log_w[3] = f64::NEG_INFINITY;
            }
            let fast = normalized_weights_from_log(&log_w).unwrap();
            let plain = textbook::normalized_weights_from_log(&log_w).unwrap();
            assert!(fast
                .iter()
                .zip(&plain)
                .all(|(a, b)| a.to_bits() == b.to_bits()));
            let fast = ess_from_log_weights(&log_w).unwrap();
            let plain = textbook::ess_from_log_weights(&log_w).unwrap();
            let bound = 4.0 * n as f64 * f64::EPSILON * plain;
            assert!((fast - plain).abs() <= bound, "n = {n}: {fast} vs {plain}");
        }
        for bad in [f64::NAN, f64::INFINITY] {
            for at in 0..6 {
                let mut log_w = [0.0; 6];
                log_w[at] = bad;
                assert_eq!(
                    ess_from_log_weights(&log_w),
                    Err(Error::NonFinite { what: "log_w" })
                );
                assert!(textbook::ess_from_log_weights(&log_w).is_err());
            }
        }
    }

    #[test]
    fn ess_from_weights_checks_every_lane() {
        // A bad weight is found wherever it sits: each of the four lanes and the tail of
        // a set whose length is not a multiple of four.
        let mut rng = Rng::seed_from_u64(13);
        let good: Vec<f64> = (0..103).map(|_| rng.exponential(1.0)).collect();
        for position in [0, 1, 2, 3, 50, 101, 102] {
            for (bad, nan) in [(-1e-300, false), (f64::NAN, true), (f64::INFINITY, true)] {
                let mut w = good.clone();
                w[position] = bad;
                let err = ess_from_weights(&w).unwrap_err();
                if nan {
                    assert_eq!(err, Error::NonFinite { what: "weights" }, "at {position}");
                } else {
                    assert!(matches!(err, Error::OutOfRange { .. }), "at {position}");
                }
            }
        }
        // The lane sums agree with the plain ones to rounding.
        let (sum, sum2): (f64, f64) = (good.iter().sum(), good.iter().map(|w| w * w).sum());
        let ess = ess_from_weights(&good).unwrap();
        assert!((ess - sum * sum / sum2).abs() < 1e-12 * ess);
    }

    #[test]
    fn bad_log_weights_are_rejected() {
        assert_eq!(
            ess_from_log_weights(&[]),
            Err(Error::Empty { what: "log_w" })
        );
        assert_eq!(
            ess_from_log_weights(&[0.0, f64::NAN]),
            Err(Error::NonFinite { what: "log_w" })
        );
        assert!(ess_from_log_weights(&[f64::INFINITY]).is_err());
        assert!(normalized_weights_from_log(&[f64::NEG_INFINITY; 3]).is_err());
        assert!(log_likelihood_spread(&[1.0]).is_err());
        assert!(log_likelihood_spread(&[1.0, f64::NAN]).is_err());
    }

    #[test]
    fn spread_is_the_sample_standard_deviation() {
        // (1, 2, 3, 4): mean 2.5, squared deviations sum to 5, s = sqrt(5/3).
        let s = log_likelihood_spread(&[1.0, 2.0, 3.0, 4.0]).unwrap();
        assert!((s - libm::sqrt(5.0 / 3.0)).abs() < 1e-15);
        // Shift-invariant even at -5000 (cancellation would break a one-pass formula).
        let s_deep = log_likelihood_spread(&[-4999.0, -4998.0, -4997.0, -4996.0]).unwrap();
        assert!((s_deep - s).abs() < 1e-12);
        // F3 Step 4 with s = 2: kappa = 1 leaves exp(-4) = 1.83% (as the chapter says);
        // kappa = 2 leaves exp(-16) = 1.13e-7. The chapter prints 3e-5 for the latter,
        // which does not follow from its own boxed formula (reported, not adopted).
        assert!((predicted_ess_fraction(1.0, 2.0) - 0.018316).abs() < 1e-6);
        assert!((predicted_ess_fraction(2.0, 2.0) - 1.1254e-7).abs() < 1e-11);
    }

    /// The ESS lemma (F3 Steps 3-4): for l ~ N(mu, s^2), ESS/M -> exp(-kappa^2 s^2).
    ///
    /// Choices, made before running: s = 0.5 nats, so kappa in [0.5, 2] spans
    /// kappa*s in [0.25, 1] and predicted fractions from 0.94 down to 0.37. The
    /// estimator's noise is set by the denominator, a mean of w^2 whose relative
    /// variance is (exp(4 kappa^2 s^2) - 1)/M; at kappa*s = 1 that is 53.6/M, so with
    /// M = 100000 one cloud has a relative standard error of about 2.3% (0.0086 in the
    /// fraction). Averaging four independent clouds halves that to about 0.004, well
    /// inside the chapter's 0.016 while a wrong formula (say exp(-kappa s) or
    /// exp(-kappa^2 s^2 / 2)) misses by more than 0.1. A larger s (0.8, kappa*s = 1.6)
    /// would make a single cloud's error about 0.04, too noisy to test 0.016.
    /// The mean mu = -3000 also checks that it cancels and underflow does not bite.
    #[test]
    fn ess_lemma_matches_the_gaussian_prediction() {
        let (m, s, mu, clouds) = (100_000usize, 0.5, -3000.0, 4usize);
        let mut rng = Rng::seed_from_u64(2025);
        let cloud_lik: Vec<Vec<f64>> = (0..clouds)
            .map(|_| (0..m).map(|_| rng.gaussian(mu, s)).collect())
            .collect();
        for kappa in [0.5, 1.0, 1.5, 2.0] {
            let mut mean_fraction = 0.0;
            for lik in &cloud_lik {
                let log_w: Vec<f64> = lik.iter().map(|l| kappa * l).collect();
                mean_fraction += ess_fraction_from_log_weights(&log_w).unwrap();
            }
            mean_fraction /= clouds as f64;
            let predicted = predicted_ess_fraction(kappa, s);
            assert!(
                (mean_fraction - predicted).abs() <= 0.016,
                "kappa = {kappa}: ESS/M = {mean_fraction}, predicted {predicted}"
            );
        }
        // The spread estimator recovers s from the same clouds.
        let s_hat = log_likelihood_spread(&cloud_lik[0]).unwrap();
        assert!((s_hat - s).abs() < 0.01);
    }
}
