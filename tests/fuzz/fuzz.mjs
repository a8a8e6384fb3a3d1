// The fuzz harness: every export of the three web builds (web/pkg, web/pkg-clinic,
// web/pkg-grade), called under Node with hostile arguments, seeded and reproducible.
//
//   node tests/fuzz/fuzz.mjs [--calls N] [--seed S]      (defaults: 100000 calls, seed 12)
//
// Each call takes valid arguments (live handles, working configs, a canvas) and replaces one
// of them (sometimes all) with a value drawn from a pool of NaN, +-inf, -0, huge and tiny
// numbers, wrong types, objects with throwing getters, Proxies with throwing traps, revoked
// Proxies, freed and forged handles, huge strings, deep nesting, detached and subclassed
// typed arrays, canvases whose getContext or width throws, contexts whose methods throw or
// call back into the module. Node has no `window` or document: a draw runs plotters on a
// stand-in canvas whose 2-D context only records, so a draw that needed the document would
// panic here; a phase with no HTMLCanvasElement at all checks the refusal.
//
// It fails (exit 1) unless: no panic (the panic hook's console message or a wasm trap), no
// module death (every module still answers and builds a fresh object of every kind at the
// end), every refusal is an Error whose message names the argument replaced (or, for a
// refusal the valid call gives too, the state), every export was called, and each module's
// memory grew by at most MEMORY_BOUND after the warm-up (no leak of shadow stack or copies).

import { readFileSync } from "node:fs";
import { fileURLToPath } from "node:url";
import { dirname, join } from "node:path";

import { wrapClinic, wrapGrade, wrapPage } from "../../web/lib/handles.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const web = join(here, "../../web");
const data = join(here, "../data");

const args = process.argv.slice(2);
const opt = (name, dflt) => {
  const i = args.indexOf(name);
  return i >= 0 ? Number(args[i + 1]) : dflt;
};
const CALLS = opt("--calls", 100_000);
const SEED = opt("--seed", 12);
/** Calls before the memory baseline is taken (the first large inputs grow memory once). */
const WARMUP = Math.min(10_000, Math.floor(CALLS / 10));
/**
 * How much a module's memory may grow after the warm-up: twice the largest input a call
 * copies in (a 4 Mi-value Float64Array, 32 MiB), so growth past it is a leak.
 */
const MEMORY_BOUND = 64 << 20;

// ---------------------------------------------------------------- seeded randomness

let state = BigInt(SEED) ^ 0x9e3779b97f4a7c15n;
/** splitmix64, as a float in [0, 1). */
function random() {
  state = (state + 0x9e3779b97f4a7c15n) & 0xffffffffffffffffn;
  let z = state;
  z = ((z ^ (z >> 30n)) * 0xbf58476d1ce4e5b9n) & 0xffffffffffffffffn;
  z = ((z ^ (z >> 27n)) * 0x94d049bb133111ebn) & 0xffffffffffffffffn;
  z ^= z >> 31n;
  return Number(z >> 11n) / 2 ** 53;
}
const pick = (xs) => xs[Math.floor(random() * xs.length)];

// ---------------------------------------------------------------- a canvas without a DOM

let reenter = null;
class Context2d {
  constructor(canvas) {
    this.canvas = canvas;
    this.calls = 0;
  }
  measureText(text) {
    this.calls++;
    return { width: 6 * text.length, fontBoundingBoxAscent: 9, fontBoundingBoxDescent: 3 };
  }
}
for (const name of ["fillRect", "strokeRect", "rect", "beginPath", "closePath", "moveTo", "lineTo", "arc",
  "stroke", "fill", "fillText", "save", "restore", "translate", "rotate"]) {
  Context2d.prototype[name] = function () {
    this.calls++;
    if (this.canvas.hostile === "throws") throw new Error(`${name} refused`);
    if (this.canvas.hostile === "reenter" && reenter) reenter();
  };
}
class Canvas {
  constructor(width = 320, height = 200, hostile = null) {
    this.width = width;
    this.height = height;
    this.hostile = hostile;
  }
  getContext(kind) {
    if (this.hostile === "getContext") throw new Error("getContext refused");
    return kind === "2d" ? new Context2d(this) : null;
  }
}
function installDom() {
  globalThis.HTMLCanvasElement = Canvas;
  globalThis.CanvasRenderingContext2D = Context2d;
}
function removeDom() {
  delete globalThis.HTMLCanvasElement;
  delete globalThis.CanvasRenderingContext2D;
}

