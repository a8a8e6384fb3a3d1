//! Monte Carlo localization in the Apartment, tempered: the engine of the Tempering Lab
//! (F3; Exercises 3 and 4).
//!
//! The pieces are Thrun's, unchanged: the odometry motion model
//! ([`sample_motion_model_odometry`]), likelihood-field weights from a 16-beam scan, the
//! low-variance resampler, and augmented MCL's random-particle injection at the rate
//! `max(0, 1 - w_fast / w_slow)` ([`RecoveryMonitor`]). The one addition is the exponent
//! `kappa`: each particle is weighted by `p(z | x, m)^kappa`, computed in log space as
//! `kappa * log p` and normalized by subtracting the maximum, so no scan can underflow.
//!
//! [`TemperingLab`] wraps it all into a deterministic simulation: the robot drives the
//! Apartment's [`PATROL_LOOP`], a LiDAR with realistic noise ([`BeamModel`]) produces the
//! scans, odometry is noisy, and the robot is kidnapped at fixed intervals without the
//! filter being told. Every step reports the estimate error, the observed ESS/M, the
//! predicted `exp(-kappa^2 s^2)` and the spread `s` of the log-likelihoods; the summary
//! reports how often the filter recovered from a kidnap and how well it tracked between.
//!
//! **Recovery criterion.** After a kidnap at step `k`, the cycle counts as recovered if
//! the estimate's position error stays below `recovery_radius` (0.5 m) for
//! `recovery_hold` (5) consecutive steps, all within `recovery_window` (75) steps of `k`;
//! otherwise it counts as lost when the window closes. **Tracking error** is the estimate
//! error averaged over the steps in [`LabPhase::Tracking`]: before the first kidnap, and
//! from a confirmed recovery (or a late re-acquisition) up to the next kidnap. Recovery
//! windows and lost stretches are excluded; a spontaneous loss of track while tracking is
//! not, and [`LabSummary::tracking_lost_fraction`] reports how much of it there was.

use alloc::vec::Vec;

use crate::beam::BeamModel;
use crate::error::{check_range, Error, Result};
use crate::particles::{low_variance_resample, Particle};
use crate::rng::Rng;
use crate::tempering::{ess_from_weights, log_likelihood_spread, predicted_ess_fraction};
use crate::world::{
    apartment, beam_angles, beam_directions, expected_ranges, wrap_angle, FreeSpace,
    LikelihoodField, LikelihoodFieldTable, OccGrid, Se2, MAX_RANGE, PATROL_LOOP,
};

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
    fn draw(&self, delta: &OdometryDelta, rng: &mut Rng) -> (f64, f64, f64) {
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
    crate::error::check_all_finite("log-likelihoods", log_lik)?;
    let max = log_lik.iter().fold(f64::NEG_INFINITY, |m, &l| m.max(l));
    let mut w: Vec<f64> = log_lik
        .iter()
        .map(|&l| libm::exp(kappa * (l - max)))
        .collect();
    // The maximum contributes exp(0) = 1, so the sum is at least 1.
    let total: f64 = w.iter().sum();
    for wi in w.iter_mut() {
        *wi /= total;
    }
    Ok(w)
}

fn check_kappa(kappa: f64) -> Result<f64> {
    check_range("kappa", kappa, 1e-3, 100.0)
}

/// `log((1/n) sum exp(v_i))` by max-subtraction (no overflow or underflow). Empty input
/// gives negative infinity.
pub fn log_mean_exp(values: &[f64]) -> f64 {
    let max = values.iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v));
    if !max.is_finite() {
        return max;
    }
    let sum: f64 = values.iter().map(|&v| libm::exp(v - max)).sum();
    max + libm::log(sum / values.len() as f64)
}

/// `log(e^a + e^b)`, stable.
fn log_add_exp(a: f64, b: f64) -> f64 {
    let (hi, lo) = if a >= b { (a, b) } else { (b, a) };
    if lo == f64::NEG_INFINITY {
        return hi;
    }
    hi + libm::log1p(libm::exp(lo - hi))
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
                    log_add_exp(libm::log1p(-alpha) + old, libm::log(alpha) + log_w_avg)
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
        (1.0 - libm::exp(self.log_w_fast - self.log_w_slow)).max(0.0)
    }

    /// `(log w_slow, log w_fast)`.
    pub fn log_averages(&self) -> (f64, f64) {
        (self.log_w_slow, self.log_w_fast)
    }
}

