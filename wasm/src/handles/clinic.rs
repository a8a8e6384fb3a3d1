//! The Clinic's handles in its worker's module (feature `clinic`): its state and
//! computation (`Clinic`, which the Clinic's Web Worker holds) and its robustness seeds
//! (`SeedSpread`). Its drawing is the page module's `ClinicView` (`clinic_view.rs`), so
//! this module carries no drawing code.

use wasm_bindgen::prelude::*;

use super::{string_arg, to_js};
#[cfg(feature = "report-json")]
use crate::clinic::report_json;
use crate::clinic::{ClinicVm, SeedSpreadVm};
use crate::weights::JsonWeights;

/// The Calibration Clinic: the opening slider and the clinic table.
#[wasm_bindgen]
pub struct Clinic {
    vm: ClinicVm,
}

#[wasm_bindgen]
impl Clinic {
    /// Builds the scene for `seed` (readings and ray casts: the slow part) and shows
    /// the hand-tuned family at `sigma_hit` metres.
    #[wasm_bindgen(constructor)]
    pub fn new(seed: f64, sigma_hit: f64) -> Result<Clinic, JsError> {
        Ok(Clinic {
            vm: ClinicVm::new(seed, sigma_hit)?,
        })
    }

    /// Re-scores the hand-tuned family at a new claimed width (metres, 0.01-0.30).
    #[wasm_bindgen(js_name = setSigmaHit)]
    pub fn set_sigma_hit(&mut self, sigma_hit: f64) -> Result<(), JsError> {
        Ok(self.vm.set_sigma_hit(sigma_hit)?)
    }

    /// Computes every row of the table (EM and the fits), once.
    #[wasm_bindgen(js_name = computeTable)]
    pub fn compute_table(&mut self) -> Result<(), JsError> {
        Ok(self.vm.compute_table()?)
    }

    /// Shows one table row by id (`hand_tuned`, `em`, `best_nll_width`,
    /// `temperature_nll`, `temperature_ece`, `learned`, `learned_temperature`,
    /// `true_sensor`).
    #[wasm_bindgen(js_name = loadRow)]
    pub fn load_row(&mut self, id: JsValue) -> Result<(), JsError> {
        let id = string_arg("row id", &id)?;
        Ok(self.vm.load_row(&id)?)
    }

    /// Every row of the table in its order: `{id, label, short_label}`.
    pub fn rows() -> Result<JsValue, JsError> {
        to_js(&crate::clinic::row_names())
    }

    /// Shows a learned model from a weights file (the object `JSON.parse` makes of
    /// `inloop-train export`'s output). A malformed file is an error naming the fault.
    #[wasm_bindgen(js_name = loadWeights)]
    pub fn load_weights(&mut self, file: JsValue) -> Result<(), JsError> {
        let json: JsonWeights = serde_wasm_bindgen::from_value(file)
            .map_err(|e| JsError::new(&format!("weights file is not valid: {e}")))?;
        let file = json.to_file()?;
        Ok(self.vm.load_weights(&file)?)
    }

    /// A baked model (`"clinic"` or `"range"`) as a weights-file object, for download.
    #[wasm_bindgen(js_name = bakedWeights)]
    pub fn baked_weights(which: JsValue) -> Result<JsValue, JsError> {
        let which = string_arg("baked model", &which)?;
        to_js(&crate::weights::baked(&which)?)
    }

    /// The tiles' and plots' numbers for what is on show.
    pub fn snapshot(&self) -> Result<JsValue, JsError> {
        to_js(&self.vm.snapshot())
    }

    /// The table's rows (empty until `computeTable`).
    pub fn table(&self) -> Result<JsValue, JsError> {
        to_js(&self.vm.table())
    }

    /// Every claim of the register on this seed: `{id, line, text, reading, book, ours,
    /// pass}` (computes the table first if needed).
    pub fn claims(&mut self) -> Result<JsValue, JsError> {
        self.vm.compute_table()?;
        to_js(&self.vm.claims()?)
    }

    /// Every row's 95% bootstrap intervals of ECE, PIT chi2 and NLL on this seed:
    /// `{level, resamples, rows: [{id, ece, pit_chi2, nll}]}`, each `[lo, hi]`.
    pub fn intervals(&mut self) -> Result<JsValue, JsError> {
        self.vm.compute_table()?;
        to_js(&self.vm.intervals()?)
    }

    /// Exercise 5: the NLL-optimal and the ECE-optimal widths with their tiles:
    /// `{nll: {sigma_hit, nll, ece, pit_chi2, ess_percent, posterior_error}, ece: {...}}`.
    pub fn optima(&mut self) -> Result<JsValue, JsError> {
        self.vm.compute_table()?;
        to_js(&self.vm.optima()?)
    }

    /// The clouds of this seed, packed for the page's `ClinicView` (`setGeometry`).
    pub fn geometry(&self) -> Vec<f64> {
        self.vm.geometry().to_flat()
    }

    /// What is on show, packed for the page's `ClinicView` (`show`).
    pub fn picture(&self) -> Result<Vec<f64>, JsError> {
        Ok(self.vm.picture()?.to_flat())
    }
}

/// The clinic over the robustness seeds 1 to n, one seed per `runNext()` call (a Web
/// Worker runs it and reports the progress): each cell's and claim's spread.
#[wasm_bindgen]
pub struct SeedSpread {
    vm: SeedSpreadVm,
}

#[wasm_bindgen]
impl SeedSpread {
    /// The seeds 1 to `n`, none run yet.
    #[wasm_bindgen(constructor)]
    pub fn new(n: f64) -> Result<SeedSpread, JsError> {
        Ok(SeedSpread {
            vm: SeedSpreadVm::new(n)?,
        })
    }

    /// Runs the next seed's clinic; returns the seeds done.
    #[wasm_bindgen(js_name = runNext)]
    pub fn run_next(&mut self) -> Result<f64, JsError> {
        Ok(self.vm.run_next()? as f64)
    }

    /// Seeds in the set.
    pub fn total(&self) -> f64 {
        self.vm.total() as f64
    }

    /// Seeds run so far.
    pub fn done(&self) -> f64 {
        self.vm.done() as f64
    }

    /// `{seeds, rows: [{id, columns, cells: [{mean, sd, median}]}], claims: [{id,
    /// spread, holds}]}`, once every seed has run.
    pub fn view(&self) -> Result<JsValue, JsError> {
        to_js(&self.vm.view()?)
    }
}

/// The clinic example's `--json` report for `seed`, with the example's default
/// 20 robustness seeds: byte-identical to the native run (the determinism check).
#[cfg(feature = "report-json")]
#[wasm_bindgen]
pub fn clinic_json(seed: f64) -> Result<String, JsError> {
    Ok(report_json(seed, 20.0)?)
}

/// [`clinic_json`] with a chosen number of robustness seeds.
#[cfg(feature = "report-json")]
#[wasm_bindgen(js_name = clinicJsonSeeds)]
pub fn clinic_json_seeds(seed: f64, extra_seeds: f64) -> Result<String, JsError> {
    Ok(report_json(seed, extra_seeds)?)
}
