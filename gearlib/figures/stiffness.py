"""Figures of the stiffness chapter (report §II.3-II.4): Figures II.8-II.12 and II.14."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from ..geometry import INCH
from .style import FONT_SMALL, LBF_PER_IN
from .in_place import autoscale_as_drawn, show_legend_entries

__all__ = [
    "COMPONENT_COLORS", "draw_segment_model", "figure_segment_model", "draw_fillet_foundation",
    "figure_fillet_foundation", "draw_normalized_deformation", "figure_normalized_deformation",
    "figure_stiffness_comparison", "mesh_cycles_series", "draw_stiffness_and_load_sharing",
    "StiffnessDrawing", "figure_stiffness_and_load_sharing"
]

COMPONENT_COLORS = {
    "bending": "#1b9e77",
    "shear": "#d95f02",
    "compression": "#7570b3",
    "fillet": "#e7298a",
    "foundation": "#66a61e",
    "contact": "#e6ab02",
}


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
    from ..geometry import root_fillet_curve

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


def draw_stiffness_and_load_sharing(ax_stiffness, ax_load, cycle, cycles: int = 3, pair_slots: int | None = None) -> "StiffnessDrawing":
    """Draw Figure II.14: stiffness and load sharing over successive mesh cycles.

    Parameters
    ----------
    ax_stiffness, ax_load : matplotlib.axes.Axes
        Axes for the stiffness and for the load shares.
    cycle : gearlib.mesh.MeshCycle
        One mesh cycle.
    cycles : int
        Number of cycles shown.
    pair_slots : int or None
        Tooth pairs the drawing makes curves for (default: those of
        ``cycle``); a live explorer makes room for the most any cycle it
        draws may have, so that an update keeps the drawing order.

    Returns
    -------
    StiffnessDrawing
        The artists, which :meth:`StiffnessDrawing.update` redraws for another cycle.
    """
    return StiffnessDrawing(ax_stiffness, ax_load, cycle, cycles, pair_slots)


class StiffnessDrawing:
    """Figure II.14 drawn on two axes (:func:`draw_stiffness_and_load_sharing`), updated in place.

    Built once with a curve per tooth pair (``pair_slots`` of them, those a
    cycle does not have hidden), the mesh stiffness, and the points A-D of
    every cycle on both axes; :meth:`update` gives them another cycle's data
    and sets the limits.

    Attributes
    ----------
    stiffness_lines, load_lines : list of matplotlib.lines.Line2D
        Each pair's stiffness and load share, pair a first.
    total : matplotlib.lines.Line2D
        The mesh stiffness of the loaded pairs.
    marks : list of (matplotlib.lines.Line2D, matplotlib.lines.Line2D)
        For each cycle and point A-D, its dashed line on each axes.
    letters : list of matplotlib.text.Annotation
        The letters of the first cycle's points.
    legends : tuple of matplotlib.legend.Legend
        The legends of the stiffness and the load axes.
    """

    letter_names = "abcdefgh"

    def __init__(self, ax_stiffness, ax_load, cycle, cycles: int = 3, pair_slots: int | None = None):
        self.axes = (ax_stiffness, ax_load)
        self.cycles = cycles
        slots = cycles + cycle.pairs - 1 if pair_slots is None else max(pair_slots, cycles + cycle.pairs - 1)
        self.stiffness_lines, self.load_lines = [], []
        for k, label in zip(range(slots), self.letter_names):
            self.stiffness_lines.append(ax_stiffness.plot([], [], color=f"C{k}", lw=1.2, label=f"pair {label}")[0])
            self.load_lines.append(ax_load.plot([], [], color=f"C{k}", lw=1.5, label=f"pair {label}")[0])
        (self.total,) = ax_stiffness.plot([], [], color="k", lw=2, label="mesh stiffness (loaded pairs)")
        keys = list(cycle.pair.line_of_action_points)
        self.marks, self.letters = [], []
        for k in range(cycles):
            for key in keys:
                self.marks.append(tuple(ax.axvline(0.0, color="0.75", lw=0.5, ls="--") for ax in self.axes))
                if k == 0:  # later cycles repeat the letters (C = next A, D = next B)
                    self.letters.append(ax_load.annotate(key, (0.0, 1.02), ha="center", fontsize=FONT_SMALL, fontweight="bold"))
        ax_stiffness.set_ylabel(r"stiffness [$10^6$ lb/in]")
        ax_load.set_ylabel("load share [-]")
        ax_load.set_xlabel("pinion roll angle [deg]")
        self._set_data(cycle)  # the legends take their entries' visibility from the lines
        self.legends = (ax_stiffness.legend(fontsize=FONT_SMALL, ncol=5, loc="lower center"),
                        ax_load.legend(fontsize=FONT_SMALL, ncol=4, loc="lower center"))
        self.update(cycle)

    def _set_data(self, cycle) -> np.ndarray:
        """Give the curves and marks ``cycle``'s data; the mesh stiffness. [10^6 lb/in]"""
        cycles = self.cycles
        roll, stiffness, load = mesh_cycles_series(cycle, cycles)
        deg = np.degrees(roll)
        order = list(range(stiffness.shape[0] - 1, cycles - 1, -1)) + list(range(cycles))  # the earliest pair first
        for k, (k_line, w_line) in enumerate(zip(self.stiffness_lines, self.load_lines)):
            used = k < len(order)
            for line in (k_line, w_line):
                line.set_visible(used)
            if not used:
                k_line.set_data([], [])
                w_line.set_data([], [])
                continue
            row = order[k]
            on = stiffness[row] > 0
            k_line.set_data(deg, np.where(on, stiffness[row], np.nan) / LBF_PER_IN / 1e6)
            w_line.set_data(deg, np.where(on, load[row] / cycle.transmitted_load, np.nan))
        total = np.where(load > 0, stiffness, 0.0).sum(axis=0) / LBF_PER_IN / 1e6
        self.total.set_data(deg, total)
        pitch_roll = np.degrees(cycle.pair.base_pitch / cycle.pair.pinion.base_radius)
        rb1 = cycle.pair.pinion.base_radius
        pts = cycle.pair.line_of_action_points
        ats = [np.degrees((value - pts["A"]) / rb1) + np.degrees(cycle.roll_angle[0]) + k * pitch_roll
               for k in range(cycles) for value in pts.values()]
        for lines, at in zip(self.marks, ats):
            for line in lines:
                line.set_xdata([at, at])
                line.set_visible(bool(at <= deg[-1]))
        for letter, at in zip(self.letters, ats):
            letter.xy = (at, 1.02)
            letter.set_position((at, 1.02))  # the text is at xy itself (no xytext)
            letter.set_visible(bool(at <= deg[-1]))
        self._pairs = len(order)
        return total

    def update(self, cycle) -> None:
        """Draw ``cycle`` (one mesh cycle, with no more tooth pairs than the drawing has room for)."""
        if self.cycles + cycle.pairs - 1 > len(self.stiffness_lines):
            raise ValueError(f"the drawing has curves for {len(self.stiffness_lines)} tooth pairs; this cycle needs "
                             f"{self.cycles + cycle.pairs - 1} (give pair_slots when drawing)")
        total = self._set_data(cycle)
        slots = len(self.stiffness_lines)
        shown = [k < self._pairs for k in range(slots)]
        show_legend_entries(self.legends[0], shown + [True])
        show_legend_entries(self.legends[1], shown)
        ax_stiffness, ax_load = self.axes
        ax_load.relim(visible_only=True)  # the x axis is shared: both axes' curves set its limits
        autoscale_as_drawn(ax_stiffness, [line for lines in self.marks for line in lines])
        ax_stiffness.set_ylim(0, np.nanmax(total) * 1.15)
        ax_load.set_ylim(0, 1.12)


def figure_stiffness_and_load_sharing(cycle, cycles: int = 3, caption: str = "") -> Figure:
    """Figure II.14 (reproduced): stiffness and load sharing of low contact ratio gears."""
    fig, (ax0, ax1) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True, layout="constrained")
    draw_stiffness_and_load_sharing(ax0, ax1, cycle, cycles)
    fig.suptitle("Figure II.14 (reproduced): stiffness and load sharing" + (f", {caption}" if caption else ""), fontsize=11)
    return fig
