"""The book's figures and the explorers' panels: no text smaller than figures.FONT_SMALL (issue 15).

Each figure function of :mod:`gearlib.figures` is drawn here with the inputs
its chapter gives it (the nasa-baseline case; shorter speed grids), and every
visible text of the figure (titles, labels, tick labels, legends,
annotations, contour labels) is measured after a draw.
"""

import functools
import warnings

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.text import Text  # noqa: E402

import gearlib.figures as gf  # noqa: E402
from gearlib.case import load_case  # noqa: E402
from gearlib.dynamics import steady_state  # noqa: E402
from gearlib.lubrication import lubrication_cycle  # noqa: E402
from gearlib.stiffness import ToothModel  # noqa: E402
from gearlib.study import speed_sweep  # noqa: E402


def smallest_text(figure) -> tuple[float, str]:
    """(size [pt], text) of the smallest visible, non-empty text of ``figure``."""
    figure.canvas.draw()
    sizes = [(t.get_fontsize(), t.get_text()) for t in figure.findobj(Text) if t.get_visible() and t.get_text().strip()]
    return min(sizes)


@pytest.fixture(scope="module")
def inputs():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        case = load_case("nasa-baseline")
        system = case.gear_system()
        cycle = case.mesh_cycle()
        speeds = np.linspace(2000, 12000, 30)
        sweep = speed_sweep(system, speeds)
        lubs = [lubrication_cycle(cycle, rpm, **case.lubrication_options) for rpm in (1000, 10000)]
        return {
            "case": case, "pair": case.pair, "cycle": cycle, "system": system, "sweep": sweep, "lubs": lubs,
            "model": ToothModel.from_gear(case.pair.pinion, segments=20, fillet_segments=10),
            "responses": [steady_state(system, rpm) for rpm in (3000, 7000)],
            "ratings": case.ratings(speeds),
        }


@functools.lru_cache(maxsize=1)
def quiet_inputs():
    """The quiet-gears chapter's studies on the nasa-gear-noise-rig preset, on a short speed grid."""
    from gearlib import quiet

    micro = 0.0254e-6
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rig = load_case("nasa-gear-noise-rig")
        speeds = np.linspace(4000, 14000, 12)
        reliefs = [quiet.NO_RELIEF, quiet.TipRelief(1000 * micro), quiet.TipRelief(1000 * micro, shape="parabolic")]
        _, sweeps = quiet.relief_study(rig, reliefs, speeds)
        _, cycles, cr_sweeps = quiet.contact_ratio_study(load_case("nasa-baseline"), (1.5, 2.4), speeds)
        return {
            "rig": rig, "cycle": rig.mesh_cycle(), "sweeps": sweeps, "cycles": cycles, "cr_sweeps": cr_sweeps,
            "harris": quiet.harris_map(rig, reliefs, np.linspace(100, 2000, 5)),
            "best": quiet.best_relief(rig, np.array([0, 750, 1500]) * micro, speeds),
            "load_effect": quiet.relief_load_effect(rig, reliefs[:2], np.array([800, 1700]), speeds),
        }


