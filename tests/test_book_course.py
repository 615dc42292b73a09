"""The book a course can adopt (issue 27, "For a course"): glossary, learning objectives, licence,
citation, changelog, the "Run it live" page without a made-up address, the list of players and the
sketch of the jump phenomenon.

The tests that read sources run without a build; those that take the ``book`` fixture read the
built pages (tests/conftest.py).
"""

import html as html_module
import json
import re
import subprocess
import sys
import tomllib
from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml

from conftest import ROOT

NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
GLOSSARY = ROOT / "book" / "glossary.md"

# The terms issue 27 names ("period map, shooting, Floquet multiplier, softening, branch, envelope, jump,
# trochoid, reyn, Method B", and the brief's "contact ratio, line of action, mesh stiffness, load sharing,
# backlash, separation, lambda ratio, EHD, critical speed, period doubling, fold, attractor, dynamic
# factor, static transmission error, tip relief").
REQUIRED_TERMS = {
    "period map", "shooting", "Floquet multiplier", "softening", "branch", "envelope", "jump", "trochoid", "reyn",
    "Method B", "contact ratio", "line of action", "mesh stiffness", "load sharing", "backlash", "separation",
    "lambda ratio", "EHD", "critical speed", "period doubling", "fold", "attractor", "dynamic factor",
    "static transmission error", "tip relief",
}

# Issue numbers in the git log that are not this project's (see test_the_changelog_lists_every_issue_of_the_log).
NOT_OURS = {2451: "pydata-sphinx-theme's issue, cited by the commit that fixed the sidebar buttons"}

TERM_ROLE = re.compile(r"\{term\}`([^`]*)`")


def glossary_terms() -> dict:
    """{term: definition} of book/glossary.md's ``{glossary}`` block."""
    text = GLOSSARY.read_text(encoding="utf-8")
    block = text[text.index("```{glossary}"):]
    block = block[:block.index("\n```", 3)]
    terms, current = {}, None
    for line in block.splitlines()[1:]:
        if line and not line.startswith(" "):
            current = line.strip()
            terms[current] = ""
        elif current is not None:
            terms[current] += line.strip() + " "
    return terms


def role_target(content: str) -> str:
    match = re.fullmatch(r"(?s).*<(.*)>", content)
    return (match.group(1) if match else content).strip()


def markdown_cells(path):
    return [(k, "".join(cell["source"])) for k, cell in enumerate(json.loads(path.read_text(encoding="utf-8"))["cells"])
            if cell["cell_type"] == "markdown"]


def prose_mask(text: str) -> str:
    """``text`` with what is not the chapter's own running prose blanked out: headings, fenced blocks
    (figures and their captions, admonitions), math, code, roles (the {term} roles included) and quotations."""
    masked = list(text)
    for pattern in (r"(?m)^#.*$", r"(?s)```.*?```", r"(?s)\$\$.*?\$\$", r"\$[^$\n]*\$", r"\{[\w:-]+\}`[^`]*`", r"`[^`]*`",
                    r"\[[^\]]*\]\([^)]*\)", r'"[^"\n]*"'):
        for match in re.finditer(pattern, text):
            for k in range(*match.span()):
                if masked[k] != "\n":
                    masked[k] = " "
    return "".join(masked)


# --- the glossary --------------------------------------------------------------------------------

def test_the_glossary_defines_every_term_the_issue_names():
    terms = glossary_terms()
    missing = REQUIRED_TERMS - set(terms)
    assert not missing, f"book/glossary.md lacks {sorted(missing)}"
    short = {term: text for term, text in terms.items() if len(text.split()) < 8}
    assert not short, f"definitions too short to be one: {short}"
    # The dynamic factor's two readings (issue 27: "both readings"), each saying what it divides by.
    factor = terms["dynamic factor"]
    assert "mesh-force factor" in factor and "tooth-load factor" in factor and "DynamicResponse.dynamic_factor" in factor


