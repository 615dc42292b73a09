"""Tests of gearlib.widgets: drive the sliders with no kernel and read the handles."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from gearlib.geometry import INCH  # noqa: E402
from gearlib.widgets import PITCH_SYSTEMS, geometry_explorer  # noqa: E402


@pytest.fixture(scope="module")
def explorer():
    return geometry_explorer()


def sliding_line(explorer):
    (line,) = [ln for ln in explorer.axes["sliding"].get_lines() if ln.get_label().startswith("sliding")]
    return line


def test_defaults_are_the_report_gears(explorer):
    assert explorer.message == ""
    assert explorer.pair.contact_ratio == pytest.approx(1.692446, abs=1e-5)
    assert "1.6924" in explorer.readout.value


def test_speed_slider_scales_the_sliding_velocity(explorer):
    explorer.controls["speed"].value = 1000.0
    y1000 = sliding_line(explorer).get_ydata().copy()
    explorer.controls["speed"].value = 3000.0
    y3000 = sliding_line(explorer).get_ydata()
    np.testing.assert_allclose(y3000, 3 * y1000, rtol=1e-12)
    explorer.controls["speed"].value = 1000.0


def test_teeth_slider_changes_contact_ratio_and_drawing(explorer):
    before = explorer.pair.contact_ratio
    xdata = sliding_line(explorer).get_xdata().copy()
    explorer.controls["teeth_gear"].value = 60
    assert explorer.pair.contact_ratio > before
    assert f"{explorer.pair.contact_ratio:.4f}" in explorer.readout.value
    assert not np.allclose(sliding_line(explorer).get_xdata()[[0, -1]], xdata[[0, -1]])
    explorer.controls["teeth_gear"].value = 36


def test_bad_combination_shows_a_message(explorer):
    explorer.controls["teeth_pinion"].value = 12
    assert explorer.pair is None
    assert "undercut" in explorer.message
    assert "No valid gear pair" in explorer.readout.value
    texts = [t.get_text() for t in explorer.axes["mesh"].texts]
    assert any("undercut" in t for t in texts)
    explorer.controls["teeth_pinion"].value = 36
    assert explorer.pair is not None and explorer.message == ""


def test_module_toggle_keeps_the_geometry(explorer):
    explorer.controls["pitch_system"].value = PITCH_SYSTEMS[1]
    assert explorer.controls["pitch"].value == pytest.approx(3.175)
    assert explorer.pair.module == pytest.approx(INCH / 8)
    explorer.controls["pitch_system"].value = PITCH_SYSTEMS[0]
    assert explorer.controls["pitch"].value == pytest.approx(8.0)


@settings(max_examples=60, deadline=None)
@given(data=st.data())
def test_every_slider_combination_draws_or_explains(explorer, data):
    """Any values within the sliders' ranges give a drawing or a message, never an exception."""
    with explorer.hold_updates():
        for name, control in explorer.controls.items():
            if name == "pitch_system":
                control.value = data.draw(st.sampled_from(PITCH_SYSTEMS))
            elif isinstance(control.value, int):
                control.value = data.draw(st.integers(control.min, control.max))
            else:
                control.value = data.draw(st.floats(control.min, control.max))
    assert (explorer.pair is None) != (explorer.message == "")
    if explorer.pair is not None:
        assert explorer.pair.contact_ratio >= 1
        assert np.all(np.isfinite(sliding_line(explorer).get_ydata()))
    else:
        assert explorer.readout.value.startswith("<p style='color:#b00020'>")


@pytest.fixture(scope="module")
def stiffness():
    from gearlib.widgets import stiffness_explorer

    return stiffness_explorer()


def mesh_line(explorer):
    (line,) = [ln for ln in explorer.axes["stiffness"].get_lines() if ln.get_label().startswith("mesh stiffness")]
    return line


