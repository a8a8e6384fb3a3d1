// DOM helpers shared by the widgets: element creation, number formatting, unique ids.

let uid = 0;

/** A page-unique id: `${prefix}-N`, N counting up over every widget on the page. */
export function nextId(prefix) {
  uid += 1;
  return `${prefix}-${uid}`;
}

/**
 * Creates `<tag>` with `attrs` and `children`. Attribute values undefined, null or false
 * are skipped and true becomes an empty attribute; "text" sets textContent and "class"
 * sets className.
 */
export function el(tag, attrs = {}, children = []) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === null || v === false) continue;
    if (k === "text") node.textContent = v;
    else if (k === "class") node.className = v;
    else node.setAttribute(k, v === true ? "" : String(v));
  }
  for (const child of children) node.append(child);
  return node;
}

/** Sets `node`'s text, touching the DOM only when it changes (a redraw on every frame or
 * slider move then relays out only what changed). */
export function setText(node, text) {
  if (node.textContent !== text) node.textContent = text;
}

/** Sets an attribute, touching the DOM only when its value changes. */
export function setAttr(node, name, value) {
  if (node.getAttribute(name) !== value) node.setAttribute(name, value);
}

/** `value` with `digits` decimals, or "–" for anything but a finite number. */
export function fmt(value, digits) {
  if (typeof value !== "number" || !Number.isFinite(value)) return "–";
  return value.toFixed(digits);
}

/** A fraction as a percentage with `digits` decimals, or "–" for anything but a finite number. */
export function pct(value, digits = 1) {
  if (typeof value !== "number" || !Number.isFinite(value)) return "–";
  // F3's predicted fractions reach 1e-5 and below: keep them readable, not "0.0%".
  if (value > 0 && 100 * value < 0.05) return (100 * value).toExponential(1) + "%";
  return (100 * value).toFixed(digits) + "%";
}
