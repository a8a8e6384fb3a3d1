//! A robot's own recordings, read as they are recorded, and turned into the grade's scan
//! log (the CSV `inloop_files::scans` reads), so every input reaches the grade through
//! one reader:
//!
//! - [`carmen`]: CARMEN logs (`FLASER`, `RLASER`, `ROBOTLASER1/2`, `PARAM`s), gzip or not;
//! - [`bag`]: ROS 2 bags, MCAP or SQLite3, streamed; [`recording`] turns their messages
//!   into scans with the laser's pose from `/tf` ([`tf`]) or a pose topic, and the map
//!   from `/map` ([`map`]);
//! - [`msgs`] and [`cdr`]: the five ROS 2 messages, decoded with bounds checks;
//! - [`mapping`]: a map from a corrected log's own scans (hit/visit counts), never from
//!   the scans then graded, and how close the two parts lie;
//! - [`csv`]: [`ScanRow`] and the CSV line it is written as;
//! - [`error`]: [`LogError`], naming the file, the line or message, and the field.
//!
//! Native only (files, SQLite, zstd): the page does not read bags; the `grade` example does.

#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod bag;
pub mod carmen;
pub mod cdr;
pub mod csv;
pub mod error;
pub mod map;
pub mod mapping;
pub mod msgs;
pub mod recording;
pub mod tf;

pub use bag::{open_bag, Bag, BagMessage, Storage};
pub use carmen::{open_log, read_carmen, CarmenOptions, CarmenSummary, Laser, PoseOf};
pub use csv::{ScanRow, HEADER};
pub use error::{LogError, LogResult, Place};
pub use map::{map_files, write_map, MapFiles};
pub use mapping::{map_from_log, maps, Closeness, LogMap, MapRule, MapSplit, Mapper, Pass, Survey};
pub use recording::{convert_bag, find_map, BagOptions, BagSummary, PoseSource};
