"""Following one branch of periodic solutions from speed to speed (report §III.3).

A run (a sweep's run up or down, or a seeded branch) goes from one reported
speed to the next by :func:`run_step`.  From a stable period-1 orbit the
branch is continued in steps of its own size (:data:`CONTINUATION_TARGET`),
not the grid's; where it ends (a fold, located to
:data:`MIN_CONTINUATION_STEP` of the speed and placed on the lattice
:data:`LANDING_LATTICE`) the gears jump there and the branch they land on is
followed on.  Where no period-1 orbit is stable, the loss of stability is
located and the attractor the gears settle on (:func:`attractor_of`) is
followed: a period-k orbit on its k-fold period map, a recorded attractor
carried through the lattice :data:`CARRY_SPACING`.  So the speeds asked for
say only where results are reported, not where the gears jump.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..dynamics import RETRY_SETTLING_PERIODS, WorkCapError, state_scales, steady_state, substep_steady_state
from ..dynamics.response import NOT_SETTLED

__all__ = [
    "run_step",
    "attractor_where_lost",
    "next_on_branch",
    "CONTINUATION_DISTANCE",
    "CONTINUATION_TARGET",
    "MIN_CONTINUATION_STEP",
    "JOIN_STEP",
    "LANDING_OFFSET",
    "LANDING_LATTICE",
    "MAX_CONTINUATION_STEPS",
    "CONTINUATION_RELATIVE",
    "orbit_options",
    "state_distance",
    "attractor_of",
    "CARRY_SPACING",
    "CARRY_PERIODS",
    "is_stable_period_1",
    "MAX_JUMPS",
    "solve_from",
]


def run_step(system, trail: list, rpm: float, step, linear, linear_tried, solver_options, attractors=True):
    """One step of a run (or of a seeded branch) from ``trail[-1]`` to ``rpm``: ``(response, trail, step, continued)``.

    From a stable period-1 orbit the branch is continued and jumps where it
    ends (:func:`_followed`); from an attractor of several periods, or a
    recorded one, that attractor is followed (:func:`_attractor_followed`).
    With ``attractors``, where no period-1 orbit is stable at ``rpm`` the
    loss of stability is located and the gears' attractor found there
    (:func:`attractor_where_lost`); without, the unstable orbit is kept (a quick
    first picture).  ``trail`` returned ends with what the next step goes on
    from: the response, or the recorded attractor at the last lattice speed
    before ``rpm`` (:func:`_carried`).  ``continued`` is False where the
    step jumped or settled on an attractor.
    """
    if is_stable_period_1(trail[-1]):
        response, trail, step, jumped = _followed(system, trail, rpm, step, linear, linear_tried, solver_options, attractors)
    else:  # on an attractor at the speed before (or, without attractors, an unstable orbit): follow it
        response, trail, step, jumped = _attractor_followed(system, trail, rpm, step, solver_options, attractors)
    if attractors and not response.periodic and response.response_type == "period-1":  # no stable orbit: what the gears settle on
        lost = _loss_in(trail)  # where the continuation passed from a stable orbit to an unstable one
        before, first = lost if lost else (next((r for r in reversed(trail) if r.speed_rpm != rpm), None), response)
        response, trail, _ = attractor_where_lost(system, response, before, solver_options, first)
        return response, trail, None, False
    carried = trail[-1] is not response and trail[-1].response_type == "not periodic"
    if not carried and (jumped or trail[-1] is not response):
        trail = [response]  # a new piece of branch starts here
    return response, trail, step, not jumped


def attractor_where_lost(system, unstable, before, solver_options, first=None):
    """:func:`_entered` for a run: ``(attractor, trail, continued)``, the trail to go on from (the recorded attractor at its
    last lattice speed, or the attractor), and False (an attractor is not continued: a second run does not reuse it)."""
    response, chain = _entered(system, unstable, before, solver_options, first)
    return response, [chain if chain is not None else response], False


def next_on_branch(system, trail: list, rpm: float, step, solver_options):
    """A seeded branch followed from ``trail[-1]`` to ``rpm``: ``(response, trail, step)``, the response None where it ends.

    A step of a run (:func:`run_step`): continued, jumping where its
    branch ends (located, so that the grid does not move the jump), an
    attractor followed or carried, a loss of stability located.  The
    response is None where the gears settle on nothing bounded.
    """
    response, trail, step, _ = run_step(system, trail, rpm, step, None, False, solver_options)
    return (response if response.attracting else None), trail, step


CONTINUATION_DISTANCE = 0.5
"""Largest distance between a continuation step's predicted start and the orbit it converges to, in
the convergence scales of the state (the static deflection, and that times the mesh frequency):
beyond it the step has left the branch it follows (Newton found another orbit), and it is retried
shorter.  Along a branch the secant predictor misses by 0.005-0.08 at steps of 100 rpm on the
report's system; a jump to another orbit misses by 5 to 15. [-]"""
CONTINUATION_TARGET = 0.05
"""The predictor's miss that the step size aims at: after each step the next is scaled by
``sqrt(CONTINUATION_TARGET / miss)``, within 1/2 and 2. [-]"""
MIN_CONTINUATION_STEP = 1e-3
"""Smallest continuation step, as a fraction of the speed: where a step this short still fails,
the branch ends there (a fold of the response curve), and the sweep jumps; a loss of stability is
bracketed as closely.  The end is then placed on the lattice :data:`LANDING_LATTICE`
(:func:`_lattice_edge`). [-]"""
JOIN_STEP = 1e-3
"""A period-k branch is taken to join an orbit of a shorter period (leaving its band) where a continuation
step no longer than this fraction of the speed reaches it; a longer step that lands on one is retried
shorter, since it can reach another branch's orbit (on nasa-baseline at mesh damping 0.025, a period-2
branch continued in one step from 1585 to 1430 rpm landed on the run up's orbit of 2.6, not on the
period-1 orbit of 3.3 that it joins at 1516 rpm). [-]"""
LANDING_OFFSET = 2e-3
"""How far beyond a located fold, as a fraction of the speed, the gears' landing is sought: far enough
that the branch's own ghost does not hold them. [-]"""
LANDING_LATTICE = 1.0001
"""The lattice ``LANDING_LATTICE**k`` rpm on which a branch's end (a fold) and a loss of stability are
placed (:func:`_lattice_edge`), and beyond which a landing is sought (:func:`_beyond`).  Where several
attractors coexist, which one the gears land on after a fold can change with the start's last digits:
on nasa-baseline at mesh damping 0.02, landings 0.05 % and 0.1 % beyond one fold reached different
orbits, and a fold located to 0.1 % by halving steps (as at first) moved the landing with the grid's
speeds.  On the lattice, the fold's last orbit and the landing's speed are the same whatever steps
reached them: about 4 more solves a fold. [-]"""


