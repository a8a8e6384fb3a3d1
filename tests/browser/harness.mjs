// The browser tests' shared set-up: one static server (tools/serve.mjs) and one headless
// Debian Chromium (playwright-core) per test process, both started on first use and
// closed after the file's last test; a fresh browser context and page for every test;
// and the page-reading helpers the tests share.
//
//   cd tests/browser && npm ci
//   CHROMIUM=/usr/bin/chromium CLINIC_JSON=path/to/clinic.json npm test
//   node --test --test-name-pattern="clinic row em"     # one test (any one runs alone)
//   node compare-screenshots.mjs before/ screenshots/   # pixel diff of two runs
//
// `npm test` is `node --test` over the *.test.mjs files, one file at a time (node:test
// runs each file in its own process). Screenshots go to screenshots/.
//
// Environment: CHROMIUM (the browser binary, default /usr/bin/chromium), CLINIC_JSON (the
// native clinic example's --json output the Clinic's tiles must equal), WEB_ROOT (the
// directory to serve, default ../../web: point it at another build of the page to
// compare screenshots).

import { after, test } from "node:test";
import assert from "node:assert/strict";
import { execFile } from "node:child_process";
import { existsSync } from "node:fs";
import { mkdir, readFile } from "node:fs/promises";
import { dirname, join, resolve } from "node:path";
import { promisify } from "node:util";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";
import { startServer } from "../../tools/serve.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const webRoot = process.env.WEB_ROOT ? resolve(process.env.WEB_ROOT) : resolve(here, "../../web");
const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";

/** Where the tests write their screenshots. */
export const shotDir = join(here, "screenshots");

/** The context every test gets unless it asks for other options: reduced motion, light. */
export const DEFAULT_CONTEXT = {
  viewport: { width: 1100, height: 900 },
  reducedMotion: "reduce",
  colorScheme: "light",
};

let sharedSetup = null;

/** The process's server and browser, started once. */
function shared() {
  sharedSetup ??= (async () => {
    await mkdir(shotDir, { recursive: true });
    const { server, url } = await startServer({ root: webRoot });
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
        // Chromium re-rasterises only the invalidated part of a tile by default, so which
        // DOM updates shared a frame (timing, machine load) shows in the anti-aliasing of
        // a few pixels of a screenshot. Whole tiles make the screenshots the same on every
        // run.
        "--disable-partial-raster",
      ],
      // playwright gives launch() a fresh temporary --user-data-dir of its own.
    });
    return { server, browser, base: url };
  })();
  return sharedSetup;
}

let cspSetup = null;

/**
 * The base URL of a second server of the same directory whose every response carries the
 * strict Content-Security-Policy (tools/serve.mjs's STRICT_CSP), started on first use.
 */
export async function cspBase() {
  await shared();
  cspSetup ??= startServer({ root: webRoot, csp: true });
  return (await cspSetup).url;
}

after(async () => {
  if (cspSetup) (await cspSetup).server.close();
  if (!sharedSetup) return;
  const { server, browser } = await sharedSetup;
  await browser.close();
  server.close();
});

/**
 * The native clinic example's JSON report for `seed` (`--seed N --seeds 0 --json`: the run,
 * its bootstrap and its claims, no robustness seeds), from the example built in
 * $CARGO_TARGET_DIR (build.sh builds it before this stage), else through `cargo run`.
 */
export async function nativeClinicJson(seed) {
  const root = resolve(here, "../..");
  const target = process.env.CARGO_TARGET_DIR ? resolve(process.env.CARGO_TARGET_DIR) : join(root, "target");
  const bin = join(target, "release", "examples", "clinic");
  const args = ["--seed", String(seed), "--seeds", "0", "--json"];
  const run = promisify(execFile);
  const { stdout } = existsSync(bin)
    ? await run(bin, args, { maxBuffer: 64 << 20 })
    : await run("cargo", ["run", "--release", "-q", "-p", "inloop-lab", "--example", "clinic", "--", ...args], {
        cwd: root,
        maxBuffer: 64 << 20,
      });
  return JSON.parse(stdout);
}

let clinicJson;
/** The native clinic example's JSON (CLINIC_JSON), or null when the variable is unset. */
export async function loadClinicJson() {
  clinicJson ??= process.env.CLINIC_JSON ? JSON.parse(await readFile(process.env.CLINIC_JSON, "utf8")) : null;
  return clinicJson;
}

/**
 * A fresh context whose console errors and off-origin requests are recorded: any request
 * not to 127.0.0.1 (or a data: URL) is aborted and listed in `watch.offOrigin`.
 */
async function watchedPage(browser, options) {
  const watch = { consoleErrors: [], offOrigin: [] };
  const context = await browser.newContext(options);
  await context.route("**/*", (route) => {
    const url = new URL(route.request().url());
    if (url.protocol === "data:" || url.hostname === "127.0.0.1") return route.continue();
    watch.offOrigin.push(url.href);
    return route.abort();
  });
  const page = await context.newPage();
  page.on("console", (msg) => {
    if (msg.type() === "error") watch.consoleErrors.push(msg.text());
  });
  page.on("pageerror", (err) => watch.consoleErrors.push(String(err)));
  return { context, page, watch };
}

/**
 * A node:test test with a page of its own: `fn({ page, base, context, watch })` runs on a
 * new browser context (DEFAULT_CONTEXT with `options.context` over it) that is closed
 * afterwards, and must navigate itself (`base` is the server's URL). After `fn`, the page
 * must have logged no console error and sent no request off 127.0.0.1.
 */
