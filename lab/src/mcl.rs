//! Monte Carlo localization's parts, tempered (F3; Exercises 3 and 4): Thrun's odometry
//! motion model ([`sample_motion_model_odometry`]), weights `p(z | x, m)^kappa` computed in
//! log space and normalized by subtracting the maximum ([`tempered_weights`], so no scan can
//! underflow), and augmented MCL's random-particle injection at the rate
//! `max(0, 1 - w_fast / w_slow)` ([`RecoveryMonitor`]). The Tempering Lab runs them
//! (`tempering_lab`).

use alloc::vec::Vec;

use inloop_core::error::{check_range, Error, Result};
use inloop_core::{vmath, Rng};

use crate::world::{wrap_angle, Se2};

// ---------------------------------------------------------------------------------------
// The odometry motion model
// ---------------------------------------------------------------------------------------

/// Relative motion read from odometry, decomposed as Thrun does: turn `rot1`, drive
/// `trans` straight, turn `rot2` (radians, metres, radians).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OdometryDelta {
    /// First rotation, towards the direction of travel.
    pub rot1: f64,
    /// Straight-line translation, metres (non-negative).
    pub trans: f64,
    /// Final rotation onto the new heading.
    pub rot2: f64,
}

impl OdometryDelta {
    /// The decomposition of the motion from `from` to `to` (Thrun, Table 5.6, lines 2-4).
    /// A pure rotation (translation below 1e-9 m) is all `rot2`, so `rot1` stays defined.
    pub fn between(from: &Se2, to: &Se2) -> OdometryDelta {
        let (dx, dy) = (to.x - from.x, to.y - from.y);
        let trans = libm::hypot(dx, dy);
        let rot1 = if trans < 1e-9 {
            0.0
        } else {
            wrap_angle(libm::atan2(dy, dx) - from.theta)
        };
        let rot2 = wrap_angle(to.theta - from.theta - rot1);
        OdometryDelta { rot1, trans, rot2 }
    }

    /// The noise-free motion: `pose` moved by this delta.
    pub fn apply(&self, pose: &Se2) -> Se2 {
        let heading = pose.theta + self.rot1;
        Se2::new(
            pose.x + self.trans * libm::cos(heading),
            pose.y + self.trans * libm::sin(heading),
            wrap_angle(heading + self.rot2),
        )
    }
}

/// The four noise parameters of the odometry model (Thrun's `alpha_1..alpha_4`; the
/// chapter reserves `alpha` for exactly these). Variances are
/// `alpha1 rot^2 + alpha2 trans^2` for each rotation and
/// `alpha3 trans^2 + alpha4 (rot1^2 + rot2^2)` for the translation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionNoise {
    /// Rotation noise from rotation.
    pub alpha1: f64,
    /// Rotation noise from translation.
    pub alpha2: f64,
    /// Translation noise from translation.
    pub alpha3: f64,
    /// Translation noise from rotation.
    pub alpha4: f64,
}

impl MotionNoise {
    /// Each alpha must be finite and in `[0, 10]`.
    pub fn validate(&self) -> Result<()> {
        check_range("alpha1", self.alpha1, 0.0, 10.0)?;
        check_range("alpha2", self.alpha2, 0.0, 10.0)?;
        check_range("alpha3", self.alpha3, 0.0, 10.0)?;
        check_range("alpha4", self.alpha4, 0.0, 10.0)?;
        Ok(())
    }

    /// Zero-mean Gaussian perturbations `(e_rot1, e_trans, e_rot2)` of `delta`, each with
    /// the variance of Table 5.6 (drawn in that order).
    pub(crate) fn draw(&self, delta: &OdometryDelta, rng: &mut Rng) -> (f64, f64, f64) {
        let (r1, t, r2) = (
            delta.rot1 * delta.rot1,
            delta.trans * delta.trans,
            delta.rot2 * delta.rot2,
        );
        let sd_rot1 = libm::sqrt(self.alpha1 * r1 + self.alpha2 * t);
        let sd_trans = libm::sqrt(self.alpha3 * t + self.alpha4 * (r1 + r2));
        let sd_rot2 = libm::sqrt(self.alpha1 * r2 + self.alpha2 * t);
        (
            rng.gaussian(0.0, sd_rot1),
            rng.gaussian(0.0, sd_trans),
            rng.gaussian(0.0, sd_rot2),
        )
    }
}