def _rounded(system, orbit):
    """``orbit`` with its state rounded to :data:`gearlib.dynamics.attractor.STEP_OFF_QUANTUM` of the state's scales:
    the start of a landing, which after a chaotic transient can hang on the last digits of a solved orbit."""
    from ..dynamics.attractor import STEP_OFF_QUANTUM

    quantum = STEP_OFF_QUANTUM * state_scales(system, orbit.speed_rpm)
    state = orbit.initial_state.copy()
    state[:6] = np.round(state[:6] / quantum) * quantum
    return dataclasses.replace(orbit, initial_state=state)


def _beyond(speed: float, rpm: float, offset: float = LANDING_OFFSET) -> float:
    """The first speed of the lattice :data:`LANDING_LATTICE` at least ``offset`` (a fraction) beyond ``speed``,
    towards ``rpm``. [rpm]"""
    target = speed * (1.0 + math.copysign(offset, rpm - speed))
    k = math.log(target) / math.log(LANDING_LATTICE)
    return LANDING_LATTICE ** (math.ceil(k) if rpm > speed else math.floor(k))


MAX_CONTINUATION_STEPS = 400
"""Most steps one continuation between two reported speeds may take (a bound on the work). [-]"""


CONTINUATION_RELATIVE = 0.1
"""For a large orbit, the largest predictor miss a continuation step accepts, as a fraction of the orbit's
size (:func:`_amplitude`, in the same scales): a rattle across the backlash tens of static deflections
wide changes by more than :data:`CONTINUATION_DISTANCE` in any step short enough to follow it, while a
jump to another orbit misses by about the orbit's own size.  The step aims at a tenth of it. [-]"""


