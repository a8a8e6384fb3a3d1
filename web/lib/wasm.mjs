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
import { wasmResponse } from "./assets.mjs";

/**
 * `start()` run once and its promise shared, unless it fails: a failed load (the network
 * dropped, the server answered 503) is forgotten, so a widget's Retry fetches again.
 */
function shared(start) {
  let pending = null;
  return () => {
    pending ??= start().catch((e) => {
      pending = null;
      throw e;
    });
    return pending;
  };
}

/** The page's module (FilterTrainer, TemperingLab, ClinicView, drawGradeRow, newSeed, widgetConstants), initialised once. */
export const loadPageWasm = shared(async () => {
  await initPage({ module_or_path: await wasmResponse("pkg/inloop_wasm_bg.wasm") });
  return wrapPage(pageModule);
});

/**
 * The Clinic's module compiled once (not instantiated on this thread): the Clinic's
 * workers instantiate it without a second download.
 */
export const compileClinicWasm = shared(async () => WebAssembly.compileStreaming(await wasmResponse("pkg-clinic/inloop_wasm_bg.wasm")));

/**
 * The Clinic's module instantiated on this thread too, for the timing page, which times
 * the worker's half and the page's half of a slider move apart.
 */
export const loadClinicWasm = shared(() =>
  compileClinicWasm().then(async (compiled) => {
    await initClinic({ module_or_path: compiled });
    return { wasm: wrapClinic(clinicModule), compiled };
  }),
);

/** Both modules' exports in one object (Clinic, ClinicView, FilterTrainer, TemperingLab, ...). */
export function loadWasm() {
  return Promise.all([loadPageWasm(), loadClinicWasm()]).then(([page, clinic]) => ({ ...page, ...clinic.wasm }));
}
