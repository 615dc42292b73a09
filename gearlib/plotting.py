"""Figures: one function per report figure, each returning a matplotlib Figure.

Every ``figure_*`` function creates a figure; the ``draw_*`` function it
calls draws into a given Axes, so the widgets can redraw one panel in
place.  All geometry comes from :mod:`gearlib.geometry`; nothing is drawn
by hand.  Reproduced report figures show the report's units (inches).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from .geometry import INCH, GearPair, SpurGear

ZONE_COLORS = {"quadruple+": "#e7298a", "triple": "#7570b3", "double": "#d95f02", "single": "#1b9e77"}
ZONE_KINDS = {1: "single", 2: "double", 3: "triple"}  # 4 or more pairs (a contact ratio of 3 or more, drawn by the geometry only): "quadruple+"
FONT_SMALL = 9
"""Font size of legends, annotations and contour labels, the smallest text of any figure. [pt]

Tick labels are 10 pt (matplotlib's default).  Issue 15: legends of 7-8 pt
were unreadable on a projector and a phone; ``tests/test_plotting.py``
checks that no figure has smaller text."""
POINT_ORDER = ("A", "B", "P", "C", "D")


def _unit_vector(angle):
    return np.array([np.cos(angle), np.sin(angle)])


def _tangent(angle):
    return np.array([-np.sin(angle), np.cos(angle)])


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
    from .geometry import involute_curve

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
    from .geometry import involute_curve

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


def draw_meshing_cycle(ax, pair: GearPair, pinion_rotation: float = 0.0, legend_loc: str = "upper right", legend_columns: int = 1):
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
    """
    s = 1 / INCH
    p, g = pair.pinion, pair.gear
    a = pair.operating_center_distance
    t1, d = line_of_action_frame(pair)
    pitch_point = t1 + pair.pitch_point * d
    gear_rotation = -pinion_rotation * p.teeth / g.teeth
    half = 0.75 * pair.path_of_contact + 2.5 * pair.module

    def visible(gear_: SpurGear, offset: float):
        # teeth within the view: tooth k sits at offset + 2 pi k / z from the centre line
        pitch_angle = 2 * np.pi / gear_.teeth
        n = int(np.ceil(1.5 * half / gear_.pitch_radius / pitch_angle)) + 1
        if 2 * n + 1 >= gear_.teeth:
            return None
        k0 = int(round(-offset / pitch_angle))
        return np.arange(k0 - n, k0 + n + 1)

    x1, y1 = p.outline(np.pi / 2 + pinion_rotation, points=25, teeth=visible(p, pinion_rotation))
    x2, y2 = g.outline(-np.pi / 2 + np.pi / g.teeth + gear_rotation, points=25, teeth=visible(g, gear_rotation))
    _fill_outline(ax, x1 * s, y1 * s, "#dbe9f6", "C0", "pinion (gear 1, driving)")
    _fill_outline(ax, x2 * s, (y2 + a) * s, "#fde5cf", "C1", "gear (gear 2, driven)")
    for center, gear_ in (((0.0, 0.0), p), ((0.0, a), g)):
        _circle(ax, np.array(center) * s, gear_.base_radius * s, color="0.4", lw=0.7, ls=":")
        _circle(ax, np.array(center) * s, gear_.tip_radius * s, color="0.4", lw=0.5, ls="--")
    pts = pair.line_of_action_points
    line = np.array([t1, t1 + pair.line_of_action_length * d])
    ax.plot(*(line.T * s), color="0.3", lw=0.8, label="line of action $T_1T_2$")
    for start, end, kind in _zones(pair):
        seg = np.array([t1 + start * d, t1 + end * d])
        ax.plot(*(seg.T * s), color=ZONE_COLORS[kind], lw=4, solid_capstyle="butt", label=f"{kind} contact")
    normal = np.array([d[1], -d[0]])
    for key in POINT_ORDER:
        point = t1 + pts[key] * d
        ax.plot(*(point * s), "o", color="k", ms=3)
        offset = 14 if key in "ACP" else -14
        ax.annotate(key, point * s, xytext=offset * normal, textcoords="offset points", ha="center", va="center", fontsize=11, fontweight="bold")
    ax.set_xlim((pitch_point[0] - half) * s, (pitch_point[0] + half) * s)
    ax.set_ylim((pitch_point[1] - 0.8 * half) * s, (pitch_point[1] + 0.8 * half) * s)
    ax.set_aspect("equal")
    ax.set_xlabel("x [in]")
    ax.set_ylabel("y [in]")
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    ax.legend(unique.values(), unique.keys(), loc=legend_loc, ncol=legend_columns, fontsize=FONT_SMALL, framealpha=0.9)


def draw_contact_zones(ax, pair: GearPair):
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
    """
    rb1 = pair.pinion.base_radius
    positions = pair.contact_positions(601)
    pb = pair.base_pitch
    a, d = pair.start_of_contact, pair.end_of_contact
    count = np.zeros_like(positions)
    for k in range(-3, 4):
        shifted = positions + k * pb
        count += (shifted >= a - 1e-12) & (shifted <= d + 1e-12)
    roll = np.degrees(positions / rb1)
    ax.step(roll, count, where="mid", color="k", lw=1.5, label="tooth pairs in contact")
    pts = pair.line_of_action_points
    for start, end, kind in _zones(pair):
        ax.axvspan(np.degrees(start / rb1), np.degrees(end / rb1), color=ZONE_COLORS[kind], alpha=0.25, lw=0)
    for key in POINT_ORDER:
        ax.axvline(np.degrees(pts[key] / rb1), color="0.4", lw=0.6, ls="--")
        ax.annotate(key, (np.degrees(pts[key] / rb1), count.max() + 0.35), ha="center", fontsize=10, fontweight="bold")
    ax.set_ylim(0, count.max() + 0.8)
    ax.set_yticks(range(int(count.max()) + 1))
    ax.set_xlabel("pinion roll angle [deg]")
    ax.set_ylabel("pairs in contact")
    ax.set_title(f"contact ratio {pair.contact_ratio:.3f}", fontsize=10)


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


def draw_sliding_velocity(ax, pair: GearPair, pinion_speed_rpm: float = 1000.0, legend_loc: str | None = "upper left"):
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
    """
    positions = pair.contact_positions(201)
    roll = np.degrees(positions / pair.pinion.base_radius)
    vs = pair.sliding_velocity(positions, pinion_speed_rpm) / INCH
    vr = pair.rolling_velocity(positions, pinion_speed_rpm) / INCH
    ax.plot(roll, vs, color="C3", lw=2, label="sliding velocity $V_s$")
    ax.plot(roll, vr, color="C0", lw=1.2, ls="--", label="rolling velocity")
    ax.axhline(0, color="0.3", lw=0.6)
    pts = pair.line_of_action_points
    rb1 = pair.pinion.base_radius
    for start, end, kind in _zones(pair):
        ax.axvspan(np.degrees(start / rb1), np.degrees(end / rb1), color=ZONE_COLORS[kind], alpha=0.15, lw=0)
    ax.axvline(np.degrees(pts["P"] / rb1), color="0.4", lw=0.8, ls="--")
    ax.annotate("P", (np.degrees(pts["P"] / rb1), 0), xytext=(4, 6), textcoords="offset points", fontweight="bold")
    ax.set_xlabel("pinion roll angle [deg]")
    ax.set_ylabel("velocity [in/s]")
    ax.set_title(f"at {pinion_speed_rpm:g} rpm (pinion)", fontsize=10)
    if legend_loc is not None:
        ax.legend(fontsize=FONT_SMALL, loc=legend_loc)


def figure_sliding_velocity(pair: GearPair, pinion_speed_rpm: float = 1000.0) -> Figure:
    """Sliding velocity along the path of contact (Eqs. II.5-II.11)."""
    fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
    draw_sliding_velocity(ax, pair, pinion_speed_rpm, legend_loc="lower right")   # upper left covers the rolling velocity
    fig.suptitle("Sliding velocity along the path of contact (Eq. II.11)")
    return fig


# ---------------------------------------------------------------------------
# Stiffness chapter (§II.3-II.4): Figures II.8-II.12 and II.14
# ---------------------------------------------------------------------------

COMPONENT_COLORS = {
    "bending": "#1b9e77",
    "shear": "#d95f02",
    "compression": "#7570b3",
    "fillet": "#e7298a",
    "foundation": "#66a61e",
    "contact": "#e6ab02",
}
LBF_PER_IN = 4.4482216152605 / INCH
"""One lbf/in in N/m."""


def draw_segment_model(ax, model, load_radius: float | None = None, legend_loc: str | None = "lower left"):
    """Draw Figure II.8: the segmented cantilever on the real tooth.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target axes.
    model : gearlib.stiffness.ToothModel
        The segmented tooth.
    load_radius : float or None
        Radius of the load point; default the pitch radius. [m]
    legend_loc : str or None
        Where the legend goes (matplotlib's ``loc``); None draws none (the
        figure function puts it outside the axes).
    """
    s = 1 / INCH
    g = model.gear
    x, y = g.tooth_outline(60)
    ax.fill(x * s, y * s, color="#eef3fb", ec="C0", lw=1.2, label="tooth outline (generated)")
    n = model.involute_segments
    for k, (fx, fy) in enumerate(zip(model.face_x, model.face_half_thickness)):
        color = "C0" if k <= n else "C3"
        ax.plot([fx * s, fx * s], [-fy * s, fy * s], color=color, lw=0.8)
    ax.plot([], [], color="C0", lw=0.8, label=f"{n} involute segments (tip to form circle)")
    ax.plot([], [], color="C3", lw=0.8, label=f"{len(model.face_x) - 1 - n} fillet segments (to the base section)")
    ax.plot([model.base_x * s] * 2, [-model.base_thickness / 2 * s, model.base_thickness / 2 * s], color="k", lw=2.5, label="base section (foundation)")
    r = g.pitch_radius if load_radius is None else load_radius
    pts = g.profile_points(np.array([r]))
    qx, qy, beta = float(pts["x"][0]), float(pts["y"][0]), float(pts["load_angle"][0])
    d = np.array([-np.sin(beta), -np.cos(beta)])
    start = np.array([qx, qy]) - 1.0 * g.module * d
    ax.annotate("", xy=(qx * s, qy * s), xytext=start * s, arrowprops=dict(arrowstyle="-|>", color="k", lw=1.8))
    ax.text(*(start * s), r" $W_j$", fontsize=11, va="bottom")
    ax.plot([g.root_radius * s - 0.2 * g.module * s, g.tip_radius * s + 0.3 * g.module * s], [0, 0], color="0.3", lw=0.6, ls="-.")
    ax.set_aspect("equal")
    ax.set_xlabel("X along the tooth centre line [in]")
    ax.set_ylabel("Y [in]")
    if legend_loc is not None:
        ax.legend(loc=legend_loc, fontsize=FONT_SMALL)


def figure_segment_model(model, load_radius: float | None = None) -> Figure:
    """Figure II.8 (reproduced): geometry and segment modelling of the tooth."""
    fig, ax = plt.subplots(figsize=(7, 5.5), layout="constrained")
    draw_segment_model(ax, model, load_radius, legend_loc="lower right")   # lower left covers the fillet segments
    fig.suptitle("Figure II.8 (reproduced): segment model of the tooth")
    return fig


def draw_fillet_foundation(ax, model, load_radius: float | None = None, legend_loc: str | None = "upper left"):
    """Draw Figure II.9: the fillet, the base section and the foundation lengths.

    Shows the base section of thickness ``h_f`` where the fillet tangent
    makes the fillet angle with the centre line, and the arm ``L_f`` from it
    to where the load line crosses the centre line (Eqs. II.34-II.38).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target axes.
    model : gearlib.stiffness.ToothModel
        The segmented tooth.
    load_radius : float or None
        Radius of the load point; default the tip radius. [m]
    legend_loc : str or None
        Where the legend goes (matplotlib's ``loc``); None draws none (the
        figure function puts it outside the axes).
    """
    from .geometry import root_fillet_curve

    s = 1 / INCH
    g = model.gear
    x, y = g.tooth_outline(60)
    ax.fill(x * s, y * s, color="#eef3fb", ec="C0", lw=1.2, label="tooth")
    fx, fy = root_fillet_curve(g, 200)
    ax.plot(fx * s, fy * s, color="C3", lw=2.5, label="generated fillet (trochoid)")
    ax.plot(fx * s, -fy * s, color="C3", lw=2.5)
    hb = model.base_thickness / 2
    ax.plot([model.base_x * s] * 2, [-hb * s, hb * s], color="k", lw=2.5, label=f"base section, $h_f$ = {2 * hb * s:.4f} in")
    r = g.tip_radius if load_radius is None else load_radius
    pts = g.profile_points(np.array([r]))
    qx, qy, beta = float(pts["x"][0]), float(pts["y"][0]), float(pts["load_angle"][0])
    crossing = qx - qy * np.tan(beta)
    ax.plot([qx * s, crossing * s], [qy * s, 0], color="k", lw=1, ls="--", label="load line")
    ax.plot([qx * s], [qy * s], "o", color="k", ms=4)
    ax.annotate("", xy=(model.base_x * s, -0.25 * hb * s), xytext=(crossing * s, -0.25 * hb * s), arrowprops=dict(arrowstyle="<->", color="C2"))
    ax.text((model.base_x + crossing) / 2 * s, -0.2 * hb * s, f"$L_f$ = {(crossing - model.base_x) * s:.4f} in", color="C2", ha="center", va="bottom", fontsize=9)
    # foundation: a band of the gear body below the base section
    depth = 1.2 * g.module
    ax.fill_between([(model.base_x - depth) * s, model.base_x * s], -2.2 * hb * s, 2.2 * hb * s, color="0.85", zorder=0, label="foundation (gear body)")
    ax.plot([(model.base_x - depth) * s, g.tip_radius * s], [0, 0], color="0.3", lw=0.6, ls="-.")
    ax.set_aspect("equal")
    ax.set_xlim((model.base_x - depth) * s, (g.tip_radius + 0.3 * g.module) * s)
    ax.set_xlabel("X along the tooth centre line [in]")
    ax.set_ylabel("Y [in]")
    if legend_loc is not None:
        ax.legend(loc=legend_loc, fontsize=FONT_SMALL)


def figure_fillet_foundation(model, load_radius: float | None = None) -> Figure:
    """Figure II.9 (reproduced): model of the fillet and foundation."""
    fig, ax = plt.subplots(figsize=(7, 5.5), layout="constrained")
    draw_fillet_foundation(ax, model, load_radius, legend_loc="upper right")   # upper left covers the foundation
    fig.suptitle("Figure II.9 (reproduced): fillet and foundation model")
    return fig


def draw_normalized_deformation(ax, cycle, stacked: bool = True):
    """Normalized deformation of a tooth pair along its path, by component.

    The deformation per unit load is normalized by ``E F``, as in the
    report's Figures II.10-II.12: ``q E F / W`` is dimensionless.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target axes.
    cycle : gearlib.mesh.MeshCycle
        Mesh cycle; its ``path_components`` are used.
    stacked : bool
        Stack the components (area plot); else plot each and the total.
    """
    pair = cycle.pair
    roll = np.degrees(cycle.path_roll_angle)
    comps = cycle.normalized_path_deformation
    total = comps.pop("total")
    if stacked:
        ax.stackplot(roll, *comps.values(), labels=list(comps), colors=[COMPONENT_COLORS[k] for k in comps], alpha=0.85)
    else:
        for k, v in comps.items():
            ax.plot(roll, v, color=COMPONENT_COLORS[k], label=k)
    ax.plot(roll, total, color="k", lw=1.5, label="total (pair)")
    rb1 = pair.pinion.base_radius
    for key, value in pair.line_of_action_points.items():
        ax.axvline(np.degrees(value / rb1), color="0.5", lw=0.6, ls="--")
        ax.annotate(key, (np.degrees(value / rb1), 1.0), xycoords=("data", "axes fraction"), xytext=(0, 2), textcoords="offset points", ha="center", va="bottom", fontsize=9, fontweight="bold")
    ax.set_xlabel("pinion roll angle [deg]")
    ax.set_ylabel(r"normalized deformation $q\,E\,F/W$ [-]")
    ax.set_xlim(roll[0], roll[-1])
    ax.legend(fontsize=FONT_SMALL, loc="upper center", ncol=4)


def figure_normalized_deformation(cycle, number: str = "II.10") -> Figure:
    """Figures II.10 and II.11 (reproduced): normalized deformation of a tooth pair."""
    pair = cycle.pair
    fig, ax = plt.subplots(figsize=(8, 4.8), layout="constrained")
    draw_normalized_deformation(ax, cycle)
    ax.set_ylim(0, ax.get_ylim()[1] * 1.25)
    rp1, rp2 = pair.pinion.pitch_radius / INCH, pair.gear.pitch_radius / INCH
    fig.suptitle(
        f"Figure {number} (reproduced): normalized deformation of a tooth pair, "
        f"Pd {pair.pinion.diametral_pitch:g}, {np.degrees(pair.pinion.pressure_angle):g}°, "
        f"Rp1 = {rp1:g} in, Rp2 = {rp2:g} in",
        fontsize=10,
    )
    return fig


def figure_stiffness_comparison(cycle, iso_single_pair: float, iso_mesh: float, report_mesh: float | None = None) -> Figure:
    """Figure II.12 (reproduced as far as the text allows).

    Top: the deformation components stacked.  Bottom: gearlib's pair and
    mesh stiffness against the ISO 6336-1 single-pair stiffness ``c'`` and
    mesh stiffness ``c_gamma_alpha`` (and the report's mean stiffness).

    Parameters
    ----------
    cycle : gearlib.mesh.MeshCycle
        Mesh cycle.
    iso_single_pair, iso_mesh : float
        ISO 6336-1 stiffnesses for the pair's face width. [N/m]
    report_mesh : float or None
        A mean mesh stiffness to mark, e.g. the report's 3.5355e6 lb/in. [N/m]
    """
    fig, (ax0, ax1) = plt.subplots(2, 1, figsize=(8, 8.5), layout="constrained")
    draw_normalized_deformation(ax0, cycle)
    ax0.set_ylim(0, ax0.get_ylim()[1] * 1.3)
    rb1 = cycle.pair.pinion.base_radius
    ax1.plot(np.degrees(cycle.path_roll_angle), cycle.path_stiffness / LBF_PER_IN, color="C0", lw=2, label="gearlib: one pair along its path")
    order = np.argsort(cycle.roll_angle)
    ax1.plot(np.degrees(cycle.roll_angle[order]), cycle.mesh_stiffness[order] / LBF_PER_IN, color="k", lw=1.2, label="gearlib: mesh (pairs in contact)")
    ax1.axhline(cycle.mean_mesh_stiffness / LBF_PER_IN, color="k", lw=1, ls=":", label=f"gearlib mean {cycle.mean_mesh_stiffness / LBF_PER_IN:.3g} lb/in")
    ax1.axhline(iso_single_pair / LBF_PER_IN, color="C1", lw=1.5, ls="--", label=f"ISO 6336-1 c' {iso_single_pair / LBF_PER_IN:.3g} lb/in")
    ax1.axhline(iso_mesh / LBF_PER_IN, color="C3", lw=1.5, ls="--", label=f"ISO 6336-1 c$_{{\\gamma\\alpha}}$ {iso_mesh / LBF_PER_IN:.3g} lb/in")
    if report_mesh is not None:
        ax1.axhline(report_mesh / LBF_PER_IN, color="C2", lw=1.5, ls="-.", label=f"report §III.3 {report_mesh / LBF_PER_IN:.4g} lb/in")
    for value in cycle.pair.line_of_action_points.values():
        ax1.axvline(np.degrees(value / rb1), color="0.6", lw=0.5, ls="--")
    ax1.set_xlabel("pinion roll angle [deg]")
    ax1.set_ylabel("stiffness [lb/in]")
    ax1.set_ylim(0, ax1.get_ylim()[1] * 1.05)
    ax1.legend(fontsize=FONT_SMALL, loc="lower center", ncol=2)
    fig.suptitle("Figure II.12 (reproduced): deformation components, and stiffness against ISO 6336-1", fontsize=11)
    return fig


def mesh_cycles_series(cycle, cycles: int = 3):
    """Stiffness and load of successive tooth pairs over several mesh cycles.

    Pair ``k`` enters at A at the start of cycle ``k``; over one cycle it is
    pair a (A to C), over the next pair b (C on, until it leaves at D), and
    for contact ratios of 2 or more pair c over the one after.

    Parameters
    ----------
    cycle : gearlib.mesh.MeshCycle
        One mesh cycle, with ``P`` pair rows.
    cycles : int
        Number of cycles to lay end to end.

    Returns
    -------
    roll : ndarray, shape (cycles * n,)
        Pinion roll angle of the driving gear, from the start of the first cycle. [rad]
    stiffness, load : ndarray, shape (cycles + P - 1, cycles * n)
        Stiffness [N/m] and load [N] of each pair (row), zero when out of mesh:
        rows ``0 .. cycles - 1`` are the pairs entering in cycles ``0 .. cycles - 1``,
        rows ``cycles, cycles + 1`` those that entered one and two cycles before the first.
    """
    n, rows = cycle.position.size, cycle.pairs
    pitch_roll = cycle.pair.base_pitch / cycle.pair.pinion.base_radius
    roll = (cycle.roll_angle[None, :] + pitch_roll * np.arange(cycles)[:, None]).ravel()
    stiffness = np.zeros((cycles + rows - 1, cycles * n))
    load = np.zeros_like(stiffness)
    for k in range(cycles):
        span = slice(k * n, (k + 1) * n)
        for i in range(rows):  # row i of the cycle: the pair that entered i cycles before
            entered = k - i
            pair_row = entered if entered >= 0 else cycles - 1 - entered
            stiffness[pair_row, span], load[pair_row, span] = cycle.pair_stiffness[i], cycle.load[i]
    return roll, stiffness, load


def draw_stiffness_and_load_sharing(ax_stiffness, ax_load, cycle, cycles: int = 3):
    """Draw Figure II.14: stiffness and load sharing over successive mesh cycles.

    Parameters
    ----------
    ax_stiffness, ax_load : matplotlib.axes.Axes
        Axes for the stiffness and for the load shares.
    cycle : gearlib.mesh.MeshCycle
        One mesh cycle.
    cycles : int
        Number of cycles shown.
    """
    roll, stiffness, load = mesh_cycles_series(cycle, cycles)
    deg = np.degrees(roll)
    letters = "abcdefgh"
    order = list(range(stiffness.shape[0] - 1, cycles - 1, -1)) + list(range(cycles))  # the earliest pair first
    for label, row in zip(letters, order):
        on = stiffness[row] > 0
        k = np.where(on, stiffness[row], np.nan) / LBF_PER_IN / 1e6
        ax_stiffness.plot(deg, k, lw=1.2, label=f"pair {label}")
        share = np.where(on, load[row] / cycle.transmitted_load, np.nan)
        ax_load.plot(deg, share, lw=1.5, label=f"pair {label}")
    total = np.where(load > 0, stiffness, 0.0).sum(axis=0) / LBF_PER_IN / 1e6
    ax_stiffness.plot(deg, total, color="k", lw=2, label="mesh stiffness (loaded pairs)")
    pitch_roll = np.degrees(cycle.pair.base_pitch / cycle.pair.pinion.base_radius)
    rb1 = cycle.pair.pinion.base_radius
    pts = cycle.pair.line_of_action_points
    for k in range(cycles):
        for key, value in pts.items():
            at = np.degrees((value - pts["A"]) / rb1) + np.degrees(cycle.roll_angle[0]) + k * pitch_roll
            if at <= deg[-1]:
                for ax in (ax_stiffness, ax_load):
                    ax.axvline(at, color="0.75", lw=0.5, ls="--")
                if k == 0:  # later cycles repeat the letters (C = next A, D = next B)
                    ax_load.annotate(key, (at, 1.02), ha="center", fontsize=FONT_SMALL, fontweight="bold")
    ax_stiffness.set_ylabel(r"stiffness [$10^6$ lb/in]")
    ax_stiffness.set_ylim(0, np.nanmax(total) * 1.15)
    ax_stiffness.legend(fontsize=FONT_SMALL, ncol=5, loc="lower center")
    ax_load.set_ylabel("load share [-]")
    ax_load.set_ylim(0, 1.12)
    ax_load.set_xlabel("pinion roll angle [deg]")
    ax_load.legend(fontsize=FONT_SMALL, ncol=4, loc="lower center")


def figure_stiffness_and_load_sharing(cycle, cycles: int = 3, caption: str = "") -> Figure:
    """Figure II.14 (reproduced): stiffness and load sharing of low contact ratio gears."""
    fig, (ax0, ax1) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True, layout="constrained")
    draw_stiffness_and_load_sharing(ax0, ax1, cycle, cycles)
    fig.suptitle("Figure II.14 (reproduced): stiffness and load sharing" + (f", {caption}" if caption else ""), fontsize=11)
    return fig


