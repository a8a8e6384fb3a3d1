//! One recording of the simulated robot, written by an independent tool
//! (`tools/rosbags/make_recording.py`, the Python `rosbags` package) as a ROS 2 bag in MCAP
//! and in SQLite3 storage, as a CARMEN log and as the grade's scan CSV (`tests/recording/`):
//! every input reaches the grade through the same scan reader and gives the same readings
//! and the same grade bytes, under Chapter 10's score and under nav2's.

use std::io::Write;
use std::path::{Path, PathBuf};

use inloop_files::RobotFileError;
use inloop_lab::grade::nav2::{nav2_grade_files, params_of, Nav2Map, Nav2ScanReader};
use inloop_lab::grade::{grade, GradeConfig, GradeFiles, GradeMap, ModelChoice, ScanReader};
use inloop_logs::{
    convert_bag, find_map, map_files, map_from_log, open_bag, open_log, read_carmen, BagOptions,
    CarmenOptions, LogError, MapRule, ScanRow, HEADER,
};

/// The label every input is graded under, so the reports may be compared byte for byte
/// (a report names its source; that name is the one difference the inputs are allowed).
const LABEL: &str = "recording";

fn dir() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/recording"))
}

fn data(name: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/data")).join(name)
}

/// An input of the recording, as the scan CSV's bytes reach the reader.
enum Input {
    Csv(PathBuf),
    Bag(PathBuf, BagOptions),
    Carmen(PathBuf),
}

/// Streams `input` as scan-CSV bytes into `push`; a fault the reader finds in a row is
/// reported at the row's origin (the CARMEN line, the bag message).
fn feed(
    input: &Input,
    push: &mut dyn FnMut(&[u8]) -> Result<(), RobotFileError>,
) -> Result<(), String> {
    let mut line = String::new();
    let mut row = |r: &ScanRow, push: &mut dyn FnMut(&[u8]) -> Result<(), RobotFileError>| {
        line.clear();
        r.write_csv(&mut line);
        push(line.as_bytes())
            .map_err(|e| r.fault(LABEL, e.field.as_ref().map(|f| f.name()), e.message))
    };
    match input {
        Input::Csv(p) => push(&std::fs::read(p).unwrap()).map_err(|e| e.to_string()),
        Input::Bag(p, options) => {
            push(HEADER.as_bytes()).map_err(|e| e.to_string())?;
            let bag = open_bag(p).map_err(|e| e.to_string())?;
            let s = convert_bag(&bag, options, &mut |r| row(r, push), &mut |_| {})
                .map_err(|e| e.to_string())?;
            assert_eq!((s.scans, s.written, s.set_aside), (300, 300, 0), "{s:?}");
            Ok(())
        }
        Input::Carmen(p) => {
            push(HEADER.as_bytes()).map_err(|e| e.to_string())?;
            let log = open_log(p).map_err(|e| e.to_string())?;
            let s = read_carmen(LABEL, log, &CarmenOptions::default(), |r| row(&r, push))
                .map_err(|e| e.to_string())?;
            assert_eq!(s.scans, 300);
            assert_eq!(s.skipped.get("ODOM"), Some(&300));
            Ok(())
        }
    }
}

