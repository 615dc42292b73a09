"""TOML case files: the input decks of the `gearlib` command line.

A case file describes one gear system, the way the report's program (later
NASA's DANST) read an input deck.  This module reads it, checks every key
and unit, and builds the gearlib objects.  Every error is a
:class:`CaseError` that names the file, the key and the rule.

Layout::

    units = "US"            # bare numbers: "US" (in, lbf, s, psi, rpm) or "SI" (m, N, s, Pa, rpm)
    title = "..."

    [pinion]                # driving gear 1
    teeth = 36
    diametral_pitch = 8     # or module = "3.175 mm" (exactly one of the two)
    pressure_angle = 20     # deg
    face_width = 1.0

    [gear]                  # driven gear 2
    ...

    [mesh]
    center_distance = "114.3 mm"   # default: tight mesh for the profile shifts
    backlash = 0                   # normal backlash from tooth thinning

    [pinion.modification]          # profile modification of the pinion (and [gear.modification])
    tip_relief = "0.0010 in"       # material removed at the tip, along the line of action
    tip_relief_start = "24.5 deg"  # roll angle of this gear where it starts; or
                                   # tip_relief_start_diameter, or tip_relief_start_length
                                   # (along the line of action from the tip)
    tip_relief_shape = "linear"    # or "parabolic"

See :mod:`gearlib.units` for the meaning of bare numbers, and
:data:`MODIFICATION_KEYS` for every key of a modification table.

Its rooms (modules):

The keys of every section, their defaults and limits live here, in the
package; the reading of a case lives in the rooms of its seams, and every
name below is importable from ``gearlib.case`` itself:

===========================  ===================================================================
``gearlib.case.values``      reading a table's values in their units, with the hints of errors
``gearlib.case.build``       :func:`parse_case`: the pair, modifications, load, shafts and sweep
``gearlib.case.model``       :class:`Case`: its gear system, mesh cycle, ratings and JSON object
``gearlib.case.files``       :func:`load_case` and :func:`loads_case`: files, presets and text
``gearlib.case.summary``     :func:`format_summary`: the text summary of ``gearlib run``
===========================  ===================================================================

The shipped presets and :class:`~gearlib.casefiles.CaseError` live in
:mod:`gearlib.casefiles` (no numpy: what the command line needs first) and
are importable from here too.
"""

from __future__ import annotations

from dataclasses import dataclass

from .. import units as u
from ..casefiles import CaseError, preset_names, preset_text  # noqa: F401 (public here too, documented there)
from ..shafts import STEEL_DENSITY, STEEL_SHEAR_MODULUS  # noqa: F401 (names of the single module)

# The keys of a case file, their defaults and limits: documented here, where autodoc reads them; the rooms import
# them from the package.


@dataclass(frozen=True)
class Key:
    """One case-file key: its quantity (None for a text value), whether it is required, and its meaning."""

    quantity: u.Quantity | None
    description: str
    required: bool = False
    choices: tuple[str, ...] = ()
    bounds: str | None = None  # key of gearlib.plausibility.KEY_RANGES
    listed: bool = False  # a list of values (a measured table's column), each read like a single one


GEAR_KEYS: dict[str, Key] = {
    "teeth": Key(u.DIMENSIONLESS, "number of teeth", required=True, bounds="teeth"),
    "module": Key(u.MODULE, "module (bare number: mm); give this or diametral_pitch"),
    "diametral_pitch": Key(u.DIAMETRAL_PITCH, "diametral pitch (bare number: 1/in); give this or module"),
    "pressure_angle": Key(u.ANGLE, "reference pressure angle (bare number: deg), default 20 deg"),
    "face_width": Key(u.LENGTH, "face width, default 1 in", bounds="face_width"),
    "profile_shift": Key(u.DIMENSIONLESS, "profile shift coefficient x, default 0"),
    "addendum": Key(u.DIMENSIONLESS, "addendum coefficient (times the module), default 1", bounds="addendum"),
    "dedendum": Key(u.DIMENSIONLESS, "dedendum coefficient (times the module), default 1.25", bounds="dedendum"),
    "tip_diameter": Key(u.LENGTH, "tip diameter; overrides the addendum"),
    "root_fillet_radius": Key(u.LENGTH, "root fillet radius, default 0.38 module"),
    "youngs_modulus": Key(u.PRESSURE, "Young's modulus, default 207 GPa (30e6 psi)", bounds="youngs_modulus"),
    "poisson_ratio": Key(u.DIMENSIONLESS, "Poisson's ratio, default 0.3"),
    "density": Key(u.DENSITY, "density, default 7850 kg/m^3", bounds="density"),
    "inertia": Key(u.MASS_INERTIA, "polar mass moment of inertia of the gear body"),
}


