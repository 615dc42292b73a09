"""Tests of gearlib.dynamics.attractor: what the gears settle on where the period-1 orbit is unstable (issue 24, part 2).

The system is nasa-baseline (the report's §III.3 system: critical speeds 89.6, 179.1 and 8688 rpm) with the
synthetic tip relief of benchmarks/bench_pair_contact.py: each pair's separation rises linearly to 20 um over the
last 30 % of its path of contact.  Issue 24: from about 15250 to 16500 rpm it has no stable period-1 orbit (a
principal parametric instability of the mesh mode), the period-1 orbit's dynamic factor is about 1.6, and the gears,
integrated from rest, settle on a period-2 orbit with complete loss of contact and a peak dynamic factor of about
3.1-3.5.

The independent reference is scipy's solve_ivp integrating the same equations from the pair arrays
(gearlib.dynamics.reference_motion), which uses neither the period map nor its contact modes.
"""

import dataclasses
import json
import math
import time
import warnings

import numpy as np
import pytest

from gearlib import dynamics
from gearlib.case import load_case
from gearlib.dynamics import (ATTRACTOR_RECORDED_PERIODS, BifurcationDiagram, ConvergenceWarning, DynamicResponse, MeshStiffnessCurve,
                              attractor_response, bifurcation_diagram, bifurcation_type, loaded_pairs, periodic_orbit, reference_motion,
                              steady_state)
from gearlib.dynamics.propagation import Propagators, one_period_raw, recording_of
from gearlib.dynamics.system import state_scales
from conftest import load_benchmark

BAND_SPEED = 16000.0  # [rpm] inside issue 24's band (about 15250-16500 rpm)
OUTSIDE_BAND = (12000.0, 14000.0, 15000.0, 17000.0, 20000.0)  # [rpm] where the period-1 orbit is stable (issue 24)


bench = load_benchmark("bench_pair_contact")


@pytest.fixture(scope="module")
def relieved():
    """nasa-baseline with the benchmark's 20 um linear tip relief over the last 30 % of each pair's path."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # lambda < 1: the friction model outside its range (tested elsewhere)
        case = load_case("nasa-baseline")
        return bench.relieved(case.gear_system(), case.mesh_cycle())


def unstable_orbit(system, rpm):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        return steady_state(system, rpm)


@pytest.fixture(scope="module")
def band(relieved):
    """The period-1 orbit and the attractor at BAND_SPEED."""
    orbit = unstable_orbit(relieved, BAND_SPEED)
    return orbit, attractor_response(relieved, BAND_SPEED, orbit=orbit)


def period_peaks(system, response):
    """The largest interval-end load of each of the orbit's periods, from its state, by the period map. [N]"""
    m, n = response.substeps, system.mesh.intervals
    props = Propagators(system, system.mesh_period(response.speed_rpm) / (n * m))
    z, peaks = response.initial_state, []
    for _ in range(response.period_multiple):
        z, _, raw = one_period_raw(system, props, z, m, record=True, jacobian=False)
        peaks.append(recording_of(system, m, raw).end_pair_loads.sum(axis=0).max())
    return np.array(peaks)


# ---------------------------------------------------------------------------
# (a) An independent integration from rest settles on the reported period-2 orbit
# ---------------------------------------------------------------------------


