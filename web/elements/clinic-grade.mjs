// "Grade your own sensor": the Calibration Clinic's panel for a robot's own files. The
// clinic element builds it (build), hands it the wasm module (setup) and asks it to
// redraw (draw); importing this module defines nothing.
//
// Files are dropped on the panel or chosen with its file input: a map (.yaml + .pgm) and a
// scan log (.csv), or a pair file (.csv with a z_star column), and optionally an nav2 AMCL
// parameter file (.yaml) or a model file (.json). A Worker (lib/grade-worker.mjs) reads
// and grades them, so the page never freezes; nothing is uploaded. The results are the
// report's own numbers: the tiles, the table and the two charts are read from the JSON
// report the Worker returns (Chapter 10's or nav2's, whichever score graded it), and the
// output files are offered for download.

import { el, fmt, nextId } from "../lib/dom.mjs";
import { withCssomStyles } from "../lib/csp.mjs";
import { workerUrl } from "../lib/assets.mjs";

const BEAM_FIELDS = [
  ["z_hit", 0.92],
  ["z_short", 0],
  ["z_max", 0.03],
  ["z_rand", 0.05],
  ["sigma_hit", 0.05],
  ["lambda_short", 1],
];
const DOWNLOADS = [
  ["amcl", "calibrated AMCL file", "amcl_calibrated.yaml", "amcl_yaml", "application/yaml"],
  ["model", "model file (JSON)", "model.json", "model_json", "application/json"],
  ["readings", "readings (CSV)", "readings.csv", "readings_csv", "text/csv"],
  ["json", "report (JSON)", "report.json", "report_json", "application/json"],
  ["md", "report (Markdown)", "report.md", "report_markdown", "text/markdown"],
];

/** The nav2 report's schema tag (`lab/src/grade/nav2/report.rs`). */
const NAV2_SCHEMA = "inloop-grade-nav2-v1";

/**
 * A nav2 report's rows in the shape the panel reads Chapter 10's in (the same numbers,
 * renamed: nav2's rows carry their held-out report in `held_out`).
 */
function nav2Rows(r) {
  return r.rows.map((x) => ({
    id: x.row,
    label: x.label,
    model: x.model,
    claimed_sigma_hit: x.model.sigma_hit,
    validation_nll: x.validation_nll,
    ...x.held_out,
  }));
}

/** What the page says to a dropped ROS 2 bag or CARMEN log: the command that reads them. */
const RECORDING_COMMAND = "cargo run --release -p inloop-lab --example grade -- --bag DIR (or --carmen LOG) --model amcl.yaml";

/** The role of a file, from its name and first bytes: map, pgm, scans, pairs, model, recording. */
async function classify(file) {
  const name = file.name.toLowerCase();
  const head = await file.slice(0, 8192).text();
  // A robot's own recording is read by the command (inloop-logs is native only).
  if (/\.(mcap|db3|log|clf|gz)$/.test(name) || /rosbag2_bagfile_information/.test(head)) return "recording";
  if (name.endsWith(".pgm") || /^P[25]\s/.test(head)) return "pgm";
  if (name.endsWith(".json")) return "model";
  if (name.endsWith(".csv") || name.endsWith(".txt")) {
    const header = head.split(/\r?\n/).find((l) => l.trim() && !l.trim().startsWith("#")) || "";
    const cells = header.split(",").map((c) => c.trim().replace(/^"|"$/g, ""));
    return cells.includes("z_star") ? "pairs" : "scans";
  }
  if (name.endsWith(".yaml") || name.endsWith(".yml")) return /^\s*image\s*:/m.test(head) ? "map" : "model";
  return "unknown";
}

const ROLE_TEXT = {
  map: "map (YAML)",
  pgm: "map image (PGM)",
  scans: "scan log",
  pairs: "pair file",
  model: "model (AMCL YAML or model JSON)",
};

/** Offers `text` as a file (a local blob: no request leaves the page). */
function download(text, name, type) {
  const blob = new Blob([text], { type });
  const a = el("a", { href: URL.createObjectURL(blob), download: name });
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 0);
}

