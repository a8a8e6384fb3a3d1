//! The chapter's claims about its instruments and filters, each measured by the engine on
//! fixed seeds: F1's propriety, the unit convention of a differential score, the tempering
//! lemma and its figures (F3), the temperature's order-keeping, Murphy's decomposition
//! (F2), the worked example and the trainer (F4, F5), and soft resampling (F6).

use alloc::vec::Vec;

use crate::book::BOOK_TRUE_SENSOR;
use crate::clinic::{Book, Claim, Figure};
use inloop_core::{
    ess_from_log_weights, finite_diff_grad, predicted_ess_fraction, simulate_traj_1d,
    soft_resample, BeamModel, BeamParams, DiffKf1d, DkfLoss, GaussianModel, ObservationModel,
    Particle, Rng, ScaleFamily, TrajLog1d,
};

use super::spec;

const ZERO: Figure = Figure::new("0");

/// The mean NLL of `model` on `(z_star, z)` pairs.
fn mean_nll<M: ObservationModel>(model: &M, pairs: &[(f64, f64)]) -> f64 {
    -pairs
        .iter()
        .map(|&(z_star, z)| model.beam_log_density(z, z_star))
        .sum::<f64>()
        / pairs.len() as f64
}

/// Line 95, F1: the true sensor's expected log score is below every nearby model's (on
/// 20 000 of its own readings): the smallest excess NLL of a perturbed model.
fn propriety() -> f64 {
    let truth = BOOK_TRUE_SENSOR;
    let mut rng = Rng::seed_from_u64(95);
    let pairs: Vec<(f64, f64)> = (0..20_000)
        .map(|_| {
            let z_star = rng.uniform(0.3, 7.5);
            (z_star, truth.sample(z_star, &mut rng))
        })
        .collect();
    let base = mean_nll(&truth, &pairs);
    let m = truth;
    let perturbed = [
        Ok(m.scaled(0.8)),
        Ok(m.scaled(1.25)),
        BeamModel::new(
            BeamParams {
                z_short: 0.04,
                lambda_short: 1.0,
                ..m.params()
            },
            8.0,
        ),
        BeamModel::new(
            BeamParams {
                z_short: 0.12,
                lambda_short: 1.0,
                ..m.params()
            },
            8.0,
        ),
        BeamModel::new(
            BeamParams {
                z_rand: 0.12,
                lambda_short: 1.0,
                ..m.params()
            },
            8.0,
        ),
        BeamModel::new(
            BeamParams {
                lambda_short: 2.0,
                ..m.params()
            },
            8.0,
        ),
    ];
    perturbed
        .iter()
        .map(|q| match q {
            Ok(q) => mean_nll(q, &pairs) - base,
            Err(_) => f64::NAN,
        })
        .fold(f64::INFINITY, f64::min)
}

/// Line 97: a Gaussian forecast's NLL in centimetres minus in metres (every reading is
/// continuous, so the shift is ln 100 exactly, up to rounding).
fn gaussian_unit_shift() -> f64 {
    let mut rng = Rng::seed_from_u64(97);
    let pairs: Vec<(f64, f64)> = (0..1000).map(|_| (0.0, rng.gaussian(0.0, 0.2))).collect();
    let cm: Vec<(f64, f64)> = pairs.iter().map(|&(a, b)| (100.0 * a, 100.0 * b)).collect();
    let (Ok(m), Ok(c)) = (GaussianModel::new(0.2), GaussianModel::new(20.0)) else {
        return f64::NAN;
    };
    mean_nll(&c, &cm) - mean_nll(&m, &pairs)
}

