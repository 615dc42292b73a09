"""What the gears settle on where no period-1 orbit is stable: period-k orbits, recorded attractors, bifurcation diagrams.

:func:`gearlib.dynamics.steady_state` finds one orbit of the mesh period
``T`` and its Floquet multipliers (the eigenvalues of the period map's
Jacobian).  Where the largest of them leaves the unit circle the orbit is
unstable and the gears do something else.  How it leaves names the
bifurcation (:func:`bifurcation_type`): through +1 a fold (the branch turns
back; the motion jumps to another branch), through -1 a period doubling (a
period-2 orbit branches off: near twice a mode's natural frequency, the
principal parametric resonance of the time-varying mesh stiffness), as a
complex pair a torus (a second frequency: quasi-periodic motion).

:func:`attractor_response` finds the motion the gears settle on: it
iterates the compiled period map (:func:`gearlib.dynamics.kernel.period_map`)
from the start until the motion repeats after ``k`` mesh periods, then
solves the ``k``-fold period map by Newton's method
(:func:`gearlib.dynamics.kernel.shoot` on the mesh repeated ``k`` times) and
checks that orbit's own Floquet multipliers; where no ``k`` up to
``max_period_multiple`` gives a stable orbit it records the motion over
many periods and reports its envelope (``"not periodic"``: quasi-periodic
or chaotic).  :func:`bifurcation_diagram` iterates the period map over a
run-up (or run-down) of speeds and keeps the load at one phase of every
period after the transient: one value per speed on a period-1 orbit, ``k``
on a period-``k`` orbit, a smear where the motion is not periodic.

This goes beyond the report, which finds one period-1 solution at each
speed (§III.1.2) and does not examine its stability.  Every loop here has
a fixed bound and all the work of one call is charged to
:data:`gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS`.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
import warnings
from dataclasses import dataclass

import numpy as np
from numba import njit

from .. import dynamics  # the package: its module settings are read at call time
from .contact import X, pair_force, static_contact
from .kernel import period_map, shoot, spectral_radius_bound
from .periodic import (LINE_SEARCH_HALVINGS, MULTIPLIER_BOUND_MARGIN, MULTIPLIER_BOUND_SQUARINGS, ConvergenceWarning, accepted_residual,
                       largest_floquet_multiplier, rescaled, steady_state)
from .propagation import (SWITCH_REFINEMENTS, Propagators, WorkCapError, WorkCapReached, one_blas_thread, one_period_raw,
                          recording_of)
from .response import NOT_PERIODIC, UNBOUNDED, DynamicResponse, recorded_response
from .system import GearSystem, load_scaled, state_scales, static_state

COMPLEX_MULTIPLIER_TOLERANCE = 1e-9
"""A Floquet multiplier whose imaginary part is at most this fraction of its modulus counts as real. [-]

LAPACK returns the real eigenvalues of a real matrix with an imaginary part
of exactly zero; a complex pair of a torus bifurcation near +-1 has
``|Im| / |lambda|`` of order its angle, e.g. 0.07 for the shaft modes of
nasa-baseline."""

SETTLED_RESIDUAL = 1e-2
"""Residual ``max |z(t) - z(t - k T)| / scale`` below which the iterated motion is taken as nearly ``k``-periodic,
and Newton's method on the ``k``-fold period map starts from it (it converges from there). [-]"""

ATTRACTOR_NEWTON_ITERATIONS = 30
"""Most Newton steps on one ``k``-fold period map. [-]"""

ATTEMPTS_PER_MULTIPLE = 6
"""Most Newton solves of the ``k``-fold map for one ``k`` while settling (each from a later state). [-]"""

RETRY_FACTOR = 0.1
"""After a Newton solve of the ``k``-fold map that does not give a stable orbit, the next waits until the motion's
``k``-period residual is below this times the residual it started from. [-]

From the static state at 16500 rpm the relieved nasa-baseline (benchmarks/bench_pair_contact.py) repeats after two
periods to 2.5e-4 after 100 periods, near the unstable period-1 orbit (the period-2 residual of motion close to an
orbit whose critical multiplier is -1.0135 is small), departs from it (1.2e-2 after 500 periods) and settles on the
period-2 orbit (4e-6 after 600)."""

MINIMAL_PERIOD_RESIDUAL = 1e-5
"""A ``k``-periodic orbit is of period ``k`` (not of a divisor ``d`` of it) when its ``d``-period residual exceeds this;
the converged orbits have residuals below 1e-7 (:func:`gearlib.dynamics.periodic.accepted_residual`). [-]"""

CRITICAL_PERTURBATION = 0.05
"""A start on the unstable period-1 orbit itself (within :data:`ON_ORBIT_RESIDUAL`) is moved off it along the
critical Floquet vector by this fraction of the static deflection, so that the iteration does not wait for
rounding errors to grow. [-]"""

ON_ORBIT_RESIDUAL = 1e-6
"""Residual from the unstable orbit's state below which a start counts as on the orbit. [-]"""

STEP_OFF_QUANTUM = 1e-7
"""The start moved off an unstable orbit (:data:`CRITICAL_PERTURBATION`) is rounded to this fraction of the
state's convergence scales.  The orbit is solved to about 1e-9 of them, and its last digits depend on where
Newton started (a sweep's path to it); after a chaotic transient, which of several coexisting attractors the
iteration reaches can hang on those digits (on nasa-baseline at mesh damping 0.03, beyond the period-4 fold
near 2498 rpm, two such starts reached a period-1 orbit of dynamic factor 9.1 and a chaotic motion of 5.9).
Rounded, the same orbit gives the same start, bit for bit, and the same attractor. [-]"""


