//! Bags written with the crates that read them (MCAP plain, lz4, zstd; SQLite3), read
//! back into scans: poses from TF interpolated at each stamp, from a pose topic, scans set
//! aside without a transform, the map from `/map`, and malformed bags refused by place.

use std::path::{Path, PathBuf};

use inloop_logs::bag::write::{write_db3, write_mcap, Chunks, OwnedMessage};
use inloop_logs::msgs::{
    encode_laser_scan, encode_occupancy_grid, encode_stamped_pose, encode_tf_message, Header,
    LaserScan, OccupancyGrid, Transform, LASER_SCAN, OCCUPANCY_GRID, POSE_WITH_COVARIANCE_STAMPED,
    TF_MESSAGE,
};
use inloop_logs::tf::from_yaw;
use inloop_logs::{convert_bag, find_map, open_bag, BagOptions, BagSummary, PoseSource, ScanRow};

fn planar(x: f64, y: f64, theta: f64) -> Transform {
    Transform {
        translation: [x, y, 0.0],
        rotation: from_yaw(theta),
    }
}

fn stamp(t: f64) -> (i32, u32) {
    let ns = (t * 1e9).round() as u64;
    ((ns / 1_000_000_000) as i32, (ns % 1_000_000_000) as u32)
}

fn msg(topic: &str, ty: &str, t: f64, data: Vec<u8>) -> OwnedMessage {
    OwnedMessage {
        topic: topic.to_string(),
        type_name: ty.to_string(),
        log_time: (t * 1e9).round() as u64,
        data,
    }
}

/// The robot's base at time t: a slow arc.
fn base_at(t: f64) -> (f64, f64, f64) {
    (1.0 + 0.2 * t, 2.0 + 0.1 * t, 0.3 * t)
}

/// The laser 0.25 m ahead of the base, turned by 0.1 rad.
const MOUNT: (f64, f64, f64) = (0.25, 0.0, 0.1);

/// A recording: /tf_static once, /map once, /tf (odom -> base_footprint at 20 Hz, map
/// -> odom a fixed offset at 5 Hz), /amcl_pose at 20 Hz, /scan at 5 Hz between TF samples.
fn recording(tf_until: f64) -> Vec<OwnedMessage> {
    let mut out = vec![
        msg(
            "/tf_static",
            TF_MESSAGE,
            0.0,
            encode_tf_message(
                &[(
                    "base_footprint",
                    "base_scan",
                    planar(MOUNT.0, MOUNT.1, MOUNT.2),
                )],
                (0, 0),
            ),
        ),
        msg(
            "/map",
            OCCUPANCY_GRID,
            0.0,
            encode_occupancy_grid(
                &OccupancyGrid {
                    header: Header {
                        stamp: 0.0,
                        frame_id: "map".to_string(),
                    },
                    resolution: 0.5,
                    width: 4,
                    height: 3,
                    origin: planar(-1.0, -1.0, 0.0),
                    data: vec![0, 0, 100, -1, 0, 0, 0, 0, 100, 100, 100, 100],
                },
                (0, 0),
            ),
        ),
    ];
    for k in 0..=80 {
        let t = k as f64 * 0.05;
        let (x, y, th) = base_at(t);
        if t <= tf_until {
            // odom = base pose minus the map -> odom offset (0.5, 0, 0), unrotated.
            out.push(msg(
                "/tf",
                TF_MESSAGE,
                t,
                encode_tf_message(
                    &[("odom", "base_footprint", planar(x - 0.5, y, th))],
                    stamp(t),
                ),
            ));
            if k % 4 == 0 {
                out.push(msg(
                    "/tf",
                    TF_MESSAGE,
                    t,
                    encode_tf_message(&[("map", "odom", planar(0.5, 0.0, 0.0))], stamp(t)),
                ));
            }
        }
        out.push(msg(
            "/amcl_pose",
            POSE_WITH_COVARIANCE_STAMPED,
            t,
            encode_stamped_pose("map", &planar(x, y, th), stamp(t), true),
        ));
        if k % 4 == 2 {
            let ts = t + 0.013;
            let scan = LaserScan {
                header: Header {
                    stamp: ts,
                    frame_id: "base_scan".to_string(),
                },
                angle_min: -1.5,
                angle_max: 1.5,
                angle_increment: 0.75,
                range_min: 0.1,
                range_max: 8.0,
                ranges: vec![1.0, 2.5, f32::INFINITY, f32::NAN, 7.0],
            };
            out.push(msg(
                "/scan",
                LASER_SCAN,
                ts + 0.02,
                encode_laser_scan(&scan, stamp(ts)),
            ));
        }
    }
    out.sort_by_key(|m| m.log_time);
    out
}

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn read(path: &Path, options: &BagOptions) -> Result<(Vec<ScanRow>, BagSummary), String> {
    let bag = open_bag(path).map_err(|e| e.to_string())?;
    let mut rows = Vec::new();
    let s = convert_bag(
        &bag,
        options,
        &mut |r| {
            rows.push(r.clone());
            Ok(())
        },
        &mut |_| {},
    )
    .map_err(|e| e.to_string())?;
    Ok((rows, s))
}

