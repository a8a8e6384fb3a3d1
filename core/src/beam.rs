//! Chapter 10's beam model: the four-component range mixture the chapter's engineer tunes
//! by hand ("The problem: an accurate model that lies") and EM refits ("Learning, 1999 style").
//!
//! A reading `z` given the ray-cast expected range `z_star` is drawn from
//!
//! * **hit** — a Gaussian `N(z; z_star, sigma_hit^2)` truncated to `[0, max_range]`;
//! * **short** — an exponential `lambda_short e^{-lambda_short z}` truncated to `[0, z_star]`
//!   (an unexpected obstacle in front of the wall);
//! * **max** — an atom of probability exactly at `max_range` (a dropout);
//! * **rand** — a uniform floor on `[0, max_range)`,
//!
//! with weights `z_hit + z_short + z_max + z_rand = 1`.
//!
//! ## Measure convention (the atom)
//!
//! Densities are taken with respect to Lebesgue measure on `[0, max_range)` plus a unit
//! point mass at `max_range`. Consequences, used consistently by density, CDF, sampler and EM:
//!
//! * a reading `z >= max_range` is a *max-range reading*: its log density is `log(z_max)` and
//!   nothing else, because the continuous components put probability zero on a single point
//!   (a sensor that reports "no return" as something beyond `max_range` is read the same way);
//! * on `[0, max_range)` the density is the continuous part
//!   `z_hit p_hit + z_short p_short + z_rand p_rand`;
//! * a reading below zero (or NaN) has no mass at all: density 0 (floored), CDF 0;
//! * the CDF jumps by `z_max` at `max_range`: `F(max_range^-) = 1 - z_max`, `F(max_range) = 1`;
//! * the sampler returns exactly `max_range` for the max component, and its continuous
//!   components never return `max_range`.
//!
//! ## Expected ranges outside `[0, max_range]`
//!
//! `z_star` is clamped into `[Z_STAR_MIN_FRACTION * max_range, max_range]` before use: a ray
//! that hits nothing within range (including `+inf` or NaN from a ray caster) expects a
//! reading at `max_range`, where the hit component becomes the lower half of a Gaussian. The
//! tiny positive lower limit keeps the short component a proper (very narrow) density on
//! `[0, z_star]` instead of the undefined `0/0` at `z_star = 0`.

use crate::error::{check_range, Error, Result};
use crate::log_sum::LogDensitySum;
use crate::model::{BeamScore, ObservationModel, ScaleFamily, DENSITY_FLOOR, LOG_DENSITY_FLOOR};
use crate::rng::Rng;
use alloc::vec::Vec;

/// Smallest admissible `sigma_hit`, `lambda_short` and `max_range` (metres or 1/metres):
/// below it the densities stop being representable in `f64`.
pub const BEAM_PARAM_MIN: f64 = 1e-9;
/// Largest admissible `sigma_hit`, `lambda_short` and `max_range`.
pub const BEAM_PARAM_MAX: f64 = 1e9;
/// Expected ranges are clamped to at least this fraction of `max_range` (see the module docs).
pub const Z_STAR_MIN_FRACTION: f64 = 1e-9;

/// 1 / sqrt(2 pi), the standard normal density at zero.
const FRAC_1_SQRT_2PI: f64 = 0.398_942_280_401_432_7;
/// `libm::erf` returns exactly 1.0 from here on (|x| >= 6), so skipping the call is exact.
const ERF_SATURATES: f64 = 6.0;

/// erf, with the exact saturation shortcut (bit-identical to `libm::erf`).
fn erf_sat(x: f64) -> f64 {
    if x >= ERF_SATURATES {
        1.0
    } else if x <= -ERF_SATURATES {
        -1.0
    } else {
        libm::erf(x)
    }
}

/// `(e^{-x}, 1 - e^{-x})` for `x >= 0` from one libm call, both to a few ulps: `expm1` where
/// `1 - e^{-x}` would cancel (x < 0.35), `exp` elsewhere (where `1 - e^{-x} >= 0.29`).
fn exp_neg_pair(x: f64) -> (f64, f64) {
    if x < 0.35 {
        let em = libm::expm1(-x);
        (1.0 + em, -em)
    } else {
        let e = libm::exp(-x);
        (e, 1.0 - e)
    }
}

/// The beam mixture of Chapter 10 (F1's caveat; "The problem").
///
/// Every value of this type is a proper density: the four weights are finite, `>= 0` and
/// sum to one, and `sigma_hit`, `lambda_short` and `max_range` lie in `[BEAM_PARAM_MIN,
/// BEAM_PARAM_MAX]`. [`BeamModel::new`] checks and normalizes; [`BeamModel::from_normalized`]
/// checks weights that already sum to one and keeps their bits (for constants); the
/// `with_*` methods change one parameter and check it. The accessors read the parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamModel {
    /// Weight of the hit (measurement-noise) component.
    pub(crate) z_hit: f64,
    /// Weight of the short (unexpected-obstacle) component.
    pub(crate) z_short: f64,
    /// Weight of the max-range atom (dropouts).
    pub(crate) z_max: f64,
    /// Weight of the uniform floor.
    pub(crate) z_rand: f64,
    /// Standard deviation of the hit Gaussian, metres.
    pub(crate) sigma_hit: f64,
    /// Rate of the short exponential, 1/metres.
    pub(crate) lambda_short: f64,
    /// The sensor's maximum range, metres; the atom sits here.
    pub(crate) max_range: f64,
}

/// How far from one the weights given to [`BeamModel::from_normalized`] may sum: a few
/// roundings of a sum of four numbers, no more.
pub const WEIGHT_SUM_TOLERANCE: f64 = 1e-12;

