//! nav2 AMCL parameters: the laser-model settings read from a nav2 params file, an
//! in-place writer that changes only the values asked for, and a from-scratch writer.
//!
//! # Where the parameters are looked for
//!
//! 1. a top-level `amcl:` (or `/amcl:`) node section holding a `ros__parameters:` mapping,
//!    possibly among other nodes' sections (nav2's `nav2_params.yaml` layout);
//! 2. else a top-level `ros__parameters:` mapping (a file for one node);
//! 3. else, if no top-level value holds a `ros__parameters:`, the whole file as a flat
//!    parameter mapping (`z_hit: 0.5` at the top level).
//!
//! A file that configures other nodes but not `amcl` is an error. Wildcard `/**:`
//! sections are not read.
//!
//! # Values and defaults
//!
//! Missing keys take nav2's defaults, from `AmclNode::initParameters` in
//! `nav2_amcl/src/amcl_node.cpp` (ros-navigation/navigation2 at a3a97043, rolling; the
//! humble and jazzy branches declare the same values), also the values in
//! `nav2_bringup/params/nav2_params.yaml`: see [`AmclParams::NAV2_DEFAULTS`]. Numbers must
//! be plain YAML numbers, as ROS's parameter parser reads them (a quoted `"0.5"` is a
//! string there). An integer where nav2 declares a double (`z_hit: 1`) is read, with a
//! warning that ROS 2 itself refuses a parameter whose type differs from its declared one.

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use super::error::{ErrorKind, Field, RobotFileError, Warning};
use super::text::{fmt_f64, show};
use super::yaml::{
    describe, parse_yaml, Resolved, ScalarStyle, YamlDoc, YamlMap, YamlNode, YamlValue,
};
use inloop_core::BeamParams;

/// The laser model AMCL weights particles with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LaserModel {
    /// `beam`: the four-part beam model (hit, short, max, random).
    Beam,
    /// `likelihood_field` (and `likelihood_field_prob`, read as this with a warning).
    LikelihoodField,
}

impl LaserModel {
    /// The nav2 spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            LaserModel::Beam => "beam",
            LaserModel::LikelihoodField => "likelihood_field",
        }
    }
}

/// The laser-model parameters of nav2's AMCL that the grader uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AmclParams {
    /// `laser_model_type`.
    pub laser_model_type: LaserModel,
    /// `z_hit`: weight of the Gaussian hit component.
    pub z_hit: f64,
    /// `z_short`: weight of the exponential short-reading component (beam model).
    pub z_short: f64,
    /// `z_max`: weight of the max-range component (beam model).
    pub z_max: f64,
    /// `z_rand`: weight of the uniform random component.
    pub z_rand: f64,
    /// `sigma_hit`: standard deviation of the hit component (m).
    pub sigma_hit: f64,
    /// `lambda_short`: rate of the short component (1/m).
    pub lambda_short: f64,
    /// `laser_max_range` (m); ≤ 0 means "use the scan's range_max".
    pub laser_max_range: f64,
    /// `laser_min_range` (m); ≤ 0 means "use the scan's range_min".
    pub laser_min_range: f64,
    /// `laser_likelihood_max_dist` (m): the likelihood field's distance cap (nav2 reads a
    /// negative value as 2.0).
    pub laser_likelihood_max_dist: f64,
    /// `max_beams`: how many beams of each scan AMCL uses (evenly spaced).
    pub max_beams: i64,
}

impl AmclParams {
    /// nav2's defaults (`AmclNode::initParameters`): likelihood_field, z_hit 0.5, z_short
    /// 0.05, z_max 0.05, z_rand 0.5, sigma_hit 0.2, lambda_short 0.1, laser_max_range 100.0,
    /// laser_min_range −1.0, laser_likelihood_max_dist 2.0, max_beams 60.
    pub const NAV2_DEFAULTS: AmclParams = AmclParams {
        laser_model_type: LaserModel::LikelihoodField,
        z_hit: 0.5,
        z_short: 0.05,
        z_max: 0.05,
        z_rand: 0.5,
        sigma_hit: 0.2,
        lambda_short: 0.1,
        laser_max_range: 100.0,
        laser_min_range: -1.0,
        laser_likelihood_max_dist: 2.0,
        max_beams: 60,
    };

    /// The file's six beam-model numbers as core's [`BeamParams`] (what the grade checks
    /// and grades); the one conversion from nav2's names, [`AmclUpdate::beam`] the other way.
    pub fn beam_params(&self) -> BeamParams {
        BeamParams {
            z_hit: self.z_hit,
            z_short: self.z_short,
            z_max: self.z_max,
            z_rand: self.z_rand,
            sigma_hit: self.sigma_hit,
            lambda_short: self.lambda_short,
        }
    }

    /// The max range AMCL uses for a scan reporting `scan_range_max`, as in
    /// `AmclNode::laserReceived`: `min(scan, laser_max_range)` when `laser_max_range > 0`.
    pub fn effective_range_max(&self, scan_range_max: f64) -> f64 {
        if self.laser_max_range > 0.0 && self.laser_max_range < scan_range_max {
            self.laser_max_range
        } else {
            scan_range_max
        }
    }

    /// The min range AMCL uses: `max(scan, laser_min_range)` when `laser_min_range > 0`.
    /// (AMCL then maps readings `≤` it to the max range.)
    pub fn effective_range_min(&self, scan_range_min: f64) -> f64 {
        if self.laser_min_range > 0.0 && self.laser_min_range > scan_range_min {
            self.laser_min_range
        } else {
            scan_range_min
        }
    }

    /// The value of float parameter `key` (`None` for `laser_model_type` and `max_beams`).
    pub fn float(&self, key: AmclKey) -> Option<f64> {
        Some(match key {
            AmclKey::ZHit => self.z_hit,
            AmclKey::ZShort => self.z_short,
            AmclKey::ZMax => self.z_max,
            AmclKey::ZRand => self.z_rand,
            AmclKey::SigmaHit => self.sigma_hit,
            AmclKey::LambdaShort => self.lambda_short,
            AmclKey::LaserMaxRange => self.laser_max_range,
            AmclKey::LaserMinRange => self.laser_min_range,
            AmclKey::LaserLikelihoodMaxDist => self.laser_likelihood_max_dist,
            AmclKey::LaserModelType | AmclKey::MaxBeams => return None,
        })
    }

