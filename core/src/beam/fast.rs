//! The beam model's fast paths: what the model alone fixes is computed once per model
//! ([`BeamConstants`]), what one expected range fixes once per beam ([`BeamGeometry`]),
//! and a scan against many particles, or an evaluation set, runs beam by beam with exact
//! shortcuts (a saturated erf, an underflowed exponential, a hit term too small to change
//! the rounded sum). Every path gives the bits of [`textbook`](super::textbook), the
//! chapter's formulas one reading at a time; `tests` checks it.

use alloc::vec::Vec;

use super::{erf_sat, exp_neg_pair, BeamModel, ERF_SATURATES, FRAC_1_SQRT_2PI};
use crate::log_sum::LogDensitySum;
use crate::model::{BeamScore, ObservationModel, DENSITY_FLOOR, LOG_DENSITY_FLOOR};

/// What the model alone fixes for every beam, computed once per model so that a loop over
/// beams (a scan, an evaluation set) repeats none of these divisions.
#[derive(Debug, Clone, Copy)]
pub(super) struct BeamConstants {
    /// 1 / (sigma sqrt 2).
    pub(super) inv_sigma_sqrt2: f64,
    /// 1 / max_range.
    pub(super) inv_max_range: f64,
    /// p_hit's peak when both truncation erfs are exactly 1 (hit_norm2 = 2, an expected range
    /// at least 6 sigma sqrt 2 from both ends): 2 / (sigma sqrt(2 pi) 2), written as
    /// [`BeamModel::geometry`] writes it so the two agree bit for bit.
    pub(super) saturated_hit_peak: f64,
}

/// What one expected range fixes for all readings of that beam: the clamped `z_star` and
/// the hit truncation normalizer, computed once and shared by density and CDF (stored as
/// reciprocals so the per-reading work has no division). The short normalizer is left to
/// [`BeamModel::short_terms`], which needs it only for a reading at or before `z_star`.
#[derive(Debug, Clone, Copy)]
pub(super) struct BeamGeometry {
    /// `z_star` clamped into its admissible range.
    pub(super) z_star: f64,
    /// 1 / (sigma sqrt 2).
    pub(super) inv_sigma_sqrt2: f64,
    /// erf(z_star / (sigma sqrt 2)): the Gaussian mass on `[0, z_star]`, times 2.
    pub(super) erf_below: f64,
    /// 1 / (erf(z_star / ..) + erf((max_range - z_star) / ..)): half the inverse hit normalizer.
    pub(super) inv_hit_norm2: f64,
    /// p_hit at its peak z = z_star: 2 / (sigma sqrt(2 pi) hit_norm2).
    pub(super) hit_peak: f64,
    /// 1 / max_range.
    pub(super) inv_max_range: f64,
}

impl BeamModel {
    /// The model's per-beam constants (see [`BeamConstants`]).
    pub(super) fn constants(&self) -> BeamConstants {
        BeamConstants {
            inv_sigma_sqrt2: core::f64::consts::FRAC_1_SQRT_2 / self.sigma_hit,
            inv_max_range: 1.0 / self.max_range,
            saturated_hit_peak: 2.0 * FRAC_1_SQRT_2PI / (self.sigma_hit * 2.0),
        }
    }

    /// The hit normalizers of one expected range. Far from both ends of `[0, max_range]`
    /// both erfs are exactly 1, and the normalizers are the model's constants (the same
    /// arithmetic on the same values, so the shortcut changes no bit).
    #[inline]
    pub(super) fn geometry(&self, c: &BeamConstants, z_star: f64) -> BeamGeometry {
        let z_star = self.effective_z_star(z_star);
        let erf_below = erf_sat(z_star * c.inv_sigma_sqrt2);
        let erf_above = erf_sat((self.max_range - z_star) * c.inv_sigma_sqrt2);
        let (inv_hit_norm2, hit_peak) = if erf_below == 1.0 && erf_above == 1.0 {
            // hit_norm2 = 1 + 1 = 2 and 1 / 2 = 0.5, both exact.
            (0.5, c.saturated_hit_peak)
        } else {
            // Both terms are >= 0 and not both zero, so the sum has no cancellation.
            let hit_norm2 = (erf_below + erf_above).max(f64::MIN_POSITIVE);
            (
                1.0 / hit_norm2,
                2.0 * FRAC_1_SQRT_2PI / (self.sigma_hit * hit_norm2),
            )
        };
        BeamGeometry {
            z_star,
            inv_sigma_sqrt2: c.inv_sigma_sqrt2,
            erf_below,
            inv_hit_norm2,
            hit_peak,
            inv_max_range: c.inv_max_range,
        }
    }

