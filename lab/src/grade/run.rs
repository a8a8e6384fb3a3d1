//! The grade itself, the chapter's advice on a robot's own readings: grade the model by
//! PIT and ECE on held-out readings, fit it (EM from it, a temperature by NLL and by ECE on
//! validation), and grade each fitted model again on the same held-out readings; all of it
//! the [`crate::pipeline`] the clinic runs too, on the readings split by scan.
//!
//! Every calibration report draws its randomized-PIT `u`s from one seed (common random
//! numbers), as the clinic does, so rows differ only by model. The model written back is
//! the fitted one with the lowest validation NLL (a strictly proper score, F1), unless the
//! caller names one; the held-out readings never choose anything.

use alloc::vec::Vec;

use super::data::Readings;
use super::error::GradeResult;
use super::model::{GradeModel, ModelChoice, ResolvedModel};
use super::split::{split_readings, Split};
use crate::pipeline::{fit_and_grade, FitAndGrade, FitConfig, FitStep, Graded, Parts};
use inloop_core::error::{Error, ResultExt};
use inloop_core::TemperatureFit;
use inloop_core::{BeamModel, BeamParams, CalibrationReport, EmFit, ObservationModel, Rng};
use inloop_files::Warning;

/// The rows of a grade, in report order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GradeRow {
    /// The model as given.
    Given,
    /// `learn_intrinsic_parameters` from it, on the fit readings.
    Em,
    /// It, with a temperature fitted on validation by NLL.
    TemperatureNll,
    /// It, with a temperature fitted on validation by ECE.
    TemperatureEce,
}

impl GradeRow {
    /// Every row, in report order.
    pub const ALL: [GradeRow; 4] = [
        GradeRow::Given,
        GradeRow::Em,
        GradeRow::TemperatureNll,
        GradeRow::TemperatureEce,
    ];

    /// A stable identifier (reports, the page's buttons, `--write`).
    pub fn id(self) -> &'static str {
        match self {
            GradeRow::Given => "given",
            GradeRow::Em => "em",
            GradeRow::TemperatureNll => "temperature_nll",
            GradeRow::TemperatureEce => "temperature_ece",
        }
    }

    /// The row's label.
    pub fn label(self) -> &'static str {
        match self {
            GradeRow::Given => "the model as given",
            GradeRow::Em => "EM from it (learn_intrinsic_parameters)",
            GradeRow::TemperatureNll => "+ temperature fitted by NLL",
            GradeRow::TemperatureEce => "+ temperature fitted for calibration (ECE)",
        }
    }

    /// Looks a row up by [`GradeRow::id`].
    pub fn from_id(id: &str) -> Option<GradeRow> {
        GradeRow::ALL.into_iter().find(|r| r.id() == id)
    }
}

/// What a grade is run with besides the readings and the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GradeConfig {
    /// Seeds the split (when the file has none) and, unless `pit_seed` is given, the PIT draws.
    pub seed: u64,
    /// The seed of every randomized-PIT draw (and of the ECE temperature's); derived from
    /// `seed` when `None`.
    pub pit_seed: Option<u64>,
    /// EM iterations (the chapter's 40).
    pub em_iterations: usize,
    /// The row written back; `None` picks the fitted row with the lowest validation NLL.
    pub write: Option<GradeRow>,
}

impl Default for GradeConfig {
    /// Seed 25 (the chapter's), 40 EM iterations, the written row chosen by validation NLL.
    fn default() -> GradeConfig {
        GradeConfig {
            seed: crate::book::BOOK_SEED,
            pit_seed: None,
            em_iterations: 40,
            write: None,
        }
    }
}

impl GradeConfig {
    /// The PIT seed in force: `pit_seed`, or the draw that follows the split's fork of
    /// `seed`'s stream (see [`split_readings`]), as the clinic draws its own after its forks.
    pub fn pit_seed(&self) -> u64 {
        self.pit_seed.unwrap_or_else(|| {
            let mut rng = Rng::seed_from_u64(self.seed);
            let _shuffle = rng.fork();
            rng.next_u64()
        })
    }
}

