//! The Tempering Lab's state machine (F3, Exercises 3-4).
//!
//! A running MCL in the Apartment whose likelihood is raised to the power kappa; the
//! robot drives the patrol loop and is kidnapped at intervals. This module keeps the
//! lab, the recent history for the ESS plot, and the numbers of the tiles; every one
//! of them comes from `inloop_lab::TemperingLab`.

use std::collections::VecDeque;

use inloop_lab::{LabPhase, StepReport, TemperingLab, TemperingLabConfig};
use serde::Serialize;

use crate::error::{check_count, check_seed, in_field, Short, WidgetError, WidgetResult};
use crate::input::{Fields, Value};
use crate::limits::max_tempering_steps_per_call;
use crate::map::MapRects;

/// Range of the kappa slider (log scale on the page).
pub const KAPPA_RANGE: (f64, f64) = (0.1, 5.0);

/// The particle counts the lab accepts.
pub const PARTICLES_RANGE: (usize, usize) = (10, 20_000);

/// Steps of history the ESS plot shows.
pub const HISTORY_STEPS: usize = 300;

/// Rejects a kappa outside [`KAPPA_RANGE`].
pub fn check_kappa(kappa: f64) -> WidgetResult<f64> {
    if !kappa.is_finite() || kappa < KAPPA_RANGE.0 || kappa > KAPPA_RANGE.1 {
        return Err(WidgetError::new(format!(
            "kappa = {} is out of range; the slider spans [{}, {}]",
            Short(kappa),
            KAPPA_RANGE.0,
            KAPPA_RANGE.1
        )));
    }
    Ok(kappa)
}

/// The lab's preset, as the page's attributes or URL hash give it.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct TemperingPreset {
    /// Seed of the run (robot, scans, kidnaps and the filter's draws).
    pub seed: f64,
    /// Particles M.
    pub n_particles: f64,
    /// Tempering exponent kappa.
    pub kappa: f64,
}

impl Default for TemperingPreset {
    fn default() -> TemperingPreset {
        TemperingPreset {
            seed: 25.0,
            n_particles: 1000.0,
            kappa: 1.0,
        }
    }
}

impl TemperingPreset {
    /// The preset object's fields, as JavaScript spells them.
    pub const FIELDS: [&'static str; 3] = ["seed", "nParticles", "kappa"];

    /// A preset from JavaScript's object (every field optional: the defaults fill in;
    /// unknown fields and wrong types are refused), not yet range-checked.
    pub fn from_value(value: Value) -> WidgetResult<TemperingPreset> {
        let f = Fields::read("tempering config", value, &Self::FIELDS)?;
        let d = TemperingPreset::default();
        Ok(TemperingPreset {
            seed: f.number("seed")?.unwrap_or(d.seed),
            n_particles: f.number("nParticles")?.unwrap_or(d.n_particles),
            kappa: f.number("kappa")?.unwrap_or(d.kappa),
        })
    }
}

/// One step of the ESS plot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EssPoint {
    /// Step number.
    pub step: f64,
    /// Observed ESS / M.
    pub observed: f64,
    /// F3's exp(-kappa^2 s^2).
    pub predicted: f64,
    /// Whether the robot was kidnapped at this step.
    pub kidnapped: bool,
}

/// The numbers of the tiles, the live summary and the aria labels.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TemperingLabSnapshot {
    /// Steps run since the last reset.
    pub step: f64,
    /// The exponent in force.
    pub kappa: f64,
    /// Particles M.
    pub n_particles: f64,
    /// Kidnaps so far.
    pub kidnaps: f64,
    /// Kidnap cycles whose outcome is known.
    pub cycles_decided: f64,
    /// Cycles recovered within the window.
    pub recoveries: f64,
    /// recoveries / cycles_decided (NaN before any cycle is decided).
    pub recovery_fraction: f64,
    /// Mean estimate error between kidnaps (m; NaN before any tracking step).
    pub tracking_error: f64,
    /// Last step's observed ESS / M (NaN before the first step).
    pub ess_fraction: f64,
    /// Last step's predicted exp(-kappa^2 s^2).
    pub predicted_ess_fraction: f64,
    /// Last step's spread s of the per-particle log-likelihoods (nats).
    pub spread: f64,
    /// Last step's estimate error (m).
    pub estimate_error: f64,
    /// Mean observed ESS / M over all steps.
    pub mean_ess_fraction: f64,
    /// Mean predicted ESS / M over all steps.
    pub mean_predicted_ess_fraction: f64,
    /// "tracking", "recovering" or "lost".
    pub phase: &'static str,
}

