"""What the rooms of :mod:`gearlib.geometry` share to refuse or accept a gear with a caveat.

The warnings a gear or a pair gives (:class:`GeometryWarning`,
:class:`UndercutWarning`), the error for a parameter that breaks a rule
(:class:`GearInputError`), and the helpers :mod:`gearlib.geometry.gear` and
:mod:`gearlib.geometry.pair` build their messages with.
"""

from __future__ import annotations

import numpy as np

__all__ = ["GeometryWarning", "UndercutWarning", "GearInputError", "check", "is_finite_number", "short_value"]


class GeometryWarning(UserWarning):
    """A gear or gear pair is accepted with a caveat about its geometry.

    The text says what was found (with its numbers) and what gearlib
    assumes; :attr:`SpurGear.notes` and :attr:`GearPair.notes` hold the same
    texts, for a readout that shows them.
    """


class UndercutWarning(GeometryWarning):
    """A gear is undercut by its generating rack, but keeps its active profile.

    Raised as a warning when the gear is built; :class:`GearPair` turns it
    into an error when the undercut reaches the mating gear's contact (see
    :func:`generated_form_point`).
    """


class GearInputError(ValueError):
    """A gear or gear-pair parameter breaks a rule.

    Parameters
    ----------
    parameter : str
        Name of the offending parameter as used in case files
        (``"teeth"``, ``"profile_shift"``, ...).
    message : str
        What rule was broken and the value that was received.
    gear : str or None
        ``"pinion"``, ``"gear"``, or None for a pair-level problem.
    """

    def __init__(self, parameter: str, message: str, gear: str | None = None):
        self.parameter = parameter
        self.gear = gear
        self.detail = message
        where = f"{gear}.{parameter}" if gear else parameter
        super().__init__(f"{where}: {message}")


def check(condition: bool, parameter: str, message: str, gear: str | None = None) -> None:
    """Raise :class:`GearInputError` ``(parameter, message, gear)`` unless ``condition`` holds."""
    if not condition:
        raise GearInputError(parameter, message, gear)


def is_finite_number(value) -> bool:
    """True for a finite real number (False for None, NaN, inf and non-numbers)."""
    try:
        return bool(np.isfinite(float(value)))
    except (TypeError, ValueError, OverflowError):
        return False


def short_value(value) -> str:
    """A value for an error message, short whatever it is (``:.4g`` for numbers)."""
    try:
        return f"{float(value):.4g}"
    except (TypeError, ValueError, OverflowError):
        return repr(value)[:40]
