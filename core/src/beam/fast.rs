//! The beam model's fast paths: what the model alone fixes is computed once per model
//! ([`BeamConstants`]), what one expected range fixes once per beam ([`BeamGeometry`]),
//! and a scan against many particles, or an evaluation set, runs beam by beam with exact
//! shortcuts (a saturated erf, an underflowed exponential, a hit term too small to change
//! the rounded sum). Every path gives the bits of [`textbook`](super::textbook), the
//! chapter's formulas one reading at a time; `tests` checks it.

use alloc::vec::Vec;

use super::{
    erf_sat, exp_neg_pair, hit_cdf_numerator, BeamComponents, BeamModel, ERF_SATURATES,
    FRAC_1_SQRT_2PI, HIT_CDF_TAIL,
};
use crate::log_sum::LogDensitySum;
use crate::model::{BeamScore, ObservationModel, DENSITY_FLOOR, LOG_DENSITY_FLOOR};
use crate::vmath;

/// What the model alone fixes for every beam, computed once per model so that a loop over
/// beams (a scan, an evaluation set) repeats none of these divisions.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BeamConstants {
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
    /// z_star / (sigma sqrt 2), the argument of `erf_below`.
    pub(super) below: f64,
    /// erf(z_star / (sigma sqrt 2)): the Gaussian mass on `[0, z_star]`, times 2.
    pub(super) erf_below: f64,
    /// 1 / (erf(z_star / ..) + erf((max_range - z_star) / ..)): half the inverse hit normalizer.
    pub(super) inv_hit_norm2: f64,
    /// p_hit at its peak z = z_star: 2 / (sigma sqrt(2 pi) hit_norm2).
    pub(super) hit_peak: f64,
    /// 1 / max_range.
    pub(super) inv_max_range: f64,
}

/// Where one reading's transcendental values come from, each asked for only if the
/// reading needs it: `gauss(half_x2) = exp(-half_x2)` for the hit density, `erf_d(d) =
/// erf(d)` for the hit CDF, `short_exp() = (e^{-lambda z}, 1 - e^{-lambda z})` and
/// `short_norm() = 1 - e^{-lambda z*}` for the short component. The one-reading paths
/// compute them on the spot; the slice paths read them from buffers filled by vmath's
/// slice kernels, which give the same bits.
pub(super) struct ReadingValues<G, E, S, N> {
    pub(super) gauss: G,
    pub(super) erf_d: E,
    pub(super) short_exp: S,
    pub(super) short_norm: N,
}

/// Readings per block of the slice paths (calibrate's chunk): each transcendental function
/// a block needs runs as one vmath slice kernel over a buffer on the stack.
pub(crate) const BLOCK: usize = 64;

/// The arguments one slice kernel takes, gathered from the readings of a block that need
/// it, and the slot of each.
struct Gather {
    slot: [u8; BLOCK],
    arg: [f64; BLOCK],
    len: usize,
}

impl Gather {
    fn new() -> Gather {
        Gather {
            slot: [0; BLOCK],
            arg: [0.0; BLOCK],
            len: 0,
        }
    }

    #[inline(always)]
    fn push(&mut self, slot: usize, x: f64) {
        self.slot[self.len] = slot as u8;
        self.arg[self.len] = x;
        self.len += 1;
    }

    /// The slots gathered so far.
    fn slots(&self) -> impl Iterator<Item = usize> + '_ {
        self.slot[..self.len].iter().map(|&s| usize::from(s))
    }

    /// Runs `kernel` over the gathered arguments and writes each value into its slot.
    fn scatter(&mut self, kernel: fn(&mut [f64]), out: &mut [f64; BLOCK]) {
        let n = self.len;
        kernel(&mut self.arg[..n]);
        for (&slot, &v) in self.slot[..n].iter().zip(&self.arg[..n]) {
            out[usize::from(slot)] = v;
        }
    }
}

