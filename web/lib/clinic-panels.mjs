// The Calibration Clinic's result panels, which elements/clinic.mjs builds and fills from
// its worker's numbers: the clinic table (each figure with its bootstrap interval and its
// spread over the robustness seeds), Exercise 5's two optimal widths with their marks on
// the slider's track, the chapter's claims register, and what the canvases and the live
// summary say of a snapshot. DOM and text only: no wasm, no worker.

import { el, fmt } from "./dom.mjs";

/** The table's column headers after the model's (each cell's data-label, for the phone layout). */
const HEADERS = ["claimed σ_hit", "held-out NLL", "ECE", "PIT χ²", "ESS after update", "posterior error"];

/** A claim's figure as the README prints it (4 decimals), small ones in exponent form. */
function figure(v) {
  if (typeof v !== "number" || !Number.isFinite(v)) return "–";
  return v !== 0 && Math.abs(v) < 1e-3 ? v.toExponential(2) : v.toFixed(4);
}

/** The clinic table around its body `tbody`, with its caption and header row. */
export function clinicTable(tbody) {
  return el("table", { class: "clinic" }, [
    el("caption", { class: "caption" }, [
      "The clinic table, computed in this page (the clinic example's code). Under each figure: its 95% bootstrap " +
        "interval on this seed's held-out readings (ECE, PIT χ², NLL) and, once computed, ± its standard deviation over the robustness seeds.",
    ]),
    el("thead", {}, [
      el("tr", {}, ["model", ...HEADERS].map(
        (h) => el("th", { scope: "col", text: h }),
      )),
    ]),
    tbody,
  ]);
}

/**
 * Fills the clinic table's body `tbody` with the rows of `table` (the worker's), the row
 * `shown` marked active, each figure with its bootstrap interval (`intervals`, once
 * computed) and its standard deviation over the robustness seeds (`spread`, once computed).
 */
export function fillTable(tbody, table, { shown, intervals: boot95, spread: seeds }) {
  const intervals = new Map((boot95?.rows ?? []).map((r) => [r.id, r]));
  const spread = new Map((seeds?.rows ?? []).map((r) => [r.id, r]));
  tbody.replaceChildren(
    ...table.map((r) => {
      const boot = intervals.get(r.id);
      const cells = spread.get(r.id);
      const sd = (column, digits, unit = "") => {
        const k = cells ? cells.columns.indexOf(column) : -1;
        return k < 0 ? "" : `±${fmt(cells.cells[k].sd, digits)}${unit}`;
      };
      const range = (b, digits) => (b ? `[${fmt(b[0], digits)}, ${fmt(b[1], digits)}]` : "");
      const cell = (value, uncertainty) =>
        el("td", {}, [
          el("span", { class: "vals" }, [
            el("span", { class: "v", text: value }),
            ...uncertainty.filter(Boolean).map((u) => el("span", { class: "u", text: u })),
          ]),
        ]);
      const tds = [
        cell(`${fmt(r.claimed_sigma_hit, 3)} m`, [sd("sigma_hit", 3, " m")]),
        cell(fmt(r.nll, 3), [range(boot?.nll, 3), sd("nll", 3)]),
        cell(fmt(r.ece, 4), [range(boot?.ece, 4), sd("ece", 4)]),
        cell(fmt(r.pit_chi2, 0), [range(boot?.pit_chi2, 0), sd("pit_chi2", 0)]),
        cell(`${fmt(r.ess_percent, 2)}%`, [sd("ess_percent", 2, "%")]),
        cell(`${fmt(r.posterior_error, 3)} m`, [sd("posterior_error", 3, " m")]),
      ];
      tds.forEach((td, i) => td.setAttribute("data-label", HEADERS[i]));
      return el("tr", { "data-row": r.id, class: r.id === shown ? "active" : "" }, [
        el("th", { scope: "row", text: r.label }),
        ...tds,
      ]);
    }),
  );
}

/**
 * Fills Exercise 5's panel `box` (its first child, the caption, kept) and the two marks on
 * the slider's track (`markers`) from the worker's `optima` (null: not computed yet);
 * `range` is the slider's width range (m), `showButton(key, label, sigma)` makes the
 * button that shows a width.
 */
