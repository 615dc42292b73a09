"""The chapters' claims held to one computation (issue 27).

Each test recomputes what two chapters print about the same system and
checks that they come from the same function and agree, or checks a
definition the chapters state.  The system is nasa-baseline at 1000 lbf,
the report's §III.3 system (critical speeds 89.6, 179.1 and 8688 rpm,
report §III.3).
"""

import warnings
from dataclasses import replace

import numpy as np
import pytest

from gearlib import conclusions
from gearlib.case import load_case
from gearlib.dynamics import steady_state
from gearlib.study import name_peaks, parameter_study, speed_sweep

LBF = 4.4482216152605
CHAPTER_GRID = np.linspace(500, 16000, 125)            # chapters 5 and 7 (notebooks/05, 07)
EXERCISE_GRID = np.arange(1000.0, 4601.0, 100.0)       # chapter 4, Exercise 2 (notebooks/04)


@pytest.fixture(scope="module")
def case():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return replace(load_case("nasa-baseline"), transmitted_load=1000 * LBF)


@pytest.fixture(scope="module")
def system(case):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return case.gear_system()


@pytest.fixture(scope="module")
def base(system):
    return speed_sweep(system, CHAPTER_GRID)


def test_the_two_dynamic_factors(system):
    """Chapter 4's definitions: the mesh-force factor is the report's dynamic factor (§III.3.1, "the ratio of
    dynamic load to static load"), the tooth-load factor the largest load on one tooth pair over W; in
    double contact two pairs share the mesh force, so the tooth's is the smaller.  Measured at 7400 rpm
    (Figure III.3): 3.46 and 2.00."""
    r = steady_state(system, 7400)
    assert r.mesh_force_factor == r.dynamic_factor == pytest.approx(r.dynamic_load.max() / r.static_load)
    assert r.tooth_load_factor == pytest.approx(r.tooth_load.max() / r.static_load)
    assert 1.0 < r.tooth_load_factor < r.mesh_force_factor - 1.0


def test_sweep_tooth_load_factor_is_the_responses(system, base):
    k = int(np.flatnonzero(base.speed_rpm == 3000)[0])
    assert base.tooth_load_factor[k] == pytest.approx(base.tooth_load[k].max() / base.static_load)
    assert np.all(base.tooth_load_factor <= base.mesh_force_factor + 1e-12)


def test_peaks_named_by_mode_harmonic_and_branch(system, base):
    """Report §III.3.1: the major peak at the natural frequency, the second "about half the system natural
    frequency".  Swept up, the highest peak is the mesh mode's first harmonic, bent below 8688 rpm by
    separation; the hump near half of it is the second harmonic, where both sweeps find one solution; the
    envelope's highest peak is on the upper branch, where it folds."""
    critical = system.modal().critical_speeds
    up = name_peaks(base.up, critical, base.up.peaks[:1])[0]
    assert (up.mode, up.harmonic, up.branch) == (3, 1, "up") and 0.75 < up.critical_ratios[-1] < 1.0
    named = name_peaks(base, critical)
    second = [p for p in named if p.harmonic == 2]
    assert second and 4000 <= second[0].speed_rpm <= 4500 and second[0].branch == "both"
    top = named[0]
    assert top.branch == "down" and top.band is not None and top.speed_rpm == top.band[0] and top.harmonic == 1
    assert conclusions.remark_6(base, critical).holds


def test_remark_7_readings_of_figure_iii_5(case, base):
    """Report §III.3.1 (Figure III.5: "the dynamic factor, defined by the ratio of the dynamic load to the static
    load") and remark 7 ("largest for contact points near the tooth tip"): read over the static tooth load at
    each position it holds; read over W it does not (the largest tooth load lies between B and C)."""
    over_w, over_tooth = conclusions.remark_7_readings(case, base)
    assert not over_w.holds, over_w.text
    assert over_tooth.holds, over_tooth.text


def test_chapter_4_exercise_2_and_figure_iii_8_agree(system):
    """Chapter 4's Exercise 2 (1000-4600 rpm) and Figure III.8 of chapter 5 (500-16000 rpm) sweep the same system at a
    mesh damping ratio of 0.05: at the speeds both grids hold, the envelopes are the same numbers."""
    light = replace(system, mesh_damping_ratio=0.05)
    short, full = speed_sweep(light, EXERCISE_GRID), speed_sweep(light, CHAPTER_GRID)
    common = np.intersect1d(EXERCISE_GRID, CHAPTER_GRID)
    assert common.size >= 7
    a = short.dynamic_factor[np.isin(short.speed_rpm, common)]
    b = full.dynamic_factor[np.isin(full.speed_rpm, common)]
    np.testing.assert_allclose(a, b, rtol=2e-3)


def test_damping_claims_of_chapters_5_and_7(case):
    """The damping player (chapter 5) and the discussion's Exercise 1 (chapter 7) print conclusions.damping_peaks.
    While the teeth separate (a band of two solutions), the peak swept up hardly moves with damping: the
    separation ends the branch, not the damping (measured 3.50 at 0.02, 3.48 at 0.10); once no band is
    left, more damping lowers it (2.78 at 0.14, 2.20 at 0.20)."""
    peaks = conclusions.damping_peaks(parameter_study(case, "mesh_damping_ratio", [0.02, 0.10, 0.14, 0.20], CHAPTER_GRID))
    assert abs(peaks[0.02]["up"][1] - peaks[0.10]["up"][1]) < 0.1
    assert peaks[0.02]["band"] > 0 and peaks[0.10]["band"] > 0 and peaks[0.14]["band"] == 0
    assert peaks[0.14]["up"][1] > peaks[0.20]["up"][1] + 0.3


