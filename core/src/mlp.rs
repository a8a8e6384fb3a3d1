//! The learned beam model's inference: BeamNet's forward pass, dependency-free.
//!
//! The chapter trains BeamNet natively (candle) and ships only its weights; the
//! browser runs this forward pass: features `(u, sqrt u)` with `u = z_star /
//! max_range`, a dense layer to `hidden` units, GELU, a dense layer to 5 outputs.
//! Outputs 0..4 are the logits of the mixture weights (hit, short, max, rand), turned
//! into weights by a softmax; output 4 is `log sigma_hit`, with `sigma_hit =
//! exp(out4) + 1e-3` so the width is positive by construction.
//!
//! The network learns how the Chapter 10 mixture's weights and hit width vary with
//! the expected range; the component shapes stay the beam model's. So the learned
//! density at an expected range is an ordinary `BeamModel`, built by
//! `LearnedBeamModel::beam_at`.

use alloc::format;
use alloc::vec::Vec;

use crate::beam::{BeamModel, BeamParams, BEAM_PARAM_MAX, BEAM_PARAM_MIN};
use crate::error::{check_range, Error, Result};
use crate::model::{BeamScore, ObservationModel, ScaleFamily};

/// Number of network outputs: four mixture logits and one log width.
pub const BEAM_NET_OUTPUTS: usize = 5;

/// Number of input features, (u, sqrt u).
const BEAM_NET_INPUTS: usize = 2;

/// Added to exp(out4) so sigma_hit never reaches 0 (the chapter's `+ 1e-3`).
pub const SIGMA_HIT_MIN: f64 = 1e-3;

/// sqrt(2 / pi), the GELU tanh-approximation's constant.
const SQRT_2_OVER_PI: f64 = 0.797_884_560_802_865_4;

/// A parameter larger than this in magnitude is taken as a corrupt weight file:
/// trained weights are of order one, and the bound keeps every output finite.
pub const MAX_PARAM_MAGNITUDE: f64 = 1e6;

/// log sigma_hit is clamped to at most this before the exponential, so a net with
/// extreme (but admissible) weights still yields a finite width (exp(50) ~ 5e21 m).
const MAX_LOG_SIGMA: f64 = 50.0;

/// GELU by its tanh approximation, `0.5 x (1 + tanh(sqrt(2/pi)(x + 0.044715 x^3)))`,
/// with the operations grouped as candle's `Tensor::gelu` groups them for f64, so the
/// trainer and this forward pass agree to the last bits `tanh` allows.
pub fn gelu(x: f64) -> f64 {
    0.5 * x * (1.0 + libm::tanh(SQRT_2_OVER_PI * x * (1.0 + 0.044715 * x * x)))
}

/// BeamNet (the learned_beam.rs listing): dense(2 -> hidden), GELU, dense(hidden -> 5).
///
/// Built only by [`BeamNet::from_flat`], which validates every number, so a `BeamNet`
/// in hand always has finite outputs for a finite expected range.
#[derive(Debug, Clone, PartialEq)]
pub struct BeamNet {
    hidden: usize,
    /// First layer weights, `hidden` rows of (weight on u, weight on sqrt u).
    w1: Vec<[f64; BEAM_NET_INPUTS]>,
    b1: Vec<f64>,
    /// Second layer weights, 5 rows of `hidden`, row-major (out x in).
    w2: Vec<f64>,
    b2: [f64; BEAM_NET_OUTPUTS],
    max_range: f64,
}