fn inputs() -> Vec<(String, Input)> {
    let d = dir();
    let gz = Path::new(env!("CARGO_TARGET_TMPDIR")).join("rec.clf.gz");
    let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    enc.write_all(&std::fs::read(d.join("rec.clf")).unwrap())
        .unwrap();
    std::fs::write(&gz, enc.finish().unwrap()).unwrap();
    let pose_topic = BagOptions {
        pose_topic: Some("/amcl_pose".to_string()),
        ..BagOptions::default()
    };
    let pose_stamped = BagOptions {
        pose_topic: Some("/pose".to_string()),
        ..BagOptions::default()
    };
    vec![
        ("csv".to_string(), Input::Csv(d.join("scans.csv"))),
        (
            "mcap, /pose (PoseStamped)".to_string(),
            Input::Bag(d.join("rec_mcap"), pose_stamped.clone()),
        ),
        (
            "sqlite3, /pose (PoseStamped)".to_string(),
            Input::Bag(d.join("rec_sqlite3"), pose_stamped),
        ),
        (
            "mcap, tf".to_string(),
            Input::Bag(d.join("rec_mcap"), BagOptions::default()),
        ),
        (
            "sqlite3, tf".to_string(),
            Input::Bag(d.join("rec_sqlite3"), BagOptions::default()),
        ),
        (
            "mcap file, /amcl_pose".to_string(),
            Input::Bag(d.join("rec_mcap/rec_mcap.mcap"), pose_topic.clone()),
        ),
        (
            "sqlite3 file, /amcl_pose".to_string(),
            Input::Bag(d.join("rec_sqlite3/rec_sqlite3.db3"), pose_topic),
        ),
        ("carmen".to_string(), Input::Carmen(d.join("rec.clf"))),
        ("carmen, gzip".to_string(), Input::Carmen(gz)),
    ]
}

fn map() -> (String, Vec<u8>) {
    (
        std::fs::read_to_string(data("apartment.yaml")).unwrap(),
        std::fs::read(data("apartment.pgm")).unwrap(),
    )
}

fn choice() -> ModelChoice {
    let amcl = std::fs::read_to_string(data("amcl_hand_tuned.yaml")).unwrap();
    ModelChoice::from_file(&amcl, "amcl_hand_tuned.yaml").unwrap()
}

#[test]
fn every_input_of_one_recording_gives_the_same_chapter10_grade_bytes() {
    let (yaml, pgm) = map();
    let map = GradeMap::load(&yaml, "apartment.yaml", &pgm, "apartment.pgm").unwrap();
    let choice = choice();
    let config = GradeConfig::default();
    let mut first: Option<(String, GradeFiles)> = None;
    for (name, input) in inputs() {
        let mut reader = ScanReader::new(LABEL, &map, choice.range_window());
        feed(&input, &mut |b| reader.push(b)).unwrap();
        let readings = reader.finish().unwrap();
        assert_eq!(readings.scans.len(), 300, "{name}");
        assert!(
            readings.tally.no_returns > 0,
            "{name}: the no-return readings are graded"
        );
        let g = grade(&readings, &choice, &config, &mut |_| {}).unwrap();
        let files = GradeFiles::new(&readings, &choice, &g).unwrap();
        match &first {
            None => first = Some((name, files)),
            Some((first_name, f)) => {
                assert!(
                    f.report_json == files.report_json,
                    "{name}'s report.json differs from {first_name}'s"
                );
                assert!(
                    f.report_markdown == files.report_markdown,
                    "{name}'s report.md differs"
                );
                assert!(
                    f.amcl_yaml == files.amcl_yaml,
                    "{name}'s amcl_calibrated.yaml differs"
                );
                assert!(
                    f.model_json == files.model_json,
                    "{name}'s model.json differs"
                );
            }
        }
    }
}

#[test]
fn every_input_of_one_recording_gives_the_same_nav2_grade_bytes() {
    let (yaml, pgm) = map();
    let choice = choice();
    let params = params_of(&choice);
    let config = GradeConfig::default();
    let mut first: Option<(String, String, String)> = None;
    for (name, input) in inputs() {
        let nav2_map = Nav2Map::load(&yaml, "apartment.yaml", &pgm, "apartment.pgm").unwrap();
        let mut reader = Nav2ScanReader::new(LABEL, nav2_map, &params);
        feed(&input, &mut |b| reader.push(b)).unwrap();
        let data = reader.finish().unwrap();
        let (_, files) = nav2_grade_files(&data, &choice, &config, None).unwrap();
        let got = (files.report_json, files.amcl_yaml, files.readings_csv);
        match &first {
            None => first = Some(got),
            Some(f) => assert!(f == &got, "{name}'s nav2 grade differs from the CSV's"),
        }
    }
}

