//! A graded row's drawing on the page: the grade's Worker sends the report's numbers and the
//! page draws them here, so the grade's Worker module carries no drawing.

use wasm_bindgen::prelude::*;

use super::{canvas_arg, draw_args};
use crate::draw;
use crate::grade::GradeRowView;
use crate::js;
use crate::limits::MAX_NAME_CHARS;

/// Draws one graded row of the report as the clinic draws its own: the reliability
/// diagram (`nominal`, `empirical`, 15 each, from the row's `reliability`) and the PIT
/// histogram (`histogram`, its 15 counts). The grade's Worker module carries no
/// drawing. Every argument is checked before drawing.
#[wasm_bindgen(js_name = drawGradeRow)]
#[allow(clippy::too_many_arguments)]
pub fn draw_grade_row(
    label: JsValue,
    ece: JsValue,
    pit_chi2: JsValue,
    n: JsValue,
    nominal: JsValue,
    empirical: JsValue,
    histogram: JsValue,
    reliability: JsValue,
    pit: JsValue,
    dpr: JsValue,
    dark: JsValue,
) -> Result<(), JsError> {
    let bins = 4 * inloop_core::N_BINS;
    let label = js::string("label", &label, MAX_NAME_CHARS)?;
    let nominal = js::f64_array("nominal", &nominal, bins)?;
    let empirical = js::f64_array("empirical", &empirical, bins)?;
    let histogram = js::f64_array("histogram", &histogram, bins)?;
    let row = GradeRowView {
        label: &label,
        ece: js::number("ece", &ece)?,
        pit_chi2: js::number("pit_chi2", &pit_chi2)?,
        n: js::number("n", &n)?,
        nominal: &nominal,
        empirical: &empirical,
        histogram: &histogram,
    };
    let snap = row.snapshot()?;
    let reliability = canvas_arg("reliability canvas", &reliability)?;
    let pit = canvas_arg("PIT canvas", &pit)?;
    let (dpr, dark) = draw_args(&dpr, &dark)?;
    draw::clinic_reliability(&snap, draw::on_canvas(&reliability), dpr, dark)?;
    Ok(draw::clinic_pit(&snap, draw::on_canvas(&pit), dpr, dark)?)
}
