//! `cargo run --release -p inloop-lab --example grade -- --map m.yaml --scans s.csv
//! --model amcl.yaml [--out DIR]`: grade your own sensor model on your own robot's log.
//!
//! Reads a ROS map_server map and a scan log with poses (or `--pairs p.csv --max-range R`),
//! grades the model (an nav2 AMCL file or a model file with `--model`, the chapter's
//! hand-tuned family with `--sigma-hit S`, or a typed beam model with `--beam
//! z_hit,z_short,z_max,z_rand,sigma_hit,lambda_short`; nav2's defaults if none is named),
//! fits it (EM, two temperatures), grades every fit, prints the Markdown report and writes
//! `report.json`, `report.md`, `amcl_calibrated.yaml` and `model.json` into `--out`
//! (default `grade-out`). Progress goes to stderr. The same functions run in the page.
//!
//! `--score nav2` (the default for an AMCL file, or no model, on a scan log) grades the
//! function nav2's AMCL evaluates instead (its cells, `map_calc_range`, `occ_dist`,
//! reading rules and `pz`, normalized along the beam), fits it keeping the model type,
//! and writes `report.md`, `report.json`, `amcl_calibrated.yaml` and `readings.csv`;
//! `--score chapter10` is Chapter 10's density on the exact traversal, as before.
//!
//! A robot's own recording in place of the scan CSV (read by `inloop-logs`, native only:
//! the page does not read bags): `--bag DIR|FILE` (a ROS 2 bag, MCAP or SQLite3; poses
//! from `/tf` or `--pose-topic`, the map from `/map` without `--map`) or `--carmen LOG`
//! (a corrected CARMEN log, gzip or not, with `--map`). Each recording is turned into the
//! scan CSV's rows and read by the same reader as `--scans`, so the grade is the same
//! function of the same readings; the report says where the poses came from.

// The grade reads files and, through the native-only `inloop-logs`, bags and CARMEN logs;
// for the wasm32 tests (which build every example) it compiles to an empty program.
#[cfg(not(target_arch = "wasm32"))]
mod native;

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    native::main()
}

/// The grade is native only; see `native.rs`.
#[cfg(target_arch = "wasm32")]
fn main() {}
