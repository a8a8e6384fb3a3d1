//! The calibration instrument: randomized PIT, the reliability diagram, ECE, mean NLL and the
//! PIT histogram's chi-square ("Calibration, PIT, and ECE"; the calibrate box).
//!
//! Grading is model-agnostic: anything that states a per-beam density, CDF and atom is an
//! [`ObservationModel`] and can be graded by [`calibrate`] — the beam mixture, a learned
//! model, or a Kalman filter's Gaussian innovations ([`GaussianModel`]).

use alloc::vec::Vec;

use crate::error::{check_finite, check_range, Error, Result};
use crate::rng::Rng;
use crate::temperature::ScaleFamily;

/// Number of reliability bins and PIT-histogram bins, B = 15 (the notation table; Guo et al.).
pub const N_BINS: usize = 15;
/// Densities are floored here before the log (F1's caveat).
pub const DENSITY_FLOOR: f64 = 1e-12;
/// `ln(DENSITY_FLOOR)`, the smallest log density any model here reports.
pub const LOG_DENSITY_FLOOR: f64 = -27.631_021_115_928_547;

/// `ln(2 pi) / 2`, the Gaussian log normalizer.
const HALF_LN_2PI: f64 = 0.918_938_533_204_672_8;

/// Anything that can serve the Bayes filter as a per-beam density `p(z | z*)` and be graded
/// ("The instrument"): a density, its predictive CDF, and any atom it declares.
pub trait ObservationModel {
    /// log p(z | z*) for one beam, density floored at DENSITY_FLOOR (never -inf/NaN for finite input).
    fn beam_log_density(&self, z: f64, z_star: f64) -> f64;
    /// Predictive CDF F(z | z*), including the mass of any atom at or below z.
    fn beam_cdf(&self, z: f64, z_star: f64) -> f64;
    /// Mass of an atom exactly at z (0 for a continuous model).
    fn beam_atom(&self, _z: f64, _z_star: f64) -> f64 {
        0.0
    }
    /// Whole-scan log-likelihood from cached expected ranges: sum_k beam_log_density(z[k], z_star[k]).
    /// Summed in index order; pairs beyond the shorter slice are ignored (callers check lengths).
    fn scan_log_likelihood(&self, z: &[f64], z_star: &[f64]) -> f64 {
        z.iter()
            .zip(z_star)
            .map(|(&z_k, &z_star_k)| self.beam_log_density(z_k, z_star_k))
            .sum()
    }
    /// Whole-scan log-likelihoods of one scan against many particles: `z_star` holds
    /// `n_beams` expected ranges per particle, rows back to back, and entry `i` of the
    /// result is `scan_log_likelihood(scan, row i)` (a trailing partial row is ignored;
    /// `n_beams = 0` gives no rows). Models override it to share per-reading work across
    /// the particles of a weighting step.
    fn scan_log_likelihoods(&self, scan: &[f64], z_star: &[f64], n_beams: usize) -> Vec<f64> {
        if n_beams == 0 {
            return Vec::new();
        }
        z_star
            .chunks_exact(n_beams)
            .map(|row| self.scan_log_likelihood(scan, row))
            .collect()
    }
    /// CDF, atom and log density of one beam in one call (what calibrate's loop needs).
    /// Must equal the three separate methods; models override it to share work.
    fn beam_score(&self, z: f64, z_star: f64) -> BeamScore {
        BeamScore {
            cdf: self.beam_cdf(z, z_star),
            atom: self.beam_atom(z, z_star),
            log_density: self.beam_log_density(z, z_star),
        }
    }
    /// [`ObservationModel::beam_score`] of each `(z_star, z)` pair of `eval`, written in
    /// order into `out` (pairs beyond the shorter of the two are skipped): calibrate's
    /// loop, a chunk at a time. Models override it to compute what the model alone fixes
    /// once per chunk; the scores must stay equal to `beam_score`'s.
    fn beam_scores(&self, eval: &[(f64, f64)], out: &mut [BeamScore]) {
        for (&(z_star, z), score) in eval.iter().zip(out.iter_mut()) {
            *score = self.beam_score(z, z_star);
        }
    }
}

