//! Tests of `vmath`: accuracy against a double-double reference (and a comparison with
//! `libm`), special values, scalar against slice kernels, and golden digests that pin the
//! output bits so that the same test on wasm32 proves the bits are the platform's too.
//!
//! The reference is self-contained double-double arithmetic (about 100 bits), itself
//! checked against values computed with mpmath at 80 digits (`MP_*` below). Its relative
//! error is below 2^-90 everywhere it is used, so the measured errors are exact to far
//! better than 10^-6 ulp.
//!
//! In a release build each accuracy test takes 10^7 points per function (spread over the
//! whole domain and dense in the hard regions); a debug build (the wasm tests under
//! `wasm-pack test`, which builds in debug) takes 1/50 of that.

extern crate std;

use std::boxed::Box;
use std::println;
use std::vec::Vec;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use super::*;

/// Points per function in an accuracy test.
const N_POINTS: usize = if cfg!(debug_assertions) {
    200_000
} else {
    10_000_000
};

// ---------------------------------------------------------------------------------------
// Double-double arithmetic
// ---------------------------------------------------------------------------------------

#[derive(Clone, Copy, Debug)]
struct Dd {
    hi: f64,
    lo: f64,
}

const fn dd(hi: f64, lo: f64) -> Dd {
    Dd { hi, lo }
}

fn dd_from_bits(b: [u64; 2]) -> Dd {
    dd(f64::from_bits(b[0]), f64::from_bits(b[1]))
}

fn split(a: f64) -> (f64, f64) {
    let t = 134217729.0 * a;
    let hi = t - (t - a);
    (hi, a - hi)
}

/// Dekker's exact product (no FMA): `p + e == a * b` when nothing under- or overflows.
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

impl Dd {
    fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        let (t, f) = two_sum(self.lo, o.lo);
        let (s, e) = fast_two_sum(s, e + t);
        let (s, e) = fast_two_sum(s, e + f);
        dd(s, e)
    }
    fn add_d(self, b: f64) -> Dd {
        let (s, e) = two_sum(self.hi, b);
        let (s, e) = fast_two_sum(s, e + self.lo);
        dd(s, e)
    }
    fn neg(self) -> Dd {
        dd(-self.hi, -self.lo)
    }
    fn mul(self, o: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, o.hi);
        let (p, e) = fast_two_sum(p, e + (self.hi * o.lo + self.lo * o.hi));
        dd(p, e)
    }
    fn mul_d(self, b: f64) -> Dd {
        let (p, e) = two_prod(self.hi, b);
        let (p, e) = fast_two_sum(p, e + self.lo * b);
        dd(p, e)
    }
    fn div_d(self, b: f64) -> Dd {
        let q1 = self.hi / b;
        let (p, pe) = two_prod(q1, b);
        let rem = ((self.hi - p) - pe) + self.lo;
        let q2 = rem / b;
        let (q, e) = fast_two_sum(q1, q2);
        dd(q, e)
    }
}

/// `x * 2^e`, exact whenever the result is representable (done in steps).
fn ldexp(mut x: f64, mut e: i32) -> f64 {
    while e > 1000 {
        x *= f64::from_bits((1023 + 1000) << 52);
        e -= 1000;
    }
    while e < -1000 {
        x *= f64::from_bits((1023 - 1000) << 52);
        e += 1000;
    }
    x * f64::from_bits(((1023 + e) as u64) << 52)
}

/// floor(log2 |x|) for a finite nonzero double (subnormals included).
fn ilogb(x: f64) -> i32 {
    let b = x.to_bits() & !SIGN;
    let e = (b >> 52) as i32;
    if e == 0 {
        -1023 - (b.leading_zeros() as i32 - 12)
    } else {
        e - 1023
    }
}

const ONE: Dd = dd(1.0, 0.0);

/// The exact rounding error, in ulps of the exact value, of `ours` against the reference
/// `(v.hi + v.lo) 2^e` (`v` normalized, nonzero unless the exact value is 0).
fn ulp_error(ours: f64, v: Dd, e: i32) -> f64 {
    if v.hi == 0.0 {
        return if ours == 0.0 { 0.0 } else { f64::INFINITY };
    }
    if !ours.is_finite() {
        return f64::INFINITY;
    }
    let os = ldexp(ours, -e);
    let mut ev = ilogb(v.hi);
    if v.hi.abs() == ldexp(1.0, ev) && (v.lo < 0.0) == (v.hi > 0.0) && v.lo != 0.0 {
        ev -= 1;
    }
    let ulp_exp = core::cmp::max(ev + e, -1022) - 52 - e;
    let diff = (os - v.hi) - v.lo;
    ldexp(diff.abs(), -ulp_exp)
}

/// Distance in ulps between two doubles of the same sign, counted in representable
/// numbers (0 for equal, including two NaNs).
fn ulp_distance(a: f64, b: f64) -> u64 {
    if a == b || (a.is_nan() && b.is_nan()) {
        return 0;
    }
    if a.is_nan() || b.is_nan() || (a < 0.0) != (b < 0.0) && a != 0.0 && b != 0.0 {
        return u64::MAX;
    }
    let (x, y) = (a.to_bits() & !SIGN, b.to_bits() & !SIGN);
    x.abs_diff(y)
}

// ---------------------------------------------------------------------------------------
// The reference
// ---------------------------------------------------------------------------------------

/// Number of Taylor coefficients per grid point of the erf reference.
const ERF_K: usize = 13;

struct Reference {
    /// 2^(j/256), j in 0..256.
    exp2: Box<[Dd; 256]>,
    /// log(1 + j/128), j in -64..=64 (index j + 64).
    logc: Box<[Dd; 129]>,
    /// For r = i/64, i in 0..=384: erf(r), then erf'(r) a_k(r) for k in 1..=ERF_K.
    erf: Vec<[Dd; ERF_K + 1]>,
    two_over_sqrt_pi: Dd,
}

fn ln2_part(i: usize) -> f64 {
    f64::from_bits(LN2_P[i])
}

/// exp of a double-double with |r| < 1, Taylor to 2^-110 (slow, for tables only).
fn exp_slow(r: Dd) -> Dd {
    let mut sum = ONE;
    let mut term = ONE;
    for n in 1..60 {
        term = term.mul(r).div_d(n as f64);
        sum = sum.add(term);
        if term.hi.abs() < 1e-36 {
            break;
        }
    }
    sum
}

/// log1p(u) = u (1 - u/2 + u^2/3 - u^3/4 + u^4/5 - ...) for small u, the first five
/// coefficients in double-double and the tail (up to u^(n-1)/n) in double.
fn log1p_series(u: Dd, uh: f64, n: i32) -> Dd {
    let mut t = 0.0;
    for k in (6..=n).rev() {
        let ck = if k % 2 == 0 { -1.0 } else { 1.0 } / k as f64;
        t = ck + uh * t;
    }
    let mut a = ONE.div_d(5.0).add(u.mul_d(t));
    for k in [-4.0, 3.0, -2.0, 1.0] {
        a = ONE.div_d(k).add(u.mul(a));
    }
    u.mul(a)
}

impl Reference {
    fn new() -> Reference {
        let (h, l) = fast_two_sum(ln2_part(0), ln2_part(1));
        let ln2 = dd(h, l).add_d(ln2_part(2));
        let mut exp2 = Box::new([ONE; 256]);
        for (j, e) in exp2.iter_mut().enumerate() {
            *e = exp_slow(ln2.mul_d(j as f64 / 256.0));
        }
        // log c = 2 atanh(s), s = (c - 1)/(c + 1) = j/(256 + j).
        let mut logc = Box::new([dd(0.0, 0.0); 129]);
        for j in -64i32..=64 {
            let s = dd(j as f64, 0.0).div_d(256.0 + j as f64);
            let s2 = s.mul(s);
            let mut pow = s;
            let mut sum = s;
            for n in 1..80 {
                pow = pow.mul(s2);
                let t = pow.div_d((2 * n + 1) as f64);
                sum = sum.add(t);
                if t.hi.abs() < 1e-36 {
                    break;
                }
            }
            logc[(j + 64) as usize] = sum.mul_d(2.0);
        }
        let two_over_sqrt_pi = dd_from_bits(TWO_OVER_SQRT_PI_DD);
        let mut reference = Reference {
            exp2,
            logc,
            erf: Vec::new(),
            two_over_sqrt_pi,
        };
        for i in 0..=384 {
            let r = i as f64 / 64.0;
            // scale = 2/sqrt(pi) e^(-r^2), r^2 exact.
            let (ev, ek) = reference.exp(-(r * r));
            let scale = two_over_sqrt_pi.mul(ev).mul_d(ldexp(1.0, ek));
            // erf(r) = scale * sum 2^n r^(2n+1) / (1 3 5 ... (2n+1)): positive terms.
            let mut term = dd(r, 0.0);
            let mut sum = term;
            for n in 0..400 {
                term = term.mul_d(2.0 * r * r).div_d((2 * n + 3) as f64);
                sum = sum.add(term);
                if term.hi < 1e-34 * sum.hi {
                    break;
                }
            }
            let mut row = [dd(0.0, 0.0); ERF_K + 1];
            row[0] = scale.mul(sum);
            // a_k = (-1)^(k-1) H_(k-1)(r) / k!, Hermite by the recurrence.
            let mut h_prev = ONE; // H_0
            let mut h = dd(2.0 * r, 0.0); // H_1
            let mut fact = 1.0;
            for (k, slot) in row.iter_mut().enumerate().skip(1) {
                fact *= k as f64;
                let hk = if k == 1 { h_prev } else { h };
                let a = hk.div_d(if k % 2 == 1 { fact } else { -fact });
                *slot = scale.mul(a);
                if k >= 2 {
                    let n = (k - 1) as f64;
                    let next = h.mul_d(2.0 * r).add(h_prev.mul_d(-2.0 * n));
                    h_prev = h;
                    h = next;
                }
            }
            reference.erf.push(row);
        }
        reference
    }

