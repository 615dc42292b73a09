"""The periodic steady-state response at one speed, and how it is built from a solve."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import dynamics  # the package: its module settings are read at call time
from .contact import X
from .kernel import response_fields

NOT_PERIODIC = "not periodic"
"""``DynamicResponse.response_type`` of a recorded attractor that is no periodic orbit found."""
UNBOUNDED = "unbounded"
"""``DynamicResponse.response_type`` of a recorded motion that keeps growing: no attractor (not attracting)."""
NOT_SETTLED = "not settled"
"""``DynamicResponse.response_type`` of a motion that did not settle within the attractor search's work (not attracting)."""


@dataclass(frozen=True)
class DynamicResponse:
    """Steady-state response at one speed: a periodic orbit of one or more mesh periods, or a recorded attractor.

    :func:`gearlib.dynamics.steady_state` gives a period-1 orbit (the mesh
    period).  :func:`gearlib.dynamics.attractor_response` gives what the
    gears settle on where that orbit is unstable: a period-k orbit
    (``response_type`` ``"period-k"``) or, failing every k, the envelope of
    a long recorded stretch (``"not periodic"``).  Over k periods (or the
    recorded stretch) the per-position fields (``dynamic_load``,
    ``pair_load``, ``separation``, ``tooth_load``, ``tooth_separation``) are
    envelopes: at each contact position the largest load (any separation)
    over the periods; ``time``, ``load_samples`` and ``deflection_samples``
    run over all of them, one after the other.

    Attributes
    ----------
    speed_rpm : float
        Pinion speed. [rpm]
    static_load : float
        Static load along the line of action ``W``. [N]
    roll_angle : ndarray, shape (n,) or None
        Pinion roll angle of pair a at each interval start. [rad]
    dynamic_load : ndarray, shape (n,)
        Total dynamic mesh force at each contact position (Eqs. III.4-III.10),
        taken at the end of the position's interval, just before the
        stiffness steps to the next value.  At low speed this is the static
        load sharing; the force right after a step carries the step's
        impulse (see ``peak_factor``). [N]
    time : ndarray, shape (k n m,)
        Sample times over the ``k`` mesh periods of the response
        (``period_multiple``; one for a period-1 orbit), from the start of
        its first period. [s]
    load_samples, deflection_samples : ndarray, shape (k n m,)
        Mesh force [N] and mesh deflection ``x`` [m] at every substep of those periods.
    dynamic_factor : float
        Largest dynamic load over the contact positions divided by the
        static load (the report's definition, §III.3.1: the *mesh-force
        factor*, :attr:`mesh_force_factor`; the load on one tooth is
        :attr:`tooth_load_factor`); over every period
        of a period-k orbit or of a recorded attractor. [-]
    peak_factor : float
        Largest mesh force at any substep, step instants included, over the
        static load. [-]
    separated : bool
        Whether the drive flanks lose contact anywhere: no pair touches,
        ``x`` at or below every pair's separation (``x <= 0`` for perfect involutes).
    separation : ndarray of bool, shape (n,)
        Intervals in which they do.
    back_side_contact : bool
        Whether the back flanks strike (``x < -B_h``).
    tooth_roll_angle, tooth_load : ndarray or None
        One tooth pair over its engagement, A to D: pinion roll angle [rad]
        and its share of the dynamic load [N] (the report's Figure III.3).
    tooth_separation : ndarray of bool or None
        Where along that engagement the pair lets go (``x <= e_i`` at a substep).
    pair_load : ndarray, shape (P, n)
        Each tooth pair's dynamic load at each contact position, taken as
        ``dynamic_load`` is (which it sums to): ``k_i (x - e_i) + c_i x'``
        while the pair touches, zero otherwise; on the back side the mesh
        force shared by stiffness (:func:`gearlib.dynamics.contact.pair_forces`).
        Row ``i`` is the curve's pair ``i`` (a, b, ...); a curve without pair
        stiffnesses has one row. [N]
    iterations : int
        Period maps evaluated (shooting: Newton steps; report: averaging steps).
    residual : float
        Periodicity residual ``|z(T) - z(0)| / |z(0)|``. [-]
    converged : bool
        Whether the solver met its tolerance.
    stable : bool
        Whether the periodic solution is stable (all Floquet multipliers
        inside the unit circle); an unstable one is not what the gears do:
        near a parametric resonance the response is not periodic with the
        mesh period.
    method : str
        ``"shooting"`` or ``"report"``.
    substeps : int
        Substeps per interval.
    initial_state : ndarray, shape (7,)
        The state ``[y, y', 1]`` at the start of the (first) period.
    response_type : str
        ``"period-1"`` (the mesh period), ``"period-k"`` for an orbit of
        ``k`` mesh periods (``"period-2"``, ...), or ``"not periodic"``: no
        periodic orbit of up to the ``k`` tried was found stable and the
        fields are the envelope of a recorded stretch (quasi-periodic or
        chaotic motion); or ``"unbounded"``: the recorded motion kept
        growing (no attractor; not :attr:`attracting`, and its numbers say
        only where the record stopped); or ``"not settled"``: the motion did
        not settle within the attractor search's work (a nearly undamped
        mesh: not :attr:`attracting`, and its numbers are the unstable
        period-1 orbit's).
    period_multiple : int
        ``k``: mesh periods of the orbit, or the mesh periods recorded for
        ``"not periodic"``. [-]
    largest_multiplier : float or None
        Largest Floquet multiplier ``|lambda|`` of the ``k``-period map of the
        orbit, where it was computed (:func:`gearlib.dynamics.attractor_response`);
        None where it was not (a solve proves stability with a cheaper bound). [-]
    bifurcation : str or None
        How the period-1 orbit at this speed lost stability, from its
        critical Floquet multiplier (:func:`gearlib.dynamics.bifurcation_type`):
        ``"fold"`` (through +1), ``"period doubling"`` (through -1) or
        ``"torus"`` (a complex pair); None where it is stable or was not examined.
    """

    speed_rpm: float
    static_load: float
    roll_angle: np.ndarray | None
    dynamic_load: np.ndarray
    time: np.ndarray
    load_samples: np.ndarray
    deflection_samples: np.ndarray
    dynamic_factor: float
    peak_factor: float
    separated: bool
    separation: np.ndarray
    back_side_contact: bool
    tooth_roll_angle: np.ndarray | None
    tooth_load: np.ndarray | None
    tooth_separation: np.ndarray | None
    iterations: int
    residual: float
    converged: bool
    stable: bool
    method: str
    substeps: int
    initial_state: np.ndarray = field(repr=False)
    pair_load: np.ndarray = field(default=None, repr=False)
    response_type: str = "period-1"
    period_multiple: int = 1
    largest_multiplier: float | None = None
    bifurcation: str | None = None

    @property
    def mesh_force_factor(self) -> float:
        """The dynamic factor as the report defines it (§III.3.1): the largest total mesh force over
        the contact positions divided by the static load ``W`` (:attr:`dynamic_factor`). [-]"""
        return self.dynamic_factor

    @property
    def tooth_load_factor(self) -> float | None:
        """The largest load on one tooth pair over its engagement A to D (:attr:`tooth_load`) divided by
        the static load ``W``; None where the response follows no tooth pair.

        Where two pairs share the load the mesh force is the sum of two tooth
        loads, so this is at most :attr:`mesh_force_factor` and in the
        single-contact zone equal to it. [-]
        """
        return None if self.tooth_load is None else float(np.max(self.tooth_load) / self.static_load)

    @property
    def periodic(self) -> bool:
        """Converged and stable: a stable periodic orbit (of ``period_multiple`` mesh periods; one from
        :func:`gearlib.dynamics.steady_state`)."""
        return self.converged and self.stable

    @property
    def attracting(self) -> bool:
        """Whether this is the motion the gears settle on: a converged and stable orbit of any ``k`` mesh
        periods, or a recorded non-periodic attractor (``response_type`` ``"not periodic"``)."""
        return (self.converged and self.stable) or self.response_type == NOT_PERIODIC

    def motion_summary(self) -> str:
        """One line saying what kind of motion this is and its dynamic factor, e.g.
        ``"period-2 orbit (stable; the period-1 orbit is unstable: period doubling): dynamic factor 3.354"``."""
        lost = "" if self.bifurcation is None else f"; the period-1 orbit is unstable: {self.bifurcation}"
        if self.response_type == NOT_PERIODIC:
            kind = f"not periodic: envelope of {self.period_multiple} recorded mesh periods{lost}"
        elif self.response_type == NOT_SETTLED:
            return (f"not settled: no attractor found in {self.period_multiple} mesh periods{lost} (a lightly damped mesh settles slowly, if at all); no stable motion, and the "
                    f"dynamic factor {self.dynamic_factor:.4g} is the unstable period-1 orbit's")
        elif self.response_type == UNBOUNDED:
            return (f"unbounded: the motion kept growing over {self.period_multiple} recorded mesh periods{lost}; "
                    f"no attractor (the model's linear tooth spring lets a rattle across the backlash grow without limit)")
        else:
            state = ("stable" if self.stable else "UNSTABLE") if self.converged else "NOT CONVERGED"
            kind = f"{self.response_type} orbit ({state}{lost})"
        return f"{kind}: dynamic factor {self.dynamic_factor:.4g}"

    def to_dict(self) -> dict:
        """The JSON ``response`` object (SI, units in the keys)."""
        return {
            "speed_rpm": self.speed_rpm,
            "static_load_N": self.static_load,
            "dynamic_factor": self.dynamic_factor,
            "dynamic_factor_definition": ("largest total dynamic mesh force over the contact positions of one mesh period (of every "
                                          "period of a period-k orbit or of a recorded non-periodic response) / static load along the "
                                          "line of action"),
            "peak_factor": self.peak_factor,
            "separation": bool(self.separated),
            "back_side_contact": bool(self.back_side_contact),
            "converged": bool(self.converged),
            "stable": bool(self.stable),
            "response_type": self.response_type,
            "period_multiple": int(self.period_multiple),
            "largest_floquet_multiplier": None if self.largest_multiplier is None else float(self.largest_multiplier),
            "bifurcation": self.bifurcation,
            "iterations": int(self.iterations),
            "residual": float(self.residual),
            "roll_angle_deg": None if self.roll_angle is None else np.degrees(self.roll_angle).tolist(),
            "dynamic_load_N": self.dynamic_load.tolist(),
            "tooth_roll_angle_deg": None if self.tooth_roll_angle is None else np.degrees(self.tooth_roll_angle).tolist(),
            "tooth_load_N": None if self.tooth_load is None else self.tooth_load.tolist(),
            "pair_load_N": None if self.pair_load is None else self.pair_load.tolist(),
        }


