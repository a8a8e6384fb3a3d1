//! The grade of an AMCL file in nav2's own terms: the readings as nav2 receives them,
//! split by scan, graded by PIT and ECE on the held-out scans under the normalized nav2
//! model as given, as fitted ([`fit`](super::fit)), and tempered (NLL and ECE on
//! validation); the fitted row with the lowest validation NLL is the one written back.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

use super::super::error::GradeResult;
use super::super::run::{GradeConfig, GradeRow};
use super::super::split::{scan_parts, SplitSource};
use super::beam::Nav2Score;
use super::downstream::{downstream, Downstream};
use super::fit::{fit_beam, fit_field, mean_nll};
use super::reading::Nav2Readings;
use super::score::Nav2Model;
use inloop_core::error::ResultExt;
use inloop_core::{calibrate, golden_section_minimize, CalibrationReport, ObservationModel, Rng};
use inloop_core::{TEMPERATURE_SCALE_MAX, TEMPERATURE_SCALE_MIN};
use inloop_files::amcl::AmclParams;
use inloop_files::scans::SplitTag;
use inloop_files::Warning;

/// The rows of a nav2 grade (the Chapter 10 grade's rows, EM's replaced by nav2's fit).
pub type Nav2Row = GradeRow;

/// One graded nav2 model.
#[derive(Debug, Clone, PartialEq)]
pub struct Nav2Graded {
    /// Which row.
    pub row: Nav2Row,
    /// The model.
    pub model: Nav2Model,
    /// Its calibration report on the held-out readings.
    pub report: CalibrationReport,
    /// Its mean NLL on validation (nats per beam).
    pub validation_nll: f64,
}

/// Everything a nav2 grade computes.
#[derive(Debug, Clone, PartialEq)]
pub struct Nav2Grade {
    /// The PIT seed of every report.
    pub pit_seed: u64,
    /// How the scans were dealt.
    pub source: SplitSource,
    /// Each scan's part (`None` for a scan with no graded reading).
    pub parts: Vec<Option<SplitTag>>,
    /// Graded reading indices per part: fit, validation, held out.
    pub idx: [Vec<usize>; 3],
    /// Scans per part.
    pub scans: [usize; 3],
    /// Weights the beam fit started at 1% of the sum because the file set them to 0.
    pub raised: Vec<&'static str>,
    /// The temperature by NLL and by ECE (`sigma_hit` scales).
    pub temperatures: [f64; 2],
    /// The four rows.
    pub rows: Vec<Nav2Graded>,
    /// The row written back.
    pub written: Nav2Row,
    /// Notes on the grade (wide residuals, a sigma below one cell).
    pub warnings: Vec<Warning>,
    /// The displaced-cloud test of the given and the written model, in that order.
    pub downstream: Downstream,
}

impl Nav2Grade {
    /// Row `row`.
    pub fn row(&self, row: Nav2Row) -> &Nav2Graded {
        let k = GradeRow::ALL.iter().position(|&r| r == row).unwrap_or(0);
        &self.rows[k]
    }

    /// The model written back.
    pub fn written_model(&self) -> &Nav2Model {
        &self.row(self.written).model
    }
}

/// Scores looked up by index: the readings' scores as an [`ObservationModel`] over
/// `(index, 0)` pairs, so core's [`calibrate`] grades them unchanged.
struct Table<'a>(&'a [Nav2Score]);

impl Table<'_> {
    fn at(&self, z_star: f64) -> Nav2Score {
        self.0[z_star as usize]
    }
}

impl ObservationModel for Table<'_> {
    fn beam_log_density(&self, _z: f64, z_star: f64) -> f64 {
        self.at(z_star).log_density
    }
    fn beam_cdf(&self, _z: f64, z_star: f64) -> f64 {
        self.at(z_star).cdf
    }
    fn beam_atom(&self, _z: f64, z_star: f64) -> f64 {
        self.at(z_star).atom
    }
}

/// The calibration report of `model` on readings `idx`, PIT draws from `seed` in order.
pub fn report(
    model: &Nav2Model,
    data: &Nav2Readings,
    idx: &[usize],
    seed: u64,
) -> inloop_core::Result<CalibrationReport> {
    let scores: Vec<Nav2Score> = idx
        .iter()
        .map(|&i| model.score(data, &data.readings[i]))
        .collect();
    let eval: Vec<(f64, f64)> = (0..scores.len()).map(|i| (i as f64, 0.0)).collect();
    calibrate(&Table(&scores), &eval, &mut Rng::seed_from_u64(seed))
}

/// A `sigma_hit` scale fitted on `idx` by mean NLL (`ece = false`) or by ECE, by
/// golden section on `ln s` over core's temperature range.
fn temperature(model: &Nav2Model, data: &Nav2Readings, idx: &[usize], ece: bool, seed: u64) -> f64 {
    let g = golden_section_minimize(
        |ls| {
            let m = model.scaled(libm::exp(ls));
            if ece {
                report(&m, data, idx, seed).map_or(f64::NAN, |r| r.ece)
            } else {
                mean_nll(&m, data, idx)
            }
        },
        libm::log(TEMPERATURE_SCALE_MIN),
        libm::log(TEMPERATURE_SCALE_MAX),
        1e-6,
    );
    libm::exp(g.x)
}

