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
//!
//! ## Two versions of one density
//!
//! [`textbook`] computes every density and CDF from its definition, one reading at a
//! time. The `ObservationModel` implementation (in the private `fast` module) is what the
//! filter and the instrument run: per-model constants, per-beam normalizers, exact
//! shortcuts and a beam-by-beam scan. The tests hold the second to the first bit for bit.

use crate::error::{check_range, Error, Result};
use crate::model::ScaleFamily;
use crate::rng::Rng;
use fast::BeamGeometry;

/// Smallest admissible `sigma_hit`, `lambda_short` and `max_range` (metres or 1/metres):
/// below it the densities stop being representable in `f64`.
pub const BEAM_PARAM_MIN: f64 = 1e-9;
/// Largest admissible `sigma_hit`, `lambda_short` and `max_range`.
pub const BEAM_PARAM_MAX: f64 = 1e9;
/// Expected ranges are clamped to at least this fraction of `max_range` (see the module docs).
pub const Z_STAR_MIN_FRACTION: f64 = 1e-9;

/// 1 / sqrt(2 pi), the standard normal density at zero.
const FRAC_1_SQRT_2PI: f64 = 0.398_942_280_401_432_7;
/// 2 / sqrt(pi), the derivative of erf at zero.
const FRAC_2_SQRT_PI: f64 = core::f64::consts::FRAC_2_SQRT_PI;
/// `vmath::erf` returns exactly 1.0 from here on (|x| >= 6), so skipping the call is exact.
const ERF_SATURATES: f64 = 6.0;
/// `libm::erfc` returns exactly 0.0 from here on (x >= 28), so skipping the call is exact.
const ERFC_UNDERFLOWS: f64 = 28.0;
/// Below this `d = (z - z*) / (sigma sqrt 2)` the hit CDF's numerator `erf(d) + erf(b)`
/// is taken in complementary form, `erfc(-d) - erfc(b)`: there `erf(d)` is within
/// `erfc(1) = 0.16` of -1 and the plain sum would cancel (see [`hit_cdf_numerator`]).
const HIT_CDF_TAIL: f64 = -1.0;
/// Terms of the series [`hit_cdf_numerator`] uses near `z = 0` (enough for 2^-60 where
/// it is used: there every term is at most `1.5^n / n!` times the first).
const HIT_SERIES_TERMS: usize = 26;

/// erf, with the exact saturation shortcut (bit-identical to `vmath::erf`).
fn erf_sat(x: f64) -> f64 {
    if x >= ERF_SATURATES {
        1.0
    } else if x <= -ERF_SATURATES {
        -1.0
    } else {
        crate::vmath::erf(x)
    }
}

/// erfc for `x >= 0`, with the exact underflow shortcut (bit-identical to `libm::erfc`;
/// vmath has no erfc, so this one function is libm's).
fn erfc_sat(x: f64) -> f64 {
    if x >= ERFC_UNDERFLOWS {
        0.0
    } else {
        libm::erfc(x)
    }
}

/// `(e^{-x}, 1 - e^{-x})` for `x >= 0`, both to a few ulps: `e^{-x}` from `exp`, and
/// `1 - e^{-x}` from `expm1` where the subtraction would cancel (x < 0.35), from the
/// subtraction elsewhere (where `1 - e^{-x} >= 0.29`).
fn exp_neg_pair(x: f64) -> (f64, f64) {
    let e = crate::vmath::exp(-x);
    (e, one_minus_exp_neg(x, e))
}

/// `1 - e^{-x}` given `e = exp(-x)`: `-expm1(-x)` below 0.35, `1 - e` from there on.
#[inline(always)]
fn one_minus_exp_neg(x: f64, e: f64) -> f64 {
    if x < 0.35 {
        -crate::vmath::expm1(-x)
    } else {
        1.0 - e
    }
}

