// Builds the notebook bundle: one self-contained ES module of the three widgets for
// anywidget hosts (JupyterLab, marimo), from the page's own sources (no fork).
//
//   node tools/notebook/bundle.mjs WEB_DIR OUT_FILE      (./build.sh build does this)
//
// esbuild bundles web/anywidget/notebook.mjs with every module it imports, with one module
// swapped: lib/assets.mjs (files found beside the modules) becomes lib/assets-inline.mjs
// (files carried inside). The wasm modules (pkg/, pkg-clinic/) go in as base64; the two
// workers are bundled first, each on its own (the grade's with pkg-grade's wasm inside),
// and go in as source text; widgets.css as text. Errors name the missing file.

import { build } from "esbuild";
import { readFile, writeFile, mkdir, stat } from "node:fs/promises";
import { dirname, join, resolve } from "node:path";

const [webArg, outArg] = process.argv.slice(2);
if (!webArg || !outArg) {
  console.error("usage: node tools/notebook/bundle.mjs WEB_DIR OUT_FILE");
  process.exit(2);
}
const web = resolve(webArg);
const out = resolve(outArg);

/** The file at `path` under web/, or an error saying how to build it. */
async function need(path, encoding) {
  const file = join(web, path);
  try {
    return await readFile(file, encoding);
  } catch {
    throw new Error(`${file} is missing: run ./build.sh build first (it builds the wasm into web/pkg*)`);
  }
}

/** An esbuild plugin: lib/assets.mjs becomes lib/assets-inline.mjs, over the files given. */
function inline(files) {
  const assets = join(web, "lib", "assets.mjs");
  const source = `export const wasm = ${JSON.stringify(files.wasm)};\n` +
    `export const workers = ${JSON.stringify(files.workers)};\n` +
    `export const css = ${JSON.stringify(files.css)};\n`;
  return {
    name: "inloop-inline-assets",
    setup(b) {
      b.onResolve({ filter: /^inloop:files$/ }, () => ({ path: "files", namespace: "inloop" }));
      b.onLoad({ filter: /.*/, namespace: "inloop" }, () => ({ contents: source, loader: "js" }));
      b.onResolve({ filter: /assets\.mjs$/ }, (args) => {
        const path = resolve(args.resolveDir, args.path);
        return path === assets ? { path: join(web, "lib", "assets-inline.mjs") } : undefined;
      });
    },
  };
}

/** The bundled text of `entry` (a path under web/) with `files` inside. */
async function bundle(entry, files) {
  const result = await build({
    entryPoints: [join(web, entry)],
    bundle: true,
    format: "esm",
    platform: "browser",
    target: "es2022",
    minify: true,
    keepNames: true,
    legalComments: "none",
    write: false,
    logLevel: "error",
    plugins: [inline(files)],
  });
  return result.outputFiles[0].text;
}

const b64 = async (path) => (await need(path)).toString("base64");
const none = { wasm: {}, workers: {}, css: "" };
const gradeWorker = await bundle("lib/grade-worker.mjs", { ...none, wasm: { "pkg-grade/inloop_wasm_bg.wasm": await b64("pkg-grade/inloop_wasm_bg.wasm") } });
const clinicWorker = await bundle("lib/clinic-worker.mjs", none);
const text = await bundle("anywidget/notebook.mjs", {
  wasm: {
    "pkg/inloop_wasm_bg.wasm": await b64("pkg/inloop_wasm_bg.wasm"),
    "pkg-clinic/inloop_wasm_bg.wasm": await b64("pkg-clinic/inloop_wasm_bg.wasm"),
  },
  workers: { "lib/clinic-worker.mjs": clinicWorker, "lib/grade-worker.mjs": gradeWorker },
  css: await need("widgets.css", "utf8"),
});
await mkdir(dirname(out), { recursive: true });
await writeFile(out, text);
console.log(`notebook bundle: ${out} (${((await stat(out)).size / 1024).toFixed(0)} KiB)`);
