"""Tests of gearlib.dynamics (report §III.1): the steady state against a brute-force
reference, the report's iteration, limits with closed forms, and bad inputs."""

import dataclasses
import re
import time
import warnings

import numpy as np
import pytest

from gearlib.case import load_case, preset_pair
from gearlib.dynamics import (
    ConvergenceWarning,
    GearSystem,
    MeshStiffnessCurve,
    mesh_damping,
    reference_response,
    shaft_damping,
    steady_state,
)
from gearlib.mesh import mesh_cycle
from gearlib.study import speed_sweep

LBF, INCH = 4.4482216152605, 0.0254
LB_IN_S2 = LBF * INCH


@pytest.fixture(scope="module")
def system():
    """The nasa-baseline-computed case: report §III.3 inertias, shafts and damping, gearlib's computed
    stiffness, friction.  These tests are about gearlib's solver, and their pinned values (substeps,
    caps, the speeds below, at and above the main resonance) are this system's; the report's stiffness
    (preset nasa-baseline) is tested in tests/test_presets.py."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # lambda < 1: Benedict-Kelley outside its range (tested elsewhere)
        return load_case("nasa-baseline-computed").gear_system()


def simple_system(curve=None, **kw):
    pair = preset_pair()
    rb = pair.pinion.base_radius
    args = dict(
        pinion_base_radius=rb, gear_base_radius=rb, pinion_teeth=36,
        motor_inertia=0.08841 * LB_IN_S2, pinion_inertia=0.02947 * LB_IN_S2,
        gear_inertia=0.02947 * LB_IN_S2, load_inertia=0.08841 * LB_IN_S2,
        input_shaft_stiffness=1139.0, output_shaft_stiffness=1139.0,
        mesh=curve or MeshStiffnessCurve.rectangular(5.6e8, 3.1e8, 0.5), transmitted_load=4448.2,
    )
    return GearSystem(**(args | kw))


@pytest.mark.parametrize("rpm", [3000.0, 7600.0, 12000.0])  # below, at (separating) and above the main resonance
def test_agrees_with_solve_ivp_reference(system, rpm):
    """The orbit is a periodic solution of the same equations: solve_ivp (DOP853, rtol 1e-10, evaluating the
    right-hand side directly) started on it comes back to it after 3 mesh periods, to 1e-6."""
    fast = steady_state(system, rpm)
    slow = reference_response(system, rpm, periods=3, initial_state=fast.initial_state)
    assert fast.converged and fast.stable
    assert fast.dynamic_factor == pytest.approx(slow.max() / system.transmitted_load, rel=1e-6)
    np.testing.assert_allclose(fast.dynamic_load, slow, atol=1e-6 * system.transmitted_load)
    if not fast.separated:
        assert fast.residual < 1e-8


def test_the_static_state_leads_to_the_same_orbit(system):
    """From rest at the static state, 25 mesh periods of solve_ivp reach the separating orbit steady_state
    finds at 7600 rpm (above the band of coexisting solutions, so the orbit is the only one); 0.5 %:
    the lightly damped shaft modes have not quite died out after 25 periods.  (rtol 1e-8, not the default
    1e-10: the two give the same dynamic factor to 1e-8, 2000 times inside the 0.5 %, in half the time.)"""
    fast = steady_state(system, 7600.0)
    assert fast.separated
    slow = reference_response(system, 7600.0, periods=25, rtol=1e-8)
    assert fast.dynamic_factor == pytest.approx(slow.max() / system.transmitted_load, rel=0.005)
    np.testing.assert_allclose(fast.dynamic_load, slow, atol=0.005 * system.transmitted_load)


@pytest.mark.parametrize("rpm", [500.0, 20000.0])
def test_time_step_independence(system, rpm):
    default = steady_state(system, rpm)
    finer = steady_state(system, rpm, substeps=2 * default.substeps)
    assert finer.dynamic_factor == pytest.approx(default.dynamic_factor, rel=0.002)


def test_report_iteration_agrees_with_shooting():
    """Linear case (no separation): the report's averaging iteration (III.2, 0.1 %) and the one linear solve."""
    s = simple_system()
    shoot = steady_state(s, 3000.0)
    report = steady_state(s, 3000.0, method="report")
    assert not shoot.separated and shoot.iterations == 1
    assert report.converged and report.iterations > 1
    assert report.dynamic_factor == pytest.approx(shoot.dynamic_factor, rel=0.005)


