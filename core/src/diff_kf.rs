//! `DiffKf1d`: the scalar Kalman filter as a differentiable program (F4, F5).
//!
//! The model is `x_t = a x_{t-1} + b u_t + w_t`, `w_t ~ N(0, r)`, and `z_t = x_t + v_t`,
//! `v_t ~ N(0, q)`. The learnable parameters are `theta = (log r, log q)`: working in
//! logs keeps both variances positive by construction, so no step of gradient descent
//! can propose a negative one.
//!
//! The gradient is exact and computed in the same forward pass as the filter: every
//! quantity the filter produces travels together with its two partial derivatives
//! (forward-mode differentiation, F5 Steps 2-4), and each step's loss term adds its own
//! derivative (F5 Step 5). With two parameters this costs two extra numbers per
//! quantity, and needs no tape.
//!
//! Two losses are offered. `Evidence` (F4) scores one-step-ahead predictions of the
//! measurements and never looks at the true state; `StateNll` scores the posterior
//! against logged ground truth, which only a simulator or a motion-capture room has.

use alloc::vec::Vec;

use crate::error::{check_finite, Error, Result};
use crate::log_sum::LogDensitySum;
use crate::rng::Rng;

/// ln(2 pi), the constant of every Gaussian log density (F4, Step 4).
const LN_2PI: f64 = 1.837_877_066_409_345_5;

/// The two-sided 95% quantile of the standard normal, for the plotted band.
const Z95: f64 = 1.959_964;

/// A scalar Kalman filter with theta = (log r, log q) exposed for training (F5).
///
/// `r` is the process-noise variance, `q` the measurement-noise variance. Both logs are
/// finite: [`DiffKf1d::new`] and [`DiffKf1d::from_variances`] check it, and descent keeps
/// it or reports the step that broke it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiffKf1d {
    /// log r: the log of the process-noise variance (F5).
    log_r: f64,
    /// log q: the log of the measurement-noise variance (F5).
    log_q: f64,
}

/// A logged trajectory of the scalar system (the `traj_log` of `train_dkf`).
///
/// Index `t` of `u`, `z` and `x` holds step `t + 1` of the chapter's `1..T`. `u` may be
/// empty (no control: every `u_t` is 0) or as long as `z`; `x`, the ground-truth state,
/// may be empty (a real robot's log, usable with the evidence loss only) or as long as
/// `z`.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajLog1d {
    /// State-transition coefficient `a` (known, not learned).
    pub a: f64,
    /// Control gain `b` (known, not learned).
    pub b: f64,
    /// Controls `u_1..u_T` (or empty for none).
    pub u: Vec<f64>,
    /// Measurements `z_1..z_T`.
    pub z: Vec<f64>,
    /// True states `x_1..x_T` (or empty when there is no ground truth).
    pub x: Vec<f64>,
    /// Mean of the initial belief over `x_0`.
    pub mu0: f64,
    /// Standard deviation of the initial belief over `x_0` (0 = known exactly).
    pub sigma0: f64,
}

/// Which proper score the trainer descends (the `loss` input of `train_dkf`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DkfLoss {
    /// F4: the negative log evidence, summed over one-step-ahead measurement
    /// predictions. Needs no ground truth.
    Evidence,
    /// The supervised alternative: the negative log posterior density of the true
    /// state. Needs `x`, which only simulation or motion capture provides.
    StateNll,
}

/// What the filter reports at one step, for plotting and for consistency checks
/// (F4's innovations; Chapter 11's NEES).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilterStep {
    /// Posterior mean mu_t.
    pub mean: f64,
    /// Posterior variance sigma_t^2.
    pub variance: f64,
    /// Innovation nu_t = z_t - mu_bar_t.
    pub innovation: f64,
    /// Innovation variance S_t = sigma_bar_t^2 + q.
    pub innovation_variance: f64,
    /// Normalized estimation error squared (x_t - mu_t)^2 / sigma_t^2; NaN without
    /// ground truth.
    pub nees: f64,
    /// Lower end of the 95% band, mu_t - 1.959964 sigma_t.
    pub lo95: f64,
    /// Upper end of the 95% band, mu_t + 1.959964 sigma_t.
    pub hi95: f64,
}

