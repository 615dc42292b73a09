"""The seeded search for branches that a sweep's two continuations do not reach (report §III.3).

At a fixed lattice of speeds (:func:`seed_speeds`, every 20 % over the mesh
mode's resonances) the period map starts from large mesh oscillations, free
flight and back-side contact (:func:`seed_states`); each attracting solution
not yet known there (:func:`seeded_solutions`) is followed both ways over
the sweep's speeds (:func:`seeded_branches`) until it joins a branch
already known.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from ..dynamics import ConvergenceWarning, GearSystem, linear_steady_states, one_blas_thread, static_state, steady_state
from ..dynamics.contact import X
from .branches import attractor_of, is_stable_period_1, next_on_branch, orbit_options, solve_from, state_distance
from .results import COEXISTENCE_TOLERANCE

__all__ = [
    "seeded_solutions",
    "RECORDED_ENVELOPE_TOLERANCE",
    "SEED_SPACING",
    "SEED_AMPLITUDES",
    "SEED_FLIGHT_AMPLITUDE",
    "SEED_SCREEN_PERIODS",
    "SEED_SETTLED_DISTANCE",
    "SAME_ORBIT_DISTANCE",
    "seed_states",
    "SEARCH_DOMAIN",
    "SEARCH_REACH",
    "seed_speeds",
    "seeded_branches",
]


def seeded_solutions(system, rpm: float, reached: list, solver_options) -> list:
    """The attracting solutions at ``rpm`` reached from :func:`seed_states` that are not in ``reached``: ``[(response, seed name), ...]``.

    Each seed is advanced :data:`SEED_SCREEN_PERIODS` periods; one that is
    not then within :data:`SEED_SETTLED_DISTANCE` of a period-1 orbit known
    here is solved (Newton on the period map).  A stable orbit is kept where
    it is new (:func:`_is_known`); where Newton converges on an unstable
    period-1 orbit, the attractor the seed settles on (:func:`attractor_of`)
    is kept where it is new.  Where Newton does not converge at all, Newton
    on the two-fold period map from the seed (a rattle across the backlash
    is often of period 2) is kept where it gives a new stable orbit: cheaper
    than the full search for the seed's attractor, which at the presets'
    default damping found only known orbits from such seeds.  ``reached`` is not changed.
    """
    from ..dynamics.attractor import periodic_orbit
    from ..dynamics.periodic import settled_states

    known, new = list(reached), []
    seeds = seed_states(system, rpm)
    with warnings.catch_warnings(), one_blas_thread():
        warnings.simplefilter("ignore", ConvergenceWarning)
        orbits = [r for r in known if is_stable_period_1(r)]
        screened = settled_states(system, rpm, [state for state, _ in seeds], SEED_SCREEN_PERIODS,
                                  orbits=[r.initial_state for r in orbits], distance=SEED_SETTLED_DISTANCE)
        for (_, name), state in zip(seeds, screened):
            if state is None or any(state_distance(system, state, r.initial_state, rpm) < SEED_SETTLED_DISTANCE for r in orbits):
                continue
            found = steady_state(system, rpm, initial_state=state, **{"settling_periods": 0, **solver_options})
            if found.converged and not found.stable:  # an unstable orbit near this seed: what the seed settles on instead
                found = attractor_of(system, found, None, solver_options, start=state)
            elif not found.converged:  # no period-1 orbit near this seed: a period-2 one (a rattle across the backlash, say)?
                found = periodic_orbit(system, rpm, period_multiple=2, initial_state=state,
                                       **orbit_options(solver_options))
            if found.attracting and not _is_known(system, found, known):
                known.append(found)
                orbits = [r for r in known if is_stable_period_1(r)]
                new.append((found, name))
    return new


RECORDED_ENVELOPE_TOLERANCE = 0.02
"""Relative difference of two recorded envelopes' dynamic factors (``response_type`` "not periodic")
within which they are taken for the same attractor: a recording from another start of the same
quasi-periodic or chaotic motion differs by some thousandths. [-]"""


def _is_known(system, response, known: list) -> bool:
    """Whether ``response`` (attracting) is one of the solutions ``known`` at its speed.

    A period-1 orbit is known when a known period-1 orbit's state is within
    :data:`SAME_ORBIT_DISTANCE`; an attractor of several periods when a known
    one of the same kind has a dynamic factor within
    :data:`COEXISTENCE_TOLERANCE` (period-k) or
    :data:`RECORDED_ENVELOPE_TOLERANCE` (not periodic), relative.
    """
    rpm = response.speed_rpm
    if is_stable_period_1(response):
        return any(is_stable_period_1(r) and state_distance(system, response.initial_state, r.initial_state, rpm) < SAME_ORBIT_DISTANCE
                   for r in known)
    tolerance = RECORDED_ENVELOPE_TOLERANCE if response.response_type == "not periodic" else COEXISTENCE_TOLERANCE
    return any(r.response_type == response.response_type
               and abs(r.dynamic_factor - response.dynamic_factor) <= tolerance * max(r.dynamic_factor, response.dynamic_factor)
               for r in known)


SEED_SPACING = 1.2
"""Ratio of neighbouring seed speeds: a sweep starts the period map from :func:`seed_states` at the
speeds ``SEED_SPACING**k`` rpm (every 20 % of speed, :func:`seed_speeds`), looking for branches
its two continuations do not reach. [-]"""
SEED_AMPLITUDES = (6.0, 12.0, 24.0)
"""Amplitudes of the seeded mesh oscillations, in static deflections (dynamic factors of about 7 to 25):
a branch's orbits are reached from a start of about their own amplitude. [-]"""
SEED_FLIGHT_AMPLITUDE = 6.0
"""Amplitude of the free-flight and back-side seeds, in static deflections. [-]"""
SEED_SCREEN_PERIODS = 8
"""Mesh periods a seeded start is advanced before it is compared with the orbits known at its speed:
a start within :data:`SEED_SETTLED_DISTANCE` of one of them by then is on its way there. [-]"""
SEED_SETTLED_DISTANCE = 0.2
"""See :data:`SEED_SCREEN_PERIODS`; in the state's convergence scales. [-]"""
SAME_ORBIT_DISTANCE = 1e-3
"""Two periodic orbits at one speed whose states at the start of a mesh period are closer than this
(in the state's convergence scales) are the same orbit: the solver finds an orbit to about 1e-8. [-]"""


