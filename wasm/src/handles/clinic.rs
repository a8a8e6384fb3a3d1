//! The Clinic's handles in its worker's module (feature `clinic`): its state and
//! computation (which the Clinic's Web Worker holds) and its robustness seeds. Its drawing
//! is the page module's (`clinic_view.rs`), so this module carries no drawing code.
//! `web/lib/handles.mjs` wraps them as the classes `Clinic` and `SeedSpread`.

use wasm_bindgen::prelude::*;

use super::{to_js, JsResult};
use crate::clinic::{ClinicVm, SeedSpreadVm};
use crate::js;
use crate::limits::{MAX_NAME_CHARS, MAX_WEIGHTS_BYTES};
use crate::registry::{free, insert, with, Registry};
use crate::weights::parse_weights;

/// The kinds of object this module's handles make (each table's name), which `liveHandles`
/// reports even when none is alive.
pub(crate) const KINDS: &[&str] = &["Clinic", "SeedSpread"];

thread_local! {
    static CLINICS: Registry<ClinicVm> = const { Registry::new("Clinic") };
    static SPREADS: Registry<SeedSpreadVm> = const { Registry::new("SeedSpread") };
}

/// The Calibration Clinic for `seed`: builds the scene (readings and ray casts: the slow
/// part) and shows the hand-tuned family at `sigma_hit` metres; its handle.
#[wasm_bindgen(js_name = clinicNew)]
pub fn clinic_new(seed: JsValue, sigma_hit: JsValue) -> JsResult<f64> {
    let seed = js::number("seed", &seed)?;
    let sigma_hit = js::number("sigma_hit", &sigma_hit)?;
    Ok(insert(&CLINICS, ClinicVm::new(seed, sigma_hit)?)?)
}

/// Drops a clinic.
#[wasm_bindgen(js_name = clinicFree)]
pub fn clinic_free(h: JsValue) -> JsResult<()> {
    Ok(free(&CLINICS, &h)?)
}

/// Re-scores the hand-tuned family at a new claimed width (metres, 0.01-0.30).
#[wasm_bindgen(js_name = clinicSetSigmaHit)]
pub fn clinic_set_sigma_hit(h: JsValue, sigma_hit: JsValue) -> JsResult<()> {
    let sigma_hit = js::number("sigma_hit", &sigma_hit)?;
    Ok(with(&CLINICS, &h, |vm| vm.set_sigma_hit(sigma_hit))?)
}

/// Computes every row of the table (EM and the fits), once.
#[wasm_bindgen(js_name = clinicComputeTable)]
pub fn clinic_compute_table(h: JsValue) -> JsResult<()> {
    Ok(with(&CLINICS, &h, |vm| vm.compute_table())?)
}

/// Shows one table row by id (`hand_tuned`, `em`, `best_nll_width`, `temperature_nll`,
/// `temperature_ece`, `learned`, `learned_temperature`, `true_sensor`).
#[wasm_bindgen(js_name = clinicLoadRow)]
pub fn clinic_load_row(h: JsValue, id: JsValue) -> JsResult<()> {
    let id = js::id("row id", &id)?;
    Ok(with(&CLINICS, &h, |vm| vm.load_row(&id))?)
}

/// Shows a learned model from a weights file's text (`inloop-train export`'s output),
/// `name` labelling the messages. The file is read by a bounded reader (size, depth,
/// parameter count and width checked before allocating); a malformed file is an error
/// naming the fault, and leaves the model shown as it was.
#[wasm_bindgen(js_name = clinicLoadWeights)]
pub fn clinic_load_weights(h: JsValue, text: JsValue, name: JsValue) -> JsResult<()> {
    let name = if name.is_undefined() {
        "weights file".to_string()
    } else {
        js::string("weights file name", &name, MAX_NAME_CHARS)?
    };
    let text = js::string(
        &format!("{} (weights text)", crate::error::clip(&name)),
        &text,
        MAX_WEIGHTS_BYTES,
    )?;
    let file = parse_weights(&text, &name)?;
    drop(text);
    Ok(with(&CLINICS, &h, |vm| vm.load_weights(&file))?)
}

/// A baked model (`"clinic"` or `"range"`) as a weights file's text, for download.
#[wasm_bindgen(js_name = clinicBakedWeights)]
pub fn clinic_baked_weights(which: JsValue) -> JsResult<String> {
    let which = js::id("baked model", &which)?;
    Ok(crate::weights::baked(&which)?)
}

