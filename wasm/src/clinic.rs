//! The Calibration Clinic's state machine (the opening slider and the clinic table).
//!
//! The scene (reading sets, twelve clouds, every ray cast) is built once; a slider
//! move re-scores the hand-tuned family at the new sigma_hit on that cached scene,
//! and a row button shows one of the table's fitted models. The table is the same
//! `run_clinic_on` computation the `clinic` example prints; the claims panel, the
//! bootstrap intervals and Exercise 5's two optimal widths are read from that run, and
//! [`SeedSpreadVm`] gathers the same run over the robustness seeds. On the page this
//! state lives in a Web Worker; what it shows travels to the page as a
//! [`crate::picture`].

use inloop_core::weights::{load_weights, WeightsFile};
use inloop_core::{Interval, ScaleFamily, BOOTSTRAP_RESAMPLES};
use inloop_lab::clinic::{
    baked_distribution, robustness_seeds, row_intervals, weighted_mean_position, Distribution,
    OverSeeds, Rule, Spread, BOOTSTRAP_LEVEL, CELL_COLUMNS,
};
use inloop_lab::register::number;
use inloop_lab::world::Se2;
use inloop_lab::{
    claims, run_clinic, run_clinic_on, ClinicConfig, ClinicResult, ClinicRow, ClinicScene, RowEval,
    RowModel,
};
use serde::Serialize;

use crate::error::{check_count, check_seed, Short, WidgetError, WidgetResult};
use crate::map::MapRects;
use crate::picture::{ClinicGeometry, ClinicPicture};

/// Range of the opening slider: 1 cm to 30 cm.
pub const SIGMA_HIT_RANGE: (f64, f64) = (0.01, 0.30);

/// Rejects a claimed width outside [`SIGMA_HIT_RANGE`].
pub fn check_sigma_hit(sigma_hit: f64) -> WidgetResult<f64> {
    if !sigma_hit.is_finite() || sigma_hit < SIGMA_HIT_RANGE.0 || sigma_hit > SIGMA_HIT_RANGE.1 {
        return Err(WidgetError::new(format!(
            "sigma_hit = {} m is out of range; the slider spans [{}, {}] m",
            Short(sigma_hit),
            SIGMA_HIT_RANGE.0,
            SIGMA_HIT_RANGE.1
        )));
    }
    Ok(sigma_hit)
}

/// Level of the chi2 test behind the PIT histogram's "close to flat" / "far from flat".
pub const PIT_FLAT_LEVEL: f64 = 0.05;

/// One row of the clinic table as the widget's buttons name it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowName {
    /// Stable id (`hand_tuned`, `em`, ...).
    pub id: &'static str,
    /// The table's label.
    pub label: &'static str,
    /// The button's shorter label.
    pub short_label: &'static str,
}

/// Every row of the table, in its order, with its names.
pub fn row_names() -> Vec<RowName> {
    ClinicRow::ALL
        .iter()
        .map(|&row| RowName {
            id: row.id(),
            label: row.label(),
            short_label: row.short_label(),
        })
        .collect()
}

/// What is on show: the hand-tuned family at a slider width, or one table row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shown {
    /// The hand-tuned family with this sigma_hit (m).
    Slider(f64),
    /// One row of the clinic table.
    Row(ClinicRow),
    /// A learned model loaded from a weights file.
    Weights,
}

/// The numbers of the tiles and the two calibration plots.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClinicSnapshot {
    /// Row id (`hand_tuned`, `em`, ...) or `slider`.
    pub shown: &'static str,
    /// Human label of what is shown.
    pub label: String,
    /// Claimed sigma_hit (m).
    pub claimed_sigma_hit: f64,
    /// Held-out NLL (nats per beam).
    pub nll: f64,
    /// Expected calibration error over 15 bins.
    pub ece: f64,
    /// Pearson chi2 of the PIT histogram (14 d.o.f.).
    pub pit_chi2: f64,
    /// Its p-value against a flat histogram.
    pub pit_p_value: f64,
    /// Whether a flat histogram survives the chi2 test at [`PIT_FLAT_LEVEL`].
    pub pit_flat: bool,
    /// ESS after one update, % of particles (mean over clouds).
    pub ess_percent: f64,
    /// ESS after one update, in particles.
    pub ess_particles: f64,
    /// Mean distance of the weighted mean to the truth (m).
    pub posterior_error: f64,
    /// Mean distance of the unweighted cloud mean to the truth (m).
    pub prior_error: f64,
    /// Reliability curve: (nominal, empirical) per bin.
    pub reliability: Vec<(f64, f64)>,
    /// PIT histogram counts per bin.
    pub pit_histogram: Vec<usize>,
    /// Number of held-out readings graded.
    pub n: usize,
}

