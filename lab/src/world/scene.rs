//! The geometry cache: every expected range of a weighting step, ray-cast once.
//!
//! An importance-weighting step needs `z_star` for every (particle, beam) pair and for the
//! truth. Those depend only on the map and the poses, not on the sensor model, so a
//! [`Scene`] casts them once at construction. Re-scoring the same cloud under another
//! model (a slider move in the Calibration Clinic) then costs density evaluations only,
//! never a ray cast.

use alloc::vec::Vec;

use super::grid::OccGrid;
use super::raycast::{cast_ray, expected_ranges};
use super::se2::Se2;
use inloop_core::error::{check_all_finite, check_range, Error, Result};
use inloop_core::ObservationModel;

/// A truth pose, a cloud of particle poses, a beam layout and all their expected ranges.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    truth: Se2,
    particles: Vec<Se2>,
    angles: Vec<f64>,
    max_range: f64,
    /// Row per particle, `angles.len()` columns.
    z_star: Vec<f64>,
    truth_z_star: Vec<f64>,
}

impl Scene {
    /// Casts every beam of `angles` (robot frame) from the truth and from each particle.
    ///
    /// Errors: a non-finite pose, no particles, no beams or a non-finite angle, or a
    /// `max_range` outside `(0, 1e6]`.
    pub fn cast(
        grid: &OccGrid,
        truth: Se2,
        particles: Vec<Se2>,
        angles: Vec<f64>,
        max_range: f64,
    ) -> Result<Scene> {
        truth.check_finite("truth pose")?;
        if particles.is_empty() {
            return Err(Error::Empty { what: "particles" });
        }
        if particles.iter().any(|p| !p.is_finite()) {
            return Err(Error::NonFinite {
                what: "particle poses",
            });
        }
        check_all_finite("beam angles", &angles)?;
        check_range("max_range", max_range, 1e-9, 1e6)?;
        let mut z_star = Vec::with_capacity(particles.len() * angles.len());
        for p in &particles {
            for &a in &angles {
                z_star.push(cast_ray(grid, p.x, p.y, p.theta + a, max_range));
            }
        }
        let truth_z_star = expected_ranges(grid, &truth, &angles, max_range);
        Ok(Scene {
            truth,
            particles,
            angles,
            max_range,
            z_star,
            truth_z_star,
        })
    }

    /// The true pose the scan is taken from.
    pub fn truth(&self) -> Se2 {
        self.truth
    }

    /// The particle poses, in construction order.
    pub fn particles(&self) -> &[Se2] {
        &self.particles
    }

    /// The beam angles, robot frame.
    pub fn angles(&self) -> &[f64] {
        &self.angles
    }

    /// The range cap every cast used.
    pub fn max_range(&self) -> f64 {
        self.max_range
    }

    /// Number of particles.
    pub fn n_particles(&self) -> usize {
        self.particles.len()
    }

    /// Number of beams per scan.
    pub fn n_beams(&self) -> usize {
        self.angles.len()
    }

    /// Expected ranges of the truth, one per beam.
    pub fn truth_z_star(&self) -> &[f64] {
        &self.truth_z_star
    }

    /// Expected ranges of particle `i`, one per beam; empty if `i` is out of range.
    pub fn particle_z_star(&self, i: usize) -> &[f64] {
        let n = self.angles.len();
        self.z_star.get(i * n..(i + 1) * n).unwrap_or(&[])
    }

    /// All particles' expected ranges, flat, row per particle.
    pub fn z_star(&self) -> &[f64] {
        &self.z_star
    }

    /// One whole-scan log-likelihood per particle under `model`, from the cached `z_star`
    /// (no ray is cast). Beam `k` of `scan` is scored against column `k`; as in
    /// `ObservationModel::scan_log_likelihood`, beams beyond the shorter of the scan and
    /// the layout are ignored. Use [`Scene::try_log_likelihoods`] to have the scan checked.
    pub fn log_likelihoods<M: ObservationModel + ?Sized>(
        &self,
        model: &M,
        scan: &[f64],
    ) -> Vec<f64> {
        model.scan_log_likelihoods(scan, &self.z_star, self.angles.len())
    }

    /// [`Scene::log_likelihoods`] after checking that `scan` has one finite reading per beam.
    pub fn try_log_likelihoods<M: ObservationModel + ?Sized>(
        &self,
        model: &M,
        scan: &[f64],
    ) -> Result<Vec<f64>> {
        check_all_finite("scan", scan)?;
        if scan.len() != self.angles.len() {
            return Err(Error::Shape {
                what: "scan",
                expected: self.angles.len(),
                found: scan.len(),
            });
        }
        Ok(self.log_likelihoods(model, scan))
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::world::apartment::apartment;
    use crate::world::free_space::sample_free_pose;
    use crate::world::likelihood_field::LikelihoodField;
    use crate::world::raycast::beam_angles;
    use inloop_core::Rng;

    #[test]
    fn cached_log_likelihoods_equal_cast_and_score() {
        let g = apartment();
        let mut rng = Rng::seed_from_u64(8);
        let truth = sample_free_pose(&g, 0.3, &mut rng);
        let particles: Vec<Se2> = (0..40)
            .map(|_| {
                Se2::new(
                    truth.x + rng.gaussian(0.0, 0.3),
                    truth.y + rng.gaussian(0.0, 0.3),
                    rng.uniform(-3.0, 3.0),
                )
            })
            .collect();
        let angles = beam_angles(12);
        let scene = Scene::cast(&g, truth, particles.clone(), angles.clone(), 8.0).unwrap();
        let scan: Vec<f64> = scene
            .truth_z_star()
            .iter()
            .map(|&z| (z + rng.gaussian(0.0, 0.1)).clamp(0.0, 8.0))
            .collect();
        let model = LikelihoodField::new(0.8, 0.2, 0.15, 8.0).unwrap();
        let cached = scene.try_log_likelihoods(&model, &scan).unwrap();
        for (i, p) in particles.iter().enumerate() {
            let z_star = expected_ranges(&g, p, &angles, 8.0);
            assert_eq!(scene.particle_z_star(i), &z_star[..]);
            let direct: f64 = scan
                .iter()
                .zip(&z_star)
                .map(|(&z, &zs)| model.beam_log_density(z, zs))
                .sum();
            assert_eq!(cached[i], direct);
        }
        assert_eq!(
            scene.truth_z_star(),
            &expected_ranges(&g, &truth, &angles, 8.0)[..]
        );
        assert!(scene.particle_z_star(40).is_empty());
        assert!(scene.try_log_likelihoods(&model, &scan[..11]).is_err());
    }

    #[test]
    fn rejects_bad_construction() {
        let g = apartment();
        let truth = Se2::new(5.0, 4.45, 0.0);
        let angles = beam_angles(4);
        assert!(Scene::cast(&g, truth, Vec::new(), angles.clone(), 8.0).is_err());
        assert!(Scene::cast(
            &g,
            truth,
            alloc::vec![Se2::new(f64::NAN, 0.0, 0.0)],
            angles.clone(),
            8.0
        )
        .is_err());
        assert!(Scene::cast(&g, truth, alloc::vec![truth], Vec::new(), 8.0).is_err());
        assert!(Scene::cast(&g, truth, alloc::vec![truth], angles, 0.0).is_err());
    }
}