FIGURES = {
    "figure_involute": lambda i: gf.figure_involute(),
    "figure_roll_angle": lambda i: gf.figure_roll_angle(),
    "figure_involutes_in_action": lambda i: gf.figure_involutes_in_action(i["pair"]),
    "figure_tooth_load": lambda i: gf.figure_tooth_load(i["pair"].pinion),
    "figure_meshing_cycle": lambda i: gf.figure_meshing_cycle(i["pair"]),
    "figure_sliding_velocity": lambda i: gf.figure_sliding_velocity(i["pair"]),
    "figure_segment_model": lambda i: gf.figure_segment_model(i["model"]),
    "figure_fillet_foundation": lambda i: gf.figure_fillet_foundation(i["model"]),
    "figure_normalized_deformation": lambda i: gf.figure_normalized_deformation(i["cycle"]),
    "figure_stiffness_comparison": lambda i: gf.figure_stiffness_comparison(i["cycle"], 14e9, 18e9, 3.5355e6 * 175.126835),
    "figure_stiffness_and_load_sharing": lambda i: gf.figure_stiffness_and_load_sharing(i["cycle"]),
    "figure_regimes": lambda i: gf.figure_regimes(i["pair"], i["case"].transmitted_load, np.geomspace(100, 30000, 6)),
    "figure_friction_coefficient": lambda i: gf.figure_friction_coefficient(i["lubs"], "II.17"),
    "figure_friction_torques": lambda i: gf.figure_friction_torques(i["lubs"][0], "II.19"),
    "figure_model_schematic": lambda i: gf.figure_model_schematic(),
    "figure_flow_chart": lambda i: gf.figure_flow_chart(),
    "figure_mode_shapes": lambda i: gf.figure_mode_shapes(i["system"].modal()),
    "figure_dynamic_load": lambda i: gf.figure_dynamic_load(i["responses"], i["cycle"]),
    "figure_dynamic_factor": lambda i: gf.figure_dynamic_factor(i["sweep"], i["system"].modal().critical_speeds),
    "figure_dynamic_factors": lambda i: gf.figure_dynamic_factors(i["sweep"]),
    "figure_dynamic_factor compared": lambda i: gf.figure_dynamic_factor(i["sweep"], label="a", compare={"b": (i["sweep"], [])}),
    "figure_response_surface": lambda i: gf.figure_response_surface(i["sweep"]),
    "figure_jump_sketch": lambda i: gf.figure_jump_sketch(i["sweep"]),
    "figure_response_contour": lambda i: gf.figure_response_contour(i["sweep"]),
    "figure_parameter_effect": lambda i: gf.figure_parameter_effect({0.05: i["sweep"], 0.1: i["sweep"]}, "mesh damping ratio", "III.8", "effect of damping"),
    "figure_comparison": lambda i: gf.figure_comparison(i["sweep"], i["ratings"]),
    "figure_load_effect": lambda i: gf.figure_load_effect({500 * 4.4482216152605: i["sweep"], 1000 * 4.4482216152605: i["sweep"]}, (3000, 7000)),
    # the quiet-gears chapter (beyond the report)
    "figure_quiet_modification": lambda i: gf.figure_quiet_modification(quiet_inputs()["cycle"]),
    "figure_harris_map": lambda i: gf.figure_harris_map(quiet_inputs()["harris"], quiet_inputs()["rig"].transmitted_load),
    "figure_relief_dynamic_factor": lambda i: gf.figure_relief_dynamic_factor(quiet_inputs()["sweeps"], (5000, 12000)),
    "figure_best_relief": lambda i: gf.figure_best_relief(quiet_inputs()["best"]),
    "figure_contact_ratio_static": lambda i: gf.figure_contact_ratio_static(quiet_inputs()["cycles"]),
    "figure_contact_ratio_dynamic": lambda i: gf.figure_contact_ratio_dynamic(quiet_inputs()["cr_sweeps"]),
    "figure_load_effect_with_relief": lambda i: gf.figure_load_effect_with_relief(quiet_inputs()["load_effect"], 1717.0),
}


@pytest.mark.parametrize("name", FIGURES)
def test_no_figure_text_is_smaller_than_font_small(inputs, name):
    figure = FIGURES[name](inputs)
    try:
        size, text = smallest_text(figure)
    finally:
        plt.close(figure)
    assert size >= gf.FONT_SMALL, f"{name}: {text!r} is {size:g} pt, below {gf.FONT_SMALL} pt"


@pytest.mark.parametrize("builder", ["geometry", "stiffness", "lubrication", "dynamics", "study", "comparison", "quiet_gears"])
def test_no_explorer_text_is_smaller_than_font_small(builder):
    from gearlib import explorers

    explorer = getattr(explorers, f"{builder}_explorer")()
    size, text = smallest_text(explorer.figure)
    assert size >= gf.FONT_SMALL, f"{builder} explorer: {text!r} is {size:g} pt, below {gf.FONT_SMALL} pt"


