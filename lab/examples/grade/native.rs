//! The grade example itself (native only: it reads files and, through `inloop-logs`,
//! ROS 2 bags and CARMEN logs).

mod recording;

use std::fs::File;
use std::io::{IsTerminal, Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use inloop_core::BeamParams;
use inloop_files::Warning;
use inloop_lab::grade::nav2::{
    chapter10_given, nav2_grade_files, params_of, Nav2Map, Nav2ScanReader,
};
use inloop_lab::grade::{
    check_file_size, file_label, grade, FileKind, GradeConfig, GradeFiles, GradeMap, GradeRow,
    GradeStep, ModelChoice, PairReader, Readings, ScanReader,
};
use inloop_logs::{BagOptions, CarmenOptions, Laser, MapRule, MapSplit, PoseOf};

use recording::{feed_scans, load_map};

const USAGE: &str = "usage: grade (--map MAP.yaml --scans SCANS.csv | --pairs PAIRS.csv [--max-range R]\n\
    \x20             | --bag DIR|FILE [--map MAP.yaml | --map-from-scans] [--scan-topic T] [--pose-topic T] [--tf-tolerance S] [--map-frame F] [--map-topic T]\n\
    \x20             | --carmen LOG [--map MAP.yaml | --map-split time:F|interleave:N --map-resolution M --map-occupied R]\n\
    \x20                          [--max-range R] [--carmen-pose laser|robot] [--carmen-laser front|rear])\n\
    \x20            [--model AMCL.yaml|MODEL.json | --sigma-hit S | --beam z_hit,z_short,z_max,z_rand,sigma_hit,lambda_short]\n\
    \x20            [--out DIR] [--seed N] [--pit-seed N] [--em-iterations N]\n\
    \x20            [--write given|em|temperature_nll|temperature_ece] [--score nav2|chapter10] [--quiet]";

/// Bytes read from a log between progress updates.
const CHUNK: usize = 1 << 20;

#[derive(Default)]
struct Args {
    map: Option<String>,
    scans: Option<String>,
    pairs: Option<String>,
    max_range: Option<f64>,
    model: Option<String>,
    sigma_hit: Option<f64>,
    beam: Option<BeamParams>,
    out: Option<String>,
    config: GradeConfig,
    score: Option<Score>,
    quiet: bool,
    bag: Option<String>,
    carmen: Option<String>,
    bag_options: BagOptions,
    carmen_options: CarmenOptions,
    map_rule: MapRule,
    map_from_scans: bool,
}

/// Which function a grade scores.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Score {
    Nav2,
    Chapter10,
}

