// Readers on phones, in the hosts (issue 14 for issue 10's pages): the plain-HTML recipe,
// two instances on one page, both mdBook chapters and the anywidget host, each at 320, 390
// and 430 CSS px in mobile emulation (touch, device pixel ratio 2). Every widget starts;
// neither the document nor a widget is wider than the screen; every control a thumb needs
// is at least 44 x 44 px. Screenshots: screenshots/phone-host-*.png.

import assert from "node:assert/strict";
import { join } from "node:path";
import { target } from "./hosts-root.mjs";

const { frames, pageTest, phoneContext, shotDir } = await import("./harness.mjs");

const PHONES = [
  [320, 568],
  [390, 844],
  [430, 932],
];
const TARGET = 44;
/** Each host page and the widgets it holds (the anywidget host creates its elements as its modules load). */
const PAGES = [
  ["plain/index.html", 1],
  ["plain/two.html", 2],
  ["book/chapter_1.html", 3],
  ["book/chapter_2.html", 1],
  ["book/advanced/prose.html", 1],
  ["anywidget/index.html", 3],
];
const WIDGETS = "inloop-clinic, inloop-tempering, inloop-trainer";

/** Waits for the page's `expected` widgets, scrolls to each in turn (they start near the viewport) and waits until all have started. */
async function startAll(page, expected) {
  await page.waitForFunction(([sel, k]) => document.querySelectorAll(sel).length >= k, [WIDGETS, expected], { timeout: 30000 });
  const n = await page.locator(WIDGETS).count();
  assert.equal(n, expected, "widgets on the page");
  for (let i = 0; i < n; i++) {
    const w = page.locator(WIDGETS).nth(i);
    await w.scrollIntoViewIfNeeded();
    await page.waitForFunction((el) => el.dataset.ready === "true", await w.elementHandle(), { timeout: 90000 });
  }
  await frames(page);
  return n;
}

/** How far the document and each widget reach past the screen; controls smaller than a thumb. */
function measure(page) {
  return page.evaluate(
    ({ sel, target }) => {
      const vw = document.documentElement.clientWidth;
      const widgets = [...document.querySelectorAll(sel)].map((w) => {
        const r = w.getBoundingClientRect();
        const past = [];
        for (const node of w.querySelectorAll("*")) {
          if (node.closest(".table-box") && node !== node.closest(".table-box")) continue;
          const b = node.getBoundingClientRect();
          if (b.width > 0 && (b.right > vw + 0.5 || b.left < -0.5)) past.push(`${node.tagName.toLowerCase()}.${node.className}`);
        }
        const small = [];
        for (const node of w.querySelectorAll("button, input[type=range], input[type=file], input[type=checkbox], summary")) {
          if (node.getClientRects().length === 0) continue; // not rendered: a panel the host left out
          const hit = node.type === "checkbox" ? w.querySelector(`label[for="${node.id}"]`) || node : node;
          const b = hit.getBoundingClientRect();
          if (b.width < target - 0.01 || b.height < target - 0.01) {
            small.push(`${node.tagName.toLowerCase()} ${node.dataset.action || node.name || node.type || ""} ${b.width.toFixed(0)}x${b.height.toFixed(0)}`);
          }
        }
        return { tag: w.tagName.toLowerCase(), left: r.left, right: r.right, inside: w.scrollWidth - w.clientWidth, past: past.slice(0, 8), small };
      });
      return { vw, doc: document.documentElement.scrollWidth - vw, scale: visualViewport.scale, widgets };
    },
    { sel: WIDGETS, target: TARGET },
  );
}

for (const [width, height] of PHONES) {
  pageTest(
    `hosts on a ${width} px phone: every widget starts, nothing wider than the screen, thumb-sized controls`,
    async ({ page, base }) => {
      for (const [path, expected] of PAGES) {
        await page.goto(base + path);
        const n = await startAll(page, expected);
        const m = await measure(page);
        const what = `${path} at ${width} px`;
        console.log(`${what}: ${n} widgets, document overflow ${m.doc} px, scale ${m.scale}`);
        assert.equal(m.scale, 1, `${what}: zoomed to ${m.scale} (shrink-to-fit)`);
        assert.ok(m.doc <= 0, `${what}: the document is ${m.doc} px wider than the screen`);
        for (const w of m.widgets) {
          assert.ok(w.inside <= 0, `${what}: ${w.tag}'s content is ${w.inside} px wider than the widget`);
          assert.ok(w.left >= -0.5 && w.right <= m.vw + 0.5, `${what}: ${w.tag} spans [${w.left}, ${w.right}] on a ${m.vw} px screen`);
          assert.deepEqual(w.past, [], `${what}: ${w.tag}'s parts past the screen's edge`);
          assert.deepEqual(w.small, [], `${what}: ${w.tag}'s controls smaller than ${TARGET} px`);
        }
        if (width === 390) {
          await page.screenshot({ path: join(shotDir, `phone-host-${path.replace(/[/.]/g, "-")}.png`) });
        }
      }
    },
    { context: phoneContext(width, height), timeout: 420_000 },
  );
}