def test_solve_ivp_from_rest_settles_on_the_reported_period_2_orbit(relieved):
    """Issue 24: a time integration from rest, independent of the period map, settles on the period-2 orbit's peaks
    within 1 %.

    "Rest" is the static state (the gears turning at speed under the static load, the default start of
    steady_state and reference_response).  From there the motion first closes in on the unstable period-1
    orbit and then leaves it at the rate of its critical Floquet multiplier (about -1.034 at 15700 rpm, the
    fastest in the band): measured with the period map, the two peaks are within 1 % of the orbit's after
    117 periods; solve_ivp runs 150 (9 s on the shared machine; its peaks were within 3e-5 of the orbit's).
    """
    rpm = 15700.0
    attractor = attractor_response(relieved, rpm)
    assert attractor.response_type == "period-2" and attractor.converged and attractor.stable and attractor.attracting
    motion = reference_motion(relieved, rpm, periods=150, recorded_periods=2, rtol=1e-8)
    load = relieved.transmitted_load
    # the two periods differ: it is the period-2 motion, not the unstable period-1 orbit (dynamic factor about 1.6)
    reference_peaks = np.sort(motion.dynamic_load.max(axis=1))
    assert reference_peaks[1] > 1.3 * reference_peaks[0]
    assert np.allclose(reference_peaks, np.sort(period_peaks(relieved, attractor)), rtol=0.01)
    assert reference_peaks[1] / load == pytest.approx(attractor.dynamic_factor, rel=0.01)
    # the envelope over the two periods, position by position (1 % of the static load)
    assert np.max(np.abs(motion.dynamic_load.max(axis=0) - attractor.dynamic_load)) < 0.01 * load
    assert attractor.dynamic_factor > 1.5 * unstable_orbit(relieved, rpm).dynamic_factor


# ---------------------------------------------------------------------------
# (b) Outside the band nothing changes
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("rpm", OUTSIDE_BAND)
def test_outside_the_band_the_period_1_orbit_is_returned_unchanged(relieved, rpm):
    orbit = steady_state(relieved, rpm)
    assert orbit.periodic and orbit.response_type == "period-1" and orbit.attracting
    assert attractor_response(relieved, rpm, orbit=orbit) is orbit
    solved_here = attractor_response(relieved, rpm)
    assert solved_here.response_type == "period-1" and solved_here.period_multiple == 1
    assert solved_here.dynamic_factor == pytest.approx(orbit.dynamic_factor, rel=1e-9, abs=0)
    assert np.allclose(solved_here.dynamic_load, orbit.dynamic_load, rtol=1e-9, atol=0)
    assert np.allclose(solved_here.load_samples, orbit.load_samples, rtol=1e-9, atol=1e-9 * relieved.transmitted_load)


# ---------------------------------------------------------------------------
# (c) A period-k orbit is a fixed point of k period maps and not of one
# ---------------------------------------------------------------------------


def test_period_2_orbit_is_a_fixed_point_of_two_period_maps_and_not_of_one(relieved, band):
    orbit, attractor = band
    assert not orbit.stable and orbit.converged
    assert attractor.response_type == "period-2" and attractor.period_multiple == 2
    assert attractor.converged and attractor.stable and attractor.attracting
    assert attractor.largest_multiplier < 1.0 + dynamics.STABILITY_TOLERANCE
    assert attractor.bifurcation == "period doubling"  # through -1: the principal parametric resonance of the mesh mode
    m, n = attractor.substeps, relieved.mesh.intervals
    props = Propagators(relieved, relieved.mesh_period(BAND_SPEED) / (n * m))
    scale = state_scales(relieved, BAND_SPEED)
    z0 = attractor.initial_state
    z1, _, _ = one_period_raw(relieved, props, z0, m, jacobian=False)
    z2, _, _ = one_period_raw(relieved, props, z1, m, jacobian=False)
    assert np.max(np.abs(z2[:6] - z0[:6]) / scale) < 1e-7  # periodic after two periods, to the solver's accepted residual
    assert np.max(np.abs(z1[:6] - z0[:6]) / scale) > 0.1  # and far from it after one
    # the same by solve_ivp, independent of the period map
    one = reference_motion(relieved, BAND_SPEED, periods=1, initial_state=z0, rtol=1e-10).final_state
    two = reference_motion(relieved, BAND_SPEED, periods=1, initial_state=one, rtol=1e-10).final_state
    assert np.max(np.abs(two[:6] - z0[:6]) / scale) < 1e-6
    assert np.max(np.abs(one[:6] - z0[:6]) / scale) > 0.1
    # the fields cover both periods
    assert attractor.time.size == attractor.load_samples.size == attractor.deflection_samples.size == 2 * n * m
    assert attractor.dynamic_load.shape == (n,) and attractor.pair_load.shape == (relieved.mesh.pairs, n)
    assert attractor.dynamic_factor == pytest.approx(attractor.dynamic_load.max() / relieved.transmitted_load, rel=1e-15)
    assert attractor.separated  # issue 24: complete loss of contact on the period-2 orbit