/// Median of finite values (mean of the two middle ones for an even count); 0 if empty.
fn median(values: &[f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(|a, b| a.total_cmp(b));
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    }
}

/// Weighted mean pose: arithmetic mean of positions, circular mean of headings.
fn weighted_mean_pose(particles: &[Particle<Se2>], weights: &[f64]) -> Se2 {
    let (mut x, mut y, mut c, mut s) = (0.0, 0.0, 0.0, 0.0);
    for (p, &w) in particles.iter().zip(weights) {
        x += w * p.state.x;
        y += w * p.state.y;
        c += w * libm::cos(p.state.theta);
        s += w * libm::sin(p.state.theta);
    }
    Se2::new(x, y, libm::atan2(s, c))
}

// ---------------------------------------------------------------------------------------
// The patrol route
// ---------------------------------------------------------------------------------------

/// A closed polyline walked at constant speed: pose at arc length `s`.
#[derive(Debug, Clone, PartialEq)]
struct Route {
    points: Vec<(f64, f64)>,
    /// `cumulative[k]`: arc length at the start of leg k; last entry is the loop length.
    cumulative: Vec<f64>,
}

impl Route {
    fn new(points: &[(f64, f64)]) -> Route {
        let mut cumulative = Vec::with_capacity(points.len() + 1);
        let mut s = 0.0;
        cumulative.push(0.0);
        for k in 0..points.len() {
            let (a, b) = (points[k], points[(k + 1) % points.len()]);
            s += libm::hypot(b.0 - a.0, b.1 - a.1);
            cumulative.push(s);
        }
        Route {
            points: points.to_vec(),
            cumulative,
        }
    }

    fn length(&self) -> f64 {
        self.cumulative[self.cumulative.len() - 1]
    }

    /// Position on the loop at arc length `s` (wrapped), heading along the leg.
    fn pose_at(&self, s: f64) -> Se2 {
        let length = self.length();
        let s = s - length * libm::floor(s / length);
        let n = self.points.len();
        let mut k = 0;
        while k + 1 < n && self.cumulative[k + 1] <= s {
            k += 1;
        }
        let (a, b) = (self.points[k], self.points[(k + 1) % n]);
        let leg = self.cumulative[k + 1] - self.cumulative[k];
        let t = if leg > 0.0 {
            (s - self.cumulative[k]) / leg
        } else {
            0.0
        };
        Se2::new(
            a.0 + t * (b.0 - a.0),
            a.1 + t * (b.1 - a.1),
            libm::atan2(b.1 - a.1, b.0 - a.0),
        )
    }
}

// ---------------------------------------------------------------------------------------
// The Tempering Lab
// ---------------------------------------------------------------------------------------

/// Everything that defines a Tempering Lab run. [`Default`] gives the book's setup; the
/// constants were fixed before any run was looked at.
#[derive(Debug, Clone, PartialEq)]
pub struct TemperingLabConfig {
    /// Particles M (default 1000).
    pub n_particles: usize,
    /// Tempering exponent kappa: weights are `p^kappa` (default 1; the slider spans 0.1-5).
    pub kappa: f64,
    /// Beams per scan, spread over 360 degrees (default 16).
    pub n_beams: usize,
    /// LiDAR maximum range, metres (default 8).
    pub max_range: f64,
    /// Steps between kidnaps (default 150). The first kidnap happens at this step.
    pub kidnap_every: usize,
    /// Steps after a kidnap within which recovery must be confirmed (default 75).
    pub recovery_window: usize,
    /// Estimate error below which the filter counts as localized, metres (default 0.5).
    pub recovery_radius: f64,
    /// Consecutive localized steps that confirm a recovery (default 5).
    pub recovery_hold: usize,
    /// Odometry noise, used both to corrupt the true odometry and by the filter's
    /// motion model, so the motion model is correctly specified and the lab isolates
    /// the sensor side (default alpha1..4 = 0.01, 0.01, 0.01, 0.001).
    pub alphas: MotionNoise,
    /// Augmented MCL's slow average rate (default 0.001).
    pub alpha_slow: f64,
    /// Augmented MCL's fast average rate (default 0.1).
    pub alpha_fast: f64,
    /// Distance driven along the patrol loop per step, metres (default 0.25).
    pub speed: f64,
    /// The true LiDAR that generates the scans (default: sigma_hit 0.11 m and
    /// z_short 0.08 as the clinic's true sensor, z_max 0.04, z_rand 0.08, lambda_short 1).
    pub sensor: BeamModel,
    /// The filter's likelihood field (default z_hit 0.9, z_rand 0.1, sigma_hit 0.15 m).
    pub field: LikelihoodField,
    /// Clearance of injected particles and of the free space they are drawn from,
    /// metres (default 0.15).
    pub clearance: f64,
    /// Standard deviations of the initial cloud around the true start pose:
    /// position metres, heading radians (default 0.2 m, 0.1 rad).
    pub initial_spread: (f64, f64),
    /// A kidnap moves the robot at least this far along the map, metres (default 2).
    pub kidnap_min_jump: f64,
}

