//! The Apartment: the two-bedroom flat every widget of the chapter localizes in.
//!
//! The plan is data, not pixels: a list of named rectangles in metres ([`APARTMENT_WALLS`]
//! and [`APARTMENT_FURNITURE`]) rasterized at 5 cm cells by [`apartment`]. To move a
//! wall or a sofa, edit a line below.
//!
//! ```text
//!  y = 8 m ┌──────────────────────┬───────────┬──────────────────────┐
//!          │ BEDROOM 1  [wardrobe]│ [bathtub] │[wardrobe][desk]      │
//!          │ [double               │           │            [single  │
//!          │  bed]                 │ [wc] [sink]│           bed]     │
//!  y = 5 m ├──────────┤ door ├────┴─┤door├────┴─┤ door ├──────────────┤
//!          │ HALL                                                 [shoes]
//!  y = 3.9 ├──────────┤ door ├──────────────────────────┤ door ├──────┤
//!          │[shelf]                          │     KITCHEN   [counter]│
//!          │      [coffee table]  [dining    │                        │
//!          │ [sofa]    LIVING ROOM  table]   │ [counter ────────────] │
//!  y = 0   └─────────────────────────────────┴────────────────────────┘
//!          x = 0                           x = 6.4                x = 10 m
//! ```
//!
//! Outer walls are 20 cm thick and fill the grid's border, so the flat is closed: no
//! ray from inside escapes and no free cell lies outside the walls (the front door is
//! drawn shut). Inner walls are 10 cm thick; doorways are 0.8-0.9 m wide; the kitchen is
//! the living room's east corner, behind a partial wall that leaves a 1.6 m opening.

use super::grid::{OccGrid, RESOLUTION};

/// A named axis-aligned rectangle of the floor plan, corners in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Block {
    /// What the rectangle is (for readers and for drawing labels).
    pub name: &'static str,
    /// Lower-left corner x, metres.
    pub x0: f64,
    /// Lower-left corner y, metres.
    pub y0: f64,
    /// Upper-right corner x, metres.
    pub x1: f64,
    /// Upper-right corner y, metres.
    pub y1: f64,
}

const fn block(name: &'static str, x0: f64, y0: f64, x1: f64, y1: f64) -> Block {
    Block {
        name,
        x0,
        y0,
        x1,
        y1,
    }
}

/// Width of the Apartment, metres (x extent of the grid).
pub const APARTMENT_WIDTH: f64 = 10.0;
/// Depth of the Apartment, metres (y extent of the grid).
pub const APARTMENT_DEPTH: f64 = 8.0;

/// The walls of the Apartment. Door openings are the gaps between segments.
pub const APARTMENT_WALLS: &[Block] = &[
    // Outer shell, 20 cm, flush with the grid's border.
    block("outer wall south", 0.0, 0.0, 10.0, 0.2),
    block("outer wall north", 0.0, 7.8, 10.0, 8.0),
    block("outer wall west", 0.0, 0.0, 0.2, 8.0),
    block("outer wall east", 9.8, 0.0, 10.0, 8.0),
    // Hall, south side: living-room door x 2.3-3.2, kitchen door x 8.0-8.9.
    block("hall south wall, west part", 0.2, 3.8, 2.3, 3.9),
    block("hall south wall, middle part", 3.2, 3.8, 8.0, 3.9),
    block("hall south wall, east part", 8.9, 3.8, 9.8, 3.9),
    // Hall, north side: bedroom-1 door x 2.8-3.7, bathroom door x 4.6-5.4,
    // bedroom-2 door x 6.5-7.4.
    block("hall north wall, west part", 0.2, 5.0, 2.8, 5.1),
    block("hall north wall, bedroom 1 to bathroom", 3.7, 5.0, 4.6, 5.1),
    block("hall north wall, bathroom to bedroom 2", 5.4, 5.0, 6.5, 5.1),
    block("hall north wall, east part", 7.4, 5.0, 9.8, 5.1),
    // Between the rooms north of the hall.
    block("wall bedroom 1 / bathroom", 4.0, 5.1, 4.1, 7.8),
    block("wall bathroom / bedroom 2", 6.0, 5.1, 6.1, 7.8),
    // Partial wall between the living room and the kitchen corner (open above y = 2.2).
    block("kitchen partition", 6.4, 0.2, 6.5, 2.2),
];

