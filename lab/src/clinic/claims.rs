//! The claims report: every quantitative claim the chapter makes about the clinic,
//! checked on one run as PASS or FAIL with our figure, and aggregated over seeds.

use alloc::vec::Vec;

use alloc::string::String;

use super::{run_clinic, ClinicConfig, ClinicResult, ClinicRow, RowEval, SweepPoint};
use inloop_core::error::{Result, ResultExt};

/// Relative tolerance for a claim the chapter states as "about X": |ours - X| <= 20% of |X|.
pub const ABOUT_REL_TOL: f64 = 0.20;

/// Steps of EM's mean log-likelihood smaller than this in magnitude are floating-point
/// rounding of the mean over thousands of readings, not decreases.
pub const EM_ROUNDING: f64 = 1e-12;

/// How close to the true sensor's ECE "calibrated" means for the learned model (fixed
/// before any model was trained).
pub const LEARNED_ECE_MARGIN: f64 = 0.01;

/// What the chapter says about a quantity, typed once: the figure as the chapter prints
/// it, and the relation our figure must bear to it. It renders the "book" column and
/// judges the result, so the two cannot drift apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Book {
    /// "about X": within [`ABOUT_REL_TOL`] of X.
    About(Figure),
    /// "over X": strictly above X.
    Over(Figure),
    /// "> X".
    Above(Figure),
    /// "< X".
    Below(Figure),
    /// ">= X".
    AtLeast(Figure),
    /// ">= X", allowing a shortfall of at most the given rounding (a sum's last bits).
    AtLeastUpTo(Figure, f64),
    /// "<= X".
    AtMost(Figure),
    /// "X exactly".
    Exactly(Figure),
    /// "about X", read as: nearer to X than to Y.
    NearerThan(Figure, Figure),
}

/// A number as the chapter prints it (`"0.107"`, `"1/3"`, `"-0.923"`), with the unit and
/// the aside that follow it in the book column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Figure {
    /// The digits as printed: a decimal or a fraction `a/b`.
    pub printed: &'static str,
    /// A unit after the number (`"m"`, `"nats"`), or empty.
    pub unit: &'static str,
    /// An aside after the number (`"(60% larger)"`), or empty.
    pub note: &'static str,
}

impl Figure {
    /// The figure `printed`, with no unit or aside.
    pub const fn new(printed: &'static str) -> Figure {
        Figure {
            printed,
            unit: "",
            note: "",
        }
    }

    /// The same figure followed by `unit`.
    pub const fn unit(self, unit: &'static str) -> Figure {
        Figure { unit, ..self }
    }

    /// The same figure followed by `note`.
    pub const fn note(self, note: &'static str) -> Figure {
        Figure { note, ..self }
    }

    /// Its value: the decimal, or the quotient of a fraction; NaN if it is neither (a test
    /// parses every figure of the register).
    pub fn value(&self) -> f64 {
        let parse = |text: &str| text.trim().parse::<f64>().unwrap_or(f64::NAN);
        match self.printed.split_once('/') {
            Some((a, b)) => parse(a) / parse(b),
            None => parse(self.printed),
        }
    }

    fn render(&self) -> String {
        let mut text = String::from(self.printed);
        for part in [self.unit, self.note] {
            if !part.is_empty() {
                text.push(' ');
                text.push_str(part);
            }
        }
        text
    }
}

impl Book {
    /// "about X".
    pub const fn about(printed: &'static str) -> Book {
        Book::About(Figure::new(printed))
    }

    /// The book column's text (also its `Display`).
    pub fn text(&self) -> String {
        let (prefix, figure, suffix) = match self {
            Book::About(f) | Book::NearerThan(f, _) => ("about ", f, ""),
            Book::Over(f) => ("over ", f, ""),
            Book::Above(f) => ("> ", f, ""),
            Book::Below(f) => ("< ", f, ""),
            Book::AtLeast(f) | Book::AtLeastUpTo(f, _) => (">= ", f, ""),
            Book::AtMost(f) => ("<= ", f, ""),
            Book::Exactly(f) => ("", f, " exactly"),
        };
        alloc::format!("{prefix}{}{suffix}", figure.render())
    }

    /// Whether `ours` bears the stated relation to the chapter's figure (never for a
    /// non-finite figure of ours).
    pub fn holds(&self, ours: f64) -> bool {
        let holds = match self {
            Book::About(f) => {
                let book = f.value();
                (ours - book).abs() <= ABOUT_REL_TOL * book.abs()
            }
            Book::Over(f) | Book::Above(f) => ours > f.value(),
            Book::Below(f) => ours < f.value(),
            Book::AtLeast(f) => ours >= f.value(),
            Book::AtLeastUpTo(f, rounding) => ours >= f.value() - rounding,
            Book::AtMost(f) => ours <= f.value(),
            Book::Exactly(f) => ours == f.value(),
            Book::NearerThan(near, far) => (ours - near.value()).abs() < (ours - far.value()).abs(),
        };
        holds && ours.is_finite()
    }
}

