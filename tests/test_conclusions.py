"""The report's concluding remarks (Chapter IV) as tests on computed results.

Remarks 1-3 describe the model itself and are not checks. Each remark the
model can check is tested on nasa-baseline sweeps: the report's §III.3
system, with its mean mesh stiffness 3.5355e6 lb/in.  Where gearlib does not
reproduce a remark, the test is an expected failure that records the
measured numbers (the parametric study chapter discusses them).  The
"measured" comments are gearlib's values on the 53-speed grid below, with
nasa-baseline-computed's (gearlib's own stiffness) where they tell
something.
"""

import warnings

import numpy as np
import pytest

from gearlib.case import load_case
from gearlib.study import parameter_study, speed_sweep

LBF, INCH = 4.4482216152605, 0.0254
SPEEDS = np.linspace(1000, 14000, 53)


@pytest.fixture(scope="module")
def case():
    return load_case("nasa-baseline")


@pytest.fixture(scope="module")
def baseline(case):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return speed_sweep(case.gear_system(), SPEEDS)


def peak_factors(results):
    return {value: sweep.peaks[0].dynamic_factor for value, sweep in results.items()}


def peak_speeds(results):
    return {value: sweep.peaks[0].speed_rpm for value, sweep in results.items()}


def test_remark_4_and_12_finer_pitch_lowers_the_dynamic_factor(case):
    """4: loading depends much on the contact ratio. 12: finer pitch (higher contact ratio), lower factor."""
    results = parameter_study(case, "diametral_pitch", [6, 8, 10, 12], SPEEDS)
    factors = list(peak_factors(results).values())  # measured: 3.61, 3.40, 3.25, 3.00 (computed stiffness: 3.57, 3.50, 3.27, 3.12)
    assert all(a > b for a, b in zip(factors, factors[1:]))
    assert factors[0] - factors[-1] > 0.2


def test_remark_5_separation_in_the_double_contact_region(case, baseline):
    pts = case.pair.line_of_action_points
    double = baseline.roll_angle * case.pair.pinion.base_radius <= pts["B"] + 1e-12
    separated = baseline.separation
    assert separated.any()
    share = separated[:, double].sum() / separated.sum()  # measured: 0.874
    assert share >= 0.8


def test_remark_6_rise_to_resonance_then_fall(baseline):
    main = baseline.peaks[0]
    below = baseline.dynamic_factor[baseline.speed_rpm < 0.5 * main.speed_rpm]
    above = baseline.dynamic_factor[baseline.speed_rpm > 1.3 * main.speed_rpm]
    assert main.dynamic_factor > below.max() and main.dynamic_factor > above.max()
    tail = baseline.dynamic_factor[baseline.speed_rpm > main.speed_rpm]
    assert np.all(np.diff(tail[tail.size // 3:]) < 0.02)  # falling steadily well above it
    assert above.max() < 0.6 * main.dynamic_factor


@pytest.mark.xfail(reason="gearlib: at the main resonance the largest tooth load lies near C (22-24 deg on a path "
                   "of 12.4-29.3 deg), not near the tips A or D", strict=True)
def test_remark_7_dynamic_factor_largest_near_the_tooth_tip(case, baseline):
    k = int(np.argmax(baseline.dynamic_factor))
    roll = baseline.tooth_roll_angle * case.pair.pinion.base_radius
    pts = case.pair.line_of_action_points
    j = int(np.argmax(baseline.tooth_load[k]))
    assert roll[j] > pts["C"] + 0.5 * (pts["D"] - pts["C"]) or roll[j] < pts["A"] + 0.5 * (pts["B"] - pts["A"])


def test_remark_8_load_has_a_minor_effect(case):
    results = parameter_study(case, "transmitted_load", np.array([500, 1000, 2000, 4000]) * LBF, SPEEDS)
    factors = np.array(list(peak_factors(results).values()))  # measured: a few per cent apart
    assert factors.max() / factors.min() < 1.1


def test_remark_8_dynamic_factor_decreases_with_load(case):
    """Measured: 3.403, 3.398, 3.394, 3.389 for 500, 1000, 2000, 4000 lbf, all at 7500 rpm: a steady decrease
    of 0.4 %.  The report's mean stiffness holds at every load (gearlib.case.Case.mesh_stiffness), so only
    the curve's shape changes with the load.  On nasa-baseline-computed, whose mean stiffens with the load
    (the contact term, W^0.1), the peak moves across the grid and there is no steady decrease: 3.43, 3.50,
    3.37, 3.43 (an expected failure before the report's stiffness was used, issue 14)."""
    results = parameter_study(case, "transmitted_load", np.array([500, 1000, 2000, 4000]) * LBF, SPEEDS)
    factors = list(peak_factors(results).values())
    assert all(a > b for a, b in zip(factors, factors[1:]))


def test_remark_9_damping_matters_most_near_resonance(case):
    results = parameter_study(case, "mesh_damping_ratio", [0.05, 0.15], SPEEDS)
    light, heavy = results[0.05], results[0.15]
    at_peak = light.dynamic_factor.max() - heavy.dynamic_factor.max()  # measured: 0.89 (far above: 0.0015)
    far = np.abs(light.dynamic_factor[-5:] - heavy.dynamic_factor[-5:]).max()
    assert at_peak > 0.5 and at_peak > 10 * far


def test_remark_10_stiffer_teeth_raise_the_resonance_speed(case):
    speeds = list(peak_speeds(parameter_study(case, "tooth_stiffness_scale", [0.7, 1.0, 1.4], SPEEDS)).values())
    assert speeds[0] < speeds[1] < speeds[2]  # measured: 6250, 7500, 8750 rpm


@pytest.mark.xfail(reason="measured peak factors 3.415 (x0.7), 3.398 (x1.0), 3.469 (x1.4): the resonance moves up, "
                   "the peak barely changes", strict=True)
def test_remark_10_stiffer_teeth_lower_the_dynamic_factor(case):
    factors = list(peak_factors(parameter_study(case, "tooth_stiffness_scale", [0.7, 1.0, 1.4], SPEEDS)).values())
    assert factors[0] > factors[1] > factors[2]


def test_remark_11_shafts_have_a_minimal_effect(case):
    results = parameter_study(case, "shaft_stiffness", np.array([5000, 10081, 25000]) * LBF * INCH, SPEEDS[::2])
    factors = np.array(list(peak_factors(results).values()))
    assert factors.max() / factors.min() < 1.01


@pytest.mark.xfail(reason="measured peak factors 3.448 (gear inertia x0.5), 3.398 (x1.0), 3.499 (x1.5): "
                   "not a steady rise with heavier gears in gearlib", strict=True)
def test_remark_11_greater_inertia_greater_dynamic_effect(case):
    factors = list(peak_factors(parameter_study(case, "gear_inertia_scale", [0.5, 1.0, 1.5], SPEEDS)).values())
    assert factors[0] < factors[1] < factors[2]