MESH_KEYS: dict[str, Key] = {
    "center_distance": Key(u.LENGTH, "operating centre distance, default tight mesh"),
    "backlash": Key(u.LENGTH, "normal backlash from tooth thinning, default 0"),
    "stiffness": Key(u.LINEAR_STIFFNESS, "mean mesh stiffness of the system: gearlib's computed curve is scaled to it, keeping its shape, "
                     "for the dynamics, the modal analysis and the study (default: the computed curve as it is)", bounds="mesh_stiffness"),
}


def _relief_keys(name: str, where: str, ends: str) -> dict[str, Key]:
    return {
        name: Key(u.LENGTH, f"{name.replace('_', ' ')}: material removed at the {where}, along the line of action (positive: removed), default 0"),
        f"{name}_start": Key(u.ANGLE, f"where the {name.replace('_', ' ')} starts, as a roll angle of this gear (bare number: deg); "
                                      f"or give {name}_start_diameter or {name}_start_length"),
        f"{name}_start_diameter": Key(u.LENGTH, f"where the {name.replace('_', ' ')} starts, as a diameter of this gear"),
        f"{name}_start_length": Key(u.LENGTH, f"where the {name.replace('_', ' ')} starts, as a length along the line of action from {ends}"),
        f"{name}_shape": Key(None, f"shape of the {name.replace('_', ' ')} in roll angle, default linear", choices=("linear", "parabolic")),
    }


MODIFICATION_KEYS: dict[str, Key] = {
    **_relief_keys("tip_relief", "tip", "the tip"),
    **_relief_keys("root_relief", "start of active profile (the lowest point the mate touches)", "the start of active profile"),
    "slope_error": Key(u.LENGTH, "profile slope error: grows linearly in roll angle from 0 at the start of active profile to this at the tip "
                                 "(positive: more material removed towards the tip), default 0"),
    "deviation_roll_angle": Key(u.ANGLE, "measured deviation table: roll angles of this gear (bare numbers: deg), strictly monotonic; "
                                         "or give deviation_diameter", listed=True),
    "deviation_diameter": Key(u.LENGTH, "measured deviation table: diameters of this gear, strictly monotonic", listed=True),
    "deviation": Key(u.LENGTH, "measured deviation table: deviation at each point (positive: material removed); linear between the points, "
                               "the end values beyond them", listed=True),
}
"""Keys of ``[pinion.modification]`` and ``[gear.modification]`` (see :mod:`gearlib.modification`)."""


INERTIA_KEYS: dict[str, Key] = {
    "inertia": Key(u.MASS_INERTIA, "polar mass moment of inertia (default: 3 x the adjacent gear's, the report's §III.3 ratio)", bounds="motor_inertia"),
}


SWEEP_KEYS: dict[str, Key] = {
    "speed_min": Key(u.SPEED, "lowest speed of the sweep", required=True, bounds="speed"),
    "speed_max": Key(u.SPEED, "highest speed of the sweep", required=True, bounds="speed"),
    "points": Key(u.DIMENSIONLESS, "number of speeds", required=True),
    "parameter": Key(None, "optional study parameter swept against speed", choices=(
        "transmitted_load", "mesh_damping_ratio", "tooth_stiffness_scale", "gear_inertia_scale", "shaft_stiffness", "diametral_pitch")),
}


SWEEP_PARAMETER_QUANTITY = {
    "transmitted_load": u.FORCE,
    "mesh_damping_ratio": u.DIMENSIONLESS,
    "tooth_stiffness_scale": u.DIMENSIONLESS,
    "gear_inertia_scale": u.DIMENSIONLESS,
    "shaft_stiffness": u.TORSIONAL_STIFFNESS,
    "diametral_pitch": u.DIAMETRAL_PITCH,
}


