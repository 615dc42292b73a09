"""Figures of the dynamics chapter (report §III.1-III.2): Figures III.1-III.3 and the mode shapes."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from .style import FONT_SMALL, mark_points
from .in_place import autoscale_as_drawn, show_legend_entries

__all__ = [
    "figure_model_schematic", "figure_flow_chart", "figure_mode_shapes", "draw_dynamic_load", "DynamicLoadDrawing", "along_path_static",
    "figure_dynamic_load", "figure_dynamic_factors"
]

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
    from ..modal import DOF_NAMES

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


def draw_dynamic_load(ax, responses, static_cycle=None, per_tooth: bool = True, labels=None, curves: int | None = None) -> "DynamicLoadDrawing":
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
    curves : int or None
        Responses the drawing makes curves for (default: as many as
        ``responses``); a live explorer makes room for the most it expects,
        so that an update keeps the drawing order and the legend.

    Returns
    -------
    DynamicLoadDrawing
        The artists, which :meth:`DynamicLoadDrawing.update` redraws for other responses.
    """
    return DynamicLoadDrawing(ax, responses, static_cycle, per_tooth, labels, curves)


class DynamicLoadDrawing:
    """Figure III.3 drawn on one axes (:func:`draw_dynamic_load`), updated in place.

    Built once with ``curves`` pairs of lines (a response's load, coloured
    ``C0``, ``C1``, ... in order, and its separation marks), the static load
    sharing and the points A-D when a static cycle is given, and one legend;
    :meth:`update` gives them other responses (the curves not needed are
    hidden, their legend entries too).  An update with more responses than
    curves adds curves and builds the legend again.

    Attributes
    ----------
    lines, separations : list of matplotlib.lines.Line2D
        Each response's load and its separation marks (x).
    static : matplotlib.lines.Line2D or None
        The static load sharing.
    marks : PointMarks or None
        The points A-D.
    legend : matplotlib.legend.Legend
    """

    def __init__(self, ax, responses, static_cycle=None, per_tooth: bool = True, labels=None, curves: int | None = None):
        self.ax, self.per_tooth = ax, per_tooth
        self.lines, self.separations = [], []
        self._add_curves(max(len(responses), curves or 0))
        self.static = self.marks = None
        if static_cycle is not None:
            (self.static,) = ax.plot([], [], color="k", lw=2, ls="--", label="static load sharing")
            self.marks = mark_points(ax, static_cycle.pair)
        ax.set_xlabel("pinion roll angle [deg]")
        ax.set_ylabel("tooth load [lb]" if per_tooth else "dynamic mesh load [lb]")
        self.legend = None
        self.update(responses, static_cycle, labels)

    def _add_curves(self, count: int) -> None:
        for k in range(len(self.lines), count):
            self.lines.append(self.ax.plot([], [], color=f"C{k}", lw=1.6, label=f"response {k + 1}")[0])
            self.separations.append(self.ax.plot([], [], "x", color=f"C{k}", ms=5)[0])

    def _build_legend(self) -> None:
        handles = self.lines + ([self.static] if self.static is not None else [])
        self.legend = self.ax.legend(handles, [h.get_label() for h in handles], fontsize=FONT_SMALL, loc="upper right")

    def update(self, responses, static_cycle=None, labels=None) -> None:
        """Draw ``responses`` (and ``static_cycle``'s load sharing, where the drawing has it); the labels as for
        :func:`draw_dynamic_load`."""
        scale = 1 / 4.4482216152605  # N -> lb
        labels = labels or [f"{r.speed_rpm:g} rpm (DF {r.dynamic_factor:.2f})" for r in responses]
        grown = len(responses) > len(self.lines)
        self._add_curves(len(responses))
        for k, (line, marks) in enumerate(zip(self.lines, self.separations)):
            used = k < len(responses)
            line.set_visible(used)
            marks.set_visible(used)
            if not used:
                line.set_data([], [])
                marks.set_data([], [])
                continue
            r = responses[k]
            roll = np.degrees(r.tooth_roll_angle if self.per_tooth else r.roll_angle)
            load = (r.tooth_load if self.per_tooth else r.dynamic_load) * scale
            separated = r.tooth_separation if self.per_tooth else r.separation
            line.set_data(roll, load)
            line.set_label(labels[k])
            marks.set_data(roll[separated], load[separated])
            marks.set_visible(bool(separated.any()))
        if self.static is not None and static_cycle is not None:
            s, w = along_path_static(static_cycle) if self.per_tooth else (static_cycle.position, static_cycle.load.sum(axis=0))
            self.static.set_data(np.degrees(s / static_cycle.pair.pinion.base_radius), w * scale)
            self.marks.update(static_cycle.pair)
        if self.legend is None or grown:
            self._build_legend()
        shown = [k < len(responses) for k in range(len(self.lines))] + ([True] if self.static is not None else [])
        show_legend_entries(self.legend, shown, labels=[line.get_label() for line in self.lines] + ([None] if self.static is not None else []))
        autoscale_as_drawn(self.ax, self.marks.lines.values() if self.marks is not None else ())
        self.ax.set_ylim(bottom=min(0.0, self.ax.get_ylim()[0]))


