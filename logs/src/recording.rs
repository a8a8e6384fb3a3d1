//! A ROS 2 bag's messages turned into the grade's scans: each `LaserScan` on the scan
//! topic, with the laser's pose in the map frame at the scan's stamp, from `/tf` and
//! `/tf_static` (the chain `map -> ... -> frame_id`) or from a pose topic composed with the
//! static transform from the robot's base to the laser.
//!
//! Streaming: messages are taken in storage order; a scan waits until the transforms have
//! run [`RESOLVE_LAG`] past its stamp (or the bag ends), is resolved, and is handed on;
//! transforms older than every waiting scan are dropped. A scan with no transform within
//! the tolerance is set aside and counted, the first reason kept for the report.

use std::collections::{BTreeSet, VecDeque};

use crate::bag::{Bag, BagMessage, BagProgress, Flow};
use crate::csv::ScanRow;
use crate::error::{LogError, LogResult, Place};
use crate::msgs::{
    laser_scan, occupancy_grid, stamped_pose, tf_message, LaserScan, OccupancyGrid, Transform,
    LASER_SCAN, OCCUPANCY_GRID, POSE_STAMPED, POSE_WITH_COVARIANCE_STAMPED, TF_MESSAGE,
};
use crate::tf::{compose, tilt, yaw, TfBuffer};

/// How long (s of stamps) transforms must run past a scan before it is resolved.
pub const RESOLVE_LAG: f64 = 1.0;
/// The most scans held waiting for their transforms; past it the oldest is resolved.
pub const MAX_PENDING: usize = 10_000;
/// The most a laser's z axis may lean from the map's (rad, about 3°) for a 2-D grade.
pub const MAX_TILT: f64 = 0.05;

/// How a bag is read.
#[derive(Debug, Clone, PartialEq)]
pub struct BagOptions {
    /// The `LaserScan` topic; `None`: the bag's only one.
    pub scan_topic: Option<String>,
    /// A `PoseWithCovarianceStamped` or `PoseStamped` topic (`/amcl_pose`) to take poses
    /// from instead of `/tf`.
    pub pose_topic: Option<String>,
    /// The fixed frame poses are given in (`map`).
    pub map_frame: String,
    /// How far (s) the nearest transform may lie from a scan's stamp.
    pub tf_tolerance: f64,
    /// The `OccupancyGrid` topic a map is taken from.
    pub map_topic: String,
}

impl Default for BagOptions {
    fn default() -> Self {
        BagOptions {
            scan_topic: None,
            pose_topic: None,
            map_frame: "map".to_string(),
            tf_tolerance: 0.1,
            map_topic: "/map".to_string(),
        }
    }
}

/// Where the poses came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PoseSource {
    /// The TF chain, as first resolved (`map -> odom -> base_link -> base_scan`).
    Tf {
        /// The chain, parent first.
        chain: String,
    },
    /// A pose topic, composed with the static chain from its frame to the laser.
    Topic {
        /// The topic.
        topic: String,
        /// The static chain (`base_footprint -> base_link -> base_scan`).
        static_chain: String,
    },
}

/// What a bag gave.
#[derive(Debug, Clone, PartialEq)]
pub struct BagSummary {
    /// The bag's label.
    pub bag: String,
    /// Its storage (`mcap`, `sqlite3`).
    pub storage: &'static str,
    /// Messages read.
    pub messages: u64,
    /// The scan topic.
    pub scan_topic: String,
    /// Scans on it.
    pub scans: u64,
    /// Scans handed on, with a pose.
    pub written: u64,
    /// Scans set aside: no transform within the tolerance.
    pub set_aside: u64,
    /// Why the first of them was.
    pub first_set_aside: Option<String>,
    /// The poses' source, once one scan was resolved.
    pub pose_source: Option<PoseSource>,
    /// The tolerance used (s).
    pub tf_tolerance: f64,
}

impl BagSummary {
    /// One sentence for the report: where the readings and poses came from, and what the
    /// chapter says of poses estimated from the same scans.
    pub fn provenance(&self) -> String {
        format!("{}. {CIRCULARITY}", self.source())
    }