def test_high_contact_ratio_figures_draw_three_pairs():
    """Figures II.13 and II.14 for a pair of contact ratio 2.23 (40/40 teeth, 8 DP, 20 deg, addendum 1.35): the
    zones alternate between triple and double contact, and successive pairs each carry load over 2.23 cycles."""
    from gearlib.figures.geometry import _zones
    from gearlib.geometry import GearPair, SpurGear
    from gearlib.mesh import mesh_cycle

    long_addendum = {"addendum_coefficient": 1.35, "dedendum_coefficient": 1.6}
    pair = GearPair(SpurGear.from_diametral_pitch(40, 8, name="pinion", **long_addendum), SpurGear.from_diametral_pitch(40, 8, **long_addendum))
    cycle = mesh_cycle(pair, 4448.0, positions=41)
    roll, stiffness, load = gf.mesh_cycles_series(cycle, cycles=4)
    assert stiffness.shape == load.shape == (4 + 2, 4 * 41)
    np.testing.assert_allclose(load.sum(axis=0), 4448.0, rtol=1e-12)
    engaged = (stiffness[1] > 0).sum() / 41  # the pair entering in cycle 1: followed through cycles 1, 2 and 3
    assert engaged == pytest.approx(pair.contact_ratio, abs=1.5 / 41)
    assert [kind for *_, kind in _zones(pair)] == ["triple", "double", "triple", "double", "triple"]
    for figure in (gf.figure_meshing_cycle(pair), gf.figure_stiffness_and_load_sharing(cycle)):
        labels = {text for ax in figure.axes for text in ax.get_legend_handles_labels()[1]}
        assert any("triple" in label for label in labels) or any("pair e" in label for label in labels), labels
        assert smallest_text(figure)[0] >= gf.FONT_SMALL
        plt.close(figure)


@pytest.mark.parametrize("old, new", [("gearlib.plotting", "gearlib.figures"), ("gearlib.widgets", "gearlib.explorers")])
def test_the_old_modules_still_give_every_name_and_warn(old, new, monkeypatch):
    """Issue 26: gearlib.plotting and gearlib.widgets became the packages gearlib.figures and
    gearlib.explorers; the old modules re-export every public name and warn that they moved."""
    import importlib
    import sys

    monkeypatch.delitem(sys.modules, old, raising=False)  # import it afresh, so that it warns again
    with pytest.warns(DeprecationWarning, match=f"{old} is deprecated: import {new} instead") as caught:
        __import__(old)  # as an import statement does (importlib.import_module would be the importer)
    module = sys.modules[old]
    assert caught[0].filename == __file__  # stacklevel=2: the warning names the line that imported it
    package = importlib.import_module(new)
    assert list(module.__all__) == list(package.__all__)
    assert all(getattr(module, name) is getattr(package, name) for name in package.__all__)


# --- legibility (issue 27): legends off the data, labels inside the picture, bands not piled up ---------


def test_comparison_legend_does_not_cover_the_simulation(inputs):
    """Figure III.12: the legend covered the simulation's peak (issue 27: near 4700 rpm, a dynamic factor near 6,
    under the legend's box in the upper left). No point of gearlib's curve, the peak first, may lie inside the legend."""
    figure = gf.figure_comparison(inputs["sweep"], inputs["ratings"])
    try:
        figure.canvas.draw()
        ax = figure.axes[0]
        box = ax.get_legend().get_window_extent()
        sweep = inputs["sweep"]
        peak = int(np.nanargmax(sweep.dynamic_factor))
        x, y = ax.transData.transform((sweep.speed_rpm[peak], sweep.dynamic_factor[peak]))
        assert not box.contains(x, y), f"the legend {box.bounds} covers the peak at ({x:.0f}, {y:.0f}) px"
        points = ax.transData.transform(np.column_stack([sweep.speed_rpm, sweep.dynamic_factor]))
        inside = [(round(px), round(py)) for px, py in points if box.contains(px, py)]
        assert not inside, f"the legend covers {len(inside)} points of the simulation's curve: {inside[:5]}"
    finally:
        plt.close(figure)


@pytest.mark.parametrize("name", ["figure_response_surface", "figure_response_contour", "figure_comparison", "figure_dynamic_factor"])
def test_every_axis_label_lies_inside_the_figure(inputs, name):
    """Figure III.5's y and z labels ran off the picture (issue 27: under a constrained layout its 3-D panel filled
    the figure, and the tight crop the book saves cut the z label): every axis label of every panel (the colour
    bar's too) must lie inside the figure's box and inside its tight box."""
    figure = FIGURES[name](inputs)
    try:
        figure.canvas.draw()
        renderer = figure.canvas.get_renderer()
        # the book saves each figure with bbox_inches="tight" (matplotlib-inline's default): that box too
        tight = figure.get_tightbbox(renderer).transformed(figure.dpi_scale_trans)
        outside = []
        for ax in figure.axes:
            for axis in (getattr(ax, a) for a in ("xaxis", "yaxis", "zaxis") if hasattr(ax, a)):
                label = axis.label
                if label.get_visible() and label.get_text().strip():
                    box = label.get_window_extent(renderer)
                    if (box.x0 < max(0, tight.x0) or box.y0 < max(0, tight.y0)
                            or box.x1 > min(figure.bbox.x1, tight.x1) or box.y1 > min(figure.bbox.y1, tight.y1)):
                        outside.append(f"{label.get_text()!r} at {tuple(round(v) for v in box.extents)}")
        assert not outside, f"{name}: labels outside the figure {figure.bbox.bounds}: {outside}"
    finally:
        plt.close(figure)


