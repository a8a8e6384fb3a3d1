// The notebook bundle's lib/assets.mjs (tools/notebook/bundle.mjs puts this module in its
// place): the widgets' files are inside the bundle, so a notebook host needs no server
// path, no CORS and no origin. The wasm modules come as base64, the workers' scripts as
// their bundled source, started from a blob: URL (of the page's own origin by
// construction), and the stylesheet as text. "inloop:files" is the bundler's virtual
// module holding them.

import { css, wasm, workers } from "inloop:files";

const urls = new Map();

/** The bytes of base64 `text`. */
function decode(text) {
  if (typeof Uint8Array.fromBase64 === "function") return Uint8Array.fromBase64(text);
  const bin = atob(text);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

/** A response holding the wasm file at `path` from inside the bundle. */
export async function wasmResponse(path) {
  const text = wasm[path];
  if (text === undefined) throw new Error(`the notebook bundle holds no ${path}`);
  return new Response(decode(text), { headers: { "Content-Type": "application/wasm" } });
}

/** A blob: URL of the worker script at `path`, made once per page. */
export function workerUrl(path) {
  if (!urls.has(path)) {
    const source = workers[path];
    if (source === undefined) throw new Error(`the notebook bundle holds no ${path}`);
    urls.set(path, URL.createObjectURL(new Blob([source], { type: "text/javascript" })));
  }
  return urls.get(path);
}

/** A new <style> holding the widgets' stylesheet, for a document or a shadow root. */
export function stylesheet() {
  const style = document.createElement("style");
  style.textContent = css;
  style.dataset.inloopCss = "";
  return style;
}
