//! Exercise 7's filter: a 1-D hallway particle filter with soft resampling (F6), whose
//! sensor width is trained end to end through three steps on the state NLL of the filter's
//! estimate, the gradient carried forward through every weight (forward mode, as F5 does
//! for the Kalman filter) and cut only where the resampler cuts it.
//!
//! The robot starts near the hallway's origin (`x_0 ~ N(0, 1)`), moves one metre a step
//! with Gaussian slip, and a position sensor reads `z_t = x_t + N(0, SENSOR_SD^2)`. The
//! filter knows the motion model and the prior; it learns `theta = ln sigma`, the width it
//! claims for the sensor. The loss is the negative log density of the true final position
//! under the particle estimate `N(mu, var)` (weighted mean and variance).

use alloc::vec::Vec;

use inloop_core::{soft_resample, Particle, Rng};

/// The sensor's true standard deviation (m).
pub const SENSOR_SD: f64 = 0.3;
/// The motion's slip per step (m).
pub const MOTION_SD: f64 = 0.1;
/// The prior's standard deviation (m).
pub const PRIOR_SD: f64 = 1.0;
/// Steps per trajectory: the chapter's "three steps".
pub const STEPS: usize = 3;
/// Particles.
pub const PARTICLES: usize = 100;

/// One simulated trajectory with every random number the filter will use, so that the loss
/// is a deterministic function of `theta` (common random numbers).
#[derive(Debug, Clone)]
pub struct Episode {
    /// The true positions x_1..x_T.
    truth: Vec<f64>,
    /// The readings z_1..z_T.
    readings: Vec<f64>,
    /// The particles' initial positions.
    start: Vec<f64>,
    /// The particles' slips, step by step.
    slips: Vec<Vec<f64>>,
    /// The resampler's seed at each step.
    combs: Vec<u64>,
}

impl Episode {
    /// A trajectory and its filter's random numbers, drawn from `rng`.
    pub fn draw(rng: &mut Rng) -> Episode {
        let mut x = rng.gaussian(0.0, PRIOR_SD);
        let (mut truth, mut readings) = (Vec::new(), Vec::new());
        for _ in 0..STEPS {
            x += 1.0 + rng.gaussian(0.0, MOTION_SD);
            truth.push(x);
            readings.push(x + rng.gaussian(0.0, SENSOR_SD));
        }
        let start = (0..PARTICLES)
            .map(|_| rng.gaussian(0.0, PRIOR_SD))
            .collect();
        let slips = (0..STEPS)
            .map(|_| {
                (0..PARTICLES)
                    .map(|_| rng.gaussian(0.0, MOTION_SD))
                    .collect()
            })
            .collect();
        let combs = (0..STEPS).map(|_| rng.next_u64()).collect();
        Episode {
            truth,
            readings,
            start,
            slips,
            combs,
        }
    }

    /// The filter's final state NLL at `theta = ln sigma` and its derivative in `theta`,
    /// soft-resampling with `lambda` after every weighting but the last.
    pub fn loss_and_grad(&self, theta: f64, lambda: f64) -> (f64, f64) {
        self.loss_and_partial(theta, lambda, STEPS)
    }

    /// The part of the derivative that reaches `theta` through the resamplers: the
    /// derivative carried by the earlier steps' likelihoods only (the last step's own term
    /// left out). F6 says a resample passes a share `1 - lambda` of it.
    pub fn gradient_through_resampling(&self, theta: f64, lambda: f64) -> f64 {
        self.loss_and_partial(theta, lambda, STEPS - 1).1
    }

    /// The loss and the derivative carried by the likelihoods of the first `differentiated`
    /// steps.
    fn loss_and_partial(&self, theta: f64, lambda: f64, differentiated: usize) -> (f64, f64) {
        let inv_var = inloop_core::vmath::exp(-2.0 * theta);
        // Each particle: position, log-weight and its derivative in theta.
        let mut cloud: Vec<(f64, f64, f64)> = self.start.iter().map(|&x| (x, 0.0, 0.0)).collect();
        for t in 0..STEPS {
            for ((x, lw, dlw), slip) in cloud.iter_mut().zip(&self.slips[t]) {
                *x += 1.0 + slip;
                // ln N(z; x, sigma^2) = -theta - (z - x)^2 / (2 sigma^2) + const.
                let r2 = (self.readings[t] - *x) * (self.readings[t] - *x);
                *lw += -theta - 0.5 * r2 * inv_var;
                if t < differentiated {
                    *dlw += -1.0 + r2 * inv_var;
                }
            }
            let normalized = normalize(&cloud);
            if t + 1 == STEPS {
                return state_nll(&normalized, self.truth[t]);
            }
            cloud = resample(&normalized, lambda, self.combs[t]);
        }
        (f64::NAN, f64::NAN)
    }
}

/// The cloud with normalized weights `w` and `d ln w / d theta` (position, w, d ln w).
fn normalize(cloud: &[(f64, f64, f64)]) -> Vec<(f64, f64, f64)> {
    let max = cloud.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    let total: f64 = cloud
        .iter()
        .map(|p| inloop_core::vmath::exp(p.1 - max))
        .sum();
    let w: Vec<f64> = cloud
        .iter()
        .map(|p| inloop_core::vmath::exp(p.1 - max) / total)
        .collect();
    // d ln(w_i / sum w) = d ln w_i - sum_j w_j d ln w_j.
    let mean_d: f64 = cloud.iter().zip(&w).map(|(p, wi)| wi * p.2).sum();
    cloud
        .iter()
        .zip(w)
        .map(|(p, wi)| (p.0, wi, p.2 - mean_d))
        .collect()
}

