"""The explorers' common base: controls, readout, one figure, and redraws that stay live.

:class:`Explorer` wires controls to a computation and a drawing, runs a
browser's change in a worker thread, coalesces changes that come while it
computes (issue 13), shows that it is computing, saves its figure and
curves, and precomputes static players for the book.
:class:`SweepingExplorer` adds the memo of speed sweeps the study and
comparison explorers share.  The drawing itself is in :mod:`gearlib.figures`
and the fast rendering in :mod:`gearlib.explorers.rendering`.
"""

from __future__ import annotations

import dataclasses
import gc
import html
import math
import re
import tempfile
import threading
import time
import warnings
from collections import OrderedDict
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import ipywidgets as w
import matplotlib.pyplot as plt
import numpy as np

from .. import figures
from ..geometry import GearInputError, GeometryWarning
from .controls import (COLUMN_MIN_WIDTH, RANGE_CLASS, SLIDER_LAYOUT, SLIDER_STYLE, make_slider, option_values, speed_range_slider,
                       two_columns)
from .rendering import LIVE_PNG_COMPRESSION, StaticPlayer, agg_canvas, encode_png, show_figure

__all__ = [
    "run_in_thread_from_browser", "LRU", "notes_html", "SLIDER_STYLE", "SLIDER_LAYOUT", "make_slider", "option_values",
    "speed_range_slider", "BUSY_SECONDS", "STATUS_CLASS", "STATUS_IDLE", "BUSY_STATUS", "BUSY_CLASS",
    "BUSY_READOUT_CLASS", "BUSY_STYLE", "status_html", "COLUMN_MIN_WIDTH",
    "EXPLORER_CLASS", "RANGE_CLASS", "EXPLORER_STYLE", "LIVE_RC", "Explorer", "two_columns", "SolverCall",
    "SweepingExplorer"
]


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


def notes_html(notes) -> str:
    """Warning notes (a pair's :attr:`~gearlib.geometry.GearPair.notes`, a model's validity notes) as readout HTML."""
    return "".join(f"<p style='color:#8a6d00;font-size:85%'>&#9888; {html.escape(n)}</p>" for n in notes)


# A redraw that took longer than this shows, the next time, that it is computing. [s]
BUSY_SECONDS = 0.2
# The status line above the figure always holds one line, so that it keeps its height whether the explorer
# computes or not, and the figure below it does not move (issue 27: it moved by 28-112 px several times a
# redraw when the line appeared and the readout was replaced by one "computing" line).
STATUS_CLASS = "gearlib-status"
STATUS_IDLE = f"<span class='{STATUS_CLASS}'>&nbsp;</span>"
BUSY_STATUS = f"<span class='{STATUS_CLASS} gearlib-computing'>&#8987; computing&hellip; (the figure shows the previous values)</span>"
# While computing, the figure is dimmed and the readout greyed (its content, and so its height, kept): the
# classes go on the output and the readout, the rules are in EXPLORER_STYLE.
BUSY_CLASS = "gearlib-busy"
BUSY_READOUT_CLASS = "gearlib-busy-readout"
BUSY_STYLE = (f".{BUSY_CLASS} {{opacity: 0.45; transition: opacity 0.1s}}"
              f".{BUSY_READOUT_CLASS} {{color: #777}}"
              f".{STATUS_CLASS} {{display: block; white-space: nowrap; overflow: hidden; text-overflow: ellipsis}}"
              ".gearlib-computing {color: #555}")
"""The CSS rules of the busy state (part of :data:`EXPLORER_STYLE`)."""


def status_html(text: str) -> str:
    """The status line saying ``text`` (HTML), on one line like :data:`STATUS_IDLE` and :data:`BUSY_STATUS`."""
    return f"<span class='{STATUS_CLASS} gearlib-computing'>&#8987; {text}</span>"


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


EXPLORER_CLASS = "gearlib-explorer"
EXPLORER_STYLE = (
    "<style>"
    # a slider's value is never cut ("1000.00 - 1" for a speed range): the readout takes the width it needs
    f".{EXPLORER_CLASS} .widget-readout {{max-width: none; min-width: 4em; overflow: visible}}"
    f".{RANGE_CLASS} .widget-readout {{min-width: 7.5em}}"
    # the readout table: a gap between each name and its value
    ".gearlib-readout td + td {padding-left: 1em}"
    + BUSY_STYLE +
    "</style>"
)
"""CSS every explorer carries (in JupyterLab and in the static book), in an HTML widget of its own."""