def test_static_limit_is_static_load_sharing():
    """At very low speed the dynamic load is the static load, shared as gearlib.mesh shares it."""
    pair = preset_pair()
    load = 4448.2
    s = GearSystem.from_pair(pair, load, motor_inertia=0.08841 * LB_IN_S2, load_inertia=0.08841 * LB_IN_S2,
                             input_shaft_stiffness=1139.0, output_shaft_stiffness=1139.0)
    r = steady_state(s, 5.0)
    np.testing.assert_allclose(r.dynamic_load, load, rtol=0.01)
    static = mesh_cycle(pair, load)
    n = static.position.size
    np.testing.assert_allclose(r.tooth_load[:n], static.load[0], atol=0.01 * load)


def test_constant_stiffness_has_no_dynamic_increment():
    """No parametric excitation and a constant torque: the mesh load is the static load at every speed."""
    s = simple_system(MeshStiffnessCurve.constant(4.8e8))
    for rpm in (500.0, 5000.0, 20000.0):
        r = steady_state(s, rpm)
        assert r.dynamic_factor == pytest.approx(1.0, abs=1e-9)


def test_separation_and_back_side_contact():
    s = simple_system(backlash=1e-7, mesh_damping_ratio=0.02)
    speeds = np.linspace(6000, 10000, 9)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        responses = [steady_state(s, rpm) for rpm in speeds]
    assert any(r.separated for r in responses)
    assert any(r.back_side_contact for r in responses)
    for r in responses:
        if r.separated:
            assert r.separation.any()
            assert r.load_samples.min() <= 0.0


def test_unstable_parametric_resonance_is_reported():
    """Undamped, strong rectangular stiffness variation, mesh frequency twice the natural one: unstable."""
    s = simple_system(MeshStiffnessCurve.rectangular(8e8, 2e8, 0.5), mesh_damping_ratio=0.0, shaft_damping_ratio=0.0)
    f_mesh = 2 * s.modal().natural_frequencies[-1]
    rpm = 60 * f_mesh / 36
    with pytest.warns(ConvergenceWarning, match="not periodic"):
        r = steady_state(s, rpm)
    assert not r.periodic


def test_damping_formulas():
    # Eq. III.11: C = 2 * 0.005 * sqrt(1139 / (1/0.0100 + 1/0.0033)) = 0.01 * sqrt(1139 / 403.03) = 0.0168113
    assert shaft_damping(0.005, 1139.0, 0.0100, 0.0033) == pytest.approx(0.01 * np.sqrt(1139.0 / (100 + 1 / 0.0033)), rel=1e-12)
    # Eq. III.13 re-derived: equal gears J = 0.00333, Rb = 0.0537: m_e = J / (2 Rb^2) = 0.57735 kg;
    # C = 2 * 0.1 * sqrt(4.8e8 * 0.57735) = 2 * 0.1 * 16647.3 = 3329.5 N s/m
    j, rb = 0.00333, 0.0537
    expected = 0.2 * np.sqrt(4.8e8 * j / (2 * rb**2))
    assert mesh_damping(0.1, 4.8e8, j, j, rb, rb) == pytest.approx(expected, rel=1e-12)


