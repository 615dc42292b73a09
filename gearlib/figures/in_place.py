"""Helpers of the drawings that update their artists in place (issue 26).

A drawing handle (:class:`~gearlib.figures.BranchesDrawing`,
:class:`~gearlib.figures.ComparisonDrawing`, ...) builds its artists once and
then only changes their data, labels, visibility and the panel's limits.
These helpers are what the handles share: a curve shown or hidden with its
legend label, several curves joined into one line, the limits fitted to the
visible curves again, and a legend updated in place.
"""

from __future__ import annotations

import numpy as np

__all__ = ["HIDDEN_LABEL", "set_curve", "joined", "refit_limits", "LegendInPlace"]

HIDDEN_LABEL = "_hidden"
"""The legend label of a curve that shows nothing (a leading underscore leaves it out of legends)."""


def set_curve(line, x, y, label: str | None = None) -> None:
    """Give ``line`` new points and legend label; with no points it is hidden and out of every legend.

    Parameters
    ----------
    line : matplotlib.lines.Line2D
        The curve to update.
    x, y : array_like
        Its new points, in the panel's data units (may hold NaN gaps).
    label : str or None
        Its legend label; None for a curve the legend leaves out.
    """
    x = np.asarray(x, dtype=float)
    shown = x.size > 0
    line.set_data(x, np.asarray(y, dtype=float))
    line.set_visible(shown)
    line.set_label(label if shown and label is not None else HIDDEN_LABEL)


def joined(curves) -> tuple[np.ndarray, np.ndarray]:
    """Several curves ``[(x, y), ...]`` as one ``(x, y)`` polyline, a NaN between two curves (empty for none).

    One line drawn this way looks as the curves drawn one by one (each
    piece starts its dash pattern afresh), except where two of them cross.
    """
    xs, ys = [], []
    for x, y in curves:
        if xs:
            xs.append([np.nan])
            ys.append([np.nan])
        xs.append(np.ravel(np.asarray(x, dtype=float)))
        ys.append(np.ravel(np.asarray(y, dtype=float)))
    if not xs:
        return np.empty(0), np.empty(0)
    return np.concatenate(xs), np.concatenate(ys)


def refit_limits(ax) -> None:
    """Autoscale ``ax`` again to its visible curves, as a fresh panel would at its next drawing.

    Needed after new data: a limit set since (by the drawing or by a static
    player's frame) turned autoscaling off, and the data limits still hold
    the old curves.  Hidden artists are left out.
    """
    ax.relim(visible_only=True)
    ax.autoscale()


class LegendInPlace:
    """A panel's legend, made at the first :meth:`update` and then updated in place.

    Its entries are the panel's labelled artists
    (:meth:`matplotlib.axes.Axes.get_legend_handles_labels`: a hidden curve's
    label, :data:`HIDDEN_LABEL`, keeps it out).  While the same artists are
    labelled, an update only gives the legend's texts their new labels; when
    an entry comes or goes the legend is made again (one artist, the panel
    stays), so that it is laid out as a fresh one.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The panel.
    **options
        Passed to :meth:`matplotlib.axes.Axes.legend` (``loc``, ``fontsize``, ``ncol``, ...).

    Attributes
    ----------
    legend : matplotlib.legend.Legend or None
        The legend shown, None before the first update.
    rebuilds : int
        Legends made (the first one included).
    """

    def __init__(self, ax, **options):
        self.ax = ax
        self.options = options
        self.legend = None
        self.rebuilds = 0
        self._handles = []

    def update(self):
        """Show the current labels; returns the legend."""
        handles, labels = self.ax.get_legend_handles_labels()
        if self.legend is None or self.ax.get_legend() is not self.legend or handles != self._handles:
            self.legend = self.ax.legend(handles, labels, **self.options)
            self._handles = handles
            self.rebuilds += 1
        else:
            for text, label in zip(self.legend.get_texts(), labels):
                if text.get_text() != label:
                    text.set_text(label)
        return self.legend
