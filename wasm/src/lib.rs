//! # inloop-wasm
//!
//! The browser side of Chapter 25: wasm-bindgen handles over `inloop-core` for the
//! three widgets (the Differentiable Filter Trainer, the Tempering Lab and the
//! Calibration Clinic), drawn with plotters on canvases.
//!
//! The crate does no mathematics of its own. Each widget is split in two:
//! - a *view model* (`trainer`, ...): plain Rust state with numbers, which calls
//!   core, validates every input and is unit-tested under Node on wasm32;
//! - `draw`: takes a view model and a canvas and places pixels (plotters for the
//!   charts, `paint` for the batched map views).
//!
//! `handles` holds the exported classes; every exported function returns
//! `Result<_, JsError>` with a readable message, so one widget's bad input or
//! failure is shown in that widget and the others keep running.
//!
//! Two modules are built from the crate, so each stays within the page's size budget: the
//! page's (feature `page`: the trainer and the Tempering Lab) and the Clinic's (feature
//! `clinic`: its computation and claims register, run in a Web Worker, and its drawing from
//! the pictures the worker sends, `picture`). Both export the fresh seeds of `seed` and the
//! controls' `constants`.

#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod backend;
pub mod clinic;
pub mod constants;
pub mod draw;
pub mod error;
pub mod grade;
pub mod handles;
pub mod map;
pub mod paint;
pub mod picture;
pub mod seed;
pub mod tempering_lab;
pub mod trainer;
pub mod weights;

pub use handles::{book_seed, draw_seed, start, widget_constants};
#[cfg(feature = "report-json")]
pub use handles::{clinic_json, clinic_json_seeds};
#[cfg(feature = "clinic")]
pub use handles::{Clinic, SeedSpread};
#[cfg(feature = "page")]
pub use handles::{ClinicView, FilterTrainer, TemperingHandle};
