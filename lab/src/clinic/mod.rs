//! The clinic benchmark ("Putting it together"): the chapter's table, computed.
//!
//! One pure computation serves `cargo run --example clinic` and the Calibration Clinic
//! widget. [`ClinicScene::build`] does the slow part once (sampling readings, ray casting
//! every particle's expected ranges); [`ClinicScene::evaluate`] re-scores any sensor model on
//! that cached scene without casting a ray, which is what a slider move calls.
//!
//! The constants the chapter leaves open are fixed in [`ClinicConfig::book`] and listed
//! in the README; they were chosen before any result was seen and are not tuned.

mod claims;
mod config;
mod report;
mod rows;
mod run;
mod scene;

pub use claims::{
    chapter_claims, claim_stats, claims, claims_over_seeds, learned_claims, robustness_seeds, Book,
    Claim, ClaimStats, Figure, ABOUT_REL_TOL, EM_ROUNDING, LEARNED_ECE_MARGIN,
};
pub use config::{ClinicConfig, ClinicSensor, BOOK_HAND_TUNED, BOOK_SEED, BOOK_TRUE_SENSOR};
pub use report::{
    clinic_report_json, markdown_claims, markdown_table, readme_block, README_BEGIN, README_END,
};
pub use rows::{BookRow, ClinicRow, RowModel};
pub use run::{
    run_clinic, run_clinic_on, ClinicResult, ClinicRowResult, LikelihoodFieldGrade, LF_Z_HIT,
    LF_Z_RAND,
};
pub use scene::{
    default_sweep_sigmas, weighted_mean_position, ClinicScene, Cloud, RowEval, SweepPoint,
};