def along_path_static(cycle):
    """Static load of one pair from A to D. [m], [N]"""
    return cycle.along_path(cycle.load)


def figure_dynamic_load(responses, static_cycle=None) -> Figure:
    """Figure III.3 (reproduced): dynamic loads at different speeds."""
    fig, ax = plt.subplots(figsize=(8, 5), layout="constrained")
    draw_dynamic_load(ax, responses, static_cycle)
    fig.suptitle("Figure III.3 (reproduced): dynamic tooth load along the path at several speeds (x: teeth separate)", fontsize=10)
    return fig


def figure_dynamic_factors(sweep, title: str | None = None) -> Figure:
    """The two dynamic factors against speed, side by side: the mesh-force factor and the tooth-load factor.

    Left, :attr:`~gearlib.study.SweepResult.mesh_force_factor` (the report's
    dynamic factor, §III.3.1: the largest total mesh force over one mesh
    period over the static load ``W``); right,
    :attr:`~gearlib.study.SweepResult.tooth_load_factor` (the largest load on
    one tooth pair over its engagement A to D over ``W``), with the
    mesh-force factor repeated thin for comparison.  Both on the envelope of
    the branches of ``sweep`` (where two solutions coexist, the larger
    mesh-force factor's).

    Parameters
    ----------
    sweep : gearlib.study.SweepResult
        A sweep with a tooth path (``tooth_load`` not None).
    title : str or None
        The figure's title.
    """
    if sweep.tooth_load is None:
        raise ValueError("figure_dynamic_factors needs a sweep with a tooth path (sweep.tooth_load is None)")
    order = np.argsort(sweep.speed_rpm, kind="stable")
    speed = sweep.speed_rpm[order]
    mesh, tooth = sweep.mesh_force_factor[order], sweep.tooth_load_factor[order]
    fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.8), layout="constrained", sharey=True)
    left.plot(speed, mesh, color="C0", lw=2, label="mesh-force factor")
    right.plot(speed, mesh, color="C0", lw=0.8, alpha=0.6, label="mesh-force factor")
    right.plot(speed, tooth, color="C3", lw=2, label="tooth-load factor")
    for ax, name in ((left, "largest total mesh force / W"), (right, "largest load on one tooth pair (A to D) / W")):
        ax.axhline(1.0, color="0.5", lw=0.6)
        ax.set_xlabel("pinion speed [rpm]")
        ax.set_title(name, fontsize=10)
        ax.legend(fontsize=FONT_SMALL, loc="upper right")
    left.set_ylabel("factor over the static load W [-]")
    left.set_ylim(bottom=0)
    fig.suptitle(title or "The two dynamic factors against speed (envelope of both branches)", fontsize=11)
    return fig
