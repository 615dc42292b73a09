"""Tooth stiffness of spur gears by ISO 6336-1, Method B (a check on §II.3).

The report computes the tooth pair stiffness from a segmented cantilever
model (:mod:`gearlib.stiffness`).  ISO 6336-1 gives a regression for the
same quantity, which is what gear rating software uses.  This module
implements it so the report's mesh stiffness can be put next to the
standard's number.

What is implemented
-------------------
The standard's clause 9 ("Tooth stiffness parameters c' and c_gamma"),
Method B, for external spur gears (helical gears only through the virtual
spur gear and the ``cos(beta)`` term):

======================================================  =========  =========
quantity                                                2006 Eq.   2019 Eq.
======================================================  =========  =========
single stiffness ``c' = c'_th C_M C_R C_B cos(beta)``   (80)       (82)
theoretical single stiffness ``c'_th = 1 / q'``         (81)       (83)
minimum flexibility ``q'`` (coefficients: Table 9/11)   (82)       (84)
theoretical-to-measured correction ``C_M = 0.8``        (83)       (85)
gear blank factor ``C_R`` (solid / webbed)              (84)-(85)  (86)-(87)
basic rack factor ``C_B`` (one gear / the pair)         (86)-(87)  (88)-(89)
material factor ``E / E_st``, ``E = 2 E1 E2/(E1+E2)``   (88)-(89)  (90)-(91)
low-load correction ``((F_t K_A / b) / 100)^0.25``      (90)       (92)
mesh stiffness ``c_gamma_alpha = c'(0.75 eps + 0.25)``  (91)       (93)
``c_gamma_beta = 0.85 c_gamma_alpha``                   (92)       (94)
======================================================  =========  =========

The equation numbers are the ones cited by independent public
implementations of the two editions (the standard's text itself was not
available); the two numberings differ by a constant 2, and the formulas
and the nine coefficients agree among those implementations.

Stiffness units
---------------
The standard's stiffness unit is N/(mm um): force per micrometre of
deflection per millimetre of face width.  The functions here return that
unit, because that is how the standard's numbers (and the "c' ~ 14,
c_gamma ~ 20" rules of thumb) are quoted.  :func:`iso_stiffness_to_si`
turns it into the SI stiffness of a given face width:
``1 N/(mm um) = 1e9 N/m per metre of face width``.  All other dimensional
inputs are SI (m, N, Pa, rad), as in the rest of gearlib.

Notes
-----
* Index 1 is the pinion and 2 the wheel, as in the standard (``C2`` and
  ``C3`` differ, so ``q'`` is not symmetric in the two gears).
* Internal gears (negative tooth numbers, ``z_n2 -> infinity`` in the
  standard) are out of scope.
* The regression is stated for ``x1 >= x2`` and ``-0.5 <= x1 + x2 <= 2.0``;
  outside that range the functions warn with :class:`IsoValidityWarning`.
"""

from __future__ import annotations


import numpy as np

from ._checks import require, shown, warn_unless

MIN_TEETH = 5
"""Smallest tooth number accepted, the same limit as :mod:`gearlib.geometry`. [-]"""

ISO_FLEXIBILITY_COEFFICIENTS = (
    0.04723,  # C1
    0.15551,  # C2, times 1/z_n1
    0.25791,  # C3, times 1/z_n2
    -0.00635,  # C4, times x1
    -0.11654,  # C5, times x1/z_n1
    -0.00193,  # C6, times x2
    -0.24188,  # C7, times x2/z_n2
    0.00529,  # C8, times x1^2
    0.00182,  # C9, times x2^2
)
"""Coefficients C1..C9 of ``q'`` (ISO 6336-1:2006 Table 9, 2019 Table 11). [mm um/N]"""

ISO_CORRECTION_FACTOR = 0.8
"""``C_M``, theoretical-to-measured stiffness correction (2006 Eq. (83)). [-]"""

ISO_STEEL_YOUNGS_MODULUS = 206e9
"""``E_st = 206 000 N/mm^2``, the modulus the regression was fitted for. [Pa]"""

