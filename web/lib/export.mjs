// The widgets' exports: a file offered for download from a local blob (no request leaves
// the page), and CSV text.

/** Offers `blob` as a download named `name`. */
export function downloadBlob(blob, name) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  a.hidden = true;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

/** One CSV field: quoted when it holds a comma, a quote or a line break (RFC 4180). */
function field(v) {
  const s = v === null || v === undefined ? "" : String(v);
  return /[",\r\n]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
}

/** `rows` (arrays of fields) as CSV text, CRLF line ends (RFC 4180). */
export function toCsv(rows) {
  return rows.map((r) => r.map(field).join(",")).join("\r\n") + "\r\n";
}
