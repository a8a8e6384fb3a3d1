// anywidget front end of <inloop-trainer>: traits lr, cheat, seed, panels, theme;
// written back: lr, cheat, seed and state ({ lr, cheat, seed }).
//
// The module has no static import: a host may inline its text (anywidget's `_esm` from a
// file, MyST's copied asset), and it then loads the package from the `inloop_url` trait
// (the URL of the package's directory); served from the package, it finds it by itself.
const TRAITS = [
  { trait: "lr", attr: "lr", state: "lr", type: "number" },
  { trait: "cheat", attr: "cheat", state: "cheat", type: "string" },
  { trait: "seed", attr: "seed", state: "seed", type: "number" },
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
    return anywidget("inloop-trainer", TRAITS).render({ model, el });
  },
};