def recorded_response(system, speed_rpm, period, m, recording, iterations, residual, converged, stable, method, z0):
    """A :class:`DynamicResponse` from the recorded period of a substep solve.

    The fields are those :func:`_build_responses` gives for one row, worked
    out in one compiled pass (:func:`gearlib.dynamics.kernel.response_fields`).

    Parameters
    ----------
    system : GearSystem
        The system solved (load-scaled, if it was).
    speed_rpm : float
        Pinion speed. [rpm]
    period : float
        Mesh period. [s]
    m : int
        Substeps per interval.
    recording : gearlib.dynamics.propagation.Recording
        The period recorded from ``z0``.
    iterations, residual, converged, stable, method
        The solve's, as :class:`DynamicResponse` holds them.
    z0 : ndarray, shape (7,)
        The state at the start of the period. [m, m/s, -]
    """
    n = system.mesh.intervals
    separation, thresholds, tooth_b, tooth_roll = system.preparation.response_tables
    followed = tooth_roll is not None
    dynamic_load, apart, tooth_load, tooth_apart, largest_end, largest_sample, back_side, time = response_fields(
        recording.states, recording.modes, recording.loads, recording.end_pair_loads, thresholds, separation, followed, tooth_b,
        int(m), float(period / (n * m)))
    load = float(system.transmitted_load)
    return DynamicResponse(
        speed_rpm=float(speed_rpm),
        static_load=load,
        roll_angle=system.roll_angles,
        dynamic_load=dynamic_load,
        time=time,
        load_samples=recording.loads,
        deflection_samples=recording.states[:, X],
        dynamic_factor=float(largest_end / load),
        peak_factor=float(_maximum(largest_sample, largest_end) / load),
        separated=bool(apart.any()),
        separation=apart,
        back_side_contact=bool(back_side),
        tooth_roll_angle=tooth_roll,
        tooth_load=tooth_load if followed else None,
        tooth_separation=tooth_apart if followed else None,
        iterations=int(iterations),
        residual=float(residual),
        converged=bool(converged),
        stable=bool(stable),
        method=method,
        substeps=m,
        initial_state=z0,
        pair_load=recording.end_pair_loads,
    )


