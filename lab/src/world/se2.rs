//! Planar robot poses: a position in metres and a heading in radians.
//!
//! Every pose in the Apartment, the true robot's and each particle's, is an [`Se2`].
//! The odometry motion model of `mcl.rs` and the beam geometry of the ray caster and
//! the likelihood field are written in terms of it.

use core::f64::consts::{PI, TAU};

/// A pose in the plane: position `(x, y)` in metres, heading `theta` in radians
/// measured counter-clockwise from the +x axis of the map.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Se2 {
    /// Position along the map's x axis, metres.
    pub x: f64,
    /// Position along the map's y axis, metres.
    pub y: f64,
    /// Heading, radians, counter-clockwise from +x.
    pub theta: f64,
}

/// Wraps an angle into `[-pi, pi)`, so headings can be compared and averaged.
///
/// A non-finite angle is returned unchanged (NaN stays NaN for the caller to reject).
pub fn wrap_angle(angle: f64) -> f64 {
    if !angle.is_finite() {
        return angle;
    }
    let wrapped = angle - TAU * libm::floor((angle + PI) / TAU);
    // Rounding can land exactly on +pi; fold it onto the half-open interval.
    if wrapped >= PI {
        wrapped - TAU
    } else {
        wrapped
    }
}

impl Se2 {
    /// A pose from its three coordinates.
    pub const fn new(x: f64, y: f64, theta: f64) -> Se2 {
        Se2 { x, y, theta }
    }

    /// True when all three coordinates are finite numbers.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }

    /// Rejects a pose with a NaN or infinite coordinate, naming it `what`.
    pub fn check_finite(&self, what: &'static str) -> inloop_core::error::Result<()> {
        if self.is_finite() {
            Ok(())
        } else {
            Err(inloop_core::error::Error::NonFinite { what })
        }
    }

    /// Composition `self ⊕ local`: the pose reached by moving `local` expressed in
    /// this pose's own frame (forward `local.x`, left `local.y`, then turning).
    pub fn compose(&self, local: &Se2) -> Se2 {
        let (sin_t, cos_t) = (libm::sin(self.theta), libm::cos(self.theta));
        Se2 {
            x: self.x + cos_t * local.x - sin_t * local.y,
            y: self.y + sin_t * local.x + cos_t * local.y,
            theta: wrap_angle(self.theta + local.theta),
        }
    }

    /// The inverse pose: `p.compose(&p.inverse())` is the identity.
    pub fn inverse(&self) -> Se2 {
        let (sin_t, cos_t) = (libm::sin(self.theta), libm::cos(self.theta));
        Se2 {
            x: -cos_t * self.x - sin_t * self.y,
            y: sin_t * self.x - cos_t * self.y,
            theta: wrap_angle(-self.theta),
        }
    }

    /// `other` expressed in this pose's frame: `self.compose(&self.between(other)) == other`.
    pub fn between(&self, other: &Se2) -> Se2 {
        self.inverse().compose(other)
    }

    /// Maps a point given in this pose's frame into the map frame.
    pub fn transform_point(&self, local_x: f64, local_y: f64) -> (f64, f64) {
        let (sin_t, cos_t) = (libm::sin(self.theta), libm::cos(self.theta));
        (
            self.x + cos_t * local_x - sin_t * local_y,
            self.y + sin_t * local_x + cos_t * local_y,
        )
    }

    /// Euclidean distance between the two positions, metres (headings ignored).
    pub fn distance(&self, other: &Se2) -> f64 {
        libm::hypot(self.x - other.x, self.y - other.y)
    }

    /// Absolute heading difference, wrapped, in `[0, pi]`.
    pub fn heading_error(&self, other: &Se2) -> f64 {
        libm::fabs(wrap_angle(self.theta - other.theta))
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn wrap_angle_lands_in_half_open_interval() {
        for k in -40..=40 {
            let a = k as f64 * 0.37;
            let w = wrap_angle(a);
            assert!((-PI..PI).contains(&w), "{a} -> {w}");
            // Same direction: the difference is a whole number of turns.
            let turns = (a - w) / TAU;
            assert!((turns - libm::round(turns)).abs() < 1e-9);
        }
        assert_eq!(wrap_angle(PI), -PI);
        assert!(wrap_angle(f64::NAN).is_nan());
    }

    #[test]
    fn compose_inverse_and_between_agree() {
        let a = Se2::new(1.0, -2.0, 0.7);
        let b = Se2::new(-0.5, 3.0, -2.9);
        let identity = a.compose(&a.inverse());
        assert!(identity.x.abs() < 1e-12 && identity.y.abs() < 1e-12);
        assert!(identity.theta.abs() < 1e-12);
        let back = a.compose(&a.between(&b));
        assert!((back.x - b.x).abs() < 1e-12 && (back.y - b.y).abs() < 1e-12);
        assert!(back.heading_error(&b) < 1e-12);
        // Moving one metre forward at heading pi/2 goes up the y axis.
        let p = Se2::new(0.0, 0.0, PI / 2.0).compose(&Se2::new(1.0, 0.0, 0.0));
        assert!(p.x.abs() < 1e-12 && (p.y - 1.0).abs() < 1e-12);
        assert!((a.distance(&b) - libm::hypot(1.5, 5.0)).abs() < 1e-12);
    }
}
