// The base class of the three widgets. Importing this module defines nothing: the page's
// entry point (inloop.mjs) registers the elements.

import { loadPageWasm } from "../lib/wasm.mjs";
import { clearNamespace, hasAnchor, malformedParts, quote, readHash, readKey, saveNamespace, stateUrl } from "../lib/hash.mjs";
import { el, nextId, setAttr, setText } from "../lib/dom.mjs";
import { downloadBlob, toCsv } from "../lib/export.mjs";
import { nextFrame } from "../lib/slice.mjs";
import { withCssomStyles } from "../lib/csp.mjs";

/** A playing widget's text for screen readers changes at most this often (ms). */
const SPEAK_EVERY_MS = 1000;
/** The page should render at least this many frames a second while a widget plays. */
const MIN_PAGE_FPS = 30;
/** The display's frame interval the pacing assumes (60 Hz). */
const FRAME_MS = 1000 / 60;
/** How many recent frames of each kind (update, idle) the pacing averages. */
const PACE_WINDOW = 30;
/** A playing update whose steps and drawing would last longer (ms) is split over two frames. */
const SPLIT_UPDATE_MS = 25;
/** The most frames one update of a playing widget may be spread over. */
const MAX_FRAMES_PER_UPDATE = 12;
/** How often a sliced run (a long Step) shows its progress (ms). */
const SLICED_REFRESH_MS = 100;
/** The longest error message a widget shows (a message may echo a huge input). */
const MESSAGE_MAX = 600;

/** Malformed parts of the hash that belong to no widget, already noted by one (each is noted once per page). */
const notedOrphans = new Set();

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

/**
 * The notebook hosts' own theme signal, where the host sets no --inloop-theme: JupyterLab's
 * body[data-jp-theme-light], marimo's body class (dark-theme / light-theme) or its
 * body[data-theme]. Null when the page gives none.
 */
function notebookTheme() {
  const body = document.body;
  if (!body) return null;
  const jp = body.dataset.jpThemeLight;
  if (jp === "true" || jp === "false") return jp === "true" ? "light" : "dark";
  if (body.classList.contains("dark-theme")) return "dark";
  if (body.classList.contains("light-theme")) return "light";
  const t = body.dataset.theme;
  return t === "dark" || t === "light" ? t : null;
}

/** A widget starts (and the wasm is fetched) once it comes this close to the viewport. */
const START_MARGIN = "300px 0px";

