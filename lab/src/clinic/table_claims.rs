//! The claims about the chapter's table (lines 751-764): every cell against its printed
//! figure, and what the chapter reads from the table, each computed the same way on our
//! run and on the chapter's own numbers ("the book against itself").

use alloc::vec::Vec;

use super::book::{book_row, Book, Column, Figure};
use super::claims::{Claim, ClaimSpec, ZERO};
use super::rows::ClinicRow;
use super::run::ClinicResult;
use super::scene::median;
use super::verdict::ClaimKind;

/// The numbers a table claim reads: a cell of a row, and the clouds' prior error.
pub(super) trait Table {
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
pub(super) struct ChapterTable;

impl Table for ChapterTable {
    fn cell(&self, row: ClinicRow, column: Column) -> f64 {
        book_row(row).map_or(f64::NAN, |b| b.get(column).value())
    }
    fn prior_error(&self) -> f64 {
        0.424
    }
}

/// The chapter's fitted rows (EM, the width-only fit, the two temperatures).
pub(super) const FITTED: [ClinicRow; 4] = [
    ClinicRow::Em,
    ClinicRow::BestNllWidth,
    ClinicRow::TemperatureNll,
    ClinicRow::TemperatureEce,
];

/// The rows the chapter's table prints, the true sensor's included.
pub(super) const CHAPTER_ROWS: [ClinicRow; 6] = [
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

pub(super) fn min_over(
    t: &dyn Table,
    rows: &[ClinicRow],
    except: Option<ClinicRow>,
    c: Column,
) -> f64 {
    extreme(t, rows, except, c, f64::min, f64::INFINITY)
}

pub(super) fn max_over(
    t: &dyn Table,
    rows: &[ClinicRow],
    except: Option<ClinicRow>,
    c: Column,
) -> f64 {
    extreme(t, rows, except, c, f64::max, f64::NEG_INFINITY)
}

/// The ECE of the fitted row with the lowest NLL over the lowest ECE of the fitted rows.
pub(super) fn nll_best_ece_ratio(t: &dyn Table) -> f64 {
    let best_nll = FITTED
        .iter()
        .copied()
        .min_by(|&a, &b| t.cell(a, Column::Nll).total_cmp(&t.cell(b, Column::Nll)))
        .unwrap_or(ClinicRow::Em);
    t.cell(best_nll, Column::Ece) / min_over(t, &FITTED, None, Column::Ece)
}

/// Lines 751-756: every cell of the chapter's table, ours against its printed figure.
pub(super) fn cell_claims(r: &ClinicResult) -> Vec<Claim> {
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
pub(super) fn table_claims(r: &ClinicResult) -> Vec<Claim> {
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
