//! Fitting nav2's models in nav2's own terms, by maximum likelihood of the normalized
//! per-beam density on the fit readings, keeping the model type.
//!
//! - **Likelihood field**: `z_hit`, `z_rand` and `sigma_hit` (`laser_likelihood_max_dist`
//!   and the map fix the distances). The normalized density depends on the weights only
//!   through `w = z_rand / (z_hit + z_rand)`, so the fit is a profile likelihood: a
//!   golden-section search on `ln sigma_hit`, and inside it one on `logit w`; the written
//!   weights keep the file's `z_hit + z_rand` (nav2's `1 + Σ pz³` is not scale-free).
//! - **Beam model**: the four weights, `sigma_hit` and `lambda_short`, by cyclic
//!   coordinate golden-section searches on their logarithms (four sweeps), the weights
//!   rescaled to the file's sum after each sweep. A weight the file sets to 0 starts at
//!   1% of the sum instead: a search from 0 in log space cannot move, and a zero weight
//!   is not a trap the user asked for (the chapter's trap stays in the clinic). This is
//!   direct maximization, not EM: nav2's weights are not mixture shares (the hit term's
//!   mass depends on `z*`), so EM's closed-form weight update does not apply.
//! - **Temperature**: `sigma_hit` scaled by `s`, fitted on validation by NLL or by ECE.

use alloc::vec::Vec;

use super::beam::Nav2Beam;
use super::field::Nav2Field;
use super::reading::Nav2Readings;
use super::score::Nav2Model;
use inloop_core::{golden_section_minimize, BeamParams};

/// Mean negative log score of `model` on readings `idx`, summed in order.
pub fn mean_nll(model: &Nav2Model, data: &Nav2Readings, idx: &[usize]) -> f64 {
    let total: f64 = idx
        .iter()
        .map(|&i| model.log_density(data, &data.readings[i]))
        .sum();
    -total / idx.len().max(1) as f64
}

/// The likelihood-field fit (see the module docs).
pub fn fit_field(data: &Nav2Readings, idx: &[usize], start: &Nav2Field) -> Nav2Field {
    let total = match start.z_hit + start.z_rand {
        t if t > 0.0 => t,
        _ => 1.0,
    };
    // Per reading: 1 / R, and the levels' (d, len) slices.
    let inv_r: Vec<f64> = idx
        .iter()
        .map(|&i| 1.0 / data.scan_of(&data.readings[i]).setup.range_max)
        .collect();
    let mut h = Vec::with_capacity(idx.len());
    let mut hh = Vec::with_capacity(idx.len());
    let mut best_w = 0.5;
    let mut profile = |ln_sigma: f64, keep: bool, best_w: &mut f64| -> f64 {
        let f = Nav2Field {
            z_hit: 1.0,
            z_rand: 0.0,
            sigma_hit: libm::exp(ln_sigma),
        };
        h.clear();
        hh.clear();
        for &i in idx {
            let r = &data.readings[i];
            h.push(f.hit(r.occ_dist));
            hh.push(
                data.profile(r)
                    .iter()
                    .map(|&(d, len)| len * f.hit(d))
                    .sum::<f64>(),
            );
        }
        let nll = |t: f64| -> f64 {
            let w = 1.0 / (1.0 + libm::exp(-t));
            let mut s = 0.0;
            for k in 0..h.len() {
                let p = ((1.0 - w) * h[k] + w * inv_r[k]) / ((1.0 - w) * hh[k] + w);
                s += libm::log(p).max(inloop_core::LOG_DENSITY_FLOOR);
            }
            -s
        };
        let g = golden_section_minimize(nll, -14.0, 14.0, 1e-4);
        if keep {
            *best_w = 1.0 / (1.0 + libm::exp(-g.x));
        }
        g.value
    };
    let outer = golden_section_minimize(
        |ls| profile(ls, false, &mut best_w),
        libm::log(1e-3),
        libm::log(20.0),
        1e-4,
    );
    profile(outer.x, true, &mut best_w);
    Nav2Field {
        z_hit: (1.0 - best_w) * total,
        z_rand: best_w * total,
        sigma_hit: libm::exp(outer.x),
    }
}

/// The beam-model fit (see the module docs); also the names of the weights that
/// started at 1% because the file set them to 0.
pub fn fit_beam(
    data: &Nav2Readings,
    idx: &[usize],
    start: &Nav2Beam,
) -> (Nav2Beam, Vec<&'static str>) {
    let total = match start.params.weight_sum() {
        t if t > 0.0 => t,
        _ => 1.0,
    };
    let mut raised = Vec::new();
    let mut th = [
        start.params.z_hit,
        start.params.z_short,
        start.params.z_max,
        start.params.z_rand,
        start.params.sigma_hit,
        start.params.lambda_short,
    ];
    for (k, name) in ["z_hit", "z_short", "z_max", "z_rand"].iter().enumerate() {
        if th[k] <= 0.0 {
            th[k] = 0.01 * total;
            raised.push(*name);
        }
    }
    let mut ln: [f64; 6] = th.map(libm::log);
    let model = |ln: &[f64; 6]| {
        Nav2Model::Beam(Nav2Beam {
            params: BeamParams {
                z_hit: libm::exp(ln[0]),
                z_short: libm::exp(ln[1]),
                z_max: libm::exp(ln[2]),
                z_rand: libm::exp(ln[3]),
                sigma_hit: libm::exp(ln[4]),
                lambda_short: libm::exp(ln[5]),
            },
        })
    };
    for _sweep in 0..4 {
        for k in 0..6 {
            let (lo, hi) = match k {
                4 => (libm::log(1e-3), libm::log(20.0)),
                5 => (libm::log(1e-3), libm::log(100.0)),
                _ => (ln[k] - 9.0, ln[k] + 4.0),
            };
            let g = golden_section_minimize(
                |v| {
                    let mut t = ln;
                    t[k] = v;
                    mean_nll(&model(&t), data, idx)
                },
                lo,
                hi,
                1e-5,
            );
            if g.value <= mean_nll(&model(&ln), data, idx) {
                ln[k] = g.x;
            }
        }
        let sum: f64 = ln[..4].iter().map(|&v| libm::exp(v)).sum();
        let shift = libm::log(total / sum);
        for v in &mut ln[..4] {
            *v += shift;
        }
    }
    match model(&ln) {
        Nav2Model::Beam(b) => (b, raised),
        Nav2Model::Field(_) => (*start, raised),
    }
}