    /// `e^x = v 2^k` for x in [-746, 710].
    fn exp(&self, x: f64) -> (Dd, i32) {
        let n = (x * (256.0 / core::f64::consts::LN_2) + SHIFT) - SHIFT;
        let ni = n as i64;
        let (k, j) = ((ni >> 8) as i32, (ni & 255) as usize);
        let a = x - n * (ln2_part(0) / 256.0);
        let (bh, bl) = two_sum(a, -n * (ln2_part(1) / 256.0));
        let r = dd(bh, bl).add_d(-n * (ln2_part(2) / 256.0));
        let rh = r.hi;
        let t = 1.0 / 24.0
            + rh * (1.0 / 120.0
                + rh * (1.0 / 720.0 + rh * (1.0 / 5040.0 + rh * (1.0 / 40320.0 + rh / 362880.0))));
        let a = ONE.div_d(6.0).add(r.mul_d(t));
        let a = dd(0.5, 0.0).add(r.mul(a));
        let a = ONE.add(r.mul(a));
        let a = ONE.add(r.mul(a));
        (self.exp2[j].mul(a), k)
    }

    /// log(x) for finite x > 0.
    fn log(&self, x: f64) -> Dd {
        let (x, eadj) = if x < f64::MIN_POSITIVE {
            (x * ldexp(1.0, 64), -64)
        } else {
            (x, 0)
        };
        let bits = x.to_bits();
        let mut e = ((bits >> 52) as i32) - 1023 + eadj;
        let mut m = f64::from_bits((bits & ((1u64 << 52) - 1)) | (1023u64 << 52));
        if m > core::f64::consts::SQRT_2 {
            m *= 0.5;
            e += 1;
        }
        let jf = ((m - 1.0) * 128.0 + SHIFT) - SHIFT;
        let c = 1.0 + jf / 128.0;
        let u = dd(m - c, 0.0).div_d(c);
        let uh = u.hi;
        // log1p(u) = u (1 + u (-1/2 + u (1/3 + u t))), t = sum_(k>=4) (-1)^(k+1) u^(k-4)/k.
        let l = log1p_series(u, uh, 16);
        let ef = e as f64;
        let eln2 = dd(ef * ln2_part(0), 0.0)
            .add_d(ef * ln2_part(1))
            .add_d(ef * ln2_part(2));
        eln2.add(self.logc[(jf as i32 + 64) as usize]).add(l)
    }

    /// log1p(x) for finite x > -1.
    fn log1p(&self, x: f64) -> (Dd, i32) {
        if x.abs() < ldexp(1.0, -60) {
            // x - x^2/2, scaled so that nothing underflows.
            let s = if x.abs() < ldexp(1.0, -400) { 600 } else { 0 };
            let xs = ldexp(x, s);
            return (dd(xs, 0.0).add_d(-0.5 * xs * x), -s);
        }
        if x.abs() < 1.0 / 64.0 {
            return (log1p_series(dd(x, 0.0), x, 22), 0);
        }
        let (ah, al) = two_sum(1.0, x);
        (self.log(ah).add_d(al / ah), 0)
    }

    /// expm1(x) for x in [-60, 710].
    fn expm1(&self, x: f64) -> (Dd, i32) {
        if x.abs() < ldexp(1.0, -60) {
            let s = if x.abs() < ldexp(1.0, -400) { 600 } else { 0 };
            let xs = ldexp(x, s);
            return (dd(xs, 0.0).add_d(0.5 * xs * x), -s);
        }
        if x.abs() < 1.0 / 32.0 {
            // x (1 + x (1/2 + x (1/6 + x (1/24 + x (1/120 + x t))))), the first five
            // coefficients in double-double, t = sum_(k>=6) x^(k-6)/k! in double.
            let u = dd(x, 0.0);
            let mut fact = [1.0f64; 20];
            for k in 1..20 {
                fact[k] = fact[k - 1] * k as f64;
            }
            let mut t = 0.0;
            for k in (6..=17).rev() {
                t = 1.0 / fact[k] + x * t;
            }
            let mut a = ONE.div_d(120.0).add(u.mul_d(t));
            for k in [24.0, 6.0, 2.0, 1.0] {
                a = ONE.div_d(k).add(u.mul(a));
            }
            return (u.mul(a), 0);
        }
        let (v, k) = self.exp(x);
        (v.add_d(-ldexp(1.0, -k)), k)
    }

    /// erf(x) for finite x, as `v 2^e`.
    fn erf(&self, x: f64) -> (Dd, i32) {
        let ax = x.abs();
        let (v, e) = if ax < ldexp(1.0, -30) {
            let s = if ax < ldexp(1.0, -400) { 600 } else { 0 };
            let xs = ldexp(ax, s);
            let cx = self.two_over_sqrt_pi.mul_d(xs);
            (cx.add_d(-cx.hi * (ax * ax / 3.0)), -s)
        } else if ax <= 6.0 {
            let i = ((ax * 64.0 + SHIFT) - SHIFT) as usize;
            let d = ax - i as f64 / 64.0;
            let row = &self.erf[i];
            let mut s = 0.0;
            for k in (5..=ERF_K).rev() {
                s = row[k].hi + d * s;
            }
            let mut sd = row[4].add_d(d * s);
            for k in (1..=3).rev() {
                sd = row[k].add(sd.mul_d(d));
            }
            (row[0].add(sd.mul_d(d)), 0)
        } else {
            // 1 - erfc(x), erfc = e^(-x^2) / (x sqrt(pi)) sum_n (-1)^n (2n-1)!! u^n,
            // u = 1/(2x^2), summed to its smallest term (below 2^-100 for x >= 6).
            let x2 = ax * ax;
            let erfc = if ax > 27.0 {
                1e-300
            } else {
                let u = 1.0 / (2.0 * x2);
                let (mut term, mut sum) = (1.0f64, 1.0f64);
                for n in 1..200 {
                    let next = -term * (2 * n - 1) as f64 * u;
                    if next.abs() > term.abs() {
                        break;
                    }
                    term = next;
                    sum += term;
                }
                libm::exp(-x2) / (ax * libm::sqrt(core::f64::consts::PI)) * sum
            };
            (ONE.add_d(-erfc), 0)
        };
        if x < 0.0 {
            (v.neg(), e)
        } else {
            (v, e)
        }
    }
}

#[test]
fn reference_matches_mpmath() {
    let reference = Reference::new();
    let check = |name: &str, table: &[(u64, u64, u64, i32)], f: &dyn Fn(f64) -> (Dd, i32)| {
        let mut worst = 0.0f64;
        for &(xb, hb, lb, me) in table {
            let x = f64::from_bits(xb);
            let (v, e) = f(x);
            // Compare v 2^e with (hi + lo) 2^me, relative, in units of 2^-100.
            let m = dd(f64::from_bits(hb), f64::from_bits(lb));
            let vs = dd(ldexp(v.hi, e - me), ldexp(v.lo, e - me));
            let rel = vs.add(m.neg()).hi.abs() / m.hi.abs();
            if rel > ldexp(1.0, -95) {
                println!(
                    "  {name}({x:e}): relative deviation 2^{:.1}",
                    libm::log2(rel)
                );
            }
            worst = worst.max(rel);
        }
        println!(
            "reference {name}: max relative deviation from mpmath 2^{:.1}",
            libm::log2(worst.max(1e-300))
        );
        assert!(worst < ldexp(1.0, -90), "{name} reference off by {worst:e}");
    };
    check("exp", &MP_EXP, &|x| reference.exp(x));
    check("expm1", &MP_EXPM1, &|x| reference.expm1(x));
    check("log", &MP_LOG, &|x| (reference.log(x), 0));
    check("log1p", &MP_LOG1P, &|x| reference.log1p(x));
    check("erf", &MP_ERF, &|x| reference.erf(x));
}

// ---------------------------------------------------------------------------------------
// Sampling
// ---------------------------------------------------------------------------------------

/// splitmix64: a fixed integer generator, the same on every target.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 * ldexp(1.0, -53)
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    /// Uniform over the bit patterns of [lo, hi], `0 <= lo < hi`: log-uniform magnitudes,
    /// subnormals included.
    fn bits_between(&mut self, lo: f64, hi: f64) -> f64 {
        let (a, b) = (lo.to_bits(), hi.to_bits());
        f64::from_bits(a + self.next() % (b - a + 1))
    }
    /// +1 or -1.
    fn pm(&mut self) -> f64 {
        if self.next() & 1 == 0 {
            1.0
        } else {
            -1.0
        }
    }
}

type Sampler<'a> = &'a dyn Fn(&mut Rng) -> f64;

struct Accuracy {
    max_err: f64,
    max_err_at: f64,
    over_half: usize,
    libm_max_err: f64,
    libm_max_err_at: f64,
    libm_max_dist: u64,
    libm_max_dist_at: f64,
    libm_differ: usize,
    points: usize,
}

