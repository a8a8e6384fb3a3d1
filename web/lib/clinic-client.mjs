// The page's side of the Clinic's Web Worker (clinic-worker.mjs): one call, one promise.
//
// `call(op, args, onProgress)` posts { id, op, args } and resolves with the worker's
// result (or rejects with its error message); progress messages for that call go to
// `onProgress`. The worker answers in the order it was asked, one operation at a time.

import { workerUrl } from "./assets.mjs";

/** One Clinic worker, instantiated from an already compiled pkg-clinic module. */
export class ClinicWorker {
  #worker;
  #next = 1;
  #pending = new Map();
  #ready;

  constructor(compiledModule) {
    this.#worker = new Worker(workerUrl("lib/clinic-worker.mjs"), { type: "module" });
    this.#worker.onmessage = ({ data }) => {
      const call = this.#pending.get(data.id);
      if (!call) return;
      if (data.progress) {
        call.onProgress?.(data.progress);
        return;
      }
      this.#pending.delete(data.id);
      if ("error" in data) call.reject(new Error(data.error));
      else call.resolve(data.result);
    };
    // A worker that fails to load or throws outside a call fails every call in flight.
    this.#worker.onerror = (e) => {
      e.preventDefault?.();
      const error = new Error(`the clinic's worker failed: ${e.message || "it could not start"}`);
      for (const call of this.#pending.values()) call.reject(error);
      this.#pending.clear();
    };
    this.#ready = this.#post("init", { module: compiledModule });
  }

  #post(op, args, onProgress) {
    const id = this.#next++;
    return new Promise((resolve, reject) => {
      this.#pending.set(id, { resolve, reject, onProgress });
      this.#worker.postMessage({ id, op, args });
    });
  }

  /** Runs `op` in the worker once it has started; resolves with its result. */
  call(op, args = {}, onProgress = undefined) {
    return this.#ready.then(() => this.#post(op, args, onProgress));
  }

  /** Stops the worker; calls in flight never settle. */
  terminate() {
    this.#worker.terminate();
    this.#pending.clear();
  }
}
