//! The calibration instrument: randomized PIT, the reliability diagram, ECE, mean NLL and the
//! PIT histogram's chi-square ("Calibration, PIT, and ECE"; the calibrate box).
//!
//! Grading is model-agnostic: anything that states a per-beam density, CDF and atom is an
//! [`ObservationModel`] and can be graded by [`calibrate`] — the beam mixture, a learned
//! model, or a Kalman filter's Gaussian innovations ([`GaussianModel`](crate::GaussianModel)).

use alloc::vec::Vec;

use crate::error::{check_finite, Error, Result};
use crate::model::{BeamScore, ObservationModel};
use crate::rng::Rng;

/// Number of reliability bins and PIT-histogram bins, B = 15 (the notation table; Guo et al.).
pub const N_BINS: usize = 15;

/// v = F(z^-) + u [F(z) - F(z^-)], clamped into [0, 1] (the randomized PIT).
fn pit_from(cdf: f64, atom: f64, u: f64) -> f64 {
    let lower = cdf - atom;
    (lower + u * (cdf - lower)).clamp(0.0, 1.0)
}

/// Randomized PIT of one observation: spreads an atom uniformly over the jump it makes, so
/// an honest dropout does not pile up at v = 1 ("Calibration, PIT, and ECE"). Always draws
/// exactly one `u` from `rng`, atom or not.
///
/// ```
/// use inloop_core::{randomized_pit, BeamModel, BeamParams, GaussianModel, Rng};
///
/// // A reading at the forecast's median has PIT 1/2, whatever u is drawn.
/// let g = GaussianModel::new(0.2).unwrap();
/// let mut rng = Rng::seed_from_u64(1);
/// assert_eq!(randomized_pit(&g, 3.0, 3.0, &mut rng), 0.5);
/// // A dropout under a beam model with a 4% atom at max range lands uniformly on the
/// // jump [F(8^-), F(8)] = [0.96, 1].
/// let params = BeamParams {
///     z_hit: 0.9,
///     z_short: 0.0,
///     z_max: 0.04,
///     z_rand: 0.06,
///     sigma_hit: 0.1,
///     lambda_short: 1.0,
/// };
/// let beam = BeamModel::new(params, 8.0).unwrap();
/// let v = randomized_pit(&beam, 8.0, 5.0, &mut rng);
/// assert!((0.96 - 1e-12..=1.0).contains(&v));
/// ```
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
///
/// ```
/// use inloop_core::{calibrate, ObservationModel, Rng, N_BINS};
///
/// /// The uniform forecast on [0, 1]: F(z) = z, so a reading's PIT is the reading.
/// struct Uniform;
/// impl ObservationModel for Uniform {
///     fn beam_log_density(&self, _z: f64, _z_star: f64) -> f64 {
///         0.0
///     }
///     fn beam_cdf(&self, z: f64, _z_star: f64) -> f64 {
///         z.clamp(0.0, 1.0)
///     }
/// }
///
/// // One reading at the centre of each of the 15 bins: every claimed coverage b/15 is met
/// // exactly and the histogram is flat, so ECE = 0 and chi2 = 0; log 1 = 0 gives NLL 0.
/// let eval: Vec<(f64, f64)> = (0..N_BINS)
///     .map(|k| (0.0, (k as f64 + 0.5) / N_BINS as f64))
///     .collect();
/// let report = calibrate(&Uniform, &eval, &mut Rng::seed_from_u64(7)).unwrap();
/// assert!(report.ece.abs() < 1e-15 && report.pit_chi2.abs() < 1e-12);
/// assert_eq!(report.pit_histogram, [1; N_BINS]);
/// assert_eq!(report.mean_nll, 0.0);
/// ```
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
    let mut tally = Tally::new();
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
            tally.add(
                pit_from(score.cdf, score.atom, rng.next_f64()),
                score.log_density,
            );
        }
    }
    Ok(tally.report())
}

/// The running counts calibrate keeps (lines 5-10 of the box, without a sort): how many
/// PITs first fall under each claimed level, the histogram, and the sum of log scores.
/// The counts are kept in four interleaved copies (observation `i` into copy `i mod 4`,
/// added up at the end: integers, so the same counts), so that consecutive observations
/// in the same bin do not wait on each other's increment.
#[derive(Debug, Clone, Copy)]
struct Tally {
    /// `first[lane][b - 1]`: PIT values whose first covering reliability bin is `b`.
    first: [[usize; N_BINS]; 4],
    pit_histogram: [[usize; N_BINS]; 4],
    /// A plain sum of logs, in order: the golden report pins mean_nll's bits, and a
    /// one-log product (`LogDensitySum`) would move them in the last places.
    log_score: f64,
    n: usize,
}

