//! The Differentiable Filter Trainer's state machine (the widget after `train_dkf`).
//!
//! A logged 1-D trajectory is simulated once from the true noises; the filter starts
//! with the classic double mistake (process noise r too large, measurement noise q
//! too small) and gradient descent on the evidence loss (F4, F5) moves θ = (log r,
//! log q) with no look at the truth. The "cheat" switch trains on the state NLL
//! instead, which needs ground truth. Every number comes from `inloop_core`.

use inloop_core::{simulate_traj_1d, DiffKf1d, DkfLoss, FilterStep, Rng, TrajLog1d};
use serde::Serialize;

use crate::error::{check_count, check_seed, in_field, Short, WidgetError, WidgetResult};
use crate::input::{Fields, Value};
use crate::limits::max_epochs_per_call;

/// Most points kept in the loss and parameter history before it is thinned 2:1.
const HISTORY_CAP: usize = 4096;

/// The trainer's preset, as the page's attributes or URL hash give it.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct TrainerConfig {
    /// Seed of the simulated trajectory (a whole number).
    pub seed: f64,
    /// Length T of the logged trajectory; the chapter's trainer uses 1500.
    pub steps: f64,
    /// State transition a of x_t = a x_{t-1} + b u_t + w_t (F5).
    pub a: f64,
    /// Control gain b.
    pub b: f64,
    /// True process-noise variance r (chapter: 0.08).
    pub r_true: f64,
    /// True measurement-noise variance q (chapter: 0.25).
    pub q_true: f64,
    /// Initial r; the chapter starts five times too large (0.4).
    pub r0: f64,
    /// Initial q; the chapter starts about twelve times too small (0.02).
    pub q0: f64,
    /// Learning rate per time step: each epoch moves θ by `lr / T` times the summed gradient.
    pub lr: f64,
    /// The loss descent minimizes: the evidence (F4, no ground truth) or the state NLL
    /// (the widget's "cheat", which needs the truth).
    pub loss: LossKind,
}

/// Which loss the trainer descends, as JavaScript names it (`"evidence"`, `"state_nll"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LossKind {
    /// F4's evidence via innovations: no ground truth.
    Evidence,
    /// The state NLL against the simulated truth.
    StateNll,
}

impl LossKind {
    /// Reads `"evidence"` or `"state_nll"`.
    pub fn parse(name: &str) -> WidgetResult<LossKind> {
        match name {
            "evidence" => Ok(LossKind::Evidence),
            "state_nll" => Ok(LossKind::StateNll),
            other => Err(WidgetError::new(format!(
                "loss = '{}' is not a loss; the trainer knows 'evidence' and 'state_nll'",
                crate::error::clip(other)
            ))),
        }
    }

    /// The name JavaScript uses.
    pub fn name(self) -> &'static str {
        match self {
            LossKind::Evidence => "evidence",
            LossKind::StateNll => "state_nll",
        }
    }

    fn core(self) -> DkfLoss {
        match self {
            LossKind::Evidence => DkfLoss::Evidence,
            LossKind::StateNll => DkfLoss::StateNll,
        }
    }
}

impl Default for TrainerConfig {
    fn default() -> TrainerConfig {
        TrainerConfig {
            seed: 1234.0,
            steps: 1500.0,
            a: 1.0,
            b: 0.05,
            r_true: 0.08,
            q_true: 0.25,
            r0: 0.4,
            q0: 0.02,
            lr: 0.05,
            loss: LossKind::Evidence,
        }
    }
}

/// Bounds on the learning rate slider (log scale on the page).
pub const LR_RANGE: (f64, f64) = (0.001, 0.5);

fn check_variance(what: &str, value: f64) -> WidgetResult<f64> {
    if !value.is_finite() || !(1e-4..=100.0).contains(&value) {
        return Err(WidgetError::new(format!(
            "{what} = {} is out of range; a variance here must lie in [0.0001, 100]",
            Short(value)
        )));
    }
    Ok(value)
}