def test_issue_24_numbers_across_the_band(relieved):
    """Issue 24: unstable period-1 orbits of dynamic factor about 1.6 from about 15250 to 16500 rpm, and
    period-2 attractors of peak dynamic factor about 3.1-3.5 (self-regression of the measured values)."""
    for rpm in (15300.0, 15500.0, 16000.0, 16500.0):
        orbit = unstable_orbit(relieved, rpm)
        attractor = attractor_response(relieved, rpm, orbit=orbit)
        assert orbit.converged and not orbit.stable and orbit.dynamic_factor == pytest.approx(1.6, abs=0.05)
        assert attractor.response_type == "period-2" and attractor.periodic
        assert 3.1 <= attractor.dynamic_factor <= 3.6


def test_a_start_on_the_unstable_orbit_steps_off_it_along_its_critical_vector(relieved, band):
    orbit, attractor = band
    from_orbit = attractor_response(relieved, BAND_SPEED, orbit=orbit, initial_state=orbit.initial_state)
    assert from_orbit.response_type == "period-2"
    assert from_orbit.dynamic_factor == pytest.approx(attractor.dynamic_factor, rel=1e-6)


def test_without_period_2_the_recorded_envelope_is_not_periodic(relieved, band):
    """With only k = 1 allowed, no stable orbit is found: the envelope of the recorded stretch, which the motion
    (settled on the period-2 orbit) fills to the period-2 orbit's loads."""
    orbit, attractor = band
    recorded = attractor_response(relieved, BAND_SPEED, orbit=orbit, max_period_multiple=1)
    assert recorded.response_type == "not periodic" and not recorded.converged and recorded.attracting
    assert recorded.period_multiple == ATTRACTOR_RECORDED_PERIODS
    assert recorded.time.size == ATTRACTOR_RECORDED_PERIODS * relieved.mesh.intervals * recorded.substeps
    assert recorded.dynamic_factor == pytest.approx(attractor.dynamic_factor, rel=1e-4)
    assert recorded.bifurcation == "period doubling" and recorded.largest_multiplier is None
    assert "not periodic" in recorded.motion_summary()


def test_a_band_speed_costs_tens_of_milliseconds(relieved):
    """The brief's aim: at most tens of ms a band speed (measured 4-17 ms at 15200-16600 rpm); a loose bound
    for a shared two-core machine."""
    orbit = unstable_orbit(relieved, 15500.0)
    attractor_response(relieved, 15500.0, orbit=orbit)  # warm
    start = time.perf_counter()
    attractor_response(relieved, 15500.0, orbit=orbit)
    assert time.perf_counter() - start < 0.5


def test_load_scaling_gives_the_same_attractor(relieved, band):
    """The equations are homogeneous in the load, the backlash and the separations: a load far outside
    LOAD_SCALING_RANGE is solved scaled, and gives the same dynamic factor."""
    _, attractor = band
    factor = 2.0**33
    mesh = relieved.mesh
    huge = dataclasses.replace(relieved, transmitted_load=relieved.transmitted_load * factor, backlash=relieved.backlash * factor,
                               mesh=MeshStiffnessCurve(mesh.stiffness, mesh.pair_stiffness, mesh.pair_separation * factor))
    assert huge.transmitted_load > dynamics.LOAD_SCALING_RANGE[1]
    scaled = attractor_response(huge, BAND_SPEED)
    assert scaled.response_type == "period-2"
    assert scaled.dynamic_factor == pytest.approx(attractor.dynamic_factor, rel=1e-6)
    assert scaled.initial_state[1] == pytest.approx(attractor.initial_state[1] * factor, rel=1e-6)


