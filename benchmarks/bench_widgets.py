"""Benchmark: how long each chapter explorer takes to redraw when a control moves.

Builds every explorer of :mod:`gearlib.explorers` as its chapter notebook
does (the report's gears, the nasa-baseline case, the default number of
speeds), with no kernel and matplotlib's Agg backend, and moves each control
programmatically: each slider to a few values across its range (its
minimum, middle and maximum, then back to its default), each dropdown and
toggle to each of its options (then back), after the explorer's first
figure was rendered as a kernel renders it when the explorer is built.
Setting ``control.value`` fires the explorer's observer at once, as a
kernel does for a change from the browser.  A choice that changes another slider's range (the study's
parameter, the geometry's pitch system) also steps that slider under each
of its options.

One redraw is timed from setting the value to the figure's PNG, made as the
explorer makes it in a kernel (``Explorer.render_png``; for an explorer
without one, as Jupyter's inline display renders a figure, with
``bbox_inches="tight"``): that is what a user waits for.  An explorer that
draws a quick answer first and refines it (``Explorer.refine``: the dynamics
explorer's search for coexisting solutions) is timed to its first picture,
rendered where the kernel publishes it, before the refinement starts; a
second line gives the time to the refined picture.  The parts are
printed too: ``compute`` (the explorer's model calls), ``draw`` (its
matplotlib artists and readout) and ``render`` (the PNG).  The row of each
explorer gives the median and the worst redraw, with the control and value
of the worst; for the explorers that solve speed sweeps, a second line says
how many redraws solved how many sweeps and what one took.  Redraws over the
limit are listed with the sweeps they solved (system, grid, seconds).  The
machine's load average is printed first and last, since a busy machine makes
every number larger.

Run:  .venv/bin/python benchmarks/bench_widgets.py [--check] [--limit 0.3] [--only study comparison]

With ``--check`` the script exits with status 1 when any redraw takes
longer than ``--limit`` seconds (the target of issue 13 on an idle machine).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from dataclasses import dataclass

import matplotlib

matplotlib.use("Agg")

import ipywidgets as w  # noqa: E402
from IPython.core.pylabtools import print_figure  # noqa: E402

from gearlib import explorers  # noqa: E402

LIMIT_SECONDS = 0.3

# As the chapter notebooks build them (their default points and cases).
BUILDERS = {
    "geometry": explorers.geometry_explorer,
    "stiffness": explorers.stiffness_explorer,
    "lubrication": explorers.lubrication_explorer,
    "dynamics": explorers.dynamics_explorer,
    "study": explorers.study_explorer,
    "comparison": explorers.comparison_explorer,
    "quiet_gears": explorers.quiet_gears_explorer,
}


@dataclass(frozen=True)
class Redraw:
    """One timed redraw of one explorer.

    Attributes
    ----------
    control : str
        The control moved, with the choice it was moved under, if any.
    value : object
        Its new value.
    total : float
        From setting the value to the rendered PNG (the first one, for an
        explorer that refines its answer). [s]
    compute, draw, render : float
        The explorer's model calls, its artists and readout, and the PNG. [s]
    solver : tuple
        The speed sweeps the redraw solved (:class:`gearlib.explorers.SolverCall`;
        empty for the explorers that solve none, or found them all in their memo).
    """

    control: str
    value: object
    total: float
    compute: float
    draw: float
    render: float
    solver: tuple = ()
    complete: float | None = None
    """From setting the value to the refined picture; None for an explorer that does not refine. [s]"""


def is_choice(control) -> bool:
    """True for a dropdown or a toggle (a control with options, not a range)."""
    return isinstance(control, (w.Dropdown, w.ToggleButtons, w.RadioButtons, w.Select))


def slider_values(control) -> list:
    """A slider's minimum, middle and maximum, then its current value (each a redraw from the one before). [slider units]"""
    default = control.value
    if isinstance(control, (w.FloatRangeSlider, w.IntRangeSlider)):
        lo, hi = control.min, control.max
        third = (hi - lo) / 3
        candidates = [(lo, lo + third), (lo + third, hi - third), (hi - third, hi), (lo, hi)]
    elif isinstance(control, w.FloatLogSlider):
        lo, hi = control.base**control.min, control.base**control.max
        candidates = [lo, (lo * hi) ** 0.5, hi]
    else:
        lo, hi = control.min, control.max
        mid = lo + (hi - lo) / 2
        candidates = [lo, round(mid) if isinstance(control, w.IntSlider) else mid, hi]
    steps = [v for v in candidates if v != default]
    return steps + [default]


