"""All the factors of :mod:`gearlib.ratings` for one gear pair (the comparison chapter, the JSON ``ratings`` of a
case): :func:`pair_ratings`, with the accuracy a case gives or the package's defaults.
"""

from __future__ import annotations

import numpy as np

from . import DEFAULT_AGMA_QUALITY, DEFAULT_ISO_GRADE, DEFAULT_PROFILE_ERROR, STANDARD_MATERIAL_MODULUS_RANGE
from .agma import agma_2001_dynamic_factor
from .common import load_multiplier, pitch_line_velocity
from .historical import (agma_ross_factor, agma_wellauer_factor, buckingham_deformation_factor, buckingham_dynamic_load,
                         buckingham_effective_mass)
from .iso_1328 import iso_1328_pitch_deviation, iso_1328_profile_deviation
from .iso_6336 import iso_6336_dynamic_factor


def standard_material_notes(pair) -> list[str]:
    """Why AGMA 2001 and ISO 6336 do not apply to the pair's materials (empty if they do).

    Parameters
    ----------
    pair : gearlib.geometry.GearPair
        The gears.

    Returns
    -------
    list of str
        One note per gear whose Young's modulus lies outside
        :data:`STANDARD_MATERIAL_MODULUS_RANGE`.
    """
    low, high = STANDARD_MATERIAL_MODULUS_RANGE
    notes = []
    for gear in (pair.pinion, pair.gear):
        if not low <= gear.youngs_modulus <= high:
            notes.append(
                f"AGMA 2001-D04 and ISO 6336 rate steel, iron and bronze gears (E {low / 1e9:.0f}-{high / 1e9:.0f} GPa); "
                f"the {gear.name}'s E = {gear.youngs_modulus / 1e9:.4g} GPa is none of those, so their factors are "
                "outside the standards' scope (plastic gears: VDI 2736, AGMA 1106)"
            )
    return notes


def pair_ratings(
    pair,
    speed_rpm,
    transmitted_load: float,
    *,
    pinion_inertia: float,
    gear_inertia: float,
    agma_quality: float = DEFAULT_AGMA_QUALITY,
    iso_grade: int = DEFAULT_ISO_GRADE,
    profile_error: float = DEFAULT_PROFILE_ERROR,
) -> dict:
    """The report's empirical factors and today's standards for one gear pair.

    Every entry carries its value, its ``load_ratio`` (dynamic over static
    load, for one plot axis, via :func:`load_multiplier`) and the inputs it
    used.  The tangential load at the pitch circle is ``W cos(phi)`` of the
    load ``W`` along the line of action; the pitch line velocity is on the
    pinion's reference pitch circle.

    Parameters
    ----------
    pair : gearlib.geometry.GearPair
        The gears.
    speed_rpm : array_like
        Pinion speed(s). [rpm]
    transmitted_load : float
        Static load along the line of action. [N]
    pinion_inertia, gear_inertia : float
        Gear body inertias. [kg m^2]
    agma_quality : float
        AGMA transmission accuracy number ``Q_v``. [-]
    iso_grade : int
        ISO 1328-1 accuracy grade. [-]
    profile_error : float
        Buckingham's effective profile error ``e``. [m]

    Returns
    -------
    dict
        Keys ``agma_ross``, ``agma_wellauer``, ``buckingham``,
        ``agma_2001``, ``iso_6336``.

    Warns
    -----
    ValidityWarning
        If a gear's material is outside the scope of AGMA 2001 and ISO 6336
        (:func:`standard_material_notes`); the notes also go into both
        entries' ``notes``.
    """
    import warnings

    from ..lubrication import ValidityWarning
    from ..stiffness import iso_pair_stiffness

    p, g = pair.pinion, pair.gear
    speed = np.asarray(speed_rpm, dtype=float)
    v = pitch_line_velocity(p.pitch_radius, speed)
    tangential = transmitted_load * np.cos(p.pressure_angle)
    face = min(p.face_width, g.face_width)
    ross = agma_ross_factor(v)
    wellauer = agma_wellauer_factor(v)
    mass = buckingham_effective_mass(pinion_inertia, gear_inertia, p.pitch_radius, g.pitch_radius)
    deformation = buckingham_deformation_factor(profile_error, p.youngs_modulus, g.youngs_modulus)
    buckingham = buckingham_dynamic_load(tangential, v, face, p.pitch_radius, g.pitch_radius, mass, deformation)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ValidityWarning)
        agma = agma_2001_dynamic_factor(v, agma_quality)
    agma_notes = sorted({str(w.message) for w in caught})
    _, mesh_stiffness = iso_pair_stiffness(pair, transmitted_load)
    c_gamma = mesh_stiffness / (1e9 * face)  # N/m -> N/(mm um) per unit face width
    f_pb = float(np.max([iso_1328_pitch_deviation(iso_grade, 2 * gg.pitch_radius, gg.module) for gg in (p, g)])) * np.cos(p.pressure_angle)
    f_fa = float(np.max([iso_1328_profile_deviation(iso_grade, 2 * gg.pitch_radius, gg.module) for gg in (p, g)]))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        iso = iso_6336_dynamic_factor(
            speed, p.teeth, g.teeth, c_gamma, face, tangential, f_pb, f_fa, pair.contact_ratio,
            inertia_1=pinion_inertia, inertia_2=gear_inertia, base_radius_1=p.base_radius, base_radius_2=g.base_radius,
        )
    iso_notes = sorted({str(w.message) for w in caught})
    material_notes = standard_material_notes(pair)
    for note in material_notes:
        warnings.warn(note, ValidityWarning, stacklevel=2)
    agma_notes, iso_notes = material_notes + agma_notes, material_notes + iso_notes
    return {
        "agma_ross": {"factor": ross, "convention": "divides the load (AGMA 1927, Eq. III.17)", "load_ratio": load_multiplier(ross, "divides"),
                      "inputs": {"pitch_line_velocity_m_per_s": v}},
        "agma_wellauer": {"factor": wellauer, "convention": "divides the load (Wellauer 1959, Eq. III.18)", "load_ratio": load_multiplier(wellauer, "divides"),
                          "inputs": {"pitch_line_velocity_m_per_s": v}},
        "buckingham": {"dynamic_load_N": buckingham, "load_ratio": buckingham / tangential,
                       "inputs": {"tangential_load_N": tangential, "pitch_line_velocity_m_per_s": v, "face_width_m": face,
                                  "effective_mass_kg": mass, "deformation_factor_N_per_m2": deformation, "profile_error_m": profile_error}},
        "agma_2001": {"kv": agma, "convention": "multiplies the load (ANSI/AGMA 2001-D04, 2101-D04)", "load_ratio": load_multiplier(agma, "multiplies"),
                      "inputs": {"pitch_line_velocity_m_per_s": v, "transmission_accuracy_Qv": agma_quality}, "notes": agma_notes},
        "iso_6336": {"kv": iso.kv, "convention": "multiplies the load (ISO 6336-1:2006 Method B)", "load_ratio": load_multiplier(iso.kv, "multiplies"),
                     "result": iso, "inputs": {"iso_1328_grade": iso_grade, "mesh_stiffness_N_per_mm_um": c_gamma,
                                               "base_pitch_deviation_um": f_pb, "profile_form_deviation_um": f_fa,
                                               "tangential_load_N": tangential}, "notes": iso_notes},
    }
