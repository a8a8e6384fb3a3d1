//! The Clinic's drawing on the page (feature `page`): `ClinicView` paints the pictures the
//! Clinic's worker sends (`crate::picture`), so the page's module holds all the plotting and
//! the worker's module none.

use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use super::{check_dpr, to_js};
use crate::draw;
use crate::picture::{ClinicGeometry, ClinicPicture, ClinicViewVm};

/// The Clinic's drawing on the page, fed by a `Clinic` that lives in a Web Worker (the
/// `clinic` module): the worker sends its `geometry()` once per seed and a `picture()` for
/// every model shown.
#[wasm_bindgen]
pub struct ClinicView {
    vm: ClinicViewVm,
}

#[wasm_bindgen]
impl ClinicView {
    /// Nothing to draw until a geometry and a picture have arrived.
    #[wasm_bindgen(constructor)]
    pub fn new() -> ClinicView {
        ClinicView {
            vm: ClinicViewVm::new(),
        }
    }

    /// A new seed's clouds (a worker `Clinic`'s `geometry()`).
    #[wasm_bindgen(js_name = setGeometry)]
    pub fn set_geometry(&mut self, geometry: &[f64]) -> Result<(), JsError> {
        Ok(self.vm.set_geometry(geometry)?)
    }

    /// The model now shown (a worker `Clinic`'s `picture()`).
    pub fn show(&mut self, picture: &[f64]) -> Result<(), JsError> {
        Ok(self.vm.show(picture)?)
    }

    /// Every row of the clinic table in its order: `{id, label, short_label}` (the
    /// buttons the page builds before its worker has a scene).
    pub fn rows() -> Result<JsValue, JsError> {
        to_js(&crate::clinic::row_names())
    }

    /// Whether a geometry and a picture have arrived.
    pub fn ready(&self) -> bool {
        self.vm.ready().is_some()
    }

    /// Draws the reliability diagram of the model shown.
    #[wasm_bindgen(js_name = drawReliability)]
    pub fn draw_reliability(
        &self,
        canvas: &HtmlCanvasElement,
        dpr: f64,
        dark: bool,
    ) -> Result<(), JsError> {
        let (_, picture) = self.contents()?;
        Ok(draw::clinic_reliability(
            picture,
            canvas,
            check_dpr(dpr)?,
            dark,
        )?)
    }

    /// Draws the PIT histogram of the model shown.
    #[wasm_bindgen(js_name = drawPit)]
    pub fn draw_pit(
        &self,
        canvas: &HtmlCanvasElement,
        dpr: f64,
        dark: bool,
    ) -> Result<(), JsError> {
        let (_, picture) = self.contents()?;
        Ok(draw::clinic_pit(picture, canvas, check_dpr(dpr)?, dark)?)
    }

    /// Draws the clouds before the update (they change only with the seed).
    #[wasm_bindgen(js_name = drawBefore)]
    pub fn draw_before(
        &self,
        canvas: &HtmlCanvasElement,
        dpr: f64,
        dark: bool,
    ) -> Result<(), JsError> {
        let (geometry, _) = self.contents()?;
        Ok(draw::clinic_map_before(
            self.vm.map(),
            geometry,
            canvas,
            check_dpr(dpr)?,
            dark,
        )?)
    }

    /// Draws the clouds after one update with the model shown.
    #[wasm_bindgen(js_name = drawAfter)]
    pub fn draw_after(
        &self,
        canvas: &HtmlCanvasElement,
        dpr: f64,
        dark: bool,
    ) -> Result<(), JsError> {
        let (geometry, picture) = self.contents()?;
        Ok(draw::clinic_map_after(
            self.vm.map(),
            geometry,
            picture,
            canvas,
            check_dpr(dpr)?,
            dark,
        )?)
    }
}

impl ClinicView {
    fn contents(&self) -> Result<(&ClinicGeometry, &ClinicPicture), JsError> {
        self.vm
            .ready()
            .ok_or_else(|| JsError::new("the clinic has nothing to draw yet"))
    }
}

impl Default for ClinicView {
    fn default() -> ClinicView {
        ClinicView::new()
    }
}
