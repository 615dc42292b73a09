"""The book: it builds with -W, its chapters carry executed outputs, and it works offline.

The book is built once per run by the ``book`` fixture (conftest.py), which
also executes the notebooks. The browser test opens every page in headless
Chromium (Debian's /usr/bin/chromium, driven by playwright) with every
request off 127.0.0.1 blocked, moves the slider of each precomputed player
(the figures that stay interactive with no kernel) and checks that the
picture changes, and saves a screenshot of each page under
_build/screenshots/.
"""

import importlib
import json
import re
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import urlparse

import pytest

try:
    from playwright.sync_api import TimeoutError as PlaywrightTimeout, sync_playwright
except ImportError:  # the browser test then skips, or fails in CI
    PlaywrightTimeout, sync_playwright = TimeoutError, None

from conftest import BUILD, ROOT, html_pages, notebook_source, toc_docnames

DOCNAMES = toc_docnames()
NOTEBOOK_DOCS = [name for name in DOCNAMES if notebook_source(name) is not None]
COMMITTED_NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))

WIDGET_STATE = "application/vnd.jupyter.widget-state+json"
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"


# --- reading built pages ----------------------------------------------------

class _Elements(HTMLParser):
    """The start tags of a page, each with its attributes and its ancestors' classes (and tags, as "<figure>")."""

    VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source", "track", "wbr"}

    def __init__(self):
        super().__init__()
        self.open = []  # (tag, classes) of the open elements
        self.found = []  # (tag, attrs, classes of the ancestors)

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        ancestors = {cls for _, classes in self.open for cls in classes}
        self.found.append((tag, attrs, ancestors))
        if tag not in self.VOID:
            self.open.append((tag, (attrs.get("class") or "").split() + [f"<{tag}>"]))

    def handle_startendtag(self, tag, attrs):
        ancestors = {cls for _, classes in self.open for cls in classes}
        self.found.append((tag, dict(attrs), ancestors))

    def handle_endtag(self, tag):
        for i in range(len(self.open) - 1, -1, -1):
            if self.open[i][0] == tag:
                del self.open[i:]
                break


def elements(path):
    parser = _Elements()
    parser.feed(path.read_text(encoding="utf-8"))
    return parser.found


def built_pages(book):
    """Every HTML page of the built book (not the sources or the static files)."""
    return html_pages(book.html)


# --- the build --------------------------------------------------------------

def test_book_builds_with_warnings_as_errors(book):
    # The fixture already failed, with the log, if `jupyter-book build -W` did.
    assert "build succeeded" in book.output
    missing = [name for name in DOCNAMES if not book.page(name).is_file()]
    assert not missing, f"toc documents without an HTML page: {missing}"
    # index.html is only a redirect to the toc's root document.
    assert f"url={DOCNAMES[0]}.html" in (book.html / "index.html").read_text(encoding="utf-8")


def test_no_notebook_waits_out_a_cell_timeout(book):
    """Every notebook executes in less than one cell timeout (``execute.timeout`` in _config.yml).

    A reply lost on the way to the executing client is read only when the cell's
    wait times out: the explorers' cells once took the whole 120 s on a busy
    machine (see gearlib.explorers.rendering.show_figure), which made the build 2 minutes
    longer and no error said so.  Our slowest notebook takes about 30 s.
    """
    import yaml

    timeout = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8"))["execute"]["timeout"]
    executed = {Path(path).name: float(seconds) for path, seconds in
                re.findall(r"^(\S+\.ipynb): Executed notebook in ([0-9.]+) seconds", book.output, flags=re.M)}
    assert len(executed) == len(NOTEBOOK_DOCS), f"execution times found in the build log: {executed}"
    slow = {name: seconds for name, seconds in executed.items() if seconds >= timeout}
    assert not slow, f"notebooks that took a whole cell timeout ({timeout} s) or more: {slow}"


