"""Benchmark: a speed sweep with profile deviations against one without (issue 16: at most 2x).

The nasa-baseline system is swept up over 200 speeds, 500 to 20000 rpm
(gearlib.study.speed_sweep), as it is and with a synthetic tip-relief-like
separation: each pair's separation rises linearly from zero to 20 um over
the last 30 % of its path of contact (A to D), so the pair that is leaving
mesh lets go of its load before D.  The best of several runs of each is
printed, and their ratio against issue 16's target of 2; the two sweeps are
timed in turn, so that a burst of other work on the (noisy, two-core)
machine slows both alike.  (The separation
stands in for the deviations of gearlib.modification, which the
static side computes; the dynamics take any (P, n) separations.)

Since issue 24 the relieved sweep solves, in its instability band (about 15200-16600 rpm, where no
period-1 orbit is stable: a principal parametric resonance of the mesh mode), the motion the gears
settle on, a period-2 orbit, instead of reporting the unstable period-1 one; that costs more than
issue 16's 2x, which was measured before the band's attractor was computed.  The speeds and the
attractor are printed.

Run:  .venv/bin/python benchmarks/bench_pair_contact.py [--repeats N]
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import sys
import warnings
from pathlib import Path

import numpy as np

from gearlib.case import load_case
from gearlib.dynamics import GearSystem, MeshStiffnessCurve
from gearlib.study import speed_sweep

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_study import best_time  # noqa: E402  (the benchmarks' shared timer)

SPEEDS = np.linspace(500.0, 20000.0, 200)
RELIEF_AMOUNT = 20e-6  # [m]
RELIEF_START = 0.7  # fraction of the path of contact, A (0) to D (1) [-]
TARGET_RATIO = 2.0


def path_fraction(cycle) -> np.ndarray:
    """Where each pair of a :class:`gearlib.mesh.MeshCycle` is along its path of contact, 0 at A to 1 at D, shape (2, n). [-]"""
    points = cycle.pair.line_of_action_points
    return (cycle.pair_positions - points["A"]) / (points["D"] - points["A"])


def linear_tip_relief(fraction: np.ndarray, amount: float = RELIEF_AMOUNT, start: float = RELIEF_START) -> np.ndarray:
    """Separation rising linearly from 0 at path fraction ``start`` to ``amount`` at D (fraction 1). [m]"""
    return amount * np.clip((fraction - start) / (1.0 - start), 0.0, 1.0)


def relieved(system: GearSystem, cycle, amount: float = RELIEF_AMOUNT, start: float = RELIEF_START) -> GearSystem:
    """``system`` with :func:`linear_tip_relief` on each pair of its mesh (its pair stiffnesses kept)."""
    separation = np.where(system.mesh.pair_stiffness > 0, linear_tip_relief(path_fraction(cycle), amount, start), 0.0)
    mesh = MeshStiffnessCurve(system.mesh.stiffness, system.mesh.pair_stiffness, separation)
    return dataclasses.replace(system, mesh=mesh)


def main(argv=None) -> float:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=5, help="timed repeats of each sweep (best is printed)")
    args = parser.parse_args(argv)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        case = load_case("nasa-baseline")
        plain = case.gear_system()
        modified = relieved(plain, case.mesh_cycle())
    print(f"load average (1, 5, 15 min): {', '.join(f'{x:.2f}' for x in os.getloadavg())} on {os.cpu_count()} cores")
    speed_sweep(plain, SPEEDS[:5])  # warm-up: imports, caches
    speed_sweep(modified, SPEEDS[:5])
    t_plain, t_modified = math.inf, math.inf
    for _ in range(args.repeats):  # in turn, so that a burst of other work on the machine slows both alike
        t, sweep_plain = best_time(lambda: speed_sweep(plain, SPEEDS, direction="up"), 1)
        t_plain = min(t_plain, t)
        t, sweep_modified = best_time(lambda: speed_sweep(modified, SPEEDS, direction="up"), 1)
        t_modified = min(t_modified, t)
    ratio = t_modified / t_plain
    print(f"200-speed upward sweep of nasa-baseline, 500-20000 rpm (best of {args.repeats}, the two in turn)")
    print(f"  without deviations     : {t_plain:8.3f} s, {int(np.sum(sweep_plain.separated))} speeds separate, "
          f"peak DF {np.max(sweep_plain.dynamic_factor):.3f}")
    print(f"  with {RELIEF_AMOUNT * 1e6:.0f} um tip relief  : {t_modified:8.3f} s, {int(np.sum(sweep_modified.separated))} speeds separate, "
          f"peak DF {np.max(sweep_modified.dynamic_factor):.3f}")
    print(f"  ratio                  : {ratio:8.2f} x (target {TARGET_RATIO:g} x: {'meets' if ratio <= TARGET_RATIO else 'MISSES'})")
    band = sweep_modified.response_type != "period-1"
    if band.any():  # issue 24: where no period-1 orbit is stable the sweep solves the attractor, which issue 16's target predates
        print(f"  the relieved sweep has no stable period-1 orbit at {int(band.sum())} speeds, "
              f"{sweep_modified.speed_rpm[band].min():.0f}-{sweep_modified.speed_rpm[band].max():.0f} rpm: there it follows the "
              f"attractor ({', '.join(sorted(set(sweep_modified.response_type[band])))}), DF up to "
              f"{sweep_modified.dynamic_factor[band].max():.3f}")
    return ratio


if __name__ == "__main__":
    main()
