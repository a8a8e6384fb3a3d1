// The widgets in their hosts (build.sh's build_hosts lays them out under HOSTS_ROOT): the
// plain-HTML recipe and two instances on one page, the panels attribute, attributes and
// properties, the change event, the mdBook book (start, sliders, the content column,
// the five themes, chapter navigation, one wasm download per page), the anywidget host,
// axe-core on every host page and the chapter page, keyboard-only use, PNG, SVG and CSV
// export, the author's fallback children (scripts off and before the start), print, and
// lazy loading with its timing and bytes.

import assert from "node:assert/strict";
import { execFile } from "node:child_process";
import { mkdtemp, readFile, rm, writeFile } from "node:fs/promises";
import { tmpdir } from "node:os";
import { promisify } from "node:util";
import { createRequire } from "node:module";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { PNG } from "pngjs";
import { startServer } from "../../tools/serve.mjs";
import "./hosts-root.mjs";

const here = dirname(fileURLToPath(import.meta.url));
/** The npm package's own folder: `npm pack` there (its prepack copies web/'s build) is the whole package. */
const PACKAGE = resolve(process.env.PACKAGE_DIR || join(here, "..", "..", "npm"));
const { assertPainted, frames, openWidget, pageTest, pixels, setRange, shotDir, tileTexts } = await import("./harness.mjs");
const require = createRequire(import.meta.url);
const AXE = require.resolve("axe-core/axe.min.js");

