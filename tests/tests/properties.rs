//! Property tests over the instruments (proptest with a fixed seed, so every run tests the
//! same inputs and a failure reproduces): the ranges the chapter's definitions imply, on
//! inputs chosen to be awkward (atoms, floors, extreme parameters, degenerate data).

use inloop_core::{
    calibrate, ess_from_log_weights, learn_intrinsic_parameters, randomized_pit, soft_resample,
    BeamModel, BeamParams, DiffKf1d, DkfLoss, GaussianModel, Particle, Rng,
};
use inloop_lab::{cast_ray, OccGrid};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// A runner with a fixed seed and `cases` cases, so every run tests the same inputs.
fn runner(cases: u32) -> TestRunner {
    TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[25; 32]),
    )
}

/// A beam model anywhere in the valid parameter space, weights possibly zero.
fn beam_model() -> impl Strategy<Value = BeamModel> {
    (
        prop_oneof![Just(0.0), 0.0..1.0f64],
        prop_oneof![Just(0.0), 0.0..1.0f64],
        prop_oneof![Just(0.0), 0.0..1.0f64],
        prop_oneof![Just(0.0), 0.0..1.0f64],
        prop_oneof![1e-4..0.01f64, 0.01..2.0f64],
        prop_oneof![0.01..1.0f64, 1.0..20.0f64],
        prop_oneof![Just(8.0), 0.5..100.0f64],
    )
        .prop_filter_map("weights sum to zero", |(h, s, m, r, sigma, lambda, max)| {
            BeamModel::new(
                BeamParams {
                    z_hit: h,
                    z_short: s,
                    z_max: m,
                    z_rand: r,
                    sigma_hit: sigma,
                    lambda_short: lambda,
                },
                max,
            )
            .ok()
        })
}

/// A reading against an expected range, both around the model's support: negative,
/// zero, inside, exactly at max range, beyond it.
fn reading(max_range: f64) -> impl Strategy<Value = (f64, f64)> {
    let z = prop_oneof![
        Just(0.0),
        Just(max_range),
        Just(max_range * 2.0),
        -1.0..0.0f64,
        0.0..max_range,
    ];
    let z_star = prop_oneof![
        Just(0.0),
        Just(max_range),
        0.0..max_range,
        -1.0..2.0 * max_range
    ];
    (z_star, z)
}

