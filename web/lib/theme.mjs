// A widget's theme: its `theme` attribute, else the host's --inloop-theme, else a
// notebook's own theme signal, else the reader's colour scheme; written to the widget's
// `data-theme` (the CSS palette and the drawing's) and followed as the host or the reader
// switches it.
//
// The controller of elements/base.mjs for that concern: the widget passes itself; on a
// switch the controller calls the widget's public `themeChanged()`, which repaints.

let media = null;
/** The page's media queries, created on first use (not on import). */
export function mediaQueries() {
  media ??= {
    reducedMotion: matchMedia("(prefers-reduced-motion: reduce)"),
    darkScheme: matchMedia("(prefers-color-scheme: dark)"),
  };
  return media;
}

/**
 * The notebook hosts' own theme signal, where the host sets no --inloop-theme: JupyterLab's
 * body[data-jp-theme-light], marimo's body class (dark-theme / light-theme) or its
 * body[data-theme]. Null when the page gives none.
 */
function notebookTheme() {
  const body = document.body;
  if (!body) return null;
  const jp = body.dataset.jpThemeLight;
  if (jp === "true" || jp === "false") return jp === "true" ? "light" : "dark";
  if (body.classList.contains("dark-theme")) return "dark";
  if (body.classList.contains("light-theme")) return "light";
  const t = body.dataset.theme;
  return t === "dark" || t === "light" ? t : null;
}

/** Widgets listening for a host's theme switch (a class or attribute on html or body). */
const themed = new Set();
let themeObserver = null;
function watchHostTheme(widget) {
  themed.add(widget);
  if (themeObserver) return;
  themeObserver = new MutationObserver(() => {
    for (const w of themed) w.themeChanged();
  });
  const opts = { attributes: true, attributeFilter: ["class", "style", "data-theme", "data-jp-theme-light"] };
  themeObserver.observe(document.documentElement, opts);
  if (document.body) themeObserver.observe(document.body, opts);
}

/** One widget's theme (see the module comment). */
export class Theme {
  #host;
  #onScheme = () => this.#host.themeChanged();

  /** `host`: the widget themed. */
  constructor(host) {
    this.#host = host;
  }

  /** Resolves the theme and follows the host's and the reader's switches. */
  hostConnected() {
    this.resolve();
    watchHostTheme(this.#host);
    mediaQueries().darkScheme.addEventListener("change", this.#onScheme);
  }

  /** Stops following the switches. */
  hostDisconnected() {
    themed.delete(this.#host);
    mediaQueries().darkScheme.removeEventListener("change", this.#onScheme);
  }

  /**
   * Sets the widget's `data-theme`: the `theme` attribute, else the host's --inloop-theme,
   * else a notebook's theme (JupyterLab's, marimo's: notebookTheme), else the reader's
   * scheme. Returns whether it changed.
   */
  resolve() {
    const host = this.#host;
    const attr = (host.getAttribute("theme") || "").trim();
    const prop = getComputedStyle(host).getPropertyValue("--inloop-theme").trim();
    const pick = (v) => (v === "dark" || v === "light" ? v : null);
    const theme = pick(attr) ?? pick(prop) ?? notebookTheme() ?? (mediaQueries().darkScheme.matches ? "dark" : "light");
    const changed = host.dataset.theme !== theme;
    host.dataset.theme = theme;
    return changed;
  }

  /** Whether the drawing uses the dark palette. */
  get dark() {
    return this.#host.dataset.theme === "dark";
  }
}
