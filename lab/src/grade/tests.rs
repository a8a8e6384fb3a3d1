//! The grade against the clinic: the simulated robot's files, graded, give the clinic's
//! own numbers for the same readings bit for bit; the calibrated AMCL file written back
//! reads in as the written model and grades identically; and every kind of malformed file
//! is refused with its file, line and field.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use alloc::string::{String, ToString};
use alloc::vec::Vec;

use super::simulated::{
    apartment_map, clinic_pairs_csv, clinic_scan_csv, hand_tuned_amcl_yaml, AMCL_YAML, MAP_PGM,
    MAP_YAML,
};
use super::*;
use crate::book::BOOK_HAND_TUNED;
use crate::clinic::{run_clinic_on, ClinicConfig, ClinicRow, ClinicScene};
use inloop_core::BeamParams;

fn map() -> GradeMap {
    let (yaml, pgm) = apartment_map();
    GradeMap::load(&yaml, MAP_YAML, &pgm, MAP_PGM).unwrap()
}

/// Reads a scan log in chunks of `chunk` bytes.
fn read_scans(
    text: &str,
    map: &GradeMap,
    window: RangeWindow,
    chunk: usize,
) -> GradeResult<Readings> {
    let mut reader = ScanReader::new("scans.csv", map, window);
    for piece in text.as_bytes().chunks(chunk) {
        reader.push(piece)?;
    }
    reader.finish()
}

fn read_pairs(text: &str, window: RangeWindow) -> GradeResult<Readings> {
    let mut reader = PairReader::new("pairs.csv", None, window);
    reader.push(text.as_bytes())?;
    reader.finish()
}

fn amcl() -> ModelChoice {
    ModelChoice::from_file(&hand_tuned_amcl_yaml(), AMCL_YAML).unwrap()
}

fn quiet() -> impl FnMut(GradeStep) {
    |_| {}
}

/// The clinic's rows and the grade's, side by side. Both run [`crate::pipeline`]'s
/// `fit_and_grade`, so this states that the grade hands it the clinic's inputs: the same
/// model (read from an AMCL file), the same readings in the same order (read from a log
/// and split by its column) and the same PIT seed, hence the same bits.
fn assert_reproduces_the_clinic(config: &ClinicConfig, readings: &Readings) {
    let scene = ClinicScene::build(config).unwrap();
    let clinic = run_clinic_on(&scene).unwrap();
    let grade_config = GradeConfig {
        pit_seed: Some(scene.pit_seed),
        ..GradeConfig::default()
    };
    let choice = amcl();
    let g = grade(readings, &choice, &grade_config, &mut quiet()).unwrap();
    // Same readings, same split.
    assert_eq!(g.split.source, SplitSource::File);
    assert!(
        g.split.fit == scene.train,
        "fit readings differ from the clinic's"
    );
    assert!(g.split.validation == scene.validation);
    assert!(g.split.held_out == scene.evaluation);
    // Same model.
    assert_eq!(
        g.row(GradeRow::Given).model,
        GradeModel::Beam(BOOK_HAND_TUNED)
    );
    // Same numbers.
    let pairs = [
        (GradeRow::Given, ClinicRow::HandTuned),
        (GradeRow::Em, ClinicRow::Em),
        (GradeRow::TemperatureNll, ClinicRow::TemperatureNll),
        (GradeRow::TemperatureEce, ClinicRow::TemperatureEce),
    ];
    for (ours, theirs) in pairs {
        let clinic_row = clinic.row(theirs);
        assert!(
            g.row(ours).report == clinic_row.eval.report,
            "row {}: {:?}\nvs the clinic's {:?}",
            ours.id(),
            g.row(ours).report,
            clinic_row.eval.report
        );
        assert_eq!(
            Some(&g.row(ours).model),
            clinic_row
                .model
                .as_beam()
                .map(|b| GradeModel::Beam(*b))
                .as_ref()
        );
    }
    assert!(g.em == clinic.em);
    assert_eq!(g.temperature_nll, clinic.temperature_nll);
    assert_eq!(g.temperature_ece, clinic.temperature_ece);
    // The hand-tuned model has no short component: the trap is reported.
    assert_eq!(g.em_trapped, ["z_short"]);
    assert_eq!(g.em.model.z_short(), 0.0);
}