#[test]
fn randomized_pit_lies_in_the_unit_interval() {
    let strategy = (beam_model(), any::<u64>()).prop_flat_map(|(m, seed)| {
        (
            Just(m),
            Just(seed),
            proptest::collection::vec(reading(m.max_range()), 1..40),
        )
    });
    runner(2000)
        .run(&strategy, |(model, seed, pairs)| {
            let mut rng = Rng::seed_from_u64(seed);
            for (z_star, z) in pairs {
                let v = randomized_pit(&model, z, z_star, &mut rng);
                prop_assert!(
                    (0.0..=1.0).contains(&v),
                    "PIT {v} for z {z}, z* {z_star}, {model:?}"
                );
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn ece_lies_in_zero_one_and_the_nll_is_finite() {
    let strategy = (beam_model(), any::<u64>()).prop_flat_map(|(m, seed)| {
        (
            Just(m),
            Just(seed),
            proptest::collection::vec(reading(m.max_range()), 1..300),
        )
    });
    runner(500)
        .run(&strategy, |(model, seed, pairs)| {
            let report = calibrate(&model, &pairs, &mut Rng::seed_from_u64(seed)).unwrap();
            prop_assert!((0.0..1.0).contains(&report.ece), "ECE {}", report.ece);
            prop_assert!(report.mean_nll.is_finite(), "NLL {}", report.mean_nll);
            prop_assert_eq!(report.pit_histogram.iter().sum::<usize>(), pairs.len());
            Ok(())
        })
        .unwrap();
    // A Gaussian forecast, any width, any residual.
    let gaussian = (
        1e-6..1e3f64,
        proptest::collection::vec((-1e3..1e3f64, -1e3..1e3f64), 1..200),
    );
    runner(300)
        .run(&gaussian, |(sigma, pairs)| {
            let model = GaussianModel::new(sigma).unwrap();
            let report = calibrate(&model, &pairs, &mut Rng::seed_from_u64(7)).unwrap();
            prop_assert!((0.0..1.0).contains(&report.ece));
            Ok(())
        })
        .unwrap();
}

/// Log-weights of any finite size and spread, including 1000-beam scans' sums (hundreds of
/// thousands of nats) and all but one at minus infinity.
fn log_weights() -> impl Strategy<Value = Vec<f64>> {
    let finite = prop_oneof![
        -1e6..1e6f64,
        -50.0..50.0f64,
        Just(0.0),
        Just(-745.0),
        Just(709.0)
    ];
    prop_oneof![
        proptest::collection::vec(finite.clone(), 1..500),
        // A 1000-beam scan per particle: each log-weight a sum of 1000 floored log densities.
        proptest::collection::vec(-40.0..5.0f64, 1000..=1000).prop_flat_map(|beams| {
            proptest::collection::vec(-1.0..1.0f64, 1..100).prop_map(move |jitter| {
                jitter
                    .iter()
                    .map(|j| beams.iter().map(|b| b + j).sum::<f64>())
                    .collect()
            })
        }),
        (1usize..300, finite, any::<prop::sample::Index>()).prop_map(|(n, v, at)| {
            let mut w = vec![f64::NEG_INFINITY; n];
            w[at.index(n)] = v;
            w
        }),
    ]
}

#[test]
fn ess_lies_between_one_and_the_particle_count() {
    runner(2000)
        .run(&log_weights(), |w| {
            let ess = ess_from_log_weights(&w).unwrap();
            let m = w.len() as f64;
            // The ESS of normalized weights is 1 / sum w_i^2, in [1, M]; allow the rounding
            // of an M-term sum.
            let slack = 1e-12 * m;
            prop_assert!(
                ess >= 1.0 - slack && ess <= m * (1.0 + 1e-12),
                "ESS {ess} of {m}"
            );
            Ok(())
        })
        .unwrap();
}

#[test]
fn soft_resampling_keeps_the_count_and_leaves_finite_weights() {
    let strategy = (
        proptest::collection::vec(prop_oneof![Just(0.0), 1e-300..1e300f64], 1..300),
        0.0..=1.0f64,
        any::<u64>(),
    )
        .prop_filter("some weight positive", |(w, _, _)| {
            w.iter().any(|&x| x > 0.0)
        });
    runner(1000)
        .run(&strategy, |(weights, lambda, seed)| {
            let mut particles: Vec<Particle<usize>> = weights
                .iter()
                .enumerate()
                .map(|(i, &weight)| Particle { state: i, weight })
                .collect();
            let n = particles.len();
            soft_resample(&mut particles, lambda, &mut Rng::seed_from_u64(seed)).unwrap();
            prop_assert_eq!(particles.len(), n);
            for p in &particles {
                prop_assert!(p.weight.is_finite() && p.weight >= 0.0, "{}", p.weight);
                // A zero-weight particle can be drawn only through the uniform part.
                prop_assert!(lambda < 1.0 || weights[p.state] > 0.0);
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn the_kalman_loss_and_gradient_are_finite_over_the_whole_box() {
    let mut rng = Rng::seed_from_u64(2025);
    let log = inloop_core::simulate_traj_1d(200, 0.96, 0.1, 0.08, 0.25, &mut rng);
    let strategy = (-30.0..=30.0f64, -30.0..=30.0f64);
    for loss in [DkfLoss::Evidence, DkfLoss::StateNll] {
        runner(1500)
            .run(&strategy, |(log_r, log_q)| {
                let kf = DiffKf1d::new(log_r, log_q).unwrap();
                let (l, g_r, g_q) = kf.loss_and_grad(&log, loss).unwrap();
                prop_assert!(
                    l.is_finite() && g_r.is_finite() && g_q.is_finite(),
                    "{loss:?} at ({log_r}, {log_q}): {l} {g_r} {g_q}"
                );
                Ok(())
            })
            .unwrap();
    }
    // And exact: F5's gradient against central differences (the chapter's check) at
    // points all over the box, on a short log so that the differences stay well-conditioned.
    let short = inloop_core::simulate_traj_1d(20, 0.96, 0.1, 0.08, 0.25, &mut rng);
    for loss in [DkfLoss::Evidence, DkfLoss::StateNll] {
        runner(300)
            .run(&strategy, |(log_r, log_q)| {
                let kf = DiffKf1d::new(log_r, log_q).unwrap();
                let (l, g_r, g_q) = kf.loss_and_grad(&short, loss).unwrap();
                let h = 1e-5;
                let (f_r, f_q) = inloop_core::finite_diff_grad(&kf, &short, loss, h);
                // Truncation (relative 1e-6) plus the rounding of a difference of two
                // losses of size |l|, divided by 2h.
                let rounding = 4.0 * f64::EPSILON * l.abs() / h;
                for (g, f) in [(g_r, f_r), (g_q, f_q)] {
                    prop_assert!(
                        (g - f).abs() <= 1e-6 * g.abs().max(f.abs()).max(1.0) + rounding,
                        "{loss:?} at ({log_r}, {log_q}): {g} vs {f}"
                    );
                }
                Ok(())
            })
            .unwrap();
    }
    // The corners themselves.
    for (log_r, log_q) in [(-30.0, -30.0), (-30.0, 30.0), (30.0, -30.0), (30.0, 30.0)] {
        let kf = DiffKf1d::new(log_r, log_q).unwrap();
        let (l, g_r, g_q) = kf.loss_and_grad(&log, DkfLoss::Evidence).unwrap();
        assert!(l.is_finite() && g_r.is_finite() && g_q.is_finite());
    }
}

#[test]
fn em_never_returns_nan_on_degenerate_data() {
    let start = BeamModel::new(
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
    let full = BeamModel::new(
        BeamParams {
            z_hit: 0.25,
            z_short: 0.25,
            z_max: 0.25,
            z_rand: 0.25,
            sigma_hit: 0.5,
            lambda_short: 1.0,
        },
        8.0,
    )
    .unwrap();
    let datasets: Vec<(&str, Vec<(f64, f64)>)> = vec![
        ("all at max range", vec![(3.0, 8.0); 500]),
        ("all identical", vec![(2.5, 2.5); 500]),
        ("one reading", vec![(4.0, 3.9)]),
        ("all at zero", vec![(1.0, 0.0); 200]),
        ("z* at zero", vec![(0.0, 0.3); 200]),
        ("z* beyond max range", vec![(20.0, 7.9); 200]),
        ("beyond max range", vec![(3.0, 12.0); 200]),
    ];
    for (what, data) in &datasets {
        for init in [&start, &full] {
            let fit = learn_intrinsic_parameters(data, init, 40).unwrap();
            let m = &fit.model;
            for v in [
                m.z_hit(),
                m.z_short(),
                m.z_max(),
                m.z_rand(),
                m.sigma_hit(),
                m.lambda_short(),
            ] {
                assert!(v.is_finite(), "{what}: {m:?}");
            }
            assert!(
                fit.mean_log_likelihood.iter().all(|l| !l.is_nan()),
                "{what}: {:?}",
                fit.mean_log_likelihood
            );
        }
    }
}

/// A grid with random occupied cells (a border left open so rays can leave it).
fn grid() -> impl Strategy<Value = OccGrid> {
    (
        1usize..40,
        1usize..40,
        prop_oneof![Just(0.05), 0.01..1.0f64],
        0.0..0.5f64,
        any::<u64>(),
    )
        .prop_map(|(w, h, res, density, seed)| {
            let mut rng = Rng::seed_from_u64(seed);
            let cells = (0..w * h).map(|_| rng.next_f64() < density).collect();
            OccGrid::from_cells(w, h, res, cells).unwrap()
        })
}

#[test]
fn ray_casting_stays_in_the_grid_and_finds_the_first_wall() {
    let strategy = grid().prop_flat_map(|g| {
        let (sx, sy) = (g.size_x(), g.size_y());
        (
            Just(g),
            -0.2 * sx..1.2 * sx,
            -0.2 * sy..1.2 * sy,
            -10.0..10.0f64,
            prop_oneof![Just(100.0), 0.01..20.0f64],
        )
    });
    runner(3000)
        .run(&strategy, |(g, x, y, angle, max_range)| {
            let r = cast_ray(&g, x, y, angle, max_range);
            prop_assert!(r.is_finite() && (0.0..=max_range).contains(&r), "range {r}");
            let (ex, ey) = (x + r * angle.cos(), y + r * angle.sin());
            let cell = g.resolution();
            if r > 0.0 {
                // The ray starts in the grid and its end lies on it or on its edge.
                prop_assert!(
                    ex >= -cell * 1e-9 - 1e-9 && ex <= g.size_x() + 1e-9,
                    "x {ex}"
                );
                prop_assert!(
                    ey >= -cell * 1e-9 - 1e-9 && ey <= g.size_y() + 1e-9,
                    "y {ey}"
                );
            }
            // Brute force: march in steps of 1/64 cell; every sample before the returned
            // range (minus one step) is in a free cell of the grid.
            let step = cell / 64.0;
            let mut t = 0.0;
            while t < r - step {
                let (px, py) = (x + t * angle.cos(), y + t * angle.sin());
                let (ix, iy) = ((px / cell).floor() as i64, (py / cell).floor() as i64);
                prop_assert!(
                    !g.is_occupied(ix, iy),
                    "passed through ({ix}, {iy}) at t = {t} < {r}"
                );
                t += step;
            }
            // And just past it (unless capped) the ray is in an occupied cell or off the grid
            // (just: a ray through a corner may cross the wall cell for a moment only).
            if r < max_range && r > 0.0 {
                let t = r + cell * 1e-7;
                let (px, py) = (x + t * angle.cos(), y + t * angle.sin());
                let (ix, iy) = ((px / cell).floor() as i64, (py / cell).floor() as i64);
                prop_assert!(
                    g.is_occupied(ix, iy),
                    "stopped at {r} before a free cell ({ix}, {iy})"
                );
            }
            Ok(())
        })
        .unwrap();
}
