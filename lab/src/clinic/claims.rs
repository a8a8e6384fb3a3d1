//! The clinic's part of the claims register: every quantitative or ordinal sentence the
//! chapter writes about its clinic, with the line it stands on, checked on one run as PASS
//! or FAIL with our figure, run on the chapter's own table where the sentence is about the
//! table ("the book against itself", the table's claims in `table_claims`), and
//! aggregated over seeds.
//!
//! Where a sentence admits two readings, both are claims, each naming its reading. Figures
//! are typed once as [`Book`] values (see `book`).

use alloc::vec::Vec;

use super::book::{Book, Column, Figure};
use super::rows::ClinicRow;
use super::run::ClinicResult;
use super::table_claims::{
    cell_claims, min_over, nll_best_ece_ratio, table_claims, ChapterTable, Table,
};
use super::verdict::ClaimKind;
use inloop_core::N_BINS;

/// Steps of EM's mean log-likelihood smaller than this in magnitude are floating-point
/// rounding of the mean over thousands of readings, not decreases.
pub const EM_ROUNDING: f64 = 1e-12;

/// How close to the true sensor's ECE "calibrated" means for the learned model (fixed
/// before any model was trained).
pub const LEARNED_ECE_MARGIN: f64 = 0.01;

/// Two optimal widths are "different" (Exercise 5) when they differ by more than the
/// Clinic slider's step, 0.5 cm (chosen before any result).
pub const WIDTH_RESOLUTION: f64 = 0.005;

/// One quantitative claim of the chapter, checked against one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// Stable identifier.
    pub id: &'static str,
    /// The line of the chapter (`../shared/seed/`) the claim stands on (0: none, for a
    /// claim of the project's own).
    pub line: u32,
    /// Whether its verdict is the chapter's, the project's, or a definitional check.
    pub kind: ClaimKind,
    /// The claim, in our words.
    pub text: &'static str,
    /// Which reading of the sentence this claim tests, when it admits more than one.
    pub reading: &'static str,
    /// What the chapter says (its figure and the relation to it).
    pub book: Book,
    /// Our figure for it.
    pub ours: f64,
    /// Whether it holds in this run.
    pub pass: bool,
    /// The claim's figure recomputed from the chapter's own numbers, where the chapter
    /// derives it from them (`None` where it prints the figure itself, or nothing to derive
    /// it from).
    pub book_itself: Option<f64>,
}

impl Claim {
    /// Whether the chapter's own numbers bear out its sentence (`None` if not applicable):
    /// the same one-draw rule as ours ([`Book::holds`]; a flat figure the text derives from
    /// its own table must print as the table gives it). A FAIL is an erratum of the
    /// chapter whatever our engine computes.
    pub fn book_itself_holds(&self) -> Option<bool> {
        self.book_itself.map(|v| self.book.holds(v))
    }
}

/// A claim's description, apart from any run: computed on a run by [`ClaimSpec::on`].
pub(crate) struct ClaimSpec {
    id: &'static str,
    line: u32,
    kind: ClaimKind,
    text: &'static str,
    reading: &'static str,
    book: Book,
}

impl ClaimSpec {
    pub(crate) const fn new(
        id: &'static str,
        line: u32,
        text: &'static str,
        book: Book,
    ) -> ClaimSpec {
        ClaimSpec {
            id,
            line,
            kind: ClaimKind::Chapter,
            text,
            reading: "",
            book,
        }
    }

    /// The same claim as an echo, identity or constant: a test, not a verdict.
    pub(crate) const fn definitional(self) -> ClaimSpec {
        ClaimSpec {
            kind: ClaimKind::Definitional,
            ..self
        }
    }

    /// The same claim as the project's own (no chapter line).
    pub(crate) const fn project(self) -> ClaimSpec {
        ClaimSpec {
            kind: ClaimKind::Project,
            line: 0,
            ..self
        }
    }

    pub(crate) const fn reading(self, reading: &'static str) -> ClaimSpec {
        ClaimSpec { reading, ..self }
    }

    /// The claim judged at `ours`, with no book-itself figure.
    pub(crate) fn on(&self, ours: f64) -> Claim {
        self.on_both(ours, None)
    }

