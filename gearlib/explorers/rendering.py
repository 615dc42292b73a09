"""Drawing an explorer's figure fast and showing it: the Agg canvas, the PNG encoder, clearing panels
that keep their ticks, and the static players of the book.

These are the seams under :class:`gearlib.explorers.Explorer`'s redraw
(issue 13): one Agg draw in which each axis places its ticks once, an
unfiltered PNG at a low zlib level, and the image set as the Output
widget's state.
"""

from __future__ import annotations

import base64
import struct
import zlib
from contextlib import contextmanager
from dataclasses import dataclass

import ipywidgets as w
import numpy as np

__all__ = [
    "show_figure", "LIVE_PNG_COMPRESSION", "clear_keeping_ticks", "measured_once", "agg_canvas", "encode_png",
    "StaticPlayer"
]


def show_figure(output: w.Output, png: bytes) -> None:
    """Show the PNG ``png`` in ``output`` (a static image the book keeps); nothing in plain Python.

    The output's ``outputs`` are set: a widget state update, which is safe
    from any thread (a redraw started by the browser runs in a worker
    thread, see :meth:`~gearlib.explorers.Explorer.request_update`) and which the book's
    execution records in the page's widget state.

    Never ``with output: display(...)``.  During the book's execution
    nbclient then captures the display into its own copy of the Output
    widget and sends the widget's new state back to the kernel on the shell
    channel, from inside its IOPub handler, while it waits for the cell's
    ``execute_reply`` on that same socket.  That send can consume the
    socket's edge-triggered wake-up, so the reply that already arrived is
    read only when the wait times out: on a busy machine the explorer cells
    took the whole cell timeout (120 s) about half the time.
    """
    from IPython import get_ipython

    if get_ipython() is None:  # plain Python (tests): nothing to render into
        return
    data = {"image/png": base64.b64encode(png).decode("ascii"), "text/plain": "<explorer figure>"}
    output.outputs = ({"output_type": "display_data", "data": data, "metadata": {}},)


LIVE_PNG_COMPRESSION = 1
"""zlib level of the explorers' live PNGs (0-9; the static players keep matplotlib's default). [-]"""


def clear_keeping_ticks(ax) -> None:
    """``ax.clear()``, but the axes keep their tick objects for the next drawing.

    ``Axes.clear`` resets the scale, locators, formatters, limits, title and
    artists, and also throws away every tick (two tick lines, a grid line and
    two labels each) and builds one anew, and the next draw builds the rest:
    together a quarter of an explorer's redraw.  Here the axes' own
    ``Axis.reset_ticks`` is skipped during the clear, which then gives the
    kept ticks the new clip patch; the draw sets their positions and labels
    afresh.  An explorer draws its panels with the same code each time, so
    the tick styles it sets (``tick_params``, ``grid``) are set again on the
    kept ticks; a test checks that the image equals a new explorer's.
    """
    axes = (ax.xaxis, ax.yaxis)
    for axis in axes:
        axis.reset_ticks = _keep_ticks
    try:
        ax.clear()
    finally:
        for axis in axes:
            del axis.reset_ticks


def _keep_ticks() -> None:
    """Stands in for ``Axis.reset_ticks`` during :func:`clear_keeping_ticks`."""


