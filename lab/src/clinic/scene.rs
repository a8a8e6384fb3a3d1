//! The data and geometry of one clinic run, built once ([`ClinicScene::build`]: readings
//! sampled, every ray cast) and re-scored many times ([`ClinicScene::evaluate`]: no ray
//! cast), which is what a slider move calls.

use alloc::vec::Vec;

use super::config::ClinicConfig;

use crate::sensor::{sample_splits, RangeSensor};
use crate::world::{apartment, beam_angles, sample_free_pose, OccGrid, Scene, Se2};
use inloop_core::error::{Error, Result};
use inloop_core::BeamModel;
use inloop_core::Rng;
use inloop_core::{ess_fraction_from_log_weights, normalized_weights_from_log};
use inloop_core::{randomized_pit, CalibrationReport, ObservationModel};

/// One particle cloud of the downstream test, with its geometry cached.
#[derive(Debug, Clone)]
pub struct Cloud {
    /// Truth, particles and every expected range, cast once.
    pub scene: Scene,
    /// The scan the true sensor returned at the truth pose.
    pub scan: Vec<f64>,
}

/// The data and geometry of one clinic run: built once, re-scored many times.
#[derive(Debug, Clone)]
pub struct ClinicScene {
    /// The configuration it was built from.
    pub config: ClinicConfig,
    /// The Apartment.
    pub grid: OccGrid,
    /// EM's training readings, (z_star, z).
    pub train: Vec<(f64, f64)>,
    /// The temperature's validation readings, (z_star, z).
    pub validation: Vec<(f64, f64)>,
    /// Held-out evaluation readings, (z_star, z).
    pub evaluation: Vec<(f64, f64)>,
    /// The twelve clouds.
    pub clouds: Vec<Cloud>,
    /// Seed of the randomized-PIT draws, shared by every model graded on this scene.
    pub pit_seed: u64,
}

/// How one model does on the scene: the calibration report and the downstream tiles.
#[derive(Debug, Clone, PartialEq)]
pub struct RowEval {
    /// The sigma_hit the model claims (metres).
    pub claimed_sigma_hit: f64,
    /// Calibration on the held-out evaluation readings.
    pub report: CalibrationReport,
    /// Mean over clouds of ESS / M after one importance-weighting step, in percent.
    pub ess_percent: f64,
    /// Mean over clouds of ESS after one update, in particles.
    pub ess_particles: f64,
    /// Median over clouds of ESS after one update, in particles (a mean over twelve
    /// clouds can be carried by one).
    pub ess_particles_median: f64,
    /// Mean over clouds of the distance from the weighted mean position to the truth (m).
    pub posterior_error: f64,
}

/// The downstream tiles of one model: means over the clouds of one weighting step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Downstream {
    /// Mean ESS / M.
    pub ess_fraction: f64,
    /// Mean ESS in particles.
    pub ess_particles: f64,
    /// Median ESS in particles.
    pub ess_particles_median: f64,
    /// Mean distance from the weighted mean position to the truth (m).
    pub posterior_error: f64,
}

/// The median of `values` (the mean of the middle two for an even count; NaN if empty),
/// sorting them in place.
pub(crate) fn median(values: &mut [f64]) -> f64 {
    crate::median::median_in_place(values).unwrap_or(f64::NAN)
}

/// The weighted mean position `(sum w_i x_i, sum w_i y_i)` of particles whose weights are
/// already normalized, summed in particle order: the posterior estimate of one cloud.
pub fn weighted_mean_position(particles: &[Se2], weights: &[f64]) -> (f64, f64) {
    let (mut mx, mut my) = (0.0, 0.0);
    for (p, w) in particles.iter().zip(weights) {
        mx += w * p.x;
        my += w * p.y;
    }
    (mx, my)
}

/// Draws a cloud of `n` particles about a centre displaced `offset` from the truth in a
/// random direction; positions inside obstacles are redrawn (a particle in a wall is not
/// a pose anyone would propose).
fn draw_cloud(grid: &OccGrid, truth: &Se2, cfg: &ClinicConfig, rng: &mut Rng) -> Vec<Se2> {
    let direction = rng.uniform(0.0, core::f64::consts::TAU);
    let cx = truth.x + cfg.cloud_offset * libm::cos(direction);
    let cy = truth.y + cfg.cloud_offset * libm::sin(direction);
    let mut particles = Vec::with_capacity(cfg.particles_per_cloud);
    while particles.len() < cfg.particles_per_cloud {
        let x = rng.gaussian(cx, cfg.cloud_sigma_xy);
        let y = rng.gaussian(cy, cfg.cloud_sigma_xy);
        let theta = rng.gaussian(truth.theta, cfg.cloud_sigma_theta);
        if grid.is_free_point(x, y) {
            particles.push(Se2 { x, y, theta });
        }
    }
    particles
}

