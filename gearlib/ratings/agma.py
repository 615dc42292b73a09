"""The dynamic factor of ANSI/AGMA 2001-D04 (inch) and 2101-D04 (metric), clause 8, in the quality-number form of
Shigley's Eqs. (14-27) to (14-29); it **multiplies the load** (``W_d = K_v W``).
"""

from __future__ import annotations

import numpy as np

from .._checks import require
from . import AGMA_2001_FORMS, AGMA_2001_QUALITY_RANGE, FOOT_PER_MINUTE
from .common import as_float, non_negative, warn_unless_valid


def _agma_2001_coefficients(quality):
    b = 0.25 * (12.0 - quality) ** (2.0 / 3.0)  # Shigley Eq. (14-28); D04: 0.25 (A_v - 5)^0.667
    a = 50.0 + 56.0 * (1.0 - b)
    return a, b


def _agma_quality(transmission_accuracy) -> np.ndarray:
    quality = as_float(transmission_accuracy, "transmission_accuracy")
    low, high = AGMA_2001_QUALITY_RANGE
    require(
        (quality >= low) & (quality <= high),
        "transmission_accuracy",
        f"a quality number Q_v in [{low:g}, {high:g}] for the ANSI/AGMA 2001-D04 dynamic factor "
        "(transmission accuracy level A_v = 17 - Q_v in [6, 12])",
        quality,
    )
    return quality


def _agma_form(form: str) -> str:
    if not isinstance(form, str) or form not in AGMA_2001_FORMS:
        raise ValueError(
            "form must be 'metric' (ANSI/AGMA 2101-D04, sqrt(200 v_t) with v_t in m/s) or 'inch' "
            f"(ANSI/AGMA 2001-D04, sqrt(V_t) with V_t in ft/min); got {form!r}"
        )
    return form


def agma_2001_max_velocity(transmission_accuracy, *, form="metric"):
    """Largest pitch line velocity for which the AGMA 2001 ``K_v`` of a quality is meant.

    ``v_t,max = [A + (Q_v - 3)]^2 / 200`` m/s in ANSI/AGMA 2101-D04
    (``form="metric"``), ``V_t,max = [A + (Q_v - 3)]^2`` ft/min in 2001-D04
    (``form="inch"``, Shigley Eq. (14-29)), with ``A`` of
    :func:`agma_2001_dynamic_factor`.  (D04 writes ``A + (14 - A_v)``.)

    Parameters
    ----------
    transmission_accuracy : array_like
        Quality number ``Q_v`` in ``[5, 11]``. [-]
    form : {"metric", "inch"}
        Which edition's constants to use (they differ by 1.6 %: 200 against
        196.85 (ft/min)/(m/s)).

    Returns
    -------
    ndarray
        ``v_t,max``. [m/s]

    Raises
    ------
    ValueError
        If ``transmission_accuracy`` is outside ``[5, 11]`` or ``form`` is
        not one of the two.

    Examples
    --------
    ``Q_v = 11``: ``B = 0.25``, ``A = 92``, ``v_t,max = 100^2/200 = 50 m/s``
    (``10000 ft/min = 50.8 m/s`` in the inch form).
    """
    form = _agma_form(form)
    quality = _agma_quality(transmission_accuracy)
    a, _ = _agma_2001_coefficients(quality)
    square = (a + (quality - 3.0)) ** 2
    return square / 200.0 if form == "metric" else square * FOOT_PER_MINUTE


def agma_2001_dynamic_factor(pitch_line_velocity, transmission_accuracy, *, form="metric"):
    """Dynamic factor of ANSI/AGMA 2001-D04 / 2101-D04.

    Implements::

        K_v = ((A + sqrt(200 v_t)) / A)^B,   v_t in m/s      (2101-D04, form="metric")
        K_v = ((A + sqrt(V_t)) / A)^B,       V_t in ft/min   (2001-D04, form="inch")
        A   = 50 + 56 (1 - B)
        B   = 0.25 (12 - Q_v)^0.667

    The metric standard rounds 196.85 (ft/min per m/s) to 200, so the two
    forms differ slightly (0.2 % in ``K_v`` in Shigley's example below);
    ``form="inch"`` converts ``v_t`` to ft/min exactly and reproduces the
    inch-unit worked examples.  D04 writes ``B = 0.25 (A_v - 5.0)^0.667``
    with the transmission accuracy level ``A_v = 17 - Q_v``; the
    quality-number form here is Shigley's Eqs. (14-27), (14-28).  ``Q_v``
    (and ``A_v``) come from ANSI/AGMA 2015-1 (formerly 2000-A88 quality
    numbers): the higher ``Q_v``, the more accurate the gears and the
    smaller ``K_v``.

    Convention: **multiplies the load (Kv >= 1)**: ``W_d = K_v W``.

    Parameters
    ----------
    pitch_line_velocity : array_like
        Pitch line velocity ``v_t``, ``>= 0``. [m/s]
    transmission_accuracy : array_like
        Quality number ``Q_v`` in ``[5, 11]`` (``A_v = 17 - Q_v`` in
        ``[6, 12]``). [-]
    form : {"metric", "inch"}
        ``"metric"`` (default) for ANSI/AGMA 2101-D04, ``"inch"`` for
        2001-D04.

    Returns
    -------
    ndarray
        ``K_v >= 1``. [-]

    Raises
    ------
    ValueError
        If ``pitch_line_velocity`` is negative, ``transmission_accuracy``
        is outside the standard's range ``[5, 11]``, or ``form`` is not one
        of the two.

    Warns
    -----
    ValidityWarning
        Where ``v_t`` exceeds :func:`agma_2001_max_velocity`, the largest
        velocity the standard gives the formula for at that accuracy.

    Examples
    --------
    Shigley's Example 14-4 (9th and 10th ed.): ``Q_v = 6``, 17-tooth pinion,
    10 teeth/in, 1800 rpm, ``V = 801.1 ft/min``: ``B = 0.8255``,
    ``A = 59.77``, ``K_v = ((59.77 + 28.30)/59.77)^0.8255 = 1.377``
    (``form="inch"``; the metric form gives 1.380).
    """
    form = _agma_form(form)
    velocity = non_negative(pitch_line_velocity, "pitch_line_velocity", "m/s", " (give the magnitude of the speed)")
    quality = _agma_quality(transmission_accuracy)
    a, b = _agma_2001_coefficients(quality)
    if form == "metric":
        speed_term = np.sqrt(200.0 * velocity)  # 2101-D04, v_t in m/s
        v_max = (a + (quality - 3.0)) ** 2 / 200.0
    else:
        speed_term = np.sqrt(velocity / FOOT_PER_MINUTE)  # 2001-D04, V_t in ft/min
        v_max = (a + (quality - 3.0)) ** 2 * FOOT_PER_MINUTE
    warn_unless_valid(
        velocity <= v_max,
        "pitch_line_velocity exceeds v_t,max = [A + (Q_v - 3)]^2 (ft/min, or /200 in m/s), the largest velocity "
        "ANSI/AGMA 2001-D04 gives its dynamic factor for at this accuracy (pitch_line_velocity / v_t,max shown)",
        velocity / v_max,
    )
    return ((a + speed_term) / a) ** b