/// The lab widget's state.
#[derive(Debug, Clone)]
pub struct TemperingVm {
    lab: TemperingLab,
    last: Option<StepReport>,
    history: VecDeque<EssPoint>,
    map: MapRects,
}

impl TemperingVm {
    /// Builds the lab for `config` (map, likelihood table, free space, first cloud).
    pub fn new(config: TemperingPreset) -> WidgetResult<TemperingVm> {
        let seed = in_field("tempering config", "seed", check_seed(config.seed))?;
        let n_particles = in_field(
            "tempering config",
            "nParticles",
            check_count(
                "particles",
                config.n_particles,
                PARTICLES_RANGE.0,
                PARTICLES_RANGE.1,
            ),
        )?;
        let kappa = in_field("tempering config", "kappa", check_kappa(config.kappa))?;
        let lab_config = TemperingLabConfig {
            n_particles,
            kappa,
            ..TemperingLabConfig::default()
        };
        let lab = TemperingLab::new(lab_config, seed)?;
        let map = MapRects::from_grid(lab.grid());
        Ok(TemperingVm {
            lab,
            last: None,
            history: VecDeque::with_capacity(HISTORY_STEPS + 1),
            map,
        })
    }

    /// The most steps one [`TemperingVm::step`] runs with this lab's particles (the
    /// page slices longer runs over frames): [`crate::limits::TEMPERING_WORK_PER_CALL`]
    /// particle-steps of work.
    pub fn max_steps_per_call(&self) -> usize {
        max_tempering_steps_per_call(self.lab.config().n_particles)
    }

    /// Runs `steps` steps of the lab, at most [`TemperingVm::max_steps_per_call`]
    /// (more is refused before any step runs).
    pub fn step(&mut self, steps: f64) -> WidgetResult<()> {
        let steps = check_count("steps", steps, 1, self.max_steps_per_call())?;
        for _ in 0..steps {
            let report = self.lab.step();
            self.history.push_back(EssPoint {
                step: report.step as f64,
                observed: report.ess_fraction,
                predicted: report.predicted_ess_fraction,
                kidnapped: report.kidnapped,
            });
            if self.history.len() > HISTORY_STEPS {
                self.history.pop_front();
            }
            self.last = Some(report);
        }
        Ok(())
    }

    /// Back to step 0 (same seed, same robot and kidnaps), keeping kappa.
    pub fn reset(&mut self) {
        self.lab.reset();
        self.last = None;
        self.history.clear();
    }

    /// A slider move: the new kappa applies from the next step.
    pub fn set_kappa(&mut self, kappa: f64) -> WidgetResult<()> {
        let kappa = check_kappa(kappa)?;
        self.lab.set_kappa(kappa)?;
        Ok(())
    }

    /// The lab (particles, truth, grid).
    pub fn lab(&self) -> &TemperingLab {
        &self.lab
    }

    /// The last step's report, if any step has run.
    pub fn last(&self) -> Option<&StepReport> {
        self.last.as_ref()
    }

    /// The ESS history (at most [`HISTORY_STEPS`] steps).
    pub fn history(&self) -> &VecDeque<EssPoint> {
        &self.history
    }

    /// The Apartment's walls as rectangles.
    pub fn map(&self) -> &MapRects {
        &self.map
    }

