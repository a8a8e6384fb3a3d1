//! The clinic benchmark ("Putting it together"): the chapter's table, computed.
//!
//! One pure computation serves `cargo run --example clinic` and the Calibration Clinic
//! widget. [`ClinicScene::build`] does the slow part once (sampling readings, ray casting
//! every particle's expected ranges); [`ClinicScene::evaluate`] re-scores any sensor model on
//! that cached scene without casting a ray, which is what a slider move calls.
//!
//! The constants the chapter leaves open are fixed in [`ClinicConfig::book`] and listed
//! in the README; they were chosen before any result was seen and are not tuned.

use alloc::string::String;
use alloc::vec::Vec;

use crate::calib::{calibrate, randomized_pit, CalibrationReport, ObservationModel, N_BINS};
use crate::em::{learn_intrinsic_parameters, EmFit};
use crate::error::{Error, Result};
use crate::json::JsonWriter;
use crate::rng::Rng;
use crate::temperature::{fit_temperature, ScaleFamily, TemperatureFit, TemperatureObjective};
use crate::tempering::{ess_fraction_from_log_weights, normalized_weights_from_log};
use crate::weights::{baked_temperature, BakedSensor};
use crate::world::{
    apartment, beam_angles, sample_free_pose, LikelihoodField, OccGrid, Scene, Se2,
};
use crate::{sample_splits, BeamModel, LearnedBeamModel, RangeDependentSensor, RangeSensor};

/// The seed of the book's table. Chapter 25, so 25.
pub const BOOK_SEED: u64 = 25;

/// Relative tolerance for a claim the chapter states as "about X": |ours - X| <= 20% of |X|.
pub const ABOUT_REL_TOL: f64 = 0.20;

/// Steps of EM's mean log-likelihood smaller than this in magnitude are floating-point
/// rounding of the mean over thousands of readings, not decreases.
pub const EM_ROUNDING: f64 = 1e-12;

/// The chapter's true sensor: sigma_hit 0.11 m and z_short 0.08 are the chapter's; z_hit
/// 0.82, z_max 0.04, z_rand 0.06 and lambda_short 1 / m are ours (README).
pub const BOOK_TRUE_SENSOR: BeamModel = BeamModel {
    z_hit: 0.82,
    z_short: 0.08,
    z_max: 0.04,
    z_rand: 0.06,
    sigma_hit: 0.11,
    lambda_short: 1.0,
    max_range: 8.0,
};

