"""The benchmark scripts run, and their reference implementations agree with gearlib."""

import importlib.util
import sys
from pathlib import Path

import numpy as np

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


def load(name):
    spec = importlib.util.spec_from_file_location(name, BENCHMARKS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def test_stiffness_benchmark_reference_agrees():
    bench = load("bench_stiffness")
    from gearlib.case import preset_pair
    from gearlib.mesh import mesh_cycle

    pair = preset_pair()
    np.testing.assert_allclose(bench.mesh_stiffness_loop(pair), mesh_cycle(pair, bench.LOAD).mesh_stiffness, rtol=1e-9)


def test_study_and_dynamics_benchmarks_import():
    for name in ("bench_dynamics", "bench_study", "bench_branches"):
        module = load(name)
        assert callable(module.main)


def test_widget_benchmark_times_an_explorer_and_checks_the_limit(capsys):
    """bench_widgets drives every control of an explorer, prints its row, and --check fails past --limit."""
    bench = load("bench_widgets")
    assert bench.main(["--only", "dynamics", "--check", "--limit", "1e-9"]) == 1
    out = capsys.readouterr().out
    assert "load average" in out
    (row,) = [line for line in out.splitlines() if line.startswith("dynamics")]
    assert int(row.split()[1]) == 16  # 4 sliders, each to its min, middle and max, then back to its default
    assert "redraw(s) over 1e-09 s" in out