    /// The tiles' numbers.
    pub fn snapshot(&self) -> TemperingLabSnapshot {
        let s = self.lab.summary();
        let (ess, predicted, spread, error) = self
            .last
            .map_or((f64::NAN, f64::NAN, f64::NAN, f64::NAN), |r| {
                (r.ess_fraction, r.predicted_ess_fraction, r.spread, r.error)
            });
        let phase = match self.last.map(|r| r.phase) {
            None | Some(LabPhase::Tracking) => "tracking",
            Some(LabPhase::Recovering { .. }) => "recovering",
            Some(LabPhase::Lost { .. }) => "lost",
        };
        TemperingLabSnapshot {
            step: s.steps as f64,
            kappa: self.lab.config().kappa,
            n_particles: self.lab.config().n_particles as f64,
            kidnaps: s.kidnaps as f64,
            cycles_decided: s.cycles_decided as f64,
            recoveries: s.recoveries as f64,
            recovery_fraction: if s.cycles_decided > 0 {
                s.recovery_percent / 100.0
            } else {
                f64::NAN
            },
            tracking_error: if s.tracking_steps > 0 {
                s.tracking_error
            } else {
                f64::NAN
            },
            ess_fraction: ess,
            predicted_ess_fraction: predicted,
            spread,
            estimate_error: error,
            mean_ess_fraction: s.mean_ess_fraction,
            mean_predicted_ess_fraction: s.mean_predicted_ess_fraction,
            phase,
        }
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    fn small(kappa: f64) -> TemperingPreset {
        TemperingPreset {
            n_particles: 200.0,
            kappa,
            ..TemperingPreset::default()
        }
    }

    #[test]
    fn kappa_outside_the_slider_range_is_an_error_with_a_message() {
        for bad in [0.05, 5.5, f64::NAN, f64::INFINITY, -1.0] {
            let e = TemperingVm::new(small(bad)).unwrap_err();
            assert!(e.0.contains("kappa"), "{e}");
        }
        let mut vm = TemperingVm::new(small(1.0)).unwrap();
        assert!(vm.set_kappa(0.09).is_err());
        assert_eq!(vm.snapshot().kappa, 1.0);
        vm.set_kappa(2.5).unwrap();
        assert_eq!(vm.snapshot().kappa, 2.5);
        assert!(vm.step(0.0).is_err());
        let bad = TemperingPreset {
            n_particles: 1.5,
            ..small(1.0)
        };
        assert!(TemperingVm::new(bad).unwrap_err().0.contains("particles"));
    }

    /// Stepping advances the count and fills the ESS history with fractions in
    /// (0, 1]; the predicted tile is F3's exp(-kappa^2 s^2) of the reported spread.
    #[test]
    fn steps_fill_the_history_and_the_tiles() {
        let mut vm = TemperingVm::new(small(1.0)).unwrap();
        assert!(vm.snapshot().ess_fraction.is_nan());
        vm.step(20.0).unwrap();
        let s = vm.snapshot();
        assert_eq!(s.step, 20.0);
        assert_eq!(vm.history().len(), 20);
        assert!(s.ess_fraction > 0.0 && s.ess_fraction <= 1.0);
        let kappa_s = s.kappa * s.spread;
        let f3 = libm::exp(-kappa_s * kappa_s);
        assert!((s.predicted_ess_fraction - f3).abs() <= 1e-12 * f3.max(1e-300));
        assert_eq!(s.kidnaps, 0.0);
        assert!(s.recovery_fraction.is_nan());
        vm.reset();
        assert_eq!(vm.snapshot().step, 0.0);
        assert!(vm.history().is_empty());
    }

    /// A call's work is bounded: more steps than the budget allows are refused before any
    /// runs, the budget shrinks as the particles grow, and presets are typed and closed.
    #[test]
    fn work_per_call_is_capped_and_presets_are_closed() {
        let mut vm = TemperingVm::new(small(1.0)).unwrap();
        let max = vm.max_steps_per_call();
        assert_eq!(max, crate::limits::TEMPERING_WORK_PER_CALL / 200);
        let e = vm.step((max + 1) as f64).unwrap_err();
        assert!(e.0.contains(&format!("steps = {}", max + 1)), "{e}");
        assert_eq!(vm.snapshot().step, 0.0);
        vm.step(max as f64).unwrap();
        assert_eq!(vm.snapshot().step, max as f64);

        let p = TemperingPreset::from_value(Value::Object(vec![(
            "nParticles".into(),
            Value::Number(500.0),
        )]))
        .unwrap();
        assert_eq!((p.n_particles, p.seed), (500.0, 25.0));
        let e = TemperingPreset::from_value(Value::Object(vec![(
            "nparticles".into(),
            Value::Number(500.0),
        )]))
        .unwrap_err();
        assert!(e.0.contains("unknown field 'nparticles'"), "{e}");
        let e = TemperingPreset::from_value(Value::Other("Map")).unwrap_err();
        assert!(
            e.0.contains("tempering config") && e.0.contains("Map"),
            "{e}"
        );
        let e =
            TemperingPreset::from_value(Value::Object(vec![("kappa".into(), Value::Bool(true))]))
                .unwrap_err();
        assert!(e.0.contains("'kappa' must be a number"), "{e}");
    }

    /// The history window stays bounded however long the lab runs.
    #[test]
    fn history_is_bounded() {
        let cfg = TemperingPreset {
            n_particles: 20.0,
            ..TemperingPreset::default()
        };
        let mut vm = TemperingVm::new(cfg).unwrap();
        vm.step((HISTORY_STEPS + 40) as f64).unwrap();
        assert_eq!(vm.history().len(), HISTORY_STEPS);
        assert_eq!(vm.history()[0].step, 41.0);
        assert!(vm.snapshot().kidnaps >= 1.0);
    }
}
