"""Tests of the per-pair contact law of gearlib.dynamics (issue 16): each tooth pair touches while the mesh
deflection exceeds its separation e_i and then carries k_i (x - e_i) + c_i x' (the report's displacement
criterion, Eq. III.3, pair by pair).

The references are: the whole-mesh law of the report (Eqs. III.3-III.10), which a curve without pair
stiffnesses still solves and which zero separations must reproduce; the static limit of the same law,
solved here independently by root finding; and scipy's solve_ivp integrating the per-pair law from the
pair arrays (gearlib.dynamics.reference_response)."""

import dataclasses
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from gearlib.case import load_case
from gearlib.dynamics import ConvergenceWarning, GearSystem, MeshStiffnessCurve, reference_response, steady_state
from gearlib.dynamics.contact import BACK_SIDE, X, static_contact
from gearlib.dynamics.kernel import all_finite, periodicity_residual
from gearlib.dynamics.periodic import largest_floquet_multiplier
from gearlib.dynamics.propagation import Propagators, _interval_pair_forces, one_period_raw, recording_of
from gearlib.dynamics.response import _build_responses, recorded_response
from gearlib.dynamics.system import state_scales
from gearlib.study import speed_sweep
from conftest import load_benchmark



bench = load_benchmark("bench_pair_contact")


@pytest.fixture(scope="module")
def baseline():
    """nasa-baseline (report §III.3 system, the report's mean stiffness, friction) and its mesh cycle."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # lambda < 1: the friction model outside its range (tested elsewhere)
        case = load_case("nasa-baseline")
        return case.gear_system(), case.gear_system(friction=False), case.mesh_cycle()


def whole_mesh(system: GearSystem) -> GearSystem:
    """The same system with the mesh as one pair: the report's whole-mesh law (x > 0 for the whole mesh).

    Each pair's friction factors (per unit of its own load) become the mesh's, per unit mesh load, as
    gearlib.dynamics.friction_factors shares the load: by stiffness."""
    friction = system.friction
    if friction is not None and np.ndim(friction[0]) == 2:
        share = system.mesh.pair_stiffness / system.mesh.stiffness
        friction = tuple((share * a).sum(axis=0) for a in friction)
    return dataclasses.replace(system, mesh=MeshStiffnessCurve(system.mesh.stiffness), tooth_path=None, friction=friction)


def with_separation(system: GearSystem, separation) -> GearSystem:
    return dataclasses.replace(system, mesh=MeshStiffnessCurve(system.mesh.stiffness, system.mesh.pair_stiffness, separation))


def static_shares_by_root_finding(pair_stiffness, pair_separation, load):
    """Each pair's static load: delta from sum_i k_i max(delta - e_i, 0) = W by brentq in each interval."""
    shares = np.zeros_like(pair_stiffness)
    for j in range(pair_stiffness.shape[1]):
        k, e = pair_stiffness[:, j], pair_separation[:, j]
        on = k > 0
        def excess(delta):
            return np.sum(k[on] * np.maximum(delta - e[on], 0.0)) - load
        delta = brentq(excess, e[on].min(), e[on].max() + load / k[on].min(), xtol=1e-18, rtol=1e-15)
        shares[:, j] = np.where(on, k * np.maximum(delta - e, 0.0), 0.0)
    return shares


def assert_same_response(a, b, load):
    """Dynamic factor, mesh force time series and interval-end loads to 1e-9 (relative to the load); the same flags."""
    assert a.dynamic_factor == pytest.approx(b.dynamic_factor, abs=1e-9)
    np.testing.assert_allclose(a.load_samples, b.load_samples, rtol=0, atol=1e-9 * load)
    np.testing.assert_allclose(a.dynamic_load, b.dynamic_load, rtol=0, atol=1e-9 * load)
    assert (a.converged, a.stable, a.separated, a.back_side_contact) == (b.converged, b.stable, b.separated, b.back_side_contact)