/// `erf(d) + erf(b)`: twice the Gaussian mass between the reading and zero, the hit CDF's
/// numerator, for `d = (z - z*) k`, `b = z* k`, `w = z k` (`k = 1 / (sigma sqrt 2)`,
/// `0 < z`, so `d > -b`), given `erf_b = erf(b)` and `erf(d)` from `erf_d(d)` (called
/// only by the plain form).
///
/// Three forms, each where it keeps the numerator's relative accuracy (Chapter 10's hit
/// CDF, evaluated):
/// - near `z = 0` below `z*` (`d < 0` and `2 w b <= 1`): the integral
///   `(2/sqrt pi) e^{-a^2} int_0^w e^{-2 a s - s^2} ds` with `a = -d`, its integrand's
///   Taylor series in Hermite polynomials summed term by term (the difference of two
///   erfs would cancel there however it is written);
/// - far below `z*` (`d < HIT_CDF_TAIL`): `erfc(a) - erfc(b)`, both small and accurate;
/// - elsewhere the plain sum, which has no cancellation left worth the name.
#[inline]
fn hit_cdf_numerator(d: f64, b: f64, w: f64, erf_d: impl FnOnce(f64) -> f64, erf_b: f64) -> f64 {
    if d < 0.0 && 2.0 * w * b <= 1.0 {
        let a = -d;
        // p_n = (-1)^n H_n(a) w^n / n!, p_{n+1} = -(2 a w p_n + 2 w^2 p_{n-1}) / (n + 1);
        // the integral is w sum_n p_n / (n + 1).
        let (mut p_prev, mut p) = (0.0, 1.0);
        let mut sum = 1.0;
        for n in 0..HIT_SERIES_TERMS {
            let next = -(2.0 * a * w * p + 2.0 * w * w * p_prev) / (n + 1) as f64;
            p_prev = p;
            p = next;
            sum += p / (n + 2) as f64;
        }
        FRAC_2_SQRT_PI * crate::vmath::exp(-(a * a)) * (w * sum)
    } else if d < HIT_CDF_TAIL {
        erfc_sat(-d) - erfc_sat(b)
    } else {
        erf_d(d) + erf_b
    }
}

/// The beam mixture of Chapter 10 (F1's caveat; "The problem").
///
/// Every value of this type is a proper density: the four weights are finite, `>= 0` and
/// sum to one, and `sigma_hit`, `lambda_short` and `max_range` lie in `[BEAM_PARAM_MIN,
/// BEAM_PARAM_MAX]`. [`BeamModel::new`] checks and normalizes; [`BeamModel::from_normalized`]
/// checks weights that already sum to one and keeps their bits (for constants); the
/// `with_*` methods change one parameter and check it. The accessors read the parameters.
#[derive(Clone, Copy, PartialEq)]
pub struct BeamModel {
    /// The six parameters, checked: weights normalized, widths in range.
    pub(crate) params: BeamParams,
    /// The sensor's maximum range, metres; the atom sits here.
    pub(crate) max_range: f64,
}

/// The seven numbers flat, as before they were grouped: the trainer prints this form into
/// the baked nets' headers (`lab/src/baked/clinic_sensor.rs`), so it must not change.
impl core::fmt::Debug for BeamModel {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let p = &self.params;
        f.debug_struct("BeamModel")
            .field("z_hit", &p.z_hit)
            .field("z_short", &p.z_short)
            .field("z_max", &p.z_max)
            .field("z_rand", &p.z_rand)
            .field("sigma_hit", &p.sigma_hit)
            .field("lambda_short", &p.lambda_short)
            .field("max_range", &self.max_range)
            .finish()
    }
}

