//! The clinic's whole JSON report (feature `report-json`), for the native-versus-wasm32
//! determinism check: only the Node build of that check (build.sh) has it; the page's
//! modules leave it out to stay small.

use inloop_lab::clinic::ClinicConfig;
use inloop_lab::clinic_report_json;
use wasm_bindgen::prelude::*;

use super::JsResult;
use crate::error::{check_seed, WidgetResult};
use crate::js;

/// The clinic example's `--json` report for `seed`, with the example's default
/// 20 robustness seeds: byte-identical to the native run (the determinism check).
#[wasm_bindgen]
pub fn clinic_json(seed: JsValue) -> JsResult<String> {
    Ok(report_json(js::number("seed", &seed)?, 20.0)?)
}

/// [`clinic_json`] with a chosen number of robustness seeds.
#[wasm_bindgen(js_name = clinicJsonSeeds)]
pub fn clinic_json_seeds(seed: JsValue, extra_seeds: JsValue) -> JsResult<String> {
    let seed = js::number("seed", &seed)?;
    Ok(report_json(seed, js::number("extra seeds", &extra_seeds)?)?)
}

/// The clinic example's `--json` report for `seed`, computed here (for the
/// native-versus-wasm32 determinism check): the same call, so the same bytes.
fn report_json(seed: f64, extra_seeds: f64) -> WidgetResult<String> {
    let seed = check_seed(seed)?;
    let extra = crate::error::check_count("extra seeds", extra_seeds, 0, 1000)?;
    Ok(clinic_report_json(
        &ClinicConfig::book().with_seed(seed),
        extra,
    )?)
}
