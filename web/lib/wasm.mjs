// The wasm initialisations every widget (and the timing page) shares.
//
// Two modules come from the inloop-wasm crate (build.sh): pkg/ holds the page's (the
// Filter Trainer, the Tempering Lab), pkg-clinic/ the Calibration Clinic's (its
// computation and claims register, which its Web Worker runs, and its drawing, which the
// page does). Each widget loads only the module it needs, once; importing this file
// loads only the wasm-bindgen glue.

import initPage, * as pageModule from "../pkg/inloop_wasm.js";
import initClinic, * as clinicModule from "../pkg-clinic/inloop_wasm.js";

let pageReady = null;
let clinicReady = null;

/** The page's module (FilterTrainer, TemperingLab, drawSeed, widgetConstants), initialised once. */
export function loadPageWasm() {
  pageReady ??= initPage().then(() => pageModule);
  return pageReady;
}

/**
 * The Clinic's module, initialised once on this thread, and its compiled
 * WebAssembly.Module, which the Clinic's workers instantiate without a second download.
 */
export function loadClinicWasm() {
  clinicReady ??= (async () => {
    const url = new URL("../pkg-clinic/inloop_wasm_bg.wasm", import.meta.url);
    const response = await fetch(url);
    if (!response.ok) throw new Error(`could not load ${url.pathname}: HTTP ${response.status}`);
    const compiled = await WebAssembly.compileStreaming(response);
    await initClinic({ module_or_path: compiled });
    return { wasm: clinicModule, compiled };
  })();
  return clinicReady;
}

/** Both modules' exports in one object (Clinic, ClinicView, FilterTrainer, TemperingLab, ...). */
export function loadWasm() {
  return Promise.all([loadPageWasm(), loadClinicWasm()]).then(([page, clinic]) => ({ ...page, ...clinic.wasm }));
}