impl Default for TemperingLabConfig {
    fn default() -> TemperingLabConfig {
        TemperingLabConfig {
            n_particles: 1000,
            kappa: 1.0,
            n_beams: 16,
            max_range: MAX_RANGE,
            kidnap_every: 150,
            recovery_window: 75,
            recovery_radius: 0.5,
            recovery_hold: 5,
            alphas: MotionNoise {
                alpha1: 0.01,
                alpha2: 0.01,
                alpha3: 0.01,
                alpha4: 0.001,
            },
            alpha_slow: 0.001,
            alpha_fast: 0.1,
            speed: 0.25,
            sensor: BeamModel {
                z_hit: 0.80,
                z_short: 0.08,
                z_max: 0.04,
                z_rand: 0.08,
                sigma_hit: 0.11,
                lambda_short: 1.0,
                max_range: MAX_RANGE,
            },
            field: LikelihoodField {
                z_hit: 0.9,
                z_rand: 0.1,
                sigma_hit: 0.15,
                max_range: MAX_RANGE,
            },
            clearance: 0.15,
            initial_spread: (0.2, 0.1),
            kidnap_min_jump: 2.0,
        }
    }
}

impl TemperingLabConfig {
    /// Checks every field: counts positive and bounded (`n_particles` 2..=100 000,
    /// `n_beams` 1..=1024), `recovery_window + recovery_hold <= kidnap_every`, rates and
    /// lengths in range, both sensor models valid, and their maximum ranges equal to
    /// `max_range`.
    pub fn validate(&self) -> Result<()> {
        let count = |what: &'static str, v: usize, min: usize, max: usize| -> Result<()> {
            if v < min || v > max {
                Err(Error::OutOfRange {
                    what,
                    value: v as f64,
                    min: min as f64,
                    max: max as f64,
                })
            } else {
                Ok(())
            }
        };
        count("n_particles", self.n_particles, 2, 100_000)?;
        count("n_beams", self.n_beams, 1, 1024)?;
        count("kidnap_every", self.kidnap_every, 2, 1_000_000)?;
        count("recovery_hold", self.recovery_hold, 1, 1_000_000)?;
        count(
            "recovery_window",
            self.recovery_window,
            self.recovery_hold,
            self.kidnap_every.saturating_sub(self.recovery_hold),
        )?;
        check_kappa(self.kappa)?;
        check_range("max_range", self.max_range, 0.1, 100.0)?;
        check_range("recovery_radius", self.recovery_radius, 1e-3, 100.0)?;
        self.alphas.validate()?;
        RecoveryMonitor::new(self.alpha_slow, self.alpha_fast)?;
        check_range("speed", self.speed, 0.0, 5.0)?;
        check_range("clearance", self.clearance, 0.0, 1.0)?;
        check_range("initial position spread", self.initial_spread.0, 0.0, 10.0)?;
        check_range("initial heading spread", self.initial_spread.1, 0.0, 10.0)?;
        check_range("kidnap_min_jump", self.kidnap_min_jump, 0.0, 10.0)?;
        let s = &self.sensor;
        BeamModel::new(
            s.z_hit,
            s.z_short,
            s.z_max,
            s.z_rand,
            s.sigma_hit,
            s.lambda_short,
            s.max_range,
        )?;
        let f = &self.field;
        LikelihoodField::new(f.z_hit, f.z_rand, f.sigma_hit, f.max_range)?;
        for (what, r) in [
            ("sensor max_range", s.max_range),
            ("field max_range", f.max_range),
        ] {
            if r != self.max_range {
                return Err(Error::Invalid {
                    what,
                    why: alloc::format!(
                        "must equal the lab's max_range {} (got {r})",
                        self.max_range
                    ),
                });
            }
        }
        Ok(())
    }
}