/// The furniture of the Apartment: solid blocks a LiDAR sees and a robot avoids.
pub const APARTMENT_FURNITURE: &[Block] = &[
    // Living room (x 0.2-6.4, y 0.2-3.8).
    block("sofa", 0.6, 0.2, 2.8, 1.1),
    block("coffee table", 1.2, 1.6, 2.2, 2.1),
    block("bookshelf", 0.2, 1.8, 0.5, 3.4),
    block("dining table", 4.0, 1.4, 5.4, 2.4),
    // Kitchen corner (x 6.5-9.8, y 0.2-3.8): an L-shaped counter.
    block("kitchen counter, east wall", 9.2, 0.2, 9.8, 3.0),
    block("kitchen counter, south wall", 6.5, 0.2, 9.2, 0.8),
    // Hall (y 3.9-5.0), by the front door.
    block("shoe cabinet", 9.4, 4.1, 9.8, 4.8),
    // Bedroom 1 (x 0.2-4.0, y 5.1-7.8).
    block("double bed", 0.2, 5.8, 2.2, 7.4),
    block("wardrobe, bedroom 1", 2.6, 7.2, 3.9, 7.8),
    // Bathroom (x 4.1-6.0, y 5.1-7.8).
    block("bathtub", 4.1, 7.1, 5.8, 7.8),
    block("toilet", 4.1, 5.8, 4.5, 6.3),
    block("washbasin", 5.5, 5.8, 6.0, 6.6),
    // Bedroom 2 (x 6.1-9.8, y 5.1-7.8).
    block("single bed", 8.8, 5.5, 9.8, 7.5),
    block("wardrobe, bedroom 2", 6.1, 7.2, 7.5, 7.8),
    block("desk", 7.7, 7.2, 8.6, 7.8),
];

/// The robot's patrol through the Apartment, a closed loop of waypoints (metres):
/// living room, kitchen, out through the kitchen door, along the hall into bedroom 2
/// and back, into bedroom 1 and back, and through the living-room door home.
/// Every leg keeps at least 0.3 m from walls and furniture (a test checks it).
pub const PATROL_LOOP: &[(f64, f64)] = &[
    (3.5, 1.0),   // living room, between sofa and dining table
    (5.9, 0.9),   // south of the dining table
    (5.9, 3.0),   // at the kitchen opening
    (7.5, 2.0),   // kitchen
    (8.45, 3.3),  // before the kitchen door
    (8.45, 4.45), // hall
    (6.95, 4.45), // hall, at the bedroom-2 door
    (6.95, 5.8),  // inside bedroom 2
    (7.8, 6.5),   // bedroom 2, between bed and wardrobe
    (6.95, 5.8),  // back to the door
    (6.95, 4.45), // hall
    (3.25, 4.45), // hall, at the bedroom-1 door
    (3.25, 5.8),  // inside bedroom 1
    (3.1, 6.6),   // bedroom 1, beside the bed
    (3.25, 5.8),  // back to the door
    (3.25, 4.45), // hall
    (2.75, 4.45), // hall, at the living-room door
    (2.75, 3.0),  // living room
];

/// Rasterizes a list of blocks onto a fresh grid of the Apartment's size.
fn rasterize(blocks: &[&[Block]]) -> OccGrid {
    let width = libm::round(APARTMENT_WIDTH / RESOLUTION) as usize;
    let height = libm::round(APARTMENT_DEPTH / RESOLUTION) as usize;
    // Fixed constants, never user input: 200 x 160 cells at 5 cm is a valid grid.
    let mut grid = OccGrid::new(width, height, RESOLUTION).expect("the Apartment's size is valid");
    for list in blocks {
        for b in list.iter() {
            // Corners are finite constants, so filling cannot fail.
            let _ = grid.fill_rect(b.x0, b.y0, b.x1, b.y1);
        }
    }
    grid
}