/// How far from one the weights given to [`BeamModel::from_normalized`] may sum: a few
/// roundings of a sum of four numbers, no more.
pub const WEIGHT_SUM_TOLERANCE: f64 = 1e-12;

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
    /// mixture): the one check every beam model passes. Weights must be finite and `>= 0`
    /// with a positive sum; `sigma_hit`, `lambda_short` and `max_range` must lie in
    /// `[BEAM_PARAM_MIN, BEAM_PARAM_MAX]`; the error names the field at fault.
    pub fn new(params: BeamParams, max_range: f64) -> Result<BeamModel> {
        let weights = [
            check_range("z_hit", params.z_hit, 0.0, f64::MAX)?,
            check_range("z_short", params.z_short, 0.0, f64::MAX)?,
            check_range("z_max", params.z_max, 0.0, f64::MAX)?,
            check_range("z_rand", params.z_rand, 0.0, f64::MAX)?,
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
        let sigma_hit = check_range(
            "sigma_hit",
            params.sigma_hit,
            BEAM_PARAM_MIN,
            BEAM_PARAM_MAX,
        )?;
        let lambda_short = check_range(
            "lambda_short",
            params.lambda_short,
            BEAM_PARAM_MIN,
            BEAM_PARAM_MAX,
        )?;
        let max_range = check_range("max_range", max_range, BEAM_PARAM_MIN, BEAM_PARAM_MAX)?;
        Ok(BeamModel {
            params: BeamParams {
                z_hit: weights[0] / total,
                z_short: weights[1] / total,
                z_max: weights[2] / total,
                z_rand: weights[3] / total,
                sigma_hit,
                lambda_short,
            },
            max_range,
        })
    }

    /// A model whose weights already sum to one (within [`WEIGHT_SUM_TOLERANCE`]), stored
    /// exactly as given, so a constant keeps the bits of its literals; `None` if any
    /// parameter breaks the type's invariant. Usable in `const` items:
    /// `match BeamModel::from_normalized(..) { Some(m) => m, None => panic!() }` fails the
    /// build, not the program.
    pub const fn from_normalized(params: BeamParams, max_range: f64) -> Option<BeamModel> {
        const fn weight_ok(w: f64) -> bool {
            w >= 0.0 && w <= 1.0
        }
        const fn param_ok(p: f64) -> bool {
            p >= BEAM_PARAM_MIN && p <= BEAM_PARAM_MAX
        }
        let BeamParams {
            z_hit,
            z_short,
            z_max,
            z_rand,
            sigma_hit,
            lambda_short,
        } = params;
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
            Some(BeamModel { params, max_range })
        } else {
            None
        }
    }

    /// The six parameters, as a value to change and check again through [`BeamModel::new`]
    /// (`BeamParams { z_short: 0.1, ..m.params() }`).
    pub const fn params(&self) -> BeamParams {
        self.params
    }

    /// Weight of the hit (measurement-noise) component.
    pub fn z_hit(&self) -> f64 {
        self.params.z_hit
    }

    /// Weight of the short (unexpected-obstacle) component.
    pub fn z_short(&self) -> f64 {
        self.params.z_short
    }

    /// Weight of the max-range atom (dropouts).
    pub fn z_max(&self) -> f64 {
        self.params.z_max
    }

    /// Weight of the uniform floor.
    pub fn z_rand(&self) -> f64 {
        self.params.z_rand
    }

    /// Standard deviation of the hit Gaussian, metres.
    pub fn sigma_hit(&self) -> f64 {
        self.params.sigma_hit
    }

    /// Rate of the short exponential, 1 / metres.
    pub fn lambda_short(&self) -> f64 {
        self.params.lambda_short
    }

    /// The sensor's maximum range, metres; the atom sits here.
    pub fn max_range(&self) -> f64 {
        self.max_range
    }

    /// The same model with another hit width (checked like [`BeamModel::new`]'s).
    pub fn with_sigma_hit(&self, sigma_hit: f64) -> Result<BeamModel> {
        let sigma_hit = check_range("sigma_hit", sigma_hit, BEAM_PARAM_MIN, BEAM_PARAM_MAX)?;
        Ok(BeamModel {
            params: BeamParams {
                sigma_hit,
                ..self.params
            },
            ..*self
        })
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

    /// Continuous part of the mixture density with respect to Lebesgue measure on
    /// `[0, max_range)`: `z_hit p_hit + z_short p_short + z_rand p_rand`; zero elsewhere.
    pub fn density(&self, z: f64, z_star: f64) -> f64 {
        if !(z >= 0.0 && z < self.max_range) {
            return 0.0;
        }
        self.continuous(&self.geometry_of(z_star), z, true, false).0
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
        let last = if self.params.z_rand > 0.0 {
            3
        } else if self.params.z_max > 0.0 {
            2
        } else if self.params.z_short > 0.0 {
            1
        } else {
            0
        };
        let component = if u < self.params.z_hit {
            0
        } else if u < self.params.z_hit + self.params.z_short {
            1
        } else if u < self.params.z_hit + self.params.z_short + self.params.z_max {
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
                    let z = (-crate::vmath::log1p(-v * short_norm) / self.params.lambda_short)
                        .clamp(0.0, g.z_star);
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
        let (m, sigma) = (self.max_range, self.params.sigma_hit);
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
                if z < m && rng.next_f64() < crate::vmath::exp(-0.5 * x * x) {
                    return z;
                }
            }
        }
    }

    /// The same model with `sigma_hit` multiplied by `s`: the temperature of F3's
    /// fit_temperature (line 2). `s` should be positive and finite; the product is clamped
    /// into `[BEAM_PARAM_MIN, BEAM_PARAM_MAX]`, and a NaN `s` leaves `sigma_hit` unchanged.
    pub fn with_sigma_scale(&self, s: f64) -> BeamModel {
        let sigma = self.params.sigma_hit * s;
        let sigma_hit = if sigma.is_nan() {
            self.params.sigma_hit
        } else {
            sigma.clamp(BEAM_PARAM_MIN, BEAM_PARAM_MAX)
        };
        BeamModel {
            params: BeamParams {
                sigma_hit,
                ..self.params
            },
            ..*self
        }
    }
}

impl ScaleFamily for BeamModel {
    /// `with_sigma_scale(s)`: the temperature widens or narrows the hit Gaussian only.
    fn scaled(&self, s: f64) -> BeamModel {
        self.with_sigma_scale(s)
    }
}

mod fast;
mod params;
pub mod textbook;

pub use params::BeamParams;

pub(crate) use fast::{erf_sat_in_place, BlockValues, BLOCK};

#[cfg(test)]
mod tests;
