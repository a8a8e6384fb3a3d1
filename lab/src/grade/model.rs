//! The model a grade grades, as the user names it: the opening slider's family (the
//! engineer's hand-tuned model at a chosen width), a beam-model parameter set typed in, an
//! nav2 AMCL parameter file (`laser_model_type: beam | likelihood_field`, graded as it
//! stands), or a model file this grade wrote (`inloop-beam-model-v1`).
//!
//! What is graded is Chapter 10's density with those parameters: the four-part
//! [`BeamModel`] (weights that do not sum to one are normalized, with a warning) or the
//! [`LikelihoodField`]'s per-beam face (Exercise 6). nav2's own code scores beams with the
//! same parameters but without the densities' normalizing constants; a PIT needs a proper
//! CDF, so the proper density is what can be graded.

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use super::data::RangeWindow;
use super::error::GradeResult;
use super::input::{check_file_size, FileKind};
use crate::book::BOOK_HAND_TUNED;
use crate::world::LikelihoodField;
use inloop_core::{
    BeamModel, BeamParams, BeamScore, ObservationModel, ScaleFamily, WEIGHT_SUM_TOLERANCE,
};
use inloop_files::amcl::{parse_amcl_params, AmclFile, AmclKey, AmclParams, LaserModel};
use inloop_files::{ErrorKind, Field, JsonReader, RobotFileError, Warning};

/// The label of the file [`ModelChoice::nav2_defaults`] stands for.
pub const NAV2_DEFAULTS_FILE: &str = "nav2_defaults.yaml";

/// The tag of a model file ([`super::model_json`] writes it).
pub const MODEL_FORMAT: &str = "inloop-beam-model-v1";

/// A model a grade can grade and fit: one of Chapter 10's two laser models.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GradeModel {
    /// The four-part beam mixture (`laser_model_type: beam`).
    Beam(BeamModel),
    /// The likelihood field's per-beam face (`laser_model_type: likelihood_field`).
    LikelihoodField(LikelihoodField),
}

impl GradeModel {
    /// AMCL's name for the model's type.
    pub fn laser_model(&self) -> LaserModel {
        match self {
            GradeModel::Beam(_) => LaserModel::Beam,
            GradeModel::LikelihoodField(_) => LaserModel::LikelihoodField,
        }
    }

    /// The width of the hit Gaussian, metres.
    pub fn sigma_hit(&self) -> f64 {
        match self {
            GradeModel::Beam(m) => m.sigma_hit(),
            GradeModel::LikelihoodField(m) => m.sigma_hit(),
        }
    }

    /// The maximum range, metres.
    pub fn max_range(&self) -> f64 {
        match self {
            GradeModel::Beam(m) => m.max_range(),
            GradeModel::LikelihoodField(m) => m.max_range(),
        }
    }
}

/// EM's fit, a beam model, as a model the grade grades (what the pipeline's EM row holds).
impl From<BeamModel> for GradeModel {
    fn from(m: BeamModel) -> GradeModel {
        GradeModel::Beam(m)
    }
}

macro_rules! forward {
    ($self:ident, $m:ident => $e:expr) => {
        match $self {
            GradeModel::Beam($m) => $e,
            GradeModel::LikelihoodField($m) => $e,
        }
    };
}

impl ObservationModel for GradeModel {
    fn beam_log_density(&self, z: f64, z_star: f64) -> f64 {
        forward!(self, m => m.beam_log_density(z, z_star))
    }
    fn beam_cdf(&self, z: f64, z_star: f64) -> f64 {
        forward!(self, m => m.beam_cdf(z, z_star))
    }
    fn beam_atom(&self, z: f64, z_star: f64) -> f64 {
        forward!(self, m => m.beam_atom(z, z_star))
    }
    fn beam_score(&self, z: f64, z_star: f64) -> BeamScore {
        forward!(self, m => m.beam_score(z, z_star))
    }
    fn beam_scores(&self, eval: &[(f64, f64)], out: &mut [BeamScore]) {
        forward!(self, m => m.beam_scores(eval, out))
    }
}