    /// The geometry of one expected range, the model's constants computed on the spot
    /// (for the one-beam methods).
    pub(super) fn geometry_of(&self, z_star: f64) -> BeamGeometry {
        self.geometry(&self.constants(), z_star)
    }

    /// The short normalizer `1 - e^{-lambda z_star}` for a clamped `z_star`.
    pub(super) fn short_norm(&self, z_star: f64) -> f64 {
        exp_neg_pair(self.lambda_short * z_star)
            .1
            .max(f64::MIN_POSITIVE)
    }

    pub(super) fn hit_density(&self, g: &BeamGeometry, z: f64) -> f64 {
        if !(z >= 0.0 && z <= self.max_range) {
            return 0.0;
        }
        // (z - z*)^2 / (2 sigma^2).
        let d = (z - g.z_star) * g.inv_sigma_sqrt2;
        let half_x2 = d * d;
        // libm::exp underflows to exactly 0 below -745.13; skipping the call is exact.
        if half_x2 > 746.0 {
            return 0.0;
        }
        g.hit_peak * libm::exp(-half_x2)
    }

    pub(super) fn hit_cdf(&self, g: &BeamGeometry, z: f64) -> f64 {
        if z.is_nan() || z <= 0.0 {
            return 0.0;
        }
        if z >= self.max_range {
            return 1.0;
        }
        let d = (z - g.z_star) * g.inv_sigma_sqrt2;
        ((erf_sat(d) + g.erf_below) * g.inv_hit_norm2).clamp(0.0, 1.0)
    }

    /// Density and CDF of the short component at `z`. Past `z_star` they are 0 and 1
    /// whatever the normalizer, so its exponential is paid only at or before `z_star`.
    pub(super) fn short_terms(&self, g: &BeamGeometry, z: f64) -> (f64, f64) {
        self.short_terms_from(g.z_star, z, || self.short_exp(z))
    }

    /// `(e^{-lambda z}, 1 - e^{-lambda z})`: the short component's one reading-dependent
    /// exponential, which depends on the reading alone (not on `z_star`).
    pub(super) fn short_exp(&self, z: f64) -> (f64, f64) {
        exp_neg_pair(self.lambda_short * z)
    }

    /// [`BeamModel::short_terms`] for the clamped expected range `z_star`, with the
    /// reading's exponential supplied by `short_exp` (called only if needed), so a scan
    /// scored against many particles computes it once per beam.
    #[inline(always)]
    pub(super) fn short_terms_from(
        &self,
        z_star: f64,
        z: f64,
        short_exp: impl FnOnce() -> (f64, f64),
    ) -> (f64, f64) {
        if z.is_nan() || z < 0.0 {
            return (0.0, 0.0);
        }
        if z > z_star {
            return (0.0, 1.0);
        }
        let inv_short_norm = 1.0 / self.short_norm(z_star);
        let (e, one_minus_e) = short_exp();
        let density = self.lambda_short * e * inv_short_norm;
        let cdf = if z >= z_star {
            1.0
        } else {
            (one_minus_e * inv_short_norm).clamp(0.0, 1.0)
        };
        (density, cdf)
    }

    /// The continuous part's density and CDF at `z` in `[0, max_range)`, each computed only
    /// if asked for. One body for every caller, so density, CDF and score agree bit for bit.
    #[inline(always)]
    pub(super) fn continuous(
        &self,
        g: &BeamGeometry,
        z: f64,
        want_density: bool,
        want_cdf: bool,
    ) -> (f64, f64) {
        self.continuous_from(g, z, || self.short_exp(z), want_density, want_cdf)
    }