/// The Apartment as an occupancy grid: 10 m x 8 m at 5 cm (200 x 160 cells), walls and
/// furniture occupied, origin at the south-west outer corner. Intro, F3's Tempering
/// Lab and the clinic all localize in it.
pub fn apartment() -> OccGrid {
    rasterize(&[APARTMENT_WALLS, APARTMENT_FURNITURE])
}

/// The Apartment with walls only (no furniture), for drawing or for an "unfurnished"
/// map a filter could be given when the real flat is furnished.
pub fn apartment_walls() -> OccGrid {
    rasterize(&[APARTMENT_WALLS])
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::world::edt::DistanceField;

    #[test]
    fn apartment_has_the_stated_size_and_is_walled_at_its_border() {
        let g = apartment();
        assert_eq!((g.width(), g.height()), (200, 160));
        assert_eq!(g.resolution(), 0.05);
        assert!((g.size_x() - 10.0).abs() < 1e-12 && (g.size_y() - 8.0).abs() < 1e-12);
        for ix in 0..200 {
            assert!(g.is_occupied(ix, 0) && g.is_occupied(ix, 159));
        }
        for iy in 0..160 {
            assert!(g.is_occupied(0, iy) && g.is_occupied(199, iy));
        }
        // Inner walls are two cells (10 cm) thick: the hall's south wall at x = 5 m.
        let (ix, iy0) = (100, 76); // cell rows 76 and 77 cover y 3.80-3.90
        assert!(g.is_occupied(ix, iy0) && g.is_occupied(ix, iy0 + 1));
        assert!(!g.is_occupied(ix, iy0 - 1) && !g.is_occupied(ix, iy0 + 2));
        // A door is open: the middle of the bathroom door at (5.0, 5.05).
        assert!(g.is_free_point(5.0, 5.05));
        // Furniture is solid: the middle of the sofa.
        assert!(!g.is_free_point(1.7, 0.65));
    }

    #[test]
    fn every_block_lies_inside_the_flat() {
        for b in APARTMENT_WALLS.iter().chain(APARTMENT_FURNITURE) {
            assert!(b.x0 < b.x1 && b.y0 < b.y1, "{}", b.name);
            assert!(b.x0 >= 0.0 && b.x1 <= APARTMENT_WIDTH, "{}", b.name);
            assert!(b.y0 >= 0.0 && b.y1 <= APARTMENT_DEPTH, "{}", b.name);
        }
    }

    #[test]
    fn the_apartment_is_closed() {
        // No ray from a free pose escapes: with an unlimited range every ray stops on an
        // occupied cell that lies inside the grid (not on the "outside is wall" convention).
        use crate::world::free_space::sample_free_pose;
        use crate::world::raycast::cast_ray;
        use inloop_core::Rng;
        let g = apartment();
        let mut rng = Rng::seed_from_u64(17);
        for _ in 0..300 {
            let pose = sample_free_pose(&g, 0.0, &mut rng);
            for k in 0..24 {
                let a = pose.theta + k as f64 * core::f64::consts::TAU / 24.0;
                let t = cast_ray(&g, pose.x, pose.y, a, 1e4);
                assert!(t.is_finite() && t > 0.0 && t < 13.0, "{pose:?} at {a}: {t}");
                let (hx, hy) = (
                    pose.x + (t + 1e-6) * libm::cos(a),
                    pose.y + (t + 1e-6) * libm::sin(a),
                );
                let (ix, iy) = g
                    .world_to_cell(hx, hy)
                    .expect("the hit lies inside the grid");
                assert!(g.is_occupied(ix as i64, iy as i64));
            }
        }
    }

    #[test]
    fn the_patrol_loop_keeps_its_clearance() {
        let g = apartment();
        let field = DistanceField::new(&g);
        let n = PATROL_LOOP.len();
        for k in 0..n {
            let (ax, ay) = PATROL_LOOP[k];
            let (bx, by) = PATROL_LOOP[(k + 1) % n];
            let steps = 200;
            for j in 0..=steps {
                let t = j as f64 / steps as f64;
                let (x, y) = (ax + t * (bx - ax), ay + t * (by - ay));
                let d = field.distance_at(x, y);
                assert!(d >= 0.3, "leg {k} at ({x:.2}, {y:.2}) has clearance {d:.3}");
            }
        }
    }
}