def _amplitude(system, response) -> float:
    """Size of ``response``'s orbit: the largest entry of its state at the start of a mesh period, in the state's convergence scales. [-]"""
    return float(np.max(np.abs(response.initial_state[:6]) / state_scales(system, response.speed_rpm)))


def _allowed_miss(system, orbit) -> float:
    """The largest predictor miss a continuation step from ``orbit`` accepts: :data:`CONTINUATION_DISTANCE`, or
    :data:`CONTINUATION_RELATIVE` of a large orbit's size (:func:`_amplitude`). [-]"""
    return max(CONTINUATION_DISTANCE, CONTINUATION_RELATIVE * _amplitude(system, orbit))


def _loses_stability_without_turning(system, orbit) -> bool:
    """Whether the unstable period-1 ``orbit``'s critical Floquet multiplier left the unit circle other than through +1
    (a period doubling or a torus, where its branch goes on), not as at a fold."""
    from ..dynamics.attractor import bifurcation_type, critical_multiplier

    return bifurcation_type(critical_multiplier(system, orbit)) != "fold"


def _secant(trail: list, rpm: float) -> np.ndarray:
    """The orbit's state at ``rpm`` extrapolated linearly in speed from the branch's last two (the last alone after one)."""
    last = trail[-1]
    if len(trail) < 2 or trail[-2].speed_rpm == last.speed_rpm:
        return last.initial_state
    before = trail[-2]
    ratio = (rpm - last.speed_rpm) / (last.speed_rpm - before.speed_rpm)
    if not 0.0 < ratio <= 4.0:
        return last.initial_state
    return last.initial_state + ratio * (last.initial_state - before.initial_state)


def _continued(system, trail: list, rpm: float, step, solver_options):
    """The branch followed from ``trail[-1]`` to ``rpm`` in steps of its own size: ``(response, trail, step)``.

    The steps are not the sweep's: each is sized from how well the last was
    predicted (:data:`CONTINUATION_TARGET`), so a coarse grid follows a
    branch as a fine one does.  A step is accepted where Newton, started on
    the secant prediction from the branch's last two orbits, converges to an
    orbit within :data:`CONTINUATION_DISTANCE` of it (or, for a large orbit,
    :data:`CONTINUATION_RELATIVE` of its size); otherwise it is halved.  The orbit may be unstable: a branch that loses its stability
    without turning (a period doubling, a torus) goes on, and the caller
    looks for what the gears do there (:func:`attractor_of`).  Where even :data:`MIN_CONTINUATION_STEP` fails the branch has
    ended (a fold): the response is None, ``trail[-1]`` the last orbit on it.
    ``step`` is the step size to try first [rpm], None for the whole way.
    A stable period-k orbit (``trail[-1]``) is continued on its k-fold
    period map the same way; where that lands on a stable orbit of a
    shorter period, the branch has left its band, and that orbit is
    followed on from there to ``rpm`` (every response returned is at ``rpm``).
    """
    last = trail[-1]
    total = rpm - last.speed_rpm
    if total == 0.0:
        return last, trail, step
    direction = math.copysign(1.0, total)
    size = abs(total) if step is None else min(abs(total), step)
    multiple = last.period_multiple if last.periodic else 1  # a stable period-k orbit is followed on its k-fold period map
    for _ in range(MAX_CONTINUATION_STEPS):
        here = trail[-1].speed_rpm
        remaining = abs(rpm - here)
        size = min(size, remaining)
        if remaining - size < 0.25 * size:  # no sliver of a step at the end
            size = remaining
        speed = rpm if size == remaining else here + direction * size
        response, miss, joined = _continuation_step(system, trail, speed, multiple, solver_options)
        if joined:  # a stable orbit of a shorter period
            if miss < math.inf and size <= JOIN_STEP * here:  # the period-k branch has left its band, joining that orbit
                if speed == rpm:
                    return response, [response], None
                return _continued(system, [response], rpm, None, solver_options)  # followed on from where it was joined
            miss = math.inf  # where it joins is located by shorter steps: a long one can reach another orbit
        if miss < math.inf:  # on the branch (one that loses its stability without turning is followed on)
            trail = _extended(trail, response)
            target = CONTINUATION_TARGET * _allowed_miss(system, trail[-2]) / CONTINUATION_DISTANCE  # a tenth of the allowed miss
            size *= min(2.0, max(0.5, math.sqrt(target / max(miss, 1e-12))))
            if speed == rpm:
                return response, trail, size
            continue
        size *= 0.5
        if size < MIN_CONTINUATION_STEP * here:  # the branch ends (a fold): its last orbit on the lattice
            def on_branch(previous, at):
                found, found_miss, found_joined = _continuation_step(system, [previous], at, multiple, solver_options)
                return found_miss < math.inf and not found_joined, found
            good, _ = _lattice_edge(trail[-1], speed, on_branch)
            return None, ([good] if good is not None else trail), None
    return None, trail, None


