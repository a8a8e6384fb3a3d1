// mdBook's script after the menu bar (theme/index.hbs), as a file: the sidebar's ARIA
// state and its links' tab order, once the toggle and the sidebar exist.
document.getElementById("mdbook-sidebar-toggle").setAttribute("aria-expanded", sidebar === "visible");
document.getElementById("mdbook-sidebar").setAttribute("aria-hidden", sidebar !== "visible");
for (const link of document.querySelectorAll("#mdbook-sidebar a")) {
  link.setAttribute("tabIndex", sidebar === "visible" ? 0 : -1);
}
