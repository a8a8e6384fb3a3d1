// Browser tests of the Chapter 25 page: headless Debian Chromium driven by
// playwright-core, the page served from web/ on 127.0.0.1 by this script.
//
//   CHROMIUM=/usr/bin/chromium CLINIC_JSON=path/to/clinic.json node run.mjs
//
// Each widget must render (its canvases hold a picture, read back as pixels),
// react to its sliders both by keyboard and by a set value (tiles AND pixels
// change), and do what each of its buttons says; the Clinic's tiles must equal
// the native clinic example's JSON; there must be no console error and no
// request leaving 127.0.0.1. Screenshots go to screenshots/. The last line is
// "N passed, N failed"; any failure exits non-zero.

import { chromium } from "playwright-core";
import { createServer } from "node:http";
import { readFile, mkdir, stat } from "node:fs/promises";
import { dirname, extname, join, normalize, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const webRoot = resolve(here, "../../web");
const shotDir = join(here, "screenshots");
const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";
const ONLY = process.env.ONLY || "";

// ------------------------------------------------------------------ server

const MIME = {
  ".html": "text/html; charset=utf-8",
  ".mjs": "text/javascript",
  ".js": "text/javascript",
  ".css": "text/css",
  ".wasm": "application/wasm",
  ".json": "application/json",
  ".png": "image/png",
  ".svg": "image/svg+xml",
};

function serve(root) {
  const server = createServer(async (req, res) => {
    try {
      const url = new URL(req.url, "http://127.0.0.1");
      let path = normalize(decodeURIComponent(url.pathname)).replace(/^(\.\.[/\\])+/, "");
      if (path.endsWith("/")) path += "index.html";
      const file = join(root, path);
      if (!file.startsWith(root)) throw new Error("outside root");
      const info = await stat(file);
      if (!info.isFile()) throw new Error("not a file");
      const body = await readFile(file);
      res.writeHead(200, {
        "content-type": MIME[extname(file)] || "application/octet-stream",
        "cache-control": "no-store",
      });
      res.end(body);
    } catch {
      res.writeHead(404, { "content-type": "text/plain" });
      res.end("not found");
    }
  });
  return new Promise((ok) => server.listen(0, "127.0.0.1", () => ok(server)));
}

// ------------------------------------------------------------------ harness

const results = [];
function check(cond, message) {
  if (!cond) throw new Error(message);
}

async function runTest(name, fn) {
  if (ONLY && !name.includes(ONLY)) return;
  const t0 = Date.now();
  try {
    await fn();
    results.push({ name, ok: true });
    console.log(`ok   ${name} (${Date.now() - t0} ms)`);
  } catch (e) {
    results.push({ name, ok: false, error: e });
    console.log(`FAIL ${name} (${Date.now() - t0} ms)\n     ${String(e && e.stack ? e.stack : e).split("\n").slice(0, 4).join("\n     ")}`);
  }
}

/** Pixel statistics of a canvas: a checksum, distinct colours, share not background. */
async function pixels(locator) {
  return locator.evaluate((canvas) => {
    const ctx = canvas.getContext("2d");
    const { width, height } = canvas;
    const data = ctx.getImageData(0, 0, width, height).data;
    const bg = [data[0], data[1], data[2]];
    let hash = 2166136261 >>> 0;
    let differing = 0;
    const colours = new Set();
    for (let i = 0; i < data.length; i += 4) {
      const r = data[i], g = data[i + 1], b = data[i + 2];
      if (r !== bg[0] || g !== bg[1] || b !== bg[2]) differing += 1;
      if (colours.size < 5000) colours.add((r << 16) | (g << 8) | b);
      hash = Math.imul(hash ^ ((r << 16) | (g << 8) | b), 16777619) >>> 0;
    }
    return { hash, distinct: colours.size, share: differing / (width * height), width, height };
  });
}

async function assertPainted(locator, what) {
  const p = await pixels(locator);
  check(p.width > 10 && p.height > 10, `${what}: canvas backing store is ${p.width}x${p.height}`);
  check(p.distinct >= 4, `${what}: only ${p.distinct} colours; the canvas looks blank`);
  check(p.share > 0.01, `${what}: only ${(100 * p.share).toFixed(2)}% of pixels differ from the background`);
  return p;
}

/** The clinic's tiles must show `row` of the example's JSON at the printed precision. */
async function expectTiles(widget, row, what) {
  const t = await tileTexts(widget);
  const want = {
    sigma: `${row.claimed_sigma_hit.toFixed(3)} m`,
    nll: row.nll.toFixed(3),
    ece: row.ece.toFixed(4),
    chi2: row.pit_chi2.toFixed(1),
    ess: `${row.ess_percent.toFixed(2)}%`,
    error: `${row.posterior_error.toFixed(3)} m`,
  };
  for (const [k, v] of Object.entries(want)) check(t[k] === v, `${what} ${k}: page ${t[k]}, example ${v}`);
  return want;
}

async function tileTexts(widget) {
  return widget.locator("[data-tile]").evaluateAll((nodes) =>
    Object.fromEntries(nodes.map((n) => [n.dataset.tile, n.textContent])),
  );
}

async function canvasHashes(widget) {
  const all = widget.locator("canvas");
  const n = await all.count();
  const out = [];
  for (let i = 0; i < n; i++) out.push((await pixels(all.nth(i))).hash);
  return out;
}

function differs(a, b) {
  return JSON.stringify(a) !== JSON.stringify(b);
}

/** Sets a range input's value the way a script (or assistive tech) would. */
async function setRange(input, value) {
  await input.evaluate((node, v) => {
    node.value = String(v);
    node.dispatchEvent(new Event("input", { bubbles: true }));
    node.dispatchEvent(new Event("change", { bubbles: true }));
  }, value);
}

async function pressKeys(page, input, key, times) {
  await input.focus();
  for (let i = 0; i < times; i++) await page.keyboard.press(key);
}

/** Clicks a widget's Copy link button and returns the link it reports. */
async function copyLink(widget) {
  await widget.locator('[data-action="copy-link"]').click();
  const live = widget.locator(".live-summary");
  await live.filter({ hasText: /Link copied|Copy this link/ }).waitFor({ timeout: 5000 });
  const text = await live.textContent();
  return decodeURIComponent(text.replace(/^.*?(https?:\/\/\S+).*$/s, "$1"));
}

async function openWidget(page, tag) {
  const widget = page.locator(tag);
  await widget.scrollIntoViewIfNeeded();
  await page.waitForSelector(`${tag}[data-ready="true"]`, { timeout: 60000 });
  return widget;
}

// ------------------------------------------------------------------ tests: trainer

async function trainerTests(page, base) {
  await page.goto(base + "index.html");
  const w = await openWidget(page, "inloop-trainer");
  const epoch = async () => Number(await w.locator('[data-tile="epoch"]').textContent());

  await runTest("trainer renders three painted canvases with role=img and labels", async () => {
    const canvases = w.locator("canvas");
    check((await canvases.count()) === 3, "expected 3 canvases");
    for (let i = 0; i < 3; i++) {
      const c = canvases.nth(i);
      check((await c.getAttribute("role")) === "img", "canvas without role=img");
      check(/\d/.test((await c.getAttribute("aria-label")) || ""), "aria-label without numbers");
      await assertPainted(c, `trainer canvas ${i}`);
    }
    check((await epoch()) === 0, "a reduced-motion page must not autoplay");
  });

  await runTest("trainer Step trains: epoch grows, tiles and pixels change, coverage rises", async () => {
    const before = await tileTexts(w);
    const px = await canvasHashes(w);
    for (let i = 0; i < 10; i++) await w.locator('[data-action="step"]').click();
    const after = await tileTexts(w);
    check((await epoch()) === 2000, `epoch ${await epoch()} after ten steps of 200`);
    check(after.r !== before.r && after.q !== before.q, "r and q tiles did not move");
    check(parseFloat(after.coverage) > parseFloat(before.coverage), `coverage ${before.coverage} -> ${after.coverage}`);
    check(differs(await canvasHashes(w), px), "pixels did not change after training");
  });

  await runTest("trainer Restart returns to epoch 0 and the initial tiles", async () => {
    await w.locator('[data-action="restart"]').click();
    check((await epoch()) === 0, "epoch not 0 after Restart");
    const t = await tileTexts(w);
    check(t.r === "0.4000" && t.q === "0.0200", `initial r, q are ${t.r}, ${t.q}`);
  });

  const lr = w.locator('input[type="range"]');
  const lrOut = w.locator("output");
  const trainAndRead = async () => {
    await w.locator('[data-action="restart"]').click();
    await w.locator('[data-action="step"]').click();
    return { tiles: await tileTexts(w), px: await canvasHashes(w) };
  };

  await runTest("trainer learning-rate slider by keyboard changes output, hash, tiles and pixels", async () => {
    const base = await trainAndRead();
    const out0 = await lrOut.textContent();
    await pressKeys(page, lr, "ArrowRight", 40);
    const out1 = await lrOut.textContent();
    check(out1 !== out0 && parseFloat(out1) > parseFloat(out0), `output ${out0} -> ${out1}`);
    check(decodeURIComponent(await page.evaluate(() => location.hash)).includes("trainer.lr="), "lr not in the hash");
    const moved = await trainAndRead();
    check(differs(moved.tiles, base.tiles), "tiles identical after a larger learning rate");
    check(differs(moved.px, base.px), "pixels identical after a larger learning rate");
  });

  await runTest("trainer learning-rate slider by value changes tiles and pixels", async () => {
    const base = await trainAndRead();
    await setRange(lr, Math.log10(0.004));
    check((await lrOut.textContent()) === "0.0040", `output ${await lrOut.textContent()}`);
    const moved = await trainAndRead();
    check(differs(moved.tiles, base.tiles), "tiles identical after lr = 0.004");
    check(differs(moved.px, base.px), "pixels identical after lr = 0.004");
  });

  await runTest("trainer cheat toggle switches to the state NLL and restarts", async () => {
    await setRange(lr, Math.log10(0.05));
    await w.locator('[data-action="step"]').click();
    const ev = await tileTexts(w);
    await w.locator('input[type="checkbox"]').check();
    check((await epoch()) === 0, "toggling the loss did not restart");
    check(/state NLL/.test(await w.locator(".live-summary").textContent()), "summary does not name the state NLL");
    const cheat = await tileTexts(w);
    check(cheat.loss !== ev.loss, "loss tile unchanged by the cheat toggle");
    await w.locator('[data-action="step"]').click();
    check((await epoch()) === 200, "cheat training did not step");
    await w.locator('input[type="checkbox"]').uncheck();
    check(/evidence/.test(await w.locator(".live-summary").textContent()), "summary does not name the evidence");
  });

  await runTest("trainer Play runs and Pause stops, with aria-pressed", async () => {
    const play = w.locator('[data-action="play"]');
    await play.click();
    check((await play.getAttribute("aria-pressed")) === "true", "aria-pressed not true while playing");
    await page.waitForFunction(() => Number(document.querySelector('inloop-trainer [data-tile="epoch"]').textContent) >= 200, null, { timeout: 10000 });
    await play.click();
    check((await play.getAttribute("aria-pressed")) === "false", "aria-pressed not false after Pause");
    const e1 = await epoch();
    await page.waitForTimeout(300);
    check((await epoch()) === e1, "epochs advanced while paused");
  });

  await runTest("trainer Copy link puts the settings in the URL; Reset restores presets", async () => {
    await setRange(lr, Math.log10(0.02));
    const link = await copyLink(w);
    check(/trainer\.lr=0\.02/.test(link), `link: ${link}`);
    await w.locator('[data-action="reset-settings"]').click();
    check((await lrOut.textContent()) === "0.050", `lr after Reset: ${await lrOut.textContent()}`);
    check(!(await page.evaluate(() => location.hash)).includes("trainer."), "hash still holds trainer keys");
    check((await epoch()) === 0, "Reset did not restart");
  });

  await runTest("trainer reads its preset from the URL hash", async () => {
    await page.goto(base + "index.html#trainer.lr=0.01&trainer.cheat=true");
    await page.reload();
    const w2 = await openWidget(page, "inloop-trainer");
    check((await w2.locator("output").textContent()) === "0.010", "lr preset from hash not applied");
    check(await w2.locator('input[type="checkbox"]').isChecked(), "cheat preset from hash not applied");
    await page.goto(base + "index.html");
  });
}

// ------------------------------------------------------------------ tests: tempering lab

async function temperingTests(page, base) {
  await page.goto(base + "index.html");
  const w = await openWidget(page, "inloop-tempering");
  const stepTile = async () => parseInt(await w.locator('[data-tile="step"]').textContent(), 10);
  const stepBtn = w.locator('[data-action="step"]');
  const restart = w.locator('[data-action="restart"]');
  const kappa = w.locator('input[type="range"]');
  const kappaOut = w.locator("output");
  const runFor = async (n) => {
    await restart.click();
    for (let i = 0; i < n; i++) await stepBtn.click();
    return { tiles: await tileTexts(w), px: await canvasHashes(w) };
  };

  await runTest("tempering renders its map and ESS plot; no autoplay under reduced motion", async () => {
    check((await stepTile()) === 0, "a reduced-motion page must not autoplay");
    const canvases = w.locator("canvas");
    check((await canvases.count()) === 2, "expected 2 canvases");
    await assertPainted(canvases.nth(0), "tempering map");
    await stepBtn.click();
    for (let i = 0; i < 2; i++) await assertPainted(canvases.nth(i), `tempering canvas ${i}`);
    check(/\d/.test(await canvases.nth(0).getAttribute("aria-label")), "map aria-label without numbers");
  });

  await runTest("tempering Step advances one step and repaints; Restart returns to 0", async () => {
    const a = await runFor(3);
    check((await stepTile()) === 3, `step tile ${await stepTile()} after 3 steps`);
    await stepBtn.click();
    check((await stepTile()) === 4, "Step did not advance");
    check(differs(await canvasHashes(w), a.px), "pixels unchanged by a step");
    await restart.click();
    check((await stepTile()) === 0, "Restart did not return to step 0");
  });

  await runTest("tempering kappa slider by keyboard changes output, hash, tiles and pixels", async () => {
    const base0 = await runFor(6);
    const out0 = await kappaOut.textContent();
    await pressKeys(page, kappa, "ArrowRight", 30);
    const out1 = await kappaOut.textContent();
    check(parseFloat(out1) > parseFloat(out0), `output ${out0} -> ${out1}`);
    check(decodeURIComponent(await page.evaluate(() => location.hash)).includes("tempering.kappa="), "kappa not in the hash");
    const moved = await runFor(6);
    check(differs(moved.tiles, base0.tiles), "tiles identical after a larger kappa");
    check(differs(moved.px, base0.px), "pixels identical after a larger kappa");
  });

  await runTest("tempering kappa slider by value changes tiles and pixels", async () => {
    await setRange(kappa, 0);
    const base0 = await runFor(6);
    await setRange(kappa, 0.5);
    check((await kappaOut.textContent()) === "3.16", `output ${await kappaOut.textContent()}`);
    const moved = await runFor(6);
    check(differs(moved.tiles, base0.tiles), "tiles identical at kappa 3");
    check(differs(moved.px, base0.px), "pixels identical at kappa 3");
    const s = await w.locator(".live-summary").textContent();
    check(/κ = 3\.16/.test(s), `summary does not state kappa: ${s}`);
  });

  await runTest("tempering Play runs and Pause stops", async () => {
    const play = w.locator('[data-action="play"]');
    await restart.click();
    await play.click();
    check((await play.getAttribute("aria-pressed")) === "true", "aria-pressed not true while playing");
    await page.waitForFunction(() => parseInt(document.querySelector('inloop-tempering [data-tile="step"]').textContent, 10) >= 5, null, { timeout: 10000 });
    await play.click();
    const s1 = await stepTile();
    await page.waitForTimeout(300);
    check((await stepTile()) === s1, "steps advanced while paused");
  });

  await runTest("tempering Copy link and Reset", async () => {
    await setRange(kappa, Math.log10(2));
    const link = await copyLink(w);
    check(/tempering\.kappa=2\.00/.test(link), `link lacks kappa: ${link}`);
    await w.locator('[data-action="reset-settings"]').click();
    check((await kappaOut.textContent()) === "1.00", `kappa after Reset: ${await kappaOut.textContent()}`);
    check((await stepTile()) === 0, "Reset did not restart the lab");
  });

  await runTest("tempering runs through a kidnap: the recovery tile fills in", async () => {
    await restart.click();
    await w.evaluate((node) => node.handle.step(230));
    await w.evaluate((node) => node.refresh());
    const t = await tileTexts(w);
    check(/\(1\)/.test(t.step), `step tile ${t.step} shows no kidnap`);
    check(t.recovery !== "no kidnap yet", `recovery tile: ${t.recovery}`);
    await w.screenshot({ path: join(shotDir, "tempering.png") });
  });
}

// ------------------------------------------------------------------ tests: clinic

const CLINIC_IDS = [
  "hand_tuned",
  "em",
  "best_nll_width",
  "temperature_nll",
  "temperature_ece",
  "learned",
  "learned_temperature",
  "true_sensor",
];

async function clinicTests(page, base, clinicJson) {
  await page.goto(base + "index.html");
  const w = await openWidget(page, "inloop-clinic");
  await page.waitForSelector('inloop-clinic[data-table="true"]', { timeout: 60000 });
  const sigma = w.locator('input[type="range"]');
  const sigmaOut = w.locator("output");

  await runTest("clinic renders reliability, PIT and cloud map, and fills the table", async () => {
    const canvases = w.locator("canvas");
    check((await canvases.count()) === 3, "expected 3 canvases");
    for (let i = 0; i < 3; i++) await assertPainted(canvases.nth(i), `clinic canvas ${i}`);
    check(
      (await w.locator("tbody tr").count()) === CLINIC_IDS.length,
      `the table does not have ${CLINIC_IDS.length} rows`,
    );
    check(/chi-squared \d/.test(await canvases.nth(1).getAttribute("aria-label")), "PIT aria-label without chi2");
    await w.screenshot({ path: join(shotDir, "clinic.png") });
  });

  await runTest("clinic sigma slider by keyboard changes output, hash, tiles and pixels", async () => {
    const t0 = await tileTexts(w);
    const p0 = await canvasHashes(w);
    await pressKeys(page, sigma, "ArrowRight", 4);
    check((await sigmaOut.textContent()) === "7.0 cm", `output ${await sigmaOut.textContent()}`);
    check(decodeURIComponent(await page.evaluate(() => location.hash)).includes("clinic.sigma=0.070"), "sigma not in the hash");
    check(differs(await tileTexts(w), t0), "tiles unchanged by the keyboard");
    check(differs(await canvasHashes(w), p0), "pixels unchanged by the keyboard");
  });

  await runTest("clinic sigma slider by value changes tiles and pixels", async () => {
    const t0 = await tileTexts(w);
    const p0 = await canvasHashes(w);
    await setRange(sigma, 11);
    check((await sigmaOut.textContent()) === "11.0 cm", `output ${await sigmaOut.textContent()}`);
    const t1 = await tileTexts(w);
    check(t1.sigma === "0.110 m", `sigma tile ${t1.sigma}`);
    check(differs(t1, t0), "tiles unchanged");
    check(differs(await canvasHashes(w), p0), "pixels unchanged");
    check(parseFloat(t1.ece) < parseFloat(t0.ece), `ECE did not drop from 7 cm to 11 cm: ${t0.ece} -> ${t1.ece}`);
  });

  const rows = clinicJson ? clinicJson.book_run.rows : [];
  for (const id of CLINIC_IDS) {
    await runTest(`clinic row ${id}: tiles and table equal the clinic example's JSON`, async () => {
      check(clinicJson, "no clinic JSON to compare with (set CLINIC_JSON)");
      const row = rows.find((r) => r.id === id);
      check(row, `row ${id} missing from the JSON`);
      const button = w.locator(`button[data-row="${id}"]`);
      await button.click();
      check((await button.getAttribute("aria-pressed")) === "true", "row button not pressed");
      const want = await expectTiles(w, row, id);
      const cells = await w.locator(`tbody tr[data-row="${id}"] td`).allTextContents();
      const wantCells = [want.sigma, want.nll, want.ece, want.ess, want.error];
      check(JSON.stringify(cells) === JSON.stringify(wantCells), `table row ${id}: ${cells} vs ${wantCells}`);
      check(decodeURIComponent(await page.evaluate(() => location.hash)).includes(`clinic.row=${id}`), "row not in the hash");
    });
  }

  await runTest("clinic downloads the baked weights and loads them back; a damaged file is refused", async () => {
    const [download] = await Promise.all([
      page.waitForEvent("download"),
      w.locator('button[data-weights="download"]').click(),
    ]);
    const text = await readFile(await download.path(), "utf8");
    const weights = JSON.parse(text);
    check(weights.format === "inloop-beamnet-v1" && weights.params.length === 8 * weights.hidden + 5, "downloaded file shape");
    const input = w.locator('input[data-weights="file"]');
    await input.setInputFiles({ name: "baked.json", mimeType: "application/json", buffer: Buffer.from(text) });
    await page.waitForSelector('inloop-clinic[data-weights="baked.json"]', { timeout: 10000 });
    // The file carries the trainer's temperature: it is the "learned MLP + temperature" row.
    const row = rows.find((r) => r.id === "learned_temperature");
    check(row, "learned_temperature missing from the JSON");
    await expectTiles(w, row, "loaded weights");
    const before = await tileTexts(w);
    const damaged = { ...weights, params: weights.params.map((p, i) => (i === 7 ? p + 1e-9 : p)) };
    await input.setInputFiles({ name: "damaged.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(damaged)) });
    const box = w.locator(".widget-error");
    await box.waitFor({ state: "visible", timeout: 10000 });
    check(/checksum/.test(await box.textContent()), `error box says: ${await box.textContent()}`);
    check(!differs(await tileTexts(w), before), "a refused file changed the tiles");
    await input.setInputFiles({ name: "junk.json", mimeType: "application/json", buffer: Buffer.from("{not json") });
    await page.waitForFunction(() => /not JSON/.test(document.querySelector("inloop-clinic .widget-error")?.textContent || ""));
    await w.locator('button[data-row="hand_tuned"]').click();
    check(await box.isHidden(), "the error box did not clear after a good action");
  });

  await runTest("clinic Copy link and Reset; a hash preset is applied on load", async () => {
    await setRange(sigma, 20);
    const link = await copyLink(w);
    check(/clinic\.sigma=0\.200/.test(link), `link lacks sigma: ${link}`);
    await w.locator('[data-action="reset-settings"]').click();
    check((await sigmaOut.textContent()) === "5.0 cm", `after Reset: ${await sigmaOut.textContent()}`);
    check((await tileTexts(w)).sigma === "0.050 m", "tiles not back at 5 cm");
    await page.goto(base + "index.html#clinic.sigma=0.11");
    await page.reload();
    const w2 = await openWidget(page, "inloop-clinic");
    check((await w2.locator("output").textContent()) === "11.0 cm", "sigma preset from hash not applied");
    check((await tileTexts(w2)).sigma === "0.110 m", "tiles not computed at the hash preset");
  });
}

// ------------------------------------------------------------------ tests: isolation, bench

async function isolationTest(page, base) {
  await runTest("a widget with bad input shows its own error and the others keep running", async () => {
    await page.goto(base + "index.html");
    await page.evaluate(() => {
      const bad = document.createElement("inloop-tempering");
      bad.id = "bad";
      bad.setAttribute("particles", "3");
      document.querySelector("main").prepend(bad);
    });
    const bad = page.locator("#bad");
    await bad.scrollIntoViewIfNeeded();
    await page.waitForFunction(() => !document.querySelector("#bad .widget-error").hidden, null, { timeout: 30000 });
    const msg = await bad.locator(".widget-error").textContent();
    check(/particles = 3/.test(msg), `error message: ${msg}`);
    const t = await openWidget(page, "inloop-trainer");
    await t.locator('[data-action="step"]').click();
    check((await t.locator('[data-tile="epoch"]').textContent()) === "200", "the trainer stopped working");
  });
}

/**
 * A page in a fresh context whose console errors and off-origin requests are recorded:
 * any request not to 127.0.0.1 (or a data: URL) is aborted and listed in `offOrigin`.
 */
async function watchedPage(browser, options, consoleErrors, offOrigin) {
  const context = await browser.newContext(options);
  await context.route("**/*", (route) => {
    const url = new URL(route.request().url());
    if (url.protocol === "data:" || url.hostname === "127.0.0.1") return route.continue();
    offOrigin.push(url.href);
    return route.abort();
  });
  const page = await context.newPage();
  page.on("console", (msg) => {
    if (msg.type() === "error") consoleErrors.push(msg.text());
  });
  page.on("pageerror", (err) => consoleErrors.push(String(err)));
  return { context, page };
}

async function hidpiAutoplayTest(browser, base, consoleErrors, offOrigin) {
  await runTest("HiDPI backing stores and autoplay without reduced motion", async () => {
    const { context, page } = await watchedPage(browser, {
      viewport: { width: 900, height: 800 },
      deviceScaleFactor: 2,
      reducedMotion: "no-preference",
    }, consoleErrors, offOrigin);
    try {
      await page.goto(base + "index.html");
      const w = await openWidget(page, "inloop-trainer");
      await page.waitForFunction(
        () => Number(document.querySelector('inloop-trainer [data-tile="epoch"]').textContent) > 0,
        null,
        { timeout: 10000 },
      );
      const sizes = await w.locator("canvas").evaluateAll((cs) =>
        cs.map((c) => [c.width, c.height, c.clientWidth, c.clientHeight]),
      );
      for (const [bw, bh, cw, ch] of sizes) {
        check(bw === Math.round(cw * 2) && bh === Math.round(ch * 2), `backing ${bw}x${bh} for css ${cw}x${ch} at dpr 2`);
      }
      await w.locator('[data-action="play"]').click(); // pause
      await page.setViewportSize({ width: 700, height: 800 });
      await page.waitForTimeout(300);
      const after = await w.locator("canvas").first().evaluate((c) => [c.width, c.clientWidth]);
      check(after[0] === Math.round(after[1] * 2), `after resize: backing ${after[0]} for css ${after[1]}`);
      await assertPainted(w.locator("canvas").first(), "trainer canvas after resize");
      await w.screenshot({ path: join(shotDir, "trainer-hidpi.png") });
    } finally {
      await context.close();
    }
  });
}

async function benchTest(page, base) {
  await runTest("timing page runs and reports (numbers printed, not asserted)", async () => {
    await page.goto(base + "bench.html");
    await page.waitForFunction(() => document.body.dataset.done, null, { timeout: 120000 });
    const done = await page.evaluate(() => document.body.dataset.done);
    check(done === "true", `timing page failed: ${await page.locator("#results").textContent()}`);
    const r = await page.evaluate(() => window.benchResults);
    const f = (v) => v.toFixed(2);
    console.log(
      `     timing: clinic slider move p95 ${f(r.clinic_slider_move.p95_ms)} ms (mean ${f(r.clinic_slider_move.mean_ms)}; ` +
        `compute p95 ${f(r.clinic_slider_compute_only.p95_ms)}, draw p95 ${f(r.clinic_slider_draw_only.p95_ms)}; target <= 8), ` +
        `tempering step (1000 particles) mean ${f(r.tempering_step_1000_particles.mean_ms)} ms, p95 ${f(r.tempering_step_1000_particles.p95_ms)} ms (target <= 1), ` +
        `trainer 12000 epochs ${f(r.trainer_12000_epochs_ms)} ms (target <= 1000); ` +
        `clinic scene build ${f(r.clinic_scene_build_ms)} ms, table ${f(r.clinic_table_ms)} ms`,
    );
  });
}

// ------------------------------------------------------------------ main

async function main() {
  await mkdir(shotDir, { recursive: true });
  const server = await serve(webRoot);
  const base = `http://127.0.0.1:${server.address().port}/`;
  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: [
      "--no-sandbox",
      "--disable-gpu",
      "--disable-quic",
      "--no-first-run",
      "--disable-background-networking",
      "--disable-component-update",
      "--disable-sync",
    ],
    // playwright gives launch() a fresh temporary --user-data-dir of its own.
  });
  const consoleErrors = [];
  const offOrigin = [];
  const { context, page } = await watchedPage(browser, {
    viewport: { width: 1100, height: 900 },
    reducedMotion: "reduce",
    colorScheme: "light",
  }, consoleErrors, offOrigin);

  const clinicJson = process.env.CLINIC_JSON ? JSON.parse(await readFile(process.env.CLINIC_JSON, "utf8")) : null;
  try {
    await clinicTests(page, base, clinicJson);
    await temperingTests(page, base);
    await trainerTests(page, base);
    await page.goto(base + "index.html");
    const t = await openWidget(page, "inloop-trainer");
    for (let i = 0; i < 10; i++) await t.locator('[data-action="step"]').click();
    await t.screenshot({ path: join(shotDir, "trainer.png") });

    await runTest("dark mode repaints the canvases", async () => {
      const light = await canvasHashes(t);
      await page.emulateMedia({ colorScheme: "dark" });
      await page.waitForTimeout(200);
      const dark = await canvasHashes(t);
      check(differs(light, dark), "canvases unchanged in dark mode");
      await t.screenshot({ path: join(shotDir, "trainer-dark.png") });
      await page.emulateMedia({ colorScheme: "light" });
    });
    await page.goto(base + "index.html");
    for (const tag of ["inloop-clinic", "inloop-tempering", "inloop-trainer"]) await openWidget(page, tag);
    await page.screenshot({ path: join(shotDir, "page.png"), fullPage: true });
    await isolationTest(page, base);
    await hidpiAutoplayTest(browser, base, consoleErrors, offOrigin);
    await benchTest(page, base);

    await runTest("no console error on the page", async () => {
      check(consoleErrors.length === 0, `console errors:\n${consoleErrors.join("\n")}`);
    });
    await runTest("no request left 127.0.0.1", async () => {
      check(offOrigin.length === 0, `off-origin requests:\n${offOrigin.join("\n")}`);
    });
  } finally {
    await browser.close();
    server.close();
  }

  const passed = results.filter((r) => r.ok).length;
  const failed = results.length - passed;
  console.log(`\nscreenshots in ${shotDir}`);
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed === 0 && passed > 0 ? 0 : 1);
}

main().catch((e) => {
  console.error(e);
  console.log("0 passed, 1 failed");
  process.exit(1);
});