/// The engineer's Tuesday-afternoon model: the datasheet's 5 cm, a small dropout spike, a
/// thin floor, no z_short.
pub const BOOK_HAND_TUNED: BeamModel = BeamModel {
    z_hit: 0.92,
    z_short: 0.0,
    z_max: 0.03,
    z_rand: 0.05,
    sigma_hit: 0.05,
    lambda_short: 1.0,
    max_range: 8.0,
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
            ClinicSensor::Beam(m) => m.max_range,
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
            fn beam_score(&self, z: f64, z_star: f64) -> crate::calib::BeamScore {
                match self { $($variant(m) => m.beam_score(z, z_star)),+ }
            }
            fn beam_scores(&self, eval: &[(f64, f64)], out: &mut [crate::calib::BeamScore]) {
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
        let mut beams = alloc::vec![self.hand_tuned];
        if let ClinicSensor::Beam(m) = self.true_sensor {
            beams.push(m);
        }
        for sensor in &beams {
            BeamModel::new(
                sensor.z_hit,
                sensor.z_short,
                sensor.z_max,
                sensor.z_rand,
                sensor.sigma_hit,
                sensor.lambda_short,
                sensor.max_range,
            )?;
        }
        crate::error::check_range("cloud_offset", self.cloud_offset, 0.0, 5.0)?;
        crate::error::check_range("cloud_sigma_xy", self.cloud_sigma_xy, 0.0, 5.0)?;
        crate::error::check_range("cloud_sigma_theta", self.cloud_sigma_theta, 0.0, 3.2)?;
        crate::error::check_range("clearance", self.clearance, 0.0, 1.0)?;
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
                "'{id}' is not a row; the rows are hand_tuned, em, best_nll_width, temperature_nll, temperature_ece, learned, learned_temperature, true_sensor"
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
            RowModel::Beam(m) | RowModel::Sensor(ClinicSensor::Beam(m)) => m.sigma_hit,
            RowModel::Learned(m) => mean_over(&|z_star| m.beam_at(z_star).sigma_hit),
            RowModel::Sensor(ClinicSensor::RangeDependent(m)) => {
                mean_over(&|z_star| m.at(z_star).sigma_hit)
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
        crate::error::check_range("sigma_hit", sigma_hit, 0.001, 2.0)?;
        Ok(BeamModel {
            sigma_hit,
            ..self.config.hand_tuned
        })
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
            let (mut mx, mut my) = (0.0, 0.0);
            for (p, wi) in c.scene.particles().iter().zip(&w) {
                mx += wi * p.x;
                my += wi * p.y;
            }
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
        crate::error::check_range("level", level, 0.0, 1.0)?;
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
    let em = learn_intrinsic_parameters(&scene.train, &hand, config.em_iterations)?;
    let best_width = fit_temperature(
        &hand,
        &scene.evaluation,
        TemperatureObjective::HeldOutNll,
        seed,
    )?;
    let temperature_nll = fit_temperature(
        &hand,
        &scene.validation,
        TemperatureObjective::HeldOutNll,
        seed,
    )?;
    let temperature_ece =
        fit_temperature(&hand, &scene.validation, TemperatureObjective::Ece, seed)?;

    let baked = config.true_sensor.baked();
    let learned = LearnedBeamModel::baked(baked);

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
        let eval = scene.evaluate(&model, model.claimed_sigma_hit(&scene.evaluation))?;
        rows.push(ClinicRowResult { row, model, eval });
    }

    let lf_model = LikelihoodField::new(
        LF_Z_HIT,
        LF_Z_RAND,
        BOOK_TRUE_SENSOR.sigma_hit,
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

/// One quantitative claim of the chapter, checked against one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// Stable identifier.
    pub id: &'static str,
    /// The claim, in our words.
    pub text: &'static str,
    /// What the chapter says (its figure or its inequality).
    pub book: &'static str,
    /// Our figure for it.
    pub ours: f64,
    /// Whether it holds in this run.
    pub pass: bool,
}

fn about(ours: f64, book: f64) -> bool {
    (ours - book).abs() <= ABOUT_REL_TOL * book.abs()
}

/// Every claim checked on `r`: the chapter's own claims when `r` ran the chapter's sensor,
/// and the learned model's claims on every sensor.
pub fn claims(r: &ClinicResult) -> Vec<Claim> {
    let mut out = if r.config.is_book_sensor() {
        chapter_claims(r)
    } else {
        Vec::new()
    };
    out.extend(learned_claims(r));
    out
}

/// How close to the true sensor's ECE "calibrated" means for the learned model (fixed
/// before any model was trained).
pub const LEARNED_ECE_MARGIN: f64 = 0.01;

/// The learned model's claims: the chapter's closing point (the largest improvement comes
/// from the model family: the learned NLL is below EM's), and that it beats every
/// constant-parameter row while staying calibrated.
pub fn learned_claims(r: &ClinicResult) -> Vec<Claim> {
    use ClinicRow::*;
    let e = |row| &r.row(row).eval;
    let nll = |row| e(row).report.mean_nll;
    let constant = [HandTuned, Em, BestNllWidth, TemperatureNll, TemperatureEce];
    let best_constant = constant
        .iter()
        .map(|&o| nll(o))
        .fold(f64::INFINITY, f64::min);
    let mut out = Vec::new();
    let ids = [
        (
            Learned,
            [
                "learned_beats_em",
                "learned_beats_constant",
                "learned_calibrated",
            ],
        ),
        (
            LearnedTemperature,
            [
                "learned_temperature_beats_em",
                "learned_temperature_beats_constant",
                "learned_temperature_calibrated",
            ],
        ),
    ];
    for (row, [beats_em, beats_constant, calibrated]) in ids {
        let margin = nll(row) - nll(Em);
        out.push(Claim {
            id: beats_em,
            text: "the learned model's NLL is below EM's (margin): the family matters most",
            book: "< 0",
            ours: margin,
            pass: margin < 0.0,
        });
        let margin = nll(row) - best_constant;
        out.push(Claim {
            id: beats_constant,
            text: "the learned model's NLL is below every constant-parameter row's (margin)",
            book: "< 0",
            ours: margin,
            pass: margin < 0.0,
        });
        let gap = e(row).report.ece - e(TrueSensor).report.ece;
        out.push(Claim {
            id: calibrated,
            text: "the learned model's ECE minus the true sensor's",
            book: "<= 0.01",
            ours: gap,
            pass: gap <= LEARNED_ECE_MARGIN,
        });
    }
    out
}

/// The chapter's quantitative claims about its clinic, checked on `r`.
pub fn chapter_claims(r: &ClinicResult) -> Vec<Claim> {
    use ClinicRow::*;
    let e = |row| &r.row(row).eval;
    let fitted = [Em, BestNllWidth, TemperatureNll, TemperatureEce];
    let min_other = |row: ClinicRow, f: &dyn Fn(&RowEval) -> f64| {
        fitted
            .iter()
            .filter(|&&o| o != row)
            .map(|&o| f(e(o)))
            .fold(f64::INFINITY, f64::min)
    };
    let max_other = |row: ClinicRow, f: &dyn Fn(&RowEval) -> f64| {
        fitted
            .iter()
            .filter(|&&o| o != row)
            .map(|&o| f(e(o)))
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let nll = |v: &RowEval| v.report.mean_nll;
    let ece = |v: &RowEval| v.report.ece;
    let ess = |v: &RowEval| v.ess_percent;
    let err = |v: &RowEval| v.posterior_error;

    let hand = e(HandTuned);
    let emr = e(Em);
    let cal = e(TemperatureEce);
    let truth = e(TrueSensor);
    let trace = &r.em.mean_log_likelihood;
    let ll_start = trace.first().copied().unwrap_or(f64::NAN);
    let ll_end = trace.last().copied().unwrap_or(f64::NAN);
    let min_step = trace
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    let max_fitted_ece = fitted
        .iter()
        .map(|&o| ece(e(o)))
        .fold(f64::NEG_INFINITY, f64::max);
    let all_min_nll_other = ClinicRow::ALL
        .iter()
        .filter(|&&o| o != TrueSensor && o.book().is_some())
        .map(|&o| nll(e(o)))
        .fold(f64::INFINITY, f64::min);
    let evals = [r.temperature_nll.evaluations, r.temperature_ece.evaluations];
    let mean_evals = (evals[0] + evals[1]) as f64 / 2.0;
    let sweep_at = |sigma: f64| {
        r.sweep_points
            .iter()
            .find(|p| (p.sigma_hit - sigma).abs() < 1e-12)
    };
    let (s1, s3, s11) = (sweep_at(0.01), sweep_at(0.03), sweep_at(0.11));
    let nan = f64::NAN;
    // The chapter's "a third of the correction": the error the scan removed, as a fraction
    // of the prior error (its own figures: (0.424 - 0.292) / 0.424 = 0.31).
    let correction = (r.prior_error - hand.posterior_error) / r.prior_error;

    let mut out = Vec::new();
    let mut claim = |id, text, book, ours: f64, pass: bool| {
        out.push(Claim {
            id,
            text,
            book,
            ours,
            pass: pass && ours.is_finite(),
        })
    };
    claim(
        "hand_ece",
        "hand-tuned ECE at sigma_hit = 5 cm",
        "about 0.107",
        hand.report.ece,
        about(hand.report.ece, 0.107),
    );
    claim(
        "hand_chi2",
        "hand-tuned PIT chi2 on 14 d.o.f.",
        "over 1400",
        hand.report.pit_chi2,
        hand.report.pit_chi2 > 1400.0,
    );
    claim(
        "hand_half_interval",
        "hand-tuned 50% interval covers closer to 30% than to 50%",
        "about 0.30",
        r.hand_tuned_half_coverage,
        (r.hand_tuned_half_coverage - 0.30).abs() < (r.hand_tuned_half_coverage - 0.50).abs(),
    );
    claim(
        "em_ll_start",
        "EM mean log-likelihood at the hand-tuned start (nats/beam)",
        "about -0.923",
        ll_start,
        about(ll_start, -0.923),
    );
    claim(
        "em_ll_end",
        "EM mean log-likelihood after 40 iterations",
        "about -0.224",
        ll_end,
        about(ll_end, -0.224),
    );
    // A step of -1e-16 at convergence is the rounding of a 4000-term sum, not a decrease.
    claim(
        "em_monotone",
        "EM's mean log-likelihood never decreases (smallest step; > -1e-12 is rounding)",
        ">= 0",
        min_step,
        min_step >= -EM_ROUNDING,
    );
    claim(
        "em_sigma_hit",
        "EM moves sigma_hit from 0.050 m to",
        "about 0.112 m",
        r.em.model.sigma_hit,
        about(r.em.model.sigma_hit, 0.112),
    );
    claim(
        "em_z_rand",
        "EM inflates z_rand from 0.05 to",
        "about 0.142",
        r.em.model.z_rand,
        about(r.em.model.z_rand, 0.142),
    );
    claim(
        "em_z_short_zero",
        "EM leaves z_short at exactly 0 (zero-weight trap)",
        "0 exactly",
        r.em.model.z_short,
        r.em.model.z_short == 0.0,
    );
    claim(
        "em_ece",
        "EM ECE",
        "about 0.029",
        emr.report.ece,
        about(emr.report.ece, 0.029),
    );
    claim(
        "true_ece",
        "true sensor ECE",
        "about 0.021",
        truth.report.ece,
        about(truth.report.ece, 0.021),
    );
    claim(
        "em_miscalibrated",
        "EM ECE exceeds the true sensor's (difference)",
        "> 0",
        emr.report.ece - truth.report.ece,
        emr.report.ece > truth.report.ece,
    );
    claim(
        "em_best_nll",
        "EM has the lowest NLL of the fitted rows (margin)",
        "< 0",
        nll(emr) - min_other(Em, &nll),
        nll(emr) < min_other(Em, &nll),
    );
    claim(
        "cal_lowest_ece",
        "calibration-fitted temperature has the lowest ECE of the fitted rows (margin)",
        "< 0",
        ece(cal) - min_other(TemperatureEce, &ece),
        ece(cal) < min_other(TemperatureEce, &ece),
    );
    claim(
        "cal_largest_ess",
        "calibration-fitted temperature has the largest ESS of the fitted rows (margin, %)",
        "> 0",
        ess(cal) - max_other(TemperatureEce, &ess),
        ess(cal) > max_other(TemperatureEce, &ess),
    );
    claim("cal_lowest_error", "calibration-fitted temperature has the lowest posterior error of the fitted rows (margin, m)", "< 0", err(cal) - min_other(TemperatureEce, &err), err(cal) < min_other(TemperatureEce, &err));
    claim(
        "nll_gap",
        "calibrated model's NLL is worse than EM's by",
        "about 0.09 nats",
        nll(cal) - nll(emr),
        about(nll(cal) - nll(emr), 0.09),
    );
    claim(
        "cal_ess_gain",
        "calibrated model's ESS relative to EM's",
        "about 1.60 (60% larger)",
        ess(cal) / ess(emr),
        about(ess(cal) / ess(emr), 1.60),
    );
    claim(
        "cal_error_gain",
        "calibrated model's posterior error is lower than EM's by the fraction",
        "about 0.05",
        1.0 - err(cal) / err(emr),
        about(1.0 - err(cal) / err(emr), 0.05),
    );
    claim(
        "true_lowest_nll",
        "the true sensor's NLL is the lowest of all rows (margin)",
        "< 0",
        nll(truth) - all_min_nll_other,
        nll(truth) < all_min_nll_other,
    );
    claim(
        "hand_ece_ratio",
        "hand-tuned ECE over the largest fitted ECE",
        "about 4.5",
        ece(hand) / max_fitted_ece,
        about(ece(hand) / max_fitted_ece, 4.5),
    );
    claim(
        "hand_correction",
        "hand-tuned update removes this fraction of the prior error",
        "about 1/3",
        correction,
        about(correction, 1.0 / 3.0),
    );
    claim(
        "prior_error",
        "prior error of the clouds (m)",
        "about 0.424",
        r.prior_error,
        about(r.prior_error, 0.424),
    );
    claim(
        "temp_evaluations",
        "objective evaluations per temperature fit",
        "about 50",
        mean_evals,
        about(mean_evals, 50.0),
    );
    let ess3 = s3.map_or(nan, |p| p.ess_particles);
    claim(
        "sweep_3cm_one_particle",
        "ESS of a 150-particle cloud at sigma_hit = 3 cm (particles)",
        "about 1",
        ess3,
        about(ess3, 1.0),
    );
    let collapse = match (s1, s11) {
        (Some(a), Some(b)) => a.ess_percent / b.ess_percent,
        _ => nan,
    };
    claim(
        "sweep_ess_collapses",
        "ESS at 1 cm relative to 11 cm",
        "< 1",
        collapse,
        collapse < 1.0,
    );
    let rise = match (s1, s11) {
        (Some(a), Some(b)) => a.posterior_error - b.posterior_error,
        _ => nan,
    };
    claim(
        "sweep_error_rises",
        "posterior error at 1 cm minus at 11 cm (m)",
        "> 0",
        rise,
        rise > 0.0,
    );
    out
}

/// A claim's record over many seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct ClaimStats {
    /// The claim's identifier.
    pub id: &'static str,
    /// Mean of our figure over the seeds.
    pub mean: f64,
    /// Sample standard deviation of our figure.
    pub sd: f64,
    /// Seeds on which the claim holds.
    pub holds: usize,
    /// Seeds run.
    pub seeds: usize,
}

/// Aggregates `claims` over several runs (one per seed).
pub fn claim_stats(per_seed: &[Vec<Claim>]) -> Vec<ClaimStats> {
    let Some(first) = per_seed.first() else {
        return Vec::new();
    };
    first
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let values: Vec<f64> = per_seed.iter().map(|cs| cs[i].ours).collect();
            let n = values.len() as f64;
            let mean = values.iter().sum::<f64>() / n;
            let var = if values.len() > 1 {
                values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0)
            } else {
                0.0
            };
            ClaimStats {
                id: c.id,
                mean,
                sd: libm::sqrt(var),
                holds: per_seed.iter().filter(|cs| cs[i].pass).count(),
                seeds: per_seed.len(),
            }
        })
        .collect()
}

