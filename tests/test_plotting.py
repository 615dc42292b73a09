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
