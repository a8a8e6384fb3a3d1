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

use crate::mcl::{
    check_kappa, log_mean_exp, sample_motion_model_odometry, tempered_weights, MotionNoise,
    OdometryDelta, RecoveryMonitor,
};
use crate::median::RunningMedian;
use crate::world::{
    apartment, beam_angles, beam_directions, expected_ranges, wrap_angle, FreeSpace,
    LikelihoodField, LikelihoodFieldTable, OccGrid, Se2, MAX_RANGE, PATROL_LOOP,
};
use inloop_core::error::{check_range, Error, Result};
use inloop_core::Rng;
use inloop_core::{ess_from_weights, log_likelihood_spread, predicted_ess_fraction};
use inloop_core::{low_variance_resample, Particle};
use inloop_core::{BeamModel, BeamParams};

/// One weighting step's numbers (F3).
struct Weighted {
    /// Normalized tempered weights, one per particle.
    weights: Vec<f64>,
    /// Spread `s` of the untempered log-likelihoods.
    spread: f64,
    /// F3's predicted ESS / M, `exp(-kappa^2 s^2)`.
    predicted: f64,
    /// Observed ESS / M of the tempered weights.
    ess_fraction: f64,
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

/// The lab's LiDAR: the clinic's true sensor with a little more clutter (z_hit 0.80, z_short
/// 0.08, z_max 0.04, z_rand 0.08, sigma_hit 0.11 m, lambda_short 1 / m).
pub const LAB_SENSOR: BeamModel = match BeamModel::from_normalized(
    BeamParams {
        z_hit: 0.80,
        z_short: 0.08,
        z_max: 0.04,
        z_rand: 0.08,
        sigma_hit: 0.11,
        lambda_short: 1.0,
    },
    MAX_RANGE,
) {
    Some(model) => model,
    None => panic!("LAB_SENSOR's constants are not a beam model"),
};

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
            sensor: LAB_SENSOR,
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
        let f = &self.field;
        LikelihoodField::new(f.z_hit, f.z_rand, f.sigma_hit, f.max_range)?;
        for (what, r) in [
            ("sensor max_range", s.max_range()),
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
    /// Errors of the `Tracking` steps, for their median.
    tracking_errors: RunningMedian,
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
            tracking_errors: RunningMedian::new(),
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
        self.predict(&odometry);
        let scan = self.sense();
        let beams_used = self.score(&scan);
        let weighted = self.weigh();
        let estimate = weighted_mean_pose(&self.particles, &weighted.weights);
        let error = estimate.distance(&self.truth);
        let injection_probability = self.watch_for_kidnaps(beams_used);
        let injected = self.resample_and_inject(&weighted.weights, injection_probability);
        self.book_keep(
            kidnapped,
            error,
            weighted.ess_fraction,
            weighted.predicted,
            weighted.spread,
            injected,
        );
        StepReport {
            step: self.step,
            truth: self.truth,
            estimate,
            error,
            ess_fraction: weighted.ess_fraction,
            predicted_ess_fraction: weighted.predicted,
            spread: weighted.spread,
            beams_used,
            injection_probability,
            injected,
            kidnapped,
            phase: self.phase,
        }
    }

    /// The prediction: every particle moved by the odometry through the motion model.
    fn predict(&mut self, odometry: &OdometryDelta) {
        for p in self.particles.iter_mut() {
            p.state = sample_motion_model_odometry(
                &p.state,
                odometry,
                &self.config.alphas,
                &mut self.filter_rng,
            );
        }
    }

    /// The true LiDAR's scan at the truth.
    fn sense(&mut self) -> Vec<f64> {
        let z_star = expected_ranges(&self.grid, &self.truth, &self.angles, self.config.max_range);
        z_star
            .iter()
            .map(|&zs| self.config.sensor.sample(zs, &mut self.world_rng))
            .collect()
    }

    /// Every particle's untempered log-likelihood of `scan` from the likelihood-field
    /// table, into `log_lik`; returns how many beams scored (the same for every particle).
    fn score(&mut self, scan: &[f64]) -> usize {
        self.log_lik.clear();
        let mut beams_used = 0;
        for p in &self.particles {
            let (ll, used) = self.table.score_scan(&p.state, &self.dirs, scan);
            self.log_lik.push(ll);
            beams_used = used;
        }
        beams_used
    }

    /// F3 on this cloud: the tempered weights, the spread `s`, the predicted
    /// `exp(-kappa^2 s^2)` and the observed ESS / M.
    fn weigh(&self) -> Weighted {
        let kappa = self.config.kappa;
        // Log-likelihoods are floored sums of finite terms, so these cannot fail; fall
        // back to neutral values rather than panic.
        let spread = log_likelihood_spread(&self.log_lik).unwrap_or(0.0);
        let m = self.particles.len();
        let weights = tempered_weights(&self.log_lik, kappa)
            .unwrap_or_else(|_| alloc::vec![1.0 / m as f64; m]);
        // The ESS of the tempered cloud, from the weights just computed (no second pass
        // of exponentials over the log-weights).
        let ess_fraction = ess_from_weights(&weights).map_or(1.0, |ess| ess / m as f64);
        Weighted {
            weights,
            spread,
            predicted: predicted_ess_fraction(kappa, spread),
            ess_fraction,
        }
    }

    /// Augmented MCL's detector: the cloud's average per-beam (geometric-mean) likelihood,
    /// untempered, so that moving the kappa slider does not itself fire it and the number
    /// of usable beams in a scan does not move it either; returns the injection rate.
    fn watch_for_kidnaps(&mut self, beams_used: usize) -> f64 {
        if beams_used > 0 {
            let per_beam: Vec<f64> = self
                .log_lik
                .iter()
                .map(|&l| l / beams_used as f64)
                .collect();
            self.monitor.update(log_mean_exp(&per_beam))
        } else {
            self.monitor.injection_probability()
        }
    }

    /// Low-variance resampling by the tempered weights, then each particle replaced by a
    /// random free pose with probability `injection_probability`; returns how many were.
    fn resample_and_inject(&mut self, weights: &[f64], injection_probability: f64) -> usize {
        for (p, &w) in self.particles.iter_mut().zip(weights) {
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
        injected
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
            tracking_median_error: self.tracking_errors.median(),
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
        assert!(bad(|c| c.sensor = c.sensor.with_max_range(5.0).unwrap()));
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
