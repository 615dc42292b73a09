"""The built book's links, its figure index and its page sizes, checked offline.

The book is read as a reader with no network gets it: the files of
``_build/html``. Every HTML page (not ``_sources``/``_static``) is parsed once.

* Links: every relative ``href`` of ``<a>``/``<link>`` and ``src`` of
  ``<img>``/``<script>``/``<source>``/``<iframe>`` names a file of the build,
  and its ``#fragment`` an ``id`` (or ``<a name>``) of the target page. A
  broken link offline has no server to redirect it. ``http(s):``, ``mailto:``,
  ``javascript:`` and ``data:`` URLs are not followed.
* The figure index (book/figures.md): its table lists every figure captioned
  in the report's text (the list committed in tests/data/report_figures.txt,
  itself checked against ../shared/report/ where that is present), and every
  entry links to its page (issue 8).
* Page sizes: a page, with the local images it shows, stays under 10 MB. The
  saved widget state and any ``data:`` image are inside the .html file, so
  its size counts them.

The checks are pure functions of the html root, so that they can be run on a
damaged copy of the build to see them fail.
"""

import os
import re
from functools import lru_cache
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

from conftest import ROOT, html_pages

REPORT = ROOT.parent / "shared" / "report"  # the report's text (README: "kept in ../shared/report/")
FIGURE_INDEX = "book/figures.html"
MAX_PAGE_BYTES = 10 * 1024**2

URL_ATTRIBUTE = {"a": "href", "link": "href", "img": "src", "script": "src", "source": "src", "iframe": "src"}
NOT_FOLLOWED = re.compile(r"\s*((mailto|javascript|data|https?):|//)", re.IGNORECASE)
CAPTION = re.compile(r"^Figure (II|III)\.(\d+)", re.MULTILINE)  # a caption line of the report
FIGURE_NUMBER = re.compile(r"(II|III)\.\d+")


# --- reading pages ----------------------------------------------------------

class _Page(HTMLParser):
    """One pass over a page: its ids, its URLs, and its table rows (cell texts, link URLs)."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.ids = set()
        self.urls = []  # (tag, url)
        self.rows = []  # ([cell text, ...], [href, ...])
        self._row = None

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        for key in ("id", "name") if tag == "a" else ("id",):  # <a name=...>: a legacy anchor
            if attrs.get(key):
                self.ids.add(attrs[key])
        url = attrs.get(URL_ATTRIBUTE.get(tag, ""))
        if url is not None:
            self.urls.append((tag, url))
        if tag == "tr":
            self._row = ([], [])
        elif self._row is not None:
            if tag in ("td", "th"):
                self._row[0].append("")
            elif tag == "a" and url:
                self._row[1].append(url)

    def handle_data(self, data):
        if self._row is not None and self._row[0]:
            self._row[0][-1] += data

    def handle_endtag(self, tag):
        if tag == "tr" and self._row is not None:
            self.rows.append(self._row)
            self._row = None


@lru_cache(maxsize=None)
def _parsed(path, mtime_ns, size):
    page = _Page()
    page.feed(path.read_text(encoding="utf-8"))
    page.close()
    return page


def parse(path):
    """The parsed page, cached until the file changes."""
    stat = path.stat()
    return _parsed(path, stat.st_mtime_ns, stat.st_size)



def link_problem(html_root, page, url):
    """Why a URL on a page does not resolve in the build, or None if it does or is not followed.

    Parameters
    ----------
    html_root : Path
        The build's html folder, resolved.
    page : Path
        The page the URL is on.
    url : str
        The href or src, as written.

    Returns
    -------
    str or None
        The reason the link is broken.
    """
    if NOT_FOLLOWED.match(url):
        return None
    parts = urlsplit(url.strip())
    target = Path(os.path.normpath(page.parent / unquote(parts.path))) if parts.path else page
    if not target.is_relative_to(html_root):
        return "points outside the build"
    if target.is_dir():
        target = target / "index.html"
    if not target.is_file():
        return f"no file {target.relative_to(html_root).as_posix()}"
    fragment = unquote(parts.fragment)
    if fragment and target.suffix == ".html" and fragment not in parse(target).ids:
        return f"no id {fragment!r} in {target.relative_to(html_root).as_posix()}"
    return None


# --- the checks, as functions of the html root ---------------------------------

def broken_links(html_root):
    """Every relative link of the build that does not resolve, as "page: <tag> url -> reason"."""
    root = Path(html_root).resolve()
    broken = []
    for page in html_pages(root):
        for tag, url in parse(page).urls:
            reason = link_problem(root, page, url)
            if reason:
                broken.append(f"{page.relative_to(root).as_posix()}: <{tag}> {url} -> {reason}")
    return broken


def external_links(html_root):
    """How many <a> links of the build point at http(s) URLs (not followed offline)."""
    root = Path(html_root).resolve()
    return sum(
        1 for page in html_pages(root) for tag, url in parse(page).urls if tag == "a" and re.match(r"\s*https?:", url, re.I)
    )


def figure_key(number):
    """Sort key of a figure number: "II.3" -> (2, 3), "III.12" -> (3, 12)."""
    part, n = number.split(".")
    return len(part), int(n)


def report_figures(report_dir=REPORT):
    """The figures captioned in the report's text: lines that start with "Figure II.n" or "Figure III.n"."""
    found = set()
    for md in report_dir.glob("*.md"):
        found.update(f"{part}.{n}" for part, n in CAPTION.findall(md.read_text(encoding="utf-8")))
    return sorted(found, key=figure_key)


