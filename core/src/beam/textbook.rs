//! Chapter 10's beam model one reading at a time, written as the chapter writes it: each
//! component density and its CDF from its definition, recomputed in full for every
//! reading, with no cache and no shortcut.
//!
//! This is the reference the engine's fast paths are held to: `BeamModel`'s
//! `ObservationModel` methods (constants hoisted per model, normalizers cached per
//! expected range, saturated erfs and underflowed exponentials skipped, negligible hit
//! terms dropped, scans run beam by beam) must return these functions' bits exactly, and
//! the tests check it. The arithmetic below is spelled in the same order as the fast
//! paths' (so that equality can be bit for bit); the names are the chapter's.
//!
//! The measure convention is the module's: Lebesgue measure on `[0, max_range)` plus a
//! unit point mass at `max_range`.

use super::{exp_neg_pair, hit_cdf_numerator, BeamModel, FRAC_1_SQRT_2PI};
use crate::model::{DENSITY_FLOOR, LOG_DENSITY_FLOOR};
use crate::vmath;

/// `1 / (sigma_hit sqrt 2)`, the scale of every erf argument of the hit component.
fn inv_sigma_sqrt2(m: &BeamModel) -> f64 {
    core::f64::consts::FRAC_1_SQRT_2 / m.params.sigma_hit
}

/// Twice the Gaussian mass `N(z*, sigma^2)` puts on `[0, max_range]`:
/// `erf(z* / (sigma sqrt 2)) + erf((max_range - z*) / (sigma sqrt 2))` (never 0).
fn hit_mass2(m: &BeamModel, z_star: f64) -> f64 {
    let inv = inv_sigma_sqrt2(m);
    (vmath::erf(z_star * inv) + vmath::erf((m.max_range - z_star) * inv)).max(f64::MIN_POSITIVE)
}

/// `p_hit(z | z*)`: the Gaussian `N(z; z*, sigma_hit^2)` renormalized on `[0, max_range]`,
/// zero outside (Chapter 10, the hit component).
pub fn p_hit(m: &BeamModel, z: f64, z_star: f64) -> f64 {
    if !(z >= 0.0 && z <= m.max_range) {
        return 0.0;
    }
    let z_star = m.effective_z_star(z_star);
    let d = (z - z_star) * inv_sigma_sqrt2(m);
    2.0 * FRAC_1_SQRT_2PI / (m.params.sigma_hit * hit_mass2(m, z_star)) * vmath::exp(-(d * d))
}

/// `P_hit(Z <= z | z*)`, the hit component's CDF on `[0, max_range]`:
/// `(erf((z - z*) k) + erf(z* k)) / (erf(z* k) + erf((max_range - z*) k))` with
/// `k = 1 / (sigma_hit sqrt 2)`, its numerator evaluated in the form that keeps its
/// relative accuracy (complementary far below `z*`, a series near `z = 0`).
pub fn hit_cdf(m: &BeamModel, z: f64, z_star: f64) -> f64 {
    if z.is_nan() || z <= 0.0 {
        return 0.0;
    }
    if z >= m.max_range {
        return 1.0;
    }
    let z_star = m.effective_z_star(z_star);
    let inv = inv_sigma_sqrt2(m);
    let below = z_star * inv;
    let numerator = hit_cdf_numerator(
        (z - z_star) * inv,
        below,
        z * inv,
        vmath::erf,
        vmath::erf(below),
    );
    (numerator * (1.0 / hit_mass2(m, z_star))).clamp(0.0, 1.0)
}

/// `p_short(z | z*)`: the exponential `lambda e^{-lambda z}` renormalized on `[0, z*]` (an
/// unexpected obstacle in front of the wall), zero outside.
pub fn p_short(m: &BeamModel, z: f64, z_star: f64) -> f64 {
    short(m, z, z_star).0
}

/// `P_short(Z <= z | z*)`, the short component's CDF.
pub fn short_cdf(m: &BeamModel, z: f64, z_star: f64) -> f64 {
    short(m, z, z_star).1
}

