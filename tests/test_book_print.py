"""Printing a chapter (issue 27): whole equations, the solutions unfolded, no sidebars.

The chapter is printed to PDF with the headless browser (Chromium's own print path, ``page.pdf()``) after
the page takes the print media (``emulate_media``), as a reader's Ctrl+P does: book/_js/print.css then
applies and book/_js/print.js fits the equations.  The PDF's pages are counted from its page objects
(no PDF library is needed); what the PDF shows is checked in the same print layout, in the page's DOM:
every display equation's rendered math lies inside the text column, every exercise's solution
(its code cell and its "Interpretation") is displayed with its text, and the sidebars are not.

Chapter 2 is the one printed: its q_ij/W_j equation was cut even at 1280 px on screen (issue 27), and
it has four exercises with solutions.
"""

import re

import pytest


CHAPTER = "notebooks/02_stiffness.html"
PAPER_WIDTH = 718  # px

LAYOUT = """() => {
  const article = document.querySelector("article.bd-article").getBoundingClientRect();
  const shown = (el) => { const s = getComputedStyle(el); const r = el.getBoundingClientRect();
                          return s.display !== "none" && s.visibility !== "hidden" && parseFloat(s.opacity) > 0 && r.height > 0; };
  const equations = [...document.querySelectorAll('mjx-container[display="true"]')].map((eq) => {
    const math = eq.querySelector("mjx-math").getBoundingClientRect();
    return {left: math.left, right: math.right, zoom: eq.style.zoom || "1", text: (eq.getAttribute("aria-label") || eq.textContent).slice(0, 60)};
  });
  const solutions = [...document.querySelectorAll("div.dropdown.admonition")].map((box) => {
    const body = [...box.children].filter((el) => !el.classList.contains("admonition-title") && el.tagName !== "BUTTON");
    return {shown: body.length > 0 && body.every(shown), text: body.map((el) => el.innerText).join(" ").slice(0, 80)};
  });
  const code = [...document.querySelectorAll("div.tag_hide-cell details")].map((d) => {
    const input = d.querySelector("div.cell_input");
    return {open: d.open, shown: !!input && shown(input)};
  });
  const sidebars = [...document.querySelectorAll(".bd-sidebar-primary, .bd-sidebar-secondary, .bd-header")].filter(shown).length;
  return {article: {left: article.left, right: article.right}, equations, solutions, code, sidebars};
}"""


@pytest.fixture(scope="module")
def printed(chromium, served_book):  # noqa: F811
    context = chromium.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()
    page.set_default_timeout(60_000)
    page.goto(served_book + CHAPTER, wait_until="load")
    page.wait_for_function("() => window.MathJax && MathJax.startup && MathJax.startup.promise", timeout=60_000)
    page.evaluate("() => MathJax.startup.promise")
    page.wait_for_function("() => document.querySelectorAll('mjx-container').length > 0")
    # The column of an A4 page: 210 mm at 96 px per inch (794 px) less Chromium's default PDF margins
    # (1 cm each side): the print layout is measured at the paper's width, as page.pdf() lays it out.
    page.set_viewport_size({"width": PAPER_WIDTH, "height": 1100})
    page.wait_for_timeout(300)
    page.emulate_media(media="print")
    page.wait_for_timeout(300)  # print.js answers the media change
    layout = page.evaluate(LAYOUT)
    pdf = page.pdf(format="A4", print_background=False)
    context.close()
    return layout, pdf


def pdf_pages(pdf: bytes) -> int:
    """The number of page objects (``/Type /Page``, not ``/Pages``) of a PDF that keeps them uncompressed, as Chromium's do."""
    return len(re.findall(rb"/Type\s*/Page(?![a-zA-Z])", pdf))


def test_a_printed_chapter_has_pages(printed):
    layout, pdf = printed
    assert pdf.startswith(b"%PDF-")
    pages = pdf_pages(pdf)
    print(f"{CHAPTER}: {pages} A4 pages, {len(pdf) / 1024:.0f} kB")
    assert pages > 1, f"{pages} page(s)"


def test_printed_equations_are_whole(printed):
    layout, _ = printed
    left, right = layout["article"]["left"], layout["article"]["right"]
    assert layout["equations"], "no display equation found: the page did not typeset"
    cut = [eq for eq in layout["equations"] if eq["left"] < left - 1 or eq["right"] > right + 1]
    scaled = [eq["zoom"] for eq in layout["equations"] if eq["zoom"] != "1"]
    print(f"{len(layout['equations'])} display equations, column {left:.0f}-{right:.0f} px; scaled to fit: {scaled}")
    assert not cut, f"equations beyond the printed column ({left:.0f}-{right:.0f} px): {cut}"


def test_printed_solutions_are_unfolded(printed):
    layout, _ = printed
    solutions, code = layout["solutions"], layout["code"]
    assert len(solutions) >= 4 and len(code) >= 4, (len(solutions), len(code))
    folded = [s for s in solutions if not s["shown"] or len(s["text"].strip()) < 20]
    assert not folded, f"solutions still folded in print: {folded}"
    closed = [c for c in code if not c["shown"]]
    assert not closed, f"{len(closed)} of {len(code)} solution code cells not shown in print"


def test_printed_pages_have_no_sidebars(printed):
    layout, _ = printed
    assert layout["sidebars"] == 0
