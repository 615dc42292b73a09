"""Case-file inputs that must get an answer (issue 12): plausibility, sizes, sweeps, paths, API types.

The ranges are gearlib.plausibility's; each test names the input class the issue lists.
"""

import decimal
import os
import warnings

import numpy as np
import pytest

from gearlib import plausibility
from gearlib.case import CaseError, load_case, loads_case, parse_case, preset_text
from gearlib.cli import EXIT_BAD_INPUT, main

BASE = preset_text("nasa-baseline")


def with_key(section: str, key: str, value: str, text: str = BASE) -> str:
    """The preset with ``key = value`` set in ``[section]`` (replaced, or added at the section's top)."""
    lines, out, current, done = text.split("\n"), [], None, False
    for line in lines:
        stripped = line.strip()
        if stripped.startswith("[") and stripped.endswith("]") or stripped.startswith("[") and "]" in stripped and "=" not in stripped:
            current = stripped[1 : stripped.index("]")]
            out.append(line)
            if current == section and not done:
                out.append(f"{key} = {value}")
                done = True
            continue
        if current == section and stripped.split("=")[0].strip() == key:
            continue
        out.append(line)
    if not done:
        out += [f"[{section}]", f"{key} = {value}"]
    return "\n".join(out)


def error_of(text: str) -> CaseError:
    with pytest.raises(CaseError) as info:
        loads_case(text, "case.toml")
    return info.value


def warnings_of(text: str) -> list[str]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        loads_case(text, "case.toml")
    return [str(w.message) for w in caught]


@pytest.mark.parametrize(
    "section, key, value, location",
    [
        ("pinion", "face_width", "1e300", "[pinion] face_width"),
        ("pinion", "face_width", "1e-300", "[pinion] face_width"),
        ("pinion", "face_width", '"1 m"', "[pinion] face_width"),  # b/m = 315 on 8 DP
        ("pinion", "youngs_modulus", '"1 Pa"', "[pinion] youngs_modulus"),
        ("pinion", "youngs_modulus", '"1 kPa"', "[pinion] youngs_modulus"),
        ("gear", "youngs_modulus", '"1e6 GPa"', "[gear] youngs_modulus"),
        ("pinion", "density", "1e300", "[pinion] density"),
        ("pinion", "inertia", "1e300", "[pinion] inertia"),
        ("gear", "inertia", "1e-300", "[gear] inertia"),
        ("motor", "inertia", "1e-300", "[motor] inertia"),
        ("load", "inertia", "1e300", "[load] inertia"),
        ("mesh", "backlash", "0.1", "[mesh] backlash"),  # 0.1 in on 8 DP teeth
        ("lubrication", "roughness_gear", '"10 mm"', "[lubrication] roughness_gear"),
        ("accuracy", "profile_error", "1", "[accuracy] profile_error"),  # 1 in on 8 DP teeth
        ("pinion", "teeth", "1e15", "[pinion] teeth"),
        ("operation", "speed", "1e300", "[operation] speed"),
        ("operation", "speed", "1e-300", "[operation] speed"),
        ("operation", "speed", "80000", "[operation] speed"),  # 479 m/s pitch-line velocity
        ("operation", "transmitted_load", "1e300", "[operation] transmitted_load"),
        ("operation", "transmitted_load", "200000", "[operation] transmitted_load"),  # ~12 GPa Hertz stress
        ("shafts", "input_stiffness", "1e20", "[shafts] input_stiffness"),
        ("stiffness", "positions", "1e7", "[stiffness] positions"),
        ("stiffness", "segments", "1e6", "[stiffness] segments"),
    ],
)
def test_magnitudes_no_gear_has_are_errors_naming_the_key(section, key, value, location):
    error = error_of(with_key(section, key, value))
    assert error.location == location
    assert "must be" in error.message and "got" in error.message
    assert len(str(error)) < 300  # a short excerpt, never a 300-digit number


@pytest.mark.parametrize(
    "section, key, value, words",
    [
        ("pinion", "face_width", '"6 in"', "face width / module"),  # b/m = 48: wide, possible
        ("pinion", "youngs_modulus", '"3 GPa"', "Young's modulus"),  # a polymer
        ("operation", "speed", "30000", "pitch-line velocity"),  # 180 m/s
        ("operation", "transmitted_load", "10000", "Hertz contact stress"),  # ~2.5 GPa
    ],
)
def test_unusual_but_possible_values_warn_once(section, key, value, words):
    messages = [m for m in warnings_of(with_key(section, key, value)) if words in m]
    assert len(messages) == 1, messages


