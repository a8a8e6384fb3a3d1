// <inloop-clinic>: the Calibration Clinic. Importing this module defines nothing;
// inloop.mjs registers the element.
//
// The Clinic's state lives in a Web Worker (lib/clinic-worker.mjs): building a seed's
// scene, the table (EM and three fits), the claims register and the bootstrap never run
// on the page's thread. The page keeps a ClinicView, which draws the pictures the worker
// sends, and writes the tiles, the table and the claims from the worker's numbers.

import { InloopWidget, reflectAttributes } from "./base.mjs";
import { el, fmt, setAttr, setText } from "../lib/dom.mjs";
import { downloadBlob } from "../lib/export.mjs";
import { compileClinicWasm, loadPageWasm } from "../lib/wasm.mjs";
import { ClinicWorker } from "../lib/clinic-client.mjs";
import { ClinicGrade } from "./clinic-grade.mjs";
import { clinicTable, describe, fillClaims, fillOptima, fillTable } from "../lib/clinic-panels.mjs";
import { ClinicSpread } from "../lib/clinic-spread.mjs";

/** The stages of a run on one seed, in order (the progress bar counts them). */
const STAGES = [
  "building the scene (readings and ray casts)",
  "computing the table (EM and three fits)",
  "checking the chapter's claims and Exercise 5",
  "bootstrapping the intervals",
];

/** The Calibration Clinic: the opening slider, the PIT instrument, the table and the register. */
export class InloopClinic extends InloopWidget {
  static ns = "clinic";
  static attributes = { "sigma-hit": "number", seed: "number", row: "string" };
  /** The width set from outside replaces the reader's width and the row shown over it. */
  static presetKeys = { "sigma-hit": ["sigma", "row"] };
  /** "ess" is the chapter's two right-hand tiles with the clouds after the update. */
  static panelNames = [
    "controls", "rows", "weights", "export", "tiles", "ess", "reliability", "pit", "before", "after",
    "optima", "table", "claims", "grade",
  ];

  /** The Clinic's constants from the wasm module (slider, defaults, counts). */
  #c = null;
  #compiled = null;
  #worker = null;
  /** Which run the stages belong to; a new seed makes older results stale. */
  #run = 0;
  #seed = null;
  #busy = 0;
  #sigmaInFlight = false;
  #sigmaAgain = false;
  #sigmaSlider = null;
  /** A preset or a loaded row keeps its exact width until the slider is moved. */
  #sigmaExact = null;
  #markers = null;
  #rowButtons = [];
  #rowGroup = null;
  #weightsInput = null;
  #tiles = null;
  #relCanvas = null;
  #pitCanvas = null;
  #beforeCanvas = null;
  #afterCanvas = null;
  /** Counts the seeds shown; the map before the update is redrawn only for a new one. */
  #geometry = 0;
  #beforeDrawn = "";
  #progress = null;
  #status = null;
  #optima = null;
  #optimaBox = null;
  #table = [];
  #intervals = null;
  /** The spread over the robustness seeds (lib/clinic-spread.mjs). */
  #spread = null;
  #tableBody = null;
  #claimsSummary = null;
  #claimsList = null;
  #snap = null;
  /** The "grade your own sensor" panel (clinic-grade.mjs). */
  #grade = null;

  /** The page's module (the drawing); the Clinic's own module is compiled for its workers. */
  async loadModule() {
    const [wasm, compiled] = await Promise.all([loadPageWasm(), compileClinicWasm()]);
    this.#compiled = compiled;
    return wasm;
  }

