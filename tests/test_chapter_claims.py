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