@contextmanager
def measured_once(figure):
    """While drawing ``figure``: each axis places its ticks once, each legend measures its entries once.

    Matplotlib's ``Axis.draw`` places the ticks (``Axis._update_ticks``:
    the locator, the formatter, each tick's position and text) and measures
    the tick labels (``Axis._get_ticklabel_bboxes``); then placing the axis
    label does both again, and the spine beside it places the ticks a third
    time.  A legend's boxes (rows of a handle and a text, in columns) each
    measure their children again at each level of the nesting, to size
    themselves, to place the legend and to draw.  Nothing moves or changes
    size between these calls within one draw, so inside the context each
    axis and legend box keeps the first answer of each of these methods:
    together the repeats were a third of a figure's drawing.  Outside it the
    objects are as matplotlib made them (the methods are the class's again).
    """
    remembered = [(axis, name) for ax in figure.axes for axis in (ax.xaxis, ax.yaxis)
                  for name in ("_update_ticks", "_get_ticklabel_bboxes")]
    remembered += [(box, name) for box in _legend_boxes(figure) for name in ("get_bbox", "_get_bbox_and_child_offsets")]
    # These are matplotlib's private methods (as of 3.10): a version without one draws as usual, only slower.
    remembered = [(owner, name) for owner, name in remembered if callable(getattr(owner, name, None))]
    for owner, name in remembered:
        setattr(owner, name, _remembered(getattr(owner, name)))
    try:
        yield
    finally:
        for owner, name in remembered:
            delattr(owner, name)


def _legend_boxes(figure) -> list:
    """Every offset box (packers, handle areas, texts) of the legends of ``figure`` and of its axes."""
    from matplotlib.offsetbox import OffsetBox

    legends = [ax.get_legend() for ax in figure.axes] + list(figure.legends)
    boxes, stack = [], [getattr(legend, "_legend_box", None) for legend in legends if legend is not None]
    stack = [box for box in stack if box is not None]
    while stack:
        box = stack.pop()
        boxes.append(box)
        stack += [child for child in box.get_children() if isinstance(child, OffsetBox)]
    return boxes


def _remembered(method):
    """``method``, answering each set of arguments (the same objects) with its first answer."""
    answers = {}

    def remembered(*args):
        key = tuple(map(id, args))
        if key not in answers:
            answers[key] = method(*args)
        return answers[key]

    return remembered


def agg_canvas(figure):
    """The figure's Agg canvas, given to it first where it has another (an interactive backend's)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if not isinstance(figure.canvas, FigureCanvasAgg):
        FigureCanvasAgg(figure)
    return figure.canvas


def _png_chunk(kind: bytes, data: bytes) -> bytes:
    """One PNG chunk: length, type, data and CRC."""
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def encode_png(rgba: np.ndarray, level: int = 1) -> bytes:
    """A PNG of an RGBA image, its rows unfiltered and deflated at zlib ``level``.

    Parameters
    ----------
    rgba : numpy.ndarray
        Pixels, shape ``(height, width, 4)``, dtype uint8.
    level : int
        zlib compression level, 0-9. [-]

    Returns
    -------
    bytes
        The PNG file (8-bit RGBA, no metadata).  For a figure this is about
        twice as fast as Pillow's encoder at level 1 (which tries five row
        filters) and makes a file of about the same size.
    """
    height, width, _ = rgba.shape
    rows = np.empty((height, 1 + 4 * width), dtype=np.uint8)
    rows[:, 0] = 0  # filter type None for each row
    rows[:, 1:] = rgba.reshape(height, -1)
    header = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)  # 8-bit RGBA, deflate, no interlace
    return (b"\x89PNG\r\n\x1a\n" + _png_chunk(b"IHDR", header)
            + _png_chunk(b"IDAT", zlib.compress(rows.tobytes(), level)) + _png_chunk(b"IEND", b""))


@dataclass(frozen=True)
class StaticPlayer:
    """Frames of an explorer over one control, playable in a static page.

    Made by :meth:`~gearlib.explorers.Explorer.static_player`.  Jupyter and the book show
    :attr:`html`, matplotlib's animation player with the frames embedded.

    Attributes
    ----------
    html : str
        The player: markup, matplotlib's player script and the frames.
    control : str
        The control varied.
    values : tuple of float
        Its value in each frame.
    messages : tuple of str
        For each frame, the explorer's message (empty when it drew a result).
    """

    html: str
    control: str
    values: tuple
    messages: tuple

    def _repr_html_(self) -> str:
        return self.html
