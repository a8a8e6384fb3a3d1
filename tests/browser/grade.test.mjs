// The Clinic's "grade your own sensor" panel: the test data's files dropped on it are
// graded in the page (nothing uploaded), the tiles show the native report's numbers, and
// the files offered for download are byte for byte the `grade` example's
// (GRADE_NATIVE: its --out directory for tests/data's scan log under Chapter 10's score;
// under nav2's beside it with a -nav2 suffix, the pair file's with -pairs). Each kind of malformed file is refused with its file, line and
// field; a million-reading log streams with a progress bar and the page keeps running
// (GRADE_LARGE: `grade_data --large 125000`'s scans_large.csv).

import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { assertPainted, openWidget, pageTest, shotDir } from "./harness.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const data = resolve(here, "../data");
const NATIVE = process.env.GRADE_NATIVE;
const LARGE = process.env.GRADE_LARGE;
const OUTPUTS = [
  ["amcl", "amcl_calibrated.yaml"],
  ["model", "model.json"],
  ["json", "report.json"],
  ["md", "report.md"],
];
/** What a grade under nav2's score writes: no model file, the per-reading CSV instead. */
const NAV2_OUTPUTS = [
  ["amcl", "amcl_calibrated.yaml"],
  ["readings", "readings.csv"],
  ["json", "report.json"],
  ["md", "report.md"],
];

async function dataFile(name) {
  return { name, bytes: [...(await readFile(join(data, name)))] };
}

async function openPanel(page, base) {
  await page.goto(base + "index.html");
  const w = await openWidget(page, "inloop-clinic");
  const panel = w.locator('[data-grade="panel"]');
  await panel.scrollIntoViewIfNeeded();
  return panel;
}

/** Drops `files` ({name, bytes}) on the panel's drop zone, as a drag from the desktop does. */
async function drop(page, panel, files) {
  const before = await panel.getAttribute("data-files");
  const dt = await page.evaluateHandle((list) => {
    const dt = new DataTransfer();
    for (const f of list) dt.items.add(new File([new Uint8Array(f.bytes)], f.name));
    return dt;
  }, files);
  await panel.locator('[data-grade="drop"]').dispatchEvent("drop", { dataTransfer: dt });
  await filesTaken(panel, before);
}

/** Waits until the panel has taken the files of the last drop or choice. */
async function filesTaken(panel, before) {
  await panel.page().waitForFunction(
    (b) => document.querySelector('[data-grade="panel"]').dataset.files !== b,
    before,
  );
}

/** Clicks Grade and waits for the panel to finish (done or error). */
async function runGrade(panel, timeout = 120000) {
  await panel.locator('[data-grade="run"]:not([disabled])').click();
  return finished(panel, timeout);
}

/** Waits for a grade under way to finish; its state, done or error. */
async function finished(panel, timeout) {
  await panel.page().waitForSelector('[data-grade="panel"][data-state="done"], [data-grade="panel"][data-state="error"]', { timeout });
  return panel.getAttribute("data-state");
}

async function tiles(panel) {
  return panel.locator("[data-grade-tile]").evaluateAll((nodes) =>
    Object.fromEntries(nodes.map((n) => [n.dataset.gradeTile, n.textContent])),
  );
}

/** The tiles must show `row` of the native report at the page's precision. */
async function expectTiles(panel, row, what) {
  const t = await tiles(panel);
  const want = {
    sigma: `${row.claimed_sigma_hit.toFixed(4)} m`,
    nll: row.nll.toFixed(4),
    ece: row.ece.toFixed(4),
    chi2: row.pit_chi2.toFixed(1),
    p: row.pit_p_value.toFixed(3),
    validation: row.validation_nll.toFixed(4),
  };
  assert.deepEqual(t, want, `${what}: the page's tiles against the native report`);
}