/** The grade panel of one clinic element. */
export class ClinicGrade {
  #widget;
  /** The page's module (its drawGradeRow draws the charts), from the clinic element. */
  #wasm = null;
  #files = {};
  #worker = null;
  #result = null;
  #report = null;
  #shown = null;
  #canvases = null;
  #dpr = 1;
  #dark = false;
  #els = {};
  /** How many times the file list changed (the panel's data-files, for scripts and tests). */
  #changes = 0;

  /** Builds the panel's controls for `widget` (its `node` is appended by the widget). */
  constructor(widget) {
    this.#widget = widget;
    const e = this.#els;
    e.input = el("input", { type: "file", multiple: true, accept: ".yaml,.yml,.pgm,.csv,.txt,.json", "data-grade": "files" });
    e.input.addEventListener("change", () => this.#guard(() => this.#add([...e.input.files])));
    e.drop = el("div", { class: "grade-drop", "data-grade": "drop" }, [
      el("p", { text: "Drop your robot's files here: a map (.yaml and .pgm) with a scan log (.csv), or a pair file (.csv), and optionally an nav2 AMCL parameter file (.yaml) or a model file (.json). They are read in this page only; nothing is uploaded. A ROS 2 bag or a CARMEN log is graded by the command (--bag, --carmen), not here." }),
      el("label", {}, ["or choose them: ", e.input]),
    ]);
    e.drop.addEventListener("dragover", (ev) => {
      ev.preventDefault();
      e.drop.classList.add("over");
    });
    e.drop.addEventListener("dragleave", () => e.drop.classList.remove("over"));
    e.drop.addEventListener("drop", (ev) => {
      ev.preventDefault();
      e.drop.classList.remove("over");
      this.#guard(() => this.#add([...(ev.dataTransfer?.files || [])]));
    });
    e.list = el("ul", { class: "grade-files", "data-grade": "file-list" });
    const field = (label, input) => {
      const id = nextId("clinic-grade");
      input.id = id;
      return el("span", { class: "control" }, [el("label", { for: id, text: label }), input]);
    };
    e.kind = el("select", { "data-grade": "model-kind" }, [
      el("option", { value: "nav2", text: "nav2's defaults (or the model file given)" }),
      el("option", { value: "hand_tuned", text: "the hand-tuned family" }),
      el("option", { value: "typed", text: "a beam model typed in" }),
    ]);
    e.kind.addEventListener("change", () => this.#showModelFields());
    // Short option texts: a select is as wide as its longest, and the panel fits a 320 px phone.
    e.score = el("select", { "data-grade": "score" }, [
      el("option", { value: "", text: "default (nav2's for AMCL)" }),
      el("option", { value: "nav2", text: "nav2 AMCL's own" }),
      el("option", { value: "chapter10", text: "Chapter 10's" }),
    ]);
    e.sigma = el("input", { type: "number", min: 0.01, max: 0.3, step: 0.005, value: 0.05, "data-grade": "sigma" });
    e.beam = BEAM_FIELDS.map(([key, v]) => [key, el("input", { type: "number", step: "any", value: v, "data-grade": `beam-${key}` })]);
    e.sigmaField = field("σ_hit (m)", e.sigma);
    e.beamFields = el("span", { class: "controls" }, e.beam.map(([key, input]) => field(key, input)));
    e.maxRange = el("input", { type: "number", min: 0, step: "any", placeholder: "in the file", "data-grade": "max-range" });
    e.seed = el("input", { type: "number", min: 0, step: 1, value: 25, "data-grade": "seed" });
    e.pitSeed = el("input", { type: "text", inputmode: "numeric", placeholder: "from the seed", size: 22, "data-grade": "pit-seed" });
    e.run = el("button", { type: "button", "data-grade": "run", text: "Grade", disabled: true });
    e.run.addEventListener("click", () => this.#guard(() => this.#start()));
    e.clear = el("button", { type: "button", "data-grade": "clear", text: "Clear files" });
    e.clear.addEventListener("click", () => this.#guard(() => this.#clear()));
    e.cancel = el("button", { type: "button", "data-grade": "cancel", text: "Cancel", hidden: true });
    e.cancel.addEventListener("click", () => this.#guard(() => this.#cancel()));
    e.progress = el("progress", { max: 1, value: 0, "data-grade": "progress", "aria-label": "grade progress" });
    e.status = el("p", { class: "caption", "data-grade": "status", "aria-live": "polite", text: "No files yet." });
    e.error = el("div", { class: "grade-error", role: "alert", "data-grade": "error", hidden: true });
    e.results = el("div", { class: "grade-results", "data-grade": "results", hidden: true });
    this.node = el("section", { class: "clinic-grade", "data-grade": "panel", "data-state": "idle", "data-files": "0", "aria-label": "grade your own sensor" }, [
      el("h3", { text: "Grade your own sensor" }),
      el("p", { class: "caption", text: "The same instrument on your robot's map and log: the model as given, its fit (in nav2 AMCL's own terms under nav2's score, by EM under Chapter 10's), the NLL and ECE temperatures, each graded on held-out scans, and a calibrated AMCL file back." }),
      e.drop,
      e.list,
      el("div", { class: "controls" }, [field("model", e.kind), e.sigmaField, e.beamFields]),
      el("div", { class: "controls" }, [field("score", e.score)]),
      el("div", { class: "controls" }, [field("max range (m, pair files)", e.maxRange), field("seed", e.seed), field("PIT seed", e.pitSeed), e.run, e.cancel, e.clear]),
      e.progress,
      e.status,
      e.error,
      e.results,
    ]);
    this.#showModelFields();
  }

  /** Called by the widget's setup(), once the wasm module is loaded. */
  attach(wasm) {
    this.#wasm = wasm;
    this.#updateRun();
  }

  /** Called by the widget's draw(): repaints the charts at `dpr`, in the dark palette if `dark`. */
  draw(dpr, dark) {
    this.#dpr = dpr;
    this.#dark = dark;
    this.#paint();
  }

  #guard(fn) {
    try {
      const out = fn();
      if (out && typeof out.catch === "function") out.catch((e) => this.#fail(e));
    } catch (e) {
      this.#fail(e);
    }
  }

  #fail(e) {
    const text = e && e.message ? e.message : String(e);
    this.#els.error.hidden = false;
    this.#els.error.textContent = text;
    this.node.dataset.state = "error";
    this.#els.status.textContent = "The grade stopped: see the message below.";
    this.#updateRun();
  }

  #clearError() {
    this.#els.error.hidden = true;
    this.#els.error.textContent = "";
  }

  #showModelFields() {
    const kind = this.#els.kind.value;
    this.#els.sigmaField.hidden = kind !== "hand_tuned";
    this.#els.beamFields.hidden = kind !== "typed";
  }

  async #add(files) {
    this.#clearError();
    for (const file of files) {
      const role = await classify(file);
      if (role === "recording") throw new Error(`${file.name}: ROS 2 bags and CARMEN logs are not read in the page; grade them with the command: ${RECORDING_COMMAND}`);
      if (role === "unknown") throw new Error(`${file.name}: not a file a grade reads (.yaml, .pgm, .csv or .json)`);
      // One log per grade: a scan log replaces a pair file and the other way round.
      if (role === "scans") delete this.#files.pairs;
      if (role === "pairs") delete this.#files.scans;
      this.#files[role] = file;
    }
    this.#els.input.value = "";
    this.#listFiles();
  }

  #clear() {
    this.#clearError();
    this.#files = {};
    this.#listFiles();
  }