/// Where the lab's recovery bookkeeping stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LabPhase {
    /// Localized (or never kidnapped yet): steps count towards the tracking error.
    Tracking,
    /// Kidnapped at step `since`; `recovery_window` steps to get `recovery_hold`
    /// consecutive steps within `recovery_radius`.
    Recovering {
        /// Step of the kidnap.
        since: usize,
        /// Consecutive localized steps so far.
        held: usize,
    },
    /// The window passed without recovery. Returns to `Tracking` after `recovery_hold`
    /// consecutive localized steps (a late re-acquisition, not counted as a recovery).
    Lost {
        /// Consecutive localized steps so far.
        held: usize,
    },
}

/// What one step of the lab reports (the widget's tiles).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// Step number, from 1.
    pub step: usize,
    /// The true pose after this step.
    pub truth: Se2,
    /// The filter's estimate: weighted mean of the tempered weights, before resampling.
    pub estimate: Se2,
    /// Position error of the estimate, metres.
    pub error: f64,
    /// Observed ESS / M of the tempered weights.
    pub ess_fraction: f64,
    /// F3's prediction `exp(-kappa^2 s^2)`.
    pub predicted_ess_fraction: f64,
    /// Spread `s`: sample standard deviation of the untempered per-particle log-likelihoods.
    pub spread: f64,
    /// Beams of the scan below max range (the ones the likelihood field scores).
    pub beams_used: usize,
    /// Augmented MCL's injection probability `max(0, 1 - w_fast / w_slow)` this step.
    pub injection_probability: f64,
    /// Random particles injected this step.
    pub injected: usize,
    /// Whether the robot was kidnapped at the start of this step.
    pub kidnapped: bool,
    /// The recovery bookkeeping after this step.
    pub phase: LabPhase,
}

/// What a run has shown so far (the widget's summary tiles and Exercise 4's table).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LabSummary {
    /// Steps run.
    pub steps: usize,
    /// Kidnaps so far.
    pub kidnaps: usize,
    /// Kidnap cycles whose outcome is known (recovered, or window expired).
    pub cycles_decided: usize,
    /// Cycles in which the filter recovered within the window.
    pub recoveries: usize,
    /// `100 * recoveries / cycles_decided`, or 0 before any cycle is decided.
    pub recovery_percent: f64,
    /// Mean steps from kidnap to confirmed recovery (first step of the hold), over
    /// recovered cycles; 0 if none.
    pub mean_recovery_steps: f64,
    /// Mean estimate error over `Tracking` steps, metres; 0 if none.
    pub tracking_error: f64,
    /// Median estimate error over `Tracking` steps, metres; 0 if none. Robust to the
    /// occasional spontaneous loss of track that dominates the mean.
    pub tracking_median_error: f64,
    /// Fraction of `Tracking` steps whose error is at least `recovery_radius`: time the
    /// filter was lost although no kidnap was pending (a spontaneous loss of track, or a
    /// recovery that did not last).
    pub tracking_lost_fraction: f64,
    /// Number of `Tracking` steps.
    pub tracking_steps: usize,
    /// Mean observed ESS / M over all steps.
    pub mean_ess_fraction: f64,
    /// Mean predicted `exp(-kappa^2 s^2)` over all steps.
    pub mean_predicted_ess_fraction: f64,
    /// Mean spread `s` over all steps.
    pub mean_spread: f64,
    /// Mean observed ESS / M over `Tracking` steps.
    pub tracking_ess_fraction: f64,
    /// Mean predicted ESS / M over `Tracking` steps.
    pub tracking_predicted_ess_fraction: f64,
    /// Mean spread over `Tracking` steps.
    pub tracking_spread: f64,
    /// Random particles injected in total.
    pub injected_total: usize,
}

/// Running sums behind [`LabSummary`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Tally {
    steps: usize,
    kidnaps: usize,
    decided: usize,
    recoveries: usize,
    recovery_steps: usize,
    tracking_steps: usize,
    tracking_error: f64,
    tracking_lost: usize,
    ess: f64,
    predicted: f64,
    spread: f64,
    tracking_ess: f64,
    tracking_predicted: f64,
    tracking_spread: f64,
    injected: usize,
}

