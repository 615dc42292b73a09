"""Speed sweeps (report §III.3): :func:`speed_sweep`, its stages, and the solutions at one speed.

A sweep solves the speeds in one batched linear solve where the teeth stay
in contact, runs over them up and down (each run follows its branch with
:func:`gearlib.study.branches.run_step`; the second reuses the first's
orbits where it provably follows it), looks from seeded starts for branches
neither run reaches (:mod:`gearlib.study.seeded`), and returns the envelope
(:class:`gearlib.study.results.SweepResult`); :func:`unstable_parts` traces
the branches between their folds.  :func:`solutions_at` finds the solutions
that coexist at one speed.
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass

import numpy as np

from ..dynamics import ConvergenceWarning, GearSystem, linear_steady_states, one_blas_thread, steady_state
from .branches import attractor_of, attractor_where_lost, is_stable_period_1, run_step, solve_from
from .results import COEXISTENCE_TOLERANCE, SweepResult, one_way_result, two_way_result
from .seeded import SEARCH_DOMAIN, seed_speeds, seeded_branches, seeded_solutions

__all__ = [
    "check_speeds",
    "DIRECTIONS",
    "speed_sweep",
    "unstable_parts",
    "sweep_stages",
    "Solutions",
    "SOLUTION_SEARCH_SPAN",
    "SOLUTION_SEARCH_POINTS",
    "solutions_at",
]


def check_speeds(speed_min: float, speed_max: float, points: int) -> np.ndarray:
    """Evenly spaced speeds, with clear errors for a bad range. [rpm]"""
    if not (np.isfinite(speed_min) and speed_min > 0):
        raise ValueError(f"speed_min must be > 0 rpm; got {speed_min}")
    if not speed_max > speed_min:
        raise ValueError(f"speed_max must exceed speed_min; got speed_min={speed_min}, speed_max={speed_max}")
    if isinstance(points, bool) or int(points) != points or points < 2:
        raise ValueError(f"points must be a whole number >= 2; got {points}")
    return np.linspace(speed_min, speed_max, int(points))


DIRECTIONS = ("up", "down", "both")
"""Directions of a speed sweep: continued upward, downward, or both ways."""


def speed_sweep(system: GearSystem, speeds_rpm, *, direction: str = "both", progress: bool = False, label: str = "",
                unstable: bool = False, **solver_options) -> SweepResult:
    """Steady-state response at each speed, continued along the speed axis, up, down or both ways.

    A separating mesh is a nonlinear system, and near its resonances
    several stable periodic solutions can coexist at one speed: a lower one
    reached sweeping up and an upper one reached sweeping down (the jump
    phenomenon of gear rigs), and branches that neither run reaches.  Each
    direction follows one branch by continuation: each step starts Newton
    on the secant prediction from the branch's last two orbits, and the
    steps are the branch's own, sized by how well the last was predicted
    (:data:`CONTINUATION_TARGET`), not the grid's; the grid only says where
    results are reported.  Where a branch ends (a fold, located to
    :data:`MIN_CONTINUATION_STEP` of the speed) the gears jump there, and
    the branch they land on is followed on.  While the teeth stay in
    contact a speed is one linear solve (one batched solve for all of
    them).

    Swept both ways, a seeded search then looks for the branches that
    neither continuation reaches: at a fixed lattice of speeds
    (:func:`seed_speeds`, every 20 % over the mesh mode's resonances) the
    period map starts from large mesh oscillations, free flight and
    back-side contact (:func:`seed_states`), every distinct stable orbit is
    kept and followed both ways over the grid (:attr:`SweepResult.others`),
    and the envelope is the largest dynamic factor over every stable
    solution found.  So a coarse grid and a fine one, and a range and a
    part of it, give the same envelope where they overlap.

    Parameters
    ----------
    system : GearSystem
        The system.
    speeds_rpm : array_like
        Speeds, ``> 0``; the results keep their order. [rpm]
    direction : {"both", "up", "down"}
        ``"up"`` solves in ascending speed, ``"down"`` in descending;
        ``"both"`` (default) does both and returns the envelope of their
        stable branches, with each branch in :attr:`SweepResult.up` and
        :attr:`SweepResult.down`.
    progress : bool
        Show a tqdm progress bar.
    label : str
        Name of the sweep, for tables.
    unstable : bool
        Also trace the unstable parts of the branches between their folds
        (:func:`unstable_parts`, :attr:`SweepResult.unstable`), for figures
        that draw them dashed; tens of milliseconds a fold.
    **solver_options
        Passed to :func:`gearlib.dynamics.steady_state`.

    Returns
    -------
    SweepResult
        Interrupting (``KeyboardInterrupt``) returns the speeds finished so
        far of the first branch, with ``complete=False``.

    Raises
    ------
    ValueError
        For bad speeds or direction, and where
        :func:`gearlib.dynamics.steady_state` raises at a speed (its message
        names the speed and the values responsible; the sweep's label is put
        in front).
    """
    *_, result = sweep_stages(system, speeds_rpm, direction=direction, progress=progress, label=label, **solver_options)
    if unstable and result.complete:
        result = dataclasses.replace(result, unstable=unstable_parts(system, result, **solver_options))
    return result


def unstable_parts(system: GearSystem, sweep: SweepResult, **solver_options) -> tuple:
    """The parts of a sweep's branches between their folds: :attr:`SweepResult.unstable`.

    From the last orbit before each jump of :attr:`SweepResult.jumps`, the
    branch is traced around its fold by pseudo-arclength continuation
    (:func:`gearlib.dynamics.continuation.arclength_branch`) until it is
    stable again (past its other fold, where the other run follows it) or
    leaves the sweep's range; a jump within a grid step of a part already
    traced is not traced again.  Each part is ``(speed_rpm, dynamic_factor,
    stable)``, the dynamic factor of each point's orbit
    (:func:`gearlib.dynamics.steady_state` started on it).
    """
    from ..dynamics.continuation import arclength_branch

    if sweep.up is None or sweep.down is None:
        return ()
    parts, spans = [], []
    low, high = float(sweep.speed_rpm.min()), float(sweep.speed_rpm.max())
    grid_step = float(np.diff(np.sort(sweep.speed_rpm)).max()) if sweep.speed_rpm.size > 1 else 0.0
    with warnings.catch_warnings(), one_blas_thread():
        warnings.simplefilter("ignore", ConvergenceWarning)
        for jump in sweep.jumps:
            last = jump.bracket_rpm[0]
            if any(lo <= last <= hi for lo, hi in spans):
                continue
            run = sweep.up if jump.direction == "up" else sweep.down
            i = int(np.flatnonzero(run.speed_rpm == last)[0])
            orbit = steady_state(system, last, initial_state=run.initial_state[i], **solver_options)
            if not (orbit.converged and orbit.period_multiple == 1):
                continue
            arc = arclength_branch(system, orbit, 1 if jump.direction == "up" else -1, speed_range=(low, high))
            if arc.speed_rpm.size == 0:
                continue
            factors = np.array([steady_state(system, rpm, initial_state=z, settling_periods=0, **solver_options).dynamic_factor
                                for rpm, z in zip(arc.speed_rpm, arc.initial_state)])
            parts.append((np.concatenate([[last], arc.speed_rpm]), np.concatenate([[orbit.dynamic_factor], factors]),
                          np.concatenate([[orbit.stable], arc.stable])))
            spans.append((min(last, arc.speed_rpm.min()) - grid_step, max(last, arc.speed_rpm.max()) + grid_step))
    return tuple(parts)


def sweep_stages(system: GearSystem, speeds_rpm, *, direction: str = "both", progress: bool = False, label: str = "",
                 **solver_options):
    """:func:`speed_sweep` one branch at a time: an iterator of its results as they grow.

    For ``direction="both"`` it yields the branch swept up (a one-direction
    :class:`SweepResult`, ``direction="up"``) as soon as it is solved (where
    it has speeds without a stable period-1 orbit, first with their unstable
    orbits, then again with the attractors the gears settle on there), then
    the two-way result that adds the branch swept down to it (the upward
    branch is not solved again), and then, where the seeded search finds
    branches that neither continuation reaches, the result with them
    (:attr:`SweepResult.others`).  The last is what :func:`speed_sweep`
    returns.
    For one direction it yields that result once.  The study explorer draws
    the first while the second is solved.  Parameters, results and errors
    are those of :func:`speed_sweep`; bad speeds or direction raise here,
    before the first branch.
    """
    speeds = np.atleast_1d(np.asarray(speeds_rpm, dtype=float))
    if speeds.size == 0 or np.any(~np.isfinite(speeds)) or np.any(speeds <= 0):
        raise ValueError(f"speeds must be > 0 rpm; got {speeds_rpm}")
    if direction not in DIRECTIONS:
        raise ValueError(f"direction must be one of {', '.join(map(repr, DIRECTIONS))}; got {direction!r}")
    return _stages(system, speeds, direction, progress, label, solver_options)


def _stages(system, speeds, direction, progress, label, solver_options):
    """The generator of :func:`sweep_stages` (its arguments checked)."""
    # The speeds whose teeth stay in contact: one batched linear solve for all of them, shared by both branches.
    batched = solver_options.get("method", "shooting") == "shooting" and "initial_state" not in solver_options
    lattice, lattice_linear = None, None  # the seeded search's speeds (seed_speeds), solved in the same batch
    if batched and direction == "both":
        lattice = seed_speeds(system, float(speeds.min()), float(speeds.max()))
    linear = linear_steady_states(system, speeds if lattice is None else np.concatenate([speeds, lattice]),
                                  substeps=solver_options.get("substeps")) if batched else [None] * speeds.size
    if lattice is not None:
        linear, lattice_linear = linear[:speeds.size], linear[speeds.size:]
    ascending = np.argsort(speeds, kind="stable")
    orders = {"up": ascending, "down": ascending[::-1]}
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=speeds.size * (2 if direction == "both" else 1), desc=label or "speed sweep", unit="speed", leave=False)
    branches, by_index = {}, {}
    first = None  # the first branch's (responses by speed index, continued flags by speed index)
    try:
        for name in ("up", "down") if direction == "both" else (direction,):
            quick = direction == "both" and name == "up"  # the first picture: without the attractors, which can take seconds
            responses, continued, complete = _branch(system, speeds, orders[name], linear, solver_options, label, bar, first,
                                                      linear_tried=batched, attractors=not quick)
            if quick and complete and not all(r.periodic for r in responses):
                back = np.argsort(orders[name])
                yield one_way_result([responses[k] for k in back], label, name)  # unstable orbits where no period-1 one is stable
                responses, continued, complete = _branch(system, speeds, orders[name], linear, solver_options, label, None, first,
                                                          linear_tried=batched)
                quick = False
            if complete and first is None:
                first = _FirstBranch.of(orders[name], responses, continued)
            if not complete:
                if not branches and not responses:
                    raise KeyboardInterrupt("sweep interrupted before the first speed finished")
                if not branches:  # the first branch, cut short: what it has, in the order solved
                    yield one_way_result(responses, label, name, complete=False)
                    return
                break  # the second branch, cut short: the first alone
            back = np.argsort(orders[name])
            by_index[name] = [responses[k] for k in back]
            branches[name] = dataclasses.replace(one_way_result(by_index[name], label, name), continued=np.array(continued, dtype=bool)[back])
            if quick:  # all periodic: the first picture is the run up itself
                yield branches[name]
        if len(branches) == 2:
            yield two_way_result(branches["up"], branches["down"], label)  # the two continuations; then the seeded search
            reversible = {name: _reversible(by_index[name], branches[name].continued, orders[name]) for name in ("up", "down")}
            runs = [_covering(by_index["up"][i], by_index["down"][i], reversible["up"][i], reversible["down"][i]) for i in range(speeds.size)]
            try:
                with warnings.catch_warnings(), one_blas_thread():
                    warnings.simplefilter("ignore", ConvergenceWarning)
                    seeded = seeded_branches(system, speeds, runs, solver_options, lattice_linear)
            except ValueError as exc:
                if not label or type(exc) is not ValueError:
                    raise
                raise ValueError(f"{label}: {exc}") from exc
            except KeyboardInterrupt:
                return  # the two-way result without the seeded search was the last yielded
            others = []
            for branch in seeded:
                indices = sorted(branch, key=lambda i: speeds[i])
                others.append((np.array(indices), one_way_result([branch[i] for i in indices], label, "seeded")))
            if others:
                yield two_way_result(branches["up"], branches["down"], label, others)
    finally:
        if bar is not None:
            bar.close()
    if len(branches) == 1:
        only = next(iter(branches.values()))
        yield only if direction != "both" else dataclasses.replace(only, complete=False)


def _branch(system, speeds, order, linear, solver_options, label, bar, first=None, linear_tried=True, attractors=True) -> tuple[list, list, bool]:
    """One direction's responses in the order ``order`` solves them, whether each was continued, and whether it finished.

    ``continued[k]`` is True where ``responses[k]`` was reached by continuing
    ``responses[k - 1]`` (in one step or in smaller ones, or by the linear
    solve where both stay in contact), False where the branch jumped (a
    restart from the static state or a longer settling) and at the first speed.

    With ``first`` (a :class:`_FirstBranch`: the other direction, solved
    before), a speed is taken from the first branch where this one provably
    follows it: the previous speed's orbit is the first branch's orbit there,
    and the first branch reached that orbit by continuing from this speed's
    separating orbit (the same smooth piece of branch, which continuing back
    follows too).  Outside the bands of coexisting solutions that is half of
    the second branch's separating speeds.

    Without ``attractors`` a speed with no stable period-1 orbit keeps the
    unstable one (a quick first picture of a sweep; not the gears' motion).

    ``linear`` holds the batched linear solve's response at each speed
    (:func:`gearlib.dynamics.linear_steady_states`); with ``linear_tried``
    its None entries are speeds where that solve was tried and does not
    hold (then it is not tried again), otherwise speeds it was not tried at.
    """
    responses, continued = [], []
    trail, step = [], None  # the branch's last orbits (continuation steps included) and its step size [rpm]
    try:
        with warnings.catch_warnings(), one_blas_thread():
            warnings.simplefilter("ignore", ConvergenceWarning)  # reported in the result instead
            for k, i in enumerate(order):
                rpm = speeds[i]
                if first is not None and k > 0 and first.followed_back(order[k - 1], i, responses[-1]):
                    responses.append(first.responses[i])
                    continued.append(True)
                    trail = [responses[-2], responses[-1]] if len(responses) > 1 else [responses[-1]]
                    if bar is not None:
                        bar.update()
                    continue
                try:
                    if linear[i] is not None and (not responses or not responses[-1].separated):
                        response, stepped = linear[i], True  # in contact here and at the speed before: one linear solve
                        trail, step = [response], None
                        if attractors and not response.periodic:  # (a linear solve is stable, but for an unforced mode)
                            response, trail, stepped = attractor_where_lost(system, response, responses[-1] if responses else None, solver_options)
                    elif not responses:
                        response, stepped = solve_from(system, rpm, None, linear_tried, solver_options), True
                        trail, step = [response], None
                        if attractors and not response.periodic:
                            response, trail, stepped = attractor_where_lost(system, response, None, solver_options)
                    else:
                        response, trail, step, stepped = run_step(system, trail, rpm, step, linear[i], linear_tried, solver_options,
                                                                     attractors)
                except ValueError as exc:
                    if not label or type(exc) is not ValueError:  # keep subclasses (CaseError) as they are
                        raise
                    raise ValueError(f"{label}: {exc}") from exc
                continued.append(bool(responses) and stepped)
                responses.append(response)
                if bar is not None:
                    bar.update()
    except KeyboardInterrupt:
        return responses, continued, False
    return responses, continued, True


@dataclass(frozen=True)
class _FirstBranch:
    """The branch a two-way sweep solved first, by speed index, for the second to follow where it may."""

    responses: list  # DynamicResponse by speed index
    continued: list  # bool by speed index: reached by continuing from the previous speed of its order

    @classmethod
    def of(cls, order, responses, continued) -> "_FirstBranch":
        by_index, flags = [None] * len(order), [False] * len(order)
        for i, response, flag in zip(order, responses, continued):
            by_index[i], flags[i] = response, flag
        return cls(by_index, flags)

    def followed_back(self, previous: int, index: int, last) -> bool:
        """Whether continuing ``last`` (the second branch's orbit at speed ``previous``) to speed ``index``
        reaches the first branch's orbit there.

        True where ``last`` is the first branch's orbit at ``previous``
        (to 1e-9), which the first branch reached by continuing from its
        separating, periodic orbit at ``index``.
        """
        mine, theirs = self.responses[previous], self.responses[index]
        if not (self.continued[previous] and theirs.separated and theirs.periodic and mine.separated):
            return False
        return last is mine or bool(np.allclose(last.initial_state, mine.initial_state, rtol=1e-9, atol=0.0))


@dataclass(frozen=True)
class Solutions:
    """The periodic solutions found at one speed (:func:`solutions_at`).

    Attributes
    ----------
    from_static : DynamicResponse
        The solution :func:`gearlib.dynamics.steady_state` reaches from the static state; where that
        period-1 orbit is not stable, the attractor the gears settle on from there
        (:func:`gearlib.dynamics.attractor_response`: a period-k orbit or a recorded envelope).
    others : tuple of (DynamicResponse, str)
        Other attracting solutions, each with how it was reached (e.g. "sweeping down from 9000 rpm").
    """

    from_static: object
    others: tuple = ()

    @property
    def coexisting(self) -> bool:
        """Whether more than one periodic solution was found."""
        return bool(self.others)

    @property
    def design(self):
        """The periodic solution with the largest dynamic factor (the design value)."""
        candidates = [self.from_static] if self.from_static.attracting or not self.others else []
        return max(candidates + [r for r, _ in self.others], key=lambda r: r.dynamic_factor)

    def to_dict(self) -> dict:
        """``other_solutions`` of the JSON ``response`` object."""
        return {
            "coexisting_solutions": self.coexisting,
            "other_solutions": [{"dynamic_factor": r.dynamic_factor, "reached_by": how, "separation": bool(r.separated),
                                 "stable": bool(r.stable), "converged": bool(r.converged)} for r, how in self.others],
        }


SOLUTION_SEARCH_SPAN = (0.5, 2.0)
"""Speeds, as multiples of the speed asked, from which :func:`solutions_at` sweeps up and down to it. [-]"""
SOLUTION_SEARCH_POINTS = 20
"""Speeds of each of those sweeps (2.6-5 % of the speed apart; a continuation step that fails is
retried in smaller steps, so on the report's system 16, 25 and 40 points find the same solutions
at 4800-7200 rpm).  Not fewer: where both ends are in contact, a sweep takes the linear solution at
each, and with two points the run down from 2x the speed would not pass through the resonance where
its branch separates (on nasa-baseline at 5959 rpm it then missed the upper solution, 4.61). [-]"""


def solutions_at(system: GearSystem, speed_rpm: float, *, from_static=None, **solver_options) -> Solutions:
    """The periodic solutions at one speed: from the static state, and by sweeping up and down to it.

    Inside a band of coexisting solutions the static state reaches one of
    them; the other is found by following its branch: sweeping up from
    ``0.5 x`` the speed and down from ``2 x`` (:data:`SOLUTION_SEARCH_SPAN`,
    :data:`SOLUTION_SEARCH_POINTS` speeds each), as a rig run up or down to
    that speed would (not below the lowest speed the solver resolves,
    :meth:`GearSystem.lowest_speed_rpm`); and from seeded starts
    (:func:`seed_states`) within the sweeps' search domain
    (:data:`SEARCH_DOMAIN`).  Solutions whose dynamic factors differ by more
    than :data:`COEXISTENCE_TOLERANCE` (relative) are distinct.

    Parameters
    ----------
    system : GearSystem
    speed_rpm : float
        Pinion speed, ``> 0``. [rpm]
    from_static : DynamicResponse or None
        The solution from the static state at this speed, if already solved
        (``steady_state(system, speed_rpm, **solver_options)``): the
        dynamics explorer draws it first, then looks for the others. [-]
    **solver_options
        Passed to :func:`gearlib.dynamics.steady_state`.

    Returns
    -------
    Solutions
    """
    if from_static is None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            from_static = steady_state(system, speed_rpm, **solver_options)
    if not from_static.periodic:  # no stable period-1 orbit from the static state: what the gears settle on from there
        from_static = attractor_of(system, from_static, None, solver_options)
    found = [from_static]
    others = []
    lowest = system.lowest_speed_rpm() * (1.0 + 1e-9)  # the search never asks for a speed the solver cannot resolve
    for name, factor in (("up", SOLUTION_SEARCH_SPAN[0]), ("down", SOLUTION_SEARCH_SPAN[1])):
        begin = max(factor * speed_rpm, lowest)
        if name == "up" and begin >= speed_rpm:
            continue  # at the lowest speed the solver resolves: nothing to sweep up from
        speeds = np.linspace(begin, speed_rpm, SOLUTION_SEARCH_POINTS)
        order = np.argsort(speeds) if name == "up" else np.argsort(speeds)[::-1]
        linear = linear_steady_states(system, speeds, substeps=solver_options.get("substeps"))
        responses, _, _ = _branch(system, speeds, order, linear, solver_options, "", None)
        reached = responses[-1]
        if reached.attracting and all(abs(reached.dynamic_factor - r.dynamic_factor) > COEXISTENCE_TOLERANCE * max(reached.dynamic_factor, r.dynamic_factor)
                                    for r in found):
            found.append(reached)
            others.append((reached, f"sweeping {name} from {begin:.0f} rpm" if begin >= 100 else f"sweeping {name} from {begin:.3g} rpm"))
    critical = float(np.max(system.modal().critical_speeds))
    seeded = speed_rpm >= SEARCH_DOMAIN[0] * critical  # below, no resonance of the mesh mode to hold another branch (as a sweep)
    for response, name in seeded_solutions(system, float(speed_rpm), [r for r in found if r.periodic], solver_options) if seeded else ():
        if all(abs(response.dynamic_factor - r.dynamic_factor) > COEXISTENCE_TOLERANCE * max(response.dynamic_factor, r.dynamic_factor)
               for r in found):
            found.append(response)
            others.append((response, f"from a seeded start ({name})"))
    return Solutions(from_static, tuple(others))


def _reversible(responses: list, continued, order) -> np.ndarray:
    """Where a run (``responses`` by speed index, solved in ``order``) reached a speed by continuing stable period-1
    orbits all the way from its first speed: one smooth piece of branch, which a run the other way follows too.
    (Past a jump it need not: the branch landed on goes on beyond the landing, where the run never was; and through
    an attractor's band a period-k branch that a run up joins from below can end in a period doubling run down.)"""
    reversible = np.zeros(len(responses), dtype=bool)
    reversible[order[0]] = True  # nothing before the first speed
    for previous, i in zip(order[:-1], order[1:]):
        reversible[i] = (reversible[previous] and bool(continued[i]) and is_stable_period_1(responses[i])
                         and is_stable_period_1(responses[previous]))
    return reversible


def _covering(up, down, up_continued: bool, down_continued: bool) -> dict:
    """The runs' attracting responses at one speed that go on over the speeds above it and below it: ``{+1: [...], -1: [...]}``.

    A run goes on from a speed in its own direction; and towards the speeds it came from where it reached
    this one by continuing period-1 orbits from its first speed (:func:`_reversible`: one smooth piece of
    branch).  A seeded branch that joins one of these, followed the same way, is followed on by it.
    """
    covering = {+1: [], -1: []}
    for response, direction, continued in ((up, +1, up_continued), (down, -1, down_continued)):
        if response.attracting:
            covering[direction].append(response)
            if continued:
                covering[-direction].append(response)
    return covering
