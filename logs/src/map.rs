//! A bag's `nav_msgs/msg/OccupancyGrid` as the map_server files a grade reads: the YAML
//! and the PGM nav2's map_saver writes in its default `trinary` mode (occupied at 65 or
//! more, free at 25 or less, else unknown; the image's first row is the grid's top row).
//! Pixels are 0 (occupied), 254 (free) and 205 (unknown), with map_server's classic
//! thresholds `occupied_thresh: 0.65`, `free_thresh: 0.196`, under which 205 reads back as
//! unknown (with map_saver's 0.25 it would read back as free).
//! The resolution, a `float32` in the message, is written as the shortest decimal that
//! reads back as that `float32` (`0.05`, not `0.05000000074505806`): the value the map's
//! own YAML most likely said, and the one map_server would publish again.

use crate::error::{LogError, LogResult};
use crate::msgs::OccupancyGrid;
use crate::tf::yaw;

/// The largest grid turned into a map (16,000,000 cells, the grade's limit).
pub const MAX_GRID_CELLS: u64 = 16_000_000;

/// A map as map_server files: the YAML's text (naming the image) and the PGM's bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MapFiles {
    /// The YAML's file name.
    pub yaml_name: String,
    /// The YAML.
    pub yaml: String,
    /// The image's file name (what the YAML's `image` names).
    pub pgm_name: String,
    /// The image, binary PGM.
    pub pgm: Vec<u8>,
}

/// The map_saver files of `grid`, named `{stem}.yaml` and `{stem}.pgm`.
pub fn map_files(grid: &OccupancyGrid, stem: &str, file: &str) -> LogResult<MapFiles> {
    let cells = u64::from(grid.width) * u64::from(grid.height);
    if cells == 0 || cells > MAX_GRID_CELLS {
        return Err(LogError::file(
            file,
            format!(
                "the map is {} x {} cells; a grade reads 1 to {MAX_GRID_CELLS}",
                grid.width, grid.height
            ),
        ));
    }
    if !(grid.resolution > 0.0 && grid.resolution.is_finite()) {
        return Err(LogError::file(
            file,
            format!("the map's resolution {} is not positive", grid.resolution),
        ));
    }
    let o = &grid.origin;
    Ok(write_map(
        grid.width,
        grid.height,
        &grid.data,
        grid.resolution,
        [o.translation[0], o.translation[1], yaw(o.rotation)],
        stem,
    ))
}

/// The map_saver files of a `width × height` grid of occupancy values (`-1` unknown, else
/// 0..=100, row 0 at the bottom) at `resolution`, its corner at `origin` `(x, y, yaw)`.
/// The resolution is written in `f32`'s shortest form.
pub fn write_map(
    width: u32,
    height: u32,
    data: &[i8],
    resolution: f32,
    origin: [f64; 3],
    stem: &str,
) -> MapFiles {
    let (w, h) = (width as usize, height as usize);
    let mut pgm = format!("P5\n{w} {h}\n255\n").into_bytes();
    for row in (0..h).rev() {
        for &v in &data[row * w..(row + 1) * w] {
            pgm.push(match v {
                v if v < 0 => 205,
                v if v >= 65 => 0,
                v if v <= 25 => 254,
                _ => 205,
            });
        }
    }
    let pgm_name = format!("{stem}.pgm");
    let yaml = format!(
        "image: {pgm_name}\nmode: trinary\nresolution: {:?}\norigin: [{:?}, {:?}, {:?}]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
        resolution, origin[0], origin[1], origin[2]
    );
    MapFiles {
        yaml_name: format!("{stem}.yaml"),
        yaml,
        pgm_name,
        pgm,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msgs::{Header, Transform};

    #[test]
    fn the_grid_is_written_top_row_first() {
        let grid = OccupancyGrid {
            header: Header {
                stamp: 0.0,
                frame_id: "map".to_string(),
            },
            resolution: 0.5,
            width: 2,
            height: 2,
            origin: Transform {
                translation: [-1.0, -2.0, 0.0],
                rotation: [0.0, 0.0, 0.0, 1.0],
            },
            data: vec![0, 100, -1, 50],
        };
        let m = map_files(&grid, "map", "b").unwrap();
        assert!(m.pgm.ends_with(&[205, 205, 254, 0]));
        assert!(m.yaml.contains("origin: [-1.0, -2.0, 0.0]"), "{}", m.yaml);
        assert!(m.yaml.starts_with("image: map.pgm\n"));
    }
}
