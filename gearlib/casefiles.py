"""The shipped presets and the case-file error, without the numerical core.

What the command line needs before it knows which command it runs: the
presets' names, texts and titles (read with :mod:`tomllib`), and
:class:`CaseError`.  It imports no numpy, scipy, matplotlib, pandas or
numba, so that ``gearlib presets`` and ``gearlib --help`` start at once;
:mod:`gearlib.case` builds on it.
"""

from __future__ import annotations

import importlib.resources
import tomllib


class CaseError(ValueError):
    """Bad case file: names the file, the key and what is wrong."""

    def __init__(self, source: str, location: str, message: str):
        self.source, self.location, self.message = source, location, message
        super().__init__(f"{source}: {location}: {message}" if location else f"{source}: {message}")


def _preset_folder():
    return importlib.resources.files("gearlib").joinpath("presets")


def preset_names() -> list[str]:
    """Names of the presets shipped with gearlib."""
    folder = _preset_folder()
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def preset_text(name: str) -> str:
    """TOML text of a shipped preset."""
    if name not in preset_names():
        raise CaseError(name, "", f"no such preset; presets: {', '.join(preset_names())}")
    return _preset_folder().joinpath(f"{name}.toml").read_text(encoding="utf-8")


def preset_title(name: str) -> str:
    """The ``title`` of a shipped preset (its name where it has none), read without building the case."""
    return str(tomllib.loads(preset_text(name)).get("title", name))
