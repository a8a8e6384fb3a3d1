//! The exercises' companions: for each of the chapter's seven exercises, the measurements
//! it asks for (never its prose answer), and the register's claims among them.
//!
//! Exercises 5 and 6 are answered on the clinic's scene (`clinic::probes`, and the
//! `ex5_*`, `ex6_*` claims); 3 and 4 by the Tempering Lab; 1, 2 and 7 here.

use alloc::vec::Vec;

use super::hallway::{gradient_magnitudes, train_width, SENSOR_SD};
use super::spec;
use crate::clinic::{Book, Claim, ClinicConfig, ClinicScene, Figure};
use crate::tempering_lab::{TemperingLab, TemperingLabConfig};
use inloop_core::error::Result;
use inloop_core::{
    fit_temperature, golden_section_minimize, simulate_traj_1d, BeamModel, DiffKf1d, DkfLoss,
    GaussianModel, ObservationModel, Rng, TemperatureObjective, TrajLog1d,
};

const ZERO: Figure = Figure::new("0");

/// Exercise 1's gameable score: the density a forecast claims at its own mode, whatever
/// the reading (`S(q, z) = -q(mode of q)`); for the beam mixture the mode is the hit peak
/// at `z = z*`.
pub fn mode_score(model: &BeamModel, pairs: &[(f64, f64)]) -> f64 {
    -pairs
        .iter()
        .map(|&(z_star, _)| inloop_core::vmath::exp(model.beam_log_density(z_star, z_star)))
        .sum::<f64>()
        / pairs.len() as f64
}

/// Exercise 1, measured: the width each score drives the hand-tuned family to on the
/// clinic's training readings (golden section on log sigma over 1 mm to 1 m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exercise1 {
    /// The width minimizing the mean log score (m).
    pub log_score_width: f64,
    /// The width minimizing the mode score (m).
    pub mode_score_width: f64,
    /// `E_p[S(q)] - E_p[S(p)]` for the mode score, with `p` the true sensor and `q` the same
    /// model at half the width (negative: the lie scores better).
    pub gain_from_lying: f64,
}

/// Runs Exercise 1 on `scene`'s training readings.
pub fn exercise_1(scene: &ClinicScene) -> Result<Exercise1> {
    let hand = scene.config.hand_tuned;
    let fit = |score: &dyn Fn(&BeamModel) -> f64| -> Result<f64> {
        let mut failure = None;
        let best = golden_section_minimize(
            |log_sigma| match hand.with_sigma_hit(inloop_core::vmath::exp(log_sigma)) {
                Ok(m) => score(&m),
                Err(e) => {
                    failure = Some(e);
                    f64::NAN
                }
            },
            inloop_core::vmath::log(1e-3),
            0.0,
            1e-8,
        );
        match failure {
            Some(e) => Err(e),
            None => Ok(inloop_core::vmath::exp(best.x)),
        }
    };
    let nll = |m: &BeamModel| {
        -scene
            .train
            .iter()
            .map(|&(z_star, z)| m.beam_log_density(z, z_star))
            .sum::<f64>()
            / scene.train.len() as f64
    };
    let truth = match scene.config.true_sensor {
        crate::clinic::ClinicSensor::Beam(m) => m,
        crate::clinic::ClinicSensor::RangeDependent(_) => crate::book::BOOK_TRUE_SENSOR,
    };
    let liar = truth.with_sigma_hit(0.5 * truth.sigma_hit())?;
    Ok(Exercise1 {
        log_score_width: fit(&nll)?,
        mode_score_width: fit(&|m| mode_score(m, &scene.train))?,
        gain_from_lying: mode_score(&liar, &scene.train) - mode_score(&truth, &scene.train),
    })
}