/// `ln 2` split as `libm` splits it: the high part has 21 trailing zero bits, so
/// `k * LN_2_HI` is exact for `|k| < 2^21`, and the low part carries the rest.
const LN_2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
/// The remainder `ln 2 - LN_2_HI`.
const LN_2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);

/// A sum of log densities kept mostly as a product: densities are multiplied into a
/// mantissa whose binary exponent is moved aside exactly whenever it leaves
/// `[2^-500, 2^500]`, so `n` beams cost one `libm::log` instead of `n` (F1's NLL; the scan
/// log-likelihood of Chapter 10). Equal to the plain sum of `ln` up to rounding;
/// deterministic (integer exponent arithmetic, a fixed order), so native and wasm32 agree
/// bit for bit.
///
/// A density in `[1e-150, 1e150]` takes the product route; anything else (and any log
/// handed over by [`LogDensitySum::add_log`]) is added to a plain sum, so NaN and
/// `-inf` propagate as they would in a sum of logs. Moving powers of two aside is exact
/// and every product stays a normal number, so when the exponent is moved does not change
/// a single bit of the result; doing it rarely keeps the multiplication chain short.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogDensitySum {
    /// Product of the densities so far, with a power of two taken out; within
    /// `[2^-500, 2^500]` between calls (1 when empty).
    mantissa: f64,
    /// The power of two taken out of the product.
    exponent: i64,
    /// The plain sum of the logs that did not take the product route.
    direct: f64,
}

impl Default for LogDensitySum {
    fn default() -> LogDensitySum {
        LogDensitySum::new()
    }
}

impl LogDensitySum {
    /// The empty sum (value 0).
    pub const fn new() -> LogDensitySum {
        LogDensitySum {
            mantissa: 1.0,
            exponent: 0,
            direct: 0.0,
        }
    }

    /// Adds `ln(density)`.
    #[inline]
    pub fn add_density(&mut self, density: f64) {
        /// 2^-500 and 2^500: a mantissa within them times a factor within [1e-150, 1e150]
        /// (inside [2^-499, 2^499]) is a normal number in [2^-999, 2^999].
        const MANTISSA_MIN: f64 = f64::from_bits((1023 - 500) << 52);
        const MANTISSA_MAX: f64 = f64::from_bits((1023 + 500) << 52);
        if (1e-150..=1e150).contains(&density) {
            self.mantissa *= density;
            if !(MANTISSA_MIN..=MANTISSA_MAX).contains(&self.mantissa) {
                self.normalize();
            }
        } else {
            self.direct += libm::log(density);
        }
    }

    /// Moves the mantissa's power of two into the exponent, leaving it in [1, 2): its
    /// exponent field is rewritten to 1023 (exact; the mantissa is a positive normal
    /// number). A mantissa of exactly 1 is left as it is.
    fn normalize(&mut self) {
        let bits = self.mantissa.to_bits();
        let biased = ((bits >> 52) & 0x7ff) as i64;
        self.exponent += biased - 1023;
        self.mantissa = f64::from_bits((bits & !(0x7ff << 52)) | (1023 << 52));
    }

    /// Adds a log density as it is (for models that state only the log).
    #[inline]
    pub fn add_log(&mut self, log_density: f64) {
        self.direct += log_density;
    }

    /// The sum: `ln(mantissa) + exponent ln 2 + direct`. With nothing but
    /// [`LogDensitySum::add_log`] calls it is exactly the plain sum of those logs.
    pub fn value(&self) -> f64 {
        let mut whole = *self;
        whole.normalize();
        let (k, mantissa) = (whole.exponent as f64, whole.mantissa);
        // k * LN_2_HI is exact while |k| < 2^21 (each density moves the exponent by at
        // most about 500, each floored one by about 40); beyond that it is rounded once,
        // as any product is.
        (k * LN_2_HI + (k * LN_2_LO + libm::log(mantissa))) + self.direct
    }
}

/// What calibrate reads from a model for one observation (calibrate box, lines 2-3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamScore {
    /// F(z), atom included.
    pub cdf: f64,
    /// Mass of the atom exactly at z; F(z^-) = cdf - atom.
    pub atom: f64,
    /// log p(z | z*), floored.
    pub log_density: f64,
}