impl ScaleFamily for GradeModel {
    /// The temperature widens the hit Gaussian of either model.
    fn scaled(&self, s: f64) -> GradeModel {
        match self {
            GradeModel::Beam(m) => GradeModel::Beam(m.scaled(s)),
            GradeModel::LikelihoodField(m) => GradeModel::LikelihoodField(m.scaled(s)),
        }
    }
}

/// The model to grade, as named before the readings fix the maximum range.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelChoice {
    /// The opening slider's family: the chapter's hand-tuned model at this `sigma_hit`.
    HandTuned {
        /// Claimed width, metres.
        sigma_hit: f64,
    },
    /// A beam model typed in (the maximum range comes from the readings).
    Beam(BeamParams),
    /// An nav2 AMCL parameter file, graded as it stands.
    Amcl {
        /// The file's label.
        file: String,
        /// Its text (the calibrated file is written as an edit of it).
        text: String,
        /// What it says.
        parsed: AmclFile,
    },
    /// A model file this grade wrote (`inloop-beam-model-v1`).
    ModelFile {
        /// The file's label.
        file: String,
        /// The model, at the maximum range the file states.
        model: GradeModel,
    },
}

/// A model resolved against the readings' maximum range.
#[derive(Debug, Clone, PartialEq)]
pub struct ResolvedModel {
    /// The model graded.
    pub model: GradeModel,
    /// The short exponential's rate EM starts from when the model has none (a
    /// likelihood field: the AMCL file's `lambda_short`).
    pub lambda_short: f64,
    /// Notes on how the model was read (weights normalized, a maximum range changed).
    pub warnings: Vec<Warning>,
}

fn weights_sum_to_one(sum: f64) -> bool {
    (sum - 1.0).abs() <= WEIGHT_SUM_TOLERANCE
}

/// A beam model from possibly unnormalized weights: kept bit for bit when they already
/// sum to one, normalized (with a warning against `file`) otherwise.
fn beam_model(
    p: &BeamParams,
    max_range: f64,
    file: &str,
    warnings: &mut Vec<Warning>,
) -> GradeResult<BeamModel> {
    let sum = p.weight_sum();
    if weights_sum_to_one(sum) {
        if let Some(m) = BeamModel::from_normalized(*p, max_range) {
            return Ok(m);
        }
    } else {
        warnings.push(Warning::new(
            file,
            None,
            None,
            format!("the beam model's weights sum to {sum}; they are graded divided by that sum"),
        ));
    }
    Ok(BeamModel::new(*p, max_range)?)
}

/// A likelihood field from possibly unnormalized weights: kept bit for bit when they
/// already sum to one, normalized (with a warning against `file`) otherwise.
fn likelihood_field(
    z_hit: f64,
    z_rand: f64,
    sigma_hit: f64,
    max_range: f64,
    file: &str,
    warnings: &mut Vec<Warning>,
) -> GradeResult<LikelihoodField> {
    let sum = z_hit + z_rand;
    if weights_sum_to_one(sum) {
        return Ok(LikelihoodField::from_normalized(
            z_hit, z_rand, sigma_hit, max_range,
        )?);
    }
    warnings.push(Warning::new(
        file,
        None,
        None,
        format!("the likelihood field's z_hit + z_rand sum to {sum}; they are graded divided by that sum"),
    ));
    Ok(LikelihoodField::new(z_hit, z_rand, sigma_hit, max_range)?)
}

impl ModelChoice {
    /// What AMCL runs with when no parameter file is given: nav2's defaults
    /// ([`AmclParams::NAV2_DEFAULTS`], a likelihood field), as the file
    /// `nav2_defaults.yaml` that holds them (so the calibrated file is a fresh `amcl:`
    /// section).
    pub fn nav2_defaults() -> GradeResult<ModelChoice> {
        let text = inloop_files::amcl::write_amcl_params(&AmclParams::NAV2_DEFAULTS)?;
        ModelChoice::from_file(&text, NAV2_DEFAULTS_FILE)
    }

