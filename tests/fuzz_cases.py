"""Hostile and realistic case files for ``gearlib run``, and a runner that grades the answers.

Issue 12 ("Every input gets an answer: no traceback, no hang, no silent
nonsense") asks that every case file, however wrong, gets either one clean
error line or a clean result, and that implausible values are refused or
warned about.  This module generates such case files from the shipped
presets (:func:`corpus`, :func:`sample`), runs them (:func:`run_corpus`) and
grades each outcome (:func:`classify`).

A case is a :class:`FuzzCase`: TOML text, a ``tag`` naming its class and
an ``expect`` field:

``"error"``
    must be refused (one ``gearlib: ...`` line, exit code non-zero);
``"warn"``
    must be refused, or run with a warning the unmutated base case does not
    print;
``"result"``
    must run (exit code 0, finite JSON), warnings allowed;
``"either"``
    may be refused or run, but cleanly.

Cases run in-process (``gearlib.cli.main``) in a few worker processes, so
gearlib is imported once per worker rather than once per case; a case over
the time limit has its worker killed and replaced.  The limit is the CPU time the
worker spends on the case (a case that works too long, whatever else runs on the
machine), with four times as much wall time as a backstop for a case that blocks
without working; on a busy machine a wall-clock limit failed cases that took 1-2 s
of CPU.  Each worker limits its
address space, so a case that tries to allocate many gigabytes ends in a
``MemoryError`` (graded "traceback") rather than exhausting the machine.

Used by ``tests/test_fuzz.py`` (a few hundred cases) and
``benchmarks/fuzz_corpus.py`` (a larger corpus, with counts).
"""

from __future__ import annotations

import contextlib
import copy
import functools
import io
import json
import math
import multiprocessing
import multiprocessing.connection
import os
import random
import re
import shutil
import tempfile
import time
import traceback
from collections import Counter
from dataclasses import dataclass

EXPECTATIONS = ("error", "result", "warn", "either")
"""What a case must get: refused, run, refused or warned about, or either (cleanly)."""

GOOD_OUTCOMES = ("clean error", "clean result", "warned result")
"""Outcomes that pass; every other outcome kind is a failure."""

OUTCOME_KINDS = (
    *GOOD_OUTCOMES,
    "traceback",       # an exception escaped gearlib.cli.main
    "internal error",  # an unexpected exception, caught by a catch-all and printed as one line
    "hang",            # over the time limit
    "crash",           # the worker process died (signal, out of memory)
    "not run",         # the corpus ran out of its time budget before this case started
    "non-finite",      # NaN or an infinity in the JSON
    "messy error",     # exit code != 0 but stderr is not one 'gearlib: ' line (plus warnings)
    "messy output",    # exit code 0 but stdout is not JSON, or stderr has non-warning lines
    "long error",      # the error line echoes a long value (over 500 characters, or a 60-digit number)
    "vague error",     # refused, but the message does not say what the issue asks it to say
    "vague warning",   # warned, but no warning says what the issue asks it to say
    "refused good case",   # expect "result" but refused
    "wrong value",     # ran, but a checked JSON value is not what the input means
    "silent",          # expect "warn"/"error" but ran without a new warning
    "warned, not refused",  # expect "error", ran with a warning
)

DEFAULT_TIME_LIMIT = 10.0
"""Seconds one case may take before it counts as a hang. [s]"""

DEFAULT_MEMORY_LIMIT = 3 * 2**30
"""Address-space limit of each worker process. [bytes]"""

LONG_ERROR = 500
"""An error line longer than this many characters echoes too much. [characters]"""

INTERNAL_ERROR = re.compile(r"internal error|a bug in gearlib|\b[A-Z]\w*(Error|Exception): ")
"""An error line that reports an unexpected exception rather than a case-file problem."""


class Raw(str):
    """TOML text written verbatim by :func:`dump_toml` (literals it cannot build: nan, dates, deep nesting)."""


@dataclass(frozen=True)
class FuzzCase:
    """One generated case file.

    Parameters
    ----------
    name : str
        Unique name, also the case file's name (``"units-malformed-0003"``).
    tag : str
        The class of the case (see :data:`CLASSES`).
    expect : str
        One of :data:`EXPECTATIONS`.
    text : str
        The case file's text.
    detail : str
        Short description of the mutation (``"[pinion] face_width = '(25 mm'"``).
    base : str or None
        Name of the base case it mutates (see :func:`bases`); its warnings
        do not count as warnings about the mutation.
    mention : str or None
        Regular expression (case-insensitive) the error line must match.
    checks : tuple of (str, float, float)
        JSON paths (dotted), expected values and relative tolerances that a
        result must satisfy.
    args : tuple of str
        The command line; ``{case}`` is the case file, ``{dir}`` the
        worker's folder, ``{fifo}`` a named pipe, ``{loop}`` a symlink loop
        and ``{n}`` the case's index.
    encoding : str
        Encoding of the written file.
    core : bool
        True for the examples the issue lists; :func:`sample` always keeps them.
    """

    name: str
    tag: str
    expect: str
    text: str
    detail: str
    base: str | None = None
    mention: str | None = None
    checks: tuple = ()
    args: tuple = ("run", "{case}", "--json")
    encoding: str = "utf-8"
    core: bool = False

    def __post_init__(self):
        if self.expect not in EXPECTATIONS:
            raise ValueError(f"expect must be one of {EXPECTATIONS}; got {self.expect!r}")

    @property
    def content(self) -> bytes:
        """The bytes of the case file (characters the encoding lacks become ``?``)."""
        return self.text.encode(self.encoding, errors="replace")

    @property
    def json_output(self) -> bool:
        """Whether a result prints JSON."""
        return "--json" in self.args


@dataclass(frozen=True)
class Run:
    """What one run of a case printed.

    Parameters
    ----------
    status : str
        ``"done"`` (main returned), ``"exception"`` (an exception escaped),
        ``"hang"`` or ``"crash"``.
    exit_code : int or None
        Exit status of ``main``.
    stdout, stderr : str
        What it printed (the case file's path replaced by ``{case}``).
    error : str
        The traceback's last lines, or what happened to the worker.
    seconds : float
        Wall time. [s]
    """

    status: str
    exit_code: int | None = None
    stdout: str = ""
    stderr: str = ""
    error: str = ""
    seconds: float = 0.0


@dataclass(frozen=True)
class Outcome:
    """The grade of one case: its outcome kind, whether that passes, and a one-line message."""

    case: FuzzCase
    kind: str
    message: str
    seconds: float = 0.0

    @property
    def ok(self) -> bool:
        """True when the outcome is acceptable for the case's expectation."""
        return self.kind in GOOD_OUTCOMES


# ---------------------------------------------------------------------------
# TOML writing and editing


def _toml_key(key: str) -> str:
    return key if re.fullmatch(r"[A-Za-z0-9_-]+", key) else json.dumps(key)