/// One line of the clinic table, as the page shows it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableRow {
    /// Stable id.
    pub id: &'static str,
    /// Label.
    pub label: &'static str,
    /// Claimed sigma_hit (m).
    pub claimed_sigma_hit: f64,
    /// Held-out NLL.
    pub nll: f64,
    /// ECE.
    pub ece: f64,
    /// PIT chi2.
    pub pit_chi2: f64,
    /// ESS after one update (%).
    pub ess_percent: f64,
    /// Posterior error (m).
    pub posterior_error: f64,
}

/// One cloud on the map: particles, their weights after the update, the truth.
#[derive(Debug, Clone, PartialEq)]
pub struct CloudView<'a> {
    /// Particle poses.
    pub particles: &'a [Se2],
    /// Normalized weights after one update with the shown model.
    pub weights: Vec<f64>,
    /// The weighted mean position after the update: the cloud's estimate.
    pub mean: (f64, f64),
    /// The true pose.
    pub truth: Se2,
}

/// One claim of the chapter checked on this seed, as the claims panel shows it: the
/// register's own identifier, line, words and verdict (nothing is retyped in JavaScript).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimView {
    /// The claim's identifier.
    pub id: &'static str,
    /// Its line in the chapter.
    pub line: u32,
    /// The claim, in the register's words.
    pub text: &'static str,
    /// Which reading of the sentence it tests (empty when there is one).
    pub reading: &'static str,
    /// The chapter's figure and the relation ours must bear to it (`"about 0.107"`).
    pub book: String,
    /// Our figure on this seed.
    pub ours: f64,
    /// Our figure as the register prints it (`inloop_lab::register::number`).
    pub ours_text: String,
    /// Whether this seed's one draw passes the claim's one-draw test (not a verdict).
    pub pass: bool,
    /// `chapter`, `project` or `definitional` (the last two are not the chapter's verdicts).
    pub kind: &'static str,
    /// The verdict over the distribution seeds, baked by the `readme` example (the page
    /// cannot run them all); `None` where the bake has none.
    pub distribution: Option<DistributionView>,
}

/// A claim's verdict over the distribution seeds, as the claims panel shows it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DistributionView {
    /// Seeds run.
    pub seeds: usize,
    /// The count the verdict rests on.
    pub holds: usize,
    /// `holds`, `fails` or `unsettled`.
    pub verdict: &'static str,
    /// Our 95% interval, for a flat figure judged by it.
    pub interval: Option<Bounds>,
    /// The interval's ends as the register prints them (`inloop_lab::register::number`).
    pub interval_text: Option<(String, String)>,
}

impl From<Distribution> for DistributionView {
    fn from(d: Distribution) -> Self {
        DistributionView {
            seeds: d.seeds,
            holds: d.holds,
            verdict: d.verdict.id(),
            interval: match d.rule {
                Rule::Share => None,
                Rule::Interval { lo, hi } => Some((lo, hi)),
            },
            interval_text: match d.rule {
                Rule::Share => None,
                Rule::Interval { lo, hi } => Some((number(lo), number(hi))),
            },
        }
    }
}

/// A 95% bootstrap interval as `[lo, hi]`.
pub type Bounds = (f64, f64);

fn bounds(i: Interval) -> Bounds {
    (i.lo, i.hi)
}

/// One row's bootstrap intervals on this seed's held-out readings.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowIntervals {
    /// Row id.
    pub id: &'static str,
    /// ECE.
    pub ece: Bounds,
    /// PIT chi2.
    pub pit_chi2: Bounds,
    /// Held-out NLL.
    pub nll: Bounds,
}

/// Every row's bootstrap intervals (the lab's `row_intervals`), with their level.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IntervalsView {
    /// Nominal coverage (0.95).
    pub level: f64,
    /// Resamples per interval.
    pub resamples: usize,
    /// The rows, in the table's order.
    pub rows: Vec<RowIntervals>,
}

