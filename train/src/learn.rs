//! learn_observation_model(sim, cfg), end to end: data, the lambda_short grid, the
//! descent, the temperature on validation, and the calibration report on test.

use std::time::Instant;

use candle_core::Device;
use inloop_core::{
    calibrate, fit_temperature, BeamNet, CalibrationReport, LearnedBeamModel, Rng, ScaleFamily,
    TemperatureFit, TemperatureObjective,
};

use crate::data::{sample_sensor_splits, DataConfig, SensorChoice, Splits};
use crate::error::{TrainError, TrainResult};
use crate::fit::{train_beam_net, TrainConfig};
use crate::loss::{mean_nll, Batch};

/// Everything that defines one learned model: the data, the descent, the grid of
/// lambda_short candidates and the seeds of the grading steps.
#[derive(Debug, Clone, PartialEq)]
pub struct LearnConfig {
    /// How the data set is drawn and split.
    pub data: DataConfig,
    /// How BeamNet is trained (the same for every lambda_short candidate).
    pub train: TrainConfig,
    /// The candidates for the learned model's fixed lambda_short (1 / m); the one
    /// with the lowest validation NLL is kept.
    pub lambda_grid: Vec<f64>,
    /// Seed of fit_temperature (used only by the ECE objective; recorded anyway).
    pub temperature_seed: u64,
    /// Seed of the randomized-PIT draws of every `calibrate` call on the test split
    /// (common random numbers: every model is graded with the same u's).
    pub pit_seed: u64,
}

impl LearnConfig {
    /// The committed configuration of a baked model. Chosen before any test-split
    /// number was seen: the descent's settings (steps, batch, learning rate) were
    /// compared by validation NLL on a separate clinic-sensor data set, and the
    /// test splits are only ever graded.
    ///
    /// - Data: 1200 / 400 / 400 poses (train / validation / test) in the Apartment,
    ///   16 beams each (19 200 / 6 400 / 6 400 readings), clearance 0.3 m.
    /// - Net: hidden 64; minibatch AdamW, batch 512, 1000 steps, learning rate
    ///   3e-2 decaying linearly to 1.5e-3, no weight decay (it would pull the output
    ///   bias, hence the mixture, toward uniform weights); initialization uniform
    ///   +-1/sqrt(fan-in) from core's Rng.
    /// - lambda_short from {0.25, 0.5, 1, 2, 4} / m by validation NLL.
    pub fn committed(which: SensorChoice) -> LearnConfig {
        let data_seed = match which {
            SensorChoice::Clinic => 2501,
            SensorChoice::RangeDependent => 2502,
        };
        LearnConfig {
            data: DataConfig {
                train_poses: 1200,
                validation_poses: 400,
                test_poses: 400,
                beams_per_pose: 16,
                clearance: 0.3,
                seed: data_seed,
            },
            train: TrainConfig {
                hidden: 64,
                steps: 1000,
                batch_size: 512,
                lr: 3e-2,
                final_lr_fraction: 0.05,
                weight_decay: 0.0,
                seed: 25,
                w2_gain: 1.0,
                output_bias: None,
            },
            lambda_grid: vec![0.25, 0.5, 1.0, 2.0, 4.0],
            temperature_seed: 2503,
            pit_seed: 2504,
        }
    }
}

/// One lambda_short candidate's outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LambdaTrial {
    /// The candidate rate, 1 / m.
    pub lambda_short: f64,
    /// Mean NLL on the training split after training.
    pub train_nll: f64,
    /// Mean NLL on the validation split (core's score): the selection criterion.
    pub validation_nll: f64,
}

/// What learn_observation_model returns (its line 11), plus the bookkeeping.
pub struct Learned {
    /// Which sensor the model was learned from.
    pub which: SensorChoice,
    /// The configuration that produced it.
    pub config: LearnConfig,
    /// The learned model, no temperature (scale 1).
    pub model: LearnedBeamModel,
    /// Its flat parameters (core's layout).
    pub params: Vec<f64>,
    /// Every lambda_short candidate, in grid order.
    pub trials: Vec<LambdaTrial>,
    /// The temperature fitted on validation (held-out NLL).
    pub temperature: TemperatureFit,
    /// calibrate on the test split, before the temperature.
    pub test_before: CalibrationReport,
    /// calibrate on the test split, after the temperature.
    pub test_after: CalibrationReport,
    /// candle's mean NLL of the kept net on the test split (must equal
    /// `test_before.mean_nll`: the parity of the two implementations).
    pub candle_test_nll: f64,
    /// The data set.
    pub splits: Splits,
    /// Wall-clock seconds of the whole run.
    pub seconds: f64,
}

impl Learned {
    /// The learned model with its fitted temperature applied.
    pub fn tempered(&self) -> LearnedBeamModel {
        self.model.scaled(self.temperature.scale)
    }
}