ISO_LOW_LOAD_LIMIT = 100.0
"""Specific load ``F_t K_A / b`` below which ``c'`` is reduced (2006 Eq. (90)). [N/mm]"""

ISO_MESH_STIFFNESS_MIN_CONTACT_RATIO = 1.2
"""Smallest ``eps_alpha`` for which the standard's ``c_gamma_alpha`` is fully valid. [-]"""

SHIFT_SUM_RANGE = (-0.5, 2.0)
"""Validity range of ``x1 + x2`` for the ``q'`` regression. [-]"""

WEB_RATIO_RANGE = (0.2, 1.2)
"""Range of ``b_s / b`` in the gear blank factor; values outside are clamped. [-]"""

MIN_RIM_RATIO = 1.0
"""Smallest ``s_R / m_n`` in the gear blank factor; smaller values are clamped. [-]"""

_N_PER_MM_UM_IN_SI = 1e9  # 1 N/(mm um) = 1 N / (1e-3 m * 1e-6 m) = 1e9 N/m^2


class IsoValidityWarning(UserWarning):
    """An ISO 6336-1 correlation is used outside the range the standard states."""


# ---------------------------------------------------------------------------
# Input checks
# ---------------------------------------------------------------------------


_shown = shown
_require = require


def _warn_unless(ok, message: str, value) -> None:
    """Warn with :class:`IsoValidityWarning` where ``ok`` is False."""
    warn_unless(ok, message, value, IsoValidityWarning, stacklevel=3)


def _as_float(value, name: str) -> np.ndarray:
    value = np.asarray(value, dtype=float)
    _require(np.isfinite(value), name, "finite", value)
    return value


def _teeth(value, name: str) -> np.ndarray:
    value = np.asarray(value, dtype=float)
    _require(
        value >= MIN_TEETH,
        name,
        f">= {MIN_TEETH} (external gears only; internal gears, given as negative "
        "tooth numbers, are out of scope)",
        value,
    )
    _require(np.isfinite(value), name, "finite", value)
    return value


# ---------------------------------------------------------------------------
# Geometry helper
# ---------------------------------------------------------------------------


def iso_virtual_teeth(teeth, helix_angle=0.0, pressure_angle=np.radians(20.0)):
    """Virtual (normal-section) tooth number ``z_n = z / (cos^2(beta_b) cos(beta))``.

    ``beta_b = arcsin(sin(beta) cos(alpha_n))`` is the base helix angle.
    The ``q'`` regression of ISO 6336-1 (2006 Eq. (82)) is written in
    ``z_n``; for spur gears ``z_n = z``.

    Parameters
    ----------
    teeth : array_like
        Number of teeth ``z``, ``>= 5``. [-]
    helix_angle : array_like
        Reference helix angle ``beta``, ``0 <= beta < pi/2``. [rad]
    pressure_angle : array_like
        Normal pressure angle ``alpha_n``, ``0 < alpha_n < pi/2``. [rad]

    Returns
    -------
    ndarray
        Virtual number of teeth ``z_n``. [-]

    Raises
    ------
    ValueError
        If a parameter breaks the rule given above.
    """
    return _virtual_teeth(teeth, helix_angle, pressure_angle, "teeth")


def _virtual_teeth(teeth, helix_angle, pressure_angle, name):
    teeth = _teeth(teeth, name)
    helix_angle = _as_float(helix_angle, "helix_angle")
    pressure_angle = _as_float(pressure_angle, "pressure_angle")
    _require((helix_angle >= 0) & (helix_angle < np.pi / 2), "helix_angle", "in [0, pi/2) rad", helix_angle)
    _require((pressure_angle > 0) & (pressure_angle < np.pi / 2), "pressure_angle", "in (0, pi/2) rad", pressure_angle)
    base_helix = np.arcsin(np.sin(helix_angle) * np.cos(pressure_angle))
    return teeth / (np.cos(base_helix) ** 2 * np.cos(helix_angle))


# ---------------------------------------------------------------------------
# Theoretical single stiffness and the correction factors
# ---------------------------------------------------------------------------