def figure_index(html_root):
    """The rows of the figure index that name a figure: {figure number: [the URLs the row links to]}."""
    rows = parse(Path(html_root).resolve() / FIGURE_INDEX).rows
    return {cells[0].strip(): links for cells, links in rows if cells and FIGURE_NUMBER.fullmatch(cells[0].strip())}


def figure_link_problems(html_root):
    """Entries of the figure index without a link to a page of the book, or whose link is broken."""
    root = Path(html_root).resolve()
    page = root / FIGURE_INDEX
    problems = []
    for figure, links in figure_index(root).items():
        if not links:
            problems.append(f"{figure}: no link")
        for url in links:
            reason = "not a page of the book" if NOT_FOLLOWED.match(url) else link_problem(root, page, url)
            if reason:
                problems.append(f"{figure}: {url} -> {reason}")
    return problems


def page_sizes(html_root):
    """What each page weighs: its .html (with the data: URIs in it) plus the local images it shows.

    Returns
    -------
    list of (str, int)
        (page, bytes), largest first. An image shown twice on a page counts once.
    """
    root = Path(html_root).resolve()
    sizes = []
    for page in html_pages(root):
        images = {
            Path(os.path.normpath(page.parent / unquote(urlsplit(url.strip()).path)))
            for tag, url in parse(page).urls
            if tag in ("img", "source") and not NOT_FOLLOWED.match(url) and urlsplit(url.strip()).path
        }
        total = page.stat().st_size + sum(image.stat().st_size for image in images if image.is_file())
        sizes.append((page.relative_to(root).as_posix(), total))
    return sorted(sizes, key=lambda item: (-item[1], item[0]))


def size_table(sizes):
    """The page sizes as a text table, one page a line."""
    return "\n".join(f"{size / 1024**2:9.2f} MB  {page}" for page, size in sizes)


# --- the tests ---------------------------------------------------------------

def test_every_relative_link_resolves(book):
    broken = broken_links(book.html)
    assert not broken, (
        f"{len(broken)} broken links in the built book ({external_links(book.html)} external <a> links not followed):\n"
        + "\n".join(broken)
    )


def committed_report_figures():
    """The report's figure numbers as committed in tests/data/report_figures.txt (comments skipped)."""
    lines = (ROOT / "tests" / "data" / "report_figures.txt").read_text(encoding="utf-8").splitlines()
    return [line.strip() for line in lines if line.strip() and not line.startswith("#")]


def test_committed_figure_list_matches_the_report():
    """tests/data/report_figures.txt is the report's captions (checked wherever the report's text is)."""
    if not REPORT.is_dir():
        pytest.skip(f"the report's text is not at {REPORT}; the committed list is used as it is")
    expected = report_figures()
    assert expected, f"no figure caption found in {REPORT}"
    assert committed_report_figures() == expected