/// Line 138, F2: `|BS - (reliability - resolution + uncertainty)|` for forecasts that are
/// constant within each bin, the case in which the decomposition is exact.
fn murphy_residual() -> f64 {
    let mut rng = Rng::seed_from_u64(138);
    let bins = 10;
    let n = 5000;
    let (mut f, mut y) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for _ in 0..n {
        let b = rng.below(bins);
        let forecast = (b as f64 + 0.5) / bins as f64;
        // Outcomes from a miscalibrated truth, so reliability is not zero.
        let p = 0.1 + 0.8 * forecast * forecast;
        f.push(forecast);
        y.push(if rng.next_f64() < p { 1.0 } else { 0.0 });
    }
    let nf = n as f64;
    let brier = f
        .iter()
        .zip(&y)
        .map(|(a, b)| (a - b) * (a - b))
        .sum::<f64>()
        / nf;
    let base = y.iter().sum::<f64>() / nf;
    let (mut reliability, mut resolution) = (0.0, 0.0);
    for b in 0..bins {
        let forecast = (b as f64 + 0.5) / bins as f64;
        let members: Vec<f64> = f
            .iter()
            .zip(&y)
            .filter(|(a, _)| (**a - forecast).abs() < 1e-12)
            .map(|(_, &o)| o)
            .collect();
        if members.is_empty() {
            continue;
        }
        let nb = members.len() as f64;
        let freq = members.iter().sum::<f64>() / nb;
        reliability += nb / nf * (forecast - freq) * (forecast - freq);
        resolution += nb / nf * (freq - base) * (freq - base);
    }
    (brier - (reliability - resolution + base * (1.0 - base))).abs()
}

/// Line 184, F3: the largest gap between the observed ESS / M of `M = 1e5` Gaussian
/// log-likelihoods of spread `s` and the lemma's `exp(-kappa^2 s^2)`, over kappa in [0.5, 2].
fn lemma_gap(s: f64) -> f64 {
    let mut rng = Rng::seed_from_u64(184);
    let m = 100_000;
    let l: Vec<f64> = (0..m).map(|_| rng.gaussian(-3000.0, s)).collect();
    [0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0]
        .iter()
        .map(|&kappa| {
            let tempered: Vec<f64> = l.iter().map(|&x| kappa * x).collect();
            let observed = ess_from_log_weights(&tempered).map_or(f64::NAN, |e| e / m as f64);
            (observed - predicted_ess_fraction(kappa, s)).abs()
        })
        .fold(0.0, f64::max)
}

/// Line 174, F3 Step 2: ten identical beams counted as independent, a flat prior: the
/// honest posterior variance over the claimed one (`power` 1) or its standard deviation's
/// ratio (`power` 0.5).
fn overcount(power: f64) -> f64 {
    // Information form: Omega = Omega_bar + kappa / Q, with a flat prior (Omega_bar -> 0).
    let (prior_var, q) = (1e12, 1.0);
    let honest = 1.0 / (1.0 / prior_var + 1.0 / q);
    let claimed = 1.0 / (1.0 / prior_var + 10.0 / q);
    libm::pow(honest / claimed, power)
}

/// Line 174, F3 Step 2, in a filter that runs: a 1-D random walk (process variance
/// [`OVERCOUNT_Q`]) seen by ten identical beams (one noise draw of variance [`OVERCOUNT_R`],
/// repeated), filtered in steady state once honestly (the ten as one reading) and once
/// counting them as independent (`R / 10`). Closed forms, no draws.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Overcounted {
    /// RMS post-fit residual `z - x_post`, overcounting over honest.
    residual_ratio: f64,
    /// Claimed posterior standard deviation, overcounting over honest.
    sd_ratio: f64,
    /// The overcounting filter's mean post-fit residual squared over the variance it
    /// claims for that residual (`R / 10 - P`): 1 for a consistent filter.
    residual_consistency: f64,
    /// The overcounting filter's NEES against the truth (1 for a consistent filter).
    nees: f64,
}

/// Process variance of line 174's filter (chosen before any result: a slow state).
const OVERCOUNT_Q: f64 = 0.01;
/// Variance of one beam's reading noise in line 174's filter.
const OVERCOUNT_R: f64 = 1.0;

/// A scalar Kalman filter's steady state for a random walk: `(claimed prior variance,
/// gain)` under the measurement variance `r_claimed`.
fn steady_state(q: f64, r_claimed: f64) -> (f64, f64) {
    // P_prior solves P = P r / (P + r) + q: P^2 - q P - q r = 0.
    let prior = 0.5 * (q + libm::sqrt(q * q + 4.0 * q * r_claimed));
    (prior, prior / (prior + r_claimed))
}