impl ClinicScene {
    /// Samples the three reading sets and the twelve clouds, and casts every ray once.
    pub fn build(config: &ClinicConfig) -> Result<ClinicScene> {
        config.validate()?;
        let grid = apartment();
        let max_range = config.true_sensor.max_range();
        let angles = beam_angles(config.beams_per_pose);
        let mut rng = Rng::seed_from_u64(config.seed);
        let sensor = &config.true_sensor;
        let [train, validation, evaluation] = sample_splits(
            &grid,
            sensor,
            [
                config.train_poses,
                config.validation_poses,
                config.evaluation_poses,
            ],
            &angles,
            max_range,
            config.clearance,
            &mut rng,
        );

        let scan_angles = beam_angles(config.scan_beams);
        let mut cloud_rng = rng.fork();
        let mut clouds = Vec::with_capacity(config.clouds);
        for _ in 0..config.clouds {
            let truth = sample_free_pose(&grid, config.clearance, &mut cloud_rng);
            let particles = draw_cloud(&grid, &truth, config, &mut cloud_rng);
            let scene = Scene::cast(&grid, truth, particles, scan_angles.clone(), max_range)?;
            let scan = scene
                .truth_z_star()
                .iter()
                .map(|&z_star| sensor.sample(z_star, &mut cloud_rng))
                .collect();
            clouds.push(Cloud { scene, scan });
        }
        let pit_seed = rng.next_u64();
        Ok(ClinicScene {
            config: config.clone(),
            grid,
            train,
            validation,
            evaluation,
            clouds,
            pit_seed,
        })
    }

    /// The hand-tuned family at another width: what the opening slider shows.
    pub fn hand_tuned(&self, sigma_hit: f64) -> Result<BeamModel> {
        inloop_core::error::check_range("sigma_hit", sigma_hit, 0.001, 2.0)?;
        self.config.hand_tuned.with_sigma_hit(sigma_hit)
    }

    /// The calibration report of `model` on the held-out readings (common random numbers:
    /// every model sees the same PIT draws).
    pub fn calibration<M: ObservationModel + ?Sized>(
        &self,
        model: &M,
    ) -> Result<CalibrationReport> {
        crate::pipeline::held_out_report(model, &self.evaluation, self.pit_seed)
    }

    /// Normalized weights of cloud `cloud`'s particles after one update with `model`.
    pub fn cloud_weights<M: ObservationModel + ?Sized>(
        &self,
        model: &M,
        cloud: usize,
    ) -> Result<Vec<f64>> {
        let c = self.clouds.get(cloud).ok_or(Error::OutOfRange {
            what: "cloud",
            value: cloud as f64,
            min: 0.0,
            max: self.clouds.len() as f64 - 1.0,
        })?;
        normalized_weights_from_log(&c.scene.log_likelihoods(model, &c.scan))
    }

    /// The downstream tiles, from one importance-weighting step with one scan per cloud.
    pub fn downstream<M: ObservationModel + ?Sized>(&self, model: &M) -> Result<Downstream> {
        let (mut ess_fraction, mut ess_particles, mut error) = (0.0, 0.0, 0.0);
        let mut per_cloud = Vec::with_capacity(self.clouds.len());
        for c in &self.clouds {
            let log_w = c.scene.log_likelihoods(model, &c.scan);
            let fraction = ess_fraction_from_log_weights(&log_w)?;
            ess_fraction += fraction;
            let particles = fraction * log_w.len() as f64;
            ess_particles += particles;
            per_cloud.push(particles);
            let w = normalized_weights_from_log(&log_w)?;
            let (mx, my) = weighted_mean_position(c.scene.particles(), &w);
            let truth = c.scene.truth();
            error += libm::hypot(mx - truth.x, my - truth.y);
        }
        let n = self.clouds.len() as f64;
        Ok(Downstream {
            ess_fraction: ess_fraction / n,
            ess_particles: ess_particles / n,
            ess_particles_median: median(&mut per_cloud),
            posterior_error: error / n,
        })
    }

