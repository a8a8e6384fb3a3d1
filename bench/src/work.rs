//! The benchmark's work items, defined once: the native runner (`benches/work.rs`)
//! and the wasm32 runner (`bench/wasm`, timed under Node by `bench/node.mjs`) both time
//! exactly these closures, on the inputs the peers read (`bench_data`'s generators, whose
//! `bench_data.json` `bench/peers.py` checks the peers against before timing them).
//!
//! Each item names the row of `bench/peers.py` that does the same work (`peer`), or none.

use alloc::boxed::Box;
use alloc::vec::Vec;

use crate::datasets;
use crate::datasets::engine::{
    calibrate, ess_from_log_weights, learn_intrinsic_parameters, normalized_weights_from_log,
    soft_resample, ClinicConfig, ClinicScene, DkfLoss, Particle, Rng, BOOK_HAND_TUNED,
    BOOK_TRUE_SENSOR,
};
use inloop_core::ess_from_weights;
use inloop_lab::{run_clinic, TemperingLab, TemperingLabConfig};

/// One work item: what it computes, which peer row does the same, and how it is timed
/// (`batches` batches of `reps` calls; the statistic is over the batches' mean per call).
#[derive(Debug, Clone, Copy)]
pub struct Item {
    /// Stable key of the item (results JSON, README).
    pub id: &'static str,
    /// What is computed, in words.
    pub work: &'static str,
    /// The `bench/peers.py` rows that time the same work on the same data.
    pub peers: &'static [&'static str],
    /// Batches timed.
    pub batches: usize,
    /// Calls per batch.
    pub reps: usize,
}

/// Every item, in the order of the report.
pub const ITEMS: &[Item] = &[
    Item {
        id: "ess_log",
        work: "ESS from log-weights, N = 1e5",
        peers: &["a"],
        batches: 31,
        reps: 20,
    },
    Item {
        id: "ess_soft",
        work: "ESS + soft resampling (lambda 0.5), N = 1e5",
        peers: &["b"],
        batches: 31,
        reps: 20,
    },
    Item {
        id: "soft",
        work: "soft resampling alone (the comb and the gather), N = 1e5",
        peers: &["b.systematic"],
        batches: 31,
        reps: 20,
    },
    Item {
        id: "ess_w",
        work: "ESS from weights, N = 1e5",
        peers: &["b.ess"],
        batches: 31,
        reps: 50,
    },
    Item {
        id: "calibrate_beam",
        work: "calibrate, 1200 readings, beam mixture (true sensor)",
        peers: &["c.beam"],
        batches: 51,
        reps: 50,
    },
    Item {
        id: "calibrate_gauss",
        work: "calibrate, 1200 Gaussian forecasts",
        peers: &["c.gauss", "c.uct"],
        batches: 51,
        reps: 50,
    },
    Item {
        id: "em",
        work: "EM, 4000 readings, 40 iterations (from the hand-tuned model)",
        peers: &["d"],
        batches: 9,
        reps: 1,
    },
    Item {
        id: "kalman",
        work: "Kalman evidence + gradient, T = 1500",
        peers: &["e", "e.harvey"],
        batches: 51,
        reps: 200,
    },
    Item {
        id: "train_epoch",
        work: "one evidence SGD epoch, T = 1500",
        peers: &["f.dynamax.epoch"],
        batches: 51,
        reps: 200,
    },
    Item {
        id: "train",
        work: "evidence training, 12,000 epochs x T = 1500",
        peers: &["f.dynamax", "f.statsmodels"],
        batches: 5,
        reps: 1,
    },
    Item {
        id: "clinic_evaluate",
        work: "re-scoring one model on the clinic scene (a slider move's compute), true sensor",
        peers: &[],
        batches: 31,
        reps: 20,
    },
    Item {
        id: "run_clinic",
        work: "the whole clinic run (run_clinic, book seed)",
        peers: &[],
        batches: 5,
        reps: 1,
    },
    Item {
        id: "tempering_1000",
        work: "Tempering Lab step, 1000 particles",
        peers: &[],
        batches: 31,
        reps: 20,
    },
    Item {
        id: "tempering_10000",
        work: "Tempering Lab step, 10,000 particles",
        peers: &[],
        batches: 15,
        reps: 4,
    },
];