/// What the model alone fixes for every beam, computed once per model so that a loop over
/// beams (a scan, an evaluation set) repeats none of these divisions.
#[derive(Debug, Clone, Copy)]
struct BeamConstants {
    /// 1 / (sigma sqrt 2).
    inv_sigma_sqrt2: f64,
    /// 1 / max_range.
    inv_max_range: f64,
    /// p_hit's peak when both truncation erfs are exactly 1 (hit_norm2 = 2, an expected range
    /// at least 6 sigma sqrt 2 from both ends): 2 / (sigma sqrt(2 pi) 2), written as
    /// [`BeamModel::geometry`] writes it so the two agree bit for bit.
    saturated_hit_peak: f64,
}

/// What one expected range fixes for all readings of that beam: the clamped `z_star` and
/// the hit truncation normalizer, computed once and shared by density and CDF (stored as
/// reciprocals so the per-reading work has no division). The short normalizer is left to
/// [`BeamModel::short_terms`], which needs it only for a reading at or before `z_star`.
#[derive(Debug, Clone, Copy)]
struct BeamGeometry {
    /// `z_star` clamped into its admissible range.
    z_star: f64,
    /// 1 / (sigma sqrt 2).
    inv_sigma_sqrt2: f64,
    /// erf(z_star / (sigma sqrt 2)): the Gaussian mass on `[0, z_star]`, times 2.
    erf_below: f64,
    /// 1 / (erf(z_star / ..) + erf((max_range - z_star) / ..)): half the inverse hit normalizer.
    inv_hit_norm2: f64,
    /// p_hit at its peak z = z_star: 2 / (sigma sqrt(2 pi) hit_norm2).
    hit_peak: f64,
    /// 1 / max_range.
    inv_max_range: f64,
}

/// The three continuous component densities of one reading, unweighted (F1's mixture).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamComponents {
    /// `p_hit(z | z_star)`.
    pub hit: f64,
    /// `p_short(z | z_star)`.
    pub short: f64,
    /// `p_rand(z)`.
    pub rand: f64,
}

impl BeamModel {
    /// Validates the parameters and normalizes the four weights to sum to one (Chapter 10's
    /// mixture). Weights must be finite and `>= 0` with a positive sum; `sigma_hit`,
    /// `lambda_short` and `max_range` must lie in `[BEAM_PARAM_MIN, BEAM_PARAM_MAX]`.
    pub fn new(
        z_hit: f64,
        z_short: f64,
        z_max: f64,
        z_rand: f64,
        sigma_hit: f64,
        lambda_short: f64,
        max_range: f64,
    ) -> Result<BeamModel> {
        let weights = [
            check_range("z_hit", z_hit, 0.0, f64::MAX)?,
            check_range("z_short", z_short, 0.0, f64::MAX)?,
            check_range("z_max", z_max, 0.0, f64::MAX)?,
            check_range("z_rand", z_rand, 0.0, f64::MAX)?,
        ];
        let total = weights[0] + weights[1] + weights[2] + weights[3];
        if !(total > 0.0 && total.is_finite()) {
            return Err(Error::Invalid {
                what: "beam model weights",
                why: alloc::format!(
                    "z_hit + z_short + z_max + z_rand must be positive and finite (got {total})"
                ),
            });
        }
        let sigma_hit = check_range("sigma_hit", sigma_hit, BEAM_PARAM_MIN, BEAM_PARAM_MAX)?;
        let lambda_short =
            check_range("lambda_short", lambda_short, BEAM_PARAM_MIN, BEAM_PARAM_MAX)?;
        let max_range = check_range("max_range", max_range, BEAM_PARAM_MIN, BEAM_PARAM_MAX)?;
        Ok(BeamModel {
            z_hit: weights[0] / total,
            z_short: weights[1] / total,
            z_max: weights[2] / total,
            z_rand: weights[3] / total,
            sigma_hit,
            lambda_short,
            max_range,
        })
    }

    /// A model whose weights already sum to one (within [`WEIGHT_SUM_TOLERANCE`]), stored
    /// exactly as given, so a constant keeps the bits of its literals; `None` if any
    /// parameter breaks the type's invariant. Usable in `const` items:
    /// `match BeamModel::from_normalized(..) { Some(m) => m, None => panic!() }` fails the
    /// build, not the program.
    #[allow(clippy::too_many_arguments)]
    pub const fn from_normalized(
        z_hit: f64,
        z_short: f64,
        z_max: f64,
        z_rand: f64,
        sigma_hit: f64,
        lambda_short: f64,
        max_range: f64,
    ) -> Option<BeamModel> {
        const fn weight_ok(w: f64) -> bool {
            w >= 0.0 && w <= 1.0
        }
        const fn param_ok(p: f64) -> bool {
            p >= BEAM_PARAM_MIN && p <= BEAM_PARAM_MAX
        }
        let sum = z_hit + z_short + z_max + z_rand;
        let ok = weight_ok(z_hit)
            && weight_ok(z_short)
            && weight_ok(z_max)
            && weight_ok(z_rand)
            && sum - 1.0 <= WEIGHT_SUM_TOLERANCE
            && 1.0 - sum <= WEIGHT_SUM_TOLERANCE
            && param_ok(sigma_hit)
            && param_ok(lambda_short)
            && param_ok(max_range);
        if ok {
            Some(BeamModel {
                z_hit,
                z_short,
                z_max,
                z_rand,
                sigma_hit,
                lambda_short,
                max_range,
            })
        } else {
            None
        }
    }

    /// Weight of the hit (measurement-noise) component.
    pub fn z_hit(&self) -> f64 {
        self.z_hit
    }

