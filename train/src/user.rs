//! learn_observation_model on a robot's own readings (`./build.sh weights --data s.csv
//! --map m.yaml ...`): the readings read, ray cast and split by scan exactly as the lab's
//! grade reads them (`inloop_lab::grade`), BeamNet learned on the fit scans, its
//! temperature on the validation scans, and every model graded on the held-out scans with
//! the grade's PIT seed, so the learned rows sit beside the grade's in one table.

use std::fs::File;
use std::io::Read;
use std::path::Path;

use inloop_core::weights::WeightsFile;
use inloop_core::{calibrate, checksum, CalibrationReport, Rng};
use inloop_files::map::{parse_map_yaml, resolve_image_path};
use inloop_lab::grade::{
    check_file_size, file_label, grade, split_readings, FileKind, Grade, GradeConfig, GradeMap,
    ModelChoice, PairReader, Readings, ScanReader, Split,
};

use crate::data::{SensorChoice, Splits};
use crate::error::{TrainError, TrainResult};
use crate::learn::{learn_from_splits, Fit, LearnConfig};

/// Where a robot's readings come from.
#[derive(Debug, Clone, PartialEq)]
pub enum UserLog {
    /// A scan log and the map its poses are in (the map's YAML; its image is found from it).
    Scans {
        /// The scan CSV.
        scans: String,
        /// The map YAML.
        map: String,
    },
    /// A `z_star, z` pair CSV; `max_range` unless the file states it.
    Pairs {
        /// The pair CSV.
        pairs: String,
        /// The maximum range, metres.
        max_range: Option<f64>,
    },
}

/// A robot's readings, split by scan as the grade splits them.
pub struct UserData {
    /// The readings.
    pub readings: Readings,
    /// Fit, validation and held out.
    pub split: Split,
    /// The model the grade grades beside the learned one (an AMCL file, or nav2's defaults).
    pub choice: ModelChoice,
    /// The grade's configuration (seeds).
    pub config: GradeConfig,
}

fn grade_error(e: inloop_lab::grade::GradeError) -> TrainError {
    TrainError::Usage(e.to_string())
}

fn read_checked(path: &str, kind: FileKind) -> TrainResult<Vec<u8>> {
    let size = std::fs::metadata(path)
        .map_err(|e| TrainError::io(path, e))?
        .len();
    check_file_size(file_label(path), kind, size).map_err(|e| TrainError::Usage(e.to_string()))?;
    std::fs::read(path).map_err(|e| TrainError::io(path, e))
}

fn read_text(path: &str) -> TrainResult<String> {
    String::from_utf8(read_checked(path, FileKind::Yaml)?)
        .map_err(|_| TrainError::Usage(format!("{}: not UTF-8 text", file_label(path))))
}

/// Streams `path` through `push` in 1 MiB chunks (the file is never held whole).
fn stream(path: &str, mut push: impl FnMut(&[u8]) -> TrainResult<()>) -> TrainResult<()> {
    let size = std::fs::metadata(path)
        .map_err(|e| TrainError::io(path, e))?
        .len();
    check_file_size(file_label(path), FileKind::Log, size)
        .map_err(|e| TrainError::Usage(e.to_string()))?;
    let mut file = File::open(path).map_err(|e| TrainError::io(path, e))?;
    let mut buffer = vec![0u8; 1 << 20];
    loop {
        let n = file
            .read(&mut buffer)
            .map_err(|e| TrainError::io(path, e))?;
        if n == 0 {
            return Ok(());
        }
        push(&buffer[..n])?;
    }
}

