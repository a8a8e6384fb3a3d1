//! # inloop-core
//!
//! The numbers behind Chapter 25, "Learning in the Loop": the calibration instrument
//! (PIT, ECE, scoring), the beam and likelihood-field sensor models, EM and temperature
//! fitting, ray casting in the Apartment, particle weighting, ESS and soft resampling,
//! MCL, the differentiable Kalman filter `DiffKf1d`, the learned beam model's forward
//! pass, and the clinic benchmark itself.
//!
//! ## The determinism contract
//!
//! Given the same inputs and seed, every function here returns the same bits on
//! native x86_64 and on wasm32:
//! - all randomness comes from [`Rng`] (xoshiro256++ seeded by splitmix64), a fixed
//!   integer algorithm, threaded explicitly through every call that draws;
//! - every transcendental function (`exp`, `log`, `erf`, `tanh`, ...) is `libm`'s, never
//!   a platform intrinsic; the crate is `no_std`, so `f64::exp` and friends are not
//!   even reachable;
//! - reductions run in a fixed order (no hashing, no threads).
//!
//! ## The no-panic contract
//!
//! A function that takes data a user supplies validates it and returns
//! [`Result`] with an [`Error`] naming the input at fault.

#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

extern crate alloc;
#[cfg(test)]
extern crate std;

pub mod error;
pub mod json;
pub mod rng;

// The instrument and the models it grades.
pub mod beam;
pub mod calib;
pub mod em;
pub mod mlp;
pub mod sensor;
pub mod temperature;
pub mod weights;

// The filters.
pub mod diff_kf;
pub mod mcl;
pub mod particles;
pub mod tempering;

// The Apartment and the benchmark.
pub mod clinic;
pub mod world;

pub use beam::*;
pub use calib::*;
pub use clinic::*;
pub use diff_kf::*;
pub use em::*;
pub use error::{Error, Result};
pub use mcl::*;
pub use mlp::*;
pub use particles::*;
pub use rng::Rng;
pub use sensor::*;
pub use temperature::*;
pub use tempering::*;
pub use world::*;
