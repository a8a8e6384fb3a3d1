//! nav2 AMCL's own laser scores, as graded models: what `nav2_amcl` computes for each
//! reading, written from its rules (our own code; the sources are the specification),
//! then normalized along the beam so that a PIT can grade it.
//!
//! One module per idea, in the order nav2 runs them:
//!
//! 1. [`cells`]: `convertMap`'s cells and the half-cell shift of `MAP_GXWX`.
//! 2. [`range`]: `map_calc_range`, the beam model's expected range.
//! 3. [`heap`] and [`cspace`]: `map_update_cspace`'s `occ_dist`, on libstdc++'s heap order.
//! 4. [`laser`]: `laserReceived`'s float32 inputs, limits, bearings and subsampling.
//! 5. [`beam`] and [`field`]: each model's `pz`, and its exact normalization along the beam.
//! 6. [`reading`]: a scan log read as nav2 receives it; [`score`]: a model scored on it.
//! 7. [`combine`]: nav2's `1 + Σ pz³` and what it does to a particle cloud.

pub mod beam;
pub mod cells;
pub mod combine;
pub mod cspace;
pub mod downstream;
pub mod field;
pub mod files;
pub mod fit;
pub mod heap;
pub mod laser;
pub mod range;
pub mod reading;
pub mod readme;
pub mod report;
pub mod run;
pub mod score;

#[cfg(test)]
mod grade_tests;
#[cfg(test)]
mod tests;

pub use beam::{Nav2Beam, Nav2Score};
pub use cells::Nav2Map;
pub use cspace::{update_cspace, OccDist};
pub use field::{BeamProfile, Nav2Field};
pub use files::{chapter10_given, nav2_grade_files, params_of, Nav2Files};
pub use laser::{Handling, LaserSetup};
pub use range::{calc_range, map_calc_range, RangeHit, Stop};
pub use reading::{Nav2Reading, Nav2Readings, Nav2ScanReader, Nav2Tally};
pub use run::{grade_nav2, Nav2Grade, Nav2Row};
pub use score::Nav2Model;
