//! The benchmark's work items (`inloop_bench::work`, the same closures the native runner times)
//! compiled to wasm32 for `bench/node.mjs`, which times them under Node exactly as the
//! native harness does: warm-up, then batches of calls, median / min / max per call.

#![forbid(unsafe_code)]

extern crate alloc;

use wasm_bindgen::prelude::*;

use inloop_bench::work;

/// The items as JSON: `[{"id", "work", "peers": [..], "batches", "reps"}]`.
#[wasm_bindgen]
pub fn items() -> String {
    let mut s = String::from("[");
    for (i, item) in work::ITEMS.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        let peers: Vec<String> = item.peers.iter().map(|p| format!("\"{p}\"")).collect();
        s.push_str(&format!(
            "{{\"id\":\"{}\",\"work\":\"{}\",\"peers\":[{}],\"batches\":{},\"reps\":{}}}",
            item.id,
            item.work,
            peers.join(","),
            item.batches,
            item.reps
        ));
    }
    s.push(']');
    s
}

/// One prepared work item.
#[wasm_bindgen]
pub struct Bench {
    run: work::Work,
}

#[wasm_bindgen]
impl Bench {
    /// Prepares item `id` (its data generated, its scene built).
    #[wasm_bindgen(constructor)]
    pub fn new(id: &str) -> Result<Bench, JsError> {
        work::prepare(id)
            .map(|run| Bench { run })
            .ok_or_else(|| JsError::new(&format!("no benchmark item '{id}'")))
    }

    /// Does the work `reps` times; returns the sum of the results (so none is skipped).
    pub fn run(&mut self, reps: u32) -> f64 {
        let mut sum = 0.0;
        for _ in 0..reps {
            sum += (self.run)();
        }
        sum
    }
}