impl Tally {
    fn new() -> Tally {
        Tally {
            first: [[0; N_BINS]; 4],
            pit_histogram: [[0; N_BINS]; 4],
            log_score: 0.0,
            n: 0,
        }
    }

    #[inline]
    fn add(&mut self, v: f64, log_density: f64) {
        let (b, k) = bins_of(v);
        let lane = self.n % 4;
        self.first[lane][b - 1] += 1;
        self.pit_histogram[lane][k] += 1;
        self.log_score += log_density;
        self.n += 1;
    }

    /// The counts of the four copies added up.
    fn merged(copies: &[[usize; N_BINS]; 4]) -> [usize; N_BINS] {
        let mut out = [0; N_BINS];
        for copy in copies {
            for (o, &c) in out.iter_mut().zip(copy) {
                *o += c;
            }
        }
        out
    }

    fn report(&self) -> CalibrationReport {
        let n_f = self.n as f64;
        let first = Tally::merged(&self.first);
        let pit_histogram = Tally::merged(&self.pit_histogram);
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
        CalibrationReport {
            bins,
            ece: gap_sum / N_BINS as f64,
            max_calibration_error: worst,
            mean_nll: -self.log_score / n_f,
            pit_chi2,
            pit_histogram,
            n: self.n,
        }
    }
}

/// The PIT histogram of `pits` (bin `k` holds `k/B <= v < (k+1)/B`, the last also `v = 1`;
/// values outside `[0, 1]` are clamped into it): the box's "histogram of v" on its own.
pub fn pit_histogram(pits: &[f64]) -> [usize; N_BINS] {
    let mut histogram = [0usize; N_BINS];
    for &v in pits {
        histogram[bins_of(v.clamp(0.0, 1.0)).1] += 1;
    }
    histogram
}

/// Pearson's chi-square of a histogram against a flat one with the same total.
pub fn chi2_against_flat(histogram: &[usize]) -> f64 {
    let n: usize = histogram.iter().sum();
    let expected = n as f64 / histogram.len().max(1) as f64;
    histogram
        .iter()
        .map(|&c| {
            let d = c as f64 - expected;
            d * d / expected
        })
        .sum()
}

/// How many resamples [`bootstrap_calibration`] draws (chosen before any result).
pub const BOOTSTRAP_RESAMPLES: usize = 1000;

/// A bootstrap interval of one statistic: the percentile interval of the resamples, moved
/// by the bootstrap's own bias (`report - mean of the resamples`) and kept at or above 0.
/// ECE and chi-square are biased upward on a resample (a resample of a flat histogram is
/// less flat: its chi-square is about the sample's plus `N_BINS - 1`), so the plain
/// percentile interval would miss the very value it is meant to surround.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// The lower end (the `(1 - level) / 2` quantile).
    pub lo: f64,
    /// The upper end (the `(1 + level) / 2` quantile).
    pub hi: f64,
}

/// Bootstrap intervals of a calibration report's noisy statistics: how far ECE, the PIT
/// chi-square and the NLL could move had another draw of the same size been graded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CalibrationIntervals {
    /// Nominal coverage of each interval (0.95).
    pub level: f64,
    /// Resamples drawn.
    pub resamples: usize,
    /// ECE.
    pub ece: Interval,
    /// PIT chi-square.
    pub pit_chi2: Interval,
    /// Mean NLL.
    pub mean_nll: Interval,
}