# ---------------------------------------------------------------------------
# Lubrication chapter (§II.5): Figures II.16-II.20
# ---------------------------------------------------------------------------

REGIME_COLORS = {"boundary": "#fbb4ae", "mixed": "#fed9a6", "EHD": "#b3cde3", "hydrodynamic": "#ccebc5"}
MODEL_COLORS = {"buckingham": "C0", "benedict-kelley": "C3", "constant": "C2", "none": "0.5"}


def along_path(lub, values):
    """One pair's lubrication values from A to D (:meth:`gearlib.mesh.MeshCycle.along_path`)."""
    return lub.cycle.along_path(values)


def draw_regimes(ax, lam_max: float = 20.0):
    """Shade the lubrication regimes of report §II.5.1 on a lambda axis."""
    from .lubrication import REGIME_LIMITS, REGIMES

    edges = (0.0, *REGIME_LIMITS, lam_max)
    for name, lo, hi in zip(REGIMES, edges[:-1], edges[1:]):
        ax.axvspan(max(lo, 1e-3), hi, color=REGIME_COLORS[name], alpha=0.6, lw=0)
        ax.annotate(name, (np.sqrt(max(lo, 0.05) * hi), 0.97), xycoords=("data", "axes fraction"), ha="center", va="top", fontsize=9)