@pytest.mark.parametrize("rpm", [1000, 10000])
def test_figure_ii_17_caption(rpm):
    """Chapter 3's caption of Figure II.17 (Buckingham's Eq. II.58 along A-D, nasa-baseline, speeds 1000 and
    10000 rpm as the chapter's parameters): at 1000 rpm the coefficient is largest at P (within one position of
    the grid, where Eq. II.58 has its limit 0.05) and reaches the model's minimum on each side of P, between A
    and B and between C and D; at 10000 rpm the minimum lies within 1° of P and the largest is at the ends of
    the path, above 0.05."""
    from gearlib.lubrication import buckingham_minimum, friction_extremes, lubrication_cycle

    case = load_case("nasa-baseline")
    lub = lubrication_cycle(case.mesh_cycle(), rpm, **(case.lubrication_options | {"model": "buckingham"}))
    ext = friction_extremes(lub)
    roll = {k: np.degrees(v) for k, v in case.pair.roll_angles.items()}
    before, after = ext["smallest_roll_deg"]
    assert ext["smallest"] == pytest.approx(buckingham_minimum()[1], rel=1e-3)
    if rpm == 1000:
        assert ext["largest_point"] == "P"
        assert abs(ext["largest_roll_deg"] - roll["P"]) <= ext["step_deg"]
        assert ext["largest"] == pytest.approx(0.05, abs=2e-3)
        assert roll["A"] < before < roll["B"] and roll["C"] < after < roll["D"]
        assert max(ext["at_ends"]) < 0.5 * ext["largest"]
    else:
        assert ext["largest_point"] in ("A", "D") and min(ext["at_ends"]) > 0.05
        assert max(ext["smallest_from_pitch_deg"]) < 1.0


def test_chapter_6_above_agma_1927_with_the_teeth_in_contact(case, system, base):
    """Chapter 6 (notebooks/06_comparison.ipynb, its grid is CHAPTER_GRID): at 1000 and 3000 rpm gearlib's envelope lies
    above the AGMA 1927 (Ross) factor, Eq. (III.17), with the teeth in contact and one solution both ways; 3000 rpm is a
    peak where the third harmonic of the mesh frequency meets the mesh mode (8688 rpm / 3), 1000 rpm lies near the ninth
    (965 rpm); read as the tooth-load factor gearlib is below the formula at both.  At 10000 rpm the formula is above."""
    from gearlib.study import above_formula

    ross = case.ratings(CHAPTER_GRID)["agma_ross"]["load_ratio"]
    table = above_formula(base, ross, system.modal().critical_speeds, (1000, 3000, 10000))
    low, mid, high = table.itertuples()
    for row in (low, mid):
        assert row.exceeds and not row.separated and not row.coexist and not row.back_side and row.branch == "both"
        assert row.mode == 3 and row.tooth_load_factor < row.formula
    assert (low.harmonic, mid.harmonic) == (9, 3) and mid.on_peak and not low.on_peak
    assert not high.exceeds


def test_chapter_6_backlash_matters_only_where_the_back_flanks_strike(case, system, base):
    """Chapter 6: half and double the preset's assumed 0.004 in backlash (nasa-baseline's [mesh] backlash), both within
    gearlib.plausibility's typical range (at most 0.1 module).  Doubled, nothing changes (the back flanks never strike
    at 0.004 in); halved, they strike at the envelope's peak (4750 rpm, the upper branch), which falls; every speed that
    changes is one where the teeth separate, and 1000 and 3000 rpm do not change."""
    from gearlib.plausibility import RELATIVE_RANGES
    from gearlib.study import backlash_effect, backlash_study

    b = system.backlash
    assert b == pytest.approx(0.004 * 0.0254)
    module = case.pair.pinion.module
    sweeps = backlash_study(system, CHAPTER_GRID, (b / 2, b, 2 * b))
    effect = backlash_effect(sweeps, b, module)
    half, same, double = effect.itertuples()
    assert same.peak == pytest.approx(base.peaks[0].dynamic_factor) and same.changed_speeds == 0
    assert double.changed_speeds == 0 and double.back_side_speeds == 0 and same.back_side_speeds == 0
    assert half.back_side_speeds >= 1 and half.peak < same.peak and half.largest_change_rpm == same.peak_rpm
    limits = RELATIVE_RANGES["backlash_per_module"]
    assert limits.typical_low <= half.backlash_modules < double.backlash_modules <= limits.typical_high
    changed = np.abs(sweeps[b / 2].dynamic_factor - base.dynamic_factor) > 1e-6
    assert np.all(base.separated[changed])
    k = np.isin(CHAPTER_GRID, (1000, 3000))
    np.testing.assert_array_equal(sweeps[b / 2].dynamic_factor[k], base.dynamic_factor[k])
    with pytest.raises(ValueError, match="reference"):
        backlash_effect(sweeps, 3 * b, module)
