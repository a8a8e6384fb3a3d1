//! Simulated range sensors, and the data loop of `learn_observation_model`.
//!
//! "Learning the model from the model you already have": a map, a ray caster and a
//! physical model of the sensor generate (z*, z) pairs at any volume (lines 2-7 of the
//! learn_observation_model box). [`RangeSensor`] is the physical model's sampling
//! side; [`sample_readings`] is the loop. The chapter's circularity caveat applies to
//! everything trained on this data: it is calibrated with respect to the simulator.

use alloc::vec::Vec;

use crate::world::{expected_ranges, sample_free_pose, OccGrid, Se2};
use inloop_core::error::{check_range, Error, Result};
use inloop_core::Rng;
use inloop_core::{BeamModel, BeamParams};
use inloop_core::{BeamScore, ObservationModel};

/// A simulator of one beam's reading given its noise-free expected range:
/// z ~ p(z | z*), line 5 of learn_observation_model (the forward model, §9.3.2).
pub trait RangeSensor {
    /// Draws one reading for a beam whose expected range is `z_star`.
    fn sample(&self, z_star: f64, rng: &mut Rng) -> f64;
}

impl RangeSensor for BeamModel {
    fn sample(&self, z_star: f64, rng: &mut Rng) -> f64 {
        BeamModel::sample(self, z_star, rng)
    }
}

/// A LiDAR whose beam mixture changes with the expected range, as real ones do and
/// as the chapter says the hand-tuned model's single sigma_hit cannot capture ("a
/// beam returning from 7 m is not the beam returning from 70 cm"):
///
/// - sigma_hit(z*) = `sigma_0 + sigma_1 * z*` (ranging noise grows with distance),
/// - z_short(z*) = `z_short_0 + z_short_1 * u`, u = z*/max_range (a long beam crosses
///   more space where something unexpected can stand),
/// - z_max(z*) = `z_max_0 + z_max_1 * u^2` (weak far returns drop out more often),
/// - z_rand constant, z_hit = 1 - z_short - z_max - z_rand.
///
/// At each z* it is exactly a Chapter 10 [`BeamModel`] ([`RangeDependentSensor::at`]),
/// so its density, CDF and atom are the beam model's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeDependentSensor {
    sigma_0: f64,
    sigma_1: f64,
    z_short_0: f64,
    z_short_1: f64,
    z_max_0: f64,
    z_max_1: f64,
    z_rand: f64,
    lambda_short: f64,
    max_range: f64,
}

impl RangeDependentSensor {
    /// The documented simulator LiDAR of this project, fixed before any model was
    /// trained on it: sigma_hit = 0.02 m + 1.5% of z* (0.02 m at contact, 0.14 m at
    /// 8 m), z_short from 0.02 to 0.12, z_max from 0.01 to 0.10 (quadratic in u),
    /// z_rand 0.03, lambda_short 1 / m, max_range 8 m (the clinic's).
    pub fn lidar() -> RangeDependentSensor {
        RangeDependentSensor {
            sigma_0: 0.02,
            sigma_1: 0.015,
            z_short_0: 0.02,
            z_short_1: 0.10,
            z_max_0: 0.01,
            z_max_1: 0.09,
            z_rand: 0.03,
            lambda_short: 1.0,
            max_range: 8.0,
        }
    }

