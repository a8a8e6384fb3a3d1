//! The clinic over many seeds: each claim's and each table cell's mean, spread and median
//! over the robustness seeds, so a reader sees which differences between rows are inside
//! the noise; and bootstrap intervals of the noisy statistics on one seed's readings.

use alloc::vec::Vec;

use super::book::Column;
use super::claims::{claims, Claim};
use super::config::ClinicConfig;
use super::rows::ClinicRow;
use super::run::{run_clinic, ClinicResult};
use super::scene::{median, ClinicScene};
use super::table_claims::cell_of;
use super::verdict::{judge, ClaimKind, Distribution};
use inloop_core::error::{Result, ResultExt};
use inloop_core::{
    bootstrap_calibration, CalibrationIntervals, Interval, Rng, BOOTSTRAP_RESAMPLES,
};

/// The bootstrap's level and its resampling stream's seed offset (chosen before any result).
pub const BOOTSTRAP_LEVEL: f64 = 0.95;

/// Mean, sample standard deviation and median of one figure over the seeds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (0 for one seed).
    pub sd: f64,
    /// Median.
    pub median: f64,
}

impl Spread {
    /// The spread of `values` (NaN for none).
    pub fn of(values: &[f64]) -> Spread {
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let var = if values.len() > 1 {
            values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0)
        } else {
            0.0
        };
        let mut sorted = values.to_vec();
        Spread {
            mean,
            sd: libm::sqrt(var),
            median: median(&mut sorted),
        }
    }
}

/// A claim's record over many seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct ClaimStats {
    /// The claim's identifier.
    pub id: &'static str,
    /// Its kind (a definitional check's record is not a verdict).
    pub kind: ClaimKind,
    /// Its verdict over the seeds, by the register's one rule (`verdict::judge`).
    pub distribution: Distribution,
    /// Our figure's spread over the seeds.
    pub spread: Spread,
    /// Seeds on which the claim holds.
    pub holds: usize,
    /// Seeds run.
    pub seeds: usize,
}

/// The columns of the table whose spread the report shows, with the chi2 the widget shows.
pub const CELL_COLUMNS: [&str; 6] = [
    "sigma_hit",
    "nll",
    "ece",
    "pit_chi2",
    "ess_percent",
    "posterior_error",
];

/// One row's cells over many seeds, in [`CELL_COLUMNS`]' order.
#[derive(Debug, Clone, PartialEq)]
pub struct RowStats {
    /// The row.
    pub row: ClinicRow,
    /// Each column's spread.
    pub cells: [Spread; 6],
}

/// Everything the clinic's report says about its robustness seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct OverSeeds {
    /// Seeds run.
    pub seeds: usize,
    /// Each claim's record, in the claims' order.
    pub claims: Vec<ClaimStats>,
    /// Each row's cells.
    pub rows: Vec<RowStats>,
}

/// A row's cells in [`CELL_COLUMNS`]' order.
fn cells_of(r: &ClinicResult, row: ClinicRow) -> [f64; 6] {
    let e = &r.row(row).eval;
    [
        e.claimed_sigma_hit,
        e.report.mean_nll,
        e.report.ece,
        e.report.pit_chi2,
        e.ess_percent,
        e.posterior_error,
    ]
}

/// Aggregates `claims` over several runs (one per seed, in seed order), with no bootstrap
/// interval to widen a table cell's.
pub fn claim_stats(per_seed: &[Vec<Claim>]) -> Vec<ClaimStats> {
    claim_stats_widened(per_seed, &[])
}

/// The book seed's bootstrap interval over beams for the table cell `id`, where there is one
/// (the NLL and ECE columns).
fn cell_bootstrap(id: &str, intervals: &[(ClinicRow, CalibrationIntervals)]) -> Option<Interval> {
    let (row, column) = cell_of(id)?;
    let (_, i) = intervals.iter().find(|(r, _)| *r == row)?;
    match column {
        Column::Nll => Some(i.mean_nll),
        Column::Ece => Some(i.ece),
        _ => None,
    }
}