    /// Where the readings and poses came from (the provenance without the caution).
    pub fn source(&self) -> String {
        let poses = match &self.pose_source {
            Some(PoseSource::Tf { chain }) => format!("the TF chain {chain} (/tf, /tf_static)"),
            Some(PoseSource::Topic {
                topic,
                static_chain,
            }) => format!("{topic}, composed with {static_chain} from /tf_static"),
            None => "nowhere (no scan resolved)".to_string(),
        };
        let aside = if self.set_aside > 0 {
            format!(
                "; {} scan{} set aside with no transform within {} s (first: {})",
                self.set_aside,
                if self.set_aside == 1 { "" } else { "s" },
                self.tf_tolerance,
                self.first_set_aside.as_deref().unwrap_or("")
            )
        } else {
            String::new()
        };
        format!(
            "readings from the {} bag {} ({} of {} scans on {}){aside}; poses from {poses}",
            self.storage, self.bag, self.written, self.scans, self.scan_topic
        )
    }
}

/// The chapter's caution about estimated poses, said once in each report of a recording.
pub const CIRCULARITY: &str = "Poses are estimates. The chapter flags the circularity of a model graded by the simulator that made its training data (after learn_observation_model); its kin here: a model graded against poses that the same scans helped estimate (AMCL's, SLAM's, a corrected log's) is graded optimistically.";

#[derive(Debug)]
struct Pending {
    index: u64,
    topic: String,
    scan: LaserScan,
}

struct Converter<'a> {
    bag: &'a str,
    options: &'a BagOptions,
    tf: TfBuffer,
    poses: TfBuffer,
    pending: VecDeque<Pending>,
    scan_topic: Option<String>,
    laser_topics: BTreeSet<String>,
    topics: BTreeSet<(String, String)>,
    summary: BagSummary,
}

fn cdr_err(bag: &str, m: &BagMessage<'_>, stamp: Option<f64>, e: crate::cdr::CdrError) -> LogError {
    LogError::new(
        bag,
        Place::Message {
            index: m.index,
            topic: m.topic.to_string(),
            stamp,
        },
        Some(&e.field),
        format!("{} does not decode: {}", m.type_name, e.message),
    )
}