def iso_theoretical_single_stiffness(teeth_1, teeth_2, profile_shift_1=0.0, profile_shift_2=0.0):
    """Theoretical single stiffness ``c'_th = 1 / q'`` of a tooth pair.

    Implements ISO 6336-1:2006 Eqs. (81) and (82) with the coefficients of
    Table 9 (ISO 6336-1:2019 Eqs. (83), (84), Table 11)::

        q' = C1 + C2/z_n1 + C3/z_n2 + C4 x1 + C5 x1/z_n1
                + C6 x2 + C7 x2/z_n2 + C8 x1^2 + C9 x2^2

    ``q'`` is the minimum flexibility of a pair of teeth, in mm um/N; its
    inverse is the stiffness of one steel tooth pair of solid-disc gears
    with the standard basic rack, per unit face width, before the
    theoretical-to-measured correction ``C_M``.

    Parameters
    ----------
    teeth_1 : array_like
        Virtual tooth number ``z_n1`` of the pinion (for spur gears the
        tooth number; for helical gears see :func:`iso_virtual_teeth`),
        ``>= 5``. [-]
    teeth_2 : array_like
        Virtual tooth number ``z_n2`` of the wheel, ``>= 5``. [-]
    profile_shift_1 : array_like
        Profile shift coefficient ``x1`` of the pinion. [-]
    profile_shift_2 : array_like
        Profile shift coefficient ``x2`` of the wheel. [-]

    Returns
    -------
    ndarray
        Theoretical single stiffness ``c'_th``. [N/(mm um)]

    Raises
    ------
    ValueError
        If a tooth number is below 5 (or negative: internal gears are not
        covered) or not finite, or if the shifts are so far out of range
        that ``q'`` is not positive.

    Warns
    -----
    IsoValidityWarning
        If ``x1 < x2`` or ``x1 + x2`` is outside ``[-0.5, 2.0]``, the range
        the standard states for the regression.
    """
    zn1 = _teeth(teeth_1, "teeth_1")
    zn2 = _teeth(teeth_2, "teeth_2")
    x1 = _as_float(profile_shift_1, "profile_shift_1")
    x2 = _as_float(profile_shift_2, "profile_shift_2")
    _warn_unless(
        x1 >= x2,
        "profile_shift_1 should be >= profile_shift_2 for the ISO 6336-1 q' regression "
        "(profile_shift_1 - profile_shift_2 shown)",
        x1 - x2,
    )
    low, high = SHIFT_SUM_RANGE
    _warn_unless(
        (x1 + x2 >= low) & (x1 + x2 <= high),
        f"profile_shift_1 + profile_shift_2 should be in [{low}, {high}] for the ISO 6336-1 q' regression",
        x1 + x2,
    )
    c1, c2, c3, c4, c5, c6, c7, c8, c9 = ISO_FLEXIBILITY_COEFFICIENTS
    flexibility = (
        c1 + c2 / zn1 + c3 / zn2 + c4 * x1 + c5 * x1 / zn1 + c6 * x2 + c7 * x2 / zn2 + c8 * x1**2 + c9 * x2**2
    )  # ISO 6336-1:2006 Eq. (82), Table 9
    _require(
        flexibility > 0,
        "the ISO 6336-1 flexibility q' (from profile_shift_1, profile_shift_2)",
        "> 0; the shifts are far outside the regression's range",
        flexibility,
    )
    return 1.0 / flexibility  # Eq. (81)


