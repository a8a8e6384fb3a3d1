// The base class of the three widgets. Importing this module defines nothing: the page's
// entry point (inloop.mjs) registers the elements.

import { loadWasm } from "../lib/wasm.mjs";
import { clearNamespace, readKey, saveNamespace } from "../lib/hash.mjs";
import { el, nextId } from "../lib/dom.mjs";

let media = null;
/** The page's media queries, created on first use (not on import). */
function mediaQueries() {
  media ??= {
    reducedMotion: matchMedia("(prefers-reduced-motion: reduce)"),
    darkScheme: matchMedia("(prefers-color-scheme: dark)"),
  };
  return media;
}

/**
 * Shared machinery of the Chapter 25 widgets: lazy start on visibility, presets from the
 * URL hash and attributes, HiDPI canvases, dark mode, the error box, the live summary, the
 * animation loop, and the Play / Step / Restart and Copy link / Reset buttons.
 *
 * A widget is a subclass with a static `ns` (its prefix in the URL hash; an `ns`
 * attribute overrides it) that implements these hooks. The base calls them; a hook that
 * throws shows its message inside this widget only (see {@link InloopWidget#guard}).
 *
 * - `build()`: called once, from the first `connectedCallback`, before the wasm module
 *   is loaded. Must create the widget's controls, tiles and canvases with the helpers
 *   below (`slider`, `button`, `tile`, `canvas`, `transportButtons`, `linkButtons`),
 *   read its presets with `preset()`, and append them to `this`. The base appends the
 *   error box and the live summary after them. Must not use `this.wasm` or `this.handle`.
 * - `setup()`: called once by the base, when the widget first scrolls into view, after
 *   `this.wasm` is set. Must set `this.handle` to the widget's wasm object (built from the
 *   presets); a subclass may call it again to rebuild the handle (the trainer's and the
 *   lab's `resetToPresets` do). The base then sizes the canvases, calls `refresh()`, sets
 *   `data-ready="true"` and, unless reduced motion is requested, starts playing if
 *   `autoplay()` says so.
 * - `draw(dpr, dark)`: called whenever the pixels may be stale: by `refresh()`, after a
 *   canvas backing store was resized, and when the colour scheme changes; only once
 *   `this.handle` is set. Must paint every canvas from the handle at device-pixel ratio
 *   `dpr`, in the dark palette if `dark`; must not change text.
 * - `update()`: called by `refresh()` right after `draw`. Must write the tiles, the
 *   canvases' aria-labels and the live summary (`say()`) from the handle's snapshot.
 * - `tick()`: one animation frame while playing, and the Step button (after a pause).
 *   Must advance the handle; the base calls `refresh()` afterwards. `this.playing`
 *   tells a frame from a Step.
 * - `restart()`: the Restart button, after the error box is cleared. Must return the
 *   handle to its start with the current settings; the base calls `refresh()` afterwards.
 * - `resetToPresets()`: the Reset button, after a pause and after this widget's keys are
 *   removed from the hash. Must put every control back to the attributes' presets, rebuild
 *   or reconfigure the handle, and call `refresh()` itself.
 * - `persist()`: called by Copy link before it reads the URL (and by the widget itself
 *   after a change). Must store the current settings with `saveState()`.
 * - `autoplay()`: asked once after `setup()`. Returns whether to start playing; the
 *   default plays unless the element has a `paused` attribute.
 *
 * Public state: `this.wasm` (the wasm module, read-only, set before `setup()`),
 * `this.handle` (the widget's wasm object, set by `setup()`), `this.playing`; and
 * `refresh()`, which a subclass (or a script holding the element) calls after changing
 * the handle. The rest of the machinery is private to this class.
 */
export class InloopWidget extends HTMLElement {
  #built = false;
  #started = false;
  #playing = false;
  #raf = 0;
  #wasm = null;
  #canvases = [];
  #errorBox = null;
  #live = null;
  #playButton = null;
  #resize = null;
  #onScheme = () => this.#redraw();

