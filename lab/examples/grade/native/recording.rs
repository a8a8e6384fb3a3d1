//! The grade example's recordings: a ROS 2 bag or a CARMEN log turned into the scan CSV's
//! rows (by `inloop-logs`) and fed to the same reader as `--scans`, and the map they are
//! graded on (`--map`, a bag's `/map`, or one built from the recording's own scans).

use std::io::Write;
use std::path::{Path, PathBuf};

use inloop_files::map::{parse_map_yaml, resolve_image_path};
use inloop_files::RobotFileError;
use inloop_lab::grade::{file_label, FileKind};
use inloop_logs::recording::CIRCULARITY;
use inloop_logs::{
    convert_bag, find_map, map_files, map_from_log, open_bag, open_log, read_carmen, CarmenSummary,
    LogError, LogMap, LogResult, PoseOf, ScanRow, HEADER,
};

use super::{read_file, read_text, stream, Args, Progress, USAGE};

/// A map as the grade reads it: the YAML's text and the image's bytes, with their labels.
pub(super) struct MapBytes {
    pub(super) yaml: String,
    pub(super) yaml_label: String,
    pub(super) pgm: Vec<u8>,
    pub(super) pgm_label: String,
}

/// One pass over the CARMEN log, each scan to `sink`.
fn carmen_pass(
    a: &Args,
    sink: impl FnMut(ScanRow) -> LogResult<()>,
) -> Result<CarmenSummary, String> {
    let Some(path) = &a.carmen else {
        return Err(USAGE.to_string());
    };
    let log = open_log(Path::new(path)).map_err(|e| e.to_string())?;
    read_carmen(&a.log_label(), log, &a.carmen_options, sink).map_err(|e| e.to_string())
}

