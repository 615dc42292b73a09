"""The shipped §III.3 presets: the report's system (nasa-baseline, its mean mesh stiffness
3.5355e6 lb/in) and the same system on gearlib's own stiffness (nasa-baseline-computed).

``[mesh] stiffness`` is the system's mean mesh stiffness everywhere: gearlib's
computed curve keeps its shape and is scaled to it (gearlib.case.Case,
gearlib.mesh.mesh_cycle's ``stiffness_scale``) for the dynamics, the modal
analysis and the study.
"""

import json
import tomllib
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gearlib.case import CaseError, format_summary, load_case, loads_case, preset_names, preset_text
from gearlib.cli import EXIT_BAD_INPUT, main
from gearlib.dynamics import steady_state
from gearlib.mesh import mesh_cycle
from gearlib.plausibility import PlausibilityWarning
from gearlib.study import parameter_study, speed_sweep, vary

LBF, INCH = 4.4482216152605, 0.0254
LBF_PER_IN = LBF / INCH
REPORT_MESH_STIFFNESS = 3.5355e6 * LBF_PER_IN  # report §III.3's list: "Stiffness: 3.5355 x 10^6 lb/in" [N/m]


def quiet(function, *args, **kwargs):
    """Call without the friction model's validity notes (tested in tests/test_lubrication.py)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return function(*args, **kwargs)


@pytest.fixture(scope="module")
def report():
    return quiet(load_case, "nasa-baseline")


@pytest.fixture(scope="module")
def computed():
    return quiet(load_case, "nasa-baseline-computed")


def run(capsys, *args):
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


# --- the two presets ------------------------------------------------------------------------


def test_both_presets_are_shipped():
    assert {"nasa-baseline", "nasa-baseline-computed"} <= set(preset_names())


def test_the_presets_differ_only_in_the_mesh_stiffness():
    """nasa-baseline-computed is nasa-baseline without [mesh] stiffness (and its own title)."""
    report, computed = (tomllib.loads(preset_text(name)) for name in ("nasa-baseline", "nasa-baseline-computed"))
    assert report["mesh"].pop("stiffness") == 3.5355e6  # [report] §III.3, lb/in (the preset's units are "US")
    assert report.pop("title") != computed.pop("title")
    assert report == computed


def test_the_report_preset_marks_its_stiffness_from_the_report():
    line = next(line for line in preset_text("nasa-baseline").splitlines() if line.startswith("stiffness ="))
    assert "[report]" in line and "§III.3" in line


def test_report_critical_speeds_from_the_preset(report):
    """Report §III.3 (with §III.2's average mesh stiffness): "the first three system critical speeds were
    89.6 rpm, 179.1 rpm, and 8688 rpm", from nasa-baseline's own modal analysis.

    Tolerance: the printed digits for the two shaft modes (+-0.05 rpm); the mesh mode is printed to the
    rpm, and the inertias it rests on to four digits (0.02947 in lb s^2: +-1.7e-4), which move it by
    +-0.7 rpm, so 1e-4 (0.87 rpm).  gearlib: 89.557, 179.143, 8688.74 rpm.
    """
    speeds = report.gear_system().modal().critical_speeds
    assert speeds[0] == pytest.approx(89.6, abs=0.05)
    assert speeds[1] == pytest.approx(179.1, abs=0.05)
    assert speeds[2] == pytest.approx(8688, rel=1e-4)


def test_computed_preset_is_gearlibs_stiffness(computed):
    """gearlib's own curve: about 2.765e6 lb/in, 22 % below the report's (the preset's comment), so the
    mesh-mode critical speed falls with the square root of the stiffness (8688.7 rpm x sqrt(0.782))."""
    system = computed.gear_system()
    assert computed.stiffness_scale == 1.0
    assert system.mesh.mean == pytest.approx(2.765e6 * LBF_PER_IN, rel=1e-3)
    assert system.mesh.mean == computed.mesh_cycle().mean_mesh_stiffness
    assert system.modal().critical_speeds[2] == pytest.approx(7684, abs=0.5)  # as the preset's comment and the README say
    report_speed = computed.gear_system().modal(REPORT_MESH_STIFFNESS).critical_speeds[2]
    assert system.modal().critical_speeds[2] == pytest.approx(report_speed * np.sqrt(system.mesh.mean / REPORT_MESH_STIFFNESS), rel=2e-3)


# Self-regression: nasa-baseline's dynamic factors before issue 14 (commit 2f291d6, when the preset
# had no [mesh] stiffness and so ran on gearlib's computed curve), now nasa-baseline-computed's.
BEFORE_ISSUE_14 = {1000.0: 1.500759804053694, 3000.0: 1.7800128664666113, 6500.0: 3.4982610908434615, 7600.0: 2.7402457820789015}
BEFORE_ISSUE_14_MEAN = 484196674.21586806  # N/m, gearlib's computed mean of the §III.3 gears at 1000 lbf


@pytest.mark.parametrize("rpm", list(BEFORE_ISSUE_14))
def test_computed_preset_is_unchanged(computed, rpm):
    system = computed.gear_system()
    assert system.mesh.mean == pytest.approx(BEFORE_ISSUE_14_MEAN, rel=1e-12)
    assert steady_state(system, rpm).dynamic_factor == pytest.approx(BEFORE_ISSUE_14[rpm], rel=1e-9)


# --- the scaled curve -----------------------------------------------------------------------


def test_the_scaled_curve_keeps_its_shape_and_takes_the_given_mean(report, computed):
    scaled, model = report.mesh_cycle(), computed.mesh_cycle()
    k, k0 = scaled.mesh_stiffness, model.mesh_stiffness
    assert scaled.mean_mesh_stiffness == pytest.approx(REPORT_MESH_STIFFNESS, rel=1e-12)
    assert k.max() / k.min() == pytest.approx(k0.max() / k0.min(), rel=1e-12)
    np.testing.assert_allclose(k, report.stiffness_scale * k0, rtol=1e-12)
    assert report.stiffness_scale == pytest.approx(REPORT_MESH_STIFFNESS / model.mean_mesh_stiffness, rel=1e-12)
    assert scaled.computed_mean_mesh_stiffness == pytest.approx(model.mean_mesh_stiffness, rel=1e-12)
    # Without profile errors the load shares do not depend on a uniform scale; the deflection does.
    np.testing.assert_allclose(scaled.load_share, model.load_share, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(scaled.transmission_error, model.transmission_error / report.stiffness_scale, rtol=1e-12)


def test_dynamics_and_modal_use_the_scaled_curve(report):
    system = report.gear_system()
    np.testing.assert_allclose(system.mesh.stiffness, report.mesh_cycle().mesh_stiffness, rtol=1e-12)
    assert system.mesh.mean == pytest.approx(REPORT_MESH_STIFFNESS, rel=1e-12)
    np.testing.assert_allclose(system.mesh.pair_stiffness.sum(axis=0), system.mesh.stiffness, rtol=1e-12)
    np.testing.assert_allclose(system.modal().critical_speeds, system.modal(REPORT_MESH_STIFFNESS).critical_speeds, rtol=1e-12)


def test_the_given_mean_holds_whatever_else_changes(report):
    """Load, damping, shafts and gear inertias (gearlib.study.vary) keep the given mean; so does a case changed
    by dataclasses.replace (the explorers' load and backlash)."""
    import dataclasses

    for parameter, value in [("transmitted_load", 4000 * LBF), ("transmitted_load", 500 * LBF), ("mesh_damping_ratio", 0.05),
                             ("shaft_stiffness", 2000.0), ("gear_inertia_scale", 1.5)]:
        variant = quiet(vary, report, parameter, value)
        assert variant.gear_system().mesh.mean == pytest.approx(REPORT_MESH_STIFFNESS, rel=1e-12), parameter
    backlash = dataclasses.replace(report, pair=dataclasses.replace(report.pair, backlash_allowance=0.008 * INCH))
    assert backlash.gear_system().mesh.mean == pytest.approx(REPORT_MESH_STIFFNESS, rel=1e-12)


def test_tooth_stiffness_scale_multiplies_the_given_mean(report, computed):
    """The given stiffness is the base and the study's scale still scales it: exactly value x given."""
    for value in (0.7, 1.4):
        variant = quiet(vary, report, "tooth_stiffness_scale", value)
        assert variant.mesh_stiffness == pytest.approx(value * REPORT_MESH_STIFFNESS, rel=1e-12)
        assert variant.gear_system().mesh.mean == pytest.approx(value * REPORT_MESH_STIFFNESS, rel=1e-12)
        # its shape is the computed one of the scaled modulus (the same variant of the computed preset)
        shape = quiet(vary, computed, "tooth_stiffness_scale", value).mesh_cycle().mesh_stiffness
        np.testing.assert_allclose(variant.mesh_cycle().mesh_stiffness / (value * REPORT_MESH_STIFFNESS), shape / shape.mean(), rtol=1e-12)


def test_diametral_pitch_carries_the_base_factor(report, computed):
    """Other teeth: the variant's computed curve times the base case's factor (given / computed mean of the base)."""
    for pitch in (6.0, 12.0):
        model = quiet(vary, computed, "diametral_pitch", pitch).mesh_cycle().mean_mesh_stiffness
        variant = quiet(vary, report, "diametral_pitch", pitch)
        assert variant.gear_system().mesh.mean == pytest.approx(report.stiffness_scale * model, rel=1e-12)
        assert variant.stiffness_scale == pytest.approx(report.stiffness_scale, rel=1e-12)


def test_a_study_runs_on_the_given_stiffness(report):
    """parameter_study (the CLI's [sweep] parameter, the study chapter, the explorer) builds its systems through
    vary: at the base value it is the base case's sweep."""
    speeds = np.array([3000.0, 7000.0, 7500.0])
    base = speed_sweep(report.gear_system(), speeds)
    for parameter, value in [("tooth_stiffness_scale", 1.0), ("transmitted_load", report.transmitted_load), ("diametral_pitch", 8.0)]:
        study = quiet(parameter_study, report, parameter, [value], speeds)[value]
        np.testing.assert_allclose(study.dynamic_factor, base.dynamic_factor, rtol=1e-9, err_msg=parameter)


# --- the given mean with profile modifications (issue 24) -----------------------------------

# 0.0010 in of linear tip relief from 24.5 deg of roll (the nasa-gear-noise-rig preset's): deeper than these teeth
# deflect at 1000 lbf, so relieved pairs in mesh let go under the static load.
TIP_RELIEF = '\ntip_relief = "0.0010 in"\ntip_relief_start = "24.5 deg"\ntip_relief_shape = "linear"\n'
RELIEVED = {"none": (), "pinion": ("pinion",), "gear": ("gear",), "both": ("pinion", "gear")}


def relieved(name, where):
    """Preset ``name`` with TIP_RELIEF on the gears ``where`` names, read from its case-file text."""
    text = preset_text(name) + "".join(f"\n[{which}.modification]{TIP_RELIEF}" for which in where)
    return quiet(loads_case, text, f"{name} with tip relief on {'+'.join(where) or 'neither gear'}")


@pytest.mark.parametrize("where", RELIEVED.values(), ids=RELIEVED)
def test_the_dynamics_mean_is_the_given_stiffness_with_or_without_modifications(report, where):
    """[mesh] stiffness is the mean the dynamics use (GearSystem.mesh.mean, every pair in mesh touching or not),
    and so the modal analysis's, the mesh damping's (Eq. III.13) and the static deflection's, whatever the relief.
    Before issue 24 the scale was fitted to the statically loaded pairs: 6.90e8 N/m (pinion) and 7.83e8 N/m
    (both) instead of 6.19e8."""
    case = relieved("nasa-baseline", where)
    cycle, system, plain = case.mesh_cycle(), quiet(case.gear_system), report.gear_system()
    if where:
        assert not np.array_equal(cycle.loaded, cycle.in_mesh)  # a relieved pair in mesh carries no static load
    assert system.mesh.mean == pytest.approx(REPORT_MESH_STIFFNESS, rel=1e-12)
    assert cycle.mean_mesh_stiffness == pytest.approx(REPORT_MESH_STIFFNESS, rel=1e-12)
    assert case.stiffness_scale * case.computed_mean_mesh_stiffness == pytest.approx(REPORT_MESH_STIFFNESS, rel=1e-12)
    assert case.stiffness_scale == pytest.approx(report.stiffness_scale, rel=1e-12)  # a relief changes no pair stiffness
    assert system.mesh_damping == pytest.approx(plain.mesh_damping, rel=1e-12)
    assert system.static_deflection() == pytest.approx(plain.static_deflection(), rel=1e-12)
    np.testing.assert_allclose(system.modal().critical_speeds, plain.modal().critical_speeds, rtol=1e-12)


@settings(max_examples=25, deadline=None)
@given(
    amount_in=st.floats(0.0, 0.002),
    start=st.floats(0.0, 0.9),
    shape=st.sampled_from(["linear", "parabolic"]),
    slope_in=st.floats(0.0, 0.0005),
    where=st.sampled_from(list(RELIEVED.values())),
    given_lb_in=st.floats(1.5e6, 7e6),
)
def test_any_modification_keeps_the_given_mean(report, amount_in, start, shape, slope_in, where, given_lb_in):
    """Property: for any tip relief (amount, start between the start of active profile and the tip, shape) and
    slope error on either gear or both, and any given stiffness, the dynamics' mean is the given one to 1e-12."""
    import dataclasses

    from gearlib.modification import ProfileModification, Relief, active_profile, check_against_pair

    sap, tip = active_profile(report.pair, "pinion")  # the two gears are alike
    relief = Relief(amount_in * INCH, sap + start * (tip - sap), "roll_angle", shape) if amount_in > 0 else Relief()
    modification = ProfileModification(tip_relief=relief, slope_error=slope_in * INCH)
    for which in where:
        check_against_pair(modification, report.pair, which)
    given_stiffness = given_lb_in * LBF_PER_IN
    case = dataclasses.replace(report, mesh_stiffness=given_stiffness, **{f"{which}_modification": modification for which in where})
    assert case.gear_system(friction=False).mesh.mean == pytest.approx(given_stiffness, rel=1e-12)


@pytest.mark.parametrize("where", [("pinion",), ("pinion", "gear")], ids=["pinion", "both"])
def test_study_variants_keep_the_given_mean_with_tip_relief(where):
    """gearlib.study.vary on a relieved case: the load, damping, shaft and inertia variants keep [mesh] stiffness,
    tooth_stiffness_scale multiplies it, a diametral_pitch variant carries the base factor (the same as without the
    relief) onto its own computed mean."""
    report, computed = relieved("nasa-baseline", where), relieved("nasa-baseline-computed", where)
    for parameter, value in [("transmitted_load", 4000 * LBF), ("mesh_damping_ratio", 0.05), ("shaft_stiffness", 2000.0),
                             ("gear_inertia_scale", 1.5)]:
        variant = quiet(vary, report, parameter, value)
        assert quiet(variant.gear_system).mesh.mean == pytest.approx(REPORT_MESH_STIFFNESS, rel=1e-12), parameter
    for value in (0.7, 1.4):
        variant = quiet(vary, report, "tooth_stiffness_scale", value)
        assert quiet(variant.gear_system).mesh.mean == pytest.approx(value * REPORT_MESH_STIFFNESS, rel=1e-12)
    base_factor = quiet(load_case, "nasa-baseline").stiffness_scale
    assert report.stiffness_scale == pytest.approx(base_factor, rel=1e-12)
    for pitch in (6.0, 12.0):
        model = quiet(vary, computed, "diametral_pitch", pitch).mesh_cycle().mean_mesh_stiffness
        variant = quiet(vary, report, "diametral_pitch", pitch)
        assert quiet(variant.gear_system).mesh.mean == pytest.approx(base_factor * model, rel=1e-12)


def test_stiffness_fields_and_summary_with_tip_relief():
    """The JSON stiffness object of a relieved case: the mean is the given stiffness, the mean of the in-mesh curve
    (the dynamics') and the modal analysis's; the static curve of the loaded pairs has its own, lower mean."""
    case = relieved("nasa-baseline", ("pinion", "gear"))
    block = case.mesh_cycle().to_dict()
    mean = block["mean_mesh_stiffness_N_per_m"]
    assert mean == pytest.approx(REPORT_MESH_STIFFNESS, rel=1e-12)
    assert mean == pytest.approx(np.mean(block["in_mesh_stiffness_N_per_m"]), rel=1e-12)
    assert mean == pytest.approx(block["scale"] * block["computed_mean_mesh_stiffness_N_per_m"], rel=1e-12)
    assert mean == pytest.approx(quiet(case.gear_system).mesh.mean, rel=1e-12)  # the JSON modal block's
    assert block["loaded_mean_mesh_stiffness_N_per_m"] == pytest.approx(np.mean(block["mesh_stiffness_N_per_m"]), rel=1e-12)
    assert block["loaded_mean_mesh_stiffness_N_per_m"] < 0.95 * mean
    text = quiet(format_summary, case, sweep=False)
    line = next(line for line in text.splitlines() if "mean (Eq. II.41)" in line)
    assert "3.5355e+06 lbf/in (every pair in mesh, as in the dynamics; the statically loaded pairs only: " in line
    assert "scaled to the given 3.5355e+06 lbf/in" in text and "mesh stiffness 3.5355e+06 lbf/in" in text
    plain = quiet(format_summary, quiet(load_case, "nasa-baseline"), sweep=False)
    assert "statically loaded pairs only" not in plain and "(static: the loaded pairs)" not in plain


# --- output ---------------------------------------------------------------------------------


@pytest.mark.parametrize("preset", ["nasa-baseline", "nasa-baseline-computed"])
def test_json_stiffness_fields(capsys, preset, computed):
    code, out, _ = run(capsys, "run", preset, "--json")
    assert code == 0
    data = json.loads(out)
    st = data["stiffness"]
    mean, computed_mean, scale = st["mean_mesh_stiffness_N_per_m"], st["computed_mean_mesh_stiffness_N_per_m"], st["scale"]
    assert mean == pytest.approx(np.mean(st["mesh_stiffness_N_per_m"]), rel=1e-12)
    assert mean == pytest.approx(scale * computed_mean, rel=1e-12)
    assert computed_mean == pytest.approx(computed.computed_mean_mesh_stiffness, rel=1e-12)
    assert data["modal"]["mesh_stiffness_N_per_m"] == pytest.approx(mean, rel=1e-12)
    if preset == "nasa-baseline":
        assert mean == pytest.approx(REPORT_MESH_STIFFNESS, rel=1e-12) and scale > 1.2
        assert data["modal"]["critical_speeds_rpm"][2] == pytest.approx(8688, rel=1e-4)  # report §III.3
    else:
        assert scale == 1.0 and mean == computed_mean


def test_summary_says_when_a_scale_is_applied(report, computed):
    text = quiet(format_summary, report, sweep=False)
    lines = [line for line in text.splitlines() if "[mesh] stiffness scale" in line]
    assert len(lines) == 1
    assert f"x {report.stiffness_scale:.5f}" in lines[0]
    assert "2.7648e+06 lbf/in" in lines[0] and "3.5355e+06 lbf/in" in lines[0]  # the case's units: US
    assert "mesh stiffness 3.5355e+06 lbf/in" in text  # the modal analysis's
    assert "[mesh] stiffness scale" not in quiet(format_summary, computed, sweep=False)


def test_summary_uses_the_cases_units():
    case = quiet(loads_case, _si_preset(), "si.toml")
    line = next(line for line in quiet(format_summary, case, sweep=False).splitlines() if "[mesh] stiffness scale" in line)
    assert "N/m" in line and f"{REPORT_MESH_STIFFNESS:.5g} N/m" in line


def _si_preset() -> str:
    """nasa-baseline-computed's gears in an SI file with the report's stiffness given with its unit."""
    return """
units = "SI"
[pinion]
teeth = 36
diametral_pitch = "8 1/in"
face_width = "1 in"
inertia = "0.02947 lbf*in*s**2"
[gear]
teeth = 36
diametral_pitch = "8 1/in"
face_width = "1 in"
inertia = "0.02947 lbf*in*s**2"
[mesh]
stiffness = "3.5355e6 lbf/in"
"""


# --- bad input ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "value, words",
    [
        ("0", "must be > 0; got 0 N/m"),
        ("-3.5355e6", "must be > 0; got -6.192e+08 N/m"),
        ('"1e6 N/m"', "must be at least 0.01 x computed"),  # 0.2 % of the computed 4.84e8 N/m
    ],
)
def test_bad_mesh_stiffness_is_a_one_line_error(tmp_path, capsys, value, words):
    path = tmp_path / "case.toml"
    path.write_text(preset_text("nasa-baseline").replace("stiffness = 3.5355e6", f"stiffness = {value}"))
    code, _, err = run(capsys, "run", str(path))
    assert code == EXIT_BAD_INPUT
    assert len(err.strip().splitlines()) == 1 and "[mesh] stiffness" in err and words in err, err


def test_implausible_mesh_stiffness_warns():
    text = preset_text("nasa-baseline").replace("stiffness = 3.5355e6", "stiffness = 3.5355e5")  # 0.13 x computed
    with pytest.warns(PlausibilityWarning, match=r"\[mesh\] stiffness: mesh stiffness / gearlib's computed mean 0.1279 x computed"):
        loads_case(text, "soft.toml")


def test_mesh_cycle_scale_is_checked():
    from gearlib.case import preset_pair

    for bad in (0.0, -1.0, float("nan"), float("inf"), True):
        with pytest.raises(ValueError, match="stiffness_scale must be finite and > 0"):
            mesh_cycle(preset_pair(), 1000 * LBF, stiffness_scale=bad)
    with pytest.raises(CaseError):
        loads_case(preset_text("nasa-baseline").replace("stiffness = 3.5355e6", 'stiffness = "5 lbf"'))


# --- Figure III.4 with both systems -----------------------------------------------------------


def test_compare_systems_and_figure(report, computed):
    import matplotlib

    matplotlib.use("Agg")
    from gearlib.figures import figure_dynamic_factor
    from gearlib.study import compare_systems

    speeds = np.linspace(5000, 9000, 17)
    table, sweeps = compare_systems({"report": report, "computed": computed}, speeds)
    assert list(table.index) == ["report", "computed"] == list(sweeps)
    for label, case in (("report", report), ("computed", computed)):
        row, sweep = table.loc[label], sweeps[label]
        assert row.mean_mesh_stiffness_N_per_m == pytest.approx(case.gear_system().mesh.mean, rel=1e-12)
        assert row.stiffness_scale == pytest.approx(case.stiffness_scale, rel=1e-12)
        assert row.critical_speed_rpm == pytest.approx(case.gear_system().modal().critical_speeds[-1], rel=1e-12)
        assert row.main_resonance_rpm == sweep.speed_rpm[np.argmax(sweep.dynamic_factor)]
        assert row.main_dynamic_factor == sweep.dynamic_factor.max()
        k = int(np.argmax(sweep.up.dynamic_factor))
        assert (row.up_resonance_rpm, row.up_dynamic_factor) == (sweep.speed_rpm[k], sweep.up.dynamic_factor[k])
    assert table.loc["report", "critical_speed_rpm"] == pytest.approx(8688, rel=1e-4)  # report §III.3
    # swept up, the stiffer report system resonates higher (on this coarse grid the envelope's peaks both sit at
    # its lower end, on the upper branches)
    assert table.loc["report", "up_resonance_rpm"] > table.loc["computed", "up_resonance_rpm"]
    figure = figure_dynamic_factor(sweeps["report"], [8688.7], label="report", compare={"computed": (sweeps["computed"], [7684.0])})
    labels = [line.get_label() for line in figure.axes[0].get_lines()]
    assert "report, swept up" in labels and "computed, swept up" in labels