def bifurcation_type(multiplier: complex) -> str:
    """The bifurcation a periodic orbit undergoes when its critical Floquet multiplier leaves the unit circle.

    Parameters
    ----------
    multiplier : complex
        The Floquet multiplier of largest modulus (an eigenvalue of the
        period map's Jacobian). [-]

    Returns
    -------
    str
        ``"fold"`` where it is real and positive (through +1: saddle-node,
        the branch turns back), ``"period doubling"`` where it is real and
        negative (through -1: a period-2 orbit branches off), ``"torus"``
        for a complex pair (Neimark-Sacker: a second frequency appears).
        Real means an imaginary part at most
        :data:`COMPLEX_MULTIPLIER_TOLERANCE` of the modulus.

    Raises
    ------
    ValueError
        For a multiplier that is not finite or is zero.
    """
    value = complex(multiplier)
    modulus = abs(value)
    if not (math.isfinite(value.real) and math.isfinite(value.imag)) or modulus == 0.0:
        raise ValueError(f"multiplier must be a finite, non-zero Floquet multiplier; got {multiplier!r}")
    if abs(value.imag) > COMPLEX_MULTIPLIER_TOLERANCE * modulus:
        return "torus"
    return "period doubling" if value.real < 0 else "fold"


def loaded_pairs(system: GearSystem) -> np.ndarray:
    """Which tooth pairs carry the static load in each interval, shape (P, n) of bool.

    The static limit of the contact law (:func:`gearlib.dynamics.contact.static_contact`):
    a relieved pair whose separation exceeds the loaded static deflection
    carries nothing.  ``where(loaded_pairs(s), s.mesh.contact_stiffness, 0).sum(axis=0)``
    is then the stiffness the static load meets in each interval; its mean
    in :meth:`GearSystem.modal` gives the mesh mode about which a relieved
    mesh vibrates, and twice its critical speed is where the principal
    parametric resonance of the mesh stiffness lies.
    """
    _, load = static_contact(system.mesh.contact_stiffness, system.mesh.contact_separation, system.transmitted_load)
    return load > 0


def period_label(k: int) -> str:
    """``DynamicResponse.response_type`` of an orbit of ``k`` mesh periods: ``"period-k"``."""
    return f"period-{int(k)}"


# ---------------------------------------------------------------------------
# Compiled: many periods of the period map, the state at each period start and the load at one phase
# ---------------------------------------------------------------------------


@njit(cache=True)
def advance_periods(z0, periods, tables, ready, generators, balance, thresholds, schedule, m, dt, backlash, sample,
                    stiffness, damping, separation, work, budget, taylor_terms, refinements, exponential_cost):
    """Iterate the period map ``periods`` times from ``z0``, without Jacobians.

    Parameters
    ----------
    z0 : ndarray, shape (7,)
        Start ``[y, y', 1]``. [m, m/s, -]
    periods : int
        Mesh periods to advance, ``>= 0``.
    tables, ready, generators, balance, thresholds, schedule, m, dt, backlash
        As :func:`gearlib.dynamics.kernel.period_map`'s.
    sample : int
        The substep (``0 <= sample < n m``) at whose start the mesh force is taken in each period.
    stiffness, damping, separation : ndarray, shape (P, n)
        Each pair's ``k_i`` [N/m], ``c_i`` [N s/m] and ``e_i`` [m] in each interval.
    work : int
        The account so far. [substeps]
    budget : float
        Most substeps the account may reach (the switches' work included, as ``period_map`` counts it).
    taylor_terms, refinements, exponential_cost : int
        As :func:`gearlib.dynamics.kernel.period_map`'s.

    Returns
    -------
    starts : ndarray, shape (done + 1, 7)
        The state at the start of each period advanced, and at the end of the last.
    loads : ndarray, shape (done,)
        The mesh force at ``sample`` of each period (each pair's force under its law, summed). [N]
    work : int
        The account after. [substeps]
    capped : bool
        The budget stopped the iteration after ``done`` periods (``done < periods``).
    """
    n = tables.shape[1]
    pairs = stiffness.shape[0]
    starts = np.empty((periods + 1, 7))
    loads = np.empty(periods)
    states, modes, end_states = np.empty((n * m, 7)), np.empty(n * m, dtype=np.int64), np.empty((n, 7))
    interval = sample // m
    z = z0.copy()
    starts[0] = z
    for p in range(periods):
        if work + n * m > budget:
            return starts[:p + 1], loads[:p], work, True
        work += n * m
        z, _, cost = period_map(z, tables, ready, generators, balance, thresholds, schedule, m, dt, backlash, False, False, True,
                                states, modes, end_states, taylor_terms, refinements, exponential_cost)
        work += cost
        total = 0.0
        for i in range(pairs):
            total += pair_force(states[sample, X], states[sample, 3 + X], stiffness[i, interval], damping[i, interval],
                                 separation[i, interval], backlash)
        loads[p] = total
        starts[p + 1] = z
        if work > budget:
            return starts[:p + 2], loads[:p + 1], work, True
    return starts, loads, work, False


def _advance(system, props, z, m, periods, sample=0):
    """:func:`advance_periods` on ``props`` (charged to its account): ``(starts, loads)``; raises :class:`WorkCapReached`."""
    stiffness, damping, separation = system.preparation.contiguous_pair_laws
    starts, loads, work, capped = advance_periods(
        np.ascontiguousarray(z, dtype=float), int(periods), props.tables, props.ready, props.generators, props.balance, props.thresholds,
        props.schedule, int(m), float(props.dt), float(system.backlash), int(sample), stiffness, damping, separation, int(props.work),
        float(props.budget), int(dynamics.TAYLOR_TERMS), SWITCH_REFINEMENTS, int(dynamics.SWITCH_EXPONENTIAL_COST))
    props.work, props.periods = work, props.periods + loads.size
    if capped:
        raise WorkCapReached
    starts[:, 6] = 1.0  # the augmented entry, which the products carry with rounding
    return starts, loads


# ---------------------------------------------------------------------------
# The k-fold period map
# ---------------------------------------------------------------------------


class _Tiled:
    """The propagator tables, generators, thresholds and static schedule of ``props`` repeated ``k`` times along the
    intervals: the compiled period map over them is ``k`` mesh periods (the ``k``-fold period map)."""

    def __init__(self, props, k: int):
        self.k = k
        self.tables = np.ascontiguousarray(np.tile(props.tables, (1, k, 1, 1)))
        self.ready = np.ascontiguousarray(np.tile(props.ready, (1, k)))
        self.generators = np.ascontiguousarray(np.tile(props.generators, (1, k, 1, 1)))
        self.thresholds = np.ascontiguousarray(np.tile(props.thresholds, (k, 1)))
        self.schedule = np.ascontiguousarray(np.tile(props.schedule, k))