/// The tiles' and plots' numbers for what is on show.
#[wasm_bindgen(js_name = clinicSnapshot)]
pub fn clinic_snapshot(h: JsValue) -> JsResult<JsValue> {
    let snap = with(&CLINICS, &h, |vm| Ok(vm.snapshot()))?;
    to_js(&snap)
}

/// The table's rows (empty until `clinicComputeTable`).
#[wasm_bindgen(js_name = clinicTable)]
pub fn clinic_table(h: JsValue) -> JsResult<JsValue> {
    let table = with(&CLINICS, &h, |vm| Ok(vm.table()))?;
    to_js(&table)
}

/// Every claim of the register on this seed: `{id, line, text, reading, book, ours,
/// pass}` (computes the table first if needed).
#[wasm_bindgen(js_name = clinicClaims)]
pub fn clinic_claims(h: JsValue) -> JsResult<JsValue> {
    let claims = with(&CLINICS, &h, |vm| {
        vm.compute_table()?;
        vm.claims()
    })?;
    to_js(&claims)
}

/// Every row's 95% bootstrap intervals of ECE, PIT chi2 and NLL on this seed:
/// `{level, resamples, rows: [{id, ece, pit_chi2, nll}]}`, each `[lo, hi]`.
#[wasm_bindgen(js_name = clinicIntervals)]
pub fn clinic_intervals(h: JsValue) -> JsResult<JsValue> {
    let intervals = with(&CLINICS, &h, |vm| {
        vm.compute_table()?;
        vm.intervals()
    })?;
    to_js(&intervals)
}

/// Exercise 5: the NLL-optimal and the ECE-optimal widths with their tiles.
#[wasm_bindgen(js_name = clinicOptima)]
pub fn clinic_optima(h: JsValue) -> JsResult<JsValue> {
    let optima = with(&CLINICS, &h, |vm| {
        vm.compute_table()?;
        vm.optima()
    })?;
    to_js(&optima)
}

/// The clouds of this seed, packed for the page's `ClinicView` (`setGeometry`).
#[wasm_bindgen(js_name = clinicGeometry)]
pub fn clinic_geometry(h: JsValue) -> JsResult<Vec<f64>> {
    Ok(with(&CLINICS, &h, |vm| Ok(vm.geometry().to_flat()))?)
}

/// What is on show, packed for the page's `ClinicView` (`show`).
#[wasm_bindgen(js_name = clinicPicture)]
pub fn clinic_picture(h: JsValue) -> JsResult<Vec<f64>> {
    Ok(with(&CLINICS, &h, |vm| Ok(vm.picture()?.to_flat()))?)
}

/// The clinic over the robustness seeds 1 to `n`, none run yet; its handle. One seed runs
/// per `spreadRunNext` call (a Web Worker runs it and reports the progress).
#[wasm_bindgen(js_name = spreadNew)]
pub fn spread_new(n: JsValue) -> JsResult<f64> {
    let n = js::number("robustness seeds", &n)?;
    Ok(insert(&SPREADS, SeedSpreadVm::new(n)?)?)
}

/// Drops a spread.
#[wasm_bindgen(js_name = spreadFree)]
pub fn spread_free(h: JsValue) -> JsResult<()> {
    Ok(free(&SPREADS, &h)?)
}

/// Runs the next seed's clinic; returns the seeds done.
#[wasm_bindgen(js_name = spreadRunNext)]
pub fn spread_run_next(h: JsValue) -> JsResult<f64> {
    Ok(with(&SPREADS, &h, |vm| Ok(vm.run_next()? as f64))?)
}

/// Seeds in the set.
#[wasm_bindgen(js_name = spreadTotal)]
pub fn spread_total(h: JsValue) -> JsResult<f64> {
    Ok(with(&SPREADS, &h, |vm| Ok(vm.total() as f64))?)
}

/// Seeds run so far.
#[wasm_bindgen(js_name = spreadDone)]
pub fn spread_done(h: JsValue) -> JsResult<f64> {
    Ok(with(&SPREADS, &h, |vm| Ok(vm.done() as f64))?)
}

/// `{seeds, rows: [{id, columns, cells: [{mean, sd, median}]}], claims: [{id, spread,
/// holds}]}`, once every seed has run.
#[wasm_bindgen(js_name = spreadView)]
pub fn spread_view(h: JsValue) -> JsResult<JsValue> {
    let view = with(&SPREADS, &h, |vm| vm.view())?;
    to_js(&view)
}
