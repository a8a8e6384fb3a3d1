// The Calibration Clinic's Web Worker: it holds the Clinic's state (its scene, its table,
// the claims register) and computes; the page only draws (the drawing is the page's
// module's, and the canvases the page's). It never touches the DOM.
//
// Messages in: { id, op, args }. The first must be { op: "init", args: { module } } with
// the compiled pkg-clinic module (loadClinicWasm() in wasm.mjs). Messages out:
// { id, result } or { id, error }, and { id, progress: { done, total } } during "spread".
// Float64Arrays in a result are transferred, not copied.

import init, * as clinicModule from "../pkg-clinic/inloop_wasm.js";
import { wrapClinic } from "./handles.mjs";

const { Clinic, SeedSpread } = wrapClinic(clinicModule);

let clinic = null;

/** The shown model's tiles (an object) and its picture (a Float64Array for ClinicView.show). */
function shown() {
  return { snapshot: clinic.snapshot(), picture: clinic.picture() };
}

function need() {
  if (!clinic) throw new Error("the clinic has no scene yet (open a seed first)");
  return clinic;
}

const ops = {
  async init({ module }) {
    await init({ module_or_path: module });
    return true;
  },
  /** A new scene for `seed`, showing the hand-tuned family at `sigma`. */
  open({ seed, sigma }) {
    const next = new Clinic(seed, sigma);
    clinic?.free();
    clinic = next;
    return { seed, geometry: clinic.geometry(), ...shown() };
  },
  sigma({ sigma }) {
    need().setSigmaHit(sigma);
    return shown();
  },
  row({ id }) {
    need().loadRow(id);
    return shown();
  },
  /**
   * A weights file: its text (read by the module's bounded reader), or the object
   * `JSON.parse` made of it, turned back into text here; `name` labels the messages.
   */
  weights({ file, name }) {
    let text = file;
    if (typeof file !== "string") {
      try {
        text = JSON.stringify(file);
      } catch (e) {
        throw new Error(`${name ?? "the weights file"} could not be read: ${e && e.message ? e.message : e}`);
      }
    }
    need().loadWeights(text, name ?? "weights file");
    return shown();
  },
  /** A baked model as a weights-file object (its text parsed), for the page to offer as a download. */
  baked({ which }) {
    return { weights: JSON.parse(Clinic.bakedWeights(which)) };
  },
  table() {
    need().computeTable();
    return { table: clinic.table() };
  },
  optima() {
    return { optima: need().optima() };
  },
  claims() {
    return { claims: need().claims() };
  },
  intervals() {
    return { intervals: need().intervals() };
  },
  /** The robustness seeds 1 to n, one at a time, reporting each. */
  spread({ n }, id) {
    const spread = new SeedSpread(n);
    try {
      const total = spread.total();
      while (spread.done() < total) {
        const done = spread.runNext();
        postMessage({ id, progress: { done, total } });
      }
      return { spread: spread.view() };
    } finally {
      spread.free();
    }
  },
};

self.onmessage = async ({ data }) => {
  const { id, op, args } = data;
  try {
    const fn = ops[op];
    if (!fn) throw new Error(`the clinic worker has no operation '${op}'`);
    const result = await fn(args ?? {}, id);
    const transfer = result && typeof result === "object"
      ? Object.values(result).filter((v) => v instanceof Float64Array).map((v) => v.buffer)
      : [];
    postMessage({ id, result }, transfer);
  } catch (e) {
    postMessage({ id, error: e && e.message ? e.message : String(e) });
  }
};