def seed_states(system: GearSystem, speed_rpm: float) -> list:
    """The starts from which a sweep looks for more periodic solutions at one speed: ``[(state, name), ...]``.

    Large oscillations of the mesh mode about the static state, of
    :data:`SEED_AMPLITUDES` static deflections: fully loaded (``x`` at its
    largest, at rest), which swings into free flight half a mesh-mode
    period later; in free flight (the teeth apart by
    :data:`SEED_FLIGHT_AMPLITUDE` less one static deflection, at rest); and
    the back flanks pressed that far beyond the backlash (back-side
    contact).  The
    shaft twists start at their static values, so that mainly the mesh mode
    moves.  (Seeds moving at the static deflection, opening or closing,
    found no branch that these miss on the presets at mesh damping ratios
    0.02, 0.05 and 0.1.)
    """
    static = static_state(system)
    x_static = static[X]
    states = []
    for amplitude in SEED_AMPLITUDES:
        z = static.copy()
        z[X] = x_static * (1.0 + amplitude)
        states.append((z, f"loaded, {amplitude:g} static deflections"))
    z = static.copy()
    z[X] = x_static * (1.0 - SEED_FLIGHT_AMPLITUDE)
    states.append((z, f"free flight, {SEED_FLIGHT_AMPLITUDE:g} static deflections"))
    z = static.copy()
    z[X] = -system.backlash - SEED_FLIGHT_AMPLITUDE * x_static
    states.append((z, "back-side contact"))
    return states


SEARCH_DOMAIN = (0.05, 2.5)
"""Speeds where a sweep looks for further branches, as multiples of the mesh mode's critical speed
(the highest): its superharmonic resonances (down to about 1/8 of it, bent down by separation to
about half their speed) up to past its principal parametric resonance (twice it); within
:data:`SEARCH_REACH` of the sweep's range, and always the range itself. [-]"""
SEARCH_REACH = 2.5
"""How far beyond a sweep's range, as a factor on its ends, the seeded search looks for branches that
reach into it. [-]"""


