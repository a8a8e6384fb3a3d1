//! Weighted particles, the low-variance resampler, and F6's soft resampling.
//!
//! Classical resampling is piecewise constant in the weights, so no gradient crosses
//! it (F6, Step 1). Soft resampling draws from the mixture
//! `q(i) = lambda w_i + (1 - lambda)/M` and keeps the importance ratio `w_i / q(i)` on
//! each survivor, which keeps the estimator unbiased (Step 3) and lets a fraction
//! `1 - lambda` of the gradient through in expectation (Step 4).
//!
//! Both resamplers walk the same comb (Thrun's Table 4.4): one uniform offset
//! `r` and `M` teeth `r + m/M`. Here `r` is drawn from `(0, 1/M]` rather than
//! `[0, 1/M)`, so that no tooth sits at 0 and a particle whose proposal mass is zero
//! can never be picked; and the walk never passes the last particle with positive
//! mass, so rounding in the running sum cannot push it past the end.

use alloc::vec;
use alloc::vec::Vec;

use crate::error::{Error, Result};
use crate::rng::Rng;

/// One hypothesis of a particle filter: a state and its (unnormalized) importance
/// weight (F6).
#[derive(Debug, Clone, PartialEq)]
pub struct Particle<S> {
    /// The hypothesized state.
    pub state: S,
    /// Its importance weight; non-negative and finite.
    pub weight: f64,
}

/// Validates the weights (F6, `soft_resample` line 1) and returns their running sums
/// `W_i = w_0 + ... + w_i` (unnormalized; the total is the last) and the last index
/// with positive weight. Rejects an empty set, NaN or infinite weights, negative
/// weights, and an all-zero set.
///
/// Storing the running sums lets the comb compute every normalized cumulative mass
/// independently of the one before, instead of re-adding them one by one.
fn cumulative_weights<T>(items: &[T], weight_of: impl Fn(&T) -> f64) -> Result<(Vec<f64>, usize)> {
    if items.is_empty() {
        return Err(Error::Empty { what: "particles" });
    }
    // One pass builds the running sums and notes, without branching, whether any weight
    // is bad; only then is the set searched for the first offender, to name it.
    let (mut total, mut all_valid) = (0.0, true);
    let cumulative: Vec<f64> = items
        .iter()
        .map(|item| {
            let weight = weight_of(item);
            all_valid &= (0.0..=f64::MAX).contains(&weight);
            total += weight;
            total
        })
        .collect();
    if !all_valid {
        for item in items {
            let weight = weight_of(item);
            if !weight.is_finite() {
                return Err(Error::NonFinite {
                    what: "particle weights",
                });
            }
            if weight < 0.0 {
                return Err(Error::OutOfRange {
                    what: "particle weight",
                    value: weight,
                    min: 0.0,
                    max: f64::INFINITY,
                });
            }
        }
    }
    if total <= 0.0 {
        return Err(Error::Invalid {
            what: "particle weights",
            why: "all weights are zero, so there is nothing to resample from".into(),
        });
    }
    if !total.is_finite() {
        return Err(Error::NonFinite {
            what: "sum of particle weights",
        });
    }
    // The last positive weight, searched from the end (usually found at once).
    let last_positive = items
        .iter()
        .rposition(|item| weight_of(item) > 0.0)
        .unwrap_or(0);
    Ok((cumulative, last_positive))
}

