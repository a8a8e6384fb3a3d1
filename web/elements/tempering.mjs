// <inloop-tempering>: the Tempering Lab. Importing this module defines nothing;
// inloop.mjs registers the element.

import { InloopWidget, reflectAttributes } from "./base.mjs";
import { el, fmt, pct, setText } from "../lib/dom.mjs";
import { PLAY_SLICE_MS, WorkMeter } from "../lib/slice.mjs";

/** The `steps-per-frame` attribute's default and its maximum (larger values are clamped, with a note). */
export const STEPS_PER_FRAME_DEFAULT = 1;
export const STEPS_PER_FRAME_MAX = 1000;

/**
 * The most steps one `step` call may run with `particles` particles: the cap the module
 * states (the handle's `maxStepsPerCall()`, a `maxStepsPerCall` on the class or its
 * constants, or a `maxParticleStepsPerCall` over the particles), else no cap.
 */
function stepsPerCallCap(wasm, constants, handle, particles) {
  const read = (owner, key) => {
    const v = owner?.[key];
    return typeof v === "function" ? v.call(owner) : v;
  };
  const ok = (v) => Number.isFinite(v) && v >= 1;
  const steps = [read(handle, "maxStepsPerCall"), read(wasm?.TemperingLab, "maxStepsPerCall"), constants?.maxStepsPerCall, constants?.max_steps_per_call].find(ok);
  const work = [read(wasm?.TemperingLab, "maxParticleStepsPerCall"), constants?.maxParticleStepsPerCall, constants?.max_particle_steps_per_call].find(ok);
  const fromWork = work && particles > 0 ? Math.max(1, Math.floor(work / particles)) : Infinity;
  return Math.min(steps ?? Infinity, fromWork);
}

/** The Tempering Lab: MCL with p(z|x)^kappa, kidnapped at intervals. */
export class InloopTempering extends InloopWidget {
  static ns = "tempering";
  static attributes = { kappa: "number", seed: "number", particles: "number", "steps-per-frame": "number" };
  static panelNames = ["transport", "controls", "export", "tiles", "map", "ess"];

  #stepsPerFrame = STEPS_PER_FRAME_DEFAULT;
  /** The price of a step, learned from the calls timed: how many fit in a slice. */
  #meter = new WorkMeter({ first: 1 });
  #perCall = Infinity;
  #kappaSlider = null;
  /** A preset keeps its exact value until the slider is moved (the slider snaps to 0.01 in log10). */
  #kappaExact = null;
  #tiles = null;
  #mapCanvas = null;
  #essCanvas = null;

  /** The lab's constants from the wasm module (ranges and defaults), set in setup(). */
  #c = null;

