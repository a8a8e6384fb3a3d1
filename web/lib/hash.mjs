// Widget state in the URL hash: "trainer.lr=0.05&clinic.sigma=0.05".
//
// Every widget owns the keys under its prefix (its `ns`) and leaves the others alone.
// The hash is rewritten with history.replaceState, so no navigation and no history entry,
// and never while it holds a part without "=" (a heading anchor, as a book's links make):
// the host's fragment stays, and the widget keeps its state in memory meanwhile.
//
// A shared link is untrusted input: a part whose percent-encoding is malformed
// ("clinic.sigma=%E0%A4%A", a lone "%") is skipped, never thrown, and reported by
// `malformedParts()` so the widget it names (or the page) can say it was ignored.

/** The longest part of the hash a note quotes (a link may hold megabytes). */
export const QUOTE_MAX = 60;

/** `s` cut to QUOTE_MAX characters, with an ellipsis when cut. */
export function quote(s) {
  return s.length <= QUOTE_MAX ? s : `${s.slice(0, QUOTE_MAX)}…`;
}

function decode(s) {
  try {
    return decodeURIComponent(s);
  } catch {
    return null;
  }
}

/**
 * The hash split into parts with "=": `{ entries: Map of decoded key -> decoded value,
 * malformed: [{ raw, ns }] }`, where `ns` is the prefix before the first "." of the raw
 * key (what widget the part was meant for), or "" when it has none.
 */
function parseHash() {
  const entries = new Map();
  const malformed = [];
  const raw = location.hash.replace(/^#/, "");
  if (!raw) return { entries, malformed };
  for (const part of raw.split("&")) {
    const eq = part.indexOf("=");
    if (eq < 0) continue;
    const key = decode(part.slice(0, eq));
    const value = decode(part.slice(eq + 1));
    if (key === null || value === null) {
      const rawKey = part.slice(0, eq);
      const dot = rawKey.indexOf(".");
      malformed.push({ raw: part, ns: dot > 0 ? rawKey.slice(0, dot) : "" });
      continue;
    }
    entries.set(key, value);
  }
  return { entries, malformed };
}

/** The hash as a Map of decoded keys to decoded values (parts without "=" or with malformed percent-encoding are skipped). */
export function readHash() {
  return parseHash().entries;
}

/** The parts of the hash that were skipped for malformed percent-encoding, as `{ raw, ns }`. */
export function malformedParts() {
  return parseHash().malformed;
}

/** Replaces the hash with `map` (an empty map removes it). */
export function writeHash(map) {
  const parts = [];
  for (const [k, v] of map) parts.push(`${encodeURIComponent(k)}=${encodeURIComponent(v)}`);
  const hash = parts.length ? "#" + parts.join("&") : "";
  history.replaceState(null, "", location.pathname + location.search + hash);
}

/** The value of `ns.key` in the hash, or undefined. */
export function readKey(ns, key) {
  return readHash().get(`${ns}.${key}`);
}

function withoutNamespace(ns) {
  const map = readHash();
  for (const key of [...map.keys()]) if (key.startsWith(ns + ".")) map.delete(key);
  return map;
}

/** Whether the hash holds a part without "=": a fragment of the host's (a heading anchor), not a widget's state. */
export function hasAnchor() {
  const raw = location.hash.replace(/^#/, "");
  return raw !== "" && raw.split("&").some((part) => part !== "" && !part.includes("="));
}

/**
 * Replaces every `ns.*` key by `entries` (other widgets' keys are kept; malformed parts are
 * dropped). Returns false, writing nothing, while the hash holds a heading anchor.
 */
export function saveNamespace(ns, entries) {
  if (hasAnchor()) return false;
  const map = withoutNamespace(ns);
  for (const [k, v] of Object.entries(entries)) map.set(`${ns}.${k}`, String(v));
  writeHash(map);
  return true;
}

/** Removes every `ns.*` key (other widgets' keys are kept; malformed parts are dropped); not while the hash holds a heading anchor. */
export function clearNamespace(ns) {
  if (hasAnchor()) return false;
  writeHash(withoutNamespace(ns));
  return true;
}

/** This page's URL with `entries` (a Map or object of key -> value) as the `ns.*` state in its hash, and nothing else there: the link Copy link gives when the address bar does not carry the state. */
export function stateUrl(ns, entries) {
  const pairs = entries instanceof Map ? [...entries] : Object.entries(entries);
  const parts = pairs.map(([k, v]) => `${encodeURIComponent(`${ns}.${k}`)}=${encodeURIComponent(String(v))}`);
  return location.origin + location.pathname + location.search + (parts.length ? "#" + parts.join("&") : "");
}