def test_json_response_and_modal():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        data = load_case("nasa-baseline").to_dict()
    resp, modal = data["response"], data["modal"]
    assert resp["static_load_N"] == pytest.approx(1000 * LBF)
    assert len(resp["dynamic_load_N"]) == len(resp["roll_angle_deg"]) == data["stiffness"]["positions"]
    assert len(resp["tooth_load_N"]) == len(resp["tooth_roll_angle_deg"])
    assert resp["tooth_roll_angle_deg"][0] == pytest.approx(data["geometry"]["roll_angle_deg"]["A"])
    assert resp["tooth_roll_angle_deg"][-1] <= data["geometry"]["roll_angle_deg"]["D"] + 1e-9
    assert isinstance(resp["separation"], bool)
    assert len(modal["natural_frequencies_Hz"]) == len(modal["critical_speeds_rpm"]) == 3
    assert modal["critical_speeds_rpm"][0] == pytest.approx(89.6, abs=0.05)  # shafts and inertias dominate


def test_bad_inputs():
    with pytest.raises(ValueError, match="motor inertia must be > 0"):
        simple_system(motor_inertia=0.0)
    with pytest.raises(ValueError, match="load inertia must be > 0"):
        simple_system(load_inertia=-1.0)
    with pytest.raises(ValueError, match="mesh_damping_ratio must be within \\[0, 1\\); got 1.2"):
        simple_system(mesh_damping_ratio=1.2)
    with pytest.raises(ValueError, match="shaft_damping_ratio"):
        simple_system(shaft_damping_ratio=-0.1)
    with pytest.raises(ValueError, match="speed_rpm must be > 0; got 0"):
        steady_state(simple_system(), 0.0)
    with pytest.raises(ValueError, match="mesh stiffness must be > 0 everywhere"):
        MeshStiffnessCurve(np.array([1e8, 0.0, 1e8, 1e8]))
    with pytest.raises(ValueError, match="at least 4 values"):
        MeshStiffnessCurve(np.array([1e8, 2e8]))
    with pytest.raises(ValueError, match=r"friction factors must each have shape \(121,\) \(per unit mesh load\) or \(1, 121\) \(per unit load of each pair\); got \(50,\)"):
        simple_system(friction=(np.zeros(50), np.zeros(50)))
    with pytest.raises(ValueError, match="method must be one of"):
        steady_state(simple_system(), 1000.0, method="euler")


def test_newton_step_survives_a_singular_period_map():
    """With a Floquet multiplier of exactly 1 (no damping, teeth apart all period) J - I is singular;
    the step is then the minimum-norm least-squares one, not a LinAlgError."""
    from gearlib.dynamics.periodic import solve_or_least_squares

    a = np.diag([1.0, 2.0, 0.0])
    np.testing.assert_allclose(solve_or_least_squares(a, np.array([1.0, 4.0, 0.0])), [1.0, 2.0, 0.0])
    np.testing.assert_allclose(solve_or_least_squares(np.eye(3) * 2, np.ones(3)), 0.5 * np.ones(3))


# ---------------------------------------------------------------------------
# Extreme inputs (issue 12, "Hangs"): a clear ValueError within seconds, or the physical limit
# ---------------------------------------------------------------------------

INERTIAS = ("motor_inertia", "pinion_inertia", "gear_inertia", "load_inertia")
QUICK = 5.0  # [s] an error must come at once: the caps are checked before any time stepping (about 1 ms)
SOLVE = 30.0  # [s] a solve at 1000 rpm takes 0.02 s, 2 s when OpenBLAS threads compete for busy cores; before, hours


def raises_quickly(call, match, limit=QUICK):
    """``call()`` raises a ValueError matching ``match`` within ``limit`` seconds; returns its text."""
    start = time.perf_counter()
    with pytest.raises(ValueError, match=match) as info:
        call()
    elapsed = time.perf_counter() - start
    assert elapsed < limit, f"took {elapsed:.1f} s to raise: {info.value}"
    return str(info.value)


