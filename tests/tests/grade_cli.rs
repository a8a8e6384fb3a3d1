//! The `grade` example end to end on the committed recording (`tests/recording/`): a bag,
//! a CARMEN log and the scan CSV of one recording, graded from the command line, write the
//! same calibrated AMCL file and the same readings; the report says where the poses came
//! from; a bad flag value is refused naming what the bag has.
//!
//! `cargo test` builds the workspace's examples beside the tests, so the binary is found
//! next to this test's own (`target/<profile>/examples/grade`).

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR")))
}

fn grade_binary() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let profile = exe.parent().and_then(Path::parent).unwrap();
    let bin = profile.join("examples").join("grade");
    assert!(
        bin.is_file(),
        "{} is missing: `cargo test` builds it (with --test filters, add `--examples`)",
        bin.display()
    );
    bin
}

/// Runs the example with `args` into a fresh `out` directory; returns its stdout, stderr
/// and whether it succeeded.
fn run(out: &str, args: &[&str]) -> (String, String, bool, PathBuf) {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(out);
    let _ = std::fs::remove_dir_all(&dir);
    let o = Command::new(grade_binary())
        .current_dir(root())
        .args(args)
        .args(["--out", dir.to_str().unwrap(), "--quiet"])
        .output()
        .unwrap();
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        o.status.success(),
        dir,
    )
}

#[test]
fn a_bag_a_carmen_log_and_a_csv_of_one_recording_grade_alike_from_the_command_line() {
    let common = [
        "--map",
        "data/apartment.yaml",
        "--model",
        "data/amcl_hand_tuned.yaml",
    ];
    let runs = [
        ("cli_csv", vec!["--scans", "recording/scans.csv"]),
        ("cli_mcap", vec!["--bag", "recording/rec_mcap"]),
        (
            "cli_db3_pose",
            vec![
                "--bag",
                "recording/rec_sqlite3",
                "--pose-topic",
                "/amcl_pose",
            ],
        ),
        ("cli_carmen", vec!["--carmen", "recording/rec.clf"]),
    ];
    let mut first: Option<(String, String)> = None;
    let mut csv_report = String::new();
    for (out, log) in runs {
        let args: Vec<&str> = log.iter().copied().chain(common).collect();
        let (stdout, stderr, ok, dir) = run(out, &args);
        assert!(ok, "{out}: {stderr}");
        let amcl = std::fs::read_to_string(dir.join("amcl_calibrated.yaml")).unwrap();
        let readings = std::fs::read_to_string(dir.join("readings.csv")).unwrap();
        if out != "cli_csv" {
            assert!(
                stdout.contains("graded optimistically"),
                "{out}: the report names no provenance"
            );
        }
        match out {
            "cli_mcap" => {
                assert!(stdout
                    .contains("poses from the TF chain map -> odom -> base_link -> base_scan"))
            }
            "cli_db3_pose" => assert!(
                stdout.contains("poses from /amcl_pose, composed with base_link -> base_scan")
            ),
            "cli_carmen" => {
                assert!(stdout.contains("poses from the ROBOTLASER1 lines' laser poses"))
            }
            _ => {}
        }
        // The report differs from the CSV's only by the source's name and the provenance
        // note.
        let label = Path::new(log[1]).file_name().unwrap().to_str().unwrap();
        let report: String = stdout
            .lines()
            .filter(|l| !l.contains("graded optimistically"))
            .map(|l| l.replace(label, "scans.csv") + "\n")
            .collect();
        if out == "cli_csv" {
            csv_report = report;
        } else {
            assert!(
                report == csv_report,
                "{out}: the report differs from the CSV's beyond its source"
            );
        }
        match &first {
            None => first = Some((amcl, readings)),
            Some((a, r)) => {
                assert!(
                    a == &amcl,
                    "{out}: another amcl_calibrated.yaml than the CSV's"
                );
                assert!(r == &readings, "{out}: other readings than the CSV's");
            }
        }
    }
}

#[test]
fn the_map_comes_from_the_bag_or_from_the_logs_own_scans() {
    let (_, stderr, ok, dir) = run(
        "cli_bag_map",
        &["--bag", "recording/rec_mcap", "--sigma-hit", "0.1"],
    );
    assert!(ok, "{stderr}");
    assert!(dir.join("map.yaml").is_file() && dir.join("map.pgm").is_file());
    let (stdout, stderr, ok, dir) = run(
        "cli_carmen_map",
        &[
            "--carmen",
            "recording/rec.clf",
            "--sigma-hit",
            "0.1",
            "--map-split",
            "interleave:25",
        ],
    );
    assert!(ok, "{stderr}");
    assert!(dir.join("map.pgm").is_file());
    assert!(
        stdout.contains("(alternate blocks of 25 scans) by hit/visit counting at 0.05 m"),
        "{stdout}"
    );
}

#[test]
fn bad_recording_arguments_are_refused_by_name() {
    let (_, stderr, ok, _) = run(
        "cli_bad_topic",
        &["--bag", "recording/rec_mcap", "--scan-topic", "/laser"],
    );
    assert!(!ok);
    assert!(
        stderr.contains("rec_mcap: the bag has no LaserScan on /laser; its topics: /amcl_pose"),
        "{stderr}"
    );
    let (_, stderr, ok, _) = run(
        "cli_bad_split",
        &["--carmen", "recording/rec.clf", "--map-split", "half"],
    );
    assert!(!ok);
    assert!(stderr.contains("--map-split takes time:F"), "{stderr}");
    let (_, stderr, ok, _) = run(
        "cli_tf_no_bag",
        &[
            "--scans",
            "recording/scans.csv",
            "--map",
            "data/apartment.yaml",
            "--tf-tolerance",
            "0.2",
        ],
    );
    assert!(!ok);
    assert!(stderr.contains("go with --bag"), "{stderr}");
}
