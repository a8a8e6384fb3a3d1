//! The clinic's part of the claims register: every quantitative or ordinal sentence the
//! chapter writes about its clinic, with the line it stands on, checked on one run as PASS
//! or FAIL with our figure, run on the chapter's own table where the sentence is about the
//! table ("the book against itself"), and aggregated over seeds.
//!
//! Where a sentence admits two readings, both are claims, each naming its reading. Figures
//! are typed once as [`Book`] values (see `book`).

use alloc::vec::Vec;

use super::book::{book_row, Book, Column, Figure};
use super::rows::ClinicRow;
use super::run::ClinicResult;
use super::scene::median;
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

const ZERO: Figure = Figure::new("0");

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

/// The numbers a table claim reads: a cell of a row, and the clouds' prior error.
trait Table {
    fn cell(&self, row: ClinicRow, column: Column) -> f64;
    fn prior_error(&self) -> f64;
}

impl Table for ClinicResult {
    fn cell(&self, row: ClinicRow, column: Column) -> f64 {
        let e = &self.row(row).eval;
        match column {
            Column::SigmaHit => e.claimed_sigma_hit,
            Column::Nll => e.report.mean_nll,
            Column::Ece => e.report.ece,
            Column::EssPercent => e.ess_percent,
            Column::PosteriorError => e.posterior_error,
        }
    }
    fn prior_error(&self) -> f64 {
        self.prior_error
    }
}

/// The chapter's own table (lines 751-756) and prior error (line 762, "0.424 m").
struct ChapterTable;

impl Table for ChapterTable {
    fn cell(&self, row: ClinicRow, column: Column) -> f64 {
        book_row(row).map_or(f64::NAN, |b| b.get(column).value())
    }
    fn prior_error(&self) -> f64 {
        0.424
    }
}

/// The chapter's fitted rows (EM, the width-only fit, the two temperatures).
const FITTED: [ClinicRow; 4] = [
    ClinicRow::Em,
    ClinicRow::BestNllWidth,
    ClinicRow::TemperatureNll,
    ClinicRow::TemperatureEce,
];

/// The rows the chapter's table prints, the true sensor's included.
const CHAPTER_ROWS: [ClinicRow; 6] = [
    ClinicRow::HandTuned,
    ClinicRow::Em,
    ClinicRow::BestNllWidth,
    ClinicRow::TemperatureNll,
    ClinicRow::TemperatureEce,
    ClinicRow::TrueSensor,
];

fn extreme(
    t: &dyn Table,
    rows: &[ClinicRow],
    except: Option<ClinicRow>,
    column: Column,
    pick: fn(f64, f64) -> f64,
    start: f64,
) -> f64 {
    rows.iter()
        .filter(|&&o| Some(o) != except)
        .map(|&o| t.cell(o, column))
        .fold(start, pick)
}

fn min_over(t: &dyn Table, rows: &[ClinicRow], except: Option<ClinicRow>, c: Column) -> f64 {
    extreme(t, rows, except, c, f64::min, f64::INFINITY)
}