    /// [`BeamModel::continuous`] with the short exponential of the reading supplied.
    #[inline(always)]
    pub(super) fn continuous_from(
        &self,
        g: &BeamGeometry,
        z: f64,
        short_exp: impl FnOnce() -> (f64, f64),
        want_density: bool,
        want_cdf: bool,
    ) -> (f64, f64) {
        let (short_density, short_cdf) = if self.z_short > 0.0 {
            self.short_terms_from(g.z_star, z, short_exp)
        } else {
            (0.0, 0.0)
        };
        let density = if want_density {
            self.z_hit * self.hit_density(g, z)
                + self.z_short * short_density
                + self.z_rand * g.inv_max_range
        } else {
            0.0
        };
        let cdf = if want_cdf {
            (self.z_hit * self.hit_cdf(g, z)
                + self.z_short * short_cdf
                + self.z_rand * (z * g.inv_max_range))
                .clamp(0.0, 1.0)
        } else {
            0.0
        };
        (density, cdf)
    }

    /// The density `beam_log_density` takes the log of: the atom `z_max` for a max-range
    /// reading, the continuous mixture on `[0, max_range)`, nothing (the floor) below 0 or
    /// for NaN; floored at `DENSITY_FLOOR`. One body for the one-beam and whole-scan paths.
    #[inline(always)]
    pub(super) fn floored_density(
        &self,
        c: &BeamConstants,
        z: f64,
        z_star: f64,
        short_exp: impl FnOnce() -> (f64, f64),
    ) -> f64 {
        if z >= self.max_range {
            return self.z_max.max(DENSITY_FLOOR);
        }
        if z.is_nan() || z < 0.0 {
            return DENSITY_FLOOR;
        }
        self.continuous_from(&self.geometry(c, z_star), z, short_exp, true, false)
            .0
            .max(DENSITY_FLOOR)
    }

    /// `beam_score` for a reading in `[0, max_range)`, on the model's constants: one body
    /// for the one-beam and the many-beam paths.
    #[inline(always)]
    pub(super) fn continuous_score(&self, c: &BeamConstants, z: f64, z_star: f64) -> BeamScore {
        let (density, cdf) = self.continuous(&self.geometry(c, z_star), z, true, true);
        // z = 0 exactly: the CDF is 0 there (no atom at zero), as beam_cdf says.
        let cdf = if z > 0.0 { cdf } else { 0.0 };
        BeamScore {
            cdf,
            atom: 0.0,
            log_density: libm::log(density.max(DENSITY_FLOOR)),
        }
    }

    /// The `half_x2 = (z - z_star)^2 / (2 sigma^2)` beyond which the hit term of a reading
    /// whose short exponential is `short_e` cannot change the rounded mixture sum, for an
    /// expected range at least `6 sigma sqrt 2` below `max_range` (`+inf` if there is no
    /// such point). Used by [`BeamModel::scan_density`].
    ///
    /// Why it is exact: the sum is `(H + S) + R` with `H = z_hit p_hit`, `S = z_short
    /// p_short`, `R = z_rand / max_range`. If `S > 0`, `H <= 2^-54 S` gives `H + S = S`
    /// after rounding (2^-54 S is below half an ulp of S); if `S = 0`, `H <= 2^-54 R` gives
    /// `H + R = R`. Either way the sum equals the sum with `H = 0`. Bounds: erf_above = 1
    /// makes the hit normalizer at least 1, so `H <= P e^{-half_x2}` with
    /// `P = z_hit 2 / (sigma sqrt(2 pi))`; a positive `S` is at least `z_short lambda
    /// short_e` (the short normalizer is at most 1). So `half_x2 > ln(P / min(R, S_low)) +
    /// 54 ln 2` suffices; one extra nat covers every rounding in `H`, in the bounds and in
    /// the log itself (they are all of relative size 1e-15).
    pub(super) fn hit_negligible_beyond(&self, c: &BeamConstants, short_e: f64) -> f64 {
        let peak_bound = self.z_hit * (2.0 * FRAC_1_SQRT_2PI / self.sigma_hit);
        let rand_term = self.z_rand * c.inv_max_range;
        let smallest_other = if self.z_short > 0.0 {
            rand_term.min(self.z_short * self.lambda_short * short_e)
        } else {
            rand_term
        };
        if smallest_other.is_nan() || smallest_other <= 0.0 {
            // With nothing else in the sum, the hit term always counts.
            return f64::INFINITY;
        }
        libm::log(peak_bound / smallest_other) + 54.0 * core::f64::consts::LN_2 + 1.0
    }