/** Every download equals the native file of the same name, byte for byte. */
async function expectDownloads(page, panel, dir, outputs = OUTPUTS) {
  const offered = await panel.locator("[data-grade-download]").evaluateAll((n) => n.map((b) => b.dataset.gradeDownload).sort());
  assert.deepEqual(offered, outputs.map(([key]) => key).sort(), "the files offered for download");
  for (const [key, name] of outputs) {
    const [download] = await Promise.all([
      page.waitForEvent("download"),
      panel.locator(`[data-grade-download="${key}"]`).click(),
    ]);
    assert.equal(download.suggestedFilename(), name);
    const got = await readFile(await download.path());
    const want = await readFile(join(dir, name));
    assert.ok(got.equals(want), `${name}: the page's bytes differ from the native grade's`);
  }
}

pageTest("grade: dropped map, scan log and AMCL file give the native report byte for byte (Chapter 10's score)", async ({ page, base }) => {
  assert.ok(NATIVE, "set GRADE_NATIVE to the grade example's --out directory");
  const native = JSON.parse(await readFile(join(NATIVE, "report.json"), "utf8"));
  const panel = await openPanel(page, base);
  await drop(page, panel, await Promise.all(
    ["apartment.yaml", "apartment.pgm", "scans_clinic.csv", "amcl_hand_tuned.yaml"].map(dataFile),
  ));
  const roles = await panel.locator('[data-grade="file-list"] li').evaluateAll((n) => n.map((x) => x.dataset.role).sort());
  assert.deepEqual(roles, ["map", "model", "pgm", "scans"]);
  await panel.locator('[data-grade="score"]').selectOption("chapter10");
  assert.equal(await runGrade(panel), "done", await panel.locator('[data-grade="error"]').textContent());
  assert.equal(await panel.getAttribute("data-score"), "chapter10");
  // The written row is shown first; every row button shows its row.
  const written = native.rows.find((r) => r.id === native.written);
  await expectTiles(panel, written, `written row ${native.written}`);
  for (const row of native.rows) {
    await panel.locator(`button[data-grade-row="${row.id}"]`).click();
    assert.equal(await panel.locator(`button[data-grade-row="${row.id}"]`).getAttribute("aria-pressed"), "true");
    await expectTiles(panel, row, `row ${row.id}`);
  }
  const canvases = panel.locator("canvas");
  assert.equal(await canvases.count(), 2);
  for (let i = 0; i < 2; i++) await assertPainted(canvases.nth(i), `grade canvas ${i}`);
  assert.match(await panel.locator('[data-grade="em"]').textContent(), /Zero-weight trap: z_short started at exactly 0/);
  await expectDownloads(page, panel, NATIVE);
  await panel.locator(`button[data-grade-row="${native.written}"]`).click();
  await panel.screenshot({ path: join(shotDir, "clinic-grade.png") });
  // The model file the page wrote, dropped back as the model, grades as the written row.
  const modelJson = { name: "model.json", bytes: [...(await readFile(join(NATIVE, "model.json")))] };
  await drop(page, panel, [modelJson]);
  assert.equal(await runGrade(panel), "done", await panel.locator('[data-grade="error"]').textContent());
  await panel.locator('button[data-grade-row="given"]').click();
  await expectTiles(panel, written, "the written model, loaded back from model.json");
});

pageTest("grade: an AMCL file on a scan log is graded under nav2's own score by default, its files the command line's byte for byte", async ({ page, base }) => {
  assert.ok(NATIVE, "set GRADE_NATIVE to the grade example's --out directory");
  const dir = `${NATIVE}-nav2`;
  const native = JSON.parse(await readFile(join(dir, "report.json"), "utf8"));
  const panel = await openPanel(page, base);
  await drop(page, panel, await Promise.all(
    ["apartment.yaml", "apartment.pgm", "scans_clinic.csv", "amcl_hand_tuned.yaml"].map(dataFile),
  ));
  assert.equal(await runGrade(panel), "done", await panel.locator('[data-grade="error"]').textContent());
  assert.equal(await panel.getAttribute("data-score"), "nav2");
  assert.match(await panel.locator('[data-grade="status"]').textContent(), new RegExp(`under nav2's ${native.laser_model_type} score`));
  // nav2's rows carry their held-out report apart; the tiles show the same numbers.
  const view = (row) => ({ ...row.held_out, claimed_sigma_hit: row.model.sigma_hit, validation_nll: row.validation_nll });
  await expectTiles(panel, view(native.rows.find((r) => r.row === native.written)), `nav2, written row ${native.written}`);
  for (const row of native.rows) {
    await panel.locator(`button[data-grade-row="${row.row}"]`).click();
    await expectTiles(panel, view(row), `nav2 row ${row.row}`);
  }
  const canvases = panel.locator("canvas");
  for (let i = 0; i < 2; i++) await assertPainted(canvases.nth(i), `nav2 grade canvas ${i}`);
  const downstream = await panel.locator('[data-grade="downstream"]').textContent();
  assert.match(downstream, /1 \+ Σ pz³/);
  assert.ok(downstream.includes(`ESS ${native.downstream.given.ess_nav2.toFixed(2)}`), downstream);
  await expectDownloads(page, panel, dir, NAV2_OUTPUTS);
  await panel.locator(`button[data-grade-row="${native.written}"]`).click();
  await panel.screenshot({ path: join(shotDir, "clinic-grade-nav2.png") });
});

