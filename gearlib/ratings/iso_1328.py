"""The ISO 1328-1:1995 tolerances that ISO 6336-1 Method B takes as input: the single pitch deviation ``f_pt`` and
the profile form deviation ``f_f alpha`` of an accuracy grade (clause 6 and annex B: the grade-5 formulas, the step
factor ``sqrt 2``, the geometric-mean and rounding rules of 5.3), in micrometres as the standard quotes them.
"""

from __future__ import annotations

import numpy as np

from .._checks import require
from . import ISO_1328_DIAMETER_BOUNDS_MM, ISO_1328_GRADES, ISO_1328_MODULE_BOUNDS_MM
from .common import as_float, positive, warn_unless_valid


def _iso_grade(grade) -> np.ndarray:
    grade = as_float(grade, "grade")
    low, high = ISO_1328_GRADES
    require((grade >= low) & (grade <= high), "grade", f"an ISO 1328-1 accuracy grade in {low}..{high}", grade)
    require(grade == np.round(grade), "grade", "a whole number (ISO 1328-1 grades are 0, 1, ..., 12)", grade)
    return grade


def _iso_size(value, name: str, bounds, tabulated: bool):
    """Diameter or module in mm, or the geometric mean of its table range."""
    value_mm = positive(value, name, "m") * 1e3
    low, high = bounds[0], bounds[-1]
    inside = (value_mm >= low) & (value_mm <= high)
    if tabulated:
        require(
            inside,
            name,
            f"within the ISO 1328-1 table ranges, {low:g} mm to {high:g} mm (in mm shown)",
            value_mm,
        )
        edges = np.asarray(bounds)
        index = np.clip(np.searchsorted(edges, value_mm, side="left"), 1, len(edges) - 1)
        return np.sqrt(edges[index - 1] * edges[index])  # 5.3: "over a up to b" -> sqrt(a b)
    warn_unless_valid(
        inside,
        f"{name} is outside the range of ISO 1328-1:1995, {low:g} mm to {high:g} mm; the tolerance formula "
        "is extrapolated (in mm shown)",
        value_mm,
        stacklevel=4,
    )
    return value_mm


def _iso_round(value):
    """ISO 1328-1:1995 5.3 rounding: > 10 um to 1 um, 5-10 um to 0.5 um, < 5 um to 0.1 um (half up)."""
    step = np.where(value >= 10.0, 1.0, np.where(value >= 5.0, 0.5, 0.1))
    return np.floor(value / step + 0.5) * step


def _iso_grade_value(grade_5_value, grade, tabulated: bool):
    value = grade_5_value * 2.0 ** ((grade - 5.0) / 2.0)  # step factor sqrt(2) per grade
    return _iso_round(value) if tabulated else value


