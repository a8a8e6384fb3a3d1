//! What defines one clinic run: the chapter's two sensor models, the sensor that makes the
//! readings, and `ClinicConfig` with the constants the chapter leaves open.

use crate::baked::BakedSensor;
use crate::book::{BOOK_HAND_TUNED, BOOK_SEED, BOOK_TRUE_SENSOR};
use crate::sensor::{RangeDependentSensor, RangeSensor};
use inloop_core::error::{Error, Result};
use inloop_core::BeamModel;
use inloop_core::Rng;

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