    /// Weight of the short (unexpected-obstacle) component.
    pub fn z_short(&self) -> f64 {
        self.z_short
    }

    /// Weight of the max-range atom (dropouts).
    pub fn z_max(&self) -> f64 {
        self.z_max
    }

    /// Weight of the uniform floor.
    pub fn z_rand(&self) -> f64 {
        self.z_rand
    }

    /// Standard deviation of the hit Gaussian, metres.
    pub fn sigma_hit(&self) -> f64 {
        self.sigma_hit
    }

    /// Rate of the short exponential, 1 / metres.
    pub fn lambda_short(&self) -> f64 {
        self.lambda_short
    }

    /// The sensor's maximum range, metres; the atom sits here.
    pub fn max_range(&self) -> f64 {
        self.max_range
    }

    /// The same model with another hit width (checked like [`BeamModel::new`]'s).
    pub fn with_sigma_hit(&self, sigma_hit: f64) -> Result<BeamModel> {
        let sigma_hit = check_range("sigma_hit", sigma_hit, BEAM_PARAM_MIN, BEAM_PARAM_MAX)?;
        Ok(BeamModel { sigma_hit, ..*self })
    }

    /// The same model with another maximum range (checked like [`BeamModel::new`]'s).
    pub fn with_max_range(&self, max_range: f64) -> Result<BeamModel> {
        let max_range = check_range("max_range", max_range, BEAM_PARAM_MIN, BEAM_PARAM_MAX)?;
        Ok(BeamModel { max_range, ..*self })
    }

    /// The expected range actually used: clamped into `[Z_STAR_MIN_FRACTION * max_range,
    /// max_range]`, with NaN read as "no return" (`max_range`). See the module docs.
    pub fn effective_z_star(&self, z_star: f64) -> f64 {
        if z_star.is_nan() {
            self.max_range
        } else {
            z_star.clamp(Z_STAR_MIN_FRACTION * self.max_range, self.max_range)
        }
    }

