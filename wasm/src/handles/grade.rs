//! The grade's handles (feature `grade`, the grade Worker's module `web/pkg-grade`, loaded
//! when a grade starts): a [`GradeVm`] per grader. `web/lib/handles.mjs` wraps them as the
//! class `Grader`.

use inloop_lab::grade::{FileKind, GradeStep};
use wasm_bindgen::prelude::*;

use super::to_js;
use crate::error::WidgetResult;
use crate::grade::{GradeOptions, GradeVm, JsBeamParams};
use crate::js;
use crate::limits::MAX_NAME_CHARS;
use crate::registry::{free, insert, with, Registry};

/// The kinds of object this module's handles make (each table's name), which `liveHandles`
/// reports even when none is alive.
pub(crate) const KINDS: &[&str] = &["Grader"];

thread_local! {
    static GRADERS: Registry<GradeVm> =
        const { Registry::new("Grader") };
}

/// A file name argument (a label in messages and reports).
fn name_arg(what: &str, value: &JsValue) -> WidgetResult<String> {
    js::string(what, value, MAX_NAME_CHARS)
}

/// A grader with no files yet and nav2's defaults as the model ; its handle. `web/lib/handles.mjs` wraps it as `Grader`.
#[wasm_bindgen(js_name = graderNew)]
pub fn grader_new() -> Result<f64, JsError> {
    Ok(insert(&GRADERS, GradeVm::new()?)?)
}

/// Drops a grader.
#[wasm_bindgen(js_name = graderFree)]
pub fn grader_free(h: JsValue) -> Result<(), JsError> {
    Ok(free(&GRADERS, &h)?)
}

/// Refuses a file larger than its kind's limit (`"yaml"`, `"pgm"`, `"log"`), before reading it.
#[wasm_bindgen(js_name = graderCheckSize)]
pub fn grader_check_size(name: JsValue, kind: JsValue, size: JsValue) -> Result<(), JsError> {
    let name = name_arg("file name", &name)?;
    let kind = js::id("file kind", &kind)?;
    let size = js::number("file size", &size)?;
    Ok(GradeVm::check_size(&name, &kind, size)?)
}

/// Reads the map (YAML text, image bytes).
#[wasm_bindgen(js_name = graderSetMap)]
pub fn grader_set_map(
    h: JsValue,
    yaml: JsValue,
    yaml_name: JsValue,
    pgm: JsValue,
    pgm_name: JsValue,
) -> Result<(), JsError> {
    let yaml_name = name_arg("map YAML name", &yaml_name)?;
    let pgm_name = name_arg("map image name", &pgm_name)?;
    let yaml = js::string("map YAML", &yaml, FileKind::Yaml.max_bytes() as usize)?;
    let pgm = js::u8_array("map image", &pgm, FileKind::Pgm.max_bytes() as usize)?;
    Ok(with(&GRADERS, &h, |vm| {
        vm.set_map(&yaml, &yaml_name, &pgm, &pgm_name)
    })?)
}

/// The model from an AMCL parameter file or a model file.
#[wasm_bindgen(js_name = graderSetModelFile)]
pub fn grader_set_model_file(h: JsValue, text: JsValue, name: JsValue) -> Result<(), JsError> {
    let name = name_arg("model file name", &name)?;
    let text = js::string("model file", &text, FileKind::Yaml.max_bytes() as usize)?;
    Ok(with(&GRADERS, &h, |vm| vm.set_model_file(&text, &name))?)
}

/// The model: the hand-tuned family at `sigma_hit` metres.
#[wasm_bindgen(js_name = graderSetHandTuned)]
pub fn grader_set_hand_tuned(h: JsValue, sigma_hit: JsValue) -> Result<(), JsError> {
    let sigma_hit = js::number("sigma_hit", &sigma_hit)?;
    Ok(with(&GRADERS, &h, |vm| vm.set_hand_tuned(sigma_hit))?)
}

/// The model: a typed beam model `{z_hit, z_short, z_max, z_rand, sigma_hit, lambda_short}`.
#[wasm_bindgen(js_name = graderSetBeam)]
pub fn grader_set_beam(h: JsValue, params: JsValue) -> Result<(), JsError> {
    let params = JsBeamParams::from_value(js::config("typed beam model", &params)?)?;
    Ok(with(&GRADERS, &h, |vm| vm.set_beam(params))?)
}

