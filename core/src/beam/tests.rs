//! Tests of the beam model: a proper density with the right CDF and atom, an exact
//! sampler, and fast paths equal to the textbook version bit for bit.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use super::*;
use crate::calib::{calibrate, N_BINS};
use crate::model::{BeamScore, ObservationModel, DENSITY_FLOOR};
use alloc::vec::Vec;

/// The chapter's true sensor shape (sigma_hit 0.11 m, z_short 0.08), with a real atom.
fn true_sensor() -> BeamModel {
    BeamModel::new(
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
    .unwrap()
}

/// Expected ranges spread over [0.3, max_range], one in ten exactly at max_range and a
/// few beyond it (a ray that hits nothing).
fn z_star_values(n: usize, rng: &mut Rng) -> Vec<f64> {
    (0..n)
        .map(|k| match k % 20 {
            0 | 10 => 8.0,
            5 => 9.5,
            _ => rng.uniform(0.3, 8.0),
        })
        .collect()
}

/// Composite Simpson on [a, b] with n (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut sum = f(a) + f(b);
    for k in 1..n {
        let w = if k % 2 == 1 { 4.0 } else { 2.0 };
        sum += w * f(a + k as f64 * h);
    }
    sum * h / 3.0
}

#[test]
fn pit_of_own_samples_is_uniform() {
    // F(Z) of Z drawn from F is uniform (randomized over the atom): the chi-square of
    // the 15-bin histogram has 14 degrees of freedom, 99.9% point 36.12.
    let model = true_sensor();
    let mut rng = Rng::seed_from_u64(2501);
    let z_star = z_star_values(20_000, &mut rng);
    let eval: Vec<(f64, f64)> = z_star
        .iter()
        .map(|&zs| (zs, model.sample(zs, &mut rng)))
        .collect();
    let report = calibrate(&model, &eval, &mut rng).unwrap();
    assert!(report.pit_chi2 < 36.12, "chi2 = {}", report.pit_chi2);
    // The atom is really exercised: about z_max of the readings are exactly max_range.
    let at_max = eval.iter().filter(|p| p.1 == 8.0).count() as f64;
    let n = eval.len() as f64;
    let sd = (n * 0.04 * 0.96).sqrt();
    assert!(
        (at_max - 0.04 * n).abs() < 4.0 * sd,
        "{at_max} max readings"
    );
    assert!(eval.iter().all(|p| p.1 >= 0.0 && p.1 <= 8.0));
}

#[test]
fn overconfident_model_gives_a_u_shaped_pit() {
    // Readings from the true sensor graded by sigma_hit * 0.4. The hit part of the PIT is
    // Phi(Phi^{-1}(U) / 0.4): the middle fifth of the hit jump catches 2 (Phi(0.1) - 0.5)
    // = 8% of hit readings instead of 20%, its outer fifths 37% each. The hit jump spans
    // F from about z_short + z_rand z*/m (> 0.08) to that plus z_hit, so the pile-ups land
    // in the outer three bins on each side and the hole in the middle.
    let truth = true_sensor();
    let narrow = truth.with_sigma_scale(0.4);
    let mut rng = Rng::seed_from_u64(2502);
    let z_star = z_star_values(20_000, &mut rng);
    let eval: Vec<(f64, f64)> = z_star
        .iter()
        .map(|&zs| (zs, truth.sample(zs, &mut rng)))
        .collect();
    let report = calibrate(&narrow, &eval, &mut rng).unwrap();
    let h = report.pit_histogram;
    let expected = eval.len() as f64 / N_BINS as f64;
    let low = (h[0] + h[1] + h[2]) as f64;
    let high = (h[12] + h[13] + h[14]) as f64;
    let middle = (h[5] + h[6] + h[7] + h[8] + h[9]) as f64;
    assert!(low > 1.3 * 3.0 * expected, "{h:?}");
    assert!(high > 1.3 * 3.0 * expected, "{h:?}");
    assert!(middle < 0.7 * 5.0 * expected, "{h:?}");
    assert!(report.pit_chi2 > 1000.0);
}

#[test]
fn cdf_is_the_integral_of_density_plus_atom() {
    let model = true_sensor();
    let m = model.max_range;
    for &z_star in &[0.3, 1.7, 4.0, 7.95, 8.0, 12.0] {
        let zs = model.effective_z_star(z_star);
        // Each piece is integrated with its one-sided limits at the ends: p_short stops at
        // z_star, and the continuous part is defined on [0, m) only.
        let density = |z: f64| model.density(z.min(m - 1e-12), z_star);
        let right = |z: f64| {
            model.density(
                if z == zs {
                    zs + 1e-12
                } else {
                    z.min(m - 1e-12)
                },
                z_star,
            )
        };
        for k in 0..40 {
            let z = m * (k as f64 + 0.37) / 40.0;
            // Split at z_star, where p_short ends, so Simpson sees smooth pieces.
            let integral = if z <= zs {
                simpson(density, 0.0, z, 4000)
            } else {
                simpson(density, 0.0, zs, 4000) + simpson(right, zs, z, 4000)
            };
            let cdf = model.beam_cdf(z, z_star);
            assert!(
                (cdf - integral).abs() < 1e-6,
                "z*={z_star} z={z}: {cdf} vs {integral}"
            );
        }
        // The continuous part holds 1 - z_max; the atom carries the rest.
        let below_max = simpson(density, 0.0, zs, 4000) + simpson(right, zs, m, 4000);
        assert!((below_max - (1.0 - model.z_max())).abs() < 1e-6);
        assert!((model.beam_cdf(m * (1.0 - 1e-13), z_star) - (1.0 - model.z_max())).abs() < 1e-9);
        assert_eq!(model.beam_cdf(m, z_star), 1.0);
        assert_eq!(model.beam_atom(m, z_star), model.z_max());
        assert_eq!(model.beam_atom(m * 0.999, z_star), 0.0);
    }
}