/// v = F(z^-) + u [F(z) - F(z^-)], clamped into [0, 1] (the randomized PIT).
fn pit_from(cdf: f64, atom: f64, u: f64) -> f64 {
    let lower = cdf - atom;
    (lower + u * (cdf - lower)).clamp(0.0, 1.0)
}

/// Randomized PIT of one observation: spreads an atom uniformly over the jump it makes, so
/// an honest dropout does not pile up at v = 1 ("Calibration, PIT, and ECE"). Always draws
/// exactly one `u` from `rng`, atom or not.
pub fn randomized_pit<M: ObservationModel + ?Sized>(
    model: &M,
    z: f64,
    z_star: f64,
    rng: &mut Rng,
) -> f64 {
    let u = rng.next_f64();
    pit_from(model.beam_cdf(z, z_star), model.beam_atom(z, z_star), u)
}

/// One point of the reliability diagram (calibrate box, lines 5-8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReliabilityBin {
    /// Claimed coverage b / B.
    pub nominal: f64,
    /// Observed coverage: the fraction of PIT values <= nominal.
    pub empirical: f64,
    /// How many PIT values are <= nominal (cumulative, as the diagram plots).
    pub count: usize,
}

/// Everything calibrate returns (calibrate box, line 10).
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationReport {
    /// The reliability diagram, b = 1..B.
    pub bins: [ReliabilityBin; N_BINS],
    /// Expected calibration error: mean over bins of |empirical - nominal|. Honesty alone.
    pub ece: f64,
    /// Largest |empirical - nominal| over the bins.
    pub max_calibration_error: f64,
    /// Mean negative log score, nats per beam. Accuracy and sharpness together.
    pub mean_nll: f64,
    /// Pearson chi-square of the PIT histogram against uniform, N_BINS - 1 degrees of freedom.
    pub pit_chi2: f64,
    /// PIT counts in [k/B, (k+1)/B), k = 0..B-1; a PIT of exactly 1 lands in the last bin.
    pub pit_histogram: [usize; N_BINS],
    /// Number of observations graded.
    pub n: usize,
}

/// The bin edges b / B, b = 0..=B, computed the one way every comparison here uses.
const EDGES: [f64; N_BINS + 1] = {
    let mut edges = [0.0; N_BINS + 1];
    let mut b = 0;
    while b <= N_BINS {
        edges[b] = b as f64 / N_BINS as f64;
        b += 1;
    }
    edges
};

/// The bin edge b / B.
fn edge(b: usize) -> f64 {
    EDGES[b]
}

/// For `v` in [0, 1]: the first reliability bin that counts `v` (smallest `b` in 1..=B with
/// `v <= b/B`) and its histogram bin (`k` with `k/B <= v < (k+1)/B`, the last bin also
/// holding `v = 1`), both from one guess `floor(v B)` and branch-free corrections.
///
/// One correction step is enough: `v B` is rounded by at most an ulp and each edge `b/B`
/// by half an ulp, so the guess is off by at most one bin (the test checks every edge and
/// its neighbours against the definitions).
#[inline(always)]
fn bins_of(v: f64) -> (usize, usize) {
    let guess = (v * N_BINS as f64) as usize;
    let b = guess.clamp(1, N_BINS);
    let b = b - (b > 1 && v <= edge(b - 1)) as usize;
    let b = b + (b < N_BINS && v > edge(b)) as usize;
    let k = guess.min(N_BINS - 1);
    let k = k - (k > 0 && v < edge(k)) as usize;
    let k = k + (k + 1 < N_BINS && v >= edge(k + 1)) as usize;
    (b, k)
}

