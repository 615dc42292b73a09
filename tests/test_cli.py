"""Tests of the `gearlib` command line and the TOML case files (gearlib.case, gearlib.cli)."""

import json
import math
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from gearlib.case import load_case, preset_names, preset_text
from gearlib.cli import EXIT_BAD_INPUT, main

INCH = 0.0254

GOOD = """
units = "US"
[pinion]
teeth = 36
diametral_pitch = 8
[gear]
teeth = 36
diametral_pitch = 8
"""


def run(capsys, *args):
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


def write(tmp_path, text, name="case.toml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def test_run_preset_summary(capsys):
    code, out, err = run(capsys, "run", "nasa-baseline")
    assert code == 0
    assert all(line.startswith("gearlib: warning:") for line in err.splitlines())  # only validity notes
    assert "contact ratio" in out and "1.6924" in out


def test_run_json_keys_and_units(capsys):
    code, out, _ = run(capsys, "run", "nasa-baseline", "--json")
    assert code == 0
    data = json.loads(out)
    geo = data["geometry"]
    # Report gears (§III.3): see tests/test_geometry.py for the hand values.
    assert geo["contact_ratio"] == pytest.approx(1.692446, abs=1e-5)
    assert geo["base_pitch_m"] == pytest.approx(0.3690164 * INCH, rel=1e-6)
    assert geo["center_distance_m"] == pytest.approx(4.5 * INCH, rel=1e-12)
    assert geo["operating_pressure_angle_deg"] == pytest.approx(20.0, abs=1e-9)
    assert set(geo["path_m"]) == {"A", "B", "P", "C", "D"}
    assert geo["path_m"]["A"] == 0.0
    assert geo["path_m"]["D"] == pytest.approx(0.6245404 * INCH, rel=1e-6)
    for side in ("pinion", "gear"):
        assert data[side]["pitch_radius_m"] == pytest.approx(2.25 * INCH, rel=1e-12)
        for key in ("base_radius_m", "tip_radius_m", "root_radius_m"):
            assert data[side][key] > 0
    # every numeric key of the geometry carries its unit
    for key in geo:
        assert key == "contact_ratio" or key == "gear_ratio" or "_" in key


def test_us_and_si_files_agree(tmp_path, capsys):
    si = write(
        tmp_path,
        """
        units = "SI"
        [pinion]
        teeth = 36
        module = 3.175
        face_width = 0.0254
        [gear]
        teeth = 36
        module = "3.175 mm"
        face_width = "1 in"
        """,
        "si.toml",
    )
    us = write(tmp_path, GOOD, "us.toml")
    a = json.loads(run(capsys, "run", str(si), "--json")[1])
    b = json.loads(run(capsys, "run", str(us), "--json")[1])
    assert a["geometry"]["contact_ratio"] == pytest.approx(b["geometry"]["contact_ratio"], rel=1e-12)
    assert a["pinion"]["face_width_m"] == pytest.approx(b["pinion"]["face_width_m"], rel=1e-12)


def test_presets_and_init(tmp_path, capsys, monkeypatch):
    code, out, _ = run(capsys, "presets")
    assert code == 0
    listed = [line.split()[0] for line in out.splitlines()]
    assert listed == preset_names() and {"nasa-baseline", "nasa-baseline-computed"} <= set(listed)
    monkeypatch.chdir(tmp_path)
    for name in preset_names():
        assert run(capsys, "init", name)[0] == 0
        assert (tmp_path / f"{name}.toml").is_file()
        assert load_case(tmp_path / f"{name}.toml").pair == load_case(name).pair
    code, _, err = run(capsys, "init", "nasa-baseline")
    assert code == EXIT_BAD_INPUT and "--force" in err
    assert run(capsys, "init", "nasa-baseline", "--force")[0] == 0


def test_preset_values_from_report():
    pair = load_case("nasa-baseline").pair
    # Report §III.3: moment of inertia 0.02947 in lb s^2 = 0.02947 * 4.4482216 N * 0.0254 m s^2.
    assert pair.pinion.inertia == pytest.approx(0.02947 * 4.4482216152605 * INCH, rel=1e-9)
    assert pair.pinion.face_width == pytest.approx(INCH)
    assert math.degrees(pair.pinion.pressure_angle) == pytest.approx(20.0)


# Each bad input gives one line on stderr naming the file, the key, and the problem.
BAD_CASES = {
    "unknown key": (GOOD.replace("teeth = 36\ndiametral_pitch = 8\n[gear]", "teth = 36\ndiametral_pitch = 8\n[gear]"), "[pinion] teth", "did you mean 'teeth'"),
    "missing required key": (GOOD.replace("[gear]\nteeth = 36\n", "[gear]\n"), "[gear] teeth", "missing required key"),
    "module and diametral pitch": (GOOD.replace("[gear]\nteeth = 36\n", "[gear]\nteeth = 36\nmodule = 3\n"), "[gear] module/diametral_pitch", "exactly one"),
    "wrong unit dimension": (GOOD + 'face_width = "20 deg"\n', "[gear] face_width", "length"),
    "teeth below 5": (GOOD.replace("[pinion]\nteeth = 36", "[pinion]\nteeth = 4"), "[pinion] teeth", ">= 5"),
    "pressure angle too high": (GOOD.replace("[pinion]\n", "[pinion]\npressure_angle = 40\n"), "[pinion] pressure_angle", "10-35 deg"),
    "pressure angle too low": (GOOD.replace("[pinion]\n", "[pinion]\npressure_angle = \"0.1 rad\"\n"), "[pinion] pressure_angle", "10-35 deg"),
    "undercut": (GOOD.replace("[pinion]\nteeth = 36", "[pinion]\nteeth = 12"), "[pinion] teeth", "undercut"),
    "tips interfere": (
        GOOD.replace("[pinion]\nteeth = 36", "[pinion]\nteeth = 18").replace("[gear]\nteeth = 36", "[gear]\nteeth = 60\naddendum = 1.2"),
        "[pinion]/[gear] teeth",
        "tips interfere",
    ),
    # Both addenda 0.4 module: sqrt(2.3^2 - 2.1143^2) = 0.9056 in, AD = 2 * 0.9056 - 1.5391
    # = 0.2721 in, contact ratio 0.2721 / 0.3690 = 0.74.
    "contact ratio below 1": (GOOD.replace("[gear]", "addendum = 0.4\n[gear]") + "addendum = 0.4\n", "[pinion]/[gear] contact_ratio", "below 1"),
    "malformed TOML": (GOOD.replace("teeth = 36", "teeth = = 36", 1), "malformed TOML", ""),
    "bad unit system": ('units = "imperial"\n' + GOOD.replace('units = "US"', ""), "units", "'US'"),
    "unknown unit": (GOOD + 'face_width = "3 furlongz"\n', "[gear] face_width", "cannot read"),
    "jammed centre distance": (GOOD + '[mesh]\ncenter_distance = "4.4 in"\n', "[mesh] center_distance", "jam"),
    "unknown section": (GOOD + "[meshh]\nbacklash = 0\n", "meshh", "did you mean 'mesh'"),
}


@pytest.mark.parametrize("name", list(BAD_CASES))
def test_bad_input_gives_one_clear_line(name, tmp_path, capsys):
    text, location, words = BAD_CASES[name]
    path = write(tmp_path, text)
    code, out, err = run(capsys, "run", str(path))
    assert code == EXIT_BAD_INPUT
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert str(path) in lines[0]
    assert location in lines[0]
    assert words in lines[0]
    assert "Traceback" not in err


def test_missing_file(capsys):
    code, _, err = run(capsys, "run", "no-such-case.toml")
    assert code == EXIT_BAD_INPUT
    assert "no-such-case.toml" in err and "nasa-baseline" in err


def test_console_script_and_module_entry(tmp_path):
    """`python -m gearlib` runs, and a bad file exits non-zero with no traceback."""
    ok = subprocess.run([sys.executable, "-m", "gearlib", "run", "nasa-baseline", "--json"], capture_output=True, text=True, check=False)
    assert ok.returncode == 0, ok.stderr
    assert json.loads(ok.stdout)["geometry"]["contact_ratio"] > 1
    bad = write(tmp_path, GOOD.replace("teeth = 36", "teeth = 3", 1))
    result = subprocess.run([sys.executable, "-m", "gearlib", "run", str(bad)], capture_output=True, text=True, check=False)
    assert result.returncode == EXIT_BAD_INPUT
    assert "Traceback" not in result.stderr and "[pinion] teeth" in result.stderr


def test_json_stiffness_object(capsys):
    data = json.loads(run(capsys, "run", "nasa-baseline", "--json")[1])
    st = data["stiffness"]
    n = st["positions"]
    assert n == 121  # report §III.3.1
    for key in ("roll_angle_deg", "mesh_stiffness_N_per_m", "in_mesh_stiffness_N_per_m", "single_pair_stiffness_N_per_m", "load_share",
                "static_transmission_error_m", "path_roll_angle_deg"):
        assert len(st[key]) == n, key
    assert st["mean_mesh_stiffness_N_per_m"] == pytest.approx(sum(st["in_mesh_stiffness_N_per_m"]) / n, rel=1e-12)
    # perfect involutes: every pair in mesh is loaded, the static curve is the dynamics' one
    assert st["mesh_stiffness_N_per_m"] == st["in_mesh_stiffness_N_per_m"]
    assert st["loaded_mean_mesh_stiffness_N_per_m"] == st["mean_mesh_stiffness_N_per_m"]
    assert st["transmitted_load_N"] == pytest.approx(1000 * 4.4482216152605)
    assert st["roll_angle_deg"][0] == pytest.approx(data["geometry"]["roll_angle_deg"]["A"])
    assert all(0 <= s <= 1 for s in st["load_share"])


def test_json_gives_the_deviation_curves_the_separations_and_the_static_transmission_error(capsys):
    """The gear noise rig preset (NASA TM-107223 as quoted): 0.0010 in linear tip relief from 24.5 deg roll on both gears."""
    data = json.loads(run(capsys, "run", "nasa-gear-noise-rig", "--json")[1])
    st = data["stiffness"]
    n, rows = st["positions"], st["pairs"]
    assert rows == 2 and len(st["pair_separation_m"]) == len(st["pair_load_N"]) == len(st["pair_in_mesh"]) == rows
    assert all(len(row) == n for row in st["pair_separation_m"])
    te = st["static_transmission_error_m"]
    assert st["static_transmission_error_peak_to_peak_m"] == pytest.approx(max(te) - min(te), rel=1e-12)
    loads = np.array(st["pair_load_N"])
    np.testing.assert_allclose(loads.sum(axis=0), st["transmitted_load_N"], rtol=1e-12)
    for which in ("pinion", "gear"):
        curve = st["profile_deviation"][which]
        assert len(curve["roll_angle_deg"]) == len(curve["diameter_m"]) == len(curve["deviation_m"])
        assert curve["deviation_m"][-1] == pytest.approx(0.0010 * 0.0254, rel=1e-12)  # [quote] 0.0010 in at the tip
        relieved = np.array(curve["roll_angle_deg"])[np.array(curve["deviation_m"]) > 0]
        assert relieved.min() >= 24.5 - 1e-9  # [quote] from 24.5 deg roll angle
        assert curve["diameter_m"][-1] == pytest.approx(3.738 * 0.0254, rel=1e-12)  # [quote] tip diameter
    assert data["geometry"]["normal_backlash_m"] == pytest.approx(0.007 * 0.0254, rel=1e-12)


def test_json_of_a_case_without_modifications_has_flat_deviation_curves(capsys):
    st = json.loads(run(capsys, "run", "nasa-baseline", "--json")[1])["stiffness"]
    assert all(v == 0 for which in ("pinion", "gear") for v in st["profile_deviation"][which]["deviation_m"])
    assert all(v == 0 for row in st["pair_separation_m"] for v in row)


def test_torque_and_load_agree(tmp_path, capsys):
    # torque = W * Rb1 = 1000 lbf * 2.1143084 in = 2114.3084 lbf in
    torque = write(tmp_path, GOOD + '[operation]\ntorque = "2114.3084 lbf*in"\n', "torque.toml")
    load = write(tmp_path, GOOD + "[operation]\ntransmitted_load = 1000\n", "load.toml")
    a = json.loads(run(capsys, "run", str(torque), "--json")[1])["stiffness"]
    b = json.loads(run(capsys, "run", str(load), "--json")[1])["stiffness"]
    assert a["transmitted_load_N"] == pytest.approx(b["transmitted_load_N"], rel=1e-7)


@pytest.mark.parametrize(
    "extra, location, words",
    [
        ("[operation]\ntorque = 100\ntransmitted_load = 10\n", "[operation] torque/transmitted_load", "at most one"),
        ("[operation]\ntransmitted_load = -5\n", "[operation] transmitted_load", "> 0"),
        ('[operation]\ntorque = "3 m"\n', "[operation] torque", "torque"),
        ("[stiffness]\nsegments = 0\n", "[stiffness] segments", "within 1-200"),
        ("[stiffness]\npositions = 10.5\n", "[stiffness] positions", "whole number"),
    ],
)
def test_operation_and_stiffness_errors(extra, location, words, tmp_path, capsys):
    path = write(tmp_path, GOOD + extra)
    code, _, err = run(capsys, "run", str(path))
    assert code == EXIT_BAD_INPUT
    assert location in err and words in err and len(err.strip().splitlines()) == 1


def test_contact_ratio_of_three_or_more_is_refused(tmp_path, capsys):
    hcr = """
    [pinion]
    teeth = 150
    diametral_pitch = 20
    pressure_angle = 12
    addendum = 1.5
    dedendum = 1.85
    [gear]
    teeth = 150
    diametral_pitch = 20
    pressure_angle = 12
    addendum = 1.5
    dedendum = 1.85
    """
    code, _, err = run(capsys, "run", str(write(tmp_path, hcr)))
    assert code == EXIT_BAD_INPUT
    assert "[pinion]/[gear] contact_ratio: must be within [1, 3) (at most three tooth pairs in contact); got 3.967" in err
    assert len(err.strip().splitlines()) == 1


def test_summary_shows_mesh_stiffness(capsys):
    out = run(capsys, "run", "nasa-baseline")[1]
    assert "mean (Eq. II.41)" in out and "maximum (double contact)" in out and "minimum (single contact)" in out


def test_json_lubrication_and_shafts(capsys):
    data = json.loads(run(capsys, "run", "nasa-baseline", "--json")[1])
    lub, shafts = data["lubrication"], data["shafts"]
    n = data["stiffness"]["positions"]
    assert len(lub["film_thickness_m"]) == len(lub["lambda"]) == len(lub["regime"]) == len(lub["friction_coefficient"]) == n
    # Report §III.3: shafts 10081 lb in/rad = 10081 * 4.4482216 * 0.0254 = 1139.000 N m/rad.
    assert shafts["input"]["stiffness_N_m_per_rad"] == pytest.approx(1139.000, rel=1e-6)
    assert shafts["pinion_body"]["inertia_kg_m2"] == pytest.approx(0.02947 * 4.4482216152605 * INCH, rel=1e-9)


def test_shaft_by_dimensions_and_oil_by_properties(tmp_path, capsys):
    text = GOOD + textwrap.dedent(
        """
        [shafts]
        output_stiffness = "2000 N*m/rad"
        [shafts.input]
        outer_diameter = "20 mm"
        length = "0.5 m"
        shear_modulus = "80 GPa"
        [lubrication]
        viscosity = "20 cP"
        pressure_viscosity = "2e-8 1/Pa"
        roughness_pinion = "0.3 um"
        roughness_gear = "0.4 um"
        friction_model = "constant"
        friction_coefficient = 0.06
        """
    )
    data = json.loads(run(capsys, "run", str(write(tmp_path, text)), "--json")[1])
    # J = pi 0.02^4 / 32 = 1.5707963e-8, K = J G / l = 2513.274 N m/rad (see tests/test_shafts.py)
    assert data["shafts"]["input"]["stiffness_N_m_per_rad"] == pytest.approx(2513.274, rel=1e-6)
    assert data["shafts"]["output"]["stiffness_N_m_per_rad"] == pytest.approx(2000.0)
    assert data["lubrication"]["viscosity_Pa_s"] == pytest.approx(0.02)
    assert data["lubrication"]["composite_roughness_m"] == pytest.approx(0.5e-6)
    assert set(data["lubrication"]["friction_coefficient"]) == {0.06}


@pytest.mark.parametrize(
    "extra, location, words",
    [
        ('[lubrication]\noil = "castor"\n', "[lubrication] oil", "unknown oil preset 'castor'"),
        ('[lubrication]\nfriction_model = "coulomb"\n', "[lubrication] friction_model", "buckingham, benedict-kelley, constant, none"),
        ('[lubrication]\nviscosity = "-3 cP"\npressure_viscosity = "2e-8 1/Pa"\n', "[lubrication] viscosity", "> 0"),
        ('[lubrication]\nroughness_gear = "-1 um"\n', "[lubrication] roughness_gear", "> 0"),
        ('[lubrication]\nviscosity = "3 cP"\n', "[lubrication] pressure_viscosity", "go together"),
        ('[shafts]\ninput_stiffness = "3 m"\n', "[shafts] input_stiffness", "torsional stiffness"),
        ('[shafts.input]\nlength = 1\n', "[shafts.input] outer_diameter", "missing required key"),
        ('[shafts.output]\nouter_diameter = 1\nlength = 1\ninner_diameter = 2\n', "[shafts.output]", "inner_diameter"),
    ],
)
def test_lubrication_and_shaft_errors(extra, location, words, tmp_path, capsys):
    code, _, err = run(capsys, "run", str(write(tmp_path, GOOD + extra)))
    assert code == EXIT_BAD_INPUT
    assert location in err and words in err, err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("preset", preset_names())
def test_presets_run_clean(preset, capsys):
    # Issue 12: a newcomer's first command gets no warning about our own preset.
    code, _, err = run(capsys, "run", preset)
    assert code == 0
    assert err == ""


def test_validity_warnings_are_one_line_each(tmp_path, capsys):
    # Benedict-Kelley at lambda ~ 0.11 (report §II.5.2: it holds for 1-2) and a 3 GPa pinion
    # outside AGMA 2001 / ISO 6336: each a single "gearlib: warning:" line.
    text = preset_text("nasa-baseline").replace('"buckingham"', '"benedict-kelley"').replace("youngs_modulus = 30e6", 'youngs_modulus = "3 GPa"', 1)
    code, _, err = run(capsys, "run", str(write(tmp_path, text)), "--json")  # --json: the ratings too
    assert code == 0
    lines = err.strip().splitlines()
    assert len(lines) >= 2 and all(line.startswith("gearlib: warning: ") for line in lines), err
    assert any("Benedict-Kelley" in line for line in lines) and any("ISO 6336" in line for line in lines)


@pytest.mark.parametrize(
    "extra, location, words",
    [
        ("[damping]\nmesh_ratio = 1.5\n", "[damping] mesh_ratio", "[0, 1)"),
        ("[motor]\ninertia = -1\n", "[motor] inertia", "> 0"),
        ("[load]\ninertia = 0\n", "[load] inertia", "> 0"),
        ("[operation]\nspeed = 0\n", "[operation] speed", "> 0"),
        ('[mesh]\nstiffness = "5 lbf"\n', "[mesh] stiffness", "stiffness"),
    ],
)
def test_dynamics_section_errors(extra, location, words, tmp_path, capsys):
    code, _, err = run(capsys, "run", str(write(tmp_path, GOOD + extra)))
    assert code == EXIT_BAD_INPUT
    assert location in err and words in err, err


def preset_text_with(old, new):
    from gearlib.case import preset_text

    text = preset_text("nasa-baseline")
    assert old in text
    return text.replace(old, new, 1)


def test_json_ratings_object(capsys):
    data = json.loads(run(capsys, "run", "nasa-baseline", "--json")[1])["ratings"]
    for key in ("agma_ross", "agma_wellauer", "buckingham_dynamic_load_N", "agma_2001_kv", "iso_6336_kv"):
        assert "value" in data[key] and "inputs" in data[key], key
        assert data[key]["load_ratio"] >= 1.0
    # the 1927 factor divides the load: its load ratio is its reciprocal
    assert data["agma_ross"]["load_ratio"] == pytest.approx(1 / data["agma_ross"]["value"])
    assert data["agma_2001_kv"]["inputs"]["transmission_accuracy_Qv"] == 11
    assert data["iso_6336_kv"]["inputs"]["iso_1328_grade"] == 5


@pytest.mark.parametrize(
    "extra, location, words",
    [
        ("[accuracy]\nagma_2001 = 13\n", "[accuracy] agma_2001", "5-11"),
        ("[accuracy]\niso_1328 = 14\n", "[accuracy] iso_1328", "0-12"),
        ("[accuracy]\nprofile_error = -0.001\n", "[accuracy] profile_error", ">= 0"),
    ],
)
def test_accuracy_errors(extra, location, words, tmp_path, capsys):
    code, _, err = run(capsys, "run", str(write(tmp_path, GOOD + extra)))
    assert code == EXIT_BAD_INPUT and location in err and words in err, err


def test_presets_and_help_start_without_the_numerical_core():
    """Issue 26 (its command-line part): `gearlib presets` and `gearlib --help` import no numpy, scipy, matplotlib,
    pandas, numba or pint; each command imports what it needs when it runs (gearlib.casefiles holds what they
    share).  Measured on this machine: presets 0.053 s and --help 0.050 s against 0.094 s for `import numpy`."""
    import subprocess
    import sys

    heavy = "numpy scipy matplotlib pandas numba pint".split()
    for args in (["presets"], ["--help"]):
        code = (f"import sys\nfrom gearlib.cli import main\ntry:\n    main({args!r})\nexcept SystemExit:\n    pass\n"
                f"print(sorted({{m.split('.')[0] for m in sys.modules}} & {set(heavy)!r}))")
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip().splitlines()[-1]
        assert out == "[]", f"gearlib {' '.join(args)} imported {out}"


def test_run_imports_only_what_the_case_needs():
    """Issue 26: `gearlib run nasa-baseline` (no [sweep], no --out) imports no matplotlib, pandas, ipywidgets, tqdm
    or pint: its values are in bare units and units of gearlib.units.COMMON_FACTORS, read without pint.  Measured on
    this machine (best of 5, bytecode compiled): 0.83 s against 0.44 s for `import numpy, scipy.linalg, numba`."""
    import subprocess
    import sys

    unneeded = "matplotlib pandas ipywidgets tqdm pint".split()
    code = (f"import sys\nfrom gearlib.cli import main\nassert main(['run', 'nasa-baseline']) == 0\n"
            f"print(sorted({{m.split('.')[0] for m in sys.modules}} & {set(unneeded)!r}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip().splitlines()[-1]
    assert out == "[]", f"gearlib run nasa-baseline imported {out}"