/// The short component's density and CDF at `z`: `lambda e^{-lambda z} / (1 - e^{-lambda
/// z*})` and `(1 - e^{-lambda z}) / (1 - e^{-lambda z*})` on `[0, z*]`.
fn short(m: &BeamModel, z: f64, z_star: f64) -> (f64, f64) {
    let z_star = m.effective_z_star(z_star);
    if z.is_nan() || z < 0.0 {
        return (0.0, 0.0);
    }
    if z > z_star {
        return (0.0, 1.0);
    }
    let inv_mass = 1.0
        / exp_neg_pair(m.params.lambda_short * z_star)
            .1
            .max(f64::MIN_POSITIVE);
    let (e, one_minus_e) = exp_neg_pair(m.params.lambda_short * z);
    let density = m.params.lambda_short * e * inv_mass;
    let cdf = if z >= z_star {
        1.0
    } else {
        (one_minus_e * inv_mass).clamp(0.0, 1.0)
    };
    (density, cdf)
}

/// `p_rand(z)`: the uniform floor `1 / max_range` on `[0, max_range)`.
pub fn p_rand(m: &BeamModel, z: f64) -> f64 {
    if z >= 0.0 && z < m.max_range {
        1.0 / m.max_range
    } else {
        0.0
    }
}

/// The mass of `p_max`'s atom at `z`: `z_max` for a max-range reading (`z >= max_range`),
/// zero elsewhere.
pub fn beam_atom(m: &BeamModel, z: f64) -> f64 {
    if z >= m.max_range {
        m.params.z_max
    } else {
        0.0
    }
}

/// The mixture's continuous part at `z` in `[0, max_range)`:
/// `z_hit p_hit + z_short p_short + z_rand p_rand` (a zero weight contributes nothing);
/// zero elsewhere.
pub fn beam_density(m: &BeamModel, z: f64, z_star: f64) -> f64 {
    if !(z >= 0.0 && z < m.max_range) {
        return 0.0;
    }
    let short = if m.params.z_short > 0.0 {
        p_short(m, z, z_star)
    } else {
        0.0
    };
    m.params.z_hit * p_hit(m, z, z_star) + m.params.z_short * short + m.params.z_rand * p_rand(m, z)
}

/// `log p(z | z*)` under the measure convention: `log z_max` for a max-range reading, the
/// log of [`beam_density`] on `[0, max_range)`, floored at `DENSITY_FLOOR` (F1's caveat);
/// a reading below zero (or NaN) has no mass and scores the floor.
pub fn beam_log_density(m: &BeamModel, z: f64, z_star: f64) -> f64 {
    if z >= m.max_range {
        return vmath::log(m.params.z_max.max(DENSITY_FLOOR));
    }
    if z.is_nan() || z < 0.0 {
        return LOG_DENSITY_FLOOR;
    }
    vmath::log(beam_density(m, z, z_star).max(DENSITY_FLOOR))
}

/// `F(z | z*)`, atom included: `z_hit P_hit + z_short P_short + z_rand z / max_range` below
/// `max_range`, 1 from `max_range` on; 0 at and below 0.
pub fn beam_cdf(m: &BeamModel, z: f64, z_star: f64) -> f64 {
    if z >= m.max_range {
        return 1.0;
    }
    if z.is_nan() || z <= 0.0 {
        return 0.0;
    }
    let short = if m.params.z_short > 0.0 {
        short_cdf(m, z, z_star)
    } else {
        0.0
    };
    (m.params.z_hit * hit_cdf(m, z, z_star)
        + m.params.z_short * short
        + m.params.z_rand * (z * (1.0 / m.max_range)))
        .clamp(0.0, 1.0)
}

/// The whole scan's log-likelihood, `sum_k log p(z_k | z*_k)`, summed in beam order
/// (pairs past the shorter slice ignored).
pub fn scan_log_likelihood(m: &BeamModel, z: &[f64], z_star: &[f64]) -> f64 {
    z.iter()
        .zip(z_star)
        .map(|(&z_k, &z_star_k)| beam_log_density(m, z_k, z_star_k))
        .sum()
}
