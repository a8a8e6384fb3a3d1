//! Post-hoc temperature: one scalar, fitted on held-out data, that rescales a model's width
//! (F3 and its fit_temperature box).
//!
//! The search is golden-section on `log s` over `[TEMPERATURE_SCALE_MIN, TEMPERATURE_SCALE_MAX]`
//! = `[1/16, 16]`, stopped once the bracket is narrower than `TEMPERATURE_LOG_TOLERANCE` in
//! `log s` (44 objective evaluations; the chapter's "~50"). A minimum outside the bracket is
//! reported at (within the tolerance of) the nearer end.

use crate::calib::calibrate;
use crate::error::{check_finite, Error, Result};
use crate::minimize::golden_section_minimize;
use crate::model::{ObservationModel, ScaleFamily};
use crate::rng::Rng;

/// Which held-out loss the temperature minimizes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TemperatureObjective {
    /// Mean negative log score on the validation set (the box's L(s)); strictly proper (F1).
    HeldOutNll,
    /// The calibrate box's ECE on the validation set ("temperature fitted for calibration").
    Ece,
}

/// The fitted temperature.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TemperatureFit {
    /// s*, the width multiplier.
    pub scale: f64,
    /// The objective at s*.
    pub objective: f64,
    /// How many times the objective was evaluated.
    pub evaluations: usize,
}

/// Smallest scale searched.
pub const TEMPERATURE_SCALE_MIN: f64 = 1.0 / 16.0;
/// Largest scale searched.
pub const TEMPERATURE_SCALE_MAX: f64 = 16.0;
/// The search stops when the bracket in `log s` is at most this wide (relative error in s
/// about 1e-8).
pub const TEMPERATURE_LOG_TOLERANCE: f64 = 1e-8;

/// Mean negative log score of `model` on `(z_star, z)` pairs, summed in order; the log
/// densities are taken a chunk at a time (`beam_log_densities`, the model's slice path).
fn mean_nll<M: ObservationModel>(model: &M, validation: &[(f64, f64)]) -> f64 {
    const CHUNK: usize = 64;
    let mut buffer = [0.0; CHUNK];
    let mut total = 0.0;
    for chunk in validation.chunks(CHUNK) {
        let logs = &mut buffer[..chunk.len()];
        model.beam_log_densities(chunk, logs);
        for &log_density in logs.iter() {
            total += log_density;
        }
    }
    -total / validation.len() as f64
}