SI_CASE = """units = "SI"
[pinion]
teeth = 30
module = "4 mm"
face_width = 0.03
[gear]
teeth = 60
module = "4 mm"
face_width = 0.03
"""


def test_a_bare_si_number_a_thousand_times_too_large_names_the_likely_unit():
    assert loads_case(SI_CASE).pair.pinion.face_width == pytest.approx(0.03)
    error = error_of(with_key("lubrication", "roughness_pinion", "0.4", SI_CASE))  # meant 0.4 um
    assert error.location == "[lubrication] roughness_pinion" and '"0.4 um"' in error.message
    error = error_of(SI_CASE.replace("face_width = 0.03", "face_width = 30", 1))  # meant 30 mm
    assert error.location == "[pinion] face_width" and '"30 mm"' in error.message


@pytest.mark.parametrize(
    "parameter, values",
    [
        ("transmitted_load", "[0]"),
        ("transmitted_load", "[-100]"),
        ("mesh_damping_ratio", "[1.5]"),
        ("mesh_damping_ratio", "[-0.1]"),
        ("diametral_pitch", "[0]"),
        ("diametral_pitch", "[0.7]"),  # 3 teeth on a 4.5 in pitch diameter
        ("tooth_stiffness_scale", "[0]"),
    ],
)
def test_sweep_values_the_study_rejects_are_case_errors(parameter, values):
    text = BASE + f'\n[sweep]\nspeed_min = 1000\nspeed_max = 2000\npoints = 3\nparameter = "{parameter}"\nvalues = {values}\n'
    error = error_of(text)
    assert error.location.startswith("[sweep] values")


def test_sweep_sizes_are_bounded():
    text = BASE + "\n[sweep]\nspeed_min = 1000\nspeed_max = 2000\npoints = 1e9\n"
    error = error_of(text)
    assert error.location == "[sweep] points" and str(plausibility.SIZE_LIMITS["points"]) in error.message


def test_iso_grade_finer_than_made_warns():
    for grade in ("0", "-0.0"):
        assert any("iso_1328" in m for m in warnings_of(with_key("accuracy", "iso_1328", grade)))


def test_bom_and_bytes_are_accepted():
    assert loads_case("\ufeff" + BASE).pair.pinion.teeth == 36
    assert loads_case(b"\xef\xbb\xbf" + BASE.encode()).pair.pinion.teeth == 36


def test_title_with_a_control_character_is_refused():
    error = error_of(BASE.replace('title = "', 'title = "\\r', 1))
    assert error.location == "title"


def test_helical_and_internal_gears_say_they_are_not_modelled():
    error = error_of(with_key("pinion", "helix_angle", "20"))
    assert "spur" in error.message and "helical" in error.message
    error = error_of(with_key("pinion", "teeth", "-60"))
    assert "internal" in error.message


@pytest.mark.parametrize("bad", [None, 123, 4.5, ["nasa-baseline"]])
def test_load_case_refuses_non_paths_clearly(bad):
    with pytest.raises(CaseError, match="expected a case file path or a preset name"):
        load_case(bad)


@pytest.mark.parametrize("bad", [[], "text", 3, None])
def test_parse_case_refuses_non_mappings_clearly(bad):
    with pytest.raises(CaseError, match="mapping"):
        parse_case(bad)


def test_numpy_and_decimal_numbers_are_accepted_by_parse_case():
    import tomllib

    data = tomllib.loads(BASE)
    data["pinion"]["teeth"] = np.int64(36)
    data["pinion"]["face_width"] = decimal.Decimal("1.0")
    data["gear"]["face_width"] = np.float64(1.0)
    assert parse_case(data).pair.pinion.teeth == 36


def test_deep_nesting_is_a_clear_error():
    error = error_of(BASE + "\n[sweep]\nspeed_min = 1\nspeed_max = 2\npoints = 3\nvalues = " + "[" * 500 + "]" * 500 + "\n")
    assert "nested" in error.message or "values" in error.location