/// The Tempering Lab: MCL with tempered weights on a kidnapped robot in the Apartment.
/// `new(config, seed)` and every call after it are deterministic.
#[derive(Debug, Clone)]
pub struct TemperingLab {
    config: TemperingLabConfig,
    seed: u64,
    grid: OccGrid,
    table: LikelihoodFieldTable,
    free: FreeSpace,
    angles: Vec<f64>,
    dirs: Vec<(f64, f64)>,
    route: Route,
    // State below is rebuilt by `reset`.
    world_rng: Rng,
    filter_rng: Rng,
    arc: f64,
    truth: Se2,
    particles: Vec<Particle<Se2>>,
    monitor: RecoveryMonitor,
    phase: LabPhase,
    step: usize,
    tally: Tally,
    /// Errors of the `Tracking` steps, in order (for the median).
    tracking_errors: Vec<f64>,
    log_lik: Vec<f64>,
}

impl TemperingLab {
    /// Builds the lab (map, distance field, likelihood table, free space) and places the
    /// robot at the start of the patrol loop with a Gaussian cloud around it.
    pub fn new(config: TemperingLabConfig, seed: u64) -> Result<TemperingLab> {
        config.validate()?;
        let grid = apartment();
        let table = LikelihoodFieldTable::new(config.field, &grid)?;
        let free = FreeSpace::with_field(&grid, table.field(), config.clearance)?;
        let angles = beam_angles(config.n_beams);
        let dirs = beam_directions(&angles);
        let route = Route::new(PATROL_LOOP);
        let monitor = RecoveryMonitor::new(config.alpha_slow, config.alpha_fast)?;
        let mut lab = TemperingLab {
            config,
            seed,
            grid,
            table,
            free,
            angles,
            dirs,
            route,
            world_rng: Rng::seed_from_u64(seed),
            filter_rng: Rng::seed_from_u64(seed),
            arc: 0.0,
            truth: Se2::default(),
            particles: Vec::new(),
            monitor,
            phase: LabPhase::Tracking,
            step: 0,
            tally: Tally::default(),
            tracking_errors: Vec::new(),
            log_lik: Vec::new(),
        };
        lab.reset();
        Ok(lab)
    }

    /// Back to step 0 with the original seed, keeping the current configuration
    /// (including a kappa changed by [`TemperingLab::set_kappa`]).
    pub fn reset(&mut self) {
        let mut root = Rng::seed_from_u64(self.seed);
        // Separate streams: the world (truth, odometry, scans, kidnaps) does not depend on
        // the filter's draws, so every kappa sees the same robot, scans and kidnaps.
        self.world_rng = root.fork();
        self.filter_rng = root.fork();
        self.arc = 0.0;
        self.truth = self.route.pose_at(0.0);
        let (sd_xy, sd_theta) = self.config.initial_spread;
        let m = self.config.n_particles;
        let rng = &mut self.filter_rng;
        let truth = self.truth;
        self.particles = (0..m)
            .map(|_| Particle {
                state: Se2::new(
                    truth.x + rng.gaussian(0.0, sd_xy),
                    truth.y + rng.gaussian(0.0, sd_xy),
                    wrap_angle(truth.theta + rng.gaussian(0.0, sd_theta)),
                ),
                weight: 1.0 / m as f64,
            })
            .collect();
        // Always valid: the config was validated at construction.
        if let Ok(monitor) = RecoveryMonitor::new(self.config.alpha_slow, self.config.alpha_fast) {
            self.monitor = monitor;
        }
        self.phase = LabPhase::Tracking;
        self.step = 0;
        self.tally = Tally::default();
        self.tracking_errors.clear();
        self.log_lik = Vec::with_capacity(m);
    }

    /// A slider move: the new exponent applies from the next step on. Errors outside
    /// `[0.001, 100]`.
    pub fn set_kappa(&mut self, kappa: f64) -> Result<()> {
        self.config.kappa = check_kappa(kappa)?;
        Ok(())
    }

    /// The configuration in force.
    pub fn config(&self) -> &TemperingLabConfig {
        &self.config
    }

    /// The particles after the last step's resampling and injection (equal weights).
    pub fn particles(&self) -> &[Particle<Se2>] {
        &self.particles
    }

    /// The true pose.
    pub fn truth(&self) -> Se2 {
        self.truth
    }

    /// The Apartment's occupancy grid, for drawing.
    pub fn grid(&self) -> &OccGrid {
        &self.grid
    }

    /// The robot-frame beam angles of the scan.
    pub fn beam_angles(&self) -> &[f64] {
        &self.angles
    }

    /// Steps run since construction or the last reset.
    pub fn steps(&self) -> usize {
        self.step
    }