pageTest("grade: a pair file chosen with the file input gives the native report byte for byte", async ({ page, base }) => {
  assert.ok(NATIVE, "set GRADE_NATIVE to the grade example's --out directory");
  const dir = `${NATIVE}-pairs`;
  const native = JSON.parse(await readFile(join(dir, "report.json"), "utf8"));
  const panel = await openPanel(page, base);
  const before = await panel.getAttribute("data-files");
  await panel.locator('[data-grade="files"]').setInputFiles([join(data, "pairs_lidar.csv"), join(data, "amcl_hand_tuned.yaml")]);
  await filesTaken(panel, before);
  assert.equal(await runGrade(panel), "done", await panel.locator('[data-grade="error"]').textContent());
  await expectTiles(panel, native.rows.find((r) => r.id === native.written), "pairs, written row");
  await expectDownloads(page, panel, dir);
});

pageTest("grade: the slider's family and a typed beam model are the AMCL file's model, graded the same", async ({ page, base }) => {
  assert.ok(NATIVE, "set GRADE_NATIVE to the grade example's --out directory");
  // The hand-tuned AMCL file is the hand-tuned family at 5 cm, which is also these six numbers.
  const native = JSON.parse(await readFile(join(`${NATIVE}-pairs`, "report.json"), "utf8"));
  const given = native.rows.find((r) => r.id === "given");
  const panel = await openPanel(page, base);
  await drop(page, panel, [await dataFile("pairs_lidar.csv")]);
  for (const kind of ["hand_tuned", "typed"]) {
    await panel.locator('[data-grade="model-kind"]').selectOption(kind);
    assert.equal(await runGrade(panel), "done", await panel.locator('[data-grade="error"]').textContent());
    await panel.locator('button[data-grade-row="given"]').click();
    await expectTiles(panel, given, `the model chosen as ${kind}`);
  }
});

/** Each malformed file: its name, the edit that breaks it, and what the message must say. */
const FAULTS = [
  {
    what: "a missing column",
    file: "scans_clinic.csv",
    edit: (t) => t.replace("x,y,theta,", "x,y,"),
    message: /^scans_clinic\.csv line 2, column 'theta': the header has no such column/,
  },
  {
    what: "a non-numeric cell",
    file: "scans_clinic.csv",
    edit: (t) => t.replace(/\n(\d[^,\n]*),([^,\n]*),/, "\n$1,north,"),
    message: /^scans_clinic\.csv line 3, column 'y': "north" is not a number/,
  },
  {
    what: "a pose outside the map",
    file: "scans_clinic.csv",
    edit: (t) => t.replace(/\n(\d[^,\n]*),/, "\n42.5,"),
    message: /^scans_clinic\.csv line 3, column 'x': the pose \(42\.5, [0-9.]+\) lies outside the map apartment\.yaml/,
  },
  {
    what: "a ray count that disagrees with the angles",
    file: "scans_clinic.csv",
    edit: (t) => t.replace("split,r0,r1,r2,r3,r4,r5,r6,r7", "split,ranges").replace(/\n(\d[^\n]*)\n/, "\n$1,8\n"),
    message: /^scans_clinic\.csv line 3, column 'angle_max': angle_max [0-9.]+ implies 8 rays .* but the row has 9 ranges/,
  },
  {
    what: "a PGM whose size disagrees with its header",
    file: "apartment.pgm",
    edit: (b) => b.subarray(0, b.length - 200),
    message: /^apartment\.pgm line 2: PGM pixel data disagrees with the header's size: expected 32000 bytes .* found 31800 \(200 missing\)/,
  },
  {
    what: "a map YAML key of the wrong type",
    file: "apartment.yaml",
    edit: (t) => t.replace("resolution: 0.05", "resolution: [0.05]"),
    message: /^apartment\.yaml line 3: 'resolution' must be a positive number of metres per pixel/,
  },
  {
    what: "an AMCL key of the wrong type",
    file: "amcl_hand_tuned.yaml",
    edit: (t) => t.replace("z_hit: 0.92", "z_hit: high"),
    message: /^amcl_hand_tuned\.yaml line 13: expected a number for 'z_hit', got "high"/,
  },
];

