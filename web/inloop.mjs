// inloop: the custom elements of Chapter 25's page. This entry point registers them.
//
// <inloop-trainer> and <inloop-tempering> share the page's wasm module; <inloop-clinic>
// loads its own and runs it in a Web Worker. They start when they scroll into view, keep
// their state in the URL hash under their own prefix ("trainer.lr=0.05&clinic.sigma=0.05"),
// and catch their own errors: a failure shows as a message inside that widget only.
//
// Every number shown comes from the wasm module (inloop-core); the JavaScript only
// wires controls, canvases and text. One module per element under elements/, the
// shared base in elements/base.mjs, helpers under lib/. Those modules have no side
// effect on import: a page that wants other tag names imports a class and defines it
// itself; this module defines the three usual names (and <inloop-value>, an inline figure
// of the claims register that follows the page's Clinic), each only if the name is still free
// and the class not yet registered under another one, and links the widgets' stylesheet
// (widgets.css, beside this file) unless the page already has it: one <script
// type="module" src=".../inloop.mjs"> and a tag are a whole embedding.

import { InloopWidget } from "./elements/base.mjs";
import { InloopTrainer } from "./elements/trainer.mjs";
import { InloopTempering } from "./elements/tempering.mjs";
import { InloopClinic } from "./elements/clinic.mjs";
import { InloopValue } from "./elements/value.mjs";
import { stylesheet } from "./lib/assets.mjs";

/** Links widgets.css from beside this module unless the page has it (its --inloop-css on :root). */
function linkStyles() {
  const has = getComputedStyle(document.documentElement).getPropertyValue("--inloop-css").trim() !== "";
  if (has || document.querySelector("link[data-inloop-css]")) return;
  document.head.append(stylesheet());
}
linkStyles();

// Registration order is upgrade order on a parsed page, and with it the order of the
// generated control ids (trainer-lr-1, trainer-cheat-2, tempering-kappa-3, clinic-sigma-4).
for (const [name, cls] of [
  ["inloop-trainer", InloopTrainer],
  ["inloop-tempering", InloopTempering],
  ["inloop-clinic", InloopClinic],
  ["inloop-value", InloopValue],
]) {
  if (!customElements.get(name) && !customElements.getName?.(cls)) customElements.define(name, cls);
}

export { InloopWidget, InloopTrainer, InloopTempering, InloopClinic, InloopValue };
export { claimTexts } from "./elements/value.mjs";
export { loadClinicWasm, loadPageWasm, loadWasm } from "./lib/wasm.mjs";
export { el, fmt, pct } from "./lib/dom.mjs";
export { reflectAttributes } from "./elements/base.mjs";
export { readHash } from "./lib/hash.mjs";