/// A number together with its partial derivatives with respect to (log r, log q):
/// the unit of forward-mode differentiation (F5, "sensitivities carried forward").
#[derive(Debug, Clone, Copy)]
struct Tangent {
    value: f64,
    d: [f64; 2],
}

/// Index of log r and log q inside `Tangent::d`.
const LOG_R: usize = 0;
const LOG_Q: usize = 1;

/// Everything one filter step computes, with sensitivities (F5 Steps 1-4).
#[derive(Debug, Clone, Copy)]
struct Step {
    nu: Tangent,
    s: Tangent,
    /// 1 / S, computed once per step and shared by the gain and the loss.
    inv_s: f64,
    mu: Tangent,
    sigma2: Tangent,
}

impl TrajLog1d {
    /// Checks the log (finite numbers, `z` non-empty, `u` and `x` empty or as long as
    /// `z`, `sigma0 >= 0`), so the filter can run on it without producing NaN.
    pub fn validate(&self) -> Result<()> {
        check_finite("a", self.a)?;
        check_finite("b", self.b)?;
        check_finite("mu0", self.mu0)?;
        crate::error::check_range("sigma0", self.sigma0, 0.0, f64::MAX)?;
        crate::error::check_all_finite("z", &self.z)?;
        for (what, values) in [("u", &self.u), ("x", &self.x)] {
            if values.is_empty() {
                continue;
            }
            if values.len() != self.z.len() {
                return Err(Error::Shape {
                    what,
                    expected: self.z.len(),
                    found: values.len(),
                });
            }
            crate::error::check_all_finite(what, values)?;
        }
        Ok(())
    }

    /// [`TrajLog1d::validate`], plus the ground truth the state-NLL loss needs.
    pub fn validate_for(&self, loss: DkfLoss) -> Result<()> {
        self.validate()?;
        if loss == DkfLoss::StateNll && self.x.len() != self.z.len() {
            return Err(Error::Invalid {
                what: "x",
                why: "the state-NLL loss needs the true state at every step; use the evidence loss on a log without ground truth".into(),
            });
        }
        Ok(())
    }

    /// The control at step index `t` (0 when the log carries none).
    fn control(&self, t: usize) -> f64 {
        self.u.get(t).copied().unwrap_or(0.0)
    }
}

impl DiffKf1d {
    /// The filter at theta = (log r, log q); both must be finite.
    pub fn new(log_r: f64, log_q: f64) -> Result<DiffKf1d> {
        Ok(DiffKf1d {
            log_r: check_finite("log_r", log_r)?,
            log_q: check_finite("log_q", log_q)?,
        })
    }

    /// log r, the first learnable parameter.
    pub fn log_r(&self) -> f64 {
        self.log_r
    }

    /// log q, the second learnable parameter.
    pub fn log_q(&self) -> f64 {
        self.log_q
    }

    /// The filter with process variance `r` and measurement variance `q` (both > 0),
    /// stored as theta = (log r, log q) (F5: positivity lives in the parameterization).
    pub fn from_variances(r: f64, q: f64) -> Result<DiffKf1d> {
        crate::error::check_range("r", r, f64::MIN_POSITIVE, f64::MAX)?;
        crate::error::check_range("q", q, f64::MIN_POSITIVE, f64::MAX)?;
        Ok(DiffKf1d {
            log_r: crate::vmath::log(r),
            log_q: crate::vmath::log(q),
        })
    }

    /// The process-noise variance r = exp(log r).
    pub fn r(&self) -> f64 {
        crate::vmath::exp(self.log_r)
    }

    /// The measurement-noise variance q = exp(log q).
    pub fn q(&self) -> f64 {
        crate::vmath::exp(self.log_q)
    }

