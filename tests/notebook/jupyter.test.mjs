// The widgets in a real JupyterLab (pinned: requirements.txt) with the wheel ./build.sh
// built, pip-installed into the venv: a notebook of three lines per widget, run by the
// page, shows all three; then each sync case of issue 24 is driven from the page
// (Playwright) and from Python (the kernel the notebook runs), with the keyboard inside
// JupyterLab's command mode, its light and dark themes, a failed start shown in the output
// with a Retry, and no console error all along.

import { after, before, test } from "node:test";
import assert from "node:assert/strict";
import { mkdtemp, mkdir, writeFile } from "node:fs/promises";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { freePort, launch, shotDir, startServer, stopServer, until, watchErrors } from "./host.mjs";

const data = resolve(dirname(fileURLToPath(import.meta.url)), "../data");

/** The notebook: the import, then three lines per widget (a second view of the lab last). */
const CELLS = [
  "from inloop_widgets import Clinic, FilterTrainer, TemperingLab",
  "t = TemperingLab(kappa=1.0, particles=500)\nt",
  "r = FilterTrainer()\nr",
  'c = Clinic(panels="controls,rows,tiles,reliability,grade")\nc',
  "display(t)  # a second view of the same lab",
];

function notebook() {
  return JSON.stringify({
    nbformat: 4,
    nbformat_minor: 5,
    metadata: { kernelspec: { name: "python3", display_name: "Python 3", language: "python" } },
    cells: CELLS.map((source, i) => ({ cell_type: "code", id: `cell-${i}`, metadata: {}, execution_count: null, outputs: [], source })),
  });
}

/** JupyterLab's user settings for the test: no news or update checks, no windowing. */
const SETTINGS = {
  "@jupyterlab/apputils-extension/notification.jupyterlab-settings": { fetchNews: "false", checkForUpdates: false },
  "@jupyterlab/notebook-extension/tracker.jupyterlab-settings": { windowingMode: "none" },
  "@jupyterlab/apputils-extension/themes.jupyterlab-settings": { theme: "JupyterLab Light" },
};

let server = null;
let browser = null;
let page = null;
let errors = [];
let base = "";
const token = `inloop-${process.pid}`;

before(async () => {
  const dir = await mkdtemp(join(tmpdir(), "inloop-jupyter-"));
  const root = join(dir, "notebooks");
  await mkdir(root);
  await writeFile(join(root, "widgets.ipynb"), notebook());
  for (const [file, value] of Object.entries(SETTINGS)) {
    const [pkg, name] = file.split("/").slice(-2);
    const folder = join(dir, "settings", file.split("/")[0], pkg);
    await mkdir(folder, { recursive: true });
    await writeFile(join(folder, name), JSON.stringify(value));
  }
  const port = await freePort();
  // Under a JupyterHub-like prefix: the bundle assumes no path.
  base = `http://127.0.0.1:${port}/user/inloop/`;
  const env = {
    JUPYTER_CONFIG_DIR: join(dir, "config"),
    JUPYTER_RUNTIME_DIR: join(dir, "runtime"),
    JUPYTERLAB_SETTINGS_DIR: join(dir, "settings"),
    JUPYTERLAB_WORKSPACES_DIR: join(dir, "workspaces"),
    IPYTHONDIR: join(dir, "ipython"),
  };
  const args = [
    "lab", "--no-browser", "--ip=127.0.0.1", `--port=${port}`, `--IdentityProvider.token=${token}`,
    `--ServerApp.root_dir=${root}`, "--ServerApp.base_url=/user/inloop/", "--expose-app-in-browser", "--ServerApp.port_retries=0",
    // A CI machine runs as root.
    ...(process.getuid?.() === 0 ? ["--allow-root"] : []),
  ];
  server = await startServer("jupyter", args, { env, cwd: root, url: `${base}api/status?token=${token}` });
  browser = await launch();
  const context = await browser.newContext({ viewport: { width: 1280, height: 1000 }, colorScheme: "light", reducedMotion: "reduce" });
  page = await context.newPage();
  errors = watchErrors(page);
  // The first wasm instantiation fails once: a failed start must show in the output.
  await page.addInitScript(() => {
    const real = WebAssembly.instantiateStreaming;
    let failures = 1;
    WebAssembly.instantiateStreaming = function (...args) {
      if (failures > 0) {
        failures -= 1;
        return Promise.reject(new TypeError("wasm blocked once by the test"));
      }
      return real.apply(this, args);
    };
  });
});