    /// [`BeamModel::floored_density`] for a reading `z` in `[0, max_range)`, as the scan
    /// path computes it: where the hit term provably cannot change the rounded sum
    /// (`half_x2 > hit_negligible`, from [`BeamModel::hit_negligible_beyond`]), its
    /// exponential and its normalizer (up to two erfs) are skipped and the same sum is
    /// taken with the term at 0. Bit-identical to `floored_density`.
    #[inline(always)]
    pub(super) fn scan_density(
        &self,
        c: &BeamConstants,
        z: f64,
        z_star: f64,
        short_exp: (f64, f64),
        hit_negligible: f64,
    ) -> f64 {
        let z_star = self.effective_z_star(z_star);
        // hit_density's d and half_x2, computed the same way.
        let d = (z - z_star) * c.inv_sigma_sqrt2;
        let erf_above_is_one = (self.max_range - z_star) * c.inv_sigma_sqrt2 >= ERF_SATURATES;
        if d * d > hit_negligible && erf_above_is_one {
            let short_density = if self.z_short > 0.0 {
                self.short_terms_from(z_star, z, || short_exp).0
            } else {
                0.0
            };
            let hit = 0.0;
            // continuous()'s sum, term for term.
            (self.z_hit * hit + self.z_short * short_density + self.z_rand * c.inv_max_range)
                .max(DENSITY_FLOOR)
        } else {
            self.continuous_from(&self.geometry(c, z_star), z, || short_exp, true, false)
                .0
                .max(DENSITY_FLOOR)
        }
    }
}

impl ObservationModel for BeamModel {
    /// `log(z_max)` for a max-range reading, the log of the continuous mixture on
    /// `[0, max_range)`, both floored at `DENSITY_FLOOR` (see the module's measure convention).
    fn beam_log_density(&self, z: f64, z_star: f64) -> f64 {
        if z >= self.max_range {
            return libm::log(self.z_max.max(DENSITY_FLOOR));
        }
        if z.is_nan() || z < 0.0 {
            return LOG_DENSITY_FLOOR;
        }
        let density = self.continuous(&self.geometry_of(z_star), z, true, false).0;
        libm::log(density.max(DENSITY_FLOOR))
    }

    /// The sum of [`ObservationModel::beam_log_density`] over the beams, taken as one log
    /// of the product of the floored densities ([`LogDensitySum`]): equal to the sum of
    /// logs up to rounding, at one `libm::log` per scan instead of one per beam.
    fn scan_log_likelihood(&self, z: &[f64], z_star: &[f64]) -> f64 {
        let c = self.constants();
        let mut log_sum = LogDensitySum::new();
        for (&z_k, &z_star_k) in z.iter().zip(z_star) {
            log_sum.add_density(self.floored_density(&c, z_k, z_star_k, || self.short_exp(z_k)));
        }
        log_sum.value()
    }