/// Writes a map's files into `--out`.
fn write_map_files(a: &Args, files: &inloop_logs::MapFiles) -> Result<PathBuf, String> {
    let out = PathBuf::from(a.out.as_deref().unwrap_or("grade-out"));
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    for (name, bytes) in [
        (&files.yaml_name, files.yaml.as_bytes()),
        (&files.pgm_name, &files.pgm[..]),
    ] {
        let path = out.join(name);
        std::fs::write(&path, bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(out.join(&files.yaml_name))
}

/// One pass over the bag's scans (with their poses), each to `sink`.
fn bag_pass(a: &Args, sink: &mut dyn FnMut(&ScanRow) -> LogResult<()>) -> LogResult<()> {
    let Some(path) = &a.bag else {
        return Err(LogError::file("", USAGE));
    };
    let bag = open_bag(Path::new(path))?;
    convert_bag(&bag, &a.bag_options, sink, &mut |_| {}).map(|_| ())
}

/// The map built from the recording's mapping part (two passes: the survey, the counts).
fn scans_map(a: &Args, progress: &Progress) -> Result<(MapBytes, LogMap), String> {
    let label = a.log_label();
    let log_map = map_from_log(&label, a.map_rule, "map", &mut |sink| {
        if a.bag.is_some() {
            return bag_pass(a, sink);
        }
        carmen_pass(a, |r| sink(&r))
            .map(|_| ())
            .map_err(|e| LogError::file(&label, e))
    })
    .map_err(|e| e.to_string())?;
    let path = write_map_files(a, &log_map.files)?;
    if !progress.quiet {
        eprintln!(
            "{label}: the map built from {} of {} scans, written as {}",
            log_map.mapping_scans,
            log_map.survey.scans,
            path.display()
        );
    }
    let f = &log_map.files;
    let map = MapBytes {
        yaml: f.yaml.clone(),
        yaml_label: f.yaml_name.clone(),
        pgm: f.pgm.clone(),
        pgm_label: f.pgm_name.clone(),
    };
    Ok((map, log_map))
}

/// The map: `--map`'s files, the bag's `/map`, or one built from the CARMEN log (the
/// last two written beside the reports).
pub(super) fn load_map(
    a: &Args,
    progress: &Progress,
) -> Result<(MapBytes, Option<LogMap>), String> {
    if a.map.is_none() && (a.carmen.is_some() || a.map_from_scans) {
        let (map, log_map) = scans_map(a, progress)?;
        return Ok((map, Some(log_map)));
    }
    Ok((load_given_map(a)?, None))
}

/// `--map`'s files, or the bag's `/map`.
fn load_given_map(a: &Args) -> Result<MapBytes, String> {
    if let Some(map_path) = &a.map {
        let yaml = read_text(map_path)?;
        let meta = parse_map_yaml(&yaml, file_label(map_path)).map_err(|e| e.to_string())?;
        let pgm_path = resolve_image_path(map_path, &meta.image);
        let pgm = read_file(&pgm_path, FileKind::Pgm)?;
        return Ok(MapBytes {
            yaml,
            yaml_label: file_label(map_path).to_string(),
            pgm,
            pgm_label: file_label(&pgm_path).to_string(),
        });
    }
    let Some(bag_path) = &a.bag else {
        return Err(USAGE.to_string());
    };
    let bag = open_bag(Path::new(bag_path)).map_err(|e| e.to_string())?;
    let Some((grid, index)) = find_map(&bag, &a.bag_options).map_err(|e| e.to_string())? else {
        return Err(format!(
            "{}: no nav_msgs/msg/OccupancyGrid on {}: give the map with --map, or build one from the bag's own scans with --map-from-scans",
            bag.label, a.bag_options.map_topic
        ));
    };
    let files = map_files(&grid, "map", &bag.label).map_err(|e| e.to_string())?;
    let path = write_map_files(a, &files)?;
    if !a.quiet {
        eprintln!(
            "the map: {} x {} cells at {} m from message {index} on {} of {}, written as {}",
            grid.width,
            grid.height,
            grid.resolution,
            a.bag_options.map_topic,
            bag.label,
            path.display()
        );
    }
    Ok(MapBytes {
        yaml: files.yaml,
        yaml_label: files.yaml_name,
        pgm: files.pgm,
        pgm_label: files.pgm_name,
    })
}

impl Args {
    /// The label of the scan log: the CSV's, the bag's or the CARMEN log's.
    pub(super) fn log_label(&self) -> String {
        let path = [&self.scans, &self.bag, &self.carmen]
            .into_iter()
            .flatten()
            .next()
            .map_or("", |p| p.trim_end_matches(['/', '\\']));
        file_label(path).to_string()
    }
}

/// Feeds the scan log to `push` as scan-CSV bytes: the CSV as it is, a bag's or a
/// CARMEN log's scans as the rows `inloop-logs` writes. Returns the provenance line a
/// recording adds to the report.
pub(super) fn feed_scans(
    a: &Args,
    mut log_map: Option<&mut LogMap>,
    progress: &mut Progress,
    push: &mut dyn FnMut(&[u8]) -> Result<usize, RobotFileError>,
) -> Result<Option<String>, String> {
    if let Some(scans) = &a.scans {
        stream(scans, progress, |b| push(b).map_err(|e| e.to_string()))?;
        return Ok(None);
    }
    let label = a.log_label();
    let mut line = String::new();
    // A fault the reader finds in a row is reported where the row came from: the CARMEN
    // line, or the bag message with its topic and stamp.
    let mut row = |r: &ScanRow, push: &mut dyn FnMut(&[u8]) -> Result<usize, RobotFileError>| {
        line.clear();
        r.write_csv(&mut line);
        push(line.as_bytes())
            .map(|_| ())
            .map_err(|e| r.fault(&label, e.field.as_ref().map(|f| f.name()), e.message))
    };
    push(HEADER.as_bytes()).map_err(|e| e.to_string())?;
    if let Some(path) = &a.bag {
        let bag = open_bag(Path::new(path)).map_err(|e| e.to_string())?;
        let quiet = progress.quiet;
        let mut take = |r: &ScanRow| {
            if let Some(m) = log_map.as_deref_mut() {
                if !m.graded(r) {
                    return Ok(());
                }
            }
            row(r, push)
        };
        let s = convert_bag(&bag, &a.bag_options, &mut take, &mut |p| {
            if p.messages % 1000 == 0 || p.done == p.total {
                progress.bag(&bag.label, p.done, p.total, p.messages);
            }
        })
        .map_err(|e| e.to_string())?;
        if progress.tty && !quiet {
            eprintln!();
        }
        if !quiet {
            eprintln!(
                "{}: {} messages, {} scans on {}, {} with a pose, {} set aside without a transform",
                s.bag, s.messages, s.scans, s.scan_topic, s.written, s.set_aside
            );
        }
        let mapped = match log_map {
            Some(m) => format!("; {}", m.describe()),
            None => String::new(),
        };
        return Ok(Some(format!("{}{mapped}. {CIRCULARITY}", s.source())));
    }
    let mut scans = 0usize;
    let (quiet, tty) = (progress.quiet, progress.tty);
    let s = carmen_pass(a, |r| {
        scans += 1;
        if !quiet && tty && scans % 5000 == 0 {
            eprint!("\rreading {label}: {scans} scans");
            let _ = std::io::stderr().flush();
        }
        if let Some(m) = log_map.as_deref_mut() {
            if !m.graded(&r) {
                return Ok(());
            }
        }
        row(&r, push)
    })?;
    if !quiet {
        if tty {
            eprint!("\r\x1b[K");
        }
        eprintln!("{label}: {} lines, {} scans", s.lines, s.scans);
    }
    let poses = match (a.carmen_options.pose_of, s.kind.as_deref()) {
        (_, Some(k)) if k.starts_with("ROBOTLASER") => format!("the {k} lines' laser poses"),
        (PoseOf::Laser, Some(k)) => {
            format!("the {k} lines' x y theta, taken as the laser's (a corrected log)")
        }
        (PoseOf::Robot, Some(k)) => {
            format!("the {k} lines' robot poses with the log's laser offset")
        }
        (_, None) => "nowhere".to_string(),
    };
    let params = if s.params_used.is_empty() {
        String::new()
    } else {
        format!(" (PARAM {})", s.params_used.join(", "))
    };
    let mapped = match log_map {
        Some(m) => format!("; {}", m.describe()),
        None => String::new(),
    };
    Ok(Some(format!(
        "readings from the CARMEN log {label} ({} scans); poses from {poses}{params}{mapped}. {CIRCULARITY}",
        s.scans
    )))
}
