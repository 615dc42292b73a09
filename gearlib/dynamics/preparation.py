"""The speed-independent preparation of a system: its equations' matrices, generators, static state and eigenbasis.

Every speed of a sweep solves the same linear pieces, only over other
durations: the generators of each contact mode and interval (Eqs.
III.1-III.10 in the relative coordinates ``y``, augmented to ``[y, y', 1]``),
one balancing of them for the matrix exponentials, the contact mode of each
interval in the static state and that state, the eigendecompositions of
the generators in those modes (:class:`ContactEigenbasis`, from which every
speed's in-contact propagators follow), and the pair laws and tables a
recorded period is worked out with.  :class:`SystemPreparation` holds them,
each computed once, the first time a solve needs it.

Its one owner is the system: :attr:`gearlib.dynamics.GearSystem.preparation`
makes it on first use and keeps it, so that data flows one way, from the
system through its preparation to the propagators
(:mod:`gearlib.dynamics.propagation`) and the solvers above them; nothing
below writes to the (frozen) system.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from .. import dynamics  # the package: its module settings are read at call time
from .contact import BACK_SIDE, CONTACT, SEPARATED, X, mode_count, static_contact
from .kernel import generator_balancing

# ---------------------------------------------------------------------------
# The linear pieces: matrices and generators of each contact case
# ---------------------------------------------------------------------------


def equation_matrices(system):
    """The constant parts of the equations of motion ``y'' = f0 - P y - Q y' - h W`` (Eq. III.1 in ``y``).

    Parameters
    ----------
    system : GearSystem

    Returns
    -------
    b : ndarray, shape (3, 4)
        ``D J^-1``: the map from the four torques [N m] to ``y''``; [1/(kg m^2)] in the shaft twists' rows,
        [1/(kg m)] in the mesh deflection's.
    f0 : ndarray, shape (3,)
        The input and load torques' part of ``y''``. [rad/s^2, m/s^2, rad/s^2]
    p, q : ndarray, shape (3, 3)
        The shafts' stiffness and damping terms. [1/s^2], [1/s]
    h0 : ndarray, shape (3,)
        The direction of the mesh force ``W`` [N] in ``y''``, without friction. [1/(kg m), 1/kg, 1/(kg m)]
    """
    rb1, rb2, rho = system.pinion_base_radius, system.gear_base_radius, system.base_radius_ratio
    j = np.array([system.motor_inertia, system.pinion_inertia, system.gear_inertia, system.load_inertia])
    d = np.array([[1.0, -1.0, 0.0, 0.0], [0.0, rb1, -rb2, 0.0], [0.0, 0.0, 1.0, -1.0]])
    b = d / j  # D J^-1
    k1, k2 = system.input_shaft_stiffness, system.output_shaft_stiffness
    c1, c2 = system.shaft_dampings
    s_k = np.array([[k1, 0, 0], [-k1, 0, 0], [0, 0, k2], [0, 0, -k2]], dtype=float)
    s_c = np.array([[c1, 0, 0], [-c1, 0, 0], [0, 0, c2], [0, 0, -c2]], dtype=float)
    f0 = b @ (system.input_torque * np.array([1.0, 0.0, 0.0, -1.0 / rho]))
    g = np.array([0.0, rb1, -rb2, 0.0])
    return b, f0, b @ s_k, b @ s_c, b @ g


def mesh_vectors(system, b, h0):
    """``h_ij`` for each pair and interval: the direction of pair ``i``'s force in ``y''``, friction torques included.

    Whole-mesh friction factors (shape (n,)) give every pair the same vector.

    Parameters
    ----------
    system : GearSystem
    b, h0 : ndarray
        As :func:`equation_matrices` gives them.

    Returns
    -------
    ndarray, shape (P, n, 3)
        [1/kg]
    """
    mesh = system.mesh
    n, pairs = mesh.intervals, mesh.pairs
    if system.friction is None:
        return np.broadcast_to(h0, (pairs, n, 3)).copy()
    a1, a2 = (np.broadcast_to(a, (pairs, n)) for a in system.friction)
    rho = system.base_radius_ratio
    # external friction torques [0, a1, a2, -(a1/rho + a2)] W_i move to the left-hand side
    ext = np.stack([np.zeros((pairs, n)), a1, a2, -(a1 / rho + a2)], axis=-1)
    return h0 - ext @ b.T


def _touching_order(system) -> np.ndarray:
    """The order in which the pairs of each interval touch, by their separations (pairs out of mesh last), shape (P, n)."""
    mesh = system.mesh
    return np.argsort(np.where(mesh.contact_stiffness > 0, mesh.contact_separation, np.inf), axis=0, kind="stable")


def _touching_force_vectors(system, b, h0):
    """The mesh terms of y'' with ``c = 0 .. P`` pairs touching, each shape (P + 1, n, 3).

    In each interval the pairs in mesh touch in the order of their
    separations (:attr:`MeshStiffnessCurve.thresholds`), so with ``c`` of
    them touching pair ``i`` carries ``k_i (x - e_i) + c_i x'`` along its
    own direction ``h_i`` (:func:`mesh_vectors`: the mesh vector with that
    pair's friction torques), and the mesh terms of y'' are
    ``-(sum h_i k_i) x - (sum h_i c_i) x' + sum h_i k_i e_i`` over the first
    ``c`` pairs (Eqs. III.3-III.4 pair by pair; ``c_i`` from
    :meth:`MeshStiffnessCurve.pair_damping`).  Rows beyond an interval's
    pairs in mesh repeat its last sum.  Returns the three sums: the
    generator's terms in ``x``, in ``x'`` and its constant column.
    """
    mesh = system.mesh
    k, e = mesh.contact_stiffness, mesh.contact_separation
    c = mesh.pair_damping(system.mesh_damping)
    h = mesh_vectors(system, b, h0)  # (P, n, 3)
    order = _touching_order(system)

    def cumulative(values):  # values (P, n) -> (P + 1, n, 3)
        terms = np.take_along_axis(h * values[..., None], order[..., None], axis=0)
        return np.concatenate([np.zeros((1, mesh.intervals, 3)), np.cumsum(terms, axis=0)])
    return cumulative(k), cumulative(c), cumulative(np.where(k > 0, k * e, 0.0))


def mode_generators(system, mode: int) -> np.ndarray:
    """The augmented generators of ``d/dt [y, y', 1]`` in one contact mode (:mod:`gearlib.dynamics.contact`), each interval's.

    Drive side, ``c = mode - SEPARATED`` pairs touching: each touching
    pair's force acts along the mesh vector with its own friction torques
    (:func:`_touching_force_vectors`); back side: ``K_g (x + B_h) + C_g x'``
    without friction; separated: no mesh force.

    Parameters
    ----------
    system : GearSystem
    mode : int
        The contact mode, from ``BACK_SIDE`` to ``CONTACT + P - 1``. [-]

    Returns
    -------
    ndarray, shape (n, 7, 7)
        Entries in [1/s^2] (stiffness), [1/s] (damping), [-] (``dy/dt = y'``) and, in the last column,
        [rad/s^2, m/s^2].
    """
    b, f0, p, q, h0 = equation_matrices(system)
    n = system.mesh.intervals
    a = np.zeros((n, 7, 7))
    a[:, 0:3, 3:6] = np.eye(3)
    a[:, 3:6, 0:3] = -p
    a[:, 3:6, 3:6] = -q
    a[:, 3:6, 6] = f0
    if mode == BACK_SIDE:
        h = np.repeat(h0[None, :], n, axis=0)
        k = system.mesh.stiffness
        a[:, 3:6, X] -= h * k[:, None]
        a[:, 3:6, 3 + X] -= h * system.mesh_damping
        a[:, 3:6, 6] -= h[:, :] * (k * system.backlash)[:, None]
    elif mode >= CONTACT:
        stiffness, damping, offset = (values[mode - SEPARATED] for values in _touching_force_vectors(system, b, h0))
        a[:, 3:6, X] -= stiffness
        a[:, 3:6, 3 + X] -= damping
        a[:, 3:6, 6] += offset
    return a


# ---------------------------------------------------------------------------
# The preparation: what every speed shares, computed once
# ---------------------------------------------------------------------------


class SystemPreparation:
    """The speed-independent parts of the solves of one :class:`gearlib.dynamics.GearSystem`, each computed once.

    Each member is computed the first time it is read and kept
    (:func:`functools.cached_property`); they are shared by every solve of
    the system, at every speed.  Made and kept by
    :attr:`gearlib.dynamics.GearSystem.preparation`, their one owner.  The
    arrays are the solvers' own: read them, do not write to them.

    Parameters
    ----------
    system : GearSystem
        The system prepared.
    """

    def __init__(self, system):
        self.system = system

    @functools.cached_property
    def schedule(self) -> np.ndarray:
        """The contact mode of each interval in the static state, shape (n,) of int. [-]

        The deflection that carries the transmitted load under the per-pair law
        (:func:`gearlib.dynamics.contact.static_contact`, the loaded static
        transmission error) decides which pairs touch.  With zero separations
        every pair in mesh touches.  The batched linear solve and the first
        guess of Newton's method follow this schedule.
        """
        mesh = self.system.mesh
        deflection, _ = static_contact(mesh.contact_stiffness, mesh.contact_separation, self.system.transmitted_load)
        return (SEPARATED + (deflection[:, None] > mesh.thresholds).sum(axis=1)).astype(np.int64)

    @functools.cached_property
    def static_state(self) -> np.ndarray:
        """Equilibrium under the mean loads, ``[y, y', 1]``, shape (7,) [m, m/s, -]: each interval in its static mode
        (:attr:`schedule`), with the mean of their stiffness and friction.

        :func:`gearlib.dynamics.static_state` gives a copy.
        """
        b, f0, p, q, h0 = equation_matrices(self.system)
        touching = self.schedule - SEPARATED
        stiffness, _, offset = (np.take_along_axis(values, touching[None, :, None], axis=0)[0]
                                for values in _touching_force_vectors(self.system, b, h0))
        stiff = p.copy()
        stiff[:, X] += stiffness.mean(axis=0)
        y = np.linalg.solve(stiff, f0 + offset.mean(axis=0))
        return np.concatenate([y, np.zeros(3), [1.0]])

    @functools.cached_property
    def static_magnitudes(self) -> np.ndarray:
        """``|y|`` of the static state plus a thousandth of the static deflection, shape (3,): the scales of ``y`` in the
        solver's convergence tests (:func:`gearlib.dynamics.state_scales`). [m]"""
        return np.abs(self.static_state[:3]) + self.system.static_deflection() * 1e-3

    @functools.cached_property
    def generators(self) -> np.ndarray:
        """The generators of every contact mode and interval (:func:`mode_generators`), shape (P + 2, n, 7, 7). [1/s]"""
        with np.errstate(over="ignore", invalid="ignore"):
            return np.stack([mode_generators(self.system, mode) for mode in range(mode_count(self.system.mesh.pairs))])

    @functools.cached_property
    def generator_balance(self) -> np.ndarray:
        """One balancing of every generator (:func:`gearlib.dynamics.kernel.generator_balancing` of the first interval's
        in its static mode: the generators share their units and sizes), shape (7,). [-]"""
        return generator_balancing(np.ascontiguousarray(self.generators[self.schedule[0], 0]))

    @functools.cached_property
    def separated_generator(self) -> "np.ndarray | None":
        """The generator of the separated mode, the same in every interval (no mesh force acts), shape (7, 7), or None
        if it is not finite. [1/s]"""
        generator = self.generators[SEPARATED, 0]
        return generator if np.all(np.isfinite(generator)) else None

    @property
    def schedule_generators(self) -> np.ndarray:
        """The generator of each interval in its static contact mode (:attr:`schedule`), shape (n, 7, 7). [1/s]"""
        return self.generators[self.schedule, np.arange(self.system.mesh.intervals)]

    @functools.cached_property
    def contact_basis(self) -> "ContactEigenbasis | None":
        """The :class:`ContactEigenbasis` of the :attr:`schedule_generators`, or None where it cannot serve."""
        with np.errstate(over="ignore", invalid="ignore"):
            a = self.schedule_generators
        return ContactEigenbasis.of(a)

    @functools.cached_property
    def schedule_bounds(self) -> tuple:
        """The deflections between which each interval is in its static mode: ``(low, high)``, each shape (n,). [m]

        Mode ``BACK_SIDE`` is ``x < -B_h``, ``SEPARATED`` is ``-B_h <= x <= e_1`` and
        mode ``SEPARATED + t`` is ``e_t < x <= e_(t+1)`` (``e`` the interval's
        ascending thresholds, ``e_(P+1) = +inf``), as :func:`gearlib.dynamics.contact.modes_of`;
        whether an end itself belongs is left to the full test
        (:func:`gearlib.dynamics.propagation.keeps_schedule`).
        """
        s = self.system
        n = s.mesh.intervals
        edges = np.concatenate([np.full((n, 1), -np.inf), np.full((n, 1), -s.backlash), s.mesh.thresholds, np.full((n, 1), np.inf)], axis=1)
        mode = self.schedule  # BACK_SIDE 0 lies between edges 0 and 1, mode k between edges k and k + 1
        rows = np.arange(n)
        return edges[rows, mode], edges[rows, mode + 1]

    @functools.cached_property
    def pair_laws(self) -> tuple:
        """Each pair's contact stiffness [N/m], damping [N s/m] and separation [m] in each interval, each shape (P, n)."""
        mesh = self.system.mesh
        return mesh.contact_stiffness, mesh.pair_damping(self.system.mesh_damping), mesh.contact_separation

    @functools.cached_property
    def contiguous_pair_laws(self) -> tuple:
        """:attr:`pair_laws`, each a C-ordered float array (P, n), for the compiled functions. [N/m, N s/m, m]"""
        return tuple(np.ascontiguousarray(a, dtype=float) for a in self.pair_laws)

    @functools.cached_property
    def response_tables(self) -> tuple:
        """What :func:`gearlib.dynamics.response.recorded_response` needs of the system besides the recording.

        Returns
        -------
        separation : ndarray, shape (P, n)
            Each pair's ``e_i``, C-ordered. [m]
        thresholds : ndarray, shape (n, P)
            The mode thresholds, C-ordered. [m]
        tooth_b : ndarray of int, shape (b,)
            The intervals in which pair b continues the followed tooth's engagement (none without a tooth path).
        tooth_roll : ndarray or None
            The followed tooth's pinion roll angles (read-only: every response shares it), or None. [rad]
        """
        s = self.system
        mesh = s.mesh
        separation = np.ascontiguousarray(mesh.contact_separation, dtype=float)
        thresholds = np.ascontiguousarray(mesh.thresholds, dtype=float)
        tooth_b, tooth_roll = np.zeros(0, dtype=np.int64), None
        if s.tooth_path is not None and mesh.pairs >= 2:
            roll_a, roll_b, in_b = s.tooth_path
            tooth_b = np.flatnonzero(in_b).astype(np.int64)
            tooth_roll = np.concatenate([roll_a, roll_b[in_b]])
            tooth_roll.setflags(write=False)
        return separation, thresholds, tooth_b, tooth_roll


# ---------------------------------------------------------------------------
# The eigenbasis of the static modes, shared by every speed
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class ContactEigenbasis:
    """Eigendecompositions of the generators of every interval in its static contact mode (speed-independent).

    In its static mode (:attr:`SystemPreparation.schedule`;
    with perfect involutes, every pair in mesh touching) the equations of
    interval ``j`` are ``z' = A_j z`` with
    ``A_j = V_j diag(lambda_j) V_j^-1``, so its propagator over any duration
    ``t`` is ``V_j diag(exp(lambda_j t)) V_j^-1``: one decomposition serves
    every speed of a sweep.  ``transfer[j] = V_j^-1 V_(j-1)`` carries the
    modal coordinates across the stiffness step from interval ``j - 1`` to ``j``.
    """

    eigenvalues: np.ndarray  # (n, 7) complex
    vectors: np.ndarray  # (n, 7, 7) complex
    inverses: np.ndarray  # (n, 7, 7) complex
    transfer: np.ndarray  # (n, 7, 7) complex; transfer[0] unused

    @classmethod
    def of(cls, a: np.ndarray) -> "ContactEigenbasis | None":
        """The basis of the generators ``a`` (n, 7, 7) [1/s] of each interval in its static mode
        (:attr:`SystemPreparation.schedule_generators`), or None where it cannot serve (non-finite or nearly
        defective generators)."""
        if not np.all(np.isfinite(a)):
            return None
        try:
            eigenvalues, vectors = np.linalg.eig(a)
            inverses = np.linalg.inv(vectors)
        except np.linalg.LinAlgError:
            return None
        rebuilt = (vectors * eigenvalues[:, None, :]) @ inverses
        error = np.abs(rebuilt - a).max(axis=(1, 2)) / np.abs(a).max(axis=(1, 2))
        if not np.all(error < dynamics.EIGEN_RECONSTRUCTION_TOLERANCE):
            return None
        transfer = np.empty_like(vectors)
        transfer[1:] = inverses[1:] @ vectors[:-1]
        transfer[0] = np.eye(7)
        return cls(eigenvalues, vectors, inverses, transfer)

    @functools.cached_property
    def fastest_rate(self) -> float:
        """Largest ``|lambda|`` over the intervals. [1/s]"""
        return float(np.abs(self.eigenvalues).max())

    @functools.cached_property
    def conjugate_terms(self) -> tuple:
        """The substep propagators' terms, each pair of conjugates taken once: ``(rates, columns, even_rows, odd_rows)``.

        ``exp(A_j t) = Re(V_j diag(exp(lambda_j t)) V_j^-1)`` is a sum of one
        term per eigenvalue, ``Re(g_k v_k w_k^T)`` with ``g_k = exp(lambda_k t)``,
        ``v_k`` column ``k`` of ``V_j`` and ``w_k`` row ``k`` of ``V_j^-1``.
        Where ``lambda_(k+1)`` and ``v_(k+1)`` are the exact conjugates of
        ``lambda_k`` and ``v_k`` (LAPACK's order for a real matrix), so is
        ``g_(k+1) v_(k+1)`` of ``g_k v_k``, and the two terms are one:
        ``Re(g_k v_k) e^T + Im(g_k v_k) o^T`` with ``e = Re(w_k + w_(k+1))`` and
        ``o = Im(w_(k+1) - w_k)``.  Any other eigenvalue is a term with
        ``e = Re w_k`` and ``o = -Im w_k``.  Intervals with fewer terms are
        padded with zero ones (rate 0).

        Returns
        -------
        rates : ndarray, shape (n, R), complex
            Each term's ``lambda_k``. [1/s]
        columns : ndarray, shape (n, R, 7), complex
            Each term's ``v_k``.
        even_rows, odd_rows : ndarray, shape (n, R, 7)
            Each term's ``e`` and ``o``.
        """
        n = self.eigenvalues.shape[0]
        terms = [self._interval_terms(j) for j in range(n)]
        count = max(len(interval) for interval in terms)
        rates = np.zeros((n, count), dtype=complex)
        columns = np.zeros((n, count, 7), dtype=complex)
        even_rows, odd_rows = np.zeros((n, count, 7)), np.zeros((n, count, 7))
        for j, interval in enumerate(terms):
            for r, (rate, column, even, odd) in enumerate(interval):
                rates[j, r], columns[j, r], even_rows[j, r], odd_rows[j, r] = rate, column, even, odd
        return rates, columns, even_rows, odd_rows

    def _interval_terms(self, j: int) -> list:
        """The terms ``(rate, column, even_row, odd_row)`` of interval ``j``'s propagator (:attr:`conjugate_terms`)."""
        lam, vectors, rows = self.eigenvalues[j], self.vectors[j], self.inverses[j]
        terms, k = [], 0
        while k < 7:
            paired = (k + 1 < 7 and lam[k].imag > 0 and lam[k + 1] == np.conj(lam[k])
                      and np.array_equal(vectors[:, k + 1], np.conj(vectors[:, k])))
            if paired:
                terms.append((lam[k], vectors[:, k], rows[k].real + rows[k + 1].real, rows[k + 1].imag - rows[k].imag))
            else:
                terms.append((lam[k], vectors[:, k], rows[k].real, -rows[k].imag))
            k += 2 if paired else 1
        return terms

    def period_map(self, growth: np.ndarray) -> np.ndarray:
        """The period map ``V_(n-1) G_(n-1) T_(n-1) ... T_1 G_0 V_0^-1`` of each speed, shape (S, 7, 7), from each
        interval's modal growth ``G_j`` over a whole interval, ``growth`` (S, n, 7). [-]"""
        n = growth.shape[1]
        modal = growth[:, 0, :, None] * self.inverses[0][None]
        for j in range(1, n):
            modal = growth[:, j, :, None] * (self.transfer[j][None] @ modal)
        return (self.vectors[n - 1][None] @ modal).real

    def interval_starts(self, growth: np.ndarray, z0: np.ndarray) -> np.ndarray:
        """Modal coordinates ``w_j = V_j^-1 z`` at each interval start of the orbits from ``z0`` (S, 7), shape (S, n, 7),
        with ``growth`` (S, n, 7) as in :meth:`period_map`."""
        count, n, _ = growth.shape
        w = np.empty((count, n, 7), dtype=complex)
        w[:, 0] = z0 @ self.inverses[0].T
        for j in range(1, n):
            w[:, j] = (growth[:, j - 1] * w[:, j - 1]) @ self.transfer[j].T
        return w

