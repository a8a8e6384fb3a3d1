//! ROS map_server maps: the YAML metadata file, its PGM image, the occupancy rule that
//! turns grey levels into cells, and writers that produce what map_saver writes.
//!
//! # The map YAML
//!
//! | key | required | meaning |
//! | --- | --- | --- |
//! | `image` | yes | path of the PGM, relative to the YAML's directory unless absolute |
//! | `resolution` | yes | metres per pixel, finite and > 0 |
//! | `origin` | yes | `[x, y, yaw]`: the map-frame pose of the lower-left pixel's corner; yaw must be 0 |
//! | `negate` | yes | `0`/`1` or `true`/`false`: 1 makes white occupied |
//! | `occupied_thresh` | yes | in 0..=1 |
//! | `free_thresh` | yes | in 0..=1, below `occupied_thresh` |
//! | `mode` | no | `trinary` (default), `scale` or `raw`, any case |
//!
//! Numbers may be quoted (yaml-cpp, which map_server uses, reads `"0.05"` as a number).
//! Other keys are ignored with a warning. A rotated origin is refused: nav2's AMCL drops
//! the yaw when it converts the map (`AmclNode::convertMap` uses only `origin.position`),
//! so a grade against a rotated map would not be AMCL's.
//!
//! # The occupancy rule
//!
//! Followed from nav2's `nav2_map_server/src/map_io.cpp`, `loadMapFromFile`, read at
//! ros-navigation/navigation2 commit a3a97043 (rolling, 2026; jazzy and kilted have the same
//! code), and selectable as [`OccupancyRule::Nav2Humble`] for humble's older loop:
//!
//! - The grey level is reduced to 8 bits, `v8` (nav2 exports the image to 8-bit
//!   `CharPixel`s through GraphicsMagick; for maxval 255, which map_saver writes, `v8` is
//!   the sample itself; other maxvals are rescaled as `round(v · 255 / maxval)`, which may
//!   differ from GraphicsMagick's own rounding by one level).
//! - In `f32`: `p = 1 − v8/255` (dark is occupied), or `p = v8/255` when `negate` is set.
//! - Trinary: occupied if `p ≥ occupied_thresh`, then free if `p ≤ free_thresh` (free wins
//!   a tie, which valid thresholds cannot produce), else unknown. Thresholds are compared
//!   as `f32`, as Eigen does.
//! - Scale: the same, except that `p` strictly between the thresholds becomes
//!   `round((p − free)/(occupied − free) · 100)`, an occupancy 1..=99 (0 or 100 at the
//!   edges after rounding).
//! - Raw: `v8` itself is the occupancy; values outside 0..=100 are unknown.
//!
//! Humble (`map_io.cpp` on the `humble` branch) computes `shade = q/65535` in `f64` from
//! GraphicsMagick's 16-bit quantum `q` (`257 · v` for an 8-bit sample), `p` as above, and
//! uses strict comparisons: occupied if `occupied_thresh < p`, free if `p < free_thresh`;
//! scale rounds with `rint` (half to even); raw is `round(shade · 255)`.
//!
//! Finally, [`Cell`] follows AMCL's reading of the occupancy grid (`convertMap`): 0 is
//! free, 100 is occupied and anything else (−1, or a scale-mode 1..=99) is unknown.
//!
//! # Cell order
//!
//! [`RosMap::cells`] is row-major with row 0 at the BOTTOM of the image (world y
//! increasing with the row), as in a ROS `OccupancyGrid`: the PGM's rows are flipped, since
//! PGM row 0 is the top. Cell `(col, row)` covers world
//! `[ox + col·res, ox + (col+1)·res) × [oy + row·res, oy + (row+1)·res)`.

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use super::error::{ErrorKind, Field, RobotFileError, Warning};
use super::pgm::{parse_pgm, write_pgm8, Pgm};
use super::text::{fmt_f64, show};
use super::yaml::{describe, parse_yaml, yaml_string, Resolved, YamlNode, YamlValue};

/// How map_server turns grey levels into occupancy (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MapMode {
    /// Occupied, free or unknown by the two thresholds (the default).
    #[default]
    Trinary,
    /// Like trinary, but grey levels between the thresholds become occupancies 1..=99.
    Scale,
    /// The grey level is the occupancy (0..=100; anything else unknown).
    Raw,
}

