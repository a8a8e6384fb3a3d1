//! Chapter 10's likelihood field: a Gaussian on the distance from a beam's endpoint to
//! the nearest obstacle, plus a uniform floor. It has two faces, and they differ.
//!
//! **The filter's face** ([`LikelihoodField::scan_log_likelihood_at`]) is the model as a
//! particle filter uses it: project each beam's endpoint into the map, look up the
//! distance `d` to the nearest occupied cell in the [`DistanceField`], and add
//! `log(z_hit N(d; 0, sigma_hit^2) + z_rand / max_range)`. Max-range readings are skipped,
//! as Chapter 10 does: the likelihood field has no way to explain "no return".
//!
//! **The per-beam face** (the [`ObservationModel`] impl) states a density over the
//! reading `z` of one beam given its expected range `z_star`, so that the field can be
//! graded by PIT (Exercise 6). Along the beam, the endpoint at range `z` lies `|z - z_star|`
//! from the mapped hit point, so this face takes that as the distance: the hit part is
//! `N(z; z_star, sigma_hit^2)` truncated and renormalized to `[0, max_range)`, the floor is
//! uniform on `[0, max_range)`, and there is no atom, because the likelihood field
//! declares no max-range spike. A reading at or beyond `max_range` therefore gets density
//! zero (floored at `DENSITY_FLOOR`) and PIT 1: exactly the bulge Exercise 6 asks about.
//!
//! The faces agree only along the beam. In 2-D the endpoint's nearest obstacle can be
//! much closer than the hit point (a beam grazing a wall, or overshooting past a corner),
//! so the filter's face is the more forgiving: the distance it scores is never more than
//! `|z - z_star|` (up to the cell size), and often much less. Both read `z_hit` and `z_rand` as proportions
//! (divided by their sum), so they share the same mixture.

use alloc::vec::Vec;

use super::edt::DistanceField;
use super::grid::OccGrid;
use super::se2::Se2;
use inloop_core::error::{check_finite, check_range, Error, Result};
use inloop_core::{vmath, ScaleFamily};
use inloop_core::{ObservationModel, DENSITY_FLOOR};
use inloop_core::{BEAM_PARAM_MAX, BEAM_PARAM_MIN};

/// `1 / sqrt(2 pi)`.
const INV_SQRT_2PI: f64 = 0.398_942_280_401_432_7;
/// `1 / sqrt(2)`.
const INV_SQRT_2: f64 = core::f64::consts::FRAC_1_SQRT_2;

/// Chapter 10's likelihood field model. Build it with [`LikelihoodField::new`], which
/// checks the parameters and makes the two weights sum to one; the accessors read them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LikelihoodField {
    /// Weight of the Gaussian "hit" part.
    pub(crate) z_hit: f64,
    /// Weight of the uniform floor.
    pub(crate) z_rand: f64,
    /// Standard deviation of the hit Gaussian, metres.
    pub(crate) sigma_hit: f64,
    /// The sensor's maximum range, metres (the floor is uniform on `[0, max_range)`).
    pub(crate) max_range: f64,
}

/// Unit direction `(cos a, sin a)` of each beam angle, computed once per scan layout.
pub fn beam_directions(angles: &[f64]) -> Vec<(f64, f64)> {
    angles
        .iter()
        .map(|&a| (libm::cos(a), libm::sin(a)))
        .collect()
}

/// Map-frame endpoint of a beam of range `z` along the robot-frame unit direction
/// `(cos_a, sin_a)`, for a robot whose heading has cosine `cos_t` and sine `sin_t`.
/// Shared by the direct and the tabulated filter faces so they agree to the bit.
#[inline]
fn endpoint(pose: &Se2, cos_t: f64, sin_t: f64, dir: (f64, f64), z: f64) -> (f64, f64) {
    let (cos_a, sin_a) = dir;
    (
        pose.x + z * (cos_t * cos_a - sin_t * sin_a),
        pose.y + z * (sin_t * cos_a + cos_t * sin_a),
    )
}