/// Thrun's `sample_motion_model_odometry` (Table 5.6): perturb the odometry delta by the
/// model's noise, then apply it to `pose`. Inputs are the filter's own (finite) state;
/// callers validate user-supplied noise with [`MotionNoise::validate`].
pub fn sample_motion_model_odometry(
    pose: &Se2,
    delta: &OdometryDelta,
    noise: &MotionNoise,
    rng: &mut Rng,
) -> Se2 {
    let (e_rot1, e_trans, e_rot2) = noise.draw(delta, rng);
    let noisy = OdometryDelta {
        rot1: delta.rot1 - e_rot1,
        trans: delta.trans - e_trans,
        rot2: delta.rot2 - e_rot2,
    };
    noisy.apply(pose)
}

// ---------------------------------------------------------------------------------------
// Tempered weights and augmented MCL
// ---------------------------------------------------------------------------------------

/// The tempered weights `p^kappa`, normalized: `w_i ∝ exp(kappa (l_i - max_j l_j))` from the
/// per-particle log-likelihoods `l_i` (F3, Step 3). Errors: empty or non-finite input,
/// `kappa` outside `(0, 100]`.
pub fn tempered_weights(log_lik: &[f64], kappa: f64) -> Result<Vec<f64>> {
    check_kappa(kappa)?;
    inloop_core::error::check_all_finite("log-likelihoods", log_lik)?;
    let max = log_lik.iter().fold(f64::NEG_INFINITY, |m, &l| m.max(l));
    let mut w: Vec<f64> = log_lik.iter().map(|&l| kappa * (l - max)).collect();
    vmath::exp_in_place(&mut w);
    // The maximum contributes exp(0) = 1, so the sum is at least 1.
    let total: f64 = w.iter().sum();
    for wi in w.iter_mut() {
        *wi /= total;
    }
    Ok(w)
}

pub(crate) fn check_kappa(kappa: f64) -> Result<f64> {
    check_range("kappa", kappa, 1e-3, 100.0)
}

/// `log((1/n) sum exp(v_i))` by max-subtraction (no overflow or underflow). Empty input
/// gives negative infinity.
pub fn log_mean_exp(values: &[f64]) -> f64 {
    let max = values.iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v));
    if !max.is_finite() {
        return max;
    }
    let (sum, _) = vmath::exp_shifted_sums(values, max);
    max + vmath::log(sum / values.len() as f64)
}

/// `log(e^a + e^b)`, stable.
fn log_add_exp(a: f64, b: f64) -> f64 {
    let (hi, lo) = if a >= b { (a, b) } else { (b, a) };
    if lo == f64::NEG_INFINITY {
        return hi;
    }
    hi + vmath::log1p(vmath::exp(lo - hi))
}

/// Augmented MCL's kidnap detector (Thrun, Table 8.3): a slow and a fast exponential
/// average of the mean likelihood, `w_slow += alpha_slow (w_avg - w_slow)` and likewise
/// for `w_fast`, with `alpha_slow < alpha_fast`. When the recent likelihood falls below the
/// long-run one, a fraction `max(0, 1 - w_fast / w_slow)` of the particles is replaced by
/// uniform random poses.
///
/// Both averages are kept as logarithms and updated by log-sum-exp, so they neither
/// underflow nor overflow whatever the scan's scale. The first update initializes both.
#[derive(Debug, Clone, PartialEq)]
pub struct RecoveryMonitor {
    alpha_slow: f64,
    alpha_fast: f64,
    log_w_slow: f64,
    log_w_fast: f64,
    started: bool,
}

impl RecoveryMonitor {
    /// Errors unless `0 < alpha_slow < alpha_fast <= 1`.
    pub fn new(alpha_slow: f64, alpha_fast: f64) -> Result<RecoveryMonitor> {
        check_range("alpha_slow", alpha_slow, f64::MIN_POSITIVE, 1.0)?;
        check_range("alpha_fast", alpha_fast, f64::MIN_POSITIVE, 1.0)?;
        if alpha_slow >= alpha_fast {
            return Err(Error::Invalid {
                what: "alpha_slow",
                why: alloc::format!("must be below alpha_fast ({alpha_slow} >= {alpha_fast})"),
            });
        }
        Ok(RecoveryMonitor {
            alpha_slow,
            alpha_fast,
            log_w_slow: 0.0,
            log_w_fast: 0.0,
            started: false,
        })
    }

