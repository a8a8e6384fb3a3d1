//! Ray casting: the noise-free expected range `z_star` of a beam, by exact grid traversal.
//!
//! `ray_cast(m, x)` is line 4 of the chapter's `learn_observation_model` box, and the
//! geometry every beam-model density is conditioned on. The traversal is Amanatides and
//! Woo's: step from cell boundary to cell boundary along the ray, always crossing the
//! nearer of the next vertical and horizontal grid lines, so no occupied cell is
//! skipped and the returned range is the exact distance to the first occupied cell's
//! boundary (no marching step, no sampling error).

use alloc::vec::Vec;
use core::f64::consts::TAU;

use super::grid::OccGrid;
use super::se2::{wrap_angle, Se2};

/// Maximum range of the simulated LiDAR in the clinic and the Tempering Lab, metres.
pub const MAX_RANGE: f64 = 8.0;

/// Range from `(x, y)` along the map-frame direction `angle` to the first occupied
/// cell, capped at `max_range`.
///
/// Conventions: a start point inside an occupied cell (or outside the grid, which
/// counts as occupied) gives 0; a ray leaving the grid stops at the grid's edge, as
/// if the map were walled there. A non-finite point or angle, or a `max_range` that
/// is not a positive finite number, gives 0, so bad input can never loop or return NaN.
pub fn cast_ray(grid: &OccGrid, x: f64, y: f64, angle: f64, max_range: f64) -> f64 {
    if !(x.is_finite() && y.is_finite() && angle.is_finite() && max_range.is_finite())
        || max_range <= 0.0
    {
        return 0.0;
    }
    cast_ray_dir(grid, x, y, libm::cos(angle), libm::sin(angle), max_range)
}

/// [`cast_ray`] along a unit direction `(dir_x, dir_y)` given by its components,
/// for callers that already hold the cosine and sine (inputs assumed finite).
fn cast_ray_dir(grid: &OccGrid, x: f64, y: f64, dir_x: f64, dir_y: f64, max_range: f64) -> f64 {
    let r = grid.resolution();
    // Position in cell units.
    let (gx, gy) = (x / r, y / r);
    let (cell_x, cell_y) = (libm::floor(gx), libm::floor(gy));
    // Outside an i64's range the point is far outside the grid anyway.
    if !(cell_x.abs() < 1e15 && cell_y.abs() < 1e15) {
        return 0.0;
    }
    let (mut ix, mut iy) = (cell_x as i64, cell_y as i64);
    if grid.is_occupied(ix, iy) {
        return 0.0;
    }
    // For each axis: the step direction, the ray parameter (metres) at which the
    // next grid line is crossed, and the parameter increment between grid lines.
    let axis = |dir: f64, g: f64, cell: f64| -> (i64, f64, f64) {
        if dir > 0.0 {
            (1, (cell + 1.0 - g) * r / dir, r / dir)
        } else if dir < 0.0 {
            (-1, (g - cell) * r / -dir, r / -dir)
        } else {
            (0, f64::INFINITY, f64::INFINITY)
        }
    };
    let (step_x, mut next_x, delta_x) = axis(dir_x, gx, cell_x);
    let (step_y, mut next_y, delta_y) = axis(dir_y, gy, cell_y);
    // Every iteration moves to a neighbouring cell, and the grid is finite, so the
    // walk leaves it (an occupied "cell") after at most width + height + 2 steps.
    loop {
        let t = if next_x < next_y {
            ix += step_x;
            let t = next_x;
            next_x += delta_x;
            t
        } else {
            iy += step_y;
            let t = next_y;
            next_y += delta_y;
            t
        };
        if t >= max_range {
            return max_range;
        }
        if grid.is_occupied(ix, iy) {
            return t;
        }
    }
}

/// The beam directions of the simulated LiDAR, relative to the robot's heading:
/// `n_beams` angles spread evenly over a full 360 degrees, starting straight ahead
/// (`2 pi k / n`, wrapped to `[-pi, pi)`). A full circle suits a small apartment,
/// where a 270-degree field of view would leave the filter blind behind the robot.
/// `n_beams = 0` gives no beams.
pub fn beam_angles(n_beams: usize) -> Vec<f64> {
    (0..n_beams)
        .map(|k| wrap_angle(TAU * k as f64 / n_beams as f64))
        .collect()
}

