//! The clinic benchmark ("Putting it together"): the chapter's table, computed.
//!
//! One pure computation serves `cargo run --example clinic` and the Calibration Clinic
//! widget. [`ClinicScene::build`] does the slow part once (sampling readings, ray casting
//! every particle's expected ranges); [`ClinicScene::evaluate`] re-scores any sensor model on
//! that cached scene without casting a ray, which is what a slider move calls.
//!
//! The constants the chapter leaves open are fixed in [`ClinicConfig::book`] and listed
//! in the README; they were chosen before any result was seen and are not tuned.

use alloc::vec::Vec;

use crate::baked::{baked_temperature, BakedSensor};
use crate::sensor::{sample_splits, RangeDependentSensor, RangeSensor};
use crate::world::{
    apartment, beam_angles, sample_free_pose, LikelihoodField, OccGrid, Scene, Se2,
};
use inloop_core::error::{Error, Result, ResultExt};
use inloop_core::Rng;
use inloop_core::{calibrate, randomized_pit, CalibrationReport, ObservationModel, N_BINS};
use inloop_core::{ess_fraction_from_log_weights, normalized_weights_from_log};
use inloop_core::{fit_temperature, ScaleFamily, TemperatureFit, TemperatureObjective};
use inloop_core::{learn_intrinsic_parameters, EmFit};
use inloop_core::{BeamModel, LearnedBeamModel};

mod claims;
mod report;

pub use claims::{
    chapter_claims, claim_stats, claims, claims_over_seeds, learned_claims, robustness_seeds, Book,
    Claim, ClaimStats, Figure, ABOUT_REL_TOL, EM_ROUNDING, LEARNED_ECE_MARGIN,
};
pub use report::{
    clinic_report_json, markdown_claims, markdown_table, readme_block, README_BEGIN, README_END,
};

/// The seed of the book's table. Chapter 25, so 25.
pub const BOOK_SEED: u64 = 25;

/// The chapter's true sensor: sigma_hit 0.11 m and z_short 0.08 are the chapter's; z_hit
/// 0.82, z_max 0.04, z_rand 0.06 and lambda_short 1 / m are ours (README).
pub const BOOK_TRUE_SENSOR: BeamModel =
    match BeamModel::from_normalized(0.82, 0.08, 0.04, 0.06, 0.11, 1.0, 8.0) {
        Some(model) => model,
        None => panic!("BOOK_TRUE_SENSOR's constants are not a beam model"),
    };

/// The engineer's Tuesday-afternoon model: the datasheet's 5 cm, a small dropout spike, a
/// thin floor, no z_short.
pub const BOOK_HAND_TUNED: BeamModel =
    match BeamModel::from_normalized(0.92, 0.0, 0.03, 0.05, 0.05, 1.0, 8.0) {
        Some(model) => model,
        None => panic!("BOOK_HAND_TUNED's constants are not a beam model"),
    };

/// The sensor that generates a clinic's readings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ClinicSensor {
    /// One beam mixture for every range (the chapter's setup).
    Beam(BeamModel),
    /// The range-dependent LiDAR of `sensor.rs`: its mixture changes with z*.
    RangeDependent(RangeDependentSensor),
}

impl ClinicSensor {
    /// The sensor's maximum range (m).
    pub fn max_range(&self) -> f64 {
        match self {
            ClinicSensor::Beam(m) => m.max_range(),
            ClinicSensor::RangeDependent(m) => m.max_range(),
        }
    }

    /// The baked learned model trained on this kind of sensor.
    pub fn baked(&self) -> BakedSensor {
        match self {
            ClinicSensor::Beam(_) => BakedSensor::Clinic,
            ClinicSensor::RangeDependent(_) => BakedSensor::RangeDependent,
        }
    }

    /// A stable identifier for reports.
    pub fn id(&self) -> &'static str {
        match self {
            ClinicSensor::Beam(_) => "clinic_sensor",
            ClinicSensor::RangeDependent(_) => "range_dependent",
        }
    }
}

