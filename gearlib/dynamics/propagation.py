"""Exact propagators over a mesh period: per substep, and batched over intervals and speeds.

:class:`_Propagators` holds the substep exponentials of each contact case and
the work account of a solve; :func:`_period` advances one mesh period (in
the compiled :mod:`gearlib.dynamics.kernel`).  While
the teeth stay in contact the period map is affine, and
:func:`linear_steady_states` solves it for many speeds at once from one
eigendecomposition per interval (:class:`_ContactEigenbasis`).
"""

from __future__ import annotations

import functools
import math
import threading
from contextlib import contextmanager
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .. import dynamics  # the package: its module settings are read at call time
from .contact import SEPARATED, X, mode_count, modes_of, pair_forces
from .kernel import _generator_balancing, exponential, fill_modal_propagators, period_map, recorded_forces
from .response import _linear_responses
from .system import GearSystem, _generators, _kept_on, _load_scale, _scale, _static_schedule


class _WorkCapReached(Exception):
    """Internal: a solve used up :data:`MAX_SUBSTEP_EVALUATIONS`; steady_state turns it into a :class:`WorkCapError`."""


class WorkCapError(ValueError):
    """A solve, search or integration stopped at :data:`gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS`.

    ``speed_rpm`` is where, ``periods`` how many mesh periods it advanced.  The message names the
    function's own arguments; a case run says it in the case's words (a lightly damped mesh, a low speed).
    """

    def __init__(self, speed_rpm: float, periods: int, message: str):
        self.speed_rpm, self.periods = float(speed_rpm), int(periods)
        super().__init__(message)


class _Propagators:
    """Generators and substep propagators of every interval and contact mode, for one substep ``dt``.

    ``tables[mode, j]`` is ``exp(A_mode,j dt)``.  Those of each interval's
    static mode (:func:`gearlib.dynamics.system._static_schedule`) come
    from the system's eigenbasis (shared by every speed) where it is
    accurate, the separated one is a single exponential (no mesh stiffness,
    damping or friction acts, so every interval has the same generator), and
    the rest are filled by the compiled period map when it first needs them
    (``ready`` marks which are there).

    Also the work account of one solve: :meth:`charge` adds substeps and
    raises :class:`_WorkCapReached` beyond ``budget``.
    """

    def __init__(self, system: GearSystem, dt: float, budget: float = math.inf):
        self.system, self.dt = system, dt
        self.budget, self.work, self.periods = budget, 0, 0
        self.generators, self.balance = _all_generators(system), _generator_balance(system)
        self.tables = np.empty(self.generators.shape)  # read only where ready
        self.ready = np.zeros(self.generators.shape[:2], dtype=bool)
        self.schedule, self.thresholds = _static_schedule(system), system.mesh.thresholds
        basis = _contact_basis(system)
        if basis is not None and BASIS_SUBSTEP_PHASE[0] <= basis.fastest_rate * dt <= BASIS_SUBSTEP_PHASE[1]:
            fill_modal_propagators(self.tables, self.ready, self.schedule, *basis.conjugate_terms, float(dt))
        separated = _separated_generator(system)
        if separated is not None:
            self.tables[SEPARATED] = exponential(separated * dt)
            self.ready[SEPARATED] = True

    def charge(self, substeps: int) -> None:
        if self.work + substeps > self.budget:
            raise _WorkCapReached
        self.work += substeps


BASIS_SUBSTEP_PHASE = (1e-2, 1e3)
"""Range of ``max |lambda| dt`` over a substep in which the propagators come from
the eigenbasis.  Its error is about ``cond(V) eps`` against 1 (the size of a
propagator), so over a substep that hardly moves the state (a speed far above
every natural frequency) it would swamp the motion; there, and far below,
matrix exponentials are used. [-]"""


def _contact_basis(system: GearSystem) -> "_ContactEigenbasis | None":
    """The system's :class:`_ContactEigenbasis` (speed-independent: computed once)."""
    return _kept_on(system, "_contact_basis", lambda s: _ContactEigenbasis.of(s))


def _all_generators(system: GearSystem) -> np.ndarray:
    """The generators of every contact mode and interval, shape (P + 2, n, 7, 7) (speed-independent: computed once). [1/s]"""
    def compute(s):
        with np.errstate(over="ignore", invalid="ignore"):
            return np.stack([_generators(s, mode) for mode in range(mode_count(s.mesh.pairs))])
    return _kept_on(system, "_generators", compute)