def solves_quickly(system, rpm, limit=SOLVE):
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("error", ConvergenceWarning)
        r = steady_state(system, rpm)
    elapsed = time.perf_counter() - start
    assert elapsed < limit, f"took {elapsed:.1f} s"
    for values in (r.dynamic_load, r.load_samples, r.deflection_samples, r.initial_state, [r.dynamic_factor, r.peak_factor, r.residual]):
        assert np.all(np.isfinite(values))
    assert r.converged and r.stable
    return r


@pytest.mark.parametrize("name", INERTIAS)
def test_tiny_inertia_raises_at_once(system, name):
    """1e-300 kg m^2 puts a mode near 1e151 Hz: 1e147 substeps per interval, which used to run for hours."""
    tiny = dataclasses.replace(system, **{name: 1e-300})
    rule = r"at 1000 rpm the highest natural frequency .* Hz .* would need .* substeps per interval .*at most 2000"
    text = raises_quickly(lambda: steady_state(tiny, 1000.0), rule)
    assert f"{name.replace('_', ' ')} 1e-300 kg m^2" in text  # names the parameter responsible
    assert "check the inertias and stiffnesses" in text
    raises_quickly(lambda: speed_sweep(tiny, [1000.0, 2000.0], label="tiny"), "^tiny: at 1000 rpm the highest natural frequency")
    raises_quickly(lambda: reference_response(tiny, 1000.0), "substeps per interval")


@pytest.mark.parametrize("name", INERTIAS)
def test_huge_inertia_is_the_rigid_limit(system, name):
    """1e300 kg m^2 holds that shaft end still: the response is the limit of a large inertia, not an error."""
    huge = solves_quickly(dataclasses.replace(system, **{name: 1e300}), 1000.0)
    large = steady_state(dataclasses.replace(system, **{name: getattr(system, name) * 1e8}), 1000.0)
    assert huge.dynamic_factor == pytest.approx(large.dynamic_factor, rel=1e-6)


def test_speed_extremes(system):
    text = raises_quickly(lambda: steady_state(system, 1e-300), r"at 1e-300 rpm the highest natural frequency .* over a mesh period of 1.67e\+300 s")
    assert re.search(r"would need 1.\d+e\+303 substeps per interval .*at most 2000.* or run at 0.\d+ rpm or faster", text), text
    raises_quickly(lambda: steady_state(system, 5e-324), "finite mesh period")
    # Far above the highest critical speed the response is the fast limit: the mean deflection against the stepped stiffness.
    fast = solves_quickly(system, 1e300)
    assert fast.dynamic_factor == pytest.approx(steady_state(system, 1e10).dynamic_factor, rel=1e-6)
    assert fast.substeps == 1


@pytest.mark.parametrize("name", ["input_shaft_stiffness", "output_shaft_stiffness"])
def test_shaft_stiffness_extremes(system, name):
    stiff = dataclasses.replace(system, **{name: 1e20})
    text = raises_quickly(lambda: steady_state(stiff, 1000.0), r"highest natural frequency 3.\d+e\+10 Hz .* would need 8.\d+e\+06 substeps per interval")
    assert f"{name.replace('_', ' ')} 1e+20 N m/rad" in text
    # A shaft of 1e-20 N m/rad is no shaft: the limit of a very soft one.
    soft = solves_quickly(dataclasses.replace(system, **{name: 1e-20}), 1000.0)
    softish = steady_state(dataclasses.replace(system, **{name: 1e-8}), 1000.0)
    assert soft.dynamic_factor == pytest.approx(softish.dynamic_factor, rel=1e-6)


@pytest.mark.parametrize("ratio", [1.0, 1e300, -1e-300, np.nan, np.inf, -np.inf])
def test_mesh_damping_out_of_range_raises_at_once(system, ratio):
    raises_quickly(lambda: dataclasses.replace(system, mesh_damping_ratio=ratio), r"mesh_damping_ratio must be within \[0, 1\)")


