// Readers on phones (issue 14): the page and the three widgets at 320, 390 and 430 CSS px
// in mobile emulation (touch, device pixel ratio 2), portrait and rotated. Nothing is wider
// than the screen, canvases fill the column at twice its pixels, text keeps the reader's
// size, every control a thumb needs is at least 44 x 44 px, sliders follow a finger and a
// vertical swipe over one scrolls the page, the Tempering Lab's transport stays on screen
// beside its map, and no handler listens to the mouse alone. With the CPU throttled 4x it
// prints the Clinic's slider cost and the Tempering Lab's frame rate. Screenshots:
// screenshots/phone-*.png.

import assert from "node:assert/strict";
import { readFile, readdir } from "node:fs/promises";
import { loadavg } from "node:os";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import {
  clinicSettled,
  openWidget,
  pageTest,
  phoneContext,
  shotDir,
  tileTexts,
  touchDrag,
} from "./harness.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const TAGS = ["inloop-clinic", "inloop-tempering", "inloop-trainer"];
/** Portrait phones: 320 (iPhone SE 1st gen), 390 (iPhone 12-15), 430 (Pro Max) CSS px. */
const PHONES = [
  [320, 568],
  [390, 844],
  [430, 932],
];
/** The smallest target a finger hits reliably (WCAG 2.5.5), CSS px. */
const TARGET = 44;

/** index.html with every widget started and the Clinic's run done. */
async function openAll(page, base) {
  await page.goto(base + "index.html");
  for (const tag of TAGS) await openWidget(page, tag);
  await page.waitForSelector('inloop-clinic[data-intervals="true"]', { timeout: 120000 });
  await clinicSettled(page);
}

/** How far the document and each widget reach past the screen, and the elements that do. */
function overflow(page) {
  return page.evaluate((tags) => {
    const vw = document.documentElement.clientWidth;
    const offenders = [];
    for (const node of document.querySelectorAll("main *")) {
      if (node.closest(".table-box") && node !== node.closest(".table-box")) continue;
      const r = node.getBoundingClientRect();
      if (r.width > 0 && (r.right > vw + 0.5 || r.left < -0.5)) {
        offenders.push(`${node.tagName.toLowerCase()}.${node.className || ""} [${r.left.toFixed(0)}, ${r.right.toFixed(0)}]`);
      }
    }
    return {
      vw,
      innerWidth,
      scale: visualViewport.scale,
      doc: document.documentElement.scrollWidth - vw,
      fontSize: getComputedStyle(document.body).fontSize,
      widgets: tags.map((tag) => {
        const w = document.querySelector(tag);
        const r = w.getBoundingClientRect();
        return { tag, inside: w.scrollWidth - w.clientWidth, left: r.left, right: r.right };
      }),
      offenders: offenders.slice(0, 12),
    };
  }, TAGS);
}

function assertNoOverflow(o, what) {
  assert.equal(o.scale, 1, `${what}: the page is zoomed to ${o.scale} (shrink-to-fit)`);
  assert.equal(o.innerWidth, o.vw, `${what}: layout viewport ${o.innerWidth} px for a ${o.vw} px screen`);
  assert.equal(o.fontSize, "16px", `${what}: body text at ${o.fontSize}, not the reader's size`);
  assert.ok(o.doc <= 0, `${what}: the document is ${o.doc} px wider than the screen; past the edge: ${o.offenders.join("; ")}`);
  assert.deepEqual(o.offenders, [], `${what}: elements past the screen's edge`);
  for (const w of o.widgets) {
    assert.ok(w.inside <= 0, `${what}: ${w.tag}'s content is ${w.inside} px wider than the widget`);
    assert.ok(w.left >= 0 && w.right <= o.vw + 0.5, `${what}: ${w.tag} spans [${w.left}, ${w.right}] on a ${o.vw} px screen`);
  }
}

/** Every canvas: the column's width, a legible aspect, and twice its CSS pixels. */
async function assertCanvases(page, what) {
  const canvases = await page.evaluate(() =>
    [...document.querySelectorAll("main canvas")].map((c) => ({
      label: c.getAttribute("aria-label").slice(0, 40),
      w: c.width,
      h: c.height,
      cw: c.clientWidth,
      ch: c.clientHeight,
      column: c.parentElement.clientWidth,
      dpr: devicePixelRatio,
    })),
  );
  assert.ok(canvases.length >= 7, `${what}: ${canvases.length} canvases`);
  for (const c of canvases) {
    assert.ok(c.cw >= 0.45 * c.column - 1 && c.cw <= c.column + 1, `${what}: canvas "${c.label}" is ${c.cw} px in a ${c.column} px column`);
    const aspect = c.ch / c.cw;
    assert.ok(aspect > 0.3 && aspect < 2, `${what}: canvas "${c.label}" is ${c.cw} x ${c.ch} px`);
    assert.ok(
      c.w === Math.round(c.cw * c.dpr) && c.h === Math.round(c.ch * c.dpr),
      `${what}: canvas "${c.label}" backing store ${c.w} x ${c.h} for ${c.cw} x ${c.ch} CSS px at ratio ${c.dpr}`,
    );
  }
}

