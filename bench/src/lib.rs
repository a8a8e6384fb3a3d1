//! # inloop-bench
//!
//! What the benchmarks and the peer checks share, defined once: the seeded datasets every
//! peer reads (`datasets`), the benchmark's work items (`work`, timed natively by
//! `benches/work.rs` and under Node by the wasm32 runner in `bench/wasm`), the timing
//! harness (`timing`) and the README's "Speed and size" block rendered from
//! `bench/results.json` (`render`). The binaries write the datasets (`bench-data`) and
//! collect a run into the results JSON (`bench-report`).
//!
//! Nothing here is part of the engine: it depends on core and the lab, and nothing but the
//! tests and the wasm32 runner depend on it.

#![forbid(unsafe_code)]

extern crate alloc;

pub mod datasets;
#[cfg(not(target_arch = "wasm32"))]
pub mod render;
#[cfg(not(target_arch = "wasm32"))]
pub mod timing;
pub mod work;