impl MapMode {
    /// The YAML spelling: `trinary`, `scale` or `raw`.
    pub fn as_str(self) -> &'static str {
        match self {
            MapMode::Trinary => "trinary",
            MapMode::Scale => "scale",
            MapMode::Raw => "raw",
        }
    }
}

/// Which nav2 release's loader to imitate; they differ only at threshold boundaries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OccupancyRule {
    /// jazzy, kilted and rolling: `f32`, `p ≥ occupied_thresh`, `p ≤ free_thresh`.
    #[default]
    Nav2Jazzy,
    /// humble: `f64`, `occupied_thresh < p`, `p < free_thresh`.
    Nav2Humble,
}

/// One map cell as AMCL sees it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cell {
    /// Occupancy 0: the beam passes.
    Free,
    /// Occupancy 100: the beam stops.
    Occupied,
    /// Anything else: AMCL treats it as neither.
    Unknown,
}

/// The metadata of a map YAML file, checked.
#[derive(Debug, Clone, PartialEq)]
pub struct MapYaml {
    /// The `image` path exactly as written (see [`resolve_image_path`]).
    pub image: String,
    /// Metres per pixel.
    pub resolution: f64,
    /// `(x, y, yaw)` of the lower-left corner of cell (0, 0); yaw is always 0 here.
    pub origin: (f64, f64, f64),
    /// Whether white means occupied.
    pub negate: bool,
    /// Occupancy at or above which (jazzy) a cell is occupied.
    pub occupied_thresh: f64,
    /// Occupancy at or below which (jazzy) a cell is free.
    pub free_thresh: f64,
    /// `trinary`, `scale` or `raw`.
    pub mode: MapMode,
    /// Keys ignored, and similar notes.
    pub warnings: Vec<Warning>,
}

/// A map ready for ray casting: cells row-major, row 0 at the BOTTOM (world y up).
#[derive(Debug, Clone, PartialEq)]
pub struct RosMap {
    /// Cells per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Metres per cell.
    pub resolution: f64,
    /// `(x, y, yaw)` of the lower-left corner of cell (0, 0).
    pub origin: (f64, f64, f64),
    /// `width × height` cells; cell `(col, row)` is at `row * width + col`, row 0 at the bottom.
    pub cells: Vec<Cell>,
}

impl RosMap {
    /// The index of cell `(col, row)` in `cells`, if inside the map.
    pub fn index(&self, col: u32, row: u32) -> Option<usize> {
        if col < self.width && row < self.height {
            (row as usize)
                .checked_mul(self.width as usize)?
                .checked_add(col as usize)
        } else {
            None
        }
    }

    /// Cell `(col, row)` (row 0 at the bottom), if inside the map.
    pub fn cell(&self, col: u32, row: u32) -> Option<Cell> {
        self.cells.get(self.index(col, row)?).copied()
    }

    /// The cell containing world point `(x, y)` under the map_server/costmap convention
    /// (`col = floor((x − ox)/res)`), if inside the map: the convention of the lab's
    /// `OccGrid` and its ray caster, after shifting by the origin (nav2's AMCL puts its
    /// cell centres half a cell off this, a quirk of `convertMap` not reproduced here).
    pub fn world_to_cell(&self, x: f64, y: f64) -> Option<(u32, u32)> {
        let fx = (x - self.origin.0) / self.resolution;
        let fy = (y - self.origin.1) / self.resolution;
        let inside = |f: f64, n: u32| f.is_finite() && f >= 0.0 && f < f64::from(n);
        // For 0 ≤ f < n the cast truncates, which is floor.
        (inside(fx, self.width) && inside(fy, self.height)).then_some((fx as u32, fy as u32))
    }

    /// The world coordinates of the centre of cell `(col, row)`.
    pub fn cell_center(&self, col: u32, row: u32) -> (f64, f64) {
        (
            self.origin.0 + (f64::from(col) + 0.5) * self.resolution,
            self.origin.1 + (f64::from(row) + 0.5) * self.resolution,
        )
    }
}

/// The finest map resolution accepted, metres per pixel (the lab's `OccGrid` limit).
pub const MIN_RESOLUTION: f64 = 1e-4;
/// The coarsest map resolution accepted, metres per pixel (the lab's `OccGrid` limit).
pub const MAX_RESOLUTION: f64 = 10.0;

const MAP_KEYS: [&str; 7] = [
    "image",
    "resolution",
    "origin",
    "negate",
    "occupied_thresh",
    "free_thresh",
    "mode",
];

