//! A map from a corrected log, for a user who has none: occupancy-grid mapping from the
//! logged poses and scans by hit/visit counting, **never from the scans then graded**.
//!
//! - **The split** ([`MapSplit`]): by time, the first `fraction` of the log's time span
//!   maps and the rest is graded; or interleaved, blocks of `block` scans alternating
//!   (mapping first). A map built from neighbouring scans flatters any model, so
//!   [`Closeness`] measures how near in time and space each graded scan is to the nearest
//!   mapping scan, and the report states it.
//! - **The rule** ([`MapRule`]): each finite reading below the maximum range traces its
//!   ray through the grid (the exact cell traversal): every cell before the endpoint is
//!   visited, the endpoint's cell is hit. A cell is occupied when hits / (hits + visits)
//!   exceeds `occupied_ratio` (default 0.25, GMapping's `occ_thresh`), free when it was
//!   seen at or below it, unknown when no ray reached it. No-return, too-close and
//!   erroneous readings are not used (a no-return says nothing about where free space
//!   ends within a long maximum range).
//! - **The grid**: `resolution` m cells (default 0.05) over every pose and endpoint of the
//!   whole log plus a 1 m margin (so every graded pose lies inside), at most
//!   [`MAX_GRID_CELLS`] cells.
//!
//! Three passes over the log, none holding it: the extent and the time span, the counts
//! from the mapping scans, then (by the caller) the graded scans to the grade.

use crate::csv::ScanRow;
use crate::error::{LogError, LogResult};
use crate::map::{write_map, MapFiles, MAX_GRID_CELLS};

/// Which scans map and which are graded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MapSplit {
    /// The first `fraction` of the time span maps; the rest is graded.
    Time {
        /// In (0, 1).
        fraction: f64,
    },
    /// Blocks of `block` scans alternate, mapping first.
    Interleave {
        /// Scans per block, at least 1.
        block: usize,
    },
}

impl Default for MapSplit {
    fn default() -> Self {
        MapSplit::Time { fraction: 0.5 }
    }
}

/// The mapping rule's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapRule {
    /// Cell size (m).
    pub resolution: f64,
    /// A cell is occupied above this hit / (hit + visit) ratio.
    pub occupied_ratio: f64,
    /// Which scans map.
    pub split: MapSplit,
}

impl Default for MapRule {
    fn default() -> Self {
        MapRule {
            resolution: 0.05,
            occupied_ratio: 0.25,
            split: MapSplit::default(),
        }
    }
}

/// The first pass: the log's time span, its scan count and its extent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Survey {
    /// Scans.
    pub scans: usize,
    /// First and last stamp (s).
    pub span: (f64, f64),
    /// `(x_min, x_max, y_min, y_max)` over poses and finite endpoints (m).
    pub extent: (f64, f64, f64, f64),
}

impl Survey {
    /// An empty survey, to [`add`](Survey::add) scans to.
    pub fn new() -> Survey {
        Survey {
            scans: 0,
            span: (f64::INFINITY, f64::NEG_INFINITY),
            extent: (
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ),
        }
    }

    /// Takes in one scan.
    pub fn add(&mut self, r: &ScanRow) {
        self.scans += 1;
        self.span = (self.span.0.min(r.stamp), self.span.1.max(r.stamp));
        let mut grow = |x: f64, y: f64| {
            let e = &mut self.extent;
            *e = (e.0.min(x), e.1.max(x), e.2.min(y), e.3.max(y));
        };
        grow(r.pose[0], r.pose[1]);
        for (k, &z) in r.ranges.iter().enumerate() {
            if usable(r, z) {
                let a = r.pose[2] + r.angle_min + k as f64 * r.angle_increment;
                grow(r.pose[0] + z * a.cos(), r.pose[1] + z * a.sin());
            }
        }
    }
}

impl Default for Survey {
    fn default() -> Self {
        Survey::new()
    }
}

/// Is reading `z` of `r` used for mapping: finite, above `range_min`, below `range_max`?
fn usable(r: &ScanRow, z: f64) -> bool {
    z.is_finite() && z > r.range_min && z < r.range_max
}