/// The tiles of one width of the hand-tuned family.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WidthTiles {
    /// The width (m).
    pub sigma_hit: f64,
    /// Held-out NLL.
    pub nll: f64,
    /// ECE.
    pub ece: f64,
    /// PIT chi2.
    pub pit_chi2: f64,
    /// ESS after one update (%).
    pub ess_percent: f64,
    /// Posterior error (m).
    pub posterior_error: f64,
}

impl WidthTiles {
    fn of(eval: &RowEval) -> WidthTiles {
        WidthTiles {
            sigma_hit: eval.claimed_sigma_hit,
            nll: eval.report.mean_nll,
            ece: eval.report.ece,
            pit_chi2: eval.report.pit_chi2,
            ess_percent: eval.ess_percent,
            posterior_error: eval.posterior_error,
        }
    }
}

/// Exercise 5: the width of the hand-tuned family that minimizes the held-out NLL (the
/// table's width-only row) and the one that minimizes the held-out ECE (the register's
/// probe), each with its downstream tiles.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Optima {
    /// The NLL-optimal width and its tiles.
    pub nll: WidthTiles,
    /// The ECE-optimal width and its tiles.
    pub ece: WidthTiles,
}

/// The clinic widget's state.
#[derive(Debug, Clone)]
pub struct ClinicVm {
    scene: ClinicScene,
    result: Option<ClinicResult>,
    shown: Shown,
    model: RowModel,
    eval: RowEval,
    prior_error: f64,
    map: MapRects,
}

impl ClinicVm {
    /// Builds the scene for `seed` (the slow part: data and ray casts) and shows the
    /// hand-tuned family at `sigma_hit`.
    pub fn new(seed: f64, sigma_hit: f64) -> WidgetResult<ClinicVm> {
        let seed = check_seed(seed)?;
        let sigma_hit = check_sigma_hit(sigma_hit)?;
        let config = ClinicConfig::book().with_seed(seed);
        let scene = ClinicScene::build(&config)?;
        let model = RowModel::Beam(scene.hand_tuned(sigma_hit)?);
        let eval = scene.evaluate(&model, sigma_hit)?;
        let prior_error = scene.prior_error();
        let map = MapRects::from_grid(&scene.grid);
        Ok(ClinicVm {
            scene,
            result: None,
            shown: Shown::Slider(sigma_hit),
            model,
            eval,
            prior_error,
            map,
        })
    }

    /// Shows the hand-tuned family at a new claimed width (the opening slider).
    pub fn set_sigma_hit(&mut self, sigma_hit: f64) -> WidgetResult<()> {
        let sigma_hit = check_sigma_hit(sigma_hit)?;
        let model = RowModel::Beam(self.scene.hand_tuned(sigma_hit)?);
        self.eval = self.scene.evaluate(&model, sigma_hit)?;
        self.model = model;
        self.shown = Shown::Slider(sigma_hit);
        Ok(())
    }

    /// Computes the whole table (EM, the width and temperature fits, every row),
    /// once; later calls return at once.
    pub fn compute_table(&mut self) -> WidgetResult<()> {
        if self.result.is_none() {
            self.result = Some(run_clinic_on(&self.scene)?);
        }
        Ok(())
    }

    /// Whether [`ClinicVm::compute_table`] has run.
    pub fn has_table(&self) -> bool {
        self.result.is_some()
    }

    /// Shows one row of the table, by id (`hand_tuned`, `em`, `best_nll_width`,
    /// `temperature_nll`, `temperature_ece`, `learned`, `learned_temperature`,
    /// `true_sensor`).
    pub fn load_row(&mut self, id: &str) -> WidgetResult<()> {
        let row = ClinicRow::from_id(id)?;
        self.compute_table()?;
        let result = self
            .result
            .as_ref()
            .ok_or_else(|| WidgetError::new("the clinic table is not available"))?;
        let r = result.row(row);
        self.model = r.model.clone();
        self.eval = r.eval.clone();
        self.shown = Shown::Row(row);
        Ok(())
    }

    /// Shows a learned model read from a weights file (validated by core's
    /// `load_weights`: shapes, finiteness, ranges, checksum). On error nothing changes.
    pub fn load_weights(&mut self, file: &WeightsFile) -> WidgetResult<()> {
        let model = RowModel::Learned(load_weights(file)?);
        let eval = self
            .scene
            .evaluate(&model, model.claimed_sigma_hit(&self.scene.evaluation))?;
        self.model = model;
        self.eval = eval;
        self.shown = Shown::Weights;
        Ok(())
    }

    /// What is on show.
    pub fn shown(&self) -> Shown {
        self.shown
    }