/// The seeds of the robustness check: 1 to `n`.
pub fn robustness_seeds(n: usize) -> Vec<u64> {
    (1..=n as u64).collect()
}

fn write_model(w: &mut JsonWriter, key: &str, m: &BeamModel) {
    w.key(key).begin_object();
    w.field_number("z_hit", m.z_hit)
        .field_number("z_short", m.z_short)
        .field_number("z_max", m.z_max)
        .field_number("z_rand", m.z_rand)
        .field_number("sigma_hit", m.sigma_hit)
        .field_number("lambda_short", m.lambda_short)
        .field_number("max_range", m.max_range);
    w.end_object();
}

fn write_row_model(w: &mut JsonWriter, m: &RowModel) {
    match m {
        RowModel::Beam(b) | RowModel::Sensor(ClinicSensor::Beam(b)) => write_model(w, "model", b),
        RowModel::Learned(l) => {
            w.key("model").begin_object();
            w.field_string("kind", "learned_beam_net")
                .field_integer("hidden", l.net.hidden() as u64)
                .field_number("lambda_short", l.lambda_short)
                .field_number("scale", l.scale);
            w.end_object();
        }
        RowModel::Sensor(ClinicSensor::RangeDependent(_)) => {
            w.key("model").begin_object();
            w.field_string("kind", "range_dependent_lidar");
            w.end_object();
        }
    }
}