impl LikelihoodField {
    /// Validates and normalizes: `z_hit, z_rand >= 0` with a positive sum (rescaled to sum
    /// to one), `sigma_hit` and `max_range` in `[BEAM_PARAM_MIN, BEAM_PARAM_MAX]`.
    pub fn new(z_hit: f64, z_rand: f64, sigma_hit: f64, max_range: f64) -> Result<LikelihoodField> {
        let z_hit = check_range("z_hit", z_hit, 0.0, f64::MAX)?;
        let z_rand = check_range("z_rand", z_rand, 0.0, f64::MAX)?;
        let total = z_hit + z_rand;
        if !(total > 0.0 && total.is_finite()) {
            return Err(Error::Invalid {
                what: "likelihood field weights",
                why: alloc::format!("z_hit + z_rand must be positive and finite (got {total})"),
            });
        }
        let sigma_hit = check_range("sigma_hit", sigma_hit, BEAM_PARAM_MIN, BEAM_PARAM_MAX)?;
        let max_range = check_range("max_range", max_range, BEAM_PARAM_MIN, BEAM_PARAM_MAX)?;
        Ok(LikelihoodField {
            z_hit: z_hit / total,
            z_rand: z_rand / total,
            sigma_hit,
            max_range,
        })
    }

    /// [`LikelihoodField::new`] for weights that already sum to one (within
    /// `WEIGHT_SUM_TOLERANCE`), kept bit for bit, so a field written to a file and read
    /// back is the same field. Errors on weights that do not sum to one.
    pub fn from_normalized(
        z_hit: f64,
        z_rand: f64,
        sigma_hit: f64,
        max_range: f64,
    ) -> Result<LikelihoodField> {
        let normalized = LikelihoodField::new(z_hit, z_rand, sigma_hit, max_range)?;
        let sum = z_hit + z_rand;
        if (sum - 1.0).abs() > inloop_core::WEIGHT_SUM_TOLERANCE {
            return Err(Error::Invalid {
                what: "likelihood field weights",
                why: alloc::format!("z_hit + z_rand must sum to 1 (got {sum})"),
            });
        }
        Ok(LikelihoodField {
            z_hit,
            z_rand,
            ..normalized
        })
    }

    /// Weight of the Gaussian "hit" part.
    pub fn z_hit(&self) -> f64 {
        self.z_hit
    }

    /// Weight of the uniform floor.
    pub fn z_rand(&self) -> f64 {
        self.z_rand
    }

    /// Standard deviation of the hit Gaussian, metres.
    pub fn sigma_hit(&self) -> f64 {
        self.sigma_hit
    }

    /// The sensor's maximum range, metres.
    pub fn max_range(&self) -> f64 {
        self.max_range
    }

    /// `(z_hit, z_rand)`, which sum to one.
    fn weights(&self) -> (f64, f64) {
        (self.z_hit, self.z_rand)
    }

    /// The filter's per-endpoint log density `log(z_hit N(d; 0, sigma^2) + z_rand / max_range)`
    /// for an endpoint `d` metres from the nearest obstacle, floored at `DENSITY_FLOOR`.
    pub fn endpoint_log_likelihood(&self, d: f64) -> f64 {
        let x = d / self.sigma_hit;
        let gauss = if x.is_finite() {
            vmath::exp(-0.5 * x * x)
        } else {
            0.0
        };
        vmath::log(self.endpoint_density(x, gauss))
    }

    /// The `h = x^2 / 2` (`x = d / sigma`) beyond which the hit term `z_hit e^{-h} / (sigma
    /// sqrt(2 pi))` is at most 2^-54 of the floor `z_rand / max_range`, so that their
    /// rounded sum is the floor exactly (below half an ulp of it), whatever the rounding of
    /// the term: `ln(P / R) + 54 ln 2`, `P = z_hit / (sigma sqrt(2 pi))`, `R` the floor, plus
    /// one nat for the roundings of the exponential, the products and this bound. `+inf`
    /// without a floor.
    fn negligible_beyond(&self) -> f64 {
        let (w_hit, w_rand) = self.weights();
        let floor = w_rand / self.max_range;
        let peak = w_hit * (INV_SQRT_2PI / self.sigma_hit);
        if peak <= 0.0 {
            // No hit term at all: every endpoint scores the floor.
            return 0.0;
        }
        if floor <= 0.0 {
            return f64::INFINITY;
        }
        vmath::log(peak / floor) + 54.0 * core::f64::consts::LN_2 + 1.0
    }