export function fillOptima(box, markers, optima, range, showButton) {
  const o = optima;
  const caption = box.firstChild;
  if (!o) {
    box.replaceChildren(caption);
    markers.replaceChildren();
    return;
  }
  const [lo, hi] = range;
  const where = (sigma) => Math.min(1, Math.max(0, (sigma - lo) / (hi - lo)));
  const entries = [
    ["nll", "NLL-optimal", o.nll],
    ["ece", "ECE-optimal", o.ece],
  ];
  // The narrower width's label sits left of its tick, the wider's right, so they never overlap.
  const wider = o.ece.sigma_hit >= o.nll.sigma_hit ? "ece" : "nll";
  markers.replaceChildren(
    ...entries.map(([key, name, t]) => {
      const marker = el("span", {
        class: `marker ${key} ${key === wider ? "right" : "left"}`,
        "data-marker": key,
        "data-sigma": String(t.sigma_hit),
        text: key === "nll" ? "NLL" : "ECE",
        title: `${name} width ${fmt(t.sigma_hit, 3)} m`,
      });
      // Through the CSSOM: a strict Content-Security-Policy refuses style attributes.
      marker.style.setProperty("--at", String(where(t.sigma_hit)));
      return marker;
    }),
  );
  const panel = ([key, name, t]) =>
    el("div", { class: "optimum", "data-optimum": key }, [
      el("p", { class: "optimum-title" }, [`${name} σ_hit `, el("strong", { "data-tile": `${key}-sigma`, text: `${fmt(t.sigma_hit, 3)} m` })]),
      el("div", { class: "tiles" }, [
        ["ESS after one update", `${fmt(t.ess_percent, 2)}%`, "ess"],
        ["posterior error", `${fmt(t.posterior_error, 3)} m`, "error"],
        ["held-out NLL", fmt(t.nll, 3), "nll"],
        ["ECE", fmt(t.ece, 4), "ece"],
      ].map(([label, value, k]) =>
        el("div", { class: "tile" }, [
          el("span", { class: "tile-label", text: label }),
          el("span", { class: "tile-value", "data-tile": `${key}-${k}`, text: value }),
        ]),
      )),
      showButton(key, `show ${fmt(100 * t.sigma_hit, 1)} cm`, t.sigma_hit),
    ]);
  box.replaceChildren(caption, el("div", { class: "pair optima-pair" }, entries.map(panel)));
}

/**
 * The claims panel (its `summary` and `list`): every claim's verdict over the distribution
 * seeds (baked natively; the page cannot run them all) with its count, beside the one
 * draw of `seed`; `claims` null: not computed yet.
 */
export function fillClaims(summary, list, claims, seed) {
  if (!claims) {
    summary.textContent = "The chapter's claims (after the table)";
    list.replaceChildren();
    return;
  }
  const counted = claims.filter((c) => c.kind === "chapter" && c.distribution);
  const tally = (v) => counted.filter((c) => c.distribution.verdict === v).length;
  const seeds = counted.length ? counted[0].distribution.seeds : 0;
  summary.textContent =
    `The chapter's claims over seeds 1-${seeds}: ${tally("holds")} hold, ${tally("fails")} fail, ` +
    `${tally("unsettled")} unsettled; seed ${seed} is one draw`;
  const verdictOf = (c) => {
    const d = c.distribution;
    if (!d) return el("span", { class: `verdict ${c.pass ? "pass" : "fail"}`, text: c.pass ? "HOLDS" : "FAILS" });
    const count = d.interval
      ? `book ${d.verdict === "holds" ? "inside" : "outside"} [${figure(d.interval[0])}, ${figure(d.interval[1])}]`
      : `${d.holds}/${d.seeds} seeds`;
    return el("span", { class: `verdict ${d.verdict === "holds" ? "pass" : d.verdict === "fails" ? "fail" : "unsettled"}`, text: `${d.verdict.toUpperCase()} (${count})` });
  };
  list.replaceChildren(
    ...claims.map((c) =>
      el("li", { "data-claim": c.id, "data-pass": String(c.pass), "data-ours": String(c.ours), "data-kind": c.kind, "data-verdict": c.distribution ? c.distribution.verdict : "" }, [
        verdictOf(c),
        c.kind === "chapter" ? "" : ` ${c.kind}`,
        " ",
        el("span", { class: "claim-text", text: c.reading ? `${c.text} (reading: ${c.reading})` : c.text }),
        el("span", { class: "claim-figures" }, [
          c.line ? `line ${c.line} · ` : "the project's claim · ",
          el("code", { text: c.id }),
          ` · book ${c.book} · one draw (seed ${seed}): `,
          el("strong", { text: figure(c.ours) }),
          c.pass ? " passes" : " fails",
        ]),
      ]),
    ),
  );
}

/**
 * What the Clinic's canvases and live summary say of the worker's snapshot `s` (`c`: the
 * module's Clinic constants): `{ reliability, pit, before, after, summary }`.
 */
export function describe(s, c) {
  const dof = c.pit_dof;
  const shape = s.pit_flat ? "close to flat" : "far from flat";
  return {
    reliability: `Reliability curve for ${s.label}: expected calibration error ${fmt(s.ece, 4)}; the diagonal is perfect calibration.`,
    pit: `PIT histogram of ${s.n} held-out readings for ${s.label}: chi-squared ${fmt(s.pit_chi2, 1)} on ${dof} degrees of freedom, ${shape}.`,
    before: `${c.clouds} particle clouds in the Apartment before the update: the mean of each is ${fmt(s.prior_error, 3)} m from its true pose on average.`,
    after:
      `The same clouds after one weighting step: ESS ${fmt(s.ess_percent, 2)}% of the particles, ` +
      `posterior error ${fmt(s.posterior_error, 3)} m against a prior error of ${fmt(s.prior_error, 3)} m.`,
    summary:
      `${s.label}: claimed σ_hit ${fmt(s.claimed_sigma_hit, 3)} m, held-out NLL ${fmt(s.nll, 3)}, ECE ${fmt(s.ece, 4)}, ` +
      `PIT χ² ${fmt(s.pit_chi2, 1)}; after one update the ESS is ${fmt(s.ess_percent, 2)}% and the posterior error ${fmt(s.posterior_error, 3)} m.`,
  };
}