  #listFiles() {
    const items = Object.entries(this.#files).map(([role, f]) =>
      el("li", { "data-role": role, text: `${ROLE_TEXT[role]}: ${f.name} (${f.size} bytes)` }),
    );
    this.#els.list.replaceChildren(...items);
    // A model file, when given, is the model: the choice of a built-in one is moot.
    this.#els.kind.disabled = !!this.#files.model;
    this.#changes += 1;
    this.node.dataset.files = String(this.#changes);
    this.#updateRun();
    this.#els.status.textContent = this.#missing() || "Ready to grade.";
  }

  /** What is still needed before a grade can start, or "" when nothing is. */
  #missing() {
    const f = this.#files;
    if (!f.scans && !f.pairs) return "Add a scan log (with its map) or a pair file.";
    if (f.scans && !(f.map && f.pgm)) return "A scan log needs its map: add the map's .yaml and .pgm.";
    return "";
  }

  #updateRun() {
    this.#els.run.disabled = !this.#wasm || !!this.#worker || !!this.#missing();
    this.#els.cancel.hidden = !this.#worker;
  }

  /** Stops a grade under way (its Worker is ended; nothing it computed is kept). */
  #cancel() {
    if (!this.#worker) return;
    this.#worker.terminate();
    this.#worker = null;
    this.node.dataset.state = "idle";
    this.#els.progress.value = 0;
    this.#els.status.textContent = "Grade cancelled.";
    this.#updateRun();
  }

  #model() {
    if (this.#files.model) return { file: this.#files.model };
    const kind = this.#els.kind.value;
    if (kind === "hand_tuned") return { kind, sigmaHit: Number(this.#els.sigma.value) };
    if (kind === "typed") return { kind, params: Object.fromEntries(this.#els.beam.map(([k, input]) => [k, Number(input.value)])) };
    return { kind: "nav2" };
  }

  #options() {
    const options = { seed: Number(this.#els.seed.value) };
    const pit = this.#els.pitSeed.value.trim();
    if (pit) options.pit_seed = pit;
    if (this.#els.score.value) options.score = this.#els.score.value;
    return options;
  }

  #start() {
    const missing = this.#missing();
    if (missing) throw new Error(missing);
    this.#clearError();
    const f = this.#files;
    const log = f.scans
      ? { kind: "scans", file: f.scans, maxRange: null }
      : { kind: "pairs", file: f.pairs, maxRange: this.#els.maxRange.value === "" ? null : Number(this.#els.maxRange.value) };
    const worker = new Worker(workerUrl("lib/grade-worker.mjs"), { type: "module" });
    this.#worker = worker;
    this.node.dataset.state = "reading";
    this.#els.progress.value = 0;
    this.#els.status.textContent = `Reading ${log.file.name}…`;
    this.#updateRun();
    const done = () => {
      worker.terminate();
      this.#worker = null;
      this.#updateRun();
    };
    worker.onmessage = ({ data }) => this.#guard(() => {
      if (data.type === "read") {
        const share = data.total ? data.bytes / data.total : 1;
        this.#els.progress.value = 0.5 * share;
        const pass = data.pass === 2 ? ", second pass, as nav2's AMCL reads it" : "";
        this.#els.status.textContent = `Reading ${log.file.name}${pass}: ${Math.round(100 * share)}% (${(data.bytes / 1e6).toFixed(1)} of ${(data.total / 1e6).toFixed(1)} MB, ${data.rows} rows)`;
      } else if (data.type === "step") {
        this.node.dataset.state = "grading";
        this.#els.progress.value = 0.5 + (0.5 * data.step) / data.steps;
        this.#els.status.textContent = `Grading: step ${data.step + 1} of ${data.steps}, ${data.text}…`;
      } else if (data.type === "done") {
        done();
        return this.#show(data);
      } else if (data.type === "error") {
        done();
        this.#fail(new Error(data.message));
      }
    });
    worker.onerror = (ev) => {
      done();
      this.#fail(new Error(`the grade's worker failed: ${ev.message || "it could not start"}`));
    };
    worker.postMessage({ map: f.map || null, pgm: f.pgm || null, model: this.#model(), log, options: this.#options() });
  }

  async #show(result) {
    this.#result = result;
    const report = JSON.parse(result.report_json);
    const nav2 = report.schema === NAV2_SCHEMA;
    this.#report = nav2 ? { ...report, rows: nav2Rows(report) } : report;
    this.#shown = this.#report.written;
    this.#els.progress.value = 1;
    this.#buildResults();
    this.node.dataset.state = "done";
    this.node.dataset.score = result.score;
    const r = this.#report;
    const written = r.rows.find((x) => x.id === r.written).label;
    this.#els.status.textContent = nav2
      ? `Graded ${r.tally.scored} of ${r.tally.readings} readings under nav2's ${r.laser_model_type} score ` +
        `(${r.tally.readings - r.tally.scored} set aside as nav2 does) on ${r.split.held_out_scans} held-out scans; written back: ${written}.`
      : `Graded ${r.readings.graded} readings (${r.readings.set_aside} set aside) on ${r.split.held_out.scans} held-out scans; ` +
        `written back: ${written}.`;
  }

  /** The notes under the table: how each row was fitted, and the split. */
  #notes() {
    const r = this.#report;
    if (r.schema === NAV2_SCHEMA) {
      const d = r.downstream;
      const tile = (t) => `ESS ${fmt(t.ess_nav2, 2)}, error ${fmt(t.error_nav2, 3)} m (a product of the normalized densities: ESS ${fmt(t.ess_product, 2)}, error ${fmt(t.error_product, 3)} m)`;
      const raised = r.raised_from_zero.length
        ? ` Started from a small positive weight instead of the file's 0: ${r.raised_from_zero.join(", ")}.`
        : "";
      return [
        ["downstream", `What nav2 does with it: one update of ${d.clouds} clouds of ${d.particles} particles around held-out poses (prior error ${fmt(d.prior_error, 3)} m), combined as nav2 does (1 + Σ pz³): the model as given ${tile(d.given)}; the written one ${tile(d.written)}.`],
        ["fit", `Fitted by maximum likelihood of nav2's normalized per-beam density, model type kept (${r.laser_model_type}).${raised}`],
        ["temperatures", `Temperatures on validation (a σ_hit scale): s = ${fmt(r.temperatures[0], 4)} by NLL, s = ${fmt(r.temperatures[1], 4)} by ECE.`],
        ["split", `Split: fit ${r.split.fit_scans} scans, validation ${r.split.validation_scans}, held out ${r.split.held_out_scans}; PIT seed ${r.pit_seed}.`],
      ];
    }
    const em = r.em;
    const ll = em.mean_log_likelihood;
    const trap = em.zero_weight_trap.length
      ? `Zero-weight trap: ${em.zero_weight_trap.join(", ")} started at exactly 0 and stayed there; EM cannot bring back a component with no weight.`
      : "No component started at zero weight.";
    return [
      ["em", `EM: mean log-likelihood ${fmt(ll[0], 4)} → ${fmt(ll[ll.length - 1], 4)} nats per beam over ${r.em_iterations} iterations. ${trap}`],
      ["temperatures", `Temperatures on validation: s = ${fmt(r.temperature.nll.scale, 4)} by NLL, s = ${fmt(r.temperature.ece.scale, 4)} by ECE.`],
      ["split", `Split (${r.split.source === "file" ? "the file's split column" : `seed ${r.seed}`}): fit ${r.split.fit.scans} scans, validation ${r.split.validation.scans}, held out ${r.split.held_out.scans}; PIT seed ${r.pit_seed}.`],
    ];
  }

  #buildResults() {
    const r = this.#report;
    const e = this.#els;
    if (!this.#canvases) {
      // Created with the first result, so the clinic's own canvases are its only ones until then.
      this.#canvases = [
        el("canvas", { role: "img", "aria-label": "Reliability curve of the graded model", "data-grade": "reliability" }),
        el("canvas", { role: "img", "aria-label": "PIT histogram of the graded model", "data-grade": "pit" }),
      ];
      new ResizeObserver(() => this.#paint()).observe(this.#canvases[0]);
    }
    const tile = (label, key) => {
      const value = el("span", { class: "tile-value", "data-grade-tile": key, text: "–" });
      return { node: el("div", { class: "tile" }, [el("span", { class: "tile-label", text: label }), value]), value };
    };
    e.tiles = {
      sigma: tile("σ_hit", "sigma"),
      nll: tile("held-out NLL", "nll"),
      ece: tile("ECE", "ece"),
      chi2: tile("PIT χ² (14 d.o.f.)", "chi2"),
      p: tile("p-value", "p"),
      val: tile("validation NLL", "validation"),
    };
    e.rowButtons = r.rows.map((row) => {
      const b = el("button", { type: "button", "data-grade-row": row.id, "aria-pressed": "false", text: row.label });
      b.addEventListener("click", () => this.#guard(() => this.#select(row.id)));
      return b;
    });
    const head = ["model", "laser model", "σ_hit", "held-out NLL", "ECE", "PIT χ²", "validation NLL"];
    e.table = el("table", { class: "clinic", "data-grade": "table" }, [
      el("thead", {}, [el("tr", {}, head.map((h) => el("th", { scope: "col", text: h })))]),
      el("tbody", {}, r.rows.map((x) =>
        el("tr", { "data-grade-row": x.id }, [
          el("th", { scope: "row", text: x.id === r.written ? `${x.label} (written)` : x.label }),
          el("td", { text: x.model.laser_model_type }),
          el("td", { text: `${fmt(x.claimed_sigma_hit, 4)} m` }),
          el("td", { text: fmt(x.nll, 4) }),
          el("td", { text: fmt(x.ece, 4) }),
          el("td", { text: fmt(x.pit_chi2, 1) }),
          el("td", { text: fmt(x.validation_nll, 4) }),
        ]),
      )),
    ]);
    const notes = el("ul", { class: "grade-notes", "data-grade": "notes" },
      this.#notes().map(([key, text]) => el("li", { "data-grade": key, text })));
    const warnings = el("ul", { class: "grade-warnings", "data-grade": "warnings" },
      r.warnings.map((w) => el("li", { text: w })));
    const downloads = el("div", { class: "controls", role: "group", "aria-label": "download the grade's files" },
      DOWNLOADS.filter(([, , , field]) => typeof this.#result[field] === "string").map(([key, label, name, field, type]) => {
        const b = el("button", { type: "button", "data-grade-download": key, text: `download the ${label}` });
        b.addEventListener("click", () => download(this.#result[field], name, type));
        return b;
      }));
    e.results.replaceChildren(
      el("div", { class: "controls", role: "group", "aria-label": "show a graded model" }, e.rowButtons),
      el("div", { class: "tiles" }, Object.values(e.tiles).map((t) => t.node)),
      el("div", { class: "pair" }, this.#canvases),
      e.table,
      notes,
      ...(r.warnings.length ? [el("p", { class: "caption", text: "Warnings:" }), warnings] : []),
      downloads,
    );
    e.results.hidden = false;
    this.#select(this.#shown);
  }

  #select(id) {
    const row = this.#report.rows.find((x) => x.id === id);
    if (!row) throw new Error(`no graded row '${id}'`);
    this.#shown = id;
    const t = this.#els.tiles;
    t.sigma.value.textContent = `${fmt(row.claimed_sigma_hit, 4)} m`;
    t.nll.value.textContent = fmt(row.nll, 4);
    t.ece.value.textContent = fmt(row.ece, 4);
    t.chi2.value.textContent = fmt(row.pit_chi2, 1);
    t.p.value.textContent = fmt(row.pit_p_value, 3);
    t.val.value.textContent = fmt(row.validation_nll, 4);
    for (const b of this.#els.rowButtons) b.setAttribute("aria-pressed", String(b.dataset.gradeRow === id));
    for (const tr of this.#els.table.querySelectorAll("tbody tr")) tr.classList.toggle("active", tr.dataset.gradeRow === id);
    const [rel, pit] = this.#canvases;
    rel.setAttribute("aria-label", `Reliability curve of ${row.label} on the held-out readings: ECE ${fmt(row.ece, 4)}; the diagonal is perfect calibration.`);
    pit.setAttribute("aria-label", `PIT histogram of ${row.n} held-out readings for ${row.label}: chi-squared ${fmt(row.pit_chi2, 1)} on 14 degrees of freedom, p-value ${fmt(row.pit_p_value, 3)}.`);
    this.#paint();
  }

  #paint() {
    if (!this.#wasm || !this.#canvases || !this.#report) return;
    const row = this.#report.rows.find((x) => x.id === this.#shown);
    if (!row) return;
    const dpr = this.#dpr || window.devicePixelRatio || 1;
    for (const c of this.#canvases) {
      const w = Math.max(1, Math.round(c.clientWidth * dpr));
      const h = Math.max(1, Math.round(c.clientHeight * dpr));
      if (c.width !== w || c.height !== h) {
        c.width = w;
        c.height = h;
      }
    }
    const [rel, pit] = this.#canvases;
    const nominal = Float64Array.from(row.reliability, (p) => p[0]);
    const empirical = Float64Array.from(row.reliability, (p) => p[1]);
    const counts = Float64Array.from(row.pit_histogram);
    this.#guard(() =>
      withCssomStyles(() =>
        this.#wasm.drawGradeRow(row.label, row.ece, row.pit_chi2, row.n, nominal, empirical, counts, rel, pit, dpr, this.#dark),
      ),
    );
  }
}