def test_periodic_orbit_follows_the_period_2_branch_below_the_band(relieved):
    """Run down from the band, the motion stays on the period-2 orbit below it, where the period-1 orbit is stable
    too: periodic_orbit solves it from the run's end state, and it is stable."""
    run = bifurcation_diagram(relieved, np.array([16000.0, 15500.0, 15000.0, 14500.0]), transient_periods=1000, recorded_periods=4)
    below = periodic_orbit(relieved, 14500.0, initial_state=run.end_state[-1])
    assert below.response_type == "period-2" and below.periodic
    assert steady_state(relieved, 14500.0).periodic  # coexisting with a stable period-1 orbit
    assert below.dynamic_factor > 2 * steady_state(relieved, 14500.0).dynamic_factor
    on_period_1 = periodic_orbit(relieved, 14500.0, period_multiple=2)  # from the static state: the period-1 orbit
    assert on_period_1.response_type == "period-1" and on_period_1.period_multiple == 1
    assert on_period_1.dynamic_factor == pytest.approx(steady_state(relieved, 14500.0).dynamic_factor, rel=1e-7)


def test_contact_events_give_the_same_period_2_orbit(relieved, band):
    """solve_ivp stopped and restarted at every contact switch (contact_events) and without: the same two periods
    from the orbit's state, both on the period map's orbit (1e-6 of the static load)."""
    _, attractor = band
    load = relieved.transmitted_load
    with_events = reference_motion(relieved, BAND_SPEED, periods=2, recorded_periods=2, initial_state=attractor.initial_state,
                                   contact_events=True)
    without = reference_motion(relieved, BAND_SPEED, periods=2, recorded_periods=2, initial_state=attractor.initial_state)
    assert np.max(np.abs(with_events.dynamic_load - without.dynamic_load)) < 1e-6 * load
    assert np.max(np.abs(with_events.dynamic_load.max(axis=0) - attractor.dynamic_load)) < 1e-6 * load


# ---------------------------------------------------------------------------
# (d) The bifurcation diagram: one branch outside the band, two inside
# ---------------------------------------------------------------------------


def test_bifurcation_diagram_has_one_value_outside_the_band_and_two_inside(relieved, band):
    speeds = np.array([14000.0, 14500.0, 15000.0, 15500.0, 15750.0, 16000.0, 16250.0, 17000.0, 17500.0])
    inside = (speeds > 15250.0) & (speeds < 16500.0)  # issue 24's band
    diagram = bifurcation_diagram(relieved, speeds, transient_periods=1000, recorded_periods=8)
    assert isinstance(diagram, BifurcationDiagram) and diagram.load.shape == (speeds.size, 8)
    assert np.array_equal(diagram.distinct_values(), np.where(inside, 2, 1))
    # at the band speed the run-up reaches the period-2 orbit: its loads at phase 0 of its two periods
    _, attractor = band
    nm = relieved.mesh.intervals * attractor.substeps
    k = int(np.flatnonzero(speeds == BAND_SPEED)[0])
    orbit_values = np.sort(attractor.load_samples[[0, nm]])
    assert np.allclose([diagram.load[k].min(), diagram.load[k].max()], orbit_values, atol=1e-3 * relieved.transmitted_load)
    frame = diagram.to_frame()
    assert list(frame.columns) == ["speed_rpm", "period", "load_N", "load_ratio"] and len(frame) == speeds.size * 8
    assert diagram.end_state.shape == (speeds.size, 7)


# ---------------------------------------------------------------------------
# Bifurcation types, response fields and JSON
# ---------------------------------------------------------------------------


def test_bifurcation_types():
    assert bifurcation_type(1.02) == "fold"
    assert bifurcation_type(-1.02) == "period doubling"
    assert bifurcation_type(complex(0.9, 0.5)) == "torus"
    assert bifurcation_type(complex(-1.01, 0.0)) == "period doubling"


def test_period_1_responses_keep_their_defaults(relieved):
    orbit = steady_state(relieved, 12000.0)
    assert (orbit.response_type, orbit.period_multiple, orbit.largest_multiplier, orbit.bifurcation) == ("period-1", 1, None, None)
    assert orbit.attracting
    unstable = unstable_orbit(relieved, BAND_SPEED)
    assert not unstable.attracting and unstable.response_type == "period-1"