    /// `endpoint_log_likelihood` of every distance in `distances`, into `out` (the same
    /// bits): the exponentials and the logs as vmath slice kernels over `out` itself.
    pub fn endpoint_log_likelihoods(&self, distances: &[f64], out: &mut Vec<f64>) {
        out.clear();
        out.extend(distances.iter().map(|&d| {
            let x = d / self.sigma_hit;
            if x.is_finite() {
                -0.5 * x * x
            } else {
                f64::NEG_INFINITY
            }
        }));
        // exp(-inf) = 0, the value the one-point path uses for a non-finite x.
        vmath::exp_in_place(out);
        for (p, &d) in out.iter_mut().zip(distances) {
            *p = self.endpoint_density(d / self.sigma_hit, *p);
        }
        vmath::log_in_place(out);
    }

    /// The floored endpoint density from `x = d / sigma` and `gauss = exp(-x^2 / 2)` (0 for
    /// a non-finite `x`): one body for the one-point and the whole-table paths.
    #[inline(always)]
    fn endpoint_density(&self, x: f64, gauss: f64) -> f64 {
        let (w_hit, w_rand) = self.weights();
        let gauss = if x.is_finite() {
            INV_SQRT_2PI / self.sigma_hit * gauss
        } else {
            0.0
        };
        let p = w_hit * gauss + w_rand / self.max_range;
        p.max(DENSITY_FLOOR)
    }

    /// The filter's face: whole-scan log-likelihood of the readings `ranges` taken along
    /// robot-frame `angles` from `pose`, summing [`Self::endpoint_log_likelihood`] over the
    /// beams whose reading is below `max_range` (max-range readings are skipped, as
    /// Chapter 10 does). The sensor sits at the robot's centre.
    ///
    /// Errors: `angles` and `ranges` differ in length or are empty, a range is negative or
    /// not finite, the pose is not finite.
    pub fn scan_log_likelihood_at(
        &self,
        field: &DistanceField,
        pose: &Se2,
        angles: &[f64],
        ranges: &[f64],
    ) -> Result<f64> {
        check_scan(pose, angles, ranges)?;
        let dirs = beam_directions(angles);
        let (cos_t, sin_t) = (libm::cos(pose.theta), libm::sin(pose.theta));
        let mut total = 0.0;
        for (&dir, &z) in dirs.iter().zip(ranges) {
            if z >= self.max_range {
                continue;
            }
            let (ex, ey) = endpoint(pose, cos_t, sin_t, dir, z);
            total += self.endpoint_log_likelihood(field.distance_at(ex, ey));
        }
        Ok(total)
    }

    /// Twice the Gaussian mass of `N(z_star, sigma^2)` on `[0, max_range)`, with `z_star`
    /// clamped into `[0, max_range]` (NaN read as "no return", `max_range`).
    fn hit_geometry(&self, z_star: f64) -> (f64, f64) {
        let mu = if z_star.is_nan() {
            self.max_range
        } else {
            z_star.clamp(0.0, self.max_range)
        };
        let k = INV_SQRT_2 / self.sigma_hit;
        let norm2 = vmath::erf((self.max_range - mu) * k) + vmath::erf(mu * k);
        (mu, norm2)
    }

    /// The per-beam face's density of reading `z` given `z_star` (see the module doc).
    pub fn beam_density(&self, z: f64, z_star: f64) -> f64 {
        if !(0.0..self.max_range).contains(&z) {
            return 0.0;
        }
        let (w_hit, w_rand) = self.weights();
        let (mu, norm2) = self.hit_geometry(z_star);
        let hit = if norm2 > 0.0 {
            let x = (z - mu) / self.sigma_hit;
            2.0 * INV_SQRT_2PI / self.sigma_hit * vmath::exp(-0.5 * x * x) / norm2
        } else {
            // sigma so wide that no Gaussian mass is resolvable: the flat limit.
            1.0 / self.max_range
        };
        w_hit * hit + w_rand / self.max_range
    }
}