def _generator_balance(system: GearSystem) -> np.ndarray:
    """One balancing of every generator of the system (:func:`gearlib.dynamics.kernel._generator_balancing`, of the
    first interval's in its static mode: the generators share their units and sizes), computed once, shape (7,). [-]"""
    return _kept_on(system, "_generator_balance",
                    lambda s: _generator_balancing(np.ascontiguousarray(_all_generators(s)[_static_schedule(s)[0], 0])))


def _separated_generator(system: GearSystem) -> "np.ndarray | None":
    """The generator of the separated mode, the same in every interval (no mesh force acts), or None if it is not finite
    (computed once), shape (7, 7). [1/s]"""
    def compute(s):
        generator = _all_generators(s)[SEPARATED, 0]
        return generator if np.all(np.isfinite(generator)) else None
    return _kept_on(system, "_separated_generator", compute)


def _schedule_generators(system: GearSystem) -> np.ndarray:
    """The generator of each interval's static contact mode, shape (n, 7, 7). [1/s]"""
    return _all_generators(system)[_static_schedule(system), np.arange(system.mesh.intervals)]


class _Recording(NamedTuple):
    """One recorded mesh period: at every substep start the state, contact mode and mesh force; each pair's force at each interval end."""

    states: np.ndarray  # (n m, 7)
    modes: np.ndarray  # (n m,)
    loads: np.ndarray  # (n m,) [N]
    end_pair_loads: np.ndarray  # (P, n) [N]: left limits, with each interval's own stiffness


def _period(system, props, z0, m, linear_only=False, record=False, jacobian=True):
    """Advance one mesh period; return the end state, the Jacobian (None without ``jacobian``) and a :class:`_Recording` (None without ``record``).

    The substeps run in the compiled :func:`gearlib.dynamics.kernel.period_map`.
    """
    z, jac, raw = _period_raw(system, props, z0, m, linear_only, record, jacobian)
    return z, jac, None if raw is None else _recording_of(system, m, raw)


def _period_raw(system, props, z0, m, linear_only=False, record=False, jacobian=True):
    """:func:`_period` with the recording as the kernel wrote it: ``(states, modes, end_states)`` or None.

    (The forces of a recording, :func:`_recording_of`, are worked out only for the period a solve keeps.)
    """
    n = system.mesh.intervals
    props.charge(n * m)
    props.periods += 1
    states = np.empty((n * m if record else 0, 7))
    modes = np.empty(n * m if record else 0, dtype=np.int64)
    end_states = np.empty((n if record else 0, 7))
    z, jac, work = period_map(
        np.ascontiguousarray(z0, dtype=float), props.tables, props.ready, props.generators, props.balance, props.thresholds, props.schedule,
        int(m), float(props.dt),
        float(system.backlash), bool(linear_only), bool(jacobian), bool(record), states, modes, end_states,
        int(dynamics.TAYLOR_TERMS), SWITCH_REFINEMENTS, int(dynamics.SWITCH_EXPONENTIAL_COST),
    )
    props.charge(work)
    return z, jac if jacobian else None, (states, modes, end_states) if record else None


def _recording_of(system, m, raw) -> _Recording:
    """The :class:`_Recording` of a raw one (:func:`_period_raw`): the states and modes, with the forces.

    The forces are :func:`_interval_pair_forces`' of the samples, worked out
    in one compiled pass (:func:`gearlib.dynamics.kernel.recorded_forces`).
    """
    states, modes, end_states = raw
    stiffness, damping, separation = _contiguous_pair_laws(system)
    loads, end_pair_loads = recorded_forces(states, end_states, stiffness, damping, separation, float(system.backlash), int(m))
    return _Recording(states, modes, loads, end_pair_loads)


def _contiguous_pair_laws(system: GearSystem) -> tuple:
    """:func:`_pair_laws`, each C-ordered float arrays (P, n), for the compiled functions (computed once)."""
    return _kept_on(system, "_contiguous_pair_laws", lambda s: tuple(np.ascontiguousarray(a, dtype=float) for a in _pair_laws(s)))


SWITCH_REFINEMENTS = 4
"""Newton refinements of a switch instant on the Taylor series of the exact solution. [-]"""


