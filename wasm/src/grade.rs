//! "Grade your own sensor" in the page: the Clinic on the user's own map and log, with
//! nothing uploaded. The computation is the lab's `grade` module, the very functions the
//! `grade` example runs, so the page writes the example's bytes.
//!
//! Two halves, so the Worker's module carries no drawing and every module keeps its size
//! budget:
//! - [`GradeVm`], the state machine the Worker drives (map, model, the log pushed in
//!   slices, then the grade under Chapter 10's score or nav2's, as the command line's
//!   `--score`; nav2's reads the log a second time, as nav2 receives it), exported as the
//!   `Grader` class by `handles/grade.rs`, only in the grade's Worker module
//!   (`web/pkg-grade`, loaded when a grade starts), so the page's stays within its budget;
//! - [`GradeRowView`], on the page's thread: one graded row's reliability diagram and PIT
//!   histogram, from the numbers of the report the Worker sent back, drawn by the page's
//!   `drawGradeRow` (`handles/page/grade_row.rs`), where all the drawing is.

use inloop_core::BeamParams;
use inloop_lab::grade::nav2::{
    chapter10_given, nav2_grade_files, params_of, Nav2Map, Nav2Readings, Nav2ScanReader,
};
use inloop_lab::grade::{
    check_file_size, file_label, grade, FileKind, GradeConfig, GradeFiles, GradeMap, GradeRow,
    GradeStep, ModelChoice, PairReader, Readings, ScanReader,
};
use serde::Serialize;

use crate::error::{check_count, check_seed, in_field, Short, WidgetError, WidgetResult};
use crate::input::{Fields, Value};
use crate::picture::ClinicPicture;

impl From<inloop_lab::grade::GradeError> for WidgetError {
    fn from(e: inloop_lab::grade::GradeError) -> WidgetError {
        WidgetError(e.to_string())
    }
}

impl From<inloop_files::RobotFileError> for WidgetError {
    fn from(e: inloop_files::RobotFileError) -> WidgetError {
        WidgetError(e.to_string())
    }
}

/// The log being read.
#[derive(Debug)]
enum LogReader {
    Scans(ScanReader<GradeMap>),
    Pairs(PairReader),
    /// The scan log's second pass, read as nav2's AMCL receives it.
    Nav2(Nav2ScanReader),
}

/// Which function of the readings a grade scores: the command line's `--score`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Score {
    /// nav2 AMCL's own beam or likelihood-field score, normalized along the beam (the
    /// default for an AMCL file, or nav2's defaults, on a scan log).
    Nav2,
    /// Chapter 10's proper densities on the exact traversal.
    Chapter10,
}

impl Score {
    /// The name the page and the command line use.
    pub fn id(self) -> &'static str {
        match self {
            Score::Nav2 => "nav2",
            Score::Chapter10 => "chapter10",
        }
    }
}

/// The map's two files as they arrived, kept for nav2's own cells (its grid is built from
/// the same bytes by nav2's rules, not from Chapter 10's).
#[derive(Debug, Clone)]
struct MapFiles {
    yaml: String,
    yaml_name: String,
    pgm: Vec<u8>,
    pgm_name: String,
}

/// How far a log has been read.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReadProgress {
    /// Bytes pushed.
    pub bytes: f64,
    /// Data rows parsed.
    pub rows: f64,
}

/// The files a grade writes, for download: the command line's, byte for byte.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GradeOutput {
    /// The score graded under (`nav2` or `chapter10`).
    pub score: &'static str,
    /// The JSON report (`inloop-grade-v1`, or `inloop-grade-nav2-v1` under nav2's score),
    /// which the page also reads its tiles from.
    pub report_json: String,
    /// The Markdown report.
    pub report_markdown: String,
    /// The calibrated nav2 AMCL file.
    pub amcl_yaml: String,
    /// The written model as a model file (`inloop-beam-model-v1`; Chapter 10's score only).
    pub model_json: Option<String>,
    /// Every reading as graded (`readings.csv`; nav2's score only).
    pub readings_csv: Option<String>,
}