# ---------------------------------------------------------------------------
# Zero separations: today's whole-mesh results
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("rpm", [3000.0, 6000.0, 7300.0, 7600.0, 8688.0, 12000.0])  # below, in the jump band, separating, at the 8688 rpm critical speed, above
def test_zero_separations_are_the_whole_mesh_law(baseline, rpm):
    """Two pairs with e_i = 0 (given as zeros or as None) against one pair of the total stiffness, the report's
    whole-mesh law (Eqs. III.3-III.10): the same dynamic factor, mesh force and flags to 1e-9."""
    system, _, _ = baseline
    zeros = with_separation(system, np.zeros_like(system.mesh.pair_stiffness))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        reference = steady_state(whole_mesh(system), rpm)
        for variant in (system, zeros):
            response = steady_state(variant, rpm)
            assert_same_response(response, reference, system.transmitted_load)
            np.testing.assert_allclose(response.pair_load.sum(axis=0), response.dynamic_load, rtol=0, atol=1e-9 * system.transmitted_load)
    assert reference.pair_load.shape == (1, system.mesh.intervals)


def test_zero_separations_sweep_is_the_whole_mesh_sweep(baseline):
    """A two-way sweep (gearlib.study: both branches, jumps, envelope) with zero separations is the whole-mesh
    sweep: dynamic factors to 1e-9, the same flags and branches."""
    system, _, _ = baseline
    speeds = np.linspace(500.0, 20000.0, 80)
    pairwise = speed_sweep(with_separation(system, np.zeros_like(system.mesh.pair_stiffness)), speeds)
    reference = speed_sweep(whole_mesh(system), speeds)
    for name in ("dynamic_factor", "dynamic_factor_up", "dynamic_factor_down"):
        np.testing.assert_allclose(getattr(pairwise, name), getattr(reference, name), rtol=0, atol=1e-9)
    # 1e-9 of the largest dynamic load: a separating orbit is Newton's to its periodicity tolerance (1e-10), and
    # the two laws' roundings reach it by different paths (measured 3e-10 of the largest load)
    np.testing.assert_allclose(pairwise.dynamic_load, reference.dynamic_load, rtol=0, atol=1e-9 * np.abs(reference.dynamic_load).max())
    for name in ("separation", "converged", "stable", "branch"):
        np.testing.assert_array_equal(getattr(pairwise, name), getattr(reference, name))


# ---------------------------------------------------------------------------
# Separations: the static limit, a direct time integration, three pairs
# ---------------------------------------------------------------------------


def test_low_speed_pair_loads_are_the_static_shares(baseline):
    """At 5 rpm each pair's dynamic load is its static share under the same law, found here by root finding,
    with a 20 um linear tip relief over the last 30 % of the path that relieves the pair near D completely.
    Tolerance 1e-3 W: 5 rpm is 1/1700 of the 8688 rpm mesh critical speed, the step response of each stiffness
    change decays by exp(-zeta omega_n dt) = exp(-9) within an interval, and the lightly damped shaft modes
    (89.6 and 179.1 rpm, xi 0.005) are excited by the 18th and 36th mesh harmonics; measured 4e-4 W."""
    _, system, cycle = baseline
    modified = bench.relieved(system, cycle)
    k, e, load = modified.mesh.pair_stiffness, modified.mesh.pair_separation, modified.transmitted_load
    static = static_shares_by_root_finding(k, e, load)
    assert np.any((k > 0) & (static == 0))  # a pair in mesh is relieved of all load
    np.testing.assert_allclose(static.sum(axis=0), load, rtol=1e-12)
    np.testing.assert_allclose(static_contact(k, e, load)[1], static, rtol=0, atol=1e-9 * load)
    response = steady_state(modified, 5.0)
    assert response.periodic
    np.testing.assert_allclose(response.pair_load, static, rtol=0, atol=1e-3 * load)
    assert np.all(response.pair_load[(k > 0) & (static == 0)] == 0.0)


