//! The ROS 2 messages a grade reads, decoded from CDR (definitions as in
//! ros2/common_interfaces and geometry2): `sensor_msgs/msg/LaserScan`,
//! `tf2_msgs/msg/TFMessage`, `geometry_msgs/msg/PoseWithCovarianceStamped` and
//! `PoseStamped`, `nav_msgs/msg/OccupancyGrid`; and their encoders, for the tests' bags.

use crate::cdr::{CdrError, CdrReader, CdrWriter};

/// `sensor_msgs/msg/LaserScan`'s type name.
pub const LASER_SCAN: &str = "sensor_msgs/msg/LaserScan";
/// `tf2_msgs/msg/TFMessage`'s type name.
pub const TF_MESSAGE: &str = "tf2_msgs/msg/TFMessage";
/// `geometry_msgs/msg/PoseWithCovarianceStamped`'s type name.
pub const POSE_WITH_COVARIANCE_STAMPED: &str = "geometry_msgs/msg/PoseWithCovarianceStamped";
/// `geometry_msgs/msg/PoseStamped`'s type name.
pub const POSE_STAMPED: &str = "geometry_msgs/msg/PoseStamped";
/// `nav_msgs/msg/OccupancyGrid`'s type name.
pub const OCCUPANCY_GRID: &str = "nav_msgs/msg/OccupancyGrid";

/// `std_msgs/msg/Header`.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    /// `stamp` in seconds (`sec + nanosec · 1e-9`).
    pub stamp: f64,
    /// `frame_id`.
    pub frame_id: String,
}

/// A rigid transform: translation (m) and unit quaternion `[x, y, z, w]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// `[x, y, z]`, m.
    pub translation: [f64; 3],
    /// `[x, y, z, w]`.
    pub rotation: [f64; 4],
}

/// `geometry_msgs/msg/TransformStamped`.
#[derive(Debug, Clone, PartialEq)]
pub struct TransformStamped {
    /// The parent frame and the stamp.
    pub header: Header,
    /// The child frame.
    pub child_frame_id: String,
    /// The child's pose in the parent frame.
    pub transform: Transform,
}

/// `sensor_msgs/msg/LaserScan` (intensities and timing not kept).
#[derive(Debug, Clone, PartialEq)]
pub struct LaserScan {
    /// The stamp and the laser's frame.
    pub header: Header,
    /// rad.
    pub angle_min: f32,
    /// rad.
    pub angle_max: f32,
    /// rad.
    pub angle_increment: f32,
    /// m.
    pub range_min: f32,
    /// m.
    pub range_max: f32,
    /// One per beam, REP 117.
    pub ranges: Vec<f32>,
}

/// A stamped pose (`PoseStamped`, or `PoseWithCovarianceStamped` without its covariance).
#[derive(Debug, Clone, PartialEq)]
pub struct StampedPose {
    /// The frame the pose is in, and the stamp.
    pub header: Header,
    /// The pose.
    pub pose: Transform,
}

/// `nav_msgs/msg/OccupancyGrid`.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    /// The map frame and the stamp.
    pub header: Header,
    /// m per cell.
    pub resolution: f32,
    /// Cells per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// The pose of cell (0, 0)'s corner in the map frame.
    pub origin: Transform,
    /// Row-major from the origin, `-1` unknown, else 0..=100.
    pub data: Vec<i8>,
}

fn header(r: &mut CdrReader<'_>, at: &str) -> Result<Header, CdrError> {
    let sec = r.i32(&format!("{at}stamp.sec"))?;
    let nanosec = r.u32(&format!("{at}stamp.nanosec"))?;
    let frame_id = r.string(&format!("{at}frame_id"))?;
    Ok(Header {
        stamp: f64::from(sec) + f64::from(nanosec) * 1e-9,
        frame_id,
    })
}

fn transform(r: &mut CdrReader<'_>, at: &str, t: &str, q: &str) -> Result<Transform, CdrError> {
    let mut translation = [0.0; 3];
    for (v, c) in translation.iter_mut().zip(["x", "y", "z"]) {
        *v = r.f64(&format!("{at}{t}.{c}"))?;
    }
    let mut rotation = [0.0; 4];
    for (v, c) in rotation.iter_mut().zip(["x", "y", "z", "w"]) {
        *v = r.f64(&format!("{at}{q}.{c}"))?;
    }
    Ok(Transform {
        translation,
        rotation,
    })
}