/// Starts a scan log of `size` bytes.
#[wasm_bindgen(js_name = graderBeginScans)]
pub fn grader_begin_scans(h: JsValue, name: JsValue, size: JsValue) -> Result<(), JsError> {
    let name = name_arg("log name", &name)?;
    let size = js::number("log size", &size)?;
    Ok(with(&GRADERS, &h, |vm| vm.begin_scans(&name, size))?)
}

/// Starts a pair file of `size` bytes; `max_range` metres, or NaN (or undefined) when the
/// file states it.
#[wasm_bindgen(js_name = graderBeginPairs)]
pub fn grader_begin_pairs(
    h: JsValue,
    name: JsValue,
    size: JsValue,
    max_range: JsValue,
) -> Result<(), JsError> {
    let name = name_arg("log name", &name)?;
    let size = js::number("log size", &size)?;
    let max_range = if max_range.is_undefined() || max_range.is_null() {
        None
    } else {
        Some(js::number("max_range", &max_range)?).filter(|m| !m.is_nan())
    };
    Ok(with(&GRADERS, &h, |vm| {
        vm.begin_pairs(&name, size, max_range)
    })?)
}

/// The score a grade with `options` uses (`"nav2"` or `"chapter10"`), once the log's first
/// pass has finished: `"nav2"` asks for the nav2 pass before the grade.
#[wasm_bindgen(js_name = graderScore)]
pub fn grader_score(h: JsValue, options: JsValue) -> Result<String, JsError> {
    let options = GradeOptions::from_value(js::config("grade options", &options)?)?;
    let asked = options.score()?;
    let score = with(&GRADERS, &h, |vm| vm.score(asked))?;
    Ok(score.id().into())
}

/// Starts the scan log's nav2 pass (the same file again, `size` bytes), after its first.
#[wasm_bindgen(js_name = graderBeginNav2Scans)]
pub fn grader_begin_nav2_scans(h: JsValue, name: JsValue, size: JsValue) -> Result<(), JsError> {
    let name = name_arg("log name", &name)?;
    let size = js::number("log size", &size)?;
    Ok(with(&GRADERS, &h, |vm| vm.begin_nav2_scans(&name, size))?)
}

/// Feeds a slice of the log (a Uint8Array); returns `{bytes, rows}` read so far.
#[wasm_bindgen(js_name = graderPush)]
pub fn grader_push(h: JsValue, bytes: JsValue) -> Result<JsValue, JsError> {
    let bytes = js::u8_array("log slice", &bytes, crate::limits::MAX_PUSH_BYTES)?;
    let p = with(&GRADERS, &h, |vm| vm.push(&bytes))?;
    to_js(&p)
}

/// Ends the log.
#[wasm_bindgen(js_name = graderFinish)]
pub fn grader_finish(h: JsValue) -> Result<(), JsError> {
    Ok(with(&GRADERS, &h, |vm| vm.finish())?)
}

/// Grades; `progress(step, steps, text)` is called as each step starts (an exception it
/// throws is caught and ignored; a call back into this grader meanwhile is refused as
/// busy). Returns `{score, report_json, report_markdown, amcl_yaml, model_json,
/// readings_csv}` (the last two as the score writes them, else undefined).
#[wasm_bindgen(js_name = graderGrade)]
pub fn grader_grade(h: JsValue, options: JsValue, progress: JsValue) -> Result<JsValue, JsError> {
    let options = GradeOptions::from_value(js::config("grade options", &options)?)?;
    let config = options.config()?;
    let score = options.score()?;
    let progress = if progress.is_undefined() {
        None
    } else {
        Some(js::function("progress", &progress)?)
    };
    let out = with(&GRADERS, &h, |vm| {
        let mut report = |step: GradeStep| {
            if let Some(progress) = &progress {
                // Declared `catch` by js-sys: a failing callback must not stop the grade.
                let _ = progress.call3(
                    &JsValue::NULL,
                    &JsValue::from(step.index() as f64),
                    &JsValue::from(GradeStep::ALL.len() as f64),
                    &JsValue::from_str(step.describe()),
                );
            }
        };
        vm.grade(&config, score, &mut report)
    })?;
    to_js(&out)
}