def choice_values(control) -> list:
    """Each option other than the current one, then the current one again."""
    default = control.value
    return [o for o in explorers.option_values(control) if o != default] + [default]


class Timer:
    """Wraps an explorer's ``compute`` and ``draw`` to add up the seconds spent in each. [s]

    For an explorer that refines its answer, ``refine`` is wrapped too: it
    first renders the PNG of the quick answer (as the kernel publishes it)
    and notes when that was ready (``first_picture``).
    """

    def __init__(self, explorer):
        self.seconds = {"compute": 0.0, "draw": 0.0}
        for name in self.seconds:
            setattr(explorer, name, self._timed(name, getattr(explorer, name)))
        self.refines = type(explorer).refine is not explorers.Explorer.refine
        self.first_picture = None
        if self.refines:
            refine = explorer.refine

            def refine_after_the_first_picture(*args, **kwargs):
                render_png(explorer)
                self.first_picture = time.perf_counter()
                return refine(*args, **kwargs)

            explorer.refine = refine_after_the_first_picture

    def _timed(self, name, method):
        def timed(*args, **kwargs):
            start = time.perf_counter()
            try:
                return method(*args, **kwargs)
            finally:
                self.seconds[name] += time.perf_counter() - start

        return timed

    def reset(self) -> None:
        for name in self.seconds:
            self.seconds[name] = 0.0
        self.first_picture = None


def move(explorer, timer, name: str, value, label: str) -> Redraw | None:
    """Set one control and render the figure; the redraw, or None when nothing redrew."""
    before = explorer.redraws
    timer.reset()
    start = time.perf_counter()
    explorer.controls[name].value = value
    observed = time.perf_counter()
    if explorer.redraws == before:
        return None
    render_png(explorer)
    end = time.perf_counter()
    s = timer.seconds
    solver = tuple(getattr(explorer, "solver_calls", ()))
    if timer.first_picture is None:  # no refinement (or none ran): the one picture
        return Redraw(label, value, end - start, s["compute"], s["draw"], end - observed, solver)
    return Redraw(label, value, timer.first_picture - start, s["compute"], s["draw"], end - observed, solver, end - start)


def render_png(explorer) -> bytes:
    """The PNG a kernel makes for the explorer's figure: its own ``render_png``, else Jupyter's inline display's."""
    if hasattr(explorer, "render_png"):
        return explorer.render_png()
    return print_figure(explorer.figure, "png", bbox_inches="tight")  # what display(figure) does


def ranges(explorer) -> dict:
    """The (min, max, step) of every slider, to see which ones a choice changes."""
    return {k: (c.min, c.max, getattr(c, "step", None)) for k, c in explorer.controls.items() if not is_choice(c)}


def drive(explorer) -> list[Redraw]:
    """Move every control of ``explorer`` through its values (see the module docstring).

    The explorer's first figure is rendered first, as a kernel renders it
    when the explorer is built (``Explorer._publish``): a user moves a
    control of an explorer already on the screen.
    """
    render_png(explorer)
    timer = Timer(explorer)
    redraws = []

    def step(name, values, label=None):
        for value in values:
            redraw = move(explorer, timer, name, value, label or name)
            if redraw is not None:
                redraws.append(redraw)

    controls = explorer.controls
    for name, control in controls.items():
        if not is_choice(control):
            step(name, slider_values(control))
    for name, control in controls.items():
        if not is_choice(control):
            continue
        default_ranges = ranges(explorer)
        for option in choice_values(control):
            step(name, [option])
            changed = [k for k, r in ranges(explorer).items() if r != default_ranges[k]]
            for other in changed:
                step(other, slider_values(controls[other]), f"{other} [{name}={option}]")
    return redraws