def notebook_calls(docname: str, call: str) -> bool:
    """Whether the notebook behind a toc document has ``call`` in its source (False for a plain page)."""
    source = notebook_source(docname)
    return source is not None and call in source.read_text(encoding="utf-8")


def builds_widgets(docname: str) -> bool:
    """Whether a chapter notebook builds an explorer (the discussion chapter has none)."""
    return notebook_calls(docname, "_explorer(")


@pytest.mark.parametrize("docname", NOTEBOOK_DOCS)
def test_chapter_page_has_executed_outputs(book, docname):
    page = book.page(docname)
    found = elements(page)

    # A player's <img> (matplotlib's to_jshtml) gets its frames from its script, so it has no src here.
    # A figure is a cell output, or a numbered figure glued from one (myst-nb {glue:figure}, issue 15).
    images = [
        attrs["src"] for tag, attrs, ancestors in found
        if tag == "img" and ("cell_output" in ancestors or "<figure>" in ancestors) and not (attrs.get("id") or "").startswith("_anim_img")
    ]
    assert images, f"{page.name}: no image (matplotlib figure) in any cell output or glued figure; were the cells executed?"
    for src in images:
        assert src.startswith("data:") or (page.parent / src).is_file(), f"{page.name}: image {src} is not in the build"

    scripts = [attrs.get("type") for tag, attrs, _ in found if tag == "script"]
    if builds_widgets(docname):
        assert WIDGET_STATE in scripts, f"{page.name}: no saved widget state; the static page would show no widgets"
        assert WIDGET_VIEW in scripts, f"{page.name}: no widget view in any cell output"


def table_cells(page) -> list[str]:
    """The texts of the table cells of a chapter page's cell outputs (the tables a reader sees)."""
    import html as html_module

    source = page.read_text(encoding="utf-8")
    outputs = re.findall(r'<div class="cell_output docutils container">(.*?)</div>\s*</div>\s*</div>', source, re.DOTALL)
    return [html_module.unescape(re.sub(r"<[^>]+>", "", cell)).strip()
            for output in outputs for cell in re.findall(r"<t[dh][^>]*>(.*?)</t[dh]>", output, re.DOTALL)]


def significant_digits(number: str) -> int:
    """Digits of a printed number that carry its value: "6303.030303" has 10, "0.029509" 5, "1.976862e-06" 7."""
    return len(number.split("e")[0].replace("-", "").replace(".", "").lstrip("0"))


@pytest.mark.parametrize("docname", NOTEBOOK_DOCS)
def test_no_chapter_shows_a_raw_data_frame(book, docname):
    """Issue 27: raw frames reached the reader (6303.030303 rpm, 1.976862e-06 m beside µin, 473.0 µin). A chapter's
    outputs show no pandas frame as pandas prints it (its HTML has class "dataframe"; gearlib.notebook.table and a
    formatted Styler do not), and no table cell a number with more than 6 significant digits. (Printed lines may need
    more: chapter 1's undercut warning tells a form radius of 25.35997 mm from a base radius of 25.35995 mm; that no
    frame is printed is held by tests/test_notebook.py.)"""
    page = book.page(docname)
    raw = page.read_text(encoding="utf-8").count('class="dataframe"')
    assert not raw, f"{page.name}: {raw} data frames shown as pandas prints them; use gearlib.notebook.table"
    numbers = [n for cell in table_cells(page) for n in re.findall(r"(?<![\w.])-?\d+\.\d+(?:e[-+]\d+)?", cell)]
    long = [n for n in numbers if significant_digits(n) > 6]
    assert not long, f"{page.name}: numbers with more digits than a reader can use: {long[:10]}"


# --- the committed notebooks ------------------------------------------------