    /// A range-dependent sensor with the given coefficients (see the type's docs).
    ///
    /// Rejects any coefficient that is negative or non-finite, a non-positive
    /// `sigma_0`, `lambda_short` or `max_range`, and any coefficients for which the
    /// weights leave z_hit below 0.01 somewhere in [0, max_range] (the extremes are at
    /// u = 0 and u = 1, since every weight is monotone in u).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        sigma_0: f64,
        sigma_1: f64,
        z_short_0: f64,
        z_short_1: f64,
        z_max_0: f64,
        z_max_1: f64,
        z_rand: f64,
        lambda_short: f64,
        max_range: f64,
    ) -> Result<RangeDependentSensor> {
        check_range("max_range", max_range, 1e-3, 1e6)?;
        check_range("sigma_0", sigma_0, 1e-4, max_range)?;
        check_range("sigma_1", sigma_1, 0.0, 10.0)?;
        check_range("lambda_short", lambda_short, 1e-6, 1e6)?;
        for (what, value) in [
            ("z_short_0", z_short_0),
            ("z_short_1", z_short_1),
            ("z_max_0", z_max_0),
            ("z_max_1", z_max_1),
            ("z_rand", z_rand),
        ] {
            check_range(what, value, 0.0, 1.0)?;
        }
        let far_rest = z_short_0 + z_short_1 + z_max_0 + z_max_1 + z_rand;
        if 1.0 - far_rest < 0.01 {
            return Err(Error::Invalid {
                what: "RangeDependentSensor weights",
                why: alloc::format!(
                    "z_short + z_max + z_rand reaches {far_rest} at max_range, leaving z_hit below 0.01"
                ),
            });
        }
        Ok(RangeDependentSensor {
            sigma_0,
            sigma_1,
            z_short_0,
            z_short_1,
            z_max_0,
            z_max_1,
            z_rand,
            lambda_short,
            max_range,
        })
    }

    /// The sensor's maximum range, metres.
    pub fn max_range(&self) -> f64 {
        self.max_range
    }

    /// The sensor's rate of the unexpected-obstacle exponential, 1 / m.
    pub fn lambda_short(&self) -> f64 {
        self.lambda_short
    }

    /// The Chapter 10 beam mixture this sensor is at expected range `z_star`.
    ///
    /// `z_star` is clamped to [0, max_range] for the parameter curves (a NaN counts
    /// as max_range), so the returned model always has valid weights; the model's own
    /// density still sees the caller's `z_star`.
    pub fn at(&self, z_star: f64) -> BeamModel {
        let z_star = if z_star.is_nan() {
            self.max_range
        } else {
            z_star.clamp(0.0, self.max_range)
        };
        let u = z_star / self.max_range;
        let z_short = self.z_short_0 + self.z_short_1 * u;
        let z_max = self.z_max_0 + self.z_max_1 * u * u;
        let model = BeamModel::from_normalized(
            BeamParams {
                z_hit: 1.0 - z_short - z_max - self.z_rand,
                z_short,
                z_max,
                z_rand: self.z_rand,
                sigma_hit: self.sigma_0 + self.sigma_1 * z_star,
                lambda_short: self.lambda_short,
            },
            self.max_range,
        );
        // `new` and `lidar` admit only coefficients whose weights stay in [0, 1] with
        // z_hit >= 0.01 and whose width stays in range, so the fallback (this sensor's
        // hit Gaussian alone) is never taken; it keeps the method total.
        model.unwrap_or_else(|| {
            BeamModel::new(
                BeamParams {
                    z_hit: 1.0,
                    z_short: 0.0,
                    z_max: 0.0,
                    z_rand: 0.0,
                    sigma_hit: self.sigma_0,
                    lambda_short: self.lambda_short,
                },
                self.max_range,
            )
            .unwrap_or(crate::book::BOOK_TRUE_SENSOR)
        })
    }
}

impl RangeSensor for RangeDependentSensor {
    fn sample(&self, z_star: f64, rng: &mut Rng) -> f64 {
        self.at(z_star).sample(z_star, rng)
    }
}

impl ObservationModel for RangeDependentSensor {
    fn beam_log_density(&self, z: f64, z_star: f64) -> f64 {
        self.at(z_star).beam_log_density(z, z_star)
    }

    fn beam_cdf(&self, z: f64, z_star: f64) -> f64 {
        self.at(z_star).beam_cdf(z, z_star)
    }

    fn beam_atom(&self, z: f64, z_star: f64) -> f64 {
        self.at(z_star).beam_atom(z, z_star)
    }

    fn beam_score(&self, z: f64, z_star: f64) -> BeamScore {
        self.at(z_star).beam_score(z, z_star)
    }
}

/// The data loop of learn_observation_model (lines 2-7): for each of `n_poses` poses
/// drawn uniformly over the free space of `grid` (at least `clearance` from any
/// obstacle), ray-cast z* for every beam angle and draw a reading z from `sensor`.
///
/// Returns the (z*, z) pairs pose by pose, `angles.len()` consecutive pairs per pose,
/// so a caller can split the data by pose. Empty when `n_poses` or `angles` is.
pub fn sample_readings<S: RangeSensor + ?Sized>(
    grid: &OccGrid,
    sensor: &S,
    n_poses: usize,
    angles: &[f64],
    max_range: f64,
    clearance: f64,
    rng: &mut Rng,
) -> Vec<(f64, f64)> {
    let mut pairs = Vec::with_capacity(n_poses.saturating_mul(angles.len()));
    for _ in 0..n_poses {
        let pose = sample_free_pose(grid, clearance, rng);
        for z_star in expected_ranges(grid, &pose, angles, max_range) {
            pairs.push((z_star, sensor.sample(z_star, rng)));
        }
    }
    pairs
}

/// One simulated scan: the pose it was taken from and its `(z*, z)` pairs, beam by beam.
pub type PosedScan = (Se2, Vec<(f64, f64)>);