fn overcounted() -> Overcounted {
    let (q, r) = (OVERCOUNT_Q, OVERCOUNT_R);
    // (RMS post-fit residual, claimed posterior variance, residual consistency, NEES).
    let run = |r_claimed: f64| {
        let (prior, k) = steady_state(q, r_claimed);
        let posterior = (1.0 - k) * prior;
        // True error recursion e+ = (1 - K)(e + w) - K v with the real noise r.
        let true_posterior =
            ((1.0 - k) * (1.0 - k) * q + k * k * r) / (1.0 - (1.0 - k) * (1.0 - k));
        let true_prior = true_posterior + q;
        // Post-fit residual z - x_post = (1 - K) (innovation).
        let residual_var = (1.0 - k) * (1.0 - k) * (true_prior + r);
        let claimed_residual_var = r_claimed - posterior;
        (
            libm::sqrt(residual_var),
            posterior,
            residual_var / claimed_residual_var,
            true_posterior / posterior,
        )
    };
    let honest = run(r);
    let counted = run(r / 10.0);
    Overcounted {
        residual_ratio: counted.0 / honest.0,
        sd_ratio: libm::sqrt(counted.1 / honest.1),
        residual_consistency: counted.2,
        nees: counted.3,
    }
}

/// Line 200: the share of particle pairs a temperature reorders under a Gaussian likelihood.
fn gaussian_reorders() -> f64 {
    let mut rng = Rng::seed_from_u64(200);
    let particles: Vec<f64> = (0..150).map(|_| rng.gaussian(0.0, 0.5)).collect();
    let z = 0.1;
    let (Ok(a), Ok(b)) = (GaussianModel::new(0.2), GaussianModel::new(0.2 * 1.7)) else {
        return f64::NAN;
    };
    let la: Vec<f64> = particles
        .iter()
        .map(|&x| a.beam_log_density(z, x))
        .collect();
    let lb: Vec<f64> = particles
        .iter()
        .map(|&x| b.beam_log_density(z, x))
        .collect();
    let (mut flipped, mut pairs) = (0usize, 0usize);
    for i in 0..la.len() {
        for j in i + 1..la.len() {
            pairs += 1;
            if (la[i] - la[j]) * (lb[i] - lb[j]) < 0.0 {
                flipped += 1;
            }
        }
    }
    flipped as f64 / pairs as f64
}

/// The worked example's one-step log (lines 283-297).
fn one_step_log() -> TrajLog1d {
    TrajLog1d {
        a: 1.0,
        b: 0.0,
        u: alloc::vec![0.0],
        z: alloc::vec![2.0],
        x: alloc::vec![0.0],
        mu0: 0.0,
        sigma0: 0.0,
    }
}

/// The trainer's runs (lines 316-320, 738-742): the 1500-step log and the filter trained
/// 12 000 epochs from r five times too large and q twelve times too small.
struct Trainer {
    log: TrajLog1d,
    start: DiffKf1d,
    evidence: DiffKf1d,
    state_nll: DiffKf1d,
    evidence_epochs: usize,
    state_nll_epochs: usize,
}

/// Epochs of the trainer (the chapter's test: 12 000) and its learning rate per step.
const EPOCHS: usize = 12_000;
const LR: f64 = 0.05;

/// Trains `kf` on `log` for [`EPOCHS`] epochs; returns it and the first epoch from which
/// theta stays within 1% (in log) of where it ends.
fn train(mut kf: DiffKf1d, log: &TrajLog1d, loss: DkfLoss) -> (DiffKf1d, usize) {
    let rate = LR / log.z.len() as f64;
    let mut path = Vec::with_capacity(EPOCHS);
    for _ in 0..EPOCHS {
        kf.sgd_step_unchecked(log, loss, rate);
        path.push((kf.log_r(), kf.log_q()));
    }
    let settled = path
        .iter()
        .rposition(|&(r, q)| (r - kf.log_r()).abs() > 0.01 || (q - kf.log_q()).abs() > 0.01)
        .map_or(0, |i| i + 1);
    (kf, settled)
}

impl Trainer {
    fn run() -> Option<Trainer> {
        let log = simulate_traj_1d(1500, 1.0, 0.05, 0.08, 0.25, &mut Rng::seed_from_u64(1234));
        let start = DiffKf1d::from_variances(0.4, 0.02).ok()?;
        let (evidence, evidence_epochs) = train(start, &log, DkfLoss::Evidence);
        let (state_nll, state_nll_epochs) = train(start, &log, DkfLoss::StateNll);
        Some(Trainer {
            log,
            start,
            evidence,
            state_nll,
            evidence_epochs,
            state_nll_epochs,
        })
    }

