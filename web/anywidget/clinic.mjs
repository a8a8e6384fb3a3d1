// anywidget front end of <inloop-clinic>: traits sigma_hit, seed, row, panels, theme;
// written back: sigma_hit, seed and state ({ sigma, seed, shown }).
//
// The module has no static import: a host may inline its text (anywidget's `_esm` from a
// file, MyST's copied asset), and it then loads the package from the `inloop_url` trait
// (the URL of the package's directory); served from the package, it finds it by itself.
const TRAITS = [
  { trait: "sigma_hit", attr: "sigma-hit", state: "sigma", type: "number" },
  { trait: "seed", attr: "seed", state: "seed", type: "number" },
  { trait: "row", attr: "row", type: "string" },
];

/** The package's directory: the inloop_url trait, else this module's parent directory. */
function packageUrl(model) {
  const given = model.get("inloop_url");
  if (given) return new URL(given, document.baseURI).href.replace(/\/?$/, "/");
  try {
    return new URL("../", import.meta.url).href;
  } catch {
    throw new Error("this module was loaded from its text alone: set the inloop_url trait to the URL of the inloop-widgets package's directory");
  }
}

export default {
  initialize() {},
  async render({ model, el }) {
    const { anywidget } = await import(new URL("anywidget/common.mjs", packageUrl(model)).href);
    return anywidget("inloop-clinic", TRAITS).render({ model, el });
  },
};
