// <inloop-trainer>: the Differentiable Filter Trainer. Importing this module defines
// nothing; inloop.mjs registers the element.

import { InloopWidget, reflectAttributes } from "./base.mjs";
import { el, fmt, nextId, pct, setText } from "../lib/dom.mjs";
import { PLAY_SLICE_MS, WorkMeter } from "../lib/slice.mjs";

/** The `epochs-per-frame` attribute's default and its maximum (larger values are clamped, with a note). */
export const EPOCHS_PER_FRAME_DEFAULT = 40;
export const EPOCHS_PER_FRAME_MAX = 20000;
/** A Step of at most this many epochs runs in one call (the default Step is 200). */
export const EPOCHS_AT_ONCE = 400;
/** Epochs per call of `FilterTrainer.step` when the module states no cap of its own. */
export const EPOCHS_PER_CALL_MAX = 20000;

/**
 * The most epochs one `step` call may run: the cap the module states (the handle's
 * `maxEpochsPerCall()`, or a `maxEpochsPerCall` on the class or its constants), else
 * EPOCHS_PER_CALL_MAX.
 */
function epochsPerCallCap(wasm, constants, handle) {
  const read = (owner, key) => {
    const v = owner?.[key];
    return typeof v === "function" ? v.call(owner) : v;
  };
  const stated = [read(handle, "maxEpochsPerCall"), read(wasm?.FilterTrainer, "maxEpochsPerCall"), constants?.maxEpochsPerCall, constants?.max_epochs_per_call];
  return stated.find((v) => Number.isFinite(v) && v >= 1) ?? EPOCHS_PER_CALL_MAX;
}

/** The Differentiable Filter Trainer: evidence descent on (log r, log q). */
export class InloopTrainer extends InloopWidget {
  static ns = "trainer";
  static attributes = {
    lr: "number",
    cheat: "string",
    seed: "number",
    steps: "number",
    epochs: "number",
    "epochs-per-frame": "number",
  };
  static panelNames = ["transport", "cheat", "controls", "export", "tiles", "series", "loss", "params"];

  #epochsPerFrame = EPOCHS_PER_FRAME_DEFAULT;
  /** The price of an epoch, learned from the calls timed: how many fit in a slice. */
  #meter = new WorkMeter({ first: 200 });
  #perCall = EPOCHS_PER_CALL_MAX;
  #budget = 12000;
  #lrSlider = null;
  /** A preset keeps its exact value until the slider is moved (the slider snaps to 0.01 in log10). */
  #lrExact = null;
  #cheatBox = null;
  #tiles = null;
  #seriesCanvas = null;
  #lossCanvas = null;
  #paramsCanvas = null;

  /** The trainer's constants from the wasm module (ranges, defaults, truth), set in setup(). */
  #c = null;

