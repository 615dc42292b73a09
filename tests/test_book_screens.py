"""The book on every screen (issue 27): whole equations, pages no wider than the screen, figures
that open full size and players that fit a phone.

Each page is opened in headless Chromium at a laptop's, a tablet's and a phone's width (1280, 800
and 390 px; the viewport the reader has, not a page laid out at one width and resized) with
classic scroll bars (the ``chromium`` fixture of test_book.py keeps them drawn), after MathJax has
typeset it and its widgets have rendered, with every folded part (hidden cells, dropdowns) open.

A display equation is judged by what MathJax drew, not by its box: a tagged equation's
mjx-container and mjx-math are as wide as the column while the math inside them ran off on the
left (pydata-sphinx-theme lays div.math out as a reversed flex row), which a check of the boxes
passes (issue 27; test_book's OVERFLOW_REPORT is such a check).  So every glyph (``mjx-c``) and
fraction bar (``mjx-line``) of the equation and its tag is followed up through each ancestor that
clips it: it must be inside the ancestor's visible box, or inside the part of its content the
scroll reaches (not to the left of the scroll origin, where no scroll reaches) with the ancestor
scrolling (overflow-x auto or scroll, scrollWidth > clientWidth) and its scroll bar drawn.
"""

import pytest

from test_book import ALL_WIDGETS_RENDERED, BROWSER_PAGES, SCREENSHOTS, WIDGET_VIEW, builds_players  # noqa: F401 (chromium, served_book: conftest)

WIDTHS = (1280, 800, 390)
PHONE = 390

# Open what the page folds away: hidden cells (<details>) and dropdown admonitions (sphinx-togglebutton).
REVEAL = """() => {
  document.querySelectorAll('details').forEach(d => { d.open = true; });
  document.querySelectorAll('.toggle-hidden').forEach(e => e.classList.remove('toggle-hidden'));
}"""

EQUATIONS_REPORT = """() => {
  const article = document.querySelector('.bd-article') || document.body;
  const screen = document.documentElement.clientWidth;
  const scrolls = (s) => s.overflowX === 'auto' || s.overflowX === 'scroll';
  const name = (e) => e.tagName.toLowerCase() + (typeof e.className === 'string' && e.className ? '.' + e.className.split(' ')[0] : '');
  const label = (m) => (m.getAttribute('aria-label') || m.textContent || '').trim().slice(0, 60);
  const note = (map, key, px) => map.set(key, Math.max(map.get(key) || 0, Math.round(px)));
  const flagged = [];
  let equations = 0, unseen = 0;
  for (const m of article.querySelectorAll('mjx-container[display="true"]')) {
    equations++;
    if (m.getBoundingClientRect().width === 0) { unseen++; continue; }
    const problems = new Map();  // what is wrong, and where -> the most px of math it concerns
    let glyphs = 0;
    for (const g of m.querySelectorAll('mjx-c, mjx-line')) {
      const r = g.getBoundingClientRect();
      if (r.width <= 0) continue;
      glyphs++;
      let left = r.left, right = r.right;  // the part of the glyph not yet cut by an ancestor
      for (let e = g.parentElement; e && e !== document.documentElement; e = e.parentElement) {
        const s = getComputedStyle(e);
        if (s.overflowX === 'visible') continue;
        const b = e.getBoundingClientRect();
        const shownLeft = b.left + e.clientLeft, shownRight = shownLeft + e.clientWidth;  // its visible box
        const reachLeft = shownLeft - e.scrollLeft, reachRight = reachLeft + e.scrollWidth;  // what its scroll reaches
        const outside = Math.max(shownLeft - left, right - shownRight);
        if (left < reachLeft - 1) note(problems, 'cut on the left by ' + name(e) + ', where no scroll reaches', reachLeft - left);
        else if (right > reachRight + 1) note(problems, 'cut on the right by ' + name(e), right - reachRight);
        else if (outside > 1) {
          if (!scrolls(s)) note(problems, 'hidden by ' + name(e) + ' (overflow-x: ' + s.overflowX + ')', outside);
          else if (!(e.scrollWidth > e.clientWidth)) note(problems, 'outside ' + name(e) + ', which does not scroll', outside);
          else if (!(e.offsetHeight - e.clientHeight - 2 * e.clientTop > 0)) note(problems, 'the scroll bar of ' + name(e) + ' is not drawn', outside);
        }
        left = Math.max(left, shownLeft); right = Math.min(right, shownRight);
        if (right <= left) break;
      }
      if (right > left && (left < -1 || right > screen + 1)) note(problems, 'off the screen', Math.max(-left, right - screen));
    }
    if (!glyphs) problems.set('no glyph (mjx-c) measured: not MathJax CHTML output?', 0);
    if (problems.size) flagged.push(label(m) + ': ' + [...problems].map(([k, v]) => k + ' (' + v + ' px)').join('; '));
  }
  return {equations, unseen, flagged};
}"""