def test_figure_index_lists_every_figure_of_the_report(book):
    expected = committed_report_figures()
    assert len(expected) == 32, "II.1-II.20 and III.1-III.12"
    listed = figure_index(book.html)
    missing = [figure for figure in expected if figure not in listed]
    unknown = [figure for figure in listed if figure not in expected]
    assert not missing and not unknown, (
        f"{FIGURE_INDEX}: figures of the report missing from the index: {missing}; "
        f"listed but not captioned in the report: {unknown}"
    )


def test_every_figure_index_entry_links_to_its_page(book):
    problems = figure_link_problems(book.html)
    assert not problems, f"{FIGURE_INDEX}: entries without a working link to their page:\n" + "\n".join(problems)


def test_no_page_weighs_10_mb(book, record_property):
    sizes = page_sizes(book.html)
    table = size_table(sizes)
    (book.html.parent / "page_sizes.txt").write_text(table + "\n", encoding="utf-8")
    record_property("page_sizes", table)
    print(f"page sizes (html with its data: URIs, plus local images):\n{table}")
    page, size = sizes[0]
    assert size < MAX_PAGE_BYTES, f"{page} weighs {size / 1024**2:.1f} MB with its images (limit 10 MB)"


def test_the_landing_page_names_the_figures_the_index_does_not_reproduce():
    """Issue 15: the landing page says which figures have no counterpart, and they are the figure
    index's "not reproduced" rows (book/figures.md), no more and no fewer."""
    rows = [line.split("|") for line in (ROOT / "book" / "figures.md").read_text(encoding="utf-8").splitlines() if line.startswith("| II")]
    not_reproduced = {cells[1].strip() for cells in rows if "not reproduced" in cells[-2]}
    intro = (ROOT / "book" / "intro.md").read_text(encoding="utf-8")
    claim = intro[intro.index("counterpart computed by gearlib"):][:400]
    named = set(re.findall(r"\bI{2,3}\.\d+\b", claim))
    assert not_reproduced and named == not_reproduced, f"landing page names {sorted(named)}, the index {sorted(not_reproduced)}"


def test_run_it_live_describes_every_explorer():
    """Issue 15: book/live.md says what each explorer of gearlib.explorers does, and how to get the repository."""
    from gearlib import explorers

    live = (ROOT / "book" / "live.md").read_text(encoding="utf-8")
    builders = [name for name in dir(explorers) if name.endswith("_explorer") and callable(getattr(explorers, name))]
    assert builders and all(f"`{name}()`" in live for name in builders), [n for n in builders if f"`{n}()`" not in live]
    assert "{{ repository_url }}" in live and "make lab" in live  # both cases: tests/test_book_course.py


def test_run_it_live_shows_the_configured_repository(book):
    """The address in _config.yml, when one is set, reaches the page, its code block included; without one
    (as committed: the project names none), the page gives no address and says how to run the copy the
    reader has (book/_ext/repository_url.py; both cases are checked on the page's source in
    tests/test_book_course.py)."""
    import html as html_module

    import yaml

    url = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8"))["repository"].get("url") or ""
    source = (book.html / "book" / "live.html").read_text(encoding="utf-8")
    article = source[source.index("<article"):source.index("</article>")]
    page = html_module.unescape(re.sub(r"<[^>]+>", "", article))
    if url:
        assert f"git clone {url} gearlib" in page
    else:
        assert "git clone" not in page and "make lab" in page and not re.search(r"https?://", page), page[:2000]
    assert "{{" not in page, "a placeholder was left in the page"


def test_every_reproduced_figure_links_to_the_figure_itself(book):
    """Issue 15: a figure index entry that is reproduced links to the numbered figure's anchor
    (#fig-...), not only to its page; the figures not reproduced are exempt."""
    rows = parse(Path(book.html).resolve() / FIGURE_INDEX).rows
    without = [cells[0].strip() for cells, links in rows
               if cells and FIGURE_NUMBER.fullmatch(cells[0].strip()) and "not reproduced" not in cells[-1]
               and not any("#fig-" in url for url in links)]
    assert not without, f"figure index entries without a link to their figure: {without}"