/// [`sample_readings`] with each pose kept beside its scan: the same draws in the same
/// order (the pose, then one reading per beam), so flattening the scans gives exactly
/// `sample_readings`'s pairs (a test holds them to that). What a simulated robot's log is
/// made of.
pub fn sample_scans<S: RangeSensor + ?Sized>(
    grid: &OccGrid,
    sensor: &S,
    n_poses: usize,
    angles: &[f64],
    max_range: f64,
    clearance: f64,
    rng: &mut Rng,
) -> Vec<PosedScan> {
    let mut scans = Vec::with_capacity(n_poses);
    for _ in 0..n_poses {
        let pose = sample_free_pose(grid, clearance, rng);
        let scan = expected_ranges(grid, &pose, angles, max_range)
            .into_iter()
            .map(|z_star| (z_star, sensor.sample(z_star, rng)))
            .collect();
        scans.push((pose, scan));
    }
    scans
}

/// learn_observation_model, line 8: three disjoint sets of readings (train, validation,
/// test), `poses[k]` poses each, every set from its own fork of `rng` (taken in that
/// order), so no pose contributes to two sets.
pub fn sample_splits<S: RangeSensor + ?Sized>(
    grid: &OccGrid,
    sensor: &S,
    poses: [usize; 3],
    angles: &[f64],
    max_range: f64,
    clearance: f64,
    rng: &mut Rng,
) -> [Vec<(f64, f64)>; 3] {
    poses.map(|n_poses| {
        let mut sub = rng.fork();
        sample_readings(
            grid, sensor, n_poses, angles, max_range, clearance, &mut sub,
        )
    })
}