/// Which part the `index`-th scan (0-based, log order) stamped `stamp` belongs to.
pub fn maps(split: MapSplit, survey: &Survey, index: usize, stamp: f64) -> bool {
    match split {
        MapSplit::Time { fraction } => {
            stamp < survey.span.0 + fraction * (survey.span.1 - survey.span.0)
        }
        MapSplit::Interleave { block } => (index / block.max(1)) % 2 == 0,
    }
}

/// The hit and visit counts of the mapping scans.
#[derive(Debug, Clone)]
pub struct Mapper {
    rule: MapRule,
    origin: (f64, f64),
    width: usize,
    height: usize,
    hits: Vec<u32>,
    visits: Vec<u32>,
    /// The mapping scans' positions and stamps, for [`Closeness`].
    poses: Vec<(f64, f64, f64)>,
}

impl Mapper {
    /// A grid over `survey`'s extent plus a 1 m margin, checked against the cell limit
    /// before it is allocated.
    pub fn new(file: &str, survey: &Survey, rule: MapRule) -> LogResult<Mapper> {
        if !(rule.resolution > 0.0 && rule.resolution.is_finite()) {
            return Err(LogError::file(
                file,
                format!("the map resolution {} m is not positive", rule.resolution),
            ));
        }
        if !(0.0..1.0).contains(&rule.occupied_ratio) {
            return Err(LogError::file(
                file,
                format!(
                    "the occupied ratio {} is not in [0, 1)",
                    rule.occupied_ratio
                ),
            ));
        }
        if let MapSplit::Time { fraction } = rule.split {
            if !(fraction > 0.0 && fraction < 1.0) {
                return Err(LogError::file(
                    file,
                    format!("the mapping fraction {fraction} is not in (0, 1)"),
                ));
            }
        }
        let (x0, x1, y0, y1) = survey.extent;
        if survey.scans == 0 || !(x0.is_finite() && y0.is_finite()) {
            return Err(LogError::file(
                file,
                "the log has no scan to build a map from",
            ));
        }
        let margin = 1.0;
        let origin = (x0 - margin, y0 - margin);
        let cells = |lo: f64, hi: f64| ((hi - lo + 2.0 * margin) / rule.resolution).ceil() + 1.0;
        let (w, h) = (cells(x0, x1), cells(y0, y1));
        if w * h > MAX_GRID_CELLS as f64 {
            return Err(LogError::file(
                file,
                format!(
                    "the log spans {:.1} x {:.1} m: {w} x {h} cells at {} m, more than the {MAX_GRID_CELLS} a map may have (coarsen the resolution)",
                    x1 - x0,
                    y1 - y0,
                    rule.resolution
                ),
            ));
        }
        let (width, height) = (w as usize, h as usize);
        Ok(Mapper {
            rule,
            origin,
            width,
            height,
            hits: vec![0; width * height],
            visits: vec![0; width * height],
            poses: Vec::new(),
        })
    }

    fn cell(&self, x: f64, y: f64) -> Option<(i64, i64)> {
        let cx = ((x - self.origin.0) / self.rule.resolution).floor();
        let cy = ((y - self.origin.1) / self.rule.resolution).floor();
        (cx >= 0.0 && cy >= 0.0 && cx < self.width as f64 && cy < self.height as f64)
            .then_some((cx as i64, cy as i64))
    }

    /// Counts one mapping scan's rays.
    pub fn add(&mut self, r: &ScanRow) {
        self.poses.push((r.pose[0], r.pose[1], r.stamp));
        let Some(start) = self.cell(r.pose[0], r.pose[1]) else {
            return;
        };
        for (k, &z) in r.ranges.iter().enumerate() {
            if !usable(r, z) {
                continue;
            }
            let a = r.pose[2] + r.angle_min + k as f64 * r.angle_increment;
            let (ex, ey) = (r.pose[0] + z * a.cos(), r.pose[1] + z * a.sin());
            let Some(end) = self.cell(ex, ey) else {
                continue;
            };
            let res = self.rule.resolution;
            let local = |x: f64, o: f64| (x - o) / res;
            traverse(
                (
                    local(r.pose[0], self.origin.0),
                    local(r.pose[1], self.origin.1),
                ),
                start,
                end,
                a,
                |(cx, cy)| {
                    let i = cy as usize * self.width + cx as usize;
                    self.visits[i] = self.visits[i].saturating_add(1);
                },
            );
            let i = end.1 as usize * self.width + end.0 as usize;
            self.hits[i] = self.hits[i].saturating_add(1);
        }
    }