    /// Moves the truth one step along the loop (kidnapping it first when due) and returns
    /// the noisy odometry the filter receives, and whether a kidnap happened.
    fn advance_world(&mut self) -> (OdometryDelta, bool) {
        let kidnapped = self.step % self.config.kidnap_every == 0;
        if kidnapped {
            let length = self.route.length();
            let mut arc = self.arc;
            for _ in 0..64 {
                arc = self.world_rng.uniform(0.0, length);
                if self.route.pose_at(arc).distance(&self.truth) >= self.config.kidnap_min_jump {
                    break;
                }
            }
            self.arc = arc;
            self.truth = self.route.pose_at(arc);
        }
        self.arc += self.config.speed;
        let next = self.route.pose_at(self.arc);
        let true_delta = OdometryDelta::between(&self.truth, &next);
        self.truth = next;
        // The odometer's reading: the true motion plus noise of the model's form.
        let (e_rot1, e_trans, e_rot2) = self.config.alphas.draw(&true_delta, &mut self.world_rng);
        let odometry = OdometryDelta {
            rot1: true_delta.rot1 + e_rot1,
            trans: (true_delta.trans + e_trans).max(0.0),
            rot2: true_delta.rot2 + e_rot2,
        };
        (odometry, kidnapped)
    }

    /// One full MCL step: kidnap if due, move, predict, scan, weight by `p^kappa`,
    /// estimate, update `w_slow`/`w_fast`, resample (low variance), inject.
    pub fn step(&mut self) -> StepReport {
        self.step += 1;
        let (odometry, kidnapped) = self.advance_world();

        // Prediction.
        for p in self.particles.iter_mut() {
            p.state = sample_motion_model_odometry(
                &p.state,
                &odometry,
                &self.config.alphas,
                &mut self.filter_rng,
            );
        }

        // The true LiDAR scan.
        let z_star = expected_ranges(&self.grid, &self.truth, &self.angles, self.config.max_range);
        let scan: Vec<f64> = z_star
            .iter()
            .map(|&zs| self.config.sensor.sample(zs, &mut self.world_rng))
            .collect();

        // Untempered log-likelihoods from the likelihood-field table.
        self.log_lik.clear();
        let mut beams_used = 0;
        for p in &self.particles {
            let (ll, used) = self.table.score_scan(&p.state, &self.dirs, &scan);
            self.log_lik.push(ll);
            beams_used = used;
        }
        let kappa = self.config.kappa;
        // Log-likelihoods are floored sums of finite terms, so these cannot fail; fall
        // back to neutral values rather than panic.
        let spread = log_likelihood_spread(&self.log_lik).unwrap_or(0.0);
        let predicted = predicted_ess_fraction(kappa, spread);
        let m = self.particles.len();
        let weights = tempered_weights(&self.log_lik, kappa)
            .unwrap_or_else(|_| alloc::vec![1.0 / m as f64; m]);
        // F3's ESS of the tempered cloud, from the weights just computed (no second pass
        // of exponentials over the log-weights).
        let ess_fraction = ess_from_weights(&weights).map_or(1.0, |ess| ess / m as f64);
        let estimate = weighted_mean_pose(&self.particles, &weights);
        let error = estimate.distance(&self.truth);

        // Augmented MCL: the average per-beam (geometric-mean) likelihood of the cloud,
        // untempered, so that moving the kappa slider does not itself fire the detector
        // and the number of usable beams in a scan does not move it either.
        let injection_probability = if beams_used > 0 {
            let per_beam: Vec<f64> = self
                .log_lik
                .iter()
                .map(|&l| l / beams_used as f64)
                .collect();
            self.monitor.update(log_mean_exp(&per_beam))
        } else {
            self.monitor.injection_probability()
        };

        // Resample by the tempered weights, then inject.
        for (p, &w) in self.particles.iter_mut().zip(&weights) {
            p.weight = w;
        }
        // Weights are finite, non-negative and sum to one, so this cannot fail.
        let _ = low_variance_resample(&mut self.particles, &mut self.filter_rng);
        let mut injected = 0;
        for p in self.particles.iter_mut() {
            if self.filter_rng.next_f64() < injection_probability {
                p.state = self.free.sample(&mut self.filter_rng);
                injected += 1;
            }
        }

        self.book_keep(kidnapped, error, ess_fraction, predicted, spread, injected);
        StepReport {
            step: self.step,
            truth: self.truth,
            estimate,
            error,
            ess_fraction,
            predicted_ess_fraction: predicted,
            spread,
            beams_used,
            injection_probability,
            injected,
            kidnapped,
            phase: self.phase,
        }
    }

