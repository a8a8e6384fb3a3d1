// The wasm32 side of the native-versus-wasm clinic determinism check.
//
//   node clinic_node.cjs <pkg-dir> [seed] [extra-seeds]
//
// <pkg-dir> is a `wasm-pack build --target nodejs` of inloop-wasm. Prints the same
// JSON document as `cargo run --release -p inloop-core --example clinic -- --json`
// (default: the book seed and the example's default number of extra seeds), followed
// by one newline, exactly as the example's println! does; build.sh compares the two
// byte for byte.
"use strict";
const path = require("node:path");

const [, , dir, seedArg, extraArg] = process.argv;
if (!dir) {
  console.error("usage: node clinic_node.cjs <pkg-dir> [seed] [extra-seeds]");
  process.exit(2);
}
const pkg = require(path.resolve(dir, "inloop_wasm.js"));
const seed = seedArg === undefined ? pkg.bookSeed() : Number(seedArg);
try {
  const json = extraArg === undefined ? pkg.clinic_json(seed) : pkg.clinicJsonSeeds(seed, Number(extraArg));
  process.stdout.write(json + "\n");
} catch (e) {
  console.error(`clinic_json failed: ${e && e.message ? e.message : e}`);
  process.exit(1);
}