def test_stiffness_explorer_redraws(stiffness):
    assert stiffness.message == ""
    before = mesh_line(stiffness).get_ydata().copy()
    stiffness.controls["face_width"].value = 2.0
    after = mesh_line(stiffness).get_ydata()
    assert np.nanmean(after) > 1.7 * np.nanmean(before)
    assert f"{stiffness.cycle.mean_mesh_stiffness / (4.4482216152605 / INCH):.4g}" in stiffness.readout.value
    stiffness.controls["face_width"].value = 1.0


def test_tip_relief_slider_unloads_the_entering_pair(stiffness):
    stiffness.controls["tip_relief"].value = 2000.0
    assert stiffness.cycle.load_share[0][0] == 0.0
    stiffness.controls["tip_relief"].value = 0.0
    assert stiffness.cycle.load_share[0][0] > 0.3


@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_stiffness_explorer_draws_or_explains(stiffness, data):
    with stiffness.hold_updates():
        for control in stiffness.controls.values():
            if isinstance(control.value, int):
                control.value = data.draw(st.integers(control.min, control.max))
            else:
                control.value = data.draw(st.floats(control.min, control.max))
    assert (stiffness.cycle is None) != (stiffness.message == "")
    if stiffness.cycle is not None:
        assert np.all(np.isfinite(stiffness.cycle.mesh_stiffness))
        np.testing.assert_allclose(stiffness.cycle.load.sum(axis=0), stiffness.cycle.transmitted_load)


@pytest.fixture(scope="module")
def lubrication():
    from gearlib.widgets import lubrication_explorer

    return lubrication_explorer()


def test_lubrication_explorer_speed_and_model(lubrication):
    lam_slow = lubrication.lubrication.specific_film[0].max()
    lubrication.controls["speed"].value = 10000.0
    assert lubrication.lubrication.specific_film[0].max() == pytest.approx(lam_slow * 10**0.7, rel=1e-6)
    assert "regime" in lubrication.readout.value
    lubrication.controls["model"].value = "none"
    (line,) = lubrication.axes["friction"].get_lines()[:1]
    assert np.all(line.get_ydata() == 0)
    lubrication.controls["model"].value = "buckingham"
    assert lubrication.lubrication.friction_coefficient.max() > 0
    lubrication.controls["speed"].value = 1000.0


@settings(max_examples=20, deadline=None)
@given(data=st.data())
def test_lubrication_explorer_draws_or_explains(lubrication, data):
    with lubrication.hold_updates():
        for name, control in lubrication.controls.items():
            if name == "model":
                control.value = data.draw(st.sampled_from(control.options))
            else:
                control.value = data.draw(st.floats(control.min if not hasattr(control, "base") else 10**control.min,
                                                    control.max if not hasattr(control, "base") else 10**control.max))
    assert lubrication.lubrication is not None, lubrication.message
    assert np.all(np.isfinite(lubrication.lubrication.friction_coefficient))


@pytest.fixture(scope="module")
def dynamics():
    from gearlib.widgets import dynamics_explorer

    return dynamics_explorer()


def test_dynamics_explorer_marks_separation(dynamics):
    dynamics.controls["speed"].value = 3000.0
    assert not dynamics.response.separated and "no" in dynamics.readout.value
    dynamics.controls["speed"].value = 7600.0
    assert dynamics.response.separated
    lines = dynamics.axes["load"].get_lines()
    assert any(line.get_marker() == "x" for line in lines)
    dynamics.controls["mesh_damping"].value = 0.25
    assert dynamics.response.dynamic_factor < 2.7
    dynamics.controls["mesh_damping"].value = 0.10
    dynamics.controls["speed"].value = 1000.0


def test_study_explorer_sweeps_live():
    from gearlib.widgets import study_explorer

    explorer = study_explorer(points=30)
    assert explorer.message == "" and explorer.sweep.speed_rpm.size == 30
    explorer.controls["parameter"].value = "tooth_stiffness_scale"
    assert explorer.controls["value"].description.startswith("tooth stiffness")
    explorer.controls["value"].value = 1.5
    assert explorer.sweep.label == "tooth_stiffness_scale = 1.5"
    assert "main resonance" in explorer.readout.value
    lines = [ln.get_label() for ln in explorer.axes["sweep"].get_lines()]
    assert "base case" in lines