/// Rejects `value` outside [min, max] (and NaN), naming it `what`.
fn check_in(what: &str, value: f64, min: f64, max: f64) -> WidgetResult<()> {
    if !value.is_finite() || !(min..=max).contains(&value) {
        return Err(WidgetError::new(format!(
            "{what} = {} is out of range; it must lie in [{min}, {max}]",
            Short(value)
        )));
    }
    Ok(())
}

/// Rejects a learning rate outside [`LR_RANGE`].
pub fn check_lr(lr: f64) -> WidgetResult<f64> {
    if !lr.is_finite() || lr < LR_RANGE.0 || lr > LR_RANGE.1 {
        return Err(WidgetError::new(format!(
            "learning rate = {} is out of range; it must lie in [{}, {}]",
            Short(lr),
            LR_RANGE.0,
            LR_RANGE.1
        )));
    }
    Ok(lr)
}

impl TrainerConfig {
    /// The configuration object's fields, as JavaScript spells them.
    pub const FIELDS: [&'static str; 10] = [
        "seed", "steps", "a", "b", "rTrue", "qTrue", "r0", "q0", "lr", "loss",
    ];

    /// A configuration from JavaScript's object (every field optional: the defaults fill
    /// in; unknown fields and wrong types are refused), not yet range-checked.
    pub fn from_value(value: Value) -> WidgetResult<TrainerConfig> {
        let f = Fields::read("trainer config", value, &Self::FIELDS)?;
        let d = TrainerConfig::default();
        Ok(TrainerConfig {
            seed: f.number("seed")?.unwrap_or(d.seed),
            steps: f.number("steps")?.unwrap_or(d.steps),
            a: f.number("a")?.unwrap_or(d.a),
            b: f.number("b")?.unwrap_or(d.b),
            r_true: f.number("rTrue")?.unwrap_or(d.r_true),
            q_true: f.number("qTrue")?.unwrap_or(d.q_true),
            r0: f.number("r0")?.unwrap_or(d.r0),
            q0: f.number("q0")?.unwrap_or(d.q0),
            lr: f.number("lr")?.unwrap_or(d.lr),
            loss: match f.string("loss")? {
                Some(name) => LossKind::parse(&name)?,
                None => d.loss,
            },
        })
    }

    /// Checks every field, naming the first one at fault: the quantity and the field as
    /// JavaScript spells it.
    pub fn validate(&self) -> WidgetResult<()> {
        let field = |name: &str, check: WidgetResult<()>| in_field("trainer config", name, check);
        field("seed", check_seed(self.seed).map(drop))?;
        field(
            "steps",
            check_count("steps", self.steps, 10, 5000).map(drop),
        )?;
        field("a", check_in("a", self.a, -1.2, 1.2))?;
        field("b", check_in("b", self.b, -10.0, 10.0))?;
        field("rTrue", check_variance("r_true", self.r_true).map(drop))?;
        field("qTrue", check_variance("q_true", self.q_true).map(drop))?;
        field("r0", check_variance("r0", self.r0).map(drop))?;
        field("q0", check_variance("q0", self.q0).map(drop))?;
        field("lr", check_lr(self.lr).map(drop))?;
        Ok(())
    }
}

/// One recorded epoch of the history: the loss it started from and θ after it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HistoryPoint {
    /// Epoch count after the step.
    pub epoch: f64,
    /// Mean loss per time step (nats) at the start of the epoch.
    pub loss: f64,
    /// r = exp(log_r) after the step.
    pub r: f64,
    /// q = exp(log_q) after the step.
    pub q: f64,
}

/// The numbers the tiles, the live summary and the aria labels show.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrainerSnapshot {
    /// Epochs run since the last reset.
    pub epoch: f64,
    /// Mean loss per time step of the current θ, under the active loss.
    pub loss: f64,
    /// Which loss trains: "evidence" or "state_nll".
    pub loss_kind: &'static str,
    /// Current process-noise variance r.
    pub r: f64,
    /// Current measurement-noise variance q.
    pub q: f64,
    /// The r the trajectory was simulated with.
    pub r_true: f64,
    /// The q the trajectory was simulated with.
    pub q_true: f64,
    /// Mean NEES of the filtered state against the truth (1 when consistent).
    pub mean_nees: f64,
    /// Fraction of time steps whose truth lies inside the 95% band.
    pub coverage: f64,
    /// Mean half-width of the 95% band.
    pub band_half_width: f64,
    /// The learning rate in use.
    pub lr: f64,
}