/// One graded model.
#[derive(Debug, Clone, PartialEq)]
pub struct GradedRow {
    /// Which row.
    pub row: GradeRow,
    /// The model.
    pub model: GradeModel,
    /// Its calibration report on the held-out readings.
    pub report: CalibrationReport,
    /// Its mean NLL on the validation readings (nats per beam): what picks the row written.
    pub validation_nll: f64,
}

/// The steps of a grade, for a progress indicator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GradeStep {
    /// Splitting the readings by scan.
    Split,
    /// Grading the model as given.
    Given,
    /// EM on the fit readings.
    Em,
    /// The temperature fitted by NLL.
    TemperatureNll,
    /// The temperature fitted by ECE.
    TemperatureEce,
    /// Grading the fitted models.
    Reports,
}

impl GradeStep {
    /// Every step, in order.
    pub const ALL: [GradeStep; 6] = [
        GradeStep::Split,
        GradeStep::Given,
        GradeStep::Em,
        GradeStep::TemperatureNll,
        GradeStep::TemperatureEce,
        GradeStep::Reports,
    ];

    /// What the step does, for a progress line.
    pub fn describe(self) -> &'static str {
        match self {
            GradeStep::Split => "splitting the readings by scan",
            GradeStep::Given => "grading the model as given",
            GradeStep::Em => "fitting by EM",
            GradeStep::TemperatureNll => "fitting a temperature by NLL",
            GradeStep::TemperatureEce => "fitting a temperature by ECE",
            GradeStep::Reports => "grading the fitted models",
        }
    }

    /// The step's position, 0-based, out of [`GradeStep::ALL`]'s length.
    pub fn index(self) -> usize {
        GradeStep::ALL.iter().position(|&s| s == self).unwrap_or(0)
    }
}

/// Everything a grade computes.
#[derive(Debug, Clone, PartialEq)]
pub struct Grade {
    /// The configuration.
    pub config: GradeConfig,
    /// The PIT seed every report used.
    pub pit_seed: u64,
    /// The split.
    pub split: Split,
    /// The readings' maximum range (m).
    pub max_range: f64,
    /// The model as resolved (and the notes on reading it).
    pub given: ResolvedModel,
    /// The beam model EM started from (the given beam model, or a likelihood field's hit
    /// and floor with zero short and max weights).
    pub em_start: BeamModel,
    /// EM's fit and its log-likelihood trace.
    pub em: EmFit,
    /// The components EM started at exactly zero weight and so left there (the chapter's
    /// zero-weight trap).
    pub em_trapped: Vec<&'static str>,
    /// The temperature fitted on validation by NLL.
    pub temperature_nll: TemperatureFit,
    /// The temperature fitted on validation by ECE.
    pub temperature_ece: TemperatureFit,
    /// The four rows, in [`GradeRow::ALL`]'s order.
    pub rows: Vec<GradedRow>,
    /// The row written back.
    pub written: GradeRow,
}

impl Grade {
    /// The row `row`.
    pub fn row(&self, row: GradeRow) -> &GradedRow {
        &self.rows[row.index()]
    }

    /// The model written back.
    pub fn written_model(&self) -> &GradeModel {
        &self.row(self.written).model
    }
}

impl GradeRow {
    fn index(self) -> usize {
        GradeRow::ALL.iter().position(|&r| r == self).unwrap_or(0)
    }
}

/// Mean negative log score of `model` on `pairs`, summed in order.
pub fn mean_nll<M: ObservationModel + ?Sized>(model: &M, pairs: &[(f64, f64)]) -> f64 {
    let total: f64 = pairs
        .iter()
        .map(|&(z_star, z)| model.beam_log_density(z, z_star))
        .sum();
    -total / pairs.len() as f64
}