/// Runs `ours` (through its slice kernel, checked bit for bit against the scalar one)
/// and `libm` over `n_points` points drawn from weighted regions, against the reference.
#[allow(clippy::too_many_arguments)]
fn measure(
    name: &str,
    scalar: fn(f64) -> f64,
    slice: fn(&[f64], &mut [f64]),
    libm_f: fn(f64) -> f64,
    reference: &dyn Fn(f64) -> (Dd, i32),
    regions: &[(f64, Sampler)],
    seed: u64,
    n_points: usize,
) -> Accuracy {
    let mut rng = Rng(seed);
    let mut acc = Accuracy {
        max_err: 0.0,
        max_err_at: 0.0,
        over_half: 0,
        libm_max_err: 0.0,
        libm_max_err_at: 0.0,
        libm_max_dist: 0,
        libm_max_dist_at: 0.0,
        libm_differ: 0,
        points: 0,
    };
    const BATCH: usize = 4096;
    let mut xs = [0.0f64; BATCH];
    let mut ys = [0.0f64; BATCH];
    for (region, &(weight, sample)) in regions.iter().enumerate() {
        let mut region_max = (0.0f64, 0.0f64);
        let mut left = (n_points as f64 * weight) as usize;
        while left > 0 {
            let n = left.min(BATCH);
            left -= n;
            for x in xs[..n].iter_mut() {
                *x = sample(&mut rng);
            }
            slice(&xs[..n], &mut ys[..n]);
            for (&x, &y) in xs[..n].iter().zip(&ys[..n]) {
                assert_eq!(
                    y.to_bits(),
                    scalar(x).to_bits(),
                    "{name}: slice and scalar differ at {x:e}"
                );
                let (v, e) = reference(x);
                let err = ulp_error(y, v, e);
                if err > 0.5 {
                    acc.over_half += 1;
                }
                if err.is_nan() || err > acc.max_err {
                    acc.max_err = err;
                    acc.max_err_at = x;
                }
                if err.is_nan() || err > region_max.0 {
                    region_max = (err, x);
                }
                let l = libm_f(x);
                let lerr = ulp_error(l, v, e);
                if lerr.is_nan() || lerr > acc.libm_max_err {
                    acc.libm_max_err = lerr;
                    acc.libm_max_err_at = x;
                }
                let dist = ulp_distance(y, l);
                if dist > 0 {
                    acc.libm_differ += 1;
                }
                if dist > acc.libm_max_dist {
                    acc.libm_max_dist = dist;
                    acc.libm_max_dist_at = x;
                }
            }
            acc.points += n;
        }
        println!(
            "{name}: region {region}: max error {:.4} ulp at x = {:e}",
            region_max.0, region_max.1
        );
    }
    println!(
        "{name}: {} points: max error {:.4} ulp at x = {:e} ({} results, {:.4}%, not correctly rounded); \
         libm: max error {:.4} ulp at x = {:e}; ours vs libm: {} differ, by at most {} ulp (x = {:e})",
        acc.points,
        acc.max_err,
        acc.max_err_at,
        acc.over_half,
        100.0 * acc.over_half as f64 / acc.points as f64,
        acc.libm_max_err,
        acc.libm_max_err_at,
        acc.libm_differ,
        acc.libm_max_dist,
        acc.libm_max_dist_at,
    );
    acc
}

fn assert_accuracy(name: &str, acc: &Accuracy, n_points: usize) {
    assert!(
        acc.points >= n_points * 99 / 100,
        "{name}: only {} points",
        acc.points
    );
    assert!(
        acc.max_err <= 1.0,
        "{name}: error {} ulp at x = {:e}",
        acc.max_err,
        acc.max_err_at
    );
    // The documented bound (module docs): well under the 1 ulp contract.
    assert!(
        acc.max_err < 0.52,
        "{name}: error {} ulp at x = {:e}",
        acc.max_err,
        acc.max_err_at
    );
}

/// The largest x with a finite e^x.
const EXP_MAX_ARG: f64 = 709.782712893384;

fn exp_accuracy_on(n_points: usize) {
    let re = Reference::new();
    let ln2_128 = core::f64::consts::LN_2 / 128.0;
    let acc = measure(
        "exp",
        exp,
        exp_to,
        libm::exp,
        &|x| re.exp(x),
        &[
            (0.25, &|r| r.uniform(-745.2, EXP_MAX_ARG)),
            (0.10, &|r| r.bits_between(0.0, EXP_MAX_ARG)),
            (0.10, &|r| -r.bits_between(0.0, 745.2)),
            (0.10, &|r| r.uniform(700.0, EXP_MAX_ARG)),
            (0.15, &|r| r.uniform(-745.2, -708.3)),
            (0.05, &|r| r.uniform(-709.5, -707.5)),
            (0.05, &|r| r.uniform(-745.2, -744.0)),
            (0.15, &|r| r.uniform(-1.0, 1.0)),
            // Next to the boundaries between table intervals, where |r| is largest.
            (0.05, &|r| {
                ((r.next() % 4000) as f64 - 2000.0 + 0.5 + r.uniform(-1e-6, 1e-6)) * ln2_128
            }),
        ],
        1,
        n_points,
    );
    assert_accuracy("exp", &acc, n_points);
}

#[test]
fn exp_accuracy() {
    exp_accuracy_on(N_POINTS);
}

fn expm1_accuracy_on(n_points: usize) {
    let re = Reference::new();
    let ln2 = core::f64::consts::LN_2;
    let acc = measure(
        "expm1",
        expm1,
        expm1_to,
        libm::expm1,
        &|x| re.expm1(x),
        &[
            (0.20, &|r| r.uniform(-60.0, EXP_MAX_ARG)),
            (0.15, &|r| r.bits_between(0.0, EXP_MAX_ARG)),
            (0.10, &|r| -r.bits_between(0.0, 60.0)),
            (0.20, &|r| r.uniform(-0.01, 0.01)),
            (0.15, &|r| r.uniform(-1.0, 1.0)),
            // Next to the boundaries between reduction intervals, |r| = ln2/2.
            (0.10, &|r| {
                ((r.next() % 20) as f64 - 10.0 + 0.5 + r.uniform(-1e-3, 1e-3)) * ln2
            }),
            (0.05, &|r| r.uniform(700.0, EXP_MAX_ARG)),
            (0.05, &|r| r.uniform(-40.0, -30.0)),
        ],
        2,
        n_points,
    );
    assert_accuracy("expm1", &acc, n_points);
}

#[test]
fn expm1_accuracy() {
    expm1_accuracy_on(N_POINTS);
}

fn log_accuracy_on(n_points: usize) {
    let re = Reference::new();
    let acc = measure(
        "log",
        log,
        log_to,
        libm::log,
        &|x| (re.log(x), 0),
        &[
            (0.30, &|r| r.bits_between(f64::from_bits(1), f64::MAX)),
            (0.10, &|r| {
                r.bits_between(f64::from_bits(1), f64::MIN_POSITIVE)
            }),
            (0.20, &|r| r.uniform(0.9, 1.1)),
            (0.20, &|r| {
                1.0 + r.pm() * (r.bits_between(ldexp(1.0, -53), 1.0 / 16.0))
            }),
            (0.10, &|r| r.uniform(0.0, 10.0) + f64::MIN_POSITIVE),
            // Next to the boundaries between table subintervals.
            (0.10, &|r| {
                let i = r.next() % 128;
                let e = (r.next() % 2000) as i64 - 1000;
                let b = (0x3fe6_0000_0000_0000u64 + (i << 45))
                    .wrapping_add((r.next() % 64).wrapping_sub(32));
                ldexp(f64::from_bits(b), e as i32)
            }),
        ],
        3,
        n_points,
    );
    assert_accuracy("log", &acc, n_points);
}

#[test]
fn log_accuracy() {
    log_accuracy_on(N_POINTS);
}

fn log1p_accuracy_on(n_points: usize) {
    let re = Reference::new();
    let acc = measure(
        "log1p",
        log1p,
        log1p_to,
        libm::log1p,
        &|x| re.log1p(x),
        &[
            (0.25, &|r| r.bits_between(f64::from_bits(1), f64::MAX)),
            (0.15, &|r| {
                -r.bits_between(f64::from_bits(1), 1.0 - ldexp(1.0, -53))
            }),
            (0.20, &|r| r.uniform(-0.01, 0.01)),
            (0.15, &|r| -1.0 + r.bits_between(ldexp(1.0, -53), 0.5)),
            (0.15, &|r| r.uniform(-1.0, 10.0).max(-1.0 + ldexp(1.0, -53))),
            (0.10, &|r| {
                r.pm() * (r.bits_between(f64::from_bits(1), ldexp(1.0, -20)))
            }),
        ],
        4,
        n_points,
    );
    assert_accuracy("log1p", &acc, n_points);
}

#[test]
fn log1p_accuracy() {
    log1p_accuracy_on(N_POINTS);
}

fn erf_accuracy_on(n_points: usize) {
    let re = Reference::new();
    let acc = measure(
        "erf",
        erf,
        erf_to,
        libm::erf,
        &|x| re.erf(x),
        &[
            (0.25, &|r| r.uniform(-7.0, 7.0)),
            (0.15, &|r| r.pm() * (r.bits_between(f64::from_bits(1), 8.0))),
            (0.10, &|r| r.pm() * (r.uniform(0.8, 0.9))),
            (0.20, &|r| r.pm() * (r.uniform(1.0, 6.0))),
            (0.10, &|r| r.pm() * (r.uniform(0.2, 0.3))),
            (0.10, &|r| r.pm() * (r.uniform(5.5, 6.5))),
            // Next to the boundaries between table intervals, |d| = 1/256.
            (0.10, &|r| {
                r.pm() * (((r.next() % 737) as f64 + 32.5 + r.uniform(-1e-6, 1e-6)) / 128.0)
            }),
        ],
        5,
        n_points,
    );
    assert_accuracy("erf", &acc, n_points);
}

#[test]
fn erf_accuracy() {
    erf_accuracy_on(N_POINTS);
}

/// The same over 10^8 points per function (about a minute and a half in a release
/// build): `cargo test --release -- --ignored accuracy_1e8`.
#[test]
#[ignore]
fn accuracy_1e8() {
    exp_accuracy_on(100_000_000);
    expm1_accuracy_on(100_000_000);
    log_accuracy_on(100_000_000);
    log1p_accuracy_on(100_000_000);
    erf_accuracy_on(100_000_000);
}

// ---------------------------------------------------------------------------------------
// Special values
// ---------------------------------------------------------------------------------------

const NAN_BITS: u64 = 0x7ff8_0000_0000_0000;

type F64Fn = fn(f64) -> f64;

/// NaN inputs of several payloads and both signs.
fn nans() -> [f64; 4] {
    [
        f64::NAN,
        f64::from_bits(0xfff8_0000_0000_0000),
        f64::from_bits(0x7ff0_0000_0000_0001),
        f64::from_bits(0xfff4_0000_dead_beef),
    ]
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits()
}