/// Shared input checks of a scan: equal, non-empty lengths; finite, non-negative ranges;
/// finite angles and pose.
fn check_scan(pose: &Se2, angles: &[f64], ranges: &[f64]) -> Result<()> {
    pose.check_finite("pose")?;
    inloop_core::error::check_all_finite("beam angles", angles)?;
    inloop_core::error::check_all_finite("ranges", ranges)?;
    if angles.len() != ranges.len() {
        return Err(Error::Shape {
            what: "ranges",
            expected: angles.len(),
            found: ranges.len(),
        });
    }
    for &z in ranges {
        check_range("range reading", z, 0.0, f64::MAX)?;
    }
    Ok(())
}

impl ObservationModel for LikelihoodField {
    /// Log of [`LikelihoodField::beam_density`], floored at `DENSITY_FLOOR`.
    fn beam_log_density(&self, z: f64, z_star: f64) -> f64 {
        vmath::log(self.beam_density(z, z_star).max(DENSITY_FLOOR))
    }

    /// Closed form: `z_hit [Phi((z - z*)/sigma) - Phi(-z*/sigma)] / norm + z_rand z / max_range`
    /// on `[0, max_range)`, 0 below, 1 from `max_range` on (no atom, so no jump is declared:
    /// the CDF simply reaches 1 at the end of the support).
    fn beam_cdf(&self, z: f64, z_star: f64) -> f64 {
        if z.is_nan() {
            return f64::NAN;
        }
        if z < 0.0 {
            return 0.0;
        }
        if z >= self.max_range {
            return 1.0;
        }
        let (w_hit, w_rand) = self.weights();
        let (mu, norm2) = self.hit_geometry(z_star);
        let k = INV_SQRT_2 / self.sigma_hit;
        let hit = if norm2 > 0.0 {
            (vmath::erf((z - mu) * k) + vmath::erf(mu * k)) / norm2
        } else {
            z / self.max_range
        };
        (w_hit * hit + w_rand * z / self.max_range).clamp(0.0, 1.0)
    }
}

impl ScaleFamily for LikelihoodField {
    /// The same field with `sigma_hit * s` (the temperature of fit_temperature), clamped
    /// into `[BEAM_PARAM_MIN, BEAM_PARAM_MAX]`; a NaN `s` leaves it unchanged.
    fn scaled(&self, s: f64) -> LikelihoodField {
        let sigma = self.sigma_hit * s;
        let sigma_hit = if sigma.is_nan() {
            self.sigma_hit
        } else {
            sigma.clamp(BEAM_PARAM_MIN, BEAM_PARAM_MAX)
        };
        LikelihoodField { sigma_hit, ..*self }
    }
}

/// The filter's face precomputed on every cell of the map: `log p` of an endpoint in
/// each cell, so scoring a beam is one table lookup (how Chapter 10's likelihood field is
/// meant to be implemented). Agrees bit for bit with
/// [`LikelihoodField::scan_log_likelihood_at`] on the same distance field.
#[derive(Debug, Clone, PartialEq)]
pub struct LikelihoodFieldTable {
    model: LikelihoodField,
    field: DistanceField,
    log_p: Vec<f64>,
    /// `x^2 / 2` (with `x = d / sigma`) beyond which the hit term cannot change the
    /// rounded density, and the log density is `floor_log` (see `negligible_beyond`).
    negligible: f64,
    /// The log density of an endpoint the hit term does not reach: `log(z_rand / max_range)`
    /// floored, computed as the one-point path computes it.
    floor_log: f64,
}

impl LikelihoodFieldTable {
    /// Builds the distance field of `grid` and tabulates `model` on it.
    pub fn new(model: LikelihoodField, grid: &OccGrid) -> Result<LikelihoodFieldTable> {
        LikelihoodFieldTable::from_field(model, DistanceField::new(grid))
    }

    /// Tabulates `model` on an existing distance field. Errors if the model's
    /// parameters are invalid (a hand-built struct that [`LikelihoodField::new`] would reject).
    pub fn from_field(
        model: LikelihoodField,
        field: DistanceField,
    ) -> Result<LikelihoodFieldTable> {
        LikelihoodField::new(model.z_hit, model.z_rand, model.sigma_hit, model.max_range)?;
        let mut log_p = Vec::with_capacity(field.values().len());
        model.endpoint_log_likelihoods(field.values(), &mut log_p);
        Ok(LikelihoodFieldTable {
            model,
            field,
            log_p,
            negligible: model.negligible_beyond(),
            floor_log: model.endpoint_log_likelihood(f64::INFINITY),
        })
    }