def test_comparison_explorer_redraws():
    from gearlib.widgets import comparison_explorer

    explorer = comparison_explorer(points=30)
    assert explorer.message == ""
    before = explorer.ratings["agma_2001"]["load_ratio"].copy()
    explorer.controls["agma_quality"].value = 6
    assert np.all(explorer.ratings["agma_2001"]["load_ratio"] > before)  # poorer accuracy, larger factor
    labels = [ln.get_label() for ln in explorer.axes["comparison"].get_lines()]
    assert any("ISO 6336" in label for label in labels) and any("gearlib" in label for label in labels)


# --- the precomputed players of the static book --------------------------------

def test_static_player_draws_one_frame_per_value_with_the_live_explorer():
    """Explorer.static_player: frames from the explorer's own compute/draw, no CDN link, state restored."""
    import re

    explorer = geometry_explorer()
    explorer.controls["speed"].value = 1500.0
    start = explorer.controls["speed"].value
    before = sliding_line(explorer).get_ydata().copy()
    player = explorer.static_player("speed", [1000.0, 2000.0, 4000.0])
    assert player.values == (1000.0, 2000.0, 4000.0) and player.messages == ("", "", "")
    frames = re.findall(r"data:image/png;base64,", player.html)
    assert len(frames) == 3
    assert 'class="anim-slider"' in player.html
    assert not re.search(r'(href|src)="(https?:)?//', player.html), "the player must not load anything from the network"
    assert player._repr_html_() == player.html
    # the live explorer is back where it was
    assert explorer.controls["speed"].value == start
    np.testing.assert_array_equal(sliding_line(explorer).get_ydata(), before)


def test_static_player_frame_that_cannot_be_made_keeps_its_message():
    explorer = geometry_explorer()  # the report's gears, not the state the other tests left
    player = explorer.static_player("teeth_pinion", [12, 36])
    assert "undercut" in player.messages[0] and player.messages[1] == ""
    assert explorer.controls["teeth_pinion"].value == 36 and explorer.message == ""


@pytest.mark.parametrize(
    "control, values, match",
    [
        ("rpm", [1000.0, 2000.0], "control must be one of"),
        ("speed", [1000.0], "at least two"),
        ("speed", [1000.0, 50000.0], r"slider range \[100, 10000\]; got \[50000.0\]"),
    ],
)
def test_static_player_rejects_bad_requests(explorer, control, values, match):
    with pytest.raises(ValueError, match=match):
        explorer.static_player(control, values)


def test_static_player_frames_share_axis_limits(stiffness):
    """With shared_axes, every frame is drawn on the same limits (those of all frames)."""
    seen = []
    original = stiffness._show

    def spy(result, message):
        original(result, message)
        seen.append(stiffness.axes["load"].get_ylim())

    stiffness._show = spy
    try:
        stiffness.static_player("load", [500.0, 5000.0])
    finally:
        del stiffness._show
    # the frames are the last two draws before the final restore
    assert seen[-3] == pytest.approx(seen[-2])


def test_static_player_frames_draw_their_own_value():
    """Each frame is drawn with its own control value, not the slider's (which the player never moves)."""
    explorer = geometry_explorer()
    peaks = []
    show = explorer._show

    def spy(result, message):
        show(result, message)
        peaks.append(np.nanmax(np.abs(sliding_line(explorer).get_ydata())))

    explorer._show = spy
    explorer.static_player("speed", [1000.0, 2000.0, 4000.0], shared_axes=False)
    frames = peaks[-4:-1]  # the three frames, then the restored figure
    np.testing.assert_allclose(np.array(frames) / frames[0], [1.0, 2.0, 4.0], rtol=1e-12)
    assert peaks[-1] == pytest.approx(frames[0] * explorer.controls["speed"].value / 1000.0)
