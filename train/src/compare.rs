//! The learned model against every constant-parameter model, on the same test split.
//!
//! The chapter's case for the learned model: the hand-tuned beam model claims one
//! sigma_hit for every range, "which is false on every real LiDAR". For a sensor
//! whose mixture really varies with z*, a net that makes the mixture a function of
//! z* should beat every constant mixture on held-out NLL while staying calibrated.

use inloop_core::{
    calibrate, fit_temperature, learn_intrinsic_parameters, BeamModel, BeamParams,
    CalibrationReport, ObservationModel, Rng, ScaleFamily, TemperatureObjective,
};
use inloop_lab::{ClinicConfig, RangeDependentSensor};

use crate::data::{clinic_sensor, SensorChoice};
use crate::error::{TrainError, TrainResult};
use crate::learn::Learned;

/// EM iterations for the EM baselines (the chapter runs forty; more cannot hurt a
/// baseline, and EM's log-likelihood never decreases).
pub const EM_ITERATIONS: usize = 100;

/// One model's grades on the test split.
#[derive(Debug, Clone, PartialEq)]
pub struct ComparisonRow {
    /// What the model is.
    pub name: String,
    /// Its sigma_hit (constant models) or a description (learned).
    pub sigma_hit: String,
    /// Temperature applied (1 = none).
    pub scale: f64,
    /// The calibration report on the test split.
    pub report: CalibrationReport,
    /// Whether the model has constant mixture parameters (a baseline the learned
    /// model must beat) rather than being the learned model or the truth.
    pub constant_baseline: bool,
}

/// The engineer's Tuesday-afternoon model, from the clinic (sigma_hit 0.05 m, no
/// z_short, z_rand 0.05).
pub fn hand_tuned() -> BeamModel {
    ClinicConfig::book().hand_tuned
}

/// An EM start that gives every component a chance (EM cannot revive a weight
/// initialized at zero): equal weights, sigma_hit 0.1 m, lambda_short 1 / m.
pub fn full_family_start(max_range: f64) -> TrainResult<BeamModel> {
    Ok(BeamModel::new(
        BeamParams {
            z_hit: 0.25,
            z_short: 0.25,
            z_max: 0.25,
            z_rand: 0.25,
            sigma_hit: 0.1,
            lambda_short: 1.0,
        },
        max_range,
    )?)
}

/// Grades `learned` against the constant-parameter models (hand-tuned; EM from the
/// hand-tuned start; EM from the full-family start; each also with a temperature
/// fitted on validation) and the true sensor, all on the same test split with the
/// same PIT draws.
pub fn compare(learned: &Learned) -> TrainResult<Vec<ComparisonRow>> {
    let splits = &learned.splits;
    let config = &learned.config;
    let grade = |model: &dyn ObservationModel| -> TrainResult<CalibrationReport> {
        calibrate(
            model,
            &splits.test,
            &mut Rng::seed_from_u64(config.pit_seed),
        )
        .map_err(TrainError::from)
    };
    let temperature = |model: &BeamModel| -> TrainResult<f64> {
        fit_temperature(
            model,
            &splits.validation,
            TemperatureObjective::HeldOutNll,
            config.temperature_seed,
        )
        .map(|fit| fit.scale)
        .map_err(TrainError::from)
    };
    let mut rows = Vec::new();
    let constant =
        |name: &str, model: BeamModel, rows: &mut Vec<ComparisonRow>| -> TrainResult<()> {
            rows.push(ComparisonRow {
                name: name.to_string(),
                sigma_hit: format!("{:.3} m", model.sigma_hit()),
                scale: 1.0,
                report: grade(&model)?,
                constant_baseline: true,
            });
            let s = temperature(&model)?;
            let tempered = model.scaled(s);
            rows.push(ComparisonRow {
                name: format!("{name} + temperature"),
                sigma_hit: format!("{:.3} m", tempered.sigma_hit()),
                scale: s,
                report: grade(&tempered)?,
                constant_baseline: true,
            });
            Ok(())
        };
    let max_range = learned.which.max_range();
    let hand = hand_tuned().with_max_range(max_range)?;
    constant("hand-tuned", hand, &mut rows)?;
    let em_hand = learn_intrinsic_parameters(&splits.train, &hand, EM_ITERATIONS)?;
    constant("EM from hand-tuned", em_hand.model, &mut rows)?;
    let em_full =
        learn_intrinsic_parameters(&splits.train, &full_family_start(max_range)?, EM_ITERATIONS)?;
    constant("EM, full family", em_full.model, &mut rows)?;

    rows.push(ComparisonRow {
        name: "learned".into(),
        sigma_hit: "f(z*)".into(),
        scale: 1.0,
        report: learned.test_before.clone(),
        constant_baseline: false,
    });
    rows.push(ComparisonRow {
        name: "learned + temperature".into(),
        sigma_hit: "f(z*)".into(),
        scale: learned.temperature.scale,
        report: learned.test_after.clone(),
        constant_baseline: false,
    });
    let truth = match learned.which {
        SensorChoice::Clinic => grade(&clinic_sensor())?,
        SensorChoice::RangeDependent => grade(&RangeDependentSensor::lidar())?,
    };
    let truth_sigma = match learned.which {
        SensorChoice::Clinic => format!("{:.3} m", clinic_sensor().sigma_hit()),
        SensorChoice::RangeDependent => "0.02 + 0.015 z*".into(),
    };
    rows.push(ComparisonRow {
        name: "true sensor (unavailable in practice)".into(),
        sigma_hit: truth_sigma,
        scale: 1.0,
        report: truth,
        constant_baseline: false,
    });
    Ok(rows)
}

/// The comparison as a fixed-width text table.
pub fn format_table(rows: &[ComparisonRow]) -> String {
    let mut out = format!(
        "{:<40} {:>16} {:>8} {:>10} {:>8} {:>9}\n",
        "model (test split)", "sigma_hit", "scale", "NLL", "ECE", "PIT chi2"
    );
    for r in rows {
        out += &format!(
            "{:<40} {:>16} {:>8.4} {:>10.5} {:>8.4} {:>9.1}\n",
            r.name, r.sigma_hit, r.scale, r.report.mean_nll, r.report.ece, r.report.pit_chi2
        );
    }
    out
}

/// The range-dependent sensor's claim, checked: the learned model (with and without
/// temperature) has a lower test NLL than every constant baseline, and its ECE is
/// within `ece_margin` of the true sensor's. Returns one line per check.
pub fn check_claims(rows: &[ComparisonRow], ece_margin: f64) -> Vec<(String, bool)> {
    let best_constant = rows
        .iter()
        .filter(|r| r.constant_baseline)
        .min_by(|a, b| a.report.mean_nll.total_cmp(&b.report.mean_nll));
    let truth = rows.iter().find(|r| r.name.starts_with("true sensor"));
    let mut checks = Vec::new();
    for learned in rows.iter().filter(|r| r.name.starts_with("learned")) {
        if let Some(best) = best_constant {
            checks.push((
                format!(
                    "{}: test NLL {:.5} below the best constant model's ({}, {:.5})",
                    learned.name, learned.report.mean_nll, best.name, best.report.mean_nll
                ),
                learned.report.mean_nll < best.report.mean_nll,
            ));
        }
        if let Some(truth) = truth {
            checks.push((
                format!(
                    "{}: ECE {:.4} within {ece_margin} of the true sensor's {:.4}",
                    learned.name, learned.report.ece, truth.report.ece
                ),
                learned.report.ece <= truth.report.ece + ece_margin,
            ));
        }
    }
    checks
}