def figure_regimes(pair, transmitted_load: float, speeds_rpm, **lubrication) -> Figure:
    """Figure II.16 (reproduced as a computed, Stribeck-type chart).

    The report's thresholds of lambda shade the four regimes; on them lie
    gearlib's friction coefficients at the pitch-point neighbourhood (mean
    over the path) for each model, as the speed sweeps ``speeds_rpm`` and
    so moves lambda.  The report's own Figure II.16 is a qualitative
    sketch; the models here are the report's (Eqs. II.58-II.59), not a
    Stribeck curve.

    Parameters
    ----------
    pair : GearPair
        The gear pair.
    transmitted_load : float
        Load along the line of action. [N]
    speeds_rpm : array_like
        Pinion speeds to sweep. [rpm]
    **lubrication
        Passed to :func:`gearlib.lubrication.lubrication_cycle`
        (oil, roughness); ``model`` is set here.
    """
    import warnings

    from .lubrication import ValidityWarning, lubrication_cycle
    from .mesh import mesh_cycle

    cycle = mesh_cycle(pair, transmitted_load, positions=41)
    fig, ax = plt.subplots(figsize=(8, 4.8), layout="constrained")
    draw_regimes(ax, lam_max=40.0)   # room for the "hydrodynamic" label
    for model in ("buckingham", "benedict-kelley"):
        lam, f = [], []
        for rpm in speeds_rpm:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ValidityWarning)
                lub = lubrication_cycle(cycle, rpm, model=model, **lubrication)
            on = lub.in_mesh[0]
            lam.append(lub.specific_film[0][on].mean())
            f.append(lub.friction_coefficient[0][on].mean())
        ax.plot(lam, f, "o-", color=MODEL_COLORS[model], ms=3, label=f"{model} (Eq. {'II.58' if model == 'buckingham' else 'II.59'})")
    ax.set_xscale("log")
    ax.set_xlim(min(0.05, min(lam) * 0.8), 40.0)
    ax.set_ylim(0, None)
    ax.set_xlabel(r"specific film thickness $\lambda = h_{min}/S''$ (Eq. II.56)")
    ax.set_ylabel("mean friction coefficient along the path")
    ax.legend(fontsize=FONT_SMALL, loc="lower left")
    fig.suptitle(
        f"Figure II.16 (reproduced, computed): regimes and friction, speed {min(speeds_rpm):g}-{max(speeds_rpm):g} rpm",
        fontsize=10,
    )
    return fig


def draw_friction_along_path(ax, lub, label: str | None = None):
    """Friction coefficient of one pair along its engagement (Figures II.17-II.18)."""
    s, f = along_path(lub, lub.friction_coefficient)
    roll = np.degrees(s / lub.cycle.pair.pinion.base_radius)
    (line,) = ax.plot(roll, f, color=MODEL_COLORS.get(lub.model, "k"), lw=2, label=label or lub.model)
    _mark_points(ax, lub.cycle.pair)
    ax.set_xlabel("pinion roll angle [deg]")
    ax.set_ylabel("friction coefficient [-]")
    return line


def _mark_points(ax, pair):
    rb1 = pair.pinion.base_radius
    for key, value in pair.line_of_action_points.items():
        ax.axvline(np.degrees(value / rb1), color="0.7", lw=0.6, ls="--")
        ax.annotate(key, (np.degrees(value / rb1), 1.0), xycoords=("data", "axes fraction"), xytext=(0, 2), textcoords="offset points", ha="center", va="bottom", fontsize=9, fontweight="bold")