    /// The tabulated model.
    pub fn model(&self) -> &LikelihoodField {
        &self.model
    }

    /// The distance field it was tabulated on.
    pub fn field(&self) -> &DistanceField {
        &self.field
    }

    /// Log density of an endpoint at the world point `(x, y)`: a lookup inside the map,
    /// the model on the distance field's outside rule beyond it.
    #[inline]
    pub fn endpoint_log_likelihood_at(&self, x: f64, y: f64) -> f64 {
        let r = self.field.resolution();
        let (gx, gy) = (x / r, y / r);
        // Inside the grid `gx, gy >= 0`, where truncation is the floor.
        if gx >= 0.0
            && gy >= 0.0
            && gx < self.field.width() as f64
            && gy < self.field.height() as f64
        {
            self.log_p[gy as usize * self.field.width() + gx as usize]
        } else {
            let d = self.field.distance_at(x, y);
            let x = d / self.model.sigma_hit;
            // Far from every obstacle the hit term moves no bit: skip its exp and log.
            if !x.is_finite() || 0.5 * x * x > self.negligible {
                self.floor_log
            } else {
                self.model.endpoint_log_likelihood(d)
            }
        }
    }

    /// Hot-path scan score for the filter: beams along precomputed unit directions
    /// ([`beam_directions`]). Returns the log-likelihood and the number of beams used
    /// (readings at or beyond `max_range` are skipped). Inputs are not validated: pairs
    /// beyond the shorter slice are ignored and a NaN reading is skipped; use
    /// [`Self::scan_log_likelihood`] for checked input.
    pub fn score_scan(&self, pose: &Se2, dirs: &[(f64, f64)], ranges: &[f64]) -> (f64, usize) {
        // One argument reduction for both (libm's sincos, the bits of its sin and cos).
        let (sin_t, cos_t) = libm::sincos(pose.theta);
        let mut total = 0.0;
        let mut used = 0;
        for (&dir, &z) in dirs.iter().zip(ranges) {
            if z.is_nan() || z >= self.model.max_range {
                continue;
            }
            let (ex, ey) = endpoint(pose, cos_t, sin_t, dir, z);
            total += self.endpoint_log_likelihood_at(ex, ey);
            used += 1;
        }
        (total, used)
    }

