//! # inloop-lab
//!
//! The scenario of Chapter 25, "Learning in the Loop": where core's instruments are put to
//! work. The chapter's own constants (`book`); the Apartment and its occupancy grid, ray
//! casting, the distance transform and the likelihood field (`world`); the simulated range
//! sensors and `sample_readings` (`sensor`); MCL's parts (`mcl`) and the Tempering Lab
//! built from them (`tempering_lab`); the calibration clinic, its claims register and its
//! reports (`clinic`, `register`); the README's generated blocks (`readme`); the two
//! BeamNets the trainer baked (`baked`); and the clinic on a robot's own files (`grade`),
//! whose formats, and the deterministic JSON writer the reports use, are `inloop_files`'.
//!
//! Dependencies point one way: this crate uses `inloop-core` and `inloop-files`, never
//! the reverse, so the instruments and the file formats stay usable on any robot's data.
//!
//! The same determinism and no-panic contracts as core's hold here: all randomness from
//! core's `Rng`, `exp`/`expm1`/`log`/`log1p`/`erf` from core's `vmath` and the other
//! transcendental functions from `libm`, fixed reduction order; every function
//! that takes user data returns a `Result` naming the input at fault.

#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

extern crate alloc;
#[cfg(test)]
extern crate std;

pub mod baked;
pub mod book;
pub mod clinic;
pub mod format;
pub mod grade;
pub mod mcl;
pub mod median;
pub mod outcome;
pub mod pipeline;
pub mod readme;
pub mod register;
pub mod report_json;
pub mod sensor;
pub mod tempering_lab;
pub mod world;

pub use baked::{baked_temperature, BakedMetadata, BakedSensor};
pub use book::{BOOK_HAND_TUNED, BOOK_SEED, BOOK_TRUE_SENSOR};
pub use clinic::{
    claims, claims_over_seeds, clinic_report_json, default_sweep_sigmas, run_clinic, run_clinic_on,
    Claim, ClaimKind, ClaimStats, ClinicConfig, ClinicResult, ClinicRow, ClinicScene, ClinicSensor,
    Distribution, Distributions, Outcome, RowEval, RowModel,
};
/// The reports' JSON writer, `inloop_files`' (re-exported for the examples that write JSON).
pub use inloop_files::JsonWriter;
pub use mcl::{
    log_mean_exp, sample_motion_model_odometry, tempered_weights, MotionNoise, OdometryDelta,
    RecoveryMonitor,
};
pub use readme::{
    readme_blocks, readme_blocks_from, readme_distributions, splice, ReadmeBlock,
    BAKED_DISTRIBUTION_PATH, README_COMMAND,
};
pub use register::{register, register_json, Register};
pub use sensor::{
    sample_readings, sample_scan_splits, sample_scans, sample_splits, PosedScan,
    RangeDependentSensor, RangeSensor,
};
pub use tempering_lab::{LabPhase, LabSummary, StepReport, TemperingLab, TemperingLabConfig};
pub use world::{
    apartment, beam_angles, cast_ray, expected_ranges, LikelihoodField, OccGrid, Scene, Se2,
};