def _continuation_step(system, trail: list, speed: float, multiple: int, solver_options):
    """One step of :func:`_continued` from ``trail[-1]`` to ``speed``: ``(response, miss, joined)``.

    Newton on the secant prediction (on the ``multiple``-fold period map);
    ``miss`` is the distance from the prediction to the orbit found, inf
    where the step is not on the branch (not converged, beyond
    :func:`_allowed_miss`, or unstable by a multiplier through +1: past a
    fold); ``joined`` where a period-k solve found a stable orbit of a
    shorter period (``miss`` then only says how far it is).
    """
    start = _secant(trail, speed)
    if multiple == 1:
        response = steady_state(system, speed, initial_state=start, **solver_options)
    else:
        from ..dynamics.attractor import periodic_orbit

        response = periodic_orbit(system, speed, period_multiple=multiple, initial_state=start, **orbit_options(solver_options))
    miss = state_distance(system, response.initial_state, start, speed) if response.converged else math.inf
    if miss > _allowed_miss(system, trail[-1]):
        miss = math.inf
    joined = multiple > 1 and response.periodic and response.period_multiple != multiple
    if not joined and miss < math.inf and not (response.stable or (multiple == 1 and _loses_stability_without_turning(system, response))):
        miss = math.inf  # unstable by a multiplier through +1: past a fold, on the branch between (not followed)
    return response, miss, joined


def orbit_options(solver_options: dict) -> dict:
    """The options of :func:`gearlib.dynamics.steady_state` that :func:`gearlib.dynamics.attractor.periodic_orbit` takes too."""
    return {name: solver_options[name] for name in ("substeps", "tolerance") if name in solver_options}


def _lattice_edge(good, bad_speed: float, probe):
    """Where a property ends between ``good`` (a response where it holds) and ``bad_speed`` (where it does
    not), on the lattice :data:`LANDING_LATTICE`: ``(last response where it holds, first where it does not)``.

    ``probe(previous, speed)`` gives ``(holds, response)`` at ``speed`` from the response ``previous``.  The
    lattice speeds from ``good`` up to ``bad_speed`` are bisected (one probe each halving), and where none of
    them holds, the lattice speed at or behind ``good`` is probed (None, None where it does not hold there
    either).  So the edge found does not depend on the steps that bracketed it, only on the branch.  The
    second entry is None where the first lattice speed past the edge was not probed (it lies at or beyond
    ``bad_speed``).
    """
    log_ratio = math.log(LANDING_LATTICE)
    here, forward = good.speed_rpm, bad_speed > good.speed_rpm
    k_here, k_bad = math.log(here) / log_ratio, math.log(bad_speed) / log_ratio
    good_k = math.floor(k_here) if forward else math.ceil(k_here)  # at or behind good: probed only where it is needed
    bad_k = math.ceil(k_bad) if forward else math.floor(k_bad)
    on_lattice, bad = False, None
    for _ in range(64):  # bisection over lattice indices: a bounded loop
        if abs(bad_k - good_k) <= 1:
            break
        middle = (good_k + bad_k) // 2
        if middle == good_k:  # (floor division towards good_k's side)
            middle += 1 if forward else -1
        holds, found = probe(good, LANDING_LATTICE ** middle)
        if holds:
            good_k, good, on_lattice = middle, found, True
        else:
            bad_k, bad = middle, found
    if not on_lattice:  # every lattice speed ahead of good failed: the one at or behind it
        holds, anchor = probe(good, LANDING_LATTICE ** good_k)
        if not holds:
            return None, None
        good = anchor
    return good, bad