/// Fits the temperature s* minimizing a held-out loss of `model.scaled(s)` (F3's
/// fit_temperature). The ECE objective draws its randomized-PIT `u`s from
/// `Rng::seed_from_u64(seed)` afresh at every evaluation: common random numbers make the
/// objective a deterministic function of `s`. Errors on an empty or non-finite validation set.
///
/// ```
/// use inloop_core::{fit_temperature, GaussianModel, TemperatureObjective};
///
/// // Residuals of +-0.3 under a forecast of width 1: the NLL-optimal width of a Gaussian
/// // is the root mean square residual, so the temperature is 0.3.
/// let validation: Vec<(f64, f64)> = (0..200)
///     .map(|i| (0.0, if i % 2 == 0 { 0.3 } else { -0.3 }))
///     .collect();
/// let model = GaussianModel::new(1.0).unwrap();
/// let fit = fit_temperature(&model, &validation, TemperatureObjective::HeldOutNll, 0).unwrap();
/// assert!((fit.scale - 0.3).abs() < 1e-6);
/// assert_eq!(fit.evaluations, 44);
/// ```
pub fn fit_temperature<M: ObservationModel + ScaleFamily>(
    model: &M,
    validation: &[(f64, f64)],
    objective: TemperatureObjective,
    seed: u64,
) -> Result<TemperatureFit> {
    if validation.is_empty() {
        return Err(Error::Empty {
            what: "validation set",
        });
    }
    for &(z_star, z) in validation {
        check_finite("z_star", z_star)?;
        check_finite("z", z)?;
    }
    let mut failure = None;
    let search = golden_section_minimize(
        |log_s| {
            let candidate = model.scaled(crate::vmath::exp(log_s));
            match objective {
                TemperatureObjective::HeldOutNll => mean_nll(&candidate, validation),
                TemperatureObjective::Ece => {
                    match calibrate(&candidate, validation, &mut Rng::seed_from_u64(seed)) {
                        Ok(report) => report.ece,
                        Err(e) => {
                            failure = Some(e);
                            f64::NAN
                        }
                    }
                }
            }
        },
        crate::vmath::log(TEMPERATURE_SCALE_MIN),
        crate::vmath::log(TEMPERATURE_SCALE_MAX),
        TEMPERATURE_LOG_TOLERANCE,
    );
    if let Some(e) = failure {
        return Err(e);
    }
    Ok(TemperatureFit {
        scale: crate::vmath::exp(search.x),
        objective: search.value,
        evaluations: search.evaluations,
    })
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::gaussian::GaussianModel;
    use alloc::rc::Rc;
    use alloc::vec::Vec;
    use core::cell::Cell;

    /// z ~ N(z_star, 0.3^2): Gaussian forecasts that are 1/0.3 times too wide at sigma 1.
    fn gaussian_data(n: usize, seed: u64) -> Vec<(f64, f64)> {
        let mut rng = Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                let z_star = rng.uniform(-3.0, 3.0);
                (z_star, rng.gaussian(z_star, 0.3))
            })
            .collect()
    }

    /// A GaussianModel that counts how often it is rescaled: one rescale per evaluation.
    struct Counted {
        inner: GaussianModel,
        calls: Rc<Cell<usize>>,
    }
    impl ObservationModel for Counted {
        fn beam_log_density(&self, z: f64, z_star: f64) -> f64 {
            self.inner.beam_log_density(z, z_star)
        }
        fn beam_cdf(&self, z: f64, z_star: f64) -> f64 {
            self.inner.beam_cdf(z, z_star)
        }
    }
    impl ScaleFamily for Counted {
        fn scaled(&self, s: f64) -> Counted {
            self.calls.set(self.calls.get() + 1);
            Counted {
                inner: self.inner.scaled(s),
                calls: self.calls.clone(),
            }
        }
    }

    #[test]
    fn nll_temperature_reaches_the_closed_form() {
        // For N(z; z*, s^2) the mean NLL is ln s + mean(r^2) / (2 s^2) + ln(2 pi)/2, minimized
        // at s* = sqrt(mean r^2) with value ln s* + 1/2 + ln(2 pi)/2.
        let data = gaussian_data(2000, 11);
        let mean_sq =
            data.iter().map(|&(zs, z)| (z - zs) * (z - zs)).sum::<f64>() / data.len() as f64;
        let s_star = mean_sq.sqrt();
        let calls = Rc::new(Cell::new(0));
        let model = Counted {
            inner: GaussianModel::new(1.0).unwrap(),
            calls: calls.clone(),
        };
        let fit = fit_temperature(&model, &data, TemperatureObjective::HeldOutNll, 0).unwrap();
        assert!(
            (fit.scale - s_star).abs() < 1e-6,
            "{} vs {s_star}",
            fit.scale
        );
        let best =
            crate::vmath::log(s_star) + 0.5 + 0.5 * crate::vmath::log(2.0 * core::f64::consts::PI);
        assert!((fit.objective - best).abs() < 1e-10);
        // Every evaluation counted; the bracket ln 256 shrinks by 0.618 per step to 1e-8:
        // ceil(ln(ln 256 / 1e-8) / ln(1.618)) = 42 steps after the first two evaluations.
        assert_eq!(fit.evaluations, calls.get());
        let steps = libm::ceil(
            crate::vmath::log(crate::vmath::log(256.0) / 1e-8)
                / crate::vmath::log(1.618_033_988_749_895),
        );
        assert_eq!(fit.evaluations, 2 + steps as usize);
    }

    #[test]
    fn ece_temperature_lands_near_the_true_width() {
        let data = gaussian_data(4000, 12);
        let model = GaussianModel::new(1.0).unwrap();
        let fit = fit_temperature(&model, &data, TemperatureObjective::Ece, 7).unwrap();
        assert!((fit.scale - 0.3).abs() < 0.03, "scale {}", fit.scale);
        assert!(fit.objective < 0.02, "ece {}", fit.objective);
        // Common random numbers: the same seed gives the same fit.
        assert_eq!(
            fit,
            fit_temperature(&model, &data, TemperatureObjective::Ece, 7).unwrap()
        );
    }

    #[test]
    fn temperature_rejects_bad_input() {
        let model = GaussianModel::new(1.0).unwrap();
        assert_eq!(
            fit_temperature(&model, &[], TemperatureObjective::HeldOutNll, 0),
            Err(Error::Empty {
                what: "validation set"
            })
        );
        assert_eq!(
            fit_temperature(&model, &[(0.0, f64::NAN)], TemperatureObjective::Ece, 0),
            Err(Error::NonFinite { what: "z" })
        );
    }
}
