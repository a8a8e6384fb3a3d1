//! The rows of the chapter's table: their names, the chapter's printed numbers, and the
//! model each row grades.

use alloc::vec::Vec;

use super::config::ClinicSensor;

use inloop_core::error::{Error, Result};
use inloop_core::ObservationModel;
use inloop_core::{BeamModel, LearnedBeamModel};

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
            fn beam_log_densities(&self, eval: &[(f64, f64)], out: &mut [f64]) {
                match self { $($variant(m) => m.beam_log_densities(eval, out)),+ }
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