def _interval_pair_forces(system: GearSystem, x: np.ndarray, v: np.ndarray) -> np.ndarray:
    """:func:`gearlib.dynamics.contact.pair_forces` of deflections ``x`` [m] and rates ``v`` [m/s] of shape (..., n, k):
    ``k`` samples in each of the ``n`` intervals; shape (P, ..., n, k). [N]"""
    stiffness, damping, separation = _pair_laws(system)
    shape = (stiffness.shape[0],) + (1,) * (x.ndim - 2) + (system.mesh.intervals, 1)
    return pair_forces(x, v, stiffness.reshape(shape), damping.reshape(shape), separation.reshape(shape), system.backlash)


def _pair_laws(system: GearSystem) -> tuple:
    """Each pair's contact stiffness [N/m], damping [N s/m] and separation [m] in each interval, each (P, n) (computed once)."""
    def compute(s):
        mesh = s.mesh
        return mesh.contact_stiffness, mesh.pair_damping(s.mesh_damping), mesh.contact_separation
    return _kept_on(system, "_pair_laws", compute)


# ---------------------------------------------------------------------------
# The linear (no-separation) steady state, batched over speeds
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class _ContactEigenbasis:
    """Eigendecompositions of the generators of every interval in its static contact mode (speed-independent).

    In its static mode (:func:`gearlib.dynamics.system._static_schedule`;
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
    def of(cls, system: "GearSystem") -> "_ContactEigenbasis | None":
        """The basis of ``system``, or None where it cannot serve (non-finite or nearly defective generators)."""
        with np.errstate(over="ignore", invalid="ignore"):
            a = _schedule_generators(system)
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


def linear_steady_states(system: "GearSystem", speeds_rpm, substeps=None) -> list:
    """The periodic steady states that keep the static contact modes throughout, for many speeds at once.

    While each interval keeps the contact mode of the static state (which
    pairs touch under the transmitted load, :func:`gearlib.dynamics.system._static_schedule`;
    with perfect involutes, every pair in mesh) the equations are linear,
    and the period map is affine: its fixed point is the steady state (one
    linear solve).  That generator of each interval does not depend on
    speed, only the interval's duration does, so one eigendecomposition per
    interval (:class:`_ContactEigenbasis`) gives every speed's propagators,
    and the period maps, fixed points and substep samples of all speeds are
    batched numpy operations.  The result is the same, to rounding, as
    :func:`steady_state`'s substep-by-substep solve (tests pin it to 1e-9).

    Parameters
    ----------
    system : GearSystem
        The system.
    speeds_rpm : array_like
        Pinion speeds, ``> 0``. [rpm]
    substeps : int or None
        Substeps per interval (where the samples are taken), default
        :meth:`GearSystem.substeps` at each speed.

    Returns
    -------
    list
        One :class:`DynamicResponse` per speed, or None where the linear
        orbit leaves the static modes at a sample (a pair in contact lets go,
        one out of contact touches, or the back flanks strike) or the batched
        solve does not apply (then :func:`steady_state` solves that speed).
    """
    speeds = np.atleast_1d(np.asarray(speeds_rpm, dtype=float))
    return [None if solution is None else solution[0] for solution in _linear_solutions(system, speeds, substeps)]


def _linear_solutions(system, speeds: np.ndarray, substeps=None) -> list:
    """:func:`linear_steady_states` with each response's largest Floquet multiplier: ``(response, multiplier)`` or None."""
    results: list = [None] * speeds.size
    if _load_scale(system) != 1.0:
        return results
    basis = _contact_basis(system)
    if basis is None:
        return results
    counts = np.zeros(speeds.size, dtype=int)  # 0: left to steady_state (it raises or solves as before)
    fastest_rate = basis.fastest_rate
    for i, rpm in enumerate(speeds):
        period = 60.0 / (system.pinion_teeth * rpm) if rpm > 0 else math.inf
        if not dynamics.MIN_PERIOD_PHASE <= fastest_rate * period <= dynamics.MAX_PERIOD_PHASE:
            continue  # a period map too near the identity (or too stiff) for the modal product
        try:
            counts[i] = system.substeps(rpm) if substeps is None else int(substeps)
        except ValueError:
            continue
    with _one_blas_thread(), np.errstate(over="ignore", invalid="ignore"):
        for m in np.unique(counts[counts > 0]):
            index = np.flatnonzero(counts == m)
            for i, response in zip(index, _linear_group(system, basis, speeds[index], int(m))):
                results[i] = response
    return results


