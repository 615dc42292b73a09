"""Figures of the geometry chapter (report §II.2): the involute, the roll angle, two involutes in action,
the tooth load, the meshing cycle, the contact zones and the sliding velocity.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from ..geometry import INCH, GearPair, SpurGear
from .style import FONT_SMALL, ZONE_COLORS
from .in_place import autoscale_as_drawn, show_legend_entries

__all__ = [
    "ZONE_KINDS", "POINT_ORDER", "involute_from_tangency", "line_of_action_frame", "draw_involute",
    "figure_involute", "draw_roll_angle", "figure_roll_angle", "draw_involutes_in_action",
    "figure_involutes_in_action", "draw_tooth_load", "figure_tooth_load", "draw_meshing_cycle",
    "MeshingCycleDrawing", "draw_contact_zones", "ContactZonesDrawing", "figure_meshing_cycle", "draw_sliding_velocity",
    "SlidingVelocityDrawing", "figure_sliding_velocity"
]

ZONE_KINDS = {1: "single", 2: "double", 3: "triple"}  # 4 or more pairs (a contact ratio of 3 or more, drawn by the geometry only): "quadruple+"
POINT_ORDER = ("A", "B", "P", "C", "D")


def involute_from_tangency(center, base_radius, tangency_angle, roll, rolls):
    """Points of the involute whose generating line touches the base circle
    at ``tangency_angle`` when its roll angle is ``roll``.

    The string unwinds clockwise: the involute point at roll ``b`` is
    ``Rb u(phi) + Rb b t(phi)`` with ``phi = tangency_angle + roll - b``.

    Parameters
    ----------
    center : (2,) array_like
        Centre of the base circle. [m]
    base_radius : float
        Base radius. [m]
    tangency_angle : float
        Polar angle of the tangency point at roll ``roll``. [rad]
    roll : float
        Roll angle of the reference point. [rad]
    rolls : array_like
        Roll angles of the points to return. [rad]

    Returns
    -------
    x, y : ndarray
        Involute points. [m]
    """
    b = np.asarray(rolls, dtype=float)
    phi = tangency_angle + roll - b
    x = center[0] + base_radius * (np.cos(phi) - b * np.sin(phi))
    y = center[1] + base_radius * (np.sin(phi) + b * np.cos(phi))
    return x, y


def _circle(ax, center, radius, **kw):
    t = np.linspace(0, 2 * np.pi, 361)
    return ax.plot(center[0] + radius * np.cos(t), center[1] + radius * np.sin(t), **kw)[0]


def _fill_outline(ax, x, y, face, edge, label):
    """A filled outline, as ``ax.fill`` draws it, without updating the data limits.

    ``ax.fill`` walks every vertex of the polygon in Python to grow the data
    limits (half the time of a geometry explorer redraw's meshing drawing);
    the drawing sets its limits itself.
    """
    from matplotlib.patches import Polygon

    patch = Polygon(np.column_stack([x, y]), closed=True, facecolor=face, edgecolor=edge, lw=1, label=label)
    ax.add_artist(patch)  # clipped to the axes, listed in ax.patches (and so in the legend)
    return patch


def line_of_action_frame(pair: GearPair):
    """Tangency points and direction of the line of action in the drawing frame.

    The pinion centre is at the origin and the gear centre at ``(0, a)``;
    the pinion turns counter-clockwise and drives with its left flank, so
    the line of action runs from ``T1`` (right of the centre line, on the
    pinion's base circle) up to the left to ``T2``.

    Returns
    -------
    t1 : ndarray
        Tangency point on the pinion's base circle. [m]
    direction : ndarray
        Unit vector from ``T1`` towards ``T2``. [-]
    """
    alpha = pair.operating_pressure_angle
    t1 = pair.pinion.base_radius * np.array([np.sin(alpha), np.cos(alpha)])
    return t1, np.array([-np.cos(alpha), np.sin(alpha)])


# ---------------------------------------------------------------------------
# Figure II.3 and II.5: the involute
# ---------------------------------------------------------------------------


def draw_involute(ax, base_radius: float = 1.0, roll: float = 0.9, legend_loc: str | None = "lower left"):
    """Draw Figure II.3: an involute, its base circle and the generating line.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target axes.
    base_radius : float
        Base radius (arbitrary length unit). [-]
    roll : float
        Roll angle ``beta`` of the marked point. [rad]
    legend_loc : str or None
        Where the legend goes (matplotlib's ``loc``); None draws none (the
        figure function puts it outside the axes).
    """
    from ..geometry import involute_curve

    _circle(ax, (0, 0), base_radius, color="0.4", lw=1, label="base circle")
    rolls = np.linspace(0, 1.6, 200)
    x, y = involute_curve(base_radius, rolls)
    ax.plot(x, y, color="C0", lw=2, label="involute")
    px, py = involute_curve(base_radius, roll)
    tx, ty = base_radius * np.cos(roll), base_radius * np.sin(roll)
    r = float(np.hypot(px, py))
    theta = float(np.arctan2(py, px))
    ax.plot([tx, px], [ty, py], color="C3", lw=1.5, label=r"generating line $\sqrt{r^2-R_b^2} = R_b\beta$")
    ax.plot([0, px], [0, py], color="0.2", lw=1, ls="--")
    ax.plot([0, tx], [0, ty], color="0.2", lw=1, ls=":")
    ax.plot([0, 1.9 * base_radius], [0, 0], color="0.2", lw=0.8)
    ax.plot([px], [py], "o", color="C0")
    for radius, a0, a1, label in (
        (0.35 * base_radius, 0, theta, r"$\theta$"),
        (0.55 * base_radius, 0, roll, r"$\beta$"),
        (0.75 * base_radius, theta, roll, r"$\psi$"),
    ):
        t = np.linspace(a0, a1, 40)
        ax.plot(radius * np.cos(t), radius * np.sin(t), color="0.3", lw=0.8)
        mid = (a0 + a1) / 2
        ax.annotate(label, (1.12 * radius * np.cos(mid), 1.12 * radius * np.sin(mid)), fontsize=12, ha="center", va="center")
    ax.annotate("r", (0.55 * px, 0.55 * py), xytext=(6, -10), textcoords="offset points", fontsize=12)
    ax.annotate(r"$R_b$", (0.5 * tx, 0.5 * ty), xytext=(-18, 4), textcoords="offset points", fontsize=12)
    ax.annotate(f"r = {r / base_radius:.3f} Rb", (px, py), xytext=(8, 4), textcoords="offset points")
    ax.set_aspect("equal")
    ax.set_xlabel("x / Rb")
    ax.set_ylabel("y / Rb")
    if legend_loc is not None:
        ax.legend(loc=legend_loc, fontsize=FONT_SMALL)
    ax.set_title(r"$\theta = \beta - \tan^{-1}\beta$ (Eqs. II.1–II.3)")


def figure_involute(base_radius: float = 1.0, roll: float = 0.9) -> Figure:
    """Figure II.3 (reproduced): involute curve geometry."""
    fig, ax = plt.subplots(figsize=(6, 5.5), layout="constrained")
    draw_involute(ax, base_radius, roll, legend_loc="lower right")  # the lower right quadrant is empty; lower left covers the base circle
    fig.suptitle("Figure II.3 (reproduced): involute curve geometry")
    return fig


def draw_roll_angle(ax, base_radius: float = 1.0, increment: float = 0.3, steps: int = 5):
    """Draw Figure II.5: equal roll-angle increments give growing profile lengths.

    The involute arc length from the base circle to roll angle ``b`` is
    ``Rb b^2 / 2``, so equal increments of roll give arcs that grow
    linearly: the source of the varying sliding of Eq. (II.5).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target axes.
    base_radius : float
        Base radius. [-]
    increment : float
        Roll angle increment ``epsilon``. [rad]
    steps : int
        Number of increments.
    """
    from ..geometry import involute_curve

    _circle(ax, (0, 0), base_radius, color="0.4", lw=1)
    rolls = np.linspace(0, increment * steps, 200)
    ax.plot(*involute_curve(base_radius, rolls), color="C0", lw=2)
    marks = increment * np.arange(steps + 1)
    labels = "abcdefghij"
    for k, b in enumerate(marks):
        px, py = involute_curve(base_radius, b)
        tx, ty = base_radius * np.cos(b), base_radius * np.sin(b)
        ax.plot([0, tx], [0, ty], color="0.6", lw=0.6)
        ax.plot([tx, px], [ty, py], color="C3", lw=0.8)
        ax.plot([px], [py], "o", color="C0", ms=4)
        # label on the far side of the generating line from the base circle; a and b are close
        # together near the base circle, so a goes to the left of its point and b to the right
        normal = np.array([np.sin(b), -np.cos(b)])
        offset = (-7, -9) if k == 0 else tuple(11 * normal + np.array([3, 0]))
        ax.annotate(labels[k], (px, py), xytext=offset, textcoords="offset points", ha="center", va="center")
    lengths = base_radius * np.diff(marks**2) / 2
    text = "\n".join(f"{labels[k]}{labels[k + 1]} = {v:.3f} Rb" for k, v in enumerate(lengths))
    ax.text(0.02, 0.98, "arc lengths for equal roll\nincrements:\n" + text, transform=ax.transAxes, va="top", fontsize=9)
    ax.set_aspect("equal")
    ax.set_xlabel("x / Rb")
    ax.set_ylabel("y / Rb")


def figure_roll_angle(base_radius: float = 1.0, increment: float = 0.3, steps: int = 5) -> Figure:
    """Figure II.5 (reproduced): roll angle and change of involute profile length."""
    fig, ax = plt.subplots(figsize=(6, 5), layout="constrained")
    draw_roll_angle(ax, base_radius, increment, steps)
    fig.suptitle("Figure II.5 (reproduced): equal roll angles, growing profile lengths")
    return fig


# ---------------------------------------------------------------------------
# Figure II.4: two involutes in action
# ---------------------------------------------------------------------------


def draw_involutes_in_action(ax, pair: GearPair, position: float | None = None, zoom: bool = False):
    """Draw Figure II.4: two involutes touching on the common tangent of the base circles.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target axes.
    pair : GearPair
        The gear pair (base radii, tip radii and centre distance are used).
    position : float or None
        Contact point as distance from ``T1``; default between A and P. [m]
    zoom : bool
        Limit the view to the neighbourhood of the line of action.
    """
    a = pair.operating_center_distance
    rb1, rb2 = pair.pinion.base_radius, pair.gear.base_radius
    rw1, rw2 = pair.operating_pitch_radii
    t1, d = line_of_action_frame(pair)
    length = pair.line_of_action_length
    t2 = t1 + length * d
    o1, o2 = np.zeros(2), np.array([0.0, a])
    if position is None:
        position = 0.5 * (pair.start_of_contact + pair.pitch_point)
    q = t1 + position * d
    scale = 1 / INCH
    _circle(ax, o1 * scale, rb1 * scale, color="0.3", lw=1, label="base circles")
    _circle(ax, o2 * scale, rb2 * scale, color="0.3", lw=1)
    _circle(ax, o1 * scale, rw1 * scale, color="0.6", lw=0.8, ls="-.", label="pitch circles")
    _circle(ax, o2 * scale, rw2 * scale, color="0.6", lw=0.8, ls="-.")
    ax.plot(*(np.array([t1, t2]).T * scale), color="C3", lw=1.5, label="common tangent (line of action)")
    ax.plot(*(np.array([o1, o2]).T * scale), color="0.2", lw=0.8, ls="--", label="centre line $O_1O_2$")
    gamma1 = np.arctan2(t1[1], t1[0])
    gamma2 = np.arctan2(t2[1] - a, t2[0])
    roll1, roll2 = position / rb1, (length - position) / rb2
    tip_roll1 = np.sqrt(pair.pinion.tip_radius**2 - rb1**2) / rb1
    tip_roll2 = np.sqrt(pair.gear.tip_radius**2 - rb2**2) / rb2
    inv1 = involute_from_tangency(o1, rb1, gamma1, roll1, np.linspace(0, tip_roll1, 150))
    inv2 = involute_from_tangency(o2, rb2, gamma2, roll2, np.linspace(0, tip_roll2, 150))
    ax.plot(*(np.array(inv1) * scale), color="C0", lw=2, label="involute of gear 1")
    ax.plot(*(np.array(inv2) * scale), color="C1", lw=2, label="involute of gear 2")
    p = t1 + pair.pitch_point * d
    for point, label in ((o1, "$O_1$"), (o2, "$O_2$"), (t1, "$T_1$"), (t2, "$T_2$"), (p, "P"), (q, "Q")):
        ax.plot(*(point * scale), "o", color="k", ms=3)
        ax.annotate(label, point * scale, xytext=(5, 5), textcoords="offset points")
    ax.set_aspect("equal")
    ax.set_xlabel("x [in]")
    ax.set_ylabel("y [in]")
    if zoom:
        half = 0.65 * length
        ax.set_xlim((p[0] - half) * scale, (p[0] + half) * scale)
        ax.set_ylim((p[1] - half) * scale, (p[1] + half) * scale)
        ax.set_title("near the pitch point: contact Q on the common tangent", fontsize=10)
    else:
        ax.set_title(r"base circles $R_{b1}, R_{b2}$ and their common tangent", fontsize=10)


def figure_involutes_in_action(pair: GearPair, position: float | None = None) -> Figure:
    """Figure II.4 (reproduced): action of one involute against another."""
    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(11, 5.5), layout="constrained")
    draw_involutes_in_action(ax0, pair, position)
    draw_involutes_in_action(ax1, pair, position, zoom=True)
    ax1.legend(loc="lower right", fontsize=FONT_SMALL)
    fig.suptitle("Figure II.4 (reproduced): action of one involute against another")
    return fig


# ---------------------------------------------------------------------------
# Figure II.7: tooth profile and load direction
# ---------------------------------------------------------------------------


def draw_tooth_load(ax, gear: SpurGear, load_radius: float | None = None, legend_loc: str | None = "lower left"):
    """Draw Figure II.7: the tooth in its X-Y frame with the transmitted load.

    X runs along the tooth centre line from the gear centre, Y across it
    (Eq. II.17).  The load acts along the profile normal, tangent to the
    base circle, at ``beta`` (Eq. II.15) to the Y direction.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target axes.
    gear : SpurGear
        The gear.
    load_radius : float or None
        Radius of the load point; default the pitch radius. [m]
    legend_loc : str or None
        Where the legend goes (matplotlib's ``loc``); None draws none (the
        figure function puts it outside the axes).
    """
    s = 1 / INCH
    r = gear.pitch_radius if load_radius is None else load_radius
    x, y = gear.tooth_outline(60)
    ax.fill(x * s, y * s, color="#cfe2f3", ec="C0", lw=1.5, label="tooth (generated fillet + involute)")
    pts = gear.profile_points(np.array([r]))
    qx, qy = float(pts["x"][0]), float(pts["y"][0])
    beta = float(pts["load_angle"][0])
    direction = np.array([-np.sin(beta), -np.cos(beta)])
    # the arrow's tail stays inside the axes (its top is 1.15 x the tooth's half width), so W
    # does not run into the title above them
    top = 1.15 * float(np.max(np.abs(y)))
    length = min(1.2 * gear.module, max(0.3 * gear.module, (0.85 * top - qy) / np.cos(beta)))
    start = np.array([qx, qy]) - length * direction
    ax.annotate("", xy=(qx * s, qy * s), xytext=(start * s), arrowprops=dict(arrowstyle="-|>", color="C3", lw=2))
    ax.text(*(start * s), "W  ", color="C3", fontsize=12, ha="right", va="center")
    # the load line continues towards its tangency with the base circle
    end = np.array([qx, qy]) + 1.5 * gear.module * direction
    ax.plot([qx * s, end[0] * s], [qy * s, end[1] * s], color="C3", lw=0.8, ls=":", label="line of action (to the base circle)")
    x_low = gear.root_radius - 0.8 * gear.module
    x_high = gear.tip_radius + 0.6 * gear.module
    t = np.linspace(-0.6 * np.pi / gear.teeth * 2, 0.6 * np.pi / gear.teeth * 2, 50)
    for radius, label, style in (
        (gear.base_radius, "base circle", ":"),
        (gear.pitch_radius, "pitch circle", "-."),
        (gear.root_radius, "root circle", "--"),
    ):
        ax.plot(radius * np.cos(t) * s, radius * np.sin(t) * s, color="0.5", lw=0.8, ls=style, label=label)
    ax.plot([x_low * s, x_high * s], [0, 0], color="0.2", lw=0.8)
    ax.annotate("X (tooth centre line, from the gear centre)", (x_high * s, 0), xytext=(-5, -12), textcoords="offset points", ha="right", fontsize=9)
    ax.plot([qx * s, qx * s], [0, qy * s], color="0.2", lw=0.8, ls="--")
    ax.annotate(f"$Y_i$ = {qy * s:.4f} in", (qx * s, qy * s / 2), xytext=(4, 0), textcoords="offset points", fontsize=9)
    ax.plot([qx * s], [qy * s], "o", color="C3", ms=4)
    ax.set_title(
        f"load at R = {r * s:.4f} in: " + r"$\beta$" + f" = {np.degrees(beta):.2f} deg, "
        + r"$\psi$" + f" = {np.degrees(float(pts['half_angle'][0])):.2f} deg",
        fontsize=10,
    )
    ax.set_aspect("equal")
    ax.set_xlim(x_low * s, x_high * s)
    half_width = 1.15 * float(np.max(np.abs(y)))
    ax.set_ylim(-half_width * s, half_width * s)
    ax.set_xlabel("X [in]")
    ax.set_ylabel("Y [in]")
    if legend_loc is not None:
        ax.legend(loc=legend_loc, fontsize=FONT_SMALL)


def figure_tooth_load(gear: SpurGear, load_radius: float | None = None) -> Figure:
    """Figure II.7 (reproduced): direction of the transmitted load."""
    fig, ax = plt.subplots(figsize=(7, 6), layout="constrained")
    draw_tooth_load(ax, gear, load_radius, legend_loc=None)   # below the axes: inside, it covers the fillet
    fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center", ncol=3, fontsize=FONT_SMALL)
    fig.suptitle("Figure II.7 (reproduced): direction of transmitted load")
    return fig


# ---------------------------------------------------------------------------
# Figure II.13: the meshing cycle
# ---------------------------------------------------------------------------


def _zones(pair: GearPair):
    """The contact zones of the path as ``(start, end, kind)``: distances from ``T1`` [m] and "single", "double" or "triple"."""
    return [(start, end, ZONE_KINDS.get(count, "quadruple+")) for start, end, count in pair.contact_zones]


def draw_meshing_cycle(ax, pair: GearPair, pinion_rotation: float = 0.0, legend_loc: str = "upper right", legend_columns: int = 1,
                       zone_slots: int = 0, kind_slots: int = 0) -> "MeshingCycleDrawing":
    """Draw Figure II.13: the gears in mesh, the line of action with A B P C D,
    and its single and double contact zones.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target axes.
    pair : GearPair
        The gear pair.
    pinion_rotation : float
        Pinion rotation from the position where a pinion tooth is centred
        on the pitch point (counter-clockwise). [rad]
    legend_loc : str
        Where the legend goes (matplotlib's ``loc``).
    legend_columns : int
        Its number of columns.
    zone_slots, kind_slots : int
        Contact zones, and kinds of zone in the legend, the drawing makes
        room for (at least those of ``pair``); a live explorer makes room
        for the most it expects, so that an update keeps the legend.

    Returns
    -------
    MeshingCycleDrawing
        The artists, which :meth:`MeshingCycleDrawing.update` redraws for another pair.
    """
    return MeshingCycleDrawing(ax, pair, pinion_rotation, legend_loc, legend_columns, zone_slots, kind_slots)


def _visible_teeth(gear: SpurGear, offset: float, half: float):
    """Indices of the teeth within a view of half width ``half`` [m] (tooth ``k`` at ``offset + 2 pi k / z``
    from the centre line), or None (all teeth) when they would be most of the gear."""
    pitch_angle = 2 * np.pi / gear.teeth
    n = int(np.ceil(1.5 * half / gear.pitch_radius / pitch_angle)) + 1
    if 2 * n + 1 >= gear.teeth:
        return None
    k0 = int(round(-offset / pitch_angle))
    return np.arange(k0 - n, k0 + n + 1)


def _circle_points(center, radius):
    t = np.linspace(0, 2 * np.pi, 361)
    return center[0] + radius * np.cos(t), center[1] + radius * np.sin(t)


class MeshingCycleDrawing:
    """Figure II.13 drawn on one axes (:func:`draw_meshing_cycle`), updated in place.

    Built once: the two gears' outlines (filled polygons), their base and
    tip circles, the line of action, one thick segment per contact zone
    (``zone_slots`` of them, those a pair does not have hidden), the
    points A-D with their letters, and a legend whose zone entries
    (``kind_slots``) take the kinds of the pair drawn; :meth:`update`
    gives them another pair and sets the limits.

    Attributes
    ----------
    outlines : tuple of matplotlib.patches.Polygon
        The pinion's and the gear's teeth in view.
    circles : list of matplotlib.lines.Line2D
        Base and tip circle of the pinion, then of the gear.
    line_of_action : matplotlib.lines.Line2D
    zones : list of matplotlib.lines.Line2D
        The contact zones along the line of action, from A.
    points, letters : dict
        The points A-D (markers) and their letters, by letter.
    legend : matplotlib.legend.Legend
    """

    def __init__(self, ax, pair: GearPair, pinion_rotation: float = 0.0, legend_loc: str = "upper right", legend_columns: int = 1,
                 zone_slots: int = 0, kind_slots: int = 0):
        self.ax = ax
        self.legend_loc, self.legend_columns = legend_loc, legend_columns
        empty = np.zeros((0, 2))
        self.outlines = (_fill_outline(ax, empty[:, 0], empty[:, 1], "#dbe9f6", "C0", "pinion (gear 1, driving)"),
                         _fill_outline(ax, empty[:, 0], empty[:, 1], "#fde5cf", "C1", "gear (gear 2, driven)"))
        self.circles = []
        for _ in range(2):
            self.circles.append(ax.plot([], [], color="0.4", lw=0.7, ls=":")[0])
            self.circles.append(ax.plot([], [], color="0.4", lw=0.5, ls="--")[0])
        (self.line_of_action,) = ax.plot([], [], color="0.3", lw=0.8, label="line of action $T_1T_2$")
        self.zones = []
        self._add_zones(max(zone_slots, len(pair.contact_zones)))
        self.points, self.letters = {}, {}
        for key in POINT_ORDER:
            # above the zones, whose number may grow after the drawing was made
            (self.points[key],) = ax.plot([], [], "o", color="k", ms=3, zorder=2.5)
        self._kind_slots = max(kind_slots, len(dict.fromkeys(kind for _, _, kind in _zones(pair))))
        self.legend = None
        self.update(pair, pinion_rotation)
        ax.set_aspect("equal")
        ax.set_xlabel("x [in]")
        ax.set_ylabel("y [in]")

    def _add_zones(self, count: int) -> None:
        for _ in range(len(self.zones), count):
            self.zones.append(self.ax.plot([], [], lw=4, solid_capstyle="butt")[0])

    def _build_legend(self, kinds: list) -> None:
        """The legend: the gears, the line of action and ``_kind_slots`` zone entries (the first of each kind's zones)."""
        handles = [*self.outlines, self.line_of_action]
        first = {}
        for line, kind in zip(self.zones, kinds):
            first.setdefault(kind, line)
        handles += list(first.values())
        spare = [line for line in self.zones if line not in handles]
        handles += spare[:self._kind_slots - len(first)]
        labels = [h.get_label() for h in handles]
        self.legend = self.ax.legend(handles, labels, loc=self.legend_loc, ncol=self.legend_columns, fontsize=FONT_SMALL, framealpha=0.9)

    def update(self, pair: GearPair, pinion_rotation: float = 0.0) -> None:
        """Draw ``pair`` with the pinion turned by ``pinion_rotation`` [rad] (see :func:`draw_meshing_cycle`)."""
        s = 1 / INCH
        p, g = pair.pinion, pair.gear
        a = pair.operating_center_distance
        t1, d = line_of_action_frame(pair)
        pitch_point = t1 + pair.pitch_point * d
        gear_rotation = -pinion_rotation * p.teeth / g.teeth
        half = 0.75 * pair.path_of_contact + 2.5 * pair.module
        x1, y1 = p.outline(np.pi / 2 + pinion_rotation, points=25, teeth=_visible_teeth(p, pinion_rotation, half))
        x2, y2 = g.outline(-np.pi / 2 + np.pi / g.teeth + gear_rotation, points=25, teeth=_visible_teeth(g, gear_rotation, half))
        self.outlines[0].set_xy(np.column_stack([x1 * s, y1 * s]))
        self.outlines[1].set_xy(np.column_stack([x2 * s, (y2 + a) * s]))
        for k, (center, gear_) in enumerate((((0.0, 0.0), p), ((0.0, a), g))):
            self.circles[2 * k].set_data(*_circle_points(np.array(center) * s, gear_.base_radius * s))
            self.circles[2 * k + 1].set_data(*_circle_points(np.array(center) * s, gear_.tip_radius * s))
        line = np.array([t1, t1 + pair.line_of_action_length * d])
        self.line_of_action.set_data(*(line.T * s))
        zones = _zones(pair)
        self._add_zones(len(zones))
        for k, zone in enumerate(self.zones):
            zone.set_visible(k < len(zones))
            if k >= len(zones):
                zone.set_data([], [])
                continue
            start, end, kind = zones[k]
            seg = np.array([t1 + start * d, t1 + end * d])
            zone.set_data(*(seg.T * s))
            zone.set_color(ZONE_COLORS[kind])
            zone.set_label(f"{kind} contact")
        kinds = list(dict.fromkeys(kind for _, _, kind in zones))
        if self.legend is None or len(kinds) > self._kind_slots:
            self._kind_slots = max(self._kind_slots, len(kinds))
            self._build_legend([kind for _, _, kind in zones])
        fixed = [True] * 3 + [k < len(kinds) for k in range(self._kind_slots)]
        labels = [None] * 3 + [f"{kind} contact" for kind in kinds] + [None] * (self._kind_slots - len(kinds))
        colors = [None] * 3 + [ZONE_COLORS[kind] for kind in kinds] + [None] * (self._kind_slots - len(kinds))
        show_legend_entries(self.legend, fixed, labels, colors)
        normal = np.array([d[1], -d[0]])
        pts = pair.line_of_action_points
        for key in POINT_ORDER:
            point = t1 + pts[key] * d
            self.points[key].set_data(*([v] for v in point * s))
            offset = 14 if key in "ACP" else -14
            if key not in self.letters:  # (made here: its place, in offset points, takes the first pair's normal)
                self.letters[key] = self.ax.annotate(key, point * s, xytext=offset * normal, textcoords="offset points", ha="center",
                                                     va="center", fontsize=11, fontweight="bold")
            self.letters[key].xy = point * s
            self.letters[key].set_position(offset * normal)
        self.ax.set_xlim((pitch_point[0] - half) * s, (pitch_point[0] + half) * s)
        self.ax.set_ylim((pitch_point[1] - 0.8 * half) * s, (pitch_point[1] + 0.8 * half) * s)


def draw_contact_zones(ax, pair: GearPair, zone_slots: int = 0) -> "ContactZonesDrawing":
    """Number of tooth pairs in contact against the pinion roll angle.

    One tooth pair engages from A to D; the neighbouring pairs are one
    base pitch away, so the count is 2 in A-B and C-D and 1 in B-C below
    contact ratio 2, and alternates between 3 and 2 from 2 to 3
    (:attr:`gearlib.geometry.GearPair.contact_zones`).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target axes.
    pair : GearPair
        The gear pair.
    zone_slots : int
        Contact zones the drawing makes shades for (at least those of ``pair``).

    Returns
    -------
    ContactZonesDrawing
        The artists, which :meth:`ContactZonesDrawing.update` redraws for another pair.
    """
    return ContactZonesDrawing(ax, pair, zone_slots)


def _zone_spans(ax, spans: list, count: int, alpha: float) -> None:
    """Grow ``spans`` (shades of the contact zones on a roll-angle axis) to ``count``."""
    for _ in range(len(spans), count):
        spans.append(ax.axvspan(0.0, 1.0, alpha=alpha, lw=0))


def _set_zone_spans(spans: list, pair: GearPair) -> None:
    """Shade ``pair``'s contact zones with ``spans`` (pinion roll angle [deg]), hiding those left over."""
    zones = _zones(pair)
    rb1 = pair.pinion.base_radius
    for k, span in enumerate(spans):
        span.set_visible(k < len(zones))
        if k < len(zones):
            start, end, kind = zones[k]
            span.set_x(np.degrees(start / rb1))
            span.set_width(np.degrees(end / rb1) - np.degrees(start / rb1))
            span.set_color(ZONE_COLORS[kind])


class ContactZonesDrawing:
    """The tooth pairs in contact against roll angle (:func:`draw_contact_zones`), updated in place.

    Attributes
    ----------
    count : matplotlib.lines.Line2D
        The number of pairs in contact (a step line).
    spans : list of matplotlib.patches.Rectangle
        The shaded contact zones, from A (those a pair does not have hidden).
    point_lines, letters : dict
        The points A-D (dashed lines) and their letters, by letter.
    """

    def __init__(self, ax, pair: GearPair, zone_slots: int = 0):
        self.ax = ax
        (self.count,) = ax.step([], [], where="mid", color="k", lw=1.5, label="tooth pairs in contact")
        self.spans = []
        _zone_spans(ax, self.spans, max(zone_slots, len(pair.contact_zones)), 0.25)
        self.point_lines, self.letters = {}, {}
        for key in POINT_ORDER:
            self.point_lines[key] = ax.axvline(0.0, color="0.4", lw=0.6, ls="--")
            self.letters[key] = ax.annotate(key, (0.0, 0.0), ha="center", fontsize=10, fontweight="bold")
        ax.set_xlabel("pinion roll angle [deg]")
        ax.set_ylabel("pairs in contact")
        self.update(pair)

    def update(self, pair: GearPair) -> None:
        """Draw ``pair``'s count of pairs in contact and its zones."""
        rb1 = pair.pinion.base_radius
        positions = pair.contact_positions(601)
        pb = pair.base_pitch
        a, d = pair.start_of_contact, pair.end_of_contact
        count = np.zeros_like(positions)
        for k in range(-3, 4):
            shifted = positions + k * pb
            count += (shifted >= a - 1e-12) & (shifted <= d + 1e-12)
        self.count.set_data(np.degrees(positions / rb1), count)
        _zone_spans(self.ax, self.spans, len(pair.contact_zones), 0.25)
        _set_zone_spans(self.spans, pair)
        pts = pair.line_of_action_points
        for key in POINT_ORDER:
            at = np.degrees(pts[key] / rb1)
            self.point_lines[key].set_xdata([at, at])
            self.letters[key].xy = (at, count.max() + 0.35)
            self.letters[key].set_position((at, count.max() + 0.35))  # the text is at xy itself (no xytext)
        autoscale_as_drawn(self.ax, self.point_lines.values(), spans=self.spans)
        self.ax.set_ylim(0, count.max() + 0.8)
        self.ax.set_yticks(range(int(count.max()) + 1))
        self.ax.set_title(f"contact ratio {pair.contact_ratio:.3f}", fontsize=10)


def figure_meshing_cycle(pair: GearPair, pinion_rotation: float = 0.0) -> Figure:
    """Figure II.13 (reproduced): the meshing cycle on the line of action."""
    fig, (ax0, ax1) = plt.subplots(2, 1, figsize=(7, 9), height_ratios=[3, 1], layout="constrained")
    draw_meshing_cycle(ax0, pair, pinion_rotation, legend_loc="upper center", legend_columns=3)   # across the top, in the gear body, clear of the teeth
    draw_contact_zones(ax1, pair)
    fig.suptitle("Figure II.13 (reproduced): meshing cycle, single and double contact zones")
    return fig


# ---------------------------------------------------------------------------
# Sliding velocity (Eqs. II.5-II.11)
# ---------------------------------------------------------------------------


def draw_sliding_velocity(ax, pair: GearPair, pinion_speed_rpm: float = 1000.0, legend_loc: str | None = "upper left",
                          zone_slots: int = 0) -> "SlidingVelocityDrawing":
    """Sliding and rolling velocity along the path of contact (Eq. II.11).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target axes.
    pair : GearPair
        The gear pair.
    pinion_speed_rpm : float
        Pinion speed. [rpm]
    legend_loc : str or None
        Where the legend goes (matplotlib's ``loc``); None draws none (the
        figure function puts it outside the axes).
    zone_slots : int
        Contact zones the drawing makes shades for (at least those of ``pair``).

    Returns
    -------
    SlidingVelocityDrawing
        The artists, which :meth:`SlidingVelocityDrawing.update` redraws for another pair or speed.
    """
    return SlidingVelocityDrawing(ax, pair, pinion_speed_rpm, legend_loc, zone_slots)


class SlidingVelocityDrawing:
    """The sliding and rolling velocity along the path (:func:`draw_sliding_velocity`), updated in place.

    Attributes
    ----------
    sliding, rolling : matplotlib.lines.Line2D
        The velocities. [in/s]
    zero : matplotlib.lines.Line2D
        The zero line.
    spans : list of matplotlib.patches.Rectangle
        The shaded contact zones, from A (those a pair does not have hidden).
    pitch_line, pitch_letter : matplotlib.lines.Line2D, matplotlib.text.Annotation
        The pitch point P.
    """

    def __init__(self, ax, pair: GearPair, pinion_speed_rpm: float = 1000.0, legend_loc: str | None = "upper left", zone_slots: int = 0):
        self.ax = ax
        (self.sliding,) = ax.plot([], [], color="C3", lw=2, label="sliding velocity $V_s$")
        (self.rolling,) = ax.plot([], [], color="C0", lw=1.2, ls="--", label="rolling velocity")
        self.zero = ax.axhline(0, color="0.3", lw=0.6)
        self.spans = []
        _zone_spans(ax, self.spans, max(zone_slots, len(pair.contact_zones)), 0.15)
        self.pitch_line = ax.axvline(0.0, color="0.4", lw=0.8, ls="--")
        self.pitch_letter = ax.annotate("P", (0.0, 0), xytext=(4, 6), textcoords="offset points", fontweight="bold")
        ax.set_xlabel("pinion roll angle [deg]")
        ax.set_ylabel("velocity [in/s]")
        if legend_loc is not None:
            ax.legend(fontsize=FONT_SMALL, loc=legend_loc)
        self.update(pair, pinion_speed_rpm)

    def update(self, pair: GearPair, pinion_speed_rpm: float = 1000.0) -> None:
        """Draw ``pair``'s velocities at ``pinion_speed_rpm`` [rpm]."""
        positions = pair.contact_positions(201)
        rb1 = pair.pinion.base_radius
        roll = np.degrees(positions / rb1)
        self.sliding.set_data(roll, pair.sliding_velocity(positions, pinion_speed_rpm) / INCH)
        self.rolling.set_data(roll, pair.rolling_velocity(positions, pinion_speed_rpm) / INCH)
        _zone_spans(self.ax, self.spans, len(pair.contact_zones), 0.15)
        _set_zone_spans(self.spans, pair)
        at = np.degrees(pair.line_of_action_points["P"] / rb1)
        self.pitch_line.set_xdata([at, at])
        self.pitch_letter.xy = (at, 0)
        autoscale_as_drawn(self.ax, [self.pitch_line], [self.zero], spans=self.spans, spans_after_curves=True)
        self.ax.set_title(f"at {pinion_speed_rpm:g} rpm (pinion)", fontsize=10)


def figure_sliding_velocity(pair: GearPair, pinion_speed_rpm: float = 1000.0) -> Figure:
    """Sliding velocity along the path of contact (Eqs. II.5-II.11)."""
    fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
    draw_sliding_velocity(ax, pair, pinion_speed_rpm, legend_loc="lower right")   # upper left covers the rolling velocity
    fig.suptitle("Sliding velocity along the path of contact (Eq. II.11)")
    return fig
