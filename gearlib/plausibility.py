"""Plausible ranges of a gear system's inputs: hard limits and typical ranges.

A case file can hold any number; a gear cannot.  Each input key has a
:class:`Range`: outside its hard limits a value describes nothing that can
be built (or would overflow the model's arithmetic), and is an error;
outside its typical range it is possible but unusual, and gets one warning
line.  Some limits are relative to the gear (face width to module, inertia
to the body's disc inertia, backlash to module), and some are derived
(pitch-line velocity, contact stress): :func:`check_pair_operation` checks
those.

The limits are generous on purpose: they refuse what no gear has (a face
width of 1e300 m, a Young's modulus of 1 Pa, 1e15 teeth), not what is rare.

Sources of the typical ranges
-----------------------------
- Face width: spur gears are usually 6-16 modules wide (AGMA 2001-D04 and
  Shigley's Mechanical Engineering Design, 9th ed., §14-5, ``3p < F < 5p``
  ``~ 9.4-15.7 m``); 40 modules is far past that.
- Backlash: AGMA 2002 and ISO/TR 10064-2 minimum backlashes are a few
  hundredths of a module; 0.1 module is very loose.
- Contact stress: ISO 6336-5 allowable contact stresses reach about
  1.5-1.65 GPa for case-carburized steel; above 2 GPa no steel gear runs
  long, and above 6 GPa the stress is beyond the elastic limit of any steel
  (first yield of the hardest bearing steels near p0 = 4-5 GPa).
- Pitch-line velocity: industrial spur gears run below about 25 m/s and
  high-speed aerospace and turbine gears up to about 100-150 m/s
  (AGMA 2001-D04 Figure 8 stops at 50 m/s for Qv 11); 300 m/s is near the
  speed of sound and past what a steel rim survives.
- Materials: polymers (E about 1-5 GPa, rho about 1000-1500 kg/m^3) to
  tungsten carbide (E about 600 GPa, rho about 15000 kg/m^3).
- Root fillet radius: the basic racks of ISO 53 and AGMA 201.02 give
  0.25-0.38 module (0.3 for ISO 53 profile A); full-round fillets reach about
  0.5 module.  A radius of a thousandth of a module is a sharp corner no
  generating tool has.
- Roughness: superfinished gears reach Ra 0.05 um, hobbed and shaped gears
  Ra 3-6 um (ISO 1328 and AGMA 2000 surface-texture notes).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass


__all__ = [
    "PlausibilityError",
    "PlausibilityWarning",
    "Range",
    "KEY_RANGES",
    "SIZE_LIMITS",
    "check_value",
    "check_pair_operation",
]


class PlausibilityWarning(UserWarning):
    """An input is possible but outside the range gears usually have."""


class PlausibilityError(ValueError):
    """An input is outside the range any gear can have.

    Parameters
    ----------
    detail : str
        The rule and the value (``"must be > 0; got -1 N"``).
    location : str
        Where the value comes from (``"[pinion] face_width"``).
    """

    def __init__(self, detail: str, location: str = ""):
        self.detail, self.location = detail, location
        super().__init__(f"{location}: {detail}" if location else detail)


@dataclass(frozen=True)
class Range:
    """Hard limits and typical range of one input, in SI.

    Parameters
    ----------
    what : str
        What the value is, for messages ("face width").
    low, high : float
        Hard limits: outside them the value is an error. [SI]
    typical_low, typical_high : float
        Typical range: outside it (and within the hard limits) a warning.
        [SI]
    unit : str
        Unit for messages. [-]
    scale : float
        SI value of one ``unit``. [SI/unit]
    rule : str
        The hard rule as messages state it, where the limits alone would
        not say it well (``"within [0, 1)"``).
    below_typical : str
        What a value below the typical range means, said in its message
        (where no other hint is given).
    """

    what: str
    low: float
    typical_low: float
    typical_high: float
    high: float
    unit: str
    scale: float = 1.0
    rule: str = ""
    below_typical: str = ""

    def show(self, value: float, apart_from: float | None = None) -> str:
        """``value`` [SI] in the range's unit, four significant digits; more where it would otherwise print as
        ``apart_from`` (a limit it breaks: "at most 300 m/s; got 300.0001 m/s", not "got 300 m/s")."""
        return f"{shown_apart(value / self.scale, None if apart_from is None else apart_from / self.scale)} {self.unit}".rstrip()

    def hard_text(self) -> str:
        return f"{self.show(self.low)} to {self.show(self.high)}"

    def typical_text(self) -> str:
        return f"{self.show(self.typical_low)} to {self.show(self.typical_high)}"


GPA, MM, UM = 1e9, 1e-3, 1e-6

KEY_RANGES: dict[str, Range] = {
    # No lower limit here: SpurGear's own check (at least 5; it says that internal gears,
    # given negative teeth by some programs, are not modelled) gives the message.
    "teeth": Range("number of teeth", -math.inf, -math.inf, 400, 2000, ""),
    "module": Range("module", 0.05 * MM, 0.3 * MM, 50 * MM, 100 * MM, "mm", MM),
    "face_width": Range("face width", 0.1 * MM, 1 * MM, 1.0, 3.0, "mm", MM),
    "youngs_modulus": Range("Young's modulus", 0.1 * GPA, 40 * GPA, 450 * GPA, 1200 * GPA, "GPa", GPA),
    "density": Range("density", 500.0, 1000.0, 20000.0, 25000.0, "kg/m^3"),
    "addendum": Range("addendum coefficient", 0.05, 0.7, 1.5, 3.0, ""),
    "dedendum": Range("dedendum coefficient", 0.05, 0.9, 1.7, 3.0, ""),
    "mesh_stiffness": Range("mesh stiffness", 1e5, 1e7, 2e10, 1e12, "N/m"),
    "motor_inertia": Range("motor inertia", 1e-9, 1e-7, 1e4, 1e6, "kg m^2"),
    "load_inertia": Range("load inertia", 1e-9, 1e-7, 1e4, 1e6, "kg m^2"),
    "viscosity": Range("viscosity", 1e-5, 1e-3, 2.0, 1e3, "Pa s"),
    "pressure_viscosity": Range("pressure-viscosity coefficient", 1e-10, 5e-9, 5e-8, 2e-7, "1/GPa", 1e-9),
    "roughness": Range("surface roughness", 1e-9, 0.02 * UM, 10 * UM, 100 * UM, "um", UM),
    "friction_coefficient": Range("friction coefficient", 0.0, 0.0, 0.3, 1.0, "", rule="within 0..1"),
    "shaft_stiffness": Range("shaft torsional stiffness", 1e-2, 10.0, 1e8, 1e10, "N m/rad"),
    "shaft_diameter": Range("shaft diameter", 1 * MM, 5 * MM, 1.0, 3.0, "mm", MM),
    "shaft_length": Range("shaft length", 1 * MM, 10 * MM, 10.0, 50.0, "mm", MM),
    "shear_modulus": Range("shear modulus", 0.05 * GPA, 15 * GPA, 180 * GPA, 500 * GPA, "GPa", GPA),
    "speed": Range("speed", 1.0, 10.0, 1e5, 1e6, "rpm"),
    "transmitted_load": Range("transmitted load", 1e-3, 1.0, 1e7, 1e9, "N"),
    "tooth_stiffness_scale": Range("tooth stiffness scale", 1e-3, 0.1, 10.0, 100.0, ""),
    "gear_inertia_scale": Range("gear inertia scale", 1e-3, 0.01, 100.0, 1e4, ""),
    "mesh_ratio": Range("mesh damping ratio", 0.0, 0.01, 0.3, 1 - 1e-9, "", rule="within [0, 1)", below_typical=(
        "so lightly damped a mesh has only the shafts' damping to limit a resonance or a rattle across the backlash: "
        "dynamic factors reach hundreds or thousands (they measure the missing damping, not the gears) and a motion "
        "may not settle (response_type \"not settled\"); measured geared systems have 0.03 to 0.17 (report, Eq. III.13)")),
    "shaft_ratio": Range("shaft damping ratio", 0.0, 0.0, 0.1, 1 - 1e-9, "", rule="within [0, 1)"),
}
"""Plausible range of each input key (by case-file key name), in SI."""

RELATIVE_RANGES: dict[str, Range] = {
    "face_width_per_module": Range("face width / module", 0.5, 1.0, 40.0, 200.0, "modules"),
    "body_inertia_per_disc": Range("body inertia / solid pitch-diameter disc", 1e-3, 0.1, 20.0, 1e4, "x the disc"),
    "fillet_radius_per_module": Range("root fillet radius / module", 1e-3, 0.1, 0.6, 1.0, "modules"),
    "backlash_per_module": Range("normal backlash / module", 0.0, 0.0, 0.1, 0.5, "modules"),
    "profile_error_per_module": Range("profile error / module", 0.0, 0.0, 0.02, 0.2, "modules"),
    "mesh_stiffness_per_computed": Range("mesh stiffness / gearlib's computed mean", 0.01, 0.3, 3.0, 100.0, "x computed"),
    "pitch_line_velocity": Range("pitch-line velocity", 0.0, 0.0, 100.0, 300.0, "m/s"),
    "contact_stress": Range("Hertz contact stress at the pitch point", 0.0, 0.0, 2.0 * GPA, 6.0 * GPA, "GPa", GPA),
}
"""Plausible ranges of relative and derived quantities."""

SIZE_LIMITS: dict[str, int] = {
    "points": 2000,
    "positions": 2001,
    "segments": 200,
    "fillet_segments": 100,
    "sweep_values": 50,
}
"""Largest sizes a case may ask for (speeds of a sweep, contact positions per
mesh cycle, cantilever segments, values of a swept parameter).  They bound the
memory and the time of one run; the report uses 121 positions and 20 segments."""


def shown_apart(value: float, limit: float | None = None, digits: int = 4) -> str:
    """``value`` to ``digits`` significant digits, or as many more (up to 17) as it takes not to print as ``limit``."""
    text = f"{value:.{digits}g}"
    if limit is None or value == limit:
        return text
    for more in range(digits, 18):
        text = f"{value:.{more}g}"
        if text != f"{limit:.{more}g}":
            return text
    return text


def check_value(value: float, bounds: Range, location: str, hint: str = "") -> float:
    """Refuse a value outside ``bounds``' hard limits, warn outside its typical range.

    Parameters
    ----------
    value : float
        The value. [SI]
    bounds : Range
        Its range.
    location : str
        Where it comes from, for messages (``"[pinion] face_width"``).
    hint : str
        A sentence appended to the message (e.g. the unit the user probably meant); without one, the
        range's ``below_typical`` note for a value below its typical range.

    Returns
    -------
    float
        ``value``, unchanged.

    Raises
    ------
    PlausibilityError
        Outside the hard limits, with ``location``.
    """
    if not hint and value < bounds.typical_low:
        hint = bounds.below_typical
    hint = f"; {hint}" if hint else ""
    if not math.isfinite(value):
        raise PlausibilityError(f"must be finite; got {value}", location)
    if not bounds.low <= value <= bounds.high:
        if bounds.rule:
            rule = bounds.rule
        elif value <= 0 < bounds.low:
            rule = "> 0"
        elif value < bounds.low:
            rule = f"at least {bounds.show(bounds.low)} (no gear system has a smaller {bounds.what})"
        else:
            rule = f"at most {bounds.show(bounds.high)} (no gear system has a larger {bounds.what})"
        limit = bounds.low if value < bounds.low else bounds.high
        raise PlausibilityError(f"must be {rule}; got {bounds.show(value, limit)}{hint}", location)
    if not bounds.typical_low <= value <= bounds.typical_high:
        warnings.warn(
            f"{location}: {bounds.what} {bounds.show(value)} is outside the usual {bounds.typical_text()}; "
            f"check it{hint}",
            PlausibilityWarning,
            stacklevel=2,
        )
    return value


def hertz_pitch_point_stress(pair, transmitted_load: float) -> float:
    """Hertz contact stress of the pair at the pitch point, all the load on one pair. [Pa]

    ``p0 = sqrt(w E* / (pi R))`` for a line contact (Johnson, *Contact
    Mechanics*, Eq. 4.45) with ``w`` the load per face width,
    ``1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2`` and ``R`` the reduced radius of
    the involutes at the pitch point.  It is ISO 6336-2's ``Z_H Z_E sqrt(...)``
    for a spur pair carried by one tooth pair.

    Parameters
    ----------
    pair : GearPair
        The gears.
    transmitted_load : float
        Load along the line of action. [N]
    """
    from .lubrication import reduced_modulus, reduced_radius

    p, g = pair.pinion, pair.gear
    e_star = reduced_modulus(p.youngs_modulus, p.poisson_ratio, g.youngs_modulus, g.poisson_ratio) / 2  # E' = 2 E*
    r1, r2 = (r * math.sin(pair.operating_pressure_angle) for r in pair.operating_pitch_radii)
    face = min(p.face_width, g.face_width)
    return math.sqrt(transmitted_load / face * e_star / (math.pi * float(reduced_radius(r1, r2))))


def check_pair_operation(pair, transmitted_load: float, speeds_rpm, where: dict[str, str]) -> None:
    """Check the relative and derived quantities of a gear pair in operation.

    Parameters
    ----------
    pair : GearPair
        The gears.
    transmitted_load : float
        Load along the line of action. [N]
    speeds_rpm : sequence of float
        Pinion speeds the case runs at (its speed and its sweep's range). [rpm]
    where : dict
        Location text for messages, by check name: ``"load"``, ``"speed"``,
        ``"backlash"``, and ``"face_width"`` (a format string with ``{gear}``).

    Raises
    ------
    PlausibilityError
        With its location, where a quantity is beyond its hard limit.
    """
    relative = RELATIVE_RANGES
    for gear in (pair.pinion, pair.gear):
        check_value(gear.face_width / gear.module, relative["face_width_per_module"], where["face_width"].format(gear=gear.name),
                    f"face width {gear.face_width * 1e3:.4g} mm on a {gear.module * 1e3:.4g} mm module")
    check_value(pair.normal_backlash / pair.pinion.module, relative["backlash_per_module"], where["backlash"],
                f"backlash {pair.normal_backlash * 1e3:.4g} mm on a {pair.pinion.module * 1e3:.4g} mm module")
    fastest = max(speeds_rpm)
    check_value(pair.pitch_line_velocity(fastest), relative["pitch_line_velocity"], where["speed"], f"at {fastest:.4g} rpm")
    check_value(hertz_pitch_point_stress(pair, transmitted_load), relative["contact_stress"], where["load"],
                f"{transmitted_load:.4g} N on a {min(pair.pinion.face_width, pair.gear.face_width) * 1e3:.4g} mm face")
