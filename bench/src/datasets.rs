//! The datasets the independent-peer checks (`tests/peers/`) and the peer benchmarks
//! (`bench/peers.py`) read: every input is generated here, by the engine's own seeded
//! generators, and written as JSON, so Python sees exactly the data the engine and its
//! benchmarks use.
//!
//! Shared by the `bench-data` binary (which writes the files) and by
//! `tests/tests/peers.rs` (which checks that the
//! committed fixtures still carry these inputs, so a stale fixture fails `cargo test`).
//!
//! Conventions of the JSON: numbers are Rust's shortest round-trip text (exact f64);
//! a non-finite number is written as `null`, and the one place that needs one, a
//! log-weight of `-inf`, reads `null` back as `-inf`. Pairs are `[z_star, z]`, the
//! engine's `(z_star, z)` order.

/// Every engine item the peer code touches, in one place: the engine's modules are being
/// restructured, and this is the only list to update when a name moves.
/// The list serves both includers, each of which uses a part of it.
#[allow(unused_imports)]
pub mod engine {
    pub use inloop_core::{
        calibrate, ess_from_log_weights, learn_intrinsic_parameters, low_variance_resample,
        normalized_weights_from_log, randomized_pit, simulate_traj_1d, soft_resample, BeamModel,
        BeamParams, CalibrationReport, DiffKf1d, DkfLoss, GaussianModel, ObservationModel,
        Particle, Rng, TrajLog1d, N_BINS,
    };
    pub use inloop_lab::{
        ClinicConfig, ClinicScene, JsonWriter, BOOK_HAND_TUNED, BOOK_TRUE_SENSOR,
    };
}

use engine::*;

/// Format tag of every file written here; bumped when a layout changes.
pub const FORMAT: &str = "inloop-peers-data-v1";

// ------------------------------------------------------------------ generators