impl Converter<'_> {
    fn place(&self, m: &BagMessage<'_>, stamp: Option<f64>) -> Place {
        Place::Message {
            index: m.index,
            topic: m.topic.to_string(),
            stamp,
        }
    }

    fn take(
        &mut self,
        m: BagMessage<'_>,
        sink: &mut dyn FnMut(&ScanRow) -> LogResult<()>,
    ) -> LogResult<()> {
        if self.topics.len() < 200 {
            self.topics
                .insert((m.topic.to_string(), m.type_name.to_string()));
        }
        let needed = m.type_name == TF_MESSAGE
            || m.type_name == LASER_SCAN
            || Some(m.topic) == self.options.pose_topic.as_deref();
        if needed && m.encoding != "cdr" {
            return Err(LogError::new(
                self.bag,
                self.place(&m, None),
                None,
                format!(
                    "the message is '{}'-encoded; ROS 2 bags are read as cdr",
                    m.encoding
                ),
            ));
        }
        if m.type_name == TF_MESSAGE && (m.topic == "/tf" || m.topic == "/tf_static") {
            let fixed = m.topic == "/tf_static";
            let list = tf_message(m.data).map_err(|e| cdr_err(self.bag, &m, None, e))?;
            for (i, t) in list.iter().enumerate() {
                self.tf
                    .insert(
                        &t.header.frame_id,
                        &t.child_frame_id,
                        t.header.stamp,
                        t.transform,
                        fixed,
                        m.topic,
                    )
                    .map_err(|e| {
                        LogError::new(
                            self.bag,
                            self.place(&m, Some(t.header.stamp)),
                            Some(&format!("transforms[{i}].child_frame_id")),
                            e,
                        )
                    })?;
            }
        } else if Some(m.topic) == self.options.pose_topic.as_deref() {
            let with_cov = match m.type_name {
                POSE_WITH_COVARIANCE_STAMPED => true,
                POSE_STAMPED => false,
                other => {
                    return Err(LogError::new(
                        self.bag,
                        self.place(&m, None),
                        None,
                        format!("the pose topic carries {other}, not {POSE_WITH_COVARIANCE_STAMPED} or {POSE_STAMPED}"),
                    ))
                }
            };
            let p = stamped_pose(m.data, with_cov).map_err(|e| cdr_err(self.bag, &m, None, e))?;
            self.poses
                .insert(
                    &p.header.frame_id,
                    m.topic,
                    p.header.stamp,
                    p.pose,
                    false,
                    m.topic,
                )
                .map_err(|e| {
                    LogError::new(
                        self.bag,
                        self.place(&m, Some(p.header.stamp)),
                        Some("header.frame_id"),
                        e,
                    )
                })?;
        } else if m.type_name == LASER_SCAN {
            self.laser_topics.insert(m.topic.to_string());
            match (&self.options.scan_topic, &self.scan_topic) {
                (Some(want), _) if want != m.topic => return Ok(()),
                (None, Some(chosen)) if chosen != m.topic => {
                    return Err(LogError::new(
                        self.bag,
                        self.place(&m, None),
                        None,
                        format!(
                            "the bag has more than one LaserScan topic ({}): name one with --scan-topic",
                            self.laser_topics.iter().cloned().collect::<Vec<_>>().join(", ")
                        ),
                    ))
                }
                _ => {}
            }
            self.scan_topic = Some(m.topic.to_string());
            let scan = laser_scan(m.data).map_err(|e| cdr_err(self.bag, &m, None, e))?;
            self.summary.scans += 1;
            self.pending.push_back(Pending {
                index: m.index,
                topic: m.topic.to_string(),
                scan,
            });
        }
        self.flush(false, sink)
    }

    fn newest(&self) -> Option<f64> {
        if self.options.pose_topic.is_some() {
            self.poses.newest()
        } else {
            self.tf.newest()
        }
    }

    fn flush(
        &mut self,
        all: bool,
        sink: &mut dyn FnMut(&ScanRow) -> LogResult<()>,
    ) -> LogResult<()> {
        let tol = self.options.tf_tolerance;
        while let Some(front) = self.pending.front() {
            let ready = all
                || self.pending.len() > MAX_PENDING
                || self
                    .newest()
                    .is_some_and(|n| n > front.scan.header.stamp + tol + RESOLVE_LAG);
            if !ready {
                break;
            }
            let Some(p) = self.pending.pop_front() else {
                break;
            };
            self.resolve(p, sink)?;
        }
        let keep_from = self
            .pending
            .front()
            .map(|p| p.scan.header.stamp)
            .or(self.newest())
            .map(|t| t - tol - 5.0 * RESOLVE_LAG);
        if let Some(t) = keep_from {
            self.tf.prune_before(t);
            self.poses.prune_before(t);
        }
        Ok(())
    }

    /// The laser's pose in the map frame at `t`, and the source it came from.
    fn pose_at(&self, frame: &str, t: f64) -> Result<(Transform, PoseSource), String> {
        let tol = self.options.tf_tolerance;
        let map = self.options.map_frame.as_str();
        match &self.options.pose_topic {
            None => {
                let pose = self.tf.lookup(map, frame, t, tol)?;
                let mut chain = self.tf.chain(map, frame)?;
                chain.push(map.to_string());
                chain.reverse();
                Ok((
                    pose,
                    PoseSource::Tf {
                        chain: chain.join(" -> "),
                    },
                ))
            }
            Some(topic) => {
                let mut base = frame.to_string();
                let mut chain = vec![base.clone()];
                while self.tf.is_static(&base) && chain.len() < 64 {
                    let Some(parent) = self.tf.parent(&base) else {
                        break;
                    };
                    base = parent.to_string();
                    chain.push(base.clone());
                }
                let mount = self.tf.lookup(&base, frame, t, tol)?;
                let robot = self.poses.lookup(map, topic, t, tol)?;
                chain.reverse();
                Ok((
                    compose(&robot, &mount),
                    PoseSource::Topic {
                        topic: topic.clone(),
                        static_chain: chain.join(" -> "),
                    },
                ))
            }
        }
    }

    fn resolve(
        &mut self,
        p: Pending,
        sink: &mut dyn FnMut(&ScanRow) -> LogResult<()>,
    ) -> LogResult<()> {
        let s = &p.scan;
        let t = s.header.stamp;
        match self.pose_at(&s.header.frame_id, t) {
            Err(why) => {
                self.summary.set_aside += 1;
                self.summary
                    .first_set_aside
                    .get_or_insert(format!("message {} on {}: {why}", p.index, p.topic));
                Ok(())
            }
            Ok((pose, source)) => {
                let lean = tilt(pose.rotation);
                if lean > MAX_TILT {
                    return Err(LogError::new(
                        self.bag,
                        Place::Message {
                            index: p.index,
                            topic: p.topic.clone(),
                            stamp: Some(t),
                        },
                        Some("header.frame_id"),
                        format!(
                            "the laser frame {} leans {:.1} degrees from {}'s z axis: a 2-D grade needs a level laser (one upside down scans the other way)",
                            s.header.frame_id,
                            lean.to_degrees(),
                            self.options.map_frame
                        ),
                    ));
                }
                self.summary.pose_source.get_or_insert(source);
                self.summary.written += 1;
                sink(&ScanRow {
                    stamp: t,
                    origin: Place::Message {
                        index: p.index,
                        topic: p.topic.clone(),
                        stamp: Some(t),
                    },
                    pose: [pose.translation[0], pose.translation[1], yaw(pose.rotation)],
                    angle_min: f64::from(s.angle_min),
                    angle_increment: f64::from(s.angle_increment),
                    range_min: f64::from(s.range_min),
                    range_max: f64::from(s.range_max),
                    ranges: s.ranges.iter().map(|&r| f64::from(r)).collect(),
                })
            }
        }
    }
}

