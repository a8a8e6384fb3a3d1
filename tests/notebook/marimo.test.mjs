// The widgets in marimo (pinned: requirements.txt), served by `marimo run` on 127.0.0.1:
// mo.ui.anywidget over each of the three classes renders them (marimo puts them in a
// shadow root, where the bundle brings the stylesheet itself), a slider move reaches
// Python (a cell reading the widget's value re-runs), marimo's theme is followed, and the
// page logs no console error.

import { after, before, test } from "node:test";
import assert from "node:assert/strict";
import { mkdir, mkdtemp, writeFile } from "node:fs/promises";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { freePort, launch, shotDir, startServer, stopServer, until, watchErrors } from "./host.mjs";

const APP = `import marimo

app = marimo.App()


@app.cell
def _():
    import marimo as mo
    from inloop_widgets import Clinic, FilterTrainer, TemperingLab
    return Clinic, FilterTrainer, TemperingLab, mo


@app.cell
def _(TemperingLab, mo):
    lab = mo.ui.anywidget(TemperingLab(kappa=1.0, particles=500))
    lab
    return (lab,)


@app.cell
def _(lab, mo):
    mo.md(f"python kappa: {lab.kappa}")
    return


@app.cell
def _(FilterTrainer, mo):
    trainer = mo.ui.anywidget(FilterTrainer())
    trainer
    return (trainer,)


@app.cell
def _(Clinic, mo):
    clinic = mo.ui.anywidget(Clinic(panels="controls,tiles,reliability"))
    clinic
    return (clinic,)


if __name__ == "__main__":
    app.run()
`;

let server = null;
let browser = null;
let dir = "";

before(async () => {
  dir = await mkdtemp(join(tmpdir(), "inloop-marimo-"));
  await writeFile(join(dir, "widgets.py"), APP);
  browser = await launch();
});

after(async () => {
  await browser?.close();
  await stopServer(server);
});

/** Serves the app with marimo's display theme `theme` (its user config); returns the URL. */
async function serve(theme) {
  await stopServer(server);
  const home = join(dir, theme);
  const config = join(home, ".config", "marimo");
  await mkdir(config, { recursive: true });
  await writeFile(join(config, "marimo.toml"), `[display]\ntheme = "${theme}"\n`);
  const port = await freePort();
  const url = `http://127.0.0.1:${port}/`;
  const env = { HOME: home, XDG_CONFIG_HOME: join(home, ".config"), MARIMO_SKIP_UPDATE_CHECK: "1" };
  server = await startServer("marimo", ["run", "widgets.py", "--headless", "--host", "127.0.0.1", "--port", String(port), "--no-token"], { env, cwd: dir, url });
  return url;
}

/** Waits for every widget of the page to be ready (Playwright's CSS reaches into shadow roots). */
async function allReady(page) {
  for (const tag of ["inloop-tempering", "inloop-trainer", "inloop-clinic"]) {
    const w = page.locator(tag);
    await w.scrollIntoViewIfNeeded({ timeout: 60000 });
    await page.locator(`${tag}[data-ready="true"]`).waitFor({ timeout: 60000 });
  }
  assert.equal(await page.locator(".inloop-widget[data-error]").count(), 0);
}

test("marimo: mo.ui.anywidget renders the three widgets, styled, and a slider move reaches Python", async () => {
  const url = await serve("light");
  const context = await browser.newContext({ viewport: { width: 1280, height: 1000 }, colorScheme: "light", reducedMotion: "reduce" });
  const page = await context.newPage();
  const errors = watchErrors(page);
  try {
    await page.goto(url);
    await allReady(page);
    // Styled inside marimo's shadow root: the stylesheet's grid, not a bare flow of controls.
    const styled = await page.locator("inloop-tempering").evaluate((w) => getComputedStyle(w.querySelector(".tiles")).display);
    assert.equal(styled, "grid", "the widgets' stylesheet did not reach the shadow root");
    assert.equal(await page.locator("inloop-tempering").getAttribute("data-theme"), "light");
    const slider = page.locator('inloop-tempering input[type="range"]');
    await slider.focus();
    for (let k = 0; k < 5; k++) await page.keyboard.press("ArrowRight");
    await page.getByText("python kappa: 1.12").waitFor({ timeout: 30000 });
    await page.locator("inloop-tempering").screenshot({ path: join(shotDir, "marimo-tempering.png") });
    await page.locator("inloop-clinic").screenshot({ path: join(shotDir, "marimo-clinic.png") });
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test("marimo: the widgets follow marimo's dark theme", async () => {
  const url = await serve("dark");
  const context = await browser.newContext({ viewport: { width: 1280, height: 1000 }, colorScheme: "light", reducedMotion: "reduce" });
  const page = await context.newPage();
  const errors = watchErrors(page);
  try {
    await page.goto(url);
    await allReady(page);
    await until(page, "marimo's dark theme on the body", () => document.body.classList.contains("dark-theme"));
    const themes = await page.locator(".inloop-widget").evaluateAll((ws) => ws.map((w) => w.dataset.theme));
    assert.deepEqual(themes, ["dark", "dark", "dark"]);
    await page.locator("inloop-tempering").screenshot({ path: join(shotDir, "marimo-tempering-dark.png") });
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});