/// The trainer widget's state: the log, θ, and the training history.
#[derive(Debug, Clone)]
pub struct TrainerVm {
    config: TrainerConfig,
    log: TrajLog1d,
    kf: DiffKf1d,
    epoch: u64,
    history: Vec<HistoryPoint>,
    /// Keep one history point every `stride` epochs.
    stride: u64,
    filtered: Vec<FilterStep>,
}

impl TrainerVm {
    /// Simulates the log from `config` and sets θ to the deliberately wrong start.
    pub fn new(config: TrainerConfig) -> WidgetResult<TrainerVm> {
        config.validate()?;
        let mut rng = Rng::seed_from_u64(check_seed(config.seed)?);
        let log = simulate_traj_1d(
            config.steps as usize,
            config.a,
            config.b,
            config.r_true,
            config.q_true,
            &mut rng,
        );
        log.validate_for(DkfLoss::StateNll)?;
        let kf = DiffKf1d::from_variances(config.r0, config.q0)?;
        let mut vm = TrainerVm {
            config,
            log,
            kf,
            epoch: 0,
            history: Vec::new(),
            stride: 1,
            filtered: Vec::new(),
        };
        vm.refilter()?;
        Ok(vm)
    }

    fn loss(&self) -> DkfLoss {
        self.config.loss.core()
    }

    fn refilter(&mut self) -> WidgetResult<()> {
        self.filtered = self.kf.filter(&self.log);
        Ok(())
    }

    /// The configuration in use.
    pub fn config(&self) -> &TrainerConfig {
        &self.config
    }

    /// The logged trajectory (truth `x`, measurements `z`).
    pub fn log(&self) -> &TrajLog1d {
        &self.log
    }

    /// The filter's output under the current θ, one entry per time step.
    pub fn filtered(&self) -> &[FilterStep] {
        &self.filtered
    }

    /// The training history (thinned 2:1 whenever it outgrows its cap of 4096 points).
    pub fn history(&self) -> &[HistoryPoint] {
        &self.history
    }

    /// Runs `epochs` epochs of `train_dkf` (gradient steps on the whole log) and
    /// refilters. If a step would make θ or the loss non-finite, θ stays at its last
    /// good value and the reader is told to lower the learning rate.
    pub fn step(&mut self, epochs: f64) -> WidgetResult<()> {
        let epochs = check_count("epochs", epochs, 1, self.max_epochs_per_call())?;
        let t = self.log.z.len() as f64;
        let rate = self.config.lr / t;
        let loss = self.loss();
        for _ in 0..epochs {
            let before = self.kf;
            let total = self.kf.sgd_step_unchecked(&self.log, loss, rate);
            let (log_r, log_q) = (self.kf.log_r(), self.kf.log_q());
            if !(total.is_finite() && log_r.is_finite() && log_q.is_finite())
                || log_r.abs() > 30.0
                || log_q.abs() > 30.0
            {
                self.kf = before;
                self.refilter()?;
                return Err(WidgetError::new(format!(
                    "training diverged at epoch {} with learning rate {}: lower the rate and reset",
                    self.epoch, self.config.lr
                )));
            }
            self.epoch += 1;
            if self.epoch % self.stride == 0 {
                self.history.push(HistoryPoint {
                    epoch: self.epoch as f64,
                    loss: total / t,
                    r: self.kf.r(),
                    q: self.kf.q(),
                });
                if self.history.len() >= HISTORY_CAP {
                    self.stride *= 2;
                    let stride = self.stride;
                    self.history.retain(|p| (p.epoch as u64) % stride == 0);
                }
            }
        }
        self.refilter()
    }

    /// The most epochs one [`TrainerVm::step`] runs on this log (the page slices longer
    /// runs over frames): [`crate::limits::TRAINER_WORK_PER_CALL`] time steps of work.
    pub fn max_epochs_per_call(&self) -> usize {
        max_epochs_per_call(self.log.z.len())
    }