    /// The model's per-beam constants (see [`BeamConstants`]).
    fn constants(&self) -> BeamConstants {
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
    fn geometry(&self, c: &BeamConstants, z_star: f64) -> BeamGeometry {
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
    fn geometry_of(&self, z_star: f64) -> BeamGeometry {
        self.geometry(&self.constants(), z_star)
    }

    /// The short normalizer `1 - e^{-lambda z_star}` for a clamped `z_star`.
    fn short_norm(&self, z_star: f64) -> f64 {
        exp_neg_pair(self.lambda_short * z_star)
            .1
            .max(f64::MIN_POSITIVE)
    }

    fn hit_density(&self, g: &BeamGeometry, z: f64) -> f64 {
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

    fn hit_cdf(&self, g: &BeamGeometry, z: f64) -> f64 {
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
    fn short_terms(&self, g: &BeamGeometry, z: f64) -> (f64, f64) {
        self.short_terms_from(g.z_star, z, || self.short_exp(z))
    }

    /// `(e^{-lambda z}, 1 - e^{-lambda z})`: the short component's one reading-dependent
    /// exponential, which depends on the reading alone (not on `z_star`).
    fn short_exp(&self, z: f64) -> (f64, f64) {
        exp_neg_pair(self.lambda_short * z)
    }

    /// [`BeamModel::short_terms`] for the clamped expected range `z_star`, with the
    /// reading's exponential supplied by `short_exp` (called only if needed), so a scan
    /// scored against many particles computes it once per beam.
    #[inline(always)]
    fn short_terms_from(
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

    /// The hit density: `N(z; z_star, sigma_hit^2)` renormalized on `[0, max_range]`, zero
    /// outside (Chapter 10's p_hit, F1's mixture).
    pub fn p_hit(&self, z: f64, z_star: f64) -> f64 {
        self.hit_density(&self.geometry_of(z_star), z)
    }

    /// The short density: `lambda e^{-lambda z}` renormalized on `[0, z_star]`, zero outside.
    pub fn p_short(&self, z: f64, z_star: f64) -> f64 {
        self.short_terms(&self.geometry_of(z_star), z).0
    }

    /// The uniform floor: `1 / max_range` on `[0, max_range)`, zero elsewhere.
    pub fn p_rand(&self, z: f64) -> f64 {
        if z >= 0.0 && z < self.max_range {
            1.0 / self.max_range
        } else {
            0.0
        }
    }

    /// The three continuous densities at `z` (all zero off `[0, max_range)`, where a reading
    /// is either impossible or a max-range reading). EM's E-step reads these; weighting them
    /// by `z_hit, z_short, z_rand` and adding in that order gives [`BeamModel::density`] bit
    /// for bit.
    pub fn components(&self, z: f64, z_star: f64) -> BeamComponents {
        if !(z >= 0.0 && z < self.max_range) {
            return BeamComponents {
                hit: 0.0,
                short: 0.0,
                rand: 0.0,
            };
        }
        let g = self.geometry_of(z_star);
        BeamComponents {
            hit: self.hit_density(&g, z),
            short: self.short_terms(&g, z).0,
            rand: g.inv_max_range,
        }
    }

    /// The continuous part's density and CDF at `z` in `[0, max_range)`, each computed only
    /// if asked for. One body for every caller, so density, CDF and score agree bit for bit.
    #[inline(always)]
    fn continuous(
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
    fn continuous_from(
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

    /// Continuous part of the mixture density with respect to Lebesgue measure on
    /// `[0, max_range)`: `z_hit p_hit + z_short p_short + z_rand p_rand`; zero elsewhere.
    pub fn density(&self, z: f64, z_star: f64) -> f64 {
        if !(z >= 0.0 && z < self.max_range) {
            return 0.0;
        }
        self.continuous(&self.geometry_of(z_star), z, true, false).0
    }

    /// The density `beam_log_density` takes the log of: the atom `z_max` for a max-range
    /// reading, the continuous mixture on `[0, max_range)`, nothing (the floor) below 0 or
    /// for NaN; floored at `DENSITY_FLOOR`. One body for the one-beam and whole-scan paths.
    #[inline(always)]
    fn floored_density(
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
    fn continuous_score(&self, c: &BeamConstants, z: f64, z_star: f64) -> BeamScore {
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
    fn hit_negligible_beyond(&self, c: &BeamConstants, short_e: f64) -> f64 {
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
    fn scan_density(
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

    /// Draws one reading: first the component by its weight, then the range from it
    /// (Chapter 10's sampler). The max component returns exactly `max_range`; hit, short
    /// and rand draws always lie in `[0, max_range)`. Exact, not approximate: truncated
    /// draws use rejection or the inverse CDF.
    pub fn sample(&self, z_star: f64, rng: &mut Rng) -> f64 {
        let g = self.geometry_of(z_star);
        let m = self.max_range;
        let u = rng.next_f64();
        // Rounding may leave the weights summing just under 1; the remainder goes to the
        // last component with positive weight, never to one whose weight is zero.
        let last = if self.z_rand > 0.0 {
            3
        } else if self.z_max > 0.0 {
            2
        } else if self.z_short > 0.0 {
            1
        } else {
            0
        };
        let component = if u < self.z_hit {
            0
        } else if u < self.z_hit + self.z_short {
            1
        } else if u < self.z_hit + self.z_short + self.z_max {
            2
        } else {
            last
        };
        match component {
            0 => self.sample_hit(&g, rng),
            // Inverse CDF of the exponential truncated to [0, z_star]; a draw that rounds
            // onto max_range (z_star = max_range, probability zero) is redrawn.
            1 => {
                let short_norm = self.short_norm(g.z_star);
                loop {
                    let v = rng.next_f64();
                    let z =
                        (-libm::log1p(-v * short_norm) / self.lambda_short).clamp(0.0, g.z_star);
                    if z < m {
                        break z;
                    }
                }
            }
            2 => m,
            _ => loop {
                let z = rng.uniform(0.0, m);
                if z < m {
                    break z;
                }
            },
        }
    }

    /// Exact draw from `N(z_star, sigma^2)` truncated to `[0, max_range)`. A Gaussian
    /// proposal accepts with probability >= Phi(1) - 1/2 = 0.34 when sigma <= max_range (the
    /// clamped `z_star` lies in the interval); otherwise a uniform proposal accepted with
    /// probability `exp(-(z - z_star)^2 / 2 sigma^2) >= e^{-1/2}` is used.
    fn sample_hit(&self, g: &BeamGeometry, rng: &mut Rng) -> f64 {
        let (m, sigma) = (self.max_range, self.sigma_hit);
        if sigma <= m {
            loop {
                let z = rng.gaussian(g.z_star, sigma);
                if (0.0..m).contains(&z) {
                    return z;
                }
            }
        } else {
            loop {
                let z = rng.uniform(0.0, m);
                let x = (z - g.z_star) / sigma;
                if z < m && rng.next_f64() < libm::exp(-0.5 * x * x) {
                    return z;
                }
            }
        }
    }

    /// The same model with `sigma_hit` multiplied by `s`: the temperature of F3's
    /// fit_temperature (line 2). `s` should be positive and finite; the product is clamped
    /// into `[BEAM_PARAM_MIN, BEAM_PARAM_MAX]`, and a NaN `s` leaves `sigma_hit` unchanged.
    pub fn with_sigma_scale(&self, s: f64) -> BeamModel {
        let sigma = self.sigma_hit * s;
        let sigma_hit = if sigma.is_nan() {
            self.sigma_hit
        } else {
            sigma.clamp(BEAM_PARAM_MIN, BEAM_PARAM_MAX)
        };
        BeamModel { sigma_hit, ..*self }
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

impl ScaleFamily for BeamModel {
    /// `with_sigma_scale(s)`: the temperature widens or narrows the hit Gaussian only.
    fn scaled(&self, s: f64) -> BeamModel {
        self.with_sigma_scale(s)
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::calib::{calibrate, N_BINS};
    use alloc::vec::Vec;

    /// The clinic's true sensor shape (sigma_hit 0.11 m, z_short 0.08), with a real atom.
    fn true_sensor() -> BeamModel {
        BeamModel::new(0.82, 0.08, 0.04, 0.06, 0.11, 1.0, 8.0).unwrap()
    }

    /// Expected ranges spread over [0.3, max_range], one in ten exactly at max_range and a
    /// few beyond it (a ray that hits nothing).
    fn z_star_values(n: usize, rng: &mut Rng) -> Vec<f64> {
        (0..n)
            .map(|k| match k % 20 {
                0 | 10 => 8.0,
                5 => 9.5,
                _ => rng.uniform(0.3, 8.0),
            })
            .collect()
    }

    /// Composite Simpson on [a, b] with n (even) intervals.
    fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
        let h = (b - a) / n as f64;
        let mut sum = f(a) + f(b);
        for k in 1..n {
            let w = if k % 2 == 1 { 4.0 } else { 2.0 };
            sum += w * f(a + k as f64 * h);
        }
        sum * h / 3.0
    }

    #[test]
    fn pit_of_own_samples_is_uniform() {
        // F(Z) of Z drawn from F is uniform (randomized over the atom): the chi-square of
        // the 15-bin histogram has 14 degrees of freedom, 99.9% point 36.12.
        let model = true_sensor();
        let mut rng = Rng::seed_from_u64(2501);
        let z_star = z_star_values(20_000, &mut rng);
        let eval: Vec<(f64, f64)> = z_star
            .iter()
            .map(|&zs| (zs, model.sample(zs, &mut rng)))
            .collect();
        let report = calibrate(&model, &eval, &mut rng).unwrap();
        assert!(report.pit_chi2 < 36.12, "chi2 = {}", report.pit_chi2);
        // The atom is really exercised: about z_max of the readings are exactly max_range.
        let at_max = eval.iter().filter(|p| p.1 == 8.0).count() as f64;
        let n = eval.len() as f64;
        let sd = (n * 0.04 * 0.96).sqrt();
        assert!(
            (at_max - 0.04 * n).abs() < 4.0 * sd,
            "{at_max} max readings"
        );
        assert!(eval.iter().all(|p| p.1 >= 0.0 && p.1 <= 8.0));
    }

    #[test]
    fn overconfident_model_gives_a_u_shaped_pit() {
        // Readings from the true sensor graded by sigma_hit * 0.4. The hit part of the PIT is
        // Phi(Phi^{-1}(U) / 0.4): the middle fifth of the hit jump catches 2 (Phi(0.1) - 0.5)
        // = 8% of hit readings instead of 20%, its outer fifths 37% each. The hit jump spans
        // F from about z_short + z_rand z*/m (> 0.08) to that plus z_hit, so the pile-ups land
        // in the outer three bins on each side and the hole in the middle.
        let truth = true_sensor();
        let narrow = truth.with_sigma_scale(0.4);
        let mut rng = Rng::seed_from_u64(2502);
        let z_star = z_star_values(20_000, &mut rng);
        let eval: Vec<(f64, f64)> = z_star
            .iter()
            .map(|&zs| (zs, truth.sample(zs, &mut rng)))
            .collect();
        let report = calibrate(&narrow, &eval, &mut rng).unwrap();
        let h = report.pit_histogram;
        let expected = eval.len() as f64 / N_BINS as f64;
        let low = (h[0] + h[1] + h[2]) as f64;
        let high = (h[12] + h[13] + h[14]) as f64;
        let middle = (h[5] + h[6] + h[7] + h[8] + h[9]) as f64;
        assert!(low > 1.3 * 3.0 * expected, "{h:?}");
        assert!(high > 1.3 * 3.0 * expected, "{h:?}");
        assert!(middle < 0.7 * 5.0 * expected, "{h:?}");
        assert!(report.pit_chi2 > 1000.0);
    }

    #[test]
    fn cdf_is_the_integral_of_density_plus_atom() {
        let model = true_sensor();
        let m = model.max_range;
        for &z_star in &[0.3, 1.7, 4.0, 7.95, 8.0, 12.0] {
            let zs = model.effective_z_star(z_star);
            // Each piece is integrated with its one-sided limits at the ends: p_short stops at
            // z_star, and the continuous part is defined on [0, m) only.
            let density = |z: f64| model.density(z.min(m - 1e-12), z_star);
            let right = |z: f64| {
                model.density(
                    if z == zs {
                        zs + 1e-12
                    } else {
                        z.min(m - 1e-12)
                    },
                    z_star,
                )
            };
            for k in 0..40 {
                let z = m * (k as f64 + 0.37) / 40.0;
                // Split at z_star, where p_short ends, so Simpson sees smooth pieces.
                let integral = if z <= zs {
                    simpson(density, 0.0, z, 4000)
                } else {
                    simpson(density, 0.0, zs, 4000) + simpson(right, zs, z, 4000)
                };
                let cdf = model.beam_cdf(z, z_star);
                assert!(
                    (cdf - integral).abs() < 1e-6,
                    "z*={z_star} z={z}: {cdf} vs {integral}"
                );
            }
            // The continuous part holds 1 - z_max; the atom carries the rest.
            let below_max = simpson(density, 0.0, zs, 4000) + simpson(right, zs, m, 4000);
            assert!((below_max - (1.0 - model.z_max)).abs() < 1e-6);
            assert!((model.beam_cdf(m * (1.0 - 1e-13), z_star) - (1.0 - model.z_max)).abs() < 1e-9);
            assert_eq!(model.beam_cdf(m, z_star), 1.0);
            assert_eq!(model.beam_atom(m, z_star), model.z_max);
            assert_eq!(model.beam_atom(m * 0.999, z_star), 0.0);
        }
    }

    #[test]
    fn cdf_is_monotone_from_zero_to_one() {
        let model = true_sensor();
        for &z_star in &[0.3, 2.0, 8.0] {
            assert_eq!(model.beam_cdf(-1.0, z_star), 0.0);
            assert_eq!(model.beam_cdf(0.0, z_star), 0.0);
            let mut previous = 0.0;
            for k in 0..=9000 {
                let z = -0.5 + 9.0 * k as f64 / 9000.0;
                let f = model.beam_cdf(z, z_star);
                assert!(f >= previous, "not monotone at z={z}");
                previous = f;
            }
            assert_eq!(previous, 1.0);
        }
    }

    #[test]
    fn max_reading_scores_the_atom_only() {
        // Measure convention: the log density of a reading at max_range is log(z_max).
        let model = true_sensor();
        let expected = libm::log(model.z_max);
        assert_eq!(model.beam_log_density(8.0, 3.0), expected);
        assert_eq!(model.beam_log_density(8.0, 8.0), expected);
        assert_eq!(model.beam_log_density(11.0, 3.0), expected);
        assert_eq!(model.density(8.0, 8.0), 0.0);
        // No atom: a max reading gets the floor, never -inf.
        let no_atom = BeamModel::new(0.9, 0.0, 0.0, 0.1, 0.1, 1.0, 8.0).unwrap();
        assert_eq!(no_atom.beam_log_density(8.0, 8.0), libm::log(DENSITY_FLOOR));
        assert_eq!(
            no_atom.beam_log_density(-0.1, 3.0),
            libm::log(DENSITY_FLOOR)
        );
        // Hand value at the peak for z_star far from both ends: z_hit/(sigma sqrt(2 pi)) +
        // z_short lambda e^{-lambda z} / (1 - e^{-lambda z*}) + z_rand / m.
        let z = 3.0;
        let by_hand = 0.82 / (0.11 * (2.0 * core::f64::consts::PI).sqrt())
            + 0.08 * libm::exp(-3.0) / (1.0 - libm::exp(-3.0))
            + 0.06 / 8.0;
        assert!((model.density(z, 3.0) - by_hand).abs() < 1e-12 * by_hand);
        assert!((model.beam_log_density(z, 3.0) - libm::log(by_hand)).abs() < 1e-12);
    }

    #[test]
    fn score_matches_the_separate_calls_bit_for_bit() {
        // With and without a short component (z_short = 0 skips its normalizer).
        let hand_tuned = BeamModel::new(0.92, 0.0, 0.03, 0.05, 0.05, 1.0, 8.0).unwrap();
        let mut rng = Rng::seed_from_u64(2503);
        for model in [true_sensor(), hand_tuned] {
            for _ in 0..2000 {
                let z_star = rng.uniform(-1.0, 10.0);
                let z = rng.uniform(-0.5, 9.0);
                let s = model.beam_score(z, z_star);
                assert_eq!(s.cdf, model.beam_cdf(z, z_star));
                assert_eq!(s.atom, model.beam_atom(z, z_star));
                assert_eq!(s.log_density, model.beam_log_density(z, z_star));
                // EM weights the components itself and must see the same density.
                let c = model.components(z, z_star);
                let weighted =
                    model.z_hit * c.hit + model.z_short * c.short + model.z_rand * c.rand;
                assert_eq!(weighted, model.density(z, z_star));
                assert_eq!(c.hit, model.p_hit(z, z_star));
                assert_eq!(c.short, model.p_short(z, z_star));
            }
        }
        // The many-beam path calibrate uses: each score as beam_score gives it, for every
        // kind of reading (max range, beyond, negative, zero, the floor, in range), and
        // nothing written past the shorter slice.
        for model in scan_test_models() {
            let m = model.max_range;
            let eval: Vec<(f64, f64)> = (0..500)
                .map(|j| {
                    let z_star = rng.uniform(-1.0, m + 2.0);
                    let z = match j % 7 {
                        0 => m,
                        1 => m + 0.5,
                        2 => -0.25,
                        3 => 0.0,
                        4 => z_star + 30.0 * model.sigma_hit,
                        _ => rng.uniform(0.0, m),
                    };
                    (z_star, z)
                })
                .collect();
            let blank = BeamScore {
                cdf: -1.0,
                atom: -1.0,
                log_density: -1.0,
            };
            let mut out = alloc::vec![blank; eval.len() + 3];
            model.beam_scores(&eval, &mut out);
            for (&(z_star, z), score) in eval.iter().zip(&out) {
                assert_eq!(*score, model.beam_score(z, z_star), "z={z} z*={z_star}");
            }
            assert!(out[eval.len()..].iter().all(|s| *s == blank));
        }
    }

    #[test]
    fn zero_weight_components_are_never_sampled() {
        let model = BeamModel::new(0.9, 0.0, 0.0, 0.1, 0.05, 1.0, 8.0).unwrap();
        let mut rng = Rng::seed_from_u64(2504);
        for _ in 0..5000 {
            let z = model.sample(4.0, &mut rng);
            assert!(z < 8.0, "a max reading from a model with z_max = 0");
        }
        // Wide hit Gaussian: the uniform-proposal branch, still inside [0, max_range).
        let wide = BeamModel::new(1.0, 0.0, 0.0, 0.0, 50.0, 1.0, 8.0).unwrap();
        let draws: Vec<f64> = (0..4000).map(|_| wide.sample(8.0, &mut rng)).collect();
        assert!(draws.iter().all(|&z| (0.0..8.0).contains(&z)));
        let mean = draws.iter().sum::<f64>() / draws.len() as f64;
        // Density proportional to exp(-(z-8)^2 / 5000) on [0, 8): nearly uniform, tilted
        // slightly towards 8; mean 4 + O(8^2/5000 * 8) and well within 4 +- 0.3.
        assert!((mean - 4.0).abs() < 0.3, "{mean}");
    }

    #[test]
    fn new_rejects_bad_parameters() {
        assert!(matches!(
            BeamModel::new(-0.1, 0.0, 0.0, 1.0, 0.1, 1.0, 8.0),
            Err(Error::OutOfRange { what: "z_hit", .. })
        ));
        assert!(matches!(
            BeamModel::new(0.9, 0.0, 0.0, 0.1, 0.0, 1.0, 8.0),
            Err(Error::OutOfRange {
                what: "sigma_hit",
                ..
            })
        ));
        assert!(matches!(
            BeamModel::new(0.9, f64::NAN, 0.0, 0.1, 0.1, 1.0, 8.0),
            Err(Error::NonFinite { what: "z_short" })
        ));
        assert!(matches!(
            BeamModel::new(0.0, 0.0, 0.0, 0.0, 0.1, 1.0, 8.0),
            Err(Error::Invalid { .. })
        ));
        assert!(matches!(
            BeamModel::new(0.9, 0.0, 0.0, 0.1, 0.1, 0.0, 8.0),
            Err(Error::OutOfRange {
                what: "lambda_short",
                ..
            })
        ));
        assert!(matches!(
            BeamModel::new(0.9, 0.0, 0.0, 0.1, 0.1, 1.0, f64::INFINITY),
            Err(Error::NonFinite { what: "max_range" })
        ));
        let m = BeamModel::new(2.0, 1.0, 0.5, 0.5, 0.1, 1.0, 8.0).unwrap();
        assert_eq!(
            (m.z_hit, m.z_short, m.z_max, m.z_rand),
            (0.5, 0.25, 0.125, 0.125)
        );
    }

    #[test]
    fn extreme_inputs_stay_finite() {
        let model = true_sensor();
        for &z_star in &[f64::NAN, f64::INFINITY, -3.0, 0.0, 1e-300] {
            for &z in &[0.0, 1e-12, 0.5, 7.999_999, 8.0, 1e9] {
                assert!(model.beam_log_density(z, z_star).is_finite());
                let f = model.beam_cdf(z, z_star);
                assert!((0.0..=1.0).contains(&f));
            }
        }
        let sharp = model.with_sigma_scale(0.0);
        assert_eq!(sharp.sigma_hit, BEAM_PARAM_MIN);
        assert!(sharp.beam_log_density(3.0, 3.0).is_finite());
        assert_eq!(model.with_sigma_scale(f64::NAN), model);
        assert_eq!(model.scaled(2.0).sigma_hit, 0.22);
    }

    /// libm facts the shortcuts rely on, read from libm's source (erf: `|x| >= 6` returns
    /// `1 - 2^-1022`, which rounds to 1; exp: `x < -745.1332...` returns 0) and checked on a
    /// log-spaced sweep of arguments up to 1e300 and at the thresholds themselves.
    #[test]
    fn libm_saturates_where_the_shortcuts_say() {
        let mut x = ERF_SATURATES;
        while x < 1e300 {
            assert_eq!(libm::erf(x), 1.0, "erf({x})");
            assert_eq!(libm::erf(-x), -1.0, "erf(-{x})");
            assert_eq!(erf_sat(x), libm::erf(x));
            assert_eq!(erf_sat(-x), libm::erf(-x));
            x *= 1.0 + 1.0 / 64.0;
        }
        assert_eq!(libm::erf(f64::INFINITY), 1.0);
        let mut x = 746.0;
        while x < 1e300 {
            assert_eq!(libm::exp(-x), 0.0, "exp(-{x})");
            x *= 1.0 + 1.0 / 64.0;
        }
        // Just inside the thresholds the functions are not yet saturated, so the shortcuts
        // are not vacuous: erf(5.8) < 1 and exp(-745) > 0.
        assert!(libm::erf(5.8) < 1.0 && libm::exp(-745.0) > 0.0);
    }

    /// Models that reach every branch of the scan path: the clinic's two; one without a
    /// floor (z_rand = 0, so without a short term the hit term always counts); one whose
    /// hit Gaussian is wider than the range (its erfs never saturate); one with a steep
    /// short exponential and a narrow hit.
    fn scan_test_models() -> [BeamModel; 5] {
        [
            true_sensor(),
            BeamModel::new(0.92, 0.0, 0.03, 0.05, 0.05, 1.0, 8.0).unwrap(),
            BeamModel::new(0.85, 0.1, 0.05, 0.0, 0.2, 0.7, 8.0).unwrap(),
            BeamModel::new(0.7, 0.1, 0.1, 0.1, 12.0, 1.0, 8.0).unwrap(),
            BeamModel::new(0.6, 0.3, 0.0, 0.1, 0.02, 6.0, 5.0).unwrap(),
        ]
    }

    #[test]
    fn scan_path_is_the_one_beam_path_bit_for_bit() {
        // Every density of scan_log_likelihoods (shared short exponential, skipped
        // negligible hit terms, beam-major order) must equal floored_density's, so every
        // row equals scan_log_likelihood's bit for bit; and the one-log product must agree
        // with the sum of beam_log_density's logs to rounding.
        let mut rng = Rng::seed_from_u64(2505);
        let mut skipped = 0usize;
        for model in scan_test_models() {
            let m = model.max_range;
            let c = model.constants();
            for trial in 0..24 {
                let n_beams = 1 + trial % 16;
                let scan: Vec<f64> = (0..n_beams)
                    .map(|k| match k % 11 {
                        0 => m,
                        1 => m + 1.0,
                        2 => -0.5,
                        3 => 0.0,
                        _ => rng.uniform(0.0, m),
                    })
                    .collect();
                let rows = 25;
                let z_star: Vec<f64> = (0..rows * n_beams)
                    .map(|j| match rng.below(12) {
                        0 => rng.uniform(0.0, 0.3),
                        1 => rng.uniform(m - 0.3, m),
                        2 => m,
                        3 => m + 3.0,
                        4 => f64::INFINITY,
                        5 => f64::NAN,
                        6 | 7 => scan[j % n_beams].abs() + rng.gaussian(0.0, 0.2),
                        _ => rng.uniform(0.0, m),
                    })
                    .collect();
                // A trailing partial row is ignored.
                let mut with_tail = z_star.clone();
                with_tail.extend(core::iter::repeat_n(1.0, n_beams - 1));
                let batch = model.scan_log_likelihoods(&scan, &with_tail, n_beams);
                assert_eq!(batch.len(), rows);
                for (i, row) in z_star.chunks_exact(n_beams).enumerate() {
                    let one_row = model.scan_log_likelihood(&scan, row);
                    assert_eq!(batch[i].to_bits(), one_row.to_bits(), "row {i}");
                    let sum_of_logs: f64 = scan
                        .iter()
                        .zip(row)
                        .map(|(&z, &zs)| model.beam_log_density(z, zs))
                        .sum();
                    assert!((one_row - sum_of_logs).abs() < 1e-12 * (1.0 + sum_of_logs.abs()));
                    for (&z, &zs) in scan.iter().zip(row) {
                        if !(0.0..m).contains(&z) {
                            continue;
                        }
                        let e = model.short_exp(z);
                        let t = model.hit_negligible_beyond(&c, e.0);
                        let fast = model.scan_density(&c, z, zs, e, t);
                        let plain = model.floored_density(&c, z, zs, || model.short_exp(z));
                        assert_eq!(fast.to_bits(), plain.to_bits(), "z={z} z*={zs}");
                        let zc = model.effective_z_star(zs);
                        let d = (z - zc) * c.inv_sigma_sqrt2;
                        if d * d > t && d * d <= 746.0 {
                            skipped += 1;
                        }
                    }
                }
            }
        }
        // The shortcut really ran (and not only where exp underflows anyway).
        assert!(skipped > 500, "{skipped}");
    }

    #[test]
    fn negligible_hit_bound_is_tight_but_safe() {
        // The bound holds without its one-nat margin (a hit term past T - 0.9 still moves
        // no bit), and it is not vacuous: a few nats inside it, adding the hit term does
        // change the rounded sum in most cases. Forcing the shortcut is done by handing
        // scan_density a lower threshold.
        let mut rng = Rng::seed_from_u64(2506);
        let (mut inside, mut moved) = (0usize, 0usize);
        for model in scan_test_models() {
            let m = model.max_range;
            let c = model.constants();
            let root2_sigma = core::f64::consts::SQRT_2 * model.sigma_hit;
            for _ in 0..400 {
                let z_star = rng.uniform(0.2 * m, 0.7 * m);
                // Readings before z_star (short term present) and after it (absent).
                for side in [-1.0, 1.0] {
                    let probe = if side < 0.0 {
                        0.5 * z_star
                    } else {
                        z_star + 0.5
                    };
                    let e = model.short_exp(probe);
                    let t = model.hit_negligible_beyond(&c, e.0);
                    if !t.is_finite() || t - 8.0 < 0.0 {
                        continue;
                    }
                    let at = |half_x2: f64| z_star + side * libm::sqrt(half_x2) * root2_sigma;
                    // Past T - 0.9: identical.
                    let z = at(t - 0.9 + rng.uniform(0.0, 0.5));
                    if (0.0..m).contains(&z) && (z < z_star) == (side < 0.0) {
                        let e = model.short_exp(z);
                        let t_z = model.hit_negligible_beyond(&c, e.0);
                        let forced = model.scan_density(&c, z, z_star, e, t_z - 0.9);
                        let plain = model.floored_density(&c, z, z_star, || e);
                        assert_eq!(forced.to_bits(), plain.to_bits());
                    }
                    // Between T - 8 and T - 4: the hit term is 20 to 3000 times 2^-54 of
                    // the rest, so dropping it should usually change the last bits.
                    let z = at(t - rng.uniform(4.0, 8.0));
                    if (0.0..m).contains(&z) && (z < z_star) == (side < 0.0) {
                        let e = model.short_exp(z);
                        let forced = model.scan_density(&c, z, z_star, e, -1.0);
                        let plain = model.floored_density(&c, z, z_star, || e);
                        inside += 1;
                        if forced != plain {
                            moved += 1;
                        }
                    }
                }
            }
        }
        assert!(inside > 1000 && moved * 2 > inside, "{moved} of {inside}");
    }

    /// The beam model graded through the trait's default methods only (one log per beam).
    struct ThreeMethods(BeamModel);
    impl ObservationModel for ThreeMethods {
        fn beam_log_density(&self, z: f64, z_star: f64) -> f64 {
            self.0.beam_log_density(z, z_star)
        }
        fn beam_cdf(&self, z: f64, z_star: f64) -> f64 {
            self.0.beam_cdf(z, z_star)
        }
        fn beam_atom(&self, z: f64, z_star: f64) -> f64 {
            self.0.beam_atom(z, z_star)
        }
    }

    #[test]
    fn calibrate_and_scans_equal_the_plain_definitions() {
        let mut rng = Rng::seed_from_u64(2507);
        for model in scan_test_models() {
            let z_star = z_star_values(3000, &mut rng);
            let mut eval: Vec<(f64, f64)> = z_star
                .iter()
                .map(|&zs| (zs, model.sample(zs, &mut rng)))
                .collect();
            // Readings the model cannot produce: below 0 (the floor) and at 0.
            eval.push((3.0, -0.25));
            eval.push((3.0, 0.0));
            let fast = calibrate(&model, &eval, &mut Rng::seed_from_u64(9)).unwrap();
            let plain = calibrate(&ThreeMethods(model), &eval, &mut Rng::seed_from_u64(9)).unwrap();
            assert_eq!(fast.bins, plain.bins);
            assert_eq!(fast.pit_histogram, plain.pit_histogram);
            // Bit for bit, the NLL included: calibrate sums beam_score's logs, and the
            // golden report pins them.
            assert_eq!(fast, plain);
            let scan: Vec<f64> = eval.iter().map(|p| p.1).collect();
            let rows: Vec<f64> = eval.iter().map(|p| p.0).collect();
            let default = ThreeMethods(model).scan_log_likelihood(&scan, &rows);
            let one_log = model.scan_log_likelihood(&scan, &rows);
            assert!((one_log - default).abs() < 1e-12 * default.abs());
        }
    }
}
