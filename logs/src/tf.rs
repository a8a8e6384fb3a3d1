//! The transform tree of `/tf` and `/tf_static`, looked up at a stamp: the chain from a
//! target frame (`map`) down to a source frame (the scan's `frame_id`), each dynamic link
//! interpolated at the stamp (linear in translation, slerp in rotation), static links as
//! given. As tf2 does, there is no extrapolation: a stamp past a link's first or last
//! sample takes that sample only if it lies within the tolerance.

use std::collections::{BTreeMap, VecDeque};

use crate::msgs::Transform;

/// The identity transform.
pub const IDENTITY: Transform = Transform {
    translation: [0.0; 3],
    rotation: [0.0, 0.0, 0.0, 1.0],
};

/// The Hamilton product `a ⊗ b` of quaternions `[x, y, z, w]`.
fn quat_mul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    let [ax, ay, az, aw] = a;
    let [bx, by, bz, bw] = b;
    [
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ]
}

/// `v` rotated by the unit quaternion `q`.
fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let u = [q[0], q[1], q[2]];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let t = cross(u, v).map(|c| 2.0 * c);
    let ut = cross(u, t);
    [
        v[0] + q[3] * t[0] + ut[0],
        v[1] + q[3] * t[1] + ut[1],
        v[2] + q[3] * t[2] + ut[2],
    ]
}

/// `a ∘ b`: the pose `b` (given in `a`'s child frame) expressed in `a`'s parent frame.
pub fn compose(a: &Transform, b: &Transform) -> Transform {
    let r = rotate(a.rotation, b.translation);
    Transform {
        translation: [
            a.translation[0] + r[0],
            a.translation[1] + r[1],
            a.translation[2] + r[2],
        ],
        rotation: quat_mul(a.rotation, b.rotation),
    }
}

/// The yaw (rad, about z) of a rotation: `atan2(2(wz + xy), 1 − 2(y² + z²))`.
pub fn yaw(q: [f64; 4]) -> f64 {
    let [x, y, z, w] = q;
    (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z))
}

/// How far (rad) the frame's z axis leans from the parent's: 0 for a level laser, π for
/// one mounted upside down.
pub fn tilt(q: [f64; 4]) -> f64 {
    let [x, y, _, _] = q;
    (1.0 - 2.0 * (x * x + y * y)).clamp(-1.0, 1.0).acos()
}

/// The rotation about z by `theta` (rad).
pub fn from_yaw(theta: f64) -> [f64; 4] {
    let h = 0.5 * theta;
    [0.0, 0.0, h.sin(), h.cos()]
}

/// Interpolates `a` (at fraction 0) to `b` (at 1): translation linearly, rotation by
/// slerp along the shorter arc. Fractions 0 and 1 return `a` and `b` exactly.
pub fn interpolate(a: &Transform, b: &Transform, s: f64) -> Transform {
    if s <= 0.0 {
        return *a;
    }
    if s >= 1.0 {
        return *b;
    }
    let lerp = |p: f64, q: f64| p + (q - p) * s;
    let translation = [0, 1, 2].map(|i| lerp(a.translation[i], b.translation[i]));
    let qa = a.rotation;
    let mut qb = b.rotation;
    let mut dot: f64 = (0..4).map(|i| qa[i] * qb[i]).sum();
    if dot < 0.0 {
        qb = qb.map(|c| -c);
        dot = -dot;
    }
    let (wa, wb) = if dot > 0.9995 {
        (1.0 - s, s)
    } else {
        let omega = dot.min(1.0).acos();
        let sin = omega.sin();
        (((1.0 - s) * omega).sin() / sin, (s * omega).sin() / sin)
    };
    let mut q = [0, 1, 2, 3].map(|i| wa * qa[i] + wb * qb[i]);
    let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt();
    if norm > 0.0 {
        q = q.map(|c| c / norm);
    }
    Transform {
        translation,
        rotation: q,
    }
}

/// One link of the tree: a child frame's pose in its parent.
#[derive(Debug, Clone)]
struct Link {
    parent: String,
    /// From `/tf_static`: one value for all time.
    fixed: Option<Transform>,
    /// From `/tf`: samples in stamp order.
    samples: VecDeque<(f64, Transform)>,
    /// The topic the link came from, for messages.
    topic: String,
}

/// The transform tree, fed in bag order and pruned as scans are resolved.
#[derive(Debug, Clone, Default)]
pub struct TfBuffer {
    links: BTreeMap<String, Link>,
    newest: Option<f64>,
}

/// A frame's name as tf2 keys it: without a leading `/` (ROS 1's `/base_laser`).
fn bare(frame: &str) -> &str {
    frame.strip_prefix('/').unwrap_or(frame)
}

