//! `tests/data/` is what `cargo run --release -p inloop-lab --example grade_data` writes,
//! byte for byte, and grading those files from disk gives the clinic's rows.

use std::path::PathBuf;

use inloop_lab::clinic::{run_clinic_on, ClinicRow, ClinicScene};
use inloop_lab::grade::simulated::{clinics, test_data_files};
use inloop_lab::grade::{grade, GradeConfig, GradeMap, GradeRow, ModelChoice, ScanReader};

fn data_dir() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/data"))
}

#[test]
fn the_test_data_is_what_the_command_writes() {
    let dir = data_dir();
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .expect("tests/data exists")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let files = test_data_files().unwrap();
    let mut expected: Vec<String> = files.iter().map(|(n, _)| n.clone()).collect();
    expected.sort();
    assert_eq!(
        names, expected,
        "tests/data holds other files than the command writes"
    );
    for (name, bytes) in &files {
        let on_disk = std::fs::read(dir.join(name)).unwrap();
        assert!(
            &on_disk == bytes,
            "tests/data/{name} is stale: run `cargo run --release -p inloop-lab --example grade_data`"
        );
    }
}

#[test]
fn grading_the_files_on_disk_gives_the_clinics_rows() {
    let dir = data_dir();
    let yaml = std::fs::read_to_string(dir.join("apartment.yaml")).unwrap();
    let pgm = std::fs::read(dir.join("apartment.pgm")).unwrap();
    let map = GradeMap::load(&yaml, "apartment.yaml", &pgm, "apartment.pgm").unwrap();
    let amcl = std::fs::read_to_string(dir.join("amcl_hand_tuned.yaml")).unwrap();
    let choice = ModelChoice::from_file(&amcl, "amcl_hand_tuned.yaml").unwrap();
    for (stem, config) in clinics() {
        let name = format!("scans_{stem}.csv");
        let mut reader = ScanReader::new(&name, &map, choice.range_window());
        reader
            .push(&std::fs::read(dir.join(&name)).unwrap())
            .unwrap();
        let readings = reader.finish().unwrap();
        let scene = ClinicScene::build(&config).unwrap();
        let clinic = run_clinic_on(&scene).unwrap();
        let config = GradeConfig {
            pit_seed: Some(scene.pit_seed),
            ..GradeConfig::default()
        };
        let g = grade(&readings, &choice, &config, &mut |_| {}).unwrap();
        for (ours, theirs) in [
            (GradeRow::Given, ClinicRow::HandTuned),
            (GradeRow::Em, ClinicRow::Em),
            (GradeRow::TemperatureNll, ClinicRow::TemperatureNll),
            (GradeRow::TemperatureEce, ClinicRow::TemperatureEce),
        ] {
            assert!(
                g.row(ours).report == clinic.row(theirs).eval.report,
                "{name}: row {} differs from the clinic's",
                ours.id()
            );
        }
    }
}
