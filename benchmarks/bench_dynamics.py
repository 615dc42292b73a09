"""Benchmark: the default steady-state solver against the brute-force solve_ivp reference.

Both solve the nasa-baseline-computed system (report §III.3 inertias, shafts and
damping, gearlib's computed mesh stiffness, friction) at the same speeds:
below, at and above the main resonance.  The reference integrates the
equations with scipy's DOP853 at rtol 1e-10 from the mean-load equilibrium
for enough mesh periods that the transient dies out.

Run:  .venv/bin/python benchmarks/bench_dynamics.py
"""

from __future__ import annotations

import time
import warnings

from gearlib.case import load_case
from gearlib.dynamics import reference_response, steady_state

SPEEDS_RPM = (3000.0, 7600.0, 12000.0)
REFERENCE_PERIODS = 25


def main() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        system = load_case("nasa-baseline-computed").gear_system()
    print(f"{'speed':>8s} {'gearlib DF':>11s} {'reference DF':>13s} {'difference':>11s} {'gearlib':>10s} {'reference':>10s} {'ratio':>8s}")
    total_fast = total_slow = 0.0
    for rpm in SPEEDS_RPM:
        start = time.perf_counter()
        for _ in range(5):
            fast = steady_state(system, rpm)
        t_fast = (time.perf_counter() - start) / 5
        start = time.perf_counter()
        slow = reference_response(system, rpm, periods=REFERENCE_PERIODS)
        t_slow = time.perf_counter() - start
        df_ref = slow.max() / system.transmitted_load
        total_fast += t_fast
        total_slow += t_slow
        print(
            f"{rpm:8.0f} {fast.dynamic_factor:11.5f} {df_ref:13.5f} {abs(fast.dynamic_factor / df_ref - 1):10.2e} "
            f"{t_fast * 1e3:8.1f}ms {t_slow:9.2f}s {t_slow / t_fast:7.0f}x"
        )
    print(f"all speeds: gearlib {total_fast * 1e3:.1f} ms, reference {total_slow:.1f} s, ratio {total_slow / total_fast:.0f}x")


if __name__ == "__main__":
    main()