/// Grades a model on held-out `(z_star, z)` pairs (the calibrate box): one randomized PIT per
/// observation, drawn in order from `rng`, then the reliability diagram, ECE, mean NLL, PIT
/// histogram and chi-square. Counts cumulatively instead of sorting, with the box's exact
/// `v <= b/B` comparisons, so it allocates nothing. Errors on empty or non-finite input.
pub fn calibrate<M: ObservationModel + ?Sized>(
    model: &M,
    eval: &[(f64, f64)],
    rng: &mut Rng,
) -> Result<CalibrationReport> {
    if eval.is_empty() {
        return Err(Error::Empty {
            what: "evaluation set",
        });
    }
    for &(z_star, z) in eval {
        check_finite("z_star", z_star)?;
        check_finite("z", z)?;
    }
    // first[b - 1]: PIT values whose first covering reliability bin is b.
    let mut first = [0usize; N_BINS];
    let mut pit_histogram = [0usize; N_BINS];
    // A plain sum of logs, in order: the golden report pins mean_nll's bits, and a
    // one-log product (LogDensitySum) would move them in the last places.
    let mut log_score = 0.0;
    // Scored a chunk at a time into a buffer on the stack (no allocation), then graded
    // in order: the same PIT draws, counts and sum as one observation at a time.
    const CHUNK: usize = 64;
    let mut buffer = [BeamScore {
        cdf: 0.0,
        atom: 0.0,
        log_density: 0.0,
    }; CHUNK];
    for chunk in eval.chunks(CHUNK) {
        let scores = &mut buffer[..chunk.len()];
        model.beam_scores(chunk, scores);
        for score in scores.iter() {
            let v = pit_from(score.cdf, score.atom, rng.next_f64());
            let (b, k) = bins_of(v);
            first[b - 1] += 1;
            pit_histogram[k] += 1;
            log_score += score.log_density;
        }
    }
    let n = eval.len();
    let n_f = n as f64;

    let mut bins = [ReliabilityBin {
        nominal: 0.0,
        empirical: 0.0,
        count: 0,
    }; N_BINS];
    let (mut gap_sum, mut worst, mut count) = (0.0, 0.0_f64, 0usize);
    for (b, bin) in bins.iter_mut().enumerate() {
        count += first[b];
        let nominal = edge(b + 1);
        let empirical = count as f64 / n_f;
        let gap = (empirical - nominal).abs();
        gap_sum += gap;
        worst = worst.max(gap);
        *bin = ReliabilityBin {
            nominal,
            empirical,
            count,
        };
    }

    let expected = n_f / N_BINS as f64;
    let pit_chi2 = pit_histogram
        .iter()
        .map(|&c| {
            let d = c as f64 - expected;
            d * d / expected
        })
        .sum();

    Ok(CalibrationReport {
        bins,
        ece: gap_sum / N_BINS as f64,
        max_calibration_error: worst,
        mean_nll: -log_score / n_f,
        pit_chi2,
        pit_histogram,
        n,
    })
}

/// Upper tail `P(X >= x)` of a chi-square variable with an even number `dof` of degrees of
/// freedom, in closed form: `e^{-x/2} sum_{k < dof/2} (x/2)^k / k!` (the Poisson
/// identity). The PIT histogram's statistic has `N_BINS - 1 = 14`. NaN for an odd or zero
/// `dof` or a NaN `x`; 1 for `x <= 0`.
pub fn chi2_survival_even(x: f64, dof: usize) -> f64 {
    if dof == 0 || dof % 2 == 1 || x.is_nan() {
        return f64::NAN;
    }
    if x <= 0.0 {
        return 1.0;
    }
    let half = 0.5 * x;
    let (mut term, mut sum) = (1.0, 1.0);
    for k in 1..dof / 2 {
        term *= half / k as f64;
        sum += term;
    }
    (libm::exp(-half) * sum).min(1.0)
}

impl CalibrationReport {
    /// p-value of the PIT histogram's chi-square against a flat histogram, on `N_BINS - 1`
    /// degrees of freedom: how surprising this histogram would be from a calibrated model.
    pub fn pit_p_value(&self) -> f64 {
        chi2_survival_even(self.pit_chi2, N_BINS - 1)
    }

    /// Whether a flat PIT histogram survives a chi-square test at level `alpha`
    /// (`pit_p_value() >= alpha`): the widget's "close to flat" against "far from flat".
    pub fn pit_looks_flat(&self, alpha: f64) -> bool {
        self.pit_p_value() >= alpha
    }
}