// ---------------------------------------------------------------- the modules

let panics = 0;
const consoleError = console.error;
console.error = (...xs) => {
  if (xs.some((x) => String(x).includes("panicked at"))) panics++;
  else consoleError(...xs);
};

async function load(dir) {
  const m = await import(join(web, dir, "inloop_wasm.js"));
  const exports = m.initSync({ module: readFileSync(join(web, dir, "inloop_wasm_bg.wasm")) });
  return { m, memory: exports.memory, dir };
}
const page = await load("pkg");
const clinic = await load("pkg-clinic");
const grade = await load("pkg-grade");
const P = wrapPage(page.m);
const C = wrapClinic(clinic.m);
const G = wrapGrade(grade.m);
const modules = [page, clinic, grade];

// ---------------------------------------------------------------- valid arguments

const baked = C.Clinic.bakedWeights("clinic");
const yaml = readFileSync(join(data, "apartment.yaml"), "utf8");
const pgm = new Uint8Array(readFileSync(join(data, "apartment.pgm")));
const pairs = readFileSync(join(data, "pairs_lidar.csv"));
const smallPairs = new Uint8Array(pairs.subarray(0, Math.min(pairs.length, 40_000)));

/** Live objects by kind, each made by its module's constructor function. */
const pools = {
  FilterTrainer: { m: page.m, make: () => page.m.trainerNew({ steps: 100 }), free: page.m.trainerFree, live: [], made: 0 },
  TemperingLab: { m: page.m, make: () => page.m.temperingNew({ nParticles: 50 }), free: page.m.temperingFree, live: [], made: 0 },
  ClinicView: { m: page.m, make: () => page.m.clinicViewNew(), free: page.m.clinicViewFree, live: [], made: 0 },
  Clinic: { m: clinic.m, make: () => clinic.m.clinicNew(C.bookSeed(), 0.05), free: clinic.m.clinicFree, live: [], made: 0, max: 2 },
  SeedSpread: { m: clinic.m, make: () => clinic.m.spreadNew(1), free: clinic.m.spreadFree, live: [], made: 0 },
  Grader: { m: grade.m, make: () => grade.m.graderNew(), free: grade.m.graderFree, live: [], made: 0 },
};
const freed = [];
function live(kind) {
  const p = pools[kind];
  if (p.live.length === 0 || (p.live.length < 3 && random() < 0.01 && (p.max ?? Infinity) > p.made)) {
    p.live.push(p.make());
    p.made++;
  }
  return pick(p.live);
}
/** Frees one live object of `kind` now and then (its handle joins the freed pool). */
function churn(kind) {
  const p = pools[kind];
  if (p.live.length > 1 && random() < 0.3 && (p.max ?? Infinity) > p.made) {
    const h = p.live.splice(Math.floor(random() * p.live.length), 1)[0];
    p.free(h);
    freed.push(h);
  }
}

// A view with something to draw, and a clinic's picture and geometry to send it.
const clinicHandle = live("Clinic");
const geometry = clinic.m.clinicGeometry(clinicHandle);
const picture = clinic.m.clinicPicture(clinicHandle);
function readyView() {
  const h = live("ClinicView");
  if (!page.m.clinicViewReady(h)) {
    page.m.clinicViewSetGeometry(h, geometry);
    page.m.clinicViewShow(h, picture);
  }
  return h;
}

// ---------------------------------------------------------------- hostile values

const throwingGetter = () => ({ get seed() { throw new Error("getter refused"); } });
const throwingProxy = () => new Proxy({}, {
  ownKeys() { throw new Error("ownKeys refused"); },
  getPrototypeOf() { throw new Error("getPrototypeOf refused"); },
  get() { throw new Error("get refused"); },
});
const revoked = () => { const r = Proxy.revocable({}, {}); r.revoke(); return r.proxy; };
const deepArray = (n) => { let v = []; for (let i = 0; i < n; i++) v = [v]; return v; };
const deepObject = (n) => { let v = {}; for (let i = 0; i < n; i++) v = { seed: v }; return v; };
const detached = () => { const a = new Float64Array(8); structuredClone(a.buffer, { transfer: [a.buffer] }); return a; };
const lyingLength = () => { const a = new Float64Array(4); Object.defineProperty(a, "length", { get() { throw new Error("length refused"); } }); return a; };
class SubArray extends Float64Array {}
let hugeString = null;
const huge = () => (hugeString ??= "x".repeat(2 ** 28));