    fn float_mut(&mut self, key: AmclKey) -> Option<&mut f64> {
        Some(match key {
            AmclKey::ZHit => &mut self.z_hit,
            AmclKey::ZShort => &mut self.z_short,
            AmclKey::ZMax => &mut self.z_max,
            AmclKey::ZRand => &mut self.z_rand,
            AmclKey::SigmaHit => &mut self.sigma_hit,
            AmclKey::LambdaShort => &mut self.lambda_short,
            AmclKey::LaserMaxRange => &mut self.laser_max_range,
            AmclKey::LaserMinRange => &mut self.laser_min_range,
            AmclKey::LaserLikelihoodMaxDist => &mut self.laser_likelihood_max_dist,
            AmclKey::LaserModelType | AmclKey::MaxBeams => return None,
        })
    }
}

impl Default for AmclParams {
    fn default() -> Self {
        Self::NAV2_DEFAULTS
    }
}

/// The parameters this module reads, in the order the writers emit them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AmclKey {
    /// `laser_model_type`.
    LaserModelType,
    /// `z_hit`.
    ZHit,
    /// `z_short`.
    ZShort,
    /// `z_max`.
    ZMax,
    /// `z_rand`.
    ZRand,
    /// `sigma_hit`.
    SigmaHit,
    /// `lambda_short`.
    LambdaShort,
    /// `laser_max_range`.
    LaserMaxRange,
    /// `laser_min_range`.
    LaserMinRange,
    /// `laser_likelihood_max_dist`.
    LaserLikelihoodMaxDist,
    /// `max_beams`.
    MaxBeams,
}

impl AmclKey {
    /// Every key, in writing order.
    pub const ALL: [AmclKey; 11] = [
        AmclKey::LaserModelType,
        AmclKey::ZHit,
        AmclKey::ZShort,
        AmclKey::ZMax,
        AmclKey::ZRand,
        AmclKey::SigmaHit,
        AmclKey::LambdaShort,
        AmclKey::LaserMaxRange,
        AmclKey::LaserMinRange,
        AmclKey::LaserLikelihoodMaxDist,
        AmclKey::MaxBeams,
    ];

    /// The parameter's name in the file.
    pub fn name(self) -> &'static str {
        match self {
            AmclKey::LaserModelType => "laser_model_type",
            AmclKey::ZHit => "z_hit",
            AmclKey::ZShort => "z_short",
            AmclKey::ZMax => "z_max",
            AmclKey::ZRand => "z_rand",
            AmclKey::SigmaHit => "sigma_hit",
            AmclKey::LambdaShort => "lambda_short",
            AmclKey::LaserMaxRange => "laser_max_range",
            AmclKey::LaserMinRange => "laser_min_range",
            AmclKey::LaserLikelihoodMaxDist => "laser_likelihood_max_dist",
            AmclKey::MaxBeams => "max_beams",
        }
    }

    fn from_name(name: &str) -> Option<AmclKey> {
        AmclKey::ALL.iter().copied().find(|k| k.name() == name)
    }
}

/// Other parameters nav2's AMCL declares (`initParameters`) or nav2 nodes accept, so a
/// near-miss spelling of ours is only flagged when it is none of these.
const OTHER_AMCL_PARAMS: [&str; 38] = [
    "alpha1",
    "alpha2",
    "alpha3",
    "alpha4",
    "alpha5",
    "base_frame_id",
    "beam_skip_distance",
    "beam_skip_error_threshold",
    "beam_skip_threshold",
    "do_beamskip",
    "global_frame_id",
    "set_initial_pose",
    "initial_pose",
    "max_particles",
    "min_particles",
    "odom_frame_id",
    "pf_err",
    "pf_z",
    "recovery_alpha_fast",
    "recovery_alpha_slow",
    "resample_interval",
    "robot_model_type",
    "save_pose_rate",
    "initialize_at_saved_pose",
    "saved_pose_filepath",
    "tf_broadcast",
    "transform_tolerance",
    "update_min_a",
    "update_min_d",
    "first_map_only",
    "always_reset_initial_pose",
    "scan_topic",
    "map_topic",
    "freespace_downsampling",
    "allow_parameter_qos_overrides",
    "random_seed",
    "introspection_mode",
    "use_sim_time",
];

/// Where the parameters were found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ParamsLayout {
    /// Under `<node>: ros__parameters:`, `node` being `amcl` or `/amcl`.
    Node(String),
    /// Under a top-level `ros__parameters:`.
    SingleNode,
    /// At the top level.
    Flat,
}

/// The parameters read from a file, and how.
#[derive(Debug, Clone, PartialEq)]
pub struct AmclFile {
    /// The values (defaults filled in).
    pub params: AmclParams,
    /// The keys absent from the file, which took nav2's defaults.
    pub defaulted: Vec<AmclKey>,
    /// The 1-based line of each key present.
    pub lines: Vec<(AmclKey, usize)>,
    /// Where the parameters were found.
    pub layout: ParamsLayout,
    /// Model substitutions, integer-for-double values, likely misspellings, weight sums.
    pub warnings: Vec<Warning>,
}

impl AmclFile {
    /// The line `key` was read from, if it was present.
    pub fn line_of(&self, key: AmclKey) -> Option<usize> {
        self.lines.iter().find(|(k, _)| *k == key).map(|(_, l)| *l)
    }
}

/// Where new keys go when a writer must insert them.
#[derive(Debug, Clone)]
struct Insert {
    /// Insert after this 1-based line (0: at the end of the file).
    after_line: usize,
    /// Lines to write first (a missing `ros__parameters:` or whole `amcl:` section).
    prefix: Vec<String>,
    /// Indentation of the key lines.
    indent: usize,
}