def test_truncated_file_warns(tmp_path):
    path = tmp_path / "cut.toml"
    path.write_text(BASE.rstrip("\n")[: BASE.rstrip("\n").rindex("\n") + 10], encoding="utf-8")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            load_case(path)
        except CaseError:
            pass
    assert any("cut short" in str(w.message) for w in caught)


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_case_paths_that_are_not_files_say_what_they_are(tmp_path, capsys):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    loop = tmp_path / "loop"
    loop.symlink_to(loop)
    for path, words in [(tmp_path, "directory"), (fifo, "FIFO"), (loop, "symbolic link")]:
        code, _, err = run(capsys, "run", str(path))
        assert code == EXIT_BAD_INPUT and words in err and len(err.strip().splitlines()) == 1, err


def test_out_pointing_at_a_file_or_an_impossible_place(tmp_path, capsys):
    case = tmp_path / "case.toml"
    case.write_text(BASE + "\n[sweep]\nspeed_min = 1000\nspeed_max = 2000\npoints = 3\n", encoding="utf-8")
    code, _, err = run(capsys, "run", str(case), "--out", str(case))
    assert code == EXIT_BAD_INPUT and "is a file, not a folder" in err
    code, _, err = run(capsys, "run", str(case), "--out", str(case / "sub"))
    assert code == EXIT_BAD_INPUT and "--out" in err and len(err.strip().splitlines()) == 1


def test_init_into_a_folder_and_into_nowhere(tmp_path, capsys):
    code, out, _ = run(capsys, "init", "nasa-baseline", str(tmp_path))
    assert code == 0 and (tmp_path / "nasa-baseline.toml").is_file()
    code, _, err = run(capsys, "init", "nasa-baseline", str(tmp_path / "no" / "such" / "x.toml"))
    assert code == EXIT_BAD_INPUT and "does not exist" in err


def test_summary_shows_values_given_with_units_and_the_sweep(tmp_path, capsys):
    case = tmp_path / "case.toml"
    text = with_key("pinion", "face_width", '"25.4 mm"') + "\n[sweep]\nspeed_min = 2000\nspeed_max = 8000\npoints = 7\n"
    case.write_text(text, encoding="utf-8")
    code, out, _ = run(capsys, "run", str(case))
    assert code == 0
    assert "[pinion] face_width" in out and "'25.4 mm'" in out
    assert "speed sweep" in out and "largest dynamic factor" in out


def test_a_system_the_solver_cannot_resolve_is_a_clear_error_not_a_hang(tmp_path, capsys):
    # Within every key's hard limits, but a 1e-9 kg m^2 motor on a 1e10 N m/rad shaft rings at
    # ~5e8 Hz: the solver's substep cap (gearlib.dynamics.MAX_SUBSTEPS_PER_INTERVAL) refuses it at once.
    import time

    text = with_key("shafts", "input_stiffness", '"1e10 N*m/rad"', with_key("motor", "inertia", '"1e-9 kg*m**2"'))
    case = tmp_path / "stiff.toml"
    case.write_text(text, encoding="utf-8")
    start = time.perf_counter()
    code, _, err = run(capsys, "run", str(case))
    assert time.perf_counter() - start < 20
    assert code == EXIT_BAD_INPUT and "substeps" in err and len(err.strip().splitlines()) == 1, err


@pytest.mark.parametrize("distance", ["1e300", '"200 mm"'])
def test_a_centre_distance_where_the_teeth_never_touch_is_a_short_error(distance):
    # Issue 12 fuzz corpus: center_distance = 1e300 printed a 300-digit contact ratio.
    error = error_of(with_key("mesh", "center_distance", distance, preset_text("metric-shifted")))
    assert error.location == "[mesh] center_distance" and "never touch" in error.message
    assert len(str(error)) < 200


# ---------------------------------------------------------------------------
# [pinion.modification] and [gear.modification] (issue 16)
# ---------------------------------------------------------------------------


def modified(lines: str, table: str = "pinion.modification", text: str = BASE) -> str:
    """The preset with a modification table appended (the report's gears: pinion roll angle 12.39-29.32 deg on the path)."""
    return text + f"\n[{table}]\n" + lines + "\n"