#[test]
fn special_values() {
    let tiny = f64::from_bits(1);
    let fns: [(&str, F64Fn); 5] = [
        ("exp", exp),
        ("expm1", expm1),
        ("log", log),
        ("log1p", log1p),
        ("erf", erf),
    ];
    for (name, f) in fns {
        for x in nans() {
            assert_eq!(
                f(x).to_bits(),
                NAN_BITS,
                "{name}(NaN) must be the canonical NaN"
            );
        }
    }
    let cases: &[(&str, F64Fn, f64, f64)] = &[
        ("exp", exp, f64::NEG_INFINITY, 0.0),
        ("exp", exp, f64::INFINITY, f64::INFINITY),
        ("exp", exp, 0.0, 1.0),
        ("exp", exp, -0.0, 1.0),
        ("exp", exp, tiny, 1.0),
        ("exp", exp, -tiny, 1.0),
        ("exp", exp, 1.0, core::f64::consts::E),
        (
            "exp",
            exp,
            EXP_MAX_ARG,
            f64::from_bits(0x7fef_ffff_ffff_ff2a),
        ),
        (
            "exp",
            exp,
            f64::from_bits(EXP_MAX_ARG.to_bits() + 1),
            f64::INFINITY,
        ),
        ("exp", exp, 710.0, f64::INFINITY),
        ("exp", exp, 1e300, f64::INFINITY),
        ("exp", exp, -745.1332191019411, tiny),
        ("exp", exp, -745.1332191019412, 0.0),
        ("exp", exp, -746.0, 0.0),
        ("exp", exp, -1e300, 0.0),
        ("expm1", expm1, 0.0, 0.0),
        ("expm1", expm1, -0.0, -0.0),
        ("expm1", expm1, tiny, tiny),
        ("expm1", expm1, -tiny, -tiny),
        ("expm1", expm1, 1e-300, 1e-300),
        ("expm1", expm1, f64::NEG_INFINITY, -1.0),
        ("expm1", expm1, -38.0, -1.0),
        ("expm1", expm1, -1e300, -1.0),
        ("expm1", expm1, f64::INFINITY, f64::INFINITY),
        (
            "expm1",
            expm1,
            EXP_MAX_ARG,
            f64::from_bits(0x7fef_ffff_ffff_ff2a),
        ),
        (
            "expm1",
            expm1,
            f64::from_bits(EXP_MAX_ARG.to_bits() + 1),
            f64::INFINITY,
        ),
        ("expm1", expm1, 1e300, f64::INFINITY),
        ("log", log, 0.0, f64::NEG_INFINITY),
        ("log", log, -0.0, f64::NEG_INFINITY),
        ("log", log, -1.0, f64::NAN),
        ("log", log, -tiny, f64::NAN),
        ("log", log, f64::NEG_INFINITY, f64::NAN),
        ("log", log, f64::INFINITY, f64::INFINITY),
        ("log", log, 1.0, 0.0),
        ("log", log, 2.0, core::f64::consts::LN_2),
        ("log", log, core::f64::consts::E, 1.0),
        ("log", log, f64::MAX, EXP_MAX_ARG),
        ("log", log, tiny, -744.4400719213812),
        ("log", log, f64::MIN_POSITIVE, -708.3964185322641),
        ("log1p", log1p, 0.0, 0.0),
        ("log1p", log1p, -0.0, -0.0),
        ("log1p", log1p, tiny, tiny),
        ("log1p", log1p, -tiny, -tiny),
        ("log1p", log1p, -1.0, f64::NEG_INFINITY),
        ("log1p", log1p, -1.5, f64::NAN),
        ("log1p", log1p, f64::NEG_INFINITY, f64::NAN),
        ("log1p", log1p, f64::INFINITY, f64::INFINITY),
        ("log1p", log1p, 1.0, core::f64::consts::LN_2),
        ("log1p", log1p, f64::MAX, EXP_MAX_ARG),
        ("erf", erf, 0.0, 0.0),
        ("erf", erf, -0.0, -0.0),
        ("erf", erf, tiny, tiny),
        ("erf", erf, -tiny, -tiny),
        ("erf", erf, f64::INFINITY, 1.0),
        ("erf", erf, f64::NEG_INFINITY, -1.0),
        ("erf", erf, 6.0, 1.0),
        ("erf", erf, -6.0, -1.0),
        ("erf", erf, 1e300, 1.0),
        ("erf", erf, 5.9, 1.0 - ldexp(1.0, -53)),
    ];
    for &(name, f, x, want) in cases {
        let got = f(x);
        let ok = if want.is_nan() {
            got.to_bits() == NAN_BITS
        } else {
            same(got, want)
        };
        assert!(
            ok,
            "{name}({x:e}) = {got:e} ({:#018x}), want {want:e} ({:#018x})",
            got.to_bits(),
            want.to_bits()
        );
    }
}

#[test]
fn erf_is_odd_bit_for_bit() {
    let mut rng = Rng(11);
    for _ in 0..200_000 {
        let x = rng.pm()
            * (if rng.next() & 1 == 0 {
                rng.uniform(0.0, 7.0)
            } else {
                rng.bits_between(0.0, f64::INFINITY)
            });
        assert_eq!(
            erf(-x).to_bits(),
            (-erf(x)).to_bits(),
            "erf(-x) != -erf(x) at {x:e}"
        );
    }
}

#[test]
fn log_of_subnormals() {
    // log(2^-1074 .. 2^-1023) are finite and step by ln 2.
    let mut last = f64::NEG_INFINITY;
    for k in 0..52 {
        let s = f64::from_bits(1u64 << k);
        let l = log(s);
        assert!(l.is_finite() && l > last, "log({s:e}) = {l:e}");
        if k > 0 {
            assert!((l - last - core::f64::consts::LN_2).abs() < 1e-12);
        }
        last = l;
    }
}

// ---------------------------------------------------------------------------------------
// Scalar against slice kernels, and the fused ESS sums
// ---------------------------------------------------------------------------------------

/// A mix of random points over every function's domain, and the special inputs.
fn mixed_points(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = Rng(seed);
    let mut v: Vec<f64> = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        f64::from_bits(1),
        f64::MIN_POSITIVE,
        f64::MAX,
        -f64::MAX,
        709.8,
        -745.2,
        6.0,
    ]
    .to_vec();
    v.extend(nans());
    while v.len() < n {
        let x = match rng.next() % 4 {
            0 => rng.uniform(-10.0, 10.0),
            1 => rng.uniform(-800.0, 800.0),
            2 => rng.pm() * (rng.bits_between(0.0, f64::INFINITY)),
            _ => f64::from_bits(rng.next()),
        };
        v.push(x);
    }
    v.truncate(n);
    v
}

type Kernels = (
    &'static str,
    fn(f64) -> f64,
    fn(&mut [f64]),
    fn(&[f64], &mut [f64]),
);

const KERNELS: [Kernels; 5] = [
    ("exp", exp, exp_in_place, exp_to),
    ("expm1", expm1, expm1_in_place, expm1_to),
    ("log", log, log_in_place, log_to),
    ("log1p", log1p, log1p_in_place, log1p_to),
    ("erf", erf, erf_in_place, erf_to),
];

#[test]
fn slice_kernels_match_scalar_bit_for_bit() {
    let points = mixed_points(100_003, 21);
    for (name, scalar, in_place, to) in KERNELS {
        // Every length from 0 to 40 (all tails of every vector width), then a long one.
        for len in (0..=40).chain([points.len()]) {
            let xs = &points[points.len() - len..];
            let mut a = xs.to_vec();
            in_place(&mut a);
            let mut b = std::vec![0.5; len + 3];
            to(xs, &mut b);
            for i in 0..len {
                let want = scalar(xs[i]).to_bits();
                assert_eq!(a[i].to_bits(), want, "{name}_in_place at {:e}", xs[i]);
                assert_eq!(b[i].to_bits(), want, "{name}_to at {:e}", xs[i]);
            }
            assert!(
                b[len..].iter().all(|&y| y == 0.5),
                "{name}_to wrote past the input"
            );
        }
    }
}

#[test]
fn exp_shifted_sums_matches_its_definition() {
    let mut rng = Rng(31);
    for len in (0..=20).chain([1000, 4097]) {
        let xs: Vec<f64> = (0..len)
            .map(|i| {
                if i % 7 == 3 {
                    f64::NEG_INFINITY
                } else {
                    rng.uniform(-800.0, 0.0)
                }
            })
            .collect();
        let shift = -3.5;
        let (mut sw, mut sw2) = ([0.0f64; 4], [0.0f64; 4]);
        for (i, &x) in xs.iter().enumerate() {
            let w = exp(x - shift);
            sw[i % 4] += w;
            sw2[i % 4] += w * w;
        }
        let want = (
            (sw[0] + sw[1]) + (sw[2] + sw[3]),
            (sw2[0] + sw2[1]) + (sw2[2] + sw2[3]),
        );
        let got = exp_shifted_sums(&xs, shift);
        assert_eq!(
            (got.0.to_bits(), got.1.to_bits()),
            (want.0.to_bits(), want.1.to_bits()),
            "len {len}"
        );
    }
    assert_eq!(exp_shifted_sums(&[], 0.0), (0.0, 0.0));
}

// ---------------------------------------------------------------------------------------
// Golden digests: the same bits on every target
// ---------------------------------------------------------------------------------------