    /// The share of true states inside the 95% band, and the mean NEES, under `kf`.
    fn consistency(&self, kf: &DiffKf1d) -> (f64, f64) {
        let steps = kf.filter(&self.log);
        let n = steps.len() as f64;
        let inside = steps
            .iter()
            .zip(&self.log.x)
            .filter(|(s, &x)| s.lo95 <= x && x <= s.hi95)
            .count() as f64;
        (inside / n, steps.iter().map(|s| s.nees).sum::<f64>() / n)
    }
}

/// The mean normalized innovation squared `nu^2 / S` of `kf` on `log`.
fn mean_nis(kf: &DiffKf1d, log: &TrajLog1d) -> f64 {
    let steps = kf.filter(log);
    steps
        .iter()
        .map(|s| s.innovation * s.innovation / s.innovation_variance)
        .sum::<f64>()
        / steps.len() as f64
}

/// Line 297: evidence training on `t`-step logs from 20 seeds; the median of the larger of
/// `|ln(r/0.08)| / 0.2` and `|ln(q/0.25)| / 0.1` (the chapter's bands, so 1 is the edge).
fn identifiability(t: usize) -> f64 {
    let mut errors: Vec<f64> = (1..=20)
        .map(|seed| {
            let log = simulate_traj_1d(t, 1.0, 0.05, 0.08, 0.25, &mut Rng::seed_from_u64(seed));
            match DiffKf1d::from_variances(0.4, 0.02) {
                Ok(start) => {
                    let (kf, _) = train(start, &log, DkfLoss::Evidence);
                    let r_err = (kf.log_r() - inloop_core::vmath::log(0.08)).abs() / 0.2;
                    let q_err = (kf.log_q() - inloop_core::vmath::log(0.25)).abs() / 0.1;
                    if r_err.is_finite() && q_err.is_finite() {
                        r_err.max(q_err)
                    } else {
                        f64::INFINITY
                    }
                }
                Err(_) => f64::NAN,
            }
        })
        .collect();
    crate::clinic::median(&mut errors)
}

/// Line 247, F4: a filter that assumes `a = 1` for a cart whose `a` is 0.9 (structurally
/// wrong), trained on the evidence: its innovation variance over the correct filter's, and
/// its mean NIS.
fn misspecified() -> (f64, f64) {
    let truth = simulate_traj_1d(1500, 0.9, 0.05, 0.08, 0.25, &mut Rng::seed_from_u64(247));
    let wrong = TrajLog1d {
        a: 1.0,
        ..truth.clone()
    };
    let Ok(start) = DiffKf1d::from_variances(0.08, 0.25) else {
        return (f64::NAN, f64::NAN);
    };
    let (trained_wrong, _) = train(start, &wrong, DkfLoss::Evidence);
    let mean_s = |kf: &DiffKf1d, log: &TrajLog1d| {
        let steps = kf.filter(log);
        steps.iter().map(|s| s.innovation_variance).sum::<f64>() / steps.len() as f64
    };
    (
        mean_s(&trained_wrong, &wrong) / mean_s(&start, &truth),
        mean_nis(&trained_wrong, &wrong),
    )
}

/// Line 350, F6: over 400 runs of `steps` soft resamples at `lambda` (clouds of 500
/// particles with lognormal weights), the distance of the mean product of transmissions
/// from `(1 - lambda)^steps`, in standard errors of that mean.
fn chained_transmission(lambda: f64, steps: usize) -> f64 {
    let mut rng = Rng::seed_from_u64(350);
    let runs = 400;
    let (mut total, mut total2) = (0.0, 0.0);
    for _ in 0..runs {
        let mut product = 1.0;
        let mut cloud: Vec<Particle<usize>> = (0..500)
            .map(|i| Particle {
                state: i,
                weight: inloop_core::vmath::exp(rng.gaussian(0.0, 1.0)),
            })
            .collect();
        for _ in 0..steps {
            match soft_resample(&mut cloud, lambda, &mut rng) {
                Ok(t) => product *= t,
                Err(_) => return f64::NAN,
            }
            // A fresh likelihood before the next resample.
            for p in cloud.iter_mut() {
                p.weight *= inloop_core::vmath::exp(rng.gaussian(0.0, 1.0));
            }
        }
        total += product;
        total2 += product * product;
    }
    let n = runs as f64;
    let mean = total / n;
    let se = libm::sqrt(((total2 - n * mean * mean) / (n - 1.0)).max(0.0) / n);
    let target = libm::pow(1.0 - lambda, steps as f64);
    if se > 0.0 {
        (mean - target).abs() / se
    } else {
        f64::INFINITY
    }
}

