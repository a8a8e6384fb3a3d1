// web/lib/slice.mjs's WorkMeter under Node (no browser): the sizes it gives for the next
// call of sliced work, against work whose cost per unit the test sets by busy-waiting.

import { test } from "node:test";
import assert from "node:assert/strict";
import { SLICE_MS, WorkMeter } from "../../web/lib/slice.mjs";

/** Work that costs `ms` per unit (busy-waiting on the clock). */
const costing = (ms) => (n) => {
  const end = performance.now() + ms * n;
  while (performance.now() < end);
};

test("before any call is timed, the meter runs `first` units, within want and cap", () => {
  const m = new WorkMeter({ first: 50 });
  assert.equal(m.fit(1000), 50);
  assert.equal(m.fit(20), 20);
  assert.equal(m.fit(1000, 7), 7);
  assert.equal(m.fit(0), 1, "at least one unit");
  assert.equal(m.msPerUnit, 0);
});

test("after a timed call, the next one fits the budget at the learned price", () => {
  const price = 0.5;
  const m = new WorkMeter({ first: 10 });
  m.run(10, costing(price));
  const learned = m.msPerUnit;
  assert.ok(learned >= price, `learned ${learned} ms per unit, the work costs at least ${price}`);
  const n = m.fit(1e9);
  assert.equal(n, Math.floor(SLICE_MS / learned));
  // The call it sizes stays within the budget (the price is an upper bound: the clock ran
  // at least as long as the work).
  const t0 = performance.now();
  m.run(n, costing(price));
  assert.ok(performance.now() - t0 < 2 * SLICE_MS, "a sized call overran twice the budget");
  assert.equal(m.fit(1e9, 3), 3, "the cap still bounds it");
  assert.equal(m.fit(1e9, Infinity, 4 * SLICE_MS) >= 3 * n, true, "a larger budget fits more");
});

test("a dearer unit counts at once, a cheaper one slowly", () => {
  const m = new WorkMeter({ first: 4 });
  m.run(4, costing(1));
  m.run(2, costing(4));
  assert.ok(m.msPerUnit >= 4, `after a unit of 4 ms the price is ${m.msPerUnit}`);
  const dear = m.msPerUnit;
  m.run(4, costing(1));
  // Moved down, by at most 30% of the way to the cheap call's price (at least 1 ms).
  const floor = 0.7 * dear + 0.3 * 1;
  assert.ok(m.msPerUnit < dear && m.msPerUnit >= floor - 1e-9, `one cheap call moved the price from ${dear} to ${m.msPerUnit}`);
});

test("calls too fast to time bound the price, so the next call may grow", () => {
  const m = new WorkMeter({ first: 1 });
  m.run(1, () => {});
  const n = m.fit(1e9);
  assert.ok(n >= 1 && n <= SLICE_MS / (2 / 1), `after one untimed unit: ${n}`);
  m.run(n, () => {});
  assert.ok(m.fit(1e9) >= n, "the bound only tightens towards more units");
});
