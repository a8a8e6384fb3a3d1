//! One whole clinic run: the fit-and-grade [`crate::pipeline`] the grade runs too (EM, the
//! two temperatures, their held-out reports), the width-only fit, every row of the table
//! with its downstream tiles, the sweep points and Exercise 6, on a scene built once.

use alloc::vec::Vec;

use super::config::ClinicConfig;
use super::probes::Probes;
use super::rows::{ClinicRow, RowModel};
use super::scene::{ClinicScene, RowEval, SweepPoint};
use crate::book::BOOK_TRUE_SENSOR;

use crate::baked::baked_temperature;
use crate::pipeline::{fit_and_grade, FitConfig, Parts};
use crate::world::LikelihoodField;
use inloop_core::error::{Result, ResultExt};
use inloop_core::EmFit;
use inloop_core::{fit_temperature, ScaleFamily, TemperatureFit, TemperatureObjective};
use inloop_core::{CalibrationReport, N_BINS};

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
    /// The register's other measurements on this scene.
    pub probes: Probes,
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
    let parts = Parts {
        fit: &scene.train,
        validation: &scene.validation,
        held_out: &scene.evaluation,
    };
    let fit_config = FitConfig {
        em_iterations: config.em_iterations,
        pit_seed: seed,
    };
    let fitted = fit_and_grade(&hand, &|m| Ok(*m), parts, fit_config, &mut |_| {})
        .context(|| "the clinic's fit")?;
    let best_width = fit_temperature(
        &hand,
        &scene.evaluation,
        TemperatureObjective::HeldOutNll,
        seed,
    )
    .context(|| "the clinic's width-only fit")?;

    let baked = config.true_sensor.baked();
    let learned = baked.model();

    let mut rows = Vec::with_capacity(ClinicRow::ALL.len());
    for row in ClinicRow::ALL {
        // The pipeline's four rows come graded; the clinic adds their downstream tiles.
        let graded = match row {
            ClinicRow::HandTuned => Some(&fitted.given),
            ClinicRow::Em => Some(&fitted.em),
            ClinicRow::TemperatureNll => Some(&fitted.temperature_nll),
            ClinicRow::TemperatureEce => Some(&fitted.temperature_ece),
            _ => None,
        };
        let model = match (row, graded) {
            (_, Some(g)) => RowModel::Beam(g.model),
            (ClinicRow::BestNllWidth, _) => RowModel::Beam(hand.scaled(best_width.scale)),
            (ClinicRow::Learned, _) => RowModel::Learned(learned.clone()),
            (ClinicRow::LearnedTemperature, _) => {
                RowModel::Learned(learned.scaled(baked_temperature(baked)))
            }
            (_, None) => RowModel::Sensor(config.true_sensor),
        };
        let claimed = model.claimed_sigma_hit(&scene.evaluation);
        let eval = match graded {
            Some(g) => scene.evaluate_graded(&model, claimed, g.report.clone()),
            None => scene.evaluate(&model, claimed),
        }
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

    let temperature_ece = fitted.temperature_ece_fit;
    Ok(ClinicResult {
        config: config.clone(),
        rows,
        em: fitted.em_fit,
        best_width,
        temperature_nll: fitted.temperature_nll_fit,
        temperature_ece,
        prior_error: scene.prior_error(),
        hand_tuned_half_coverage: scene.central_coverage(&hand, 0.5)?,
        sweep_points: scene.sweep(&[0.01, 0.03, 0.11])?,
        likelihood_field: LikelihoodFieldGrade {
            model: lf_model,
            report: lf_report,
            bulges,
        },
        probes: Probes::measure(scene, temperature_ece.scale)
            .context(|| "the register's probes")?,
    })
}