def test_json_and_the_summary_line_say_what_the_motion_is(band):
    orbit, attractor = band
    data = json.loads(json.dumps(attractor.to_dict(), allow_nan=False))
    assert data["response_type"] == "period-2" and data["period_multiple"] == 2
    assert data["bifurcation"] == "period doubling"
    assert data["dynamic_factor"] == attractor.dynamic_factor
    assert 0 < data["largest_floquet_multiplier"] < 1
    line = attractor.motion_summary()
    assert "\n" not in line and "period-2" in line and f"{attractor.dynamic_factor:.4g}" in line
    assert json.loads(json.dumps(orbit.to_dict(), allow_nan=False))["response_type"] == "period-1"
    assert "UNSTABLE" in orbit.motion_summary()


def test_loaded_pairs_shorten_double_contact_under_relief(relieved):
    """With the relief the leaving pair lets go before D under the static load: fewer intervals with two loaded
    pairs than in mesh, and a softer mean loaded stiffness (so a lower mesh-mode critical speed than 8688 rpm)."""
    loaded = loaded_pairs(relieved)
    in_mesh = relieved.mesh.contact_stiffness > 0
    assert np.all(loaded <= in_mesh) and loaded.any(axis=0).all()
    assert (loaded.sum(axis=0) == 2).sum() < (in_mesh.sum(axis=0) == 2).sum()
    stiffness = np.where(loaded, relieved.mesh.contact_stiffness, 0.0).sum(axis=0)
    assert relieved.modal(stiffness.mean()).critical_speeds[-1] < relieved.modal().critical_speeds[-1]
    assert relieved.modal().critical_speeds[-1] == pytest.approx(8688, abs=1)  # report §III.3


# ---------------------------------------------------------------------------
# (e) Bad input
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("kwargs, message", [
    ({"max_period_multiple": 0}, "max_period_multiple must be a whole number from 1 to 8"),
    ({"max_period_multiple": 9}, "max_period_multiple must be a whole number from 1 to 8"),
    ({"max_period_multiple": 2.0}, "max_period_multiple must be a whole number"),
    ({"max_period_multiple": True}, "max_period_multiple must be a whole number"),
    ({"initial_state": np.zeros(6)}, "initial_state must be 7 finite values"),
    ({"initial_state": np.full(7, np.nan)}, "initial_state must be 7 finite values"),
    ({"tolerances": 1e-9}, "solver_options must be options of steady_state"),
])
def test_attractor_response_bad_arguments(relieved, kwargs, message):
    with pytest.raises(ValueError, match=message):
        attractor_response(relieved, BAND_SPEED, **kwargs)


@pytest.mark.parametrize("speed", [0.0, -100.0, math.nan, math.inf, "16000"])
def test_attractor_response_bad_speed(relieved, speed):
    with pytest.raises(ValueError, match="speed_rpm must be a finite number > 0"):
        attractor_response(relieved, speed)


def test_attractor_response_bad_orbit(relieved, band):
    orbit, attractor = band
    with pytest.raises(ValueError, match="orbit must be the orbit at speed_rpm 15000; got one at 16000 rpm"):
        attractor_response(relieved, 15000.0, orbit=orbit)
    with pytest.raises(ValueError, match="orbit must be a period-1 orbit"):
        attractor_response(relieved, BAND_SPEED, orbit=attractor)
    with pytest.raises(ValueError, match="orbit must be a DynamicResponse"):
        attractor_response(relieved, BAND_SPEED, orbit=orbit.initial_state)
    with pytest.raises(ValueError, match="orbit must have the substeps asked for"):
        attractor_response(relieved, BAND_SPEED, orbit=orbit, substeps=orbit.substeps + 1)


