// Times the wasm32 build of the benchmark's work items (bench/wasm, bench/src/work.rs) under
// Node, as the native harness does (bench/src/timing.rs): max(reps, 3) warm-up calls,
// then `batches` batches of `reps` calls; per-call time = batch time / reps; median, min
// and max over the batches.
//
//   node bench/node.mjs PKG_DIR OUT.json [id,id,...]
//
// PKG_DIR is `wasm-pack build bench/wasm --target nodejs`'s output.
import { createRequire } from "node:module";
import { writeFileSync } from "node:fs";
import { resolve } from "node:path";

const [, , pkgDir, out, only] = process.argv;
if (!pkgDir || !out) {
  console.error("usage: node bench/node.mjs PKG_DIR OUT.json [id,id,...]");
  process.exit(2);
}
const require = createRequire(import.meta.url);
const pkg = require(resolve(pkgDir, "inloop_bench_wasm.js"));
const wanted = only ? new Set(only.split(",")) : null;
const rows = [];
for (const item of JSON.parse(pkg.items())) {
  if (wanted && !wanted.has(item.id)) continue;
  const bench = new pkg.Bench(item.id);
  bench.run(Math.max(item.reps, 3));
  const perCall = [];
  for (let b = 0; b < item.batches; b++) {
    const t0 = performance.now();
    bench.run(item.reps);
    perCall.push((performance.now() - t0) / 1000 / item.reps);
  }
  bench.free();
  perCall.sort((a, b) => a - b);
  const row = {
    id: item.id,
    name: item.work,
    median_s: perCall[Math.floor(perCall.length / 2)],
    min_s: perCall[0],
    max_s: perCall[perCall.length - 1],
    batches: item.batches,
    reps: item.reps,
  };
  rows.push(row);
  console.log(`${item.work.padEnd(72)} ${(row.median_s * 1e6).toFixed(2).padStart(12)} us`);
}
writeFileSync(out, JSON.stringify({ format: "inloop-bench-timings-v1", runtime: `node ${process.version}`, rows }, null, 1) + "\n");
console.log(`wrote ${out}`);