def figure_friction_coefficient(lubs, number: str) -> Figure:
    """Figures II.17 and II.18 (reproduced): friction coefficient against roll angle.

    Parameters
    ----------
    lubs : LubricationCycle or sequence of them
        One curve each, labelled by speed (same model expected).
    number : str
        The report's figure number for the title.
    """
    lubs = [lubs] if not isinstance(lubs, (list, tuple)) else list(lubs)
    fig, ax = plt.subplots(figsize=(7.5, 4.2), layout="constrained")
    styles = ["-", "--", ":", "-."]
    for k, lub in enumerate(lubs):
        line = draw_friction_along_path(ax, lub, label=f"{lub.speed_rpm:g} rpm")
        line.set_linestyle(styles[k % len(styles)])
    ax.set_ylim(0, None)
    ax.legend(fontsize=FONT_SMALL, loc="lower center", ncol=len(lubs))   # one row, below the curves
    names = {"buckingham": "Buckingham's model (Eq. II.58)", "benedict-kelley": "Benedict and Kelley's model (Eq. II.59)"}
    model = lubs[0].model
    fig.suptitle(
        f"Figure {number} (reproduced): friction coefficient, {names.get(model, model)}, "
        f"{lubs[0].cycle.transmitted_load / 4.4482216152605:g} lbf",
        fontsize=10,
    )
    return fig


def draw_friction_torques(ax, lub):
    """Friction torque of one pair along its engagement and the total over a cycle."""
    cycle = lub.cycle
    pair = cycle.pair
    force = np.where(lub.in_mesh, lub.friction_coefficient * lub.static_load, 0.0) * np.sign(lub.sliding_velocity)
    s, t1 = along_path(lub, -force * lub.arm_pinion)
    _, t2 = along_path(lub, force * lub.arm_gear)
    scale = 1 / (4.4482216152605 * INCH)  # N m -> lb in
    roll = np.degrees(s / pair.pinion.base_radius)
    ax.plot(roll, t1 * scale, color="C0", lw=2, label="one pair, on the pinion")
    ax.plot(roll, t2 * scale, color="C1", lw=2, label="one pair, on the gear")
    total1, total2 = lub.friction_torques()
    roll_cycle = np.degrees(cycle.roll_angle)
    ax.plot(roll_cycle, total1 * scale, color="C0", lw=1, ls=":", label="all pairs, on the pinion (one cycle)")
    ax.plot(roll_cycle, total2 * scale, color="C1", lw=1, ls=":", label="all pairs, on the gear (one cycle)")
    ax.axhline(0, color="0.3", lw=0.6)
    _mark_points(ax, pair)
    ax.set_xlabel("pinion roll angle [deg]")
    ax.set_ylabel("friction torque [lb in]")
    ax.legend(fontsize=FONT_SMALL, loc="lower left")


def figure_friction_torques(lub, number: str) -> Figure:
    """Figures II.19 and II.20 (reproduced): friction torque along the contact path."""
    fig, ax = plt.subplots(figsize=(7.5, 4.6), layout="constrained")
    draw_friction_torques(ax, lub)
    names = {"buckingham": "Buckingham's model", "benedict-kelley": "Benedict and Kelley's model"}
    fig.suptitle(
        f"Figure {number} (reproduced): friction torque along the path, {names.get(lub.model, lub.model)}, "
        f"{lub.speed_rpm:g} rpm, {lub.cycle.transmitted_load / 4.4482216152605:g} lbf",
        fontsize=10,
    )
    return fig


def draw_film_along_path(ax, lub, twin=None):
    """Minimum film thickness of one pair along its engagement, with a lambda scale.

    The right-hand axis reads the same curve as ``lambda = h_min / S''``
    (Eq. II.56), with the regime limits of §II.5.1 marked on it.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target axes.
    lub : gearlib.lubrication.LubricationCycle
        The lubrication cycle.
    twin : matplotlib.axes.Axes, optional
        The right-hand axes for the lambda scale: an ``ax.twinx()`` made
        before (and cleared since), as a live explorer keeps it; by default
        a new ``ax.twinx()``.

    Returns
    -------
    matplotlib.axes.Axes
        The right-hand axes.
    """
    from .lubrication import REGIME_LIMITS

    s, h = along_path(lub, lub.film_thickness)
    roll = np.degrees(s / lub.cycle.pair.pinion.base_radius)
    h_uin = h / INCH * 1e6
    ax.plot(roll, h_uin, color="C4", lw=2, label=r"$h_{min}$ (Dowson-Higginson)")
    ax.set_ylabel(r"$h_{min}$ [µin]")
    ax.set_xlabel("pinion roll angle [deg]")
    top = h_uin.max() * 1.3
    ax.set_ylim(0, top)
    roughness_uin = lub.composite_roughness / INCH * 1e6
    for limit in REGIME_LIMITS:
        if limit * roughness_uin < top:
            ax.axhline(limit * roughness_uin, color="0.4", lw=0.8, ls=":")
            ax.annotate(f"λ = {limit:g}", (roll[0], limit * roughness_uin), xytext=(2, 2), textcoords="offset points", fontsize=FONT_SMALL)
    twin = ax.twinx() if twin is None else _as_right_twin(twin)
    twin.set_ylim(0, top / roughness_uin)
    twin.set_ylabel(r"$\lambda = h_{min}/S''$ [-]")
    _mark_points(ax, lub.cycle.pair)
    ax.legend(fontsize=FONT_SMALL, loc="lower center")
    return twin


def _as_right_twin(twin):
    """Give a cleared ``twinx`` axes back what ``Axes.twinx`` set and ``Axes.clear`` undid; return it."""
    twin.yaxis.tick_right()
    twin.yaxis.set_label_position("right")
    twin.yaxis.set_offset_position("right")
    twin.xaxis.set_visible(False)
    twin.patch.set_visible(False)
    return twin


# ---------------------------------------------------------------------------
# Dynamics chapter (§III.1-III.2): Figures III.1-III.3 and the mode shapes
# ---------------------------------------------------------------------------


def _spring(ax, x0, x1, y, turns=5, amplitude=0.08, **kw):
    xs = np.linspace(x0, x1, 2 * turns + 3)
    ys = np.full_like(xs, y)
    ys[1:-1:2] += amplitude
    ys[2:-1:2] -= amplitude
    ys[1], ys[-2] = y, y
    ax.plot(xs, ys, **kw)


def figure_model_schematic() -> Figure:
    """Figure III.1 (schematic): the four-inertia torsional model of the gear system.

    A drawing, not a computed result: motor, pinion, gear and load inertias,
    the two torsional shafts, and the mesh spring ``K_g(t)`` with damper
    ``C_g`` along the line of action.
    """
    fig, ax = plt.subplots(figsize=(9, 4.2), layout="constrained")
    ax.set_axis_off()
    ax.set_aspect("equal")
    discs = [(0.0, 1.6, 0.45, "motor $J_M$", "$T_M$"), (2.4, 1.6, 0.35, "pinion $J_1$", r"$T_{f1}(t)$"),
             (2.4, 0.0, 0.35, "gear $J_2$", r"$T_{f2}(t)$"), (4.8, 0.0, 0.45, "load $J_L$", "$T_L(t)$")]
    for x, y, r, label, torque in discs:
        ax.add_patch(plt.Rectangle((x - 0.12, y - r), 0.24, 2 * r, color="#9ecae1", ec="k"))
        ax.annotate(label, (x, y - r - 0.12), ha="center", va="top", fontsize=10)
        ax.annotate(torque, (x, y + r + 0.08), ha="center", va="bottom", fontsize=10, color="C3")
    _spring(ax, 0.12, 2.28, 1.6, color="k", lw=1)
    ax.annotate(r"$K_{s1}$, $C_{s1}$", (1.2, 1.75), ha="center", fontsize=10)
    _spring(ax, 2.52, 4.68, 0.0, color="k", lw=1)
    ax.annotate(r"$K_{s2}$, $C_{s2}$", (3.6, 0.15), ha="center", fontsize=10)
    ys = np.linspace(1.25, 0.35, 13)
    xs = 2.0 + 0.08 * np.array([0, 0, 1, -1, 1, -1, 1, -1, 1, -1, 1, 0, 0])
    ax.plot(xs, ys, color="k", lw=1)
    ax.plot([2.8, 2.8], [1.25, 0.95], color="k", lw=1)
    ax.add_patch(plt.Rectangle((2.72, 0.65), 0.16, 0.3, fill=False, ec="k"))
    ax.plot([2.8, 2.8], [0.65, 0.35], color="k", lw=1)
    ax.annotate(r"$K_g(t)$", (1.85, 0.8), ha="right", va="center", fontsize=10)
    ax.annotate(r"$C_g$", (2.95, 0.8), ha="left", va="center", fontsize=10)
    ax.annotate("mesh along the line of action:\n" r"$x = R_{b1}\theta_1 - R_{b2}\theta_2$, backlash $B_h$", (3.3, 1.3), fontsize=9)
    ax.set_xlim(-0.7, 6.2)
    ax.set_ylim(-0.8, 2.4)
    fig.suptitle("Figure III.1 (schematic): the spur gear system and its four-inertia model", fontsize=11)
    return fig


def figure_flow_chart() -> Figure:
    """Figure III.2 (schematic): the computational procedure, as gearlib carries it out."""
    steps = [
        "gear data, load, speed\n(case file or sliders)",
        "geometry: A B P C D, roll angles\n(gearlib.geometry)",
        "tooth and mesh stiffness, load sharing\n(gearlib.stiffness, gearlib.mesh)",
        "film, friction torques; shafts, inertias\n(gearlib.lubrication, gearlib.shafts)",
        "natural frequencies, critical speeds\n(gearlib.modal)",
        "period map over n intervals x m substeps:\nexact propagators, contact cases III.3-III.10",
        "periodic? affine: one linear solve;\nseparation: Newton (or the report's averaging, III.2)",
        "dynamic load, dynamic factor, separation\n(DynamicResponse) -> study, plots, CLI",
    ]
    fig, ax = plt.subplots(figsize=(6.5, 9), layout="constrained")
    ax.set_axis_off()
    for k, text in enumerate(steps):
        y = -k * 1.15
        ax.add_patch(plt.Rectangle((-2.4, y - 0.4), 4.8, 0.8, fc="#deebf7", ec="k"))
        ax.text(0, y, text, ha="center", va="center", fontsize=9)
        if k < len(steps) - 1:
            ax.annotate("", xy=(0, y - 0.75), xytext=(0, y - 0.4), arrowprops=dict(arrowstyle="-|>", color="k"))
    # the loop goes back up: from the periodicity test to the next period map
    ax.annotate("", xy=(2.4, -5 * 1.15), xytext=(2.4, -6 * 1.15), arrowprops=dict(arrowstyle="-|>", color="C3", connectionstyle="arc3,rad=0.6"))
    ax.text(2.75, -5.6 * 1.15, "not yet periodic:\nnext iterate", fontsize=FONT_SMALL, color="C3", va="center")
    ax.set_xlim(-2.6, 4.0)
    ax.set_ylim(-len(steps) * 1.15 + 0.5, 0.6)
    fig.suptitle("Figure III.2 (schematic): flow chart of the computational procedure", fontsize=11)
    return fig