/// The beam model EM starts from: the given beam model, or the likelihood field's hit
/// Gaussian and floor with no short and no max-range component (weights exactly zero,
/// which EM keeps at zero).
pub fn em_start(given: &ResolvedModel) -> inloop_core::Result<BeamModel> {
    match given.model {
        GradeModel::Beam(b) => Ok(b),
        GradeModel::LikelihoodField(lf) => BeamModel::new(
            BeamParams {
                z_hit: lf.z_hit(),
                z_short: 0.0,
                z_max: 0.0,
                z_rand: lf.z_rand(),
                sigma_hit: lf.sigma_hit(),
                lambda_short: given.lambda_short,
            },
            lf.max_range(),
        ),
    }
}

/// Grades `choice` on `readings` (see the module docs); `progress` hears each step as it
/// starts.
pub fn grade(
    readings: &Readings,
    choice: &ModelChoice,
    config: &GradeConfig,
    progress: &mut dyn FnMut(GradeStep),
) -> GradeResult<Grade> {
    progress(GradeStep::Split);
    let split = split_readings(readings, config.seed)?;
    let given = choice.resolve(readings.max_range)?;
    let pit_seed = config.pit_seed();
    let parts = Parts {
        fit: &split.fit,
        validation: &split.validation,
        held_out: &split.held_out,
    };
    let fit_config = FitConfig {
        em_iterations: config.em_iterations,
        pit_seed,
    };
    let start = |_: &GradeModel| em_start(&given).context(|| "EM's starting model");
    let fitted = fit_and_grade(&given.model, &start, parts, fit_config, &mut |step| {
        progress(match step {
            FitStep::Given => GradeStep::Given,
            FitStep::Em => GradeStep::Em,
            FitStep::TemperatureNll => GradeStep::TemperatureNll,
            FitStep::TemperatureEce => GradeStep::TemperatureEce,
            FitStep::Reports => GradeStep::Reports,
        })
    })?;
    let start = fitted.em_start;
    let em_trapped = [
        ("z_hit", start.z_hit()),
        ("z_short", start.z_short()),
        ("z_max", start.z_max()),
        ("z_rand", start.z_rand()),
    ]
    .into_iter()
    .filter(|&(_, w)| w == 0.0)
    .map(|(name, _)| name)
    .collect();

    let FitAndGrade {
        em_start: _,
        em_fit: em,
        temperature_nll_fit: temperature_nll,
        temperature_ece_fit: temperature_ece,
        given: given_row,
        em: em_row,
        temperature_nll: nll_row,
        temperature_ece: ece_row,
    } = fitted;
    let rows: Vec<GradedRow> = GradeRow::ALL
        .into_iter()
        .zip([given_row, em_row, nll_row, ece_row])
        .map(|(row, Graded { model, report })| GradedRow {
            row,
            model,
            report,
            validation_nll: mean_nll(&model, &split.validation),
        })
        .collect();
    let written = match config.write {
        Some(row) => row,
        None => {
            let mut best = GradeRow::Em;
            for r in &rows[1..] {
                if r.validation_nll < rows[best.index()].validation_nll {
                    best = r.row;
                }
            }
            best
        }
    };
    if rows.iter().any(|r| !r.validation_nll.is_finite()) {
        return Err(Error::NonFinite {
            what: "a validation NLL",
        }
        .into());
    }
    Ok(Grade {
        config: *config,
        pit_seed,
        split,
        max_range: readings.max_range,
        given,
        em_start: start,
        em,
        em_trapped,
        temperature_nll,
        temperature_ece,
        rows,
        written,
    })
}

/// The warnings of a whole grade, in report order: the readings', the model file's, and
/// the notes on resolving the model.
pub fn all_warnings<'a>(
    readings: &'a Readings,
    choice: &'a ModelChoice,
    grade: &'a Grade,
) -> Vec<&'a Warning> {
    let file_notes: &[Warning] = match choice {
        ModelChoice::Amcl { parsed, .. } => &parsed.warnings,
        _ => &[],
    };
    readings
        .warnings
        .iter()
        .chain(file_notes)
        .chain(&grade.given.warnings)
        .collect()
}
