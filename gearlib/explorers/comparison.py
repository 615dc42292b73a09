"""The comparison chapter's explorer (report §III.4, Figure III.12)."""

from __future__ import annotations

import dataclasses
import warnings

import ipywidgets as w
import matplotlib.pyplot as plt
import numpy as np

from .. import figures
from .base import SweepingExplorer, make_slider, speed_range_slider, two_columns

__all__ = ["ComparisonExplorer", "comparison_explorer"]


class ComparisonExplorer(SweepingExplorer):
    """Live comparison with the empirical and standard factors (report §III.4, Figure III.12).

    Controls: ``speeds`` (a range [rpm]), ``load`` [lbf], ``agma_quality``
    (AGMA Q_v) and ``iso_grade`` (ISO 1328 grade).  A 100-speed sweep of the
    case and the five formulas are redrawn; the accuracy grades change the
    formulas only, so moving them solves nothing (the sweep is remembered,
    see :class:`~gearlib.explorers.SweepingExplorer`).  :attr:`sweep` and :attr:`ratings` hold
    the last results.
    """

    name = "comparison"
    draws_in_place = True  # the curves are made at the first drawing and updated after (issue 26)

    def __init__(self, case=None, points: int = 100):
        from ..case import load_case

        self.case = case or load_case("nasa-baseline")
        self._init_sweeps(points)
        self.controls = {
            "speeds": speed_range_slider((500.0, 16000.0)),
            "load": make_slider(w.FloatSlider, "load [lbf]", round(self.case.transmitted_load / 4.4482216152605, 1), 100.0, 5000.0, 100.0),
            "agma_quality": make_slider(w.IntSlider, "AGMA Qv", int(self.case.accuracy.get("agma_quality", 11)), 5, 11, 1),
            "iso_grade": make_slider(w.IntSlider, "ISO 1328 grade", int(self.case.accuracy.get("iso_grade", 5)), 2, 10, 1),
        }
        self._drawing = None  # the ComparisonDrawing, made at the first drawing
        figure = plt.figure(figsize=(9.5, 5.2))
        grid = figure.add_gridspec(1, 1, left=0.08, right=0.98, bottom=0.11, top=0.96)
        self.axes = {"comparison": figure.add_subplot(grid[0])}
        self._finish(figure, lambda e: [two_columns(e, ("speeds", "load"), ("agma_quality", "iso_grade"), [e.readout])])

    @property
    def sweep(self):
        """The simulation drawn last, or None."""
        return None if self.result is None else self.result[0]

    @property
    def ratings(self):
        """The formulas' results drawn last, or None."""
        return None if self.result is None else self.result[1]

    def compute(self, v: dict):
        self.solver_calls = []
        speeds = self._speeds(v)
        case = dataclasses.replace(
            self.case,
            transmitted_load=v["load"] * 4.4482216152605,
            accuracy=self.case.accuracy | {"agma_quality": v["agma_quality"], "iso_grade": int(v["iso_grade"])},
        )
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            # The system does not depend on the accuracy grades (they enter the formulas only).
            sweep, rest = self._staged_sweep(("load", v["load"]), case.gear_system, speeds, "")
            ratings = case.ratings(speeds)
        return sweep, ratings, list(self.solver_calls), rest

    def refine(self, values: dict, result):
        """The two-way sweep (its envelope is what the formulas are compared with), from the branch swept up drawn first."""
        sweep, ratings, _, rest = result
        if rest is None:
            return None
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            sweep = rest()
        return sweep, ratings, list(self.solver_calls), None

    def draw(self, result) -> str:
        sweep, ratings, calls, rest = result
        if self._drawing is None or not self.draws_in_place:  # (on panels just cleared)
            self._drawing = figures.draw_comparison(self.axes["comparison"], sweep, ratings)
        else:
            self._drawing.update(sweep, ratings)
        # the peak of the solutions the gears settle on (a solution flagged not stable is not read out, issue 27)
        factor = np.where(sweep.attracting, sweep.dynamic_factor, -np.inf)
        k = int(np.argmax(factor))
        rows = [("gearlib peak", f"DF {sweep.dynamic_factor[k]:.2f} at {sweep.speed_rpm[k]:.0f} rpm" if np.isfinite(factor[k]) else "none stable")]
        rows += [(label.split(" (")[0].split(",")[0], f"{ratio[k]:.2f} there") for label, ratio in figures.rating_curves(ratings).items()]
        # one row in every state, so that the readout keeps its height when the refinement comes
        rows.append(("branch swept down", "<i>sweeping&hellip;</i>" if rest is not None else "included"))
        rows.append(self._solver_row(calls))
        body = "".join(f"<tr><td>{a}</td><td style='text-align:right'>{b}</td></tr>" for a, b in rows)
        return f"<table class='gearlib-readout'>{body}</table>"


def comparison_explorer(case=None, points: int = 100) -> ComparisonExplorer:
    """Build the comparison chapter's explorer (see :class:`ComparisonExplorer`)."""
    return ComparisonExplorer(case, points)