@pytest.mark.parametrize("path", COMMITTED_NOTEBOOKS, ids=lambda p: p.name)
def test_committed_notebook_has_no_outputs(path):
    notebook = json.loads(path.read_text(encoding="utf-8"))
    dirty = [
        f"cell {i}: {len(cell.get('outputs', []))} outputs, execution_count {cell.get('execution_count')}"
        for i, cell in enumerate(notebook["cells"])
        if cell["cell_type"] == "code" and (cell.get("outputs") or cell.get("execution_count") is not None)
    ]
    assert not dirty, f"{path.name} is committed with outputs (clear them before committing): {dirty}"
    # Widget state must come from the book's execution, never from git (it would be stale).
    assert "widgets" not in notebook.get("metadata", {}), f"{path.name} is committed with saved widget state"


# --- offline: no page points at the network ----------------------------------

# Tags and attributes the browser fetches when the page loads.
FETCHED = {"script": "src", "img": "src", "iframe": "src", "source": "src", "audio": "src", "video": "src", "embed": "src"}
FETCHED_LINK_RELS = {"stylesheet", "preload", "modulepreload", "prefetch", "icon", "shortcut", "apple-touch-icon", "manifest"}


def test_no_caption_carries_sphinxs_own_number(book):
    """Captions carry the report's numbers ("Figure III.4"), so Sphinx's count ("Fig. 22 Figure III.4.")
    must not appear: numfig is false (book/_ext/no_sphinx_numbers.py holds it there; issue 15)."""
    numbered = [f"{page.relative_to(book.html)}: {len(re.findall('caption-number', page.read_text(encoding='utf-8')))}"
                for page in built_pages(book) if "caption-number" in page.read_text(encoding="utf-8")]
    assert not numbered, "pages with Sphinx-numbered captions:\n" + "\n".join(numbered)


def test_no_page_loads_scripts_or_styles_from_the_network(book):
    remote = []
    for page in built_pages(book):
        for tag, attrs, _ in elements(page):
            if tag == "link" and FETCHED_LINK_RELS & set((attrs.get("rel") or "").lower().split()):
                url = attrs.get("href") or ""
            else:
                url = attrs.get(FETCHED.get(tag, ""), "") or ""
            if re.match(r"\s*(https?:)?//", url, re.IGNORECASE):
                remote.append(f"{page.relative_to(book.html)}: <{tag}> {url}")
    assert not remote, "pages load files from the network:\n" + "\n".join(remote)


# --- in a browser, offline ----------------------------------------------------


SCREENSHOTS = BUILD / "screenshots"

# The toc's pages, plus Sphinx's search and index pages, which have their own
# scripts (the search index) and must work offline too. index.html is left out:
# it is only a redirect to the root page (checked above).
# The API reference adds the module index and, through sphinx.ext.viewcode, a
# highlighted source page for each public module of gearlib; for a package
# (gearlib/dynamics/) one for each submodule that defines a name it exports.
# The deprecated gearlib.plotting and gearlib.widgets (issue 26) are not documented, so they have no source page.
GEARLIB_MODULES = sorted(p.stem for p in (ROOT / "gearlib").glob("*.py") if not p.stem.startswith("_") and p.stem not in ("plotting", "widgets"))
GEARLIB_PACKAGES = sorted(p.parent.name for p in (ROOT / "gearlib").glob("*/__init__.py") if not p.parent.name.startswith("_"))


def _package_source_pages(package):
    module = importlib.import_module(f"gearlib.{package}")
    defining = {getattr(getattr(module, name), "__module__", None) for name in module.__all__}  # None: a number, a tuple
    # the rooms' pages, and the package's own where its __init__ defines a documented object (gearlib.case does)
    return sorted("_modules/" + name.replace(".", "/") for name in defining
                  if name and (name.startswith(module.__name__ + ".") or name == module.__name__))