fn write_report(w: &mut JsonWriter, r: &CalibrationReport) {
    w.field_number("nll", r.mean_nll)
        .field_number("ece", r.ece)
        .field_number("max_calibration_error", r.max_calibration_error)
        .field_number("pit_chi2", r.pit_chi2)
        .field_integer("n", r.n as u64);
    w.key("pit_histogram").begin_array();
    for &c in &r.pit_histogram {
        w.integer(c as u64);
    }
    w.end_array();
    w.key("reliability").begin_array();
    for b in &r.bins {
        w.begin_array()
            .number(b.nominal)
            .number(b.empirical)
            .end_array();
    }
    w.end_array();
}

fn write_fit(w: &mut JsonWriter, key: &str, f: &TemperatureFit) {
    w.key(key).begin_object();
    w.field_number("scale", f.scale)
        .field_number("objective", f.objective)
        .field_integer("evaluations", f.evaluations as u64);
    w.end_object();
}

fn write_sweep_point(w: &mut JsonWriter, p: &SweepPoint) {
    w.begin_object()
        .field_number("sigma_hit", p.sigma_hit)
        .field_number("ece", p.ece)
        .field_number("pit_chi2", p.pit_chi2)
        .field_number("nll", p.mean_nll)
        .field_number("ess_percent", p.ess_percent)
        .field_number("ess_particles", p.ess_particles)
        .field_number("posterior_error", p.posterior_error)
        .end_object();
}

