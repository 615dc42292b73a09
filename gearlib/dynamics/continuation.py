"""Pseudo-arclength continuation of a period-1 orbit in speed: around a fold, along the unstable part of its branch.

A sweep follows each stable branch in speed (:func:`gearlib.study.speed_sweep`)
and locates its folds, where the branch turns back and the gears jump.
Between two folds lies the unstable part of the branch, which no run and no
integration reaches: :func:`arclength_branch` traces it.  The unknowns are
the orbit's state at the start of a mesh period and the speed together,
``u = (z, n)``; each step predicts along the branch's tangent (the null
vector of ``[dP/dz - I, dP/dn]``, with ``P`` the period map) and corrects by
Newton's method on the periodicity condition ``P(z; n) = z`` and the
pseudo-arclength condition ``t . (u - u_predicted) = 0`` (Keller's method;
Allgower and Georg, *Introduction to Numerical Continuation Methods*, ch. 2),
so that the fold is a regular point and the branch is followed around it.
``dP/dz`` is the period map's saltation-corrected Jacobian, ``dP/dn`` a
central difference in speed.  The state and the speed are scaled by the
convergence scales of the state and by the starting speed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import dynamics  # the package: its module settings are read at call time
from .propagation import Propagators, WorkCapReached, one_blas_thread, one_period_raw
from .response import DynamicResponse
from .system import GearSystem, solver_load_scale, state_scales

ARC_STEP = 0.05
"""First arclength step, in the scaled unknowns (static deflections, and the speed over the start's). [-]"""
ARC_STEP_RANGE = (1e-4, 0.5)
"""Smallest and largest arclength step; below the smallest the trace stops. [-]"""
ARC_NEWTON_ITERATIONS = 8
"""Most corrector iterations of one step; a step that needs more is halved. [-]"""
ARC_TOLERANCE = 1e-9
"""Corrector convergence: the scaled periodicity residual and the last correction below this. [-]"""
SPEED_DIFFERENCE = 1e-6
"""Relative speed step of the central difference ``dP/dn``. [-]"""


@dataclass(frozen=True)
class ArcBranch:
    """Points of a branch traced by :func:`arclength_branch`, in the order traced.

    Attributes
    ----------
    speed_rpm : ndarray, shape (p,)
        Pinion speed of each point. [rpm]
    initial_state : ndarray, shape (p, 7)
        The orbit's state ``[y, y', 1]`` at the start of a mesh period. [m, m/s, -]
    stable : ndarray of bool, shape (p,)
        Whether the orbit is stable (every Floquet multiplier inside the unit circle).
    largest_multiplier : ndarray, shape (p,)
        Modulus of the largest Floquet multiplier. [-]
    """

    speed_rpm: np.ndarray
    initial_state: np.ndarray
    stable: np.ndarray
    largest_multiplier: np.ndarray


class _PeriodMap:
    """The period map of ``system`` at any speed, with ``m`` substeps per interval, in scaled unknowns."""

    def __init__(self, system: GearSystem, m: int, speed0: float):
        self.system, self.m, self.speed0 = system, m, speed0
        self.sigma = state_scales(system, speed0)
        self.n = system.mesh.intervals

    def _props(self, speed):
        return Propagators(self.system, self.system.mesh_period(speed) / (self.n * self.m), budget=dynamics.MAX_SUBSTEP_EVALUATIONS)

    def state(self, u: np.ndarray) -> np.ndarray:
        return np.concatenate([u[:6] * self.sigma, [1.0]])

    def residual(self, u: np.ndarray, jacobian: bool = True):
        """``(R, A, jac)``: the scaled periodicity residual (6,), its Jacobian in ``u`` (6, 7) and the period map's (7, 7)."""
        speed = u[6] * self.speed0
        z = self.state(u)
        end, jac, _ = one_period_raw(self.system, self._props(speed), z, self.m, jacobian=jacobian)
        r = (end[:6] - z[:6]) / self.sigma
        if not jacobian:
            return r, None, None
        delta = SPEED_DIFFERENCE * speed
        ahead, _, _ = one_period_raw(self.system, self._props(speed + delta), z, self.m, jacobian=False)
        behind, _, _ = one_period_raw(self.system, self._props(speed - delta), z, self.m, jacobian=False)
        a = np.empty((6, 7))
        a[:, :6] = (jac[:6, :6] - np.eye(6)) * self.sigma[None, :] / self.sigma[:, None]
        a[:, 6] = (ahead[:6] - behind[:6]) / (2.0 * delta) * self.speed0 / self.sigma
        return r, a, jac


def _tangent(a: np.ndarray, previous: np.ndarray) -> np.ndarray:
    """The unit null vector of ``a`` (6, 7) on the side of ``previous``."""
    t = np.linalg.solve(np.vstack([a, previous[None, :]]), np.concatenate([np.zeros(6), [1.0]]))
    return t / np.linalg.norm(t)


def _admissible(v: np.ndarray) -> bool:
    """Whether a continuation point ``(z, speed / speed0)`` can be evaluated: finite, at a positive speed.

    The corrector's Newton steps may overshoot through zero speed where the
    branch turns steeply (nasa-baseline at mesh damping 0.02 reached
    -528 rpm from a fold near 1000 rpm); such a step is refused and taken
    shorter, instead of asking for the period of a negative speed.
    """
    return bool(np.all(np.isfinite(v)) and v[-1] > 0.0)


def arclength_branch(system: GearSystem, orbit: DynamicResponse, direction: float, *, speed_range, max_points: int = 200,
                     stop_when_stable: bool = True) -> ArcBranch:
    """The branch through a period-1 ``orbit``, traced by pseudo-arclength continuation, around its folds.

    Parameters
    ----------
    system : GearSystem
    orbit : DynamicResponse
        A converged period-1 orbit of ``system`` (e.g. the last stable one
        before a fold, where a sweep jumped); its substeps are kept.
    direction : float
        ``+1`` to start towards higher speed, ``-1`` towards lower.
    speed_range : (float, float)
        The trace stops where the speed leaves it. [rpm]
    max_points : int
        Most points traced, ``>= 1``.
    stop_when_stable : bool
        Stop at the first stable point after an unstable one (the branch has
        turned at its next fold and is stable again, where the runs follow it).

    Returns
    -------
    ArcBranch
        The points traced after ``orbit`` (not including it).

    Raises
    ------
    ValueError
        For bad arguments, and where the trace would advance more than
        :data:`gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS` substeps.
    """
    if not orbit.converged or orbit.period_multiple != 1:
        raise ValueError(f"orbit must be a converged period-1 orbit; got a {orbit.response_type} response, converged {orbit.converged}")
    if direction not in (1, -1, 1.0, -1.0):
        raise ValueError(f"direction must be +1 or -1; got {direction!r}")
    if isinstance(max_points, bool) or not isinstance(max_points, (int, np.integer)) or max_points < 1:
        raise ValueError(f"max_points must be a whole number >= 1; got {max_points!r}")
    low, high = float(min(speed_range)), float(max(speed_range))
    if solver_load_scale(system) != 1.0:
        raise ValueError("arclength_branch needs a transmitted load within gearlib.dynamics.LOAD_SCALING_RANGE")
    speed0 = float(orbit.speed_rpm)
    period_map = _PeriodMap(system, int(orbit.substeps), speed0)
    u = np.concatenate([orbit.initial_state[:6] / period_map.sigma, [1.0]])
    speeds, states, stable, multipliers = [], [], [], []
    try:
        with one_blas_thread(), np.errstate(over="ignore", invalid="ignore"):
            _, a, _ = period_map.residual(u)
            natural = np.concatenate([np.linalg.lstsq(a[:, :6], -a[:, 6], rcond=None)[0], [1.0]])  # dz/dn along the branch
            t = _tangent(a, direction * natural / np.linalg.norm(natural))
            h, was_unstable = ARC_STEP, False
            while len(speeds) < max_points and h >= ARC_STEP_RANGE[0]:
                predicted = u + h * t
                v = predicted.copy()
                for _ in range(ARC_NEWTON_ITERATIONS):
                    if not _admissible(v):
                        break
                    r, a, jac = period_map.residual(v)
                    step = np.linalg.solve(np.vstack([a, t[None, :]]), -np.concatenate([r, [t @ (v - predicted)]]))
                    v = v + step
                    if not np.all(np.isfinite(v)):
                        break
                    if np.max(np.abs(step)) < ARC_TOLERANCE and np.max(np.abs(r)) < 1e3 * ARC_TOLERANCE:
                        break
                if not _admissible(v):  # the corrector diverged, or went through zero speed: a shorter step
                    h *= 0.5
                    continue
                r, a, jac = period_map.residual(v)
                if np.max(np.abs(r)) >= 1e-6:
                    h *= 0.5
                    continue
                t = _tangent(a, t)
                u = v
                speed = float(u[6] * speed0)
                if not low <= speed <= high:
                    break
                largest = float(np.max(np.abs(np.linalg.eigvals(jac[:6, :6]))))
                is_stable = largest < 1.0 + dynamics.STABILITY_TOLERANCE
                speeds.append(speed)
                states.append(period_map.state(u))
                stable.append(is_stable)
                multipliers.append(largest)
                if stop_when_stable and was_unstable and is_stable:
                    break
                was_unstable = was_unstable or not is_stable
                h = min(ARC_STEP_RANGE[1], h * 1.5)
    except WorkCapReached:
        raise ValueError(f"the arclength trace from {speed0:.4g} rpm would advance more than {dynamics.MAX_SUBSTEP_EVALUATIONS:.3g} "
                         f"substeps (gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS); lower max_points ({max_points})") from None
    return ArcBranch(np.array(speeds), np.array(states).reshape(-1, 7), np.array(stable, dtype=bool), np.array(multipliers))