fn max_over(t: &dyn Table, rows: &[ClinicRow], except: Option<ClinicRow>, c: Column) -> f64 {
    extreme(t, rows, except, c, f64::max, f64::NEG_INFINITY)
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

/// The ECE of the fitted row with the lowest NLL over the lowest ECE of the fitted rows.
fn nll_best_ece_ratio(t: &dyn Table) -> f64 {
    let best_nll = FITTED
        .iter()
        .copied()
        .min_by(|&a, &b| t.cell(a, Column::Nll).total_cmp(&t.cell(b, Column::Nll)))
        .unwrap_or(ClinicRow::Em);
    t.cell(best_nll, Column::Ece) / min_over(t, &FITTED, None, Column::Ece)
}

/// Lines 751-756: every cell of the chapter's table, ours against its printed figure.
fn cell_claims(r: &ClinicResult) -> Vec<Claim> {
    let mut out = Vec::new();
    for row in CHAPTER_ROWS {
        let Some(book) = book_row(row) else { continue };
        for column in Column::ALL {
            let stated = Book::Stated(book.get(column));
            // The two rows whose claimed width is an input of the setup echo it.
            let echo = column == Column::SigmaHit
                && matches!(row, ClinicRow::HandTuned | ClinicRow::TrueSensor);
            out.push(Claim {
                id: cell_id(row, column),
                line: book.line,
                kind: if echo {
                    ClaimKind::Definitional
                } else {
                    ClaimKind::Chapter
                },
                text: "table cell",
                reading: "",
                book: stated,
                ours: r.cell(row, column),
                pass: stated.holds(r.cell(row, column)),
                book_itself: None,
            });
        }
    }
    out
}

/// The row and column of the table cell whose claim is `id` (none for other claims).
pub(crate) fn cell_of(id: &str) -> Option<(ClinicRow, Column)> {
    CHAPTER_ROWS.iter().find_map(|&row| {
        Column::ALL
            .iter()
            .find(|&&column| cell_id(row, column) == id)
            .map(|&column| (row, column))
    })
}

/// The id of a table cell's claim: `cell_<row>_<column>`.
fn cell_id(row: ClinicRow, column: Column) -> &'static str {
    macro_rules! ids {
        ($($row:ident => $r:literal),+ $(,)?) => {
            match (row, column) {
                $(
                    (ClinicRow::$row, Column::SigmaHit) => concat!("cell_", $r, "_sigma_hit"),
                    (ClinicRow::$row, Column::Nll) => concat!("cell_", $r, "_nll"),
                    (ClinicRow::$row, Column::Ece) => concat!("cell_", $r, "_ece"),
                    (ClinicRow::$row, Column::EssPercent) => concat!("cell_", $r, "_ess_percent"),
                    (ClinicRow::$row, Column::PosteriorError) => concat!("cell_", $r, "_posterior_error"),
                )+
                _ => "cell_learned",
            }
        };
    }
    ids!(
        HandTuned => "hand_tuned",
        Em => "em",
        BestNllWidth => "best_nll_width",
        TemperatureNll => "temperature_nll",
        TemperatureEce => "temperature_ece",
        TrueSensor => "true_sensor",
    )
}

/// A claim about the table, computed the same way on a run and on the chapter's table.
struct TableClaim {
    spec: ClaimSpec,
    value: fn(&dyn Table) -> f64,
}

