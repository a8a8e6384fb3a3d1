//! The numbers the page's controls need before any widget runs: slider ranges and steps,
//! defaults, and the model's own constants the tiles name (the PIT's degrees of freedom,
//! the clouds counted, the trainer's true noises). Each is read from the crate or the lab
//! that owns it, so the JavaScript holds no number of the model.

use inloop_core::N_BINS;
use inloop_lab::clinic::WIDTH_RESOLUTION;
use inloop_lab::readme::PAGE_SEEDS;
use inloop_lab::{ClinicConfig, TemperingLabConfig, BOOK_HAND_TUNED, BOOK_SEED};
use serde::Serialize;

use crate::clinic::SIGMA_HIT_RANGE;
use crate::seed::MAX_DRAWN_SEED;
use crate::tempering::{TemperingPreset, KAPPA_RANGE, PARTICLES_RANGE};
use crate::trainer::{TrainerConfig, LR_RANGE};

/// The Clinic's controls and the counts its text names.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClinicConstants {
    /// The claimed-width slider's range (m).
    pub sigma_hit_range: (f64, f64),
    /// Its step (m): the resolution at which Exercise 5 calls two widths different.
    pub sigma_hit_step: f64,
    /// The engineer's hand-tuned width (m), where the slider starts.
    pub sigma_hit_default: f64,
    /// The seed of the chapter's table.
    pub book_seed: u64,
    /// Degrees of freedom of the PIT histogram's chi2 (bins - 1).
    pub pit_dof: usize,
    /// Particle clouds in the downstream test.
    pub clouds: usize,
    /// Particles per cloud.
    pub particles_per_cloud: usize,
    /// The robustness seeds (1 to this) whose spread the README's table shows.
    pub robustness_seeds: usize,
}

/// The Tempering Lab's controls.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TemperingConstants {
    /// The kappa slider's range.
    pub kappa_range: (f64, f64),
    /// kappa at the start.
    pub kappa_default: f64,
    /// The run's default seed.
    pub seed_default: f64,
    /// Particles M by default.
    pub particles_default: f64,
    /// The particle counts the lab accepts.
    pub particles_range: (usize, usize),
}

/// The Filter Trainer's controls and the truth its tiles compare with.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrainerConstants {
    /// The learning-rate slider's range.
    pub lr_range: (f64, f64),
    /// The learning rate at the start.
    pub lr_default: f64,
    /// The default seed of the simulated log.
    pub seed_default: f64,
    /// Length T of the log.
    pub steps_default: f64,
    /// The true process-noise variance r.
    pub r_true: f64,
    /// The true measurement-noise variance q.
    pub q_true: f64,
}

/// Everything above, with the largest seed a "new seed" button draws.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WidgetConstants {
    /// The largest seed a "new seed" button draws.
    pub max_drawn_seed: u64,
    /// The Clinic's.
    pub clinic: ClinicConstants,
    /// The Tempering Lab's.
    pub tempering: TemperingConstants,
    /// The trainer's.
    pub trainer: TrainerConstants,
}

/// The widgets' constants, read from their owners.
pub fn widget_constants() -> WidgetConstants {
    let book = ClinicConfig::book();
    let lab = TemperingPreset::default();
    let trainer = TrainerConfig::default();
    WidgetConstants {
        max_drawn_seed: MAX_DRAWN_SEED,
        clinic: ClinicConstants {
            sigma_hit_range: SIGMA_HIT_RANGE,
            sigma_hit_step: WIDTH_RESOLUTION,
            sigma_hit_default: BOOK_HAND_TUNED.sigma_hit(),
            book_seed: BOOK_SEED,
            pit_dof: N_BINS - 1,
            clouds: book.clouds,
            particles_per_cloud: book.particles_per_cloud,
            robustness_seeds: PAGE_SEEDS,
        },
        tempering: TemperingConstants {
            kappa_range: KAPPA_RANGE,
            kappa_default: TemperingLabConfig::default().kappa,
            seed_default: lab.seed,
            particles_default: lab.n_particles,
            particles_range: PARTICLES_RANGE,
        },
        trainer: TrainerConstants {
            lr_range: LR_RANGE,
            lr_default: trainer.lr,
            seed_default: trainer.seed,
            steps_default: trainer.steps,
            r_true: trainer.r_true,
            q_true: trainer.q_true,
        },
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    /// The defaults lie inside the ranges the controls offer, and the Clinic's slider step
    /// divides its range into whole steps.
    #[test]
    fn defaults_sit_inside_their_ranges() {
        let c = widget_constants();
        let inside = |(lo, hi): (f64, f64), v: f64| lo <= v && v <= hi;
        assert!(inside(c.clinic.sigma_hit_range, c.clinic.sigma_hit_default));
        assert!(inside(c.tempering.kappa_range, c.tempering.kappa_default));
        assert!(inside(c.trainer.lr_range, c.trainer.lr_default));
        let (lo, hi) = c.clinic.sigma_hit_range;
        let steps = (hi - lo) / c.clinic.sigma_hit_step;
        assert!((steps - steps.round()).abs() < 1e-9, "{steps}");
        assert_eq!(c.clinic.pit_dof + 1, N_BINS);
        let (pmin, pmax) = c.tempering.particles_range;
        assert!(
            pmin as f64 <= c.tempering.particles_default
                && c.tempering.particles_default <= pmax as f64
        );
    }
}
