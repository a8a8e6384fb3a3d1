//! The fit-and-grade pipeline the clinic and the grade share ("Putting it together",
//! learn_observation_model lines 8-10): the model as given graded on held-out readings,
//! EM from a beam model on the fit readings, a temperature fitted on validation by NLL and
//! by ECE, and each fitted model graded again on the same held-out readings.
//!
//! Every report draws its randomized-PIT `u`s from one seed (common random numbers), so
//! rows differ only by model. The clinic calls it on its simulated scene's readings and the
//! grade on a robot's split log: that is why the grade of the simulated robot's files gives
//! the clinic's rows bit for bit. What each keeps for itself (the clinic's downstream tiles
//! and sweeps, the grade's validation NLL and the row it writes) lies on top of this.

use inloop_core::error::{Result, ResultExt};
use inloop_core::{calibrate, fit_temperature, learn_intrinsic_parameters};
use inloop_core::{BeamModel, CalibrationReport, EmFit, ObservationModel, Rng, ScaleFamily};
use inloop_core::{TemperatureFit, TemperatureObjective};

/// The three parts of the readings, `(z*, z)` each: what each step may look at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parts<'a> {
    /// EM's readings.
    pub fit: &'a [(f64, f64)],
    /// The temperatures' readings.
    pub validation: &'a [(f64, f64)],
    /// The readings every model is graded on; they choose nothing.
    pub held_out: &'a [(f64, f64)],
}

/// How the pipeline runs besides the readings and the models.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FitConfig {
    /// EM iterations (the chapter's 40).
    pub em_iterations: usize,
    /// The seed of every randomized-PIT draw and of the ECE temperature's.
    pub pit_seed: u64,
}

/// The steps of the pipeline, in order, for a progress indicator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FitStep {
    /// Grading the model as given.
    Given,
    /// EM on the fit readings.
    Em,
    /// The temperature fitted by NLL.
    TemperatureNll,
    /// The temperature fitted by ECE.
    TemperatureEce,
    /// Grading the fitted models.
    Reports,
}

/// One model and its calibration report on the held-out readings.
#[derive(Debug, Clone, PartialEq)]
pub struct Graded<M> {
    /// The model.
    pub model: M,
    /// Its report on the held-out readings.
    pub report: CalibrationReport,
}

/// Everything the pipeline computes: the three fits and the four graded models.
#[derive(Debug, Clone, PartialEq)]
pub struct FitAndGrade<M> {
    /// The beam model EM started from.
    pub em_start: BeamModel,
    /// EM's fit and its log-likelihood trace.
    pub em_fit: EmFit,
    /// The temperature fitted on validation by NLL.
    pub temperature_nll_fit: TemperatureFit,
    /// The temperature fitted on validation by ECE.
    pub temperature_ece_fit: TemperatureFit,
    /// The model as given.
    pub given: Graded<M>,
    /// EM's model.
    pub em: Graded<M>,
    /// The given model at the NLL temperature.
    pub temperature_nll: Graded<M>,
    /// The given model at the ECE temperature.
    pub temperature_ece: Graded<M>,
}

/// The calibration report of `model` on `held_out`, its PIT `u`s drawn from `pit_seed`:
/// the one grading call, so every model graded with one seed sees the same draws.
pub fn held_out_report<M: ObservationModel + ?Sized>(
    model: &M,
    held_out: &[(f64, f64)],
    pit_seed: u64,
) -> Result<CalibrationReport> {
    calibrate(model, held_out, &mut Rng::seed_from_u64(pit_seed))
}