def _extended(trail: list, response) -> list:
    """The continuation's trail after an accepted step to ``response``: the last two orbits, and, while the
    branch is unstable, where it lost its stability (:func:`_loss_in`), for the caller to locate."""
    lost = _loss_in(trail) if not response.stable and not trail[-1].stable else []
    return [*lost, *([trail[-1]] if not lost or trail[-1] is not lost[-1] else []), response]


def _loss_in(trail: list) -> list:
    """``[last stable orbit, first unstable one]`` where the continuation's ``trail`` holds where its branch lost its
    stability without turning (:func:`_extended`), else ``[]``."""
    if len(trail) >= 2 and is_stable_period_1(trail[0]) and trail[1].converged and not trail[1].stable:
        return trail[:2]
    return []


def state_distance(system, a: np.ndarray, b: np.ndarray, rpm: float) -> float:
    """Distance of two states ``[y, y', 1]`` at ``rpm``: the largest difference of their first six entries in the
    state's convergence scales (:func:`gearlib.dynamics.state_scales`). [-]"""
    return float(np.max(np.abs(a[:6] - b[:6]) / state_scales(system, rpm)))


def attractor_of(system, orbit, before, solver_options, start=None):
    """What the gears settle on where ``orbit``, the period-1 orbit found at its speed, is not stable.

    :func:`gearlib.dynamics.attractor_response`, started on the unstable
    orbit where ``orbit`` converged (it moves off it along its critical
    Floquet vector: the gears, arriving from the speed before, are near it),
    otherwise from the motion at the speed before (``before``, a response of
    the same branch); from ``start`` where one is given (a seeded start).
    Where the search stops at its work cap before the motion settles (a
    nearly undamped mesh), the orbit, ``response_type`` ``"not settled"``.
    """
    from ..dynamics.attractor import AttractorWorkCapError, attractor_response

    if start is None:
        start = orbit.initial_state if before is None or orbit.converged else before.initial_state
    options = {name: value for name, value in solver_options.items() if name != "settling_periods"}
    try:
        return attractor_response(system, orbit.speed_rpm, initial_state=start, orbit=orbit, **options)
    except AttractorWorkCapError as exc:  # a motion that does not settle (a nearly undamped mesh): no attractor, said so
        return dataclasses.replace(orbit, response_type=NOT_SETTLED, period_multiple=max(exc.periods, 1))


