// `npm pack` (and `npm publish`) in npm/ runs this first: it copies the widgets' built
// files from ../web into this folder (ignored by git), so the folder itself is the whole
// package: the entry point, the stylesheet, the element and library modules and the three
// wasm builds with their glue, beside package.json, the declarations and the README. The
// wasm must be built first (`./build.sh build` in the repository); a missing file stops the
// pack with a message naming it, rather than packing a package without its widgets.

import { cpSync, existsSync, mkdirSync, readdirSync, rmSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const web = join(here, "..", "web");
/** What a page fetches, by path under web/ (the notebook bundle's stand-in excluded). */
const dirs = ["elements", "lib"];
const files = ["inloop.mjs", "widgets.css"];
for (const m of ["pkg", "pkg-clinic", "pkg-grade"]) files.push(`${m}/inloop_wasm.js`, `${m}/inloop_wasm_bg.wasm`);
const skipped = new Set(["lib/assets-inline.mjs"]);

for (const f of [...files, ...dirs]) {
  if (!existsSync(join(web, f))) {
    console.error(`inloop-widgets: ${join(web, f)} is missing: build the widgets first (./build.sh build in the repository), then npm pack here.`);
    process.exit(1);
  }
}
for (const f of [...dirs, "inloop.mjs", "widgets.css", "pkg", "pkg-clinic", "pkg-grade"]) rmSync(join(here, f), { recursive: true, force: true });
for (const d of dirs) {
  mkdirSync(join(here, d), { recursive: true });
  for (const name of readdirSync(join(web, d))) {
    if (name.endsWith(".mjs") && !skipped.has(`${d}/${name}`)) cpSync(join(web, d, name), join(here, d, name));
  }
}
for (const f of files) {
  mkdirSync(dirname(join(here, f)), { recursive: true });
  cpSync(join(web, f), join(here, f));
}
console.error(`inloop-widgets: ${files.length} files and ${dirs.join("/, ")}/ copied from ${web}`);
