//! The claims report: every quantitative claim the chapter makes about the clinic,
//! checked on one run as PASS or FAIL with our figure, and aggregated over seeds.

use alloc::vec::Vec;

use super::{run_clinic, ClinicConfig, ClinicResult, ClinicRow, RowEval};
use inloop_core::error::{Result, ResultExt};

/// Relative tolerance for a claim the chapter states as "about X": |ours - X| <= 20% of |X|.
pub const ABOUT_REL_TOL: f64 = 0.20;

/// Steps of EM's mean log-likelihood smaller than this in magnitude are floating-point
/// rounding of the mean over thousands of readings, not decreases.
pub const EM_ROUNDING: f64 = 1e-12;

/// One quantitative claim of the chapter, checked against one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// Stable identifier.
    pub id: &'static str,
    /// The claim, in our words.
    pub text: &'static str,
    /// What the chapter says (its figure or its inequality).
    pub book: &'static str,
    /// Our figure for it.
    pub ours: f64,
    /// Whether it holds in this run.
    pub pass: bool,
}

fn about(ours: f64, book: f64) -> bool {
    (ours - book).abs() <= ABOUT_REL_TOL * book.abs()
}

/// Every claim checked on `r`: the chapter's own claims when `r` ran the chapter's sensor,
/// and the learned model's claims on every sensor.
pub fn claims(r: &ClinicResult) -> Vec<Claim> {
    let mut out = if r.config.is_book_sensor() {
        chapter_claims(r)
    } else {
        Vec::new()
    };
    out.extend(learned_claims(r));
    out
}

/// How close to the true sensor's ECE "calibrated" means for the learned model (fixed
/// before any model was trained).
pub const LEARNED_ECE_MARGIN: f64 = 0.01;

/// The learned model's claims: the chapter's closing point (the largest improvement comes
/// from the model family: the learned NLL is below EM's), and that it beats every
/// constant-parameter row while staying calibrated.
pub fn learned_claims(r: &ClinicResult) -> Vec<Claim> {
    use ClinicRow::*;
    let e = |row| &r.row(row).eval;
    let nll = |row| e(row).report.mean_nll;
    let constant = [HandTuned, Em, BestNllWidth, TemperatureNll, TemperatureEce];
    let best_constant = constant
        .iter()
        .map(|&o| nll(o))
        .fold(f64::INFINITY, f64::min);
    let mut out = Vec::new();
    let ids = [
        (
            Learned,
            [
                "learned_beats_em",
                "learned_beats_constant",
                "learned_calibrated",
            ],
        ),
        (
            LearnedTemperature,
            [
                "learned_temperature_beats_em",
                "learned_temperature_beats_constant",
                "learned_temperature_calibrated",
            ],
        ),
    ];
    for (row, [beats_em, beats_constant, calibrated]) in ids {
        let margin = nll(row) - nll(Em);
        out.push(Claim {
            id: beats_em,
            text: "the learned model's NLL is below EM's (margin): the family matters most",
            book: "< 0",
            ours: margin,
            pass: margin < 0.0,
        });
        let margin = nll(row) - best_constant;
        out.push(Claim {
            id: beats_constant,
            text: "the learned model's NLL is below every constant-parameter row's (margin)",
            book: "< 0",
            ours: margin,
            pass: margin < 0.0,
        });
        let gap = e(row).report.ece - e(TrueSensor).report.ece;
        out.push(Claim {
            id: calibrated,
            text: "the learned model's ECE minus the true sensor's",
            book: "<= 0.01",
            ours: gap,
            pass: gap <= LEARNED_ECE_MARGIN,
        });
    }
    out
}