def _attractor_followed(system, trail: list, rpm: float, step, solver_options, attractors=True):
    """The branch at ``rpm`` where the gears were on the attractor ``trail[-1]`` before: ``(response, trail, step, jumped)``.

    A period-k orbit is continued on its k-fold period map (:func:`_continued`,
    by :func:`gearlib.dynamics.attractor.periodic_orbit` in steps of its own
    size), the branch's trail and step size kept; that solve lands on a stable
    orbit of a shorter period where the branch leaves the band (a period-1
    orbit is a fixed point of the k-fold map too), which is followed on.
    Where the period-k branch ends (a fold, or its own period doubling,
    located to :data:`MIN_CONTINUATION_STEP` of the speed) the gears move on
    from there: what they settle on just beyond it (:func:`_settled_on`) is
    followed on to ``rpm``, as a run follows a landing after a fold
    (:func:`_followed`), so that the speeds asked for do not move the jump.
    A recorded attractor is carried on through the speed lattice
    (:func:`_carried`); the trail returned then ends with the attractor at
    the last lattice speed before ``rpm``, from which the next speed goes on.
    Without ``attractors`` (a quick first picture, from an unstable
    period-1 orbit) the period-1 orbit at ``rpm`` is solved, stable or not.
    After a motion that did not settle (``response_type`` "not settled", a
    nearly undamped mesh) no new search is made: the motion is "not
    settled" here too unless Newton finds a stable orbit from its state
    (each search to the work cap took a quarter of a second).
    """
    jumped = False
    for _ in range(MAX_JUMPS):
        last = trail[-1]
        if last.response_type == "not periodic":
            response, chain = _carried(system, last, rpm, solver_options)
            return response, [chain], None, jumped
        if is_stable_period_1(last):  # landed on a stable period-1 orbit: a run's continuation from there
            response, trail, step, again = _followed(system, trail, rpm, step, None, False, solver_options)
            return response, trail, step, jumped or again
        if not (last.periodic and last.period_multiple > 1):
            break
        followed, trail, step = _continued(system, trail, rpm, step, solver_options)
        if followed is not None:
            return followed, trail, step, jumped
        jumped = True  # the period-k branch ends at trail[-1]
        last = trail[-1]
        beyond = _beyond(last.speed_rpm, rpm)
        if (beyond - rpm) * (rpm - last.speed_rpm) >= 0.0:  # it ends within the last sliver before rpm
            break
        landing = _settled_on(system, _rounded(system, last), beyond, solver_options)
        if not landing.attracting:
            break
        trail, step = [landing], None
    if not attractors:  # a quick first picture: the period-1 orbit from the unstable one, no attractor searched
        response = steady_state(system, rpm, initial_state=trail[-1].initial_state, **solver_options)
        return response, [response], None, False
    if trail[-1].response_type == NOT_SETTLED:  # no search settled at the speed before: none is made again unless Newton
        response = steady_state(system, rpm, initial_state=trail[-1].initial_state, **solver_options)  # finds a stable orbit
        if not response.periodic:
            response = dataclasses.replace(response, response_type=NOT_SETTLED, period_multiple=trail[-1].period_multiple)
        return response, [response], None, True
    response = _settled_on(system, trail[-1], rpm, solver_options)
    return response, [_chain_of(response) or response], None, True


CARRY_SPACING = 1.01
"""Ratio of the speeds through which a recorded attractor (no periodic orbit stable) is carried from one
reported speed to the next: ``CARRY_SPACING**k`` rpm, fixed in absolute speed, so that the motion a run
arrives with at a speed does not depend on the grid. [-]"""


def _carried(system, last, rpm: float, solver_options):
    """A recorded attractor ``last`` carried to ``rpm`` through the lattice ``CARRY_SPACING**k``: ``(response, chain)``.

    At each lattice speed between the two the motion goes on from the one before (:func:`_carried_on`:
    onto the stable period-1 orbit near its state, or :data:`CARRY_PERIODS` mesh periods further along);
    at ``rpm`` the gears settle from there (:func:`_settled_on`).  ``chain`` is the motion at the last
    lattice speed, ``response`` the one at ``rpm`` reached from it.
    """
    low, high = sorted((last.speed_rpm, rpm))
    first, end = math.floor(math.log(low) / math.log(CARRY_SPACING)) + 1, math.ceil(math.log(high) / math.log(CARRY_SPACING)) - 1
    lattice = CARRY_SPACING ** np.arange(first, end + 1, dtype=float)
    lattice = lattice[(lattice > low) & (lattice < high)]
    if rpm < last.speed_rpm:
        lattice = lattice[::-1]
    chain = last
    for speed in lattice:
        chain = _carried_on(system, chain, float(speed), solver_options)
    return _settled_on(system, chain, rpm, solver_options), chain


CARRY_PERIODS = 50
"""Mesh periods a carried motion is advanced at each lattice speed (:func:`_carried_on`): a run through a band
of non-periodic motion at 1 % of speed in 50 mesh periods.  (A full attractor search at every lattice speed
cost seconds a reported speed at light damping.) [-]"""


