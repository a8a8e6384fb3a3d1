//! Same seed, same bytes: the clinic's JSON is a pure function of its configuration.
//! (The native-versus-wasm half of this check is `./build.sh test`, which diffs the
//! example's JSON against the same function run as wasm under Node.)

use inloop_lab::{run_clinic, ClinicConfig, BOOK_SEED};

#[test]
fn same_seed_gives_identical_json() {
    let config = ClinicConfig::book();
    let first = run_clinic(&config)
        .expect("the book configuration runs")
        .to_json();
    let second = run_clinic(&config)
        .expect("the book configuration runs")
        .to_json();
    assert_eq!(first, second);
    assert!(first.starts_with("{\"schema\":\"inloop-clinic-run-v2\""));
}

#[test]
fn another_seed_gives_other_numbers() {
    let book = run_clinic(&ClinicConfig::book()).expect("runs").to_json();
    let other = run_clinic(&ClinicConfig::book().with_seed(BOOK_SEED + 1))
        .expect("runs")
        .to_json();
    assert_ne!(book, other);
}

#[test]
fn a_bad_configuration_is_an_error_not_a_panic() {
    let mut config = ClinicConfig::book();
    config.particles_per_cloud = 0;
    let message = run_clinic(&config)
        .expect_err("zero particles is rejected")
        .to_string();
    assert!(message.contains("particles_per_cloud"), "{message}");
    let mut config = ClinicConfig::book();
    config.cloud_sigma_xy = f64::NAN;
    assert!(run_clinic(&config).is_err());
}