    /// Reads a model file: an AMCL parameter file, or a model file a grade wrote (told
    /// apart by its `format` key).
    pub fn from_file(text: &str, file: &str) -> GradeResult<ModelChoice> {
        check_file_size(file, FileKind::Yaml, text.len() as u64)?;
        if let Some(model) = read_model_file(text, file)? {
            return Ok(ModelChoice::ModelFile {
                file: file.to_string(),
                model,
            });
        }
        Ok(ModelChoice::Amcl {
            file: file.to_string(),
            text: text.to_string(),
            parsed: parse_amcl_params(text, file)?,
        })
    }

    /// The window an AMCL file puts on the readings (its positive `laser_max_range` and
    /// `laser_min_range`); none for the other choices.
    pub fn range_window(&self) -> RangeWindow {
        match self {
            ModelChoice::Amcl { parsed, .. } => RangeWindow {
                max_cap: (parsed.params.laser_max_range > 0.0)
                    .then_some(parsed.params.laser_max_range),
                min_floor: (parsed.params.laser_min_range > 0.0)
                    .then_some(parsed.params.laser_min_range),
            },
            _ => RangeWindow::default(),
        }
    }

    /// A one-line description for reports.
    pub fn describe(&self) -> String {
        match self {
            ModelChoice::HandTuned { sigma_hit } => {
                format!("the chapter's hand-tuned beam model at sigma_hit = {sigma_hit} m")
            }
            ModelChoice::Beam(_) => "a beam model typed in".to_string(),
            ModelChoice::Amcl { file, parsed, .. } => format!(
                "the AMCL parameter file {file} (laser_model_type {})",
                parsed.params.laser_model_type.as_str()
            ),
            ModelChoice::ModelFile { file, .. } => format!("the model file {file}"),
        }
    }

    /// The file the choice came from, if any.
    pub fn file(&self) -> Option<&str> {
        match self {
            ModelChoice::Amcl { file, .. } | ModelChoice::ModelFile { file, .. } => Some(file),
            _ => None,
        }
    }