/// Every engine claim of the register.
pub fn engine_claims() -> Vec<Claim> {
    let mut out = alloc::vec![spec(
        "propriety",
        95,
        "the log score is strictly proper: the least excess NLL of a perturbed true sensor",
        Book::Above(ZERO),
    )
    .on(propriety()),];
    out.push(
        spec(
            "unit_shift_gaussian",
            97,
            "metres to centimetres shifts a Gaussian forecast's NLL by",
            Book::Printed(Figure::new("4.605170").note("(ln 100)")),
        )
        .reading("a forecast with no atom")
        .definitional()
        .on(gaussian_unit_shift()),
    );
    out.push(
        spec(
            "murphy_exact",
            138,
            "Murphy's decomposition of the Brier score is exact for forecasts constant within bins (residual)",
            Book::AtMost(Figure::new("1e-12")),
        )
        .definitional().on(murphy_residual()),
    );
    out.push(
        spec(
            "overcount_sd",
            174,
            "ten identical beams counted as independent: honest over claimed standard deviation",
            Book::Printed(Figure::new("3.162").note("(sqrt 10)")),
        )
        .reading("the standard deviation")
        .on(overcount(0.5)),
    );
    out.push(
        spec(
            "overcount_covariance",
            174,
            "ten identical beams counted as independent: honest over claimed covariance",
            Book::Printed(Figure::new("3.162").note("(sqrt 10)")),
        )
        .reading("the covariance, as the sentence says")
        .on(overcount(1.0)),
    );
    let o = overcounted();
    out.push(
        spec(
            "overcount_residuals_shrink",
            174,
            "ten identical beams counted as independent: the residuals shrink with the covariance (RMS post-fit residual, counted over honest)",
            Book::Below(Figure::new("1")),
        )
        .reading("both shrink: this ratio and `overcount_sd_shrinks` below one")
        .on(o.residual_ratio),
    );
    out.push(
        spec(
            "overcount_sd_shrinks",
            174,
            "ten identical beams counted as independent: claimed posterior standard deviation, counted over honest, in a running filter",
            Book::Below(Figure::new("1")),
        )
        .on(o.sd_ratio),
    );
    out.push(
        spec(
            "overcount_residuals_consistent",
            174,
            "nothing in the filter's own output reveals the overcount: its post-fit residuals against the variance it claims for them",
            Book::Printed(Figure::new("1.000")),
        )
        .reading("normalized by the filter's own claimed variance, which equals its NIS")
        .on(o.residual_consistency),
    );
    out.push(
        spec(
            "overcount_nees_reveals",
            174,
            "NEES against the truth reveals the overcount (Chapter 11): mean NEES of the overcounting filter",
            Book::Above(Figure::new("1")),
        )
        .on(o.nees),
    );
    let s = 2.0;
    out.push(
        spec(
            "lemma_kappa_1",
            184,
            "exp(-kappa^2 s^2) at s = 2 nats, kappa = 1",
            Book::Printed(Figure::new("0.018").note("(1.8%)")),
        )
        .on_both(
            predicted_ess_fraction(1.0, s),
            Some(inloop_core::vmath::exp(-4.0)),
        ),
    );
    out.push(
        spec(
            "lemma_kappa_2",
            184,
            "exp(-kappa^2 s^2) at s = 2 nats, kappa = 2",
            Book::Printed(Figure::new("3e-5")),
        )
        .on_both(
            predicted_ess_fraction(2.0, s),
            Some(inloop_core::vmath::exp(-16.0)),
        ),
    );
    out.push(
        spec(
            "lemma_within",
            184,
            "the lemma within 0.016 of the observed ESS/M across kappa in [0.5, 2]: the largest gap",
            Book::AtMost(Figure::new("0.016")),
        )
        .reading("log-likelihood spread s = 0.5 nats")
        .on(lemma_gap(0.5)),
    );
    out.push(
        spec(
            "lemma_within_s2",
            184,
            "the lemma within 0.016 of the observed ESS/M across kappa in [0.5, 2]: the largest gap",
            Book::AtMost(Figure::new("0.016")),
        )
        .reading("the spread of the chapter's example, s = 2 nats")
        .on(lemma_gap(2.0)),
    );
    out.push(
        spec(
            "temperature_keeps_order_gaussian",
            200,
            "a temperature does not reorder hypotheses: share of particle pairs it reverses",
            Book::Exactly(ZERO),
        )
        .reading("for a Gaussian likelihood, as the chapter argues")
        .definitional()
        .on(gaussian_reorders()),
    );
    out.extend(kalman_claims());
    out.extend(resampling_claims());
    out
}