DOCUMENT_WIDTH = """() => ({
  scroll_width: document.documentElement.scrollWidth, client_width: document.documentElement.clientWidth,
  inner_width: window.innerWidth,
})"""

# What sticks out of the screen, to say what to fix when the page is too wide: the innermost elements
# (or their text: an element's scrollWidth counts the text it overflows with) reaching past it, not
# inside a box that scrolls or clips.
WIDE_ELEMENTS = """() => {
  const screen = document.documentElement.clientWidth;
  const clipped = (e) => { for (let p = e.parentElement; p && p !== document.body; p = p.parentElement)
    if (getComputedStyle(p).overflowX !== 'visible') return true; return false; };
  const reach = (e) => { const r = e.getBoundingClientRect(); if (!(r.width > 0 || r.height > 0)) return 0;
    return getComputedStyle(e).overflowX === 'visible' ? Math.max(r.right, r.left + e.scrollWidth) : r.right; };
  const wide = (e) => reach(e) > screen + 1 && getComputedStyle(e).position !== 'fixed' && !clipped(e);
  return [...document.querySelectorAll('body *')].filter(e => wide(e) && ![...e.children].some(wide)).slice(0, 8)
    .map(e => e.tagName.toLowerCase() + '.' + String(e.className).split(' ')[0] + ' to ' + Math.round(reach(e)) + ' px: '
              + (e.textContent || '').trim().slice(0, 50));
}"""


def open_page(chromium, served_book, book, docname, width, **options):
    """A new page at ``width`` px (a new browser context with ``options``), loaded, typeset, with its
    widgets rendered and its folds open."""
    context = chromium.new_context(viewport={"width": width, "height": 900}, **options)
    page = context.new_page()
    page.set_default_timeout(60_000)
    page.route("**/*", lambda route: route.continue_() if route.request.url.startswith(served_book) else route.abort())
    page.goto(served_book + f"{docname}.html", wait_until="load")
    source = book.page(docname).read_text(encoding="utf-8")
    if WIDGET_VIEW in source:
        page.wait_for_function(ALL_WIDGETS_RENDERED)
    if 'class="math' in source:
        page.wait_for_function("() => window.MathJax && MathJax.startup && MathJax.startup.promise")
        page.evaluate("() => MathJax.startup.promise")
    page.evaluate(REVEAL)
    page.wait_for_timeout(100)
    return context, page


@pytest.mark.parametrize("width", WIDTHS)
@pytest.mark.parametrize("docname", BROWSER_PAGES)
def test_equations_whole_and_page_no_wider_than_the_screen(chromium, served_book, book, docname, width):
    """Every display equation, tag included, is whole or in a box that scrolls to it with a drawn scroll
    bar; and the page itself does not scroll sideways (document.documentElement.scrollWidth <=
    clientWidth: the API page was 861 px wide at 800 px, the general index 691 px at 390)."""
    context, page = open_page(chromium, served_book, book, docname, width)
    try:
        equations = page.evaluate(EQUATIONS_REPORT)
        document = page.evaluate(DOCUMENT_WIDTH)
        wide = page.evaluate(WIDE_ELEMENTS) if document["scroll_width"] > document["client_width"] else []
    finally:
        context.close()
    failures = []
    if equations["flagged"]:
        failures.append(f"{len(equations['flagged'])} of {equations['equations']} display equations not whole at {width} px:\n  "
                        + "\n  ".join(equations["flagged"]))
    if equations["unseen"]:
        failures.append(f"{equations['unseen']} display equations still hidden after opening every fold")
    if document["scroll_width"] > document["client_width"]:
        failures.append(f"the page is {document['scroll_width']} px wide on a {document['client_width']} px screen "
                        f"(window {document['inner_width']} px); sticking out: {wide}")
    assert not failures, "\n".join(failures)


# --- figures and players on a phone ----------------------------------------------------------------