def toml_value(value) -> str:
    """TOML text of one value (a :class:`Raw` string is written as is).

    Parameters
    ----------
    value : bool, int, float, str, list, dict or Raw
        The value; dicts become inline tables.

    Returns
    -------
    str
    """
    if isinstance(value, Raw):
        return str(value)
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_toml_key(k)} = {toml_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(f"cannot write {type(value).__name__} as TOML")


def dump_toml(data: dict) -> str:
    """TOML text of a case mapping: top-level keys, then one ``[section]`` per table (``[a.b]`` for sub-tables).

    Parameters
    ----------
    data : dict
        The case as parsed by ``tomllib`` (values may be :class:`Raw`).

    Returns
    -------
    str
    """
    lines: list[str] = []

    def table(path: list[str], values: dict) -> None:
        if path:
            lines.append(f"\n[{'.'.join(_toml_key(p) for p in path)}]")
        for key, value in values.items():
            if not isinstance(value, dict) or isinstance(value, Raw):
                lines.append(f"{_toml_key(key)} = {toml_value(value)}")
        for key, value in values.items():
            if isinstance(value, dict):
                table([*path, key], value)

    table([], data)
    return "\n".join(lines) + "\n"


def with_value(data: dict, path: str, value) -> dict:
    """A copy of ``data`` with the key at ``path`` set.

    Parameters
    ----------
    data : dict
        Case mapping.
    path : str
        Dotted key path: ``"pinion.teeth"``, ``"shafts.input.length"``,
        ``"units"``; missing tables are created.
    value
        The new value.
    """
    result = copy.deepcopy(data)
    *tables, key = path.split(".")
    target = result
    for name in tables:
        target = target.setdefault(name, {})
    target[key] = value
    return result


def without(data: dict, path: str) -> dict:
    """A copy of ``data`` without the key or table at the dotted ``path``."""
    result = copy.deepcopy(data)
    *tables, key = path.split(".")
    target = result
    for name in tables:
        target = target[name]
    del target[key]
    return result


def get_path(data, path: str):
    """The value at a dotted ``path`` of nested dicts (KeyError when missing)."""
    for part in path.split("."):
        data = data[part]
    return data


# ---------------------------------------------------------------------------
# Base cases


def _preset(name: str) -> dict:
    import tomllib

    from gearlib.case import preset_text

    return tomllib.loads(preset_text(name))


def bases() -> dict[str, dict]:
    """The valid cases every mutation starts from, by name (fresh copies; see :func:`_bases`)."""
    return copy.deepcopy(_bases())


@functools.lru_cache(maxsize=1)
def _bases() -> dict[str, dict]:
    """The valid cases every mutation starts from, by name.

    The two shipped presets, and variants of the baseline that use the keys
    the presets leave out (torque, oil properties, constant friction, shaft
    dimensions, stiffness options, a speed sweep, a parameter study).

    Returns
    -------
    dict of str to dict
        Case mappings, each of which must run.
    """
    nasa, metric = _preset("nasa-baseline"), _preset("metric-shifted")
    torque = with_value(without(nasa, "operation.transmitted_load"), "operation.torque", 2114.0)
    oil = without(nasa, "lubrication.oil")
    oil = with_value(with_value(oil, "lubrication.viscosity", 6.74e-7), "lubrication.pressure_viscosity", 6.9e-5)
    friction = with_value(with_value(nasa, "lubrication.friction_model", "constant"), "lubrication.friction_coefficient", 0.05)
    shafts = without(nasa, "shafts")
    shafts = with_value(shafts, "shafts.input", {"outer_diameter": 0.75, "length": 12.0})
    shafts = with_value(shafts, "shafts.output", {"outer_diameter": "20 mm", "length": "300 mm", "inner_diameter": "5 mm"})
    options = with_value(nasa, "stiffness.segments", 20)
    options = with_value(options, "stiffness.fillet_segments", 10)
    options = with_value(options, "mesh.stiffness", 3.5355e6)
    options = with_value(options, "pinion.root_fillet_radius", 0.0475)
    options = with_value(options, "gear.tip_diameter", 4.74)
    sweep = with_value(nasa, "sweep", {"speed_min": 1000, "speed_max": 3000, "points": 3})
    study = with_value(nasa, "sweep", {"speed_min": 1000, "speed_max": 3000, "points": 3, "parameter": "transmitted_load", "values": [500, 1000]})
    return {
        "nasa-baseline": nasa,
        "metric-shifted": metric,
        "nasa-torque": torque,
        "nasa-oil": oil,
        "nasa-friction": friction,
        "nasa-shafts": shafts,
        "nasa-options": options,
        "nasa-sweep": sweep,
        "nasa-study": study,
    }


def mutable_paths(base: str) -> list[str]:
    """Numeric paths to mutate in a base: all of a preset's, only the added ones of a derived base."""
    return _own(base, _numeric_paths(_bases()[base]))


def _own(base: str, paths: list[str]) -> list[str]:
    """The paths of a derived base that the baseline lacks or holds differently (all paths of a preset)."""
    if base in ("nasa-baseline", "metric-shifted"):
        return paths
    nasa, data = _bases()["nasa-baseline"], _bases()[base]
    return [p for p in paths if not _has(nasa, p) or get_path(nasa, p) != get_path(data, p)]


def _numeric_paths(data: dict, prefix: str = "") -> list[str]:
    """Dotted paths of every number or unit string of a case mapping (not text keys)."""
    paths = []
    for key, value in data.items():
        path = f"{prefix}{key}"
        if isinstance(value, dict):
            paths += _numeric_paths(value, path + ".")
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            paths.append(path)
        elif isinstance(value, str) and re.match(r"[\d.]", value):
            paths.append(path)
    return paths


TEXT_PATHS = ("units", "title", "lubrication.oil", "lubrication.friction_model", "lubrication.roughness_kind", "sweep.parameter")

REQUIRED_KEYS = {"pinion.teeth", "gear.teeth", "pinion.diametral_pitch", "gear.diametral_pitch", "pinion.module", "gear.module",
                 "sweep.speed_min", "sweep.speed_max", "sweep.points", "sweep.values",
                 "shafts.input.outer_diameter", "shafts.input.length", "shafts.output.outer_diameter", "shafts.output.length"}
"""Keys whose removal must be refused (in the bases that have them)."""

REQUIRED_TABLES = {"pinion", "gear"}

PAIRED_KEYS = {"lubrication.viscosity", "lubrication.pressure_viscosity"}
"""Keys that must come together: deleting one must be refused."""

ZERO_OK = {"profile_shift", "backlash", "poisson_ratio", "mesh_ratio", "shaft_ratio", "profile_error", "friction_coefficient", "inner_diameter"}
"""Keys for which 0 (and so 1e-300) is a meaningful value."""

COUNTS = {"teeth", "positions", "segments", "fillet_segments", "points", "iso_1328", "agma_2001"}
"""Keys that hold whole numbers or grades: 1e-300 is not one."""


def _case(name, tag, expect, data, detail, base=None, **kwargs) -> FuzzCase:
    """A :class:`FuzzCase` from a case mapping, with a comment line naming the mutation."""
    header = f"# gearlib fuzz case {name} ({tag}, expect {expect}): {detail!r}"[:200]
    return FuzzCase(name, tag, expect, header + "\n" + dump_toml(data), _short(detail), base, **kwargs)


def _short(text: str, limit: int = 90) -> str:
    text = str(text)
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _show(path: str, value) -> str:
    """``[section] key = value`` for a dotted path, the value shortened."""
    *tables, key = path.split(".")
    where = f"[{'.'.join(tables)}] " if tables else ""
    shown = value if isinstance(value, Raw) else toml_value(value)
    return f"{where}{key} = {_short(shown, 60)}"


# ---------------------------------------------------------------------------
# Case classes.  Each takes a random.Random and returns a list of FuzzCase.


def deleted_cases(rng: random.Random) -> list[FuzzCase]:
    """Every key and table of every base deleted in turn, and a few random multi-key deletions."""
    cases = []
    for base, data in bases().items():
        for path in _own(base, _all_paths(data)):
            leaf = path.split(".")[-1]
            required = path in REQUIRED_KEYS or path in REQUIRED_TABLES or path in PAIRED_KEYS
            required |= leaf in ("diametral_pitch", "module", "teeth") and path.count(".") == 1
            expect = "error" if required else "result"
            if base == "nasa-friction" and path == "lubrication.friction_model":
                expect = "warn"  # a friction coefficient the default model ignores
            if base == "metric-shifted" and leaf in ("profile_shift", "center_distance", "mesh"):
                expect = "either"  # the given centre distance may not fit the other shift
            if base == "nasa-study" and path == "sweep.parameter":
                expect = "error"  # values without a parameter
            cases.append(_case(f"deleted-{base}-{path}", "deleted", expect, without(data, path), f"delete {path}", base))
        for k in range(3):
            paths = rng.sample(_all_paths(data), 3)
            trimmed = data
            for path in sorted(paths, key=len, reverse=True):
                with contextlib.suppress(KeyError):
                    trimmed = without(trimmed, path)
            cases.append(_case(f"deleted-{base}-many{k}", "deleted", "either", trimmed, "delete " + ", ".join(paths), base))
    cases.append(FuzzCase("deleted-empty-file", "deleted", "error", "", "empty file"))
    cases.append(FuzzCase("deleted-only-title", "deleted", "error", 'title = "x"\n', "only a title"))
    return cases


def _all_paths(data: dict, prefix: str = "") -> list[str]:
    paths = []
    for key, value in data.items():
        paths.append(prefix + key)
        if isinstance(value, dict):
            paths += _all_paths(value, prefix + key + ".")
    return paths


WRONG_TYPES = [
    ("abc", "a word"), ("", "empty string"), (True, "boolean"), (False, "boolean"),
    ([1.0, 2.0], "array"), ([], "empty array"), ([[36]], "nested array"),
    (Raw('{value = 1, unit = "mm"}'), "inline table"), (Raw("{}"), "empty inline table"),
    (Raw("1979-05-27T07:32:00Z"), "datetime"), (Raw("1979-05-27"), "date"), (Raw("07:32:00"), "time"),
    ("36 36", "two numbers"), ("1e", "half a number"),
]
"""Values of the wrong type where a number is expected (all must be refused)."""

WRONG_TEXT = [1, True, ["US"], Raw("{a = 1}"), "", "no-such-choice"]
"""Values of the wrong type (or no valid choice) where a text value is expected: refused, except as a title."""

WRONG_TABLES = [
    ("pinion", 5), ("gear", "36 teeth"), ("pinion", [Raw("{teeth = 36, diametral_pitch = 8}")]), ("mesh", 1.0),
    ("operation", []), ("lubrication", "oil"), ("shafts.input", 5), ("shafts.input", []), ("accuracy", True),
    ("sweep", True), ("damping", [0.1]), ("no_such_section", {"a": 1}),
]
"""Tables replaced by values, or unknown tables (all must be refused)."""


def wrong_type_cases(rng: random.Random) -> list[FuzzCase]:
    """Numbers replaced by strings, booleans, arrays, tables and dates; text values by numbers; tables by values."""
    cases = []
    for base, data in bases().items():
        for path in mutable_paths(base):
            for value, what in rng.sample(WRONG_TYPES, 5):
                name = f"wrong-type-{base}-{path}-{len(cases)}"
                cases.append(_case(name, "wrong-type", "error", with_value(data, path, value), f"{what}: " + _show(path, value), base))
        for path in TEXT_PATHS:
            if not _has(data, path) or path in ("units", "title") and base not in ("nasa-baseline", "metric-shifted"):
                continue
            for value in WRONG_TEXT:
                expect = "error"
                if path == "title":  # any text is a title; a title that is not text may be refused or printed
                    expect = "result" if isinstance(value, str) and not isinstance(value, Raw) else "either"
                name = f"wrong-type-{base}-{path}-{len(cases)}"
                cases.append(_case(name, "wrong-type", expect, with_value(data, path, value), _show(path, value), base))
    data = bases()["nasa-baseline"]
    for path, value in WRONG_TABLES:
        parent, _, leaf = path.rpartition(".")
        mutated = copy.deepcopy(data)
        target = get_path(mutated, parent) if parent else mutated
        target[leaf] = value
        cases.append(_case(f"wrong-type-table-{path}-{len(cases)}", "wrong-type", "error", mutated, _show(path, value), "nasa-baseline"))
    return cases


def _has(data: dict, path: str) -> bool:
    try:
        get_path(data, path)
    except (KeyError, TypeError):
        return False
    return True


EXTREMES = (1e300, -1e300, 1e-300, 0, -0.0, math.nan, math.inf, -math.inf)
"""Extreme and non-finite numbers tried on every numeric key."""


def extreme_expectation(path: str, value: float) -> str:
    """What an extreme value of a key must get.

    Non-finite numbers are refused; 0 is refused where the quantity must be
    positive (and warned about for the ISO 1328 grade, as the issue asks);
    +-1e300 and a positive 1e-300 must be refused or warned about, except
    that 1e-300 is simply 0 for keys where 0 is meaningful.
    """
    key = path.split(".")[-1]
    if math.isnan(value) or math.isinf(value):
        return "error"
    if abs(value) >= 1e300:
        return "warn"
    if key == "iso_1328" and value == 0:
        return "warn"
    if key in ZERO_OK and abs(value) < 1e-200:
        return "either"
    if value == 0 or key in COUNTS:
        return "error"
    return "warn"


def extreme_cases(rng: random.Random) -> list[FuzzCase]:
    """Every numeric key of every base set to each of :data:`EXTREMES`."""
    cases = []
    for base, data in bases().items():
        for path in mutable_paths(base):
            if path.startswith("sweep.values"):
                continue
            for value in EXTREMES:
                expect = extreme_expectation(path, value)
                name = f"extreme-{base}-{path}-{toml_value(value)}"
                cases.append(_case(name, "extreme", expect, with_value(data, path, value), _show(path, value), base))
    return cases


MALFORMED_UNITS = [
    # the issue's examples
    "(25 mm", "25 mm)", "_", "25 mm / 0", "1/0 mm", "10**400 mm", "9**9**9 mm", "__import__('os') mm",
    "25 %", "25 dimensionless", "1,5 mm", "[1] mm", "25 mm 3", "25 mm; 3", "mm",
    # more of the same kind
    "25 mm + 3 mm", "2*3 mm", "1e400 mm", "1e-400 mm", "nan mm", "inf mm", "-inf mm", "0/0 mm", "25e mm", "0x19 mm",
    "\u221225 mm", "25 mm mm", "25 MM", "25 (mm)", "-(25) mm", "mm 25", "25 m/m", "25 mm # note", "", " ",
    "25 mm\u0000", "2**0.5 mm", "1" * 400 + " mm", "25 mm" * 200,
    "{25} mm", "25 mm = 3", "lambda: 1 mm", "25 mm,", "25.4.1 mm", "1_000 mm", "25 m m", "25 degC",
]
"""Unit strings that are not a number followed by a unit (all must be refused)."""

ISSUE_UNIT_EXAMPLES = 15
"""The first 15 of :data:`MALFORMED_UNITS` are the issue's examples."""

OTHER_UNITS = {"operation.speed": "rpm", "pinion.youngs_modulus": "GPa", "operation.transmitted_load": "N", "gear.inertia": "kg*m^2"}
"""Keys of other quantities that get each malformed string too, with ``mm`` replaced by their unit."""

ODD_UNITS = ["25\tmm", "25\nmm", "  25 mm  ", "25 mm ** 2 / mm", "25 furlongs", "1000 mil", "25 MILLIMETER", "2.5e1 mm", "+25 mm"]
"""Unit strings that are odd but may be read (either: read as written, or refused cleanly)."""

LENGTH_PATHS = {
    "nasa-baseline": ["pinion.face_width", "gear.face_width", "mesh.backlash", "accuracy.profile_error", "lubrication.roughness_pinion"],
    "metric-shifted": ["pinion.face_width", "mesh.center_distance", "gear.face_width"],
}


def malformed_unit_cases(rng: random.Random) -> list[FuzzCase]:
    """Each malformed unit string on a length key of a preset (the issue's examples are core cases)."""
    cases = []
    for i, text in enumerate(MALFORMED_UNITS):
        for base in ("nasa-baseline", "metric-shifted"):
            path = rng.choice(LENGTH_PATHS[base])
            data = with_value(bases()[base], path, text)
            core = i < ISSUE_UNIT_EXAMPLES and base == "nasa-baseline"
            cases.append(_case(f"units-malformed-{i:02d}-{base}", "units-malformed", "error", data, _show(path, text), base, core=core))
        other, unit = rng.choice(list(OTHER_UNITS.items()))
        data = with_value(bases()["nasa-baseline"], other, text.replace("mm", unit))
        cases.append(_case(f"units-malformed-{i:02d}-other", "units-malformed", "error", data, _show(other, get_path(data, other)), "nasa-baseline"))
    for i, text in enumerate(ODD_UNITS):
        path = rng.choice(LENGTH_PATHS["nasa-baseline"])
        data = with_value(bases()["nasa-baseline"], path, text)
        cases.append(_case(f"units-odd-{i:02d}", "units-odd", "either", data, _show(path, text), "nasa-baseline"))
    return cases


WRONG_DIMENSION = {
    "pinion.face_width": ["25 N", "25 kg", "25 mm^2", "25 rpm", "25 s", "25 %"],
    "pinion.diametral_pitch": ["3 mm", "8 in", "8 deg"],
    "pinion.pressure_angle": ["20 mm", "20 s", "20 1/in"],
    "pinion.youngs_modulus": ["207 N", "207 GPa*m", "207 kg"],
    "pinion.density": ["7850 kg", "7850 kg/m^2", "0.283 lb"],
    "pinion.inertia": ["1 kg", "1 kg*m", "0.02947 lbf*in"],
    "pinion.teeth": ["36 mm", "36 1/in"],
    "pinion.poisson_ratio": ["0.3 mm", "0.3 Pa"],
    "operation.speed": ["1000 m/s", "1000 mm", "1000 N"],
    "operation.transmitted_load": ["1000 kg", "1000 N*m", "1000 psi"],
    "mesh.backlash": ["0.1 deg", "0.1 N"],
    "lubrication.roughness_pinion": ["0.4 um/s", "0.4 Pa"],
    "shafts.input_stiffness": ["10081 N/m", "10081 kg"],
    "accuracy.profile_error": ["0.0005 deg", "0.0005 s"],
    "damping.mesh_ratio": ["0.1 mm", "0.1 s"],
    "stiffness.positions": ["121 mm"],
}
"""Unit strings of the wrong dimension for keys of the baseline (all must be refused)."""

WRONG_DIMENSION_METRIC = {
    "pinion.module": ["8 1/in", "4 mm^2", "4 deg"],
    "pinion.profile_shift": ["0.3 mm"],
    "mesh.center_distance": ["121 N", "121 deg"],
}


def wrong_dimension_cases(rng: random.Random) -> list[FuzzCase]:
    """Unit strings that parse but are not of the key's dimension."""
    cases = []
    for base, table in (("nasa-baseline", WRONG_DIMENSION), ("metric-shifted", WRONG_DIMENSION_METRIC)):
        for path, texts in table.items():
            for text in texts:
                data = with_value(bases()[base], path, text)
                cases.append(_case(f"units-dimension-{base}-{path}-{text}", "units-dimension", "error", data, _show(path, text), base))
    return cases


GOOD_UNITS = [
    # base, path, text, JSON path, expected SI value
    ("nasa-baseline", "pinion.face_width", "25.4 mm", "pinion.face_width_m", 0.0254),
    ("nasa-baseline", "pinion.face_width", "1 in", "pinion.face_width_m", 0.0254),
    ("nasa-baseline", "pinion.face_width", "2.54 cm", "pinion.face_width_m", 0.0254),
    ("nasa-baseline", "pinion.face_width", "0.0254 m", "pinion.face_width_m", 0.0254),
    ("nasa-baseline", "pinion.face_width", "1000 thou", "pinion.face_width_m", 0.0254),
    ("nasa-baseline", "pinion.face_width", "25.4mm", "pinion.face_width_m", 0.0254),
    ("nasa-baseline", "pinion.pressure_angle", "20 deg", "pinion.pressure_angle_deg", 20.0),
    ("nasa-baseline", "pinion.pressure_angle", "0.34906585 rad", "pinion.pressure_angle_deg", 20.0),
    ("nasa-baseline", "pinion.pressure_angle", "20 degree", "pinion.pressure_angle_deg", 20.0),
    ("nasa-baseline", "operation.speed", "16.6667 Hz", "response.speed_rpm", 1000.0),
    ("nasa-baseline", "operation.speed", "104.72 rad/s", "response.speed_rpm", 1000.0),
    ("nasa-baseline", "operation.speed", "16.6667 rev/s", "response.speed_rpm", 1000.0),
    ("nasa-baseline", "operation.speed", "1000 rpm", "response.speed_rpm", 1000.0),
    ("nasa-baseline", "operation.speed", "1000 revolution/minute", "response.speed_rpm", 1000.0),
    ("nasa-baseline", "operation.speed", "6000 deg/s", "response.speed_rpm", 1000.0),
    ("nasa-baseline", "operation.speed", "60000 rev/hour", "response.speed_rpm", 1000.0),
    ("nasa-baseline", "operation.transmitted_load", "4448.2216 N", "stiffness.transmitted_load_N", 4448.2216),
    ("nasa-baseline", "operation.transmitted_load", "1000 lbf", "stiffness.transmitted_load_N", 4448.2216),
    ("nasa-baseline", "operation.transmitted_load", "4.4482216 kN", "stiffness.transmitted_load_N", 4448.2216),
    ("nasa-baseline", "mesh.backlash", "0.1016 mm", "geometry.normal_backlash_m", 1.016e-4),
    ("nasa-baseline", "mesh.backlash", "0.004 in", "geometry.normal_backlash_m", 1.016e-4),
    ("nasa-baseline", "mesh.backlash", "4 thou", "geometry.normal_backlash_m", 1.016e-4),
    ("nasa-baseline", "pinion.inertia", "0.02947 lbf*in*s^2", "shafts.pinion_body.inertia_kg_m2", 3.32966e-3),
    ("nasa-baseline", "pinion.inertia", "3.32966e-3 kg*m^2", "shafts.pinion_body.inertia_kg_m2", 3.32966e-3),
    ("nasa-baseline", "pinion.diametral_pitch", "8 1/in", "pinion.diametral_pitch_per_in", 8.0),
    ("nasa-baseline", "pinion.diametral_pitch", "0.31496063 1/mm", "pinion.diametral_pitch_per_in", 8.0),
    ("nasa-baseline", "pinion.youngs_modulus", "206.84 GPa", None, None),
    ("nasa-baseline", "pinion.youngs_modulus", "30e6 psi", None, None),
    ("nasa-baseline", "pinion.youngs_modulus", "30 Mpsi", None, None),
    ("nasa-baseline", "lubrication.roughness_pinion", "0.4 um", None, None),
    ("nasa-baseline", "lubrication.roughness_pinion", "0.4 µm", None, None),
    ("nasa-baseline", "lubrication.roughness_pinion", "0.0004 mm", None, None),
    ("nasa-baseline", "accuracy.profile_error", "12.7 um", None, None),
    ("nasa-baseline", "shafts.input_stiffness", "1139 N*m/rad", "shafts.input.stiffness_N_m_per_rad", 1139.0),
    ("metric-shifted", "pinion.module", "4 mm", "pinion.module_m", 0.004),
    ("metric-shifted", "pinion.module", "0.004 m", "pinion.module_m", 0.004),
    ("metric-shifted", "mesh.center_distance", "0.121 m", "geometry.center_distance_m", 0.121),
    ("metric-shifted", "mesh.center_distance", "4.7637795 in", "geometry.center_distance_m", 0.121),
    ("metric-shifted", "pinion.face_width", "0.03 m", "pinion.face_width_m", 0.03),
    ("metric-shifted", "pinion.youngs_modulus", "210e9 Pa", None, None),
]
"""Unit strings that must be read as written (and the JSON value that shows it)."""


def good_unit_cases(rng: random.Random) -> list[FuzzCase]:
    """Unit strings that must run, with the JSON value each must give."""
    cases = []
    for i, (base, path, text, json_path, expected) in enumerate(GOOD_UNITS):
        data = with_value(bases()[base], path, text)
        if path.startswith("pinion.") and path.split(".")[1] in ("pressure_angle", "diametral_pitch", "module"):
            data = with_value(data, "gear." + path.split(".")[1], text)  # both gears of a pair share these
        checks = ((json_path, expected, 1e-4),) if json_path else ()
        core = "Hz" in text or "rev/s" in text or "rad/s" in text
        cases.append(_case(f"units-good-{i:02d}", "units-good", "result", data, _show(path, text), base, checks=checks, core=core))
    return cases


NESTING_DEPTHS = (50, 200, 500, 1000, 5000)


def _nested(depth: int, kind: str) -> Raw:
    if kind == "array":
        return Raw("[" * depth + "36" + "]" * depth)
    return Raw("{a = " * depth + "36" + "}" * depth)


def nesting_cases(rng: random.Random) -> list[FuzzCase]:
    """Arrays and inline tables nested 50 to 5000 levels deep where numbers, text and sweep values go."""
    cases = []
    data = bases()["nasa-baseline"]
    study = bases()["nasa-study"]
    for depth in NESTING_DEPTHS:
        for kind in ("array", "table"):
            value = _nested(depth, kind)
            core = depth == 500
            for base, mutated, path, expect in (
                ("nasa-baseline", with_value(data, "pinion.teeth", value), "pinion.teeth", "error"),
                ("nasa-baseline", with_value(data, "operation.speed", value), "operation.speed", "error"),
                ("nasa-baseline", with_value(data, "units", value), "units", "error"),
                ("nasa-baseline", with_value(data, "title", value), "title", "either"),
                ("nasa-study", with_value(study, "sweep.values", value), "sweep.values", "error"),
            ):
                name = f"nesting-{kind}-{depth}-{path}"
                cases.append(_case(name, "nesting", expect, mutated, f"{depth} levels of {kind}s at {path}", base, core=core and path == "pinion.teeth"))
        header = "[" + ".".join(["a"] * depth) + "]\nb = 1\n"
        text = header + dump_toml(data)
        cases.append(FuzzCase(f"nesting-headers-{depth}", "nesting", "error", text, f"a table header {depth} levels deep", "nasa-baseline"))
    return cases


HUGE_SIZES = [
    ("nasa-baseline", "stiffness.positions", 1e7, True), ("nasa-baseline", "stiffness.positions", 1e9, False),
    ("nasa-baseline", "stiffness.positions", 2**62, False), ("nasa-options", "stiffness.segments", 1e6, True),
    ("nasa-options", "stiffness.segments", 1e8, False), ("nasa-options", "stiffness.fillet_segments", 1e6, False),
    ("nasa-sweep", "sweep.points", 1e9, True), ("nasa-sweep", "sweep.points", 1e7, False),
    ("nasa-sweep", "sweep.points", 1e12, False), ("nasa-study", "sweep.points", 1e9, False),
]
"""Sizes that would exhaust memory or time; each must be refused with a documented limit."""


def huge_size_cases(rng: random.Random) -> list[FuzzCase]:
    """Grid sizes of 1e6 to 1e12 points (the issue's three are core cases)."""
    cases = []
    for base, path, value, core in HUGE_SIZES:
        data = with_value(bases()[base], path, value)
        cases.append(_case(f"huge-{base}-{path}-{value:g}", "huge-size", "error", data, _show(path, value), base, core=core))
    return cases


NASA_RADIUS = 2.25 * 0.0254  # pitch radius of the baseline gears [m]


def _rpm_for_velocity(velocity: float, radius: float = NASA_RADIUS) -> float:
    return velocity / radius * 60 / (2 * math.pi)


def implausible_values() -> list[tuple[str, dict, str]]:
    """(base, changes, why) for the magnitudes no gear has that the issue lists, and a few more."""
    items = [
        ("metric-shifted", {"pinion.face_width": 1e300, "gear.face_width": 1e300}, "face width 1e300 m"),
        ("metric-shifted", {"pinion.face_width": 1e-300, "gear.face_width": 1e-300}, "face width 1e-300 m"),
        ("metric-shifted", {"pinion.face_width": "1 m", "gear.face_width": "1 m"}, "face width 1 m on a 4 mm module"),
        ("metric-shifted", {"pinion.face_width": "1 um"}, "face width 1 um"),
        ("nasa-baseline", {"pinion.youngs_modulus": "1 Pa", "gear.youngs_modulus": "1 Pa"}, "Young's modulus 1 Pa"),
        ("nasa-baseline", {"pinion.youngs_modulus": "1 kPa"}, "Young's modulus 1 kPa"),
        ("nasa-baseline", {"pinion.youngs_modulus": "1e6 GPa", "gear.youngs_modulus": "1e6 GPa"}, "Young's modulus 1e6 GPa"),
        ("nasa-baseline", {"pinion.density": 1e300}, "density 1e300 lb/in^3"),
        ("nasa-baseline", {"gear.density": "1 g/m^3"}, "density 1 g/m^3"),
        ("nasa-baseline", {"mesh.backlash": 0.1}, "backlash 0.1 in on 8 DP teeth"),
        ("nasa-baseline", {"lubrication.roughness_pinion": "10 mm"}, "roughness 10 mm"),
        ("nasa-baseline", {"accuracy.profile_error": 1.0}, "profile error 1 in on 8 DP teeth"),
        ("nasa-baseline", {"pinion.teeth": 1e15}, "1e15 teeth"),
        ("metric-shifted", {"gear.teeth": 1e15}, "1e15 teeth"),
        ("nasa-baseline", {"operation.speed": _rpm_for_velocity(400)}, "pitch-line velocity 400 m/s"),
        ("nasa-baseline", {"operation.speed": _rpm_for_velocity(1000)}, "pitch-line velocity 1000 m/s"),
        ("nasa-baseline", {"operation.speed": _rpm_for_velocity(4000)}, "pitch-line velocity 4000 m/s"),
        ("nasa-baseline", {"operation.speed": 1e-300}, "speed 1e-300 rpm"),
        ("nasa-baseline", {"operation.speed": 1e300}, "speed 1e300 rpm"),
        ("nasa-baseline", {"operation.transmitted_load": 1e6}, "load 1e6 lbf on a 1 in face"),
        ("nasa-baseline", {"operation.transmitted_load": 1e9}, "load 1e9 lbf"),
        ("nasa-baseline", {"operation.transmitted_load": 1e300}, "load 1e300 lbf"),
        ("metric-shifted", {"operation.torque": "1e6 N*m"}, "torque 1e6 N m on a 38 mm pinion"),
        ("nasa-baseline", {"shafts.input_stiffness": 1e20}, "shaft stiffness 1e20 lb in/rad"),
        ("nasa-baseline", {"pinion.poisson_ratio": 0.6}, "Poisson's ratio 0.6"),
        ("nasa-baseline", {"pinion.pressure_angle": 45, "gear.pressure_angle": 45}, "pressure angle 45 deg"),
        ("nasa-baseline", {"pinion.pressure_angle": 2, "gear.pressure_angle": 2}, "pressure angle 2 deg"),
        ("nasa-oil", {"lubrication.viscosity": 1e3}, "viscosity 1e3 reyn"),
    ]
    for where in ("pinion", "gear", "motor", "load"):
        for value in (1e300, 1e-300):
            items.append(("nasa-baseline", {f"{where}.inertia": value}, f"{where} inertia {value:g} lb in s^2"))
    return items


def implausible_cases(rng: random.Random) -> list[FuzzCase]:
    """Magnitudes no gear has: each must be refused or warned about."""
    cases = []
    for i, (base, changes, why) in enumerate(implausible_values()):
        data = bases()[base]
        for path, value in changes.items():
            data = with_value(data, path, value)
        detail = why + ": " + "; ".join(_show(p, v) for p, v in changes.items())
        cases.append(_case(f"implausible-{i:02d}", "implausible", "warn", data, detail, base, core=True))
    for i, (modulus, density, what) in enumerate((("3 GPa", "1140 kg/m^3", "nylon"), ("70 GPa", "2700 kg/m^3", "aluminium"))):
        data = bases()["metric-shifted"]
        for side in ("pinion", "gear"):
            data = with_value(with_value(data, f"{side}.youngs_modulus", modulus), f"{side}.density", density)
        cases.append(_case(f"implausible-material-{what}", "implausible", "warn", data, f"{what} gears rated by AGMA 2001 / ISO 6336 (steel standards)",
                           "metric-shifted", mention=r"AGMA|ISO|standard|steel|material", core=True))
    return cases


SI_BARE = [
    # the issue's two examples first: their message must give the value in the unit meant
    ({"lubrication.roughness_pinion": 0.4, "lubrication.roughness_gear": 0.4}, "roughness 0.4 meaning um"),
    ({"pinion.face_width": 30, "gear.face_width": 30}, "face width 30 meaning mm"),
    ({"mesh.backlash": 0.1}, "backlash 0.1 meaning mm"),
    ({"accuracy.profile_error": 12}, "profile error 12 meaning um"),
    ({"mesh.center_distance": 121}, "centre distance 121 meaning mm"),
    ({"pinion.tip_diameter": 86.4}, "tip diameter 86.4 meaning mm"),
    ({"pinion.root_fillet_radius": 1.5}, "root fillet radius 1.5 meaning mm"),
    ({"shafts.input": {"outer_diameter": 40, "length": 200}}, "shaft 40 x 200 meaning mm"),
    ({"pinion.youngs_modulus": 210, "gear.youngs_modulus": 210}, "Young's modulus 210 meaning GPa"),
]
"""Bare numbers of an SI file that mean mm, um or GPa (each must be warned about)."""


def si_bare_cases(rng: random.Random) -> list[FuzzCase]:
    """SI files whose bare numbers are a thousand (or a billion) times off: warn with the probable unit."""
    cases = []
    for i, (changes, why) in enumerate(SI_BARE):
        data = bases()["metric-shifted"]
        for path, value in changes.items():
            data = with_value(data, path, value)
        detail = why + ": " + "; ".join(_show(p, v) for p, v in changes.items())
        mention = (r"0\.4 ?(um|µm|micro)", r"30 ?mm")[i] if i < 2 else None
        cases.append(_case(f"si-bare-{i:02d}", "si-bare", "warn", data, detail, "metric-shifted", mention=mention, core=i < 2))
    return cases


BAD_STUDIES = [
    ("transmitted_load", [0]), ("transmitted_load", [-100]), ("transmitted_load", [1000, 0]),
    ("mesh_damping_ratio", [1.5]), ("mesh_damping_ratio", [-0.1]), ("mesh_damping_ratio", [1.0]),
    ("diametral_pitch", [0]), ("diametral_pitch", [0.6667]), ("diametral_pitch", [-8]), ("diametral_pitch", [1e6]),
    ("tooth_stiffness_scale", [0]), ("tooth_stiffness_scale", [-1]), ("gear_inertia_scale", [0]),
    ("shaft_stiffness", [0]), ("shaft_stiffness", [-5]), ("transmitted_load", [math.nan]), ("transmitted_load", ["abc"]),
    ("transmitted_load", []), ("transmitted_load", 5), ("transmitted_load", [True]),
]
"""Study parameters and values the study rejects (each must be refused naming [sweep])."""

BAD_SPEEDS = [
    {"speed_min": 3000, "speed_max": 1000}, {"speed_min": 0}, {"speed_min": -100}, {"points": 1}, {"points": 2.5},
    {"points": 0}, {"speed_max": "3000 mm"}, {"parameter": "speed"}, {"parameter": 5},
]


def sweep_cases(rng: random.Random) -> list[FuzzCase]:
    """[sweep] tables with values or speeds the study rejects."""
    cases = []
    study = bases()["nasa-study"]
    for i, (parameter, values) in enumerate(BAD_STUDIES):
        data = with_value(with_value(study, "sweep.parameter", parameter), "sweep.values", values)
        detail = f"[sweep] parameter = {parameter!r}, values = {toml_value(values)}"
        cases.append(_case(f"sweep-values-{i:02d}", "sweep-values", "error", data, detail, "nasa-study", mention=r"\[sweep\]", core=i < 15))
    for i, changes in enumerate(BAD_SPEEDS):
        data = study
        for key, value in changes.items():
            data = with_value(data, f"sweep.{key}", value)
        detail = "; ".join(_show(f"sweep.{k}", v) for k, v in changes.items())
        cases.append(_case(f"sweep-speeds-{i:02d}", "sweep-values", "error", data, detail, "nasa-study", mention=r"\[sweep\]"))
    values_only = with_value(bases()["nasa-sweep"], "sweep.values", [1, 2])
    cases.append(_case("sweep-values-no-parameter", "sweep-values", "error", values_only, "[sweep] values without parameter", "nasa-sweep",
                       mention=r"\[sweep\]"))
    return cases


def accuracy_cases(rng: random.Random) -> list[FuzzCase]:
    """[accuracy] grades: ISO 1328 grade 0 and -0.0 (warn), grades and numbers outside the standards (error)."""
    data = bases()["nasa-baseline"]
    items = [
        ("accuracy.iso_1328", 0, "warn", True), ("accuracy.iso_1328", -0.0, "warn", True), ("accuracy.iso_1328", 13, "error", False),
        ("accuracy.iso_1328", 12.5, "error", False), ("accuracy.iso_1328", -1, "error", False), ("accuracy.agma_2001", 4, "error", False),
        ("accuracy.agma_2001", 12, "error", False), ("accuracy.agma_2001", 7.5, "either", False), ("accuracy.profile_error", -0.001, "error", False),
        ("accuracy.iso_1328", "5 mm", "error", False), ("accuracy.agma_2001", -0.0, "error", False),
    ]
    return [
        _case(f"accuracy-{i:02d}", "accuracy", expect, with_value(data, path, value), _show(path, value), "nasa-baseline", core=core)
        for i, (path, value, expect, core) in enumerate(items)
    ]


def _required_end(text: str) -> int:
    """Index just past the value of the last required key of [gear] (teeth, diametral_pitch or module)."""
    start = text.index("[gear]")
    end = start
    for key in ("teeth", "diametral_pitch", "module"):
        match = re.compile(rf"^{key}\s*=\s*[^\s#]+", re.M).search(text, start)
        if match and text.find("\n[", start + 1, match.start()) < 0:
            end = max(end, match.end())
    return end


def truncated_cases(rng: random.Random, count: int = 24) -> list[FuzzCase]:
    """Presets cut at random characters: refused when the cut falls before [gear]'s required keys end."""
    from gearlib.case import preset_text

    cases = []
    for name in ("nasa-baseline", "metric-shifted"):
        text = preset_text(name)
        required = _required_end(text)
        cuts = set(rng.sample(range(1, len(text) - 1), count // 2))
        cuts.add(required - 1)  # mid-value of the last required key
        for cut in sorted(cuts):
            expect = "error" if cut < required else "either"
            tail = text[max(0, cut - 25):cut].replace("\n", "⏎")
            core = cut == required - 1 and name == "nasa-baseline"
            cases.append(FuzzCase(f"truncated-{name}-{cut}", "truncated", expect, text[:cut], f"cut at {cut}/{len(text)}: …{tail!r}", name, core=core))
    return cases


def line_ending_cases(rng: random.Random) -> list[FuzzCase]:
    """Lone CRs (warn: read as newlines they change what a comment swallows) and CRLF files (result)."""
    from gearlib.case import preset_text

    cases = []
    for name in ("nasa-baseline", "metric-shifted"):
        text = preset_text(name)
        lines = text.split("\n")
        # the next line must not be empty: CR before an empty line's LF would make a valid CR LF
        commented = [i for i, line in enumerate(lines[:-1]) if "#" in line and "=" in line and lines[i + 1]]
        i = rng.choice(commented)
        one_cr = "\n".join(lines[:i]) + "\n" + lines[i] + "\r" + "\n".join(lines[i + 1:])
        cases += [
            FuzzCase(f"lone-cr-{name}-line{i}", "lone-cr", "warn", one_cr, f"line {i + 1} ends with a lone CR: {lines[i][:40]!r}", name, core=True),
            FuzzCase(f"lone-cr-{name}-all", "lone-cr", "warn", text.replace("\n", "\r"), "every newline a lone CR (classic Mac)", name),
            FuzzCase(f"lone-cr-{name}-end", "lone-cr", "either", text + "\r", "a lone CR at the end", name),
            FuzzCase(f"lone-cr-{name}-comment", "lone-cr", "warn", text.replace("# ", "# x\r", 1), "a lone CR inside the first comment", name),
            FuzzCase(f"crlf-{name}", "lone-cr", "result", text.replace("\n", "\r\n"), "CRLF line endings", name),
            FuzzCase(f"crlf-{name}-mixed", "lone-cr", "result", text.replace("\n", "\r\n", 5), "CRLF and LF mixed", name),
        ]
    return cases


def encoding_cases(rng: random.Random) -> list[FuzzCase]:
    """A UTF-8 byte-order mark (result), and other encodings (either: read or refused cleanly)."""
    from gearlib.case import preset_text

    cases = []
    for name in ("nasa-baseline", "metric-shifted"):
        text = preset_text(name)
        cases += [
            FuzzCase(f"bom-{name}", "bom", "result", "\ufeff" + text, "UTF-8 byte-order mark", name, core=name == "nasa-baseline"),
            FuzzCase(f"bom-{name}-crlf", "bom", "result", "\ufeff" + text.replace("\n", "\r\n"), "BOM and CRLF", name),
            FuzzCase(f"bom-{name}-twice", "bom", "either", "\ufeff\ufeff" + text, "two byte-order marks", name),
            FuzzCase(f"encoding-{name}-utf16", "bom", "either", text, "UTF-16 file", name, encoding="utf-16"),
            FuzzCase(f"encoding-{name}-latin1", "bom", "either", text.replace("§", "µ"), "Latin-1 file with a µ", name, encoding="latin-1"),
            FuzzCase(f"encoding-{name}-nul", "bom", "either", text + "\x00", "a NUL byte at the end", name),
        ]
    return cases


def spur_only_cases(rng: random.Random) -> list[FuzzCase]:
    """helix_angle (error saying gearlib models spur gears only) and negative teeth (error saying internal gears are not modelled)."""
    cases = []
    for base in ("nasa-baseline", "metric-shifted"):
        data = bases()[base]
        for side in ("pinion", "gear"):
            for value in (15, "30 deg"):
                name = f"helix-{base}-{side}-{value}"
                core = base == "nasa-baseline" and side == "pinion" and value == 15
                cases.append(_case(name, "helix", "error", with_value(data, f"{side}.helix_angle", value), _show(f"{side}.helix_angle", value), base,
                                   mention=r"spur|helical", core=core))
        for side, value in (("gear", -60), ("pinion", -36), ("gear", -120)):
            name = f"internal-{base}-{side}{value}"
            core = base == "nasa-baseline" and value == -60
            cases.append(_case(name, "internal", "error", with_value(data, f"{side}.teeth", value), _show(f"{side}.teeth", value), base,
                               mention=r"internal", core=core))
    return cases


def published_cases(rng: random.Random) -> list[FuzzCase]:
    """Published gear data that must be accepted as published (a warning allowed)."""
    nasa = bases()["nasa-baseline"]
    pinion17 = with_value(with_value(nasa, "pinion.teeth", 17), "gear.teeth", 52)
    for side in ("pinion", "gear"):
        pinion17 = without(pinion17, f"{side}.inertia")
    pinion17 = without(without(pinion17, "motor"), "load")
    shigley = {
        "title": "17/52 teeth, 10 DP, 20 deg, 1.5 in face, 4 hp at 1800 rpm (a textbook AGMA example)",
        "units": "US",
        "pinion": {"teeth": 17, "diametral_pitch": 10, "pressure_angle": 20, "face_width": 1.5},
        "gear": {"teeth": 52, "diametral_pitch": 10, "pressure_angle": 20, "face_width": 1.5},
        "operation": {"torque": "140 lbf*in", "speed": "1800 rpm"},
    }
    fzg = {
        "title": "FZG test gears type C (ISO 14635-1): 16/24 teeth, module 4.5 mm, a = 91.5 mm",
        "units": "SI",
        "pinion": {"teeth": 16, "module": 4.5, "pressure_angle": 20, "face_width": "14 mm", "profile_shift": 0.1817, "tip_diameter": "82.46 mm"},
        "gear": {"teeth": 24, "module": 4.5, "pressure_angle": 20, "face_width": "14 mm", "profile_shift": 0.1715, "tip_diameter": "118.36 mm"},
        "mesh": {"center_distance": "91.5 mm"},
        "operation": {"torque": "135 N*m", "speed": "2170 rpm"},
    }
    return [
        _case("published-17-52-baseline", "published", "result", pinion17, "17-tooth 20 deg full-depth pinion, 52-tooth gear, 8 DP",
              "nasa-baseline", core=True),
        _case("published-17-52-textbook", "published", "result", shigley, "17/52, 10 DP, 1.5 in face, 4 hp at 1800 rpm", None, core=True),
        _case("published-fzg-c", "published", "result", fzg, "FZG type C: 16/24, m 4.5 mm, x 0.1817/0.1715, a 91.5 mm", None, core=True),
    ]


def _contact_ratio(z1: int, z2: int, alpha_deg: float) -> float:
    """Contact ratio of standard full-depth gears (module 1) at the standard centre distance."""
    alpha = math.radians(alpha_deg)
    r1, r2 = z1 / 2, z2 / 2
    rb1, rb2 = r1 * math.cos(alpha), r2 * math.cos(alpha)
    path = math.sqrt((r1 + 1) ** 2 - rb1**2) + math.sqrt((r2 + 1) ** 2 - rb2**2) - (r1 + r2) * math.sin(alpha)
    return path / (math.pi * math.cos(alpha))


def realistic_case(rng: random.Random, index: int) -> FuzzCase:
    """One random standard full-depth gear pair that must run.

    Teeth above the undercut limit, contact ratio 1.2-1.95, face width
    8-14 modules, a tangential load of 1-3 N/mm^2 on face width times pinion
    pitch diameter (contact stress well below steel's limit), a pitch-line
    velocity of 2-25 m/s; in SI with modules or in US units with diametral
    pitches.
    """
    while True:
        alpha = rng.choice([14.5, 20.0, 20.0, 22.5, 25.0])
        z1 = rng.randint(math.ceil(2 / math.sin(math.radians(alpha)) ** 2), 45)
        z2 = int(round(z1 * rng.choice([1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0])))
        if 1.2 <= _contact_ratio(z1, z2, alpha) <= 1.95:
            break
    metric = rng.random() < 0.5
    module_mm = rng.choice([1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0]) if metric else 25.4 / rng.choice([4, 5, 6, 8, 10, 12, 16])
    face_mm = round(module_mm * rng.uniform(8, 14), 1)
    d1_mm = z1 * module_mm
    tangential_n = rng.uniform(1.0, 3.0) * face_mm * d1_mm
    rpm = rng.uniform(2.0, 25.0) / (math.pi * d1_mm / 1000) * 60
    gear = {"pressure_angle": alpha, "face_width": f"{face_mm} mm"}
    if metric:
        size = {"module": module_mm}
        load = f"{tangential_n / math.cos(math.radians(alpha)):.1f} N"
    else:
        size = {"diametral_pitch": round(25.4 / module_mm)}
        load = f"{tangential_n / math.cos(math.radians(alpha)) / 4.4482216:.1f} lbf"
    data = {
        "title": f"realistic {z1}/{z2}, {alpha} deg",
        "units": "SI" if metric else "US",
        "pinion": {"teeth": z1, **size, **gear},
        "gear": {"teeth": z2, **size, **gear},
        "operation": {"transmitted_load": load, "speed": f"{rpm:.0f} rpm"},
    }
    size_text = f"m {module_mm} mm" if metric else f"{size['diametral_pitch']} DP"
    detail = f"{z1}/{z2} teeth, {alpha} deg, {size_text}, b {face_mm} mm, {load}, {rpm:.0f} rpm"
    return _case(f"realistic-{index:03d}", "realistic", "result", data, detail, None)


def realistic_cases(rng: random.Random, count: int = 40) -> list[FuzzCase]:
    """Random realistic standard gear pairs (:func:`realistic_case`)."""
    return [realistic_case(rng, i) for i in range(count)]


def path_cases(rng: random.Random) -> list[FuzzCase]:
    """Odd paths for the case, ``--out`` and ``gearlib init`` (each must get a clean answer)."""
    sweep = dump_toml(bases()["nasa-sweep"])
    nasa = dump_toml(bases()["nasa-baseline"])
    items = [
        # name, text, command line, expect, what the error must mention
        ("case-is-directory", nasa, ("run", "{dir}", "--json"), "error", r"director"),
        ("case-is-fifo", nasa, ("run", "{fifo}", "--json"), "error", None),
        ("case-is-symlink-loop", nasa, ("run", "{loop}", "--json"), "error", None),
        ("out-is-existing-file", sweep, ("run", "{case}", "--json", "--out", "{case}"), "error", None),
        ("out-under-a-file", sweep, ("run", "{case}", "--json", "--out", "{case}/sub"), "error", None),
        ("out-unwritable", sweep, ("run", "{case}", "--json", "--out", "/proc/gearlib-fuzz/out"), "error", None),
        ("out-new-folder", sweep, ("run", "{case}", "--json", "--out", "{dir}/out-{n}"), "result", None),
        ("init-into-directory", nasa, ("init", "nasa-baseline", "{dir}"), "either", None),
        ("init-missing-folder", nasa, ("init", "nasa-baseline", "/no/such/dir/x.toml"), "error", None),
        ("init-new-file", nasa, ("init", "nasa-baseline", "{dir}/new-{n}.toml"), "result", None),
        # issue 25: names longer than the file system allows, and a file where a folder must be
        ("out-name-too-long", sweep, ("run", "{case}", "--json", "--out", "{dir}/" + "o" * 300), "error", r"name is \d+ bytes"),
        ("init-name-too-long", nasa, ("init", "nasa-baseline", "{dir}/" + "x" * 300 + ".toml"), "error", r"name is \d+ bytes"),
        ("init-under-a-file", nasa, ("init", "nasa-baseline", "{case}/x.toml"), "error", r"is a file, not a folder"),
    ]
    return [
        FuzzCase(f"paths-{name}", "paths", expect, text, "gearlib " + " ".join(args), None, mention=mention, args=args)
        for name, text, args, expect, mention in items
    ]


def _modified(base: str, which: str, table: dict) -> dict:
    """A base case with ``[<which>.modification]`` set to ``table``."""
    data = bases()[base]
    data[which] = {**data[which], "modification": table}
    return data


def modification_cases(rng: random.Random) -> list[FuzzCase]:
    """Issue 25: profile modifications -- measured tables of every size and unit, sums of the parts, reliefs of
    zero length, material added beyond the backlash.  The report's pinion (nasa-baseline, a US file) has its active
    profile at roll angles 12.39-29.32 deg, half a tooth 1.06 mm thick at the tip; metric-shifted is an SI file."""
    cases = []
    for points in (2, 3, 10, 50):
        roll = [12.5 + 16.5 * k / (points - 1) for k in range(points)]
        for unit, scale, expect in (("um", 1.0, "result"), ("mm", 1e-3, "result"), ("in", 1 / 25400, "result")):
            values = [f"{rng.uniform(0.0, 10.0) * scale:.6g} {unit}" for _ in roll]
            cases.append(_case(f"modification-table-{points}-{unit}", "modifications", expect,
                               _modified("nasa-baseline", "pinion", {"deviation_roll_angle": roll, "deviation": values}),
                               f"a measured table of {points} points in {unit}, 0-10 um", "nasa-baseline"))
        bare = [round(rng.uniform(1.0, 20.0), 1) for _ in roll]  # meant as um, read as inches
        cases.append(_case(f"modification-table-{points}-bare-us", "modifications", "error",
                           _modified("nasa-baseline", "pinion", {"deviation_roll_angle": roll, "deviation": bare}),
                           f"a bare table of {points} points in a US file (inches)", "nasa-baseline", mention=r"half the tooth.*did you mean", core=points == 3))
    metric_roll = ["77 mm", "80 mm", "84 mm"]
    cases.append(_case("modification-table-bare-si", "modifications", "error",
                       _modified("metric-shifted", "pinion", {"deviation_diameter": metric_roll, "deviation": [0, 5, 10]}),
                       "a bare table in an SI file (metres)", "metric-shifted", mention=r"half the tooth.*did you mean", core=True))
    cases.append(_case("modification-table-30-mm", "modifications", "error",
                       _modified("nasa-baseline", "pinion", {"deviation_roll_angle": [14, 20, 25, 29], "deviation": ["0 mm", "30 mm", "0 mm", "0 mm"]}),
                       "a 30 mm table entry", "nasa-baseline", mention=r"half the tooth", core=True))
    sums = [
        ({"tip_relief": "0.6 mm", "tip_relief_start": 20, "slope_error": "0.7 mm"}, "error", "tip relief and slope error, each within half the tip, together not"),
        ({"tip_relief": "30 um", "tip_relief_start": 20, "slope_error": "30 um", "deviation_roll_angle": [12.5, 29], "deviation": ["30 um", "30 um"]},
         "result", "three parts summing to 90 um, within the tip's 1.06 mm"),
        ({"slope_error": 0.05}, "error", "a bare slope error of 0.05 in"),
        ({"tip_relief": "20 um", "tip_relief_start": 24, "root_relief": "15 um", "root_relief_start": 15, "slope_error": "-5 um"}, "result",
         "tip and root relief with a negative slope error"),
    ]
    for i, (table, expect, why) in enumerate(sums):
        cases.append(_case(f"modification-sum-{i}", "modifications", expect, _modified("nasa-baseline", "pinion", table), why, "nasa-baseline",
                           mention=r"half the tooth" if expect == "error" else None, core=True))
    cases.append(_case("modification-zero-length", "modifications", "error",
                       _modified("nasa-baseline", "pinion", {"tip_relief": 0.001, "tip_relief_start_length": 0}), "a relief of zero length",
                       "nasa-baseline", mention=r"length", core=True))
    cases.append(_case("modification-added-beyond-backlash", "modifications", "error",
                       _modified("nasa-baseline", "pinion", {"deviation_roll_angle": [14, 20, 25, 29], "deviation": ["0 um", "-300 um", "0 um", "0 um"]}),
                       "300 um of material added on a 102 um backlash", "nasa-baseline", mention=r"backlash", core=True))
    cases.append(_case("modification-added-within-backlash", "modifications", "result",
                       _modified("nasa-baseline", "gear", {"deviation_roll_angle": [14, 29], "deviation": ["0 um", "-20 um"]}),
                       "20 um of material added on a 102 um backlash", "nasa-baseline"))
    return cases


def damping_cases(rng: random.Random) -> list[FuzzCase]:
    """Issue 25: mesh damping from 0 up.  Below 0.01 a warning must say what the dynamic factors mean; the run must
    end cleanly (a motion that does not settle is said so, never a headline number from an unstable solution)."""
    cases = []
    fast = with_value(bases()["nasa-baseline"], "operation.speed", 3000)  # (at 1000 rpm an undamped run takes 5 s: test_case_inputs)
    for ratio in (0.0, 1e-9, 1e-6, 1e-3, 0.005):
        data = with_value(fast, "damping.mesh_ratio", ratio)
        cases.append(_case(f"damping-mesh-{ratio:g}", "damping", "warn", data, f"mesh damping ratio {ratio:g}", "nasa-baseline",
                           mention=r"lightly damped", core=ratio in (0.0, 1e-6)))
    for ratio in (0.01, 0.03, 0.17):
        data = with_value(fast, "damping.mesh_ratio", ratio)
        cases.append(_case(f"damping-mesh-{ratio:g}", "damping", "result", data, f"mesh damping ratio {ratio:g}", "nasa-baseline"))
    return cases  # (a [sweep] of mesh_damping_ratio from 0 warns too, test_case_inputs; its sweeps take 10 s, past this test's limit)


def limit_cases(rng: random.Random) -> list[FuzzCase]:
    """Issue 25: the smallest documented speeds, and contact ratios near the model's limits (1 and 3)."""
    cases = []
    for speed in (1, 2, 5):
        data = with_value(bases()["nasa-baseline"], "operation.speed", speed)
        cases.append(_case(f"limits-speed-{speed}", "limits", "warn", data, f"{speed} rpm (documented minimum 1 rpm; usual from 10)",
                           "nasa-baseline", mention=r"speed", core=speed == 1))
    nasa = bases()["nasa-baseline"]
    for addendum, dedendum, expect, why in ((1.4, 1.65, "result", "a contact ratio of 2.4"), (1.0, 1.25, "result", "the report's 1.6"),
                                            (0.45, 1.25, "error", "a contact ratio below 1")):
        data = nasa
        for side in ("pinion", "gear"):
            data = with_value(with_value(data, f"{side}.addendum", addendum), f"{side}.dedendum", dedendum)
        cases.append(_case(f"limits-contact-ratio-{addendum}", "limits", expect, data, why, "nasa-baseline",
                           mention=r"contact_ratio" if expect == "error" else None))
    return cases


CLASSES = {
    "deleted": deleted_cases,
    "wrong-type": wrong_type_cases,
    "extreme": extreme_cases,
    "units-malformed": malformed_unit_cases,
    "units-dimension": wrong_dimension_cases,
    "units-good": good_unit_cases,
    "nesting": nesting_cases,
    "huge-size": huge_size_cases,
    "implausible": implausible_cases,
    "si-bare": si_bare_cases,
    "sweep-values": sweep_cases,
    "accuracy": accuracy_cases,
    "truncated": truncated_cases,
    "lone-cr": line_ending_cases,
    "bom": encoding_cases,
    "spur-only": spur_only_cases,
    "published": published_cases,
    "realistic": realistic_cases,
    "paths": path_cases,
    "modifications": modification_cases,
    "damping": damping_cases,
    "limits": limit_cases,
}
"""Generator of each case class (a generator may tag its cases more finely, e.g. "helix" and "internal")."""


def baseline_cases() -> list[FuzzCase]:
    """Each base case unchanged (must run; its warnings are the reference for its mutations)."""
    return [_case(f"baseline-{name}", "baseline", "result", data, f"the {name} case unchanged", None) for name, data in bases().items()]


def corpus(seed: int = 0) -> list[FuzzCase]:
    """Every generated case, for one seed.

    Parameters
    ----------
    seed : int
        Seed of the random choices (which key a malformed unit goes to,
        truncation points, realistic pairs, ...).

    Returns
    -------
    list of FuzzCase
        The base cases first, then each class of :data:`CLASSES`.
    """
    rng = random.Random(seed)
    cases = baseline_cases()
    for make in CLASSES.values():
        cases += make(rng)
    names = Counter(c.name for c in cases)
    duplicates = [n for n, k in names.items() if k > 1]
    if duplicates:
        raise AssertionError(f"duplicate case names: {duplicates[:5]}")
    return cases


def sample(cases: list[FuzzCase], size: int, seed: int = 0, max_results: int | None = None, minimum: int = 3) -> list[FuzzCase]:
    """A seeded, stratified sample of a corpus.

    Keeps the base cases and the core cases (the issue's examples), at
    least ``minimum`` cases of every tag, then fills up to ``size`` at
    random.

    Parameters
    ----------
    cases : list of FuzzCase
        The corpus (:func:`corpus`).
    size : int
        Number of cases wanted (all cases when the corpus is smaller).
    seed : int
        Seed of the draw.
    max_results : int, optional
        Cap on the cases expected to run in full (``expect == "result"``),
        which take the most time.
    minimum : int
        Cases kept of every tag.

    Returns
    -------
    list of FuzzCase
        In corpus order.
    """
    rng = random.Random(seed)
    keep = {c.name for c in cases if c.core or c.tag == "baseline"}
    for tag in dict.fromkeys(c.tag for c in cases):
        members = [c.name for c in cases if c.tag == tag and c.name not in keep]
        keep.update(rng.sample(members, min(minimum, len(members))))
    rest = [c for c in cases if c.name not in keep]
    rng.shuffle(rest)
    results = sum(c.expect == "result" for c in cases if c.name in keep)
    for case in rest:
        if len(keep) >= size:
            break
        if case.expect == "result" and max_results is not None:
            if results >= max_results:
                continue
            results += 1
        keep.add(case.name)
    return [c for c in cases if c.name in keep]


# ---------------------------------------------------------------------------
# Running cases


class _Buffer(io.StringIO):
    """A StringIO that survives close() (gearlib closes stderr on a broken pipe)."""

    def close(self):
        pass


def _prepare(folder: str, index: int, case_bytes: bytes, args: tuple) -> tuple[list[str], str]:
    """Write the case file and any odd paths its arguments name; return the argv and the case path."""
    path = os.path.join(folder, f"case-{index}.toml")
    with open(path, "wb") as stream:
        stream.write(case_bytes)
    names = {"case": path, "dir": folder, "n": str(index), "fifo": os.path.join(folder, f"fifo-{index}"), "loop": os.path.join(folder, f"loop-{index}")}
    if any("{fifo}" in a for a in args) and not os.path.exists(names["fifo"]):
        os.mkfifo(names["fifo"])
    if any("{loop}" in a for a in args) and not os.path.lexists(names["loop"]):
        os.symlink(names["loop"], names["loop"])
    return [a.format(**names) for a in args], path


def run_in_process(folder: str, index: int, case_bytes: bytes, args: tuple) -> Run:
    """Run one case with ``gearlib.cli.main`` in this process, capturing what it prints.

    Parameters
    ----------
    folder : str
        Folder for the case file.
    index : int
        Number of the case (its file is ``case-INDEX.toml``).
    case_bytes : bytes
        The case file.
    args : tuple of str
        Command line (see :attr:`FuzzCase.args`).

    Returns
    -------
    Run
        Not bounded in time: :func:`run_corpus` bounds it from outside.
    """
    from gearlib.cli import main

    argv, path = _prepare(folder, index, case_bytes, args)
    out, err = _Buffer(), _Buffer()
    start = time.perf_counter()
    status, code, error = "done", None, ""
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main(argv)
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else 2
    except BaseException as exc:  # noqa: BLE001 - every escaping exception is a finding
        status = "exception"
        lines = traceback.format_exception(exc)
        error = "".join(lines[-6:])[-3000:]
    seconds = time.perf_counter() - start

    def clean(text: str) -> str:
        return text.replace(path, "{case}").replace(folder, "{dir}")

    return Run(status, code, clean(out.getvalue()), clean(err.getvalue()), clean(error), seconds)


def _warm_up() -> None:
    """Run both presets once, so that lazy imports and first-call costs do not count against a case's time limit."""
    from gearlib.cli import main

    for name in ("metric-shifted", "nasa-baseline"):
        with contextlib.suppress(BaseException), contextlib.redirect_stdout(_Buffer()), contextlib.redirect_stderr(_Buffer()):
            main(["run", name, "--json"])


def _worker(conn, folder: str, memory_limit: int | None) -> None:
    """Worker process: import gearlib, limit memory, then run the cases the parent sends until None."""
    os.environ.setdefault("MPLBACKEND", "Agg")
    for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(name, "1")
    _warm_up()
    if memory_limit:
        import resource

        resource.setrlimit(resource.RLIMIT_AS, (memory_limit, memory_limit))
    os.makedirs(folder, exist_ok=True)
    conn.send("ready")
    while True:
        task = conn.recv()
        if task is None:
            break
        conn.send(run_in_process(folder, *task))


@dataclass
class _Slot:
    """One worker process and the case it is running."""

    process: multiprocessing.Process
    conn: object
    ready: bool = False
    dead: bool = False
    index: int | None = None
    started: float = 0.0
    cpu_started: float = 0.0


WALL_LIMIT_FACTOR = 4.0
"""A case may take this many times the time limit in wall time (the limit itself is CPU time)."""


def _cpu_seconds(process) -> float:
    """User and system CPU time the process has used so far [s] (0 where it cannot be read: the wall backstop holds)."""
    try:
        import psutil

        times = psutil.Process(process.pid).cpu_times()
        return times.user + times.system
    except Exception:  # no psutil, or the process has ended
        return 0.0


class _Pool:
    """Worker processes that run cases in-process, each case bounded in time from outside.

    A worker over the time limit is killed (by its own process handle) and
    replaced; so is a worker that dies.
    """

    def __init__(self, workers: int, time_limit: float, memory_limit: int | None):
        self.time_limit, self.memory_limit = time_limit, memory_limit
        self.context = multiprocessing.get_context("spawn")
        self.root = tempfile.mkdtemp(prefix="gearlib-fuzz-")
        self.slots = [self._start() for _ in range(workers)]
        self.failed_starts = 0

    def _start(self) -> _Slot:
        parent, child = self.context.Pipe()
        folder = os.path.join(self.root, f"w{time.monotonic_ns()}")
        process = self.context.Process(target=_worker, args=(child, folder, self.memory_limit), daemon=True)
        process.start()
        child.close()
        return _Slot(process, parent)

    @staticmethod
    def _stop(slot: _Slot) -> None:
        if slot.process.is_alive():
            slot.process.kill()
        slot.process.join(5)
        slot.conn.close()

    def close(self) -> None:
        """Stop every worker and remove the case files."""
        for slot in self.slots:
            with contextlib.suppress(OSError, ValueError):
                slot.conn.send(None)
            slot.process.join(2)
            self._stop(slot)
        shutil.rmtree(self.root, ignore_errors=True)

    def run(self, cases: list[FuzzCase], progress=None, budget: float | None = None) -> list[Run]:
        """Run every case; see :func:`run_cases`."""
        results: list[Run | None] = [None] * len(cases)
        pending = list(range(len(cases)))[::-1]
        done, start = 0, time.monotonic()
        while done < len(cases):
            if budget is not None and pending and time.monotonic() - start > budget:
                for index in pending:
                    results[index] = Run("not run", error=f"not started: the corpus took over its budget of {budget:g} s")
                done += len(pending)
                pending = []
                continue
            for slot in self.slots:
                if slot.ready and slot.index is None and pending:
                    slot.index, slot.started = pending.pop(), time.monotonic()
                    slot.cpu_started = _cpu_seconds(slot.process)
                    case = cases[slot.index]
                    slot.conn.send((slot.index, case.content, case.args))
            readable = multiprocessing.connection.wait([s.conn for s in self.slots], timeout=self._wait())
            for slot in self.slots:
                finished = self._poll(slot, slot.conn in readable)
                if finished:
                    index, run = finished
                    results[index] = run
                    done += 1
                    if progress:
                        progress(done, len(cases))
            self._replace_dead()
        return results

    def _wait(self) -> float:
        """Seconds until the next look at the running cases: at most 0.25 s while one runs (its CPU time is read then), else 1 s."""
        running = any(s.index is not None for s in self.slots)
        return 0.25 if running else 1.0

    def _poll(self, slot: _Slot, readable: bool) -> tuple[int, Run] | None:
        """The (index, run) a worker finished, if any; marks it ready or dead."""
        elapsed = time.monotonic() - slot.started
        if readable:
            try:
                message = slot.conn.recv()
            except (EOFError, OSError):
                message = None
            if message == "ready":
                slot.ready, self.failed_starts = True, 0
                return None
            if message is not None and slot.index is not None:
                index, slot.index = slot.index, None
                return index, message
            slot.dead = True
        elif slot.index is not None and (elapsed > WALL_LIMIT_FACTOR * self.time_limit
                                         or _cpu_seconds(slot.process) - slot.cpu_started > self.time_limit):
            slot.dead = True
            index, slot.index = slot.index, None
            return index, Run("hang", error=f"over the time limit of {self.time_limit:g} s", seconds=elapsed)
        elif not slot.process.is_alive():
            slot.dead = True
        if slot.dead and slot.index is not None:
            slot.process.join(1)
            index, slot.index = slot.index, None
            return index, Run("crash", error=f"worker died (exit code {slot.process.exitcode})", seconds=elapsed)
        return None

    def _replace_dead(self) -> None:
        for i, slot in enumerate(self.slots):
            if slot.dead:
                if not slot.ready:
                    self.failed_starts += 1
                    if self.failed_starts > 3:
                        raise RuntimeError(f"fuzz worker failed to start (exit code {slot.process.exitcode})")
                self._stop(slot)
                self.slots[i] = self._start()


def run_cases(cases: list[FuzzCase], workers: int | None = None, time_limit: float = DEFAULT_TIME_LIMIT,
              memory_limit: int | None = DEFAULT_MEMORY_LIMIT, progress=None, budget: float | None = None) -> list[Run]:
    """Run cases in worker processes, each case bounded by ``time_limit``.

    Parameters
    ----------
    cases : list of FuzzCase
        The cases.
    workers : int, optional
        Worker processes (default: the CPU count, at most 4).
    time_limit : float
        Seconds a case may take; over it, its worker is killed and the
        case is a "hang". [s]
    memory_limit : int or None
        Address-space limit of each worker. [bytes]
    progress : callable, optional
        Called as ``progress(done, total)`` after each case.
    budget : float, optional
        Seconds for the whole run: cases not started by then are "not run"
        (so that a gearlib that hangs everywhere cannot stall a test suite). [s]

    Returns
    -------
    list of Run
        One per case, in order.
    """
    workers = workers or max(1, min(4, os.cpu_count() or 1))
    pool = _Pool(max(1, min(workers, len(cases))), time_limit, memory_limit)
    try:
        return pool.run(cases, progress, budget)
    finally:
        pool.close()


# ---------------------------------------------------------------------------
# Grading


def _no_constants(name: str):
    raise ValueError(f"{name} in the JSON")


def _non_finite(value, path: str = "") -> str | None:
    """Path of the first non-finite number in parsed JSON, or None."""
    if isinstance(value, float) and not math.isfinite(value):
        return path or "<top>"
    if isinstance(value, dict):
        items = value.items()
    elif isinstance(value, list):
        items = enumerate(value)
    else:
        return None
    for key, item in items:
        found = _non_finite(item, f"{path}.{key}" if path else str(key))
        if found:
            return found
    return None


def normalize_warning(line: str) -> str:
    """A warning line with its numbers replaced by ``#`` (to compare warnings of a base and its mutations)."""
    return re.sub(r"[-+]?\d[\d.]*(e[-+]?\d+)?", "#", line.strip())


def warning_lines(stderr: str) -> list[str]:
    """The ``gearlib: warning:`` lines of stderr."""
    return [line for line in stderr.splitlines() if line.startswith("gearlib: warning:")]


def _first_line(text: str) -> str:
    lines = [line for line in text.strip().splitlines() if line.strip()]
    return lines[-1].strip()[:200] if lines else ""


def classify(case: FuzzCase, run: Run, base_warnings: frozenset = frozenset()) -> Outcome:
    """Grade one run of a case.

    Parameters
    ----------
    case : FuzzCase
        The case (its ``expect``, ``mention`` and ``checks``).
    run : Run
        What it printed.
    base_warnings : frozenset of str
        Normalized warnings (:func:`normalize_warning`) of the case's base:
        they do not count as warnings about the mutation.

    Returns
    -------
    Outcome
    """
    def outcome(kind: str, message: str) -> Outcome:
        return Outcome(case, kind, message[:300], run.seconds)

    if run.status in ("hang", "crash", "not run"):
        return outcome(run.status, run.error)
    if run.status == "exception" or "Traceback (most recent call last)" in run.stderr:
        return outcome("traceback", _first_line(run.error or run.stderr))
    warnings = warning_lines(run.stderr)
    other = [line for line in run.stderr.splitlines() if line.strip() and not line.startswith("gearlib: warning:")]
    if run.exit_code != 0:
        return _grade_error(case, run, other, outcome)
    if other:
        return outcome("messy output", f"exit code 0 but stderr says: {other[0][:200]}")
    if case.json_output:
        problem = _json_problem(case, run.stdout)
        if problem:
            return outcome(*problem)
    new = [w for w in warnings if normalize_warning(w) not in base_warnings]
    if case.expect == "error":
        return outcome("warned, not refused", new[0]) if new else outcome("silent", "ran without an error")
    if case.expect == "warn" and not new:
        seen = f" (only the base case's warnings: {warnings[0][:120]})" if warnings else ""
        return outcome("silent", "ran without a warning" + seen)
    if case.expect == "warn" and case.mention:
        matching = [w for w in new if re.search(case.mention, w, re.I)]
        if not matching:
            return outcome("vague warning", f"no warning matches /{case.mention}/: {new[0]}")
        new = matching
    if warnings:
        return outcome("warned result", (new or warnings)[0])
    return outcome("clean result", "")


def _grade_error(case: FuzzCase, run: Run, other: list[str], outcome) -> Outcome:
    """Grade a run that exited non-zero."""
    if len(other) != 1 or not other[0].startswith("gearlib: "):
        shown = " | ".join(other[:3]) if other else "(nothing on stderr)"
        return outcome("messy error", f"exit code {run.exit_code}: {shown[:250]}")
    line = other[0]
    if INTERNAL_ERROR.search(line):
        return outcome("internal error", line)
    if len(line) > LONG_ERROR or re.search(r"\d{60}", line):
        return outcome("long error", f"{len(line)} characters: {line[:150]}…")
    if case.expect == "result":
        return outcome("refused good case", line)
    if case.mention and not re.search(case.mention, line, re.I):
        return outcome("vague error", f"does not match /{case.mention}/: {line}")
    return outcome("clean error", line)


def _json_problem(case: FuzzCase, stdout: str) -> tuple[str, str] | None:
    """(kind, message) when the JSON output is invalid, non-finite or fails a check; else None."""
    try:
        data = json.loads(stdout, parse_constant=_no_constants)
    except ValueError as exc:
        if "in the JSON" in str(exc):
            return "non-finite", str(exc)
        return "messy output", f"stdout is not JSON: {exc}"
    where = _non_finite(data)
    if where:
        return "non-finite", f"non-finite number at {where}"
    for path, expected, rel in case.checks:
        try:
            value = get_path(data, path)
        except (KeyError, TypeError):
            return "wrong value", f"no {path} in the JSON"
        if not isinstance(value, (int, float)) or not math.isclose(value, expected, rel_tol=rel):
            return "wrong value", f"{path} = {value!r}, expected {expected:g}"
    return None


def run_corpus(cases: list[FuzzCase], workers: int | None = None, time_limit: float = DEFAULT_TIME_LIMIT,
               memory_limit: int | None = DEFAULT_MEMORY_LIMIT, progress=None, budget: float | None = None) -> list[Outcome]:
    """Run and grade cases; the base cases they refer to are run too (for their warnings).

    Parameters
    ----------
    cases : list of FuzzCase
        The cases (from :func:`corpus` or :func:`sample`).
    workers, time_limit, memory_limit, progress, budget
        See :func:`run_cases`.

    Returns
    -------
    list of Outcome
        One per case, in order (base cases added to the front when missing).
    """
    present = {c.name for c in cases}
    needed = {c.base for c in cases if c.base}
    cases = [b for b in baseline_cases() if b.name not in present and b.name.removeprefix("baseline-") in needed] + list(cases)
    runs = run_cases(cases, workers, time_limit, memory_limit, progress, budget)
    base_warnings = {}
    for case, run in zip(cases, runs):
        if case.tag == "baseline":
            base_warnings[case.name.removeprefix("baseline-")] = frozenset(map(normalize_warning, warning_lines(run.stderr)))
    for name in ("nasa-baseline", "metric-shifted"):  # truncated, lone-CR and encoding cases name the presets
        base_warnings.setdefault(name, frozenset())
    return [classify(case, run, base_warnings.get(case.base, frozenset())) for case, run in zip(cases, runs)]


# ---------------------------------------------------------------------------
# Reports


def count_table(outcomes: list[Outcome]) -> str:
    """A text table of outcome counts by case class (rows) and outcome kind (columns)."""
    kinds = [k for k in OUTCOME_KINDS if any(o.kind == k for o in outcomes)]
    tags = list(dict.fromkeys(o.case.tag for o in outcomes))
    width = max([len(t) for t in tags] + [5])
    header = f"{'class':{width}s} " + " ".join(f"{k:>{max(len(k), 5)}s}" for k in kinds) + "  total"
    lines = [header, "-" * len(header)]
    for tag in [*tags, "total"]:
        group = [o for o in outcomes if tag == "total" or o.case.tag == tag]
        counts = Counter(o.kind for o in group)
        lines.append(f"{tag:{width}s} " + " ".join(f"{counts.get(k, 0) or '.':>{max(len(k), 5)}}" for k in kinds) + f"  {len(group):5d}")
    return "\n".join(lines)


def failure_lines(outcomes: list[Outcome], limit: int | None = None) -> list[str]:
    """One line per failing outcome: kind, class, the mutation and the message."""
    failing = [o for o in outcomes if not o.ok]
    lines = [f"{o.kind:20s} {o.case.tag:16s} {o.case.name}: {o.case.detail}\n{'':22s}-> {o.message}" for o in failing]
    return lines[:limit] if limit else lines