def iso_gear_blank_factor(web_thickness=None, face_width=None, rim_thickness=None, normal_module=None):
    """Gear blank factor ``C_R``.

    Implements ISO 6336-1:2006 Eqs. (84) and (85) (2019: (86), (87)):
    ``C_R = 1`` for solid disc gears, and for gears with a central web::

        C_R = 1 + ln(b_s / b) / (5 exp(s_R / (5 m_n)))

    with ``b_s / b`` taken in ``[0.2, 1.2]`` and ``s_R / m_n >= 1`` (the
    standard substitutes the bound for a value outside it; so does this
    function, with a warning).  A solid disc is the case ``b_s = b``.

    Parameters
    ----------
    web_thickness : array_like or None
        Web thickness ``b_s``; None for a solid disc gear. [m]
    face_width : array_like or None
        Face width ``b``; None for a solid disc gear. [m]
    rim_thickness : array_like or None
        Rim thickness ``s_R`` (from the root circle to the web); None for a
        solid disc gear. [m]
    normal_module : array_like or None
        Normal module ``m_n``; None for a solid disc gear. [m]

    Returns
    -------
    ndarray
        Gear blank factor ``C_R``. [-]

    Raises
    ------
    ValueError
        If only some of the four arguments are given, or one is not
        positive and finite.

    Warns
    -----
    IsoValidityWarning
        When ``b_s / b`` or ``s_R / m_n`` is outside the standard's range and
        the bound is used instead.
    """
    given = [a is not None for a in (web_thickness, face_width, rim_thickness, normal_module)]
    if not any(given):
        return np.asarray(1.0)  # Eq. (84), solid disc gears
    if not all(given):
        names = ("web_thickness", "face_width", "rim_thickness", "normal_module")
        missing = [n for n, g in zip(names, given) if not g]
        raise ValueError(
            "web_thickness, face_width, rim_thickness and normal_module must be given together "
            f"(or none of them, for a solid disc gear); missing {', '.join(missing)}"
        )
    values = {}
    for name, value in (
        ("web_thickness", web_thickness),
        ("face_width", face_width),
        ("rim_thickness", rim_thickness),
        ("normal_module", normal_module),
    ):
        value = _as_float(value, name)
        _require(value > 0, name, "> 0 m", value)
        values[name] = value
    web_ratio = values["web_thickness"] / values["face_width"]
    rim_ratio = values["rim_thickness"] / values["normal_module"]
    low, high = WEB_RATIO_RANGE
    _warn_unless(
        (web_ratio >= low) & (web_ratio <= high),
        f"web_thickness / face_width is taken in [{low}, {high}] by ISO 6336-1 (the bound is used)",
        web_ratio,
    )
    _warn_unless(
        rim_ratio >= MIN_RIM_RATIO,
        f"rim_thickness / normal_module is taken >= {MIN_RIM_RATIO:g} by ISO 6336-1 (the bound is used)",
        rim_ratio,
    )
    web_ratio = np.clip(web_ratio, low, high)
    rim_ratio = np.maximum(rim_ratio, MIN_RIM_RATIO)
    return 1.0 + np.log(web_ratio) / (5.0 * np.exp(rim_ratio / 5.0))  # Eq. (85)


def iso_basic_rack_factor(dedendum_coefficient=1.25, pressure_angle=np.radians(20.0)):
    """Basic rack factor ``C_B`` of one gear.

    Implements ISO 6336-1:2006 Eq. (86) (2019: Eq. (88))::

        C_B = [1 + 0.5 (1.2 - h_fP / m_n)] [1 - 0.02 (20 deg - alpha_Pn)]

    with ``alpha_Pn`` in degrees inside the formula.  The reference rack of
    the regression has ``h_fP = 1.2 m_n``; the ISO 53 profile A rack
    (``h_fP = 1.25 m_n``, 20 deg) gives ``C_B = 0.975``.  For a pair whose
    racks differ, the standard averages the two values (2006 Eq. (87));
    :func:`iso_single_pair_stiffness` does that.

    Parameters
    ----------
    dedendum_coefficient : array_like
        Dedendum of the basic rack over the normal module, ``h_fP / m_n``,
        ``> 0``. [-]
    pressure_angle : array_like
        Normal pressure angle of the basic rack ``alpha_Pn``,
        ``0 < alpha_Pn < pi/2``. [rad]

    Returns
    -------
    ndarray
        Basic rack factor ``C_B``. [-]

    Raises
    ------
    ValueError
        If a parameter breaks the rule given above.
    """
    dedendum_coefficient = _as_float(dedendum_coefficient, "dedendum_coefficient")
    pressure_angle = _as_float(pressure_angle, "pressure_angle")
    _require(dedendum_coefficient > 0, "dedendum_coefficient", "> 0", dedendum_coefficient)
    _require((pressure_angle > 0) & (pressure_angle < np.pi / 2), "pressure_angle", "in (0, pi/2) rad", pressure_angle)
    return (1.0 + 0.5 * (1.2 - dedendum_coefficient)) * (
        1.0 - 0.02 * (20.0 - np.degrees(pressure_angle))
    )  # Eq. (86)