/// core's mean NLL of `model` on `pairs`, summed in order.
pub fn core_mean_nll<M: inloop_core::ObservationModel>(model: &M, pairs: &[(f64, f64)]) -> f64 {
    let total: f64 = pairs
        .iter()
        .map(|&(z_star, z)| model.beam_log_density(z, z_star))
        .sum();
    -total / pairs.len() as f64
}

/// What learn_observation_model's lines 9-11 give for one data set: the kept net, the
/// lambda_short trials, the temperature and the two calibration reports on test.
pub struct Fit {
    /// The learned model, no temperature (scale 1).
    pub model: LearnedBeamModel,
    /// Its flat parameters (core's layout).
    pub params: Vec<f64>,
    /// Every lambda_short candidate, in grid order.
    pub trials: Vec<LambdaTrial>,
    /// The temperature fitted on validation (held-out NLL).
    pub temperature: TemperatureFit,
    /// calibrate on the test split, before the temperature.
    pub test_before: CalibrationReport,
    /// calibrate on the test split, after the temperature.
    pub test_after: CalibrationReport,
    /// candle's mean NLL of the kept net on the test split.
    pub candle_test_nll: f64,
}

impl Fit {
    /// The learned model with its fitted temperature applied.
    pub fn tempered(&self) -> LearnedBeamModel {
        self.model.scaled(self.temperature.scale)
    }
}

/// learn_observation_model, lines 9-11, on splits already drawn (the Apartment's, or a
/// robot's own readings split by scan): BeamNet for every lambda_short of the grid, the
/// one with the lowest validation NLL kept, its temperature, and `calibrate` on test
/// with `config.pit_seed`. Progress on stderr every `report_every` steps, labelled `label`.
pub fn learn_from_splits(
    splits: &Splits,
    max_range: f64,
    config: &LearnConfig,
    label: &str,
    report_every: usize,
) -> TrainResult<Fit> {
    let device = Device::Cpu;
    if config.lambda_grid.is_empty() {
        return Err(TrainError::Usage("the lambda_short grid is empty".into()));
    }
    for (what, split) in [
        ("train", &splits.train),
        ("validation", &splits.validation),
        ("test", &splits.test),
    ] {
        if split.is_empty() {
            return Err(TrainError::Usage(format!(
                "the {what} split has no readings"
            )));
        }
    }
    let mut trials = Vec::with_capacity(config.lambda_grid.len());
    let mut best: Option<(f64, LearnedBeamModel, Vec<f64>, f64)> = None;
    for &lambda_short in &config.lambda_grid {
        let train = Batch::new(&splits.train, lambda_short, max_range, &device)?;
        let label = format!("{label} lambda={lambda_short}");
        let trained = train_beam_net(
            &train,
            max_range,
            &config.train,
            &label,
            report_every,
            &device,
        )?;
        let params = trained.net.to_flat()?;
        let net = BeamNet::from_flat(config.train.hidden, &params, max_range)?;
        let model = LearnedBeamModel::new(net, lambda_short)?;
        let validation_nll = core_mean_nll(&model, &splits.validation);
        trials.push(LambdaTrial {
            lambda_short,
            train_nll: trained.final_train_nll,
            validation_nll,
        });
        // Strictly lower wins, so a tie keeps the earlier (smaller) rate.
        let better = best.as_ref().is_none_or(|b| validation_nll < b.0);
        if better {
            let test = Batch::new(&splits.test, lambda_short, max_range, &device)?;
            let candle_test = mean_nll(&trained.net, &test).and_then(|t| t.to_scalar::<f64>())?;
            best = Some((validation_nll, model, params, candle_test));
        }
    }
    let (_, model, params, candle_test_nll) =
        best.ok_or_else(|| TrainError::Usage("no lambda_short candidate trained".into()))?;
    let temperature = fit_temperature(
        &model,
        &splits.validation,
        TemperatureObjective::HeldOutNll,
        config.temperature_seed,
    )?;
    let grade =
        |m: &LearnedBeamModel| calibrate(m, &splits.test, &mut Rng::seed_from_u64(config.pit_seed));
    let test_before = grade(&model)?;
    let test_after = grade(&model.scaled(temperature.scale))?;
    Ok(Fit {
        model,
        params,
        trials,
        temperature,
        test_before,
        test_after,
        candle_test_nll,
    })
}

/// learn_observation_model for one sensor with `config`; progress on stderr every
/// `report_every` steps (0 = silent).
pub fn learn_observation_model(
    which: SensorChoice,
    config: &LearnConfig,
    report_every: usize,
) -> TrainResult<Learned> {
    let start = Instant::now();
    let splits = sample_sensor_splits(which, &config.data);
    let fit = learn_from_splits(
        &splits,
        which.max_range(),
        config,
        which.name(),
        report_every,
    )?;
    Ok(Learned {
        which,
        config: config.clone(),
        model: fit.model,
        params: fit.params,
        trials: fit.trials,
        temperature: fit.temperature,
        test_before: fit.test_before,
        test_after: fit.test_after,
        candle_test_nll: fit.candle_test_nll,
        splits,
        seconds: start.elapsed().as_secs_f64(),
    })
}
