// Widget state in the URL hash: "trainer.lr=0.05&clinic.sigma=0.05".
//
// Every widget owns the keys under its prefix (its `ns`) and leaves the others alone.
// The hash is rewritten with history.replaceState, so no navigation and no history entry.

/** The hash as a Map of decoded keys to decoded values (parts without "=" are skipped). */
export function readHash() {
  const map = new Map();
  const raw = location.hash.replace(/^#/, "");
  if (!raw) return map;
  for (const part of raw.split("&")) {
    const eq = part.indexOf("=");
    if (eq < 0) continue;
    map.set(decodeURIComponent(part.slice(0, eq)), decodeURIComponent(part.slice(eq + 1)));
  }
  return map;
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

/** Replaces every `ns.*` key by `entries` (other widgets' keys are kept). */
export function saveNamespace(ns, entries) {
  const map = withoutNamespace(ns);
  for (const [k, v] of Object.entries(entries)) map.set(`${ns}.${k}`, String(v));
  writeHash(map);
}

/** Removes every `ns.*` key (other widgets' keys are kept). */
export function clearNamespace(ns) {
  writeHash(withoutNamespace(ns));
}
