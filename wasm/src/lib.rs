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
//! `handles` holds the exported functions: every one takes plain `JsValue`s, read by `js`
//! (catching reads: no JavaScript exception unwinds through Rust) and checked by `input`
//! and the view models against `limits` before anything is allocated, and returns
//! `Result<_, JsError>` with a readable message naming the input, so one widget's bad
//! input or failure is shown in that widget and the others keep running. Widgets live in
//! `registry` tables; JavaScript holds numeric handles (`web/lib/handles.mjs` wraps them
//! as classes), so a freed or forged handle is an error, never a dangling pointer.
//! Drawing goes through `canvas` (a checked canvas whose every call catches) and
//! `backend` (plotters' backend over it, text measured by the canvas, so no drawing
//! needs a `window` or a document).
//!
//! Two modules are built from the crate, so each stays within the page's size budget: the
//! page's (feature `page`: the trainer and the Tempering Lab) and the Clinic's (feature
//! `clinic`: its computation and claims register, run in a Web Worker, and its drawing from
//! the pictures the worker sends, `picture`). Both export the fresh seeds of `seed` and the
//! controls' `constants`.

#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod backend;
pub mod canvas;
pub mod clinic;
pub mod constants;
pub mod draw;
pub mod error;
pub mod grade;
pub mod handles;
pub mod input;
pub mod js;
pub mod limits;
pub mod map;
pub mod paint;
pub mod picture;
pub mod raster;
pub mod registry;
pub mod seed;
pub mod tempering;
pub mod trainer;
pub mod weights;

#[cfg(test)]
mod fuzz_tests;

pub use handles::{book_seed, new_seed, start, widget_constants};
