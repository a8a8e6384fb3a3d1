//! The training loss: mean mixture NLL of the learned beam model, in candle.
//!
//! learn_observation_model, line 9: theta = argmin of the summed negative log score
//! over D_train (strictly proper, by F1). The mixture is Chapter 10's: log-sum-exp
//! over the four component log densities plus the log-softmax weights.
//!
//! Only the hit Gaussian depends on the network (through sigma_hit); with
//! `lambda_short` a fixed hyperparameter, the short, max and rand log densities
//! are constants of the data, so they are computed once by core's own
//! [`BeamModel`] component functions and handed to candle as tensors. The hit
//! term is rebuilt in candle with the same formula as core's `p_hit`, including
//! its truncation normalizer on [0, max_range]; that is what makes candle's NLL
//! and core's `calibrate(..).mean_nll` the same number (the parity test).

use candle_core::{Device, Result, Tensor};
use inloop_core::{BeamModel, BeamParams};

use crate::net::{column, CandleBeamNet, SIGMA_FLOOR};

/// Stands in for log 0 in a component the reading cannot come from (a short
/// reading beyond z*, a hit at exactly max_range): exp of it is exactly 0.0 in
/// f64, and it is finite, so no gradient ever meets an infinity.
pub const LOG_ZERO: f64 = -1.0e4;

/// One data set in the form the loss consumes: columns of shape (N, 1).
pub struct Batch {
    /// Expected ranges z*, clipped to [0, max_range]: the network's input.
    pub z_star: Tensor,
    /// Core's effective z* (clamped away from 0), where the hit Gaussian is centred.
    pub z_star_eff: Tensor,
    /// Readings z.
    pub z: Tensor,
    /// log p_short(z | z*) for the fixed `lambda_short`, or [`LOG_ZERO`].
    pub log_short: Tensor,
    /// log of the max-range atom's contribution (log 1 at z = max_range), or [`LOG_ZERO`].
    pub log_max: Tensor,
    /// log p_rand(z), or [`LOG_ZERO`].
    pub log_rand: Tensor,
    /// 1 where the hit Gaussian counts (z in [0, max_range)), 0 where core scores it as 0.
    pub hit_support: Tensor,
    /// Number of readings.
    pub len: usize,
}

fn ln_or_zero(density: f64) -> f64 {
    if density > 0.0 {
        density.ln()
    } else {
        LOG_ZERO
    }
}

impl Batch {
    /// Precomputes the constant parts of the mixture for `pairs` = (z*, z) with
    /// core's own component functions and conventions, for the learned model's
    /// `lambda_short`:
    ///
    /// - a reading at or beyond max_range scores only the max atom (log z_max), so
    ///   there every other component is [`LOG_ZERO`] and `log_max` is log 1;
    /// - a reading in [0, max_range) scores z_hit p_hit + z_short p_short +
    ///   z_rand p_rand, with no atom (`log_max` is [`LOG_ZERO`]);
    /// - a negative reading scores only the density floor (every component zero).
    pub fn new(
        pairs: &[(f64, f64)],
        lambda_short: f64,
        max_range: f64,
        device: &Device,
    ) -> Result<Self> {
        let n = pairs.len();
        // Any valid BeamModel serves: short and rand do not depend on the weights or sigma.
        let components = BeamModel::new(
            BeamParams {
                z_hit: 0.25,
                z_short: 0.25,
                z_max: 0.25,
                z_rand: 0.25,
                sigma_hit: 0.1,
                lambda_short,
            },
            max_range,
        )
        .map_err(|e| candle_core::Error::Msg(format!("component model: {e}")))?;
        let mut z_star = Vec::with_capacity(n);
        let mut z_star_eff = Vec::with_capacity(n);
        let mut z = Vec::with_capacity(n);
        let mut log_short = Vec::with_capacity(n);
        let mut log_max = Vec::with_capacity(n);
        let mut log_rand = Vec::with_capacity(n);
        let mut hit = Vec::with_capacity(n);
        for &(zs, zk) in pairs {
            // Features see z* clipped to [0, max_range] (core's BeamNet::features); the
            // hit Gaussian is centred on core's effective z*.
            z_star.push(zs.clamp(0.0, max_range));
            z_star_eff.push(components.effective_z_star(zs));
            z.push(zk);
            let in_range = zk >= 0.0 && zk < max_range;
            let c = components.components(zk, zs);
            log_short.push(ln_or_zero(c.short));
            log_rand.push(ln_or_zero(c.rand));
            log_max.push(if zk >= max_range { 0.0 } else { LOG_ZERO });
            hit.push(if in_range { 1u8 } else { 0u8 });
        }
        Ok(Self {
            z_star: column(&z_star, device)?,
            z_star_eff: column(&z_star_eff, device)?,
            z: column(&z, device)?,
            log_short: column(&log_short, device)?,
            log_max: column(&log_max, device)?,
            log_rand: column(&log_rand, device)?,
            hit_support: Tensor::from_vec(hit, (n, 1), device)?,
            len: n,
        })
    }
}