def _carried_on(system, before, speed: float, solver_options):
    """The motion ``before`` (a recorded attractor, or the motion carried so far) carried on to the lattice speed ``speed``.

    The stable period-1 orbit from its state where Newton finds one; otherwise the state advanced
    :data:`CARRY_PERIODS` mesh periods at ``speed``: a light record of the motion (``response_type``
    "not periodic", its state at ``speed``; its other fields are ``before``'s), from which the next
    speed goes on.  Where that advance would pass the work cap (a very low speed), the full search
    (:func:`_settled_on`).
    """
    from ..dynamics.periodic import settled_states
    from ..dynamics.response import NOT_PERIODIC

    response = steady_state(system, speed, initial_state=before.initial_state, **solver_options)
    if response.periodic:
        return response
    try:
        (state,) = settled_states(system, speed, [before.initial_state], CARRY_PERIODS)
    except WorkCapError:
        return _settled_on(system, before, speed, solver_options)
    return dataclasses.replace(before, speed_rpm=speed, initial_state=state, response_type=NOT_PERIODIC, converged=False, stable=False)


def _settled_on(system, before, rpm: float, solver_options):
    """What the gears settle on at ``rpm`` from the motion ``before`` (at a nearby speed)."""
    response = steady_state(system, rpm, initial_state=before.initial_state, **solver_options)
    return response if response.periodic else attractor_of(system, response, before, solver_options)


def _entered(system, unstable, before, solver_options, first=None):
    """Where the run loses its stable period-1 orbit: the attractor at ``unstable``'s speed, ``(response, chain)``.

    Where ``before`` is the stable period-1 orbit at the speed before and ``unstable`` a converged unstable
    one, the speed of the loss of stability is located between them (to :data:`MIN_CONTINUATION_STEP` of
    the speed, by halving; between ``before`` and ``first``, the first unstable orbit of a continuation
    that went on past the loss, where given), the attractor is found there, from the unstable orbit, and
    followed on to ``unstable``'s speed (:func:`_attractor_followed`), so that where the run enters the
    attractor does not depend on the grid.  ``chain`` is the motion a recorded attractor is carried on
    from (None otherwise).
    """
    rpm = unstable.speed_rpm
    if before is None or not is_stable_period_1(before) or not unstable.converged:
        response = attractor_of(system, unstable, before, solver_options)
        return response, _chain_of(response)
    stable, lost = before, first if first is not None else unstable
    for _ in range(40):  # halving: a bounded loop
        if abs(lost.speed_rpm - stable.speed_rpm) <= MIN_CONTINUATION_STEP * lost.speed_rpm:
            break
        middle = 0.5 * (stable.speed_rpm + lost.speed_rpm)
        ratio = (middle - stable.speed_rpm) / (lost.speed_rpm - stable.speed_rpm)
        start = stable.initial_state + ratio * (lost.initial_state - stable.initial_state)
        found = steady_state(system, middle, initial_state=start, **solver_options)
        if not found.converged or state_distance(system, found.initial_state, start, middle) > _allowed_miss(system, stable):
            break  # not the same branch between them: keep what is located
        if found.stable:
            stable = found
        else:
            lost = found
    def stays_stable(previous, at):
        found = steady_state(system, at, initial_state=previous.initial_state, **solver_options)
        on = found.converged and state_distance(system, found.initial_state, previous.initial_state, at) <= _allowed_miss(system, previous)
        return on and found.stable, (found if on else None)

    edge, past = _lattice_edge(stable, lost.speed_rpm, stays_stable)  # the loss placed on the lattice (LANDING_LATTICE)
    if edge is not None and past is not None and past.converged and not past.stable:
        stable, lost = edge, past
    at = _beyond(lost.speed_rpm, rpm, 0.0)  # else the attractor is sought at the lattice speed past it
    if past is None and (at - lost.speed_rpm) * (rpm - at) > 0.0:
        moved = steady_state(system, at, initial_state=lost.initial_state, **solver_options)
        if moved.converged and not moved.stable and state_distance(system, moved.initial_state, lost.initial_state, at) <= _allowed_miss(system, lost):
            lost = moved
    attractor = attractor_of(system, lost, stable, solver_options)
    if lost.speed_rpm == rpm:
        return attractor, _chain_of(attractor)
    if attractor.attracting:  # followed on to rpm as a run follows an attractor
        response, trail, _, _ = _attractor_followed(system, [attractor], rpm, None, solver_options)
        if response.periodic or response.response_type != "period-1":
            carried = trail[-1] is not response and trail[-1].response_type == "not periodic"
            return response, (trail[-1] if carried else _chain_of(response))
    response = attractor_of(system, unstable, before, solver_options)
    return response, _chain_of(response)