/// F4 and F5: the worked example, the gradient checks, the trainer and its failure modes.
fn kalman_claims() -> Vec<Claim> {
    let mut out = worked_example_claims();
    out.extend(gradient_claims());
    out.extend(trainer_claims());
    out.extend(misspecified_claims());
    out
}

/// Lines 289-297, F5's worked example: the one-step loss and gradients, and what a few
/// hundred steps add (the identifiability remark).
fn worked_example_claims() -> Vec<Claim> {
    let mut out = Vec::new();
    let one = one_step_log();
    let kf = DiffKf1d::new(0.0, 0.0).ok();
    let (loss, d_r, d_q) = kf
        .and_then(|k| k.loss_and_grad(&one, DkfLoss::Evidence).ok())
        .unwrap_or((f64::NAN, f64::NAN, f64::NAN));
    let step = kf.map(|k| k.filter(&one)[0]);
    let (nu, s) = step.map_or((f64::NAN, f64::NAN), |s| {
        (s.innovation, s.innovation_variance)
    });
    out.push(
        spec(
            "worked_loss",
            289,
            "the worked example's evidence loss (nats)",
            Book::Printed(Figure::new("2.265512")),
        )
        .on(loss),
    );
    out.push(
        spec(
            "worked_grad_r",
            293,
            "its gradient in log r",
            Book::Printed(Figure::new("-1/4")),
        )
        .on(d_r),
    );
    out.push(
        spec(
            "worked_grad_q",
            293,
            "its gradient in log q",
            Book::Printed(Figure::new("-1/4")),
        )
        .on(d_q),
    );
    out.push(
        spec(
            "worked_sigmas",
            295,
            "the innovation in standard deviations, nu / sqrt(S)",
            Book::Printed(Figure::new("1.41")),
        )
        .on(nu / libm::sqrt(s)),
    );
    out.push(
        spec(
            "worked_surprise",
            295,
            "its square over the claimed variance, nu^2 / S",
            Book::Exactly(Figure::new("2")),
        )
        .on(nu * nu / s),
    );
    out.push(
        spec(
            "worked_equal_gradients",
            297,
            "after one step the two gradients are equal (difference)",
            Book::Exactly(ZERO),
        )
        .on(d_r - d_q),
    );
    out.push(
        spec(
            "identifiable_few_hundred",
            297,
            "a few hundred steps separate r from q: median band error at T = 300 (1 = the bands' edge)",
            Book::AtMost(Figure::new("1")),
        )
        .reading("300 steps suffice")
        .on(identifiability(300)),
    );
    out.push(
        spec(
            "identifiable_not_few",
            297,
            "a few steps do not: median band error at T = 10 (1 = the bands' edge)",
            Book::Above(Figure::new("1")),
        )
        .reading("10 steps do not")
        .on(identifiability(10)),
    );
    out
}

/// Line 723: the chapter's central-difference check at its three thetas, both losses.
fn gradient_claims() -> Vec<Claim> {
    let mut out = Vec::new();
    let log = simulate_traj_1d(120, 0.96, 0.1, 0.05, 0.4, &mut Rng::seed_from_u64(2025));
    let mut worst: f64 = 0.0;
    for loss in [DkfLoss::Evidence, DkfLoss::StateNll] {
        for (lr, lq) in [(-1.5, 0.4), (0.3, -0.8), (-3.0, -3.0)] {
            if let Ok(kf) = DiffKf1d::new(lr, lq) {
                let (_, g_r, g_q) = kf.loss_and_grad_unchecked(&log, loss);
                let (f_r, f_q) = finite_diff_grad(&kf, &log, loss, 1e-5);
                for (g, f) in [(g_r, f_r), (g_q, f_q)] {
                    worst = worst.max((g - f).abs() / g.abs().max(f.abs()));
                }
            }
        }
    }
    out.push(
        spec(
            "gradient_central_differences",
            723,
            "F5's gradient against central differences (largest relative difference)",
            Book::AtMost(Figure::new("1e-5")),
        )
        .on(worst),
    );
    out
}

