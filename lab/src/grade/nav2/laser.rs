//! What nav2's `AmclNode::laserReceived` does to a LaserScan before a laser model sees
//! it, and which readings each model then skips.
//!
//! - **float32.** A LaserScan's ranges, angles and range limits are float32; nav2
//!   computes with those values widened to double. A scan file holds decimal text, so
//!   every one of those values is rounded to float32 here first (`as f32 as f64`), at
//!   this boundary and nowhere else.
//! - **Limits.** `range_max = min(scan.range_max, laser_max_range)` when
//!   `laser_max_range > 0` (compared as float32); `range_min = max(scan.range_min,
//!   laser_min_range)` when `laser_min_range > 0`. A reading `≤ range_min` becomes
//!   `range_max` (so `−inf`, "too close", does too).
//! - **Bearings.** `angle_min + i · angle_increment`, where nav2 takes both through the
//!   base frame as quaternions: `angle_min` comes back wrapped into `(−π, π]` and the
//!   increment as `yaw(angle_min + angle_increment) − angle_min` (the float32 sum),
//!   wrapped into `[−π, π)`. The quaternion round trip's last-bit rounding is not
//!   reproduced; a laser mounted upside down (a rotated base frame) is not modelled.
//! - **Subsampling.** nav2 uses beams `0, step, 2 step, …` with `step = (n − 1) /
//!   (max_beams − 1)` (integer division). The likelihood field raises a step of 0 to 1;
//!   the beam model does not (nav2 would never finish the scan), which is reported.
//! - **Skips.** The likelihood field skips NaN and readings `≥ range_max`; the beam model
//!   skips NaN and gives `+inf` no term at all (every term of its `pz` is 0 there).

use inloop_files::amcl::{AmclParams, LaserModel};
use inloop_files::scans::{InvalidReason, Reading, Scan};

/// A LaserScan's limits and beam geometry as nav2 uses them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaserSetup {
    /// The maximum range every reading is measured against (m).
    pub range_max: f64,
    /// Readings at or below it become `range_max` (m).
    pub range_min: f64,
    /// Beam 0's bearing (rad).
    pub angle_min: f64,
    /// The bearing step (rad).
    pub angle_increment: f64,
    /// nav2's subsampling step, as nav2 computes it (may be 0, see the module docs).
    pub step: i64,
}

impl LaserSetup {
    /// nav2's setup for `scan` under `params`.
    pub fn new(scan: &Scan, params: &AmclParams) -> LaserSetup {
        let scan_max = scan.range_max as f32;
        let scan_min = scan.range_min as f32;
        let range_max = if params.laser_max_range > 0.0 {
            let cap = params.laser_max_range as f32;
            // std::min(a, b) is (b < a) ? b : a.
            if cap < scan_max {
                cap
            } else {
                scan_max
            }
        } else {
            scan_max
        };
        let range_min = if params.laser_min_range > 0.0 {
            let floor = params.laser_min_range as f32;
            // std::max(a, b) is (a < b) ? b : a.
            if scan_min < floor {
                floor
            } else {
                scan_min
            }
        } else {
            scan_min
        };
        let a_min = scan.angle_min as f32;
        let a_next = a_min + scan.angle_increment as f32;
        let yaw = |a: f32| {
            let a = f64::from(a);
            libm::atan2(libm::sin(a), libm::cos(a))
        };
        let angle_min = yaw(a_min);
        let pi = core::f64::consts::PI;
        let inc = yaw(a_next) - angle_min;
        let angle_increment = libm::fmod(inc + 5.0 * pi, 2.0 * pi) - pi;
        let n = scan.readings.len() as i64;
        let step = if params.max_beams >= 2 && n >= 1 {
            (n - 1) / (params.max_beams - 1)
        } else {
            0
        };
        LaserSetup {
            range_max: f64::from(range_max),
            range_min: f64::from(range_min),
            angle_min,
            angle_increment,
            step,
        }
    }

    /// Beam `i`'s bearing.
    pub fn bearing(&self, i: usize) -> f64 {
        self.angle_min + (i as f64 * self.angle_increment)
    }

    /// The range nav2 hands its model for a logged reading `raw`: the float32 value, or
    /// `range_max` when it is at or below `range_min`.
    pub fn received(&self, raw: f64) -> f64 {
        let z = f64::from(raw as f32);
        if z <= self.range_min {
            self.range_max
        } else {
            z
        }
    }

    /// Whether nav2's subsampling (of `model`) uses beam `i`.
    pub fn uses(&self, model: LaserModel, i: usize) -> bool {
        let step = match model {
            LaserModel::LikelihoodField => self.step.max(1),
            LaserModel::Beam => self.step,
        };
        step >= 1 && (i as i64) % step == 0
    }
}

/// The value a scan file logged for a reading (the classification undone).
pub fn logged_value(r: &Reading) -> f64 {
    match *r {
        Reading::Range(z) => z,
        Reading::NoReturn => f64::INFINITY,
        Reading::TooClose => f64::NEG_INFINITY,
        Reading::Invalid(InvalidReason::NotANumber) => f64::NAN,
        Reading::Invalid(InvalidReason::BelowMin(z))
        | Reading::Invalid(InvalidReason::AboveMax(z)) => z,
    }
}

/// What a model does with a received reading.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Handling {
    /// Scored (and graded here).
    Scored,
    /// NaN: skipped by both models.
    NotANumber,
    /// `≥ range_max`: skipped by the likelihood field.
    AtOrBeyondMax,
    /// `+inf` under the beam model: every term is 0, so it adds nothing.
    Infinite,
    /// Negative (a sensor whose `range_min` is below 0): outside any density's support.
    Negative,
}

impl Handling {
    /// A stable identifier (readings.csv, the report).
    pub fn id(self) -> &'static str {
        match self {
            Handling::Scored => "scored",
            Handling::NotANumber => "nan",
            Handling::AtOrBeyondMax => "at_or_beyond_range_max",
            Handling::Infinite => "infinite",
            Handling::Negative => "negative",
        }
    }

    /// Every kind a reading can be set aside as, in report order.
    pub const SET_ASIDE: [Handling; 4] = [
        Handling::NotANumber,
        Handling::AtOrBeyondMax,
        Handling::Infinite,
        Handling::Negative,
    ];

    /// Why, in a sentence's words.
    pub fn describe(self) -> &'static str {
        match self {
            Handling::Scored => "scored by nav2 and graded",
            Handling::NotANumber => "NaN: nav2 skips it",
            Handling::AtOrBeyondMax => {
                "at or beyond range_max: nav2's likelihood field skips it (no-return codes, and readings at or below range_min, land here)"
            }
            Handling::Infinite => "+inf: every term of nav2's beam pz is 0, so it adds nothing",
            Handling::Negative => "negative: no density covers it",
        }
    }
}

/// How `model` handles received range `z` against `range_max`.
pub fn handling(model: LaserModel, z: f64, range_max: f64) -> Handling {
    if z.is_nan() {
        Handling::NotANumber
    } else if model == LaserModel::LikelihoodField && z >= range_max {
        Handling::AtOrBeyondMax
    } else if z == f64::INFINITY {
        Handling::Infinite
    } else if z < 0.0 {
        Handling::Negative
    } else {
        Handling::Scored
    }
}