fn number<T: std::str::FromStr>(flag: &str, v: &str) -> Result<T, String> {
    v.parse()
        .map_err(|_| format!("{flag} takes a number, not '{v}'"))
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args::default();
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || {
            it.next()
                .ok_or_else(|| format!("{flag} needs a value\n{USAGE}"))
        };
        match flag.as_str() {
            "--map" => a.map = Some(value()?),
            "--scans" => a.scans = Some(value()?),
            "--pairs" => a.pairs = Some(value()?),
            "--max-range" => a.max_range = Some(number("--max-range", &value()?)?),
            "--model" => a.model = Some(value()?),
            "--sigma-hit" => a.sigma_hit = Some(number("--sigma-hit", &value()?)?),
            "--beam" => {
                let v = value()?;
                let p: Vec<f64> = v
                    .split(',')
                    .map(|x| number("--beam", x.trim()))
                    .collect::<Result<_, _>>()?;
                let [z_hit, z_short, z_max, z_rand, sigma_hit, lambda_short] = p[..] else {
                    return Err(format!(
                        "--beam takes six numbers z_hit,z_short,z_max,z_rand,sigma_hit,lambda_short, not '{v}'"
                    ));
                };
                a.beam = Some(BeamParams {
                    z_hit,
                    z_short,
                    z_max,
                    z_rand,
                    sigma_hit,
                    lambda_short,
                });
            }
            "--out" => a.out = Some(value()?),
            "--seed" => a.config.seed = number("--seed", &value()?)?,
            "--pit-seed" => a.config.pit_seed = Some(number("--pit-seed", &value()?)?),
            "--em-iterations" => a.config.em_iterations = number("--em-iterations", &value()?)?,
            "--write" => {
                let v = value()?;
                a.config.write = Some(GradeRow::from_id(&v).ok_or_else(|| {
                    format!(
                        "--write takes given, em, temperature_nll or temperature_ece, not '{v}'"
                    )
                })?);
            }
            "--score" => {
                let v = value()?;
                a.score = Some(match v.as_str() {
                    "nav2" => Score::Nav2,
                    "chapter10" => Score::Chapter10,
                    _ => return Err(format!("--score takes nav2 or chapter10, not '{v}'")),
                });
            }
            "--quiet" => a.quiet = true,
            "--bag" => a.bag = Some(value()?),
            "--carmen" => a.carmen = Some(value()?),
            "--scan-topic" => a.bag_options.scan_topic = Some(value()?),
            "--pose-topic" => a.bag_options.pose_topic = Some(value()?),
            "--map-frame" => a.bag_options.map_frame = value()?,
            "--map-topic" => a.bag_options.map_topic = value()?,
            "--tf-tolerance" => {
                a.bag_options.tf_tolerance = number("--tf-tolerance", &value()?)?;
            }
            "--map-from-scans" => a.map_from_scans = true,
            "--map-resolution" => {
                a.map_rule.resolution = number("--map-resolution", &value()?)?;
            }
            "--map-occupied" => a.map_rule.occupied_ratio = number("--map-occupied", &value()?)?,
            "--map-split" => {
                let v = value()?;
                a.map_rule.split = match v.split_once(':') {
                    Some(("time", f)) => MapSplit::Time {
                        fraction: number("--map-split time:", f)?,
                    },
                    Some(("interleave", n)) => MapSplit::Interleave {
                        block: number("--map-split interleave:", n)?,
                    },
                    _ => {
                        return Err(format!(
                            "--map-split takes time:F (the first fraction F of the log maps) or interleave:N (blocks of N scans alternate), not '{v}'"
                        ))
                    }
                };
            }
            "--carmen-pose" => {
                let v = value()?;
                a.carmen_options.pose_of = match v.as_str() {
                    "laser" => PoseOf::Laser,
                    "robot" => PoseOf::Robot,
                    _ => return Err(format!("--carmen-pose takes laser or robot, not '{v}'")),
                };
            }
            "--carmen-laser" => {
                let v = value()?;
                a.carmen_options.laser = match v.as_str() {
                    "front" => Laser::Front,
                    "rear" => Laser::Rear,
                    _ => return Err(format!("--carmen-laser takes front or rear, not '{v}'")),
                };
            }
            "-h" | "--help" => return Err(USAGE.to_string()),
            other => return Err(format!("unknown argument '{other}'\n{USAGE}")),
        }
    }
    let models = [a.model.is_some(), a.sigma_hit.is_some(), a.beam.is_some()];
    if models.iter().filter(|&&m| m).count() > 1 {
        return Err(format!(
            "name one model: --model, --sigma-hit or --beam\n{USAGE}"
        ));
    }
    let logs = [
        a.scans.is_some(),
        a.pairs.is_some(),
        a.bag.is_some(),
        a.carmen.is_some(),
    ];
    if logs.iter().filter(|&&l| l).count() > 1 {
        return Err(format!(
            "name one log: --scans, --pairs, --bag or --carmen\n{USAGE}"
        ));
    }
    if a.carmen.is_some() {
        a.carmen_options.max_range = a.max_range;
    }
    if a.map_rule != MapRule::default() {
        a.map_from_scans = true;
    }
    if a.map_from_scans && (a.map.is_some() || (a.carmen.is_none() && a.bag.is_none())) {
        return Err(format!(
            "--map-from-scans, --map-split, --map-resolution and --map-occupied build a map from a recording's own scans: --carmen or --bag, without --map\n{USAGE}"
        ));
    }
    match (&a.scans, &a.pairs, &a.map) {
        _ if a.bag.is_some() || a.carmen.is_some() => {}
        (Some(_), None, Some(_)) | (None, Some(_), None) => {}
        (Some(_), None, None) => return Err(format!("--scans needs --map\n{USAGE}")),
        (None, Some(_), Some(_)) => {
            return Err(format!("--pairs carry their own z*: drop --map\n{USAGE}"))
        }
        _ => return Err(format!("give --scans (with --map) or --pairs\n{USAGE}")),
    }
    if a.bag.is_none() && (a.bag_options != BagOptions::default()) {
        return Err(format!(
            "--scan-topic, --pose-topic, --tf-tolerance, --map-frame and --map-topic go with --bag\n{USAGE}"
        ));
    }
    if a.score == Some(Score::Nav2)
        && (a.pairs.is_some() || a.sigma_hit.is_some() || a.beam.is_some())
    {
        return Err(format!(
            "--score nav2 grades an AMCL file (--model) on a scan log with its map (--scans, --map); pairs, --sigma-hit and --beam are graded by --score chapter10\n{USAGE}"
        ));
    }
    Ok(a)
}