LIVE_RC = {"axes.titley": 1.0}
"""matplotlib settings while an explorer draws: titles at the top of their panel, not placed above the tick labels."""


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
    "computing..." above its dimmed figure and greys its readout meanwhile,
    without changing the height of either (:meth:`_show_busy`).

    Attributes
    ----------
    controls : dict of ipywidgets.Widget
        The sliders and buttons, by name.
    readout : ipywidgets.HTML
        Numbers for the current state, or the reason there is no result.
    status : ipywidgets.HTML
        Above the figure: "computing..." while a redraw runs, else a blank
        line of the same height (:data:`STATUS_IDLE`).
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
    draws_in_place = False  # True where draw() updates artists built at the first drawing instead of drawing on cleared panels

    def _finish(self, figure, layout_rows) -> None:
        self.figure = figure
        plt.close(figure)  # shown through the Output widget only
        self.readout = w.HTML()
        self.status = w.HTML(STATUS_IDLE)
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
        self._message_texts = {}  # panel -> its message text (_show_message)
        self._hidden_by_message = []  # the artists a message hides
        with plt.rc_context(LIVE_RC):  # the panels' titles at a fixed height from the first drawing
            for ax in self.axes.values():
                ax.clear()
        for control in self.controls.values():
            control.observe(self._on_change, names="value")
        if self.may_be_slow:
            # A redraw solves the dynamics: load the compiled period map now (0.5 s), not in the first
            # redraw whose teeth separate.
            from ..dynamics.kernel import warm_up

            warm_up()
        self.save_buttons = self._save_buttons()
        self.widget = w.VBox([w.HTML(EXPLORER_STYLE), *layout_rows(self), self.status, self.output, self.save_buttons])
        self.widget.add_class(EXPLORER_CLASS)
        self.update()

    def _save_buttons(self) -> w.HBox:
        saved = w.HTML()
        said = {}  # kind -> the last message about saving it: a PNG's confirmation stays when a CSV is saved after it

        def clicked(save, kind):
            def on_click(_button):
                try:
                    path = save()
                except OSError as exc:  # a read-only folder: say so, keep the explorer alive
                    said[kind] = f"<span style='color:#b00020'>could not save the {kind}: {html.escape(str(exc))}</span>"
                else:
                    said[kind] = f"saved the {kind} as <code>{html.escape(str(path))}</code>"
                said[kind] = said.pop(kind)  # the latest last
                saved.value = "<br>".join(said.values())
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
        point (hidden curves are left out, and the points that only separate
        two pieces of one line, NaN in x and y): a student can plot it again
        or compare it with a measurement.

        Returns
        -------
        pandas.DataFrame
        """
        import pandas as pd

        rows = []
        for name, ax in self.axes.items():
            panel = ax.get_title() or name
            for k, line in enumerate(line for line in ax.get_lines() if line.get_visible()):  # (not a drawing's unused lines)
                x, y = (np.asarray(v, dtype=float) for v in line.get_data())
                if x.size == 0:
                    continue
                if x.shape == y.shape:  # no row for a NaN point that only separates two pieces of one line
                    piece = ~(np.isnan(x) & np.isnan(y))
                    x, y = x[piece], y[piece]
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
        self.status.value = status_html(self.refine_status)
        try:
            with _COMPUTE_LOCK:
                refined, _ = self._refined(values, self.result)
                with self._state_lock:
                    stale = self._latest is not None
                if refined is not None and not stale:
                    self.refinements += 1
                    self._show(refined, "", count=False)
        finally:
            self.status.value = STATUS_IDLE

    def _complete(self, values: dict) -> tuple:
        """:meth:`_attempt`, refined where :meth:`refine` gives more: what a frame of a static player shows."""
        result, message = self._attempt(values)
        if result is not None:
            refined, _ = self._refined(values, result)
            result = result if refined is None else refined
        return result, message

    def _show_busy(self, busy: bool) -> None:
        """Put up (or take down) the "computing..." status, the greyed readout and the dimmed figure.

        Nothing changes size: the status line holds one line in both states
        (:data:`STATUS_IDLE`, :data:`BUSY_STATUS`), and the readout keeps its
        content, greyed by a class (:data:`BUSY_READOUT_CLASS`).
        """
        if busy:
            self.status.value = BUSY_STATUS
            self.readout.add_class(BUSY_READOUT_CLASS)
            self.output.add_class(BUSY_CLASS)
        else:
            self.status.value = STATUS_IDLE
            self.readout.remove_class(BUSY_READOUT_CLASS)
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

        An explorer that draws in place (:attr:`draws_in_place`) builds its
        artists at its first drawing and then updates their data, texts and
        limits (:meth:`draw`); a message hides them and shows one text per
        panel instead (:meth:`_show_message`), and the next result shows
        them again.  Other explorers' panels are cleared and drawn anew.
        Titles are drawn at a fixed height (``axes.titley``, :data:`LIVE_RC`):
        matplotlib's automatic title placement measures every tick label of
        the panel at each draw.  ``count`` adds the drawing to
        :attr:`redraws` (a refinement's does not).
        """
        with plt.rc_context(LIVE_RC):
            if not self.draws_in_place:
                for ax in self.axes.values():
                    ax.clear()
            self.result, self.message = result, message
            if result is None:
                self.readout.value = f"<p style='color:#b00020'><b>No valid gear pair:</b> {html.escape(self.message)}</p>"
                self._show_message("no valid gear pair:\n" + _wrap(self.message))
            else:
                self._show_message(None)
                self.readout.value = self.draw(result)
        self.redraws += count
        if self._show_output:
            self._publish()

    def _show_message(self, text: str | None) -> None:
        """Show ``text`` alone in every panel, or (``None``) take the message down and show the drawing again.

        The message is one text per panel, made once; the panel's other
        artists (and its axis, spines and background) are hidden while it
        shows, and exactly those are shown again after it.
        """
        if text is None:
            for artist in self._hidden_by_message:
                artist.set_visible(True)
            self._hidden_by_message = []
            for ax, note in self._message_texts.items():
                note.set_visible(False)
                ax.set_axis_on()
            return
        for ax in self.axes.values():
            note = self._message_texts.get(ax)
            if note is None or note.axes is not ax:  # (a cleared panel lost it)
                note = ax.text(0.5, 0.5, "", ha="center", va="center", transform=ax.transAxes, color="#b00020",
                               fontsize=figures.FONT_SMALL)
                self._message_texts[ax] = note
            hidden = [a for a in ax.get_children() if a is not note and a.get_visible() and a not in (ax.xaxis, ax.yaxis, ax.patch)
                      and a not in ax.spines.values()]
            for artist in hidden:
                artist.set_visible(False)
            self._hidden_by_message += hidden
            note.set_text(text)
            note.set_visible(True)
            ax.set_axis_off()

    def render_png(self) -> bytes:
        """The figure as the PNG the explorer shows (at the figure's resolution, its own fixed margins).

        Drawn once by Agg, without ``bbox_inches="tight"`` (which Jupyter's
        inline display of a figure uses, and which draws the figure twice),
        and encoded by :func:`~gearlib.explorers.encode_png` at zlib level
        :data:`~gearlib.explorers.LIVE_PNG_COMPRESSION`: a live image is shown once, and
        matplotlib's encoder (Pillow's, which tries five row filters and
        compresses at level 6) costs a third of the redraw for 7 % less data.
        The garbage collector waits meanwhile (:class:`_DeferredCollection`).
        """
        canvas = agg_canvas(self.figure)
        with _COLLECTION_DEFERRED:
            canvas.draw()
        return encode_png(np.asarray(canvas.buffer_rgba()), LIVE_PNG_COMPRESSION)

    def _publish(self) -> None:
        """Show the figure in the output, where there is a Jupyter display."""
        from IPython import get_ipython

        if get_ipython() is not None:
            show_figure(self.output, self.render_png())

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


def _wrap(text: str, width: int = 48) -> str:
    import textwrap

    return "\n".join(textwrap.wrap(text, width))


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
        from ..study import speed_sweep, sweep_stages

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
