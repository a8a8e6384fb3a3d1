// <inloop-clinic>: it renders, its slider reacts by keyboard and by value, every row
// button shows that row of the native clinic example's JSON (CLINIC_JSON), weights files
// load and damaged ones are refused, and Copy link / Reset / a hash preset work. Its
// state lives in a Web Worker, so every check waits for the worker's answer
// (clinicSettled) before reading tiles. New seeds, the claims panel, Exercise 5 and the
// table's uncertainty are in clinic-seed.test.mjs.

import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { join } from "node:path";
import {
  assertPainted,
  canvasHashes,
  clinicSettled,
  copyLink,
  loadClinicJson,
  openWidget,
  pageHash,
  pageTest,
  pressKeys,
  setRange,
  shotDir,
  tileTexts,
} from "./harness.mjs";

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

/** index.html (with `hash`), the clinic started and its table filled. */
async function openClinic(page, base, hash = "") {
  await page.goto(base + "index.html" + hash);
  const w = await openWidget(page, "inloop-clinic");
  await page.waitForSelector('inloop-clinic[data-table="true"]', { timeout: 60000 });
  await clinicSettled(page);
  return { w, sigma: w.locator('input[type="range"]'), sigmaOut: w.locator(".slider output") };
}

/** Sets the slider (by value, as a script would) and waits for the worker's answer. */
async function setSigma(page, input, cm) {
  await setRange(input, cm);
  await clinicSettled(page);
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
  for (const [k, v] of Object.entries(want)) assert.equal(t[k], v, `${what} ${k}: page ${t[k]}, example ${v}`);
  return want;
}

async function bookRows() {
  const json = await loadClinicJson();
  return json ? json.book_run.rows : [];
}

pageTest("clinic renders reliability, PIT and the cloud maps before and after, and fills the table", async ({ page, base }) => {
  const { w } = await openClinic(page, base);
  const canvases = w.locator("canvas");
  assert.equal(await canvases.count(), 4, "expected 4 canvases");
  for (let i = 0; i < 4; i++) await assertPainted(canvases.nth(i), `clinic canvas ${i}`);
  assert.equal(await w.locator("tbody tr").count(), CLINIC_IDS.length, `the table does not have ${CLINIC_IDS.length} rows`);
  assert.match(await canvases.nth(1).getAttribute("aria-label"), /chi-squared \d/, "PIT aria-label without chi2");
  await w.screenshot({ path: join(shotDir, "clinic.png") });
});

pageTest("clinic sigma slider by keyboard changes output, hash, tiles and pixels", async ({ page, base }) => {
  const { w, sigma, sigmaOut } = await openClinic(page, base);
  const t0 = await tileTexts(w);
  const p0 = await canvasHashes(w);
  await pressKeys(page, sigma, "ArrowRight", 4);
  await clinicSettled(page);
  assert.equal(await sigmaOut.textContent(), "7.0 cm", `output ${await sigmaOut.textContent()}`);
  assert.ok((await pageHash(page)).includes("clinic.sigma=0.070"), "sigma not in the hash");
  assert.notDeepEqual(await tileTexts(w), t0, "tiles unchanged by the keyboard");
  assert.notDeepEqual(await canvasHashes(w), p0, "pixels unchanged by the keyboard");
});

pageTest("clinic sigma slider by value changes tiles and pixels", async ({ page, base }) => {
  const { w, sigma, sigmaOut } = await openClinic(page, base);
  await setSigma(page, sigma, 7);
  const t0 = await tileTexts(w);
  const p0 = await canvasHashes(w);
  await setSigma(page, sigma, 11);
  assert.equal(await sigmaOut.textContent(), "11.0 cm", `output ${await sigmaOut.textContent()}`);
  const t1 = await tileTexts(w);
  assert.equal(t1.sigma, "0.110 m", `sigma tile ${t1.sigma}`);
  assert.notDeepEqual(t1, t0, "tiles unchanged");
  assert.notDeepEqual(await canvasHashes(w), p0, "pixels unchanged");
  assert.ok(parseFloat(t1.ece) < parseFloat(t0.ece), `ECE did not drop from 7 cm to 11 cm: ${t0.ece} -> ${t1.ece}`);
});