fn write_claims(w: &mut JsonWriter, claims: &[Claim]) {
    w.key("claims").begin_array();
    for c in claims {
        w.begin_object()
            .field_string("id", c.id)
            .field_string("text", c.text)
            .field_string("book", c.book)
            .field_number("ours", c.ours)
            .field_bool("pass", c.pass)
            .end_object();
    }
    w.end_array();
}

impl ClinicResult {
    /// This run as JSON (schema `inloop-clinic-run-v1`, documented in the README).
    pub fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field_string("schema", "inloop-clinic-run-v1")
            .field_integer("seed", self.config.seed)
            .field_string("sensor", self.config.true_sensor.id());
        w.field_number("prior_error", self.prior_error);
        w.field_number("hand_tuned_half_coverage", self.hand_tuned_half_coverage);
        w.key("rows").begin_array();
        for r in &self.rows {
            let book = r.row.book();
            w.begin_object()
                .field_string("id", r.row.id())
                .field_string("label", r.row.label())
                .field_number("claimed_sigma_hit", r.eval.claimed_sigma_hit)
                .field_number("ess_percent", r.eval.ess_percent)
                .field_number("ess_particles", r.eval.ess_particles)
                .field_number("posterior_error", r.eval.posterior_error);
            write_report(w, &r.eval.report);
            write_row_model(w, &r.model);
            w.key("book");
            match book {
                Some(book) => {
                    w.begin_object();
                    w.field_number("sigma_hit", book.sigma_hit)
                        .field_number("nll", book.nll)
                        .field_number("ece", book.ece)
                        .field_number("ess_percent", book.ess_percent)
                        .field_number("posterior_error", book.posterior_error);
                    w.end_object();
                }
                None => {
                    w.null();
                }
            }
            w.end_object();
        }
        w.end_array();
        w.key("em").begin_object();
        w.field_numbers("mean_log_likelihood", &self.em.mean_log_likelihood);
        write_model(w, "initial", &self.config.hand_tuned);
        write_model(w, "fitted", &self.em.model);
        w.end_object();
        w.key("temperature").begin_object();
        write_fit(w, "best_width", &self.best_width);
        write_fit(w, "nll", &self.temperature_nll);
        write_fit(w, "ece", &self.temperature_ece);
        w.end_object();
        w.key("likelihood_field").begin_object();
        let lf = &self.likelihood_field;
        w.field_number("z_hit", lf.model.z_hit)
            .field_number("z_rand", lf.model.z_rand)
            .field_number("sigma_hit", lf.model.sigma_hit);
        write_report(w, &lf.report);
        w.key("bulges").begin_array();
        for &b in &lf.bulges {
            w.integer(b as u64);
        }
        w.end_array();
        w.end_object();
        write_claims(w, &claims(self));
        w.end_object();
    }

    /// This run alone as a JSON document.
    pub fn to_json(&self) -> String {
        let mut w = JsonWriter::new();
        self.write_json(&mut w);
        w.finish()
    }
}