/// [`sample_splits`] with each pose kept beside its scan (the same draws; a test holds
/// the two together).
pub fn sample_scan_splits<S: RangeSensor + ?Sized>(
    grid: &OccGrid,
    sensor: &S,
    poses: [usize; 3],
    angles: &[f64],
    max_range: f64,
    clearance: f64,
    rng: &mut Rng,
) -> [Vec<PosedScan>; 3] {
    poses.map(|n_poses| {
        let mut sub = rng.fork();
        sample_scans(
            grid, sensor, n_poses, angles, max_range, clearance, &mut sub,
        )
    })
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::world::{apartment, beam_angles};
    use inloop_core::calibrate;

    /// A noise-free sensor that draws nothing: z = z*.
    struct Exact;

    impl RangeSensor for Exact {
        fn sample(&self, z_star: f64, _rng: &mut Rng) -> f64 {
            z_star
        }
    }

    /// The sampler and the density of the range-dependent sensor are two separate
    /// pieces of code; a flat PIT of its own samples (chi2 below the 0.999 quantile
    /// of chi2 with 14 degrees of freedom, 36.12) shows they describe one distribution.
    #[test]
    fn range_dependent_samples_graded_by_itself_give_a_flat_pit() {
        let sensor = RangeDependentSensor::lidar();
        let grid = apartment();
        let mut rng = Rng::seed_from_u64(2525);
        let pairs = sample_readings(&grid, &sensor, 1000, &beam_angles(20), 8.0, 0.3, &mut rng);
        assert_eq!(pairs.len(), 20_000);
        let report = calibrate(&sensor, &pairs, &mut rng).unwrap();
        assert!(report.pit_chi2 < 36.12, "chi2 = {}", report.pit_chi2);

        // The dropout atom: the count of readings at max_range must match the sum of
        // the per-beam probabilities z_max(z*) to within four binomial sds.
        let expected: f64 = pairs.iter().map(|p| sensor.at(p.0).z_max()).sum();
        let var: f64 = pairs
            .iter()
            .map(|p| sensor.at(p.0).z_max() * (1.0 - sensor.at(p.0).z_max()))
            .sum();
        let at_max = pairs.iter().filter(|p| p.1 == 8.0).count() as f64;
        assert!(
            (at_max - expected).abs() < 4.0 * libm::sqrt(var),
            "{at_max} vs {expected}"
        );
    }

    #[test]
    fn mixture_parameters_follow_the_documented_curves() {
        let sensor = RangeDependentSensor::lidar();
        // Hand values: sigma = 0.02 + 0.015 z*, z_short = 0.02 + 0.1 u, z_max = 0.01 + 0.09 u^2.
        let near = sensor.at(0.0);
        let far = sensor.at(8.0);
        let mid = sensor.at(4.0);
        assert!((near.sigma_hit() - 0.02).abs() < 1e-15 && (far.sigma_hit() - 0.14).abs() < 1e-15);
        assert!((mid.z_short() - 0.07).abs() < 1e-15 && (mid.z_max() - 0.0325).abs() < 1e-15);
        assert!((far.z_hit() - 0.75).abs() < 1e-15 && (near.z_hit() - 0.94).abs() < 1e-15);
        let mut previous = near;
        for k in 1..=80 {
            let m = sensor.at(0.1 * k as f64);
            let total = m.z_hit() + m.z_short() + m.z_max() + m.z_rand();
            assert!((total - 1.0).abs() < 1e-15);
            assert!(m.sigma_hit() > previous.sigma_hit() && m.z_short() > previous.z_short());
            assert!(m.z_max() > previous.z_max() && m.z_hit() < previous.z_hit());
            previous = m;
        }
        // Out-of-range and NaN expected ranges fall back to the ends of the curves.
        assert_eq!(sensor.at(f64::NAN), far);
        assert_eq!(sensor.at(50.0), far);
        assert_eq!(sensor.at(-1.0), near);
        // The constructor reproduces the documented sensor.
        let rebuilt =
            RangeDependentSensor::new(0.02, 0.015, 0.02, 0.10, 0.01, 0.09, 0.03, 1.0, 8.0).unwrap();
        assert_eq!(rebuilt, sensor);
    }

    #[test]
    fn constructor_rejects_bad_coefficients() {
        let ok = [0.02, 0.015, 0.02, 0.10, 0.01, 0.09, 0.03, 1.0, 8.0];
        let build = |c: [f64; 9]| {
            RangeDependentSensor::new(c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8])
        };
        assert!(build(ok).is_ok());
        for (i, bad) in [
            (0, 0.0),
            (1, -0.1),
            (2, f64::NAN),
            (4, -0.01),
            (7, 0.0),
            (8, f64::INFINITY),
        ] {
            let mut c = ok;
            c[i] = bad;
            assert!(build(c).is_err(), "coefficient {i} = {bad} accepted");
        }
        // z_short + z_max + z_rand = 0.995 at max_range leaves z_hit at 0.005.
        let mut c = ok;
        c[3] = 0.845;
        let err = build(c).unwrap_err();
        assert!(
            alloc::format!("{err}").contains("z_hit below 0.01"),
            "{err}"
        );
    }

    /// The posed versions draw exactly what the plain ones draw.
    #[test]
    fn posed_scans_flatten_to_the_plain_readings() {
        let grid = apartment();
        let angles = beam_angles(8);
        let sensor = RangeDependentSensor::lidar();
        let mut a = Rng::seed_from_u64(3);
        let mut b = a.clone();
        let plain = sample_splits(&grid, &sensor, [30, 5, 7], &angles, 8.0, 0.3, &mut a);
        let posed = sample_scan_splits(&grid, &sensor, [30, 5, 7], &angles, 8.0, 0.3, &mut b);
        for (p, s) in plain.iter().zip(&posed) {
            let flat: Vec<(f64, f64)> = s.iter().flat_map(|(_, scan)| scan.clone()).collect();
            assert!(p == &flat);
        }
        assert_eq!(a.next_u64(), b.next_u64());
        // Each pose is the one its readings were cast from.
        for (pose, scan) in &posed[0] {
            assert!(expected_ranges(&grid, pose, &angles, 8.0)
                .iter()
                .zip(scan)
                .all(|(z, p)| *z == p.0));
        }
    }

    /// The data loop is "sample a free pose, ray-cast, read": replaying the same
    /// stream by hand with an exact sensor must give the same z*, pose by pose.
    #[test]
    fn sample_readings_is_pose_then_ray_cast_then_read() {
        let grid = apartment();
        let angles = beam_angles(6);
        let mut rng = Rng::seed_from_u64(7);
        let mut replay = rng.clone();
        let pairs = sample_readings(&grid, &Exact, 50, &angles, 8.0, 0.3, &mut rng);
        assert_eq!(pairs.len(), 300);
        for chunk in pairs.chunks(6) {
            let pose = sample_free_pose(&grid, 0.3, &mut replay);
            let z_star = expected_ranges(&grid, &pose, &angles, 8.0);
            for (pair, zs) in chunk.iter().zip(&z_star) {
                assert_eq!(pair.0, *zs);
                assert_eq!(pair.1, *zs);
                assert!(*zs > 0.0 && *zs <= 8.0);
            }
        }
        assert!(sample_readings(&grid, &Exact, 0, &angles, 8.0, 0.3, &mut rng).is_empty());
        assert!(sample_readings(&grid, &Exact, 5, &[], 8.0, 0.3, &mut rng).is_empty());

        // The BeamModel sensor draws exactly what BeamModel::sample draws.
        let beam = BeamModel::new(
            BeamParams {
                z_hit: 0.82,
                z_short: 0.08,
                z_max: 0.04,
                z_rand: 0.06,
                sigma_hit: 0.11,
                lambda_short: 1.0,
            },
            8.0,
        )
        .unwrap();
        let mut a = Rng::seed_from_u64(11);
        let mut b = a.clone();
        let pairs = sample_readings(&grid, &beam, 20, &angles, 8.0, 0.3, &mut a);
        for chunk in pairs.chunks(6) {
            let pose = sample_free_pose(&grid, 0.3, &mut b);
            for (pair, zs) in chunk
                .iter()
                .zip(expected_ranges(&grid, &pose, &angles, 8.0))
            {
                assert_eq!(pair.0, zs);
                assert_eq!(pair.1, beam.sample(zs, &mut b));
            }
        }
    }
}
