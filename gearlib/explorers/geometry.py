"""The geometry chapter's explorer (report §II.2, Figure II.13)."""

from __future__ import annotations

import ipywidgets as w
import matplotlib.pyplot as plt
import numpy as np

from .. import figures
from ..geometry import INCH, GearPair, SpurGear
from .base import SLIDER_STYLE, Explorer, make_slider, notes_html, two_columns

__all__ = ["PITCH_SYSTEMS", "pair_from_controls", "geometry_readout", "GeometryExplorer", "geometry_explorer"]


PITCH_SYSTEMS = ("diametral pitch", "module")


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


class GeometryExplorer(Explorer):
    """Live explorer of spur gear geometry (report §II.2, Figure II.13).

    Controls: ``teeth_pinion``, ``teeth_gear``, ``pitch_system``, ``pitch``,
    ``pressure_angle``, ``addendum``, ``shift_pinion``, ``shift_gear``,
    ``speed``.  The figure shows the meshing drawing, the pairs in contact
    and the sliding velocity; :attr:`pair` is the pair drawn last.
    See :class:`~gearlib.explorers.Explorer` for the other attributes.
    """

    name = "geometry"
    draws_in_place = True
    zone_slots = 7  # contact zones the drawings make room for: a contact ratio below 4 (more add shades)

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
        self._drawings = None  # the meshing, zones and sliding drawings of gearlib.figures, made at the first drawing
        self._finish(
            figure,
            lambda e: [
                e.controls["pitch_system"],
                two_columns(e, ("teeth_pinion", "teeth_gear", "pitch", "pressure_angle", "addendum"), ("shift_pinion", "shift_gear", "speed"), [e.readout]),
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
        if self.draws_in_place and self._drawings is not None:
            meshing, zones, sliding = self._drawings
            meshing.update(pair)
            zones.update(pair)
            sliding.update(pair, speed_rpm)
        else:
            slots = self.zone_slots
            self._drawings = (figures.draw_meshing_cycle(self.axes["mesh"], pair, zone_slots=slots, kind_slots=2),
                              figures.draw_contact_zones(self.axes["zones"], pair, zone_slots=slots),
                              figures.draw_sliding_velocity(self.axes["sliding"], pair, speed_rpm, zone_slots=slots))
        return geometry_readout(pair)


def geometry_explorer(pair: GearPair | None = None) -> GeometryExplorer:
    """Build the geometry chapter's explorer (see :class:`GeometryExplorer`)."""
    return GeometryExplorer(pair)