ACCURACY_KEYS: dict[str, Key] = {
    "agma_2001": Key(u.DIMENSIONLESS, "AGMA transmission accuracy number Qv (5-11), default 11"),
    "iso_1328": Key(u.DIMENSIONLESS, "ISO 1328-1 accuracy grade (0-12), default 5"),
    "profile_error": Key(u.LENGTH, "Buckingham's effective profile error e, default 0.0005 in"),
}


DAMPING_KEYS: dict[str, Key] = {
    "mesh_ratio": Key(u.DIMENSIONLESS, "mesh damping ratio xi (Eq. III.13), default 0.10", bounds="mesh_ratio"),
    "shaft_ratio": Key(u.DIMENSIONLESS, "shaft damping ratio xi_s (Eqs. III.11-III.12), default 0.005", bounds="shaft_ratio"),
}


DEFAULT_TRANSMITTED_LOAD = 1000.0 * 4.4482216152605
"""Transmitted load when a case gives neither torque nor load: 1000 lbf. [N]

The report's text does not print the load of its §III.3 study; 1000 lbf on
a 1 in face (1000 lb/in) is a moderate load for these steel gears.
"""


DEFAULT_SPEED_RPM = 1000.0
"""Pinion speed when a case gives none. [rpm]"""


OPERATION_KEYS: dict[str, Key] = {
    "torque": Key(u.TORQUE, "pinion torque; give this or transmitted_load (default 1000 lbf)"),
    "transmitted_load": Key(u.FORCE, "load along the line of action = torque / pinion base radius"),
    "speed": Key(u.SPEED, "pinion speed, default 1000 rpm", bounds="speed"),
}


DEFAULT_ROUGHNESS = 0.4e-6
"""Surface roughness when a case gives none: 0.4 um (16 uin) AA, a ground gear. [m]"""


DEFAULT_FRICTION_MODEL = "buckingham"
"""Friction model when a case names none: Buckingham's (Eq. II.58), which
depends on the sliding speed alone.  Benedict and Kelley's (Eq. II.59) holds
only for specific films 1 <= lambda <= 2 (report §II.5.2), and ground gears
at moderate speed run thinner films than that (the §III.3 preset: lambda
about 0.11 at 1000 rpm), so it is chosen by name, and warns outside its range."""


LUBRICATION_KEYS: dict[str, Key] = {
    "oil": Key(None, "oil preset name (default synthetic-turbine-oil), or give viscosity and pressure_viscosity"),
    "viscosity": Key(u.VISCOSITY, "dynamic viscosity at the inlet temperature", bounds="viscosity"),
    "pressure_viscosity": Key(u.PRESSURE_VISCOSITY, "pressure-viscosity coefficient alpha", bounds="pressure_viscosity"),
    "roughness_pinion": Key(u.LENGTH, "surface roughness of the pinion, default 0.4 um AA", bounds="roughness"),
    "roughness_gear": Key(u.LENGTH, "surface roughness of the gear, default 0.4 um AA", bounds="roughness"),
    "roughness_kind": Key(None, "whether the roughness values are AA (default) or RMS", choices=("AA", "RMS")),
    "friction_model": Key(None, "friction coefficient model, default buckingham (Eq. II.58)", choices=("buckingham", "benedict-kelley", "constant", "none")),
    "friction_coefficient": Key(u.DIMENSIONLESS, "coefficient of the constant model, default 0.05", bounds="friction_coefficient"),
}


SHAFT_STIFFNESS_DEFAULT = 10081.0 * 4.4482216152605 * 0.0254
"""Shaft stiffness when a case gives none: the report's §III.3 10081 lb in/rad. [N m/rad]"""


SHAFT_KEYS: dict[str, Key] = {
    "input_stiffness": Key(u.TORSIONAL_STIFFNESS, "input (motor-pinion) shaft stiffness, default 10081 lb in/rad", bounds="shaft_stiffness"),
    "output_stiffness": Key(u.TORSIONAL_STIFFNESS, "output (gear-load) shaft stiffness, default 10081 lb in/rad", bounds="shaft_stiffness"),
}