  build() {
    // The slider's range, step and start come from the wasm module (setup()).
    this.#sigmaSlider = this.slider({
      key: "sigma",
      label: "claimed σ_hit",
      format: (v) => `${v.toFixed(1)} cm`,
    });
    const { input, track } = this.#sigmaSlider;
    input.addEventListener("input", () => {
      this.#sigmaExact = null;
      this.#requestSigma();
    });
    input.addEventListener("change", () => this.guard(() => this.persist(), { recovers: false }));
    // Exercise 5's two optimal widths, marked under the slider's track once computed.
    this.#markers = el("div", { class: "markers", "aria-hidden": "true" });
    track.append(this.#markers);
    // The row buttons are filled in from the wasm module's row list once it has loaded.
    this.#rowGroup = el("div", { class: "controls", role: "group", "aria-label": "load a row of the clinic table" }, [
      el("span", { class: "caption", text: "rows:" }),
    ]);
    // Other weights: any file `inloop-train export` writes (or the baked one, edited).
    this.#weightsInput = el("input", { type: "file", accept: ".json,application/json", "data-weights": "file" });
    this.#weightsInput.addEventListener("change", () => this.guard(() => this.#loadWeightsFile()));
    const weightsControls = el("div", { class: "controls", role: "group", "aria-label": "learned model weights" }, [
      el("label", { class: "file" }, ["load weights (JSON) ", this.#weightsInput]),
      this.button("download the baked weights", () => this.#downloadBaked(), { "data-weights": "download" }),
    ]);
    this.#progress = el("progress", { max: STAGES.length, value: 0 });
    this.#status = el("span", { class: "run-text", text: "" });
    const status = el("div", { class: "run-status", role: "status" }, [this.#progress, this.#status]);
    this.#tiles = {
      sigma: this.tile("claimed σ_hit", "sigma"),
      nll: this.tile("held-out NLL", "nll"),
      ece: this.tile("ECE", "ece"),
      chi2: this.tile("PIT χ²", "chi2"),
      ess: this.tile("ESS after one update", "ess"),
      error: this.tile("posterior error", "error"),
    };
    for (const key of ["sigma", "nll", "ece", "chi2"]) this.panel("tiles", this.#tiles[key].node);
    for (const key of ["ess", "error"]) this.panel("ess", this.#tiles[key].node);
    this.#relCanvas = this.panel("reliability", this.canvas("Reliability curve", "", "reliability"));
    this.#pitCanvas = this.panel("pit", this.canvas("PIT histogram", "", "pit"));
    this.#beforeCanvas = this.panel("before", this.canvas("Particle clouds before the update", "map clinic-map", "before"));
    this.#afterCanvas = this.panel("ess", this.canvas("Particle clouds after weighting by one scan", "map clinic-map", "after"));
    this.#optimaBox = el("section", { class: "optima", "aria-label": "Exercise 5: the best width by NLL and by ECE" }, [
      el("p", { class: "caption", text: "Exercise 5: the width that minimizes the held-out NLL and the one that minimizes the ECE, with what one update makes of each (computed once the table is)." }),
    ]);
    this.#tableBody = el("tbody");
    this.#spread = new ClinicSpread(this, {
      seeds: () => this.#c.robustness_seeds,
      compiled: () => this.#compiled,
      onDone: () => this.#fillTable(),
    });
    const table = clinicTable(this.#tableBody);
    this.#claimsSummary = el("summary", { text: "The chapter's claims on this seed (after the table)" });
    this.#claimsList = el("ol", { class: "claims-list" });
    const claims = el("details", { class: "claims" }, [this.#claimsSummary, this.#claimsList]);
    this.append(
      el("div", { class: "controls" }, [this.#sigmaSlider.wrap]),
      this.panel("controls", el("div", { class: "controls" }, [...this.seedControls(), ...this.linkButtons()])),
      this.panel("controls", status),
      this.panel("rows", this.#rowGroup),
      this.panel("weights", weightsControls),
      this.panel("export", el("div", { class: "controls", role: "group", "aria-label": "export" }, this.exportButtons())),
      el("div", { class: "tiles" }, Object.values(this.#tiles).map((t) => t.node)),
      // One grid for the four plots: those `panels` hides leave no hole.
      el("div", { class: "pair" }, [this.#relCanvas, this.#pitCanvas, this.#beforeCanvas, this.#afterCanvas]),
      this.panel("optima", this.#optimaBox),
      this.panel("table", el("div", { class: "table-box" }, [table])),
      this.panel("table", el("div", { class: "controls" }, this.#spread.nodes)),
      this.panel("claims", claims),
    );
    // The grade panel for the reader's own files (clinic-grade.mjs).
    this.#grade = new ClinicGrade(this);
    this.append(this.panel("grade", this.#grade.node));
  }

  autoplay() {
    return false;
  }

  #sigma() {
    return this.#sigmaExact ?? Number(this.#sigmaSlider.input.value) / 100;
  }

  /** Puts the slider at `sigma` metres (its cm scale snapped to its step, clamped). */
  #placeSlider(sigma) {
    const input = this.#sigmaSlider.input;
    const [lo, hi] = this.#c.sigma_hit_range.map((v) => 100 * v);
    const step = 100 * this.#c.sigma_hit_step;
    input.value = String(Math.min(hi, Math.max(lo, Math.round(100 * sigma / step) * step)));
    this.#sigmaSlider.show();
    this.#sigmaSlider.output.textContent = `${(100 * sigma).toFixed(1)} cm`;
    input.setAttribute("aria-valuetext", this.#sigmaSlider.output.textContent);
  }

  /** The slider's preset width: the hash, the sigma-hit attribute, the module's default. */
  #presetSigma() {
    const sigma = Number(this.preset("sigma", this.getAttribute("sigma-hit") ?? this.#c.sigma_hit_default));
    return Number.isFinite(sigma) ? sigma : this.#c.sigma_hit_default;
  }

  #presetSeed() {
    const s = this.preset("seed", null);
    return s === null ? this.#c.book_seed : Number(s);
  }

  async setup() {
    this.#c = this.wasm.widgetConstants().clinic;
    const c = this.#c;
    const [lo, hi] = c.sigma_hit_range;
    this.#sigmaSlider.configure({ min: 100 * lo, max: 100 * hi, step: 100 * c.sigma_hit_step });
    this.#sigmaExact = this.#presetSigma();
    this.#placeSlider(this.#sigmaExact);
    this.#tiles.chi2.node.firstChild.textContent = `PIT χ² (${c.pit_dof} d.o.f.)`;
    this.#spread.setSeeds(c.robustness_seeds);
    this.#rowButtons = this.wasm.ClinicView.rows().map(({ id, short_label }) =>
      this.button(short_label, () => this.#loadRow(id), { "data-row": id, "aria-pressed": "false" }),
    );
    this.#rowGroup.append(...this.#rowButtons);
    this.handle = new this.wasm.ClinicView();
    this.#grade.attach(this.wasm);
    this.#worker = new ClinicWorker(this.#compiled);
    const seed = this.#presetSeed();
    const run = await this.#open(seed);
    this.#continue(run, this.preset("row", null));
  }

  /** Sends one interactive operation; `data-busy` counts those in flight. */
  async #ask(op, args) {
    this.#busy += 1;
    this.dataset.busy = String(this.#busy);
    try {
      return await this.#worker.call(op, args);
    } finally {
      this.#busy -= 1;
      this.dataset.busy = String(this.#busy);
    }
  }

  #stage(k, run) {
    if (run !== this.#run) return;
    this.#progress.value = k;
    this.#status.textContent =
      k < STAGES.length ? `Seed ${this.#seed}: ${STAGES[k]}… (${k + 1} of ${STAGES.length})` : `Seed ${this.#seed}: done.`;
    this.dataset.stage = String(k);
  }

  /**
   * Tells the page's inline figures (`<inloop-value>`, elements/value.mjs) that a seed's
   * claims are coming (`inloop-claims-pending`) or here (`inloop-claims`, the worker's claim
   * views): one event, bubbling and composed, so every figure on the page updates together.
   */
  #announce(type, detail) {
    this.dispatchEvent(new CustomEvent(type, { bubbles: true, composed: true, detail }));
  }

  /** Stage 1: a new scene for `seed` in the worker, shown at the slider's width. */
  async #open(seed) {
    const run = ++this.#run;
    this.#seed = seed;
    this.showSeed(seed);
    for (const key of ["table", "claims", "optima", "intervals"]) delete this.dataset[key];
    this.#table = [];
    this.#announce("inloop-claims-pending", { seed });
    this.#intervals = null;
    this.#optima = null;
    this.#stage(0, run);
    const r = await this.#ask("open", { seed, sigma: this.#sigma() });
    if (run !== this.#run) return run;
    this.handle.setGeometry(r.geometry);
    this.#geometry += 1;
    this.#show(r);
    this.#fillTable();
    this.#fillOptima();
    this.#fillClaims(null);
    return run;
  }

  /** Stages 2-4 after the scene: table, claims and Exercise 5, intervals. */
  #continue(run, row) {
    const step = async () => {
      this.#stage(1, run);
      const { table } = await this.#worker.call("table");
      if (run !== this.#run) return;
      this.#table = table;
      this.#fillTable();
      this.dataset.table = "true";
      if (row) await this.#loadRow(row);
      this.#stage(2, run);
      const { optima } = await this.#worker.call("optima");
      const { claims } = await this.#worker.call("claims");
      if (run !== this.#run) return;
      this.#optima = optima;
      this.#fillOptima();
      this.dataset.optima = "true";
      this.#fillClaims(claims);
      this.dataset.claims = "true";
      this.#announce("inloop-claims", { seed: this.#seed, claims });
      this.#stage(3, run);
      const { intervals } = await this.#worker.call("intervals");
      if (run !== this.#run) return;
      this.#intervals = intervals;
      this.#fillTable();
      this.dataset.intervals = "true";
      this.#stage(STAGES.length, run);
    };
    // A stage that fails leaves the table incomplete: only Retry clears that message.
    step().catch((e) => {
      if (run === this.#run) this.showError(e, { sticky: true });
    });
  }

  /** New seed: store it in the link and rerun every stage on it, the slider kept. */
  async reseed(seed) {
    this.clearError();
    this.#seed = seed;
    // The new seed opens on the slider's width: a row shown before is not in the link.
    this.#snap = null;
    this.persist();
    const run = await this.#open(seed);
    this.refresh();
    this.#continue(run, null);
  }

  /** Before Retry: the worker ended, the row buttons removed, the view freed; runs under way are stale. */
  teardown() {
    this.#run += 1;
    this.#worker?.terminate();
    this.#worker = null;
    this.#busy = 0;
    this.dataset.busy = "0";
    this.#sigmaInFlight = false;
    this.#sigmaAgain = false;
    for (const b of this.#rowButtons) b.remove();
    this.#rowButtons = [];
    super.teardown();
  }

  /** The worker's answer to an operation that changes what is shown. */
  #show(r) {
    this.handle.show(r.picture);
    this.#snap = r.snapshot;
    this.dataset.shown = r.snapshot.shown;
  }

  /** A slider move: one re-score in flight at a time, the latest width next. */
  #requestSigma() {
    if (!this.handle) return;
    if (this.#sigmaInFlight) {
      this.#sigmaAgain = true;
      return;
    }
    this.#sigmaInFlight = true;
    this.#ask("sigma", { sigma: this.#sigma() })
      .then((r) => {
        this.#show(r);
        this.refresh();
      })
      .catch((e) => this.showError(e))
      .finally(() => {
        this.#sigmaInFlight = false;
        if (this.#sigmaAgain) {
          this.#sigmaAgain = false;
          this.#requestSigma();
        }
      });
  }

  /** Shows one row of the table (the worker computes the table first if it must). */
  async #loadRow(id) {
    if (!this.handle) return;
    this.clearError();
    const r = await this.#ask("row", { id });
    this.#show(r);
    this.#sigmaExact = r.snapshot.claimed_sigma_hit;
    this.#placeSlider(this.#sigmaExact);
    this.persist();
    this.refresh();
  }

  /** Shows a width of the hand-tuned family exactly (Exercise 5's buttons). */
  async #showWidth(sigma) {
    this.clearError();
    this.#sigmaExact = sigma;
    this.#placeSlider(sigma);
    const r = await this.#ask("sigma", { sigma });
    this.#show(r);
    this.persist();
    this.refresh();
  }

  /** Reads the chosen file, parses it and shows its model; core names any fault. */
  async #loadWeightsFile() {
    const file = this.#weightsInput.files && this.#weightsInput.files[0];
    if (!file || !this.handle) return;
    this.clearError();
    const text = await file.text();
    let parsed;
    try {
      parsed = JSON.parse(text);
    } catch (e) {
      throw new Error(`${file.name} is not JSON: ${e.message}`);
    }
    const r = await this.#ask("weights", { file: parsed });
    this.#show(r);
    this.dataset.weights = file.name;
    this.persist();
    this.refresh();
  }

  /** Offers the baked clinic weights as a file (a local blob: no request leaves the page). */
  async #downloadBaked() {
    const { weights } = await this.#ask("baked", { which: "clinic" });
    downloadBlob(new Blob([JSON.stringify(weights, null, 1)], { type: "application/json" }), "inloop-clinic-weights.json");
  }

  persist() {
    if (!this.#c) return;
    const entries = { sigma: this.#sigma().toFixed(3) };
    const shown = this.#snap?.shown;
    // A loaded weights file cannot live in a URL; the link keeps the slider's width.
    if (shown && shown !== "slider" && shown !== "weights") entries.row = shown;
    if (this.#seed !== null && this.#seed !== this.#c.book_seed) entries.seed = this.#seed;
    this.saveState(entries);
  }

  get state() {
    if (!this.#c) return {};
    return { sigma: Number(this.#sigma().toFixed(4)), seed: this.#seed, shown: this.#snap?.shown ?? "slider" };
  }

  numbers() {
    const s = this.#snap;
    if (!s) return [];
    return [
      { key: "sigma", label: "claimed σ_hit (m)", value: s.claimed_sigma_hit },
      { key: "nll", label: "held-out NLL", value: s.nll },
      { key: "ece", label: "ECE", value: s.ece },
      { key: "chi2", label: "PIT χ²", value: s.pit_chi2 },
      { key: "ess", label: "ESS after one update (%)", value: s.ess_percent },
      { key: "error", label: "posterior error (m)", value: s.posterior_error },
    ];
  }

  async resetToPresets() {
    this.clearError();
    this.#sigmaExact = this.#presetSigma();
    this.#placeSlider(this.#sigmaExact);
    const seed = this.#presetSeed();
    const row = this.preset("row", null);
    if (seed !== this.#seed) {
      const run = await this.#open(seed);
      this.refresh();
      this.#continue(run, row);
    } else if (row) {
      await this.#loadRow(row);
    } else {
      const r = await this.#ask("sigma", { sigma: this.#sigmaExact });
      this.#show(r);
      this.refresh();
    }
  }

  #fillTable() {
    fillTable(this.#tableBody, this.#table, { shown: this.#snap?.shown, intervals: this.#intervals, spread: this.#spread.spread });
  }

  /** Exercise 5's panel and the two marks on the slider's track. */
  #fillOptima() {
    const show = (key, label, sigma) => this.button(label, () => this.#showWidth(sigma), { "data-show-optimum": key });
    fillOptima(this.#optimaBox, this.#markers, this.#optima, this.#c?.sigma_hit_range, show);
  }

  /** The claims panel (null: not computed yet). */
  #fillClaims(claims) {
    fillClaims(this.#claimsSummary, this.#claimsList, claims, this.#seed);
  }
  draw(dpr, dark) {
    this.#grade.draw(dpr, dark);
    if (!this.handle.ready()) return;
    const h = this.handle;
    if (this.paintable(this.#relCanvas)) h.drawReliability(this.#relCanvas, dpr, dark);
    if (this.paintable(this.#pitCanvas)) h.drawPit(this.#pitCanvas, dpr, dark);
    if (this.paintable(this.#afterCanvas)) h.drawAfter(this.#afterCanvas, dpr, dark);
    // The map before the update changes only with the seed, the size or the palette.
    const b = this.#beforeCanvas;
    const key = `${this.#geometry} ${dpr} ${dark} ${b.width}x${b.height}`;
    if (key !== this.#beforeDrawn && this.paintable(b)) {
      h.drawBefore(b, dpr, dark);
      this.#beforeDrawn = key;
    }
  }

  update() {
    const s = this.#snap;
    if (!s) return;
    const t = this.#tiles;
    setText(t.sigma.value, `${fmt(s.claimed_sigma_hit, 3)} m`);
    setText(t.nll.value, fmt(s.nll, 3));
    setText(t.ece.value, fmt(s.ece, 4));
    setText(t.chi2.value, fmt(s.pit_chi2, 1));
    setText(t.ess.value, `${fmt(s.ess_percent, 2)}%`);
    setText(t.error.value, `${fmt(s.posterior_error, 3)} m`);
    for (const b of this.#rowButtons) setAttr(b, "aria-pressed", String(b.dataset.row === s.shown));
    for (const tr of this.#tableBody.querySelectorAll("tr")) tr.classList.toggle("active", tr.dataset.row === s.shown);
    const text = describe(s, this.#c);
    this.label(this.#relCanvas, "aria-label", text.reliability);
    this.label(this.#pitCanvas, "aria-label", text.pit);
    this.label(this.#beforeCanvas, "aria-label", text.before);
    this.label(this.#afterCanvas, "aria-label", text.after);
    this.say(text.summary);
  }
}

reflectAttributes(InloopClinic);
