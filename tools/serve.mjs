// A small static file server for the page: `./build.sh serve` runs it, and the browser
// tests start it in-process.
//
//   node tools/serve.mjs [--port N] [--csp] [ROOT]   (default port 8000, default root web/)
//
// --csp (or INLOOP_CSP=1 in the environment) sends every response with the strict
// Content-Security-Policy the page must run under (STRICT_CSP): scripts, styles, workers,
// images and connections from this origin only, wasm compiled but no eval, no inline
// script or style.
//
// It listens on 127.0.0.1 only, serves regular files under ROOT with the MIME types the
// page needs (a .wasm must be application/wasm for streaming compilation), answers
// "/dir/" with its index.html, refuses every path that leaves ROOT (also through a
// symbolic link), lists no directory, and sends `cache-control: no-store` so a rebuilt
// web/pkg is never served stale. GET and HEAD only.

import { createServer } from "node:http";
import { readFile, realpath, stat } from "node:fs/promises";
import { extname, resolve, sep } from "node:path";
import { fileURLToPath } from "node:url";

export const MIME = {
  ".html": "text/html; charset=utf-8",
  ".mjs": "text/javascript; charset=utf-8",
  ".js": "text/javascript; charset=utf-8",
  ".css": "text/css; charset=utf-8",
  ".json": "application/json",
  ".wasm": "application/wasm",
  ".png": "image/png",
  ".svg": "image/svg+xml",
};

const HOST = "127.0.0.1";

/** The strictest policy the page runs under (worker-src, img-src, connect-src fall back to default-src). */
export const STRICT_CSP = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; style-src 'self'";

/** The file under `root` (a real path) that `pathname` names, or null if it names none. */
async function resolveFile(root, pathname) {
  let path;
  try {
    path = decodeURIComponent(pathname);
  } catch {
    return null;
  }
  if (path.includes("\0") || !path.startsWith("/")) return null;
  if (path.endsWith("/")) path += "index.html";
  const inside = (p) => p === root || p.startsWith(root + sep);
  const file = resolve(root, "." + path);
  if (!inside(file)) return null;
  try {
    const real = await realpath(file);
    if (!inside(real) || !(await stat(real)).isFile()) return null;
    return real;
  } catch {
    return null;
  }
}

/**
 * Serves `root` on 127.0.0.1:`port` (0: any free port), every response under the
 * Content-Security-Policy `csp` if given (true: STRICT_CSP). Resolves to the listening
 * server and its base URL ("http://127.0.0.1:N/").
 */
export async function startServer({ root, port = 0, csp = null }) {
  const realRoot = await realpath(resolve(root));
  const policy = csp === true ? STRICT_CSP : csp || null;
  const server = createServer(async (req, res) => {
    const send = (status, body, type = "text/plain; charset=utf-8", extra = {}) => {
      const headers = { "content-type": type, "cache-control": "no-store", ...extra };
      if (policy) headers["content-security-policy"] = policy;
      res.writeHead(status, headers);
      res.end(req.method === "HEAD" ? undefined : body);
    };
    if (req.method !== "GET" && req.method !== "HEAD") return send(405, "method not allowed\n", undefined, { allow: "GET, HEAD" });
    const url = new URL(req.url, `http://${HOST}`);
    const file = await resolveFile(realRoot, url.pathname);
    if (!file) return send(404, "not found\n");
    let body;
    try {
      body = await readFile(file);
    } catch {
      return send(404, "not found\n");
    }
    send(200, body, MIME[extname(file).toLowerCase()] || "application/octet-stream", { "content-length": body.length });
  });
  await new Promise((ok, fail) => {
    server.once("error", fail);
    server.listen(port, HOST, () => {
      server.off("error", fail);
      ok();
    });
  });
  return { server, url: `http://${HOST}:${server.address().port}/` };
}

async function main(argv) {
  let port = 8000;
  let csp = process.env.INLOOP_CSP === "1";
  let root = resolve(fileURLToPath(new URL("../web", import.meta.url)));
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === "--port") port = argv[++i];
    else if (a.startsWith("--port=")) port = a.slice("--port=".length);
    else if (a === "--csp") csp = true;
    else if (!a.startsWith("-")) root = resolve(a);
    else throw new Error(`unknown argument '${a}'`);
  }
  if (!/^[0-9]+$/.test(String(port)) || Number(port) > 65535) throw new Error(`port must be a number, got '${port}'`);
  const { url } = await startServer({ root, port: Number(port), csp });
  console.log(csp ? `${url} (Content-Security-Policy: ${STRICT_CSP})` : url);
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  main(process.argv.slice(2)).catch((e) => {
    const hint = e.code === "EADDRINUSE" ? " (the port is taken: try --port N)" : "";
    console.error(`serve: ${e.message}${hint}`);
    process.exit(1);
  });
}
