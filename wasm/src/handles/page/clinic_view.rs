//! The Clinic's drawing on the page (feature `page`): a view paints the pictures the
//! Clinic's worker sends (`crate::picture`), so the page's module holds all the plotting and
//! the worker's module none. `web/lib/handles.mjs` wraps it as the class `ClinicView`.

use wasm_bindgen::prelude::*;

use super::{canvas_arg, draw_args, svg_args, svg_document, unknown_panel};
use crate::draw;
use crate::error::WidgetError;
use crate::handles::JsResult;
use crate::js;
use crate::limits::MAX_PICTURE_VALUES;
use crate::picture::ClinicViewVm;
use crate::registry::{free, insert, with, Registry};

thread_local! {
    static VIEWS: Registry<ClinicViewVm> = const { Registry::new("ClinicView") };
}

/// A view with nothing to draw until a geometry and a picture have arrived; its handle.
#[wasm_bindgen(js_name = clinicViewNew)]
pub fn clinic_view_new() -> JsResult<f64> {
    Ok(insert(&VIEWS, ClinicViewVm::new())?)
}

/// Drops a view.
#[wasm_bindgen(js_name = clinicViewFree)]
pub fn clinic_view_free(h: JsValue) -> JsResult<()> {
    Ok(free(&VIEWS, &h)?)
}

/// A new seed's clouds (a worker `Clinic`'s `geometry()`, a Float64Array).
#[wasm_bindgen(js_name = clinicViewSetGeometry)]
pub fn clinic_view_set_geometry(h: JsValue, geometry: JsValue) -> JsResult<()> {
    let data = js::f64_array("geometry", &geometry, MAX_PICTURE_VALUES)?;
    Ok(with(&VIEWS, &h, |vm| vm.set_geometry(&data))?)
}

/// The model now shown (a worker `Clinic`'s `picture()`, a Float64Array).
#[wasm_bindgen(js_name = clinicViewShow)]
pub fn clinic_view_show(h: JsValue, picture: JsValue) -> JsResult<()> {
    let data = js::f64_array("picture", &picture, MAX_PICTURE_VALUES)?;
    Ok(with(&VIEWS, &h, |vm| vm.show(&data))?)
}

/// Whether a geometry and a picture have arrived.
#[wasm_bindgen(js_name = clinicViewReady)]
pub fn clinic_view_ready(h: JsValue) -> JsResult<bool> {
    Ok(with(&VIEWS, &h, |vm| Ok(vm.ready().is_some()))?)
}

/// Which drawing of the Clinic.
#[derive(Clone, Copy)]
enum Chart {
    Reliability,
    Pit,
    Before,
    After,
}

fn draw_chart(
    chart: Chart,
    h: JsValue,
    canvas: JsValue,
    dpr: JsValue,
    dark: JsValue,
) -> JsResult<()> {
    let what = match chart {
        Chart::Reliability => "reliability canvas",
        Chart::Pit => "PIT canvas",
        Chart::Before => "before-update canvas",
        Chart::After => "after-update canvas",
    };
    let canvas = canvas_arg(what, &canvas)?;
    let (dpr, dark) = draw_args(&dpr, &dark)?;
    Ok(with(&VIEWS, &h, |vm| {
        let (geometry, picture) = vm
            .ready()
            .ok_or_else(|| WidgetError::new("the clinic has nothing to draw yet"))?;
        match chart {
            Chart::Reliability => {
                draw::clinic_reliability(picture, draw::on_canvas(&canvas), dpr, dark)
            }
            Chart::Pit => draw::clinic_pit(picture, draw::on_canvas(&canvas), dpr, dark),
            Chart::Before => {
                draw::clinic_map_before(vm.map(), geometry, draw::on_canvas(&canvas), dpr, dark)
            }
            Chart::After => draw::clinic_map_after(
                vm.map(),
                geometry,
                picture,
                draw::on_canvas(&canvas),
                dpr,
                dark,
            ),
        }
    })?)
}

/// One of the Clinic's plots (`"reliability"`, `"pit"`, `"before"` or `"after"`) as an SVG
/// document drawn by the same code as its canvas (see `trainerSvg`).
#[wasm_bindgen(js_name = clinicViewSvg)]
pub fn clinic_view_svg(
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
    Ok(with(&VIEWS, &h, |vm| {
        let (geometry, picture) = vm
            .ready()
            .ok_or_else(|| WidgetError::new("the clinic has nothing to draw yet"))?;
        svg_document(&args, |target, dpr, dark| match panel.as_str() {
            "reliability" => draw::clinic_reliability(picture, target, dpr, dark),
            "pit" => draw::clinic_pit(picture, target, dpr, dark),
            "before" => draw::clinic_map_before(vm.map(), geometry, target, dpr, dark),
            "after" => draw::clinic_map_after(vm.map(), geometry, picture, target, dpr, dark),
            other => Err(unknown_panel(other, "reliability, pit, before, after")),
        })
    })?)
}

/// Draws the reliability diagram of the model shown.
#[wasm_bindgen(js_name = clinicViewDrawReliability)]
pub fn clinic_view_draw_reliability(
    h: JsValue,
    canvas: JsValue,
    dpr: JsValue,
    dark: JsValue,
) -> JsResult<()> {
    draw_chart(Chart::Reliability, h, canvas, dpr, dark)
}

/// Draws the PIT histogram of the model shown.
#[wasm_bindgen(js_name = clinicViewDrawPit)]
pub fn clinic_view_draw_pit(
    h: JsValue,
    canvas: JsValue,
    dpr: JsValue,
    dark: JsValue,
) -> JsResult<()> {
    draw_chart(Chart::Pit, h, canvas, dpr, dark)
}

/// Draws the clouds before the update (they change only with the seed).
#[wasm_bindgen(js_name = clinicViewDrawBefore)]
pub fn clinic_view_draw_before(
    h: JsValue,
    canvas: JsValue,
    dpr: JsValue,
    dark: JsValue,
) -> JsResult<()> {
    draw_chart(Chart::Before, h, canvas, dpr, dark)
}

/// Draws the clouds after one update with the model shown.
#[wasm_bindgen(js_name = clinicViewDrawAfter)]
pub fn clinic_view_draw_after(
    h: JsValue,
    canvas: JsValue,
    dpr: JsValue,
    dark: JsValue,
) -> JsResult<()> {
    draw_chart(Chart::After, h, canvas, dpr, dark)
}
