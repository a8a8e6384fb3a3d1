//! Decimal text to the nearest `f64`: the one conversion every reader of the workspace
//! that lands in the browser uses (JSON numbers, the chapter's printed figures).
//!
//! Why not `str::parse::<f64>`: Rust's parser carries a table of 696 powers of five
//! (about 11 KB of incompressible data) and its fast paths, which cost the Clinic's Worker
//! module more than its size budget allows; this one computes with a small big integer
//! instead. It rounds to nearest, ties to even, exactly as Rust's does (held to it by
//! the tests below on every kind of input), so a number reads back to the same bits
//! natively, in the browser and by `str::parse`.
//!
//! The method: inputs of at most 19 significant digits are computed exactly in 128-bit
//! integers where they fit (Clinger's path for at most 15 digits and a power of ten up to
//! 22: one correctly rounded multiply or divide of two exact doubles; an integer times
//! `10^e`; a quotient by `10^k`, `k <= 21`), which covers what the workspace's writers and
//! a scan log print. Otherwise at most [`MAX_DIGITS`] significant digits are kept (the
//! rest only say whether the value lies above them, which is all rounding needs: a value
//! halfway between two doubles has at most 767 significant digits), the value `D * 10^e`
//! becomes the fraction `num / den` of two big integers, and 55 bits of their quotient
//! plus "is anything left" decide the rounding, for normal and subnormal results alike.

use alloc::vec::Vec;
use core::cmp::Ordering;

/// Significant digits kept before the rest only set the sticky bit (at least the 767 a
/// halfway case can need).
pub const MAX_DIGITS: usize = 800;

/// `text` as the nearest `f64`, or `None` if it is not a decimal number.
///
/// The grammar is Rust's for finite numbers: an optional sign, digits with an optional
/// point (`1`, `1.`, `.5`, `1.5`; at least one digit), and an optional exponent (`e` or
/// `E`, an optional sign, digits). `inf` and `NaN` are not numbers here. Results beyond
/// the range of `f64` are infinite, results below half the least subnormal are zero,
/// keeping the sign.
pub fn parse_decimal(text: &str) -> Option<f64> {
    let b = text.as_bytes();
    let mut at = 0;
    let negative = match b.first() {
        Some(b'-') => {
            at = 1;
            true
        }
        Some(b'+') => {
            at = 1;
            false
        }
        _ => false,
    };
    // One pass over the digits: their count without leading zeros (`n`), the first 19 of
    // them as an integer, and the position of the point.
    let digits_start = at;
    let mut any_digit = false;
    let mut seen_point = false;
    let mut n = 0usize;
    let mut after_point: i64 = 0;
    let mut small: u64 = 0;
    while let Some(&c) = b.get(at) {
        match c {
            b'0'..=b'9' => {
                any_digit = true;
                if seen_point {
                    after_point += 1;
                }
                if n > 0 || c != b'0' {
                    if n < 19 {
                        small = small * 10 + u64::from(c - b'0');
                    }
                    n += 1;
                }
            }
            b'.' if !seen_point => seen_point = true,
            _ => break,
        }
        at += 1;
    }
    if !any_digit {
        return None;
    }
    let digits_end = at;
    let mut exponent: i64 = 0;
    if let Some(b'e' | b'E') = b.get(at) {
        at += 1;
        let minus = match b.get(at) {
            Some(b'-') => {
                at += 1;
                true
            }
            Some(b'+') => {
                at += 1;
                false
            }
            _ => false,
        };
        let start = at;
        while let Some(&c) = b.get(at) {
            if !c.is_ascii_digit() {
                break;
            }
            // Saturate far beyond any text's length: the value is then zero or infinite.
            exponent = (exponent * 10 + i64::from(c - b'0')).min(1 << 50);
            at += 1;
        }
        if at == start {
            return None;
        }
        if minus {
            exponent = -exponent;
        }
    }
    if at != b.len() {
        return None;
    }
    // The value is (all n significant digits) 10^(exponent - after_point); the kept ones
    // stand n - kept places higher.
    let e10 = exponent - after_point;
    let small_value = if n <= 19 {
        nearest_small(small, n, e10)
    } else {
        None
    };
    let magnitude = small_value.unwrap_or_else(|| {
        let (digits, sticky) = significant_digits(&b[digits_start..digits_end]);
        nearest(&digits, e10 + (n - digits.len()) as i64, sticky)
    });
    Some(if negative { -magnitude } else { magnitude })
}