after(async () => {
  await browser?.close();
  await stopServer(server);
});

/** Runs `code` in the notebook's kernel; resolves with what it printed (a Python error rejects). */
function py(code) {
  return page.evaluate(async (code) => {
    const kernel = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
    const future = kernel.requestExecute({ code, store_history: false });
    let out = "";
    let error = null;
    future.onIOPub = (msg) => {
      const c = msg.content;
      if (msg.header.msg_type === "stream") out += c.text;
      if (msg.header.msg_type === "error") error = `${c.ename}: ${c.evalue}`;
    };
    await future.done;
    if (error) throw new Error(error);
    return out.trim();
  }, code);
}

const cell = (i) => page.locator(".jp-Notebook .jp-Cell").nth(i);
const lab = (i) => cell(i === 0 ? 1 : 4).locator("inloop-tempering");
const kappaShown = (w) => w.locator(".control.slider output").textContent();

/** Waits until both views of the lab show kappa `text`. */
async function bothShow(text) {
  await until(page, `both views show kappa ${text}`, (text) => {
    const shown = [...document.querySelectorAll("inloop-tempering .control.slider output")].map((o) => o.textContent);
    return shown.length === 2 && shown.every((s) => s === text);
  }, text);
}

/** Waits until Python's `expr` prints `want`. */
async function pythonHas(expr, want) {
  const deadline = Date.now() + 20000;
  let got;
  while (Date.now() < deadline) {
    got = await py(`print(${expr})`);
    if (got === want) return;
    await new Promise((r) => setTimeout(r, 200));
  }
  assert.equal(got, want, `Python's ${expr}`);
}