/// Implements `ObservationModel` for an enum of models by forwarding every method,
/// the fast scan and batch paths included, to the model inside the variant.
macro_rules! forward_observation_model {
    ($ty:ty { $($variant:path),+ $(,)? }) => {
        impl ObservationModel for $ty {
            fn beam_log_density(&self, z: f64, z_star: f64) -> f64 {
                match self { $($variant(m) => m.beam_log_density(z, z_star)),+ }
            }
            fn beam_cdf(&self, z: f64, z_star: f64) -> f64 {
                match self { $($variant(m) => m.beam_cdf(z, z_star)),+ }
            }
            fn beam_atom(&self, z: f64, z_star: f64) -> f64 {
                match self { $($variant(m) => m.beam_atom(z, z_star)),+ }
            }
            fn scan_log_likelihood(&self, z: &[f64], z_star: &[f64]) -> f64 {
                match self { $($variant(m) => m.scan_log_likelihood(z, z_star)),+ }
            }
            fn scan_log_likelihoods(&self, scan: &[f64], z_star: &[f64], n_beams: usize) -> Vec<f64> {
                match self { $($variant(m) => m.scan_log_likelihoods(scan, z_star, n_beams)),+ }
            }
            fn beam_score(&self, z: f64, z_star: f64) -> inloop_core::BeamScore {
                match self { $($variant(m) => m.beam_score(z, z_star)),+ }
            }
            fn beam_scores(&self, eval: &[(f64, f64)], out: &mut [inloop_core::BeamScore]) {
                match self { $($variant(m) => m.beam_scores(eval, out)),+ }
            }
        }
    };
}

forward_observation_model!(ClinicSensor {
    ClinicSensor::Beam,
    ClinicSensor::RangeDependent,
});

forward_observation_model!(RowModel {
    RowModel::Beam,
    RowModel::Learned,
    RowModel::Sensor,
});

impl RangeSensor for ClinicSensor {
    fn sample(&self, z_star: f64, rng: &mut Rng) -> f64 {
        match self {
            ClinicSensor::Beam(m) => m.sample(z_star, rng),
            ClinicSensor::RangeDependent(m) => RangeSensor::sample(m, z_star, rng),
        }
    }
}

/// Everything that defines one clinic run.
#[derive(Debug, Clone, PartialEq)]
pub struct ClinicConfig {
    /// Seeds every random draw of the run.
    pub seed: u64,
    /// The sensor that generates the readings.
    pub true_sensor: ClinicSensor,
    /// The engineer's Tuesday-afternoon model (sigma_hit 0.05 m, no z_short, z_rand 0.05).
    pub hand_tuned: BeamModel,
    /// Readings taken at each random pose (evenly spaced, random heading).
    pub beams_per_pose: usize,
    /// Poses for EM's training readings (4000 readings in all).
    pub train_poses: usize,
    /// Poses for the temperature's validation readings (800).
    pub validation_poses: usize,
    /// Poses for the held-out evaluation readings (1200).
    pub evaluation_poses: usize,
    /// EM iterations (40).
    pub em_iterations: usize,
    /// Number of particle clouds downstream (12).
    pub clouds: usize,
    /// Particles per cloud (150).
    pub particles_per_cloud: usize,
    /// Distance from the truth to each cloud's centre, metres (0.42).
    pub cloud_offset: f64,
    /// Standard deviation of particle positions about the cloud centre, metres.
    pub cloud_sigma_xy: f64,
    /// Standard deviation of particle headings about the truth's heading, radians.
    pub cloud_sigma_theta: f64,
    /// Beams in the one scan each cloud is weighted by.
    pub scan_beams: usize,
    /// Minimum distance from any obstacle for sampled sensor poses, metres.
    pub clearance: f64,
}

impl ClinicConfig {
    /// The book's setup with the book's seed. The chapter fixes sigma_hit = 0.11 m and
    /// z_short = 0.08 for the true sensor and the hand-tuned guess; the rest is ours.
    pub fn book() -> ClinicConfig {
        ClinicConfig {
            seed: BOOK_SEED,
            true_sensor: ClinicSensor::Beam(BOOK_TRUE_SENSOR),
            hand_tuned: BOOK_HAND_TUNED,
            beams_per_pose: 8,
            train_poses: 500,
            validation_poses: 100,
            evaluation_poses: 150,
            em_iterations: 40,
            clouds: 12,
            particles_per_cloud: 150,
            cloud_offset: 0.42,
            cloud_sigma_xy: 0.15,
            cloud_sigma_theta: 0.05,
            scan_beams: 16,
            clearance: 0.3,
        }
    }