def test_a_tip_relief_is_read_with_its_units():
    case = loads_case(modified('tip_relief = "0.0010 in"\ntip_relief_start = "24.5 deg"\ntip_relief_shape = "parabolic"'), "case.toml")
    relief = case.pinion_modification.tip_relief
    assert relief.amount == pytest.approx(0.001 * 0.0254, rel=1e-12)
    assert relief.start == pytest.approx(np.radians(24.5), rel=1e-12) and relief.start_given_as == "roll_angle"
    assert relief.shape == "parabolic" and case.gear_modification is None
    cycle = case.mesh_cycle()
    assert cycle.pinion_modification == case.pinion_modification
    assert cycle.deviation_curves()["pinion"][2][-1] == pytest.approx(0.001 * 0.0254, rel=1e-12)  # at the tip
    assert 0 < cycle.pair_separation.max() < 0.001 * 0.0254  # the cycle's positions stop short of D
    # bare numbers: in and deg in a US file
    bare = loads_case(modified("tip_relief = 0.0010\ntip_relief_start = 24.5"), "case.toml").pinion_modification.tip_relief
    assert (bare.amount, bare.start) == pytest.approx((relief.amount, relief.start), rel=1e-12)


def test_a_start_as_roll_angle_diameter_or_length_gives_the_same_separation():
    pair = loads_case(BASE, "case.toml").pair
    roll = np.radians(24.5)
    diameter = 2 * pair.pinion.base_radius * np.hypot(1.0, roll) / 0.0254  # in
    length = (pair.end_of_contact - roll * pair.pinion.base_radius) / 0.0254  # in, from the tip along the line of action
    separations = [
        loads_case(modified(f"tip_relief = 0.0008\n{key} = {float(value)!r}"), "case.toml").mesh_cycle().pair_separation
        for key, value in (("tip_relief_start", 24.5), ("tip_relief_start_diameter", diameter), ("tip_relief_start_length", length))
    ]
    np.testing.assert_allclose(separations[1], separations[0], rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(separations[2], separations[0], rtol=1e-9, atol=1e-15)


def test_a_measured_table_with_units_and_a_slope_error():
    text = modified('deviation_diameter = ["4.34 in", "4.50 in", "4.74 in"]\ndeviation = ["0 um", "2 um", "1 um"]\nslope_error = "1 um"', "gear.modification")
    case = loads_case(text, "case.toml")
    table = case.gear_modification.measured
    assert table.abscissa_is == "diameter" and table.abscissa == pytest.approx((4.34 * 0.0254, 4.50 * 0.0254, 4.74 * 0.0254))
    assert table.deviation == pytest.approx((0.0, 2e-6, 1e-6)) and case.gear_modification.slope_error == pytest.approx(1e-6)
    roll, diameter, deviation = case.mesh_cycle().deviation_curves()["gear"]
    assert deviation[0] == pytest.approx(0.0, abs=1e-12) and deviation[-1] == pytest.approx(1e-6 + 1e-6, rel=1e-9)


@pytest.mark.parametrize(
    "lines, location, words",
    [
        ("tip_relief = -0.001\ntip_relief_start = 24.5", "[pinion.modification] tip_relief", "must be a finite length >= 0; got -2.54e-05 m"),
        ("tip_relief = 0.001", "[pinion.modification] tip_relief_start", "must be given with tip_relief"),
        ("tip_relief = 0.001\ntip_relief_start = 5", "[pinion.modification] tip_relief_start", "must lie on the active profile, roll angle 12.39 to 29.32 deg"),
        ("tip_relief = 0.001\ntip_relief_start_diameter = 4.9", "[pinion.modification] tip_relief_start_diameter", "must lie on the active profile"),
        ("tip_relief = 0.001\ntip_relief_start_length = 0.9", "[pinion.modification] tip_relief_start_length", "must lie on the active profile"),
        ("tip_relief = 0.001\ntip_relief_start = 24\ntip_relief_start_length = 0.1", "[pinion.modification] tip_relief_start/tip_relief_start_length", "give at most one start"),
        ('tip_relief = 0.001\ntip_relief_start = 24\ntip_relief_shape = "cubic"', "[pinion.modification] tip_relief_shape", "must be one of linear, parabolic"),
        ("tip_relief = 0.1\ntip_relief_start = 24", "[pinion.modification] tip_relief", "must be at most half the tooth's thickness"),
        ("root_relief = 0.001\nroot_relief_start = 35", "[pinion.modification] root_relief_start", "must lie on the active profile"),
        ("deviation_roll_angle = [14, 20, 18]\ndeviation = [0, 0, 0]", "[pinion.modification] deviation_roll_angle", "must be strictly monotonic; got 20 deg then 18 deg (points 2 and 3)"),
        ("deviation_roll_angle = [14, 20, 40]\ndeviation = [0, 0, 0]", "[pinion.modification] deviation_roll_angle", "must lie on the active profile"),
        ("deviation_roll_angle = [14, 20]", "[pinion.modification] deviation", "missing"),
        ("deviation_roll_angle = [14, 20]\ndeviation = 0.0001", "[pinion.modification] deviation", "must be a list of values"),
        ("deviation_roll_angle = [14, 20]\ndeviation = [0.0001]", "[pinion.modification] deviation", "must hold one value per point of deviation_roll_angle (2); got 1"),
        ('deviation_roll_angle = [14, 20]\ndeviation = [0, "1 kg"]', "[pinion.modification] deviation[1]", "kg"),
        ("deviation_roll_angle = [14, 20]\ndeviation_diameter = [4.3, 4.5]\ndeviation = [0, 0]", "[pinion.modification] deviation_roll_angle/deviation_diameter", "one abscissa"),
        ("tip_releif = 0.001", "[pinion.modification] tip_releif", "did you mean 'tip_relief'?"),
        # issue 25: the half-thickness limit for every depth and for their sum at each point
        ('deviation_roll_angle = [14, 20, 25, 29]\ndeviation = ["0 mm", "30 mm", "0 mm", "0 mm"]', "[pinion.modification] deviation",
         "must remove at most half the tooth's thickness normal to the profile; at roll angle 20 deg"),
        ("slope_error = 0.05", "[pinion.modification] slope_error", "they remove 1.27 mm (slope_error 1.27 mm)"),
        ('tip_relief = "0.6 mm"\ntip_relief_start = 20\nslope_error = "0.7 mm"', "[pinion.modification] slope_error",
         "(tip_relief 600 µm, slope_error 700 µm)"),
        ("tip_relief = 0.001\ntip_relief_start_length = 0", "[pinion.modification] tip_relief_start_length", "must leave the relief a length"),
        ('deviation_roll_angle = [14, 20, 25, 29]\ndeviation = ["0 um", "-300 um", "0 um", "0 um"]', "[pinion.modification] deviation",
         "must add at most the normal backlash"),
    ],
)
def test_bad_modification_values_are_one_line_errors_naming_the_table_and_key(lines, location, words):
    error = error_of(modified(lines))
    assert error.location == location, str(error)
    assert words in error.message, str(error)
    assert "\n" not in str(error)


def test_a_high_contact_ratio_case_builds_its_three_pair_cycle():
    text = BASE.replace("addendum = 1.0", "addendum = 1.4").replace("dedendum = 1.25", "dedendum = 1.65")
    case = loads_case(text, "case.toml")
    assert 2 < case.pair.contact_ratio < 3
    cycle = case.mesh_cycle()
    assert cycle.pairs == 3 and set(np.unique(cycle.pairs_in_contact)) == {2, 3}
    assert len(cycle.to_dict()["pair_load_N"]) == 3


def test_a_bare_depth_the_tooth_cannot_have_names_the_unit_it_probably_is_in():
    """Issue 25: a bare table in a US file is in inches; one in an SI file in metres.  [0, 5, 10, 20] ran to dynamic
    factors of thousands; now it is refused, and the message suggests the unit that gives a depth the tooth can have."""
    us = error_of(modified("deviation_roll_angle = [14, 20, 25, 29]\ndeviation = [0, 5, 10, 20]"))
    assert us.location == "[pinion.modification] deviation"
    assert 'a bare number in a US file is in in: did you mean deviation = ["0 thou", "5 thou", "10 thou", ...]?' in us.message, str(us)
    metric = preset_text("metric-shifted")
    si = error_of(modified("deviation_diameter = [\"77 mm\", \"80 mm\", \"84 mm\"]\ndeviation = [0, 5, 10]", text=metric))
    assert si.location == "[pinion.modification] deviation", str(si)
    assert 'a bare number in an SI file is in m: did you mean deviation = ["0 um", "5 um", "10 um"]?' in si.message, str(si)
    fine = loads_case(modified('deviation_roll_angle = [14, 29]\ndeviation = ["0 um", "-20 um"]'), "case.toml")  # within the backlash
    assert fine.pinion_modification.measured.deviation == pytest.approx((0.0, -2e-5))


@pytest.mark.parametrize("ratio", ["0", "1e-6", "0.005"])
def test_a_nearly_undamped_mesh_warns_what_its_numbers_mean(ratio):
    """Issue 25: a mesh damping ratio of 0 or 1e-6 was inside the usual range and nothing warned, while a sweep
    reported envelopes of hundreds to thousands.  Below 0.01 the warning says what such dynamic factors measure
    (the report, with Eq. III.13: measured geared systems have 0.03 to 0.17)."""
    messages = warnings_of(with_key("damping", "mesh_ratio", ratio))
    assert any("so lightly damped a mesh" in m and "measure the missing damping" in m for m in messages), messages
    sweep = modified("parameter = \"mesh_damping_ratio\"\nvalues = [0.1, 0.001]\nspeed_min = 1000\nspeed_max = 2000\npoints = 3", "sweep")
    assert any("[sweep] values (mesh_damping_ratio = 0.001 SI)" in m and "so lightly damped" in m for m in warnings_of(sweep))
    assert not any("lightly damped" in m for m in warnings_of(with_key("damping", "mesh_ratio", "0.03")))


def test_no_headline_dynamic_factor_comes_from_a_solution_that_is_not_stable():
    """Issue 25: a single-speed run put the dynamic factor of a solution marked unstable in the headline
    response.dynamic_factor.  It is now null there (the orbit's own is unstable_dynamic_factor), and the summary
    says that no stable motion was found."""
    import dataclasses

    from gearlib.case import headline_response
    from gearlib.dynamics import steady_state
    from gearlib.study import Solutions

    system = loads_case(BASE, "case.toml").gear_system()
    stable = steady_state(system, 1000.0)
    assert headline_response(Solutions(stable))["dynamic_factor"] == stable.dynamic_factor
    unstable = dataclasses.replace(stable, stable=False)
    headline = headline_response(Solutions(unstable))
    assert headline["dynamic_factor"] is None and headline["unstable_dynamic_factor"] == stable.dynamic_factor


def test_the_lowest_documented_speed_runs_and_a_work_cap_is_said_in_the_case_s_words(tmp_path, capsys, monkeypatch):
    """Issue 25: at the documented minimum of 1 rpm the run failed in its search for other solutions at 0.5 rpm
    (below what the solver resolves) and advised a speed the user did not ask for; a solver's work cap advised
    max_iterations, which no case key sets.  Now the search starts no lower than GearSystem.lowest_speed_rpm, and a
    work cap names the keys that make a motion settle slowly."""
    from gearlib import dynamics

    case = tmp_path / "slow.toml"
    case.write_text(with_key("operation", "speed", "1"), encoding="utf-8")
    code, out, err = run(capsys, "run", str(case))
    assert code == 0 and "dynamic response at 1 rpm" in out, err
    def capped(*args, **kwargs):  # a solver's work cap, as steady_state raises it
        raise dynamics.WorkCapError(1.0, 40, "at 1 rpm the shooting solve gave up ...: lower max_iterations (60) or the substeps")

    monkeypatch.setattr("gearlib.case.format_summary", capped)
    code, _, err = run(capsys, "run", str(case))
    assert code == EXIT_BAD_INPUT and "the solver stopped at its work limit" in err and "[damping] mesh_ratio = 0.1" in err, err
    assert "max_iterations" not in err and len(err.strip().splitlines()) == 1


def test_errors_after_parsing_name_the_key_the_file_wrote(tmp_path, capsys, monkeypatch):
    """Issue 25: a [sweep] diametral_pitch variant whose relief leaves the profile said "not finite" without naming
    the variant; a centre distance that opens the backlash blamed [mesh] backlash, which the file did not set; a
    model's refusal under --json was called "a number that is not finite"."""
    rig = preset_text("nasa-gear-noise-rig").replace("root_fillet_radius = 0.05", "root_fillet_radius = 0.001").replace("tip_diameter = 3.738", "")
    variant = error_of(rig + '\n[sweep]\nparameter = "diametral_pitch"\nvalues = [8, 200]\nspeed_min = 1000\nspeed_max = 5000\npoints = 5\n')
    assert variant.location == "[sweep] values (diametral_pitch = 200/in)", str(variant)
    assert variant.message.startswith("[pinion.modification] tip_relief_start: must lie on the active profile"), str(variant)
    opened = BASE.replace("backlash = 0.004 ", "backlash = 0.0 ").replace("[mesh]\n", "[mesh]\ncenter_distance = 4.53\n")
    assert any(m.startswith("[mesh] center_distance: normal backlash / module") for m in warnings_of(opened))
    case = tmp_path / "case.toml"
    case.write_text(modified('deviation_roll_angle = [14, 20]\ndeviation = ["0 um", "1 um"]'), encoding="utf-8")
    code, out, err = run(capsys, "run", str(case), "--json")
    assert code == 0 and '"dynamic_factor"' in out and "not finite" not in err

    def refusing(self):
        raise ValueError("pair_separation must be >= -backlash (a model's own rule)")

    monkeypatch.setattr("gearlib.case.Case.to_dict", refusing)
    code, _, err = run(capsys, "run", str(case), "--json")
    assert code == EXIT_BAD_INPUT and "pair_separation must be >= -backlash" in err and "not finite" not in err, err


def test_every_output_is_checked_before_any_is_written(tmp_path, capsys):
    """Issue 25: an --out folder where a CSV or PNG name is already a folder, or a name longer than the file system
    allows (init and --out), exited 70 as a bug after part of the output was written.  Now each is exit 2 naming
    the path, and nothing is written."""
    sweep = BASE + "\n[sweep]\nspeed_min = 1000\nspeed_max = 2000\npoints = 3\n"
    case = tmp_path / "c.toml"
    case.write_text(sweep, encoding="utf-8")
    out = tmp_path / "out"
    (out / "c-sweep.png").mkdir(parents=True)
    code, _, err = run(capsys, "run", str(case), "--out", str(out))
    assert code == EXIT_BAD_INPUT and "c-sweep.png: is a folder" in err and len(err.strip().splitlines()) == 1, err
    assert sorted(p.name for p in out.iterdir()) == ["c-sweep.png"]  # nothing else written
    long_case = tmp_path / ("y" * 245 + ".toml")  # its outputs' names run past 255 bytes
    long_case.write_text(sweep, encoding="utf-8")
    code, _, err = run(capsys, "run", str(long_case), "--out", str(tmp_path / "fresh"))
    assert code == EXIT_BAD_INPUT and "cannot be written: its name is 265 bytes, and the file system allows" in err, err
    assert not (tmp_path / "fresh").exists()
    code, _, err = run(capsys, "init", "nasa-baseline", str(tmp_path / ("x" * 300 + ".toml")))
    assert code == EXIT_BAD_INPUT and "its name is 305 bytes" in err, err
    code, _, err = run(capsys, "init", "nasa-baseline", str(case / "x.toml"))
    assert code == EXIT_BAD_INPUT and "c.toml is a file, not a folder" in err, err
    code, _, err = run(capsys, "run", str(case), "--out", str(case / "sub"))
    assert code == EXIT_BAD_INPUT and "is a file, not a folder" in err, err


def test_the_smaller_messages_say_what_they_mean():
    """Issue 25, the smaller items: a value is printed with the digits that show it breaks its limit ("at most
    300 m/s; got 300 m/s" was printed for 300.0001); "an angle"; a [modification] section says where a
    modification belongs; a [sweep] load's warning names the [sweep] value, not [operation]."""
    from gearlib import plausibility as p
    from gearlib.units import UnitError, parse_value, ANGLE

    assert p.shown_apart(300.0001, 300.0) == "300.0001" and p.shown_apart(299.99999, 300.0) == "299.99999"
    assert p.shown_apart(1234.5678) == "1235" and p.shown_apart(0.9999999, 1.0) == "0.9999999"
    with pytest.raises(p.PlausibilityError, match=r"got 300\.0001 m/s"):
        p.check_value(300.0001, p.RELATIVE_RANGES["pitch_line_velocity"], "speed")
    with pytest.raises(UnitError, match="expected an angle"):
        parse_value("3 kg", ANGLE, "SI")
    wrong = error_of("[modification]\ntip_relief = 1\n" + BASE)
    assert wrong.location == "[modification]" and "[pinion.modification] or [gear.modification]" in wrong.message
    load = BASE + '\n[sweep]\nparameter = "transmitted_load"\nvalues = [1000, 2e4]\nspeed_min = 1000\nspeed_max = 2000\npoints = 3\n'
    assert any(m.startswith("[sweep] values (transmitted_load = 8.896e+04 SI): Hertz contact stress") for m in warnings_of(load))


def test_a_contact_ratio_below_one_by_a_hair_says_so():
    from gearlib.plausibility import shown_apart

    def _below_one(ratio):  # what GearPair's contact-ratio message prints
        return shown_apart(ratio, 1.0)

    assert _below_one(0.95634) == "0.9563" and _below_one(0.99999994) == "0.9999999" and float(_below_one(1 - 1e-15)) < 1