    /// The Apartment's walls as rectangles.
    pub fn map(&self) -> &MapRects {
        &self.map
    }

    /// The table's rows, once computed (empty before).
    pub fn table(&self) -> Vec<TableRow> {
        self.result
            .as_ref()
            .map(|r| {
                r.rows
                    .iter()
                    .map(|row| TableRow {
                        id: row.row.id(),
                        label: row.row.label(),
                        claimed_sigma_hit: row.eval.claimed_sigma_hit,
                        nll: row.eval.report.mean_nll,
                        ece: row.eval.report.ece,
                        pit_chi2: row.eval.report.pit_chi2,
                        ess_percent: row.eval.ess_percent,
                        posterior_error: row.eval.posterior_error,
                    })
                    .collect()
            })
            .unwrap_or_default()
    }

    /// The tiles' and plots' numbers for what is on show.
    pub fn snapshot(&self) -> ClinicSnapshot {
        let report = &self.eval.report;
        let (shown, label) = match self.shown {
            Shown::Slider(s) => (
                "slider",
                format!("hand-tuned family, sigma_hit = {:.0} cm", s * 100.0),
            ),
            Shown::Row(row) => (row.id(), row.label().to_string()),
            Shown::Weights => ("weights", "learned model from a weights file".to_string()),
        };
        ClinicSnapshot {
            shown,
            label,
            claimed_sigma_hit: self.eval.claimed_sigma_hit,
            nll: report.mean_nll,
            ece: report.ece,
            pit_chi2: report.pit_chi2,
            pit_p_value: report.pit_p_value(),
            pit_flat: report.pit_looks_flat(PIT_FLAT_LEVEL),
            ess_percent: self.eval.ess_percent,
            ess_particles: self.eval.ess_particles,
            posterior_error: self.eval.posterior_error,
            prior_error: self.prior_error,
            reliability: report
                .bins
                .iter()
                .map(|b| (b.nominal, b.empirical))
                .collect(),
            pit_histogram: report.pit_histogram.to_vec(),
            n: report.n,
        }
    }

    fn result(&self) -> WidgetResult<&ClinicResult> {
        self.result
            .as_ref()
            .ok_or_else(|| WidgetError::new("the clinic table has not been computed yet"))
    }

    /// Every claim of the register on this seed (after [`ClinicVm::compute_table`]).
    pub fn claims(&self) -> WidgetResult<Vec<ClaimView>> {
        let result = self.result()?;
        let sensor = result.config.true_sensor.id();
        Ok(claims(result)
            .into_iter()
            .map(|c| ClaimView {
                kind: c.kind.id(),
                distribution: baked_distribution(sensor, c.id).map(DistributionView::from),
                id: c.id,
                line: c.line,
                text: c.text,
                reading: c.reading,
                book: c.book.text(),
                ours: c.ours,
                ours_text: number(c.ours),
                pass: c.pass,
            })
            .collect())
    }

    /// Bootstrap intervals of every row's ECE, PIT chi2 and NLL on this seed.
    pub fn intervals(&self) -> WidgetResult<IntervalsView> {
        let rows = row_intervals(&self.scene, self.result()?)?
            .into_iter()
            .map(|(row, i)| RowIntervals {
                id: row.id(),
                ece: bounds(i.ece),
                pit_chi2: bounds(i.pit_chi2),
                nll: bounds(i.mean_nll),
            })
            .collect();
        Ok(IntervalsView {
            level: BOOTSTRAP_LEVEL,
            resamples: BOOTSTRAP_RESAMPLES,
            rows,
        })
    }

    /// Exercise 5's two optimal widths with their tiles on this scene.
    pub fn optima(&self) -> WidgetResult<Optima> {
        let result = self.result()?;
        let nll = WidthTiles::of(&result.row(ClinicRow::BestNllWidth).eval);
        let hand = self.scene.config.hand_tuned;
        let ece_model = hand.scaled(result.probes.best_ece_width.scale);
        let ece = self.scene.evaluate(&ece_model, ece_model.sigma_hit())?;
        Ok(Optima {
            nll,
            ece: WidthTiles::of(&ece),
        })
    }