/// Exercise 2, measured: at theta = (-1.5, 0.4), on a two-step log from a known state, the
/// gradient in log q derived by hand (two steps of F5 written out), the engine's, and
/// central differences; and the two gradients of one step and of two.
#[derive(Debug, Clone, PartialEq)]
pub struct Exercise2 {
    /// d L / d log q from the hand derivation.
    pub by_hand: f64,
    /// The engine's (`DiffKf1d::loss_and_grad`).
    pub engine: f64,
    /// Central differences with step 1e-5.
    pub central: f64,
    /// `(dL/dr - dL/dq) / |dL/dq|` after one step: 0, since one step from a known state
    /// sees r and q only through S1 = r + q.
    pub one_step_raw_difference: f64,
    /// `(dL/d log r) / (dL/d log q)` after one step: r / q, so the log-gradients are equal
    /// only where r = q, as in the worked example at theta = (0, 0).
    pub one_step_log_ratio: f64,
    /// `(dL/dr - dL/dq) / |dL/dq|` after two steps: no longer 0.
    pub two_step_raw_difference: f64,
    /// `(T, dL/dr, dL/dq)` for T = 1..=12 steps of a seeded trajectory from a known state:
    /// equal at T = 1, apart from T = 2 on.
    pub by_steps: Vec<(usize, f64, f64)>,
}

/// The two-step log of Exercise 2: a = 1, b = 0, a known initial state, z = (0.7, 1.9).
fn two_step_log() -> TrajLog1d {
    TrajLog1d {
        a: 1.0,
        b: 0.0,
        u: alloc::vec![0.0, 0.0],
        z: alloc::vec![0.7, 1.9],
        x: alloc::vec![0.0, 0.0],
        mu0: 0.0,
        sigma0: 0.0,
    }
}

/// `d L / d log q` for two steps of the scalar filter with a = 1, b = 0 and a known initial
/// state, derived by hand: S1 = r + q, nu1 = z1, mu1 = r z1 / S1, sigma1^2 = r q / S1,
/// S2 = sigma1^2 + r + q, nu2 = z2 - mu1, and the chain rule through each, times q.
pub fn two_step_d_log_q(r: f64, q: f64, z1: f64, z2: f64) -> f64 {
    let s1 = r + q;
    let mu1 = r * z1 / s1;
    let var1 = r * q / s1;
    let s2 = var1 + r + q;
    let nu2 = z2 - mu1;
    // d/dq of each piece.
    let d_s1 = 1.0;
    let d_var1 = r * r / (s1 * s1);
    let d_s2 = d_var1 + 1.0;
    let d_nu2 = r * z1 / (s1 * s1);
    // L = 1/2 [ln 2 pi S1 + z1^2 / S1 + ln 2 pi S2 + nu2^2 / S2].
    let d_l = 0.5 * (d_s1 / s1 - z1 * z1 * d_s1 / (s1 * s1))
        + 0.5 * (d_s2 / s2 - nu2 * nu2 * d_s2 / (s2 * s2) + 2.0 * nu2 * d_nu2 / s2);
    q * d_l
}

/// Runs Exercise 2.
pub fn exercise_2() -> Result<Exercise2> {
    let (log_r, log_q) = (-1.5, 0.4);
    let kf = DiffKf1d::new(log_r, log_q)?;
    let log = two_step_log();
    let (_, g_r, g_q) = kf.loss_and_grad(&log, DkfLoss::Evidence)?;
    let (_, central) = inloop_core::finite_diff_grad(&kf, &log, DkfLoss::Evidence, 1e-5);
    let one = TrajLog1d {
        u: alloc::vec![0.0],
        z: alloc::vec![0.7],
        x: alloc::vec![0.0],
        ..log.clone()
    };
    let (_, o_r, o_q) = kf.loss_and_grad(&one, DkfLoss::Evidence)?;
    // Chain rule: dL/d log r = r dL/dr, so the raw derivatives are the log ones over r, q.
    let raw = |d_log_r: f64, d_log_q: f64| {
        let (d_r, d_q) = (d_log_r / kf.r(), d_log_q / kf.q());
        (d_r - d_q) / d_q.abs()
    };
    let long = simulate_traj_1d(12, 1.0, 0.0, 0.08, 0.25, &mut Rng::seed_from_u64(786));
    let mut by_steps = Vec::with_capacity(long.z.len());
    for t in 1..=long.z.len() {
        let prefix = TrajLog1d {
            u: long.u[..t].to_vec(),
            z: long.z[..t].to_vec(),
            x: long.x[..t].to_vec(),
            ..long.clone()
        };
        let (_, d_log_r, d_log_q) = kf.loss_and_grad(&prefix, DkfLoss::Evidence)?;
        by_steps.push((t, d_log_r / kf.r(), d_log_q / kf.q()));
    }
    Ok(Exercise2 {
        by_hand: two_step_d_log_q(kf.r(), kf.q(), 0.7, 1.9),
        engine: g_q,
        central,
        one_step_raw_difference: raw(o_r, o_q),
        one_step_log_ratio: o_r / o_q,
        two_step_raw_difference: raw(g_r, g_q),
        by_steps,
    })
}

