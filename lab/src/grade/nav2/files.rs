//! The files a nav2 grade writes, and the one call that makes them: the report (Markdown
//! and JSON), `readings.csv`, and the calibrated AMCL file (the user's own, edited in
//! place: the fitted values of the kept model type, and the range keys where they
//! disagreed with the scans). Chapter 10's grade of the same file on the same log sits
//! beside nav2's in the report, its given row only (`--score chapter10` grades it fully).

use alloc::string::String;
use alloc::vec::Vec;

use super::reading::Nav2Readings;
use super::report::{nav2_json, nav2_markdown, readings_csv};
use super::run::{grade_nav2, written_update, Nav2Grade};
use crate::grade::data::Readings;
use crate::grade::error::GradeResult;
use crate::grade::model::ModelChoice;
use crate::grade::run::GradeConfig;
use crate::grade::split::split_readings;
use inloop_core::error::ResultExt;
use inloop_core::{calibrate, CalibrationReport, Rng};
use inloop_files::amcl::{update_amcl_params, write_amcl_params, AmclParams};
use inloop_files::Warning;

/// Everything a nav2 grade writes.
#[derive(Debug, Clone, PartialEq)]
pub struct Nav2Files {
    /// `report.md`.
    pub report_markdown: String,
    /// `report.json` (schema `inloop-grade-nav2-v1`).
    pub report_json: String,
    /// `amcl_calibrated.yaml`.
    pub amcl_yaml: String,
    /// `readings.csv`.
    pub readings_csv: String,
}

/// The AMCL parameters of `choice` (an AMCL file's, else nav2's defaults).
pub fn params_of(choice: &ModelChoice) -> AmclParams {
    match choice {
        ModelChoice::Amcl { parsed, .. } => parsed.params,
        _ => AmclParams::NAV2_DEFAULTS,
    }
}

/// Chapter 10's given-row report of `choice` on the same log (its exact traversal,
/// split and PIT seed), for the side-by-side row.
pub fn chapter10_given(
    readings: &Readings,
    choice: &ModelChoice,
    config: &GradeConfig,
) -> GradeResult<CalibrationReport> {
    let split = split_readings(readings, config.seed)?;
    let given = choice.resolve(readings.max_range)?;
    Ok(calibrate(
        &given.model,
        &split.held_out,
        &mut Rng::seed_from_u64(config.pit_seed()),
    )
    .context(|| "Chapter 10's grade of the model as given")?)
}

/// Grades `choice` on `data` under nav2's score and writes every file.
pub fn nav2_grade_files(
    data: &Nav2Readings,
    choice: &ModelChoice,
    config: &GradeConfig,
    chapter10: Option<&CalibrationReport>,
) -> GradeResult<(Nav2Grade, Nav2Files)> {
    let params = params_of(choice);
    let g = grade_nav2(data, &params, config)?;
    let (update, notes) = written_update(data, &params, &g);
    let amcl_yaml = match choice {
        ModelChoice::Amcl { file, text, .. } => update_amcl_params(text, file, &update)?,
        _ => write_amcl_params(&update.apply(&params))?,
    };
    let extra: Vec<Warning> = choice_notes(choice).into_iter().chain(notes).collect();
    let files = Nav2Files {
        report_markdown: nav2_markdown(data, &g, &extra, chapter10),
        report_json: nav2_json(data, &g, &extra),
        amcl_yaml,
        readings_csv: readings_csv(data, &g),
    };
    Ok((g, files))
}

fn choice_notes(choice: &ModelChoice) -> Vec<Warning> {
    match choice {
        ModelChoice::Amcl { parsed, .. } => parsed.warnings.clone(),
        _ => Vec::new(),
    }
}