    pub(crate) fn on_both(&self, ours: f64, book_itself: Option<f64>) -> Claim {
        Claim {
            id: self.id,
            line: self.line,
            kind: self.kind,
            text: self.text,
            reading: self.reading,
            book: self.book,
            ours,
            pass: self.book.holds(ours),
            book_itself,
        }
    }
}

pub(super) const ZERO: Figure = Figure::new("0");

// Figures of line 39 that more than one claim reads.
const LL_START: Figure = Figure::new("-0.923");
const LL_END: Figure = Figure::new("-0.224");
const EM_ECE: Figure = Figure::new("0.029");
const TRUE_ECE: Figure = Figure::new("0.021");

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

/// The chapter's quantitative claims about its clinic, checked on `r`, in the chapter's
/// order: the opening slider (lines 27-31), EM (39-41), the instrument (97-132), the
/// temperature (200), the table (751-756) and what the chapter reads from it (760-764),
/// and Exercises 5 and 6.
pub fn chapter_claims(r: &ClinicResult) -> Vec<Claim> {
    let mut out = opening_claims(r);
    out.extend(em_claims(r));
    out.extend(instrument_claims(r));
    out.extend(cell_claims(r));
    out.extend(table_claims(r));
    out.extend(exercise_claims(r));
    out
}

/// Lines 27-31, the opening slider: the hand-tuned model's ECE, chi2, intervals, PIT
/// shape and detectability, and the sweep from 1 to 11 cm.
fn opening_claims(r: &ClinicResult) -> Vec<Claim> {
    let hand = &r.row(ClinicRow::HandTuned).eval;
    let report = &hand.report;
    let hist = &report.pit_histogram;
    let ends = 0.5 * (hist[0] + hist[N_BINS - 1]) as f64;
    let middle = hist[5..10].iter().sum::<usize>() as f64 / 5.0;
    let above_diagonal = report
        .bins
        .iter()
        .map(|b| b.empirical - b.nominal)
        .fold(f64::NEG_INFINITY, f64::max);
    let at = |sigma: f64| {
        r.sweep_points
            .iter()
            .find(|p| (p.sigma_hit - sigma).abs() < 1e-12)
    };
    let (s1, s3, s11) = (at(0.01), at(0.03), at(0.11));
    let both = |f: fn(&super::SweepPoint, &super::SweepPoint) -> f64| match (s1, s11) {
        (Some(a), Some(b)) => f(a, b),
        _ => f64::NAN,
    };
    let thirty = Figure::new("0.30");
    alloc::vec![
        ClaimSpec::new(
            "hand_ece",
            27,
            "hand-tuned ECE at sigma_hit = 5 cm",
            Book::Stated(Figure::new("0.107"))
        )
        .on(report.ece),
        ClaimSpec::new(
            "hand_chi2",
            27,
            "hand-tuned PIT chi2 on 14 d.o.f.",
            Book::Over(Figure::new("1400")),
        )
        .on(report.pit_chi2),
        ClaimSpec::new(
            "hand_half_interval",
            27,
            "coverage of the hand-tuned model's central 50% interval",
            Book::NearerThan(thirty, Figure::new("0.50")),
        )
        .reading("closer to 30% than to 50%")
        .on(r.hand_tuned_half_coverage),
        ClaimSpec::new(
            "hand_half_interval_about",
            27,
            "coverage of the hand-tuned model's central 50% interval",
            Book::Band(thirty, 0.25, 0.35),
        )
        .reading("a 30% interval: a coverage within 5 points, as every coverage here (20% of a coverage is a 12-point band)")
        .on(r.hand_tuned_half_coverage),
        ClaimSpec::new(
            "hand_below_diagonal",
            27,
            "the reliability curve sags below the diagonal: its largest excess over it",
            Book::Below(ZERO),
        )
        .reading("at every claimed level b/B")
        .on(above_diagonal),
        ClaimSpec::new(
            "hand_central_below",
            27,
            "the hand-tuned model's quoted intervals catch fewer readings than advertised: largest excess of central-interval coverage over nominal",
            Book::Below(ZERO),
        )
        .reading("central intervals, at every level b/15")
        .on(r.probes.hand_central_excess),
        ClaimSpec::new(
            "hand_detectable",
            27,
            "readings needed for 95% of blocks to reject a flat PIT at the 5% level",
            Book::AtMost(Figure::new("100").unit("readings")),
        )
        .on(r.probes.detectable_from()),
        ClaimSpec::new(
            "hand_pit_u",
            29,
            "the hand-tuned PIT histogram is a U: end bins over the middle five",
            Book::Above(Figure::new("1")),
        )
        .on(ends / middle),
        ClaimSpec::new(
            "sweep_3cm_one_particle",
            31,
            "ESS of a 150-particle cloud at sigma_hit = 3 cm (particles)",
            Book::Band(Figure::new("1"), 1.0, 1.5),
        )
        .reading("mean over the twelve clouds; nearer one particle than two, since ESS cannot fall below one (20% would be [1, 1.2])")
        .on(s3.map_or(f64::NAN, |p| p.ess_particles)),
        ClaimSpec::new(
            "sweep_3cm_one_particle_median",
            31,
            "ESS of a 150-particle cloud at sigma_hit = 3 cm (particles)",
            Book::Band(Figure::new("1"), 1.0, 1.5),
        )
        .reading("median over the twelve clouds; the same band")
        .on(s3.map_or(f64::NAN, |p| p.ess_particles_median)),
        ClaimSpec::new(
            "sweep_ess_collapses",
            31,
            "ESS at 1 cm relative to 11 cm",
            Book::Below(Figure::new("1")),
        )
        .reading("at 1 cm, the slider's narrow end")
        .on(both(|a, b| a.ess_percent / b.ess_percent)),
        ClaimSpec::new(
            "sweep_ess_collapses_3cm",
            31,
            "ESS at 3 cm relative to 11 cm",
            Book::Below(Figure::new("1")),
        )
        .reading("at the chapter's own 3 cm")
        .on(match (s3, s11) {
            (Some(a), Some(b)) => a.ess_percent / b.ess_percent,
            _ => f64::NAN,
        }),
        ClaimSpec::new(
            "sweep_error_rises",
            31,
            "posterior error at 1 cm minus at 11 cm (m)",
            Book::Above(ZERO),
        )
        .on(both(|a, b| a.posterior_error - b.posterior_error)),
    ]
}

