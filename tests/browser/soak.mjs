// The Tempering Lab soak (not in CI: ten minutes by default): the lab playing alone on a
// page in headless Chromium, its wasm memory (`memory.buffer.byteLength` of the page's
// module), the JS heap, the frame times and what one `snapshot()` of the lab costs (every
// frame takes one) sampled every 10 s, then summarised per minute. Memory and frame time
// must stay flat: a leak per step shows as growth, a history that grows without bound as
// a snapshot or a frame that creeps up.
//
//   cd tests/browser && npm ci
//   node soak.mjs [--minutes 10] [--every 10] [--particles N] [--out soak.json]
//
// Environment: CHROMIUM (default /usr/bin/chromium), WEB_ROOT (default ../../web, built by
// `./build.sh build`). It prints one line per sample and a Markdown table per minute.

import { writeFile } from "node:fs/promises";
import { dirname, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";
import { startServer } from "../../tools/serve.mjs";

const here = dirname(fileURLToPath(import.meta.url));

function options(argv) {
  const o = { minutes: 10, every: 10, particles: null, out: null };
  for (let i = 0; i < argv.length; i++) {
    const [flag, inline] = argv[i].split("=", 2);
    const value = () => inline ?? argv[++i];
    if (flag === "--minutes") o.minutes = Number(value());
    else if (flag === "--every") o.every = Number(value());
    else if (flag === "--particles") o.particles = Number(value());
    else if (flag === "--out") o.out = value();
    else throw new Error(`unknown argument '${argv[i]}'`);
  }
  for (const k of ["minutes", "every"]) if (!(o[k] > 0)) throw new Error(`--${k} must be a positive number`);
  return o;
}

function quantile(sorted, q) {
  if (!sorted.length) return NaN;
  return sorted[Math.min(sorted.length - 1, Math.max(0, Math.ceil(q * sorted.length) - 1))];
}

/** The page: the Tempering Lab alone, playing (the site's stylesheet and entry point). */
function soakPage(particles) {
  const attr = particles ? ` particles="${particles}"` : "";
  return `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>soak</title>
<link rel="stylesheet" href="style.css"><script type="module" src="inloop.mjs"></script></head>
<body><main><inloop-tempering${attr}></inloop-tempering></main></body></html>`;
}

async function main() {
  const o = options(process.argv.slice(2));
  const root = process.env.WEB_ROOT ? resolve(process.env.WEB_ROOT) : resolve(here, "../../web");
  const { server, url } = await startServer({ root });
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  });
  try {
    const context = await browser.newContext({ viewport: { width: 1100, height: 900 }, reducedMotion: "no-preference" });
    const page = await context.newPage();
    const errors = [];
    page.on("pageerror", (e) => errors.push(String(e)));
    page.on("console", (m) => m.type() === "error" && errors.push(m.text()));
    await page.route(url + "soak.html", (route) => route.fulfill({ contentType: "text/html; charset=utf-8", body: soakPage(o.particles) }));
    await page.goto(url + "soak.html");
    await page.waitForSelector('inloop-tempering[data-ready="true"]', { timeout: 60000 });
    // Frame intervals, and the page's module's memory (its init resolves to the same
    // instance's exports once loaded).
    await page.evaluate(async () => {
      const glue = await import("./pkg/inloop_wasm.js");
      const exports = await glue.default();
      window.__soak = { frames: [], memory: exports.memory };
      let last = null;
      const frame = (now) => {
        if (last !== null) window.__soak.frames.push(now - last);
        last = now;
        requestAnimationFrame(frame);
      };
      requestAnimationFrame(frame);
    });
    const lab = page.locator("inloop-tempering");
    if ((await lab.locator('[data-action="play"]').getAttribute("aria-pressed")) !== "true") await lab.locator('[data-action="play"]').click();
    const read = () =>
      page.evaluate(() => {
        const s = window.__soak;
        const frames = s.frames;
        s.frames = [];
        const lab = document.querySelector("inloop-tempering");
        // The median of 9 timings of 5 snapshots each (the clock is coarse).
        const times = [];
        for (let k = 0; k < 9; k++) {
          const t0 = performance.now();
          for (let j = 0; j < 5; j++) lab.handle.snapshot();
          times.push((performance.now() - t0) / 5);
        }
        times.sort((a, b) => a - b);
        return {
          snapshotMs: times[4],
          wasmBytes: s.memory.buffer.byteLength,
          jsHeap: performance.memory?.usedJSHeapSize ?? null,
          frames,
          step: parseInt(lab.querySelector('[data-tile="step"]').textContent, 10),
          playing: lab.playing,
          error: lab.querySelector(".widget-error")?.hidden === false,
        };
      });
    const start = await read();
    const t0 = Date.now();
    const samples = [];
    const total = Math.round((o.minutes * 60) / o.every);
    console.log(`soak: the Tempering Lab for ${o.minutes} min, a sample every ${o.every} s; wasm memory at start ${start.wasmBytes} bytes`);
    for (let k = 1; k <= total; k++) {
      await page.waitForTimeout(Math.max(0, t0 + k * o.every * 1000 - Date.now()));
      const s = await read();
      const sorted = [...s.frames].sort((a, b) => a - b);
      const sample = {
        t_s: Math.round((Date.now() - t0) / 1000),
        wasm_bytes: s.wasmBytes,
        js_heap_bytes: s.jsHeap,
        step: s.step,
        snapshot_ms: s.snapshotMs,
        frames: s.frames.length,
        frame_median_ms: quantile(sorted, 0.5),
        frame_p95_ms: quantile(sorted, 0.95),
        all_frames: s.frames,
      };
      samples.push(sample);
      console.log(
        `t=${sample.t_s}s step ${s.step} wasm ${s.wasmBytes} B, heap ${(s.jsHeap / 1e6).toFixed(1)} MB, snapshot ${s.snapshotMs.toFixed(2)} ms, ` +
          `${s.frames.length} frames, median ${sample.frame_median_ms.toFixed(1)} ms, p95 ${sample.frame_p95_ms.toFixed(1)} ms` +
          (s.playing ? "" : " (NOT PLAYING)") +
          (s.error ? " (ERROR SHOWN)" : ""),
      );
    }
    // Per minute: the frames of its samples pooled.
    const perMinute = [];
    const perMin = Math.round(60 / o.every);
    for (let m = 0; m * perMin < samples.length; m++) {
      const group = samples.slice(m * perMin, (m + 1) * perMin);
      const frames = group.flatMap((s) => s.all_frames).sort((a, b) => a - b);
      const last = group[group.length - 1];
      perMinute.push({
        minute: m + 1,
        wasm_bytes: last.wasm_bytes,
        js_heap_bytes: last.js_heap_bytes,
        step: last.step,
        snapshot_ms: last.snapshot_ms,
        frames: frames.length,
        frame_median_ms: quantile(frames, 0.5),
        frame_p95_ms: quantile(frames, 0.95),
      });
    }
    const end = samples[samples.length - 1];
    console.log("\n| minute | lab step | wasm memory (bytes) | JS heap (MB) | snapshot (ms) | frames | frame median (ms) | frame p95 (ms) |");
    console.log("|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (const r of perMinute) {
      console.log(
        `| ${r.minute} | ${r.step} | ${r.wasm_bytes} | ${(r.js_heap_bytes / 1e6).toFixed(1)} | ${r.snapshot_ms.toFixed(2)} | ${r.frames} | ${r.frame_median_ms.toFixed(1)} | ${r.frame_p95_ms.toFixed(1)} |`,
      );
    }
    console.log(`\nwasm memory: start ${start.wasmBytes} bytes, end ${end.wasm_bytes} bytes; console errors: ${errors.length}`);
    if (o.out) {
      const summary = { minutes: o.minutes, every_s: o.every, particles: o.particles, start_wasm_bytes: start.wasmBytes, end_wasm_bytes: end.wasm_bytes, per_minute: perMinute, errors };
      await writeFile(o.out, JSON.stringify(summary, null, 1) + "\n");
    }
    if (errors.length) console.log(errors.join("\n"));
  } finally {
    await browser.close();
    server.close();
  }
}

main().catch((e) => {
  console.error(`soak: ${e.message}`);
  process.exit(1);
});
