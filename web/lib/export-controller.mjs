// A widget's exports and links: the PNG / SVG / CSV buttons (each shown plot as PNG and
// as SVG, the settings and the tiles' numbers as CSV, over export.mjs), and the Copy link
// and Reset buttons.
//
// The controller of elements/base.mjs for that concern: the widget passes itself, its
// canvases (canvases.mjs) and its presets (presets.mjs); the buttons call the widget's
// public methods and hooks (`button`, `paintAll`, `svg`, `state`, `numbers`, `persist`,
// `say`, `pause`, `clearState`, `resetToPresets`).

import { downloadBlob, toCsv } from "./export.mjs";
import { pixelRatio } from "./canvases.mjs";

/** One widget's Export, Copy link and Reset buttons (see the module comment). */
export class Exporter {
  #host;
  #canvases;
  #presets;

  /** `host`: the widget exported; `canvases`, `presets`: its controllers of those names. */
  constructor(host, canvases, presets) {
    this.#host = host;
    this.#canvases = canvases;
    this.#presets = presets;
  }

  /** The Export buttons: PNG, SVG and CSV. */
  exportButtons() {
    const host = this.#host;
    const png = host.button("PNG", () => host.exportPng(), {
      "data-action": "export-png",
      title: "Download each plot shown as a PNG image",
      "aria-label": "Download the plots as PNG",
    });
    const svg = host.button("SVG", () => host.exportSvg(), {
      "data-action": "export-svg",
      title: "Download each plot shown as an SVG drawing",
      "aria-label": "Download the plots as SVG",
    });
    const csv = host.button("CSV", () => host.exportCsv(), {
      "data-action": "export-csv",
      title: "Download the numbers shown as a CSV file",
      "aria-label": "Download the numbers as CSV",
    });
    return [png, svg, csv];
  }

  /** Downloads every shown, drawn canvas as `<ns>-<name>.png` (its name: data-export). */
  async exportPng() {
    const host = this.#host;
    host.paintAll();
    const shown = this.#canvases.shown();
    for (const c of shown) {
      const blob = await new Promise((ok, fail) =>
        c.toBlob((b) => (b ? ok(b) : fail(new Error(`could not encode the ${c.dataset.export} plot as PNG`))), "image/png"),
      );
      downloadBlob(blob, `${host.ns}-${c.dataset.export || "plot"}.png`);
    }
    return shown.length;
  }

  /** Downloads every shown plot as `<ns>-<name>.svg`, the same plots the PNG button saves. */
  exportSvg() {
    const host = this.#host;
    const dpr = pixelRatio();
    const dark = host.dataset.theme === "dark";
    const shown = this.#canvases.shown();
    const docs = shown.map((c) => [c.dataset.export || "plot", host.svg(c, dpr, dark)]);
    for (const [name, text] of docs) {
      downloadBlob(new Blob([text], { type: "image/svg+xml" }), `${host.ns}-${name}.svg`);
    }
    return docs.length;
  }

  /** Downloads `<ns>.csv`: the settings, then each tile's number and the text it shows. */
  exportCsv() {
    const host = this.#host;
    const rows = [["section", "key", "label", "value", "shown"]];
    for (const [k, v] of Object.entries(host.state)) rows.push(["setting", k, k, v, ""]);
    for (const { key, label, value } of host.numbers()) {
      const tile = host.querySelector(`[data-tile="${key}"]`);
      rows.push(["tile", key, label, value, tile ? tile.textContent : ""]);
    }
    downloadBlob(new Blob([toCsv(rows)], { type: "text/csv" }), `${host.ns}.csv`);
    return rows.length - 1;
  }

  /** Copy link and Reset (to the page's presets). */
  linkButtons() {
    const host = this.#host;
    const copy = host.button("Copy link", async () => {
      host.persist();
      const url = this.#presets.link();
      try {
        await navigator.clipboard.writeText(url);
        host.say(`Link copied: ${url}`);
      } catch {
        host.say(`Copy this link: ${url}`);
      }
    }, { "data-action": "copy-link" });
    const reset = host.button("Reset", () => {
      host.pause();
      host.clearState();
      host.resetToPresets();
    }, { "data-action": "reset-settings", title: "Back to this widget's preset settings" });
    return [copy, reset];
  }
}