#[test]
fn scan_logs_of_both_sensors_reproduce_the_clinic_bit_for_bit() {
    let map = map();
    for config in [ClinicConfig::book(), ClinicConfig::range_dependent()] {
        let text = clinic_scan_csv(&config).unwrap();
        let readings = read_scans(&text, &map, amcl().range_window(), 4096).unwrap();
        assert_eq!(readings.scans.len(), 750);
        assert_eq!(readings.tally.skipped(), 0);
        assert_eq!(readings.max_range, 8.0);
        assert_reproduces_the_clinic(&config, &readings);
    }
}

#[test]
fn a_pair_file_reproduces_the_clinic_bit_for_bit() {
    let config = ClinicConfig::range_dependent();
    let readings = read_pairs(&clinic_pairs_csv(&config).unwrap(), amcl().range_window()).unwrap();
    assert_eq!(readings.scans.len(), 750);
    assert_reproduces_the_clinic(&config, &readings);
}

/// How a log is cut into chunks changes nothing.
#[test]
fn chunking_changes_nothing() {
    let map = map();
    let text = clinic_scan_csv(&ClinicConfig::book()).unwrap();
    let whole = read_scans(&text, &map, RangeWindow::default(), text.len()).unwrap();
    for chunk in [1, 7, 4093] {
        let cut = read_scans(&text, &map, RangeWindow::default(), chunk).unwrap();
        assert!(cut == whole, "chunks of {chunk} bytes");
    }
}

/// The calibrated AMCL file keeps every other key and comment, reads back as exactly the
/// written model, and that model grades identically; the model file does the same.
#[test]
fn the_written_amcl_file_reads_back_and_grades_identically() {
    let map = map();
    let config = ClinicConfig::book();
    let text = clinic_scan_csv(&config).unwrap();
    let choice = amcl();
    let readings = read_scans(&text, &map, choice.range_window(), 65_536).unwrap();
    let grade_config = GradeConfig::default();
    let first = grade(&readings, &choice, &grade_config, &mut quiet()).unwrap();
    let files = GradeFiles::new(&readings, &choice, &first).unwrap();
    let original = hand_tuned_amcl_yaml();
    for kept in [
        "alpha1: 0.2",
        "max_particles: 2000",
        "# graded as it stands",
        "bt_navigator:",
        "global_frame: map",
    ] {
        assert!(
            files.amcl_yaml.contains(kept),
            "lost {kept:?}:\n{}",
            files.amcl_yaml
        );
    }
    assert_eq!(files.amcl_yaml.lines().count(), original.lines().count());
    let written = *first.written_model();
    for (name, again) in [
        (
            "amcl_calibrated.yaml",
            ModelChoice::from_file(&files.amcl_yaml, "amcl_calibrated.yaml"),
        ),
        (
            "model.json",
            ModelChoice::from_file(&files.model_json, "model.json"),
        ),
    ] {
        let again = again.unwrap();
        let regrade = grade(&readings, &again, &grade_config, &mut quiet()).unwrap();
        let given = regrade.row(GradeRow::Given);
        assert_eq!(given.model, written, "{name} reads back as another model");
        assert!(
            given.report == first.row(first.written).report,
            "{name} grades differently"
        );
        assert_eq!(
            given.validation_nll,
            first.row(first.written).validation_nll
        );
    }
    // The written row is the fitted one with the lowest validation NLL.
    let best = first.rows[1..]
        .iter()
        .min_by(|a, b| a.validation_nll.total_cmp(&b.validation_nll))
        .unwrap();
    assert_eq!(first.written, best.row);
    // Same inputs, same bytes.
    let again = GradeFiles::new(
        &readings,
        &choice,
        &grade(&readings, &choice, &grade_config, &mut quiet()).unwrap(),
    )
    .unwrap();
    assert_eq!(again, files);
}