SOURCE_PAGES = (
    [f"_modules/gearlib/{name}" for name in GEARLIB_MODULES]
    + [page for package in GEARLIB_PACKAGES for page in _package_source_pages(package)]
)
# The source pages are one template (sphinx.ext.viewcode) around a highlighted listing, and the
# links, network and size tests read every one of them. In the browser, two stand for the rest:
# the longest listing of the explorers (gearlib.widgets before issue 26) and one of the dynamics package
# (both a level deeper, in a package: their paths start ../../../).
# Opening all 26 took about 80 s of the test run's CPU for nothing those two do not show (issue 13).
BROWSER_SOURCE_PAGES = ["_modules/gearlib/explorers/base", "_modules/gearlib/dynamics/periodic"]
BROWSER_PAGES = DOCNAMES + ["search", "genindex", "py-modindex", "_modules/index"] + BROWSER_SOURCE_PAGES

# No failed request and no page error is allowed. The known ones are fixed:
# "Identifier 'THEBE_JS_URL' has already been declared" by leaving out
# sphinx_thebe (_config.yml); "Cannot read properties of undefined (reading
# 'Queue')" from the widgets' MathJax 2 calls by book/_js/ipywidgets-mathjax3.js;
# the 404s of the widgets' icon fonts by book/_js/require-config.js.

# JavaScript run in the page. A saved widget view is rendered when html-manager
# has put a div.widget-subarea with the widget in front of its <script>.
VIEW_IS_RENDERED = """s => {
  const area = s.previousElementSibling;
  return area && area.classList.contains('widget-subarea') && area.querySelector('.jupyter-widgets');
}"""
ALL_WIDGETS_RENDERED = """() => {
  const views = [...document.querySelectorAll('script[type="%s"]')];
  return views.length > 0 && views.every(%s);
}""" % (WIDGET_VIEW, VIEW_IS_RENDERED)
WIDGETS_REPORT = """() => {
  const views = [...document.querySelectorAll('script[type="%s"]')];
  const sliders = [...document.querySelectorAll('.widget-slider')];
  return {
    views: views.length,
    rendered: views.filter(%s).length,
    sliders: sliders.length,
    visible_sliders: sliders.filter(s => s.getBoundingClientRect().width > 0).length,
    errors: [...document.querySelectorAll('.widget-subarea')].filter(a => /Error displaying widget/.test(a.textContent)).length,
    // issue 15: with no kernel, every control of an explorer is inactive and says how to run it live
    active_controls: [...document.querySelectorAll('.jupyter-widgets-disconnected :is(input, select, button, textarea)')]
      .filter(e => !e.disabled).map(e => e.outerHTML.slice(0, 80)),
    explorers: [...document.querySelectorAll('.widget-subarea > .jupyter-widgets-disconnected')].length,
    explained: [...document.querySelectorAll('.widget-subarea > .jupyter-widgets-disconnected')]
      .filter(e => /need a running kernel/.test(getComputedStyle(e, '::before').content)).length,
    // each explorer's figure: the PNG its Output widget holds in the saved widget state
    pictured: [...document.querySelectorAll('.widget-subarea > .jupyter-widgets-disconnected')]
      .filter(e => [...e.querySelectorAll('.widget-output img')].some(img => img.complete && img.naturalWidth > 0)).length,
    // slider labels and values pushed out of their output area (a widget wider than the page's column)
    clipped: [...document.querySelectorAll('.widget-slider .widget-label, .widget-slider .widget-readout')].filter(e => {
      const r = e.getBoundingClientRect(), area = e.closest('.widget-subarea').getBoundingClientRect();
      return r.width > 0 && (r.left < area.left - 1 || r.right > area.right + 1);
    }).map(e => e.textContent.trim()),
  };
}""" % (WIDGET_VIEW, VIEW_IS_RENDERED)
# Stray "$" in the text is math MyST did not recognise (e.g. $$ not in a paragraph of its own).
MATH_REPORT = """() => {
  const text = [];
  const walker = document.createTreeWalker(document.querySelector('article') || document.body, NodeFilter.SHOW_TEXT, {
    acceptNode: n => n.parentElement.closest('pre, code, script, style, mjx-container')
      ? NodeFilter.FILTER_REJECT : NodeFilter.FILTER_ACCEPT,
  });
  while (walker.nextNode()) text.push(walker.currentNode.textContent);
  const all = text.join(' ');
  const strays = [];
  for (let i = all.indexOf('$'); i >= 0; i = all.indexOf('$', i + 1)) strays.push(all.slice(Math.max(0, i - 40), i + 40));
  return {
    math: document.querySelectorAll('.math').length,
    unrendered: [...document.querySelectorAll('.math')].filter(m => !m.querySelector('mjx-container')).map(m => m.textContent.slice(0, 80)),
    tex_errors: [...document.querySelectorAll('mjx-merror')].map(e => e.textContent.slice(0, 80)),
    stray_dollars: strays,
  };
}"""
IMAGES_REPORT = """() => {
  const images = [...document.querySelectorAll('.cell_output img, .widget-output img')];
  return {
    shown: images.filter(img => img.complete && img.naturalWidth > 0).length,
    broken: images.filter(img => !(img.complete && img.naturalWidth > 0)).map(img => img.getAttribute('src')),
  };
}"""