    /// Advances the recovery state machine and the running sums.
    fn book_keep(
        &mut self,
        kidnapped: bool,
        error: f64,
        ess: f64,
        predicted: f64,
        spread: f64,
        injected: usize,
    ) {
        let t = &mut self.tally;
        t.steps += 1;
        t.ess += ess;
        t.predicted += predicted;
        t.spread += spread;
        t.injected += injected;
        if kidnapped {
            t.kidnaps += 1;
            if let LabPhase::Recovering { .. } = self.phase {
                // A kidnap before the window closed (impossible under validate()).
                t.decided += 1;
            }
            self.phase = LabPhase::Recovering {
                since: self.step,
                held: 0,
            };
        }
        let localized = error < self.config.recovery_radius;
        let hold = self.config.recovery_hold;
        self.phase = match self.phase {
            LabPhase::Tracking => LabPhase::Tracking,
            LabPhase::Recovering { since, held } => {
                let held = if localized { held + 1 } else { 0 };
                if held >= hold {
                    t.decided += 1;
                    t.recoveries += 1;
                    t.recovery_steps += self.step + 1 - held - since;
                    LabPhase::Tracking
                } else if self.step - since >= self.config.recovery_window {
                    t.decided += 1;
                    LabPhase::Lost { held: 0 }
                } else {
                    LabPhase::Recovering { since, held }
                }
            }
            LabPhase::Lost { held } => {
                let held = if localized { held + 1 } else { 0 };
                if held >= hold {
                    LabPhase::Tracking
                } else {
                    LabPhase::Lost { held }
                }
            }
        };
        if self.phase == LabPhase::Tracking {
            t.tracking_steps += 1;
            t.tracking_error += error;
            if !localized {
                t.tracking_lost += 1;
            }
            self.tracking_errors.push(error);
            t.tracking_ess += ess;
            t.tracking_predicted += predicted;
            t.tracking_spread += spread;
        }
    }

    /// Runs `n` steps and returns their reports.
    pub fn run(&mut self, n: usize) -> Vec<StepReport> {
        (0..n).map(|_| self.step()).collect()
    }