/// Bias-corrected bootstrap intervals (see [`Interval`]) at `level` for [`calibrate`]'s
/// ECE, chi-square and NLL on
/// `eval`: the PIT of each reading is drawn once, from `pit_rng` exactly as `calibrate`
/// draws it (so the report at the centre is `calibrate`'s), then `resamples` sets of
/// `eval.len()` readings are drawn with replacement from `resample_rng` and graded. Errors
/// as `calibrate` does, and on `resamples = 0` or a level outside (0, 1).
pub fn bootstrap_calibration<M: ObservationModel + ?Sized>(
    model: &M,
    eval: &[(f64, f64)],
    pit_rng: &mut Rng,
    resamples: usize,
    level: f64,
    resample_rng: &mut Rng,
) -> Result<CalibrationIntervals> {
    crate::error::check_range("bootstrap level", level, 1e-9, 1.0 - 1e-9)?;
    if resamples == 0 {
        return Err(Error::Empty {
            what: "bootstrap resamples",
        });
    }
    if eval.is_empty() {
        return Err(Error::Empty {
            what: "evaluation set",
        });
    }
    let mut pits = Vec::with_capacity(eval.len());
    for &(z_star, z) in eval {
        check_finite("z_star", z_star)?;
        check_finite("z", z)?;
        let s = model.beam_score(z, z_star);
        pits.push((pit_from(s.cdf, s.atom, pit_rng.next_f64()), s.log_density));
    }
    let n = pits.len();
    let (mut ece, mut chi2, mut nll) = (
        Vec::with_capacity(resamples),
        Vec::with_capacity(resamples),
        Vec::with_capacity(resamples),
    );
    for _ in 0..resamples {
        let mut tally = Tally::new();
        for _ in 0..n {
            let (v, log_density) = pits[resample_rng.below(n)];
            tally.add(v, log_density);
        }
        let r = tally.report();
        ece.push(r.ece);
        chi2.push(r.pit_chi2);
        nll.push(r.mean_nll);
    }
    let mut centre = Tally::new();
    for &(v, log_density) in &pits {
        centre.add(v, log_density);
    }
    let report = centre.report();
    let interval = |values: &mut Vec<f64>, at_sample: f64, floor: f64| {
        let mean = values.iter().sum::<f64>() / resamples as f64;
        let shift = at_sample - mean;
        values.sort_by(f64::total_cmp);
        let at = |q: f64| values[((q * resamples as f64) as usize).min(resamples - 1)];
        Interval {
            lo: (at((1.0 - level) / 2.0) + shift).max(floor),
            hi: (at((1.0 + level) / 2.0) + shift).max(floor),
        }
    };
    Ok(CalibrationIntervals {
        level,
        resamples,
        ece: interval(&mut ece, report.ece, 0.0),
        pit_chi2: interval(&mut chi2, report.pit_chi2, 0.0),
        mean_nll: interval(&mut nll, report.mean_nll, f64::NEG_INFINITY),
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
    (crate::vmath::exp(-half) * sum).min(1.0)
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

/// The calibrate box as written: every randomized PIT collected, sorted, and each bin's
/// coverage read off the sorted list (`acc(b) = |{i : v_i <= b/B}| / N`). The fast
/// [`calibrate`] counts in one pass without sorting or allocating and must return the same
/// report, bit for bit (the tests check it).
pub mod textbook {
    use alloc::vec::Vec;

    use super::{edge, randomized_pit, CalibrationReport, ReliabilityBin, N_BINS};
    use crate::error::{check_finite, Error, Result};
    use crate::model::ObservationModel;
    use crate::rng::Rng;

    /// The box's `calibrate(model, D, B)` with `B = N_BINS`, drawing one `u` per
    /// observation from `rng` in order, as [`super::calibrate`] does.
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
        // Lines 1-4: the PITs and the log scores.
        let mut pit: Vec<f64> = Vec::with_capacity(eval.len());
        let mut log_score = 0.0;
        for &(z_star, z) in eval {
            pit.push(randomized_pit(model, z, z_star, rng));
            log_score += model.beam_log_density(z, z_star);
        }
        pit.sort_by(f64::total_cmp);
        let n = pit.len();
        let n_f = n as f64;
        // Lines 5-9: coverage of each claimed level b / B, and the ECE.
        let mut bins = [ReliabilityBin {
            nominal: 0.0,
            empirical: 0.0,
            count: 0,
        }; N_BINS];
        let (mut gap_sum, mut worst) = (0.0, 0.0_f64);
        for (b, bin) in bins.iter_mut().enumerate() {
            let nominal = edge(b + 1);
            let count = pit.partition_point(|&v| v <= nominal);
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
        // Line 10: the histogram of v, bin k holding k/B <= v < (k+1)/B (the last one also
        // v = 1), and its chi-square against a flat histogram.
        let below = |e: f64| pit.partition_point(|&v| v < e);
        let mut pit_histogram = [0usize; N_BINS];
        for (k, count) in pit_histogram.iter_mut().enumerate() {
            let upper = if k + 1 == N_BINS {
                n
            } else {
                below(edge(k + 1))
            };
            *count = upper - below(edge(k));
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
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::gaussian::GaussianModel;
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
        // The box by sorting against the one-pass count, for a smooth model, for the beam
        // mixture with its atom, and for PITs sitting exactly on the bin edges.
        let model = GaussianModel::new(0.8).unwrap();
        let mut data_rng = Rng::seed_from_u64(4);
        let eval: Vec<(f64, f64)> = (0..3000)
            .map(|_| {
                let z_star = data_rng.uniform(-2.0, 2.0);
                (z_star, z_star + data_rng.gaussian(0.0, 1.0))
            })
            .collect();
        let report = calibrate(&model, &eval, &mut Rng::seed_from_u64(5)).unwrap();
        let sorted = textbook::calibrate(&model, &eval, &mut Rng::seed_from_u64(5)).unwrap();
        assert_eq!(report, sorted);
        let hist = report.pit_histogram;
        // sigma 0.8 against data of spread 1 is too narrow (overconfident), so the histogram
        // is a U: P(v < 1/15) = Phi(-1.50 / 1.25) = 0.115, the middle bin 2 Phi(0.067) - 1 = 0.053.
        assert!(hist[0] > hist[7] && hist[14] > hist[7]);

        let beam = crate::beam::BeamModel::new(
            crate::beam::BeamParams {
                z_hit: 0.8,
                z_short: 0.1,
                z_max: 0.05,
                z_rand: 0.05,
                sigma_hit: 0.1,
                lambda_short: 1.0,
            },
            8.0,
        )
        .unwrap();
        let eval: Vec<(f64, f64)> = (0..3000)
            .map(|_| {
                let z_star = data_rng.uniform(0.2, 8.0);
                (z_star, beam.sample(z_star, &mut data_rng))
            })
            .collect();
        let fast = calibrate(&beam, &eval, &mut Rng::seed_from_u64(6)).unwrap();
        assert_eq!(
            fast,
            textbook::calibrate(&beam, &eval, &mut Rng::seed_from_u64(6)).unwrap()
        );

        let edges: Vec<(f64, f64)> = (0..=N_BINS).map(|b| (0.0, edge(b))).collect();
        let fast = calibrate(&Identity, &edges, &mut Rng::seed_from_u64(7)).unwrap();
        assert_eq!(
            fast,
            textbook::calibrate(&Identity, &edges, &mut Rng::seed_from_u64(7)).unwrap()
        );
    }

    #[test]
    fn bootstrap_intervals_hold_the_sampling_spread() {
        // A calibrated Gaussian forecast graded on 1200 readings. The intervals surround
        // the report's own values, and their widths are the sampling spread: other data
        // sets of the same size land within one width of this one's ECE.
        let model = GaussianModel::new(1.0).unwrap();
        let data = |seed: u64| -> Vec<(f64, f64)> {
            let mut rng = Rng::seed_from_u64(seed);
            (0..1200).map(|_| (0.0, rng.normal())).collect()
        };
        let eval = data(1);
        let report = calibrate(&model, &eval, &mut Rng::seed_from_u64(2)).unwrap();
        let b = bootstrap_calibration(
            &model,
            &eval,
            &mut Rng::seed_from_u64(2),
            BOOTSTRAP_RESAMPLES,
            0.95,
            &mut Rng::seed_from_u64(3),
        )
        .unwrap();
        assert!(
            b.ece.lo <= report.ece && report.ece <= b.ece.hi,
            "{b:?} {report:?}"
        );
        assert!(b.pit_chi2.lo <= report.pit_chi2 && report.pit_chi2 <= b.pit_chi2.hi);
        assert!(b.mean_nll.lo <= report.mean_nll && report.mean_nll <= b.mean_nll.hi);
        let covered = (10..50)
            .filter(|&seed| {
                let other = calibrate(&model, &data(seed), &mut Rng::seed_from_u64(seed)).unwrap();
                (other.ece - report.ece).abs() <= b.ece.hi - b.ece.lo
            })
            .count();
        assert!(covered >= 30, "{covered} of 40");
        assert!(bootstrap_calibration(
            &model,
            &eval,
            &mut Rng::seed_from_u64(2),
            0,
            0.95,
            &mut Rng::seed_from_u64(3)
        )
        .is_err());
        assert!(bootstrap_calibration(
            &model,
            &eval,
            &mut Rng::seed_from_u64(2),
            10,
            1.5,
            &mut Rng::seed_from_u64(3)
        )
        .is_err());
    }

    #[test]
    fn histogram_and_chi2_of_pits_equal_calibrates() {
        let model = GaussianModel::new(0.7).unwrap();
        let mut data = Rng::seed_from_u64(21);
        let eval: Vec<(f64, f64)> = (0..500).map(|_| (0.0, data.normal())).collect();
        let report = calibrate(&model, &eval, &mut Rng::seed_from_u64(22)).unwrap();
        let mut rng = Rng::seed_from_u64(22);
        let pits: Vec<f64> = eval
            .iter()
            .map(|&(zs, z)| randomized_pit(&model, z, zs, &mut rng))
            .collect();
        assert_eq!(pit_histogram(&pits), report.pit_histogram);
        assert_eq!(
            chi2_against_flat(&report.pit_histogram).to_bits(),
            report.pit_chi2.to_bits()
        );
    }

    #[test]
    fn chi2_tail_matches_the_integrated_density_and_the_table() {
        // The chi-square(14) density x^6 e^{-x/2} / (2^7 6!) integrated by Simpson's rule
        // from x to 400 (far past any mass), against the closed form.
        let density = |x: f64| libm::pow(x, 6.0) * crate::vmath::exp(-x / 2.0) / (128.0 * 720.0);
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
        assert_eq!(chi2_survival_even(3.0, 2), crate::vmath::exp(-1.5));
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
}
