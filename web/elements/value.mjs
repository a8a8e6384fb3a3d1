// <inloop-value claim="cell_hand_tuned_ece">: one figure of the Clinic's claims register
// inside a sentence of the author's text, with a badge for its claim's verdict over the
// distribution seeds (holds / fails / unsettled, with the count), a mark for whether the
// draw shown passes the claim's one-draw test, and the book's figure in a tooltip on hover
// or focus.
//
// The mdBook preprocessor (mdbook-inloop) writes the book seed's figure, badge and tooltip
// into the page at build time, so the sentence reads the same with no script. With the
// script, the element follows the Clinic on the page: when the Clinic has computed the
// claims on a seed (its `inloop-claims` event, detail `{ seed, claims }`, the worker's own
// claim views) every inline figure on the page is rewritten from them, in one pass; while
// a new seed computes (`inloop-claims-pending`) they are marked busy. Nothing here computes
// or formats a number: the texts come from the wasm module's claim views (`ours_text`,
// `interval_text`), and `claimTexts` is the one rule that turns a view into words (the
// preprocessor's `figures.rs` mirrors it, and the browser test holds the two to the same
// text on the book seed).

/** The visible and the spoken parts of one inline figure, from a claim view and its seed. */
export function claimTexts(claim, seed) {
  const d = claim.distribution;
  const draw = claim.pass ? "passes" : "fails";
  const badge = d ? `${d.verdict} ${d.holds}/${d.seeds}` : `${draw} on seed ${seed}`;
  let over;
  if (!d) over = "No verdict over the distribution seeds";
  else if (d.interval_text) {
    const [lo, hi] = d.interval_text;
    const where = d.verdict === "holds" ? "inside" : "outside";
    over = `Over seeds 1-${d.seeds}: ${d.verdict}, the book's figure ${where} our 95% interval [${lo}, ${hi}] (${d.holds}/${d.seeds} seeds as far out)`;
  } else over = `Over seeds 1-${d.seeds}: ${d.verdict} on ${d.holds}/${d.seeds} seeds`;
  const counted = claim.kind === "definitional" ? " (definitional: not counted)" : "";
  const reading = claim.reading ? ` (reading: ${claim.reading})` : "";
  const line = claim.line ? `, line ${claim.line}` : "";
  return {
    figure: claim.ours_text,
    badge,
    mark: claim.pass ? "✓" : "✗",
    spoken: ` (seed ${seed}: ${draw} this draw)`,
    tip: `The book: ${claim.book}. ${claim.text}${reading}${line}. ${over}${counted}. Seed ${seed}: ${claim.ours_text}, ${draw} this draw.`,
    verdict: d ? d.verdict : "",
    draw: claim.pass ? "pass" : "fail",
  };
}

/** One inline figure of the claims register (see the module comment). */
export class InloopValue extends HTMLElement {
  static observedAttributes = ["claim"];

  #onClaims = (e) => this.#update(e.detail);
  #onPending = (e) => this.#pending(e.detail);
  #onKey = (e) => {
    // WCAG 1.4.13: the tooltip can be dismissed without moving the pointer or the focus.
    if (e.key === "Escape") this.toggleAttribute("data-dismissed", true);
  };
  #onLeave = () => this.removeAttribute("data-dismissed");

  /** The claim's identifier in the register (`cell_hand_tuned_ece`, `hand_ece`). */
  get claim() {
    return this.getAttribute("claim") ?? "";
  }
  set claim(value) {
    this.setAttribute("claim", String(value));
  }

  /** The seed the figure shown was computed on. */
  get seed() {
    const s = Number(this.getAttribute("seed"));
    return Number.isFinite(s) ? s : null;
  }

  connectedCallback() {
    document.addEventListener("inloop-claims", this.#onClaims);
    document.addEventListener("inloop-claims-pending", this.#onPending);
    this.addEventListener("keydown", this.#onKey);
    this.addEventListener("focusout", this.#onLeave);
    this.addEventListener("pointerleave", this.#onLeave);
    this.#parts();
  }

  disconnectedCallback() {
    document.removeEventListener("inloop-claims", this.#onClaims);
    document.removeEventListener("inloop-claims-pending", this.#onPending);
    this.removeEventListener("keydown", this.#onKey);
    this.removeEventListener("focusout", this.#onLeave);
    this.removeEventListener("pointerleave", this.#onLeave);
  }

  /** The element's parts, built when a script made the element without the preprocessor's markup. */
  #parts() {
    const find = (cls) => this.querySelector(`:scope > .${cls}`);
    let figure = find("inloop-value-figure");
    let badge = find("inloop-value-badge");
    let tip = find("inloop-value-tip");
    if (!figure || !badge || !tip) {
      figure = document.createElement("span");
      figure.className = "inloop-value-figure";
      figure.textContent = this.textContent.trim() || "–";
      badge = document.createElement("span");
      badge.className = "inloop-value-badge";
      tip = document.createElement("span");
      tip.className = "inloop-value-tip";
      tip.setAttribute("role", "tooltip");
      tip.id = `inloop-value-tip-${++InloopValue.#made}`;
      badge.tabIndex = 0;
      badge.setAttribute("aria-describedby", tip.id);
      this.replaceChildren(figure, " ", badge, tip);
    }
    return { figure, badge, tip };
  }

  static #made = 0;

  #pending(detail) {
    this.setAttribute("aria-busy", "true");
    this.dataset.pendingSeed = String(detail?.seed ?? "");
  }

  /** Rewrites the figure, the badge and the tooltip from a Clinic's claims on a seed. */
  #update(detail) {
    const claim = detail?.claims?.find?.((c) => c.id === this.claim);
    this.removeAttribute("aria-busy");
    delete this.dataset.pendingSeed;
    if (!claim) {
      this.dataset.missing = "true";
      return;
    }
    delete this.dataset.missing;
    const t = claimTexts(claim, detail.seed);
    const { figure, badge, tip } = this.#parts();
    if (figure.textContent !== t.figure) figure.textContent = t.figure;
    const mark = document.createElement("span");
    mark.className = "inloop-value-mark";
    mark.setAttribute("aria-hidden", "true");
    mark.textContent = t.mark;
    const spoken = document.createElement("span");
    spoken.className = "inloop-sr";
    spoken.textContent = t.spoken;
    badge.replaceChildren(`${t.badge} `, mark, spoken);
    tip.textContent = t.tip;
    this.setAttribute("seed", String(detail.seed));
    this.dataset.verdict = t.verdict;
    this.dataset.draw = t.draw;
  }
}
