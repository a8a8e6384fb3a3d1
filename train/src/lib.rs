//! # inloop-train
//!
//! The native trainer of the learned beam model (Chapter 25, "Learning the model
//! from the model you already have" and the learned_beam.rs listing). It samples
//! (z*, z) pairs in the Apartment with core's `sample_readings`, fits BeamNet in
//! candle by minibatch AdamW on the mixture NLL, fits a temperature on validation
//! with core's `fit_temperature`, grades on test with core's `calibrate`, and writes
//! the weights into core as generated Rust source. Nothing depends on this crate.
//! With `--data`, it learns the same model on a robot's own readings instead (`user`).

pub mod bake;
pub mod compare;
pub mod data;
pub mod error;
pub mod fit;
pub mod json;
pub mod learn;
pub mod loss;
pub mod net;
pub mod user;
