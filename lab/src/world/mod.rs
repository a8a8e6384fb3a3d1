//! The world the filters live in: poses, the occupancy grid, the Apartment, ray
//! casting, the distance transform, free-space sampling, the likelihood field and the
//! scene cache.
//!
//! Everything here is geometry computed once so that the chapter's densities can be
//! evaluated cheaply many times: `z_star` by exact ray casting, the distance to the
//! nearest obstacle by an exact linear-time distance transform.

pub mod apartment;
pub mod edt;
pub mod free_space;
pub mod grid;
pub mod likelihood_field;
pub mod raycast;
pub mod scene;
pub mod se2;

pub use apartment::{
    apartment, apartment_walls, Block, APARTMENT_DEPTH, APARTMENT_FURNITURE, APARTMENT_WALLS,
    APARTMENT_WIDTH, PATROL_LOOP,
};
pub use edt::DistanceField;
pub use free_space::{cell_clearance, sample_free_pose, FreeSpace};
pub use grid::{OccGrid, MAX_CELLS, RESOLUTION};
pub use likelihood_field::{beam_directions, LikelihoodField, LikelihoodFieldTable};
pub use raycast::{beam_angles, cast_ray, expected_ranges, MAX_RANGE};
pub use scene::Scene;
pub use se2::{wrap_angle, Se2};
