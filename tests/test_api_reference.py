"""The API reference page (book/api.md): Sphinx autodoc documents every public module of gearlib.

The page is built with the rest of the book by the ``book`` fixture (conftest.py);
these tests only parse its HTML. A module added to gearlib/ but not to book/api.md,
or a module whose import fails under autodoc (autodoc then only warns, and -W fails
the build, but a module left out of api.md would pass silently), fails here.
"""

from html.parser import HTMLParser

import pytest

from conftest import ROOT, toc_docnames

DOCNAME = "book/api"

# Every gearlib/*.py that is not private (_checks) and not the `python -m gearlib` entry point,
# and every package gearlib/*/ (gearlib.dynamics, documented as one module from its __init__).
PUBLIC_MODULES = sorted(
    [path.stem for path in (ROOT / "gearlib").glob("*.py") if not path.stem.startswith("_")]
    + [path.parent.name for path in (ROOT / "gearlib").glob("*/__init__.py") if not path.parent.name.startswith("_")]
)
PRIVATE_MODULES = sorted(
    path.stem
    for path in (ROOT / "gearlib").glob("*.py")
    if path.stem.startswith("_") and path.stem not in ("__init__", "__main__")
)

# A few objects the chapters lean on; each must have its own anchor (autodoc's
# "<module>.<qualname>" id), with a numpydoc Parameters section rendered as a field list.
KEY_OBJECTS = [
    "gearlib.geometry.SpurGear",
    "gearlib.geometry.GearPair",
    "gearlib.dynamics.GearSystem",
    "gearlib.dynamics.steady_state",
    "gearlib.study.speed_sweep",
]


class _Page(HTMLParser):
    """The ids of a page, and for each object description (<dt id=...>) the text of its <dd>."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.ids = []
        self.descriptions = {}  # dt id -> text of the dd that follows it
        self._stack = []  # (tag, dt id or None) of the open <dl>, <dt> and <dd>
        self._last_dt = None
        self._open = []  # ids whose <dd> is being read

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if attrs.get("id"):
            self.ids.append(attrs["id"])
        if tag == "dt":
            self._last_dt = attrs.get("id")
            self._stack.append(("dt", None))
        elif tag == "dd":
            owner = self._last_dt
            self._stack.append(("dd", owner))
            if owner:
                self.descriptions.setdefault(owner, "")
                self._open.append(owner)
        elif tag == "dl":
            self._stack.append(("dl", None))

    def handle_endtag(self, tag):
        if tag not in ("dl", "dt", "dd"):
            return
        while self._stack:
            open_tag, owner = self._stack.pop()
            if owner and self._open and self._open[-1] == owner:
                self._open.pop()
            if open_tag == tag:
                break

    def handle_data(self, data):
        for owner in self._open:
            self.descriptions[owner] += data


@pytest.fixture(scope="module")
def api_page(book):
    path = book.page(DOCNAME)
    assert path.is_file(), f"{path} was not built: is {DOCNAME} in book/_toc.yml?"
    parser = _Page()
    parser.feed(path.read_text(encoding="utf-8"))
    return parser


def test_api_page_is_in_the_toc():
    assert DOCNAME in toc_docnames(), f"{DOCNAME} is not in book/_toc.yml"


def test_public_modules_are_found():
    # Guards the glob above: an empty list would make the next test pass vacuously.
    assert {"geometry", "dynamics", "study", "widgets"} <= set(PUBLIC_MODULES), PUBLIC_MODULES


@pytest.mark.parametrize("module", PUBLIC_MODULES)
def test_every_public_module_is_documented(api_page, module):
    name = f"gearlib.{module}"
    assert f"module-{name}" in api_page.ids, (
        f"{DOCNAME}.html has no anchor module-{name}: add an automodule section for {name} to book/api.md"
    )
    documented = [i for i in api_page.ids if i.startswith(name + ".")]
    assert documented, f"{name} is on {DOCNAME}.html but none of its members is documented"


def test_private_modules_are_not_documented(api_page):
    shown = [m for m in PRIVATE_MODULES if f"module-gearlib.{m}" in api_page.ids]
    assert not shown, f"private modules on the API page: {shown}"


@pytest.mark.parametrize("name", KEY_OBJECTS)
def test_key_object_has_an_anchor_and_its_parameters(api_page, name):
    assert name in api_page.ids, f"{DOCNAME}.html has no anchor {name}"
    text = api_page.descriptions.get(name, "")
    assert "Parameters" in text, f"{name}: no Parameters section rendered (napoleon): {text[:300]!r}"


def test_no_object_is_described_twice(api_page):
    # Sphinx warns on a duplicate object description only for the same domain object;
    # a repeated HTML id would also break the links to it.
    seen, repeated = set(), set()
    for i in api_page.ids:
        (repeated if i in seen else seen).add(i)
    assert not repeated, f"ids repeated on {DOCNAME}.html: {sorted(repeated)}"


def test_no_module_outside_a_package_imports_its_private_names():
    """Issue 26: what one room uses of another is public and documented.  No gearlib module outside
    gearlib.dynamics imports a private name (a leading underscore) from it; no module at all, the packages' own
    rooms included, imports one from gearlib.case or gearlib.ratings; the numerical core never imports the
    presentation layer (plotting, widgets)."""
    import ast
    from pathlib import Path

    root = Path(__file__).resolve().parents[1] / "gearlib"
    offences = []
    for path in sorted(root.rglob("*.py")):
        package = path.parent.relative_to(root).parts[:1]  # ("dynamics",) for gearlib/dynamics/kernel.py
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if not isinstance(node, ast.ImportFrom) or node.level == 0:
                continue
            base = package[: len(package) + 1 - node.level] if node.level <= len(package) + 1 else ()
            target = (*base, *(node.module or "").split(".")) if node.module else base
            private = [a.name for a in node.names if a.name.startswith("_") and a.name != "__version__"]
            from_outside = target[:1] == ("dynamics",) and package != ("dynamics",)
            if private and (from_outside or target[:1] in (("case",), ("ratings",))):
                offences.append(f"{path.relative_to(root)}: from {'.' * node.level}{node.module or ''} import {', '.join(private)}")
    assert not offences, offences
    core = ["geometry", "stiffness", "mesh", "modification", "lubrication", "shafts", "modal", "study", "ratings", "quiet"]
    for name in core:
        files = [root / f"{name}.py"] if (root / f"{name}.py").exists() else sorted((root / name).glob("*.py"))
        assert files, name
        for path in files:
            text = path.read_text(encoding="utf-8")
            assert "from .plotting" not in text and "from .widgets" not in text, path
            assert "from ..plotting" not in text and "from ..widgets" not in text, path
