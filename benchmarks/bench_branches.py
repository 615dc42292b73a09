"""Benchmark: the hidden branches of two-way sweeps, and a check of each by solve_ivp (issue 24).

A two-way sweep (gearlib.study.speed_sweep, direction "both") follows the
branch reached sweeping up and the one reached sweeping down, then looks for
further stable periodic solutions from seeded starts (gearlib.study.seed_states)
and follows each one it finds both ways: SweepResult.others.  The envelope
(the design dynamic factor) takes them all.  For each preset (nasa-baseline,
nasa-gear-noise-rig, metric-shifted) at mesh damping ratios 0.02, 0.05 and
0.10, this script

1. times a two-way sweep over 200 speeds from 0.05 to 2.3 times the preset's
   mesh-mode critical speed (system.modal().critical_speeds[-1]), best of
   --repeats, by stage (gearlib.study.sweep_stages): the upward branch, the
   downward branch, the seeded search;
2. lists every seeded branch: its speeds, its largest dynamic factor (DF)
   and where, whether the back flanks strike anywhere on it, its largest
   and smallest mesh deflection over a mesh period in static deflections
   (each speed's orbit solved again by steady_state from the branch's
   state: DynamicResponse.deflection_samples, back_side_contact; the
   backlash in static deflections is printed with the preset), and by how
   much it rises above the envelope of the up and down branches alone;
   Columns: speeds rpm (the branch's lowest and highest grid speed), n
   (its grid speeds), per (of them periodic: converged and stable), peak DF
   and at rpm, back (speeds where the back flanks strike), x max / at rpm
   and x min (mesh deflection over a period, in static deflections), rise /
   at rpm (the largest relative rise of the branch's DF over the up/down
   envelope at a speed), resolve (the largest relative DF difference of the
   steady_state re-solve from the branch's states);
3. prints, per sweep, how the envelope changes against the up and down
   branches alone: the largest relative increase at a speed, and the design
   value (the largest DF over the speeds) before and after;
4. checks each seeded branch at its peak and at its middle speed with the
   brute-force integration gearlib.dynamics.reference_response (scipy
   solve_ivp on the same equations: no matrix exponentials, no contact
   modes): started ON the orbit (--on-periods mesh periods: the orbit is a
   periodic solution of the equations and the motion stays on it), and from
   the orbit with its mesh deflection x scaled by 1.02 and by 0.98
   (--perturbed-periods: the motion returns to it).  Each prints the
   relative DF difference from the sweep's, |DF_ref / DF_sweep - 1|; the
   perturbed runs also print the difference over their first period, so
   that the decay can be read, the DF of their last period, and the DF of
   the orbit gearlib reaches from the same perturbed start (its own time
   stepping, gearlib.dynamics.periodic.settled_states, for as many periods,
   then Newton): near a fold a stable orbit's basin can be narrower than
   2 %, and then both should leave it for the same other orbit.

The reference costs about 0.3 to 1 s a mesh period here, so the checks
dominate the run (tens of minutes for all nine sweeps).  The machine's load
average is printed first.

Run:  .venv/bin/python benchmarks/bench_branches.py [--quick] [--on-periods N] [--perturbed-periods N]
      (--quick: nasa-baseline at mesh damping ratio 0.05 alone)
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import time
import warnings

import numpy as np

from gearlib.case import load_case
from gearlib.dynamics import reference_response, steady_state
from gearlib.dynamics.contact import X
from gearlib.dynamics.periodic import settled_states
from gearlib.study import sweep_stages

PRESETS = ("nasa-baseline", "nasa-gear-noise-rig", "metric-shifted")
DAMPING_RATIOS = (0.02, 0.05, 0.10)
SPAN = (0.05, 2.3)
"""Speeds swept, as multiples of the mesh-mode critical speed. [-]"""
POINTS = 200
PERTURBATION = 0.02
"""Relative change of the orbit's mesh deflection at the start of the perturbed reference runs. [-]"""