/// The comb of Thrun's Table 4.4 through a proposal over `0..m` given by its
/// cumulative masses `c_i = q(0) + ... + q(i)`, yielded in index order by `cumulative`
/// (non-decreasing, ending at 1 up to rounding). With teeth `u_k = r + k/m`, tooth `k`
/// goes to the first index whose cumulative mass reaches it (Table 4.4's `while U > c`).
///
/// Rather than walking teeth and indices together (a data-dependent branch per tooth,
/// which the processor mispredicts about once per particle), it computes how many
/// teeth each index's cumulative mass covers, `n_i = floor((c_i - r) m) + 1`
/// (non-decreasing in `i`), and returns the tally `t[n]` of indices covering exactly
/// `n` teeth (`m + 1` entries). Tooth `k`'s index is then the running tally
/// `t[0] + ... + t[k]`: the first index with `n_i > k` is the number of indices with
/// `n_i <= k` ([`gather_survivors`] reads it off). The same selection as the walk,
/// without unpredictable branches.
fn comb_tally(m: usize, cumulative: impl Iterator<Item = f64>, rng: &mut Rng) -> Vec<usize> {
    let teeth = m as f64;
    // r in (0, 1/M]: every tooth is strictly positive, so a zero-mass index at the
    // start of the walk is always stepped over.
    let r = (1.0 - rng.next_f64()) / teeth;
    // tally[n]: how many indices cover exactly n teeth.
    let mut tally: Vec<usize> = vec![0; m + 1];
    for c in cumulative.take(m) {
        let x = (c - r) * teeth;
        // `as` truncates toward zero, which is floor here since x >= 0; x is at most
        // about m, far inside i64.
        let covered = if x < 0.0 {
            0
        } else {
            ((x as i64) as usize + 1).min(m)
        };
        tally[covered] += 1;
    }
    tally
}

/// The survivors of a comb: tooth `k` takes particle `min(t[0] + ... + t[k], last)` from
/// [`comb_tally`]'s tally, where `last` is the last index with positive mass (no tooth
/// goes past it, whatever rounding does to the cumulative sum), as a copy of its state
/// with weight `weight_of(its weight)`. Returns them in tooth order with the sum of their
/// weights, taken in the same pass in four interleaved lanes (survivor `k` into lane
/// `k mod 4`) combined as `(l0 + l1) + (l2 + l3)`: a fixed order, with four independent
/// chains of additions instead of one.
fn gather_survivors<S: Clone>(
    source: &[Particle<S>],
    tally: &[usize],
    last: usize,
    weight_of: impl Fn(f64) -> f64,
) -> (Vec<Particle<S>>, f64) {
    let m = source.len();
    let mut survivors = Vec::with_capacity(m);
    let mut lanes = [0.0; 4];
    let mut passed = 0usize;
    let mut take = |lane: &mut f64, count: usize| {
        passed += count;
        let p = &source[passed.min(last)];
        let weight = weight_of(p.weight);
        *lane += weight;
        survivors.push(Particle {
            state: p.state.clone(),
            weight,
        });
    };
    let teeth = &tally[..m.min(tally.len())];
    let mut chunks = teeth.chunks_exact(4);
    for chunk in &mut chunks {
        for (lane, &count) in lanes.iter_mut().zip(chunk) {
            take(lane, count);
        }
    }
    for (lane, &count) in lanes.iter_mut().zip(chunks.remainder()) {
        take(lane, count);
    }
    (survivors, (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]))
}

/// Thrun's Table 4.4 low-variance sampler; afterwards all weights are 1/M.
///
/// Each particle is copied either floor(M w_i) or ceil(M w_i) times (w normalized),
/// which is why this sampler loses less diversity than multinomial draws.
/// Errors: empty set, non-finite or negative weights, all weights zero.
pub fn low_variance_resample<S: Clone>(
    particles: &mut Vec<Particle<S>>,
    rng: &mut Rng,
) -> Result<()> {
    let (cumulative, last) = cumulative_weights(particles, |p| p.weight)?;
    let m = cumulative.len();
    let inv_total = 1.0 / cumulative[m - 1];
    let uniform = 1.0 / m as f64;
    let tally = comb_tally(m, cumulative.iter().map(|&c| c * inv_total), rng);
    drop(cumulative);
    *particles = gather_survivors(particles, &tally, last, |_| uniform).0;
    Ok(())
}

