"""Exact propagators over a mesh period: per substep, and batched over intervals and speeds.

:class:`Propagators` holds the substep exponentials of each contact case and
the work account of a solve; :func:`one_period` advances one mesh period (in
the compiled :mod:`gearlib.dynamics.kernel`).  What every speed shares, the
generators and their eigenbasis, comes from the system's preparation
(:attr:`gearlib.dynamics.GearSystem.preparation`), which is read here and
never written.  While the teeth stay in contact the period map is affine,
and :func:`linear_steady_states` solves it for many speeds at once from one
eigendecomposition per interval
(:class:`gearlib.dynamics.preparation.ContactEigenbasis`).
"""

from __future__ import annotations

import math
import threading
from contextlib import contextmanager
from typing import NamedTuple

import numpy as np

from .. import dynamics  # the package: its module settings are read at call time
from .contact import SEPARATED, X, modes_of, pair_forces
from .kernel import exponential, fill_modal_propagators, period_map, recorded_forces
from .preparation import ContactEigenbasis
from .response import linear_responses
from .system import GearSystem, solver_load_scale, state_scales


class WorkCapReached(Exception):
    """A solve's work account (:meth:`Propagators.charge`) reached its budget, :data:`gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS`.

    Raised and caught inside gearlib.dynamics: each solver turns it into a
    :class:`WorkCapError` (a ``ValueError``) whose message names its own arguments.
    """


class WorkCapError(ValueError):
    """A solve, search or integration stopped at :data:`gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS`.

    ``speed_rpm`` is where, ``periods`` how many mesh periods it advanced.  The message names the
    function's own arguments; a case run says it in the case's words (a lightly damped mesh, a low speed).
    """

    def __init__(self, speed_rpm: float, periods: int, message: str):
        self.speed_rpm, self.periods = float(speed_rpm), int(periods)
        super().__init__(message)


class Propagators:
    """Generators and substep propagators of every interval and contact mode, for one substep ``dt`` [s].

    ``tables[mode, j]`` is ``exp(A_mode,j dt)``.  Those of each interval's
    static mode (:attr:`~gearlib.dynamics.preparation.SystemPreparation.schedule`) come
    from the system's eigenbasis (shared by every speed) where it is
    accurate, the separated one is a single exponential (no mesh stiffness,
    damping or friction acts, so every interval has the same generator), and
    the rest are filled by the compiled period map when it first needs them
    (``ready`` marks which are there).

    Also the work account of one solve: :meth:`charge` adds substeps and
    raises :class:`WorkCapReached` beyond ``budget`` [substeps].
    """

    def __init__(self, system: GearSystem, dt: float, budget: float = math.inf):
        prepared = system.preparation
        self.system, self.dt = system, dt
        self.budget, self.work, self.periods = budget, 0, 0
        self.generators, self.balance = prepared.generators, prepared.generator_balance
        self.tables = np.empty(self.generators.shape)  # read only where ready
        self.ready = np.zeros(self.generators.shape[:2], dtype=bool)
        self.schedule, self.thresholds = prepared.schedule, system.mesh.thresholds
        basis = prepared.contact_basis
        if basis is not None and BASIS_SUBSTEP_PHASE[0] <= basis.fastest_rate * dt <= BASIS_SUBSTEP_PHASE[1]:
            fill_modal_propagators(self.tables, self.ready, self.schedule, *basis.conjugate_terms, float(dt))
        separated = prepared.separated_generator
        if separated is not None:
            self.tables[SEPARATED] = exponential(separated * dt)
            self.ready[SEPARATED] = True

    def charge(self, substeps: int) -> None:
        """Add ``substeps`` to the account; :class:`WorkCapReached` (nothing added) where that would pass the budget."""
        if self.work + substeps > self.budget:
            raise WorkCapReached
        self.work += substeps


BASIS_SUBSTEP_PHASE = (1e-2, 1e3)
"""Range of ``max |lambda| dt`` over a substep in which the propagators come from
the eigenbasis.  Its error is about ``cond(V) eps`` against 1 (the size of a
propagator), so over a substep that hardly moves the state (a speed far above
every natural frequency) it would swamp the motion; there, and far below,
matrix exponentials are used. [-]"""