    /// Folds in this step's `log w_avg` and returns the injection probability. A
    /// non-finite value is ignored (the probability is unchanged).
    pub fn update(&mut self, log_w_avg: f64) -> f64 {
        if log_w_avg.is_finite() {
            if self.started {
                let ema = |old: f64, alpha: f64| {
                    log_add_exp(vmath::log1p(-alpha) + old, vmath::log(alpha) + log_w_avg)
                };
                self.log_w_slow = ema(self.log_w_slow, self.alpha_slow);
                self.log_w_fast = ema(self.log_w_fast, self.alpha_fast);
            } else {
                self.log_w_slow = log_w_avg;
                self.log_w_fast = log_w_avg;
                self.started = true;
            }
        }
        self.injection_probability()
    }

    /// `max(0, 1 - w_fast / w_slow)`.
    pub fn injection_probability(&self) -> f64 {
        (1.0 - vmath::exp(self.log_w_fast - self.log_w_slow)).max(0.0)
    }

    /// `(log w_slow, log w_fast)`.
    pub fn log_averages(&self) -> (f64, f64) {
        (self.log_w_slow, self.log_w_fast)
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    /// Mean and variance of samples, two passes.
    fn moments(v: &[f64]) -> (f64, f64) {
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let var = v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0);
        (mean, var)
    }

    #[test]
    fn noise_free_motion_reproduces_the_odometry() {
        let from = Se2::new(1.0, 2.0, 0.4);
        let to = Se2::new(1.7, 1.5, -2.8);
        let delta = OdometryDelta::between(&from, &to);
        let quiet = MotionNoise {
            alpha1: 0.0,
            alpha2: 0.0,
            alpha3: 0.0,
            alpha4: 0.0,
        };
        let mut rng = Rng::seed_from_u64(1);
        for p in [
            delta.apply(&from),
            sample_motion_model_odometry(&from, &delta, &quiet, &mut rng),
        ] {
            assert!((p.x - to.x).abs() < 1e-12 && (p.y - to.y).abs() < 1e-12);
            assert!(p.heading_error(&to) < 1e-12);
        }
        // A pure rotation keeps rot1 at zero.
        let spin = OdometryDelta::between(&from, &Se2::new(1.0, 2.0, 1.0));
        assert_eq!((spin.rot1, spin.trans), (0.0, 0.0));
        assert!((spin.rot2 - 0.6).abs() < 1e-12);
    }