/// Reads a whole file after checking its size against its kind's limit.
fn read_file(path: &str, kind: FileKind) -> Result<Vec<u8>, String> {
    let label = file_label(path);
    let size = std::fs::metadata(path)
        .map_err(|e| format!("{label}: {e}"))?
        .len();
    check_file_size(label, kind, size).map_err(|e| e.to_string())?;
    std::fs::read(path).map_err(|e| format!("{label}: {e}"))
}

fn read_text(path: &str) -> Result<String, String> {
    String::from_utf8(read_file(path, FileKind::Yaml)?)
        .map_err(|_| format!("{}: not UTF-8 text", file_label(path)))
}

/// The progress line on stderr: rewritten in place on a terminal, one line per tenth
/// otherwise.
struct Progress {
    quiet: bool,
    tty: bool,
    last_tenth: u64,
    start: std::time::Instant,
}

impl Progress {
    fn reading(&mut self, label: &str, done: u64, total: u64, rows: usize) {
        if self.quiet {
            return;
        }
        let pct = (done * 100).checked_div(total).unwrap_or(100);
        if self.tty {
            eprint!(
                "\rreading {label}: {pct:3}% ({:.1} of {:.1} MB, {rows} rows)",
                done as f64 / 1e6,
                total as f64 / 1e6
            );
            let _ = std::io::stderr().flush();
        } else if pct / 10 > self.last_tenth || done == total {
            self.last_tenth = pct / 10;
            eprintln!("reading {label}: {pct}% ({rows} rows)");
        }
    }

    /// A bag's progress: the share of its bytes (MCAP) or messages (SQLite3) read.
    fn bag(&mut self, label: &str, done: u64, total: u64, messages: u64) {
        if self.quiet {
            return;
        }
        let pct = (done * 100).checked_div(total).unwrap_or(100);
        if self.tty {
            eprint!("\rreading {label}: {pct:3}% ({messages} messages)");
            let _ = std::io::stderr().flush();
        } else if pct / 10 > self.last_tenth || done == total {
            self.last_tenth = pct / 10;
            eprintln!("reading {label}: {pct}% ({messages} messages)");
        }
    }

    fn step(&mut self, step: GradeStep) {
        if self.quiet {
            return;
        }
        if self.tty {
            eprint!("\r\x1b[K");
        }
        eprintln!(
            "grading: step {} of {}: {} ({:.1} s)",
            step.index() + 1,
            GradeStep::ALL.len(),
            step.describe(),
            self.start.elapsed().as_secs_f64()
        );
    }
}

/// Streams a log through `push`, `CHUNK` bytes at a time, reporting progress.
fn stream(
    path: &str,
    progress: &mut Progress,
    mut push: impl FnMut(&[u8]) -> Result<usize, String>,
) -> Result<(), String> {
    let label = file_label(path);
    let total = std::fs::metadata(path)
        .map_err(|e| format!("{label}: {e}"))?
        .len();
    check_file_size(label, FileKind::Log, total).map_err(|e| e.to_string())?;
    let mut file = File::open(path).map_err(|e| format!("{label}: {e}"))?;
    let mut buffer = vec![0u8; CHUNK];
    let mut done = 0u64;
    loop {
        let n = file
            .read(&mut buffer)
            .map_err(|e| format!("{label}: {e}"))?;
        if n == 0 {
            break;
        }
        let rows = push(&buffer[..n])?;
        done += n as u64;
        progress.reading(label, done, total, rows);
    }
    if progress.tty && !progress.quiet {
        eprintln!();
    }
    Ok(())
}

fn load_readings(
    a: &Args,
    choice: &ModelChoice,
    progress: &mut Progress,
) -> Result<Readings, String> {
    let window = choice.range_window();
    if let Some(pairs) = &a.pairs {
        let mut reader = PairReader::new(file_label(pairs), a.max_range, window);
        stream(pairs, progress, |bytes| {
            reader.push(bytes).map_err(|e| e.to_string())?;
            Ok(reader.progress().rows)
        })?;
        return reader.finish().map_err(|e| e.to_string());
    }
    let (map_files, mut log_map) = load_map(a, progress)?;
    let map = GradeMap::load(
        &map_files.yaml,
        &map_files.yaml_label,
        &map_files.pgm,
        &map_files.pgm_label,
    )
    .map_err(|e| e.to_string())?;
    let label = a.log_label();
    let mut reader = ScanReader::new(&label, &map, window);
    let provenance = feed_scans(a, log_map.as_mut(), progress, &mut |bytes| {
        reader.push(bytes)?;
        Ok(reader.progress().rows)
    })?;
    let mut readings = reader.finish().map_err(|e| e.to_string())?;
    if let Some(p) = provenance {
        readings.warnings.push(Warning::new(&label, None, None, p));
    }
    Ok(readings)
}