SHAFT_DIMENSION_KEYS: dict[str, Key] = {
    "outer_diameter": Key(u.LENGTH, "outside diameter", required=True, bounds="shaft_diameter"),
    "length": Key(u.LENGTH, "length", required=True, bounds="shaft_length"),
    "inner_diameter": Key(u.LENGTH, "bore, default 0 (solid)"),
    "shear_modulus": Key(u.PRESSURE, "shear modulus, default 79.3 GPa (steel)", bounds="shear_modulus"),
    "density": Key(u.DENSITY, "density, default 7850 kg/m^3", bounds="density"),
}


STIFFNESS_KEYS: dict[str, Key] = {
    "positions": Key(u.DIMENSIONLESS, "contact positions per mesh cycle, default 121 (report)"),
    "segments": Key(u.DIMENSIONLESS, "cantilever segments on the involute, default 20"),
    "fillet_segments": Key(u.DIMENSIONLESS, "cantilever segments on the fillet, default 10"),
}


SECTIONS: dict[str, dict[str, Key]] = {
    "pinion": GEAR_KEYS,
    "gear": GEAR_KEYS,
    "mesh": MESH_KEYS,
    "operation": OPERATION_KEYS,
    "stiffness": STIFFNESS_KEYS,
    "lubrication": LUBRICATION_KEYS,
    "shafts": SHAFT_KEYS,
    "motor": INERTIA_KEYS,
    "load": INERTIA_KEYS,
    "damping": DAMPING_KEYS,
    "sweep": SWEEP_KEYS,
    "accuracy": ACCURACY_KEYS,
}


SUBTABLES = {
    ("shafts", "input"): SHAFT_DIMENSION_KEYS,
    ("shafts", "output"): SHAFT_DIMENSION_KEYS,
    ("pinion", "modification"): MODIFICATION_KEYS,
    ("gear", "modification"): MODIFICATION_KEYS,
}


TOP_LEVEL_KEYS = ("units", "title", "description")


NOT_MODELLED_KEYS = {
    "helix_angle": "gearlib models spur gears; helical gears (a helix angle) are not modelled",
    "helix": "gearlib models spur gears; helical gears are not modelled",
    "lead_angle": "gearlib models spur gears; worm and helical gears are not modelled",
    "internal": "gearlib models external spur gears; internal (ring) gears are not modelled",
}
"""Keys of gear types gearlib does not model, with the line that says so."""


FINEST_MADE_ISO_1328_GRADE = 3
"""Finest ISO 1328-1:1995 grade that gear shops make and measure in practice;
finer grades (0-2, tolerances of about a micrometre) get a warning. [-]"""


MAX_CASE_FILE_BYTES = 1_000_000
"""Largest case file gearlib reads: a case is a page of keys, not megabytes. [bytes]"""


# The rooms, after the keys (they import them from this package).
from .model import Case, headline_response  # noqa: E402, F401 (headline_response: the rooms' helper, imported by tests)
from .build import parse_case  # noqa: E402
from .files import load_case, loads_case, preset_pair  # noqa: E402
from .summary import format_summary  # noqa: E402

# The public names, in the order of the original single module (autodoc documents them in this order).
__all__ = [
    "Key",
    "GEAR_KEYS",
    "MESH_KEYS",
    "MODIFICATION_KEYS",
    "INERTIA_KEYS",
    "SWEEP_KEYS",
    "SWEEP_PARAMETER_QUANTITY",
    "ACCURACY_KEYS",
    "DAMPING_KEYS",
    "DEFAULT_TRANSMITTED_LOAD",
    "DEFAULT_SPEED_RPM",
    "OPERATION_KEYS",
    "DEFAULT_ROUGHNESS",
    "DEFAULT_FRICTION_MODEL",
    "LUBRICATION_KEYS",
    "SHAFT_STIFFNESS_DEFAULT",
    "SHAFT_KEYS",
    "SHAFT_DIMENSION_KEYS",
    "STIFFNESS_KEYS",
    "SECTIONS",
    "SUBTABLES",
    "TOP_LEVEL_KEYS",
    "Case",
    "NOT_MODELLED_KEYS",
    "parse_case",
    "FINEST_MADE_ISO_1328_GRADE",
    "MAX_CASE_FILE_BYTES",
    "loads_case",
    "load_case",
    "preset_pair",
    "format_summary",
]
