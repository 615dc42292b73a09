"""Sphinx extension: a package documented from its ``__init__`` keeps the docstrings of the constants it re-exports.

gearlib's packages (``gearlib.study``, ``gearlib.geometry``, ...) are each documented as one
module: ``automodule`` of the package, whose ``__all__`` lists the names of its rooms.  A constant
defined in a room (``JOIN_STEP = 1e-3`` and the docstring below it, in
``gearlib/study/branches.py``) has its docstring in the room's source, and autodoc, which reads
the ``__init__``'s source for module-level docstrings, would leave the constant out.  This
extension finds the docstring in the room that defines the name: the constant is documented
under the package's name (``gearlib.study.JOIN_STEP``), as users import it.
"""

from __future__ import annotations

import importlib
import pkgutil
from functools import lru_cache


@lru_cache(maxsize=None)
def room_docstrings(package: str) -> dict:
    """``{name: docstring lines}`` of the module-level names documented in the rooms (modules) of ``package``.

    Empty for a plain module.  A name documented in two rooms keeps the first room's text (in
    the order :func:`pkgutil.walk_packages` lists them).
    """
    from sphinx.pycode import ModuleAnalyzer

    try:
        module = importlib.import_module(package)
    except ImportError:
        return {}
    docs = {}
    for info in pkgutil.walk_packages(getattr(module, "__path__", []), prefix=package + "."):
        try:
            attributes = ModuleAnalyzer.for_module(info.name).find_attr_docs()
        except Exception:  # a room the analyser cannot read adds nothing
            continue
        for (scope, name), lines in attributes.items():
            if scope == "":
                docs.setdefault(name, list(lines))
    return docs


def _lend_room_docstrings(app, what, name, obj, options, lines):
    """Before autodoc chooses a package's members: add its rooms' constant docstrings to the package's own.

    autodoc documents a module-level name only where the module's source analyser
    (:class:`sphinx.pycode.ModuleAnalyzer`, one per module, kept) holds a docstring for it, and
    it processes the module's own docstring (this event) before it chooses the members.  The
    names of the package's ``__all__`` that a room documents are added to the package's
    analyser, so autodoc keeps them and shows their text.
    """
    if what != "module" or not hasattr(obj, "__path__"):
        return
    from sphinx.pycode import ModuleAnalyzer

    attr_docs = ModuleAnalyzer.for_module(name).find_attr_docs()
    for short, doc in room_docstrings(name).items():
        if short in getattr(obj, "__all__", ()):
            attr_docs.setdefault(("", short), doc)


def setup(app):
    app.setup_extension("sphinx.ext.autodoc")  # its events, whatever the order of the extensions list
    app.connect("autodoc-process-docstring", _lend_room_docstrings)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