    /// Back to epoch 0 and the initial θ, keeping the log, the rate and the loss.
    pub fn reset(&mut self) -> WidgetResult<()> {
        self.kf = DiffKf1d::from_variances(self.config.r0, self.config.q0)?;
        self.epoch = 0;
        self.history.clear();
        self.stride = 1;
        self.refilter()
    }

    /// Changes the learning rate for the following epochs.
    pub fn set_lr(&mut self, lr: f64) -> WidgetResult<()> {
        self.config.lr = check_lr(lr)?;
        Ok(())
    }

    /// Switches the loss descent minimizes. The run restarts from the initial θ so that
    /// the two losses' curves compare.
    pub fn set_loss(&mut self, loss: LossKind) -> WidgetResult<()> {
        if self.config.loss != loss {
            self.config.loss = loss;
            self.reset()?;
        }
        Ok(())
    }

    /// The numbers of the tiles for the current θ.
    pub fn snapshot(&self) -> WidgetResult<TrainerSnapshot> {
        let (total, _, _) = self.kf.loss_and_grad(&self.log, self.loss())?;
        let n = self.filtered.len().max(1) as f64;
        let mut nees = 0.0;
        let mut inside = 0usize;
        let mut half = 0.0;
        for (step, &x) in self.filtered.iter().zip(self.log.x.iter()) {
            nees += step.nees;
            if step.lo95 <= x && x <= step.hi95 {
                inside += 1;
            }
            half += 0.5 * (step.hi95 - step.lo95);
        }
        Ok(TrainerSnapshot {
            epoch: self.epoch as f64,
            loss: total / self.log.z.len() as f64,
            loss_kind: self.config.loss.name(),
            r: self.kf.r(),
            q: self.kf.q(),
            r_true: self.config.r_true,
            q_true: self.config.q_true,
            mean_nees: nees / n,
            coverage: inside as f64 / n,
            band_half_width: half / n,
            lr: self.config.lr,
        })
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    fn small() -> TrainerConfig {
        TrainerConfig {
            steps: 300.0,
            ..TrainerConfig::default()
        }
    }

    /// Descent on the evidence lowers the loss and moves both variances toward the
    /// truth from the chapter's wrong start (r too large, q too small). Early on r
    /// first grows (the surprised filter widens both), so the check is after 2000.
    #[test]
    fn training_lowers_the_loss_and_moves_r_and_q_toward_truth() {
        let mut vm = TrainerVm::new(small()).unwrap();
        let start = vm.snapshot().unwrap();
        for _ in 0..4 {
            vm.step(500.0).unwrap();
        }
        let end = vm.snapshot().unwrap();
        assert!(end.loss < start.loss, "{} !< {}", end.loss, start.loss);
        let dist = |v: f64, truth: f64| libm::fabs(libm::log(v / truth));
        assert!(
            dist(end.r, 0.08) < dist(start.r, 0.08),
            "r {} -> {}",
            start.r,
            end.r
        );
        assert!(
            dist(end.q, 0.25) < dist(start.q, 0.25),
            "q {} -> {}",
            start.q,
            end.q
        );
        assert_eq!(end.epoch, 2000.0);
        assert_eq!(vm.history().len(), 2000);
    }

    /// The start is overconfident: its 95% band misses the truth far more than 5%
    /// of the time and NEES is well above one; training widens the band.
    #[test]
    fn the_band_breathes_out_as_it_trains() {
        let mut vm = TrainerVm::new(small()).unwrap();
        let start = vm.snapshot().unwrap();
        assert!(start.coverage < 0.9, "start coverage {}", start.coverage);
        assert!(start.mean_nees > 1.5, "start NEES {}", start.mean_nees);
        vm.step(600.0).unwrap();
        let end = vm.snapshot().unwrap();
        assert!(end.band_half_width > start.band_half_width);
        assert!(end.coverage > start.coverage);
    }

    #[test]
    fn reset_returns_to_the_initial_theta_and_cheat_switches_the_loss() {
        let mut vm = TrainerVm::new(small()).unwrap();
        let start = vm.snapshot().unwrap();
        vm.step(20.0).unwrap();
        vm.reset().unwrap();
        assert_eq!(vm.snapshot().unwrap(), start);
        vm.set_loss(LossKind::StateNll).unwrap();
        let cheat = vm.snapshot().unwrap();
        assert_eq!(cheat.loss_kind, "state_nll");
        assert_eq!((cheat.r, cheat.q), (start.r, start.q));
        assert!(cheat.loss != start.loss);
    }

    #[test]
    fn invalid_configs_and_inputs_are_errors_with_a_message() {
        let bad = TrainerConfig { lr: 3.0, ..small() };
        let e = TrainerVm::new(bad).unwrap_err();
        assert!(e.0.contains("learning rate = 3"), "{e}");
        let bad = TrainerConfig {
            q0: -1.0,
            ..small()
        };
        assert!(TrainerVm::new(bad).unwrap_err().0.contains("q0"));
        let bad = TrainerConfig {
            steps: 2.5,
            ..small()
        };
        assert!(TrainerVm::new(bad).unwrap_err().0.contains("steps"));
        let mut vm = TrainerVm::new(small()).unwrap();
        assert!(vm.set_lr(f64::NAN).is_err());
        assert!(vm.step(0.0).is_err());
        assert!(vm.step(-3.0).is_err());
        // More than one call's work is refused before any epoch runs.
        let e = vm.step(1e6).unwrap_err();
        assert!(
            e.0.contains("epochs = 1000000") && e.0.contains("1747"),
            "{e}"
        );
        assert_eq!(vm.snapshot().unwrap().epoch, 0.0);
    }

    /// Configurations from JavaScript: typed, unknown fields refused, defaults filled in.
    #[test]
    fn configs_are_typed_and_closed() {
        let c = TrainerConfig::from_value(Value::Object(vec![
            ("steps".into(), Value::Number(300.0)),
            ("loss".into(), Value::Str("state_nll".into())),
        ]))
        .unwrap();
        assert_eq!((c.steps, c.loss, c.lr), (300.0, LossKind::StateNll, 0.05));
        let e =
            TrainerConfig::from_value(Value::Object(vec![("nSteps".into(), Value::Number(3.0))]))
                .unwrap_err();
        assert!(e.0.contains("unknown field 'nSteps'"), "{e}");
        let e =
            TrainerConfig::from_value(Value::Object(vec![("lr".into(), Value::Str("0.1".into()))]))
                .unwrap_err();
        assert!(e.0.contains("'lr' must be a number (got string)"), "{e}");
        assert!(TrainerConfig::from_value(Value::Other("array")).is_err());
        assert_eq!(
            TrainerConfig::from_value(Value::Undefined).unwrap(),
            TrainerConfig::default()
        );
    }

    /// A refusal names the quantity and the field as JavaScript spells it, and prints the
    /// refused number short.
    #[test]
    fn range_refusals_name_the_field_and_print_short_numbers() {
        let refused = |lr: f64, r_true: f64| {
            TrainerConfig {
                lr,
                r_true,
                ..TrainerConfig::default()
            }
            .validate()
            .unwrap_err()
            .0
        };
        assert_eq!(
            refused(f64::NAN, 0.08),
            "trainer config field 'lr': learning rate = NaN is out of range; it must lie in [0.001, 0.5]"
        );
        assert_eq!(
            refused(0.05, 1e308),
            "trainer config field 'rTrue': r_true = 1e308 is out of range; a variance here must lie in [0.0001, 100]"
        );
    }

    /// A history longer than the cap is thinned, never grown without bound.
    #[test]
    fn history_stays_bounded() {
        let cfg = TrainerConfig {
            steps: 10.0,
            ..TrainerConfig::default()
        };
        let mut vm = TrainerVm::new(cfg).unwrap();
        assert!(
            vm.step(10_000.0).is_ok(),
            "a 10-step log allows 10,000 epochs a call"
        );
        assert!(vm.history().len() < HISTORY_CAP);
        assert!(vm.history().len() > HISTORY_CAP / 4);
        let last = vm.history().last().unwrap();
        assert!(last.epoch <= 10_000.0 && last.epoch > 9_000.0);
    }
}
