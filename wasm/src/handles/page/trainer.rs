//! The page's handles: the Differentiable Filter Trainer and the Tempering Lab.
//!
//! `web/lib/handles.mjs` wraps them as the classes `FilterTrainer` and `TemperingLab`.

use wasm_bindgen::prelude::*;

use super::{canvas_arg, draw_args, free, insert, svg_args, svg_document, to_js, with, JsResult};
use crate::draw;
use crate::error::WidgetError;
use crate::js;
use crate::registry::Registry;
use crate::tempering_lab::{TemperingLabPreset, TemperingLabVm};
use crate::trainer::{LossKind, TrainerConfig, TrainerVm};

thread_local! {
    pub(super) static TRAINERS: Registry<TrainerVm> = const { Registry::new("FilterTrainer") };
    static LABS: Registry<TemperingLabVm> = const { Registry::new("TemperingLab") };
}

/// The live objects of this file's kinds.
pub(super) fn live() -> [(&'static str, usize); 2] {
    [
        ("FilterTrainer", TRAINERS.with(Registry::len)),
        ("TemperingLab", LABS.with(Registry::len)),
    ]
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

/// An SVG request for a plot this widget does not have.
fn unknown_panel(name: &str, valid: &str) -> WidgetError {
    WidgetError::new(format!(
        "panel: no plot called '{name}'; this widget's plots are {valid}"
    ))
}

/// A Tempering Lab (F3: MCL with p(z|x)^kappa on a kidnapped robot) from a preset object
/// (`{seed, nParticles, kappa}`; every field optional); its handle.
#[wasm_bindgen(js_name = labNew)]
pub fn lab_new(config: JsValue) -> JsResult<f64> {
    let config = TemperingLabPreset::from_value(js::config("lab config", &config)?)?;
    Ok(insert(&LABS, TemperingLabVm::new(config)?)?)
}

/// Drops a lab.
#[wasm_bindgen(js_name = labFree)]
pub fn lab_free(h: JsValue) -> JsResult<()> {
    Ok(free(&LABS, &h)?)
}

/// Runs `steps` steps (drive, kidnap when due, weight, resample), at most
/// `labMaxStepsPerCall`.
#[wasm_bindgen(js_name = labStep)]
pub fn lab_step(h: JsValue, steps: JsValue) -> JsResult<()> {
    let steps = js::number("steps", &steps)?;
    Ok(with(&LABS, &h, |vm| vm.step(steps))?)
}

/// The most steps one `labStep` runs with this lab's particles (the page slices more).
#[wasm_bindgen(js_name = labMaxStepsPerCall)]
pub fn lab_max_steps_per_call(h: JsValue) -> JsResult<f64> {
    Ok(with(&LABS, &h, |vm| Ok(vm.max_steps_per_call() as f64))?)
}

/// Back to step 0 with the same seed, keeping kappa.
#[wasm_bindgen(js_name = labReset)]
pub fn lab_reset(h: JsValue) -> JsResult<()> {
    Ok(with(&LABS, &h, |vm| {
        vm.reset();
        Ok(())
    })?)
}

/// Sets kappa (0.1-5) from the next step on.
#[wasm_bindgen(js_name = labSetKappa)]
pub fn lab_set_kappa(h: JsValue, kappa: JsValue) -> JsResult<()> {
    let kappa = js::number("kappa", &kappa)?;
    Ok(with(&LABS, &h, |vm| vm.set_kappa(kappa))?)
}

/// The tiles' numbers.
#[wasm_bindgen(js_name = labSnapshot)]
pub fn lab_snapshot(h: JsValue) -> JsResult<JsValue> {
    let snap = with(&LABS, &h, |vm| Ok(vm.snapshot()))?;
    to_js(&snap)
}

/// Draws the map with the particles (alone: a slow device redraws the ESS history less
/// often than the map).
#[wasm_bindgen(js_name = labDrawMap)]
pub fn lab_draw_map(h: JsValue, canvas: JsValue, dpr: JsValue, dark: JsValue) -> JsResult<()> {
    let canvas = canvas_arg("map canvas", &canvas)?;
    let (dpr, dark) = draw_args(&dpr, &dark)?;
    Ok(with(&LABS, &h, |vm| {
        draw::tempering_map(vm, draw::on_canvas(&canvas), dpr, dark)
    })?)
}

/// Draws the ESS history (alone).
#[wasm_bindgen(js_name = labDrawEss)]
pub fn lab_draw_ess(h: JsValue, canvas: JsValue, dpr: JsValue, dark: JsValue) -> JsResult<()> {
    let canvas = canvas_arg("ESS canvas", &canvas)?;
    let (dpr, dark) = draw_args(&dpr, &dark)?;
    Ok(with(&LABS, &h, |vm| {
        draw::tempering_ess(vm, draw::on_canvas(&canvas), dpr, dark)
    })?)
}

/// One of the lab's plots (`"map"` or `"ess"`) as an SVG document (see `trainerSvg`).
#[wasm_bindgen(js_name = labSvg)]
pub fn lab_svg(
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
    Ok(with(&LABS, &h, |vm| {
        svg_document(&args, |target, dpr, dark| match panel.as_str() {
            "map" => draw::tempering_map(vm, target, dpr, dark),
            "ess" => draw::tempering_ess(vm, target, dpr, dark),
            other => Err(unknown_panel(other, "map, ess")),
        })
    })?)
}

/// The plot names of this file's kinds, for `clinic_view`'s message.
pub(super) fn unknown(name: &str, valid: &str) -> WidgetError {
    unknown_panel(name, valid)
}
