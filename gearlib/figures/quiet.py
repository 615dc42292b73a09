"""Figures of the quiet-gears chapter (beyond the report, chapter 8): tip relief, contact ratio and the
bifurcation diagram.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from ..geometry import INCH
from .in_place import LegendInPlace, refit_limits, set_curve
from .style import FONT_SMALL, LBF, LBF_PER_IN, MICROINCH, mark_points

__all__ = [
    "draw_profile_deviations", "draw_pair_separation", "figure_quiet_modification", "figure_harris_map",
    "figure_relief_dynamic_factor", "figure_best_relief", "figure_contact_ratio_static",
    "figure_contact_ratio_dynamic", "figure_load_effect_with_relief", "QuietTransmissionErrorDrawing", "draw_quiet_transmission_error",
    "PairLoadsDrawing", "draw_pair_loads", "plot_bifurcation_diagram"
]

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
    mark_points(ax, cycle.pair)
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


class QuietTransmissionErrorDrawing:
    """The curves of :func:`draw_quiet_transmission_error`, built once and updated in place.

    The first curve (no relief) is black and dashed, the others solid in
    ``C1``, ``C2``, ...; a curve is made when a cycle first needs it and
    hidden while no cycle does.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target panel.

    Attributes
    ----------
    lines : list of matplotlib.lines.Line2D
        One per cycle drawn so far, in the order of the cycles.
    legend : LegendInPlace
        The panel's legend (lower centre).
    """

    def __init__(self, ax):
        self.ax = ax
        self.lines = []
        self.legend = LegendInPlace(ax, fontsize=FONT_SMALL, loc="lower center")

    def _line(self, k: int):
        while len(self.lines) <= k:
            n = len(self.lines)
            self.lines.append(self.ax.plot([], [], color="k" if n == 0 else f"C{n}", lw=1.4 if n == 0 else 2.0, ls="--" if n == 0 else "-")[0])
        return self.lines[k]

    def update(self, cycles: dict) -> "QuietTransmissionErrorDrawing":
        """Draw ``cycles`` (``{label: MeshCycle}``) instead of the cycles drawn before; returns the drawing."""
        for k, (label, cycle) in enumerate(cycles.items()):
            set_curve(self._line(k), np.degrees(cycle.roll_angle), cycle.transmission_error / MICROINCH,
                      f"{label} (p-p {cycle.transmission_error_peak_to_peak / MICROINCH:.0f} µin)")
        for line in self.lines[len(cycles):]:
            set_curve(line, [], [])
        ax = self.ax
        ax.set_xlabel("pinion roll angle of pair a [deg]")
        ax.set_ylabel("static transmission error [µin]")
        refit_limits(ax)
        ax.set_ylim(bottom=0)
        self.legend.update()
        return self


def draw_quiet_transmission_error(ax, cycles: dict) -> QuietTransmissionErrorDrawing:
    """The loaded static transmission error [µin] over one mesh cycle, against pinion roll angle [deg], one curve per cycle.

    Returns
    -------
    QuietTransmissionErrorDrawing
        The curves, to be updated with other cycles (:meth:`~QuietTransmissionErrorDrawing.update`).
    """
    return QuietTransmissionErrorDrawing(ax).update(cycles)


class PairLoadsDrawing:
    """The curves of :func:`draw_pair_loads`, built once and updated in place.

    Drawn in this order: the mesh load (black), one curve per tooth pair
    (``C0``, ``C1``, ...; hidden while that pair carries nothing), crosses
    where the teeth separate (hidden where they do not) and the static total
    (dashed grey, hidden without a static cycle).  A pair beyond those of
    the first response gets its curve when it first carries load.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target panel.
    pairs : int
        Tooth pairs to make curves for at once (the rows of the first response's ``pair_load``).

    Attributes
    ----------
    mesh, separation, static : matplotlib.lines.Line2D
        The mesh load, the separation crosses and the static total.
    pair_lines : list of matplotlib.lines.Line2D
        One per tooth pair, pair a first.
    legend : LegendInPlace
        The panel's legend (upper centre, three columns, in a band kept above the curves).
    """

    def __init__(self, ax, pairs: int):
        self.ax = ax
        self.mesh = ax.plot([], [], color="k", lw=2.0)[0]
        self.pair_lines = [ax.plot([], [], lw=1.2, color=f"C{i}")[0] for i in range(pairs)]
        self.separation = ax.plot([], [], "x", color="C3", ms=5)[0]
        self.static = ax.plot([], [], color="0.4", ls="--", lw=1.2)[0]
        self.legend = LegendInPlace(ax, fontsize=FONT_SMALL, loc="upper center", ncol=3)

    def _pair_line(self, i: int):
        while len(self.pair_lines) <= i:
            self.pair_lines.append(self.ax.plot([], [], lw=1.2, color=f"C{len(self.pair_lines)}")[0])
        return self.pair_lines[i]

    def update(self, response, static_cycle=None) -> "PairLoadsDrawing":
        """Draw ``response`` (and ``static_cycle``'s total, or none) instead of those drawn before; returns the drawing."""
        roll = np.degrees(response.roll_angle)
        set_curve(self.mesh, roll, response.dynamic_load / LBF, f"mesh, DF {response.dynamic_factor:.2f}")
        rows = np.atleast_2d(response.pair_load)
        for i, row in enumerate(rows):
            line = self._pair_line(i)
            if np.any(row != 0):
                set_curve(line, roll, row / LBF, f"pair {'abc'[i]}")
            else:
                set_curve(line, [], [])
        for line in self.pair_lines[len(rows):]:
            set_curve(line, [], [])
        apart = response.separation
        set_curve(self.separation, roll[apart], response.dynamic_load[apart] / LBF, "teeth separate")
        if static_cycle is not None:
            set_curve(self.static, np.degrees(static_cycle.roll_angle), static_cycle.load.sum(axis=0) / LBF, "static")
        else:
            set_curve(self.static, [], [])
        ax = self.ax
        ax.set_xlabel("pinion roll angle of pair a [deg]")
        ax.set_ylabel("dynamic load [lb]")
        refit_limits(ax)
        low, high = ax.get_ylim()
        ax.set_ylim(min(0.0, low), high + 0.35 * (high - min(0.0, low)))  # a band above the curves for the legend
        self.legend.update()
        return self


def draw_pair_loads(ax, response, static_cycle=None) -> PairLoadsDrawing:
    """The dynamic load of each tooth pair and their sum [lb] over one mesh cycle, the static total dashed.

    Returns
    -------
    PairLoadsDrawing
        The curves, to be updated with another response (:meth:`~PairLoadsDrawing.update`).
    """
    return PairLoadsDrawing(ax, np.atleast_2d(response.pair_load).shape[0]).update(response, static_cycle)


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
