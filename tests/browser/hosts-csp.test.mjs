// The host pages under the strict Content-Security-Policy (tools/serve.mjs's STRICT_CSP):
// the plain recipe, two instances, the lazy page, the anywidget host and both mdBook
// chapters, each widget started and used. The widgets' own files (everything under
// /inloop/ and /book/inloop/) raise no violation on any of them; the plain pages and the
// book (its theme/ moves mdBook's inline scripts into files) raise none at all, nor does the
// anywidget host when it imports the modules from their URLs. What it brings when it
// imports a module from a blob: URL, as a notebook inlining a widget's text does, is
// printed, not asserted: a policy that strict is that notebook's to relax.

import assert from "node:assert/strict";
import "./hosts-root.mjs";

const { cspBase, frames, pageTest } = await import("./harness.mjs");
const { STRICT_CSP } = await import("../../tools/serve.mjs");

const WIDGETS = "inloop-clinic, inloop-tempering, inloop-trainer";
/** Each host page, its widget count, and whether the page itself must be free of violations. */
const PAGES = [
  ["plain/index.html", 1, true],
  ["plain/two.html", 2, true],
  ["plain/lazy.html", 1, true],
  // Two of its three: the host imports the trainer's module from a blob: URL, which the
  // policy refuses (a violation of the host's, printed below) ...
  ["anywidget/index.html", 2, false],
  // ... and all three, with none, when it imports each module from its URL.
  ["anywidget/index.html?esm-by-url", 3, true],
  ["book/chapter_1.html", 3, true],
  ["book/chapter_2.html", 1, true],
  // A subfolder's chapter: the loader at its depth, ten inline figures beside the Clinic.
  ["book/advanced/prose.html", 1, true],
];

pageTest(
  "CSP: the widgets raise no violation in any host page; the plain pages none at all",
  async ({ page, watch }) => {
    const base = await cspBase();
    await page.addInitScript(() => {
      window.__violations = [];
      document.addEventListener("securitypolicyviolation", (e) =>
        window.__violations.push({ directive: e.effectiveDirective, blocked: e.blockedURI || "(inline)", source: e.sourceFile || "", line: e.lineNumber }),
      );
    });
    const ours = (v) => /\/inloop\//.test(v.source) || /\/inloop\//.test(v.blocked);
    const hostErrors = [];
    for (const [path, expected, strictPage] of PAGES) {
      const before = watch.consoleErrors.length;
      const response = await page.goto(base + path);
      assert.equal(response.headers()["content-security-policy"], STRICT_CSP, `${path} was not served under the strict policy`);
      await page.waitForFunction(([sel, k]) => document.querySelectorAll(sel).length >= k, [WIDGETS, expected], { timeout: 30000 });
      await page.waitForTimeout(300);
      const n = await page.locator(WIDGETS).count();
      assert.equal(n, expected, `${path}: widgets on the page`);
      for (let i = 0; i < n; i++) {
        const w = page.locator(WIDGETS).nth(i);
        await w.scrollIntoViewIfNeeded();
        await page.waitForFunction((el) => el.dataset.ready === "true", await w.elementHandle(), { timeout: 90000 });
        const step = w.locator('[data-action="step"]');
        if ((await step.count()) && (await step.first().isVisible())) await step.first().click();
      }
      await frames(page);
      const all = await page.evaluate(() => window.__violations);
      const mine = all.filter(ours);
      const host = all.filter((v) => !ours(v));
      console.log(
        `CSP ${path}: ${n} widgets started; violations from the widgets' files ${mine.length}, from the host page ${host.length}` +
          (host.length ? ` (${[...new Set(host.map((v) => `${v.directive} ${v.blocked}`))].join("; ")})` : ""),
      );
      assert.deepEqual(mine, [], `${path}: the widgets' own violations`);
      if (strictPage) assert.deepEqual(host, [], `${path}: violations on a plain page`);
      const errors = await page.locator(".widget-error:not([hidden])").count();
      assert.equal(errors, 0, `${path}: a widget shows an error under the policy`);
      // On a host page that breaks the policy itself, what its blocked scripts then fail
      // at (the blob import) is the host's: printed, not held
      // against the widgets, whose own violations are asserted above.
      const logged = watch.consoleErrors.slice(before);
      if (!strictPage) {
        watch.consoleErrors.length = before;
        hostErrors.push(...logged.map((m) => `${path}: ${m.slice(0, 160)}`));
      }
    }
    // The console's reports of violations are the violations above, attributed and
    // counted there; any other console error still fails the test.
    const blocked = /Content Security Policy/;
    const rest = watch.consoleErrors.filter((m) => !blocked.test(m));
    watch.consoleErrors.length = 0;
    watch.consoleErrors.push(...rest);
    console.log(`CSP: the host pages' own console errors under the policy (${hostErrors.length}):\n  ${hostErrors.join("\n  ")}`);
  },
  { timeout: 420_000 },
);
