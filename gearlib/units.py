"""Units at the edges: parse case-file values into SI with pint.

The numerical core of gearlib is SI (m, N, kg, s, Pa, rad).  Case files
and widgets may use the report's inch-pound-second units.  A case file
value is either a bare number, read in the file's unit system, or a string
with its unit (``"25.4 mm"``, ``"20 deg"``), which pint parses.

Unit systems for bare numbers
-----------------------------
==================  ======================  =====================
quantity            ``units = "US"``        ``units = "SI"``
==================  ======================  =====================
length              in                      m
force               lbf                     N
torque              lbf in                  N m
torsional stiff.    lbf in/rad              N m/rad
viscosity           reyn (lbf s/in^2)       Pa s
press.-visc. coef.  1/psi                   1/Pa
stress, modulus     psi                     Pa
density             lb/in^3                 kg/m^3
mass inertia        lbf in s^2              kg m^2
speed of rotation   rpm                     rpm
angle               deg                     deg
module              mm                      mm
diametral pitch     1/in                    1/in
==================  ======================  =====================

Angles, module and diametral pitch keep their customary units in both
systems: nobody writes a 3 m module or a 0.349 rad pressure angle.

Strings with a unit
-------------------
A string is a number followed by a unit, and nothing else: ``"25.4 mm"``,
``"30e6 psi"``, ``"0.02947 lbf*in*s**2"``, ``"2e-8 1/Pa"``.  The unit is a
product of unit names (pint's, with SI prefixes), each with an optional
whole exponent (``**2`` or ``^2``, at most 4 in size), joined by ``*``,
``/`` or a space; a leading ``1/`` is allowed.  Nothing in the string is
ever evaluated: no parentheses, no arithmetic, no expressions.  A unit of
the wrong dimension is an error, and so is a unit with no number
(``"mm"``).

Rotational speeds in a frequency unit mean revolutions: ``"16.6667 Hz"``,
``"16.6667 rev/s"`` and ``"16.6667 rps"`` are all 1000 rpm, and
``"104.72 rad/s"`` is 1000 rpm too.  (pint alone would read Hz as radians
per second, 2 pi times too slow.)

pint at first need
------------------
Importing pint and building its registry takes about 0.4 s, most of a
``gearlib run``'s start.  A value in a bare unit of its quantity, or in one of
the few units of :data:`COMMON_FACTORS` (``"16 microinch"``, ``"210 GPa"``),
is converted with the factor pint gives for it, so it reads to the same float,
bit for bit, without pint; any other unit, and every error message about a
unit, goes through pint (:func:`unit_registry`, built at its first use).
``gearlib.units.ureg`` is that registry too.
"""

from __future__ import annotations

import decimal
import functools
import math
import numbers
import re
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import pint

UNIT_SYSTEMS = ("US", "SI")


@functools.cache
def unit_registry() -> pint.UnitRegistry:
    """pint's unit registry with gearlib's ``rpm``, ``rev`` and ``rps``, built at its first use.

    The module attribute ``ureg`` is this registry (:pep:`562`): importing
    :mod:`gearlib.units` does not import pint.
    """
    import pint

    registry = pint.UnitRegistry()
    registry.define("rpm = revolution / minute")
    registry.define("rev = revolution")
    registry.define("rps = revolution / second")
    return registry


def __getattr__(name: str):
    if name == "ureg":
        return unit_registry()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