class Recording(NamedTuple):
    """One recorded mesh period (:func:`one_period`): at every substep start the state, contact mode and mesh force;
    each pair's force at each interval end."""

    states: np.ndarray  # (n m, 7)
    modes: np.ndarray  # (n m,)
    loads: np.ndarray  # (n m,) [N]
    end_pair_loads: np.ndarray  # (P, n) [N]: left limits, with each interval's own stiffness


def one_period(system, props, z0, m, linear_only=False, record=False, jacobian=True):
    """Advance one mesh period; return the end state, the Jacobian (None without ``jacobian``) and a :class:`Recording` (None without ``record``).

    The substeps run in the compiled :func:`gearlib.dynamics.kernel.period_map`.

    Parameters
    ----------
    system : GearSystem
    props : Propagators
        The propagators of ``system`` at the substep of this speed; the period is charged to their account.
    z0 : ndarray, shape (7,)
        The start ``[y, y', 1]``. [m, m/s, -]
    m : int
        Substeps per interval.
    linear_only, record, jacobian : bool
        Keep each interval in its static mode; record the period; form the Jacobian.

    Raises
    ------
    WorkCapReached
        Where the period would pass the account's budget.
    """
    z, jac, raw = one_period_raw(system, props, z0, m, linear_only, record, jacobian)
    return z, jac, None if raw is None else recording_of(system, m, raw)


def one_period_raw(system, props, z0, m, linear_only=False, record=False, jacobian=True):
    """:func:`one_period` with the recording as the kernel wrote it: ``(states, modes, end_states)`` or None.

    (The forces of a recording, :func:`recording_of`, are worked out only for the period a solve keeps.)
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


def recording_of(system, m, raw) -> Recording:
    """The :class:`Recording` of a raw one (:func:`one_period_raw`): the states [m, m/s, -] and modes, with the forces [N].

    The forces are :func:`_interval_pair_forces`' of the samples, worked out
    in one compiled pass (:func:`gearlib.dynamics.kernel.recorded_forces`).
    """
    states, modes, end_states = raw
    stiffness, damping, separation = system.preparation.contiguous_pair_laws
    loads, end_pair_loads = recorded_forces(states, end_states, stiffness, damping, separation, float(system.backlash), int(m))
    return Recording(states, modes, loads, end_pair_loads)


SWITCH_REFINEMENTS = 4
"""Newton refinements of a switch instant on the Taylor series of the exact solution. [-]"""


def _interval_pair_forces(system: GearSystem, x: np.ndarray, v: np.ndarray) -> np.ndarray:
    """:func:`gearlib.dynamics.contact.pair_forces` of deflections ``x`` [m] and rates ``v`` [m/s] of shape (..., n, k):
    ``k`` samples in each of the ``n`` intervals; shape (P, ..., n, k). [N]"""
    stiffness, damping, separation = system.preparation.pair_laws
    shape = (stiffness.shape[0],) + (1,) * (x.ndim - 2) + (system.mesh.intervals, 1)
    return pair_forces(x, v, stiffness.reshape(shape), damping.reshape(shape), separation.reshape(shape), system.backlash)


# ---------------------------------------------------------------------------
# The linear (no-separation) steady state, batched over speeds
# ---------------------------------------------------------------------------


def linear_steady_states(system: "GearSystem", speeds_rpm, substeps=None) -> list:
    """The periodic steady states that keep the static contact modes throughout, for many speeds at once.

    While each interval keeps the contact mode of the static state (which
    pairs touch under the transmitted load,
    :attr:`~gearlib.dynamics.preparation.SystemPreparation.schedule`; with
    perfect involutes, every pair in mesh) the equations are linear,
    and the period map is affine: its fixed point is the steady state (one
    linear solve).  That generator of each interval does not depend on
    speed, only the interval's duration does, so one eigendecomposition per
    interval (:class:`~gearlib.dynamics.preparation.ContactEigenbasis`) gives every speed's propagators,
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
    return [None if solution is None else solution[0] for solution in linear_solutions(system, speeds, substeps)]