/// F6: soft resampling with core's `soft_resample`; a survivor's log-weight is
/// `ln(w / q)`, whose derivative is `d ln w (1 - lambda w / q)` (F6, Step 4).
fn resample(cloud: &[(f64, f64, f64)], lambda: f64, seed: u64) -> Vec<(f64, f64, f64)> {
    let mut particles: Vec<Particle<(f64, f64)>> = cloud
        .iter()
        .map(|&(x, w, dlw)| Particle {
            state: (x, dlw),
            weight: w,
        })
        .collect();
    if soft_resample(&mut particles, lambda, &mut Rng::seed_from_u64(seed)).is_err() {
        return cloud.iter().map(|&(x, _, _)| (x, 0.0, 0.0)).collect();
    }
    particles
        .iter()
        .map(|p| {
            let (x, dlw) = p.state;
            (
                x,
                inloop_core::vmath::log(p.weight),
                dlw * (1.0 - lambda * p.weight),
            )
        })
        .collect()
}

/// The negative log density of `truth` under `N(mu, var)` of the weighted cloud, and its
/// derivative through the weights.
fn state_nll(cloud: &[(f64, f64, f64)], truth: f64) -> (f64, f64) {
    let mu: f64 = cloud.iter().map(|p| p.1 * p.0).sum();
    let var: f64 = cloud
        .iter()
        .map(|p| p.1 * (p.0 - mu) * (p.0 - mu))
        .sum::<f64>()
        .max(1e-12);
    // d mu = sum w d ln w (x - mu); d var = sum w d ln w ((x - mu)^2 - var).
    let d_mu: f64 = cloud.iter().map(|p| p.1 * p.2 * (p.0 - mu)).sum();
    let d_var: f64 = cloud
        .iter()
        .map(|p| p.1 * p.2 * ((p.0 - mu) * (p.0 - mu) - var))
        .sum();
    let e = truth - mu;
    let loss = 0.5 * (inloop_core::vmath::log(core::f64::consts::TAU * var) + e * e / var);
    let d_loss = 0.5 * d_var / var - e * d_mu / var - 0.5 * e * e * d_var / (var * var);
    (loss, d_loss)
}

/// Each episode's gradient is clipped to this magnitude before averaging: without
/// resampling (`lambda = 0`) the weights degenerate and a rare episode's gradient reaches
/// 1e5, which sent an unclipped run to the edge of the search (the first run of this
/// companion; the clip was added then, and the companion prints the unclipped median too).
pub const GRADIENT_CLIP: f64 = 10.0;

/// One training run: `iterations` steps of gradient descent on `theta` from `ln 1.0`, each on
/// the mean clipped gradient over `batch` fresh episodes from `rng`; returns the learned
/// width.
pub fn train_width(lambda: f64, iterations: usize, batch: usize, lr: f64, rng: &mut Rng) -> f64 {
    let mut theta = 0.0;
    for _ in 0..iterations {
        let mut grad = 0.0;
        for _ in 0..batch {
            let g = Episode::draw(rng).loss_and_grad(theta, lambda).1;
            if g.is_finite() {
                grad += g.clamp(-GRADIENT_CLIP, GRADIENT_CLIP);
            }
        }
        let step = lr * grad / batch as f64;
        if step.is_finite() {
            theta = (theta - step).clamp(-6.0, 3.0);
        }
    }
    inloop_core::vmath::exp(theta)
}

/// The median magnitudes, over `episodes` episodes at `theta = ln SENSOR_SD`, of the whole
/// gradient and of the part that crossed a resampler: how much learning signal `lambda`
/// lets through.
pub fn gradient_magnitudes(lambda: f64, episodes: usize, rng: &mut Rng) -> (f64, f64) {
    let theta = inloop_core::vmath::log(SENSOR_SD);
    let (mut whole, mut crossed) = (Vec::new(), Vec::new());
    for _ in 0..episodes {
        let e = Episode::draw(rng);
        whole.push(e.loss_and_grad(theta, lambda).1.abs());
        crossed.push(e.gradient_through_resampling(theta, lambda).abs());
    }
    (
        crate::clinic::median(&mut whole),
        crate::clinic::median(&mut crossed),
    )
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn forward_gradient_matches_central_differences() {
        // At lambda = 0 every particle survives once, so the loss is smooth in theta and
        // central differences see the same function; at other lambdas the comb's picks
        // are piecewise constant, and a small step rarely crosses a switch.
        let mut rng = Rng::seed_from_u64(70);
        let mut agree = 0;
        let trials = 60;
        for k in 0..trials {
            let episode = Episode::draw(&mut rng);
            let lambda = [0.0, 0.5, 1.0][k % 3];
            let theta = inloop_core::vmath::log(0.2 + 0.01 * k as f64);
            let (_, g) = episode.loss_and_grad(theta, lambda);
            let h = 1e-6;
            let fd = (episode.loss_and_grad(theta + h, lambda).0
                - episode.loss_and_grad(theta - h, lambda).0)
                / (2.0 * h);
            if (g - fd).abs() <= 1e-5 * (1.0 + g.abs()) {
                agree += 1;
            } else {
                assert!(lambda > 0.0, "lambda = 0 is smooth: {g} vs {fd}");
            }
        }
        assert!(agree >= trials - 3, "{agree} of {trials}");
    }
}
