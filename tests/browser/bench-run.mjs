// The browser half of `./build.sh bench` (not a test: its numbers are reported, never
// judged). In headless Chromium, on the page as `./build.sh build` made it:
//   1. web/bench.html's timings (Clinic slider move, compute and draw apart and the draw
//      by canvas; Tempering Lab steps at 1000 and 10,000 particles; the trainer);
//   2. a CPU profile of the Clinic's full redraw (Chrome's sampling profiler), summed by
//      where the time went (wasm, the canvas 2-D calls, JavaScript, the rest);
//   3. web/index.html with all three widgets started and running: the time from
//      navigation to the first widget that is ready for input, and every long task
//      (> 50 ms, the Long Tasks API) on the main thread meanwhile; the run is traced, and
//      each task of the page's main thread that lasted 50 ms is attributed to what ran in
//      it (its CPU time beside its wall time, and the trace event with the most self time:
//      a script's function by file, a layout, a paint, a garbage collection).
//
//   node bench-run.mjs OUT.json      (CHROMIUM: the browser, default /usr/bin/chromium)
import { writeFile } from "node:fs/promises";
import { dirname, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";
import { startServer } from "../../tools/serve.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const out = process.argv[2];
if (!out) {
  console.error("usage: node bench-run.mjs OUT.json");
  process.exit(2);
}
const RUN_MS = 6000;
/** The trace's categories: the main thread's tasks, and what ran inside them. */
const TRACE_CATEGORIES = ["toplevel", "devtools.timeline", "v8.execute", "disabled-by-default-devtools.timeline"];
/** A task this long (ms, wall) is a long task (the Long Tasks API's threshold). */
const LONG_TASK_MS = 50;

/** What a trace event stands for in an attribution: a function by its file, else its name. */
function label(e) {
  const d = e.args?.data;
  if ((e.name === "FunctionCall" || e.name === "EvaluateScript" || e.name === "v8.compile") && d) {
    const file = (d.url || "").split("/").pop() || "(inline)";
    return `${file} ${d.functionName || "(top level)"}`.trim();
  }
  if (e.name === "EventDispatch" && d?.type) return `event ${d.type}`;
  return e.name;
}

/**
 * Each task of the renderers' main threads that lasted LONG_TASK_MS or more in `trace`:
 * its wall and CPU time (ms) and its events' self times by label, largest first. Self time
 * is an event's duration less its children's, nested by the trace's timestamps.
 */
function longTaskCauses(trace) {
  const events = trace.traceEvents ?? trace;
  const main = new Set(events.filter((e) => e.ph === "M" && e.name === "thread_name" && e.args?.name === "CrRendererMain").map((e) => `${e.pid}:${e.tid}`));
  const byThread = new Map();
  for (const e of events) {
    const key = `${e.pid}:${e.tid}`;
    if (e.ph !== "X" || !main.has(key) || typeof e.dur !== "number") continue;
    if (!byThread.has(key)) byThread.set(key, []);
    byThread.get(key).push(e);
  }
  const tasks = [];
  for (const list of byThread.values()) {
    list.sort((a, b) => a.ts - b.ts || b.dur - a.dur);
    for (let i = 0; i < list.length; i++) {
      const task = list[i];
      if (task.name !== "ThreadControllerImpl::RunTask" || task.dur < LONG_TASK_MS * 1000) continue;
      const end = task.ts + task.dur;
      const self = new Map();
      const stack = [{ e: task, self: task.dur }];
      const close = (frame) => self.set(label(frame.e), (self.get(label(frame.e)) ?? 0) + Math.max(0, frame.self));
      for (let j = i + 1; j < list.length && list[j].ts < end; j++) {
        const e = list[j];
        while (stack.length > 1 && stack[stack.length - 1].e.ts + stack[stack.length - 1].e.dur <= e.ts) close(stack.pop());
        stack[stack.length - 1].self -= e.dur;
        stack.push({ e, self: e.dur });
      }
      while (stack.length) close(stack.pop());
      tasks.push({
        start_us: task.ts,
        wall_ms: task.dur / 1000,
        cpu_ms: (task.tdur ?? task.dur) / 1000,
        self_ms: [...self.entries()]
          .map(([what, us]) => ({ what, ms: us / 1000 }))
          .filter((x) => x.ms >= 0.5)
          .sort((a, b) => b.ms - a.ms)
          .slice(0, 6),
      });
    }
  }
  return tasks.sort((a, b) => a.start_us - b.start_us);
}
const TAGS = ["inloop-clinic", "inloop-tempering", "inloop-trainer"];

const { server, url: base } = await startServer({ root: resolve(here, "../../web") });
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking"],
});

