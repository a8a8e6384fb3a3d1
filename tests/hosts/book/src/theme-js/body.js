// mdBook's scripts at the top of <body> (theme/index.hbs), as a file: the stored theme
// and sidebar state applied before the page is painted. `html`, `sidebar`,
// `sidebar_toggle` and `default_theme` are globals book.js reads.

// Values some versions stored wrapped in quotes.
try {
  for (const key of ["mdbook-theme", "mdbook-sidebar"]) {
    const v = localStorage.getItem(key);
    if (v && v.startsWith('"') && v.endsWith('"')) localStorage.setItem(key, v.slice(1, -1));
  }
} catch (e) {}

const default_theme = window.matchMedia("(prefers-color-scheme: dark)").matches ? default_dark_theme : default_light_theme;
let theme;
try {
  theme = localStorage.getItem("mdbook-theme");
} catch (e) {}
if (theme === null || theme === undefined) theme = default_theme;
const html = document.documentElement;
html.classList.remove(default_light_theme);
html.classList.add(theme);
html.classList.add("js");

let sidebar = null;
const sidebar_toggle = document.getElementById("mdbook-sidebar-toggle-anchor");
if (document.body.clientWidth >= 1080) {
  try {
    sidebar = localStorage.getItem("mdbook-sidebar");
  } catch (e) {}
  sidebar = sidebar || "visible";
} else {
  sidebar = "hidden";
  sidebar_toggle.checked = false;
}
if (sidebar === "visible") sidebar_toggle.checked = true;
else html.classList.remove("sidebar-visible");
