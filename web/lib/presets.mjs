// A widget's presets and its state in the URL hash (over hash.mjs): the reader's choices
// kept in memory in every hash mode, read before the attributes; the `hash` attribute's
// modes ("on", "link", "off"); the widget's own prefix when a second widget of a kind is
// on the page; a preset attribute's keys forgotten when a host sets it; the parts of a
// link ignored for malformed percent-encoding, noted; the `change` event when the
// widget's state changes.
//
// The controller of elements/base.mjs for that concern: the widget passes itself; the
// controller reads the widget's attributes, `ns`, `state`, `dataset` and static `ns` /
// `presetKeys`, and calls its public `note`, `clearNote` and `emitChange`.

import { clearNamespace, hasAnchor, malformedParts, quote, readHash, readKey, saveNamespace, stateUrl } from "./hash.mjs";

/** Malformed parts of the hash that belong to no widget, already noted by one (each is noted once per page). */
const notedOrphans = new Set();

/** One widget's presets and hash state (see the module comment). */
export class Presets {
  #host;
  #autoNs = null;
  /**
   * The reader's choices (what `save` stored), kept in memory in every hash mode: the
   * presets read them (before a shared link's with hash="link", alone with "off", and with
   * "on" while a heading anchor holds the hash), so a choice outlives a host's change of
   * another attribute.
   */
  #chosen = new Map();
  /** hash="link": the link's keys no longer read (forgotten, or every key after a Reset). */
  #linkIgnored = new Set();
  #linkReset = false;
  /** The last state sent in a `change` event (as JSON; null: none yet). */
  #lastState = null;

  /** `host`: the widget whose presets these are. */
  constructor(host) {
    this.#host = host;
  }

  /** The prefix taken because another widget of the kind holds the class's (null: none). */
  get autoNs() {
    return this.#autoNs;
  }

  /** How the settings meet the URL hash: "on" (the default), "link" or "off". */
  get hashMode() {
    const mode = this.#host.getAttribute("hash");
    return mode === "off" || mode === "link" ? mode : "on";
  }