COMMON_FACTORS: dict[tuple[str, str], float] = {
    # bare units of the quantities below, in both unit systems
    ("", ""): 1.0,
    ("1/Pa", "1/Pa"): 1.0,
    ("1/psi", "1/Pa"): 0.0001450377377302092,
    ("1/in", "1/in"): 1.0,
    ("N", "N"): 1.0,
    ("lbf", "N"): 4.4482216152605005,
    ("N*m", "N*m"): 1.0,
    ("lbf*in", "N*m"): 0.11298482902761671,
    ("N*m/rad", "N*m/rad"): 1.0,
    ("lbf*in/rad", "N*m/rad"): 0.11298482902761671,
    ("N/m", "N/m"): 1.0,
    ("lbf/in", "N/m"): 175.12683524647645,
    ("Pa", "Pa"): 1.0,
    ("psi", "Pa"): 6894.7572931683635,
    ("Pa*s", "Pa*s"): 1.0,
    ("reyn", "Pa*s"): 6894.7572931683635,
    ("kg*m**2", "kg*m**2"): 1.0,
    ("lbf*in*s**2", "kg*m**2"): 0.11298482902761671,
    ("kg/m**3", "kg/m**3"): 1.0,
    ("lb/in**3", "kg/m**3"): 27679.90471020313,
    ("in", "m"): 0.0254,
    ("m", "m"): 1.0,
    ("mm", "m"): 0.001,
    ("deg", "rad"): 0.017453292519943295,
    ("rpm", "rpm"): 1.0,
    # single unit names case files often write
    ("um", "m"): 1e-06,
    ("µm", "m"): 1e-06,
    ("microinch", "m"): 2.5399999999999996e-08,
    ("thou", "m"): 2.5399999999999997e-05,
    ("MPa", "Pa"): 1000000.0,
    ("GPa", "Pa"): 1000000000.0,
    ("ksi", "Pa"): 6894757.293168363,
}
"""(unit as written, core unit) -> the factor pint converts it with. [core unit per unit]

pint converts a value of a multiplicative unit as ``value * factor``, with
one factor for each pair of units; these are pint's own factors, written out
so that a case file in these units reads without pint, to the same float bit
for bit (``tests/test_units.py`` checks each against pint, both as a bare
unit and as written in a string).  Any other spelling (``"lbf in"``,
``"inch"``) goes through pint.
"""


@dataclass(frozen=True)
class Quantity:
    """A kind of physical quantity a case-file key holds.

    Parameters
    ----------
    name : str
        Human name used in messages (``"length"``).
    si_unit : str
        The unit gearlib's core uses for it.
    bare_unit : dict
        Unit of a bare number for each unit system.
    """

    name: str
    si_unit: str
    bare_unit: dict

    @property
    def dimensionality(self):
        """pint dimensionality of the quantity."""
        return unit_registry()(self.si_unit).dimensionality


def _same(unit: str) -> dict:
    return {"US": unit, "SI": unit}


LENGTH = Quantity("length", "m", {"US": "in", "SI": "m"})
FORCE = Quantity("force", "N", {"US": "lbf", "SI": "N"})
TORQUE = Quantity("torque", "N*m", {"US": "lbf*in", "SI": "N*m"})
TORSIONAL_STIFFNESS = Quantity("torsional stiffness", "N*m/rad", {"US": "lbf*in/rad", "SI": "N*m/rad"})
LINEAR_STIFFNESS = Quantity("stiffness (force/length)", "N/m", {"US": "lbf/in", "SI": "N/m"})
VISCOSITY = Quantity("dynamic viscosity", "Pa*s", {"US": "reyn", "SI": "Pa*s"})
PRESSURE_VISCOSITY = Quantity("pressure-viscosity coefficient (1/pressure)", "1/Pa", {"US": "1/psi", "SI": "1/Pa"})
PRESSURE = Quantity("pressure", "Pa", {"US": "psi", "SI": "Pa"})
DENSITY = Quantity("density", "kg/m**3", {"US": "lb/in**3", "SI": "kg/m**3"})
MASS_INERTIA = Quantity("mass moment of inertia", "kg*m**2", {"US": "lbf*in*s**2", "SI": "kg*m**2"})
SPEED = Quantity("rotational speed", "rpm", _same("rpm"))
ANGLE = Quantity("angle", "rad", _same("deg"))
MODULE = Quantity("module (length)", "m", _same("mm"))
DIAMETRAL_PITCH = Quantity("diametral pitch (1/length)", "1/in", _same("1/in"))
DIMENSIONLESS = Quantity("dimensionless number", "", _same(""))


class UnitError(ValueError):
    """A value has the wrong dimension or cannot be parsed."""


EXCERPT_LENGTH = 40
"""Longest excerpt of an offending value that an error message quotes. [characters]"""

MAX_UNIT_EXPONENT = 4
"""Largest exponent a unit name may carry in a case-file string (``m**4``). [-]"""