/// A grade's options as the page sends them.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GradeOptions {
    /// The split's seed (default 25).
    pub seed: Option<f64>,
    /// The PIT seed, as decimal text (64-bit seeds do not fit a JavaScript number).
    pub pit_seed: Option<String>,
    /// EM iterations (default 40).
    pub em_iterations: Option<f64>,
    /// The row to write back (`given`, `em`, `temperature_nll`, `temperature_ece`).
    pub write: Option<String>,
    /// The score: `nav2` or `chapter10` (default: as the command line chooses).
    pub score: Option<String>,
}

impl GradeOptions {
    /// The lab's configuration, every field checked.
    pub fn config(&self) -> WidgetResult<GradeConfig> {
        let mut config = GradeConfig::default();
        if let Some(seed) = self.seed {
            config.seed = in_field("grade options", "seed", check_seed(seed))?;
        }
        if let Some(text) = self
            .pit_seed
            .as_deref()
            .map(str::trim)
            .filter(|t| !t.is_empty())
        {
            config.pit_seed = Some(text.parse().map_err(|_| {
                WidgetError::new(format!(
                    "PIT seed {:?} is not a whole number from 0 to 18446744073709551615",
                    crate::error::clip(text)
                ))
                .in_field("grade options", "pit_seed")
            })?);
        }
        if let Some(n) = self.em_iterations {
            config.em_iterations = in_field(
                "grade options",
                "em_iterations",
                check_count("EM iterations", n, 0, 1000),
            )?;
        }
        if let Some(id) = &self.write {
            config.write = Some(GradeRow::from_id(id).ok_or_else(|| {
                WidgetError::new(format!(
                    "the row to write back must be given, em, temperature_nll or temperature_ece (got {:?})",
                    crate::error::clip(id)
                ))
            })?);
        }
        Ok(config)
    }

    /// The score asked for, if any.
    pub fn score(&self) -> WidgetResult<Option<Score>> {
        match self.score.as_deref() {
            None => Ok(None),
            Some("nav2") => Ok(Some(Score::Nav2)),
            Some("chapter10") => Ok(Some(Score::Chapter10)),
            Some(other) => Err(WidgetError::new(format!(
                "the score must be nav2 or chapter10 (got {:?})",
                crate::error::clip(other)
            ))
            .in_field("grade options", "score")),
        }
    }
}

/// The grade's state: a map (for scans), a model, a log read in slices, its readings.
#[derive(Debug)]
pub struct GradeVm {
    map: Option<GradeMap>,
    map_files: Option<MapFiles>,
    model: ModelChoice,
    reader: Option<LogReader>,
    /// The log's size as its `begin` announced it, and the bytes pushed so far: the
    /// announcement is a contract (no push past it, no finish short of it).
    log_bytes: (u64, u64),
    readings: Option<Readings>,
    /// Whether `readings` came from a scan log (nav2's score needs one).
    from_scans: bool,
    /// The scan log as nav2 reads it (the second pass).
    nav2: Option<Nav2Readings>,
}

impl GradeVm {
    /// No map, no log, and nav2's defaults as the model.
    pub fn new() -> WidgetResult<GradeVm> {
        Ok(GradeVm {
            map: None,
            map_files: None,
            model: ModelChoice::nav2_defaults()?,
            reader: None,
            log_bytes: (0, 0),
            readings: None,
            from_scans: false,
            nav2: None,
        })
    }

    /// Refuses a file larger than its kind's limit (`yaml`, `pgm` or `log`) from its size,
    /// before it is read.
    pub fn check_size(name: &str, kind: &str, size: f64) -> WidgetResult<()> {
        let kind = match kind {
            "yaml" => FileKind::Yaml,
            "pgm" => FileKind::Pgm,
            "log" => FileKind::Log,
            other => {
                return Err(WidgetError::new(format!(
                    "file kind {:?} is not yaml, pgm or log",
                    crate::error::clip(other)
                )))
            }
        };
        Ok(check_file_size(
            file_label(name),
            kind,
            checked_size(size)?,
        )?)
    }