test("JupyterLab: pip-installed, a notebook of three lines per widget shows all three; each sync case holds", async (t) => {
  await page.goto(`${base}lab/tree/widgets.ipynb?token=${token}`);
  await until(page, "the notebook and its kernel", () => {
    const w = window.jupyterapp?.shell?.currentWidget;
    return w?.sessionContext?.session?.kernel?.connectionStatus === "connected" && w.sessionContext.session.kernel.status === "idle";
  }, undefined, 90000);
  // Whatever the kernel reports outside the test's own requests (a TraitError from a
  // front-end update lands in JupyterLab's Log Console): collected, must stay empty.
  await page.evaluate(() => {
    window.__kernelErrors = [];
    const kernel = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
    kernel.iopubMessage.connect((_, msg) => {
      const type = msg.header.msg_type;
      if (type === "error" || (type === "stream" && msg.content.name === "stderr")) window.__kernelErrors.push(JSON.stringify(msg.content).slice(0, 400));
    });
  });
  await page.evaluate(() => window.jupyterapp.commands.execute("notebook:run-all-cells"));

  await t.test("a failed start shows its message and a Retry in the output, and Retry recovers", async () => {
    await until(page, "a widget's error box", () => document.querySelector(".inloop-widget[data-error] .widget-error:not([hidden])"), undefined, 60000);
    const text = await page.locator(".inloop-widget[data-error] .widget-error-text").first().textContent();
    assert.match(text, /This widget hit a problem: .*wasm blocked once by the test/);
    const shot = join(shotDir, "jupyter-error.png");
    await page.locator(".inloop-widget[data-error]").first().screenshot({ path: shot });
    for (const w of await page.locator(".inloop-widget[data-error]").all()) await w.locator('[data-action="retry"]').click();
  });

  await t.test("all three widgets start, with no error", async () => {
    for (const i of [1, 2, 3, 4]) await cell(i).scrollIntoViewIfNeeded();
    for (const sel of ["inloop-tempering", "inloop-trainer", "inloop-clinic"]) {
      for (const w of await page.locator(sel).all()) {
        await w.scrollIntoViewIfNeeded();
        await w.locator("xpath=.").evaluate((el) => new Promise((ok) => {
          const done = () => el.dataset.ready === "true" && !el.dataset.error;
          if (done()) return ok();
          new MutationObserver((_, o) => done() && (o.disconnect(), ok())).observe(el, { attributes: true });
        }));
      }
    }
    assert.equal(await page.locator("inloop-tempering").count(), 2);
    assert.equal(await page.locator(".inloop-widget[data-error]").count(), 0);
    await cell(1).screenshot({ path: join(shotDir, "jupyter-tempering.png") });
    await cell(3).screenshot({ path: join(shotDir, "jupyter-clinic.png") });
    // Started: the widgets' own defaults reached Python, each in its trait's type.
    await pythonHas("t.kappa, type(t.state['kappa']).__name__, type(t.state['seed']).__name__", "1.0 float int");
    await pythonHas("type(r.lr).__name__, r.cheat, type(r.state['cheat']).__name__", "float False bool");
    await pythonHas("type(c.sigma_hit).__name__, c.state['shown']", "float slider");
    await py("log = []\nt.observe(lambda ch: log.append((ch.name, ch.new)), names=['kappa', 'seed'])");
  });

  await t.test("arrow keys move a focused slider inside JupyterLab's command mode, not the cell selection", async () => {
    const slider = lab(0).locator('input[type="range"]');
    const activeCell = () => page.evaluate(() => window.jupyterapp.shell.currentWidget.content.activeCellIndex);
    await page.evaluate(() => window.jupyterapp.commands.execute("notebook:enter-command-mode"));
    await slider.focus();
    const before = await activeCell();
    for (let k = 0; k < 5; k++) await page.keyboard.press("ArrowRight");
    await page.keyboard.press("ArrowUp");
    await page.keyboard.press("ArrowDown");
    assert.equal(await activeCell(), before, "an arrow key moved JupyterLab's cell selection");
    assert.equal(await kappaShown(lab(0)), "1.12", "five ArrowRight steps of 0.01 in log10 kappa");
    // The check can fail: without the mark, JupyterLab takes ArrowRight from the slider.
    await slider.evaluate((s) => s.removeAttribute("data-lm-suppress-shortcuts"));
    await page.keyboard.press("ArrowRight");
    assert.equal(await kappaShown(lab(0)), "1.12", "JupyterLab no longer takes the arrow keys: the check above proves nothing");
    await slider.evaluate((s) => s.setAttribute("data-lm-suppress-shortcuts", ""));
  });

  /** kappa as the slider shows it after `k` steps of 0.01 in log10 from 1 (a number). */
  const stepped = (k) => Number((10 ** (k / 100)).toFixed(2));
  /** The repr Python prints for a list of (name, value) pairs: kappa a float, seed an int. */
  const pyList = (entries) => `[${entries.map(([n, v]) => `('${n}', ${n === "kappa" && Number.isInteger(v) ? v.toFixed(1) : v})`).join(", ")}]`;

  /**
   * Presses `key` on view `v`'s slider and waits until Python holds the kappa it shows
   * (`k` steps of 0.01 in log10 from 1). ipywidgets sends at most one update at a time and
   * merges those made meanwhile, so each press is awaited: then each is one change.
   */
  async function press(v, key, k) {
    await lab(v).locator('input[type="range"]').focus();
    await page.keyboard.press(key);
    await bothShow(stepped(k).toFixed(2));
    await pythonHas("t.kappa", String(stepped(k)));
  }
  const log = () => py("print(log)");

  await t.test("each change made in the page arrives in Python once (no echo)", async () => {
    await pythonHas("t.kappa", "1.12");
    await py("log.clear()");
    await press(0, "ArrowRight", 6);
    await press(0, "ArrowLeft", 5);
    await new Promise((r) => setTimeout(r, 500));
    assert.equal(await log(), pyList([["kappa", stepped(6)], ["kappa", stepped(5)]]));
  });

  await t.test("a value chosen in the page persists when Python sets another trait", async () => {
    await py("log.clear()\nt.seed = 7");
    await until(page, "both views on seed 7", () => [...document.querySelectorAll("inloop-tempering output.seed")].every((o) => o.dataset.seed === "7"));
    await new Promise((r) => setTimeout(r, 500));
    await bothShow("1.12");
    await pythonHas("t.kappa", "1.12");
    assert.equal(await log(), pyList([["seed", 7]]), "Python saw more than its own seed change");
  });

  await t.test("a trait set from Python applies, even to the value it had at the start", async () => {
    await py("log.clear()\nt.kappa = 1.0");
    await bothShow("1.00");
    await new Promise((r) => setTimeout(r, 500));
    await pythonHas("t.kappa, t.state['kappa']", "1.0 1.0");
    assert.equal(await log(), pyList([["kappa", 1]]));
  });

  await t.test("two views of one model stay equal without resetting each other", async () => {
    await py("log.clear()");
    for (const k of [-1, -2, -3]) await press(1, "ArrowLeft", k);
    await pythonHas("t.kappa, t.seed", "0.93 7");
    // The first view was not put back to its own earlier value, nor its seed.
    assert.equal(await lab(0).locator("output.seed").getAttribute("data-seed"), "7");
    await press(0, "ArrowRight", -2);
    assert.equal(await lab(1).locator("output.seed").getAttribute("data-seed"), "7");
    await new Promise((r) => setTimeout(r, 500));
    assert.equal(await log(), pyList([-1, -2, -3, -2].map((k) => ["kappa", stepped(k)])));
  });

  await t.test("the trainer's cheat box reaches Python as a bool, and Python's lr applies", async () => {
    const trainer = page.locator("inloop-trainer");
    await trainer.locator('input[type="checkbox"]').check();
    await pythonHas("r.cheat, r.state['cheat']", "True True");
    await py("r.lr = 0.02");
    await until(page, "the trainer at lr 0.020", () => document.querySelector("inloop-trainer .control.slider output")?.textContent === "0.020");
    assert.equal(await trainer.locator('input[type="checkbox"]').isChecked(), true, "Python's lr undid the reader's cheat box");
    const c = page.locator("inloop-clinic");
    await py("c.sigma_hit = 0.08");
    await until(page, "the clinic at 8.0 cm", () => document.querySelector("inloop-clinic .control.slider output")?.textContent === "8.0 cm");
    await pythonHas("c.state['sigma']", "0.08");
    assert.equal(await c.getAttribute("data-error"), null);
  });

  await t.test("the Clinic's grade runs in its worker, started from the bundle's blob: URL", async () => {
    const panel = page.locator('inloop-clinic [data-grade="panel"]');
    await panel.scrollIntoViewIfNeeded();
    const before = await panel.getAttribute("data-files");
    const files = ["apartment.yaml", "apartment.pgm", "scans_clinic.csv", "amcl_hand_tuned.yaml"].map((f) => join(data, f));
    await panel.locator('[data-grade="files"]').setInputFiles(files);
    await until(page, "the grade panel took the files", (b) => document.querySelector('[data-grade="panel"]').dataset.files !== b, before);
    await panel.locator('[data-grade="run"]:not([disabled])').click();
    await page.waitForSelector('[data-grade="panel"][data-state="done"], [data-grade="panel"][data-state="error"]', { timeout: 180000 });
    const status = await panel.locator('[data-grade="status"]').textContent();
    assert.equal(await panel.getAttribute("data-state"), "done", `the grade ended: ${status}`);
    // Its numbers are held to the native grade on the chapter's page (tests/browser/grade.test.mjs);
    // here every tile is filled in by the worker.
    const tiles = await panel.locator("[data-grade-tile]").allTextContents();
    assert.ok(tiles.length >= 6 && tiles.every((x) => /\d/.test(x)), `tiles: ${tiles.join(" | ")}`);
    await panel.screenshot({ path: join(shotDir, "jupyter-grade.png") });
  });

  await t.test("the widgets follow JupyterLab's theme and switch with it", async () => {
    const themes = () => page.evaluate(() => [...document.querySelectorAll(".inloop-widget")].map((w) => w.dataset.theme));
    assert.deepEqual(await themes(), ["light", "light", "light", "light"]);
    await page.evaluate(() => window.jupyterapp.commands.execute("apputils:change-theme", { theme: "JupyterLab Dark" }));
    await until(page, "JupyterLab Dark and dark widgets", () =>
      document.body.dataset.jpThemeLight === "false" && [...document.querySelectorAll(".inloop-widget")].every((w) => w.dataset.theme === "dark"),
    undefined, 30000);
    await cell(1).scrollIntoViewIfNeeded();
    await cell(1).screenshot({ path: join(shotDir, "jupyter-tempering-dark.png") });
    await page.evaluate(() => window.jupyterapp.commands.execute("apputils:change-theme", { theme: "JupyterLab Light" }));
    await until(page, "back to light", () => [...document.querySelectorAll(".inloop-widget")].every((w) => w.dataset.theme === "light"), undefined, 30000);
  });

  await t.test("no console error and no error in the kernel", async () => {
    assert.deepEqual(errors, []);
    assert.deepEqual(await page.evaluate(() => window.__kernelErrors), []);
  });
});