/// Expected ranges `z_star` for every beam of a scan taken at `pose`: beam `k` points
/// along `pose.theta + angles[k]`. The sensor sits at the robot's centre. Conventions
/// (zero for bad input, capping at `max_range`) are those of [`cast_ray`].
pub fn expected_ranges(grid: &OccGrid, pose: &Se2, angles: &[f64], max_range: f64) -> Vec<f64> {
    angles
        .iter()
        .map(|&a| cast_ray(grid, pose.x, pose.y, pose.theta + a, max_range))
        .collect()
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use core::f64::consts::PI;
    use inloop_core::Rng;

    /// A 4 m x 3 m room: 10 cm walls on all sides, free interior [0.1, 3.9] x [0.1, 2.9].
    fn box_room() -> OccGrid {
        let mut g = OccGrid::new(80, 60, 0.05).unwrap();
        g.fill_rect(0.0, 0.0, 4.0, 0.1).unwrap();
        g.fill_rect(0.0, 2.9, 4.0, 3.0).unwrap();
        g.fill_rect(0.0, 0.0, 0.1, 3.0).unwrap();
        g.fill_rect(3.9, 0.0, 4.0, 3.0).unwrap();
        g
    }

    /// Distance from an interior point to the wall faces of the box, by geometry:
    /// the smaller of the parameters at which the ray meets x = 0.1 / 3.9 and y = 0.1 / 2.9.
    fn analytic_box_range(x: f64, y: f64, angle: f64) -> f64 {
        let (c, s) = (libm::cos(angle), libm::sin(angle));
        let tx = if c > 0.0 {
            (3.9 - x) / c
        } else if c < 0.0 {
            (0.1 - x) / c
        } else {
            f64::INFINITY
        };
        let ty = if s > 0.0 {
            (2.9 - y) / s
        } else if s < 0.0 {
            (0.1 - y) / s
        } else {
            f64::INFINITY
        };
        tx.min(ty)
    }

    #[test]
    fn axis_aligned_rays_hit_the_walls_exactly() {
        let g = box_room();
        let (x, y) = (1.23, 0.87);
        assert!((cast_ray(&g, x, y, 0.0, 10.0) - (3.9 - x)).abs() < 1e-9);
        assert!((cast_ray(&g, x, y, PI, 10.0) - (x - 0.1)).abs() < 1e-9);
        assert!((cast_ray(&g, x, y, PI / 2.0, 10.0) - (2.9 - y)).abs() < 1e-9);
        assert!((cast_ray(&g, x, y, -PI / 2.0, 10.0) - (y - 0.1)).abs() < 1e-9);
        // Capped at max range, and zero from inside a wall.
        assert_eq!(cast_ray(&g, x, y, 0.0, 1.0), 1.0);
        assert_eq!(cast_ray(&g, 0.05, 1.0, 0.0, 8.0), 0.0);
        assert_eq!(cast_ray(&g, x, y, f64::NAN, 8.0), 0.0);
        assert_eq!(cast_ray(&g, x, y, 0.0, -1.0), 0.0);
    }

    #[test]
    fn random_rays_match_the_analytic_range() {
        // Wall faces lie on grid lines, so the exact traversal must be exact up to
        // rounding, far inside the one-cell tolerance a marching caster would need.
        let g = box_room();
        let mut rng = Rng::seed_from_u64(5);
        for _ in 0..2000 {
            let x = rng.uniform(0.15, 3.85);
            let y = rng.uniform(0.15, 2.85);
            let angle = rng.uniform(-PI, PI);
            let cast = cast_ray(&g, x, y, angle, 10.0);
            let truth = analytic_box_range(x, y, angle);
            assert!(
                (cast - truth).abs() < 1e-9,
                "({x}, {y}, {angle}): {cast} vs {truth}"
            );
        }
    }

    /// Entry and exit parameters of the ray `(x, y) + t (c, s)` through the box
    /// `[x0, x1] x [y0, y1]` (slab method), or `None` if the line misses it.
    fn slab(x: f64, y: f64, c: f64, s: f64, lo: (f64, f64), hi: (f64, f64)) -> Option<(f64, f64)> {
        let mut t_in = f64::NEG_INFINITY;
        let mut t_out = f64::INFINITY;
        for (p, d, a, b) in [(x, c, lo.0, hi.0), (y, s, lo.1, hi.1)] {
            if d == 0.0 {
                if p < a || p > b {
                    return None;
                }
            } else {
                let (t0, t1) = ((a - p) / d, (b - p) / d);
                t_in = t_in.max(t0.min(t1));
                t_out = t_out.min(t0.max(t1));
            }
        }
        (t_in <= t_out).then_some((t_in, t_out))
    }

    #[test]
    fn traversal_agrees_with_brute_force_box_intersection() {
        // A different algorithm: intersect the ray with every occupied cell as a box
        // and take the nearest entry; the grid's edge counts as a wall.
        let mut rng = Rng::seed_from_u64(9);
        let cells: Vec<bool> = (0..40 * 40).map(|_| rng.next_f64() < 0.06).collect();
        let g = OccGrid::from_cells(40, 40, 0.05, cells.clone()).unwrap();
        let mut checked = 0;
        while checked < 300 {
            let (x, y) = (rng.uniform(0.0, 2.0), rng.uniform(0.0, 2.0));
            if !g.is_free_point(x, y) {
                continue;
            }
            let angle = rng.uniform(-PI, PI);
            let (c, s) = (libm::cos(angle), libm::sin(angle));
            let mut nearest = slab(x, y, c, s, (0.0, 0.0), (2.0, 2.0)).map_or(0.0, |(_, out)| out);
            for iy in 0..40 {
                for ix in 0..40 {
                    if !cells[iy * 40 + ix] {
                        continue;
                    }
                    let lo = (ix as f64 * 0.05, iy as f64 * 0.05);
                    let hi = (lo.0 + 0.05, lo.1 + 0.05);
                    if let Some((t_in, t_out)) = slab(x, y, c, s, lo, hi) {
                        if t_out >= 0.0 {
                            nearest = nearest.min(t_in.max(0.0));
                        }
                    }
                }
            }
            let cast = cast_ray(&g, x, y, angle, 3.0);
            assert!(
                (cast - nearest.min(3.0)).abs() < 1e-9,
                "{cast} vs brute force {nearest}"
            );
            checked += 1;
        }
    }

    #[test]
    fn beam_angles_cover_the_circle_evenly() {
        let a = beam_angles(16);
        assert_eq!(a.len(), 16);
        assert_eq!(a[0], 0.0);
        for (k, &angle) in a.iter().enumerate() {
            let expected = wrap_angle(2.0 * PI * k as f64 / 16.0);
            assert!((angle - expected).abs() < 1e-15);
            assert!((-PI..PI).contains(&angle));
        }
        assert!(beam_angles(0).is_empty());
        let pose = Se2::new(2.0, 1.5, 0.3);
        let z = expected_ranges(&box_room(), &pose, &a, 8.0);
        for (z_k, &a_k) in z.iter().zip(&a) {
            assert!((z_k - analytic_box_range(2.0, 1.5, 0.3 + a_k)).abs() < 1e-9);
        }
    }
}
