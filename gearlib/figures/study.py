"""Figures of the parametric study (report §III.3): Figures III.4-III.11, and Figure III.7 in the report's form."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D
from matplotlib.figure import Figure

from ..study.results import figure_peaks
from .in_place import joined, refit_limits, set_curve
from .style import FONT_SMALL, ZONE_COLORS

__all__ = [
    "BranchesDrawing", "draw_branches", "figure_dynamic_factor", "figure_response_surface", "response_levels", "figure_response_contour",
    "LOG_SCALE_RATIO", "dynamic_factor_scale", "figure_parameter_effect", "draw_load_effect", "figure_load_effect",
    "JumpBand", "jump_band", "figure_jump_sketch"
]

class BranchesDrawing:
    """The artists of :func:`draw_branches`, built once and updated in place with another sweep.

    Drawn in this order (a fixed set, whatever the sweep): the branch swept
    up (or a one-direction sweep's line), the branch swept down where it
    differs, the unstable orbits between the folds (one line, a NaN between
    two pieces), the other stable branches (likewise), the jumps (one arrow
    each, made when first needed, hidden when unused), the open circles of
    the speeds without a stable period-1 orbit, and with ``separation`` the
    ticks where the teeth separate.  What a sweep does not have is hidden
    and out of the legend; the ticks' entry stays, as when they were drawn
    anew each time.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target panel.
    color, label, lw, separation, down_color, ls
        As for :func:`draw_branches`.

    Attributes
    ----------
    up, down, unstable, others, other_motion : matplotlib.lines.Line2D
        The curves, in the order above.
    jumps : list of matplotlib.text.Annotation
        The jump arrows made so far.
    separation : matplotlib.lines.Line2D or None
        The separation ticks, or None without ``separation``.
    """

    def __init__(self, ax, color="C0", label="gearlib", lw=2.0, separation=True, down_color=None, ls="-"):
        self.ax, self.color, self.label = ax, color, label
        self.down_color = down_color or color
        self.up = ax.plot([], [], color=color, lw=lw, ls=ls)[0]
        self.down = ax.plot([], [], color=self.down_color, lw=lw, ls="--")[0]
        self.unstable = ax.plot([], [], color="0.45", lw=0.8 * lw, ls=(0, (4, 3)))[0]
        self.others = ax.plot([], [], color=self.down_color, lw=0.8 * lw, ls=":")[0]
        self.jumps = []  # (annotations: drawn above the lines whenever they are made)
        self.other_motion = ax.plot([], [], "o", mfc="none", mec=color, ms=4, lw=0)[0]
        self.separation = None if not separation else ax.plot(
            [], [], "|", color="C3", ms=6, transform=ax.get_xaxis_transform(), label="teeth separate (envelope)")[0]

    def _jump(self, k: int):
        while len(self.jumps) <= k:
            self.jumps.append(self.ax.annotate("", xy=(0.0, 0.0), xytext=(0.0, 0.0),
                                               arrowprops=dict(arrowstyle="-|>", color=self.color, lw=1.0, shrinkA=0, shrinkB=0)))
        return self.jumps[k]

    def update(self, sweep, label: str | None = None) -> "BranchesDrawing":
        """Draw ``sweep`` instead of the sweep drawn before, labelled ``label`` (default: the label given when built).

        The panel's limits are fitted to the visible curves again (autoscaling on).
        Returns the drawing.
        """
        label = self.label if label is None else label
        order = np.argsort(sweep.speed_rpm, kind="stable")
        speed = sweep.speed_rpm[order]
        two_way = sweep.up is not None and sweep.down is not None
        if not two_way:
            set_curve(self.up, speed, sweep.dynamic_factor[order], label)
            for line in (self.down, self.unstable, self.others):
                set_curve(line, [], [])
            jumps = ()
        else:
            set_curve(self.up, speed, sweep.up.dynamic_factor[order], f"{label}, swept up")
            apart = sweep.runs_differ[order]
            if apart.any():
                set_curve(self.down, speed, np.where(apart, sweep.down.dynamic_factor[order], np.nan), f"{label}, swept down")
            else:
                set_curve(self.down, [], [])
            set_curve(self.unstable, *joined((speeds, factors) for speeds, factors, _stable in sweep.unstable),
                      f"{label}, unstable orbits between the folds")
            set_curve(self.others, *joined((other.speed_rpm, np.where(other.converged & other.stable, other.dynamic_factor, np.nan))
                                           for other in sweep.others), f"{label}, other stable branch")
            jumps = sweep.jumps
        for k, jump in enumerate(jumps):
            arrow = self._jump(k)
            arrow.xy = (jump.speed_rpm, jump.dynamic_factor_after)
            arrow.set_position((jump.speed_rpm, jump.dynamic_factor_before))
            arrow.arrow_patch.set_color(self.color if jump.direction == "up" else self.down_color)
            arrow.set_visible(True)
        for arrow in self.jumps[len(jumps):]:
            arrow.set_visible(False)
        other_motion = np.zeros(sweep.speed_rpm.size, bool) if sweep.response_type is None else sweep.response_type != "period-1"
        set_curve(self.other_motion, sweep.speed_rpm[other_motion], sweep.dynamic_factor[other_motion],
                  "no stable period-1 orbit: period-k or not periodic (envelope)")
        if self.separation is not None:
            sep = sweep.separated
            self.separation.set_data(sweep.speed_rpm[sep], np.full(int(sep.sum()), 0.02))
        refit_limits(self.ax)
        return self


def draw_branches(ax, sweep, color="C0", label="gearlib", lw=2.0, separation=True, down_color=None, ls="-") -> BranchesDrawing:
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

    Returns
    -------
    BranchesDrawing
        The artists, to be updated with another sweep (:meth:`~BranchesDrawing.update`).
    """
    return BranchesDrawing(ax, color, label, lw, separation, down_color, ls).update(sweep)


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
    keyed = []  # (handle, text) of each numbered peak
    for k, (name, result, speeds, (color, down_color), style, side) in enumerate(series):
        draw_branches(ax, result, color=color, label=name, lw=2 if k == 0 else 1.4, separation=k == 0, down_color=down_color, ls=style)
        if speeds is not None:  # each peak named from the data: mode, harmonic of the mesh frequency, branch
            annotated = [(p.speed_rpm, p.dynamic_factor, p.label) for p in figure_peaks(result, speeds)[:None if k == 0 else 2]]
        else:
            annotated = [(p.speed_rpm, p.dynamic_factor, f"{p.kind} peak\n{p.speed_rpm:.0f} rpm, DF {p.dynamic_factor:.2f}")
                         for p in result.peaks if p.kind in ("main", "parametric")]
        for peak_speed, peak_factor, text in annotated:
            # a small numbered mark on the peak, its name in the key below the axes: names written beside the
            # peaks lay over the curves and over each other (issue 27)
            number = len(keyed) + 1
            mark_color = "k" if k == 0 else color
            ax.annotate(str(number), (peak_speed, peak_factor), xytext=(0, 5), textcoords="offset points", ha="center", va="bottom",
                        fontsize=FONT_SMALL, color=mark_color,
                        bbox=dict(boxstyle="circle,pad=0.12", fc="white", ec=mark_color, lw=0.7))
            keyed.append((Line2D([], [], ls="none", marker=f"${number}$", color=mark_color, markersize=7),
                          f"{peak_speed:.0f} rpm, DF {peak_factor:.2f}: {text.splitlines()[0]}"))
        if speeds is not None:
            for n in speeds:
                if result.speed_rpm.min() <= n <= result.speed_rpm.max():
                    ax.axvline(n, color="0.5" if k == 0 else color, ls="--" if k == 0 else ":", lw=0.8)
                    ax.annotate(f"critical {n:.0f} rpm", (n, 1.0), xycoords=("data", "axes fraction"), xytext=(2 * side, -12 - 11 * k),
                                textcoords="offset points", fontsize=FONT_SMALL, ha="left" if side > 0 else "right", color="0.4" if k == 0 else color)
    ax.set_xlabel("pinion speed [rpm]")
    ax.set_ylabel("dynamic factor (dynamic / static load)")
    ax.set_ylim(bottom=0, top=max(float(np.nanmax(result.dynamic_factor)) for _, result, *_ in series) * 1.25)
    handles, labels = ax.get_legend_handles_labels()
    if compare or keyed:  # below the axes: inside, it would cover the curves; the numbered peaks' names with it
        fig.legend(handles + [h for h, _ in keyed], labels + [t for _, t in keyed], fontsize=FONT_SMALL, loc="outside lower center",
                   ncol=1 if keyed and not compare else 2)
    else:
        ax.legend(fontsize=FONT_SMALL, loc="upper right")
    fig.suptitle(title or "Figure III.4 (reproduced): dynamic load response against speed", fontsize=11)
    return fig


def figure_response_surface(sweep) -> Figure:
    """Figure III.5 (reproduced): dynamic factor over speed and contact position (3-D).

    The 3-D panel is placed by hand, drawn at 0.9 of its size, with short axis labels, and an
    invisible frame spans the figure: under ``layout="constrained"`` the panel's y and z labels ran
    off the picture, and the book's ``bbox_inches="tight"`` crop cut them, since a 3-D panel's
    tight box leaves its axis labels out (issue 27).  ``tests/test_plotting.py`` checks that every
    axis label lies inside the figure and inside its tight box.
    """
    from matplotlib.patches import Rectangle

    fig = plt.figure(figsize=(5.9, 5.6))
    ax = fig.add_axes((-0.2, -0.04, 1.25, 1.06), projection="3d")
    fig.add_artist(Rectangle((0, 0), 1, 1, transform=fig.transFigure, fill=False, edgecolor="none"))
    n = sweep.dynamic_load.shape[1]
    position, speed = np.meshgrid(np.arange(1, n + 1), sweep.speed_rpm)
    ax.plot_surface(speed, position, sweep.dynamic_load / sweep.static_load, cmap="viridis", linewidth=0, antialiased=True, rcount=80, ccount=60)
    ax.set_box_aspect(None, zoom=0.9)
    ax.set_xlabel("pinion speed [rpm]", labelpad=8)
    ax.set_ylabel(f"contact position\n(1 to {n}, 1 = A)", labelpad=10)
    ax.set_zlabel("dynamic / static load", labelpad=6)
    ax.view_init(elev=30, azim=-60)
    fig.suptitle("Figure III.5 (reproduced): system dynamic response", fontsize=11)
    return fig


def response_levels(ratio, bands: int = 8) -> np.ndarray:
    """Band edges of Figure III.6's filled map: at most ``bands`` bands of a round width, edges halfway between round values.

    The edges sit halfway between multiples of the width (0.5, 1.5, 2.5 for a width of 1), so that
    the static level (a ratio of 1), about which the load ripples at low speed, lies inside a band,
    not on an edge: an edge there gave a thicket of contours at every speed (issue 27).

    Parameters
    ----------
    ratio : array_like
        Dynamic over static load at every speed and contact position. [-]
    bands : int
        Most bands over the range of ``ratio``.

    Returns
    -------
    numpy.ndarray
        Increasing band edges, the first below the smallest value and the last above the largest. [-]
    """
    values = np.asarray(ratio, dtype=float)
    low, high = float(np.nanmin(values)), float(np.nanmax(values))
    width = next(w for w in (0.1, 0.2, 0.25, 0.5, 1.0, 2.0, 2.5, 5.0, 10.0, 20.0, 25.0, 50.0, 100.0, np.inf)
                 if (high - low) / w <= bands - 1)
    if not np.isfinite(width):
        raise ValueError(f"ratio spans {low:g} to {high:g}: too wide a range for {bands} bands")
    first = (np.floor(low / width - 0.5) + 0.5) * width
    return first + width * np.arange(int(np.ceil((high - first) / width)) + 1)


def figure_response_contour(sweep, pair=None) -> Figure:
    """Figure III.6 (reproduced): a filled map of the dynamic factor, separation hatched.

    Positions are numbered 1 to n over one mesh cycle (the report's 121),
    1 at A.  The map has a few bands (:func:`response_levels`) and a colour
    bar instead of line contours: at the jump between the branches the
    response changes abruptly with speed, and line contours piled up
    there into one black band (issue 27); a band's edge shows the jump as
    one colour edge.  With ``pair`` (the sweep's :class:`gearlib.geometry.GearPair`),
    the points A, B and C of the line of action are marked: the cycle runs
    from A to C, the double-contact zone from A to B (where the report
    places the separation), single contact from B to C.
    """
    fig, ax = plt.subplots(figsize=(8.5, 5.6), layout="constrained")
    n = sweep.dynamic_load.shape[1]
    position = np.arange(1, n + 1)
    ratio = sweep.dynamic_load / sweep.static_load
    levels = response_levels(ratio)
    bands = ax.contourf(position, sweep.speed_rpm, ratio, levels=levels, cmap="viridis")
    bar = fig.colorbar(bands, ax=ax, pad=0.01)
    bar.set_label("dynamic load / static load")
    bar.set_ticks(levels[:-1] + np.diff(levels) / 2)  # each band's middle value: 1, 2, 3 ...
    bar.ax.tick_params(labelsize=FONT_SMALL)
    separated = sweep.separation.astype(float)
    ax.contourf(position, sweep.speed_rpm, separated, levels=[0.5, 1.5], colors="none", hatches=["////"])
    ax.contour(position, sweep.speed_rpm, separated, levels=[0.5], colors="#e31a1c", linewidths=1.2)
    ax.fill([], [], facecolor="none", edgecolor="#e31a1c", hatch="////", label="teeth separate")
    peak_position = np.argmax(ratio, axis=1) + 1
    ax.plot(peak_position, sweep.speed_rpm, "o", mfc="w", mec="k", mew=0.5, ms=3, label="highest load at each speed")
    if pair is not None and sweep.roll_angle is not None:
        path = sweep.roll_angle * pair.pinion.base_radius
        points = pair.line_of_action_points
        if points["B"] < points["C"]:
            b = float(np.interp(points["B"], path, position))
            ax.axvspan(position[0], b, ymin=0.975, color=ZONE_COLORS["double"], lw=0, label="double contact A-B")
            names = ("A", "B", "C")
        else:  # high contact ratio: three pairs while the pair two base pitches ahead is on the path
            end = float(np.interp(points["D"] - 2 * pair.base_pitch, path, position))
            ax.axvspan(position[0], end, ymin=0.975, color=ZONE_COLORS["triple"], lw=0, label="triple contact")
            names = ("A", "C")
        for name in names:
            at = float(np.interp(points[name], path, position, right=np.nan))
            if name == "C" and not np.isfinite(at):  # the cycle ends one base pitch after A, at C
                at = float(n)
            ax.axvline(at, color="w", lw=1.0, ls="--")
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
# Figure III.7 in the report's form (§III.3.2)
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
    from ..study import load_effect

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


class JumpBand:
    """The band of speeds where a two-way sweep's runs up and down end on different solutions, and its two jumps.

    Attributes
    ----------
    low, high : float
        The lowest and highest speed of the sweep inside the band. [rpm]
    jump_up, jump_down : gearlib.study.Jump or None
        The run-up's jump at the band's top and the run-down's at its bottom
        (None where the band reaches the end of the speed range).
    """

    def __init__(self, low, high, jump_up, jump_down):
        self.low, self.high, self.jump_up, self.jump_down = float(low), float(high), jump_up, jump_down


def jump_band(sweep) -> JumpBand:
    """The band of :attr:`~gearlib.study.SweepResult.runs_differ` where the two runs differ most, with its jumps.

    Parameters
    ----------
    sweep : gearlib.study.SweepResult
        A two-way sweep (``direction="both"``).

    Returns
    -------
    JumpBand

    Raises
    ------
    ValueError
        If the sweep is one-way or its runs up and down never differ.
    """
    if sweep.up is None or sweep.down is None:
        raise ValueError("jump_band needs a two-way sweep (speed_sweep(..., direction='both'))")
    order = np.argsort(sweep.speed_rpm, kind="stable")
    speed, differ = sweep.speed_rpm[order], sweep.runs_differ[order]
    gap = np.abs(sweep.down.dynamic_factor[order] - sweep.up.dynamic_factor[order])
    if not differ.any():
        raise ValueError("the runs up and down end on the same solution at every speed: no jump to draw")
    bands, k = [], 0
    while k < speed.size:
        if differ[k]:
            first = k
            while k + 1 < speed.size and differ[k + 1]:
                k += 1
            bands.append((first, k))
        k += 1
    first, last = max(bands, key=lambda band: gap[band[0]:band[1] + 1].max())
    low, high = speed[first], speed[last]
    up = [j for j in sweep.jumps if j.direction == "up" and j.bracket_rpm[0] == high]
    down = [j for j in sweep.jumps if j.direction == "down" and j.bracket_rpm[0] == low]
    return JumpBand(low, high, up[0] if up else None, down[0] if down else None)


def figure_jump_sketch(sweep, margin: float = 0.4) -> Figure:
    """A sketch of the jump phenomenon: the runs up and down of a two-way sweep near its widest band, with the jumps.

    Around the band of :func:`jump_band` (widened by ``margin`` of its width
    on each side), the branch swept up is drawn solid and the branch swept
    down dashed, each with its points; the unstable orbits between the folds
    (where the sweep traced them) dashed grey; the band shaded; and each
    jump an arrow labelled with the run that takes it.

    Parameters
    ----------
    sweep : gearlib.study.SweepResult
        A two-way sweep.
    margin : float
        How far the view extends beyond the band on each side, as a fraction of the band's width. [-]
    """
    band = jump_band(sweep)
    step = float(np.median(np.diff(np.sort(sweep.speed_rpm))))
    width = max(band.high - band.low, step)
    lo, hi = band.low - margin * width - step, band.high + margin * width + step
    order = np.argsort(sweep.speed_rpm, kind="stable")
    speed = sweep.speed_rpm[order]
    view = (speed >= lo) & (speed <= hi)
    up, down = sweep.up.dynamic_factor[order], sweep.down.dynamic_factor[order]
    fig, ax = plt.subplots(figsize=(6.4, 3.8), layout="constrained")
    ax.axvspan(band.low, band.high, color="0.92", zorder=0, label="two stable solutions")
    ax.plot(speed[view], up[view], "-o", color="C0", ms=3, lw=1.8, label="swept up (run-up)")
    ax.plot(speed[view], np.where(sweep.runs_differ[order], down, np.nan)[view], "--o", color="C1", ms=3, lw=1.8,
            label="swept down (run-down)")
    pieces = [(s, f) for s, f, _stable in sweep.unstable]
    if pieces:
        s, f = joined(pieces)
        s, f = np.asarray(s, float), np.asarray(f, float)
        inside = (s >= lo) & (s <= hi) | np.isnan(s)
        ax.plot(s[inside], f[inside], color="0.45", lw=1.2, ls=(0, (4, 3)), label="unstable orbits (between the folds)")
    for jump, color, text in ((band.jump_up, "C0", "run-up jumps up"), (band.jump_down, "C1", "run-down falls back")):
        if jump is None:
            continue
        x = jump.bracket_rpm[0]
        ax.annotate("", xy=(x, jump.dynamic_factor_after), xytext=(x, jump.dynamic_factor_before),
                    arrowprops=dict(arrowstyle="-|>", color=color, lw=1.6, shrinkA=0, shrinkB=0))
        if jump.direction == "up":  # below the arrow's foot, under the branch swept up (the free part of the band)
            where, offset, va = jump.dynamic_factor_before, (-6, -12), "top"
        else:  # to the left of the arrow, above the branch swept up (nothing is drawn there before the band)
            where, offset, va = 0.5 * (jump.dynamic_factor_before + jump.dynamic_factor_after), (-6, 0), "center"
        ax.annotate(f"{text}\nat {x:.0f} rpm", (x, where), xytext=offset, textcoords="offset points", fontsize=FONT_SMALL,
                    ha="right", va=va, color=color)
    ax.set_xlim(lo, hi)
    ax.set_ylim(bottom=0, top=1.15 * float(np.nanmax(np.concatenate([up[view], down[view]]))))
    ax.set_xlabel("pinion speed [rpm]")
    ax.set_ylabel("dynamic factor [-]")
    ax.legend(fontsize=FONT_SMALL, loc="upper right")
    ax.set_title("The jump phenomenon: two stable solutions and the jumps between them", fontsize=10)
    return fig
