// What a host page meets of a widget (elements/base.mjs composes these): a property per
// attribute, the `panels` attribute, the author's own children kept as a fallback until
// the widget starts, and the notebook hosts' keyboard shortcuts kept off its controls.
//
// What a widget offers its host page (docs/README "Embedding"): `panels="a,b"` shows only
// the named panels (each subclass marks its parts with `panel(name, node)`; the slider
// always shows), `theme`
// ("dark" / "light"; default: the host's `--inloop-theme` custom property, else the
// reader's colour scheme), `ns` (the hash prefix; a second widget of a kind on a page
// gets its own, "clinic-2"), `hash` (how the state meets the URL: "on", the default, keeps
// it in the hash but never replaces a heading anchor there, keeping the state in memory
// while one is; "link", a book's, reads a shared link's state once and otherwise keeps it
// in memory, the address bar untouched; "off", a notebook's, never reads or writes it;
// Copy link gives a link that restores the state in every mode but "off"), and the
// author's own children (an image and its caption) shown until the widget starts.
// Every attribute has a property (`reflectAttributes`); setting a preset attribute
// after the start (even to the value it held) resets the widget to its presets, where
// the settings the reader chose since (the hash, or in memory with `hash="off"`) still
// come first, except the one the attribute sets.

import { el } from "./dom.mjs";

/** "sigma-hit" -> "sigmaHit". */
const camel = (name) => name.replace(/-([a-z])/g, (_, c) => c.toUpperCase());

/**
 * Gives `cls` a property per attribute of `types` ({ name: "number" | "string" |
 * "boolean" }): reading one reads the attribute (a number, a string or a boolean; null
 * when absent), writing one sets or removes it. A property the class defines is kept.
 */
export function reflect(cls, types) {
  for (const [name, type] of Object.entries(types)) {
    const prop = camel(name);
    // A property the class (or the base) defines itself, such as ns, is kept.
    if (prop in cls.prototype) continue;
    Object.defineProperty(cls.prototype, prop, {
      configurable: true,
      enumerable: true,
      get() {
        if (type === "boolean") return this.hasAttribute(name);
        const v = this.getAttribute(name);
        if (v === null || type === "string") return v;
        const n = Number(v);
        return Number.isFinite(n) ? n : null;
      },
      set(value) {
        if (type === "boolean") this.toggleAttribute(name, Boolean(value));
        else if (value === null || value === undefined) this.removeAttribute(name);
        else this.setAttribute(name, String(value));
      },
    });
  }
}

/**
 * JupyterLab's command-mode shortcuts (Lumino) skip a key whose target, or an ancestor
 * below the first one marked data-lm-suppress-shortcuts, matches no binding's selector;
 * one binding's selector is ":focus" (ArrowRight), so the mark goes on each control of
 * `widget` as it takes focus (a slider has it from the start): it keeps its arrow keys,
 * Enter, Space.
 */
export function suppressHostShortcuts(widget) {
  widget.setAttribute("data-lm-suppress-shortcuts", "");
  widget.addEventListener("focusin", (e) => {
    if (e.target instanceof Element && !e.target.hasAttribute("data-lm-suppress-shortcuts")) e.target.setAttribute("data-lm-suppress-shortcuts", "");
  });
}

/**
 * Moves the author's children of `widget` (an image and its caption) into a fallback box
 * shown until the widget has started; returns the box, or null when there are none.
 */
export function keepFallback(widget) {
  const authored = [...widget.childNodes].filter(
    (n) => n.nodeType === Node.ELEMENT_NODE || (n.nodeType === Node.TEXT_NODE && n.textContent.trim()),
  );
  if (!authored.length) return null;
  const fallback = el("div", { class: "inloop-fallback" });
  fallback.append(...widget.childNodes);
  widget.append(fallback);
  widget.classList.add("has-fallback");
  return fallback;
}

/**
 * Shows only the panels of `widget` its `panels` attribute names (all when it is absent),
 * out of `names` (its class's `panelNames`); an unknown name throws, naming the valid ones.
 */
export function applyPanels(widget, names) {
  const attr = widget.getAttribute("panels");
  const want = attr === null || !attr.trim() ? null : new Set(attr.split(",").map((p) => p.trim()).filter(Boolean));
  const unknown = want ? [...want].filter((p) => !names.includes(p)) : [];
  for (const node of widget.querySelectorAll("[data-panel]")) node.hidden = want !== null && !want.has(node.dataset.panel);
  widget.dataset.panels = want ? [...want].filter((p) => names.includes(p)).join(",") : names.join(",");
  if (unknown.length) {
    throw new Error(`panels="${attr}": no panel called ${unknown.map((p) => `'${p}'`).join(", ")}; this widget's panels are ${names.join(", ")}`);
  }
}