def iso_material_factor(youngs_modulus_1=ISO_STEEL_YOUNGS_MODULUS, youngs_modulus_2=None):
    """Material factor ``E / E_st`` of the single stiffness.

    Implements ISO 6336-1:2006 Eqs. (88) and (89) (2019: (90), (91)):
    ``c' = c'_st E / E_st`` with ``E = 2 E1 E2 / (E1 + E2)`` and
    ``E_st = 206 000 N/mm^2``.  Equal to 1 for steel on steel.

    Parameters
    ----------
    youngs_modulus_1 : array_like
        Young's modulus of the pinion, ``> 0``. [Pa]
    youngs_modulus_2 : array_like or None
        Young's modulus of the wheel, ``> 0``; None for the pinion's. [Pa]

    Returns
    -------
    ndarray
        ``E / E_st``. [-]

    Raises
    ------
    ValueError
        If a modulus is not positive and finite.
    """
    e1 = _as_float(youngs_modulus_1, "youngs_modulus_1")
    e2 = e1 if youngs_modulus_2 is None else _as_float(youngs_modulus_2, "youngs_modulus_2")
    _require(e1 > 0, "youngs_modulus_1", "> 0 Pa", e1)
    _require(e2 > 0, "youngs_modulus_2", "> 0 Pa", e2)
    combined = 2.0 * e1 * e2 / (e1 + e2)  # Eq. (89)
    return combined / ISO_STEEL_YOUNGS_MODULUS  # Eq. (88)


def iso_low_load_factor(tangential_load, face_width, application_factor=1.0):
    """Low-load reduction of the single stiffness.

    Implements ISO 6336-1:2006 Eq. (90) (2019: Eq. (92)): for a specific
    load ``F_t K_A / b < 100 N/mm`` the single stiffness is multiplied by
    ``((F_t K_A / b) / 100 N/mm)^0.25``; at or above 100 N/mm the factor
    is 1.

    Parameters
    ----------
    tangential_load : array_like
        Nominal transverse tangential load at the reference circle ``F_t``,
        ``> 0``. [N]
    face_width : array_like
        Face width ``b``, ``> 0``. [m]
    application_factor : array_like
        Application factor ``K_A``, ``> 0``. [-]

    Returns
    -------
    ndarray
        Reduction factor, ``<= 1``. [-]

    Raises
    ------
    ValueError
        If a parameter is not positive and finite.
    """
    tangential_load = _as_float(tangential_load, "tangential_load")
    face_width = _as_float(face_width, "face_width")
    application_factor = _as_float(application_factor, "application_factor")
    _require(tangential_load > 0, "tangential_load", "> 0 N", tangential_load)
    _require(face_width > 0, "face_width", "> 0 m", face_width)
    _require(application_factor > 0, "application_factor", "> 0", application_factor)
    specific_load = tangential_load * application_factor / (face_width * 1e3)  # N/mm
    return np.minimum(specific_load / ISO_LOW_LOAD_LIMIT, 1.0) ** 0.25  # Eq. (90); 1 at >= 100 N/mm


# ---------------------------------------------------------------------------
# Single stiffness and mesh stiffness
# ---------------------------------------------------------------------------


