// The grade's build of the wasm module (../pkg-grade, feature `grade`) on the page's own
// thread, for drawing a grade's charts: loaded once, on first use, beside the page's
// module, which stays within its size budget without it.

let ready = null;

/** The grade's wasm module, initialised once. */
export function loadGradeWasm() {
  ready ??= import("../pkg-grade/inloop_wasm.js").then(async (m) => {
    await m.default();
    return m;
  });
  return ready;
}
