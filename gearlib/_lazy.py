"""A module imported at its first use: the package's heavy optional layers (pandas tables) stay out of a start-up
that does not need them (``gearlib run`` without a table, ``gearlib presets``)."""

from __future__ import annotations

import importlib


class LazyModule:
    """Stands for the module ``name`` and imports it at the first attribute looked up on it."""

    def __init__(self, name: str):
        self._name = name

    def __getattr__(self, attribute: str):
        return getattr(importlib.import_module(self._name), attribute)

    def __repr__(self) -> str:
        return f"<lazy module {self._name!r}>"