pageTest("grade: each kind of malformed file is refused with its file, line and field", async ({ page, base }) => {
  const panel = await openPanel(page, base);
  const good = Object.fromEntries(await Promise.all(
    ["apartment.yaml", "apartment.pgm", "scans_clinic.csv", "amcl_hand_tuned.yaml"].map(async (n) => [n, await readFile(join(data, n))]),
  ));
  for (const fault of FAULTS) {
    const files = Object.entries(good).map(([name, bytes]) => {
      if (name !== fault.file) return { name, bytes: [...bytes] };
      const broken = name.endsWith(".pgm") ? fault.edit(bytes) : Buffer.from(fault.edit(bytes.toString("utf8")));
      return { name, bytes: [...broken] };
    });
    await drop(page, panel, files);
    assert.equal(await runGrade(panel), "error", `${fault.what}: the grade did not fail`);
    const text = await panel.locator('[data-grade="error"]').textContent();
    assert.match(text, fault.message, `${fault.what}: the message was ${text}`);
  }
  // A scan log without its map is named too, before anything runs.
  const before = await panel.getAttribute("data-files");
  await panel.locator('[data-grade="clear"]').click();
  await filesTaken(panel, before);
  await drop(page, panel, [await dataFile("scans_clinic.csv")]);
  assert.match(await panel.locator('[data-grade="status"]').textContent(), /needs its map/);
  assert.equal(await panel.locator('[data-grade="run"]').isDisabled(), true);
});

pageTest("grade: a ROS 2 bag or a CARMEN log dropped on the page is refused with the command that reads it", async ({ page, base }) => {
  const panel = await openPanel(page, base);
  const recordings = [
    ["tests/recording/rec_mcap", "rec_mcap.mcap"],
    ["tests/recording/rec_mcap", "metadata.yaml"],
    ["tests/recording/rec_sqlite3", "rec_sqlite3.db3"],
    ["tests/recording", "rec.clf"],
  ];
  for (const [dir, name] of recordings) {
    const bytes = [...(await readFile(join(here, "../..", dir, name)))];
    const before = await panel.getAttribute("data-files");
    const dt = await page.evaluateHandle(({ n, b }) => {
      const dt = new DataTransfer();
      dt.items.add(new File([new Uint8Array(b)], n));
      return dt;
    }, { n: name, b: bytes });
    await panel.locator('[data-grade="drop"]').dispatchEvent("drop", { dataTransfer: dt });
    await page.waitForFunction(() => !document.querySelector('[data-grade="error"]').hidden);
    const text = await panel.locator('[data-grade="error"]').textContent();
    assert.match(text, new RegExp(`^${name.replace(".", "\\.")}: ROS 2 bags and CARMEN logs are not read in the page; grade them with the command: cargo run --release -p inloop-lab --example grade -- --bag`), text);
    assert.equal(await panel.getAttribute("data-files"), before, `${name}: the file list changed`);
    await panel.locator('[data-grade="clear"]').click();
  }
});