def test_time_integration_agrees_with_the_modified_steady_state(baseline):
    """At 7600 rpm (above the main resonance, separating) with the 20 um tip relief and friction: solve_ivp
    (DOP853, rtol 1e-10, the per-pair law from the pair arrays) started on the orbit stays on it for 4 mesh
    periods; the dynamic factor agrees to 0.5 % (issue 16's tolerance; the residual is about 1e-9)."""
    system, _, cycle = baseline
    modified = bench.relieved(system, cycle)
    fast = steady_state(modified, 7600.0)
    assert fast.periodic and fast.separated
    k = modified.mesh.pair_stiffness
    assert np.any((k > 0) & (fast.pair_load == 0) & (fast.dynamic_load > 0))  # one pair lets go while another carries
    slow = reference_response(modified, 7600.0, periods=4, initial_state=fast.initial_state)
    assert fast.dynamic_factor == pytest.approx(slow.max() / modified.transmitted_load, rel=0.005)
    np.testing.assert_allclose(fast.dynamic_load, slow, atol=0.005 * modified.transmitted_load)


def three_pair_system(separation_amount=0.0, **kw):
    """A synthetic contact ratio 2.4 mesh: pairs a, b, c at 0, 1, 2 base pitches along a 2.4 base pitch path,
    each of stiffness 1.5e8 (0.8 + 0.2 sin(pi s / 2.4)) N/m, with a linear tip relief over the last 30 %; the
    report §III.3 inertias and shafts."""
    n = 121
    path = np.arange(n)[None, :] / n + np.arange(3)[:, None]  # (3, n) [base pitches]
    in_mesh = path < 2.4
    k = np.where(in_mesh, 1.5e8 * (0.8 + 0.2 * np.sin(np.pi * path / 2.4)), 0.0)
    e = np.where(in_mesh, bench.linear_tip_relief(path / 2.4, separation_amount), 0.0)
    lbf_in_s2 = 4.4482216152605 * 0.0254
    args = dict(pinion_base_radius=0.0529, gear_base_radius=0.0529, pinion_teeth=36,
                motor_inertia=0.08841 * lbf_in_s2, pinion_inertia=0.02947 * lbf_in_s2, gear_inertia=0.02947 * lbf_in_s2,
                load_inertia=0.08841 * lbf_in_s2, input_shaft_stiffness=1139.0, output_shaft_stiffness=1139.0,
                mesh=MeshStiffnessCurve(k.sum(axis=0), k, e), transmitted_load=4448.2)
    return GearSystem(**(args | kw))


def test_three_pairs_static_limit_and_reference():
    """P = 3: at 5 rpm the pair loads are the static shares (root finding; 1e-3 W as above) and sum to the load;
    near the mesh resonance, where pairs touch and let go unlike in the static state, the steady state is a periodic solution of the per-pair law
    (solve_ivp started on it, 3 periods, 0.5 %); with zero separations it is the whole-mesh law to 1e-9."""
    system = three_pair_system(30e-6)
    k, e, load = system.mesh.pair_stiffness, system.mesh.pair_separation, system.transmitted_load
    static = static_shares_by_root_finding(k, e, load)
    slow_response = steady_state(system, 5.0)
    np.testing.assert_allclose(slow_response.pair_load, static, rtol=0, atol=1e-3 * load)
    np.testing.assert_allclose(slow_response.pair_load.sum(axis=0), slow_response.dynamic_load, rtol=1e-12)
    assert np.any((k > 0) & (static == 0)) and np.all((k > 0).sum(axis=0) >= 2)
    rpm = 0.95 * system.modal().critical_speeds[-1]  # just below the mesh critical speed (6291 rpm)
    fast = steady_state(system, rpm)
    assert fast.periodic and fast.iterations > 1  # not the static contact schedule: Newton on the period map
    assert np.count_nonzero((static > 0) != (fast.pair_load != 0)) > 5  # pairs touch and let go where they would not statically
    slow = reference_response(system, rpm, periods=3, initial_state=fast.initial_state)
    assert fast.dynamic_factor == pytest.approx(slow.max() / load, rel=0.005)
    plain = three_pair_system(0.0)
    assert_same_response(steady_state(plain, rpm), steady_state(whole_mesh(plain), rpm), load)