    /// Runs the filter over the log, handing each step's values and sensitivities to
    /// `visit` (F5: the recursion shared by the loss, its gradient and the plot).
    fn run(&self, log: &TrajLog1d, mut visit: impl FnMut(usize, &Step)) {
        let (r, q) = (crate::vmath::exp(self.log_r), crate::vmath::exp(self.log_q));
        let (a, b) = (log.a, log.b);
        // The initial belief is given, not learned: its sensitivities are zero.
        let mut mu = Tangent {
            value: log.mu0,
            d: [0.0; 2],
        };
        let mut sigma2 = Tangent {
            value: log.sigma0 * log.sigma0,
            d: [0.0; 2],
        };

        for (t, &z) in log.z.iter().enumerate() {
            // F5 Step 1 and 2, the prediction: mu_bar = a mu + b u, sigma_bar^2 =
            // a^2 sigma^2 + r; only the variance picks up a direct dependence, through
            // dr/dlog r = r.
            let mu_bar = Tangent {
                value: a * mu.value + b * log.control(t),
                d: [a * mu.d[LOG_R], a * mu.d[LOG_Q]],
            };
            let sigma2_bar = Tangent {
                value: a * a * sigma2.value + r,
                d: [a * a * sigma2.d[LOG_R] + r, a * a * sigma2.d[LOG_Q]],
            };

            // F5 Step 3, the innovation and its variance: nu = z - mu_bar, S =
            // sigma_bar^2 + q, with dq/dlog q = q.
            let nu = Tangent {
                value: z - mu_bar.value,
                d: [-mu_bar.d[LOG_R], -mu_bar.d[LOG_Q]],
            };
            let s = Tangent {
                value: sigma2_bar.value + q,
                d: [sigma2_bar.d[LOG_R], sigma2_bar.d[LOG_Q] + q],
            };

            // F5 Step 3, the gain K = sigma_bar^2 / S by the quotient rule, dK = (d sigma_bar^2
            // - K dS) / S, written as ((1 - K) d sigma_bar^2 - K dq) / S with 1 - K = q / S:
            // the same quantities without the cancellation of 1 - K when q << sigma_bar^2.
            let inv_s = 1.0 / s.value;
            let k_value = sigma2_bar.value * inv_s;
            let one_minus_k = q * inv_s;
            let dq = [0.0, q];
            let mut k = Tangent {
                value: k_value,
                d: [0.0; 2],
            };
            for p in [LOG_R, LOG_Q] {
                k.d[p] = (one_minus_k * sigma2_bar.d[p] - k_value * dq[p]) * inv_s;
            }

            // F5 Step 4, the update and its derivative: mu = mu_bar + K nu, sigma^2 =
            // (1 - K) sigma_bar^2, whose derivative (1 - K) d sigma_bar^2 - sigma_bar^2 dK is
            // (1 - K)^2 d sigma_bar^2 + K^2 dq. These feed the next step: that is the recursion.
            let mut mu_post = Tangent {
                value: mu_bar.value + k.value * nu.value,
                d: [0.0; 2],
            };
            let mut sigma2_post = Tangent {
                value: one_minus_k * sigma2_bar.value,
                d: [0.0; 2],
            };
            for p in [LOG_R, LOG_Q] {
                mu_post.d[p] = mu_bar.d[p] + nu.value * k.d[p] + k.value * nu.d[p];
                sigma2_post.d[p] =
                    one_minus_k * one_minus_k * sigma2_bar.d[p] + k_value * k_value * dq[p];
            }

            visit(
                t,
                &Step {
                    nu,
                    s,
                    inv_s,
                    mu: mu_post,
                    sigma2: sigma2_post,
                },
            );
            mu = mu_post;
            sigma2 = sigma2_post;
        }
    }