@pytest.mark.parametrize("rpm", [3000.0, 12000.0])  # below and above the main resonance (undamped, it is unstable there)
def test_mesh_damping_extremes_within_range_solve(system, rpm):
    undamped = steady_state(dataclasses.replace(system, mesh_damping_ratio=0.0), rpm)
    tiny = solves_quickly(dataclasses.replace(system, mesh_damping_ratio=1e-300), rpm)
    assert tiny.dynamic_factor == pytest.approx(undamped.dynamic_factor, rel=1e-9)
    solves_quickly(dataclasses.replace(system, mesh_damping_ratio=1 - 1e-12), rpm)


@pytest.mark.parametrize("load", [1e-300, 1e-20, 1e100, 1e300])
def test_extreme_loads_scale_exactly(system, load):
    """The equations are homogeneous in the load and the backlash: solved scaled, so 1e100 N neither overflows nor loses precision."""
    nominal = steady_state(system, 1000.0)
    r = solves_quickly(dataclasses.replace(system, transmitted_load=load), 1000.0)
    assert r.dynamic_factor == pytest.approx(nominal.dynamic_factor, rel=1e-9)
    np.testing.assert_allclose(r.dynamic_load / load, nominal.dynamic_load / system.transmitted_load, rtol=1e-9)
    assert r.static_load == load


def test_loads_inside_the_range_are_solved_as_given(system, monkeypatch):
    """The load scaling never touches ordinary loads: the nominal result is bit for bit the unscaled one."""
    import gearlib.dynamics as dynamics

    nominal = steady_state(system, 7600.0)  # separating: Newton and the switching steps
    monkeypatch.setattr(dynamics, "LOAD_SCALING_RANGE", (0.0, np.inf))
    assert np.array_equal(steady_state(system, 7600.0).dynamic_load, nominal.dynamic_load)


def test_overflow_is_a_clear_error_not_nan(system):
    n = system.mesh.intervals
    huge_friction = dataclasses.replace(system, friction=(np.full(n, 1e300), np.full(n, 1e300)))
    raises_quickly(lambda: steady_state(huge_friction, 1000.0), "at 1000 rpm the periodic state is not finite .* check transmitted_load", limit=SOLVE)
    raises_quickly(lambda: steady_state(dataclasses.replace(system, pinion_base_radius=1e300), 1000.0), "stiffness matrix overflows double precision")


def test_work_cap(system, monkeypatch):
    import gearlib.dynamics as dynamics

    # The running account: a separating solve that needs more periods than allowed gives up, naming them.
    monkeypatch.setattr(dynamics, "MAX_SUBSTEP_EVALUATIONS", 20 * system.mesh.intervals)
    text = raises_quickly(lambda: steady_state(system, 7600.0), r"at 7600 rpm the shooting solve gave up after \d+ mesh periods of 121 intervals x 1 substeps", limit=SOLVE)
    assert "lower max_iterations (60)" in text
    # Checked before any work: a solve needs at least three periods.
    monkeypatch.setattr(dynamics, "MAX_SUBSTEP_EVALUATIONS", 700)
    raises_quickly(lambda: steady_state(system, 1000.0), r"one mesh period is 121 intervals x 2 substeps and a solve needs at least 3 periods: 726 substeps, more than 700")


def test_the_caps_admit_the_presets_and_slow_speeds(system):
    """The presets need 14-30 substeps at 100 rpm and 1 at 20000 rpm; 5 rpm (the static limit test) needs 276."""
    from gearlib.dynamics import MAX_SUBSTEP_EVALUATIONS, MAX_SUBSTEPS_PER_INTERVAL

    assert system.substeps(100.0) == 14 and system.substeps(20000.0) == 1 and system.substeps(5.0) == 276
    assert MAX_SUBSTEPS_PER_INTERVAL >= 50 * 30
    assert MAX_SUBSTEP_EVALUATIONS >= 10 * 3 * 121 * 276
    assert system.substeps(1.0) == 1377  # still within the cap at 1 rpm


