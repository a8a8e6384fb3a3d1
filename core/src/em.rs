//! `learn_intrinsic_parameters`: expectation-maximization for the beam model's intrinsic
//! parameters (Thrun et al.'s Table 6.2; "Learning, 1999 style").
//!
//! **E-step.** Each reading's responsibilities are proportional to weight times component
//! density. By the beam model's measure convention a max-range reading (`z >= max_range`)
//! belongs to the max atom alone (its "density" is the indicator of the atom) and any other
//! reading to the three continuous components. A component whose weight is exactly zero gets
//! exactly zero responsibility, hence exactly zero weight again: it can never come back (the
//! chapter's zero-weight trap).
//!
//! **M-step.** The weights are the mean responsibilities (exact). Thrun's closed forms for
//! `sigma_hit` and `lambda_short` ignore the truncation normalizers of `p_hit` (on
//! `[0, max_range]`) and `p_short` (on `[0, z_star]`), so alone they could lower the
//! likelihood. Here each is only a starting point: a golden-section search on the log of the
//! parameter maximizes that component's expected complete-data log-likelihood with the
//! normalizers included, and the new value is the best of {previous value, closed form,
//! search result}. Every step therefore does not decrease the expected complete-data
//! log-likelihood — a generalized EM step — and so the log-likelihood never decreases.
//!
//! **Floor.** The reported mean log-likelihood uses the same floored densities as
//! [`ObservationModel::beam_log_density`]; the guarantee above is for the unfloored
//! likelihood, and the two coincide whenever no reading's density falls under
//! `DENSITY_FLOOR` (always true while `z_rand > 0` and, for max readings, `z_max > 0`).
//! A reading every positive-weight component calls impossible carries no responsibility.

use alloc::vec::Vec;

use crate::beam::{
    erf_sat_in_place, BeamModel, BeamParams, BlockValues, BEAM_PARAM_MAX, BEAM_PARAM_MIN, BLOCK,
};
use crate::error::{check_finite, check_range, Error, Result};
use crate::minimize::golden_section_minimize;
#[cfg(doc)]
use crate::model::ObservationModel;
use crate::model::DENSITY_FLOOR;

/// Most EM iterations one call may run.
pub const EM_MAX_ITERATIONS: usize = 100_000;
/// Bracket width, in the log of `sigma_hit` or `lambda_short`, at which the M-step's 1-D
/// search stops (relative precision about 1e-7).
pub const EM_M_STEP_LOG_TOLERANCE: f64 = 1e-7;

/// `crate::vmath::erf(x)` is exactly 1.0 for `x >= 6`, so the normalizer term vanishes exactly there.
const ERF_SATURATES: f64 = 6.0;
/// `1 - e^{-x}` is exactly 1.0 in `f64` for `x >= 40`.
const EXP_SATURATES: f64 = 40.0;

/// EM's output: the fitted model and the mean log-likelihood per beam along the way.
#[derive(Debug, Clone, PartialEq)]
pub struct EmFit {
    /// The beam model after the last iteration.
    pub model: BeamModel,
    /// Mean log-likelihood (nats per beam): `[0]` at the initial model, `[k]` after k
    /// iterations. Never decreasing (see the module docs).
    pub mean_log_likelihood: Vec<f64>,
}

/// One reading's share of the two parameterized components (readings with neither skip).
#[derive(Debug, Clone, Copy)]
struct Share {
    /// The effective (clamped) expected range.
    z_star: f64,
    /// The reading.
    z: f64,
    /// Responsibility of the hit component.
    hit: f64,
    /// Responsibility of the short component.
    short: f64,
}

/// Totals of one E-step.
#[derive(Debug, Clone, Copy, Default)]
struct EStep {
    /// Mean floored log-likelihood of the model the E-step ran on.
    mean_log_likelihood: f64,
    /// Summed responsibilities: hit, short, max, rand.
    totals: [f64; 4],
    /// Readings that carry responsibility (positive density under the model).
    used: usize,
}

