// Long work cut into calls short enough for the page's main thread.
//
// A `WorkMeter` learns what one unit of a widget's work costs (an epoch of the trainer, a
// step of the Tempering Lab) from the calls it times, and says how many units the next
// call may run so that it lasts about SLICE_MS. The browser counts a task over 50 ms as a
// long task (input waits behind it); a slice, its drawing and the rest of the frame stay
// under that. `SlicedRuns` runs such work for a widget, one call an animation frame.

/** What one call of sliced work should last (ms), a Step's slices (a frame of their own). */
export const SLICE_MS = 16;
/** What a playing widget's update may compute (ms): its drawing shares the frame. */
export const PLAY_SLICE_MS = 8;

/** A call's duration below which the clock is too coarse to price a unit (ms). */
const MEASURABLE_MS = 2;

/** Prices a widget's unit of work from the calls it times; see the module comment. */
export class WorkMeter {
  /** The learned price of a unit (ms), 0 until a call lasted long enough to time. */
  #msPerUnit = 0;
  /** Before that, an upper bound on it from calls too fast to time (Infinity: none yet). */
  #bound = Infinity;
  #first;
  #budget;

  /** `first`: the units of the first call, before any was timed; `budgetMs`: a call's target duration. */
  constructor({ first = 1, budgetMs = SLICE_MS } = {}) {
    this.#first = Math.max(1, Math.floor(first));
    this.#budget = budgetMs;
  }

  /**
   * How many of `want` units the next call may run: at least 1, at most `cap` (a per-call
   * limit the wasm module states), and as many as fit in the budget at the learned price
   * (before one is learned: at its bound, or `first`); `budgetMs` overrides the meter's.
   */
  fit(want, cap = Infinity, budgetMs = this.#budget) {
    const limit = Math.max(1, Math.min(Math.floor(want), Math.floor(cap)));
    const price = this.#msPerUnit || this.#bound;
    const priced = Number.isFinite(price) ? Math.floor(budgetMs / price) : this.#first;
    return Math.max(1, Math.min(limit, priced));
  }

  /** Runs `fn(n)` and learns from its duration; returns what `fn` returned. */
  run(n, fn) {
    const t0 = performance.now();
    const out = fn(n);
    const ms = performance.now() - t0;
    if (ms >= MEASURABLE_MS) {
      const price = ms / n;
      // A dearer unit counts at once (the next call must not overrun); a cheaper one slowly.
      this.#msPerUnit = !this.#msPerUnit || price > this.#msPerUnit ? price : 0.7 * this.#msPerUnit + 0.3 * price;
    } else if (!this.#msPerUnit) {
      // n units took under MEASURABLE_MS: a unit costs less than MEASURABLE_MS / n.
      this.#bound = Math.min(this.#bound, MEASURABLE_MS / n);
    }
    return out;
  }

  /** The learned price of a unit (ms), or 0 before a call was long enough to time. */
  get msPerUnit() {
    return this.#msPerUnit;
  }
}

/** The next animation frame (the page renders before it). */
export function nextFrame() {
  return new Promise((resolve) => requestAnimationFrame(resolve));
}

/** How often a sliced run (a long Step) shows its progress (ms). */
const SLICED_REFRESH_MS = 100;

/**
 * A widget's sliced runs (elements/base.mjs's `runSliced`), one at a time: starting one,
 * or `end()` (a pause, Play), ends the one under way. The widget passes itself; the
 * runs call its `refresh()` and mark it `data-working` while one is under way.
 */
export class SlicedRuns {
  #host;
  /** Counts the sliced runs started: a pause, Play or a new Step ends the one under way. */
  #token = 0;

  /** `host`: the widget the runs refresh. */
  constructor(host) {
    this.#host = host;
  }

  /**
   * Runs `total` units of work as calls `run(n)`, each sized by `meter` (and at most `cap`
   * units) to fit a slice of the main thread, one call an animation frame; every
   * SLICED_REFRESH_MS a frame of its own refreshes the widget (so a frame computes or
   * draws, never both), and a last refresh shows the result. A Step of a million epochs
   * never blocks the page. Resolves to true when done,
   * false when ended early by `end()` or another run.
   */
  async run(total, meter, run, cap = Infinity) {
    const host = this.#host;
    const token = ++this.#token;
    host.dataset.working = "true";
    const ended = async () => {
      await nextFrame();
      return token !== this.#token;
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
          host.refresh();
          shown = performance.now();
        }
        if (await ended()) return false;
      }
      host.refresh();
      return true;
    } finally {
      if (token === this.#token) delete host.dataset.working;
    }
  }

  /** Ends the sliced run under way, if any. */
  end() {
    this.#token += 1;
    delete this.#host.dataset.working;
  }
}