struct Located<'d> {
    layout: ParamsLayout,
    params: Option<&'d YamlMap>,
    insert: Insert,
    /// A file for other nodes only: an error for the reader, a new section for the writer.
    no_amcl: Option<Vec<String>>,
}

fn key_err(
    kind: ErrorKind,
    file: &str,
    line: Option<usize>,
    key: &str,
    msg: String,
) -> RobotFileError {
    RobotFileError::new(kind, file, line, Some(Field::Key(key.to_string())), msg)
}

/// The indentation step the file uses (the first nested mapping's indent), default 2.
fn indent_step(root: &YamlMap) -> usize {
    root.entries
        .iter()
        .find_map(|e| match &e.value.value {
            YamlValue::Map(m) if m.indent > root.indent => Some(m.indent - root.indent),
            _ => None,
        })
        .unwrap_or(2)
}

fn locate<'d>(doc: &'d YamlDoc, file: &str) -> Result<Located<'d>, RobotFileError> {
    let root = match &doc.root.value {
        YamlValue::Null => {
            return Ok(Located {
                layout: ParamsLayout::Flat,
                params: None,
                insert: Insert {
                    after_line: 0,
                    prefix: Vec::new(),
                    indent: 0,
                },
                no_amcl: None,
            })
        }
        _ => doc.root_map()?,
    };
    let step = indent_step(root);
    let node = root.get("amcl").or_else(|| root.get("/amcl"));
    // The `ros__parameters` entry of a node mapping `m` (at indent `m_indent`).
    let params_of = |m: &'d YamlMap,
                     node_line: usize,
                     layout: ParamsLayout|
     -> Result<Located<'d>, RobotFileError> {
        let Some(rp) = m.get("ros__parameters") else {
            return Err(key_err(
                ErrorKind::Missing,
                file,
                Some(node_line),
                "ros__parameters",
                "this node section has no 'ros__parameters' block (ROS reads a node's parameters \
                 from `ros__parameters:`)"
                    .to_string(),
            ));
        };
        match &rp.value.value {
            YamlValue::Map(p) => Ok(Located {
                layout,
                params: Some(p),
                insert: Insert {
                    after_line: p.end_line().unwrap_or(rp.key_line),
                    prefix: Vec::new(),
                    indent: p.indent,
                },
                no_amcl: None,
            }),
            YamlValue::Null => Ok(Located {
                layout,
                params: None,
                insert: Insert {
                    after_line: rp.key_line,
                    prefix: Vec::new(),
                    indent: m.indent + step,
                },
                no_amcl: None,
            }),
            v => Err(key_err(
                ErrorKind::Type,
                file,
                Some(rp.value.line),
                "ros__parameters",
                format!(
                    "expected a mapping for 'ros__parameters', got {}",
                    describe(v)
                ),
            )),
        }
    };
    if let Some(e) = node {
        let layout = ParamsLayout::Node(e.key.clone());
        return match &e.value.value {
            YamlValue::Map(m) => params_of(m, e.key_line, layout),
            YamlValue::Null => Ok(Located {
                layout,
                params: None,
                insert: Insert {
                    after_line: e.key_line,
                    prefix: alloc::vec![format!(
                        "{}ros__parameters:",
                        " ".repeat(root.indent + step)
                    )],
                    indent: root.indent + 2 * step,
                },
                no_amcl: None,
            }),
            v => Err(key_err(
                ErrorKind::Type,
                file,
                Some(e.value.line),
                &e.key,
                format!("expected a mapping for '{}', got {}", e.key, describe(v)),
            )),
        };
    }
    if root.get("ros__parameters").is_some() {
        return params_of(root, doc.root.line, ParamsLayout::SingleNode);
    }
    let nodes: Vec<String> = root
        .entries
        .iter()
        .filter(
            |e| matches!(&e.value.value, YamlValue::Map(m) if m.get("ros__parameters").is_some()),
        )
        .map(|e| e.key.clone())
        .collect();
    if !nodes.is_empty() {
        let pad = " ".repeat(root.indent);
        return Ok(Located {
            layout: ParamsLayout::Node("amcl".to_string()),
            params: None,
            insert: Insert {
                after_line: 0,
                prefix: alloc::vec![
                    format!("{pad}amcl:"),
                    format!("{pad}{}ros__parameters:", " ".repeat(step))
                ],
                indent: root.indent + 2 * step,
            },
            no_amcl: Some(nodes),
        });
    }
    Ok(Located {
        layout: ParamsLayout::Flat,
        params: Some(root),
        insert: Insert {
            after_line: root.end_line().unwrap_or(0),
            prefix: Vec::new(),
            indent: root.indent,
        },
        no_amcl: None,
    })
}

/// Edit distance between two short ASCII-ish keys (for spotting misspellings).
fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() > 64 || b.len() > 64 {
        return usize::MAX;
    }
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = alloc::vec![0; b.len() + 1];
    for (i, &ca) in a.iter().enumerate() {
        if let Some(c0) = cur.first_mut() {
            *c0 = i + 1;
        }
        for (j, &cb) in b.iter().enumerate() {
            let sub = prev.get(j).copied().unwrap_or(0) + usize::from(ca != cb);
            let del = prev.get(j + 1).copied().unwrap_or(0) + 1;
            let ins = cur.get(j).copied().unwrap_or(0) + 1;
            if let Some(c) = cur.get_mut(j + 1) {
                *c = sub.min(del).min(ins);
            }
        }
        core::mem::swap(&mut prev, &mut cur);
    }
    prev.last().copied().unwrap_or(0)
}

