// Pixel-by-pixel comparison of two directories of screenshots (PNG).
//
//   node compare-screenshots.mjs <before-dir> <after-dir>
//
// For every PNG in <before-dir>: "identical", or the size mismatch, or the number of
// differing pixels with their bounding box (x0,y0)-(x1,y1) inclusive. Exits 1 when any
// file differs or is missing, 0 otherwise. A reviewing tool; the test run does not call it.

import { readFile, readdir } from "node:fs/promises";
import { join } from "node:path";
import { PNG } from "pngjs";

export function diffPng(a, b) {
  if (a.width !== b.width || a.height !== b.height) {
    return { sizeMismatch: `${a.width}x${a.height} vs ${b.width}x${b.height}` };
  }
  let count = 0;
  let x0 = Infinity, y0 = Infinity, x1 = -1, y1 = -1;
  for (let y = 0; y < a.height; y++) {
    for (let x = 0; x < a.width; x++) {
      const i = 4 * (y * a.width + x);
      if (
        a.data[i] !== b.data[i] ||
        a.data[i + 1] !== b.data[i + 1] ||
        a.data[i + 2] !== b.data[i + 2] ||
        a.data[i + 3] !== b.data[i + 3]
      ) {
        count += 1;
        if (x < x0) x0 = x;
        if (y < y0) y0 = y;
        if (x > x1) x1 = x;
        if (y > y1) y1 = y;
      }
    }
  }
  return count ? { count, box: [x0, y0, x1, y1], total: a.width * a.height } : { count: 0 };
}

async function main() {
  const [before, after] = process.argv.slice(2);
  if (!before || !after) {
    console.error("usage: node compare-screenshots.mjs <before-dir> <after-dir>");
    process.exit(2);
  }
  const names = (await readdir(before)).filter((n) => n.endsWith(".png")).sort();
  let bad = 0;
  for (const name of names) {
    let b;
    try {
      b = PNG.sync.read(await readFile(join(after, name)));
    } catch (e) {
      console.log(`${name}: missing or unreadable in ${after} (${e.code || e.message})`);
      bad += 1;
      continue;
    }
    const a = PNG.sync.read(await readFile(join(before, name)));
    const d = diffPng(a, b);
    if (d.sizeMismatch) {
      console.log(`${name}: size differs, ${d.sizeMismatch}`);
      bad += 1;
    } else if (d.count === 0) {
      console.log(`${name}: identical (${a.width}x${a.height})`);
    } else {
      const [x0, y0, x1, y1] = d.box;
      console.log(`${name}: ${d.count} of ${d.total} pixels differ, bounding box (${x0},${y0})-(${x1},${y1})`);
      bad += 1;
    }
  }
  process.exit(bad ? 1 : 0);
}

if (import.meta.url === `file://${process.argv[1]}`) await main();
