//! Cross-module tests: a million readings streamed in odd chunks, and never-panic checks
//! over random bytes and random mutations of valid files (core's seeded `Rng`, so every
//! run sees the same inputs).

mod fuzz;
mod stream;
