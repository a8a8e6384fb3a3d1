//! Deterministic, branch-free, vectorizable `exp`, `expm1`, `log`, `log1p` and `erf` for
//! `f64`, within 1 ulp of the correctly rounded result (measured: under 0.52 ulp).
//!
//! Every function here returns the same bits on every IEEE-754 target (native x86_64 with
//! or without AVX2, wasm32 with or without simd128), because it uses only operations that
//! IEEE-754 rounds correctly: `+ - * /` in a fixed order, comparisons, and integer and bit
//! operations on `f64::to_bits`. There is no fused multiply-add (Rust never contracts
//! `a * b + c`, and `-C target-cpu` with FMA does not change that), no platform intrinsic,
//! no `libm`, and the tables are constants. A NaN result is always the one quiet NaN
//! `f64::NAN` (`0x7ff8000000000000`), whatever the NaN that went in: wasm does not pin NaN
//! payloads and x86 makes negative ones, so the kernels canonicalize rather than pass a NaN
//! through.
//!
//! Each function is one straight-line kernel without branches: special inputs (NaN,
//! infinities, zeros, subnormals, overflow and underflow) are folded in with selects and
//! clamps. The slice versions ([`exp_in_place`], [`exp_to`], ...) are loops that LLVM
//! auto-vectorizes (SSE2 or AVX2 natively, `f64x2` on wasm simd128). For the kernels with
//! a table, a slice is processed in blocks of 64: first the table rows of the block are
//! looked up into a small buffer, then the arithmetic runs over the block reading only
//! consecutive memory, which is what lets LLVM vectorize it everywhere (a table lookup in
//! the loop would be a gather, which SSE2 and wasm lack and which LLVM declines even on
//! AVX2). On wasm32 without simd128, where nothing vectorizes, the slice versions are plain
//! loops instead. The slice versions give the same bits as the scalar versions ([`exp`],
//! ...), which run the same two steps on one element.
//!
//! Selects are written so that their conditions stay predictable on ordinary inputs:
//! scalar wasm engines (V8) compile a float select into a branch.
//!
//! Algorithms, in brief (the comments at each kernel give the error budget):
//! - [`exp`]: `x = (128 k + j) ln2/128 + r`, `|r| <= ln2/256`, a 128-entry table of
//!   `2^(j/128)` with a correction term, and a degree-5 polynomial; subnormal results are
//!   rounded once, directly to the subnormal grid.
//! - [`log`]: `x = 2^k z`, `z` in [0.6875, 1.375), a 128-entry table of 8-bit `1/c` and
//!   `log c` (split in two), `r = z/c - 1` computed exactly, and a degree-8 polynomial.
//! - [`log1p`]: the `log` kernel applied to `1 + x` rounded, plus the rounding error of
//!   `1 + x` as a first-order correction; for `|x| < 2^-8`, the polynomial in `x` itself.
//! - [`expm1`]: no table: `x = k ln2 + r`, `|r| <= ln2/2`, a degree-13 polynomial whose
//!   leading `r + r^2/2 + r^3/6` is carried in double-double, and `2^k - 1` added exactly.
//! - [`erf`]: for `|x| < 1/4` an odd degree-15 polynomial with the terms in `x` and `x^3`
//!   in double-double; for `1/4 <= |x| < 6` a degree-7 Taylor expansion around the nearest
//!   `r = i/128`, from a table of `erf(r)` (double-double) and `erf'(r)` (737 entries), the
//!   Hermite-polynomial coefficients computed from `r`; `+-1` beyond.

#[cfg(test)]
mod tests;

use crate::dispatch::dispatched;

// ---------------------------------------------------------------------------------------
// Public API
// ---------------------------------------------------------------------------------------

/// `e^x`, within 1 ulp of the correctly rounded result (measured: < 0.52 ulp).
///
/// `exp(-inf) = 0`, `exp(+inf) = +inf`, overflow (`x > 709.78...`) gives `+inf`, results
/// below 2^-1022 are correctly rounded subnormals down to 0 (for `x < -745.13...`), and NaN
/// gives NaN.
#[cfg_attr(target_arch = "wasm32", inline(never))]
#[cfg_attr(not(target_arch = "wasm32"), inline)]
pub fn exp(x: f64) -> f64 {
    exp_finish(x, &exp_entry(x))
}

/// `e^x - 1`, accurate also near 0, within 1 ulp of the correctly rounded result.
///
/// `expm1(+-0) = +-0`, `expm1(-inf) = -1`, `expm1(+inf) = +inf`, overflow gives `+inf`,
/// NaN gives NaN; tiny and subnormal `x` give `x`.
#[cfg_attr(target_arch = "wasm32", inline(never))]
#[cfg_attr(not(target_arch = "wasm32"), inline)]
pub fn expm1(x: f64) -> f64 {
    expm1_kernel(x)
}

/// Natural logarithm, within 1 ulp of the correctly rounded result.
///
/// `log(+-0) = -inf`, `log(x < 0) = NaN`, `log(+inf) = +inf`, `log(1) = +0`, NaN gives NaN;
/// subnormal `x` are handled exactly like normal ones.
#[cfg_attr(target_arch = "wasm32", inline(never))]
#[cfg_attr(not(target_arch = "wasm32"), inline)]
pub fn log(x: f64) -> f64 {
    log_finish(x, &log_entry(x))
}

/// `ln(1 + x)`, accurate also near 0, within 1 ulp of the correctly rounded result.
///
/// `log1p(+-0) = +-0`, `log1p(-1) = -inf`, `log1p(x < -1) = NaN`, `log1p(+inf) = +inf`,
/// NaN gives NaN; tiny and subnormal `x` give `x`.
#[cfg_attr(target_arch = "wasm32", inline(never))]
#[cfg_attr(not(target_arch = "wasm32"), inline)]
pub fn log1p(x: f64) -> f64 {
    log1p_finish(x, &log1p_entry(x))
}

/// The error function, within 1 ulp of the correctly rounded result.
///
/// Odd bit for bit (`erf(-x) = -erf(x)`, `erf(-0) = -0`), `erf(+-inf) = +-1`, exactly
/// `+-1` for `|x| >= 6`, NaN gives NaN; subnormal results are correctly rounded.
#[cfg_attr(target_arch = "wasm32", inline(never))]
#[cfg_attr(not(target_arch = "wasm32"), inline)]
pub fn erf(x: f64) -> f64 {
    erf_finish(x, &erf_entry(x))
}

/// Elements per block of the slice kernels.
///
/// The table-driven kernels are split in two: `*_entry` computes the table index of an
/// element and loads its table row, `*_finish` does all the arithmetic given that row.
/// A slice kernel runs the entries of a block into a small buffer, then the finishes
/// over the block: the second loop reads only consecutive memory, so LLVM vectorizes it
/// on every target (table lookups would otherwise be gathers, which SSE2 and wasm simd128
/// lack and which LLVM's cost model declines even on AVX2). The scalar function is
/// `finish(x, &entry(x))`: the same operations, so the same bits.
const BLOCK: usize = 64;

/// Whether the slice kernels use blocks: not on wasm32 without simd128, where nothing
/// vectorizes and the plain loop is faster. (Either way the bits are the same.)
const BLOCKED: bool = !cfg!(all(target_arch = "wasm32", not(target_feature = "simd128")));

/// The table rows of one block, column by column (structure of arrays, so that the
/// arithmetic loop reads each column contiguously).
struct Rows<const W: usize> {
    cols: [[u64; BLOCK]; W],
}

impl<const W: usize> Rows<W> {
    #[inline(always)]
    fn new() -> Self {
        Rows {
            cols: [[0; BLOCK]; W],
        }
    }

    /// Stores `entry(x)` for every `x` of a block of at most `BLOCK` elements.
    #[inline(always)]
    fn fill(&mut self, xb: &[f64], entry: fn(f64) -> [u64; W]) {
        for (i, &x) in xb.iter().enumerate().take(BLOCK) {
            let row = entry(x);
            for (col, &v) in self.cols.iter_mut().zip(&row) {
                col[i] = v;
            }
        }
    }

    /// The row of element `i` of the block.
    #[inline(always)]
    fn row(&self, i: usize) -> [u64; W] {
        let mut row = [0u64; W];
        for (v, col) in row.iter_mut().zip(&self.cols) {
            *v = col[i % BLOCK];
        }
        row
    }
}

macro_rules! slice_kernels {
    ($entry:ident, $finish:ident, $w:literal, $in_place:ident, $to:ident, $imp:ident, $name:literal) => {
        /// The slice kernels' bodies, inlined into each dispatched copy (`crate::dispatch`).
        mod $imp {
            use super::{$entry, $finish, Rows, BLOCK, BLOCKED};

            #[inline(always)]
            pub(super) fn in_place(xs: &mut [f64]) {
                if !BLOCKED {
                    for x in xs.iter_mut() {
                        *x = $finish(*x, &$entry(*x));
                    }
                    return;
                }
                let mut rows = Rows::<$w>::new();
                let mut copy = [0.0f64; BLOCK];
                for xb in xs.chunks_mut(BLOCK) {
                    rows.fill(xb, $entry);
                    let copy = &mut copy[..xb.len()];
                    copy.copy_from_slice(xb);
                    for (i, (o, &x)) in xb.iter_mut().zip(copy.iter()).enumerate() {
                        *o = $finish(x, &rows.row(i));
                    }
                }
            }

            #[inline(always)]
            pub(super) fn to(xs: &[f64], out: &mut [f64]) {
                if !BLOCKED {
                    for (o, &x) in out.iter_mut().zip(xs) {
                        *o = $finish(x, &$entry(x));
                    }
                    return;
                }
                let n = xs.len().min(out.len());
                let mut rows = Rows::<$w>::new();
                for (xb, ob) in xs[..n].chunks(BLOCK).zip(out[..n].chunks_mut(BLOCK)) {
                    rows.fill(xb, $entry);
                    for (i, (o, &x)) in ob.iter_mut().zip(xb).enumerate() {
                        *o = $finish(x, &rows.row(i));
                    }
                }
            }
        }

        dispatched! {
            #[doc = concat!("Replaces every element `x` of `xs` by `", $name, "(x)`, bit for bit ")]
            #[doc = concat!("the same as [`", $name, "`]. Branch-free: vectorizes, on the widest ")]
            #[doc = "path the machine has ([`crate::dispatch`])."]
            pub fn $in_place(xs: &mut [f64]) = $imp::in_place;
        }

        dispatched! {
            #[doc = concat!("Writes `", $name, "(xs[i])` to `out[i]`, bit for bit the same as [`")]
            #[doc = concat!($name, "`], for `i` below `min(xs.len(), out.len())`; elements of a ")]
            #[doc = "longer `out` are left as they were. Branch-free: vectorizes, on the widest "]
            #[doc = "path the machine has ([`crate::dispatch`])."]
            pub fn $to(xs: &[f64], out: &mut [f64]) = $imp::to;
        }
    };
}

slice_kernels!(
    exp_entry,
    exp_finish,
    2,
    exp_in_place,
    exp_to,
    exp_slices,
    "exp"
);
slice_kernels!(
    log_entry,
    log_finish,
    4,
    log_in_place,
    log_to,
    log_slices,
    "log"
);
slice_kernels!(
    log1p_entry,
    log1p_finish,
    3,
    log1p_in_place,
    log1p_to,
    log1p_slices,
    "log1p"
);
slice_kernels!(
    erf_entry,
    erf_finish,
    3,
    erf_in_place,
    erf_to,
    erf_slices,
    "erf"
);

#[inline(always)]
fn expm1_in_place_imp(xs: &mut [f64]) {
    for x in xs.iter_mut() {
        *x = expm1_kernel(*x);
    }
}

#[inline(always)]
fn expm1_to_imp(xs: &[f64], out: &mut [f64]) {
    for (o, &x) in out.iter_mut().zip(xs) {
        *o = expm1_kernel(x);
    }
}

dispatched! {
    /// Replaces every element `x` of `xs` by `expm1(x)`, bit for bit the same as [`expm1`].
    /// Branch-free: vectorizes, on the widest path the machine has ([`crate::dispatch`]).
    pub fn expm1_in_place(xs: &mut [f64]) = expm1_in_place_imp;
}

dispatched! {
    /// Writes `expm1(xs[i])` to `out[i]`, bit for bit the same as [`expm1`], for `i` below
    /// `min(xs.len(), out.len())`; elements of a longer `out` are left as they were.
    /// Branch-free: vectorizes, on the widest path the machine has ([`crate::dispatch`]).
    pub fn expm1_to(xs: &[f64], out: &mut [f64]) = expm1_to_imp;
}

dispatched! {
/// `(sum_i w_i, sum_i w_i^2)` with `w_i = exp(xs[i] - shift)`, the two sums of an effective
/// sample size `(sum w)^2 / sum w^2` from log-weights (pass their maximum as `shift`).
///
/// Each `w_i` is bit for bit `exp(xs[i] - shift)`. The sums run in a fixed order, in four
/// interleaved lanes (element `i` into lane `i mod 4`, the last partial group padded with
/// weights of exactly 0) combined as `(l0 + l1) + (l2 + l3)`, so the result is the same on
/// every target and the loop vectorizes (on the widest path the machine has,
/// [`crate::dispatch`]). An empty slice gives `(0, 0)`.
pub fn exp_shifted_sums(xs: &[f64], shift: f64) -> (f64, f64) = exp_shifted_sums_imp;
}

#[inline(always)]
fn exp_shifted_sums_imp(xs: &[f64], shift: f64) -> (f64, f64) {
    let mut sum_w = [0.0f64; 4];
    let mut sum_w2 = [0.0f64; 4];
    if !BLOCKED {
        for (i, &x) in xs.iter().enumerate() {
            let w = exp(x - shift);
            sum_w[i % 4] += w;
            sum_w2[i % 4] += w * w;
        }
        return (
            (sum_w[0] + sum_w[1]) + (sum_w[2] + sum_w[3]),
            (sum_w2[0] + sum_w2[1]) + (sum_w2[2] + sum_w2[3]),
        );
    }
    let mut w = [0.0f64; BLOCK];
    for xb in xs.chunks(BLOCK) {
        let wb = &mut w[..xb.len()];
        let mut rows = [[0u64; 2]; BLOCK];
        for (row, &x) in rows.iter_mut().zip(xb) {
            *row = exp_entry(x - shift);
        }
        for ((wi, &x), row) in wb.iter_mut().zip(xb).zip(&rows) {
            *wi = exp_finish(x - shift, row);
        }
        // BLOCK is a multiple of 4, so lane i mod 4 is the lane of the element's index.
        let mut quads = wb.chunks_exact(4);
        for q in &mut quads {
            for lane in 0..4 {
                sum_w[lane] += q[lane];
                sum_w2[lane] += q[lane] * q[lane];
            }
        }
        for (lane, &wi) in quads.remainder().iter().enumerate() {
            sum_w[lane] += wi;
            sum_w2[lane] += wi * wi;
        }
    }
    (
        (sum_w[0] + sum_w[1]) + (sum_w[2] + sum_w[3]),
        (sum_w2[0] + sum_w2[1]) + (sum_w2[2] + sum_w2[3]),
    )
}

// ---------------------------------------------------------------------------------------
// Building blocks
// ---------------------------------------------------------------------------------------

/// 1.5 * 2^52: adding it rounds a double of magnitude below 2^51 to an integer, which then
/// sits in the low bits of the sum.
const SHIFT: f64 = 6755399441055744.0;
const SIGN: u64 = 1 << 63;
/// Clears the low 27 bits of the significand: what is left has at most 26 significant
/// bits, so the product of two such numbers is exact (Veltkamp/Dekker splitting by mask).
const SPLIT_MASK: u64 = !((1u64 << 27) - 1);

/// The canonical quiet NaN every kernel returns for a NaN result.
#[inline(always)]
fn canonical(y: f64) -> f64 {
    if y.is_nan() {
        f64::NAN
    } else {
        y
    }
}

/// The leading 26 significant bits of `x` (the rest, `x - split_hi(x)`, is exact).
#[inline(always)]
fn split_hi(x: f64) -> f64 {
    f64::from_bits(x.to_bits() & SPLIT_MASK)
}

/// Knuth's TwoSum: `s + e == a + b` exactly, with `s = a + b` rounded. No precondition.
#[inline(always)]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let ap = s - b;
    let bp = s - ap;
    (s, (a - ap) + (b - bp))
}

/// Dekker's FastTwoSum: `s + e == a + b` exactly when `|a| >= |b|` (or `a == 0`).
#[inline(always)]
fn fast_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

/// Horner evaluation `c[0] + x (c[1] + x (c[2] + ...))`, unrolled at compile time.
#[inline(always)]
fn horner<const N: usize>(c: &[f64; N], x: f64) -> f64 {
    let mut p = c[N - 1];
    let mut i = N - 1;
    while i > 0 {
        i -= 1;
        p = c[i] + x * p;
    }
    p
}

// ---------------------------------------------------------------------------------------
// exp
// ---------------------------------------------------------------------------------------

/// The `exp` kernel, part one: the table row of `x`, `2^(j/128)` for `j = n mod 128`
/// (see `exp_finish`).
#[inline(always)]
fn exp_entry(x: f64) -> [u64; 2] {
    let j = ((exp_clamp(x) * EXP_INV_LN2_N + SHIFT).to_bits() & 127) as usize;
    [EXP_TAB[2 * j], EXP_TAB[2 * j + 1]]
}

/// `x` clamped to [-746, 709.8], where the kernel's own arithmetic already gives 0 and
/// `+inf`; NaN stays NaN. (Written so that it is one `maxpd` and one `minpd`.)
#[inline(always)]
fn exp_clamp(x: f64) -> f64 {
    let x = if -746.0 > x { -746.0 } else { x };
    if 709.8 < x {
        709.8
    } else {
        x
    }
}

/// The `exp` kernel, part two: the arithmetic, given the table row of `x`.
///
/// `n = round(x 128/ln2)`, `k = n >> 7`, `j = n & 127`, `r = x - n ln2/128` (with ln2/128
/// in two parts, the first product exact): `|r| <= ln2/256`, error about 2^-53 |r|.
/// `e^x = 2^k 2^(j/128) e^r = s (1 + tmp)`, `s = 2^k hi_j`, `tmp = tail_j + r + r^2 p(r)`:
/// the polynomial is off by 2^-65.4, `tmp` is rounded to about 2^-61, and `y = s + s tmp`
/// rounds once: 0.5 ulp plus about 0.01 ulp in all.
///
/// Ranges, all with masks and selects: for `k > 1000` the scale is built as `2^(k-1)` and
/// the result doubled (exactly, or to the correct overflow); for `k < -1000` the scale is
/// built as `2^(k+1022)`, and a result below 2^-1022 is rounded directly to the subnormal
/// grid by adding 1.0 in the scaled domain (one rounding, no double rounding) before
/// multiplying by 2^-1022, which is then exact. `x` is first clamped to [-746, 709.8],
/// which the same arithmetic then takes to 0 and `+inf`.
#[inline(always)]
fn exp_finish(x: f64, row: &[u64; 2]) -> f64 {
    let x = exp_clamp(x);
    let z = x * EXP_INV_LN2_N;
    let kd0 = z + SHIFT;
    let ki = kd0.to_bits();
    let kd = kd0 - SHIFT;
    let r = x + kd * EXP_NEG_LN2_HI_N + kd * EXP_NEG_LN2_LO_N;
    let tail = f64::from_bits(row[0]);
    let sbits = row[1].wrapping_add(ki << 45);
    let r2 = r * r;
    let tmp =
        tail + r + r2 * (EXP_POLY[0] + r * EXP_POLY[1]) + r2 * r2 * (EXP_POLY[2] + r * EXP_POLY[3]);

    // The scale is built as 2^(k - b) and the result multiplied by 2^b, with b = -1022
    // for k < -1000, b = 1 for k > 1000, b = 0 otherwise (masks, not blends).
    let low = kd < -128_000.0;
    let high = kd > 128_000.0;
    let adjust = (if low { 1022u64 << 52 } else { 0 }).wrapping_add(if high {
        (1u64 << 52).wrapping_neg()
    } else {
        0
    });
    let scale = f64::from_bits(sbits.wrapping_add(adjust));
    let factor = f64::from_bits((1023u64 << 52).wrapping_sub(adjust));
    let t = scale * tmp;
    let y = scale + t;
    // Subnormal results: y < 1 in the domain scaled by 2^1022. hi + lo = 1 + y + (error of
    // y), rounded once to the 2^-52 grid, which is the subnormal grid after scaling.
    let lo = (scale - y) + t;
    let hi = 1.0 + y;
    let lo = ((1.0 - hi) + y) + lo;
    let ysub = (hi + lo) - 1.0;
    // `y < lim` with lim = 0 outside the low range rather than `low && y < 1`: the test is
    // then always false there, however LLVM splits it (scalar wasm engines compile a float
    // select into a branch, which must stay predictable on random data).
    let lim = if low { 1.0 } else { 0.0 };
    let y = if y < lim { ysub } else { y };
    canonical(y * factor)
}