fn map_err(
    kind: ErrorKind,
    file: &str,
    line: Option<usize>,
    key: &str,
    msg: String,
) -> RobotFileError {
    RobotFileError::new(kind, file, line, Some(Field::Key(key.to_string())), msg)
}

fn required<'m>(
    m: &'m super::yaml::YamlMap,
    file: &str,
    key: &str,
    what: &str,
) -> Result<&'m YamlNode, RobotFileError> {
    m.get(key).map(|e| &e.value).ok_or_else(|| {
        map_err(
            ErrorKind::Missing,
            file,
            None,
            key,
            format!("'{key}' is missing; map_server requires it ({what})"),
        )
    })
}

fn number_in(
    node: &YamlNode,
    file: &str,
    key: &str,
    what: &str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64, RobotFileError> {
    match node.as_finite_f64_lenient(file, key) {
        Ok(v) if ok(v) => Ok(v),
        Ok(_) | Err(_) => Err(map_err(
            ErrorKind::Value,
            file,
            Some(node.line),
            key,
            format!("'{key}' must be {what}, got {}", describe(&node.value)),
        )),
    }
}

/// Parses and checks a map_server map YAML (see the module docs for the keys).
pub fn parse_map_yaml(text: &str, file: &str) -> Result<MapYaml, RobotFileError> {
    let doc = parse_yaml(text, file)?;
    let m = doc.root_map()?;
    let mut warnings = Vec::new();
    for e in &m.entries {
        if !MAP_KEYS.contains(&e.key.as_str()) {
            warnings.push(Warning::new(
                file,
                Some(e.key_line),
                Some(Field::Key(e.key.clone())),
                format!(
                    "unknown key '{}' ignored (map_server does not read it)",
                    e.key
                ),
            ));
        }
    }

    let node = required(m, file, "image", "the path of the PGM")?;
    let image = node.as_str(file, "image")?;
    if image.trim().is_empty() {
        return Err(map_err(
            ErrorKind::Value,
            file,
            Some(node.line),
            "image",
            "'image' is empty; it must name the map's PGM file".to_string(),
        ));
    }
    let image = image.to_string();

    let node = required(m, file, "resolution", "metres per pixel")?;
    let resolution = number_in(
        node,
        file,
        "resolution",
        "a positive number of metres per pixel, from 0.0001 to 10",
        |v| (MIN_RESOLUTION..=MAX_RESOLUTION).contains(&v),
    )?;

    let node = required(m, file, "origin", "[x, y, yaw] of the lower-left corner")?;
    let origin = parse_origin(node, file)?;

    let node = required(m, file, "negate", "0, or 1 to make white occupied")?;
    let negate = match &node.value {
        YamlValue::Scalar(s) => match s.resolve() {
            Resolved::Int(0) | Resolved::Bool(false) => Some(false),
            Resolved::Int(1) | Resolved::Bool(true) => Some(true),
            _ => None,
        },
        _ => None,
    };
    let negate = negate.ok_or_else(|| {
        map_err(
            ErrorKind::Value,
            file,
            Some(node.line),
            "negate",
            format!(
                "'negate' must be 0 or 1 (or false/true), got {}",
                describe(&node.value)
            ),
        )
    })?;

    let in_unit = |v: f64| (0.0..=1.0).contains(&v);
    let occ_node = required(m, file, "occupied_thresh", "a probability, e.g. 0.65")?;
    let occupied_thresh = number_in(
        occ_node,
        file,
        "occupied_thresh",
        "a number from 0 to 1",
        in_unit,
    )?;
    let free_node = required(m, file, "free_thresh", "a probability, e.g. 0.25")?;
    let free_thresh = number_in(
        free_node,
        file,
        "free_thresh",
        "a number from 0 to 1",
        in_unit,
    )?;
    if free_thresh >= occupied_thresh {
        return Err(map_err(
            ErrorKind::Value,
            file,
            Some(free_node.line),
            "free_thresh",
            format!(
                "'free_thresh' ({}) must be below 'occupied_thresh' ({}, line {})",
                fmt_f64(free_thresh),
                fmt_f64(occupied_thresh),
                occ_node.line
            ),
        ));
    }

    let mode = match m.get("mode") {
        None => MapMode::Trinary,
        Some(e) => {
            let node = &e.value;
            let s = node.as_str(file, "mode").map_err(|_| {
                map_err(
                    ErrorKind::Value,
                    file,
                    Some(node.line),
                    "mode",
                    format!(
                        "'mode' must be trinary, scale or raw, got {}",
                        describe(&node.value)
                    ),
                )
            })?;
            match s.to_ascii_lowercase().as_str() {
                "trinary" => MapMode::Trinary,
                "scale" => MapMode::Scale,
                "raw" => MapMode::Raw,
                _ => {
                    return Err(map_err(
                        ErrorKind::Value,
                        file,
                        Some(node.line),
                        "mode",
                        format!("'mode' must be trinary, scale or raw, got {}", show(s)),
                    ))
                }
            }
        }
    };

    Ok(MapYaml {
        image,
        resolution,
        origin,
        negate,
        occupied_thresh,
        free_thresh,
        mode,
        warnings,
    })
}

fn parse_origin(node: &YamlNode, file: &str) -> Result<(f64, f64, f64), RobotFileError> {
    let shape_err = |got: String| {
        map_err(
            ErrorKind::Type,
            file,
            Some(node.line),
            "origin",
            format!("'origin' must be [x, y, yaw] (three numbers), got {got}"),
        )
    };
    let items = match &node.value {
        YamlValue::Seq(items) => items,
        v => return Err(shape_err(describe(v))),
    };
    let [x, y, yaw] = items.as_slice() else {
        return Err(shape_err(format!("{} items", items.len())));
    };
    let mut vals = [0.0; 3];
    for ((slot, item), name) in vals.iter_mut().zip([x, y, yaw]).zip(["x", "y", "yaw"]) {
        *slot = item.as_finite_f64_lenient(file, "origin").map_err(|_| {
            map_err(
                ErrorKind::Type,
                file,
                Some(item.line),
                "origin",
                format!(
                    "'origin' {name} must be a finite number, got {}",
                    describe(&item.value)
                ),
            )
        })?;
    }
    let [x, y, yaw] = vals;
    if yaw != 0.0 {
        return Err(map_err(
            ErrorKind::Unsupported,
            file,
            Some(node.line),
            "origin",
            format!(
                "'origin' yaw is {} rad: rotated maps are not supported (nav2's AMCL ignores \
                 the map's yaw as well); rotate the image and set yaw to 0",
                fmt_f64(yaw)
            ),
        ));
    }
    Ok((x, y, yaw))
}

/// Where map_server looks for the image: `image` itself if absolute, else the YAML's
/// directory joined with it (`maps/lab.yaml` + `lab.pgm` → `maps/lab.pgm`; a YAML with no
/// directory part leaves `image` as is). `/` and `\` both separate directories.
pub fn resolve_image_path(yaml_path: &str, image: &str) -> String {
    let windows_abs =
        matches!(image.as_bytes(), [d, b':', b'/' | b'\\', ..] if d.is_ascii_alphabetic());
    if image.starts_with('/') || image.starts_with('\\') || windows_abs {
        return image.to_string();
    }
    match yaml_path.rfind(['/', '\\']) {
        Some(pos) => {
            let mut out = yaml_path.get(..=pos).unwrap_or("").to_string();
            out.push_str(image);
            out
        }
        None => image.to_string(),
    }
}

/// The 8-bit grey level nav2 works from (see the module docs).
fn level8(v: u16, maxval: u16) -> u8 {
    let m = u32::from(maxval.max(1));
    let v = u32::from(v).min(m);
    if m == 255 {
        v as u8
    } else {
        ((v * 255 + m / 2) / m) as u8
    }
}

/// GraphicsMagick's 16-bit quantum for a sample (exactly `257 · v` when maxval is 255).
fn quantum16(v: u16, maxval: u16) -> u32 {
    let m = u64::from(maxval.max(1));
    let v = u64::from(v).min(m);
    if m == 65535 {
        v as u32
    } else {
        ((v * 65535 * 2 + m) / (2 * m)) as u32
    }
}

fn rint_half_even(x: f64) -> f64 {
    let t = libm::floor(x);
    let frac = x - t;
    if frac > 0.5 || (frac == 0.5 && (t as i64) % 2 != 0) {
        t + 1.0
    } else {
        t
    }
}

/// The OccupancyGrid value (−1 or 0..=100) map_server gives a sample.
fn occupancy_value(v: u16, maxval: u16, meta: &MapYaml, rule: OccupancyRule) -> i8 {
    match rule {
        OccupancyRule::Nav2Jazzy => {
            let v8 = level8(v, maxval);
            if meta.mode == MapMode::Raw {
                return if v8 <= 100 { v8 as i8 } else { -1 };
            }
            let n = f32::from(v8) / 255.0f32;
            let p = if meta.negate { n } else { 1.0f32 - n };
            let occ = meta.occupied_thresh as f32;
            let free = meta.free_thresh as f32;
            let mut cell = -1;
            if p >= occ {
                cell = 100;
            }
            if p <= free {
                cell = 0;
            }
            if meta.mode == MapMode::Scale && p > free && p < occ {
                let denom = (meta.occupied_thresh - meta.free_thresh) as f32;
                let scaled = ((p - free) / denom) * 100.0f32;
                // `roundf` rounds half away from zero, as std::round in map_io does.
                cell = libm::roundf(scaled).clamp(-1.0, 100.0) as i8;
            }
            cell
        }
        OccupancyRule::Nav2Humble => {
            let shade = f64::from(quantum16(v, maxval)) / 65535.0;
            let occ = if meta.negate { shade } else { 1.0 - shade };
            match meta.mode {
                MapMode::Trinary | MapMode::Scale => {
                    if meta.occupied_thresh < occ {
                        100
                    } else if occ < meta.free_thresh {
                        0
                    } else if meta.mode == MapMode::Scale {
                        let r =
                            (occ - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh);
                        rint_half_even(r * 100.0).clamp(-1.0, 100.0) as i8
                    } else {
                        -1
                    }
                }
                MapMode::Raw => {
                    let pct = libm::round(shade * 255.0);
                    if (0.0..=100.0).contains(&pct) {
                        pct as i8
                    } else {
                        -1
                    }
                }
            }
        }
    }
}

/// Turns a map's metadata and image into cells, flipping rows so row 0 is the bottom.
pub fn build_map(meta: &MapYaml, pgm: &Pgm, rule: OccupancyRule) -> RosMap {
    let (w, h) = (pgm.width() as usize, pgm.height() as usize);
    // One lookup per grey level: a map has at most 65536 of them.
    let levels = usize::from(pgm.maxval()) + 1;
    let table: Vec<Cell> = (0..levels)
        .map(
            |v| match occupancy_value(v as u16, pgm.maxval(), meta, rule) {
                0 => Cell::Free,
                100 => Cell::Occupied,
                _ => Cell::Unknown,
            },
        )
        .collect();
    let px = pgm.pixels();
    let mut cells = Vec::with_capacity(px.len());
    for row in (0..h).rev() {
        let line = px.get(row * w..(row + 1) * w).unwrap_or(&[]);
        cells.extend(
            line.iter()
                .map(|&v| table.get(usize::from(v)).copied().unwrap_or(Cell::Unknown)),
        );
    }
    RosMap {
        width: pgm.width(),
        height: pgm.height(),
        resolution: meta.resolution,
        origin: meta.origin,
        cells,
    }
}

/// Reads a whole map: the YAML text and the bytes of the image it names (the caller
/// fetches them, e.g. via [`resolve_image_path`]). Returns the map and the warnings.
pub fn load_map(
    yaml_text: &str,
    yaml_file: &str,
    pgm_bytes: &[u8],
    pgm_file: &str,
    rule: OccupancyRule,
) -> Result<(RosMap, Vec<Warning>), RobotFileError> {
    let meta = parse_map_yaml(yaml_text, yaml_file)?;
    let pgm = parse_pgm(pgm_bytes, pgm_file)?;
    let map = build_map(&meta, &pgm, rule);
    Ok((map, meta.warnings))
}

/// The grey levels map_saver writes in trinary mode.
const PGM_OCCUPIED: u8 = 0;
const PGM_FREE: u8 = 254;
const PGM_UNKNOWN: u8 = 205;

/// Writes the map's image as map_saver does in trinary mode: an 8-bit `P5`, occupied 0,
/// free 254, unknown 205, top row first (so the bottom map row is the last image row).
/// Cells missing from `cells` are written unknown; a map above
/// [`MAX_MAP_CELLS`](super::pgm::MAX_MAP_CELLS) gives an empty `0 0` image.
pub fn write_pgm(map: &RosMap) -> Vec<u8> {
    let (w, h) = (map.width as usize, map.height as usize);
    if w.checked_mul(h)
        .is_none_or(|n| n > super::pgm::MAX_MAP_CELLS)
    {
        return write_pgm8(map.width, map.height, &[]);
    }
    let mut px = Vec::with_capacity(w * h);
    for row in (0..h).rev() {
        for col in 0..w {
            let cell = map
                .cells
                .get(row * w + col)
                .copied()
                .unwrap_or(Cell::Unknown);
            px.push(match cell {
                Cell::Occupied => PGM_OCCUPIED,
                Cell::Free => PGM_FREE,
                Cell::Unknown => PGM_UNKNOWN,
            });
        }
    }
    write_pgm8(map.width, map.height, &px)
}

/// Writes the map's YAML as map_saver does in trinary mode (same keys, order and
/// thresholds 0.65/0.196), but with numbers in shortest round-trip form rather than three
/// decimals, so the map reads back bit for bit. `image` is written as given.
pub fn write_map_yaml(map: &RosMap, image: &str) -> String {
    format!(
        "image: {}\nmode: trinary\nresolution: {}\norigin: [{}, {}, {}]\nnegate: 0\n\
         occupied_thresh: 0.65\nfree_thresh: 0.196\n",
        yaml_string(image),
        fmt_f64(map.resolution),
        fmt_f64(map.origin.0),
        fmt_f64(map.origin.1),
        fmt_f64(map.origin.2),
    )
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::super::pgm::parse_pgm;
    use super::*;
    use alloc::vec;

    const YAML: &str = "image: lab.pgm\nresolution: 0.05\norigin: [-10.0, -5.5, 0.0]\n\
                        negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n";

    fn meta(mode: MapMode, negate: bool, occ: f64, free: f64) -> MapYaml {
        MapYaml {
            image: "m.pgm".to_string(),
            resolution: 0.1,
            origin: (0.0, 0.0, 0.0),
            negate,
            occupied_thresh: occ,
            free_thresh: free,
            mode,
            warnings: Vec::new(),
        }
    }

    fn err(yaml: &str) -> RobotFileError {
        parse_map_yaml(yaml, "map.yaml").unwrap_err()
    }

    #[test]
    fn parses_a_map_server_yaml() {
        let m = parse_map_yaml(&format!("{YAML}mode: Scale\nextra: 1\n"), "map.yaml").unwrap();
        assert_eq!(m.image, "lab.pgm");
        assert_eq!(m.resolution, 0.05);
        assert_eq!(m.origin, (-10.0, -5.5, 0.0));
        assert!(!m.negate);
        assert_eq!(m.mode, MapMode::Scale);
        assert_eq!(m.warnings.len(), 1);
        assert_eq!(m.warnings[0].line, Some(8));
        assert!(m.warnings[0].to_string().contains("'extra'"));
        let q = YAML
            .replace("0.05", "\"0.05\"")
            .replace("negate: 0", "negate: true");
        let m = parse_map_yaml(&q, "map.yaml").unwrap();
        assert_eq!(m.resolution, 0.05);
        assert!(m.negate);
    }

    #[test]
    fn yaml_error_paths_name_file_line_and_key() {
        let cases: Vec<(String, Option<usize>, &str, &str)> = vec![
            (
                YAML.replace("0.05", "abc"),
                Some(2),
                "resolution",
                "'resolution' must be a positive number of metres per pixel, from 0.0001 to 10, got \"abc\"",
            ),
            (
                YAML.replace("0.05", "-1"),
                Some(2),
                "resolution",
                "positive",
            ),
            (
                YAML.replace("0.05", ".inf"),
                Some(2),
                "resolution",
                "positive",
            ),
            (
                YAML.replace("resolution: 0.05\n", ""),
                None,
                "resolution",
                "missing",
            ),
            (
                YAML.replace("image: lab.pgm\n", ""),
                None,
                "image",
                "missing",
            ),
            (YAML.replace("lab.pgm", "\"\""), Some(1), "image", "empty"),
            (
                YAML.replace("[-10.0, -5.5, 0.0]", "[1, 2]"),
                Some(3),
                "origin",
                "2 items",
            ),
            (
                YAML.replace("[-10.0, -5.5, 0.0]", "5"),
                Some(3),
                "origin",
                "three numbers",
            ),
            (
                YAML.replace("[-10.0, -5.5, 0.0]", "[1, x, 0]"),
                Some(3),
                "origin",
                "y must be",
            ),
            (
                YAML.replace("[-10.0, -5.5, 0.0]", "[1, 2, 0.5]"),
                Some(3),
                "origin",
                "rotated maps are not supported",
            ),
            (
                YAML.replace("negate: 0", "negate: 2"),
                Some(4),
                "negate",
                "0 or 1",
            ),
            (YAML.replace("negate: 0\n", ""), None, "negate", "missing"),
            (
                YAML.replace("0.65", "1.5"),
                Some(5),
                "occupied_thresh",
                "from 0 to 1",
            ),
            (
                YAML.replace("0.25", "0.7"),
                Some(6),
                "free_thresh",
                "must be below 'occupied_thresh'",
            ),
            (
                format!("{YAML}mode: fancy\n"),
                Some(7),
                "mode",
                "trinary, scale or raw",
            ),
            (
                format!("{YAML}resolution: 1\n"),
                Some(7),
                "resolution",
                "appears twice",
            ),
        ];
        for (src, line, key, needle) in cases {
            let e = err(&src);
            assert_eq!(e.line, line, "{e}");
            assert_eq!(e.field_name(), key, "{e}");
            let s = e.to_string();
            assert!(s.starts_with("map.yaml"), "{s}");
            if let Some(l) = line {
                assert!(s.starts_with(&format!("map.yaml line {l}: ")), "{s}");
            }
            assert!(s.contains(&format!("'{key}'")), "{s}");
            assert!(s.contains(needle), "{s}");
        }
        let e = err(&YAML.replace("0.05", "abc"));
        assert_eq!(
            e.to_string(),
            "map.yaml line 2: 'resolution' must be a positive number of metres per pixel, from 0.0001 to 10, got \"abc\""
        );
    }

    #[test]
    fn trinary_rule_and_row_flip() {
        // 2 × 2 image: top row 0 (black) and 254 (white); bottom row 205 (grey) and 100.
        let pgm = parse_pgm(b"P5 2 2 255\n\x00\xfe\xcd\x64", "m.pgm").unwrap();
        let map = build_map(
            &meta(MapMode::Trinary, false, 0.65, 0.196),
            &pgm,
            OccupancyRule::Nav2Jazzy,
        );
        // Row 0 is the bottom image row.
        // 100 is p = 0.61, between the thresholds: unknown.
        assert_eq!(
            map.cells,
            vec![Cell::Unknown, Cell::Unknown, Cell::Occupied, Cell::Free]
        );
        assert_eq!(map.cell(0, 1), Some(Cell::Occupied));
        assert_eq!(map.cell(2, 0), None);
        let neg = build_map(
            &meta(MapMode::Trinary, true, 0.65, 0.196),
            &pgm,
            OccupancyRule::Nav2Jazzy,
        );
        assert_eq!(
            neg.cells,
            vec![Cell::Occupied, Cell::Unknown, Cell::Free, Cell::Occupied]
        );
    }

    #[test]
    fn jazzy_and_humble_differ_only_at_boundaries() {
        // p = 1 - 51/255 = 0.8 at occupied_thresh 0.8: jazzy (>=) occupied, humble (<) not.
        let m = meta(MapMode::Trinary, false, 0.8, 0.2);
        assert_eq!(occupancy_value(51, 255, &m, OccupancyRule::Nav2Jazzy), 100);
        assert_eq!(occupancy_value(51, 255, &m, OccupancyRule::Nav2Humble), -1);
        // Negated, p = 51/255 = 0.2 at free_thresh 0.2: jazzy (<=) free, humble (<) unknown.
        let n = meta(MapMode::Trinary, true, 0.8, 0.2);
        assert_eq!(occupancy_value(51, 255, &n, OccupancyRule::Nav2Jazzy), 0);
        assert_eq!(occupancy_value(51, 255, &n, OccupancyRule::Nav2Humble), -1);
        // Everywhere else, and for map_saver's thresholds everywhere, they agree.
        let saver = meta(MapMode::Trinary, false, 0.65, 0.196);
        for v in 0..=255u16 {
            let rule = |m: &MapYaml, r| occupancy_value(v, 255, m, r);
            if v != 51 {
                assert_eq!(
                    rule(&m, OccupancyRule::Nav2Jazzy),
                    rule(&m, OccupancyRule::Nav2Humble),
                    "{v}"
                );
            }
            assert_eq!(
                rule(&saver, OccupancyRule::Nav2Jazzy),
                rule(&saver, OccupancyRule::Nav2Humble),
                "{v}"
            );
        }
    }

    #[test]
    fn scale_and_raw_modes() {
        let m = meta(MapMode::Scale, false, 0.65, 0.25);
        // p = 1 - 140/255 = 0.45098: (0.45098 - 0.25)/0.4*100 = 50.2 -> 50, unknown to AMCL.
        assert_eq!(occupancy_value(140, 255, &m, OccupancyRule::Nav2Jazzy), 50);
        assert_eq!(occupancy_value(140, 255, &m, OccupancyRule::Nav2Humble), 50);
        assert_eq!(occupancy_value(0, 255, &m, OccupancyRule::Nav2Jazzy), 100);
        let r = meta(MapMode::Raw, false, 0.65, 0.25);
        assert_eq!(occupancy_value(0, 255, &r, OccupancyRule::Nav2Jazzy), 0);
        assert_eq!(occupancy_value(100, 255, &r, OccupancyRule::Nav2Jazzy), 100);
        assert_eq!(occupancy_value(101, 255, &r, OccupancyRule::Nav2Jazzy), -1);
        assert_eq!(occupancy_value(255, 255, &r, OccupancyRule::Nav2Jazzy), -1);
        assert_eq!(
            occupancy_value(100, 255, &r, OccupancyRule::Nav2Humble),
            100
        );
        // 16-bit: white and black map to the same cells as 8-bit.
        let t = meta(MapMode::Trinary, false, 0.65, 0.25);
        assert_eq!(
            occupancy_value(65535, 65535, &t, OccupancyRule::Nav2Jazzy),
            0
        );
        assert_eq!(
            occupancy_value(0, 65535, &t, OccupancyRule::Nav2Humble),
            100
        );
    }

    #[test]
    fn map_round_trips_through_writers() {
        let mut state = 0x1234_5678_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for (w, h) in [(1u32, 1u32), (7, 3), (64, 48)] {
            let cells = (0..w * h)
                .map(|_| match next() % 3 {
                    0 => Cell::Free,
                    1 => Cell::Occupied,
                    _ => Cell::Unknown,
                })
                .collect();
            let map = RosMap {
                width: w,
                height: h,
                resolution: 0.05 + 1e-9,
                origin: (-12.345678901, 3.0e-7, 0.0),
                cells,
            };
            let yaml = write_map_yaml(&map, "my map.pgm");
            let pgm = write_pgm(&map);
            for rule in [OccupancyRule::Nav2Jazzy, OccupancyRule::Nav2Humble] {
                let (back, warnings) = load_map(&yaml, "map.yaml", &pgm, "map.pgm", rule).unwrap();
                assert!(warnings.is_empty());
                assert_eq!(back.width, map.width);
                assert_eq!(back.resolution.to_bits(), map.resolution.to_bits());
                assert_eq!(back.origin.0.to_bits(), map.origin.0.to_bits());
                assert_eq!(back.origin.1.to_bits(), map.origin.1.to_bits());
                assert_eq!(back.cells, map.cells);
            }
            let meta = parse_map_yaml(&yaml, "map.yaml").unwrap();
            assert_eq!(meta.image, "my map.pgm");
        }
    }

    #[test]
    fn world_lookups() {
        let map = RosMap {
            width: 4,
            height: 2,
            resolution: 0.5,
            origin: (-1.0, 2.0, 0.0),
            cells: vec![Cell::Free; 8],
        };
        assert_eq!(map.world_to_cell(-1.0, 2.0), Some((0, 0)));
        assert_eq!(map.world_to_cell(0.99, 2.99), Some((3, 1)));
        assert_eq!(map.world_to_cell(1.0, 2.0), None);
        assert_eq!(map.world_to_cell(-1.01, 2.0), None);
        assert_eq!(map.world_to_cell(f64::NAN, 2.0), None);
        assert_eq!(map.cell_center(0, 0), (-0.75, 2.25));
    }

    #[test]
    fn image_paths() {
        assert_eq!(
            resolve_image_path("maps/lab.yaml", "lab.pgm"),
            "maps/lab.pgm"
        );
        assert_eq!(resolve_image_path("lab.yaml", "lab.pgm"), "lab.pgm");
        assert_eq!(resolve_image_path("a\\b.yaml", "c.pgm"), "a\\c.pgm");
        assert_eq!(
            resolve_image_path("maps/lab.yaml", "/abs/lab.pgm"),
            "/abs/lab.pgm"
        );
        assert_eq!(
            resolve_image_path("maps/lab.yaml", "C:\\m\\lab.pgm"),
            "C:\\m\\lab.pgm"
        );
    }
}
