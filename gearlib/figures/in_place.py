"""Helpers of the drawings that update their artists in place (issue 26).

A drawing handle (:class:`~gearlib.figures.BranchesDrawing`,
:class:`~gearlib.figures.ComparisonDrawing`, ...) builds its artists once and
then only changes their data, labels, visibility and the panel's limits.
These helpers are what the handles share: a curve shown or hidden with its
legend label, several curves joined into one line, the limits fitted to the
visible curves again (or set as a new drawing of the same data sets them),
and a legend updated in place: its texts, and its entries made again
(:class:`LegendInPlace`) or shown and hidden (:func:`show_legend_entries`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["HIDDEN_LABEL", "set_curve", "joined", "refit_limits", "autoscale_as_drawn", "LegendInPlace", "legend_rows",
           "show_legend_entries"]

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
