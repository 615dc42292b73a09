"""Figures of the comparison chapter (report §III.4): Figure III.12."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from .style import FONT_SMALL

__all__ = ["rating_curves", "draw_comparison", "figure_comparison"]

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


def draw_comparison(ax, sweep, ratings: dict, digitized=()):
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
    """
    two_way = sweep.direction == "both"
    ax.plot(sweep.speed_rpm, sweep.dynamic_factor, color="k", lw=2.2,
            label="gearlib simulation, envelope of every stable solution" if two_way else "gearlib simulation (this model)")
    if two_way:
        ax.plot(sweep.up.speed_rpm, sweep.up.dynamic_factor, color="0.45", lw=1.0, ls=":", label="gearlib, swept up only")
    styles = ["--", "-.", ":", (0, (5, 2)), (0, (3, 1, 1, 1))]
    for k, (label, ratio) in enumerate(rating_curves(ratings).items()):
        ax.plot(sweep.speed_rpm, ratio, lw=1.6, ls=styles[k % len(styles)], label=label)
    for curve in digitized:
        ax.plot(curve.data["speed_rpm"], curve.data["dynamic_factor"], "o", ms=4, label=f"{curve.name} (digitized: {curve.source[:40]})")
    ax.set_xlabel("pinion speed [rpm]")
    ax.set_ylabel("dynamic load / static load")
    ax.set_ylim(0.8, max(4.0, float(np.nanmax(sweep.dynamic_factor)) * 1.1))
    ax.legend(fontsize=FONT_SMALL, loc="upper left")


def figure_comparison(sweep, ratings: dict, digitized=()) -> Figure:
    """Figure III.12 (reproduced): simulation, empirical formulas and today's standards."""
    fig, ax = plt.subplots(figsize=(8.5, 5), layout="constrained")
    draw_comparison(ax, sweep, ratings, digitized)
    fig.suptitle("Figure III.12 (reproduced): simulation, empirical formulas and today's standards", fontsize=10)
    return fig
