/* Printing a page (with book/_js/print.css): equations whole and solutions open.
 *
 * Before the page prints (the browser's beforeprint event, or the print media taking effect, as
 * in a headless browser's PDF after emulating print), every display equation wider than its
 * column is scaled down to fit it (CSS zoom, which also shrinks the room it takes), and every
 * closed <details> (the exercises' hidden code cells) is opened; after printing, both go back.
 */
(function () {
  "use strict";
  var changed = [];
  // beforeprint comes while the page is still laid out for the screen, whose column may be wider than
  // the paper's: the column of an A4 page with 2 cm margins (17 cm at 96 px per inch) bounds it there.
  var PAPER_COLUMN = 640;

  function fit(column) {
    document.querySelectorAll('mjx-container[display="true"]').forEach(function (eq) {
      var box = eq.closest("div.math") || eq.parentElement;
      eq.style.zoom = "";
      var need = eq.scrollWidth, room = Math.min(box.clientWidth, column || Infinity);
      if (need > room + 1 && room > 0) {
        eq.style.zoom = String(Math.floor(1000 * room / need) / 1000);
        eq.dataset.printZoom = eq.style.zoom;
        changed.push(function () { eq.style.zoom = ""; delete eq.dataset.printZoom; });
      }
    });
    document.querySelectorAll("details:not([open])").forEach(function (d) {
      d.open = true;
      changed.push(function () { d.open = false; });
    });
  }

  function undo() {
    while (changed.length) { changed.pop()(); }
  }

  window.addEventListener("beforeprint", function () { undo(); fit(PAPER_COLUMN); });
  window.addEventListener("afterprint", undo);
  var print = window.matchMedia("print");
  var listen = function (e) { if (e.matches) { undo(); fit(); } else { undo(); } };
  if (print.addEventListener) { print.addEventListener("change", listen); } else if (print.addListener) { print.addListener(listen); }
})();
