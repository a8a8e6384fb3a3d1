//! The nav2 grade end to end on the simulated robot's files: the model type is kept,
//! the written file reads back as the written model bit for bit and grades identically.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use alloc::string::String;

use super::files::nav2_grade_files;
use super::reading::{Nav2Readings, Nav2ScanReader};
use super::score::Nav2Model;
use crate::grade::model::ModelChoice;
use crate::grade::run::{GradeConfig, GradeRow};
use crate::grade::simulated::{
    apartment_map, clinic_scan_csv, clinics, hand_tuned_amcl_yaml, AMCL_YAML, MAP_PGM, MAP_YAML,
};
use inloop_files::amcl::LaserModel;

fn nav2_readings(choice: &ModelChoice) -> Nav2Readings {
    let (yaml, pgm) = apartment_map();
    let csv = clinic_scan_csv(&clinics()[0].1).unwrap();
    let params = super::files::params_of(choice);
    let nav2 = super::cells::Nav2Map::load(&yaml, MAP_YAML, &pgm, MAP_PGM).unwrap();
    let mut reader = Nav2ScanReader::new("scans.csv", nav2, &params);
    for piece in csv.as_bytes().chunks(65_536) {
        reader.push(piece).unwrap();
    }
    reader.finish().unwrap()
}

fn likelihood_field_file() -> String {
    hand_tuned_amcl_yaml().replace(
        "laser_model_type: \"beam\"",
        "laser_model_type: \"likelihood_field\"",
    )
}

#[test]
fn a_likelihood_field_file_is_fitted_and_written_as_a_likelihood_field() {
    let text = likelihood_field_file();
    let choice = ModelChoice::from_file(&text, AMCL_YAML).unwrap();
    let data = nav2_readings(&choice);
    assert_eq!(data.model_type, LaserModel::LikelihoodField);
    let config = GradeConfig::default();
    let (g, files) = nav2_grade_files(&data, &choice, &config, None).unwrap();
    for r in &g.rows {
        assert!(matches!(r.model, Nav2Model::Field(_)), "row {}", r.row.id());
    }
    // Maximum likelihood on the fit readings: no worse there than the model as given.
    let fit = super::fit::mean_nll(&g.row(GradeRow::Em).model, &data, &g.idx[0]);
    let given = super::fit::mean_nll(&g.row(GradeRow::Given).model, &data, &g.idx[0]);
    assert!(fit <= given, "{fit} > {given}");
    // The written file says the written model, bit for bit, and keeps its type.
    let back = ModelChoice::from_file(&files.amcl_yaml, AMCL_YAML).unwrap();
    let ModelChoice::Amcl { parsed, .. } = &back else {
        panic!("not an AMCL file")
    };
    assert_eq!(parsed.params.laser_model_type, LaserModel::LikelihoodField);
    assert_eq!(Nav2Model::from_params(&parsed.params), *g.written_model());
    assert_eq!(parsed.params.max_beams, 60);
    // Graded again, its given row is the first grade's written row.
    let data2 = nav2_readings(&back);
    let (g2, _) = nav2_grade_files(&data2, &back, &config, None).unwrap();
    assert_eq!(g2.row(GradeRow::Given).report, g.row(g.written).report);
    // readings.csv has a row per reading plus its two header lines.
    assert_eq!(files.readings_csv.lines().count(), data.readings.len() + 2);
}

#[test]
fn a_beam_file_is_fitted_as_a_beam_model_from_small_positive_weights() {
    let text = hand_tuned_amcl_yaml();
    let choice = ModelChoice::from_file(&text, AMCL_YAML).unwrap();
    let data = nav2_readings(&choice);
    let config = GradeConfig::default();
    let (g, files) = nav2_grade_files(&data, &choice, &config, None).unwrap();
    let Nav2Model::Beam(b) = g.row(GradeRow::Em).model else {
        panic!("the fit changed the model type")
    };
    // The file's z_short is 0: the fit starts it above 0 and says so.
    assert_eq!(g.raised, ["z_short"]);
    assert!(b.params.z_short > 0.0);
    let back = ModelChoice::from_file(&files.amcl_yaml, AMCL_YAML).unwrap();
    let data2 = nav2_readings(&back);
    let (g2, _) = nav2_grade_files(&data2, &back, &config, None).unwrap();
    assert_eq!(g2.row(GradeRow::Given).report, g.row(g.written).report);
}