/// FNV-1a over the output bits of `f` on `mixed_points(1 << 17, seed)`, computed through
/// the slice kernel and the scalar one.
fn digest(f: fn(f64) -> f64, to: fn(&[f64], &mut [f64]), seed: u64) -> u64 {
    let xs = mixed_points(1 << 17, seed);
    let mut ys = std::vec![0.0; xs.len()];
    to(&xs, &mut ys);
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for (&x, &y) in xs.iter().zip(&ys) {
        assert_eq!(f(x).to_bits(), y.to_bits());
        for byte in y.to_bits().to_le_bytes() {
            h = (h ^ byte as u64).wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

/// Digests computed on x86_64 (SSE2 and AVX2 builds agree); the same test on wasm32
/// (with or without simd128) checks that the bits do not depend on the platform.
const GOLDEN: [(&str, u64); 5] = [
    ("exp", 0x58b5_d68e_2d1f_9a4c),
    ("expm1", 0x1042_9563_703a_be7f),
    ("log", 0x7903_6a63_0ca8_192f),
    ("log1p", 0x3239_99df_8aea_123e),
    ("erf", 0x980f_a033_2cf3_1172),
];

/// The golden digests again with the kernels forced onto each path the machine supports
/// (`crate::dispatch`): AVX2 and AVX-512F give the build's bits. A path the machine or
/// the build lacks is named as skipped, never passed silently.
#[test]
fn golden_digests_on_every_path() {
    use crate::dispatch::{kernel_path, with_kernel_path, KernelPath};
    println!("dispatched path on this machine: {}", kernel_path().name());
    let mut ran = 0;
    for path in KernelPath::ALL {
        let digests = with_kernel_path(path, || {
            assert_eq!(kernel_path(), path);
            KERNELS
                .into_iter()
                .enumerate()
                .map(|(i, (name, scalar, _, to))| (name, digest(scalar, to, 1000 + i as u64)))
                .collect::<Vec<_>>()
        });
        let Some(digests) = digests else {
            println!(
                "path {}: not on this machine or build, skipped",
                path.name()
            );
            continue;
        };
        ran += 1;
        for ((name, d), (golden_name, golden)) in digests.into_iter().zip(GOLDEN) {
            assert_eq!(name, golden_name);
            assert_eq!(d, golden, "{name} on path {}: {d:#018x}", path.name());
        }
        let (sw, sw2) = with_kernel_path(path, || exp_shifted_sums(&mixed_points(1 << 12, 7), 3.0))
            .expect("supported a moment ago");
        let (bw, bw2) = with_kernel_path(KernelPath::Build, || {
            exp_shifted_sums(&mixed_points(1 << 12, 7), 3.0)
        })
        .expect("the build's path is always there");
        assert_eq!((sw.to_bits(), sw2.to_bits()), (bw.to_bits(), bw2.to_bits()));
        println!("path {}: every digest golden", path.name());
    }
    assert!(ran >= 1, "the build's own path always runs");
    // Forcing ends with the closure: the thread is back on the detected path.
    let detected = kernel_path();
    assert_eq!(
        with_kernel_path(KernelPath::Build, kernel_path),
        Some(KernelPath::Build)
    );
    assert_eq!(kernel_path(), detected);
}

#[test]
fn golden_digests() {
    let mut all_ok = true;
    for (i, (name, scalar, _, to)) in KERNELS.into_iter().enumerate() {
        let d = digest(scalar, to, 1000 + i as u64);
        println!("digest {name}: {d:#018x}");
        assert_eq!(GOLDEN[i].0, name);
        all_ok &= d == GOLDEN[i].1;
    }
    assert!(all_ok, "output bits changed: see the digests printed above");
}

// ---------------------------------------------------------------------------------------
// Constants of the reference, and check points computed with mpmath (gen/refconsts.py)
// ---------------------------------------------------------------------------------------

/// ln 2 = p0 + p1 + p2, p0 and p1 with 34 significant bits.
const LN2_P: [u64; 3] = [0x3fe62e42fef80000, 0x3db1cf79abc80000, 0x3b7e3b39803f2f6b];
const TWO_OVER_SQRT_PI_DD: [u64; 2] = [0x3ff20dd750429b6d, 0x3c71ae3a914fed80];
/// (x, hi, lo, e): mpmath values at 80 digits, as `(hi + lo) 2^e`.
#[rustfmt::skip]
const MP_EXP: [(u64, u64, u64, i32); 60] = [
    (0x84bc8e14699c97a9, 0x3ff0000000000000, 0x0000000000000000, 0),
    (0xc07e218eaf4691db, 0x3ff6531bff11b129, 0xbc9a7f718f0f1b12, -696),
    (0xb9ad42358cfb06b7, 0x4000000000000000, 0xb9bd42358cfb06b7, -1),
    (0x8a68d3ffa51e64b2, 0x3ff0000000000000, 0x0000000000000000, 0),
    (0x0845c82b27de0006, 0x3ff0000000000000, 0x0000000000000000, 0),
    (0x831fd49c4727731b, 0x3ff0000000000000, 0x0000000000000000, 0),
    (0x923bbe343bddace6, 0x3ff0000000000000, 0x0000000000000000, 0),
    (0xc051cf62182cd220, 0x3ff2a8fa8c53a81d, 0xbc86ac8fe50d09b1, -103),
    (0x3fe973fb7baa504e, 0x3ff1b906a178eac0, 0xbc471e9f14f7b589, 1),
    (0xc0855ce7f8fb4ab2, 0x3ffafe47d1d90a1c, 0xbc9c7fd43f086ccd, -987),
    (0xc086fdad76ca3f35, 0x3ff82c08ae1f2193, 0xbc9c1d207b04241d, -1062),
    (0xc086f88816d2c2bd, 0x3ff6fed78910945d, 0xbc7d227858334544, -1061),
    (0x4082d834da952bd6, 0x3fff9c5840221500, 0x3c9624d631f01774, 869),
    (0x2da9640e11c3d1fb, 0x3ff0000000000000, 0x0000000000000000, 0),
    (0x01b6f179f1cf476a, 0x3ff0000000000000, 0x0000000000000000, 0),
    (0x40712d27d169ab70, 0x3ff66355e5e5078a, 0x3c6c04e01887842a, 396),
    (0xc0862733aabe0579, 0x3ff355ce997355fd, 0xbc84e8aa8cecc552, -1023),
    (0xc03f0ad312c2dc71, 0x3ff293bb97195f60, 0xbc8dcd148937f027, -45),
    (0xc0731c0774ad88d3, 0x3ffdb855eb190c87, 0xbc905af78265f03d, -442),
    (0x3fec346ad46ee7c0, 0x3ff3506edb3c4759, 0x3c9a1d5ead74958a, 1),
    (0xc087077f1af6181f, 0x3ffc55f6611c59b9, 0xbc908d9527bec697, -1064),
    (0x9b3b0d11256b8651, 0x3ff0000000000000, 0x0000000000000000, 0),
    (0x4068408d55eaf7c4, 0x3ffe047652e864ac, 0xbc70f805e02dba12, 279),
    (0xc086b67e8fee88f5, 0x3ff596c7a0583150, 0x3c93cfc445316283, -1049),
    (0xc084ecb354d61198, 0x3fffc3b3e2c3f078, 0xbc848b1f487e0be1, -967),
    (0xa44dd78722632932, 0x3ff0000000000000, 0x0000000000000000, 0),
    (0xc08728f6fec87872, 0x3ffba54a02990744, 0x3c6a96b7053453cb, -1070),
    (0x408547d3164fe892, 0x3ff5c2dc36dbfb2c, 0xbc9ca61f53925643, 982),
    (0xc08687fc95519b55, 0x3ffc3b81cf2192dd, 0x3c7a8973d8dba4a5, -1041),
    (0xc08656fbeb9c471e, 0x3ff9373f271f0687, 0xbc9305c9fc9a5f06, -1032),
    (0x303d806726ffe7b1, 0x3ff0000000000000, 0x303d806000000000, 0),
    (0xc086b986187bbb29, 0x3ffd911971e04bac, 0x3c97d4df240c8e93, -1050),
    (0xbfd0f765e8d9f360, 0x3ff88c52a2fecb4f, 0x3c87d1e8cab3e18c, -1),
    (0x4069919247374f80, 0x3ff12c0449ad68f1, 0xbc9791b79ef8fa33, 295),
    (0x2a6305acec3f46e1, 0x3ff0000000000000, 0x0000000000000000, 0),
    (0xc0725f007cdb005e, 0x3ffea586e6462e87, 0xbc97b7cd77632341, -425),
    (0xaa7ddd47d34589e3, 0x3ff0000000000000, 0x0000000000000000, 0),
    (0x9c38cbd96736e140, 0x3ff0000000000000, 0x0000000000000000, 0),
    (0xb14123659a741a2c, 0x4000000000000000, 0xb15123659a740000, -1),
    (0x408526af288c0976, 0x3ff61ea264f1189b, 0xbc94f4a607923404, 976),
    (0x84be8c200b50faf7, 0x3ff0000000000000, 0x0000000000000000, 0),
    (0xbfd38f6b70af4820, 0x3ff792b8452c55a3, 0x3c969dbe2caf86e0, -1),
    (0xc079537b5646f57c, 0x3ff5085e34568701, 0xbc9425711923c7d2, -585),
    (0x3f3d285eed1c46a3, 0x3ff001d2a0813300, 0x3c6c157285192a02, 0),
    (0x39d024cea445b13e, 0x3ff0000000000000, 0x39d024cea445b13e, 0),
    (0xbfe987ca69390472, 0x3ffcd1d3e13056d9, 0x3c6654147454db18, -2),
    (0x10027274def1506a, 0x3ff0000000000000, 0x0000000000000000, 0),
    (0xafd73a53912a0aab, 0x4000000000000000, 0xafe73a0000000000, -1),
    (0xbfe540ead31fb774, 0x3ff0786876aafc92, 0xbc9439a38ec1c525, -1),
    (0xc086e99ef8e489e6, 0x3ff289102fcd4f24, 0xbc882d25ee381756, -1058),
    (0xc0866417f0fda709, 0x3ff3975c7ebbaae2, 0xbc9221c9481f8c2a, -1034),
    (0xc0733ffb2462ba86, 0x3ff9229dd188ca07, 0xbc97e364a03af4fd, -445),
    (0xc0869d2ab49d0dc9, 0x3ffffe656a878401, 0x3c98348954a8e919, -1045),
    (0x1fe01d2de3fd0781, 0x3ff0000000000000, 0x0000000000000000, 0),
    (0xc071ce880eb59acf, 0x3fff37edc2348815, 0xbc92ae5e7f918b13, -412),
    (0xc074cdeb4fc95207, 0x3ffb49a2070f8886, 0x3c8fecc24af5760a, -481),
    (0xc086421aa67b7bc9, 0x3ff56e8ccfc6d7d7, 0x3c7613286a9ee2e8, -1028),
    (0xa0c5394e53bbe0c6, 0x3ff0000000000000, 0x0000000000000000, 0),
    (0x3c95398bb7d0e4ac, 0x3ff0000000000000, 0x3c95398bb7d0e4ac, 0),
    (0x3554654d00047f9c, 0x3ff0000000000000, 0x3554654d00047f9c, 0),
];
#[rustfmt::skip]
const MP_EXPM1: [(u64, u64, u64, i32); 60] = [
    (0x221f41ddabdb50ed, 0x3fff41ddabdb50ed, 0x0000000000000000, -478),
    (0x3f10a16b5f9b4ff0, 0x3ff0a18df231bf8d, 0x3c90e6d24b141ff2, -14),
    (0x3f4647b67fbe2418, 0x3ff649a704016308, 0x3c95659def0927b8, -11),
    (0x407e3b6ab092b51c, 0x3ffcdcdbed17f3cf, 0xbc710577d73d46fa, 697),
    (0x3fc118bb04d72988, 0x3ff24a7c04a49c34, 0x3c8d053877efa02a, -3),
    (0x404a6b8446371ec6, 0x3ff2ca7df09104d8, 0xbc93087b5027a130, 76),
    (0x2fed2899b2d99260, 0x3ffd2899b2d99260, 0x2fea920000000000, -257),
    (0xbf473035c5bdf325, 0xbff72e1c3376f37f, 0xbc764fc4b31f6dc4, -11),
    (0x1c9100f64743638d, 0x3ff100f64743638d, 0x0000000000000000, -566),
    (0x3ef981240b4ff640, 0x3ff981385f2c3fb8, 0x3c51149bf8c43ff5, -16),
    (0x07ab94ddb6d042db, 0x3ffb94ddb6d042db, 0x0000000000000000, -901),
    (0x3fb2bd16fad3b4b0, 0x3ff371056e2d671a, 0x3c882209d5f19659, -4),
    (0x3fd0784b64e14d54, 0x3ff2c88087592cd9, 0xbc940c6d23ebab39, -2),
    (0xb736a5aad0e55b7c, 0xbff6a5aad0e55b7c, 0x373007248c556be3, -140),
    (0xbfe6cae9dccdcd18, 0xbff04d94eeadb607, 0x3c8a809dce4d64dc, -1),
    (0x34b75315587e017a, 0x3ff75315587e017a, 0x34b1004665fe6ce1, -180),
    (0x2d671d5dac0d4b34, 0x3ff71d5dac0d4b34, 0x0000000000000000, -297),
    (0x2211de2994ddc3fc, 0x3ff1de2994ddc3fc, 0x0000000000000000, -478),
    (0x4067b9bca4908f58, 0x3ffc6fd5ec18e06f, 0xbc8b08c5e765cf17, 273),
    (0x04d00ba3d799a364, 0x3ff00ba3d799a364, 0x0000000000000000, -946),
    (0x8773b258017558c0, 0xbff3b258017558c0, 0x0000000000000000, -904),
    (0xbf4ea7a6e5fd1f8e, 0xbffea3fb781446ca, 0xbc6a5ac4a3e27749, -11),
    (0xbfde9b6c2c6c3434, 0xbff853f4b3e35ba3, 0xbc502c66efd64020, -2),
    (0x406b5c1577ff1616, 0x3ffb5a84716f311e, 0x3c6089185e771330, 315),
    (0xbf449c3adbef5ade, 0xbff49a922a30e2bf, 0x3c9387b91ce1d2ed, -11),
    (0xbf4083a3b7d043bd, 0xbff082930b62717a, 0xbc6ca9517be1b352, -11),
    (0xbf225dc68d3c937c, 0xbff25d7239ad469d, 0x3c8f9c8bdd83d255, -13),
    (0xbf456aee43b6a594, 0xbff56923a58a1315, 0x3c6ef6af9ace7998, -11),
    (0xba25a2a63c8300b2, 0xbff5a2a63c8300b2, 0x3a1d4169cbe06724, -93),
    (0x3fe2e5e2fbf70a5c, 0x3ff9c295f679cbf3, 0x3c901bb6fe210de5, -1),
    (0x076ffc6294fca057, 0x3ffffc6294fca057, 0x0000000000000000, -905),
    (0x2959211f7952eac1, 0x3ff9211f7952eac1, 0x0000000000000000, -362),
    (0xbf4159c0a02dfe32, 0xbff15893a2baf141, 0x3c96822560b807a4, -11),
    (0x3a54a7f8be4b7b88, 0x3ff4a7f8be4b7b88, 0x3a4aaad1435c3082, -90),
    (0xbf4d95b650cda398, 0xbffd924b515ca93b, 0xbc959b4f6ea78f3a, -11),
    (0x405ba60a85408746, 0x3ff77d7750986c4e, 0xbc6c9059d8f1846e, 159),
    (0x853d12c2c5ea5af7, 0xbffd12c2c5ea5af7, 0x0000000000000000, -940),
    (0xbfa69ac2246dd180, 0xbff61ce0669c1a3d, 0xbc8d8f49fd96f045, -5),
    (0x3fe685fcbd0baa5c, 0x3ff058326b568e6d, 0xbc3150c9e99231d8, 0),
    (0xbfd17be88ccf9e08, 0xbffe9931a6601cf1, 0xbc8cd2a73878a617, -3),
    (0xbf3bd55339744462, 0xbffbd3cfeed4bc9e, 0x3c707adfcd295395, -12),
    (0xbf42b24c93f62723, 0xbff2b0ef160726d2, 0x3c9002e5b2367c14, -11),
    (0xb932b68aeabc71af, 0xbff2b68aeabc71af, 0x3925e2db2d3a5d8b, -108),
    (0x40813e99e2225498, 0x3ff1551114ab94a4, 0x3c758a47a48bdd94, 796),
    (0x3f30d0428a749888, 0x3ff0d0cfe66b9442, 0x3c8eadf9946acb69, -12),
    (0xa26d2b903cc2c10f, 0xbffd2b903cc2c10f, 0x0000000000000000, -473),
    (0x40860a127c7d67a2, 0x3ff637fa48741459, 0xbc92313f7a807659, 1017),
    (0x1d11dd2a3f1c9d9b, 0x3ff1dd2a3f1c9d9b, 0x0000000000000000, -558),
    (0xbadb4b02a9cb0152, 0xbffb4b02a9cb0152, 0x3ad747445302b28f, -82),
    (0x407c414f2ab0b882, 0x3ff2963c62307615, 0xbc9c1c57841926e2, 652),
    (0xbf3ba302cc18efba, 0xbffba184f4a4dff9, 0x3c7af4fa3bb3962e, -12),
    (0x3fd03b732ac77a04, 0x3ff279f23c5304f0, 0x3c7f55fc0c825f69, -2),
    (0x3f4456810166c34c, 0x3ff4581eb8b30860, 0xbc9526416bad4230, -11),
    (0x40845240b503644a, 0x3ff1da2bf54cadca, 0x3c97ed058660ad8c, 938),
    (0xbf25814b33f4746c, 0xbff580d797a9fa8a, 0x3c9f17b5b65db8ce, -13),
    (0xbfe697916dcf286e, 0xbff03450f347814d, 0xbc9c1dd47328406d, -1),
    (0x8df44da9f96c0aa6, 0xbff44da9f96c0aa6, 0x0000000000000000, -800),
    (0xa79b1c66876360e1, 0xbffb1c66876360e1, 0x0000000000000000, -390),
    (0x406c2fb050689ba8, 0x3ff3e2e0431732bc, 0xbc9d463297345d03, 325),
    (0x8fc2f591982db3e0, 0xbff2f591982db3e0, 0x0000000000000000, -771),
];
#[rustfmt::skip]
const MP_LOG: [(u64, u64, u64, i32); 60] = [
    (0x3feffec36918b272, 0xbff3c9d058978550, 0xbc9cdcf6a931e0aa, -13),
    (0x3fefff3ba41b5d51, 0xbff88bc7e3f580a6, 0xbc91ff27300c8266, -14),
    (0x000a5aa34f426dcc, 0xbff626a72d25d708, 0xbc87bd0a005c004c, 9),
    (0x3feffb9bbee094a5, 0xbff192392eaaaed5, 0xbc967660b4c28509, -11),
    (0x000353c6dfd43f38, 0xbff62fbc212818ad, 0x3c9fe0f8f3918681, 9),
    (0x3feffc160b6569e7, 0xbfff518f2e0618df, 0xbc926b595be479c1, -12),
    (0x1d0948be1a26f88a, 0xbff8302fdc83f000, 0x3c8d4d7b58f459b6, 8),
    (0x77feef75a842bc1a, 0x3ff36dc0e484cedc, 0x3c8f0b35086b295a, 9),
    (0x41599acc8604871a, 0x3fff70586951ea3e, 0x3c8b406eefe7c0c1, 3),
    (0x3ff42fa09ed312a7, 0x3ffdbf5fd897455b, 0xbc63ba4565d3c60b, -3),
    (0x3feffee0c81ca8ed, 0xbff1f3cec6ea4689, 0xbc67839ed5fbbb08, -13),
    (0x3ff001a44e4c1c64, 0x3ffa438bd0de11bf, 0xbc8935840e82598f, -12),
    (0x3ff4008b5b04377c, 0x3ffc93739b929d75, 0x3c860da49e556bd1, -3),
    (0x3ff7f728ab861836, 0x3ff9db8c080e2afa, 0xbc6e0ce302d11af2, -2),
    (0x3feff82d31fe90d0, 0xbfff4f0bf322d543, 0x3c85e539d59b0363, -11),
    (0x0001adbcf5a2d87a, 0xbff63535440b871a, 0xbc9c4ec2be272fff, 9),
    (0x3fec306b0de8c1bb, 0xbff03af5eb253517, 0xbc95338f7b17dc13, -3),
    (0x3ff9f08e19927b82, 0x3ffeec7f6310c288, 0xbc2b765b9f74f7f1, -2),
    (0x5eb54cb6e6cd10f2, 0x3ff555084167383c, 0xbc77c1785d3b8d0b, 8),
    (0x3feffc7f4aee8ffd, 0xbffc073146a86394, 0x3c981775cd655ef5, -12),
    (0x00005241e322e96e, 0xbff6426f45731598, 0x3c915ceccb0241e1, 9),
    (0x000ed448ee241c44, 0xbff623c77d0e45ac, 0x3c41a1afa94638d7, 9),
    (0x3fffe9b8e061cf76, 0x3ff617f41a8bffe1, 0xbc877da337810714, -1),
    (0x3ff003d95d7b15d1, 0x3ffec7384084ed8f, 0xbc9a80ad7db7849e, -11),
    (0x3ff1163cd9847314, 0x3ff0d31db68dc4c1, 0x3c9917c0a621a4fb, -4),
    (0x3fe300fb7ad1ed62, 0xbff0accf62466b13, 0x3c96ba7de9143d80, -1),
    (0x3ff0027a8821b8ae, 0x3ff3d2b804b873b2, 0xbc4660271ea2b9b0, -11),
    (0x7214e43e9ecc7b60, 0x3ff1615dca75c8c0, 0x3c60e24754f1f274, 9),
    (0x3feffc9e9edda935, 0xbffb0c76d6aab95d, 0xbc9452122a8a06b4, -12),
    (0x3feffe7ed6563941, 0xbff8132b808c73fe, 0x3c997cb0acc053ed, -13),
    (0x000e8e84ce74b3c5, 0xbff623ed79c6c452, 0xbc917c17464afd04, 9),
    (0x3ff000f09ab829a4, 0x3ffe1274eb98566d, 0x3c96604773dfc764, -13),
    (0x3ff19bb410523c03, 0x3ff884d5d8961436, 0xbc99c82fcc34643f, -4),
    (0x3fea9d34b464a205, 0xbff796fd042f5e04, 0x3c8e8334cef5c86f, -3),
    (0x000408521ac7a46d, 0xbff62e326bfbcf6a, 0x3c946d6003bcb7e1, 9),
    (0x3e83b60521cc4752, 0xbfff77b42348b6c9, 0x3c9b15c874b8f447, 3),
    (0x000bbc8184804943, 0xbff625a68926a3ce, 0xbc91ad774b4fe812, 9),
    (0x000149a3771ba4bb, 0xbff637545a5e66aa, 0xbc90f6736dc01531, 9),
    (0x00006c9cdb869c8b, 0xbff640360f2c5479, 0x3c8520038946efc8, 9),
    (0x000b6143ea16b190, 0xbff625e5b1747db3, 0x3c862d4e68d06398, 9),
    (0x37dd947907ffe38f, 0xbff65fa7ee525de9, 0x3c9fe944239b385e, 6),
    (0x0e11f6f72a7147eb, 0xbff148200267ffc5, 0xbc748e6a29b63cd6, 9),
    (0x3feffeff4ce2b0f2, 0xbff00b722ff707de, 0x3c608fb2b7d76ab2, -13),
    (0x00066263033ae331, 0xbff62a8573863aaa, 0xbc612800440fc8b5, 9),
    (0x0004003f280da854, 0xbff62e4280ae03a5, 0x3c88e5418c90f9d9, 9),
    (0x0002f0dbaf323c2e, 0xbff630b8f356623b, 0x3c85efdcf712bd53, 9),
    (0x3ff00119a4edc40c, 0x3ff199b3f59c62e5, 0x3c77cf0246eb5a30, -12),
    (0x3fe2bd304682fd6e, 0xbff11fc4d45d40d1, 0xbc81461f0903735b, -1),
    (0x000d6db0bdedf0d5, 0xbff62492b28624d3, 0xbc9d6a1a082c526e, 9),
    (0x518a8e862e367dcc, 0x3ff868fe619a8422, 0x3c9f9c2a18a29ae3, 7),
    (0x3ff00007dcd2ed8b, 0x3fff7343fbee01a1, 0x3c43c62b8751d720, -18),
    (0x3feff92afd1b0f28, 0xbffb56f6d42a310d, 0xbc987322fc9aa522, -11),
    (0x3feff80a1d8a9bcb, 0xbfffdb8066b13ad8, 0xbc9b292a0ab4c10c, -11),
    (0x3ff3f44e7c61b9a8, 0x3ffc450b60ccf3f4, 0xbc849a3d09cb25aa, -3),
    (0x22d043e1f1e66796, 0xbff42fd7a68deaf9, 0x3c87b97cc93aec9e, 8),
    (0x0008a3c315c6b9a7, 0xbff62819e2f489db, 0x3c5b5dbd48f8943b, 9),
    (0x3ff000871f057ccd, 0x3ff0e3995f6f920b, 0xbc9654e312ffd4ab, -13),
    (0x04d8f0fdd7ffc8ce, 0xbff47a2fb48449b9, 0xbc94633ea45752d6, 9),
    (0x0004205f0c0af637, 0xbff62e034176fd96, 0xbc750da544a1a38b, 9),
    (0x000ed0a618d42af2, 0xbff623c973751c50, 0x3c02bfc4b91dcc86, 9),
];
#[rustfmt::skip]
const MP_LOG1P: [(u64, u64, u64, i32); 60] = [
    (0xbca7436a953f48f2, 0xbff7436a953f48f3, 0x3c9e2d1183821d4e, -53),
    (0x400f7f562e2ad52e, 0x3ff98c775e8f1667, 0x3c92f39066dad779, 0),
    (0x5bba75a948db40b0, 0x3ff3442a83337605, 0x3c8c98c68ab53cd6, 8),
    (0x8952c313010c475a, 0xbff2c313010c475a, 0x0000000000000000, -874),
    (0xbfefffffb6955c2c, 0xbfff9c38840c095e, 0x3c885fe6a5fc8cfc, 3),
    (0xa02c3022c7702421, 0xbffc3022c7702421, 0x0000000000000000, -509),
    (0x96043583a72991ba, 0xbff43583a72991ba, 0x0000000000000000, -671),
    (0xa9944511b9f3635d, 0xbff44511b9f3635d, 0x0000000000000000, -358),
    (0x664b37a3c6aa7d56, 0x3ffa96e346af9106, 0x3c8d995a361cc43c, 8),
    (0xbfeffffffffffe6c, 0xbffebc423c97ddc9, 0xbc6b5603c6c4121d, 4),
    (0x28c572295b4b1b76, 0x3ff572295b4b1b76, 0x0000000000000000, -371),
    (0x7298b4b06ce193c3, 0x3ff18f11bf9d06e7, 0x3c7efa4e462d8213, 9),
    (0x90075a3efe977c57, 0xbff75a3efe977c57, 0x0000000000000000, -767),
    (0x1f00d55399498ac5, 0x3ff0d55399498ac5, 0x0000000000000000, -527),
    (0xbfee485ab04701c5, 0xbff7664912b9b68a, 0xbc813abe32262b79, 1),
    (0xbfeffffc5f4f98fb, 0xbffa88f501708655, 0xbc7a0032f9f79a21, 3),
    (0x48ac6a549f03bc5b, 0x3ff83afec139ff90, 0x3c71e8726db4de8f, 6),
    (0xa86d4075d1f9bdff, 0xbffd4075d1f9bdff, 0x0000000000000000, -377),
    (0xbf3d7889ac5f33a6, 0xbffd7a3c11af66f1, 0x3c9be3561eacd621, -12),
    (0xbf3c9b633eb48eee, 0xbffc9cfc8b363c60, 0xbc839507e2aeb06b, -12),
    (0xbfefffffffd1b6c8, 0xbff5cfc567a4ba9b, 0xbc955474cad7c35c, 4),
    (0x39773517f8e4cb5d, 0x3ff73517f8e4cb5d, 0xb970d4aa8d434f90, -104),
    (0xbfeffff8c2fccb03, 0xbff92745414dd09e, 0xbc99a45b9b61a2e5, 3),
    (0xb0ab8d7443d87a98, 0xbffb8d7443d87a98, 0xb0a7b92580000000, -245),
    (0x15aa57bb71436e1e, 0x3ffa57bb71436e1e, 0x0000000000000000, -677),
    (0x40057a398888da9a, 0x3ff4ddefb94981c5, 0x3c90a308fcdd962e, 0),
    (0x1e39eafa9b750363, 0x3ff9eafa9b750363, 0x0000000000000000, -540),
    (0xbf3cea361b937fd4, 0xbffcebd8441ef5e7, 0xbc93443ea5d5c8e4, -12),
    (0x099d6b9eee1fdde1, 0x3ffd6b9eee1fdde1, 0x0000000000000000, -870),
    (0xbf460a5b6117ec64, 0xbff60c416102e29b, 0xbc99d47ed5667069, -11),
    (0xbf30edc4d11adb9e, 0xbff0ee5422246aa8, 0xbc6bc72121ace28f, -12),
    (0xa12526aaf044c033, 0xbff526aaf044c033, 0x0000000000000000, -493),
    (0xb358969f177a8335, 0xbff8969f177a8335, 0xb352e4b399cad2c0, -202),
    (0x3fe289962f2edfb6, 0x3ffd3f2397cc4a39, 0x3c6289ba7b6d1913, -2),
    (0xbf30497b22f8bfce, 0xbff049ffcad712a0, 0x3c943ad0cb9c0d00, -12),
    (0x3f0835d7390d7500, 0x3ff835b2971c84da, 0x3c77c154626317be, -15),
    (0x80068bf4e74c00f5, 0xbffa2fd39d3003d4, 0x0000000000000000, -1024),
    (0xbf3f4530b06b0568, 0xbfff4719c27e0326, 0x3c96d394da049886, -12),
    (0x400a7521ebd94dc0, 0x3ff75d556fb13954, 0x3c8ad018807d5fba, 0),
    (0xbf496e1157c95f85, 0xbff970985c3300e2, 0xbc7ea13b6544b3d1, -11),
    (0xadb891203771690d, 0xbff891203771690d, 0x0000000000000000, -292),
    (0x29cf7a4ea0c02a36, 0x3fff7a4ea0c02a36, 0x0000000000000000, -355),
    (0x3fff13b448a2175c, 0x3ff144622d922a44, 0xbc9bce661ce7b2e1, 0),
    (0x3fe1eb02af5140e0, 0x3ffc75144a7bf8eb, 0xbc80aba206d2e223, -2),
    (0xa7c7c864050842f6, 0xbff7c864050842f6, 0x0000000000000000, -387),
    (0x3f3e0789ba1d1040, 0x3ffe05c6fb1c44bb, 0xbc9090350f61d9e5, -12),
    (0x4023ea40da8f378c, 0x3ff326f761a7d50a, 0x3c7845cdb6f13979, 1),
    (0x78a78865c8b6be20, 0x3ff3a88ff91dbbf1, 0xbc6de620c56892d4, 9),
    (0xbfefffffffff8d86, 0xbffa738551584b50, 0x3c9750bcc5004f8c, 4),
    (0xbfefffffffffffc6, 0xbff05692e26e6f30, 0xbc9be705c5939ab1, 5),
    (0x400254d148673d33, 0x3ff30fa2f11ceecc, 0xbc8e6e2f2f673150, 0),
    (0x54f17d2019f2d600, 0x3ffd1f90c6e68d31, 0x3c97755b24ace2b0, 7),
    (0xa31fa03069942abe, 0xbfffa03069942abe, 0x0000000000000000, -462),
    (0x40216eece60a174d, 0x3ff230d390681f3e, 0x3c9a83fe1f806c3e, 1),
    (0x7caa6ecf9f316306, 0x3ff50c6229d71e29, 0x3c82721d352277da, 9),
    (0xbfeffffffff323c0, 0xbff717a0c068381a, 0xbc9bb11ccd8abc32, 4),
    (0xbfefffffffffff9a, 0xbff00e505f363f02, 0xbc9a71cf066cce88, 5),
    (0x0474a8060d0e2c34, 0x3ff4a8060d0e2c34, 0x0000000000000000, -952),
    (0x3f40b55d1ec46fb2, 0x3ff0b4460aecc983, 0xbc759114c5729624, -11),
    (0xbfefffffffe8dead, 0xbff6815bd90bafe6, 0x3c819d84f16d57b7, 4),
];
#[rustfmt::skip]
const MP_ERF: [(u64, u64, u64, i32); 60] = [
    (0x401bb3a7fa572388, 0x4000000000000000, 0xbb720b390b3ef264, -1),
    (0x40187871d7716a53, 0x4000000000000000, 0xbc676a145a46fa23, -1),
    (0x108e38674995239a, 0x3ff10ccc5a1ba854, 0x3c93df82159033d6, -758),
    (0x3fec188d0ec7df87, 0x3ff923fdfdf64282, 0x3c80605832e2da9c, -1),
    (0x93f5636f7bdc968c, 0xbff8225e09611458, 0xbc8dd0edeeafaa2f, -704),
    (0x400d622ff2df6620, 0x3fffffff91b1608c, 0xbc953cb019891fdb, -1),
    (0x3feaa9ff82d5aee6, 0x3ff85d12200faf18, 0x3c7f59d2d6493b6f, -1),
    (0x8d9e2f2340783f0b, 0xbff1079212ff596d, 0x3c8b315f12f6551c, -805),
    (0xb1b2038ac8c614b3, 0xbff453916c9795a5, 0xbc97ac11bed7887f, -228),
    (0x36d3cd433d9a807a, 0x3ff6580ce57c2923, 0xbc990e15ddbe7b04, -146),
    (0xbff634b2400b46ec, 0xbffe690c8cfb2b8a, 0x3c84de05501d87c6, -1),
    (0x3fe9fd473bc81100, 0x3ff7fa0593a9326a, 0x3c9e2c23bfb3760b, -1),
    (0x3febae2ab55f747a, 0x3ff8ebd3443a52ab, 0xbc9cbf03eff12260, -1),
    (0xbf08c96af8fdd209, 0xbffbf8098d921348, 0x3c971cbb024cc186, -15),
    (0x401f872a0ea4d478, 0x4000000000000000, 0xba2784521f89d8a6, -1),
    (0x0874568086a74a64, 0x3ff6f2e8904dda09, 0xbc59733de06bba2e, -888),
    (0x400273248e9cc118, 0x3ffff6ebc3fc25b9, 0x3c9c2315761c53e2, -1),
    (0x3fea1be801339153, 0x3ff80bd637f12319, 0xbc76976db56a1d36, -1),
    (0x3feafef7ea345297, 0x3ff88c8a97221324, 0xbc60cc2ced535bef, -1),
    (0xbff2020090419090, 0xbffc6ef33fad12be, 0x3c781c207bf4efcc, -1),
    (0x2e193d36f7ba38b7, 0x3ffc7ab338888c79, 0xbc8f677f717a696c, -286),
    (0x4015310936f3cea8, 0x3ffffffffffffd9f, 0xbc984901c002fd29, -1),
    (0x8c6c62460593dba3, 0xbff0038e4b0ca8b1, 0xbc9d295ecc9a6a23, -824),
    (0x3fe9c62160e29b22, 0x3ff7d9abc06eb1bf, 0xbc83e143b8a17719, -1),
    (0x3fe779377e48f6f0, 0x3ff66a0f77a4163f, 0x3c915b349a465458, -1),
    (0x401f2595db5feba5, 0x4000000000000000, 0xba4a7b9bdefaf8e1, -1),
    (0x1fa7c5ce28f1a81c, 0x3ffad3188ed36555, 0xbc8d0e1caf9b642b, -517),
    (0x8f127f6f3ece9f2d, 0xbff4df5d9e3c8482, 0x3c582ff4791a46b9, -782),
    (0x8265a79f37b79c49, 0xbff86f4eb9179397, 0xbc87c70ba67ca70b, -985),
    (0xa441dd5bbece7146, 0xbff4287b79514480, 0x3c9e4c903498fd1d, -443),
    (0x9f648295623c70cf, 0xbff724a6297d74e1, 0x3c7119a704fa4190, -521),
    (0x98f314de1e239eb5, 0xbff587fb9e810a82, 0xbc9847f0b5d07662, -624),
    (0x3feb3c9b18083050, 0x3ff8ae75fbb720a9, 0xbc7e5229471c766b, -1),
    (0x1aaa56d47ae85485, 0x3ffdb87809d03bdc, 0xbc610d2fcd1f2d6b, -597),
    (0xa76248262d3fe298, 0xbff4a0fb97227cf5, 0x3c82016b05ea25b1, -393),
    (0x2ee0c5e734456d5c, 0x3ff2ed269e1eb924, 0xbc7e7030f87e1f25, -273),
    (0x3fffc7d8e76c33cd, 0x3fffd74b5829f4e2, 0x3c9dd2e8e2d35a1c, -1),
    (0x4004525a00a16188, 0x3ffffd50e07d6546, 0x3c93a6b06ebfbb2d, -1),
    (0x821b41b625042c3e, 0xbffec181195c5d21, 0x3c9ad097bf54c2d5, -990),
    (0xb078a668cabe5e53, 0xbffbd088d101b302, 0xbc8993b45f946c0a, -248),
    (0xbfe88dce0ff00988, 0xbff71bc67de32dea, 0xbc8809dfd0163580, -1),
    (0x4021e4fb49e9b951, 0x4000000000000000, 0xb886d0f33cde76c1, -1),
    (0x4021d9d3e0b75a9c, 0x4000000000000000, 0xb890e11b7eec622f, -1),
    (0x40211372332be268, 0x4000000000000000, 0xb92de7b73a355497, -1),
    (0x31c1329b02b8c92b, 0x3ff367ceef49abe3, 0x3c98ad53dd53d901, -227),
    (0x84cfd49003682ced, 0xbff1f55588693b87, 0xbc806465f7fb48ac, -946),
    (0x3fea56634ae82f2c, 0x3ff82d8d5cd75b7f, 0x3c9f1e4cec160767, -1),
    (0x3feb737f240e9da6, 0x3ff8cc4de1fd0540, 0xbc4f8800727b2782, -1),
    (0x400ba7a6d13b9af2, 0x3ffffffddf2a3044, 0xbc1c0ebcce1e40ea, -1),
    (0x401922328bcae393, 0x4000000000000000, 0xbc375ba704bf413e, -1),
    (0x3feb5fad7df4491c, 0x3ff8c191804ac8aa, 0xbc5f5c587337a4b3, -1),
    (0x3feb6612d248b7b5, 0x3ff8c509aedb6625, 0xbc8387a9eb482a6a, -1),
    (0x009cbd146d4fdbf9, 0x3ff036c9ac3f173f, 0x3c8989cb76b6e103, -1013),
    (0xc0142ce297aa9328, 0xbfffffffffffdd76, 0xbc89547f943cdac1, -1),
    (0x3febca9b2c8cec41, 0x3ff8faf6f95a681d, 0x3c5c19ac7f7b951d, -1),
    (0xbfdaa1ca5bffda60, 0xbffc6728394c7c3f, 0xbc5926f51eeb075b, -2),
    (0x400b95da74fb1a84, 0x3ffffffdbc1d113a, 0xbc8909470ae75c59, -1),
    (0x32dde4fba3ccb0a5, 0x3ff0ddbbb7d3119f, 0x3c97b2d5eed02a4b, -209),
    (0x3feaca1639b3eafa, 0x3ff86f184d657d57, 0x3c9bb80e94be725a, -1),
    (0x124637d35db44742, 0x3ff9120622c2ccbb, 0x3c93e2f07041a09f, -731),
];