/// Lines 39-41, "Learning, 1999 style": EM's trace, its fitted parameters and its ECE.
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
    let em_ece = r.row(ClinicRow::Em).eval.report.ece;
    let true_ece = r.row(ClinicRow::TrueSensor).eval.report.ece;
    let true_sigma = r.row(ClinicRow::TrueSensor).eval.claimed_sigma_hit;
    alloc::vec![
        ClaimSpec::new(
            "em_ll_start",
            39,
            "EM mean log-likelihood at the hand-tuned start (nats/beam)",
            Book::Stated(LL_START),
        )
        .reading("the level")
        .on(ll_start),
        ClaimSpec::new(
            "em_ll_end",
            39,
            "EM mean log-likelihood after 40 iterations",
            Book::Stated(LL_END),
        )
        .reading("the level")
        .on(ll_end),
        ClaimSpec::new(
            "em_ll_gain",
            39,
            "EM's gain in mean log-likelihood over the 40 iterations (nats/beam)",
            Book::Stated(Figure::new("0.699").note("(-0.224 - -0.923)")),
        )
        .reading("the gain, which carries no unit convention")
        .on_both(ll_end - ll_start, Some(LL_END.value() - LL_START.value())),
        ClaimSpec::new(
            "em_monotone",
            39,
            "EM's mean log-likelihood never decreases (smallest step; > -1e-12 is rounding)",
            Book::AtLeastUpTo(ZERO, EM_ROUNDING),
        )
        .on(min_step),
        ClaimSpec::new(
            "em_sigma_hit",
            39,
            "EM moves sigma_hit from 0.050 m to",
            Book::Stated(Figure::new("0.112").unit("m")),
        )
        .on(fitted.sigma_hit()),
        ClaimSpec::new(
            "em_sigma_truth",
            39,
            "EM's sigma_hit is essentially the truth: over the true 0.110 m",
            Book::about("1"),
        )
        .reading("\"essentially\", read as about: within 20%")
        .on_both(
            fitted.sigma_hit() / true_sigma,
            Some(
                ChapterTable.cell(ClinicRow::Em, Column::SigmaHit)
                    / ChapterTable.cell(ClinicRow::TrueSensor, Column::SigmaHit)
            ),
        ),
        ClaimSpec::new("em_ece", 39, "EM ECE", Book::Stated(EM_ECE)).on(em_ece),
        ClaimSpec::new("true_ece", 39, "true sensor ECE", Book::Stated(TRUE_ECE)).on(true_ece),
        ClaimSpec::new(
            "em_miscalibrated",
            39,
            "EM ECE exceeds the true sensor's (difference)",
            Book::Above(ZERO),
        )
        .on_both(em_ece - true_ece, Some(EM_ECE.value() - TRUE_ECE.value())),
        ClaimSpec::new(
            "em_z_short_zero",
            41,
            "EM leaves z_short at exactly 0 (zero-weight trap)",
            Book::Exactly(ZERO),
        )
        .on(fitted.z_short()),
        ClaimSpec::new(
            "em_z_rand",
            41,
            "EM inflates z_rand from 0.05 to",
            Book::Stated(Figure::new("0.142")),
        )
        .on(fitted.z_rand()),
    ]
}