/// The chapter's quantitative claims about its clinic, checked on `r`.
pub fn chapter_claims(r: &ClinicResult) -> Vec<Claim> {
    use ClinicRow::*;
    let e = |row| &r.row(row).eval;
    let fitted = [Em, BestNllWidth, TemperatureNll, TemperatureEce];
    let min_other = |row: ClinicRow, f: &dyn Fn(&RowEval) -> f64| {
        fitted
            .iter()
            .filter(|&&o| o != row)
            .map(|&o| f(e(o)))
            .fold(f64::INFINITY, f64::min)
    };
    let max_other = |row: ClinicRow, f: &dyn Fn(&RowEval) -> f64| {
        fitted
            .iter()
            .filter(|&&o| o != row)
            .map(|&o| f(e(o)))
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let nll = |v: &RowEval| v.report.mean_nll;
    let ece = |v: &RowEval| v.report.ece;
    let ess = |v: &RowEval| v.ess_percent;
    let err = |v: &RowEval| v.posterior_error;

    let hand = e(HandTuned);
    let emr = e(Em);
    let cal = e(TemperatureEce);
    let truth = e(TrueSensor);
    let trace = &r.em.mean_log_likelihood;
    let ll_start = trace.first().copied().unwrap_or(f64::NAN);
    let ll_end = trace.last().copied().unwrap_or(f64::NAN);
    let min_step = trace
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    let max_fitted_ece = fitted
        .iter()
        .map(|&o| ece(e(o)))
        .fold(f64::NEG_INFINITY, f64::max);
    let all_min_nll_other = ClinicRow::ALL
        .iter()
        .filter(|&&o| o != TrueSensor && o.book().is_some())
        .map(|&o| nll(e(o)))
        .fold(f64::INFINITY, f64::min);
    let evals = [r.temperature_nll.evaluations, r.temperature_ece.evaluations];
    let mean_evals = (evals[0] + evals[1]) as f64 / 2.0;
    let sweep_at = |sigma: f64| {
        r.sweep_points
            .iter()
            .find(|p| (p.sigma_hit - sigma).abs() < 1e-12)
    };
    let (s1, s3, s11) = (sweep_at(0.01), sweep_at(0.03), sweep_at(0.11));
    let nan = f64::NAN;
    // The chapter's "a third of the correction": the error the scan removed, as a fraction
    // of the prior error (its own figures: (0.424 - 0.292) / 0.424 = 0.31).
    let correction = (r.prior_error - hand.posterior_error) / r.prior_error;

    let mut out = Vec::new();
    let mut claim = |id, text, book, ours: f64, pass: bool| {
        out.push(Claim {
            id,
            text,
            book,
            ours,
            pass: pass && ours.is_finite(),
        })
    };
    claim(
        "hand_ece",
        "hand-tuned ECE at sigma_hit = 5 cm",
        "about 0.107",
        hand.report.ece,
        about(hand.report.ece, 0.107),
    );
    claim(
        "hand_chi2",
        "hand-tuned PIT chi2 on 14 d.o.f.",
        "over 1400",
        hand.report.pit_chi2,
        hand.report.pit_chi2 > 1400.0,
    );
    claim(
        "hand_half_interval",
        "hand-tuned 50% interval covers closer to 30% than to 50%",
        "about 0.30",
        r.hand_tuned_half_coverage,
        (r.hand_tuned_half_coverage - 0.30).abs() < (r.hand_tuned_half_coverage - 0.50).abs(),
    );
    claim(
        "em_ll_start",
        "EM mean log-likelihood at the hand-tuned start (nats/beam)",
        "about -0.923",
        ll_start,
        about(ll_start, -0.923),
    );
    claim(
        "em_ll_end",
        "EM mean log-likelihood after 40 iterations",
        "about -0.224",
        ll_end,
        about(ll_end, -0.224),
    );
    // A step of -1e-16 at convergence is the rounding of a 4000-term sum, not a decrease.
    claim(
        "em_monotone",
        "EM's mean log-likelihood never decreases (smallest step; > -1e-12 is rounding)",
        ">= 0",
        min_step,
        min_step >= -EM_ROUNDING,
    );
    claim(
        "em_sigma_hit",
        "EM moves sigma_hit from 0.050 m to",
        "about 0.112 m",
        r.em.model.sigma_hit(),
        about(r.em.model.sigma_hit(), 0.112),
    );
    claim(
        "em_z_rand",
        "EM inflates z_rand from 0.05 to",
        "about 0.142",
        r.em.model.z_rand(),
        about(r.em.model.z_rand(), 0.142),
    );
    claim(
        "em_z_short_zero",
        "EM leaves z_short at exactly 0 (zero-weight trap)",
        "0 exactly",
        r.em.model.z_short(),
        r.em.model.z_short() == 0.0,
    );
    claim(
        "em_ece",
        "EM ECE",
        "about 0.029",
        emr.report.ece,
        about(emr.report.ece, 0.029),
    );
    claim(
        "true_ece",
        "true sensor ECE",
        "about 0.021",
        truth.report.ece,
        about(truth.report.ece, 0.021),
    );
    claim(
        "em_miscalibrated",
        "EM ECE exceeds the true sensor's (difference)",
        "> 0",
        emr.report.ece - truth.report.ece,
        emr.report.ece > truth.report.ece,
    );
    claim(
        "em_best_nll",
        "EM has the lowest NLL of the fitted rows (margin)",
        "< 0",
        nll(emr) - min_other(Em, &nll),
        nll(emr) < min_other(Em, &nll),
    );
    claim(
        "cal_lowest_ece",
        "calibration-fitted temperature has the lowest ECE of the fitted rows (margin)",
        "< 0",
        ece(cal) - min_other(TemperatureEce, &ece),
        ece(cal) < min_other(TemperatureEce, &ece),
    );
    claim(
        "cal_largest_ess",
        "calibration-fitted temperature has the largest ESS of the fitted rows (margin, %)",
        "> 0",
        ess(cal) - max_other(TemperatureEce, &ess),
        ess(cal) > max_other(TemperatureEce, &ess),
    );
    claim("cal_lowest_error", "calibration-fitted temperature has the lowest posterior error of the fitted rows (margin, m)", "< 0", err(cal) - min_other(TemperatureEce, &err), err(cal) < min_other(TemperatureEce, &err));
    claim(
        "nll_gap",
        "calibrated model's NLL is worse than EM's by",
        "about 0.09 nats",
        nll(cal) - nll(emr),
        about(nll(cal) - nll(emr), 0.09),
    );
    claim(
        "cal_ess_gain",
        "calibrated model's ESS relative to EM's",
        "about 1.60 (60% larger)",
        ess(cal) / ess(emr),
        about(ess(cal) / ess(emr), 1.60),
    );
    claim(
        "cal_error_gain",
        "calibrated model's posterior error is lower than EM's by the fraction",
        "about 0.05",
        1.0 - err(cal) / err(emr),
        about(1.0 - err(cal) / err(emr), 0.05),
    );
    claim(
        "true_lowest_nll",
        "the true sensor's NLL is the lowest of all rows (margin)",
        "< 0",
        nll(truth) - all_min_nll_other,
        nll(truth) < all_min_nll_other,
    );
    claim(
        "hand_ece_ratio",
        "hand-tuned ECE over the largest fitted ECE",
        "about 4.5",
        ece(hand) / max_fitted_ece,
        about(ece(hand) / max_fitted_ece, 4.5),
    );
    claim(
        "hand_correction",
        "hand-tuned update removes this fraction of the prior error",
        "about 1/3",
        correction,
        about(correction, 1.0 / 3.0),
    );
    claim(
        "prior_error",
        "prior error of the clouds (m)",
        "about 0.424",
        r.prior_error,
        about(r.prior_error, 0.424),
    );
    claim(
        "temp_evaluations",
        "objective evaluations per temperature fit",
        "about 50",
        mean_evals,
        about(mean_evals, 50.0),
    );
    let ess3 = s3.map_or(nan, |p| p.ess_particles);
    claim(
        "sweep_3cm_one_particle",
        "ESS of a 150-particle cloud at sigma_hit = 3 cm (particles)",
        "about 1",
        ess3,
        about(ess3, 1.0),
    );
    let collapse = match (s1, s11) {
        (Some(a), Some(b)) => a.ess_percent / b.ess_percent,
        _ => nan,
    };
    claim(
        "sweep_ess_collapses",
        "ESS at 1 cm relative to 11 cm",
        "< 1",
        collapse,
        collapse < 1.0,
    );
    let rise = match (s1, s11) {
        (Some(a), Some(b)) => a.posterior_error - b.posterior_error,
        _ => nan,
    };
    claim(
        "sweep_error_rises",
        "posterior error at 1 cm minus at 11 cm (m)",
        "> 0",
        rise,
        rise > 0.0,
    );
    out
}

/// A claim's record over many seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct ClaimStats {
    /// The claim's identifier.
    pub id: &'static str,
    /// Mean of our figure over the seeds.
    pub mean: f64,
    /// Sample standard deviation of our figure.
    pub sd: f64,
    /// Seeds on which the claim holds.
    pub holds: usize,
    /// Seeds run.
    pub seeds: usize,
}

