"""The dynamics chapter's explorer (report §III.1, Figure III.3)."""

from __future__ import annotations

import dataclasses
import html
import warnings

import ipywidgets as w
import matplotlib.pyplot as plt

from .. import figures
from ..geometry import INCH
from .base import Explorer, make_slider, two_columns

__all__ = ["DynamicsExplorer", "dynamics_explorer"]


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

    draws_in_place = True
    curves = 4  # room for the solution from the static state and three others (more add curves)
    may_be_slow = True  # one steady state: 0.01-0.1 s, seconds at a low damping ratio on a busy machine

    def __init__(self, case=None):
        from ..case import load_case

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
        self._drawing = None  # the figures.DynamicLoadDrawing, made at the first drawing
        self._finish(figure, lambda e: [two_columns(e, ("speed", "load"), ("mesh_damping", "backlash"), [e.readout])])

    @property
    def response(self):
        """The dynamic response drawn last, or None."""
        return None if self.result is None else self.result[0]

    refine_status = "looking for other stable solutions (sweeping up and down to this speed)&hellip;"

    def compute(self, v: dict):
        """The solution from the static state: drawn at once; :meth:`refine` looks for the others."""
        from ..dynamics import ConvergenceWarning, steady_state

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
        from ..study import solutions_at

        from_static, static, notes, _, system = result
        return from_static, static, notes, solutions_at(system, values["speed"], from_static=from_static), system

    def draw(self, result) -> str:
        response, static, notes, solutions, _ = result
        others = [] if solutions is None else list(solutions.others)
        labels = [f"{response.speed_rpm:g} rpm, from the static state (DF {response.dynamic_factor:.2f})"]
        labels += [f"other stable solution, {how} (DF {other.dynamic_factor:.2f})" for other, how in others]
        responses = [response] + [other for other, _ in others]
        if self.draws_in_place and self._drawing is not None:
            self._drawing.update(responses, static, labels=labels)
        else:
            self._drawing = figures.draw_dynamic_load(self.axes["load"], responses, static, labels=labels, curves=self.curves)
        # one row for the other solutions whether they are sought, found or not: the readout keeps its height
        found = ", ".join(f"DF {other.dynamic_factor:.3f}" for other, _ in others) or "none"
        rows = [
            ("dynamic factor", f"{response.dynamic_factor:.3f}"),
            ("other stable solutions", "<i>looking&hellip;</i>" if solutions is None else found),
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