#[test]
fn cdf_is_monotone_from_zero_to_one() {
    let model = true_sensor();
    for &z_star in &[0.3, 2.0, 8.0] {
        assert_eq!(model.beam_cdf(-1.0, z_star), 0.0);
        assert_eq!(model.beam_cdf(0.0, z_star), 0.0);
        let mut previous = 0.0;
        for k in 0..=9000 {
            let z = -0.5 + 9.0 * k as f64 / 9000.0;
            let f = model.beam_cdf(z, z_star);
            assert!(f >= previous, "not monotone at z={z}");
            previous = f;
        }
        assert_eq!(previous, 1.0);
    }
}

#[test]
fn max_reading_scores_the_atom_only() {
    // Measure convention: the log density of a reading at max_range is log(z_max).
    let model = true_sensor();
    let expected = crate::vmath::log(model.z_max());
    assert_eq!(model.beam_log_density(8.0, 3.0), expected);
    assert_eq!(model.beam_log_density(8.0, 8.0), expected);
    assert_eq!(model.beam_log_density(11.0, 3.0), expected);
    assert_eq!(model.density(8.0, 8.0), 0.0);
    // No atom: a max reading gets the floor, never -inf.
    let no_atom = BeamModel::new(
        BeamParams {
            z_hit: 0.9,
            z_short: 0.0,
            z_max: 0.0,
            z_rand: 0.1,
            sigma_hit: 0.1,
            lambda_short: 1.0,
        },
        8.0,
    )
    .unwrap();
    assert_eq!(
        no_atom.beam_log_density(8.0, 8.0),
        crate::vmath::log(DENSITY_FLOOR)
    );
    assert_eq!(
        no_atom.beam_log_density(-0.1, 3.0),
        crate::vmath::log(DENSITY_FLOOR)
    );
    // Hand value at the peak for z_star far from both ends: z_hit/(sigma sqrt(2 pi)) +
    // z_short lambda e^{-lambda z} / (1 - e^{-lambda z*}) + z_rand / m.
    let z = 3.0;
    let by_hand = 0.82 / (0.11 * (2.0 * core::f64::consts::PI).sqrt())
        + 0.08 * crate::vmath::exp(-3.0) / (1.0 - crate::vmath::exp(-3.0))
        + 0.06 / 8.0;
    assert!((model.density(z, 3.0) - by_hand).abs() < 1e-12 * by_hand);
    assert!((model.beam_log_density(z, 3.0) - crate::vmath::log(by_hand)).abs() < 1e-12);
}

