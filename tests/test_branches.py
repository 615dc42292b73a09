"""Tests of the two-way sweep's branches against an independent integration (issue 24).

Issue 24: a sweep's envelope (the design dynamic factor) must be the largest
load over every stable motion, independent of the grid asked for.  On
nasa-baseline at mesh damping ratio 0.05 "the down branch holds there [near
2200 rpm] a stable solution of about 7.0", while the two-way sweep of main at
70419c0 reported 1.33 at 2125 rpm on the 125-speed grid of 500-16000 rpm
(the lower orbit alone).  benchmarks/bench_branches.py lists the branches of
all presets at damping ratios 0.02, 0.05 and 0.10.  Self-consistency tests:
the reference is gearlib.dynamics.reference_response (scipy solve_ivp on the
same equations, no matrix exponentials and no contact modes).
"""

import dataclasses
import warnings

import numpy as np
import pytest

from gearlib.case import load_case
from gearlib.dynamics import reference_response
from gearlib.study import speed_sweep


@pytest.fixture(scope="module")
def system():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return dataclasses.replace(load_case("nasa-baseline").gear_system(), mesh_damping_ratio=0.05)


def branches(sweep):
    """The down branch and the seeded ones of a two-way sweep."""
    return [sweep.down, *sweep.others]


def test_upper_orbit_near_2200_rpm_is_found_and_is_an_orbit_of_the_equations(system):
    """Issue 24: a down or seeded branch holds DF > 6 at 2200 rpm (the issue: "about 7.0"; measured 6.708),
    and solve_ivp started on that orbit stays on it: 5 mesh periods give the sweep's DF to 1e-6."""
    sweep = speed_sweep(system, np.linspace(1000.0, 4600.0, 37))  # 100 rpm apart
    found = [(b, int(np.flatnonzero(b.speed_rpm == 2200.0)[0])) for b in branches(sweep) if np.any(b.speed_rpm == 2200.0)]
    upper = [(b, k) for b, k in found if b.converged[k] and b.stable[k] and b.dynamic_factor[k] > 6.0]
    assert upper, [b.dynamic_factor[k] for b, k in found]
    branch, k = upper[0]
    assert sweep.dynamic_factor[list(sweep.speed_rpm).index(2200.0)] == pytest.approx(branch.dynamic_factor[k], rel=1e-12)  # the envelope takes it
    load = reference_response(system, 2200.0, periods=5, initial_state=branch.initial_state[k])
    assert load.max() / system.transmitted_load == pytest.approx(branch.dynamic_factor[k], rel=1e-6)


def test_envelope_at_2125_rpm_does_not_depend_on_the_grid(system):
    """Issue 24: on the 125-speed grid of 500-16000 rpm the envelope at 2125 rpm is the upper orbit (main at 70419c0
    reported 1.33 there, the lower orbit), the same as a sweep of 1000-4600 rpm 25 rpm apart gives."""
    wide = speed_sweep(system, np.linspace(500.0, 16000.0, 125))
    narrow = speed_sweep(system, np.linspace(1000.0, 4600.0, 145))
    i, j = int(np.flatnonzero(wide.speed_rpm == 2125.0)[0]), int(np.flatnonzero(narrow.speed_rpm == 2125.0)[0])
    assert wide.dynamic_factor[i] > 6.0
    assert wide.dynamic_factor[i] == pytest.approx(narrow.dynamic_factor[j], rel=1e-6)
