//! One-dimensional minimization by golden-section search: the search `fit_temperature`
//! runs on `log s` (F3's box, line 3) and EM's M-step runs for the truncated components.

/// Result of a one-dimensional golden-section search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoldenSection {
    /// The best point evaluated.
    pub x: f64,
    /// The objective there.
    pub value: f64,
    /// Objective evaluations made.
    pub evaluations: usize,
}

/// Golden-section minimization of `f` on `[lo, hi]` until the bracket is at most `tolerance`
/// wide: two evaluations to start, one per step, each step shrinking the bracket by
/// (sqrt 5 - 1)/2 (F3's search; also EM's 1-D M-step). Returns the best point evaluated.
/// Assumes `lo <= hi` and a positive `tolerance`; a NaN objective value is never chosen
/// over a number.
pub fn golden_section_minimize(
    mut f: impl FnMut(f64) -> f64,
    lo: f64,
    hi: f64,
    tolerance: f64,
) -> GoldenSection {
    // (sqrt 5 - 1) / 2.
    const INV_PHI: f64 = 0.618_033_988_749_894_9;
    let (mut a, mut b) = (lo, hi);
    let mut c = b - INV_PHI * (b - a);
    let mut d = a + INV_PHI * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    let mut evaluations = 2;
    // A bound on the steps keeps a bad tolerance (zero, NaN) from looping forever.
    let mut steps = 0;
    while b - a > tolerance && steps < 200 {
        if fc < fd || fd.is_nan() {
            b = d;
            d = c;
            fd = fc;
            c = b - INV_PHI * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + INV_PHI * (b - a);
            fd = f(d);
        }
        evaluations += 1;
        steps += 1;
    }
    if fc < fd || fd.is_nan() {
        GoldenSection {
            x: c,
            value: fc,
            evaluations,
        }
    } else {
        GoldenSection {
            x: d,
            value: fd,
            evaluations,
        }
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn golden_section_finds_a_parabola_minimum() {
        // Near the minimum the values differ from 3 by less than an ulp once |x - 1.25| <
        // sqrt(3 eps) = 2.6e-8, so that is as close as any comparison-based search can get.
        let g = golden_section_minimize(|x| (x - 1.25) * (x - 1.25) + 3.0, -4.0, 4.0, 1e-9);
        assert!((g.x - 1.25).abs() < 1e-7);
        assert!((g.value - 3.0).abs() < 1e-15);
        // Minimum outside the bracket: reported at the nearer end.
        let g = golden_section_minimize(|x| x, 0.0, 1.0, 1e-9);
        assert!(g.x < 1e-8);
    }
}
