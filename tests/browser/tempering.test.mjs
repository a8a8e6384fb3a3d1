// <inloop-tempering>: it renders without autoplay under reduced motion, Step / Restart /
// Play / Pause do what they say, the kappa slider reacts by keyboard and by value, Copy
// link and Reset work, and a run through a kidnap fills in the recovery tile.

import assert from "node:assert/strict";
import { join } from "node:path";
import {
  assertPainted,
  canvasHashes,
  copyLink,
  openWidget,
  pageHash,
  pageTest,
  pressKeys,
  setRange,
  shotDir,
  tileTexts,
} from "./harness.mjs";

/** index.html with the lab started, and its controls. */
async function openLab(page, base) {
  await page.goto(base + "index.html");
  const w = await openWidget(page, "inloop-tempering");
  const stepBtn = w.locator('[data-action="step"]');
  const restart = w.locator('[data-action="restart"]');
  return {
    w,
    stepBtn,
    restart,
    kappa: w.locator('input[type="range"]'),
    kappaOut: w.locator(".slider output"),
    stepTile: async () => parseInt(await w.locator('[data-tile="step"]').textContent(), 10),
    /** Restart, then `n` Steps: the tiles and canvas checksums after them. */
    runFor: async (n) => {
      await restart.click();
      for (let i = 0; i < n; i++) await stepBtn.click();
      return { tiles: await tileTexts(w), px: await canvasHashes(w) };
    },
  };
}

pageTest("tempering renders its map and ESS plot; no autoplay under reduced motion", async ({ page, base }) => {
  const { w, stepBtn, stepTile } = await openLab(page, base);
  assert.equal(await stepTile(), 0, "a reduced-motion page must not autoplay");
  const canvases = w.locator("canvas");
  assert.equal(await canvases.count(), 2, "expected 2 canvases");
  await assertPainted(canvases.nth(0), "tempering map");
  await stepBtn.click();
  for (let i = 0; i < 2; i++) await assertPainted(canvases.nth(i), `tempering canvas ${i}`);
  assert.match(await canvases.nth(0).getAttribute("aria-label"), /\d/, "map aria-label without numbers");
});

pageTest("tempering Step advances one step and repaints; Restart returns to 0", async ({ page, base }) => {
  const { w, stepBtn, restart, stepTile, runFor } = await openLab(page, base);
  const a = await runFor(3);
  assert.equal(await stepTile(), 3, `step tile ${await stepTile()} after 3 steps`);
  await stepBtn.click();
  assert.equal(await stepTile(), 4, "Step did not advance");
  assert.notDeepEqual(await canvasHashes(w), a.px, "pixels unchanged by a step");
  await restart.click();
  assert.equal(await stepTile(), 0, "Restart did not return to step 0");
});

pageTest("tempering kappa slider by keyboard changes output, hash, tiles and pixels", async ({ page, base }) => {
  const { kappa, kappaOut, runFor } = await openLab(page, base);
  const base0 = await runFor(6);
  const out0 = await kappaOut.textContent();
  await pressKeys(page, kappa, "ArrowRight", 30);
  const out1 = await kappaOut.textContent();
  assert.ok(parseFloat(out1) > parseFloat(out0), `output ${out0} -> ${out1}`);
  assert.ok((await pageHash(page)).includes("tempering.kappa="), "kappa not in the hash");
  const moved = await runFor(6);
  assert.notDeepEqual(moved.tiles, base0.tiles, "tiles identical after a larger kappa");
  assert.notDeepEqual(moved.px, base0.px, "pixels identical after a larger kappa");
});

pageTest("tempering kappa slider by value changes tiles and pixels", async ({ page, base }) => {
  const { w, kappa, kappaOut, runFor } = await openLab(page, base);
  await setRange(kappa, 0);
  const base0 = await runFor(6);
  await setRange(kappa, 0.5);
  assert.equal(await kappaOut.textContent(), "3.16", `output ${await kappaOut.textContent()}`);
  const moved = await runFor(6);
  assert.notDeepEqual(moved.tiles, base0.tiles, "tiles identical at kappa 3");
  assert.notDeepEqual(moved.px, base0.px, "pixels identical at kappa 3");
  const s = await w.locator(".live-summary").textContent();
  assert.match(s, /κ = 3\.16/, `summary does not state kappa: ${s}`);
});

pageTest("tempering Play runs and Pause stops", async ({ page, base }) => {
  const { w, restart, stepTile } = await openLab(page, base);
  const play = w.locator('[data-action="play"]');
  await restart.click();
  await play.click();
  assert.equal(await play.getAttribute("aria-pressed"), "true", "aria-pressed not true while playing");
  await page.waitForFunction(() => parseInt(document.querySelector('inloop-tempering [data-tile="step"]').textContent, 10) >= 5, null, { timeout: 10000 });
  await play.click();
  const s1 = await stepTile();
  await page.waitForTimeout(300);
  assert.equal(await stepTile(), s1, "steps advanced while paused");
});

pageTest("tempering Copy link and Reset", async ({ page, base }) => {
  const { w, kappa, kappaOut, stepBtn, stepTile } = await openLab(page, base);
  await stepBtn.click();
  await setRange(kappa, Math.log10(2));
  const link = await copyLink(w);
  assert.match(link, /tempering\.kappa=2\.00/, `link lacks kappa: ${link}`);
  await w.locator('[data-action="reset-settings"]').click();
  assert.equal(await kappaOut.textContent(), "1.00", `kappa after Reset: ${await kappaOut.textContent()}`);
  assert.equal(await stepTile(), 0, "Reset did not restart the lab");
});

pageTest("tempering runs through a kidnap: the recovery tile fills in", async ({ page, base }) => {
  const { w, restart } = await openLab(page, base);
  await restart.click();
  // 230 steps, sliced as the page slices them: a call runs at most maxStepsPerCall().
  await w.evaluate((node) => {
    for (let left = 230; left > 0; ) {
      const n = Math.min(left, node.handle.maxStepsPerCall());
      node.handle.step(n);
      left -= n;
    }
  });
  await w.evaluate((node) => node.refresh());
  const t = await tileTexts(w);
  assert.match(t.step, /\(1\)/, `step tile ${t.step} shows no kidnap`);
  assert.notEqual(t.recovery, "no kidnap yet", `recovery tile: ${t.recovery}`);
  await w.screenshot({ path: join(shotDir, "tempering.png") });
});