def test_json_has_each_pairs_load(baseline):
    """The CLI's JSON response (DynamicResponse.to_dict) carries each pair's dynamic load, summing to the mesh's."""
    system, _, cycle = baseline
    data = steady_state(bench.relieved(system, cycle), 3000.0).to_dict()
    pair_load = np.array(data["pair_load_N"])
    assert pair_load.shape == (2, system.mesh.intervals)
    np.testing.assert_allclose(pair_load.sum(axis=0), data["dynamic_load_N"], rtol=1e-12)


# ---------------------------------------------------------------------------
# Bad inputs
# ---------------------------------------------------------------------------


def test_bad_pair_arrays_are_one_line_errors():
    k = np.full((2, 8), 1e8)
    total = k.sum(axis=0)
    cases = [
        (lambda: MeshStiffnessCurve(total, np.full((4, 8), 5e7)), r"pair_stiffness must have shape \(P, 8\) with P from 1 to 3 pairs in mesh; got \(4, 8\)"),
        (lambda: MeshStiffnessCurve(total, np.full((2, 7), 1e8)), r"pair_stiffness must have shape \(P, 8\) .*got \(2, 7\)"),
        (lambda: MeshStiffnessCurve(total, k * [[1], [-1]] + [[2e8], [0]]), r"pair_stiffness must be finite and >= 0 N/m .*got -1e\+08"),
        (lambda: MeshStiffnessCurve(total, np.where(np.eye(2, 8, dtype=bool), np.nan, k)), r"pair_stiffness must be finite .*got nan"),
        (lambda: MeshStiffnessCurve(total, k * 1.1), r"pair_stiffness must sum to the mesh stiffness .*got 2.2e\+08 N/m against 2e\+08 N/m in interval 0"),
        (lambda: MeshStiffnessCurve(total, None, np.zeros((2, 8))), r"pair_separation needs pair_stiffness"),
        (lambda: MeshStiffnessCurve(total, k, np.zeros((3, 8))), r"pair_separation must have the shape of pair_stiffness \(2, 8\); got \(3, 8\)"),
        (lambda: MeshStiffnessCurve(total, k, np.full((2, 8), np.inf)), r"pair_separation must be finite; got inf m"),
        (lambda: three_pair_system(0.0, backlash=1e-6, mesh=MeshStiffnessCurve(
            three_pair_system().mesh.stiffness, three_pair_system().mesh.pair_stiffness, np.full((3, 121), -2e-6))),
         r"pair_separation must be >= -backlash \(-1e-06 m\) for every pair in mesh.*got -2e-06 m"),
    ]
    for build, message in cases:
        with pytest.raises(ValueError, match=message) as info:
            build()
        assert "\n" not in str(info.value)


