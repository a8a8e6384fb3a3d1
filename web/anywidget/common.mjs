// The anywidget front end shared by the widget modules: a widget's presets are model
// traits, set as the element's attributes; the element's `change` events are written back
// to the model (model.set, then save_changes), its whole state under the `state` trait.
// This follows the anywidget front-end contract (an ES module whose default export has
// `initialize({ model })` and `render({ model, el })`), which Jupyter, marimo and MyST's
// {anywidget} directive share.
//
// Importing this module registers the three elements (../inloop.mjs), which links the
// widgets' stylesheet. The widget modules (clinic.mjs, tempering.mjs, trainer.mjs) import it
// from the package's URL at render time, so their own text may be inlined by a host; the
// notebook bundle (notebook.mjs) has it inside.
//
// Sync: the element keeps the reader's choices itself (elements/base.mjs), so a trait set
// from Python replaces that setting only, and applies even when it is the value the trait
// had before; a value the element writes back is not written when the model already holds
// it (as the element shows it), so a change reaches the kernel once.

import "../inloop.mjs";
import { stylesheet } from "../lib/assets.mjs";

/**
 * The three widgets' traits, by tag: `{ trait, attr, state, type }` (the model trait, the
 * element's attribute, the key of the element's state written back to it, and its type:
 * "number" | "integer" | "boolean" | "string"), and the type of each field of `state`.
 * Every widget also takes the `panels` and `theme` traits.
 */
export const WIDGETS = {
  "inloop-clinic": {
    traits: [
      { trait: "sigma_hit", attr: "sigma-hit", state: "sigma", type: "number" },
      { trait: "seed", attr: "seed", state: "seed", type: "integer" },
      { trait: "row", attr: "row", type: "string" },
    ],
    state: { sigma: "number", seed: "integer", shown: "string" },
  },
  "inloop-tempering": {
    traits: [
      { trait: "kappa", attr: "kappa", state: "kappa", type: "number" },
      { trait: "seed", attr: "seed", state: "seed", type: "integer" },
      { trait: "particles", attr: "particles", type: "integer" },
    ],
    state: { kappa: "number", seed: "integer" },
  },
  "inloop-trainer": {
    traits: [
      { trait: "lr", attr: "lr", state: "lr", type: "number" },
      { trait: "cheat", attr: "cheat", state: "cheat", type: "boolean" },
      { trait: "seed", attr: "seed", state: "seed", type: "integer" },
    ],
    state: { lr: "number", cheat: "boolean", seed: "integer" },
  },
};

/** `v` as a value of `type` for the model (null stays null). */
function typed(v, type) {
  if (v === null || v === undefined) return null;
  if (type === "boolean") return v === true || v === "true";
  if (type === "string") return String(v);
  return Number(v);
}

/**
 * Whether the model's `held` is what the element shows as `shown`: a decimal string
 * ("2.29", toFixed or toPrecision) is compared at its own number of decimals, so a trait
 * of 1.234 from Python is not overwritten by the element's rounded "1.23".
 */
function agrees(held, shown, type) {
  if (held === null || held === undefined || shown === null || shown === undefined) return false;
  if (typeof shown === "string" && /^-?\d+(\.\d+)?$/.test(shown) && type !== "string") {
    const decimals = (shown.split(".")[1] ?? "").length;
    return Number.isFinite(Number(held)) && Number(held).toFixed(decimals) === shown;
  }
  return typed(held, type) === typed(shown, type);
}

/** The widgets' stylesheet inside `el`'s shadow root, when the host renders in one (marimo). */
function styleShadowRoot(el) {
  const root = el.getRootNode();
  if (root instanceof ShadowRoot && !root.querySelector("[data-inloop-css]")) root.prepend(stylesheet());
}

/**
 * Shows `e` in `el` with a Retry that calls `retry` (a failure before the element could
 * show it itself, such as an unknown widget); returns the cleanup that removes it.
 */
export function showFailure(el, e, retry) {
  const box = document.createElement("div");
  box.className = "inloop-widget inloop-load-error";
  box.setAttribute("role", "alert");
  const text = document.createElement("p");
  text.className = "widget-error-text";
  text.textContent = `This widget could not start: ${e && e.message ? e.message : String(e)}`;
  const button = document.createElement("button");
  button.type = "button";
  button.dataset.action = "retry";
  button.textContent = "Retry";
  let cleanup = () => box.remove();
  button.addEventListener("click", async () => {
    box.remove();
    cleanup = (await retry()) ?? (() => {});
  });
  box.append(text, button);
  el.append(box);
  return () => cleanup();
}

/**
 * An anywidget module for `tag`: `traits` lists its traits (default: WIDGETS[tag]), and
 * `stateTypes` the type of each field written under `state` (default: WIDGETS[tag]).
 */
export function anywidget(tag, traits = WIDGETS[tag]?.traits, stateTypes = WIDGETS[tag]?.state ?? {}) {
  if (!traits) throw new Error(`no widget called "${tag}": the widgets are ${Object.keys(WIDGETS).join(", ")}`);
  const all = [
    ...traits,
    { trait: "panels", attr: "panels", type: "string" },
    { trait: "theme", attr: "theme", type: "string" },
  ];
  const render = ({ model, el }) => {
    const widget = document.createElement(tag);
    // A notebook's URL is not the widget's to write.
    widget.setAttribute("hash", "off");
    // While the widget writes its own state back, the model's change events are its echo.
    let writing = false;
    const apply = (t) => {
      const v = model.get(t.trait);
      if (v === null || v === undefined || v === "") widget.removeAttribute(t.attr);
      else widget.setAttribute(t.attr, String(t.type === "boolean" ? v === true || v === "true" : v));
    };
    for (const t of all) apply(t);
    const handlers = all.map((t) => {
      const h = () => {
        if (!writing) apply(t);
      };
      model.on(`change:${t.trait}`, h);
      return [t, h];
    });
    const write = (state) => {
      writing = true;
      try {
        const normal = {};
        for (const [k, v] of Object.entries(state)) normal[k] = k in stateTypes ? typed(v, stateTypes[k]) : v;
        model.set("state", normal);
        for (const t of traits) {
          if (!t.state || !(t.state in state)) continue;
          const v = state[t.state];
          if (!agrees(model.get(t.trait), v, t.type)) model.set(t.trait, typed(v, t.type));
        }
        model.save_changes();
      } finally {
        writing = false;
      }
    };
    const onChange = (e) => {
      if (e.target === widget && e.detail) write(e.detail);
    };
    widget.addEventListener("change", onChange);
    // Once started, the widget's first state (its defaults filled in) goes to the model too.
    const started = new MutationObserver(() => {
      if (widget.dataset.ready !== "true") return;
      started.disconnect();
      write(widget.state);
    });
    started.observe(widget, { attributes: true, attributeFilter: ["data-ready"] });
    el.append(widget);
    styleShadowRoot(el);
    return () => {
      started.disconnect();
      for (const [t, h] of handlers) model.off(`change:${t.trait}`, h);
      widget.removeEventListener("change", onChange);
      widget.remove();
    };
  };
  return {
    initialize() {},
    render({ model, el }) {
      const attempt = () => {
        try {
          return render({ model, el });
        } catch (e) {
          return showFailure(el, e, attempt);
        }
      };
      return attempt();
    },
  };
}