/// Lines 277-320 and 738-742: the Filter Trainer's landing point, its band and NEES after
/// training, and the state-NLL "cheat". Empty when the trainer cannot run.
fn trainer_claims() -> Vec<Claim> {
    let mut out = Vec::new();
    if let Some(t) = Trainer::run() {
        let (r, q) = (t.evidence.r(), t.evidence.q());
        let (coverage_start, _) = t.consistency(&t.start);
        let (coverage, nees) = t.consistency(&t.evidence);
        out.push(
            spec(
                "trainer_r",
                742,
                "evidence training lands on r =",
                Book::Stated(Figure::new("0.0848")),
            )
            .on(r),
        );
        out.push(
            spec(
                "trainer_q",
                742,
                "and on q =",
                Book::Stated(Figure::new("0.2497")),
            )
            .on(q),
        );
        out.push(
            spec(
                "trainer_r_start",
                742,
                "the trainer starts with r this many times the true 0.08",
                Book::Stated(Figure::new("5")),
            )
            .on(t.start.r() / 0.08),
        );
        out.push(
            spec(
                "trainer_q_start",
                742,
                "and with q this many times smaller than the true 0.25",
                Book::Stated(Figure::new("12")),
            )
            .reading("the ratio, 0.25 / 0.02; \"twelve\" prints it only by rounding 12.5 down")
            .on(0.25 / t.start.q()),
        );
        out.push(
            spec(
                "trainer_r_band",
                738,
                "|ln(r / 0.08)| after training",
                Book::Below(Figure::new("0.2")),
            )
            .on(inloop_core::vmath::log(r / 0.08).abs()),
        );
        out.push(
            spec(
                "trainer_q_band",
                739,
                "|ln(q / 0.25)| after training",
                Book::Below(Figure::new("0.1")),
            )
            .on(inloop_core::vmath::log(q / 0.25).abs()),
        );
        out.push(
            spec(
                "trainer_band_too_tight",
                316,
                "the untrained band is far too tight: its coverage of the truth",
                Book::Below(Figure::new("0.95")),
            )
            .on(coverage_start),
        );
        out.push(
            spec(
                "trainer_band_95",
                316,
                "the trained band holds the truth",
                Book::Band(Figure::new("0.95").note("(95%)"), 0.90, 1.0),
            )
            .reading("a coverage within 5 points of 95%")
            .on(coverage),
        );
        out.push(
            spec(
                "trainer_nees",
                318,
                "the trained filter's mean NEES",
                Book::Stated(Figure::new("1")),
            )
            .on(nees),
        );
        out.push(
            spec(
                "trainer_nis",
                277,
                "descent on the evidence sets E[nu^2] = S: the trained filter's mean NIS",
                Book::about("1"),
            )
            .definitional()
            .on(mean_nis(&t.evidence, &t.log)),
        );
        out.push(
            spec(
                "cheat_faster",
                320,
                "the state NLL converges faster: its epochs to settle over the evidence's",
                Book::Below(Figure::new("1")),
            )
            .on(t.state_nll_epochs as f64 / t.evidence_epochs.max(1) as f64),
        );
        let apart = (t.state_nll.log_r() - t.evidence.log_r())
            .abs()
            .max((t.state_nll.log_q() - t.evidence.log_q()).abs());
        out.push(
            spec(
                "cheat_elsewhere",
                320,
                "and to a slightly different place: largest |ln| distance of the two thetas",
                Book::Above(ZERO),
            )
            .reading("a different place")
            .on(apart),
        );
        out.push(
            spec(
                "cheat_slightly",
                320,
                "and to a slightly different place: largest |ln| distance of the two thetas",
                Book::Below(Figure::new("0.2")),
            )
            .reading("slightly: within the chapter's own band for r (0.2)")
            .on(apart),
        );
    }
    out
}

