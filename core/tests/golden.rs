//! Golden values: the PRNG stream and one `CalibrationReport`, pinned bit for bit.
//!
//! The same test runs natively and on wasm32 (`wasm-pack test --node core`); passing on
//! both is the determinism contract in miniature. The PRNG words were computed by an
//! independent implementation of splitmix64 + xoshiro256++ (Vigna's reference
//! algorithms, in Python); the report's bits were recorded from a native run and must
//! never change silently: a change here means every published number may have moved.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use inloop_core::{calibrate, BeamModel, BeamParams, Rng};

#[test]
fn prng_stream_is_pinned() {
    let mut rng = Rng::seed_from_u64(25);
    let words: Vec<u64> = (0..4).map(|_| rng.next_u64()).collect();
    assert_eq!(
        words,
        [
            0x3df4_b8ef_79d3_a438,
            0xf40f_e467_8fd9_9a9f,
            0xfa36_c7ac_1575_6792,
            0x98e3_306a_21ce_59fe
        ]
    );
    // Derived draws go through vmath's log and libm's sqrt and cos; their bits are part of
    // the contract too.
    let mut rng = Rng::seed_from_u64(25);
    let draws = [
        rng.next_f64(),
        rng.normal(),
        rng.exponential(2.0),
        rng.uniform(-1.0, 1.0),
    ];
    let bits: Vec<u64> = draws.iter().map(|d| d.to_bits()).collect();
    assert_eq!(bits, GOLDEN_DRAWS);
}

#[test]
fn calibration_report_is_pinned() {
    let truth = BeamModel::new(
        BeamParams {
            z_hit: 0.82,
            z_short: 0.08,
            z_max: 0.04,
            z_rand: 0.06,
            sigma_hit: 0.11,
            lambda_short: 1.0,
        },
        8.0,
    )
    .expect("valid");
    let graded = BeamModel::new(
        BeamParams {
            z_hit: 0.92,
            z_short: 0.0,
            z_max: 0.03,
            z_rand: 0.05,
            sigma_hit: 0.05,
            lambda_short: 1.0,
        },
        8.0,
    )
    .expect("valid");
    let mut rng = Rng::seed_from_u64(2025);
    let eval: Vec<(f64, f64)> = (0..1200)
        .map(|_| {
            let z_star = rng.uniform(0.3, 8.0);
            (z_star, truth.sample(z_star, &mut rng))
        })
        .collect();
    let report = calibrate(&graded, &eval, &mut Rng::seed_from_u64(7)).expect("valid data");
    let bits = [
        report.ece,
        report.max_calibration_error,
        report.mean_nll,
        report.pit_chi2,
    ]
    .map(f64::to_bits);
    assert_eq!(bits, GOLDEN_REPORT, "report {report:?}");
    assert_eq!(report.pit_histogram, GOLDEN_HISTOGRAM);
}

const GOLDEN_DRAWS: [u64; 4] = [
    0x3fcefa5c77bce9d0,
    0x40039bf0e59c5c54,
    0x3fdd19729b9cf913,
    0xbfe59f105cdec2b8,
];
/// ece = 0.11322222222222221, max gap = 0.23166666666666666, mean NLL = 0.8275338730284243,
/// chi2 = 1328.725 (the hand-tuned model grading the true sensor's readings; the NLL's
/// last bit moved once, on purpose, when the engine's exp and log became vmath's).
const GOLDEN_REPORT: [u64; 4] = [
    0x3fbcfc21ad9ff8b7,
    0x3fcda740da740da7,
    0x3fea7b28511fa856,
    0x4094c2e666666666,
];
const GOLDEN_HISTOGRAM: [usize; 15] = [
    348, 90, 56, 42, 33, 30, 34, 33, 29, 30, 45, 41, 65, 132, 192,
];
