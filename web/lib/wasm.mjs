// The one wasm initialisation every widget (and the timing page) shares.
//
// Importing this module only loads the wasm-bindgen glue; the module itself is fetched,
// compiled and instantiated on the first loadWasm() call, and every later call gets the
// same promise.

import init, * as wasm from "../pkg/inloop_wasm.js";

let wasmReady = null;

/** The wasm module, initialised once for every widget on the page. */
export function loadWasm() {
  if (!wasmReady) wasmReady = init().then(() => wasm);
  return wasmReady;
}
