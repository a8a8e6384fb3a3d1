// <inloop-trainer>: the Differentiable Filter Trainer. Importing this module defines
// nothing; inloop.mjs registers the element.

import { InloopWidget } from "./base.mjs";
import { el, fmt, nextId, pct } from "../lib/dom.mjs";

const LR_MIN = 0.001;
const LR_MAX = 0.5;

/** The Differentiable Filter Trainer: evidence descent on (log r, log q). */
export class InloopTrainer extends InloopWidget {
  static ns = "trainer";

  #epochsPerFrame = 40;
  #budget = 12000;
  #lrSlider = null;
  /** A preset keeps its exact value until the slider is moved (the slider snaps to 0.01 in log10). */
  #lrExact = null;
  #cheatBox = null;
  #tiles = null;
  #seriesCanvas = null;
  #lossCanvas = null;
  #paramsCanvas = null;

  build() {
    const lr = Number(this.preset("lr", "0.05"));
    this.#epochsPerFrame = Number(this.getAttribute("epochs-per-frame") || 40);
    this.#budget = Number(this.getAttribute("epochs") || 12000);
    this.#lrSlider = this.slider({
      key: "lr",
      label: "learning rate",
      min: Math.log10(LR_MIN),
      max: Math.log10(LR_MAX),
      step: 0.01,
      value: Math.log10(Number.isFinite(lr) && lr > 0 ? lr : 0.05),
      format: (v) => (10 ** v).toPrecision(2),
    });
    this.#lrExact = Number.isFinite(lr) ? lr : null;
    this.#lrSlider.input.addEventListener("input", () => {
      this.#lrExact = null;
      this.guard(() => this.#applyLr());
    });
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
      r: this.tile("r (true 0.08)", "r"),
      q: this.tile("q (true 0.25)", "q"),
      nees: this.tile("mean NEES", "nees"),
      coverage: this.tile("95% band coverage", "coverage"),
    };
    this.#seriesCanvas = this.canvas("Filter plot", "wide");
    this.#lossCanvas = this.canvas("Loss curve");
    this.#paramsCanvas = this.canvas("r and q against truth");
    this.append(
      el("div", { class: "controls" }, [
        ...this.transportButtons(`Step ${this.#epochsPerFrame * 5}`),
        this.#lrSlider.wrap,
        cheat,
        ...this.linkButtons(),
      ]),
      el("div", { class: "tiles" }, Object.values(this.#tiles).map((t) => t.node)),
      this.#seriesCanvas,
      el("div", { class: "pair" }, [this.#lossCanvas, this.#paramsCanvas]),
    );
  }

  #config() {
    const seed = Number(this.preset("seed", "1234"));
    const steps = Number(this.getAttribute("steps") || 1500);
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

  setup() {
    this.handle = new this.wasm.FilterTrainer(this.#config());
  }

  #lr() {
    return this.#lrExact ?? 10 ** Number(this.#lrSlider.input.value);
  }

  #applyLr() {
    if (!this.handle) return;
    this.handle.setLr(this.#lr());
    this.persist();
    this.update();
  }

  #applyCheat() {
    if (!this.handle) return;
    this.clearError();
    this.handle.setLoss(this.#loss());
    this.persist();
    this.refresh();
  }

  persist() {
    const c = this.#config();
    this.saveState({ lr: c.lr.toPrecision(3), cheat: c.loss === "state_nll", seed: c.seed });
  }

  tick(n) {
    const epochs = n ?? (this.playing ? this.#epochsPerFrame : this.#epochsPerFrame * 5);
    this.handle.step(epochs);
    const snap = this.handle.snapshot();
    if (this.playing && snap.epoch >= this.#budget) {
      this.#budget += 12000;
      this.pause();
    }
  }

  restart() {
    this.pause();
    this.handle.reset();
  }

  resetToPresets() {
    this.clearError();
    const lr = Number(this.getAttribute("lr") || 0.05);
    this.#lrExact = lr;
    this.#lrSlider.input.value = String(Math.log10(lr));
    this.#lrSlider.show();
    this.#cheatBox.checked = this.getAttribute("cheat") === "true";
    this.setup();
    this.refresh();
  }

  draw(dpr, dark) {
    this.handle.draw(this.#seriesCanvas, this.#lossCanvas, this.#paramsCanvas, dpr, dark);
  }

  update() {
    const s = this.handle.snapshot();
    const t = this.#tiles;
    t.epoch.value.textContent = String(s.epoch);
    t.loss.value.textContent = fmt(s.loss, 4);
    t.r.value.textContent = fmt(s.r, 4);
    t.q.value.textContent = fmt(s.q, 4);
    t.nees.value.textContent = fmt(s.mean_nees, 2);
    t.coverage.value.textContent = pct(s.coverage);
    const lossName = s.loss_kind === "evidence" ? "evidence loss" : "state NLL";
    this.#seriesCanvas.setAttribute(
      "aria-label",
      `Filter plot: truth, measurements, filter mean and 95% band; the band covers ${pct(s.coverage)} of the true states, mean NEES ${fmt(s.mean_nees, 2)}.`,
    );
    this.#lossCanvas.setAttribute("aria-label", `Loss curve: ${lossName} ${fmt(s.loss, 4)} nats per step after ${s.epoch} epochs.`);
    this.#paramsCanvas.setAttribute(
      "aria-label",
      `r = ${fmt(s.r, 4)} (true ${s.r_true}) and q = ${fmt(s.q, 4)} (true ${s.q_true}) after ${s.epoch} epochs.`,
    );
    this.say(
      `Epoch ${s.epoch}, training on the ${lossName}: r = ${fmt(s.r, 4)} (true ${s.r_true}), q = ${fmt(s.q, 4)} (true ${s.q_true}); ` +
        `band coverage ${pct(s.coverage)}, mean NEES ${fmt(s.mean_nees, 2)}.`,
    );
  }
}
