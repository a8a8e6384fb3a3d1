// A widget's canvases: each kept at the device-pixel size of its CSS box (resized with
// its box and on a change of devicePixelRatio), painted only on or near the screen (one
// off screen is painted as it scrolls into view), and every one painted before printing.
//
// The controller of elements/base.mjs for that concern: the widget passes itself and
// `attempt` (runs a function, showing its error in the widget); `redraw()` calls the
// widget's `draw(dpr, dark)` hook, and printing its public `paintAll()`.

import { el } from "./dom.mjs";
import { withCssomStyles } from "./csp.mjs";

/**
 * Calls `onChange` whenever window.devicePixelRatio changes (browser zoom, a window moved
 * to another screen): a `resolution` media query matches only the current ratio, so it is
 * renewed after every change. Returns a function that stops listening.
 */
function watchPixelRatio(onChange) {
  let query = null;
  const changed = () => {
    listen();
    onChange();
  };
  const listen = () => {
    query = matchMedia(`(resolution: ${window.devicePixelRatio || 1}dppx)`);
    query.addEventListener("change", changed, { once: true });
  };
  listen();
  return () => query?.removeEventListener("change", changed);
}

/** Printing: every widget paints all its canvases first (an off-screen one may be stale). */
const printing = new Set();
let printHooked = false;
function watchPrint(widget) {
  printing.add(widget);
  if (printHooked) return;
  printHooked = true;
  addEventListener("beforeprint", () => {
    for (const w of printing) w.paintAll();
  });
}

/** The device-pixel ratio the canvases are drawn at. */
export function pixelRatio() {
  return window.devicePixelRatio || 1;
}

/** One widget's canvases (see the module comment). */
export class Canvases {
  #host;
  #attempt;
  #canvases = [];
  /** Canvases on screen (or near it), and those skipped off screen since their last paint. */
  #onScreen = new Set();
  #stale = new Set();
  /** Canvases holding a drawing at their current backing size (a resize clears one). */
  #painted = new WeakSet();
  #forcePaint = false;
  #resize = null;
  #visibility = null;
  #unwatchRatio = null;

  /** `host`: the widget drawn; `attempt(fn)`: runs `fn`, showing its error in the widget. */
  constructor(host, attempt) {
    this.#host = host;
    this.#attempt = attempt;
  }

  /** Paints on printing and watches the canvases' sizes, visibility and the pixel ratio. */
  hostConnected() {
    watchPrint(this.#host);
    this.#resize = new ResizeObserver(() => this.size());
    // A canvas off screen is not painted (a phone's slider move would otherwise redraw
    // charts nobody sees); it is painted as it comes within a screen's height of view.
    this.#visibility = new IntersectionObserver(
      (entries) => {
        let due = false;
        for (const e of entries) {
          if (e.isIntersecting) {
            this.#onScreen.add(e.target);
            due ||= this.#stale.has(e.target);
          } else {
            this.#onScreen.delete(e.target);
          }
        }
        if (due && this.#host.dataset.ready) this.redraw();
      },
      { rootMargin: "50% 0px" },
    );
    this.#unwatchRatio = watchPixelRatio(() => this.size());
  }

  /** Stops painting on printing and watching. */
  hostDisconnected() {
    printing.delete(this.#host);
    this.#resize?.disconnect();
    this.#visibility?.disconnect();
    this.#unwatchRatio?.();
  }

  /** A canvas kept at the device-pixel size of its CSS box, named `name` in the exports. */
  create(label, cls = "", name = "plot") {
    const c = el("canvas", { role: "img", "aria-label": label, class: cls, "data-export": name });
    // Opaque (every drawing starts by filling its background): the compositor need not
    // blend it, which a phone without a GPU canvas feels on every frame.
    c.getContext("2d", { alpha: false });
    this.#canvases.push(c);
    return c;
  }

  /** Starts watching every canvas's size and visibility (the widget has started). */
  observe() {
    for (const c of this.#canvases) {
      this.#resize.observe(c);
      this.#visibility.observe(c);
    }
  }

  /** The canvases shown (in no hidden panel) and drawn at a size, for the export. */
  shown() {
    return this.#canvases.filter((c) => !c.closest("[hidden]") && c.width > 1);
  }

  /** Sizes each backing store to its box at the pixel ratio; redraws if one changed. */
  size() {
    const dpr = pixelRatio();
    let changed = false;
    for (const c of this.#canvases) {
      const w = Math.max(1, Math.round(c.clientWidth * dpr));
      const h = Math.max(1, Math.round(c.clientHeight * dpr));
      if (c.width !== w || c.height !== h) {
        c.width = w;
        c.height = h;
        this.#painted.delete(c);
        changed = true;
      }
    }
    if (changed && this.#host.dataset.ready) this.redraw();
  }

  /** Runs the widget's `draw()` once it has a handle (errors shown in the widget). */
  redraw() {
    const host = this.#host;
    if (!host.handle) return;
    this.#attempt(() => withCssomStyles(() => host.draw(pixelRatio(), host.dataset.theme === "dark")));
  }

  /** Paints every canvas now, on screen or not (printing, the export). */
  paintAll() {
    this.#forcePaint = true;
    try {
      this.redraw();
    } finally {
      this.#forcePaint = false;
    }
  }

  /**
   * Whether `canvas` should be painted now: it is on screen or near it, or it holds no
   * drawing yet at its size (an opaque canvas would otherwise show black where it is
   * printed, captured or scrolled to quickly). If not, it is remembered as stale and
   * `draw()` runs again when it scrolls into view.
   */
  paintable(canvas) {
    if (canvas.closest("[hidden]") && !this.#forcePaint) return false;
    if (this.#forcePaint || this.#onScreen.has(canvas) || !this.#painted.has(canvas)) {
      this.#stale.delete(canvas);
      this.#painted.add(canvas);
      return true;
    }
    this.#stale.add(canvas);
    return false;
  }
}