def test_every_term_link_names_a_glossary_term_and_every_chapter_links_some():
    terms = {term.lower() for term in glossary_terms()}
    for path in NOTEBOOKS:
        targets = [role_target(m.group(1)).lower() for _, text in markdown_cells(path) for m in TERM_ROLE.finditer(text)]
        unknown = sorted(set(targets) - terms)
        assert not unknown, f"{path.name}: {{term}} roles for terms the glossary lacks: {unknown}"
        assert len(set(targets)) >= 5, f"{path.name} links only {sorted(set(targets))} to the glossary"


def test_a_linked_term_is_linked_where_the_chapter_first_uses_it():
    """In each chapter, every term linked to the glossary has its first link before any unlinked use of it in
    the chapter's running prose (headings, captions, code, math and quotations do not count as uses)."""
    terms = glossary_terms()
    late = []
    for path in NOTEBOOKS:
        cells = markdown_cells(path)
        first_link = {}
        for k, text in cells:
            for m in TERM_ROLE.finditer(text):
                first_link.setdefault(role_target(m.group(1)).lower(), (k, m.start()))
        for term in terms:
            if term.lower() not in first_link:
                continue
            words = r"\s+".join(re.escape(w) for w in term.split())
            pattern = re.compile(rf"(?<![\w-]){words}(?:s|es)?(?![\w-])", 0 if term.isupper() or " B" in term else re.I)
            for k, text in cells:
                m = pattern.search(prose_mask(text))
                if m:
                    if (k, m.start()) < first_link[term.lower()]:
                        late.append(f"{path.name}: '{term}' in cell {k} before its link ({text[max(0, m.start() - 50):m.end() + 20]!r})")
                    break
    assert not late, "\n".join(late)


def test_the_glossary_is_built_and_the_chapters_link_to_it(book):
    page = (book.html / "book" / "glossary.html").read_text(encoding="utf-8")
    for term in REQUIRED_TERMS:
        anchor = "term-" + re.sub(r"[^A-Za-z0-9]+", "-", term).strip("-")
        assert f'id="{anchor}"' in page, f"the built glossary has no entry {anchor}"
    for path in NOTEBOOKS:
        chapter = (book.html / "notebooks" / f"{path.stem}.html").read_text(encoding="utf-8")
        links = re.findall(r'href="\.\./book/glossary\.html#term-[\w-]+"', chapter)
        assert len(links) >= 5, f"{path.stem}.html links the glossary {len(links)} times"


# --- learning objectives -------------------------------------------------------------------------

@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_every_chapter_opens_with_three_to_five_learning_objectives(path):
    text = markdown_cells(path)[0][1]
    lines = text.splitlines()
    assert lines[0].startswith("# ") and lines[2] == "**Learning objectives.** After this chapter you can:", lines[:3]
    items = []
    for line in lines[4:]:
        if not line.startswith("- "):
            break
        items.append(line)
    assert 3 <= len(items) <= 5, f"{path.name}: {len(items)} objectives"
    assert all(item.endswith(";") for item in items[:-1]) and items[-1].endswith("."), items


# --- licence, citation, changelog ----------------------------------------------------------------

def pyproject():
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]


def test_the_licence_is_pyprojects_mit_with_no_invented_holder():
    assert pyproject()["license"] == {"text": "MIT"}
    licence = (ROOT / "LICENSE").read_text(encoding="utf-8")
    assert licence.startswith("MIT License\n") and "Copyright (c) 2026 the gearlib authors" in licence
    assert "Permission is hereby granted, free of charge" in licence and 'THE SOFTWARE IS PROVIDED "AS IS"' in licence
    assert "literalinclude} ../LICENSE" in (ROOT / "book" / "license.md").read_text(encoding="utf-8")


