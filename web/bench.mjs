// The timing page: wall-clock times of the widgets' hot paths, measured in the page.
// Results are shown and left in window.benchResults for the browser test to print.
import { loadWasm } from "./lib/wasm.mjs";
import { withCssomStyles } from "./lib/csp.mjs";

function quantile(sorted, q) {
  if (!sorted.length) return NaN;
  const i = Math.min(sorted.length - 1, Math.max(0, Math.ceil(q * sorted.length) - 1));
  return sorted[i];
}

function summary(times) {
  const sorted = [...times].sort((a, b) => a - b);
  const mean = times.reduce((s, t) => s + t, 0) / times.length;
  return { n: times.length, mean_ms: mean, p50_ms: quantile(sorted, 0.5), p95_ms: quantile(sorted, 0.95), max_ms: sorted[sorted.length - 1] };
}

/** The page's wasm module's size in bytes, as served. */
async function wasmBytes() {
  const r = await fetch(new URL("pkg/inloop_wasm_bg.wasm", document.baseURI));
  return (await r.arrayBuffer()).byteLength;
}

function sizeCanvas(c) {
  const dpr = window.devicePixelRatio || 1;
  c.width = Math.round(c.clientWidth * dpr);
  c.height = Math.round(c.clientHeight * dpr);
}

async function run() {
  const out = document.getElementById("results");
  out.textContent = "running…";
  const wasm = await loadWasm();
  const dpr = window.devicePixelRatio || 1;
  const [rel, pit, map] = ["rel", "pit", "map"].map((id) => document.getElementById(id));
  for (const c of [rel, pit, map]) sizeCanvas(c);

  // A 1x1 canvas: drawing a chart on it costs next to nothing, so drawing one real canvas
  // with the other two tiny times that chart alone (the draw's profile, per canvas).
  const tiny = document.createElement("canvas");
  tiny.width = 1;
  tiny.height = 1;

  // Clinic slider moves: re-score on the cached scene (the worker's half, here on this
  // thread), then redraw what a move redraws (the page's half: the reliability diagram,
  // the PIT histogram and the clouds after the update) through a ClinicView.
  let t0 = performance.now();
  const clinic = new wasm.Clinic(wasm.bookSeed(), 0.05);
  const clinicBuild = performance.now() - t0;
  const view = new wasm.ClinicView();
  view.setGeometry(clinic.geometry());
  // Labels measured as under the page's strict CSP (lib/csp.mjs).
  const draw = (r, p, m) =>
    withCssomStyles(() => {
      view.drawReliability(r, dpr, false);
      view.drawPit(p, dpr, false);
      view.drawAfter(m, dpr, false);
    });
  const moves = [];
  const computeOnly = [];
  const drawOnly = [];
  for (let i = 0; i < 60; i++) {
    const sigma = 0.01 + ((i * 7) % 59) * 0.005;
    t0 = performance.now();
    clinic.setSigmaHit(sigma);
    const picture = clinic.picture();
    const t1 = performance.now();
    view.show(picture);
    draw(rel, pit, map);
    const t2 = performance.now();
    moves.push(t2 - t0);
    computeOnly.push(t1 - t0);
    drawOnly.push(t2 - t1);
  }
  // The draw by canvas: each chart drawn alone (the others on the 1x1 canvas), and the
  // floor of three 1x1 draws.
  const drawParts = { reliability: [], pit: [], map: [], none: [] };
  for (let i = 0; i < 40; i++) {
    for (const [part, canvases] of [
      ["reliability", [rel, tiny, tiny]],
      ["pit", [tiny, pit, tiny]],
      ["map", [tiny, tiny, map]],
      ["none", [tiny, tiny, tiny]],
    ]) {
      t0 = performance.now();
      draw(...canvases);
      drawParts[part].push(performance.now() - t0);
    }
  }
  // For the driver's CPU profile of the draw: n full redraws, nothing else.
  window.benchDrawLoop = (n) => {
    for (let i = 0; i < n; i++) draw(rel, pit, map);
  };
  t0 = performance.now();
  clinic.computeTable();
  const clinicTable = performance.now() - t0;

  // Tempering Lab steps with 1000 and 10,000 particles (compute only).
  const labSteps = (nParticles, n) => {
    const lab = new wasm.TemperingLab({ nParticles, kappa: 1 });
    const steps = [];
    for (let i = 0; i < n; i++) {
      t0 = performance.now();
      lab.step(1);
      steps.push(performance.now() - t0);
    }
    lab.free();
    return steps;
  };
  const steps = labSteps(1000, 300);
  const steps10k = labSteps(10000, 60);

  // The trainer's 12,000 epochs on the 1500-step log, in calls of at most maxEpochsPerCall().
  const trainer = new wasm.FilterTrainer({});
  t0 = performance.now();
  for (let left = 12000; left > 0; ) {
    const n = Math.min(left, trainer.maxEpochsPerCall());
    trainer.step(n);
    left -= n;
  }
  const trainMs = performance.now() - t0;
  const snap = trainer.snapshot();
  trainer.free();

  const results = {
    clinic_scene_build_ms: clinicBuild,
    clinic_slider_move: summary(moves),
    clinic_slider_compute_only: summary(computeOnly),
    clinic_slider_draw_only: summary(drawOnly),
    clinic_table_ms: clinicTable,
    clinic_draw_parts: Object.fromEntries(Object.entries(drawParts).map(([k, v]) => [k, summary(v)])),
    tempering_step_1000_particles: summary(steps),
    tempering_step_10000_particles: summary(steps10k),
    wasm_bytes: await wasmBytes(),
    trainer_12000_epochs_ms: trainMs,
    trainer_after: { r: snap.r, q: snap.q, coverage: snap.coverage, mean_nees: snap.mean_nees },
    targets: { clinic_slider_p95_ms: 5, tempering_step_ms: 0.5, trainer_12000_epochs_ms: 1000 },
    user_agent: navigator.userAgent,
  };
  window.benchResults = results;
  out.textContent = JSON.stringify(results, (k, v) => (typeof v === "number" ? Math.round(v * 1000) / 1000 : v), 2);
  document.body.dataset.done = "true";
}

document.getElementById("run").addEventListener("click", () => run().catch(showError));
function showError(e) {
  document.getElementById("results").textContent = `benchmark failed: ${e && e.message ? e.message : e}`;
  document.body.dataset.done = "error";
}
run().catch(showError);
