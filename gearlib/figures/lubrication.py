"""Figures of the lubrication chapter (report §II.5): Figures II.16-II.20."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from ..geometry import INCH
from .style import FONT_SMALL, mark_points
from .in_place import autoscale_as_drawn

__all__ = [
    "REGIME_COLORS", "MODEL_COLORS", "along_path", "draw_regimes", "figure_regimes", "draw_friction_along_path",
    "figure_friction_coefficient", "draw_friction_torques", "figure_friction_torques", "draw_film_along_path",
    "FrictionDrawing", "FilmDrawing"
]

REGIME_COLORS = {"boundary": "#fbb4ae", "mixed": "#fed9a6", "EHD": "#b3cde3", "hydrodynamic": "#ccebc5"}
MODEL_COLORS = {"buckingham": "C0", "benedict-kelley": "C3", "constant": "C2", "none": "0.5"}


def along_path(lub, values):
    """One pair's lubrication values from A to D (:meth:`gearlib.mesh.MeshCycle.along_path`)."""
    return lub.cycle.along_path(values)


def draw_regimes(ax, lam_max: float = 20.0):
    """Shade the lubrication regimes of report §II.5.1 on a lambda axis."""
    from ..lubrication import REGIME_LIMITS, REGIMES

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

    from ..lubrication import ValidityWarning, lubrication_cycle
    from ..mesh import mesh_cycle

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


def draw_friction_along_path(ax, lub, label: str | None = None) -> "FrictionDrawing":
    """Friction coefficient of one pair along its engagement (Figures II.17-II.18).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target axes.
    lub : gearlib.lubrication.LubricationCycle
        The lubrication cycle.
    label : str or None
        The curve's legend label; default the friction model's name.

    Returns
    -------
    FrictionDrawing
        The curve (``line``) and the points A-D, which :meth:`FrictionDrawing.update` redraws for another cycle.
    """
    return FrictionDrawing(ax, lub, label)


class FrictionDrawing:
    """The friction coefficient along the path (:func:`draw_friction_along_path`), updated in place.

    Attributes
    ----------
    line : matplotlib.lines.Line2D
        The friction coefficient, coloured by model (:data:`MODEL_COLORS`).
    marks : PointMarks
        The points A-D.
    """

    def __init__(self, ax, lub, label: str | None = None):
        self.ax = ax
        (self.line,) = ax.plot([], [], lw=2)
        self.marks = mark_points(ax, lub.cycle.pair)
        ax.set_xlabel("pinion roll angle [deg]")
        ax.set_ylabel("friction coefficient [-]")
        self.update(lub, label)

    def update(self, lub, label: str | None = None) -> None:
        """Draw ``lub``'s friction coefficient; the limits autoscale to the curve and the marks."""
        s, f = along_path(lub, lub.friction_coefficient)
        self.line.set_data(np.degrees(s / lub.cycle.pair.pinion.base_radius), f)
        self.line.set_color(MODEL_COLORS.get(lub.model, "k"))
        self.line.set_label(label or lub.model)
        self.marks.update(lub.cycle.pair)
        autoscale_as_drawn(self.ax, self.marks.lines.values())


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
        drawing = draw_friction_along_path(ax, lub, label=f"{lub.speed_rpm:g} rpm")
        drawing.line.set_linestyle(styles[k % len(styles)])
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
    mark_points(ax, pair)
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


def draw_film_along_path(ax, lub, twin=None) -> "FilmDrawing":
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
    FilmDrawing
        The artists and the right-hand axes (``twin``), which
        :meth:`FilmDrawing.update` redraws for another cycle.
    """
    return FilmDrawing(ax, lub, twin)


class FilmDrawing:
    """The film thickness along the path and its lambda scale (:func:`draw_film_along_path`), updated in place.

    Attributes
    ----------
    line : matplotlib.lines.Line2D
        The minimum film thickness. [µin]
    limits, limit_labels : list of matplotlib.lines.Line2D, list of matplotlib.text.Annotation
        The regime limits of lambda (:data:`gearlib.lubrication.REGIME_LIMITS`)
        and their labels, hidden where above the axes' top.
    twin : matplotlib.axes.Axes
        The right-hand axes, the lambda scale.
    marks : PointMarks
        The points A-D.
    legend : matplotlib.legend.Legend
    """

    def __init__(self, ax, lub, twin=None):
        from ..lubrication import REGIME_LIMITS

        self.ax = ax
        (self.line,) = ax.plot([], [], color="C4", lw=2, label=r"$h_{min}$ (Dowson-Higginson)")
        ax.set_ylabel(r"$h_{min}$ [µin]")
        ax.set_xlabel("pinion roll angle [deg]")
        self.limits, self.limit_labels = [], []
        for limit in REGIME_LIMITS:
            self.limits.append(ax.axhline(0.0, color="0.4", lw=0.8, ls=":"))
            self.limit_labels.append(ax.annotate(f"λ = {limit:g}", (0.0, 0.0), xytext=(2, 2), textcoords="offset points", fontsize=FONT_SMALL))
        self.twin = ax.twinx() if twin is None else _as_right_twin(twin)
        self.twin.set_ylabel(r"$\lambda = h_{min}/S''$ [-]")
        self.marks = mark_points(ax, lub.cycle.pair)
        self.legend = ax.legend(fontsize=FONT_SMALL, loc="lower center")
        self.update(lub)

    def update(self, lub) -> None:
        """Draw ``lub``'s film thickness, the regime limits below the top, and the lambda scale."""
        from ..lubrication import REGIME_LIMITS

        s, h = along_path(lub, lub.film_thickness)
        roll = np.degrees(s / lub.cycle.pair.pinion.base_radius)
        h_uin = h / INCH * 1e6
        self.line.set_data(roll, h_uin)
        top = h_uin.max() * 1.3
        roughness_uin = lub.composite_roughness / INCH * 1e6
        for limit, line, label in zip(REGIME_LIMITS, self.limits, self.limit_labels):
            at = limit * roughness_uin
            shown = bool(at < top)
            line.set_ydata([at, at])
            label.xy = (roll[0], at)
            line.set_visible(shown)
            label.set_visible(shown)
        self.marks.update(lub.cycle.pair)
        autoscale_as_drawn(self.ax, self.marks.lines.values(), self.limits)
        self.ax.set_ylim(0, top)
        self.twin.set_ylim(0, top / roughness_uin)


def _as_right_twin(twin):
    """Give a cleared ``twinx`` axes back what ``Axes.twinx`` set and ``Axes.clear`` undid; return it."""
    twin.yaxis.tick_right()
    twin.yaxis.set_label_position("right")
    twin.yaxis.set_offset_position("right")
    twin.xaxis.set_visible(False)
    twin.patch.set_visible(False)
    return twin