def figure_mode_shapes(modal) -> Figure:
    """Mode shapes of the four-inertia model (report §III.2)."""
    from .modal import DOF_NAMES

    fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
    for k in range(modal.mode_shapes.shape[1]):
        ax.plot(range(4), modal.mode_shapes[:, k], "o-", lw=2,
                label=f"mode {k + 1}: {modal.natural_frequencies[k]:.1f} Hz, critical speed {modal.critical_speeds[k]:.1f} rpm")
    ax.axhline(0, color="0.4", lw=0.6)
    ax.set_xticks(range(4), DOF_NAMES)
    ax.set_ylabel("relative amplitude [-]")
    ax.set_ylim(-1.15, 1.6)
    ax.legend(fontsize=FONT_SMALL, loc="upper center")
    fig.suptitle("Mode shapes of the four-inertia model (§III.2)", fontsize=11)
    return fig


def draw_dynamic_load(ax, responses, static_cycle=None, per_tooth: bool = True, labels=None):
    """Dynamic load against roll angle at several speeds (Figure III.3).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target axes.
    responses : sequence of DynamicResponse
        One curve each; where the teeth separate the curve is marked with x.
    static_cycle : MeshCycle or None
        Draws its static load sharing for reference, and the points A-D.
    per_tooth : bool
        Plot one tooth pair's load from A to D (the report's quantity); else
        the total mesh force over one cycle.
    labels : sequence of str or None
        Legend labels, default the speed and dynamic factor of each.
    """
    scale = 1 / 4.4482216152605  # N -> lb
    labels = labels or [f"{r.speed_rpm:g} rpm (DF {r.dynamic_factor:.2f})" for r in responses]
    for r, label in zip(responses, labels):
        roll = np.degrees(r.tooth_roll_angle if per_tooth else r.roll_angle)
        load = (r.tooth_load if per_tooth else r.dynamic_load) * scale
        separated = r.tooth_separation if per_tooth else r.separation
        (line,) = ax.plot(roll, load, lw=1.6, label=label)
        if separated.any():
            ax.plot(roll[separated], load[separated], "x", color=line.get_color(), ms=5)
    if static_cycle is not None:
        s, w = along_path_static(static_cycle) if per_tooth else (static_cycle.position, static_cycle.load.sum(axis=0))
        ax.plot(np.degrees(s / static_cycle.pair.pinion.base_radius), w * scale, color="k", lw=2, ls="--", label="static load sharing")
        _mark_points(ax, static_cycle.pair)
    ax.set_xlabel("pinion roll angle [deg]")
    ax.set_ylabel("tooth load [lb]" if per_tooth else "dynamic mesh load [lb]")
    ax.set_ylim(bottom=min(0.0, ax.get_ylim()[0]))
    ax.legend(fontsize=FONT_SMALL, loc="upper right")


def along_path_static(cycle):
    """Static load of one pair from A to D. [m], [N]"""
    return cycle.along_path(cycle.load)


def figure_dynamic_load(responses, static_cycle=None) -> Figure:
    """Figure III.3 (reproduced): dynamic loads at different speeds."""
    fig, ax = plt.subplots(figsize=(8, 5), layout="constrained")
    draw_dynamic_load(ax, responses, static_cycle)
    fig.suptitle("Figure III.3 (reproduced): dynamic tooth load along the path at several speeds (x: teeth separate)", fontsize=10)
    return fig


# ---------------------------------------------------------------------------
# Parametric study (§III.3): Figures III.4-III.11
# ---------------------------------------------------------------------------


def draw_branches(ax, sweep, color="C0", label="gearlib", lw=2.0, separation=True, down_color=None, ls="-"):
    """Dynamic factor against speed: each branch of a two-way sweep, and its jumps.

    The branch swept up is drawn in ``ls`` (solid); where the branch swept
    down differs from it (a band of coexisting solutions) that one is drawn
    dashed, in ``down_color``; each branch neither run reaches
    (:attr:`gearlib.study.SweepResult.others`, found from seeded starts) is
    dotted; the unstable orbits between a branch's folds, where the sweep
    traced them (:attr:`gearlib.study.SweepResult.unstable`), are dashed grey; each jump is a vertical arrow from the branch's last dynamic
    factor to the one it lands on.  An open circle marks each speed where
    the envelope's motion is not a period-1 orbit (a period-k orbit, or the
    envelope of a motion that is not periodic).  A one-direction
    sweep is one line.  With ``separation``, a tick along the bottom marks
    each speed where the teeth separate (on the envelope).
    """
    down_color = down_color or color
    order = np.argsort(sweep.speed_rpm, kind="stable")
    speed = sweep.speed_rpm[order]
    if sweep.up is None or sweep.down is None:
        ax.plot(speed, sweep.dynamic_factor[order], color=color, lw=lw, ls=ls, label=label)
    else:
        ax.plot(speed, sweep.up.dynamic_factor[order], color=color, lw=lw, ls=ls, label=f"{label}, swept up")
        apart = sweep.runs_differ[order]
        if apart.any():
            ax.plot(speed, np.where(apart, sweep.down.dynamic_factor[order], np.nan), color=down_color, lw=lw, ls="--",
                    label=f"{label}, swept down")
        for k, (speeds, factors, stable) in enumerate(sweep.unstable):
            ax.plot(speeds, factors, color="0.45", lw=0.8 * lw, ls=(0, (4, 3)), label=f"{label}, unstable orbits between the folds" if k == 0 else None)
        for k, other in enumerate(sweep.others):
            ax.plot(other.speed_rpm, np.where(other.converged & other.stable, other.dynamic_factor, np.nan), color=down_color,
                    lw=0.8 * lw, ls=":", label=f"{label}, other stable branch" if k == 0 else None)
        for jump in sweep.jumps:
            ax.annotate("", xy=(jump.speed_rpm, jump.dynamic_factor_after), xytext=(jump.speed_rpm, jump.dynamic_factor_before),
                        arrowprops=dict(arrowstyle="-|>", color=color if jump.direction == "up" else down_color, lw=1.0, shrinkA=0, shrinkB=0))
    if sweep.response_type is not None:
        other_motion = sweep.response_type != "period-1"
        if other_motion.any():
            ax.plot(sweep.speed_rpm[other_motion], sweep.dynamic_factor[other_motion], "o", mfc="none", mec=color, ms=4, lw=0,
                    label="no stable period-1 orbit: period-k or not periodic (envelope)")
    if separation:
        sep = sweep.separated
        ax.plot(sweep.speed_rpm[sep], np.full(int(sep.sum()), 0.02), "|", color="C3", ms=6, transform=ax.get_xaxis_transform(),
                label="teeth separate (envelope)")


def figure_dynamic_factor(sweep, critical_speeds=None, label: str = "gearlib", compare=None, title: str | None = None) -> Figure:
    """Figure III.4 (reproduced): dynamic factor against speed, both branches, the jumps and the resonances marked.

    Parameters
    ----------
    sweep : gearlib.study.SweepResult
        The sweep drawn first (:func:`draw_branches`: swept up solid, swept
        down dashed where it differs, jumps as arrows).
    critical_speeds : array_like or None
        Critical speeds to mark, dashed. [rpm]
    label : str
        Legend label of ``sweep``.
    compare : dict or None
        ``{label: (sweep, critical_speeds)}``: further systems drawn beside it
        (thinner, dash-dotted, their critical speeds dotted, their peaks
        annotated to the left), e.g. the same system on another mesh stiffness.
    title : str or None
        The figure's title (default: Figure III.4's).
    """
    fig, ax = plt.subplots(figsize=(8, 5.4 if compare else 4.6), layout="constrained")
    series = [(label, sweep, critical_speeds, ("C0", "C1"), "-", 1)] + [
        (name, other, speeds, (f"C{2 * k + 2}", f"C{2 * k + 3}"), "-.", -1) for k, (name, (other, speeds)) in enumerate((compare or {}).items())]
    for k, (name, result, speeds, (color, down_color), style, side) in enumerate(series):
        draw_branches(ax, result, color=color, label=name, lw=2 if k == 0 else 1.4, separation=k == 0, down_color=down_color, ls=style)
        for peak in result.peaks:
            if peak.kind in ("main", "parametric"):
                where = {"down": ", swept down", "up": ", swept up"}.get(result.branch_of(peak), "") if result.direction == "both" else ""
                ax.annotate(
                    f"{peak.kind} resonance{where}\n{peak.speed_rpm:.0f} rpm, DF {peak.dynamic_factor:.2f}",
                    # the first system's labels above and to the right of its peaks, the others' below and to the
                    # left: two systems' peaks at nearby speeds would otherwise put their labels on each other
                    (peak.speed_rpm, peak.dynamic_factor), xytext=(12 * side, 8 if side > 0 else -10), textcoords="offset points",
                    fontsize=FONT_SMALL, ha="left" if side > 0 else "right", va="bottom" if side > 0 else "top", color="k" if k == 0 else color,
                    arrowprops=dict(arrowstyle="-", color="0.4" if k == 0 else color),
                )
        if speeds is not None:
            for n in speeds:
                if result.speed_rpm.min() <= n <= result.speed_rpm.max():
                    ax.axvline(n, color="0.5" if k == 0 else color, ls="--" if k == 0 else ":", lw=0.8)
                    ax.annotate(f"critical {n:.0f} rpm", (n, 1.0), xycoords=("data", "axes fraction"), xytext=(2 * side, -12 - 11 * k),
                                textcoords="offset points", fontsize=FONT_SMALL, ha="left" if side > 0 else "right", color="0.4" if k == 0 else color)
    ax.set_xlabel("pinion speed [rpm]")
    ax.set_ylabel("dynamic factor (dynamic / static load)")
    ax.set_ylim(bottom=0, top=max(float(np.nanmax(result.dynamic_factor)) for _, result, *_ in series) * 1.25)
    if compare:  # below the axes: inside, it would cover the curves or the annotations
        fig.legend(*ax.get_legend_handles_labels(), fontsize=FONT_SMALL, loc="outside lower center", ncol=2)
    else:
        ax.legend(fontsize=FONT_SMALL, loc="upper right")
    fig.suptitle(title or "Figure III.4 (reproduced): dynamic load response against speed", fontsize=11)
    return fig


