// <inloop-tempering>: the Tempering Lab. Importing this module defines nothing;
// inloop.mjs registers the element.

import { InloopWidget } from "./base.mjs";
import { el, fmt, pct } from "../lib/dom.mjs";

const KAPPA_MIN = 0.1;
const KAPPA_MAX = 5;

/** The Tempering Lab: MCL with p(z|x)^kappa, kidnapped at intervals. */
export class InloopTempering extends InloopWidget {
  static ns = "tempering";

  #stepsPerFrame = 1;
  #kappaSlider = null;
  /** A preset keeps its exact value until the slider is moved (the slider snaps to 0.01 in log10). */
  #kappaExact = null;
  #tiles = null;
  #mapCanvas = null;
  #essCanvas = null;

  build() {
    const kappa = Number(this.preset("kappa", "1"));
    this.#stepsPerFrame = Number(this.getAttribute("steps-per-frame") || 1);
    this.#kappaSlider = this.slider({
      key: "kappa",
      label: "tempering exponent κ",
      min: Math.log10(KAPPA_MIN),
      max: Math.log10(KAPPA_MAX),
      step: 0.01,
      value: Math.log10(Number.isFinite(kappa) && kappa > 0 ? kappa : 1),
      format: (v) => (10 ** v).toFixed(2),
    });
    this.#kappaExact = Number.isFinite(kappa) ? kappa : null;
    this.#kappaSlider.input.addEventListener("input", () => {
      this.#kappaExact = null;
      this.guard(() => this.#applyKappa());
    });
    this.#tiles = {
      step: this.tile("step (kidnaps)", "step"),
      recovery: this.tile("kidnap recovery", "recovery"),
      tracking: this.tile("tracking error", "tracking"),
      ess: this.tile("observed ESS / M", "ess"),
      predicted: this.tile("predicted exp(−κ²s²)", "predicted"),
      spread: this.tile("spread s (nats)", "spread"),
    };
    this.#mapCanvas = this.canvas("Apartment map with particles", "map");
    this.#essCanvas = this.canvas("Effective sample size over time", "map");
    this.append(
      el("div", { class: "controls" }, [
        ...this.transportButtons("Step"),
        this.#kappaSlider.wrap,
        ...this.linkButtons(),
      ]),
      el("div", { class: "tiles" }, Object.values(this.#tiles).map((t) => t.node)),
      el("div", { class: "pair" }, [this.#mapCanvas, this.#essCanvas]),
    );
  }

  #kappa() {
    return this.#kappaExact ?? 10 ** Number(this.#kappaSlider.input.value);
  }

  #config() {
    return {
      seed: Number(this.preset("seed", "25")),
      nParticles: Number(this.getAttribute("particles") || 1000),
      kappa: this.#kappa(),
    };
  }

  setup() {
    this.handle = new this.wasm.TemperingLab(this.#config());
  }

  #applyKappa() {
    if (!this.handle) return;
    this.handle.setKappa(this.#kappa());
    this.persist();
    this.refresh();
  }

  persist() {
    const c = this.#config();
    this.saveState({ kappa: c.kappa.toFixed(2), seed: c.seed });
  }

  tick() {
    this.handle.step(this.#stepsPerFrame);
  }

  restart() {
    this.pause();
    this.handle.reset();
  }

  resetToPresets() {
    this.clearError();
    const kappa = Number(this.getAttribute("kappa") || 1);
    this.#kappaExact = kappa;
    this.#kappaSlider.input.value = String(Math.log10(kappa));
    this.#kappaSlider.show();
    this.setup();
    this.refresh();
  }

  draw(dpr, dark) {
    this.handle.draw(this.#mapCanvas, this.#essCanvas, dpr, dark);
  }

  update() {
    const s = this.handle.snapshot();
    const t = this.#tiles;
    t.step.value.textContent = `${s.step} (${s.kidnaps})`;
    t.recovery.value.textContent =
      s.cycles_decided > 0 ? `${pct(s.recovery_fraction, 0)} (${s.recoveries}/${s.cycles_decided})` : s.kidnaps > 0 ? "pending" : "no kidnap yet";
    t.tracking.value.textContent = Number.isFinite(s.tracking_error) ? `${fmt(s.tracking_error, 3)} m` : "–";
    t.ess.value.textContent = pct(s.ess_fraction);
    t.predicted.value.textContent = pct(s.predicted_ess_fraction);
    t.spread.value.textContent = fmt(s.spread, 2);
    this.#mapCanvas.setAttribute(
      "aria-label",
      `Apartment map at step ${s.step}: ${s.n_particles} particles, estimate ${fmt(s.estimate_error, 2)} m from the true robot; κ = ${fmt(s.kappa, 2)}.`,
    );
    this.#essCanvas.setAttribute(
      "aria-label",
      `Effective sample size: observed ${pct(s.ess_fraction)} of the particles, predicted ${pct(s.predicted_ess_fraction)} from spread ${fmt(s.spread, 2)} nats.`,
    );
    this.say(
      `Step ${s.step}, κ = ${fmt(s.kappa, 2)}: ${s.kidnaps} kidnaps, ${s.recoveries} of ${s.cycles_decided} decided cycles recovered; ` +
        `tracking error between kidnaps ${fmt(s.tracking_error, 3)} m; ` +
        `observed ESS ${pct(s.ess_fraction)} against predicted ${pct(s.predicted_ess_fraction)} (spread ${fmt(s.spread, 2)}).`,
    );
  }
}