/// `erf_sat` of every element of `xs` (at most [`BLOCK`], all `>= 0`), in place and with
/// the same bits: the slice kernel runs only over the elements below `ERF_SATURATES`; the
/// rest are exactly 1.
pub(crate) fn erf_sat_in_place(xs: &mut [f64]) {
    let mut unsaturated = Gather::new();
    let mut out = [1.0; BLOCK];
    for (i, &x) in xs.iter().enumerate().take(BLOCK) {
        if x < ERF_SATURATES {
            unsaturated.push(i, x);
        }
    }
    unsaturated.scatter(vmath::erf_in_place, &mut out);
    let n = xs.len().min(BLOCK);
    xs[..n].copy_from_slice(&out[..n]);
}

/// The transcendental values of a block of at most [`BLOCK`] readings, computed by vmath's
/// slice kernels for exactly the readings (and arguments) the one-reading path would call
/// a function on, so each value has that path's bits.
pub(crate) struct BlockValues {
    /// Whether the reading lies in `[0, max_range)`; only those have values.
    pub(super) continuous: [bool; BLOCK],
    /// The reading and its clamped expected range.
    pub(super) z: [f64; BLOCK],
    pub(super) z_star: [f64; BLOCK],
    erf_below: [f64; BLOCK],
    erf_above: [f64; BLOCK],
    gauss: [f64; BLOCK],
    erf_d: [f64; BLOCK],
    short_e: [f64; BLOCK],
    short_om: [f64; BLOCK],
    short_norm: [f64; BLOCK],
}

impl BlockValues {
    /// A block with no readings yet ([`BlockValues::fill`] gives it some).
    pub(crate) fn empty() -> BlockValues {
        BlockValues {
            continuous: [false; BLOCK],
            z: [0.0; BLOCK],
            z_star: [0.0; BLOCK],
            erf_below: [1.0; BLOCK],
            erf_above: [1.0; BLOCK],
            gauss: [0.0; BLOCK],
            erf_d: [0.0; BLOCK],
            short_e: [0.0; BLOCK],
            short_om: [0.0; BLOCK],
            short_norm: [0.0; BLOCK],
        }
    }

    /// The values of `eval`'s pairs `(z_star, z)` (at most [`BLOCK`]) under `model`; the
    /// hit CDF's `erf(d)` only if `want_cdf`, and only for the readings whose CDF takes
    /// the plain form (`hit_cdf_numerator`). A slot is written exactly when the
    /// one-reading path would ask for its value, and only those slots are read.
    pub(crate) fn fill(
        &mut self,
        model: &BeamModel,
        c: &BeamConstants,
        eval: &[(f64, f64)],
        want_cdf: bool,
    ) {
        let n = eval.len().min(BLOCK);
        let v = self;
        let (k, m, lambda) = (
            c.inv_sigma_sqrt2,
            model.max_range,
            model.params.lambda_short,
        );
        let mut below = Gather::new();
        let mut above = Gather::new();
        let mut plain = Gather::new();
        let (mut exp_z, mut expm1_z, mut exp_zs, mut expm1_zs) =
            (Gather::new(), Gather::new(), Gather::new(), Gather::new());
        for (i, &(z_star, z)) in eval[..n].iter().enumerate() {
            let continuous = z >= 0.0 && z < m;
            // A reading outside [0, max_range) has no values; 0 keeps the kernels' inputs tame.
            let z = if continuous { z } else { 0.0 };
            let zs = model.effective_z_star(z_star);
            v.continuous[i] = continuous;
            v.z[i] = z;
            v.z_star[i] = zs;
            // erf_sat: both arguments are >= 0, and erf is exactly 1 from 6 on.
            let (b, a) = (zs * k, (m - zs) * k);
            v.erf_below[i] = 1.0;
            v.erf_above[i] = 1.0;
            if b < ERF_SATURATES {
                below.push(i, b);
            }
            if a < ERF_SATURATES {
                above.push(i, a);
            }
            let d = (z - zs) * k;
            v.gauss[i] = -(d * d);
            if want_cdf && !(d < 0.0 && (d < HIT_CDF_TAIL || 2.0 * (z * k) * b <= 1.0)) {
                plain.push(i, d);
            }
            if model.params.z_short > 0.0 && continuous && z <= zs {
                // exp_neg_pair of lambda z (both parts) and of lambda z* (the second).
                let (x, xs) = (lambda * z, lambda * zs);
                exp_z.push(i, -x);
                if x < 0.35 {
                    expm1_z.push(i, -x);
                }
                if xs < 0.35 {
                    expm1_zs.push(i, -xs);
                } else {
                    exp_zs.push(i, -xs);
                }
            }
        }
        below.scatter(vmath::erf_in_place, &mut v.erf_below);
        above.scatter(vmath::erf_in_place, &mut v.erf_above);
        vmath::exp_in_place(&mut v.gauss[..n]);
        plain.scatter(vmath::erf_in_place, &mut v.erf_d);
        // 1 - e^{-x}: from exp at 0.35 and beyond, -expm1(-x) below.
        exp_z.scatter(vmath::exp_in_place, &mut v.short_e);
        for slot in exp_z.slots() {
            v.short_om[slot] = 1.0 - v.short_e[slot];
        }
        expm1_z.scatter(vmath::expm1_in_place, &mut v.short_om);
        exp_zs.scatter(vmath::exp_in_place, &mut v.short_norm);
        for slot in exp_zs.slots() {
            v.short_norm[slot] = 1.0 - v.short_norm[slot];
        }
        expm1_zs.scatter(vmath::expm1_in_place, &mut v.short_norm);
        // -expm1(-x) where expm1 was taken: the buffers hold expm1(-x) there.
        v.negate_expm1(&expm1_z, &expm1_zs);
    }

