"""The quiet-gears chapter's explorer (beyond the report, chapter 8): tip relief."""

from __future__ import annotations

import html
import warnings

import ipywidgets as w
import matplotlib.pyplot as plt
import numpy as np

from .. import figures
from ..geometry import INCH
from .base import SLIDER_LAYOUT, SLIDER_STYLE, Explorer, make_slider, two_columns

__all__ = ["QuietGearsExplorer", "quiet_gears_explorer"]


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
    draws_in_place = True  # the two panels' curves are made at the first drawing and updated after (issue 26)

    may_be_slow = True  # one steady state a redraw: 0.02-0.1 s, more where the teeth separate on a busy machine

    def __init__(self, case=None):
        from ..case import load_case
        from ..modification import active_profile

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
        self._drawings = None  # (QuietTransmissionErrorDrawing, PairLoadsDrawing), made at the first drawing
        figure = plt.figure(figsize=(11, 4.6))
        grid = figure.add_gridspec(1, 2, left=0.07, right=0.98, bottom=0.13, top=0.93, wspace=0.22)
        self.axes = {"transmission_error": figure.add_subplot(grid[0]), "dynamic_load": figure.add_subplot(grid[1])}
        self._finish(figure, lambda e: [two_columns(e, ("tip_relief", "start", "shape"), ("load", "speed"), [e.readout])])

    @property
    def response(self):
        """The dynamic response drawn last, or None."""
        return None if self.result is None else self.result["response"]

    def compute(self, v: dict):
        """The relieved and unrelieved static cycles at the load, and one steady state at the speed."""
        from ..dynamics import ConvergenceWarning, steady_state
        from ..quiet import NO_RELIEF, TipRelief, relieved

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
        if self._drawings is None or not self.draws_in_place:  # (on panels just cleared)
            self._drawings = (figures.draw_quiet_transmission_error(self.axes["transmission_error"], cycles),
                              figures.draw_pair_loads(self.axes["dynamic_load"], response, cycle))
        else:
            transmission_error, pair_loads = self._drawings
            transmission_error.update(cycles)
            pair_loads.update(response, cycle)
        self.axes["transmission_error"].set_title("loaded static transmission error", fontsize=10)
        self.axes["dynamic_load"].set_title(f"dynamic load over a mesh cycle at {response.speed_rpm:g} rpm", fontsize=10)
        micro = INCH * 1e-6
        rows = [
            ("static TE, p-p", f"{cycle.transmission_error_peak_to_peak / micro:.0f} µin (none: {plain.transmission_error_peak_to_peak / micro:.0f})"),
            ("dynamic factor", f"{response.dynamic_factor:.3f} (from static)"),
            ("teeth separate", "yes" if response.separated else "no"),
            ("relief", f"{relief.amount / micro:.0f} µin" if relief.amount else "none"),  # in the slider's unit
        ]
        body = "".join(f"<tr><td style='white-space:nowrap'>{a}</td><td style='text-align:right'>{b}</td></tr>" for a, b in rows)
        notes = "".join(f"<p style='color:#b00020;font-size:85%'>&#9888; {html.escape(n)}</p>" for n in result["notes"])
        return f"<table class='gearlib-readout'>{body}</table>{notes}"


def quiet_gears_explorer(case=None) -> QuietGearsExplorer:
    """Build the quiet-gears chapter's explorer (see :class:`QuietGearsExplorer`); default case nasa-gear-noise-rig."""
    return QuietGearsExplorer(case)
