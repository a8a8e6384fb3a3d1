// inloop: the custom elements of Chapter 25's page.
//
// <inloop-trainer>, <inloop-tempering> and <inloop-clinic> share one wasm
// initialisation, start when they scroll into view, keep their state in the URL
// hash under their own prefix ("trainer.lr=0.05&clinic.sigma=0.05"), and catch
// their own errors: a failure shows as a message inside that widget only.
//
// Every number shown comes from the wasm module (inloop-core); this file only
// wires controls, canvases and text.

import init, * as wasm from "./pkg/inloop_wasm.js";

let wasmReady = null;
/** The wasm module, initialised once for every widget on the page. */
export function loadWasm() {
  if (!wasmReady) wasmReady = init().then(() => wasm);
  return wasmReady;
}

const reducedMotion = matchMedia("(prefers-reduced-motion: reduce)");
const darkScheme = matchMedia("(prefers-color-scheme: dark)");

// ------------------------------------------------------------------ URL hash

function readHash() {
  const map = new Map();
  const raw = location.hash.replace(/^#/, "");
  if (!raw) return map;
  for (const part of raw.split("&")) {
    const eq = part.indexOf("=");
    if (eq < 0) continue;
    map.set(decodeURIComponent(part.slice(0, eq)), decodeURIComponent(part.slice(eq + 1)));
  }
  return map;
}

function writeHash(map) {
  const parts = [];
  for (const [k, v] of map) parts.push(`${encodeURIComponent(k)}=${encodeURIComponent(v)}`);
  const hash = parts.length ? "#" + parts.join("&") : "";
  history.replaceState(null, "", location.pathname + location.search + hash);
}

// ------------------------------------------------------------------ DOM helpers

let uid = 0;
function nextId(prefix) {
  uid += 1;
  return `${prefix}-${uid}`;
}

function el(tag, attrs = {}, children = []) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === null || v === false) continue;
    if (k === "text") node.textContent = v;
    else if (k === "class") node.className = v;
    else node.setAttribute(k, v === true ? "" : String(v));
  }
  for (const child of children) node.append(child);
  return node;
}

function fmt(value, digits) {
  if (typeof value !== "number" || !Number.isFinite(value)) return "–";
  return value.toFixed(digits);
}

function pct(value, digits = 1) {
  if (typeof value !== "number" || !Number.isFinite(value)) return "–";
  // F3's predicted fractions reach 1e-5 and below: keep them readable, not "0.0%".
  if (value > 0 && 100 * value < 0.05) return (100 * value).toExponential(1) + "%";
  return (100 * value).toFixed(digits) + "%";
}

// ------------------------------------------------------------------ base element

/**
 * Shared machinery: lazy start on visibility, hash state, HiDPI canvases,
 * dark mode, the error box, the animation loop, Copy link and Reset.
 */
class InloopWidget extends HTMLElement {
  /** Prefix of this widget's keys in the URL hash. */
  get ns() {
    return this.getAttribute("ns") || this.constructor.ns;
  }

  connectedCallback() {
    if (this._built) return;
    this._built = true;
    this.classList.add("inloop-widget");
    this.canvases = [];
    this.playing = false;
    this.started = false;
    this.errorBox = el("div", { class: "widget-error", role: "alert", hidden: true });
    this.live = el("p", { class: "live-summary", "aria-live": "polite" });
    this.build();
    this.append(this.errorBox, this.live);
    this.status = this.live;
    this.live.textContent = "Loading when this widget scrolls into view…";
    const io = new IntersectionObserver((entries) => {
      if (entries.some((e) => e.isIntersecting)) {
        io.disconnect();
        this.start();
      }
    });
    io.observe(this);
    this._onScheme = () => this.redraw();
    darkScheme.addEventListener("change", this._onScheme);
    this._resize = new ResizeObserver(() => this.sizeCanvases());
  }

  disconnectedCallback() {
    this.pause();
    darkScheme.removeEventListener("change", this._onScheme);
    this._resize?.disconnect();
  }

  /** Preset value: the URL hash first, then the attribute, then the default. */
  preset(key, fallback) {
    const fromHash = readHash().get(`${this.ns}.${key}`);
    if (fromHash !== undefined) return fromHash;
    const attr = this.getAttribute(key);
    if (attr !== null) return attr;
    return fallback;
  }