/// Lines 97-200: the instrument's own claims, measured on this run's readings.
fn instrument_claims(r: &ClinicResult) -> Vec<Claim> {
    let p = &r.probes;
    let truth = &r.row(ClinicRow::TrueSensor).eval.report;
    let expected = truth.n as f64 / N_BINS as f64;
    let sd = libm::sqrt(expected);
    let plain_last = p.true_plain_pit.pit_histogram[N_BINS - 1] as f64;
    alloc::vec![
        ClaimSpec::new(
            "unit_shift",
            97,
            "metres to centimetres shifts the hand-tuned model's NLL by",
            Book::Printed(Figure::new("4.605170").note("(ln 100)")),
        )
        .reading("every reading, the max-range atom's included")
        .on(p.unit_shift),
        ClaimSpec::new(
            "plain_pit_piles",
            110,
            "the true sensor's plain PIT piles up at v = 1: share of readings exactly there",
            Book::Above(ZERO),
        )
        .reading("the pile itself")
        .on(p.true_plain_pit_at_one),
        ClaimSpec::new(
            "plain_pit_piles_in_histogram",
            110,
            "the true sensor's plain PIT piles up at v = 1: last bin's excess (standard deviations)",
            Book::Above(Figure::new("3")),
        )
        .reading("as the 15-bin histogram shows it")
        .on((plain_last - expected) / sd),
        ClaimSpec::new(
            "randomized_pit_flat",
            110,
            "the true sensor's randomized PIT is flat: chi2 p-value (rejected below 0.05)",
            Book::AtLeast(Figure::new("0.05")),
        )
        .on(truth.pit_p_value()),
        ClaimSpec::new(
            "nll_ece_disagree",
            132,
            "a model can win one score and lose the other: ECE of the NLL-best fitted row over the lowest fitted ECE",
            Book::Above(Figure::new("1")),
        )
        .on_both(nll_best_ece_ratio(r), Some(nll_best_ece_ratio(&ChapterTable))),
        ClaimSpec::new(
            "overconfident_widens_s",
            186,
            "an overconfident model widens s: the spread of the particles' log-likelihoods, hand-tuned over the true sensor's",
            Book::Above(Figure::new("1")),
        )
        .on(p.log_likelihood_spread.0 / p.log_likelihood_spread.1),
        ClaimSpec::new(
            "temperature_keeps_order",
            200,
            "a temperature does not reorder hypotheses: share of particle pairs it reverses",
            Book::Exactly(ZERO),
        )
        .reading("for the beam mixture of the table (the chapter argues it for a Gaussian)")
        .on(p.temperature_reorders),
    ]
}