# ---------------------------------------------------------------------------
# Property: the pair loads sum to the mesh force and obey the law
# ---------------------------------------------------------------------------


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(amount=st.floats(0.0, 30e-6), start=st.floats(0.4, 0.95), rpm=st.floats(1000.0, 15000.0))
def test_pair_loads_sum_to_the_mesh_force_and_follow_the_law(baseline, amount, start, rpm):
    """For any linear tip relief and speed: each pair's load at the interval ends sums to the mesh force
    (dynamic_load); a pair carries nothing where the deflection is at or below its separation; and on the
    drive side a touching pair's elastic part k_i (x - e_i) is > 0 and its damping part is its share of
    the mesh damping force, c_i x' = (k_i / K_g) C_g x', the same per unit stiffness for every touching pair.
    (With the displacement criterion a pair's total can dip below zero as it lets go, by its damping part,
    as the whole mesh's can in the report's model.)"""
    system, _, cycle = baseline
    modified = bench.relieved(system, cycle, amount, start)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        response = steady_state(modified, rpm)
    load = modified.transmitted_load
    np.testing.assert_allclose(response.pair_load.sum(axis=0), response.dynamic_load, rtol=0, atol=1e-9 * load)
    k, e = modified.mesh.pair_stiffness, modified.mesh.pair_separation
    m = response.substeps
    x_end = np.roll(response.deflection_samples[::m], -1)  # the state at interval j's end starts interval j + 1
    drive = x_end >= -modified.backlash
    touching = (k > 0) & (x_end > e) & drive
    assert np.all(response.pair_load[~touching & drive] == 0.0)
    assert np.all(k[touching] * (x_end - e)[touching] > 0.0)
    both = touching.all(axis=0)  # the nasa-baseline mesh has two pair rows
    damping_per_stiffness = response.pair_load[:, both] / k[:, both] - (x_end - e)[:, both]
    np.testing.assert_allclose(damping_per_stiffness[0], damping_per_stiffness[1], rtol=0, atol=1e-12 * load / modified.mesh.mean)


def test_the_static_limit_of_the_dynamics_is_the_static_load_sharing_of_a_real_modification():
    """The nasa-gear-noise-rig preset (TM-107223's linear tip relief on both gears, gearlib.modification): at
    20 rpm, without friction, each pair's dynamic load is the static share gearlib.mesh computes from the same
    law (mesh_cycle's static_load_sharing, at the same positions) to 1e-3 of the load (measured 4e-4: the
    slow shaft modes' ripple).  With the preset's friction the pinion's friction torque moves the mesh load
    by a few percent (Eq. III.1's torque balance), so the comparison is made without it."""
    case = load_case("nasa-gear-noise-rig")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        system = dataclasses.replace(case.gear_system(), friction=None)
        cycle = case.mesh_cycle()
    assert np.any(cycle.pair_separation > 0) and not np.all(cycle.loaded[cycle.in_mesh])  # a relieved pair lets go statically
    response = steady_state(system, 20.0)
    assert response.periodic
    np.testing.assert_allclose(response.pair_load, cycle.load, atol=1e-3 * system.transmitted_load)


def test_each_pair_carries_its_own_friction(baseline):
    """Friction per pair (gearlib.dynamics.pair_friction_factors): with zero separations it is the report's
    friction per unit mesh load shared by stiffness (friction_factors) to 1e-9, separating (7600 rpm) or
    not (3000 rpm); with a tip relief, a pair that has let go carries none, so zeroing its friction factors
    where it never touches (at 20 rpm, where the orbit keeps its static contact) changes nothing at all.
    (Shared per unit mesh load, by the static shares, a pair that lets go dynamically would keep its share.)"""
    system, _, cycle = baseline
    assert np.ndim(system.friction[0]) == 2  # the case builds each pair's factors
    shared = whole_mesh(system).friction
    by_stiffness = dataclasses.replace(system, friction=shared)
    for rpm in (3000.0, 7600.0):
        a, b = steady_state(system, rpm), steady_state(by_stiffness, rpm)
        assert a.dynamic_factor == pytest.approx(b.dynamic_factor, rel=1e-9)
        np.testing.assert_allclose(a.dynamic_load, b.dynamic_load, rtol=1e-9, atol=1e-9 * system.transmitted_load)
    modified = bench.relieved(system, cycle)
    response = steady_state(modified, 20.0)
    never_touches = (modified.mesh.pair_stiffness > 0) & (response.pair_load == 0)
    assert never_touches.any()
    quiet = dataclasses.replace(modified, friction=tuple(np.where(never_touches, 0.0, a) for a in modified.friction))
    np.testing.assert_array_equal(steady_state(quiet, 20.0).dynamic_load, response.dynamic_load)