/// Each scan's part: the scans with at least one graded reading dealt by the file's
/// `split` column or by `seed` ([`scan_parts`]); the others sit out (`None`).
pub fn split_parts(
    data: &Nav2Readings,
    seed: u64,
) -> GradeResult<(Vec<Option<SplitTag>>, SplitSource)> {
    let graded_scans: Vec<usize> = (0..data.scans.len())
        .filter(|&s| {
            let sc = &data.scans[s];
            data.readings[sc.start..sc.start + sc.len]
                .iter()
                .any(|r| r.handling == super::laser::Handling::Scored)
        })
        .collect();
    let tags: Vec<Option<SplitTag>> = graded_scans.iter().map(|&s| data.scans[s].tag).collect();
    let (dealt, source) = scan_parts(&data.file, &tags, seed)?;
    let mut parts = alloc::vec![None; data.scans.len()];
    for (&s, &tag) in graded_scans.iter().zip(&dealt) {
        parts[s] = Some(tag);
    }
    Ok((parts, source))
}

/// Grades the AMCL file's model `params` on `data` (see the module docs).
pub fn grade_nav2(
    data: &Nav2Readings,
    params: &AmclParams,
    config: &GradeConfig,
) -> GradeResult<Nav2Grade> {
    let (parts, source) = split_parts(data, config.seed)?;
    let mut idx: [Vec<usize>; 3] = [Vec::new(), Vec::new(), Vec::new()];
    let mut scans = [0usize; 3];
    for (s, tag) in parts.iter().enumerate() {
        let Some(tag) = *tag else { continue };
        let k = part_index(tag);
        scans[k] += 1;
        let sc = &data.scans[s];
        idx[k].extend(
            (sc.start..sc.start + sc.len)
                .filter(|&i| data.readings[i].handling == super::laser::Handling::Scored),
        );
    }
    let pit_seed = config.pit_seed();
    let given = Nav2Model::from_params(params);
    let (fitted, raised) = match given {
        Nav2Model::Beam(b) => {
            let (f, raised) = fit_beam(data, &idx[0], &b);
            (Nav2Model::Beam(f), raised)
        }
        Nav2Model::Field(f) => (Nav2Model::Field(fit_field(data, &idx[0], &f)), Vec::new()),
    };
    let t_nll = temperature(&given, data, &idx[1], false, pit_seed);
    let t_ece = temperature(&given, data, &idx[1], true, pit_seed);
    let mut rows = Vec::new();
    for row in GradeRow::ALL {
        let model = match row {
            GradeRow::Given => given,
            GradeRow::Em => fitted,
            GradeRow::TemperatureNll => given.scaled(t_nll),
            GradeRow::TemperatureEce => given.scaled(t_ece),
        };
        let rep = report(&model, data, &idx[2], pit_seed)
            .context(|| format!("grading row '{}' under nav2's model", row.id()))?;
        rows.push(Nav2Graded {
            row,
            model,
            report: rep,
            validation_nll: mean_nll(&model, data, &idx[1]),
        });
    }
    let written = match config.write {
        Some(r) => r,
        None => {
            let mut best = 1;
            for k in 2..rows.len() {
                if rows[k].validation_nll < rows[best].validation_nll {
                    best = k;
                }
            }
            rows[best].row
        }
    };
    let mut g = Nav2Grade {
        pit_seed,
        source,
        parts,
        idx,
        scans,
        raised,
        temperatures: [t_nll, t_ece],
        rows,
        written,
        warnings: Vec::new(),
        downstream: Downstream {
            clouds: 0,
            particles: 0,
            prior_error: 0.0,
            tiles: Vec::new(),
        },
    };
    g.warnings = grade_notes(data, &g);
    let held: Vec<usize> = (0..data.scans.len())
        .filter(|&s| g.parts[s] == Some(SplitTag::HeldOut))
        .collect();
    g.downstream = downstream(data, &held, &[given, *g.written_model()], config.seed);
    Ok(g)
}

impl GradeRow {
    /// The row's identifier in a nav2 grade (`fit` for nav2's fit, which takes EM's
    /// place; `--write em` still names it).
    pub fn id_nav2(self) -> &'static str {
        match self {
            GradeRow::Em => "fit",
            r => r.id(),
        }
    }

    /// The row's label in a nav2 grade.
    pub fn label_nav2(self) -> &'static str {
        match self {
            GradeRow::Given => "the model as given",
            GradeRow::Em => "fitted by maximum likelihood, model type kept",
            GradeRow::TemperatureNll => "+ temperature (sigma_hit scale) by NLL",
            GradeRow::TemperatureEce => "+ temperature (sigma_hit scale) by ECE",
        }
    }
}

fn part_index(tag: SplitTag) -> usize {
    match tag {
        SplitTag::Fit => 0,
        SplitTag::Validation => 1,
        SplitTag::HeldOut => 2,
    }
}