/// The most links a chain may have before it is called a cycle.
const MAX_CHAIN: usize = 64;

fn t3(t: f64) -> String {
    format!("{t:.3} s")
}

impl TfBuffer {
    /// An empty tree.
    pub fn new() -> TfBuffer {
        TfBuffer::default()
    }

    /// The newest dynamic stamp seen (s).
    pub fn newest(&self) -> Option<f64> {
        self.newest
    }

    /// Adds `parent -> child` at `stamp`, static (for all time) or one dynamic sample. A
    /// child given a second parent is refused (a tree has one), naming both.
    pub fn insert(
        &mut self,
        parent: &str,
        child: &str,
        stamp: f64,
        transform: Transform,
        fixed: bool,
        topic: &str,
    ) -> Result<(), String> {
        let (parent, child) = (bare(parent), bare(child));
        let link = self.links.entry(child.to_string()).or_insert_with(|| Link {
            parent: parent.to_string(),
            fixed: None,
            samples: VecDeque::new(),
            topic: topic.to_string(),
        });
        if link.parent != parent {
            return Err(format!(
                "frame {child} has two parents: {} (on {}) and {parent} (on {topic})",
                link.parent, link.topic
            ));
        }
        if fixed {
            link.fixed = Some(transform);
            return Ok(());
        }
        let at = link.samples.partition_point(|(t, _)| *t <= stamp);
        if at > 0 && link.samples[at - 1].0 == stamp {
            link.samples[at - 1].1 = transform;
        } else {
            link.samples.insert(at, (stamp, transform));
        }
        self.newest = Some(self.newest.map_or(stamp, |n| n.max(stamp)));
        Ok(())
    }

    /// Drops dynamic samples no lookup at or after `t` can need (each link keeps its last
    /// sample before `t`).
    pub fn prune_before(&mut self, t: f64) {
        for link in self.links.values_mut() {
            while link.samples.len() > 1 && link.samples[1].0 <= t {
                link.samples.pop_front();
            }
        }
    }

    /// The parent of `frame`, if it has one.
    pub fn parent(&self, frame: &str) -> Option<&str> {
        self.links.get(bare(frame)).map(|l| l.parent.as_str())
    }

    /// Is `frame`'s link to its parent static?
    pub fn is_static(&self, frame: &str) -> bool {
        self.links
            .get(bare(frame))
            .is_some_and(|l| l.fixed.is_some())
    }

    fn link_at(&self, child: &str, link: &Link, t: f64, tol: f64) -> Result<Transform, String> {
        if let Some(f) = link.fixed {
            return Ok(f);
        }
        let s = &link.samples;
        let (Some(first), Some(last)) = (s.front(), s.back()) else {
            return Err(format!(
                "{} has {} -> {child} with no sample",
                link.topic, link.parent
            ));
        };
        let span = format!(
            "{} has {} -> {child} from {} up to {}",
            link.topic,
            link.parent,
            t3(first.0),
            t3(last.0)
        );
        let at = s.partition_point(|(u, _)| *u <= t);
        let before = at.checked_sub(1).map(|i| s[i]);
        let after = s.get(at).copied();
        let near = match (before, after) {
            (Some(b), _) if b.0 == t => return Ok(b.1),
            (Some(b), Some(a)) => (t - b.0).min(a.0 - t),
            (Some(b), None) => t - b.0,
            (None, Some(a)) => a.0 - t,
            (None, None) => f64::INFINITY,
        };
        if near > tol {
            return Err(format!("{span} (none within {})", t3(tol)));
        }
        Ok(match (before, after) {
            (Some(b), Some(a)) => interpolate(&b.1, &a.1, (t - b.0) / (a.0 - b.0)),
            (Some(b), None) => b.1,
            (None, Some(a)) => a.1,
            (None, None) => IDENTITY,
        })
    }

    /// The frames from `source` up to (not including) `target`, each with its link, or why
    /// there is no such chain.
    pub fn chain(&self, target: &str, source: &str) -> Result<Vec<String>, String> {
        let (target, source) = (bare(target), bare(source));
        let mut frames = Vec::new();
        let mut frame = source.to_string();
        while frame != target {
            if frames.len() >= MAX_CHAIN {
                return Err(format!(
                    "the chain from {source} has more than {MAX_CHAIN} links (a cycle?)"
                ));
            }
            let Some(link) = self.links.get(&frame) else {
                let mut path = frames.clone();
                path.push(frame.clone());
                return Err(format!(
                    "the chain {} ends at {frame}, which has no parent in /tf or /tf_static",
                    path.join(" -> ")
                ));
            };
            frames.push(frame.clone());
            frame = link.parent.clone();
        }
        Ok(frames)
    }