# ---------------------------------------------------------------------------
# The compiled single-response path against the numpy one (the batched builder)
# ---------------------------------------------------------------------------


def recorded_period(system: GearSystem, rpm: float):
    """The steady state at ``rpm`` and its period recorded again from its initial state: ``(response, m, period, z_end, jac, raw)``."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        response = steady_state(system, rpm)
    m, period = response.substeps, system.mesh_period(rpm)
    props = Propagators(system, period / (system.mesh.intervals * m))
    z_end, jac, raw = one_period_raw(system, props, response.initial_state, m, record=True)
    return response, m, period, z_end, jac, raw


def numpy_recording_response(system: GearSystem, rpm, period, m, raw, z0, residual):
    """The forces and the response as the numpy path computes them (contact.pair_forces broadcast over the samples, then
    response._build_responses of one row): the reference of the compiled path."""
    states, modes, end_states = raw
    n = system.mesh.intervals
    samples = np.concatenate([states.reshape(n, m, 7), end_states[:, None, :]], axis=1)
    pair_force = _interval_pair_forces(system, samples[..., X], samples[..., 3 + X])
    loads, ends = pair_force[..., :m].sum(axis=0).reshape(n * m), pair_force[..., m]
    response = _build_responses(system, np.array([rpm]), np.array([period]), m, loads[None], states[None, :, X], ends[None],
                                [bool(np.any(modes == BACK_SIDE))], [7], [residual], [True], [False], "shooting", z0[None])[0]
    return loads, ends, response


def assert_identical(a, b, name=""):
    """Bit for bit: arrays of the same shape, dtype, values (NaN where NaN) and signs of zero; other values equal and of the same type."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        assert isinstance(a, np.ndarray) and isinstance(b, np.ndarray), name
        assert (a.shape, a.dtype) == (b.shape, b.dtype), name
        assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), name
        if a.dtype.kind == "f":
            np.testing.assert_array_equal(np.signbit(a), np.signbit(b), err_msg=name)
    else:
        assert a == b and type(a) is type(b), (name, a, b)


@pytest.mark.parametrize("variant, rpm", [
    ("plain", 7600.0),  # separates
    ("plain", 8688.0),  # the mesh critical speed
    ("relieved", 800.0),  # several substeps per interval
    ("relieved", 8200.0),  # relieved pairs let go
    ("whole mesh", 7600.0),  # one pair row, no tooth path
    ("three pairs", 5977.0),  # P = 3 near its mesh critical speed
    ("back side", 8688.0),  # back flanks strike
    ("tooth path in pair a only", 7600.0),  # a followed tooth that pair b never continues
])
def test_compiled_response_is_the_numpy_response(baseline, variant, rpm):
    """The compiled forces (propagation.recording_of) and response fields (response.recorded_response) of a recorded period are
    bit for bit those of the numpy path (contact.pair_forces broadcast, response._build_responses), in every field of
    DynamicResponse; the steady state's own response is the same; the residual is numpy's, the largest Floquet
    multiplier numpy's eigvals' to 1e-14."""
    system, _, cycle = baseline
    system = {"plain": system, "relieved": bench.relieved(system, cycle), "whole mesh": whole_mesh(system),
              "three pairs": three_pair_system(30e-6), "back side": dataclasses.replace(system, backlash=2e-6),
              "tooth path in pair a only": dataclasses.replace(system, tooth_path=system.tooth_path[:2] + (np.zeros_like(system.tooth_path[2]),))}[variant]
    solved, m, period, z_end, jac, raw = recorded_period(system, rpm)
    z0 = solved.initial_state
    recording = recording_of(system, m, raw)
    loads, ends, reference = numpy_recording_response(system, rpm, period, m, raw, z0, solved.residual)
    assert_identical(recording.loads, loads, "loads")
    assert_identical(recording.end_pair_loads, ends, "end_pair_loads")
    compiled = recorded_response(system, rpm, period, m, recording, 7, solved.residual, True, False, "shooting", z0)
    for f in dataclasses.fields(compiled):
        assert_identical(getattr(compiled, f.name), getattr(reference, f.name), f.name)
    for f in dataclasses.fields(solved):
        if f.name not in ("iterations", "residual", "converged", "stable", "method"):
            assert_identical(getattr(solved, f.name), getattr(reference, f.name), f.name)
    assert (variant != "tooth path in pair a only") or compiled.tooth_load.shape == (system.mesh.intervals,)
    if compiled.tooth_roll_angle is not None:
        assert not compiled.tooth_roll_angle.flags.writeable  # shared by every response of the system
    assert (variant != "back side") or compiled.back_side_contact  # the case is what it is named for
    assert (variant not in ("plain", "relieved")) or rpm < 1000 or compiled.separated
    scale = np.concatenate([state_scales(system, rpm), [1.0]])
    finite, residual = periodicity_residual(z0, z_end, jac, scale)
    assert finite and residual == float(np.max(np.abs((z_end - z0)[:6]) / scale[:6]))
    largest = np.abs(np.linalg.eigvals(jac[:6, :6])).max()
    assert largest_floquet_multiplier(jac) == pytest.approx(largest, rel=1e-14, abs=0)