def _residual(a: np.ndarray, b: np.ndarray, scale: np.ndarray) -> float:
    """``max |a - b| / scale`` over the six state entries. [-]"""
    return float(np.max(np.abs(a[:6] - b[:6]) / scale[:6]))


def _k_orbit(system, props, m, k, z, scale, tolerance):
    """Newton's method on the ``k``-fold period map from ``z``, charged to ``props``.

    Where Newton stops short of the tolerance but within :data:`SETTLED_RESIDUAL` (an orbit that passes next to a
    corner of the piecewise-smooth map, e.g. a pair letting go just as its stepped separation passes the deflection
    at an interval boundary, where the Jacobian jumps and the Newton steps overshoot), :data:`POLISH_MAPS` plain
    ``k``-fold maps bring it closer and Newton runs once more from there.

    Returns ``(z0, iterations, residual, converged, largest_multiplier, period, raw)``: the last iterate, its
    ``k``-period residual, whether it converged, the largest Floquet multiplier of the ``k``-fold map there, the
    orbit's own period (the smallest divisor ``d`` of ``k`` after which it repeats to :data:`MINIMAL_PERIOD_RESIDUAL`;
    ``k`` where it does not converge) and its recording ``(states, modes, end_states)`` over the ``k`` periods.
    Raises :class:`WorkCapReached`.
    """
    tiled = _Tiled(props, k)
    iterations_done = 0
    for settling in (0, POLISH_MAPS):
        z0, iterations, converged, capped, z_end, jac, states, modes, end_states, work, periods = shoot(
            np.ascontiguousarray(z, dtype=float), tiled.tables, tiled.ready, tiled.generators, props.balance, tiled.thresholds,
            tiled.schedule, int(m), float(props.dt), float(system.backlash), np.ascontiguousarray(scale, dtype=float), float(tolerance),
            float(accepted_residual(tolerance)), ATTRACTOR_NEWTON_ITERATIONS, settling, LINE_SEARCH_HALVINGS,
            float(dynamics.STAGNATION_FACTOR), int(dynamics.STAGNATION_ITERATIONS), int(props.work), float(props.budget),
            int(dynamics.TAYLOR_TERMS), SWITCH_REFINEMENTS, int(dynamics.SWITCH_EXPONENTIAL_COST))
        props.work, props.periods = work, props.periods + periods * k
        iterations_done += int(iterations)
        if capped:
            raise WorkCapReached
        residual = _residual(z_end, z0, scale)
        if not (np.all(np.isfinite(jac)) and math.isfinite(residual)):
            return z0, iterations_done, residual, False, math.inf, k, (states, modes, end_states)
        converged = bool(converged) and residual < accepted_residual(tolerance)
        if converged or not residual < SETTLED_RESIDUAL:
            break
        z = z0
    largest = spectral_radius_bound(jac, MULTIPLIER_BOUND_SQUARINGS)
    if converged or not largest < 1.0 + dynamics.STABILITY_TOLERANCE - MULTIPLIER_BOUND_MARGIN:
        largest = largest_floquet_multiplier(jac)
    own = k
    if converged:
        nm = system.mesh.intervals * m
        own = next(d for d in range(1, k + 1) if k % d == 0 and (d == k or _residual(states[d * nm], z0, scale) < MINIMAL_PERIOD_RESIDUAL))
    return z0, iterations_done, residual, converged, float(largest), own, (states, modes, end_states)


def _k_orbit_off(system, props, m, k, z, scale, tolerance):
    """:func:`_k_orbit` from ``z``; where that lands on an unstable orbit of a shorter period ``d`` (``z0``), again from
    ``z0 + s (z - z0)`` for each ``s`` of :data:`EXTRAPOLATIONS` until one gives a stable orbit of period ``k``.

    Just past a period doubling the period-2 orbit lies close to the unstable period-1 orbit, and the motion
    approaches it slowly (the critical multiplier is near -1): Newton's method from a state still much nearer
    the period-1 orbit than the period-2 one converges on the period-1 orbit (for the normal form
    ``a -> -(1 + mu) a + c a^3`` of the period-2 map's unstable direction, from any amplitude below
    ``1/sqrt(3)`` of the period-2 orbit's).  Moving the start ``s`` times as far from the period-1 orbit along
    the motion's own deviation puts it past that.
    """
    orbit = _k_orbit(system, props, m, k, z, scale, tolerance)
    z0, _, _, converged, largest, own, _ = orbit
    if not (converged and own < k and not largest < 1.0 + dynamics.STABILITY_TOLERANCE):
        return orbit
    for factor in EXTRAPOLATIONS:
        start = z0.copy()
        start[:6] += factor * (z[:6] - z0[:6])
        trial = _k_orbit(system, props, m, k, start, scale, tolerance)
        if _accepted(trial) and trial[5] == k:
            return trial
    return orbit


EXTRAPOLATIONS = (2.0, 4.0, 8.0, 16.0)
"""Factors of the deviation from an unstable shorter-period orbit from which :func:`_k_orbit_off` tries again. [-]"""

POLISH_MAPS = 20
"""Plain ``k``-fold period maps between a Newton solve that stalls near its orbit and the next (:func:`_k_orbit`). [-]"""


# ---------------------------------------------------------------------------
# Responses over several periods: envelopes
# ---------------------------------------------------------------------------


def _periods_response(system, speed_rpm, period, m, raw_periods, iterations, residual, converged, stable, method, z0,
                      response_type, multiplier, bifurcation) -> DynamicResponse:
    """A :class:`DynamicResponse` over several recorded mesh periods (``raw_periods``: each ``(states, modes, end_states)``
    as :func:`gearlib.dynamics.propagation.one_period_raw` records one): each period's fields as :func:`recorded_response` gives
    them, the per-position ones enveloped (largest load, any separation) and the samples run one after the other."""
    each = [recorded_response(system, speed_rpm, period, m, recording_of(system, m, raw), iterations, residual, converged, stable, method, z0)
            for raw in raw_periods]
    first = each[0]
    count = len(each)
    n = system.mesh.intervals

    def largest(name):
        values = [getattr(r, name) for r in each]
        return None if values[0] is None else np.max(values, axis=0)

    def any_of(name):
        values = [getattr(r, name) for r in each]
        return None if values[0] is None else np.any(values, axis=0)

    return dataclasses.replace(
        first,
        dynamic_load=largest("dynamic_load"),
        time=np.arange(count * n * m) * (period / (n * m)),
        load_samples=np.concatenate([r.load_samples for r in each]),
        deflection_samples=np.concatenate([r.deflection_samples for r in each]),
        dynamic_factor=max(r.dynamic_factor for r in each),
        peak_factor=max(r.peak_factor for r in each),
        separated=any(r.separated for r in each),
        separation=any_of("separation"),
        back_side_contact=any(r.back_side_contact for r in each),
        tooth_load=largest("tooth_load"),
        tooth_separation=any_of("tooth_separation"),
        pair_load=largest("pair_load"),
        response_type=response_type,
        period_multiple=count,
        largest_multiplier=multiplier,
        bifurcation=bifurcation,
    )