/// The E-step over `data`, a block of readings at a time: each block's component
/// densities come from vmath's slice kernels ([`BlockValues`]), and the log of each
/// reading's total from one more; responsibilities, totals and the log-likelihood are
/// then taken reading by reading, in order.
fn e_step(model: &BeamModel, data: &[(f64, f64)], shares: &mut Vec<Share>) -> EStep {
    shares.clear();
    let mut out = EStep::default();
    let mut log_likelihood = 0.0;
    let c = model.constants();
    let log_atom = crate::vmath::log(model.params.z_max.max(DENSITY_FLOOR));
    let mut terms = [(0.0, 0.0, 0.0); BLOCK];
    let mut logs = [0.0; BLOCK];
    let mut values = BlockValues::empty();
    for block in data.chunks(BLOCK) {
        values.fill(model, &c, block, false);
        for (i, &(_, z)) in block.iter().enumerate() {
            let components = values.components(model, &c, i);
            let hit = model.params.z_hit * components.hit;
            let short = model.params.z_short * components.short;
            let rand = model.params.z_rand * components.rand;
            // Same terms in the same order as BeamModel::density, so the same bits.
            let total = hit + short + rand;
            terms[i] = (hit, short, rand);
            logs[i] = if z >= model.max_range {
                1.0
            } else {
                total.max(DENSITY_FLOOR)
            };
        }
        let logs = &mut logs[..block.len()];
        crate::vmath::log_in_place(logs);
        for (i, &(z_star, z)) in block.iter().enumerate() {
            if z >= model.max_range {
                log_likelihood += log_atom;
                if model.params.z_max > 0.0 {
                    out.totals[2] += 1.0;
                    out.used += 1;
                }
                continue;
            }
            log_likelihood += logs[i];
            let (hit, short, rand) = terms[i];
            let total = hit + short + rand;
            if total.is_nan() || total <= 0.0 {
                continue;
            }
            let share = Share {
                z_star: model.effective_z_star(z_star),
                z,
                hit: hit / total,
                short: short / total,
            };
            out.totals[0] += share.hit;
            out.totals[1] += share.short;
            out.totals[3] += rand / total;
            out.used += 1;
            if share.hit > 0.0 || share.short > 0.0 {
                shares.push(share);
            }
        }
    }
    out.mean_log_likelihood = log_likelihood / data.len() as f64;
    out
}

/// `sum_i weight_i log(norm(arg_i))` over the items `(weight, arg)` that `items` yields,
/// in order, a block at a time: `norm` as a slice kernel over the arguments in place,
/// each result floored at `f64::MIN_POSITIVE`, then `log` as another. Items with weight 0
/// contribute nothing and are not computed.
fn weighted_log_sum<I>(items: I, norm: impl Fn(&mut [f64], &mut [f64])) -> f64
where
    I: Iterator<Item = (f64, f64, f64)>,
{
    let mut sum = 0.0;
    let (mut weight, mut first, mut second) = ([0.0; BLOCK], [0.0; BLOCK], [0.0; BLOCK]);
    let mut n = 0;
    let flush = |weight: &[f64], first: &mut [f64], second: &mut [f64], sum: &mut f64| {
        norm(first, second);
        for v in first.iter_mut() {
            *v = v.max(f64::MIN_POSITIVE);
        }
        crate::vmath::log_in_place(first);
        for (&w, &l) in weight.iter().zip(first.iter()) {
            *sum += w * l;
        }
    };
    for (w, a, b) in items {
        weight[n] = w;
        first[n] = a;
        second[n] = b;
        n += 1;
        if n == BLOCK {
            flush(&weight, &mut first, &mut second, &mut sum);
            n = 0;
        }
    }
    flush(&weight[..n], &mut first[..n], &mut second[..n], &mut sum);
    sum
}

/// Picks the best of the previous value, the closed form and a golden-section search over
/// `[min/spread_down, max*spread_up]` (in logs) of the expected complete-data
/// log-likelihood `q`. Moving off `previous` requires a strictly larger `q`.
fn maximize_1d(
    q: impl Fn(f64) -> f64,
    previous: f64,
    closed_form: f64,
    spread_down: f64,
    spread_up: f64,
) -> f64 {
    let (lo, hi) = (
        previous.min(closed_form) / spread_down,
        previous.max(closed_form) * spread_up,
    );
    let lo = crate::vmath::log(lo.clamp(BEAM_PARAM_MIN, BEAM_PARAM_MAX));
    let hi = crate::vmath::log(hi.clamp(BEAM_PARAM_MIN, BEAM_PARAM_MAX));
    let search = golden_section_minimize(
        |t| -q(crate::vmath::exp(t)),
        lo,
        hi,
        EM_M_STEP_LOG_TOLERANCE,
    );
    let mut best = (previous, q(previous));
    for candidate in [closed_form, crate::vmath::exp(search.x)] {
        let value = q(candidate);
        if value > best.1 {
            best = (candidate, value);
        }
    }
    best.0
}