/// The significant digits of `text` (digits and at most one point), without leading
/// zeros, at most [`MAX_DIGITS`] of them, and whether any digit dropped past the limit was
/// nonzero.
fn significant_digits(text: &[u8]) -> (Vec<u8>, bool) {
    let mut digits: Vec<u8> = Vec::new();
    let mut sticky = false;
    for d in text.iter().filter(|&&c| c != b'.').map(|&c| c - b'0') {
        if digits.is_empty() && d == 0 {
            // A leading zero says nothing.
        } else if digits.len() < MAX_DIGITS {
            digits.push(d);
        } else {
            sticky |= d != 0;
        }
    }
    (digits, sticky)
}

/// The nearest double to `d 10^e10` for `d` of `n <= 19` digits, by exact integer
/// arithmetic when it fits in 128 bits; `None` otherwise (then the big integer decides).
fn nearest_small(d: u64, n: usize, e10: i64) -> Option<f64> {
    if d == 0 {
        return Some(0.0);
    }
    if n <= 15 && e10.abs() <= 22 {
        // Clinger's fast path: both operands exact, one rounding.
        let p = (0..e10.abs()).fold(1.0, |acc, _| acc * 10.0);
        let d = d as f64;
        return Some(if e10 >= 0 { d * p } else { d / p });
    }
    if (0..=38).contains(&e10) {
        // An integer: its top 55 bits and whether any below them is set.
        let value = u128::from(d).checked_mul(10u128.pow(e10 as u32))?;
        let len = 128 - value.leading_zeros() as i64;
        let (q, sticky) = if len <= 55 {
            ((value << (55 - len)) as u64, false)
        } else {
            let shift = len - 55;
            ((value >> shift) as u64, value & ((1u128 << shift) - 1) != 0)
        };
        return Some(round(q, len - 1, sticky));
    }
    if (-21..0).contains(&e10) {
        // A quotient of two integers below 2^126: 55 bits of it and its remainder.
        let den = 10u128.pow((-e10) as u32);
        let d_len = 64 - i64::from(d.leading_zeros());
        let den_len = 128 - i64::from(den.leading_zeros());
        let s = 55 + den_len - d_len;
        let (num, den) = if s >= 0 {
            (u128::from(d) << s, den)
        } else {
            (u128::from(d), den << -s)
        };
        let (mut q, mut sticky) = ((num / den) as u64, num % den != 0);
        // num / den lies in (2^54, 2^56): one bit too many at most.
        let mut s = s;
        if q >= 1 << 55 {
            sticky |= q & 1 == 1;
            q >>= 1;
            s -= 1;
        }
        return Some(round(q, 54 - s, sticky));
    }
    None
}

/// The nearest double to `0.d1 d2 ... dn * 10^(e10 + n)` (`digits` without leading
/// zeros), plus a little more when `sticky`.
fn nearest(digits: &[u8], e10: i64, sticky: bool) -> f64 {
    let mut digits = digits;
    let mut e10 = e10;
    // Trailing zeros only scale the value.
    while let [rest @ .., 0] = digits {
        digits = rest;
        e10 += 1;
    }
    if digits.is_empty() {
        return 0.0;
    }
    let n = digits.len() as i64;
    // The value lies in [10^(point - 1), 10^point).
    let point = e10 + n;
    if point > 310 {
        return f64::INFINITY;
    }
    if point < -326 {
        return 0.0;
    }
    let mut num = Big::from_digits(digits);
    let mut den = Big::one();
    if e10 >= 0 {
        num.mul_pow10(e10 as u32);
    } else {
        den.mul_pow10((-e10) as u32);
    }
    // Scale num by 2^s so that den <= num < 2 den: the value is (num / den) 2^-s.
    let mut s = den.bit_len() as i64 - num.bit_len() as i64;
    if s > 0 {
        num.shl(s as u32);
    } else {
        den.shl((-s) as u32);
    }
    if num.compare(&den) == Ordering::Less {
        num.shl(1);
        s += 1;
    }
    // 55 bits of the quotient: q in [2^54, 2^55), value = q 2^(-s - 54).
    let mut q: u64 = 0;
    for _ in 0..55 {
        q <<= 1;
        if num.compare(&den) != Ordering::Less {
            num.sub(&den);
            q |= 1;
        }
        num.shl(1);
    }
    round(q, -s, sticky || !num.is_zero())
}

