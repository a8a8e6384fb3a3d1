//! Cross-module tests: a million readings streamed in odd chunks, never-panic checks over
//! random bytes and random mutations of valid files, and the hand YAML and CSV readers held
//! to saphyr-parser and csv-core (core's seeded `Rng`, so every run sees the same inputs).

mod differential;
mod fuzz;
mod stream;