def _linear_group(system, basis: _ContactEigenbasis, speeds: np.ndarray, m: int) -> list:
    """:func:`linear_steady_states` for speeds that share the substep count ``m``.

    Every speed's period map and fixed point are formed (all at once), then
    its deflections at the interval starts screen it
    (:func:`_may_keep_schedule`): only the speeds they do not already reject
    get their substep samples, multipliers and responses, and the final test
    (:func:`_keeps_schedule`, on every substep sample) is the same as
    without the screen.
    """
    n = system.mesh.intervals
    periods = 60.0 / (system.pinion_teeth * speeds)
    dt = periods / (n * m)  # (S,)
    step = np.exp(basis.eigenvalues[None, :, :] * dt[:, None, None])  # (S, n, 7): one substep
    growth = _power(step, m)  # (S, n, 7): each interval, whole
    period_map = basis.period_map(growth)  # (S, 7, 7)
    a = period_map[:, :6, :6] - np.eye(6)
    try:
        start = np.linalg.solve(a, -period_map[:, :6, 6][..., None])[..., 0]
    except np.linalg.LinAlgError:
        return [None] * speeds.size
    z0 = np.concatenate([start, np.ones((speeds.size, 1))], axis=1)  # (S, 7)
    w = basis.interval_starts(growth, z0)  # (S, n, 7): modal coordinates at each interval start
    candidates = np.flatnonzero(_may_keep_schedule(system, basis, w))
    responses = [None] * speeds.size
    if candidates.size == 0:
        return responses
    # The survivors of the screen: their substep samples, from powers of one substep's growth
    # (a product is cheaper than an exponential), then the full test.
    speeds, periods, z0 = speeds[candidates], periods[candidates], z0[candidates]
    step, growth, w, period_map, vec = step[candidates], growth[candidates], w[candidates], period_map[candidates], basis.vectors
    steps = np.empty((candidates.size, n, m + 1, 7), dtype=complex)
    steps[:, :, 0] = 1.0
    steps[:, :, 1] = step
    for k in range(2, m + 1):
        steps[:, :, k] = steps[:, :, k - 1] * steps[:, :, 1]
    amplitude = steps * w[:, :, None, :]  # (K, n, m+1, 7)
    xv = (amplitude @ vec[:, [X, 3 + X], :].transpose(0, 2, 1)[None]).real  # (K, n, m+1, 2): deflection and its rate
    x, v = xv[..., 0], xv[..., 1]
    z_end = (vec[n - 1][None] @ (growth[:, n - 1] * w[:, n - 1])[..., None])[..., 0].real
    static_scale = _scale(system, speeds[0])  # y and y' scales: y' scales with the mesh frequency
    scales = np.concatenate([np.broadcast_to(static_scale[:3], (speeds.size, 3)), static_scale[3:][None, :] * (speeds / speeds[0])[:, None]], axis=1)
    residuals = np.max(np.abs(z_end[:, :6] - z0[:, :6]) / scales, axis=1)
    all_multipliers = np.abs(np.linalg.eigvals(period_map[:, :6, :6]))
    deflection = x[:, :, :m].reshape(speeds.size, -1)
    largest = all_multipliers.max(axis=1)
    # in the static modes throughout, and not marginal or unstable (there the substep solve decides)
    finite = np.all(np.isfinite(deflection), axis=1)
    kept = np.flatnonzero(finite & (largest <= 1.0 - dynamics.MARGINAL_MULTIPLIER))
    kept = kept[_keeps_schedule(system, x[kept, :, :m])]
    if kept.size == 0:
        return responses
    pair_force = _interval_pair_forces(system, x[kept], v[kept])  # (P, K, n, m+1)
    built = _linear_responses(system, speeds[kept], periods[kept], m, pair_force[..., :m].sum(axis=0).reshape(kept.size, n * m),
                              deflection[kept], pair_force[..., m].transpose(1, 0, 2), residuals[kept], all_multipliers[kept], z0[kept])
    for s, response, multiplier in zip(candidates[kept], built, largest[kept]):
        responses[s] = (response, float(multiplier))
    return responses


def _power(step: np.ndarray, m: int) -> np.ndarray:
    """``step ** m`` by ``m - 1`` products, in the order the substep samples' powers are formed (so the two agree exactly)."""
    if m == 1:
        return step
    growth = step * step
    for _ in range(m - 2):
        growth *= step
    return growth