/// The slider's family at 5 cm, the same six numbers typed in, and the AMCL file that
/// holds them are one model, bit for bit.
#[test]
fn every_way_of_naming_the_hand_tuned_model_is_one_model() {
    let m = BOOK_HAND_TUNED;
    let typed = ModelChoice::Beam(BeamParams {
        z_hit: m.z_hit(),
        z_short: m.z_short(),
        z_max: m.z_max(),
        z_rand: m.z_rand(),
        sigma_hit: m.sigma_hit(),
        lambda_short: m.lambda_short(),
    });
    for choice in [ModelChoice::HandTuned { sigma_hit: 0.05 }, typed, amcl()] {
        let resolved = choice.resolve(8.0).unwrap();
        assert_eq!(resolved.model, GradeModel::Beam(m), "{}", choice.describe());
        assert!(resolved.warnings.is_empty());
    }
    // Unnormalized weights are divided by their sum, with a note.
    let loud = ModelChoice::Beam(BeamParams {
        z_hit: 1.84,
        z_short: 0.0,
        z_max: 0.06,
        z_rand: 0.1,
        sigma_hit: 0.05,
        lambda_short: 1.0,
    });
    let r = loud.resolve(8.0).unwrap();
    assert!(
        r.warnings[0].message.contains("sum to 2"),
        "{:?}",
        r.warnings
    );
    let GradeModel::Beam(b) = r.model else {
        panic!("a beam model")
    };
    assert!((b.z_hit() - 0.92).abs() < 1e-15);
}

/// A likelihood field from an AMCL file is graded as its per-beam face; EM starts from its
/// hit and floor, so z_short and z_max are trapped at zero; the calibrated file keeps the
/// likelihood field when a temperature wins and switches to beam when EM does.
#[test]
fn a_likelihood_field_config_is_graded_as_it_stands() {
    let map = map();
    let text = clinic_scan_csv(&ClinicConfig::book()).unwrap();
    let yaml = "amcl:\n  ros__parameters:\n    laser_model_type: likelihood_field\n    z_hit: 0.9\n    z_rand: 0.1\n    sigma_hit: 0.2\n    laser_max_range: 8.0\n";
    let choice = ModelChoice::from_file(yaml, "lf.yaml").unwrap();
    let readings = read_scans(&text, &map, choice.range_window(), 65_536).unwrap();
    for write in [GradeRow::TemperatureNll, GradeRow::Em] {
        let config = GradeConfig {
            write: Some(write),
            ..GradeConfig::default()
        };
        let g = grade(&readings, &choice, &config, &mut quiet()).unwrap();
        let lf = crate::world::LikelihoodField::new(0.9, 0.1, 0.2, 8.0).unwrap();
        assert_eq!(
            g.row(GradeRow::Given).model,
            GradeModel::LikelihoodField(lf)
        );
        // The keys the file leaves out are named with the defaults they took.
        let note = g.given.warnings[0].to_string();
        assert!(
            note.starts_with(
                "lf.yaml: warning: not in the file, so nav2's defaults: z_short = 0.05, z_max = 0.05, \
                 lambda_short = 0.1, laser_min_range = -1, max_beams = 60"
            ),
            "{note}"
        );
        assert_eq!(g.em_trapped, ["z_short", "z_max"]);
        assert_eq!((g.em.model.z_short(), g.em.model.z_max()), (0.0, 0.0));
        let files = GradeFiles::new(&readings, &choice, &g).unwrap();
        let back = ModelChoice::from_file(&files.amcl_yaml, "back.yaml").unwrap();
        let again = grade(&readings, &back, &config, &mut quiet()).unwrap();
        assert_eq!(again.row(GradeRow::Given).model, *g.written_model());
        let kind = if write == GradeRow::Em {
            "beam"
        } else {
            "likelihood_field"
        };
        assert!(
            files
                .amcl_yaml
                .contains(&alloc::format!("laser_model_type: {kind}")),
            "{}",
            files.amcl_yaml
        );
    }
}