impl BeamNet {
    /// Flat layout, documented: w1 (hidden*2, row-major out x in, as candle's Linear
    /// stores (out,in)), then b1 (hidden), then w2 (5*hidden), then b2 (5). Length must
    /// be 8*hidden + 5.
    ///
    /// Rejects `hidden = 0`, a wrong length, a non-finite or implausibly large
    /// (|p| > 1e6) parameter, and a `max_range` that is not finite and positive; the
    /// message names the offending entry and the block it belongs to.
    pub fn from_flat(hidden: usize, params: &[f64], max_range: f64) -> Result<BeamNet> {
        if hidden == 0 {
            return Err(Error::Invalid {
                what: "hidden",
                why: "a BeamNet needs at least one hidden unit".into(),
            });
        }
        // The range a BeamModel accepts, so every net can become a learned beam model.
        check_range("max_range", max_range, BEAM_PARAM_MIN, BEAM_PARAM_MAX)?;
        let expected = Self::flat_len(hidden);
        if params.len() != expected {
            return Err(Error::Shape {
                what: "BeamNet params",
                expected,
                found: params.len(),
            });
        }
        for (i, &p) in params.iter().enumerate() {
            if !p.is_finite() || p.abs() > MAX_PARAM_MAGNITUDE {
                let (block, offset) = Self::locate(hidden, i);
                return Err(Error::Invalid {
                    what: "BeamNet params",
                    why: format!(
                        "entry {i} ({block}[{offset}]) is {p}; every parameter must be finite with magnitude at most {MAX_PARAM_MAGNITUDE:e}"
                    ),
                });
            }
        }
        let (w1_flat, rest) = params.split_at(hidden * BEAM_NET_INPUTS);
        let (b1, rest) = rest.split_at(hidden);
        let (w2, b2) = rest.split_at(BEAM_NET_OUTPUTS * hidden);
        let w1 = w1_flat
            .chunks_exact(BEAM_NET_INPUTS)
            .map(|row| [row[0], row[1]])
            .collect();
        let mut b2_fixed = [0.0; BEAM_NET_OUTPUTS];
        b2_fixed.copy_from_slice(b2);
        Ok(BeamNet {
            hidden,
            w1,
            b1: b1.to_vec(),
            w2: w2.to_vec(),
            b2: b2_fixed,
            max_range,
        })
    }

    /// The number of parameters of a net with `hidden` units: 8 hidden + 5.
    pub fn flat_len(hidden: usize) -> usize {
        (BEAM_NET_INPUTS + 1 + BEAM_NET_OUTPUTS) * hidden + BEAM_NET_OUTPUTS
    }

    /// Which block ("w1", "b1", "w2", "b2") flat index `i` falls in, and where.
    fn locate(hidden: usize, i: usize) -> (&'static str, usize) {
        let ends = [
            ("w1", hidden * BEAM_NET_INPUTS),
            ("b1", hidden * (BEAM_NET_INPUTS + 1)),
            ("w2", hidden * (BEAM_NET_INPUTS + 1 + BEAM_NET_OUTPUTS)),
        ];
        let mut start = 0;
        for (block, end) in ends {
            if i < end {
                return (block, i - start);
            }
            start = end;
        }
        ("b2", i - start)
    }

    /// The parameters in the layout [`BeamNet::from_flat`] reads; the round trip is
    /// exact.
    pub fn to_flat(&self) -> Vec<f64> {
        let mut flat = Vec::with_capacity(Self::flat_len(self.hidden));
        for row in &self.w1 {
            flat.extend_from_slice(row);
        }
        flat.extend_from_slice(&self.b1);
        flat.extend_from_slice(&self.w2);
        flat.extend_from_slice(&self.b2);
        flat
    }

    /// The hidden width.
    pub fn hidden(&self) -> usize {
        self.hidden
    }

    /// The maximum range the features are normalized by (metres).
    pub fn max_range(&self) -> f64 {
        self.max_range
    }

    /// The dimensionless features (u, sqrt u), u = z_star / max_range, with z_star
    /// clipped to [0, max_range], the only ranges a ray cast returns (learned_beam.rs,
    /// `features`).
    pub fn features(&self, z_star: f64) -> [f64; BEAM_NET_INPUTS] {
        let u = z_star.clamp(0.0, self.max_range) / self.max_range;
        [u, libm::sqrt(u)]
    }

    /// Raw outputs: mixture logits (hit, short, max, rand) then log sigma_hit before the
    /// `+ 1e-3`.
    pub fn forward(&self, z_star: f64) -> [f64; BEAM_NET_OUTPUTS] {
        let [u, root_u] = self.features(z_star);
        let mut out = self.b2;
        for (j, (w1_row, &b1_j)) in self.w1.iter().zip(&self.b1).enumerate() {
            // Layer 1 as candle computes it: x W^T + b, then GELU.
            let activation = gelu(u * w1_row[0] + root_u * w1_row[1] + b1_j);
            for (k, out_k) in out.iter_mut().enumerate() {
                *out_k += self.w2[k * self.hidden + j] * activation;
            }
        }
        out
    }

