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

# Every gearlib/*.py that is not private (_checks), not the `python -m gearlib` entry point and not
# deprecated, and every package gearlib/*/ (gearlib.dynamics, documented as one module from its __init__).
# The deprecated modules only re-export a package's names and warn (issue 26: plotting -> figures,
# widgets -> explorers); documenting them would describe every figure and explorer twice.
DEPRECATED_MODULES = ("plotting", "widgets")
PUBLIC_MODULES = sorted(
    [path.stem for path in (ROOT / "gearlib").glob("*.py") if not path.stem.startswith("_") and path.stem not in DEPRECATED_MODULES]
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
    assert {"geometry", "dynamics", "study", "explorers"} <= set(PUBLIC_MODULES), PUBLIC_MODULES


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


@pytest.mark.parametrize("name, words", [
    ("gearlib.study.JOIN_STEP", "join"),  # defined in gearlib/study/branches.py
    ("gearlib.geometry.INCH", "inch"),  # defined in gearlib/geometry/gear.py
    ("gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS", "substep"),
])
def test_a_packages_constants_keep_their_docstrings(api_page, name, words):
    """A constant defined in a room of a package and re-exported by its ``__init__`` is documented under the
    package's name with the room's docstring (book/_ext/package_constants.py): issue 26's splits dropped
    30 of them from the page."""
    assert name in api_page.ids, f"{DOCNAME}.html has no anchor {name}"
    assert words in api_page.descriptions.get(name, "").lower(), api_page.descriptions.get(name, "")[:300]


def test_no_object_is_described_twice(api_page):
    # Sphinx warns on a duplicate object description only for the same domain object;
    # a repeated HTML id would also break the links to it.
    seen, repeated = set(), set()
    for i in api_page.ids:
        (repeated if i in seen else seen).add(i)
    assert not repeated, f"ids repeated on {DOCNAME}.html: {sorted(repeated)}"


def _private(name: str) -> bool:
    """A private name: a leading underscore, not a dunder (``__version__``, ``__file__``)."""
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def private_name_offences(root) -> list:
    """Every use, in a module under ``root`` (the gearlib package, packages included), of another gearlib module's
    private name: ``from X import _name`` (relative or absolute) and ``module._name`` on a gearlib module the file
    imported.  A private module (``gearlib._lazy``) may be imported as a module, with its public names."""
    import ast

    def dotted(path):
        parts = list(path.relative_to(root.parent).with_suffix("").parts)
        return parts[:-1] if parts[-1] == "__init__" else parts

    modules = {".".join(dotted(path)) for path in root.rglob("*.py")}
    offences = []
    for path in sorted(root.rglob("*.py")):
        name = dotted(path)
        here = ".".join(name)
        package = name if path.name == "__init__.py" else name[:-1]
        bound = {}  # local name -> the gearlib module it stands for
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                base = package[:len(package) - node.level + 1] if node.level else []
                target = ".".join(base + (node.module.split(".") if node.module else []))
                if target not in modules:
                    continue
                for alias in node.names:
                    if f"{target}.{alias.name}" in modules:  # a module, private or not
                        bound[alias.asname or alias.name] = f"{target}.{alias.name}"
                    elif _private(alias.name) and target != here:
                        offences.append(f"{here}: from {target} import {alias.name}")
            elif isinstance(node, ast.Import):
                for alias in node.names:
                    if alias.name in modules:
                        if alias.asname:
                            bound[alias.asname] = alias.name
                        else:
                            bound[alias.name.split(".")[0]] = alias.name.split(".")[0]
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and _private(node.attr):
                chain, value = [], node.value
                while isinstance(value, ast.Attribute):
                    chain.insert(0, value.attr)
                    value = value.value
                if isinstance(value, ast.Name) and value.id in bound:
                    owner = ".".join([bound[value.id]] + chain)
                    if owner in modules and owner != here and f"{owner}.{node.attr}" not in modules:
                        offences.append(f"{here}: {owner}.{node.attr} (line {node.lineno})")
    return offences


def test_no_module_outside_a_package_imports_its_private_names():
    """Issue 26: what one room uses of another is public and documented.  No gearlib module (packages
    included) imports or reads another gearlib module's private name (a leading underscore); the numerical core
    never imports the presentation layer (figures, explorers, the notebooks' glue, and the old plotting and widgets)."""
    import ast
    from pathlib import Path

    root = Path(__file__).resolve().parents[1] / "gearlib"
    offences = private_name_offences(root)
    assert not offences, offences
    core = ["geometry", "stiffness", "mesh", "modification", "lubrication", "shafts", "modal", "dynamics", "study", "ratings", "quiet"]
    presentation = {"plotting", "widgets", "figures", "explorers", "notebook"}
    for name in core:
        single = root / f"{name}.py"  # a module, or a package of them
        for path in [single] if single.exists() else sorted((root / name).glob("*.py")):
            for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
                if isinstance(node, ast.Import):
                    modules = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom):  # relative to gearlib/: level 1 in a module, level 2 in a package
                    prefix = "gearlib." if node.level == (1 if path.parent == root else 2) else ""
                    modules = [prefix + ".".join(filter(None, (node.module, a.name))) for a in node.names]
                else:
                    continue
                used = {m.split(".")[1] for m in modules if m.startswith("gearlib.")} & presentation
                assert not used, f"{path.relative_to(root)} imports gearlib.{used.pop()}"