const hostile = [
  () => NaN, () => Infinity, () => -Infinity, () => -0, () => 0, () => 1, () => -1, () => 0.5, () => 1e308,
  () => 5e-324, () => 2 ** 53, () => 2 ** 53 + 2, () => 1e6, () => 3e7, () => 4096, () => 2 ** 31,
  () => "", () => "5", () => "evidence", () => "clinic", () => "x".repeat(100_000), huge,
  () => true, () => false, () => null, () => undefined, () => Symbol("s"), () => 10n,
  () => ({}), () => [], () => [1, 2, 3], () => new Map([["seed", 1]]), () => new Set(), () => () => 1,
  () => new (class Config { constructor() { this.seed = 1; } })(), () => Object.create(null),
  () => ({ seed: NaN }), () => ({ nParticles: 1e9 }), () => ({ nParticle: 100 }), () => ({ seed: "1" }),
  () => ({ steps: 5000, lr: 1e9 }), () => ({ [Symbol("k")]: 1 }), () => Object.fromEntries(Array.from({ length: 100 }, (_, i) => [`f${i}`, i])),
  throwingGetter, throwingProxy, revoked, () => new Proxy(new Canvas(), {}),
  () => deepArray(100_000), () => deepObject(100_000), () => "[".repeat(200_000),
  () => `{"params":${"[".repeat(100_000)}1${"]".repeat(100_000)}}`,
  () => baked.replace('"hidden":64', '"hidden":4096'),
  () => `{"format":"inloop-beamnet-v1","hidden":64,"params":[${"0,".repeat(3e5)}0]}`,
  () => new Float64Array(0), () => new Float64Array(3), () => new Float64Array(1 << 23), () => detached(),
  () => lyingLength(), () => new SubArray(4), () => new Uint8Array(5), () => Buffer.from("abc"),
  () => new Canvas(), () => new Canvas(0, 0), () => new Canvas(1e9, 10), () => new Canvas(-1, 5),
  () => new Canvas(NaN, 5), () => new Canvas(8192, 8192), () => new Canvas(300, 150, "getContext"),
  () => new Canvas(300, 150, "throws"), () => new Canvas(300, 150, "reenter"),
  () => { const c = new Canvas(); Object.defineProperty(c, "width", { get() { throw new Error("width refused"); } }); return c; },
  () => ({ getContext: () => ({}) , width: 10, height: 10 }),
  () => pick(freed) ?? 1, () => 1e15, () => live(pick(Object.keys(pools))),
];

// ---------------------------------------------------------------- the exports' specs

/** An argument: its valid value and the words a message about it must contain (any one). */
const arg = (valid, ...names) => ({ valid, names });
const handleOf = (kind) => arg(() => live(kind), "handle", kind);
const canvasArg = () => arg(() => new Canvas(), "canvas");
const drawTail = [canvasArg(), arg(() => pick([1, 2]), "devicePixelRatio"), arg(() => random() < 0.5, "dark")];
const slow = { slow: true };
/** An SVG export's arguments after the handle: a plot of the kind, then what draws it. */
const svgTail = (panels) => [arg(() => pick(panels), "panel"), arg(() => pick([null, new Canvas()]), "measuring canvas"),
  arg(() => pick([120, 333.5]), "cssWidth"), arg(() => pick([90, 200]), "cssHeight"),
  arg(() => pick([1, 2]), "devicePixelRatio"), arg(() => random() < 0.5, "dark")];