    /// Mean distance from each cloud's unweighted mean to the truth: the prior error.
    pub fn prior_error(&self) -> f64 {
        let mut error = 0.0;
        for c in &self.clouds {
            let particles = c.scene.particles();
            let m = particles.len() as f64;
            let mx = particles.iter().map(|p| p.x).sum::<f64>() / m;
            let my = particles.iter().map(|p| p.y).sum::<f64>() / m;
            let truth = c.scene.truth();
            error += libm::hypot(mx - truth.x, my - truth.y);
        }
        error / self.clouds.len() as f64
    }

    /// Re-scores one model on the cached scene: calibration plus downstream. No ray casts.
    pub fn evaluate<M: ObservationModel + ?Sized>(
        &self,
        model: &M,
        claimed_sigma_hit: f64,
    ) -> Result<RowEval> {
        self.evaluate_graded(model, claimed_sigma_hit, self.calibration(model)?)
    }

    /// [`ClinicScene::evaluate`] for a model whose held-out report is already computed
    /// (the pipeline's rows, graded by [`crate::pipeline::fit_and_grade`]): downstream only.
    pub fn evaluate_graded<M: ObservationModel + ?Sized>(
        &self,
        model: &M,
        claimed_sigma_hit: f64,
        report: CalibrationReport,
    ) -> Result<RowEval> {
        let d = self.downstream(model)?;
        Ok(RowEval {
            claimed_sigma_hit,
            report,
            ess_percent: 100.0 * d.ess_fraction,
            ess_particles: d.ess_particles,
            ess_particles_median: d.ess_particles_median,
            posterior_error: d.posterior_error,
        })
    }

    /// Fraction of held-out readings inside the model's central interval of nominal
    /// coverage `level` (PIT within (1 - level)/2 .. (1 + level)/2).
    pub fn central_coverage<M: ObservationModel + ?Sized>(
        &self,
        model: &M,
        level: f64,
    ) -> Result<f64> {
        inloop_core::error::check_range("level", level, 0.0, 1.0)?;
        let (lo, hi) = ((1.0 - level) / 2.0, (1.0 + level) / 2.0);
        let mut rng = Rng::seed_from_u64(self.pit_seed);
        let inside = self
            .evaluation
            .iter()
            .filter(|&&(z_star, z)| {
                let v = randomized_pit(model, z, z_star, &mut rng);
                v >= lo && v <= hi
            })
            .count();
        Ok(inside as f64 / self.evaluation.len() as f64)
    }

    /// The opening slider's curve: the hand-tuned family at each width.
    pub fn sweep(&self, sigmas: &[f64]) -> Result<Vec<SweepPoint>> {
        sigmas
            .iter()
            .map(|&sigma_hit| {
                let model = self.hand_tuned(sigma_hit)?;
                let eval = self.evaluate(&model, sigma_hit)?;
                Ok(SweepPoint {
                    sigma_hit,
                    ece: eval.report.ece,
                    pit_chi2: eval.report.pit_chi2,
                    mean_nll: eval.report.mean_nll,
                    ess_percent: eval.ess_percent,
                    ess_particles: eval.ess_particles,
                    ess_particles_median: eval.ess_particles_median,
                    posterior_error: eval.posterior_error,
                })
            })
            .collect()
    }
}

/// One point of the sigma_hit sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepPoint {
    /// Claimed width (m).
    pub sigma_hit: f64,
    /// ECE on the held-out readings.
    pub ece: f64,
    /// PIT chi2 (14 d.o.f.).
    pub pit_chi2: f64,
    /// Held-out NLL.
    pub mean_nll: f64,
    /// ESS after one update, % of particles.
    pub ess_percent: f64,
    /// ESS after one update, particles.
    pub ess_particles: f64,
    /// Median over the clouds of the ESS after one update, particles.
    pub ess_particles_median: f64,
    /// Posterior error (m).
    pub posterior_error: f64,
}

/// The default sweep: 1 cm to 30 cm in 1 cm steps.
pub fn default_sweep_sigmas() -> Vec<f64> {
    (1..=30).map(|cm| cm as f64 / 100.0).collect()
}
