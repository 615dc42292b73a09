"""Benchmark: speed sweeps of nasa-baseline against their targets (issue 13).

1. A 200-speed sweep, 500 to 20000 rpm (gearlib.study.speed_sweep swept up,
   as the report sweeps): best of five, against issue 13's target of 0.1 s.
2. The same speeds done by the single-speed brute-force solve_ivp reference
   (gearlib.dynamics.reference_response, 25 mesh periods): it takes seconds
   a speed, so by default it is timed on an evenly spaced subset and its
   total is extrapolated (printed as such); pass --reference-speeds 200 for
   all.  The ratio (reference per speed / sweep per speed) is printed with
   its target of 3000.  The reference starts on the sweep's orbit at each
   timed speed, so the largest dynamic-factor difference (target 5e-4) says
   whether that orbit is an attracting periodic solution of the same
   equations.  (Started from the static state instead, the reference has not
   settled after 25 periods at low speed, where the shaft modes are lightly
   damped, and inside a band of coexisting solutions it may reach the other
   one.)
3. Figure III.5's response surface at 500 speeds (the sweep's dynamic load
   over speed and contact position), against the target of 0.3 s.
4. The two-way sweep (direction "both", the default: up and down branches,
   their coexistence bands, jumps and envelope) at the same 200 speeds.

The machine's load average is printed first: the machines are noisy, so
read the ratios, and the best-of-N times, rather than a single time.

Run:  .venv/bin/python benchmarks/bench_study.py [--reference-speeds N]
"""

from __future__ import annotations

import argparse
import os
import time
import warnings

import numpy as np

from gearlib.case import load_case
from gearlib.dynamics import reference_response
from gearlib.study import speed_sweep

SPEEDS = np.linspace(500.0, 20000.0, 200)
SURFACE_SPEEDS = np.linspace(500.0, 20000.0, 500)
TARGETS = {"sweep_s": 0.1, "ratio": 3000.0, "difference": 5e-4, "surface_s": 0.3}


def best_time(function, repeats: int) -> tuple[float, object]:
    """Smallest wall time of ``repeats`` calls, and the last result. [s]"""
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def verdict(ok: bool) -> str:
    return "meets" if ok else "MISSES"


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--reference-speeds", type=int, default=6, help="how many of the 200 speeds to time the reference on")
    parser.add_argument("--periods", type=int, default=25, help="mesh periods the reference integrates")
    parser.add_argument("--repeats", type=int, default=5, help="timed repeats of each sweep (best is printed)")
    args = parser.parse_args()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        system = load_case("nasa-baseline").gear_system()
    print(f"load average (1, 5, 15 min): {', '.join(f'{x:.2f}' for x in os.getloadavg())} on {os.cpu_count()} cores")

    speed_sweep(system, SPEEDS[:5])  # warm-up: imports, caches
    t_sweep, sweep = best_time(lambda: speed_sweep(system, SPEEDS, direction="up"), args.repeats)
    subset = SPEEDS[np.linspace(0, SPEEDS.size - 1, args.reference_speeds).round().astype(int)]
    start = time.perf_counter()
    errors = []
    for rpm in subset:
        k = int(np.argmin(np.abs(SPEEDS - rpm)))
        load = reference_response(system, rpm, periods=args.periods, initial_state=sweep.initial_state[k])
        errors.append(abs(load.max() / system.transmitted_load / sweep.dynamic_factor[k] - 1))
    t_subset = time.perf_counter() - start
    t_reference = t_subset / subset.size * SPEEDS.size
    ratio = t_reference / t_sweep
    label = "measured" if subset.size == SPEEDS.size else f"extrapolated from {subset.size} speeds ({t_subset:.1f} s)"
    t_surface, surface = best_time(lambda: speed_sweep(system, SURFACE_SPEEDS, direction="up"), max(2, args.repeats // 2))
    t_both, both = best_time(lambda: speed_sweep(system, SPEEDS, direction="both"), args.repeats)

    print("200-speed sweep of nasa-baseline, 500-20000 rpm")
    print(f"  gearlib.study.speed_sweep        : {t_sweep:8.3f} s (best of {args.repeats}; target {TARGETS['sweep_s']} s: {verdict(t_sweep <= TARGETS['sweep_s'])})")
    print(f"  per speed                        : {t_sweep / SPEEDS.size * 1e3:8.2f} ms, {int(sweep.separated.sum())} of {SPEEDS.size} speeds separate")
    print(f"  solve_ivp reference at each speed: {t_reference:8.1f} s ({label})")
    print(f"  ratio                            : {ratio:8.0f} x (target {TARGETS['ratio']:.0f} x: {verdict(ratio >= TARGETS['ratio'])})")
    worst = max(errors)
    print(f"  largest dynamic factor difference on the timed speeds: {worst:.1e} (relative; reference started on the orbit; target {TARGETS['difference']:.0e}: {verdict(worst <= TARGETS['difference'])})")
    main_peak = sweep.peaks[0]
    print(f"  main resonance {main_peak.speed_rpm:.0f} rpm, DF {main_peak.dynamic_factor:.3f}; all converged: {bool(sweep.converged.all())}")
    print("Figure III.5 surface, 500 speeds x 121 contact positions")
    print(f"  gearlib.study.speed_sweep        : {t_surface:8.3f} s (target {TARGETS['surface_s']} s: {verdict(t_surface <= TARGETS['surface_s'])}); "
          f"surface {surface.dynamic_load.shape}")
    print("Two-way sweep (up and down branches, envelope), the same 200 speeds")
    print(f"  gearlib.study.speed_sweep        : {t_both:8.3f} s (best of {args.repeats}; {t_both / t_sweep:.1f} x the upward sweep)")
    bands = ", ".join(f"{lo:.0f}-{hi:.0f} rpm" for lo, hi in both.bands) or "none"
    print(f"  coexistence bands                : {bands}")
    for jump in both.jumps:
        print(f"  jump swept {jump.direction:4s}                  : near {jump.speed_rpm:.0f} rpm, DF {jump.dynamic_factor_before:.3f} -> {jump.dynamic_factor_after:.3f}")
    top = both.peaks[0]
    print(f"  envelope peak                    : {top.speed_rpm:.0f} rpm, DF {top.dynamic_factor:.3f} (on the {both.branch[int(np.argmax(both.dynamic_factor))]} branch)")


if __name__ == "__main__":
    main()