    /// Loss and its exact gradient `(loss, d_log_r, d_log_q)` in one forward pass (F4 for
    /// the loss, F5 for the gradient), after checking the log for `loss`.
    ///
    /// ```
    /// use inloop_core::{DiffKf1d, DkfLoss, TrajLog1d};
    ///
    /// // The chapter's worked example: one step from a known state, r = q = 1, z_1 = 2.
    /// // S = 2 and nu = 2, so L = (ln 4 pi + 2) / 2, and both gradients are -1/4.
    /// let log = TrajLog1d { a: 1.0, b: 0.0, u: vec![0.0], z: vec![2.0], x: vec![0.0], mu0: 0.0, sigma0: 0.0 };
    /// let kf = DiffKf1d::new(0.0, 0.0).unwrap();
    /// let (loss, d_log_r, d_log_q) = kf.loss_and_grad(&log, DkfLoss::Evidence).unwrap();
    /// assert!((loss - 0.5 * ((4.0 * std::f64::consts::PI).ln() + 2.0)).abs() < 1e-12);
    /// assert!((d_log_r + 0.25).abs() < 1e-12 && (d_log_q + 0.25).abs() < 1e-12);
    /// ```
    pub fn loss_and_grad(&self, log: &TrajLog1d, loss: DkfLoss) -> Result<(f64, f64, f64)> {
        log.validate_for(loss)?;
        Ok(self.loss_and_grad_unchecked(log, loss))
    }

    /// [`DiffKf1d::loss_and_grad`] without the check of the log, for a loop that checked it
    /// once: on a log that fails [`TrajLog1d::validate_for`] the result is NaN, never a
    /// panic.
    pub fn loss_and_grad_unchecked(&self, log: &TrajLog1d, loss: DkfLoss) -> (f64, f64, f64) {
        // total = sum_t 0.5 (ln 2 pi + surprise_t); the 0.5 sum_t ln(variance_t) part
        // is one logarithm of a product, added at the end.
        let mut total = 0.0;
        let mut log_variances = LogDensitySum::new();
        let mut grad = [0.0; 2];
        match loss {
            DkfLoss::Evidence => self.run(log, |_, step| {
                // F4 Step 4: one Gaussian term per measurement, N(z; mu_bar, S).
                let (nu, inv_s) = (step.nu.value, step.inv_s);
                let surprise = nu * nu * inv_s;
                total += 0.5 * (LN_2PI + surprise);
                log_variances.add_density(step.s.value);
                // F5 Step 5: 0.5 [(1 - nu^2/S) dS/S + 2 nu dnu/S]. Negative when
                // nu^2 > S, so descent widens a surprised filter; the set point is
                // E[nu^2] = S, Chapter 11's NIS criterion.
                for p in [LOG_R, LOG_Q] {
                    grad[p] +=
                        0.5 * inv_s * ((1.0 - surprise) * step.s.d[p] + 2.0 * nu * step.nu.d[p]);
                }
            }),
            DkfLoss::StateNll => self.run(log, |t, step| {
                // The posterior N(mu_t, sigma_t^2) scored at the true state x_t; the
                // error e = x - mu has de = -d mu.
                let x = log.x.get(t).copied().unwrap_or(f64::NAN);
                let (mu, sigma2) = (step.mu.value, step.sigma2.value);
                let e = x - mu;
                let inv_sigma2 = 1.0 / sigma2;
                let surprise = e * e * inv_sigma2;
                total += 0.5 * (LN_2PI + surprise);
                log_variances.add_density(sigma2);
                // The same shape as F5 Step 5, with (e, sigma^2) for (nu, S).
                for p in [LOG_R, LOG_Q] {
                    grad[p] += 0.5
                        * inv_sigma2
                        * ((1.0 - surprise) * step.sigma2.d[p] - 2.0 * e * step.mu.d[p]);
                }
            }),
        }
        (
            total + 0.5 * log_variances.value(),
            grad[LOG_R],
            grad[LOG_Q],
        )
    }

    /// One step of gradient descent on theta (`train_dkf` line 9) with learning rate
    /// `lr`; returns the loss before the step. Errors if the log fails its check or the
    /// step leaves theta non-finite (theta is then unchanged).
    pub fn sgd_step(&mut self, log: &TrajLog1d, loss: DkfLoss, lr: f64) -> Result<f64> {
        log.validate_for(loss)?;
        let mut next = *self;
        let value = next.sgd_step_unchecked(log, loss, lr);
        next.check_theta()?;
        *self = next;
        Ok(value)
    }

