// Types of the inloop-widgets package: the three custom elements, their attributes (as
// properties: reading one reads the attribute, writing one sets or removes it), their
// state and their `change` event. Importing the package ("inloop-widgets", i.e.
// inloop.mjs) registers <inloop-clinic>, <inloop-tempering> and <inloop-trainer> and links
// widgets.css; importing an element module ("inloop-widgets/elements/clinic.mjs") only
// gives its class.

/** Panel names each element accepts in its `panels` attribute. */
export type ClinicPanel =
  | "controls" | "rows" | "weights" | "export" | "tiles" | "ess" | "reliability" | "pit"
  | "before" | "after" | "optima" | "table" | "claims" | "grade";
export type TemperingPanel = "transport" | "controls" | "export" | "tiles" | "map" | "ess";
export type TrainerPanel = "transport" | "cheat" | "controls" | "export" | "tiles" | "series" | "loss" | "params";

/** The `change` event: a CustomEvent whose detail is the element's state. */
export type InloopChangeEvent<S> = CustomEvent<S>;

/** One row of the CSV export's tiles: the tile's key, its label and its full-precision number. */
export interface InloopNumber {
  key: string;
  label: string;
  value: number;
}

/** What every widget has (elements/base.mjs). */
export declare class InloopWidget<S extends object = Record<string, unknown>> extends HTMLElement {
  /** Attributes every widget reflects, by type. */
  static baseAttributes: Record<string, "number" | "string" | "boolean">;
  /** `panels`: comma-separated panel names to show (all when absent); the slider always shows. */
  panels: string | null;
  /** `theme`: "dark" or "light"; absent: the host's --inloop-theme, else the reader's colour scheme. */
  theme: "dark" | "light" | null | string;
  /** `ns`: the prefix of this widget's keys in the URL hash; a second widget of a kind gets "<kind>-2". */
  ns: string;
  /**
   * `hash`: "on" (the default) keeps the state in the URL hash, never over a heading anchor;
   * "link" (a book's) reads a shared link's state and leaves the address bar alone, Copy link
   * giving a link with the state; "off" keeps no state in the URL at all (notebooks).
   */
  hash: "on" | "link" | "off" | null | string;
  /** `paused`: do not start playing. */
  paused: boolean;
  /** The widget's settings (what its link stores and its change event carries). */
  readonly state: S;
  /** Whether the animation loop runs. */
  readonly playing: boolean;
  /** The wasm module, once loaded. */
  readonly wasm: unknown;
  /** The widget's wasm object, once started. */
  handle: unknown;
  /** The tiles' numbers. */
  numbers(): InloopNumber[];
  /** Redraws and rewrites the tiles from the handle. */
  refresh(): void;
  play(): void;
  pause(): void;
  togglePlay(): void;
  /** Downloads each plot shown as `<ns>-<name>.png`; resolves to how many. */
  exportPng(): Promise<number>;
  /** Downloads each plot shown as `<ns>-<name>.svg` (plotters' SVG backend); returns how many. */
  exportSvg(): number;
  /** The plot drawn on `canvas` as an SVG document's text, at the canvas's CSS size. */
  svg(canvas: HTMLCanvasElement, dpr: number, dark: boolean): string;
  /** Downloads `<ns>.csv` (settings, then each tile's number and text); returns the rows written. */
  exportCsv(): number;
  addEventListener(type: "change", listener: (this: this, ev: InloopChangeEvent<S>) => unknown, options?: boolean | AddEventListenerOptions): void;
  addEventListener<K extends keyof HTMLElementEventMap>(type: K, listener: (this: this, ev: HTMLElementEventMap[K]) => unknown, options?: boolean | AddEventListenerOptions): void;
  addEventListener(type: string, listener: EventListenerOrEventListenerObject, options?: boolean | AddEventListenerOptions): void;
  removeEventListener(type: "change", listener: (this: this, ev: InloopChangeEvent<S>) => unknown, options?: boolean | EventListenerOptions): void;
  removeEventListener<K extends keyof HTMLElementEventMap>(type: K, listener: (this: this, ev: HTMLElementEventMap[K]) => unknown, options?: boolean | EventListenerOptions): void;
  removeEventListener(type: string, listener: EventListenerOrEventListenerObject, options?: boolean | EventListenerOptions): void;
}