_NUMBER = r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?"
_VALUE_PATTERN = re.compile(rf"\s*(?P<number>{_NUMBER})(?P<unit>.*?)\s*", re.DOTALL)
_UNIT_NAME = r"[^\W\d_][^\W_]*(?:_[^\W_]+)*"  # letters (µ, ° and Ω included), digits inside, no leading _
_FACTOR_PATTERN = re.compile(rf"(?P<name>{_UNIT_NAME}|°)(?:\s*(?:\*\*|\^)\s*(?P<power>[+-]?\d+))?")
_OPERATOR_PATTERN = re.compile(r"\s*([*/·])\s*|\s+")


def excerpt(value, limit: int = EXCERPT_LENGTH) -> str:
    """A short, printable text of an offending value for an error message.

    Numbers are shown with four significant digits; other values by their
    ``repr``, cut to ``limit`` characters with an ellipsis.
    """
    if is_real_number(value):
        try:
            return f"{float(value):.4g}"
        except (OverflowError, ValueError):
            pass
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _article(noun: str) -> str:
    """"an" before a vowel sound ("an angle"), "a" otherwise."""
    return "an" if noun[:1].lower() in "aeio" else "a"


def is_real_number(value) -> bool:
    """Whether ``value`` is a real number (int, float, numpy scalar, Fraction, Decimal), not a bool."""
    if isinstance(value, (bool, np.bool_)):
        return False
    return isinstance(value, (numbers.Real, decimal.Decimal))


def parse_unit(text: str) -> pint.Unit:
    """Parse a unit written as names, exponents, ``*``, ``/`` and spaces; evaluate nothing.

    Parameters
    ----------
    text : str
        The unit part of a case-file string, e.g. ``"lbf*in/rad"``, ``"1/psi"``.

    Returns
    -------
    pint.Unit

    Raises
    ------
    UnitError
        If the text is not of that form, or names a unit pint does not know.
    """
    ureg = unit_registry()
    rest = text.strip()
    unit = ureg.dimensionless
    divide = False
    if re.match(r"1\s*/", rest):  # "1/in", "1 / psi"
        rest = rest[rest.index("/") + 1 :].lstrip()
        divide = True
    if not rest:
        raise UnitError("no unit name")
    while True:
        match = _FACTOR_PATTERN.match(rest)
        if match is None:
            raise UnitError(f"{excerpt(rest)} is not a unit name")
        name, power = match.group("name"), int(match.group("power") or 1)
        if not (name == "°" or name[0].isalpha() and all(c.isalpha() or c.isdigit() or c == "_" for c in name)):
            raise UnitError(f"{excerpt(name)} is not a unit name")
        if abs(power) > MAX_UNIT_EXPONENT:
            raise UnitError(f"exponent {power} of {name!r} is outside -{MAX_UNIT_EXPONENT}..{MAX_UNIT_EXPONENT}")
        try:
            factor = ureg.parse_units(name) ** power
        except Exception:  # noqa: BLE001 - pint's tokenizer can fail in many ways on odd names ("¼" asserts)
            raise UnitError(f"{excerpt(name)} is not a unit gearlib knows") from None
        unit = unit / factor if divide else unit * factor
        rest = rest[match.end() :]
        if not rest:
            return unit
        operator = _OPERATOR_PATTERN.match(rest)
        if operator is None or operator.end() == len(rest):
            raise UnitError(f"unexpected {excerpt(rest)} after the unit {name!r}")
        divide = operator.group(1) == "/"
        rest = rest[operator.end() :]


@dataclass(frozen=True)
class ParsedValue:
    """A case-file value read into SI.

    Parameters
    ----------
    si : float
        The value in the quantity's core unit.
    unit : str or None
        The unit as written, when the value was a string with a unit;
        None for a bare number (read in the file's unit system).
    """

    si: float
    unit: str | None = None


def _is_rotation(unit: pint.Unit) -> bool:
    """Whether a unit of 1/time carries an angle (rad/s, rpm) rather than being a bare frequency (Hz, 1/s)."""
    root_units = dict(unit_registry().Quantity(1.0, unit).to_root_units().unit_items())
    return "radian" in root_units


