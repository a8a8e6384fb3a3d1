// The base class of the three widgets. Importing this module defines nothing: the page's
// entry point (inloop.mjs) registers the elements.
//
// The class keeps the life cycle (the start, Retry, refresh, a host's attribute change) and
// the hooks' defaults, and delegates each other concern to a controller under lib/ holding
// its own state: presets.mjs, theme.mjs, canvases.mjs, status.mjs (messages and errors),
// slice.mjs (sliced runs), player.mjs, export-controller.mjs, controls.mjs, embedding.mjs
// (what a host meets). None of those modules imports this one.

import { loadPageWasm } from "../lib/wasm.mjs";
import { Presets } from "../lib/presets.mjs";
import { Theme, mediaQueries } from "../lib/theme.mjs";
import { Canvases } from "../lib/canvases.mjs";
import { Status } from "../lib/status.mjs";
import { SlicedRuns } from "../lib/slice.mjs";
import { Player } from "../lib/player.mjs";
import { Exporter } from "../lib/export-controller.mjs";
import { SeedControls, button, slider, tile } from "../lib/controls.mjs";
import { applyPanels, keepFallback, reflect, suppressHostShortcuts } from "../lib/embedding.mjs";

/** A widget starts (and the wasm is fetched) once it comes this close to the viewport. */
const START_MARGIN = "300px 0px";

/**
 * Gives `cls` a property per attribute of `cls.attributes` ({ name: "number" | "string" |
 * "boolean" }) and per base attribute (panels, theme, ns, hash, paused): reading one reads
 * the attribute (a number, a string or a boolean; null when absent), writing one sets or
 * removes it. Called once per element class by its module.
 */