// ---------------------------------------------------------------------------------------
// log and log1p
// ---------------------------------------------------------------------------------------

/// `0x1.6p-1`: `z` is brought into [OFF, 2 OFF) = [0.6875, 1.375).
const LOG_OFF: u64 = 0x3fe6_0000_0000_0000;

/// The shared core of `log` and `log1p`: for the bits `ix` of a positive normal double
/// (or those made by `log_bits` for a subnormal) and its table row, returns `(hi, lo)` with
/// `hi + lo` the logarithm (`hi` the rounded sum of its two leading terms, `lo` small).
/// With `USE_X` and `f = 1`, `x` replaces the reduced argument `r` (for `log1p`; the
/// caller makes sure that the subinterval then has `invc = 1` and `k = 0`).
///
/// `x = 2^k z`, `z` in [0.6875, 1.375), its subinterval `i` (top 7 bits of `ix - OFF`) has
/// an 8-bit `invc ~ 1/z` and `log c = -log(invc)`. With `z = zh + zl` (26 + 27 bits),
/// `zh invc - 1` and `zl invc` are exact and so is their sum `r = z invc - 1`, because
/// `|r| < 2^-7` makes it fit in 53 bits. `log x = k ln2 + log c + log1p(r)`:
/// `w = k ln2_hi + logc_hi` is exact (both multiples of 2^-42), `w + r` is split exactly
/// by TwoSum, and the rest (`k ln2_lo + logc_lo + r^2 (-1/2 + r p(r))`, with the
/// polynomial off by 2^-65.8 relative to `r`) is a small correction: 0.5 ulp plus about
/// 0.01 ulp. The two subintervals next to 1 have `invc = 1` and `log c = 0`, so near
/// `x = 1` the result is `r + (-r^2/2 + ...)` with `r = x - 1` exact.
#[inline(always)]
fn log_core<const USE_X: bool>(ix: u64, f: f64, x: f64, row: [u64; 3]) -> (f64, f64) {
    let tmp = ix.wrapping_sub(LOG_OFF);
    // k + 2048 in the top 12 bits, then k as a double without an int-to-float conversion.
    let kbits = tmp.wrapping_add(2048 << 52) >> 52;
    let kd = f64::from_bits(0x4330_0000_0000_0000 | kbits) - (4503599627370496.0 + 2048.0);
    let iz = ix.wrapping_sub(tmp & (0xfff << 52));
    let z = f64::from_bits(iz);
    let invc = f64::from_bits(row[0]);
    let logc_hi = f64::from_bits(row[1]);
    let logc_lo = f64::from_bits(row[2]);
    let zh = split_hi(z);
    let zl = z - zh;
    let r = (zh * invc - 1.0) + zl * invc;
    // For log1p, r = x where f = 1 and the core's r where f = 0, as exact arithmetic
    // rather than a select (which LLVM would turn into computing everything twice).
    let r = if USE_X { x * f + r * (1.0 - f) } else { r };
    let w = kd * LN2_HI + logc_hi;
    // |w| >= |r| unless w = 0: |log c| > 2^-7.1 > |r| where invc != 1, |k ln2 + log c| >
    // 0.3 for k != 0.
    let (hi, e) = fast_two_sum(w, r);
    let r2 = r * r;
    let p = horner(&LOG_POLY, r);
    let lo = e + (kd * LN2_LO + logc_lo) + r2 * (-0.5 + r * p);
    (hi, lo)
}

/// The table row of the bits `ix` (see `log_core`).
#[inline(always)]
fn log_row(ix: u64) -> [u64; 3] {
    let i = ((ix.wrapping_sub(LOG_OFF) >> 45) & 127) as usize;
    [LOG_TAB[3 * i], LOG_TAB[3 * i + 1], LOG_TAB[3 * i + 2]]
}

/// The bits that `log` works on: those of `x`, or for a subnormal `x` those of `x * 2^52`
/// less 52 in the exponent field (which then wraps below zero: `log_core` reads the
/// exponent as a signed 12-bit number, so `k` comes out right).
#[inline(always)]
fn log_bits(x: f64) -> u64 {
    let xs = (x * 4503599627370496.0).to_bits().wrapping_sub(52 << 52); // 2^52
    if x < f64::MIN_POSITIVE {
        xs
    } else {
        x.to_bits()
    }
}

/// The `log` kernel, part one: the table row of `x`, and the bits to work on.
///
/// The bits travel with the row (rather than being recomputed by `log_finish`) because a
/// select between the bits of `x` and of `x * 2^52` in the arithmetic loop makes LLVM
/// compute the whole kernel twice and blend.
#[inline(always)]
fn log_entry(x: f64) -> [u64; 4] {
    let ix = log_bits(x);
    let [a, b, c] = log_row(ix);
    [a, b, c, ix]
}

/// The `log` kernel, part two: zeros, negatives, infinities and NaN are selected at the
/// end.
#[inline(always)]
fn log_finish(x: f64, row: &[u64; 4]) -> f64 {
    let (hi, lo) = log_core::<false>(row[3], 0.0, 0.0, [row[0], row[1], row[2]]);
    let y = hi + lo;
    // log(+-0) = -inf and log(+inf) = +inf are both (x - 1) * inf.
    let y = if x == 0.0 || x == f64::INFINITY {
        (x - 1.0) * f64::INFINITY
    } else {
        y
    };
    // Negative and NaN: the one NaN (the only way to a NaN result).
    if x >= 0.0 {
        y
    } else {
        f64::NAN
    }
}

/// The `log1p` kernel, part one: the table row of `1 + x`.
#[inline(always)]
fn log1p_entry(x: f64) -> [u64; 3] {
    log_row((1.0 + x).to_bits())
}

/// The `log1p` kernel, part two: `u = 1 + x` rounded, with its rounding error `e` (TwoSum), so
/// `1 + x = u + e` exactly and `log1p(x) = log(u) + log1p(e/u)`, the last term being
/// `q - q^2/2` with `q = e/u`, `|q| <= 2^-53`. For `|x| < 2^-8`, where that correction
/// could be as large as the result itself, `u` falls in a subinterval with `invc = 1`
/// and `k = 0`, and `r = x` is used directly instead (exact, no correction). `u` is never
/// subnormal (for `x >= -1` it is 0 or at least 2^-53), so the core needs no scaling.
#[inline(always)]
fn log1p_finish(x: f64, row: &[u64; 3]) -> f64 {
    let (u, e) = two_sum(1.0, x);
    let small = x > -0.00390625 && x < 0.00390625;
    let f = if small { 1.0 } else { 0.0 };
    let (hi, lo) = log_core::<true>(u.to_bits(), f, x, *row);
    let q = e / u;
    let corr = (q - 0.5 * q * q) * (1.0 - f);
    let y = hi + (lo + corr);
    // log1p(-1) = -inf and log1p(+inf) = +inf are both x * inf; +-0 keeps its sign.
    let y = if x == -1.0 || x == f64::INFINITY {
        x * f64::INFINITY
    } else {
        y
    };
    let y = if x == 0.0 { x } else { y };
    // Below -1 and NaN: the one NaN (the only way to a NaN result).
    if x >= -1.0 {
        y
    } else {
        f64::NAN
    }
}

// ---------------------------------------------------------------------------------------
// expm1
// ---------------------------------------------------------------------------------------

/// Clears the low 37 bits of the significand, leaving 16 significant bits: the cube of
/// such a number is exact (48 bits), and so is its product with a 5-bit constant.
const SPLIT16_MASK: u64 = !((1u64 << 37) - 1);

/// The `expm1` kernel.
///
/// `x` is clamped to [-50, 710] (beyond, the result is -1 or +inf anyway, and the
/// arithmetic below produces exactly that), `k = round(x /
/// ln2)`, `r = x - k ln2 = rh + rl` in double-double (`k ln2_hi` and `x - k ln2_hi` exact),
/// `|r| <= ln2/2`. `em = e^rh - 1 = rh + rh^2/2 + rh^3/6 + rh^4 p(rh)` is carried as a
/// double-double whose high part is the rounded sum of the three leading terms: `rh^2/2`
/// is split exactly (Dekker), and `rh^3/6` is `C6H x3h` (exact: `x3h` is the cube of the
/// leading 16 bits of `rh`, `C6H` is 1/6 to 5 bits) plus small corrections; only the
/// polynomial term (at most 0.2% of `em`, relative error 2^-63) and tiny corrections are
/// rounded. Then `e^x - 1 = (2^k - 1) + 2^k em` with `2^k - 1` exact by TwoSum and `2^k em`
/// exact by scaling, added by TwoSum and rounded once: 0.5 ulp plus about 0.01. For
/// `k = 1024` everything is done with `2^1023` and `1/2` and the result doubled (exact, or
/// the correct overflow to `+inf`).
#[inline(always)]
fn expm1_kernel(x: f64) -> f64 {
    // Clamp to [-50, 710] (one maxpd and one minpd; NaN stays NaN): below, the result
    // rounds to -1, above, the arithmetic overflows to +inf by itself.
    let xc = if -50.0 > x { -50.0 } else { x };
    let xc = if 710.0 < xc { 710.0 } else { xc };
    let kd0 = xc * INV_LN2 + SHIFT;
    let ki = kd0.to_bits();
    let kd = kd0 - SHIFT;
    let yv = xc - kd * LN2_HI;
    let pv = kd * LN2_LO;
    let (rh, rl) = fast_two_sum(yv, -pv);

    let big = kd > 1023.5;
    let k2: u64 = if big { 1 } else { 0 };
    // 2^(k - k2): the low 12 bits of ki are those of k (SHIFT's are zero).
    let t = f64::from_bits(ki.wrapping_add(1023).wrapping_sub(k2) << 52);
    let m = if big { 0.5 } else { 1.0 };
    let (ah, al) = two_sum(t, -m);

    // rh^2 / 2 = hh + hl, hh exact.
    let rhh = split_hi(rh);
    let rhl = rh - rhh;
    let hh = 0.5 * (rhh * rhh);
    let hl = rhh * rhl + 0.5 * (rhl * rhl);
    // rh^3 / 6 = C6H x3h (exact) + c3l.
    let r16 = f64::from_bits(rh.to_bits() & SPLIT16_MASK);
    let r16l = rh - r16;
    let r16sq = r16 * r16;
    let x3h = r16sq * r16;
    let x3l = r16l * (3.0 * (r16sq + r16 * r16l) + r16l * r16l);
    let c3h = EXPM1_C6H * x3h;
    let c3l = EXPM1_C6L * x3h + (1.0 / 6.0) * x3l;
    let r2 = rh * rh;
    let c4 = (r2 * r2) * horner(&EXPM1_POLY, rh);
    let (s1, e1) = fast_two_sum(rh, hh);
    let (sh, e2) = two_sum(s1, c3h);
    // e^(rh + rl) - 1 = em(rh) + rl e^rh, and e^rh = 1 + sh to far better than needed.
    let sl = e2 + (e1 + (hl + (c3l + (c4 + rl * (1.0 + sh)))));

    let bh = t * sh;
    let bl = t * sl;
    let (v, ve) = two_sum(ah, bh);
    let y = v + (ve + (al + bl));
    let y = y * (if big { 2.0 } else { 1.0 });
    let y = if x == 0.0 { x } else { y };
    canonical(y)
}

// ---------------------------------------------------------------------------------------
// erf
// ---------------------------------------------------------------------------------------

/// 2^-766 = 2^-1022 * 2^256: the smallest normal in the domain scaled by 2^256.
const ERF_SUB_MAGIC: f64 = f64::from_bits((1023 - 766) << 52);

/// The table point of `|x|`: `round(128 xc) + SHIFT`, `xc` being `|x|` clamped to [1/4, 6]
/// (NaN gives 1/4; the result is NaN anyway).
#[inline(always)]
fn erf_point(x: f64) -> f64 {
    let ax = f64::from_bits(x.to_bits() & !SIGN);
    let xc = if ax >= 0.25 { ax } else { 0.25 };
    let xc = if xc <= 6.0 { xc } else { 6.0 };
    xc * 128.0 + SHIFT
}

/// The `erf` kernel, part one: the table row of the point `r = i/128` nearest to `|x|`.
#[inline(always)]
fn erf_entry(x: f64) -> [u64; 3] {
    let i = (erf_point(x).to_bits() & 0x3ff) as usize;
    let idx = core::cmp::min(i.wrapping_sub(32), ERF_TAB.len() / 3 - 1);
    [ERF_TAB[3 * idx], ERF_TAB[3 * idx + 1], ERF_TAB[3 * idx + 2]]
}

/// The `erf` kernel, part two, on `|x|`, the sign put back at the end.
///
/// Small path, `|x| < 1/4`: `erf(x) = c x - (c/3) x^3 + x^5 p(x^2)`, `c = 2/sqrt(pi)`.
/// `c x = a1 + a2 + a3` where `a1 = xh c_hi` and `a2 = xl c_hi` are exact (26-bit
/// splits); `-(c/3) x^3 = -0.375 x3h + t3l` where `x3h`, the cube of the leading 16 bits
/// of `x`, and `-0.375 x3h` are exact; only `t3l` (0.3% of the cubic term), `a3`, the
/// polynomial term (0.04% of the result, relative error 2^-64.6) and the one addition of
/// the small terms to `-0.375 x3h` are rounded: 0.5 ulp plus about 0.02. Below 2^-900,
/// `x` is scaled by 2^256 so nothing underflows (the cubic and higher terms then vanish),
/// and a result below 2^-1022 is rounded directly to the subnormal grid by adding 2^-766
/// in the scaled domain.
///
/// Table path, `1/4 <= |x| < 6`: `r = i/128` nearest to `|x|`, `d = |x| - r` (exact,
/// `|d| <= 1/256`), `erf(r + d) = erf(r) + erf'(r) (d + a2 d^2 + ... + a7 d^7)` with
/// `a_k = (-1)^(k-1) H_(k-1)(r) / k!` (Hermite), truncation error below 2^-68 relative.
/// `erf(r)` is a double-double from the table and the correction, at most 1.6% of the
/// result, has its leading part `erf'(r) d` split exactly (Dekker) so that it is rounded
/// only once, when the small terms are added to it: 0.5 ulp plus about 0.02.
///
/// `|x| >= 6` gives exactly 1 (the true value is within 2^-56 of it).
#[inline(always)]
fn erf_finish(x: f64, row: &[u64; 3]) -> f64 {
    let sign = x.to_bits() & SIGN;
    let ax = f64::from_bits(x.to_bits() & !SIGN);

    // Small path.
    let tiny = ax < f64::from_bits((1023 - 900) << 52); // 2^-900
    let xs = ax
        * if tiny {
            f64::from_bits((1023 + 256) << 52)
        } else {
            1.0
        };
    // c x = a1 + a2 + a3, a1 and a2 exact.
    let xh = split_hi(xs);
    let xl = xs - xh;
    let a1 = xh * TWO_OVER_SQRT_PI_HI;
    let a2 = xl * TWO_OVER_SQRT_PI_HI;
    let a3 = xs * TWO_OVER_SQRT_PI_LO;
    // -(c/3) x^3 = t3h + t3l with t3h = -0.375 x3h exact (x3h: cube of 16 bits of x).
    let x16 = f64::from_bits(xs.to_bits() & SPLIT16_MASK);
    let x16l = xs - x16;
    let x16sq = x16 * x16;
    let x3h = x16sq * x16;
    let x3l = x16l * (3.0 * (x16sq + x16 * x16l) + x16l * x16l);
    let t3h = -0.375 * x3h;
    let t3l = ERF_C3L * x3h + (ERF_C3L - 0.375) * x3l;
    // x^5 p(x^2), at most 0.04% of the result.
    let u = xs * xs;
    let t5 = ((x3h + x3l) * u) * horner(&ERF_SMALL_POLY, u);
    let lo = t3h + (a2 + (a3 + (t3l + t5)));
    let (s, se) = fast_two_sum(a1, lo);
    let down = f64::from_bits((1023 - 256) << 52); // 2^-256
    let th = ERF_SUB_MAGIC + s;
    let tl = ((ERF_SUB_MAGIC - th) + s) + se;
    let ysub = ((th + tl) - ERF_SUB_MAGIC) * down;
    let ytiny = if s < ERF_SUB_MAGIC { ysub } else { s * down };
    let ysmall = if tiny { ytiny } else { s };

    // Table path.
    let kd0 = erf_point(x);
    let r = (kd0 - SHIFT) * (1.0 / 128.0);
    let d = ax - r;
    let erf_hi = f64::from_bits(row[0]);
    let erf_lo = f64::from_bits(row[1]);
    let scale = f64::from_bits(row[2]);
    let s2 = r * r;
    let a2 = -r;
    let a3 = (2.0 * s2 - 1.0) * (1.0 / 3.0);
    let a4 = r * (3.0 - 2.0 * s2) * (1.0 / 6.0);
    let a5 = ((4.0 * s2 - 12.0) * s2 + 3.0) * (1.0 / 30.0);
    let a6 = -r * ((4.0 * s2 - 20.0) * s2 + 15.0) * (1.0 / 90.0);
    let a7 = (((8.0 * s2 - 60.0) * s2 + 90.0) * s2 - 15.0) * (1.0 / 630.0);
    let q = d * (a2 + d * (a3 + d * (a4 + d * (a5 + d * (a6 + d * a7)))));
    // scale d = sd_h + sd_l with sd_h exact (26-bit halves), the rest small.
    let sh = split_hi(scale);
    let sl = scale - sh;
    let dh = split_hi(d);
    let dl = d - dh;
    let sd_h = sh * dh;
    let sd_l = sh * dl + sl * d;
    let ytab = erf_hi + (sd_h + (erf_lo + (sd_l + (sd_h + sd_l) * q)));

    let y = if ax < 0.25 { ysmall } else { ytab };
    let y = if ax >= 6.0 { 1.0 } else { y };
    canonical(f64::from_bits(y.to_bits() | sign))
}

// ---------------------------------------------------------------------------------------
// Tables and coefficients (generated with mpmath at 60 digits: minimax polynomials by
// Remez exchange, rounded to nearest; table entries rounded to nearest)
// ---------------------------------------------------------------------------------------