def test_the_caps_are_package_settings(system, monkeypatch):
    """Assigning gearlib.dynamics.MAX_SUBSTEPS_PER_INTERVAL, as the messages advise, sets the cap of
    both GearSystem.substeps and steady_state(substeps=...) (the package's submodules read it there)."""
    import gearlib.dynamics as dynamics

    monkeypatch.setattr(dynamics, "MAX_SUBSTEPS_PER_INTERVAL", 10)
    with pytest.raises(ValueError, match=r"would need 13.\d substeps per interval .* at most 10, gearlib.dynamics.MAX_SUBSTEPS_PER_INTERVAL"):
        system.substeps(100.0)
    with pytest.raises(ValueError, match=r"substeps must be at most 10 \(gearlib.dynamics.MAX_SUBSTEPS_PER_INTERVAL\); got 11"):
        steady_state(system, 20000.0, substeps=11)


def test_bad_solver_arguments(system):
    for kwargs, match in [
        (dict(substeps=5000), r"substeps must be at most 2000"),
        (dict(substeps=0), r"substeps must be >= 1"),
        (dict(substeps=2.5), r"substeps must be a whole number"),
        (dict(max_iterations=0), r"max_iterations must be a whole number >= 1; got 0"),
        (dict(tolerance=np.nan), r"tolerance must be finite and > 0; got nan"),
        (dict(initial_state=np.full(7, np.nan)), r"initial_state must be 7 finite values"),
    ]:
        raises_quickly(lambda: steady_state(system, 1000.0, **kwargs), match)
    for teeth in (0, 2.5, True):
        raises_quickly(lambda: dataclasses.replace(system, pinion_teeth=teeth), "pinion_teeth must be a whole number >= 1")
    for name in INERTIAS:
        for value in (np.nan, np.inf, 0.0, -1.0):
            raises_quickly(lambda: dataclasses.replace(system, **{name: value}), f"{name.replace('_', ' ')} must be > 0")
    for name in ("input_shaft_stiffness", "output_shaft_stiffness", "transmitted_load", "pinion_base_radius"):
        for value in (np.nan, np.inf, 0.0, -1.0):
            raises_quickly(lambda: dataclasses.replace(system, **{name: value}), f"{name} must be finite and > 0")
    raises_quickly(lambda: dataclasses.replace(system, friction=(np.full(121, np.nan), np.zeros(121))), "friction factors must be finite")
    raises_quickly(lambda: reference_response(system, 1000.0, periods=0), "periods must be a whole number >= 1")


def test_the_preparation_is_made_once_and_kept_by_the_system_alone(system):
    """Issue 26: the speed-independent parts of a solve are one object, GearSystem.preparation, made the first time a
    solve needs it and kept with the (frozen) system; nothing else is written to the system (only its own cached
    properties are in its __dict__ beyond the fields).  It is no field, a replaced system has its own, and a pickled
    system solves alike."""
    import pickle

    fields = {f.name for f in dataclasses.fields(system)}
    first = steady_state(system, 7600.0)  # separating: the propagators, their tables and the recorded forces
    prepared = system.preparation
    assert prepared.system is system and steady_state(system, 7600.0).dynamic_factor == first.dynamic_factor
    assert system.preparation is prepared and system.preparation.generators is prepared.generators
    assert set(vars(system)) - fields <= {"preparation", "mesh_damping", "shaft_dampings", "_highest_natural_frequency"}
    assert "preparation" not in fields and "preparation" not in repr(system)
    heavier = dataclasses.replace(system, transmitted_load=2.0 * system.transmitted_load)
    assert heavier.preparation is not prepared and heavier.preparation.system is heavier
    assert not np.array_equal(heavier.preparation.static_state, prepared.static_state)
    copied = pickle.loads(pickle.dumps(system))
    np.testing.assert_array_equal(copied.preparation.generators, prepared.generators)
    np.testing.assert_array_equal(steady_state(copied, 7600.0).dynamic_load, first.dynamic_load)