def figure_response_surface(sweep) -> Figure:
    """Figure III.5 (reproduced): dynamic factor over speed and contact position (3-D)."""
    fig = plt.figure(figsize=(8.5, 6), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    n = sweep.dynamic_load.shape[1]
    position, speed = np.meshgrid(np.arange(1, n + 1), sweep.speed_rpm)
    ax.plot_surface(speed, position, sweep.dynamic_load / sweep.static_load, cmap="viridis", linewidth=0, antialiased=True, rcount=80, ccount=60)
    ax.set_xlabel("speed [rpm]")
    ax.set_ylabel(f"contact position (1-{n}, one mesh cycle)")
    ax.set_zlabel("dynamic load / static load")
    ax.view_init(elev=30, azim=-60)
    fig.suptitle("Figure III.5 (reproduced): system dynamic response", fontsize=11)
    return fig


def figure_response_contour(sweep, pair=None) -> Figure:
    """Figure III.6 (reproduced): contour of the dynamic factor, separation shaded.

    Positions are numbered 1 to n over one mesh cycle (the report's 121),
    1 at A.  With ``pair`` (the sweep's :class:`gearlib.geometry.GearPair`),
    the points A, B and C of the line of action are marked: the cycle runs
    from A to C, the double-contact zone from A to B (where the report
    places the separation), single contact from B to C.
    """
    fig, ax = plt.subplots(figsize=(8.5, 5.4), layout="constrained")
    n = sweep.dynamic_load.shape[1]
    position = np.arange(1, n + 1)
    ratio = sweep.dynamic_load / sweep.static_load
    contour = ax.contour(position, sweep.speed_rpm, ratio, levels=12, cmap="viridis", linewidths=1)
    ax.clabel(contour, fontsize=FONT_SMALL, fmt="%.1f")
    ax.contourf(position, sweep.speed_rpm, sweep.separation.astype(float), levels=[0.5, 1.5], colors=["#fb9a99"], alpha=0.6)
    ax.plot([], [], "s", color="#fb9a99", label="teeth separate")
    peak_position = np.argmax(ratio, axis=1) + 1
    ax.plot(peak_position, sweep.speed_rpm, ".", color="k", ms=3, label="highest load at each speed")
    if pair is not None and sweep.roll_angle is not None:
        path = sweep.roll_angle * pair.pinion.base_radius
        points = pair.line_of_action_points
        if points["B"] < points["C"]:
            b = float(np.interp(points["B"], path, position))
            ax.axvspan(position[0], b, color=ZONE_COLORS["double"], alpha=0.08, lw=0, label="double contact A-B")
            names = ("A", "B", "C")
        else:  # high contact ratio: three pairs while the pair two base pitches ahead is on the path
            end = float(np.interp(points["D"] - 2 * pair.base_pitch, path, position))
            ax.axvspan(position[0], end, color=ZONE_COLORS["triple"], alpha=0.08, lw=0, label="triple contact")
            names = ("A", "C")
        for name in names:
            at = float(np.interp(points[name], path, position, right=np.nan))
            if name == "C" and not np.isfinite(at):  # the cycle ends one base pitch after A, at C
                at = float(n)
            ax.axvline(at, color="k", lw=1.0, ls="--")
            ax.annotate(name, (at, 1.0), xycoords=("data", "axes fraction"), xytext=(0, 3), textcoords="offset points",
                        ha="center", va="bottom", fontsize=10, fontweight="bold")
    ax.set_xlabel(f"contact position (1 to {n} over one mesh cycle, 1 = A)")
    ax.set_ylabel("pinion speed [rpm]")
    fig.legend(*ax.get_legend_handles_labels(), fontsize=FONT_SMALL, loc="outside lower center", ncol=3)
    fig.suptitle("Figure III.6 (reproduced): contour plot of the dynamic response (dynamic / static load)", fontsize=11)
    return fig


LOG_SCALE_RATIO = 20.0
"""Where the largest dynamic factor of a figure exceeds this many times the smallest (a rattle across
the backlash beside ordinary resonances), its axis is logarithmic, so that every curve stays
readable; otherwise linear from zero. [-]"""


def dynamic_factor_scale(ax, factors) -> None:
    """A linear dynamic-factor axis from zero, or a logarithmic one where the curves span more than :data:`LOG_SCALE_RATIO`."""
    values = np.concatenate([np.ravel(f) for f in factors])
    values = values[np.isfinite(values) & (values > 0)]
    if values.size and values.max() > LOG_SCALE_RATIO * values.min():
        ax.set_yscale("log")
        ax.set_ylabel(ax.get_ylabel().split(" (")[0] + (" (envelope)" if " (envelope" in ax.get_ylabel() else "") + ", log scale")
    else:
        ax.set_ylim(bottom=0)


def figure_parameter_effect(results: dict, parameter_label: str, number: str, title: str) -> Figure:
    """Figures III.7-III.11 (reproduced): dynamic factor against speed for each parameter value.

    Each curve is the sweep's :attr:`~gearlib.study.SweepResult.dynamic_factor`
    (for a two-way sweep the envelope of every stable solution); its legend gives the
    highest peak of that curve.
    """
    fig, ax = plt.subplots(figsize=(8, 5.2), layout="constrained")
    for value, sweep in results.items():
        peak = sweep.peaks[0] if sweep.peaks else None
        where = "envelope peak" if sweep.direction == "both" else "peak"
        label = f"{parameter_label} = {value:g}" + (f"  ({where} {peak.dynamic_factor:.3f} at {peak.speed_rpm:.0f} rpm)" if peak else "")
        ax.plot(sweep.speed_rpm, sweep.dynamic_factor, lw=1.6, label=label)
    ax.set_xlabel("pinion speed [rpm]")
    ax.set_ylabel("dynamic factor" + (" (envelope of every stable solution found)" if any(s.direction == "both" for s in results.values()) else ""))
    dynamic_factor_scale(ax, [sweep.dynamic_factor for sweep in results.values()])
    # below the axes: inside, a legend can cover a peak
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=FONT_SMALL, loc="outside lower center", ncol=1 if max(map(len, labels)) > 40 else 2)
    fig.suptitle(f"Figure {number} (reproduced): {title}", fontsize=11)
    return fig


# ---------------------------------------------------------------------------
# Comparison chapter (§III.4): Figure III.12
# ---------------------------------------------------------------------------


def rating_curves(ratings: dict) -> dict:
    """``{label: load_ratio}`` of :func:`gearlib.ratings.pair_ratings` for plotting."""
    labels = {
        "agma_ross": "AGMA 1927 (Ross, Eq. III.17), as 1/Kv",
        "agma_wellauer": "AGMA precision 1959 (Wellauer, Eq. III.18), as 1/Kv",
        "buckingham": "Buckingham (Eqs. III.19-III.23), Wd/W",
        "agma_2001": "ANSI/AGMA 2001-D04 Kv",
        "iso_6336": "ISO 6336-1 Method B Kv",
    }
    return {labels[k]: np.asarray(v["load_ratio"], dtype=float) for k, v in ratings.items()}


def draw_comparison(ax, sweep, ratings: dict, digitized=()):
    """Draw Figure III.12: gearlib's dynamic factor against the formulas, on one axis.

    Every curve is the dynamic load over the static load: factors that
    divide the load (AGMA 1927, 1959) are drawn as their reciprocals.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target axes.
    sweep : gearlib.study.SweepResult
        gearlib's simulation.
    ratings : dict
        :func:`gearlib.ratings.pair_ratings` at the sweep's speeds.
    digitized : sequence of gearlib.datasets.DigitizedCurve
        Digitized data, drawn as markers with their source in the legend.
    """
    two_way = sweep.direction == "both"
    ax.plot(sweep.speed_rpm, sweep.dynamic_factor, color="k", lw=2.2,
            label="gearlib simulation, envelope of every stable solution" if two_way else "gearlib simulation (this model)")
    if two_way:
        ax.plot(sweep.up.speed_rpm, sweep.up.dynamic_factor, color="0.45", lw=1.0, ls=":", label="gearlib, swept up only")
    styles = ["--", "-.", ":", (0, (5, 2)), (0, (3, 1, 1, 1))]
    for k, (label, ratio) in enumerate(rating_curves(ratings).items()):
        ax.plot(sweep.speed_rpm, ratio, lw=1.6, ls=styles[k % len(styles)], label=label)
    for curve in digitized:
        ax.plot(curve.data["speed_rpm"], curve.data["dynamic_factor"], "o", ms=4, label=f"{curve.name} (digitized: {curve.source[:40]})")
    ax.set_xlabel("pinion speed [rpm]")
    ax.set_ylabel("dynamic load / static load")
    ax.set_ylim(0.8, max(4.0, float(np.nanmax(sweep.dynamic_factor)) * 1.1))
    ax.legend(fontsize=FONT_SMALL, loc="upper left")


def figure_comparison(sweep, ratings: dict, digitized=()) -> Figure:
    """Figure III.12 (reproduced): simulation, empirical formulas and today's standards."""
    fig, ax = plt.subplots(figsize=(8.5, 5), layout="constrained")
    draw_comparison(ax, sweep, ratings, digitized)
    fig.suptitle("Figure III.12 (reproduced): simulation, empirical formulas and today's standards", fontsize=10)
    return fig


# ---------------------------------------------------------------------------
# Parametric study (§III.3.2): Figure III.7 in the report's form
# ---------------------------------------------------------------------------