export function pageTest(name, fn, options = {}) {
  test(name, { timeout: options.timeout ?? 240_000 }, async () => {
    const { browser, base } = await shared();
    const { context, page, watch } = await watchedPage(browser, { ...DEFAULT_CONTEXT, ...options.context });
    try {
      await fn({ page, base, context, watch });
    } catch (e) {
      if (e && watch.consoleErrors.length) e.message += `\n(console errors on the page:\n${watch.consoleErrors.join("\n")})`;
      throw e;
    } finally {
      await context.close();
    }
    assertNoConsoleError(watch);
    assertNoOffOrigin(watch);
  });
}

export function assertNoConsoleError(watch) {
  assert.ok(watch.consoleErrors.length === 0, `console errors:\n${watch.consoleErrors.join("\n")}`);
}

export function assertNoOffOrigin(watch) {
  assert.ok(watch.offOrigin.length === 0, `off-origin requests:\n${watch.offOrigin.join("\n")}`);
}

// ------------------------------------------------------------------ reading the page

/** Two animation frames: what the page was asked to paint has been painted. */
export async function frames(page) {
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}

/**
 * Pixel statistics of a canvas: a checksum, distinct colours, share not background. The
 * canvas is scrolled into view first: the widgets paint a canvas only when it is on screen.
 */
export async function pixels(locator) {
  await locator.scrollIntoViewIfNeeded();
  await frames(locator.page());
  await locator.page().waitForTimeout(50);
  await frames(locator.page());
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

/** Fails unless the canvas holds a picture: a real backing store, colours, not all background. */
export async function assertPainted(locator, what) {
  const p = await pixels(locator);
  assert.ok(p.width > 10 && p.height > 10, `${what}: canvas backing store is ${p.width}x${p.height}`);
  assert.ok(p.distinct >= 4, `${what}: only ${p.distinct} colours; the canvas looks blank`);
  assert.ok(p.share > 0.01, `${what}: only ${(100 * p.share).toFixed(2)}% of pixels differ from the background`);
  return p;
}

/** The widget's tiles as { key: text }. */
export async function tileTexts(widget) {
  return widget.locator("[data-tile]").evaluateAll((nodes) =>
    Object.fromEntries(nodes.map((n) => [n.dataset.tile, n.textContent])),
  );
}

/** The checksums of every canvas in the widget, in order. */
export async function canvasHashes(widget) {
  const all = widget.locator("canvas");
  const n = await all.count();
  const out = [];
  for (let i = 0; i < n; i++) out.push((await pixels(all.nth(i))).hash);
  return out;
}

/** The decoded URL hash of the page. */
export async function pageHash(page) {
  return decodeURIComponent(await page.evaluate(() => location.hash));
}

// ------------------------------------------------------------------ driving the page

/** Sets a range input's value the way a script (or assistive tech) would. */
export async function setRange(input, value) {
  await input.evaluate((node, v) => {
    node.value = String(v);
    node.dispatchEvent(new Event("input", { bubbles: true }));
    node.dispatchEvent(new Event("change", { bubbles: true }));
  }, value);
}

export async function pressKeys(page, input, key, times) {
  await input.focus();
  for (let i = 0; i < times; i++) await page.keyboard.press(key);
}

/** Clicks a widget's Copy link button and returns the link it reports. */
export async function copyLink(widget) {
  await widget.locator('[data-action="copy-link"]').click();
  const live = widget.locator(".live-summary");
  await live.filter({ hasText: /Link copied|Copy this link/ }).waitFor({ timeout: 5000 });
  const text = await live.textContent();
  return decodeURIComponent(text.replace(/^.*?(https?:\/\/\S+).*$/s, "$1"));
}

/**
 * Waits until the Clinic has answered every request sent so far (its worker works in the
 * background: tiles change when its answer arrives).
 */
export async function clinicSettled(page) {
  await page.waitForFunction(() => {
    const w = document.querySelector("inloop-clinic");
    return w && w.dataset.ready === "true" && (w.dataset.busy ?? "0") === "0";
  }, null, { timeout: 60000 });
}

/** A phone: `width` x `height` CSS px, touch, device pixel ratio 2, reduced motion, light. */
export function phoneContext(width, height) {
  return {
    viewport: { width, height },
    deviceScaleFactor: 2,
    isMobile: true,
    hasTouch: true,
    reducedMotion: "reduce",
    colorScheme: "light",
  };
}

/**
 * A finger dragging from `from` to `to` (CSS px, page coordinates of the viewport) in
 * `steps` moves, through the DevTools protocol's touch events (trusted, like a real touch).
 */
export async function touchDrag(cdp, from, to, steps = 8) {
  const point = (p) => [{ x: p.x, y: p.y, radiusX: 4, radiusY: 4, force: 1, id: 1 }];
  await cdp.send("Input.dispatchTouchEvent", { type: "touchStart", touchPoints: point(from) });
  for (let i = 1; i <= steps; i++) {
    const p = { x: from.x + ((to.x - from.x) * i) / steps, y: from.y + ((to.y - from.y) * i) / steps };
    await cdp.send("Input.dispatchTouchEvent", { type: "touchMove", touchPoints: point(p) });
  }
  await cdp.send("Input.dispatchTouchEvent", { type: "touchEnd", touchPoints: [] });
}

/** Scrolls the widget into view and waits until it has started. */
export async function openWidget(page, tag) {
  const widget = page.locator(tag);
  await widget.scrollIntoViewIfNeeded();
  await page.waitForSelector(`${tag}[data-ready="true"]`, { timeout: 60000 });
  await frames(page);
  return widget;
}