def _split(raw, k: int, n: int, m: int) -> list:
    """A recording of ``k`` periods (``(states, modes, end_states)`` over the ``k``-fold map) as ``k`` one-period recordings."""
    states, modes, end_states = raw
    nm = n * m
    return [(states[p * nm:(p + 1) * nm], modes[p * nm:(p + 1) * nm], end_states[p * n:(p + 1) * n]) for p in range(k)]


# ---------------------------------------------------------------------------
# The attractor at one speed
# ---------------------------------------------------------------------------

_SOLVER_OPTIONS = tuple(name for name in inspect.signature(steady_state).parameters if name not in ("system", "speed_rpm", "initial_state"))


def attractor_response(system: GearSystem, speed_rpm: float, *, initial_state=None, orbit: DynamicResponse | None = None,
                       max_period_multiple: int = 4, **solver_options) -> DynamicResponse:
    """The motion the gears settle on at one speed: the period-1 orbit where it is stable, else a period-k orbit
    or the envelope of a recorded attractor.

    A period-1 orbit (:func:`gearlib.dynamics.steady_state`, or ``orbit``)
    that is converged and stable is returned unchanged.  Otherwise the
    period map is iterated from ``initial_state`` (moved off the unstable
    orbit along its critical Floquet vector if it lies on it) in stretches
    of :data:`gearlib.dynamics.ATTRACTOR_CHECK_PERIODS` periods, at most
    :data:`gearlib.dynamics.ATTRACTOR_SETTLING_PERIODS` in all.  Where the
    motion nearly repeats after ``k`` periods (``k`` up to
    ``max_period_multiple``, the smallest first) and keeps closing in,
    Newton's method on the ``k``-fold period map solves for the orbit; the
    first that converges, is stable (every Floquet multiplier of the
    ``k``-fold map inside the unit circle) and is of period ``k`` (not of a
    divisor of ``k``) is returned (a ``k``-fold solve that lands on an
    orbit of a divisor ``d`` of ``k`` returns it as period-``d``).  After
    the settling stretch each ``k`` is solved once more from where the
    iteration ended.  Failing
    all, :data:`gearlib.dynamics.ATTRACTOR_RECORDED_PERIODS` more periods
    are recorded and their envelope returned as ``"not periodic"``.

    Parameters
    ----------
    system : GearSystem
        The system.
    speed_rpm : float
        Pinion speed, ``> 0``. [rpm]
    initial_state : array_like or None
        Where the gears start, ``[y, y', 1]`` (7 values, e.g. a nearby
        speed's :attr:`DynamicResponse.initial_state`); default the static
        state, as :func:`gearlib.dynamics.steady_state`'s.
    orbit : DynamicResponse or None
        The period-1 orbit at this speed, already solved (a sweep has it),
        so that it is not solved again; default solved here by
        :func:`gearlib.dynamics.steady_state` from ``initial_state`` with
        ``solver_options``.
    max_period_multiple : int
        Largest ``k`` tried, from 1 to :data:`gearlib.dynamics.MAX_PERIOD_MULTIPLE`. [-]
    **solver_options
        Options of :func:`gearlib.dynamics.steady_state` (``method``,
        ``substeps``, ``tolerance``, ``max_iterations``,
        ``settling_periods``) for the period-1 orbit; ``substeps`` and
        ``tolerance`` also serve the ``k``-fold maps.

    Returns
    -------
    DynamicResponse
        ``response_type`` ``"period-1"``, ``"period-k"`` or ``"not periodic"``;
        over ``k`` periods (or the recorded stretch) the per-position
        fields are envelopes and the samples cover every period (see
        :class:`DynamicResponse`).  ``bifurcation`` names how the period-1
        orbit lost stability, ``largest_multiplier`` is the returned orbit's
        (None for a period-1 orbit returned unchanged, and for ``"not periodic"``).

    Raises
    ------
    ValueError
        For bad arguments (naming the argument, the rule and the value), for
        an ``orbit`` of another speed or substep count, and where
        :func:`gearlib.dynamics.steady_state` raises; when the search would
        advance more than :data:`gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS`
        substeps.
    """
    _check_speed(speed_rpm)
    _check_multiple("max_period_multiple", max_period_multiple)
    unknown = sorted(set(solver_options) - set(_SOLVER_OPTIONS))
    if unknown:
        raise ValueError(f"solver_options must be options of steady_state ({', '.join(_SOLVER_OPTIONS)}); got {', '.join(unknown)}")
    start = _checked_state(initial_state)
    if orbit is None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)  # an unstable or unconverged orbit is what is handled here
            orbit = steady_state(system, speed_rpm, initial_state=start, **solver_options)
    else:
        _check_orbit(orbit, speed_rpm, solver_options.get("substeps"))
    if orbit.converged and orbit.stable:
        return orbit

    m = int(orbit.substeps)
    n = system.mesh.intervals
    tolerance = float(solver_options.get("tolerance", inspect.signature(steady_state).parameters["tolerance"].default))
    load_scale, solved = load_scaled(system)
    period = system.mesh_period(speed_rpm)
    props = Propagators(solved, period / (n * m), budget=dynamics.MAX_SUBSTEP_EVALUATIONS)
    scale = np.concatenate([state_scales(solved, speed_rpm), [1.0]])
    z = static_state(solved) if start is None else _unscaled(start, load_scale)
    orbit_state = _unscaled(orbit.initial_state, load_scale)
    try:
        with one_blas_thread(), np.errstate(over="ignore", invalid="ignore"):
            bifurcation = None
            if orbit.converged:  # unstable: how it lost stability, and its unstable direction
                _, jac, _ = one_period_raw(solved, props, orbit_state, m)
                multipliers, vectors = np.linalg.eig(jac[:6, :6])
                critical = int(np.argmax(np.abs(multipliers)))
                bifurcation = bifurcation_type(multipliers[critical])
                if _residual(z, orbit_state, scale) < ON_ORBIT_RESIDUAL:  # on the orbit: step off along its unstable direction
                    direction = vectors[:, critical].real
                    if direction[X] == 0.0:
                        direction = vectors[:, critical].imag
                    if direction[X] != 0.0:
                        z = orbit_state.copy()
                        z[:6] += CRITICAL_PERTURBATION * solved.static_deflection() * direction / abs(direction[X])
                        quantum = STEP_OFF_QUANTUM * scale[:6]
                        z[:6] = np.round(z[:6] / quantum) * quantum
            found, z = _settle(solved, props, m, z, scale, tolerance, max_period_multiple)
            if found is not None:
                z0, iterations, residual, _, multiplier, own, raw = found
                solved_multiple = raw[2].shape[0] // n
                if own != solved_multiple:  # a k-fold solve that found an orbit of a divisor of k: its own period,
                    multiplier = multiplier ** (own / solved_multiple)  # whose map's multipliers are the k-fold's (k/d)th roots
                    residual = _residual(raw[0][own * n * m], z0, scale)
                response = _periods_response(solved, speed_rpm, period, m, _split(raw, own, n, m), iterations, residual, True, True,
                                             orbit.method, z0, period_label(own), multiplier, bifurcation)
            else:
                response = _recorded(solved, props, speed_rpm, period, m, z, scale, max_period_multiple, orbit.method, bifurcation)
    except WorkCapReached:
        raise AttractorWorkCapError(
            speed_rpm, props.periods,
            f"at {speed_rpm:.4g} rpm the attractor search gave up after {props.periods} mesh periods of {n} intervals x {m} substeps "
            f"({props.work:.3g} substeps advanced, switching exponentials included; at most {dynamics.MAX_SUBSTEP_EVALUATIONS:.3g}, "
            f"gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS): lower gearlib.dynamics.ATTRACTOR_SETTLING_PERIODS "
            f"({dynamics.ATTRACTOR_SETTLING_PERIODS}), ATTRACTOR_RECORDED_PERIODS ({dynamics.ATTRACTOR_RECORDED_PERIODS}) or "
            f"max_period_multiple ({max_period_multiple}), or raise the cap"
        ) from None
    except (np.linalg.LinAlgError, OverflowError) as exc:
        raise ValueError(f"at {speed_rpm:.4g} rpm the attractor cannot be computed in double precision ({exc}): check the "
                         f"inertias, stiffnesses and load of the system") from exc
    return _finished(response, load_scale, system, speed_rpm)