/// Line 247, F4: a structurally wrong filter trained on the evidence.
fn misspecified_claims() -> Vec<Claim> {
    let (inflation, nis) = misspecified();
    alloc::vec![
        spec(
            "misspecified_inflates",
            247,
            "a structurally wrong filter inflates S: its innovation variance over the correct filter's",
            Book::Above(Figure::new("1")),
        )
        .on(inflation),
        spec(
            "misspecified_honest",
            247,
            "and stays honest: its mean NIS",
            Book::about("1"),
        )
        .definitional().on(nis),
    ]
}

/// F6 (lines 336-350): soft resampling is unbiased and transmits 1 - lambda per resample.
fn resampling_claims() -> Vec<Claim> {
    let endpoints = |lambda: f64| {
        let mut cloud: Vec<Particle<usize>> = (0..200)
            .map(|i| Particle {
                state: i,
                weight: 1.0 + (i % 7) as f64,
            })
            .collect();
        soft_resample(&mut cloud, lambda, &mut Rng::seed_from_u64(348)).unwrap_or(f64::NAN)
    };
    alloc::vec![
        spec(
            "lambda_one_kills",
            350,
            "at lambda = 1 no gradient survives a resample (transmission)",
            Book::Exactly(ZERO)
        )
        .definitional()
        .on(endpoints(1.0)),
        spec(
            "lambda_zero_keeps",
            350,
            "at lambda = 0 all of it does (transmission)",
            Book::Exactly(Figure::new("1"))
        )
        .definitional()
        .on(endpoints(0.0)),
        spec(
            "transmission_chain",
            350,
            "five resamples at lambda = 0.5 transmit (1 - lambda)^5 = 0.03125: the mean product's distance from it (standard errors)",
            Book::AtMost(Figure::new(super::sentences::STANDARD_ERRORS)),
        )
        .reading("a flat figure, so judged against the Monte Carlo mean's standard error")
        .on(chained_transmission(0.5, 5)),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Line 174's closed forms against the filter run step by step on simulated readings:
    /// 200 000 steps, ten identical beams, the honest and the overcounting filter side by
    /// side. The ratios of mean squares have a sampling error of a few percent at this
    /// length (the errors are autocorrelated over about 1 / K steps), so 5% is the bound.
    #[test]
    fn the_overcount_closed_forms_match_a_running_filter() {
        let (q, r) = (OVERCOUNT_Q, OVERCOUNT_R);
        let mut rng = Rng::seed_from_u64(174);
        let steps = 200_000;
        // (estimate, variance, sum residual^2, sum error^2 / variance, sum residual^2 / claimed).
        let mut filters = [(0.0, 1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0, 0.0)];
        let mut x = 0.0;
        for _ in 0..steps {
            x += rng.gaussian(0.0, libm::sqrt(q));
            let z = x + rng.gaussian(0.0, libm::sqrt(r));
            for (f, r_claimed) in filters.iter_mut().zip([r, r / 10.0]) {
                let prior = f.1 + q;
                let k = prior / (prior + r_claimed);
                f.0 += k * (z - f.0);
                f.1 = (1.0 - k) * prior;
                let residual = z - f.0;
                f.2 += residual * residual;
                f.3 += (x - f.0) * (x - f.0) / f.1;
                f.4 += residual * residual / (r_claimed - f.1);
            }
        }
        let n = steps as f64;
        let [honest, counted] = filters;
        let o = overcounted();
        let near = |ran: f64, closed: f64| (ran / closed - 1.0).abs() < 0.05;
        let ran_ratio = libm::sqrt(counted.2 / honest.2);
        assert!(near(ran_ratio, o.residual_ratio), "{ran_ratio} vs {o:?}");
        assert!(near(libm::sqrt(counted.1 / honest.1), o.sd_ratio), "{o:?}");
        assert!(near(counted.3 / n, o.nees), "{} vs {o:?}", counted.3 / n);
        assert!(
            near(counted.4 / n, o.residual_consistency),
            "{} vs {o:?}",
            counted.4 / n
        );
        // The honest filter is consistent by both measures.
        assert!(
            near(honest.3 / n, 1.0) && near(honest.4 / n, 1.0),
            "{honest:?}"
        );
    }
}