def draw_load_effect(ax, table):
    """Maximum dynamic load [lb] against transmitted load [lb], one curve per speed (Figure III.7).

    ``table`` is :func:`gearlib.study.load_effect`.  The branch swept up is
    drawn solid with circles; where the branch swept down differs at some
    load (a band of coexisting solutions), it is drawn dashed with squares
    in the same colour.  The dotted line is dynamic load = transmitted load
    (a dynamic factor of 1).
    """
    scale = 1 / 4.4482216152605  # N -> lb
    for k, (rpm, rows) in enumerate(table.groupby("speed_rpm", sort=False)):
        color = f"C{k}"
        load = rows["transmitted_load_N"].to_numpy() * scale
        ax.plot(load, rows["up_N"].to_numpy() * scale, "o-", color=color, lw=1.6, ms=4,
                label=f"{rpm:.0f} rpm" + (", swept up" if rows["coexist"].any() else ""))
        if rows["coexist"].any():
            ax.plot(load, rows["down_N"].to_numpy() * scale, "s--", color=color, lw=1.4, ms=4, mfc="none",
                    label=f"{rpm:.0f} rpm, swept down")
    top = float(table["transmitted_load_N"].max()) * scale
    ax.plot([0, top], [0, top], ":", color="0.4", lw=1.0, label="dynamic load = transmitted load")
    ax.set_xlim(0, top * 1.05)
    ax.set_ylim(0, float(table[["up_N", "down_N"]].to_numpy().max()) * scale * 1.08)
    ax.set_xlabel("transmitted load [lb]")
    ax.set_ylabel("maximum dynamic load [lb]")
    ax.legend(fontsize=FONT_SMALL, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)  # below: the curves fill the axes


def figure_load_effect(loads: dict, speeds_rpm, with_speed_panel: bool = True) -> Figure:
    """Figure III.7 (reproduced): the maximum dynamic load against the transmitted load, one curve per speed.

    The left panel's data are :func:`gearlib.study.load_effect`.

    Parameters
    ----------
    loads : dict
        ``{transmitted load [N]: SweepResult}`` (:func:`gearlib.study.parameter_study`
        over ``"transmitted_load"``), on one speed grid.
    speeds_rpm : array_like
        The speeds of the curves (the nearest of the grid). [rpm]
    with_speed_panel : bool
        Add a second panel: the dynamic factor against speed for each load
        (the envelope of every stable solution), the chosen speeds marked.
    """
    from .study import load_effect

    table = load_effect(loads, speeds_rpm)
    if with_speed_panel:
        fig, (ax, ax_speed) = plt.subplots(1, 2, figsize=(11, 5.6), layout="constrained", width_ratios=(1, 1.15))
    else:
        fig, ax = plt.subplots(figsize=(6.5, 5.6), layout="constrained")
    draw_load_effect(ax, table)
    ax.set_title("the report's form: one curve per speed", fontsize=10)
    if with_speed_panel:
        for value, sweep in loads.items():
            ax_speed.plot(sweep.speed_rpm, sweep.dynamic_factor, lw=1.4, label=f"{value / 4.4482216152605:g} lb")
        for rpm in table["speed_rpm"].unique():
            ax_speed.axvline(rpm, color="0.6", lw=0.8, ls=":")
        ax_speed.set_xlabel("pinion speed [rpm]")
        ax_speed.set_ylabel("dynamic factor (envelope of every stable solution)")
        ax_speed.set_ylim(bottom=0)
        ax_speed.set_title("the same sweeps against speed (dotted: the speeds at left)", fontsize=10)
        ax_speed.legend(fontsize=FONT_SMALL, loc="upper right", title="transmitted load", title_fontsize=FONT_SMALL)
    fig.suptitle("Figure III.7 (reproduced): effect of the applied load on the dynamic load", fontsize=11)
    return fig


# ---------------------------------------------------------------------------
# Quiet gears (beyond the report): tip relief and contact ratio, chapter 8
# ---------------------------------------------------------------------------

MICROINCH = INCH * 1e-6
"""One microinch, the report's unit of tooth deflection and relief. [m]"""
LBF = 4.4482216152605
"""One pound-force. [N]"""


def draw_profile_deviations(ax, cycle):
    """Each gear's profile deviation [µin] over its active profile, against its own roll angle [deg]."""
    for (which, (roll, _diameter, deviation)), style in zip(cycle.deviation_curves().items(), ("-", "--")):
        ax.plot(np.degrees(roll), deviation / MICROINCH, ls=style, lw=1.8, label=which)
    ax.set_xlabel("roll angle of the gear [deg]")
    ax.set_ylabel("material removed [µin]")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=FONT_SMALL, loc="upper left")


def draw_pair_separation(ax, cycle):
    """One tooth pair's separation [µin] along its path A to D (both teeth's deviations), the points A-D marked."""
    position, separation = cycle.along_path(cycle.pair_separation)
    order = np.argsort(position)
    ax.plot(np.degrees(position[order] / cycle.pair.pinion.base_radius), separation[order] / MICROINCH, color="C2", lw=1.8,
            label="pair separation e")
    _mark_points(ax, cycle.pair)
    ax.set_xlabel("pinion roll angle [deg]")
    ax.set_ylabel("separation of the pair [µin]")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=FONT_SMALL, loc="upper center")


def figure_quiet_modification(cycle, title: str = "") -> Figure:
    """The profile deviations of both gears and one pair's separation along its path (:mod:`gearlib.modification`).

    Parameters
    ----------
    cycle : gearlib.mesh.MeshCycle
        A cycle with modifications (e.g. the ``nasa-gear-noise-rig`` preset's).
    title : str
        The figure's title.
    """
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4.2), layout="constrained")
    draw_profile_deviations(left, cycle)
    left.set_title("each gear's tip relief", fontsize=10)
    draw_pair_separation(right, cycle)
    right.set_title("one pair's separation, A to D", fontsize=10, pad=14)
    fig.suptitle(title or "Profile deviations and the pair separation they make", fontsize=11)
    return fig


def _mark_design_load(ax, design_load):
    """A dotted vertical line at ``design_load`` [N] (in lb on the axis), labelled at its top; nothing for None."""
    if design_load is None:
        return
    ax.axvline(design_load / LBF, color="0.5", ls=":", lw=1.2)
    ax.annotate(f"design load {design_load / LBF:.0f} lb", (design_load / LBF, 1.0), xycoords=("data", "axes fraction"),
                xytext=(4, -12), textcoords="offset points", fontsize=FONT_SMALL, color="0.3")


def figure_harris_map(table, design_load: float | None = None) -> Figure:
    """Harris's map: peak-to-peak loaded static transmission error [µin] against load [lb], one curve per relief.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`gearlib.quiet.harris_map`.
    design_load : float or None
        A load to mark, dotted. [N]
    """
    fig, ax = plt.subplots(figsize=(8, 5), layout="constrained")
    for k, (label, rows) in enumerate(table.groupby("relief", sort=False)):
        ax.plot(rows.transmitted_load_N / LBF, rows.te_peak_to_peak_m / MICROINCH, "-o", ms=3, lw=1.8 if k else 2.4,
                color="k" if label == "no relief" else f"C{k}", label=label)
    _mark_design_load(ax, design_load)
    ax.set_xlabel("transmitted load along the line of action [lb]")
    ax.set_ylabel("static transmission error, peak to peak [µin]")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    fig.legend(*ax.get_legend_handles_labels(), fontsize=FONT_SMALL, loc="outside lower center", ncol=3, title="tip relief on both gears",
               title_fontsize=FONT_SMALL)
    fig.suptitle("Harris map: loaded static transmission error against load for several tip reliefs", fontsize=11)
    return fig


def _sweep_curves(ax, sweeps: dict, speed_range=None):
    """Each sweep's envelope (solid) and, where it differs, its branch swept up (thin dashed), one colour each."""
    for k, (label, sweep) in enumerate(sweeps.items()):
        color = f"C{k}"
        ax.plot(sweep.speed_rpm, sweep.dynamic_factor, color=color, lw=1.8, label=f"{label} (envelope)")
        if sweep.up is not None and np.any(sweep.runs_differ | (sweep.branch == "seeded")):
            ax.plot(sweep.speed_rpm, sweep.up.dynamic_factor, color=color, lw=1.0, ls="--", label=f"{label}, swept up")
    if speed_range is not None:
        ax.axvspan(*speed_range, color="0.92", zorder=0, label="operating range")
    ax.set_xlabel("pinion speed [rpm]")
    ax.set_ylabel("dynamic factor (dynamic / static load)")
    ax.set_ylim(bottom=0)


def figure_relief_dynamic_factor(sweeps: dict, speed_range=None, title: str = "") -> Figure:
    """The dynamic factor against speed for several tip reliefs: the envelope of every stable solution, and the branch swept up where they differ.

    Parameters
    ----------
    sweeps : dict
        ``{label: SweepResult}`` (:func:`gearlib.quiet.relief_study`).
    speed_range : (float, float) or None
        An operating range to shade. [rpm]
    title : str
        The figure's title.
    """
    fig, ax = plt.subplots(figsize=(8, 5.4), layout="constrained")
    _sweep_curves(ax, sweeps, speed_range)
    fig.legend(*ax.get_legend_handles_labels(), fontsize=FONT_SMALL, loc="outside lower center", ncol=2)
    fig.suptitle(title or "Dynamic factor against speed for several tip reliefs (both branches)", fontsize=11)
    return fig