def linear_solutions(system, speeds: np.ndarray, substeps=None) -> list:
    """:func:`linear_steady_states` with each response's largest Floquet multiplier [-]: ``(response, multiplier)`` or None.

    ``speeds`` [rpm] is a 1-D array; :func:`gearlib.dynamics.steady_state` tries it first at its speed.
    """
    results: list = [None] * speeds.size
    if solver_load_scale(system) != 1.0:
        return results
    basis = system.preparation.contact_basis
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
    with one_blas_thread(), np.errstate(over="ignore", invalid="ignore"):
        for m in np.unique(counts[counts > 0]):
            index = np.flatnonzero(counts == m)
            for i, response in zip(index, _linear_group(system, basis, speeds[index], int(m))):
                results[i] = response
    return results


def _linear_group(system, basis: ContactEigenbasis, speeds: np.ndarray, m: int) -> list:
    """:func:`linear_steady_states` for speeds that share the substep count ``m``.

    Every speed's period map and fixed point are formed (all at once), then
    its deflections at the interval starts screen it
    (:func:`_may_keep_schedule`): only the speeds they do not already reject
    get their substep samples, multipliers and responses, and the final test
    (:func:`keeps_schedule`, on every substep sample) is the same as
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
    static_scale = state_scales(system, speeds[0])  # y and y' scales: y' scales with the mesh frequency
    scales = np.concatenate([np.broadcast_to(static_scale[:3], (speeds.size, 3)), static_scale[3:][None, :] * (speeds / speeds[0])[:, None]], axis=1)
    residuals = np.max(np.abs(z_end[:, :6] - z0[:, :6]) / scales, axis=1)
    all_multipliers = np.abs(np.linalg.eigvals(period_map[:, :6, :6]))
    deflection = x[:, :, :m].reshape(speeds.size, -1)
    largest = all_multipliers.max(axis=1)
    # in the static modes throughout, and not marginal or unstable (there the substep solve decides)
    finite = np.all(np.isfinite(deflection), axis=1)
    kept = np.flatnonzero(finite & (largest <= 1.0 - dynamics.MARGINAL_MULTIPLIER))
    kept = kept[keeps_schedule(system, x[kept, :, :m])]
    if kept.size == 0:
        return responses
    pair_force = _interval_pair_forces(system, x[kept], v[kept])  # (P, K, n, m+1)
    built = linear_responses(system, speeds[kept], periods[kept], m, pair_force[..., :m].sum(axis=0).reshape(kept.size, n * m),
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


def _may_keep_schedule(system: GearSystem, basis: ContactEigenbasis, w: np.ndarray) -> np.ndarray:
    """Which orbits may keep every interval's static mode, judged at the interval starts alone, shape (S,).

    ``w`` (S, n, 7) are the modal coordinates at each interval start
    (:meth:`~gearlib.dynamics.preparation.ContactEigenbasis.interval_starts`).  An orbit is rejected
    only where its deflection there is outside the interval's static mode
    (:attr:`~gearlib.dynamics.preparation.SystemPreparation.schedule_bounds`) by more than a bound on the rounding of the
    modal sum, so that no orbit the full test (:func:`keeps_schedule`,
    whose samples include these) would keep is rejected here.
    """
    row = basis.vectors[:, X, :]  # (n, 7)
    x = np.einsum("snk,nk->sn", w, row).real  # (S, n) [m]
    rounding = 32.0 * np.finfo(float).eps * np.einsum("snk,nk->sn", np.abs(w), np.abs(row))  # [m]
    low, high = system.preparation.schedule_bounds
    return np.all((x + rounding >= low) & (x - rounding <= high), axis=1)


def keeps_schedule(system: GearSystem, x: np.ndarray) -> np.ndarray:
    """Which orbits (rows of ``x`` [m], shape (S, n, m): the substep samples) stay in each interval's static mode, shape (S,) of bool."""
    schedule = system.preparation.schedule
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