    /// Checked scan score, identical to [`LikelihoodField::scan_log_likelihood_at`].
    pub fn scan_log_likelihood(&self, pose: &Se2, angles: &[f64], ranges: &[f64]) -> Result<f64> {
        check_scan(pose, angles, ranges)?;
        check_finite("pose heading", pose.theta)?;
        Ok(self.score_scan(pose, &beam_directions(angles), ranges).0)
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::world::apartment::apartment;
    use crate::world::free_space::sample_free_pose;
    use crate::world::raycast::{beam_angles, expected_ranges};
    use inloop_core::Rng;

    fn model() -> LikelihoodField {
        LikelihoodField::new(0.9, 0.1, 0.11, 8.0).unwrap()
    }

    /// Composite Simpson's rule of the per-beam density on [a, b].
    fn simpson(m: &LikelihoodField, z_star: f64, a: f64, b: f64, n: usize) -> f64 {
        let h = (b - a) / n as f64;
        let mut sum = m.beam_density(a, z_star) + m.beam_density(b, z_star);
        for i in 1..n {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            sum += w * m.beam_density(a + i as f64 * h, z_star);
        }
        sum * h / 3.0
    }

    #[test]
    fn cdf_matches_numerical_integration_of_the_density() {
        for m in [model(), LikelihoodField::new(0.6, 0.4, 0.5, 8.0).unwrap()] {
            for z_star in [0.05, 1.3, 4.0, 7.9, 8.0] {
                for z in [0.0, 0.02, 1.0, 1.25, 1.36, 3.9, 4.05, 7.5, 7.95, 7.999] {
                    let numeric = simpson(&m, z_star, 0.0, z, 20_000);
                    let closed = m.beam_cdf(z, z_star);
                    assert!(
                        (numeric - closed).abs() < 1e-7,
                        "z* {z_star} z {z}: {numeric} vs {closed}"
                    );
                }
                // A proper density on [0, max_range): the CDF reaches 1 at the end.
                let total = simpson(&m, z_star, 0.0, 8.0 - 1e-12, 40_000);
                assert!((total - 1.0).abs() < 1e-7, "mass {total}");
                assert_eq!(m.beam_cdf(8.0, z_star), 1.0);
                assert_eq!(m.beam_cdf(-0.1, z_star), 0.0);
                assert_eq!(m.beam_atom(8.0, z_star), 0.0);
            }
        }
    }

    #[test]
    fn max_range_readings_have_no_density_and_pit_one() {
        let m = model();
        assert_eq!(m.beam_log_density(8.0, 3.0), vmath::log(DENSITY_FLOOR));
        assert_eq!(m.beam_cdf(8.0, 3.0), 1.0);
        // Far from the hit the density is the uniform floor.
        assert!((m.beam_density(7.0, 1.0) - 0.1 / 8.0).abs() < 1e-15);
    }

    /// Weights that sum to one keep their bits (a file written and read back is the same
    /// field); `new` divides by the sum, which can move the last bit.
    #[test]
    fn from_normalized_keeps_the_bits() {
        let (a, b) = (0.7, 0.30000000000000004);
        let m = LikelihoodField::from_normalized(a, b, 0.2, 8.0).unwrap();
        assert_eq!(
            (m.z_hit().to_bits(), m.z_rand().to_bits()),
            (a.to_bits(), b.to_bits())
        );
        assert!(LikelihoodField::from_normalized(0.5, 0.6, 0.2, 8.0).is_err());
        assert!(LikelihoodField::from_normalized(0.5, 0.5, -1.0, 8.0).is_err());
    }

    #[test]
    fn scaling_widens_sigma_only() {
        let m = model().scaled(2.0);
        assert_eq!(m.sigma_hit, 0.22);
        assert_eq!(
            (m.z_hit, m.z_rand, m.max_range),
            (model().z_hit, model().z_rand, 8.0)
        );
        assert_eq!(model().scaled(f64::NAN), model());
    }

    #[test]
    fn new_rejects_bad_parameters() {
        assert!(LikelihoodField::new(-0.1, 0.1, 0.1, 8.0).is_err());
        assert!(LikelihoodField::new(0.0, 0.0, 0.1, 8.0).is_err());
        assert!(LikelihoodField::new(0.9, 0.1, 0.0, 8.0).is_err());
        assert!(LikelihoodField::new(0.9, 0.1, 0.1, f64::NAN).is_err());
        let m = LikelihoodField::new(9.0, 1.0, 0.1, 8.0).unwrap();
        assert!((m.z_hit - 0.9).abs() < 1e-15 && (m.z_rand - 0.1).abs() < 1e-15);
    }

    #[test]
    fn filter_face_scores_endpoints_by_distance() {
        let g = apartment();
        let field = DistanceField::new(&g);
        let m = model();
        let mut rng = Rng::seed_from_u64(21);
        let angles = beam_angles(16);
        let table = LikelihoodFieldTable::from_field(m, field.clone()).unwrap();
        for _ in 0..50 {
            let pose = sample_free_pose(&g, 0.3, &mut rng);
            let mut z = expected_ranges(&g, &pose, &angles, 8.0);
            // Perturb some readings and drop one to max range.
            z[3] += 0.4;
            z[7] = 8.0;
            let direct = m
                .scan_log_likelihood_at(&field, &pose, &angles, &z)
                .unwrap();
            // By hand: skip max-range beams, look up the endpoint distance.
            let mut by_hand = 0.0;
            for k in 0..16 {
                if z[k] >= 8.0 {
                    continue;
                }
                let (ca, sa) = (libm::cos(angles[k]), libm::sin(angles[k]));
                let (ct, st) = (libm::cos(pose.theta), libm::sin(pose.theta));
                let ex = pose.x + z[k] * (ct * ca - st * sa);
                let ey = pose.y + z[k] * (st * ca + ct * sa);
                let d = field.distance_at(ex, ey);
                let p = 0.9 * vmath::exp(-0.5 * (d / 0.11) * (d / 0.11))
                    / (0.11 * libm::sqrt(2.0 * core::f64::consts::PI))
                    + 0.1 / 8.0;
                by_hand += vmath::log(p);
            }
            assert!((direct - by_hand).abs() < 1e-9 * (1.0 + by_hand.abs()));
            // The table face agrees to the bit.
            assert_eq!(
                table.scan_log_likelihood(&pose, &angles, &z).unwrap(),
                direct
            );
        }
        // Errors on malformed scans.
        let pose = Se2::new(5.0, 4.45, 0.0);
        assert!(m
            .scan_log_likelihood_at(&field, &pose, &angles, &[1.0; 15])
            .is_err());
        assert!(m
            .scan_log_likelihood_at(&field, &pose, &angles, &[-1.0; 16])
            .is_err());
        assert!(m
            .scan_log_likelihood_at(&field, &Se2::new(f64::NAN, 0.0, 0.0), &angles, &[1.0; 16])
            .is_err());
    }

    #[test]
    fn filter_face_is_never_harsher_than_the_per_beam_hit_distance() {
        // In 2-D the endpoint's nearest obstacle is at most |z - z*| away (the mapped hit
        // point itself is an obstacle cell), up to the cell quantization of both maps.
        let g = apartment();
        let field = DistanceField::new(&g);
        let mut rng = Rng::seed_from_u64(4);
        for _ in 0..300 {
            let pose = sample_free_pose(&g, 0.3, &mut rng);
            let a = rng.uniform(-3.1, 3.1);
            let z_star = crate::world::raycast::cast_ray(&g, pose.x, pose.y, pose.theta + a, 8.0);
            if z_star >= 8.0 {
                continue;
            }
            let z = (z_star + rng.gaussian(0.0, 0.3)).clamp(0.0, 7.99);
            let (ex, ey) = (
                pose.x + z * libm::cos(pose.theta + a),
                pose.y + z * libm::sin(pose.theta + a),
            );
            let slack = 2.0 * g.resolution();
            assert!(field.distance_at(ex, ey) <= (z - z_star).abs() + slack);
        }
    }

    #[test]
    fn the_table_outside_the_map_and_sincos_give_the_one_point_bits() {
        // Endpoints outside the grid, from just beyond its edge to far past the distance
        // where the hit term stops counting (and around that distance), for fields of
        // several widths: the table's shortcut gives endpoint_log_likelihood's bits.
        let g = apartment();
        let field = DistanceField::new(&g);
        let (w, h) = (
            g.width() as f64 * g.resolution(),
            g.height() as f64 * g.resolution(),
        );
        let mut rng = Rng::seed_from_u64(5);
        let mut skipped = 0;
        for sigma in [0.02, 0.11, 0.15, 1.5] {
            let model = LikelihoodField::new(0.9, 0.1, sigma, 8.0).unwrap();
            let table = LikelihoodFieldTable::from_field(model, field.clone()).unwrap();
            let edge = sigma * libm::sqrt(2.0 * table.negligible);
            for k in 0..4000 {
                let out = match k % 3 {
                    0 => rng.uniform(0.0, 3.0 * edge),
                    1 => edge * (1.0 + rng.uniform(-1e-6, 1e-6)),
                    _ => rng.uniform(0.0, 0.5),
                };
                let (x, y) = match k % 4 {
                    0 => (-out, rng.uniform(0.0, h)),
                    1 => (w + out, rng.uniform(0.0, h)),
                    2 => (rng.uniform(0.0, w), -out),
                    _ => (w + out, h + out),
                };
                let plain = model.endpoint_log_likelihood(field.distance_at(x, y));
                let fast = table.endpoint_log_likelihood_at(x, y);
                assert_eq!(fast.to_bits(), plain.to_bits(), "sigma {sigma}: ({x}, {y})");
                if fast == table.floor_log {
                    skipped += 1;
                }
            }
        }
        assert!(skipped > 1000, "{skipped}");
        // sincos is libm's sin and cos, bit for bit, tiny and huge angles included.
        for k in 0..100_000 {
            let a = match k % 4 {
                0 => rng.uniform(-4.0, 4.0),
                1 => rng.uniform(-1e-7, 1e-7),
                2 => rng.uniform(-1e6, 1e6),
                _ => rng.gaussian(0.0, 1e-8),
            };
            let (s, c) = libm::sincos(a);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (libm::sin(a).to_bits(), libm::cos(a).to_bits()),
                "{a}"
            );
        }
    }
}