/// F6: draw by the comb through q(i) = lambda w_i + (1-lambda)/M, give each survivor
/// w_i/q(i) (state and weight gathered from the same index), return the mean
/// transmission mean over survivors of ((1-lambda)/M)/q(i).
///
/// Here `w` is the normalized weight, so the survivors' weights average 1 in
/// expectation and `(1/M) sum_j w'_j f(x_j)` is an unbiased estimate of the
/// pre-resampling `sum_i w_i f(x_i)` (F6, Step 3). The returned transmission is the
/// mean of `d log w' / d log w` over survivors, whose expectation is `1 - lambda`
/// (F6, Step 4). `lambda = 1` is the classical sampler with importance weights of 1
/// (up to rounding); `lambda = 0` keeps every particle once with weight `M w_i`.
/// Errors: lambda outside [0, 1] or non-finite; empty set; non-finite or negative
/// weights; all weights zero. On error the set is left unchanged.
///
/// ```
/// use inloop_core::{soft_resample, Particle, Rng};
///
/// // At lambda = 0 the proposal is uniform: each particle survives once with weight M w_i,
/// // and the whole gradient gets through (transmission 1 - lambda = 1).
/// let mut cloud: Vec<Particle<u32>> = [0.1, 0.2, 0.3, 0.4]
///     .iter()
///     .zip(0..)
///     .map(|(&weight, state)| Particle { state, weight })
///     .collect();
/// let transmission = soft_resample(&mut cloud, 0.0, &mut Rng::seed_from_u64(3)).unwrap();
/// assert_eq!(transmission, 1.0);
/// let states: Vec<u32> = cloud.iter().map(|p| p.state).collect();
/// assert_eq!(states, [0, 1, 2, 3]);
/// for (p, m_w) in cloud.iter().zip([0.4, 0.8, 1.2, 1.6]) {
///     assert!((p.weight - m_w).abs() < 1e-12);
/// }
/// ```
pub fn soft_resample<S: Clone>(
    particles: &mut Vec<Particle<S>>,
    lambda: f64,
    rng: &mut Rng,
) -> Result<f64> {
    crate::error::check_range("lambda", lambda, 0.0, 1.0)?;
    let (cumulative, last_positive) = cumulative_weights(particles, |p| p.weight)?;
    let m = cumulative.len();
    let inv_total = 1.0 / cumulative[m - 1];
    // F6 Step 3: the defensive mixture of the weights and the uniform. With
    // lambda < 1 every index has mass; with lambda = 1 only the positive weights do.
    let floor = (1.0 - lambda) / m as f64;
    let last = if floor > 0.0 { m - 1 } else { last_positive };
    // q(0) + ... + q(i) = lambda W_i / total + (i + 1) (1 - lambda) / M, with i + 1
    // counted in floating point (exact: every count is far below 2^53).
    let mut count = 0.0;
    let q_cumulative = cumulative.iter().map(|&c| {
        count += 1.0;
        lambda * (c * inv_total) + count * floor
    });
    let tally = comb_tally(m, q_cumulative, rng);
    drop(cumulative);

    // w' = w / q(i) with w = weight / total; q(i) > 0 for every picked index: the comb
    // never stops on a zero-mass index.
    let (survivors, weight_sum) = gather_survivors(particles, &tally, last, |weight| {
        let w = weight * inv_total;
        w / (lambda * w + floor)
    });
    // Each survivor passes ((1 - lambda)/M) / q(i) = 1 - lambda w_i / q(i) = 1 - lambda w'
    // (F6 Step 4), so the mean transmission is 1 - lambda mean(w'), with no second
    // division per survivor. Exactly 1 at lambda = 0 and exactly 0 at lambda = 1, where
    // every w' is w / w = 1.
    let transmission = 1.0 - lambda * (weight_sum / m as f64);
    *particles = survivors;
    Ok(transmission)
}

/// The self-normalized weighted mean `sum w_i v_i / sum w_i` (a small helper for
/// filter estimates, F6). Errors: empty or mismatched inputs, non-finite values,
/// negative weights, all weights zero.
pub fn weighted_mean(values: &[f64], weights: &[f64]) -> Result<f64> {
    crate::error::check_all_finite("values", values)?;
    if weights.len() != values.len() {
        return Err(Error::Shape {
            what: "weights",
            expected: values.len(),
            found: weights.len(),
        });
    }
    let (cumulative, _) = cumulative_weights(weights, |&w| w)?;
    let total = cumulative[cumulative.len() - 1];
    Ok(weights.iter().zip(values).map(|(w, v)| w * v).sum::<f64>() / total)
}

