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

pub use apartment::*;
pub use edt::*;
pub use free_space::*;
pub use grid::*;
pub use likelihood_field::*;
pub use raycast::*;
pub use scene::*;
pub use se2::*;