/// Runs the clinic on the robustness seeds 1 to `n` and aggregates every claim.
pub fn claims_over_seeds(config: &ClinicConfig, n: usize) -> Result<Vec<ClaimStats>> {
    let per_seed = robustness_seeds(n)
        .into_iter()
        .map(|seed| run_clinic(&config.with_seed(seed)).map(|r| claims(&r)))
        .collect::<Result<Vec<_>>>()?;
    Ok(claim_stats(&per_seed))
}

fn write_claim_stats(w: &mut JsonWriter, key: &str, count: usize, stats: &[ClaimStats]) {
    w.key(key).begin_object();
    w.field_integer("count", count as u64);
    w.key("claims").begin_array();
    for s in stats {
        w.begin_object()
            .field_string("id", s.id)
            .field_number("mean", s.mean)
            .field_number("sd", s.sd)
            .field_integer("holds", s.holds as u64)
            .field_integer("seeds", s.seeds as u64)
            .end_object();
    }
    w.end_array();
    w.end_object();
}

/// The full report the example prints with `--json` and the widget can reproduce: the
/// run on `config`, its full sweep and the claims over `extra_seeds` further seeds, then the
/// same clinic with the range-dependent LiDAR. Schema `inloop-clinic-v1` (README).
pub fn clinic_report_json(config: &ClinicConfig, extra_seeds: usize) -> Result<String> {
    let scene = ClinicScene::build(config)?;
    let book = run_clinic_on(&scene)?;
    let sweep = scene.sweep(&default_sweep_sigmas())?;
    let book_stats = claims_over_seeds(config, extra_seeds)?;
    let range_config = ClinicConfig {
        true_sensor: ClinicConfig::range_dependent().true_sensor,
        ..config.clone()
    };
    let range = run_clinic(&range_config)?;
    let range_stats = claims_over_seeds(&range_config, extra_seeds)?;

    let mut w = JsonWriter::new();
    w.begin_object().field_string("schema", "inloop-clinic-v1");
    w.key("book_run");
    book.write_json(&mut w);
    w.key("sweep").begin_array();
    for p in &sweep {
        write_sweep_point(&mut w, p);
    }
    w.end_array();
    write_claim_stats(&mut w, "seeds", extra_seeds, &book_stats);
    w.key("range_dependent_run");
    range.write_json(&mut w);
    write_claim_stats(&mut w, "range_dependent_seeds", extra_seeds, &range_stats);
    w.end_object();
    Ok(w.finish())
}

