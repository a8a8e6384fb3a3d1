//! Checkable sentences the first register left out, each measured on fixed seeds: F6's
//! unbiasedness of soft resampling at every lambda (line 340), what a PIT's shape says
//! (lines 29 and 105-108), the entropy floor of the log score (95), the randomized PIT's
//! reduction for a continuous forecast (114), tempering as a change of width (200), and
//! two counts the chapter states about its own text (13, 253).

use alloc::vec::Vec;

use crate::clinic::{Book, Claim, Figure};
use crate::mcl::MotionNoise;
use inloop_core::{randomized_pit, soft_resample, GaussianModel, ObservationModel, Particle, Rng};
use inloop_core::{ScaleFamily, N_BINS};

use super::spec;

/// The lambdas at which line 340's unbiasedness is tested (chosen before any result).
pub const UNBIASED_LAMBDAS: [f64; 6] = [0.1, 0.25, 0.5, 0.75, 0.9, 1.0];

/// Soft resamplings per lambda for line 340's test.
pub const UNBIASED_RUNS: usize = 20_000;

/// The statistical bound of the tests on many draws: a true claim exceeds 4 standard
/// errors about once in 16 000 tries (two-sided normal tail).
pub const STANDARD_ERRORS: &str = "4";

/// Line 340, F6: after a soft resample the estimate `(1/M) sum w'_j f(x_j)` is unbiased
/// for the pre-resampling `sum w_i f(x_i)` at every lambda in (0, 1]. For each of
/// [`UNBIASED_LAMBDAS`], [`UNBIASED_RUNS`] resamplings of one skewed 8-particle cloud; the
/// largest distance of the mean estimate from the target, in standard errors.
fn soft_resample_bias() -> f64 {
    let mut rng = Rng::seed_from_u64(340);
    UNBIASED_LAMBDAS
        .iter()
        .map(|&lambda| bias_in_standard_errors(lambda, true, &mut rng))
        .fold(0.0, f64::max)
}

/// The distance of the mean post-resampling estimate from the pre-resampling one, in
/// standard errors, over [`UNBIASED_RUNS`] soft resamplings at `lambda`; `corrected` false
/// drops the survivors' `w / q` weights (the biased estimator the test must catch).
fn bias_in_standard_errors(lambda: f64, corrected: bool, rng: &mut Rng) -> f64 {
    let weights = [0.5, 0.2, 0.1, 0.08, 0.06, 0.03, 0.02, 0.01];
    let values = [3.0, -1.0, 0.5, 7.0, -4.0, 2.0, 10.0, -6.0];
    let total: f64 = weights.iter().sum();
    let target: f64 = weights.iter().zip(&values).map(|(w, v)| w * v).sum::<f64>() / total;
    let (mut sum, mut sum2) = (0.0, 0.0);
    for _ in 0..UNBIASED_RUNS {
        let mut cloud: Vec<Particle<f64>> = weights
            .iter()
            .zip(&values)
            .map(|(&weight, &state)| Particle { state, weight })
            .collect();
        if soft_resample(&mut cloud, lambda, rng).is_err() {
            return f64::NAN;
        }
        let m = cloud.len() as f64;
        let weight = |p: &Particle<f64>| if corrected { p.weight } else { 1.0 };
        let estimate = cloud.iter().map(|p| weight(p) * p.state).sum::<f64>() / m;
        sum += estimate;
        sum2 += estimate * estimate;
    }
    let n = UNBIASED_RUNS as f64;
    let mean = sum / n;
    let var = ((sum2 - n * mean * mean) / (n - 1.0)).max(0.0);
    let se = libm::sqrt(var / n);
    let bias = (mean - target).abs();
    if se > 0.0 {
        bias / se
    } else if bias <= 1e-12 * target.abs().max(1.0) {
        0.0
    } else {
        f64::INFINITY
    }
}

/// `n` readings `z* + bias + N(0, sd^2)` at z* = 0, graded by a Gaussian of width `width`
/// centred on z*: the PIT histogram.
fn gaussian_pit_histogram(sd: f64, bias: f64, width: f64, seed: u64) -> [usize; N_BINS] {
    let mut hist = [0usize; N_BINS];
    let Ok(model) = GaussianModel::new(width) else {
        return hist;
    };
    let mut rng = Rng::seed_from_u64(seed);
    for _ in 0..20_000 {
        let z = rng.gaussian(bias, sd);
        let v = randomized_pit(&model, z, 0.0, &mut rng);
        hist[((v * N_BINS as f64) as usize).min(N_BINS - 1)] += 1;
    }
    hist
}