    /// Mapping scans counted.
    pub fn scans(&self) -> usize {
        self.poses.len()
    }

    /// The map as map_saver's files, and its occupied, free and unknown cell counts.
    pub fn finish(&self, stem: &str) -> (MapFiles, [usize; 3]) {
        let mut counts = [0usize; 3];
        let data: Vec<i8> = self
            .hits
            .iter()
            .zip(&self.visits)
            .map(|(&h, &v)| {
                let seen = u64::from(h) + u64::from(v);
                if seen == 0 {
                    counts[2] += 1;
                    -1
                } else if f64::from(h) / seen as f64 > self.rule.occupied_ratio {
                    counts[0] += 1;
                    100
                } else {
                    counts[1] += 1;
                    0
                }
            })
            .collect();
        let files = write_map(
            self.width as u32,
            self.height as u32,
            &data,
            self.rule.resolution as f32,
            [self.origin.0, self.origin.1, 0.0],
            stem,
        );
        (files, counts)
    }

    /// A tracker of how close graded scans come to the mapping scans.
    pub fn closeness(&self) -> Closeness {
        let mut by_x: Vec<(f64, f64)> = self.poses.iter().map(|p| (p.0, p.1)).collect();
        by_x.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut stamps: Vec<f64> = self.poses.iter().map(|p| p.2).collect();
        stamps.sort_by(f64::total_cmp);
        Closeness {
            by_x,
            stamps,
            space: Vec::new(),
            time: Vec::new(),
        }
    }
}

/// The cells a ray from `p` (grid units) in cell `start` along `angle` passes before
/// reaching cell `end` (exclusive), by Amanatides and Woo's traversal.
fn traverse(
    p: (f64, f64),
    start: (i64, i64),
    end: (i64, i64),
    angle: f64,
    mut visit: impl FnMut((i64, i64)),
) {
    let (dx, dy) = (angle.cos(), angle.sin());
    let step = |d: f64| if d > 0.0 { 1 } else { -1 };
    let (sx, sy) = (step(dx), step(dy));
    let next = |c: i64, s: i64| if s > 0 { (c + 1) as f64 } else { c as f64 };
    let t_of = |edge: f64, o: f64, d: f64| {
        if d == 0.0 {
            f64::INFINITY
        } else {
            (edge - o) / d
        }
    };
    let (mut cx, mut cy) = start;
    let mut tx = t_of(next(cx, sx), p.0, dx);
    let mut ty = t_of(next(cy, sy), p.1, dy);
    let (ddx, ddy) = (
        if dx == 0.0 {
            f64::INFINITY
        } else {
            1.0 / dx.abs()
        },
        if dy == 0.0 {
            f64::INFINITY
        } else {
            1.0 / dy.abs()
        },
    );
    let limit = (start.0 - end.0).unsigned_abs() + (start.1 - end.1).unsigned_abs() + 2;
    for _ in 0..limit {
        if (cx, cy) == end {
            return;
        }
        visit((cx, cy));
        if tx < ty {
            cx += sx;
            tx += ddx;
        } else {
            cy += sy;
            ty += ddy;
        }
    }
}

/// How near each graded scan is, in space and in time, to the nearest mapping scan.
#[derive(Debug, Clone)]
pub struct Closeness {
    by_x: Vec<(f64, f64)>,
    stamps: Vec<f64>,
    space: Vec<f64>,
    time: Vec<f64>,
}

