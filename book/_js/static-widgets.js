// The explorers' controls in the static book: disabled, since no kernel answers them.
//
// The widget manager renders the saved widgets some time after the page loads and marks
// each view jupyter-widgets-disconnected (there is no kernel).  Their sliders and menus
// would still move, and the figure beside them would keep showing the saved state, so
// every input under such a view is disabled as it appears (book.css greys them and says
// how to run them live).  The players are plain HTML, not widgets, and are left alone.
(() => {
  const disable = (root) => {
    for (const el of root.querySelectorAll(".jupyter-widgets-disconnected :is(input, select, button, textarea)")) {
      el.disabled = true;
      el.setAttribute("tabindex", "-1");
      el.setAttribute("aria-disabled", "true");
    }
  };
  const start = () => {
    disable(document);
    new MutationObserver(() => disable(document)).observe(document.body, {childList: true, subtree: true});
  };
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();