/// Decodes a `LaserScan`.
pub fn laser_scan(data: &[u8]) -> Result<LaserScan, CdrError> {
    let mut r = CdrReader::new(data)?;
    let header = header(&mut r, "header.")?;
    let angle_min = r.f32("angle_min")?;
    let angle_max = r.f32("angle_max")?;
    let angle_increment = r.f32("angle_increment")?;
    r.f32("time_increment")?;
    r.f32("scan_time")?;
    let range_min = r.f32("range_min")?;
    let range_max = r.f32("range_max")?;
    let ranges = r.f32_seq("ranges")?;
    r.f32_seq("intensities")?;
    Ok(LaserScan {
        header,
        angle_min,
        angle_max,
        angle_increment,
        range_min,
        range_max,
        ranges,
    })
}

/// Decodes a `TFMessage`.
pub fn tf_message(data: &[u8]) -> Result<Vec<TransformStamped>, CdrError> {
    let mut r = CdrReader::new(data)?;
    // A TransformStamped is at least 4 + 4 + 4 + 4 + 56 bytes.
    let n = r.seq_len("transforms", 72)?;
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let at = format!("transforms[{i}].");
        let header = header(&mut r, &format!("{at}header."))?;
        let child_frame_id = r.string(&format!("{at}child_frame_id"))?;
        let transform = transform(&mut r, &at, "transform.translation", "transform.rotation")?;
        out.push(TransformStamped {
            header,
            child_frame_id,
            transform,
        });
    }
    Ok(out)
}

/// Decodes a `PoseStamped` (`with_covariance` false) or a `PoseWithCovarianceStamped`.
pub fn stamped_pose(data: &[u8], with_covariance: bool) -> Result<StampedPose, CdrError> {
    let mut r = CdrReader::new(data)?;
    let header = header(&mut r, "header.")?;
    let at = if with_covariance {
        "pose.pose."
    } else {
        "pose."
    };
    let pose = transform(&mut r, at, "position", "orientation")?;
    if with_covariance {
        for i in 0..36 {
            r.f64(&format!("pose.covariance[{i}]"))?;
        }
    }
    Ok(StampedPose { header, pose })
}

/// Decodes an `OccupancyGrid`, refusing one whose `data` is not `width · height` cells.
pub fn occupancy_grid(data: &[u8]) -> Result<OccupancyGrid, CdrError> {
    let mut r = CdrReader::new(data)?;
    let header = header(&mut r, "header.")?;
    r.i32("info.map_load_time.sec")?;
    r.u32("info.map_load_time.nanosec")?;
    let resolution = r.f32("info.resolution")?;
    let width = r.u32("info.width")?;
    let height = r.u32("info.height")?;
    let origin = transform(&mut r, "info.", "origin.position", "origin.orientation")?;
    let cells = r.i8_seq("data")?;
    if cells.len() as u64 != u64::from(width) * u64::from(height) {
        return Err(CdrError {
            field: "data".to_string(),
            message: format!(
                "{} cells for a {width} x {height} grid ({} expected)",
                cells.len(),
                u64::from(width) * u64::from(height)
            ),
        });
    }
    Ok(OccupancyGrid {
        header,
        resolution,
        width,
        height,
        origin,
        data: cells,
    })
}

fn put_header(w: &mut CdrWriter, stamp: (i32, u32), frame: &str) {
    w.i32(stamp.0);
    w.u32(stamp.1);
    w.string(frame);
}

fn put_transform(w: &mut CdrWriter, t: &Transform) {
    for v in t.translation.iter().chain(t.rotation.iter()) {
        w.f64(*v);
    }
}

/// Encodes a `LaserScan` stamped `(sec, nanosec)` (timing fields zero, no intensities).
pub fn encode_laser_scan(scan: &LaserScan, stamp: (i32, u32)) -> Vec<u8> {
    let mut w = CdrWriter::new();
    put_header(&mut w, stamp, &scan.header.frame_id);
    for v in [
        scan.angle_min,
        scan.angle_max,
        scan.angle_increment,
        0.0,
        0.0,
        scan.range_min,
        scan.range_max,
    ] {
        w.f32(v);
    }
    w.f32_seq(&scan.ranges);
    w.f32_seq(&[]);
    w.finish()
}