impl Batch {
    /// The rows `rows` of this batch, in that order (a minibatch).
    pub fn select(&self, rows: &[u32]) -> Result<Self> {
        let idx = Tensor::from_slice(rows, rows.len(), self.z.device())?;
        let pick = |t: &Tensor| t.index_select(&idx, 0);
        Ok(Self {
            z_star: pick(&self.z_star)?,
            z_star_eff: pick(&self.z_star_eff)?,
            z: pick(&self.z)?,
            log_short: pick(&self.log_short)?,
            log_max: pick(&self.log_max)?,
            log_rand: pick(&self.log_rand)?,
            hit_support: pick(&self.hit_support)?,
            len: rows.len(),
        })
    }
}

/// The network's hit width `sigma_hit = exp(out[4]) + 1e-3`, shape (N, 1).
pub fn sigma_hit(out: &Tensor) -> Result<Tensor> {
    out.narrow(1, 4, 1)?.exp()? + SIGMA_FLOOR
}

/// log p_hit(z | z*, sigma) as core's `BeamModel` computes it: the Gaussian
/// truncated to [0, max_range], written with core's normalizer
/// hit_norm2 = erf(z* / (sigma sqrt 2)) + erf((max_range - z*) / (sigma sqrt 2)) = 2 eta,
/// so p_hit = 2 phi((z - z*) / sigma) / (sigma hit_norm2).
pub fn log_hit(batch: &Batch, sigma: &Tensor, max_range: f64) -> Result<Tensor> {
    let x = ((&batch.z - &batch.z_star_eff)? / sigma)?;
    // log(2 / sqrt(2 pi)) - x^2 / 2 - log sigma - log hit_norm2
    let log_two_over_sqrt_2pi = (2.0 / (2.0 * std::f64::consts::PI).sqrt()).ln();
    let inv = (sigma * std::f64::consts::SQRT_2)?.recip()?;
    let erf_below = (&batch.z_star_eff * &inv)?.erf()?;
    let erf_above = (batch.z_star_eff.affine(-1.0, max_range)? * &inv)?.erf()?;
    let hit_norm2 = (erf_below + erf_above)?;
    let log_hit = (((x.sqr()? * -0.5)? + log_two_over_sqrt_2pi)? - sigma.log()?)?;
    let log_hit = (log_hit - hit_norm2.log()?)?;
    let zero = Tensor::full(LOG_ZERO, log_hit.shape(), log_hit.device())?;
    batch.hit_support.where_cond(&log_hit, &zero)
}

/// Per-reading negative log density -log max(p(z | z*), DENSITY_FLOOR), shape (N,).
pub fn nll_per_reading(net: &CandleBeamNet, batch: &Batch) -> Result<Tensor> {
    let out = net.forward(&batch.z_star)?;
    let log_w = candle_nn::ops::log_softmax(&out.narrow(1, 0, 4)?, 1)?;
    let sigma = sigma_hit(&out)?;
    let comps = Tensor::cat(
        &[
            &log_hit(batch, &sigma, net.max_range)?,
            &batch.log_short,
            &batch.log_max,
            &batch.log_rand,
        ],
        1,
    )?;
    let log_mix = (comps + log_w)?.log_sum_exp(1)?;
    log_mix.maximum(inloop_core::DENSITY_FLOOR.ln())?.neg()
}

/// The training loss: the mean of [`nll_per_reading`].
pub fn mean_nll(net: &CandleBeamNet, batch: &Batch) -> Result<Tensor> {
    nll_per_reading(net, batch)?.mean_all()
}