def figure_best_relief(best) -> Figure:
    """The grid search for the best relief: the design dynamic factor over the operating range against the relief amount.

    Parameters
    ----------
    best : gearlib.quiet.BestRelief
        The search; one curve per relief length, the best point ringed.
    """
    fig, ax = plt.subplots(figsize=(8, 4.8), layout="constrained")
    for k, (length, rows) in enumerate(best.scores.groupby("length_m", sort=False)):
        ax.plot(rows.amount_m / MICROINCH, rows.score, "-o", color=f"C{k}", lw=1.8, ms=4, label=f"envelope, relief over {length / INCH:.3g} in")
        ax.plot(rows.amount_m / MICROINCH, rows["up"], ":", color=f"C{k}", lw=1.2, label=f"swept up only, over {length / INCH:.3g} in")
    ax.plot(best.amount / MICROINCH, best.score, "o", ms=14, mfc="none", mec="k", mew=1.5, label="lowest on the grid")
    ax.annotate(f"{best.amount / MICROINCH:.0f} µin: DF {best.score:.2f}\nat {best.score_rpm:.0f} rpm ({best.branch})",
                (best.amount / MICROINCH, best.score), xytext=(0, 22), textcoords="offset points", ha="center", fontsize=FONT_SMALL)
    ax.set_xlabel("tip relief on both gears [µin]")
    ax.set_ylabel(f"highest dynamic factor, {best.speed_range[0]:.0f}-{best.speed_range[1]:.0f} rpm")
    ax.set_ylim(0, float(best.scores[["score", "up"]].to_numpy().max()) * 1.15)
    fig.legend(*ax.get_legend_handles_labels(), fontsize=FONT_SMALL, loc="outside lower center", ncol=3)
    fig.suptitle("The relief that minimizes the dynamic factor at the design load", fontsize=11)
    return fig


def figure_contact_ratio_static(cycles: dict) -> Figure:
    """Mesh stiffness, one pair's load share along its path, and the static transmission error, for several contact ratios.

    Parameters
    ----------
    cycles : dict
        ``{label: MeshCycle}`` (:func:`gearlib.quiet.contact_ratio_study`).
        The cycle and the path are drawn in mesh cycles (base pitches from
        A), so that pairs of different contact ratios line up.
    """
    fig, axes = plt.subplots(1, 3, figsize=(12, 4.4), layout="constrained")
    for k, (label, cycle) in enumerate(cycles.items()):
        color = f"C{k}"
        pitch, start = cycle.pair.base_pitch, cycle.pair.line_of_action_points["A"]
        x = (cycle.position - start) / pitch
        label = f"{cycle.pair.contact_ratio:.2f}"
        axes[0].plot(x, cycle.mesh_stiffness / LBF_PER_IN / 1e6, color=color, lw=1.6, label=label)
        position, share = cycle.along_path(cycle.load_share)
        order = np.argsort(position)
        axes[1].plot((position[order] - start) / pitch, share[order], color=color, lw=1.6, label=label)
        axes[2].plot(x, cycle.transmission_error / MICROINCH, color=color, lw=1.6, label=label)
    axes[0].set_ylabel("mesh stiffness [10⁶ lb/in]")
    axes[1].set_ylabel("load share of one pair [-]")
    axes[2].set_ylabel("static transmission error [µin]")
    axes[0].set_xlabel("position in the mesh cycle [base pitches from A]")
    axes[1].set_xlabel("position on the path [base pitches from A]")
    axes[2].set_xlabel("position in the mesh cycle [base pitches from A]")
    axes[0].set_title("mesh stiffness", fontsize=10)
    axes[1].set_title("one pair's share, A to D", fontsize=10)
    axes[2].set_title("loaded transmission error", fontsize=10)
    for ax in axes:
        ax.set_ylim(bottom=0)
    fig.legend(*axes[0].get_legend_handles_labels(), fontsize=FONT_SMALL, loc="outside lower center", ncol=len(cycles), title="contact ratio",
               title_fontsize=FONT_SMALL)
    fig.suptitle("Low against high contact ratio, by the addendum: static", fontsize=11)
    return fig


def figure_contact_ratio_dynamic(sweeps: dict, speed_range=None) -> Figure:
    """The dynamic factor against speed for several contact ratios (envelope, and swept up where it differs)."""
    return figure_relief_dynamic_factor(sweeps, speed_range, "Low against high contact ratio, by the addendum: dynamic factor against speed")


def figure_load_effect_with_relief(table, design_load: float | None = None) -> Figure:
    """The peak dynamic factor against load, with and without relief (the report's remark 8 revisited).

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`gearlib.quiet.relief_load_effect`: the envelope's peak solid,
        the branch swept up dashed.
    design_load : float or None
        The load the relief is designed for, dotted. [N]
    """
    fig, ax = plt.subplots(figsize=(8, 4.8), layout="constrained")
    for k, (label, rows) in enumerate(table.groupby("relief", sort=False)):
        load = rows.transmitted_load_N / LBF
        ax.plot(load, rows.envelope, "-o", color=f"C{k}", lw=1.8, ms=4, label=f"{label}: envelope")
        ax.plot(load, rows["up"], "--s", color=f"C{k}", lw=1.0, ms=3, mfc="none", label=f"{label}: swept up")
    _mark_design_load(ax, design_load)
    ax.set_xlabel("transmitted load along the line of action [lb]")
    ax.set_ylabel("highest dynamic factor over the speeds")
    ax.set_xlim(left=0)
    ax.set_ylim(0, float(table[["envelope", "up"]].to_numpy().max()) * 1.15)
    fig.legend(*ax.get_legend_handles_labels(), fontsize=FONT_SMALL, loc="outside lower center", ncol=2)
    fig.suptitle("Remark 8 revisited: the dynamic factor's peak against load, with and without tip relief", fontsize=11)
    return fig


def draw_quiet_transmission_error(ax, cycles: dict):
    """The loaded static transmission error [µin] over one mesh cycle, against pinion roll angle [deg], one curve per cycle."""
    for k, (label, cycle) in enumerate(cycles.items()):
        ax.plot(np.degrees(cycle.roll_angle), cycle.transmission_error / MICROINCH, color="k" if k == 0 else f"C{k}",
                lw=1.4 if k == 0 else 2.0, ls="--" if k == 0 else "-",
                label=f"{label} (p-p {cycle.transmission_error_peak_to_peak / MICROINCH:.0f} µin)")
    ax.set_xlabel("pinion roll angle of pair a [deg]")
    ax.set_ylabel("static transmission error [µin]")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=FONT_SMALL, loc="lower center")


def draw_pair_loads(ax, response, static_cycle=None):
    """The dynamic load of each tooth pair and their sum [lb] over one mesh cycle, the static total dashed."""
    roll = np.degrees(response.roll_angle)
    ax.plot(roll, response.dynamic_load / LBF, color="k", lw=2.0, label=f"mesh, DF {response.dynamic_factor:.2f}")
    for i, row in enumerate(np.atleast_2d(response.pair_load)):
        if np.any(row != 0):
            ax.plot(roll, row / LBF, lw=1.2, color=f"C{i}", label=f"pair {'abc'[i]}")
    if response.separation.any():
        ax.plot(roll[response.separation], response.dynamic_load[response.separation] / LBF, "x", color="C3", ms=5, label="teeth separate")
    if static_cycle is not None:
        ax.plot(np.degrees(static_cycle.roll_angle), static_cycle.load.sum(axis=0) / LBF, color="0.4", ls="--", lw=1.2, label="static")
    ax.set_xlabel("pinion roll angle of pair a [deg]")
    ax.set_ylabel("dynamic load [lb]")
    low, high = ax.get_ylim()
    ax.set_ylim(min(0.0, low), high + 0.35 * (high - min(0.0, low)))  # a band above the curves for the legend
    ax.legend(fontsize=FONT_SMALL, loc="upper center", ncol=3)


def plot_bifurcation_diagram(diagram, *others, labels=None, unstable_band=None, title: str | None = None) -> Figure:
    """The bifurcation diagram: the mesh load at one phase of each mesh period after the transient, against speed.

    One dot per speed and recorded period (:func:`gearlib.dynamics.bifurcation_diagram`):
    a period-1 orbit draws one dot at a speed, a period-2 orbit two, motion
    that is not periodic a vertical smear.  Beyond the report (which finds
    one period-1 solution per speed), so in SI speeds and the load ratio.

    Parameters
    ----------
    diagram, *others : BifurcationDiagram
        One or more runs (e.g. a run-up and a run-down), each in its colour.
    labels : sequence of str or None
        One per run; default "run-up" or "run-down" from the order of its speeds.
    unstable_band : tuple of float or None
        ``(low, high)`` speeds between which no period-1 orbit is stable, shaded. [rpm]
    title : str or None
        Default: what the figure shows.

    Returns
    -------
    matplotlib.figure.Figure
    """
    runs = (diagram, *others)
    if labels is None:
        labels = [("run-up" if run.speed_rpm[-1] >= run.speed_rpm[0] else "run-down") if run.speed_rpm.size > 1 else "run"
                  for run in runs]
    if len(labels) != len(runs):
        raise ValueError(f"labels must give one label per diagram ({len(runs)}); got {len(labels)}")
    fig, ax = plt.subplots(figsize=(8, 5.2), layout="constrained")
    if unstable_band is not None:
        ax.axvspan(*unstable_band, color="0.88", zorder=0, label="no stable period-1 orbit")
    styles = ({"marker": "o", "ms": 2.6, "mfc": None}, {"marker": "o", "ms": 6.0, "mfc": "none"}, {"marker": "s", "ms": 4.0, "mfc": "none"},
              {"marker": "^", "ms": 4.0, "mfc": "none"})
    for k, (run, label) in enumerate(zip(runs, labels)):
        style = styles[k % len(styles)]
        speeds = np.repeat(run.speed_rpm, run.load.shape[1])
        ax.plot(speeds, run.load_ratio.ravel(), ls="none", marker=style["marker"], ms=style["ms"], mew=0.9, color=f"C{k}",
                label=label, zorder=2 + len(runs) - k, **({} if style["mfc"] is None else {"mfc": style["mfc"]}))
    ax.axhline(0.0, color="0.5", lw=0.8, zorder=1)
    ax.set_xlabel("pinion speed [rpm]")
    ax.set_ylabel(f"mesh load at phase {runs[0].phase:g} of each mesh period, W/Ws")
    ax.set_ylim(bottom=min(-0.1, float(min(run.load_ratio.min() for run in runs)) - 0.1))
    ax.grid(alpha=0.3)
    fig.legend(*ax.get_legend_handles_labels(), fontsize=FONT_SMALL, loc="outside lower center", ncol=len(runs) + 1, markerscale=1.5)
    fig.suptitle(title if title is not None else "Bifurcation diagram: the mesh load once a mesh period, after the transient", fontsize=11)
    return fig