    /// Reads the map: its YAML's text and the image's bytes (named as the YAML names it).
    pub fn set_map(
        &mut self,
        yaml: &str,
        yaml_name: &str,
        pgm: &[u8],
        pgm_name: &str,
    ) -> WidgetResult<()> {
        self.map = Some(GradeMap::load(
            yaml,
            file_label(yaml_name),
            pgm,
            file_label(pgm_name),
        )?);
        self.map_files = Some(MapFiles {
            yaml: yaml.into(),
            yaml_name: yaml_name.into(),
            pgm: pgm.to_vec(),
            pgm_name: pgm_name.into(),
        });
        Ok(())
    }

    /// The model: an AMCL parameter file or a model file.
    pub fn set_model_file(&mut self, text: &str, name: &str) -> WidgetResult<()> {
        self.set_model(ModelChoice::from_file(text, file_label(name))?)
    }

    /// The model: the chapter's hand-tuned family at `sigma_hit` metres (the slider's).
    pub fn set_hand_tuned(&mut self, sigma_hit: f64) -> WidgetResult<()> {
        crate::clinic::check_sigma_hit(sigma_hit)?;
        self.set_model(ModelChoice::HandTuned { sigma_hit })
    }

    /// The model: a beam model typed in.
    pub fn set_beam(&mut self, params: BeamParams) -> WidgetResult<()> {
        self.set_model(ModelChoice::Beam(params))
    }

    fn set_model(&mut self, model: ModelChoice) -> WidgetResult<()> {
        if self.reader.is_some() || self.readings.is_some() || self.nav2.is_some() {
            return Err(WidgetError::new(
                "choose the model before the log is read (an AMCL file's range limits apply while reading)",
            ));
        }
        self.model = model;
        Ok(())
    }

    /// Starts reading a scan log of `size` bytes (the map must be set).
    pub fn begin_scans(&mut self, name: &str, size: f64) -> WidgetResult<()> {
        let label = file_label(name);
        let size = checked_size(size)?;
        check_file_size(label, FileKind::Log, size)?;
        let map = self.map.take().ok_or_else(|| {
            WidgetError::new("a scan log needs its map: add the map's .yaml and .pgm")
        })?;
        self.readings = None;
        self.nav2 = None;
        self.from_scans = true;
        self.reader = Some(LogReader::Scans(ScanReader::new(
            label,
            map,
            self.model.range_window(),
        )));
        self.log_bytes = (size, 0);
        Ok(())
    }

    /// Starts reading a pair file of `size` bytes; `max_range` is the caller's statement of
    /// it, if any (the file may state it: `# max_range: 8`).
    pub fn begin_pairs(
        &mut self,
        name: &str,
        size: f64,
        max_range: Option<f64>,
    ) -> WidgetResult<()> {
        let label = file_label(name);
        let size = checked_size(size)?;
        check_file_size(label, FileKind::Log, size)?;
        self.readings = None;
        self.nav2 = None;
        self.from_scans = false;
        self.reader = Some(LogReader::Pairs(PairReader::new(
            label,
            max_range,
            self.model.range_window(),
        )));
        self.log_bytes = (size, 0);
        Ok(())
    }

    /// The score a grade with `asked` uses: as asked, else nav2's for an AMCL file (or
    /// nav2's defaults) on a scan log and Chapter 10's otherwise, as on the command line.
    /// Known once the log's first pass has finished.
    pub fn score(&self, asked: Option<Score>) -> WidgetResult<Score> {
        if self.readings.is_none() {
            return Err(WidgetError::new(
                "read a scan log (with its map) or a pair file first",
            ));
        }
        let nav2_able = self.from_scans && matches!(self.model, ModelChoice::Amcl { .. });
        match asked {
            Some(Score::Nav2) if !nav2_able => Err(WidgetError::new(
                "nav2's score grades an AMCL file (or nav2's defaults) on a scan log with its map; this model or log is graded by Chapter 10's score",
            )
            .in_field("grade options", "score")),
            Some(score) => Ok(score),
            None if nav2_able => Ok(Score::Nav2),
            None => Ok(Score::Chapter10),
        }
    }

