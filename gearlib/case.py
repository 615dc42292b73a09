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
"""

from __future__ import annotations

import difflib
import functools
import os
import stat
import tomllib
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import units as u
from .casefiles import CaseError, preset_names, preset_text  # noqa: F401 (public here too)
from .geometry import GearInputError, GearPair, SpurGear
from .modification import MeasuredDeviation, ProfileModification, Relief, check_added_material, check_against_pair
from .plausibility import PlausibilityWarning
from .shafts import STEEL_DENSITY, STEEL_SHEAR_MODULUS, Shaft, gear_inertia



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

# Case-file key -> SpurGear field (where the names differ).
_GEAR_FIELD = {"addendum": "addendum_coefficient", "dedendum": "dedendum_coefficient"}


@dataclass(frozen=True)
class Case:
    """A parsed case file.

    Parameters
    ----------
    source : str
        File name or preset name the case came from.
    title : str
        Title of the case.
    unit_system : str
        ``"US"`` or ``"SI"``: the meaning of bare numbers in the file.
    pair : GearPair
        The gear pair, in SI.
    load_key : str
        The ``[operation]`` key the load came from (``"torque"`` or
        ``"transmitted_load"``), for messages.
    given_units : tuple
        ``(location, text, SI value, SI unit)`` of every value the file gave
        with its own unit, so the summary can show how each was read.
    mesh_stiffness : float or None
        ``[mesh] stiffness``: the system's mean mesh stiffness (Eq. II.41),
        every pair in mesh summed whether it touches or not
        (:attr:`gearlib.mesh.MeshCycle.mean_mesh_stiffness`, the mean of the
        dynamics' curve), with or without profile modifications.
        gearlib's computed curve keeps its shape and is multiplied by one
        factor, :attr:`stiffness_scale` ``= mesh_stiffness /``
        :attr:`computed_mean_mesh_stiffness`, for the dynamics, the modal
        analysis, the mesh damping and the study; it holds whatever else
        changes (load, damping, shafts, inertias, backlash, modifications).
        :func:`gearlib.study.vary` says how the study's tooth stiffness scale
        and diametral pitch treat it.  None: the computed curve as it is. [N/m]
    pinion_modification, gear_modification : ProfileModification or None
        ``[pinion.modification]`` and ``[gear.modification]``: each gear's
        profile modification (:mod:`gearlib.modification`); None for a
        perfect involute.
    """

    source: str
    title: str
    unit_system: str
    pair: GearPair
    transmitted_load: float = DEFAULT_TRANSMITTED_LOAD
    stiffness_options: dict = field(default_factory=dict)
    speed_rpm: float = DEFAULT_SPEED_RPM
    lubrication_options: dict = field(default_factory=dict)
    input_shaft: Shaft = field(default_factory=lambda: Shaft(SHAFT_STIFFNESS_DEFAULT))
    output_shaft: Shaft = field(default_factory=lambda: Shaft(SHAFT_STIFFNESS_DEFAULT))
    motor_inertia: float | None = None
    load_inertia: float | None = None
    mesh_damping_ratio: float = 0.10
    shaft_damping_ratio: float = 0.005
    mesh_stiffness: float | None = None
    sweep: dict | None = None
    accuracy: dict = field(default_factory=dict)
    load_key: str = "transmitted_load"
    given_units: tuple = ()
    pinion_modification: ProfileModification | None = None
    gear_modification: ProfileModification | None = None

    def gear_system(self, friction: bool = True):
        """The :class:`gearlib.dynamics.GearSystem` of the case.

        The motor and the load default to three times the adjacent gear's
        inertia (the report's §III.3 ratio, 0.08841 = 3 x 0.02947 lb in s^2);
        the shafts add half their own inertia to each end.  Friction comes
        from ``[lubrication]`` at ``[operation] speed``.  The mesh stiffness is
        gearlib's computed curve, scaled to ``[mesh] stiffness`` when the case
        gives one (:attr:`stiffness_scale`).
        """
        from .dynamics import GearSystem

        pinion, gear = gear_inertia(self.pair.pinion), gear_inertia(self.pair.gear)
        motor = 3.0 * pinion if self.motor_inertia is None else self.motor_inertia
        load = 3.0 * gear if self.load_inertia is None else self.load_inertia
        lubrication = None
        if friction and self.lubrication_options.get("model", DEFAULT_FRICTION_MODEL) != "none":
            lubrication = {"speed_rpm": self.speed_rpm, **self.lubrication_options}
        return GearSystem.from_pair(
            self.pair,
            self.transmitted_load,
            motor_inertia=motor + self.input_shaft.inertia / 2,
            load_inertia=load + self.output_shaft.inertia / 2,
            pinion_inertia=pinion + self.input_shaft.inertia / 2,
            gear_inertia=gear + self.output_shaft.inertia / 2,
            input_shaft_stiffness=self.input_shaft.stiffness,
            output_shaft_stiffness=self.output_shaft.stiffness,
            lubrication=lubrication,
            mesh_damping_ratio=self.mesh_damping_ratio,
            shaft_damping_ratio=self.shaft_damping_ratio,
            **self.mesh_options,
        )

    @functools.cached_property
    def computed_mean_mesh_stiffness(self) -> float:
        """Mean of gearlib's computed mesh stiffness for the case's gears, load and modifications (Eq. II.41). [N/m]

        :attr:`gearlib.mesh.MeshCycle.mean_mesh_stiffness` of the unscaled
        cycle: every pair in mesh, the mean the dynamics use.
        """
        from .mesh import mesh_cycle

        return mesh_cycle(self.pair, self.transmitted_load, **self.model_options).mean_mesh_stiffness

    @property
    def model_options(self) -> dict:
        """Options of :func:`gearlib.mesh.mesh_cycle` for the case's own model: ``[stiffness]`` and the modifications."""
        modifications = {"pinion_modification": self.pinion_modification, "gear_modification": self.gear_modification}
        return {**self.stiffness_options, **{k: v for k, v in modifications.items() if v is not None}}

    @property
    def stiffness_scale(self) -> float:
        """Factor on the computed mesh stiffness curve: ``[mesh] stiffness`` over its mean, 1 without one. [-]"""
        if self.mesh_stiffness is None:
            return 1.0
        return self.mesh_stiffness / self.computed_mean_mesh_stiffness

    @property
    def mesh_options(self) -> dict:
        """Options of :func:`gearlib.mesh.mesh_cycle` for the case: ``[stiffness]``, the modifications and the stiffness scale."""
        if self.mesh_stiffness is None:
            return self.model_options
        return {**self.model_options, "stiffness_scale": self.stiffness_scale}

    def mesh_cycle(self):
        """The mesh cycle the case's dynamics uses (:func:`gearlib.mesh.mesh_cycle`), scaled to ``[mesh] stiffness`` if given."""
        from .mesh import mesh_cycle

        return mesh_cycle(self.pair, self.transmitted_load, **self.mesh_options)

    def lubrication_cycle(self, cycle=None):
        """Film and friction over the mesh cycle (:func:`gearlib.lubrication.lubrication_cycle`)."""
        from .lubrication import lubrication_cycle

        return lubrication_cycle(cycle or self.mesh_cycle(), self.speed_rpm, **self.lubrication_options)

    def shafts_dict(self) -> dict:
        """Shaft and inertia properties in SI (the JSON ``shafts`` object)."""

        def shaft(s: Shaft) -> dict:
            return {
                "stiffness_N_m_per_rad": s.stiffness,
                "inertia_kg_m2": s.inertia,
                "given_by": "stiffness" if s.length is None else "dimensions",
                **({} if s.length is None else {"outer_diameter_m": s.outer_diameter, "inner_diameter_m": s.inner_diameter, "length_m": s.length}),
            }

        def body(g) -> dict:
            return {"inertia_kg_m2": gear_inertia(g), "given_by": "case" if g.inertia is not None else "pitch-diameter disc"}

        return {"input": shaft(self.input_shaft), "output": shaft(self.output_shaft), "pinion_body": body(self.pair.pinion), "gear_body": body(self.pair.gear)}

    def to_dict(self) -> dict:
        """Case summary in SI; every key carries its unit."""
        from . import __version__

        from .study import solutions_at

        cycle = self.mesh_cycle()
        system = self.gear_system()
        solutions = solutions_at(system, self.speed_rpm)
        return {
            "gearlib_version": __version__,
            "case": {"source": self.source, "title": self.title, "units": self.unit_system},
            **self.pair.to_dict(),
            "stiffness": cycle.to_dict(),
            "lubrication": self.lubrication_cycle(cycle).to_dict(),
            "shafts": self.shafts_dict(),
            "modal": {"mesh_stiffness_N_per_m": system.mesh.mean, **system.modal().to_dict()},
            "response": _headline_response(solutions),
            "ratings": self.ratings_dict(),
            **({"sweep": self.sweep_dict()} if self.sweep else {}),
        }

    def ratings(self, speed_rpm=None) -> dict:
        """Empirical and standard factors (:func:`gearlib.ratings.pair_ratings`) at the case's speed or given speeds."""
        from .ratings import pair_ratings

        return pair_ratings(
            self.pair,
            self.speed_rpm if speed_rpm is None else speed_rpm,
            self.transmitted_load,
            pinion_inertia=gear_inertia(self.pair.pinion),
            gear_inertia=gear_inertia(self.pair.gear),
            **self.accuracy,
        )

    def ratings_dict(self) -> dict:
        """The JSON ``ratings`` object at the case's speed; each entry carries the inputs it used."""
        r = self.ratings()

        def plain(value):
            if isinstance(value, dict):
                return {k: plain(v) for k, v in value.items() if k != "result"}
            if isinstance(value, (list, tuple)):
                return [plain(v) for v in value]
            if isinstance(value, np.ndarray) or isinstance(value, np.generic):
                return value.item() if np.ndim(value) == 0 else value.tolist()
            return value

        def entry(key, value_key, name):
            item = plain(r[key])
            return {name: item.pop(value_key), **item}

        return {
            "speed_rpm": self.speed_rpm,
            "agma_ross": entry("agma_ross", "factor", "value"),
            "agma_wellauer": entry("agma_wellauer", "factor", "value"),
            "buckingham_dynamic_load_N": entry("buckingham", "dynamic_load_N", "value"),
            "agma_2001_kv": entry("agma_2001", "kv", "value"),
            "iso_6336_kv": {**entry("iso_6336", "kv", "value"), "regime": r["iso_6336"]["result"].regime,
                            "resonance_speed_rpm": float(r["iso_6336"]["result"].resonance_speed_rpm)},
        }

    def run_sweep(self, progress: bool = False):
        """The ``[sweep]`` of the case: a :class:`gearlib.study.SweepResult`, or a dict of them by parameter value."""
        from .study import check_speeds, parameter_study, speed_sweep

        spec = self.sweep
        speeds = check_speeds(spec["speed_min"], spec["speed_max"], spec["points"])
        if spec.get("parameter"):
            return parameter_study(self, spec["parameter"], spec["values"], speeds, progress=progress)
        return speed_sweep(self.gear_system(), speeds, progress=progress, label="speed sweep")

    def sweep_dict(self) -> dict:
        """The JSON ``sweep`` object."""
        result = self.run_sweep()
        if isinstance(result, dict):
            return {"parameter": self.sweep["parameter"], "studies": [{"value_SI": value, **sweep.to_dict()} for value, sweep in result.items()]}
        return result.to_dict()


def _key_name(key) -> str:
    """A key as a message shows it: itself if short and printable, else an excerpt."""
    key = str(key)
    return key if len(key) <= u.EXCERPT_LENGTH and key.isprintable() else u.excerpt(key)


def _suggest(key: str, valid) -> str:
    close = difflib.get_close_matches(key, list(valid), n=1, cutoff=0.5)
    return f"; did you mean '{close[0]}'?" if close else f"; valid keys: {', '.join(valid)}"


NOT_MODELLED_KEYS = {
    "helix_angle": "gearlib models spur gears; helical gears (a helix angle) are not modelled",
    "helix": "gearlib models spur gears; helical gears are not modelled",
    "lead_angle": "gearlib models spur gears; worm and helical gears are not modelled",
    "internal": "gearlib models external spur gears; internal (ring) gears are not modelled",
}
"""Keys of gear types gearlib does not model, with the line that says so."""

# Units a bare number in a file probably meant when it is far outside the
# usual range: (quantity, unit system) -> units to try, most likely first.
_LIKELY_UNITS = {
    ("length", "SI"): ("mm", "um"),
    ("length", "US"): ("thou", "microinch"),
    ("pressure", "SI"): ("MPa", "GPa"),
    ("pressure", "US"): ("ksi", "Mpsi"),
}


def _likely_unit_hint(raw, spec: Key, unit_system: str, si: float) -> str:
    """For a bare number outside its typical range: the unit that would put it inside, if one does."""
    from .plausibility import KEY_RANGES

    bounds = KEY_RANGES[spec.bounds]
    if not u.is_real_number(raw) or bounds.typical_low <= si <= bounds.typical_high:
        return ""
    for unit in _LIKELY_UNITS.get((spec.quantity.name, unit_system), ()):
        try:
            guess = u.to_si(f"{float(raw)!r} {unit}", spec.quantity, unit_system)
        except u.UnitError:
            continue
        if bounds.typical_low <= guess <= bounds.typical_high:
            return _bare_number_hint(spec.quantity, unit_system, f'"{float(raw):g} {unit}"')
    return ""


def _bare_number_hint(quantity, unit_system: str, meant: str) -> str:
    """The sentence of a bare-number hint: what a bare number of ``quantity`` is in, and ``meant``, what was probably meant."""
    return f"a bare number in {'an' if unit_system == 'SI' else 'a'} {unit_system} file is in {quantity.bare_unit[unit_system]}: did you mean {meant}?"


def _read_value(raw, spec: Key, location: str, source: str, unit_system: str, given_units: dict | None) -> float:
    """One numeric value: units, then plausibility (errors beyond hard limits, warnings beyond typical)."""
    from .plausibility import KEY_RANGES, PlausibilityError, check_value

    try:
        parsed = u.parse_value(raw, spec.quantity, unit_system)
    except u.UnitError as exc:
        raise CaseError(source, location, str(exc)) from None
    if parsed.unit is not None and given_units is not None:
        given_units[location] = (raw, parsed.si, spec.quantity.si_unit)
    if spec.bounds is not None:
        try:
            check_value(parsed.si, KEY_RANGES[spec.bounds], location, _likely_unit_hint(raw, spec, unit_system, parsed.si))
        except PlausibilityError as exc:
            raise CaseError(source, location, exc.detail) from None
    return parsed.si


def _read_table(table, keys: dict[str, Key], where: str, source: str, unit_system: str, subtables=(), check_required: bool = True, given_units: dict | None = None) -> dict:
    if not isinstance(table, dict):
        raise CaseError(source, where, f"must be a table; got {u.excerpt(table)}")
    values = {}
    for key, raw in table.items():
        if key in subtables:
            continue
        if key not in keys:
            if key in NOT_MODELLED_KEYS:
                raise CaseError(source, f"{where} {key}", NOT_MODELLED_KEYS[key])
            raise CaseError(source, f"{where} {_key_name(key)}", "unknown key" + _suggest(key, [*keys, *subtables]))
        spec = keys[key]
        if spec.quantity is None:
            if not isinstance(raw, str):
                raise CaseError(source, f"{where} {key}", f"must be a text value; got {u.excerpt(raw)}")
            if spec.choices and raw not in spec.choices:
                raise CaseError(source, f"{where} {key}", f"must be one of {', '.join(spec.choices)}; got {u.excerpt(raw)}")
            values[key] = raw
            continue
        if spec.listed:
            if not isinstance(raw, list) or not raw:
                raise CaseError(source, f"{where} {key}", f"must be a list of values (a table's column); got {u.excerpt(raw)}")
            values[key] = tuple(_read_value(item, spec, f"{where} {key}[{i}]", source, unit_system, given_units) for i, item in enumerate(raw))
            continue
        values[key] = _read_value(raw, spec, f"{where} {key}", source, unit_system, given_units)
    for key, spec in keys.items():
        if check_required and spec.required and key not in values:
            raise CaseError(source, f"{where} {key}", f"missing required key ({spec.description})")
    return values


def _read_section(data: dict, section: str, source: str, unit_system: str, given_units: dict) -> dict:
    table = data.get(section, {})
    if section == "sweep" and isinstance(table, dict):  # its list of values is read with its parameter
        table = {k: v for k, v in table.items() if k != "values"}
    subtables = {name: keys for (sec, name), keys in SUBTABLES.items() if sec == section}
    values = _read_table(table, SECTIONS[section], f"[{section}]", source, unit_system, subtables, check_required=section in data, given_units=given_units)
    for name, keys in subtables.items():
        if name in table:
            values[name] = _read_table(table[name], keys, f"[{section}.{name}]", source, unit_system, given_units=given_units)
    return values


def _build_gear(values: dict[str, float], name: str, source: str) -> SpurGear:
    has_module, has_pitch = "module" in values, "diametral_pitch" in values
    if has_module == has_pitch:
        problem = "both are given" if has_module else "neither is given"
        raise CaseError(source, f"[{name}] module/diametral_pitch", f"give exactly one of module or diametral_pitch; {problem}")
    kwargs = {_GEAR_FIELD.get(k, k): v for k, v in values.items() if k not in ("module", "diametral_pitch", "modification")}
    if has_pitch:
        if values["diametral_pitch"] <= 0:
            raise CaseError(source, f"[{name}] diametral_pitch", f"must be > 0; got {values['diametral_pitch']:.4g} 1/in")
        module = u.to_si(1.0 / values["diametral_pitch"], u.LENGTH, "US")
    else:
        module = values["module"]
    _check_module(module, name, "diametral_pitch" if has_pitch else "module", source)
    if "teeth" in kwargs and float(kwargs["teeth"]).is_integer():
        kwargs["teeth"] = int(kwargs["teeth"])
    return SpurGear(module=module, name=name, **kwargs)


def _check_module(module: float, name: str, key: str, source: str) -> None:
    from .plausibility import KEY_RANGES, PlausibilityError, check_value

    bounds = KEY_RANGES["module"]
    try:
        check_value(module, bounds, f"[{name}] {key}")
    except PlausibilityError as exc:
        pitch = f" (diametral pitch {0.0254 / module:.4g} 1/in)" if key == "diametral_pitch" else ""
        raise CaseError(source, exc.location, f"{exc.detail}{pitch}") from None


def parse_case(data: dict, source: str = "<case>") -> Case:
    """Build a :class:`Case` from a parsed TOML mapping.

    Parameters
    ----------
    data : dict
        The TOML document as a dict.
    source : str
        Name used in error messages.

    Raises
    ------
    CaseError
        For unknown or missing keys, wrong units, values outside the
        plausible ranges of :mod:`gearlib.plausibility`, or a gear pair that
        cannot mesh.

    Warns
    -----
    PlausibilityWarning
        For values outside their typical range.
    """
    source = str(source)
    if not isinstance(data, dict):
        raise CaseError(source, "", f"a case is a mapping of sections (the parsed TOML document); got {type(data).__name__}")
    for key in data:
        if key in SECTIONS:
            continue
        if key not in TOP_LEVEL_KEYS:
            if key in NOT_MODELLED_KEYS:
                raise CaseError(source, str(key), NOT_MODELLED_KEYS[key])
            if str(key).rstrip("s") in ("modification", "profile_modification"):  # a table of each gear, not of the file
                raise CaseError(source, f"[{_key_name(key)}]", "unknown section; a profile modification belongs to one gear: "
                                "[pinion.modification] or [gear.modification]")
            raise CaseError(source, _key_name(key), "unknown key" + _suggest(str(key), [*TOP_LEVEL_KEYS, *SECTIONS]))
    unit_system = data.get("units", "US")
    if unit_system not in u.UNIT_SYSTEMS:
        raise CaseError(source, "units", f"must be one of {', '.join(map(repr, u.UNIT_SYSTEMS))}; got {u.excerpt(unit_system)}")
    for key in ("title", "description"):
        text = data.get(key, "")
        if not isinstance(text, str):
            raise CaseError(source, key, f"must be a text value; got {u.excerpt(text)}")
        if any(ord(c) < 32 and c not in "\t\n" or ord(c) == 127 for c in text):
            raise CaseError(source, key, f"holds a control character (carriage return, escape, ...); got {u.excerpt(text)}")
    for section in ("pinion", "gear"):
        if section not in data:
            raise CaseError(source, f"[{section}]", "missing required section")
    given_units: dict = {}
    sections = {s: _read_section(data, s, source, unit_system, given_units) for s in SECTIONS}
    pair = _build_pair(sections, source)
    stiffness_options = _stiffness_options(sections["stiffness"], pair, source)
    modifications = {f"{which}_modification": _modification(sections[which].get("modification"), pair, which, source,
                                                            data[which].get("modification"), unit_system) for which in ("pinion", "gear")}
    _check_added_material(pair, modifications, source)
    transmitted_load = _transmitted_load(sections["operation"], pair, source)
    sweep = _sweep(data.get("sweep"), sections["sweep"], unit_system, source)
    _check_gear_bodies(pair, source)
    case = Case(
        source=source,
        title=str(data.get("title", source)),
        unit_system=unit_system,
        pair=pair,
        transmitted_load=transmitted_load,
        load_key="torque" if "torque" in sections["operation"] else "transmitted_load",
        stiffness_options=stiffness_options,
        speed_rpm=sections["operation"].get("speed", DEFAULT_SPEED_RPM),
        lubrication_options=_lubrication_options(sections["lubrication"], source),
        input_shaft=_shaft(sections["shafts"], "input", source),
        output_shaft=_shaft(sections["shafts"], "output", source),
        motor_inertia=_positive_or_none(sections["motor"], "inertia", "[motor] inertia", source),
        load_inertia=_positive_or_none(sections["load"], "inertia", "[load] inertia", source),
        mesh_damping_ratio=_ratio(sections["damping"], "mesh_ratio", 0.10, source),
        shaft_damping_ratio=_ratio(sections["damping"], "shaft_ratio", 0.005, source),
        mesh_stiffness=_positive_or_none(sections["mesh"], "stiffness", "[mesh] stiffness", source),
        sweep=sweep,
        accuracy=_accuracy(sections["accuracy"], pair, source),
        given_units=tuple((location, raw, si, unit) for location, (raw, si, unit) in given_units.items()),
        **modifications,
    )
    _check_operation(case, source)
    _check_mesh_stiffness(case, source)
    if sweep and sweep.get("parameter"):
        _check_sweep_variants(case, source)
    return case


def _build_pair(sections: dict, source: str) -> GearPair:
    try:
        pinion = _build_gear(sections["pinion"], "pinion", source)
        gear = _build_gear(sections["gear"], "gear", source)
        mesh = sections["mesh"]
        return GearPair(
            pinion,
            gear,
            center_distance=mesh.get("center_distance"),
            backlash_allowance=mesh.get("backlash", 0.0),
        )
    except GearInputError as exc:
        raise _gear_error(exc, source) from None


def _gear_error(exc: GearInputError, source: str, prefix: str = "") -> CaseError:
    if exc.gear:
        location = f"[{exc.gear}] {exc.parameter}"
    elif exc.parameter in MESH_KEYS:
        location = f"[mesh] {exc.parameter}"
    else:
        location = f"[pinion]/[gear] {exc.parameter}"
    return CaseError(source, prefix or location, exc.detail if not prefix else f"{location}: {exc.detail}")


def _check_gear_bodies(pair: GearPair, source: str) -> None:
    """A given root fillet radius against the module, and a body's inertia against the solid disc of its
    pitch diameter (the report's §II.6 estimate)."""
    from .plausibility import RELATIVE_RANGES, PlausibilityError, check_value
    from .shafts import gear_body_inertia

    try:
        for gear in (pair.pinion, pair.gear):
            if gear.root_fillet_radius is not None:
                check_value(gear.root_fillet_radius / gear.module, RELATIVE_RANGES["fillet_radius_per_module"],
                            f"[{gear.name}] root_fillet_radius", f"{gear.root_fillet_radius * 1e3:.4g} mm on a {gear.module * 1e3:.4g} mm module")
            if gear.inertia is not None:
                disc = gear_body_inertia(gear)
                check_value(gear.inertia / disc, RELATIVE_RANGES["body_inertia_per_disc"], f"[{gear.name}] inertia",
                            f"{gear.inertia:.4g} kg m^2 against {disc:.4g} kg m^2 for the solid disc")
    except PlausibilityError as exc:
        raise CaseError(source, exc.location, exc.detail) from None


def _check_operation(case: Case, source: str, sweep_value: str | None = None) -> None:
    """Face width, backlash, pitch-line velocity and contact stress of the case (gearlib.plausibility); for a
    ``[sweep]`` variant, ``sweep_value`` names the value its load comes from."""
    from .plausibility import PlausibilityError, check_pair_operation

    speeds = [case.speed_rpm]
    if case.sweep:
        speeds.append(case.sweep["speed_max"])
    load_key = sweep_value if sweep_value is not None and case.sweep.get("parameter") == "transmitted_load" else f"[operation] {case.load_key}"
    from_centre = case.pair.normal_backlash > case.pair.backlash_allowance  # the centre distance opens it (too)
    backlash_key = ("[mesh] backlash/center_distance" if case.pair.backlash_allowance > 0 else "[mesh] center_distance") if from_centre else "[mesh] backlash"
    where = {"face_width": "[{gear}] face_width", "backlash": backlash_key, "load": load_key,
             "speed": "[sweep] speed_max" if len(speeds) > 1 and speeds[1] > speeds[0] else "[operation] speed"}
    try:
        check_pair_operation(case.pair, case.transmitted_load, speeds, where)
    except PlausibilityError as exc:
        raise CaseError(source, exc.location, exc.detail) from None


def _check_mesh_stiffness(case: Case, source: str) -> None:
    """A given ``[mesh] stiffness`` against gearlib's computed mean for the same gears and load."""
    from .plausibility import RELATIVE_RANGES, PlausibilityError, check_value

    if case.mesh_stiffness is None:
        return
    computed = case.computed_mean_mesh_stiffness
    try:
        check_value(case.stiffness_scale, RELATIVE_RANGES["mesh_stiffness_per_computed"], "[mesh] stiffness",
                    f"{case.mesh_stiffness:.4g} N/m against gearlib's computed mean {computed:.4g} N/m for these gears")
    except PlausibilityError as exc:
        raise CaseError(source, exc.location, exc.detail) from None


def _check_sweep_variants(case: Case, source: str) -> None:
    """Every value of a ``[sweep]`` parameter gives a case the study can run (built here, before any sweep)."""
    from .plausibility import KEY_RANGES, PlausibilityError, check_value
    from .study import vary

    parameter = case.sweep["parameter"]
    bounds = {"transmitted_load": "transmitted_load", "mesh_damping_ratio": "mesh_ratio",
              "tooth_stiffness_scale": "tooth_stiffness_scale", "gear_inertia_scale": "gear_inertia_scale",
              "shaft_stiffness": "shaft_stiffness"}.get(parameter)
    for value in case.sweep["values"]:
        where = f"[sweep] values ({parameter} = {value:.4g}{'/in' if parameter == 'diametral_pitch' else ' SI'})"
        try:
            if bounds is not None:
                check_value(value, KEY_RANGES[bounds], where)
            variant = vary(case, parameter, value)
            try:  # the modifications, on the variant's teeth
                for which in ("pinion", "gear"):
                    if getattr(variant, f"{which}_modification") is not None:
                        check_against_pair(getattr(variant, f"{which}_modification"), variant.pair, which)
                check_added_material(variant.pair, variant.pinion_modification, variant.gear_modification)
            except GearInputError as exc:
                raise CaseError(source, f"[{exc.gear}.modification] {exc.parameter}", exc.detail) from None
            _stiffness_options({}, variant.pair, source)
            _check_gear_bodies(variant.pair, source)
            _check_operation(variant, source, where)
        except GearInputError as exc:
            raise _gear_error(exc, source, prefix=where) from None
        except CaseError as exc:
            raise CaseError(source, where, exc.message if exc.location == where else f"{exc.location}: {exc.message}") from None
        except PlausibilityError as exc:
            detail = exc.detail if exc.location == where else f"{exc.location}: {exc.detail}"
            raise CaseError(source, where, detail) from None
        except ValueError as exc:
            raise CaseError(source, where, str(exc)) from None


FINEST_MADE_ISO_1328_GRADE = 3
"""Finest ISO 1328-1:1995 grade that gear shops make and measure in practice;
finer grades (0-2, tolerances of about a micrometre) get a warning. [-]"""


def _accuracy(values: dict, pair: GearPair, source: str) -> dict:
    from .plausibility import RELATIVE_RANGES, PlausibilityError, check_value

    options = {}
    if "agma_2001" in values:
        if not 5 <= values["agma_2001"] <= 11:
            raise CaseError(source, "[accuracy] agma_2001", f"must be a transmission accuracy number within 5-11; got {values['agma_2001']:.4g}")
        options["agma_quality"] = values["agma_2001"]
    if "iso_1328" in values:
        grade = values["iso_1328"]
        if not (float(grade).is_integer() and 0 <= grade <= 12):
            raise CaseError(source, "[accuracy] iso_1328", f"must be a whole ISO 1328 grade within 0-12; got {grade:.4g}")
        grade = int(grade)
        if grade < FINEST_MADE_ISO_1328_GRADE:
            from .ratings import iso_1328_profile_deviation

            tolerance = float(iso_1328_profile_deviation(grade, 2 * pair.pinion.pitch_radius, pair.pinion.module))
            warnings.warn(
                f"[accuracy] iso_1328: grade {grade} allows a profile form deviation of {tolerance:.2g} um on this "
                f"pinion, finer than gears are made and measured in practice (grades {FINEST_MADE_ISO_1328_GRADE} "
                "and coarser); check it",
                PlausibilityWarning,
                stacklevel=2,
            )
        options["iso_grade"] = grade
    if "profile_error" in values:
        error = values["profile_error"]
        if error < 0:
            raise CaseError(source, "[accuracy] profile_error", f"must be >= 0; got {error:.4g} m")
        try:
            check_value(error / pair.pinion.module, RELATIVE_RANGES["profile_error_per_module"], "[accuracy] profile_error",
                        f"{error * 1e6:.4g} um on a {pair.pinion.module * 1e3:.4g} mm module")
        except PlausibilityError as exc:
            raise CaseError(source, exc.location, exc.detail) from None
        options["profile_error"] = error
    return options


def _sweep(table, values: dict, unit_system: str, source: str):
    from .study import check_speeds

    if table is None:
        return None
    from .plausibility import SIZE_LIMITS

    spec = dict(values)
    if spec["points"] > SIZE_LIMITS["points"]:
        raise CaseError(source, "[sweep] points", f"must be at most {SIZE_LIMITS['points']} speeds; got {spec['points']:.4g}")
    try:
        check_speeds(spec["speed_min"], spec["speed_max"], spec["points"])
    except ValueError as exc:
        raise CaseError(source, "[sweep]", str(exc)) from None
    spec["points"] = int(spec["points"])
    if "parameter" in spec:
        raw = table.get("values")
        if not isinstance(raw, list) or not raw:
            raise CaseError(source, "[sweep] values", f"give a list of values for parameter {spec['parameter']!r}")
        if len(raw) > SIZE_LIMITS["sweep_values"]:
            raise CaseError(source, "[sweep] values", f"must hold at most {SIZE_LIMITS['sweep_values']} values; got {len(raw)}")
        quantity = SWEEP_PARAMETER_QUANTITY[spec["parameter"]]
        try:
            spec["values"] = [u.to_si(v, quantity, unit_system) for v in raw]
        except u.UnitError as exc:
            raise CaseError(source, "[sweep] values", str(exc)) from None
    elif "values" in table:
        raise CaseError(source, "[sweep] values", "values need a parameter")
    return spec


def _positive_or_none(values: dict, key: str, location: str, source: str):
    if key not in values:
        return None
    if values[key] <= 0:
        raise CaseError(source, location, f"must be > 0; got {values[key]:.4g} (SI)")
    return values[key]


def _ratio(values: dict, key: str, default: float, source: str) -> float:
    value = values.get(key, default)
    if not 0.0 <= value < 1.0:
        raise CaseError(source, f"[damping] {key}", f"must be within [0, 1); got {value:.4g}")
    return value


def _lubrication_options(values: dict, source: str) -> dict:
    from .lubrication import LUBRICANTS, Lubricant

    has_oil = "oil" in values
    has_props = [k for k in ("viscosity", "pressure_viscosity") if k in values]
    if has_oil and has_props:
        raise CaseError(source, "[lubrication] oil", f"give an oil preset or viscosity and pressure_viscosity, not both (also got {', '.join(has_props)})")
    if len(has_props) == 1:
        missing = ({"viscosity", "pressure_viscosity"} - set(has_props)).pop()
        raise CaseError(source, f"[lubrication] {missing}", "missing: viscosity and pressure_viscosity go together")
    options: dict = {}
    if has_oil:
        if values["oil"] not in LUBRICANTS:
            raise CaseError(source, "[lubrication] oil", f"unknown oil preset {values['oil']!r}" + _suggest(values["oil"], LUBRICANTS).replace("valid keys", "presets"))
        options["lubricant"] = values["oil"]
    elif has_props:
        for key in has_props:
            if values[key] <= 0:
                raise CaseError(source, f"[lubrication] {key}", f"must be > 0; got {values[key]:.4g} (SI)")
        options["lubricant"] = Lubricant("case file oil", values["viscosity"], values["pressure_viscosity"], source="case file")
    for key in ("roughness_pinion", "roughness_gear"):
        value = values.get(key, DEFAULT_ROUGHNESS)
        if value <= 0:
            raise CaseError(source, f"[lubrication] {key}", f"must be > 0; got {value:.4g} m")
        options[key] = value
    options["roughness_kind"] = values.get("roughness_kind", "AA")
    options["model"] = values.get("friction_model", DEFAULT_FRICTION_MODEL)
    if "friction_coefficient" in values and options["model"] != "constant":
        warnings.warn(
            f"[lubrication] friction_coefficient: has no effect: it is the coefficient of friction_model = \"constant\", "
            f"and the model here is {options['model']}",
            PlausibilityWarning,
            stacklevel=2,
        )
    if "friction_coefficient" in values:
        if not 0 <= values["friction_coefficient"] <= 1:
            raise CaseError(source, "[lubrication] friction_coefficient", f"must be within 0..1; got {values['friction_coefficient']:.4g}")
        options["friction_coefficient"] = values["friction_coefficient"]
    return options


def _shaft(values: dict, which: str, source: str) -> Shaft:
    key = f"{which}_stiffness"
    if key in values and which in values:
        raise CaseError(source, f"[shafts] {key}", f"give the {which} shaft by its stiffness or by [shafts.{which}], not both")
    if which in values:
        dims = values[which]
        try:
            return Shaft.from_dimensions(
                dims["outer_diameter"], dims["length"], dims.get("inner_diameter", 0.0),
                dims.get("shear_modulus", STEEL_SHEAR_MODULUS), dims.get("density", STEEL_DENSITY),
            )
        except ValueError as exc:
            raise CaseError(source, f"[shafts.{which}]", str(exc)) from None
    stiffness = values.get(key, SHAFT_STIFFNESS_DEFAULT)
    if stiffness <= 0:
        raise CaseError(source, f"[shafts] {key}", f"must be > 0; got {stiffness:.4g} N m/rad")
    return Shaft(stiffness)


def _transmitted_load(values: dict, pair: GearPair, source: str) -> float:
    if "torque" in values and "transmitted_load" in values:
        raise CaseError(source, "[operation] torque/transmitted_load", "give at most one of torque or transmitted_load; both are given")
    from .plausibility import KEY_RANGES, PlausibilityError, check_value

    for key in values:
        if values[key] <= 0:
            raise CaseError(source, f"[operation] {key}", f"must be > 0; got {values[key]:.4g} (SI; rpm for speed)")
    key = "torque" if "torque" in values else "transmitted_load"
    load = values["torque"] / pair.pinion.base_radius if "torque" in values else values.get("transmitted_load", DEFAULT_TRANSMITTED_LOAD)
    try:
        check_value(load, KEY_RANGES["transmitted_load"], f"[operation] {key}")
    except PlausibilityError as exc:
        raise CaseError(source, exc.location, exc.detail) from None
    return load



def _stiffness_options(values: dict, pair: GearPair, source: str) -> dict:
    from .plausibility import SIZE_LIMITS

    minimum = {"positions": 4, "segments": 1, "fillet_segments": 1}
    options = {}
    for key, value in values.items():
        if not float(value).is_integer() or not minimum[key] <= value <= SIZE_LIMITS[key]:
            raise CaseError(source, f"[stiffness] {key}", f"must be a whole number within {minimum[key]}-{SIZE_LIMITS[key]}; got {value:.4g}")
        options[key] = int(value)
    from .mesh import check_contact_ratio

    try:
        check_contact_ratio(pair)
    except GearInputError as exc:
        raise _gear_error(exc, source) from None
    return options


def _modification(values: dict | None, pair: GearPair, which: str, source: str, raw: dict | None = None,
                  unit_system: str = "SI") -> ProfileModification | None:
    """``[<which>.modification]`` as a :class:`ProfileModification` checked against the pair, or None without the table.

    ``raw`` is the table as the file wrote it: where a depth the modifications may not have is given in bare
    numbers, the message says which unit would make it one they may have (:func:`_bare_depth_hint`).
    """
    if values is None:
        return None
    where = f"[{which}.modification]"

    def relief(name: str, values: dict = values) -> Relief:
        starts = [key for key in (f"{name}_start", f"{name}_start_diameter", f"{name}_start_length") if key in values]
        if len(starts) > 1:
            raise CaseError(source, f"{where} {'/'.join(starts)}", f"give at most one start of the {name.replace('_', ' ')}; {len(starts)} are given")
        given = {f"{name}_start": "roll_angle", f"{name}_start_diameter": "diameter", f"{name}_start_length": "length"}
        start, start_given_as = (values[starts[0]], given[starts[0]]) if starts else (None, "roll_angle")
        return Relief(values.get(name, 0.0), start, start_given_as, values.get(f"{name}_shape", "linear"))

    tables = [key for key in ("deviation_roll_angle", "deviation_diameter") if key in values]
    if len(tables) > 1:
        raise CaseError(source, f"{where} deviation_roll_angle/deviation_diameter", "give the measured table over one abscissa; both are given")
    if bool(tables) != ("deviation" in values):
        missing = "deviation" if tables else "deviation_roll_angle or deviation_diameter"
        raise CaseError(source, f"{where} {missing}", "missing: a measured table needs both its abscissa and its deviation values")
    def build(scaled: str | None = None, factor: float = 1.0) -> ProfileModification:
        """The modification, with the depth ``scaled`` multiplied by ``factor`` (a unit tried for a message)."""
        given = dict(values)
        if scaled is not None:
            given[scaled] = tuple(v * factor for v in given[scaled]) if isinstance(given[scaled], tuple) else given[scaled] * factor
        measured = MeasuredDeviation(given[tables[0]], given["deviation"], tables[0].removeprefix("deviation_")) if tables else None
        modification = ProfileModification(relief("tip_relief", given), relief("root_relief", given), given.get("slope_error", 0.0), measured)
        check_against_pair(modification, pair, which)
        return modification

    try:
        return build()
    except GearInputError as exc:
        key = exc.parameter
        if key.endswith("_start"):  # name the key the start was given with
            key = next((k for k in (key, f"{key}_diameter", f"{key}_length") if k in values), key)
        raise CaseError(source, f"{where} {key}", exc.detail + _bare_depth_hint(key, raw or {}, unit_system, build)) from None


def _headline_response(solutions) -> dict:
    """The JSON ``response``: the motion reached from the static state.  Where that is no stable motion (an
    unstable orbit, a motion that does not settle or keeps growing), ``dynamic_factor`` is null and the orbit's
    own is ``unstable_dynamic_factor``: no headline number comes from a solution the gears do not stay on."""
    response = {**solutions.from_static.to_dict(), **solutions.to_dict()}
    if not solutions.from_static.attracting:
        response["unstable_dynamic_factor"] = response["dynamic_factor"]
        response["dynamic_factor"] = None
    return response


def _check_added_material(pair: GearPair, modifications: dict, source: str) -> None:
    """:func:`gearlib.modification.check_added_material` as a :class:`CaseError` naming ``[<gear>.modification] <key>``."""
    if all(m is None for m in modifications.values()):
        return
    try:
        check_added_material(pair, modifications["pinion_modification"], modifications["gear_modification"])
    except GearInputError as exc:
        raise CaseError(source, f"[{exc.gear}.modification] {exc.parameter}", exc.detail) from None


_DEPTH_KEYS = ("tip_relief", "root_relief", "slope_error", "deviation")
"""Keys of a modification table that are depths of material (a bare number is in the file's length unit)."""


def _bare_depth_hint(key: str, raw: dict, unit_system: str, build) -> str:
    """For a depth given in bare numbers that the modifications may not have: the unit that makes it one they may."""
    if key not in _DEPTH_KEYS or key not in raw:
        return ""
    given = raw[key]
    items = given if isinstance(given, list) else [given]
    if not items or not all(u.is_real_number(v) for v in items):
        return ""
    bare = u.LENGTH.bare_unit[unit_system]
    for unit in _LIKELY_UNITS[("length", unit_system)]:
        factor = u.to_si(f"1 {unit}", u.LENGTH, unit_system) / u.to_si(f"1 {bare}", u.LENGTH, unit_system)
        try:
            build(key, factor)
        except GearInputError:
            continue
        shown = ", ".join(f'"{float(v):g} {unit}"' for v in items[:3]) + (", ..." if len(items) > 3 else "")
        shown = f"[{shown}]" if isinstance(given, list) else shown
        return "; " + _bare_number_hint(u.LENGTH, unit_system, f"{key} = {shown}")
    return ""


MAX_CASE_FILE_BYTES = 1_000_000
"""Largest case file gearlib reads: a case is a page of keys, not megabytes. [bytes]"""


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


def format_summary(case: Case, sweep: bool = True) -> str:
    """Readable multi-line summary of a case, in the file's unit system and SI.

    Parameters
    ----------
    case : Case
        The case.
    sweep : bool
        Run the case's ``[sweep]`` (if any) and give its peaks.
    """
    pair = case.pair
    inch = case.unit_system == "US"
    length_unit, scale = ("in", 1 / 0.0254) if inch else ("mm", 1e3)

    def length(value: float) -> str:
        return f"{value * scale:.4f} {length_unit}"

    def micro(value: float) -> str:
        return f"{value / 0.0254 * 1e6:.1f} µin" if inch else f"{value * 1e6:.2f} µm"

    lines = [f"{case.title}  ({case.source})", ""]
    lines.append(f"{'':28s}{'pinion':>16s}{'gear':>16s}")
    rows = [
        ("teeth", lambda g: f"{g.teeth:d}"),
        ("module", lambda g: f"{g.module * 1e3:.4f} mm"),
        ("diametral pitch", lambda g: f"{g.diametral_pitch:.4f} 1/in"),
        ("pressure angle", lambda g: f"{np.degrees(g.pressure_angle):.2f} deg"),
        ("profile shift x", lambda g: f"{g.profile_shift:+.3f}"),
        ("pitch radius (reference)", lambda g: length(g.pitch_radius)),
        ("base radius", lambda g: length(g.base_radius)),
        ("tip radius", lambda g: length(g.tip_radius)),
        ("root radius", lambda g: length(g.root_radius)),
        ("form radius", lambda g: length(g.form_radius)),
        ("tip thickness", lambda g: length(g.tip_thickness)),
    ]
    for label, fmt in rows:
        lines.append(f"{label:28s}{fmt(pair.pinion):>16s}{fmt(pair.gear):>16s}")
    cycle = case.mesh_cycle()
    k = cycle.mesh_stiffness
    contact, kinds = cycle.pairs_in_contact, {1: "single", 2: "double", 3: "triple"}
    let_go = not np.array_equal(cycle.loaded, cycle.in_mesh)  # a pair in mesh that the static load does not close
    static = " (static: the loaded pairs)" if let_go else ""
    stiff_unit, stiff_scale = ("lbf/in", 0.0254 / 4.4482216152605) if inch else ("N/m", 1.0)
    load_text = f"{case.transmitted_load / 4.4482216152605:.1f} lbf" if inch else f"{case.transmitted_load:.1f} N"
    lines += [
        "",
        f"{'centre distance':28s}{length(pair.operating_center_distance)}",
        f"{'operating pitch radii':28s}{length(pair.operating_pitch_radii[0])}, {length(pair.operating_pitch_radii[1])}",
        f"{'operating pressure angle':28s}{np.degrees(pair.operating_pressure_angle):.3f} deg",
        f"{'base pitch':28s}{length(pair.base_pitch)}",
        f"{'path of contact AD':28s}{length(pair.path_of_contact)}",
        f"{'contact ratio':28s}{pair.contact_ratio:.4f}",
        f"{'normal backlash':28s}{length(pair.normal_backlash)}",
        "",
        "line of action (Figure II.13), from A:   position        pinion roll angle",
    ]
    for key, pos in pair.path_points.items():
        lines.append(f"  {key:26s}{length(pos):>16s}{np.degrees(pair.roll_angles[key]):>14.3f} deg")
    lines += [
        "",
        f"mesh stiffness over one cycle ({k.size} positions, transmitted load {load_text}):",
        f"  {'mean (Eq. II.41)':26s}{cycle.mean_mesh_stiffness * stiff_scale:.5g} {stiff_unit}"
        + (f" (every pair in mesh, as in the dynamics; the statically loaded pairs only: "
           f"{cycle.loaded_mean_mesh_stiffness * stiff_scale:.5g} {stiff_unit})" if let_go else ""),
        *([f"  {'[mesh] stiffness scale':26s}x {cycle.stiffness_scale:.5f}: gearlib's computed mean "
           f"{cycle.computed_mean_mesh_stiffness * stiff_scale:.5g} {stiff_unit} scaled to the given "
           f"{cycle.mean_mesh_stiffness * stiff_scale:.5g} {stiff_unit} (same shape)"] if case.mesh_stiffness is not None else []),
        f"  {f'maximum ({kinds[contact[np.argmax(k)]]} contact)':26s}{k.max() * stiff_scale:.5g} {stiff_unit}{static}",
        f"  {f'minimum ({kinds[contact[np.argmin(k)]]} contact)':26s}{k.min() * stiff_scale:.5g} {stiff_unit}{static}",
        f"  {'static transmission error':26s}{micro(cycle.transmission_error.min())} to {micro(cycle.transmission_error.max())}"
        f" (peak to peak {micro(cycle.transmission_error_peak_to_peak)}, loaded, static)",
    ]
    for which, modification in (("pinion", case.pinion_modification), ("gear", case.gear_modification)):
        if modification is not None:
            roll, _, deviation = cycle.deviation_curves()[which]
            lines.append(f"  {which + ' modification':26s}{micro(deviation.min())} to {micro(deviation.max())} over its active profile "
                         f"({np.degrees(roll[0]):.2f} to {np.degrees(roll[-1]):.2f} deg roll)")
    lub = case.lubrication_cycle(cycle)
    on = lub.in_mesh[0]
    lam, f = lub.specific_film[0][on], lub.friction_coefficient[0][on]
    regimes = ", ".join(dict.fromkeys(lub.regime[0][on]))
    lines += [
        "",
        f"lubrication at {case.speed_rpm:g} rpm ({lub.lubricant.name}, friction model {lub.model}):",
        f"  {'minimum film thickness':26s}{micro(lub.film_thickness[0][on].min())} to {micro(lub.film_thickness[0][on].max())}",
        f"  {'lambda (Eq. II.56)':26s}{lam.min():.3g} to {lam.max():.3g}  ({regimes})",
        f"  {'friction coefficient':26s}{f.min():.4f} to {f.max():.4f}",
    ]
    torque_unit, torque_scale = ("lbf in", 1 / (4.4482216152605 * 0.0254)) if inch else ("N m", 1.0)
    kt_unit, kt_scale = ("lbf in/rad", torque_scale) if inch else ("N m/rad", 1.0)
    inertia_unit, inertia_scale = ("lbf in s^2", torque_scale) if inch else ("kg m^2", 1.0)
    shafts = case.shafts_dict()
    lines += [
        "",
        "shafts and inertias (report §II.6):",
        f"  {'input shaft stiffness':26s}{case.input_shaft.stiffness * kt_scale:.5g} {kt_unit}",
        f"  {'output shaft stiffness':26s}{case.output_shaft.stiffness * kt_scale:.5g} {kt_unit}",
        f"  {'pinion body inertia':26s}{shafts['pinion_body']['inertia_kg_m2'] * inertia_scale:.5g} {inertia_unit} ({shafts['pinion_body']['given_by']})",
        f"  {'gear body inertia':26s}{shafts['gear_body']['inertia_kg_m2'] * inertia_scale:.5g} {inertia_unit} ({shafts['gear_body']['given_by']})",
    ]
    from .study import solutions_at

    system = case.gear_system()
    modal = system.modal()
    solutions = solutions_at(system, case.speed_rpm)
    response = solutions.from_static
    k_modal = system.mesh.mean
    lines += [
        "",
        f"natural frequencies (report §III.2, mesh stiffness {k_modal * stiff_scale:.5g} {stiff_unit}):",
        "  " + ", ".join(f"{f:.2f} Hz" for f in modal.natural_frequencies),
        "  critical speeds: " + ", ".join(f"{n:.1f} rpm" for n in modal.critical_speeds),
        "",
        f"dynamic response at {case.speed_rpm:g} rpm (report §III.1):",
        f"  {'dynamic factor':26s}{response.dynamic_factor:.4f}  (largest dynamic load / static load)" if response.attracting else
        f"  {'dynamic factor':26s}none: no stable motion was found from the static state (its unstable orbit's would be "
        f"{response.dynamic_factor:.4g}; see the motion line)",
        f"  {'tooth separation':26s}{'yes' if response.separated else 'no'}",
        f"  {'motion':26s}{response.motion_summary()}",
        f"  {'solver':26s}{response.method}, {response.iterations} period map(s), residual {response.residual:.1e}"
        + ("" if response.attracting else "  NOT PERIODIC"),
    ]
    for other, how in solutions.others:
        stable = len(solutions.others) + (1 if response.attracting else 0)
        count = "two solutions coexist" if stable == 2 else f"{stable} solutions coexist"
        lines.append(f"  {'another stable solution':26s}{other.dynamic_factor:.4f}  (reached {how}): {count} at this speed; "
                     f"the largest, {solutions.design.dynamic_factor:.4f}, is the design value")
    if case.given_units:
        lines += ["", "values given with their own units, as read (SI):"]
        for location, text, si, unit in case.given_units:
            lines.append(f"  {location:34s}{u.excerpt(text):>22s}  = {si:.6g} {unit}")
    if sweep and case.sweep:
        lines += ["", *_sweep_summary(case)]
    return "\n".join(lines)


def _sweep_summary(case: Case) -> list[str]:
    """The ``[sweep]`` block of the text summary: its peaks, per parameter value if one is swept."""
    spec = case.sweep
    result = case.run_sweep()
    lines = [f"speed sweep (report §III.3), {spec['points']} speeds from {spec['speed_min']:g} to {spec['speed_max']:g} rpm:"]
    runs = result.items() if isinstance(result, dict) else [(None, result)]
    for value, sweep in runs:
        label = "" if value is None else f"{spec['parameter']} = {value:.4g} (SI): "
        def on(peak):
            name = sweep.branch_of(peak)
            return "" if sweep.direction != "both" or name == "both" else f" ({'upper' if name == 'down' else 'lower'} branch, swept {name})"
        peaks = ", ".join(f"{p.kind} peak {p.dynamic_factor:.3f} at {p.speed_rpm:.0f} rpm{on(p)}" for p in sweep.peaks) or "no resonance peak"
        worst = int(np.argmax(sweep.dynamic_factor))
        separated = np.asarray(sweep.separated)
        lines.append(
            f"  {label}largest dynamic factor {sweep.dynamic_factor[worst]:.3f} at {sweep.speed_rpm[worst]:.0f} rpm; {peaks}"
            + (f"; teeth separate at {int(separated.sum())} of {separated.size} speeds" if separated.any() else "")
            + ("" if sweep.complete else "; INCOMPLETE")
        )
        for low, high in sweep.bands:
            lines.append(f"    two stable solutions coexist at {low:.0f}-{high:.0f} rpm (the dynamic factor above is their envelope)")
        for jump in sweep.jumps:
            lines.append(f"    swept {jump.direction}, the response jumps near {jump.speed_rpm:.0f} rpm: dynamic factor "
                         f"{jump.dynamic_factor_before:.3f} -> {jump.dynamic_factor_after:.3f}")
    return lines
