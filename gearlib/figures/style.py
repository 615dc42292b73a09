"""Shared style of the figures: fonts, colours, units of the axis labels, and small drawing helpers.

What more than one chapter's figures use lives here; each chapter's
figures are in their own module of :mod:`gearlib.figures`.
"""

from __future__ import annotations

import numpy as np

from ..geometry import INCH

__all__ = ["FONT_SMALL", "LBF", "LBF_PER_IN", "MICROINCH", "ZONE_COLORS", "mark_points", "PointMarks", "legend_rows", "show_legend_entries",
           "autoscale_as_drawn"]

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


def legend_rows(legend) -> list:
    """The boxes of a legend's entries (each holds one handle and its text), in the order of ``legend.get_texts()``.

    Found through the public :meth:`~matplotlib.offsetbox.OffsetBox.get_children`:
    the row of a text is the box whose children include the text's box.
    """
    from matplotlib.offsetbox import OffsetBox

    parents = {}

    def walk(box):
        for child in box.get_children():
            parents[id(child)] = box
            if isinstance(child, OffsetBox):
                walk(child)

    for child in legend.get_children():
        if isinstance(child, OffsetBox):
            walk(child)
    return [parents[id(parents[id(text)])] for text in legend.get_texts()]


def show_legend_entries(legend, shown, labels=None, colors=None) -> None:
    """Show or hide each entry of a legend built once with room for every entry a drawing may need.

    A hidden entry takes no room (matplotlib's packers lay out visible boxes
    only), and a column left with no entry shown is hidden too, so the
    legend looks as one built with the shown entries only, as long as each
    column holds one entry (``ncols`` at least the entries) or one column
    holds all of them.

    Parameters
    ----------
    legend : matplotlib.legend.Legend
        The legend.
    shown : sequence of bool
        For each entry (in the order of ``legend.get_texts()``), whether it shows.
    labels : sequence of str or None, optional
        New texts of the entries (None: unchanged), as many as ``shown``.
    colors : sequence of color or None, optional
        New colours of the entries' line handles (None: unchanged).
    """
    rows, texts, handles = legend_rows(legend), legend.get_texts(), legend.legend_handles
    columns = {}
    for k, (row, visible) in enumerate(zip(rows, shown)):
        row.set_visible(bool(visible))
        handles[k].set_visible(bool(visible))
        if labels is not None and labels[k] is not None:
            texts[k].set_text(labels[k])
        if colors is not None and colors[k] is not None:
            handles[k].set_color(colors[k])
    for row in rows:
        parent = _parent_box(legend, row)
        columns[id(parent)] = parent
    for column in columns.values():
        column.set_visible(any(child.get_visible() for child in column.get_children()))


def _parent_box(legend, box):
    """The offset box of ``legend`` whose children include ``box``."""
    from matplotlib.offsetbox import OffsetBox

    pending = [c for c in legend.get_children() if isinstance(c, OffsetBox)]
    while pending:
        parent = pending.pop()
        children = parent.get_children()
        if any(child is box for child in children):
            return parent
        pending += [c for c in children if isinstance(c, OffsetBox)]
    raise ValueError("box is not in the legend")


def autoscale_as_drawn(ax, vertical_lines=(), horizontal_lines=(), spans=(), spans_after_curves: bool = False) -> None:
    """Set the limits of ``ax`` (and of the axes sharing them) as autoscaling set them when the drawing was made.

    matplotlib's autoscaling takes every visible curve and span of the
    axes, but a vertical (horizontal) line added by ``axvline``
    (``axhline``) within the view does not widen it: the view holds the
    curves, and the marks only where they lie outside it.  The extent of a
    span (``axvspan``) passes through the view's transform, so to the last
    bit it depends on the view it was measured with: that of a new axes
    (0 to 1), or, where the drawing asked for the view before adding the
    spans (``spans_after_curves``: an ``axhline`` does), that of the curves.
    An update that moves artists calls this to find the limits a new
    drawing of the same data has.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes; their autoscaling is turned on (a static player's frames
        fix the limits).
    vertical_lines, horizontal_lines : iterable of matplotlib.lines.Line2D
        The marks drawn by ``axvline`` and ``axhline``.
    spans : iterable of matplotlib.patches.Patch
        The spans drawn by ``axvspan`` (or ``axhspan``).
    spans_after_curves : bool
        Whether the spans were added once the view held the curves.
    """
    vertical, horizontal, spans = list(vertical_lines), list(horizontal_lines), list(spans)
    marks = [artist for artist in vertical + horizontal + spans if artist.get_visible()]
    for artist in marks:
        artist.set_visible(False)
    ax.set_autoscale_on(True)
    if spans_after_curves:
        ax.relim(visible_only=True)
        ax.autoscale_view()
    else:
        ax.set_xlim(0.0, 1.0)  # a new axes' view
        ax.set_ylim(0.0, 1.0)
        ax.set_autoscale_on(True)
    for artist in marks:
        if artist in spans:
            artist.set_visible(True)
    ax.relim(visible_only=True)
    ax.autoscale_view(scaley=not spans_after_curves)
    for artist in marks:
        artist.set_visible(True)
    (x0, x1), (y0, y1) = ax.get_xbound(), ax.get_ybound()
    wider_x = any(not x0 <= at <= x1 for line in vertical if line.get_visible() for at in line.get_xdata())
    wider_y = any(not y0 <= at <= y1 for line in horizontal if line.get_visible() for at in line.get_ydata())
    if wider_x or wider_y:
        ax.relim(visible_only=True)
        ax.autoscale_view(scalex=wider_x, scaley=wider_y)