const specs = {
  [page.dir]: {
    trainerNew: [arg(() => ({ steps: 100, lr: 0.05 }), "trainer config", "seed", "steps", "learning rate", "loss", "r_true", "q_true", "r0", "q0", "a =", "b =")],
    trainerFree: [arg(() => { const h = page.m.trainerNew({ steps: 20 }); return h; }, "handle", "FilterTrainer")],
    trainerStep: [handleOf("FilterTrainer"), arg(() => 3, "epochs")],
    trainerMaxEpochsPerCall: [handleOf("FilterTrainer")],
    trainerReset: [handleOf("FilterTrainer")],
    trainerSetLr: [handleOf("FilterTrainer"), arg(() => 0.05, "learning rate")],
    trainerSetLoss: [handleOf("FilterTrainer"), arg(() => pick(["evidence", "state_nll"]), "loss")],
    trainerSnapshot: [handleOf("FilterTrainer")],
    trainerConfig: [handleOf("FilterTrainer")],
    trainerDrawSeries: [handleOf("FilterTrainer"), ...drawTail],
    trainerDrawLoss: [handleOf("FilterTrainer"), ...drawTail],
    trainerDrawParams: [handleOf("FilterTrainer"), ...drawTail],
    trainerSvg: [handleOf("FilterTrainer"), ...svgTail(["series", "loss", "params"])],
    temperingNew: [arg(() => ({ nParticles: 50, kappa: 1 }), "tempering config", "seed", "nParticles", "particles", "kappa")],
    temperingFree: [arg(() => page.m.temperingNew({ nParticles: 10 }), "handle", "TemperingLab")],
    temperingStep: [handleOf("TemperingLab"), arg(() => 2, "steps")],
    temperingMaxStepsPerCall: [handleOf("TemperingLab")],
    temperingReset: [handleOf("TemperingLab")],
    temperingSetKappa: [handleOf("TemperingLab"), arg(() => 1.5, "kappa")],
    temperingSnapshot: [handleOf("TemperingLab")],
    temperingDrawMap: [handleOf("TemperingLab"), ...drawTail],
    temperingDrawEss: [handleOf("TemperingLab"), ...drawTail],
    temperingSvg: [handleOf("TemperingLab"), ...svgTail(["map", "ess"])],
    clinicViewNew: [],
    clinicViewFree: [arg(() => page.m.clinicViewNew(), "handle", "ClinicView")],
    clinicViewSetGeometry: [handleOf("ClinicView"), arg(() => geometry, "geometry")],
    clinicViewShow: [arg(readyView, "handle", "ClinicView"), arg(() => picture, "picture")],
    clinicViewReady: [handleOf("ClinicView")],
    clinicViewDrawReliability: [arg(readyView, "handle", "ClinicView"), ...drawTail],
    clinicViewDrawPit: [arg(readyView, "handle", "ClinicView"), ...drawTail],
    clinicViewDrawBefore: [arg(readyView, "handle", "ClinicView"), ...drawTail],
    clinicViewDrawAfter: [arg(readyView, "handle", "ClinicView"), ...drawTail],
    clinicViewSvg: [arg(readyView, "handle", "ClinicView"), ...svgTail(["reliability", "pit", "before", "after"])],
    drawGradeRow: [arg(() => "given", "label"), arg(() => 0.05, "ece"), arg(() => 12, "pit_chi2"), arg(() => 1000, "n"),
      arg(() => Float64Array.from({ length: 15 }, (_, i) => (i + 1) / 16), "nominal"),
      arg(() => Float64Array.from({ length: 15 }, (_, i) => (i + 1) / 17), "empirical"),
      arg(() => new Float64Array(15).fill(3), "histogram"), canvasArg(), canvasArg(),
      arg(() => 1, "devicePixelRatio"), arg(() => false, "dark")],
  },
  [clinic.dir]: {
    clinicNew: Object.assign([arg(() => C.bookSeed(), "seed"), arg(() => 0.05, "sigma_hit")], slow),
    clinicFree: Object.assign([arg(() => clinic.m.clinicNew(C.bookSeed(), 0.05), "handle", "Clinic")], slow),
    clinicSetSigmaHit: [handleOf("Clinic"), arg(() => pick([0.03, 0.05, 0.1]), "sigma_hit")],
    clinicComputeTable: Object.assign([handleOf("Clinic")], slow),
    clinicLoadRow: Object.assign([handleOf("Clinic"), arg(() => pick(["hand_tuned", "em"]), "row")], slow),
    clinicLoadWeights: [handleOf("Clinic"), arg(() => baked, "fuzz.json", "weights"), arg(() => "fuzz.json", "name")],
    clinicBakedWeights: [arg(() => pick(["clinic", "range"]), "baked model")],
    clinicSnapshot: [handleOf("Clinic")],
    clinicTable: [handleOf("Clinic")],
    clinicClaims: Object.assign([handleOf("Clinic")], slow),
    clinicIntervals: Object.assign([handleOf("Clinic")], slow),
    clinicOptima: Object.assign([handleOf("Clinic")], slow),
    clinicGeometry: [handleOf("Clinic")],
    clinicPicture: [handleOf("Clinic")],
    spreadNew: [arg(() => 1, "robustness seeds")],
    spreadFree: [arg(() => clinic.m.spreadNew(1), "handle", "SeedSpread")],
    spreadRunNext: Object.assign([handleOf("SeedSpread")], slow),
    spreadTotal: [handleOf("SeedSpread")],
    spreadDone: [handleOf("SeedSpread")],
    spreadView: [handleOf("SeedSpread")],
  },
  [grade.dir]: {
    graderNew: [],
    graderFree: [arg(() => grade.m.graderNew(), "handle", "Grader")],
    graderCheckSize: [arg(() => "a.csv", "file name"), arg(() => pick(["yaml", "pgm", "log"]), "file kind", "kind"), arg(() => 1000, "file size", "bytes")],
    graderSetMap: [handleOf("Grader"), arg(() => yaml, "map YAML", "yaml"), arg(() => "apartment.yaml", "map YAML name"),
      arg(() => pgm, "map image", "pgm"), arg(() => "apartment.pgm", "map image name")],
    graderSetModelFile: [handleOf("Grader"), arg(() => "format: x\n", "model file", "m.yaml"), arg(() => "m.yaml", "model file name")],
    graderSetHandTuned: [handleOf("Grader"), arg(() => 0.05, "sigma_hit")],
    graderSetBeam: [handleOf("Grader"), arg(() => ({ z_hit: 0.8, z_short: 0.1, z_max: 0.05, z_rand: 0.05, sigma_hit: 0.05, lambda_short: 1 }),
      "typed beam model", "z_hit", "z_short", "z_max", "z_rand", "sigma_hit", "lambda_short")],
    graderBeginScans: [handleOf("Grader"), arg(() => "s.csv", "log name", "s.csv"), arg(() => 100, "log size", "bytes")],
    graderBeginPairs: [handleOf("Grader"), arg(() => "pairs.csv", "log name", "pairs.csv"), arg(() => smallPairs.length, "log size", "bytes"), arg(() => 8, "max_range")],
    graderScore: [handleOf("Grader"), arg(() => ({ score: pick(["nav2", "chapter10"]) }), "grade options", "score")],
    graderBeginNav2Scans: [handleOf("Grader"), arg(() => "s.csv", "log name", "s.csv"), arg(() => 100, "log size", "bytes")],
    graderPush: [handleOf("Grader"), arg(() => smallPairs, "log slice", "pairs.csv")],
    graderFinish: [handleOf("Grader")],
    graderGrade: Object.assign([handleOf("Grader"), arg(() => ({ em_iterations: 2 }), "grade options", "seed", "pit_seed", "em_iterations", "write", "score"), arg(() => () => {}, "progress")], slow),
  },
};
const common = { widgetConstants: [], newSeed: [], bookSeed: [], limits: [], liveHandles: [] };
for (const dir of Object.keys(specs)) Object.assign(specs[dir], common);
specs[page.dir].clinicRowNames = [];
specs[clinic.dir].clinicRowNames = [];