    /// `source`'s pose in `target` at stamp `t`, or why not ("no transform from map to
    /// base_scan at t = 12.300 s: /tf has map -> odom from 0.000 s up to 12.100 s").
    pub fn lookup(
        &self,
        target: &str,
        source: &str,
        t: f64,
        tol: f64,
    ) -> Result<Transform, String> {
        let why = |reason: String| {
            format!(
                "no transform from {target} to {source} at t = {}: {reason}",
                t3(t)
            )
        };
        let frames = self.chain(target, source).map_err(why)?;
        let mut pose = IDENTITY;
        for child in &frames {
            let link = &self.links[child];
            let step = self.link_at(child, link, t, tol).map_err(why)?;
            pose = compose(&step, &pose);
        }
        Ok(pose)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn planar(x: f64, y: f64, theta: f64) -> Transform {
        Transform {
            translation: [x, y, 0.0],
            rotation: from_yaw(theta),
        }
    }

    #[test]
    fn a_chain_composes_and_interpolates() {
        let mut tf = TfBuffer::new();
        tf.insert("map", "odom", 0.0, planar(1.0, 0.0, 0.0), false, "/tf")
            .unwrap();
        tf.insert("map", "odom", 2.0, planar(3.0, 0.0, 0.0), false, "/tf")
            .unwrap();
        tf.insert(
            "odom",
            "base_link",
            0.0,
            planar(0.0, 0.0, 0.0),
            false,
            "/tf",
        )
        .unwrap();
        tf.insert(
            "odom",
            "base_link",
            2.0,
            planar(0.0, 0.0, 1.0),
            false,
            "/tf",
        )
        .unwrap();
        tf.insert(
            "base_link",
            "laser",
            0.0,
            planar(0.5, 0.0, 0.0),
            true,
            "/tf_static",
        )
        .unwrap();
        let p = tf.lookup("map", "laser", 1.0, 1.0).unwrap();
        // map -> odom at (2, 0); base turned by 0.5 rad; the laser 0.5 m ahead of it.
        assert!((p.translation[0] - (2.0 + 0.5 * 0.5f64.cos())).abs() < 1e-12);
        assert!((p.translation[1] - 0.5 * 0.5f64.sin()).abs() < 1e-12);
        assert!((yaw(p.rotation) - 0.5).abs() < 1e-12);
        // Exactly at a sample: the sample itself.
        let p = tf.lookup("map", "base_link", 2.0, 0.1).unwrap();
        assert_eq!(p.translation[0], 3.0);
    }

    #[test]
    fn no_transform_names_the_frames_and_the_span() {
        let mut tf = TfBuffer::new();
        tf.insert("map", "odom", 12.1, IDENTITY, false, "/tf")
            .unwrap();
        tf.insert("odom", "base_scan", 0.0, IDENTITY, true, "/tf_static")
            .unwrap();
        let e = tf.lookup("map", "base_scan", 12.3, 0.1).unwrap_err();
        assert_eq!(
            e,
            "no transform from map to base_scan at t = 12.300 s: /tf has map -> odom from 12.100 s up to 12.100 s (none within 0.100 s)"
        );
        assert!(tf.lookup("map", "base_scan", 12.15, 0.1).is_ok());
        // A ROS 1 style leading slash names the same frame.
        assert!(tf.lookup("/map", "/base_scan", 12.15, 0.1).is_ok());
        let e = tf.lookup("map", "laser", 1.0, 0.1).unwrap_err();
        assert!(
            e.contains("the chain laser ends at laser, which has no parent"),
            "{e}"
        );
        let e = tf
            .insert("world", "odom", 0.0, IDENTITY, false, "/tf")
            .unwrap_err();
        assert!(
            e.contains("frame odom has two parents: map (on /tf) and world (on /tf)"),
            "{e}"
        );
    }

    #[test]
    fn slerp_keeps_unit_length_and_takes_the_short_arc() {
        let a = planar(0.0, 0.0, 3.0);
        let b = planar(0.0, 0.0, -3.0);
        let m = interpolate(&a, &b, 0.5);
        let n: f64 = m.rotation.iter().map(|c| c * c).sum();
        assert!((n - 1.0).abs() < 1e-12);
        // Halfway between 3 and -3 the short way round is pi, not 0.
        assert!((yaw(m.rotation).abs() - std::f64::consts::PI).abs() < 1e-9);
        assert!(tilt(from_yaw(1.0)) < 1e-12);
        assert!((tilt([1.0, 0.0, 0.0, 0.0]) - std::f64::consts::PI).abs() < 1e-9);
    }
}