/// F6's `soft_resample` box as written: the comb walked tooth by tooth (`while U > c do
/// i = i + 1`), each survivor given `w / q(i)`, and the transmission as the box defines it,
/// the mean over survivors of `((1 - lambda) / M) / q(i)`. The fast [`soft_resample`]
/// replaces the walk by a tally with no data-dependent branch and must pick the same
/// survivors with the same weights, bit for bit (the tests check it).
pub mod textbook {
    use alloc::vec::Vec;

    use super::{cumulative_weights, Particle};
    use crate::error::Result;
    use crate::rng::Rng;

    /// The box's `soft_resample(X_t, lambda, rng)`, one tooth at a time. Draws the same
    /// offset `r` in `(0, 1/M]` as the fast path and computes each cumulative mass
    /// `c_i = lambda W_i / W + (i + 1)(1 - lambda) / M` the same way, so the two agree to
    /// the bit; the walk never passes the last index with positive mass.
    pub fn soft_resample<S: Clone>(
        particles: &mut Vec<Particle<S>>,
        lambda: f64,
        rng: &mut Rng,
    ) -> Result<f64> {
        crate::error::check_range("lambda", lambda, 0.0, 1.0)?;
        let (cumulative, last_positive) = cumulative_weights(particles, |p| p.weight)?;
        let m = cumulative.len();
        let inv_total = 1.0 / cumulative[m - 1];
        let floor = (1.0 - lambda) / m as f64;
        let last = if floor > 0.0 { m - 1 } else { last_positive };
        let teeth = m as f64;
        let r = (1.0 - rng.next_f64()) / teeth;
        // Tooth k is covered by index i once (c_i - r) M >= k, i.e. U = r + k/M <= c_i.
        let covered = |i: usize| {
            let c = lambda * (cumulative[i] * inv_total) + (i + 1) as f64 * floor;
            let x = (c - r) * teeth;
            if x < 0.0 {
                0
            } else {
                (libm::floor(x) as usize + 1).min(m)
            }
        };
        let mut survivors = Vec::with_capacity(m);
        let mut transmission = 0.0;
        let mut i = 0;
        for k in 0..m {
            while i < m && covered(i) <= k {
                i += 1;
            }
            let source = &particles[i.min(last)];
            let w = source.weight * inv_total;
            let q = lambda * w + floor;
            transmission += floor / q;
            survivors.push(Particle {
                state: source.state.clone(),
                weight: w / q,
            });
        }
        *particles = survivors;
        Ok(transmission / teeth)
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    /// A deliberately skewed cloud: states x_i = i, weights growing like i^4 plus two
    /// exact zeros, so most of the mass sits on a few particles at the top.
    fn skewed_cloud() -> Vec<Particle<f64>> {
        (0..40)
            .map(|i| {
                let x = i as f64;
                let weight = if i == 0 || i == 17 {
                    0.0
                } else {
                    (x / 39.0).powi(4)
                };
                Particle { state: x, weight }
            })
            .collect()
    }

    /// A test function that is not linear in the state, so that gathering the state and
    /// the weight from different indices would show.
    fn f(x: f64) -> f64 {
        libm::sin(0.3 * x) + 0.05 * x * x
    }

    fn target(cloud: &[Particle<f64>]) -> f64 {
        let total: f64 = cloud.iter().map(|p| p.weight).sum();
        cloud.iter().map(|p| p.weight / total * f(p.state)).sum()
    }

    #[test]
    fn tally_and_gather_equal_the_textbook_walk_bit_for_bit() {
        let mut rng = Rng::seed_from_u64(404);
        for trial in 0..300 {
            let m = 1 + rng.below(if trial % 10 == 0 { 3000 } else { 50 });
            let cloud: Vec<Particle<usize>> = (0..m)
                .map(|i| Particle {
                    state: i,
                    weight: match rng.below(5) {
                        0 => 0.0,
                        1 => 1e-3 * rng.next_f64(),
                        _ => crate::vmath::exp(rng.gaussian(0.0, 2.0)),
                    },
                })
                .collect();
            if cloud.iter().all(|p| p.weight == 0.0) {
                continue;
            }
            for lambda in [0.0, 0.3, 0.5, 1.0] {
                let seed = rng.next_u64();
                let mut out = cloud.clone();
                let t = soft_resample(&mut out, lambda, &mut Rng::seed_from_u64(seed)).unwrap();
                let mut walked = cloud.clone();
                let t_walked =
                    textbook::soft_resample(&mut walked, lambda, &mut Rng::seed_from_u64(seed))
                        .unwrap();
                assert_eq!(out, walked, "m = {m}, lambda = {lambda}");
                // The box's transmission, mean of ((1 - lambda)/M)/q(i), against the fast
                // path's 1 - lambda mean(w'): equal up to the rounding of an M-term mean.
                assert!(
                    (t - t_walked).abs() <= 4.0 * m as f64 * f64::EPSILON,
                    "{t} vs {t_walked}"
                );
            }
            // Low variance: the lambda = 1 comb with every weight 1/M.
            let seed = rng.next_u64();
            let mut out = cloud.clone();
            low_variance_resample(&mut out, &mut Rng::seed_from_u64(seed)).unwrap();
            let mut walked = cloud.clone();
            textbook::soft_resample(&mut walked, 1.0, &mut Rng::seed_from_u64(seed)).unwrap();
            let states: Vec<usize> = walked.iter().map(|p| p.state).collect();
            assert_eq!(out.iter().map(|p| p.state).collect::<Vec<_>>(), states);
            assert!(out.iter().all(|p| p.weight == 1.0 / m as f64));
        }
    }

    fn mean_and_standard_error(samples: &[f64]) -> (f64, f64) {
        let n = samples.len() as f64;
        let mean = samples.iter().sum::<f64>() / n;
        let var = samples.iter().map(|s| (s - mean) * (s - mean)).sum::<f64>() / (n - 1.0);
        (mean, libm::sqrt(var / n))
    }

    #[test]
    fn low_variance_copies_each_particle_floor_or_ceil_of_m_w() {
        let cloud = skewed_cloud();
        let total: f64 = cloud.iter().map(|p| p.weight).sum();
        let m = cloud.len() as f64;
        let mut rng = Rng::seed_from_u64(5);
        for _ in 0..200 {
            let mut out = cloud.clone();
            low_variance_resample(&mut out, &mut rng).unwrap();
            assert_eq!(out.len(), cloud.len());
            for p in &cloud {
                let copies = out.iter().filter(|q| q.state == p.state).count() as f64;
                let expected = m * p.weight / total;
                assert!(
                    copies >= libm::floor(expected) - 1e-9 && copies <= libm::ceil(expected) + 1e-9,
                    "state {}: {copies} copies, M w = {expected}",
                    p.state
                );
            }
            assert!(out.iter().all(|q| (q.weight - 1.0 / m).abs() < 1e-15));
        }
    }

    #[test]
    fn the_comb_never_picks_a_zero_weight_or_runs_past_the_end() {
        // Mass only on the first particle, then only on the last: either way every
        // survivor must be that particle, including at the comb's floating-point end.
        let mut rng = Rng::seed_from_u64(9);
        for hot in [0usize, 6] {
            for _ in 0..500 {
                let mut cloud: Vec<Particle<usize>> = (0..7)
                    .map(|i| Particle {
                        state: i,
                        weight: if i == hot { 0.3 } else { 0.0 },
                    })
                    .collect();
                low_variance_resample(&mut cloud, &mut rng).unwrap();
                assert!(cloud.iter().all(|p| p.state == hot));
                let mut cloud: Vec<Particle<usize>> = (0..7)
                    .map(|i| Particle {
                        state: i,
                        weight: if i == hot { 0.3 } else { 0.0 },
                    })
                    .collect();
                let t = soft_resample(&mut cloud, 1.0, &mut rng).unwrap();
                assert!(cloud.iter().all(|p| p.state == hot && p.weight.is_finite()));
                assert_eq!(t, 0.0);
            }
        }
    }

    /// F6 Step 3: E[(1/M) sum_j w'_j f(x_j)] = sum_i w_i f(x_i) with w normalized. The
    /// division is by M, not by sum w': that is the estimator whose expectation is the
    /// identity in Step 3; the self-normalized ratio is only consistent. The comb is
    /// stratified, so its single-draw variance is not the multinomial one: the standard
    /// error is estimated from the repetitions.
    #[test]
    fn soft_resample_is_unbiased_for_every_lambda() {
        let cloud = skewed_cloud();
        let truth = target(&cloud);
        let m = cloud.len() as f64;
        let mut rng = Rng::seed_from_u64(77);
        for lambda in [0.25, 0.5, 0.75, 1.0] {
            let estimates: Vec<f64> = (0..4000)
                .map(|_| {
                    let mut out = cloud.clone();
                    soft_resample(&mut out, lambda, &mut rng).unwrap();
                    out.iter().map(|p| p.weight * f(p.state)).sum::<f64>() / m
                })
                .collect();
            let (mean, se) = mean_and_standard_error(&estimates);
            assert!(
                se > 0.0,
                "lambda = {lambda}: the estimator should be random"
            );
            assert!(
                (mean - truth).abs() <= 3.0 * se,
                "lambda = {lambda}: mean {mean}, truth {truth}, se {se}"
            );
        }
        // lambda = 0: q is uniform, the comb keeps every particle once, w' = M w, and the
        // estimator equals the pre-resampling value in every single draw.
        let mut out = cloud.clone();
        let t = soft_resample(&mut out, 0.0, &mut rng).unwrap();
        let estimate = out.iter().map(|p| p.weight * f(p.state)).sum::<f64>() / m;
        assert!((estimate - truth).abs() < 1e-12);
        assert!((t - 1.0).abs() < 1e-15);
    }

    /// F6 Step 4: the mean transmission of d log w'/d log w is 1 - lambda in expectation,
    /// whatever the weights.
    #[test]
    fn soft_resample_transmits_one_minus_lambda() {
        let cloud = skewed_cloud();
        let mut rng = Rng::seed_from_u64(31);
        for lambda in [0.0, 0.25, 0.5, 0.75, 1.0] {
            let draws: Vec<f64> = (0..4000)
                .map(|_| {
                    let mut out = cloud.clone();
                    soft_resample(&mut out, lambda, &mut rng).unwrap()
                })
                .collect();
            let (mean, se) = mean_and_standard_error(&draws);
            let expected = 1.0 - lambda;
            // At lambda = 0 and 1 the transmission is exactly 1 and 0 in every draw.
            assert!(
                (mean - expected).abs() <= 3.0 * se + 1e-12,
                "lambda = {lambda}: mean transmission {mean}, expected {expected}, se {se}"
            );
        }
    }

    #[test]
    fn bad_inputs_are_errors() {
        let mut rng = Rng::seed_from_u64(1);
        let mut empty: Vec<Particle<f64>> = Vec::new();
        assert_eq!(
            low_variance_resample(&mut empty, &mut rng),
            Err(Error::Empty { what: "particles" })
        );
        let mut cloud = skewed_cloud();
        for lambda in [-0.1, 1.5, f64::NAN] {
            assert!(soft_resample(&mut cloud, lambda, &mut rng).is_err());
        }
        let mut zeros = vec![
            Particle {
                state: 0.0,
                weight: 0.0
            };
            3
        ];
        assert!(soft_resample(&mut zeros, 0.5, &mut rng).is_err());
        let mut negative = vec![
            Particle {
                state: 0.0,
                weight: 1.0,
            },
            Particle {
                state: 1.0,
                weight: -1.0,
            },
        ];
        assert!(low_variance_resample(&mut negative, &mut rng).is_err());
        let mut nan = vec![Particle {
            state: 0.0,
            weight: f64::NAN,
        }];
        assert!(soft_resample(&mut nan, 0.5, &mut rng).is_err());
        // A failed call leaves the set untouched.
        assert_eq!(cloud, skewed_cloud());
        assert_eq!(weighted_mean(&[1.0, 3.0], &[1.0, 3.0]), Ok(2.5));
        assert!(weighted_mean(&[1.0, 3.0], &[1.0]).is_err());
        assert!(weighted_mean(&[1.0], &[0.0]).is_err());
    }
}