/// New `sigma_hit`: maximizes `sum r_hit log p_hit` with p_hit's truncation to
/// `[0, max_range]`, starting from Thrun's `sqrt(sum r (z - z*)^2 / sum r)`.
fn m_step_sigma(model: &BeamModel, shares: &[Share], r_hit: f64) -> f64 {
    let sum_sq: f64 = shares
        .iter()
        .map(|s| s.hit * (s.z - s.z_star) * (s.z - s.z_star))
        .sum();
    let closed_form = libm::sqrt(sum_sq / r_hit).clamp(BEAM_PARAM_MIN, BEAM_PARAM_MAX);
    let m = model.max_range;
    // Up to constants: -S/(2 sigma^2) - R ln sigma - sum r ln N(sigma), N the Gaussian mass
    // on [0, m]; N = (erf(z*/(sigma sqrt 2)) + erf((m - z*)/(sigma sqrt 2))) / 2.
    let q = |sigma: f64| {
        let inv = core::f64::consts::FRAC_1_SQRT_2 / sigma;
        let unsaturated = shares.iter().filter_map(|s| {
            let (below, above) = (s.z_star * inv, (m - s.z_star) * inv);
            (s.hit > 0.0 && (below < ERF_SATURATES || above < ERF_SATURATES))
                .then_some((s.hit, below, above))
        });
        let log_norm = weighted_log_sum(unsaturated, |below, above| {
            // erf is exactly 1 from 6 on; only the other arguments are computed.
            erf_sat_in_place(below);
            erf_sat_in_place(above);
            for (b, &a) in below.iter_mut().zip(above.iter()) {
                *b = 0.5 * (*b + a);
            }
        });
        -sum_sq / (2.0 * sigma * sigma) - r_hit * crate::vmath::log(sigma) - log_norm
    };
    maximize_1d(q, model.params.sigma_hit, closed_form, 2.0, 2.0)
}

/// New `lambda_short`: maximizes `sum r_short log p_short` with p_short's truncation to
/// `[0, z_star]`, starting from Thrun's `sum r / sum r z`.
fn m_step_lambda(model: &BeamModel, shares: &[Share], r_short: f64) -> f64 {
    let sum_z: f64 = shares.iter().map(|s| s.short * s.z).sum();
    let closed_form = if sum_z > 0.0 {
        r_short / sum_z
    } else {
        BEAM_PARAM_MAX
    };
    let closed_form = closed_form.clamp(BEAM_PARAM_MIN, BEAM_PARAM_MAX);
    // R ln lambda - lambda sum r z - sum r ln(1 - e^{-lambda z*}).
    let q = |lambda: f64| {
        let unsaturated = shares.iter().filter_map(|s| {
            let x = lambda * s.z_star;
            (s.short > 0.0 && x < EXP_SATURATES).then_some((s.short, -x, 0.0))
        });
        let log_norm = weighted_log_sum(unsaturated, |minus_x, _| {
            crate::vmath::expm1_in_place(minus_x);
            for v in minus_x.iter_mut() {
                *v = -*v;
            }
        });
        r_short * crate::vmath::log(lambda) - lambda * sum_z - log_norm
    };
    // The truncation pulls the estimate below the closed form, so the bracket reaches
    // further down than up.
    maximize_1d(q, model.params.lambda_short, closed_form, 4.0, 2.0)
}

