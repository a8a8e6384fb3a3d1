//! The two BeamNets the trainer baked into this crate as generated Rust source
//! (`./build.sh weights` rewrites `clinic_sensor.rs` and `range_sensor.rs`), loaded through
//! core's validating loader like any weights file; and the clinic claims' verdicts over
//! their distribution seeds (`distribution.rs`, rewritten by the `readme` example).

pub mod clinic_sensor;
// Generated as one line per claim (the `readme` example compares it byte for byte).
#[rustfmt::skip]
pub mod distribution;
pub mod range_sensor;

use inloop_core::weights::{load_weights, WeightsFile};
use inloop_core::LearnedBeamModel;

/// The two learned models baked into the crate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BakedSensor {
    /// Learned from the clinic's true sensor (sigma_hit 0.11 m, z_short 0.08;
    /// `BOOK_TRUE_SENSOR`, `ClinicConfig::book()`'s): [`clinic_sensor`].
    Clinic,
    /// Learned from the range-dependent LiDAR (`RangeDependentSensor::lidar()`),
    /// whose mixture changes with z*: [`range_sensor`].
    RangeDependent,
}

/// What the trainer recorded about a baked model (from its generated module).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BakedMetadata {
    /// Hidden width.
    pub hidden: usize,
    /// Maximum range, metres.
    pub max_range: f64,
    /// The fixed short-exponential rate, 1 / m.
    pub lambda_short: f64,
    /// The temperature fitted on validation (held-out NLL).
    pub temperature: f64,
    /// Mean NLL on the trainer's test split, no temperature.
    pub test_nll: f64,
    /// Mean NLL on the test split, temperature applied.
    pub test_nll_tempered: f64,
    /// ECE on the test split, no temperature.
    pub test_ece: f64,
    /// ECE on the test split, temperature applied.
    pub test_ece_tempered: f64,
    /// FNV-1a 64 checksum of the parameters.
    pub checksum: u64,
}

impl BakedSensor {
    /// Both baked models.
    pub const ALL: [BakedSensor; 2] = [BakedSensor::Clinic, BakedSensor::RangeDependent];

    /// The baked flat parameters.
    pub fn params(self) -> &'static [f64] {
        match self {
            BakedSensor::Clinic => clinic_sensor::PARAMS,
            BakedSensor::RangeDependent => range_sensor::PARAMS,
        }
    }

    /// Every model the trainer graded on its test split beside this one: (model, NLL, ECE).
    pub fn comparison(self) -> &'static [(&'static str, f64, f64)] {
        match self {
            BakedSensor::Clinic => clinic_sensor::COMPARISON,
            BakedSensor::RangeDependent => range_sensor::COMPARISON,
        }
    }

    /// The README's table of both comparisons, model by model (a test keeps the README's
    /// copy equal to it).
    pub fn comparison_markdown() -> alloc::string::String {
        use core::fmt::Write;
        let mut s = alloc::string::String::from(
            "| model | clinic sensor NLL / ECE | range-dependent LiDAR NLL / ECE |\n|---|---|---|\n",
        );
        let (clinic, range) = (
            BakedSensor::Clinic.comparison(),
            BakedSensor::RangeDependent.comparison(),
        );
        for &(name, nll, ece) in clinic {
            let other = range.iter().find(|r| r.0 == name);
            let range_cell = other.map_or(alloc::string::String::from("-"), |&(_, n, e)| {
                alloc::format!("{n:.4} / {e:.4}")
            });
            let _ = writeln!(s, "| {name} | {nll:.4} / {ece:.4} | {range_cell} |");
        }
        s
    }

    /// The trainer's record of this model.
    pub fn metadata(self) -> BakedMetadata {
        macro_rules! meta {
            ($m:ident) => {
                BakedMetadata {
                    hidden: $m::HIDDEN,
                    max_range: $m::MAX_RANGE,
                    lambda_short: $m::LAMBDA_SHORT,
                    temperature: $m::TEMPERATURE,
                    test_nll: $m::TEST_NLL,
                    test_nll_tempered: $m::TEST_NLL_TEMPERED,
                    test_ece: $m::TEST_ECE,
                    test_ece_tempered: $m::TEST_ECE_TEMPERED,
                    checksum: $m::CHECKSUM,
                }
            };
        }
        match self {
            BakedSensor::Clinic => meta!(clinic_sensor),
            BakedSensor::RangeDependent => meta!(range_sensor),
        }
    }
}

/// The fitted temperature of a baked model: `LearnedBeamModel::baked(which)
/// .scaled(baked_temperature(which))` is the calibrated model.
pub fn baked_temperature(which: BakedSensor) -> f64 {
    which.metadata().temperature
}

impl BakedSensor {
    /// The weights file of a baked model (what `inloop-train export` writes).
    pub fn weights_file(self) -> WeightsFile {
        let which = self;
        let meta = which.metadata();
        WeightsFile {
            hidden: meta.hidden,
            max_range: meta.max_range,
            lambda_short: meta.lambda_short,
            temperature: meta.temperature,
            params: which.params().to_vec(),
            checksum: meta.checksum,
        }
    }
}

impl BakedSensor {
    /// The baked learned model, without its temperature (`scale = 1`); apply
    /// [`baked_temperature`] with `ScaleFamily::scaled` for the calibrated one.
    ///
    /// The baked numbers are constants of this crate, not input: the tests check
    /// that both load through [`load_weights`] (shape, finiteness, checksum), so the
    /// `expect` below cannot fire in a build that passed them.
    pub fn model(self) -> LearnedBeamModel {
        load_weights(&self.weights_file())
            .expect("baked weights are validated by the weights tests")
            .unscaled()
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use inloop_core::checksum;

    #[test]
    fn both_baked_models_load_and_match_their_records() {
        for which in BakedSensor::ALL {
            let meta = which.metadata();
            assert_eq!(which.params().len(), 8 * meta.hidden + 5);
            assert_eq!(checksum(which.params()), meta.checksum);
            let model = which.model();
            assert_eq!(model.scale(), 1.0);
            assert_eq!(model.lambda_short(), meta.lambda_short);
            assert_eq!(model.net().to_flat(), which.params());
            let loaded = load_weights(&which.weights_file()).unwrap();
            assert_eq!(loaded.scale(), baked_temperature(which));
            // A temperature is a small correction to a model trained by a proper score.
            assert!((0.8..1.25).contains(&meta.temperature), "{meta:?}");
        }
    }

    #[test]
    fn the_baked_file_reports_a_damaged_copy() {
        let mut short = BakedSensor::Clinic.weights_file();
        short.params.pop();
        let e = alloc::string::ToString::to_string(&load_weights(&short).unwrap_err());
        assert!(e.contains("516 values where 517 are needed"), "{e}");
    }
}