for (const id of CLINIC_IDS) {
  pageTest(`clinic row ${id}: tiles and table equal the clinic example's JSON`, async ({ page, base }) => {
    assert.ok(await loadClinicJson(), "no clinic JSON to compare with (set CLINIC_JSON)");
    const row = (await bookRows()).find((r) => r.id === id);
    assert.ok(row, `row ${id} missing from the JSON`);
    const { w } = await openClinic(page, base);
    const button = w.locator(`button[data-row="${id}"]`);
    await button.click();
    await clinicSettled(page);
    assert.equal(await button.getAttribute("aria-pressed"), "true", "row button not pressed");
    const want = await expectTiles(w, row, id);
    const cells = await w.locator(`tbody tr[data-row="${id}"] td .v`).allTextContents();
    const wantCells = [want.sigma, want.nll, want.ece, row.pit_chi2.toFixed(0), want.ess, want.error];
    assert.deepEqual(cells, wantCells, `table row ${id}: ${cells} vs ${wantCells}`);
    assert.ok((await pageHash(page)).includes(`clinic.row=${id}`), "row not in the hash");
  });
}

pageTest("clinic downloads the baked weights and loads them back; a damaged file is refused", async ({ page, base }) => {
  const rows = await bookRows();
  const { w } = await openClinic(page, base);
  const [download] = await Promise.all([
    page.waitForEvent("download"),
    w.locator('button[data-weights="download"]').click(),
  ]);
  const text = await readFile(await download.path(), "utf8");
  const weights = JSON.parse(text);
  assert.ok(weights.format === "inloop-beamnet-v1" && weights.params.length === 8 * weights.hidden + 5, "downloaded file shape");
  const input = w.locator('input[data-weights="file"]');
  await input.setInputFiles({ name: "baked.json", mimeType: "application/json", buffer: Buffer.from(text) });
  await page.waitForSelector('inloop-clinic[data-weights="baked.json"]', { timeout: 10000 });
  // The file carries the trainer's temperature: it is the "learned MLP + temperature" row.
  const row = rows.find((r) => r.id === "learned_temperature");
  assert.ok(row, "learned_temperature missing from the JSON");
  await expectTiles(w, row, "loaded weights");
  const before = await tileTexts(w);
  const damaged = { ...weights, params: weights.params.map((p, i) => (i === 7 ? p + 1e-9 : p)) };
  await input.setInputFiles({ name: "damaged.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(damaged)) });
  const box = w.locator(".widget-error");
  await box.waitFor({ state: "visible", timeout: 10000 });
  assert.match(await box.textContent(), /checksum/, `error box says: ${await box.textContent()}`);
  assert.deepEqual(await tileTexts(w), before, "a refused file changed the tiles");
  await input.setInputFiles({ name: "junk.json", mimeType: "application/json", buffer: Buffer.from("{not json") });
  await page.waitForFunction(() => /not JSON/.test(document.querySelector("inloop-clinic .widget-error")?.textContent || ""));
  await w.locator('button[data-row="hand_tuned"]').click();
  await clinicSettled(page);
  assert.ok(await box.isHidden(), "the error box did not clear after a good action");
});

pageTest("clinic Copy link and Reset; a hash preset is applied on load", async ({ page, base }) => {
  const { w, sigma, sigmaOut } = await openClinic(page, base);
  await setSigma(page, sigma, 20);
  const link = await copyLink(w);
  assert.match(link, /clinic\.sigma=0\.200/, `link lacks sigma: ${link}`);
  await w.locator('[data-action="reset-settings"]').click();
  await clinicSettled(page);
  assert.equal(await sigmaOut.textContent(), "5.0 cm", `after Reset: ${await sigmaOut.textContent()}`);
  assert.equal((await tileTexts(w)).sigma, "0.050 m", "tiles not back at 5 cm");
  // Only the hash changes: goto is a same-document navigation, the reload loads the page anew.
  await page.goto(base + "index.html#clinic.sigma=0.11");
  await page.reload();
  const w2 = await openWidget(page, "inloop-clinic");
  await clinicSettled(page);
  assert.equal(await w2.locator(".slider output").textContent(), "11.0 cm", "sigma preset from hash not applied");
  assert.equal((await tileTexts(w2)).sigma, "0.110 m", "tiles not computed at the hash preset");
});
