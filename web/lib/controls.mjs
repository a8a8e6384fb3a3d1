// The building blocks a widget's `build()` makes its controls from (elements/base.mjs's
// `slider`, `button`, `tile`, `seedControls`): a labelled range slider with its output,
// a guarded button, a number tile, and the New seed button with the seed it names.

import { el, nextId } from "./dom.mjs";

/**
 * A labelled range slider with its live output, its id under the prefix `ns` (see
 * elements/base.mjs's `slider`): `{ wrap, track, input, output, show, configure }`.
 */
export function slider(ns, { key, label, min, max, step, value, format }) {
  const id = nextId(`${ns}-${key}`);
  const input = el("input", { type: "range", id, min, max, step, value, name: key, disabled: min === undefined, "data-lm-suppress-shortcuts": "" });
  const output = el("output", { for: id });
  const track = el("div", { class: "track" }, [input]);
  const wrap = el("div", { class: "control slider" }, [el("label", { for: id, text: label }), track, output]);
  const show = () => {
    output.textContent = format(Number(input.value));
    input.setAttribute("aria-valuetext", output.textContent);
  };
  input.addEventListener("input", show);
  const configure = (attrs) => {
    for (const [k, v] of Object.entries(attrs)) input.setAttribute(k, String(v));
    if ("value" in attrs) input.value = String(attrs.value);
    input.disabled = false;
    show();
  };
  if (min !== undefined) show();
  return { wrap, track, input, output, show, configure };
}

/** A button whose click runs `onClick` under `guard` (the widget's: errors shown in it). */
export function button(guard, text, onClick, attrs = {}) {
  const b = el("button", { type: "button", ...attrs, text });
  b.addEventListener("click", () => guard(onClick));
  return b;
}

/** A labelled number tile; `value` is the element to write. */
export function tile(label, key) {
  const value = el("span", { class: "tile-value", "data-tile": key, text: "–" });
  const node = el("div", { class: "tile" }, [el("span", { class: "tile-label", text: label }), value]);
  return { node, value };
}

/**
 * The New seed button and the output naming the seed in use, for one widget (the host):
 * a click draws a seed from the browser's entropy (the wasm module's `newSeed`) and
 * hands it to the widget's `reseed()`.
 */
export class SeedControls {
  #host;
  #output = null;

  /** `host`: the widget reseeded. */
  constructor(host) {
    this.#host = host;
  }

  /** The button and the output (see the class comment). */
  controls() {
    const host = this.#host;
    this.#output = el("output", { class: "seed", "data-seed": "" });
    const b = host.button("New seed", () => {
      const seed = host.wasm.newSeed();
      host.showSeed(seed);
      return host.reseed(seed);
    }, { "data-action": "new-seed", title: "Rerun on a seed drawn from this device's randomness" });
    return [b, this.#output];
  }

  /** Names the seed in use beside the New seed button. */
  show(seed) {
    if (!this.#output) return;
    this.#output.textContent = `seed ${seed}`;
    this.#output.dataset.seed = String(seed);
  }
}