    /// The same clinic with the range-dependent LiDAR as the true sensor, so the learned
    /// model has something to learn. The chapter prints no numbers for it.
    pub fn range_dependent() -> ClinicConfig {
        ClinicConfig {
            true_sensor: ClinicSensor::RangeDependent(RangeDependentSensor::lidar()),
            ..ClinicConfig::book()
        }
    }

    /// Whether this is the chapter's own sensor, the one its printed claims are about.
    pub fn is_book_sensor(&self) -> bool {
        self.true_sensor == ClinicSensor::Beam(BOOK_TRUE_SENSOR)
    }

    /// The book's setup with another seed.
    pub fn with_seed(&self, seed: u64) -> ClinicConfig {
        ClinicConfig {
            seed,
            ..self.clone()
        }
    }

    /// Rejects a configuration that cannot run (zero counts, bad sensors, bad cloud shape).
    pub fn validate(&self) -> Result<()> {
        let counts = [
            ("beams_per_pose", self.beams_per_pose),
            ("train_poses", self.train_poses),
            ("validation_poses", self.validation_poses),
            ("evaluation_poses", self.evaluation_poses),
            ("clouds", self.clouds),
            ("particles_per_cloud", self.particles_per_cloud),
            ("scan_beams", self.scan_beams),
        ];
        for (what, n) in counts {
            if n == 0 || n > 100_000 {
                return Err(Error::OutOfRange {
                    what,
                    value: n as f64,
                    min: 1.0,
                    max: 100_000.0,
                });
            }
        }
        inloop_core::error::check_range("cloud_offset", self.cloud_offset, 0.0, 5.0)?;
        inloop_core::error::check_range("cloud_sigma_xy", self.cloud_sigma_xy, 0.0, 5.0)?;
        inloop_core::error::check_range("cloud_sigma_theta", self.cloud_sigma_theta, 0.0, 3.2)?;
        inloop_core::error::check_range("clearance", self.clearance, 0.0, 1.0)?;
        Ok(())
    }
}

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
    /// Mean over clouds of the distance from the weighted mean position to the truth (m).
    pub posterior_error: f64,
}

/// The rows of the chapter's table, and the learned model's two.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClinicRow {
    /// The Tuesday afternoon.
    HandTuned,
    /// `learn_intrinsic_parameters` from the hand-tuned guess.
    Em,
    /// The hand-tuned family with the width that minimizes held-out NLL.
    BestNllWidth,
    /// The hand-tuned family with a temperature fitted on validation by NLL.
    TemperatureNll,
    /// The hand-tuned family with a temperature fitted on validation by ECE.
    TemperatureEce,
    /// The baked BeamNet trained by `learn_observation_model` on this sensor.
    Learned,
    /// The baked BeamNet with the temperature the trainer fitted on its validation set.
    LearnedTemperature,
    /// The sensor that generated the data.
    TrueSensor,
}

/// The chapter's printed numbers for one row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BookRow {
    /// Claimed sigma_hit (m).
    pub sigma_hit: f64,
    /// Held-out NLL (nats per beam).
    pub nll: f64,
    /// ECE.
    pub ece: f64,
    /// ESS after one update (% of particles).
    pub ess_percent: f64,
    /// Posterior error (m).
    pub posterior_error: f64,
}

impl ClinicRow {
    /// Every row, in the table's order (the chapter's six, the learned two before the truth).
    pub const ALL: [ClinicRow; 8] = [
        ClinicRow::HandTuned,
        ClinicRow::Em,
        ClinicRow::BestNllWidth,
        ClinicRow::TemperatureNll,
        ClinicRow::TemperatureEce,
        ClinicRow::Learned,
        ClinicRow::LearnedTemperature,
        ClinicRow::TrueSensor,
    ];

