//! The one tolerance rule of the claims register, applied alike to the chapter's own
//! numbers ("the book against itself") and to ours, and the verdict of a draw-dependent
//! claim over the distribution of runs.
//!
//! By the kind of sentence ([`Book`]): a figure the chapter states flatly is compared with
//! our 95% interval (the seed spread, widened by the book seed's bootstrap interval over
//! beams for a table cell); "about X" (said so by the chapter) holds within 20% of X, or
//! within the band a claim names where 20% means nothing; a bound or an ordering holds as
//! written, seed by seed. Over [`DISTRIBUTION_SEEDS`] seeds a claim **holds** when it holds
//! on at least [`HOLDS_SHARE`] of them (or the book's figure is inside our interval),
//! **fails** when on at most [`FAILS_SHARE`] (or the figure is outside), and is
//! **unsettled** in between. One draw (one seed, or the chapter's one table) is judged by
//! [`Book::holds`]: a flat figure must print as the book's figure, the only uncertainty a
//! single computation has being its rounding.

use alloc::vec::Vec;

use super::book::Book;
pub use crate::outcome::{Distribution, Outcome, Rule};
use inloop_core::Interval;

/// Seeds of the distribution: 1 to 100, fixed before any result was looked at.
pub const DISTRIBUTION_SEEDS: usize = 100;

/// A claim holds over the seeds when it holds on at least this share of them.
pub const HOLDS_SHARE: f64 = 0.95;

/// A claim fails over the seeds when it holds on at most this share of them.
pub const FAILS_SHARE: f64 = 0.05;

/// The level of "our interval" for a flat figure: the central 95% of the seeds' values.
pub const INTERVAL_LEVEL: f64 = 0.95;

/// What kind of sentence a claim answers, which decides whether its verdict counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClaimKind {
    /// A sentence of the chapter: its verdict counts.
    Chapter,
    /// The project's own claim (the learned model's rows): registered apart.
    Project,
    /// An echo of an input, an identity or a constant: kept as a test, not a verdict.
    Definitional,
}

impl ClaimKind {
    /// The JSON word: `chapter`, `project` or `definitional`.
    pub fn id(self) -> &'static str {
        match self {
            ClaimKind::Chapter => "chapter",
            ClaimKind::Project => "project",
            ClaimKind::Definitional => "definitional",
        }
    }
}

/// The verdict of a claim that held on `holds` of `seeds` seeds.
pub fn share_verdict(holds: usize, seeds: usize) -> Outcome {
    let share = holds as f64 / seeds.max(1) as f64;
    if seeds > 0 && share >= HOLDS_SHARE {
        Outcome::Holds
    } else if share <= FAILS_SHARE {
        Outcome::Fails
    } else {
        Outcome::Unsettled
    }
}

/// The central [`INTERVAL_LEVEL`] interval of `values` (empirical quantiles by nearest
/// rank, after sorting; the order of `values` does not matter).
pub fn central_interval(values: &[f64]) -> Interval {
    let mut sorted: Vec<f64> = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    if n == 0 {
        return Interval {
            lo: f64::NAN,
            hi: f64::NAN,
        };
    }
    let tail = (1.0 - INTERVAL_LEVEL) / 2.0;
    // Nearest rank: the ceil(p n)-th smallest, 1-based.
    let rank = |p: f64| ((libm::ceil(p * n as f64) as usize).max(1) - 1).min(n - 1);
    Interval {
        lo: sorted[rank(tail)],
        hi: sorted[rank(1.0 - tail)],
    }
}

/// The one rule over the distribution: `values` are our figure on each seed (in seed
/// order), `widen` the book seed's bootstrap interval over beams where the claim is a table
/// cell that has one. A flat figure ([`Book::Stated`]) is judged by our interval; every
/// other relation seed by seed.
pub fn judge(book: &Book, values: &[f64], widen: Option<Interval>) -> Distribution {
    let seeds = values.len();
    match book {
        Book::Stated(figure) => {
            let x = figure.value();
            let mut i = central_interval(values);
            if let Some(b) = widen {
                i.lo = i.lo.min(b.lo);
                i.hi = i.hi.max(b.hi);
            }
            let mut sorted: Vec<f64> = values.to_vec();
            let median = super::scene::median(&mut sorted);
            let far = values
                .iter()
                .filter(|v| (*v - median).abs() >= (x - median).abs())
                .count();
            let inside = x >= i.lo && x <= i.hi;
            Distribution {
                seeds,
                holds: far,
                verdict: if inside {
                    Outcome::Holds
                } else {
                    Outcome::Fails
                },
                rule: Rule::Interval { lo: i.lo, hi: i.hi },
            }
        }
        _ => {
            let holds = values.iter().filter(|&&v| book.holds(v)).count();
            Distribution {
                seeds,
                holds,
                verdict: share_verdict(holds, seeds),
                rule: Rule::Share,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::clinic::Figure;

    #[test]
    fn the_share_thresholds_are_the_rules() {
        assert_eq!(share_verdict(95, 100), Outcome::Holds);
        assert_eq!(share_verdict(94, 100), Outcome::Unsettled);
        assert_eq!(share_verdict(6, 100), Outcome::Unsettled);
        assert_eq!(share_verdict(5, 100), Outcome::Fails);
        assert_eq!(share_verdict(0, 0), Outcome::Fails);
    }

    #[test]
    fn the_interval_is_the_central_95_percent() {
        // 1..=100: nearest rank gives the 3rd and the 98th smallest.
        let values: Vec<f64> = (1..=100).rev().map(f64::from).collect();
        let i = central_interval(&values);
        assert_eq!((i.lo, i.hi), (3.0, 98.0));
        let stated = |x: &'static str| Book::Stated(Figure::new(x));
        let inside = judge(&stated("50"), &values, None);
        assert_eq!(inside.verdict, Outcome::Holds);
        // Values at least as far from the median 50.5 as 50: all of them.
        assert_eq!(inside.holds, 100);
        let outside = judge(&stated("99"), &values, None);
        assert_eq!(outside.verdict, Outcome::Fails);
        assert_eq!(outside.holds, 4, "99 and 100, 1 and 2");
        // A bootstrap interval reaching 99 takes it in.
        let widened = judge(
            &stated("99"),
            &values,
            Some(Interval { lo: 90.0, hi: 99.5 }),
        );
        assert_eq!(widened.verdict, Outcome::Holds);
        // A bound is judged seed by seed.
        let bound = judge(&Book::Above(Figure::new("5")), &values, None);
        assert_eq!((bound.holds, bound.verdict), (95, Outcome::Holds));
    }
}