class AttractorWorkCapError(WorkCapError):
    """:func:`attractor_response` stopped at :data:`gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS` before the motion settled.

    ``periods`` is how many mesh periods it advanced.  A sweep takes it for a motion that has not settled
    (``response_type`` ``"not settled"``), as a nearly undamped mesh gives.
    """


def periodic_orbit(system: GearSystem, speed_rpm: float, *, period_multiple: int = 2, initial_state=None, settling_periods: int = 0,
                   substeps: int | None = None, tolerance: float = 1e-10) -> DynamicResponse:
    """One orbit of ``period_multiple`` mesh periods, by Newton's method on the ``k``-fold period map from a given state.

    Where :func:`attractor_response` looks for what the gears settle on,
    this solves for the orbit next to ``initial_state`` whatever its
    stability: to follow a period-k branch from speed to speed (each
    speed started from the previous one's ``initial_state``), also where
    it coexists with a stable period-1 orbit.  The orbit's own period may
    divide ``period_multiple`` (Newton on the 2-fold map also converges on
    period-1 orbits): ``response_type`` and ``period_multiple`` of the result
    say which it is.

    Parameters
    ----------
    system : GearSystem
        The system.
    speed_rpm : float
        Pinion speed, ``> 0``. [rpm]
    period_multiple : int
        ``k``, from 1 to :data:`gearlib.dynamics.MAX_PERIOD_MULTIPLE`. [-]
    initial_state : array_like or None
        The start ``[y, y', 1]`` (e.g. a nearby speed's period-k
        :attr:`DynamicResponse.initial_state`, or a
        :attr:`BifurcationDiagram.end_state`); default the static state.
    settling_periods : int
        Plain ``k``-fold maps before Newton, from 0 to
        :data:`gearlib.dynamics.ATTRACTOR_SETTLING_PERIODS`. [-]
    substeps : int or None
        Substeps per interval; default :meth:`GearSystem.substeps`.
    tolerance : float
        Relative periodicity tolerance, ``> 0`` (as :func:`gearlib.dynamics.steady_state`'s). [-]

    Returns
    -------
    DynamicResponse
        Over the orbit's ``k`` periods (envelopes, see :class:`DynamicResponse`),
        with ``converged``, ``stable`` and ``largest_multiplier`` of its ``k``-fold map.

    Raises
    ------
    ValueError
        For bad arguments, and when the solve would advance more than
        :data:`gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS` substeps.
    """
    _check_speed(speed_rpm)
    _check_multiple("period_multiple", period_multiple)
    if isinstance(settling_periods, bool) or not isinstance(settling_periods, (int, np.integer)) \
            or not 0 <= settling_periods <= dynamics.ATTRACTOR_SETTLING_PERIODS:
        raise ValueError(f"settling_periods must be a whole number from 0 to {dynamics.ATTRACTOR_SETTLING_PERIODS} "
                         f"(gearlib.dynamics.ATTRACTOR_SETTLING_PERIODS); got {settling_periods!r}")
    if not (isinstance(tolerance, (int, float, np.integer, np.floating)) and math.isfinite(tolerance) and tolerance > 0):
        raise ValueError(f"tolerance must be finite and > 0; got {tolerance!r}")
    if substeps is None:
        m = system.substeps(speed_rpm)
    else:
        if isinstance(substeps, bool) or not isinstance(substeps, (int, np.integer)) or not 1 <= substeps <= dynamics.MAX_SUBSTEPS_PER_INTERVAL:
            raise ValueError(f"substeps must be a whole number from 1 to {dynamics.MAX_SUBSTEPS_PER_INTERVAL} "
                             f"(gearlib.dynamics.MAX_SUBSTEPS_PER_INTERVAL); got {substeps!r}")
        m = int(substeps)
    start = _checked_state(initial_state)
    n = system.mesh.intervals
    load_scale, solved = load_scaled(system)
    period = system.mesh_period(speed_rpm)
    props = Propagators(solved, period / (n * m), budget=dynamics.MAX_SUBSTEP_EVALUATIONS)
    scale = np.concatenate([state_scales(solved, speed_rpm), [1.0]])
    z = static_state(solved) if start is None else _unscaled(start, load_scale)
    k = int(period_multiple)
    try:
        with one_blas_thread(), np.errstate(over="ignore", invalid="ignore"):
            if settling_periods:
                z = _advance(solved, props, z, m, k * settling_periods)[0][-1]
            z0, iterations, residual, converged, multiplier, own, raw = _k_orbit(solved, props, m, k, z, scale, tolerance)
            if own != k:
                multiplier = multiplier ** (own / k)
                residual = _residual(raw[0][own * n * m], z0, scale)
            response = _periods_response(solved, speed_rpm, period, m, _split(raw, own, n, m), iterations, residual, converged,
                                         multiplier < 1.0 + dynamics.STABILITY_TOLERANCE, "shooting", z0, period_label(own), multiplier,
                                         None)
    except WorkCapReached:
        raise WorkCapError(
            speed_rpm, props.periods,
            f"at {speed_rpm:.4g} rpm the {k}-period orbit's solve gave up after {props.periods} mesh periods of {n} intervals x {m} "
            f"substeps ({props.work:.3g} substeps advanced; at most {dynamics.MAX_SUBSTEP_EVALUATIONS:.3g}, "
            f"gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS): lower settling_periods ({settling_periods}) or raise the cap"
        ) from None
    return _finished(response, load_scale, system, speed_rpm)


