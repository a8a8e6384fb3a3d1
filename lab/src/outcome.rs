//! What a claim's record over the distribution of runs is made of: its verdict
//! ([`Outcome`]), how it was reached ([`Rule`]) and the count it rests on
//! ([`Distribution`]). Plain data on the bottom floor, so the baked verdicts
//! (`baked::distribution`) and the clinic that computes them both read it from here.

/// A claim's verdict over the distribution of runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Holds on at least 95% of the seeds, or the book's figure is inside our interval.
    Holds,
    /// Holds on at most 5% of the seeds, or the book's figure is outside our interval.
    Fails,
    /// Between the two.
    Unsettled,
}

impl Outcome {
    /// The JSON and README word: `holds`, `fails` or `unsettled`.
    pub fn id(self) -> &'static str {
        match self {
            Outcome::Holds => "holds",
            Outcome::Fails => "fails",
            Outcome::Unsettled => "unsettled",
        }
    }
}

/// How a distribution verdict was reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// Seed by seed, by the claim's own test: `holds` counts the seeds it holds on.
    Share,
    /// A flat figure against our central interval `[lo, hi]`; `holds` counts the seeds whose
    /// value is at least as far from our median as the book's figure (the book's figure
    /// is a plausible draw of ours when that is not rare).
    Interval {
        /// Lower end of our interval.
        lo: f64,
        /// Upper end of our interval.
        hi: f64,
    },
}

/// A claim's record over the distribution of runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Distribution {
    /// Seeds run.
    pub seeds: usize,
    /// The count the verdict rests on (see [`Rule`]).
    pub holds: usize,
    /// The verdict.
    pub verdict: Outcome,
    /// How it was reached.
    pub rule: Rule,
}
