// New seeds in every widget, and what the Clinic shows on one: the seed is drawn from the
// browser's entropy (rand over getrandom in wasm), goes into the URL hash, and a reload of
// that URL reproduces the same tiles; the Clinic reruns in its worker without one long
// task on the page's thread, and its claims panel, its table's intervals and Exercise 5's
// marks equal the native clinic example's JSON for the same seed.

import assert from "node:assert/strict";
import { join } from "node:path";
import {
  canvasHashes,
  clinicSettled,
  loadClinicJson,
  nativeClinicJson,
  openWidget,
  pageHash,
  pageTest,
  shotDir,
  tileTexts,
} from "./harness.mjs";

/** index.html, the Clinic started and every stage of its run done. */
async function openClinic(page, base) {
  await page.goto(base + "index.html");
  return clinicDone(page);
}

/** The page's Clinic, once started and every stage of its run done. */
async function clinicDone(page) {
  const w = await openWidget(page, "inloop-clinic");
  await page.waitForSelector('inloop-clinic[data-intervals="true"]', { timeout: 120000 });
  await clinicSettled(page);
  return w;
}

/** The seed `ns.seed` of the page's hash (a number), or null. */
async function hashSeed(page, ns) {
  const m = (await pageHash(page)).match(new RegExp(`(?:^#|&)${ns}\\.seed=(\\d+)`));
  return m ? Number(m[1]) : null;
}

/** Clicks the widget's New seed button; returns the seed it put in the hash. */
async function newSeed(page, w, ns) {
  const before = await hashSeed(page, ns);
  await w.locator('[data-action="new-seed"]').click();
  await page.waitForFunction(
    ([ns, before]) => {
      const m = location.hash.match(new RegExp(`(?:^#|&)${ns}\\.seed=(\\d+)`));
      return m && Number(m[1]) !== before;
    },
    [ns, before],
    { timeout: 10000 },
  );
  const seed = await hashSeed(page, ns);
  assert.ok(Number.isInteger(seed) && seed >= 0 && seed < 2 ** 32, `drawn seed ${seed}`);
  assert.equal(await w.locator("output.seed").getAttribute("data-seed"), String(seed), "the seed shown is not the seed in the hash");
  return seed;
}

/** The table's main figures, row by row. */
async function tableFigures(w) {
  return w.locator("tbody tr").evaluateAll((rows) =>
    rows.map((tr) => [tr.dataset.row, ...[...tr.querySelectorAll("td .v")].map((v) => v.textContent)]),
  );
}

/** The claims panel as [{ id, pass, ours, text, kind, verdict }]. */
async function panelClaims(w) {
  return w.locator(".claims-list li").evaluateAll((items) =>
    items.map((li) => ({
      id: li.dataset.claim,
      pass: li.dataset.pass === "true",
      ours: Number(li.dataset.ours),
      text: li.textContent,
      kind: li.dataset.kind,
      verdict: li.dataset.verdict,
    })),
  );
}

pageTest("clinic new seed: hash updated, no long task while it reruns, a reload reproduces the tiles", async ({ page, base }) => {
  const w = await openClinic(page, base);
  const bookTiles = await tileTexts(w);
  // Long tasks (> 50 ms) on the page's thread from here on.
  const t0 = await page.evaluate(() => {
    window.__longTasks = [];
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) window.__longTasks.push({ start: e.startTime, duration: e.duration });
    }).observe({ type: "longtask" });
    return performance.now();
  });
  const seed = await newSeed(page, w, "clinic");
  await page.waitForFunction(
    (seed) => {
      const w = document.querySelector("inloop-clinic");
      return w.dataset.intervals === "true" && w.querySelector(".run-text").textContent.includes(`Seed ${seed}: done`);
    },
    seed,
    { timeout: 120000 },
  );
  await clinicSettled(page);
  const elapsed = (await page.evaluate(() => performance.now())) - t0;
  const long = (await page.evaluate(() => window.__longTasks)).filter((e) => e.start >= t0);
  console.log(
    `clinic new seed ${seed}: whole rerun ${elapsed.toFixed(0)} ms in the worker; long tasks on the page's thread: ` +
      (long.length ? long.map((e) => `${e.duration.toFixed(0)} ms`).join(", ") : "none"),
  );
  assert.equal(long.length, 0, `long tasks during the rerun: ${JSON.stringify(long)}`);
  const tiles = await tileTexts(w);
  assert.notDeepEqual(tiles, bookTiles, "the tiles did not change with the seed");
  const table = await tableFigures(w);
  const px = await canvasHashes(w);
  const claims = await panelClaims(w);
  assert.ok(claims.length > 0, "no claims on the new seed");
  await w.screenshot({ path: join(shotDir, "clinic-new-seed.png") });

  await page.reload();
  const w2 = await clinicDone(page);
  assert.equal(await hashSeed(page, "clinic"), seed, "the reload lost the seed");
  assert.equal(await w2.locator("output.seed").getAttribute("data-seed"), String(seed));
  assert.deepEqual(await tileTexts(w2), tiles, "a reload of the link shows other tiles");
  assert.deepEqual(await tableFigures(w2), table, "a reload of the link shows another table");
  assert.deepEqual(await canvasHashes(w2), px, "a reload of the link draws other pixels");
  assert.deepEqual(await panelClaims(w2), claims, "a reload of the link shows other claims");
});