    /// One scan against many particles: the model's constants and each reading's short
    /// exponential are computed once for all rows, and the work runs beam by beam across
    /// the particles (whose expected ranges for one beam are alike, so the branches on
    /// them are predictable), each particle's product kept in its own [`LogDensitySum`]
    /// in beam order: the same arithmetic in the same order as
    /// [`BeamModel::scan_log_likelihood`] on each row, so the same bits.
    fn scan_log_likelihoods(&self, scan: &[f64], z_star: &[f64], n_beams: usize) -> Vec<f64> {
        if n_beams == 0 {
            return Vec::new();
        }
        let c = self.constants();
        let beams = scan.len().min(n_beams);
        let mut sums = alloc::vec![LogDensitySum::new(); z_star.len() / n_beams];
        for (k, &z_k) in scan[..beams].iter().enumerate() {
            // Column k of the row-major table: particle i's expected range of beam k.
            let column = z_star.iter().skip(k).step_by(n_beams);
            if z_k >= self.max_range || z_k.is_nan() || z_k < 0.0 {
                // The particle's z_star plays no part (floored_density's first branches).
                let density = self.floored_density(&c, z_k, 0.0, || (0.0, 0.0));
                for sum in sums.iter_mut() {
                    sum.add_density(density);
                }
                continue;
            }
            // Asked for only by a model with a short component, for a reading at or
            // before z_star.
            let short_exp = if self.z_short > 0.0 {
                self.short_exp(z_k)
            } else {
                (0.0, 0.0)
            };
            let hit_negligible = self.hit_negligible_beyond(&c, short_exp.0);
            for (sum, &z_star_k) in sums.iter_mut().zip(column) {
                sum.add_density(self.scan_density(&c, z_k, z_star_k, short_exp, hit_negligible));
            }
        }
        sums.iter().map(LogDensitySum::value).collect()
    }

    /// Closed form: `z_hit H + z_short S + z_rand z / max_range` below `max_range`, 1 from
    /// `max_range` on (the atom's jump included).
    fn beam_cdf(&self, z: f64, z_star: f64) -> f64 {
        if z >= self.max_range {
            return 1.0;
        }
        if z.is_nan() || z <= 0.0 {
            return 0.0;
        }
        self.continuous(&self.geometry_of(z_star), z, false, true).1
    }

    /// `z_max` for a max-range reading (`z >= max_range`), zero elsewhere.
    fn beam_atom(&self, z: f64, _z_star: f64) -> f64 {
        if z >= self.max_range {
            self.z_max
        } else {
            0.0
        }
    }

    /// All three from one set of normalizers and exponentials; bit-identical to the
    /// separate calls.
    fn beam_score(&self, z: f64, z_star: f64) -> BeamScore {
        if z >= self.max_range {
            return BeamScore {
                cdf: 1.0,
                atom: self.z_max,
                log_density: libm::log(self.z_max.max(DENSITY_FLOOR)),
            };
        }
        if z.is_nan() || z < 0.0 {
            return BeamScore {
                cdf: 0.0,
                atom: 0.0,
                log_density: LOG_DENSITY_FLOOR,
            };
        }
        self.continuous_score(&self.constants(), z, z_star)
    }

    /// [`BeamModel::beam_score`] of every pair, the model's constants and the atom's log
    /// computed once for the whole slice (calibrate's loop); the same bits. Two passes:
    /// first every floored density (kept in `log_density` for now) and CDF, then every
    /// log, so that neither pass waits on the other's long chain of dependent operations.
    fn beam_scores(&self, eval: &[(f64, f64)], out: &mut [BeamScore]) {
        let c = self.constants();
        let log_atom = libm::log(self.z_max.max(DENSITY_FLOOR));
        for (&(z_star, z), score) in eval.iter().zip(out.iter_mut()) {
            *score = if z >= self.max_range {
                // Marked by its atom; its log is the model's constant.
                BeamScore {
                    cdf: 1.0,
                    atom: self.z_max,
                    log_density: f64::NAN,
                }
            } else if z.is_nan() || z < 0.0 {
                BeamScore {
                    cdf: 0.0,
                    atom: 0.0,
                    log_density: DENSITY_FLOOR,
                }
            } else {
                let (density, cdf) = self.continuous(&self.geometry(&c, z_star), z, true, true);
                BeamScore {
                    // z = 0 exactly: the CDF is 0 there (no atom at zero).
                    cdf: if z > 0.0 { cdf } else { 0.0 },
                    atom: 0.0,
                    log_density: density.max(DENSITY_FLOOR),
                }
            };
        }
        let n = eval.len().min(out.len());
        for score in out[..n].iter_mut() {
            score.log_density = if score.log_density.is_nan() {
                log_atom
            } else if score.log_density == DENSITY_FLOOR {
                LOG_DENSITY_FLOOR
            } else {
                libm::log(score.log_density)
            };
        }
    }
}