def format_value(value) -> str:
    """A control's value as the table prints it: numbers with ``:g``, a range's two ends in parentheses."""
    if isinstance(value, tuple):
        return "(" + ", ".join(f"{v:g}" for v in value) + ")"
    return f"{value:g}" if isinstance(value, float) else str(value)


def summary_row(name: str, redraws: list[Redraw]) -> str:
    """One table row: counts, median and worst redraw, the worst's control and the median parts."""
    totals = [r.total for r in redraws]
    worst = max(redraws, key=lambda r: r.total)
    parts = [statistics.median(getattr(r, p) for r in redraws) for p in ("compute", "draw", "render")]
    return (f"{name:<12s}{len(redraws):>5d}{statistics.median(totals):>9.3f}{worst.total:>9.3f}"
            f"{parts[0]:>9.3f}{parts[1]:>7.3f}{parts[2]:>8.3f}   {worst.control} = {format_value(worst.value)}")


def refined_line(redraws: list[Redraw]) -> str | None:
    """For an explorer that refines its answer: the median and worst time to the refined picture; else None."""
    refined = [r for r in redraws if r.complete is not None]
    if not refined:
        return None
    worst = max(refined, key=lambda r: r.complete)
    return (f"refined picture (the slow part: other solutions, the branch swept down): median {statistics.median(r.complete for r in refined):.3f} s, "
            f"worst {worst.complete:.3f} s ({worst.control} = {format_value(worst.value)})")


def solver_line(call) -> str:
    """One solved sweep: its label, grid and time."""
    return f"speed_sweep({call.label or 'case'}: {call.speeds} speeds, {call.first_rpm:g}-{call.last_rpm:g} rpm) {call.seconds:.3f} s"


def solver_summary(redraws: list[Redraw]) -> str | None:
    """How many redraws solved sweeps, how many sweeps each, and their median time; None if none did."""
    solving = [r for r in redraws if r.solver]
    if not solving:
        return None
    counts = sorted({len(r.solver) for r in solving})
    per_sweep = statistics.median(c.seconds for r in solving for c in r.solver)
    return (f"{len(solving)} of {len(redraws)} redraws solved sweeps ({'/'.join(map(str, counts))} each, "
            f"{solving[0].solver[0].speeds} speeds); median sweep {per_sweep:.3f} s")


def machine_line() -> str:
    """The number of cores and the load averages over 1, 5 and 15 minutes."""
    one, five, fifteen = os.getloadavg()
    return f"{os.cpu_count()} cores, load average {one:.2f} {five:.2f} {fifteen:.2f} (1, 5, 15 min)"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if any redraw exceeds --limit")
    parser.add_argument("--limit", type=float, default=LIMIT_SECONDS, help="slowest redraw allowed with --check [s]")
    parser.add_argument("--only", nargs="+", choices=sorted(BUILDERS), help="explorers to time (default: all)")
    args = parser.parse_args(argv)
    print(f"machine at the start: {machine_line()}")
    print("redraw = set the control -> the PNG the explorer shows; times in seconds (the parts are medians)")
    print(f"{'explorer':<12s}{'n':>5s}{'median':>9s}{'worst':>9s}{'compute':>9s}{'draw':>7s}{'render':>8s}   slowest control")
    slow = []
    for name in args.only or BUILDERS:
        explorer = BUILDERS[name]()
        redraws = drive(explorer)
        print(summary_row(name, redraws), flush=True)
        solver = solver_summary(redraws)
        if solver:
            print(f"{'':<12s}  solver: {solver}")
        refined = refined_line(redraws)
        if refined:
            print(f"{'':<12s}  {refined}")
        slow += [(name, r) for r in redraws if r.total > args.limit]
    print(f"machine at the end:   {machine_line()}")
    if slow:
        print(f"{len(slow)} redraw(s) over {args.limit} s:")
        for name, r in slow:
            print(f"  {name}: {r.control} = {r.value}: {r.total:.3f} s (compute {r.compute:.3f}, draw {r.draw:.3f}, render {r.render:.3f})"
                  + "".join(f"\n      {solver_line(c)}" for c in r.solver))
    return 1 if args.check and slow else 0


if __name__ == "__main__":
    sys.exit(main())