def test_citation_cff_agrees_with_pyproject_and_the_report():
    import gearlib

    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
    assert cff["cff-version"] == "1.2.0"
    assert cff["version"] == pyproject()["version"] == gearlib.__version__
    assert cff["license"] == "MIT"
    assert cff["authors"] == [{"name": "the gearlib authors"}], "no invented people"
    url = (yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8")).get("repository") or {}).get("url") or ""
    if url:
        assert cff.get("repository-code") in (None, url)
    else:
        assert "repository-code" not in cff and "url" not in cff, "no repository address the project does not set"
    (report,) = cff["references"]
    bib = (ROOT / "book" / "references.bib").read_text(encoding="utf-8")
    entry = bib[bib.index("@techreport{lin1986dynamic"):]
    entry = entry[:entry.index("\n}")]
    assert "{{" + report["title"] + "}}" in entry and report["number"] in entry and str(report["year"]) in entry
    assert [a["family-names"] for a in report["authors"]] == ["Lin", "Huston", "Coy"] and "Lin, H. H. and Huston, R. L. and Coy, J. J." in entry


def log_issues() -> set:
    try:
        log = subprocess.run(["git", "log", "--format=%s%n%b"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError) as error:
        pytest.skip(f"no git history here ({error})")
    return {int(n) for n in re.findall(r"\b[Ii]ssue (\d+)", log)}


def test_the_changelog_lists_every_issue_of_the_log():
    """Every issue a commit names is in book/changelog.md (the log names the later issues; the first ones,
    2-8, are those the changelog lists before them), and the page shows gearlib's version."""
    changelog = (ROOT / "book" / "changelog.md").read_text(encoding="utf-8")
    listed = {int(n) for n in re.findall(r"^\*\*Issue (\d+)", changelog, re.M)}
    named = log_issues() - set(NOT_OURS)
    assert named and not named - listed, f"issues named in the git log but not in the changelog: {sorted(named - listed)}"
    assert "{{ gearlib_version }}" in changelog


def test_the_version_reaches_the_changelog_and_the_licence_pages(book):
    import gearlib

    for page in ("changelog", "license"):
        text = (book.html / "book" / f"{page}.html").read_text(encoding="utf-8")
        assert gearlib.__version__ in text and "{{" not in text, page
    assert "Permission is hereby granted" in (book.html / "book" / "license.html").read_text(encoding="utf-8")


# --- "Run it live" and the repository address ----------------------------------------------------

def repository_extension():
    sys.path.insert(0, str(ROOT / "book" / "_ext"))
    try:
        import repository_url
    finally:
        sys.path.pop(0)
    return repository_url


@pytest.mark.parametrize("url", ["", "https://example.org/a-teachers/copy"])
def test_run_it_live_with_and_without_an_address(url):
    """With an address set in _config.yml the page tells readers to clone it and the repository button is on;
    without one, the page gives no address and says how to run the notebooks from the copy the reader has."""
    ext = repository_extension()
    config = SimpleNamespace(html_theme_options={"repository_url": url, "repository_branch": "main"})
    ext._turn_on_button(None, config)
    assert config.html_theme_options["use_repository_button"] is bool(url)
    page = ext.fill((ROOT / "book" / "live.md").read_text(encoding="utf-8"), ext.repository(config), "9.9", "book/live")
    assert "{{" not in page and "<!--" not in page
    assert "make lab" in page
    if url:
        assert f"git clone {url} gearlib" in page and "gives no repository address" not in page
    else:
        assert "git clone" not in page and not re.search(r"https?://", page)
        assert "cd path/to/gearlib" in page and "gives no repository address" in page


def test_an_address_placeholder_outside_its_block_without_an_address_is_an_error():
    ext = repository_extension()
    with pytest.raises(ValueError, match="sets none"):
        ext.fill("Clone {{ repository_url }}.", {"repository_url": "", "repository_branch": ""}, "0", "book/x")


def test_the_committed_config_sets_no_address_and_no_page_shows_one(book):
    """The project names no public repository: _config.yml sets none, and no built page has a repository
    button or names the address the book once gave (https://github.com/gearlib/gearlib, never verified)."""
    config = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8"))
    assert not (config.get("repository") or {}).get("url")
    for page in [book.html / "index.html", book.html / "book" / "live.html", book.html / "notebooks" / "01_geometry.html"]:
        text = page.read_text(encoding="utf-8")
        assert "github.com/gearlib" not in text and 'class="btn btn-sm btn-source-repository-button"' not in text, page


# --- the list of players -------------------------------------------------------------------------

def test_the_players_page_lists_every_player_of_the_book():
    players = (ROOT / "book" / "players.md").read_text(encoding="utf-8")
    refs = set(re.findall(r"\{ref\}`[^`<]*<(player-[\w-]+)>`", players))
    found = set()
    for path in NOTEBOOKS:
        source = path.read_text(encoding="utf-8")
        calls = source.count(".static_player(")
        labels = set(re.findall(r"\((player-[\w-]+)\)=", source))
        assert len(labels) == calls, f"{path.name}: {calls} players, targets {sorted(labels)}"
        if calls:
            assert f"../notebooks/{path.name}" in players, f"book/players.md does not link {path.name}"
        found |= labels
    assert found and refs == found, f"players.md links {sorted(refs)}, the chapters have {sorted(found)}"


def test_the_players_page_links_reach_the_players(book):
    page = (book.html / "book" / "players.html").read_text(encoding="utf-8")
    for href in re.findall(r'href="(\.\./notebooks/[\w]+\.html#player-[\w-]+)"', page):
        target, anchor = href.split("#")
        chapter = (book.html / "book" / target).resolve().read_text(encoding="utf-8")
        after = chapter[chapter.index(f'id="{anchor}"'):]
        assert "static book" in html_module.unescape(re.sub(r"<[^>]+>", "", after[:3000])), href
    assert len(re.findall(r"#player-", page)) == 4


# --- the sketch of the jump phenomenon -----------------------------------------------------------

def test_the_jump_sketch_comes_where_the_two_branches_first_appear(book):
    """Chapter 5's introduction first explains the two branches; its sketch comes before Figure III.4."""
    page = (book.html / "notebooks" / "05_parametric_study.html").read_text(encoding="utf-8")
    assert 'id="fig-jump-sketch"' in page and page.index('id="fig-jump-sketch"') < page.index('id="fig-iii-4"')
    caption = page[page.index('id="fig-jump-sketch"'):]
    assert "<img" in caption[:3000], "the sketch's figure has no image"
    intro = markdown_cells(ROOT / "notebooks" / "05_parametric_study.ipynb")[0][1]
    assert "two stable periodic solutions coexist" in intro  # where the chapter first explains them
    figures = re.findall(r'<figure[^>]*id="(fig-[\w-]+)"', page)
    assert figures and figures[0] == "fig-jump-sketch", f"the chapter's first figure is {figures[:1]}"


def test_jump_band_finds_the_band_and_both_jumps_of_a_two_way_sweep():
    """On a sweep over the report's system's band (issue 14: 4750-7250 rpm on the chapter's grid), the band has
    a jump at each end, up at its top and down at its bottom, and the sketch draws both arrows."""
    import warnings

    import numpy as np

    import gearlib.figures as gf
    from gearlib.case import load_case
    from gearlib.study import speed_sweep

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        system = load_case("nasa-baseline").gear_system()
        sweep = speed_sweep(system, np.linspace(4000, 8000, 17))
    band = gf.jump_band(sweep)
    assert band.low < band.high and band.jump_up and band.jump_down
    assert band.jump_up.bracket_rpm[0] == band.high and band.jump_up.dynamic_factor_after > band.jump_up.dynamic_factor_before
    assert band.jump_down.bracket_rpm[0] == band.low and band.jump_down.dynamic_factor_after < band.jump_down.dynamic_factor_before
    fig = gf.figure_jump_sketch(sweep)
    arrows = [a for a in fig.axes[0].texts if getattr(a, "arrow_patch", None) is not None]
    assert len(arrows) == 2
    lo, hi = fig.axes[0].get_xlim()
    assert lo < band.low and hi > band.high
    with pytest.raises(ValueError, match="two-way"):
        gf.jump_band(sweep.up)
