"""ipywidgets explorers for the chapter notebooks.

Each builder returns a handle object that holds its controls, its readout
and its matplotlib figure, so tests can set a slider and read back the
figure's data or the readout text with no kernel and no browser.
The computation lives in :mod:`gearlib.geometry` and the drawing in
:mod:`gearlib.plotting`; this module only wires controls to them.

Redraws stay live (issue 13): a change from the browser is computed in a
worker thread, changes that come meanwhile are coalesced into one, a slow
explorer says that it is computing, and the explorers that solve speed
sweeps remember them (:class:`SweepingExplorer`).  Time them with
``benchmarks/bench_widgets.py``.
"""

from __future__ import annotations

import base64
import dataclasses
import gc
import html
import math
import re
import struct
import tempfile
import threading
import time
import warnings
import zlib
from collections import OrderedDict
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import ipywidgets as w
import matplotlib.pyplot as plt
import numpy as np

from . import plotting
from .geometry import INCH, GearInputError, GearPair, GeometryWarning, SpurGear, max_root_fillet_radius

PITCH_SYSTEMS = ("diametral pitch", "module")


def _show_figure(output: w.Output, png: bytes) -> None:
    """Show the PNG ``png`` in ``output`` (a static image the book keeps); nothing in plain Python.

    The output's ``outputs`` are set: a widget state update, which is safe
    from any thread (a redraw started by the browser runs in a worker
    thread, see :meth:`Explorer.request_update`) and which the book's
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


def _change_from_browser() -> bool:
    """True while the kernel handles a widget message from the browser (a control the user moved).

    Then a redraw may run in a worker thread, so that the kernel keeps
    receiving the next changes (see :meth:`Explorer.request_update`).  A
    change made by code in a cell (an ``execute_request``), in plain Python
    or in the book's execution is computed at once, so that the next line
    reads its result.
    """
    from IPython import get_ipython

    kernel = getattr(get_ipython(), "kernel", None)
    get_parent = getattr(kernel, "get_parent", None)
    if get_parent is None:
        return False
    try:
        parent = get_parent() or {}
    except Exception:  # pragma: no cover - an unusual kernel
        return False
    return parent.get("header", {}).get("msg_type") == "comm_msg"


def run_in_thread_from_browser(job) -> None:
    """The default way an explorer runs a redraw: a worker thread for a browser's change, else now.

    Parameters
    ----------
    job : callable
        Computes and draws; takes no arguments.
    """
    if _change_from_browser():
        threading.Thread(target=job, name="gearlib-explorer-redraw", daemon=True).start()
    else:
        job()


class LRU:
    """A small least-recently-used memo of computed results (sweeps, systems).

    Parameters
    ----------
    size : int
        Entries kept; the least recently used one is dropped beyond it.

    Attributes
    ----------
    hits, misses : int
        Look-ups answered from the memo, and those that computed.
    """

    def __init__(self, size: int = 12):
        self.size = size
        self.hits = self.misses = 0
        self._items = OrderedDict()

    def __len__(self) -> int:
        return len(self._items)

    def __contains__(self, key) -> bool:
        return key in self._items

    def get(self, key, make):
        """The value kept for ``key``, else ``make()``, kept for next time."""
        if key in self._items:
            self.hits += 1
            self._items.move_to_end(key)
            return self._items[key]
        self.misses += 1
        value = make()
        self._items[key] = value
        if len(self._items) > self.size:
            self._items.popitem(last=False)
        return value


def pair_from_controls(
    teeth_pinion: int,
    teeth_gear: int,
    pitch_system: str,
    pitch: float,
    pressure_angle_deg: float,
    addendum: float,
    shift_pinion: float,
    shift_gear: float,
) -> GearPair:
    """Build the gear pair the geometry explorer's controls describe.

    Parameters
    ----------
    teeth_pinion, teeth_gear : int
        Numbers of teeth. [-]
    pitch_system : str
        One of :data:`PITCH_SYSTEMS`.
    pitch : float
        Diametral pitch [1/in] or module [mm], per ``pitch_system``.
    pressure_angle_deg : float
        Pressure angle. [deg]
    addendum : float
        Addendum coefficient of both gears (dedendum = addendum + 0.25). [-]
    shift_pinion, shift_gear : float
        Profile shift coefficients. [-]

    Raises
    ------
    GearInputError
        When the combination cannot be made or cannot mesh.
    """
    module = INCH / pitch if pitch_system == PITCH_SYSTEMS[0] else pitch * 1e-3
    common = dict(
        module=module,
        pressure_angle=np.radians(pressure_angle_deg),
        addendum_coefficient=addendum,
        dedendum_coefficient=addendum + 0.25,
    )
    return GearPair(
        SpurGear(teeth_pinion, profile_shift=shift_pinion, name="pinion", **common),
        SpurGear(teeth_gear, profile_shift=shift_gear, name="gear", **common),
    )


def geometry_readout(pair: GearPair) -> str:
    """HTML table of the contact ratio, centre distance and the points A-D."""
    rows = [
        ("contact ratio", f"{pair.contact_ratio:.4f}"),
        ("centre distance", f"{pair.operating_center_distance / INCH:.4f} in ({pair.operating_center_distance * 1e3:.3f} mm)"),
        ("operating pressure angle", f"{np.degrees(pair.operating_pressure_angle):.3f} deg"),
        ("base pitch", f"{pair.base_pitch / INCH:.4f} in"),
        ("path of contact AD", f"{pair.path_of_contact / INCH:.4f} in"),
    ]
    rows += [(f"{k} (pinion roll angle)", f"{np.degrees(v):.3f} deg") for k, v in pair.roll_angles.items()]
    note = ""
    if pair.contact_ratio >= 2:
        note = ("<p><b>contact ratio &ge; 2</b>: a high contact ratio pair; B lies past C, and two or three "
                "pairs share the load (the report's single-contact zone B-C is gone).</p>")
    body = "".join(f"<tr><td>{k}</td><td style='text-align:right'>{v}</td></tr>" for k, v in rows)
    return f"<table class='gearlib-readout'>{body}</table>{note}{notes_html(pair.notes)}"


def notes_html(notes) -> str:
    """Warning notes (a pair's :attr:`~gearlib.geometry.GearPair.notes`, a model's validity notes) as readout HTML."""
    return "".join(f"<p style='color:#8a6d00;font-size:85%'>&#9888; {html.escape(n)}</p>" for n in notes)


SLIDER_STYLE = {"description_width": "145px"}
# Each column fits the book's ~690 px content column; the two wrap when narrower.
SLIDER_LAYOUT = {"width": "330px", "max_width": "100%"}


def make_slider(cls, description, value, lo, hi, step, **kw):
    """A slider that redraws when released (``continuous_update=False``)."""
    return cls(
        value=value, min=lo, max=hi, step=step, description=description, style=SLIDER_STYLE,
        layout=w.Layout(**SLIDER_LAYOUT), continuous_update=False, **kw,
    )


def speed_range_slider(value: tuple[float, float]) -> w.FloatRangeSlider:
    """The sweeping explorers' speed range [rpm], 200-25000 rpm in steps of 100, its value shown whole."""
    slider = w.FloatRangeSlider(value=value, min=200.0, max=25000.0, step=100.0, description="speeds [rpm]", readout_format=".0f",
                                style=SLIDER_STYLE, layout=w.Layout(**SLIDER_LAYOUT), continuous_update=False)
    slider.add_class(RANGE_CLASS)
    return slider


# A redraw that took longer than this shows, the next time, that it is computing. [s]
BUSY_SECONDS = 0.2
BUSY_STATUS = "<span class='gearlib-computing' style='color:#555'>&#8987; computing&hellip; (the figure shows the previous values)</span>"
BUSY_READOUT = "<p class='gearlib-computing' style='color:#555;margin:0'><i>computing&hellip;</i></p>"
# While computing, the figure is dimmed: the class goes on the output, the rule comes with the status.
BUSY_CLASS = "gearlib-busy"
BUSY_STYLE = f"<style>.{BUSY_CLASS} {{opacity: 0.45; transition: opacity 0.1s}}</style>"
# One explorer computes and draws at a time, in whichever thread: matplotlib's text and font caches
# and warnings.catch_warnings are process-wide, and two solves would only share the cores.
_COMPUTE_LOCK = threading.RLock()


class _DeferredCollection:
    """A context in which Python's cyclic garbage collector waits: a redraw is not paused by it.

    A full collection walks every object of the kernel (a quarter of a
    million with matplotlib and the dynamics loaded): 0.1-0.13 s here, and a
    redraw makes enough garbage (the artists of the cleared panels) that
    one fell in every few redraws, the slowest of them.  Inside the context
    the collector is off; it runs when the last context (of any thread)
    has ended, after the picture was shown, on the next allocations.  A
    collector that was off before stays off.
    """

    def __init__(self):
        self._lock = threading.Lock()
        self._depth = 0
        self._was_enabled = False

    def __enter__(self):
        with self._lock:
            if self._depth == 0:
                self._was_enabled = gc.isenabled()
                gc.disable()
            self._depth += 1

    def __exit__(self, *exc):
        with self._lock:
            self._depth -= 1
            if self._depth == 0 and self._was_enabled:
                gc.enable()


_COLLECTION_DEFERRED = _DeferredCollection()


LIVE_PNG_COMPRESSION = 1
"""zlib level of the explorers' live PNGs (0-9; the static players keep matplotlib's default). [-]"""

EXPLORER_CLASS = "gearlib-explorer"
RANGE_CLASS = "gearlib-range"  # the speed range sliders (speed_range_slider); book/_js/book.css styles it too
EXPLORER_STYLE = (
    "<style>"
    # a slider's value is never cut ("1000.00 - 1" for a speed range): the readout takes the width it needs
    f".{EXPLORER_CLASS} .widget-readout {{max-width: none; min-width: 4em; overflow: visible}}"
    f".{RANGE_CLASS} .widget-readout {{min-width: 7.5em}}"
    # the readout table: a gap between each name and its value
    ".gearlib-readout td + td {padding-left: 1em}"
    "</style>"
)
"""CSS every explorer carries (in JupyterLab and in the static book), in an HTML widget of its own."""