/// Every kind of malformed input the issue lists, refused with file, line and field.
#[test]
fn malformed_files_name_file_line_and_field() {
    let map = map();
    let good = clinic_scan_csv(&ClinicConfig::book()).unwrap();
    let lines: Vec<&str> = good.lines().collect();
    let header = lines[1];
    let row = lines[2];
    let log = |rows: &[String]| -> String {
        let mut s = String::from(header);
        s.push('\n');
        for r in rows {
            s.push_str(r);
            s.push('\n');
        }
        s
    };
    let cells: Vec<&str> = row.split(',').collect();
    let with_cell = |i: usize, v: &str| -> String {
        let mut c: Vec<String> = cells.iter().map(|s| s.to_string()).collect();
        c[i] = v.to_string();
        c.join(",")
    };
    let err = |text: &str| {
        read_scans(text, &map, RangeWindow::default(), 4096)
            .unwrap_err()
            .to_string()
    };
    // A missing column.
    let e = err(&log(&[row.to_string()]).replacen("theta,", "", 1));
    assert!(e.starts_with("scans.csv line 1, column 'theta'"), "{e}");
    // A non-numeric cell.
    let e = err(&log(&[with_cell(1, "north")]));
    assert!(
        e.starts_with("scans.csv line 2, column 'y': \"north\" is not a number"),
        "{e}"
    );
    // A pose outside the map.
    let e = err(&log(&[with_cell(0, "12.5")]));
    assert!(
        e.starts_with("scans.csv line 2, column 'x': the pose (12.5,"),
        "{e}"
    );
    assert!(e.contains("outside the map apartment.yaml"), "{e}");
    // A ray count that disagrees with the angles.
    let short: String = row.rsplit_once(',').unwrap().0.to_string();
    let e = err(&log(&[short]));
    assert!(e.starts_with("scans.csv line 2, column 'r7'"), "{e}");
    let trailing = log(&[row.to_string()]).replacen(",r0,r1,r2,r3,r4,r5,r6,r7", ",ranges", 1);
    let one_more = alloc::format!("{trailing}{row},1.5\n");
    let e = err(&one_more);
    assert!(
        e.starts_with("scans.csv line 3, column 'angle_max': angle_max"),
        "{e}"
    );
    assert!(
        e.contains("implies 8 rays") && e.contains("the row has 9 ranges"),
        "{e}"
    );
    // A YAML key of the wrong type, in the map and in the AMCL file.
    let (yaml, pgm) = apartment_map();
    let bad = yaml.replace("resolution: 0.05", "resolution: fine");
    let e = GradeMap::load(&bad, "apartment.yaml", &pgm, "apartment.pgm")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("apartment.yaml line 3: 'resolution' must be"),
        "{e}"
    );
    let e = ModelChoice::from_file(
        &hand_tuned_amcl_yaml().replace("sigma_hit: 0.05", "sigma_hit: [0.05]"),
        "amcl.yaml",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("amcl.yaml line 11: expected a number for 'sigma_hit'"),
        "{e}"
    );
    // A PGM whose size disagrees with its header.
    let mut cut = pgm.clone();
    cut.truncate(pgm.len() - 10);
    let e = GradeMap::load(&yaml, "apartment.yaml", &cut, "apartment.pgm")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("apartment.pgm line 2: PGM pixel data disagrees with the header's size"),
        "{e}"
    );
    assert!(e.contains("10 missing"), "{e}");
    // The image the YAML names must be the one given.
    let e = GradeMap::load(&yaml, "apartment.yaml", &pgm, "other.pgm")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("apartment.yaml line 1: 'image' names apartment.pgm"),
        "{e}"
    );
}

/// Readings follow the LaserScan conventions: +inf is a max-range reading; -inf, nan and
/// out-of-range values are set aside and counted; a pose in a wall sets its scan aside.
#[test]
fn readings_set_aside_are_counted_not_dropped() {
    let map = map();
    let text = "x,y,theta,angle_min,angle_increment,range_min,range_max,r0,r1,r2,r3,r4,r5\n\
                5,3,0,0,1,0.1,8,inf,-inf,nan,0.05,9,2.5\n\
                1.7,0.65,0,0,1,0.1,8,1,1,1,1,1,1\n";
    let r = read_scans(text, &map, RangeWindow::default(), 16).unwrap();
    let t = r.tally;
    assert_eq!((t.ranges, t.no_returns), (1, 1));
    assert_eq!(
        (t.too_close, t.not_a_number, t.below_min, t.above_max),
        (1, 1, 1, 1)
    );
    assert_eq!((t.scans_in_obstacle, t.in_obstacle), (1, 6));
    assert_eq!(r.pairs.len(), 2);
    assert_eq!(r.pairs[0].1, 8.0, "+inf is graded as a max-range reading");
    let warnings: Vec<String> = r.warnings.iter().map(|w| w.to_string()).collect();
    assert!(
        warnings.contains(&String::from(
            "scans.csv: warning: 1 reading set aside: nan (erroneous)"
        )),
        "{warnings:?}"
    );
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("1 scan (6 readings) set aside")),
        "{warnings:?}"
    );
    // A cap from an AMCL file moves the maximum range.
    let capped = read_scans(
        text,
        &map,
        RangeWindow {
            max_cap: Some(4.0),
            min_floor: Some(0.2),
        },
        16,
    )
    .unwrap();
    assert_eq!(capped.max_range, 4.0);
    assert_eq!(capped.pairs[0].1, 4.0);
    // One sensor, one maximum range.
    let two = "x,y,theta,angle_min,angle_increment,range_min,range_max,r0\n5,3,0,0,1,0,8,1\n5,3,0,0,1,0,10,1\n";
    let e = read_scans(two, &map, RangeWindow::default(), 16)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("scans.csv line 3, column 'range_max'"), "{e}");
}