/** The Calibration Clinic's state: the claimed width (m), the seed, the model shown ("slider", a row id, "weights"). */
export interface ClinicState {
  sigma: number;
  seed: number;
  shown: string;
}
/** <inloop-clinic sigma-hit seed row panels theme ns hash>. */
export declare class InloopClinic extends InloopWidget<ClinicState> {
  /** `sigma-hit`: the slider's claimed hit width in metres (default the module's, 0.05). */
  sigmaHit: number | null;
  /** `seed`: the scene's seed (default the book's). */
  seed: number | null;
  /** `row`: a table row to show once the table is computed. */
  row: string | null;
}

/** The Tempering Lab's state: κ (two decimals, as the link stores it) and the seed. */
export interface TemperingState {
  kappa: string;
  seed: number;
}
/** <inloop-tempering kappa seed particles steps-per-frame panels theme ns hash paused>. */
export declare class InloopTempering extends InloopWidget<TemperingState> {
  /** `kappa`: the tempering exponent (0.1 to 5). */
  kappa: number | null;
  seed: number | null;
  /** `particles`: the filter's particle count. */
  particles: number | null;
  /** `steps-per-frame`: filter steps per animation frame. */
  stepsPerFrame: number | null;
}

/** The trainer's state: the learning rate (three significant digits), the cheat switch, the seed. */
export interface TrainerState {
  lr: string;
  cheat: boolean;
  seed: number;
}
/** <inloop-trainer lr cheat seed steps epochs epochs-per-frame panels theme ns hash paused>. */
export declare class InloopTrainer extends InloopWidget<TrainerState> {
  /** `lr`: the learning rate. */
  lr: number | null;
  /** `cheat`: "true" trains on the state NLL (the truth). */
  cheat: string | null;
  seed: number | null;
  /** `steps`: the simulated log's length. */
  steps: number | null;
  /** `epochs`: epochs before autoplay pauses. */
  epochs: number | null;
  /** `epochs-per-frame`: epochs per animation frame. */
  epochsPerFrame: number | null;
}

/** Gives an element class a property per attribute (for subclasses of InloopWidget). */
export declare function reflectAttributes(cls: typeof InloopWidget): void;

/** A claim view of the register, as the Clinic's worker computes it on a seed (`inloop-claims`'s detail). */
export interface ClaimView {
  id: string;
  line: number;
  text: string;
  reading: string;
  /** The book's figure and the relation ours must bear to it. */
  book: string;
  ours: number;
  /** Ours as the register prints it. */
  ours_text: string;
  /** Whether this draw passes the claim's one-draw test. */
  pass: boolean;
  kind: "chapter" | "project" | "definitional";
  /** The verdict over the distribution seeds (baked), where there is one. */
  distribution: { seeds: number; holds: number; verdict: "holds" | "fails" | "unsettled"; interval: [number, number] | null; interval_text: [string, string] | null } | null;
}

/** The Clinic's `inloop-claims` event (bubbling, composed): its claims on a seed. */
export type InloopClaimsEvent = CustomEvent<{ seed: number; claims: ClaimView[] }>;

/**
 * <inloop-value claim seed>: one figure of the claims register in a sentence, with its
 * claim's verdict badge and the book's figure in a tooltip; it follows the page's Clinic.
 */
export declare class InloopValue extends HTMLElement {
  /** `claim`: the claim's id (`cell_hand_tuned_ece`, `hand_ece`). */
  claim: string;
  /** The seed of the figure shown. */
  readonly seed: number | null;
}

/** The words of an inline figure for a claim view on a seed (what `<inloop-value>` shows). */
export declare function claimTexts(claim: ClaimView, seed: number): { figure: string; badge: string; mark: string; spoken: string; tip: string; verdict: string; draw: "pass" | "fail" };

declare global {
  interface DocumentEventMap {
    "inloop-claims": InloopClaimsEvent;
    "inloop-claims-pending": CustomEvent<{ seed: number }>;
  }
  interface HTMLElementTagNameMap {
    "inloop-value": InloopValue;
    "inloop-clinic": InloopClinic;
    "inloop-tempering": InloopTempering;
    "inloop-trainer": InloopTrainer;
  }
}
