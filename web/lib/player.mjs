// A widget's player: Play / Pause, Step and Restart, the animation loop over
// requestAnimationFrame, and its pacing on a slow device (an update every k-th frame,
// said in the pace note) so the page keeps rendering.
//
// The controller of elements/base.mjs for that concern: the widget passes itself and two
// callbacks of its own (`stopWork`: end the sliced run under way; `flushSpeech`: write
// the labels held back while playing); the player calls the widget's public hooks
// (`tick`, `refresh`, `guard`, `pause`, `step`, `restart`, `clearError`, `button`).

import { el, setText } from "./dom.mjs";
import { SPEAK_EVERY_MS } from "./status.mjs";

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

/** One widget's animation loop and its buttons (see the module comment). */
export class Player {
  #host;
  #stopWork;
  #flushSpeech;
  #playing = false;
  #raf = 0;
  #playButton = null;
  #paceNote = null;
  /** Animation frames per update while playing. */
  #framesPerUpdate = 1;
  /** The durations of the last PACE_WINDOW update frames and idle frames (ms). */
  #updateFrames = [];
  #idleFrames = [];
  /** The times of the last updates while playing (for the rate the pace note states). */
  #updates = [];
  #notedAt = -Infinity;

  /** `host`: the widget played; `stopWork`, `flushSpeech`: see the module comment. */
  constructor(host, { stopWork, flushSpeech }) {
    this.#host = host;
    this.#stopWork = stopWork;
    this.#flushSpeech = flushSpeech;
  }

  /** Creates the pace note (once, when the widget is first connected). */
  hostConnected() {
    this.#paceNote = el("p", { class: "pace-note", hidden: true, "aria-live": "polite" });
  }

  /** Stops playing when the widget leaves the page. */
  hostDisconnected() {
    this.#host.pause();
  }

  /** The pace note, which the widget appends after its own parts. */
  get paceNote() {
    return this.#paceNote;
  }

  /** Whether the animation loop is running. */
  get playing() {
    return this.#playing;
  }

  /** Play/Pause, Step and Restart buttons wired to tick() and restart(). */
  transportButtons(stepLabel = "Step") {
    const host = this.#host;
    this.#playButton = host.button("Play", () => host.togglePlay(), {
      "aria-pressed": "false",
      "data-action": "play",
    });
    const step = host.button(stepLabel, () => {
      host.pause();
      return host.step();
    }, { "data-action": "step" });
    const restart = host.button("Restart", () => {
      host.clearError();
      host.restart();
      host.refresh();
    }, { "data-action": "restart" });
    return [this.#playButton, step, restart];
  }

  /** Starts the animation loop (see elements/base.mjs's `tick()` for its pacing). */
  play() {
    if (this.#playing) return;
    const host = this.#host;
    this.#stopWork();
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
        host.refresh();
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
      const ok = host.guard(() => {
        host.tick();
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
    this.#host.dataset.framesPerUpdate = String(frames);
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

  /** Stops the animation loop (and the sliced run under way) and writes the held-back labels. */
  pause() {
    this.#stopWork();
    this.#playing = false;
    if (this.#raf) cancelAnimationFrame(this.#raf);
    this.#raf = 0;
    this.#playButton?.setAttribute("aria-pressed", "false");
    if (this.#playButton) this.#playButton.textContent = "Play";
    this.#flushSpeech();
  }

  /** Play when paused, pause when playing. */
  toggle() {
    if (this.#playing) this.#host.pause();
    else this.#host.play();
  }
}