#[test]
fn the_bags_map_is_the_recordings_map() {
    let (yaml, pgm) = map();
    let given = GradeMap::load(&yaml, "apartment.yaml", &pgm, "apartment.pgm").unwrap();
    for bag in ["rec_mcap", "rec_sqlite3"] {
        let bag = open_bag(&dir().join(bag)).unwrap();
        let (grid, index) = find_map(&bag, &BagOptions::default()).unwrap().unwrap();
        assert_eq!(index, 1);
        let files = map_files(&grid, "map", &bag.label).unwrap();
        let pgm = files.pgm.clone();
        let from_bag =
            GradeMap::load(&files.yaml, &files.yaml_name, &pgm, &files.pgm_name).unwrap();
        assert!(
            from_bag.grid == given.grid,
            "{}: the map from /map differs",
            bag.label
        );
        assert_eq!(from_bag.origin, given.origin);
    }
}

#[test]
fn the_independent_bag_cut_short_is_refused_at_its_byte() {
    let bytes = std::fs::read(dir().join("rec_mcap/rec_mcap.mcap")).unwrap();
    let cut = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cut_rec.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() * 2 / 3]).unwrap();
    let bag = open_bag(&cut).unwrap();
    let e = convert_bag(&bag, &BagOptions::default(), &mut |_| Ok(()), &mut |_| {}).unwrap_err();
    let text = e.to_string();
    assert!(text.starts_with("cut_rec.mcap at byte "), "{text}");
    assert!(text.contains("the MCAP reader stopped"), "{text}");
}

/// One pass over the fixture's CARMEN log; `alter` may change each scan before the sink.
fn carmen_pass(
    alter: &mut dyn FnMut(&mut ScanRow),
    sink: &mut dyn FnMut(&ScanRow) -> inloop_logs::LogResult<()>,
) -> inloop_logs::LogResult<()> {
    let log = open_log(&dir().join("rec.clf"))?;
    read_carmen(LABEL, log, &CarmenOptions::default(), |mut r| {
        alter(&mut r);
        sink(&r)
    })
    .map(|_| ())
}

#[test]
fn a_map_built_from_the_log_uses_none_of_the_graded_scans() {
    let rule = MapRule::default();
    let built = map_from_log(LABEL, rule, "map", &mut |sink| {
        carmen_pass(&mut |_| {}, sink)
    })
    .unwrap();
    assert_eq!((built.mapping_scans, built.survey.scans), (150, 300));
    // The graded half's ranges halved in the counting pass: the same map, byte for byte.
    let split_at = built.survey.span.0 + 0.5 * (built.survey.span.1 - built.survey.span.0);
    let mut passes = 0;
    let altered = map_from_log(LABEL, rule, "map", &mut |sink| {
        passes += 1;
        let counting = passes == 2;
        carmen_pass(
            &mut |r| {
                if counting && r.stamp >= split_at {
                    r.ranges.iter_mut().for_each(|z| *z *= 0.5);
                }
            },
            sink,
        )
    })
    .unwrap();
    assert!(
        altered.files == built.files,
        "a graded scan changed the map"
    );
    // The mapping half's ranges halved: a different map (the test can fail).
    let mut passes = 0;
    let moved = map_from_log(LABEL, rule, "map", &mut |sink| {
        passes += 1;
        let counting = passes == 2;
        carmen_pass(
            &mut |r| {
                if counting && r.stamp < split_at {
                    r.ranges.iter_mut().for_each(|z| *z *= 0.5);
                }
            },
            sink,
        )
    })
    .unwrap();
    assert!(moved.files.pgm != built.files.pgm);
    // Graded on it: only the graded half reaches the reader, and the report says how
    // close the two halves lie.
    let mut log_map = built;
    let f = log_map.files.clone();
    let map = GradeMap::load(&f.yaml, &f.yaml_name, &f.pgm, &f.pgm_name).unwrap();
    let choice = choice();
    let mut reader = ScanReader::new(LABEL, &map, choice.range_window());
    reader.push(HEADER.as_bytes()).unwrap();
    let mut line = String::new();
    carmen_pass(&mut |_| {}, &mut |r| {
        if log_map.graded(r) {
            line.clear();
            r.write_csv(&mut line);
            reader
                .push(line.as_bytes())
                .map_err(|e| LogError::file(LABEL, e.to_string()))?;
        }
        Ok(())
    })
    .unwrap();
    let readings = reader.finish().unwrap();
    let graded = readings.scans.len() as u64 + readings.tally.scans_in_obstacle;
    assert_eq!(graded, 150);
    let text = log_map.describe();
    assert!(text.contains("built from 150 of the log's 300 scans (the first 50% of its time span, 100.000 to 114.950 s)"), "{text}");
    assert!(
        text.contains("of 150 graded scans lie within 0.5 m"),
        "{text}"
    );
    grade(&readings, &choice, &GradeConfig::default(), &mut |_| {}).unwrap();
}