def parse_value(value, quantity: Quantity, unit_system: str) -> ParsedValue:
    """Read a case-file value into the quantity's core unit.

    Parameters
    ----------
    value : real number or str
        A bare number (read in ``unit_system``) or a string with a number
        and a unit (see the module notes for the form).
    quantity : Quantity
        What the value should be.
    unit_system : {"US", "SI"}
        Meaning of bare numbers.

    Returns
    -------
    ParsedValue
        The value in ``quantity.si_unit`` (rpm for speeds), and the unit as
        written.

    Raises
    ------
    UnitError
        If the value is not a real number or a number with a unit, its
        unit is of another dimension, or the value is not finite.
    """
    written = None
    if is_real_number(value):
        magnitude, unit_text = _finite_float(value, quantity), quantity.bare_unit[unit_system]
    elif isinstance(value, str):
        match = _VALUE_PATTERN.fullmatch(value)
        if match is None:
            raise UnitError(
                f"cannot read {excerpt(value)} as a {quantity.name}: write a number and a unit, such as "
                f"{_example(quantity, unit_system)!r}"
            )
        magnitude = _finite_float(match.group("number"), quantity, value)
        unit_text = match.group("unit").strip()
        if not unit_text:
            unit_text = quantity.bare_unit[unit_system]
        elif quantity is DIMENSIONLESS:
            raise UnitError(f"expected a plain number; got {excerpt(value)}")
        else:
            written = unit_text
    else:
        raise UnitError(f"expected a number or a string with a unit; got {excerpt(value)}")
    factor = COMMON_FACTORS.get((unit_text, quantity.si_unit))
    si = magnitude * factor if factor is not None else _si_by_pint(magnitude, unit_text, written is not None, value, quantity)
    if not math.isfinite(si):
        raise UnitError(f"expected a finite {quantity.name}; got {excerpt(value)}, which is out of range in SI")
    if si == 0 and magnitude != 0:
        raise UnitError(f"{excerpt(value)} is too small to be a {quantity.name} (it underflows to 0 in SI)")
    return ParsedValue(si, written)


def _si_by_pint(magnitude: float, unit_text: str, written: bool, value, quantity: Quantity) -> float:
    """``magnitude`` of the unit ``unit_text`` in the quantity's core unit, by pint: a unit as written (``written``)
    is parsed by :func:`parse_unit`, a bare unit by pint."""
    ureg = unit_registry()
    if not written:
        unit = ureg.parse_units(unit_text)
    else:
        try:
            unit = parse_unit(unit_text)
        except UnitError as exc:
            raise UnitError(f"cannot read {excerpt(value)} as a {quantity.name}: {exc}") from None
        if quantity is SPEED and unit.dimensionality == ureg.Hz.dimensionality and not _is_rotation(unit):
            unit = unit * ureg.revolution  # a frequency of rotation: revolutions per unit time
    if unit.dimensionality != quantity.dimensionality:
        raise UnitError(
            f"expected {_article(quantity.name)} {quantity.name}; got {excerpt(value)}, and {f'{unit:~}' or 'dimensionless'} is not a unit of {quantity.name}"
        )
    return float(ureg.Quantity(magnitude, unit).to(quantity.si_unit).magnitude)


def to_si(value, quantity: Quantity, unit_system: str) -> float:
    """Convert a case-file value to the quantity's core unit (:func:`parse_value`'s ``si``). [SI; rpm for speeds]"""
    return parse_value(value, quantity, unit_system).si


def _finite_float(number, quantity: Quantity, written=None) -> float:
    try:
        result = float(number)
    except (OverflowError, ValueError, decimal.InvalidOperation):
        result = math.nan
    if not math.isfinite(result):
        raise UnitError(f"expected a finite {quantity.name}; got {excerpt(number if written is None else written)}")
    if result == 0 and isinstance(number, str) and re.search(r"[1-9]", number.split("e")[0].split("E")[0]):
        raise UnitError(f"{excerpt(written or number)} is too small to be a {quantity.name} (it underflows to 0)")
    return result


def _example(quantity: Quantity, unit_system: str) -> str:
    unit = quantity.bare_unit[unit_system]
    return f"25 {unit}" if unit else "25"
