// The author's path in a real Chromium: a fresh `mdbook init` book (mdBook's stock
// template), the example book's chapters copied in (tests/hosts/book/src: three widgets, a
// subfolder, a page of prose with live figures), one `[preprocessor.inloop]` table, built
// by the pinned mdBook through the installed mdbook-inloop (on PATH: build.sh's
// install_preprocessor), rebuilt, then served and read: no 404 and no console error on
// any chapter, the widgets start at every depth, the inline figures equal what the Clinic
// computes on the book seed and follow its new seeds (a badge's mark changes when the
// draw does), the tooltip on focus, and the address bar keeps mdBook's heading anchors
// while Copy link still gives a link that restores the state. Last, the README's
// plain-HTML and anywidget recipes, each from an empty directory.

import assert from "node:assert/strict";
import { execFile } from "node:child_process";
import { cp, mkdtemp, readFile, rm, stat, writeFile } from "node:fs/promises";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { promisify } from "node:util";
import { fileURLToPath } from "node:url";
import { after, before } from "node:test";
import { startServer } from "../../tools/serve.mjs";
import { copyLink, frames, openWidget, pageTest, setRange, shotDir } from "./harness.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const EXAMPLE = resolve(process.env.BOOK_EXAMPLE || join(here, "..", "hosts", "book"));
const run = promisify(execFile);

let book = null;
let server = null;
let url = null;

/** `mdbook ARGS` in `cwd`; its output (the preprocessor's report line is on stderr). */
async function mdbook(cwd, args) {
  const { stdout, stderr } = await run("mdbook", args, { cwd, maxBuffer: 16 << 20 });
  return stdout + stderr;
}

before(async () => {
  book = await mkdtemp(join(tmpdir(), "inloop-author-"));
  await mdbook(book, ["init", "--ignore", "git", "--title", "An author's book"]);
  // The author's one table, under what `mdbook init` wrote.
  const toml = join(book, "book.toml");
  await writeFile(toml, (await readFile(toml, "utf8")) + "\n[preprocessor.inloop]\n");
  for (const f of ["SUMMARY.md", "chapter_1.md", "chapter_2.md", "advanced"]) {
    await cp(join(EXAMPLE, "src", f), join(book, "src", f), { recursive: true });
  }
  const first = await mdbook(book, ["build"]);
  assert.match(first, /mdbook-inloop: 5 widgets and \d+ inline figures in 3 chapters/, first);
  const wasm = join(book, "src", "inloop", "pkg", "inloop_wasm_bg.wasm");
  const before = (await stat(wasm)).mtimeMs;
  const second = await mdbook(book, ["build"]);
  assert.match(second, /0 files written, \d+ unchanged, 0 removed/, `a rebuild rewrote files: ${second}`);
  assert.equal((await stat(wasm)).mtimeMs, before, "a rebuild touched the widgets' files");
  console.log(`fresh mdbook init book built twice: ${first.trim().split("\n").find((l) => l.includes("mdbook-inloop"))}`);
  ({ server, url } = await startServer({ root: join(book, "book") }));
});

after(async () => {
  server?.close();
  if (book) await rm(book, { recursive: true, force: true });
});

/**
 * Records every response of 400 or more and every failed request of `page`, except one the
 * browser itself cancelled (net::ERR_ABORTED: a favicon still loading when the test moves
 * on to the next page).
 */
function watchRequests(page) {
  const bad = [];
  page.on("response", (r) => {
    if (r.status() >= 400) bad.push(`${r.status()} ${r.url()}`);
  });
  page.on("requestfailed", (r) => {
    const why = r.failure()?.errorText ?? "";
    if (why !== "net::ERR_ABORTED") bad.push(`failed ${r.url()}: ${why}`);
  });
  return bad;
}

/** The inline figures' texts on the page, in order: claim, seed, figure, badge, verdict, draw. */
function inlineFigures(page) {
  return page.$$eval("inloop-value", (els) =>
    els.map((e) => ({
      claim: e.getAttribute("claim"),
      seed: e.getAttribute("seed"),
      figure: e.querySelector(".inloop-value-figure").textContent,
      badge: e.querySelector(".inloop-value-badge").textContent,
      tip: e.querySelector(".inloop-value-tip").textContent,
      verdict: e.dataset.verdict,
      draw: e.dataset.draw,
    })),
  );
}

/** Starts recording the Clinic's `inloop-claims` events in `window.claimsSeen`. */
async function recordClaims(page) {
  await page.evaluate(() => {
    window.claimsSeen = [];
    document.addEventListener("inloop-claims", (e) => window.claimsSeen.push({ seed: e.detail.seed, claims: e.detail.claims.map((c) => ({ id: c.id, ours_text: c.ours_text, pass: c.pass })) }));
  });
}

/** Waits for the `n`th claims event and returns it. */
async function claimsEvent(page, n) {
  await page.waitForFunction((k) => window.claimsSeen.length >= k, n, { timeout: 120000 });
  return page.evaluate((k) => window.claimsSeen[k - 1], n);
}