    /// What the page draws for the shown model, packed for the trip out of the worker.
    pub fn picture(&self) -> WidgetResult<ClinicPicture> {
        let report = &self.eval.report;
        let clouds = self.clouds()?;
        Ok(ClinicPicture {
            ece: report.ece,
            pit_chi2: report.pit_chi2,
            n: report.n,
            reliability: report
                .bins
                .iter()
                .map(|b| (b.nominal, b.empirical))
                .collect(),
            pit_histogram: report.pit_histogram.to_vec(),
            weights: clouds.iter().map(|c| c.weights.clone()).collect(),
            means: clouds.iter().map(|c| c.mean).collect(),
        })
    }

    /// The clouds' particles and truths, which the page keeps for every later picture.
    pub fn geometry(&self) -> ClinicGeometry {
        ClinicGeometry {
            clouds: self
                .scene
                .clouds
                .iter()
                .map(|c| (c.scene.truth(), c.scene.particles().to_vec()))
                .collect(),
        }
    }

    /// Every cloud with its weights under the shown model (for the map).
    pub fn clouds(&self) -> WidgetResult<Vec<CloudView<'_>>> {
        (0..self.scene.clouds.len())
            .map(|i| {
                let c = &self.scene.clouds[i];
                let weights = self.scene.cloud_weights(&self.model, i)?;
                Ok(CloudView {
                    particles: c.scene.particles(),
                    mean: weighted_mean_position(c.scene.particles(), &weights),
                    weights,
                    truth: c.scene.truth(),
                })
            })
            .collect()
    }
}

/// The clinic over the robustness seeds (1 to n), one seed per call so the page can show
/// its progress: the lab's `OverSeeds` once every seed has run.
#[derive(Debug, Clone)]
pub struct SeedSpreadVm {
    seeds: Vec<u64>,
    runs: Vec<ClinicResult>,
}

/// One table cell over the seeds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpreadView {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub sd: f64,
    /// Median.
    pub median: f64,
}

impl SpreadView {
    fn of(s: &Spread) -> SpreadView {
        SpreadView {
            mean: s.mean,
            sd: s.sd,
            median: s.median,
        }
    }
}

/// One row's cells over the seeds, keyed like the README's columns.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowSpreadView {
    /// Row id.
    pub id: &'static str,
    /// Column names ([`CELL_COLUMNS`]), in the order of `cells`.
    pub columns: [&'static str; 6],
    /// Each column's spread.
    pub cells: Vec<SpreadView>,
}

/// One claim over the seeds: its figure's spread and how often it holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimSpreadView {
    /// The claim's identifier.
    pub id: &'static str,
    /// Our figure's spread.
    pub spread: SpreadView,
    /// Seeds on which it holds.
    pub holds: usize,
}

/// Everything [`SeedSpreadVm`] gathered.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeedSpreadView {
    /// Seeds run.
    pub seeds: usize,
    /// Each row's cells.
    pub rows: Vec<RowSpreadView>,
    /// Each claim's record.
    pub claims: Vec<ClaimSpreadView>,
}

impl SeedSpreadVm {
    /// The robustness seeds 1 to `n` (the README's are 20), none run yet.
    pub fn new(n: f64) -> WidgetResult<SeedSpreadVm> {
        let n = check_count("robustness seeds", n, 1, 100)?;
        Ok(SeedSpreadVm {
            seeds: robustness_seeds(n),
            runs: Vec::with_capacity(n),
        })
    }

    /// Seeds in the set.
    pub fn total(&self) -> usize {
        self.seeds.len()
    }

    /// Seeds run so far.
    pub fn done(&self) -> usize {
        self.runs.len()
    }

    /// Runs the next seed's whole clinic (nothing once all have run); the seeds done.
    pub fn run_next(&mut self) -> WidgetResult<usize> {
        if let Some(&seed) = self.seeds.get(self.runs.len()) {
            let run = run_clinic(&ClinicConfig::book().with_seed(seed))
                .map_err(|e| WidgetError::new(format!("robustness seed {seed}: {e}")))?;
            self.runs.push(run);
        }
        Ok(self.runs.len())
    }

