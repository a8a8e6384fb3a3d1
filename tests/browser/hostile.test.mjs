// Hostile input from a shared link, a careless host page and a forced fault: the widgets
// answer each with a readable message in the widget concerned and keep the others
// running. A URL hash with malformed percent-encoding is ignored part by part with a
// note; every failure (start, a slider move, a Step, a weights load) leaves a message
// and a Retry button that rebuilds that widget, and the message clears once the widget
// works again; long work (an epochs-per-frame of 200,000, a Tempering Lab at its most
// particles) is sliced. The widgets' goal is no task on the main thread of 50 ms or more
// (the browser's long-task threshold), which each run prints and the benchmark reports;
// the test fails where slicing has plainly broken, a task of SLICING_BROKEN_MS of CPU.

import assert from "node:assert/strict";
import { join } from "node:path";
import { assertPainted, clinicSettled, openWidget, pageTest, setRange, shotDir, tileTexts } from "./harness.mjs";

const TAGS = ["inloop-clinic", "inloop-tempering", "inloop-trainer"];

// A task of this much CPU means the work was not sliced: unsliced, the 100,000-epoch Step
// computes for seconds and a 40-step Step at 20,000 particles for about 700 ms, while a
// sliced task holds at most its budget or one indivisible step (17-25 ms at 20,000
// particles on the machines measured), one drawing and a collection. Twice the long-task
// threshold, so that a slower CPU of the same kind, on which the 50 ms goal is missed by a
// few milliseconds (printed, and reported by the benchmark), does not fail the suite.
const SLICING_BROKEN_MS = 100;

/** Opens every widget of index.html in turn (each starts when it scrolls into view). */
async function openAll(page) {
  const widgets = {};
  for (const tag of TAGS) widgets[tag] = await openWidget(page, tag);
  return widgets;
}

/** The text of a widget's error box, or null when it is hidden. */
async function errorText(widget) {
  const box = widget.locator(":scope > .widget-error");
  return (await box.isHidden()) ? null : box.locator(".widget-error-text").textContent();
}

async function waitError(widget, pattern) {
  await widget.locator(":scope > .widget-error").waitFor({ state: "visible", timeout: 30000 });
  const text = await errorText(widget);
  assert.match(text, pattern, `error box says: ${text}`);
  assert.ok(await widget.locator(':scope > .widget-error button[data-action="retry"]').isVisible(), "no Retry button beside the message");
  return text;
}

async function waitNoError(widget, what) {
  await widget.locator(":scope > .widget-error").waitFor({ state: "hidden", timeout: 30000 }).catch(() => {});
  assert.equal(await errorText(widget), null, `${what}: the error box is still up`);
}

/** The trainer's Step still trains: the epoch tile grows by a Step's epochs. */
async function trainerStillSteps(page) {
  const t = page.locator("inloop-trainer").first();
  const before = Number((await tileTexts(t)).epoch);
  await t.locator('[data-action="step"]').click();
  await page.waitForFunction((b) => Number(document.querySelector('inloop-trainer [data-tile="epoch"]').textContent) > b, before);
}

pageTest("hash: malformed percent-encoding is ignored with a note in its widget; the rest of the link is used", async ({ page, base, watch }) => {
  await page.goto(base + "index.html#clinic.sigma=%E0%A4%A&trainer.lr=0.1&tempering.kappa=2");
  const w = await openAll(page);
  await page.waitForSelector('inloop-clinic[data-table="true"]', { timeout: 60000 });
  const note = w["inloop-clinic"].locator(':scope > .widget-note [data-note="hash"]');
  assert.match(await note.textContent(), /clinic\.sigma=%E0%A4%A/, "the clinic's note does not quote the part ignored");
  // The clinic ran at its preset width; the other widgets got their keys.
  assert.equal((await tileTexts(w["inloop-clinic"])).sigma, "0.050 m");
  assert.equal(await w["inloop-trainer"].locator('input[type="range"]').inputValue(), "-1", "trainer.lr=0.1 not used");
  assert.equal(Number(await w["inloop-tempering"].locator('input[type="range"]').inputValue()).toFixed(2), Math.log10(2).toFixed(2), "tempering.kappa=2 not used");
  for (const tag of ["inloop-tempering", "inloop-trainer"]) {
    assert.equal(await w[tag].locator(":scope > .widget-note").isHidden(), true, `${tag} shows a note about another widget's key`);
  }
  for (const tag of TAGS) assert.equal(await errorText(w[tag]), null, `${tag} shows an error`);
  assert.deepEqual(watch.consoleErrors, []);
  // Saving state rewrites the link without the malformed part, and the note goes.
  await setRange(w["inloop-clinic"].locator('input[type="range"]'), 7);
  await clinicSettled(page);
  assert.ok(!(await page.evaluate(() => location.hash)).includes("%E0%A4%A"), "the malformed part survived a save");
  assert.ok(await w["inloop-clinic"].locator(":scope > .widget-note").isHidden(), "the note stayed after the link was rewritten");
});