@pytest.mark.parametrize("speeds, kwargs, message", [
    ([], {}, "speeds_rpm must be a 1-D sequence of at least one finite speed > 0 rpm"),
    ([16000.0, -1.0], {}, "speeds_rpm must be a 1-D sequence"),
    ([[16000.0]], {}, "speeds_rpm must be a 1-D sequence"),
    ([16000.0], {"transient_periods": -1}, "transient_periods must be a whole number >= 0"),
    ([16000.0], {"recorded_periods": 0}, "recorded_periods must be a whole number >= 1"),
    ([16000.0], {"recorded_periods": 2.5}, "recorded_periods must be a whole number >= 1"),
    ([16000.0], {"phase": 1.0}, "phase must be a fraction of the mesh period, 0 <= phase < 1"),
    ([16000.0], {"phase": -0.1}, "phase must be a fraction"),
    ([16000.0], {"initial_state": [1.0, 2.0]}, "initial_state must be 7 finite values"),
])
def test_bifurcation_diagram_bad_arguments(relieved, speeds, kwargs, message):
    with pytest.raises(ValueError, match=message):
        bifurcation_diagram(relieved, speeds, **kwargs)


def test_bifurcation_diagram_work_cap(relieved, monkeypatch):
    monkeypatch.setattr(dynamics, "MAX_SUBSTEP_EVALUATIONS", 10_000)
    with pytest.raises(ValueError, match="MAX_SUBSTEP_EVALUATIONS"):
        bifurcation_diagram(relieved, [16000.0], transient_periods=1000, recorded_periods=1)


def test_attractor_search_work_cap(relieved, monkeypatch):
    orbit = unstable_orbit(relieved, BAND_SPEED)
    monkeypatch.setattr(dynamics, "MAX_SUBSTEP_EVALUATIONS", 5_000)
    with pytest.raises(ValueError, match="attractor search gave up after .*gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS"):
        attractor_response(relieved, BAND_SPEED, orbit=orbit)


@pytest.mark.parametrize("value", [0.0, math.nan, math.inf, complex(math.nan, 0.0)])
def test_bifurcation_type_bad_multiplier(value):
    with pytest.raises(ValueError, match="multiplier must be a finite, non-zero Floquet multiplier"):
        bifurcation_type(value)


@pytest.mark.parametrize("kwargs, message", [
    ({"period_multiple": 0}, "period_multiple must be a whole number from 1 to 8"),
    ({"settling_periods": -1}, "settling_periods must be a whole number from 0 to 2000"),
    ({"tolerance": 0.0}, "tolerance must be finite and > 0"),
    ({"substeps": 0}, "substeps must be a whole number from 1 to 2000"),
])
def test_periodic_orbit_bad_arguments(relieved, kwargs, message):
    with pytest.raises(ValueError, match=message):
        periodic_orbit(relieved, BAND_SPEED, **kwargs)


def test_reference_motion_and_distinct_values_bad_arguments(relieved):
    with pytest.raises(ValueError, match=r"recorded_periods must be a whole number from 1 to periods \(2\); got 3"):
        reference_motion(relieved, BAND_SPEED, periods=2, recorded_periods=3)
    diagram = BifurcationDiagram(np.array([1.0]), np.zeros((1, 2)), 1.0, 0.0, 0)
    with pytest.raises(ValueError, match="relative_tolerance must be finite and > 0"):
        diagram.distinct_values(0.0)
    assert isinstance(DynamicResponse.attracting, property)


# ---------------------------------------------------------------------------
# Just past a period doubling, and the figure
# ---------------------------------------------------------------------------


def test_just_past_a_period_doubling_the_reported_orbit_is_where_the_iteration_ends():
    """nasa-baseline with a 30 um pinion tip relief (gearlib.quiet.TipRelief) from 70 % of the path at 15800 rpm:
    the period-1 orbit's critical multiplier is only just below -1 (self-regression: -1.0002), the motion from
    the static state leaves it slowly, and Newton's method on the two-period map from where the iteration is
    converges back on the period-1 orbit; attractor_response tries again further out along the departure and
    reports the period-2 orbit the plain iteration reaches only after some 20000 periods."""
    from gearlib.dynamics.attractor import _advance
    from gearlib.dynamics.system import static_state
    from gearlib.quiet import TipRelief

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        case = load_case("nasa-baseline")
        roll = case.pair.roll_angles
        relief = TipRelief(30e-6, start_roll_angle=roll["A"] + 0.7 * (roll["D"] - roll["A"])).modification(case.pair)
        system = dataclasses.replace(case, pinion_modification=relief, gear_modification=None).gear_system()
    rpm = 15800.0
    attractor = attractor_response(system, rpm)
    assert attractor.response_type == "period-2" and attractor.periodic and attractor.bifurcation == "period doubling"
    m, n = attractor.substeps, system.mesh.intervals
    props = Propagators(system, system.mesh_period(rpm) / (n * m), budget=1e9)
    starts, loads = _advance(system, props, static_state(system), m, 20000)
    assert np.allclose(np.sort(loads[-2:]), np.sort(attractor.load_samples[[0, n * m]]), rtol=1e-4)