  build() {
    this.#epochsPerFrame = this.countAttribute("epochs-per-frame", EPOCHS_PER_FRAME_DEFAULT, EPOCHS_PER_FRAME_MAX);
    this.#budget = Number(this.getAttribute("epochs") || 12000);
    // The range and the default come from the wasm module: configured in setup().
    this.#lrSlider = this.slider({
      key: "lr",
      label: "learning rate",
      step: 0.01,
      format: (v) => (10 ** v).toPrecision(2),
    });
    this.#lrSlider.input.addEventListener("input", () => {
      this.#lrExact = null;
      this.guard(() => this.#applyLr());
    });
    this.#lrSlider.input.addEventListener("change", () => this.guard(() => this.persist(), { recovers: false }));
    const cheatId = nextId("trainer-cheat");
    this.#cheatBox = el("input", { type: "checkbox", id: cheatId, name: "cheat" });
    this.#cheatBox.checked = this.preset("cheat", "false") === "true";
    this.#cheatBox.addEventListener("change", () => this.guard(() => this.#applyCheat()));
    const cheat = el("div", { class: "control toggle" }, [
      this.#cheatBox,
      el("label", { for: cheatId, text: "cheat: train on the state NLL (uses the truth)" }),
    ]);
    this.#tiles = {
      epoch: this.tile("epoch", "epoch"),
      loss: this.tile("loss per step", "loss"),
      r: this.tile("r", "r"),
      q: this.tile("q", "q"),
      nees: this.tile("mean NEES", "nees"),
      coverage: this.tile("95% band coverage", "coverage"),
    };
    this.#seriesCanvas = this.panel("series", this.canvas("Filter plot", "wide", "series"));
    this.#lossCanvas = this.panel("loss", this.canvas("Loss curve", "", "loss"));
    this.#paramsCanvas = this.panel("params", this.canvas("r and q against truth", "", "params"));
    this.append(
      this.panel("transport", el("div", { class: "controls transport" }, this.transportButtons(`Step ${this.#epochsPerFrame * 5}`))),
      el("div", { class: "controls" }, [
        this.#lrSlider.wrap,
        this.panel("cheat", cheat),
        this.panel("controls", el("span", { class: "group" }, [...this.seedControls(), ...this.linkButtons()])),
        this.panel("export", el("span", { class: "group", role: "group", "aria-label": "export" }, this.exportButtons())),
      ]),
      this.panel("tiles", el("div", { class: "tiles" }, Object.values(this.#tiles).map((t) => t.node))),
      this.#seriesCanvas,
      el("div", { class: "pair" }, [this.#lossCanvas, this.#paramsCanvas]),
    );
  }

  #config() {
    const c = this.#c;
    const seed = Number(this.preset("seed", c.seed_default));
    const steps = Number(this.getAttribute("steps") || c.steps_default);
    return {
      seed,
      steps,
      lr: this.#lr(),
      loss: this.#loss(),
    };
  }

  /** The loss the checkbox selects, in the wasm API's names. */
  #loss() {
    return this.#cheatBox.checked ? "state_nll" : "evidence";
  }

  /** The learning-rate slider from the module's range, at the preset (hash, attribute, default). */
  #configureSlider() {
    const c = this.#c;
    const lr = Number(this.preset("lr", c.lr_default));
    const [lo, hi] = c.lr_range;
    this.#lrExact = Number.isFinite(lr) ? lr : null;
    this.#lrSlider.configure({
      min: Math.log10(lo),
      max: Math.log10(hi),
      value: Math.log10(Number.isFinite(lr) && lr > 0 ? lr : c.lr_default),
    });
  }

  setup() {
    if (!this.#c) {
      this.#c = this.wasm.widgetConstants().trainer;
      this.#configureSlider();
      this.#tiles.r.node.firstChild.textContent = `r (true ${this.#c.r_true})`;
      this.#tiles.q.node.firstChild.textContent = `q (true ${this.#c.q_true})`;
    }
    const config = this.#config();
    // Never left holding a freed handle: if the new one fails, there is none.
    const old = this.handle;
    this.handle = null;
    old?.free();
    this.handle = new this.wasm.FilterTrainer(config);
    this.#perCall = epochsPerCallCap(this.wasm, this.#c, this.handle);
    this.showSeed(config.seed);
  }

  /** New seed: the same trainer on another simulated log. */
  reseed(seed) {
    this.pause();
    this.clearError();
    this.saveState({ ...this.#state(), seed });
    this.setup();
    this.refresh();
  }

  #lr() {
    return this.#lrExact ?? 10 ** Number(this.#lrSlider.input.value);
  }

  #applyLr() {
    if (!this.handle) return;
    this.handle.setLr(this.#lr());
    this.update();
    this.emitChange();
  }

  #applyCheat() {
    if (!this.handle) return;
    this.clearError();
    this.handle.setLoss(this.#loss());
    this.persist();
    this.refresh();
  }

  #state() {
    const c = this.#config();
    return { lr: c.lr.toPrecision(3), cheat: c.loss === "state_nll", seed: c.seed };
  }

  persist() {
    this.saveState(this.#state());
  }

  get state() {
    return this.#c ? this.#state() : {};
  }

  numbers() {
    if (!this.handle) return [];
    const s = this.handle.snapshot();
    return [
      { key: "epoch", label: "epoch", value: s.epoch },
      { key: "loss", label: "loss per step", value: s.loss },
      { key: "r", label: "r", value: s.r },
      { key: "q", label: "q", value: s.q },
      { key: "nees", label: "mean NEES", value: s.mean_nees },
      { key: "coverage", label: "95% band coverage", value: s.coverage },
    ];
  }

  /** One frame while playing: `epochs-per-frame` epochs, or as many of them as fit in a slice. */
  tick() {
    const n = this.#meter.fit(this.#epochsPerFrame, this.#perCall, PLAY_SLICE_MS);
    this.#meter.run(n, (k) => this.handle.step(k));
    const snap = this.handle.snapshot();
    if (snap.epoch >= this.#budget) {
      this.#budget += 12000;
      this.pause();
    }
  }

  /**
   * The Step button: five frames' epochs; up to EPOCHS_AT_ONCE at once (the default Step,
   * about 5 ms here), more sliced over animation frames.
   */
  step() {
    const epochs = this.#epochsPerFrame * 5;
    if (epochs <= Math.min(EPOCHS_AT_ONCE, this.#perCall)) {
      this.#meter.run(epochs, (k) => this.handle.step(k));
      this.refresh();
      return true;
    }
    return this.runSliced(epochs, this.#meter, (k) => this.handle.step(k), this.#perCall);
  }

  restart() {
    this.pause();
    this.handle.reset();
  }

  resetToPresets() {
    this.clearError();
    this.#configureSlider();
    this.#cheatBox.checked = this.preset("cheat", "false") === "true";
    this.setup();
    this.refresh();
  }

  draw(dpr, dark) {
    const h = this.handle;
    if (this.paintable(this.#seriesCanvas)) h.drawSeries(this.#seriesCanvas, dpr, dark);
    if (this.paintable(this.#lossCanvas)) h.drawLoss(this.#lossCanvas, dpr, dark);
    if (this.paintable(this.#paramsCanvas)) h.drawParams(this.#paramsCanvas, dpr, dark);
  }

  update() {
    const s = this.handle.snapshot();
    const t = this.#tiles;
    setText(t.epoch.value, String(s.epoch));
    setText(t.loss.value, fmt(s.loss, 4));
    setText(t.r.value, fmt(s.r, 4));
    setText(t.q.value, fmt(s.q, 4));
    setText(t.nees.value, fmt(s.mean_nees, 2));
    setText(t.coverage.value, pct(s.coverage));
    const lossName = s.loss_kind === "evidence" ? "evidence loss" : "state NLL";
    this.label(this.#seriesCanvas, "aria-label",
      `Filter plot: truth, measurements, filter mean and 95% band; the band covers ${pct(s.coverage)} of the true states, mean NEES ${fmt(s.mean_nees, 2)}.`,
    );
    this.label(this.#lossCanvas, "aria-label", `Loss curve: ${lossName} ${fmt(s.loss, 4)} nats per step after ${s.epoch} epochs.`);
    this.label(this.#paramsCanvas, "aria-label",
      `r = ${fmt(s.r, 4)} (true ${s.r_true}) and q = ${fmt(s.q, 4)} (true ${s.q_true}) after ${s.epoch} epochs.`,
    );
    this.say(
      `Epoch ${s.epoch}, training on the ${lossName}: r = ${fmt(s.r, 4)} (true ${s.r_true}), q = ${fmt(s.q, 4)} (true ${s.q_true}); ` +
        `band coverage ${pct(s.coverage)}, mean NEES ${fmt(s.mean_nees, 2)}.`,
    );
  }
}

reflectAttributes(InloopTrainer);
