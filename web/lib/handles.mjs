// The classes the widgets use, over the wasm modules' numeric handles.
//
// The inloop-wasm crate exports plain functions: `trainerNew(config)` answers a handle (a
// number), `trainerStep(h, epochs)` looks it up in a table on the Rust side, `trainerFree(h)`
// drops it, so a freed or forged handle is an error message and never a pointer into wasm
// memory. These classes keep the API the elements were written against (`new
// FilterTrainer(config)`, `t.step(40)`, `t.free()`, ...): the handle is a private field, a
// freed object refuses every call with a message, and `free()` twice is harmless.
//
// `wrapPage(module)`, `wrapClinic(module)` and `wrapGrade(module)` take a module namespace
// (web/pkg, web/pkg-clinic, web/pkg-grade, or a Node build) and return the same names the
// wasm-bindgen classes had, plus the module's plain functions.

/** A typed array as the Rust side accepts it: exactly a `T` (a Node Buffer is a subclass). */
function exact(T, value) {
  if (value instanceof T && Object.getPrototypeOf(value) !== T.prototype) {
    return new T(value.buffer, value.byteOffset, value.length);
  }
  return value;
}

/** The base of every wrapper: one handle, checked on every call. */
class Handle {
  #h;
  #free;
  #name;

  constructor(name, h, free) {
    this.#name = name;
    this.#h = h;
    this.#free = free;
  }

