"""ipywidgets explorers for the chapter notebooks.

Each builder returns a handle object that holds its controls, its readout
and its matplotlib figure, so tests can set a slider and read back the
figure's data or the readout text with no kernel and no browser.
The computation lives in the numerical modules of gearlib and the drawing
in :mod:`gearlib.figures`; the explorers only wire controls to them.

One module per chapter holds its explorer and its builder:
:mod:`~gearlib.explorers.geometry` (``geometry_explorer``),
:mod:`~gearlib.explorers.stiffness`, :mod:`~gearlib.explorers.lubrication`,
:mod:`~gearlib.explorers.dynamics`, :mod:`~gearlib.explorers.study`,
:mod:`~gearlib.explorers.comparison` and :mod:`~gearlib.explorers.quiet`
(``quiet_gears_explorer``).  They share :mod:`~gearlib.explorers.base`
(the :class:`Explorer` base class, threading and busy state, the memo of
speed sweeps), :mod:`~gearlib.explorers.controls` (the sliders and the
columns they fill) and :mod:`~gearlib.explorers.rendering` (the Agg canvas,
the PNG encoder, the static players).  Every public name is importable from
this package.

Redraws stay live (issue 13): a change from the browser is computed in a
worker thread, changes that come meanwhile are coalesced into one, a slow
explorer says that it is computing, and the explorers that solve speed
sweeps remember them (:class:`SweepingExplorer`).  Time them with
``benchmarks/bench_widgets.py``.
"""

from .rendering import show_figure, LIVE_PNG_COMPRESSION, agg_canvas, encode_png, StaticPlayer
from .base import (run_in_thread_from_browser, LRU, notes_html, SLIDER_STYLE, SLIDER_LAYOUT, make_slider, option_values, speed_range_slider, BUSY_SECONDS,
                   STATUS_CLASS, STATUS_IDLE, BUSY_STATUS, BUSY_CLASS, BUSY_READOUT_CLASS, BUSY_STYLE, status_html, COLUMN_MIN_WIDTH, EXPLORER_CLASS, RANGE_CLASS, EXPLORER_STYLE, LIVE_RC, Explorer,
                   two_columns, SolverCall, SweepingExplorer)
from .geometry import PITCH_SYSTEMS, pair_from_controls, geometry_readout, GeometryExplorer, geometry_explorer
from .stiffness import StiffnessExplorer, stiffness_explorer
from .lubrication import LubricationExplorer, lubrication_explorer
from .dynamics import DynamicsExplorer, dynamics_explorer
from .study import PEAK_TIE_TOLERANCE, STUDY_SLIDERS, parameter_label, readout_peaks, study_base_value, StudyExplorer, study_explorer
from .comparison import ComparisonExplorer, comparison_explorer
from .quiet import QuietGearsExplorer, quiet_gears_explorer

__all__ = [
    "show_figure",
    "LIVE_PNG_COMPRESSION",
    "agg_canvas",
    "encode_png",
    "StaticPlayer",
    "run_in_thread_from_browser",
    "LRU",
    "notes_html",
    "SLIDER_STYLE",
    "SLIDER_LAYOUT",
    "make_slider",
    "option_values",
    "speed_range_slider",
    "BUSY_SECONDS",
    "STATUS_CLASS",
    "STATUS_IDLE",
    "BUSY_STATUS",
    "BUSY_CLASS",
    "BUSY_READOUT_CLASS",
    "BUSY_STYLE",
    "status_html",
    "COLUMN_MIN_WIDTH",
    "EXPLORER_CLASS",
    "RANGE_CLASS",
    "EXPLORER_STYLE",
    "LIVE_RC",
    "Explorer",
    "two_columns",
    "SolverCall",
    "SweepingExplorer",
    "PITCH_SYSTEMS",
    "pair_from_controls",
    "geometry_readout",
    "GeometryExplorer",
    "geometry_explorer",
    "StiffnessExplorer",
    "stiffness_explorer",
    "LubricationExplorer",
    "lubrication_explorer",
    "DynamicsExplorer",
    "dynamics_explorer",
    "STUDY_SLIDERS",
    "PEAK_TIE_TOLERANCE",
    "parameter_label",
    "readout_peaks",
    "study_base_value",
    "StudyExplorer",
    "study_explorer",
    "ComparisonExplorer",
    "comparison_explorer",
    "QuietGearsExplorer",
    "quiet_gears_explorer",
]
