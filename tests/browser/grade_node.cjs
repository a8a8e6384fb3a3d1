// The wasm32 side of the native-versus-wasm grade check.
//
//   node grade_node.cjs <pkg-dir> <data-dir> <out-dir>
//
// <pkg-dir> is a `wasm-pack build --target nodejs` of inloop-wasm with the `grade`
// feature. Grades <data-dir>'s apartment map, scans_clinic.csv and amcl_hand_tuned.yaml
// with the page's Grader (the log pushed in 1 MiB slices, as the page's Worker does) under
// Chapter 10's score, writing report.json, report.md, amcl_calibrated.yaml and model.json
// into <out-dir>, and under nav2's (the log's second pass, as nav2 reads it), writing
// report.json, report.md, amcl_calibrated.yaml and readings.csv into <out-dir>-nav2, for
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
    const pass = () => {
      for (let at = 0; at < scans.length; at += SLICE) g.push(scans.subarray(at, at + SLICE));
      g.finish();
    };
    g.beginScans("scans_clinic.csv", scans.length);
    pass();
    const write = (dir, out, files) => {
      fs.mkdirSync(dir, { recursive: true });
      for (const [name, key] of files) fs.writeFileSync(path.join(dir, name), out[key]);
    };
    const common = [
      ["report.json", "report_json"],
      ["report.md", "report_markdown"],
      ["amcl_calibrated.yaml", "amcl_yaml"],
    ];
    write(outDir, g.grade({ score: "chapter10" }, () => {}), [...common, ["model.json", "model_json"]]);
    if (g.score({}) !== "nav2") throw new Error("an AMCL file on a scan log is not graded under nav2's score by default");
    g.beginNav2Scans("scans_clinic.csv", scans.length);
    pass();
    write(`${outDir}-nav2`, g.grade({}, () => {}), [...common, ["readings.csv", "readings_csv"]]);
  } catch (e) {
    console.error(`grade failed: ${e && e.message ? e.message : e}`);
    process.exit(1);
  }
})();
