//! The clinic benchmark ("Putting it together"): the chapter's table, computed.
//!
//! One pure computation serves `cargo run --example clinic` and the Calibration Clinic
//! widget. [`ClinicScene::build`] does the slow part once (sampling readings, ray casting
//! every particle's expected ranges); [`ClinicScene::evaluate`] re-scores any sensor model on
//! that cached scene without casting a ray, which is what a slider move calls.
//!
//! The constants the chapter leaves open are fixed in [`ClinicConfig::book`] and listed
//! in the README; they were chosen before any result was seen and are not tuned.

mod book;
mod claims;
mod config;
mod distribution;
mod probes;
mod report;
mod rows;
mod run;
mod scene;
mod seeds;
mod table_claims;
mod verdict;

pub use book::{book_row, Book, BookRow, Column, Figure, ABOUT_REL_TOL, BOOK_TABLE_LINE};
pub(crate) use claims::ClaimSpec;
pub use claims::{
    chapter_claims, claims, learned_claims, Claim, EM_ROUNDING, LEARNED_ECE_MARGIN,
    WIDTH_RESOLUTION,
};
pub use config::{ClinicConfig, ClinicSensor};
pub use distribution::{baked_distribution, Distributions, SeedRunner, SensorDistribution};
pub use probes::{Probes, DETECTION_BLOCKS, DETECTION_LEVEL, DETECTION_SHARE};
pub use report::{
    cell_text, clinic_report_json, line_text, markdown_claims, markdown_table, verdict_text,
};
pub use rows::{ClinicRow, RowModel};
pub use run::{
    run_clinic, run_clinic_on, ClinicResult, ClinicRowResult, LikelihoodFieldGrade, LF_Z_HIT,
    LF_Z_RAND,
};
pub(crate) use scene::median;
pub use scene::{
    default_sweep_sigmas, weighted_mean_position, ClinicScene, Cloud, Downstream, RowEval,
    SweepPoint,
};
pub use seeds::{
    claim_stats, claim_stats_widened, claims_over_seeds, over_seeds, robustness_seeds,
    row_intervals, seed_runs, ClaimStats, OverSeeds, RowStats, Spread, BOOTSTRAP_LEVEL,
    CELL_COLUMNS,
};
pub use verdict::{
    central_interval, judge, share_verdict, ClaimKind, Distribution, Outcome, Rule,
    DISTRIBUTION_SEEDS, FAILS_SHARE, HOLDS_SHARE, INTERVAL_LEVEL,
};
