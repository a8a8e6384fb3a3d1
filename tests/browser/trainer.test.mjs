// <inloop-trainer>: it renders without autoplay under reduced motion, Step trains and
// Restart returns to the start, the learning-rate slider reacts by keyboard and by value,
// the cheat toggle switches the loss, Play / Pause, Copy link / Reset and a hash preset.

import assert from "node:assert/strict";
import {
  assertPainted,
  canvasHashes,
  copyLink,
  openWidget,
  pageHash,
  pageTest,
  pressKeys,
  setRange,
  tileTexts,
} from "./harness.mjs";

/** index.html (with `hash`) with the trainer started, and its controls. */
async function openTrainer(page, base, hash = "") {
  await page.goto(base + "index.html" + hash);
  const w = await openWidget(page, "inloop-trainer");
  const step = w.locator('[data-action="step"]');
  const restart = w.locator('[data-action="restart"]');
  return {
    w,
    step,
    restart,
    lr: w.locator('input[type="range"]'),
    lrOut: w.locator(".slider output"),
    epoch: async () => Number(await w.locator('[data-tile="epoch"]').textContent()),
    /** Restart, then one Step: the tiles and canvas checksums after it. */
    trainAndRead: async () => {
      await restart.click();
      await step.click();
      return { tiles: await tileTexts(w), px: await canvasHashes(w) };
    },
  };
}

pageTest("trainer renders three painted canvases with role=img and labels", async ({ page, base }) => {
  const { w, epoch } = await openTrainer(page, base);
  const canvases = w.locator("canvas");
  assert.equal(await canvases.count(), 3, "expected 3 canvases");
  for (let i = 0; i < 3; i++) {
    const c = canvases.nth(i);
    assert.equal(await c.getAttribute("role"), "img", "canvas without role=img");
    assert.match((await c.getAttribute("aria-label")) || "", /\d/, "aria-label without numbers");
    await assertPainted(c, `trainer canvas ${i}`);
  }
  assert.equal(await epoch(), 0, "a reduced-motion page must not autoplay");
});

pageTest("trainer Step trains: epoch grows, tiles and pixels change, coverage rises", async ({ page, base }) => {
  const { w, step, epoch } = await openTrainer(page, base);
  const before = await tileTexts(w);
  const px = await canvasHashes(w);
  for (let i = 0; i < 10; i++) await step.click();
  const after = await tileTexts(w);
  assert.equal(await epoch(), 2000, `epoch ${await epoch()} after ten steps of 200`);
  assert.ok(after.r !== before.r && after.q !== before.q, "r and q tiles did not move");
  assert.ok(parseFloat(after.coverage) > parseFloat(before.coverage), `coverage ${before.coverage} -> ${after.coverage}`);
  assert.notDeepEqual(await canvasHashes(w), px, "pixels did not change after training");
});

pageTest("trainer Restart returns to epoch 0 and the initial tiles", async ({ page, base }) => {
  const { w, step, restart, epoch } = await openTrainer(page, base);
  await step.click();
  await restart.click();
  assert.equal(await epoch(), 0, "epoch not 0 after Restart");
  const t = await tileTexts(w);
  assert.ok(t.r === "0.4000" && t.q === "0.0200", `initial r, q are ${t.r}, ${t.q}`);
});

pageTest("trainer learning-rate slider by keyboard changes output, hash, tiles and pixels", async ({ page, base }) => {
  const { lr, lrOut, trainAndRead } = await openTrainer(page, base);
  const base0 = await trainAndRead();
  const out0 = await lrOut.textContent();
  await pressKeys(page, lr, "ArrowRight", 40);
  const out1 = await lrOut.textContent();
  assert.ok(out1 !== out0 && parseFloat(out1) > parseFloat(out0), `output ${out0} -> ${out1}`);
  assert.ok((await pageHash(page)).includes("trainer.lr="), "lr not in the hash");
  const moved = await trainAndRead();
  assert.notDeepEqual(moved.tiles, base0.tiles, "tiles identical after a larger learning rate");
  assert.notDeepEqual(moved.px, base0.px, "pixels identical after a larger learning rate");
});

pageTest("trainer learning-rate slider by value changes tiles and pixels", async ({ page, base }) => {
  const { lr, lrOut, trainAndRead } = await openTrainer(page, base);
  const base0 = await trainAndRead();
  await setRange(lr, Math.log10(0.004));
  assert.equal(await lrOut.textContent(), "0.0040", `output ${await lrOut.textContent()}`);
  const moved = await trainAndRead();
  assert.notDeepEqual(moved.tiles, base0.tiles, "tiles identical after lr = 0.004");
  assert.notDeepEqual(moved.px, base0.px, "pixels identical after lr = 0.004");
});

pageTest("trainer cheat toggle switches to the state NLL and restarts", async ({ page, base }) => {
  const { w, lr, step, epoch } = await openTrainer(page, base);
  await setRange(lr, Math.log10(0.05));
  await step.click();
  const ev = await tileTexts(w);
  await w.locator('input[type="checkbox"]').check();
  assert.equal(await epoch(), 0, "toggling the loss did not restart");
  assert.match(await w.locator(".live-summary").textContent(), /state NLL/, "summary does not name the state NLL");
  const cheat = await tileTexts(w);
  assert.notEqual(cheat.loss, ev.loss, "loss tile unchanged by the cheat toggle");
  await step.click();
  assert.equal(await epoch(), 200, "cheat training did not step");
  await w.locator('input[type="checkbox"]').uncheck();
  assert.match(await w.locator(".live-summary").textContent(), /evidence/, "summary does not name the evidence");
});

pageTest("trainer Play runs and Pause stops, with aria-pressed", async ({ page, base }) => {
  const { w, epoch } = await openTrainer(page, base);
  const play = w.locator('[data-action="play"]');
  await play.click();
  assert.equal(await play.getAttribute("aria-pressed"), "true", "aria-pressed not true while playing");
  await page.waitForFunction(() => Number(document.querySelector('inloop-trainer [data-tile="epoch"]').textContent) >= 200, null, { timeout: 10000 });
  await play.click();
  assert.equal(await play.getAttribute("aria-pressed"), "false", "aria-pressed not false after Pause");
  const e1 = await epoch();
  await page.waitForTimeout(300);
  assert.equal(await epoch(), e1, "epochs advanced while paused");
});

pageTest("trainer Copy link puts the settings in the URL; Reset restores presets", async ({ page, base }) => {
  const { w, lr, lrOut, step, epoch } = await openTrainer(page, base);
  await step.click();
  await setRange(lr, Math.log10(0.02));
  const link = await copyLink(w);
  assert.match(link, /trainer\.lr=0\.02/, `link: ${link}`);
  await w.locator('[data-action="reset-settings"]').click();
  assert.equal(await lrOut.textContent(), "0.050", `lr after Reset: ${await lrOut.textContent()}`);
  assert.ok(!(await page.evaluate(() => location.hash)).includes("trainer."), "hash still holds trainer keys");
  assert.equal(await epoch(), 0, "Reset did not restart");
});

pageTest("trainer reads its preset from the URL hash", async ({ page, base }) => {
  const { w } = await openTrainer(page, base, "#trainer.lr=0.01&trainer.cheat=true");
  assert.equal(await w.locator(".slider output").textContent(), "0.010", "lr preset from hash not applied");
  assert.ok(await w.locator('input[type="checkbox"]').isChecked(), "cheat preset from hash not applied");
});