    /// Starts the scan log's second pass, read as nav2's AMCL receives it (its cells, its
    /// reading rules, the AMCL file's limits), after the first pass has finished.
    pub fn begin_nav2_scans(&mut self, name: &str, size: f64) -> WidgetResult<()> {
        self.score(Some(Score::Nav2))?;
        let label = file_label(name);
        let size = checked_size(size)?;
        check_file_size(label, FileKind::Log, size)?;
        let files = self.map_files.as_ref().ok_or_else(|| {
            WidgetError::new("a scan log needs its map: add the map's .yaml and .pgm")
        })?;
        let map = Nav2Map::load(
            &files.yaml,
            file_label(&files.yaml_name),
            &files.pgm,
            file_label(&files.pgm_name),
        )?;
        self.nav2 = None;
        self.reader = Some(LogReader::Nav2(Nav2ScanReader::new(
            label,
            map,
            &params_of(&self.model),
        )));
        self.log_bytes = (size, 0);
        Ok(())
    }

    /// Feeds the next slice of the log; a slice that would carry the log past the size its
    /// `begin` announced is refused before any of it is read.
    pub fn push(&mut self, bytes: &[u8]) -> WidgetResult<ReadProgress> {
        let (announced, received) = self.log_bytes;
        let after = received.saturating_add(bytes.len() as u64);
        if self.reader.is_some() && after > announced {
            return Err(WidgetError::new(format!(
                "the log was announced as {announced} bytes; a slice of {} bytes after {received} would bring it to {after}",
                bytes.len()
            )));
        }
        let p = match self.reader.as_mut() {
            Some(LogReader::Scans(r)) => {
                r.push(bytes)?;
                r.progress()
            }
            Some(LogReader::Pairs(r)) => {
                r.push(bytes)?;
                r.progress()
            }
            Some(LogReader::Nav2(r)) => {
                r.push(bytes)?;
                r.progress()
            }
            None => return Err(WidgetError::new("no log is being read")),
        };
        self.log_bytes.1 = after;
        Ok(ReadProgress {
            bytes: p.bytes as f64,
            rows: p.rows as f64,
        })
    }

    /// Ends the log; refused while fewer bytes than announced have arrived.
    pub fn finish(&mut self) -> WidgetResult<()> {
        let (announced, received) = self.log_bytes;
        if self.reader.is_some() && received < announced {
            return Err(WidgetError::new(format!(
                "the log was announced as {announced} bytes but {received} have arrived; push the rest before finishing"
            )));
        }
        let readings = match self.reader.take() {
            Some(LogReader::Scans(r)) => r.finish()?,
            Some(LogReader::Pairs(r)) => r.finish()?,
            Some(LogReader::Nav2(r)) => {
                self.nav2 = Some(r.finish()?);
                return Ok(());
            }
            None => return Err(WidgetError::new("no log is being read")),
        };
        self.readings = Some(readings);
        Ok(())
    }

    /// Grades the model on the readings under `score` (see [`GradeVm::score`]); `progress`
    /// hears each of Chapter 10's steps as it starts.
    pub fn grade(
        &self,
        config: &GradeConfig,
        score: Option<Score>,
        progress: &mut dyn FnMut(GradeStep),
    ) -> WidgetResult<GradeOutput> {
        let score = self.score(score)?;
        let readings = self.readings.as_ref().ok_or_else(|| {
            WidgetError::new("read a scan log (with its map) or a pair file first")
        })?;
        if score == Score::Nav2 {
            let data = self.nav2.as_ref().filter(|_| self.reader.is_none()).ok_or_else(|| {
                WidgetError::new(
                    "nav2's score reads the scan log a second time, as nav2 receives it: begin, push and finish its nav2 pass first",
                )
            })?;
            let chapter10 = chapter10_given(readings, &self.model, config)?;
            let (_, files) = nav2_grade_files(data, &self.model, config, Some(&chapter10))?;
            return Ok(GradeOutput {
                score: score.id(),
                report_json: files.report_json,
                report_markdown: files.report_markdown,
                amcl_yaml: files.amcl_yaml,
                model_json: None,
                readings_csv: Some(files.readings_csv),
            });
        }
        let g = grade(readings, &self.model, config, progress)?;
        let files = GradeFiles::new(readings, &self.model, &g)?;
        Ok(GradeOutput {
            score: score.id(),
            report_json: files.report_json,
            report_markdown: files.report_markdown,
            amcl_yaml: files.amcl_yaml,
            model_json: Some(files.model_json),
            readings_csv: None,
        })
    }
}