    /// Turns the `expm1(-x)` written by the two expm1 gathers into `1 - e^{-x} = -expm1(-x)`.
    fn negate_expm1(&mut self, z: &Gather, zs: &Gather) {
        for &slot in &z.slot[..z.len] {
            self.short_om[usize::from(slot)] = -self.short_om[usize::from(slot)];
        }
        for &slot in &zs.slot[..zs.len] {
            self.short_norm[usize::from(slot)] = -self.short_norm[usize::from(slot)];
        }
    }

    /// The geometry of reading `i` (a continuous one).
    #[inline(always)]
    pub(super) fn geometry(&self, model: &BeamModel, c: &BeamConstants, i: usize) -> BeamGeometry {
        model.geometry_from(c, self.z_star[i], self.erf_below[i], self.erf_above[i])
    }

    /// Reading `i`'s three continuous component densities, as
    /// [`BeamModel::components`] gives them (a reading outside `[0, max_range)` has none);
    /// for a model without a short component its density is reported as 0, which it
    /// weighs in every mixture anyway.
    #[inline(always)]
    pub(crate) fn components(
        &self,
        model: &BeamModel,
        c: &BeamConstants,
        i: usize,
    ) -> BeamComponents {
        if !self.continuous[i] {
            return BeamComponents {
                hit: 0.0,
                short: 0.0,
                rand: 0.0,
            };
        }
        let g = self.geometry(model, c, i);
        let z = self.z[i];
        let short = if model.params.z_short > 0.0 {
            model
                .short_terms_with(
                    g.z_star,
                    z,
                    || (self.short_e[i], self.short_om[i]),
                    || self.short_norm[i],
                )
                .0
        } else {
            0.0
        };
        BeamComponents {
            hit: model.hit_density_from(&g, z, |_| self.gauss[i]),
            short,
            rand: g.inv_max_range,
        }
    }

    /// Reading `i`'s density and CDF (continuous part), as [`BeamModel::continuous`]
    /// computes them, from the block's values.
    #[inline(always)]
    pub(super) fn continuous(
        &self,
        model: &BeamModel,
        c: &BeamConstants,
        i: usize,
        want_cdf: bool,
    ) -> (f64, f64) {
        let g = self.geometry(model, c, i);
        model.continuous_with(
            &g,
            self.z[i],
            ReadingValues {
                gauss: |_| self.gauss[i],
                erf_d: |_| self.erf_d[i],
                short_exp: || (self.short_e[i], self.short_om[i]),
                short_norm: || self.short_norm[i],
            },
            true,
            want_cdf,
        )
    }
}