/// The double nearest to `q 2^(binary - 54)` plus a little more when `sticky`, for `q` in
/// `[2^54, 2^55)` (so the value lies in `[2^binary, 2^(binary + 1))`): ties to even, normal
/// and subnormal alike.
fn round(q: u64, binary: i64, sticky: bool) -> f64 {
    if binary > 1023 {
        return f64::INFINITY;
    }
    // Bits of q below the result's last place: 2 for a normal result, more below 2^-1022.
    let drop = if binary >= -1022 {
        2
    } else {
        2 + (-1022 - binary)
    };
    if drop > 55 {
        // Below 2^-1075, half the least subnormal.
        return 0.0;
    }
    let (mut mantissa, rest, half) = (q >> drop, q & ((1u64 << drop) - 1), 1u64 << (drop - 1));
    let round_up = rest > half || (rest == half && (sticky || mantissa & 1 == 1));
    mantissa += u64::from(round_up);
    let bits = if binary >= -1022 {
        // mantissa in [2^52, 2^53]: adding it carries into the exponent field when it
        // rounded up to 2^53.
        (((binary + 1022) as u64) << 52) + mantissa
    } else {
        // A subnormal's bits are its mantissa; rounding up to 2^52 gives the least normal.
        mantissa
    };
    if bits >= 0x7ff0_0000_0000_0000 {
        return f64::INFINITY;
    }
    f64::from_bits(bits)
}

/// An unsigned big integer, little-endian 32-bit limbs, no zero limb on top.
struct Big(Vec<u32>);

impl Big {
    fn one() -> Big {
        Big(alloc::vec![1])
    }

    fn from_digits(digits: &[u8]) -> Big {
        let mut big = Big(Vec::new());
        for chunk in digits.chunks(9) {
            let mut scale = 1u32;
            let mut value = 0u32;
            for &d in chunk {
                scale *= 10;
                value = value * 10 + u32::from(d);
            }
            big.mul_add(scale, value);
        }
        big
    }

    /// self = self * m + a.
    fn mul_add(&mut self, m: u32, a: u32) {
        let mut carry = u64::from(a);
        for limb in &mut self.0 {
            let t = u64::from(*limb) * u64::from(m) + carry;
            *limb = t as u32;
            carry = t >> 32;
        }
        if carry != 0 {
            self.0.push(carry as u32);
        }
    }

    fn mul_pow10(&mut self, mut k: u32) {
        while k >= 9 {
            self.mul_add(1_000_000_000, 0);
            k -= 9;
        }
        if k > 0 {
            self.mul_add(10u32.pow(k), 0);
        }
    }

    fn is_zero(&self) -> bool {
        self.0.is_empty()
    }

    fn bit_len(&self) -> u32 {
        match self.0.last() {
            Some(&top) => 32 * (self.0.len() as u32 - 1) + (32 - top.leading_zeros()),
            None => 0,
        }
    }

    fn shl(&mut self, bits: u32) {
        if self.is_zero() {
            return;
        }
        let (limbs, bits) = ((bits / 32) as usize, bits % 32);
        if bits > 0 {
            let mut carry = 0u32;
            for limb in &mut self.0 {
                let t = (*limb << bits) | carry;
                carry = *limb >> (32 - bits);
                *limb = t;
            }
            if carry != 0 {
                self.0.push(carry);
            }
        }
        if limbs > 0 {
            self.0.splice(0..0, core::iter::repeat_n(0, limbs));
        }
    }