/// The middle five bins' mean count over the two end bins' (a hump is above 1).
fn middle_over_ends(h: &[usize; N_BINS]) -> f64 {
    let middle = h[5..10].iter().sum::<usize>() as f64 / 5.0;
    middle / (0.5 * (h[0] + h[N_BINS - 1]) as f64)
}

/// The rank (Spearman) correlation of the bin counts with the bin index: near 1 when the
/// histogram rises across the bins, whatever the curve (a bias's PIT density grows
/// exponentially in the normal score, not in a line). Ties share their mean rank.
fn tilt(h: &[usize; N_BINS]) -> f64 {
    let mut order: Vec<usize> = (0..N_BINS).collect();
    order.sort_by_key(|&i| h[i]);
    let mut rank = [0.0; N_BINS];
    let mut i = 0;
    while i < N_BINS {
        let mut j = i;
        while j + 1 < N_BINS && h[order[j + 1]] == h[order[i]] {
            j += 1;
        }
        for &k in &order[i..=j] {
            rank[k] = (i + j) as f64 / 2.0;
        }
        i = j + 1;
    }
    let n = N_BINS as f64;
    let m = (n - 1.0) / 2.0;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (i, &r) in rank.iter().enumerate() {
        let (dx, dy) = (i as f64 - m, r - m);
        sxy += dx * dy;
        sxx += dx * dx;
        syy += dy * dy;
    }
    sxy / libm::sqrt(sxx * syy)
}

/// Line 95, F1 Step 4: the truth's expected log score is its entropy. The true Gaussian's
/// mean NLL on 20 000 of its own readings minus `ln(sigma sqrt(2 pi e))`, in standard
/// errors.
fn entropy_floor() -> f64 {
    let sigma = 0.2;
    let Ok(truth) = GaussianModel::new(sigma) else {
        return f64::NAN;
    };
    let mut rng = Rng::seed_from_u64(95);
    let nll: Vec<f64> = (0..20_000)
        .map(|_| -truth.beam_log_density(rng.gaussian(0.0, sigma), 0.0))
        .collect();
    let n = nll.len() as f64;
    let mean = nll.iter().sum::<f64>() / n;
    let var = nll.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0);
    let entropy = libm::log(sigma * libm::sqrt(2.0 * core::f64::consts::PI * core::f64::consts::E));
    (mean - entropy).abs() / libm::sqrt(var / n)
}

/// Line 114: for a continuous forecast the randomized PIT is the plain one, whatever u is
/// drawn: the largest difference over 1000 readings.
fn randomized_is_plain() -> f64 {
    let Ok(model) = GaussianModel::new(0.2) else {
        return f64::NAN;
    };
    let mut rng = Rng::seed_from_u64(114);
    (0..1000)
        .map(|_| {
            let z = rng.gaussian(0.0, 0.3);
            (randomized_pit(&model, z, 0.0, &mut rng) - model.beam_cdf(z, 0.0)).abs()
        })
        .fold(0.0, f64::max)
}

/// Line 200: kappa times a Gaussian's log density differs from the log density at width
/// `sigma / sqrt(kappa)` by a constant: the spread of that difference over a grid of z, at
/// kappa = 0.5, 2 and 5.
fn tempering_is_width() -> f64 {
    let Ok(base) = GaussianModel::new(0.2) else {
        return f64::NAN;
    };
    let mut worst: f64 = 0.0;
    for kappa in [0.5, 2.0, 5.0] {
        let narrow = base.scaled(1.0 / libm::sqrt(kappa));
        let diffs: Vec<f64> = (-20..=20)
            .map(|k| {
                let z = k as f64 * 0.02;
                kappa * base.beam_log_density(z, 0.0) - narrow.beam_log_density(z, 0.0)
            })
            .collect();
        let (lo, hi) = diffs
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &d| {
                (lo.min(d), hi.max(d))
            });
        worst = worst.max(hi - lo);
    }
    worst
}

/// The names of the updates F5's Step 1 displays (lines 253-255), in its order.
pub const F5_STEP1_UPDATES: [&str; 6] = ["mu_bar", "sigma_bar^2", "S", "K", "mu", "sigma^2"];

/// The alphas of the odometry motion model this crate implements (Chapter 5's, as in
/// Thrun et al.): destructured so a change of the model changes the count.
fn odometry_alphas() -> f64 {
    let MotionNoise {
        alpha1,
        alpha2,
        alpha3,
        alpha4,
    } = MotionNoise {
        alpha1: 0.0,
        alpha2: 0.0,
        alpha3: 0.0,
        alpha4: 0.0,
    };
    [alpha1, alpha2, alpha3, alpha4].len() as f64
}