/// Checks a float value for `key`; shared by the reader and the writers.
fn check_float(key: AmclKey, v: f64) -> Result<(), String> {
    let name = key.name();
    if !v.is_finite() {
        return Err(format!(
            "'{name}' must be a finite number, got {}",
            fmt_f64(v)
        ));
    }
    match key {
        AmclKey::ZHit | AmclKey::ZShort | AmclKey::ZMax | AmclKey::ZRand if v < 0.0 => {
            Err(format!(
                "'{name}' is a mixture weight and cannot be negative, got {}",
                fmt_f64(v)
            ))
        }
        AmclKey::SigmaHit | AmclKey::LambdaShort if v <= 0.0 => {
            Err(format!("'{name}' must be positive, got {}", fmt_f64(v)))
        }
        _ => Ok(()),
    }
}

fn check_beams(v: i64) -> Result<(), String> {
    if v < 2 {
        Err(format!(
            "'max_beams' must be at least 2 (nav2's laser models skip the update below 2), got {v}"
        ))
    } else {
        Ok(())
    }
}

fn check_ranges(p: &AmclParams) -> Result<(), String> {
    if p.laser_min_range > 0.0 && p.laser_max_range > 0.0 && p.laser_min_range >= p.laser_max_range
    {
        Err(format!(
            "'laser_min_range' ({}) must be below 'laser_max_range' ({})",
            fmt_f64(p.laser_min_range),
            fmt_f64(p.laser_max_range)
        ))
    } else {
        Ok(())
    }
}

fn read_model(
    node: &YamlNode,
    file: &str,
    warnings: &mut Vec<Warning>,
) -> Result<LaserModel, RobotFileError> {
    let key = "laser_model_type";
    let text = match &node.value {
        YamlValue::Scalar(s) if matches!(s.resolve(), Resolved::Str(_)) => s.text.as_str(),
        v => {
            return Err(key_err(
                ErrorKind::Type,
                file,
                Some(node.line),
                key,
                format!(
                    "expected a string for '{key}' (beam or likelihood_field), got {}",
                    describe(v)
                ),
            ))
        }
    };
    match text {
        "beam" => Ok(LaserModel::Beam),
        "likelihood_field" => Ok(LaserModel::LikelihoodField),
        "likelihood_field_prob" => {
            warnings.push(Warning::new(
                file,
                Some(node.line),
                Some(Field::Key(key.to_string())),
                "likelihood_field_prob (likelihood field with beam skipping) is graded as \
                 likelihood_field; beam skipping is not modelled"
                    .to_string(),
            ));
            Ok(LaserModel::LikelihoodField)
        }
        other => Err(key_err(
            ErrorKind::Value,
            file,
            Some(node.line),
            key,
            format!(
                "'{key}' must be beam, likelihood_field or likelihood_field_prob, got {} (nav2 \
                 would silently fall back to likelihood_field)",
                show(other)
            ),
        )),
    }
}

/// Reads the AMCL laser-model parameters from a nav2 params file (or a flat mapping).
pub fn parse_amcl_params(text: &str, file: &str) -> Result<AmclFile, RobotFileError> {
    let doc = parse_yaml(text, file)?;
    let loc = locate(&doc, file)?;
    if let Some(nodes) = &loc.no_amcl {
        let mut list: Vec<&str> = nodes.iter().map(String::as_str).take(6).collect();
        if nodes.len() > 6 {
            list.push("...");
        }
        return Err(key_err(
            ErrorKind::Missing,
            file,
            None,
            "amcl",
            format!(
                "no 'amcl' section (`amcl: ros__parameters: ...`): this file configures {}",
                list.join(", ")
            ),
        ));
    }
    let mut params = AmclParams::NAV2_DEFAULTS;
    let mut lines = Vec::new();
    let mut warnings = Vec::new();
    if let Some(map) = loc.params {
        for e in &map.entries {
            let node = &e.value;
            let Some(key) = AmclKey::from_name(&e.key) else {
                let near = AmclKey::ALL
                    .iter()
                    .find(|k| edit_distance(&e.key, k.name()) <= 2);
                if let Some(k) = near {
                    if !OTHER_AMCL_PARAMS.contains(&e.key.as_str()) {
                        warnings.push(Warning::new(
                            file,
                            Some(e.key_line),
                            Some(Field::Key(e.key.clone())),
                            format!(
                                "'{}' is not an AMCL parameter; did you mean '{}'? ignored",
                                e.key,
                                k.name()
                            ),
                        ));
                    }
                }
                continue;
            };
            lines.push((key, e.key_line));
            let name = key.name();
            match key {
                AmclKey::LaserModelType => {
                    params.laser_model_type = read_model(node, file, &mut warnings)?
                }
                AmclKey::MaxBeams => {
                    let v = node.as_i64(file, name)?;
                    check_beams(v)
                        .map_err(|m| key_err(ErrorKind::Value, file, Some(node.line), name, m))?;
                    params.max_beams = v;
                }
                _ => {
                    let v = node.as_f64(file, name)?;
                    check_float(key, v)
                        .map_err(|m| key_err(ErrorKind::Value, file, Some(node.line), name, m))?;
                    if let YamlValue::Scalar(s) = &node.value {
                        if let Resolved::Int(i) = s.resolve() {
                            warnings.push(Warning::new(
                                file,
                                Some(node.line),
                                Some(Field::Key(name.to_string())),
                                format!(
                                    "'{name}' is the integer {i}; nav2 declares it a double and ROS 2 \
                                     refuses a parameter of another type at startup: write {i}.0"
                                ),
                            ));
                        }
                    }
                    if let Some(slot) = params.float_mut(key) {
                        *slot = v;
                    }
                }
            }
        }
    } else {
        warnings.push(Warning::new(
            file,
            None,
            None,
            "no parameters given: every value is nav2's default".to_string(),
        ));
    }
    check_ranges(&params).map_err(|m| {
        let line = lines
            .iter()
            .find(|(k, _)| *k == AmclKey::LaserMinRange)
            .map(|(_, l)| *l);
        key_err(ErrorKind::Value, file, line, "laser_min_range", m)
    })?;
    let (sum, what) = match params.laser_model_type {
        LaserModel::Beam => (
            params.z_hit + params.z_short + params.z_max + params.z_rand,
            "z_hit + z_short + z_max + z_rand",
        ),
        LaserModel::LikelihoodField => (params.z_hit + params.z_rand, "z_hit + z_rand"),
    };
    if !within(sum - 1.0, 1e-9) {
        warnings.push(Warning::new(
            file,
            None,
            None,
            format!(
                "the {} model's weights {what} sum to {}, not 1 (nav2 uses them as given; as a \
                 probability density they should sum to 1)",
                params.laser_model_type.as_str(),
                fmt_f64(sum)
            ),
        ));
    }
    let defaulted = AmclKey::ALL
        .iter()
        .copied()
        .filter(|k| !lines.iter().any(|(l, _)| l == k))
        .collect();
    Ok(AmclFile {
        params,
        defaulted,
        lines,
        layout: loc.layout,
        warnings,
    })
}