/// One item's work, ready to run: each call does it once and returns a number that
/// depends on the result (so nothing can be optimized away).
pub type Work = Box<dyn FnMut() -> f64>;

/// The prepared work of item `id` (data generated, scene built), or `None` for an
/// unknown id.
pub fn prepare(id: &str) -> Option<Work> {
    Some(match id {
        "ess_log" => {
            let log_w = datasets::bench_log_weights();
            Box::new(move || ess_from_log_weights(&log_w).unwrap_or(f64::NAN))
        }
        "ess_soft" | "soft" | "ess_w" => {
            let weights =
                normalized_weights_from_log(&datasets::bench_log_weights()).unwrap_or_default();
            let mut cloud: Vec<Particle<u32>> = weights
                .iter()
                .zip(0u32..)
                .map(|(&weight, state)| Particle { state, weight })
                .collect();
            let mut rng = Rng::seed_from_u64(11);
            let (with_ess, with_soft) = match id {
                "ess_soft" => (true, true),
                "soft" => (false, true),
                _ => (true, false),
            };
            Box::new(move || {
                let mut out = 0.0;
                if with_ess {
                    out += ess_from_weights(&weights).unwrap_or(f64::NAN);
                }
                if with_soft {
                    // The weights the last resample left are restored first.
                    for (p, &w) in cloud.iter_mut().zip(&weights) {
                        p.weight = w;
                    }
                    out += soft_resample(&mut cloud, 0.5, &mut rng).unwrap_or(f64::NAN);
                }
                out
            })
        }
        "calibrate_beam" => {
            let (eval, seed) = datasets::beam_eval_set();
            Box::new(move || {
                calibrate(&BOOK_TRUE_SENSOR, &eval, &mut Rng::seed_from_u64(seed))
                    .map_or(f64::NAN, |r| r.ece + r.mean_nll)
            })
        }
        "calibrate_gauss" => {
            let (model, eval, seed) = datasets::gauss_eval_set();
            Box::new(move || {
                calibrate(&model, &eval, &mut Rng::seed_from_u64(seed))
                    .map_or(f64::NAN, |r| r.ece + r.mean_nll)
            })
        }
        "em" => {
            let scene = ClinicScene::build(&ClinicConfig::book()).ok()?;
            Box::new(move || {
                learn_intrinsic_parameters(&scene.train, &BOOK_HAND_TUNED, 40)
                    .map_or(f64::NAN, |fit| fit.model.sigma_hit())
            })
        }
        "kalman" => {
            let log = datasets::kf_bench_log();
            let (kf, _, _) = datasets::kf_training();
            Box::new(move || {
                let (loss, d_log_r, d_log_q) = kf.loss_and_grad_unchecked(&log, DkfLoss::Evidence);
                loss + d_log_r + d_log_q
            })
        }
        "train_epoch" => {
            let log = datasets::kf_bench_log();
            let (start, lr, _) = datasets::kf_training();
            let mut kf = start;
            Box::new(move || kf.sgd_step_unchecked(&log, DkfLoss::Evidence, lr))
        }
        "train" => {
            let log = datasets::kf_bench_log();
            let (start, lr, epochs) = datasets::kf_training();
            Box::new(move || {
                let mut kf = start;
                kf.train(&log, DkfLoss::Evidence, lr, epochs)
                    .map_or(f64::NAN, |_| kf.log_r() + kf.log_q())
            })
        }
        "clinic_evaluate" => {
            let scene = ClinicScene::build(&ClinicConfig::book()).ok()?;
            let sensor = BOOK_TRUE_SENSOR;
            Box::new(move || {
                scene
                    .evaluate(&sensor, sensor.sigma_hit())
                    .map_or(f64::NAN, |row| row.report.mean_nll)
            })
        }
        "run_clinic" => {
            let config = ClinicConfig::book();
            Box::new(move || run_clinic(&config).map_or(f64::NAN, |r| r.rows.len() as f64))
        }
        "tempering_1000" | "tempering_10000" => {
            let n_particles = if id == "tempering_1000" { 1000 } else { 10_000 };
            let config = TemperingLabConfig {
                n_particles,
                ..TemperingLabConfig::default()
            };
            let mut lab = TemperingLab::new(config, 25).ok()?;
            Box::new(move || lab.step().ess_fraction)
        }
        _ => return None,
    })
}
