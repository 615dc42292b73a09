"""Contact cases of the mesh (Eqs. III.3-III.10).

``x > 0``: the drive flanks in contact; ``-B_h <= x <= 0``: separated;
``x < -B_h``: back-side contact.  A substep whose end is in another case
than its start is split at the crossing by the compiled period map
(:func:`gearlib.dynamics.kernel._switching_step`).
"""

from __future__ import annotations

from numba import njit

CONTACT, SEPARATED, BACK_SIDE = 0, 1, 2
X = 1  # index of the mesh deflection in y


@njit(cache=True)
def _mode_of(x: float, backlash: float) -> int:
    """The contact case of mesh deflection ``x`` [m] with backlash ``backlash`` [m] (compiled: the period map calls it)."""
    if x > 0.0:
        return CONTACT
    if x >= -backlash:
        return SEPARATED
    return BACK_SIDE