  /** hash="link": the shared link's value of `key`, unless forgotten. */
  #linkValue(key) {
    if (this.#linkReset || this.#linkIgnored.has(key)) return undefined;
    return readKey(this.#host.ns, key);
  }

  /** A second widget of a kind without an `ns` attribute takes the next free prefix. */
  claimNs() {
    const host = this.#host;
    if (host.hasAttribute("ns")) return;
    const base = host.constructor.ns;
    const taken = new Set(
      [...document.querySelectorAll(".inloop-widget")].filter((w) => w !== host && w.isConnected).map((w) => w.ns),
    );
    let ns = base;
    for (let k = 2; taken.has(ns); k++) ns = `${base}-${k}`;
    this.#autoNs = ns === base ? null : ns;
  }

  /**
   * A preset value: the reader's choice first (with hash="on" the URL hash, or what the
   * widget kept in memory while a heading anchor held the hash; with "link" its memory,
   * then the shared link's; with "off" its memory), then the attribute, then `fallback`.
   */
  preset(key, fallback) {
    const host = this.#host;
    const mode = this.hashMode;
    const fromHash =
      mode === "on" ? (hasAnchor() ? this.#chosen.get(key) ?? readKey(host.ns, key) : readKey(host.ns, key))
      : mode === "link" ? this.#chosen.get(key) ?? this.#linkValue(key)
      : this.#chosen.get(key);
    if (fromHash !== undefined) return fromHash;
    const attr = host.getAttribute(key);
    if (attr !== null) return attr;
    return fallback;
  }

  /**
   * A whole-number attribute in [1, `max`]: `fallback` when absent; when not such a
   * number, `fallback` with a note saying so; above `max`, `max` with a note.
   */
  countAttribute(name, fallback, max) {
    const host = this.#host;
    const raw = host.getAttribute(name);
    if (raw === null) return fallback;
    const n = Number(raw);
    const shown = quote(raw);
    if (raw.trim() === "" || !Number.isFinite(n) || n < 1) {
      host.note(name, `${name}="${shown}" is not a count from 1 to ${max}: using ${fallback}.`);
      return fallback;
    }
    if (n > max) {
      host.note(name, `${name}="${shown}" is above the maximum of ${max}: using ${max}.`);
      return max;
    }
    return Math.floor(n);
  }

  /** Stores the widget's settings in the hash (other widgets' keys are kept). */
  save(entries) {
    const host = this.#host;
    this.#chosen = new Map(Object.entries(entries).map(([k, v]) => [k, String(v)]));
    // A heading anchor in the hash stays: the state is then kept in memory (saveNamespace).
    if (this.hashMode === "on") saveNamespace(host.ns, entries);
    host.clearNote("hash");
    host.emitChange();
  }

  /** Removes the widget's settings from the hash. */
  clear() {
    this.#chosen.clear();
    if (this.hashMode === "on") clearNamespace(this.#host.ns);
    if (this.hashMode === "link") this.#linkReset = true;
    this.#host.clearNote("hash");
  }

  /** The link Copy link gives: the page's address, or one that restores the state. */
  link() {
    const mode = this.hashMode;
    return mode === "off" || (mode === "on" && !hasAnchor()) ? location.href : stateUrl(this.#host.ns, this.#chosen);
  }

  /** The state keys the preset attribute `name` sets (the class's `presetKeys`). */
  #keysOf(name) {
    return this.#host.constructor.presetKeys[name] ?? [name];
  }

  /** Forgets the reader's choice of the keys attribute `name` sets; the other choices stay. */
  forget(name) {
    const keys = this.#keysOf(name);
    const ns = this.#host.ns;
    for (const k of keys) this.#chosen.delete(k);
    if (this.hashMode === "link") for (const k of keys) this.#linkIgnored.add(k);
    if (this.hashMode !== "on") return;
    const mine = new Map();
    for (const [k, v] of readHash()) if (k.startsWith(`${ns}.`)) mine.set(k.slice(ns.length + 1), v);
    if (!keys.some((k) => mine.has(k))) return;
    for (const k of keys) mine.delete(k);
    saveNamespace(ns, Object.fromEntries(mine));
  }

  /**
   * Whether the widget already shows `value` for the preset attribute `name`: every one of
   * its state keys present and equal to it (as numbers when both are), and at least one.
   */
  shows(name, value) {
    let state;
    try {
      state = this.#host.state;
    } catch {
      return false;
    }
    const keys = this.#keysOf(name).filter((k) => k in state);
    const same = (a, b) => String(a) === String(b) || (a !== null && b !== null && String(b).trim() !== "" && Number(a) === Number(b));
    return keys.length > 0 && keys.every((k) => same(state[k], value));
  }

  /**
   * Notes the parts of the link the widget ignored (malformed percent-encoding): those
   * under its prefix, and those under no widget's prefix on the page (`widgetClass`: the
   * class every widget is an instance of) if no widget has noted them yet. Saving state
   * rewrites the hash without them, and clears the note.
   */
  noteMalformedHash(widgetClass) {
    const host = this.#host;
    const bad = malformedParts();
    if (!bad.length) return;
    const prefixes = new Set(
      [...document.querySelectorAll("*")].filter((n) => n instanceof widgetClass).map((n) => n.ns),
    );
    const mine = bad.filter(({ raw, ns }) => {
      if (ns === host.ns) return true;
      if (prefixes.has(ns) || notedOrphans.has(raw)) return false;
      notedOrphans.add(raw);
      return true;
    });
    if (!mine.length) return;
    const list = mine.map(({ raw }) => `"${quote(raw)}"`).join(", ");
    const s = mine.length > 1 ? "s" : "";
    host.note("hash", `Ignored ${mine.length} part${s} of the link with malformed percent-encoding: ${list}. The rest of the link was used.`);
  }

  /** Dispatches `change` (detail: the state) when the state differs from the last one sent. */
  emitChange() {
    const host = this.#host;
    if (!host.dataset.ready) return;
    let state;
    try {
      state = host.state;
    } catch {
      return;
    }
    const key = JSON.stringify(state);
    if (key === this.#lastState) return;
    const first = this.#lastState === null;
    this.#lastState = key;
    if (!first) host.dispatchEvent(new CustomEvent("change", { detail: state }));
  }
}
