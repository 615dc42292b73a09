"""Reading a case file's tables: each value in its unit (:func:`gearlib.units.parse_value`) and checked against its
plausible range, an unknown key with the nearest known one, and the hint a bare number far outside its range gets
(the unit it probably meant).
"""

from __future__ import annotations

import difflib

from .. import units as u
from ..casefiles import CaseError
from ..geometry import GearInputError
from . import NOT_MODELLED_KEYS, SECTIONS, SUBTABLES, Key


def key_name(key) -> str:
    """A key as a message shows it: itself if short and printable, else an excerpt."""
    key = str(key)
    return key if len(key) <= u.EXCERPT_LENGTH and key.isprintable() else u.excerpt(key)


def suggest(key: str, valid) -> str:
    """The end of an unknown-key message: the nearest of the ``valid`` keys ("; did you mean 'teeth'?"), or all of them."""
    close = difflib.get_close_matches(key, list(valid), n=1, cutoff=0.5)
    return f"; did you mean '{close[0]}'?" if close else f"; valid keys: {', '.join(valid)}"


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
    from ..plausibility import KEY_RANGES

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
    from ..plausibility import KEY_RANGES, PlausibilityError, check_value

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
            raise CaseError(source, f"{where} {key_name(key)}", "unknown key" + suggest(key, [*keys, *subtables]))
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


def read_section(data: dict, section: str, source: str, unit_system: str, given_units: dict) -> dict:
    """The values of ``[section]`` and of its subtables (:data:`gearlib.case.SUBTABLES`) in SI, each checked.

    A ``[sweep]``'s ``values`` are left to the sweep (they are read in the unit of its parameter).  Values given
    with their own unit are recorded in ``given_units`` (location -> (as written, SI value, SI unit)).

    Raises
    ------
    CaseError
        For an unknown key, a missing required key (where the section is in the file), a wrong unit or an
        implausible value.
    """
    table = data.get(section, {})
    if section == "sweep" and isinstance(table, dict):  # its list of values is read with its parameter
        table = {k: v for k, v in table.items() if k != "values"}
    subtables = {name: keys for (sec, name), keys in SUBTABLES.items() if sec == section}
    values = _read_table(table, SECTIONS[section], f"[{section}]", source, unit_system, subtables, check_required=section in data, given_units=given_units)
    for name, keys in subtables.items():
        if name in table:
            values[name] = _read_table(table[name], keys, f"[{section}.{name}]", source, unit_system, given_units=given_units)
    return values


_DEPTH_KEYS = ("tip_relief", "root_relief", "slope_error", "deviation")
"""Keys of a modification table that are depths of material (a bare number is in the file's length unit)."""


def bare_depth_hint(key: str, raw: dict, unit_system: str, build) -> str:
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
