// anywidget front end of <inloop-tempering>: traits kappa, seed, particles, panels, theme;
// written back: kappa, seed and state ({ kappa, seed }) (their types: common.mjs).
//
// The module has no static import: a host may inline its text (MyST's copied asset), and
// it then loads the package from the `inloop_url` trait (the URL of the package's
// directory, on the page's own origin: the Clinic's workers must come from it); served
// from the package, it finds it by itself. A notebook uses the Python package instead
// (python/), whose one module carries everything (notebook.mjs). A failure to load shows
// in the output with a Retry.

/** The package's directory: the inloop_url trait, else this module's parent directory. */
function packageUrl(model) {
  const given = model.get("inloop_url");
  if (given) return new URL(given, document.baseURI).href.replace(/\/?$/, "/");
  try {
    return new URL("../", import.meta.url).href;
  } catch {
    throw new Error("this module was loaded from its text alone: set the inloop_url trait to the URL of the inloop-widgets package's directory, or use the Python package (pip install inloop-widgets)");
  }
}

/** Renders the widget, or shows why it cannot (with a Retry that tries again). */
async function render({ model, el }) {
  try {
    const { anywidget } = await import(new URL("anywidget/common.mjs", packageUrl(model)).href);
    return await anywidget("inloop-tempering").render({ model, el });
  } catch (e) {
    const box = document.createElement("div");
    box.setAttribute("role", "alert");
    box.className = "inloop-load-error";
    const text = document.createElement("p");
    text.textContent = `This widget could not load: ${e && e.message ? e.message : String(e)}`;
    const retry = document.createElement("button");
    retry.type = "button";
    retry.dataset.action = "retry";
    retry.textContent = "Retry";
    let cleanup = () => box.remove();
    retry.addEventListener("click", async () => {
      box.remove();
      cleanup = await render({ model, el });
    });
    box.append(text, retry);
    el.append(box);
    return () => cleanup();
  }
}

export default {
  initialize() {},
  render,
};