    /// The run so far (see [`LabSummary`] for each figure's definition).
    pub fn summary(&self) -> LabSummary {
        let t = &self.tally;
        let mean = |sum: f64, n: usize| if n > 0 { sum / n as f64 } else { 0.0 };
        LabSummary {
            steps: t.steps,
            kidnaps: t.kidnaps,
            cycles_decided: t.decided,
            recoveries: t.recoveries,
            recovery_percent: mean(100.0 * t.recoveries as f64, t.decided),
            mean_recovery_steps: mean(t.recovery_steps as f64, t.recoveries),
            tracking_error: mean(t.tracking_error, t.tracking_steps),
            tracking_median_error: median(&self.tracking_errors),
            tracking_lost_fraction: mean(t.tracking_lost as f64, t.tracking_steps),
            tracking_steps: t.tracking_steps,
            mean_ess_fraction: mean(t.ess, t.steps),
            mean_predicted_ess_fraction: mean(t.predicted, t.steps),
            mean_spread: mean(t.spread, t.steps),
            tracking_ess_fraction: mean(t.tracking_ess, t.tracking_steps),
            tracking_predicted_ess_fraction: mean(t.tracking_predicted, t.tracking_steps),
            tracking_spread: mean(t.tracking_spread, t.tracking_steps),
            injected_total: t.injected,
        }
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
            (mx - libm::exp(-0.01)).abs() < se(0.03 + 0.02),
            "E[x'] = {mx}"
        );
        assert!(my.abs() < se(vy), "E[y'] = {my}");
        let vy_true = 1.03 * (1.0 - libm::exp(-0.04)) / 2.0;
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
            let raw: Vec<f64> = log_lik.iter().map(|&l| libm::exp(kappa * l)).collect();
            let total: f64 = raw.iter().sum();
            for (wi, ri) in w.iter().zip(&raw) {
                assert!((wi - ri / total).abs() < 1e-15);
            }
        }
        // A 1000-beam scan: exp(-5000) underflows, the shifted weights do not.
        let w = tempered_weights(&[-5000.0, -5001.0], 1.0).unwrap();
        assert!((w[0] - 1.0 / (1.0 + libm::exp(-1.0))).abs() < 1e-15);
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
            let p = monitor.update(libm::log(w_avg));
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

    #[test]
    fn config_validation_names_the_bad_field() {
        assert!(TemperingLabConfig::default().validate().is_ok());
        let bad = |f: fn(&mut TemperingLabConfig)| {
            let mut c = TemperingLabConfig::default();
            f(&mut c);
            c.validate().is_err() && TemperingLab::new(c, 1).is_err()
        };
        assert!(bad(|c| c.n_particles = 1));
        assert!(bad(|c| c.kappa = f64::NAN));
        assert!(bad(|c| c.kappa = 0.0));
        assert!(bad(|c| c.recovery_window = 200));
        assert!(bad(|c| c.recovery_hold = 500));
        assert!(bad(|c| c.alpha_slow = 0.5));
        assert!(bad(|c| c.alphas.alpha3 = -1.0));
        assert!(bad(|c| c.field.sigma_hit = 0.0));
        assert!(bad(|c| c.sensor.max_range = 5.0));
        let mut lab = TemperingLab::new(small_config(1.0), 3).unwrap();
        assert!(lab.set_kappa(-1.0).is_err());
        assert!(lab.set_kappa(2.0).is_ok());
        assert_eq!(lab.config().kappa, 2.0);
    }

    /// A lab small enough for debug-build tests.
    fn small_config(kappa: f64) -> TemperingLabConfig {
        TemperingLabConfig {
            n_particles: 300,
            kappa,
            kidnap_every: 60,
            recovery_window: 50,
            ..TemperingLabConfig::default()
        }
    }

    fn bits(r: &StepReport) -> [u64; 8] {
        [
            r.truth.x.to_bits(),
            r.truth.y.to_bits(),
            r.estimate.x.to_bits(),
            r.estimate.y.to_bits(),
            r.estimate.theta.to_bits(),
            r.ess_fraction.to_bits(),
            r.spread.to_bits(),
            r.injected as u64,
        ]
    }

    #[test]
    fn same_seed_same_trajectory_bits() {
        let mut a = TemperingLab::new(small_config(1.0), 7).unwrap();
        let mut b = TemperingLab::new(small_config(1.0), 7).unwrap();
        let ra: Vec<[u64; 8]> = a.run(70).iter().map(bits).collect();
        let rb: Vec<[u64; 8]> = b.run(70).iter().map(bits).collect();
        assert_eq!(ra, rb);
        // Reset replays the same run.
        a.reset();
        let again: Vec<[u64; 8]> = a.run(70).iter().map(bits).collect();
        assert_eq!(ra, again);
        // Another seed is another run.
        let mut c = TemperingLab::new(small_config(1.0), 8).unwrap();
        let rc: Vec<[u64; 8]> = c.run(70).iter().map(bits).collect();
        assert_ne!(ra, rc);
        // The world does not depend on kappa: same truth at another exponent.
        let mut d = TemperingLab::new(small_config(3.0), 7).unwrap();
        for (x, y) in d.run(70).iter().zip(&ra) {
            assert_eq!((x.truth.x.to_bits(), x.truth.y.to_bits()), (y[0], y[1]));
        }
    }

    #[test]
    fn a_kidnap_triggers_injection() {
        let config = small_config(1.0);
        let every = config.kidnap_every;
        let mut lab = TemperingLab::new(config, 11).unwrap();
        let reports = lab.run(every + 20);
        assert!(
            reports[every - 1].kidnapped && reports.iter().filter(|r| r.kidnapped).count() == 1
        );
        let before: usize = reports[every - 21..every - 1]
            .iter()
            .map(|r| r.injected)
            .sum();
        let after: usize = reports[every - 1..].iter().map(|r| r.injected).sum();
        assert!(after > 0, "no particle was injected after the kidnap");
        assert!(
            after > before,
            "injected {after} after the kidnap, {before} before"
        );
        // Injected particles are free poses of the Apartment.
        assert!(lab
            .particles()
            .iter()
            .all(|p| lab.grid().is_free_point(p.state.x, p.state.y) || p.weight > 0.0));
    }

    #[test]
    fn a_kidnapped_filter_at_kappa_one_can_recover() {
        let config = small_config(1.0);
        let every = config.kidnap_every;
        let cycles = 4;
        let mut lab = TemperingLab::new(config, 2025).unwrap();
        lab.run(every * cycles + 50);
        let s = lab.summary();
        assert_eq!(s.kidnaps, cycles);
        assert_eq!(s.cycles_decided, cycles);
        assert!(s.recoveries >= 1, "{s:?}");
    }
}