def test_figure_iii_4_names_its_peaks_in_a_key_not_over_the_curves(inputs):
    """Figure III.4's peak names, written beside the peaks, lay over the curves and each other (issue 27). Each
    named peak gets a numbered mark just above it (no two marks overlap), and its name goes into the key below
    the axes, one entry per mark, with its speed and dynamic factor."""
    import re

    figure = gf.figure_dynamic_factor(inputs["sweep"], inputs["system"].modal().critical_speeds)
    try:
        figure.canvas.draw()
        renderer = figure.canvas.get_renderer()
        ax = figure.axes[0]
        marks = [t for t in ax.texts if re.fullmatch(r"\d+", t.get_text())]
        assert marks, "no numbered peak"
        assert all(len(t.get_text()) <= 2 for t in ax.texts if not t.get_text().startswith("critical")), \
            [t.get_text() for t in ax.texts]
        boxes = [t.get_window_extent(renderer) for t in marks]
        overlapping = [(a.get_text(), b.get_text()) for i, a in enumerate(marks) for j, b in enumerate(marks)
                       if i < j and boxes[i].overlaps(boxes[j])]
        assert not overlapping, overlapping
        (key,) = figure.legends
        entries = [t.get_text() for t in key.get_texts() if " rpm, DF " in t.get_text()]
        assert len(entries) == len(marks), (entries, [t.get_text() for t in marks])
    finally:
        plt.close(figure)


def test_response_map_has_a_few_bands_and_a_colour_bar(inputs):
    """Figure III.6: twelve line contours piled up at the jump between the branches (issue 27). The map is filled,
    with a colour bar; its band edges are at least a tenth of the surface's range apart, and none lies on the
    static level (a ratio of 1), about which the load ripples at every low speed."""
    from matplotlib.contour import ContourSet

    sweep = inputs["sweep"]
    ratio = sweep.dynamic_load / sweep.static_load
    figure = gf.figure_response_contour(sweep, inputs["pair"])
    try:
        sets = [c for c in figure.axes[0].get_children() if isinstance(c, ContourSet)]
        maps = [c for c in sets if c.filled and len(c.levels) > 2]
        assert len(maps) == 1, f"{len(maps)} filled maps"
        levels = np.asarray(maps[0].levels)
        span = float(np.nanmax(ratio) - np.nanmin(ratio))
        assert np.diff(levels).min() >= span / 10, f"band edges {levels} closer than a tenth of the range {span:.2f}"
        assert levels[0] <= np.nanmin(ratio) and levels[-1] >= np.nanmax(ratio)
        assert np.abs(levels - 1.0).min() > 0.1 * np.diff(levels).min(), f"an edge at the static level: {levels}"
        lines = [c for c in sets if not c.filled]
        assert all(len(c.levels) <= 1 for c in lines), "line contours of the response: they pile up at the jump"
        bars = [ax for ax in figure.axes[1:] if "dynamic load / static load" in ax.get_ylabel()]
        assert bars, "no colour bar labelled with the ratio"
    finally:
        plt.close(figure)


@pytest.mark.parametrize("low, high, bands", [(-0.57, 5.92, 8), (0.9, 1.1, 8), (0.0, 40.0, 8), (1.0, 3.0, 5)])
def test_response_levels_cover_the_range_in_round_bands(low, high, bands):
    levels = gf.response_levels(np.array([low, high]), bands)
    width = np.diff(levels)
    assert np.allclose(width, width[0]) and len(levels) - 1 <= bands + 1
    assert levels[0] <= low and levels[-1] >= high
    assert np.allclose(levels / width[0] % 1, 0.5), f"edges not halfway between multiples of the width: {levels}"