/// Aggregates `claims` over several runs (one per seed).
pub fn claim_stats(per_seed: &[Vec<Claim>]) -> Vec<ClaimStats> {
    let Some(first) = per_seed.first() else {
        return Vec::new();
    };
    first
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let values: Vec<f64> = per_seed.iter().map(|cs| cs[i].ours).collect();
            let n = values.len() as f64;
            let mean = values.iter().sum::<f64>() / n;
            let var = if values.len() > 1 {
                values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0)
            } else {
                0.0
            };
            ClaimStats {
                id: c.id,
                mean,
                sd: libm::sqrt(var),
                holds: per_seed.iter().filter(|cs| cs[i].pass).count(),
                seeds: per_seed.len(),
            }
        })
        .collect()
}

/// The seeds of the robustness check: 1 to `n`.
pub fn robustness_seeds(n: usize) -> Vec<u64> {
    (1..=n as u64).collect()
}

/// Runs the clinic on the robustness seeds 1 to `n` and aggregates every claim.
pub fn claims_over_seeds(config: &ClinicConfig, n: usize) -> Result<Vec<ClaimStats>> {
    let per_seed = robustness_seeds(n)
        .into_iter()
        .map(|seed| {
            run_clinic(&config.with_seed(seed))
                .map(|r| claims(&r))
                .context(|| alloc::format!("robustness seed {seed}"))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(claim_stats(&per_seed))
}