/// `|x| ≤ tol`, spelled without `f64::abs` (only in `core` on recent toolchains).
fn within(x: f64, tol: f64) -> bool {
    -tol <= x && x <= tol
}

/// New values for some parameters; `None` leaves a parameter as it is.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AmclUpdate {
    /// New `laser_model_type`.
    pub laser_model_type: Option<LaserModel>,
    /// New `z_hit`.
    pub z_hit: Option<f64>,
    /// New `z_short`.
    pub z_short: Option<f64>,
    /// New `z_max`.
    pub z_max: Option<f64>,
    /// New `z_rand`.
    pub z_rand: Option<f64>,
    /// New `sigma_hit`.
    pub sigma_hit: Option<f64>,
    /// New `lambda_short`.
    pub lambda_short: Option<f64>,
    /// New `laser_max_range`.
    pub laser_max_range: Option<f64>,
    /// New `laser_min_range`.
    pub laser_min_range: Option<f64>,
    /// New `laser_likelihood_max_dist`.
    pub laser_likelihood_max_dist: Option<f64>,
    /// New `max_beams`.
    pub max_beams: Option<i64>,
}

impl AmclUpdate {
    /// An update to `laser_model_type: beam` with `p`'s six numbers; the one conversion
    /// into nav2's names, [`AmclParams::beam_params`] the other way.
    pub fn beam(p: BeamParams) -> Self {
        Self {
            laser_model_type: Some(LaserModel::Beam),
            z_hit: Some(p.z_hit),
            z_short: Some(p.z_short),
            z_max: Some(p.z_max),
            z_rand: Some(p.z_rand),
            sigma_hit: Some(p.sigma_hit),
            lambda_short: Some(p.lambda_short),
            ..Self::default()
        }
    }

    /// An update setting every parameter to `p`'s value.
    pub fn all(p: &AmclParams) -> Self {
        Self {
            laser_model_type: Some(p.laser_model_type),
            z_hit: Some(p.z_hit),
            z_short: Some(p.z_short),
            z_max: Some(p.z_max),
            z_rand: Some(p.z_rand),
            sigma_hit: Some(p.sigma_hit),
            lambda_short: Some(p.lambda_short),
            laser_max_range: Some(p.laser_max_range),
            laser_min_range: Some(p.laser_min_range),
            laser_likelihood_max_dist: Some(p.laser_likelihood_max_dist),
            max_beams: Some(p.max_beams),
        }
    }

    /// `p` with this update applied.
    pub fn apply(&self, p: &AmclParams) -> AmclParams {
        let mut out = *p;
        if let Some(m) = self.laser_model_type {
            out.laser_model_type = m;
        }
        if let Some(b) = self.max_beams {
            out.max_beams = b;
        }
        for key in AmclKey::ALL {
            if let (Some(v), Some(slot)) = (self.float(key), out.float_mut(key)) {
                *slot = v;
            }
        }
        out
    }

    fn float(&self, key: AmclKey) -> Option<f64> {
        match key {
            AmclKey::ZHit => self.z_hit,
            AmclKey::ZShort => self.z_short,
            AmclKey::ZMax => self.z_max,
            AmclKey::ZRand => self.z_rand,
            AmclKey::SigmaHit => self.sigma_hit,
            AmclKey::LambdaShort => self.lambda_short,
            AmclKey::LaserMaxRange => self.laser_max_range,
            AmclKey::LaserMinRange => self.laser_min_range,
            AmclKey::LaserLikelihoodMaxDist => self.laser_likelihood_max_dist,
            AmclKey::LaserModelType | AmclKey::MaxBeams => None,
        }
    }

    /// The new value's text for `key`, if the update sets it (`quote` wraps strings).
    fn text(&self, key: AmclKey, quote: Option<char>) -> Option<String> {
        match key {
            AmclKey::LaserModelType => self.laser_model_type.map(|m| match quote {
                Some(q) => format!("{q}{}{q}", m.as_str()),
                None => m.as_str().to_string(),
            }),
            AmclKey::MaxBeams => self.max_beams.map(|b| format!("{b}")),
            _ => self.float(key).map(fmt_f64),
        }
    }

    fn check(&self, file: &str) -> Result<(), RobotFileError> {
        let usage = |key: AmclKey, m: String| key_err(ErrorKind::Usage, file, None, key.name(), m);
        for key in AmclKey::ALL {
            if let Some(v) = self.float(key) {
                check_float(key, v).map_err(|m| usage(key, m))?;
            }
        }
        if let Some(b) = self.max_beams {
            check_beams(b).map_err(|m| usage(AmclKey::MaxBeams, m))?;
        }
        Ok(())
    }
}

