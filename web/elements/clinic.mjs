// <inloop-clinic>: the Calibration Clinic. Importing this module defines nothing;
// inloop.mjs registers the element.

import { InloopWidget } from "./base.mjs";
import { el, fmt } from "../lib/dom.mjs";
import { ClinicGrade } from "./clinic-grade.mjs";

/** The Calibration Clinic: the opening slider, the PIT instrument and the table. */
export class InloopClinic extends InloopWidget {
  static ns = "clinic";

  #sigmaSlider = null;
  /** A preset or a loaded row keeps its exact width until the slider is moved. */
  #sigmaExact = null;
  #rowButtons = [];
  #rowGroup = null;
  #weightsInput = null;
  #tiles = null;
  #relCanvas = null;
  #pitCanvas = null;
  #mapCanvas = null;
  #tableBody = null;
  #snap = null;
  /** The "grade your own sensor" panel (clinic-grade.mjs). */
  #grade = null;

  build() {
    const sigma = Number(this.preset("sigma", this.getAttribute("sigma-hit") || "0.05"));
    this.#sigmaSlider = this.slider({
      key: "sigma",
      label: "claimed σ_hit",
      min: 1,
      max: 30,
      step: 0.5,
      value: Number.isFinite(sigma) ? Math.min(30, Math.max(1, sigma * 100)) : 5,
      format: (v) => `${v.toFixed(1)} cm`,
    });
    this.#sigmaExact = Number.isFinite(sigma) ? sigma : null;
    this.#sigmaSlider.input.addEventListener("input", () => {
      this.#sigmaExact = null;
      this.guard(() => this.#applySigma());
    });
    // The row buttons are filled in from the wasm module's row list once it has loaded.
    this.#rowGroup = el("div", { class: "controls", role: "group", "aria-label": "load a row of the clinic table" }, [
      el("span", { class: "caption", text: "rows:" }),
    ]);
    // Other weights: any file `inloop-train export` writes (or the baked one, edited).
    this.#weightsInput = el("input", { type: "file", accept: ".json,application/json", "data-weights": "file" });
    this.#weightsInput.addEventListener("change", () => this.guard(() => this.#loadWeightsFile()));
    const weightsControls = el("div", { class: "controls", role: "group", "aria-label": "learned model weights" }, [
      el("label", {}, ["load weights (JSON) ", this.#weightsInput]),
      this.button("download the baked weights", () => this.#downloadBaked(), { "data-weights": "download" }),
    ]);
    this.#tiles = {
      sigma: this.tile("claimed σ_hit", "sigma"),
      nll: this.tile("held-out NLL", "nll"),
      ece: this.tile("ECE", "ece"),
      chi2: this.tile("PIT χ² (14 d.o.f.)", "chi2"),
      ess: this.tile("ESS after one update", "ess"),
      error: this.tile("posterior error", "error"),
    };
    this.#relCanvas = this.canvas("Reliability curve");
    this.#pitCanvas = this.canvas("PIT histogram");
    this.#mapCanvas = this.canvas("Particle clouds before and after weighting", "map");
    this.#tableBody = el("tbody");
    const table = el("table", { class: "clinic" }, [
      el("caption", { class: "caption", text: "The clinic table, computed in this page (same code as the clinic example)." }),
      el("thead", {}, [
        el("tr", {}, ["model", "claimed σ_hit", "held-out NLL", "ECE", "ESS after update", "posterior error"].map(
          (h) => el("th", { scope: "col", text: h }),
        )),
      ]),
      this.#tableBody,
    ]);
    this.append(
      el("div", { class: "controls" }, [this.#sigmaSlider.wrap, ...this.linkButtons()]),
      this.#rowGroup,
      weightsControls,
      el("div", { class: "tiles" }, Object.values(this.#tiles).map((t) => t.node)),
      el("div", { class: "pair" }, [this.#relCanvas, this.#pitCanvas]),
      this.#mapCanvas,
      table,
    );
    // The grade panel for the reader's own files (clinic-grade.mjs).
    this.#grade = new ClinicGrade(this);
    this.append(this.#grade.node);
  }

  autoplay() {
    return false;
  }

  #sigma() {
    return this.#sigmaExact ?? Number(this.#sigmaSlider.input.value) / 100;
  }

  #seed() {
    const s = this.preset("seed", null);
    return s === null ? this.wasm.bookSeed() : Number(s);
  }

  setup() {
    if (!this.#rowButtons.length) {
      this.#rowButtons = this.wasm.Clinic.rows().map(({ id, short_label }) =>
        this.button(short_label, () => this.#loadRow(id), { "data-row": id, "aria-pressed": "false" }),
      );
      this.#rowGroup.append(...this.#rowButtons);
    }
    this.#grade.attach(this.wasm);
    this.say("Building the clinic scene (readings and ray casts)…");
    this.handle = new this.wasm.Clinic(this.#seed(), this.#sigma());
    const row = this.preset("row", null);
    // The table needs EM and three fits: computed just after the first paint.
    setTimeout(() => this.guard(() => {
      this.handle.computeTable();
      this.#fillTable();
      if (row) this.#loadRow(row);
      this.dataset.table = "true";
    }), 0);
  }

  #applySigma() {
    if (!this.handle) return;
    this.handle.setSigmaHit(this.#sigma());
    this.persist();
    this.refresh();
  }

  #loadRow(id) {
    if (!this.handle) return;
    this.clearError();
    this.handle.loadRow(id);
    const snap = this.handle.snapshot();
    const slider = this.#sigmaSlider;
    this.#sigmaExact = snap.claimed_sigma_hit;
    slider.input.value = String(Math.min(30, Math.max(1, Math.round(snap.claimed_sigma_hit * 200) / 2)));
    slider.show();
    slider.output.textContent = `${(100 * snap.claimed_sigma_hit).toFixed(1)} cm`;
    slider.input.setAttribute("aria-valuetext", slider.output.textContent);
    this.#fillTable();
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
    this.handle.loadWeights(parsed);
    this.dataset.weights = file.name;
    this.#fillTable();
    this.persist();
    this.refresh();
  }

  /** Offers the baked clinic weights as a file (a local blob: no request leaves the page). */
  #downloadBaked() {
    const weights = this.wasm.Clinic.bakedWeights("clinic");
    const blob = new Blob([JSON.stringify(weights, null, 1)], { type: "application/json" });
    const a = el("a", { href: URL.createObjectURL(blob), download: "inloop-clinic-weights.json" });
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 0);
  }

  persist() {
    const entries = { sigma: this.#sigma().toFixed(3) };
    const shown = this.#snap?.shown;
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
    this.#sigmaExact = sigma;
    this.#sigmaSlider.input.value = String(sigma * 100);
    this.#sigmaSlider.show();
    this.handle.setSigmaHit(this.#sigma());
    this.#fillTable();
    this.refresh();
  }

  #fillTable() {
    const rows = this.handle.table();
    const shown = this.handle.snapshot().shown;
    this.#tableBody.replaceChildren(
      ...rows.map((r) =>
        el("tr", { "data-row": r.id, class: r.id === shown ? "active" : "" }, [
          el("th", { scope: "row", text: r.label }),
          el("td", { text: `${fmt(r.claimed_sigma_hit, 3)} m` }),
          el("td", { text: fmt(r.nll, 3) }),
          el("td", { text: fmt(r.ece, 4) }),
          el("td", { text: `${fmt(r.ess_percent, 2)}%` }),
          el("td", { text: `${fmt(r.posterior_error, 3)} m` }),
        ]),
      ),
    );
  }

  draw(dpr, dark) {
    this.handle.draw(this.#relCanvas, this.#pitCanvas, this.#mapCanvas, dpr, dark);
    this.#grade.draw(dpr, dark);
  }

  update() {
    const s = this.handle.snapshot();
    this.#snap = s;
    const t = this.#tiles;
    t.sigma.value.textContent = `${fmt(s.claimed_sigma_hit, 3)} m`;
    t.nll.value.textContent = fmt(s.nll, 3);
    t.ece.value.textContent = fmt(s.ece, 4);
    t.chi2.value.textContent = fmt(s.pit_chi2, 1);
    t.ess.value.textContent = `${fmt(s.ess_percent, 2)}%`;
    t.error.value.textContent = `${fmt(s.posterior_error, 3)} m`;
    for (const b of this.#rowButtons) b.setAttribute("aria-pressed", String(b.dataset.row === s.shown));
    for (const tr of this.#tableBody.querySelectorAll("tr")) tr.classList.toggle("active", tr.dataset.row === s.shown);
    const shape = s.pit_flat ? "close to flat" : "far from flat";
    this.#relCanvas.setAttribute(
      "aria-label",
      `Reliability curve for ${s.label}: expected calibration error ${fmt(s.ece, 4)}; the diagonal is perfect calibration.`,
    );
    this.#pitCanvas.setAttribute(
      "aria-label",
      `PIT histogram of ${s.n} held-out readings for ${s.label}: chi-squared ${fmt(s.pit_chi2, 1)} on 14 degrees of freedom, ${shape}.`,
    );
    this.#mapCanvas.setAttribute(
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
