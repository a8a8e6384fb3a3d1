//! The Differentiable Filter Trainer's handles; `web/lib/handles.mjs` wraps them as the
//! class `FilterTrainer`.

use wasm_bindgen::prelude::*;

use super::{canvas_arg, draw_args, svg_args, svg_document, unknown_panel};
use crate::draw;
use crate::handles::{to_js, JsResult};
use crate::js;
use crate::registry::{free, insert, with, Registry};
use crate::trainer::{LossKind, TrainerConfig, TrainerVm};

thread_local! {
    pub(crate) static TRAINERS: Registry<TrainerVm> = const { Registry::new("FilterTrainer") };
}

/// A trainer (the widget after `train_dkf`, F4-F5) from a preset object (`{seed, steps,
/// lr, loss, ...}`; every field optional, unknown fields and wrong types refused); its
/// handle.
#[wasm_bindgen(js_name = trainerNew)]
pub fn trainer_new(config: JsValue) -> JsResult<f64> {
    let config = TrainerConfig::from_value(js::config("trainer config", &config)?)?;
    Ok(insert(&TRAINERS, TrainerVm::new(config)?)?)
}

/// Drops a trainer.
#[wasm_bindgen(js_name = trainerFree)]
pub fn trainer_free(h: JsValue) -> JsResult<()> {
    Ok(free(&TRAINERS, &h)?)
}

/// Runs `epochs` gradient epochs over the whole log (at most `trainerMaxEpochsPerCall`).
#[wasm_bindgen(js_name = trainerStep)]
pub fn trainer_step(h: JsValue, epochs: JsValue) -> JsResult<()> {
    let epochs = js::number("epochs", &epochs)?;
    Ok(with(&TRAINERS, &h, |vm| vm.step(epochs))?)
}

/// The most epochs one `trainerStep` runs on this trainer's log (the page slices more).
#[wasm_bindgen(js_name = trainerMaxEpochsPerCall)]
pub fn trainer_max_epochs_per_call(h: JsValue) -> JsResult<f64> {
    Ok(with(&TRAINERS, &h, |vm| {
        Ok(vm.max_epochs_per_call() as f64)
    })?)
}

/// Back to epoch 0 and the initial (wrong) noises.
#[wasm_bindgen(js_name = trainerReset)]
pub fn trainer_reset(h: JsValue) -> JsResult<()> {
    Ok(with(&TRAINERS, &h, |vm| vm.reset())?)
}

/// Sets the learning rate (per time step).
#[wasm_bindgen(js_name = trainerSetLr)]
pub fn trainer_set_lr(h: JsValue, lr: JsValue) -> JsResult<()> {
    let lr = js::number("learning rate", &lr)?;
    Ok(with(&TRAINERS, &h, |vm| vm.set_lr(lr))?)
}

/// Chooses the loss: `"evidence"` (F4, no ground truth) or `"state_nll"` (the "cheat",
/// which needs the truth); switching restarts the run.
#[wasm_bindgen(js_name = trainerSetLoss)]
pub fn trainer_set_loss(h: JsValue, loss: JsValue) -> JsResult<()> {
    let loss = LossKind::parse(&js::id("loss", &loss)?)?;
    Ok(with(&TRAINERS, &h, |vm| vm.set_loss(loss))?)
}

/// The tiles' numbers: epoch, loss, r, q, truths, mean NEES, coverage.
#[wasm_bindgen(js_name = trainerSnapshot)]
pub fn trainer_snapshot(h: JsValue) -> JsResult<JsValue> {
    let snap = with(&TRAINERS, &h, |vm| vm.snapshot())?;
    to_js(&snap)
}

/// The configuration in use (after defaults were filled in).
#[wasm_bindgen(js_name = trainerConfig)]
pub fn trainer_config(h: JsValue) -> JsResult<JsValue> {
    let config = with(&TRAINERS, &h, |vm| Ok(vm.config().clone()))?;
    to_js(&config)
}

/// Draws the time series alone (the page skips canvases off screen).
#[wasm_bindgen(js_name = trainerDrawSeries)]
pub fn trainer_draw_series(
    h: JsValue,
    canvas: JsValue,
    dpr: JsValue,
    dark: JsValue,
) -> JsResult<()> {
    let canvas = canvas_arg("series canvas", &canvas)?;
    let (dpr, dark) = draw_args(&dpr, &dark)?;
    Ok(with(&TRAINERS, &h, |vm| {
        draw::trainer_series(vm, draw::on_canvas(&canvas), dpr, dark)
    })?)
}

/// Draws the loss curve alone.
#[wasm_bindgen(js_name = trainerDrawLoss)]
pub fn trainer_draw_loss(h: JsValue, canvas: JsValue, dpr: JsValue, dark: JsValue) -> JsResult<()> {
    let canvas = canvas_arg("loss canvas", &canvas)?;
    let (dpr, dark) = draw_args(&dpr, &dark)?;
    Ok(with(&TRAINERS, &h, |vm| {
        draw::trainer_loss(vm, draw::on_canvas(&canvas), dpr, dark)
    })?)
}

/// Draws r and q against the truth alone.
#[wasm_bindgen(js_name = trainerDrawParams)]
pub fn trainer_draw_params(
    h: JsValue,
    canvas: JsValue,
    dpr: JsValue,
    dark: JsValue,
) -> JsResult<()> {
    let canvas = canvas_arg("params canvas", &canvas)?;
    let (dpr, dark) = draw_args(&dpr, &dark)?;
    Ok(with(&TRAINERS, &h, |vm| {
        draw::trainer_params(vm, draw::on_canvas(&canvas), dpr, dark)
    })?)
}

/// One of the trainer's plots (`"series"`, `"loss"` or `"params"`) as an SVG document drawn
/// by the same code as its canvas, through plotters' SVG backend: `measure` is the plot's
/// canvas (text measured as there) or `null`, then the CSS size, the ratio and the theme.
#[wasm_bindgen(js_name = trainerSvg)]
pub fn trainer_svg(
    h: JsValue,
    panel: JsValue,
    measure: JsValue,
    css_width: JsValue,
    css_height: JsValue,
    dpr: JsValue,
    dark: JsValue,
) -> JsResult<String> {
    let panel = js::id("panel", &panel)?;
    let args = svg_args(&measure, &css_width, &css_height, &dpr, &dark)?;
    Ok(with(&TRAINERS, &h, |vm| {
        svg_document(&args, |target, dpr, dark| match panel.as_str() {
            "series" => draw::trainer_series(vm, target, dpr, dark),
            "loss" => draw::trainer_loss(vm, target, dpr, dark),
            "params" => draw::trainer_params(vm, target, dpr, dark),
            other => Err(unknown_panel(other, "series, loss, params")),
        })
    })?)
}
