// The anywidget front end shared by the three widget modules: a widget's presets are
// model traits, set as the element's attributes; the element's `change` events are
// written back to the model (model.set, then save_changes), its whole state under the
// `state` trait. This follows the anywidget front-end contract (an ES module whose
// default export has `initialize({ model })` and `render({ model, el })`), which Jupyter,
// marimo and MyST's {anywidget} directive share.
//
// Importing this module registers the three elements (../inloop.mjs), which links the
// widgets' stylesheet. The widget modules (clinic.mjs, tempering.mjs, trainer.mjs) import it
// from the package's URL at render time, so their own text may be inlined by a host.

import "../inloop.mjs";

/**
 * An anywidget module for `tag`: `traits` lists `{ trait, attr, state, type }` (the model
 * trait, the element's attribute, the key of the element's state written back to it,
 * "number" | "string"). Every widget also takes the `panels` and `theme` traits.
 */
export function anywidget(tag, traits) {
  const all = [
    ...traits,
    { trait: "panels", attr: "panels", type: "string" },
    { trait: "theme", attr: "theme", type: "string" },
  ];
  return {
    initialize() {},
    render({ model, el }) {
      const widget = document.createElement(tag);
      // A notebook's URL is not the widget's to write.
      widget.setAttribute("hash", "off");
      // While the widget writes its own state back, the model's change events are its echo.
      let writing = false;
      const apply = (t) => {
        const v = model.get(t.trait);
        if (v === null || v === undefined || v === "") widget.removeAttribute(t.attr);
        else widget.setAttribute(t.attr, String(v));
      };
      for (const t of all) apply(t);
      const handlers = all.map((t) => {
        const h = () => {
          if (!writing) apply(t);
        };
        model.on(`change:${t.trait}`, h);
        return [t, h];
      });
      const write = (state) => {
        writing = true;
        try {
          model.set("state", { ...state });
          for (const t of traits) {
            if (!t.state || !(t.state in state)) continue;
            const v = state[t.state];
            model.set(t.trait, t.type === "number" ? Number(v) : v);
          }
          model.save_changes();
        } finally {
          writing = false;
        }
      };
      const onChange = (e) => {
        if (e.target === widget && e.detail) write(e.detail);
      };
      widget.addEventListener("change", onChange);
      // Once started, the widget's first state (its defaults filled in) goes to the model too.
      const started = new MutationObserver(() => {
        if (widget.dataset.ready !== "true") return;
        started.disconnect();
        write(widget.state);
      });
      started.observe(widget, { attributes: true, attributeFilter: ["data-ready"] });
      el.append(widget);
      return () => {
        started.disconnect();
        for (const [t, h] of handlers) model.off(`change:${t.trait}`, h);
        widget.removeEventListener("change", onChange);
        widget.remove();
      };
    },
  };
}
