//! Timings of the clinic (`cargo bench -p inloop-lab`): re-scoring one sensor model on the
//! cached scene (a slider move of the Calibration Clinic, within a millisecond) and the
//! whole clinic run (within a second).

use std::hint::black_box;
use std::time::Duration;

use inloop_core::BeamModel;
use inloop_lab::{run_clinic, ClinicConfig, ClinicScene, RowModel};

#[path = "../../core/benches/timing.rs"]
mod timing;
use timing::measure;

fn main() {
    let mut timings = Vec::new();
    let us = |n: u64| Some(Duration::from_micros(n));
    let sensor = BeamModel::new(0.82, 0.08, 0.04, 0.06, 0.11, 1.0, 8.0).expect("valid sensor");

    // Re-scoring one sensor model on the clinic's cached scene (a slider move): calibrate
    // on the 1200 held-out beams, then 12 clouds x 150 particles x 16 beams of
    // beam_log_density, ESS and weighted means. The true sensor is the costly case (its
    // short component needs exponentials the hand-tuned family, z_short = 0, skips); the
    // hand-tuned model at the slider's 11 cm is timed on its own.
    let config = ClinicConfig::book();
    let scene = ClinicScene::build(&config).expect("the book's scene builds");
    let true_sensor = sensor;
    timings.push(measure(
        "ClinicScene::evaluate, true sensor",
        us(1000),
        31,
        20,
        || {
            black_box(
                black_box(&scene)
                    .evaluate(black_box(&true_sensor), true_sensor.sigma_hit())
                    .expect("valid"),
            );
        },
    ));
    let slider = scene.hand_tuned(0.11).expect("valid width");
    timings.push(measure(
        "  evaluate, hand-tuned at 11 cm",
        None,
        31,
        20,
        || {
            black_box(
                black_box(&scene)
                    .evaluate(black_box(&slider), slider.sigma_hit())
                    .expect("valid"),
            );
        },
    ));

    // The widget's path: the same slider model wrapped in the clinic's RowModel, which
    // reaches the beam model's many-beam methods only if it forwards them.
    let wrapped = RowModel::Beam(slider);
    timings.push(measure(
        "  evaluate, RowModel::Beam(hand-tuned)",
        None,
        31,
        20,
        || {
            black_box(
                black_box(&scene)
                    .evaluate(black_box(&wrapped), slider.sigma_hit())
                    .expect("valid"),
            );
        },
    ));

    // The whole clinic: build the scene (sampling, every ray cast), EM, three temperature
    // fits, six rows, the sweep points and the likelihood field's grade.
    timings.push(measure(
        "run_clinic(book), whole table",
        Some(Duration::from_secs(1)),
        7,
        1,
        || {
            black_box(run_clinic(black_box(&config)).expect("the book's clinic runs"));
        },
    ));

    timing::print_table(&timings);
}