/** Waits until every canvas's backing store matches its new CSS size. */
async function canvasesResized(page) {
  await page.waitForFunction(
    () =>
      [...document.querySelectorAll("main canvas")].every(
        (c) => c.width === Math.round(c.clientWidth * devicePixelRatio) && c.height === Math.round(c.clientHeight * devicePixelRatio),
      ),
    null,
    { timeout: 10000 },
  );
}

for (const [width, height] of PHONES) {
  pageTest(
    `phone ${width} px: nothing wider than the screen, portrait and rotated; canvases fill the column at ratio 2`,
    async ({ page, base }) => {
      await openAll(page, base);
      const meta = await page.locator('meta[name="viewport"]').getAttribute("content");
      assert.match(meta, /width=device-width/);
      assert.match(meta, /initial-scale=1/);
      assert.doesNotMatch(meta, /user-scalable\s*=\s*no|maximum-scale/, "the reader must be able to zoom");
      assertNoOverflow(await overflow(page), `${width} px portrait`);
      await assertCanvases(page, `${width} px portrait`);
      for (const tag of TAGS) {
        await page.locator(tag).screenshot({ path: join(shotDir, `phone-${width}-${tag.replace("inloop-", "")}.png`) });
      }
      // Rotation: the same page turned to landscape, redrawn at the new width.
      await page.setViewportSize({ width: height, height: width });
      await canvasesResized(page);
      assertNoOverflow(await overflow(page), `${width} px rotated to ${height} px`);
      await assertCanvases(page, `${width} px rotated`);
      if (width === 390) {
        for (const tag of ["inloop-clinic", "inloop-tempering"]) {
          await page.locator(tag).screenshot({ path: join(shotDir, `phone-${width}-landscape-${tag.replace("inloop-", "")}.png`) });
        }
      }
      // And back.
      await page.setViewportSize({ width, height });
      await canvasesResized(page);
      assertNoOverflow(await overflow(page), `${width} px back in portrait`);
    },
    { context: phoneContext(width, height) },
  );

  pageTest(
    `phone ${width} px: every button, slider, toggle and file picker is at least ${TARGET} x ${TARGET} px`,
    async ({ page, base }) => {
      await openAll(page, base);
      await page.evaluate(() => document.querySelector("details.claims").setAttribute("open", ""));
      const targets = await page.evaluate(() => {
        const out = [];
        for (const node of document.querySelectorAll(
          "main button, main input[type=range], main input[type=file], main input[type=checkbox], main summary",
        )) {
          if (!node.offsetParent && node.tagName !== "SUMMARY") continue;
          // A checkbox is hit through its label, which the page sizes for a thumb.
          const hit = node.type === "checkbox" ? document.querySelector(`label[for="${node.id}"]`) : node;
          const r = hit.getBoundingClientRect();
          const name = node.dataset.action || node.dataset.row || node.name || node.type || node.textContent.trim().slice(0, 30);
          out.push({ what: `${node.closest(".inloop-widget")?.tagName.toLowerCase()} ${node.tagName.toLowerCase()} ${name}`, w: r.width, h: r.height });
        }
        return out;
      });
      assert.ok(targets.length >= 25, `only ${targets.length} controls found`);
      const small = targets.filter((t) => t.w < TARGET - 0.01 || t.h < TARGET - 0.01);
      assert.deepEqual(small, [], `controls smaller than ${TARGET} px: ${small.map((t) => `${t.what} ${t.w.toFixed(0)}x${t.h.toFixed(0)}`).join("; ")}`);
    },
    { context: phoneContext(width, height) },
  );

  pageTest(
    `phone ${width} px: each slider follows a finger, and a vertical swipe over it scrolls the page`,
    async ({ page, base, context }) => {
      await openAll(page, base);
      const cdp = await context.newCDPSession(page);
      for (const tag of TAGS) {
        const w = page.locator(tag);
        const input = w.locator('.slider input[type="range"]');
        const output = w.locator(".slider output");
        await input.evaluate((node) => node.scrollIntoView({ block: "center" }));
        const box = await input.boundingBox();
        const { value, min, max } = await input.evaluate((n) => ({ value: Number(n.value), min: Number(n.min), max: Number(n.max) }));
        // The thumb's centre: the track runs between half a thumb from either end.
        const thumb = 8;
        const x = box.x + thumb + ((value - min) / (max - min)) * (box.width - 2 * thumb);
        const y = box.y + box.height / 2;
        const before = { out: await output.textContent(), tiles: await tileTexts(w) };
        // A vertical swipe: the page scrolls, the value stays.
        const scrollY0 = await page.evaluate(() => scrollY);
        await touchDrag(cdp, { x, y }, { x, y: y - 150 }, 10);
        await page.waitForTimeout(150);
        const scrolled = (await page.evaluate(() => scrollY)) - scrollY0;
        assert.ok(scrolled > 50, `${tag}: a vertical swipe over the slider scrolled the page by ${scrolled} px`);
        assert.equal(Number(await input.inputValue()), value, `${tag}: a vertical swipe moved the slider`);
        // A drag to the right along the track.
        await input.evaluate((node) => node.scrollIntoView({ block: "center" }));
        const box2 = await input.boundingBox();
        const x2 = box2.x + thumb + ((value - min) / (max - min)) * (box2.width - 2 * thumb);
        const y2 = box2.y + box2.height / 2;
        await touchDrag(cdp, { x: x2, y: y2 }, { x: Math.min(box2.x + box2.width - thumb, x2 + 0.35 * box2.width), y: y2 }, 10);
        if (tag === "inloop-clinic") await clinicSettled(page);
        const moved = Number(await input.inputValue());
        assert.ok(moved > value, `${tag}: the finger's drag left the slider at ${moved} (was ${value})`);
        assert.notEqual(await output.textContent(), before.out, `${tag}: the slider's output did not change`);
        if (tag === "inloop-clinic") assert.notDeepEqual(await tileTexts(w), before.tiles, "the Clinic's tiles did not follow the finger");
      }
    },
    { context: phoneContext(width, height) },
  );
}