// Every export must have a spec (a new export without one fails the harness).
const skip = new Set(["default", "initSync", "start"]);
const missing = [];
for (const mod of modules) {
  for (const [name, v] of Object.entries(mod.m)) {
    if (typeof v === "function" && !skip.has(name) && !(name in specs[mod.dir])) missing.push(`${mod.dir}.${name}`);
  }
}
if (missing.length) {
  consoleError(`fuzz: exports without a spec: ${missing.join(", ")}`);
  process.exit(1);
}

// ---------------------------------------------------------------- the run

const stats = { calls: 0, ok: 0, refusals: 0, stateRefusals: 0, unnamed: [], panics: 0, deaths: 0, nonErrors: [], byExport: {} };
const slowBudget = new Map();
let memoryBase = null;

/** A refusal's message, or a death: anything but an Error with a message is one. */
function outcome(f) {
  try {
    return { ok: true, value: f() };
  } catch (e) {
    if (e instanceof WebAssembly.RuntimeError) return { death: String(e) };
    if (!(e instanceof Error) || typeof e.message !== "string") return { nonError: String(e) };
    return { message: e.message };
  }
}

/** The kind each constructor function makes. */
const newKinds = { trainerNew: "FilterTrainer", temperingNew: "TemperingLab", clinicViewNew: "ClinicView", clinicNew: "Clinic", spreadNew: "SeedSpread", graderNew: "Grader" };

