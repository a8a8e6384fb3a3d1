// The wasm initialisations every widget (and the timing page) shares.
//
// Modules come from the inloop-wasm crate (build.sh): pkg/ holds the page's (the Filter
// Trainer, the Tempering Lab, and all the drawing, the Clinic's included), pkg-clinic/ the
// Calibration Clinic's computation and claims register, which only its Web Workers run
// (pkg-grade/, the grade's, is its Worker's own: lib/grade-worker.mjs). Each module is
// fetched once; importing this file loads only the wasm-bindgen glue. The modules export
// functions over numeric handles; what these loaders return are the classes of
// lib/handles.mjs over them (FilterTrainer, TemperingLab, ClinicView, Clinic, ...).

import initPage, * as pageModule from "../pkg/inloop_wasm.js";
import initClinic, * as clinicModule from "../pkg-clinic/inloop_wasm.js";
import { wrapClinic, wrapPage } from "./handles.mjs";

let pageReady = null;
let clinicReady = null;

/** The page's module (FilterTrainer, TemperingLab, ClinicView, drawGradeRow, drawSeed, widgetConstants), initialised once. */
export function loadPageWasm() {
  pageReady ??= initPage().then(() => wrapPage(pageModule));
  return pageReady;
}

let clinicCompiled = null;

/**
 * The Clinic's module compiled once (not instantiated on this thread): the Clinic's
 * workers instantiate it without a second download.
 */
export function compileClinicWasm() {
  clinicCompiled ??= (async () => {
    const url = new URL("../pkg-clinic/inloop_wasm_bg.wasm", import.meta.url);
    const response = await fetch(url);
    if (!response.ok) throw new Error(`could not load ${url.pathname}: HTTP ${response.status}`);
    return WebAssembly.compileStreaming(response);
  })();
  return clinicCompiled;
}

/**
 * The Clinic's module instantiated on this thread too, for the timing page, which times
 * the worker's half and the page's half of a slider move apart.
 */
export function loadClinicWasm() {
  clinicReady ??= compileClinicWasm().then(async (compiled) => {
    await initClinic({ module_or_path: compiled });
    return { wasm: wrapClinic(clinicModule), compiled };
  });
  return clinicReady;
}

/** Both modules' exports in one object (Clinic, ClinicView, FilterTrainer, TemperingLab, ...). */
export function loadWasm() {
  return Promise.all([loadPageWasm(), loadClinicWasm()]).then(([page, clinic]) => ({ ...page, ...clinic.wasm }));
}