def periodic_envelope(up, down) -> np.ndarray:
    """The up and down branches' envelope as the sweep forms it: the larger DF among the periodic ones. [-]"""
    periodic_up, periodic_down = up.converged & up.stable, down.converged & down.stable
    larger = np.maximum(up.dynamic_factor, down.dynamic_factor)
    return np.where(periodic_up & periodic_down, larger,
                    np.where(periodic_up, up.dynamic_factor, np.where(periodic_down, down.dynamic_factor, larger)))


def timed_sweep(system, speeds, repeats):
    """The two-way sweep by stages, best of ``repeats``: (result, the up/down envelope alone, times [s]).

    The times are of the whole sweep, of the upward branch, of the downward
    one, and of the seeded search with its branches (None where the search
    found nothing: sweep_stages then yields no third stage, and the search's
    time is counted in the downward branch's).
    """
    best = None
    for _ in range(repeats):
        marks, results = [time.perf_counter()], []
        for result in sweep_stages(system, speeds, direction="both"):
            marks.append(time.perf_counter())
            results.append(result)
        times = np.diff(marks)
        timing = (marks[-1] - marks[0], times[0], times[1], times[2] if len(times) > 2 else None)
        if best is None or timing[0] < best[0]:
            best = timing
    final = results[-1]
    return final, periodic_envelope(final.up, final.down), best


def branch_row(system, branch, envelope_ud, speeds) -> dict:
    """What one seeded branch is: its span, peak, back-side contact, deflections, and rise over the up/down envelope."""
    index = np.searchsorted(speeds, branch.speed_rpm)
    periodic = branch.converged & branch.stable
    k = int(np.argmax(np.where(periodic, branch.dynamic_factor, -np.inf)))
    static = system.static_deflection()
    largest, smallest, back, where_largest, resolved = -np.inf, np.inf, 0, np.nan, 0.0
    for rpm, state, df in zip(branch.speed_rpm, branch.initial_state, branch.dynamic_factor):
        response = steady_state(system, float(rpm), initial_state=state, settling_periods=0)
        resolved = max(resolved, abs(response.dynamic_factor / df - 1))
        x = response.deflection_samples / static
        back += bool(response.back_side_contact)
        if x.max() > largest:
            largest, where_largest = float(x.max()), float(rpm)
        smallest = min(smallest, float(x.min()))
    rise = branch.dynamic_factor / envelope_ud[index] - 1
    rise = np.where(periodic, rise, -np.inf)
    j = int(np.argmax(rise))
    return {
        "low": branch.speed_rpm.min(), "high": branch.speed_rpm.max(), "speeds": branch.speed_rpm.size,
        "periodic": int(periodic.sum()), "peak_df": branch.dynamic_factor[k], "peak_rpm": branch.speed_rpm[k],
        "back_side": back, "x_max": largest, "x_max_rpm": where_largest, "x_min": smallest,
        "rise": rise[j], "rise_rpm": branch.speed_rpm[j], "resolved": resolved, "peak_index": k,
    }