/** Self time of a CPU profile, by category and by function, in ms. */
function summarizeProfile(profile) {
  const dt = new Map();
  const { samples, timeDeltas, nodes } = profile;
  const byId = new Map(nodes.map((n) => [n.id, n]));
  for (let i = 0; i < samples.length; i++) dt.set(samples[i], (dt.get(samples[i]) || 0) + (timeDeltas[i] || 0) / 1000);
  const categories = {};
  const functions = {};
  for (const [id, ms] of dt) {
    const { functionName, url } = byId.get(id).callFrame;
    const wasm = url.endsWith(".wasm") || /^wasm-function|^\$/.test(functionName);
    const category = wasm
      ? "wasm"
      : functionName === "(garbage collector)"
        ? "garbage collection"
        : functionName === "(idle)" || functionName === "(program)" || functionName === "(root)"
          ? "(program): the browser's own native code"
          : url === ""
            ? "browser built-ins (canvas 2-D calls)"
            : url.endsWith("inloop_wasm.js")
              ? "wasm-bindgen glue"
              : "other JavaScript";
    categories[category] = (categories[category] || 0) + ms;
    const name = wasm ? "(wasm)" : `${functionName || "(anonymous)"}${url ? " " + url.split("/").pop() : ""}`;
    functions[name] = (functions[name] || 0) + ms;
  }
  const top = Object.entries(functions)
    .sort((a, b) => b[1] - a[1])
    .slice(0, 10)
    .map(([name, ms]) => ({ name, ms }));
  return { categories_ms: categories, top_self_ms: top };
}

const result = {};
try {
  // 1 and 2: the timing page, then a profile of 100 full redraws of the Clinic.
  {
    const context = await browser.newContext({ viewport: { width: 1100, height: 900 } });
    const page = await context.newPage();
    await page.goto(base + "bench.html");
    await page.waitForFunction(() => document.body.dataset.done, null, { timeout: 300000 });
    const done = await page.evaluate(() => document.body.dataset.done);
    if (done !== "true") throw new Error(`bench.html failed: ${await page.locator("#results").textContent()}`);
    result.bench_page = await page.evaluate(() => window.benchResults);
    const cdp = await context.newCDPSession(page);
    await cdp.send("Profiler.enable");
    await cdp.send("Profiler.setSamplingInterval", { interval: 100 });
    await cdp.send("Profiler.start");
    const t0 = Date.now();
    await page.evaluate(() => window.benchDrawLoop(100));
    const wall = Date.now() - t0;
    const { profile } = await cdp.send("Profiler.stop");
    result.clinic_draw_profile = { redraws: 100, wall_ms: wall, ...summarizeProfile(profile) };
    await context.close();
  }
  // 3: the chapter page, all widgets running.
  {
    const context = await browser.newContext({ viewport: { width: 1100, height: 900 }, reducedMotion: "no-preference" });
    await context.addInitScript(() => {
      window.__longTasks = [];
      window.__firstReady = null;
      new PerformanceObserver((list) => {
        for (const e of list.getEntries()) window.__longTasks.push({ start_ms: e.startTime, duration_ms: e.duration });
      }).observe({ type: "longtask", buffered: true });
      new MutationObserver(() => {
        if (window.__firstReady === null && document.querySelector("[data-ready='true']")) {
          window.__firstReady = { ms: performance.now(), tag: document.querySelector("[data-ready='true']").localName };
        }
      }).observe(document, { subtree: true, attributes: true, attributeFilter: ["data-ready"] });
    });
    const page = await context.newPage();
    await page.goto(base + "index.html");
    await page.waitForFunction(() => window.__firstReady !== null, null, { timeout: 60000 });
    const firstReady = await page.evaluate(() => window.__firstReady);
    const runStart = await page.evaluate(() => performance.now());
    await browser.startTracing(page, { categories: TRACE_CATEGORIES });
    let trace;
    try {
      for (const tag of TAGS) {
        await page.locator(tag).scrollIntoViewIfNeeded();
        await page.waitForSelector(`${tag}[data-ready="true"]`, { timeout: 60000 });
      }
      await page.waitForTimeout(RUN_MS);
    } finally {
      trace = JSON.parse((await browser.stopTracing()).toString());
    }
    const tasks = await page.evaluate(() => window.__longTasks);
    result.page = {
      first_interactive_ms: firstReady.ms,
      first_interactive_widget: firstReady.tag,
      run_ms: RUN_MS,
      long_tasks_before_run: tasks.filter((t) => t.start_ms < runStart),
      long_tasks_while_running: tasks.filter((t) => t.start_ms >= runStart),
      long_tasks_traced_while_running: longTaskCauses(trace),
    };
    await context.close();
  }
  result.user_agent = await browser.version();
} finally {
  await browser.close();
  server.close();
}
await writeFile(out, JSON.stringify(result, null, 1) + "\n");
const b = result.bench_page;
console.log(
  `browser: clinic move p95 ${b.clinic_slider_move.p95_ms.toFixed(2)} ms (compute ${b.clinic_slider_compute_only.p95_ms.toFixed(2)}, ` +
    `draw ${b.clinic_slider_draw_only.p95_ms.toFixed(2)}); tempering step ${b.tempering_step_1000_particles.mean_ms.toFixed(3)} ms ` +
    `(10k: ${b.tempering_step_10000_particles.mean_ms.toFixed(2)} ms); first widget ready at ${result.page.first_interactive_ms.toFixed(0)} ms; ` +
    `long tasks while running: ${result.page.long_tasks_while_running.length}`,
);
for (const t of result.page.long_tasks_traced_while_running) {
  console.log(`  traced task ${t.wall_ms.toFixed(0)} ms wall, ${t.cpu_ms.toFixed(0)} ms CPU: ${t.self_ms.map((x) => `${x.what} ${x.ms.toFixed(1)}`).join(", ")}`);
}
console.log(`wrote ${out}`);
