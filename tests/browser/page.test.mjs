// The page as a whole: dark mode, error isolation between widgets, HiDPI backing stores
// and autoplay, the timing page (its numbers printed, not judged), and a page with all
// three widgets running that logs no console error and sends no request off 127.0.0.1
// (every other test checks its own page for both as well).

import assert from "node:assert/strict";
import { join } from "node:path";
import {
  assertNoConsoleError,
  assertNoOffOrigin,
  assertPainted,
  canvasHashes,
  openWidget,
  pageTest,
  shotDir,
} from "./harness.mjs";

const TAGS = ["inloop-clinic", "inloop-tempering", "inloop-trainer"];

/** index.html with all three widgets started and the clinic's table filled. */
async function openAll(page, base) {
  await page.goto(base + "index.html");
  for (const tag of TAGS) await openWidget(page, tag);
  await page.waitForSelector('inloop-clinic[data-table="true"]', { timeout: 60000 });
}

pageTest("dark mode repaints the canvases", async ({ page, base }) => {
  await page.goto(base + "index.html");
  const t = await openWidget(page, "inloop-trainer");
  for (let i = 0; i < 10; i++) await t.locator('[data-action="step"]').click();
  await t.screenshot({ path: join(shotDir, "trainer.png") });
  const light = await canvasHashes(t);
  await page.emulateMedia({ colorScheme: "dark" });
  await page.waitForTimeout(200);
  const dark = await canvasHashes(t);
  assert.notDeepEqual(light, dark, "canvases unchanged in dark mode");
  await t.screenshot({ path: join(shotDir, "trainer-dark.png") });
});

pageTest("a widget with bad input shows its own error and the others keep running", async ({ page, base }) => {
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
  assert.match(msg, /particles = 3/, `error message: ${msg}`);
  const t = await openWidget(page, "inloop-trainer");
  await t.locator('[data-action="step"]').click();
  assert.equal(await t.locator('[data-tile="epoch"]').textContent(), "200", "the trainer stopped working");
});

pageTest(
  "HiDPI backing stores and autoplay without reduced motion",
  async ({ page, base }) => {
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
      assert.ok(bw === Math.round(cw * 2) && bh === Math.round(ch * 2), `backing ${bw}x${bh} for css ${cw}x${ch} at dpr 2`);
    }
    await w.locator('[data-action="play"]').click(); // pause
    await page.setViewportSize({ width: 700, height: 800 });
    await page.waitForTimeout(300);
    const after = await w.locator("canvas").first().evaluate((c) => [c.width, c.clientWidth]);
    assert.equal(after[0], Math.round(after[1] * 2), `after resize: backing ${after[0]} for css ${after[1]}`);
    await assertPainted(w.locator("canvas").first(), "trainer canvas after resize");
    // Where autoplay stopped depends on the frame rate: Restart and one Step make the
    // screenshot the same on every run.
    await w.locator('[data-action="restart"]').click();
    await w.locator('[data-action="step"]').click();
    await w.screenshot({ path: join(shotDir, "trainer-hidpi.png") });
  },
  { context: { viewport: { width: 900, height: 800 }, deviceScaleFactor: 2, reducedMotion: "no-preference" } },
);

pageTest("timing page runs and reports (numbers printed, not asserted)", async ({ page, base }) => {
  await page.goto(base + "bench.html");
  await page.waitForFunction(() => document.body.dataset.done, null, { timeout: 120000 });
  const done = await page.evaluate(() => document.body.dataset.done);
  assert.equal(done, "true", `timing page failed: ${await page.locator("#results").textContent()}`);
  const r = await page.evaluate(() => window.benchResults);
  const f = (v) => v.toFixed(2);
  console.log(
    `timing: clinic slider move p95 ${f(r.clinic_slider_move.p95_ms)} ms (mean ${f(r.clinic_slider_move.mean_ms)}; ` +
      `compute p95 ${f(r.clinic_slider_compute_only.p95_ms)}, draw p95 ${f(r.clinic_slider_draw_only.p95_ms)}; target <= 5), ` +
      `tempering step (1000 particles) mean ${f(r.tempering_step_1000_particles.mean_ms)} ms, p95 ${f(r.tempering_step_1000_particles.p95_ms)} ms (target <= 0.5; 10,000 particles: ${f(r.tempering_step_10000_particles.mean_ms)} ms), ` +
      `trainer 12000 epochs ${f(r.trainer_12000_epochs_ms)} ms (target <= 1000); ` +
      `clinic scene build ${f(r.clinic_scene_build_ms)} ms, table ${f(r.clinic_table_ms)} ms`,
  );
});

pageTest("no console error on the page", async ({ page, base, watch }) => {
  await openAll(page, base);
  await page.screenshot({ path: join(shotDir, "page.png"), fullPage: true });
  for (const tag of ["inloop-tempering", "inloop-trainer"]) await page.locator(`${tag} [data-action="step"]`).click();
  await page.locator('inloop-clinic button[data-row="em"]').click();
  assertNoConsoleError(watch);
});

pageTest("no request left 127.0.0.1", async ({ page, base, watch }) => {
  await openAll(page, base);
  await page.goto(base + "bench.html");
  await page.waitForFunction(() => document.body.dataset.done, null, { timeout: 120000 });
  assertNoOffOrigin(watch);
});
