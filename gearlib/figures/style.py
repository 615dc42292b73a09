"""Shared style of the figures: fonts, colours, units of the axis labels, and small drawing helpers.

What more than one chapter's figures use lives here; each chapter's
figures are in their own module of :mod:`gearlib.figures`.
"""

from __future__ import annotations

import numpy as np

from ..geometry import INCH

__all__ = ["FONT_SMALL", "LBF", "LBF_PER_IN", "MICROINCH", "ZONE_COLORS", "mark_points", "PointMarks"]

ZONE_COLORS = {"quadruple+": "#e7298a", "triple": "#7570b3", "double": "#d95f02", "single": "#1b9e77"}
FONT_SMALL = 9
"""Font size of legends, annotations and contour labels, the smallest text of any figure. [pt]

Tick labels are 10 pt (matplotlib's default).  Issue 15: legends of 7-8 pt
were unreadable on a projector and a phone; ``tests/test_plotting.py``
checks that no figure has smaller text."""

LBF = 4.4482216152605
"""One pound-force. [N]"""
LBF_PER_IN = LBF / INCH
"""One lbf/in in N/m."""
MICROINCH = INCH * 1e-6
"""One microinch, the report's unit of tooth deflection and relief. [m]"""


def mark_points(ax, pair) -> "PointMarks":
    """Mark the points A, B, P, C and D of the path of contact on a roll-angle axis.

    Each point gets a dashed vertical line at the pinion roll angle where
    the contact reaches it and its letter above the axes.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes whose x axis is the pinion roll angle. [deg]
    pair : gearlib.geometry.GearPair
        The pair whose points are marked.

    Returns
    -------
    PointMarks
        The lines and letters, which :meth:`PointMarks.update` moves to another pair's points.
    """
    return PointMarks(ax, pair)


class PointMarks:
    """The points A, B, P, C and D marked on a roll-angle axis (:func:`mark_points`).

    Attributes
    ----------
    lines : dict of matplotlib.lines.Line2D
        The dashed vertical line of each point, by letter.
    letters : dict of matplotlib.text.Annotation
        Its letter above the axes, by letter.
    """

    def __init__(self, ax, pair):
        rb1 = pair.pinion.base_radius
        self.lines, self.letters = {}, {}
        for key, value in pair.line_of_action_points.items():
            at = np.degrees(value / rb1)
            self.lines[key] = ax.axvline(at, color="0.7", lw=0.6, ls="--")
            self.letters[key] = ax.annotate(key, (at, 1.0), xycoords=("data", "axes fraction"), xytext=(0, 2), textcoords="offset points",
                                            ha="center", va="bottom", fontsize=9, fontweight="bold")

    def update(self, pair) -> None:
        """Move the marks to ``pair``'s points."""
        rb1 = pair.pinion.base_radius
        for key, value in pair.line_of_action_points.items():
            at = np.degrees(value / rb1)
            self.lines[key].set_xdata([at, at])
            self.letters[key].xy = (at, 1.0)
