"""The lubrication chapter's explorer (report §II.5, Figures II.17-II.20)."""

from __future__ import annotations

import html

import ipywidgets as w
import matplotlib.pyplot as plt
import numpy as np

from .. import figures
from ..geometry import INCH, GearPair, SpurGear
from .base import SLIDER_LAYOUT, SLIDER_STYLE, Explorer, make_slider, notes_html, two_columns

FRICTION_MODEL_NAMES = {"buckingham": "Buckingham", "benedict-kelley": "Benedict-Kelley", "constant": "constant",
                        "none": "none (frictionless)"}
"""The friction models as the explorer's dropdown names them (the values are :data:`gearlib.lubrication.FRICTION_MODELS`)."""

__all__ = ["FRICTION_MODEL_NAMES", "LubricationExplorer", "lubrication_explorer"]


def _signed(value: float) -> str:
    """``value`` to 3 significant digits with a true minus sign (U+2212), which no reader takes for a dash."""
    return f"{value:.3g}".replace("-", "\u2212")


class LubricationExplorer(Explorer):
    """Live explorer of film thickness, regime and friction (report §II.5, Figures II.17-II.20).

    Controls: ``speed`` [rpm], ``load`` [lbf], ``viscosity`` [mPa s],
    ``pressure_viscosity`` [1/GPa], ``roughness`` [micro-inch AA, both
    gears] and ``model``.  :attr:`lubrication` is the
    :class:`gearlib.lubrication.LubricationCycle` drawn last.
    """

    name = "lubrication"
    draws_in_place = True

    def __init__(self, pair: GearPair | None = None, transmitted_load: float = 1000.0 * 4.4482216152605, speed_rpm: float = 1000.0, lubricant=None):
        from ..lubrication import DEFAULT_LUBRICANT, FRICTION_MODELS, lubricant_preset

        self.pair = pair or GearPair(SpurGear.from_diametral_pitch(36, 8, name="pinion"), SpurGear.from_diametral_pitch(36, 8))
        oil = lubricant or lubricant_preset(DEFAULT_LUBRICANT)
        slider = make_slider
        self.controls = {
            "speed": w.FloatLogSlider(value=speed_rpm, base=10, min=2, max=np.log10(30000), step=0.05, description="pinion speed [rpm]", readout_format=".4g", style=SLIDER_STYLE, layout=w.Layout(**SLIDER_LAYOUT), continuous_update=False),
            "load": slider(w.FloatSlider, "load [lbf]", round(transmitted_load / 4.4482216152605, 1), 50.0, 10000.0, 50.0),
            "viscosity": w.FloatLogSlider(value=oil.viscosity * 1e3, base=10, min=0, max=np.log10(300), step=0.02, description="viscosity [mPa s]", readout_format=".3g", style=SLIDER_STYLE, layout=w.Layout(**SLIDER_LAYOUT), continuous_update=False),
            "pressure_viscosity": slider(w.FloatSlider, "alpha [1/GPa]", round(oil.pressure_viscosity * 1e9, 2), 5.0, 35.0, 0.5),
            "roughness": slider(w.FloatSlider, "roughness [µin AA]", 16.0, 2.0, 64.0, 1.0),
            "model": w.Dropdown(options=[(FRICTION_MODEL_NAMES.get(m, m), m) for m in FRICTION_MODELS], value="benedict-kelley", description="friction model", style=SLIDER_STYLE, layout=w.Layout(**SLIDER_LAYOUT)),
        }
        figure = plt.figure(figsize=(9.5, 6.0))
        grid = figure.add_gridspec(2, 1, left=0.1, right=0.9, bottom=0.08, top=0.95, hspace=0.3)
        self.axes = {"friction": figure.add_subplot(grid[0]), "film": figure.add_subplot(grid[1])}
        self._twin = self.axes["film"].twinx()  # the lambda scale, cleared before the first drawing, then updated
        self._drawings = None  # (figures.FrictionDrawing, figures.FilmDrawing), made at the first drawing
        self._cycle_cache = {}
        self._finish(figure, lambda e: [two_columns(e, ("speed", "load", "viscosity"), ("pressure_viscosity", "roughness", "model"), [e.readout])])

    @property
    def lubrication(self):
        """The lubrication cycle drawn last, or None."""
        return None if self.result is None else self.result[0]

    def compute(self, v: dict):
        import warnings

        from ..lubrication import Lubricant, ValidityWarning, lubrication_cycle
        from ..mesh import mesh_cycle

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
        if self.draws_in_place and self._drawings is not None:
            for drawing in self._drawings:
                drawing.update(lub)
        else:
            self._twin.clear()
            self._drawings = (figures.draw_friction_along_path(self.axes["friction"], lub),
                              figures.draw_film_along_path(self.axes["film"], lub, twin=self._twin))
        self.axes["friction"].set_ylim(0, max(0.12, float(lub.friction_coefficient.max()) * 1.15))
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