    /// A stable identifier (JSON keys, URL state, button ids).
    pub fn id(self) -> &'static str {
        match self {
            ClinicRow::HandTuned => "hand_tuned",
            ClinicRow::Em => "em",
            ClinicRow::BestNllWidth => "best_nll_width",
            ClinicRow::TemperatureNll => "temperature_nll",
            ClinicRow::TemperatureEce => "temperature_ece",
            ClinicRow::Learned => "learned",
            ClinicRow::LearnedTemperature => "learned_temperature",
            ClinicRow::TrueSensor => "true_sensor",
        }
    }

    /// The row's name on its button in the widget (the table's label, shortened).
    pub fn short_label(self) -> &'static str {
        match self {
            ClinicRow::HandTuned => "hand-tuned",
            ClinicRow::Em => "EM",
            ClinicRow::BestNllWidth => "best NLL width",
            ClinicRow::TemperatureNll => "temperature (NLL)",
            ClinicRow::TemperatureEce => "temperature (calibration)",
            ClinicRow::Learned => "learned MLP",
            ClinicRow::LearnedTemperature => "learned MLP + temperature",
            ClinicRow::TrueSensor => "true sensor",
        }
    }

    /// The row's label in the table.
    pub fn label(self) -> &'static str {
        match self {
            ClinicRow::HandTuned => "hand-tuned (the Tuesday afternoon)",
            ClinicRow::Em => "EM, learn_intrinsic_parameters",
            ClinicRow::BestNllWidth => "best held-out NLL, width only",
            ClinicRow::TemperatureNll => "+ fitted temperature (held-out NLL)",
            ClinicRow::TemperatureEce => "+ temperature fitted for calibration",
            ClinicRow::Learned => "learned MLP (BeamNet, baked)",
            ClinicRow::LearnedTemperature => "learned MLP + temperature",
            ClinicRow::TrueSensor => "the true sensor (unavailable in practice)",
        }
    }

    /// Looks a row up by [`ClinicRow::id`].
    pub fn from_id(id: &str) -> Result<ClinicRow> {
        ClinicRow::ALL.iter().copied().find(|r| r.id() == id).ok_or_else(|| Error::Invalid {
            what: "clinic row",
            why: alloc::format!(
                "'{}' is not a row; the rows are hand_tuned, em, best_nll_width, temperature_nll, temperature_ece, learned, learned_temperature, true_sensor",
                inloop_core::error::clip(id)
            ),
        })
    }

    /// The chapter's printed numbers for this row (none for the learned rows: the chapter's
    /// table has no learned row).
    pub fn book(self) -> Option<BookRow> {
        let (sigma_hit, nll, ece, ess_percent, posterior_error) = match self {
            ClinicRow::HandTuned => (0.050, 0.937, 0.107, 0.99, 0.292),
            ClinicRow::Em => (0.112, 0.290, 0.028, 1.20, 0.170),
            ClinicRow::BestNllWidth => (0.113, 0.352, 0.024, 1.20, 0.172),
            ClinicRow::TemperatureNll => (0.115, 0.352, 0.022, 1.23, 0.171),
            ClinicRow::TemperatureEce => (0.142, 0.381, 0.0143, 1.62, 0.162),
            ClinicRow::TrueSensor => (0.110, 0.223, 0.0209, 1.18, 0.157),
            ClinicRow::Learned | ClinicRow::LearnedTemperature => return None,
        };
        Some(BookRow {
            sigma_hit,
            nll,
            ece,
            ess_percent,
            posterior_error,
        })
    }
}

/// The model a row grades: a beam mixture, the learned net, or the true sensor.
#[derive(Debug, Clone, PartialEq)]
pub enum RowModel {
    /// A constant-parameter beam mixture.
    Beam(BeamModel),
    /// The learned BeamNet (with its temperature in `scale`).
    Learned(LearnedBeamModel),
    /// The sensor that generated the data.
    Sensor(ClinicSensor),
}