    fn compare(&self, other: &Big) -> Ordering {
        self.0
            .len()
            .cmp(&other.0.len())
            .then_with(|| self.0.iter().rev().cmp(other.0.iter().rev()))
    }

    /// self -= other, for other <= self.
    fn sub(&mut self, other: &Big) {
        let mut borrow = 0i64;
        for (k, limb) in self.0.iter_mut().enumerate() {
            let t = i64::from(*limb) - i64::from(other.0.get(k).copied().unwrap_or(0)) - borrow;
            borrow = i64::from(t < 0);
            *limb = t.rem_euclid(1 << 32) as u32;
        }
        while self.0.last() == Some(&0) {
            self.0.pop();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::parse_decimal;
    use alloc::format;
    use alloc::string::String;
    use inloop_core::Rng;

    /// Ours against Rust's parser: the same bits, or both refuse.
    fn agree(text: &str) {
        let ours = parse_decimal(text);
        let rust = text.parse::<f64>().ok();
        assert_eq!(
            ours.map(f64::to_bits),
            rust.map(f64::to_bits),
            "{text:?}: ours {ours:?}, Rust's {rust:?}"
        );
    }

    /// The edges: zeros, signs, the ends of the range, the subnormal boundary and its
    /// halfway points, long inputs, and the grammar's corners.
    #[test]
    fn edges_agree_with_rust() {
        let cases = [
            "0",
            "-0",
            "+0",
            "0.0",
            "00.000e5",
            ".5",
            "5.",
            "-.5",
            "1",
            "1e0",
            "1E+0",
            "1e-0",
            "0.1",
            "0.2",
            "0.3",
            "0.30000000000000004",
            "123456789012345678901234567890",
            "1.7976931348623157e308",
            "1.7976931348623158e308",
            "1.7976931348623159e308",
            "1.797693134862315807e308",
            "1e309",
            "-1e309",
            "1e310",
            "2.2250738585072014e-308",
            "2.2250738585072011e-308",
            "2.225073858507201e-308",
            "4.9406564584124654e-324",
            "5e-324",
            "2.4703282292062327e-324",
            "2.4703282292062328e-324",
            "2.47e-324",
            "2e-324",
            "3e-324",
            "7.4e-324",
            "1e-400",
            "-1e-400",
            "9007199254740993",
            "9007199254740992.5",
            "9007199254740994.999",
            "1e22",
            "1e23",
            "123456789012345e7",
            "8.98846567431158e307",
            "4.35679265819e-311",
            "0.000000000000000000001",
            "1e1000000000000",
            "1e-1000000000000",
            "1.e1",
        ];
        for text in cases {
            agree(text);
        }
        // The halfway point between 1 and its successor, to 1100 digits, then a nonzero
        // digit far out: the digits past the kept ones decide the rounding.
        let half = "1.00000000000000011102230246251565404236316680908203125";
        agree(half);
        let far = format!("{half}{}1", "0".repeat(1000));
        agree(&far);
        let below = "1.000000000000000111022302462515654042363166809082031249999";
        agree(below);
        // 2^-1075 (half the least subnormal) exactly and just above.
        let tiny = format!("{:e}", 2.0f64.powi(-1074) / 2.0);
        agree(&tiny);
        let mut long = String::from("0.");
        long.push_str(&"0".repeat(323));
        long.push_str("24703282292062327208828439643411068618252990130716238221279284125033775363510437593264991818081799618989828234772285886546332835517796989819938739800539093906315035659515570226392290858392449105184435931802849936536152500319370457678249219365623669863658480757001585769269903706311928279558551332927834338409351978015531246597263579574622766465272827220056374006485499977096599470454020828166226237857393450736339007967761930577506740176324673600968951340535537458516661134223766678604162159680461914467291840300530057530849048765391711386591646239524912623653881879636239373280423891018672348497668235089863388587925628302755995657524455507255189313690836254779186948667994968324049705821028513185451396213837722826145437693412532098591327667236328125");
        agree(&long);
        for bad in [
            "", "-", "+", ".", "e5", "1e", "1e+", "1.2.3", "1x", " 1", "1 ", "--1", "inf", "NaN",
            "0x10", "1_0",
        ] {
            assert_eq!(parse_decimal(bad), None, "{bad:?}");
        }
    }

    /// Every double's shortest text and its 17-digit text read back to it; random digit
    /// strings of every length and exponent agree with Rust's parser bit for bit.
    #[test]
    fn random_inputs_agree_with_rust() {
        let mut rng = Rng::seed_from_u64(0x0dec_10a1);
        for _ in 0..200_000 {
            let x = f64::from_bits(rng.next_u64());
            if !x.is_finite() {
                continue;
            }
            agree(&format!("{x:?}"));
            agree(&format!("{x:e}"));
            agree(&format!("{x:.16e}"));
        }
        for _ in 0..200_000 {
            let n = 1 + (rng.next_u64() % 40) as usize;
            let mut text = String::new();
            for k in 0..n {
                if k == (rng.next_u64() % (n as u64 + 1)) as usize {
                    text.push('.');
                }
                text.push(char::from(b'0' + (rng.next_u64() % 10) as u8));
            }
            let e = (rng.next_u64() % 700) as i64 - 350;
            agree(&format!("{text}e{e}"));
        }
        // The exact 128-bit paths: up to 19 digits with a power of ten from -25 to 40.
        for _ in 0..200_000 {
            let digits = rng.next_u64() % 10u64.pow(1 + (rng.next_u64() % 19) as u32);
            let e = (rng.next_u64() % 66) as i64 - 25;
            agree(&format!("{digits}e{e}"));
            let text = format!("{digits}");
            let cut = (rng.next_u64() % (text.len() as u64 + 1)) as usize;
            agree(&format!("{}.{}e{e}", &text[..cut], &text[cut..]));
        }
        // Halfway cases: a double's exact midpoint with its successor, a hair below and
        // above, across the whole range (subnormals included).
        for _ in 0..4_000 {
            let bits = rng.next_u64() & 0x7fef_ffff_ffff_ffff;
            let exact = midpoint_text(bits);
            agree(&exact);
            agree(&format!("{exact}1"));
            let (head, _) = exact.split_at(exact.len() - 1);
            agree(head);
        }
    }

    /// The exact decimal expansion of the midpoint of the double with `bits` and the next
    /// one up, `(2m + 1) 2^(e - 1)`, in plain digits (no exponent).
    fn midpoint_text(bits: u64) -> String {
        let (m, e) = if bits >> 52 == 0 {
            (bits, -1074i64)
        } else {
            (
                (bits & ((1 << 52) - 1)) | (1 << 52),
                (bits >> 52) as i64 - 1075,
            )
        };
        let odd = 2 * m + 1;
        let e = e - 1;
        // Decimal digits of odd * 2^e, as a little big-integer in base 10^9.
        let mut limbs: alloc::vec::Vec<u64> = alloc::vec![odd % 1_000_000_000, odd / 1_000_000_000];
        let scale = |limbs: &mut alloc::vec::Vec<u64>, by: u64| {
            let mut carry = 0;
            for l in limbs.iter_mut() {
                let t = *l * by + carry;
                *l = t % 1_000_000_000;
                carry = t / 1_000_000_000;
            }
            while carry > 0 {
                limbs.push(carry % 1_000_000_000);
                carry /= 1_000_000_000;
            }
        };
        let frac_digits = if e >= 0 {
            for _ in 0..e {
                scale(&mut limbs, 2);
            }
            0
        } else {
            // odd * 2^e = odd * 5^-e / 10^-e.
            for _ in 0..-e {
                scale(&mut limbs, 5);
            }
            (-e) as usize
        };
        let mut digits = String::new();
        for (k, l) in limbs.iter().rev().enumerate() {
            if k == 0 {
                digits.push_str(&format!("{l}"));
            } else {
                digits.push_str(&format!("{l:09}"));
            }
        }
        if frac_digits == 0 {
            return digits;
        }
        if digits.len() <= frac_digits {
            let pad = "0".repeat(frac_digits - digits.len() + 1);
            digits.insert_str(0, &pad);
        }
        let point = digits.len() - frac_digits;
        format!("{}.{}", &digits[..point], &digits[point..])
    }
}