    /// The spread of every cell and claim over the seeds run (all of them, once done).
    pub fn view(&self) -> WidgetResult<SeedSpreadView> {
        if self.runs.len() < self.seeds.len() {
            return Err(WidgetError::new(format!(
                "only {} of {} robustness seeds have run",
                self.runs.len(),
                self.seeds.len()
            )));
        }
        let o = OverSeeds::of_runs(&self.runs);
        Ok(SeedSpreadView {
            seeds: o.seeds,
            rows: o
                .rows
                .iter()
                .map(|r| RowSpreadView {
                    id: r.row.id(),
                    columns: CELL_COLUMNS,
                    cells: r.cells.iter().map(SpreadView::of).collect(),
                })
                .collect(),
            claims: o
                .claims
                .iter()
                .map(|c| ClaimSpreadView {
                    id: c.id,
                    spread: SpreadView::of(&c.spread),
                    holds: c.holds,
                })
                .collect(),
        })
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    /// One scene for the whole module (building it is the slow part).
    fn vm() -> ClinicVm {
        ClinicVm::new(inloop_lab::BOOK_SEED as f64, 0.05).unwrap()
    }

    /// The slider re-scores the same scene: a narrower claim is less calibrated
    /// (F3 / the opening: at 5 cm the model is badly overconfident, at the true
    /// 11 cm it is close), and the snapshot's tiles are the core's RowEval numbers.
    #[test]
    fn slider_moves_rescore_and_validate() {
        let mut vm = vm();
        let narrow = vm.snapshot();
        assert_eq!(narrow.shown, "slider");
        assert_eq!(narrow.reliability.len(), 15);
        assert_eq!(narrow.pit_histogram.iter().sum::<usize>(), narrow.n);
        vm.set_sigma_hit(0.11).unwrap();
        let near_truth = vm.snapshot();
        assert!(
            near_truth.ece < narrow.ece,
            "{} !< {}",
            near_truth.ece,
            narrow.ece
        );
        assert!(near_truth.pit_chi2 < narrow.pit_chi2);
        assert!(near_truth.ess_percent > narrow.ess_percent);
        let clouds = vm.clouds().unwrap();
        assert_eq!(clouds.len(), 12);
        for c in &clouds {
            let total: f64 = c.weights.iter().sum();
            assert!((total - 1.0).abs() < 1e-9);
            assert_eq!(c.weights.len(), c.particles.len());
        }
        let e = vm.set_sigma_hit(0.5).unwrap_err();
        assert!(e.0.contains("sigma_hit = 0.5"), "{e}");
        assert!(vm.set_sigma_hit(f64::NAN).is_err());
        assert!(vm.load_row("no_such_row").is_err());
        assert!(ClinicVm::new(-1.0, 0.05).is_err());
        // A failed move leaves the last good state on show.
        assert_eq!(vm.snapshot(), near_truth);
    }

    /// Loading a row shows exactly that row of `run_clinic_on`, and the table lists
    /// the chapter's six rows and the learned two in the table's order.
    #[test]
    fn rows_load_the_table_numbers() {
        let mut vm = vm();
        assert!(vm.table().is_empty());
        vm.load_row("em").unwrap();
        let table = vm.table();
        let ids: Vec<&str> = table.iter().map(|r| r.id).collect();
        assert_eq!(
            ids,
            [
                "hand_tuned",
                "em",
                "best_nll_width",
                "temperature_nll",
                "temperature_ece",
                "learned",
                "learned_temperature",
                "true_sensor"
            ]
        );
        let s = vm.snapshot();
        assert_eq!(s.shown, "em");
        assert_eq!(s.nll, table[1].nll);
        assert_eq!(s.ece, table[1].ece);
        assert_eq!(s.posterior_error, table[1].posterior_error);
        // The hand-tuned row is the slider at the engineer's 5 cm.
        vm.load_row("hand_tuned").unwrap();
        let row = vm.snapshot();
        vm.set_sigma_hit(row.claimed_sigma_hit).unwrap();
        let slider = vm.snapshot();
        assert_eq!((slider.ece, slider.nll), (row.ece, row.nll));
    }

    /// The claims panel, the bootstrap intervals and Exercise 5's widths are the lab's own
    /// figures for this run, nothing recomputed here; and each optimum is the better of the
    /// two by the measure it optimizes (both fits minimize on the same held-out readings).
    #[test]
    fn register_views_are_the_labs_figures() {
        let mut vm = vm();
        assert!(vm.claims().is_err() && vm.intervals().is_err() && vm.optima().is_err());
        vm.compute_table().unwrap();
        let result = run_clinic_on(&vm.scene).unwrap();
        let want = claims(&result);
        let got = vm.claims().unwrap();
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(&want) {
            assert_eq!((g.id, g.line, g.pass), (w.id, w.line, w.pass));
            assert_eq!(g.ours.to_bits(), w.ours.to_bits(), "{}", g.id);
            assert_eq!(g.book, w.book.text());
            // The panel's verdict is the bake's, the README's, not this seed's draw.
            assert_eq!(g.kind, w.kind.id());
            let baked = baked_distribution(result.config.true_sensor.id(), w.id);
            assert_eq!(
                g.distribution,
                baked.map(DistributionView::from),
                "{}",
                g.id
            );
        }
        let intervals = vm.intervals().unwrap();
        let lab = row_intervals(&vm.scene, &result).unwrap();
        assert_eq!(intervals.rows.len(), lab.len());
        for (g, (row, w)) in intervals.rows.iter().zip(&lab) {
            assert_eq!(g.id, row.id());
            assert_eq!(g.ece, (w.ece.lo, w.ece.hi));
            assert_eq!(g.pit_chi2, (w.pit_chi2.lo, w.pit_chi2.hi));
            assert_eq!(g.nll, (w.mean_nll.lo, w.mean_nll.hi));
        }
        let o = vm.optima().unwrap();
        let hand = vm.scene.config.hand_tuned.sigma_hit();
        assert_eq!(
            o.nll.sigma_hit,
            result.row(ClinicRow::BestNllWidth).eval.claimed_sigma_hit
        );
        assert_eq!(o.ece.sigma_hit, hand * result.probes.best_ece_width.scale);
        let ex5 = got.iter().find(|c| c.id == "ex5_optima_differ").unwrap();
        assert_eq!(ex5.ours, (o.ece.sigma_hit - o.nll.sigma_hit).abs());
        assert!(o.nll.nll <= o.ece.nll, "{o:?}");
        assert!(o.ece.ece <= o.nll.ece, "{o:?}");
    }

    /// A picture holds what is on show: the snapshot's calibration figures, and each
    /// cloud's normalized weights with their weighted mean, for the seed's geometry.
    #[test]
    fn pictures_hold_what_is_shown() {
        let mut vm = vm();
        vm.set_sigma_hit(0.08).unwrap();
        let (snap, picture, geometry) = (vm.snapshot(), vm.picture().unwrap(), vm.geometry());
        assert_eq!(
            (picture.ece, picture.pit_chi2, picture.n),
            (snap.ece, snap.pit_chi2, snap.n)
        );
        assert_eq!(picture.pit_histogram, snap.pit_histogram);
        assert_eq!(picture.reliability, snap.reliability);
        assert_eq!(geometry.clouds.len(), vm.scene.config.clouds);
        for (((truth, particles), w), mean) in geometry
            .clouds
            .iter()
            .zip(&picture.weights)
            .zip(&picture.means)
        {
            assert_eq!(w.len(), particles.len());
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-9);
            assert_eq!(*mean, weighted_mean_position(particles, w));
            assert!(truth.x.is_finite() && truth.y.is_finite());
        }
        let mut view = crate::picture::ClinicViewVm::new();
        view.set_geometry(&geometry.to_flat()).unwrap();
        view.show(&picture.to_flat()).unwrap();
        assert_eq!(view.ready().unwrap().1, &picture);
    }