/// Runs the pipeline (see the module docs) on `given`, EM starting from the beam model
/// `em_start` makes of it (the given model itself when it is one); `progress` hears each
/// step as it starts.
pub fn fit_and_grade<M>(
    given: &M,
    em_start: &dyn Fn(&M) -> Result<BeamModel>,
    parts: Parts<'_>,
    config: FitConfig,
    progress: &mut dyn FnMut(FitStep),
) -> Result<FitAndGrade<M>>
where
    M: ObservationModel + ScaleFamily + From<BeamModel> + Clone,
{
    let seed = config.pit_seed;
    progress(FitStep::Given);
    let given_report =
        held_out_report(given, parts.held_out, seed).context(|| "grading the model as given")?;

    progress(FitStep::Em);
    let start = em_start(given)?;
    let em_fit = learn_intrinsic_parameters(parts.fit, &start, config.em_iterations)
        .context(|| "EM on the fit readings")?;

    progress(FitStep::TemperatureNll);
    let temperature_nll_fit = fit_temperature(
        given,
        parts.validation,
        TemperatureObjective::HeldOutNll,
        seed,
    )
    .context(|| "the temperature fitted by NLL")?;
    progress(FitStep::TemperatureEce);
    let temperature_ece_fit =
        fit_temperature(given, parts.validation, TemperatureObjective::Ece, seed)
            .context(|| "the temperature fitted by ECE")?;

    progress(FitStep::Reports);
    let graded = |model: M, id: &str| -> Result<Graded<M>> {
        let report = held_out_report(&model, parts.held_out, seed)
            .context(|| alloc::format!("grading row '{id}'"))?;
        Ok(Graded { model, report })
    };
    let em = graded(M::from(em_fit.model), "em")?;
    let temperature_nll = graded(given.scaled(temperature_nll_fit.scale), "temperature_nll")?;
    let temperature_ece = graded(given.scaled(temperature_ece_fit.scale), "temperature_ece")?;
    Ok(FitAndGrade {
        em_start: start,
        em_fit,
        temperature_nll_fit,
        temperature_ece_fit,
        given: Graded {
            model: given.clone(),
            report: given_report,
        },
        em,
        temperature_nll,
        temperature_ece,
    })
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use alloc::vec::Vec;

    use super::*;
    use inloop_core::BeamParams;

    /// A beam model at the chapter's 8 m maximum range.
    fn beam(z_short: f64, sigma_hit: f64) -> BeamModel {
        let params = BeamParams {
            z_hit: 0.9 - z_short,
            z_short,
            z_max: 0.04,
            z_rand: 0.06,
            sigma_hit,
            lambda_short: 1.0,
        };
        BeamModel::new(params, 8.0).unwrap()
    }

    /// `n` readings of a sensor like the chapter's true one (sigma_hit 0.11, z_short 0.08).
    fn readings(n: usize, rng: &mut Rng) -> Vec<(f64, f64)> {
        let truth = beam(0.08, 0.11);
        (0..n)
            .map(|_| {
                let z_star = rng.uniform(0.3, 7.5);
                (z_star, truth.sample(z_star, rng))
            })
            .collect()
    }

    /// Each step is core's own call on its own part, heard in order, every report drawn
    /// from the one PIT seed.
    #[test]
    fn each_step_is_cores_call_on_its_part() {
        let mut rng = Rng::seed_from_u64(3);
        let (fit, validation, held_out) = (
            readings(600, &mut rng),
            readings(200, &mut rng),
            readings(300, &mut rng),
        );
        let parts = Parts {
            fit: &fit,
            validation: &validation,
            held_out: &held_out,
        };
        let config = FitConfig {
            em_iterations: 5,
            pit_seed: 11,
        };
        let hand = beam(0.0, 0.05);
        let mut heard = Vec::new();
        let out = fit_and_grade(&hand, &|m| Ok(*m), parts, config, &mut |s| heard.push(s)).unwrap();
        assert_eq!(
            heard,
            [
                FitStep::Given,
                FitStep::Em,
                FitStep::TemperatureNll,
                FitStep::TemperatureEce,
                FitStep::Reports
            ]
        );
        let em = learn_intrinsic_parameters(&fit, &hand, 5).unwrap();
        assert!(out.em_fit == em && out.em.model == em.model);
        let nll = fit_temperature(&hand, &validation, TemperatureObjective::HeldOutNll, 11);
        assert_eq!(out.temperature_nll_fit, nll.unwrap());
        let ece = fit_temperature(&hand, &validation, TemperatureObjective::Ece, 11).unwrap();
        assert_eq!(out.temperature_ece.model, hand.scaled(ece.scale));
        for (graded, model) in [
            (&out.given, hand),
            (&out.em, em.model),
            (&out.temperature_ece, hand.scaled(ece.scale)),
        ] {
            let report = calibrate(&model, &held_out, &mut Rng::seed_from_u64(11)).unwrap();
            assert!(graded.report == report);
        }
    }

    /// A failing step is named in the error.
    #[test]
    fn a_failing_step_is_named() {
        let parts = Parts {
            fit: &[],
            validation: &[(1.0, 1.0)],
            held_out: &[(1.0, 1.0)],
        };
        let config = FitConfig {
            em_iterations: 5,
            pit_seed: 1,
        };
        let err =
            fit_and_grade(&beam(0.0, 0.05), &|m| Ok(*m), parts, config, &mut |_| {}).unwrap_err();
        assert!(
            alloc::format!("{err}").starts_with("EM on the fit readings"),
            "{err}"
        );
    }
}