/// Reads and splits a robot's readings; `model` is an AMCL or model file (its range
/// limits apply to the readings, and it is graded beside the learned model), nav2's
/// defaults when `None`.
pub fn load_user_data(
    log: &UserLog,
    model: Option<&str>,
    config: GradeConfig,
) -> TrainResult<UserData> {
    let choice = match model {
        Some(path) => ModelChoice::from_file(&read_text(path)?, file_label(path)),
        None => ModelChoice::nav2_defaults(),
    }
    .map_err(grade_error)?;
    let window = choice.range_window();
    let usage = |e: inloop_files::RobotFileError| TrainError::Usage(e.to_string());
    let readings = match log {
        UserLog::Pairs { pairs, max_range } => {
            let mut reader = PairReader::new(file_label(pairs), *max_range, window);
            stream(pairs, |b| reader.push(b).map_err(usage))?;
            reader.finish().map_err(grade_error)?
        }
        UserLog::Scans { scans, map } => {
            let yaml = read_text(map)?;
            let meta = parse_map_yaml(&yaml, file_label(map)).map_err(usage)?;
            let pgm_path = resolve_image_path(map, &meta.image);
            let pgm = read_checked(&pgm_path, FileKind::Pgm)?;
            let grid = GradeMap::load(&yaml, file_label(map), &pgm, file_label(&pgm_path))
                .map_err(grade_error)?;
            let mut reader = ScanReader::new(file_label(scans), &grid, window);
            stream(scans, |b| reader.push(b).map_err(usage))?;
            reader.finish().map_err(grade_error)?
        }
    };
    let split = split_readings(&readings, config.seed).map_err(grade_error)?;
    Ok(UserData {
        readings,
        split,
        choice,
        config,
    })
}

/// What learning on a robot's readings gives: the net, the grade of the other models on
/// the same held-out scans, and the weights file the Clinic loads.
pub struct UserLearned {
    /// The learned model and its reports (held out, the grade's PIT seed).
    pub fit: Fit,
    /// The lab's grade of the model beside it.
    pub grade: Grade,
    /// The weights file (`inloop-beamnet-v1`), temperature included.
    pub weights: WeightsFile,
}

/// learn_observation_model on `data`: the committed configuration's descent and lambda
/// grid (with `steps` AdamW steps if given), the grade's PIT seed for every report.
pub fn learn_user(
    data: &UserData,
    steps: Option<usize>,
    report_every: usize,
) -> TrainResult<UserLearned> {
    let mut config = LearnConfig::committed(SensorChoice::Clinic);
    config.pit_seed = data.config.pit_seed();
    if let Some(steps) = steps {
        config.train.steps = steps;
    }
    let splits = Splits {
        train: data.split.fit.clone(),
        validation: data.split.validation.clone(),
        test: data.split.held_out.clone(),
    };
    let max_range = data.readings.max_range;
    let fit = learn_from_splits(&splits, max_range, &config, "data", report_every)?;
    let grade =
        grade(&data.readings, &data.choice, &data.config, &mut |_| {}).map_err(grade_error)?;
    let weights = WeightsFile {
        hidden: config.train.hidden,
        max_range,
        lambda_short: fit.model.lambda_short(),
        temperature: fit.temperature.scale,
        checksum: checksum(&fit.params),
        params: fit.params.clone(),
    };
    Ok(UserLearned {
        fit,
        grade,
        weights,
    })
}

/// The held-out table: the grade's four rows and the learned model's two, every one
/// graded on the same held-out readings with the same PIT seed.
pub fn user_table(learned: &UserLearned) -> Vec<(String, CalibrationReport)> {
    let mut rows: Vec<(String, CalibrationReport)> = learned
        .grade
        .rows
        .iter()
        .map(|r| (r.row.label().to_string(), r.report.clone()))
        .collect();
    rows.push((
        "learned BeamNet".to_string(),
        learned.fit.test_before.clone(),
    ));
    rows.push((
        format!(
            "learned BeamNet + temperature (s = {:.4})",
            learned.fit.temperature.scale
        ),
        learned.fit.test_after.clone(),
    ));
    rows
}

/// Grades a model on `data`'s held-out readings with the grade's PIT seed (what every row
/// of [`user_table`] is).
pub fn grade_held_out<M: inloop_core::ObservationModel>(
    model: &M,
    data: &UserData,
) -> TrainResult<CalibrationReport> {
    Ok(calibrate(
        model,
        &data.split.held_out,
        &mut Rng::seed_from_u64(data.config.pit_seed()),
    )?)
}

/// Writes the weights file as JSON.
pub fn write_weights(path: &Path, weights: &WeightsFile) -> TrainResult<()> {
    std::fs::write(path, crate::json::to_json(weights) + "\n")
        .map_err(|e| TrainError::io(path.display().to_string(), e))
}