    /// The mixture at `z_star`: softmax weights (via log-softmax with max-subtraction)
    /// and sigma_hit = exp(out4) + 1e-3 (learned_beam.rs, `nll`), with the short rate
    /// `lambda_short` the net does not learn.
    pub fn mixture(&self, z_star: f64, lambda_short: f64) -> BeamParams {
        let out = self.forward(z_star);
        let logits = [out[0], out[1], out[2], out[3]];
        let max = logits.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let log_norm = crate::vmath::log(
            logits
                .iter()
                .map(|&l| crate::vmath::exp(l - max))
                .sum::<f64>(),
        );
        let weight = |l: f64| crate::vmath::exp(l - max - log_norm);
        BeamParams {
            z_hit: weight(logits[0]),
            z_short: weight(logits[1]),
            z_max: weight(logits[2]),
            z_rand: weight(logits[3]),
            sigma_hit: crate::vmath::exp(out[4].min(MAX_LOG_SIGMA)) + SIGMA_HIT_MIN,
            lambda_short,
        }
    }
}

/// The learned per-beam density: at each z_star the net picks the mixture; the
/// component shapes are the beam model's (learned_beam.rs; "The learned model").
///
/// `lambda_short` is a fixed hyperparameter of the learned model (the net has five
/// outputs, none for the short rate); `scale` is the fitted temperature multiplying
/// the net's sigma_hit (1.0 = none; F3, fit_temperature).
#[derive(Debug, Clone, PartialEq)]
pub struct LearnedBeamModel {
    /// The network that maps an expected range to mixture weights and hit width.
    net: BeamNet,
    /// Rate of the short exponential, 1/metres (fixed, not learned; checked by `new`).
    lambda_short: f64,
    /// Temperature: sigma_hit is multiplied by it (F3, fit_temperature line 2).
    scale: f64,
}

impl LearnedBeamModel {
    /// A learned model with no temperature (`scale = 1`). Rejects a `lambda_short`
    /// outside the beam model's admissible `[BEAM_PARAM_MIN, BEAM_PARAM_MAX]`.
    pub fn new(net: BeamNet, lambda_short: f64) -> Result<LearnedBeamModel> {
        check_range("lambda_short", lambda_short, BEAM_PARAM_MIN, BEAM_PARAM_MAX)?;
        Ok(LearnedBeamModel {
            net,
            lambda_short,
            scale: 1.0,
        })
    }

    /// The network.
    pub fn net(&self) -> &BeamNet {
        &self.net
    }

    /// Rate of the short exponential, 1 / metres.
    pub fn lambda_short(&self) -> f64 {
        self.lambda_short
    }

    /// The temperature multiplying the net's sigma_hit (1 = none).
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The same model without its temperature (`scale = 1`).
    pub fn unscaled(&self) -> LearnedBeamModel {
        LearnedBeamModel {
            scale: 1.0,
            ..self.clone()
        }
    }

    /// The beam mixture the model states at expected range `z_star`: the net's weights,
    /// its sigma_hit times the temperature (clamped into the beam model's admissible
    /// range, as `BeamModel::with_sigma_scale` does), this model's `lambda_short` and
    /// the net's `max_range`.
    pub fn beam_at(&self, z_star: f64) -> BeamModel {
        let mix = self.net.mixture(z_star, self.lambda_short);
        let sigma = mix.sigma_hit * self.scale;
        let sigma_hit = if sigma.is_nan() {
            mix.sigma_hit.clamp(BEAM_PARAM_MIN, BEAM_PARAM_MAX)
        } else {
            sigma.clamp(BEAM_PARAM_MIN, BEAM_PARAM_MAX)
        };
        BeamModel {
            params: BeamParams {
                z_hit: mix.z_hit,
                z_short: mix.z_short,
                z_max: mix.z_max,
                z_rand: mix.z_rand,
                sigma_hit,
                lambda_short: mix.lambda_short,
            },
            max_range: self.net.max_range,
        }
    }
}

/// Every per-beam question is answered by the beam model the net states at `z_star`.
impl ObservationModel for LearnedBeamModel {
    fn beam_log_density(&self, z: f64, z_star: f64) -> f64 {
        self.beam_at(z_star).beam_log_density(z, z_star)
    }

    fn beam_cdf(&self, z: f64, z_star: f64) -> f64 {
        self.beam_at(z_star).beam_cdf(z, z_star)
    }

    fn beam_atom(&self, z: f64, z_star: f64) -> f64 {
        self.beam_at(z_star).beam_atom(z, z_star)
    }

