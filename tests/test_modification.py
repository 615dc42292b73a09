"""Tests of gearlib.modification: tip and root relief, slope error, measured tables, and each pair's separation."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gearlib.case import preset_pair
from gearlib.geometry import INCH, GearInputError
from gearlib.modification import (
    MeasuredDeviation,
    ProfileModification,
    Relief,
    active_profile,
    deviation_curve,
    gear_deviation,
    maximum_relief,
    pair_separation,
    relief_curve,
    relief_start_roll_angle,
    roll_angles_at,
    symmetric_tip_relief,
)

RELIEF = 0.0005 * INCH  # [m]


@pytest.fixture(scope="module")
def pair():
    return preset_pair()  # the report's §III.3 gears: 36/36, 8 DP, 20 deg


@pytest.mark.parametrize("shape", ["linear", "parabolic"])
@pytest.mark.parametrize("start, end", [(0.3, 0.5), (0.4, 0.25)])  # a tip relief, and a root relief (end below start)
def test_relief_shapes_are_zero_at_the_start_the_amount_at_the_end_and_monotonic(shape, start, end):
    roll = np.linspace(min(start, end) - 0.05, max(start, end) + 0.05, 401)
    curve = relief_curve(roll, start, end, RELIEF, shape)
    assert relief_curve(start, start, end, RELIEF, shape) == 0.0
    assert relief_curve(end, start, end, RELIEF, shape) == pytest.approx(RELIEF, rel=1e-12)
    step = np.diff(curve) * np.sign(end - start)
    assert np.all(step >= 0)
    assert np.all(curve >= 0) and np.all(curve <= RELIEF * (1 + 1e-12))
    middle = relief_curve(0.5 * (start + end), start, end, RELIEF, shape)
    assert middle == pytest.approx(RELIEF * (0.5 if shape == "linear" else 0.25), rel=1e-12)


def test_roll_angles_along_the_line_of_action(pair):
    pinion_sap, pinion_tip = active_profile(pair, "pinion")
    gear_sap, gear_tip = active_profile(pair, "gear")
    pts = pair.line_of_action_points
    pinion_at_a, gear_at_a = roll_angles_at(pair, pts["A"])
    pinion_at_d, gear_at_d = roll_angles_at(pair, pts["D"])
    # the pinion's start of active profile and the gear's tip meet at A; the pinion's tip and the gear's SAP at D
    assert (pinion_at_a, gear_at_a, pinion_at_d, gear_at_d) == pytest.approx((pinion_sap, gear_tip, pinion_tip, gear_sap), rel=1e-12)
    assert pinion_tip == pytest.approx(np.sqrt(pair.pinion.tip_radius**2 - pair.pinion.base_radius**2) / pair.pinion.base_radius, rel=1e-12)


def test_start_as_roll_angle_diameter_or_length_gives_the_same_curve(pair):
    gear = pair.pinion
    sap, tip = active_profile(pair, "pinion")
    start = tip - 0.4 * (tip - sap)
    diameter = 2 * gear.base_radius * np.hypot(1.0, start)
    length = (tip - start) * gear.base_radius  # along the line of action from the tip
    roll = np.linspace(sap, tip, 101)
    curves = [
        gear_deviation(ProfileModification(tip_relief=Relief(RELIEF, value, given, "parabolic")), pair, "pinion", roll)
        for value, given in ((start, "roll_angle"), (diameter, "diameter"), (length, "length"))
    ]
    np.testing.assert_allclose(curves[1], curves[0], rtol=1e-9, atol=1e-18)
    np.testing.assert_allclose(curves[2], curves[0], rtol=1e-9, atol=1e-18)
    assert curves[0][-1] == pytest.approx(RELIEF, rel=1e-12) and curves[0][0] == 0.0


def test_root_relief_length_is_measured_from_the_start_of_active_profile(pair):
    sap, tip = active_profile(pair, "gear")
    length = 0.2 * (tip - sap) * pair.gear.base_radius
    relief = Relief(RELIEF, length, "length")
    assert relief_start_roll_angle(relief, pair, "gear", "root_relief") == pytest.approx(sap + 0.2 * (tip - sap), rel=1e-12)
    roll, _, deviation = deviation_curve(ProfileModification(root_relief=relief), pair, "gear")
    assert deviation[0] == pytest.approx(RELIEF, rel=1e-12) and deviation[-1] == 0.0
    assert np.all(np.diff(deviation) <= 0)


def test_pair_separation_adds_the_pinion_tip_near_d_and_the_gear_tip_near_a(pair):
    pts = pair.line_of_action_points
    relief = symmetric_tip_relief(pair, RELIEF)  # linear, over D - C from each tip
    s = np.array([pts["A"], pts["C"], pts["P"], pts["B"], pts["D"]])
    only_pinion = pair_separation(pair, s, relief, None)
    only_gear = pair_separation(pair, s, None, relief)
    np.testing.assert_allclose(only_pinion, [0, 0, 0, 0, RELIEF], atol=1e-15)  # relieved from C = D - (D - C) on... to D
    np.testing.assert_allclose(only_gear, [RELIEF, 0, 0, 0, 0], atol=1e-15)
    # both: the old mesh.tip_relief, amplitude * (pinion part + gear part) along the path
    path = np.linspace(pts["A"], pts["D"], 121)
    length = pts["D"] - pts["C"]
    expected = RELIEF * (np.clip((path - (pts["D"] - length)) / length, 0, 1) + np.clip((pts["A"] + length - path) / length, 0, 1))
    np.testing.assert_allclose(pair_separation(pair, path, relief, relief), expected, rtol=1e-9, atol=1e-18)


def test_slope_error_and_measured_table(pair):
    sap, tip = active_profile(pair, "pinion")
    roll = np.linspace(sap, tip, 11)
    sloped = gear_deviation(ProfileModification(slope_error=2e-6), pair, "pinion", roll)
    np.testing.assert_allclose(sloped, 2e-6 * np.linspace(0, 1, 11), atol=1e-18)
    table = MeasuredDeviation([tip, 0.5 * (sap + tip), sap], [3e-6, 1e-6, -1e-6])  # decreasing abscissa is fine
    measured = gear_deviation(ProfileModification(measured=table), pair, "pinion", [sap, 0.5 * (sap + tip), tip, 0.75 * sap + 0.25 * tip])
    np.testing.assert_allclose(measured, [-1e-6, 1e-6, 3e-6, 0.0], atol=1e-18)
    radii = pair.pinion.base_radius * np.hypot(1.0, np.array([sap, tip]))
    by_diameter = MeasuredDeviation(2 * radii, [0.0, 4e-6], "diameter")
    np.testing.assert_allclose(gear_deviation(ProfileModification(measured=by_diameter), pair, "pinion", [sap, tip]), [0.0, 4e-6], atol=1e-18)


@settings(max_examples=40, deadline=None)
@given(amount_um=st.floats(0.0, 50.0), fraction=st.floats(1e-6, 1.0), shape=st.sampled_from(["linear", "parabolic"]))
def test_relief_never_negative_never_above_its_amount_and_finite(amount_um, fraction, shape):
    pair = preset_pair()
    sap, tip = active_profile(pair, "gear")
    modification = ProfileModification(tip_relief=Relief(amount_um * 1e-6, tip - fraction * (tip - sap), shape=shape))
    roll, _, deviation = deviation_curve(modification, pair, "gear", 51)
    assert np.all(np.isfinite(deviation)) and np.all(deviation >= 0) and np.all(deviation <= amount_um * 1e-6 * (1 + 1e-12))
    assert np.all(np.diff(deviation) >= 0)


def test_maximum_relief_is_half_the_tip_thickness_normal_to_the_profile(pair):
    gear = pair.pinion
    expected = 0.5 * gear.tip_thickness * gear.base_radius / gear.tip_radius  # cos(alpha) = Rb / r
    assert float(maximum_relief(gear, gear.tip_radius)) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize(
    "build, parameter, message",
    [
        (lambda p: ProfileModification(tip_relief=Relief(-1e-6, 0.4)), "tip_relief", r"must be a finite length >= 0; got -1e-06 m"),
        (lambda p: ProfileModification(tip_relief=Relief(1e-6, 0.4, shape="cubic")), "tip_relief_shape", r"must be one of linear, parabolic; got 'cubic'"),
        (lambda p: ProfileModification(tip_relief=Relief(1e-6)), "tip_relief_start", r"must be given with tip_relief"),
        (lambda p: ProfileModification(root_relief=Relief(1e-6, 0.4, start_given_as="radius")), "root_relief_start", r"must be given as one of roll_angle, diameter, length; got 'radius'"),
        (lambda p: ProfileModification(slope_error=float("nan")), "slope_error", r"must be a finite length; got nan m"),
        (lambda p: ProfileModification(measured=MeasuredDeviation([0.3, 0.4, 0.35], [0, 0, 0])), "deviation_roll_angle", r"must be strictly monotonic; got 22.92 deg then 20.05 deg \(points 2 and 3\)"),
        (lambda p: ProfileModification(measured=MeasuredDeviation([0.3, 0.4], [0, float("inf")])), "deviation", r"must be finite"),
        (lambda p: ProfileModification(measured=MeasuredDeviation([0.3, 0.4], [0, 1e-6, 2e-6])), "deviation", r"must hold one value per point"),
        (lambda p: ProfileModification(measured=MeasuredDeviation([0.3], [0])), "deviation_roll_angle", r"must hold at least 2 points; got 1"),
    ],
)
def test_rules_that_need_no_pair(build, parameter, message, pair):
    """Checked when the modification is built (no gear named yet) and again against the pair (the gear named)."""
    with pytest.raises(GearInputError, match=rf"^{parameter}: {message}") as info:
        build(pair)
    assert info.value.parameter == parameter


def test_rules_that_need_the_pair(pair):
    sap, tip = active_profile(pair, "pinion")
    outside = ProfileModification(tip_relief=Relief(RELIEF, sap - 0.05))
    with pytest.raises(GearInputError, match=r"^pinion\.tip_relief_start: must lie on the active profile, roll angle .* got .* deg roll angle"):
        gear_deviation(outside, pair, "pinion", [sap])
    too_long = ProfileModification(tip_relief=Relief(RELIEF, 0.02, "length"))  # 20 mm of a 16 mm path
    with pytest.raises(GearInputError, match=r"^gear\.tip_relief_start: must lie on the active profile.*length 20 mm from the tip"):
        pair_separation(pair, [pair.start_of_contact], None, too_long)
    inside_base = ProfileModification(tip_relief=Relief(RELIEF, 0.9 * 2 * pair.pinion.base_radius, "diameter"))
    with pytest.raises(GearInputError, match=r"^pinion\.tip_relief_start: diameter .* lies inside the base circle"):
        gear_deviation(inside_base, pair, "pinion", [sap])
    deep = ProfileModification(tip_relief=Relief(2e-3, tip - 0.01))  # 2 mm: the tip is 2.39 mm thick, at most 1.06 mm per flank
    with pytest.raises(GearInputError, match=r"^pinion\.tip_relief: must be at most half the tooth's thickness .* got 2000 µm"):
        gear_deviation(deep, pair, "pinion", [sap])
    off_table = ProfileModification(measured=MeasuredDeviation([sap, tip + 0.1], [0.0, 1e-6]))
    with pytest.raises(GearInputError, match=r"^pinion\.deviation_roll_angle: must lie on the active profile"):
        gear_deviation(off_table, pair, "pinion", [sap])
    with pytest.raises(ValueError, match=r"which must be one of \('pinion', 'gear'\); got 'wheel'"):
        active_profile(pair, "wheel")
