//! Timings of core's instruments (`cargo bench -p inloop-core`): the exact Kalman gradient,
//! ESS and soft resampling at N = 1e5, and calibrate on 1200 beams. Targets are the
//! engine's budgets (the chapter's comparisons: statsmodels' gradient ~2.0 ms, the
//! `particles` library ~2.2 ms, numpy/scipy calibration ~350 us).

use std::hint::black_box;
use std::time::Duration;

use inloop_core::{
    calibrate, ess_from_log_weights, ess_from_weights, normalized_weights_from_log,
    simulate_traj_1d, soft_resample, BeamModel, DiffKf1d, DkfLoss, Particle, Rng,
};

mod timing;
use timing::measure;

fn main() {
    let mut timings = Vec::new();
    let us = |n: u64| Some(Duration::from_micros(n));

    // F5: the exact gradient over a 1500-step log (the trainer's inner loop, once per
    // epoch).
    let log = simulate_traj_1d(1500, 1.0, 0.05, 0.08, 0.25, &mut Rng::seed_from_u64(1234));
    let kf = DiffKf1d::from_variances(0.4, 0.02).expect("positive variances");
    for (name, loss) in [
        (
            "loss_and_grad_unchecked, evidence, T = 1500",
            DkfLoss::Evidence,
        ),
        (
            "loss_and_grad_unchecked, state NLL, T = 1500",
            DkfLoss::StateNll,
        ),
    ] {
        timings.push(measure(name, us(20), 51, 200, || {
            black_box(black_box(&kf).loss_and_grad_unchecked(black_box(&log), loss));
        }));
    }

    // F3 + F6 at N = 1e5: the check-then-resample step of a particle filter whose
    // weights are already exponentiated (ESS from weights, then a soft resample at
    // lambda = 0.5). Each call first restores the weights; the states are whatever the
    // last resample left, which does not change the work. The weights come from
    // log-likelihoods of spread 2 nats. The log-weight route is timed on its own: it
    // pays one libm exp per particle.
    let n = 100_000;
    let mut rng = Rng::seed_from_u64(7);
    let log_w: Vec<f64> = (0..n).map(|_| rng.gaussian(-3000.0, 2.0)).collect();
    let weights = normalized_weights_from_log(&log_w).expect("finite log-weights");
    let mut particles: Vec<Particle<f64>> = weights
        .iter()
        .enumerate()
        .map(|(i, &weight)| Particle {
            state: i as f64,
            weight,
        })
        .collect();
    let restore = |particles: &mut Vec<Particle<f64>>| {
        for (p, &w) in particles.iter_mut().zip(&weights) {
            p.weight = w;
        }
    };
    timings.push(measure(
        "ESS + soft_resample, N = 1e5",
        us(400),
        31,
        20,
        || {
            restore(&mut particles);
            black_box(ess_from_weights(black_box(&weights)).expect("valid weights"));
            black_box(soft_resample(&mut particles, 0.5, &mut rng).expect("valid weights"));
        },
    ));
    timings.push(measure("  soft_resample alone", None, 31, 20, || {
        restore(&mut particles);
        black_box(soft_resample(&mut particles, 0.5, &mut rng).expect("valid weights"));
    }));
    timings.push(measure("  ESS from weights", None, 31, 20, || {
        black_box(ess_from_weights(black_box(&weights)).expect("valid weights"));
    }));
    timings.push(measure(
        "  ESS from log-weights (1e5 exp)",
        None,
        31,
        20,
        || {
            black_box(ess_from_log_weights(black_box(&log_w)).expect("finite"));
        },
    ));

    // The calibrate box on 1200 held-out beams graded under the clinic's true sensor
    // (z_hit 0.82, z_short 0.08, z_max 0.04, z_rand 0.06, sigma_hit 0.11 m, 8 m):
    // expected ranges uniform on [0.3, 7.5] m, readings drawn from the model itself.
    let sensor = BeamModel::new(0.82, 0.08, 0.04, 0.06, 0.11, 1.0, 8.0).expect("valid sensor");
    let mut data_rng = Rng::seed_from_u64(25);
    let eval: Vec<(f64, f64)> = (0..1200)
        .map(|_| {
            let z_star = data_rng.uniform(0.3, 7.5);
            (z_star, sensor.sample(z_star, &mut data_rng))
        })
        .collect();
    timings.push(measure(
        "calibrate, 1200 beams, BeamModel",
        us(30),
        51,
        50,
        || {
            let mut pit_rng = Rng::seed_from_u64(3);
            black_box(
                calibrate(black_box(&sensor), black_box(&eval), &mut pit_rng).expect("valid"),
            );
        },
    ));

    timing::print_table(&timings);
}