def _check_multiple(name: str, value) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 1 <= value <= dynamics.MAX_PERIOD_MULTIPLE:
        raise ValueError(f"{name} must be a whole number from 1 to {dynamics.MAX_PERIOD_MULTIPLE} "
                         f"(gearlib.dynamics.MAX_PERIOD_MULTIPLE); got {value!r}")


def _checked_state(initial_state):
    """``initial_state`` as a float array (7,), or None; a ValueError unless 7 finite values ending in 1."""
    if initial_state is None:
        return None
    start = np.array(initial_state, dtype=float)
    if start.shape != (7,) or not np.all(np.isfinite(start)) or not abs(start[6] - 1.0) <= AUGMENTED_TOLERANCE:
        raise ValueError(f"initial_state must be 7 finite values ending in 1 (a DynamicResponse.initial_state); got {initial_state!r}")
    start[6] = 1.0
    return start


AUGMENTED_TOLERANCE = 1e-9
"""How far from 1 the last (augmented) entry of a given state may be: the period map carries it with rounding
(1 +- 1e-15 after thousands of periods); it is set to 1. [-]"""


def _finished(response: DynamicResponse, load_scale: float, system: GearSystem, speed_rpm: float) -> DynamicResponse:
    """``response`` scaled back to the system's load, after a check that it is finite."""
    if load_scale != 1.0:
        response = rescaled(response, load_scale, system)
    if not (math.isfinite(response.dynamic_factor) and math.isfinite(response.peak_factor)
            and np.all(np.isfinite(response.load_samples)) and np.all(np.isfinite(response.deflection_samples))):
        raise ValueError(f"at {speed_rpm:.4g} rpm the dynamic load is not finite (it overflows double precision): the motion "
                         f"cannot be computed for these values")
    return response


def _unscaled(state: np.ndarray, load_scale: float) -> np.ndarray:
    """A state of the system, in the load-scaled system's units (forces and deflections divided by ``load_scale``)."""
    z = np.array(state, dtype=float)
    z[:6] /= load_scale
    return z