pageTest(
  "phone 320 px: the Tempering Lab's Play, Step and Restart stay on screen beside its map",
  async ({ page, base }) => {
    await page.goto(base + "index.html");
    const w = await openWidget(page, "inloop-tempering");
    const play = w.locator('[data-action="play"]');
    const map = w.locator("canvas.tempering-map");
    const onScreen = (b, vh) => b && b.y >= -0.5 && b.y + b.height <= vh + 0.5;
    const vh = 568;
    // Scrolled so the map fills the screen from its top, then to its bottom edge.
    for (const block of ["start", "end"]) {
      await map.evaluate((node, block) => node.scrollIntoView({ block }), block);
      await page.waitForTimeout(100);
      for (const action of ["play", "step", "restart"]) {
        const b = await w.locator(`[data-action="${action}"]`).boundingBox();
        assert.ok(onScreen(b, vh), `${action} is off screen with the map's ${block} in view: ${JSON.stringify(b)}`);
      }
      const m = await map.boundingBox();
      assert.ok(m.y < vh && m.y + m.height > 0, "the map is not on screen");
    }
    await page.screenshot({ path: join(shotDir, "phone-320-tempering-transport.png") });
    // A tap plays and a second one pauses.
    const b = await play.boundingBox();
    await page.touchscreen.tap(b.x + b.width / 2, b.y + b.height / 2);
    assert.equal(await play.getAttribute("aria-pressed"), "true", "a tap on Play did not play");
    await page.touchscreen.tap(b.x + b.width / 2, b.y + b.height / 2);
    assert.equal(await play.getAttribute("aria-pressed"), "false", "a second tap did not pause");
  },
  { context: phoneContext(320, 568) },
);

pageTest("no handler listens to the mouse alone; sliders leave vertical swipes to the page", async ({ page, base }) => {
  const web = join(here, "../../web");
  const files = [];
  const walk = async (dir) => {
    for (const e of await readdir(dir, { withFileTypes: true })) {
      if (e.name === "pkg" || e.name.startsWith("pkg-")) continue;
      if (e.isDirectory()) await walk(join(dir, e.name));
      else if (/\.(mjs|js|html)$/.test(e.name)) files.push(join(dir, e.name));
    }
  };
  await walk(web);
  const mouseOnly = /\b(mouse(down|up|move|over|out|enter|leave)|dblclick|contextmenu)\b/i;
  for (const f of files) {
    const text = await readFile(f, "utf8");
    assert.doesNotMatch(text, mouseOnly, `${f} listens to a mouse-only event`);
  }
  await page.goto(base + "index.html");
  await openWidget(page, "inloop-trainer");
  const actions = await page.evaluate(() =>
    [...document.querySelectorAll('main input[type="range"]')].map((n) => getComputedStyle(n).touchAction),
  );
  assert.deepEqual([...new Set(actions)], ["pan-y"], `touch-action of the sliders: ${actions}`);
});

