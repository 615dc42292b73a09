"""Tests of gearlib.dynamics (report §III.1): the steady state against a brute-force
reference, the report's iteration, limits with closed forms, and bad inputs."""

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

LBF, INCH = 4.4482216152605, 0.0254
LB_IN_S2 = LBF * INCH


@pytest.fixture(scope="module")
def system():
    """The nasa-baseline case: report §III.3 inertias, shafts and damping, computed stiffness, friction."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # lambda < 1: Benedict-Kelley outside its range (tested elsewhere)
        return load_case("nasa-baseline").gear_system()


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
    fast = steady_state(system, rpm)
    slow = reference_response(system, rpm, periods=25)
    assert fast.converged and fast.stable
    assert fast.dynamic_factor == pytest.approx(slow.max() / system.transmitted_load, rel=0.005)
    np.testing.assert_allclose(fast.dynamic_load, slow, atol=0.005 * system.transmitted_load)
    if not fast.separated:
        assert fast.residual < 1e-8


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
    with pytest.raises(ValueError, match="friction factors must each have 121 values"):
        simple_system(friction=(np.zeros(50), np.zeros(50)))
    with pytest.raises(ValueError, match="method must be one of"):
        steady_state(simple_system(), 1000.0, method="euler")


def test_newton_step_survives_a_singular_period_map():
    """With a Floquet multiplier of exactly 1 (no damping, teeth apart all period) J - I is singular;
    the step is then the minimum-norm least-squares one, not a LinAlgError."""
    from gearlib.dynamics import _solve_or_least_squares

    a = np.diag([1.0, 2.0, 0.0])
    np.testing.assert_allclose(_solve_or_least_squares(a, np.array([1.0, 4.0, 0.0])), [1.0, 2.0, 0.0])
    np.testing.assert_allclose(_solve_or_least_squares(np.eye(3) * 2, np.ones(3)), 0.5 * np.ones(3))