/// A file size from JavaScript: a whole number of bytes.
fn checked_size(size: f64) -> WidgetResult<u64> {
    if size.is_finite() && size >= 0.0 && size.fract() == 0.0 && size <= 9.0e15 {
        Ok(size as u64)
    } else {
        Err(WidgetError::new(format!(
            "file size {} is not a whole number of bytes",
            Short(size)
        )))
    }
}

/// A beam model typed in, as the page sends it: the JavaScript boundary of core's
/// [`BeamParams`] (its field names and their reader), not a second copy of its fields.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct JsBeamParams;

/// One graded row's numbers, as the report writes them: what its two charts draw.
#[derive(Debug, Clone, PartialEq)]
pub struct GradeRowView<'a> {
    /// The row's label.
    pub label: &'a str,
    /// ECE.
    pub ece: f64,
    /// PIT chi2.
    pub pit_chi2: f64,
    /// Readings graded.
    pub n: f64,
    /// The reliability curve's claimed levels, bin by bin.
    pub nominal: &'a [f64],
    /// Its observed coverages, bin by bin.
    pub empirical: &'a [f64],
    /// PIT histogram counts.
    pub histogram: &'a [f64],
}

impl GradeRowView<'_> {
    /// The clinic's picture of these numbers (what the clinic's two charts draw), after
    /// checking their shape: 15 bins, finite values, whole counts.
    pub fn snapshot(&self) -> WidgetResult<ClinicPicture> {
        let bins = inloop_core::N_BINS;
        let sizes = [
            self.nominal.len(),
            self.empirical.len(),
            self.histogram.len(),
        ];
        for (what, size) in ["nominal", "empirical", "histogram"].iter().zip(sizes) {
            if size != bins {
                return Err(WidgetError::new(format!(
                    "{what} has {size} values; a graded row has {bins} reliability points and {bins} PIT bins"
                )));
            }
        }
        let whole = |v: f64| v.is_finite() && v >= 0.0 && v.fract() == 0.0;
        let finite = [self.ece, self.pit_chi2]
            .iter()
            .chain(self.nominal)
            .chain(self.empirical)
            .all(|v| v.is_finite());
        if !finite {
            return Err(WidgetError::new(
                "a graded row's ece, pit_chi2, nominal or empirical holds a number that is not finite",
            ));
        }
        if !whole(self.n) || !self.histogram.iter().all(|&c| whole(c)) {
            return Err(WidgetError::new(
                "a graded row's n or histogram holds a number that is not a count",
            ));
        }
        Ok(ClinicPicture {
            ece: self.ece,
            pit_chi2: self.pit_chi2,
            n: self.n as usize,
            reliability: self
                .nominal
                .iter()
                .copied()
                .zip(self.empirical.iter().copied())
                .collect(),
            pit_histogram: self.histogram.iter().map(|&c| c as usize).collect(),
            weights: Vec::new(),
            means: Vec::new(),
        })
    }
}

impl GradeOptions {
    /// The fields of the options object, as the page spells them.
    pub const FIELDS: [&'static str; 5] = ["seed", "pit_seed", "em_iterations", "write", "score"];

    /// The options from JavaScript's object (every field optional; unknown fields and wrong
    /// types refused).
    pub fn from_value(value: Value) -> WidgetResult<GradeOptions> {
        let f = Fields::read("grade options", value, &Self::FIELDS)?;
        Ok(GradeOptions {
            seed: f.number("seed")?,
            pit_seed: f.string("pit_seed")?,
            em_iterations: f.number("em_iterations")?,
            write: f.string("write")?,
            score: f.string("score")?,
        })
    }
}

impl JsBeamParams {
    /// The fields of a typed beam model, as the page spells them.
    pub const FIELDS: [&'static str; 6] = [
        "z_hit",
        "z_short",
        "z_max",
        "z_rand",
        "sigma_hit",
        "lambda_short",
    ];