/// Rewrites a nav2 params file with `update`'s values: each key present has just its
/// value's text replaced on its line (comments, other lines and key order untouched; a
/// quoted `laser_model_type` keeps its quotes); each key absent is inserted after the
/// last line of the parameter block, at its indentation (a missing `ros__parameters:` or
/// `amcl:` section is added). Line endings follow the file's own. The result re-parses to
/// the original values with the update applied, bit for bit.
pub fn update_amcl_params(
    original: &str,
    file: &str,
    update: &AmclUpdate,
) -> Result<String, RobotFileError> {
    update.check(file)?;
    let had_bom = original.starts_with('\u{feff}');
    let text = original.strip_prefix('\u{feff}').unwrap_or(original);
    let doc = parse_yaml(text, file)?;
    let loc = locate(&doc, file)?;

    let eol = if text.contains("\r\n") { "\r\n" } else { "\n" };
    // (1-based line, start, end, replacement)
    let mut replacements: Vec<(usize, usize, usize, String)> = Vec::new();
    let mut inserted: Vec<String> = Vec::new();
    for key in AmclKey::ALL {
        let entry = loc.params.and_then(|m| m.get(key.name()));
        match entry {
            Some(e) => {
                let quote = match &e.value.value {
                    YamlValue::Scalar(s) if s.style == ScalarStyle::DoubleQuoted => Some('"'),
                    YamlValue::Scalar(s) if s.style == ScalarStyle::SingleQuoted => Some('\''),
                    _ => None,
                };
                let Some(new) = update.text(key, quote) else {
                    continue;
                };
                let span = match (&e.value.value, e.value.span) {
                    (YamlValue::Scalar(_) | YamlValue::Null, Some(span)) => span,
                    (v, _) => {
                        return Err(key_err(
                            ErrorKind::Type,
                            file,
                            Some(e.value.line),
                            key.name(),
                            format!(
                                "cannot replace '{}' in place: its value is {}",
                                key.name(),
                                describe(v)
                            ),
                        ))
                    }
                };
                let new = if matches!(e.value.value, YamlValue::Null) {
                    format!(" {new}")
                } else {
                    new
                };
                replacements.push((span.line, span.start, span.end, new));
            }
            None => {
                if let Some(new) = update.text(key, Some('"')) {
                    inserted.push(format!(
                        "{}{}: {new}",
                        " ".repeat(loc.insert.indent),
                        key.name()
                    ));
                }
            }
        }
    }
    if !inserted.is_empty() && loc.params.is_some_and(|m| m.flow) {
        return Err(key_err(
            ErrorKind::Unsupported,
            file,
            loc.params
                .and_then(|m| m.entries.first())
                .map(|e| e.key_line),
            AmclKey::ALL
                .iter()
                .find(|k| {
                    update.text(**k, None).is_some()
                        && loc.params.and_then(|m| m.get(k.name())).is_none()
                })
                .map_or("", |k| k.name()),
            "cannot insert a parameter into a flow mapping '{ ... }'; write the parameters as \
             indented `key: value` lines"
                .to_string(),
        ));
    }
    let mut block: Vec<String> = Vec::new();
    if !inserted.is_empty() {
        block.extend(loc.insert.prefix.iter().cloned());
        block.extend(inserted);
    }

    let block_text = block.join(eol);
    let mut out = String::with_capacity(text.len() + block_text.len() + 8);
    if had_bom {
        out.push('\u{feff}');
    }
    // Appends the new lines after a line ending `term` ("" for a last line without a
    // line break, which stays without one).
    let put_block = |out: &mut String, term: &str| {
        if term.is_empty() {
            out.push_str(eol);
            out.push_str(&block_text);
        } else {
            out.push_str(&block_text);
            out.push_str(eol);
        }
    };
    let mut line_no = 0;
    let mut last_term = "\n";
    for raw in text.split_inclusive('\n') {
        line_no += 1;
        let (body, term) = match raw.strip_suffix("\r\n") {
            Some(b) => (b, "\r\n"),
            None => match raw.strip_suffix('\n') {
                Some(b) => (b, "\n"),
                None => (raw, ""),
            },
        };
        let mut at = 0;
        for (_, start, end, new) in replacements.iter().filter(|r| r.0 == line_no) {
            out.push_str(body.get(at..*start).unwrap_or(""));
            out.push_str(new);
            at = *end;
        }
        out.push_str(body.get(at..).unwrap_or(""));
        out.push_str(term);
        last_term = term;
        if !block.is_empty() && line_no == loc.insert.after_line {
            put_block(&mut out, term);
        }
    }
    if !block.is_empty() && loc.insert.after_line == 0 {
        put_block(&mut out, last_term);
    }
    // The result must read back. Insertions come after the parameter block, so any error
    // in it names the same line as in the original.
    parse_amcl_params(&out, file).map_err(|mut e| {
        e.message = format!("after the update: {}", e.message);
        e
    })?;
    Ok(out)
}