    /// One forward pass for all three (calibrate's loop).
    fn beam_score(&self, z: f64, z_star: f64) -> BeamScore {
        self.beam_at(z_star).beam_score(z, z_star)
    }
}

impl ScaleFamily for LearnedBeamModel {
    /// The same model with its temperature multiplied by `s` (a NaN `s` leaves it
    /// unchanged); the width is clamped where [`LearnedBeamModel::beam_at`] builds it.
    fn scaled(&self, s: f64) -> LearnedBeamModel {
        let scale = self.scale * s;
        LearnedBeamModel {
            scale: if scale.is_nan() { self.scale } else { scale },
            ..self.clone()
        }
    }
}

/// FNV-1a, 64-bit, over a byte stream.
fn fnv1a_64(bytes: impl Iterator<Item = u8>) -> u64 {
    const OFFSET_BASIS: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    bytes.fold(OFFSET_BASIS, |hash, byte| {
        (hash ^ byte as u64).wrapping_mul(PRIME)
    })
}

/// FNV-1a 64 over each f64's to_bits() little-endian bytes: the baked weights'
/// checksum. Bit-exact, so it changes if any weight changes in its last bit.
pub fn checksum(params: &[f64]) -> u64 {
    fnv1a_64(params.iter().flat_map(|p| p.to_bits().to_le_bytes()))
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use alloc::string::ToString;
    use alloc::vec;

    /// GELU as the textbook writes it, grouped differently from the implementation.
    fn gelu_textbook(x: f64) -> f64 {
        let c = libm::sqrt(2.0 / core::f64::consts::PI);
        0.5 * x * (1.0 + libm::tanh(c * (x + 0.044715 * libm::pow(x, 3.0))))
    }

    /// hidden = 3, max_range = 8: at z_star = 2, u = 1/4 and sqrt u = 1/2. The first
    /// layer is chosen so the pre-activations are (1/4, 1, 0); the four logit rows of
    /// w2 are identical, so the softmax sees only b2 and the weights are exactly
    /// (1/2, 1/4, 1/8, 1/8) at every range; w2's last row is zero and b2[4] = ln 0.1,
    /// so sigma_hit = 0.1 + 1e-3.
    fn fixture() -> (Vec<f64>, BeamNet) {
        let w1 = [1.0, 0.0, 0.0, 2.0, 4.0, -2.0];
        let b1 = [0.0, 0.0, 0.0];
        let logit_row = [0.5, -1.0, 2.0];
        let mut params = vec![];
        params.extend_from_slice(&w1);
        params.extend_from_slice(&b1);
        for _ in 0..4 {
            params.extend_from_slice(&logit_row);
        }
        params.extend_from_slice(&[0.0, 0.0, 0.0]);
        params.extend_from_slice(&[
            crate::vmath::log(4.0),
            crate::vmath::log(2.0),
            0.0,
            0.0,
            crate::vmath::log(0.1),
        ]);
        let net = BeamNet::from_flat(3, &params, 8.0).unwrap();
        (params, net)
    }

    #[test]
    fn gelu_matches_its_definition_and_symmetry() {
        assert_eq!(SQRT_2_OVER_PI, libm::sqrt(2.0 / core::f64::consts::PI));
        assert_eq!(gelu(0.0), 0.0);
        for x in [-3.0, -0.7, 0.25, 1.0, 2.5] {
            assert!((gelu(x) - gelu_textbook(x)).abs() < 1e-15);
            // tanh is odd, so gelu(x) - gelu(-x) = x exactly in real arithmetic.
            assert!((gelu(x) - gelu(-x) - x).abs() < 1e-15);
        }
        // Far out GELU is the identity on the right and 0 on the left.
        assert!((gelu(10.0) - 10.0).abs() < 1e-12 && gelu(-10.0).abs() < 1e-12);
    }

    #[test]
    fn forward_pass_of_the_hand_fixture() {
        let (params, net) = fixture();
        assert_eq!(net.hidden(), 3);
        assert_eq!(net.to_flat(), params);
        assert_eq!(params.len(), 8 * 3 + 5);
        // Pre-activations at z_star = 2: (1 * 1/4, 2 * 1/2, 4/4 - 2/2) = (1/4, 1, 0).
        let h = [gelu_textbook(0.25), gelu_textbook(1.0), 0.0];
        let shared = 0.5 * h[0] - 1.0 * h[1] + 2.0 * h[2];
        let out = net.forward(2.0);
        let expected = [
            crate::vmath::log(4.0) + shared,
            crate::vmath::log(2.0) + shared,
            shared,
            shared,
            crate::vmath::log(0.1),
        ];
        for (o, e) in out.iter().zip(&expected) {
            assert!((o - e).abs() < 1e-14, "{out:?} vs {expected:?}");
        }
        for z_star in [0.0, 2.0, 5.5, 8.0] {
            let mix = net.mixture(z_star, 1.0);
            assert!((mix.z_hit - 0.5).abs() < 1e-15);
            assert!((mix.z_short - 0.25).abs() < 1e-15);
            assert!((mix.z_max - 0.125).abs() < 1e-15);
            assert!((mix.z_rand - 0.125).abs() < 1e-15);
            assert!((mix.sigma_hit - 0.101).abs() < 1e-15);
        }
        // Features are clipped to the sensor's range: beyond max_range is max_range.
        assert_eq!(net.forward(50.0), net.forward(8.0));
        assert_eq!(net.forward(-1.0), net.forward(0.0));
    }

    #[test]
    fn softmax_survives_huge_logits() {
        // b2 logits near the parameter bound: a naive softmax would overflow exp.
        let mut params = vec![0.0; BeamNet::flat_len(1)];
        let b2 = params.len() - 5;
        params[b2..].copy_from_slice(&[9e5, 9e5 - crate::vmath::log(3.0), -9e5, 0.0, 9e5]);
        let net = BeamNet::from_flat(1, &params, 4.0).unwrap();
        let mix = net.mixture(1.0, 1.0);
        // 9e5 - ln 3 is stored to about 6e-11, hence the tolerance.
        assert!((mix.z_hit - 0.75).abs() < 1e-9 && (mix.z_short - 0.25).abs() < 1e-9);
        assert_eq!(mix.z_max, 0.0);
        assert!(mix.sigma_hit.is_finite());
    }

    #[test]
    fn from_flat_rejects_bad_weights_with_clear_messages() {
        let (params, _) = fixture();
        let e = BeamNet::from_flat(3, &params[..28], 8.0).unwrap_err();
        assert_eq!(
            e,
            Error::Shape {
                what: "BeamNet params",
                expected: 29,
                found: 28
            }
        );
        assert_eq!(
            e.to_string(),
            "BeamNet params has 28 values where 29 are needed"
        );
        let mut bad = params.clone();
        bad[7] = f64::NAN; // b1[1]
        let message = BeamNet::from_flat(3, &bad, 8.0).unwrap_err().to_string();
        assert!(message.contains("entry 7 (b1[1]) is NaN"), "{message}");
        bad[7] = 0.0;
        bad[28] = f64::INFINITY; // b2[4]
        let message = BeamNet::from_flat(3, &bad, 8.0).unwrap_err().to_string();
        assert!(message.contains("entry 28 (b2[4]) is inf"), "{message}");
        assert!(BeamNet::from_flat(0, &params[..5], 8.0).is_err());
        assert!(BeamNet::from_flat(3, &params, 0.0).is_err());
        assert!(BeamNet::from_flat(3, &params, 1e12).is_err());
        assert!(BeamNet::from_flat(3, &params, f64::NAN).is_err());
    }

    /// A hidden = 3 net whose mixture does change with the range (every row of w2
    /// differs), for the density checks.
    fn varying_fixture() -> BeamNet {
        let (mut params, _) = fixture();
        let w2 = [
            [0.5, -1.0, 2.0],
            [1.0, 0.0, -1.0],
            [-0.5, 0.3, 0.0],
            [0.0, 0.0, 0.7],
            [0.4, -0.2, 0.1],
        ];
        for (k, row) in w2.iter().enumerate() {
            params[9 + 3 * k..12 + 3 * k].copy_from_slice(row);
        }
        BeamNet::from_flat(3, &params, 8.0).unwrap()
    }

    /// Composite Simpson on [a, b] with n (even) intervals.
    fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
        let h = (b - a) / n as f64;
        let inner: f64 = (1..n)
            .map(|i| f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
            .sum();
        (f(a) + inner + f(b)) * h / 3.0
    }

    #[test]
    fn learned_model_is_a_proper_density() {
        let model = LearnedBeamModel::new(varying_fixture(), 0.7).unwrap();
        let max_range = model.net.max_range();
        let density = |z: f64, z_star: f64| crate::vmath::exp(model.beam_log_density(z, z_star));
        let mut sigmas = Vec::new();
        for z_star in [0.5, 3.0, 7.9] {
            let beam = model.beam_at(z_star);
            sigmas.push(beam.sigma_hit());
            let weights = beam.z_hit() + beam.z_short() + beam.z_max() + beam.z_rand();
            assert!((weights - 1.0).abs() < 1e-12);
            // The continuous part integrates (piecewise: the short component stops at
            // z_star, so the upper piece starts just above it) with the atom at
            // max_range to one.
            let below = simpson(|z| density(z, z_star), 0.0, z_star, 4000);
            let above = simpson(
                |z| density(z, z_star),
                z_star * (1.0 + 1e-12),
                max_range * (1.0 - 1e-12),
                4000,
            );
            let atom = model.beam_atom(max_range, z_star);
            assert!((atom - beam.z_max()).abs() < 1e-15 && atom > 0.0);
            assert!(
                (below + above + atom - 1.0).abs() < 1e-9,
                "z* = {z_star}: {}",
                below + above + atom
            );
            // The CDF is that integral: 0 at 0, the continuous mass just below max_range,
            // 1 at max_range, and matches the integral at z_star.
            assert_eq!(model.beam_cdf(0.0, z_star), 0.0);
            assert!(
                (model.beam_cdf(max_range * (1.0 - 1e-12), z_star) - (1.0 - atom)).abs() < 1e-6
            );
            assert_eq!(model.beam_cdf(max_range, z_star), 1.0);
            assert!((model.beam_cdf(z_star, z_star) - below).abs() < 1e-9);
            // beam_score is the three separate answers.
            let score = model.beam_score(2.0, z_star);
            assert_eq!(score.cdf, model.beam_cdf(2.0, z_star));
            assert_eq!(score.log_density, model.beam_log_density(2.0, z_star));
        }
        // The fixture really is range-dependent.
        assert!((sigmas[0] - sigmas[2]).abs() > 1e-3, "{sigmas:?}");
    }

    #[test]
    fn temperature_scales_sigma_hit_only() {
        let model = LearnedBeamModel::new(varying_fixture(), 0.7).unwrap();
        let hot = model.scaled(2.0).scaled(1.5);
        assert_eq!(hot.scale, 3.0);
        for z_star in [1.0, 6.0] {
            let (a, b) = (model.beam_at(z_star), hot.beam_at(z_star));
            assert!((b.sigma_hit() - 3.0 * a.sigma_hit()).abs() < 1e-15);
            assert_eq!(
                (a.z_hit(), a.z_short(), a.z_max(), a.z_rand()),
                (b.z_hit(), b.z_short(), b.z_max(), b.z_rand())
            );
            let mix = model.net.mixture(z_star, model.lambda_short);
            assert_eq!(a.sigma_hit(), mix.sigma_hit);
        }
        assert_eq!(model.scaled(f64::NAN).scale, 1.0);
        // A scale that drives the width out of range is clamped, never NaN.
        let frozen = model.scaled(0.0).beam_at(2.0);
        assert_eq!(frozen.sigma_hit(), BEAM_PARAM_MIN);
        assert!(model.scaled(0.0).beam_log_density(2.0, 2.0).is_finite());
        assert!(LearnedBeamModel::new(varying_fixture(), 0.0).is_err());
        assert!(LearnedBeamModel::new(varying_fixture(), f64::NAN).is_err());
    }

    #[test]
    fn checksum_is_fnv1a_over_little_endian_bits() {
        // Published FNV-1a 64 test vectors.
        assert_eq!(fnv1a_64(b"".iter().copied()), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a_64(b"a".iter().copied()), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a_64(b"foobar".iter().copied()), 0x8594_4171_f739_67e8);
        // 1.0 is 0x3ff0_0000_0000_0000: little-endian bytes 00 x6, f0, 3f.
        let one = [0u8, 0, 0, 0, 0, 0, 0xf0, 0x3f];
        assert_eq!(checksum(&[1.0]), fnv1a_64(one.iter().copied()));
        // Order and the last bit matter.
        assert_ne!(checksum(&[1.0, 2.0]), checksum(&[2.0, 1.0]));
        assert_ne!(
            checksum(&[1.0]),
            checksum(&[f64::from_bits(1.0f64.to_bits() + 1)])
        );
    }
}