def iso_single_pair_stiffness(
    teeth_1,
    teeth_2,
    profile_shift_1=0.0,
    profile_shift_2=0.0,
    *,
    helix_angle=0.0,
    pressure_angle=np.radians(20.0),
    dedendum_coefficient_1=1.25,
    dedendum_coefficient_2=None,
    gear_blank_factor=1.0,
    youngs_modulus_1=ISO_STEEL_YOUNGS_MODULUS,
    youngs_modulus_2=None,
    tangential_load=None,
    face_width=None,
    application_factor=1.0,
):
    """Single stiffness ``c'`` of a tooth pair, ISO 6336-1 Method B.

    Implements ISO 6336-1:2006 Eq. (80) (2019: Eq. (82))::

        c' = c'_th C_M C_R C_B cos(beta)

    times the material factor ``E / E_st`` (Eq. (88)) and, for a specific
    load below 100 N/mm, the low-load factor (Eq. (90)).  ``c'`` is the
    maximum stiffness of one tooth pair (single contact) per unit face
    width.  The tooth numbers are converted to virtual tooth numbers with
    ``helix_angle`` (:func:`iso_virtual_teeth`); for spur gears they are
    used as given.

    Parameters
    ----------
    teeth_1 : array_like
        Number of teeth of the pinion ``z1``, ``>= 5``. [-]
    teeth_2 : array_like
        Number of teeth of the wheel ``z2``, ``>= 5``. [-]
    profile_shift_1 : array_like
        Profile shift coefficient ``x1`` of the pinion. [-]
    profile_shift_2 : array_like
        Profile shift coefficient ``x2`` of the wheel. [-]
    helix_angle : array_like
        Reference helix angle ``beta``; 0 for spur gears. [rad]
    pressure_angle : array_like
        Normal pressure angle of the basic rack ``alpha_Pn``. [rad]
    dedendum_coefficient_1 : array_like
        Basic rack dedendum of the pinion ``h_fP1 / m_n``; 1.25 for ISO 53
        profile A and for AGMA full depth. [-]
    dedendum_coefficient_2 : array_like or None
        Basic rack dedendum of the wheel ``h_fP2 / m_n``; None for the
        pinion's.  Unequal racks are averaged (2006 Eq. (87)). [-]
    gear_blank_factor : array_like
        ``C_R`` from :func:`iso_gear_blank_factor`; 1 for solid discs. [-]
    youngs_modulus_1 : array_like
        Young's modulus of the pinion. [Pa]
    youngs_modulus_2 : array_like or None
        Young's modulus of the wheel; None for the pinion's. [Pa]
    tangential_load : array_like or None
        Nominal tangential load ``F_t``; None to assume the specific load
        is at least 100 N/mm (no low-load reduction). [N]
    face_width : array_like or None
        Face width ``b``; needed with ``tangential_load``. [m]
    application_factor : array_like
        Application factor ``K_A``, used with ``tangential_load``. [-]

    Returns
    -------
    ndarray
        Single stiffness ``c'``. [N/(mm um)]

    Raises
    ------
    ValueError
        If a parameter breaks its rule (see the functions named above), or
        ``tangential_load`` is given without ``face_width``.

    Warns
    -----
    IsoValidityWarning
        Outside the shift range of the ``q'`` regression.
    """
    virtual_1 = _virtual_teeth(teeth_1, helix_angle, pressure_angle, "teeth_1")
    virtual_2 = _virtual_teeth(teeth_2, helix_angle, pressure_angle, "teeth_2")
    theoretical = iso_theoretical_single_stiffness(virtual_1, virtual_2, profile_shift_1, profile_shift_2)
    if dedendum_coefficient_2 is None:
        dedendum_coefficient_2 = dedendum_coefficient_1
    rack = 0.5 * (
        iso_basic_rack_factor(dedendum_coefficient_1, pressure_angle)
        + iso_basic_rack_factor(dedendum_coefficient_2, pressure_angle)
    )  # Eq. (87)
    blank = _as_float(gear_blank_factor, "gear_blank_factor")
    _require(blank > 0, "gear_blank_factor", "> 0", blank)
    helix = np.asarray(helix_angle, dtype=float)
    stiffness = theoretical * ISO_CORRECTION_FACTOR * blank * rack * np.cos(helix)  # Eq. (80)
    stiffness = stiffness * iso_material_factor(youngs_modulus_1, youngs_modulus_2)  # Eq. (88)
    if tangential_load is not None:
        if face_width is None:
            raise ValueError("face_width must be given with tangential_load; got None")
        stiffness = stiffness * iso_low_load_factor(tangential_load, face_width, application_factor)  # Eq. (90)
    elif face_width is not None:
        raise ValueError("tangential_load must be given with face_width; got None")
    return stiffness