def seed_speeds(system: GearSystem, speed_min: float, speed_max: float) -> np.ndarray:
    """The speeds at which a sweep over ``speed_min``-``speed_max`` starts :func:`seed_states`. [rpm]

    The lattice ``SEED_SPACING**k`` rpm over the search domain
    (:data:`SEARCH_DOMAIN`, :data:`SEARCH_REACH`), fixed in absolute speed
    and not on the sweep's grid: a coarse grid and a fine one, and a range
    and a part of it, start the same seeds where they overlap.
    """
    critical = float(np.max(system.modal().critical_speeds))
    low = min(speed_min, max(SEARCH_DOMAIN[0] * critical, speed_min / SEARCH_REACH))
    high = max(speed_max, min(SEARCH_DOMAIN[1] * critical, speed_max * SEARCH_REACH))
    first, last = math.ceil(math.log(low) / math.log(SEED_SPACING)), math.floor(math.log(high) / math.log(SEED_SPACING))
    return SEED_SPACING ** np.arange(first, last + 1, dtype=float)


def seeded_branches(system, speeds, runs: list, solver_options, lattice_linear=None) -> list:
    """Branches that the two continuations of a sweep do not reach, found from seeded starts.

    ``runs[i]`` holds the attracting responses of the two runs (up and
    down) at ``speeds[i]`` that go on above and below it (``gearlib.study.sweep._covering``).  At each
    seed speed (:func:`seed_speeds`) each of :func:`seed_states` is advanced
    :data:`SEED_SCREEN_PERIODS` periods; one that is not then settling onto
    the orbit reached from the static state there, or onto one found from
    another seed, is solved (Newton on the period map), and each distinct
    stable orbit is followed both ways over the sweep's speeds
    (:func:`next_on_branch`: as a run goes, through its folds and
    attractors) until it joins a branch already known (:func:`_is_known`):
    a run's that goes on the same way from there, or a seeded one that goes
    on from there (one that was cut short there is taken over), or the
    gears settle on nothing bounded.
    ``lattice_linear``: the batched linear solve at the seed speeds, where
    the sweep has done it with its own.  Returns one ``{index: response}``
    per new branch.
    """
    ascending = np.argsort(speeds, kind="stable")
    branches = []
    lattice = seed_speeds(system, float(speeds.min()), float(speeds.max()))
    batched = solver_options.get("method", "shooting") == "shooting"
    if lattice_linear is not None:  # solved with the sweep's own speeds
        linear = lattice_linear
    elif batched:
        linear = linear_steady_states(system, lattice, substeps=solver_options.get("substeps"))
    else:
        linear = [None] * lattice.size
    for rpm, from_static in zip(lattice, linear):
        rpm = float(rpm)
        if from_static is None:
            from_static = solve_from(system, rpm, None, batched, solver_options)
        reached = [from_static] if from_static.periodic else []
        for found, _name in seeded_solutions(system, rpm, reached, solver_options):
            branch = {}
            above = ascending[speeds[ascending] >= rpm]
            below = ascending[speeds[ascending] < rpm][::-1]
            for indices, direction in ((above, +1), (below, -1)):
                trail, step = [found], None
                for position, j in enumerate(indices):
                    j = int(j)
                    response, trail, step = next_on_branch(system, trail, float(speeds[j]), step, solver_options)
                    if response is None:
                        break  # the branch ends (a fold)
                    if _is_known(system, response, runs[j][direction]):
                        break  # it joins a run's branch, which follows it from here on
                    joined = [other for other in branches if j in other and _is_known(system, response, [other[j]])]
                    if joined:  # it joins a seeded branch: that one follows it on, unless it was cut short here
                        following = int(indices[position + 1]) if position + 1 < len(indices) else None
                        if following is None or any(following in other for other in joined):
                            break
                        continue
                    branch[j] = response
            if branch:
                branches.append(branch)
    return branches
