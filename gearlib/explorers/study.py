"""The parametric study's explorer (report §III.3, Figures III.4, III.7-III.11)."""

from __future__ import annotations

import warnings

import ipywidgets as w
import matplotlib.pyplot as plt
import numpy as np

from .. import figures
from .base import SLIDER_LAYOUT, SLIDER_STYLE, SweepingExplorer, make_slider, speed_range_slider, two_columns

__all__ = ["STUDY_SLIDERS", "PEAK_TIE_TOLERANCE", "parameter_label", "readout_peaks", "study_base_value", "StudyExplorer",
           "study_explorer"]


STUDY_SLIDERS = {
    # parameter: (description, min, max, step, scale from the slider to SI)
    "transmitted_load": ("load [lbf]", 100.0, 5000.0, 100.0, 4.4482216152605),
    "mesh_damping_ratio": ("mesh damping ratio", 0.01, 0.3, 0.01, 1.0),  # not 0: see DynamicsExplorer
    "tooth_stiffness_scale": ("tooth stiffness x", 0.5, 2.0, 0.05, 1.0),
    "gear_inertia_scale": ("gear inertia x", 0.25, 2.0, 0.05, 1.0),
    "shaft_stiffness": ("shaft stiffness [lb in/rad]", 1000.0, 50000.0, 1000.0, 4.4482216152605 * 0.0254),
    "diametral_pitch": ("diametral pitch [1/in]", 4.0, 16.0, 1.0, 1.0),
}


PEAK_TIE_TOLERANCE = 0.01
"""Relative difference of two peaks' dynamic factors (then of their prominences) within which the readout
takes them as tied and names by the next rule (:func:`readout_peaks`). [-]"""


def parameter_label(parameter: str, value: float) -> str:
    """A study parameter and its slider value as a reader says them: "mesh damping ratio 0.10", "load 1000 lbf".

    Parameters
    ----------
    parameter : str
        One of :data:`STUDY_SLIDERS`.
    value : float
        The slider's value, in the units of its description.
    """
    description = STUDY_SLIDERS[parameter][0]
    name, _, unit = description.partition(" [")
    unit = unit.rstrip("]")
    step = STUDY_SLIDERS[parameter][3]
    decimals = max(0, -int(np.floor(np.log10(step) + 1e-9)))  # the slider step's digits: 0.01 -> 2
    number = f"{value:.{decimals}f}"
    if name.endswith(" x"):  # a scale of the base case's value: "tooth stiffness × 1.50"
        return f"{name[:-2]} × {number}"
    return f"{name} {number}" + (f" {unit}" if unit else "")


def _first_of(candidates, height, prominence, speed, near, tolerance):
    """The candidate (an index) with the largest height; within ``tolerance`` of it, the most prominent; within
    ``tolerance`` of that, the nearest to the speed ``near``."""
    top = max(height[k] for k in candidates)
    tied = [k for k in candidates if height[k] >= top * (1 - tolerance)]
    most = max(prominence[k] for k in tied)
    tied = [k for k in tied if prominence[k] >= most * (1 - tolerance)]
    return min(tied, key=lambda k: (abs(speed[k] - near), speed[k]))


