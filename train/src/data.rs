//! The two simulated sensors the baked models learn, and their data sets
//! (learn_observation_model, lines 1-8).

use inloop_core::{BeamModel, Rng};
use inloop_lab::world::{apartment, beam_angles};
use inloop_lab::{RangeDependentSensor, RangeSensor, BOOK_TRUE_SENSOR};

/// Which simulated sensor a model is learned from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SensorChoice {
    /// The clinic's true sensor, taken from `ClinicConfig::book()` so the clinic's
    /// constants have one source (sigma_hit 0.11 m, z_short 0.08).
    Clinic,
    /// core's documented range-dependent LiDAR, `RangeDependentSensor::lidar()`.
    RangeDependent,
}

impl SensorChoice {
    /// Both sensors, in the order the trainer processes them.
    pub const ALL: [SensorChoice; 2] = [SensorChoice::Clinic, SensorChoice::RangeDependent];

    /// The command-line name: `clinic` or `range`.
    pub fn name(self) -> &'static str {
        match self {
            SensorChoice::Clinic => "clinic",
            SensorChoice::RangeDependent => "range",
        }
    }

    /// Parses a command-line name.
    pub fn parse(name: &str) -> Option<SensorChoice> {
        SensorChoice::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The generated module's file name under lab/src/baked/.
    pub fn module_file(self) -> &'static str {
        match self {
            SensorChoice::Clinic => "clinic_sensor.rs",
            SensorChoice::RangeDependent => "range_sensor.rs",
        }
    }

    /// A one-line description of the sensor and its constants, for headers and logs.
    pub fn describe(self) -> String {
        match self {
            SensorChoice::Clinic => format!("the clinic's true sensor, {:?}", clinic_sensor()),
            SensorChoice::RangeDependent => {
                format!(
                    "the range-dependent LiDAR, {:?}",
                    RangeDependentSensor::lidar()
                )
            }
        }
    }

    /// The sensor's maximum range, metres.
    pub fn max_range(self) -> f64 {
        match self {
            SensorChoice::Clinic => clinic_sensor().max_range(),
            SensorChoice::RangeDependent => RangeDependentSensor::lidar().max_range(),
        }
    }
}

/// The clinic's true sensor (one source of truth: core's `BOOK_TRUE_SENSOR`, which
/// `ClinicConfig::book()` uses).
pub fn clinic_sensor() -> BeamModel {
    BOOK_TRUE_SENSOR
}

/// How a sensor's data set is drawn: poses in the Apartment, split by pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DataConfig {
    /// Poses whose readings train the net.
    pub train_poses: usize,
    /// Poses whose readings pick lambda_short and fit the temperature.
    pub validation_poses: usize,
    /// Poses whose readings are only ever graded.
    pub test_poses: usize,
    /// Beams per pose, evenly spaced over 360 degrees (core's `beam_angles`).
    pub beams_per_pose: usize,
    /// Minimum distance from any obstacle of a sampled pose, metres (the clinic's 0.3).
    pub clearance: f64,
    /// Seeds the poses and readings.
    pub seed: u64,
}

/// The three splits of one data set, (z*, z) pairs.
#[derive(Debug, Clone, PartialEq)]
pub struct Splits {
    /// D_train.
    pub train: Vec<(f64, f64)>,
    /// D_val.
    pub validation: Vec<(f64, f64)>,
    /// D_test.
    pub test: Vec<(f64, f64)>,
}

/// Draws the data set of learn_observation_model for `sensor`: each split from its
/// own poses (a fork of the seeded stream per split), so no pose contributes to two
/// splits and the splits' beams are independent given the map.
pub fn sample_splits<S: RangeSensor + ?Sized>(
    sensor: &S,
    max_range: f64,
    config: &DataConfig,
) -> Splits {
    let grid = apartment();
    let angles = beam_angles(config.beams_per_pose);
    let [train, validation, test] = inloop_lab::sample_splits(
        &grid,
        sensor,
        [
            config.train_poses,
            config.validation_poses,
            config.test_poses,
        ],
        &angles,
        max_range,
        config.clearance,
        &mut Rng::seed_from_u64(config.seed),
    );
    Splits {
        train,
        validation,
        test,
    }
}

/// [`sample_splits`] for one of the two sensors.
pub fn sample_sensor_splits(which: SensorChoice, config: &DataConfig) -> Splits {
    match which {
        SensorChoice::Clinic => sample_splits(&clinic_sensor(), which.max_range(), config),
        SensorChoice::RangeDependent => {
            sample_splits(&RangeDependentSensor::lidar(), which.max_range(), config)
        }
    }
}