def test_flow_chart_loop_goes_back_up():
    """Figure III.2: "not yet periodic" returns from the periodicity test to the period map above it (issue 15)."""
    import matplotlib

    matplotlib.use("Agg")
    from gearlib.figures import figure_flow_chart

    figure = figure_flow_chart()
    loops = [a for a in figure.axes[0].texts if getattr(a, "arrow_patch", None) is not None and a.arrow_patch.get_edgecolor()[0] > 0.5]
    assert len(loops) == 1
    (head_x, head_y), (tail_x, tail_y) = loops[0].xy, loops[0].xyann
    assert head_y > tail_y  # the arrow head is above its tail


def test_compiled_exponential_matches_scipy_on_the_solver_generators(system):
    """The period map's matrix exponential (balanced scaling and squaring, gearlib.dynamics.kernel._expm)
    against scipy.linalg.expm (Al-Mohy and Higham, SIAM J. Matrix Anal. Appl. 31(3), 2009) on every
    contact mode's generator of three intervals, over durations from a thousandth of a substep to ten
    substeps, and its action on a state (exp(A t) z by matrix-vector products).  The generators mix [m]
    and [m/s] (entries from 1 to 1e10 1/s^2); the error is measured in the balanced coordinates the
    kernel works in, where 1e-13 of the exponential's size is rounding."""
    from scipy.linalg import expm

    from gearlib.dynamics.kernel import _balancing, _exponential_action, _expm

    generators = system.preparation.generators
    dt = system.mesh_period(3000.0) / (system.mesh.intervals * system.substeps(3000.0))
    for mode in range(generators.shape[0]):
        for interval in (0, 40, 90):
            a = generators[mode, interval]
            d = _balancing(a)
            assert np.all(np.log2(d) == np.round(np.log2(d)))  # powers of two: the similarity is exact
            z = np.concatenate([system.transmitted_load / system.mesh.stiffness.mean() * np.ones(3), np.zeros(3), [1.0]])
            for duration in (1e-3 * dt, dt, 10 * dt, 1000 * dt):  # the last beyond ACTION_NORM: the matrix route
                expected = expm(a * duration)
                error = (_expm(a * duration) - expected) * d[None, :] / d[:, None]
                assert np.abs(error).max() <= 1e-13 * np.abs(expected * d[None, :] / d[:, None]).max()
                action = np.empty(7)
                _exponential_action(a, duration, z, d, action)  # exp(A t) z without the matrix (switches without a Jacobian)
                assert np.abs((action - expected @ z) / d).max() <= 1e-13 * np.abs(expected @ z / d).max()


def test_compiled_newton_step_solves_and_falls_back_to_least_squares():
    """kernel._newton_step: (J - I) s = z - z_end by Gaussian elimination with partial pivoting, against
    numpy.linalg.solve on random well- and badly-scaled Jacobians; with J - I exactly singular, numpy's
    minimum-norm least-squares step (periodic.solve_or_least_squares, tested above)."""
    from gearlib.dynamics.periodic import solve_or_least_squares
    from gearlib.dynamics.kernel import _newton_step

    rng = np.random.default_rng(16)
    for spread in (0.0, 3.0, 8.0):
        d = 10.0 ** rng.uniform(-spread, spread, 7)
        d[6] = 1.0
        jac = (rng.normal(size=(7, 7)) * d[:, None] / d[None, :])
        jac[6] = [0, 0, 0, 0, 0, 0, 1]
        z, z_end = rng.normal(size=7) * d, rng.normal(size=7) * d
        expected = np.linalg.solve(jac[:6, :6] - np.eye(6), (z - z_end)[:6])
        np.testing.assert_allclose(_newton_step(jac, z_end, z), expected, rtol=1e-9 * np.linalg.cond(jac[:6, :6] - np.eye(6)) * 1e-3, atol=0)
    singular = np.eye(7)
    singular[:6, :6] += np.diag([1.0, 2.0, 0.0, 0.5, 0.0, 3.0])
    z, z_end = np.zeros(7), -np.array([1.0, 4.0, 0.0, 1.0, 0.0, 3.0, 0.0])
    np.testing.assert_allclose(_newton_step(singular, z_end, z), solve_or_least_squares(singular[:6, :6] - np.eye(6), (z - z_end)[:6]))