/// Fits the beam model's four weights, `sigma_hit` and `lambda_short` to `(z_star, z)` pairs
/// by `iterations` EM steps from `init` (Table 6.2; "Learning, 1999 style"). `max_range` is
/// fixed. Errors on empty data, non-finite or negative ranges, an invalid `init`, more than
/// `EM_MAX_ITERATIONS` iterations, or data `init` calls impossible in every reading.
///
/// ```
/// use inloop_core::{learn_intrinsic_parameters, BeamModel, BeamParams};
///
/// // 5 dropouts among 100 readings. Under the measure convention a max-range reading
/// // belongs to the max atom alone, so one M-step sets z_max to their share, 5/100; and a
/// // component that starts at weight 0 (z_short) stays at exactly 0.
/// let mut data: Vec<(f64, f64)> = (0..95)
///     .map(|i| (4.0, 4.0 + 0.01 * (i as f64 - 47.0)))
///     .collect();
/// data.extend([(4.0, 8.0); 5]);
/// let params = BeamParams {
///     z_hit: 0.9,
///     z_short: 0.0,
///     z_max: 0.05,
///     z_rand: 0.05,
///     sigma_hit: 0.2,
///     lambda_short: 1.0,
/// };
/// let init = BeamModel::new(params, 8.0).unwrap();
/// let fit = learn_intrinsic_parameters(&data, &init, 1).unwrap();
/// assert!((fit.model.z_max() - 0.05).abs() < 1e-12);
/// assert_eq!(fit.model.z_short(), 0.0);
/// ```
pub fn learn_intrinsic_parameters(
    data: &[(f64, f64)],
    init: &BeamModel,
    iterations: usize,
) -> Result<EmFit> {
    if data.is_empty() {
        return Err(Error::Empty { what: "EM data" });
    }
    if iterations > EM_MAX_ITERATIONS {
        return Err(Error::OutOfRange {
            what: "EM iterations",
            value: iterations as f64,
            min: 0.0,
            max: EM_MAX_ITERATIONS as f64,
        });
    }
    for &(z_star, z) in data {
        check_finite("z_star", z_star)?;
        check_finite("z", z)?;
        check_range("z", z, 0.0, f64::MAX)?;
        check_range("z_star", z_star, 0.0, f64::MAX)?;
    }
    let mut model = BeamModel::new(init.params(), init.max_range)?;
    let mut shares = Vec::with_capacity(data.len());
    let mut trajectory = Vec::with_capacity(iterations + 1);
    for k in 0..=iterations {
        let e = e_step(&model, data, &mut shares);
        if e.used == 0 {
            return Err(Error::Invalid {
                what: "EM data",
                why: "the initial model gives every reading zero probability".into(),
            });
        }
        trajectory.push(e.mean_log_likelihood);
        if k == iterations {
            break;
        }
        let [r_hit, r_short, r_max, r_rand] = e.totals;
        let sigma_hit = if r_hit > 0.0 {
            m_step_sigma(&model, &shares, r_hit)
        } else {
            model.params.sigma_hit
        };
        let lambda_short = if r_short > 0.0 {
            m_step_lambda(&model, &shares, r_short)
        } else {
            model.params.lambda_short
        };
        let used = e.used as f64;
        model = BeamModel::new(
            BeamParams {
                z_hit: r_hit / used,
                z_short: r_short / used,
                z_max: r_max / used,
                z_rand: r_rand / used,
                sigma_hit,
                lambda_short,
            },
            model.max_range,
        )?;
    }
    Ok(EmFit {
        model,
        mean_log_likelihood: trajectory,
    })
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::model::ObservationModel;
    use crate::rng::Rng;

    /// 4000 readings from a true sensor like the chapter's (sigma_hit 0.11, z_short 0.08),
    /// expected ranges spread over [0.3, 8) with one in twenty a ray that hits nothing.
    fn true_data(truth: &BeamModel, seed: u64) -> Vec<(f64, f64)> {
        let mut rng = Rng::seed_from_u64(seed);
        (0..4000)
            .map(|k| {
                let z_star = if k % 20 == 0 {
                    8.0
                } else {
                    rng.uniform(0.3, 8.0)
                };
                (z_star, truth.sample(z_star, &mut rng))
            })
            .collect()
    }

    fn truth() -> BeamModel {
        BeamModel::new(
            BeamParams {
                z_hit: 0.82,
                z_short: 0.08,
                z_max: 0.04,
                z_rand: 0.06,
                sigma_hit: 0.11,
                lambda_short: 1.0,
            },
            8.0,
        )
        .unwrap()
    }

    /// The engineer's Tuesday-afternoon guess: sigma_hit 0.05, no short component.
    fn engineer() -> BeamModel {
        BeamModel::new(
            BeamParams {
                z_hit: 0.92,
                z_short: 0.0,
                z_max: 0.03,
                z_rand: 0.05,
                sigma_hit: 0.05,
                lambda_short: 1.0,
            },
            8.0,
        )
        .unwrap()
    }

    fn mean_ll(model: &BeamModel, data: &[(f64, f64)]) -> f64 {
        data.iter()
            .map(|&(zs, z)| model.beam_log_density(z, zs))
            .sum::<f64>()
            / data.len() as f64
    }

    #[test]
    fn em_from_the_engineers_guess() {
        let data = true_data(&truth(), 2601);
        let fit = learn_intrinsic_parameters(&data, &engineer(), 40).unwrap();
        let ll = &fit.mean_log_likelihood;
        assert_eq!(ll.len(), 41);
        for k in 1..ll.len() {
            assert!(
                ll[k] >= ll[k - 1] - 1e-12,
                "decrease at {k}: {} -> {}",
                ll[k - 1],
                ll[k]
            );
        }
        // The trajectory is the model's own likelihood, start and end.
        assert!((ll[0] - mean_ll(&engineer(), &data)).abs() < 1e-12);
        assert!((ll[40] - mean_ll(&fit.model, &data)).abs() < 1e-12);
        let m = fit.model;
        assert_eq!(m.z_short(), 0.0, "the zero-weight trap must hold exactly");
        assert!(
            (m.sigma_hit() / 0.11 - 1.0).abs() < 0.15,
            "sigma_hit {}",
            m.sigma_hit()
        );
        assert!(m.z_rand() > 0.05, "z_rand {}", m.z_rand());
        assert_eq!(
            m.lambda_short(),
            1.0,
            "no short responsibility: lambda unchanged"
        );
        assert!(ll[40] > ll[0] + 0.3);
        std::println!(
            "EM engineer->: ll {:.4} -> {:.4}; z_hit {:.4} z_max {:.4} z_rand {:.4} sigma {:.4}; truth ll {:.4}",
            ll[0], ll[40], m.z_hit(), m.z_max(), m.z_rand(), m.sigma_hit(), mean_ll(&truth(), &data)
        );
    }

    #[test]
    fn em_in_the_right_family_recovers_the_sensor() {
        // Started with a short component (wrong weights, widths and rate), EM has the
        // structure it needs; 4000 readings pin the weights to a few hundredths.
        let data = true_data(&truth(), 2602);
        let init = BeamModel::new(
            BeamParams {
                z_hit: 0.7,
                z_short: 0.1,
                z_max: 0.1,
                z_rand: 0.1,
                sigma_hit: 0.05,
                lambda_short: 3.0,
            },
            8.0,
        )
        .unwrap();
        let fit = learn_intrinsic_parameters(&data, &init, 60).unwrap();
        let ll = &fit.mean_log_likelihood;
        for k in 1..ll.len() {
            assert!(ll[k] >= ll[k - 1] - 1e-12, "decrease at {k}");
        }
        let m = fit.model;
        assert!(
            (m.sigma_hit() / 0.11 - 1.0).abs() < 0.1,
            "sigma {}",
            m.sigma_hit()
        );
        assert!((m.z_hit() - 0.82).abs() < 0.03, "z_hit {}", m.z_hit());
        assert!((m.z_short() - 0.08).abs() < 0.03, "z_short {}", m.z_short());
        assert!((m.z_max() - 0.04).abs() < 0.01, "z_max {}", m.z_max());
        assert!(
            (m.lambda_short() - 1.0).abs() < 0.5,
            "lambda {}",
            m.lambda_short()
        );
        // Maximum likelihood beats the truth on its own training data (or ties).
        assert!(ll[ll.len() - 1] >= mean_ll(&truth(), &data) - 1e-3);
    }

    /// Brute-force maximum-likelihood estimate: the best of a 200-point grid on [lo, hi],
    /// then of a 200-point grid over the two coarse cells either side of it (resolution
    /// (hi - lo) / 10^4). Assumes a unimodal likelihood, which both cases below have.
    fn grid_argmax(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
        let best_of = |lo: f64, hi: f64| {
            let mut best = (lo, f64::NEG_INFINITY);
            for k in 0..=200 {
                let x = lo + (hi - lo) * k as f64 / 200.0;
                let v = f(x);
                if v > best.1 {
                    best = (x, v);
                }
            }
            best.0
        };
        let cell = (hi - lo) / 200.0;
        let coarse = best_of(lo, hi);
        best_of(coarse - 2.0 * cell, coarse + 2.0 * cell)
    }

    #[test]
    fn m_step_sigma_accounts_for_truncation() {
        // Pure hit readings with z* = sigma = 0.2: a third of the Gaussian lies below zero and
        // is cut. Thrun's closed form estimates the second moment of the truncated law,
        // sigma^2 (1 - a phi(a) / Phi(a)) at a = 1, i.e. sigma * 0.844 = 0.169; the MLE is 0.2.
        let truth = BeamModel::new(
            BeamParams {
                z_hit: 1.0,
                z_short: 0.0,
                z_max: 0.0,
                z_rand: 0.0,
                sigma_hit: 0.2,
                lambda_short: 1.0,
            },
            8.0,
        )
        .unwrap();
        let mut rng = Rng::seed_from_u64(2603);
        let data: Vec<(f64, f64)> = (0..4000)
            .map(|_| (0.2, truth.sample(0.2, &mut rng)))
            .collect();
        let init = truth.with_sigma_scale(0.5);
        let fit = learn_intrinsic_parameters(&data, &init, 1).unwrap();
        let sigma = fit.model.sigma_hit();
        let mle = grid_argmax(
            |s| mean_ll(&truth.with_sigma_scale(s / 0.2), &data),
            0.1,
            0.3,
        );
        assert!((sigma - mle).abs() < 2e-5, "EM {sigma} vs grid MLE {mle}");
        assert!((sigma - 0.2).abs() < 0.01, "{sigma}");
    }

    #[test]
    fn m_step_lambda_accounts_for_truncation() {
        // Pure short readings, lambda = 1 truncated to [0, 2]: the mean is
        // 1 - 2 / (e^2 - 1) = 0.687, so Thrun's 1 / mean(z) says 1.46; the MLE is near 1.
        let truth = BeamModel::new(
            BeamParams {
                z_hit: 0.0,
                z_short: 1.0,
                z_max: 0.0,
                z_rand: 0.0,
                sigma_hit: 0.1,
                lambda_short: 1.0,
            },
            8.0,
        )
        .unwrap();
        let mut rng = Rng::seed_from_u64(2604);
        let data: Vec<(f64, f64)> = (0..4000)
            .map(|_| (2.0, truth.sample(2.0, &mut rng)))
            .collect();
        let mean = data.iter().map(|p| p.1).sum::<f64>() / 4000.0;
        assert!((mean - (1.0 - 2.0 / (crate::vmath::exp(2.0) - 1.0))).abs() < 0.02);
        let init = BeamModel {
            params: BeamParams {
                lambda_short: 2.0,
                ..truth.params
            },
            ..truth
        };
        let fit = learn_intrinsic_parameters(&data, &init, 1).unwrap();
        let lambda = fit.model.lambda_short();
        let with = |l: f64| BeamModel {
            params: BeamParams {
                lambda_short: l,
                ..truth.params
            },
            ..truth
        };
        let mle = grid_argmax(|l| mean_ll(&with(l), &data), 0.5, 1.5);
        assert!((lambda - mle).abs() < 1e-4, "EM {lambda} vs grid MLE {mle}");
        assert!((lambda - 1.0).abs() < 0.1, "{lambda}");
        // Zero hit weight: sigma_hit unchanged.
        assert_eq!(fit.model.sigma_hit(), 0.1);
    }

    #[test]
    fn em_rejects_bad_input() {
        let init = engineer();
        assert_eq!(
            learn_intrinsic_parameters(&[], &init, 5),
            Err(Error::Empty { what: "EM data" })
        );
        assert!(matches!(
            learn_intrinsic_parameters(&[(1.0, f64::NAN)], &init, 5),
            Err(Error::NonFinite { what: "z" })
        ));
        assert!(matches!(
            learn_intrinsic_parameters(&[(1.0, -0.5)], &init, 5),
            Err(Error::OutOfRange { what: "z", .. })
        ));
        let bad = BeamModel {
            params: BeamParams {
                sigma_hit: 0.0,
                ..init.params
            },
            ..init
        };
        assert!(learn_intrinsic_parameters(&[(1.0, 1.0)], &bad, 5).is_err());
        // No atom and only max readings: nothing to learn from.
        let no_atom = BeamModel::new(
            BeamParams {
                z_hit: 0.9,
                z_short: 0.0,
                z_max: 0.0,
                z_rand: 0.1,
                sigma_hit: 0.1,
                lambda_short: 1.0,
            },
            8.0,
        )
        .unwrap();
        assert!(matches!(
            learn_intrinsic_parameters(&[(3.0, 8.0)], &no_atom, 5),
            Err(Error::Invalid { .. })
        ));
        assert!(learn_intrinsic_parameters(&[(3.0, 3.0)], &init, EM_MAX_ITERATIONS + 1).is_err());
        let zero = learn_intrinsic_parameters(&[(3.0, 3.0)], &init, 0).unwrap();
        assert!((zero.model.z_hit() - init.z_hit()).abs() < 1e-15);
        assert_eq!(zero.model.sigma_hit(), init.sigma_hit());
        assert_eq!(zero.mean_log_likelihood.len(), 1);
    }
}
