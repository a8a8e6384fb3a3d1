// The timing page: wall-clock times of the widgets' hot paths, measured in the page.
// Results are shown and left in window.benchResults for the browser test to print.
import { loadWasm } from "./lib/wasm.mjs";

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

  // Clinic slider moves: re-score on the cached scene, then redraw everything.
  let t0 = performance.now();
  const clinic = new wasm.Clinic(wasm.bookSeed(), 0.05);
  const clinicBuild = performance.now() - t0;
  const moves = [];
  const computeOnly = [];
  const drawOnly = [];
  for (let i = 0; i < 60; i++) {
    const sigma = 0.01 + ((i * 7) % 59) * 0.005;
    t0 = performance.now();
    clinic.setSigmaHit(sigma);
    const t1 = performance.now();
    clinic.draw(rel, pit, map, dpr, false);
    const t2 = performance.now();
    moves.push(t2 - t0);
    computeOnly.push(t1 - t0);
    drawOnly.push(t2 - t1);
  }
  t0 = performance.now();
  clinic.computeTable();
  const clinicTable = performance.now() - t0;
  clinic.free();

  // Tempering Lab steps with 1000 particles (compute only).
  const lab = new wasm.TemperingLab({ nParticles: 1000, kappa: 1 });
  const steps = [];
  for (let i = 0; i < 300; i++) {
    t0 = performance.now();
    lab.step(1);
    steps.push(performance.now() - t0);
  }
  lab.free();

  // The trainer's 12,000 epochs on the 1500-step log.
  const trainer = new wasm.FilterTrainer({});
  t0 = performance.now();
  trainer.step(12000);
  const trainMs = performance.now() - t0;
  const snap = trainer.snapshot();
  trainer.free();

  const results = {
    clinic_scene_build_ms: clinicBuild,
    clinic_slider_move: summary(moves),
    clinic_slider_compute_only: summary(computeOnly),
    clinic_slider_draw_only: summary(drawOnly),
    clinic_table_ms: clinicTable,
    tempering_step_1000_particles: summary(steps),
    trainer_12000_epochs_ms: trainMs,
    trainer_after: { r: snap.r, q: snap.q, coverage: snap.coverage, mean_nees: snap.mean_nees },
    targets: { clinic_slider_p95_ms: 8, tempering_step_ms: 1, trainer_12000_epochs_ms: 1000 },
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