    /// The robustness seeds run one at a time give the lab's one-shot `over_seeds`.
    #[test]
    fn seed_spread_is_the_labs_over_seeds() {
        let mut spread = SeedSpreadVm::new(2.0).unwrap();
        assert!(spread.view().is_err(), "a view before the seeds have run");
        assert_eq!(spread.run_next().unwrap(), 1);
        assert_eq!(spread.run_next().unwrap(), 2);
        assert_eq!(
            spread.run_next().unwrap(),
            2,
            "past the last seed nothing runs"
        );
        let view = spread.view().unwrap();
        let lab = inloop_lab::clinic::over_seeds(&ClinicConfig::book(), 2).unwrap();
        assert_eq!(view.seeds, lab.seeds);
        for (g, w) in view.rows.iter().zip(&lab.rows) {
            assert_eq!(g.id, w.row.id());
            for (gc, wc) in g.cells.iter().zip(&w.cells) {
                assert_eq!(
                    (gc.mean.to_bits(), gc.sd.to_bits()),
                    (wc.mean.to_bits(), wc.sd.to_bits())
                );
            }
        }
        for (g, w) in view.claims.iter().zip(&lab.claims) {
            assert_eq!((g.id, g.holds), (w.id, w.holds));
        }
        assert!(SeedSpreadVm::new(0.0).is_err() && SeedSpreadVm::new(1.5).is_err());
    }
}