pageTest("hash: a lone % in a key of no widget is noted once on the page and every widget starts", async ({ page, base }) => {
  await page.goto(base + "index.html#nowidget.x%=1&%=2&trainer.lr=0.02&tempering.ka%ppa=3");
  const w = await openAll(page);
  const notes = await page.locator('.widget-note [data-note="hash"]').allTextContents();
  const orphans = notes.filter((n) => n.includes("nowidget.x%=1"));
  assert.equal(orphans.length, 1, `the orphan part should be noted by exactly one widget: ${JSON.stringify(notes)}`);
  assert.match(orphans[0], /"%=2"/, "the part with no prefix is not noted");
  assert.match(await w["inloop-tempering"].locator(':scope > .widget-note').textContent(), /tempering\.ka%ppa=3/);
  assert.equal((10 ** Number(await w["inloop-trainer"].locator('input[type="range"]').inputValue())).toFixed(2), "0.02", "trainer.lr=0.02 not used");
  for (const tag of TAGS) assert.equal(await errorText(w[tag]), null, `${tag} shows an error`);
});

pageTest("a widget that fails to start says why; Retry rebuilds it while the others keep running", async ({ page, base }) => {
  await page.goto(base + "index.html");
  await page.evaluate(() => {
    const bad = document.createElement("inloop-tempering");
    bad.id = "bad";
    bad.setAttribute("particles", "3");
    bad.setAttribute("ns", "bad");
    document.querySelector("main").prepend(bad);
  });
  const bad = page.locator("#bad");
  await bad.scrollIntoViewIfNeeded();
  await waitError(bad, /particles = 3/);
  await openWidget(page, "inloop-trainer");
  await trainerStillSteps(page);
  // The host fixes the attribute; Retry builds the widget anew.
  await bad.evaluate((n) => n.setAttribute("particles", "200"));
  await bad.locator('[data-action="retry"]').click();
  await page.waitForSelector('#bad[data-ready="true"]', { timeout: 30000 });
  await waitNoError(bad, "after Retry");
  await bad.locator('[data-action="step"]').click();
  assert.equal((await tileTexts(bad)).step, "1 (0)");
});

pageTest("a wasm module that fails to load: the widget says so, and Retry fetches it again", async ({ page, base, watch }) => {
  // The server answers the page's module with 503 until the test lets it through.
  let refuse = true;
  let fetched = 0;
  await page.route(/\/pkg\/inloop_wasm_bg\.wasm$/, (route) => {
    fetched += 1;
    return refuse ? route.fulfill({ status: 503, body: "down for maintenance" }) : route.continue();
  });
  await page.goto(base + "index.html");
  const trainer = page.locator("inloop-trainer");
  await trainer.scrollIntoViewIfNeeded();
  await waitError(trainer, /could not load \/pkg\/inloop_wasm_bg\.wasm: HTTP 503/);
  const refused = fetched;
  assert.ok(refused >= 1, "the module was never requested");
  refuse = false;
  await trainer.locator('[data-action="retry"]').click();
  await page.waitForSelector('inloop-trainer[data-ready="true"]', { timeout: 30000 });
  await waitNoError(trainer, "after Retry");
  assert.ok(fetched > refused, "Retry did not fetch the module again");
  await trainerStillSteps(page);
  // The browser logs each refused request; those are the 503s this test served, and only those.
  const refusedLog = /status of 503/;
  assert.equal(watch.consoleErrors.filter((m) => refusedLog.test(m)).length, refused, "one console line per refused request");
  const rest = watch.consoleErrors.filter((m) => !refusedLog.test(m));
  watch.consoleErrors.length = 0;
  watch.consoleErrors.push(...rest);
});

