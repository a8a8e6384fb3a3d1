// The grade's Worker: reads the user's files and grades them off the page's thread, so a
// million-reading log never freezes the page. Nothing leaves the browser: the files are
// read here, in slices, and only the output documents go back.
//
// It loads its own build of the wasm module (../pkg-grade, the `grade` feature: the
// lab's grade module behind the `Grader` class of lib/handles.mjs) and draws nothing:
// the drawing is the page's module's.
//
// Message in: { map: File|null, pgm: File|null, model: {file: File} | {kind: "nav2"} |
//   {kind: "hand_tuned", sigmaHit} | {kind: "typed", params}, log: {kind: "scans"|"pairs",
//   file: File, maxRange: number|null}, options: {seed, pit_seed, em_iterations, write,
//   score} }. Under nav2's score (the default for an AMCL file on a scan log, as on the
//   command line) the scan log is read twice: once for Chapter 10's side-by-side row, once
//   as nav2's AMCL receives it.
// Messages out: {type: "read", pass (1, or 2 for nav2's), bytes, total, rows},
//   {type: "step", step, steps, text},
//   {type: "done", score, report_json, report_markdown, amcl_yaml, model_json?, readings_csv?},
//   {type: "error", message}.

import init, * as gradeModule from "../pkg-grade/inloop_wasm.js";
import { wrapGrade } from "./handles.mjs";
import { wasmResponse } from "./assets.mjs";

const { Grader } = wrapGrade(gradeModule);

/** Bytes of the log read per slice (a progress message after each). */
const SLICE = 1 << 20;

let ready = null;

function message(e) {
  return e && e.message ? e.message : String(e);
}

async function run({ map, pgm, model, log, options }) {
  ready ??= wasmResponse("pkg-grade/inloop_wasm_bg.wasm").then((module_or_path) => init({ module_or_path }));
  await ready;
  // Every file's size against its limit before a byte of it is read.
  if (map) Grader.checkSize(map.name, "yaml", map.size);
  if (pgm) Grader.checkSize(pgm.name, "pgm", pgm.size);
  if (model.file) Grader.checkSize(model.file.name, "yaml", model.file.size);
  Grader.checkSize(log.file.name, "log", log.file.size);
  const grader = new Grader();
  try {
    if (map) grader.setMap(await map.text(), map.name, new Uint8Array(await pgm.arrayBuffer()), pgm.name);
    if (model.file) grader.setModelFile(await model.file.text(), model.file.name);
    else if (model.kind === "hand_tuned") grader.setHandTuned(model.sigmaHit);
    else if (model.kind === "typed") grader.setBeam(model.params);
    const file = log.file;
    const pass = async (number) => {
      for (let at = 0; at < file.size; at += SLICE) {
        const bytes = new Uint8Array(await file.slice(at, at + SLICE).arrayBuffer());
        const p = grader.push(bytes);
        postMessage({ type: "read", pass: number, bytes: p.bytes, total: file.size, rows: p.rows });
      }
      grader.finish();
    };
    if (log.kind === "scans") grader.beginScans(file.name, file.size);
    else grader.beginPairs(file.name, file.size, log.maxRange ?? NaN);
    await pass(1);
    if (grader.score(options) === "nav2") {
      grader.beginNav2Scans(file.name, file.size);
      await pass(2);
    }
    const out = grader.grade(options, (step, steps, text) => postMessage({ type: "step", step, steps, text }));
    postMessage({ type: "done", ...out });
  } finally {
    grader.free();
  }
}

self.onmessage = (event) => {
  run(event.data).catch((e) => postMessage({ type: "error", message: message(e) }));
};
