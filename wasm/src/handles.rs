//! The classes and functions JavaScript sees.
//!
//! Each handle owns one view model; methods validate, delegate, and convert a
//! [`WidgetError`] into a `JsError` carrying its message (by `?`:
//! `JsError` takes any error type).

use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

#[cfg(feature = "report-json")]
use crate::clinic::report_json;
use crate::clinic::ClinicVm;
use crate::draw;
use crate::error::{WidgetError, WidgetResult};
use crate::tempering_lab::{TemperingLabPreset, TemperingLabVm};
use crate::trainer::{LossKind, TrainerConfig, TrainerVm};
use crate::weights::JsonWeights;

fn to_js<T: serde::Serialize>(value: &T) -> Result<JsValue, JsError> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&format!("could not pass the result to JavaScript: {e}")))
}

fn from_js<T: serde::de::DeserializeOwned + Default>(value: JsValue) -> WidgetResult<T> {
    if value.is_undefined() || value.is_null() {
        return Ok(T::default());
    }
    serde_wasm_bindgen::from_value(value)
        .map_err(|e| WidgetError::new(format!("invalid configuration: {e}")))
}

/// A string argument from JavaScript, refused with a message if it is anything else (a
/// number or an object where a string belongs never reaches the glue's string copy).
fn string_arg(what: &str, value: &JsValue) -> WidgetResult<String> {
    value.as_string().ok_or_else(|| {
        WidgetError::new(format!(
            "{what} must be a string (got {})",
            value.js_typeof().as_string().unwrap_or_default()
        ))
    })
}

fn check_dpr(dpr: f64) -> WidgetResult<f64> {
    if dpr.is_finite() && (0.25..=8.0).contains(&dpr) {
        Ok(dpr)
    } else {
        Err(WidgetError::new(format!(
            "devicePixelRatio = {dpr} is out of range; it must lie in [0.25, 8]"
        )))
    }
}

/// Installs the panic hook, so a bug (never bad input) is logged to the console
/// with its message instead of an opaque `unreachable`.
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// The Differentiable Filter Trainer (the widget after `train_dkf`, F4-F5).
#[wasm_bindgen]
pub struct FilterTrainer {
    vm: TrainerVm,
}

#[wasm_bindgen]
impl FilterTrainer {
    /// A trainer from a preset object (`{seed, steps, lr, loss, ...}`; every
    /// field optional, unknown fields rejected).
    #[wasm_bindgen(constructor)]
    pub fn new(config: JsValue) -> Result<FilterTrainer, JsError> {
        let config: TrainerConfig = from_js(config)?;
        Ok(FilterTrainer {
            vm: TrainerVm::new(config)?,
        })
    }

    /// Runs `epochs` gradient epochs over the whole log.
    pub fn step(&mut self, epochs: f64) -> Result<(), JsError> {
        Ok(self.vm.step(epochs)?)
    }

    /// Back to epoch 0 and the initial (wrong) noises.
    pub fn reset(&mut self) -> Result<(), JsError> {
        Ok(self.vm.reset()?)
    }

    /// Sets the learning rate (per time step).
    #[wasm_bindgen(js_name = setLr)]
    pub fn set_lr(&mut self, lr: f64) -> Result<(), JsError> {
        Ok(self.vm.set_lr(lr)?)
    }

    /// Chooses the loss: `"evidence"` (F4, no ground truth) or `"state_nll"` (the
    /// "cheat", which needs the truth); switching restarts the run.
    #[wasm_bindgen(js_name = setLoss)]
    pub fn set_loss(&mut self, loss: JsValue) -> Result<(), JsError> {
        let name = string_arg("loss", &loss)?;
        Ok(self.vm.set_loss(LossKind::parse(&name)?)?)
    }

    /// The tiles' numbers: epoch, loss, r, q, truths, mean NEES, coverage.
    pub fn snapshot(&self) -> Result<JsValue, JsError> {
        to_js(&self.vm.snapshot()?)
    }

    /// The configuration in use (after defaults were filled in).
    pub fn config(&self) -> Result<JsValue, JsError> {
        to_js(self.vm.config())
    }

    /// Draws the series, loss and parameter plots into three canvases.
    pub fn draw(
        &self,
        series: &HtmlCanvasElement,
        loss: &HtmlCanvasElement,
        params: &HtmlCanvasElement,
        dpr: f64,
        dark: bool,
    ) -> Result<(), JsError> {
        let dpr = check_dpr(dpr)?;
        draw::trainer_series(&self.vm, series, dpr, dark)?;
        draw::trainer_loss(&self.vm, loss, dpr, dark)?;
        Ok(draw::trainer_params(&self.vm, params, dpr, dark)?)
    }
}

/// The Calibration Clinic: the opening slider and the clinic table.
#[wasm_bindgen]
pub struct Clinic {
    vm: ClinicVm,
}

#[wasm_bindgen]
impl Clinic {
    /// Builds the scene for `seed` (readings and ray casts: the slow part) and shows
    /// the hand-tuned family at `sigma_hit` metres.
    #[wasm_bindgen(constructor)]
    pub fn new(seed: f64, sigma_hit: f64) -> Result<Clinic, JsError> {
        Ok(Clinic {
            vm: ClinicVm::new(seed, sigma_hit)?,
        })
    }

    /// Re-scores the hand-tuned family at a new claimed width (metres, 0.01-0.30).
    #[wasm_bindgen(js_name = setSigmaHit)]
    pub fn set_sigma_hit(&mut self, sigma_hit: f64) -> Result<(), JsError> {
        Ok(self.vm.set_sigma_hit(sigma_hit)?)
    }

