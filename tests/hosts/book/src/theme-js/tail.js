// After book.js (theme/index.hbs): the sidebar toggle is a button, not a label for
// mdBook's checkbox, so a press flips the checkbox, whose change event book.js handles;
// and old fragment links are redirected from the page's JSON fragment map.
document.getElementById("mdbook-sidebar-toggle").addEventListener("click", () => {
  sidebar_toggle.checked = !sidebar_toggle.checked;
  sidebar_toggle.dispatchEvent(new Event("change"));
});

const fragments = document.getElementById("mdbook-fragment-map");
if (fragments) {
  document.addEventListener("DOMContentLoaded", () => {
    const target = JSON.parse(fragments.textContent)[window.location.hash];
    if (target) window.location.replace(new URL(target, window.location.href).href);
  });
}