/// The laser's expected map pose at t.
fn laser_at(t: f64) -> [f64; 3] {
    let (x, y, th) = base_at(t);
    let (s, c) = th.sin_cos();
    [
        x + c * MOUNT.0 - s * MOUNT.1,
        y + s * MOUNT.0 + c * MOUNT.1,
        th + MOUNT.2,
    ]
}

fn all_storages(d: &Path, messages: &[OwnedMessage]) -> Vec<PathBuf> {
    let mut paths = Vec::new();
    for (name, chunks) in [
        ("plain.mcap", Chunks::Plain),
        ("lz4.mcap", Chunks::Lz4),
        ("zstd.mcap", Chunks::Zstd),
    ] {
        let p = d.join(name);
        write_mcap(&p, messages, chunks, 4096).unwrap();
        paths.push(p);
    }
    let p = d.join("rec.db3");
    write_db3(&p, messages).unwrap();
    paths.push(p);
    paths
}

#[test]
fn tf_poses_are_interpolated_at_each_stamp_in_every_storage() {
    let d = dir("tf_poses");
    let messages = recording(f64::INFINITY);
    let mut first: Option<Vec<ScanRow>> = None;
    for p in all_storages(&d, &messages) {
        let (rows, s) = read(&p, &BagOptions::default()).unwrap();
        assert_eq!(rows.len(), 20, "{}", p.display());
        assert_eq!(s.set_aside, 0);
        assert_eq!(
            s.pose_source,
            Some(PoseSource::Tf {
                chain: "map -> odom -> base_footprint -> base_scan".to_string()
            })
        );
        for r in &rows {
            let want = laser_at(r.stamp);
            // Linear interpolation of a slow arc: within its second-order error.
            for i in 0..3 {
                assert!(
                    (r.pose[i] - want[i]).abs() < 2e-4,
                    "{} {:?} {:?}",
                    r.stamp,
                    r.pose,
                    want
                );
            }
            assert_eq!(r.angle_increment, 0.75);
            assert_eq!(r.ranges[2], f64::INFINITY);
            assert!(r.ranges[3].is_nan());
        }
        match &first {
            None => first = Some(rows),
            Some(f) => assert_eq!(format!("{f:?}"), format!("{rows:?}"), "{}", p.display()),
        }
    }
}

#[test]
fn poses_from_a_pose_topic_are_composed_with_the_static_mount() {
    let d = dir("pose_topic");
    let p = d.join("rec.mcap");
    write_mcap(&p, recording(f64::INFINITY), Chunks::Zstd, 4096).unwrap();
    let options = BagOptions {
        pose_topic: Some("/amcl_pose".to_string()),
        ..BagOptions::default()
    };
    let (rows, s) = read(&p, &options).unwrap();
    assert_eq!(rows.len(), 20);
    assert_eq!(
        s.pose_source,
        Some(PoseSource::Topic {
            topic: "/amcl_pose".to_string(),
            static_chain: "base_footprint -> base_scan".to_string()
        })
    );
    for r in &rows {
        let want = laser_at(r.stamp);
        for (got, want) in r.pose.iter().zip(want) {
            assert!((got - want).abs() < 2e-4);
        }
    }
    assert!(s
        .provenance()
        .contains("/amcl_pose, composed with base_footprint -> base_scan"));
    assert!(s.provenance().contains("graded optimistically"));
}