pageTest("clinic claims panel, table and intervals equal the native example's JSON on a new seed", async ({ page, base }) => {
  const w = await openClinic(page, base);
  const seed = await newSeed(page, w, "clinic");
  await page.waitForFunction(
    (seed) => document.querySelector("inloop-clinic .run-text").textContent.includes(`Seed ${seed}: done`),
    seed,
    { timeout: 120000 },
  );
  await clinicSettled(page);
  const json = await nativeClinicJson(seed);
  assert.equal(json.book_run.seed, seed);
  const want = json.book_run.claims;
  const got = await panelClaims(w);
  assert.deepEqual(got.map((c) => c.id), want.map((c) => c.id), "the panel's claims are not the register's, in its order");
  for (const [i, c] of want.entries()) {
    const g = got[i];
    assert.equal(g.pass, c.pass, `claim ${c.id}: panel ${g.pass ? "PASS" : "FAIL"}, example ${c.pass ? "PASS" : "FAIL"}`);
    assert.ok(c.ours === null ? Number.isNaN(g.ours) : g.ours === c.ours, `claim ${c.id}: panel ${g.ours}, example ${c.ours}`);
    const where = c.line ? `line ${c.line}` : "the project's claim";
    assert.ok(g.text.includes(c.text) && g.text.includes(where) && g.text.includes(c.book), `claim ${c.id} text: ${g.text}`);
    // The verdict shown is the baked one over the distribution seeds, whatever the seed.
    assert.equal(g.kind, c.kind, `claim ${c.id}: kind`);
    assert.equal(g.verdict, c.distribution ? c.distribution.verdict : "", `claim ${c.id}: verdict`);
  }
  const counted = want.filter((c) => c.kind === "chapter" && c.distribution);
  const tally = (v) => counted.filter((c) => c.distribution.verdict === v).length;
  assert.match(
    await w.locator("details.claims summary").textContent(),
    new RegExp(`${tally("holds")} hold, ${tally("fails")} fail, ${tally("unsettled")} unsettled; seed ${seed} is one draw`),
  );
  // The table's figures and their bootstrap intervals on this seed.
  const rows = json.book_run.rows;
  const boot = new Map(json.book_bootstrap.map((b) => [b.id, b.bootstrap]));
  for (const r of rows) {
    const tr = w.locator(`tbody tr[data-row="${r.id}"]`);
    const v = await tr.locator("td .v").allTextContents();
    assert.deepEqual(
      v,
      [
        `${r.claimed_sigma_hit.toFixed(3)} m`,
        r.nll.toFixed(3),
        r.ece.toFixed(4),
        r.pit_chi2.toFixed(0),
        `${r.ess_percent.toFixed(2)}%`,
        `${r.posterior_error.toFixed(3)} m`,
      ],
      `row ${r.id}`,
    );
    const b = boot.get(r.id);
    const u = await tr.locator("td .u").allTextContents();
    for (const [key, digits] of [["nll", 3], ["ece", 4], ["pit_chi2", 0]]) {
      const text = `[${b[key][0].toFixed(digits)}, ${b[key][1].toFixed(digits)}]`;
      assert.ok(u.includes(text), `row ${r.id}: ${key} interval ${text} not among ${u}`);
    }
  }
  await w.locator("details.claims summary").click();
  await w.locator("details.claims").screenshot({ path: join(shotDir, "clinic-claims.png") });
});

