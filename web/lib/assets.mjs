// Where the widgets' own files come from: the wasm modules, the workers' scripts and the
// stylesheet, named by their path under the package's root ("pkg/inloop_wasm_bg.wasm",
// "lib/clinic-worker.mjs", "widgets.css").
//
// This module finds them beside itself (the page, the book, the npm package: separate
// files under a strict CSP). The notebook bundle (tools/bundle-notebook.mjs) is built
// from the same sources with this one module replaced by lib/assets-inline.mjs, which
// carries the files inside the bundle, so a notebook needs no server path and no origin.

const root = new URL("../", import.meta.url);

/** The response for the wasm file at `path`, or an error that names the file and why. */
export async function wasmResponse(path) {
  const url = new URL(path, root);
  let response;
  try {
    response = await fetch(url);
  } catch (e) {
    throw new Error(`could not load ${url.pathname}: ${e.message}`);
  }
  if (!response.ok) throw new Error(`could not load ${url.pathname}: HTTP ${response.status}`);
  return response;
}

/** The URL to start the module worker at `path` from. */
export function workerUrl(path) {
  return new URL(path, root).href;
}

/** A new element that brings the widgets' stylesheet into a document or a shadow root. */
export function stylesheet() {
  const link = document.createElement("link");
  link.rel = "stylesheet";
  link.href = new URL("widgets.css", root).href;
  link.dataset.inloopCss = "";
  return link;
}