    /// A typed beam model from JavaScript's object: every field required, a number.
    pub fn from_value(value: Value) -> WidgetResult<BeamParams> {
        let f = Fields::read("typed beam model", value, &Self::FIELDS)?;
        Ok(BeamParams {
            z_hit: f.required_number("z_hit")?,
            z_short: f.required_number("z_short")?,
            z_max: f.required_number("z_max")?,
            z_rand: f.required_number("z_rand")?,
            sigma_hit: f.required_number("sigma_hit")?,
            lambda_short: f.required_number("lambda_short")?,
        })
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    const YAML: &str = include_str!("../../tests/data/apartment.yaml");
    const PGM: &[u8] = include_bytes!("../../tests/data/apartment.pgm");
    const SCANS: &str = include_str!("../../tests/data/scans_clinic.csv");
    const AMCL: &str = include_str!("../../tests/data/amcl_hand_tuned.yaml");

    /// The page's grade, fed in slices as the Worker feeds it, writes exactly the lab's
    /// files for the same inputs.
    #[test]
    fn the_page_grade_writes_the_labs_bytes() {
        let mut vm = GradeVm::new().unwrap();
        vm.set_map(YAML, "maps/apartment.yaml", PGM, "apartment.pgm")
            .unwrap();
        vm.set_model_file(AMCL, "amcl_hand_tuned.yaml").unwrap();
        vm.begin_scans("scans_clinic.csv", SCANS.len() as f64)
            .unwrap();
        let mut last = 0.0;
        for slice in SCANS.as_bytes().chunks(40_000) {
            let p = vm.push(slice).unwrap();
            assert!(p.bytes > last);
            last = p.bytes;
        }
        vm.finish().unwrap();
        let mut steps = Vec::new();
        let out = vm
            .grade(&GradeConfig::default(), Some(Score::Chapter10), &mut |s| {
                steps.push(s)
            })
            .unwrap();
        assert_eq!(steps, GradeStep::ALL);

        let map = GradeMap::load(YAML, "apartment.yaml", PGM, "apartment.pgm").unwrap();
        let choice = ModelChoice::from_file(AMCL, "amcl_hand_tuned.yaml").unwrap();
        let mut reader = ScanReader::new("scans_clinic.csv", &map, choice.range_window());
        reader.push(SCANS.as_bytes()).unwrap();
        let readings = reader.finish().unwrap();
        let g = grade(&readings, &choice, &GradeConfig::default(), &mut |_| {}).unwrap();
        let files = GradeFiles::new(&readings, &choice, &g).unwrap();
        assert_eq!(out.report_json, files.report_json);
        assert_eq!(out.report_markdown, files.report_markdown);
        assert_eq!(out.amcl_yaml, files.amcl_yaml);
        assert_eq!(out.model_json, Some(files.model_json));
        assert_eq!((out.score, out.readings_csv), ("chapter10", None));
    }

    /// nav2's score in the page: the same AMCL file on the same log is nav2's by default,
    /// the log's second pass reads it as nav2 receives it, and the four files are the
    /// command line's `--score nav2` files, byte for byte.
    #[test]
    fn the_page_nav2_grade_writes_the_labs_bytes() {
        let mut vm = GradeVm::new().unwrap();
        vm.set_map(YAML, "maps/apartment.yaml", PGM, "apartment.pgm")
            .unwrap();
        vm.set_model_file(AMCL, "amcl_hand_tuned.yaml").unwrap();
        let e = vm.score(None).unwrap_err();
        assert!(e.0.contains("first"), "{e}");
        vm.begin_scans("scans_clinic.csv", SCANS.len() as f64)
            .unwrap();
        for slice in SCANS.as_bytes().chunks(40_000) {
            vm.push(slice).unwrap();
        }
        vm.finish().unwrap();
        assert_eq!(vm.score(None).unwrap(), Score::Nav2);
        assert_eq!(vm.score(Some(Score::Chapter10)).unwrap(), Score::Chapter10);
        let e = vm
            .grade(&GradeConfig::default(), None, &mut |_| {})
            .unwrap_err();
        assert!(e.0.contains("second time"), "{e}");
        vm.begin_nav2_scans("scans_clinic.csv", SCANS.len() as f64)
            .unwrap();
        for slice in SCANS.as_bytes().chunks(40_000) {
            vm.push(slice).unwrap();
        }
        let e = vm
            .grade(&GradeConfig::default(), None, &mut |_| {})
            .unwrap_err();
        assert!(e.0.contains("second time"), "{e}");
        vm.finish().unwrap();
        let out = vm
            .grade(&GradeConfig::default(), None, &mut |_| {})
            .unwrap();

        let choice = ModelChoice::from_file(AMCL, "amcl_hand_tuned.yaml").unwrap();
        let map = GradeMap::load(YAML, "apartment.yaml", PGM, "apartment.pgm").unwrap();
        let mut reader = ScanReader::new("scans_clinic.csv", &map, choice.range_window());
        reader.push(SCANS.as_bytes()).unwrap();
        let readings = reader.finish().unwrap();
        let config = GradeConfig::default();
        let chapter10 = chapter10_given(&readings, &choice, &config).unwrap();
        let nav2_map = Nav2Map::load(YAML, "apartment.yaml", PGM, "apartment.pgm").unwrap();
        let mut reader = Nav2ScanReader::new("scans_clinic.csv", nav2_map, &params_of(&choice));
        reader.push(SCANS.as_bytes()).unwrap();
        let data = reader.finish().unwrap();
        let (_, files) = nav2_grade_files(&data, &choice, &config, Some(&chapter10)).unwrap();
        assert_eq!(out.score, "nav2");
        assert_eq!(out.report_json, files.report_json);
        assert_eq!(out.report_markdown, files.report_markdown);
        assert_eq!(out.amcl_yaml, files.amcl_yaml);
        assert_eq!(out.readings_csv, Some(files.readings_csv));
        assert_eq!(out.model_json, None);
        assert!(out.report_json.contains("inloop-grade-nav2-v1"));
    }

    /// nav2's score is refused where the command line refuses it: a model that is not an
    /// AMCL file, or a pair file; an unknown score names its field.
    #[test]
    fn the_nav2_score_needs_an_amcl_model_and_a_scan_log() {
        let mut vm = GradeVm::new().unwrap();
        vm.set_map(YAML, "apartment.yaml", PGM, "apartment.pgm")
            .unwrap();
        vm.set_hand_tuned(0.05).unwrap();
        vm.begin_scans("scans_clinic.csv", SCANS.len() as f64)
            .unwrap();
        vm.push(SCANS.as_bytes()).unwrap();
        vm.finish().unwrap();
        assert_eq!(vm.score(None).unwrap(), Score::Chapter10);
        let e = vm.score(Some(Score::Nav2)).unwrap_err();
        assert!(e.0.contains("nav2's score grades an AMCL file"), "{e}");
        assert!(e.0.contains("score"), "{e}");
        let e = vm
            .begin_nav2_scans("scans_clinic.csv", SCANS.len() as f64)
            .unwrap_err();
        assert!(e.0.contains("AMCL file"), "{e}");

        let mut vm = GradeVm::new().unwrap();
        vm.set_model_file(AMCL, "amcl_hand_tuned.yaml").unwrap();
        let pairs = "z_star,z\n1.0,1.01\n2.0,1.98\n";
        vm.begin_pairs("p.csv", pairs.len() as f64, Some(8.0))
            .unwrap();
        vm.push(pairs.as_bytes()).unwrap();
        vm.finish().unwrap();
        assert_eq!(vm.score(None).unwrap(), Score::Chapter10);
        assert!(vm.score(Some(Score::Nav2)).is_err());

        let options = GradeOptions {
            score: Some("amcl".into()),
            ..GradeOptions::default()
        };
        let e = options.score().unwrap_err();
        assert!(
            e.0.contains("nav2 or chapter10") && e.0.contains("score"),
            "{e}"
        );
    }

    /// The size a log's `begin` announced is a contract: a slice past it is refused before
    /// it is read (the log then goes on from where it was), a finish short of it too.
    #[test]
    fn the_announced_log_size_is_held() {
        let mut vm = GradeVm::new().unwrap();
        vm.set_map(YAML, "apartment.yaml", PGM, "apartment.pgm")
            .unwrap();
        vm.set_model_file(AMCL, "amcl_hand_tuned.yaml").unwrap();
        let (head, tail) = SCANS.as_bytes().split_at(SCANS.len() / 2);
        vm.begin_scans("scans_clinic.csv", SCANS.len() as f64)
            .unwrap();
        let first = vm.push(head).unwrap();
        let e = vm.push(SCANS.as_bytes()).unwrap_err();
        assert!(
            e.0.starts_with(&format!(
                "the log was announced as {} bytes; a slice of {} bytes after {} would bring it to",
                SCANS.len(),
                SCANS.len(),
                head.len()
            )),
            "{e}"
        );
        let e = vm.finish().unwrap_err();
        assert!(
            e.0.contains(&format!("but {} have arrived", head.len())),
            "{e}"
        );
        let second = vm.push(tail).unwrap();
        assert!(second.bytes > first.bytes);
        vm.finish().unwrap();
        vm.grade(&GradeConfig::default(), Some(Score::Chapter10), &mut |_| {})
            .unwrap();

        vm.begin_pairs("p.csv", 10.0, Some(8.0)).unwrap();
        let e = vm.push(&[b'0'; 67]).unwrap_err();
        assert!(e.0.contains("announced as 10 bytes"), "{e}");
    }

    #[test]
    fn bad_files_and_bad_order_are_messages() {
        let mut vm = GradeVm::new().unwrap();
        let e = vm.begin_scans("s.csv", 10.0).unwrap_err();
        assert!(e.0.contains("needs its map"), "{e}");
        let e = vm
            .set_map(
                &YAML.replace("0.05", "x"),
                "apartment.yaml",
                PGM,
                "apartment.pgm",
            )
            .unwrap_err();
        assert!(
            e.0.starts_with("apartment.yaml line 3: 'resolution'"),
            "{e}"
        );
        let e = vm
            .grade(&GradeConfig::default(), None, &mut |_| {})
            .unwrap_err();
        assert!(e.0.contains("first"), "{e}");
        vm.set_map(YAML, "apartment.yaml", PGM, "apartment.pgm")
            .unwrap();
        vm.begin_scans("s.csv", SCANS.len() as f64).unwrap();
        let e = vm.push(b"x,y\n1,2\n").unwrap_err();
        assert!(e.0.starts_with("s.csv line 1, column 'theta'"), "{e}");
        let e = vm.set_hand_tuned(0.05).unwrap_err();
        assert!(e.0.contains("before the log"), "{e}");
        let e = vm.begin_pairs("p.csv", -1.0, None).unwrap_err();
        assert!(e.0.contains("file size"), "{e}");
        let e = GradeVm::check_size("big.yaml", "yaml", 5e6).unwrap_err();
        assert!(
            e.0.starts_with("big.yaml: the file has 5000000 bytes, more than the 4194304"),
            "{e}"
        );
        assert!(GradeVm::check_size("m.pgm", "pgm", 32_015.0).is_ok());
        assert!(GradeVm::check_size("m.pgm", "png", 1.0).is_err());
        let options = GradeOptions {
            pit_seed: Some("12x".into()),
            ..GradeOptions::default()
        };
        assert!(options.config().unwrap_err().0.contains("PIT seed"));
        let options = GradeOptions {
            pit_seed: Some("18446744073709551615".into()),
            write: Some("em".into()),
            ..GradeOptions::default()
        };
        let c = options.config().unwrap();
        assert_eq!((c.pit_seed, c.write), (Some(u64::MAX), Some(GradeRow::Em)));
    }

    #[test]
    fn a_row_view_must_have_fifteen_finite_bins() {
        let nominal: Vec<f64> = (1..=15).map(|b| b as f64 / 15.0).collect();
        let counts = vec![1.0; 15];
        let row = GradeRowView {
            label: "x",
            ece: 0.02,
            pit_chi2: 10.0,
            n: 15.0,
            nominal: &nominal,
            empirical: &nominal,
            histogram: &counts,
        };
        let snap = row.snapshot().unwrap();
        assert_eq!(snap.reliability.len(), 15);
        assert_eq!(snap.pit_histogram, vec![1; 15]);
        let short = GradeRowView {
            histogram: &counts[1..],
            ..row.clone()
        };
        assert!(short.snapshot().is_err());
        let half = vec![0.5; 15];
        let not_counts = GradeRowView {
            histogram: &half,
            ..row.clone()
        };
        assert!(not_counts.snapshot().is_err());
        let bad = GradeRowView {
            ece: f64::NAN,
            ..row
        };
        assert!(bad.snapshot().is_err());
    }
}
