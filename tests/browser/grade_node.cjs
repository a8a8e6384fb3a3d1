// The wasm32 side of the native-versus-wasm grade check.
//
//   node grade_node.cjs <pkg-dir> <data-dir> <out-dir>
//
// <pkg-dir> is a `wasm-pack build --target nodejs` of inloop-wasm with the `grade`
// feature. Grades <data-dir>'s apartment map, scans_clinic.csv and amcl_hand_tuned.yaml
// with the page's Grader (the log pushed in 1 MiB slices, as the page's Worker does) and
// writes report.json, report.md, amcl_calibrated.yaml and model.json into <out-dir>, for
// build.sh to compare byte for byte with the `grade` example's.
"use strict";
const fs = require("node:fs");
const path = require("node:path");

const [, , pkgDir, dataDir, outDir] = process.argv;
if (!pkgDir || !dataDir || !outDir) {
  console.error("usage: node grade_node.cjs <pkg-dir> <data-dir> <out-dir>");
  process.exit(2);
}
const read = (name) => fs.readFileSync(path.join(dataDir, name));
const SLICE = 1 << 20;
(async () => {
  // The module's functions over numeric handles, wrapped as the page's Worker wraps them.
  const { wrapGrade } = await import(path.resolve(__dirname, "../../web/lib/handles.mjs"));
  const { Grader } = wrapGrade(require(path.resolve(pkgDir, "inloop_wasm.js")));
  try {
    const g = new Grader();
    g.setMap(read("apartment.yaml").toString("utf8"), "apartment.yaml", read("apartment.pgm"), "apartment.pgm");
    g.setModelFile(read("amcl_hand_tuned.yaml").toString("utf8"), "amcl_hand_tuned.yaml");
    const scans = read("scans_clinic.csv");
    g.beginScans("scans_clinic.csv", scans.length);
    for (let at = 0; at < scans.length; at += SLICE) g.push(scans.subarray(at, at + SLICE));
    g.finish();
    const out = g.grade({}, () => {});
    fs.mkdirSync(outDir, { recursive: true });
    for (const [name, key] of [
      ["report.json", "report_json"],
      ["report.md", "report_markdown"],
      ["amcl_calibrated.yaml", "amcl_yaml"],
      ["model.json", "model_json"],
    ]) {
      fs.writeFileSync(path.join(outDir, name), out[key]);
    }
  } catch (e) {
    console.error(`grade failed: ${e && e.message ? e.message : e}`);
    process.exit(1);
  }
})();