# matplotlib's animation player (to_jshtml), made by gearlib.explorers.Explorer.static_player:
# an <img> showing one frame and a range <input> choosing it, in a div.animation.
PLAYERS_REPORT = """() => [...document.querySelectorAll('.animation')].map(player => {
  const slider = player.querySelector('input.anim-slider'), img = player.querySelector('img');
  return {
    slider: slider && slider.id, img: img && img.id, frames: slider ? Number(slider.max) + 1 : 0,
    src: img ? img.src : '', shown: !!img && img.complete && img.naturalWidth > 0,
    // the buttons' Font Awesome icons, drawn as <svg> by the theme's own copy (none from a CDN)
    icons: player.querySelectorAll('.anim-buttons svg').length,
    buttons: player.querySelectorAll('.anim-buttons button').length,
  };
})"""


def builds_players(docname: str) -> bool:
    """Whether a chapter notebook makes a precomputed player for the static book."""
    return notebook_calls(docname, ".static_player(")


def move_players(page) -> list:
    """Drag each player's slider to its last frame and back; say what the picture did."""
    moved = []
    for player in page.evaluate(PLAYERS_REPORT):
        slider, img = page.locator(f"#{player['slider']}"), page.locator(f"#{player['img']}")
        first_png = img.screenshot()
        slider.focus()
        slider.press("End")  # the keyboard moves a range input and fires its input event, as a drag does
        page.wait_for_function("([id, src]) => document.getElementById(id).src !== src", arg=[player["img"], player["src"]], timeout=5_000)
        last = page.evaluate("id => { const i = document.getElementById(id); return {src: i.src, shown: i.complete && i.naturalWidth > 0}; }", player["img"])
        last_png = img.screenshot()
        slider.press("Home")
        back = page.evaluate("id => document.getElementById(id).src", player["img"])
        moved.append(player | {
            "src_changed": last["src"] != player["src"], "last_shown": last["shown"],
            "picture_changed": last_png != first_png, "back_to_first": back == player["src"],
        })
    return moved


def test_browser_test_covers_every_built_page(book):
    """A page added to the build (a new toc entry) is opened below too; a new module's source page is
    one of SOURCE_PAGES, of which BROWSER_SOURCE_PAGES are opened."""
    pages = {str(p.relative_to(book.html).with_suffix("")) for p in built_pages(book)} - {"index"}
    listed = set(BROWSER_PAGES) | set(SOURCE_PAGES)
    assert pages == listed, f"built but not listed: {sorted(pages - listed)}; listed but not built: {sorted(listed - pages)}"
    assert set(BROWSER_SOURCE_PAGES) <= set(SOURCE_PAGES)


