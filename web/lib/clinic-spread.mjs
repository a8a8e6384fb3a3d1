// The Calibration Clinic's spread over the robustness seeds: its button and progress
// text, and the run itself, once per page, in a second Clinic worker (the first keeps
// answering the slider meanwhile). elements/clinic.mjs builds it and shows the spread in
// its table when the run is done.

import { el } from "./dom.mjs";
import { ClinicWorker } from "./clinic-client.mjs";

/** One Clinic's spread run (see the module comment). */
export class ClinicSpread {
  #host;
  #seeds;
  #compiled;
  #onDone;
  #worker = null;
  #spread = null;
  #button;
  #status;

  /**
   * `host`: the Clinic (its `button`, `dataset`); `seeds()`: the number of robustness
   * seeds; `compiled()`: the Clinic's compiled module for the worker; `onDone()`: called
   * once the spread is known.
   */
  constructor(host, { seeds, compiled, onDone }) {
    this.#host = host;
    this.#seeds = seeds;
    this.#compiled = compiled;
    this.#onDone = onDone;
    this.#button = host.button("spread over the robustness seeds", () => this.#compute(), {
      "data-action": "spread",
    });
    this.#status = el("span", { class: "caption", "data-spread": "" });
  }

  /** The button and its progress text. */
  get nodes() {
    return [this.#button, this.#status];
  }

  /** The spread over the seeds (the worker's `spread`), null until computed. */
  get spread() {
    return this.#spread;
  }

  /** Names the number of seeds on the button (once the module's constants are known). */
  setSeeds(n) {
    this.#button.textContent = `spread over ${n} seeds`;
  }

  /** The robustness seeds' spread, once per page, in a second worker with its progress. */
  async #compute() {
    if (this.#spread || this.#worker) return;
    const n = this.#seeds();
    this.#button.disabled = true;
    this.#worker = new ClinicWorker(this.#compiled());
    this.#status.textContent = `running seed 1 of ${n}…`;
    try {
      const { spread } = await this.#worker.call("spread", { n }, ({ done, total }) => {
        this.#status.textContent = done < total ? `running seed ${done + 1} of ${total}…` : "aggregating…";
      });
      this.#spread = spread;
      this.#status.textContent = `± standard deviation over seeds 1 to ${spread.seeds}.`;
      this.#host.dataset.spread = "true";
      this.#onDone();
    } catch (e) {
      this.#button.disabled = false;
      throw e;
    } finally {
      this.#worker.terminate();
      this.#worker = null;
    }
  }
}