const entries = [];
for (const mod of modules) for (const [name, spec] of Object.entries(specs[mod.dir])) entries.push({ mod, name, spec });

for (let i = 0; i < CALLS; i++) {
  if (i === WARMUP) memoryBase = modules.map((m) => m.memory.buffer.byteLength);
  // One call in 50 runs with no canvas constructor at all: a Worker or Node without a DOM.
  const noDom = random() < 0.02;
  if (noDom) removeDom();
  else installDom();
  const { mod, name, spec } = pick(entries);
  const fn = mod.m[name];
  const n = spec.length;
  // Slow exports (a clinic's table, a grade) run with valid arguments a few times only.
  const mutateAll = n > 1 && random() < 0.1;
  let bad = n === 0 ? -1 : Math.floor(random() * n);
  if (spec.slow) {
    const used = slowBudget.get(name) ?? 0;
    if (random() < 0.5 || used >= 2) bad = Math.max(bad, 0);
    else {
      slowBudget.set(name, used + 1);
      bad = -1;
    }
  } else if (n > 0 && random() < 0.25) {
    bad = -1;
  }
  let values;
  try {
    values = spec.map((a, k) => (mutateAll || k === bad ? pick(hostile)() : a.valid()));
  } catch (e) {
    consoleError(`fuzz: building the arguments of ${name} failed: ${e.stack}`);
    process.exit(1);
  }
  if (mutateAll) bad = -2;
  // A context that calls back into the module while it draws (the call must be refused as busy or run).
  reenter = () => { try { page.m.trainerStep(live("FilterTrainer"), 1); page.m.temperingSnapshot(live("TemperingLab")); } catch { /* a refusal */ } };
  const before = panics;
  const r = outcome(() => fn(...values));
  reenter = null;
  stats.calls++;
  const per = (stats.byExport[`${mod.dir}.${name}`] ??= { calls: 0, refusals: 0 });
  per.calls++;
  if (panics > before) stats.panics += panics - before;
  if (r.death) { stats.deaths++; consoleError(`fuzz: ${name} trapped: ${r.death}`); break; }
  if (r.nonError) stats.nonErrors.push(`${name}: ${r.nonError}`);
  if (r.ok) {
    stats.ok++;
    // A new object is freed at once; a freed one leaves the pools (the fuzz may free a pooled one).
    const kind = newKinds[name];
    if (kind && typeof r.value === "number") { pools[kind].free(r.value); freed.push(r.value); }
    if (name.endsWith("Free")) {
      // Handles are numbered per module: only this module's pools hold this one.
      for (const p of Object.values(pools).filter((p) => p.m === mod.m)) {
        const at = p.live.indexOf(values[0]);
        if (at >= 0) p.live.splice(at, 1);
      }
      freed.push(values[0]);
    }
  }
  else if (r.message !== undefined) {
    stats.refusals++;
    per.refusals++;
    const msg = r.message.toLowerCase();
    if (r.message.length > 4096) stats.unnamed.push(`${name}: a message of ${r.message.length} characters`);
    // A short string given where a name or label goes is named when the message echoes it.
    const echoed = (k) => typeof values[k] === "string" && values[k].length <= 64 && r.message.includes(values[k]);
    const named = (k) => echoed(k) || spec[k].names.some((w) => msg.includes(String(w).toLowerCase()));
    const ok = bad === -2 ? spec.some((_, k) => named(k)) : bad >= 0 ? named(bad) : false;
    if (bad === -1) {
      // Every argument valid: a refusal is the object's state speaking (a grade before its log).
      stats.stateRefusals++;
    } else if (!ok && spec[bad].names[0] === "handle" && pools[spec[bad].names[1]]?.live.includes(values[bad])) {
      // A hostile handle that is a live object of the right kind (a number two kinds share)
      // is a valid argument: the refusal is that object's state.
      stats.stateRefusals++;
    } else if (!ok) {
      // The same refusal with valid arguments is the state's, not the input's.
      // The other arguments (the same handles) are kept; the replaced one is made valid.
      const again = spec.slow ? { message: r.message } : outcome(() => fn(...values.map((v, k) => (k === bad ? spec[k].valid() : v))));
      if (again.ok && newKinds[name] && typeof again.value === "number") pools[newKinds[name]].free(again.value);
      if (again.message === r.message) stats.stateRefusals++;
      else if (stats.unnamed.length < 20) stats.unnamed.push(`${name}(arg ${bad}): ${r.message.slice(0, 200)}`);
    }
  }
  if (i % 97 === 0) for (const kind of Object.keys(pools)) churn(kind);
}
installDom();