// ---- exp ----
/// `2^(j/128)` for `j` in `0..128`, as pairs `(tail, bits - (j << 45))`: the value is
/// `hi * (1 + tail)` with `hi = f64::from_bits(bits)`; subtracting `j << 45` lets the
/// caller add `n << 45` (with `n = 128 k + j`) to put `k` into the exponent.
#[rustfmt::skip]
static EXP_TAB: [u64; 256] = [
    0x0000000000000000, 0x3ff0000000000000, 0x3c9b3b4f1a88bf6e, 0x3feff63da9fb3335,
    0xbc7160139cd8dc5d, 0x3fefec9a3e778061, 0xbc905e7a108766d1, 0x3fefe315e86e7f85,
    0x3c8cd2523567f613, 0x3fefd9b0d3158574, 0xbc8bce8023f98efa, 0x3fefd06b29ddf6de,
    0x3c60f74e61e6c861, 0x3fefc74518759bc8, 0x3c90a3e45b33d399, 0x3fefbe3ecac6f383,
    0x3c979aa65d837b6d, 0x3fefb5586cf9890f, 0x3c8eb51a92fdeffc, 0x3fefac922b7247f7,
    0x3c3ebe3d702f9cd1, 0x3fefa3ec32d3d1a2, 0xbc6a033489906e0b, 0x3fef9b66affed31b,
    0xbc9556522a2fbd0e, 0x3fef9301d0125b51, 0xbc5080ef8c4eea55, 0x3fef8abdc06c31cc,
    0xbc91c923b9d5f416, 0x3fef829aaea92de0, 0x3c80d3e3e95c55af, 0x3fef7a98c8a58e51,
    0xbc801b15eaa59348, 0x3fef72b83c7d517b, 0xbc8f1ff055de323d, 0x3fef6af9388c8dea,
    0x3c8b898c3f1353bf, 0x3fef635beb6fcb75, 0xbc96d99c7611eb26, 0x3fef5be084045cd4,
    0x3c9aecf73e3a2f60, 0x3fef54873168b9aa, 0xbc8fe782cb86389d, 0x3fef4d5022fcd91d,
    0x3c8a6f4144a6c38d, 0x3fef463b88628cd6, 0x3c807a05b0e4047d, 0x3fef3f49917ddc96,
    0x3c968efde3a8a894, 0x3fef387a6e756238, 0x3c875e18f274487d, 0x3fef31ce4fb2a63f,
    0x3c80472b981fe7f2, 0x3fef2b4565e27cdd, 0xbc96b87b3f71085e, 0x3fef24dfe1f56381,
    0x3c82f7e16d09ab31, 0x3fef1e9df51fdee1, 0xbc3d219b1a6fbffa, 0x3fef187fd0dad990,
    0x3c8b3782720c0ab4, 0x3fef1285a6e4030b, 0x3c6e149289cecb8f, 0x3fef0cafa93e2f56,
    0x3c834d754db0abb6, 0x3fef06fe0a31b715, 0x3c864201e2ac744c, 0x3fef0170fc4cd831,
    0x3c8fdd395dd3f84a, 0x3feefc08b26416ff, 0xbc86a3803b8e5b04, 0x3feef6c55f929ff1,
    0xbc924aedcc4b5068, 0x3feef1a7373aa9cb, 0xbc9907f81b512d8e, 0x3feeecae6d05d866,
    0xbc71d1e83e9436d2, 0x3feee7db34e59ff7, 0xbc991919b3ce1b15, 0x3feee32dc313a8e5,
    0x3c859f48a72a4c6d, 0x3feedea64c123422, 0xbc9312607a28698a, 0x3feeda4504ac801c,
    0xbc58a78f4817895b, 0x3feed60a21f72e2a, 0xbc7c2c9b67499a1b, 0x3feed1f5d950a897,
    0x3c4363ed60c2ac11, 0x3feece086061892d, 0x3c9666093b0664ef, 0x3feeca41ed1d0057,
    0x3c6ecce1daa10379, 0x3feec6a2b5c13cd0, 0x3c93ff8e3f0f1230, 0x3feec32af0d7d3de,
    0x3c7690cebb7aafb0, 0x3feebfdad5362a27, 0x3c931dbdeb54e077, 0x3feebcb299fddd0d,
    0xbc8f94340071a38e, 0x3feeb9b2769d2ca7, 0xbc87deccdc93a349, 0x3feeb6daa2cf6642,
    0xbc78dec6bd0f385f, 0x3feeb42b569d4f82, 0xbc861246ec7b5cf6, 0x3feeb1a4ca5d920f,
    0x3c93350518fdd78e, 0x3feeaf4736b527da, 0x3c7b98b72f8a9b05, 0x3feead12d497c7fd,
    0x3c9063e1e21c5409, 0x3feeab07dd485429, 0x3c34c7855019c6ea, 0x3feea9268a5946b7,
    0x3c9432e62b64c035, 0x3feea76f15ad2148, 0xbc8ce44a6199769f, 0x3feea5e1b976dc09,
    0xbc8c33c53bef4da8, 0x3feea47eb03a5585, 0xbc845378892be9ae, 0x3feea34634ccc320,
    0xbc93cedd78565858, 0x3feea23882552225, 0x3c5710aa807e1964, 0x3feea155d44ca973,
    0xbc93b3efbf5e2228, 0x3feea09e667f3bcd, 0xbc6a12ad8734b982, 0x3feea012750bdabf,
    0xbc6367efb86da9ee, 0x3fee9fb23c651a2f, 0xbc80dc3d54e08851, 0x3fee9f7df9519484,
    0xbc781f647e5a3ecf, 0x3fee9f75e8ec5f74, 0xbc86ee4ac08b7db0, 0x3fee9f9a48a58174,
    0xbc8619321e55e68a, 0x3fee9feb564267c9, 0x3c909ccb5e09d4d3, 0x3feea0694fde5d3f,
    0xbc7b32dcb94da51d, 0x3feea11473eb0187, 0x3c94ecfd5467c06b, 0x3feea1ed0130c132,
    0x3c65ebe1abd66c55, 0x3feea2f336cf4e62, 0xbc88a1c52fb3cf42, 0x3feea427543e1a12,
    0xbc9369b6f13b3734, 0x3feea589994cce13, 0xbc805e843a19ff1e, 0x3feea71a4623c7ad,
    0xbc94d450d872576e, 0x3feea8d99b4492ed, 0x3c90ad675b0e8a00, 0x3feeaac7d98a6699,
    0x3c8db72fc1f0eab4, 0x3feeace5422aa0db, 0xbc65b6609cc5e7ff, 0x3feeaf3216b5448c,
    0x3c7bf68359f35f44, 0x3feeb1ae99157736, 0xbc93091fa71e3d83, 0x3feeb45b0b91ffc6,
    0xbc5da9b88b6c1e29, 0x3feeb737b0cdc5e5, 0xbc6c23f97c90b959, 0x3feeba44cbc8520f,
    0xbc92434322f4f9aa, 0x3feebd829fde4e50, 0xbc85ca6cd7668e4b, 0x3feec0f170ca07ba,
    0x3c71affc2b91ce27, 0x3feec49182a3f090, 0x3c6dd235e10a73bb, 0x3feec86319e32323,
    0xbc87c50422622263, 0x3feecc667b5de565, 0x3c8b1c86e3e231d5, 0x3feed09bec4a2d33,
    0xbc91bbd1d3bcbb15, 0x3feed503b23e255d, 0x3c90cc319cee31d2, 0x3feed99e1330b358,
    0x3c8469846e735ab3, 0x3feede6b5579fdbf, 0xbc82dfcd978e9db4, 0x3feee36bbfd3f37a,
    0x3c8c1a7792cb3387, 0x3feee89f995ad3ad, 0xbc907b8f4ad1d9fa, 0x3feeee07298db666,
    0xbc55c3d956dcaeba, 0x3feef3a2b84f15fb, 0xbc90a40e3da6f640, 0x3feef9728de5593a,
    0xbc68d6f438ad9334, 0x3feeff76f2fb5e47, 0xbc91eee26b588a35, 0x3fef05b030a1064a,
    0x3c74ffd70a5fddcd, 0x3fef0c1e904bc1d2, 0xbc91bdfbfa9298ac, 0x3fef12c25bd71e09,
    0x3c736eae30af0cb3, 0x3fef199bdd85529c, 0x3c8ee3325c9ffd94, 0x3fef20ab5fffd07a,
    0x3c84e08fd10959ac, 0x3fef27f12e57d14b, 0x3c63cdaf384e1a67, 0x3fef2f6d9406e7b5,
    0x3c676b2c6c921968, 0x3fef3720dcef9069, 0xbc808a1883ccb5d2, 0x3fef3f0b555dc3fa,
    0xbc8fad5d3ffffa6f, 0x3fef472d4a07897c, 0xbc900dae3875a949, 0x3fef4f87080d89f2,
    0x3c74a385a63d07a7, 0x3fef5818dcfba487, 0xbc82919e2040220f, 0x3fef60e316c98398,
    0x3c8e5a50d5c192ac, 0x3fef69e603db3285, 0x3c843a59ac016b4b, 0x3fef7321f301b460,
    0xbc82d52107b43e1f, 0x3fef7c97337b9b5f, 0xbc892ab93b470dc9, 0x3fef864614f5a129,
    0x3c74b604603a88d3, 0x3fef902ee78b3ff6, 0x3c83c5ec519d7271, 0x3fef9a51fbc74c83,
    0xbc8ff7128fd391f0, 0x3fefa4afa2a490da, 0xbc8dae98e223747d, 0x3fefaf482d8e67f1,
    0x3c8ec3bc41aa2008, 0x3fefba1bee615a27, 0x3c842b94c3a9eb32, 0x3fefc52b376bba97,
    0x3c8a64a931d185ee, 0x3fefd0765b6e4540, 0xbc8e37bae43be3ed, 0x3fefdbfdad9cbe14,
    0x3c77893b4d91cd9d, 0x3fefe7c1819e90d8, 0x3c5305c14160cc89, 0x3feff3c22b8f71f1,
];
/// `(e^r - 1 - r) / r^2 ~ c0 + c1 r + c2 r^2 + c3 r^3` on |r| <= ln2/256: abs error of `r^2 p(r)` 2^-65.4.
const EXP_POLY: [f64; 4] = [
    f64::from_bits(0x3fdffffffffffdbd), // 0.49999999999996786
    f64::from_bits(0x3fc555555555543c), // 0.16666666666665886
    f64::from_bits(0x3fa55555cf1ad2f4), // 0.04166668084272898
    f64::from_bits(0x3f811111679e764e), // 0.008333335852337555
];
/// 128 / ln 2.
const EXP_INV_LN2_N: f64 = f64::from_bits(0x40671547652b82fe);
/// -ln2/128, high part (35 significant bits: `n * hi` is exact for |n| < 2^18).
const EXP_NEG_LN2_HI_N: f64 = f64::from_bits(0xbf762e42fefc0000);
/// -ln2/128, low part.
const EXP_NEG_LN2_LO_N: f64 = f64::from_bits(0x3d3c610ca86c3899);
// ---- log ----
/// ln 2, high part: a multiple of 2^-42, so `k * hi` (|k| < 2^11) and `k * hi + logc_hi` are exact.
const LN2_HI: f64 = f64::from_bits(0x3fe62e42fefa3800);
/// ln 2 - LN2_HI.
const LN2_LO: f64 = f64::from_bits(0x3d2ef35793c76730);
/// For each of the 128 subintervals of `z` in [0x1.6p-1, 0x1.6p0) picked by the bits of
/// `z`: `(invc, logc_hi, logc_lo)` with `invc` an 8-bit approximation of `1/z` (so that
/// `z * invc - 1` is computed exactly), `logc_hi + logc_lo = -log(invc)` and `logc_hi` a
/// multiple of 2^-42. The two subintervals next to 1 have `invc = 1` (no cancellation).
#[rustfmt::skip]
static LOG_TAB: [u64; 384] = [
    0x3ff7400000000000, 0xbfd7eaf83b82b000, 0x3cee4da62d0c25ad, // i = 0, invc = 1.453125
    0x3ff7200000000000, 0xbfd792a55fdd4000, 0xbd3e89f057691fea, // i = 1, invc = 1.4453125
    0x3ff7000000000000, 0xbfd739d7f6bbd000, 0xbcba7389314feb50, // i = 2, invc = 1.4375
    0x3ff6e00000000000, 0xbfd6e08eaa2ba000, 0xbd1e38c139318d71, // i = 3, invc = 1.4296875
    0x3ff6c00000000000, 0xbfd686c81e9b1000, 0xbd32bb110af84054, // i = 4, invc = 1.421875
    0x3ff6a00000000000, 0xbfd62c82f2b9c000, 0xbd3e54bdbd7c8a98, // i = 5, invc = 1.4140625
    0x3ff6800000000000, 0xbfd5d1bdbf581000, 0x3d38d6bdc9c7c238, // i = 6, invc = 1.40625
    0x3ff6600000000000, 0xbfd5767717456000, 0x3d364ead9524d7ca, // i = 7, invc = 1.3984375
    0x3ff6400000000000, 0xbfd51aad872e0000, 0x3d3f4bd8db0a7cc1, // i = 8, invc = 1.390625
    0x3ff6200000000000, 0xbfd4be5f95778000, 0x3d3d7c92cd9ad824, // i = 9, invc = 1.3828125
    0x3ff6000000000000, 0xbfd4618bc21c6000, 0x3d13d82f484c84cc, // i = 10, invc = 1.375
    0x3ff5e00000000000, 0xbfd404308686a000, 0xbd3f8ef43049f7d3, // i = 11, invc = 1.3671875
    0x3ff5c00000000000, 0xbfd3a64c55694000, 0xbd37a71cbcd735d0, // i = 12, invc = 1.359375
    0x3ff5a00000000000, 0xbfd347dd9a988000, 0x3d25594dd4c58092, // i = 13, invc = 1.3515625
    0x3ff5800000000000, 0xbfd2e8e2bae12000, 0x3d267b1e99b72bd8, // i = 14, invc = 1.34375
    0x3ff5600000000000, 0xbfd2895a13de8000, 0xbd3a8d7ad24c13f0, // i = 15, invc = 1.3359375
    0x3ff5400000000000, 0xbfd22941fbcf8000, 0x3d3a6976f5eb0963, // i = 16, invc = 1.328125
    0x3ff5200000000000, 0xbfd1c898c169a000, 0x3d381410e5c62aff, // i = 17, invc = 1.3203125
    0x3ff5000000000000, 0xbfd1675cababa000, 0xbd38380e731f55c4, // i = 18, invc = 1.3125
    0x3ff5000000000000, 0xbfd1675cababa000, 0xbd38380e731f55c4, // i = 19, invc = 1.3125
    0x3ff4e00000000000, 0xbfd1058bf9ae5000, 0x3d34ab9d817d52cd, // i = 20, invc = 1.3046875
    0x3ff4c00000000000, 0xbfd0a324e2739000, 0xbd0c6bee7ef4030e, // i = 21, invc = 1.296875
    0x3ff4a00000000000, 0xbfd0402594b4d000, 0xbcf036b89ef42d7f, // i = 22, invc = 1.2890625
    0x3ff4800000000000, 0xbfcfb9186d5e4000, 0x3d0d572aab993c87, // i = 23, invc = 1.28125
    0x3ff4600000000000, 0xbfcef0adcbdc6000, 0x3d2b26b79c86af24, // i = 24, invc = 1.2734375
    0x3ff4600000000000, 0xbfcef0adcbdc6000, 0x3d2b26b79c86af24, // i = 25, invc = 1.2734375
    0x3ff4400000000000, 0xbfce27076e2b0000, 0x3d3a342c2af0003c, // i = 26, invc = 1.265625
    0x3ff4200000000000, 0xbfcd5c216b4fc000, 0x3d21ba91bbca681b, // i = 27, invc = 1.2578125
    0x3ff4000000000000, 0xbfcc8ff7c79aa000, 0x3d27794f689f8434, // i = 28, invc = 1.25
    0x3ff3e00000000000, 0xbfcbc286742d8000, 0xbd39ac53f39d121c, // i = 29, invc = 1.2421875
    0x3ff3e00000000000, 0xbfcbc286742d8000, 0xbd39ac53f39d121c, // i = 30, invc = 1.2421875
    0x3ff3c00000000000, 0xbfcaf3c94e80c000, 0x3cba4e633fcd9066, // i = 31, invc = 1.234375
    0x3ff3a00000000000, 0xbfca23bc1fe2c000, 0x3d3539cd91dc9f0b, // i = 32, invc = 1.2265625
    0x3ff3800000000000, 0xbfc9525a9cf46000, 0x3d3297137d9f158f, // i = 33, invc = 1.21875
    0x3ff3800000000000, 0xbfc9525a9cf46000, 0x3d3297137d9f158f, // i = 34, invc = 1.21875
    0x3ff3600000000000, 0xbfc87fa06520c000, 0xbd322120401202fc, // i = 35, invc = 1.2109375
    0x3ff3400000000000, 0xbfc7ab890210e000, 0x3d2bdb9072534a58, // i = 36, invc = 1.203125
    0x3ff3200000000000, 0xbfc6d60fe719e000, 0x3d3bc6e557134767, // i = 37, invc = 1.1953125
    0x3ff3200000000000, 0xbfc6d60fe719e000, 0x3d3bc6e557134767, // i = 38, invc = 1.1953125
    0x3ff3000000000000, 0xbfc5ff3070a7a000, 0x3d38586f183bebf2, // i = 39, invc = 1.1875
    0x3ff2e00000000000, 0xbfc526e5e3a1c000, 0x3d3790ba37fc5238, // i = 40, invc = 1.1796875
    0x3ff2e00000000000, 0xbfc526e5e3a1c000, 0x3d3790ba37fc5238, // i = 41, invc = 1.1796875
    0x3ff2c00000000000, 0xbfc44d2b6ccb8000, 0x3d170cc16135783c, // i = 42, invc = 1.171875
    0x3ff2a00000000000, 0xbfc371fc201e8000, 0xbd3ee8779b2d8abc, // i = 43, invc = 1.1640625
    0x3ff2a00000000000, 0xbfc371fc201e8000, 0xbd3ee8779b2d8abc, // i = 44, invc = 1.1640625
    0x3ff2800000000000, 0xbfc29552f8200000, 0x3d35b967f4471dfc, // i = 45, invc = 1.15625
    0x3ff2600000000000, 0xbfc1b72ad52f6000, 0xbd2e80a41811a396, // i = 46, invc = 1.1484375
    0x3ff2600000000000, 0xbfc1b72ad52f6000, 0xbd2e80a41811a396, // i = 47, invc = 1.1484375
    0x3ff2400000000000, 0xbfc0d77e7cd08000, 0xbd3cb2cd2ee2f482, // i = 48, invc = 1.140625
    0x3ff2200000000000, 0xbfbfec9131dc0000, 0x3d354555d1ae6607, // i = 49, invc = 1.1328125
    0x3ff2200000000000, 0xbfbfec9131dc0000, 0x3d354555d1ae6607, // i = 50, invc = 1.1328125
    0x3ff2000000000000, 0xbfbe27076e2b0000, 0x3d2a342c2af0003c, // i = 51, invc = 1.125
    0x3ff1e00000000000, 0xbfbc5e548f5bc000, 0xbd1d0c57585fbe06, // i = 52, invc = 1.1171875
    0x3ff1e00000000000, 0xbfbc5e548f5bc000, 0xbd1d0c57585fbe06, // i = 53, invc = 1.1171875
    0x3ff1c00000000000, 0xbfba926d3a4ac000, 0xbd3563650bd22a9c, // i = 54, invc = 1.109375
    0x3ff1c00000000000, 0xbfba926d3a4ac000, 0xbd3563650bd22a9c, // i = 55, invc = 1.109375
    0x3ff1a00000000000, 0xbfb8c345d6318000, 0xbd3b20f5acb42a66, // i = 56, invc = 1.1015625
    0x3ff1800000000000, 0xbfb6f0d28ae58000, 0x3d34b4641b664613, // i = 57, invc = 1.09375
    0x3ff1800000000000, 0xbfb6f0d28ae58000, 0x3d34b4641b664613, // i = 58, invc = 1.09375
    0x3ff1600000000000, 0xbfb51b073f060000, 0xbd383f69278e686a, // i = 59, invc = 1.0859375
    0x3ff1600000000000, 0xbfb51b073f060000, 0xbd383f69278e686a, // i = 60, invc = 1.0859375
    0x3ff1400000000000, 0xbfb341d7961bc000, 0xbd31d09299837610, // i = 61, invc = 1.078125
    0x3ff1200000000000, 0xbfb16536eea38000, 0x3d147c5e768fa309, // i = 62, invc = 1.0703125
    0x3ff1200000000000, 0xbfb16536eea38000, 0x3d147c5e768fa309, // i = 63, invc = 1.0703125
    0x3ff1000000000000, 0xbfaf0a30c0118000, 0x3d2d599e83368e91, // i = 64, invc = 1.0625
    0x3ff1000000000000, 0xbfaf0a30c0118000, 0x3d2d599e83368e91, // i = 65, invc = 1.0625
    0x3ff0e00000000000, 0xbfab42dd71198000, 0x3d1c827ae5d6704c, // i = 66, invc = 1.0546875
    0x3ff0e00000000000, 0xbfab42dd71198000, 0x3d1c827ae5d6704c, // i = 67, invc = 1.0546875
    0x3ff0c00000000000, 0xbfa77458f6330000, 0x3d3181dce586af09, // i = 68, invc = 1.046875
    0x3ff0a00000000000, 0xbfa39e87b9fe8000, 0xbd3eafd480ad9015, // i = 69, invc = 1.0390625
    0x3ff0a00000000000, 0xbfa39e87b9fe8000, 0xbd3eafd480ad9015, // i = 70, invc = 1.0390625
    0x3ff0800000000000, 0xbf9f829b0e780000, 0xbd2980267c7e09e4, // i = 71, invc = 1.03125
    0x3ff0800000000000, 0xbf9f829b0e780000, 0xbd2980267c7e09e4, // i = 72, invc = 1.03125
    0x3ff0600000000000, 0xbf97b91b07d60000, 0x3d33b955b602ace4, // i = 73, invc = 1.0234375
    0x3ff0600000000000, 0xbf97b91b07d60000, 0x3d33b955b602ace4, // i = 74, invc = 1.0234375
    0x3ff0400000000000, 0xbf8fc0a8b0fc0000, 0xbcdf1e7cf6d3a69c, // i = 75, invc = 1.015625
    0x3ff0400000000000, 0xbf8fc0a8b0fc0000, 0xbcdf1e7cf6d3a69c, // i = 76, invc = 1.015625
    0x3ff0200000000000, 0xbf7fe02a6b100000, 0xbd19e23f0dda40e4, // i = 77, invc = 1.0078125
    0x3ff0200000000000, 0xbf7fe02a6b100000, 0xbd19e23f0dda40e4, // i = 78, invc = 1.0078125
    0x3ff0000000000000, 0x0000000000000000, 0x0000000000000000, // i = 79, invc = 1.0
    0x3ff0000000000000, 0x0000000000000000, 0x0000000000000000, // i = 80, invc = 1.0
    0x3fefa00000000000, 0x3f882448a3880000, 0x3d34554412c584e0, // i = 81, invc = 0.98828125
    0x3fef600000000000, 0x3f9432a925980000, 0x3d098139928637fe, // i = 82, invc = 0.98046875
    0x3fef200000000000, 0x3f9c63d2ec150000, 0xbd35439ce030a687, // i = 83, invc = 0.97265625
    0x3feee00000000000, 0x3fa252f32f8d0000, 0x3d283e9ae021b67b, // i = 84, invc = 0.96484375
    0x3feea00000000000, 0x3fa67c94f2d48000, 0x3d3dac20827cca0c, // i = 85, invc = 0.95703125
    0x3fee800000000000, 0x3fa894aa149f8000, 0x3d39a19a8be97661, // i = 86, invc = 0.953125
    0x3fee400000000000, 0x3faccb73cddd8000, 0x3d3965c36e09f5fe, // i = 87, invc = 0.9453125
    0x3fee000000000000, 0x3fb08598b59e4000, 0xbd17e5dd7009902c, // i = 88, invc = 0.9375
    0x3fedc00000000000, 0x3fb2aa04a4470000, 0x3d37a48ba8b1cb41, // i = 89, invc = 0.9296875
    0x3feda00000000000, 0x3fb3bdf5a7d20000, 0xbd319bd0ad125895, // i = 90, invc = 0.92578125
    0x3fed600000000000, 0x3fb5e95a4d978000, 0x3d31cb7ce1d17171, // i = 91, invc = 0.91796875
    0x3fed200000000000, 0x3fb8197e2f410000, 0xbd3c0fe460d20041, // i = 92, invc = 0.91015625
    0x3fed000000000000, 0x3fb9335e5d594000, 0x3d23115c3abd47da, // i = 93, invc = 0.90625
    0x3fecc00000000000, 0x3fbb6ac88dad4000, 0x3d3b1bdff50225c7, // i = 94, invc = 0.8984375
    0x3fec800000000000, 0x3fbda72763844000, 0x3d1a89401fa71733, // i = 95, invc = 0.890625
    0x3fec600000000000, 0x3fbec739830a0000, 0x3d311fcba80cdd10, // i = 96, invc = 0.88671875
    0x3fec200000000000, 0x3fc08598b59e4000, 0xbd27e5dd7009902c, // i = 97, invc = 0.87890625
    0x3fec000000000000, 0x3fc1178e8227e000, 0x3d21ef78ce2d07f2, // i = 98, invc = 0.875
    0x3febc00000000000, 0x3fc23d712a49c000, 0x3d100d238fd3df5c, // i = 99, invc = 0.8671875
    0x3feba00000000000, 0x3fc2d1610c868000, 0x3d039d6ccb81b4a1, // i = 100, invc = 0.86328125
    0x3feb600000000000, 0x3fc3fb45a5992000, 0x3d319713c0cae559, // i = 101, invc = 0.85546875
    0x3feb400000000000, 0x3fc4913d8333c000, 0xbd353e43558124c4, // i = 102, invc = 0.8515625
    0x3feb000000000000, 0x3fc5bf406b544000, 0xbd127023eb68981c, // i = 103, invc = 0.84375
    0x3feae00000000000, 0x3fc6574ebe8c2000, 0xbd398c1d34f0f462, // i = 104, invc = 0.83984375
    0x3feaa00000000000, 0x3fc7898d85444000, 0x3d38e67be3dbaf3f, // i = 105, invc = 0.83203125
    0x3fea800000000000, 0x3fc823c16551a000, 0x3d1e0ddb9a631e83, // i = 106, invc = 0.828125
    0x3fea600000000000, 0x3fc8beafeb390000, 0xbd073d54aae92cd1, // i = 107, invc = 0.82421875
    0x3fea200000000000, 0x3fc9f6c40708a000, 0xbd3337d94bcd3f43, // i = 108, invc = 0.81640625
    0x3fea000000000000, 0x3fca93ed3c8ae000, 0xbd28724350562169, // i = 109, invc = 0.8125
    0x3fe9e00000000000, 0x3fcb31d8575bc000, 0x3d3c794e562a63cb, // i = 110, invc = 0.80859375
    0x3fe9a00000000000, 0x3fcc6ffbc6f00000, 0x3d3ee138d3a69d43, // i = 111, invc = 0.80078125
    0x3fe9800000000000, 0x3fcd1037f2656000, 0xbd084a7e75b6f6e4, // i = 112, invc = 0.796875
    0x3fe9600000000000, 0x3fcdb13db0d48000, 0x3d32806a847527e6, // i = 113, invc = 0.79296875
    0x3fe9400000000000, 0x3fce530effe72000, 0xbd3fdbdbb13f7c18, // i = 114, invc = 0.7890625
    0x3fe9000000000000, 0x3fcf991c6cb3c000, 0xbd390d04cd7cc834, // i = 115, invc = 0.78125
    0x3fe8e00000000000, 0x3fd01eae5626c000, 0x3d3a43dcfade85ae, // i = 116, invc = 0.77734375
    0x3fe8c00000000000, 0x3fd07138604d6000, 0xbd3e76324e912b17, // i = 117, invc = 0.7734375
    0x3fe8a00000000000, 0x3fd0c42d67616000, 0x3d27188b163ceae9, // i = 118, invc = 0.76953125
    0x3fe8800000000000, 0x3fd1178e8227e000, 0x3d31ef78ce2d07f2, // i = 119, invc = 0.765625
    0x3fe8400000000000, 0x3fd1bf99635a7000, 0xbd31ac89575c2125, // i = 120, invc = 0.7578125
    0x3fe8200000000000, 0x3fd214456d0ec000, 0xbd3caf0428b728a3, // i = 121, invc = 0.75390625
    0x3fe8000000000000, 0x3fd269621134e000, 0xbd31b61f10522625, // i = 122, invc = 0.75
    0x3fe7e00000000000, 0x3fd2bef07cdc9000, 0x3d2a9cfa4a5004f4, // i = 123, invc = 0.74609375
    0x3fe7c00000000000, 0x3fd314f1e1d36000, 0xbd28e27ad3213cb8, // i = 124, invc = 0.7421875
    0x3fe7a00000000000, 0x3fd36b6776be1000, 0x3d116ecdb0f177c8, // i = 125, invc = 0.73828125
    0x3fe7800000000000, 0x3fd3c25277333000, 0x3d183b54b606bd5c, // i = 126, invc = 0.734375
    0x3fe7600000000000, 0x3fd419b423d5f000, 0xbd3ce379226de3ec, // i = 127, invc = 0.73046875
];
/// `(log1p(r) - r + r^2/2) / r^3 ~ c0 + ... + c5 r^5` on |r| <= 2^-7.000: error of `r^3 p(r)` relative to `r` 2^-65.8.
const LOG_POLY: [f64; 6] = [
    f64::from_bits(0x3fd55555555555a9), // 0.333333333333338
    f64::from_bits(0xbfd00000000000a7), // -0.25000000000000927
    f64::from_bits(0x3fc99999989c87eb), // 0.19999999953967004
    f64::from_bits(0xbfc5555553f21fbe), // -0.16666666602054464
    f64::from_bits(0x3fc24991ccfa5f6f), // 0.14287016400043792
    f64::from_bits(0xbfc000772d6d869a), // -0.12501420705944072
];
// ---- expm1 ----
/// 1 / ln 2.
const INV_LN2: f64 = f64::from_bits(0x3ff71547652b82fe);
// ---- erf ----
/// `(e^r - 1 - r - r^2/2 - r^3/6) / r^4 ~ c0 + ... + c9 r^9` on |r| <= ln2/2: error of `r^4 p(r)` relative to `e^r - 1` 2^-63.0.
const EXPM1_POLY: [f64; 10] = [
    f64::from_bits(0x3fa5555555555557), // 0.04166666666666668
    f64::from_bits(0x3f81111111111114), // 0.008333333333333338
    f64::from_bits(0x3f56c16c16c154ac), // 0.001388888888887589
    f64::from_bits(0x3f2a01a01a01619f), // 0.00019841269841226487
    f64::from_bits(0x3efa01a01ac1e073), // 2.480158734427568e-05
    f64::from_bits(0x3ec71de3a6f15ce9), // 2.7557319337946065e-06
    f64::from_bits(0x3e927e4cec1e2e64), // 2.7557255687850756e-07
    f64::from_bits(0x3e5ae63c73a64064), // 2.5051981136748892e-08
    f64::from_bits(0x3e21f8821e822fd8), // 2.092068952162397e-09
    f64::from_bits(0x3de626e93dce8f1d), // 1.6117698747132212e-10
];
/// 1/6 to 5 bits (21/128): `C6H * x3h` is exact for a 48-bit `x3h`.
const EXPM1_C6H: f64 = 0.1640625;
/// 1/6 - EXPM1_C6H.
const EXPM1_C6L: f64 = f64::from_bits(0x3f65555555555555);
/// `(erf(x) - c x + (c/3) x^3) / x^5 ~ c0 + c1 u + ... + c5 u^5`, `u = x^2 <= 1/16`, `c = 2/sqrt(pi)`: error of `x^5 p(u)` relative to `erf(x)` 2^-64.6.
const ERF_SMALL_POLY: [f64; 6] = [
    f64::from_bits(0x3fbce2f21a042b31), // 0.1128379167095488
    f64::from_bits(0xbf9b82ce31263273), // -0.026866170644597575
    f64::from_bits(0x3f7565bccdee3b18), // 0.005223977582217619
    f64::from_bits(0xbf4c02d78ef7529e), // -0.0008548309833097017
    f64::from_bits(0x3f1f97c6c8a6e57b), // 0.00012051726131447574
    f64::from_bits(0xbeee7f07f4e756a7), // -1.4541728572330213e-05
];
/// The x^3 coefficient of erf, -2/(3 sqrt(pi)) = -0.375 + ERF_C3L: `-0.375 * x3h` is exact.
const ERF_C3L: f64 = f64::from_bits(0xbf52746b0379e6c2);
/// 2/sqrt(pi), high part (26 significant bits: `xh * hi` exact for a 26-bit `xh`).
const TWO_OVER_SQRT_PI_HI: f64 = f64::from_bits(0x3ff20dd750000000);
/// 2/sqrt(pi) - TWO_OVER_SQRT_PI_HI.
const TWO_OVER_SQRT_PI_LO: f64 = f64::from_bits(0x3e10a6db446b8ea4);
/// `(erf_hi, erf_lo, scale)` at `r = i/128` for `i` in `32..=768`: `erf_hi + erf_lo = erf(r)`
/// and `scale = 2/sqrt(pi) exp(-r^2) = erf'(r)`, each rounded to nearest.
#[rustfmt::skip]
static ERF_TAB: [u64; 2211] = [
    0x3fd1af54e232d609, 0xbc7bee921fa4172b, 0x3ff0f5d1602f7e41, // r = 32/128
    0x3fd236bef825d9a2, 0xbc69498e598cb61f, 0x3ff0e4a073dc1b91, // r = 33/128
    0x3fd2bd9db0f7827f, 0xbc38efaa1b53616f, 0x3ff0d2fa5a70c168, // r = 34/128
    0x3fd343ed6989b7d9, 0x3c7ef66b0a59aee5, 0x3ff0c0e0a8223359, // r = 35/128
    0x3fd3c9aa8b84beda, 0x3c538e845397242d, 0x3ff0ae54fa490723, // r = 36/128
    0x3fd44ed18d9f6462, 0xbc7b70d4bd20fb30, 0x3ff09b58f724416b, // r = 37/128
    0x3fd4d35ef3e5372e, 0x3c47de8a637a1e48, 0x3ff087ee4d9ad247, // r = 38/128
    0x3fd5574f4ffac98e, 0x3c7de47ab06308dc, 0x3ff07416b4fbfe7c, // r = 39/128
    0x3fd5da9f415ff23f, 0xbc4a72e51e19194b, 0x3ff05fd3ecbec298, // r = 40/128
    0x3fd65d4b75b00471, 0x3c7ed725e7a131ad, 0x3ff04b27bc403d30, // r = 41/128
    0x3fd6df50a8dff772, 0xbc67db7addcf3bf3, 0x3ff03613f2812daf, // r = 42/128
    0x3fd760aba57a76bf, 0x3c692ba783bfb6a8, 0x3ff0209a65e29545, // r = 43/128
    0x3fd7e15944d9d3e4, 0xbc695fdc3865d9b7, 0x3ff00abcf3e187a9, // r = 44/128
    0x3fd861566f5fd3c0, 0xbc7c0547a63dbaec, 0x3fefe8fb01a47307, // r = 45/128
    0x3fd8e0a01cab516b, 0x3c4365c01309e3ee, 0x3fefbbbbef34b4b2, // r = 46/128
    0x3fd95f3353cbb146, 0x3c797f6cdb692073, 0x3fef8dc092d58ff8, // r = 47/128
    0x3fd9dd0d2b721f39, 0xbc71671c021d14c4, 0x3fef5f0cdaf15313, // r = 48/128
    0x3fda5a2aca209394, 0x3c7c60a2661b73e3, 0x3fef2fa4c16c0019, // r = 49/128
    0x3fdad68966569a87, 0xbc7be29b0c63c263, 0x3feeff8c4b1375db, // r = 50/128
    0x3fdb522646bbda68, 0xbc6ae621edd24e20, 0x3feecec7870ebca8, // r = 51/128
    0x3fdbccfec24855b8, 0xbc747292aeeaa2fa, 0x3fee9d5a8e4c934e, // r = 52/128
    0x3fdc4710406a65fc, 0xbc77738d13e27f16, 0x3fee6b4982f158b9, // r = 53/128
    0x3fdcc058392a6d2d, 0xbc76b16ede97cbec, 0x3fee38988fc46e72, // r = 54/128
    0x3fdd38d4354c3bd0, 0xbc3c34b412ff8f72, 0x3fee054be79d3042, // r = 55/128
    0x3fddb081ce6e2a48, 0xbc77ff0a3296d9cc, 0x3fedd167c4cf9d2a, // r = 56/128
    0x3fde275eaf25e458, 0x3c479829f5a06b4a, 0x3fed9cf06898cdaf, // r = 57/128
    0x3fde9d68931ae650, 0x3c6d9e2ba90cddd7, 0x3fed67ea1a8b5368, // r = 58/128
    0x3fdf129d471eabb1, 0xbc64a071ba88ebc8, 0x3fed325927fb9d89, // r = 59/128
    0x3fdf86faa9428f9d, 0x3c799988b110a612, 0x3fecfc41e36c7df9, // r = 60/128
    0x3fdffa7ea8eb5fd0, 0x3c7f81e285989a8c, 0x3fecc5a8a3fbea40, // r = 61/128
    0x3fe03693a371519c, 0x3c8193943b0da1c7, 0x3fec8e91c4d01368, // r = 62/128
    0x3fe06f794ab2cae7, 0x3c88f4cd1d8be8ec, 0x3fec5701a484ef9d, // r = 63/128
    0x3fe0a7ef5c18edd2, 0x3c75e809f1a31a28, 0x3fec1efca49a5011, // r = 64/128
    0x3fe0dff4f247f6c6, 0xbc841b2356b32c45, 0x3febe68728e29d5e, // r = 65/128
    0x3fe1178930ada115, 0xbc791f8f313b2165, 0x3febada596f25436, // r = 66/128
    0x3fe14eab43841b55, 0xbc8c9874200616dd, 0x3feb745c55905bf8, // r = 67/128
    0x3fe1855a5fd3dd50, 0x3c88f68268624501, 0x3feb3aafcc27502e, // r = 68/128
    0x3fe1bb95c3746199, 0x3c654b3371a096d7, 0x3feb00a46237d5be, // r = 69/128
    0x3fe1f15cb50bc4de, 0xbc62a28c09752a57, 0x3feac63e7ecc1411, // r = 70/128
    0x3fe226ae840d4d70, 0x3c6fc0a28c0228aa, 0x3fea8b8287ec6a09, // r = 71/128
    0x3fe25b8a88b6dd7f, 0x3c89534a3b5bd215, 0x3fea5074e2157620, // r = 72/128
    0x3fe28ff0240d52cd, 0x3c748e777b61a2f2, 0x3fea1519efaf889e, // r = 73/128
    0x3fe2c3debfd7d6c1, 0xbc6ce9e980b5af65, 0x3fe9d97610879642, // r = 74/128
    0x3fe2f755ce9a21f4, 0x3c8fdde70cce23e8, 0x3fe99d8da149c13f, // r = 75/128
    0x3fe32a54cb8db67b, 0xbc696263537d4d65, 0x3fe96164fafd8de3, // r = 76/128
    0x3fe35cdb3a9a144d, 0xbc759b2dffba8b53, 0x3fe925007283d7aa, // r = 77/128
    0x3fe38ee8a84beb71, 0x3c77a10cef07bb68, 0x3fe8e86458169af8, // r = 78/128
    0x3fe3c07ca9cb4f9e, 0xbc7285e0f405a0dc, 0x3fe8ab94f6caa71d, // r = 79/128
    0x3fe3f196dcd0f135, 0xbc7f25f4f6fdf70b, 0x3fe86e9694134b9e, // r = 80/128
    0x3fe42236e79a5fa6, 0x3c73b438e7d4f95b, 0x3fe8316d6f48133d, // r = 81/128
    0x3fe4525c78dd5966, 0xbc85a1cdfbe73ccc, 0x3fe7f41dc12c9e89, // r = 82/128
    0x3fe4820747ba2dc2, 0x3c7d54603b00da58, 0x3fe7b6abbb7aaf19, // r = 83/128
    0x3fe4b13713ad3513, 0x3c6e941d89557082, 0x3fe7791b886e7403, // r = 84/128
    0x3fe4dfeba47f63cc, 0x3c83403c3a976b11, 0x3fe73b714a552763, // r = 85/128
    0x3fe50e24ca35fd2c, 0xbc81a33759930cef, 0x3fe6fdb11b1e0c34, // r = 86/128
    0x3fe53be25d016a4f, 0xbc81632f6d34a6d8, 0x3fe6bfdf0beddaf5, // r = 87/128
    0x3fe569243d2b3a9b, 0x3c78eef7012e8df5, 0x3fe681ff24b4ab04, // r = 88/128
    0x3fe595ea53035283, 0x3c7063201c0b4de3, 0x3fe6441563c665d4, // r = 89/128
    0x3fe5c2348ecc4dc3, 0xbc448c279c52cf77, 0x3fe60625bd75d07b, // r = 90/128
    0x3fe5ee02e8a71a53, 0x3c850c93cefc7693, 0x3fe5c8341bb23767, // r = 91/128
    0x3fe61955607dd15d, 0x3c898fddd4f54897, 0x3fe58a445da7c74c, // r = 92/128
    0x3fe6442bfdedd397, 0x3c892342b23b14da, 0x3fe54c5a57629db0, // r = 93/128
    0x3fe66e86d0312e82, 0xbc84dc066acffa37, 0x3fe50e79d1749ac9, // r = 94/128
    0x3fe69865ee075011, 0xbc8e6695e922ca5f, 0x3fe4d0a6889dfd9f, // r = 95/128
    0x3fe6c1c9759d0e5f, 0x3c8b1432f2cbc455, 0x3fe492e42d78d2c5, // r = 96/128
    0x3fe6eab18c74091b, 0xbc86c38d5fdc2aef, 0x3fe4553664273d24, // r = 97/128
    0x3fe7131e5f496a5a, 0x3c8a197c13b2f9c0, 0x3fe417a0c4049fd0, // r = 98/128
    0x3fe73b1021fc0cb8, 0xbc7a638b0bcd09b2, 0x3fe3da26d759aef5, // r = 99/128
    0x3fe762870f720c6f, 0x3c8118a1b821cf7c, 0x3fe39ccc1b136d5a, // r = 100/128
    0x3fe78983697dc96f, 0xbc74a8401a89640e, 0x3fe35f93fe7d1b3d, // r = 101/128
    0x3fe7b00578c26037, 0xbc831713adf981d5, 0x3fe32281e2fd1a92, // r = 102/128
    0x3fe7d60d8c979f7b, 0xbc89f46e9417b2f9, 0x3fe2e5991bd4cbfc, // r = 103/128
    0x3fe7fb9bfaed8078, 0x3c766cf14bcad032, 0x3fe2a8dcede3673b, // r = 104/128
    0x3fe820b1202f27fb, 0x3c87911bad9f5bb2, 0x3fe26c508f6bd0ff, // r = 105/128
    0x3fe8454d5f25760d, 0xbc5a8630743d331d, 0x3fe22ff727dd6f7b, // r = 106/128
    0x3fe8697120d92a4a, 0xbc896756848ba4f1, 0x3fe1f3d3cf9ffe5a, // r = 107/128
    0x3fe88d1cd474a2e0, 0x3c86f57a1a45df78, 0x3fe1b7e98fe26217, // r = 108/128
    0x3fe8b050ef253c37, 0xbc8ada850f04d362, 0x3fe17c3b626c7a12, // r = 109/128
    0x3fe8d30debfc572e, 0xbc79011b5cd475ad, 0x3fe140cc3173f007, // r = 110/128
    0x3fe8f5544bd00c04, 0x3c8acb6adc0ec2fe, 0x3fe1059ed7740313, // r = 111/128
    0x3fe91724951b8fc6, 0xbc827912dd352f8b, 0x3fe0cab61f084b93, // r = 112/128
    0x3fe9387f53df5238, 0x3c67da7b8757dec6, 0x3fe09014c2ca74da, // r = 113/128
    0x3fe959651980da31, 0x3c85dcf3f34ee34b, 0x3fe055bd6d32e8d7, // r = 114/128
    0x3fe979d67caa6631, 0xbc89a74de12b3425, 0x3fe01bb2b87c6968, // r = 115/128
    0x3fe999d4192a5715, 0xbc8c8871576d5306, 0x3fdfc3ee5d1524b0, // r = 116/128
    0x3fe9b95e8fd26aba, 0xbc79ef81ca8b80ce, 0x3fdf511a91a67d2a, // r = 117/128
    0x3fe9d8768656cc42, 0xbc7a5c2a77eca9c0, 0x3fdedeeee0959518, // r = 118/128
    0x3fe9f71ca72cffb6, 0x3c8141160af5af9f, 0x3fde6d6ffaa65a25, // r = 119/128
    0x3fea1551a16aaeaf, 0x3c6a558a46df5f67, 0x3fddfca26f5bbf88, // r = 120/128
    0x3fea331628a45b92, 0x3c65d80b64f012ac, 0x3fdd8c8aace11e63, // r = 121/128
    0x3fea506af4cc00f4, 0x3c74cd4280552cd1, 0x3fdd1d2cfff91594, // r = 122/128
    0x3fea6d50c20fa293, 0x3c5e48319eac2d80, 0x3fdcae8d93f1d7b7, // r = 123/128
    0x3fea89c850b7d54d, 0xbc8e274069b9af78, 0x3fdc40b0729ed548, // r = 124/128
    0x3feaa5d265064366, 0xbc6aa48c24b750f3, 0x3fdbd3998457afdb, // r = 125/128
    0x3feac16fc7143263, 0x3c69bb8daed1b36c, 0x3fdb674c8ffc6283, // r = 126/128
    0x3feadca142b10f98, 0x3c738bf554a93a1d, 0x3fdafbcd3afe8ab6, // r = 127/128
    0x3feaf767a741088b, 0xbc7c97f778122797, 0x3fda911f096fbc26, // r = 128/128
    0x3feb11c3c79bb424, 0x3c6dd1f29e97fa06, 0x3fda27455e14c93c, // r = 129/128
    0x3feb2bb679ead19c, 0xbc8236af48ab9811, 0x3fd9be437a7de946, // r = 130/128
    0x3feb4540978921ee, 0xbc89c7f9d83e25b6, 0x3fd9561c7f23a47b, // r = 131/128
    0x3feb5e62fce16095, 0x3c7bc3da0f1d0e78, 0x3fd8eed36b886d93, // r = 132/128
    0x3feb771e894d602e, 0x3c85267e2d4626df, 0x3fd8886b1e5ecfd1, // r = 133/128
    0x3feb8f741ef54f83, 0x3c8ff2766ba0e81a, 0x3fd822e655b417e7, // r = 134/128
    0x3feba764a2af2b78, 0x3c503e94d45f167e, 0x3fd7be47af1f5d89, // r = 135/128
    0x3febbef0fbde6221, 0xbc8322c1148e0d48, 0x3fd75a91a7f4d2ed, // r = 136/128
    0x3febd61a1453ab44, 0xbc89dda505892af4, 0x3fd6f7c69d7d3ef8, // r = 137/128
    0x3febece0d82d1a5c, 0x3c36a183d67ebde4, 0x3fd695e8cd31867e, // r = 138/128
    0x3fec034635b66e23, 0x3c8816140e8a14cb, 0x3fd634fa54fa285f, // r = 139/128
    0x3fec194b1d49a184, 0xbc66776b69476ba6, 0x3fd5d4fd33729015, // r = 140/128
    0x3fec2ef0812fc1bd, 0x3c3616ea6c7e7748, 0x3fd575f3483021c3, // r = 141/128
    0x3fec443755820d64, 0x3c83a868ef1aa2ea, 0x3fd517de540ce2a3, // r = 142/128
    0x3fec5920900b5fd1, 0x3c61102e4281bd63, 0x3fd4babff975a04c, // r = 143/128
    0x3fec6dad2829ec62, 0xbc6ab76d4cba3d05, 0x3fd45e99bcbb7915, // r = 144/128
    0x3fec81de16b14cef, 0xbc62cce04450672c, 0x3fd4036d0468a7a2, // r = 145/128
    0x3fec95b455cce69d, 0xbc8c218e987d92b3, 0x3fd3a93b1998736c, // r = 146/128
    0x3feca930e0e2a825, 0xbc89267759ff1e94, 0x3fd35005285227f1, // r = 147/128
    0x3fecbc54b476248d, 0x3c81a504adde06a6, 0x3fd2f7cc3fe6f423, // r = 148/128
    0x3feccf20ce0c0d27, 0xbc4cbd47704889a8, 0x3fd2a09153529381, // r = 149/128
    0x3fece1962c0e0d8b, 0x3c818d61bf7e554b, 0x3fd24a55399ea239, // r = 150/128
    0x3fecf3b5cdaf0c39, 0xbc74aee7ed755d3c, 0x3fd1f518ae487dc8, // r = 151/128
    0x3fed0580b2cfd249, 0x3c84fca6318dfee9, 0x3fd1a0dc51a9934d, // r = 152/128
    0x3fed16f7dbe41ca0, 0xbc754d64373f96f1, 0x3fd14da0a961fd14, // r = 153/128
    0x3fed281c49d818d0, 0xbc867986e824be2c, 0x3fd0fb6620c550af, // r = 154/128
    0x3fed38eefdf64fdd, 0xbc808ca9fcb54899, 0x3fd0aa2d09497f2b, // r = 155/128
    0x3fed4970f9ce00d9, 0xbc756704fcbdd47d, 0x3fd059f59af7a906, // r = 156/128
    0x3fed59a33f19ed42, 0xbc8399f23b9ce461, 0x3fd00abff4dec7a3, // r = 157/128
    0x3fed6986cfa798e7, 0x3c6ce8e720d2a441, 0x3fcf79183b101c5b, // r = 158/128
    0x3fed791cad3eff01, 0x3c47fb4acde75294, 0x3fcedeb406d9c825, // r = 159/128
    0x3fed8865d98abe01, 0xbc8fcec4afb974d9, 0x3fce4652fadcb6b2, // r = 160/128
    0x3fed97635600bb89, 0xbc763e271a2c42a6, 0x3fcdaff4969c0b04, // r = 161/128
    0x3feda61623cb41e0, 0x3c8d6be15480707e, 0x3fcd1b982c501370, // r = 162/128
    0x3fedb47f43b2980d, 0xbc6dab0ca5112778, 0x3fcc893ce1dcbef7, // r = 163/128
    0x3fedc29fb60715af, 0x3c8ab00e1d243bb7, 0x3fcbf8e1b1ca2279, // r = 164/128
    0x3fedd0787a8bb39d, 0xbc76966ed09ec799, 0x3fcb6a856c3ed54f, // r = 165/128
    0x3fedde0a90611a0d, 0x3c8d44db43b4817a, 0x3fcade26b7fbed95, // r = 166/128
    0x3fedeb56f5f12d28, 0xbc2f287b6f893127, 0x3fca53c4135a6526, // r = 167/128
    0x3fedf85ea8db188e, 0xbc8f71e8254d11a9, 0x3fc9cb5bd549b111, // r = 168/128
    0x3fee0522a5dfda73, 0xbc7a0b51ab0bf665, 0x3fc944ec2e4f5630, // r = 169/128
    0x3fee11a3e8cf4eb8, 0x3c812c03539ceb97, 0x3fc8c07329874652, // r = 170/128
    0x3fee1de36c75ba58, 0xbc76775d9a0c5731, 0x3fc83deeada4d25a, // r = 171/128
    0x3fee29e22a89d766, 0x3c8bcc9ef4df6e3f, 0x3fc7bd5c7df3fe9c, // r = 172/128
    0x3fee35a11b9b61ce, 0x3c629e6eb12cea4a, 0x3fc73eba3b5b07b7, // r = 173/128
    0x3fee4121370224cc, 0x3c427fbb2c560af3, 0x3fc6c205655be720, // r = 174/128
    0x3fee4c6372cd8927, 0x3c8853f74bd35ff6, 0x3fc6473b5b15a7a1, // r = 175/128
    0x3fee5768c3b4a3fc, 0x3c68b62674f89890, 0x3fc5ce595c455b0a, // r = 176/128
    0x3fee62321d06c5e0, 0xbc8de6ce463c5635, 0x3fc5575c8a468362, // r = 177/128
    0x3fee6cc0709c8a0d, 0x3c7fd5651d20014e, 0x3fc4e241e912c305, // r = 178/128
    0x3fee7714aec96534, 0x3c8de668edb798d1, 0x3fc46f066040a832, // r = 179/128
    0x3fee812fc64db369, 0x3c83c65eda8c4505, 0x3fc3fda6bc016994, // r = 180/128
    0x3fee8b12a44944a8, 0xbc5b0721b76a534f, 0x3fc38e1fae1d6a9d, // r = 181/128
    0x3fee94be342e6743, 0x3c8fdefd8ddf3918, 0x3fc3206dceef5f87, // r = 182/128
    0x3fee9e335fb56f87, 0xbc82f3b971c29cb9, 0x3fc2b48d9e5dea1c, // r = 183/128
    0x3feea7730ed0bbb9, 0x3c82c5bd7ce1388b, 0x3fc24a7b84d38971, // r = 184/128
    0x3feeb07e27a133aa, 0x3c843eb2ac709cac, 0x3fc1e233d434b813, // r = 185/128
    0x3feeb9558e6b42ce, 0xbc7d683f37eb7246, 0x3fc17bb2c8d41535, // r = 186/128
    0x3feec1fa258c4bea, 0x3c8c60ddd79901e3, 0x3fc116f48a6476cc, // r = 187/128
    0x3feeca6ccd709544, 0x3c6f3df164d9bada, 0x3fc0b3f52ce8c383, // r = 188/128
    0x3feed2ae6489ac1e, 0x3c70c23401e1e3f9, 0x3fc052b0b1a174ea, // r = 189/128
    0x3feedabfc7453e63, 0xbc88e05e56f8be29, 0x3fbfe6460fef4680, // r = 190/128
    0x3feee2a1d004692c, 0xbc4111ca89510720, 0x3fbf2a901ccafb37, // r = 191/128
    0x3feeea5557137ae0, 0xbc8385e445f2c96d, 0x3fbe723726b824a9, // r = 192/128
    0x3feef1db32a2277c, 0xbc880b46b9f6f99b, 0x3fbdbd32ac4c99b0, // r = 193/128
    0x3feef93436bc2daa, 0x3c8835a8cdbebd68, 0x3fbd0b7a0f921e7c, // r = 194/128
    0x3fef006135426b26, 0x3c7b681d7dfffa14, 0x3fbc5d0497c09e74, // r = 195/128
    0x3fef0762fde45ee6, 0x3c89c3551b59fc73, 0x3fbbb1c972f23e50, // r = 196/128
    0x3fef0e3a5e1a1788, 0xbc8d0f2673fd6d1b, 0x3fbb09bfb7d11a84, // r = 197/128
    0x3fef14e8211e8c55, 0xbc859c8248a0d9a7, 0x3fba64de673e8837, // r = 198/128
    0x3fef1b6d0fea5f4d, 0xbc80a86267ea444a, 0x3fb9c31c6df3b1b8, // r = 199/128
    0x3fef21c9f12f0677, 0xbc57efe429672266, 0x3fb92470a61b6965, // r = 200/128
    0x3fef27ff89525acf, 0xbc780a07d32b9198, 0x3fb888d1d8e510a3, // r = 201/128
    0x3fef2e0e9a6a8b09, 0x3c74ef7dec7df292, 0x3fb7f036c0107294, // r = 202/128
    0x3fef33f7e43a706b, 0x3c7b5785f33fa7a5, 0x3fb75a96077274ba, // r = 203/128
    0x3fef39bc242e43e6, 0xbc8dbade2f2295e3, 0x3fb6c7e64e7281cb, // r = 204/128
    0x3fef3f5c1558b19e, 0x3c89a71204a526b9, 0x3fb6381e2980956b, // r = 205/128
    0x3fef44d870704911, 0xbc832b632e1fa469, 0x3fb5ab342383d178, // r = 206/128
    0x3fef4a31ebcd47df, 0x3c78dbd706ac2627, 0x3fb5211ebf41880b, // r = 207/128
    0x3fef4f693b67bd77, 0xbc73a1ee1406c356, 0x3fb499d478bca735, // r = 208/128
    0x3fef547f10d60597, 0xbc8c83691145a6a9, 0x3fb4154bc68d75c3, // r = 209/128
    0x3fef59741b4b97cf, 0xbc86d774967aac4c, 0x3fb3937b1b31925a, // r = 210/128
    0x3fef5e4907982a07, 0x3c687eab56d0a3e5, 0x3fb31458e6542847, // r = 211/128
    0x3fef62fe80272419, 0xbc8b7c25ec8b416f, 0x3fb297db960e4f63, // r = 212/128
    0x3fef67952cff6282, 0xbc7393913af11cc4, 0x3fb21df9981f8e53, // r = 213/128
    0x3fef6c0db3c34641, 0x3c8a58188f60dc79, 0x3fb1a6a95b1e786f, // r = 214/128
    0x3fef7068b7b10fd9, 0x3c8c291774f8f578, 0x3fb131e14fa1625d, // r = 215/128
    0x3fef74a6d9a38383, 0x3c8c33a329423946, 0x3fb0bf97e95f2a64, // r = 216/128
    0x3fef78c8b812d498, 0x3c823eb917b04ea4, 0x3fb04fc3a0481321, // r = 217/128
    0x3fef7cceef15d631, 0x3c804499553ea611, 0x3fafc4b5e32d6259, // r = 218/128
    0x3fef80ba18636f07, 0x3c6009d4aa4c545d, 0x3faeeea8c1b1db94, // r = 219/128
    0x3fef848acb544e95, 0xbc8b27a62d67b274, 0x3fae1d4cf1e2450a, // r = 220/128
    0x3fef88419ce4e184, 0x3c6791fdaaf5233e, 0x3fad508f9a1ea64f, // r = 221/128
    0x3fef8bdf1fb78370, 0xbc88370b75253118, 0x3fac885df3451a07, // r = 222/128
    0x3fef8f63e416ebff, 0xbc8e64582ed6f10c, 0x3fabc4a54a84e834, // r = 223/128
    0x3fef92d077f8d56d, 0x3c78b55ef493fce7, 0x3fab055303221015, // r = 224/128
    0x3fef96256700da8e, 0x3c6c6e64703f301e, 0x3faa4a549829587e, // r = 225/128
    0x3fef99633a838a57, 0xbc84ba6bcb2552a0, 0x3fa993979e14fffe, // r = 226/128
    0x3fef9c8a7989af0d, 0x3c8eb3a816c7d6d4, 0x3fa8e109c4622913, // r = 227/128
    0x3fef9f9ba8d3c733, 0x3c8cd57612f5f4f7, 0x3fa83298d717210e, // r = 228/128
    0x3fefa2974addae45, 0x3c7e0323187a0d71, 0x3fa78832c03aa2b1, // r = 229/128
    0x3fefa57ddfe27376, 0x3c8e636769e90312, 0x3fa6e1c5893c380b, // r = 230/128
    0x3fefa84fe5e05c8d, 0x3c7ceeb6707fee12, 0x3fa63f3f5c4de13b, // r = 231/128
    0x3fefab0dd89d1309, 0xbc8ae61bd9db1bab, 0x3fa5a08e85af27e0, // r = 232/128
    0x3fefadb831a9f9c3, 0xbc83fd97ee071db4, 0x3fa505a174e9c929, // r = 233/128
    0x3fefb04f6868a944, 0xbc81ae77bb6d5c3b, 0x3fa46e66be002240, // r = 234/128
    0x3fefb2d3f20f9101, 0xbc6484d3a2cef708, 0x3fa3dacd1a8d8cce, // r = 235/128
    0x3fefb54641aebbc9, 0xbc879972bf893ddb, 0x3fa34ac36ad8dafe, // r = 236/128
    0x3fefb7a6c834b5a2, 0x3c8adbeaf4b843eb, 0x3fa2be38b6d92415, // r = 237/128
    0x3fefb9f5f4739170, 0x3c8831847ec30c2b, 0x3fa2351c2f2d1449, // r = 238/128
    0x3fefbc3433260ca5, 0x3c862824ff01fbd4, 0x3fa1af5d2e04f3f6, // r = 239/128
    0x3fefbe61eef4cf6a, 0x3c815ded88667618, 0x3fa12ceb37ff9bc3, // r = 240/128
    0x3fefc07f907bc794, 0xbc80c7897ec2c925, 0x3fa0adb5fcfa8c75, // r = 241/128
    0x3fefc28d7e4f9cd0, 0xbc88608aa10e3372, 0x3fa031ad58d56279, // r = 242/128
    0x3fefc48c1d033c7a, 0xbc6f8a1791ad6a12, 0x3f9f7182a851bca2, // r = 243/128
    0x3fefc67bcf2d7b8f, 0xbc80d273418771a5, 0x3f9e85c449e377f3, // r = 244/128
    0x3fefc85cf56ecd38, 0xbc78e42754f44dce, 0x3f9da0005e5f28df, // r = 245/128
    0x3fefca2fee770c79, 0x3c6ecfc67e413f67, 0x3f9cc0180af00a8b, // r = 246/128
    0x3fefcbf5170b578b, 0xbc83b7cc7c7f589d, 0x3f9be5ecd2fcb5f9, // r = 247/128
    0x3fefcdacca0bfb73, 0xbc82c33d88729e43, 0x3f9b1160991ff737, // r = 248/128
    0x3fefcf57607a6e7c, 0x3c82f52b5b999ef6, 0x3f9a4255a00b9f03, // r = 249/128
    0x3fefd0f5317f582f, 0xbc8c8821e4d91d38, 0x3f9978ae8b55ce1b, // r = 250/128
    0x3fefd2869270a56f, 0x3c861cf7bde28115, 0x3f98b44e6031383e, // r = 251/128
    0x3fefd40bd6d7a785, 0x3c860d428f21fbb8, 0x3f97f5188610ddc8, // r = 252/128
    0x3fefd58550773cb5, 0xbc8370e0b6ac152a, 0x3f973af0c737bb45, // r = 253/128
    0x3fefd6f34f52013a, 0xbc84fcb2d64cb27e, 0x3f9685bb5134ef13, // r = 254/128
    0x3fefd85621b0876d, 0xbc82fdb5981d0211, 0x3f95d55cb54cd53a, // r = 255/128
    0x3fefd9ae142795e3, 0x3c7972801904b9a3, 0x3f9529b9e8cf9a1e, // r = 256/128
    0x3fefdafb719e6a69, 0xbc8a140ab74a99f6, 0x3f9482b8455dc491, // r = 257/128
    0x3fefdc3e835500b3, 0x3c6973a36fce663c, 0x3f93e03d891b37de, // r = 258/128
    0x3fefdd7790ea5bc0, 0xbc83b1d207cf8b93, 0x3f93422fd6d12e2b, // r = 259/128
    0x3fefdea6e062d0c9, 0xbc764c6b684260bc, 0x3f92a875b5ffab56, // r = 260/128
    0x3fefdfccb62e52d3, 0x3c8b8fe1670631f0, 0x3f9212f612dee7fb, // r = 261/128
    0x3fefe0e9552ebdd6, 0xbc85572f5ba5393d, 0x3f9181983e5133dd, // r = 262/128
    0x3fefe1fcfebe2083, 0xbc728b2ec9cf6e04, 0x3f90f443edc5ce49, // r = 263/128
    0x3fefe307f2b503d0, 0xbc68a555000387f8, 0x3f906ae13b0d3255, // r = 264/128
    0x3fefe40a6f70af4b, 0x3c87e0eaf61fba7f, 0x3f8fcab1483ea7fc, // r = 265/128
    0x3fefe504b1d9696c, 0x3c70b21e001c985f, 0x3f8ec72615a894c4, // r = 266/128
    0x3fefe5f6f568b301, 0x3c807d124a895f9f, 0x3f8dcaf3691fc448, // r = 267/128
    0x3fefe6e1742f7cf6, 0xbc8cebcf3e303f16, 0x3f8cd5ec93c12432, // r = 268/128
    0x3fefe7c466dc57a1, 0xbc8ed9941cc1f271, 0x3f8be7e5ac24963b, // r = 269/128
    0x3fefe8a004c19ae6, 0x3c87fbc7d60c30a3, 0x3f8b00b38d6b3575, // r = 270/128
    0x3fefe97483db8670, 0xbc769c3a429fe4df, 0x3f8a202bd6372dce, // r = 271/128
    0x3fefea4218d6594a, 0xbc5e3333d8f7d98c, 0x3f894624e78e0faf, // r = 272/128
    0x3fefeb08f7146046, 0xbc88a5a0daa8fd82, 0x3f887275e3a6869e, // r = 273/128
    0x3fefebc950b3fa75, 0x3c7a558a6a465ea4, 0x3f87a4f6aca256cb, // r = 274/128
    0x3fefec835695932e, 0x3c760c4b257e92dd, 0x3f86dd7fe3358230, // r = 275/128
    0x3fefed37386190fb, 0x3c872b16817d4f0f, 0x3f861beae53b72b7, // r = 276/128
    0x3fefede5248e38f4, 0xbc8d5a7cf1a20ace, 0x3f856011cc3b036d, // r = 277/128
    0x3fefee8d486585ee, 0x3c8fbded6f2791af, 0x3f84a9cf6bda3f4c, // r = 278/128
    0x3fefef2fd00af31a, 0xbc8452ec770b91f7, 0x3f83f8ff5042a88e, // r = 279/128
    0x3fefefcce6813974, 0xbc5b27cf5025d1c8, 0x3f834d7dbc76d7e5, // r = 280/128
    0x3feff064b5afffbe, 0x3c7fa2b6a45256a4, 0x3f82a727a89a3f14, // r = 281/128
    0x3feff0f766697c76, 0xbc88a47b23bc89dc, 0x3f8205dac02bd6b9, // r = 282/128
    0x3feff18520700971, 0xbc7c1853e3757d07, 0x3f81697560347b26, // r = 283/128
    0x3feff20e0a7ba8c2, 0xbc603f8b2fd7d512, 0x3f80d1d69569b82d, // r = 284/128
    0x3feff2924a3f7a83, 0x3c5e4daa0feb4097, 0x3f803ede1a45bfee, // r = 285/128
    0x3feff312046f2339, 0x3c38350a6e2d9893, 0x3f7f60d8aa2a88f2, // r = 286/128
    0x3feff38d5cc4227f, 0x3c85ebee08615668, 0x3f7e4cc4abf7d065, // r = 287/128
    0x3feff404760319b4, 0x3c7f142071432025, 0x3f7d4143a9dfe965, // r = 288/128
    0x3feff47772010262, 0xbc8c027fb3f10236, 0x3f7c3e1a5f5c077c, // r = 289/128
    0x3feff4e671a85425, 0x3c62bdbbace8536a, 0x3f7b430ecf4a83a8, // r = 290/128
    0x3feff55194fe19df, 0x3c860c8c31846321, 0x3f7a4fe83fb9db25, // r = 291/128
    0x3feff5b8fb26f5f6, 0xbc87e918d19780fd, 0x3f79646f35a76624, // r = 292/128
    0x3feff61cc26c1578, 0x3c588f9fddcc42df, 0x3f78806d70b2fc36, // r = 293/128
    0x3feff67d08401202, 0x3c7ad3a5de487c30, 0x3f77a3ade6c8b3e5, // r = 294/128
    0x3feff6d9e943c231, 0xbc6b4426546b95ca, 0x3f76cdfcbfc1e263, // r = 295/128
    0x3feff733814af88c, 0x3c70a87238cea4f9, 0x3f75ff2750fe7820, // r = 296/128
    0x3feff789eb6130c9, 0x3c7ea73996664f81, 0x3f7536fc18f7ce5c, // r = 297/128
    0x3feff7dd41ce2b4d, 0xbc8204535296daca, 0x3f74754abacdf1dc, // r = 298/128
    0x3feff82d9e1a76d8, 0xbc50551d93b05aac, 0x3f73b9e3f9d06e3f, // r = 299/128
    0x3feff87b1913e853, 0xbc73ca99c8d2cea5, 0x3f730499b503957f, // r = 300/128
    0x3feff8c5cad200a5, 0xbc6be7cf72a90c88, 0x3f72553ee2a336bf, // r = 301/128
    0x3feff90dcaba4096, 0xbc7733363896eefd, 0x3f71aba78ba3af89, // r = 302/128
    0x3feff9532f846ab0, 0x3c8daf212460c511, 0x3f7107a8c7323a6e, // r = 303/128
    0x3feff9960f3eb327, 0xbc708b1ca6e97f80, 0x3f706918b6355624, // r = 304/128
    0x3feff9d67f51ddba, 0xbc8bff937c3373e8, 0x3f6f9f9cfd9c3035, // r = 305/128
    0x3feffa14948549a7, 0x3c812e9bdff1682b, 0x3f6e77448fb66bb9, // r = 306/128
    0x3feffa506302ebae, 0xbc8fb580e7905def, 0x3f6d58da68fd1170, // r = 307/128
    0x3feffa89fe5b3625, 0x3c8934b204fa7706, 0x3f6c4412bf4b8f0b, // r = 308/128
    0x3feffac17988ef4b, 0xbc31a190192e22c5, 0x3f6b38a3af2e55b4, // r = 309/128
    0x3feffaf6e6f4f5c0, 0x3c716e1b500fbf89, 0x3f6a3645330550ff, // r = 310/128
    0x3feffb2a5879f35e, 0x3c8fc2cb1b774f79, 0x3f693cb11a30d765, // r = 311/128
    0x3feffb5bdf67fe6f, 0x3c14e830346f6e7f, 0x3f684ba3004a50d0, // r = 312/128
    0x3feffb8b8c88295f, 0x3c82267efebbb8ac, 0x3f6762d84469c18f, // r = 313/128
    0x3feffbb970200110, 0x3c45cfd6e7817468, 0x3f66821000795a03, // r = 314/128
    0x3feffbe599f4f9d9, 0x3c861df7bcd8da4c, 0x3f65a90b00981d93, // r = 315/128
    0x3feffc10194fcb64, 0x3c8ea147ac20184f, 0x3f64d78bba8ca5fd, // r = 316/128
    0x3feffc38fcffbb7c, 0xbc76307a8d58f170, 0x3f640d564548fad7, // r = 317/128
    0x3feffc60535dd7f5, 0xbc89641a1eaa3051, 0x3f634a305080681f, // r = 318/128
    0x3feffc862a501fd7, 0xbc72f6fcd0e8c9b0, 0x3f628de11c5031eb, // r = 319/128
    0x3feffcaa8f4c9bea, 0x3c8b0cee160116f9, 0x3f61d83170fbf6fb, // r = 320/128
    0x3feffccd8f5c66d1, 0x3c5971714b63ef1a, 0x3f6128eb96be8798, // r = 321/128
    0x3feffcef371ea4d7, 0x3c758d3c923481d6, 0x3f607fdb4dafea5f, // r = 322/128
    0x3feffd0f92cb6ba7, 0xbc8eb2699d576552, 0x3f5fb99b8b8279e1, // r = 323/128
    0x3feffd2eae369a07, 0xbc683b0b306f73d7, 0x3f5e7f232d9e2630, // r = 324/128
    0x3feffd4c94d29fdb, 0xbc854d9299a1c9a6, 0x3f5d4fed7195d7e8, // r = 325/128
    0x3feffd6951b33686, 0xbc86df23234dae46, 0x3f5c2b9cf7f893bf, // r = 326/128
    0x3feffd84ef9009ee, 0x3c8714bbf3534cea, 0x3f5b11d702b3deb2, // r = 327/128
    0x3feffd9f78c7524a, 0x3c804ed6ff98e45d, 0x3f5a024365f771bd, // r = 328/128
    0x3feffdb8f7605ee7, 0xbc8c96f5ac84842a, 0x3f58fc8c794b03b5, // r = 329/128
    0x3feffdd1750e1220, 0x3c851aaf6f217e39, 0x3f58005f08d6f1ef, // r = 330/128
    0x3feffde8fb314ebf, 0xbc5aa2f38201069a, 0x3f570d6a46e07dda, // r = 331/128
    0x3feffdff92db56e5, 0xbc78aeef06f8b149, 0x3f56235fbd7a4345, // r = 332/128
    0x3feffe1544d01ccb, 0xbc695fa1b2fde55a, 0x3f5541f340697987, // r = 333/128
    0x3feffe2a1988857c, 0x3c7ead0b1c1f0b33, 0x3f5468dadf4080ab, // r = 334/128
    0x3feffe3e19349dc7, 0xbc85d1dd5b7a5e67, 0x3f5397ced7af2b15, // r = 335/128
    0x3feffe514bbdc197, 0xbc5cd963345b5c6d, 0x3f52ce898809244e, // r = 336/128
    0x3feffe63b8c8b5f7, 0xbc8d36b88d5fd02e, 0x3f520cc76202c5fb, // r = 337/128
    0x3feffe7567b7b5e1, 0x3c8cb29afe2aa55f, 0x3f515246dda49d47, // r = 338/128
    0x3feffe865fac722b, 0x3c3c825dc621de23, 0x3f509ec86c75d497, // r = 339/128
    0x3feffe96a78a04a9, 0xbc82816fccca0095, 0x3f4fe41cd9bb4eee, // r = 340/128
    0x3feffea645f6d6da, 0xbc6c505165b00673, 0x3f4e97ba3b77f306, // r = 341/128
    0x3feffeb5415e7c44, 0xbc81c1629e52734c, 0x3f4d57f524723822, // r = 342/128
    0x3feffec39ff380b9, 0xbc8f155729c2fc81, 0x3f4c245d4b99847a, // r = 343/128
    0x3feffed167b12ac2, 0xbc8ddc0ce3ed8fcb, 0x3f4afc85e0f82e12, // r = 344/128
    0x3feffede9e5d3262, 0x3c8db1acc3a9cb44, 0x3f49e005769dbc1d, // r = 345/128
    0x3feffeeb49896c6d, 0x3c8cc5947f9700a7, 0x3f48ce75e9f6f8a0, // r = 346/128
    0x3feffef76e956a9f, 0xbc8c80b6baef1475, 0x3f47c7744d9378f7, // r = 347/128
    0x3fefff0312b010b5, 0x3c8155deb2d93f68, 0x3f46caa0d3582fe9, // r = 348/128
    0x3fefff0e3ad91ec2, 0x3c8dca17f38a5c42, 0x3f45d79eb71e893b, // r = 349/128
    0x3fefff18ebe2b0e1, 0xbc69834155e7a96b, 0x3f44ee1429bf7cc0, // r = 350/128
    0x3fefff232a72b48e, 0x3c7306e1cf8b7bb3, 0x3f440daa3c89f5b6, // r = 351/128
    0x3fefff2cfb0453d9, 0x3c89a913686042a3, 0x3f43360ccd23db3a, // r = 352/128
    0x3fefff3661e9569d, 0x3c826e2b9de0fd36, 0x3f4266ea71d4f71a, // r = 353/128
    0x3fefff3f634b79f9, 0x3c8cf2d34d60f22d, 0x3f419ff4663ae9df, // r = 354/128
    0x3fefff48032dbe40, 0x3c76f24b4319d2a2, 0x3f40e0de78654d1e, // r = 355/128
    0x3fefff50456dab8c, 0xbc5a197ab9f52a4f, 0x3f40295ef6591848, // r = 356/128
    0x3fefff582dc48d30, 0x3c8330c855ca7a57, 0x3f3ef25d37f49fe1, // r = 357/128
    0x3fefff5fbfc8a439, 0xbc6a9a615103f56b, 0x3f3da01102b5f851, // r = 358/128
    0x3fefff66feee5129, 0x3c76bf7001ae5c8e, 0x3f3c5b5412dcafad, // r = 359/128
    0x3fefff6dee89352e, 0x3c8b96c0ba13851d, 0x3f3b23a5a23e4210, // r = 360/128
    0x3fefff7491cd4af6, 0xbc8bebdff9837587, 0x3f39f8893d8fd1c1, // r = 361/128
    0x3fefff7aebcff755, 0x3c82c7935d06e174, 0x3f38d986a4187285, // r = 362/128
    0x3fefff80ff8911fd, 0xbc70828d62b30120, 0x3f37c629a822bc9e, // r = 363/128
    0x3fefff86cfd3e657, 0xbc72e06af13b7209, 0x3f36be02102b3520, // r = 364/128
    0x3fefff8c5f702ccf, 0xbc775978ffae9ec4, 0x3f35c0a378c90bca, // r = 365/128
    0x3fefff91b102fca8, 0x3c8334d3011b602e, 0x3f34cda5374ea275, // r = 366/128
    0x3fefff96c717b695, 0xbc8c75ea9dddc356, 0x3f33e4a23d1f4703, // r = 367/128
    0x3fefff9ba420e834, 0x3c71379ec5aa630e, 0x3f330538fbb77ecd, // r = 368/128
    0x3fefffa04a7928b1, 0xbc8b09ffa7404853, 0x3f322f0b496539be, // r = 369/128
    0x3fefffa4bc63ee9a, 0xbc7195a8f635e90b, 0x3f3161be46ad3b50, // r = 370/128
    0x3fefffa8fc0e5f33, 0xbc8b0c0b54936705, 0x3f309cfa445b00ff, // r = 371/128
    0x3fefffad0b901755, 0x3c670d5c6bd7b275, 0x3f2fc0d55470cf51, // r = 372/128
    0x3fefffb0ecebee1b, 0x3c84087e0a5c4387, 0x3f2e577bbcd49935, // r = 373/128
    0x3fefffb4a210b172, 0xbc55de9acaf58efd, 0x3f2cfd4a5adec5c0, // r = 374/128
    0x3fefffb82cd9dcbf, 0x3c8eb6b5a241081c, 0x3f2bb1a9657ce465, // r = 375/128
    0x3fefffbb8f1049c6, 0x3c7d2c6266b51f27, 0x3f2a740684026555, // r = 376/128
    0x3fefffbeca6adbe9, 0xbc8ad02ba6f0e261, 0x3f2943d4a1d1ed39, // r = 377/128
    0x3fefffc1e08f25f5, 0x3c78bac3f38a8547, 0x3f28208bc334a6a5, // r = 378/128
    0x3fefffc4d3120aa1, 0xbc813f84d7e2e2b5, 0x3f2709a8db59f25c, // r = 379/128
    0x3fefffc7a37857d2, 0xbc797b31125dd25a, 0x3f25feada379d8b7, // r = 380/128
    0x3fefffca53375ce3, 0x3c61ca5707ac83aa, 0x3f24ff207314a102, // r = 381/128
    0x3fefffcce3b57bff, 0xbc72da4411e7392d, 0x3f240a8c1949f75e, // r = 382/128
    0x3fefffcf564ab6b7, 0xbc7b0f7767f4578a, 0x3f23207fb7420eb9, // r = 383/128
    0x3fefffd1ac4135f9, 0x3c8eeafa1ecd6cef, 0x3f22408e9ba3327f, // r = 384/128
    0x3fefffd3e6d5cd87, 0x3c85e9744d350a14, 0x3f216a501f0e42ca, // r = 385/128
    0x3fefffd607387b07, 0x3c6ca4422c00e56b, 0x3f209d5f819c9e29, // r = 386/128
    0x3fefffd80e8ce0da, 0xbc54a90a303621a3, 0x3f1fb2b792b40a22, // r = 387/128
    0x3fefffd9fdeabcce, 0x3c80c43c38b1d741, 0x3f1e3bcf436a1a95, // r = 388/128
    0x3fefffdbd65e5ad0, 0xbc8b27e3ee1e3ec9, 0x3f1cd55277c18d05, // r = 389/128
    0x3fefffdd98e903b2, 0xbc88ca3bc9cb7d36, 0x3f1b7e94604479dc, // r = 390/128
    0x3fefffdf46816833, 0x3c87aaba4918e2cd, 0x3f1a36eec00926dd, // r = 391/128
    0x3fefffe0e0140857, 0xbc66aa36f86c14dd, 0x3f18fdc1b2dcf7b9, // r = 392/128
    0x3fefffe26683972a, 0xbc864d734f790a6c, 0x3f17d2737527c3f9, // r = 393/128
    0x3fefffe3daa95b18, 0x3c85bc316b6f0891, 0x3f16b4702d7d5849, // r = 394/128
    0x3fefffe53d558ae9, 0x3c8487194d802264, 0x3f15a329b7d30748, // r = 395/128
    0x3fefffe68f4fa777, 0x3c32f2176070778e, 0x3f149e17724f4d41, // r = 396/128
    0x3fefffe7d156d244, 0xbc6a271d16a053ef, 0x3f13a4b60ba9aa4e, // r = 397/128
    0x3fefffe904222101, 0xbc784764877d169b, 0x3f12b6875310f785, // r = 398/128
    0x3fefffea2860ee1e, 0xbc8fdacef08043a1, 0x3f11d312098e9dba, // r = 399/128
    0x3fefffeb3ebb267b, 0x3c6e47f697047cba, 0x3f10f9e1b4dd36df, // r = 400/128
    0x3fefffec47d19457, 0x3c8b56e81b1a39ad, 0x3f102a8673a94692, // r = 401/128
    0x3fefffed443e2787, 0x3c76c733ffc63d62, 0x3f0ec929a665b449, // r = 402/128
    0x3fefffee34943b15, 0x3c8661e850885a57, 0x3f0d4f4b4c8e09ed, // r = 403/128
    0x3fefffef1960d85d, 0xbc8f7cc780a237ba, 0x3f0be6abbb10a5aa, // r = 404/128
    0x3fefffeff32af7af, 0xbc62667aa28de453, 0x3f0a8e8cc1fadef6, // r = 405/128
    0x3feffff0c273bea2, 0xbc8958a61ba7f1c7, 0x3f094637d5bacfdb, // r = 406/128
    0x3feffff187b6bc0e, 0xbc81771eb418e6bb, 0x3f080cfdc72220cf, // r = 407/128
    0x3feffff2436a21dc, 0xbc83607959a29d36, 0x3f06e2367dc27f95, // r = 408/128
    0x3feffff2f5fefcaa, 0x3c7aebe040d051fc, 0x3f05c540b4936fd2, // r = 409/128
    0x3feffff39fe16963, 0x3c8dcc9930c544a9, 0x3f04b581b8d170fc, // r = 410/128
    0x3feffff44178c8d2, 0x3c52df544d27aaee, 0x3f03b2652b06c2b2, // r = 411/128
    0x3feffff4db27f146, 0x3c8ddecdd6d729f6, 0x3f02bb5cc22e5db6, // r = 412/128
    0x3feffff56d4d5e5e, 0x3c754b8fcf0d1e61, 0x3f01cfe010e2052d, // r = 413/128
    0x3feffff5f8435efc, 0xbc80f8e142196474, 0x3f00ef6c4c84a0fe, // r = 414/128
    0x3feffff67c604180, 0x3c86af5e0a715abe, 0x3f001984165a5f36, // r = 415/128
    0x3feffff6f9f67e55, 0x3c8e1e4483ba034b, 0x3efe9b5e8d00ce77, // r = 416/128
    0x3feffff77154e0d6, 0xbc8e81c51e8966a3, 0x3efd16f5716c6c1a, // r = 417/128
    0x3feffff7e2c6aea2, 0x3c61fce987763fff, 0x3efba4f035d60e03, // r = 418/128
    0x3feffff84e93cd75, 0x3c7be157a63ac37a, 0x3efa447b7b03f045, // r = 419/128
    0x3feffff8b500e77c, 0xbc71014e1f7cc69b, 0x3ef8f4ccca7fc90d, // r = 420/128
    0x3feffff9164f8e46, 0xbc6f1014dcb43176, 0x3ef7b5223dac7336, // r = 421/128
    0x3feffff972be5c59, 0xbc7139d1094c43c2, 0x3ef684c227fcacef, // r = 422/128
    0x3feffff9ca891572, 0xbc5dcc1d19a21af7, 0x3ef562fac4329b48, // r = 423/128
    0x3feffffa1de8c582, 0x3c8832540129302a, 0x3ef44f21e49054f2, // r = 424/128
    0x3feffffa6d13de73, 0xbc804dd0ed0513e0, 0x3ef34894a5e24657, // r = 425/128
    0x3feffffab83e54b8, 0xbc7c98680d91063c, 0x3ef24eb7254ccf83, // r = 426/128
    0x3feffffaff99bac4, 0xbc76a73e517fa00a, 0x3ef160f438c70913, // r = 427/128
    0x3feffffb43555b5f, 0x3c8c17f83c5c2d0a, 0x3ef07ebd2a2d2844, // r = 428/128
    0x3feffffb839e52f3, 0x3c836754f0510bb3, 0x3eef4f12e9ab070a, // r = 429/128
    0x3feffffbc09fa7cd, 0x3c86b5ff6f51f4da, 0x3eedb5ad0b27805c, // r = 430/128
    0x3feffffbfa82616b, 0xbc82924369eb977d, 0x3eec304efa2c6f4e, // r = 431/128
    0x3feffffc316d9ed0, 0xbc88b32f44f46b3b, 0x3eeabe09e9144b5e, // r = 432/128
    0x3feffffc6586abf6, 0x3c8917297f3ef9a7, 0x3ee95df988e76644, // r = 433/128
    0x3feffffc96f1165e, 0x3c5c6ea98bc57de1, 0x3ee80f439b4ee04b, // r = 434/128
    0x3feffffcc5cec0c1, 0xbc572fb267414ef0, 0x3ee6d11788a69c64, // r = 435/128
    0x3feffffcf23ff5fc, 0xbc8b18a8b1c01178, 0x3ee5a2adfa0b4bc4, // r = 436/128
    0x3feffffd1c637b2b, 0x3c84f167b1cc7ae8, 0x3ee4834877429b8f, // r = 437/128
    0x3feffffd4456a10d, 0xbc706a8bce07afa3, 0x3ee37231085c7d9a, // r = 438/128
    0x3feffffd6a3554a1, 0x3c86990a30482371, 0x3ee26eb9daed6f7e, // r = 439/128
    0x3feffffd8e1a2f22, 0xbc8c10adf6b19989, 0x3ee1783ceac28910, // r = 440/128
    0x3feffffdb01e8546, 0xbc6cd621cd201e54, 0x3ee08e1badf0fced, // r = 441/128
    0x3feffffdd05a75ea, 0xbc85fd7804d1e0b6, 0x3edf5f7d88472604, // r = 442/128
    0x3feffffdeee4f810, 0x3c7bf97652f4fc24, 0x3eddb92b5212fb8d, // r = 443/128
    0x3feffffe0bd3e852, 0xbc5d7ece48eb2a50, 0x3edc282cd3957eda, // r = 444/128
    0x3feffffe273c15b7, 0x3c5aeee244a4ac66, 0x3edaab7abace48dc, // r = 445/128
    0x3feffffe41314e06, 0x3c54986c4af81b1a, 0x3ed94219bfcb4928, // r = 446/128
    0x3feffffe59c6698b, 0x3c764ca91906a167, 0x3ed7eb1a2075864e, // r = 447/128
    0x3feffffe710d565e, 0x3c8c9ea52d76dc04, 0x3ed6a597219a93da, // r = 448/128
    0x3feffffe8717232d, 0x3c69403533dc5015, 0x3ed570b69502f313, // r = 449/128
    0x3feffffe9bf4098c, 0xbc84c976a857e98d, 0x3ed44ba864670882, // r = 450/128
    0x3feffffeafb377d5, 0x3c8a2f719867e390, 0x3ed335a62115bce2, // r = 451/128
    0x3feffffec2641a9e, 0xbc8e7ba4fdd8fb93, 0x3ed22df298214423, // r = 452/128
    0x3feffffed413e5b7, 0xbc67edb1958745e9, 0x3ed133d96ae7e0dd, // r = 453/128
    0x3feffffee4d01cd6, 0x3c8b8a91e1c9bdd6, 0x3ed046aeabcfcdec, // r = 454/128
    0x3feffffef4a55bd4, 0x3c55f572f85363e2, 0x3ececb9cfe1d8642, // r = 455/128
    0x3fefffff039f9e8f, 0xbc89d1bcd6174e99, 0x3ecd21397ead99cb, // r = 456/128
    0x3fefffff11ca4876, 0x3c7ec7a19ac7bf47, 0x3ecb8d094c86d374, // r = 457/128
    0x3fefffff1f302bc1, 0x3c5c80524fbfc18e, 0x3eca0df0f0c626dc, // r = 458/128
    0x3fefffff2bdb904d, 0x3c8e82b18a44502c, 0x3ec8a2e269750a39, // r = 459/128
    0x3fefffff37d63a36, 0xbc6753e324286e6b, 0x3ec74adc8f4064d3, // r = 460/128
    0x3fefffff43297019, 0xbc76cf5fb7f2d570, 0x3ec604ea819f007c, // r = 461/128
    0x3fefffff4dde0118, 0x3c8e79b243dc294a, 0x3ec4d0231928c6f9, // r = 462/128
    0x3fefffff57fc4a95, 0x3c84678d0b46f30f, 0x3ec3aba85fe22e20, // r = 463/128
    0x3fefffff618c3da6, 0xbc519309ce23aa3e, 0x3ec296a70f414053, // r = 464/128
    0x3fefffff6a956450, 0xbc8ae50da1bd5307, 0x3ec1905613b3abf2, // r = 465/128
    0x3fefffff731ee681, 0x3c85e8f005916c79, 0x3ec097f6156f32c5, // r = 466/128
    0x3fefffff7b2f8ed6, 0xbc88ebc09167459e, 0x3ebf59a20caf6695, // r = 467/128
    0x3fefffff82cdcf1b, 0x3c8046bbe9a11838, 0x3ebd9c73698fb1dc, // r = 468/128
    0x3fefffff89ffc4aa, 0xbc8bd025d6f01a8a, 0x3ebbf716c6168bae, // r = 469/128
    0x3fefffff90cb3c81, 0x3c54f72693547781, 0x3eba6852c6b58392, // r = 470/128
    0x3fefffff9735b73b, 0x3c7fbd819da40b8f, 0x3eb8eefd70594a89, // r = 471/128
    0x3fefffff9d446ccc, 0xbc6bb06bab98bc7e, 0x3eb789fb715aae95, // r = 472/128
    0x3fefffffa2fc5015, 0x3c6fc530c04aa1c7, 0x3eb6383f726a8e04, // r = 473/128
    0x3fefffffa8621251, 0x3c56f6c856a87204, 0x3eb4f8c96f26a26a, // r = 474/128
    0x3fefffffad7a2652, 0x3c81a175c9a099fe, 0x3eb3caa61607f920, // r = 475/128
    0x3fefffffb248c39d, 0x3c89b9a417112087, 0x3eb2acee2f5ecdb8, // r = 476/128
    0x3fefffffb6d1e95d, 0x3c3fdb7ebedbaaa2, 0x3eb19ec60b1242ed, // r = 477/128
    0x3fefffffbb196132, 0x3c2ee2aa361e7bef, 0x3eb09f5cf4dd2877, // r = 478/128
    0x3fefffffbf22c1e2, 0xbc82ca97710a612d, 0x3eaf5bd95d8730d8, // r = 479/128
    0x3fefffffc2f171e3, 0x3c885edd0395f475, 0x3ead9371e2ff7c35, // r = 480/128
    0x3fefffffc688a9cf, 0xbc8b990b8b48d515, 0x3eabe41de54d155a, // r = 481/128
    0x3fefffffc9eb76ac, 0xbc87833edaf09bb3, 0x3eaa4c89e08ef4f3, // r = 482/128
    0x3fefffffcd1cbc28, 0xbc6e818e523bd04d, 0x3ea8cb738399b12c, // r = 483/128
    0x3fefffffd01f36af, 0xbc8d41915db16d51, 0x3ea75fa8dbc84bec, // r = 484/128
    0x3fefffffd2f57d68, 0xbc76188df0f81646, 0x3ea608078a70dcbc, // r = 485/128
    0x3fefffffd5a2041f, 0x3c7f32dfc3e826fe, 0x3ea4c37c0394d094, // r = 486/128
    0x3fefffffd8271d12, 0x3c843da55589d967, 0x3ea39100d5687bfe, // r = 487/128
    0x3fefffffda86faa9, 0xbc7d230252d68f25, 0x3ea26f9df8519bd7, // r = 488/128
    0x3fefffffdcc3b117, 0x3c7ebfc0180fb700, 0x3ea15e6827001f18, // r = 489/128
    0x3fefffffdedf37ed, 0x3c8c96955451d4a7, 0x3ea05c803e4831c1, // r = 490/128
    0x3fefffffe0db6b91, 0xbc716ad7256ede71, 0x3e9ed22548cffd35, // r = 491/128
    0x3fefffffe2ba0ea5, 0xbc826cd790893493, 0x3e9d06ad6ecdf971, // r = 492/128
    0x3fefffffe47ccb60, 0x3c77d737aa37df2f, 0x3e9b551c847fbc96, // r = 493/128
    0x3fefffffe62534d4, 0xbc80cbbd08333ea2, 0x3e99bc09f112b494, // r = 494/128
    0x3fefffffe7b4c81e, 0x3c7a038abcf46046, 0x3e983a1ff0aa239d, // r = 495/128
    0x3fefffffe92ced93, 0xbc8d2db2ecfe14ae, 0x3e96ce1aa3fd7bdd, // r = 496/128
    0x3fefffffea8ef9cf, 0xbc658bff26b426cb, 0x3e9576c72b514859, // r = 497/128
    0x3fefffffebdc2ec6, 0xbc7db9f07a079e23, 0x3e943302cc4a0da8, // r = 498/128
    0x3fefffffed15bcba, 0xbc878e654741524e, 0x3e9301ba221dc9bb, // r = 499/128
    0x3fefffffee3cc32c, 0x3c7e429188c25b27, 0x3e91e1e857adc568, // r = 500/128
    0x3fefffffef5251c2, 0xbc8cf0ad23cee028, 0x3e90d2966b1746f7, // r = 501/128
    0x3feffffff0576917, 0x3c8491891c992670, 0x3e8fa5b4f49cc6b2, // r = 502/128
    0x3feffffff14cfb92, 0xbc8284d0eb6da0db, 0x3e8dc3ae30b55c16, // r = 503/128
    0x3feffffff233ee1d, 0x3c8db123ed17221d, 0x3e8bfd7555a3bd68, // r = 504/128
    0x3feffffff30d18e8, 0x3c7b08a261287afe, 0x3e8a517d9e61628a, // r = 505/128
    0x3feffffff3d9480f, 0x3c84928d98b29f3d, 0x3e88be4f8f6c951f, // r = 506/128
    0x3feffffff4993c46, 0xbc7af1dac74dbae3, 0x3e874287ded49339, // r = 507/128
    0x3feffffff54dab72, 0xbc8a443df641c094, 0x3e85dcd669f2cd34, // r = 508/128
    0x3feffffff5f74141, 0xbc66333ea3f4ebdf, 0x3e848bfd38302871, // r = 509/128
    0x3feffffff6969fb8, 0xbc83d7d710423300, 0x3e834ecf8a3c124a, // r = 510/128
    0x3feffffff72c5fb6, 0xbc7d7cbe5a1f84b0, 0x3e822430f521cbcf, // r = 511/128
    0x3feffffff7b91176, 0x3c70b2865615db40, 0x3e810b1488aeb235, // r = 512/128
    0x3feffffff83d3d07, 0x3c8d2e7186a2ede4, 0x3e80027c00a263a6, // r = 513/128
    0x3feffffff8b962be, 0x3c8a5738c0ebfeb2, 0x3e7e12ee004efc37, // r = 514/128
    0x3feffffff92dfba2, 0xbc60f071d346fe4e, 0x3e7c3e44ae32b16b, // r = 515/128
    0x3feffffff99b79d2, 0xbc758ff1c4273d76, 0x3e7a854ea14102a8, // r = 516/128
    0x3feffffffa0248e8, 0xbc40b4ad66cc9c9f, 0x3e78e6761569f45d, // r = 517/128
    0x3feffffffa62ce54, 0x3c89f27ae54af29b, 0x3e77603bac345f65, // r = 518/128
    0x3feffffffabd69b4, 0x3c8c369726352032, 0x3e75f1353cdad001, // r = 519/128
    0x3feffffffb127525, 0x3c8504f382db4102, 0x3e74980cb3c80949, // r = 520/128
    0x3feffffffb624592, 0x3c87ef8d14ac29ae, 0x3e73537f00b6ad4d, // r = 521/128
    0x3feffffffbad2aff, 0xbc57a22d4f92b23a, 0x3e72225b12bffc68, // r = 522/128
    0x3feffffffbf370cd, 0xbc8c1a3dc6c4e940, 0x3e710380e1adb7e9, // r = 523/128
    0x3feffffffc355dfd, 0x3c688cb60fd8541c, 0x3e6febc107d5efaa, // r = 524/128
    0x3feffffffc733572, 0xbc89dc356bef7b3a, 0x3e6df0f2a0ee6947, // r = 525/128
    0x3feffffffcad3626, 0xbc8aa7cc1ccf12bf, 0x3e6c14b2188bcee4, // r = 526/128
    0x3feffffffce39b67, 0x3c7ae4f9c5219152, 0x3e6a553644f7f07d, // r = 527/128
    0x3feffffffd169d0c, 0x3c870a2bfb068e6f, 0x3e68b0cfce0579e0, // r = 528/128
    0x3feffffffd466fa5, 0xbc7070d950a4e92a, 0x3e6725e7c5dd20f7, // r = 529/128
    0x3feffffffd7344aa, 0x3c4aba71432b166d, 0x3e65b2fe547a1340, // r = 530/128
    0x3feffffffd9d4aab, 0x3c8c905b8c158814, 0x3e6456a974e92e93, // r = 531/128
    0x3feffffffdc4ad7a, 0xbc8d75de78779663, 0x3e630f93c3699078, // r = 532/128
    0x3feffffffde9964e, 0xbc889afdfe4115f9, 0x3e61dc7b5b978cf8, // r = 533/128
    0x3feffffffe0c2bf0, 0xbc79e22663454f4d, 0x3e60bc30c5d52f15, // r = 534/128
    0x3feffffffe2c92db, 0xbc734669559a42f1, 0x3e5f5b2be65a0c7f, // r = 535/128
    0x3feffffffe4aed5e, 0x3c4389c0f32ad0f4, 0x3e5d5f3a8dea7357, // r = 536/128
    0x3feffffffe675bbd, 0x3c3d81f561007173, 0x3e5b82915b03515b, // r = 537/128
    0x3feffffffe81fc4e, 0x3c79c9463f1358d1, 0x3e59c3517e789488, // r = 538/128
    0x3feffffffe9aeb97, 0x3c6fef47634853b2, 0x3e581fb7df06136e, // r = 539/128
    0x3feffffffeb24467, 0x3c8bff89ef337f19, 0x3e56961b8d641d06, // r = 540/128
    0x3feffffffec81ff2, 0x3c84ec5d2ccf1eaf, 0x3e5524ec4d916cae, // r = 541/128
    0x3feffffffedc95e7, 0xbc8efc2e68b9218d, 0x3e53cab1343d18d1, // r = 542/128
    0x3feffffffeefbc85, 0xbc6569d7e334e4a2, 0x3e52860757487a01, // r = 543/128
    0x3fefffffff01a8b6, 0x3c323370eca5ca6a, 0x3e5155a09065d4f7, // r = 544/128
    0x3fefffffff126e1e, 0x3c3fa41b81748545, 0x3e50384250e4c9fc, // r = 545/128
    0x3fefffffff221f30, 0xbc6160a69e4b8d11, 0x3e4e59890b926c78, // r = 546/128
    0x3fefffffff30cd3f, 0x3c8eea1a3f69359f, 0x3e4c642116a8a9e3, // r = 547/128
    0x3fefffffff3e8892, 0x3c5befbf8d26e5c1, 0x3e4a8e405e651ab6, // r = 548/128
    0x3fefffffff4b606f, 0xbc856c39d1ea54e0, 0x3e48d5f98114f872, // r = 549/128
    0x3fefffffff57632d, 0x3c4933c09746690e, 0x3e47397c5a66e307, // r = 550/128
    0x3fefffffff629e44, 0xbc814368515f3eb1, 0x3e45b71456c5a4c4, // r = 551/128
    0x3fefffffff6d1e56, 0xbc864d969b4be4c4, 0x3e444d26de513197, // r = 552/128
    0x3fefffffff76ef3f, 0xbc8d344e1d5108c6, 0x3e42fa31d6371537, // r = 553/128
    0x3fefffffff801c1f, 0xbc60635441b427ab, 0x3e41bcca373b7b43, // r = 554/128
    0x3fefffffff88af67, 0x3c8553ac18230acc, 0x3e40939ab853339f, // r = 555/128
    0x3fefffffff90b2e3, 0xbc7d82d94a90edd4, 0x3e3efac5187b2863, // r = 556/128
    0x3fefffffff982fc1, 0xbc80082b724f990f, 0x3e3cf1e86235d0e7, // r = 557/128
    0x3fefffffff9f2e9f, 0xbc88c4438d4ec525, 0x3e3b0a68a2128bab, // r = 558/128
    0x3fefffffffa5b790, 0x3c8694794f17af94, 0x3e39423165bc4444, // r = 559/128
    0x3fefffffffabd229, 0xbc64dbe49bec3ef2, 0x3e37974e743dea3d, // r = 560/128
    0x3fefffffffb18582, 0x3c51a0dc3b508faa, 0x3e3607e9eacd1050, // r = 561/128
    0x3fefffffffb6d844, 0xbc8c3be81714336c, 0x3e34924a74dec729, // r = 562/128
    0x3fefffffffbbd0aa, 0x3c8a4cac6d215548, 0x3e3334d19e0c2160, // r = 563/128
    0x3fefffffffc0748f, 0x3c66ef7a9caf1ec9, 0x3e31edfa3c5f5cca, // r = 564/128
    0x3fefffffffc4c96c, 0xbc78a386425cd4a8, 0x3e30bc56f1b54701, // r = 565/128
    0x3fefffffffc8d462, 0x3c80c956dab6393b, 0x3e2f3d2185e047d9, // r = 566/128
    0x3fefffffffcc9a41, 0x3c60bfbbb6614ce2, 0x3e2d26cb87945e87, // r = 567/128
    0x3fefffffffd01f89, 0xbc735e8e39884f62, 0x3e2b334fac4b9f99, // r = 568/128
    0x3fefffffffd36871, 0x3c60fb61e4ca67c9, 0x3e296076f7918d1c, // r = 569/128
    0x3fefffffffd678ed, 0xbc8f4d65c15aa10c, 0x3e27ac2d72fc2c63, // r = 570/128
    0x3fefffffffd954ae, 0xbc8c3ef3c62a03b1, 0x3e2614801550319e, // r = 571/128
    0x3fefffffffdbff2a, 0x3c749438981074bf, 0x3e24979ac8b28927, // r = 572/128
    0x3fefffffffde7ba0, 0xbc89f151bafd3e1e, 0x3e2333c68e2d0548, // r = 573/128
    0x3fefffffffe0cd16, 0xbc35aae916adb216, 0x3e21e767bce37dd7, // r = 574/128
    0x3fefffffffe2f664, 0xbc871dc3d661dc37, 0x3e20b0fc5b6d05a0, // r = 575/128
    0x3fefffffffe4fa30, 0x3c6d166bcb681c7b, 0x3e1f1e3523b41d7d, // r = 576/128
    0x3fefffffffe6daf7, 0x3c77c5e01ba7c772, 0x3e1d00de6608effe, // r = 577/128
    0x3fefffffffe89b0c, 0xbc8b3c67e6ecd407, 0x3e1b0778b7b3301b, // r = 578/128
    0x3fefffffffea3c9a, 0xbc8e589680262e59, 0x3e192fb04ec0f6cf, // r = 579/128
    0x3fefffffffebc1a9, 0x3c7e0e5facabea72, 0x3e177756ec9f78fa, // r = 580/128
    0x3fefffffffed2c21, 0x3c6e796dff5b32cc, 0x3e15dc61922d5a06, // r = 581/128
    0x3fefffffffee7dc8, 0xbc57a5e9272ba8a9, 0x3e145ce65699ff6d, // r = 582/128
    0x3fefffffffefb847, 0xbc6fcb649116508c, 0x3e12f71a5f159970, // r = 583/128
    0x3feffffffff0dd2b, 0x3c80df73e7d2fc98, 0x3e11a94ff571654f, // r = 584/128
    0x3feffffffff1ede9, 0xbc8fd594ebf9fedf, 0x3e1071f4bbea09ec, // r = 585/128
    0x3feffffffff2ebda, 0xbc87058639b1a62c, 0x3e0e9f1ff8ddd774, // r = 586/128
    0x3feffffffff3d843, 0xbc5eb7f7f3301cf1, 0x3e0c818223a202c7, // r = 587/128
    0x3feffffffff4b453, 0x3c859b25048a5ada, 0x3e0a887bd2b4404d, // r = 588/128
    0x3feffffffff58126, 0xbc789526bc5d7cae, 0x3e08b1a336c5eb6b, // r = 589/128
    0x3feffffffff63fc3, 0xbc86a286d4ff4020, 0x3e06fab63324088a, // r = 590/128
    0x3feffffffff6f121, 0xbc8522107305cdc6, 0x3e056197e30205ba, // r = 591/128
    0x3feffffffff79626, 0x3c85fbc52d650a89, 0x3e03e44e45301b92, // r = 592/128
    0x3feffffffff82fab, 0xbc74f0f9835ee654, 0x3e0281000bfe4c3f, // r = 593/128
    0x3feffffffff8be77, 0x3c3616bae25c2bcd, 0x3e0135f28f2d50b4, // r = 594/128
    0x3feffffffff94346, 0x3c865d9d9f0729db, 0x3e000187dded5975, // r = 595/128
    0x3feffffffff9bec8, 0xbc76755054655a1b, 0x3dfdc479de0ef001, // r = 596/128
    0x3feffffffffa319f, 0xbc8278fa30dce9c0, 0x3dfbad4fdad3caa1, // r = 597/128
    0x3feffffffffa9c63, 0x3c867507826b9369, 0x3df9baed3ed27ab8, // r = 598/128
    0x3feffffffffaffa4, 0xbc716fcc98b3c43f, 0x3df7ead9ce4285bb, // r = 599/128
    0x3feffffffffb5be5, 0xbc7729d6819c7f34, 0x3df63ac6b4edc88e, // r = 600/128
    0x3feffffffffbb1a2, 0xbc71e5bacc53eab2, 0x3df4a88be2a6390c, // r = 601/128
    0x3feffffffffc014e, 0x3c82a586ac34794f, 0x3df332259185f1a0, // r = 602/128
    0x3feffffffffc4b56, 0xbc87ee8182184f92, 0x3df1d5b1f3793044, // r = 603/128
    0x3feffffffffc901c, 0x3c69c951c943881d, 0x3df0916f04b6e18b, // r = 604/128
    0x3feffffffffccfff, 0x3c73dee81c77ae34, 0x3deec77101de6926, // r = 605/128
    0x3feffffffffd0b56, 0xbc6e07628b697d2d, 0x3dec960bf23153e0, // r = 606/128
    0x3feffffffffd4271, 0x3c8cce9d34f45358, 0x3dea8bd20fc65ef7, // r = 607/128
    0x3feffffffffd759d, 0x3c8f7bee7eb23420, 0x3de8a61745ec7d1d, // r = 608/128
    0x3feffffffffda520, 0x3c8e9b0ba20123ea, 0x3de6e25d0e756261, // r = 609/128
    0x3feffffffffdd13c, 0x3c5e1648f0df215a, 0x3de53e4f7d1666cb, // r = 610/128
    0x3feffffffffdfa2d, 0x3c88a5a9bad55699, 0x3de3b7c27a7ddb0e, // r = 611/128
    0x3feffffffffe202d, 0x3c8a54841f5667f2, 0x3de24caf2c32af14, // r = 612/128
    0x3feffffffffe4371, 0x3c767f6f50a4a8e9, 0x3de0fb3186804d0f, // r = 613/128
    0x3feffffffffe642a, 0x3c602d3f0eaa59df, 0x3ddf830c0bb41fd7, // r = 614/128
    0x3feffffffffe8286, 0x3c5a49a56b5fd4f2, 0x3ddd3c0f1a91c846, // r = 615/128
    0x3feffffffffe9eb0, 0xbc5ea527e0bef1ec, 0x3ddb1e5acf351d87, // r = 616/128
    0x3feffffffffeb8d0, 0xbc8bc137cf58ed35, 0x3dd92712d259ce66, // r = 617/128
    0x3feffffffffed10a, 0x3c1f9b89afb31a32, 0x3dd7538c60a04476, // r = 618/128
    0x3feffffffffee782, 0xbc7fdba48a68eb7f, 0x3dd5a14b04b47879, // r = 619/128
    0x3feffffffffefc57, 0xbc68225a9658f48d, 0x3dd40dfd87456f4c, // r = 620/128
    0x3fefffffffff0fa7, 0x3c84fba8363f07d3, 0x3dd2977b1172b9d5, // r = 621/128
    0x3fefffffffff218f, 0xbc7a8bedc5d782a6, 0x3dd13bc07e891491, // r = 622/128
    0x3fefffffffff3227, 0x3c70eee8f0e82a63, 0x3dcff1dbb4300811, // r = 623/128
    0x3fefffffffff4188, 0x3c87a2cb3d056eac, 0x3dcd9a880f306bd8, // r = 624/128
    0x3fefffffffff4fc9, 0xbc747829258a5227, 0x3dcb6e45220b55e0, // r = 625/128
    0x3fefffffffff5cfd, 0x3c83e2f7c50e0e06, 0x3dc96a0b33f2c4da, // r = 626/128
    0x3fefffffffff6939, 0x3c65c2dfa9407407, 0x3dc78b07e9e924ac, // r = 627/128
    0x3fefffffffff748e, 0x3c6ae15e3604479f, 0x3dc5ce9ab1670dd2, // r = 628/128
    0x3fefffffffff7f0d, 0x3c571225b850b391, 0x3dc4325167006bb0, // r = 629/128
    0x3fefffffffff88c5, 0x3c898f6f87e6cbf0, 0x3dc2b3e53538ff3f, // r = 630/128
    0x3fefffffffff91c6, 0xbc8bec48816d7d0f, 0x3dc15137a7f44864, // r = 631/128
    0x3fefffffffff9a1b, 0xbc66a87270d2450e, 0x3dc0084ff125639d, // r = 632/128
    0x3fefffffffffa1d2, 0xbc7149ce20f5c96c, 0x3dbdaeb0b7311ec7, // r = 633/128
    0x3fefffffffffa8f6, 0xbc53e4c35b0f6472, 0x3dbb7937d1c40c53, // r = 634/128
    0x3fefffffffffaf92, 0xbc660d86c3f66c96, 0x3db96d082f59ab06, // r = 635/128
    0x3fefffffffffb5b0, 0xbc850fb1911906e4, 0x3db7872d9fa10aad, // r = 636/128
    0x3fefffffffffbb58, 0x3c8df18cd5245226, 0x3db5c4e8e37bc7d0, // r = 637/128
    0x3fefffffffffc095, 0xbc6f4521a86cdbab, 0x3db423ac0df49a40, // r = 638/128
    0x3fefffffffffc56d, 0xbc7229819bc5c8b5, 0x3db2a117230ad284, // r = 639/128
    0x3fefffffffffc9e8, 0xbc7a759f7738935f, 0x3db13af4f04f9998, // r = 640/128
    0x3fefffffffffce0d, 0xbc8db603aa42dc6b, 0x3dafde703724e560, // r = 641/128
    0x3fefffffffffd1e1, 0x3c8c5dc651ea7d57, 0x3dad77f0c82e7641, // r = 642/128
    0x3fefffffffffd56c, 0x3c8a7840838ef672, 0x3dab3ee02611d7dd, // r = 643/128
    0x3fefffffffffd8b3, 0xbc65182469c21372, 0x3da92ff33023d5bd, // r = 644/128
    0x3fefffffffffdbba, 0x3c4dcb0ba39ea4f1, 0x3da7481a9e69f53f, // r = 645/128
    0x3fefffffffffde86, 0x3c8d0167871192e0, 0x3da5847eda620959, // r = 646/128
    0x3fefffffffffe11d, 0xbc8ca1d8625ea45b, 0x3da3e27c1fcc74bd, // r = 647/128
    0x3fefffffffffe380, 0x3c87ce07114e4fe0, 0x3da25f9ee0b923dc, // r = 648/128
    0x3fefffffffffe5b6, 0xbc85bac4ca950d46, 0x3da0f9a068653200, // r = 649/128
    0x3fefffffffffe7c0, 0xbc6b5336a8a00d3c, 0x3d9f5cc7718082b0, // r = 650/128
    0x3fefffffffffe9a2, 0x3c829c7729cfc554, 0x3d9cf7e53d6a2ca5, // r = 651/128
    0x3fefffffffffeb60, 0xbc74d3f53e684c68, 0x3d9ac0f5f3229372, // r = 652/128
    0x3fefffffffffecfb, 0x3c830b9a7ba3be62, 0x3d98b498644847ea, // r = 653/128
    0x3fefffffffffee77, 0x3c7dd4e791d69b94, 0x3d96cfa9bcca59dc, // r = 654/128
    0x3fefffffffffefd6, 0x3c409d1b5f2cfe41, 0x3d950f411d4fd2cd, // r = 655/128
    0x3feffffffffff11a, 0xbc73eafccbc6e8b7, 0x3d9370ab8327af5e, // r = 656/128
    0x3feffffffffff245, 0xbc7fb2ccd29f7163, 0x3d91f167f88c6b6e, // r = 657/128
    0x3feffffffffff359, 0xbc880d81fe53da06, 0x3d908f24085d4597, // r = 658/128
    0x3feffffffffff457, 0x3c7a2069ff0b3a39, 0x3d8e8f70e181d61a, // r = 659/128
    0x3feffffffffff542, 0x3c6b57ed63ed8087, 0x3d8c324c20e337dc, // r = 660/128
    0x3feffffffffff61b, 0xbc762e05aa1fa4e8, 0x3d8a03261574b54e, // r = 661/128
    0x3feffffffffff6e3, 0xbc8032fa4c0fcc60, 0x3d87fe903cdf5855, // r = 662/128
    0x3feffffffffff79b, 0x3c72d3d657a45f95, 0x3d86215c58da3450, // r = 663/128
    0x3feffffffffff845, 0x3c7b0edc5a89ab8f, 0x3d846897d4b69fc6, // r = 664/128
    0x3feffffffffff8e2, 0x3c5201bdbbcd1061, 0x3d82d1877d731b7b, // r = 665/128
    0x3feffffffffff973, 0xbc87936adf17a8cc, 0x3d8159a386b11517, // r = 666/128
    0x3feffffffffff9f8, 0xbc5fd3cc92a9dc3f, 0x3d7ffd27ae9393ce, // r = 667/128
    0x3feffffffffffa73, 0xbc76fead614b795f, 0x3d7d7c593130dd0b, // r = 668/128
    0x3feffffffffffae4, 0x3c64960656807c3a, 0x3d7b2cd607c79bcf, // r = 669/128
    0x3feffffffffffb4c, 0x3c8d5c96fa89483d, 0x3d790ae4d3405651, // r = 670/128
    0x3feffffffffffbad, 0xbc8707280e6cf168, 0x3d771312dd1759e2, // r = 671/128
    0x3feffffffffffc05, 0x3c807ba96a6b2e1a, 0x3d75422ef5d8949d, // r = 672/128
    0x3feffffffffffc57, 0xbc6aafeee316d510, 0x3d739544b0ecc957, // r = 673/128
    0x3feffffffffffca2, 0x3c6863ea455102bb, 0x3d720997f73e73dd, // r = 674/128
    0x3feffffffffffce7, 0x3c86bff83631be4b, 0x3d709ca0eaacd277, // r = 675/128
    0x3feffffffffffd27, 0x3c719e1a84064c3c, 0x3d6e9810295890ec, // r = 676/128
    0x3feffffffffffd62, 0xbc70e8ebc44a8d4a, 0x3d6c2b45b5aa4a1d, // r = 677/128
    0x3feffffffffffd98, 0xbc5ed675ca96bb83, 0x3d69eee068fa7596, // r = 678/128
    0x3feffffffffffdca, 0xbc8221c2c605082e, 0x3d67df2b399c10a8, // r = 679/128
    0x3feffffffffffdf8, 0xbc8dcf8b10ff973b, 0x3d65f8b87a31bd85, // r = 680/128
    0x3feffffffffffe22, 0xbc83107ae5ad1388, 0x3d64385c96e9a2d9, // r = 681/128
    0x3feffffffffffe49, 0xbc8f972f57451ddb, 0x3d629b2933ef4cbc, // r = 682/128
    0x3feffffffffffe6c, 0x3c7b01cea027759c, 0x3d611e68a6378f8a, // r = 683/128
    0x3feffffffffffe8d, 0x3c5e766e2c80135c, 0x3d5f7f338086a86b, // r = 684/128
    0x3feffffffffffeab, 0x3c81b54013b943f5, 0x3d5cf8d7d9ce040a, // r = 685/128
    0x3feffffffffffec7, 0x3c61e84eafe7e3a3, 0x3d5aa577251ae485, // r = 686/128
    0x3feffffffffffee1, 0xbc87a423dc382e13, 0x3d58811d739efb5f, // r = 687/128
    0x3feffffffffffef8, 0x3c714be6226402c7, 0x3d568823e52970be, // r = 688/128
    0x3fefffffffffff0e, 0xbc803cfed5897880, 0x3d54b72ae68e8b4c, // r = 689/128
    0x3fefffffffffff22, 0xbc88b1db5aaab19d, 0x3d530b14dbe876bc, // r = 690/128
    0x3fefffffffffff34, 0xbc6f74c4b6ac0f0b, 0x3d5181012ef86610, // r = 691/128
    0x3fefffffffffff45, 0xbc85948eec884dfa, 0x3d501647ba798745, // r = 692/128
    0x3fefffffffffff54, 0x3c66bc3e4a16159c, 0x3d4d90e917701675, // r = 693/128
    0x3fefffffffffff62, 0x3c80ddce7ed0bd09, 0x3d4b2a87e86d0c8a, // r = 694/128
    0x3fefffffffffff6f, 0x3c825c8d1b0cadec, 0x3d48f53dcb377293, // r = 695/128
    0x3fefffffffffff7b, 0x3c800fa07f7fb612, 0x3d46ed2f2515e933, // r = 696/128
    0x3fefffffffffff86, 0x3c7ec97d53525ff4, 0x3d450ecc9ed47f19, // r = 697/128
    0x3fefffffffffff90, 0x3c855c293eaafbfa, 0x3d4356cd5ce7799e, // r = 698/128
    0x3fefffffffffff9a, 0xbc896ed9b83966dc, 0x3d41c229a587ab78, // r = 699/128
    0x3fefffffffffffa2, 0x3c6d07509a1a9433, 0x3d404e15ecc7f3f6, // r = 700/128
    0x3fefffffffffffaa, 0xbc62a66be2a10878, 0x3d3deffc7e6a6017, // r = 701/128
    0x3fefffffffffffb1, 0x3c699f34d0408a44, 0x3d3b7b040832f310, // r = 702/128
    0x3fefffffffffffb8, 0xbc843a112d0465e4, 0x3d3938e021f36d76, // r = 703/128
    0x3fefffffffffffbe, 0xbc8182b326b228dc, 0x3d37258610b3b233, // r = 704/128
    0x3fefffffffffffc3, 0x3c815c4e40512573, 0x3d353d3bfc82a909, // r = 705/128
    0x3fefffffffffffc8, 0x3c86f819e244948b, 0x3d337c92babdc2fd, // r = 706/128
    0x3fefffffffffffcd, 0x3c4b112c5b81c5c8, 0x3d31e06010120f6a, // r = 707/128
    0x3fefffffffffffd1, 0x3c83b6fc0b729758, 0x3d3065b9616170d4, // r = 708/128
    0x3fefffffffffffd5, 0x3c7e199655802547, 0x3d2e13dd96b3753b, // r = 709/128
    0x3fefffffffffffd9, 0xbc74e7a2ac9fc6c2, 0x3d2b950d32467392, // r = 710/128
    0x3fefffffffffffdc, 0x3c71d19e1333669a, 0x3d294a72263259a5, // r = 711/128
    0x3fefffffffffffdf, 0x3c75669e670f914b, 0x3d272fd93e036cdc, // r = 712/128
    0x3fefffffffffffe2, 0xbc5d1f75a4e07b6d, 0x3d254164576929ab, // r = 713/128
    0x3fefffffffffffe4, 0x3c8f35c4733d45a0, 0x3d237b83c521fe96, // r = 714/128
    0x3fefffffffffffe7, 0xbc7710809d3b3817, 0x3d21daf033182e96, // r = 715/128
    0x3fefffffffffffe9, 0xbc55fe91226dd51a, 0x3d205ca50205d26a, // r = 716/128
    0x3fefffffffffffeb, 0xbc65a7c77fab4819, 0x3d1dfbb6235639fa, // r = 717/128
    0x3fefffffffffffed, 0xbc8294f382eedbdc, 0x3d1b7807e294781f, // r = 718/128
    0x3fefffffffffffee, 0x3c869d353d808d57, 0x3d19298add70a734, // r = 719/128
    0x3feffffffffffff0, 0xbc720ef3618f2d54, 0x3d170beaf9c7ffb6, // r = 720/128
    0x3feffffffffffff1, 0x3c7e70c22b1f691c, 0x3d151b2cd6709222, // r = 721/128
    0x3feffffffffffff3, 0xbc8ff720da15c121, 0x3d1353a6cf7f7fff, // r = 722/128
    0x3feffffffffffff4, 0xbc85f7f3d2a4183b, 0x3d11b1fa8cbe84a7, // r = 723/128
    0x3feffffffffffff5, 0xbc8238f8ed17d9b4, 0x3d10330f0fd69921, // r = 724/128
    0x3feffffffffffff6, 0xbc8434f3be739bb9, 0x3d0da81670f96f9b, // r = 725/128
    0x3feffffffffffff7, 0xbc8b71952012122f, 0x3d0b24a16b4d09aa, // r = 726/128
    0x3feffffffffffff7, 0x3c88816698f636c7, 0x3d08d6eeb6efdbd6, // r = 727/128
    0x3feffffffffffff8, 0x3c70160ef15c497d, 0x3d06ba91ac734786, // r = 728/128
    0x3feffffffffffff9, 0xbc78ec4d79da8a33, 0x3d04cb7966770ab5, // r = 729/128
    0x3feffffffffffff9, 0x3c8b549b8f3e3a41, 0x3d0305e9721d0981, // r = 730/128
    0x3feffffffffffffa, 0xbc21470a04414945, 0x3d01667311fff70a, // r = 731/128
    0x3feffffffffffffb, 0xbc8efa4d64f59f62, 0x3cffd3de10d62855, // r = 732/128
    0x3feffffffffffffb, 0xbc31006e7dae801f, 0x3cfd1aefbcd48d0c, // r = 733/128
    0x3feffffffffffffb, 0x3c8b4f28c97f891b, 0x3cfa9cc93c25aca9, // r = 734/128
    0x3feffffffffffffc, 0xbc7678f61b2c1e05, 0x3cf85487ee3ea735, // r = 735/128
    0x3feffffffffffffc, 0x3c78115fd1b12786, 0x3cf63daf8b4b1e0c, // r = 736/128
    0x3feffffffffffffd, 0xbc8eb20402cdb4ac, 0x3cf45421e69a6ca1, // r = 737/128
    0x3feffffffffffffd, 0xbc76826d9e903415, 0x3cf294175802d99a, // r = 738/128
    0x3feffffffffffffd, 0x3c6a0b60bda55d4b, 0x3cf0fa17bf41068f, // r = 739/128
    0x3feffffffffffffd, 0x3c86be96953fe014, 0x3cef05e82aae2bb9, // r = 740/128
    0x3feffffffffffffe, 0xbc8a6c9af8df031e, 0x3cec578101b29058, // r = 741/128
    0x3feffffffffffffe, 0xbc79c050c56d0d6f, 0x3ce9e39dc5dd2f7c, // r = 742/128
    0x3feffffffffffffe, 0xbc3001dd9c7cce58, 0x3ce7a553a728bbf2, // r = 743/128
    0x3feffffffffffffe, 0x3c759ab24e589a30, 0x3ce5982008db1304, // r = 744/128
    0x3feffffffffffffe, 0x3c851f8e8dfcc31d, 0x3ce3b7e00422e51b, // r = 745/128
    0x3feffffffffffffe, 0x3c8e8c14d22e2039, 0x3ce200c898d9ee3e, // r = 746/128
    0x3fefffffffffffff, 0xbc88d9618a48fae5, 0x3ce06f5f7eb65a56, // r = 747/128
    0x3fefffffffffffff, 0xbc80fecc5ed770de, 0x3cde00e9148a1d25, // r = 748/128
    0x3fefffffffffffff, 0xbc73a754b0225eb8, 0x3cdb623734024e92, // r = 749/128
    0x3fefffffffffffff, 0xbc5a4702e8f38cea, 0x3cd8fd4e01891bf8, // r = 750/128
    0x3fefffffffffffff, 0x3c557b22ea6da6fa, 0x3cd6cd44c7470d89, // r = 751/128
    0x3fefffffffffffff, 0x3c70439397b5f70a, 0x3cd4cd9c04158cd7, // r = 752/128
    0x3fefffffffffffff, 0x3c7a33c480966d4f, 0x3cd2fa34bf5c8344, // r = 753/128
    0x3fefffffffffffff, 0x3c81a2438902abb6, 0x3cd14f4890ff2461, // r = 754/128
    0x3fefffffffffffff, 0x3c85c49c278b9ef3, 0x3ccf92c49dfa4df5, // r = 755/128
    0x3fefffffffffffff, 0x3c8989c6c5d51227, 0x3ccccaaea71ab0df, // r = 756/128
    0x3fefffffffffffff, 0x3c8cf9dc0ebf8a6b, 0x3cca40829f001197, // r = 757/128
    0x3ff0000000000000, 0xbc8fe3bcf4629fea, 0x3cc7eef13b59e96c, // r = 758/128
    0x3ff0000000000000, 0xbc8d083fda665164, 0x3cc5d11e1a252bf5, // r = 759/128
    0x3ff0000000000000, 0xbc8a6d7d18831888, 0x3cc3e296303b2297, // r = 760/128
    0x3ff0000000000000, 0xbc880dcd6603df1b, 0x3cc21f47009f43ce, // r = 761/128
    0x3ff0000000000000, 0xbc85e4062d5b6a4e, 0x3cc083768c5e4542, // r = 762/128
    0x3ff0000000000000, 0xbc83eb6ef47c2758, 0x3cbe1777d831265f, // r = 763/128
    0x3ff0000000000000, 0xbc821fb7a81c5444, 0x3cbb69f10b0191b5, // r = 764/128
    0x3ff0000000000000, 0xbc807cefb734d68b, 0x3cb8f8a3a05b5b53, // r = 765/128
    0x3ff0000000000000, 0xbc7dfefbdb19ac7e, 0x3cb6be573c40c8e7, // r = 766/128
    0x3ff0000000000000, 0xbc7b4831fb123440, 0x3cb4b645ba991fdb, // r = 767/128
    0x3ff0000000000000, 0xbc78cf81557d20b6, 0x3cb2dc119095729f, // r = 768/128
];