/// A Gaussian forecast N(z; z_star, sigma^2): grades a Kalman filter's innovations and is the
/// test bed for fit_temperature (F3; F4 Step 3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussianModel {
    /// Forecast standard deviation; positive and finite (use [`GaussianModel::new`]).
    pub sigma: f64,
}

impl GaussianModel {
    /// A Gaussian forecast with standard deviation `sigma`, which must be positive and finite.
    pub fn new(sigma: f64) -> Result<GaussianModel> {
        check_finite("sigma", sigma)?;
        check_range("sigma", sigma, f64::MIN_POSITIVE, f64::MAX)?;
        Ok(GaussianModel { sigma })
    }

    /// `sigma`, forced positive and finite so a hand-built struct cannot produce NaN.
    fn sd(&self) -> f64 {
        if self.sigma.is_nan() {
            1.0
        } else {
            self.sigma.clamp(f64::MIN_POSITIVE, f64::MAX)
        }
    }
}

impl ObservationModel for GaussianModel {
    /// `-(z - z*)^2 / (2 sigma^2) - ln sigma - ln(2 pi)/2`, floored at `LOG_DENSITY_FLOOR`.
    fn beam_log_density(&self, z: f64, z_star: f64) -> f64 {
        let sigma = self.sd();
        let x = (z - z_star) / sigma;
        let log_density = -0.5 * x * x - libm::log(sigma) - HALF_LN_2PI;
        if log_density > LOG_DENSITY_FLOOR {
            log_density
        } else {
            LOG_DENSITY_FLOOR
        }
    }

    /// Phi((z - z*) / sigma), via erfc so both tails keep their relative precision.
    fn beam_cdf(&self, z: f64, z_star: f64) -> f64 {
        let x = (z - z_star) / self.sd();
        0.5 * libm::erfc(-x * core::f64::consts::FRAC_1_SQRT_2)
    }
}

