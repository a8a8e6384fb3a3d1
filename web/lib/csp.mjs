// Drawing under a strict Content-Security-Policy (`style-src 'self'`, no 'unsafe-inline').
//
// plotters' web font code measures a label by putting a <span> in the page and setting its
// font with `setAttribute("style", ...)`, which such a policy refuses: the span stays
// unstyled, the label is measured in the wrong font, and the charts are laid out from the
// wrong sizes. While the wasm draws, a style attribute set on a span goes through the CSSOM
// instead (`style.cssText`, which the policy allows), so the layout is the same with the
// policy or without it. Outside the call nothing is changed.

/** Runs `fn()` (synchronous) with span style attributes set through the CSSOM; returns its result. */
export function withCssomStyles(fn) {
  const proto = Element.prototype;
  const original = proto.setAttribute;
  proto.setAttribute = function setAttribute(name, value) {
    if (this instanceof HTMLSpanElement && String(name).toLowerCase() === "style") {
      this.style.cssText = String(value);
      return undefined;
    }
    return original.call(this, name, value);
  };
  try {
    return fn();
  } finally {
    proto.setAttribute = original;
  }
}