def _may_keep_schedule(system: GearSystem, basis: _ContactEigenbasis, w: np.ndarray) -> np.ndarray:
    """Which orbits may keep every interval's static mode, judged at the interval starts alone, shape (S,).

    ``w`` (S, n, 7) are the modal coordinates at each interval start
    (:meth:`_ContactEigenbasis.interval_starts`).  An orbit is rejected
    only where its deflection there is outside the interval's static mode
    (:func:`_schedule_bounds`) by more than a bound on the rounding of the
    modal sum, so that no orbit the full test (:func:`_keeps_schedule`,
    whose samples include these) would keep is rejected here.
    """
    row = basis.vectors[:, X, :]  # (n, 7)
    x = np.einsum("snk,nk->sn", w, row).real  # (S, n) [m]
    rounding = 32.0 * np.finfo(float).eps * np.einsum("snk,nk->sn", np.abs(w), np.abs(row))  # [m]
    low, high = _schedule_bounds(system)
    return np.all((x + rounding >= low) & (x - rounding <= high), axis=1)


def _schedule_bounds(system: GearSystem) -> tuple:
    """The deflections between which each interval is in its static mode: ``(low, high)``, each (n,) (computed once). [m]

    Mode ``BACK_SIDE`` is ``x < -B_h``, ``SEPARATED`` is ``-B_h <= x <= e_1`` and
    mode ``SEPARATED + t`` is ``e_t < x <= e_(t+1)`` (``e`` the interval's
    ascending thresholds, ``e_(P+1) = +inf``), as :func:`gearlib.dynamics.contact.modes_of`;
    whether an end itself belongs is left to the full test.
    """
    def compute(s):
        n = s.mesh.intervals
        edges = np.concatenate([np.full((n, 1), -np.inf), np.full((n, 1), -s.backlash), s.mesh.thresholds, np.full((n, 1), np.inf)], axis=1)
        mode = _static_schedule(s)  # BACK_SIDE 0 lies between edges 0 and 1, mode k between edges k and k + 1
        rows = np.arange(n)
        return edges[rows, mode], edges[rows, mode + 1]
    return _kept_on(system, "_schedule_bounds", compute)


def _keeps_schedule(system: GearSystem, x: np.ndarray) -> np.ndarray:
    """Which orbits (rows of ``x`` [m], shape (S, n, m): the substep samples) stay in each interval's static mode, shape (S,)."""
    schedule = _static_schedule(system)
    thresholds = system.mesh.thresholds[None, :, None, :]
    return np.all(modes_of(x, thresholds, system.backlash) == schedule[None, :, None], axis=(1, 2))


_BLAS_CONTROLLER = None
_BLAS_LOCK = threading.Lock()
_BLAS_HOLDERS = 0  # contexts open now, in any thread
_BLAS_LIMITER = None  # the threadpoolctl limiter they share


@contextmanager
def one_blas_thread():
    """A context that holds BLAS to one thread around gearlib's own small-matrix numerics.

    The solver's matrices are 7 x 7: a multithreaded BLAS only adds thread
    contention there, which on a busy two-core machine made sweeps 20-40
    times slower.  threadpoolctl limits the BLAS libraries numpy and scipy
    loaded, for the duration of the context only; the user's process-wide
    settings are left as they are.

    The limit is process-wide, so the contexts are counted: the first one
    opened sets it and the last one closed restores the user's settings.
    A solve inside a sweep (each with its own context) then costs nothing
    here; setting the limit each time took 0.27 ms of every steady state.
    """
    global _BLAS_CONTROLLER, _BLAS_HOLDERS, _BLAS_LIMITER
    with _BLAS_LOCK:
        if _BLAS_HOLDERS == 0:
            if _BLAS_CONTROLLER is None:
                from threadpoolctl import ThreadpoolController

                _BLAS_CONTROLLER = ThreadpoolController()
            _BLAS_LIMITER = _BLAS_CONTROLLER.limit(limits=1, user_api="blas")
        _BLAS_HOLDERS += 1
    try:
        yield
    finally:
        with _BLAS_LOCK:
            _BLAS_HOLDERS -= 1
            if _BLAS_HOLDERS == 0:
                _BLAS_LIMITER.restore_original_limits()
                _BLAS_LIMITER = None


_one_blas_thread = one_blas_thread  # (the name the dynamics package's own modules use)