/// The table as Markdown, ours beside the book's (in parentheses, for the chapter's own
/// sensor and rows), exactly as the README shows it.
pub fn markdown_table(r: &ClinicResult) -> String {
    use core::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| model | claimed σ_hit | held-out NLL | ECE | ESS after one update | posterior error |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    let show_book = r.config.is_book_sensor();
    for row in &r.rows {
        let e = &row.eval;
        let mut cells = [
            alloc::format!("{:.3} m", e.claimed_sigma_hit),
            alloc::format!("{:.3}", e.report.mean_nll),
            alloc::format!("{:.4}", e.report.ece),
            alloc::format!("{:.2}%", e.ess_percent),
            alloc::format!("{:.3} m", e.posterior_error),
        ];
        if let (true, Some(b)) = (show_book, row.row.book()) {
            let book = [
                alloc::format!(" (book {:.3})", b.sigma_hit),
                alloc::format!(" ({:.3})", b.nll),
                alloc::format!(" ({:.4})", b.ece),
                alloc::format!(" ({:.2}%)", b.ess_percent),
                alloc::format!(" ({:.3})", b.posterior_error),
            ];
            for (cell, b) in cells.iter_mut().zip(book) {
                cell.push_str(&b);
            }
        }
        let _ = writeln!(s, "| {} | {} |", row.row.label(), cells.join(" | "));
    }
    s
}

