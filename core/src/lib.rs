//! # inloop-core
//!
//! The instruments of Chapter 25, "Learning in the Loop", and the models they grade:
//! the calibration instrument (randomized PIT, reliability, ECE, NLL, the PIT histogram's
//! chi-square), the beam mixture and EM, the post-hoc temperature, effective sample size
//! and the tempering lemma, particles and soft resampling, the differentiable Kalman
//! filter `DiffKf1d`, and the learned beam model's forward pass on baked weights.
//!
//! The crate knows no map, no robot and no benchmark: those are the scenario crate's
//! (`inloop-lab`). Everything here takes numbers and returns numbers.
//!
//! ## The determinism contract
//!
//! Given the same inputs and seed, every function here returns the same bits on
//! native x86_64 and on wasm32:
//! - all randomness comes from [`Rng`] (xoshiro256++ seeded by splitmix64), a fixed
//!   integer algorithm, threaded explicitly through every call that draws;
//! - `exp`, `expm1`, `log`, `log1p` and `erf` are [`vmath`]'s: one deterministic
//!   implementation (branch-free kernels of IEEE `+ - * /`, comparisons and bit
//!   operations, within 0.52 ulp), the same bits scalar or over slices, with or without
//!   SIMD, natively and on wasm32; every other transcendental function (`sqrt`, `sin`,
//!   `cos`, `atan2`, `hypot`, `tanh`, `erfc`, `pow`) is `libm`'s, never a platform
//!   intrinsic; the crate is `no_std`, so `f64::exp` and friends are not even reachable;
//! - reductions run in a fixed order (no hashing, no threads).
//!
//! ## The no-panic contract
//!
//! A function that takes data a user supplies validates it and returns
//! [`Result`] with an [`Error`] naming the input at fault.

#![no_std]
// The one exception, `dispatch::dispatched!`, exists only with `std` on x86_64.
#![cfg_attr(not(all(feature = "std", target_arch = "x86_64")), forbid(unsafe_code))]
#![cfg_attr(all(feature = "std", target_arch = "x86_64"), deny(unsafe_code))]
#![deny(missing_docs)]

extern crate alloc;
#[cfg(any(test, feature = "std"))]
extern crate std;

// Foundations.
pub mod dispatch;
pub mod error;
pub mod rng;
pub mod vmath;

// What a model states, and the instrument that grades it.
pub mod calib;
pub mod log_sum;
pub mod model;

// The models graded.
pub mod beam;
pub mod gaussian;
pub mod mlp;
pub mod weights;

// Fitting a model.
pub mod em;
pub mod minimize;
pub mod temperature;

// The filters.
pub mod diff_kf;
pub mod ess;
pub mod particles;

pub use beam::{
    BeamComponents, BeamModel, BeamParams, BEAM_PARAM_MAX, BEAM_PARAM_MIN, WEIGHT_SUM_TOLERANCE,
    Z_STAR_MIN_FRACTION,
};
pub use calib::{
    bootstrap_calibration, calibrate, chi2_against_flat, chi2_survival_even, pit_histogram,
    randomized_pit, CalibrationIntervals, CalibrationReport, Interval, ReliabilityBin,
    BOOTSTRAP_RESAMPLES, N_BINS,
};
pub use diff_kf::{
    finite_diff_grad, simulate_traj_1d, simulated_control, DiffKf1d, DkfLoss, FilterStep, TrajLog1d,
};
pub use dispatch::{kernel_path, with_kernel_path, KernelPath};
pub use em::{learn_intrinsic_parameters, EmFit, EM_MAX_ITERATIONS, EM_M_STEP_LOG_TOLERANCE};
pub use error::{Error, Result, ResultExt};
pub use ess::{
    ess_fraction_from_log_weights, ess_from_log_weights, ess_from_weights, log_likelihood_spread,
    normalized_weights_from_log, predicted_ess_fraction,
};
pub use gaussian::GaussianModel;
pub use log_sum::LogDensitySum;
pub use minimize::{golden_section_minimize, GoldenSection};
pub use mlp::{checksum, gelu, BeamNet, LearnedBeamModel};
pub use model::{BeamScore, ObservationModel, ScaleFamily, DENSITY_FLOOR, LOG_DENSITY_FLOOR};
pub use particles::{low_variance_resample, soft_resample, weighted_mean, Particle};
pub use rng::Rng;
pub use temperature::{
    fit_temperature, TemperatureFit, TemperatureObjective, TEMPERATURE_LOG_TOLERANCE,
    TEMPERATURE_SCALE_MAX, TEMPERATURE_SCALE_MIN,
};
pub use vmath::{
    erf, erf_in_place, erf_to, exp, exp_in_place, exp_shifted_sums, exp_to, expm1, expm1_in_place,
    expm1_to, log, log1p, log1p_in_place, log1p_to, log_in_place, log_to,
};
pub use weights::{load_weights, WeightsFile};