@pytest.mark.parametrize("rpm", [7000.0, 7600.0])  # separating speeds of nasa-baseline-computed
def test_compiled_newton_converges_where_the_python_iteration_did(system, rpm):
    """kernel.shoot is periodic._shoot's Newton loop compiled: from a start a period map away from the
    orbit (the previous speed's, 2 % lower), it converges to a state that the period map returns to
    itself within the tolerance, in few iterations, and counts its periods and work."""
    from gearlib.dynamics.propagation import Propagators, one_period_raw

    before = steady_state(system, 0.98 * rpm)
    response = steady_state(system, rpm, initial_state=before.initial_state)
    assert response.separated and response.converged and response.iterations <= 6
    m = system.substeps(rpm)
    props = Propagators(system, system.mesh_period(rpm) / (system.mesh.intervals * m))
    z_end, _, _ = one_period_raw(system, props, response.initial_state, m)
    from gearlib.dynamics.system import state_scales

    assert np.max(np.abs(z_end - response.initial_state)[:6] / state_scales(system, rpm)) < 1e-9


def test_multiplier_bound_is_an_upper_bound_that_decides_like_the_eigenvalues(system):
    """kernel.spectral_radius_bound (Gelfand's formula, ||B^(2^20)||^(2^-20) of the balanced Jacobian) is never below
    the largest |eigenvalue| (numpy.linalg.eigvals) of random, badly scaled, non-normal and defective 6x6 matrices, and
    within a factor 1 + 1e-4 of it; on the period maps of a two-way sweep every stability decision made from the bound
    (bound below 1 + STABILITY_TOLERANCE) is the one the eigenvalues make, and the bound decides most of them."""
    from gearlib import dynamics
    from gearlib.dynamics import periodic
    from gearlib.dynamics.kernel import spectral_radius_bound

    rng = np.random.default_rng(7)
    cases = [np.zeros((6, 6)), np.diag(np.full(5, 1.0), 1), 0.97 * np.eye(6) + np.diag(np.full(5, 30.0), 1)]  # nilpotent, Jordan
    for spread in (0.0, 2.0, 6.0):
        d = 10.0 ** rng.uniform(-spread, spread, 6)
        cases += [rng.normal(size=(6, 6)) * d[:, None] / d[None, :] * rng.uniform(0.1, 2.0) for _ in range(20)]
    for block in cases:
        jac = np.eye(7)
        jac[:6, :6] = block
        exact = np.abs(np.linalg.eigvals(block)).max()
        bound = spectral_radius_bound(jac, periodic.MULTIPLIER_BOUND_SQUARINGS)
        assert bound >= exact * (1 - 1e-12)
        assert bound <= exact * (1 + 1e-4)  # 0 for the nilpotent one
    decided = []
    real_bound = periodic.spectral_radius_bound

    def checked(jac, squarings):
        bound = real_bound(jac, squarings)
        stable_by_eigenvalues = np.abs(np.linalg.eigvals(jac[:6, :6])).max() < 1 + dynamics.STABILITY_TOLERANCE
        if bound < 1 + dynamics.STABILITY_TOLERANCE - periodic.MULTIPLIER_BOUND_MARGIN:
            decided.append(stable_by_eigenvalues)
        return bound

    periodic.spectral_radius_bound = checked
    try:
        speed_sweep(system, np.linspace(3000.0, 12000.0, 40))
    finally:
        periodic.spectral_radius_bound = real_bound
    assert len(decided) > 20 and all(decided)
