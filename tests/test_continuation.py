"""gearlib.dynamics.continuation: pseudo-arclength continuation around a fold, onto the unstable part of a branch.

Issue 24 asks for the unstable part between a branch's folds, drawn dashed. The reference values are
the sweep's own jumps (the folds, located by its step control) and the equations themselves, through
scipy's solve_ivp (gearlib.dynamics.reference_response), which uses neither the period map nor Newton.
"""

import warnings

import numpy as np
import pytest

from gearlib.case import load_case
from gearlib.dynamics import ConvergenceWarning, reference_response, steady_state
from gearlib.dynamics.continuation import arclength_branch
from gearlib.study import speed_sweep, unstable_parts


@pytest.fixture(scope="module")
def system():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_case("nasa-baseline").gear_system()


@pytest.fixture(scope="module")
def sweep(system):
    """Both branches over the band of coexisting solutions below the main resonance (mesh damping ratio 0.10)."""
    return speed_sweep(system, np.linspace(2500, 9000, 110), unstable=True)


def test_the_trace_goes_around_the_fold_and_joins_the_other_fold(sweep):
    """The run down jumps where its branch folds; traced on from its last orbit, the branch turns back (its speed
    falls below the jump's, then rises), is unstable in between, and is stable again past the run up's jump: the
    S-shaped response of a softening oscillator."""
    (down_jump,) = [j for j in sweep.jumps if j.direction == "down"]
    (up_jump,) = [j for j in sweep.jumps if j.direction == "up"]
    ((speeds, factors, stable),) = sweep.unstable
    assert speeds[0] == down_jump.bracket_rpm[0] and stable[0]
    assert speeds.min() < down_jump.bracket_rpm[0]  # around the fold
    assert not stable[1:-1].all() and (~stable).sum() >= 5
    unstable = speeds[~stable]
    assert unstable.max() == pytest.approx(up_jump.bracket_rpm[0], rel=0.02)  # the other fold: where the run up jumps
    assert stable[-1]
    # between the folds the unstable orbit lies between the two stable branches' dynamic factors
    k = int(np.argmin(np.abs(speeds - 6000)))
    i = int(np.argmin(np.abs(sweep.speed_rpm - speeds[k])))
    assert sweep.up.dynamic_factor[i] < factors[k] < sweep.down.dynamic_factor[i]


def test_an_unstable_point_is_a_periodic_solution_of_the_equations(system, sweep):
    """solve_ivp over one mesh period from an unstable point of the trace comes back to its dynamic loads (the orbit is a
    solution; only its stability differs), to 1e-5 of the static load."""
    speeds, _, stable = sweep.unstable[0]
    k = int(np.flatnonzero(~stable)[len(np.flatnonzero(~stable)) // 2])
    arc = arclength_branch(system, steady_state(system, speeds[0], initial_state=_state_at(sweep, speeds[0])), -1,
                           speed_range=(2500, 9000), max_points=k)
    with pytest.warns(ConvergenceWarning, match="unstable"):
        orbit = steady_state(system, arc.speed_rpm[-1], initial_state=arc.initial_state[-1], settling_periods=0)
    assert orbit.converged and not orbit.stable and orbit.iterations <= 2
    reference = reference_response(system, float(arc.speed_rpm[-1]), periods=1, initial_state=arc.initial_state[-1])
    np.testing.assert_allclose(reference, orbit.dynamic_load, atol=1e-5 * system.transmitted_load)


def _state_at(sweep, rpm):
    return sweep.down.initial_state[int(np.flatnonzero(sweep.down.speed_rpm == rpm)[0])]


def test_unstable_parts_only_where_asked_and_bad_input(system, sweep):
    assert speed_sweep(system, np.linspace(2500, 9000, 30)).unstable == ()
    assert unstable_parts(system, speed_sweep(system, np.linspace(2500, 9000, 30), direction="up")) == ()
    orbit = steady_state(system, 5000.0)
    with pytest.raises(ValueError, match="direction must be"):
        arclength_branch(system, orbit, 0, speed_range=(2500, 9000))
    with pytest.raises(ValueError, match="max_points must be"):
        arclength_branch(system, orbit, 1, speed_range=(2500, 9000), max_points=0)


def test_a_corrector_step_through_zero_speed_is_taken_shorter(system):
    """At mesh damping 0.02 the trace from a fold near 1000 rpm turned so steeply that a Newton step of the
    corrector overshot to a negative speed (-76 rpm on 21 speeds from 1000 to 9000 rpm), and the sweep raised
    "speed_rpm must be > 0" from inside the continuation. The step is now refused and taken shorter: the sweep
    completes, and every unstable point lies within the range at a positive speed."""
    import dataclasses

    light = dataclasses.replace(system, mesh_damping_ratio=0.02)
    result = speed_sweep(light, np.linspace(1000, 9000, 21), unstable=True)
    traced = np.concatenate([speeds for speeds, _, _ in result.unstable]) if result.unstable else np.array([])
    assert np.all((traced >= 1000) & (traced <= 9000))