impl BeamModel {
    /// The model's per-beam constants (see [`BeamConstants`]).
    pub(crate) fn constants(&self) -> BeamConstants {
        BeamConstants {
            inv_sigma_sqrt2: core::f64::consts::FRAC_1_SQRT_2 / self.params.sigma_hit,
            inv_max_range: 1.0 / self.max_range,
            saturated_hit_peak: 2.0 * FRAC_1_SQRT_2PI / (self.params.sigma_hit * 2.0),
        }
    }

    /// The hit normalizers of one expected range. Far from both ends of `[0, max_range]`
    /// both erfs are exactly 1 and are not computed (`erf_sat`).
    #[inline]
    pub(super) fn geometry(&self, c: &BeamConstants, z_star: f64) -> BeamGeometry {
        let z_star = self.effective_z_star(z_star);
        let erf_below = erf_sat(z_star * c.inv_sigma_sqrt2);
        let erf_above = erf_sat((self.max_range - z_star) * c.inv_sigma_sqrt2);
        self.geometry_from(c, z_star, erf_below, erf_above)
    }

    /// [`BeamModel::geometry`] of a clamped expected range whose two normalizer erfs are
    /// given (the slice paths compute them a block at a time). Where both are exactly 1 the
    /// normalizers are the model's constants (the same arithmetic on the same values, so
    /// the shortcut changes no bit).
    #[inline(always)]
    pub(super) fn geometry_from(
        &self,
        c: &BeamConstants,
        z_star: f64,
        erf_below: f64,
        erf_above: f64,
    ) -> BeamGeometry {
        let (inv_hit_norm2, hit_peak) = if erf_below == 1.0 && erf_above == 1.0 {
            // hit_norm2 = 1 + 1 = 2 and 1 / 2 = 0.5, both exact.
            (0.5, c.saturated_hit_peak)
        } else {
            // Both terms are >= 0 and not both zero, so the sum has no cancellation.
            let hit_norm2 = (erf_below + erf_above).max(f64::MIN_POSITIVE);
            (
                1.0 / hit_norm2,
                2.0 * FRAC_1_SQRT_2PI / (self.params.sigma_hit * hit_norm2),
            )
        };
        BeamGeometry {
            z_star,
            inv_sigma_sqrt2: c.inv_sigma_sqrt2,
            below: z_star * c.inv_sigma_sqrt2,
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
        exp_neg_pair(self.params.lambda_short * z_star)
            .1
            .max(f64::MIN_POSITIVE)
    }

    pub(super) fn hit_density(&self, g: &BeamGeometry, z: f64) -> f64 {
        self.hit_density_from(g, z, |half_x2| vmath::exp(-half_x2))
    }

    /// p_hit at `z`, with `gauss(half_x2)` supplying `exp(-half_x2)` (called only if needed).
    #[inline(always)]
    pub(super) fn hit_density_from(
        &self,
        g: &BeamGeometry,
        z: f64,
        gauss: impl FnOnce(f64) -> f64,
    ) -> f64 {
        if !(z >= 0.0 && z <= self.max_range) {
            return 0.0;
        }
        // (z - z*)^2 / (2 sigma^2).
        let d = (z - g.z_star) * g.inv_sigma_sqrt2;
        let half_x2 = d * d;
        // vmath::exp underflows to exactly 0 below -745.13; skipping the call is exact.
        if half_x2 > 746.0 {
            return 0.0;
        }
        g.hit_peak * gauss(half_x2)
    }

    /// The hit CDF at `z`, with `erf(d)` supplied by `erf_d(d)` (called only if needed).
    #[inline(always)]
    pub(super) fn hit_cdf_from(
        &self,
        g: &BeamGeometry,
        z: f64,
        erf_d: impl FnOnce(f64) -> f64,
    ) -> f64 {
        if z.is_nan() || z <= 0.0 {
            return 0.0;
        }
        if z >= self.max_range {
            return 1.0;
        }
        let d = (z - g.z_star) * g.inv_sigma_sqrt2;
        let numerator = hit_cdf_numerator(d, g.below, z * g.inv_sigma_sqrt2, erf_d, g.erf_below);
        (numerator * g.inv_hit_norm2).clamp(0.0, 1.0)
    }

    /// Density and CDF of the short component at `z`. Past `z_star` they are 0 and 1
    /// whatever the normalizer, so its exponential is paid only at or before `z_star`.
    pub(super) fn short_terms(&self, g: &BeamGeometry, z: f64) -> (f64, f64) {
        self.short_terms_from(g.z_star, z, || self.short_exp(z))
    }

    /// `(e^{-lambda z}, 1 - e^{-lambda z})`: the short component's one reading-dependent
    /// exponential, which depends on the reading alone (not on `z_star`).
    pub(super) fn short_exp(&self, z: f64) -> (f64, f64) {
        exp_neg_pair(self.params.lambda_short * z)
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
        self.short_terms_with(z_star, z, short_exp, || {
            exp_neg_pair(self.params.lambda_short * z_star).1
        })
    }

    /// [`BeamModel::short_terms_from`] with the normalizer's `1 - e^{-lambda z_star}` also
    /// supplied (by `short_norm`, called only if needed).
    #[inline(always)]
    pub(super) fn short_terms_with(
        &self,
        z_star: f64,
        z: f64,
        short_exp: impl FnOnce() -> (f64, f64),
        short_norm: impl FnOnce() -> f64,
    ) -> (f64, f64) {
        if z.is_nan() || z < 0.0 {
            return (0.0, 0.0);
        }
        if z > z_star {
            return (0.0, 1.0);
        }
        let inv_short_norm = 1.0 / short_norm().max(f64::MIN_POSITIVE);
        let (e, one_minus_e) = short_exp();
        let density = self.params.lambda_short * e * inv_short_norm;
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
        self.continuous_with(
            g,
            z,
            ReadingValues {
                gauss: |half_x2: f64| vmath::exp(-half_x2),
                erf_d: erf_sat,
                short_exp,
                short_norm: || exp_neg_pair(self.params.lambda_short * g.z_star).1,
            },
            want_density,
            want_cdf,
        )
    }

    /// The one body of the continuous part: the mixture's density and CDF at `z` from the
    /// reading's transcendental values, computed on the spot or read from a block's
    /// slice-kernel buffers (see [`ReadingValues`]).
    #[inline(always)]
    pub(super) fn continuous_with<G, E, S, N>(
        &self,
        g: &BeamGeometry,
        z: f64,
        values: ReadingValues<G, E, S, N>,
        want_density: bool,
        want_cdf: bool,
    ) -> (f64, f64)
    where
        G: FnOnce(f64) -> f64,
        E: FnOnce(f64) -> f64,
        S: FnOnce() -> (f64, f64),
        N: FnOnce() -> f64,
    {
        let (short_density, short_cdf) = if self.params.z_short > 0.0 {
            self.short_terms_with(g.z_star, z, values.short_exp, values.short_norm)
        } else {
            (0.0, 0.0)
        };
        let density = if want_density {
            self.params.z_hit * self.hit_density_from(g, z, values.gauss)
                + self.params.z_short * short_density
                + self.params.z_rand * g.inv_max_range
        } else {
            0.0
        };
        let cdf = if want_cdf {
            (self.params.z_hit * self.hit_cdf_from(g, z, values.erf_d)
                + self.params.z_short * short_cdf
                + self.params.z_rand * (z * g.inv_max_range))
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
            return self.params.z_max.max(DENSITY_FLOOR);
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
            log_density: crate::vmath::log(density.max(DENSITY_FLOOR)),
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
        let peak_bound = self.params.z_hit * (2.0 * FRAC_1_SQRT_2PI / self.params.sigma_hit);
        let rand_term = self.params.z_rand * c.inv_max_range;
        let smallest_other = if self.params.z_short > 0.0 {
            rand_term.min(self.params.z_short * self.params.lambda_short * short_e)
        } else {
            rand_term
        };
        if smallest_other.is_nan() || smallest_other <= 0.0 {
            // With nothing else in the sum, the hit term always counts.
            return f64::INFINITY;
        }
        crate::vmath::log(peak_bound / smallest_other) + 54.0 * core::f64::consts::LN_2 + 1.0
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
            let short_density = if self.params.z_short > 0.0 {
                self.short_terms_from(z_star, z, || short_exp).0
            } else {
                0.0
            };
            let hit = 0.0;
            // continuous()'s sum, term for term.
            (self.params.z_hit * hit
                + self.params.z_short * short_density
                + self.params.z_rand * c.inv_max_range)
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
            return crate::vmath::log(self.params.z_max.max(DENSITY_FLOOR));
        }
        if z.is_nan() || z < 0.0 {
            return LOG_DENSITY_FLOOR;
        }
        let density = self.continuous(&self.geometry_of(z_star), z, true, false).0;
        crate::vmath::log(density.max(DENSITY_FLOOR))
    }

    /// The sum of [`ObservationModel::beam_log_density`] over the beams, taken as one log
    /// of the product of the floored densities ([`LogDensitySum`]): equal to the sum of
    /// logs up to rounding, at one `vmath::log` per scan instead of one per beam.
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
            let short_exp = if self.params.z_short > 0.0 {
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
            self.params.z_max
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
                atom: self.params.z_max,
                log_density: crate::vmath::log(self.params.z_max.max(DENSITY_FLOOR)),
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

    /// [`BeamModel::beam_score`] of every pair (calibrate's loop), the same bits, a block
    /// of 64 pairs at a time: the block's erfs and exponentials run as vmath slice
    /// kernels, then each reading's density and CDF are assembled by the
    /// one-reading path's body, then the floored densities' logs run as one more kernel.
    fn beam_scores(&self, eval: &[(f64, f64)], out: &mut [BeamScore]) {
        let c = self.constants();
        let log_atom = vmath::log(self.params.z_max.max(DENSITY_FLOOR));
        let n = eval.len().min(out.len());
        let mut logs = [0.0; BLOCK];
        let mut values = BlockValues::empty();
        for (pairs, scores) in eval[..n].chunks(BLOCK).zip(out[..n].chunks_mut(BLOCK)) {
            values.fill(self, &c, pairs, true);
            for (i, (&(_, z), score)) in pairs.iter().zip(scores.iter_mut()).enumerate() {
                *score = if z >= self.max_range {
                    BeamScore {
                        cdf: 1.0,
                        atom: self.params.z_max,
                        log_density: log_atom,
                    }
                } else if !values.continuous[i] {
                    BeamScore {
                        cdf: 0.0,
                        atom: 0.0,
                        log_density: LOG_DENSITY_FLOOR,
                    }
                } else {
                    let (density, cdf) = values.continuous(self, &c, i, true);
                    BeamScore {
                        // z = 0 exactly: the CDF is 0 there (no atom at zero).
                        cdf: if z > 0.0 { cdf } else { 0.0 },
                        atom: 0.0,
                        // The floored density for now; its log comes below.
                        log_density: density.max(DENSITY_FLOOR),
                    }
                };
                logs[i] = score.log_density;
            }
            // log_density holds the floored density of each continuous reading so far.
            let logs = &mut logs[..pairs.len()];
            vmath::log_in_place(logs);
            for (i, score) in scores.iter_mut().enumerate() {
                if values.continuous[i] {
                    score.log_density = logs[i];
                }
            }
        }
    }

    /// [`ObservationModel::beam_log_density`] of every pair, the same bits, a block at a
    /// time as in [`BeamModel::beam_scores`] (without the CDF).
    fn beam_log_densities(&self, eval: &[(f64, f64)], out: &mut [f64]) {
        let c = self.constants();
        let log_atom = vmath::log(self.params.z_max.max(DENSITY_FLOOR));
        let n = eval.len().min(out.len());
        let mut values = BlockValues::empty();
        for (pairs, logs) in eval[..n].chunks(BLOCK).zip(out[..n].chunks_mut(BLOCK)) {
            values.fill(self, &c, pairs, false);
            for (i, log) in logs.iter_mut().enumerate() {
                *log = if values.continuous[i] {
                    values.continuous(self, &c, i, false).0.max(DENSITY_FLOOR)
                } else {
                    1.0
                };
            }
            vmath::log_in_place(logs);
            for (i, (&(_, z), log)) in pairs.iter().zip(logs.iter_mut()).enumerate() {
                if z >= self.max_range {
                    *log = log_atom;
                } else if !values.continuous[i] {
                    *log = LOG_DENSITY_FLOOR;
                }
            }
        }
    }
}
