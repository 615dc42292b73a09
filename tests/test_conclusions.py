"""The report's concluding remarks (Chapter IV) as tests on computed results.

Remarks 1-3 describe the model itself and are not checks.  Each remark the
model can check is tested on two-way sweeps of nasa-baseline, the report's
§III.3 system with its mean mesh stiffness 3.5355e6 lb/in, through
:mod:`gearlib.conclusions` (the same functions give the discussion chapter's
verdicts).  A claim about the dynamic factor is read as the report's
figures show it: the peak swept up, the peak of the envelope (the upper
branch where two solutions coexist), and, for remarks 10 and 11 (Figures
III.9, III.10), the response at equal speeds below the main resonance.
Where gearlib does not reproduce a remark, the test is a strict expected
failure that records the measured numbers.  "Measured" comments are
gearlib's values on the 105-speed grid below (125 rpm apart).
"""

import dataclasses
import warnings

import numpy as np
import pytest

from gearlib import conclusions
from gearlib.case import load_case
from gearlib.study import parameter_study, speed_sweep

LBF, INCH = 4.4482216152605, 0.0254
SPEEDS = np.linspace(1000, 14000, 105)


@pytest.fixture(scope="module")
def case():
    return load_case("nasa-baseline")


@pytest.fixture(scope="module")
def baseline(case):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return speed_sweep(case.gear_system(), SPEEDS)


@pytest.fixture(scope="module")
def study(case):
    """``study(parameter, values)``: the parameter study, computed once per module."""
    cache = {}

    def run(parameter, values, speeds=SPEEDS):
        key = (parameter, tuple(np.atleast_1d(values).tolist()), speeds.size)
        if key not in cache:
            cache[key] = parameter_study(case, parameter, values, speeds)
        return cache[key]

    return run


def test_remark_4_and_12_finer_pitch_lowers_the_dynamic_factor(study):
    """4: loading depends much on the contact ratio. 12: finer pitch (higher contact ratio), lower factor.
    Measured: swept up 3.68, 3.48, 3.25, 3.12; upper branch 5.94, 5.92, 5.84, 5.79 (Pd 6, 8, 10, 12)."""
    four, twelve = conclusions.remark_4_and_12(study("diametral_pitch", [6, 8, 10, 12]))
    assert four.holds, four.text
    assert twelve.holds, twelve.text


def test_remark_5_separation_in_the_double_contact_region(case, baseline):
    verdict = conclusions.remark_5(case, baseline)  # measured: 0.82 of the separated points
    assert verdict.holds, verdict.text


def test_remark_6_rise_to_resonance_then_fall(baseline):
    verdict = conclusions.remark_6(baseline)
    assert verdict.holds, verdict.text
    tail = baseline.dynamic_factor[baseline.speed_rpm > 1.3 * baseline.bands[0][1]]
    assert np.all(np.diff(tail) < 0.02)  # falling steadily above the band


