// A widget's messages: the live summary and the labels screen readers read (throttled
// while it plays), the note box, and the error box with its Retry button, with the guard
// that shows a failing action's error there instead of breaking the page.
//
// Failures: no failure leaves a widget dead without a word. A hook or an action that
// throws (or rejects) shows its message in this widget's error box, with a Retry button
// that tears the widget down and starts it again (`retry()`); the other widgets keep
// running. The message clears by itself once an action or a refresh succeeds again (a
// failed weights load, then a good slider move), unless it was shown as `sticky` (the
// start, a background stage), which only Retry clears. Notes that are not failures (a
// part of the link ignored, an attribute clamped) go to the note box (`note()`).
//
// The controller of elements/base.mjs for that concern: the widget passes itself, the
// controller creates its boxes when the widget is first connected (before its `build()`,
// which may note something) and calls back only the widget's public methods (`pause`,
// `retry`, `showError`) and its `handle` and `dataset`.

import { el, setAttr, setText } from "./dom.mjs";

/** A playing widget's text for screen readers changes at most this often (ms). */
export const SPEAK_EVERY_MS = 1000;
/** The longest error message a widget shows (a message may echo a huge input). */
const MESSAGE_MAX = 600;

/** Sets `node`'s text (`name` null) or its attribute `name`, touching the DOM only on a change. */
function write(node, name, text) {
  if (name === null) setText(node, text);
  else setAttr(node, name, text);
}

/** One widget's live summary, note box and error box (see the module comment). */
export class Status {
  #host;
  #errorBox = null;
  #errorText = null;
  #noteBox = null;
  #notes = new Map();
  /** Counts the errors shown: an action that saw none clears the box when it succeeds. */
  #errorSeq = 0;
  #errorSticky = false;
  #live = null;
  #lastSpoken = 0;
  #speakNow = true;
  #unspoken = new Map();

  /** `host`: the widget whose messages these are. */
  constructor(host) {
    this.#host = host;
  }

  /** Creates the boxes and the live summary (once, when the widget is first connected). */
  hostConnected() {
    this.#errorText = el("p", { class: "widget-error-text" });
    const retry = el("button", { type: "button", "data-action": "retry", text: "Retry" });
    retry.addEventListener("click", () => this.#host.retry());
    this.#errorBox = el("div", { class: "widget-error", role: "alert", hidden: true }, [this.#errorText, retry]);
    this.#noteBox = el("div", { class: "widget-note", role: "status", hidden: true });
    this.#live = el("p", { class: "live-summary", "aria-live": "polite" });
  }

  /** The note box and the error box, which the widget appends after its own parts. */
  get boxes() {
    return [this.#noteBox, this.#errorBox];
  }

  /** The live summary (the widget appends it last). */
  get live() {
    return this.#live;
  }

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
    write(node, name, text);
  }

  /** Writes every label held back while playing (the widget paused). */
  speakAll() {
    const pending = [...this.#unspoken];
    this.#unspoken.clear();
    for (const [node, [name, text]] of pending) write(node, name, text);
  }

  /**
   * Runs `fn` (a refresh's `update()`), its labels written at once unless `playing` and
   * the last written less than SPEAK_EVERY_MS ago (then they wait for a later update).
   */
  throttled(playing, fn) {
    const now = performance.now();
    this.#speakNow = !playing || now - this.#lastSpoken >= SPEAK_EVERY_MS;
    if (this.#speakNow) this.#lastSpoken = now;
    try {
      return fn();
    } finally {
      this.#speakNow = true;
    }
  }

  /**
   * Shows `e` in the error box (with Retry) and stops the widget's animation. A `sticky`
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
    this.#host.pause();
    this.#errorSeq += 1;
    this.#errorSticky ||= sticky;
    this.#errorBox.hidden = false;
    this.#errorText.textContent = `This widget hit a problem: ${message}`;
    this.#host.dataset.error = this.#errorSticky ? "sticky" : "true";
  }

  /** Hides the error box. */
  clearError() {
    this.#errorBox.hidden = true;
    this.#errorText.textContent = "";
    this.#errorSticky = false;
    delete this.#host.dataset.error;
  }

  /** The count of errors shown so far, for `recovered`. */
  get errorSeq() {
    return this.#errorSeq;
  }

  /** Clears a non-sticky error once the widget works again: nothing failed since `seq`. */
  recovered(seq) {
    if (seq !== this.#errorSeq || this.#errorSticky || this.#errorBox.hidden) return;
    if (this.#host.handle && this.#host.dataset.ready) this.clearError();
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
   * Runs `fn`, showing any error (thrown, or a rejection of the promise it returns) in
   * the error box rather than breaking the page; when it succeeds and no error was shown
   * meanwhile, a non-sticky error shown before is cleared (unless `recovers` is false: an
   * action that proves nothing about the widget, such as saving the link).
   */
  guard(fn, { recovers = true } = {}) {
    const seq = this.#errorSeq;
    const done = () => recovers && this.recovered(seq);
    try {
      const out = fn();
      if (out && typeof out.then === "function") {
        out.then(done, (e) => this.#host.showError(e));
      } else {
        done();
      }
      return out;
    } catch (e) {
      this.#host.showError(e);
      return undefined;
    }
  }

  /** Runs `fn`, showing any error (no clearing: a part of a larger action); whether it succeeded. */
  attempt(fn) {
    try {
      fn();
      return true;
    } catch (e) {
      this.#host.showError(e);
      return false;
    }
  }
}