/// Lines 760-764: what the chapter reads from its table, each sentence a claim computed on
/// our table and on the chapter's.
fn table_claims(r: &ClinicResult) -> Vec<Claim> {
    use ClinicRow::*;
    use Column::*;
    let list: [TableClaim; 19] = [
        TableClaim {
            spec: ClaimSpec::new(
                "em_best_nll",
                760,
                "EM wins the NLL column of the fitted rows (margin)",
                Book::Below(ZERO),
            ),
            value: |t| t.cell(Em, Nll) - min_over(t, &FITTED, Some(Em), Nll),
        },
        TableClaim {
            spec: ClaimSpec::new(
                "cal_widened",
                760,
                "the calibration-fitted row is widened: its sigma_hit over the NLL-fitted rows' (m)",
                Book::Above(ZERO),
            ),
            value: |t| {
                t.cell(TemperatureEce, SigmaHit)
                    - t.cell(BestNllWidth, SigmaHit).max(t.cell(TemperatureNll, SigmaHit))
            },
        },
        TableClaim {
            spec: ClaimSpec::new(
                "cal_lowest_ece",
                760,
                "the calibration-fitted row is the best calibrated of the fitted rows (margin)",
                Book::Below(ZERO),
            ),
            value: |t| t.cell(TemperatureEce, Ece) - min_over(t, &FITTED, Some(TemperatureEce), Ece),
        },
        TableClaim {
            spec: ClaimSpec::new(
                "cal_beats_em_error",
                760,
                "EM loses the posterior-error column to the calibration-fitted row (margin, m)",
                Book::Below(ZERO),
            ),
            value: |t| t.cell(TemperatureEce, PosteriorError) - t.cell(Em, PosteriorError),
        },
        TableClaim {
            spec: ClaimSpec::new(
                "cal_lowest_error",
                760,
                "the calibration-fitted row has the lowest posterior error of the fitted rows (margin, m)",
                Book::Below(ZERO),
            ),
            value: |t| {
                t.cell(TemperatureEce, PosteriorError)
                    - min_over(t, &FITTED, Some(TemperatureEce), PosteriorError)
            },
        },
        TableClaim {
            spec: ClaimSpec::new(
                "nll_gap",
                760,
                "the calibrated model's NLL is worse than EM's by",
                Book::Stated(Figure::new("0.09").unit("nats")),
            ),
            value: |t| t.cell(TemperatureEce, Nll) - t.cell(Em, Nll),
        },
        TableClaim {
            spec: ClaimSpec::new(
                "cal_largest_ess",
                760,
                "the calibration-fitted row has the largest ESS of the fitted rows (margin, %)",
                Book::Above(ZERO),
            ),
            value: |t| {
                t.cell(TemperatureEce, EssPercent)
                    - max_over(t, &FITTED, Some(TemperatureEce), EssPercent)
            },
        },
        TableClaim {
            spec: ClaimSpec::new(
                "cal_ess_gain",
                760,
                "the calibrated model's ESS relative to EM's",
                Book::Stated(Figure::new("1.60").note("(60% larger)")),
            ),
            value: |t| t.cell(TemperatureEce, EssPercent) / t.cell(Em, EssPercent),
        },
        TableClaim {
            spec: ClaimSpec::new(
                "cal_error_gain",
                760,
                "the calibrated model's posterior error is lower than EM's by the fraction",
                Book::Stated(Figure::new("0.05")),
            ),
            value: |t| 1.0 - t.cell(TemperatureEce, PosteriorError) / t.cell(Em, PosteriorError),
        },
        TableClaim {
            spec: ClaimSpec::new(
                "hand_ece_ratio",
                762,
                "the hand-tuned model's ECE over the fitted rows'",
                Book::Stated(Figure::new("4.5")),
            )
            .reading("\"anything fitted\": over the largest fitted ECE"),
            value: |t| t.cell(HandTuned, Ece) / max_over(t, &FITTED, None, Ece),
        },
        TableClaim {
            spec: ClaimSpec::new(
                "hand_ece_ratio_median",
                762,
                "the hand-tuned model's ECE over the fitted rows'",
                Book::Stated(Figure::new("4.5")),
            )
            .reading("over the median fitted ECE"),
            value: |t| {
                let mut fitted: Vec<f64> = FITTED.iter().map(|&o| t.cell(o, Ece)).collect();
                t.cell(HandTuned, Ece) / median(&mut fitted)
            },
        },
        TableClaim {
            spec: ClaimSpec::new(
                "hand_correction",
                762,
                "the hand-tuned update removes this fraction of the prior error",
                Book::Stated(Figure::new("1/3")),
            )
            .reading("a third of the prior error"),
            value: |t| (t.prior_error() - t.cell(HandTuned, PosteriorError)) / t.prior_error(),
        },
        TableClaim {
            spec: ClaimSpec::new(
                "hand_correction_of_true",
                762,
                "the hand-tuned update removes this fraction of the correction it should have bought",
                Book::Stated(Figure::new("1/3")),
            )
            .reading("a third of the true sensor's correction (prior minus its posterior error)"),
            value: |t| {
                (t.prior_error() - t.cell(HandTuned, PosteriorError))
                    / (t.prior_error() - t.cell(TrueSensor, PosteriorError))
            },
        },
        TableClaim {
            spec: ClaimSpec::new(
                "hand_worst_ess",
                762,
                "overconfidence is expensive: the hand-tuned row has the smallest ESS (margin, %)",
                Book::Below(ZERO),
            ),
            value: |t| t.cell(HandTuned, EssPercent) - min_over(t, &CHAPTER_ROWS, Some(HandTuned), EssPercent),
        },
        TableClaim {
            spec: ClaimSpec::new(
                "hand_worst_error",
                762,
                "and the largest posterior error (margin, m)",
                Book::Above(ZERO),
            ),
            value: |t| {
                t.cell(HandTuned, PosteriorError)
                    - max_over(t, &CHAPTER_ROWS, Some(HandTuned), PosteriorError)
            },
        },
        TableClaim {
            spec: ClaimSpec::new(
                "true_lowest_nll",
                764,
                "the true sensor's NLL is the lowest of all rows (margin)",
                Book::Below(ZERO),
            ),
            value: |t| t.cell(TrueSensor, Nll) - min_over(t, &CHAPTER_ROWS, Some(TrueSensor), Nll),
        },
        TableClaim {
            spec: ClaimSpec::new(
                "temperature_cannot_close",
                764,
                "no temperature closes the gap: best width-only NLL minus the true sensor's",
                Book::Above(ZERO),
            ),
            value: |t| t.cell(BestNllWidth, Nll) - t.cell(TrueSensor, Nll),
        },
        TableClaim {
            spec: ClaimSpec::new(
                "family_largest",
                764,
                "the largest improvement comes from the family: its NLL gain minus the fitting's",
                Book::Above(ZERO),
            )
            .reading("against fitting the hand-tuned model (hand-tuned to EM)"),
            value: |t| (t.cell(Em, Nll) - t.cell(TrueSensor, Nll)) - (t.cell(HandTuned, Nll) - t.cell(Em, Nll)),
        },
        TableClaim {
            spec: ClaimSpec::new(
                "family_largest_after_fit",
                764,
                "the largest improvement comes from the family: its NLL gain minus the fitting's",
                Book::Above(ZERO),
            )
            .reading("against a temperature on top of the width fit (width-only to temperature)"),
            value: |t| {
                (t.cell(Em, Nll) - t.cell(TrueSensor, Nll))
                    - (t.cell(BestNllWidth, Nll) - t.cell(TemperatureNll, Nll))
            },
        },
    ];
    let mut out: Vec<Claim> = list
        .iter()
        .map(|c| c.spec.on_both((c.value)(r), Some((c.value)(&ChapterTable))))
        .collect();
    out.push(
        ClaimSpec::new(
            "prior_error",
            762,
            "prior error of the clouds (m)",
            Book::Stated(Figure::new("0.424")),
        )
        .definitional()
        .on(r.prior_error),
    );
    let evals = [r.temperature_nll.evaluations, r.temperature_ece.evaluations];
    out.push(
        ClaimSpec::new(
            "temp_evaluations",
            762,
            "objective evaluations per temperature fit",
            Book::about("50"),
        )
        .definitional()
        .on((evals[0] + evals[1]) as f64 / 2.0),
    );
    out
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
        .on(excess(N_BINS - 1)),
    ]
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

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn the_chapters_table_against_itself() {
        // Figures worked by hand from lines 751-756.
        let t = ChapterTable;
        let ratio = |c: fn(&dyn Table) -> f64| c(&t);
        assert!(
            (ratio(|t| t.cell(ClinicRow::HandTuned, Column::Ece)
                / max_over(t, &FITTED, None, Column::Ece))
                - 0.1074 / 0.0286)
                .abs()
                < 1e-12
        );
        let median_fitted = (0.0248 + 0.0226) / 2.0;
        let mut fitted: Vec<f64> = FITTED.iter().map(|&o| t.cell(o, Column::Ece)).collect();
        assert!((median(&mut fitted) - median_fitted).abs() < 1e-15);
        assert!((nll_best_ece_ratio(&t) - 0.0286 / 0.0143).abs() < 1e-12);
        assert!(
            (t.cell(ClinicRow::TemperatureEce, Column::EssPercent)
                / t.cell(ClinicRow::Em, Column::EssPercent)
                - 1.35)
                .abs()
                < 1e-12
        );
    }
}