@pytest.mark.parametrize("docname", BROWSER_PAGES)
def test_page_renders_offline_in_a_browser(chromium, served_book, book, docname):
    source = book.page(docname).read_text(encoding="utf-8")
    has_math = 'class="math' in source  # Sphinx marks math as span.math and div.math
    is_chapter = docname in NOTEBOOK_DOCS and builds_widgets(docname)

    outside, failed, page_errors = [], [], []

    def only_localhost(route):
        if urlparse(route.request.url).hostname == "127.0.0.1":
            route.continue_()
        else:
            outside.append(route.request.url)
            route.abort()

    context = chromium.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()
    page.set_default_timeout(30_000)
    page.route("**/*", only_localhost)
    page.on("response", lambda response: response.status >= 400 and failed.append(f"{response.status} {response.url}"))
    page.on("pageerror", lambda error: page_errors.append(str(error)))
    try:
        page.goto(served_book + f"{docname}.html", wait_until="load")
        if is_chapter:
            # The widgets render after "load"; wait until every saved view has (or time out).
            try:
                page.wait_for_function(ALL_WIDGETS_RENDERED)
            except PlaywrightTimeout:
                pass  # the report below says what did not render
            widgets = page.evaluate(WIDGETS_REPORT)
        if has_math:
            try:
                page.wait_for_function("() => window.MathJax && MathJax.startup && MathJax.startup.promise")
                page.evaluate("() => MathJax.startup.promise")  # initial typesetting, then the widgets' labels
            except PlaywrightTimeout:
                pass  # MathJax did not load: the report below shows the math unrendered
        math = page.evaluate(MATH_REPORT)  # on every page: a page with only raw "$...$" has no .math
        try:
            players = move_players(page)
        except PlaywrightTimeout as exc:
            players = [{"error": f"moving a player's slider did not change its picture: {exc}"}]
        images = page.evaluate(IMAGES_REPORT)
        SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        layout = {}
        long_page = docname.startswith("_modules/") or docname == "book/api"
        # The same page laid out again at a laptop's, a tablet's and a phone's width, before the
        # full-page screenshot (Playwright hides the scroll bars for that one, and after it).
        # (The API reference, its page and its highlighted source listings, is laid out at one width:
        # the same stylesheet applies, and MathJax relaying out its 0.9 MB page at each width would
        # cost more than the rest of the book's pages together.)
        for width in (1280,) if long_page else (1280, 800, 390):
            page.set_viewport_size({"width": width, "height": 900})
            page.wait_for_timeout(150)
            layout[width] = page.evaluate(OVERFLOW_REPORT)
            if width != 1280:
                page.screenshot(path=str(SCREENSHOTS / f"{docname.replace('/', '-')}-{width}.png"))
        page.set_viewport_size({"width": 1280, "height": 900})
        # the whole page, except for the API reference and its long source listings (their top is
        # enough to see them render; a full-page one of the API page took 25-45 s)
        page.screenshot(path=str(SCREENSHOTS / f"{docname.replace('/', '-')}.png"), full_page=not long_page)
    finally:
        context.close()

    for width, found in layout.items():
        assert not found["cut_equations"], f"at {width} px, display equations cut off with no scroll: {found['cut_equations']}"
        assert not found["hidden_overflow"], f"at {width} px, content wider than its box with no visible scroll bar: {found['hidden_overflow']}"
    assert not outside, f"requests off 127.0.0.1 (blocked): {outside}"
    assert not failed, f"failed requests (a file missing from the build?): {failed}"
    assert not page_errors, f"page errors: {page_errors}"
    assert not images["broken"], f"images that did not load: {images['broken']}"
    if has_math:
        assert math["math"] > 0 and not math["unrendered"], f"math MathJax did not render: {math['unrendered']}"
        assert not math["tex_errors"], f"TeX errors: {math['tex_errors']}"
    assert not math["stray_dollars"], f"text with a stray $, math left raw: {math['stray_dollars']}"
    if is_chapter:
        assert widgets["views"] > 0 and widgets["rendered"] == widgets["views"], f"widgets not rendered: {widgets}"
        assert widgets["errors"] == 0, f"widgets show 'Error displaying widget': {widgets}"
        assert widgets["visible_sliders"] > 0, f"no slider shown: {widgets}"
        assert not widgets["active_controls"], f"explorer controls that look live with no kernel: {widgets['active_controls']}"
        assert widgets["explorers"] > 0 and widgets["explained"] == widgets["explorers"], f"inactive explorers without the line on how to run them: {widgets}"
        assert widgets["pictured"] == widgets["explorers"], f"explorers that show no figure: {widgets}"
        assert not widgets["clipped"], f"slider labels or values cut off, the widget is wider than the page: {widgets['clipped']}"
        assert images["shown"] > 0, "no figure shown in the chapter's cell outputs"
    if builds_players(docname):
        assert players, "the notebook makes a static player, but the page shows none"
    for player in players:
        assert "error" not in player, player.get("error")
        assert player["frames"] >= 2 and player["shown"], f"player without frames or picture: {player}"
        assert player["src_changed"] and player["last_shown"], f"moving the slider did not show another frame: {player}"
        assert player["picture_changed"], f"the player's picture looks the same after moving its slider: {player}"
        assert player["back_to_first"], f"the slider's first position does not show the first frame again: {player}"
        assert player["icons"] == player["buttons"] > 0, f"player buttons without their icons (Font Awesome missing?): {player}"