    /// [`DiffKf1d::sgd_step`] without any check, for a loop that checked the log once: a
    /// bad log or rate leaves NaN in theta rather than panicking.
    pub fn sgd_step_unchecked(&mut self, log: &TrajLog1d, loss: DkfLoss, lr: f64) -> f64 {
        let (value, d_log_r, d_log_q) = self.loss_and_grad_unchecked(log, loss);
        self.log_r -= lr * d_log_r;
        self.log_q -= lr * d_log_q;
        value
    }

    /// Rejects a theta that descent drove to NaN or infinity.
    fn check_theta(&self) -> Result<()> {
        check_finite("log_r", self.log_r)?;
        check_finite("log_q", self.log_q)?;
        Ok(())
    }

    /// `train_dkf`: `epochs` full-batch descent steps with learning rate `lr` on one
    /// logged trajectory, validated first. Returns the loss before the last step.
    pub fn train(&mut self, log: &TrajLog1d, loss: DkfLoss, lr: f64, epochs: usize) -> Result<f64> {
        crate::error::check_range("lr", lr, 0.0, f64::MAX)?;
        log.validate_for(loss)?;
        let mut next = *self;
        let mut last = next.loss_and_grad_unchecked(log, loss).0;
        for _ in 0..epochs {
            last = next.sgd_step_unchecked(log, loss, lr);
        }
        next.check_theta()?;
        *self = next;
        Ok(last)
    }

    /// Per-step outputs for plotting: posterior mean and variance, innovation and its
    /// variance, NEES against the logged truth (NaN where there is none) and the 95%
    /// band (F4; Chapter 11's consistency checks). Unchecked like
    /// [`DiffKf1d::loss_and_grad_unchecked`].
    pub fn filter(&self, log: &TrajLog1d) -> Vec<FilterStep> {
        let mut steps = Vec::with_capacity(log.z.len());
        self.run(log, |t, step| {
            let (mean, variance) = (step.mu.value, step.sigma2.value);
            let x = log.x.get(t).copied().unwrap_or(f64::NAN);
            let half_width = Z95 * libm::sqrt(variance);
            steps.push(FilterStep {
                mean,
                variance,
                innovation: step.nu.value,
                innovation_variance: step.s.value,
                nees: (x - mean) * (x - mean) / variance,
                lo95: mean - half_width,
                hi95: mean + half_width,
            });
        });
        steps
    }
}

/// The control sequence [`simulate_traj_1d`] applies: a slow unit sinusoid of period 64
/// steps, u_t = sin(2 pi t / 64) for t = 1..T. Deterministic, so the only randomness in
/// a simulated log is the noise.
pub fn simulated_control(t: usize) -> f64 {
    libm::sin(core::f64::consts::TAU * t as f64 / 64.0)
}

/// Simulates `steps` steps of the scalar system with true noise variances `r` and `q`
/// (the data generator of F4's training test).
///
/// The initial state is known exactly: x_0 = mu0 = 0 and sigma0 = 0. The control is
/// [`simulated_control`]. At each step the process noise is drawn before the
/// measurement noise, both from `rng.normal()`. `r` and `q` must be non-negative; a
/// negative one makes the log hold NaN, which [`TrajLog1d::validate`] rejects.
pub fn simulate_traj_1d(steps: usize, a: f64, b: f64, r: f64, q: f64, rng: &mut Rng) -> TrajLog1d {
    let (sd_r, sd_q) = (libm::sqrt(r), libm::sqrt(q));
    let mut u = Vec::with_capacity(steps);
    let mut z = Vec::with_capacity(steps);
    let mut x = Vec::with_capacity(steps);
    let mut state = 0.0;
    for t in 1..=steps {
        let control = simulated_control(t);
        state = a * state + b * control + sd_r * rng.normal();
        let measurement = state + sd_q * rng.normal();
        u.push(control);
        x.push(state);
        z.push(measurement);
    }
    TrajLog1d {
        a,
        b,
        u,
        z,
        x,
        mu0: 0.0,
        sigma0: 0.0,
    }
}

