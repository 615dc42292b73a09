"""Tests of gearlib.study (report §III.3): sweeps, peaks, parameters, and the CLI [sweep]."""

import json
import warnings

import numpy as np
import pytest

from gearlib.case import load_case
from gearlib.cli import EXIT_BAD_INPUT, main
from gearlib.dynamics import steady_state
from gearlib.study import check_speeds, parameter_study, speed_sweep, vary

LBF = 4.4482216152605


@pytest.fixture(scope="module")
def case():
    return load_case("nasa-baseline")


@pytest.fixture(scope="module")
def system(case):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return case.gear_system()


@pytest.fixture(scope="module")
def sweep(system):
    return speed_sweep(system, np.linspace(500, 16000, 125))


@pytest.mark.parametrize("preset", ["nasa-baseline", "nasa-baseline-computed"])
def test_peaks_of_the_baseline(preset):
    """Main resonance below the mesh-mode critical speed, a second peak near half of it (report §III.3.1).

    The report (§III.3): critical speed 8688 rpm; "the major peak occurs at
    the natural frequency", the second at the principal parametric resonance,
    "about half". Measured on the 125-speed grid: nasa-baseline (the report's
    3.5355e6 lb/in, critical speed 8688.7 rpm) peaks at 7375 rpm (DF 3.48),
    15 % below, and nasa-baseline-computed (2.765e6 lb/in, 7684 rpm) at
    6500 rpm (DF 3.50), 15 % below: near resonance the teeth separate, which
    softens the mesh and bends the peak to lower speed.  Tolerance: within
    20 % below each system's own linear critical speed.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        system = load_case(preset).gear_system()
    sweep = speed_sweep(system, np.linspace(500, 16000, 125))
    main_peak, parametric = [p for p in sweep.peaks if p.kind in ("main", "parametric")]
    critical = system.modal().critical_speeds[-1]
    assert 0.80 * critical <= main_peak.speed_rpm <= critical
    assert 0.4 <= parametric.speed_rpm / main_peak.speed_rpm <= 0.65
    assert main_peak.dynamic_factor > parametric.dynamic_factor > 1.5
    assert sweep.converged.all() and sweep.stable.all()


def test_sweep_equals_single_speed_solves(system):
    speeds = np.array([2000.0, 6500.0, 7000.0, 12000.0])
    swept = speed_sweep(system, speeds)
    single = [steady_state(system, rpm).dynamic_factor for rpm in speeds]
    np.testing.assert_allclose(swept.dynamic_factor, single, rtol=1e-8)


def test_interrupted_sweep_returns_what_is_done(system, monkeypatch):
    import gearlib.study as study

    calls = {"n": 0}
    real = study.steady_state

    def interrupting(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] == 4:
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    monkeypatch.setattr(study, "steady_state", interrupting)
    # every speed through steady_state (not the batched linear solve), so the 4th call interrupts
    monkeypatch.setattr(study, "linear_steady_states", lambda system, speeds, substeps=None: [None] * len(speeds))
    result = speed_sweep(system, np.linspace(1000, 5000, 10))
    assert not result.complete
    assert result.speed_rpm.size == 3
    np.testing.assert_allclose(result.speed_rpm, np.linspace(1000, 5000, 10)[:3])


def test_frames_and_csv(sweep, tmp_path):
    frame = sweep.to_frame()
    assert len(frame) == sweep.speed_rpm.size * sweep.dynamic_load.shape[1]
    assert {"speed_rpm", "position", "dynamic_load_N", "separation"} <= set(frame)
    path = tmp_path / "sweep.csv"
    sweep.to_csv(path)
    assert path.read_text().splitlines()[0].startswith("speed_rpm,position")
    d = sweep.to_dict()
    assert len(d["speed_rpm"]) == len(d["dynamic_factor"]) == len(d["separation"])
    assert d["peaks"][0]["kind"] == "main"


def test_diametral_pitch_keeps_diameter_and_changes_contact_ratio(case):
    fine = vary(case, "diametral_pitch", 12.0)
    # 4.5 in pitch diameter at 12 teeth/in: 54 teeth; contact ratio grows with the teeth (§III.3.5)
    assert fine.pair.pinion.teeth == 54
    assert fine.pair.pinion.pitch_radius == pytest.approx(case.pair.pinion.pitch_radius)
    assert fine.pair.contact_ratio > case.pair.contact_ratio


def test_bad_inputs(case):
    with pytest.raises(ValueError, match="speed_max must exceed speed_min"):
        check_speeds(5000, 1000, 10)
    with pytest.raises(ValueError, match="points must be a whole number >= 2; got 1"):
        check_speeds(1000, 5000, 1)
    with pytest.raises(ValueError, match="unknown study parameter 'temperature'; valid parameters: transmitted_load"):
        vary(case, "temperature", 1.0)


SWEEP_CASE = """
units = "US"
[pinion]
teeth = 36
diametral_pitch = 8
[gear]
teeth = 36
diametral_pitch = 8
[sweep]
speed_min = 1000
speed_max = 9000
points = 9
"""


def test_cli_sweep_json_and_out(tmp_path, capsys):
    path = tmp_path / "sweep.toml"
    path.write_text(SWEEP_CASE)
    assert main(["run", str(path), "--json", "--out", str(tmp_path / "out")]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data["sweep"]["speed_rpm"]) == 9
    assert {"speed_rpm", "dynamic_factor"} <= set(data["sweep"]["peaks"][0])
    assert (tmp_path / "out" / "sweep-sweep.csv").is_file()
    assert (tmp_path / "out" / "sweep-sweep.png").stat().st_size > 1000


@pytest.mark.parametrize(
    "extra, location, words",
    [
        ("speed_min = 5000\nspeed_max = 1000\npoints = 5\n", "[sweep]", "speed_max must exceed speed_min"),
        ("speed_min = 1000\nspeed_max = 5000\npoints = 1\n", "[sweep]", "points must be a whole number >= 2"),
        ('speed_min = 1000\nspeed_max = 5000\npoints = 5\nparameter = "temperature"\n', "[sweep] parameter", "transmitted_load"),
        ('speed_min = 1000\nspeed_max = 5000\npoints = 5\nparameter = "transmitted_load"\n', "[sweep] values", "list of values"),
    ],
)
def test_cli_sweep_errors(extra, location, words, tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(SWEEP_CASE.split("[sweep]")[0] + "[sweep]\n" + extra)
    assert main(["run", str(path)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert location in err and words in err, err


def test_extreme_systems_raise_quickly_through_sweeps(system, case):
    """Issue 12: a sweep over a system the solver cannot resolve raises at once, the label in front."""
    import dataclasses
    import time

    start = time.perf_counter()
    tiny = dataclasses.replace(system, pinion_inertia=1e-300)
    with pytest.raises(ValueError, match=r"^light pinion: at 500 rpm the highest natural frequency .* pinion inertia 1e-300 kg m\^2"):
        speed_sweep(tiny, np.linspace(500, 20000, 50), label="light pinion")
    with pytest.raises(ValueError, match=r"^at 1e-300 rpm the highest natural frequency"):
        speed_sweep(system, [1e-300, 1000.0])
    with pytest.raises(ValueError, match=r"1e\+20"):
        parameter_study(case, "shaft_stiffness", [1e20], np.linspace(500, 20000, 50))
    assert time.perf_counter() - start < 15.0


def test_sweep_stays_fast_while_two_busy_processes_hold_the_cores(system):
    # Issue 13: with a multithreaded BLAS a sweep of 7x7 numerics ran 20-40x slower while two other
    # processes were busy; gearlib holds BLAS to one thread around its own calls (threadpoolctl).
    import subprocess
    import sys
    import time

    speeds = np.linspace(2000, 9000, 60)

    def best_time():
        times = []
        for _ in range(2):
            start = time.perf_counter()
            speed_sweep(system, speeds)
            times.append(time.perf_counter() - start)
        return min(times)

    idle = best_time()
    busy = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(2)]
    try:
        time.sleep(0.3)  # let them take the cores
        loaded = best_time()
    finally:
        for process in busy:
            process.kill()
            process.wait()
    assert loaded <= 3.0 * idle, f"sweep took {loaded:.3f} s with two busy processes, {idle:.3f} s idle"


def test_batched_linear_solve_agrees_with_the_substep_solve(system, monkeypatch):
    # Issue 13: the batched in-contact solve (one eigendecomposition per interval for every speed)
    # gives today's substep-by-substep results to 1e-9 where the teeth stay in contact.
    import gearlib.dynamics as dynamics
    from gearlib.dynamics import periodic  # steady_state looks _linear_solutions up there

    speeds = np.array([600.0, 1500.0, 2500.0, 11000.0, 19000.0])
    batched = dynamics.linear_steady_states(system, speeds)
    assert all(r is not None for r in batched)
    monkeypatch.setattr(periodic, "_linear_solutions", lambda system, speeds, substeps=None: [None] * len(speeds))
    for rpm, fast in zip(speeds, batched):
        slow = dynamics.steady_state(system, rpm)
        assert fast.dynamic_factor == pytest.approx(slow.dynamic_factor, rel=1e-9)
        np.testing.assert_allclose(fast.dynamic_load, slow.dynamic_load, rtol=0, atol=1e-9 * slow.static_load)
        np.testing.assert_allclose(fast.load_samples, slow.load_samples, rtol=0, atol=1e-9 * slow.static_load)
        assert fast.peak_factor == pytest.approx(slow.peak_factor, rel=1e-9)
        assert (fast.converged, fast.stable, fast.separated, fast.substeps) == (slow.converged, slow.stable, slow.separated, slow.substeps)