/// The claims report as Markdown: the book seed's verdict and the record over the seeds.
pub fn markdown_claims(seed: u64, book: &[Claim], stats: &[ClaimStats]) -> String {
    use core::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| claim | book | ours (seed {seed}) | verdict | over {} seeds |",
        stats.first().map_or(0, |x| x.seeds)
    );
    let _ = writeln!(s, "|---|---|---|---|---|");
    for (c, st) in book.iter().zip(stats) {
        let _ = writeln!(
            s,
            "| `{}` {} | {} | {:.4} | {} | {:.4} ± {:.4}, holds {}/{} |",
            c.id,
            c.text,
            c.book,
            c.ours,
            if c.pass { "PASS" } else { "**FAIL**" },
            st.mean,
            st.sd,
            st.holds,
            st.seeds
        );
    }
    s
}

/// The README's generated block: for the chapter's sensor and for the range-dependent
/// LiDAR, the table and the claims report on `config`'s seed and `extra_seeds` robustness
/// seeds, between markers a test compares against the README.
pub fn readme_block(config: &ClinicConfig, extra_seeds: usize) -> Result<String> {
    let mut s = String::from(README_BEGIN);
    let range_config = ClinicConfig {
        true_sensor: ClinicConfig::range_dependent().true_sensor,
        ..config.clone()
    };
    for (title, cfg) in [
        ("The chapter's sensor (book numbers in parentheses)", config),
        ("The range-dependent LiDAR (`RangeDependentSensor::lidar()`; the chapter prints no numbers for it)", &range_config),
    ] {
        let run = run_clinic(cfg)?;
        let stats = claims_over_seeds(cfg, extra_seeds)?;
        s.push_str("\n\n**");
        s.push_str(title);
        s.push_str("**\n\n");
        s.push_str(&markdown_table(&run));
        s.push('\n');
        s.push_str(&markdown_claims(cfg.seed, &claims(&run), &stats));
    }
    s.push('\n');
    s.push_str(README_END);
    Ok(s)
}

/// Marks the start of the README's generated block.
pub const README_BEGIN: &str =
    "<!-- clinic:begin — generated by `cargo run --release --example clinic -- --markdown`; do not edit -->";
/// Marks the end of the README's generated block.
pub const README_END: &str = "<!-- clinic:end -->";