def _chain_of(response):
    """``response`` where it is a recorded attractor (a run carries it on from there, :func:`_carried`), else None."""
    return response if response.response_type == "not periodic" else None


def is_stable_period_1(response) -> bool:
    """Whether ``response`` is a stable period-1 orbit (not an attractor of several periods, nor none)."""
    return response.periodic and response.response_type == "period-1"


MAX_JUMPS = 8
"""Most jumps a branch may make between two reported speeds (a bound on the work). [-]"""


def _followed(system, trail: list, rpm: float, step, linear, linear_tried, solver_options, attractors=True):
    """What the gears do at ``rpm``, followed from ``trail[-1]``: ``(response, trail, step, jumped)``.

    The branch is continued (:func:`_continued`); where it ends (a fold)
    the gears jump there, just beyond the fold, not at the next reported
    speed: the landing (:func:`_jumped`) is continued on to ``rpm``, so that
    the speeds asked for do not move the jump; with ``attractors``, where
    no period-1 orbit is stable there, the attractor the gears land on is
    followed on (:func:`_attractor_followed`).  ``linear`` and
    ``linear_tried`` as a run's (``gearlib.study.sweep._branch``), at ``rpm``.
    """
    jumped = False
    for _ in range(MAX_JUMPS):
        response, trail, step = _continued(system, trail, rpm, step, solver_options)
        if response is not None:
            return response, trail, step, jumped
        jumped = True
        last = trail[-1]
        beyond = _beyond(last.speed_rpm, rpm)
        if (beyond - rpm) * (rpm - last.speed_rpm) >= 0.0:  # the fold lies within the last sliver before rpm
            break
        landing = _jumped(system, _rounded(system, last), beyond, None, False, solver_options)
        if not landing.periodic and attractors:  # no stable period-1 orbit just beyond the fold: the attractor there
            landing = attractor_of(system, landing, last, solver_options)
            if landing.attracting and not is_stable_period_1(landing):
                response, trail, step, _ = _attractor_followed(system, [landing], rpm, None, solver_options)
                return response, trail, step, True
        if not landing.periodic:  # no stable motion just beyond the fold: what is found at rpm itself
            break
        trail, step = [landing], None
    response = _jumped(system, trail[-1], rpm, linear, linear_tried, solver_options)
    return response, [response], None, True


def _jumped(system, last, rpm, linear, linear_tried, solver_options):
    """Where the gears go at ``rpm`` when the branch of ``last`` has ended before it (a jump).

    The last orbit's state, settled for :data:`RETRY_SETTLING_PERIODS` mesh
    periods at the new speed and then Newton: the motion the gears take when
    the orbit they were on disappears.  Where that finds no periodic
    solution, the solution from the static state (the batched linear solve's
    where it holds).
    """
    options = {"settling_periods": RETRY_SETTLING_PERIODS, **solver_options}
    settled = steady_state(system, rpm, initial_state=last.initial_state, **options)
    if settled.periodic:
        return settled
    fresh = linear if linear is not None else solve_from(system, rpm, None, linear_tried, solver_options)
    return fresh if fresh.periodic or not settled.converged else settled


def solve_from(system, rpm, start, linear_tried, solver_options):
    """:func:`gearlib.dynamics.steady_state` at ``rpm`` from ``start`` (None: the static state); from the static
    state without its linear solve when ``linear_tried`` (the batched linear solve has found it does not hold)."""
    if start is None and linear_tried:
        return substep_steady_state(system, rpm, **solver_options)
    return steady_state(system, rpm, initial_state=start, **solver_options)