pageTest("grade: a million-reading log streams with a progress bar and the page keeps running", async ({ page, base }) => {
  assert.ok(LARGE, "set GRADE_LARGE to grade_data --large's scans_large.csv");
  const panel = await openPanel(page, base);
  const before = await panel.getAttribute("data-files");
  await panel.locator('[data-grade="files"]').setInputFiles([
    join(data, "apartment.yaml"),
    join(data, "apartment.pgm"),
    join(data, "amcl_hand_tuned.yaml"),
    LARGE,
  ]);
  await filesTaken(panel, before);
  // Chapter 10's score: one pass over the log, whose streaming is what this test times.
  await panel.locator('[data-grade="score"]').selectOption("chapter10");
  // The page's own frames, timed from inside, while the Worker reads and grades.
  await page.evaluate(() => {
    window.__frames = { last: performance.now(), worst: 0, worstAt: "", count: 0, progress: [] };
    const tick = (now) => {
      const f = window.__frames;
      if (now - f.last > f.worst) {
        f.worst = now - f.last;
        f.worstAt = document.querySelector('[data-grade="status"]').textContent;
      }
      f.last = now;
      f.count += 1;
      const bar = document.querySelector('[data-grade="progress"]');
      if (bar && f.progress[f.progress.length - 1] !== bar.value) f.progress.push(bar.value);
      if (!f.stop) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
  // This machine's own frame gaps with nothing running, as the scale of a freeze here.
  await page.waitForTimeout(1500);
  const idleWorst = await page.evaluate(() => window.__frames.worst);
  await page.evaluate(() => Object.assign(window.__frames, { worst: 0, worstAt: "", count: 0 }));
  await panel.locator('[data-grade="run"]').click();
  await page.waitForFunction(() => /Reading scans_large\.csv: \d+%/.test(document.querySelector('[data-grade="status"]').textContent));
  const state = await finished(panel, 600000);
  const frames = await page.evaluate(() => {
    window.__frames.stop = true;
    return window.__frames;
  });
  assert.equal(state, "done", await panel.locator('[data-grade="error"]').textContent());
  const [download] = await Promise.all([
    page.waitForEvent("download"),
    panel.locator('[data-grade-download="json"]').click(),
  ]);
  const report = JSON.parse(await readFile(await download.path(), "utf8"));
  assert.equal(report.readings.graded, 1000000);
  const reading = frames.progress.filter((v) => v > 0 && v < 0.5);
  assert.ok(reading.length >= 5, `the progress bar moved only through ${reading} while reading`);
  assert.ok(frames.progress.some((v) => v > 0.5 && v < 1), "no progress shown while grading");
  // The Worker reads and grades; the page's thread only takes its progress messages, so a
  // gap of half a second between frames is the page blocked, not a slow machine: the bound
  // grows with this machine's own idle gaps (four times its worst) where those are longer.
  const freeze = Math.max(500, 4 * idleWorst);
  assert.ok(frames.worst < freeze, `the page froze for ${frames.worst.toFixed(0)} ms (${frames.count} frames), at "${frames.worstAt}"; bound ${freeze.toFixed(0)} ms (idle worst ${idleWorst.toFixed(0)} ms)`);
  console.log(`# a million readings: ${frames.count} frames, the longest gap ${frames.worst.toFixed(0)} ms (idle: ${idleWorst.toFixed(0)} ms), at "${frames.worstAt}"`);
}, { timeout: 900000 });

pageTest("grade: a grade under way can be cancelled", async ({ page, base }) => {
  assert.ok(LARGE, "set GRADE_LARGE to grade_data --large's scans_large.csv");
  const panel = await openPanel(page, base);
  const before = await panel.getAttribute("data-files");
  await panel.locator('[data-grade="files"]').setInputFiles([join(data, "apartment.yaml"), join(data, "apartment.pgm"), LARGE]);
  await filesTaken(panel, before);
  await panel.locator('[data-grade="run"]').click();
  await page.waitForFunction(() => /Reading scans_large\.csv: \d+%/.test(document.querySelector('[data-grade="status"]').textContent));
  await panel.locator('[data-grade="cancel"]').click();
  assert.equal(await panel.getAttribute("data-state"), "idle");
  assert.equal(await panel.locator('[data-grade="status"]').textContent(), "Grade cancelled.");
  assert.equal(await panel.locator('[data-grade="run"]').isDisabled(), false);
  assert.equal(await panel.locator('[data-grade="cancel"]').isHidden(), true);
});
