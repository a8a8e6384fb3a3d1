//! A scan log read the way nav2's AMCL receives it: every reading with its scan, beam,
//! received range, nav2's `z*` (`map_calc_range`), its endpoint's `occ_dist` (likelihood
//! field), whether nav2's subsampling uses it, and how the model handles it; for the
//! likelihood field also the beam's [`BeamProfile`], which the normalizer needs.

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use super::cells::Nav2Map;
use super::cspace::{update_cspace, OccDist};
use super::field::{endpoint_cell, BeamProfile};
use super::laser::{handling, logged_value, Handling, LaserSetup};
use super::range::{calc_range, Stop};
use inloop_files::amcl::{AmclParams, LaserModel};
use inloop_files::scans::{Pose2, Progress, Scan, ScanStream, SplitTag};
use inloop_files::{ErrorKind, RobotFileError, Warning};

/// One scan as nav2 receives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nav2Scan {
    /// The 1-based line of the scan.
    pub line: usize,
    /// The laser's pose in the map frame.
    pub pose: Pose2,
    /// nav2's limits and geometry for it.
    pub setup: LaserSetup,
    /// Index of its first reading in [`Nav2Readings::readings`].
    pub start: usize,
    /// Its readings (all of them, set aside or not).
    pub len: usize,
    /// The file's split for it, if any.
    pub tag: Option<SplitTag>,
    /// The scan's own `range_max`, as logged.
    pub logged_range_max: f64,
}

/// One reading as nav2 receives and scores it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nav2Reading {
    /// Index of its scan in [`Nav2Readings::scans`].
    pub scan: u32,
    /// Its beam index in the scan.
    pub beam: u32,
    /// The value the file logged.
    pub logged: f64,
    /// The range nav2's model receives (float32, `≤ range_min` made `range_max`).
    pub z: f64,
    /// nav2's expected range, `map_calc_range` (m).
    pub z_star: f64,
    /// What stopped that ray.
    pub stop: Stop,
    /// The endpoint's `occ_dist` (likelihood field; NaN under the beam model or when
    /// the reading is set aside).
    pub occ_dist: f64,
    /// The beam's heading in the map frame, `theta + bearing`.
    pub heading: f64,
    /// Whether nav2's subsampling uses this beam.
    pub used: bool,
    /// How the model handles it.
    pub handling: Handling,
    /// Its [`BeamProfile`]'s levels in [`Nav2Readings::levels`] (likelihood field).
    pub profile: (u32, u32),
}

/// Counts of what nav2's rules did to the readings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Nav2Tally {
    /// Readings read.
    pub readings: u64,
    /// Readings scored (and graded).
    pub scored: u64,
    /// Set aside per [`Handling::SET_ASIDE`] kind, in its order.
    pub set_aside: [u64; 4],
    /// Readings logged as a number equal to the scan's `range_max` (a no-return code).
    pub logged_at_range_max: u64,
    /// Readings logged as `+inf`.
    pub logged_infinite: u64,
    /// Readings at or below `range_min` (and `−inf`), which nav2 turns into `range_max`.
    pub made_range_max: u64,
    /// Readings nav2 receives as exactly `range_max`, whatever their origin.
    pub at_range_max: u64,
    /// Readings nav2's subsampling uses.
    pub used: u64,
}

/// A scan log as nav2 receives it, with the map it is scored on.
#[derive(Debug, Clone, PartialEq)]
pub struct Nav2Readings {
    /// The laser model (the AMCL file's `laser_model_type`).
    pub model_type: LaserModel,
    /// AMCL's map.
    pub map: Nav2Map,
    /// The likelihood field (its distances), for a likelihood-field file.
    pub occ: Option<OccDist>,
    /// The scans, in file order.
    pub scans: Vec<Nav2Scan>,
    /// Every reading, scan after scan.
    pub readings: Vec<Nav2Reading>,
    /// Every likelihood-field profile's `(occ_dist, length)` levels, one after another.
    pub levels: Vec<(f64, f64)>,
    /// The counts.
    pub tally: Nav2Tally,
    /// The scan file's label.
    pub file: String,
    /// Notes for the report.
    pub warnings: Vec<Warning>,
}