#[test]
fn scans_past_the_transforms_are_set_aside_and_counted() {
    let d = dir("set_aside");
    let p = d.join("rec.db3");
    // /tf stops at 2.0 s: scans after 2.1 s have no transform within 0.1 s.
    write_db3(&p, recording(2.0)).unwrap();
    let (rows, s) = read(&p, &BagOptions::default()).unwrap();
    assert_eq!(rows.len() as u64 + s.set_aside, 20);
    assert!(s.set_aside >= 9, "{s:?}");
    let why = s.first_set_aside.unwrap();
    assert!(
        why.contains("on /scan: no transform from map to base_scan at t = 2.113 s"),
        "{why}"
    );
    assert!(why.contains("/tf has odom -> base_footprint from"), "{why}");
}

#[test]
fn the_map_comes_from_the_map_topic() {
    let d = dir("map");
    let p = d.join("rec.mcap");
    write_mcap(&p, recording(f64::INFINITY), Chunks::Lz4, 4096).unwrap();
    let bag = open_bag(&p).unwrap();
    let (grid, index) = find_map(&bag, &BagOptions::default()).unwrap().unwrap();
    assert_eq!((grid.width, grid.height, index), (4, 3, 1));
    let files = inloop_logs::map_files(&grid, "map", &bag.label).unwrap();
    assert!(files.yaml.contains("resolution: 0.5"));
}

#[test]
fn malformed_bags_are_refused_by_place() {
    let d = dir("malformed");
    let messages = recording(f64::INFINITY);
    // A truncated MCAP: the error names the file and the byte.
    let p = d.join("full.mcap");
    write_mcap(&p, &messages, Chunks::Zstd, 4096).unwrap();
    let bytes = std::fs::read(&p).unwrap();
    let t = d.join("cut.mcap");
    std::fs::write(&t, &bytes[..bytes.len() / 2]).unwrap();
    let e = read(&t, &BagOptions::default()).unwrap_err();
    assert!(e.starts_with("cut.mcap at byte "), "{e}");
    assert!(e.contains("the MCAP reader stopped"), "{e}");
    // A scan whose CDR is cut short: index, topic and field.
    let mut bad = messages.clone();
    let i = bad.iter().position(|m| m.topic == "/scan").unwrap();
    bad[i].data.truncate(40);
    let p = d.join("bad_cdr.db3");
    write_db3(&p, &bad).unwrap();
    let e = read(&p, &BagOptions::default()).unwrap_err();
    assert_eq!(
        e,
        format!("bad_cdr.db3 message {i} on /scan, field 'time_increment': sensor_msgs/msg/LaserScan does not decode: the message ends at byte 36 of its body; this 4-byte field needs bytes 36..40")
    );
    assert!(
        e.starts_with(&format!("bad_cdr.db3 message {i} on /scan, field '")),
        "{e}"
    );
    // Two LaserScan topics and no --scan-topic.
    let mut two = messages.clone();
    let mut extra = two[i].clone();
    extra.topic = "/scan_rear".to_string();
    two.push(extra);
    let p = d.join("two.mcap");
    write_mcap(&p, &two, Chunks::Plain, 4096).unwrap();
    let e = read(&p, &BagOptions::default()).unwrap_err();
    assert!(
        e.contains("more than one LaserScan topic (/scan, /scan_rear): name one with --scan-topic"),
        "{e}"
    );
    let (rows, _) = read(
        &p,
        &BagOptions {
            scan_topic: Some("/scan_rear".to_string()),
            ..BagOptions::default()
        },
    )
    .unwrap();
    assert_eq!(rows.len(), 1);
    // No such topic: the bag's topics are listed.
    let e = read(
        &p,
        &BagOptions {
            scan_topic: Some("/laser".to_string()),
            ..BagOptions::default()
        },
    )
    .unwrap_err();
    assert!(e.contains("no LaserScan on /laser; its topics: /amcl_pose (geometry_msgs/msg/PoseWithCovarianceStamped)"), "{e}");
    // Not a bag at all.
    let p = d.join("junk.db3");
    std::fs::write(&p, b"not sqlite").unwrap();
    let e = read(&p, &BagOptions::default()).unwrap_err();
    assert!(e.starts_with("junk.db3: "), "{e}");
}