def _settle(system, props, m, z, scale, tolerance, max_multiple):
    """Iterate the period map from ``z`` and solve the ``k``-fold map where the motion repeats after ``k`` periods.

    Returns ``(orbit, z)`` with ``orbit`` as :func:`_k_orbit` gives it for the first converged, stable orbit (of its
    own period, which may divide the ``k`` solved for), or ``(None, z)`` with the state where the search ended.
    """
    attempts = np.zeros(max_multiple + 1, dtype=int)
    retry_below = np.full(max_multiple + 1, SETTLED_RESIDUAL)  # a k is solved for once its residual is below this
    history = z[None, :].copy()  # the states at the latest period starts, the last one current
    previous = np.full(max_multiple + 1, np.inf)
    settled = 0
    for _ in range(dynamics.ATTRACTOR_SETTLING_PERIODS // max(1, dynamics.ATTRACTOR_CHECK_PERIODS) + 1):
        stretch = min(dynamics.ATTRACTOR_CHECK_PERIODS, dynamics.ATTRACTOR_SETTLING_PERIODS - settled)
        if stretch <= 0:
            break
        starts, _ = _advance(system, props, z, m, stretch)
        settled += stretch
        history = np.concatenate([history, starts[1:]])[-(max_multiple + 1):]
        z = history[-1].copy()
        if history.shape[0] <= max_multiple:
            continue
        residuals = np.full(max_multiple + 1, np.inf)
        for k in range(1, max_multiple + 1):
            residuals[k] = _residual(history[-1], history[-1 - k], scale)
        nearly = [k for k in range(1, max_multiple + 1) if residuals[k] < SETTLED_RESIDUAL]
        if nearly:
            k = nearly[0]  # the smallest: its multiples repeat too
            if residuals[k] < min(previous[k], retry_below[k]) and attempts[k] < ATTEMPTS_PER_MULTIPLE:  # closing in on it
                attempts[k] += 1
                orbit = _k_orbit_off(system, props, m, k, z, scale, tolerance)
                if _accepted(orbit):
                    return orbit, z
                # Not there yet (a start near the unstable period-1 orbit, where the motion repeats nearly as well, or
                # one from which Newton's steps cross a corner of the map): again once the motion has closed in tenfold.
                retry_below[k] = RETRY_FACTOR * residuals[k]
        previous = residuals
    for k in range(1, max_multiple + 1):  # every k once more, from where the iteration ended
        orbit = _k_orbit_off(system, props, m, k, z, scale, tolerance)
        if _accepted(orbit):
            return orbit, z
    return None, z


def _accepted(orbit) -> bool:
    """Whether a :func:`_k_orbit` result is a converged, stable orbit."""
    _, _, _, converged, largest, _, _ = orbit
    return converged and largest < 1.0 + dynamics.STABILITY_TOLERANCE


def _recorded(system, props, speed_rpm, period, m, z, scale, max_multiple, method, bifurcation) -> DynamicResponse:
    """The envelope of :data:`gearlib.dynamics.ATTRACTOR_RECORDED_PERIODS` periods recorded from ``z`` (``"not periodic"``)."""
    raw_periods = []
    starts = [z]
    for _ in range(dynamics.ATTRACTOR_RECORDED_PERIODS):
        z, _, raw = one_period_raw(system, props, z, m, record=True, jacobian=False)
        raw_periods.append(raw)
        starts.append(z)
    # how far from periodic: the smallest k-period residual at the end
    residual = min(_residual(starts[-1], starts[-1 - k], scale) for k in range(1, min(max_multiple, len(starts) - 1) + 1))
    # a motion that keeps growing over the record is no attractor: its envelope would only say when the record stopped
    swing = np.array([np.abs(raw[0][:, X]).max() for raw in raw_periods])
    kind = UNBOUNDED if _growing(swing) else NOT_PERIODIC
    return _periods_response(system, speed_rpm, period, m, raw_periods, 0, residual, False, False, method, starts[0], kind,
                             None, bifurcation)


def _growing(swing: np.ndarray) -> bool:
    """Whether a recorded motion's largest mesh deflection per period, ``swing``, keeps growing over the record:
    its second half's largest above :data:`DIVERGENCE_FACTOR` times its first half's, or each quarter's largest
    above the quarter's before by :data:`STEADY_GROWTH` (a slow, steady growth)."""
    half = swing.size // 2
    if swing[half:].max() > DIVERGENCE_FACTOR * swing[:half].max():
        return True
    quarters = [part.max() for part in np.array_split(swing, 4)]
    return all(later > (1.0 + STEADY_GROWTH) * earlier for earlier, later in zip(quarters, quarters[1:]))


STEADY_GROWTH = 0.01
"""See :func:`_growing`. [-]"""
DIVERGENCE_FACTOR = 1.25
"""A recorded motion whose largest mesh deflection over the second half of the record exceeds this many
times that over the first half keeps growing: ``response_type`` :data:`UNBOUNDED`, not attracting.  (The
largest swing of a bounded quasi-periodic or chaotic motion over two stretches of 50 periods is a sample
of the same maximum; on the presets' recorded attractors the two halves differ by a few per cent.) [-]"""


def _check_speed(speed_rpm) -> None:
    if isinstance(speed_rpm, bool) or not isinstance(speed_rpm, (int, float, np.integer, np.floating)) or not math.isfinite(speed_rpm) \
            or speed_rpm <= 0:
        raise ValueError(f"speed_rpm must be a finite number > 0; got {speed_rpm!r}")


def _check_orbit(orbit, speed_rpm: float, substeps) -> None:
    """A ValueError unless ``orbit`` is a period-1 :class:`DynamicResponse` at ``speed_rpm`` (with ``substeps``, if given)."""
    if not isinstance(orbit, DynamicResponse):
        raise ValueError(f"orbit must be a DynamicResponse (a period-1 orbit from steady_state); got {type(orbit).__name__}")
    if orbit.response_type != period_label(1):
        raise ValueError(f"orbit must be a period-1 orbit (response_type 'period-1'); got {orbit.response_type!r}")
    if not math.isclose(orbit.speed_rpm, float(speed_rpm), rel_tol=1e-12):
        raise ValueError(f"orbit must be the orbit at speed_rpm {float(speed_rpm):g}; got one at {orbit.speed_rpm:g} rpm")
    if substeps is not None and int(substeps) != orbit.substeps:
        raise ValueError(f"orbit must have the substeps asked for ({substeps}); got one of {orbit.substeps} substeps per interval")


# ---------------------------------------------------------------------------
# The bifurcation diagram
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class BifurcationDiagram:
    """The dynamic mesh load at one phase of each mesh period, over many periods after the transient, at each speed.

    A period-1 orbit gives one value at a speed, a period-k orbit ``k``,
    quasi-periodic or chaotic motion a spread of values.

    Attributes
    ----------
    speed_rpm : ndarray, shape (s,)
        Pinion speeds, in the order they were run (a run-up ascends). [rpm]
    load : ndarray, shape (s, r)
        Mesh force at ``phase`` of each of the ``r`` recorded periods at each speed. [N]
    static_load : float
        Static load along the line of action ``W``. [N]
    phase : float
        Where in the mesh period the load is taken, a fraction of it from
        the start of the mesh cycle (pair a at A). [-]
    transient_periods : int
        Mesh periods run at each speed before recording. [-]
    end_state : ndarray, shape (s, 7)
        The state ``[y, y', 1]`` at the end of each speed's run (a start for
        :func:`attractor_response` or :func:`periodic_orbit` on the branch the run followed). [m, m/s, -]
    """

    speed_rpm: np.ndarray
    load: np.ndarray
    static_load: float
    phase: float
    transient_periods: int
    end_state: np.ndarray = dataclasses.field(default=None, repr=False)

    @property
    def load_ratio(self) -> np.ndarray:
        """``load / static_load``, shape (s, r). [-]"""
        return self.load / self.static_load

    def distinct_values(self, relative_tolerance: float = 1e-3) -> np.ndarray:
        """How many distinct loads each speed's recorded periods show (values within ``relative_tolerance`` of the
        static load counted as one), shape (s,): 1 on a period-1 orbit, ``k`` on a period-k orbit. [-]"""
        if not (math.isfinite(relative_tolerance) and relative_tolerance > 0):
            raise ValueError(f"relative_tolerance must be finite and > 0; got {relative_tolerance}")
        ordered = np.sort(self.load, axis=1)
        gaps = np.diff(ordered, axis=1) > relative_tolerance * self.static_load
        return 1 + gaps.sum(axis=1)

    def to_frame(self):
        """One row per speed and recorded period: ``speed_rpm``, ``period``, ``load_N``, ``load_ratio``."""
        import pandas as pd

        speeds, recorded = self.load.shape
        return pd.DataFrame({
            "speed_rpm": np.repeat(self.speed_rpm, recorded),
            "period": np.tile(np.arange(recorded), speeds),
            "load_N": self.load.ravel(),
            "load_ratio": self.load_ratio.ravel(),
        })


def bifurcation_diagram(system: GearSystem, speeds_rpm, *, transient_periods: int = 300, recorded_periods: int = 40,
                        phase: float = 0.0, initial_state=None) -> BifurcationDiagram:
    """The bifurcation diagram over a run of speeds: the mesh load at one phase of each period after the transient.

    The speeds are run in the order given (ascending: a slow run-up;
    descending: a run-down), each from the state the previous one ended in
    (the first from ``initial_state``, default the static state), by
    iterating the compiled period map: ``transient_periods`` periods, then
    ``recorded_periods`` whose mesh force at ``phase`` is kept.  The work
    of each speed is capped by :data:`gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS`.

    Parameters
    ----------
    system : GearSystem
        The system.
    speeds_rpm : array_like, shape (s,)
        Pinion speeds, each ``> 0``, in the order of the run. [rpm]
    transient_periods : int
        Mesh periods at each speed before recording, ``>= 0``. [-]
    recorded_periods : int
        Mesh periods recorded at each speed, ``>= 1``. [-]
    phase : float
        Where in the mesh period the load is taken, ``0 <= phase < 1`` of
        it from the start of the mesh cycle; the substep start nearest it. [-]
    initial_state : array_like or None
        The state ``[y, y', 1]`` at the first speed; default the static state.

    Returns
    -------
    BifurcationDiagram

    Raises
    ------
    ValueError
        For bad arguments (naming the argument, the rule and the value);
        where :meth:`GearSystem.substeps` does; when one speed would advance
        more than :data:`gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS` substeps,
        or the motion is not finite.
    """
    speeds = np.asarray(speeds_rpm, dtype=float)
    if speeds.ndim != 1 or speeds.size < 1 or not np.all(np.isfinite(speeds)) or np.any(speeds <= 0):
        raise ValueError(f"speeds_rpm must be a 1-D sequence of at least one finite speed > 0 rpm; got {speeds_rpm!r}")
    for name, value, least in (("transient_periods", transient_periods, 0), ("recorded_periods", recorded_periods, 1)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < least:
            raise ValueError(f"{name} must be a whole number >= {least}; got {value!r}")
    if isinstance(phase, bool) or not isinstance(phase, (int, float, np.integer, np.floating)) or not 0.0 <= phase < 1.0:
        raise ValueError(f"phase must be a fraction of the mesh period, 0 <= phase < 1; got {phase!r}")
    load_scale, solved = load_scaled(system)
    start = _checked_state(initial_state)
    z = static_state(solved) if start is None else _unscaled(start, load_scale)
    n = system.mesh.intervals
    loads = np.empty((speeds.size, recorded_periods))
    ends = np.empty((speeds.size, 7))
    with one_blas_thread(), np.errstate(over="ignore", invalid="ignore"):
        for s, rpm in enumerate(speeds):
            m = system.substeps(rpm)
            props = Propagators(solved, system.mesh_period(rpm) / (n * m), budget=dynamics.MAX_SUBSTEP_EVALUATIONS)
            sample = min(int(round(phase * n * m)), n * m - 1)
            try:
                starts, _ = _advance(solved, props, z, m, transient_periods, sample)
                starts, recorded = _advance(solved, props, starts[-1], m, recorded_periods, sample)
            except WorkCapReached:
                raise ValueError(
                    f"at {rpm:.4g} rpm {transient_periods} + {recorded_periods} mesh periods of {n} intervals x {m} substeps exceed "
                    f"{dynamics.MAX_SUBSTEP_EVALUATIONS:.3g} substeps (gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS; switching exponentials "
                    f"included): lower transient_periods or recorded_periods, or raise the cap"
                ) from None
            z = starts[-1]
            if not (np.all(np.isfinite(z)) and np.all(np.isfinite(recorded))):
                raise ValueError(f"at {rpm:.4g} rpm the motion is not finite (it overflows double precision)")
            loads[s] = recorded * load_scale
            ends[s] = np.concatenate([z[:6] * load_scale, [1.0]])
    return BifurcationDiagram(speed_rpm=speeds.copy(), load=loads, static_load=float(system.transmitted_load), phase=float(phase),
                              transient_periods=int(transient_periods), end_state=ends)


def critical_multiplier(system: GearSystem, orbit: DynamicResponse) -> complex:
    """The Floquet multiplier of largest modulus of a period-1 ``orbit`` (an eigenvalue of its period map's Jacobian).

    Where it leaves the unit circle names how the orbit loses stability
    (:func:`bifurcation_type`): a sweep follows a branch on through a
    period doubling or a torus, and stops at a fold.

    Parameters
    ----------
    system : GearSystem
    orbit : DynamicResponse
        A period-1 orbit of ``system`` (:func:`gearlib.dynamics.steady_state`).

    Returns
    -------
    complex
    """
    if orbit.period_multiple != 1:
        raise ValueError(f"orbit must be a period-1 orbit; got a {orbit.response_type} response")
    m, n = int(orbit.substeps), system.mesh.intervals
    load_scale, solved = load_scaled(system)
    props = Propagators(solved, system.mesh_period(orbit.speed_rpm) / (n * m), budget=dynamics.MAX_SUBSTEP_EVALUATIONS)
    with one_blas_thread(), np.errstate(over="ignore", invalid="ignore"):
        _, jac, _ = one_period_raw(solved, props, _unscaled(orbit.initial_state, load_scale), m)
        multipliers = np.linalg.eigvals(jac[:6, :6])
    return complex(multipliers[int(np.argmax(np.abs(multipliers)))])
