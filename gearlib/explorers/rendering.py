"""Drawing an explorer's figure fast and showing it: the Agg canvas, the PNG encoder, and the static
players of the book.

These are the seams under :class:`gearlib.explorers.Explorer`'s redraw
(issues 13 and 26): one Agg draw of a figure whose artists were updated in
place, an unfiltered PNG at a low zlib level, and the image set as the
Output widget's state.  Only public matplotlib methods are used.
"""

from __future__ import annotations

import base64
import struct
import zlib
from dataclasses import dataclass

import ipywidgets as w
import numpy as np

__all__ = [
    "show_figure", "LIVE_PNG_COMPRESSION", "agg_canvas", "encode_png",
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
