//! The page's handles: the Differentiable Filter Trainer and the Tempering Lab.

use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use super::{check_dpr, from_js, string_arg, to_js};
use crate::draw;
use crate::tempering_lab::{TemperingLabPreset, TemperingLabVm};
use crate::trainer::{LossKind, TrainerConfig, TrainerVm};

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

    /// Draws the time series alone (the page skips canvases off screen).
    #[wasm_bindgen(js_name = drawSeries)]
    pub fn draw_series(
        &self,
        canvas: &HtmlCanvasElement,
        dpr: f64,
        dark: bool,
    ) -> Result<(), JsError> {
        Ok(draw::trainer_series(
            &self.vm,
            canvas,
            check_dpr(dpr)?,
            dark,
        )?)
    }

    /// Draws the loss curve alone.
    #[wasm_bindgen(js_name = drawLoss)]
    pub fn draw_loss(
        &self,
        canvas: &HtmlCanvasElement,
        dpr: f64,
        dark: bool,
    ) -> Result<(), JsError> {
        Ok(draw::trainer_loss(&self.vm, canvas, check_dpr(dpr)?, dark)?)
    }

    /// Draws r and q against the truth alone.
    #[wasm_bindgen(js_name = drawParams)]
    pub fn draw_params(
        &self,
        canvas: &HtmlCanvasElement,
        dpr: f64,
        dark: bool,
    ) -> Result<(), JsError> {
        Ok(draw::trainer_params(
            &self.vm,
            canvas,
            check_dpr(dpr)?,
            dark,
        )?)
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

    /// Draws the map with the particles (alone: a slow device redraws the ESS history
    /// less often than the map).
    #[wasm_bindgen(js_name = drawMap)]
    pub fn draw_map(&self, map: &HtmlCanvasElement, dpr: f64, dark: bool) -> Result<(), JsError> {
        Ok(draw::tempering_map(&self.vm, map, check_dpr(dpr)?, dark)?)
    }

    /// Draws the ESS history (alone).
    #[wasm_bindgen(js_name = drawEss)]
    pub fn draw_ess(&self, ess: &HtmlCanvasElement, dpr: f64, dark: bool) -> Result<(), JsError> {
        Ok(draw::tempering_ess(&self.vm, ess, check_dpr(dpr)?, dark)?)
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