pageTest(
  "throttled 4x: the Clinic's slider move and the Tempering Lab's frame rate (printed)",
  async ({ page, base, context }) => {
    await openAll(page, base);
    const cdp = await context.newCDPSession(page);
    await page.locator("inloop-clinic .slider").evaluate((n) => n.scrollIntoView({ block: "center" }));
    await cdp.send("Emulation.setCPUThrottlingRate", { rate: 4 });
    // The Clinic: the page's thread per move (the input handler, then applying the
    // worker's answer: the picture, the redraw, the tiles), and input to redrawn.
    const clinic = await page.evaluate(async () => {
      const w = document.querySelector("inloop-clinic");
      const input = w.querySelector('.slider input[type="range"]');
      let work = 0;
      const timed = (obj, name) => {
        const f = obj[name].bind(obj);
        obj[name] = (...a) => {
          const t = performance.now();
          try {
            return f(...a);
          } finally {
            work += performance.now() - t;
          }
        };
      };
      timed(w, "refresh");
      timed(w.handle, "show");
      const settled = () =>
        new Promise((resolve) => {
          const check = () => (w.dataset.busy === "0" ? resolve() : setTimeout(check, 1));
          check();
        });
      const main = [];
      const latency = [];
      for (let i = 0; i < 60; i++) {
        input.value = String(Number(input.min) + ((i * 7) % 58) * Number(input.step));
        work = 0;
        const t0 = performance.now();
        input.dispatchEvent(new Event("input", { bubbles: true }));
        const handler = performance.now() - t0;
        await settled();
        main.push(handler + work);
        latency.push(performance.now() - t0);
        await new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0)));
      }
      const q = (a, p) => [...a].sort((x, y) => x - y)[Math.ceil(p * a.length) - 1];
      return { p50: q(main, 0.5), p95: q(main, 0.95), max: q(main, 1), latency50: q(latency, 0.5), latency95: q(latency, 0.95) };
    });
    // The Tempering Lab at 1000 particles: the page's frames and the lab's steps per second.
    await page.locator("inloop-tempering canvas.tempering-map").evaluate((n) => n.scrollIntoView({ block: "center" }));
    const lab = await page.evaluate(async () => {
      const w = document.querySelector("inloop-tempering");
      let frames = 0;
      let counting = true;
      const count = () => {
        frames += 1;
        if (counting) requestAnimationFrame(count);
      };
      requestAnimationFrame(count);
      w.querySelector('[data-action="play"]').click();
      await new Promise((r) => setTimeout(r, 2500));
      const s0 = w.handle.snapshot().step;
      const f0 = frames;
      const t0 = performance.now();
      await new Promise((r) => setTimeout(r, 5000));
      const secs = (performance.now() - t0) / 1000;
      const result = {
        particles: w.handle.snapshot().n_particles,
        pageFps: (frames - f0) / secs,
        stepsPerSecond: (w.handle.snapshot().step - s0) / secs,
        framesPerUpdate: Number(w.dataset.framesPerUpdate || 1),
        note: w.querySelector(".pace-note").hidden ? "" : w.querySelector(".pace-note").textContent,
      };
      counting = false;
      w.querySelector('[data-action="play"]').click();
      return result;
    });
    await cdp.send("Emulation.setCPUThrottlingRate", { rate: 1 });
    const f = (v) => v.toFixed(1);
    console.log(
      `timing (CPU throttled 4x, 390 px phone, ratio 2; machine load ${loadavg().map((l) => l.toFixed(1)).join(" ")}): ` +
        `Clinic slider move on the page's thread p50 ${f(clinic.p50)} ms, p95 ${f(clinic.p95)} ms, max ${f(clinic.max)} ms (target p95 < 16); ` +
        `input to redrawn (worker included) p50 ${f(clinic.latency50)} ms, p95 ${f(clinic.latency95)} ms. ` +
        `Tempering Lab at ${lab.particles} particles: page ${f(lab.pageFps)} frames/s (target >= 30), ` +
        `${f(lab.stepsPerSecond)} steps/s, one update every ${lab.framesPerUpdate} frame(s)` +
        (lab.note ? `; it says: "${lab.note}"` : "; at full rate, no note"),
    );
    assert.equal(lab.particles, 1000);
    // The lab says so exactly when it lowered its step rate, and it lowers it when the page
    // would fall below 30 frames a second.
    assert.equal(lab.note !== "", lab.framesPerUpdate > 1, "the note and the step rate disagree");
    if (lab.pageFps < 30 && lab.framesPerUpdate === 1) assert.fail(`the page ran at ${f(lab.pageFps)} frames/s and the lab did not slow down`);
  },
  { context: phoneContext(390, 844), timeout: 300000 },
);