@pytest.fixture(scope="module")
def critical_speeds(case):
    """gearlib.modal's critical speeds of the report's §III.3 system: the report prints "the first three system
    critical speeds were: 89.6 rpm, 179.1 rpm, and 8688 rpm" (§III.3, just before §III.3.1)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        critical = case.gear_system().modal().critical_speeds
    assert np.all(np.abs(critical - [89.6, 179.1, 8688]) <= [0.05, 0.05, 1.0]), critical   # the printed digits
    return critical


def test_remark_6_peaks_where_the_mesh_mode_is(baseline, critical_speeds):
    """6 with the critical speeds, on this module's grid: swept up (the report's curve), the highest peak is the
    first harmonic of the mesh frequency meeting mode 3, the mesh mode, bent below its 8688 rpm by separation
    (measured 3.48 at 7375 rpm, 0.85 of it); the envelope's peak is the same mode on the upper branch, where it
    folds (5.92 at 4750 rpm).  With the critical speeds doubled no mode lies under the peak and it fails."""
    verdict = conclusions.remark_6(baseline, critical_speeds)
    assert verdict.holds, verdict.text
    up, envelope = verdict.numbers["up_peak"], verdict.numbers["envelope_peak"]
    assert (up.mode, up.harmonic, up.branch) == (3, 1, "up") and 0.75 <= up.critical_ratios[-1] < 1.0
    assert (envelope.mode, envelope.harmonic, envelope.branch) == (3, 1, "down") and envelope.band is not None
    assert not conclusions.remark_6(baseline, 2 * critical_speeds).holds


def test_remark_7_read_both_ways(case, baseline):
    """Remark 7 (report Chapter IV): "The dynamic factor is largest for contact points near the tooth tip."  Figure
    III.5's axis (§III.3.1): "the dynamic factor, defined by the ratio of the dynamic load to the static load", at each
    of 121 contact positions.  Read over the static load W the largest tooth load lies between B and C (measured: at
    0 % of the speeds near a tip; 22.1 deg of roll at 4750 rpm, C at 22.4): not reproduced.  Read over the static load
    that tooth carries at its position, it lies near a tip (measured: 67 % of the speeds; at A, 12.4 deg, at the
    envelope's peak): the remark holds."""
    over_w, over_tooth = conclusions.remark_7_readings(case, baseline)
    assert not over_w.holds, over_w.text
    assert over_w.numbers["share_near_tip"] < 0.1
    assert over_tooth.holds, over_tooth.text
    assert over_tooth.numbers["share_near_tip"] > 0.5
    a, b = (np.degrees(case.pair.roll_angles[k]) for k in "AB")
    assert a <= over_tooth.numbers["roll_deg_at_peak"] < a + 0.5 * (b - a)


@pytest.mark.xfail(reason="gearlib: at the envelope's peak the largest tooth load lies between B and C, not near "
                   "the tips A or D", strict=True)
def test_remark_7_dynamic_factor_largest_near_the_tooth_tip(case, baseline):
    verdict = conclusions.remark_7(case, baseline)
    assert verdict.holds, verdict.text


def test_remark_8_load_has_a_minor_effect_and_the_factor_falls_with_load(study):
    """Measured, 500, 1000, 2000, 4000 lbf: swept up 3.486, 3.481, 3.477, 3.473 (0.4 %, falling); the upper
    branch 6.05, 5.92, 5.82, 4.69: at 4000 lbf the backlash is small beside the tooth deflection and the
    back flanks strike, which caps the upper branch."""
    verdict = conclusions.remark_8(study("transmitted_load", np.array([500, 1000, 2000, 4000]) * LBF))
    assert verdict.holds, verdict.text


def test_remark_8_why_a_perfect_involute_mesh_is_nearly_load_invariant(case):
    """The equations are homogeneous in load and deflection: the mesh force is k(t) x + c x' where
    x > 0 and nothing where the teeth part at x = 0, and the friction torques are per unit mesh load.
    Scaling the load and the backlash together scales the whole response, so the dynamic factor
    depends on the load only through the backlash (back-flank strikes) and the stiffness curve's
    shape (the Hertzian term; the report's mean stiffness is held).  A profile deviation, a length
    that does not scale with the load, breaks this (issue 16)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        system = case.gear_system()
    speeds = np.array([3000.0, 5000.0, 6000.0, 7500.0, 12000.0])
    base = speed_sweep(system, speeds)
    tripled = speed_sweep(dataclasses.replace(system, transmitted_load=3 * system.transmitted_load, backlash=3 * system.backlash), speeds)
    assert base.separated.any()
    np.testing.assert_allclose(tripled.dynamic_factor, base.dynamic_factor, rtol=1e-8)
    np.testing.assert_allclose(tripled.dynamic_load, 3 * base.dynamic_load, rtol=1e-8, atol=1e-8 * system.transmitted_load)


def test_remark_9_damping_matters_most_near_resonance(case, study, baseline):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        frictionless = speed_sweep(dataclasses.replace(case, lubrication_options=case.lubrication_options | {"model": "none"}).gear_system(), SPEEDS)
    verdict = conclusions.remark_9(study("mesh_damping_ratio", [0.05, 0.15]), baseline, frictionless)
    assert verdict.holds, verdict.text  # measured: the envelope's peak 7.06 -> 2.56


def test_remark_10_stiffer_teeth_raise_the_resonance_speed(study):
    speed, _, _ = conclusions.remark_10(study("tooth_stiffness_scale", [0.7, 1.0, 1.4]))
    assert speed.holds, speed.text  # measured: swept up 6250, 7375, 8750 rpm; upper branch 4000, 4750, 5500 rpm


def test_remark_10_stiffer_teeth_lower_the_dynamic_factor_at_equal_speeds(study):
    """Figure III.9 compares whole curves: below the main resonance a stiffer mesh is further from its
    resonance at a given speed.  Measured, mean up to 3875 rpm: 1.84, 1.66, 1.61 (x0.7, x1.0, x1.4)."""
    _, at_equal_speeds, _ = conclusions.remark_10(study("tooth_stiffness_scale", [0.7, 1.0, 1.4]))
    assert at_equal_speeds.holds, at_equal_speeds.text


@pytest.mark.xfail(reason="measured peak factors swept up 3.415, 3.481, 3.469 and on the upper branch 5.86, 5.92, "
                   "6.00 (x0.7, x1.0, x1.4): the resonance moves up, its peak does not fall", strict=True)
def test_remark_10_stiffer_teeth_lower_the_peak_dynamic_factor(study):
    _, _, peaks = conclusions.remark_10(study("tooth_stiffness_scale", [0.7, 1.0, 1.4]))
    assert peaks.holds, peaks.text


def test_remark_11_shafts_have_a_minimal_effect(study):
    minimal, _, _ = conclusions.remark_11(study("shaft_stiffness", np.array([5000, 10081, 25000]) * LBF * INCH),
                                          study("gear_inertia_scale", [0.5, 1.0, 1.5]))
    assert minimal.holds, minimal.text  # measured: 5.925, 5.919, 5.904


def test_remark_11_greater_inertia_greater_dynamic_effect_at_equal_speeds(study):
    """Figure III.10 compares whole curves: heavier gears lower the mesh resonance, so at a given speed below
    it the response is larger.  Measured, mean up to 3750 rpm: 1.54, 1.64, 1.84 (x0.5, x1.0, x1.5)."""
    _, at_equal_speeds, _ = conclusions.remark_11(study("shaft_stiffness", np.array([5000, 10081, 25000]) * LBF * INCH),
                                                  study("gear_inertia_scale", [0.5, 1.0, 1.5]))
    assert at_equal_speeds.holds, at_equal_speeds.text


@pytest.mark.xfail(reason="measured peak factors swept up 3.508, 3.481, 3.499 and on the upper branch 5.93, 5.92, "
                   "5.92 (gear inertia x0.5, x1.0, x1.5): the peaks do not rise with heavier gears", strict=True)
def test_remark_11_greater_inertia_greater_peak_dynamic_factor(study):
    _, _, peaks = conclusions.remark_11(study("shaft_stiffness", np.array([5000, 10081, 25000]) * LBF * INCH),
                                        study("gear_inertia_scale", [0.5, 1.0, 1.5]))
    assert peaks.holds, peaks.text