def _signed(value: float) -> str:
    """``value`` to 3 significant digits with a true minus sign (U+2212), which no reader takes for a dash."""
    return f"{value:.3g}".replace("-", "\u2212")


LIVE_RC = {"axes.titley": 1.0}
"""matplotlib settings while an explorer draws: titles at the top of their panel, not placed above the tick labels."""


def _clear_keeping_ticks(ax) -> None:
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
    """Stands in for ``Axis.reset_ticks`` during :func:`_clear_keeping_ticks`."""


@contextmanager
def _measured_once(figure):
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


def _agg_canvas(figure):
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


def _free_path(stem: str, suffix: str) -> Path:
    """``<stem>-<n>.<suffix>`` in the working directory, with the first ``n`` not taken."""
    n = 1
    while Path(f"{stem}-{n}.{suffix}").exists():
        n += 1
    return Path(f"{stem}-{n}.{suffix}")


class Explorer:
    """Base of the chapter explorers: controls, a readout, and one figure.

    Subclasses build ``self.controls`` and the figure's axes, then call
    :meth:`_finish`; they implement :meth:`compute` (controls -> result,
    raising :class:`GearInputError` or ``ValueError`` for combinations that
    cannot be made) and :meth:`draw` (result -> axes and readout HTML), and
    may implement :meth:`react` (a control that sets other controls) and
    :meth:`refine` (a slow part of the answer, drawn when it is ready).

    A moved control asks for a redraw (:meth:`request_update`).  Redraws
    never pile up: while one runs, newer values wait, and only the latest is
    computed when it finishes.  An explorer that may take longer than
    :data:`BUSY_SECONDS` (``may_be_slow``, or its last redraw did) shows
    "computing..." in its readout and above its dimmed figure meanwhile.

    Attributes
    ----------
    controls : dict of ipywidgets.Widget
        The sliders and buttons, by name.
    readout : ipywidgets.HTML
        Numbers for the current state, or the reason there is no result.
    status : ipywidgets.HTML
        Above the figure: "computing..." while a redraw runs, else empty.
    figure : matplotlib.figure.Figure
        The figure, redrawn in place.
    axes : dict of matplotlib.axes.Axes
        Its panels, by name.
    result : object or None
        What :meth:`compute` returned last; None when it could not.
    message : str
        Empty, or the reason there is no result.
    redraws : int
        Figures drawn (live, and the frames of :meth:`static_player`).
    refinements : int
        Figures drawn again with a refined result (:meth:`refine`), not
        counted in ``redraws``.
    requests : int
        Redraws asked for: control changes, and holds released.
    computations : int
        Redraws computed for those requests; fewer than ``requests`` when
        values came while one ran (only the latest of them is computed).
    busy : bool
        True while a redraw runs or waits to run.
    last_seconds : float
        Duration of the last live redraw, compute, draw and PNG. [s]
    dispatch : callable
        Runs a redraw job: :func:`run_in_thread_from_browser` by default (a
        worker thread for a change from the browser, at once otherwise);
        tests may substitute their own.
    save_buttons : ipywidgets.HBox
        "Save PNG" and "Save CSV" (:meth:`save_png`, :meth:`save_csv`), and
        the line that says where the files went.
    widget : ipywidgets.Widget
        The whole explorer, for display.
    """

    controls: dict
    axes: dict
    name = "explorer"  # for the files it saves: geometry-1.png, ...
    may_be_slow = False  # True where a redraw solves the dynamics (seconds under load)

    def _finish(self, figure, layout_rows) -> None:
        self.figure = figure
        plt.close(figure)  # shown through the Output widget only
        self.readout = w.HTML()
        self.status = w.HTML()
        self.output = w.Output()
        self.result = None
        self.message = ""
        self.redraws = self.requests = self.computations = self.refinements = 0
        self.last_seconds = 0.0
        self.dispatch = run_in_thread_from_browser
        self._held = False
        self._busy = False
        self._latest = None  # the values waiting to be computed, or None
        self._state_lock = threading.Lock()  # guards _busy and _latest
        self._show_output = True  # False while static_player draws its frames
        for control in self.controls.values():
            control.observe(self._on_change, names="value")
        if self.may_be_slow:
            # A redraw solves the dynamics: load the compiled period map now (0.5 s), not in the first
            # redraw whose teeth separate.
            from .dynamics.kernel import warm_up

            warm_up()
        self.save_buttons = self._save_buttons()
        self.widget = w.VBox([w.HTML(EXPLORER_STYLE), *layout_rows(self), self.status, self.output, self.save_buttons])
        self.widget.add_class(EXPLORER_CLASS)
        self.update()

    def _save_buttons(self) -> w.HBox:
        saved = w.HTML()

        def clicked(save, kind):
            def on_click(_button):
                try:
                    path = save()
                except OSError as exc:  # a read-only folder: say so, keep the explorer alive
                    saved.value = f"<span style='color:#b00020'>could not save the {kind}: {html.escape(str(exc))}</span>"
                else:
                    saved.value = f"saved the {kind} as <code>{html.escape(str(path))}</code>"
            return on_click

        png = w.Button(description="Save PNG", icon="image", tooltip="Save the figure as a PNG file beside the notebook")
        csv = w.Button(description="Save CSV", icon="table", tooltip="Save the figure's curves as a CSV file beside the notebook")
        png.on_click(clicked(self.save_png, "figure"))
        csv.on_click(clicked(self.save_csv, "data"))
        return w.HBox([png, csv, saved], layout=w.Layout(flex_flow="row wrap", align_items="center"))

    def save_png(self, path=None, dpi: float = 150.0):
        """Save the current figure as a PNG file and return its path.

        Parameters
        ----------
        path : str or path-like, optional
            Where to write; by default ``<name>-<n>.png`` in the working
            directory (the notebook's folder in Jupyter), with the first free
            ``n``, so that saving twice keeps both.
        dpi : float
            Resolution, higher than the live image's for print and slides. [1/in]
        """
        path = _free_path(self.name, "png") if path is None else Path(path)
        with _COMPUTE_LOCK:  # not while a redraw changes the figure
            self.figure.savefig(path, dpi=dpi)
        return path

    def save_csv(self, path=None):
        """Save the current figure's curves as a CSV file (:meth:`figure_data`) and return its path.

        Parameters
        ----------
        path : str or path-like, optional
            Where to write; by default ``<name>-<n>.csv`` in the working directory.
        """
        path = _free_path(self.name, "csv") if path is None else Path(path)
        with _COMPUTE_LOCK:
            frame = self.figure_data()
        frame.to_csv(path, index=False)
        return path

    def figure_data(self):
        """The curves of the current figure as a table, one row per point.

        Columns: ``panel`` (the panel's title, or its name), ``curve`` (the
        line's legend label, or ``line <k>``), ``x`` and ``y`` (the plotted
        values, in the axis units of the figure), ``x_label`` and ``y_label``
        (the axis labels, with their units).  What the figure shows, point for
        point: a student can plot it again or compare it with a measurement.

        Returns
        -------
        pandas.DataFrame
        """
        import pandas as pd

        rows = []
        for name, ax in self.axes.items():
            panel = ax.get_title() or name
            for k, line in enumerate(ax.get_lines()):
                x, y = (np.asarray(v, dtype=float) for v in line.get_data())
                if x.size == 0:
                    continue
                label = line.get_label()
                curve = label if label and not label.startswith("_") else f"line {k + 1}"
                rows.append(pd.DataFrame({"panel": panel, "curve": curve, "x": x, "y": y,
                                          "x_label": ax.get_xlabel(), "y_label": ax.get_ylabel()}))
        columns = ["panel", "curve", "x", "y", "x_label", "y_label"]
        return pd.concat(rows, ignore_index=True) if rows else pd.DataFrame(columns=columns)

    def compute(self, values: dict):  # pragma: no cover - abstract
        """Control values -> result; everything :meth:`draw` needs is in the result."""
        raise NotImplementedError

    refine_status = "looking further&hellip;"
    """What the status line says while :meth:`refine` runs (HTML)."""

    def refine(self, values: dict, result):
        """A fuller result than :meth:`compute`'s, or None when that one is complete (the default).

        An explorer whose answer has a slow part computes the quick part in
        :meth:`compute`, which is drawn at once, and the slow part here.  A
        live redraw then draws the refined result when it is ready, unless
        newer values wait by then (they are computed instead, and the stale
        refinement is dropped); :meth:`update`, the static players and a
        change made by code draw the refined result before they return.
        It may raise :class:`GearInputError` or ``ValueError``: the quick
        result then stays.
        """
        return None

    def draw(self, result) -> str:  # pragma: no cover - abstract
        raise NotImplementedError

    def react(self, name: str, change: dict) -> None:
        """Adjust other controls when control ``name`` changes; called before the redraw it causes.

        The default does nothing.  An explorer whose choice sets another
        slider's range (the study's parameter, the geometry's pitch system)
        overrides it; the redraw follows once, with all the controls set.
        """

    def _on_change(self, change) -> None:
        name = next(k for k, c in self.controls.items() if c is change["owner"])
        with self.hold_updates():
            self.react(name, change)

    @contextmanager
    def hold_updates(self):
        """Set several controls at once and redraw once at the end.

        Holds nest: a hold taken inside another (an observer such as the
        geometry's pitch-system toggle, set within a caller's hold) neither
        releases the outer hold nor redraws; the outermost hold asks for one
        redraw (:meth:`request_update`).
        """
        outermost = not self._held
        self._held = True
        try:
            yield self
        finally:
            if outermost:
                self._held = False
                self.request_update()

    def values(self) -> dict:
        """Current control values."""
        return {k: c.value for k, c in self.controls.items()}

    @property
    def busy(self) -> bool:
        """True while a redraw runs or waits to run."""
        return self._busy

    def update(self) -> None:
        """Recompute from the controls and redraw now, refined (never raises for bad input)."""
        values = self.values()
        self._redraw(values)
        self._refine_unless_newer(values)

    def request_update(self) -> None:
        """Ask for a redraw with the controls' current values, coalescing requests that come while busy.

        The values are read now.  When no redraw runs, one is started through
        :attr:`dispatch`.  When one runs, the values are only kept, replacing
        any kept before: when the running redraw finishes, it computes the
        latest values kept, once.  So a user who steps a slider five times
        during a long computation waits for two computations, not five.
        """
        values = self.values()
        with self._state_lock:
            self.requests += 1
            self._latest = values
            if self._busy:
                return
            self._busy = True
        self.dispatch(self._work)

    def _work(self) -> None:
        """Redraw the values kept, then any kept meanwhile, until none are left."""
        try:
            while True:
                with self._state_lock:
                    values, self._latest = self._latest, None
                    if values is None:
                        self._busy = False
                        return
                self._redraw(values)
                self._refine_unless_newer(values)
        except BaseException:
            with self._state_lock:
                self._busy, self._latest = False, None
            raise

    def _redraw(self, values: dict) -> None:
        """Compute ``values`` and draw them, showing that it computes where that may take a while.

        The garbage collector waits until the picture is shown (:class:`_DeferredCollection`).
        """
        shows_busy = self.may_be_slow or self.last_seconds > BUSY_SECONDS
        if shows_busy:
            self._show_busy(True)
        start = time.perf_counter()
        try:
            with _COMPUTE_LOCK, _COLLECTION_DEFERRED:
                self.computations += 1
                self._show(*self._attempt(values))
        finally:
            self.last_seconds = time.perf_counter() - start
            if shows_busy:
                self._show_busy(False)

    def _refined(self, values: dict, result) -> tuple:
        """``(refined result, "")``, or ``(None, reason)`` where :meth:`refine` has nothing or fails."""
        return self._guarded(self.refine, values, result)

    def _refine_unless_newer(self, values: dict) -> None:
        """Draw :meth:`refine`'s result for ``values``, unless newer values wait (before or after it)."""
        if self.result is None or type(self).refine is Explorer.refine:
            return
        with self._state_lock:
            if self._latest is not None:
                return
        self.status.value = f"<span class='gearlib-computing' style='color:#555'>&#8987; {self.refine_status}</span>"
        try:
            with _COMPUTE_LOCK:
                refined, _ = self._refined(values, self.result)
                with self._state_lock:
                    stale = self._latest is not None
                if refined is not None and not stale:
                    self.refinements += 1
                    self._show(refined, "", count=False)
        finally:
            self.status.value = ""

    def _complete(self, values: dict) -> tuple:
        """:meth:`_attempt`, refined where :meth:`refine` gives more: what a frame of a static player shows."""
        result, message = self._attempt(values)
        if result is not None:
            refined, _ = self._refined(values, result)
            result = result if refined is None else refined
        return result, message

    def _show_busy(self, busy: bool) -> None:
        """Put up (or take down) the "computing..." status, readout line and dimmed figure."""
        if busy:
            self.status.value = BUSY_STATUS + BUSY_STYLE
            if not self.readout.value.startswith(BUSY_READOUT):
                self.readout.value = BUSY_READOUT + self.readout.value
            self.output.add_class(BUSY_CLASS)
        else:
            self.status.value = ""
            if self.readout.value.startswith(BUSY_READOUT):  # no new readout (an exception): strip the line
                self.readout.value = self.readout.value[len(BUSY_READOUT):]
            self.output.remove_class(BUSY_CLASS)

    def _attempt(self, values: dict) -> tuple:
        """``(result, "")``, or ``(None, message)`` for a combination that cannot be made.

        A :class:`~gearlib.geometry.GeometryWarning` (an undercut gear, a centre
        distance taken as tight mesh) does not escape: the pair keeps its text
        in ``pair.notes``, and :meth:`draw` shows it in the readout.
        """
        return self._guarded(self.compute, values)

    @staticmethod
    def _guarded(method, *args) -> tuple:
        """``(method(*args), "")``, or ``(None, message)`` where it raises GearInputError or ValueError;
        GeometryWarnings are silenced (see :meth:`_attempt`)."""
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", GeometryWarning)
                return method(*args), ""
        except (GearInputError, ValueError) as exc:
            return None, str(exc)

    def _show(self, result, message: str, count: bool = True) -> None:
        """Draw ``result``, or ``message`` when there is none, and update the readout.

        The panels are cleared with :func:`_clear_keeping_ticks`, and titles
        are drawn at a fixed height (``axes.titley``): matplotlib's automatic
        title placement measures every tick label of the panel at each draw.
        Both keep the drawing as it was and save about a third of a redraw.
        ``count`` adds the drawing to :attr:`redraws` (a refinement's does not).
        """
        with plt.rc_context(LIVE_RC):
            for ax in self.axes.values():
                _clear_keeping_ticks(ax)
            self.result, self.message = result, message
            if result is None:
                self.readout.value = f"<p style='color:#b00020'><b>No valid gear pair:</b> {html.escape(self.message)}</p>"
                for ax in self.axes.values():
                    ax.text(0.5, 0.5, "no valid gear pair:\n" + _wrap(self.message), ha="center", va="center", transform=ax.transAxes, color="#b00020", fontsize=plotting.FONT_SMALL)
                    ax.set_axis_off()
            else:
                for ax in self.axes.values():
                    ax.set_axis_on()
                self.readout.value = self.draw(result)
        self.redraws += count
        if self._show_output:
            self._publish()

    def render_png(self) -> bytes:
        """The figure as the PNG the explorer shows (at the figure's resolution, its own fixed margins).

        Drawn once by Agg, without ``bbox_inches="tight"`` (which Jupyter's
        inline display of a figure uses, and which draws the figure twice),
        each axis placing its ticks and each legend measuring itself once
        (:func:`_measured_once`),
        and encoded by :func:`encode_png` at zlib level
        :data:`LIVE_PNG_COMPRESSION`: a live image is shown once, and
        matplotlib's encoder (Pillow's, which tries five row filters and
        compresses at level 6) costs a third of the redraw for 7 % less data.
        The garbage collector waits meanwhile (:class:`_DeferredCollection`).
        """
        canvas = _agg_canvas(self.figure)
        with _COLLECTION_DEFERRED, _measured_once(self.figure):
            canvas.draw()
        return encode_png(np.asarray(canvas.buffer_rgba()), LIVE_PNG_COMPRESSION)

    def _publish(self) -> None:
        """Show the figure in the output, where there is a Jupyter display."""
        from IPython import get_ipython

        if get_ipython() is not None:
            _show_figure(self.output, self.render_png())

    def static_player(self, control: str, values, *, shared_axes: bool = True, fps: float = 2.0,
                      dpi: float = 80.0, icon_stylesheet: str | None = None) -> "StaticPlayer":
        """Precompute the figure over a grid of one control, for a page with no kernel.

        For each value of ``values``, with the other controls as they are,
        the explorer computes and draws exactly as it does live (the same
        :meth:`compute` and :meth:`draw`), and the figure, captioned with
        the control's value, becomes one frame of matplotlib's JavaScript
        animation player (:meth:`matplotlib.animation.Animation.to_jshtml`).
        In the static book, moving the player's slider shows the frames
        with no kernel and no network.  No control is moved, and the figure
        shows what it showed before once the frames are drawn.  Each frame
        is computed once; a frame that cannot be made shows its message.

        Parameters
        ----------
        control : str
            Name of the control to vary (a key of :attr:`controls`).
        values : sequence of float
            The control values, one frame each, within the control's range.
        shared_axes : bool
            Give every frame the same axis limits (those that hold all the
            frames), so that moving the slider shows the change, not a
            rescaling.
        fps : float
            Frame rate of the player's play button. [1/s]
        dpi : float
            Resolution of the frames (they are embedded PNG images). [1/in]
        icon_stylesheet : str or None
            URL of a Font Awesome 4 stylesheet for the player's buttons.
            matplotlib's template links one from a CDN, which an offline
            page cannot reach; by default the link is left out and the page
            supplies the icons: the book's theme, pydata-sphinx-theme, ships
            Font Awesome 6, and JupyterLab 4 a Font Awesome 5 stylesheet, and
            both know the template's (version 4) icon names.

        Returns
        -------
        StaticPlayer
            The player's HTML (shown by Jupyter through ``_repr_html_``),
            with the values and the frames' messages.

        Raises
        ------
        ValueError
            For an unknown control, fewer than two values, or a value out
            of the control's range.
        """
        if control not in self.controls:
            raise ValueError(f"control must be one of {sorted(self.controls)}; got {control!r}")
        slider = self.controls[control]
        if len(values) < 2:
            raise ValueError(f"values must hold at least two {control} values for a player; got {values}")
        lo, hi = _control_range(slider)
        slack = 1e-9 * (hi - lo)  # round-off of a grid such as np.arange(0, 0.31, 0.05)
        outside = [float(v) for v in values if not lo - slack <= float(v) <= hi + slack]
        if outside:
            raise ValueError(f"values of {control} must lie within its slider range [{lo:g}, {hi:g}]; got {outside}")
        kind = type(slider.value)  # int for an IntSlider, as the slider would hand it to compute
        values = [kind(min(max(float(v), lo), hi)) for v in values]

        with _COMPUTE_LOCK:  # not while a live redraw runs
            page, outcomes = self._player_page(control, values, shared_axes, fps, dpi)
        page = _REMOTE_ICON_LINK.sub("" if icon_stylesheet is None else f'<link rel="stylesheet" href="{html.escape(icon_stylesheet)}">', page)
        return StaticPlayer(page, control, tuple(values), tuple(message for _, message in outcomes))

    def _player_page(self, control: str, values: list, shared_axes: bool, fps: float, dpi: float) -> tuple:
        """The player's HTML and each frame's ``(result, message)`` (see :meth:`static_player`)."""
        from matplotlib.animation import HTMLWriter

        slider = self.controls[control]
        shown = (self.result, self.message)
        current = self.values()
        outcomes = [self._complete(current | {control: value}) for value in values]  # each frame computed once
        limits = self._common_limits(outcomes) if shared_axes else {}

        label = slider.description.split("[")[0].strip()
        unit = slider.description[len(label):].strip().strip("[]")
        grid = next(iter(self.axes.values())).get_subplotspec().get_gridspec()
        top, height = grid.top, self.figure.get_figheight()
        _set_grid_top(self.figure, grid, top - 0.3 / height)  # a band of 0.3 in for the caption
        caption = self.figure.suptitle("", x=0.02, y=1 - 0.06 / height, ha="left", va="top", fontsize=11)

        def draw_frame(i):
            self._show(*outcomes[i])
            for name, (xlim, ylim, log) in limits.items():  # a panel logarithmic in any frame is so in all
                if log:
                    self.axes[name].set_yscale("log")
                self.axes[name].set_xlim(xlim)
                self.axes[name].set_ylim(ylim)
            no_result = "  (no result: see the figure)" if outcomes[i][1] else ""
            caption.set_text(f"{label} = {values[i]:g} {unit}".rstrip() + no_result)

        # The frames go straight to matplotlib's HTML writer, the one Animation.to_jshtml uses: through
        # an Animation each frame was drawn twice (its draw_idle, then the frame's savefig).
        self._show_output = False
        try:
            with tempfile.TemporaryDirectory() as folder:
                path = Path(folder) / "player.html"
                writer = HTMLWriter(fps=fps, embed_frames=True, default_mode="once")
                with plt.rc_context({"savefig.bbox": None}), writer.saving(self.figure, str(path), dpi):
                    for i in range(len(values)):
                        draw_frame(i)
                        writer.grab_frame()
                page = path.read_text(encoding="utf-8")
        finally:
            self._show_output = True
            caption.remove()
            _set_grid_top(self.figure, grid, top)
            self._show(*shown)
        return page, outcomes

    def _common_limits(self, outcomes) -> dict:
        """For each panel, ``(xlim, ylim, log)``: the limits that hold every frame's drawing, and whether its y axis is
        logarithmic in any frame (then in all, from the logarithmic frames' lowest bottom)."""
        spans = {}
        for result, message in outcomes:
            if result is None:
                continue
            self._show(result, message)
            for name, ax in self.axes.items():
                (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
                span = spans.setdefault(name, {"x0": x0, "x1": x1, "y1": y1, "linear": math.inf, "log": math.inf})
                span["x0"], span["x1"], span["y1"] = min(span["x0"], x0), max(span["x1"], x1), max(span["y1"], y1)
                kind = "log" if ax.get_yscale() == "log" else "linear"
                span[kind] = min(span[kind], y0)
        return {name: ((span["x0"], span["x1"]), (span["log"] if math.isfinite(span["log"]) else span["linear"], span["y1"]),
                       math.isfinite(span["log"])) for name, span in spans.items()}

    def _ipython_display_(self):
        from IPython.display import display

        display(self.widget)


_REMOTE_ICON_LINK = re.compile(r'<link rel="stylesheet"\s+href="https?://[^"]*font-awesome[^"]*">')


def _set_grid_top(figure, grid, top: float) -> None:
    """Move the top of ``grid``'s panels to ``top`` (a fraction of the figure height).

    ``GridSpec.update`` only moves the axes of figures pyplot still manages,
    and the explorers' figures are closed to pyplot.
    """
    grid.update(top=top)
    for ax in figure.axes:
        spec = ax.get_subplotspec()
        if spec is not None and spec.get_topmost_subplotspec().get_gridspec() is grid:
            ax.set_position(spec.get_position(figure))


def _control_range(control) -> tuple[float, float]:
    """The (min, max) of a slider's real value (a log slider's are exponents)."""
    if hasattr(control, "base"):
        return control.base ** control.min, control.base ** control.max
    return control.min, control.max


@dataclass(frozen=True)
class StaticPlayer:
    """Frames of an explorer over one control, playable in a static page.

    Made by :meth:`Explorer.static_player`.  Jupyter and the book show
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


def _two_columns(explorer, left, right, extra_right=()):
    column = w.Layout(width="340px", max_width="100%")
    c = explorer.controls
    return w.HBox(
        [w.VBox([c[k] for k in left], layout=column), w.VBox([c[k] for k in right] + list(extra_right), layout=column)],
        layout=w.Layout(flex_flow="row wrap"),
    )


class GeometryExplorer(Explorer):
    """Live explorer of spur gear geometry (report §II.2, Figure II.13).

    Controls: ``teeth_pinion``, ``teeth_gear``, ``pitch_system``, ``pitch``,
    ``pressure_angle``, ``addendum``, ``shift_pinion``, ``shift_gear``,
    ``speed``.  The figure shows the meshing drawing, the pairs in contact
    and the sliding velocity; :attr:`pair` is the pair drawn last.
    See :class:`Explorer` for the other attributes.
    """

    name = "geometry"

    def __init__(self, pair: GearPair | None = None):
        base = pair or GearPair(SpurGear.from_diametral_pitch(36, 8, name="pinion"), SpurGear.from_diametral_pitch(36, 8))
        slider = make_slider
        self.controls = {
            "teeth_pinion": slider(w.IntSlider, "pinion teeth z1", base.pinion.teeth, 8, 120, 1),
            "teeth_gear": slider(w.IntSlider, "gear teeth z2", base.gear.teeth, 8, 200, 1),
            "pitch_system": w.ToggleButtons(options=PITCH_SYSTEMS, value=PITCH_SYSTEMS[0], description="pitch given as", style=SLIDER_STYLE),
            "pitch": slider(w.FloatSlider, "diametral pitch [1/in]", round(base.pinion.diametral_pitch, 3), 1.0, 32.0, 0.5),
            "pressure_angle": slider(w.FloatSlider, "pressure angle [deg]", round(float(np.degrees(base.pinion.pressure_angle)), 2), 14.5, 30.0, 0.5),
            "addendum": slider(w.FloatSlider, "addendum coefficient", base.pinion.addendum_coefficient, 0.6, 1.4, 0.05),
            "shift_pinion": slider(w.FloatSlider, "profile shift x1", base.pinion.profile_shift, -0.6, 1.0, 0.05),
            "shift_gear": slider(w.FloatSlider, "profile shift x2", base.gear.profile_shift, -0.6, 1.0, 0.05),
            "speed": slider(w.FloatSlider, "pinion speed [rpm]", 1000.0, 100.0, 10000.0, 100.0),
        }
        # A fixed layout: constrained layout would double the time of each redraw.
        figure = plt.figure(figsize=(9.5, 5.8))
        grid = figure.add_gridspec(2, 2, width_ratios=[1.15, 1], left=0.07, right=0.98, bottom=0.08, top=0.95, wspace=0.22, hspace=0.42)
        self.axes = {
            "mesh": figure.add_subplot(grid[:, 0]),
            "zones": figure.add_subplot(grid[0, 1]),
            "sliding": figure.add_subplot(grid[1, 1]),
        }
        self._finish(
            figure,
            lambda e: [
                e.controls["pitch_system"],
                _two_columns(e, ("teeth_pinion", "teeth_gear", "pitch", "pressure_angle", "addendum"), ("shift_pinion", "shift_gear", "speed"), [e.readout]),
            ],
        )

    @property
    def pair(self) -> GearPair | None:
        """The pair drawn last, or None."""
        return None if self.result is None else self.result[0]

    def react(self, name: str, change: dict) -> None:
        """The pitch-system toggle converts the pitch slider (diametral pitch [1/in] <-> module [mm])."""
        if name != "pitch_system":
            return
        pitch = self.controls["pitch"]
        old_value = pitch.value
        if change["new"] == PITCH_SYSTEMS[1]:  # diametral pitch -> module
            pitch.min, pitch.max, pitch.step = 0.5, 25.0, 0.25
            pitch.value = round(25.4 / old_value, 3)
            pitch.description = "module [mm]"
        else:
            pitch.max, pitch.min, pitch.step = 32.0, 1.0, 0.5
            pitch.value = round(25.4 / old_value, 3)
            pitch.description = "diametral pitch [1/in]"

    def compute(self, v: dict) -> tuple:
        pair = pair_from_controls(
            v["teeth_pinion"], v["teeth_gear"], v["pitch_system"], v["pitch"],
            v["pressure_angle"], v["addendum"], v["shift_pinion"], v["shift_gear"],
        )
        return pair, v["speed"]

    def draw(self, result) -> str:
        pair, speed_rpm = result
        plotting.draw_meshing_cycle(self.axes["mesh"], pair)
        plotting.draw_contact_zones(self.axes["zones"], pair)
        plotting.draw_sliding_velocity(self.axes["sliding"], pair, speed_rpm)
        return geometry_readout(pair)


class StiffnessExplorer(Explorer):
    """Live explorer of mesh stiffness and load sharing (report §II.3-II.4, Figure II.14).

    Controls: ``teeth_pinion``, ``teeth_gear``, ``diametral_pitch``,
    ``pressure_angle``, ``face_width`` [in], ``fillet_radius`` [times the
    module], ``load`` [lbf], ``tip_relief`` [micro-inch], ``spacing_error``
    [micro-inch].  :attr:`cycle` is the :class:`gearlib.mesh.MeshCycle` drawn
    last.  See :class:`Explorer` for the other attributes.

    The fillet radius asked for is used where it fits on the generating
    rack's tooth tip; above 23.16 deg the slider's 0.38 module (ISO 53
    profile A) no longer fits, and the explorer uses the largest radius that
    fits for that pressure angle (:func:`gearlib.geometry.max_root_fillet_radius`),
    as :class:`gearlib.geometry.SpurGear` does by default, and says so in
    the readout.  So every slider value gives a gear; a combination of
    teeth that cannot mesh (an undercut into the active profile, tips that
    interfere) shows why.
    """

    name = "stiffness"

    def __init__(self, pair: GearPair | None = None, transmitted_load: float = 1000.0 * 4.4482216152605):
        base = pair or GearPair(SpurGear.from_diametral_pitch(36, 8, name="pinion"), SpurGear.from_diametral_pitch(36, 8))
        slider = make_slider
        self._materials = {"youngs_modulus": base.pinion.youngs_modulus, "poisson_ratio": base.pinion.poisson_ratio}
        self.controls = {
            # Ranges in which every value gives a result with the others at their defaults (issue 12):
            # fewer than 16 teeth at 20 deg are undercut into the active profile; from 15 deg the
            # contact ratio stays below 3, the mesh model's limit (120/200 teeth at 15 deg: 2.35).
            "teeth_pinion": slider(w.IntSlider, "pinion teeth z1", base.pinion.teeth, 16, 120, 1),
            "teeth_gear": slider(w.IntSlider, "gear teeth z2", base.gear.teeth, 16, 200, 1),
            "diametral_pitch": slider(w.FloatSlider, "diametral pitch [1/in]", round(base.pinion.diametral_pitch, 3), 2.0, 32.0, 0.5),
            "pressure_angle": slider(w.FloatSlider, "pressure angle [deg]", round(float(np.degrees(base.pinion.pressure_angle)), 2), 15.0, 30.0, 0.5),
            "face_width": slider(w.FloatSlider, "face width [in]", round(base.pinion.face_width / INCH, 3), 0.1, 4.0, 0.05),
            "fillet_radius": slider(w.FloatSlider, "fillet [x module]", round(base.pinion.fillet_radius / base.module, 3), 0.1, 0.5, 0.01),
            "load": slider(w.FloatSlider, "load [lbf]", round(transmitted_load / 4.4482216152605, 1), 50.0, 10000.0, 50.0),
            "tip_relief": slider(w.FloatSlider, "tip relief [µin]", 0.0, 0.0, 2000.0, 25.0),
            "spacing_error": slider(w.FloatSlider, "spacing error [µin]", 0.0, -1000.0, 1000.0, 25.0),
        }
        figure = plt.figure(figsize=(9.5, 6.0))
        grid = figure.add_gridspec(2, 1, left=0.1, right=0.98, bottom=0.08, top=0.97, hspace=0.08)
        self.axes = {"stiffness": figure.add_subplot(grid[0])}
        self.axes["load"] = figure.add_subplot(grid[1], sharex=self.axes["stiffness"])
        self._finish(
            figure,
            lambda e: [
                _two_columns(e, ("teeth_pinion", "teeth_gear", "diametral_pitch", "pressure_angle", "face_width"), ("fillet_radius", "load", "tip_relief", "spacing_error"), [e.readout]),
            ],
        )

    @property
    def cycle(self):
        """The mesh cycle drawn last, or None."""
        return None if self.result is None else self.result[0]

    @staticmethod
    def fillet_radius_for(asked_module: float, pressure_angle_deg: float, module: float, dedendum: float = 1.25) -> float:
        """The root fillet radius the explorer uses: the one asked, or the largest that fits the rack. [m]

        Parameters
        ----------
        asked_module : float
            Slider value, fillet radius over module. [-]
        pressure_angle_deg : float
            Pressure angle. [deg]
        module : float
            Module. [m]
        dedendum : float
            Dedendum over module. [-]
        """
        largest = float(max_root_fillet_radius(module, np.radians(pressure_angle_deg), dedendum))
        return min(asked_module * module, largest)

    def compute(self, v: dict):
        from .mesh import mesh_cycle
        from .modification import symmetric_tip_relief

        module = INCH / v["diametral_pitch"]
        fillet = self.fillet_radius_for(v["fillet_radius"], v["pressure_angle"], module)
        common = dict(
            module=module,
            pressure_angle=np.radians(v["pressure_angle"]),
            face_width=v["face_width"] * INCH,
            root_fillet_radius=fillet,
            **self._materials,
        )
        pair = GearPair(SpurGear(v["teeth_pinion"], name="pinion", **common), SpurGear(v["teeth_gear"], name="gear", **common))
        relief = symmetric_tip_relief(pair, v["tip_relief"] * 1e-6 * INCH) if v["tip_relief"] > 0 else None
        cycle = mesh_cycle(
            pair, v["load"] * 4.4482216152605, pinion_modification=relief, gear_modification=relief, spacing_error=v["spacing_error"] * 1e-6 * INCH
        )
        notes = list(pair.notes)
        if fillet < v["fillet_radius"] * module * (1 - 1e-12):
            notes.insert(0, (
                f"fillet radius {v['fillet_radius']:.3g} module does not fit on the generating rack's tooth tip at "
                f"{v['pressure_angle']:.4g} deg; using the largest that fits, {fillet / module:.3g} module (a full round tip)"
            ))
        return cycle, notes

    def draw(self, result) -> str:
        cycle, notes = result
        plotting.draw_stiffness_and_load_sharing(self.axes["stiffness"], self.axes["load"], cycle, cycles=2)
        self.axes["stiffness"].tick_params(labelbottom=False)
        k = cycle.mesh_stiffness / plotting.LBF_PER_IN
        te = cycle.transmission_error / INCH * 1e6
        rows = [
            ("contact ratio", f"{cycle.pair.contact_ratio:.4f}"),
            ("mean mesh stiffness (II.41)", f"{k.mean():.4g} lb/in"),
            ("max / min mesh stiffness", f"{k.max():.4g} / {k.min():.4g} lb/in"),
            ("static transmission error", f"{te.min():.1f} to {te.max():.1f} µin"),
            ("root fillet radius", f"{cycle.pair.pinion.fillet_radius / cycle.pair.module:.3g} module"),
            ("tooth model", "wide (plane strain)" if cycle.tooth_models[0].wide else "narrow (plane stress)"),
        ]
        body = "".join(f"<tr><td>{a}</td><td style='text-align:right'>{b}</td></tr>" for a, b in rows)
        return f"<table class='gearlib-readout'>{body}</table>{notes_html(notes)}"


class LubricationExplorer(Explorer):
    """Live explorer of film thickness, regime and friction (report §II.5, Figures II.17-II.20).

    Controls: ``speed`` [rpm], ``load`` [lbf], ``viscosity`` [mPa s],
    ``pressure_viscosity`` [1/GPa], ``roughness`` [micro-inch AA, both
    gears] and ``model``.  :attr:`lubrication` is the
    :class:`gearlib.lubrication.LubricationCycle` drawn last.
    """

    name = "lubrication"

    def __init__(self, pair: GearPair | None = None, transmitted_load: float = 1000.0 * 4.4482216152605, speed_rpm: float = 1000.0, lubricant=None):
        from .lubrication import DEFAULT_LUBRICANT, FRICTION_MODELS, lubricant_preset

        self.pair = pair or GearPair(SpurGear.from_diametral_pitch(36, 8, name="pinion"), SpurGear.from_diametral_pitch(36, 8))
        oil = lubricant or lubricant_preset(DEFAULT_LUBRICANT)
        slider = make_slider
        self.controls = {
            "speed": w.FloatLogSlider(value=speed_rpm, base=10, min=2, max=np.log10(30000), step=0.05, description="pinion speed [rpm]", readout_format=".4g", style=SLIDER_STYLE, layout=w.Layout(**SLIDER_LAYOUT), continuous_update=False),
            "load": slider(w.FloatSlider, "load [lbf]", round(transmitted_load / 4.4482216152605, 1), 50.0, 10000.0, 50.0),
            "viscosity": w.FloatLogSlider(value=oil.viscosity * 1e3, base=10, min=0, max=np.log10(300), step=0.02, description="viscosity [mPa s]", readout_format=".3g", style=SLIDER_STYLE, layout=w.Layout(**SLIDER_LAYOUT), continuous_update=False),
            "pressure_viscosity": slider(w.FloatSlider, "alpha [1/GPa]", round(oil.pressure_viscosity * 1e9, 2), 5.0, 35.0, 0.5),
            "roughness": slider(w.FloatSlider, "roughness [µin AA]", 16.0, 2.0, 64.0, 1.0),
            "model": w.Dropdown(options=FRICTION_MODELS, value="benedict-kelley", description="friction model", style=SLIDER_STYLE, layout=w.Layout(**SLIDER_LAYOUT)),
        }
        figure = plt.figure(figsize=(9.5, 6.0))
        grid = figure.add_gridspec(2, 1, left=0.1, right=0.9, bottom=0.08, top=0.95, hspace=0.3)
        self.axes = {"friction": figure.add_subplot(grid[0]), "film": figure.add_subplot(grid[1])}
        self._twin = self.axes["film"].twinx()  # the lambda scale, cleared and drawn again at each redraw
        self._cycle_cache = {}
        self._finish(figure, lambda e: [_two_columns(e, ("speed", "load", "viscosity"), ("pressure_viscosity", "roughness", "model"), [e.readout])])

    @property
    def lubrication(self):
        """The lubrication cycle drawn last, or None."""
        return None if self.result is None else self.result[0]

    def compute(self, v: dict):
        import warnings

        from .lubrication import Lubricant, ValidityWarning, lubrication_cycle
        from .mesh import mesh_cycle

        load = v["load"] * 4.4482216152605
        if load not in self._cycle_cache:  # the stiffness does not change with speed or oil
            self._cycle_cache = {load: mesh_cycle(self.pair, load, positions=61)}
        oil = Lubricant("explorer oil", v["viscosity"] * 1e-3, v["pressure_viscosity"] * 1e-9)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", ValidityWarning)
            lub = lubrication_cycle(
                self._cycle_cache[load], v["speed"], lubricant=oil,
                roughness_pinion=v["roughness"] * 1e-6 * INCH, roughness_gear=v["roughness"] * 1e-6 * INCH, model=v["model"],
            )
        return lub, sorted({str(c.message) for c in caught})

    @property
    def validity_notes(self) -> list:
        """The validity warnings of the models for the cycle drawn last."""
        return [] if self.result is None else self.result[1]

    def draw(self, result) -> str:
        lub, validity_notes = result
        _clear_keeping_ticks(self._twin)  # cheaper than a new twinx, whose ticks the draw would build anew
        plotting.draw_friction_along_path(self.axes["friction"], lub)
        self.axes["friction"].set_ylim(0, max(0.12, float(lub.friction_coefficient.max()) * 1.15))
        plotting.draw_film_along_path(self.axes["film"], lub, twin=self._twin)
        on = lub.in_mesh[0]
        lam = lub.specific_film[0][on]
        regimes = ", ".join(dict.fromkeys(lub.regime[0][on]))
        t1, t2 = lub.friction_torques()
        scale = 1 / (4.4482216152605 * INCH)
        rows = [
            ("lambda (II.56)", f"{lam.min():.3g} to {lam.max():.3g}"),
            ("regime", regimes),
            ("friction coefficient", f"{lub.friction_coefficient[0][on].min():.4f} to {lub.friction_coefficient[0][on].max():.4f}"),
            ("friction torque, pinion", f"{_signed(t1.min() * scale)} to {_signed(t1.max() * scale)} lb in"),
        ]
        body = "".join(f"<tr><td>{a}</td><td style='text-align:right'>{html.escape(b)}</td></tr>" for a, b in rows)
        notes = notes_html(validity_notes)
        return f"<table class='gearlib-readout'>{body}</table>{notes}"


def lubrication_explorer(pair: GearPair | None = None, transmitted_load: float = 1000.0 * 4.4482216152605, speed_rpm: float = 1000.0, lubricant=None) -> LubricationExplorer:
    """Build the lubrication chapter's explorer (see :class:`LubricationExplorer`)."""
    return LubricationExplorer(pair, transmitted_load, speed_rpm, lubricant)


class DynamicsExplorer(Explorer):
    """Live explorer of the dynamic tooth load (report §III.1, Figure III.3).

    Controls: ``speed`` [rpm], ``load`` [lbf], ``mesh_damping`` (ratio) and
    ``backlash`` [in].  :attr:`response` is the
    :class:`gearlib.dynamics.DynamicResponse` drawn last (the one reached
    from the static state); inside a band of coexisting solutions the other
    stable one (:func:`gearlib.study.solutions_at`) is drawn beside it.

    A moved slider first draws the solution from the static state (a few
    hundredths of a second), then looks for the others (:meth:`refine`,
    sweeping up and down to the speed as a rig would run up or down to it)
    and draws them too: with light damping that search crosses many
    separating speeds and takes up to a second, while the figure already
    answers and the status line says it is still looking.
    """

    name = "dynamics"

    may_be_slow = True  # one steady state: 0.01-0.1 s, seconds at a low damping ratio on a busy machine

    def __init__(self, case=None):
        from .case import load_case

        self.case = case or load_case("nasa-baseline")
        slider = make_slider
        self.controls = {
            "speed": slider(w.FloatSlider, "pinion speed [rpm]", float(self.case.speed_rpm), 100.0, 20000.0, 100.0),
            "load": slider(w.FloatSlider, "load [lbf]", round(self.case.transmitted_load / 4.4482216152605, 1), 50.0, 10000.0, 50.0),
            # Not down to 0: with no mesh damping the teeth chatter at low speed and Newton
            # runs out of steps (15 s for one steady state at 150 rpm, not converged; 0.1 s at 0.01).
            "mesh_damping": slider(w.FloatSlider, "mesh damping ratio", self.case.mesh_damping_ratio, min(0.01, self.case.mesh_damping_ratio), 0.3, 0.01),
            "backlash": slider(w.FloatSlider, "backlash [in]", round(self.case.pair.normal_backlash / INCH, 4), 0.0, 0.01, 0.0005, readout_format=".4f"),
        }
        figure = plt.figure(figsize=(9.5, 4.8))
        grid = figure.add_gridspec(1, 1, left=0.1, right=0.98, bottom=0.12, top=0.95)
        self.axes = {"load": figure.add_subplot(grid[0])}
        self._finish(figure, lambda e: [_two_columns(e, ("speed", "load"), ("mesh_damping", "backlash"), [e.readout])])

    @property
    def response(self):
        """The dynamic response drawn last, or None."""
        return None if self.result is None else self.result[0]

    refine_status = "looking for other stable solutions (sweeping up and down to this speed)&hellip;"

    def compute(self, v: dict):
        """The solution from the static state: drawn at once; :meth:`refine` looks for the others."""
        from .dynamics import ConvergenceWarning, steady_state

        case = dataclasses.replace(
            self.case,
            transmitted_load=v["load"] * 4.4482216152605,
            speed_rpm=v["speed"],
            mesh_damping_ratio=v["mesh_damping"],
            pair=dataclasses.replace(self.case.pair, backlash_allowance=v["backlash"] * INCH),
        )
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            system = case.gear_system()
            static = case.mesh_cycle()
            from_static = steady_state(system, v["speed"])
        notes = sorted({str(c.message) for c in caught if issubclass(c.category, ConvergenceWarning)})
        return from_static, static, notes, None, system

    def refine(self, values: dict, result):
        """The other stable solutions at this speed (:func:`gearlib.study.solutions_at`), found by
        sweeping up and down to it: 0.03-0.1 s, up to a second at a mesh damping ratio of 0.01."""
        from .study import solutions_at

        from_static, static, notes, _, system = result
        return from_static, static, notes, solutions_at(system, values["speed"], from_static=from_static), system

    def draw(self, result) -> str:
        response, static, notes, solutions, _ = result
        others = [] if solutions is None else list(solutions.others)
        labels = [f"{response.speed_rpm:g} rpm, from the static state (DF {response.dynamic_factor:.2f})"]
        labels += [f"other stable solution, {how} (DF {other.dynamic_factor:.2f})" for other, how in others]
        plotting.draw_dynamic_load(self.axes["load"], [response] + [other for other, _ in others], static, labels=labels)
        searching = [("other stable solutions", "<i>looking&hellip;</i>")] if solutions is None else []
        rows = [
            ("dynamic factor", f"{response.dynamic_factor:.3f}"),
            *[("other stable solution", f"DF {other.dynamic_factor:.3f}") for other, _ in others],
            *searching,
            ("teeth separate", "yes" if response.separated else "no"),
            ("back flanks strike", "yes" if response.back_side_contact else "no"),
            ("solver", f"{response.method}, {response.iterations} period map(s)"),
            ("periodicity residual", f"{response.residual:.1e}"),
        ]
        body = "".join(f"<tr><td>{a}</td><td style='text-align:right'>{b}</td></tr>" for a, b in rows)
        notes = "".join(f"<p style='color:#b00020;font-size:85%'>&#9888; {html.escape(n)}</p>" for n in notes)
        return f"<table class='gearlib-readout'>{body}</table>{notes}"


def dynamics_explorer(case=None) -> DynamicsExplorer:
    """Build the dynamics chapter's explorer (see :class:`DynamicsExplorer`); default case nasa-baseline."""
    return DynamicsExplorer(case)


STUDY_SLIDERS = {
    # parameter: (description, min, max, step, scale from the slider to SI)
    "transmitted_load": ("load [lbf]", 100.0, 5000.0, 100.0, 4.4482216152605),
    "mesh_damping_ratio": ("mesh damping ratio", 0.01, 0.3, 0.01, 1.0),  # not 0: see DynamicsExplorer
    "tooth_stiffness_scale": ("tooth stiffness x", 0.5, 2.0, 0.05, 1.0),
    "gear_inertia_scale": ("gear inertia x", 0.25, 2.0, 0.05, 1.0),
    "shaft_stiffness": ("shaft stiffness [lb in/rad]", 1000.0, 50000.0, 1000.0, 4.4482216152605 * 0.0254),
    "diametral_pitch": ("diametral pitch [1/in]", 4.0, 16.0, 1.0, 1.0),
}


def study_base_value(case, parameter: str) -> float:
    """The base case's value of a study parameter, in the units :func:`gearlib.study.vary` takes.

    Parameters
    ----------
    case : gearlib.case.Case
        The base case.
    parameter : str
        One of :data:`gearlib.study.PARAMETERS`.

    Returns
    -------
    float
        ``transmitted_load`` [N]; ``mesh_damping_ratio`` [-];
        ``tooth_stiffness_scale`` and ``gear_inertia_scale``: 1 (the case
        itself) [-]; ``shaft_stiffness``: the input shaft's [N m/rad] (the
        study sets both shafts to it); ``diametral_pitch`` [1/in].
    """
    from .study import check_parameter

    check_parameter(parameter)
    if parameter == "transmitted_load":
        return float(case.transmitted_load)
    if parameter == "mesh_damping_ratio":
        return float(case.mesh_damping_ratio)
    if parameter == "shaft_stiffness":
        return float(case.input_shaft.stiffness)
    if parameter == "diametral_pitch":
        return float(case.pair.pinion.diametral_pitch)
    return 1.0  # the scales


@dataclass(frozen=True)
class SolverCall:
    """One speed sweep an explorer solved for a redraw (not one it found in its memo).

    Attributes
    ----------
    label : str
        The sweep's label (the system it solved).
    speeds : int
        Speeds in the sweep. [-]
    first_rpm, last_rpm : float
        Its first and last speed. [rpm]
    seconds : float
        Time spent in :func:`gearlib.study.speed_sweep`. [s]
    """

    label: str
    speeds: int
    first_rpm: float
    last_rpm: float
    seconds: float


class SweepingExplorer(Explorer):
    """An explorer whose redraw solves speed sweeps (:func:`gearlib.study.speed_sweep`).

    Sweeps are memoized (a small :class:`LRU`) by what they depend on, the
    system's parameters and the speed grid, so a control that does not
    change the system (the ratings' accuracy grades), a return to a value
    seen before, or the base case's value, costs no solve.

    Attributes
    ----------
    points : int
        Speeds in each sweep. [-]
    sweeps : LRU
        The memo of sweeps (``hits``, ``misses``).
    solver_calls : list of SolverCall
        The sweeps solved by the last computation (empty: all from the memo).
    """

    may_be_slow = True
    memo_size = 12
    refine_status = "sweeping down, then looking for other branches&hellip;"

    def _init_sweeps(self, points: int) -> None:
        from .study import speed_sweep, sweep_stages

        self.points = points
        self.sweeps = LRU(self.memo_size)
        self.solver_calls = []
        self._speed_sweep, self._sweep_stages = speed_sweep, sweep_stages

    def _speeds(self, v: dict) -> np.ndarray:
        """The sweep's speed grid from the ``speeds`` range control. [rpm]"""
        lo, hi = v["speeds"]
        return np.linspace(lo, hi, self.points)

    def _sweep(self, key: tuple, make_system, speeds: np.ndarray, label: str):
        """The sweep of the system ``make_system()`` over ``speeds``, from the memo when ``key`` was solved.

        ``key`` names the system (everything it depends on); the grid is added
        to it.  A sweep found under another label is relabelled.
        """
        def solve():
            system = make_system()
            start = time.perf_counter()
            sweep = self._speed_sweep(system, speeds, label=label)
            self._solved(label, speeds, start)
            return sweep

        sweep = self.sweeps.get(self._memo_key(key, speeds), solve)
        return self._labelled(sweep, label)

    def _staged_sweep(self, key: tuple, make_system, speeds: np.ndarray, label: str):
        """``(sweep, rest)``: the remembered two-way sweep and None, or the branch swept up and a
        callable that solves the rest: the branch swept down onto it and the seeded search for
        further branches (the complete two-way sweep, then remembered)."""
        memo_key = self._memo_key(key, speeds)
        if memo_key in self.sweeps:
            return self._sweep(key, make_system, speeds, label), None
        start = time.perf_counter()
        stages = self._sweep_stages(make_system(), speeds, label=label)
        upward = next(stages)
        first = self._solved(label + ", branch swept up", speeds, start)

        def rest():
            start = time.perf_counter()
            for both in stages:  # the branch swept down, then the seeded search for more branches
                pass
            if first in self.solver_calls:  # one sweep, solved in two parts
                self.solver_calls.remove(first)
            self._solved(label, speeds, start - first.seconds)
            return self._labelled(self.sweeps.get(memo_key, lambda: both), label)

        return self._labelled(upward, label), rest

    @staticmethod
    def _memo_key(key: tuple, speeds: np.ndarray) -> tuple:
        return key + (float(speeds[0]), float(speeds[-1]), speeds.size)

    @staticmethod
    def _labelled(sweep, label: str):
        return sweep if sweep.label == label else dataclasses.replace(sweep, label=label)

    def _solved(self, label: str, speeds: np.ndarray, start: float) -> "SolverCall":
        """Note a sweep solved since ``start`` (:func:`time.perf_counter`) in :attr:`solver_calls`; the call noted."""
        call = SolverCall(label, speeds.size, float(speeds[0]), float(speeds[-1]), time.perf_counter() - start)
        self.solver_calls.append(call)
        return call

    def _solver_row(self, calls) -> tuple:
        """Readout row: the sweeps this redraw solved and their time, or that they came from the memo."""
        if not calls:
            return ("sweeps solved", "none (all remembered)")
        seconds = sum(c.seconds for c in calls)
        return ("sweeps solved", f"{len(calls)} of {calls[0].speeds} speeds, {seconds:.2f} s")


class StudyExplorer(SweepingExplorer):
    """Live speed sweep against one study parameter (report §III.3, Figures III.4, III.7-III.11).

    Controls: ``speeds`` (a range [rpm]), ``parameter`` (one of
    :data:`gearlib.study.PARAMETERS`) and ``value`` (its slider, in the
    units of :data:`STUDY_SLIDERS`).  A 100-speed sweep of the varied case
    is drawn against the base case: first the branches swept up, then
    (:meth:`refine`) the branches swept down onto them, where two solutions
    coexist (:func:`gearlib.study.sweep_stages`).  Choosing a parameter puts its slider
    at the base case's value (:func:`study_base_value`, within the slider's
    range), where the varied case is the base case and nothing is solved.
    :attr:`sweep` is the last :class:`gearlib.study.SweepResult`.  See
    :class:`SweepingExplorer` for the memo of sweeps.
    """

    name = "study"

    def __init__(self, case=None, points: int = 100):
        from .case import load_case
        from .study import PARAMETERS

        self.case = case or load_case("nasa-baseline")
        self._init_sweeps(points)
        self.controls = {
            "speeds": speed_range_slider((1000.0, 14000.0)),
            "parameter": w.Dropdown(options=PARAMETERS, value="mesh_damping_ratio", description="parameter", style=SLIDER_STYLE, layout=w.Layout(**SLIDER_LAYOUT)),
            # The range of the starting parameter, at the base case's value, as react sets them for any parameter
            # (issue 15: it started at 0.05 while the base case's damping is 0.10).
            "value": make_slider(w.FloatSlider, STUDY_SLIDERS["mesh_damping_ratio"][0], self.base_slider_value("mesh_damping_ratio"),
                                 *STUDY_SLIDERS["mesh_damping_ratio"][1:4]),
        }
        figure = plt.figure(figsize=(9.5, 4.6))
        grid = figure.add_gridspec(1, 1, left=0.08, right=0.98, bottom=0.12, top=0.95)
        self.axes = {"sweep": figure.add_subplot(grid[0])}
        self._finish(figure, lambda e: [_two_columns(e, ("speeds", "parameter"), ("value",), [e.readout])])

    def base_slider_value(self, parameter: str) -> float:
        """The base case's value of ``parameter`` in its slider's units, clamped to the slider's range."""
        _, lo, hi, _, scale = STUDY_SLIDERS[parameter]
        return min(max(study_base_value(self.case, parameter) / scale, lo), hi)

    def is_base_value(self, parameter: str, value: float) -> bool:
        """True when the slider ``value`` is the base case's own value of ``parameter`` (not a clamped one)."""
        exact = study_base_value(self.case, parameter) / STUDY_SLIDERS[parameter][4]
        return value == exact == self.base_slider_value(parameter)

    def react(self, name: str, change: dict) -> None:
        """A new parameter gives the value slider its range, description and the base case's value."""
        if name != "parameter":
            return
        description, lo, hi, step, _ = STUDY_SLIDERS[change["new"]]
        slider = self.controls["value"]
        slider.min, slider.max = min(lo, slider.min), max(hi, slider.max)
        slider.min, slider.max, slider.step = lo, hi, step
        slider.value = self.base_slider_value(change["new"])
        slider.description = description

    @property
    def sweep(self):
        """The varied case's sweep drawn last, or None."""
        return None if self.result is None else self.result[1]

    def compute(self, v: dict):
        """The base case's sweep (remembered) and the varied case's branch swept up; :meth:`refine` adds
        the branch swept down (unless the varied case's two-way sweep is remembered already)."""
        from .study import vary

        self.solver_calls = []
        speeds = self._speeds(v)
        parameter, value = v["parameter"], v["value"]
        label = f"{parameter} = {value:g}"
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            base, base_rest = self._staged_sweep(("base case",), self.case.gear_system, speeds, "base case")
            if self.is_base_value(parameter, value):  # the varied case is the base case
                sweep, rest = self._labelled(base, label), None
            else:
                scale = STUDY_SLIDERS[parameter][4]
                sweep, rest = self._staged_sweep((parameter, value), lambda: vary(self.case, parameter, value * scale).gear_system(),
                                                 speeds, label)
        rests = (base_rest, rest) if base_rest or rest else None
        return base, sweep, list(self.solver_calls), rests

    def refine(self, values: dict, result):
        """The two-way sweeps (the base case's and the varied case's), from the branches swept up drawn first."""
        base, sweep, _, rests = result
        if rests is None:
            return None
        base_rest, rest = rests
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            base = base_rest() if base_rest else base
            if rest:
                sweep = rest()
            elif base_rest:  # the varied case is the base case
                sweep = self._labelled(base, sweep.label)
        return base, sweep, list(self.solver_calls), None

    def draw(self, result) -> str:
        ax = self.axes["sweep"]
        base, sweep, calls, rest = result
        plotting.draw_branches(ax, base, color="0.6", label="base case", lw=1.2, separation=False)
        plotting.draw_branches(ax, sweep, color="C0", label=sweep.label)
        ax.set_xlabel("pinion speed [rpm]")
        ax.set_ylabel("dynamic factor")
        ax.set_yscale("linear")
        plotting.dynamic_factor_scale(ax, [base.dynamic_factor, sweep.dynamic_factor])
        ax.legend(fontsize=plotting.FONT_SMALL, loc="upper right")
        rows = [(p.kind + " resonance", f"{p.speed_rpm:.0f} rpm, DF {p.dynamic_factor:.3f}") for p in sweep.peaks if p.kind != "other"]
        rows += [("two solutions", f"{low:.0f}-{high:.0f} rpm") for low, high in sweep.bands]
        if rest is not None:
            rows.append(("branch swept down", "<i>sweeping&hellip;</i>"))
        rows.append(("speeds solved", f"{sweep.speed_rpm.size}{' x 2 directions' if sweep.direction == 'both' else ''} ({int((~sweep.converged).sum())} not converged)"))
        rows.append(self._solver_row(calls))
        body = "".join(f"<tr><td>{a}</td><td style='text-align:right'>{b}</td></tr>" for a, b in rows)
        return f"<table class='gearlib-readout'>{body}</table>"


def study_explorer(case=None, points: int = 100) -> StudyExplorer:
    """Build the parametric study's explorer (see :class:`StudyExplorer`); default case nasa-baseline."""
    return StudyExplorer(case, points)


class ComparisonExplorer(SweepingExplorer):
    """Live comparison with the empirical and standard factors (report §III.4, Figure III.12).

    Controls: ``speeds`` (a range [rpm]), ``load`` [lbf], ``agma_quality``
    (AGMA Q_v) and ``iso_grade`` (ISO 1328 grade).  A 100-speed sweep of the
    case and the five formulas are redrawn; the accuracy grades change the
    formulas only, so moving them solves nothing (the sweep is remembered,
    see :class:`SweepingExplorer`).  :attr:`sweep` and :attr:`ratings` hold
    the last results.
    """

    name = "comparison"

    def __init__(self, case=None, points: int = 100):
        from .case import load_case

        self.case = case or load_case("nasa-baseline")
        self._init_sweeps(points)
        self.controls = {
            "speeds": speed_range_slider((500.0, 16000.0)),
            "load": make_slider(w.FloatSlider, "load [lbf]", round(self.case.transmitted_load / 4.4482216152605, 1), 100.0, 5000.0, 100.0),
            "agma_quality": make_slider(w.IntSlider, "AGMA Qv", int(self.case.accuracy.get("agma_quality", 11)), 5, 11, 1),
            "iso_grade": make_slider(w.IntSlider, "ISO 1328 grade", int(self.case.accuracy.get("iso_grade", 5)), 2, 10, 1),
        }
        figure = plt.figure(figsize=(9.5, 5.2))
        grid = figure.add_gridspec(1, 1, left=0.08, right=0.98, bottom=0.11, top=0.96)
        self.axes = {"comparison": figure.add_subplot(grid[0])}
        self._finish(figure, lambda e: [_two_columns(e, ("speeds", "load"), ("agma_quality", "iso_grade"), [e.readout])])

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
        plotting.draw_comparison(self.axes["comparison"], sweep, ratings)
        k = int(np.argmax(sweep.dynamic_factor))
        rows = [("gearlib peak", f"DF {sweep.dynamic_factor[k]:.2f} at {sweep.speed_rpm[k]:.0f} rpm")]
        rows += [(label.split(" (")[0].split(",")[0], f"{ratio[k]:.2f} there") for label, ratio in plotting.rating_curves(ratings).items()]
        if rest is not None:
            rows.append(("branch swept down", "<i>sweeping&hellip;</i>"))
        rows.append(self._solver_row(calls))
        body = "".join(f"<tr><td>{a}</td><td style='text-align:right'>{b}</td></tr>" for a, b in rows)
        return f"<table class='gearlib-readout'>{body}</table>"


def comparison_explorer(case=None, points: int = 100) -> ComparisonExplorer:
    """Build the comparison chapter's explorer (see :class:`ComparisonExplorer`)."""
    return ComparisonExplorer(case, points)


def _wrap(text: str, width: int = 48) -> str:
    import textwrap

    return "\n".join(textwrap.wrap(text, width))


def geometry_explorer(pair: GearPair | None = None) -> GeometryExplorer:
    """Build the geometry chapter's explorer (see :class:`GeometryExplorer`)."""
    return GeometryExplorer(pair)


def stiffness_explorer(pair: GearPair | None = None, transmitted_load: float = 1000.0 * 4.4482216152605) -> StiffnessExplorer:
    """Build the stiffness chapter's explorer (see :class:`StiffnessExplorer`).

    Parameters
    ----------
    pair : GearPair or None
        Starting pair (default: the report's 36/36, 8 DP, 20 deg gears).
    transmitted_load : float
        Starting load along the line of action. [N]
    """
    return StiffnessExplorer(pair, transmitted_load)


class QuietGearsExplorer(Explorer):
    """Live explorer of tip relief (beyond the report, chapter 8): the static transmission error and the dynamic load.

    Controls: ``tip_relief`` [µin] (on both gears alike), ``start`` (the roll
    angle of each gear where the relief starts [deg]; the slider reaches
    2 deg below the lower start of active profile, where the pair cannot be
    relieved and the explorer says why), ``shape`` (linear or parabolic),
    ``load`` [lbf] and ``speed`` [rpm].  Panels: the loaded static
    transmission error over one mesh cycle with and without the relief, and
    each tooth pair's dynamic load and their sum over the cycle at the speed
    (one steady state a redraw, from the static state: the dynamics
    explorer of chapter 4 looks for the other branch).  Default case: the
    preset ``nasa-gear-noise-rig`` (0.0010 in linear from 24.5 deg).
    """

    name = "quiet-gears"

    may_be_slow = True  # one steady state a redraw: 0.02-0.1 s, more where the teeth separate on a busy machine

    def __init__(self, case=None):
        from .case import load_case
        from .modification import active_profile

        self.case = case or load_case("nasa-gear-noise-rig")
        relief = self.case.pinion_modification.tip_relief if self.case.pinion_modification is not None else None
        saps, tips = zip(*(np.degrees(active_profile(self.case.pair, which)) for which in ("pinion", "gear")))
        lo, hi = float(np.floor(min(saps))) - 2.0, float(np.ceil(max(tips)))
        start = np.degrees(relief.start) if relief is not None and relief.start_given_as == "roll_angle" else 0.5 * (max(saps) + max(tips))
        amount = relief.amount / (INCH * 1e-6) if relief is not None else 0.0
        slider = make_slider
        self.controls = {
            "tip_relief": slider(w.FloatSlider, "tip relief [µin]", round(amount / 50) * 50, 0.0, 2000.0, 50.0),
            "start": slider(w.FloatSlider, "relief start, roll [deg]", round(float(start) * 2) / 2, lo, hi, 0.5),
            "shape": w.Dropdown(options=["linear", "parabolic"], value=relief.shape if relief is not None else "linear",
                                description="relief shape", style=SLIDER_STYLE, layout=w.Layout(**SLIDER_LAYOUT)),
            "load": slider(w.FloatSlider, "load [lbf]", float(round(self.case.transmitted_load / 4.4482216152605)), 20.0, 1500.0, 1.0),
            "speed": slider(w.FloatSlider, "pinion speed [rpm]", float(self.case.speed_rpm), 500.0, 20000.0, 100.0),
        }
        figure = plt.figure(figsize=(11, 4.6))
        grid = figure.add_gridspec(1, 2, left=0.07, right=0.98, bottom=0.13, top=0.93, wspace=0.22)
        self.axes = {"transmission_error": figure.add_subplot(grid[0]), "dynamic_load": figure.add_subplot(grid[1])}
        self._finish(figure, lambda e: [_two_columns(e, ("tip_relief", "start", "shape"), ("load", "speed"), [e.readout])])

    @property
    def response(self):
        """The dynamic response drawn last, or None."""
        return None if self.result is None else self.result["response"]

    def compute(self, v: dict):
        """The relieved and unrelieved static cycles at the load, and one steady state at the speed."""
        from .dynamics import ConvergenceWarning, steady_state
        from .quiet import NO_RELIEF, TipRelief, relieved

        relief = TipRelief(v["tip_relief"] * INCH * 1e-6, start_roll_angle=np.radians(v["start"]), shape=v["shape"])
        changes = {"transmitted_load": v["load"] * 4.4482216152605, "speed_rpm": v["speed"]}
        case = relieved(self.case, relief, **changes)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            plain = relieved(self.case, NO_RELIEF, **changes).mesh_cycle()
            system = case.gear_system()
            cycle = case.mesh_cycle()
            response = steady_state(system, v["speed"])
        notes = sorted({str(c.message) for c in caught if issubclass(c.category, ConvergenceWarning)})
        return {"relief": relief, "plain": plain, "cycle": cycle, "response": response, "notes": notes}

    def draw(self, result) -> str:
        relief, plain, cycle, response = result["relief"], result["plain"], result["cycle"], result["response"]
        cycles = {"no relief": plain} if relief.amount == 0 else {"no relief": plain, relief.label(): cycle}
        plotting.draw_quiet_transmission_error(self.axes["transmission_error"], cycles)
        self.axes["transmission_error"].set_title("loaded static transmission error", fontsize=10)
        plotting.draw_pair_loads(self.axes["dynamic_load"], response, cycle)
        self.axes["dynamic_load"].set_title(f"dynamic load over a mesh cycle at {response.speed_rpm:g} rpm", fontsize=10)
        micro = INCH * 1e-6
        rows = [
            ("static TE, p-p", f"{cycle.transmission_error_peak_to_peak / micro:.0f} µin (none: {plain.transmission_error_peak_to_peak / micro:.0f})"),
            ("dynamic factor", f"{response.dynamic_factor:.3f} (from static)"),
            ("teeth separate", "yes" if response.separated else "no"),
            ("relief", f"{relief.amount * 1e6:.1f} µm" if relief.amount else "none"),
        ]
        body = "".join(f"<tr><td style='white-space:nowrap'>{a}</td><td style='text-align:right'>{b}</td></tr>" for a, b in rows)
        notes = "".join(f"<p style='color:#b00020;font-size:85%'>&#9888; {html.escape(n)}</p>" for n in result["notes"])
        return f"<table class='gearlib-readout'>{body}</table>{notes}"


def quiet_gears_explorer(case=None) -> QuietGearsExplorer:
    """Build the quiet-gears chapter's explorer (see :class:`QuietGearsExplorer`); default case nasa-gear-noise-rig."""
    return QuietGearsExplorer(case)
