"""Brute-force reference (tests and benchmarks): the same equations integrated by ``solve_ivp``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .contact import X
from .preparation import equation_matrices, mesh_vectors
from .system import GearSystem, static_state


def reference_response(system: GearSystem, speed_rpm: float, *, periods: int = 200, rtol: float = 1e-10,
                       initial_state=None, contact_events: bool = False):
    """Integrate the same equations with ``scipy.integrate.solve_ivp``, from the static state or a given state.

    A slow, independent check of :func:`steady_state`: the right-hand side
    is evaluated directly (no matrix exponentials and no contact modes):
    each pair in mesh touches while the current deflection exceeds its
    separation and then carries ``k_i (x - e_i) + c_i x'``, the back flanks
    strike as a whole mesh below ``-B_h`` (``K_g (x + B_h) + C_g x'``),
    each touching pair's friction torques act with its force (no friction
    on the back flanks), and the integration runs
    ``periods`` mesh periods; the last period is returned.  Each interval
    is integrated on its own (the stiffness steps between them), and with
    ``contact_events`` each is split where the deflection crosses a pair's
    separation or the backlash, so that the integrator never steps across
    the jump of the damping force there.

    From the static state (default) the transients must decay, and the
    lightly damped shaft modes need many periods at low speed; and where
    two stable solutions coexist, the static state reaches one of them.
    Started on a computed orbit (``initial_state``, e.g.
    :attr:`DynamicResponse.initial_state`), a few periods show whether the
    orbit is a periodic solution of the equations and an attracting one: an
    unstable orbit drifts away.

    Parameters
    ----------
    system : GearSystem
    speed_rpm : float
        Pinion speed. [rpm]
    periods : int
        Mesh periods to integrate, ``>= 1``.
    rtol : float
        The integrator's relative tolerance. [-]
    initial_state : array_like or None
        ``[y, y', 1]`` (7 values) at the start of a mesh period, or None for
        rest at the static state.
    contact_events : bool
        Stop and restart the integration at every contact switch (solve_ivp events).

    Returns
    -------
    dynamic_load : ndarray, shape (n,)
        Mesh force at the end of each interval of the last period, as
        :attr:`DynamicResponse.dynamic_load`. [N]

    Raises
    ------
    ValueError
        Where :meth:`GearSystem.substeps` does (the integrator's steps, like
        the substeps, follow from the highest natural frequency), or for
        ``periods < 1``.
    """
    return reference_motion(system, speed_rpm, periods=periods, recorded_periods=1, rtol=rtol, initial_state=initial_state,
                            contact_events=contact_events).dynamic_load[-1]


MAX_EVENTS_PER_INTERVAL = 16
"""Most contact switches :func:`reference_motion` stops at within one interval; past them it integrates the rest of
the interval in one piece (two a pair and the back side, for three pairs, is 8). [-]"""


@dataclass(frozen=True)
class ReferenceMotion:
    """The last periods of a :func:`reference_motion` integration.

    Attributes
    ----------
    dynamic_load : ndarray, shape (r, n)
        Mesh force at the end of each interval of each of the last ``r`` periods, as
        :attr:`DynamicResponse.dynamic_load`. [N]
    final_state : ndarray, shape (7,)
        ``[y, y', 1]`` at the end of the integration. [m, m/s, -]
    """

    dynamic_load: np.ndarray
    final_state: np.ndarray


def reference_motion(system: GearSystem, speed_rpm: float, *, periods: int = 200, recorded_periods: int = 1, rtol: float = 1e-10,
                     initial_state=None, contact_events: bool = False) -> ReferenceMotion:
    """:func:`reference_response` keeping the last ``recorded_periods`` periods (e.g. the two of a period-2 orbit) and the end state.

    Parameters
    ----------
    system : GearSystem
    speed_rpm : float
        Pinion speed. [rpm]
    periods : int
        Mesh periods to integrate, ``>= 1``.
    recorded_periods : int
        Of them, the last ones whose loads are kept, ``1 <= recorded_periods <= periods``.
    rtol : float
        The integrator's relative tolerance. [-]
    initial_state : array_like or None
        ``[y, y', 1]`` (7 values) at the start of a mesh period, or None for rest at the static state.
    contact_events : bool
        Stop and restart the integration at every contact switch (solve_ivp events).

    Returns
    -------
    ReferenceMotion

    Raises
    ------
    ValueError
        As :func:`reference_response`, and for ``recorded_periods`` outside ``1 .. periods``.
    """
    from scipy.integrate import solve_ivp

    if isinstance(periods, bool) or not isinstance(periods, (int, np.integer)) or periods < 1:
        raise ValueError(f"periods must be a whole number >= 1; got {periods}")
    if isinstance(recorded_periods, bool) or not isinstance(recorded_periods, (int, np.integer)) or not 1 <= recorded_periods <= periods:
        raise ValueError(f"recorded_periods must be a whole number from 1 to periods ({periods}); got {recorded_periods}")
    system.substeps(speed_rpm)  # raises when the highest mode is beyond MAX_SUBSTEPS_PER_INTERVAL
    b, f0, p, q, h0 = equation_matrices(system)
    hs = mesh_vectors(system, b, h0)
    n = system.mesh.intervals
    period = system.mesh_period(speed_rpm)
    k_total = system.mesh.stiffness
    c_total = system.mesh_damping
    pair_k = system.mesh.contact_stiffness.T  # (n, P)
    pair_e = system.mesh.contact_separation.T
    pair_c = c_total * pair_k / k_total[:, None]  # each pair's share of C_g, in proportion to its stiffness
    bh = system.backlash

    def pair_forces(j, x, v):
        """Each pair's force [N], shape (P,), and whether the back flanks strike (then the whole mesh's, in row 0)."""
        if x < -bh:
            return np.concatenate([[k_total[j] * (x + bh) + c_total * v], np.zeros(pair_k.shape[1] - 1)]), True
        touching = (pair_k[j] > 0) & (x > pair_e[j])
        return np.where(touching, pair_k[j] * (x - pair_e[j]) + pair_c[j] * v, 0.0), False

    def force(j, x, v):
        """The mesh force [N]: the pairs' sum."""
        return float(pair_forces(j, x, v)[0].sum())

    def mesh_terms(j, x, v):
        """The mesh's terms of y'': on the back flanks the whole mesh's force (no friction), on the drive
        flanks each touching pair's force along its own direction (its friction torques included)."""
        forces, back = pair_forces(j, x, v)
        return h0 * forces[0] if back else forces @ hs[:, j]

    def right_hand_side(j):
        """y' and y'' in interval ``j`` (its stiffness, separations and friction: the law of the interval being integrated)."""
        def rhs(t, z):
            y, v = z[:3], z[3:]
            return np.concatenate([v, f0 - p @ y - q @ v - mesh_terms(j, y[X], v[X])])
        return rhs

    rhs_of = [right_hand_side(j) for j in range(n)]
    thresholds_of = [np.concatenate([[-bh], pair_e[j][pair_k[j] > 0]]) for j in range(n)]

    def switch_events(j, z):
        """solve_ivp events at the deflections where interval ``j``'s contact law switches, each watching for the
        crossing away from the side ``z`` is on (at a threshold itself, to 1e-9 of it, the side its rate leads to)."""
        events = []
        for threshold in thresholds_of[j]:
            def event(t, state, threshold=threshold):
                return state[X] - threshold
            on_it = abs(z[X] - threshold) <= 1e-9 * max(abs(threshold), abs(z[X]), 1e-12)  # where an event stopped
            above = z[3 + X] > 0 if on_it else z[X] > threshold
            event.terminal, event.direction = True, (-1.0 if above else 1.0)
            events.append(event)
        return events

    def advance(j, z):
        """Integrate interval ``j`` from ``z``; the state at its end."""
        t0, t1 = j * dt_interval, (j + 1) * dt_interval
        for _ in range(MAX_EVENTS_PER_INTERVAL + 1 if contact_events else 1):
            sol = solve_ivp(rhs_of[j], (t0, t1), z, method="DOP853", rtol=rtol, atol=1e-14 * max(1.0, np.abs(z).max()),
                            events=switch_events(j, z) if contact_events and t0 < t1 else None)
            z = sol.y[:, -1]
            if sol.status != 1 or sol.t[-1] >= t1:  # the end of the interval (or no event): done
                return z
            t0 = sol.t[-1]  # a contact switch: restart there
        return solve_ivp(rhs_of[j], (t0, t1), z, method="DOP853", rtol=rtol, atol=1e-14 * max(1.0, np.abs(z).max())).y[:, -1]

    if initial_state is None:
        z = static_state(system)[:6]
    else:
        z = np.asarray(initial_state, dtype=float)
        if z.shape != (7,) or not np.all(np.isfinite(z)):
            raise ValueError(f"initial_state must be 7 finite values (a DynamicResponse.initial_state); got {initial_state!r}")
        z = z[:6].copy()
    dt_interval = period / n
    for _ in range(periods - recorded_periods):
        for j in range(n):  # restart at each stiffness step: the right-hand side jumps there
            z = advance(j, z)
    loads = np.empty((recorded_periods, n))
    for r in range(recorded_periods):
        for j in range(n):
            z = advance(j, z)
            loads[r, j] = force(j, z[X], z[3 + X])
    return ReferenceMotion(dynamic_load=loads, final_state=np.concatenate([z, [1.0]]))