/// A splitmix64 step: the mutations' seeded randomness.
fn next(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// `bytes` with a few bytes overwritten, or cut short.
fn mutate(bytes: &[u8], state: &mut u64) -> Vec<u8> {
    let mut b = bytes.to_vec();
    if next(state) % 4 == 0 {
        b.truncate((next(state) % bytes.len() as u64) as usize);
        return b;
    }
    for _ in 0..1 + next(state) % 8 {
        let i = (next(state) % b.len() as u64) as usize;
        b[i] = next(state) as u8;
    }
    b
}

#[test]
fn mutated_bags_and_logs_are_refused_or_read_never_panic() {
    let d = dir("mutated");
    let messages = recording(f64::INFINITY);
    let mcap = d.join("seed.mcap");
    write_mcap(&mcap, &messages, Chunks::Plain, 1 << 20).unwrap();
    let db3 = d.join("seed.db3");
    write_db3(&db3, &messages).unwrap();
    let mut state = 20;
    let mut refused = 0;
    for (seed, name) in [(&mcap, "m.mcap"), (&db3, "m.db3")] {
        let bytes = std::fs::read(seed).unwrap();
        for _ in 0..150 {
            let p = d.join(name);
            std::fs::write(&p, mutate(&bytes, &mut state)).unwrap();
            if let Err(e) = read(&p, &BagOptions::default()) {
                assert!(e.starts_with(name), "{e}");
                refused += 1;
            }
        }
    }
    assert!(
        refused > 50,
        "only {refused} of 300 mutated bags were refused"
    );
    let text = "PARAM robot_front_laser_max 8\nROBOTLASER1 0 -1.5 3.0 1.0 8.0 0.01 0 4 1.0 8.0 9.5 0.0 0 0.5 0.5 0.1 0 0 0 0 0 0 0 0 7.5 h 7.6\n".repeat(20);
    for _ in 0..300 {
        let bytes = mutate(text.as_bytes(), &mut state);
        let r = inloop_logs::read_carmen(
            "m.log",
            &bytes[..],
            &inloop_logs::CarmenOptions::default(),
            |_| Ok(()),
        );
        if let Err(e) = r {
            assert!(e.to_string().starts_with("m.log"), "{e}");
        }
    }
}

#[test]
fn a_record_longer_than_its_chunk_is_refused() {
    // The first chunk's CRC zeroed (0 means "not computed", so nothing checks it) and its
    // first record's length made longer than the chunk: mcap 0.26 overflows on this.
    let d = dir("long_record");
    let p = d.join("seed.mcap");
    write_mcap(&p, recording(f64::INFINITY), Chunks::Plain, 1 << 20).unwrap();
    let mut b = std::fs::read(&p).unwrap();
    let u64_at = |b: &[u8], i: usize| u64::from_le_bytes(b[i..i + 8].try_into().unwrap());
    let mut pos = 8;
    while b[pos] != 0x06 {
        pos += 9 + u64_at(&b, pos + 1) as usize;
    }
    let crc_at = pos + 9 + 24;
    b[crc_at..crc_at + 4].fill(0);
    let records = crc_at + 4 + 4 + 8;
    let longer = u64_at(&b, records - 8) + 1000;
    b[records + 1..records + 9].copy_from_slice(&longer.to_le_bytes());
    let cut = d.join("long.mcap");
    std::fs::write(&cut, &b).unwrap();
    let e = read(&cut, &BagOptions::default()).unwrap_err();
    assert!(e.starts_with("long.mcap at byte "), "{e}");
    if cfg!(debug_assertions) {
        assert!(
            e.contains("the MCAP reader failed on malformed records"),
            "{e}"
        );
    }
}
