//! Grade your own sensor: the Clinic on a robot's own map and logs.
//!
//! The chapter's advice, put to work on real data: before trusting a beam model, grade it
//! by PIT and ECE on held-out readings, fit it (EM, a temperature), and grade it again
//! ("Putting it together"); and the only honest transfer test is a real robot's recorded
//! measurements in a known map (§9.3.4, quoted after learn_observation_model). The steps:
//!
//! 1. [`input`]: the limits, checked before reading; the ROS map as an [`OccGrid`](crate::world::OccGrid).
//! 2. [`data`]: the scan (or pair) file read in one streaming pass, `z*` ray cast per
//!    beam, each reading graded or set aside by the LaserScan conventions, counted.
//! 3. [`split`]: fit / validation / held out, by scan (the file's column, or seeded).
//! 4. [`model`]: the model to grade (the slider's family, typed, an AMCL file, a model file).
//! 5. [`run`]: [`grade`]: the calibration report of the model as given, EM from it
//!    (the zero-weight trap reported), the NLL and ECE temperatures, each fitted model's
//!    report, and which one is written back.
//! 6. [`write`](mod@write) and [`report`]: the calibrated AMCL file, the model file the Clinic loads,
//!    and the JSON and Markdown reports.
//!
//! The same functions run in the `grade` example and in the page (in a Worker), so the two
//! write the same bytes.

pub mod data;
pub mod error;
pub mod input;
pub mod model;
pub mod nav2;
pub mod report;
pub mod run;
pub mod simulated;
pub mod split;
pub mod write;

#[cfg(test)]
mod tests;

use alloc::string::String;

pub use data::{
    PairReader, RangeWindow, ReadingSource, ReadingTally, Readings, ScanReader, ScanSpan,
};
pub use error::{GradeError, GradeResult};
pub use input::{check_file_size, file_label, FileKind, GradeMap};
pub use model::{GradeModel, ModelChoice, ResolvedModel, MODEL_FORMAT, NAV2_DEFAULTS_FILE};
pub use report::{report_json, report_markdown, REPORT_SCHEMA};
pub use run::{grade, mean_nll, Grade, GradeConfig, GradeRow, GradeStep, GradedRow};
pub use split::{split_readings, Split, SplitSource, SPLIT_PROPORTIONS};
pub use write::{amcl_update, calibrated_amcl, model_json};

/// The four files a grade writes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GradeFiles {
    /// The report, JSON (`inloop-grade-v1`).
    pub report_json: String,
    /// The report, Markdown.
    pub report_markdown: String,
    /// The calibrated nav2 AMCL parameter file.
    pub amcl_yaml: String,
    /// The written model as a model file (`inloop-beam-model-v1`), which the Clinic loads.
    pub model_json: String,
}

impl GradeFiles {
    /// Every file a grade of `choice` on `readings` writes.
    pub fn new(
        readings: &Readings,
        choice: &ModelChoice,
        grade: &Grade,
    ) -> GradeResult<GradeFiles> {
        Ok(GradeFiles {
            report_json: report_json(readings, choice, grade),
            report_markdown: report_markdown(readings, choice, grade),
            amcl_yaml: calibrated_amcl(choice, grade)?,
            model_json: model_json(grade.written_model()),
        })
    }
}