def readout_peaks(sweep, tolerance: float = PEAK_TIE_TOLERANCE, prominence: float = 0.02) -> dict:
    """The main and the parametric resonance the study explorer's readout names, from what its figure draws.

    Only the speeds whose envelope solution is what the gears settle on
    (:attr:`gearlib.study.SweepResult.attracting`) count, in speed order:
    the figure draws those, and a solution flagged not stable is not read
    out (issue 27 found, on an earlier build, "parametric resonance 1250
    rpm, DF 5.195" at a mesh damping ratio of 0.01: a swept-down value
    flagged not stable that the figure hides, beside curves near 2.2).  The peaks are their
    local maxima of at least ``prominence`` (:func:`gearlib.study.prominent_maxima`).
    The main resonance is the highest, the parametric the highest of the
    others between 0.3 and 0.7 of its speed (as
    :func:`gearlib.study.find_resonance_peaks`, report §III.3.1).  Peaks
    whose dynamic factors lie within ``tolerance`` (relative) are a tie,
    decided by the larger prominence, then (prominences within
    ``tolerance``) by the speed nearest to half the main resonance's (for
    the main one, the lower speed): so the name does not flip between two
    nearly equal peaks when the speed grid moves (two peaks 0.002 apart
    took turns as the parametric resonance, 2960 and 1464 rpm, as the upper
    speed moved by 100 rpm).

    Parameters
    ----------
    sweep : gearlib.study.SweepResult
        The sweep drawn.
    tolerance : float
        Relative tie tolerance. [-]
    prominence : float
        Least prominence of a peak. [-]

    Returns
    -------
    dict
        ``{"main": Peak or None, "parametric": Peak or None}``
        (:class:`gearlib.study.Peak`).
    """
    from ..study import Peak, peak_prominence, prominent_maxima

    keep = np.asarray(sweep.attracting, dtype=bool) & np.isfinite(sweep.dynamic_factor)
    order = np.argsort(sweep.speed_rpm[keep], kind="stable")
    speed, height = sweep.speed_rpm[keep][order], sweep.dynamic_factor[keep][order]
    found = {"main": None, "parametric": None}
    if speed.size < 3:
        return found
    padded = np.concatenate([[-np.inf], height, [-np.inf]])
    maxima = prominent_maxima(padded, prominence)
    if maxima.size == 0:
        return found
    prominences = {int(m) - 1: peak_prominence(padded, int(m)) for m in maxima}
    candidates = list(prominences)
    main = _first_of(candidates, height, prominences, speed, -np.inf, tolerance)
    found["main"] = Peak(float(speed[main]), float(height[main]), "main")
    window = [k for k in candidates if k != main and 0.3 <= speed[k] / speed[main] <= 0.7]
    if window:
        k = _first_of(window, height, prominences, speed, 0.5 * speed[main], tolerance)
        found["parametric"] = Peak(float(speed[k]), float(height[k]), "parametric")
    return found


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
    from ..study import check_parameter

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
    :class:`~gearlib.explorers.SweepingExplorer` for the memo of sweeps.
    """

    name = "study"
    draws_in_place = True  # both sweeps' artists and the legend are made at the first drawing and updated after (issue 26)

    def __init__(self, case=None, points: int = 100):
        from ..case import load_case
        from ..study import PARAMETERS

        self.case = case or load_case("nasa-baseline")
        self._init_sweeps(points)
        self.controls = {
            "speeds": speed_range_slider((1000.0, 14000.0)),
            # named as a reader says them ("mesh damping ratio"); the value is the parameter's name in gearlib.study
            "parameter": w.Dropdown(options=[(STUDY_SLIDERS[p][0].partition(" [")[0].removesuffix(" x"), p) for p in PARAMETERS],
                                    value="mesh_damping_ratio", description="parameter", style=SLIDER_STYLE, layout=w.Layout(**SLIDER_LAYOUT)),
            # The range of the starting parameter, at the base case's value, as react sets them for any parameter
            # (issue 15: it started at 0.05 while the base case's damping is 0.10).
            "value": make_slider(w.FloatSlider, STUDY_SLIDERS["mesh_damping_ratio"][0], self.base_slider_value("mesh_damping_ratio"),
                                 *STUDY_SLIDERS["mesh_damping_ratio"][1:4]),
        }
        self._drawing = None  # (BranchesDrawing of the base case, of the varied case, LegendInPlace), made at the first drawing
        figure = plt.figure(figsize=(9.5, 4.6))
        grid = figure.add_gridspec(1, 1, left=0.08, right=0.98, bottom=0.12, top=0.95)
        self.axes = {"sweep": figure.add_subplot(grid[0])}
        self._finish(figure, lambda e: [two_columns(e, ("speeds", "parameter"), ("value",), [e.readout])])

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
        from ..study import vary

        self.solver_calls = []
        speeds = self._speeds(v)
        parameter, value = v["parameter"], v["value"]
        label = parameter_label(parameter, value)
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
        if self._drawing is None or not self.draws_in_place:  # (on a panel just cleared)
            self._drawing = (figures.draw_branches(ax, base, color="0.6", label="base case", lw=1.2, separation=False),
                             figures.draw_branches(ax, sweep, color="C0", label=sweep.label),
                             figures.LegendInPlace(ax, fontsize=figures.FONT_SMALL, loc="upper right"))
        else:
            self._drawing[0].update(base)
            self._drawing[1].update(sweep, sweep.label)
        ax.set_xlabel("pinion speed [rpm]")
        ax.set_ylabel("dynamic factor")
        ax.set_yscale("linear")
        figures.dynamic_factor_scale(ax, [base.dynamic_factor, sweep.dynamic_factor])
        self._drawing[2].update()
        # The same rows in every state (the quick result, the refined one, while computing), so that the readout
        # keeps its height and the figure below it does not move: one row for the bands, one for the sweep down.
        peaks = readout_peaks(sweep)
        rows = [(f"{kind} resonance", "none found" if p is None else f"{p.speed_rpm:.0f} rpm, DF {p.dynamic_factor:.3f}")
                for kind, p in peaks.items()]
        bands = ", ".join(f"{low:.0f}-{high:.0f}" for low, high in sweep.bands)
        rows.append(("two solutions", "<i>sweeping down&hellip;</i>" if rest is not None else (f"{bands} rpm" if bands else "none")))
        rows.append(("speeds solved", f"{sweep.speed_rpm.size}{' x 2 directions' if sweep.direction == 'both' else ''} ({int((~sweep.converged).sum())} not converged)"))
        rows.append(self._solver_row(calls))
        body = "".join(f"<tr><td>{a}</td><td style='text-align:right'>{b}</td></tr>" for a, b in rows)
        return f"<table class='gearlib-readout'>{body}</table>"


def study_explorer(case=None, points: int = 100) -> StudyExplorer:
    """Build the parametric study's explorer (see :class:`StudyExplorer`); default case nasa-baseline."""
    return StudyExplorer(case, points)
