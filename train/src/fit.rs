//! The descent itself: learn_observation_model, line 9, with AdamW in candle.
//!
//! Minibatch AdamW on the mean mixture NLL of the training split, in f64 on the CPU,
//! from an initialization drawn and minibatches shuffled through rand's API on core's
//! `Rng`: every step is a fixed sequence of floating-point operations, so the same
//! configuration gives the same weights on every run on the same machine.

use std::io::Write;

use candle_core::{Device, Result};
use candle_nn::{AdamW, Optimizer, ParamsAdamW};
use inloop_core::Rng;
use rand::seq::SliceRandom;

use crate::loss::{mean_nll, Batch};
use crate::net::{CandleBeamNet, N_OUT};

/// Everything that defines one training run of BeamNet (besides the data).
#[derive(Debug, Clone, PartialEq)]
pub struct TrainConfig {
    /// Hidden width H of the network (the listing's 64).
    pub hidden: usize,
    /// AdamW steps.
    pub steps: usize,
    /// Readings per minibatch (the whole training set if it has fewer).
    pub batch_size: usize,
    /// Peak learning rate; it decays linearly to `final_lr_fraction` of itself.
    pub lr: f64,
    /// Learning rate at the last step, as a fraction of `lr`.
    pub final_lr_fraction: f64,
    /// AdamW's decoupled weight decay.
    pub weight_decay: f64,
    /// Seed of the weight initialization and of the minibatch shuffles (core's `Rng`).
    pub seed: u64,
    /// Gain on the second layer's initial weights.
    pub w2_gain: f64,
    /// Initial output bias (mixture logits, log sigma_hit); `None` draws it at random.
    pub output_bias: Option<[f64; N_OUT]>,
}

/// A trained network and the training loss of the weights it holds.
pub struct Trained {
    /// The trained network.
    pub net: CandleBeamNet,
    /// Mean NLL over the whole training split after the last step.
    pub final_train_nll: f64,
}

/// Trains a fresh BeamNet on `train` (learn_observation_model, line 9). Prints a
/// one-line progress bar (step, minibatch loss) to stderr every `report_every`
/// steps (0 = silent), labelled with `label`.
pub fn train_beam_net(
    train: &Batch,
    max_range: f64,
    config: &TrainConfig,
    label: &str,
    report_every: usize,
    device: &Device,
) -> Result<Trained> {
    if train.len == 0 || config.steps == 0 || config.batch_size == 0 {
        candle_core::bail!("{label}: nothing to train (empty data, zero steps or zero batch size)");
    }
    let mut rng = Rng::seed_from_u64(config.seed);
    let mut init_rng = rng.fork();
    let net = CandleBeamNet::init_at(
        config.hidden,
        max_range,
        init_rng.next_u64(),
        config.w2_gain,
        config.output_bias,
        device,
    )?;
    let params = ParamsAdamW {
        lr: config.lr,
        weight_decay: config.weight_decay,
        ..Default::default()
    };
    let mut opt = AdamW::new(net.vars(), params)?;
    let batch_size = config.batch_size.min(train.len);
    let mut order: Vec<u32> = (0..train.len as u32).collect();
    let mut cursor = order.len();
    for step in 0..config.steps {
        if cursor + batch_size > order.len() {
            shuffle(&mut order, &mut rng);
            cursor = 0;
        }
        let batch = if batch_size == train.len {
            None
        } else {
            Some(train.select(&order[cursor..cursor + batch_size])?)
        };
        cursor += batch_size;
        let progress = step as f64 / (config.steps.max(2) - 1) as f64;
        opt.set_learning_rate(config.lr * (1.0 - (1.0 - config.final_lr_fraction) * progress));
        let loss = mean_nll(&net, batch.as_ref().unwrap_or(train))?;
        if report_every > 0 && (step % report_every == 0 || step + 1 == config.steps) {
            let value = loss.to_scalar::<f64>()?;
            if !value.is_finite() {
                candle_core::bail!("{label}: training loss became {value} at step {step}");
            }
            progress_bar(label, step + 1, config.steps, value);
        }
        opt.backward_step(&loss)?;
    }
    if report_every > 0 {
        eprintln!();
    }
    let final_train_nll = mean_nll(&net, train)?.to_scalar::<f64>()?;
    if !final_train_nll.is_finite() {
        candle_core::bail!("{label}: training ended with a non-finite loss");
    }
    Ok(Trained {
        net,
        final_train_nll,
    })
}

/// rand's shuffle on core's `Rng`: the same permutation on every platform.
fn shuffle(order: &mut [u32], rng: &mut Rng) {
    order.shuffle(rng);
}

/// `label [#####.....] step/steps  loss` on one stderr line, redrawn in place.
fn progress_bar(label: &str, step: usize, steps: usize, loss: f64) {
    const WIDTH: usize = 30;
    let filled = WIDTH * step / steps.max(1);
    let bar: String = (0..WIDTH)
        .map(|i| if i < filled { '#' } else { '.' })
        .collect();
    let mut err = std::io::stderr().lock();
    let _ = write!(
        err,
        "\r{label:<22} [{bar}] step {step:>5}/{steps}  minibatch NLL {loss:>9.5}"
    );
    let _ = err.flush();
}