impl Nav2Readings {
    /// Reading `r`'s likelihood-field profile levels.
    pub fn profile(&self, r: &Nav2Reading) -> &[(f64, f64)] {
        let (s, n) = (r.profile.0 as usize, r.profile.1 as usize);
        self.levels.get(s..s + n).unwrap_or(&[])
    }

    /// The scan a reading belongs to.
    pub fn scan_of(&self, r: &Nav2Reading) -> &Nav2Scan {
        &self.scans[r.scan as usize]
    }

    /// The readings that are graded, in file order.
    pub fn scored(&self) -> impl Iterator<Item = (usize, &Nav2Reading)> {
        self.readings
            .iter()
            .enumerate()
            .filter(|(_, r)| r.handling == Handling::Scored)
    }
}

/// Reads a scan CSV in chunks as nav2 receives it (one streaming pass).
#[derive(Debug)]
pub struct Nav2ScanReader {
    params: AmclParams,
    stream: ScanStream,
    data: Nav2Readings,
    failed: Option<RobotFileError>,
}

impl Nav2ScanReader {
    /// A reader of the scan file labelled `file`, scoring on `map` under `params` (the
    /// likelihood field's distances are computed here, once, as nav2 does on a new map).
    pub fn new(file: &str, map: Nav2Map, params: &AmclParams) -> Nav2ScanReader {
        let occ = (params.laser_model_type == LaserModel::LikelihoodField)
            .then(|| update_cspace(&map, likelihood_max_dist(params)));
        Nav2ScanReader {
            params: *params,
            stream: ScanStream::new(file),
            data: Nav2Readings {
                model_type: params.laser_model_type,
                map,
                occ,
                scans: Vec::new(),
                readings: Vec::new(),
                levels: Vec::new(),
                tally: Nav2Tally::default(),
                file: file.to_string(),
                warnings: Vec::new(),
            },
            failed: None,
        }
    }

    /// Feeds the next chunk of the file.
    pub fn push(&mut self, bytes: &[u8]) -> Result<(), RobotFileError> {
        if let Some(e) = &self.failed {
            return Err(e.clone());
        }
        let r = self.stream.push(bytes);
        match r {
            Ok(()) => {
                self.take_waiting();
                Ok(())
            }
            Err(e) => {
                self.failed = Some(e.clone());
                Err(e)
            }
        }
    }

    /// Bytes, lines and rows read so far.
    pub fn progress(&self) -> Progress {
        self.stream.progress()
    }

    fn take_waiting(&mut self) {
        while let Some(scan) = self.stream.next_scan() {
            self.take(&scan);
        }
    }

    fn take(&mut self, scan: &Scan) {
        let d = &mut self.data;
        let setup = LaserSetup::new(scan, &self.params);
        let index = d.scans.len() as u32;
        let start = d.readings.len();
        let pose = scan.pose;
        for (k, reading) in scan.readings.iter().enumerate() {
            let logged = logged_value(reading);
            let z = setup.received(logged);
            let t = &mut d.tally;
            t.readings += 1;
            if logged.is_finite() && logged as f32 == scan.range_max as f32 {
                t.logged_at_range_max += 1;
            }
            if logged == f64::INFINITY {
                t.logged_infinite += 1;
            }
            if f64::from(logged as f32) <= setup.range_min {
                t.made_range_max += 1;
            }
            if z == setup.range_max {
                t.at_range_max += 1;
            }
            let heading = pose.theta + setup.bearing(k);
            let hit = calc_range(&d.map, pose.x, pose.y, heading, setup.range_max);
            let used = setup.uses(d.model_type, k);
            t.used += u64::from(used);
            let h = handling(d.model_type, z, setup.range_max);
            let mut occ_dist = f64::NAN;
            let mut profile = (0, 0);
            if let (Some(occ), Handling::Scored) = (&d.occ, h) {
                let (i, j) = endpoint_cell(&d.map, pose.x, pose.y, heading, z);
                occ_dist = occ.at(&d.map, i, j);
                let p = BeamProfile::trace(&d.map, occ, (pose.x, pose.y), heading, setup.range_max);
                profile = (d.levels.len() as u32, p.levels.len() as u32);
                d.levels.extend_from_slice(&p.levels);
            }
            match Handling::SET_ASIDE.iter().position(|&s| s == h) {
                Some(i) => t.set_aside[i] += 1,
                None => t.scored += 1,
            }
            d.readings.push(Nav2Reading {
                scan: index,
                beam: k as u32,
                logged,
                z,
                z_star: hit.range,
                stop: hit.stop,
                occ_dist,
                heading,
                used,
                handling: h,
                profile,
            });
        }
        d.scans.push(Nav2Scan {
            line: scan.line,
            pose,
            setup,
            start,
            len: d.readings.len() - start,
            tag: scan.split,
            logged_range_max: scan.range_max,
        });
    }