export function reflectAttributes(cls) {
  reflect(cls, { ...InloopWidget.baseAttributes, ...cls.attributes });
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
 * - `loadModule()`: returns (a promise of) the wasm module the widget uses; the default is
 *   the page's module (`loadPageWasm()`); the Clinic loads its own.
 * - `setup()`: called once by the base, when the widget first scrolls into view, after
 *   `this.wasm` is set. Must set `this.handle` to the widget's wasm object (built from the
 *   presets); it may return a promise, which the base awaits. A subclass may call it again
 *   to rebuild the handle (the trainer's and the lab's `resetToPresets` do). The base then
 *   sizes the canvases, calls `refresh()`, sets `data-ready="true"` and, unless reduced
 *   motion is requested, starts playing if `autoplay()` says so.
 * - `reseed(seed)`: the New seed button, after `seed` was drawn from the browser's entropy
 *   (the wasm module's `newSeed`) and shown. Must store it in the hash (`persist()`) and
 *   rerun the widget on it, so the link reproduces the view.
 * - `draw(dpr, dark)`: called whenever the pixels may be stale: by `refresh()`, after a
 *   canvas backing store was resized, when the colour scheme changes, and when a canvas
 *   skipped off screen scrolls into view; only once `this.handle` is set. Must paint every
 *   canvas for which `paintable(canvas)` is true from the handle at device-pixel ratio
 *   `dpr`, in the dark palette if `dark` (the widget's theme: see below); must not change text.
 * - `update()`: called by `refresh()` right after `draw`. Must write the tiles, the
 *   canvases' aria-labels and the live summary (`say()`) from the handle's snapshot.
 * - `tick()`: one update while playing. Must advance the handle by at most what fits in a
 *   slice of the main thread (`WorkMeter`, lib/slice.mjs); the base calls `refresh()`
 *   afterwards (in the next frame when the steps and the last drawing together take
 *   over lib/player.mjs's SPLIT_UPDATE_MS). While playing, the base updates once per animation frame unless an
 *   update and its drawing take so long that the page would render fewer than 30 frames
 *   a second: it then updates every k-th frame (the widget's step rate falls, the page
 *   keeps rendering) and says so in the widget (`.pace-note`).
 * - `step()`: the Step button, after a pause. The default runs `tick()` and `refresh()`;
 *   a widget whose Step is long work returns `this.runSliced(...)` (one slice a frame).
 * - `teardown()`: before Retry rebuilds the widget (Retry then runs `setup()` again as at
 *   the start). The default frees `this.handle` and clears it; a widget holding more (a
 *   worker, buttons made in `setup()`) releases that too.
 * - `restart()`: the Restart button, after the error box is cleared. Must return the
 *   handle to its start with the current settings; the base calls `refresh()` afterwards.
 * - `resetToPresets()`: the Reset button, after a pause and after this widget's keys are
 *   removed from the hash. Must put every control back to the attributes' presets, rebuild
 *   or reconfigure the handle, and call `refresh()` itself.
 * - `persist()`: called by Copy link before it reads the URL (and by the widget itself
 *   after a change). Must store the current settings with `saveState()`.
 * - `autoplay()`: asked once after `setup()`. Returns whether to start playing; the
 *   default plays unless the element has a `paused` attribute.
 * - `get state()`: the widget's settings as a plain object (what its link stores); the
 *   base dispatches a `change` CustomEvent with it as `detail` whenever it changes.
 * - `numbers()`: the tiles' numbers, `[{ key, label, value }]` (`key` the tile's
 *   `data-tile`, `value` the full-precision number), for the CSV export.
 *
 * For hosts (docs/README "Embedding"): the attributes `panels`, `theme`, `ns` and `hash`, a
 * property per attribute, and the author's own children (an image and its caption) shown
 * until the widget starts: see lib/embedding.mjs's module comment.
 *
 * Public state: `this.wasm` (the wasm module, read-only, set before `setup()`),
 * `this.handle` (the widget's wasm object, set by `setup()`), `this.playing`; and
 * `refresh()`, which a subclass (or a script holding the element) calls after changing
 * the handle. The rest of the machinery is private to this class and its controllers.
 *
 * Failures: no failure leaves a widget dead without a word; a hook or an action that
 * throws shows its message in this widget's error box, with Retry (lib/status.mjs).
 */
export class InloopWidget extends HTMLElement {
  /** The attributes every widget has (see the class comment), by type. */
  static baseAttributes = { panels: "string", theme: "string", ns: "string", hash: "string", paused: "boolean" };
  /** A subclass's own preset attributes, by type (its properties come from reflectAttributes). */
  static attributes = {};
  /** A subclass's panel names, in order (what `panels` may name). */
  static panelNames = [];
  /**
   * The keys of a widget's state (its hash keys) that a preset attribute sets, where they
   * are not the attribute's own name (the Clinic's `sigma-hit` sets `sigma`): a host that
   * sets that attribute replaces the reader's choice of those keys and of no other.
   */
  static presetKeys = {};

  static get observedAttributes() {
    return [...Object.keys(InloopWidget.baseAttributes), ...Object.keys(this.attributes)];
  }

  #built = false;
  #fallback = null;
  #started = false;
  #wasm = null;
  #presets = new Presets(this);
  #theme = new Theme(this);
  #status = new Status(this);
  #canvases = new Canvases(this, (fn) => this.#status.attempt(fn));
  #sliced = new SlicedRuns(this);
  #player = new Player(this, { stopWork: () => this.#sliced.end(), flushSpeech: () => this.#status.speakAll() });
  #exporter = new Exporter(this, this.#canvases, this.#presets);
  #seed = new SeedControls(this);
  /** The controllers told when the widget is disconnected, in this order. */
  #controllers = [this.#player, this.#theme, this.#canvases];

  /** The widget's wasm object; `setup()` sets it, and nothing is drawn before. */
  handle = null;

  /** Prefix of this widget's keys in the URL hash (see the class comment). */
  get ns() {
    return this.getAttribute("ns") || this.#presets.autoNs || this.constructor.ns;
  }
  set ns(value) {
    if (value === null || value === undefined) this.removeAttribute("ns");
    else this.setAttribute("ns", String(value));
  }

  constructor() {
    super();
    // The controls' own change events stay inside the widget: a listener on the element
    // hears only the widget's `change` (a CustomEvent whose detail is the state).
    this.addEventListener("change", (e) => {
      if (e.target !== this) e.stopImmediatePropagation();
    });
  }

  /** The widget's current settings (a copy of the last `change` event's detail). */
  get state() {
    return {};
  }

  /** The tiles' numbers for the CSV export (see the class comment). */
  numbers() {
    return [];
  }

  /** The wasm module, once loaded (set before `setup()` is called). */
  get wasm() {
    return this.#wasm;
  }

  /** Whether the animation loop is running. */
  get playing() {
    return this.#player.playing;
  }

  connectedCallback() {
    if (this.#built) return;
    this.#built = true;
    this.classList.add("inloop-widget");
    suppressHostShortcuts(this);
    this.#presets.claimNs();
    this.#fallback = keepFallback(this);
    this.#theme.hostConnected();
    this.#canvases.hostConnected();
    this.#status.hostConnected();
    this.#player.hostConnected();
    this.build();
    this.append(...this.#status.boxes, this.#player.paceNote, this.#status.live);
    // An unknown panel is the host's mistake, not a passing failure: only a fix and Retry clear it.
    try {
      applyPanels(this, this.constructor.panelNames);
    } catch (e) {
      this.showError(e, { sticky: true });
    }
    this.#status.live.textContent = "Loading when this widget scrolls into view…";
    // The wasm is fetched when the first widget comes near the viewport, once per page.
    const io = new IntersectionObserver((entries) => {
      if (entries.some((e) => e.isIntersecting)) {
        io.disconnect();
        this.#start();
      }
    }, { rootMargin: START_MARGIN });
    io.observe(this);
  }

  disconnectedCallback() {
    for (const c of this.#controllers) c.hostDisconnected();
  }

  // ---------------------------------------------------------------- presets and the hash

  /** Preset value: the reader's choice, else the attribute, else `fallback` (lib/presets.mjs). */
  preset(key, fallback) {
    return this.#presets.preset(key, fallback);
  }

  /** A whole-number attribute in [1, `max`] for build(), noted when clamped (lib/presets.mjs). */
  countAttribute(name, fallback, max) {
    return this.#presets.countAttribute(name, fallback, max);
  }

  /** Stores this widget's settings in the hash (other widgets' keys are kept). */
  saveState(entries) {
    this.#presets.save(entries);
  }

  /** Removes this widget's settings from the hash. */
  clearState() {
    this.#presets.clear();
  }

  // ---------------------------------------------------------------- hosts

  /** Marks `node` as the panel `name` (which `panels` may show or hide) and returns it. */
  panel(name, node) {
    node.dataset.panel = name;
    return node;
  }

  /** The host switched theme (or the reader's scheme changed): repaint in the new palette. */
  themeChanged() {
    if (this.#theme.resolve()) this.#canvases.redraw();
  }

  /** Paints every canvas now, on screen or not (printing). */
  paintAll() {
    if (!this.dataset.ready) return;
    this.#canvases.paintAll();
  }

  /** Dispatches `change` (detail: the state) when the state differs from the last one sent. */
  emitChange() {
    this.#presets.emitChange();
  }

  /**
   * A host set an attribute. A preset set after the start applies, even when the attribute
   * already held that value (a notebook's Python setting a trait back to its first value
   * after the reader moved the slider) unless the widget shows it already; it replaces the
   * reader's choice of that setting only: the widget goes back to its presets
   * (`resetToPresets`), where the other settings the reader chose still come first.
   */
  attributeChangedCallback(name, old, value) {
    if (!this.#built) return;
    const preset = !(name in InloopWidget.baseAttributes);
    if (old === value && !(preset && value !== null && this.dataset.ready && !this.#presets.shows(name, value))) return;
    if (name === "panels") return void this.guard(() => applyPanels(this, this.constructor.panelNames));
    if (name === "theme") return void this.themeChanged();
    if (name === "ns" || name === "hash" || name === "paused" || !this.dataset.ready) return;
    this.guard(() => {
      this.#presets.forget(name);
      this.pause();
      return this.resetToPresets();
    });
  }

  // ---------------------------------------------------------------- export and links

  /** The Export buttons: each shown plot as PNG and as SVG, the numbers and settings as CSV. */
  exportButtons() {
    return this.#exporter.exportButtons();
  }

  /** Downloads every shown, drawn canvas as `<ns>-<name>.png` (its name: data-export). */
  exportPng() {
    return this.#exporter.exportPng();
  }

  /**
   * The plot drawn on `canvas` (its `data-export` name) as an SVG document's text, at the
   * canvas's CSS size: the handle's `svg`, which draws it with the canvas's code through
   * plotters' SVG backend and measures its labels with the canvas.
   */
  svg(canvas, dpr, dark) {
    return this.handle.svg(canvas.dataset.export, canvas, canvas.clientWidth, canvas.clientHeight, dpr, dark);
  }

  /** Downloads every shown plot as `<ns>-<name>.svg`, the same plots the PNG button saves. */
  exportSvg() {
    return this.#exporter.exportSvg();
  }

  /** Downloads `<ns>.csv`: the settings, then each tile's number and the text it shows. */
  exportCsv() {
    return this.#exporter.exportCsv();
  }

  /** Common buttons: Copy link and Reset (to the page's presets). */
  linkButtons() {
    return this.#exporter.linkButtons();
  }

  // ---------------------------------------------------------------- building blocks for build()

  /** A labelled range slider with its output, disabled without `min`/`max` until `configure({ min, max, step, value })`. */
  slider(options) {
    return slider(this.ns, options);
  }

  /** A button whose click runs `onClick` under `guard`. */
  button(text, onClick, attrs = {}) {
    return button((fn) => this.guard(fn), text, onClick, attrs);
  }

  /** A labelled number tile; `value` is the element to write. */
  tile(label, key) {
    return tile(label, key);
  }

  /** Whether `draw()` should paint `canvas` now (on or near the screen, or never painted: lib/canvases.mjs). */
  paintable(canvas) {
    return this.#canvases.paintable(canvas);
  }

  /** A canvas the base keeps at the device-pixel size of its CSS box. */
  canvas(label, cls = "", name = "plot") {
    return this.#canvases.create(label, cls, name);
  }

  /** The New seed button (a seed from the browser's entropy, handed to `reseed()`) and the seed's output. */
  seedControls() {
    return this.#seed.controls();
  }

  /** Names the seed in use beside the New seed button. */
  showSeed(seed) {
    this.#seed.show(seed);
  }

  /** The wasm module this widget uses (see the class comment). */
  loadModule() {
    return loadPageWasm();
  }

  /** Play/Pause, Step and Restart buttons wired to tick() and restart(). */
  transportButtons(stepLabel = "Step") {
    return this.#player.transportButtons(stepLabel);
  }

  // ---------------------------------------------------------------- messages and errors

  /** Writes the live summary (read out by screen readers; at most once a second while playing). */
  say(text) {
    this.#status.say(text);
  }

  /** Sets `node`'s attribute `name` (its text if null) for screen readers, throttled while playing (lib/status.mjs). */
  label(node, name, text) {
    this.#status.label(node, name, text);
  }

  /** Shows `e` in the error box with Retry and pauses; `{ sticky: true }`: until Retry (lib/status.mjs). */
  showError(e, options) {
    this.#status.showError(e, options);
  }

  /** Hides the error box. */
  clearError() {
    this.#status.clearError();
  }

  /** Shows `text` in the note box under `key` (a later note with that key replaces it). */
  note(key, text) {
    this.#status.note(key, text);
  }

  /** Removes the note under `key`. */
  clearNote(key) {
    this.#status.clearNote(key);
  }

  /**
   * Runs `fn`, showing its error (thrown or rejected) inside this widget; a success clears
   * a non-sticky error unless `{ recovers: false }` (lib/status.mjs).
   */
  guard(fn, options) {
    return this.#status.guard(fn, options);
  }

  /**
   * Runs `total` units of `run(n)` in slices sized by `meter`, one an animation frame
   * (lib/slice.mjs's SlicedRuns); resolves to false when a pause, Play or another run ended it.
   */
  runSliced(total, meter, run, cap = Infinity) {
    return this.#sliced.run(total, meter, run, cap);
  }

  /** The Step button's work (see the class comment). */
  step() {
    this.tick();
    this.refresh();
  }

  /** Releases what `setup()` built, before Retry runs it again (see the class comment). */
  teardown() {
    const h = this.handle;
    this.handle = null;
    h?.free?.();
  }

  /**
   * Rebuilds this widget after a failure: pauses, tears it down, and starts it again as
   * when it first scrolled into view (the module, `setup()`, sizing, a refresh). The
   * other widgets are not touched.
   */
  async retry() {
    this.pause();
    this.clearError();
    try {
      this.teardown();
    } catch {
      // A handle that cannot be freed (a module that died) is dropped all the same.
      this.handle = null;
    }
    delete this.dataset.ready;
    this.#started = false;
    await this.#start();
  }

  // ---------------------------------------------------------------- life cycle

  async #start() {
    if (this.#started) return;
    this.#started = true;
    this.#presets.noteMalformedHash(InloopWidget);
    try {
      this.#wasm = await this.loadModule();
      await this.setup();
      // The first drawing (its code's first run: tens of ms) is a task of its own, not
      // the tail of setup's (a timer, not a frame: a hidden tab starts its widgets too).
      await new Promise((resolve) => setTimeout(resolve, 0));
      this.#canvases.observe();
      this.#canvases.size();
      this.refresh();
      this.dataset.ready = "true";
      if (this.#fallback) this.#fallback.hidden = true;
      this.emitChange();
      if (!mediaQueries().reducedMotion.matches && this.autoplay()) this.play();
    } catch (e) {
      this.showError(e, { sticky: true });
    }
  }

  /** Whether to play after setup (unless reduced motion is requested). */
  autoplay() {
    return !this.hasAttribute("paused");
  }

  /**
   * Redraws and updates tiles, labels and the live summary. When both succeed and no
   * error was shown meanwhile, a non-sticky error shown before is cleared.
   */
  refresh() {
    const status = this.#status;
    const seq = status.errorSeq;
    this.#canvases.redraw();
    status.throttled(this.#player.playing, () => status.attempt(() => this.update()));
    this.emitChange();
    status.recovered(seq);
  }

  // ---------------------------------------------------------------- animation

  /** Starts the animation loop (see the class comment's `tick()`). */
  play() {
    this.#player.play();
  }

  /** Stops the animation loop and the sliced run under way. */
  pause() {
    this.#player.pause();
  }

  /** Play when paused, pause when playing. */
  togglePlay() {
    this.#player.toggle();
  }
}
