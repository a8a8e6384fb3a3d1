//! Learning on a robot's own readings (`--data`): the readings are split as the lab's
//! grade splits them, every model of the table is graded on the same held-out readings
//! with the grade's PIT seed, and the weights file written is one the Clinic loads back
//! as the very model learned.

use inloop_core::ScaleFamily;
use inloop_lab::grade::{GradeConfig, GradeRow};
use inloop_train::json::{model_from_json, to_json};
use inloop_train::user::{grade_held_out, learn_user, load_user_data, user_table, UserLog};

fn data(name: &str) -> String {
    format!("{}/../tests/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn learning_on_a_scan_log_sits_beside_the_grade() {
    std::env::set_var("RAYON_NUM_THREADS", "1");
    let log = UserLog::Scans {
        scans: data("scans_lidar.csv"),
        map: data("apartment.yaml"),
    };
    let user = load_user_data(
        &log,
        Some(&data("amcl_hand_tuned.yaml")),
        GradeConfig::default(),
    )
    .unwrap();
    assert_eq!(user.split.scans, [500, 100, 150]);
    // A short descent: the property checked is the plumbing, not the fit's quality.
    let learned = learn_user(&user, Some(40), 0).unwrap();
    assert!(
        learned.grade.split == user.split,
        "the grade split the readings otherwise"
    );
    let table = user_table(&learned);
    assert_eq!(table.len(), 6);
    for (row, (label, report)) in GradeRow::ALL.iter().zip(&table) {
        assert_eq!(label, row.label());
        assert!(report == &learned.grade.row(*row).report);
    }
    // Every row is graded with the grade's PIT draws on the held-out readings.
    assert!(grade_held_out(&learned.fit.model, &user).unwrap() == learned.fit.test_before);
    // The weights file reads back (checksum and all) as the learned model with its temperature.
    let (file, model) = model_from_json(&to_json(&learned.weights), "weights.json").unwrap();
    assert_eq!(file, learned.weights);
    assert_eq!(
        model,
        learned.fit.model.scaled(learned.fit.temperature.scale)
    );
    assert!(grade_held_out(&model, &user).unwrap() == learned.fit.test_after);
}

#[test]
fn a_bad_log_is_named() {
    let log = UserLog::Pairs {
        pairs: data("scans_lidar.csv"),
        max_range: Some(8.0),
    };
    let e = load_user_data(&log, None, GradeConfig::default())
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("scans_lidar.csv line 2, column 'z_star'"), "{e}");
}
