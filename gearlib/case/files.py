"""Case files and presets as text: :func:`loads_case` reads TOML text, :func:`load_case` a file or a shipped preset
by name, each refusing what cannot be a case file (a folder, a device, a file too large, a lone carriage return)
before it is parsed.
"""

from __future__ import annotations

import os
import stat
import tomllib
import warnings
from pathlib import Path

from .. import units as u
from ..casefiles import CaseError, preset_names, preset_text
from ..geometry import GearPair
from ..plausibility import PlausibilityWarning
from . import MAX_CASE_FILE_BYTES
from .build import parse_case
from .model import Case


def loads_case(text: str | bytes, source: str = "<case>") -> Case:
    """Parse case-file text.

    Parameters
    ----------
    text : str or bytes
        TOML text (bytes are read as UTF-8).  A leading byte-order mark, as
        some editors write, is skipped.
    source : str
        Name used in messages.

    Raises
    ------
    CaseError
        For text that is not TOML, nested too deeply, or not a valid case.
    """
    source = str(source)
    if isinstance(text, (bytes, bytearray)):
        try:
            text = bytes(text).decode("utf-8")
        except UnicodeDecodeError as exc:
            raise CaseError(source, "", f"is not UTF-8 text: {exc.reason} at byte {exc.start}") from None
    if not isinstance(text, str):
        raise CaseError(source, "", f"expected the case file's text (str or bytes); got {type(text).__name__}")
    if len(text) > MAX_CASE_FILE_BYTES:
        raise CaseError(source, "", f"is {len(text)} characters long; a case file is at most {MAX_CASE_FILE_BYTES} (is it a case file?)")
    text = text.removeprefix("\ufeff")
    lone_cr = text.replace("\r\n", "\n").find("\r")
    if lone_cr >= 0:
        line = text.replace("\r\n", "\n")[:lone_cr].count("\n") + 1
        raise CaseError(source, "", f"line {line} ends with a lone carriage return (CR); TOML lines end with LF or CR LF")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(source, "", f"malformed TOML: {exc}") from None
    except RecursionError:
        raise CaseError(source, "", "malformed TOML: arrays or tables nested too deeply") from None
    return parse_case(data, source)


def _case_file_problem(path: Path) -> str | None:
    """Why ``path`` cannot be a case file (None if it is a readable regular file or does not exist)."""
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        return None if not path.is_symlink() else "is a broken symbolic link"
    except OSError as exc:  # a symbolic link loop, a name too long, ...
        return f"cannot be opened: {exc.strerror or exc}"
    if stat.S_ISDIR(mode):
        return "is a directory, not a case file"
    if not stat.S_ISREG(mode):
        kind = "a named pipe (FIFO)" if stat.S_ISFIFO(mode) else "a socket" if stat.S_ISSOCK(mode) else "a device"
        return f"is {kind}, not a regular case file"
    if not os.access(path, os.R_OK):
        return "is not readable (permission denied)"
    return None


def load_case(path_or_preset: str | Path) -> Case:
    """Load a case file, or a preset by name.

    Parameters
    ----------
    path_or_preset : str or Path
        Path of a TOML case file, or the name of a shipped preset
        (:func:`preset_names`).

    Raises
    ------
    CaseError
        If it is neither, or the file is not a valid case.
    """
    if not isinstance(path_or_preset, (str, os.PathLike)):
        raise CaseError(u.excerpt(path_or_preset), "", f"expected a case file path or a preset name (str or Path); got {type(path_or_preset).__name__}")
    path = Path(path_or_preset)
    name = str(path_or_preset)
    problem = _case_file_problem(path)
    if problem is not None:
        raise CaseError(name, "", problem)
    if path.exists():
        try:
            size = path.stat().st_size
            if size > MAX_CASE_FILE_BYTES:
                raise CaseError(name, "", f"is {size} bytes; a case file is at most {MAX_CASE_FILE_BYTES} bytes (is it a case file?)")
            text = path.read_bytes().decode("utf-8")  # bytes: text mode would turn a lone CR into a line end
        except (OSError, UnicodeDecodeError) as exc:
            raise CaseError(name, "", f"cannot read file: {exc}") from None
        last_line = text.rstrip("\n").rsplit("\n", 1)[-1]
        if text and not text.endswith("\n") and not last_line.lstrip().startswith("#"):
            warnings.warn(
                f"{name}: the last line ({u.excerpt(last_line)}) has no line end: if the file was cut short, "
                "the keys after it take their defaults",
                PlausibilityWarning,
                stacklevel=2,
            )
        return loads_case(text, name)
    if name in preset_names():
        return loads_case(preset_text(name), name)
    raise CaseError(
        name, "", f"no such case file, and no preset of that name (presets: {', '.join(preset_names())})"
    )


def preset_pair(name: str = "nasa-baseline") -> GearPair:
    """The gear pair of a shipped preset (default: the report's §III.3 gears)."""
    return load_case(name).pair