pageTest("author's book: every chapter of a fresh mdbook init book, stock template, subfolder included: no 404, no console error, the widgets start", async ({ page }) => {
  const bad = watchRequests(page);
  for (const [path, tags] of [
    ["chapter_1.html", ["inloop-clinic", "inloop-tempering", "inloop-trainer"]],
    ["chapter_2.html", ["inloop-clinic"]],
    ["advanced/prose.html", ["inloop-clinic"]],
  ]) {
    await page.goto(url + path);
    for (const tag of tags) {
      const w = await openWidget(page, tag);
      assert.equal(await w.locator(".widget-error:not([hidden])").count(), 0, `${path} ${tag}: an error`);
    }
    assert.equal(await page.locator('script[src$="inloop/inloop.mjs"]').count(), 1, `${path}: the loader once`);
  }
  await page.goto(url + "advanced/index.html");
  await page.goto(url + "index.html");
  assert.deepEqual(bad, [], "requests that failed");
  await page.goto(url + "advanced/prose.html");
  await page.screenshot({ path: join(shotDir, "author-book-prose.png"), fullPage: false });
});

pageTest("author's book: inline figures read the book seed's values with no script, equal the Clinic's own on seed 25, and follow its new seeds", async ({ page, context }) => {
  // No script: the figure, the badge and the tooltip's text are in the page already.
  const noScript = await context.browser().newContext({ javaScriptEnabled: false });
  const plain = await noScript.newPage();
  await plain.goto(url + "advanced/prose.html");
  const built = await inlineFigures(plain);
  await noScript.close();
  assert.ok(built.length >= 8, `inline figures: ${built.length}`);
  const ece = built.find((f) => f.claim === "cell_hand_tuned_ece");
  assert.equal(ece.figure, "0.1036");
  assert.match(ece.badge, /^holds 50\/100 ✗ \(seed 25: fails this draw\)$/);
  assert.match(ece.tip, /^The book: 0\.1074\. table cell, line 751\./);

  await page.goto(url + "advanced/prose.html");
  await recordClaims(page);
  assert.deepEqual(await inlineFigures(page), built, "the script changed a figure before the Clinic computed");
  const clinic = await openWidget(page, "inloop-clinic");
  const first = await claimsEvent(page, 1);
  assert.equal(first.seed, 25);
  await frames(page);
  // The preprocessor's Rust and the element's JavaScript write the same words from the same claim views.
  assert.deepEqual(await inlineFigures(page), built, "the build-time figures differ from the Clinic's on the book seed");

  // Focus shows the book's figure; Escape hides it.
  const badge = page.locator('inloop-value[claim="cell_hand_tuned_ece"] .inloop-value-badge');
  const tip = page.locator('inloop-value[claim="cell_hand_tuned_ece"] .inloop-value-tip');
  assert.equal(await tip.isVisible(), false);
  await badge.focus();
  assert.equal(await tip.isVisible(), true, "the tooltip on focus");
  assert.equal(await badge.getAttribute("aria-describedby"), await tip.getAttribute("id"));
  await page.keyboard.press("Escape");
  assert.equal(await tip.isVisible(), false, "Escape hides the tooltip");

  // New seeds: every figure follows, in one update, and some draw's verdict mark changes.
  let changed = false;
  for (let k = 2; k <= 6 && !changed; k++) {
    await clinic.locator('[data-action="new-seed"]').click();
    const ev = await claimsEvent(page, k);
    assert.notEqual(ev.seed, 25);
    await frames(page);
    const now = await inlineFigures(page);
    const byId = new Map(ev.claims.map((c) => [c.id, c]));
    for (const f of now) {
      assert.equal(f.seed, String(ev.seed), `${f.claim} is not on the new seed`);
      assert.equal(f.figure, byId.get(f.claim).ours_text, `${f.claim}'s figure is not the Clinic's`);
      assert.equal(f.draw, byId.get(f.claim).pass ? "pass" : "fail");
      assert.match(f.badge, new RegExp(`\\(seed ${ev.seed}: (passes|fails) this draw\\)$`));
    }
    const flipped = now.filter((f, i) => f.draw !== built[i].draw).map((f) => f.claim);
    console.log(`seed ${ev.seed}: ${now.length} inline figures updated; draws changed: ${flipped.join(", ") || "none"}`);
    changed = flipped.length > 0;
  }
  assert.ok(changed, "no badge changed its draw over five new seeds");
});