pageTest("a failed slider move and a failed Step leave a message and Retry; the next good move clears it", async ({ page, base }) => {
  await page.goto(base + "index.html");
  const w = await openAll(page);
  const trainer = w["inloop-trainer"];
  const lr = trainer.locator('input[type="range"]');
  // A fault injected once into the handle: the first move fails, the second works.
  await trainer.evaluate((n) => {
    const h = n.handle;
    const real = h.setLr;
    h.setLr = function () {
      h.setLr = real;
      throw new Error("injected fault in setLr");
    };
  });
  await setRange(lr, -1.5);
  await waitError(trainer, /injected fault in setLr/);
  await setRange(lr, -1.4);
  await waitNoError(trainer, "after a good slider move");
  // A Step that always fails, until Retry builds a new handle.
  const lab = w["inloop-tempering"];
  await lab.evaluate((n) => {
    n.handle.step = () => {
      throw new Error("injected fault in step");
    };
  });
  await lab.locator('[data-action="step"]').click();
  await waitError(lab, /injected fault in step/);
  await trainerStillSteps(page);
  await lab.locator('[data-action="retry"]').click();
  await page.waitForSelector('inloop-tempering[data-ready="true"]');
  await waitNoError(lab, "after Retry");
  await lab.locator('[data-action="step"]').click();
  assert.equal((await tileTexts(lab)).step, "1 (0)", "the rebuilt lab does not step");
});