    /// Computes every row of the table (EM and the fits), once.
    #[wasm_bindgen(js_name = computeTable)]
    pub fn compute_table(&mut self) -> Result<(), JsError> {
        Ok(self.vm.compute_table()?)
    }

    /// Shows one table row by id (`hand_tuned`, `em`, `best_nll_width`,
    /// `temperature_nll`, `temperature_ece`, `learned`, `learned_temperature`,
    /// `true_sensor`).
    #[wasm_bindgen(js_name = loadRow)]
    pub fn load_row(&mut self, id: JsValue) -> Result<(), JsError> {
        let id = string_arg("row id", &id)?;
        Ok(self.vm.load_row(&id)?)
    }

    /// Every row of the table in its order: `{id, label, short_label}`.
    pub fn rows() -> Result<JsValue, JsError> {
        to_js(&crate::clinic::row_names())
    }

    /// Shows a learned model from a weights file (the object `JSON.parse` makes of
    /// `inloop-train export`'s output). A malformed file is an error naming the fault.
    #[wasm_bindgen(js_name = loadWeights)]
    pub fn load_weights(&mut self, file: JsValue) -> Result<(), JsError> {
        let json: JsonWeights = serde_wasm_bindgen::from_value(file)
            .map_err(|e| JsError::new(&format!("weights file is not valid: {e}")))?;
        let file = json.to_file()?;
        Ok(self.vm.load_weights(&file)?)
    }

    /// A baked model (`"clinic"` or `"range"`) as a weights-file object, for download.
    #[wasm_bindgen(js_name = bakedWeights)]
    pub fn baked_weights(which: JsValue) -> Result<JsValue, JsError> {
        let which = string_arg("baked model", &which)?;
        to_js(&crate::weights::baked(&which)?)
    }

    /// The tiles' and plots' numbers for what is on show.
    pub fn snapshot(&self) -> Result<JsValue, JsError> {
        to_js(&self.vm.snapshot())
    }

    /// The table's rows (empty until `computeTable`).
    pub fn table(&self) -> Result<JsValue, JsError> {
        to_js(&self.vm.table())
    }

    /// Draws the reliability diagram, the PIT histogram and the map of clouds.
    pub fn draw(
        &self,
        reliability: &HtmlCanvasElement,
        pit: &HtmlCanvasElement,
        map: &HtmlCanvasElement,
        dpr: f64,
        dark: bool,
    ) -> Result<(), JsError> {
        let dpr = check_dpr(dpr)?;
        let snap = self.vm.snapshot();
        draw::clinic_reliability(&snap, reliability, dpr, dark)?;
        draw::clinic_pit(&snap, pit, dpr, dark)?;
        let clouds = self.vm.clouds()?;
        Ok(draw::clinic_map(self.vm.map(), &clouds, map, dpr, dark)?)
    }
}

/// The seed of the chapter's table (the clinic example's default).
#[wasm_bindgen(js_name = bookSeed)]
pub fn book_seed() -> f64 {
    inloop_lab::BOOK_SEED as f64
}

/// The clinic example's `--json` report for `seed`, with the example's default
/// 20 robustness seeds: byte-identical to the native run (the determinism check).
#[cfg(feature = "report-json")]
#[wasm_bindgen]
pub fn clinic_json(seed: f64) -> Result<String, JsError> {
    Ok(report_json(seed, 20.0)?)
}

/// [`clinic_json`] with a chosen number of robustness seeds.
#[cfg(feature = "report-json")]
#[wasm_bindgen(js_name = clinicJsonSeeds)]
pub fn clinic_json_seeds(seed: f64, extra_seeds: f64) -> Result<String, JsError> {
    Ok(report_json(seed, extra_seeds)?)
}

/// The Tempering Lab (F3): MCL with p(z|x)^kappa on a kidnapped robot.
#[wasm_bindgen(js_name = TemperingLab)]
pub struct TemperingHandle {
    vm: TemperingLabVm,
}

#[wasm_bindgen(js_class = TemperingLab)]
impl TemperingHandle {
    /// A lab from a preset object (`{seed, nParticles, kappa}`; every field optional).
    #[wasm_bindgen(constructor)]
    pub fn new(config: JsValue) -> Result<TemperingHandle, JsError> {
        let config: TemperingLabPreset = from_js(config)?;
        Ok(TemperingHandle {
            vm: TemperingLabVm::new(config)?,
        })
    }

    /// Runs `steps` steps (drive, kidnap when due, weight, resample).
    pub fn step(&mut self, steps: f64) -> Result<(), JsError> {
        Ok(self.vm.step(steps)?)
    }

    /// Back to step 0 with the same seed, keeping kappa.
    pub fn reset(&mut self) {
        self.vm.reset();
    }

    /// Sets kappa (0.1-5) from the next step on.
    #[wasm_bindgen(js_name = setKappa)]
    pub fn set_kappa(&mut self, kappa: f64) -> Result<(), JsError> {
        Ok(self.vm.set_kappa(kappa)?)
    }

    /// The tiles' numbers.
    pub fn snapshot(&self) -> Result<JsValue, JsError> {
        to_js(&self.vm.snapshot())
    }

    /// Draws the map with the particles and the ESS history.
    pub fn draw(
        &self,
        map: &HtmlCanvasElement,
        ess: &HtmlCanvasElement,
        dpr: f64,
        dark: bool,
    ) -> Result<(), JsError> {
        let dpr = check_dpr(dpr)?;
        draw::tempering_map(&self.vm, map, dpr, dark)?;
        Ok(draw::tempering_ess(&self.vm, ess, dpr, dark)?)
    }
}