/// A model file (JSON) reads back the model it was written from, laid out any way JSON
/// allows; each fault names its key and the line it stands on, a value core refuses at
/// the key core names; a text that is not a JSON object is read as an AMCL file.
#[test]
fn model_file_faults_name_their_key_and_line() {
    let lines = [
        "{",
        "  \"format\": \"inloop-beam-model-v1\",",
        "  \"laser_model_type\": \"beam\",",
        "  \"z_hit\": 0.7, \"z_short\": 0.1, \"z_max\": 0.1, \"z_rand\": 0.1,",
        "  \"sigma_hit\": 0.05,",
        "  \"lambda_short\": 1.0,",
        "  \"note\": {\"written by\": [\"a person\", 1]},",
        "  \"max_range\": 8.0",
        "}",
    ];
    let text = lines.join("\n");
    let read = |t: &str| ModelChoice::from_file(t, "m.json");
    let Ok(ModelChoice::ModelFile { model, .. }) = read(&text) else {
        panic!("not read as a model file");
    };
    let p = BeamParams {
        z_hit: 0.7,
        z_short: 0.1,
        z_max: 0.1,
        z_rand: 0.1,
        sigma_hit: 0.05,
        lambda_short: 1.0,
    };
    assert_eq!(
        model,
        GradeModel::Beam(inloop_core::BeamModel::from_normalized(p, 8.0).unwrap())
    );
    // The model the grade writes reads back bit for bit.
    let written = super::write::model_json(&model);
    assert!(matches!(read(&written), Ok(ModelChoice::ModelFile { model: m, .. }) if m == model));

    let err = |t: String| read(&t).unwrap_err().to_string();
    let cases = [
        (
            text.replace("0.05", "-0.05"),
            "m.json line 5: sigma_hit = -0.05",
        ),
        (
            text.replace("\"z_short\": 0.1", "\"z_short\": -1"),
            "m.json line 4: z_short",
        ),
        (
            text.replace("0.7", "0.0").replace("0.1", "0.0"),
            "m.json line 4: beam model weights",
        ),
        (
            text.replace("8.0", "1e999"),
            "m.json line 8: 'max_range' must be a finite number",
        ),
        (
            text.replace("1.0,", "\"1.0\","),
            "m.json line 6: expected a number for 'lambda_short'",
        ),
        (
            text.replace("  \"sigma_hit\": 0.05,\n", ""),
            "m.json: 'sigma_hit' is missing",
        ),
        (
            text.replace("-v1", "-v2"),
            "m.json line 2: 'format' is \"inloop-beam-model-v2\"",
        ),
        (
            text.replace("\"beam\"", "\"gaussian\""),
            "m.json line 3: 'laser_model_type' is \"gaussian\"",
        ),
        (
            text.replace("\"max_range\": 8.0", "\"max_range\": 8.0, \"z_hit\": 1"),
            "m.json line 8: 'z_hit' is given twice",
        ),
    ];
    for (bad, want) in cases {
        let e = err(bad);
        assert!(e.starts_with(want), "{want}: {e}");
    }
    // Not JSON (a YAML flow mapping), or JSON without a format key: an AMCL file.
    assert!(matches!(
        read("{amcl: {ros__parameters: {laser_model_type: beam}}}"),
        Ok(ModelChoice::Amcl { .. })
    ));
    assert!(matches!(
        read("{\"amcl\": {\"ros__parameters\": {\"laser_model_type\": \"beam\"}}}"),
        Ok(ModelChoice::Amcl { .. })
    ));
}