pageTest("clinic: a bad weights file leaves a message, the next good slider move clears it; Retry rebuilds the worker", async ({ page, base }) => {
  await page.goto(base + "index.html");
  const w = await openAll(page);
  const clinic = w["inloop-clinic"];
  await page.waitForSelector('inloop-clinic[data-table="true"]', { timeout: 60000 });
  await clinicSettled(page);
  const input = clinic.locator('input[data-weights="file"]');
  const bad = { format: "inloop-beamnet-v1", hidden: 2, params: [1, 2, 3] };
  await input.setInputFiles({ name: "short.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(bad)) });
  await waitError(clinic, /weights file/);
  await setRange(clinic.locator('input[type="range"]'), 9);
  await clinicSettled(page);
  await waitNoError(clinic, "after a good slider move");
  assert.equal((await tileTexts(clinic)).sigma, "0.090 m");
  // A fault in the page's view on a slider move: message, then Retry rebuilds the view and
  // the worker, with the same row buttons (not twice as many) and the table again.
  const rows = await clinic.locator("button[data-row]").count();
  await clinic.evaluate((n) => {
    n.handle.show = () => {
      throw new Error("injected fault in show");
    };
  });
  await setRange(clinic.locator('input[type="range"]'), 11);
  await waitError(clinic, /injected fault in show/);
  await trainerStillSteps(page);
  await clinic.locator('[data-action="retry"]').click();
  await page.waitForSelector('inloop-clinic[data-table="true"][data-ready="true"]', { timeout: 60000 });
  await clinicSettled(page);
  await waitNoError(clinic, "after Retry");
  assert.equal(await clinic.locator("button[data-row]").count(), rows, "Retry duplicated the row buttons");
  await clinic.locator('button[data-row="em"]').click();
  await clinicSettled(page);
  assert.equal(await clinic.locator('button[data-row="em"]').getAttribute("aria-pressed"), "true");
});

/**
 * Runs `fn` and returns the page's long tasks: the PerformanceObserver's 'longtask'
 * entries (wall time over 50 ms), and, from a trace of the same stretch, every task of a
 * renderer's main thread that lasted 50 ms or more with the CPU time its thread spent in
 * it. On this shared machine a task can be long on the wall clock only because the
 * thread was descheduled; the assertions use the CPU time, which is the work the task did.
 */
async function longTasksDuring(page, fn) {
  await page.evaluate(() => {
    window.__longTasks = [];
    window.__longTaskObserver?.disconnect();
    window.__longTaskObserver = new PerformanceObserver((list) => {
      for (const e of list.getEntries()) window.__longTasks.push(Math.round(e.duration));
    });
    window.__longTaskObserver.observe({ type: "longtask" });
  });
  const browser = page.context().browser();
  await browser.startTracing(page, { categories: ["toplevel"] });
  let trace;
  try {
    await fn();
  } finally {
    trace = JSON.parse((await browser.stopTracing()).toString());
  }
  const events = trace.traceEvents ?? trace;
  const main = new Set(events.filter((e) => e.ph === "M" && e.name === "thread_name" && e.args?.name === "CrRendererMain").map((e) => `${e.pid}:${e.tid}`));
  const traced = events
    .filter((e) => e.name === "ThreadControllerImpl::RunTask" && main.has(`${e.pid}:${e.tid}`) && e.dur >= 50_000)
    .map((e) => ({ wallMs: Math.round(e.dur / 1000), cpuMs: Math.round((e.tdur ?? e.dur) / 1000) }));
  const observed = await page.evaluate(() => window.__longTasks);
  return {
    observed,
    traced,
    long: traced.filter((t) => t.cpuMs >= 50),
    busy: traced.filter((t) => t.cpuMs >= SLICING_BROKEN_MS),
  };
}

const summary = ({ observed, traced, long }) =>
  `${observed.length} long tasks observed (longest ${Math.max(0, ...observed)} ms wall), ` +
  `${traced.length} traced, ${long.length} of them 50 ms or more of CPU, the goal (longest ${Math.max(0, ...traced.map((t) => t.cpuMs))} ms CPU)`;

/** Adds `<tag attrs>` at the top of the page and waits until it has started. */
async function addWidget(page, tag, attrs) {
  await page.evaluate(
    ([tag, attrs]) => {
      const node = document.createElement(tag);
      for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
      node.id = "big";
      document.querySelector("main").prepend(node);
    },
    [tag, attrs],
  );
  const w = page.locator("#big");
  await w.scrollIntoViewIfNeeded();
  await page.waitForSelector('#big[data-ready="true"]', { timeout: 60000 });
  return w;
}

pageTest("trainer: epochs-per-frame=200000 is clamped with a note and its Step is sliced", async ({ page, base }) => {
  await page.goto(base + "index.html");
  const w = await addWidget(page, "inloop-trainer", { "epochs-per-frame": "200000", ns: "big" });
  const note = await w.locator(':scope > .widget-note [data-note="epochs-per-frame"]').textContent();
  const max = Number(note.match(/maximum of (\d+)/)?.[1]);
  assert.ok(max > 0 && max < 200000, `the note names no maximum below 200000: ${note}`);
  let seconds = 0;
  let epoch = 0;
  const tasks = await longTasksDuring(page, async () => {
    const t0 = Date.now();
    await w.locator('[data-action="step"]').click();
    await page.waitForFunction((want) => Number(document.querySelector('#big [data-tile="epoch"]').textContent) === want, 5 * max, {
      timeout: 180000,
    });
    seconds = (Date.now() - t0) / 1000;
    // Playing: as many epochs a frame as fit in a slice.
    await w.locator('[data-action="play"]').click();
    await page.waitForTimeout(1500);
    await w.locator('[data-action="play"]').click();
    epoch = Number((await tileTexts(w)).epoch);
  });
  console.log(`trainer: Step of ${5 * max} epochs in ${seconds.toFixed(1)} s, then 1.5 s of play to epoch ${epoch}; ${summary(tasks)}`);
  assert.ok(epoch > 5 * max, `playing did not train: epoch ${epoch}`);
  assert.deepEqual(tasks.busy, [], `a task of the main thread computed for ${SLICING_BROKEN_MS} ms or more: the Step was not sliced`);
  assert.equal(await errorText(w), null);
});

pageTest("a map of many dots: its image of squares is, pixel for pixel, the path of the same squares", async ({ page, base }) => {
  await page.goto(base + "index.html");
  const r = await page.evaluate(async () => {
    const { loadPageWasm } = await import("./lib/wasm.mjs");
    const wasm = await loadPageWasm();
    const lab = new wasm.TemperingLab({ nParticles: 5000, kappa: 1, seed: 5 });
    // Which way each picture was drawn: the canvas calls counted.
    const calls = { rect: 0, drawImage: 0 };
    const proto = CanvasRenderingContext2D.prototype;
    const originals = { rect: proto.rect, drawImage: proto.drawImage };
    for (const name of Object.keys(calls)) {
      proto[name] = function (...a) {
        calls[name] += 1;
        return originals[name].apply(this, a);
      };
    }
    const draw = () => {
      const c = document.createElement("canvas");
      c.width = 900;
      c.height = 640;
      calls.rect = calls.drawImage = 0;
      lab.drawMap(c, 2, false);
      return { pixels: c.getContext("2d").getImageData(0, 0, c.width, c.height).data, calls: { ...calls } };
    };
    const { pixels: image, calls: imageCalls } = draw();
    // Without OffscreenCanvas the same squares are drawn as one path (wasm/src/paint.rs).
    const saved = window.OffscreenCanvas;
    window.OffscreenCanvas = undefined;
    let path;
    let pathCalls;
    try {
      ({ pixels: path, calls: pathCalls } = draw());
    } finally {
      window.OffscreenCanvas = saved;
      Object.assign(proto, originals);
    }
    lab.free();
    let differ = 0;
    let worst = 0;
    for (let i = 0; i < image.length; i++) {
      const d = Math.abs(image[i] - path[i]);
      worst = Math.max(worst, d);
      if (d > 1) differ += 1;
    }
    // The dots' pixels: those of the particles' colour blended, found in either picture.
    let tinted = 0;
    for (let i = 0; i < image.length; i += 4) if (image[i] !== image[i + 2] || image[i + 1] !== image[i + 2]) tinted += 1;
    return { differ, worst, tinted, pixels: image.length / 4, imageCalls, pathCalls };
  });
  // The walls are rects in both; the second adds one per particle and draws no image.
  assert.equal(r.imageCalls.drawImage, 1, `the first map's dots were not one image: ${JSON.stringify(r.imageCalls)}`);
  assert.equal(r.pathCalls.drawImage, 0, `the second map drew an image: ${JSON.stringify(r.pathCalls)}`);
  assert.equal(r.pathCalls.rect - r.imageCalls.rect, 5000, `the second map's dots were not a path of squares: ${JSON.stringify(r)}`);
  console.log(`map of 5000 dots, image vs path: ${r.differ} channel values differ by more than 1 (largest difference ${r.worst}); ${r.tinted} of ${r.pixels} pixels coloured`);
  assert.ok(r.tinted > 1000, "the map shows no dots");
  assert.equal(r.differ, 0, "the image of squares and the path of squares disagree");
});

pageTest("Tempering Lab at its most particles: Steps and Play are sliced", async ({ page, base }) => {
  await page.goto(base + "index.html");
  const max = await page.evaluate(async () => {
    const { loadPageWasm } = await import("./lib/wasm.mjs");
    return (await loadPageWasm()).widgetConstants().tempering.particles_range[1];
  });
  const w = await addWidget(page, "inloop-tempering", { particles: String(max), "steps-per-frame": "40", ns: "big" });
  // First with the lab scrolled out of view (only its tiles and text update: the steps'
  // cost), then on screen, the map drawn each update (this many dots are painted as one
  // path of squares, wasm/src/paint.rs: a path of 20,000 arcs took 600 ms to raster).
  await page.evaluate(() => window.scrollTo(0, document.body.scrollHeight));
  await page.waitForTimeout(300);
  const click = (action) => w.evaluate((n, a) => n.querySelector(`[data-action="${a}"]`).click(), action);
  let step = 0;
  const tasks = await longTasksDuring(page, async () => {
    await click("step");
    await page.waitForFunction(() => parseInt(document.querySelector('#big [data-tile="step"]').textContent, 10) === 40, null, {
      timeout: 120000,
    });
    await click("play");
    await page.waitForTimeout(1500);
    await click("play");
    step = parseInt((await tileTexts(w)).step, 10);
  });
  await w.scrollIntoViewIfNeeded();
  const drawn = await longTasksDuring(page, async () => {
    await click("play");
    await page.waitForTimeout(1500);
    await click("play");
  });
  console.log(`tempering: ${max} particles off screen, Step of 40 steps then 1.5 s of play to step ${step}: ${summary(tasks)}`);
  console.log(`tempering: ${max} particles on screen, 1.5 s of play (the map drawn): ${summary(drawn)}`);
  assert.ok(step > 40, `playing did not step: step ${step}`);
  assert.deepEqual(tasks.busy, [], `a task of the main thread computed for ${SLICING_BROKEN_MS} ms or more while the lab stepped`);
  assert.deepEqual(drawn.busy, [], `a task of the main thread computed for ${SLICING_BROKEN_MS} ms or more while the lab stepped and drew its map`);
  const map = w.locator("canvas.tempering-map");
  await assertPainted(map, `the map at ${max} particles`);
  await map.screenshot({ path: join(shotDir, "tempering-map-max-particles.png") });
  assert.equal(await errorText(w), null);
});
