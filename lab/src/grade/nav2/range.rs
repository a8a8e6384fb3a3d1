//! nav2's expected range, `map_calc_range`: Bresenham's line from the laser's cell to the
//! cell at `max_range`, stopping at the first cell that is not free (unknown and off-map
//! cells count as hits), and checking one cell past the line's end. The range is the
//! distance between the two cells' indices times the scale; a ray that meets nothing
//! returns `max_range` itself.

use super::cells::{Nav2Map, FREE, OCCUPIED};

/// What stopped a ray.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// An occupied cell.
    Occupied,
    /// An unknown cell (AMCL counts it as a hit).
    Unknown,
    /// The edge of the map (off-map cells count as hits).
    OffMap,
    /// Nothing: the range is `max_range`.
    Nothing,
}

/// An expected range and what ended it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeHit {
    /// `map_calc_range`'s value (m).
    pub range: f64,
    /// What the ray stopped at.
    pub stop: Stop,
}

/// Whether the ray stops in cell `(i, j)`, and why.
fn stops(map: &Nav2Map, i: i64, j: i64) -> Option<Stop> {
    match map.state(i, j) {
        None => Some(Stop::OffMap),
        Some(FREE) => None,
        Some(OCCUPIED) => Some(Stop::Occupied),
        Some(_) => Some(Stop::Unknown),
    }
}

/// `map_calc_range(map, ox, oy, oa, max_range)`: the range nav2's beam model expects
/// from `(ox, oy)` along heading `oa`.
pub fn map_calc_range(map: &Nav2Map, ox: f64, oy: f64, oa: f64, max_range: f64) -> f64 {
    calc_range(map, ox, oy, oa, max_range).range
}

/// [`map_calc_range`] with what stopped the ray.
pub fn calc_range(map: &Nav2Map, ox: f64, oy: f64, oa: f64, max_range: f64) -> RangeHit {
    let mut x0 = map.gxwx(ox);
    let mut y0 = map.gywy(oy);
    let mut x1 = map.gxwx(ox + max_range * libm::cos(oa));
    let mut y1 = map.gywy(oy + max_range * libm::sin(oa));
    let steep = (y1 - y0).abs() > (x1 - x0).abs();
    if steep {
        core::mem::swap(&mut x0, &mut y0);
        core::mem::swap(&mut x1, &mut y1);
    }
    let delta_x = (x1 - x0).abs();
    let delta_err = (y1 - y0).abs();
    let mut error = 0i64;
    let (mut x, mut y) = (x0, y0);
    let x_step = if x0 < x1 { 1 } else { -1 };
    let y_step = if y0 < y1 { 1 } else { -1 };
    let hit = |x: i64, y: i64| {
        let (i, j) = if steep { (y, x) } else { (x, y) };
        stops(map, i, j)
    };
    let range = |x: i64, y: i64, stop: Stop| {
        let (dx, dy) = (x - x0, y - y0);
        RangeHit {
            range: libm::sqrt((dx * dx + dy * dy) as f64) * map.scale,
            stop,
        }
    };
    if let Some(stop) = hit(x, y) {
        return range(x, y, stop);
    }
    // One cell past the end: the loop runs until x has gone beyond x1.
    while x != x1 + x_step {
        x += x_step;
        error += delta_err;
        if 2 * error >= delta_x {
            y += y_step;
            error -= delta_x;
        }
        if let Some(stop) = hit(x, y) {
            return range(x, y, stop);
        }
    }
    RangeHit {
        range: max_range,
        stop: Stop::Nothing,
    }
}