@pytest.mark.parametrize("path", COMMITTED_NOTEBOOKS, ids=lambda p: p.stem)
def test_chapter_ends_with_exercises_and_hidden_solutions(path):
    """Each chapter ends with three to five exercises (issue 15: at least three, chapter 7 included).
    Each solution is a code cell hidden behind a toggle (the book build executes it, so a failing
    solution fails the build), followed by its interpretation: a markdown cell holding a folded
    ``{admonition} Interpretation`` (``:class: dropdown``) that says what a student should conclude."""
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    assert any("## Exercises" in "".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
    solutions = [k for k, c in enumerate(cells) if c["cell_type"] == "code" and "hide-cell" in c.get("metadata", {}).get("tags", [])]
    assert 3 <= len(solutions) <= 5, f"{path.name}: {len(solutions)} exercise solutions"
    for k in solutions:
        after = "".join(cells[k + 1]["source"]) if k + 1 < len(cells) and cells[k + 1]["cell_type"] == "markdown" else ""
        assert "{admonition} Interpretation" in after and ":class: dropdown" in after, (
            f"{path.name}: the solution in cell {k} is not followed by a folded Interpretation admonition")


# Issue 15: nothing wider than the column is cut off without a visible scroll bar (book/_js/book.css).
OVERFLOW_REPORT = """() => {
  const article = document.querySelector('.bd-article');
  if (!article) return {cut_equations: [], hidden_overflow: []};
  const box = article.getBoundingClientRect();
  const scroller = (el) => {
    for (let e = el; e && e !== article; e = e.parentElement) {
      const s = getComputedStyle(e);
      if ((s.overflowX === 'auto' || s.overflowX === 'scroll') && e.scrollWidth > e.clientWidth + 1) return e;
    }
    return null;
  };
  const name = (e) => e.tagName.toLowerCase() + (e.className && typeof e.className === 'string' ? '.' + e.className.split(' ')[0] : '');
  const cut = [];
  for (const m of article.querySelectorAll('mjx-container[display="true"]')) {
    const inner = (m.firstElementChild || m).getBoundingClientRect();
    if (inner.width > 0 && (inner.left < box.left - 1 || inner.right > box.right + 1) && !scroller(m.firstElementChild || m))
      cut.push((m.getAttribute('aria-label') || m.textContent).slice(0, 60));
  }
  const hidden = [];
  for (const e of article.querySelectorAll('*')) {
    const s = getComputedStyle(e);
    if ((s.overflowX === 'auto' || s.overflowX === 'scroll') && e.scrollWidth > e.clientWidth + 4 && e.clientWidth > 0
        && e.offsetHeight - e.clientHeight <= 0 && e.getBoundingClientRect().height > 0)
      hidden.push(name(e) + ' ' + e.scrollWidth + '>' + e.clientWidth);
    if (hidden.length > 5) break;
  }
  return {cut_equations: cut, hidden_overflow: hidden};
}"""


# Issue 15: the sidebar buttons open and close the chapter list and the page's contents at every width.
SIDEBAR_WIDTHS = (1280, 800, 390)
SIDEBAR_PAGES = ("book/intro", "notebooks/05_parametric_study")

SIDEBAR_STATE = """(kind) => {
  const dialog = document.getElementById(`pst-${kind}-sidebar-modal`);
  const visible = Array.from(document.querySelectorAll(`.${kind}-toggle`)).filter((b) => {
    const r = b.getBoundingClientRect(); const s = getComputedStyle(b);
    return r.width > 0 && r.height > 0 && s.visibility !== "hidden" && s.display !== "none";
  });
  const links = dialog ? Array.from(dialog.querySelectorAll("a")).filter((a) => a.getBoundingClientRect().width > 0).length : 0;
  return {open: !!(dialog && dialog.open), links: links, visible_buttons: visible.length};
}"""


@pytest.mark.parametrize("width", SIDEBAR_WIDTHS)
@pytest.mark.parametrize("docname", SIDEBAR_PAGES)
def test_sidebar_buttons_open_and_close(chromium, served_book, book, docname, width):
    """The "toggle primary sidebar" (chapter list) and "on this page" buttons work at 1280, 800 and 390 px:
    below 992 px each opens its panel and Escape closes it; wider, the chapter list's button collapses
    and restores the list (the contents panel is then in the page, without a button).  pydata-sphinx-theme
    0.17 wires only a hidden header button; book/_js/sidebar-toggles.js forwards the visible ones to it."""
    context = chromium.new_context(viewport={"width": width, "height": 900})
    page = context.new_page()
    page.set_default_timeout(30_000)
    try:
        page.goto(served_book + f"{docname}.html", wait_until="load")
        if width >= 992:  # wide: the chapter list is in the page, and its button collapses and restores it
            shown = "() => !document.getElementById('pst-primary-sidebar').classList.contains('pst-sidebar-hidden')"
            assert page.evaluate(shown) and page.locator("#pst-primary-sidebar a").first.is_visible()
            button = [b for b in page.locator(".primary-toggle").all() if b.is_visible()][0]
            button.click()
            page.wait_for_function(f"() => !({shown})()")
            SCREENSHOTS.mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(SCREENSHOTS / f"sidebar-primary-collapsed-{docname.replace('/', '-')}-{width}.png"))
            button.click()
            page.wait_for_function(shown)
        for kind in ("primary", "secondary") if width < 992 else ("secondary",):
            before = page.evaluate(SIDEBAR_STATE, kind)
            if kind == "secondary" and before["visible_buttons"] == 0:
                continue  # a page with no contents panel at this width shows it inline
            assert before["visible_buttons"] >= 1 and not before["open"], (kind, width, before)
            buttons = page.locator(f".{kind}-toggle").all()
            visible = [b for b in buttons if b.is_visible()]
            visible[0].click()
            page.wait_for_function(f"() => document.getElementById('pst-{kind}-sidebar-modal').open")
            opened = page.evaluate(SIDEBAR_STATE, kind)
            assert opened["open"] and opened["links"] > 0, (kind, width, opened)
            SCREENSHOTS.mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(SCREENSHOTS / f"sidebar-{kind}-{docname.replace('/', '-')}-{width}.png"))
            page.keyboard.press("Escape")
            page.wait_for_function(f"() => !document.getElementById('pst-{kind}-sidebar-modal').open")
    finally:
        context.close()