/// One Kalman peer case: its name, the log, and the thetas `(log r, log q)` to evaluate.
pub type KfCase = (&'static str, TrajLog1d, Vec<(f64, f64)>);

/// The Kalman logs of the peer checks: `(name, log, thetas)`. The first is the benchmark's
/// log (the kernels bench's `loss_and_grad` rows and the F4 training test: T = 1500, a = 1,
/// b = 0.05, r = 0.08, q = 0.25, seed 1234); the second has a != 1 and an uncertain,
/// off-centre initial belief (mu0 = 0.5, sigma0 = 0.3), so the peers' initial-state
/// conventions are exercised too.
pub fn kf_cases() -> Vec<KfCase> {
    let ln = inloop_core::vmath::log;
    let bench = kf_bench_log();
    let mut prior = simulate_traj_1d(300, 0.96, 0.1, 0.05, 0.4, &mut Rng::seed_from_u64(2025));
    prior.mu0 = 0.5;
    prior.sigma0 = 0.3;
    vec![
        (
            "bench_T1500",
            bench,
            vec![
                (ln(0.4), ln(0.02)),
                (ln(0.08), ln(0.25)),
                (-1.5, 0.4),
                (0.3, -0.8),
            ],
        ),
        (
            "ar096_T300_prior",
            prior,
            vec![(-3.0, -3.0), (ln(0.05), ln(0.4)), (0.3, -0.8)],
        ),
    ]
}

/// The benchmark's 1500-step log (seed 1234), as the kernels bench and the F4 test build it.
pub fn kf_bench_log() -> TrajLog1d {
    simulate_traj_1d(1500, 1.0, 0.05, 0.08, 0.25, &mut Rng::seed_from_u64(1234))
}

/// The evidence trainer's start and schedule (`evidence_training_recovers_the_noises...`):
/// theta0 = (ln 0.4, ln 0.02), lr = 0.05 / T, 12 000 epochs.
pub fn kf_training() -> (DiffKf1d, f64, usize) {
    let kf = DiffKf1d::new(inloop_core::vmath::log(0.4), inloop_core::vmath::log(0.02))
        .expect("finite log-variances");
    (kf, 0.05 / 1500.0, 12_000)
}

/// The first uniform a resampler draws from `Rng::seed_from_u64(seed)`: both
/// `low_variance_resample` and `soft_resample` draw exactly one, `U`, and set the comb's
/// offset to `r = (1 - U) / M`.
pub fn comb_uniform(seed: u64) -> f64 {
    Rng::seed_from_u64(seed).next_f64()
}

/// Log-weight sets for ESS and the comb: `(name, log_w, comb seed)`. `-inf` is a weight of
/// exactly zero.
pub fn ess_sets() -> Vec<(&'static str, Vec<f64>, u64)> {
    let mut rng = Rng::seed_from_u64(7);
    let deep: Vec<f64> = (0..1000).map(|_| rng.gaussian(-3000.0, 2.0)).collect();
    let mut rng = Rng::seed_from_u64(8);
    let heavy: Vec<f64> = (0..1000).map(|_| rng.gaussian(0.0, 8.0)).collect();
    let mut rng = Rng::seed_from_u64(9);
    let zeros: Vec<f64> = (0..997)
        .map(|i| {
            if i % 7 == 3 || i < 2 {
                f64::NEG_INFINITY
            } else {
                rng.gaussian(-50.0, 1.0)
            }
        })
        .collect();
    let equal = vec![0.3; 64];
    vec![
        ("gauss_spread2_at_minus3000", deep, 101),
        ("gauss_spread8", heavy, 102),
        ("with_zero_weights", zeros, 103),
        ("equal_64", equal, 104),
    ]
}

/// A seed whose comb offset makes the four-particle tie cloud exact: with
/// `r = (1 - U)/4` and weights `[r + 1/4, 1/4, 1/4, 1/4 - r]`, every weight, every running
/// sum (ours, in order, ending at exactly 1) and every tooth `(u + k)/4` with `u = 1 - U`
/// (the peer's) is computed without rounding, so teeth 1..3 land exactly on the
/// cumulative masses of particles 0..2.
pub fn tie_seed() -> u64 {
    (1u64..)
        .find(|&seed| {
            let u = 1.0 - comb_uniform(seed);
            let r = u / 4.0;
            let w = [r + 0.25, 0.25, 0.25, 0.25 - r];
            let exact_weights = w[0] - 0.25 == r && 0.25 - w[3] == r;
            let total = ((w[0] + w[1]) + w[2]) + w[3];
            let exact_teeth = (0..4).all(|k| {
                let k = k as f64;
                (u + k) - k == u && (u + k) / 4.0 == r + k / 4.0
            });
            exact_weights && total == 1.0 && exact_teeth && r > 0.0
        })
        .expect("some seed gives an exact tie cloud")
}

/// The beam models whose closed-form CDF the peers integrate: the clinic's true sensor and
/// hand-tuned model, one whose hit Gaussian is wide (3 m on an 8 m range: its truncation
/// erfs never saturate) and one with a steep short exponential, a narrow hit and no atom.
pub fn beam_models() -> Vec<(&'static str, BeamModel)> {
    vec![
        ("book_true_sensor", BOOK_TRUE_SENSOR),
        ("book_hand_tuned", BOOK_HAND_TUNED),
        (
            "wide_sigma_3m",
            BeamModel::new(
                BeamParams {
                    z_hit: 0.7,
                    z_short: 0.1,
                    z_max: 0.1,
                    z_rand: 0.1,
                    sigma_hit: 3.0,
                    lambda_short: 1.0,
                },
                8.0,
            )
            .expect("valid model"),
        ),
        (
            "steep_short_no_atom",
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
            .expect("valid model"),
        ),
    ]
}

/// The forecast models the PIT peer grades (all with an atom at max range): the hand-tuned
/// model, the true sensor, and one whose atom (0.3) spreads the PIT of a max-range
/// reading over several of the 15 bins.
pub fn pit_models() -> Vec<(&'static str, BeamModel)> {
    vec![
        ("book_hand_tuned", BOOK_HAND_TUNED),
        ("book_true_sensor", BOOK_TRUE_SENSOR),
        (
            "big_atom_0.3",
            BeamModel::new(
                BeamParams {
                    z_hit: 0.6,
                    z_short: 0.0,
                    z_max: 0.3,
                    z_rand: 0.1,
                    sigma_hit: 0.11,
                    lambda_short: 1.0,
                },
                8.0,
            )
            .expect("valid model"),
        ),
    ]
}

/// The calibrate benchmark's held-out set (the kernels bench: 1200 beams of the clinic's true
/// sensor, expected ranges uniform on [0.3, 7.5] m, seed 25) and its PIT stream (seed 3).
pub fn beam_eval_set() -> (Vec<(f64, f64)>, u64) {
    let sensor = BOOK_TRUE_SENSOR;
    let mut rng = Rng::seed_from_u64(25);
    let eval = (0..1200)
        .map(|_| {
            let z_star = rng.uniform(0.3, 7.5);
            (z_star, sensor.sample(z_star, &mut rng))
        })
        .collect();
    (eval, 3)
}

/// Gaussian forecasts N(z*, 0.8^2) of readings z = z* + N(0, 1): an overconfident model
/// (the calib module's sorted-definition test), 1200 of them, PIT stream seed 5.
pub fn gauss_eval_set() -> (GaussianModel, Vec<(f64, f64)>, u64) {
    let mut rng = Rng::seed_from_u64(4);
    let eval = (0..1200)
        .map(|_| {
            let z_star = rng.uniform(-2.0, 2.0);
            (z_star, z_star + rng.gaussian(0.0, 1.0))
        })
        .collect();
    (GaussianModel::new(0.8).expect("valid sigma"), eval, 5)
}

/// The first `n` uniforms of `Rng::seed_from_u64(seed)`: calibrate's randomized-PIT draws,
/// one per observation in order.
pub fn uniforms(seed: u64, n: usize) -> Vec<f64> {
    let mut rng = Rng::seed_from_u64(seed);
    (0..n).map(|_| rng.next_f64()).collect()
}

/// The benchmark's N = 1e5 log-weights (the kernels bench: seed 7, N(-3000, 2^2)).
pub fn bench_log_weights() -> Vec<f64> {
    let mut rng = Rng::seed_from_u64(7);
    (0..100_000).map(|_| rng.gaussian(-3000.0, 2.0)).collect()
}

// ------------------------------------------------------------------ writers

fn pairs(w: &mut JsonWriter, key: &str, values: &[(f64, f64)]) {
    w.key(key).begin_array();
    for &(a, b) in values {
        w.begin_array().number(a).number(b).end_array();
    }
    w.end_array();
}

fn beam_model(w: &mut JsonWriter, name: &str, m: &BeamModel) {
    w.begin_object().field_string("name", name);
    inloop_lab::report_json::write_beam_fields(w, m);
    w.end_object();
}

fn log_1d(w: &mut JsonWriter, log: &TrajLog1d) {
    w.field_number("a", log.a)
        .field_number("b", log.b)
        .field_number("mu0", log.mu0)
        .field_number("sigma0", log.sigma0)
        .field_numbers("u", &log.u)
        .field_numbers("z", &log.z);
}

fn header(w: &mut JsonWriter, what: &str) {
    w.field_string("format", FORMAT)
        .field_string("what", what)
        .field_string("generator", "bench/src/datasets.rs");
}

/// `r` as every report writes it (`write_calibration_report`: `nll`, `ece`, ...), then the
/// coverage counts behind its reliability fractions, which bench/peers.py compares exactly.
fn report(w: &mut JsonWriter, key: &str, r: &CalibrationReport) {
    w.key(key).begin_object();
    inloop_lab::report_json::write_calibration_report(w, r);
    w.key("coverage_counts").begin_array();
    for b in &r.bins {
        w.integer(b.count as u64);
    }
    w.end_array();
    w.end_object();
}

/// `peers_kf.json`: the Kalman logs and the thetas to evaluate.
pub fn peers_kf_json() -> String {
    let mut w = JsonWriter::new();
    w.begin_object();
    header(&mut w, "scalar Kalman logs for statsmodels and filterpy");
    w.key("cases").begin_array();
    for (name, log, thetas) in kf_cases() {
        w.begin_object().field_string("name", name);
        log_1d(&mut w, &log);
        w.key("thetas").begin_array();
        for (log_r, log_q) in thetas {
            w.begin_array().number(log_r).number(log_q).end_array();
        }
        w.end_array().end_object();
    }
    w.end_array().end_object();
    w.finish()
}

/// `peers_ess.json`: log-weight sets, their comb seeds and the uniform each seed's first
/// draw gives, and the seed of the exact tie cloud.
pub fn peers_ess_json() -> String {
    let mut w = JsonWriter::new();
    w.begin_object();
    header(
        &mut w,
        "log-weights and comb offsets for particles.resampling",
    );
    w.key("sets").begin_array();
    for (name, log_w, seed) in ess_sets() {
        w.begin_object()
            .field_string("name", name)
            .field_numbers("log_w", &log_w)
            .field_integer("comb_seed", seed)
            .field_number("comb_uniform", comb_uniform(seed))
            .end_object();
    }
    w.end_array();
    let seed = tie_seed();
    w.key("tie")
        .begin_object()
        .field_integer("comb_seed", seed)
        .field_number("comb_uniform", comb_uniform(seed))
        .end_object();
    w.field_numbers("soft_lambdas", &[0.0, 0.25, 0.5, 1.0]);
    w.end_object();
    w.finish()
}

/// `peers_beam.json`: the beam models whose CDF and density the peers recompute.
pub fn peers_beam_json() -> String {
    let mut w = JsonWriter::new();
    w.begin_object();
    header(&mut w, "beam models for the scipy-integrated CDF");
    w.key("models").begin_array();
    for (name, m) in beam_models() {
        beam_model(&mut w, name, &m);
    }
    w.end_array().end_object();
    w.finish()
}

/// `peers_pit.json`: the held-out set, its PIT uniforms and the forecast models with atoms.
pub fn peers_pit_json() -> String {
    let (eval, pit_seed) = beam_eval_set();
    let mut w = JsonWriter::new();
    w.begin_object();
    header(
        &mut w,
        "beam readings, PIT uniforms and atom models for scores",
    );
    pairs(&mut w, "eval", &eval);
    w.field_integer("pit_seed", pit_seed)
        .field_numbers("pit_uniforms", &uniforms(pit_seed, eval.len()));
    w.key("models").begin_array();
    for (name, m) in pit_models() {
        beam_model(&mut w, name, &m);
    }
    w.end_array().end_object();
    w.finish()
}

/// `peers_gauss.json`: Gaussian forecasts for uncertainty-toolbox.
pub fn peers_gauss_json() -> String {
    let (model, eval, pit_seed) = gauss_eval_set();
    let mut w = JsonWriter::new();
    w.begin_object();
    header(&mut w, "Gaussian forecasts for uncertainty-toolbox");
    w.field_number("sigma", model.sigma());
    pairs(&mut w, "eval", &eval);
    w.field_integer("pit_seed", pit_seed).end_object();
    w.finish()
}

/// `bench_data.json`: the benchmarks' full-size inputs and the engine's answers on them
/// (for the peers' correctness checks before timing). Not committed.
pub fn bench_json() -> String {
    let mut w = JsonWriter::new();
    w.begin_object();
    header(
        &mut w,
        "full-size benchmark inputs and the engine's answers",
    );

    // (a), (b): ESS and soft resampling at N = 1e5.
    let log_w = bench_log_weights();
    let weights = normalized_weights_from_log(&log_w).expect("finite log-weights");
    let (lambda, seed) = (0.5, 11u64);
    let mut cloud: Vec<Particle<u32>> = weights
        .iter()
        .enumerate()
        .map(|(i, &weight)| Particle {
            state: i as u32,
            weight,
        })
        .collect();
    let transmission =
        soft_resample(&mut cloud, lambda, &mut Rng::seed_from_u64(seed)).expect("valid cloud");
    w.key("ess").begin_object();
    w.field_numbers("log_w", &log_w)
        .field_number(
            "ess",
            ess_from_log_weights(&log_w).expect("finite log-weights"),
        )
        .field_number("lambda", lambda)
        .field_integer("comb_seed", seed)
        .field_number("comb_uniform", comb_uniform(seed))
        .field_number("transmission", transmission);
    w.key("survivors").begin_array();
    for p in &cloud {
        w.integer(u64::from(p.state));
    }
    w.end_array();
    w.end_object();

    // (c): calibrate, beam mixture and Gaussian forecasts.
    let (eval, pit_seed) = beam_eval_set();
    let beam_report =
        calibrate(&BOOK_TRUE_SENSOR, &eval, &mut Rng::seed_from_u64(pit_seed)).expect("valid set");
    w.key("calibrate_beam").begin_object();
    w.key("model");
    beam_model(&mut w, "book_true_sensor", &BOOK_TRUE_SENSOR);
    pairs(&mut w, "eval", &eval);
    w.field_numbers("pit_uniforms", &uniforms(pit_seed, eval.len()));
    report(&mut w, "report", &beam_report);
    w.end_object();

    let (gauss, geval, gseed) = gauss_eval_set();
    let gauss_report = calibrate(&gauss, &geval, &mut Rng::seed_from_u64(gseed)).expect("valid");
    w.key("calibrate_gauss").begin_object();
    w.field_number("sigma", gauss.sigma());
    pairs(&mut w, "eval", &geval);
    w.field_numbers("pit_uniforms", &uniforms(gseed, geval.len()));
    report(&mut w, "report", &gauss_report);
    w.end_object();

    // (d): EM on the clinic's 4000 training readings from the hand-tuned start, 40
    // iterations (what run_clinic does), and from a start with a short component.
    let scene = ClinicScene::build(&ClinicConfig::book()).expect("the book's scene builds");
    w.key("em").begin_object();
    pairs(&mut w, "train", &scene.train);
    w.field_integer("iterations", 40);
    w.key("runs").begin_array();
    let short_start = BeamModel::new(
        BeamParams {
            z_hit: 0.7,
            z_short: 0.1,
            z_max: 0.1,
            z_rand: 0.1,
            sigma_hit: 0.05,
            lambda_short: 3.0,
        },
        8.0,
    )
    .expect("valid model");
    for (name, init) in [
        ("book_hand_tuned", BOOK_HAND_TUNED),
        ("with_short", short_start),
    ] {
        let fit = learn_intrinsic_parameters(&scene.train, &init, 40).expect("EM runs");
        w.begin_object();
        w.key("init");
        beam_model(&mut w, name, &init);
        w.key("fit");
        beam_model(&mut w, name, &fit.model);
        w.field_numbers("mean_log_likelihood", &fit.mean_log_likelihood);
        w.end_object();
    }
    w.end_array().end_object();

    // (e), (f): the Kalman evidence and its gradient, and the full evidence training.
    let log = kf_bench_log();
    let (start, lr, epochs) = kf_training();
    let (loss, d_log_r, d_log_q) = start
        .loss_and_grad(&log, DkfLoss::Evidence)
        .expect("valid log");
    let mut trained = start;
    let last = trained
        .train(&log, DkfLoss::Evidence, lr, epochs)
        .expect("valid log");
    // Where the descent is after a few epoch counts, for peers timed on fewer epochs.
    let checkpoints: Vec<(usize, DiffKf1d)> = [1, 200, 600]
        .into_iter()
        .map(|n| {
            let mut kf = start;
            kf.train(&log, DkfLoss::Evidence, lr, n).expect("valid log");
            (n, kf)
        })
        .collect();
    w.key("kf").begin_object();
    log_1d(&mut w, &log);
    w.field_numbers("theta0", &[start.log_r(), start.log_q()])
        .field_number("loss", loss)
        .field_numbers("grad", &[d_log_r, d_log_q])
        .field_number("lr", lr)
        .field_integer("epochs", epochs as u64)
        .field_numbers("theta_trained", &[trained.log_r(), trained.log_q()])
        .field_number("loss_before_last_step", last);
    w.key("checkpoints").begin_array();
    for (n, kf) in &checkpoints {
        w.begin_object()
            .field_integer("epochs", *n as u64)
            .field_numbers("theta", &[kf.log_r(), kf.log_q()])
            .end_object();
    }
    w.end_array();
    w.end_object();

    w.field_integer("n_bins", N_BINS as u64);
    w.end_object();
    w.finish()
}

/// Every file the example writes: `(file name, contents)`.
pub fn all_files() -> Vec<(&'static str, String)> {
    vec![
        ("peers_kf.json", peers_kf_json()),
        ("peers_ess.json", peers_ess_json()),
        ("peers_beam.json", peers_beam_json()),
        ("peers_pit.json", peers_pit_json()),
        ("peers_gauss.json", peers_gauss_json()),
        ("bench_data.json", bench_json()),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// bench_data.json's reports are the lab's calibration report (`nll`, as every other
    /// report says), then the coverage counts the peers compare.
    #[test]
    fn a_report_is_the_labs_then_the_coverage_counts() {
        let (eval, seed) = beam_eval_set();
        let r = calibrate(&BOOK_TRUE_SENSOR, &eval, &mut Rng::seed_from_u64(seed)).unwrap();
        let mut lab = JsonWriter::new();
        lab.begin_object();
        inloop_lab::report_json::write_calibration_report(&mut lab, &r);
        lab.end_object();
        let lab = lab.finish();
        let mut ours = JsonWriter::new();
        ours.begin_object();
        report(&mut ours, "report", &r);
        ours.end_object();
        let ours = ours.finish();
        let fields = lab.strip_suffix('}').unwrap();
        let rest = ours
            .strip_prefix(&format!("{{\"report\":{fields},\"coverage_counts\":["))
            .unwrap_or_else(|| panic!("{ours}"));
        let counts: Vec<String> = r.bins.iter().map(|b| b.count.to_string()).collect();
        assert_eq!(rest, format!("{}]}}}}", counts.join(",")));
        assert!(ours.starts_with("{\"report\":{\"nll\":"), "{ours}");
    }
}
