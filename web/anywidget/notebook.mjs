// The notebook bundle's entry: tools/notebook/bundle.mjs builds it, with everything it
// imports, into one self-contained ES module (the wasm and the workers' code inside, see
// lib/assets.mjs) that the Python package (python/inloop_widgets) gives its three widget
// classes as `_esm`. The element it renders is the one the model's `_element` trait names.

import { WIDGETS, anywidget, showFailure } from "./common.mjs";

export default {
  initialize() {},
  render({ model, el }) {
    const attempt = () => {
      const tag = model.get("_element");
      if (!(tag in WIDGETS)) {
        return showFailure(el, new Error(`the _element trait is "${tag}", not one of ${Object.keys(WIDGETS).join(", ")}`), attempt);
      }
      return anywidget(tag).render({ model, el });
    };
    return attempt();
  },
};