/// Encodes a `TFMessage` whose transforms all carry `stamp`.
pub fn encode_tf_message(transforms: &[(&str, &str, Transform)], stamp: (i32, u32)) -> Vec<u8> {
    let mut w = CdrWriter::new();
    w.u32(transforms.len() as u32);
    for (parent, child, t) in transforms {
        put_header(&mut w, stamp, parent);
        w.string(child);
        put_transform(&mut w, t);
    }
    w.finish()
}

/// Encodes a `PoseWithCovarianceStamped` (zero covariance) or a `PoseStamped`.
pub fn encode_stamped_pose(
    frame: &str,
    pose: &Transform,
    stamp: (i32, u32),
    with_covariance: bool,
) -> Vec<u8> {
    let mut w = CdrWriter::new();
    put_header(&mut w, stamp, frame);
    put_transform(&mut w, pose);
    if with_covariance {
        for _ in 0..36 {
            w.f64(0.0);
        }
    }
    w.finish()
}

/// Encodes an `OccupancyGrid`.
pub fn encode_occupancy_grid(grid: &OccupancyGrid, stamp: (i32, u32)) -> Vec<u8> {
    let mut w = CdrWriter::new();
    put_header(&mut w, stamp, &grid.header.frame_id);
    w.i32(0);
    w.u32(0);
    w.f32(grid.resolution);
    w.u32(grid.width);
    w.u32(grid.height);
    put_transform(&mut w, &grid.origin);
    w.i8_seq(&grid.data);
    w.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_message_reads_back_what_was_written() {
        let scan = LaserScan {
            header: Header {
                stamp: 12.5,
                frame_id: "base_scan".to_string(),
            },
            angle_min: -1.0,
            angle_max: 1.0,
            angle_increment: 0.5,
            range_min: 0.1,
            range_max: 8.0,
            ranges: vec![1.0, 2.0, f32::INFINITY, f32::NAN, 0.5],
        };
        let got = laser_scan(&encode_laser_scan(&scan, (12, 500_000_000))).unwrap();
        assert_eq!(got.header, scan.header);
        assert_eq!(got.ranges.len(), 5);
        assert!(got.ranges[3].is_nan());
        let t = Transform {
            translation: [1.0, 2.0, 0.0],
            rotation: [0.0, 0.0, 0.6, 0.8],
        };
        let tf = tf_message(&encode_tf_message(
            &[("map", "odom", t), ("odom", "base_link", t)],
            (3, 0),
        ))
        .unwrap();
        assert_eq!(tf.len(), 2);
        assert_eq!(tf[1].header.frame_id, "odom");
        assert_eq!(tf[1].child_frame_id, "base_link");
        assert_eq!(tf[1].transform, t);
        for cov in [false, true] {
            let p = stamped_pose(&encode_stamped_pose("map", &t, (1, 1), cov), cov).unwrap();
            assert_eq!(p.pose, t);
            assert_eq!(p.header.frame_id, "map");
        }
        let grid = OccupancyGrid {
            header: Header {
                stamp: 0.0,
                frame_id: "map".to_string(),
            },
            resolution: 0.05,
            width: 3,
            height: 2,
            origin: t,
            data: vec![-1, 0, 100, 50, 0, 0],
        };
        assert_eq!(
            occupancy_grid(&encode_occupancy_grid(&grid, (0, 0))).unwrap(),
            grid
        );
    }

    #[test]
    fn a_truncated_scan_names_the_field() {
        let scan = LaserScan {
            header: Header {
                stamp: 0.0,
                frame_id: "laser".to_string(),
            },
            angle_min: 0.0,
            angle_max: 1.0,
            angle_increment: 0.5,
            range_min: 0.0,
            range_max: 8.0,
            ranges: vec![1.0; 10],
        };
        let bytes = encode_laser_scan(&scan, (0, 0));
        let e = laser_scan(&bytes[..bytes.len() - 12]).unwrap_err();
        assert_eq!(e.field, "ranges");
        let e = laser_scan(&bytes[..20]).unwrap_err();
        assert_eq!(e.field, "header.frame_id");
    }
}