/// Writes a minimal nav2 params file holding just an `amcl:` section with these values.
pub fn write_amcl_params(params: &AmclParams) -> Result<String, RobotFileError> {
    let update = AmclUpdate::all(params);
    update.check("amcl")?;
    check_ranges(params)
        .map_err(|m| key_err(ErrorKind::Usage, "amcl", None, "laser_min_range", m))?;
    let mut out = String::from("amcl:\n  ros__parameters:\n");
    for key in AmclKey::ALL {
        if let Some(v) = update.text(key, Some('"')) {
            out.push_str(&format!("    {}: {v}\n", key.name()));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    const NAV2_STYLE: &str = "amcl:\n  ros__parameters:\n    alpha1: 0.2\n    base_frame_id: \"base_footprint\"\n    \
        laser_max_range: 100.0\n    laser_min_range: -1.0\n    laser_model_type: \"likelihood_field\"  # model\n    \
        max_beams: 60\n    initial_pose:\n      x: 0.0\n      yaw: 0.0\n    z_hit: 0.5\n    z_max: 0.05\n    \
        z_rand: 0.5\n    z_short: 0.05\n    scan_topic: scan\n\n# next node\nbt_navigator:\n  ros__parameters:\n    \
        navigators: [\"navigate_to_pose\",\n                 \"navigate_through_poses\",]\n    \
        error_code_name_prefixes:\n      - assisted_teleop\n      - backup\n";

    fn same_bits(a: &AmclParams, b: &AmclParams) -> bool {
        a.laser_model_type == b.laser_model_type
            && a.max_beams == b.max_beams
            && AmclKey::ALL
                .iter()
                .all(|&k| a.float(k).map(f64::to_bits) == b.float(k).map(f64::to_bits))
    }

    #[test]
    fn reads_a_nav2_style_file_and_reports_defaults() {
        let f = parse_amcl_params(NAV2_STYLE, "nav2_params.yaml").unwrap();
        assert_eq!(f.layout, ParamsLayout::Node("amcl".to_string()));
        assert_eq!(f.params.laser_model_type, LaserModel::LikelihoodField);
        assert_eq!(
            f.defaulted,
            [
                AmclKey::SigmaHit,
                AmclKey::LambdaShort,
                AmclKey::LaserLikelihoodMaxDist
            ]
        );
        assert_eq!(f.line_of(AmclKey::ZHit), Some(12));
        assert!(f.warnings.is_empty(), "{:?}", f.warnings);
        assert!(same_bits(&f.params, &AmclParams::NAV2_DEFAULTS));
        assert_eq!(f.params.effective_range_max(12.0), 12.0);
        assert_eq!(f.params.effective_range_min(0.1), 0.1);
    }

    #[test]
    fn flat_and_single_node_layouts() {
        let f = parse_amcl_params(
            "laser_model_type: beam\nz_hit: 0.8\nsigma_hit: 1\n",
            "p.yaml",
        )
        .unwrap();
        assert_eq!(f.layout, ParamsLayout::Flat);
        assert_eq!(f.params.laser_model_type, LaserModel::Beam);
        assert_eq!(f.params.sigma_hit, 1.0);
        assert!(f
            .warnings
            .iter()
            .any(|w| w.message.contains("write 1.0") && w.line == Some(3)));
        assert!(f.warnings.iter().any(|w| w.message.contains("sum to")));
        let f = parse_amcl_params("ros__parameters:\n  z_hit: 0.25\n", "p.yaml").unwrap();
        assert_eq!(f.layout, ParamsLayout::SingleNode);
        assert_eq!(f.params.z_hit, 0.25);
        let f = parse_amcl_params("/amcl:\n  ros__parameters:\n    laser_model_type: likelihood_field_prob\n    z_hti: 1.0\n", "p.yaml").unwrap();
        assert_eq!(f.params.laser_model_type, LaserModel::LikelihoodField);
        assert!(f
            .warnings
            .iter()
            .any(|w| w.message.contains("beam skipping")));
        assert!(f
            .warnings
            .iter()
            .any(|w| w.message.contains("did you mean 'z_hit'") && w.line == Some(4)));
        let f = parse_amcl_params("", "p.yaml").unwrap();
        assert_eq!(f.defaulted.len(), AmclKey::ALL.len());
    }

    #[test]
    fn error_paths_name_file_line_and_key() {
        let p = |body: &str| format!("amcl:\n  ros__parameters:\n{body}");
        let cases: &[(String, Option<usize>, &str, ErrorKind, &str)] = &[
            (
                p("    z_hit: high\n"),
                Some(3),
                "z_hit",
                ErrorKind::Type,
                "expected a number for 'z_hit', got \"high\"",
            ),
            (
                p("    z_hit: \"0.5\"\n"),
                Some(3),
                "z_hit",
                ErrorKind::Type,
                "remove the quotes",
            ),
            (
                p("    z_hit: -0.1\n"),
                Some(3),
                "z_hit",
                ErrorKind::Value,
                "cannot be negative",
            ),
            (
                p("    sigma_hit: 0\n"),
                Some(3),
                "sigma_hit",
                ErrorKind::Value,
                "positive",
            ),
            (
                p("    lambda_short: .nan\n"),
                Some(3),
                "lambda_short",
                ErrorKind::Value,
                "finite",
            ),
            (
                p("    max_beams: 60.0\n"),
                Some(3),
                "max_beams",
                ErrorKind::Type,
                "an integer",
            ),
            (
                p("    max_beams: 1\n"),
                Some(3),
                "max_beams",
                ErrorKind::Value,
                "at least 2",
            ),
            (
                p("    laser_model_type: bem\n"),
                Some(3),
                "laser_model_type",
                ErrorKind::Value,
                "must be beam",
            ),
            (
                p("    laser_model_type: 3\n"),
                Some(3),
                "laser_model_type",
                ErrorKind::Type,
                "expected a string",
            ),
            (
                p("    laser_max_range: 5.0\n    laser_min_range: 6.0\n"),
                Some(4),
                "laser_min_range",
                ErrorKind::Value,
                "must be below",
            ),
            (
                p("    z_hit: [1]\n"),
                Some(3),
                "z_hit",
                ErrorKind::Type,
                "a sequence",
            ),
            (
                p("    z_hit: 1\n    z_hit: 2\n"),
                Some(4),
                "z_hit",
                ErrorKind::Duplicate,
                "twice",
            ),
            (
                "amcl:\n  other: 1\n".to_string(),
                Some(1),
                "ros__parameters",
                ErrorKind::Missing,
                "no 'ros__parameters' block",
            ),
            (
                "amcl:\n  ros__parameters: 5\n".to_string(),
                Some(2),
                "ros__parameters",
                ErrorKind::Type,
                "mapping",
            ),
            (
                "amcl: 5\n".to_string(),
                Some(1),
                "amcl",
                ErrorKind::Type,
                "mapping",
            ),
            (
                "bt_navigator:\n  ros__parameters:\n    a: 1\n".to_string(),
                None,
                "amcl",
                ErrorKind::Missing,
                "bt_navigator",
            ),
        ];
        for (text, line, key, kind, needle) in cases {
            let e = parse_amcl_params(text, "nav2_params.yaml").unwrap_err();
            assert_eq!((e.line, e.kind), (*line, *kind), "{text:?}: {e}");
            assert_eq!(e.field_name(), *key, "{e}");
            let s = e.to_string();
            assert!(s.starts_with("nav2_params.yaml"), "{s}");
            if let Some(l) = line {
                assert!(
                    s.starts_with(&format!("nav2_params.yaml line {l}: ")),
                    "{s}"
                );
            }
            assert!(s.contains(&format!("'{key}'")), "{s}");
            assert!(s.contains(needle), "{s}");
        }
    }

    fn full_update() -> AmclUpdate {
        AmclUpdate {
            laser_model_type: Some(LaserModel::Beam),
            z_hit: Some(0.1 + 0.2),
            z_short: Some(1e-7),
            z_max: Some(0.05000000000000001),
            z_rand: Some(0.0),
            sigma_hit: Some(0.123_456_789_012_345_68),
            lambda_short: Some(12.5),
            laser_max_range: Some(-1.0),
            laser_min_range: Some(0.3),
            laser_likelihood_max_dist: Some(1.5),
            max_beams: Some(180),
        }
    }

    #[test]
    fn in_place_update_keeps_everything_else() {
        let up = AmclUpdate {
            z_hit: Some(0.75),
            laser_model_type: Some(LaserModel::Beam),
            sigma_hit: Some(0.15),
            ..AmclUpdate::default()
        };
        let out = update_amcl_params(NAV2_STYLE, "p.yaml", &up).unwrap();
        let expected = NAV2_STYLE
            .replace("    z_hit: 0.5\n", "    z_hit: 0.75\n")
            .replace("\"likelihood_field\"  # model", "\"beam\"  # model")
            .replace(
                "    scan_topic: scan\n",
                "    scan_topic: scan\n    sigma_hit: 0.15\n",
            );
        assert_eq!(out, expected);
        let back = parse_amcl_params(&out, "p.yaml").unwrap();
        assert!(same_bits(
            &back.params,
            &up.apply(&AmclParams::NAV2_DEFAULTS)
        ));
    }

    #[test]
    fn round_trips_bit_for_bit_in_every_layout() {
        let up = full_update();
        let sources = [
            NAV2_STYLE.to_string(),
            NAV2_STYLE.replace('\n', "\r\n"),
            format!("\u{feff}{NAV2_STYLE}"),
            "amcl:\n  ros__parameters:\n".to_string(),
            "amcl:\n".to_string(),
            "amcl:\n    ros__parameters:\n        z_hit: 1\n        z_rand: 0.5".to_string(),
            "bt_navigator:\n    ros__parameters:\n        a: 1\n".to_string(),
            "bt_navigator:\n  ros__parameters:\n    a: 1".to_string(),
            "z_hit: 0.9\nz_max:\n".to_string(),
            "".to_string(),
            "# only a comment".to_string(),
            "ros__parameters:\n  z_hit: 0.9\n".to_string(),
        ];
        for src in &sources {
            let out =
                update_amcl_params(src, "p.yaml", &up).unwrap_or_else(|e| panic!("{src:?}: {e}"));
            let back = parse_amcl_params(&out, "p.yaml")
                .unwrap_or_else(|e| panic!("{src:?} -> {out:?}: {e}"));
            assert!(
                same_bits(&back.params, &up.apply(&AmclParams::NAV2_DEFAULTS)),
                "{src:?} -> {out}"
            );
            assert!(back.defaulted.is_empty(), "{out}");
            // Every original line survives, in order, apart from the values replaced.
            if src.contains("\r\n") {
                assert!(!out.replace("\r\n", "").contains('\n'), "{out:?}");
            }
            if !src.is_empty() {
                assert_eq!(
                    src.ends_with('\n'),
                    out.ends_with('\n'),
                    "{src:?} -> {out:?}"
                );
            }
            // Idempotent: the same update again changes nothing.
            assert_eq!(update_amcl_params(&out, "p.yaml", &up).unwrap(), out);
        }
        let scratch = write_amcl_params(&up.apply(&AmclParams::NAV2_DEFAULTS)).unwrap();
        let back = parse_amcl_params(&scratch, "p.yaml").unwrap();
        assert!(same_bits(
            &back.params,
            &up.apply(&AmclParams::NAV2_DEFAULTS)
        ));
        assert_eq!(back.layout, ParamsLayout::Node("amcl".to_string()));
        assert!(scratch.starts_with("amcl:\n  ros__parameters:\n    laser_model_type: \"beam\"\n"));
    }

    #[test]
    fn writers_refuse_values_that_would_not_read_back() {
        let bad = AmclUpdate {
            z_hit: Some(f64::NAN),
            ..AmclUpdate::default()
        };
        let e = update_amcl_params(NAV2_STYLE, "p.yaml", &bad).unwrap_err();
        assert_eq!((e.kind, e.field_name()), (ErrorKind::Usage, "z_hit"));
        let bad = AmclUpdate {
            max_beams: Some(0),
            ..AmclUpdate::default()
        };
        assert!(update_amcl_params(NAV2_STYLE, "p.yaml", &bad).is_err());
        let bad = AmclUpdate {
            laser_max_range: Some(1.0),
            laser_min_range: Some(2.0),
            ..AmclUpdate::default()
        };
        assert!(update_amcl_params(NAV2_STYLE, "p.yaml", &bad).is_err());
        let p = AmclParams {
            sigma_hit: -1.0,
            ..AmclParams::NAV2_DEFAULTS
        };
        assert!(write_amcl_params(&p).is_err());
        let e = update_amcl_params(
            "amcl:\n  ros__parameters:\n    z_hit:\n      - 1\n",
            "p.yaml",
            &full_update(),
        )
        .unwrap_err();
        assert_eq!(e.line, Some(4));
        let flow = "amcl: {ros__parameters: {z_hit: 0.5, sigma_hit: 0.2}}\n";
        let up = AmclUpdate {
            z_hit: Some(0.25),
            ..AmclUpdate::default()
        };
        let out = update_amcl_params(flow, "p.yaml", &up).unwrap();
        assert_eq!(
            out,
            "amcl: {ros__parameters: {z_hit: 0.25, sigma_hit: 0.2}}\n"
        );
        let e = update_amcl_params(flow, "p.yaml", &full_update()).unwrap_err();
        assert_eq!(
            (e.kind, e.line, e.field_name()),
            (ErrorKind::Unsupported, Some(1), "laser_model_type")
        );
    }
}