def _maximum(a: float, b: float) -> float:
    """``np.maximum`` of two floats (NaN if either is), without its call overhead."""
    return a if (a >= b or a != a) else b


def linear_responses(system, speeds_rpm, periods, m, loads, deflection, ends, residuals, multipliers, z0):
    """:class:`DynamicResponse` of the batched solve's orbits that keep their static modes (one linear solve each, no back-side contact).

    Arrays have one row per speed: ``loads`` [N], ``deflection`` [m] (S, n m), ``ends`` (S, P, n) each pair's [N],
    ``residuals`` (S,) [-], ``multipliers`` (S, 6) the Floquet multipliers' moduli [-], ``z0`` (S, 7) [m, m/s, -];
    ``speeds_rpm`` [rpm] and ``periods`` [s] the speeds' (S,).
    """
    count = len(speeds_rpm)
    converged = np.asarray(residuals) < dynamics.LINEAR_RESIDUAL_TOLERANCE
    stable = np.all(np.asarray(multipliers) < 1.0 + dynamics.STABILITY_TOLERANCE, axis=1)
    return _build_responses(system, speeds_rpm, periods, m, loads, deflection, ends, [False] * count, [1] * count, residuals,
                            converged, stable, "shooting", np.array(z0, copy=True))


def _build_responses(system, speeds_rpm, periods, m, loads, x, pair_ends, back_side, iterations, residuals, converged, stable, method, z0):
    """:class:`DynamicResponse` of several speeds (one row each) from the substep samples of force ``loads``
    [N] and deflection ``x`` [m] (S, n m), and each pair's interval-end forces ``pair_ends`` [N] (S, P, n), over
    one mesh period; the rest are per-speed sequences.  The fields are computed for all the rows at once."""
    n = system.mesh.intervals
    count = len(speeds_rpm)
    load = float(system.transmitted_load)
    ends = pair_ends.sum(axis=1)
    samples = x.reshape(count, n, m)
    separation = (samples <= system.mesh.thresholds[None, :, :1]).any(axis=2)  # no pair touches (x <= the smallest separation)
    separated = separation.any(axis=1)
    dynamic_factor = ends.max(axis=1) / load
    peak_factor = np.maximum(loads.max(axis=1), ends.max(axis=1)) / load
    time = np.arange(n * m)[None, :] * (np.asarray(periods, dtype=float) / (n * m))[:, None]
    tooth_roll = tooth_load = tooth_separation = None
    if system.tooth_path is not None and system.mesh.pairs >= 2:
        roll_a, roll_b, in_b = system.tooth_path
        tooth_roll = np.concatenate([roll_a, roll_b[in_b]])
        tooth_load = np.concatenate([pair_ends[:, 0], pair_ends[:, 1][:, in_b]], axis=1)
        pair_apart = (samples[:, None] <= system.mesh.contact_separation[None, :, :, None]).any(axis=3)  # (S, P, n)
        tooth_separation = np.concatenate([pair_apart[:, 0], pair_apart[:, 1][:, in_b]], axis=1)
    return [
        DynamicResponse(
            speed_rpm=float(speeds_rpm[s]),
            static_load=load,
            roll_angle=system.roll_angles,
            dynamic_load=ends[s],
            time=time[s],
            load_samples=loads[s],
            deflection_samples=x[s],
            dynamic_factor=float(dynamic_factor[s]),
            peak_factor=float(peak_factor[s]),
            separated=bool(separated[s]),
            separation=separation[s],
            back_side_contact=bool(back_side[s]),
            tooth_roll_angle=tooth_roll,
            tooth_load=None if tooth_load is None else tooth_load[s],
            tooth_separation=None if tooth_separation is None else tooth_separation[s],
            iterations=int(iterations[s]),
            residual=float(residuals[s]),
            converged=bool(converged[s]),
            stable=bool(stable[s]),
            method=method,
            substeps=m,
            initial_state=z0[s],
            pair_load=pair_ends[s],
        )
        for s in range(count)
    ]