impl core::fmt::Display for Book {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.pad(&self.text())
    }
}

/// One quantitative claim of the chapter, checked against one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// Stable identifier.
    pub id: &'static str,
    /// The claim, in our words.
    pub text: &'static str,
    /// What the chapter says (its figure and the relation to it).
    pub book: Book,
    /// Our figure for it.
    pub ours: f64,
    /// Whether it holds in this run.
    pub pass: bool,
}

impl Claim {
    /// The claim `id` with our figure `ours`, judged against `book`.
    pub fn judge(id: &'static str, text: &'static str, book: Book, ours: f64) -> Claim {
        Claim {
            id,
            text,
            book,
            ours,
            pass: book.holds(ours),
        }
    }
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

const ZERO: Figure = Figure::new("0");

/// The learned model's claims: the chapter's closing point (the largest improvement comes
/// from the model family: the learned NLL is below EM's), and that it beats every
/// constant-parameter row while staying calibrated.
pub fn learned_claims(r: &ClinicResult) -> Vec<Claim> {
    use ClinicRow::*;
    let t = Table(r);
    let constant = [HandTuned, Em, BestNllWidth, TemperatureNll, TemperatureEce];
    let best_constant = t.min_over(&constant, None, nll);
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
    let mut out = Vec::new();
    for (row, [beats_em, beats_constant, calibrated]) in ids {
        out.push(Claim::judge(
            beats_em,
            "the learned model's NLL is below EM's (margin): the family matters most",
            Book::Below(ZERO),
            t.get(row, nll) - t.get(Em, nll),
        ));
        out.push(Claim::judge(
            beats_constant,
            "the learned model's NLL is below every constant-parameter row's (margin)",
            Book::Below(ZERO),
            t.get(row, nll) - best_constant,
        ));
        out.push(Claim::judge(
            calibrated,
            "the learned model's ECE minus the true sensor's",
            Book::AtMost(Figure::new("0.01")),
            t.get(row, ece) - t.get(TrueSensor, ece),
        ));
    }
    debug_assert!(Figure::new("0.01").value() == LEARNED_ECE_MARGIN);
    out
}

/// The rows of one run, read by row and metric.
struct Table<'a>(&'a ClinicResult);

/// The chapter's fitted rows (EM, the width-only fit, the two temperatures).
const FITTED: [ClinicRow; 4] = [
    ClinicRow::Em,
    ClinicRow::BestNllWidth,
    ClinicRow::TemperatureNll,
    ClinicRow::TemperatureEce,
];

fn nll(v: &RowEval) -> f64 {
    v.report.mean_nll
}
fn ece(v: &RowEval) -> f64 {
    v.report.ece
}
fn ess(v: &RowEval) -> f64 {
    v.ess_percent
}
fn err(v: &RowEval) -> f64 {
    v.posterior_error
}