/** Widgets listening for a host's theme switch (a class or attribute on html or body). */
const themed = new Set();
let themeObserver = null;
function watchHostTheme(widget) {
  themed.add(widget);
  if (themeObserver) return;
  themeObserver = new MutationObserver(() => {
    for (const w of themed) w.themeChanged();
  });
  const opts = { attributes: true, attributeFilter: ["class", "style", "data-theme", "data-jp-theme-light"] };
  themeObserver.observe(document.documentElement, opts);
  if (document.body) themeObserver.observe(document.body, opts);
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

/** "sigma-hit" -> "sigmaHit". */
const camel = (name) => name.replace(/-([a-z])/g, (_, c) => c.toUpperCase());

/**
 * Gives `cls` a property per attribute of `cls.attributes` ({ name: "number" | "string" |
 * "boolean" }) and per base attribute (panels, theme, ns, hash, paused): reading one reads
 * the attribute (a number, a string or a boolean; null when absent), writing one sets or
 * removes it. Called once per element class by its module.
 */
export function reflectAttributes(cls) {
  const all = { ...InloopWidget.baseAttributes, ...cls.attributes };
  for (const [name, type] of Object.entries(all)) {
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
 *   over SPLIT_UPDATE_MS). While playing, the base updates once per animation frame unless an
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
 * For hosts (docs/README "Embedding"): `panels="a,b"` shows only the named panels (each
 * subclass marks its parts with `panel(name, node)`; the slider always shows), `theme`
 * ("dark" / "light"; default: the host's `--inloop-theme` custom property, else the
 * reader's colour scheme), `ns` (the hash prefix; a second widget of a kind on a page
 * gets its own, "clinic-2"), `hash` (how the state meets the URL: "on", the default, keeps
 * it in the hash but never replaces a heading anchor there, keeping the state in memory
 * while one is; "link", a book's, reads a shared link's state once and otherwise keeps it
 * in memory, the address bar untouched; "off", a notebook's, never reads or writes it;
 * Copy link gives a link that restores the state in every mode but "off"), and the
 * author's own children (an image and its caption) shown until the widget starts.
 * Every attribute has a property (`reflectAttributes`); setting a preset attribute
 * after the start (even to the value it held) resets the widget to its presets, where
 * the settings the reader chose since (the hash, or in memory with `hash="off"`) still
 * come first, except the one the attribute sets.
 *
 * Public state: `this.wasm` (the wasm module, read-only, set before `setup()`),
 * `this.handle` (the widget's wasm object, set by `setup()`), `this.playing`; and
 * `refresh()`, which a subclass (or a script holding the element) calls after changing
 * the handle. The rest of the machinery is private to this class.
 *
 * Failures: no failure leaves a widget dead without a word. A hook or an action that
 * throws (or rejects) shows its message in this widget's error box, with a Retry button
 * that tears the widget down and starts it again (`retry()`); the other widgets keep
 * running. The message clears by itself once an action or a refresh succeeds again (a
 * failed weights load, then a good slider move), unless it was shown as `sticky` (the
 * start, a background stage), which only Retry clears. Notes that are not failures (a
 * part of the link ignored, an attribute clamped) go to the note box (`note()`).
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
  #autoNs = null;
  #fallback = null;
  #lastState = null;
  /**
   * The reader's choices (what `saveState` stored), kept in memory in every hash mode: the
   * presets read them (before a shared link's with hash="link", alone with "off", and with
   * "on" while a heading anchor holds the hash), so a choice outlives a host's change of
   * another attribute.
   */
  #chosen = new Map();
  /** hash="link": the link's keys no longer read (forgotten, or every key after a Reset). */
  #linkIgnored = new Set();
  #linkReset = false;
  #forcePaint = false;
  #started = false;
  #playing = false;
  #raf = 0;
  #wasm = null;
  #canvases = [];
  /** Canvases on screen (or near it), and those skipped off screen since their last paint. */
  #onScreen = new Set();
  #stale = new Set();
  /** Canvases holding a drawing at their current backing size (a resize clears one). */
  #painted = new WeakSet();
  #visibility = null;
  #errorBox = null;
  #errorText = null;
  #noteBox = null;
  #notes = new Map();
  /** Counts the errors shown: an action that saw none clears the box when it succeeds. */
  #errorSeq = 0;
  #errorSticky = false;
  /** Counts the sliced runs started: a pause, Play or a new Step ends the one under way. */
  #sliceToken = 0;
  #live = null;
  #playButton = null;
  #resize = null;
  #seedOutput = null;
  #unwatchRatio = null;
  #paceNote = null;
  /** Animation frames per update while playing. */
  #framesPerUpdate = 1;
  /** The durations of the last PACE_WINDOW update frames and idle frames (ms). */
  #updateFrames = [];
  #idleFrames = [];
  /** The times of the last updates while playing (for the rate the pace note states). */
  #updates = [];
  #notedAt = -Infinity;
  #lastSpoken = 0;
  #speakNow = true;
  #unspoken = new Map();
  #onScheme = () => this.themeChanged();

  /** The widget's wasm object; `setup()` sets it, and nothing is drawn before. */
  handle = null;

  /** Prefix of this widget's keys in the URL hash (see the class comment). */
  get ns() {
    return this.getAttribute("ns") || this.#autoNs || this.constructor.ns;
  }
  set ns(value) {
    if (value === null || value === undefined) this.removeAttribute("ns");
    else this.setAttribute("ns", String(value));
  }

  /** How this widget's settings meet the URL hash: "on" (the default), "link" or "off" (see the class comment). */
  get #hashMode() {
    const mode = this.getAttribute("hash");
    return mode === "off" || mode === "link" ? mode : "on";
  }

  /** hash="link": the shared link's value of `key`, unless forgotten. */
  #linkValue(key) {
    if (this.#linkReset || this.#linkIgnored.has(key)) return undefined;
    return readKey(this.ns, key);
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
    return this.#playing;
  }

  connectedCallback() {
    if (this.#built) return;
    this.#built = true;
    this.classList.add("inloop-widget");
    // JupyterLab's command-mode shortcuts (Lumino) skip a key whose target, or an ancestor
    // below the first one marked data-lm-suppress-shortcuts, matches no binding's selector;
    // one binding's selector is ":focus" (ArrowRight), so the mark goes on each control as
    // it takes focus (a slider has it from the start): it keeps its arrow keys, Enter, Space.
    this.setAttribute("data-lm-suppress-shortcuts", "");
    this.addEventListener("focusin", (e) => {
      if (e.target instanceof Element && !e.target.hasAttribute("data-lm-suppress-shortcuts")) e.target.setAttribute("data-lm-suppress-shortcuts", "");
    });
    this.#claimNs();
    this.#keepFallback();
    this.#resolveTheme();
    watchHostTheme(this);
    watchPrint(this);
    this.#errorText = el("p", { class: "widget-error-text" });
    const retry = el("button", { type: "button", "data-action": "retry", text: "Retry" });
    retry.addEventListener("click", () => this.retry());
    this.#errorBox = el("div", { class: "widget-error", role: "alert", hidden: true }, [this.#errorText, retry]);
    this.#noteBox = el("div", { class: "widget-note", role: "status", hidden: true });
    this.#live = el("p", { class: "live-summary", "aria-live": "polite" });
    this.#paceNote = el("p", { class: "pace-note", hidden: true, "aria-live": "polite" });
    this.build();
    this.append(this.#noteBox, this.#errorBox, this.#paceNote, this.#live);
    // An unknown panel is the host's mistake, not a passing failure: only a fix and Retry clear it.
    try {
      this.#applyPanels();
    } catch (e) {
      this.showError(e, { sticky: true });
    }
    this.#live.textContent = "Loading when this widget scrolls into view…";
    // The wasm is fetched when the first widget comes near the viewport, once per page.
    const io = new IntersectionObserver((entries) => {
      if (entries.some((e) => e.isIntersecting)) {
        io.disconnect();
        this.#start();
      }
    }, { rootMargin: START_MARGIN });
    io.observe(this);
    mediaQueries().darkScheme.addEventListener("change", this.#onScheme);
    this.#resize = new ResizeObserver(() => this.#sizeCanvases());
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
        if (due && this.dataset.ready) this.#redraw();
      },
      { rootMargin: "50% 0px" },
    );
    this.#unwatchRatio = watchPixelRatio(() => this.#sizeCanvases());
  }

  disconnectedCallback() {
    this.pause();
    themed.delete(this);
    printing.delete(this);
    mediaQueries().darkScheme.removeEventListener("change", this.#onScheme);
    this.#resize?.disconnect();
    this.#visibility?.disconnect();
    this.#unwatchRatio?.();
  }

  // ---------------------------------------------------------------- presets and the hash

  /**
   * Preset value: the reader's choice first (with hash="on" the URL hash, or what the
   * widget kept in memory while a heading anchor held the hash; with "link" its memory,
   * then the shared link's; with "off" its memory), then the attribute, then the default.
   */
  preset(key, fallback) {
    const mode = this.#hashMode;
    const fromHash =
      mode === "on" ? (hasAnchor() ? this.#chosen.get(key) ?? readKey(this.ns, key) : readKey(this.ns, key))
      : mode === "link" ? this.#chosen.get(key) ?? this.#linkValue(key)
      : this.#chosen.get(key);
    if (fromHash !== undefined) return fromHash;
    const attr = this.getAttribute(key);
    if (attr !== null) return attr;
    return fallback;
  }

  /**
   * A whole-number attribute in [1, `max`] for build(): `fallback` when absent; when not
   * such a number, `fallback` with a note saying so; above `max`, `max` with a note.
   */
  countAttribute(name, fallback, max) {
    const raw = this.getAttribute(name);
    if (raw === null) return fallback;
    const n = Number(raw);
    const shown = quote(raw);
    if (raw.trim() === "" || !Number.isFinite(n) || n < 1) {
      this.note(name, `${name}="${shown}" is not a count from 1 to ${max}: using ${fallback}.`);
      return fallback;
    }
    if (n > max) {
      this.note(name, `${name}="${shown}" is above the maximum of ${max}: using ${max}.`);
      return max;
    }
    return Math.floor(n);
  }

  /** Stores this widget's settings in the hash (other widgets' keys are kept). */
  saveState(entries) {
    this.#chosen = new Map(Object.entries(entries).map(([k, v]) => [k, String(v)]));
    // A heading anchor in the hash stays: the state is then kept in memory (saveNamespace).
    if (this.#hashMode === "on") saveNamespace(this.ns, entries);
    this.clearNote("hash");
    this.emitChange();
  }

  /** Removes this widget's settings from the hash. */
  clearState() {
    this.#chosen.clear();
    if (this.#hashMode === "on") clearNamespace(this.ns);
    if (this.#hashMode === "link") this.#linkReset = true;
    this.clearNote("hash");
  }

  /** The state keys the preset attribute `name` sets (see `presetKeys`). */
  #keysOf(name) {
    return this.constructor.presetKeys[name] ?? [name];
  }

  /** Forgets the reader's choice of `keys` (in the hash or in memory); the other choices stay. */
  #forget(keys) {
    for (const k of keys) this.#chosen.delete(k);
    if (this.#hashMode === "link") for (const k of keys) this.#linkIgnored.add(k);
    if (this.#hashMode !== "on") return;
    const mine = new Map();
    for (const [k, v] of readHash()) if (k.startsWith(`${this.ns}.`)) mine.set(k.slice(this.ns.length + 1), v);
    if (!keys.some((k) => mine.has(k))) return;
    for (const k of keys) mine.delete(k);
    saveNamespace(this.ns, Object.fromEntries(mine));
  }

  /**
   * Whether the widget already shows `value` for the preset attribute `name`: every one of
   * its state keys present and equal to it (as numbers when both are), and at least one.
   */
  #shows(name, value) {
    let state;
    try {
      state = this.state;
    } catch {
      return false;
    }
    const keys = this.#keysOf(name).filter((k) => k in state);
    const same = (a, b) => String(a) === String(b) || (a !== null && b !== null && String(b).trim() !== "" && Number(a) === Number(b));
    return keys.length > 0 && keys.every((k) => same(state[k], value));
  }

  // ---------------------------------------------------------------- hosts

  /** A second widget of a kind without an `ns` attribute takes the next free prefix. */
  #claimNs() {
    if (this.hasAttribute("ns")) return;
    const base = this.constructor.ns;
    const taken = new Set(
      [...document.querySelectorAll(".inloop-widget")].filter((w) => w !== this && w.isConnected).map((w) => w.ns),
    );
    let ns = base;
    for (let k = 2; taken.has(ns); k++) ns = `${base}-${k}`;
    this.#autoNs = ns === base ? null : ns;
  }

  /** The author's children (an image and its caption) show until the widget has started. */
  #keepFallback() {
    const authored = [...this.childNodes].filter(
      (n) => n.nodeType === Node.ELEMENT_NODE || (n.nodeType === Node.TEXT_NODE && n.textContent.trim()),
    );
    if (!authored.length) return;
    this.#fallback = el("div", { class: "inloop-fallback" });
    this.#fallback.append(...this.childNodes);
    this.append(this.#fallback);
    this.classList.add("has-fallback");
  }

  /** Marks `node` as the panel `name` (which `panels` may show or hide) and returns it. */
  panel(name, node) {
    node.dataset.panel = name;
    return node;
  }

  /** Shows only the panels the `panels` attribute names (all when it is absent). */
  #applyPanels() {
    const names = this.constructor.panelNames;
    const attr = this.getAttribute("panels");
    const want = attr === null || !attr.trim() ? null : new Set(attr.split(",").map((p) => p.trim()).filter(Boolean));
    const unknown = want ? [...want].filter((p) => !names.includes(p)) : [];
    for (const node of this.querySelectorAll("[data-panel]")) node.hidden = want !== null && !want.has(node.dataset.panel);
    this.dataset.panels = want ? [...want].filter((p) => names.includes(p)).join(",") : names.join(",");
    if (unknown.length) {
      throw new Error(`panels="${attr}": no panel called ${unknown.map((p) => `'${p}'`).join(", ")}; this widget's panels are ${names.join(", ")}`);
    }
  }

  /**
   * The theme: the `theme` attribute, else the host's --inloop-theme, else a notebook's
   * theme (JupyterLab's, marimo's: notebookTheme), else the reader's scheme.
   */
  #resolveTheme() {
    const attr = (this.getAttribute("theme") || "").trim();
    const host = getComputedStyle(this).getPropertyValue("--inloop-theme").trim();
    const pick = (v) => (v === "dark" || v === "light" ? v : null);
    const theme = pick(attr) ?? pick(host) ?? notebookTheme() ?? (mediaQueries().darkScheme.matches ? "dark" : "light");
    const changed = this.dataset.theme !== theme;
    this.dataset.theme = theme;
    return changed;
  }

  /** The host switched theme (or the reader's scheme changed): repaint in the new palette. */
  themeChanged() {
    if (this.#resolveTheme()) this.#redraw();
  }

  /** Paints every canvas now, on screen or not (printing). */
  paintAll() {
    if (!this.dataset.ready) return;
    this.#forcePaint = true;
    try {
      this.#redraw();
    } finally {
      this.#forcePaint = false;
    }
  }

  /** Dispatches `change` (detail: the state) when the state differs from the last one sent. */
  emitChange() {
    if (!this.dataset.ready) return;
    let state;
    try {
      state = this.state;
    } catch {
      return;
    }
    const key = JSON.stringify(state);
    if (key === this.#lastState) return;
    const first = this.#lastState === null;
    this.#lastState = key;
    if (!first) this.dispatchEvent(new CustomEvent("change", { detail: state }));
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
    if (old === value && !(preset && value !== null && this.dataset.ready && !this.#shows(name, value))) return;
    if (name === "panels") return void this.guard(() => this.#applyPanels());
    if (name === "theme") return void this.themeChanged();
    if (name === "ns" || name === "hash" || name === "paused" || !this.dataset.ready) return;
    this.guard(() => {
      this.#forget(this.#keysOf(name));
      this.pause();
      return this.resetToPresets();
    });
  }

  /**
   * The Export buttons: each shown plot as PNG and as SVG, the tiles' numbers and the
   * settings as CSV.
   */
  exportButtons() {
    const png = this.button("PNG", () => this.exportPng(), {
      "data-action": "export-png",
      title: "Download each plot shown as a PNG image",
      "aria-label": "Download the plots as PNG",
    });
    const svg = this.button("SVG", () => this.exportSvg(), {
      "data-action": "export-svg",
      title: "Download each plot shown as an SVG drawing",
      "aria-label": "Download the plots as SVG",
    });
    const csv = this.button("CSV", () => this.exportCsv(), {
      "data-action": "export-csv",
      title: "Download the numbers shown as a CSV file",
      "aria-label": "Download the numbers as CSV",
    });
    return [png, svg, csv];
  }

  /** Downloads every shown, drawn canvas as `<ns>-<name>.png` (its name: data-export). */
  async exportPng() {
    this.paintAll();
    const shown = this.#canvases.filter((c) => !c.closest("[hidden]") && c.width > 1);
    for (const c of shown) {
      const blob = await new Promise((ok, fail) =>
        c.toBlob((b) => (b ? ok(b) : fail(new Error(`could not encode the ${c.dataset.export} plot as PNG`))), "image/png"),
      );
      downloadBlob(blob, `${this.ns}-${c.dataset.export || "plot"}.png`);
    }
    return shown.length;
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
    const dpr = window.devicePixelRatio || 1;
    const dark = this.dataset.theme === "dark";
    const shown = this.#canvases.filter((c) => !c.closest("[hidden]") && c.width > 1);
    const docs = shown.map((c) => [c.dataset.export || "plot", this.svg(c, dpr, dark)]);
    for (const [name, text] of docs) {
      downloadBlob(new Blob([text], { type: "image/svg+xml" }), `${this.ns}-${name}.svg`);
    }
    return docs.length;
  }

  /** Downloads `<ns>.csv`: the settings, then each tile's number and the text it shows. */
  exportCsv() {
    const rows = [["section", "key", "label", "value", "shown"]];
    for (const [k, v] of Object.entries(this.state)) rows.push(["setting", k, k, v, ""]);
    for (const { key, label, value } of this.numbers()) {
      const tile = this.querySelector(`[data-tile="${key}"]`);
      rows.push(["tile", key, label, value, tile ? tile.textContent : ""]);
    }
    downloadBlob(new Blob([toCsv(rows)], { type: "text/csv" }), `${this.ns}.csv`);
    return rows.length - 1;
  }

  /**
   * Notes the parts of the link this widget ignored (malformed percent-encoding): those
   * under its prefix, and those under no widget's prefix on the page if no widget has
   * noted them yet. Saving state rewrites the hash without them, and clears the note.
   */
  #noteMalformedHash() {
    const bad = malformedParts();
    if (!bad.length) return;
    const prefixes = new Set(
      [...document.querySelectorAll("*")].filter((n) => n instanceof InloopWidget).map((n) => n.ns),
    );
    const mine = bad.filter(({ raw, ns }) => {
      if (ns === this.ns) return true;
      if (prefixes.has(ns) || notedOrphans.has(raw)) return false;
      notedOrphans.add(raw);
      return true;
    });
    if (!mine.length) return;
    const list = mine.map(({ raw }) => `"${quote(raw)}"`).join(", ");
    const s = mine.length > 1 ? "s" : "";
    this.note("hash", `Ignored ${mine.length} part${s} of the link with malformed percent-encoding: ${list}. The rest of the link was used.`);
  }

  // ---------------------------------------------------------------- building blocks for build()

  /**
   * A labelled range slider with its live output. Its range may be set later with
   * `configure({ min, max, step, value })` (from the wasm module's constants, in `setup()`);
   * until then it is disabled unless `min` and `max` are given.
   */
  slider({ key, label, min, max, step, value, format }) {
    const id = nextId(`${this.ns}-${key}`);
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

  /** A canvas the base keeps at the device-pixel size of its CSS box. */
  canvas(label, cls = "", name = "plot") {
    const c = el("canvas", { role: "img", "aria-label": label, class: cls, "data-export": name });
    // Opaque (every drawing starts by filling its background): the compositor need not
    // blend it, which a phone without a GPU canvas feels on every frame.
    c.getContext("2d", { alpha: false });
    this.#canvases.push(c);
    return c;
  }

  /**
   * The New seed button and the output that names the seed in use: a click draws a seed
   * from the browser's entropy (the wasm module's `newSeed`, rand over getrandom) and
   * hands it to `reseed()`.
   */
  seedControls() {
    this.#seedOutput = el("output", { class: "seed", "data-seed": "" });
    const button = this.button("New seed", () => {
      const seed = this.wasm.newSeed();
      this.showSeed(seed);
      return this.reseed(seed);
    }, { "data-action": "new-seed", title: "Rerun on a seed drawn from this device's randomness" });
    return [button, this.#seedOutput];
  }

  /** Names the seed in use beside the New seed button. */
  showSeed(seed) {
    if (!this.#seedOutput) return;
    this.#seedOutput.textContent = `seed ${seed}`;
    this.#seedOutput.dataset.seed = String(seed);
  }

  /** Common buttons: Copy link and Reset (to the page's presets). */
  linkButtons() {
    const copy = this.button("Copy link", async () => {
      this.persist();
      const url = this.#hashMode === "off" || (this.#hashMode === "on" && !hasAnchor()) ? location.href : stateUrl(this.ns, this.#chosen);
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

  /** The wasm module this widget uses (see the class comment). */
  loadModule() {
    return loadPageWasm();
  }

  /** Play/Pause, Step and Restart buttons wired to tick() and restart(). */
  transportButtons(stepLabel = "Step") {
    this.#playButton = this.button("Play", () => this.togglePlay(), {
      "aria-pressed": "false",
      "data-action": "play",
    });
    const step = this.button(stepLabel, () => {
      this.pause();
      return this.step();
    }, { "data-action": "step" });
    const restart = this.button("Restart", () => {
      this.clearError();
      this.restart();
      this.refresh();
    }, { "data-action": "restart" });
    return [this.#playButton, step, restart];
  }

  // ---------------------------------------------------------------- messages and errors

  /** Writes the live summary (read out by screen readers; at most once a second while playing). */
  say(text) {
    this.label(this.#live, null, text);
  }

  /**
   * Sets an attribute of `node` (its text when `name` is null) for assistive technology:
   * at once when paused, at most once a second while playing (a screen reader cannot
   * follow a number that changes every frame, and each change costs the page a layout).
   */
  label(node, name, text) {
    if (!this.#speakNow) {
      this.#unspoken.set(node, [name, text]);
      return;
    }
    this.#unspoken.delete(node);
    if (name === null) setText(node, text);
    else setAttr(node, name, text);
  }

  #speakAll() {
    const pending = [...this.#unspoken];
    this.#unspoken.clear();
    for (const [node, [name, text]] of pending) {
      if (name === null) setText(node, text);
      else setAttr(node, name, text);
    }
  }

  /**
   * Shows `e` in this widget's error box (with Retry) and stops its animation. A `sticky`
   * error stays until Retry; any other clears once an action or a refresh succeeds.
   */
  showError(e, { sticky = false } = {}) {
    let message;
    try {
      message = e && typeof e.message === "string" && e.message ? e.message : String(e);
    } catch {
      message = "an error that cannot be printed";
    }
    if (message.length > MESSAGE_MAX) message = `${message.slice(0, MESSAGE_MAX)}…`;
    // Paused first: a pause may refresh (the lab's does), and that refresh must not count
    // as the recovery from this error.
    this.pause();
    this.#errorSeq += 1;
    this.#errorSticky ||= sticky;
    this.#errorBox.hidden = false;
    this.#errorText.textContent = `This widget hit a problem: ${message}`;
    this.dataset.error = this.#errorSticky ? "sticky" : "true";
  }

  /** Hides the error box. */
  clearError() {
    this.#errorBox.hidden = true;
    this.#errorText.textContent = "";
    this.#errorSticky = false;
    delete this.dataset.error;
  }

  /** Clears a non-sticky error once the widget works again: nothing failed since `seq`. */
  #recovered(seq) {
    if (seq !== this.#errorSeq || this.#errorSticky || this.#errorBox.hidden) return;
    if (this.handle && this.dataset.ready) this.clearError();
  }

  /** Shows `text` in the note box under `key` (a later note with that key replaces it). */
  note(key, text) {
    this.#notes.set(key, text);
    this.#showNotes();
  }

  /** Removes the note under `key`. */
  clearNote(key) {
    if (this.#notes.delete(key)) this.#showNotes();
  }

  #showNotes() {
    this.#noteBox.replaceChildren(...[...this.#notes].map(([key, text]) => el("p", { "data-note": key, text })));
    this.#noteBox.hidden = this.#notes.size === 0;
  }

  /**
   * Runs `fn`, showing any error (thrown, or a rejection of the promise it returns) inside
   * this widget rather than breaking the page; when it succeeds and no error was shown
   * meanwhile, a non-sticky error shown before is cleared (unless `recovers` is false: an
   * action that proves nothing about the widget, such as saving the link).
   */
  guard(fn, { recovers = true } = {}) {
    const seq = this.#errorSeq;
    const done = () => recovers && this.#recovered(seq);
    try {
      const out = fn();
      if (out && typeof out.then === "function") {
        out.then(done, (e) => this.showError(e));
      } else {
        done();
      }
      return out;
    } catch (e) {
      this.showError(e);
      return undefined;
    }
  }

  /** Runs `fn`, showing any error in this widget (no clearing: a part of a larger action). */
  #try(fn) {
    try {
      fn();
      return true;
    } catch (e) {
      this.showError(e);
      return false;
    }
  }

  /**
   * Runs `total` units of work as calls `run(n)`, each sized by `meter` (and at most `cap`
   * units) to fit a slice of the main thread, one call an animation frame; every
   * SLICED_REFRESH_MS a frame of its own refreshes the widget (so a frame computes or
   * draws, never both), and a last refresh shows the result. A Step of a million epochs
   * never blocks the page. Resolves to true when done, false when ended early by a pause,
   * Play, Restart, Reset or another sliced run.
   */
  async runSliced(total, meter, run, cap = Infinity) {
    const token = ++this.#sliceToken;
    this.dataset.working = "true";
    const ended = async () => {
      await nextFrame();
      return token !== this.#sliceToken;
    };
    try {
      let left = Math.max(0, Math.floor(total));
      let shown = performance.now();
      while (left > 0) {
        const n = meter.fit(left, cap);
        meter.run(n, run);
        left -= n;
        if (left === 0) break;
        if (performance.now() - shown >= SLICED_REFRESH_MS) {
          if (await ended()) return false;
          this.refresh();
          shown = performance.now();
        }
        if (await ended()) return false;
      }
      this.refresh();
      return true;
    } finally {
      if (token === this.#sliceToken) delete this.dataset.working;
    }
  }

  /** Ends the sliced run under way, if any. */
  #endSlicedRun() {
    this.#sliceToken += 1;
    delete this.dataset.working;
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
    this.#noteMalformedHash();
    try {
      this.#wasm = await this.loadModule();
      await this.setup();
      // The first drawing (its code's first run: tens of ms) is a task of its own, not
      // the tail of setup's (a timer, not a frame: a hidden tab starts its widgets too).
      await new Promise((resolve) => setTimeout(resolve, 0));
      for (const c of this.#canvases) {
        this.#resize.observe(c);
        this.#visibility.observe(c);
      }
      this.#sizeCanvases();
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

  #sizeCanvases() {
    const dpr = window.devicePixelRatio || 1;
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
    if (changed && this.dataset.ready) this.#redraw();
  }

  #redraw() {
    if (!this.handle) return;
    this.#try(() => withCssomStyles(() => this.draw(window.devicePixelRatio || 1, this.dataset.theme === "dark")));
  }

  /**
   * Redraws and updates tiles, labels and the live summary. When both succeed and no
   * error was shown meanwhile, a non-sticky error shown before is cleared.
   */
  refresh() {
    const seq = this.#errorSeq;
    this.#redraw();
    const now = performance.now();
    this.#speakNow = !this.#playing || now - this.#lastSpoken >= SPEAK_EVERY_MS;
    if (this.#speakNow) this.#lastSpoken = now;
    this.#try(() => this.update());
    this.#speakNow = true;
    this.emitChange();
    this.#recovered(seq);
  }

  // ---------------------------------------------------------------- animation

  play() {
    if (this.#playing) return;
    this.#endSlicedRun();
    this.#playing = true;
    this.#playButton?.setAttribute("aria-pressed", "true");
    if (this.#playButton) this.#playButton.textContent = "Pause";
    let frames = 0;
    let last = null;
    let updated = false;
    // The last update's drawing (ms), and whether this update's drawing waits for the next frame.
    let drawMs = 0;
    let drawNext = false;
    this.#updates = [];
    // Each play measures afresh (the device, the particle count or the tab may have changed).
    this.#updateFrames = [];
    this.#idleFrames = [];
    const frame = (now) => {
      if (!this.#playing) return;
      this.#raf = requestAnimationFrame(frame);
      // A frame's duration runs to the next frame's start, so it includes its rendering.
      if (last !== null) this.#pace(now - last, updated);
      last = now;
      updated = false;
      const draw = () => {
        const t0 = performance.now();
        this.refresh();
        drawMs = performance.now() - t0;
        this.#updates.push(now);
        if (this.#updates.length > 10) this.#updates.shift();
        updated = true;
      };
      if (drawNext) {
        drawNext = false;
        draw();
        return;
      }
      frames += 1;
      if (frames < this.#framesPerUpdate) return;
      frames = 0;
      const t0 = performance.now();
      const ok = this.guard(() => {
        this.tick();
        return true;
      });
      if (!ok) return;
      updated = true;
      // An update whose steps and drawing together would near a long task draws in the
      // next frame (a Tempering Lab of 20,000 particles: one step alone takes 16-19 ms).
      if (performance.now() - t0 + drawMs > SPLIT_UPDATE_MS) drawNext = true;
      else draw();
    };
    this.#raf = requestAnimationFrame(frame);
  }

  /**
   * Spreads each update over as many frames k as keep the page at MIN_PAGE_FPS or more:
   * k frames last about D + (k - 1) I, where D is an update frame's duration and I an
   * idle frame's, each the mean over its last PACE_WINDOW frames of this play (a mean, not
   * a decaying average, so the occasional long frame counts as much as the page's frame
   * rate feels it). Where even idle frames are too slow for that, the device is slow
   * whatever the widget does: the widget still updates at most every other frame, and
   * once per as many idle frames as an update lasts, so it takes at most half the page's
   * time. The note states what it measured and the rate of the last updates.
   */
  #pace(ms, updated) {
    const window = updated ? this.#updateFrames : this.#idleFrames;
    window.push(ms);
    if (window.length > PACE_WINDOW) window.shift();
    const mean = (a) => (a.length ? a.reduce((x, y) => x + y, 0) / a.length : 0);
    const d = mean(this.#updateFrames);
    const idle = Math.max(FRAME_MS, mean(this.#idleFrames) || FRAME_MS);
    const target = 1000 / MIN_PAGE_FPS;
    const slowDevice = d > target && idle >= target - 2;
    const k = d <= target ? 1 : slowDevice ? Math.max(2, Math.ceil(d / idle)) : Math.ceil((d - idle) / (target - idle));
    const frames = Math.min(MAX_FRAMES_PER_UPDATE, Math.max(1, k));
    // Back at one update a frame there are no idle frames to measure: the next slowdown
    // starts from a fresh idle window, not from what the device did minutes ago.
    if (frames === 1) this.#idleFrames = [];
    const now = performance.now();
    if (frames === this.#framesPerUpdate && (frames === 1 || now - this.#notedAt < SPEAK_EVERY_MS)) return;
    this.#framesPerUpdate = frames;
    this.dataset.framesPerUpdate = String(frames);
    this.#notedAt = now;
    const note = this.#paceNote;
    if (frames === 1) {
      note.hidden = true;
      note.textContent = "";
      return;
    }
    const u = this.#updates;
    const rate = u.length > 2 ? (1000 * (u.length - 1)) / (u[u.length - 1] - u[0]) : 1000 / (d + (frames - 1) * idle);
    note.hidden = false;
    const updates = `so it updates ${rate.toFixed(0)} times a second (once every ${frames} frames)`;
    setText(
      note,
      slowDevice
        ? `This device renders the page at about ${(1000 / idle).toFixed(0)} frames a second even between this widget's updates, ` +
            `which take about ${Math.round(d)} ms; ${updates} to leave the page most of its time.`
        : `This device needs about ${Math.round(d)} ms to update and draw this widget, ${updates} to keep the page at ${MIN_PAGE_FPS} frames a second or more.`,
    );
  }

  pause() {
    this.#endSlicedRun();
    this.#playing = false;
    if (this.#raf) cancelAnimationFrame(this.#raf);
    this.#raf = 0;
    this.#playButton?.setAttribute("aria-pressed", "false");
    if (this.#playButton) this.#playButton.textContent = "Play";
    this.#speakAll();
  }

  togglePlay() {
    if (this.#playing) this.pause();
    else this.play();
  }
}