#[test]
fn unknown_cells_of_a_bags_map_stay_unknown() {
    use inloop_files::{load_map, Cell, OccupancyRule};
    let files = inloop_logs::write_map(2, 2, &[-1, 0, 100, 50], 0.05, [0.0, 0.0, 0.0], "m");
    let (map, _) = load_map(
        &files.yaml,
        "m.yaml",
        &files.pgm,
        "m.pgm",
        OccupancyRule::Nav2Jazzy,
    )
    .unwrap();
    assert_eq!(
        map.cells,
        vec![Cell::Unknown, Cell::Free, Cell::Occupied, Cell::Unknown]
    );
}

#[test]
fn a_map_built_from_the_bags_scans_is_the_one_built_from_the_carmen_log() {
    let rule = MapRule {
        split: inloop_logs::MapSplit::Interleave { block: 20 },
        ..MapRule::default()
    };
    let from_log = map_from_log(LABEL, rule, "map", &mut |sink| {
        carmen_pass(&mut |_| {}, sink)
    })
    .unwrap();
    for bag in ["rec_mcap", "rec_sqlite3"] {
        let bag = open_bag(&dir().join(bag)).unwrap();
        let from_bag = map_from_log(LABEL, rule, "map", &mut |sink| {
            convert_bag(&bag, &BagOptions::default(), sink, &mut |_| {}).map(|_| ())
        })
        .unwrap();
        assert!(
            from_bag.files == from_log.files,
            "{}: another map",
            bag.label
        );
        assert_eq!(from_bag.mapping_scans, 160);
    }
}

#[test]
fn a_fault_in_a_recorded_scan_is_named_where_it_was_recorded() {
    // A map far from the robot: the first scan's pose lies outside it.
    let files = inloop_logs::write_map(4, 4, &[0; 16], 0.5, [50.0, 50.0, 0.0], "far");
    let map = GradeMap::load(&files.yaml, "far.yaml", &files.pgm, "far.pgm").unwrap();
    let expect = [
        ("csv", "recording line 2, column 'x': the pose"),
        (
            "mcap, tf",
            "recording message 5 on /scan (stamp 100.000 s), field 'x': the pose",
        ),
        (
            "sqlite3, tf",
            "recording message 5 on /scan (stamp 100.000 s), field 'x': the pose",
        ),
        ("carmen", "recording line 3, field 'x': the pose"),
    ];
    for (name, input) in inputs() {
        let Some((_, want)) = expect.iter().find(|(n, _)| *n == name) else {
            continue;
        };
        let mut reader = ScanReader::new(LABEL, &map, choice().range_window());
        let e = feed(&input, &mut |b| reader.push(b)).unwrap_err();
        assert!(e.starts_with(want), "{name}: {e}");
        assert!(e.contains("lies outside the map far.yaml"), "{name}: {e}");
    }
}
