// The book's sidebar buttons: make every "toggle primary/secondary sidebar" button work.
//
// pydata-sphinx-theme 0.17 (which sphinx-book-theme 1.3 pins) wires the sidebar
// dialogs to the first element of class .primary-toggle (.secondary-toggle) only:
// document.querySelector picks its own header button, hidden in this layout, and
// the book theme's visible buttons in the article header get no listener, so
// they do nothing at any width and below 992 px the chapter list cannot be
// reached (pydata-sphinx-theme issue 2451).  Here each other toggle forwards its
// click to the wired one: the theme's own code then opens the dialog (with the
// chapter list, or the page's contents), and a click outside it or Escape
// closes it.
document.addEventListener("DOMContentLoaded", () => {
  for (const kind of ["primary-toggle", "secondary-toggle"]) {
    const buttons = Array.from(document.querySelectorAll("." + kind));
    const wired = buttons[0];  // the one the theme listens to
    for (const button of buttons.slice(1)) {
      button.addEventListener("click", (event) => {
        event.preventDefault();
        event.stopPropagation();
        wired.click();
      });
    }
  }
});