    /// Ends the file: the readings and notes on what nav2's rules did.
    pub fn finish(mut self) -> Result<Nav2Readings, RobotFileError> {
        if let Some(e) = self.failed.take() {
            return Err(e);
        }
        let summary = self.stream.finish()?;
        self.take_waiting();
        let mut d = self.data;
        if d.scans.is_empty() {
            return Err(RobotFileError::new(
                ErrorKind::Missing,
                &d.file,
                None,
                None,
                "the file holds no scans".to_string(),
            ));
        }
        d.warnings
            .extend(summary.warnings.into_iter().filter(|w| w.field.is_some()));
        let notes = reading_notes(&d, &self.params);
        d.warnings.extend(notes);
        Ok(d)
    }
}

/// `laser_likelihood_max_dist` as nav2 uses it: the file's value (nav2 replaces a
/// negative one by 2.0).
pub fn likelihood_max_dist(params: &AmclParams) -> f64 {
    match params.laser_likelihood_max_dist {
        d if d < 0.0 => 2.0,
        d => d,
    }
}

fn share(n: u64, of: u64) -> String {
    if of == 0 {
        "0%".to_string()
    } else {
        format!("{:.1}%", 100.0 * n as f64 / of as f64)
    }
}

/// The notes a roboticist needs about the readings as nav2 receives them.
fn reading_notes(d: &Nav2Readings, params: &AmclParams) -> Vec<Warning> {
    let t = &d.tally;
    let file = &d.file;
    let mut out = Vec::new();
    let note = |text: String| Warning::new(file, None, None, text);
    out.push(note(format!(
        "{} of {} readings were logged as a number equal to the scan's range_max (a no-return code: nav2 receives them as range_max), {} as +inf; {} were at or below range_min, which nav2 turns into range_max; {} readings ({}) reach the model as exactly range_max",
        t.logged_at_range_max,
        t.readings,
        t.logged_infinite,
        t.made_range_max,
        t.at_range_max,
        share(t.at_range_max, t.readings)
    )));
    for (i, kind) in Handling::SET_ASIDE.iter().enumerate() {
        let n = t.set_aside[i];
        if n > 0 {
            out.push(note(format!(
                "{n} readings ({}) set aside: {}",
                share(n, t.readings),
                kind.describe()
            )));
        }
    }
    if params.max_beams < 2 {
        out.push(note(format!(
            "max_beams is {}: nav2's laser models refuse to update with fewer than 2 beams (the grade still scores every reading)",
            params.max_beams
        )));
    } else if d.model_type == LaserModel::Beam && d.scans.iter().any(|s| s.setup.step == 0) {
        out.push(note(format!(
            "max_beams {} exceeds the scan's beams: nav2's beam model computes a subsampling step of 0 and never finishes the scan (its likelihood field raises the step to 1)",
            params.max_beams
        )));
    }
    out
}