/// Exercises 5 and 6 on this run: the two optimal widths, the likelihood field's grade.
fn exercise_claims(r: &ClinicResult) -> Vec<Claim> {
    let hand = r.config.hand_tuned.sigma_hit();
    let nll_width = hand * r.best_width.scale;
    let ece_width = hand * r.probes.best_ece_width.scale;
    let lf = &r.likelihood_field.report;
    let expected = lf.n as f64 / N_BINS as f64;
    let sd = libm::sqrt(expected);
    let excess = |bin: usize| (lf.pit_histogram[bin] as f64 - expected) / sd;
    alloc::vec![
        ClaimSpec::new(
            "ex5_optima_differ",
            798,
            "the NLL-optimal and ECE-optimal widths differ (m; more than the slider's 0.005 m)",
            Book::Above(Figure::new("0.005").unit("m")),
        )
        .on((ece_width - nll_width).abs()),
        ClaimSpec::new(
            "ex6_lf_miscalibrated",
            802,
            "the likelihood field is not calibrated: PIT chi2 p-value (rejected below 0.05)",
            Book::Below(Figure::new("0.05")),
        )
        .on(lf.pit_p_value()),
        ClaimSpec::new(
            "ex6_bulge_short",
            802,
            "its PIT bulges at 0 (unmapped obstacles): first bin's excess (standard deviations)",
            Book::Above(Figure::new("3")),
        )
        .on(excess(0)),
        ClaimSpec::new(
            "ex6_bulge_max",
            802,
            "its PIT bulges at 1 (max-range beams): last bin's excess (standard deviations)",
            Book::Above(Figure::new("3")),
        )
        .reading("against the uniform histogram's count per bin")
        .on(excess(N_BINS - 1)),
        ClaimSpec::new(
            "ex6_bulge_max_relative",
            802,
            "its PIT bulges at 1 (max-range beams): last bin's excess over the median of the middle bins (standard deviations)",
            Book::Above(Figure::new("3")),
        )
        .reading("against the histogram's own level away from its ends, which the bulge at 0 lowers for every bin alike")
        .on(relative_excess(&lf.pit_histogram, N_BINS - 1)),
    ]
}

/// Bin `bin`'s excess over the median count of the bins strictly between the first and
/// the last, in Poisson standard deviations of that median.
fn relative_excess(histogram: &[usize], bin: usize) -> f64 {
    let n = histogram.len();
    if n < 3 {
        return f64::NAN;
    }
    let mut middle: Vec<usize> = histogram[1..n - 1].to_vec();
    middle.sort_unstable();
    let m = middle.len();
    let median = if m % 2 == 1 {
        middle[m / 2] as f64
    } else {
        0.5 * (middle[m / 2 - 1] + middle[m / 2]) as f64
    };
    if median <= 0.0 {
        return f64::NAN;
    }
    (histogram[bin] as f64 - median) / libm::sqrt(median)
}

/// The learned model's claims: the chapter's closing point (line 764: the largest
/// improvement comes from the model family, so the learned NLL is below EM's), and that it
/// beats every constant-parameter row while staying calibrated.
pub fn learned_claims(r: &ClinicResult) -> Vec<Claim> {
    use ClinicRow::*;
    let constant = [HandTuned, Em, BestNllWidth, TemperatureNll, TemperatureEce];
    let best_constant = min_over(r, &constant, None, Column::Nll);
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
        out.push(
            ClaimSpec::new(
                beats_em,
                0,
                "the learned model's NLL is below EM's (margin)",
                Book::Below(ZERO),
            )
            .project()
            .on(r.cell(row, Column::Nll) - r.cell(Em, Column::Nll)),
        );
        out.push(
            ClaimSpec::new(
                beats_constant,
                0,
                "the learned model's NLL is below every constant-parameter row's (margin)",
                Book::Below(ZERO),
            )
            .project()
            .on(r.cell(row, Column::Nll) - best_constant),
        );
        out.push(
            ClaimSpec::new(
                calibrated,
                0,
                "the learned model's ECE minus the true sensor's",
                Book::AtMost(Figure::new("0.01")),
            )
            .project()
            .on(r.cell(row, Column::Ece) - r.cell(TrueSensor, Column::Ece)),
        );
    }
    out
}
