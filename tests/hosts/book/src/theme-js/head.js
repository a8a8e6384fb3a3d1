// mdBook's head script (theme/index.hbs), as a file: the site root, the default themes and
// the playground flags, which later theme scripts read as globals, from <html data-*>.
const path_to_root = document.documentElement.dataset.pathToRoot;
const default_light_theme = document.documentElement.dataset.lightTheme;
const default_dark_theme = document.documentElement.dataset.darkTheme;
if (document.documentElement.dataset.searchindex !== undefined) {
  window.path_to_searchindex_js = document.documentElement.dataset.searchindex;
}
if (document.documentElement.hasAttribute("data-playground-line-numbers")) window.playground_line_numbers = true;
if (document.documentElement.hasAttribute("data-playground-copyable")) window.playground_copyable = true;
