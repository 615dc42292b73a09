"""The stiffness chapter's explorer (report §II.3-II.4, Figure II.14)."""

from __future__ import annotations

import ipywidgets as w
import matplotlib.pyplot as plt
import numpy as np

from .. import figures
from ..geometry import INCH, GearPair, SpurGear, max_root_fillet_radius
from .base import Explorer, make_slider, notes_html, two_columns

__all__ = ["StiffnessExplorer", "stiffness_explorer"]


class StiffnessExplorer(Explorer):
    """Live explorer of mesh stiffness and load sharing (report §II.3-II.4, Figure II.14).

    Controls: ``teeth_pinion``, ``teeth_gear``, ``diametral_pitch``,
    ``pressure_angle``, ``face_width`` [in], ``fillet_radius`` [times the
    module], ``load`` [lbf], ``tip_relief`` [micro-inch], ``spacing_error``
    [micro-inch].  :attr:`cycle` is the :class:`gearlib.mesh.MeshCycle` drawn
    last.  See :class:`~gearlib.explorers.Explorer` for the other attributes.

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
    draws_in_place = True
    pair_slots = 4  # two cycles of a contact ratio below 3 (the mesh model's limit): at most 4 tooth pairs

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
        # 4.6 in tall (460 px live), not 6.0: with its controls, readout and buttons the explorer was 1060 px
        # tall and did not fit a 900 px window (issue 27).
        figure = plt.figure(figsize=(9.5, 4.6))
        grid = figure.add_gridspec(2, 1, left=0.1, right=0.98, bottom=0.1, top=0.97, hspace=0.1)
        self.axes = {"stiffness": figure.add_subplot(grid[0])}
        self.axes["load"] = figure.add_subplot(grid[1], sharex=self.axes["stiffness"])
        self._drawing = None  # the figures.StiffnessDrawing, made at the first drawing
        self._finish(
            figure,
            lambda e: [
                two_columns(e, ("teeth_pinion", "teeth_gear", "diametral_pitch", "pressure_angle", "face_width"), ("fillet_radius", "load", "tip_relief", "spacing_error"), [e.readout]),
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
        from ..mesh import mesh_cycle
        from ..modification import symmetric_tip_relief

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
        if self.draws_in_place and self._drawing is not None:
            self._drawing.update(cycle)
        else:
            self._drawing = figures.draw_stiffness_and_load_sharing(self.axes["stiffness"], self.axes["load"], cycle, cycles=2,
                                                                    pair_slots=self.pair_slots)
            self.axes["stiffness"].tick_params(labelbottom=False)
        k = cycle.mesh_stiffness / figures.LBF_PER_IN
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
