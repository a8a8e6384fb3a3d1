//! nav2's likelihood-field distances, `map_update_cspace`: every occupied cell is queued
//! at distance 0, and each cell taken from the top of the queue offers its four
//! neighbours the distance between their centres and the obstacle it was itself reached
//! from. A neighbour is taken the first time it is offered (never improved later), and
//! only within `cell_radius = int(max_occ_dist / scale)` cells of that obstacle; cells
//! never reached keep `max_occ_dist`. This is not an exact distance transform: a cell
//! keeps the distance to whichever obstacle's wave reached it first, and ties are decided
//! by the queue's order ([`StdHeap`], libstdc++'s).
//!
//! Two details of nav2's loop are kept. It reads the top, pushes the neighbours, and only
//! then pops: if a pushed neighbour has a smaller key it is now the top and is popped
//! unexpanded, while the cell just expanded stays queued and is expanded again later.
//! And the obstacles' own queue key: since nav2 PR #4941 (`def640f3d`) the obstacle
//! cells are pushed with a `CellData` whose `occ_dist` key is never set (an
//! uninitialized read); before it, and in ROS 1's amcl, the comparator read the cell's
//! distance, 0. We emulate the key of 0.

use alloc::vec;
use alloc::vec::Vec;

use super::cells::{Nav2Map, OCCUPIED};
use super::heap::{Keyed, StdHeap};

/// One queued cell (`CellData`): where it is, the obstacle it was reached from, its key.
#[derive(Debug, Clone, Copy, PartialEq)]
struct CellData {
    i: i64,
    j: i64,
    src_i: i64,
    src_j: i64,
    key: f32,
}

impl Keyed for CellData {
    fn key(&self) -> f32 {
        self.key
    }
}

/// The likelihood field nav2 computes: each cell's `occ_dist` (float32, as `map_cell_t`
/// stores it) and the cap.
#[derive(Debug, Clone, PartialEq)]
pub struct OccDist {
    /// `occ_dist` per cell, `MAP_INDEX` order.
    pub dist: Vec<f32>,
    /// `laser_likelihood_max_dist`: unreached cells hold it as a float32, off-map
    /// endpoints get it as the double.
    pub max_occ_dist: f64,
    /// `int(max_occ_dist / scale)`: the farthest a distance reaches, in cells.
    pub cell_radius: i64,
}

impl OccDist {
    /// The `occ_dist` nav2's likelihood field reads for cell `(i, j)`: the cell's, or
    /// `max_occ_dist` off the map.
    pub fn at(&self, map: &Nav2Map, i: i64, j: i64) -> f64 {
        if map.valid(i, j) {
            self.dist
                .get(map.index(i, j))
                .map_or(self.max_occ_dist, |&d| f64::from(d))
        } else {
            self.max_occ_dist
        }
    }
}

/// `map_update_cspace(map, max_occ_dist)` (see the module docs).
pub fn update_cspace(map: &Nav2Map, max_occ_dist: f64) -> OccDist {
    let n = map.occ_state.len();
    let cap = max_occ_dist as f32;
    let mut dist = vec![cap; n];
    let mut marked = vec![false; n];
    // C converts the double quotient to int by truncation.
    let cell_radius = (max_occ_dist / map.scale) as i64;
    let mut q: StdHeap<CellData> = StdHeap::new();
    for i in 0..map.size_x {
        for j in 0..map.size_y {
            let k = map.index(i, j);
            if map.occ_state[k] == OCCUPIED {
                dist[k] = 0.0;
                marked[k] = true;
                q.push(CellData {
                    i,
                    j,
                    src_i: i,
                    src_j: j,
                    key: 0.0,
                });
            }
        }
    }
    let mut enqueue = |q: &mut StdHeap<CellData>, i: i64, j: i64, src: &CellData| {
        let k = map.index(i, j);
        if marked[k] {
            return;
        }
        let (di, dj) = ((i - src.src_i).abs(), (j - src.src_j).abs());
        // nav2's table entry sqrt(di² + dj²), computed from the integer sum.
        let distance = libm::sqrt((di * di + dj * dj) as f64);
        if distance > cell_radius as f64 {
            return;
        }
        let d = (distance * map.scale) as f32;
        dist[k] = d;
        q.push(CellData {
            i,
            j,
            src_i: src.src_i,
            src_j: src.src_j,
            key: d,
        });
        marked[k] = true;
    };
    while let Some(cur) = q.top() {
        if cur.i > 0 {
            enqueue(&mut q, cur.i - 1, cur.j, &cur);
        }
        if cur.j > 0 {
            enqueue(&mut q, cur.i, cur.j - 1, &cur);
        }
        if cur.i < map.size_x - 1 {
            enqueue(&mut q, cur.i + 1, cur.j, &cur);
        }
        if cur.j < map.size_y - 1 {
            enqueue(&mut q, cur.i, cur.j + 1, &cur);
        }
        q.pop();
    }
    OccDist {
        dist,
        max_occ_dist,
        cell_radius,
    }
}