    /// A stable identifier of the kind of choice (reports, the page).
    pub fn kind(&self) -> &'static str {
        match self {
            ModelChoice::HandTuned { .. } => "hand_tuned",
            ModelChoice::Beam(_) => "typed",
            ModelChoice::Amcl { .. } => "amcl",
            ModelChoice::ModelFile { .. } => "model_file",
        }
    }

    /// The model at the readings' maximum range `max_range`.
    pub fn resolve(&self, max_range: f64) -> GradeResult<ResolvedModel> {
        let mut warnings = Vec::new();
        let (model, lambda_short) = match self {
            ModelChoice::HandTuned { sigma_hit } => {
                let m = BOOK_HAND_TUNED
                    .with_sigma_hit(*sigma_hit)?
                    .with_max_range(max_range)?;
                (GradeModel::Beam(m), m.lambda_short())
            }
            ModelChoice::Beam(p) => (
                GradeModel::Beam(beam_model(p, max_range, "the typed model", &mut warnings)?),
                p.lambda_short,
            ),
            ModelChoice::Amcl { file, parsed, .. } => {
                let a: &AmclParams = &parsed.params;
                // Chapter 10's densities do not read the likelihood field's distance
                // cap (only the nav2 score does), so its default is not news here.
                let defaulted: Vec<AmclKey> = parsed
                    .defaulted
                    .iter()
                    .copied()
                    .filter(|&k| k != AmclKey::LaserLikelihoodMaxDist)
                    .collect();
                if !defaulted.is_empty() {
                    let taken: Vec<String> = defaulted
                        .iter()
                        .map(|&k| match (k, AmclParams::NAV2_DEFAULTS.float(k)) {
                            (_, Some(v)) => format!("{} = {v}", k.name()),
                            (AmclKey::MaxBeams, None) => {
                                format!("max_beams = {}", AmclParams::NAV2_DEFAULTS.max_beams)
                            }
                            (_, None) => format!(
                                "{} = {}",
                                k.name(),
                                AmclParams::NAV2_DEFAULTS.laser_model_type.as_str()
                            ),
                        })
                        .collect();
                    warnings.push(Warning::new(
                        file,
                        None,
                        None,
                        format!("not in the file, so nav2's defaults: {}", taken.join(", ")),
                    ));
                }
                match a.laser_model_type {
                    LaserModel::Beam => {
                        let p = a.beam_params();
                        (
                            GradeModel::Beam(beam_model(&p, max_range, file, &mut warnings)?),
                            a.lambda_short,
                        )
                    }
                    LaserModel::LikelihoodField => {
                        let lf = likelihood_field(
                            a.z_hit,
                            a.z_rand,
                            a.sigma_hit,
                            max_range,
                            file,
                            &mut warnings,
                        )?;
                        (GradeModel::LikelihoodField(lf), a.lambda_short)
                    }
                }
            }
            ModelChoice::ModelFile { file, model } => {
                if model.max_range().to_bits() != max_range.to_bits() {
                    warnings.push(Warning::new(
                        file,
                        None,
                        Some(Field::Key("max_range".to_string())),
                        format!(
                            "the model's max_range {} m is replaced by the readings' {max_range} m",
                            model.max_range()
                        ),
                    ));
                }
                let m = match model {
                    GradeModel::Beam(b) => GradeModel::Beam(b.with_max_range(max_range)?),
                    GradeModel::LikelihoodField(lf) => {
                        GradeModel::LikelihoodField(LikelihoodField::from_normalized(
                            lf.z_hit(),
                            lf.z_rand(),
                            lf.sigma_hit(),
                            max_range,
                        )?)
                    }
                };
                let lambda = match model {
                    GradeModel::Beam(b) => b.lambda_short(),
                    GradeModel::LikelihoodField(_) => BOOK_HAND_TUNED.lambda_short(),
                };
                (m, lambda)
            }
        };
        Ok(ResolvedModel {
            model,
            lambda_short,
            warnings,
        })
    }
}

/// A value of a model file's top-level object, where it stands (1-based line).
enum ModelValue {
    Number(f64),
    Text(String),
    Other,
}

/// The longest string a model file's value may be (its tags are far shorter).
const MAX_MODEL_STRING: usize = 256;

/// The top-level fields of `text` if it is a JSON object, in order, each with its line;
/// `None` if it is not JSON (then it is an AMCL file, whose reader names its faults).
fn model_fields(text: &str, file: &str) -> Option<Vec<(String, usize, ModelValue)>> {
    let mut r = JsonReader::new(file, text);
    if r.peek() != Some(b'{') {
        return None;
    }
    let mut fields = Vec::new();
    let mut members = r.begin_object("a JSON object").ok()?;
    while let Some(key) = r.next_key(&mut members, MAX_MODEL_STRING).ok()? {
        let line = match r.peek() {
            Some(_) => r.position().0,
            None => return None,
        };
        let value = match r.peek() {
            Some(b'"') => ModelValue::Text(r.string(MAX_MODEL_STRING).ok()?),
            Some(b'-' | b'0'..=b'9') => ModelValue::Number(r.number("a value").ok()?),
            _ => {
                r.skip_value().ok()?;
                ModelValue::Other
            }
        };
        fields.push((key, line, value));
    }
    r.end("the object").ok()?;
    Some(fields)
}