#[test]
fn score_matches_the_separate_calls_bit_for_bit() {
    // With and without a short component (z_short = 0 skips its normalizer).
    let hand_tuned = BeamModel::new(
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
    .unwrap();
    let mut rng = Rng::seed_from_u64(2503);
    for model in [true_sensor(), hand_tuned] {
        for _ in 0..2000 {
            let z_star = rng.uniform(-1.0, 10.0);
            let z = rng.uniform(-0.5, 9.0);
            let s = model.beam_score(z, z_star);
            assert_eq!(s.cdf, model.beam_cdf(z, z_star));
            assert_eq!(s.atom, model.beam_atom(z, z_star));
            assert_eq!(s.log_density, model.beam_log_density(z, z_star));
            // EM weights the components itself and must see the same density.
            let c = model.components(z, z_star);
            let weighted =
                model.z_hit() * c.hit + model.z_short() * c.short + model.z_rand() * c.rand;
            assert_eq!(weighted, model.density(z, z_star));
            assert_eq!(c.hit, model.p_hit(z, z_star));
            assert_eq!(c.short, model.p_short(z, z_star));
        }
    }
    // The many-beam path calibrate uses: each score as beam_score gives it, for every
    // kind of reading (max range, beyond, negative, zero, the floor, in range), and
    // nothing written past the shorter slice.
    for model in scan_test_models() {
        let m = model.max_range;
        let eval: Vec<(f64, f64)> = (0..500)
            .map(|j| {
                let z_star = rng.uniform(-1.0, m + 2.0);
                let z = match j % 7 {
                    0 => m,
                    1 => m + 0.5,
                    2 => -0.25,
                    3 => 0.0,
                    4 => z_star + 30.0 * model.sigma_hit(),
                    _ => rng.uniform(0.0, m),
                };
                (z_star, z)
            })
            .collect();
        let blank = BeamScore {
            cdf: -1.0,
            atom: -1.0,
            log_density: -1.0,
        };
        let mut out = alloc::vec![blank; eval.len() + 3];
        model.beam_scores(&eval, &mut out);
        for (&(z_star, z), score) in eval.iter().zip(&out) {
            assert_eq!(*score, model.beam_score(z, z_star), "z={z} z*={z_star}");
        }
        assert!(out[eval.len()..].iter().all(|s| *s == blank));
    }
}

#[test]
fn zero_weight_components_are_never_sampled() {
    let model = BeamModel::new(
        BeamParams {
            z_hit: 0.9,
            z_short: 0.0,
            z_max: 0.0,
            z_rand: 0.1,
            sigma_hit: 0.05,
            lambda_short: 1.0,
        },
        8.0,
    )
    .unwrap();
    let mut rng = Rng::seed_from_u64(2504);
    for _ in 0..5000 {
        let z = model.sample(4.0, &mut rng);
        assert!(z < 8.0, "a max reading from a model with z_max = 0");
    }
    // Wide hit Gaussian: the uniform-proposal branch, still inside [0, max_range).
    let wide = BeamModel::new(
        BeamParams {
            z_hit: 1.0,
            z_short: 0.0,
            z_max: 0.0,
            z_rand: 0.0,
            sigma_hit: 50.0,
            lambda_short: 1.0,
        },
        8.0,
    )
    .unwrap();
    let draws: Vec<f64> = (0..4000).map(|_| wide.sample(8.0, &mut rng)).collect();
    assert!(draws.iter().all(|&z| (0.0..8.0).contains(&z)));
    let mean = draws.iter().sum::<f64>() / draws.len() as f64;
    // Density proportional to exp(-(z-8)^2 / 5000) on [0, 8): nearly uniform, tilted
    // slightly towards 8; mean 4 + O(8^2/5000 * 8) and well within 4 +- 0.3.
    assert!((mean - 4.0).abs() < 0.3, "{mean}");
}

#[test]
fn new_rejects_bad_parameters() {
    assert!(matches!(
        BeamModel::new(
            BeamParams {
                z_hit: -0.1,
                z_short: 0.0,
                z_max: 0.0,
                z_rand: 1.0,
                sigma_hit: 0.1,
                lambda_short: 1.0
            },
            8.0
        ),
        Err(Error::OutOfRange { what: "z_hit", .. })
    ));
    assert!(matches!(
        BeamModel::new(
            BeamParams {
                z_hit: 0.9,
                z_short: 0.0,
                z_max: 0.0,
                z_rand: 0.1,
                sigma_hit: 0.0,
                lambda_short: 1.0
            },
            8.0
        ),
        Err(Error::OutOfRange {
            what: "sigma_hit",
            ..
        })
    ));
    assert!(matches!(
        BeamModel::new(
            BeamParams {
                z_hit: 0.9,
                z_short: f64::NAN,
                z_max: 0.0,
                z_rand: 0.1,
                sigma_hit: 0.1,
                lambda_short: 1.0
            },
            8.0
        ),
        Err(Error::NonFinite { what: "z_short" })
    ));
    assert!(matches!(
        BeamModel::new(
            BeamParams {
                z_hit: 0.0,
                z_short: 0.0,
                z_max: 0.0,
                z_rand: 0.0,
                sigma_hit: 0.1,
                lambda_short: 1.0
            },
            8.0
        ),
        Err(Error::Invalid { .. })
    ));
    assert!(matches!(
        BeamModel::new(
            BeamParams {
                z_hit: 0.9,
                z_short: 0.0,
                z_max: 0.0,
                z_rand: 0.1,
                sigma_hit: 0.1,
                lambda_short: 0.0
            },
            8.0
        ),
        Err(Error::OutOfRange {
            what: "lambda_short",
            ..
        })
    ));
    assert!(matches!(
        BeamModel::new(
            BeamParams {
                z_hit: 0.9,
                z_short: 0.0,
                z_max: 0.0,
                z_rand: 0.1,
                sigma_hit: 0.1,
                lambda_short: 1.0
            },
            f64::INFINITY
        ),
        Err(Error::NonFinite { what: "max_range" })
    ));
    let m = BeamModel::new(
        BeamParams {
            z_hit: 2.0,
            z_short: 1.0,
            z_max: 0.5,
            z_rand: 0.5,
            sigma_hit: 0.1,
            lambda_short: 1.0,
        },
        8.0,
    )
    .unwrap();
    assert_eq!(
        (m.z_hit(), m.z_short(), m.z_max(), m.z_rand()),
        (0.5, 0.25, 0.125, 0.125)
    );
}

#[test]
fn extreme_inputs_stay_finite() {
    let model = true_sensor();
    for &z_star in &[f64::NAN, f64::INFINITY, -3.0, 0.0, 1e-300] {
        for &z in &[0.0, 1e-12, 0.5, 7.999_999, 8.0, 1e9] {
            assert!(model.beam_log_density(z, z_star).is_finite());
            let f = model.beam_cdf(z, z_star);
            assert!((0.0..=1.0).contains(&f));
        }
    }
    let sharp = model.with_sigma_scale(0.0);
    assert_eq!(sharp.sigma_hit(), BEAM_PARAM_MIN);
    assert!(sharp.beam_log_density(3.0, 3.0).is_finite());
    assert_eq!(model.with_sigma_scale(f64::NAN), model);
    assert_eq!(model.scaled(2.0).sigma_hit(), 0.22);
}

/// The facts the shortcuts rely on, from vmath's and libm's documented behaviour (vmath's
/// erf is exactly +-1 for `|x| >= 6`; its exp is exactly 0 below -745.13; libm's erfc
/// returns exactly 0 from 28 on), checked on a log-spaced sweep of arguments up to 1e300
/// and at the thresholds themselves.
#[test]
fn vmath_and_libm_saturate_where_the_shortcuts_say() {
    let mut x = ERF_SATURATES;
    while x < 1e300 {
        assert_eq!(crate::vmath::erf(x), 1.0, "erf({x})");
        assert_eq!(crate::vmath::erf(-x), -1.0, "erf(-{x})");
        assert_eq!(erf_sat(x), crate::vmath::erf(x));
        assert_eq!(erf_sat(-x), crate::vmath::erf(-x));
        x *= 1.0 + 1.0 / 64.0;
    }
    assert_eq!(crate::vmath::erf(f64::INFINITY), 1.0);
    let mut x = 746.0;
    while x < 1e300 {
        assert_eq!(crate::vmath::exp(-x), 0.0, "exp(-{x})");
        x *= 1.0 + 1.0 / 64.0;
    }
    let mut x = ERFC_UNDERFLOWS;
    while x < 1e300 {
        assert_eq!(libm::erfc(x), 0.0, "erfc({x})");
        assert_eq!(erfc_sat(x), libm::erfc(x));
        x *= 1.0 + 1.0 / 64.0;
    }
    // Just inside the thresholds the functions are not yet saturated, so the shortcuts
    // are not vacuous: erf(5.8) < 1, exp(-745) > 0 and erfc(27) > 0.
    assert!(crate::vmath::erf(5.8) < 1.0 && crate::vmath::exp(-745.0) > 0.0);
    assert!(libm::erfc(27.0) > 0.0);
}

/// Models that reach every branch of the scan path: the chapter's two (true and hand-tuned); one without a
/// floor (z_rand = 0, so without a short term the hit term always counts); one whose
/// hit Gaussian is wider than the range (its erfs never saturate); one with a steep
/// short exponential and a narrow hit.
fn scan_test_models() -> [BeamModel; 5] {
    [
        true_sensor(),
        BeamModel::new(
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
        .unwrap(),
        BeamModel::new(
            BeamParams {
                z_hit: 0.85,
                z_short: 0.1,
                z_max: 0.05,
                z_rand: 0.0,
                sigma_hit: 0.2,
                lambda_short: 0.7,
            },
            8.0,
        )
        .unwrap(),
        BeamModel::new(
            BeamParams {
                z_hit: 0.7,
                z_short: 0.1,
                z_max: 0.1,
                z_rand: 0.1,
                sigma_hit: 12.0,
                lambda_short: 1.0,
            },
            8.0,
        )
        .unwrap(),
        BeamModel::new(
            BeamParams {
                z_hit: 0.6,
                z_short: 0.3,
                z_max: 0.0,
                z_rand: 0.1,
                sigma_hit: 0.02,
                lambda_short: 6.0,
            },
            5.0,
        )
        .unwrap(),
    ]
}

#[test]
fn scan_path_is_the_one_beam_path_bit_for_bit() {
    // Every density of scan_log_likelihoods (shared short exponential, skipped
    // negligible hit terms, beam-major order) must equal floored_density's, so every
    // row equals scan_log_likelihood's bit for bit; and the one-log product must agree
    // with the sum of beam_log_density's logs to rounding.
    let mut rng = Rng::seed_from_u64(2505);
    let mut skipped = 0usize;
    for model in scan_test_models() {
        let m = model.max_range;
        let c = model.constants();
        for trial in 0..24 {
            let n_beams = 1 + trial % 16;
            let scan: Vec<f64> = (0..n_beams)
                .map(|k| match k % 11 {
                    0 => m,
                    1 => m + 1.0,
                    2 => -0.5,
                    3 => 0.0,
                    _ => rng.uniform(0.0, m),
                })
                .collect();
            let rows = 25;
            let z_star: Vec<f64> = (0..rows * n_beams)
                .map(|j| match rng.below(12) {
                    0 => rng.uniform(0.0, 0.3),
                    1 => rng.uniform(m - 0.3, m),
                    2 => m,
                    3 => m + 3.0,
                    4 => f64::INFINITY,
                    5 => f64::NAN,
                    6 | 7 => scan[j % n_beams].abs() + rng.gaussian(0.0, 0.2),
                    _ => rng.uniform(0.0, m),
                })
                .collect();
            // A trailing partial row is ignored.
            let mut with_tail = z_star.clone();
            with_tail.extend(core::iter::repeat_n(1.0, n_beams - 1));
            let batch = model.scan_log_likelihoods(&scan, &with_tail, n_beams);
            assert_eq!(batch.len(), rows);
            for (i, row) in z_star.chunks_exact(n_beams).enumerate() {
                let one_row = model.scan_log_likelihood(&scan, row);
                assert_eq!(batch[i].to_bits(), one_row.to_bits(), "row {i}");
                let sum_of_logs: f64 = scan
                    .iter()
                    .zip(row)
                    .map(|(&z, &zs)| model.beam_log_density(z, zs))
                    .sum();
                assert!((one_row - sum_of_logs).abs() < 1e-12 * (1.0 + sum_of_logs.abs()));
                for (&z, &zs) in scan.iter().zip(row) {
                    if !(0.0..m).contains(&z) {
                        continue;
                    }
                    let e = model.short_exp(z);
                    let t = model.hit_negligible_beyond(&c, e.0);
                    let fast = model.scan_density(&c, z, zs, e, t);
                    let plain = model.floored_density(&c, z, zs, || model.short_exp(z));
                    assert_eq!(fast.to_bits(), plain.to_bits(), "z={z} z*={zs}");
                    let zc = model.effective_z_star(zs);
                    let d = (z - zc) * c.inv_sigma_sqrt2;
                    if d * d > t && d * d <= 746.0 {
                        skipped += 1;
                    }
                }
            }
        }
    }
    // The shortcut really ran (and not only where exp underflows anyway).
    assert!(skipped > 500, "{skipped}");
}

#[test]
fn negligible_hit_bound_is_tight_but_safe() {
    // The bound holds without its one-nat margin (a hit term past T - 0.9 still moves
    // no bit), and it is not vacuous: a few nats inside it, adding the hit term does
    // change the rounded sum in most cases. Forcing the shortcut is done by handing
    // scan_density a lower threshold.
    let mut rng = Rng::seed_from_u64(2506);
    let (mut inside, mut moved) = (0usize, 0usize);
    for model in scan_test_models() {
        let m = model.max_range;
        let c = model.constants();
        let root2_sigma = core::f64::consts::SQRT_2 * model.sigma_hit();
        for _ in 0..400 {
            let z_star = rng.uniform(0.2 * m, 0.7 * m);
            // Readings before z_star (short term present) and after it (absent).
            for side in [-1.0, 1.0] {
                let probe = if side < 0.0 {
                    0.5 * z_star
                } else {
                    z_star + 0.5
                };
                let e = model.short_exp(probe);
                let t = model.hit_negligible_beyond(&c, e.0);
                if !t.is_finite() || t - 8.0 < 0.0 {
                    continue;
                }
                let at = |half_x2: f64| z_star + side * libm::sqrt(half_x2) * root2_sigma;
                // Past T - 0.9: identical.
                let z = at(t - 0.9 + rng.uniform(0.0, 0.5));
                if (0.0..m).contains(&z) && (z < z_star) == (side < 0.0) {
                    let e = model.short_exp(z);
                    let t_z = model.hit_negligible_beyond(&c, e.0);
                    let forced = model.scan_density(&c, z, z_star, e, t_z - 0.9);
                    let plain = model.floored_density(&c, z, z_star, || e);
                    assert_eq!(forced.to_bits(), plain.to_bits());
                }
                // Between T - 8 and T - 4: the hit term is 20 to 3000 times 2^-54 of
                // the rest, so dropping it should usually change the last bits.
                let z = at(t - rng.uniform(4.0, 8.0));
                if (0.0..m).contains(&z) && (z < z_star) == (side < 0.0) {
                    let e = model.short_exp(z);
                    let forced = model.scan_density(&c, z, z_star, e, -1.0);
                    let plain = model.floored_density(&c, z, z_star, || e);
                    inside += 1;
                    if forced != plain {
                        moved += 1;
                    }
                }
            }
        }
    }
    assert!(inside > 1000 && moved * 2 > inside, "{moved} of {inside}");
}

/// The beam model graded through the trait's default methods only (one log per beam).
struct ThreeMethods(BeamModel);
impl ObservationModel for ThreeMethods {
    fn beam_log_density(&self, z: f64, z_star: f64) -> f64 {
        self.0.beam_log_density(z, z_star)
    }
    fn beam_cdf(&self, z: f64, z_star: f64) -> f64 {
        self.0.beam_cdf(z, z_star)
    }
    fn beam_atom(&self, z: f64, z_star: f64) -> f64 {
        self.0.beam_atom(z, z_star)
    }
}

#[test]
fn calibrate_and_scans_equal_the_plain_definitions() {
    let mut rng = Rng::seed_from_u64(2507);
    for model in scan_test_models() {
        let z_star = z_star_values(3000, &mut rng);
        let mut eval: Vec<(f64, f64)> = z_star
            .iter()
            .map(|&zs| (zs, model.sample(zs, &mut rng)))
            .collect();
        // Readings the model cannot produce: below 0 (the floor) and at 0.
        eval.push((3.0, -0.25));
        eval.push((3.0, 0.0));
        let fast = calibrate(&model, &eval, &mut Rng::seed_from_u64(9)).unwrap();
        let plain = calibrate(&ThreeMethods(model), &eval, &mut Rng::seed_from_u64(9)).unwrap();
        assert_eq!(fast.bins, plain.bins);
        assert_eq!(fast.pit_histogram, plain.pit_histogram);
        // Bit for bit, the NLL included: calibrate sums beam_score's logs, and the
        // golden report pins them.
        assert_eq!(fast, plain);
        let scan: Vec<f64> = eval.iter().map(|p| p.1).collect();
        let rows: Vec<f64> = eval.iter().map(|p| p.0).collect();
        let default = ThreeMethods(model).scan_log_likelihood(&scan, &rows);
        let one_log = model.scan_log_likelihood(&scan, &rows);
        assert!((one_log - default).abs() < 1e-12 * default.abs());
    }
}

/// Readings of every kind for `model`: at and beyond max range, below and at zero, far in
/// the hit tail, NaN, and spread over the range; with expected ranges of every kind.
fn every_kind_of_pair(model: &BeamModel, rng: &mut Rng, n: usize) -> Vec<(f64, f64)> {
    let m = model.max_range;
    (0..n)
        .map(|j| {
            let z_star = match j % 9 {
                0 => f64::NAN,
                1 => f64::INFINITY,
                2 => m + 1.0,
                3 => rng.uniform(0.0, 0.3),
                4 => rng.uniform(m - 0.3, m),
                _ => rng.uniform(0.0, m),
            };
            let z = match j % 11 {
                0 => m,
                1 => m + 0.5,
                2 => -0.25,
                3 => 0.0,
                4 => f64::NAN,
                5 => z_star.abs().min(m) + 40.0 * model.sigma_hit(),
                6 => z_star.abs().min(m) + rng.gaussian(0.0, model.sigma_hit()),
                _ => rng.uniform(0.0, m),
            };
            (z_star, z)
        })
        .collect()
}

/// Every fast path of the beam model (per-model constants, per-beam geometry, saturated
/// erfs and underflowed exponentials skipped, the one-call score, the batch score with its
/// two passes, the scan's negligible hit terms) gives the textbook's bits.
#[test]
fn fast_paths_equal_the_textbook_bit_for_bit() {
    let mut rng = Rng::seed_from_u64(2508);
    let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
    for model in scan_test_models() {
        let pairs = every_kind_of_pair(&model, &mut rng, 4000);
        let mut batch = alloc::vec![
            BeamScore {
                cdf: 0.0,
                atom: 0.0,
                log_density: 0.0
            };
            pairs.len()
        ];
        model.beam_scores(&pairs, &mut batch);
        for (&(z_star, z), fast_batch) in pairs.iter().zip(&batch) {
            let what = alloc::format!("z = {z}, z* = {z_star}, {model:?}");
            let log_density = textbook::beam_log_density(&model, z, z_star);
            let cdf = textbook::beam_cdf(&model, z, z_star);
            let atom = textbook::beam_atom(&model, z);
            assert!(
                same(model.beam_log_density(z, z_star), log_density),
                "{what}"
            );
            assert!(same(model.beam_cdf(z, z_star), cdf), "{what}");
            assert!(same(model.beam_atom(z, z_star), atom), "{what}");
            let score = model.beam_score(z, z_star);
            assert!(
                same(score.log_density, log_density) && same(score.cdf, cdf),
                "{what}"
            );
            assert!(same(fast_batch.log_density, log_density), "{what}");
            assert!(
                same(fast_batch.cdf, cdf) && same(fast_batch.atom, atom),
                "{what}"
            );
            assert!(
                same(
                    model.density(z, z_star),
                    textbook::beam_density(&model, z, z_star)
                ),
                "{what}"
            );
            assert!(
                same(model.p_hit(z, z_star), textbook::p_hit(&model, z, z_star)),
                "{what}"
            );
            assert!(
                same(
                    model.p_short(z, z_star),
                    textbook::p_short(&model, z, z_star)
                ),
                "{what}"
            );
            assert!(same(model.p_rand(z), textbook::p_rand(&model, z)), "{what}");
        }
        // The scan paths: each beam's floored density is the textbook density's, so each
        // row's one-log sum is the textbook sum of logs up to that sum's rounding.
        let c = model.constants();
        for (&(z_star, z), _) in pairs.iter().zip(0..) {
            let plain = textbook::beam_density(&model, z, z_star).max(DENSITY_FLOOR);
            if (0.0..model.max_range).contains(&z) {
                let e = model.short_exp(z);
                let t = model.hit_negligible_beyond(&c, e.0);
                assert!(
                    same(model.scan_density(&c, z, z_star, e, t), plain),
                    "z = {z}, z* = {z_star}"
                );
                assert!(same(model.floored_density(&c, z, z_star, || e), plain));
            }
        }
        let scan: Vec<f64> = pairs.iter().map(|p| p.1).collect();
        let rows: Vec<f64> = pairs.iter().map(|p| p.0).collect();
        let fast = model.scan_log_likelihood(&scan, &rows);
        let plain = textbook::scan_log_likelihood(&model, &scan, &rows);
        let scale: f64 = scan
            .iter()
            .zip(&rows)
            .map(|(&z, &zs)| textbook::beam_log_density(&model, z, zs).abs())
            .sum();
        // Both are sums of the same n logs in different roundings: within n eps sum |log|.
        let bound = scan.len() as f64 * f64::EPSILON * scale;
        assert!(
            (fast - plain).abs() <= bound,
            "{fast} vs {plain} (bound {bound})"
        );
    }
}

/// `(sigma_hit, z*, z, H)`: the hit CDF `H` of a truncated Gaussian on `[0, 8]` at these
/// exact doubles, computed with mpmath at 60 digits (`(erfc((z* - z) k) - erfc(z* k)) /
/// (erf(z* k) + erf((8 - z*) k))`, `k = 1 / (sigma sqrt 2)`) and rounded to f64: readings
/// near 0, far below `z*` (down to 1e-290) and around it.
#[rustfmt::skip]
const HIT_CDF_MPMATH: [(f64, f64, f64, f64); 113] = [
    (0.11, 0.3, 1e-09, 8.825951662248676e-11),
    (0.11, 0.3, 1e-06, 8.826060966241278e-08),
    (0.11, 0.3, 0.0001, 8.836900645106198e-06),
    (0.11, 0.3, 0.001, 8.936150193413645e-05),
    (0.11, 0.3, 0.01, 0.001000175651652427),
    (0.11, 0.3, 0.05, 0.00835497593796054),
    (0.11, 0.3, 0.07999999999999999, 0.01961976644949957),
    (0.11, 0.3, 0.13499999999999998, 0.06381796112028906),
    (0.11, 0.3, 0.19, 0.15596022510445018),
    (0.11, 0.3, 0.245, 0.30632261877238354),
    (0.11, 0.3, 0.3, 0.4983983801886205),
    (0.11, 0.3, 0.41, 0.8408365352727908),
    (0.11, 1.0, 1e-09, 4.106430031648005e-27),
    (0.11, 1.0, 1e-06, 4.106599553763303e-24),
    (0.11, 1.0, 0.0001, 4.123444853780116e-22),
    (0.11, 1.0, 0.001, 4.2808296390801165e-21),
    (0.11, 1.0, 0.01, 6.375165660198038e-20),
    (0.11, 1.0, 0.05, 2.8524225512831003e-18),
    (0.11, 1.0, 0.33999999999999997, 9.865876449885894e-10),
    (0.11, 1.0, 0.56, 3.167124183311994e-05),
    (0.11, 1.0, 0.78, 0.022750131948179222),
    (0.11, 1.0, 0.835, 0.06680720126885803),
    (0.11, 1.0, 0.89, 0.15865525393145707),
    (0.11, 1.0, 0.945, 0.3085375387259867),
    (0.11, 1.0, 1.0, 0.5),
    (0.11, 1.0, 1.11, 0.8413447460685431),
    (0.11, 2.5, 1e-09, 2.4927937979519935e-121),
    (0.11, 2.5, 1e-06, 2.49305107812794e-118),
    (0.11, 2.5, 0.0001, 2.5187234663497897e-116),
    (0.11, 2.5, 0.001, 2.7689642386179215e-115),
    (0.11, 2.5, 0.01, 8.300477432991259e-114),
    (0.11, 2.5, 0.05, 3.396778416916349e-110),
    (0.11, 2.5, 1.8399999999999999, 9.865876450376904e-10),
    (0.11, 2.5, 2.06, 3.167124183311999e-05),
    (0.11, 2.5, 2.28, 0.02275013194817911),
    (0.11, 2.5, 2.335, 0.06680720126885803),
    (0.11, 2.5, 2.39, 0.15865525393145732),
    (0.11, 2.5, 2.445, 0.3085375387259864),
    (0.11, 2.5, 2.5, 0.5),
    (0.11, 2.5, 2.61, 0.8413447460685427),
    (0.11, 4.0, 1e-09, 2.646487902508529e-296),
    (0.11, 4.0, 1e-06, 2.6469249491870065e-293),
    (0.11, 4.0, 0.0001, 2.69071671907346e-291),
    (0.11, 4.0, 0.001, 3.13634118479705e-290),
    (0.11, 4.0, 0.01, 2.097927001155642e-288),
    (0.11, 4.0, 0.05, 1.1017371361386848e-282),
    (0.11, 4.0, 3.34, 9.865876450376904e-10),
    (0.11, 4.0, 3.56, 3.167124183311999e-05),
    (0.11, 4.0, 3.78, 0.02275013194817911),
    (0.11, 4.0, 3.835, 0.06680720126885803),
    (0.11, 4.0, 3.89, 0.15865525393145732),
    (0.11, 4.0, 3.945, 0.3085375387259864),
    (0.11, 4.0, 4.0, 0.5),
    (0.11, 4.0, 4.11, 0.8413447460685437),
    (0.11, 7.5, 6.84, 9.865903491252916e-10),
    (0.11, 7.5, 7.06, 3.1671328639205844e-05),
    (0.11, 7.5, 7.28, 0.022750194302852057),
    (0.11, 7.5, 7.335, 0.06680738437729804),
    (0.11, 7.5, 7.39, 0.15865568878152483),
    (0.11, 7.5, 7.445, 0.3085383843807425),
    (0.11, 7.5, 7.5, 0.5000013704244193),
    (0.11, 7.5, 7.61, 0.8413470520673137),
    (0.05, 0.3, 1e-09, 1.2151766440741366e-16),
    (0.05, 0.3, 1e-06, 1.2152494845933012e-13),
    (0.05, 0.3, 0.0001, 1.2224960650879482e-11),
    (0.05, 0.3, 0.001, 1.2910045650684128e-10),
    (0.05, 0.3, 0.01, 2.3291583355863896e-09),
    (0.05, 0.3, 0.05, 2.8566498451599056e-07),
    (0.05, 0.3, 0.09999999999999998, 3.167025527672037e-05),
    (0.05, 0.3, 0.19999999999999998, 0.02275013098403656),
    (0.05, 0.3, 0.22499999999999998, 0.06680720034818156),
    (0.05, 0.3, 0.25, 0.15865525310139678),
    (0.05, 0.3, 0.27499999999999997, 0.3085375380437984),
    (0.05, 0.3, 0.3, 0.49999999950670615),
    (0.05, 0.3, 0.35, 0.8413447459120156),
    (0.05, 1.0, 1e-09, 1.104189893269941e-95),
    (0.05, 1.0, 1e-06, 1.1044105397408313e-92),
    (0.05, 1.0, 0.0001, 1.126570126112628e-90),
    (0.05, 1.0, 0.001, 1.3575697270293265e-89),
    (0.05, 1.0, 0.01, 1.4609325347032553e-87),
    (0.05, 1.0, 0.05, 8.527223925094915e-81),
    (0.05, 1.0, 0.7, 9.865876450376948e-10),
    (0.05, 1.0, 0.8, 3.167124183312007e-05),
    (0.05, 1.0, 0.9, 0.022750131948179236),
    (0.05, 1.0, 0.925, 0.0668072012688582),
    (0.05, 1.0, 0.95, 0.15865525393145685),
    (0.05, 1.0, 0.975, 0.30853753872598677),
    (0.05, 1.0, 1.0, 0.5),
    (0.05, 1.0, 1.05, 0.8413447460685431),
    (0.05, 2.5, 2.2, 9.865876450377217e-10),
    (0.05, 2.5, 2.3, 3.167124183311948e-05),
    (0.05, 2.5, 2.4, 0.02275013194817912),
    (0.05, 2.5, 2.425, 0.06680720126885761),
    (0.05, 2.5, 2.45, 0.15865525393145793),
    (0.05, 2.5, 2.475, 0.30853753872598755),
    (0.05, 2.5, 2.5, 0.5),
    (0.05, 2.5, 2.55, 0.841344746068542),
    (0.05, 4.0, 3.7, 9.865876450377217e-10),
    (0.05, 4.0, 3.8, 3.167124183311948e-05),
    (0.05, 4.0, 3.9, 0.02275013194817912),
    (0.05, 4.0, 3.925, 0.06680720126885761),
    (0.05, 4.0, 3.95, 0.15865525393145793),
    (0.05, 4.0, 3.975, 0.30853753872598755),
    (0.05, 4.0, 4.0, 0.5),
    (0.05, 4.0, 4.05, 0.841344746068542),
    (0.05, 7.5, 7.2, 9.865876450377217e-10),
    (0.05, 7.5, 7.3, 3.167124183311948e-05),
    (0.05, 7.5, 7.4, 0.022750131948179597),
    (0.05, 7.5, 7.425, 0.06680720126885761),
    (0.05, 7.5, 7.45, 0.15865525393145793),
    (0.05, 7.5, 7.475, 0.3085375387259844),
    (0.05, 7.5, 7.5, 0.5),
    (0.05, 7.5, 7.55, 0.841344746068542),
];

/// The hit CDF keeps its relative accuracy far below `z*` and near `z = 0`, where the
/// plain `erf(d) + erf(z* k)` cancels: against mpmath, within the rounding of its own
/// argument (`d` carries two roundings, so `e^{-d^2}` moves by about `4 d^2` eps) plus a
/// few ulps; the fast path and the textbook agree bit for bit, and the plain sum really
/// does lose the tail (so the test can fail).
#[test]
fn hit_cdf_keeps_relative_accuracy_in_the_lower_tail() {
    let (mut worst_plain, mut worst_ulps) = (0.0f64, 0.0f64);
    for &(sigma, z_star, z, reference) in &HIT_CDF_MPMATH {
        let pure_hit = BeamModel::new(
            BeamParams {
                z_hit: 1.0,
                z_short: 0.0,
                z_max: 0.0,
                z_rand: 0.0,
                sigma_hit: sigma,
                lambda_short: 1.0,
            },
            8.0,
        )
        .unwrap();
        let ours = textbook::hit_cdf(&pure_hit, z, z_star);
        assert_eq!(
            ours.to_bits(),
            pure_hit.beam_cdf(z, z_star).to_bits(),
            "{z} {z_star}"
        );
        let k = core::f64::consts::FRAC_1_SQRT_2 / sigma;
        let d = (z - z_star) * k;
        let relative = ((ours - reference) / reference).abs();
        let bound = (8.0 + 4.0 * d * d) * f64::EPSILON;
        assert!(
            relative <= bound,
            "sigma {sigma}, z* {z_star}, z {z}: {ours:e} vs {reference:e} ({relative:e} > {bound:e})"
        );
        worst_ulps = worst_ulps.max(relative / f64::EPSILON / (1.0 + d * d));
        let plain_numerator = crate::vmath::erf(d) + crate::vmath::erf(z_star * k);
        let norm = crate::vmath::erf(z_star * k) + crate::vmath::erf((8.0 - z_star) * k);
        let plain = plain_numerator / norm;
        worst_plain = worst_plain.max(((plain - reference) / reference).abs());
    }
    std::println!(
        "hit CDF vs mpmath: worst {worst_ulps:.2} eps per (1 + d^2); the plain erf sum: worst relative error {worst_plain:.1e}"
    );
    assert!(
        worst_plain > 1e-3,
        "the plain sum should lose the tail: {worst_plain}"
    );
}

/// The slice paths EM and the held-out NLL use (blocks of component densities, a block of
/// log densities) give the one-reading methods' bits, on readings of every kind.
#[test]
fn block_components_and_log_densities_equal_the_one_reading_methods() {
    let mut rng = Rng::seed_from_u64(2509);
    let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
    for model in scan_test_models() {
        let pairs = every_kind_of_pair(&model, &mut rng, 1000);
        let c = model.constants();
        let mut logs = alloc::vec![0.0; pairs.len()];
        model.beam_log_densities(&pairs, &mut logs);
        for (block, logs) in pairs.chunks(BLOCK).zip(logs.chunks(BLOCK)) {
            let mut values = BlockValues::empty();
            values.fill(&model, &c, block, false);
            for (i, (&(z_star, z), &log)) in block.iter().zip(logs).enumerate() {
                assert!(same(log, model.beam_log_density(z, z_star)), "{z} {z_star}");
                let fast = values.components(&model, &c, i);
                let plain = model.components(z, z_star);
                assert!(
                    same(fast.hit, plain.hit) && same(fast.rand, plain.rand),
                    "{z} {z_star}"
                );
                if model.z_short() > 0.0 {
                    assert!(same(fast.short, plain.short), "{z} {z_star}");
                }
            }
        }
    }
}

#[test]
fn debug_prints_the_seven_numbers_flat() {
    // The trainer writes this form into lab/src/baked/clinic_sensor.rs's first line.
    assert_eq!(
        alloc::format!("{:?}", true_sensor()),
        "BeamModel { z_hit: 0.82, z_short: 0.08, z_max: 0.04, z_rand: 0.06, \
         sigma_hit: 0.11, lambda_short: 1.0, max_range: 8.0 }"
    );
}