/** Runs axe-core on the page (WCAG 2 A and AA rules and best practices); returns its violations. */
async function axe(page, what, include = null) {
  await page.addScriptTag({ path: AXE });
  const result = await page.evaluate(async (inc) => {
    const r = await window.axe.run(inc ? { include: inc } : document, {
      runOnly: { type: "tag", values: ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa", "best-practice"] },
    });
    return {
      violations: r.violations.map((v) => ({ id: v.id, impact: v.impact, nodes: v.nodes.map((n) => n.target.join(" ")).slice(0, 5) })),
      passes: r.passes.length,
    };
  }, include);
  console.log(`axe ${what}: ${result.violations.length} violations, ${result.passes} rules passed`);
  return result.violations;
}

function assertNoViolations(violations, what) {
  assert.equal(violations.length, 0, `${what}: axe violations:\n${JSON.stringify(violations, null, 1)}`);
}

/** Every response whose URL ends in .wasm, counted by path. */
function countWasm(page) {
  const counts = new Map();
  page.on("request", (r) => {
    const path = new URL(r.url()).pathname;
    if (path.endsWith(".wasm")) counts.set(path, (counts.get(path) ?? 0) + 1);
  });
  return counts;
}

/** Waits until the Clinic element `widget` has answered every request sent so far. */
async function clinicIdle(widget) {
  await widget.evaluate(
    (w) =>
      new Promise((ok, fail) => {
        const t0 = performance.now();
        const poll = () => {
          if (w.dataset.ready === "true" && (w.dataset.busy ?? "0") === "0") ok();
          else if (performance.now() - t0 > 60000) fail(new Error("clinic never settled"));
          else setTimeout(poll, 20);
        };
        poll();
      }),
  );
}

/** The Clinic's slider moved to `cm` and its answer awaited; returns its tiles. */
async function moveClinic(widget, cm) {
  // The Clinic counts the request in data-busy as the input event is dispatched.
  await setRange(widget.locator('input[type="range"]'), cm);
  await clinicIdle(widget);
  await frames(widget.page());
  return tileTexts(widget);
}

/**
 * Whether a Tempering Lab's numbers follow its slider: its first step at the current κ,
 * then the same first step (Restart) at `kappa` (a log10 slider value); the prediction
 * exp(-κ²s²) of the two differs. Returns both steps' tiles.
 */
async function temperingFollows(w, kappa) {
  await w.locator('[data-action="restart"]').click();
  await w.locator('[data-action="step"]').click();
  const before = await tileTexts(w);
  await setRange(w.locator('input[type="range"]'), kappa);
  await w.locator('[data-action="restart"]').click();
  await w.locator('[data-action="step"]').click();
  const after = await tileTexts(w);
  assert.equal(after.step, before.step, "Restart and Step did not repeat the first step");
  assert.notEqual(after.predicted, before.predicted, `the prediction did not follow κ: ${before.predicted} both times`);
  return { before, after };
}

/** The widget's panels shown (data-panel nodes not hidden), as a sorted list of names. */
async function shownPanels(widget) {
  return widget.evaluate((w) => [...new Set([...w.querySelectorAll("[data-panel]")].filter((n) => !n.hidden).map((n) => n.dataset.panel))].sort());
}

// ------------------------------------------------------------------ plain HTML

pageTest("plain HTML: the recipe page (one module script, one tag) starts, shows its panels and answers its slider", async ({ page, base }) => {
  await page.goto(base + "plain/index.html");
  assert.equal(await page.locator('script[type="module"]').count(), 1, "the recipe has one module script");
  assert.equal(await page.locator("inloop-clinic, inloop-tempering, inloop-trainer").count(), 1, "the recipe has one tag");
  const w = await openWidget(page, "inloop-clinic");
  await clinicIdle(w);
  assert.deepEqual(await shownPanels(w), ["ess", "export", "reliability"], "panels=\"reliability,ess,export\" shows those panels only");
  assert.equal(await w.locator(".inloop-fallback").isHidden(), true, "the fallback figure is hidden once the widget runs");
  await assertPainted(w.locator('canvas[data-export="reliability"]'), "reliability curve");
  await assertPainted(w.locator('canvas[data-export="after"]'), "clouds after the update");
  assert.equal(await w.locator('canvas[data-export="pit"]').isHidden(), true, "the PIT histogram is not a panel shown");
  const before = await tileTexts(w);
  const after = await moveClinic(w, 12);
  assert.notEqual(after.ess, before.ess, "the ESS tile did not follow the slider");
  assert.equal(after.sigma, "0.120 m");
  // The row attribute, set after the start, shows that row of the table.
  await page.waitForSelector('inloop-clinic[data-table="true"]', { timeout: 60000 });
  await w.evaluate((n) => (n.row = "em"));
  await page.waitForFunction(() => document.querySelector("inloop-clinic").state.shown === "em", null, { timeout: 30000 });
  await clinicIdle(w);
  const emSigma = await w.locator('tr[data-row="em"] td .v').first().textContent();
  assert.equal((await tileTexts(w)).sigma, emSigma, "the EM row's width is not the one shown");
  await w.screenshot({ path: join(shotDir, "host-plain.png") });
  assertNoViolations(await axe(page, "plain/index.html"), "plain/index.html");
});

pageTest("plain HTML: two instances of one element with different presets stay independent", async ({ page, base }) => {
  await page.goto(base + "plain/two.html");
  const a = page.locator("#untempered");
  const b = page.locator("#tempered");
  for (const w of [a, b]) {
    await w.scrollIntoViewIfNeeded();
    await page.waitForFunction((n) => n.dataset.ready === "true", await w.elementHandle(), { timeout: 60000 });
  }
  assert.deepEqual(await Promise.all([a, b].map((w) => w.evaluate((n) => n.ns))), ["tempering", "tempering-2"]);
  assert.deepEqual(await Promise.all([a, b].map((w) => w.evaluate((n) => n.kappa))), [1, 0.3]);
  await b.locator('[data-action="step"]').click();
  const bBefore = await tileTexts(b);
  // κ = 2 on the first: its numbers follow, the second's do not change.
  const { after: aAfter } = await temperingFollows(a, Math.log10(2));
  assert.notDeepEqual(aAfter, bBefore, "two presets, two states");
  assert.deepEqual(await tileTexts(b), bBefore, "the second widget's numbers changed with the first's slider");
  assert.equal(await b.evaluate((w) => w.state.kappa), "0.30", "the second widget's κ changed");
  await b.locator('[data-action="step"]').click();
  assert.equal(await a.locator('[data-tile="step"]').textContent(), aAfter.step, "stepping the second stepped the first");
  const hash = decodeURIComponent(await page.evaluate(() => location.hash));
  assert.match(hash, /tempering\.kappa=2\.00/);
  assert.doesNotMatch(hash, /tempering-2\./, "the second widget wrote to the hash");
  assertNoViolations(await axe(page, "plain/two.html"), "plain/two.html");
});

pageTest("panels, attributes and properties reflect each other, and change events carry the state", async ({ page, base }) => {
  await page.goto(base + "plain/two.html");
  const a = await openWidget(page, "#untempered");
  // A property writes its attribute, an attribute reads back through its property.
  const reflected = await a.evaluate((w) => {
    w.panels = "map,tiles";
    const attr = w.getAttribute("panels");
    w.setAttribute("particles", "500");
    const particles = w.particles;
    w.paused = false;
    const paused = w.hasAttribute("paused");
    w.paused = true;
    return { attr, particles, paused, back: w.hasAttribute("paused") };
  });
  assert.deepEqual(reflected, { attr: "map,tiles", particles: 500, paused: false, back: true });
  assert.deepEqual(await shownPanels(a), ["map", "tiles"]);
  assert.equal(await a.locator('canvas[data-export="ess"]').isHidden(), true);
  // The map alone takes the pair's whole width.
  const [mapWidth, pairWidth] = await a.evaluate((w) => [w.querySelector('canvas[data-export="map"]').getBoundingClientRect().width, w.querySelector(".pair").getBoundingClientRect().width]);
  assert.ok(Math.abs(mapWidth - pairWidth) < 2, `map ${mapWidth} px in a pair of ${pairWidth} px`);
  // A slider move: one change event, its detail the state.
  const events = await a.evaluate(async (w) => {
    const seen = [];
    w.addEventListener("change", (e) => seen.push({ custom: e instanceof CustomEvent, target: e.target === w, detail: e.detail }));
    const input = w.querySelector('input[type="range"]');
    input.value = String(Math.log10(0.5));
    input.dispatchEvent(new Event("input", { bubbles: true }));
    input.dispatchEvent(new Event("change", { bubbles: true }));
    await new Promise((r) => requestAnimationFrame(r));
    return { seen, state: w.state };
  });
  assert.equal(events.seen.length, 1, `change events: ${JSON.stringify(events.seen)}`);
  assert.deepEqual(events.seen[0], { custom: true, target: true, detail: events.state });
  assert.equal(events.state.kappa, "0.50");
  // A new preset attribute resets the widget to it (as Reset would), and says so.
  const reset = await a.evaluate(async (w) => {
    const seen = [];
    w.addEventListener("change", (e) => seen.push(e.detail));
    w.kappa = 3;
    await new Promise((r) => requestAnimationFrame(r));
    return { seen, slider: Number(w.querySelector('input[type="range"]').value) };
  });
  assert.equal(reset.seen.at(-1).kappa, "3.00");
  assert.ok(Math.abs(reset.slider - Math.log10(3)) < 0.01, `slider at 10^${reset.slider}`);
  assert.equal(await a.locator('[data-tile="step"]').textContent(), "0 (0)", "the reset did not restart the lab");
  // The theme attribute overrides the host and the reader's scheme, and repaints.
  const map = a.locator('canvas[data-export="map"]');
  const light = await pixels(map);
  await a.evaluate((w) => (w.theme = "dark"));
  await frames(page);
  assert.equal(await a.getAttribute("data-theme"), "dark");
  assert.equal(await a.evaluate((w) => getComputedStyle(w).colorScheme), "dark");
  assert.notEqual((await pixels(map)).hash, light.hash, "theme=dark did not repaint the map");
  await a.evaluate((w) => (w.theme = null));
  await frames(page);
  assert.equal(await a.getAttribute("data-theme"), "light", "without the attribute the reader's light scheme is back");
  assert.equal((await pixels(map)).hash, light.hash, "back to light, another picture");
  // An unknown panel is named in the widget's error box.
  await a.evaluate((w) => (w.panels = "map,histogram"));
  const msg = await a.locator(".widget-error").textContent();
  assert.match(msg, /no panel called 'histogram'; this widget's panels are transport, controls, export, tiles, map, ess/);
});

// ------------------------------------------------------------------ mdBook

const THEMES = ["light", "rust", "coal", "navy", "ayu"];

/** Chooses `theme` in mdBook's theme menu, as a reader does (the menu opens on its button). */
async function pickTheme(page, theme) {
  const list = page.locator("#mdbook-theme-list");
  for (let i = 0; i < 3 && !(await list.isVisible()); i++) {
    await page.locator("#mdbook-theme-toggle").click();
    await page.waitForTimeout(100);
  }
  await page.locator(`#mdbook-theme-${theme}`).click();
}
const DARK = new Set(["coal", "navy", "ayu"]);

/** Every widget's box lies inside the content column and clear of the sidebar (if shown). */
async function assertInColumn(page, what, expectSidebar) {
  const boxes = await page.evaluate(() => {
    const r = (n) => {
      const b = n.getBoundingClientRect();
      return { left: b.left, right: b.right, top: b.top, bottom: b.bottom, width: b.width };
    };
    const main = document.querySelector("#mdbook-content main");
    const sidebar = document.querySelector("#mdbook-sidebar");
    return {
      main: r(main),
      sidebar: r(sidebar),
      sidebarShown: document.documentElement.classList.contains("sidebar-visible"),
      widgets: [...document.querySelectorAll(".inloop-widget")].map((w) => ({
        tag: w.localName,
        box: r(w),
        // A scrolling box (the Clinic's table) counts by its own edge, not its content's.
        widest: Math.max(
          ...[...w.querySelectorAll("*")]
            .filter((n) => n.offsetParent !== null && !n.parentElement.closest(".table-box"))
            .map((n) => n.getBoundingClientRect().right),
        ),
        scroll: w.scrollWidth - w.clientWidth,
      })),
    };
  });
  assert.ok(boxes.widgets.length > 0, `${what}: no widget`);
  for (const w of boxes.widgets) {
    assert.ok(w.box.left >= boxes.main.left - 0.5 && w.box.right <= boxes.main.right + 0.5, `${what}: ${w.tag} [${w.box.left}, ${w.box.right}] outside main [${boxes.main.left}, ${boxes.main.right}]`);
    assert.ok(w.widest <= boxes.main.right + 0.5, `${what}: a part of ${w.tag} reaches ${w.widest} px, past main's right edge ${boxes.main.right}`);
    if (boxes.sidebarShown) assert.ok(w.box.left >= boxes.sidebar.right - 0.5, `${what}: ${w.tag} starts at ${w.box.left}, over the sidebar (to ${boxes.sidebar.right})`);
  }
  if (expectSidebar !== null) assert.equal(boxes.sidebarShown, expectSidebar, `${what}: the sidebar's visibility`);
  return boxes;
}

pageTest("mdBook: the chapter's three widgets start, answer their sliders and stay in the content column", async ({ page, base }) => {
  const wasm = countWasm(page);
  await page.goto(base + "book/chapter_1.html");
  const clinic = await openWidget(page, "inloop-clinic");
  await clinicIdle(clinic);
  const c0 = await tileTexts(clinic);
  const c1 = await moveClinic(clinic, 20);
  assert.notEqual(c1.ece, c0.ece, "the Clinic did not follow its slider");
  assert.equal(c1.sigma, "0.200 m");
  const temp = await openWidget(page, "inloop-tempering");
  await temperingFollows(temp, Math.log10(0.2));
  const trainer = await openWidget(page, "inloop-trainer");
  await trainer.locator('[data-action="step"]').click();
  const r0 = await tileTexts(trainer);
  await setRange(trainer.locator('input[type="range"]'), Math.log10(0.2));
  await trainer.locator('[data-action="step"]').click();
  const r1 = await tileTexts(trainer);
  assert.notEqual(r1.r, r0.r, "the trainer did not train");
  for (const [tag, w] of [["inloop-clinic", clinic], ["inloop-tempering", temp], ["inloop-trainer", trainer]]) {
    for (const c of await w.locator("canvas").all()) if (await c.isVisible()) await assertPainted(c, `${tag} canvas in the book`);
  }
  await assertInColumn(page, "chapter 1 at 1100 px", true);
  // The book's theme (tests/hosts/book/theme) makes the sidebar toggle a button driving
  // mdBook's checkbox: a click and a keyboard press close and reopen the sidebar.
  const toggle = page.locator("#mdbook-sidebar-toggle");
  assert.equal(await toggle.getAttribute("aria-expanded"), "true");
  await toggle.click();
  await page.waitForFunction(() => !document.documentElement.classList.contains("sidebar-visible"));
  assert.equal(await toggle.getAttribute("aria-expanded"), "false");
  await page.waitForTimeout(400);
  await assertInColumn(page, "chapter 1 at 1100 px, the sidebar closed", false);
  await toggle.focus();
  await page.keyboard.press("Enter");
  await page.waitForFunction(() => document.documentElement.classList.contains("sidebar-visible"));
  assert.equal(await toggle.getAttribute("aria-expanded"), "true");
  await page.waitForTimeout(400);
  await assertInColumn(page, "chapter 1 at 1100 px, the sidebar reopened", true);
  // Narrower, the sidebar still open: the column shrinks and the widgets with it.
  await page.setViewportSize({ width: 820, height: 900 });
  await page.waitForTimeout(300);
  const narrow = await assertInColumn(page, "chapter 1 at 820 px", null);
  console.log(`book at 820 px: main ${narrow.main.left.toFixed(0)}-${narrow.main.right.toFixed(0)} px, sidebar ${narrow.sidebarShown ? `to ${narrow.sidebar.right.toFixed(0)} px` : "hidden"}`);
  await page.locator("inloop-clinic").scrollIntoViewIfNeeded();
  await page.screenshot({ path: join(shotDir, "host-book.png") });
  for (const [path, n] of wasm) assert.equal(n, 1, `${path} fetched ${n} times on one page`);
  assert.deepEqual([...wasm.keys()].sort(), ["/book/inloop/pkg-clinic/inloop_wasm_bg.wasm", "/book/inloop/pkg/inloop_wasm_bg.wasm"]);
  console.log(`book chapter 1: wasm requests ${JSON.stringify(Object.fromEntries(wasm))}`);
});

pageTest("mdBook: the widgets follow the five themes and survive chapter navigation", async ({ page, base }) => {
  await page.goto(base + "book/chapter_1.html");
  const trainer = await openWidget(page, "inloop-trainer");
  await trainer.locator('[data-action="step"]').click();
  const canvas = trainer.locator('canvas[data-export="loss"]');
  const seen = new Map();
  for (const theme of THEMES) {
    await pickTheme(page, theme);
    await page.waitForFunction((t) => document.documentElement.classList.contains(t), theme);
    await frames(page);
    const dataTheme = await trainer.getAttribute("data-theme");
    assert.equal(dataTheme, DARK.has(theme) ? "dark" : "light", `theme ${theme}: the widget's data-theme is ${dataTheme}`);
    const p = await pixels(canvas);
    seen.set(theme, p.hash);
    const bg = await trainer.evaluate((w) => getComputedStyle(w).backgroundColor);
    console.log(`book theme ${theme}: widget ${dataTheme}, panel ${bg}, loss canvas ${p.hash}`);
    await trainer.screenshot({ path: join(shotDir, `host-book-${theme}.png`) });
  }
  assert.equal(seen.get("light"), seen.get("rust"), "two light themes, one palette");
  assert.equal(seen.get("coal"), seen.get("navy"));
  assert.notEqual(seen.get("light"), seen.get("coal"), "the canvas was not repainted in the dark palette");
  // Next chapter: a full page load; its Clinic (other presets, the opening figure's panels) starts.
  await pickTheme(page, "light");
  const wasm = countWasm(page);
  await page.locator('a[rel~="next"]:visible').first().click();
  await page.waitForURL(/chapter_2\.html/);
  const c2 = await openWidget(page, "inloop-clinic");
  await clinicIdle(c2);
  assert.equal(await c2.locator('[data-tile="sigma"]').textContent(), "0.120 m");
  assert.equal(await c2.locator("[data-seed]").getAttribute("data-seed"), "3");
  assert.deepEqual(await shownPanels(c2), ["ess", "reliability"]);
  await assertInColumn(page, "chapter 2", true);
  await moveClinic(c2, 6);
  assert.equal(await c2.locator('[data-tile="sigma"]').textContent(), "0.060 m");
  for (const [path, n] of wasm) assert.equal(n, 1, `${path} fetched ${n} times on chapter 2`);
  assertNoViolations(await axe(page, "book chapter_2.html (the widget)", ["inloop-clinic"]), "book chapter 2");
  assertNoViolations(await axe(page, "book chapter_2.html (the whole page)"), "book chapter 2, the whole page");
  // And back.
  await page.locator('a[rel~="prev"]:visible').first().click();
  await page.waitForURL(/chapter_1\.html/);
  await openWidget(page, "inloop-clinic");
  assertNoViolations(await axe(page, "book chapter_1.html (the widgets)", ["inloop-clinic", "inloop-tempering", "inloop-trainer"]), "book widgets");
  // The whole page, mdBook's own markup included (its template, as the book's theme/ changes it).
  assertNoViolations(await axe(page, "book chapter_1.html (the whole page)"), "book chapter 1, the whole page");
});

// ------------------------------------------------------------------ anywidget

pageTest("mdBook: the page of prose in a subfolder: its inline figures and its Clinic, the loader at its depth, no axe violation on the whole page", async ({ page, base }) => {
  await page.goto(base + "book/advanced/prose.html");
  assert.equal(await page.locator('script[type="module"][src="../inloop/inloop.mjs"]').count(), 1);
  const figures = page.locator("inloop-value");
  assert.ok((await figures.count()) >= 8, "the prose's inline figures");
  const ece = page.locator('inloop-value[claim="cell_hand_tuned_ece"]');
  assert.equal(await ece.locator(".inloop-value-figure").textContent(), "0.1036");
  assert.equal(await ece.getAttribute("data-verdict"), "holds");
  await openWidget(page, "inloop-clinic");
  await page.waitForFunction(() => document.querySelector("inloop-clinic").dataset.claims === "true", null, { timeout: 120000 });
  // A focused badge shows its tooltip.
  await ece.locator(".inloop-value-badge").focus();
  assert.equal(await ece.locator(".inloop-value-tip").isVisible(), true);
  await page.screenshot({ path: join(shotDir, "host-book-prose.png") });
  assertNoViolations(await axe(page, "book advanced/prose.html (the inline figures)", ["inloop-value"]), "the inline figures");
  assertNoViolations(await axe(page, "book advanced/prose.html (the whole page)"), "book prose page, the whole page");
});

pageTest("anywidget: presets as model traits, state written back with save_changes, traits followed", async ({ page, base }) => {
  await page.goto(base + "anywidget/index.html");
  await page.waitForSelector('body[data-hosted="true"]');
  const t = await openWidget(page, "#tempering inloop-tempering");
  assert.equal(await t.getAttribute("hash"), "off", "a notebook's URL is not the widget's");
  assert.deepEqual(await shownPanels(t), ["ess", "map", "tiles", "transport"]);
  // Started: its first state, the seed filled in from the module's default, is on the model.
  const initial = await page.evaluate(() => window.hosts.tempering.model.get("state"));
  assert.equal(initial.kappa, 1, "state's kappa is a number, as the Python trait's type");
  assert.equal(typeof initial.seed, "number");
  await setRange(t.locator('input[type="range"]'), Math.log10(0.4));
  await frames(page);
  const written = await page.evaluate(() => {
    const m = window.hosts.tempering.model;
    return { kappa: m.get("kappa"), state: m.get("state"), saved: m.saved };
  });
  assert.equal(written.kappa, 0.4);
  assert.equal(written.state.kappa, 0.4);
  assert.ok(written.saved.length >= 1 && written.saved.at(-1).kappa === 0.4, `saved: ${JSON.stringify(written.saved)}`);
  assert.equal(await page.evaluate(() => location.hash), "", "the widget wrote the page's hash");
  // The kernel sets a trait: the widget takes it as its new preset.
  await page.evaluate(() => window.hosts.tempering.model.fromKernel("kappa", 2));
  await frames(page);
  assert.equal(await t.getAttribute("kappa"), "2");
  assert.equal(await t.locator(".control.slider output").textContent(), "2.00");
  await page.evaluate(() => window.hosts.tempering.model.fromKernel("panels", "map"));
  assert.deepEqual(await shownPanels(t), ["map"]);
  // The Clinic's and the trainer's modules too.
  const c = await openWidget(page, "#clinic inloop-clinic");
  await clinicIdle(c);
  await moveClinic(c, 8);
  assert.equal(await page.evaluate(() => window.hosts.clinic.model.get("sigma_hit")), 0.08);
  const r = await openWidget(page, "#trainer inloop-trainer");
  await r.locator("input[type=checkbox]").check();
  await frames(page);
  assert.equal(await page.evaluate(() => window.hosts.trainer.model.get("state").cheat), true);
  assertNoViolations(await axe(page, "anywidget/index.html"), "anywidget host");
  // render's cleanup removes the element and every listener it put on the model.
  await page.evaluate(() => window.hosts.tempering.cleanup());
  assert.equal(await page.locator("#tempering inloop-tempering").count(), 0);
  await page.evaluate(() => window.hosts.tempering.model.fromKernel("kappa", 1));
});

pageTest("anywidget sync: a choice made in the page outlives another trait's change; a trait set back to its start applies; two views agree; one message per change", async ({ page, base }) => {
  await page.goto(base + "anywidget/index.html");
  await page.waitForSelector('body[data-hosted="true"]');
  const t = await openWidget(page, "#tempering inloop-tempering");
  // A second view of the same model, as a notebook's display(t) makes.
  await page.evaluate(async () => {
    const el = document.createElement("div");
    el.id = "tempering-2";
    document.querySelector("#tempering").after(el);
    const { default: widget } = await import("../inloop/anywidget/tempering.mjs");
    window.hosts.second = await widget.render({ model: window.hosts.tempering.model, el });
  });
  const t2 = await openWidget(page, "#tempering-2 inloop-tempering");
  const kappas = () => page.evaluate(() => [...document.querySelectorAll("inloop-tempering .control.slider output")].map((o) => o.textContent));
  const saved = () => page.evaluate(() => window.hosts.tempering.model.saved.length);
  // One move in the page: one message with kappa, and the second view follows.
  const before = await saved();
  await setRange(t.locator('input[type="range"]'), Math.log10(2.29));
  await frames(page);
  const moved = await page.evaluate((n) => window.hosts.tempering.model.saved.slice(n), before);
  assert.deepEqual(moved.filter((m) => "kappa" in m).map((m) => m.kappa), [2.29], `messages: ${JSON.stringify(moved)}`);
  assert.deepEqual(await kappas(), ["2.29", "2.29"]);
  // The kernel sets the seed: the kappa chosen in the page stays, in both views, and is not written back.
  const mark = await saved();
  await page.evaluate(() => window.hosts.tempering.model.fromKernel("seed", 7));
  await frames(page);
  assert.deepEqual(await kappas(), ["2.29", "2.29"], "the kernel's seed undid the reader's kappa");
  assert.equal(await t.locator("output.seed").getAttribute("data-seed"), "7");
  assert.equal(await t2.locator("output.seed").getAttribute("data-seed"), "7");
  const after = await page.evaluate((n) => window.hosts.tempering.model.saved.slice(n), mark);
  assert.ok(after.every((m) => !("kappa" in m) && !("seed" in m)), `written back after the kernel's seed: ${JSON.stringify(after)}`);
  assert.equal(await page.evaluate(() => window.hosts.tempering.model.get("kappa")), 2.29);
  // The kernel sets kappa back to 1, the attribute's value since the start: it applies.
  assert.equal(await t.getAttribute("kappa"), "1");
  await page.evaluate(() => window.hosts.tempering.model.fromKernel("kappa", 1));
  await frames(page);
  assert.deepEqual(await kappas(), ["1.00", "1.00"], "kappa set back to its starting value was ignored");
  // A move in the second view: the first follows, and neither goes back to 2.29 or seed 7's default.
  await setRange(t2.locator('input[type="range"]'), Math.log10(0.5));
  await frames(page);
  assert.deepEqual(await kappas(), ["0.50", "0.50"]);
  assert.equal(await t.locator("output.seed").getAttribute("data-seed"), "7");
  assert.equal(await page.evaluate(() => window.hosts.tempering.model.get("kappa")), 0.5);
  await page.evaluate(() => window.hosts.second());
  // A notebook's theme signal, where the host sets no --inloop-theme: JupyterLab's, then marimo's.
  const theme = () => t.getAttribute("data-theme");
  assert.equal(await theme(), "light");
  await page.evaluate(() => (document.body.dataset.jpThemeLight = "false"));
  await frames(page);
  assert.equal(await theme(), "dark", "body[data-jp-theme-light=false] (JupyterLab Dark) not followed");
  await page.evaluate(() => delete document.body.dataset.jpThemeLight);
  await frames(page);
  assert.equal(await theme(), "light");
  await page.evaluate(() => document.body.classList.add("dark", "dark-theme"));
  await frames(page);
  assert.equal(await theme(), "dark", "marimo's body.dark-theme not followed");
  // Every control carries JupyterLab's shortcut mark once focused, the slider from the start.
  assert.equal(await t.locator('input[type="range"]').getAttribute("data-lm-suppress-shortcuts"), "");
  await t.locator('[data-action="step"]').focus();
  assert.equal(await t.locator('[data-action="step"]').getAttribute("data-lm-suppress-shortcuts"), "");
});

pageTest("anywidget notebook module: a widget it cannot start shows why and a Retry in the output; Retry then renders it", async ({ page, base }) => {
  await page.goto(base + "anywidget/index.html");
  await page.waitForSelector('body[data-hosted="true"]');
  // The notebook bundle's entry, here over the page's files (the bundle swaps lib/assets.mjs only).
  await page.evaluate(async () => {
    const el = document.createElement("div");
    el.id = "notebook";
    document.body.append(el);
    const model = window.hosts.tempering.model.constructor;
    const m = new model({ _element: "inloop-nothing", kappa: 0.5, panels: "tiles" });
    const { default: widget } = await import("../inloop/anywidget/notebook.mjs");
    window.hosts.notebook = { model: m, cleanup: await widget.render({ model: m, el }) };
  });
  const box = page.locator("#notebook .inloop-load-error");
  assert.match(await box.textContent(), /could not start: the _element trait is "inloop-nothing", not one of inloop-clinic, inloop-tempering, inloop-trainer/);
  await page.evaluate(() => window.hosts.notebook.model.fromKernel("_element", "inloop-tempering"));
  await box.locator('[data-action="retry"]').click();
  const w = await openWidget(page, "#notebook inloop-tempering");
  assert.equal(await page.locator("#notebook .inloop-load-error").count(), 0);
  assert.equal(await w.locator(".control.slider output").textContent(), "0.50");
  await page.evaluate(() => window.hosts.notebook.cleanup());
  assert.equal(await page.locator("#notebook inloop-tempering").count(), 0, "the cleanup after a Retry removed nothing");
});

// ------------------------------------------------------------------ audit and keyboard

pageTest("axe-core: the chapter page has no violations", async ({ page }) => {
  const { server, url } = await startServer({ root: resolve(here, "../../web") });
  try {
    await page.goto(url + "index.html");
    for (const tag of ["inloop-clinic", "inloop-tempering", "inloop-trainer"]) await openWidget(page, tag);
    await page.waitForSelector('inloop-clinic[data-table="true"]', { timeout: 60000 });
    assertNoViolations(await axe(page, "web/index.html (the chapter page)"), "the chapter page");
  } finally {
    server.close();
  }
});

pageTest("keyboard only: Tab reaches the buttons and the slider, Space steps, arrow keys move κ and the numbers follow", async ({ page, base }) => {
  await page.goto(base + "plain/two.html");
  const a = await openWidget(page, "#untempered");
  /** Presses Tab until the focus is on a control of the first widget matching `test`. */
  const tabTo = async (what, test) => {
    for (let i = 0; i < 40; i++) {
      await page.keyboard.press("Tab");
      const hit = await page.evaluate((src) => {
        const n = document.activeElement;
        return Boolean(n?.closest("#untempered")) && new Function("n", `return ${src}`)(n);
      }, test);
      if (hit) return;
    }
    assert.fail(`Tab never reached ${what}`);
  };
  await tabTo("the Step button", 'n.dataset.action === "step"');
  await page.keyboard.press("Space");
  const first = await tileTexts(a);
  assert.equal(first.step, "1 (0)", "Space on Step did not step");
  await tabTo("the Restart button", 'n.dataset.action === "restart"');
  await page.keyboard.press("Enter");
  await tabTo("the κ slider", 'n.type === "range"');
  const v0 = await page.evaluate(() => document.activeElement.value);
  for (let i = 0; i < 20; i++) await page.keyboard.press("ArrowRight");
  const v1 = await page.evaluate(() => document.activeElement.value);
  assert.ok(Number(v1) > Number(v0), `ArrowRight: ${v0} -> ${v1}`);
  // Back to Step with Shift+Tab: the same first step at the larger κ.
  for (let i = 0; i < 40 && (await page.evaluate(() => document.activeElement?.dataset.action)) !== "step"; i++) await page.keyboard.press("Shift+Tab");
  await page.keyboard.press("Space");
  const second = await tileTexts(a);
  assert.equal(second.step, "1 (0)");
  assert.notEqual(second.predicted, first.predicted, "the prediction did not follow the keys");
});

// ------------------------------------------------------------------ export

/**
 * An SVG download parsed in the page (DOMParser) beside the canvas it exports: the parser's
 * errors, the root's size and viewBox, the canvas's CSS and backing sizes, every text, the
 * point count of every polyline and the number of circles; the drawing is also shown as an
 * image (it must decode) and screenshot to `shot`.
 */
async function readSvg(widget, download, shot) {
  const text = await readFile(await download.path(), "utf8");
  const name = download.suggestedFilename().replace(/^[a-z0-9-]*?-(?=[a-z]+\.svg$)/, "").replace(/\.svg$/, "");
  const info = await widget.evaluate(async (w, [text, name]) => {
    const doc = new DOMParser().parseFromString(text, "image/svg+xml");
    const root = doc.documentElement;
    const c = w.querySelector(`canvas[data-export="${name}"]`);
    const img = new Image();
    img.src = URL.createObjectURL(new Blob([text], { type: "image/svg+xml" }));
    img.dataset.svgShot = name;
    document.body.prepend(img);
    await img.decode();
    return {
      errors: doc.getElementsByTagName("parsererror").length,
      tag: root.localName,
      width: root.getAttribute("width"),
      height: root.getAttribute("height"),
      viewBox: root.getAttribute("viewBox"),
      css: [c.clientWidth, c.clientHeight],
      backing: [c.width, c.height],
      texts: [...doc.getElementsByTagName("text")].map((t) => t.textContent.trim()),
      polylines: [...doc.getElementsByTagName("polyline")].map((p) => p.getAttribute("points").trim().split(/\s+/).length),
      circles: doc.getElementsByTagName("circle").length,
      image: [img.naturalWidth, img.naturalHeight],
    };
  }, [text, name]);
  await widget.page().locator(`img[data-svg-shot="${name}"]`).screenshot({ path: join(shotDir, shot) });
  await widget.page().evaluate(() => document.querySelectorAll("img[data-svg-shot]").forEach((i) => i.remove()));
  assert.equal(info.errors, 0, `${name}: the SVG does not parse`);
  assert.equal(info.tag, "svg");
  assert.deepEqual([Number(info.width), Number(info.height)], info.css, `${name}: the SVG's size is not the canvas's CSS size`);
  assert.equal(info.viewBox, `0 0 ${info.backing[0]} ${info.backing[1]}`, `${name}: the viewBox is not the canvas's backing store`);
  assert.deepEqual(info.image, info.css, `${name}: the SVG as an image`);
  return { name, ...info };
}

/** Parses CSV text with quoted fields (RFC 4180). */
function parseCsv(text) {
  const rows = [];
  let row = [];
  let field = "";
  let quoted = false;
  for (let i = 0; i < text.length; i++) {
    const ch = text[i];
    if (quoted) {
      if (ch === '"' && text[i + 1] === '"') (field += '"'), i++;
      else if (ch === '"') quoted = false;
      else field += ch;
    } else if (ch === '"') quoted = true;
    else if (ch === ",") row.push(field), (field = "");
    else if (ch === "\n") row.push(field.replace(/\r$/, "")), rows.push(row), (row = []), (field = "");
    else field += ch;
  }
  return rows;
}

pageTest("export: each shown plot as a PNG equal to its canvas and as an SVG of its view model, the numbers as CSV matching the tiles", async ({ page, base }) => {
  await page.goto(base + "plain/two.html");
  const a = await openWidget(page, "#untempered");
  for (let i = 0; i < 3; i++) await a.locator('[data-action="step"]').click();
  const downloads = [];
  page.on("download", (d) => downloads.push(d));
  await a.locator('[data-action="export-png"]').click();
  for (let i = 0; i < 50 && downloads.length < 2; i++) await page.waitForTimeout(100);
  assert.deepEqual(downloads.map((d) => d.suggestedFilename()).sort(), ["tempering-ess.png", "tempering-map.png"]);
  for (const d of downloads) {
    const png = PNG.sync.read(await readFile(await d.path()));
    const name = d.suggestedFilename().replace(/^tempering-|\.png$/g, "");
    const canvas = a.locator(`canvas[data-export="${name}"]`);
    const p = await pixels(canvas);
    assert.equal(`${png.width}x${png.height}`, `${p.width}x${p.height}`, `${name}: PNG size`);
    let hash = 2166136261 >>> 0;
    for (let i = 0; i < png.data.length; i += 4) hash = Math.imul(hash ^ ((png.data[i] << 16) | (png.data[i + 1] << 8) | png.data[i + 2]), 16777619) >>> 0;
    assert.equal(hash, p.hash, `${name}: the PNG's pixels are not the canvas's`);
  }
  const [csvDownload] = await Promise.all([page.waitForEvent("download"), a.locator('[data-action="export-csv"]').click()]);
  assert.equal(csvDownload.suggestedFilename(), "tempering.csv");
  const rows = parseCsv(await readFile(await csvDownload.path(), "utf8"));
  assert.deepEqual(rows[0], ["section", "key", "label", "value", "shown"]);
  const tiles = await tileTexts(a);
  const byKey = new Map(rows.slice(1).map((r) => [`${r[0]}:${r[1]}`, r]));
  assert.equal(byKey.get("setting:kappa")[3], "1.00");
  for (const key of ["ess", "predicted", "spread", "tracking"]) {
    const row = byKey.get(`tile:${key}`);
    assert.ok(row, `no CSV row for the ${key} tile`);
    assert.equal(row[4], tiles[key], `${key}: CSV's shown text against the tile`);
  }
  // The full-precision numbers round to what the tiles show.
  assert.equal(`${(100 * Number(byKey.get("tile:ess")[3])).toFixed(1)}%`, tiles.ess);
  assert.equal(Number(byKey.get("tile:spread")[3]).toFixed(2), tiles.spread);
  assert.equal(`${byKey.get("tile:step")[3]} (${byKey.get("tile:kidnaps")[3]})`, tiles.step);
  // SVG: the same two plots, drawn by plotters' SVG backend from the lab's view model.
  const before = downloads.length;
  await a.locator('[data-action="export-svg"]').click();
  for (let i = 0; i < 50 && downloads.length < before + 2; i++) await page.waitForTimeout(100);
  const svgs = downloads.slice(before);
  assert.deepEqual(svgs.map((d) => d.suggestedFilename()).sort(), ["tempering-ess.svg", "tempering-map.svg"]);
  const snap = await a.evaluate((w) => w.handle.snapshot());
  const steps = Number(snap.step);
  assert.equal(steps, 3);
  for (const d of svgs) {
    const svg = await readSvg(a, d, `host-svg-${d.suggestedFilename().replace(/\.svg$/, "")}.png`);
    if (svg.name === "map") {
      // A dot per particle of the view model, and the robot's.
      assert.equal(svg.circles, snap.n_particles + 1, "map: particles drawn");
      assert.ok(svg.texts.some((t) => t.startsWith(`step ${steps}:`)), `map: title ${JSON.stringify(svg.texts)}`);
    } else {
      // The observed and the predicted ESS, a point per step taken; the caption and the axis.
      assert.equal(svg.polylines.filter((n) => n === steps).length, 2, `ess: polylines ${JSON.stringify(svg.polylines)}`);
      assert.ok(svg.texts.includes("ESS / M: observed vs exp(-k^2 s^2)"), `ess: texts ${JSON.stringify(svg.texts)}`);
      assert.ok(svg.texts.includes("step"), "ess: the x axis's description");
    }
    console.log(`svg ${d.suggestedFilename()}: ${svg.width}x${svg.height} CSS px over ${svg.viewBox}, ${svg.polylines.length} polylines, ${svg.circles} circles, ${svg.texts.length} texts`);
  }
  // The Clinic's CSV: six tiles and the settings.
  await page.goto(base + "plain/index.html");
  const c = await openWidget(page, "inloop-clinic");
  await clinicIdle(c);
  // Its SVGs: the reliability curve under the ECE the tile shows, a point per bin.
  const cdl = [];
  page.on("download", (d) => cdl.push(d));
  await c.locator('[data-action="export-svg"]').click();
  for (let i = 0; i < 50 && cdl.length < 2; i++) await page.waitForTimeout(100);
  assert.deepEqual(cdl.map((d) => d.suggestedFilename()).sort(), ["clinic-after.svg", "clinic-reliability.svg"]);
  const rel = await readSvg(c, cdl.find((d) => d.suggestedFilename() === "clinic-reliability.svg"), "host-svg-clinic-reliability.png");
  const ece = (await tileTexts(c)).ece;
  assert.ok(rel.texts.includes(`reliability (ECE ${ece})`), `reliability: caption against the ECE tile ${ece}: ${JSON.stringify(rel.texts)}`);
  const after = await readSvg(c, cdl.find((d) => d.suggestedFilename() === "clinic-after.svg"), "host-svg-clinic-after.png");
  assert.ok(after.texts.includes("after weighting by one scan"), "after: the map's title");
  // The dots drawn are the particles heavy enough to see (each cloud's heaviest at least).
  assert.ok(after.circles > 0, "after: no particle dots");
  const [cd] = await Promise.all([page.waitForEvent("download"), c.locator('[data-action="export-csv"]').click()]);
  const crows = parseCsv(await readFile(await cd.path(), "utf8"));
  const ctiles = await tileTexts(c);
  const cby = new Map(crows.slice(1).map((r) => [`${r[0]}:${r[1]}`, r]));
  assert.equal(cby.get("tile:ece")[4], ctiles.ece);
  assert.equal(Number(cby.get("tile:ece")[3]).toFixed(4), ctiles.ece);
  assert.equal(`${Number(cby.get("tile:sigma")[3]).toFixed(3)} m`, ctiles.sigma);
  assert.equal(cby.get("setting:sigma")[3], "0.05");
});

// ------------------------------------------------------------------ fallback, print, loading

pageTest(
  "without scripts the author's image and caption show",
  async ({ page, base }) => {
    await page.goto(base + "plain/index.html");
    const img = page.locator("inloop-clinic figure img");
    await img.waitFor();
    assert.equal(await img.evaluate((i) => i.complete && i.naturalWidth > 0), true, "the fallback image did not load");
    const box = await img.boundingBox();
    assert.ok(box && box.width > 100 && box.height > 50, `image box ${JSON.stringify(box)}`);
    assert.match(await page.locator("inloop-clinic figcaption").textContent(), /σ_hit = 5 cm/);
    await page.screenshot({ path: join(shotDir, "host-noscript.png") });
  },
  { context: { javaScriptEnabled: false } },
);

pageTest("the fallback shows until the widget starts, then the widget replaces it", async ({ page, base }) => {
  // Hold the wasm back: the widget is built but cannot start.
  let release;
  const held = new Promise((r) => (release = r));
  await page.route("**/*.wasm", async (route) => {
    await held;
    await route.continue();
  });
  await page.goto(base + "plain/index.html");
  const w = page.locator("inloop-clinic");
  await w.locator(".inloop-fallback").waitFor();
  await page.waitForFunction(() => document.querySelector("inloop-clinic input[type=range]"));
  assert.equal(await w.locator(".inloop-fallback img").isVisible(), true, "the image is hidden before the start");
  assert.equal(await w.locator('input[type="range"]').isVisible(), false, "the unstarted controls show beside the image");
  release();
  await openWidget(page, "inloop-clinic");
  assert.equal(await w.locator(".inloop-fallback").isVisible(), false);
  assert.equal(await w.locator('input[type="range"]').isVisible(), true);
});

pageTest("print: the current plots print, the controls do not, an unstarted widget prints no blank canvas", async ({ page, base }) => {
  await page.goto(base + "plain/two.html");
  const a = await openWidget(page, "#untempered");
  const b = await openWidget(page, "#tempered");
  for (let i = 0; i < 5; i++) await b.locator('[data-action="step"]').click();
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.emulateMedia({ media: "print" });
  await page.evaluate(() => window.dispatchEvent(new Event("beforeprint")));
  await frames(page);
  assert.equal(await a.locator('[data-action="step"]').isVisible(), false, "buttons print");
  for (const w of [a, b]) for (const c of await w.locator("canvas").all()) await assertPainted(c, "a canvas in print");
  // The second lab's map is its state after five steps, not the one before.
  await page.screenshot({ path: join(shotDir, "host-print.png"), fullPage: true });
  await page.emulateMedia({ media: "screen" });
  // A widget that has not started prints no blank canvas (the text says what it is).
  await page.goto(base + "plain/lazy.html");
  await page.emulateMedia({ media: "print" });
  const trainer = page.locator("inloop-trainer");
  assert.equal(await trainer.getAttribute("data-ready"), null);
  assert.equal(await trainer.locator("canvas").first().isVisible(), false, "an unstarted widget prints a blank canvas");
  assert.equal(await trainer.locator(".live-summary").isVisible(), true);
});

/** Records when the first widget on the page got data-ready (performance.now(), ms). */
async function recordFirstReady(page) {
  await page.addInitScript(() => {
    new MutationObserver((records, observer) => {
      if (records.some((r) => r.target.dataset?.ready === "true")) {
        window.__firstReady = performance.now();
        observer.disconnect();
      }
    }).observe(document, { subtree: true, attributes: true, attributeFilter: ["data-ready"] });
  });
}

/** Bytes the page fetched (resource timing's transfer sizes), all and the wasm's. */
async function transferred(page) {
  return page.evaluate(() => {
    const entries = performance.getEntriesByType("resource");
    const nav = performance.getEntriesByType("navigation")[0];
    const sum = (f) => entries.filter(f).reduce((s, e) => s + (e.transferSize || e.encodedBodySize || 0), 0);
    return { wasm: sum((e) => e.name.endsWith(".wasm")), all: sum(() => true) + (nav?.transferSize ?? 0), requests: entries.length + 1 };
  });
}

pageTest(
  "lazy loading: the book's widgets start as they near the viewport, each module fetched once; time and bytes",
  async ({ page, base }) => {
    const wasm = countWasm(page);
    await recordFirstReady(page);
    await page.goto(base + "book/chapter_1.html");
    await openWidget(page, "inloop-clinic");
    const first = await page.evaluate(() => window.__firstReady);
    // The trainer is far below a 300 px viewport (under the whole Clinic): not started yet.
    const trainerTop = await page.locator("inloop-trainer").evaluate((w) => w.getBoundingClientRect().top);
    assert.ok(trainerTop > 300 + 300, `the trainer is only ${trainerTop} px down`);
    assert.equal(await page.locator("inloop-trainer").getAttribute("data-ready"), null, "the trainer started far below the viewport");
    await openWidget(page, "inloop-trainer");
    await openWidget(page, "inloop-tempering");
    for (const [path, n] of wasm) assert.equal(n, 1, `${path} fetched ${n} times`);
    const bytes = await transferred(page);
    console.log(
      `lazy loading (book chapter 1, three widgets): first widget interactive ${first.toFixed(0)} ms after navigation; ` +
        `transferred ${(bytes.all / 1024).toFixed(1)} KiB in ${bytes.requests} requests, of which wasm ${(bytes.wasm / 1024).toFixed(1)} KiB ` +
        `(${[...wasm.keys()].join(", ")}, each once)`,
    );
    assert.ok(bytes.wasm > 0, "no wasm bytes measured");
  },
  { context: { viewport: { width: 1100, height: 300 } } },
);

pageTest("lazy loading: a page whose only widget is far below the fold fetches no wasm until it is scrolled near", async ({ page, base }) => {
  const wasm = countWasm(page);
  await recordFirstReady(page);
  await page.goto(base + "plain/lazy.html");
  await page.waitForTimeout(500);
  assert.equal(wasm.size, 0, `wasm fetched before the widget neared the viewport: ${[...wasm.keys()]}`);
  assert.equal(await page.locator("inloop-trainer").getAttribute("data-ready"), null);
  const t0 = await page.evaluate(() => performance.now());
  await page.locator("inloop-trainer").scrollIntoViewIfNeeded();
  await openWidget(page, "inloop-trainer");
  const ready = await page.evaluate(() => window.__firstReady);
  assert.deepEqual([...wasm.entries()], [["/inloop/pkg/inloop_wasm_bg.wasm", 1]]);
  assertNoViolations(await axe(page, "plain/lazy.html"), "plain/lazy.html");
  const bytes = await transferred(page);
  console.log(
    `lazy loading (plain/lazy.html): the trainer interactive ${(ready - t0).toFixed(0)} ms after the scroll began; ` +
      `transferred ${(bytes.all / 1024).toFixed(1)} KiB, of which wasm ${(bytes.wasm / 1024).toFixed(1)} KiB`,
  );
});

// ------------------------------------------------------------------ the npm package

/** A consumer of the package in TypeScript: the tags, attributes as properties, the change event, an anywidget module. */
const TYPED_CONSUMER = `import { InloopClinic, claimTexts, type TemperingState, type InloopChangeEvent } from "inloop-widgets";

const clinic: InloopClinic | null = document.querySelector("inloop-clinic");
if (clinic) {
  clinic.sigmaHit = 0.1;
  clinic.panels = "reliability,ess";
  clinic.addEventListener("change", (e) => {
    const sigma: number = e.detail.sigma;
    const shown: string = e.detail.shown;
    console.log(sigma, shown);
  });
}
const lab = document.createElement("inloop-tempering");
const kappa: number | null = lab.kappa;
lab.paused = true;
lab.addEventListener("change", (e: InloopChangeEvent<TemperingState>) => console.log(e.detail.kappa, kappa));
const trainer = document.createElement("inloop-trainer");
trainer.epochsPerFrame = 20;
const n: Promise<number> = trainer.exportPng();
trainer.hash = "link";
const value = document.createElement("inloop-value");
value.claim = "cell_hand_tuned_ece";
document.addEventListener("inloop-claims", (e) => {
  const first = e.detail.claims[0];
  if (first) console.log(claimTexts(first, e.detail.seed).badge, first.distribution?.verdict);
});
console.log(n, value.seed);
`;

pageTest("npm package: npm pack in its own folder, installed offline into a scratch project, runs a page from node_modules", async ({ page }) => {
  const run = promisify(execFile);
  const scratch = await mkdtemp(join(tmpdir(), "inloop-pack-"));
  try {
    const { stdout } = await run("npm", ["pack", "--json", "--pack-destination", scratch], { cwd: PACKAGE, maxBuffer: 16 << 20 });
    const [packed] = JSON.parse(stdout);
    const files = packed.files.map((f) => f.path).sort();
    for (const f of [
      "package.json", "README.md", "index.d.ts", "inloop.mjs", "widgets.css",
      "elements/base.mjs", "elements/clinic.mjs", "elements/value.mjs", "lib/wasm.mjs", "lib/clinic-worker.mjs", "lib/grade-worker.mjs",
      "pkg/inloop_wasm.js", "pkg/inloop_wasm_bg.wasm", "pkg-clinic/inloop_wasm_bg.wasm", "pkg-grade/inloop_wasm_bg.wasm",
    ]) assert.ok(files.includes(f), `the tarball lacks ${f}`);
    // Only what a page fetches: no anywidget modules (notebooks have the Python package),
    // no notebook-bundle stand-in, no build-time data, no file of the repository's.
    const extra = files.filter((f) => /^anywidget\/|assets-inline|book-data|prepack|\.tgz$/.test(f));
    assert.deepEqual(extra, [], "files a page never fetches");
    console.log(`npm pack: ${packed.filename}, ${packed.entryCount} files, ${(packed.size / 1024).toFixed(1)} KiB packed, ${(packed.unpackedSize / 1024).toFixed(1)} KiB unpacked`);
    await writeFile(join(scratch, "package.json"), JSON.stringify({ name: "scratch", private: true, type: "module" }));
    await run("npm", ["install", `./${packed.filename}`, "--offline", "--no-audit", "--no-fund"], { cwd: scratch });
    const installed = JSON.parse(await readFile(join(scratch, "node_modules", "inloop-widgets", "package.json"), "utf8"));
    assert.equal(installed.exports["."].default, "./inloop.mjs");
    // Node resolves the exports map as a bundler would.
    const { stdout: resolved } = await run("node", ["--input-type=module", "-e", 'console.log(import.meta.resolve("inloop-widgets"), import.meta.resolve("inloop-widgets/elements/value.mjs"), import.meta.resolve("inloop-widgets/widgets.css"))'], { cwd: scratch });
    assert.match(resolved, /node_modules\/inloop-widgets\/inloop\.mjs .*elements\/value\.mjs .*widgets\.css/);
    // The declarations type a consumer's code (strict), and reject a wrong type.
    await writeFile(join(scratch, "check.ts"), TYPED_CONSUMER);
    const tsc = join(here, "node_modules", ".bin", "tsc");
    const flags = ["--noEmit", "--strict", "--target", "es2022", "--module", "nodenext", "--moduleResolution", "nodenext", "--lib", "es2022,dom", "check.ts"];
    const typed = await run(tsc, flags, { cwd: scratch }).then(() => "", (e) => `${e.stdout}${e.stderr}`);
    assert.equal(typed, "", `tsc on a consumer of the package:\n${typed}`);
    await writeFile(join(scratch, "wrong.ts"), 'import "inloop-widgets";\nconst t = document.createElement("inloop-tempering");\nt.kappa = "fast";\n');
    const wrong = await run(tsc, [...flags.slice(0, -1), "wrong.ts"], { cwd: scratch }).then(() => "", (e) => `${e.stdout}`);
    assert.match(wrong, /wrong\.ts.*Type 'string' is not assignable to type 'number'/s, `tsc accepted a string κ: ${wrong}`);
    console.log(`tsc ${(await run(tsc, ["--version"])).stdout.trim()}: the consumer type-checks, a string κ is rejected`);
    await writeFile(
      join(scratch, "index.html"),
      `<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>inloop-widgets from npm</title>
<script type="module" src="node_modules/inloop-widgets/inloop.mjs"></script></head>
<body><main><h1>From the package</h1><inloop-tempering kappa="0.5" paused></inloop-tempering></main></body></html>
`,
    );
    const { server, url } = await startServer({ root: scratch });
    try {
      await page.goto(url + "index.html");
      const w = await openWidget(page, "inloop-tempering");
      await temperingFollows(w, Math.log10(2));
      await assertPainted(w.locator('canvas[data-export="map"]'), "the package's map");
      assertNoViolations(await axe(page, "the scratch project's page"), "package page");
    } finally {
      server.close();
    }
  } finally {
    await rm(scratch, { recursive: true, force: true });
  }
});