/// The sentences' claims.
pub fn sentence_claims() -> Vec<Claim> {
    let wide = gaussian_pit_histogram(0.2, 0.0, 0.4, 105);
    let biased = gaussian_pit_histogram(0.2, 0.15, 0.2, 108);
    let bound = Figure::new(STANDARD_ERRORS).note("standard errors");
    let updates = F5_STEP1_UPDATES.len() as f64;
    alloc::vec![
        spec(
            "odometry_alphas",
            13,
            "the odometry motion model's alpha parameters: how many our model (Chapter 5's) has",
            Book::Stated(Figure::new("6")),
        )
        .on(odometry_alphas()),
        spec(
            "pit_hump_wide",
            29,
            "a forecast too wide gives a hump: middle five bins over the end bins (Gaussian readings of sd 0.2 graded at 0.4)",
            Book::Above(Figure::new("1")),
        )
        .on(middle_over_ends(&wide)),
        spec(
            "pit_tilt_biased",
            108,
            "a biased forecast gives a tilt: rank correlation of bin count with bin index (readings 0.75 sd above the forecast's mean)",
            Book::Above(Figure::new("0.9")),
        )
        .reading("a tilt: the counts rise across the bins")
        .on(tilt(&biased)),
        spec(
            "entropy_floor",
            95,
            "the truth's expected log score is its entropy: its mean NLL on its own readings minus H(p)",
            Book::Below(bound),
        )
        .reading("20 000 readings of a Gaussian; the distance in standard errors")
        .on(entropy_floor()),
        spec(
            "randomized_reduces",
            114,
            "for a continuous forecast the randomized PIT is the plain one: largest difference",
            Book::Exactly(Figure::new("0")),
        )
        .definitional()
        .on(randomized_is_plain()),
        spec(
            "tempering_is_width",
            200,
            "a tempered Gaussian is the Gaussian at width sigma / sqrt(kappa): spread of kappa log N(z; sigma) - log N(z; sigma / sqrt(kappa)) over z",
            Book::AtMost(Figure::new("1e-12")),
        )
        .definitional()
        .on(tempering_is_width()),
        spec(
            "five_equations",
            253,
            "F5 Step 1's composed map: how many updates it displays",
            Book::Stated(Figure::new("5")),
        )
        .reading("the count of the displayed updates (mu_bar, sigma_bar^2, S, K, mu, sigma^2), which our DiffKf1d computes one by one")
        .on_both(updates, Some(updates)),
        spec(
            "soft_resample_unbiased",
            340,
            "soft resampling is unbiased for every lambda in (0, 1]: largest bias of the post-resampling estimate over lambda = 0.1, 0.25, 0.5, 0.75, 0.9, 1",
            Book::Below(bound),
        )
        .reading("20 000 resamplings of one 8-particle cloud per lambda; the bias in standard errors")
        .on(soft_resample_bias()),
    ]
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn the_tilt_and_hump_measures_read_known_shapes() {
        let mut rising = [0usize; N_BINS];
        for (i, c) in rising.iter_mut().enumerate() {
            *c = 100 + 10 * i;
        }
        assert!((tilt(&rising) - 1.0).abs() < 1e-12);
        let mut hump = [10usize; N_BINS];
        hump[5..10].iter_mut().for_each(|c| *c = 30);
        assert!((middle_over_ends(&hump) - 3.0).abs() < 1e-12);
        // A calibrated Gaussian's histogram is neither.
        let flat = gaussian_pit_histogram(0.2, 0.0, 0.2, 1);
        assert!(tilt(&flat).abs() < 0.7 && (middle_over_ends(&flat) - 1.0).abs() < 0.2);
        // Ranks: a falling histogram is -1, ties take their mean rank.
        let falling: [usize; N_BINS] = core::array::from_fn(|i| 1000 - i);
        assert!((tilt(&falling) + 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_biased_resampler_would_be_caught() {
        // Without the w / q correction the estimate at lambda = 0.1 is nearly the plain mean
        // of the states (1.44 against the weighted 1.87): the test's bound has the power to
        // see it.
        let mut rng = Rng::seed_from_u64(1);
        assert!(bias_in_standard_errors(0.1, false, &mut rng) > 10.0);
        assert!(bias_in_standard_errors(0.1, true, &mut rng) < 4.0);
    }
}
