//! The Tempering Lab's handles; `web/lib/handles.mjs` wraps them as the class
//! `TemperingLab`.

use wasm_bindgen::prelude::*;

use super::{canvas_arg, draw_args, svg_args, svg_document, unknown_panel};
use crate::draw;
use crate::handles::{to_js, JsResult};
use crate::js;
use crate::registry::{free, insert, with, Registry};
use crate::tempering::{TemperingPreset, TemperingVm};

thread_local! {
    static TEMPERINGS: Registry<TemperingVm> = const { Registry::new("TemperingLab") };
}

/// A Tempering Lab (F3: MCL with p(z|x)^kappa on a kidnapped robot) from a preset object
/// (`{seed, nParticles, kappa}`; every field optional); its handle.
#[wasm_bindgen(js_name = temperingNew)]
pub fn tempering_new(config: JsValue) -> JsResult<f64> {
    let config = TemperingPreset::from_value(js::config("tempering config", &config)?)?;
    Ok(insert(&TEMPERINGS, TemperingVm::new(config)?)?)
}

/// Drops a Tempering Lab.
#[wasm_bindgen(js_name = temperingFree)]
pub fn tempering_free(h: JsValue) -> JsResult<()> {
    Ok(free(&TEMPERINGS, &h)?)
}

/// Runs `steps` steps (drive, kidnap when due, weight, resample), at most
/// `temperingMaxStepsPerCall`.
#[wasm_bindgen(js_name = temperingStep)]
pub fn tempering_step(h: JsValue, steps: JsValue) -> JsResult<()> {
    let steps = js::number("steps", &steps)?;
    Ok(with(&TEMPERINGS, &h, |vm| vm.step(steps))?)
}

/// The most steps one `temperingStep` runs with this Tempering Lab's particles (the page
/// slices more).
#[wasm_bindgen(js_name = temperingMaxStepsPerCall)]
pub fn tempering_max_steps_per_call(h: JsValue) -> JsResult<f64> {
    Ok(with(&TEMPERINGS, &h, |vm| {
        Ok(vm.max_steps_per_call() as f64)
    })?)
}

/// Back to step 0 with the same seed, keeping kappa.
#[wasm_bindgen(js_name = temperingReset)]
pub fn tempering_reset(h: JsValue) -> JsResult<()> {
    Ok(with(&TEMPERINGS, &h, |vm| {
        vm.reset();
        Ok(())
    })?)
}

/// Sets kappa (0.1-5) from the next step on.
#[wasm_bindgen(js_name = temperingSetKappa)]
pub fn tempering_set_kappa(h: JsValue, kappa: JsValue) -> JsResult<()> {
    let kappa = js::number("kappa", &kappa)?;
    Ok(with(&TEMPERINGS, &h, |vm| vm.set_kappa(kappa))?)
}

/// The tiles' numbers.
#[wasm_bindgen(js_name = temperingSnapshot)]
pub fn tempering_snapshot(h: JsValue) -> JsResult<JsValue> {
    let snap = with(&TEMPERINGS, &h, |vm| Ok(vm.snapshot()))?;
    to_js(&snap)
}

/// Draws the map with the particles (alone: a slow device redraws the ESS history less
/// often than the map).
#[wasm_bindgen(js_name = temperingDrawMap)]
pub fn tempering_draw_map(
    h: JsValue,
    canvas: JsValue,
    dpr: JsValue,
    dark: JsValue,
) -> JsResult<()> {
    let canvas = canvas_arg("map canvas", &canvas)?;
    let (dpr, dark) = draw_args(&dpr, &dark)?;
    Ok(with(&TEMPERINGS, &h, |vm| {
        draw::tempering_map(vm, draw::on_canvas(&canvas), dpr, dark)
    })?)
}

/// Draws the ESS history (alone).
#[wasm_bindgen(js_name = temperingDrawEss)]
pub fn tempering_draw_ess(
    h: JsValue,
    canvas: JsValue,
    dpr: JsValue,
    dark: JsValue,
) -> JsResult<()> {
    let canvas = canvas_arg("ESS canvas", &canvas)?;
    let (dpr, dark) = draw_args(&dpr, &dark)?;
    Ok(with(&TEMPERINGS, &h, |vm| {
        draw::tempering_ess(vm, draw::on_canvas(&canvas), dpr, dark)
    })?)
}

/// One of the Tempering Lab's plots (`"map"` or `"ess"`) as an SVG document (see
/// `trainerSvg`).
#[wasm_bindgen(js_name = temperingSvg)]
pub fn tempering_svg(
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
    Ok(with(&TEMPERINGS, &h, |vm| {
        svg_document(&args, |target, dpr, dark| match panel.as_str() {
            "map" => draw::tempering_map(vm, target, dpr, dark),
            "ess" => draw::tempering_ess(vm, target, dpr, dark),
            other => Err(unknown_panel(other, "map, ess")),
        })
    })?)
}