fn nearest_sorted(v: &[f64], t: f64) -> f64 {
    let i = v.partition_point(|&u| u < t);
    let mut best = f64::INFINITY;
    for j in [i.wrapping_sub(1), i] {
        if let Some(&u) = v.get(j) {
            best = best.min((u - t).abs());
        }
    }
    best
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

impl Closeness {
    /// Takes in one graded scan.
    pub fn add(&mut self, r: &ScanRow) {
        let (x, y) = (r.pose[0], r.pose[1]);
        let i = self.by_x.partition_point(|p| p.0 < x);
        let mut best = f64::INFINITY;
        for p in self.by_x[i..].iter() {
            if p.0 - x > best {
                break;
            }
            best = best.min(((p.0 - x).powi(2) + (p.1 - y).powi(2)).sqrt());
        }
        for p in self.by_x[..i].iter().rev() {
            if x - p.0 > best {
                break;
            }
            best = best.min(((p.0 - x).powi(2) + (p.1 - y).powi(2)).sqrt());
        }
        self.space.push(best);
        self.time.push(nearest_sorted(&self.stamps, r.stamp));
    }

    /// Graded scans taken in.
    pub fn scans(&self) -> usize {
        self.space.len()
    }

    /// One sentence: the median and the smallest distance (m) and time gap (s) from a
    /// graded scan to the nearest mapping scan, and how many graded scans lie within 0.5 m
    /// of one.
    pub fn describe(&self) -> String {
        let near = self.space.iter().filter(|&&d| d <= 0.5).count();
        let min = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
        let (ms, mt) = (min(&self.space), min(&self.time));
        let mut space = self.space.clone();
        let mut time = self.time.clone();
        format!(
            "a graded scan lies {:.2} m (median; smallest {:.2} m) and {:.2} s (median; smallest {:.2} s) from the nearest mapping scan; {near} of {} graded scans lie within 0.5 m of one, where the map was drawn by neighbouring scans and flatters the model",
            median(&mut space),
            ms,
            median(&mut time),
            mt,
            self.space.len()
        )
    }
}

/// A map built from a log's mapping part, and the split applied to its graded part.
#[derive(Debug, Clone)]
pub struct LogMap {
    /// The map's files.
    pub files: MapFiles,
    /// The first pass's survey.
    pub survey: Survey,
    /// The rule and the split.
    pub rule: MapRule,
    /// Mapping scans, and the occupied, free and unknown cells.
    pub mapping_scans: usize,
    /// The cell counts: occupied, free, unknown.
    pub cells: [usize; 3],
    closeness: Closeness,
    next: usize,
}

/// One pass over a log: every scan, in log order, to the sink.
pub type Pass<'a> = dyn FnMut(&mut dyn FnMut(&ScanRow) -> LogResult<()>) -> LogResult<()> + 'a;

/// Builds the map from the mapping part of the log `pass` reads (two passes: the survey,
/// then the counts), named `{stem}.yaml` / `{stem}.pgm`.
pub fn map_from_log(
    file: &str,
    rule: MapRule,
    stem: &str,
    pass: &mut Pass<'_>,
) -> LogResult<LogMap> {
    let mut survey = Survey::new();
    pass(&mut |r| {
        survey.add(r);
        Ok(())
    })?;
    let mut mapper = Mapper::new(file, &survey, rule)?;
    let mut index = 0usize;
    pass(&mut |r| {
        if maps(rule.split, &survey, index, r.stamp) {
            mapper.add(r);
        }
        index += 1;
        Ok(())
    })?;
    let (files, cells) = mapper.finish(stem);
    Ok(LogMap {
        files,
        survey,
        rule,
        mapping_scans: mapper.scans(),
        cells,
        closeness: mapper.closeness(),
        next: 0,
    })
}

impl LogMap {
    /// Takes the log's next scan (a third pass, in the same order): `true` if it is to be
    /// graded (and measured against the mapping scans), `false` if it built the map.
    pub fn graded(&mut self, r: &ScanRow) -> bool {
        let index = self.next;
        self.next += 1;
        if maps(self.rule.split, &self.survey, index, r.stamp) {
            return false;
        }
        self.closeness.add(r);
        true
    }

    /// The report's sentence: how the map was built, and how close the graded scans lie to
    /// the mapping scans (after the third pass).
    pub fn describe(&self) -> String {
        let split = match self.rule.split {
            MapSplit::Time { fraction } => format!(
                "the first {:.0}% of its time span, {:.3} to {:.3} s",
                fraction * 100.0,
                self.survey.span.0,
                self.survey.span.0 + fraction * (self.survey.span.1 - self.survey.span.0)
            ),
            MapSplit::Interleave { block } => format!("alternate blocks of {block} scans"),
        };
        let [occupied, free, unknown] = self.cells;
        format!(
            "the map {} was built from {} of the log's {} scans ({split}) by hit/visit counting at {} m, a cell occupied above a hit ratio of {}: {occupied} occupied, {free} free, {unknown} unknown cells; only the other {} scans are graded, and {}",
            self.files.yaml_name,
            self.mapping_scans,
            self.survey.scans,
            self.rule.resolution,
            self.rule.occupied_ratio,
            self.survey.scans - self.mapping_scans,
            self.closeness.describe()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(stamp: f64, x: f64, ranges: Vec<f64>) -> ScanRow {
        ScanRow {
            stamp,
            origin: crate::error::Place::File,
            pose: [x, 0.0, 0.0],
            angle_min: 0.0,
            angle_increment: std::f64::consts::FRAC_PI_2,
            range_min: 0.0,
            range_max: 10.0,
            ranges,
        }
    }

    #[test]
    fn a_wall_ahead_is_mapped_occupied_and_the_way_to_it_free() {
        // Facing +x, a wall 2 m ahead; the other beams return nothing.
        let rows: Vec<ScanRow> = (0..10)
            .map(|k| row(k as f64, 0.0, vec![2.0, f64::INFINITY, 10.0, f64::NAN]))
            .collect();
        let mut survey = Survey::new();
        rows.iter().for_each(|r| survey.add(r));
        assert_eq!(survey.extent, (0.0, 2.0, 0.0, 0.0));
        let rule = MapRule {
            resolution: 0.5,
            ..MapRule::default()
        };
        let mut m = Mapper::new("t.log", &survey, rule).unwrap();
        for (i, r) in rows.iter().enumerate() {
            if maps(rule.split, &survey, i, r.stamp) {
                m.add(r);
            }
        }
        assert_eq!(m.scans(), 5);
        let (files, [occupied, free, unknown]) = m.finish("map");
        assert_eq!(occupied, 1);
        // The laser's own cell and the three between it and the wall.
        assert_eq!(free, 4);
        assert_eq!(occupied + free + unknown, m.width * m.height);
        assert!(files.yaml.contains("resolution: 0.5\n"), "{}", files.yaml);
        let mut c = m.closeness();
        for r in rows.iter().skip(5) {
            c.add(r);
        }
        assert_eq!(c.scans(), 5);
        let text = c.describe();
        assert!(text.starts_with("a graded scan lies 0.00 m (median; smallest 0.00 m) and 3.00 s (median; smallest 1.00 s)"), "{text}");
        assert!(
            text.contains("5 of 5 graded scans lie within 0.5 m"),
            "{text}"
        );
    }

    #[test]
    fn the_interleave_alternates_blocks_and_bad_settings_are_refused() {
        let mut survey = Survey::new();
        survey.add(&row(0.0, 0.0, vec![1.0]));
        let split = MapSplit::Interleave { block: 2 };
        let parts: Vec<bool> = (0..6).map(|i| maps(split, &survey, i, 0.0)).collect();
        assert_eq!(parts, [true, true, false, false, true, true]);
        let bad = MapRule {
            split: MapSplit::Time { fraction: 1.0 },
            ..MapRule::default()
        };
        assert!(Mapper::new("t.log", &survey, bad)
            .unwrap_err()
            .to_string()
            .contains("fraction 1"));
        let huge = MapRule {
            resolution: 1e-4,
            ..MapRule::default()
        };
        let e = Mapper::new("t.log", &survey, huge).unwrap_err().to_string();
        assert!(e.contains("coarsen the resolution"), "{e}");
    }
}