# The figures of the text: images of figures, of cells' outputs and of the page (not the players'
# frames, nor the explorers' widget pictures, nor the theme's logo outside the article).
FIGURE_IMAGES = """() => [...document.querySelectorAll('.bd-article img')]
  .filter(img => !img.closest('.animation, .jupyter-widgets, .widget-output'))"""
FIGURES_REPORT = """() => (%s)().map(img => {
  const link = img.closest('a');
  return {src: img.currentSrc || img.src, href: link ? link.href : null, shown: img.complete && img.naturalWidth > 0,
          natural: img.naturalWidth, drawn: Math.round(img.getBoundingClientRect().width)};
})""" % FIGURE_IMAGES

PLAYERS_FIT = """() => {
  const screen = document.documentElement.clientWidth;
  return [...document.querySelectorAll('.animation')].map(player => {
    const box = player.closest('.output, .cell_output, .bd-article').getBoundingClientRect();
    const parts = [player.querySelector('img'), ...player.querySelectorAll('input.anim-slider, .anim-buttons button, .anim-state input, .anim-state label')];
    const out = parts.filter(e => { const r = e.getBoundingClientRect();
      return !(r.width > 0 && r.left >= Math.max(box.left, 0) - 1 && r.right <= Math.min(box.right, screen) + 1); });
    const img = player.querySelector('img');
    return {id: img.id, parts: parts.length, out: out.map(e => (e.title || e.tagName.toLowerCase() + (e.className ? '.' + e.className : '')) + ' to '
                                                          + Math.round(e.getBoundingClientRect().right) + ' px'),
            box: [Math.round(box.left), Math.round(box.right)], img_width: Math.round(img.getBoundingClientRect().width)};
  });
}"""

PHONE_PAGES = [name for name in BROWSER_PAGES if name.startswith("notebooks/")]  # the chapters: the pages with figures and players


@pytest.mark.parametrize("docname", PHONE_PAGES)
def test_figures_open_full_size_and_players_fit_a_phone(chromium, served_book, book, docname):
    """At 390 px a figure is drawn at about half its size (its text about 4 px): each figure is a link to
    its own image file (book/_ext/full_size_figures.py), which opens full size offline on a tap; and
    each precomputed player fits the column with its picture, slider and buttons all in view."""
    context, page = open_page(chromium, served_book, book, docname, PHONE, has_touch=True)
    try:
        figures = page.evaluate(FIGURES_REPORT)
        players = page.evaluate(PLAYERS_FIT)
        SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        for player in players:
            page.locator(f"#{player['id']}").locator("xpath=..").screenshot(path=str(SCREENSHOTS / f"player-{docname.replace('/', '-')}-{PHONE}.png"))
            break
        tapped = None
        # tap the figure drawn smallest against its own size: the browser shows its image file, full size
        k = min(range(len(figures)), key=lambda i: figures[i]["drawn"] / max(figures[i]["natural"], 1)) if figures else None
        if k is not None and figures[k]["href"]:  # (a figure that is no link is reported below)
            image = page.locator(".bd-article img").nth(page.evaluate("k => [...document.querySelectorAll('.bd-article img')]"
                                                                      ".indexOf((%s)()[k])" % FIGURE_IMAGES, k))
            image.scroll_into_view_if_needed()
            with page.expect_navigation(timeout=10_000):
                image.tap()
            tapped = page.evaluate("() => ({url: location.href, type: document.contentType, "
                                   "width: document.images.length ? document.images[0].naturalWidth : 0})")
    finally:
        context.close()
    assert figures, f"{docname}: no figure found in the page"
    assert all(f["shown"] for f in figures), [f["src"] for f in figures if not f["shown"]]
    unlinked = [f["src"] for f in figures if f["href"] != f["src"]]
    assert not unlinked, f"figures that are not links to their own image file: {unlinked}"
    assert tapped["url"] == figures[k]["src"] and tapped["type"].startswith("image/"), f"a tap on {figures[k]} opened {tapped}"
    assert tapped["width"] == figures[k]["natural"] > figures[k]["drawn"], f"the tapped figure does not open larger, full size: {tapped}, {figures[k]}"
    if builds_players(docname):
        assert players, f"{docname} makes a player, but the page shows none"
    for player in players:
        assert not player["out"], f"at {PHONE} px, parts of the player {player['id']} are outside its column {player['box']}: {player['out']}"