  /** Stores this widget's settings in the hash (other widgets' keys are kept). */
  saveState(entries) {
    const map = readHash();
    for (const key of [...map.keys()]) if (key.startsWith(this.ns + ".")) map.delete(key);
    for (const [k, v] of Object.entries(entries)) map.set(`${this.ns}.${k}`, String(v));
    writeHash(map);
  }

  clearState() {
    const map = readHash();
    for (const key of [...map.keys()]) if (key.startsWith(this.ns + ".")) map.delete(key);
    writeHash(map);
  }

  /** A labelled range slider with its live output. */
  slider({ key, label, min, max, step, value, format }) {
    const id = nextId(`${this.ns}-${key}`);
    const input = el("input", { type: "range", id, min, max, step, value, name: key });
    const output = el("output", { for: id });
    const wrap = el("div", { class: "control slider" }, [
      el("label", { for: id, text: label }),
      input,
      output,
    ]);
    const show = () => {
      output.textContent = format(Number(input.value));
      input.setAttribute("aria-valuetext", output.textContent);
    };
    show();
    input.addEventListener("input", show);
    return { wrap, input, output, show };
  }

  button(text, onClick, attrs = {}) {
    const b = el("button", { type: "button", ...attrs, text });
    b.addEventListener("click", () => this.guard(onClick));
    return b;
  }

  tile(label, key) {
    const value = el("span", { class: "tile-value", "data-tile": key, text: "–" });
    const node = el("div", { class: "tile" }, [el("span", { class: "tile-label", text: label }), value]);
    return { node, value };
  }

  canvas(label, cls = "") {
    const c = el("canvas", { role: "img", "aria-label": label, class: cls });
    this.canvases.push(c);
    return c;
  }

