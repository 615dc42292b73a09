"""The periodic steady state at one speed: shooting, the report's iteration, stability, load scaling."""

from __future__ import annotations

import dataclasses
import inspect
import math
import warnings

import numpy as np
import scipy.linalg.lapack

from .. import dynamics  # the package: its module settings are read at call time
from .contact import X
from .kernel import all_finite, periodicity_residual, shoot, spectral_radius_bound
from .propagation import (SWITCH_REFINEMENTS, Propagators, WorkCapError, WorkCapReached, keeps_schedule, linear_solutions, one_blas_thread,
                          one_period, one_period_raw, recording_of)
from .response import DynamicResponse, recorded_response
from .system import GearSystem, load_scaled, state_scales, static_state


class ConvergenceWarning(UserWarning):
    """The steady-state solver did not reach a periodic solution."""


def solve_or_least_squares(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a x = b`` (``a`` (6, 6) [-], ``b`` (6,) [m, m/s]); the minimum-norm least-squares ``x`` when ``a`` is singular.

    ``a`` is the period map's Jacobian minus the identity.  It is singular
    when a Floquet multiplier is exactly 1: with no damping at all, for
    example, when the teeth stay apart for a whole period and the free
    relative rotation is neutral.  Newton then takes the least-squares step,
    and the convergence test and its warning decide the outcome.
    """
    try:
        return np.linalg.solve(a, b)
    except np.linalg.LinAlgError:
        return np.linalg.lstsq(a, b, rcond=None)[0]


def _affine_fixed_point(jac: np.ndarray) -> np.ndarray:
    """Fixed point of the affine period map z -> jac z (z[6] = 1)."""
    a = jac[:6, :6] - np.eye(6)
    return np.concatenate([solve_or_least_squares(a, -jac[:6, 6]), [1.0]])


def steady_state(
    system: GearSystem,
    speed_rpm: float,
    *,
    method: str = "shooting",
    substeps: int | None = None,
    tolerance: float = 1e-10,
    max_iterations: int = 60,
    initial_state: np.ndarray | None = None,
    settling_periods: int | None = None,
) -> DynamicResponse:
    """Periodic steady-state response at one pinion speed.

    This is one periodic orbit: the one reached from the static state (or
    from ``initial_state``).  Where the teeth separate, a second stable orbit
    can coexist at the same speed (the upper branch of a run-down);
    :func:`gearlib.study.solutions_at` finds both, and
    :func:`gearlib.study.speed_sweep` follows both branches over speed.

    Parameters
    ----------
    system : GearSystem
        The system.
    speed_rpm : float
        Pinion speed, ``> 0``. [rpm]
    method : {"shooting", "report"}
        ``"shooting"`` (default): one linear solve while the teeth stay in
        contact, Newton on the period map when they separate.
        ``"report"``: the report's iteration, averaging the start and end
        states of a period until Eq. (III.2) holds (0.1 %).
    substeps : int or None
        Substeps per interval, at most :data:`MAX_SUBSTEPS_PER_INTERVAL`;
        default from the highest natural frequency
        (:meth:`GearSystem.substeps`).
    tolerance : float
        Relative periodicity tolerance of the shooting method, ``> 0``. [-]
    max_iterations : int
        Limit of Newton steps (shooting) or averaging steps x 10 (report), ``>= 1``.
    initial_state : ndarray or None
        A starting state (e.g. the solution at a nearby speed).
    settling_periods : int or None
        Mesh periods of plain time stepping before Newton when the teeth
        separate, at most :data:`SETTLING_PERIODS`; default
        :data:`SETTLING_PERIODS` from the linear orbit and
        :data:`CONTINUATION_SETTLING_PERIODS` from ``initial_state``.

    Returns
    -------
    DynamicResponse

    Raises
    ------
    ValueError
        For bad arguments; when the highest natural frequency needs more
        than :data:`MAX_SUBSTEPS_PER_INTERVAL` substeps per interval at this
        speed; when the solve would advance more than
        :data:`MAX_SUBSTEP_EVALUATIONS` substeps; and when the result is not
        finite.  Each message names the values responsible.
    """
    return _steady_state(system, speed_rpm, method, substeps, tolerance, max_iterations, initial_state, settling_periods, linear_first=True)


def substep_steady_state(system: GearSystem, speed_rpm: float, **options) -> DynamicResponse:
    """:func:`steady_state` (same ``options``) where the batched linear solve
    (:func:`gearlib.dynamics.linear_steady_states`) has already found, at
    this speed, that the teeth leave their static contact modes: straight to
    the substep solve, without trying the linear solve again (a sweep's
    shortcut; the result is :func:`steady_state`'s)."""
    arguments = inspect.signature(steady_state).bind(system, speed_rpm, **options)
    arguments.apply_defaults()  # steady_state's own defaults
    return _steady_state(**arguments.arguments, linear_first=False)


def _steady_state(system, speed_rpm, method, substeps, tolerance, max_iterations, initial_state, settling_periods,
                  linear_first) -> DynamicResponse:
    """:func:`steady_state`; with ``linear_first`` False, a shooting solve from the static state skips the batched linear solve."""
    if method not in dynamics.METHODS:
        raise ValueError(f"method must be one of {dynamics.METHODS}; got {method!r}")
    if not (isinstance(tolerance, (int, float, np.floating, np.integer)) and np.isfinite(tolerance) and tolerance > 0):
        raise ValueError(f"tolerance must be finite and > 0; got {tolerance}")
    if isinstance(max_iterations, bool) or not isinstance(max_iterations, (int, np.integer)) or max_iterations < 1:
        raise ValueError(f"max_iterations must be a whole number >= 1; got {max_iterations}")
    if settling_periods is not None and (isinstance(settling_periods, bool) or not isinstance(settling_periods, (int, np.integer))
                                         or not 0 <= settling_periods <= dynamics.SETTLING_PERIODS):
        raise ValueError(f"settling_periods must be a whole number within 0-{dynamics.SETTLING_PERIODS}; got {settling_periods}")
    period = system.mesh_period(speed_rpm)
    if substeps is None:
        m = system.substeps(speed_rpm)
    else:
        if isinstance(substeps, bool) or not isinstance(substeps, (int, np.integer, float, np.floating)) or not np.isfinite(substeps) or int(substeps) != substeps:
            raise ValueError(f"substeps must be a whole number >= 1; got {substeps}")
        m = int(substeps)
        if m < 1:
            raise ValueError(f"substeps must be >= 1; got {substeps}")
        if m > dynamics.MAX_SUBSTEPS_PER_INTERVAL:
            raise ValueError(f"substeps must be at most {dynamics.MAX_SUBSTEPS_PER_INTERVAL} (gearlib.dynamics.MAX_SUBSTEPS_PER_INTERVAL); got {substeps}")
    n = system.mesh.intervals
    least = 3 * n * m  # the linear solve: its period map, the check of its orbit, the recorded period
    if least > dynamics.MAX_SUBSTEP_EVALUATIONS:
        raise ValueError(
            f"at {speed_rpm:.4g} rpm one mesh period is {n} intervals x {m} substeps and a solve needs at least 3 periods: "
            f"{least:.3g} substeps, more than {dynamics.MAX_SUBSTEP_EVALUATIONS:.3g} (gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS); "
            f"use fewer intervals (mesh stiffness positions) or substeps"
        )
    start = None
    if initial_state is not None:
        start = np.array(initial_state, dtype=float)
        if start.shape != (7,) or not np.all(np.isfinite(start)):
            raise ValueError(f"initial_state must be 7 finite values (a DynamicResponse.initial_state); got {initial_state!r}")

    if method == "shooting" and start is None and linear_first:
        linear = linear_solutions(system, np.array([speed_rpm]), substeps=m)[0]
        if linear is not None:
            response, largest_multiplier = linear
            _warn_if_not_periodic(response, largest_multiplier, stacklevel=4)
            return response

    load_scale, solved = load_scaled(system)
    if start is not None:
        start[:6] /= load_scale

    dt = period / (n * m)
    props = Propagators(solved, dt, budget=dynamics.MAX_SUBSTEP_EVALUATIONS)
    try:
        with one_blas_thread(), np.errstate(over="ignore", invalid="ignore"):  # overflow is caught below, with a message
            scale = np.concatenate([state_scales(solved, speed_rpm), [1.0]])
            if method == "shooting":
                z0, iterations, converged, evaluation = _shoot(solved, props, m, scale, tolerance, max_iterations, start, settling_periods)
            else:
                z0, iterations, converged = _report_iteration(solved, props, m, start, 10 * max_iterations)
                evaluation = one_period_raw(solved, props, z0, m, record=True)
            z_end, jac, raw = evaluation if evaluation is not None else one_period_raw(solved, props, z0, m, record=True)
            recording = recording_of(solved, m, raw)
            finite, residual = periodicity_residual(np.ascontiguousarray(z0, dtype=float), z_end, jac, scale)
            if not finite:
                _require_finite(system, speed_rpm, "the periodic state", np.concatenate([z0, z_end, jac.ravel()]))  # raises
            residual = float(residual)
            largest_multiplier = spectral_radius_bound(jac, MULTIPLIER_BOUND_SQUARINGS)  # an upper bound: enough where below 1
            if not largest_multiplier < 1.0 + dynamics.STABILITY_TOLERANCE - MULTIPLIER_BOUND_MARGIN:
                largest_multiplier = largest_floquet_multiplier(jac)  # near or above 1: the eigenvalues decide, and the warning names them
    except WorkCapReached:
        raise WorkCapError(
            speed_rpm, props.periods,
            f"at {speed_rpm:.4g} rpm the {method} solve gave up after {props.periods} mesh periods of {n} intervals x {m} substeps "
            f"({props.work:.3g} substeps advanced, switching exponentials included; at most {dynamics.MAX_SUBSTEP_EVALUATIONS:.3g}, "
            f"gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS): lower max_iterations ({max_iterations}) or the substeps, or check the "
            f"inertias and stiffnesses (the substeps follow from the highest natural frequency)"
        ) from None
    except (np.linalg.LinAlgError, OverflowError) as exc:
        raise ValueError(f"at {speed_rpm:.4g} rpm the steady state cannot be computed in double precision ({exc}); {_values(system)}") from exc
    stable = largest_multiplier < 1.0 + dynamics.STABILITY_TOLERANCE
    if method == "shooting":
        converged = converged and residual < accepted_residual(tolerance)
    response = recorded_response(solved, speed_rpm, period, m, recording, iterations, residual, converged, stable, method, z0)
    if load_scale != 1.0:
        response = rescaled(response, load_scale, system)
    if not _response_is_finite(response):
        _require_finite(  # raises
            system, speed_rpm, "the dynamic load",
            np.concatenate([response.dynamic_load, response.load_samples, response.deflection_samples, [response.dynamic_factor, response.peak_factor, response.residual]]),
        )
    _warn_if_not_periodic(response, largest_multiplier, stacklevel=4)
    return response


def _warn_if_not_periodic(response: DynamicResponse, largest_multiplier: float, stacklevel: int) -> None:
    """The ConvergenceWarning of :func:`steady_state` for a response that did not converge or is unstable
    (``stacklevel`` as :func:`warnings.warn`'s, from this function)."""
    if not response.converged:
        warnings.warn(
            f"steady state at {response.speed_rpm:g} rpm did not converge ({response.method}, {response.iterations} iterations, "
            f"residual {response.residual:.2e}): the response is not periodic with the mesh period",
            ConvergenceWarning,
            stacklevel=stacklevel,
        )
    elif not response.stable:
        warnings.warn(
            f"the periodic solution at {response.speed_rpm:g} rpm is unstable (largest Floquet multiplier "
            f"{largest_multiplier:.4f}): near a parametric resonance the response is not periodic with the mesh period",
            ConvergenceWarning,
            stacklevel=stacklevel,
        )


def rescaled(response: DynamicResponse, scale: float, system: GearSystem) -> DynamicResponse:
    """A response of the load-scaled system (:func:`gearlib.dynamics.system.load_scaled`), scaled back to ``system``:
    forces [N] and deflections [m] times ``scale`` [-]."""
    with np.errstate(over="ignore"):
        return dataclasses.replace(
            response,
            static_load=float(system.transmitted_load),
            dynamic_load=response.dynamic_load * scale,
            load_samples=response.load_samples * scale,
            deflection_samples=response.deflection_samples * scale,
            tooth_load=None if response.tooth_load is None else response.tooth_load * scale,
            pair_load=response.pair_load * scale,
            initial_state=np.concatenate([response.initial_state[:6] * scale, response.initial_state[6:]]),
        )


def _values(system: GearSystem) -> str:
    """The system's magnitudes, for an error message."""
    k = system.mesh.stiffness
    return (
        f"check transmitted_load {system.transmitted_load:.3g} N, the inertias (motor, pinion, gear, load) "
        f"{system.motor_inertia:.3g}, {system.pinion_inertia:.3g}, {system.gear_inertia:.3g}, {system.load_inertia:.3g} kg m^2, "
        f"the shaft stiffnesses {system.input_shaft_stiffness:.3g} and {system.output_shaft_stiffness:.3g} N m/rad, "
        f"the mesh stiffness {k.min():.3g} to {k.max():.3g} N/m and the base radii {system.pinion_base_radius:.3g} and "
        f"{system.gear_base_radius:.3g} m"
    )


def _response_is_finite(response: DynamicResponse) -> bool:
    """Whether a response's dynamic load, mesh force and deflection samples, factors and residual are all finite."""
    return (math.isfinite(response.dynamic_factor) and math.isfinite(response.peak_factor) and math.isfinite(response.residual)
            and all_finite(response.dynamic_load, response.load_samples, response.deflection_samples))


MULTIPLIER_BOUND_SQUARINGS = 20
"""Squarings of the Floquet multipliers' upper bound (kernel.spectral_radius_bound): it exceeds the largest
multiplier by a factor of about ``kappa^(2^-20)`` (``kappa`` the eigenvectors' condition). [-]"""
MULTIPLIER_BOUND_MARGIN = 1e-12
"""Below ``1 + STABILITY_TOLERANCE`` by this much, the bound proves the orbit stable (it carries some 20 eps of
rounding); otherwise the eigenvalues are computed. [-]"""


def largest_floquet_multiplier(jac: np.ndarray) -> float:
    """The largest Floquet multiplier ``max |eig(jac[:6, :6])|`` of a finite period-map Jacobian. [-]

    LAPACK's ``dgeev`` (eigenvalues only), as :func:`numpy.linalg.eigvals`
    computes them, called directly: numpy's wrapper costs twice the solve.
    Raises :class:`numpy.linalg.LinAlgError` if the QR iteration fails, as numpy does.
    """
    real, imaginary, _, _, info = scipy.linalg.lapack.dgeev(jac[:6, :6], compute_vl=0, compute_vr=0)
    if info != 0:
        raise np.linalg.LinAlgError("Eigenvalues did not converge")
    return float(np.hypot(real, imaginary).max())


def _require_finite(system: GearSystem, speed_rpm: float, what: str, values: np.ndarray) -> None:
    if not np.all(np.isfinite(values)):
        raise ValueError(
            f"at {speed_rpm:.4g} rpm {what} is not finite (it overflows double precision): the steady state cannot be "
            f"computed for these values; {_values(system)}"
        )


def _shoot(system, props, m, scale, tolerance, max_iterations, initial_state, settling_periods=None):
    """Newton's method with a line search on the period map: ``(z0, iterations, converged, evaluation)``.

    ``evaluation`` is Newton's last period map, from the returned ``z0``,
    ``(z_end, jacobian, raw recording)`` (:func:`one_period_raw`), which
    :func:`steady_state` keeps instead of advancing the same period once
    more; None for the linear orbit (its period is advanced again with the
    contact modes tested, as every result's is).
    """
    # First the linear map: each interval in its static contact mode.  If its orbit keeps those modes, done.
    # (From a given initial state, e.g. a nearby speed's orbit, Newton starts there instead.)
    if initial_state is None:
        _, jac, _ = one_period(system, props, np.eye(7)[6], m, linear_only=True)
        z = _affine_fixed_point(jac)
        _, _, recording = one_period(system, props, z, m, linear_only=True, record=True)
        if keeps_schedule(system, recording.states[None, :, X].reshape(1, system.mesh.intervals, m))[0]:
            return z, 1, True, None
    else:
        z = np.array(initial_state, dtype=float)
    # The teeth separate.  A few periods of plain time stepping first let the
    # well-damped mesh mode settle on the attracting orbit (the linear fixed
    # point already has the slow shaft modes nearly right); then Newton on
    # the period map (saltation-corrected Jacobian) with a backtracking line
    # search on the periodicity residual, in compiled code (kernel.shoot):
    # - a residual below ``tolerance`` is converged;
    # - no progress for STAGNATION_ITERATIONS steps stops: far from periodic, not converging from
    #   here; at the rounding floor of a separating orbit (the switch instants carry about 1e-10 of
    #   relative error) the orbit is found, and it is accepted as steady_state's final check does;
    # - when not even 1/128 of the Newton step (LINE_SEARCH_HALVINGS trials) lowers the residual, the
    #   orbit this start followed has ended (a fold of its branch, where a sweep jumps) or lies at the
    #   rounding floor: it stops there too, rather than after STAGNATION_ITERATIONS more searches of
    #   8 periods each, which halves what a sweep spends at its jumps; the caller then retries in
    #   smaller steps or from elsewhere.
    if settling_periods is None:
        settling_periods = dynamics.SETTLING_PERIODS if initial_state is None else dynamics.CONTINUATION_SETTLING_PERIODS
    z0, iterations, converged, capped, z_end, jac, states, modes, end_states, work, periods = shoot(
        np.ascontiguousarray(z, dtype=float), props.tables, props.ready, props.generators, props.balance, props.thresholds, props.schedule,
        int(m), float(props.dt), float(system.backlash), np.ascontiguousarray(scale, dtype=float), float(tolerance),
        float(accepted_residual(tolerance)), int(max_iterations), int(settling_periods), LINE_SEARCH_HALVINGS,
        float(dynamics.STAGNATION_FACTOR), int(dynamics.STAGNATION_ITERATIONS), int(props.work), float(props.budget),
        int(dynamics.TAYLOR_TERMS), SWITCH_REFINEMENTS, int(dynamics.SWITCH_EXPONENTIAL_COST),
    )
    props.work, props.periods = work, props.periods + periods
    if capped:
        raise WorkCapReached
    return z0, iterations, converged, (z_end, jac, (states, modes, end_states))


LINE_SEARCH_HALVINGS = 8
"""Trial steps of Newton's backtracking line search on the period map: the full step, then halved. [-]"""


def accepted_residual(tolerance: float) -> float:
    """The periodicity residual a shooting solve accepts as converged: Newton aims at ``tolerance``,
    and a result within 1000 times it (at least 1e-8) is periodic to far better than the plots show. [-]"""
    return max(tolerance * 1e3, 1e-8)


def _report_iteration(system, props, m, initial_state, max_iterations):
    """The report's procedure (§III.1.2): average start and end states until Eq. (III.2)."""
    z = static_state(system) if initial_state is None else np.array(initial_state, dtype=float)
    for iteration in range(1, max_iterations + 1):
        z_end, _, _ = one_period(system, props, z, m)
        dy, dv = np.abs(z_end[:3] - z[:3]), np.abs(z_end[3:6] - z[3:6])
        y_ok = np.all(dy <= 1e-3 * np.abs(z[:3]) + 1e-15)
        v_scale = max(float(np.max(np.abs(z[3:6]))), 1e-3 * float(np.max(np.abs(z[:3]))) * 2 * np.pi / (props.dt * system.mesh.intervals * m))
        v_ok = np.all(dv <= 1e-3 * v_scale)
        if y_ok and v_ok:  # Eq. (III.2)
            return z_end, iteration, True
        z = 0.5 * (z + z_end)
    return z, max_iterations, False



CONTRACTION_PERIODS, CONTRACTION_FACTOR, CONTRACTION_DISTANCE = 3, 0.7, 1.0
"""A screened state whose distance to a known orbit has shrunk by at least ``CONTRACTION_FACTOR`` in each
of the last ``CONTRACTION_PERIODS`` periods, to below ``CONTRACTION_DISTANCE`` (in the state's
convergence scales: a static deflection), is closing in on that orbit geometrically, as on a
stable orbit's basin: :func:`settled_states` stops it there (a state settling on another orbit
would stop closing in). [-]"""


def _contracting_onto(history: list) -> bool:
    """Whether the distances ``history`` (one a period) close in geometrically: see :data:`CONTRACTION_PERIODS`."""
    if len(history) <= CONTRACTION_PERIODS or history[-1] >= CONTRACTION_DISTANCE:
        return False
    recent = history[-CONTRACTION_PERIODS - 1:]
    return all(later <= CONTRACTION_FACTOR * earlier for earlier, later in zip(recent, recent[1:]))


def settled_states(system: GearSystem, speed_rpm: float, states, periods: int, *, orbits=(), distance: float = 0.0) -> list:
    """Each state after ``periods`` mesh periods of plain time stepping: the period map iterated.

    What the gears do from given states, without looking for a periodic
    orbit.  With ``orbits`` (states of periodic orbits known at this speed),
    a state that comes within ``distance`` of one of them (the largest
    difference in the convergence scales of the state: the static
    deflection, and that times the mesh frequency), or closes in on one
    geometrically (:data:`CONTRACTION_PERIODS`), is on its way there and
    is not advanced further: its entry is None.
    :func:`gearlib.study.speed_sweep` screens its seeded starts so.

    Parameters
    ----------
    system : GearSystem
    speed_rpm : float
        Pinion speed, ``> 0``. [rpm]
    states : sequence of array_like
        Each ``[y, y', 1]`` (7 values) at the start of a mesh period [m, m/s, -].
    periods : int
        Mesh periods to advance, ``>= 0``.
    orbits : sequence of array_like
        States of known orbits at the start of a mesh period [m, m/s, -].
    distance : float
        Distance from a known orbit at which a state stops, ``>= 0``. [-]

    Returns
    -------
    list of (ndarray, shape (7,)) or None

    Raises
    ------
    ValueError
        For a state that is not 7 finite values, a bad ``periods`` or
        ``distance``, more work than :data:`MAX_SUBSTEP_EVALUATIONS` in all,
        or a state that does not stay finite.
    """
    starts = [np.array(state, dtype=float) for state in states]
    for state, z in zip(states, starts):
        if z.shape != (7,) or not np.all(np.isfinite(z)):
            raise ValueError(f"each state must be 7 finite values (a DynamicResponse.initial_state); got {state!r}")
    if isinstance(periods, bool) or not isinstance(periods, (int, np.integer)) or periods < 0:
        raise ValueError(f"periods must be a whole number >= 0; got {periods!r}")
    if not (math.isfinite(distance) and distance >= 0):
        raise ValueError(f"distance must be finite and >= 0; got {distance!r}")
    m = system.substeps(speed_rpm)
    load_scale, solved = load_scaled(system)
    targets = [np.array(orbit, dtype=float)[:6] / load_scale for orbit in orbits]
    scale = state_scales(solved, speed_rpm)
    props = Propagators(solved, system.mesh_period(speed_rpm) / (system.mesh.intervals * m), budget=dynamics.MAX_SUBSTEP_EVALUATIONS)
    ends = []
    try:
        with one_blas_thread(), np.errstate(over="ignore", invalid="ignore"):
            for z in starts:
                z[:6] /= load_scale
                history = []  # distance to the nearest known orbit after each period
                for _ in range(int(periods)):
                    z, _, _ = one_period_raw(solved, props, z, m, jacobian=False)
                    if targets:
                        history.append(min(float(np.max(np.abs(z[:6] - target) / scale)) for target in targets))
                    if history and (history[-1] < distance or _contracting_onto(history)):
                        z = None
                        break
                if z is not None:
                    _require_finite(system, speed_rpm, "the state", z)
                    z[:6] *= load_scale
                ends.append(z)
    except WorkCapReached:
        raise WorkCapError(speed_rpm, len(starts) * periods, f"at {speed_rpm:.4g} rpm {len(starts)} x {periods} mesh periods of {system.mesh.intervals} intervals x {m} substeps "
                         f"are more than {dynamics.MAX_SUBSTEP_EVALUATIONS:.3g} substeps (gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS)") from None
    return ends