/// A model file (`{"format": "inloop-beam-model-v1", ...}`, JSON, read by the one JSON
/// reader), or `None` if the text is not a JSON object with a `format` key (then it is an
/// AMCL file). Each fault names the key at fault and its line.
fn read_model_file(text: &str, file: &str) -> GradeResult<Option<GradeModel>> {
    let Some(fields) = model_fields(text, file) else {
        return Ok(None);
    };
    let find = |key: &str| fields.iter().find(|(k, _, _)| k == key);
    if find("format").is_none() {
        return Ok(None);
    }
    let fault = |kind, key: &str, line: Option<usize>, message: String| {
        RobotFileError::new(kind, file, line, Some(Field::Key(key.to_string())), message)
    };
    for (k, (key, line, _)) in fields.iter().enumerate() {
        if fields[..k].iter().any(|(other, _, _)| other == key) {
            return Err(fault(
                ErrorKind::Duplicate,
                key,
                Some(*line),
                format!("'{key}' is given twice in the model file"),
            )
            .into());
        }
    }
    let entry = |key: &str| {
        find(key).ok_or_else(|| {
            fault(
                ErrorKind::Missing,
                key,
                None,
                format!("'{key}' is missing from the model file"),
            )
        })
    };
    let text_of = |key: &str| -> GradeResult<(&str, usize)> {
        match entry(key)? {
            (_, line, ModelValue::Text(t)) => Ok((t.as_str(), *line)),
            (_, line, _) => Err(fault(
                ErrorKind::Type,
                key,
                Some(*line),
                format!("expected a string for '{key}'"),
            )
            .into()),
        }
    };
    let number = |key: &str| -> GradeResult<f64> {
        match entry(key)? {
            (_, _, ModelValue::Number(v)) if v.is_finite() => Ok(*v),
            (_, line, ModelValue::Number(v)) => Err(fault(
                ErrorKind::Value,
                key,
                Some(*line),
                format!("'{key}' must be a finite number, got {v}"),
            )
            .into()),
            (_, line, _) => Err(fault(
                ErrorKind::Type,
                key,
                Some(*line),
                format!("expected a number for '{key}'"),
            )
            .into()),
        }
    };
    let (tag, tag_line) = text_of("format")?;
    if tag != MODEL_FORMAT {
        return Err(fault(
            ErrorKind::Value,
            "format",
            Some(tag_line),
            format!("'format' is {tag:?}; a model file is {MODEL_FORMAT:?}"),
        )
        .into());
    }
    let (kind, kind_line) = text_of("laser_model_type")?;
    // A value core refuses is pointed at by the key core names; a fault of the weights
    // together (their sum) at the first of them.
    let at_key = |first: &'static str| {
        move |e: super::error::GradeError| match e {
            super::error::GradeError::Compute(c) => {
                let named = find(c.what()).map(|(k, _, _)| k.as_str());
                let key = named.unwrap_or(first);
                fault(
                    ErrorKind::Value,
                    key,
                    find(key).map(|(_, line, _)| *line),
                    format!("{c}"),
                )
                .into()
            }
            other => other,
        }
    };
    let mut ignored = Vec::new();
    let model = match kind {
        "beam" => {
            let p = BeamParams {
                z_hit: number("z_hit")?,
                z_short: number("z_short")?,
                z_max: number("z_max")?,
                z_rand: number("z_rand")?,
                sigma_hit: number("sigma_hit")?,
                lambda_short: number("lambda_short")?,
            };
            let max_range = number("max_range")?;
            GradeModel::Beam(
                beam_model(&p, max_range, file, &mut ignored).map_err(at_key("z_hit"))?,
            )
        }
        "likelihood_field" => GradeModel::LikelihoodField(
            likelihood_field(
                number("z_hit")?,
                number("z_rand")?,
                number("sigma_hit")?,
                number("max_range")?,
                file,
                &mut ignored,
            )
            .map_err(at_key("z_hit"))?,
        ),
        other => {
            return Err(fault(
                ErrorKind::Value,
                "laser_model_type",
                Some(kind_line),
                format!("'laser_model_type' is {other:?}; write beam or likelihood_field"),
            )
            .into())
        }
    };
    Ok(Some(model))
}