def iso_mesh_stiffness(single_pair_stiffness, transverse_contact_ratio):
    """Mean mesh stiffness ``c_gamma_alpha = c' (0.75 eps_alpha + 0.25)``.

    Implements ISO 6336-1:2006 Eq. (91) (2019: Eq. (93)): the mean over a
    mesh cycle of the stiffness of all the tooth pairs in contact, per unit
    face width, in the transverse plane.  The standard states it for
    ``eps_alpha >= 1.2``; for spur gears with a smaller contact ratio it may
    be up to about 10 % high (the function warns, it does not correct).

    Parameters
    ----------
    single_pair_stiffness : array_like
        Single stiffness ``c'`` from :func:`iso_single_pair_stiffness`,
        ``> 0``. [N/(mm um)]
    transverse_contact_ratio : array_like
        Transverse contact ratio ``eps_alpha``, ``>= 1``. [-]

    Returns
    -------
    ndarray
        Mesh stiffness ``c_gamma_alpha``. [N/(mm um)]

    Raises
    ------
    ValueError
        If ``single_pair_stiffness`` is not positive or
        ``transverse_contact_ratio`` is below 1.

    Warns
    -----
    IsoValidityWarning
        If ``transverse_contact_ratio < 1.2``.
    """
    single = _as_float(single_pair_stiffness, "single_pair_stiffness")
    ratio = _as_float(transverse_contact_ratio, "transverse_contact_ratio")
    _require(single > 0, "single_pair_stiffness", "> 0 N/(mm um)", single)
    _require(ratio >= 1, "transverse_contact_ratio", ">= 1", ratio)
    _warn_unless(
        ratio >= ISO_MESH_STIFFNESS_MIN_CONTACT_RATIO,
        f"transverse_contact_ratio should be >= {ISO_MESH_STIFFNESS_MIN_CONTACT_RATIO} for the ISO 6336-1 "
        "mesh stiffness (below it c_gamma_alpha may be up to about 10 % high)",
        ratio,
    )
    return single * (0.75 * ratio + 0.25)  # Eq. (91)


def iso_face_mesh_stiffness(mesh_stiffness):
    """Mesh stiffness for the face load factor, ``c_gamma_beta = 0.85 c_gamma_alpha``.

    Implements ISO 6336-1:2006 Eq. (92) (2019: Eq. (94)).

    Parameters
    ----------
    mesh_stiffness : array_like
        Mesh stiffness ``c_gamma_alpha``, ``> 0``. [N/(mm um)]

    Returns
    -------
    ndarray
        ``c_gamma_beta``. [N/(mm um)]
    """
    mesh_stiffness = _as_float(mesh_stiffness, "mesh_stiffness")
    _require(mesh_stiffness > 0, "mesh_stiffness", "> 0 N/(mm um)", mesh_stiffness)
    return 0.85 * mesh_stiffness  # Eq. (92)


def iso_stiffness_to_si(c_per_mm_um, face_width_m):
    """Stiffness of a face width from a stiffness per unit face width.

    ``1 N/(mm um) = 1 N / (1e-3 m * 1e-6 m) = 1e9 N/m`` per metre of face
    width, so the SI stiffness is ``c * 1e9 * b``.

    Parameters
    ----------
    c_per_mm_um : array_like
        Stiffness per unit face width (``c'`` or ``c_gamma_alpha``). [N/(mm um)]
    face_width_m : array_like
        Face width ``b``, ``> 0``. [m]

    Returns
    -------
    ndarray
        Stiffness along the line of action. [N/m]

    Raises
    ------
    ValueError
        If ``face_width_m`` is not positive or a value is not finite.
    """
    stiffness = _as_float(c_per_mm_um, "c_per_mm_um")
    face_width_m = _as_float(face_width_m, "face_width_m")
    _require(face_width_m > 0, "face_width_m", "> 0 m", face_width_m)
    return stiffness * _N_PER_MM_UM_IN_SI * face_width_m