def reference_checks(system, branch, peak_index, on_periods, perturbed_periods) -> list[dict]:
    """The solve_ivp reference at the branch's peak and middle speeds: on the orbit, and from it perturbed by +-2 % in x."""
    load = system.transmitted_load
    picks = [("peak", peak_index), ("middle", branch.speed_rpm.size // 2)]
    rows, done = [], set()
    for name, k in picks:
        if k in done:
            continue
        done.add(k)
        rpm, state, df = float(branch.speed_rpm[k]), branch.initial_state[k], float(branch.dynamic_factor[k])
        start = time.perf_counter()
        on = reference_response(system, rpm, periods=on_periods, initial_state=state).max() / load
        row = {"where": name, "rpm": rpm, "df": df, "on": abs(on / df - 1)}
        for sign in (1, -1):
            z = np.array(state, dtype=float)
            z[X] *= 1 + sign * PERTURBATION
            first = reference_response(system, rpm, periods=1, initial_state=z).max() / load
            last = reference_response(system, rpm, periods=perturbed_periods, initial_state=z).max() / load
            row[f"first{sign:+d}"] = abs(first / df - 1)
            row[f"last{sign:+d}"] = abs(last / df - 1)
            row[f"ref{sign:+d}"] = last
            # gearlib from the same start: its own time stepping for as many periods, then Newton to the orbit it nears
            (settled,) = settled_states(system, rpm, [z], perturbed_periods)
            reached = steady_state(system, rpm, initial_state=settled, settling_periods=0)
            row[f"gearlib{sign:+d}"] = reached.dynamic_factor if reached.periodic else np.nan
        row["seconds"] = time.perf_counter() - start
        rows.append(row)
    return rows


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="nasa-baseline at mesh damping ratio 0.05 alone")
    parser.add_argument("--presets", nargs="+", default=list(PRESETS), help="presets to sweep")
    parser.add_argument("--damping", nargs="+", type=float, default=list(DAMPING_RATIOS), help="mesh damping ratios")
    parser.add_argument("--points", type=int, default=POINTS, help="speeds of each sweep's grid")
    parser.add_argument("--on-periods", type=int, default=20, help="mesh periods of the reference started on the orbit")
    parser.add_argument("--perturbed-periods", type=int, default=40, help="mesh periods of the references started perturbed")
    parser.add_argument("--repeats", type=int, default=3, help="timed repeats of each sweep (the best is printed)")
    parser.add_argument("--no-reference", action="store_true", help="skip the solve_ivp checks")
    args = parser.parse_args(argv)
    presets, ratios = (["nasa-baseline"], [0.05]) if args.quick else (args.presets, args.damping)
    print(f"load average (1, 5, 15 min): {', '.join(f'{x:.2f}' for x in os.getloadavg())} on {os.cpu_count()} cores")
    print(f"{args.points} speeds from {SPAN[0]} to {SPAN[1]} x the mesh-mode critical speed; reference: {args.on_periods} periods "
          f"on the orbit, {args.perturbed_periods} from it perturbed by +-{PERTURBATION:.0%} in x")
    checks, summary = [], []
    for name in presets:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            base = load_case(name).gear_system()
        for ratio in ratios:
            system = dataclasses.replace(base, mesh_damping_ratio=ratio)
            critical = float(system.modal().critical_speeds[-1])
            speeds = np.linspace(SPAN[0] * critical, SPAN[1] * critical, args.points)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                sweep_stages(system, speeds[:3], direction="up").__next__()  # warm-up: compile, caches
                sweep, envelope_ud, (t_total, t_up, t_down, t_seeded) = timed_sweep(system, speeds, args.repeats)
                rows = [branch_row(system, other, envelope_ud, speeds) for other in sweep.others]
            rise = sweep.dynamic_factor / envelope_ud - 1
            i = int(np.argmax(rise))
            print()
            print(f"{name}, mesh damping ratio {ratio:g}: critical speed {critical:.0f} rpm, sweep {speeds[0]:.0f}-{speeds[-1]:.0f} rpm, "
                  f"backlash {system.backlash / system.static_deflection():.1f} static deflections")
            stages = (f"down {t_down:.2f} s, seeded search and its branches {t_seeded:.2f} s" if t_seeded is not None
                      else f"down and the seeded search, which found nothing, {t_down:.2f} s")
            print(f"  sweep {t_total:.2f} s, best of {args.repeats} (up {t_up:.2f} s, {stages}); "
                  f"{len(sweep.others)} seeded branch(es); {int((~(sweep.converged & sweep.stable)).sum())} of {speeds.size} "
                  f"envelope rows not periodic (no stable orbit found there)")
            print(f"  design DF: up/down envelope {envelope_ud.max():.3f} -> with seeded branches {sweep.dynamic_factor.max():.3f} "
                  f"({sweep.dynamic_factor.max() / envelope_ud.max() - 1:+.1%}); largest rise at a speed {rise[i]:+.1%} at {speeds[i]:.0f} rpm "
                  f"({envelope_ud[i]:.3f} -> {sweep.dynamic_factor[i]:.3f}, {(sweep.envelope_branch if sweep.envelope_branch is not None else sweep.branch)[i]} branch)")
            summary.append((name, ratio, t_total, len(sweep.others), envelope_ud.max(), sweep.dynamic_factor.max(), rise[i], speeds[i]))
            if rows:
                print(f"  {'#':>2} {'speeds rpm':>13} {'n':>3} {'per':>3} {'peak DF':>8} {'at rpm':>6} {'back':>4} {'x max':>7} {'at rpm':>6} "
                      f"{'x min':>7} {'rise':>8} {'at rpm':>6} {'resolve':>7}")
            for b, row in enumerate(rows):
                print(f"  {b:>2} {row['low']:6.0f}-{row['high']:<6.0f} {row['speeds']:>3} {row['periodic']:>3} {row['peak_df']:8.3f} "
                      f"{row['peak_rpm']:6.0f} {row['back_side']:>4} {row['x_max']:7.1f} {row['x_max_rpm']:6.0f} {row['x_min']:7.1f} "
                      f"{row['rise']:+8.1%} {row['rise_rpm']:6.0f} {row['resolved']:7.0e}")
                if not args.no_reference:
                    for check in reference_checks(system, sweep.others[b], row["peak_index"], args.on_periods, args.perturbed_periods):
                        checks.append((name, ratio, b, check))
                        print(f"       reference at {check['where']:6s} {check['rpm']:6.0f} rpm (DF {check['df']:.3f}): on the orbit "
                              f"{check['on']:.1e}; x+2 %: {check['first+1']:.1e} -> {check['last+1']:.1e} (DF {check['ref+1']:.3f}, "
                              f"gearlib {check['gearlib+1']:.3f}); x-2 %: {check['first-1']:.1e} -> {check['last-1']:.1e} "
                              f"(DF {check['ref-1']:.3f}, gearlib {check['gearlib-1']:.3f}) ({check['seconds']:.0f} s)", flush=True)
    print()
    print("Summary")
    print(f"  {'preset':20s} {'zeta':>5} {'sweep s':>7} {'seeded':>6} {'DF up/down':>10} {'DF all':>8} {'largest rise':>12} {'at rpm':>6}")
    for name, ratio, t_total, count, before, after, rise, rpm in summary:
        print(f"  {name:20s} {ratio:5.2f} {t_total:7.2f} {count:6d} {before:10.3f} {after:8.3f} {rise:+12.1%} {rpm:6.0f}")
    if checks:
        worst_on = max(check["on"] for *_, check in checks)
        worst_back = max(max(check["last+1"], check["last-1"]) for *_, check in checks)
        print(f"  reference on {len(checks)} speeds: largest DF difference on the orbit {worst_on:.1e} ({args.on_periods} periods), "
              f"after the +-{PERTURBATION:.0%} perturbation {worst_back:.1e} ({args.perturbed_periods} periods)")
        returned = sum(check[f"last{sign:+d}"] < 1e-3 for *_, check in checks for sign in (1, -1))
        apart = max(abs(check[f"ref{sign:+d}"] / check[f"gearlib{sign:+d}"] - 1) for *_, check in checks for sign in (1, -1))
        print(f"  perturbed runs back within 1e-3 of the orbit's DF: {returned} of {2 * len(checks)}; largest difference between "
              f"the reference's last-period DF and the DF of the orbit gearlib reaches from the same start: {apart:.1e}")


if __name__ == "__main__":
    main()