  /** The live handle, or an error naming the freed object. */
  get handle() {
    if (this.#h === 0) throw new Error(`this ${this.#name} was freed`);
    return this.#h;
  }

  /** Releases the object's memory; later calls on it are refused. */
  free() {
    if (this.#h === 0) return;
    const h = this.#h;
    this.#h = 0;
    this.#free(h);
  }
}

/** The page's module: FilterTrainer, TemperingLab, ClinicView and the plain functions. */
export function wrapPage(m) {
  class FilterTrainer extends Handle {
    constructor(config) {
      super("FilterTrainer", m.trainerNew(config), m.trainerFree);
    }
    step(epochs) { m.trainerStep(this.handle, epochs); }
    /** The most epochs one `step` runs on this trainer's log (slice longer runs over frames). */
    maxEpochsPerCall() { return m.trainerMaxEpochsPerCall(this.handle); }
    reset() { m.trainerReset(this.handle); }
    setLr(lr) { m.trainerSetLr(this.handle, lr); }
    setLoss(loss) { m.trainerSetLoss(this.handle, loss); }
    snapshot() { return m.trainerSnapshot(this.handle); }
    config() { return m.trainerConfig(this.handle); }
    drawSeries(canvas, dpr, dark) { m.trainerDrawSeries(this.handle, canvas, dpr, dark); }
    drawLoss(canvas, dpr, dark) { m.trainerDrawLoss(this.handle, canvas, dpr, dark); }
    drawParams(canvas, dpr, dark) { m.trainerDrawParams(this.handle, canvas, dpr, dark); }
    /**
     * The plot `panel` ("series", "loss", "params") as an SVG document's text, drawn as on its
     * canvas: `measure` (the plot's canvas, or null for fixed metrics) sizes the labels.
     */
    svg(panel, measure, cssWidth, cssHeight, dpr, dark) {
      return m.trainerSvg(this.handle, panel, measure, cssWidth, cssHeight, dpr, dark);
    }
    draw(series, loss, params, dpr, dark) {
      this.drawSeries(series, dpr, dark);
      this.drawLoss(loss, dpr, dark);
      this.drawParams(params, dpr, dark);
    }
  }

  class TemperingLab extends Handle {
    constructor(config) {
      super("TemperingLab", m.temperingNew(config), m.temperingFree);
    }
    step(steps) { m.temperingStep(this.handle, steps); }
    /** The most steps one `step` runs with this lab's particles (slice longer runs over frames). */
    maxStepsPerCall() { return m.temperingMaxStepsPerCall(this.handle); }
    reset() { m.temperingReset(this.handle); }
    setKappa(kappa) { m.temperingSetKappa(this.handle, kappa); }
    snapshot() { return m.temperingSnapshot(this.handle); }
    drawMap(canvas, dpr, dark) { m.temperingDrawMap(this.handle, canvas, dpr, dark); }
    drawEss(canvas, dpr, dark) { m.temperingDrawEss(this.handle, canvas, dpr, dark); }
    /** The plot `panel` ("map", "ess") as an SVG document's text (see FilterTrainer.svg). */
    svg(panel, measure, cssWidth, cssHeight, dpr, dark) {
      return m.temperingSvg(this.handle, panel, measure, cssWidth, cssHeight, dpr, dark);
    }
    draw(map, ess, dpr, dark) {
      this.drawMap(map, dpr, dark);
      this.drawEss(ess, dpr, dark);
    }
  }

  class ClinicView extends Handle {
    constructor() {
      super("ClinicView", m.clinicViewNew(), m.clinicViewFree);
    }
    static rows() { return m.clinicRowNames(); }
    setGeometry(geometry) { m.clinicViewSetGeometry(this.handle, exact(Float64Array, geometry)); }
    show(picture) { m.clinicViewShow(this.handle, exact(Float64Array, picture)); }
    ready() { return m.clinicViewReady(this.handle); }
    drawReliability(canvas, dpr, dark) { m.clinicViewDrawReliability(this.handle, canvas, dpr, dark); }
    drawPit(canvas, dpr, dark) { m.clinicViewDrawPit(this.handle, canvas, dpr, dark); }
    drawBefore(canvas, dpr, dark) { m.clinicViewDrawBefore(this.handle, canvas, dpr, dark); }
    drawAfter(canvas, dpr, dark) { m.clinicViewDrawAfter(this.handle, canvas, dpr, dark); }
    /** The plot `panel` ("reliability", "pit", "before", "after") as an SVG document's text. */
    svg(panel, measure, cssWidth, cssHeight, dpr, dark) {
      return m.clinicViewSvg(this.handle, panel, measure, cssWidth, cssHeight, dpr, dark);
    }
  }

  return {
    ...common(m),
    FilterTrainer,
    TemperingLab,
    ClinicView,
    drawGradeRow: (label, ece, pitChi2, n, nominal, empirical, histogram, rel, pit, dpr, dark) =>
      m.drawGradeRow(label, ece, pitChi2, n, exact(Float64Array, nominal), exact(Float64Array, empirical),
        exact(Float64Array, histogram), rel, pit, dpr, dark),
  };
}

/** The Clinic's worker module: Clinic, SeedSpread and the plain functions. */
export function wrapClinic(m) {
  class Clinic extends Handle {
    constructor(seed, sigmaHit) {
      super("Clinic", m.clinicNew(seed, sigmaHit), m.clinicFree);
    }
    static rows() { return m.clinicRowNames(); }
    /** A baked model (`"clinic"` or `"range"`) as a weights file's text. */
    static bakedWeights(which) { return m.clinicBakedWeights(which); }
    setSigmaHit(sigma) { m.clinicSetSigmaHit(this.handle, sigma); }
    computeTable() { m.clinicComputeTable(this.handle); }
    loadRow(id) { m.clinicLoadRow(this.handle, id); }
    /** A weights file's text (`name` labels the messages). */
    loadWeights(text, name) { m.clinicLoadWeights(this.handle, text, name); }
    snapshot() { return m.clinicSnapshot(this.handle); }
    table() { return m.clinicTable(this.handle); }
    claims() { return m.clinicClaims(this.handle); }
    intervals() { return m.clinicIntervals(this.handle); }
    optima() { return m.clinicOptima(this.handle); }
    geometry() { return m.clinicGeometry(this.handle); }
    picture() { return m.clinicPicture(this.handle); }
  }

  class SeedSpread extends Handle {
    constructor(n) {
      super("SeedSpread", m.spreadNew(n), m.spreadFree);
    }
    runNext() { return m.spreadRunNext(this.handle); }
    total() { return m.spreadTotal(this.handle); }
    done() { return m.spreadDone(this.handle); }
    view() { return m.spreadView(this.handle); }
  }

  return { ...common(m), Clinic, SeedSpread };
}

/** The grade's Worker module: Grader and the plain functions. */
export function wrapGrade(m) {
  class Grader extends Handle {
    constructor() {
      super("Grader", m.graderNew(), m.graderFree);
    }
    static checkSize(name, kind, size) { m.graderCheckSize(name, kind, size); }
    setMap(yaml, yamlName, pgm, pgmName) { m.graderSetMap(this.handle, yaml, yamlName, exact(Uint8Array, pgm), pgmName); }
    setModelFile(text, name) { m.graderSetModelFile(this.handle, text, name); }
    setHandTuned(sigma) { m.graderSetHandTuned(this.handle, sigma); }
    setBeam(params) { m.graderSetBeam(this.handle, params); }
    beginScans(name, size) { m.graderBeginScans(this.handle, name, size); }
    beginPairs(name, size, maxRange) { m.graderBeginPairs(this.handle, name, size, maxRange); }
    /** The score a grade with `options` uses ("nav2" or "chapter10"), after the first pass. */
    score(options) { return m.graderScore(this.handle, options); }
    /** Starts the scan log's second pass, read as nav2's AMCL receives it. */
    beginNav2Scans(name, size) { m.graderBeginNav2Scans(this.handle, name, size); }
    push(bytes) { return m.graderPush(this.handle, exact(Uint8Array, bytes)); }
    finish() { m.graderFinish(this.handle); }
    grade(options, progress) { return m.graderGrade(this.handle, options, progress); }
  }

  return { ...common(m), Grader };
}

/** What every module exports as plain functions. */
function common(m) {
  const out = {
    widgetConstants: m.widgetConstants,
    newSeed: m.newSeed,
    bookSeed: m.bookSeed,
    limits: m.limits,
    liveHandles: m.liveHandles,
  };
  if (m.clinic_json) out.clinic_json = m.clinic_json;
  if (m.clinicJsonSeeds) out.clinicJsonSeeds = m.clinicJsonSeeds;
  return out;
}
