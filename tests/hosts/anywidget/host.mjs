// A small anywidget host: a model per widget with the contract's get / set / on / off /
// save_changes (change:<trait> events on set, "change" once per set), each widget's
// module imported from the package and rendered into its <div>. The test reads
// window.hosts: the models, their saved messages (what save_changes would send to the
// kernel) and the modules' cleanup functions.

/** An in-page model following the anywidget front-end model API. */
class Model {
  #attrs;
  #listeners = new Map();
  /** Every save_changes: the traits set since the last one. */
  saved = [];
  #dirty = {};
  constructor(attrs) {
    this.#attrs = { ...attrs };
  }
  get(name) {
    return this.#attrs[name];
  }
  set(name, value) {
    const old = this.#attrs[name];
    this.#attrs[name] = value;
    this.#dirty[name] = value;
    if (JSON.stringify(old) !== JSON.stringify(value)) {
      this.#emit(`change:${name}`, value);
      this.#emit("change", value);
    }
  }
  on(name, callback) {
    if (!this.#listeners.has(name)) this.#listeners.set(name, new Set());
    this.#listeners.get(name).add(callback);
  }
  off(name, callback) {
    if (!name) return this.#listeners.clear();
    if (!callback) return this.#listeners.delete(name);
    this.#listeners.get(name)?.delete(callback);
  }
  save_changes() {
    this.saved.push(this.#dirty);
    this.#dirty = {};
  }
  send() {}
  /** What a kernel does: set a trait and tell the front end (nothing to send back: not dirty). */
  fromKernel(name, value) {
    const old = this.#attrs[name];
    this.#attrs[name] = value;
    if (JSON.stringify(old) !== JSON.stringify(value)) {
      this.#emit(`change:${name}`, value);
      this.#emit("change", value);
    }
  }
  #emit(name, value) {
    for (const cb of this.#listeners.get(name) ?? []) cb(value);
  }
}

// The trainer's module is loaded from its text (a blob URL), as a host that inlines a
// module's source does (anywidget's _esm read from a file): the inloop_url trait then says
// where the package is. With `?esm-by-url` every module is imported from its URL, as
// anywidget does when _esm is one: what a page under `script-src 'self'` (no blob:) needs.
const byUrl = new URLSearchParams(location.search).has("esm-by-url");
const specs = [
  ["tempering", { kappa: 1, panels: "transport,tiles,map,ess" }],
  ["clinic", { sigma_hit: 0.05, panels: "reliability,ess,tiles" }],
  ["trainer", { lr: 0.05, inloop_url: "../inloop/" }, { inline: !byUrl }],
];

/** The module at `path`, imported from its URL or, inline, from its text alone. */
async function load(path, inline) {
  if (!inline) return import(path);
  const text = await (await fetch(path)).text();
  const url = URL.createObjectURL(new Blob([text], { type: "text/javascript" }));
  try {
    return await import(url);
  } finally {
    URL.revokeObjectURL(url);
  }
}

window.hosts = {};
for (const [name, traits, how = {}] of specs) {
  const model = new Model(traits);
  const { default: widget } = await load(`../inloop/anywidget/${name}.mjs`, how.inline);
  await widget.initialize?.({ model });
  const el = document.getElementById(name);
  const cleanup = await widget.render({ model, el });
  window.hosts[name] = { model, cleanup };
}
document.body.dataset.hosted = "true";