    #[test]
    fn motion_model_moments_match_the_noise_free_motion() {
        let noise = MotionNoise {
            alpha1: 0.01,
            alpha2: 0.02,
            alpha3: 0.03,
            alpha4: 0.04,
        };
        let mut rng = Rng::seed_from_u64(42);
        let n = 100_000;
        let origin = Se2::new(0.0, 0.0, 0.0);

        // Straight 1 m: rot1, rot2 ~ N(0, alpha2), trans ~ N(1, alpha3), independent. So
        // theta' has variance 2 alpha2; E[x'] = E[cos rot1] = exp(-alpha2 / 2);
        // Var[y'] = E[trans^2] E[sin^2 rot1] = (1 + alpha3)(1 - exp(-2 alpha2)) / 2.
        let straight = OdometryDelta {
            rot1: 0.0,
            trans: 1.0,
            rot2: 0.0,
        };
        let samples: Vec<Se2> = (0..n)
            .map(|_| sample_motion_model_odometry(&origin, &straight, &noise, &mut rng))
            .collect();
        let (mx, _) = moments(&samples.iter().map(|p| p.x).collect::<Vec<_>>());
        let (my, vy) = moments(&samples.iter().map(|p| p.y).collect::<Vec<_>>());
        let (mt, vt) = moments(&samples.iter().map(|p| p.theta).collect::<Vec<_>>());
        let se = |var: f64| 4.0 * libm::sqrt(var / n as f64);
        assert!(
            (mx - vmath::exp(-0.01)).abs() < se(0.03 + 0.02),
            "E[x'] = {mx}"
        );
        assert!(my.abs() < se(vy), "E[y'] = {my}");
        let vy_true = 1.03 * (1.0 - vmath::exp(-0.04)) / 2.0;
        assert!(
            (vy - vy_true).abs() < 0.02 * vy_true,
            "Var[y'] = {vy} vs {vy_true}"
        );
        assert!(mt.abs() < se(0.04), "E[theta'] = {mt}");
        assert!((vt - 0.04).abs() < 0.02 * 0.04, "Var[theta'] = {vt}");

        // Turn in place by 0.5 then 0.3: theta' ~ N(0.8, alpha1 (0.25 + 0.09)) and the
        // spurious translation has variance alpha4 (0.25 + 0.09).
        let turn = OdometryDelta {
            rot1: 0.5,
            trans: 0.0,
            rot2: 0.3,
        };
        let samples: Vec<Se2> = (0..n)
            .map(|_| sample_motion_model_odometry(&origin, &turn, &noise, &mut rng))
            .collect();
        let (mt, vt) = moments(&samples.iter().map(|p| p.theta).collect::<Vec<_>>());
        assert!((mt - 0.8).abs() < se(0.0034), "E[theta'] = {mt}");
        assert!((vt - 0.0034).abs() < 0.02 * 0.0034, "Var[theta'] = {vt}");
        let r2: Vec<f64> = samples.iter().map(|p| p.x * p.x + p.y * p.y).collect();
        let (mr2, _) = moments(&r2);
        assert!(
            (mr2 - 0.04 * 0.34).abs() < 0.02 * 0.0136,
            "E[trans^2] = {mr2}"
        );
    }

    #[test]
    fn tempered_weights_are_normalized_powers() {
        let log_lik = [-3.0, -1.0, -2.5, -1.2];
        for kappa in [0.5, 1.0, 3.0] {
            let w = tempered_weights(&log_lik, kappa).unwrap();
            let raw: Vec<f64> = log_lik.iter().map(|&l| vmath::exp(kappa * l)).collect();
            let total: f64 = raw.iter().sum();
            for (wi, ri) in w.iter().zip(&raw) {
                assert!((wi - ri / total).abs() < 1e-15);
            }
        }
        // A 1000-beam scan: exp(-5000) underflows, the shifted weights do not.
        let w = tempered_weights(&[-5000.0, -5001.0], 1.0).unwrap();
        assert!((w[0] - 1.0 / (1.0 + vmath::exp(-1.0))).abs() < 1e-15);
        assert!(tempered_weights(&[], 1.0).is_err());
        assert!(tempered_weights(&[1.0], 0.0).is_err());
        assert!(tempered_weights(&[f64::NAN], 1.0).is_err());
    }

    #[test]
    fn recovery_monitor_follows_thruns_averages() {
        let (slow, fast) = (0.05, 0.5);
        let mut monitor = RecoveryMonitor::new(slow, fast).unwrap();
        // Linear-space reference of Table 8.3, initialized at the first average.
        let averages = [2.0, 2.0, 0.1, 0.1, 0.1, 2.0];
        let (mut w_slow, mut w_fast) = (averages[0], averages[0]);
        for (k, &w_avg) in averages.iter().enumerate() {
            if k > 0 {
                w_slow += slow * (w_avg - w_slow);
                w_fast += fast * (w_avg - w_fast);
            }
            let p = monitor.update(vmath::log(w_avg));
            let expected = (1.0 - w_fast / w_slow).max(0.0);
            assert!((p - expected).abs() < 1e-12, "step {k}: {p} vs {expected}");
        }
        // Steady likelihood never injects; a drop does.
        let mut steady = RecoveryMonitor::new(slow, fast).unwrap();
        assert_eq!((steady.update(0.3), steady.update(0.3)), (0.0, 0.0));
        assert!(steady.update(-2.0) > 0.0);
        assert!(RecoveryMonitor::new(0.5, 0.1).is_err());
        assert!(RecoveryMonitor::new(0.0, 0.1).is_err());
        assert!((log_mean_exp(&[-1000.0, -1000.0]) + 1000.0).abs() < 1e-12);
    }
}