def test_periodicity_residual_reports_non_finite_states():
    """A NaN or an infinity anywhere in the start, the end or the Jacobian: not finite, no residual (steady_state then
    raises its 'not finite' ValueError before the multipliers are computed)."""
    z, jac, scale = np.ones(7), np.eye(7), np.ones(7)
    assert periodicity_residual(z, 2 * z, jac, scale) == (True, 1.0)
    for where in range(3):
        values = [z.copy(), z.copy(), jac.copy()]
        values[where].flat[-1] = np.inf if where else np.nan
        finite, residual = periodicity_residual(*values, scale)
        assert not finite and np.isnan(residual)
    assert all_finite(z, z, jac[:, 1]) and not all_finite(z, z, np.array([1.0, -np.inf])[::-1])


def _full_schedule_test(system, speeds, m):
    """The batched linear solve's orbits for ``speeds`` at ``m`` substeps with every substep sample formed (as
    before the interval-start screen): ``(w, keeps, stable)``, the modal coordinates at the interval starts, whether
    every sample keeps the static modes (propagation.keeps_schedule) and whether the largest multiplier is below
    1 - MARGINAL_MULTIPLIER."""
    from gearlib import dynamics
    from gearlib.dynamics import propagation
    from gearlib.dynamics.contact import X
    basis = system.preparation.contact_basis
    n = system.mesh.intervals
    dt = 60.0 / (system.pinion_teeth * speeds) / (n * m)
    step = np.exp(basis.eigenvalues[None] * dt[:, None, None])
    powers = step[:, :, None, :] ** np.arange(m + 1)[None, None, :, None]  # (S, n, m+1, 7)
    period_map = basis.period_map(powers[:, :, m])
    start = np.linalg.solve(period_map[:, :6, :6] - np.eye(6), -period_map[:, :6, 6][..., None])[..., 0]
    z0 = np.concatenate([start, np.ones((speeds.size, 1))], axis=1)
    w = basis.interval_starts(powers[:, :, m], z0)
    x = np.einsum("snkq,nq->snk", powers * w[:, :, None, :], basis.vectors[:, X, :]).real
    stable = np.abs(np.linalg.eigvals(period_map[:, :6, :6])).max(axis=1) <= 1.0 - dynamics.MARGINAL_MULTIPLIER
    return w, propagation.keeps_schedule(system, x[:, :, :m]), stable


