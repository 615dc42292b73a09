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
"""

from __future__ import annotations

from dataclasses import dataclass

import pint

ureg = pint.UnitRegistry()
ureg.define("rpm = revolution / minute")

UNIT_SYSTEMS = ("US", "SI")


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
        return ureg(self.si_unit).dimensionality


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


def to_si(value, quantity: Quantity, unit_system: str) -> float:
    """Convert a case-file value to the quantity's core unit.

    Parameters
    ----------
    value : float, int or str
        A bare number (read in ``unit_system``) or a string with a unit.
    quantity : Quantity
        What the value should be.
    unit_system : {"US", "SI"}
        Meaning of bare numbers.

    Returns
    -------
    float
        The value in ``quantity.si_unit`` (rpm for speeds, which the core
        takes in rpm at its edges).

    Raises
    ------
    UnitError
        If the string does not parse, or its dimension is not the
        quantity's.
    """
    if isinstance(value, bool):
        raise UnitError(f"expected a number or a string with a unit; got {value!r}")
    if isinstance(value, (int, float)):
        parsed = ureg.Quantity(float(value), quantity.bare_unit[unit_system])
    elif isinstance(value, str):
        try:
            parsed = ureg.Quantity(value)
        except (pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError, ValueError, AttributeError, TypeError) as exc:
            raise UnitError(f"cannot read {value!r} as a {quantity.name}: {exc}") from None
        if not isinstance(parsed, ureg.Quantity):  # a number written as a string
            parsed = ureg.Quantity(float(parsed), quantity.bare_unit[unit_system])
        elif parsed.unitless:
            parsed = ureg.Quantity(parsed.magnitude, quantity.bare_unit[unit_system])
        elif quantity is DIMENSIONLESS:
            raise UnitError(f"expected a plain number; got {value!r}")
    else:
        raise UnitError(f"expected a number or a string with a unit; got {value!r}")
    if parsed.dimensionality != quantity.dimensionality:
        raise UnitError(
            f"expected a {quantity.name}; got {value!r}, and {parsed.units:~} is not a unit of {quantity.name}"
        )
    result = float(parsed.to(quantity.si_unit).magnitude)
    if result != result or result in (float("inf"), float("-inf")):
        raise UnitError(f"expected a finite {quantity.name}; got {value!r}")
    return result