fn model_choice(a: &Args) -> Result<ModelChoice, String> {
    if let Some(path) = &a.model {
        return ModelChoice::from_file(&read_text(path)?, file_label(path))
            .map_err(|e| e.to_string());
    }
    if let Some(sigma_hit) = a.sigma_hit {
        return Ok(ModelChoice::HandTuned { sigma_hit });
    }
    if let Some(p) = a.beam {
        return Ok(ModelChoice::Beam(p));
    }
    // No model named: what AMCL runs with no parameter file, nav2's defaults.
    ModelChoice::nav2_defaults().map_err(|e| e.to_string())
}

fn write_outputs(dir: &Path, files: &GradeFiles) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut written = Vec::new();
    for (name, text) in [
        ("report.json", &files.report_json),
        ("report.md", &files.report_markdown),
        ("amcl_calibrated.yaml", &files.amcl_yaml),
        ("model.json", &files.model_json),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
        written.push(path);
    }
    Ok(written)
}

/// The nav2 grade: the scan log read as nav2's AMCL receives it, graded, fitted, written.
fn run_nav2(a: &Args, choice: &ModelChoice, progress: &mut Progress) -> Result<(), String> {
    // Chapter 10's given row, for the side-by-side line (a first pass over the log).
    let readings = load_readings(a, choice, progress)?;
    let chapter10 = chapter10_given(&readings, choice, &a.config).map_err(|e| e.to_string())?;
    drop(readings);
    let (map, mut log_map) = load_map(a, progress)?;
    let params = params_of(choice);
    let nav2_map = Nav2Map::load(&map.yaml, &map.yaml_label, &map.pgm, &map.pgm_label)
        .map_err(|e| e.to_string())?;
    let label = a.log_label();
    let mut reader = Nav2ScanReader::new(&label, nav2_map, &params);
    progress.last_tenth = 0;
    let provenance = feed_scans(a, log_map.as_mut(), progress, &mut |bytes| {
        reader.push(bytes)?;
        Ok(reader.progress().rows)
    })?;
    let mut data = reader.finish().map_err(|e| e.to_string())?;
    if let Some(p) = provenance {
        data.warnings.push(Warning::new(&label, None, None, p));
    }
    if !a.quiet {
        eprintln!(
            "grading under nav2's {} score ({:.1} s)",
            data.model_type.as_str(),
            progress.start.elapsed().as_secs_f64()
        );
    }
    let (_, files) =
        nav2_grade_files(&data, choice, &a.config, Some(&chapter10)).map_err(|e| e.to_string())?;
    print!("{}", files.report_markdown);
    let out = PathBuf::from(a.out.as_deref().unwrap_or("grade-out"));
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    for (name, text) in [
        ("report.json", &files.report_json),
        ("report.md", &files.report_markdown),
        ("amcl_calibrated.yaml", &files.amcl_yaml),
        ("readings.csv", &files.readings_csv),
    ] {
        let path = out.join(name);
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
        if !a.quiet {
            eprintln!("wrote {}", path.display());
        }
    }
    Ok(())
}

fn run() -> Result<(), String> {
    let a = parse_args()?;
    let mut progress = Progress {
        quiet: a.quiet,
        tty: std::io::stderr().is_terminal(),
        last_tenth: 0,
        start: std::time::Instant::now(),
    };
    let choice = model_choice(&a)?;
    let amcl_like =
        a.sigma_hit.is_none() && a.beam.is_none() && matches!(choice, ModelChoice::Amcl { .. });
    let scan_log = a.scans.is_some() || a.bag.is_some() || a.carmen.is_some();
    let score = a.score.unwrap_or(if amcl_like && scan_log {
        Score::Nav2
    } else {
        Score::Chapter10
    });
    if score == Score::Nav2 {
        if !amcl_like {
            return Err("--score nav2 grades an AMCL parameter file; this model is graded by --score chapter10".to_string());
        }
        return run_nav2(&a, &choice, &mut progress);
    }
    let readings = load_readings(&a, &choice, &mut progress)?;
    let g = grade(&readings, &choice, &a.config, &mut |step| {
        progress.step(step)
    })
    .map_err(|e| e.to_string())?;
    let files = GradeFiles::new(&readings, &choice, &g).map_err(|e| e.to_string())?;
    print!("{}", files.report_markdown);
    let out = PathBuf::from(a.out.as_deref().unwrap_or("grade-out"));
    for path in write_outputs(&out, &files)? {
        if !a.quiet {
            eprintln!("wrote {}", path.display());
        }
    }
    Ok(())
}

pub(super) fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("grade: {e}");
            ExitCode::FAILURE
        }
    }
}
