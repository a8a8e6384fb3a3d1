// The print page's script (theme/index.hbs), as a file: print once the page has loaded
// (after MathJax's typesetting when the book uses it).
window.addEventListener("load", () => {
  if (window.MathJax && window.MathJax.Hub) window.MathJax.Hub.Register.StartupHook("End", () => window.setTimeout(window.print, 100));
  else window.setTimeout(window.print, 100);
});
