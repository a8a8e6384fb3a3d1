//! # inloop-files
//!
//! Robot file formats: what a roboticist brings to grade their own robot's beam model.
//!
//! - [`map`] and [`pgm`]: a ROS map_server map (YAML + PGM) into [`map::RosMap`] cells,
//!   with nav2's occupancy rule, and writers producing what map_saver writes;
//! - [`scans`]: logged scans with the laser's pose (CSV), streamed or whole, each reading
//!   classified by REP 117; [`pairs`]: the simple `z_star,z` form;
//! - [`amcl`]: nav2 AMCL laser-model parameters, read with nav2's defaults, and written
//!   back in place;
//! - [`yaml`]: the YAML subset the two YAML formats need;
//! - [`beamnet`]: the learned model's weights file (`inloop-beamnet-v1`), for the trainer
//!   and the browser alike;
//! - [`json`]: the one JSON codec, the writer every report and file uses and the reader
//!   of every JSON file, and the one float formatter ([`fmt_f64`]) every format writes
//!   numbers with; [`decimal`]: the one decimal-to-`f64` conversion they read them with;
//! - [`error`]: [`RobotFileError`], which names the file, line and field at fault, and
//!   [`Warning`].
//!
//! Pure `core` + `alloc` (and `libm`), no panics on any input, so the browser and the
//! command line read the same bytes into the same values. The crate knows no simulated
//! world: the lab turns a [`RosMap`] into its ray caster's grid (`inloop_lab::grade`), so
//! the arrows point one way, core <- files <- lab.

#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

extern crate alloc;
#[cfg(test)]
extern crate std;

pub mod amcl;
pub mod beamnet;
pub mod decimal;
pub mod error;
pub mod json;
pub mod map;
pub mod pairs;
pub mod pgm;
pub mod scans;
mod stream;
mod text;
pub mod yaml;

#[cfg(test)]
mod tests;

pub use amcl::{
    parse_amcl_params, update_amcl_params, write_amcl_params, AmclFile, AmclKey, AmclParams,
    AmclUpdate, LaserModel,
};
pub use error::{ErrorKind, Field, RobotFileError, Warning};
pub use json::{fmt_f64, JsonReader, JsonWriter};
pub use map::{
    load_map, parse_map_yaml, write_map_yaml, write_pgm, Cell, MapMode, MapYaml, OccupancyRule,
    RosMap,
};
pub use pairs::{Pair, PairStream};
pub use pgm::{parse_pgm, Pgm, MAX_MAP_CELLS};
pub use scans::{Reading, Scan, ScanLimits, ScanStream};
