"""What the dynamic factors of :mod:`gearlib.ratings` share: input checks, the pitch line velocity and the two
conventions of ``K_v`` (:func:`load_multiplier`).

The checks are public so that every room of the package uses the same ones: each raises a ``ValueError`` that names
the parameter, the rule and the offending values (``gearlib._checks.require``), or warns with
:class:`~gearlib.lubrication.ValidityWarning` where a formula is used outside its range.
"""

from __future__ import annotations

import numpy as np

from .._checks import require, warn_unless
from ..lubrication import ValidityWarning
from . import CONVENTIONS, FOOT_PER_MINUTE


# ---------------------------------------------------------------------------
# Input checks
# ---------------------------------------------------------------------------


def warn_unless_valid(ok, message: str, value, stacklevel: int = 3) -> None:
    """Warn with :class:`~gearlib.lubrication.ValidityWarning` where ``ok`` is False, quoting the offending values."""
    warn_unless(ok, message, value, ValidityWarning, stacklevel=stacklevel)


def as_float(value, name: str) -> np.ndarray:
    """``value`` as a float array; a ``ValueError`` naming ``name`` where it is not a number or not finite."""
    try:
        value = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number or an array of numbers; got {value!r}") from None
    require(np.isfinite(value), name, "finite", value)
    return value


def positive(value, name: str, unit: str) -> np.ndarray:
    """:func:`as_float`, checked ``> 0``: ``"<name> must be > 0 <unit>; got ..."`` otherwise."""
    value = as_float(value, name)
    require(value > 0, name, f"> 0 {unit}".rstrip(), value)
    return value


def non_negative(value, name: str, unit: str, hint: str = "") -> np.ndarray:
    """:func:`as_float`, checked ``>= 0``: ``"<name> must be >= 0 <unit><hint>; got ..."`` otherwise."""
    value = as_float(value, name)
    require(value >= 0, name, f">= 0 {unit}".rstrip() + hint, value)
    return value


def float_or_array(value):
    """A Python float for a 0-d result, the array otherwise."""
    value = np.asarray(value)
    return float(value) if value.ndim == 0 else value


# ---------------------------------------------------------------------------
# Speed
# ---------------------------------------------------------------------------


def pitch_line_velocity(pitch_radius, speed_rpm):
    """Pitch line velocity ``V = R omega`` of a gear.

    Parameters
    ----------
    pitch_radius : array_like
        Pitch (reference) radius ``R``, ``> 0``. [m]
    speed_rpm : array_like
        Rotational speed ``n``, ``>= 0`` (its magnitude). [rpm]

    Returns
    -------
    ndarray
        Pitch line velocity ``V = 2 pi n R / 60``. [m/s]

    Raises
    ------
    ValueError
        If ``pitch_radius`` is not positive or ``speed_rpm`` is negative.

    Examples
    --------
    The report's gears (pitch radius 2.25 in) at 1000 rpm:
    ``2 pi 1000/60 x 0.05715 m = 5.985 m/s = 1178.1 ft/min``.
    """
    radius = positive(pitch_radius, "pitch_radius", "m")
    speed = non_negative(speed_rpm, "speed_rpm", "rpm", " (give the magnitude of the speed)")
    return radius * speed * (2.0 * np.pi / 60.0)


def feet_per_minute(pitch_line_velocity, name: str = "pitch_line_velocity") -> np.ndarray:
    """A pitch line velocity [m/s], checked ``>= 0`` (its magnitude), in ft/min, the unit of the empirical formulas. [ft/min]"""
    velocity = non_negative(pitch_line_velocity, name, "m/s", " (give the magnitude of the speed)")
    return velocity / FOOT_PER_MINUTE


# ---------------------------------------------------------------------------
# The two conventions
# ---------------------------------------------------------------------------


def load_multiplier(factor, convention):
    """Dynamic load over static load, ``W_d / W``, from a dynamic factor of either convention.

    The one quantity all the factors of this module can be plotted as, and
    the report's own "dynamic factor" (§III.3.1).

    Parameters
    ----------
    factor : array_like
        A dynamic factor ``K_v``. [-]
    convention : {"divides", "multiplies"}
        ``"divides"`` for the 1927/1959 AGMA factors, which **divide the
        load (Kv < 1)**, ``W_d = W / K_v``: then ``factor`` must be in
        ``(0, 1]`` and the result is ``1 / K_v``.  ``"multiplies"`` for
        today's AGMA and ISO factors, which **multiply the load
        (Kv >= 1)**, ``W_d = K_v W``: then ``factor`` must be ``> 0`` and is
        returned as it is (ISO 6336-1 may give ``K_v < 1`` above
        resonance).

    Returns
    -------
    ndarray
        ``W_d / W``. [-]

    Raises
    ------
    ValueError
        If ``convention`` is not one of the two, or ``factor`` is outside
        the range of its convention (a factor above 1 said to divide the
        load is most likely a factor that multiplies it).
    """
    if not isinstance(convention, str) or convention not in CONVENTIONS:
        raise ValueError(f"convention must be 'divides' (Kv < 1) or 'multiplies' (Kv >= 1); got {convention!r}")
    factor = as_float(factor, "factor")
    if convention == "divides":
        require(
            (factor > 0) & (factor <= 1),
            "factor",
            "in (0, 1] for the 'divides' convention (W_d = W / Kv); a factor above 1 probably "
            "multiplies the load (use convention='multiplies')",
            factor,
        )
        return 1.0 / factor
    require(factor > 0, "factor", "> 0 for the 'multiplies' convention (W_d = Kv W)", factor)
    return factor * 1.0