/// Central-difference gradient of the loss in (log r, log q) with step `h`: the
/// independent check on F5's analytic gradient.
pub fn finite_diff_grad(kf: &DiffKf1d, log: &TrajLog1d, loss: DkfLoss, h: f64) -> (f64, f64) {
    let at = |log_r: f64, log_q: f64| {
        DiffKf1d { log_r, log_q }
            .loss_and_grad_unchecked(log, loss)
            .0
    };
    let d_log_r = (at(kf.log_r + h, kf.log_q) - at(kf.log_r - h, kf.log_q)) / (2.0 * h);
    let d_log_q = (at(kf.log_r, kf.log_q + h) - at(kf.log_r, kf.log_q - h)) / (2.0 * h);
    (d_log_r, d_log_q)
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use alloc::vec;

    /// The worked example: one step, a = 1, b = 0, mu0 = sigma0 = 0, r = q = 1, z_1 = 2.
    /// By hand: S = 2, nu = 2, L = 0.5 (ln 4 pi + 2), and both gradients
    /// 0.5 (1 - 4/2) (1/2) = -1/4.
    #[test]
    fn worked_example_one_step_evidence() {
        let log = TrajLog1d {
            a: 1.0,
            b: 0.0,
            u: vec![0.0],
            z: vec![2.0],
            x: vec![0.0],
            mu0: 0.0,
            sigma0: 0.0,
        };
        let kf = DiffKf1d {
            log_r: 0.0,
            log_q: 0.0,
        };
        let (loss, d_log_r, d_log_q) = kf.loss_and_grad(&log, DkfLoss::Evidence).unwrap();
        let expected = 0.5 * (crate::vmath::log(4.0 * core::f64::consts::PI) + 2.0);
        assert!((loss - expected).abs() < 1e-12, "{loss} vs {expected}");
        assert!((loss - 2.265512).abs() < 1e-6);
        assert!((d_log_r + 0.25).abs() < 1e-12, "{d_log_r}");
        assert!((d_log_q + 0.25).abs() < 1e-12, "{d_log_q}");
        // The posterior of the same step: K = 1/2, mu = 1, sigma^2 = 1/2.
        let step = kf.filter(&log)[0];
        assert!((step.mean - 1.0).abs() < 1e-15 && (step.variance - 0.5).abs() < 1e-15);
        assert!((step.innovation - 2.0).abs() < 1e-15);
        assert!((step.innovation_variance - 2.0).abs() < 1e-15);
        assert!((step.nees - 2.0).abs() < 1e-15); // (0 - 1)^2 / 0.5
        assert!((step.hi95 - (1.0 + 1.959964 * libm::sqrt(0.5))).abs() < 1e-15);
    }

    /// F5 against central differences, both losses, at three thetas.
    #[test]
    fn analytic_gradient_matches_central_differences() {
        let log = simulate_traj_1d(120, 0.96, 0.1, 0.05, 0.4, &mut Rng::seed_from_u64(2025));
        log.validate_for(DkfLoss::StateNll).unwrap();
        for loss in [DkfLoss::Evidence, DkfLoss::StateNll] {
            for (log_r, log_q) in [(-1.5, 0.4), (0.3, -0.8), (-3.0, -3.0)] {
                let kf = DiffKf1d { log_r, log_q };
                let (_, g_r, g_q) = kf.loss_and_grad(&log, loss).unwrap();
                let (fd_r, fd_q) = finite_diff_grad(&kf, &log, loss, 1e-5);
                for (g, fd) in [(g_r, fd_r), (g_q, fd_q)] {
                    let rel = (g - fd).abs() / g.abs().max(fd.abs());
                    assert!(rel <= 1e-5, "{loss:?} at ({log_r}, {log_q}): {g} vs {fd}");
                }
            }
        }
    }

    /// F4's claim: descending the evidence alone, from r five times too large and q
    /// twelve times too small, recovers both noises, never reading `log.x`.
    /// 18M filter steps: about 3 s in a debug build.
    #[test]
    fn evidence_training_recovers_the_noises_without_ground_truth() {
        let mut log = simulate_traj_1d(1500, 1.0, 0.05, 0.08, 0.25, &mut Rng::seed_from_u64(1234));
        log.x.clear(); // prove that the evidence loss needs no ground truth
        let mut kf = DiffKf1d {
            log_r: crate::vmath::log(0.4),
            log_q: crate::vmath::log(0.02),
        };
        let lr = 0.05 / log.z.len() as f64;
        for _ in 0..12_000 {
            kf.sgd_step_unchecked(&log, DkfLoss::Evidence, lr);
        }
        let (r, q) = (crate::vmath::exp(kf.log_r), crate::vmath::exp(kf.log_q));
        assert!(crate::vmath::log(r / 0.08).abs() < 0.2, "r = {r}, q = {q}");
        assert!(crate::vmath::log(q / 0.25).abs() < 0.1, "r = {r}, q = {q}");
    }

    #[test]
    fn nees_of_the_true_noises_averages_about_one() {
        // With the generating r and q the filter is consistent: the mean NEES over a
        // long run is close to 1 and about 95% of true states sit inside the band.
        let log = simulate_traj_1d(4000, 0.96, 0.1, 0.05, 0.4, &mut Rng::seed_from_u64(8));
        let kf = DiffKf1d {
            log_r: crate::vmath::log(0.05),
            log_q: crate::vmath::log(0.4),
        };
        let steps = kf.filter(&log);
        let mean_nees = steps.iter().map(|s| s.nees).sum::<f64>() / steps.len() as f64;
        assert!((mean_nees - 1.0).abs() < 0.08, "mean NEES {mean_nees}");
        let inside = steps
            .iter()
            .zip(&log.x)
            .filter(|(s, &x)| s.lo95 <= x && x <= s.hi95)
            .count();
        let coverage = inside as f64 / steps.len() as f64;
        assert!((coverage - 0.95).abs() < 0.015, "coverage {coverage}");
    }

    #[test]
    fn bad_logs_are_rejected_not_panicked_on() {
        let good = simulate_traj_1d(5, 1.0, 0.1, 0.1, 0.1, &mut Rng::seed_from_u64(3));
        assert!(good.validate().is_ok());
        let kf = DiffKf1d {
            log_r: 0.0,
            log_q: 0.0,
        };
        let mut empty = good.clone();
        empty.z.clear();
        assert_eq!(empty.validate(), Err(Error::Empty { what: "z" }));
        let mut short_x = good.clone();
        short_x.x.pop();
        assert!(short_x.validate().is_err());
        let mut no_truth = good.clone();
        no_truth.x.clear();
        assert!(no_truth.validate_for(DkfLoss::Evidence).is_ok());
        assert!(no_truth.validate_for(DkfLoss::StateNll).is_err());
        assert!(kf.loss_and_grad(&no_truth, DkfLoss::StateNll).is_err());
        // Unchecked use yields NaN, not a panic.
        assert!(kf
            .loss_and_grad_unchecked(&no_truth, DkfLoss::StateNll)
            .0
            .is_nan());
        // A checked step refuses the log and leaves theta alone; so does one whose rate
        // sends theta to infinity.
        let mut stepped = kf;
        assert!(stepped.sgd_step(&no_truth, DkfLoss::StateNll, 0.1).is_err());
        assert!(stepped
            .sgd_step(&good, DkfLoss::Evidence, f64::INFINITY)
            .is_err());
        assert_eq!(stepped, kf);
        assert!(stepped.sgd_step(&good, DkfLoss::Evidence, 1e-3).is_ok());
        assert_ne!(stepped, kf);
        let mut negative = good.clone();
        negative.sigma0 = -1.0;
        assert!(negative.validate().is_err());
        let mut nan = good.clone();
        nan.z[2] = f64::NAN;
        assert_eq!(nan.validate(), Err(Error::NonFinite { what: "z" }));
        assert_eq!(
            DiffKf1d::new(f64::NAN, 0.0),
            Err(Error::NonFinite { what: "log_r" })
        );
        let mut trained = kf;
        assert!(trained.train(&good, DkfLoss::Evidence, -1.0, 3).is_err());
        assert_eq!(trained, kf);
    }
}
