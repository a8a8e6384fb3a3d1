//! The clinic table's row names, in the page's module and in the Clinic worker's (the page
//! builds its buttons before its worker has a scene).

use wasm_bindgen::prelude::*;

use super::{to_js, JsResult};

/// Every row of the clinic table in its order: `{id, label, short_label}` (the page builds
/// its buttons before its worker has a scene).
#[wasm_bindgen(js_name = clinicRowNames)]
pub fn clinic_row_names() -> JsResult<JsValue> {
    to_js(&crate::clinic::row_names())
}