def iso_1328_pitch_deviation(grade, pitch_diameter, module, *, tabulated=False):
    """Single pitch tolerance ``f_pt`` of ISO 1328-1:1995.

    Implements the grade-5 formula of ISO 1328-1:1995 (clause 6.1 and its
    table), ``f_pt = 0.3 (m + 0.4 sqrt(d)) + 4`` um with ``m`` and ``d`` in
    mm, times the step factor ``2^((Q - 5)/2)`` for grade ``Q``.

    ISO 6336-1 Method B needs the transverse *base* pitch deviation
    ``f_pb``, which ISO 1328-1:1995 does not tabulate.  The base pitch is
    ``p_t cos(alpha_t)``, so ``f_pb ~ f_pt cos(alpha_t)`` is the usual
    estimate (and ``f_pb = f_pt`` the conservative one); pass either to
    :func:`iso_6336_dynamic_factor` as ``base_pitch_deviation``.

    Parameters
    ----------
    grade : array_like
        ISO 1328-1 accuracy grade ``Q``, a whole number in ``0..12``
        (0 the finest). [-]
    pitch_diameter : array_like
        Reference diameter ``d``, ``> 0``; the standard covers 5 mm to
        10 m. [m]
    module : array_like
        Normal module ``m_n``, ``> 0``; the standard covers 0.5 mm to
        70 mm. [m]
    tabulated : bool
        False (default): the formula at the given ``d`` and ``m``,
        unrounded (smooth; suits sweeps).  True: the value of the
        standard's table, i.e. the formula at the geometric means of the
        table's diameter and module ranges, rounded as in 5.3 (to 1 um above
        10 um, 0.5 um from 5 to 10 um, 0.1 um below 5 um).

    Returns
    -------
    ndarray
        Single pitch tolerance ``f_pt`` (the bound of ``+-f_pt``). [um]

    Raises
    ------
    ValueError
        If ``grade`` is not a whole number in ``0..12``, a size is not
        positive, or, with ``tabulated=True``, a size is outside the
        standard's ranges.

    Warns
    -----
    ValidityWarning
        With ``tabulated=False``, if ``d`` or ``m`` is outside the
        standard's range (the formula is extrapolated).

    Examples
    --------
    The report's gears, ``d = 114.3 mm``, ``m = 3.175 mm``, grade 5:
    ``0.3 (3.175 + 0.4 x 10.691) + 4 = 6.24 um``; from the table
    (``d`` 50-125 mm, ``m`` 2-3.5 mm): ``0.3 (2.646 + 0.4 x 8.892) + 4 =
    5.86 -> 6.0 um``.
    """
    q = _iso_grade(grade)
    d = _iso_size(pitch_diameter, "pitch_diameter", ISO_1328_DIAMETER_BOUNDS_MM, tabulated)
    m = _iso_size(module, "module", ISO_1328_MODULE_BOUNDS_MM, tabulated)
    grade_5 = 0.3 * (m + 0.4 * np.sqrt(d)) + 4.0  # ISO 1328-1:1995, 6.1 (grade 5)
    return _iso_grade_value(grade_5, q, tabulated)


def iso_1328_profile_deviation(grade, pitch_diameter, module, *, tabulated=False):
    """Profile form tolerance ``f_f_alpha`` of ISO 1328-1:1995.

    Implements the grade-5 formula of ISO 1328-1:1995 (annex B),
    ``f_f_alpha = 2.5 sqrt(m) + 0.17 sqrt(d) + 0.5`` um with ``m`` and ``d``
    in mm, times the step factor ``2^((Q - 5)/2)`` for grade ``Q``.  (The
    total profile tolerance of 6.4 is ``F_alpha = 3.2 sqrt(m) + 0.22
    sqrt(d) + 0.7``; ISO 6336-1 Method B uses the form deviation.)

    Parameters
    ----------
    grade : array_like
        ISO 1328-1 accuracy grade ``Q``, a whole number in ``0..12``. [-]
    pitch_diameter : array_like
        Reference diameter ``d``, ``> 0``; the standard covers 5 mm to 10 m. [m]
    module : array_like
        Normal module ``m_n``, ``> 0``; the standard covers 0.5 mm to 70 mm. [m]
    tabulated : bool
        As for :func:`iso_1328_pitch_deviation`.

    Returns
    -------
    ndarray
        Profile form tolerance ``f_f_alpha``. [um]

    Raises
    ------
    ValueError
        As for :func:`iso_1328_pitch_deviation`.

    Warns
    -----
    ValidityWarning
        As for :func:`iso_1328_pitch_deviation`.

    Examples
    --------
    The report's gears, grade 5: ``2.5 sqrt(3.175) + 0.17 sqrt(114.3) + 0.5 =
    6.77 um``; from the table: ``2.5 x 1.627 + 0.17 x 8.892 + 0.5 = 6.08 ->
    6.0 um``.
    """
    q = _iso_grade(grade)
    d = _iso_size(pitch_diameter, "pitch_diameter", ISO_1328_DIAMETER_BOUNDS_MM, tabulated)
    m = _iso_size(module, "module", ISO_1328_MODULE_BOUNDS_MM, tabulated)
    grade_5 = 2.5 * np.sqrt(m) + 0.17 * np.sqrt(d) + 0.5  # ISO 1328-1:1995, annex B (grade 5)
    return _iso_grade_value(grade_5, q, tabulated)
