"""The package's rooms (issue 26, ../shared/DESIGN.md "When a module outgrows one file").

A module stays under about 1000 lines; a chapter's figures and explorer sit in
``gearlib/figures/<chapter>.py`` and ``gearlib/explorers/<chapter>.py``; the
explorers redraw in place; and the presentation layer uses only public
matplotlib (no private method replaced or called).
"""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "gearlib"
MAX_LINES = 1000
CHAPTERS = ("geometry", "stiffness", "lubrication", "dynamics", "study", "comparison", "quiet")


def test_no_module_is_over_a_thousand_lines():
    long = {str(p.relative_to(ROOT)): n for p in ROOT.rglob("*.py") if (n := len(p.read_text(encoding="utf-8").splitlines())) > MAX_LINES}
    assert not long, f"modules over {MAX_LINES} lines (split them at their seams): {long}"


@pytest.mark.parametrize("chapter", CHAPTERS)
def test_each_chapter_has_its_figures_and_its_explorer(chapter):
    assert (ROOT / "figures" / f"{chapter}.py").exists()
    assert (ROOT / "explorers" / f"{chapter}.py").exists()


def test_every_explorer_draws_in_place():
    """An explorer updates the artists it built at its first drawing instead of clearing its panels."""
    from gearlib import explorers
    from gearlib.explorers.base import Explorer

    classes = [obj for obj in vars(explorers).values() if isinstance(obj, type) and issubclass(obj, Explorer)]
    classes = [c for c in classes if not c.__subclasses__()]  # the chapters' explorers, not the bases (Explorer, SweepingExplorer)
    assert len(classes) >= len(CHAPTERS)
    assert [c.__name__ for c in classes if not c.draws_in_place] == []


def _private_matplotlib_uses(path: Path) -> list:
    """``obj._name`` reads or calls on anything but ``self`` (gearlib's own objects keep their private state)."""
    uses = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Attribute) and node.attr.startswith("_") and not node.attr.startswith("__"):
            if not (isinstance(node.value, ast.Name) and node.value.id in ("self", "cls")):
                uses.append(f"{path.relative_to(ROOT)}:{node.lineno} .{node.attr}")
    return uses


def test_the_presentation_layer_uses_no_private_attribute_of_another_object():
    """Issue 26: no private matplotlib method is replaced or called (a release may change them), so no
    ``something._name`` on an object other than the class's own instance, in figures/ and explorers/."""
    uses = [u for folder in ("figures", "explorers") for p in sorted((ROOT / folder).glob("*.py")) for u in _private_matplotlib_uses(p)]
    assert not uses, uses
