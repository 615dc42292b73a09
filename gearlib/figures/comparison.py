"""Figures of the comparison chapter (report §III.4): Figure III.12."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from .in_place import LegendInPlace, refit_limits, set_curve
from .style import FONT_SMALL

__all__ = ["rating_curves", "RATING_STYLES", "ComparisonDrawing", "draw_comparison", "figure_comparison"]

def rating_curves(ratings: dict) -> dict:
    """``{label: load_ratio}`` of :func:`gearlib.ratings.pair_ratings` for plotting."""
    labels = {
        "agma_ross": "AGMA 1927 (Ross, Eq. III.17), as 1/Kv",
        "agma_wellauer": "AGMA precision 1959 (Wellauer, Eq. III.18), as 1/Kv",
        "buckingham": "Buckingham (Eqs. III.19-III.23), Wd/W",
        "agma_2001": "ANSI/AGMA 2001-D04 Kv",
        "iso_6336": "ISO 6336-1 Method B Kv",
    }
    return {labels[k]: np.asarray(v["load_ratio"], dtype=float) for k, v in ratings.items()}


RATING_STYLES = ("--", "-.", ":", (0, (5, 2)), (0, (3, 1, 1, 1)))
"""Line styles of the formulas' curves, in the order of :func:`rating_curves` (repeated beyond five)."""


class ComparisonDrawing:
    """The curves of :func:`draw_comparison`, built once and updated in place.

    Drawn in this order: gearlib's dynamic factor (black; the envelope of
    a two-way sweep), its branch swept up (dotted grey, hidden for a
    one-direction sweep), one curve per formula (the colour cycle's next
    colours, :data:`RATING_STYLES`) and the digitized curves' markers.  A
    formula or digitized curve beyond those of the first drawing gets its
    curve when first needed; curves no longer needed are hidden.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target panel.
    ratings, digitized : int
        Formulas and digitized curves to make curves for at once.
    legend : dict or None
        Options of the panel's legend (:meth:`matplotlib.axes.Axes.legend`); default upper left,
        inside the panel (the explorer's).  :func:`figure_comparison` puts it below the panel,
        where it cannot cover the simulation's peak.

    Attributes
    ----------
    simulation, swept_up : matplotlib.lines.Line2D
        gearlib's curve and its branch swept up.
    rating_lines, digitized_lines : list of matplotlib.lines.Line2D
        The formulas' curves and the digitized markers.
    legend : LegendInPlace
        The panel's legend.
    """

    def __init__(self, ax, ratings: int, digitized: int = 0, legend: dict | None = None):
        self.ax = ax
        self.simulation = ax.plot([], [], color="k", lw=2.2)[0]
        self.swept_up = ax.plot([], [], color="0.45", lw=1.0, ls=":")[0]
        self.rating_lines, self.digitized_lines = [], []
        for k in range(ratings):
            self._rating_line(k)
        for k in range(digitized):
            self._digitized_line(k)
        self.legend = LegendInPlace(ax, **({"fontsize": FONT_SMALL, "loc": "upper left"} | (legend or {})))

    def _rating_line(self, k: int):
        while len(self.rating_lines) <= k:
            self.rating_lines.append(self.ax.plot([], [], lw=1.6, ls=RATING_STYLES[len(self.rating_lines) % len(RATING_STYLES)])[0])
        return self.rating_lines[k]

    def _digitized_line(self, k: int):
        while len(self.digitized_lines) <= k:
            self.digitized_lines.append(self.ax.plot([], [], "o", ms=4)[0])
        return self.digitized_lines[k]

    def update(self, sweep, ratings: dict, digitized=()) -> "ComparisonDrawing":
        """Draw ``sweep``, ``ratings`` and ``digitized`` (see :func:`draw_comparison`) instead of those drawn before; returns the drawing."""
        two_way = sweep.direction == "both"
        set_curve(self.simulation, sweep.speed_rpm, sweep.dynamic_factor,
                  "gearlib simulation, envelope of every stable solution" if two_way else "gearlib simulation (this model)")
        if two_way:
            set_curve(self.swept_up, sweep.up.speed_rpm, sweep.up.dynamic_factor, "gearlib, swept up only")
        else:
            set_curve(self.swept_up, [], [])
        curves = rating_curves(ratings)
        for k, (label, ratio) in enumerate(curves.items()):
            set_curve(self._rating_line(k), sweep.speed_rpm, ratio, label)
        for line in self.rating_lines[len(curves):]:
            set_curve(line, [], [])
        for k, curve in enumerate(digitized):
            set_curve(self._digitized_line(k), curve.data["speed_rpm"], curve.data["dynamic_factor"],
                      f"{curve.name} (digitized: {curve.source[:40]})")
        for line in self.digitized_lines[len(digitized):]:
            set_curve(line, [], [])
        ax = self.ax
        ax.set_xlabel("pinion speed [rpm]")
        ax.set_ylabel("dynamic load / static load")
        refit_limits(ax)
        ax.set_ylim(0.8, max(4.0, float(np.nanmax(sweep.dynamic_factor)) * 1.1))
        self.legend.update()
        return self


def draw_comparison(ax, sweep, ratings: dict, digitized=(), legend: dict | None = None) -> ComparisonDrawing:
    """Draw Figure III.12: gearlib's dynamic factor against the formulas, on one axis.

    Every curve is the dynamic load over the static load: factors that
    divide the load (AGMA 1927, 1959) are drawn as their reciprocals.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target axes.
    sweep : gearlib.study.SweepResult
        gearlib's simulation.
    ratings : dict
        :func:`gearlib.ratings.pair_ratings` at the sweep's speeds.
    digitized : sequence of gearlib.datasets.DigitizedCurve
        Digitized data, drawn as markers with their source in the legend.
    legend : dict or None
        Options of the legend (:class:`ComparisonDrawing`); default upper left, inside the panel.

    Returns
    -------
    ComparisonDrawing
        The curves, to be updated with another sweep and ratings (:meth:`~ComparisonDrawing.update`).
    """
    digitized = tuple(digitized)
    return ComparisonDrawing(ax, len(ratings), len(digitized), legend).update(sweep, ratings, digitized)


def figure_comparison(sweep, ratings: dict, digitized=()) -> Figure:
    """Figure III.12 (reproduced): simulation, empirical formulas and today's standards.

    The legend is below the panel, in two columns: inside, upper left, it covered the simulation's
    peak (near 4700 rpm, a dynamic factor near 6, on the report's system; issue 27).
    """
    fig, ax = plt.subplots(figsize=(8.5, 6.2), layout="constrained")
    draw_comparison(ax, sweep, ratings, digitized,
                    legend={"loc": "upper center", "bbox_to_anchor": (0.5, -0.12), "ncol": 2, "frameon": False})
    fig.suptitle("Figure III.12 (reproduced): simulation, empirical formulas and today's standards", fontsize=10)
    return fig
