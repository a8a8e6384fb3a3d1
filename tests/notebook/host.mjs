// What the notebook tests share: a free port, a server process started from the venv and
// stopped after the file's tests, one headless Chromium, and the page checks (console
// errors, screenshots).
//
//   NOTEBOOK_VENV=target/notebook-venv CHROMIUM=/usr/bin/chromium npm test   (./build.sh test --only notebook)

import { spawn } from "node:child_process";
import { createServer } from "node:net";
import { mkdir } from "node:fs/promises";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const here = dirname(fileURLToPath(import.meta.url));
export const VENV = resolve(process.env.NOTEBOOK_VENV || join(here, "../../target/notebook-venv"));
const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";
export const shotDir = join(here, "screenshots");

/** A port free on 127.0.0.1 now. */
export function freePort() {
  return new Promise((ok, fail) => {
    const s = createServer();
    s.once("error", fail);
    s.listen(0, "127.0.0.1", () => {
      const { port } = s.address();
      s.close(() => ok(port));
    });
  });
}

/**
 * Starts `bin` of the venv with `args`; resolves once `ready(url)` answers (polled), with
 * the process and its output so far. Rejects with that output when it exits or times out.
 */
export async function startServer(bin, args, { env = {}, cwd, url, timeoutMs = 90000 }) {
  const proc = spawn(join(VENV, "bin", bin), args, { cwd, env: { ...process.env, ...env }, stdio: ["ignore", "pipe", "pipe"] });
  let log = "";
  proc.stdout.on("data", (d) => (log += d));
  proc.stderr.on("data", (d) => (log += d));
  let gone = false;
  const exited = new Promise((_, fail) =>
    proc.once("exit", (code) => {
      gone = true;
      fail(new Error(`${bin} exited (${code}):\n${log}`));
    }),
  );
  const deadline = Date.now() + timeoutMs;
  const poll = (async () => {
    while (Date.now() < deadline && !gone) {
      try {
        const r = await fetch(url);
        if (r.ok) return;
      } catch {
        // not listening yet
      }
      await new Promise((r) => setTimeout(r, 250));
    }
    throw new Error(`${bin} did not answer ${url} within ${timeoutMs} ms:\n${log}`);
  })();
  await Promise.race([poll, exited]);
  return { proc, log: () => log };
}

/** Ends a server process started here (its id only) and waits for it. */
export async function stopServer(server) {
  if (!server || server.proc.exitCode !== null) return;
  const gone = new Promise((ok) => server.proc.once("exit", ok));
  server.proc.kill("SIGTERM");
  const timer = setTimeout(() => server.proc.kill("SIGKILL"), 5000);
  await gone;
  clearTimeout(timer);
}

/** A headless Chromium (Debian's), as the browser tests start it. */
export async function launch() {
  await mkdir(shotDir, { recursive: true });
  return chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking", "--disable-component-update"],
  });
}

/** Collects the page's console errors and uncaught exceptions into the returned array. */
export function watchErrors(page) {
  const errors = [];
  page.on("console", (m) => {
    if (m.type() === "error") errors.push(`console: ${m.text()}`);
  });
  page.on("pageerror", (e) => errors.push(`pageerror: ${e.message}`));
  return errors;
}

/** Waits until `fn(arg)` in the page is truthy; a failure says `what`. */
export async function until(page, what, fn, arg, timeout = 30000) {
  try {
    await page.waitForFunction(fn, arg, { timeout, polling: 100 });
  } catch (e) {
    throw new Error(`${what}: ${e.message.split("\n")[0]}`);
  }
}