/// How far beyond `z*` a reading must lie to count as "far beyond" for a model of width
/// `sigma`: more than `3 sigma` and more than 1 m.
pub fn far_beyond(z: f64, z_star: f64, sigma: f64) -> bool {
    z - z_star > (3.0 * sigma).max(1.0)
}

/// Notes on a grade: readings far beyond `z*` (and what ended those rays), and a
/// `sigma_hit` below one cell.
fn grade_notes(data: &Nav2Readings, g: &Nav2Grade) -> Vec<Warning> {
    let file = &data.file;
    let mut out = Vec::new();
    let sigma = g.row(GradeRow::Given).model.sigma_hit();
    let mut far = 0u64;
    let mut unknown = 0u64;
    let mut off = 0u64;
    let mut scored = 0u64;
    for (_, r) in data.scored() {
        scored += 1;
        if far_beyond(r.z, r.z_star, sigma) {
            far += 1;
            match r.stop {
                super::range::Stop::Unknown => unknown += 1,
                super::range::Stop::OffMap => off += 1,
                _ => {}
            }
        }
    }
    if far > 0 {
        out.push(Warning::new(
            file,
            None,
            None,
            format!(
                "{far} of {scored} graded readings ({:.1}%) lie more than max(3 sigma_hit, 1 m) beyond nav2's z*; of their rays {unknown} stop at an unknown cell and {off} at the map's edge (readings into space the map does not know)",
                100.0 * far as f64 / scored.max(1) as f64
            ),
        ));
    }
    let cell = data.map.scale;
    for r in &g.rows {
        let s = r.model.sigma_hit();
        // Compared as float32, the precision the map's resolution has.
        if (s as f32) < (cell as f32) {
            out.push(Warning::new(
                file,
                None,
                None,
                format!(
                    "row '{}': sigma_hit {} m is below one map cell ({} m): the map cannot support a width that fine",
                    r.row.id_nav2(),
                    num(s),
                    num(cell)
                ),
            ));
        }
    }
    out
}

/// The calibrated file's `laser_max_range`/`laser_min_range`: the values the grade used,
/// when the file's disagree with the scans (a cap above the scans' `range_max`, a floor
/// below their `range_min`), with a warning each; `None` where they agree.
pub fn range_keys(
    data: &Nav2Readings,
    params: &AmclParams,
) -> (Option<f64>, Option<f64>, Vec<Warning>) {
    let mut notes = Vec::new();
    let Some(first) = data.scans.first() else {
        return (None, None, notes);
    };
    let same_max = data
        .scans
        .iter()
        .all(|s| s.logged_range_max == first.logged_range_max);
    let mut max = None;
    if same_max
        && params.laser_max_range > 0.0
        && params.laser_max_range as f32 > first.logged_range_max as f32
    {
        max = Some(first.logged_range_max);
        notes.push(Warning::new(
            &data.file,
            None,
            None,
            format!(
                "laser_max_range {} is above the scans' range_max {}: nav2 (and this grade) used {}; the written file says so",
                num(params.laser_max_range),
                num(first.logged_range_max),
                num(first.logged_range_max)
            ),
        ));
    }
    let same_min = data
        .scans
        .iter()
        .all(|s| s.setup.range_min == first.setup.range_min);
    let mut min = None;
    // A positive floor below the scans' own range_min has no effect: nav2 used theirs.
    if same_min
        && params.laser_min_range > 0.0
        && f64::from(params.laser_min_range as f32) < first.setup.range_min
    {
        min = Some(first.setup.range_min);
        notes.push(Warning::new(
            &data.file,
            None,
            None,
            format!(
                "laser_min_range {} is below the scans' range_min {}: nav2 (and this grade) used {}; the written file says so",
                num(params.laser_min_range),
                num(first.setup.range_min),
                num(first.setup.range_min)
            ),
        ));
    }
    (max, min, notes)
}

/// The written model's AMCL update, with the range keys of [`range_keys`].
pub fn written_update(
    data: &Nav2Readings,
    params: &AmclParams,
    g: &Nav2Grade,
) -> (inloop_files::amcl::AmclUpdate, Vec<Warning>) {
    let mut u = g.written_model().update();
    let (max, min, notes) = range_keys(data, params);
    u.laser_max_range = max;
    if min.is_some() {
        u.laser_min_range = min;
    }
    (u, notes)
}

/// A short label of a model's parameters (for reports).
pub fn describe(model: &Nav2Model) -> String {
    let f = num;
    match model {
        Nav2Model::Beam(b) => format!(
            "beam: z_hit {}, z_short {}, z_max {}, z_rand {}, sigma_hit {}, lambda_short {}",
            f(b.params.z_hit),
            f(b.params.z_short),
            f(b.params.z_max),
            f(b.params.z_rand),
            f(b.params.sigma_hit),
            f(b.params.lambda_short)
        ),
        Nav2Model::Field(l) => format!(
            "likelihood_field: z_hit {}, z_rand {}, sigma_hit {}",
            f(l.z_hit),
            f(l.z_rand),
            f(l.sigma_hit)
        ),
    }
}

/// Rust's shortest round-trip text of `x`.
pub fn num(x: f64) -> String {
    format!("{x}")
}