impl RowModel {
    /// The sigma_hit the model claims; for a model whose width depends on z*, its mean over
    /// the readings' z*.
    pub fn claimed_sigma_hit(&self, readings: &[(f64, f64)]) -> f64 {
        let mean_over = |at: &dyn Fn(f64) -> f64| {
            readings.iter().map(|&(z_star, _)| at(z_star)).sum::<f64>()
                / readings.len().max(1) as f64
        };
        match self {
            RowModel::Beam(m) | RowModel::Sensor(ClinicSensor::Beam(m)) => m.sigma_hit(),
            RowModel::Learned(m) => mean_over(&|z_star| m.beam_at(z_star).sigma_hit()),
            RowModel::Sensor(ClinicSensor::RangeDependent(m)) => {
                mean_over(&|z_star| m.at(z_star).sigma_hit())
            }
        }
    }

    /// The beam mixture, if this row is one (what the opening slider can start from).
    pub fn as_beam(&self) -> Option<&BeamModel> {
        match self {
            RowModel::Beam(m) | RowModel::Sensor(ClinicSensor::Beam(m)) => Some(m),
            _ => None,
        }
    }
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
        calibrate(
            model,
            &self.evaluation,
            &mut Rng::seed_from_u64(self.pit_seed),
        )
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

    /// The downstream tiles: (ESS fraction, ESS in particles, posterior error), each the
    /// mean over clouds of one importance-weighting step with one scan.
    pub fn downstream<M: ObservationModel + ?Sized>(&self, model: &M) -> Result<(f64, f64, f64)> {
        let (mut ess_fraction, mut ess_particles, mut error) = (0.0, 0.0, 0.0);
        for c in &self.clouds {
            let log_w = c.scene.log_likelihoods(model, &c.scan);
            let fraction = ess_fraction_from_log_weights(&log_w)?;
            ess_fraction += fraction;
            ess_particles += fraction * log_w.len() as f64;
            let w = normalized_weights_from_log(&log_w)?;
            let (mx, my) = weighted_mean_position(c.scene.particles(), &w);
            let truth = c.scene.truth();
            error += libm::hypot(mx - truth.x, my - truth.y);
        }
        let n = self.clouds.len() as f64;
        Ok((ess_fraction / n, ess_particles / n, error / n))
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
        let report = self.calibration(model)?;
        let (fraction, ess_particles, posterior_error) = self.downstream(model)?;
        Ok(RowEval {
            claimed_sigma_hit,
            report,
            ess_percent: 100.0 * fraction,
            ess_particles,
            posterior_error,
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
    /// Posterior error (m).
    pub posterior_error: f64,
}

/// The default sweep: 1 cm to 30 cm in 1 cm steps.
pub fn default_sweep_sigmas() -> Vec<f64> {
    (1..=30).map(|cm| cm as f64 / 100.0).collect()
}

/// One computed row of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct ClinicRowResult {
    /// Which row.
    pub row: ClinicRow,
    /// The model the row grades.
    pub model: RowModel,
    /// Its numbers.
    pub eval: RowEval,
}

/// Exercise 6: the likelihood field graded by PIT on the same held-out readings.
#[derive(Debug, Clone, PartialEq)]
pub struct LikelihoodFieldGrade {
    /// The model graded.
    pub model: LikelihoodField,
    /// Its calibration report.
    pub report: CalibrationReport,
    /// Bins whose count exceeds the uniform expectation by more than three standard deviations.
    pub bulges: Vec<usize>,
}

/// Exercise 6's likelihood field: z_hit (a proportion of the mixture).
pub const LF_Z_HIT: f64 = 0.9;
/// Exercise 6's likelihood field: z_rand; its width is the true sensor's 0.11 m.
pub const LF_Z_RAND: f64 = 0.1;

/// Everything one clinic run computes.
#[derive(Debug, Clone, PartialEq)]
pub struct ClinicResult {
    /// The configuration.
    pub config: ClinicConfig,
    /// The rows, in the chapter's order.
    pub rows: Vec<ClinicRowResult>,
    /// EM's fit and its log-likelihood trace.
    pub em: EmFit,
    /// The width-only fit on the held-out readings (as a scale of the hand-tuned sigma_hit).
    pub best_width: TemperatureFit,
    /// Temperature fitted on validation by NLL.
    pub temperature_nll: TemperatureFit,
    /// Temperature fitted on validation by ECE.
    pub temperature_ece: TemperatureFit,
    /// Mean distance from each cloud's prior mean to the truth (m).
    pub prior_error: f64,
    /// Coverage of the hand-tuned model's central 50% interval.
    pub hand_tuned_half_coverage: f64,
    /// The sweep at 1, 3 and 11 cm (for the claims); the full sweep is [`ClinicScene::sweep`].
    pub sweep_points: Vec<SweepPoint>,
    /// Exercise 6.
    pub likelihood_field: LikelihoodFieldGrade,
}

impl ClinicResult {
    /// The row `row`.
    pub fn row(&self, row: ClinicRow) -> &ClinicRowResult {
        // Every run fills every row in ALL's order.
        let index = ClinicRow::ALL.iter().position(|&r| r == row).unwrap_or(0);
        &self.rows[index]
    }
}

/// Runs the whole clinic on a freshly built scene.
pub fn run_clinic(config: &ClinicConfig) -> Result<ClinicResult> {
    let scene = ClinicScene::build(config)?;
    run_clinic_on(&scene)
}

/// Runs the whole clinic on a scene already built (the widget keeps its scene).
pub fn run_clinic_on(scene: &ClinicScene) -> Result<ClinicResult> {
    let config = &scene.config;
    let hand = config.hand_tuned;
    let seed = scene.pit_seed;
    let em = learn_intrinsic_parameters(&scene.train, &hand, config.em_iterations)
        .context(|| "the clinic's EM fit")?;
    let best_width = fit_temperature(
        &hand,
        &scene.evaluation,
        TemperatureObjective::HeldOutNll,
        seed,
    )
    .context(|| "the clinic's width-only fit")?;
    let temperature_nll = fit_temperature(
        &hand,
        &scene.validation,
        TemperatureObjective::HeldOutNll,
        seed,
    )
    .context(|| "the clinic's temperature fit by NLL")?;
    let temperature_ece =
        fit_temperature(&hand, &scene.validation, TemperatureObjective::Ece, seed)
            .context(|| "the clinic's temperature fit by ECE")?;

    let baked = config.true_sensor.baked();
    let learned = baked.model();

    let mut rows = Vec::with_capacity(ClinicRow::ALL.len());
    for row in ClinicRow::ALL {
        let model = match row {
            ClinicRow::HandTuned => RowModel::Beam(hand),
            ClinicRow::Em => RowModel::Beam(em.model),
            ClinicRow::BestNllWidth => RowModel::Beam(hand.scaled(best_width.scale)),
            ClinicRow::TemperatureNll => RowModel::Beam(hand.scaled(temperature_nll.scale)),
            ClinicRow::TemperatureEce => RowModel::Beam(hand.scaled(temperature_ece.scale)),
            ClinicRow::Learned => RowModel::Learned(learned.clone()),
            ClinicRow::LearnedTemperature => {
                RowModel::Learned(learned.scaled(baked_temperature(baked)))
            }
            ClinicRow::TrueSensor => RowModel::Sensor(config.true_sensor),
        };
        let eval = scene
            .evaluate(&model, model.claimed_sigma_hit(&scene.evaluation))
            .context(|| alloc::format!("clinic row '{}'", row.id()))?;
        rows.push(ClinicRowResult { row, model, eval });
    }

    let lf_model = LikelihoodField::new(
        LF_Z_HIT,
        LF_Z_RAND,
        BOOK_TRUE_SENSOR.sigma_hit(),
        config.true_sensor.max_range(),
    )?;
    let lf_report = scene.calibration(&lf_model)?;
    let expected = lf_report.n as f64 / N_BINS as f64;
    let bulges = (0..N_BINS)
        .filter(|&b| lf_report.pit_histogram[b] as f64 > expected + 3.0 * libm::sqrt(expected))
        .collect();

    Ok(ClinicResult {
        config: config.clone(),
        rows,
        em,
        best_width,
        temperature_nll,
        temperature_ece,
        prior_error: scene.prior_error(),
        hand_tuned_half_coverage: scene.central_coverage(&hand, 0.5)?,
        sweep_points: scene.sweep(&[0.01, 0.03, 0.11])?,
        likelihood_field: LikelihoodFieldGrade {
            model: lf_model,
            report: lf_report,
            bulges,
        },
    })
}