@pytest.mark.parametrize("m", [1, 3])
def test_the_interval_start_screen_rejects_only_orbits_the_full_test_rejects(baseline, m):
    """The batched linear solve screens each speed's orbit on its deflections at the interval starts
    (propagation._may_keep_schedule) before it forms the substep samples: against the full test on every
    substep sample of every speed, with the synthetic tip relief (most orbits let go of a pair) and without,
    the screen keeps every orbit the full test keeps, and with the relief it rejects most of them; the speeds linear_steady_states
    solves are exactly those the full test keeps and that are not marginal."""
    from gearlib.dynamics import linear_steady_states, propagation
    system, _, cycle = baseline
    speeds = np.linspace(500.0, 20000.0, 40)
    for modified, relief in ((system, False), (bench.relieved(system, cycle), True)):
        w, keeps, stable = _full_schedule_test(modified, speeds, m)
        screened = propagation._may_keep_schedule(modified, modified.preparation.contact_basis, w)
        assert np.all(screened[keeps])
        assert np.sum(screened) < speeds.size // 2 or not relief
        solved = np.array([r is not None for r in linear_steady_states(modified, speeds, substeps=m)])
        np.testing.assert_array_equal(solved, keeps & stable)
        assert solved.any()


def _permuted(basis, order):
    """``basis`` with its eigenvalues (and eigenvectors) in another order in every interval (the same generators)."""
    from gearlib.dynamics.preparation import ContactEigenbasis
    return ContactEigenbasis(basis.eigenvalues[:, order], basis.vectors[:, :, order], basis.inverses[:, order, :], basis.transfer)


def test_modal_propagators_are_the_complex_product_with_conjugates_paired(baseline):
    """Propagators fills each interval's static-mode substep propagator from the eigenbasis with each pair of
    conjugate eigenvalues taken once (kernel.fill_modal_propagators, ContactEigenbasis.conjugate_terms): every
    entry is Re(V diag(exp(lambda dt)) V^-1), the complex product, to 1e-14 of that entry's rounding scale
    (|V| diag|exp(lambda dt)| |V^-1|), over the substeps the eigenbasis serves; with the eigenvalues in an
    order that pairs none (each its own term) the same; and the separated mode's table is its exponential."""
    from gearlib.dynamics import propagation
    from gearlib.dynamics.contact import SEPARATED
    from gearlib.dynamics.kernel import exponential
    system, _, cycle = baseline
    modified = bench.relieved(system, cycle)
    basis = modified.preparation.contact_basis
    n, rows = modified.mesh.intervals, np.arange(modified.mesh.intervals)
    schedule = modified.preparation.schedule
    unpaired = _permuted(basis, [0, 2, 4, 6, 1, 3, 5])
    assert basis.conjugate_terms[0].shape == (n, 4) and unpaired.conjugate_terms[0].shape == (n, 7)
    low, high = propagation.BASIS_SUBSTEP_PHASE
    for dt in np.geomspace(1.01 * low, 0.99 * high, 7) / basis.fastest_rate:
        growth = np.exp(basis.eigenvalues * dt)
        expected = ((basis.vectors * growth[:, None, :]) @ basis.inverses).real
        scale = (np.abs(basis.vectors) * np.abs(growth)[:, None, :]) @ np.abs(basis.inverses)
        props = propagation.Propagators(modified, dt)
        assert np.all(props.ready[schedule, rows]) and np.all(props.ready[SEPARATED])
        assert np.all(np.abs(props.tables[schedule, rows] - expected) <= 1e-14 * scale)
        np.testing.assert_array_equal(props.tables[SEPARATED], np.broadcast_to(
            exponential(modified.preparation.generators[SEPARATED, 0] * dt), (n, 7, 7)))
        tables, ready = np.zeros_like(props.tables), np.zeros_like(props.ready)
        propagation.fill_modal_propagators(tables, ready, schedule, *unpaired.conjugate_terms, float(dt))
        assert np.all(np.abs(tables[schedule, rows] - expected) <= 1e-14 * scale)