  /** Common buttons: Copy link and Reset (to the page's presets). */
  linkButtons() {
    const copy = this.button("Copy link", async () => {
      this.persist();
      const url = location.href;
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

  say(text) {
    this.live.textContent = text;
  }

  showError(e) {
    const message = e && e.message ? e.message : String(e);
    this.errorBox.hidden = false;
    this.errorBox.textContent = `This widget hit a problem: ${message}`;
    this.pause();
  }

  clearError() {
    this.errorBox.hidden = true;
    this.errorBox.textContent = "";
  }

  /** Runs `fn`, showing any error inside this widget rather than breaking the page. */
  guard(fn) {
    try {
      const out = fn();
      if (out && typeof out.catch === "function") out.catch((e) => this.showError(e));
      return out;
    } catch (e) {
      this.showError(e);
      return undefined;
    }
  }

  async start() {
    if (this.started) return;
    this.started = true;
    try {
      this.wasm = await loadWasm();
      this.setup();
      for (const c of this.canvases) this._resize.observe(c);
      this.sizeCanvases();
      this.refresh();
      this.dataset.ready = "true";
      if (!reducedMotion.matches && this.autoplay()) this.play();
    } catch (e) {
      this.showError(e);
    }
  }

  autoplay() {
    return !this.hasAttribute("paused");
  }

  sizeCanvases() {
    const dpr = window.devicePixelRatio || 1;
    let changed = false;
    for (const c of this.canvases) {
      const w = Math.max(1, Math.round(c.clientWidth * dpr));
      const h = Math.max(1, Math.round(c.clientHeight * dpr));
      if (c.width !== w || c.height !== h) {
        c.width = w;
        c.height = h;
        changed = true;
      }
    }
    if (changed && this.dataset.ready) this.redraw();
  }

  redraw() {
    if (!this.handle) return;
    this.guard(() => this.draw(window.devicePixelRatio || 1, darkScheme.matches));
  }

  /** Redraws and updates tiles, labels and the live summary. */
  refresh() {
    this.redraw();
    this.guard(() => this.update());
  }

  play() {
    if (this.playing) return;
    this.playing = true;
    this.playButton?.setAttribute("aria-pressed", "true");
    if (this.playButton) this.playButton.textContent = "Pause";
    const frame = () => {
      if (!this.playing) return;
      const ok = this.guard(() => {
        this.tick();
        return true;
      });
      if (!ok) return;
      this.refresh();
      this._raf = requestAnimationFrame(frame);
    };
    this._raf = requestAnimationFrame(frame);
  }

  pause() {
    this.playing = false;
    if (this._raf) cancelAnimationFrame(this._raf);
    this._raf = 0;
    this.playButton?.setAttribute("aria-pressed", "false");
    if (this.playButton) this.playButton.textContent = "Play";
  }

  togglePlay() {
    if (this.playing) this.pause();
    else this.play();
  }

  /** Play/Pause, Step and Restart buttons wired to tick() and restart(). */
  transportButtons(stepLabel = "Step") {
    this.playButton = this.button("Play", () => this.togglePlay(), {
      "aria-pressed": "false",
      "data-action": "play",
    });
    const step = this.button(stepLabel, () => {
      this.pause();
      this.tick();
      this.refresh();
    }, { "data-action": "step" });
    const restart = this.button("Restart", () => {
      this.clearError();
      this.restart();
      this.refresh();
    }, { "data-action": "restart" });
    return [this.playButton, step, restart];
  }
}

// ------------------------------------------------------------------ trainer

const LR_MIN = 0.001;
const LR_MAX = 0.5;

/** The Differentiable Filter Trainer: evidence descent on (log r, log q). */
class InloopTrainer extends InloopWidget {
  static ns = "trainer";

  build() {
    const lr = Number(this.preset("lr", "0.05"));
    this.epochsPerFrame = Number(this.getAttribute("epochs-per-frame") || 40);
    this.budget = Number(this.getAttribute("epochs") || 12000);
    this.lrSlider = this.slider({
      key: "lr",
      label: "learning rate",
      min: Math.log10(LR_MIN),
      max: Math.log10(LR_MAX),
      step: 0.01,
      value: Math.log10(Number.isFinite(lr) && lr > 0 ? lr : 0.05),
      format: (v) => (10 ** v).toPrecision(2),
    });
    // A preset keeps its exact value until the slider is moved (the slider snaps to 0.01 in log10).
    this.lrExact = Number.isFinite(lr) ? lr : null;
    this.lrSlider.input.addEventListener("input", () => {
      this.lrExact = null;
      this.guard(() => this.applyLr());
    });
    const cheatId = nextId("trainer-cheat");
    this.cheatBox = el("input", { type: "checkbox", id: cheatId, name: "cheat" });
    this.cheatBox.checked = this.preset("cheat", "false") === "true";
    this.cheatBox.addEventListener("change", () => this.guard(() => this.applyCheat()));
    const cheat = el("div", { class: "control toggle" }, [
      this.cheatBox,
      el("label", { for: cheatId, text: "cheat: train on the state NLL (uses the truth)" }),
    ]);
    this.tiles = {
      epoch: this.tile("epoch", "epoch"),
      loss: this.tile("loss per step", "loss"),
      r: this.tile("r (true 0.08)", "r"),
      q: this.tile("q (true 0.25)", "q"),
      nees: this.tile("mean NEES", "nees"),
      coverage: this.tile("95% band coverage", "coverage"),
    };
    this.seriesCanvas = this.canvas("Filter plot", "wide");
    this.lossCanvas = this.canvas("Loss curve");
    this.paramsCanvas = this.canvas("r and q against truth");
    this.append(
      el("div", { class: "controls" }, [
        ...this.transportButtons(`Step ${this.epochsPerFrame * 5}`),
        this.lrSlider.wrap,
        cheat,
        ...this.linkButtons(),
      ]),
      el("div", { class: "tiles" }, Object.values(this.tiles).map((t) => t.node)),
      this.seriesCanvas,
      el("div", { class: "pair" }, [this.lossCanvas, this.paramsCanvas]),
    );
  }

  config() {
    const seed = Number(this.preset("seed", "1234"));
    const steps = Number(this.getAttribute("steps") || 1500);
    return {
      seed,
      steps,
      lr: this.lr(),
      loss: this.cheatBox.checked ? "state_nll" : "evidence",
    };
  }

  setup() {
    this.handle = new this.wasm.FilterTrainer(this.config());
  }

  lr() {
    return this.lrExact ?? 10 ** Number(this.lrSlider.input.value);
  }

  applyLr() {
    if (!this.handle) return;
    this.handle.setLr(this.lr());
    this.persist();
    this.update();
  }

  applyCheat() {
    if (!this.handle) return;
    this.clearError();
    this.handle.setLoss(this.cheatBox.checked ? "state_nll" : "evidence");
    this.persist();
    this.refresh();
  }

  persist() {
    const c = this.config();
    this.saveState({ lr: c.lr.toPrecision(3), cheat: c.loss === "state_nll", seed: c.seed });
  }

  tick(n) {
    const epochs = n ?? (this.playing ? this.epochsPerFrame : this.epochsPerFrame * 5);
    this.handle.step(epochs);
    const snap = this.handle.snapshot();
    if (this.playing && snap.epoch >= this.budget) {
      this.budget += 12000;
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
    this.lrExact = lr;
    this.lrSlider.input.value = String(Math.log10(lr));
    this.lrSlider.show();
    this.cheatBox.checked = this.getAttribute("cheat") === "true";
    this.setup();
    this.refresh();
  }

  draw(dpr, dark) {
    this.handle.draw(this.seriesCanvas, this.lossCanvas, this.paramsCanvas, dpr, dark);
  }

  update() {
    const s = this.handle.snapshot();
    this.snap = s;
    const t = this.tiles;
    t.epoch.value.textContent = String(s.epoch);
    t.loss.value.textContent = fmt(s.loss, 4);
    t.r.value.textContent = fmt(s.r, 4);
    t.q.value.textContent = fmt(s.q, 4);
    t.nees.value.textContent = fmt(s.mean_nees, 2);
    t.coverage.value.textContent = pct(s.coverage);
    const lossName = s.loss_kind === "evidence" ? "evidence loss" : "state NLL";
    this.seriesCanvas.setAttribute(
      "aria-label",
      `Filter plot: truth, measurements, filter mean and 95% band; the band covers ${pct(s.coverage)} of the true states, mean NEES ${fmt(s.mean_nees, 2)}.`,
    );
    this.lossCanvas.setAttribute("aria-label", `Loss curve: ${lossName} ${fmt(s.loss, 4)} nats per step after ${s.epoch} epochs.`);
    this.paramsCanvas.setAttribute(
      "aria-label",
      `r = ${fmt(s.r, 4)} (true ${s.r_true}) and q = ${fmt(s.q, 4)} (true ${s.q_true}) after ${s.epoch} epochs.`,
    );
    this.say(
      `Epoch ${s.epoch}, training on the ${lossName}: r = ${fmt(s.r, 4)} (true ${s.r_true}), q = ${fmt(s.q, 4)} (true ${s.q_true}); ` +
        `band coverage ${pct(s.coverage)}, mean NEES ${fmt(s.mean_nees, 2)}.`,
    );
  }
}

customElements.define("inloop-trainer", InloopTrainer);

// ------------------------------------------------------------------ tempering lab

const KAPPA_MIN = 0.1;
const KAPPA_MAX = 5;

/** The Tempering Lab: MCL with p(z|x)^kappa, kidnapped at intervals. */
class InloopTempering extends InloopWidget {
  static ns = "tempering";

  build() {
    const kappa = Number(this.preset("kappa", "1"));
    this.stepsPerFrame = Number(this.getAttribute("steps-per-frame") || 1);
    this.kappaSlider = this.slider({
      key: "kappa",
      label: "tempering exponent κ",
      min: Math.log10(KAPPA_MIN),
      max: Math.log10(KAPPA_MAX),
      step: 0.01,
      value: Math.log10(Number.isFinite(kappa) && kappa > 0 ? kappa : 1),
      format: (v) => (10 ** v).toFixed(2),
    });
    this.kappaExact = Number.isFinite(kappa) ? kappa : null;
    this.kappaSlider.input.addEventListener("input", () => {
      this.kappaExact = null;
      this.guard(() => this.applyKappa());
    });
    this.tiles = {
      step: this.tile("step (kidnaps)", "step"),
      recovery: this.tile("kidnap recovery", "recovery"),
      tracking: this.tile("tracking error", "tracking"),
      ess: this.tile("observed ESS / M", "ess"),
      predicted: this.tile("predicted exp(−κ²s²)", "predicted"),
      spread: this.tile("spread s (nats)", "spread"),
    };
    this.mapCanvas = this.canvas("Apartment map with particles", "map");
    this.essCanvas = this.canvas("Effective sample size over time", "map");
    this.append(
      el("div", { class: "controls" }, [
        ...this.transportButtons("Step"),
        this.kappaSlider.wrap,
        ...this.linkButtons(),
      ]),
      el("div", { class: "tiles" }, Object.values(this.tiles).map((t) => t.node)),
      el("div", { class: "pair" }, [this.mapCanvas, this.essCanvas]),
    );
  }

  kappa() {
    return this.kappaExact ?? 10 ** Number(this.kappaSlider.input.value);
  }

  config() {
    return {
      seed: Number(this.preset("seed", "25")),
      nParticles: Number(this.getAttribute("particles") || 1000),
      kappa: this.kappa(),
    };
  }

  setup() {
    this.handle = new this.wasm.TemperingLab(this.config());
  }

  applyKappa() {
    if (!this.handle) return;
    this.handle.setKappa(this.kappa());
    this.persist();
    this.refresh();
  }

  persist() {
    const c = this.config();
    this.saveState({ kappa: c.kappa.toFixed(2), seed: c.seed });
  }

  tick() {
    this.handle.step(this.stepsPerFrame);
  }

  restart() {
    this.pause();
    this.handle.reset();
  }

  resetToPresets() {
    this.clearError();
    const kappa = Number(this.getAttribute("kappa") || 1);
    this.kappaExact = kappa;
    this.kappaSlider.input.value = String(Math.log10(kappa));
    this.kappaSlider.show();
    this.setup();
    this.refresh();
  }

  draw(dpr, dark) {
    this.handle.draw(this.mapCanvas, this.essCanvas, dpr, dark);
  }

  update() {
    const s = this.handle.snapshot();
    this.snap = s;
    const t = this.tiles;
    t.step.value.textContent = `${s.step} (${s.kidnaps})`;
    t.recovery.value.textContent =
      s.cycles_decided > 0 ? `${pct(s.recovery_fraction, 0)} (${s.recoveries}/${s.cycles_decided})` : s.kidnaps > 0 ? "pending" : "no kidnap yet";
    t.tracking.value.textContent = Number.isFinite(s.tracking_error) ? `${fmt(s.tracking_error, 3)} m` : "–";
    t.ess.value.textContent = pct(s.ess_fraction);
    t.predicted.value.textContent = pct(s.predicted_ess_fraction);
    t.spread.value.textContent = fmt(s.spread, 2);
    this.mapCanvas.setAttribute(
      "aria-label",
      `Apartment map at step ${s.step}: ${s.n_particles} particles, estimate ${fmt(s.estimate_error, 2)} m from the true robot; κ = ${fmt(s.kappa, 2)}.`,
    );
    this.essCanvas.setAttribute(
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

customElements.define("inloop-tempering", InloopTempering);

// ------------------------------------------------------------------ clinic


/** The Calibration Clinic: the opening slider, the PIT instrument and the table. */
class InloopClinic extends InloopWidget {
  static ns = "clinic";

  build() {
    const sigma = Number(this.preset("sigma", this.getAttribute("sigma-hit") || "0.05"));
    this.sigmaSlider = this.slider({
      key: "sigma",
      label: "claimed σ_hit",
      min: 1,
      max: 30,
      step: 0.5,
      value: Number.isFinite(sigma) ? Math.min(30, Math.max(1, sigma * 100)) : 5,
      format: (v) => `${v.toFixed(1)} cm`,
    });
    this.sigmaExact = Number.isFinite(sigma) ? sigma : null;
    this.sigmaSlider.input.addEventListener("input", () => {
      this.sigmaExact = null;
      this.guard(() => this.applySigma());
    });
    // The row buttons are filled in from the wasm module's row list once it has loaded.
    this.rowButtons = [];
    this.rowGroup = el("div", { class: "controls", role: "group", "aria-label": "load a row of the clinic table" }, [
      el("span", { class: "caption", text: "rows:" }),
    ]);
    // Other weights: any file `inloop-train export` writes (or the baked one, edited).
    this.weightsInput = el("input", { type: "file", accept: ".json,application/json", "data-weights": "file" });
    this.weightsInput.addEventListener("change", () => this.guard(() => this.loadWeightsFile()));
    this.weightsControls = el("div", { class: "controls", role: "group", "aria-label": "learned model weights" }, [
      el("label", {}, ["load weights (JSON) ", this.weightsInput]),
      this.button("download the baked weights", () => this.downloadBaked(), { "data-weights": "download" }),
    ]);
    this.tiles = {
      sigma: this.tile("claimed σ_hit", "sigma"),
      nll: this.tile("held-out NLL", "nll"),
      ece: this.tile("ECE", "ece"),
      chi2: this.tile("PIT χ² (14 d.o.f.)", "chi2"),
      ess: this.tile("ESS after one update", "ess"),
      error: this.tile("posterior error", "error"),
    };
    this.relCanvas = this.canvas("Reliability curve");
    this.pitCanvas = this.canvas("PIT histogram");
    this.mapCanvas = this.canvas("Particle clouds before and after weighting", "map");
    this.tableBody = el("tbody");
    this.table = el("table", { class: "clinic" }, [
      el("caption", { class: "caption", text: "The clinic table, computed in this page (same code as the clinic example)." }),
      el("thead", {}, [
        el("tr", {}, ["model", "claimed σ_hit", "held-out NLL", "ECE", "ESS after update", "posterior error"].map(
          (h) => el("th", { scope: "col", text: h }),
        )),
      ]),
      this.tableBody,
    ]);
    this.append(
      el("div", { class: "controls" }, [this.sigmaSlider.wrap, ...this.linkButtons()]),
      this.rowGroup,
      this.weightsControls,
      el("div", { class: "tiles" }, Object.values(this.tiles).map((t) => t.node)),
      el("div", { class: "pair" }, [this.relCanvas, this.pitCanvas]),
      this.mapCanvas,
      this.table,
    );
  }

  autoplay() {
    return false;
  }

  sigma() {
    return this.sigmaExact ?? Number(this.sigmaSlider.input.value) / 100;
  }

  seed() {
    const s = this.preset("seed", null);
    return s === null ? this.wasm.bookSeed() : Number(s);
  }

  setup() {
    if (!this.rowButtons.length) {
      this.rowButtons = this.wasm.Clinic.rows().map(({ id, short_label }) =>
        this.button(short_label, () => this.loadRow(id), { "data-row": id, "aria-pressed": "false" }),
      );
      this.rowGroup.append(...this.rowButtons);
    }
    this.say("Building the clinic scene (readings and ray casts)…");
    this.handle = new this.wasm.Clinic(this.seed(), this.sigma());
    const row = this.preset("row", null);
    // The table needs EM and three fits: computed just after the first paint.
    setTimeout(() => this.guard(() => {
      this.handle.computeTable();
      this.fillTable();
      if (row) this.loadRow(row);
      this.dataset.table = "true";
    }), 0);
  }

  applySigma() {
    if (!this.handle) return;
    this.handle.setSigmaHit(this.sigma());
    this.persist();
    this.refresh();
  }

  loadRow(id) {
    if (!this.handle) return;
    this.clearError();
    this.handle.loadRow(id);
    const snap = this.handle.snapshot();
    this.sigmaExact = snap.claimed_sigma_hit;
    this.sigmaSlider.input.value = String(Math.min(30, Math.max(1, Math.round(snap.claimed_sigma_hit * 200) / 2)));
    this.sigmaSlider.show();
    this.sigmaSlider.output.textContent = `${(100 * snap.claimed_sigma_hit).toFixed(1)} cm`;
    this.sigmaSlider.input.setAttribute("aria-valuetext", this.sigmaSlider.output.textContent);
    this.fillTable();
    this.persist();
    this.refresh();
  }

  /** Reads the chosen file, parses it and shows its model; core names any fault. */
  async loadWeightsFile() {
    const file = this.weightsInput.files && this.weightsInput.files[0];
    if (!file || !this.handle) return;
    this.clearError();
    const text = await file.text();
    let parsed;
    try {
      parsed = JSON.parse(text);
    } catch (e) {
      throw new Error(`${file.name} is not JSON: ${e.message}`);
    }
    this.handle.loadWeights(parsed);
    this.dataset.weights = file.name;
    this.fillTable();
    this.persist();
    this.refresh();
  }

  /** Offers the baked clinic weights as a file (a local blob: no request leaves the page). */
  downloadBaked() {
    const weights = this.wasm.Clinic.bakedWeights("clinic");
    const blob = new Blob([JSON.stringify(weights, null, 1)], { type: "application/json" });
    const a = el("a", { href: URL.createObjectURL(blob), download: "inloop-clinic-weights.json" });
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 0);
  }

  persist() {
    const entries = { sigma: this.sigma().toFixed(3) };
    const shown = this.snap?.shown;
    if (this.handle) {
      const now = this.handle.snapshot().shown;
      // A loaded weights file cannot live in a URL; the link keeps the slider's width.
      if (now !== "slider" && now !== "weights") entries.row = now;
    } else if (shown && shown !== "slider" && shown !== "weights") entries.row = shown;
    const s = this.preset("seed", null);
    if (s !== null) entries.seed = s;
    this.saveState(entries);
  }

  resetToPresets() {
    this.clearError();
    const sigma = Number(this.getAttribute("sigma-hit") || 0.05);
    this.sigmaExact = sigma;
    this.sigmaSlider.input.value = String(sigma * 100);
    this.sigmaSlider.show();
    this.handle.setSigmaHit(this.sigma());
    this.fillTable();
    this.refresh();
  }

  fillTable() {
    const rows = this.handle.table();
    const shown = this.handle.snapshot().shown;
    this.tableBody.replaceChildren(
      ...rows.map((r) => {
        const tr = el("tr", { "data-row": r.id, class: r.id === shown ? "active" : "" }, [
          el("th", { scope: "row", text: r.label }),
          el("td", { text: `${fmt(r.claimed_sigma_hit, 3)} m` }),
          el("td", { text: fmt(r.nll, 3) }),
          el("td", { text: fmt(r.ece, 4) }),
          el("td", { text: `${fmt(r.ess_percent, 2)}%` }),
          el("td", { text: `${fmt(r.posterior_error, 3)} m` }),
        ]);
        return tr;
      }),
    );
  }

  draw(dpr, dark) {
    this.handle.draw(this.relCanvas, this.pitCanvas, this.mapCanvas, dpr, dark);
  }

  update() {
    const s = this.handle.snapshot();
    this.snap = s;
    const t = this.tiles;
    t.sigma.value.textContent = `${fmt(s.claimed_sigma_hit, 3)} m`;
    t.nll.value.textContent = fmt(s.nll, 3);
    t.ece.value.textContent = fmt(s.ece, 4);
    t.chi2.value.textContent = fmt(s.pit_chi2, 1);
    t.ess.value.textContent = `${fmt(s.ess_percent, 2)}%`;
    t.error.value.textContent = `${fmt(s.posterior_error, 3)} m`;
    for (const b of this.rowButtons) b.setAttribute("aria-pressed", String(b.dataset.row === s.shown));
    for (const tr of this.tableBody.querySelectorAll("tr")) tr.classList.toggle("active", tr.dataset.row === s.shown);
    const shape = s.pit_flat ? "close to flat" : "far from flat";
    this.relCanvas.setAttribute(
      "aria-label",
      `Reliability curve for ${s.label}: expected calibration error ${fmt(s.ece, 4)}; the diagonal is perfect calibration.`,
    );
    this.pitCanvas.setAttribute(
      "aria-label",
      `PIT histogram of ${s.n} held-out readings for ${s.label}: chi-squared ${fmt(s.pit_chi2, 1)} on 14 degrees of freedom, ${shape}.`,
    );
    this.mapCanvas.setAttribute(
      "aria-label",
      `Twelve particle clouds in the Apartment before and after one weighting step: ESS ${fmt(s.ess_percent, 2)}% of the particles, ` +
        `posterior error ${fmt(s.posterior_error, 3)} m against a prior error of ${fmt(s.prior_error, 3)} m.`,
    );
    this.say(
      `${s.label}: claimed σ_hit ${fmt(s.claimed_sigma_hit, 3)} m, held-out NLL ${fmt(s.nll, 3)}, ECE ${fmt(s.ece, 4)}, ` +
        `PIT χ² ${fmt(s.pit_chi2, 1)}; after one update the ESS is ${fmt(s.ess_percent, 2)}% and the posterior error ${fmt(s.posterior_error, 3)} m.`,
    );
  }
}

customElements.define("inloop-clinic", InloopClinic);

export { InloopWidget, InloopTrainer, InloopTempering, InloopClinic, el, fmt, pct, readHash };
