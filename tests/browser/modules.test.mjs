// web/'s own modules under Node (no browser): their static import graph has no circle (a
// module that base.mjs imports never imports base.mjs back, so each controller under lib/
// loads on its own), every relative import names a file that exists, and no module is
// over MAX_LINES lines (one module, one idea). The wasm glue (web/pkg*) is a build
// output and not counted.

import { test } from "node:test";
import assert from "node:assert/strict";
import { readdir, readFile } from "node:fs/promises";
import { existsSync } from "node:fs";
import { dirname, join, relative, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const web = resolve(dirname(fileURLToPath(import.meta.url)), "../../web");
/** The longest a module of web/ may be (lines). */
const MAX_LINES = 500;

/** Every .mjs file under web/ but the wasm builds' directories, as paths relative to web/. */
async function modules() {
  const out = [];
  const walk = async (dir) => {
    for (const e of await readdir(dir, { withFileTypes: true })) {
      const p = join(dir, e.name);
      if (e.isDirectory()) {
        if (!e.name.startsWith("pkg") && e.name !== "node_modules") await walk(p);
      } else if (e.name.endsWith(".mjs")) {
        out.push(relative(web, p));
      }
    }
  };
  await walk(web);
  return out.sort();
}

/** The relative static imports of `source` (`import ... from "./x"`, `export ... from`, `import "./x"`). */
function staticImports(source) {
  const code = source.replace(/\/\*[\s\S]*?\*\//g, "").replace(/^\s*\/\/.*$/gm, "");
  const specs = [];
  for (const m of code.matchAll(/^\s*(?:import|export)\s[^;]*?\bfrom\s*["']([^"']+)["']/gm)) specs.push(m[1]);
  for (const m of code.matchAll(/^\s*import\s*["']([^"']+)["']/gm)) specs.push(m[1]);
  return specs.filter((s) => s.startsWith("."));
}

/** The graph: module -> the modules it imports (relative to web/), and the imports that name no file. */
async function graph() {
  const edges = new Map();
  const missing = [];
  for (const m of await modules()) {
    const source = await readFile(join(web, m), "utf8");
    const to = [];
    for (const spec of staticImports(source)) {
      const target = resolve(dirname(join(web, m)), spec);
      // The notebook bundle's stand-in for assets.mjs imports the bundler's virtual module only.
      if (!existsSync(target)) missing.push(`${m} imports ${spec}`);
      else if (target.endsWith(".mjs")) to.push(relative(web, target));
    }
    edges.set(m, to);
  }
  return { edges, missing };
}

/** The import circles of `edges` (module -> modules), each as "a -> b -> a". */
function circles(edges) {
  const state = new Map();
  const found = [];
  const visit = (m, path) => {
    if (state.get(m) === "done") return;
    if (state.get(m) === "open") {
      found.push([...path.slice(path.indexOf(m)), m].join(" -> "));
      return;
    }
    state.set(m, "open");
    for (const n of edges.get(m) ?? []) visit(n, [...path, m]);
    state.set(m, "done");
  };
  for (const m of edges.keys()) visit(m, []);
  return found;
}

test("web/'s modules import one another without a circle, and every import names a file", async () => {
  const { edges, missing } = await graph();
  assert.deepEqual(missing, [], "imports of files that do not exist");
  assert.ok(edges.get("elements/base.mjs").includes("lib/player.mjs"), "the graph reads base.mjs's imports");
  assert.deepEqual(circles(edges), [], "import circles");
});

test(`no module of web/ is over ${MAX_LINES} lines`, async () => {
  const long = [];
  for (const m of await modules()) {
    const lines = (await readFile(join(web, m), "utf8")).split("\n").length - 1;
    if (lines > MAX_LINES) long.push(`${m}: ${lines} lines`);
  }
  assert.deepEqual(long, [], `modules over ${MAX_LINES} lines`);
});

test("the checks themselves: a circle made on purpose is found, and every form of static import is read", () => {
  const made = new Map([["a", ["b"]], ["b", ["c"]], ["c", ["a"]], ["d", ["a"]]]);
  assert.deepEqual(circles(made), ["a -> b -> c -> a"]);
  assert.deepEqual(circles(new Map([["a", ["b"]], ["b", []], ["c", ["a", "b"]]])), []);
  const src = 'import { a } from "./a.mjs";\nexport { b } from "../b.mjs";\nimport "./c.mjs";\nimport {\n  d,\n} from "./d.mjs";\n// import { e } from "./e.mjs";\nconst f = await import("./f.mjs");\n';
  assert.deepEqual(staticImports(src), ["./a.mjs", "../b.mjs", "./d.mjs", "./c.mjs"]);
});