/// Exercise 3, measured: the largest spread kappa = 1 tolerates before fewer than 5% of
/// M = 1000 particles are effective (`sqrt(ln 20)` by the lemma), and the spread the
/// Tempering Lab reports for its 16-beam likelihood-field scans.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exercise3 {
    /// `sqrt(-ln 0.05)`.
    pub tolerable_spread: f64,
    /// The lab's mean spread over its first 300 steps at kappa = 1 (seed 25).
    pub lab_spread: f64,
    /// The lab's mean observed ESS / M over the same steps.
    pub lab_ess_fraction: f64,
}

/// Runs Exercise 3.
pub fn exercise_3() -> Result<Exercise3> {
    let mut lab = TemperingLab::new(TemperingLabConfig::default(), 25)?;
    let steps = lab.run(300);
    let n = steps.len() as f64;
    Ok(Exercise3 {
        tolerable_spread: libm::sqrt(-inloop_core::vmath::log(0.05)),
        lab_spread: steps.iter().map(|s| s.spread).sum::<f64>() / n,
        lab_ess_fraction: steps.iter().map(|s| s.ess_fraction).sum::<f64>() / n,
    })
}

/// Exercise 4 and F3 Step 5, measured: kidnap recovery and tracking error over six kidnap
/// cycles (seed 25, the Tempering Lab's defaults) at each kappa, and one run with
/// [`PREMISE_BEAMS`] beams a scan at kappa = 5, where line 186's premise (ESS near one)
/// is meant to be reached.
#[derive(Debug, Clone, PartialEq)]
pub struct Exercise4 {
    /// The runs, the default 16-beam ones first.
    pub runs: Vec<Exercise4Run>,
}

/// One run of Exercise 4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exercise4Run {
    /// Beams per scan.
    pub beams: usize,
    /// The tempering exponent.
    pub kappa: f64,
    /// Share of the six kidnaps recovered from.
    pub recovered: f64,
    /// Median estimate error while tracking, metres.
    pub tracking_median_error: f64,
    /// Mean ESS over all steps, in particles.
    pub ess_particles: f64,
    /// Random particles injected per step, on average.
    pub injected_per_step: f64,
}

/// Beams per scan of Exercise 4's premise run: four times the lab's 16, which doubles the
/// spread `s` and puts F3's `exp(-kappa^2 s^2)` at kappa = 5 far below one particle
/// (chosen before the run).
pub const PREMISE_BEAMS: usize = 64;

/// Runs Exercise 4 at kappa = 0.5, 1, 3 and 5, then the premise run.
pub fn exercise_4() -> Result<Exercise4> {
    let base = TemperingLabConfig::default();
    let steps = base.kidnap_every * 6 + base.recovery_window;
    let mut runs = Vec::new();
    let plan = [
        (base.n_beams, 0.5),
        (base.n_beams, 1.0),
        (base.n_beams, 3.0),
        (base.n_beams, 5.0),
        (PREMISE_BEAMS, 5.0),
    ];
    for (beams, kappa) in plan {
        let mut lab = TemperingLab::new(
            TemperingLabConfig {
                kappa,
                n_beams: beams,
                ..base.clone()
            },
            25,
        )?;
        lab.run(steps);
        let s = lab.summary();
        runs.push(Exercise4Run {
            beams,
            kappa,
            recovered: s.recovery_percent / 100.0,
            tracking_median_error: s.tracking_median_error,
            ess_particles: s.mean_ess_fraction * base.n_particles as f64,
            injected_per_step: s.injected_total as f64 / s.steps.max(1) as f64,
        });
    }
    Ok(Exercise4 { runs })
}