/// Reads `bag`'s scans with their poses, handing each to `sink` in stamp order of
/// resolution; the summary says what was read, set aside, and where the poses came from.
pub fn convert_bag(
    bag: &Bag,
    options: &BagOptions,
    sink: &mut dyn FnMut(&ScanRow) -> LogResult<()>,
    progress: &mut dyn FnMut(BagProgress),
) -> LogResult<BagSummary> {
    if !(options.tf_tolerance >= 0.0 && options.tf_tolerance.is_finite()) {
        return Err(LogError::file(
            &bag.label,
            format!(
                "the tf tolerance {} s is not a non-negative number",
                options.tf_tolerance
            ),
        ));
    }
    let mut c = Converter {
        bag: &bag.label,
        options,
        tf: TfBuffer::new(),
        poses: TfBuffer::new(),
        pending: VecDeque::new(),
        scan_topic: None,
        laser_topics: BTreeSet::new(),
        topics: BTreeSet::new(),
        summary: BagSummary {
            bag: bag.label.clone(),
            storage: bag.storage.as_str(),
            messages: 0,
            scan_topic: String::new(),
            scans: 0,
            written: 0,
            set_aside: 0,
            first_set_aside: None,
            pose_source: None,
            tf_tolerance: options.tf_tolerance,
        },
    };
    let mut messages = 0u64;
    bag.messages(
        &mut |m| {
            messages += 1;
            c.take(m, sink)?;
            Ok(Flow::Continue)
        },
        progress,
    )?;
    c.flush(true, sink)?;
    c.summary.messages = messages;
    let Some(topic) = c.scan_topic.clone() else {
        let listed: Vec<String> = c
            .topics
            .iter()
            .map(|(t, ty)| format!("{t} ({ty})"))
            .collect();
        let what = match &options.scan_topic {
            Some(t) => format!("no LaserScan on {t}"),
            None => "no sensor_msgs/msg/LaserScan topic".to_string(),
        };
        return Err(LogError::file(
            &bag.label,
            format!("the bag has {what}; its topics: {}", listed.join(", ")),
        ));
    };
    c.summary.scan_topic = topic;
    if c.summary.written == 0 {
        return Err(LogError::file(
            &bag.label,
            format!(
                "none of the {} scans has a pose: {}",
                c.summary.scans,
                c.summary.first_set_aside.as_deref().unwrap_or("")
            ),
        ));
    }
    Ok(c.summary)
}

/// The first `OccupancyGrid` on `options.map_topic` (a pass that stops there), with its
/// message index, or `None` if the bag has none.
pub fn find_map(bag: &Bag, options: &BagOptions) -> LogResult<Option<(OccupancyGrid, u64)>> {
    let mut found = None;
    bag.messages(
        &mut |m| {
            if m.topic != options.map_topic || m.type_name != OCCUPANCY_GRID {
                return Ok(Flow::Continue);
            }
            let grid = occupancy_grid(m.data).map_err(|e| cdr_err(&bag.label, &m, None, e))?;
            found = Some((grid, m.index));
            Ok(Flow::Stop)
        },
        &mut |_| {},
    )?;
    Ok(found)
}