def test_bifurcation_figure(relieved):
    from matplotlib.text import Text

    import gearlib.figures as gf

    speeds = np.array([15000.0, 16000.0, 17000.0])
    up = bifurcation_diagram(relieved, speeds, transient_periods=50, recorded_periods=4)
    down = bifurcation_diagram(relieved, speeds[::-1], transient_periods=50, recorded_periods=4)
    figure = gf.plot_bifurcation_diagram(up, down, unstable_band=(15250.0, 16500.0))
    figure.canvas.draw()
    texts = [t for t in figure.findobj(Text) if t.get_visible() and t.get_text().strip()]
    assert min(t.get_fontsize() for t in texts) >= gf.FONT_SMALL  # issue 15: no text below FONT_SMALL
    labels = {t.get_text() for t in texts}
    assert {"run-up", "run-down", "no stable period-1 orbit", "pinion speed [rpm]"} <= labels
    assert any("W/Ws" in text for text in labels)
    with pytest.raises(ValueError, match="labels must give one label per diagram"):
        gf.plot_bifurcation_diagram(up, down, labels=["only one"])
    import matplotlib.pyplot as plt
    plt.close("all")


def test_a_recorded_motion_that_keeps_growing_is_no_attractor():
    """Issue 24 asks for the envelope of an attractor where no orbit is stable; a rattle across the backlash that
    grows without limit (nasa-gear-noise-rig at mesh damping 0.05 near 23000 rpm reached dynamic factors of 1e5
    and 1e26 over its record) has none: its record is "unbounded", not attracting."""
    from gearlib.dynamics.attractor import _growing
    from gearlib.dynamics.response import UNBOUNDED

    rng = np.random.default_rng(1)
    bounded = 1.0 + 0.05 * rng.random(100)  # a chaotic swing: the same maximum, sampled
    assert not _growing(bounded)
    assert _growing(1.0 + 0.003 * np.arange(100))  # slow and steady: 1e5 -> 1.08e5 static deflections over 100 periods
    assert _growing(np.exp(0.03 * np.arange(100)))  # fast
    assert not _growing(np.concatenate([np.ones(50), 0.5 * np.ones(50)]))  # settling down
    response = dataclasses.replace(steady_state(load_case("nasa-baseline").gear_system(), 5000.0), response_type=UNBOUNDED, converged=False,
                          stable=False)
    assert not response.attracting and "unbounded" in response.motion_summary()


def test_a_sweep_takes_a_search_stopped_at_its_work_cap_for_a_motion_that_has_not_settled(relieved, monkeypatch):
    """Issue 25: a nearly undamped mesh settles slowly, if at all; the attractor search then stopped at its work cap
    and the whole run failed, advising gearlib.dynamics constants no case key sets.  A sweep (study.branches.attractor_of) now
    takes it for what it is: response_type "not settled", no attractor, its numbers the unstable orbit's."""
    from gearlib.study.branches import attractor_of

    orbit = unstable_orbit(relieved, BAND_SPEED)
    monkeypatch.setattr(dynamics, "MAX_SUBSTEP_EVALUATIONS", 5_000)
    response = attractor_of(relieved, orbit, None, {})
    assert response.response_type == "not settled" and not response.attracting and not response.periodic
    assert response.dynamic_factor == orbit.dynamic_factor and response.period_multiple >= 1
    assert response.motion_summary().startswith("not settled: no attractor found in")