impl Exercise4 {
    /// The run with `beams` beams at `kappa`.
    pub fn run(&self, beams: usize, kappa: f64) -> Option<&Exercise4Run> {
        self.runs
            .iter()
            .find(|r| r.beams == beams && r.kappa == kappa)
    }
}

/// Exercise 7, measured for each lambda of {0, 0.25, 0.5, 0.75, 1}: the mean gradient
/// magnitude reaching the width, and the mean and variance of the width learned end to end
/// over repeated runs; beside them the width `fit_temperature` finds on the same sensor.
#[derive(Debug, Clone, PartialEq)]
pub struct Exercise7 {
    /// Per lambda, in order.
    pub sweep: Vec<Exercise7Row>,
    /// fit_temperature's width (NLL on 2000 of the sensor's readings).
    pub temperature_width: f64,
}

/// One lambda of Exercise 7's sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exercise7Row {
    /// The soft-resampling mixture weight.
    pub lambda: f64,
    /// Median |dL / d ln sigma| over 400 episodes at the true width.
    pub gradient: f64,
    /// Median magnitude of the part of it that crossed a resampler.
    pub gradient_through_resampling: f64,
    /// Mean width learned end to end over the runs (m).
    pub learned_mean: f64,
    /// Variance of the learned width over the runs (m^2).
    pub learned_variance: f64,
}

/// Training runs per lambda, SGD iterations per run, episodes per iteration, and the step.
const EX7_RUNS: usize = 8;
const EX7_ITERATIONS: usize = 150;
const EX7_BATCH: usize = 8;
const EX7_LR: f64 = 0.1;

/// Runs Exercise 7.
pub fn exercise_7() -> Result<Exercise7> {
    let mut sweep = Vec::new();
    for (k, lambda) in [0.0, 0.25, 0.5, 0.75, 1.0].into_iter().enumerate() {
        let (gradient, crossed) =
            gradient_magnitudes(lambda, 400, &mut Rng::seed_from_u64(700 + k as u64));
        let widths: Vec<f64> = (0..EX7_RUNS)
            .map(|run| {
                let mut rng = Rng::seed_from_u64(7000 + 100 * k as u64 + run as u64);
                train_width(lambda, EX7_ITERATIONS, EX7_BATCH, EX7_LR, &mut rng)
            })
            .collect();
        let n = widths.len() as f64;
        let mean = widths.iter().sum::<f64>() / n;
        let var = widths.iter().map(|w| (w - mean) * (w - mean)).sum::<f64>() / (n - 1.0);
        sweep.push(Exercise7Row {
            lambda,
            gradient,
            gradient_through_resampling: crossed,
            learned_mean: mean,
            learned_variance: var,
        });
    }
    let mut rng = Rng::seed_from_u64(77);
    let readings: Vec<(f64, f64)> = (0..2000)
        .map(|_| {
            let x = rng.gaussian(0.0, 1.0);
            (x, x + rng.gaussian(0.0, SENSOR_SD))
        })
        .collect();
    let fit = fit_temperature(
        &GaussianModel::new(1.0)?,
        &readings,
        TemperatureObjective::HeldOutNll,
        0,
    )?;
    Ok(Exercise7 {
        sweep,
        temperature_width: fit.scale,
    })
}