pageTest("clinic Exercise 5: marks on the slider and tiles at the widths the native JSON gives", async ({ page, base }) => {
  const json = (await loadClinicJson()) ?? (await nativeClinicJson(25));
  const run = json.book_run;
  const nllRow = run.rows.find((r) => r.id === "best_nll_width");
  const nllWidth = nllRow.claimed_sigma_hit;
  const eceWidth = run.em.initial.sigma_hit * run.temperature.best_ece_width.scale;
  const w = await openClinic(page, base);
  const mark = async (key) => Number(await w.locator(`.markers [data-marker="${key}"]`).getAttribute("data-sigma"));
  assert.equal(await mark("nll"), nllWidth, "the NLL-optimal mark is not the width-only row's width");
  assert.equal(await mark("ece"), eceWidth, "the ECE-optimal mark is not the lab's best_ece_width");
  const tile = (key) => w.locator(`[data-tile="${key}"]`).textContent();
  assert.equal(await tile("nll-sigma"), `${nllWidth.toFixed(3)} m`);
  assert.equal(await tile("ece-sigma"), `${eceWidth.toFixed(3)} m`);
  assert.equal(await tile("nll-ess"), `${nllRow.ess_percent.toFixed(2)}%`);
  assert.equal(await tile("nll-error"), `${nllRow.posterior_error.toFixed(3)} m`);
  assert.equal(await tile("nll-nll"), nllRow.nll.toFixed(3));
  assert.equal(await tile("nll-ece"), nllRow.ece.toFixed(4));
  // The register's Exercise 5 claim reads the same two widths.
  const differ = run.claims.find((c) => c.id === "ex5_optima_differ");
  assert.equal(differ.ours, Math.abs(eceWidth - nllWidth));
  // Each mark's tiles are what the widget shows at that width.
  const eceTiles = [await tile("ece-ess"), await tile("ece-error"), await tile("ece-nll"), await tile("ece-ece")];
  await w.locator('[data-show-optimum="ece"]').click();
  await clinicSettled(page);
  const t = await tileTexts(w);
  assert.deepEqual([t.ess, t.error, t.nll, t.ece], eceTiles, "the ECE-optimal tiles differ from the width shown");
  assert.equal(t.sigma, `${eceWidth.toFixed(3)} m`);
  await w.locator(".optima").screenshot({ path: join(shotDir, "clinic-ex5.png") });
});

pageTest(
  "clinic spread over the robustness seeds equals the example's standard deviations",
  async ({ page, base }) => {
    const json = await loadClinicJson();
    assert.ok(json, "no clinic JSON to compare with (set CLINIC_JSON)");
    const w = await openClinic(page, base);
    const t0 = Date.now();
    await w.locator('[data-action="spread"]').click();
    await page.waitForSelector('inloop-clinic[data-spread="true"]', { timeout: 600000 });
    console.log(`clinic spread over ${json.book_seeds.count} seeds: ${((Date.now() - t0) / 1000).toFixed(1)} s in a second worker`);
    const digits = { sigma_hit: 3, nll: 3, ece: 4, pit_chi2: 0, ess_percent: 2, posterior_error: 3 };
    const units = { sigma_hit: " m", ess_percent: "%", posterior_error: " m" };
    for (const r of json.book_seeds.rows) {
      const u = await w.locator(`tbody tr[data-row="${r.id}"] td .u`).allTextContents();
      for (const [key, d] of Object.entries(digits)) {
        const text = `±${r[key].sd.toFixed(d)}${units[key] ?? ""}`;
        assert.ok(u.includes(text), `row ${r.id}: ${key} ${text} not among ${u}`);
      }
    }
  },
  { timeout: 900000 },
);

for (const [tag, ns, steps] of [
  ["inloop-tempering", "tempering", 5],
  ["inloop-trainer", "trainer", 2],
]) {
  pageTest(`${ns} new seed: in the hash, another run, and a reload reproduces it`, async ({ page, base }) => {
    await page.goto(base + "index.html");
    let w = await openWidget(page, tag);
    const stepBtn = () => w.locator('[data-action="step"]');
    const run = async () => {
      await w.locator('[data-action="restart"]').click();
      for (let i = 0; i < steps; i++) await stepBtn().click();
      return tileTexts(w);
    };
    const before = await run();
    const seed = await newSeed(page, w, ns);
    const after = await run();
    assert.notDeepEqual(after, before, `${ns}: the tiles did not change with the seed`);
    const px = await canvasHashes(w);
    await page.reload();
    w = await openWidget(page, tag);
    assert.equal(await hashSeed(page, ns), seed);
    assert.equal(await w.locator("output.seed").getAttribute("data-seed"), String(seed));
    assert.deepEqual(await run(), after, `${ns}: a reload of the link runs differently`);
    assert.deepEqual(await canvasHashes(w), px, `${ns}: a reload of the link draws other pixels`);
  });
}