// Every module still answers, and builds, uses and frees an object of every kind.
const alive = outcome(() => {
  const t = new P.FilterTrainer({ steps: 50 });
  t.step(2);
  t.drawSeries(new Canvas(), 1, false);
  t.free();
  const l = new P.TemperingLab({ nParticles: 20 });
  l.step(1);
  l.drawMap(new Canvas(), 1, true);
  l.free();
  const v = new P.ClinicView();
  v.setGeometry(geometry);
  v.show(picture);
  v.drawAfter(new Canvas(), 1, false);
  v.free();
  const c = clinic.m.clinicSnapshot(live("Clinic"));
  if (!Number.isFinite(c.ece)) throw new Error("the clinic's snapshot is not a number");
  const g = new G.Grader();
  g.setHandTuned(0.05);
  g.free();
  C.bookSeed();
});
if (!alive.ok) stats.deaths++;

// The handles held here are all the modules hold (nothing leaked, no borrow left set).
const held = Object.fromEntries(Object.entries(pools).map(([k, p]) => [k, p.live.length]));
// Each module's liveHandles names exactly the kinds of its pools (0 when none is alive).
const misnamed = [page, clinic, grade].flatMap((mod) => {
  const named = Object.keys(mod.m.liveHandles()).sort().join(", ");
  const pooled = Object.keys(pools).filter((k) => pools[k].m === mod.m).sort().join(", ");
  return named === pooled ? [] : [`${mod.dir}: liveHandles names ${named}, the pools ${pooled}`];
});
const counted = { ...page.m.liveHandles(), ...clinic.m.liveHandles(), ...grade.m.liveHandles() };
const leaked = Object.keys(held).filter((k) => counted[k] !== held[k]).map((k) => `${k}: ${counted[k]} alive, ${held[k]} held`);

const memoryEnd = modules.map((m) => m.memory.buffer.byteLength);
const growth = memoryEnd.map((b, k) => b - (memoryBase?.[k] ?? b));
const uncalled = entries.filter((e) => !stats.byExport[`${e.mod.dir}.${e.name}`]).map((e) => `${e.mod.dir}.${e.name}`);
const MiB = (b) => `${(b / 2 ** 20).toFixed(1)} MiB`;
console.log(`fuzz: seed ${SEED}, ${stats.calls} calls over ${entries.length} exports of ${modules.map((m) => m.dir).join(", ")}`);
console.log(`fuzz: ${stats.ok} answered, ${stats.refusals} refused (${stats.stateRefusals} by the object's state), ${stats.panics} panics, ${stats.deaths} module deaths`);
console.log(`fuzz: memory after warm-up -> end: ${modules.map((m, k) => `${m.dir} ${MiB(memoryBase?.[k] ?? 0)} -> ${MiB(memoryEnd[k])}`).join(", ")} (bound: +${MiB(MEMORY_BOUND)})`);
const failures = [];
if (stats.panics) failures.push(`${stats.panics} panics`);
if (stats.deaths) failures.push(`a module died${alive.ok ? "" : `: ${alive.message ?? alive.death ?? alive.nonError}`}`);
if (stats.nonErrors.length) failures.push(`thrown values that are not Errors: ${stats.nonErrors.slice(0, 5).join("; ")}`);
if (stats.unnamed.length) failures.push(`refusals that do not name their input:\n  ${stats.unnamed.join("\n  ")}`);
if (uncalled.length) failures.push(`exports never called: ${uncalled.join(", ")}`);
if (growth.some((g) => g > MEMORY_BOUND)) failures.push(`memory grew past the bound: ${growth.map(MiB).join(", ")}`);
if (misnamed.length) failures.push(`kinds misnamed: ${misnamed.join("; ")}`);
if (leaked.length) failures.push(`live objects differ from those held: ${leaked.join("; ")}`);
if (failures.length) {
  consoleError(`fuzz: FAILED\n- ${failures.join("\n- ")}`);
  process.exit(1);
}
console.log("fuzz: every refusal named its input; 0 panics, 0 module deaths");