/// The register's claims among the exercises (1, 2, 4, 7); 5 and 6 are the clinic's.
pub fn exercise_claims() -> Result<Vec<Claim>> {
    let scene = ClinicScene::build(&ClinicConfig::book())?;
    let e1 = exercise_1(&scene)?;
    let e2 = exercise_2()?;
    let e4 = exercise_4()?;
    let e7 = exercise_7()?;
    let lab_beams = TemperingLabConfig::default().n_beams;
    let recovery = |kappa: f64| e4.run(lab_beams, kappa).map_or(f64::NAN, |r| r.recovered);
    let premise = e4.run(PREMISE_BEAMS, 5.0);
    let crossed = |lambda: f64| {
        e7.sweep
            .iter()
            .find(|s| s.lambda == lambda)
            .map_or(f64::NAN, |s| s.gradient_through_resampling)
    };
    Ok(alloc::vec![
        spec(
            "ex1_gameable",
            782,
            "a score a beam model can game: E_p[S(q)] - E_p[S(p)] for the mode score, q = p at half the width",
            Book::Below(ZERO),
        )
        .on(e1.gain_from_lying),
        spec(
            "ex1_drives_sigma",
            782,
            "training on it drives sigma_hit toward 0: the width it picks (m; the search stops at 0.001)",
            Book::Below(Figure::new("0.01").unit("m")),
        )
        .on(e1.mode_score_width),
        spec(
            "ex2_by_hand",
            786,
            "the hand-derived two-step d L / d log q against the engine's (relative difference)",
            Book::AtMost(Figure::new("1e-12")),
        )
        .on((e2.by_hand - e2.engine).abs() / e2.engine.abs()),
        spec(
            "ex2_central",
            786,
            "against central differences at theta = (-1.5, 0.4) (relative difference)",
            Book::AtMost(Figure::new("1e-5")),
        )
        .on((e2.central - e2.engine).abs() / e2.engine.abs()),
        spec(
            "ex2_one_step_equal",
            786,
            "after one step from a known state dL/dr = dL/dq (relative difference at theta = (-1.5, 0.4))",
            Book::AtMost(Figure::new("1e-12")),
        )
        .reading("in r and q; in log r and log q they are equal only where r = q, the worked example's theta = (0, 0)")
        .on(e2.one_step_raw_difference.abs()),
        spec(
            "ex2_two_steps_differ",
            786,
            "after two steps dL/dr and dL/dq differ (relative difference)",
            Book::Above(ZERO),
        )
        .on(e2.two_step_raw_difference.abs()),
        spec(
            "recovery_impossible",
            186,
            "with ESS near one, kidnap recovery becomes impossible: recovered share at kappa = 5",
            Book::Exactly(ZERO),
        )
        .reading("in the Tempering Lab as it is (16 beams; `recovery_ess_lab` says whether ESS nears one)")
        .on(recovery(5.0)),
        spec(
            "recovery_ess_lab",
            186,
            "the premise, ESS approaching one: mean ESS in particles at kappa = 5, 16 beams",
            Book::Below(Figure::new("2")),
        )
        .reading("approaching one read as below two particles")
        .on(e4.run(lab_beams, 5.0).map_or(f64::NAN, |r| r.ess_particles)),
        spec(
            "recovery_ess_premise",
            186,
            "the premise, ESS approaching one: mean ESS in particles at kappa = 5, 64 beams",
            Book::Below(Figure::new("2")),
        )
        .reading("approaching one read as below two particles")
        .on(premise.map_or(f64::NAN, |r| r.ess_particles)),
        spec(
            "recovery_impossible_premise",
            186,
            "with ESS near one, kidnap recovery becomes impossible: recovered share at kappa = 5, 64 beams",
            Book::Exactly(ZERO),
        )
        .reading("where the premise is reached (64 beams), random-particle injection still on")
        .on(premise.map_or(f64::NAN, |r| r.recovered)),
        spec(
            "recovery_costs",
            186,
            "overconfidence costs recovery (F3, Exercise 4): recovered share at kappa = 3 minus at 1",
            Book::Below(ZERO),
        )
        .on(recovery(3.0) - recovery(1.0)),
        spec(
            "ex7_gradient_dies",
            350,
            "at lambda = 1 no gradient crosses the resampler (F6, Exercise 7): median magnitude of the part that does",
            Book::Exactly(ZERO),
        )
        .definitional().on(crossed(1.0)),
        spec(
            "ex7_gradient_falls",
            350,
            "the gradient through the resampler shrinks as lambda grows: at lambda = 0.75 over lambda = 0.25",
            Book::Below(Figure::new("1")),
        )
        .on(crossed(0.75) / crossed(0.25)),
    ])
}