  build() {
    this.#stepsPerFrame = this.countAttribute("steps-per-frame", STEPS_PER_FRAME_DEFAULT, STEPS_PER_FRAME_MAX);
    // The range and the default come from the wasm module: configured in setup().
    this.#kappaSlider = this.slider({
      key: "kappa",
      label: "tempering exponent κ",
      step: 0.01,
      format: (v) => (10 ** v).toFixed(2),
    });
    this.#kappaSlider.input.addEventListener("input", () => {
      this.#kappaExact = null;
      this.guard(() => this.#applyKappa());
    });
    this.#kappaSlider.input.addEventListener("change", () => this.guard(() => this.persist(), { recovers: false }));
    this.#tiles = {
      step: this.tile("step (kidnaps)", "step"),
      recovery: this.tile("kidnap recovery", "recovery"),
      tracking: this.tile("tracking error", "tracking"),
      ess: this.tile("observed ESS / M", "ess"),
      predicted: this.tile("predicted exp(−κ²s²)", "predicted"),
      spread: this.tile("spread s (nats)", "spread"),
    };
    this.#mapCanvas = this.panel("map", this.canvas("Apartment map with particles", "map tempering-map", "map"));
    this.#essCanvas = this.panel("ess", this.canvas("Effective sample size over time", "", "ess"));
    this.append(
      this.panel("transport", el("div", { class: "controls transport" }, this.transportButtons("Step"))),
      el("div", { class: "controls" }, [
        this.#kappaSlider.wrap,
        this.panel("controls", el("span", { class: "group" }, [...this.seedControls(), ...this.linkButtons()])),
        this.panel("export", el("span", { class: "group", role: "group", "aria-label": "export" }, this.exportButtons())),
      ]),
      this.panel("tiles", el("div", { class: "tiles" }, Object.values(this.#tiles).map((t) => t.node))),
      el("div", { class: "pair" }, [this.#mapCanvas, this.#essCanvas]),
    );
  }

  #kappa() {
    return this.#kappaExact ?? 10 ** Number(this.#kappaSlider.input.value);
  }

  #config() {
    const c = this.#c;
    return {
      seed: Number(this.preset("seed", c.seed_default)),
      nParticles: Number(this.getAttribute("particles") || c.particles_default),
      kappa: this.#kappa(),
    };
  }

  /** The kappa slider from the module's range, at the preset (hash, attribute, default). */
  #configureSlider() {
    const c = this.#c;
    const kappa = Number(this.preset("kappa", c.kappa_default));
    const [lo, hi] = c.kappa_range;
    this.#kappaExact = Number.isFinite(kappa) ? kappa : null;
    this.#kappaSlider.configure({
      min: Math.log10(lo),
      max: Math.log10(hi),
      value: Math.log10(Number.isFinite(kappa) && kappa > 0 ? kappa : c.kappa_default),
    });
  }

  setup() {
    if (!this.#c) {
      this.#c = this.wasm.widgetConstants().tempering;
      this.#configureSlider();
    }
    const config = this.#config();
    // Never left holding a freed handle: if the new one fails, there is none.
    const old = this.handle;
    this.handle = null;
    old?.free();
    this.handle = new this.wasm.TemperingLab(config);
    this.#perCall = stepsPerCallCap(this.wasm, this.#c, this.handle, config.nParticles);
    this.showSeed(config.seed);
  }

  /** New seed: the same lab (kappa, particles) on another robot, scans and kidnaps. */
  reseed(seed) {
    this.pause();
    this.clearError();
    this.saveState({ ...this.#state(), seed });
    this.setup();
    this.refresh();
  }

  #applyKappa() {
    if (!this.handle) return;
    this.handle.setKappa(this.#kappa());
    this.refresh();
  }

  #state() {
    const c = this.#config();
    return { kappa: c.kappa.toFixed(2), seed: c.seed };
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
      { key: "step", label: "step", value: s.step },
      { key: "kidnaps", label: "kidnaps", value: s.kidnaps },
      { key: "recovery", label: "kidnap recovery", value: s.recovery_fraction },
      { key: "tracking", label: "tracking error (m)", value: s.tracking_error },
      { key: "ess", label: "observed ESS / M", value: s.ess_fraction },
      { key: "predicted", label: "predicted exp(−κ²s²)", value: s.predicted_ess_fraction },
      { key: "spread", label: "spread s (nats)", value: s.spread },
    ];
  }

  /** One frame while playing: `steps-per-frame` steps, or as many of them as fit in a slice. */
  tick() {
    const n = this.#meter.fit(this.#stepsPerFrame, this.#perCall, PLAY_SLICE_MS);
    this.#meter.run(n, (k) => this.handle.step(k));
  }

  /** The Step button: `steps-per-frame` steps, sliced over animation frames. */
  step() {
    return this.runSliced(this.#stepsPerFrame, this.#meter, (k) => this.handle.step(k), this.#perCall);
  }

  restart() {
    this.pause();
    this.handle.reset();
  }

  resetToPresets() {
    this.clearError();
    this.#configureSlider();
    this.setup();
    this.refresh();
  }

  /** While playing, the ESS history (a plot of 300 steps) is redrawn ten times a second. */
  #essDrawn = { at: -Infinity, key: "" };

  draw(dpr, dark) {
    if (this.paintable(this.#mapCanvas)) this.handle.drawMap(this.#mapCanvas, dpr, dark);
    const now = performance.now();
    const c = this.#essCanvas;
    const key = `${dpr} ${dark} ${c.width}x${c.height}`;
    const due = !this.playing || key !== this.#essDrawn.key || now - this.#essDrawn.at >= 100;
    if (due && this.paintable(c)) {
      this.handle.drawEss(c, dpr, dark);
      this.#essDrawn = { at: now, key };
    }
  }

  pause() {
    const wasPlaying = this.playing;
    super.pause();
    // The last frames' ESS points were not all drawn while playing.
    if (wasPlaying && this.handle && this.dataset.ready) this.refresh();
  }

  update() {
    const s = this.handle.snapshot();
    const t = this.#tiles;
    setText(t.step.value, `${s.step} (${s.kidnaps})`);
    setText(
      t.recovery.value,
      s.cycles_decided > 0 ? `${pct(s.recovery_fraction, 0)} (${s.recoveries}/${s.cycles_decided})` : s.kidnaps > 0 ? "pending" : "no kidnap yet",
    );
    setText(t.tracking.value, Number.isFinite(s.tracking_error) ? `${fmt(s.tracking_error, 3)} m` : "–");
    setText(t.ess.value, pct(s.ess_fraction));
    setText(t.predicted.value, pct(s.predicted_ess_fraction));
    setText(t.spread.value, fmt(s.spread, 2));
    this.label(this.#mapCanvas, "aria-label",
      `Apartment map at step ${s.step}: ${s.n_particles} particles, estimate ${fmt(s.estimate_error, 2)} m from the true robot; κ = ${fmt(s.kappa, 2)}.`,
    );
    this.label(this.#essCanvas, "aria-label",
      `Effective sample size: observed ${pct(s.ess_fraction)} of the particles, predicted ${pct(s.predicted_ess_fraction)} from spread ${fmt(s.spread, 2)} nats.`,
    );
    this.say(
      `Step ${s.step}, κ = ${fmt(s.kappa, 2)}: ${s.kidnaps} kidnaps, ${s.recoveries} of ${s.cycles_decided} decided cycles recovered; ` +
        `tracking error between kidnaps ${fmt(s.tracking_error, 3)} m; ` +
        `observed ESS ${pct(s.ess_fraction)} against predicted ${pct(s.predicted_ess_fraction)} (spread ${fmt(s.spread, 2)}).`,
    );
  }
}

reflectAttributes(InloopTempering);