/// Aggregates `claims` over several runs (one per seed, in seed order); a table cell's
/// interval is widened by the book seed's bootstrap interval from `intervals`.
pub fn claim_stats_widened(
    per_seed: &[Vec<Claim>],
    intervals: &[(ClinicRow, CalibrationIntervals)],
) -> Vec<ClaimStats> {
    let Some(first) = per_seed.first() else {
        return Vec::new();
    };
    first
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let values: Vec<f64> = per_seed.iter().map(|cs| cs[i].ours).collect();
            ClaimStats {
                id: c.id,
                kind: c.kind,
                distribution: judge(&c.book, &values, cell_bootstrap(c.id, intervals)),
                spread: Spread::of(&values),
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

/// The whole clinic run on each of `seeds`, in their order (a std caller may split the
/// seeds among threads and concatenate the runs in order: the result is the same).
pub fn seed_runs(config: &ClinicConfig, seeds: &[u64]) -> Result<Vec<ClinicResult>> {
    seeds
        .iter()
        .map(|&seed| {
            run_clinic(&config.with_seed(seed)).context(|| alloc::format!("robustness seed {seed}"))
        })
        .collect()
}

/// Runs the clinic on the robustness seeds 1 to `n` and aggregates every claim and cell.
pub fn over_seeds(config: &ClinicConfig, n: usize) -> Result<OverSeeds> {
    let runs = seed_runs(config, &robustness_seeds(n))?;
    Ok(OverSeeds::of_runs(&runs))
}

impl OverSeeds {
    /// Every claim and cell aggregated over `runs`, one run per seed (what [`over_seeds`]
    /// computes; the widget runs the seeds one at a time to show its progress).
    pub fn of_runs(runs: &[ClinicResult]) -> OverSeeds {
        OverSeeds::of_runs_widened(runs, &[])
    }

    /// [`OverSeeds::of_runs`], with each table cell's interval widened by the book seed's
    /// bootstrap interval over beams (`intervals`, from [`row_intervals`]).
    pub fn of_runs_widened(
        runs: &[ClinicResult],
        intervals: &[(ClinicRow, CalibrationIntervals)],
    ) -> OverSeeds {
        let per_seed: Vec<Vec<Claim>> = runs.iter().map(claims).collect();
        let rows = ClinicRow::ALL
            .iter()
            .map(|&row| {
                let per_run: Vec<[f64; 6]> = runs.iter().map(|r| cells_of(r, row)).collect();
                let mut cells = [Spread::of(&[]); 6];
                for (k, cell) in cells.iter_mut().enumerate() {
                    let values: Vec<f64> = per_run.iter().map(|c| c[k]).collect();
                    *cell = Spread::of(&values);
                }
                RowStats { row, cells }
            })
            .collect();
        OverSeeds {
            seeds: runs.len(),
            claims: claim_stats_widened(&per_seed, intervals),
            rows,
        }
    }
}

/// Runs the clinic on the robustness seeds 1 to `n` and aggregates every claim.
pub fn claims_over_seeds(config: &ClinicConfig, n: usize) -> Result<Vec<ClaimStats>> {
    Ok(over_seeds(config, n)?.claims)
}

/// Bootstrap intervals of each row's ECE, PIT chi2 and NLL on the scene's held-out readings
/// (the PITs the table's rows draw; [`BOOTSTRAP_RESAMPLES`] resamples from a stream seeded
/// by the scene's PIT seed plus one).
pub fn row_intervals(
    scene: &ClinicScene,
    result: &ClinicResult,
) -> Result<Vec<(ClinicRow, CalibrationIntervals)>> {
    result
        .rows
        .iter()
        .map(|r| {
            let intervals = bootstrap_calibration(
                &r.model,
                &scene.evaluation,
                &mut Rng::seed_from_u64(scene.pit_seed),
                BOOTSTRAP_RESAMPLES,
                BOOTSTRAP_LEVEL,
                &mut Rng::seed_from_u64(scene.pit_seed.wrapping_add(1)),
            )
            .context(|| alloc::format!("bootstrap of clinic row '{}'", r.row.id()))?;
            Ok((r.row, intervals))
        })
        .collect()
}
