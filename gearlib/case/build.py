"""Building a :class:`~gearlib.case.Case` from a parsed TOML mapping (:func:`parse_case`): the gear pair, the
modifications, the load, the shafts, the lubrication and the sweep, each checked against the others (the modifications
on the teeth, the mesh stiffness against gearlib's, every variant of a ``[sweep]`` parameter) before anything runs.
"""

from __future__ import annotations

import warnings

from .. import units as u
from ..casefiles import CaseError
from ..geometry import GearInputError, GearPair, SpurGear
from ..modification import MeasuredDeviation, ProfileModification, Relief, check_added_material, check_against_pair
from ..plausibility import PlausibilityWarning
from ..shafts import STEEL_DENSITY, STEEL_SHEAR_MODULUS, Shaft
from . import (DEFAULT_FRICTION_MODEL, DEFAULT_ROUGHNESS, DEFAULT_SPEED_RPM, DEFAULT_TRANSMITTED_LOAD,
               FINEST_MADE_ISO_1328_GRADE, MESH_KEYS, NOT_MODELLED_KEYS, SECTIONS, SHAFT_STIFFNESS_DEFAULT,
               SWEEP_PARAMETER_QUANTITY, TOP_LEVEL_KEYS)
from .model import Case
from .values import bare_depth_hint, key_name, read_section, suggest


# Case-file key -> SpurGear field (where the names differ).
_GEAR_FIELD = {"addendum": "addendum_coefficient", "dedendum": "dedendum_coefficient"}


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
    from ..plausibility import KEY_RANGES, PlausibilityError, check_value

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
                raise CaseError(source, f"[{key_name(key)}]", "unknown section; a profile modification belongs to one gear: "
                                "[pinion.modification] or [gear.modification]")
            raise CaseError(source, key_name(key), "unknown key" + suggest(str(key), [*TOP_LEVEL_KEYS, *SECTIONS]))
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
    sections = {s: read_section(data, s, source, unit_system, given_units) for s in SECTIONS}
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
    from ..plausibility import RELATIVE_RANGES, PlausibilityError, check_value
    from ..shafts import gear_body_inertia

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
    from ..plausibility import PlausibilityError, check_pair_operation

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
    from ..plausibility import RELATIVE_RANGES, PlausibilityError, check_value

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
    from ..plausibility import KEY_RANGES, PlausibilityError, check_value
    from ..study import vary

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


def _accuracy(values: dict, pair: GearPair, source: str) -> dict:
    from ..plausibility import RELATIVE_RANGES, PlausibilityError, check_value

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
            from ..ratings import iso_1328_profile_deviation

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
    from ..study import check_speeds

    if table is None:
        return None
    from ..plausibility import SIZE_LIMITS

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
    from ..lubrication import LUBRICANTS, Lubricant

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
            raise CaseError(source, "[lubrication] oil", f"unknown oil preset {values['oil']!r}" + suggest(values["oil"], LUBRICANTS).replace("valid keys", "presets"))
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
    from ..plausibility import KEY_RANGES, PlausibilityError, check_value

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
    from ..plausibility import SIZE_LIMITS

    minimum = {"positions": 4, "segments": 1, "fillet_segments": 1}
    options = {}
    for key, value in values.items():
        if not float(value).is_integer() or not minimum[key] <= value <= SIZE_LIMITS[key]:
            raise CaseError(source, f"[stiffness] {key}", f"must be a whole number within {minimum[key]}-{SIZE_LIMITS[key]}; got {value:.4g}")
        options[key] = int(value)
    from ..mesh import check_contact_ratio

    try:
        check_contact_ratio(pair)
    except GearInputError as exc:
        raise _gear_error(exc, source) from None
    return options


def _modification(values: dict | None, pair: GearPair, which: str, source: str, raw: dict | None = None,
                  unit_system: str = "SI") -> ProfileModification | None:
    """``[<which>.modification]`` as a :class:`ProfileModification` checked against the pair, or None without the table.

    ``raw`` is the table as the file wrote it: where a depth the modifications may not have is given in bare
    numbers, the message says which unit would make it one they may have (:func:`bare_depth_hint`).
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
        raise CaseError(source, f"{where} {key}", exc.detail + bare_depth_hint(key, raw or {}, unit_system, build)) from None


def _check_added_material(pair: GearPair, modifications: dict, source: str) -> None:
    """:func:`gearlib.modification.check_added_material` as a :class:`CaseError` naming ``[<gear>.modification] <key>``."""
    if all(m is None for m in modifications.values()):
        return
    try:
        check_added_material(pair, modifications["pinion_modification"], modifications["gear_modification"])
    except GearInputError as exc:
        raise CaseError(source, f"[{exc.gear}.modification] {exc.parameter}", exc.detail) from None