pageTest("author's book: the address bar keeps mdBook's heading anchors; Copy link restores the Clinic's state", async ({ page }) => {
  await page.goto(url + "advanced/prose.html");
  await page.locator('a.header[href="#the-tuesday-afternoon"]').click();
  assert.equal(await page.evaluate(() => location.hash), "#the-tuesday-afternoon");
  const clinic = await openWidget(page, "inloop-clinic");
  await setRange(clinic.locator('input[type="range"]'), 12);
  await page.waitForFunction(() => document.querySelector("inloop-clinic").state.sigma === 0.12, null, { timeout: 30000 });
  assert.equal(await page.evaluate(() => location.hash), "#the-tuesday-afternoon", "the widget replaced the heading anchor");
  const link = await copyLink(clinic);
  assert.match(link, /prose\.html#clinic\.sigma=0\.120/, `Copy link: ${link}`);
  await page.goto("about:blank");
  await page.goto(link.replace(/^https?:\/\/[^/]+\//, url));
  const restored = await openWidget(page, "inloop-clinic");
  await page.waitForFunction(() => document.querySelector("inloop-clinic").state.sigma === 0.12, null, { timeout: 30000 });
  assert.equal(await restored.locator('input[type="range"]').inputValue(), "12");
  // A book's widget leaves the address bar alone while the reader moves it on.
  const opened = await page.evaluate(() => location.hash);
  await setRange(restored.locator('input[type="range"]'), 20);
  await page.waitForFunction(() => document.querySelector("inloop-clinic").state.sigma === 0.2, null, { timeout: 30000 });
  assert.equal(await page.evaluate(() => location.hash), opened);
});

pageTest("author's plain-HTML recipe: an empty directory, the widgets' files as inloop/, the README's one script and one tag", async ({ page }) => {
  const dir = await mkdtemp(join(tmpdir(), "inloop-recipe-"));
  try {
    // The README's list: inloop.mjs, widgets.css, elements/, lib/, pkg/, pkg-clinic/, pkg-grade/.
    const web = resolve(here, "..", "..", "web");
    for (const f of ["inloop.mjs", "widgets.css", "elements", "lib", "pkg", "pkg-clinic", "pkg-grade"]) {
      await cp(join(web, f), join(dir, "inloop", f), { recursive: true });
    }
    await writeFile(
      join(dir, "index.html"),
      `<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>A page of my own</title>
<script type="module" src="inloop/inloop.mjs"></script></head>
<body><main><h1>My page</h1>
<inloop-clinic sigma-hit="0.05" panels="reliability,ess">
  <figure><figcaption>Shown until the widget starts, and without scripts.</figcaption></figure>
</inloop-clinic>
<p>The ECE is <inloop-value claim="cell_hand_tuned_ece"></inloop-value>.</p>
</main></body></html>
`,
    );
    const { server, url: at } = await startServer({ root: dir });
    try {
      const bad = watchRequests(page);
      await page.goto(at + "index.html");
      await recordClaims(page);
      await openWidget(page, "inloop-clinic");
      const ev = await claimsEvent(page, 1);
      await frames(page);
      const [figure] = await inlineFigures(page);
      assert.equal(figure.figure, ev.claims.find((c) => c.id === "cell_hand_tuned_ece").ours_text, "a script-made inline figure follows the Clinic");
      assert.deepEqual(bad, [], "requests that failed");
    } finally {
      server.close();
    }
  } finally {
    await rm(dir, { recursive: true, force: true });
  }
});

pageTest("author's anywidget recipe: an empty directory, the widgets' files with anywidget/, a model of the contract, one module rendered", async ({ page }) => {
  const dir = await mkdtemp(join(tmpdir(), "inloop-anywidget-"));
  try {
    const web = resolve(here, "..", "..", "web");
    for (const f of ["inloop.mjs", "widgets.css", "elements", "lib", "anywidget", "pkg", "pkg-clinic", "pkg-grade"]) {
      await cp(join(web, f), join(dir, "inloop", f), { recursive: true });
    }
    // The least a host brings: get / set / on / off / save_changes, and render into an element.
    await writeFile(
      join(dir, "host.mjs"),
      `import widget from "./inloop/anywidget/tempering.mjs";
const attrs = { kappa: 0.5, paused: true };
const listeners = new Map();
window.saved = [];
const model = {
  get: (k) => attrs[k],
  set: (k, v) => { attrs[k] = v; for (const cb of listeners.get("change:" + k) ?? []) cb(v); },
  on: (k, cb) => listeners.set(k, new Set([...(listeners.get(k) ?? []), cb])),
  off: () => {},
  save_changes: () => window.saved.push({ ...attrs }),
};
widget.initialize?.({ model });
await widget.render({ model, el: document.getElementById("out") });
`,
    );
    await writeFile(
      join(dir, "index.html"),
      `<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>An anywidget host of my own</title>
<script type="module" src="host.mjs"></script></head>
<body><main><h1>My notebook-like page</h1><div id="out"></div></main></body></html>
`,
    );
    const { server, url: at } = await startServer({ root: dir });
    try {
      const bad = watchRequests(page);
      await page.goto(at + "index.html");
      const w = await openWidget(page, "#out inloop-tempering");
      await setRange(w.locator('input[type="range"]'), Math.log10(2));
      await page.waitForFunction(() => window.saved.some((s) => Number(s.state?.kappa) === 2 || Number(s.kappa) === 2), null, { timeout: 30000 });
      assert.deepEqual(bad, [], "requests that failed");
    } finally {
      server.close();
    }
  } finally {
    await rm(dir, { recursive: true, force: true });
  }
});