impl ScaleFamily for GaussianModel {
    /// `sigma * s` (F3: tempering a Gaussian by kappa is scaling its width by 1/sqrt(kappa)).
    fn scaled(&self, s: f64) -> GaussianModel {
        GaussianModel {
            sigma: self.sigma * s,
        }
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use alloc::vec::Vec;

    /// Uniform on [0, 1]: F(z) = z, so the PIT of (_, v) is exactly v, and the density is 1.
    struct Identity;
    impl ObservationModel for Identity {
        fn beam_log_density(&self, _z: f64, _z_star: f64) -> f64 {
            0.0
        }
        fn beam_cdf(&self, z: f64, _z_star: f64) -> f64 {
            z.clamp(0.0, 1.0)
        }
    }

    #[test]
    fn log_floor_constant_is_ln_of_the_floor() {
        assert_eq!(LOG_DENSITY_FLOOR, libm::log(DENSITY_FLOOR));
        assert!((HALF_LN_2PI - 0.5 * libm::log(2.0 * core::f64::consts::PI)).abs() < 2e-16);
    }

    #[test]
    fn hand_built_pit_set() {
        // v = {0, 0.05, 2/15, 0.5, 0.99, 1}, worked by hand:
        // histogram [2,0,1,0,0,0,0,1,0,0,0,0,0,0,2] (2/15 opens bin 2; 1.0 joins the last);
        // expected 6/15 = 0.4 per bin: chi2 = 2 * 1.6^2/0.4 + 2 * 0.6^2/0.4 + 11 * 0.4^2/0.4
        // = 12.8 + 1.8 + 4.4 = 19.0.
        // Coverage #{v <= b/15}: 2, 3 (2/15 counts, <=), 3,3,3,3,3, 4 x 7, 6. The gaps in
        // fifteenths are 4, 5.5, 4.5, 3.5, 2.5, 1.5, 0.5, 2, 1, 0, 1, 2, 3, 4, 0: sum 35,
        // so ECE = 35/225 = 7/45 and the largest gap 5.5/15 = 11/30.
        let vs = [0.0, 0.05, 2.0 / 15.0, 0.5, 0.99, 1.0];
        let eval: Vec<(f64, f64)> = vs.iter().map(|&v| (0.0, v)).collect();
        let r = calibrate(&Identity, &eval, &mut Rng::seed_from_u64(1)).unwrap();
        assert_eq!(
            r.pit_histogram,
            [2, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 2]
        );
        assert!((r.pit_chi2 - 19.0).abs() < 1e-12);
        let counts: Vec<usize> = r.bins.iter().map(|b| b.count).collect();
        assert_eq!(counts, [2, 3, 3, 3, 3, 3, 3, 4, 4, 4, 4, 4, 4, 4, 6]);
        assert!((r.ece - 7.0 / 45.0).abs() < 1e-12);
        assert!((r.max_calibration_error - 11.0 / 30.0).abs() < 1e-12);
        assert_eq!(r.mean_nll, 0.0);
        assert_eq!(r.n, 6);
        assert_eq!(r.bins[14].nominal, 1.0);
        assert!((r.bins[0].empirical - 1.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn pit_of_one_lands_in_the_last_bin() {
        let r = calibrate(&Identity, &[(0.0, 1.0)], &mut Rng::seed_from_u64(2)).unwrap();
        let mut expected = [0usize; N_BINS];
        expected[N_BINS - 1] = 1;
        assert_eq!(r.pit_histogram, expected);
        // Only b = 15 covers v = 1: gaps are b/15 for b < 15, so ECE = (1+..+14)/225.
        assert!((r.ece - 105.0 / 225.0).abs() < 1e-12);
    }

    #[test]
    fn bad_input_is_an_error() {
        let mut rng = Rng::seed_from_u64(3);
        assert_eq!(
            calibrate(&Identity, &[], &mut rng),
            Err(Error::Empty {
                what: "evaluation set"
            })
        );
        assert_eq!(
            calibrate(&Identity, &[(0.0, 0.5), (0.0, f64::NAN)], &mut rng),
            Err(Error::NonFinite { what: "z" })
        );
        assert_eq!(
            calibrate(&Identity, &[(f64::INFINITY, 0.5)], &mut rng),
            Err(Error::NonFinite { what: "z_star" })
        );
        assert!(GaussianModel::new(0.0).is_err());
        assert!(GaussianModel::new(-1.0).is_err());
        assert!(GaussianModel::new(f64::NAN).is_err());
    }

    #[test]
    fn counting_equals_the_sorted_definition() {
        // The box's definition by brute force: the PITs from randomized_pit with the same
        // stream, sorted, then counted per edge — must agree exactly with calibrate.
        let model = GaussianModel::new(0.8).unwrap();
        let mut data_rng = Rng::seed_from_u64(4);
        let eval: Vec<(f64, f64)> = (0..3000)
            .map(|_| {
                let z_star = data_rng.uniform(-2.0, 2.0);
                (z_star, z_star + data_rng.gaussian(0.0, 1.0))
            })
            .collect();
        let report = calibrate(&model, &eval, &mut Rng::seed_from_u64(5)).unwrap();
        let mut rng = Rng::seed_from_u64(5);
        let mut pit: Vec<f64> = eval
            .iter()
            .map(|&(zs, z)| randomized_pit(&model, z, zs, &mut rng))
            .collect();
        pit.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let n = pit.len() as f64;
        let mut ece = 0.0;
        for b in 0..N_BINS {
            let nominal = (b + 1) as f64 / N_BINS as f64;
            let count = pit.partition_point(|&v| v <= nominal);
            assert_eq!(report.bins[b].count, count);
            ece += (count as f64 / n - nominal).abs();
        }
        assert!((report.ece - ece / N_BINS as f64).abs() < 1e-15);
        let mut hist = [0usize; N_BINS];
        for &v in &pit {
            hist[((v * N_BINS as f64) as usize).min(N_BINS - 1)] += 1;
        }
        assert_eq!(report.pit_histogram, hist);
        // sigma 0.8 against data of spread 1 is too narrow (overconfident), so the histogram
        // is a U: P(v < 1/15) = Phi(-1.50 / 1.25) = 0.115, the middle bin 2 Phi(0.067) - 1 = 0.053.
        assert!(hist[0] > hist[7] && hist[14] > hist[7]);
        // Deterministic: the same seed gives the same report.
        assert_eq!(
            report,
            calibrate(&model, &eval, &mut Rng::seed_from_u64(5)).unwrap()
        );
    }

    #[test]
    fn gaussian_model_by_hand() {
        let g = GaussianModel::new(2.0).unwrap();
        // z - z* = 1, sigma = 2: -log p = ln(2 pi)/2 + ln 2 + 1/8.
        let by_hand = 0.5 * libm::log(2.0 * core::f64::consts::PI) + libm::log(2.0) + 0.125;
        assert!((g.beam_log_density(4.0, 3.0) + by_hand).abs() < 1e-14);
        assert_eq!(g.beam_cdf(3.0, 3.0), 0.5);
        // Phi(1) = 0.841344746068543.
        assert!((g.beam_cdf(5.0, 3.0) - 0.841_344_746_068_543).abs() < 1e-14);
        assert_eq!(g.beam_atom(5.0, 3.0), 0.0);
        assert_eq!(g.beam_log_density(1e6, 0.0), LOG_DENSITY_FLOOR);
        let r = calibrate(&g, &[(3.0, 4.0), (3.0, 2.0)], &mut Rng::seed_from_u64(6)).unwrap();
        assert!((r.mean_nll - by_hand).abs() < 1e-14);
        assert_eq!(g.scaled(0.5).sigma, 1.0);
        // The default scan likelihood is the sum over beams.
        let s = g.scan_log_likelihood(&[4.0, 2.0], &[3.0, 3.0]);
        assert!((s + 2.0 * by_hand).abs() < 1e-13);
    }

    #[test]
    fn chi2_tail_matches_the_integrated_density_and_the_table() {
        // The chi-square(14) density x^6 e^{-x/2} / (2^7 6!) integrated by Simpson's rule
        // from x to 400 (far past any mass), against the closed form.
        let density = |x: f64| libm::pow(x, 6.0) * libm::exp(-x / 2.0) / (128.0 * 720.0);
        for &x in &[0.5, 5.0, 13.3, 23.684_791, 36.12, 60.0, 150.0] {
            let (n, hi) = (200_000, 400.0);
            let h = (hi - x) / n as f64;
            let mut s = density(x) + density(hi);
            for i in 1..n {
                s += density(x + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
            }
            let integral = s * h / 3.0;
            let closed = chi2_survival_even(x, 14);
            assert!(
                (closed - integral).abs() < 1e-12 + 1e-9 * integral,
                "{x}: {closed} vs {integral}"
            );
        }
        // Printed tables: the 95% and 99.9% points of chi-square(14) are 23.685 and 36.123.
        assert!((chi2_survival_even(23.684_791, 14) - 0.05).abs() < 1e-6);
        assert!((chi2_survival_even(36.123_3, 14) - 0.001).abs() < 1e-6);
        // dof = 2 is the exponential: P(X >= x) = e^{-x/2}.
        assert_eq!(chi2_survival_even(3.0, 2), libm::exp(-1.5));
        assert_eq!(chi2_survival_even(-1.0, 14), 1.0);
        assert!(chi2_survival_even(1.0, 3).is_nan() && chi2_survival_even(f64::NAN, 4).is_nan());
    }

    #[test]
    fn one_step_bins_equal_the_definitions() {
        // The definitions by search, against bins_of at every edge, a few ulps either side
        // of it, and a fine grid in between.
        let first_by_search = |v: f64| (1..=N_BINS).find(|&b| v <= edge(b)).unwrap();
        let histogram_by_search = |v: f64| {
            (0..N_BINS)
                .rev()
                .find(|&k| v >= edge(k))
                .unwrap()
                .min(N_BINS - 1)
        };
        let mut values: Vec<f64> = (0..=150_000).map(|i| i as f64 / 150_000.0).collect();
        for b in 0..=N_BINS {
            let e = edge(b);
            let mut up = e;
            let mut down = e;
            for _ in 0..4 {
                up = f64::from_bits(up.to_bits() + 1);
                if down > 0.0 {
                    down = f64::from_bits(down.to_bits() - 1);
                }
                values.extend([up, down, e, b as f64 / N_BINS as f64]);
            }
        }
        for v in values.into_iter().filter(|v| (0.0..=1.0).contains(v)) {
            assert_eq!(
                bins_of(v),
                (first_by_search(v), histogram_by_search(v)),
                "v = {v}"
            );
        }
    }

    /// The diff_kf-style reference: normalize to [0.5, 1) after every product.
    fn log_sum_normalizing_every_step(densities: &[f64]) -> f64 {
        let (mut mantissa, mut exponent, mut direct) = (1.0f64, 0i64, 0.0);
        for &x in densities {
            if (1e-150..=1e150).contains(&x) {
                let bits = (mantissa * x).to_bits();
                exponent += ((bits >> 52) & 0x7ff) as i64 - 1022;
                mantissa = f64::from_bits((bits & !(0x7ff << 52)) | (1022 << 52));
            } else {
                direct += libm::log(x);
            }
        }
        // Back to [1, 2) for the same final split as LogDensitySum.
        let (mantissa, exponent) = (mantissa * 2.0, exponent - 1);
        let k = exponent as f64;
        (k * LN_2_HI + (k * LN_2_LO + libm::log(mantissa))) + direct
    }

    #[test]
    fn log_density_sum_is_the_sum_of_logs() {
        // Densities log-uniform over 1e-200 .. 1e200, so both routes (product and direct
        // log) and many exponent moves are exercised.
        let mut rng = Rng::seed_from_u64(7);
        for n in [1usize, 2, 16, 1200, 20_000] {
            let densities: Vec<f64> = (0..n)
                .map(|_| libm::exp(rng.uniform(-460.0, 460.0)))
                .collect();
            let mut sum = LogDensitySum::new();
            for &d in &densities {
                sum.add_density(d);
            }
            let logs: f64 = densities.iter().map(|&d| libm::log(d)).sum();
            let scale: f64 = densities.iter().map(|&d| libm::log(d).abs()).sum();
            assert!(
                (sum.value() - logs).abs() <= 1e-15 * scale + 1e-15,
                "n = {n}: {} vs {logs}",
                sum.value()
            );
            // When the exponent is moved aside changes no bit.
            assert_eq!(
                sum.value().to_bits(),
                log_sum_normalizing_every_step(&densities).to_bits()
            );
        }
        // ln 2 split: its parts add up to ln 2, and the high part has 21 spare bits.
        assert_eq!(LN_2_HI + LN_2_LO, core::f64::consts::LN_2);
        assert_eq!(LN_2_HI.to_bits() & ((1 << 21) - 1), 0);
    }

    #[test]
    fn log_density_sum_edge_cases() {
        assert_eq!(LogDensitySum::new().value(), 0.0);
        assert_eq!(LogDensitySum::default(), LogDensitySum::new());
        // Only logs handed over: exactly the plain sum, in order.
        let logs = [-0.3, 1.7, -27.631_021_115_928_547, 0.1];
        let mut sum = LogDensitySum::new();
        for &l in &logs {
            sum.add_log(l);
        }
        let plain = ((0.0 + logs[0] + logs[1]) + logs[2]) + logs[3];
        assert_eq!(sum.value().to_bits(), plain.to_bits());
        // A zero density is -inf, a NaN stays NaN, as in a sum of logs.
        let mut zero = LogDensitySum::new();
        zero.add_density(0.5);
        zero.add_density(0.0);
        assert_eq!(zero.value(), f64::NEG_INFINITY);
        let mut nan = LogDensitySum::new();
        nan.add_density(f64::NAN);
        nan.add_density(2.0);
        assert!(nan.value().is_nan());
        // 4000 floored densities: a long way below f64's range as a product, fine as a sum.
        let mut tiny = LogDensitySum::new();
        for _ in 0..4000 {
            tiny.add_density(DENSITY_FLOOR);
        }
        assert!((tiny.value() - 4000.0 * LOG_DENSITY_FLOOR).abs() < 1e-10);
    }
}
