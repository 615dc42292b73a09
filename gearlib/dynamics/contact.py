"""Contact modes of the mesh, pair by pair (Eqs. III.3-III.10, generalized), and the force law.

Each tooth pair ``i`` in mesh has its stiffness ``k_i`` and its separation
``e_i``: the sum of both teeth's profile deviations at its contact position
(positive where material is removed).  The pair touches while the mesh
deflection ``x`` exceeds ``e_i`` (the report's displacement criterion of
Eq. III.3, applied to each pair; with ``e_i = 0`` for every pair it is the
report's ``x > 0`` for the whole mesh) and then carries
``W_i = k_i (x - e_i) + c_i x'``; otherwise it carries nothing.  The back
flanks strike as a whole mesh when ``x < -B_h`` (Eq. III.9, sign corrected).

The modes are ordered along ``x``, so that neighbouring modes differ by one:
:data:`BACK_SIDE` (``x < -B_h``), :data:`SEPARATED` (no pair touches) and
``CONTACT + c - 1`` for ``c = 1 .. P`` pairs in contact.  In interval ``j``
the thresholds between the modes are ``-B_h`` and the interval's in-mesh
separations in ascending order (``thresholds[j]``, padded with ``+inf`` for
the pairs out of mesh), so the mode of ``x`` is one count.  A substep whose
end is in another mode than its start is split at each threshold it crosses
by the compiled period map (:func:`gearlib.dynamics.kernel._switching_step`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

BACK_SIDE, SEPARATED, CONTACT = 0, 1, 2
"""Mode numbers: back-side contact, separated, and the first drive-side contact mode (one pair touching);
mode ``CONTACT + c - 1`` has ``c`` pairs in contact. [-]"""
X = 1  # index of the mesh deflection in y


def mode_count(pairs: int) -> int:
    """Number of contact modes of a mesh of ``pairs`` rows: back side, separated, and 1 .. ``pairs`` in contact. [-]"""
    return CONTACT + pairs


@njit(cache=True)
def mode_of(x: float, thresholds, backlash: float) -> int:
    """The contact mode of mesh deflection ``x`` [m]: ``thresholds`` are the interval's separations, ascending,
    ``+inf`` for pairs out of mesh [m]; ``backlash`` ``B_h`` [m] (compiled: the period map calls it)."""
    if x < -backlash:
        return BACK_SIDE
    touching = 0
    for threshold in thresholds:
        if x > threshold:
            touching += 1
    return SEPARATED + touching


@njit(cache=True)
def threshold_between(lower_mode: int, thresholds, backlash: float) -> float:
    """The deflection [m] at which mode ``lower_mode`` gives way to the mode above it."""
    if lower_mode == BACK_SIDE:
        return -backlash
    return thresholds[lower_mode - SEPARATED]


@njit(cache=True)
def mode_beyond(target: float, rising: bool, thresholds, backlash: float) -> int:
    """The mode just above (``rising``) or just below threshold ``target`` [m]: past every threshold equal to it
    (``thresholds`` [m] and ``backlash`` [m] as :func:`mode_of`'s; compiled: a switching substep enters it)."""
    if not rising and target <= -backlash:
        return BACK_SIDE
    touching = 0
    for threshold in thresholds:
        if threshold < target or (rising and threshold == target):
            touching += 1
    return SEPARATED + touching


def sorted_thresholds(pair_stiffness: np.ndarray, pair_separation: np.ndarray) -> np.ndarray:
    """Each interval's separations of the pairs in mesh (``k_i > 0``), ascending, ``+inf`` for the others.

    Parameters
    ----------
    pair_stiffness, pair_separation : ndarray, shape (P, n)
        [N/m], [m]

    Returns
    -------
    ndarray, shape (n, P)
        [m]
    """
    return np.sort(np.where(pair_stiffness > 0, pair_separation, np.inf), axis=0).T.copy()


def modes_of(x: np.ndarray, thresholds: np.ndarray, backlash: float) -> np.ndarray:
    """:func:`mode_of` of many deflections ``x`` [m] (shape (...,)), with ``thresholds`` of shape (..., P) [m]."""
    touching = (x[..., None] > thresholds).sum(axis=-1)
    return np.where(x < -backlash, BACK_SIDE, SEPARATED + touching)


def pair_forces(x, velocity, pair_stiffness, pair_damping, pair_separation, backlash):
    """Each pair's mesh force under the per-pair contact law. [N]

    Drive side (``x >= -B_h``): pair ``i`` in mesh (``k_i > 0``) carries
    ``W_i = k_i (x - e_i) + c_i x'`` while ``x > e_i`` and nothing
    otherwise (Eqs. III.3-III.4 applied to each pair).  Back side
    (``x < -B_h``, Eq. III.9 with its sign corrected): the whole mesh force
    ``K_g (x + B_h) + C_g x'`` shared by stiffness, ``k_i (x + B_h) + c_i x'``.

    Parameters
    ----------
    x, velocity : array_like, shape (...)
        Mesh deflection [m] and its rate [m/s].
    pair_stiffness, pair_damping, pair_separation : array_like, shape (P, ...)
        ``k_i`` [N/m], ``c_i`` [N s/m] and ``e_i`` [m] of each pair at each state.
    backlash : float
        ``B_h``. [m]

    Returns
    -------
    ndarray, shape (P, ...)
        [N]
    """
    x, velocity = np.asarray(x, dtype=float), np.asarray(velocity, dtype=float)
    in_mesh = np.asarray(pair_stiffness) > 0
    drive = in_mesh & (x > pair_separation) & (x >= -backlash)
    back = in_mesh & (x < -backlash)
    damping_force = pair_damping * velocity
    return np.where(drive, pair_stiffness * (x - pair_separation) + damping_force,
                    np.where(back, pair_stiffness * (x + backlash) + damping_force, 0.0))


@njit(cache=True)
def pair_force(x, velocity, stiffness, damping, separation, backlash):
    """One pair's force under the per-pair contact law, as :func:`pair_forces` (the same operations in the same order;
    compiled: the recorded periods' forces, :func:`gearlib.dynamics.kernel.recorded_forces`). [N]

    Parameters
    ----------
    x, velocity : float
        Mesh deflection [m] and its rate [m/s].
    stiffness, damping, separation : float
        The pair's ``k_i`` [N/m], ``c_i`` [N s/m] and ``e_i`` [m].
    backlash : float
        ``B_h``. [m]
    """
    if stiffness > 0:
        damping_force = damping * velocity
        if x > separation and x >= -backlash:
            return stiffness * (x - separation) + damping_force
        if x < -backlash:
            return stiffness * (x + backlash) + damping_force
    return 0.0


def static_contact(pair_stiffness, pair_separation, transmitted_load: float):
    """The static limit of the per-pair law: the deflection that carries the load, and each pair's share.

    Solves ``sum_i k_i max(delta - e_i, 0) = W`` in each interval (the
    loaded static transmission error ``delta``) exactly, by the static
    load sharing of :func:`gearlib.mesh.static_load_sharing` (the same law,
    so the dynamics' static limit is the mesh's static load sharing by
    construction).  With every ``e_i = 0`` this is ``delta = W / K_g`` and
    the load shares ``k_i / K_g`` (Eqs. II.49-II.50 without errors).

    Parameters
    ----------
    pair_stiffness, pair_separation : array_like, shape (P, n)
        ``k_i`` (zero out of mesh) [N/m] and ``e_i`` [m]; every interval has a pair in mesh.
    transmitted_load : float
        ``W``, ``> 0``. [N]

    Returns
    -------
    deflection : ndarray, shape (n,)
        ``delta``. [m]
    pair_load : ndarray, shape (P, n)
        ``k_i max(delta - e_i, 0)``; zero out of mesh; each column sums to ``W``. [N]
    """
    from ..mesh import static_load_sharing  # the one solution of the law, the mesh's static load sharing

    k = np.asarray(pair_stiffness, dtype=float)
    load, deflection = static_load_sharing(k, pair_separation, k > 0, transmitted_load)
    return deflection, load