  /** The widget's wasm object; `setup()` sets it, and nothing is drawn before. */
  handle = null;

  /** Prefix of this widget's keys in the URL hash. */
  get ns() {
    return this.getAttribute("ns") || this.constructor.ns;
  }

  /** The wasm module, once loaded (set before `setup()` is called). */
  get wasm() {
    return this.#wasm;
  }

  /** Whether the animation loop is running. */
  get playing() {
    return this.#playing;
  }

  connectedCallback() {
    if (this.#built) return;
    this.#built = true;
    this.classList.add("inloop-widget");
    this.#errorBox = el("div", { class: "widget-error", role: "alert", hidden: true });
    this.#live = el("p", { class: "live-summary", "aria-live": "polite" });
    this.build();
    this.append(this.#errorBox, this.#live);
    this.#live.textContent = "Loading when this widget scrolls into view…";
    const io = new IntersectionObserver((entries) => {
      if (entries.some((e) => e.isIntersecting)) {
        io.disconnect();
        this.#start();
      }
    });
    io.observe(this);
    mediaQueries().darkScheme.addEventListener("change", this.#onScheme);
    this.#resize = new ResizeObserver(() => this.#sizeCanvases());
  }

  disconnectedCallback() {
    this.pause();
    mediaQueries().darkScheme.removeEventListener("change", this.#onScheme);
    this.#resize?.disconnect();
  }

  // ---------------------------------------------------------------- presets and the hash

  /** Preset value: the URL hash first, then the attribute, then the default. */
  preset(key, fallback) {
    const fromHash = readKey(this.ns, key);
    if (fromHash !== undefined) return fromHash;
    const attr = this.getAttribute(key);
    if (attr !== null) return attr;
    return fallback;
  }

  /** Stores this widget's settings in the hash (other widgets' keys are kept). */
  saveState(entries) {
    saveNamespace(this.ns, entries);
  }

  /** Removes this widget's settings from the hash. */
  clearState() {
    clearNamespace(this.ns);
  }

  // ---------------------------------------------------------------- building blocks for build()

  /** A labelled range slider with its live output. */
  slider({ key, label, min, max, step, value, format }) {
    const id = nextId(`${this.ns}-${key}`);
    const input = el("input", { type: "range", id, min, max, step, value, name: key });
    const output = el("output", { for: id });
    const wrap = el("div", { class: "control slider" }, [
      el("label", { for: id, text: label }),
      input,
      output,
    ]);
    const show = () => {
      output.textContent = format(Number(input.value));
      input.setAttribute("aria-valuetext", output.textContent);
    };
    show();
    input.addEventListener("input", show);
    return { wrap, input, output, show };
  }

  /** A button whose click runs `onClick` under `guard`. */
  button(text, onClick, attrs = {}) {
    const b = el("button", { type: "button", ...attrs, text });
    b.addEventListener("click", () => this.guard(onClick));
    return b;
  }

  /** A labelled number tile; `value` is the element to write. */
  tile(label, key) {
    const value = el("span", { class: "tile-value", "data-tile": key, text: "–" });
    const node = el("div", { class: "tile" }, [el("span", { class: "tile-label", text: label }), value]);
    return { node, value };
  }

  /** A canvas the base keeps at the device-pixel size of its CSS box. */
  canvas(label, cls = "") {
    const c = el("canvas", { role: "img", "aria-label": label, class: cls });
    this.#canvases.push(c);
    return c;
  }

  /** Common buttons: Copy link and Reset (to the page's presets). */
  linkButtons() {
    const copy = this.button("Copy link", async () => {
      this.persist();
      const url = location.href;
      try {
        await navigator.clipboard.writeText(url);
        this.say(`Link copied: ${url}`);
      } catch {
        this.say(`Copy this link: ${url}`);
      }
    }, { "data-action": "copy-link" });
    const reset = this.button("Reset", () => {
      this.pause();
      this.clearState();
      this.resetToPresets();
    }, { "data-action": "reset-settings", title: "Back to this widget's preset settings" });
    return [copy, reset];
  }

  /** Play/Pause, Step and Restart buttons wired to tick() and restart(). */
  transportButtons(stepLabel = "Step") {
    this.#playButton = this.button("Play", () => this.togglePlay(), {
      "aria-pressed": "false",
      "data-action": "play",
    });
    const step = this.button(stepLabel, () => {
      this.pause();
      this.tick();
      this.refresh();
    }, { "data-action": "step" });
    const restart = this.button("Restart", () => {
      this.clearError();
      this.restart();
      this.refresh();
    }, { "data-action": "restart" });
    return [this.#playButton, step, restart];
  }

  // ---------------------------------------------------------------- messages and errors

  /** Writes the live summary (read out by screen readers). */
  say(text) {
    this.#live.textContent = text;
  }

  /** Shows `e` in this widget's error box and stops its animation. */
  showError(e) {
    const message = e && e.message ? e.message : String(e);
    this.#errorBox.hidden = false;
    this.#errorBox.textContent = `This widget hit a problem: ${message}`;
    this.pause();
  }

  clearError() {
    this.#errorBox.hidden = true;
    this.#errorBox.textContent = "";
  }

  /** Runs `fn`, showing any error inside this widget rather than breaking the page. */
  guard(fn) {
    try {
      const out = fn();
      if (out && typeof out.catch === "function") out.catch((e) => this.showError(e));
      return out;
    } catch (e) {
      this.showError(e);
      return undefined;
    }
  }

  // ---------------------------------------------------------------- life cycle

  async #start() {
    if (this.#started) return;
    this.#started = true;
    try {
      this.#wasm = await loadWasm();
      this.setup();
      for (const c of this.#canvases) this.#resize.observe(c);
      this.#sizeCanvases();
      this.refresh();
      this.dataset.ready = "true";
      if (!mediaQueries().reducedMotion.matches && this.autoplay()) this.play();
    } catch (e) {
      this.showError(e);
    }
  }

  /** Whether to play after setup (unless reduced motion is requested). */
  autoplay() {
    return !this.hasAttribute("paused");
  }

  #sizeCanvases() {
    const dpr = window.devicePixelRatio || 1;
    let changed = false;
    for (const c of this.#canvases) {
      const w = Math.max(1, Math.round(c.clientWidth * dpr));
      const h = Math.max(1, Math.round(c.clientHeight * dpr));
      if (c.width !== w || c.height !== h) {
        c.width = w;
        c.height = h;
        changed = true;
      }
    }
    if (changed && this.dataset.ready) this.#redraw();
  }

  #redraw() {
    if (!this.handle) return;
    this.guard(() => this.draw(window.devicePixelRatio || 1, mediaQueries().darkScheme.matches));
  }

  /** Redraws and updates tiles, labels and the live summary. */
  refresh() {
    this.#redraw();
    this.guard(() => this.update());
  }

  // ---------------------------------------------------------------- animation

  play() {
    if (this.#playing) return;
    this.#playing = true;
    this.#playButton?.setAttribute("aria-pressed", "true");
    if (this.#playButton) this.#playButton.textContent = "Pause";
    const frame = () => {
      if (!this.#playing) return;
      const ok = this.guard(() => {
        this.tick();
        return true;
      });
      if (!ok) return;
      this.refresh();
      this.#raf = requestAnimationFrame(frame);
    };
    this.#raf = requestAnimationFrame(frame);
  }

  pause() {
    this.#playing = false;
    if (this.#raf) cancelAnimationFrame(this.#raf);
    this.#raf = 0;
    this.#playButton?.setAttribute("aria-pressed", "false");
    if (this.#playButton) this.#playButton.textContent = "Play";
  }

  togglePlay() {
    if (this.#playing) this.pause();
    else this.play();
  }
}