def test_the_figure_index_links_every_figure_of_the_book(book):
    """Every captioned figure of every chapter (a ``{glue:figure}`` with a ``:name:``) is linked from the
    figure index, the report's in its table and the others under "Figures beyond the report"."""
    names = sorted({name for path in (ROOT / "notebooks").glob("*.ipynb")
                    for name in re.findall(r":name: (fig-[\w-]+)", path.read_text(encoding="utf-8"))})
    linked = {url.split("#", 1)[1] for _, links in parse(Path(book.html).resolve() / FIGURE_INDEX).rows
              for url in links if "#" in url}
    assert names, "no named figures found in the notebooks"
    missing = [name for name in names if name not in linked]
    assert not missing, f"{FIGURE_INDEX}: figures of the book not linked from the index: {missing}"


# --- captions (issue 27) --------------------------------------------------------

GLUE_FIGURE = re.compile(r"```\{glue:figure\} (?P<key>\S+)\n(?P<options>(?::[^\n]*\n)*)\n(?P<caption>.*?)\n```", re.DOTALL)
CAPTION_LABEL = re.compile(r"\*\*Figure (?P<number>(?:II|III)\.\d+|\d+\.\d+)(?: \([^)]*\))?\.\*\*\s+(?P<text>.+)", re.DOTALL)


def notebook_figures():
    """Each captioned figure of the chapters, in order: (notebook, chapter, name, caption, the markdown after it)."""
    import json

    found = []
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
        for k, cell in enumerate(cells):
            for block in GLUE_FIGURE.finditer("".join(cell["source"])):
                name = re.search(r":name: (\S+)", block["options"])[1]
                after = "".join(cells[k + 1]["source"]) if k + 1 < len(cells) and cells[k + 1]["cell_type"] == "markdown" else ""
                found.append((path.name, int(path.name[:2]), name, block["caption"].strip(), after))
    return found


def test_every_figure_caption_is_a_caption():
    """Issue 27: "Figure III.4." alone in the figure and its caption in the paragraph below it is no caption. Each
    glued figure's caption (the text inside its directive) starts with its number in bold and says what the figure
    shows in a sentence or more; no paragraph below a figure starts with a figure's bold label. The report's
    figures keep the report's numbers (II.n, III.n); the book's own are numbered by chapter (8.1, 8.2, ...), in order."""
    figures = notebook_figures()
    directives = sum(path.read_text(encoding="utf-8").count("{glue:figure}") for path in (ROOT / "notebooks").glob("*.ipynb"))
    assert directives and len(figures) == directives, f"{len(figures)} of {directives} glued figures read"
    problems, own = [], {}
    for notebook, chapter, name, caption, after in figures:
        label = CAPTION_LABEL.match(caption)
        if not label:
            problems.append(f"{notebook} {name}: caption does not start with a bold figure number: {caption[:60]!r}")
            continue
        if len(label["text"].split()) < 6:
            problems.append(f"{notebook} {name}: caption is a label, not a caption: {caption!r}")
        if re.match(r"\s*\*\*(Figure \S+|[A-Z][\w ]+)\*\*", after):
            problems.append(f"{notebook} {name}: the paragraph below starts with a caption's label: {after[:60]!r}")
        number = label["number"]
        if not number.startswith("I"):
            own.setdefault(chapter, []).append(number)
    for chapter, numbers in own.items():
        expected = [f"{chapter}.{k}" for k in range(1, len(numbers) + 1)]
        if numbers != expected:
            problems.append(f"chapter {chapter}: the book's own figures are numbered {numbers}, not {expected}")
    assert 8 in own and len(own[8]) == 8, f"chapter 8's figures are not numbered: {own.get(8)}"
    assert not problems, "\n".join(problems)


def test_the_figure_index_gives_each_figure_beyond_the_report_its_number():
    """book/figures.md: each row of "Figures beyond the report" starts with the number its caption gives it."""
    numbers = {name: CAPTION_LABEL.match(caption)["number"] for *_, name, caption, _ in notebook_figures()
               if CAPTION_LABEL.match(caption) and not CAPTION_LABEL.match(caption)["number"].startswith("I")}
    index = (ROOT / "book" / "figures.md").read_text(encoding="utf-8")
    beyond = index[index.index("## Figures beyond the report"):]
    rows = {re.search(r"<(fig-[\w-]+)>", line)[1]: line.split("|")[1].strip()
            for line in beyond.splitlines() if line.startswith("|") and "<fig-" in line}
    wrong = {name: rows.get(name) for name, number in numbers.items() if not (rows.get(name) or "").startswith(number + " ")}
    assert numbers and not wrong, f"rows of the figure index without their figure's number: {wrong}"
