// The page under the strict Content-Security-Policy of tools/serve.mjs (STRICT_CSP:
// `default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; style-src 'self'`, sent with
// every response, the workers' scripts included): each page and what a reader does on it
// (every widget started and stepped, a row, a new seed, a weights file, a grade of the
// test data in its Worker, the timing page's run) raise no `securitypolicyviolation`
// event and log no console error; and the page looks the same, pixel for pixel, with and
// without the policy.

import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { PNG } from "pngjs";
import { diffPng } from "./compare-screenshots.mjs";
import { DEFAULT_CONTEXT, clinicSettled, cspBase, frames, openWidget, pageTest, shotDir } from "./harness.mjs";
import { STRICT_CSP } from "../../tools/serve.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const data = resolve(here, "../data");
const TAGS = ["inloop-clinic", "inloop-tempering", "inloop-trainer"];

/** Records every CSP violation of the page's documents (before any script of theirs runs). */
async function recordViolations(page) {
  await page.addInitScript(() => {
    window.__violations = [];
    document.addEventListener("securitypolicyviolation", (e) => {
      window.__violations.push(`${e.effectiveDirective} blocked ${e.blockedURI || "(inline)"} at ${e.sourceFile}:${e.lineNumber} ${e.sample}`);
    });
  });
}

const violations = (page) => page.evaluate(() => window.__violations);

/** Loads `url` and checks the response carries the strict policy. */
async function gotoStrict(page, url) {
  const response = await page.goto(url);
  assert.equal(response.headers()["content-security-policy"], STRICT_CSP, `${url} was not served under the strict policy`);
}

/** Every widget of index.html started, the clinic's table, Exercise 5 and intervals in. */
async function openAll(page) {
  for (const tag of TAGS) await openWidget(page, tag);
  await page.waitForSelector('inloop-clinic[data-intervals="true"][data-optima="true"]', { timeout: 120000 });
  await clinicSettled(page);
}

pageTest("CSP: index.html and everything a reader does on it raise no violation", async ({ page, watch }) => {
  const base = await cspBase();
  await recordViolations(page);
  await gotoStrict(page, base + "index.html");
  await openAll(page);
  for (const tag of ["inloop-tempering", "inloop-trainer"]) {
    await page.locator(`${tag} [data-action="step"]`).click();
    await page.locator(`${tag} [data-action="play"]`).click();
  }
  await page.waitForTimeout(500);
  for (const tag of ["inloop-tempering", "inloop-trainer"]) await page.locator(`${tag} [data-action="play"]`).click();
  const clinic = page.locator("inloop-clinic");
  await clinic.locator('button[data-row="em"]').click();
  await clinicSettled(page);
  await clinic.locator('button[data-show-optimum="ece"]').click();
  await clinicSettled(page);
  // A weights file: the baked one, downloaded (a blob: URL) and loaded back.
  const [download] = await Promise.all([page.waitForEvent("download"), clinic.locator('button[data-weights="download"]').click()]);
  const text = await readFile(await download.path(), "utf8");
  await clinic.locator('input[data-weights="file"]').setInputFiles({ name: "baked.json", mimeType: "application/json", buffer: Buffer.from(text) });
  await page.waitForSelector('inloop-clinic[data-weights="baked.json"]', { timeout: 30000 });
  // A grade of the test data in its Worker (web/pkg-grade), its charts drawn.
  const panel = clinic.locator('[data-grade="panel"]');
  await panel.scrollIntoViewIfNeeded();
  const files = await Promise.all(
    ["apartment.yaml", "apartment.pgm", "scans_clinic.csv"].map(async (name) => ({ name, bytes: [...(await readFile(join(data, name)))] })),
  );
  const dt = await page.evaluateHandle((list) => {
    const dt = new DataTransfer();
    for (const f of list) dt.items.add(new File([new Uint8Array(f.bytes)], f.name));
    return dt;
  }, files);
  await panel.locator('[data-grade="drop"]').dispatchEvent("drop", { dataTransfer: dt });
  await panel.locator('[data-grade="run"]:not([disabled])').click();
  await page.waitForSelector('[data-grade="panel"][data-state="done"], [data-grade="panel"][data-state="error"]', { timeout: 120000 });
  assert.equal(await panel.getAttribute("data-state"), "done", await panel.locator('[data-grade="error"]').textContent());
  // A new seed reruns every stage in the worker.
  await clinic.locator('[data-action="new-seed"]').click();
  await page.waitForSelector('inloop-clinic[data-table="true"]', { timeout: 120000 });
  await clinicSettled(page);
  for (const tag of TAGS) assert.ok(await page.locator(`${tag} > .widget-error`).isHidden(), `${tag} shows an error under the policy`);
  const v = await violations(page);
  console.log(`CSP index.html: ${v.length} violations, ${watch.consoleErrors.length} console errors`);
  assert.deepEqual(v, [], "violations of the strict policy");
});

pageTest("CSP: the timing page runs with no violation", async ({ page, watch }) => {
  const base = await cspBase();
  await recordViolations(page);
  await gotoStrict(page, base + "bench.html");
  await page.waitForFunction(() => document.body.dataset.done, null, { timeout: 180000 });
  assert.equal(await page.evaluate(() => document.body.dataset.done), "true", await page.locator("#results").textContent());
  const v = await violations(page);
  console.log(`CSP bench.html: ${v.length} violations, ${watch.consoleErrors.length} console errors`);
  assert.deepEqual(v, [], "violations of the strict policy");
});

/** A screenshot of all of index.html from `base` in a page of its own, every widget started and settled. */
async function shot(context, base, name) {
  const page = await context.newPage();
  try {
    await page.goto(base + "index.html");
    await openAll(page);
    // The whole page in one viewport, and the sticky transport rows made static (through
    // the CSSOM, in both captures): a sticky row is a layer of its own, which Chromium can
    // place a pixel apart from one load to the next, with or without the policy. Unscrolled,
    // a sticky row sits where a static one does, so the layout compared is the same.
    await page.evaluate(() => {
      window.scrollTo(0, 0);
      for (const n of document.querySelectorAll(".controls.transport")) n.style.position = "static";
    });
    const height = await page.evaluate(() => Math.ceil(document.documentElement.scrollHeight));
    await page.setViewportSize({ width: DEFAULT_CONTEXT.viewport.width, height });
    await frames(page);
    await page.waitForTimeout(300);
    await frames(page);
    const path = join(shotDir, name);
    await page.screenshot({ path });
    return PNG.sync.read(await readFile(path));
  } finally {
    await page.close();
  }
}

pageTest("CSP: the page looks the same, pixel for pixel, with and without the policy", async ({ context, base }) => {
  const plain = await shot(context, base, "page-no-csp.png");
  const strict = await shot(context, await cspBase(), "page-csp.png");
  const d = diffPng(plain, strict);
  console.log(`CSP screenshots: ${plain.width}x${plain.height}, ${d.sizeMismatch ?? `${d.count} pixels differ`}`);
  assert.deepEqual(d, { count: 0 }, "the page under the policy differs from the page without it");
});