impl Table<'_> {
    fn get(&self, row: ClinicRow, metric: fn(&RowEval) -> f64) -> f64 {
        metric(&self.0.row(row).eval)
    }

    /// The smallest `metric` over `rows`, leaving out `except`.
    fn min_over(
        &self,
        rows: &[ClinicRow],
        except: Option<ClinicRow>,
        metric: fn(&RowEval) -> f64,
    ) -> f64 {
        rows.iter()
            .filter(|&&o| Some(o) != except)
            .map(|&o| self.get(o, metric))
            .fold(f64::INFINITY, f64::min)
    }

    /// The largest `metric` over `rows`, leaving out `except`.
    fn max_over(
        &self,
        rows: &[ClinicRow],
        except: Option<ClinicRow>,
        metric: fn(&RowEval) -> f64,
    ) -> f64 {
        rows.iter()
            .filter(|&&o| Some(o) != except)
            .map(|&o| self.get(o, metric))
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// The chapter's quantitative claims about its clinic, checked on `r`, in the chapter's
/// order: the opening slider's hand-tuned model, EM, the table, the temperature fit and
/// the opening sweep.
pub fn chapter_claims(r: &ClinicResult) -> Vec<Claim> {
    let mut out = hand_tuned_claims(r);
    out.extend(em_claims(r));
    out.extend(table_claims(r));
    out.extend(temperature_claims(r));
    out.extend(sweep_claims(r));
    out
}

/// "The problem": the hand-tuned model's ECE, chi2 and half interval.
fn hand_tuned_claims(r: &ClinicResult) -> Vec<Claim> {
    let hand = &r.row(ClinicRow::HandTuned).eval;
    alloc::vec![
        Claim::judge(
            "hand_ece",
            "hand-tuned ECE at sigma_hit = 5 cm",
            Book::about("0.107"),
            hand.report.ece,
        ),
        Claim::judge(
            "hand_chi2",
            "hand-tuned PIT chi2 on 14 d.o.f.",
            Book::Over(Figure::new("1400")),
            hand.report.pit_chi2,
        ),
        Claim::judge(
            "hand_half_interval",
            "hand-tuned 50% interval covers closer to 30% than to 50%",
            Book::NearerThan(Figure::new("0.30"), Figure::new("0.50")),
            r.hand_tuned_half_coverage,
        ),
    ]
}

/// "Learning, 1999 style": EM's trace, its fitted parameters and its ECE.
fn em_claims(r: &ClinicResult) -> Vec<Claim> {
    let trace = &r.em.mean_log_likelihood;
    let ll_start = trace.first().copied().unwrap_or(f64::NAN);
    let ll_end = trace.last().copied().unwrap_or(f64::NAN);
    // A step of -1e-16 at convergence is the rounding of a 4000-term sum, not a decrease.
    let min_step = trace
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    let fitted = r.em.model;
    alloc::vec![
        Claim::judge(
            "em_ll_start",
            "EM mean log-likelihood at the hand-tuned start (nats/beam)",
            Book::about("-0.923"),
            ll_start,
        ),
        Claim::judge(
            "em_ll_end",
            "EM mean log-likelihood after 40 iterations",
            Book::about("-0.224"),
            ll_end,
        ),
        Claim::judge(
            "em_monotone",
            "EM's mean log-likelihood never decreases (smallest step; > -1e-12 is rounding)",
            Book::AtLeastUpTo(ZERO, EM_ROUNDING),
            min_step,
        ),
        Claim::judge(
            "em_sigma_hit",
            "EM moves sigma_hit from 0.050 m to",
            Book::About(Figure::new("0.112").unit("m")),
            fitted.sigma_hit(),
        ),
        Claim::judge(
            "em_z_rand",
            "EM inflates z_rand from 0.05 to",
            Book::about("0.142"),
            fitted.z_rand(),
        ),
        Claim::judge(
            "em_z_short_zero",
            "EM leaves z_short at exactly 0 (zero-weight trap)",
            Book::Exactly(ZERO),
            fitted.z_short(),
        ),
        Claim::judge(
            "em_ece",
            "EM ECE",
            Book::about("0.029"),
            r.row(ClinicRow::Em).eval.report.ece,
        ),
    ]
}
/// "Putting it together": the table's rows against each other.
fn table_claims(r: &ClinicResult) -> Vec<Claim> {
    use ClinicRow::*;
    let t = Table(r);
    let cal = TemperatureEce;
    let chapter_rows: Vec<ClinicRow> = ClinicRow::ALL
        .iter()
        .copied()
        .filter(|&o| o != TrueSensor && o.book().is_some())
        .collect();
    // The chapter's "a third of the correction": the error the scan removed, as a fraction
    // of the prior error (its own figures: (0.424 - 0.292) / 0.424 = 0.31).
    let correction = (r.prior_error - t.get(HandTuned, err)) / r.prior_error;
    alloc::vec![
        Claim::judge("true_ece", "true sensor ECE", Book::about("0.021"), t.get(TrueSensor, ece)),
        Claim::judge(
            "em_miscalibrated",
            "EM ECE exceeds the true sensor's (difference)",
            Book::Above(ZERO),
            t.get(Em, ece) - t.get(TrueSensor, ece),
        ),
        Claim::judge(
            "em_best_nll",
            "EM has the lowest NLL of the fitted rows (margin)",
            Book::Below(ZERO),
            t.get(Em, nll) - t.min_over(&FITTED, Some(Em), nll),
        ),
        Claim::judge(
            "cal_lowest_ece",
            "calibration-fitted temperature has the lowest ECE of the fitted rows (margin)",
            Book::Below(ZERO),
            t.get(cal, ece) - t.min_over(&FITTED, Some(cal), ece),
        ),
        Claim::judge(
            "cal_largest_ess",
            "calibration-fitted temperature has the largest ESS of the fitted rows (margin, %)",
            Book::Above(ZERO),
            t.get(cal, ess) - t.max_over(&FITTED, Some(cal), ess),
        ),
        Claim::judge(
            "cal_lowest_error",
            "calibration-fitted temperature has the lowest posterior error of the fitted rows (margin, m)",
            Book::Below(ZERO),
            t.get(cal, err) - t.min_over(&FITTED, Some(cal), err),
        ),
        Claim::judge(
            "nll_gap",
            "calibrated model's NLL is worse than EM's by",
            Book::About(Figure::new("0.09").unit("nats")),
            t.get(cal, nll) - t.get(Em, nll),
        ),
        Claim::judge(
            "cal_ess_gain",
            "calibrated model's ESS relative to EM's",
            Book::About(Figure::new("1.60").note("(60% larger)")),
            t.get(cal, ess) / t.get(Em, ess),
        ),
        Claim::judge(
            "cal_error_gain",
            "calibrated model's posterior error is lower than EM's by the fraction",
            Book::about("0.05"),
            1.0 - t.get(cal, err) / t.get(Em, err),
        ),
        Claim::judge(
            "true_lowest_nll",
            "the true sensor's NLL is the lowest of all rows (margin)",
            Book::Below(ZERO),
            t.get(TrueSensor, nll) - t.min_over(&chapter_rows, None, nll),
        ),
        Claim::judge(
            "hand_ece_ratio",
            "hand-tuned ECE over the largest fitted ECE",
            Book::about("4.5"),
            t.get(HandTuned, ece) / t.max_over(&FITTED, None, ece),
        ),
        Claim::judge(
            "hand_correction",
            "hand-tuned update removes this fraction of the prior error",
            Book::about("1/3"),
            correction,
        ),
        Claim::judge(
            "prior_error",
            "prior error of the clouds (m)",
            Book::about("0.424"),
            r.prior_error,
        ),
    ]
}

/// The fit_temperature box's cost: "~50 evaluations".
fn temperature_claims(r: &ClinicResult) -> Vec<Claim> {
    let evals = [r.temperature_nll.evaluations, r.temperature_ece.evaluations];
    let mean_evals = (evals[0] + evals[1]) as f64 / 2.0;
    alloc::vec![Claim::judge(
        "temp_evaluations",
        "objective evaluations per temperature fit",
        Book::about("50"),
        mean_evals,
    )]
}

/// The opening slider's sweep: ESS collapses and the error rises as the claim narrows.
fn sweep_claims(r: &ClinicResult) -> Vec<Claim> {
    let at = |sigma: f64| {
        r.sweep_points
            .iter()
            .find(|p| (p.sigma_hit - sigma).abs() < 1e-12)
    };
    let (s1, s3, s11) = (at(0.01), at(0.03), at(0.11));
    let both = |f: fn(&SweepPoint, &SweepPoint) -> f64| match (s1, s11) {
        (Some(a), Some(b)) => f(a, b),
        _ => f64::NAN,
    };
    alloc::vec![
        Claim::judge(
            "sweep_3cm_one_particle",
            "ESS of a 150-particle cloud at sigma_hit = 3 cm (particles)",
            Book::about("1"),
            s3.map_or(f64::NAN, |p| p.ess_particles),
        ),
        Claim::judge(
            "sweep_ess_collapses",
            "ESS at 1 cm relative to 11 cm",
            Book::Below(Figure::new("1")),
            both(|a, b| a.ess_percent / b.ess_percent),
        ),
        Claim::judge(
            "sweep_error_rises",
            "posterior error at 1 cm minus at 11 cm (m)",
            Book::Above(ZERO),
            both(|a, b| a.posterior_error - b.posterior_error),
        ),
    ]
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn book_figures_render_and_judge() {
        assert_eq!(Book::about("0.107").text(), "about 0.107");
        assert_eq!(
            Book::About(Figure::new("0.112").unit("m")).text(),
            "about 0.112 m"
        );
        assert_eq!(
            Book::About(Figure::new("1.60").note("(60% larger)")).text(),
            "about 1.60 (60% larger)"
        );
        assert_eq!(Book::Exactly(ZERO).text(), "0 exactly");
        assert_eq!(Book::Over(Figure::new("1400")).text(), "over 1400");
        assert!((Figure::new("1/3").value() - 1.0 / 3.0).abs() < 1e-16);
        assert!(Figure::new("x").value().is_nan());
        // 20% either side of the figure, and never for a NaN of ours.
        assert!(Book::about("0.1").holds(0.119) && !Book::about("0.1").holds(0.121));
        assert!(Book::about("-0.5").holds(-0.41) && !Book::about("-0.5").holds(-0.39));
        assert!(!Book::Below(ZERO).holds(f64::NAN));
        assert!(Book::AtLeastUpTo(ZERO, 1e-12).holds(-1e-16));
        assert!(!Book::AtLeastUpTo(ZERO, 1e-12).holds(-1e-9));
        let nearer = Book::NearerThan(Figure::new("0.30"), Figure::new("0.50"));
        assert!(nearer.holds(0.39) && !nearer.holds(0.41));
    }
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
