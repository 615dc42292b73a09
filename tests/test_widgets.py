"""Tests of gearlib.explorers: drive the sliders with no kernel and read the handles."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from gearlib.geometry import INCH  # noqa: E402
from gearlib.explorers import PITCH_SYSTEMS, geometry_explorer, option_values  # noqa: E402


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
    from gearlib.explorers import stiffness_explorer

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
    from gearlib.explorers import lubrication_explorer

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
                control.value = data.draw(st.sampled_from(option_values(control)))
            else:
                control.value = data.draw(st.floats(control.min if not hasattr(control, "base") else 10**control.min,
                                                    control.max if not hasattr(control, "base") else 10**control.max))
    assert lubrication.lubrication is not None, lubrication.message
    assert np.all(np.isfinite(lubrication.lubrication.friction_coefficient))


@pytest.fixture(scope="module")
def dynamics():
    from gearlib.explorers import dynamics_explorer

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


def test_dynamics_explorer_draws_the_static_start_first_then_the_other_solutions(dynamics):
    """Issue 13: a move answers at once with the solution from the static state; the search for the others
    (study.solutions_at) follows and is drawn as a refinement. 6000 rpm lies inside the report system's band
    of two solutions (4714-7261 rpm on the 200-speed grid of benchmarks/bench_study.py)."""
    seen = []
    refine = dynamics.refine

    def watched(values, result):
        seen.append((dynamics.result[3], dynamics.redraws, "looking" in dynamics.readout.value, dynamics.status.value))
        return refine(values, result)

    dynamics.refine = watched
    try:
        redraws, refinements = dynamics.redraws, dynamics.refinements
        dynamics.controls["speed"].value = 6000.0
    finally:
        del dynamics.refine
    (quick, drawn, looking, status), = seen
    assert quick is None and drawn == redraws + 1 and looking and "other stable solutions" in status
    assert dynamics.redraws == redraws + 1 and dynamics.refinements == refinements + 1
    solutions = dynamics.result[3]
    assert solutions.from_static is dynamics.response and solutions.coexisting
    assert "looking" not in dynamics.readout.value and dynamics.status.value == explorer_base().STATUS_IDLE
    assert len(dynamics.axes["load"].get_lines()) > 2  # both solutions and the static load
    dynamics.controls["speed"].value = 1000.0


def test_a_refinement_is_dropped_when_newer_values_wait(dynamics):
    """A value that comes while the search for other solutions runs (a browser change, kept while busy)
    is computed next, and the stale search's result is never drawn."""
    refine = dynamics.refine
    speeds = []

    def overtaken(values, result):
        speeds.append(values["speed"])
        if len(speeds) == 1:
            dynamics.controls["speed"].value = 3000.0  # kept: a redraw runs
        return refine(values, result)

    dynamics.refine = overtaken
    try:
        refinements = dynamics.refinements
        dynamics.controls["speed"].value = 6000.0
    finally:
        del dynamics.refine
    assert speeds == [6000.0, 3000.0]
    assert dynamics.refinements == refinements + 1  # only the latest values' refinement was drawn
    assert dynamics.response.speed_rpm == 3000.0 and dynamics.result[3].from_static is dynamics.response
    dynamics.controls["speed"].value = 1000.0


def test_study_explorer_sweeps_live():
    from gearlib.explorers import study_explorer

    explorer = study_explorer(points=30)
    assert explorer.message == "" and explorer.sweep.speed_rpm.size == 30
    explorer.controls["parameter"].value = "tooth_stiffness_scale"
    assert explorer.controls["value"].description.startswith("tooth stiffness")
    explorer.controls["value"].value = 1.5
    assert explorer.sweep.label == "tooth stiffness × 1.50"
    assert "main resonance" in explorer.readout.value
    lines = [ln.get_label() for ln in explorer.axes["sweep"].get_lines()]
    assert "base case, swept up" in lines and "tooth stiffness × 1.50, swept up" in lines  # both branches (issue 14)


def test_comparison_explorer_redraws():
    from gearlib.explorers import comparison_explorer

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


# --- issue 13: the study's dropdown, busy state and coalescing, memoized sweeps, redraw time --------

LBF = 4.4482216152605


@pytest.fixture(scope="module")
def study():
    from gearlib.explorers import study_explorer

    return study_explorer(points=8)


# The base case's values of nasa-baseline (gearlib/presets): 1000 lbf along the line of action,
# mesh damping ratio 0.10 (report §III.3), the case itself for the scales, 1139 N m/rad shafts
# (10081 lb in/rad), 8 diametral pitch.
BASE_VALUES = {
    "transmitted_load": 1000.0,
    "mesh_damping_ratio": 0.10,
    "tooth_stiffness_scale": 1.0,
    "gear_inertia_scale": 1.0,
    "shaft_stiffness": 10081.0,
    "diametral_pitch": 8.0,
}


@pytest.mark.parametrize("parameter", list(BASE_VALUES))
def test_study_dropdown_keeps_the_base_case_value(study, parameter):
    """Choosing a parameter shows the base case's value (not a quarter of the range), and solves nothing."""
    other = "gear_inertia_scale" if parameter != "gear_inertia_scale" else "diametral_pitch"
    study.controls["parameter"].value = other
    study.controls["parameter"].value = parameter
    assert study.controls["value"].value == pytest.approx(BASE_VALUES[parameter], rel=1e-4)
    assert study.solver_calls == []  # the varied case is the base case, whose sweep is remembered
    np.testing.assert_array_equal(study.sweep.dynamic_factor, study.result[0].dynamic_factor)
    assert "none (all remembered)" in study.readout.value


def test_study_dropdown_clamps_a_base_value_outside_the_slider():
    import dataclasses

    from gearlib.case import load_case
    from gearlib.explorers import STUDY_SLIDERS, study_explorer

    heavy = dataclasses.replace(load_case("nasa-baseline"), transmitted_load=20000 * LBF)
    explorer = study_explorer(heavy, points=4)
    explorer.controls["parameter"].value = "transmitted_load"
    assert explorer.controls["value"].value == STUDY_SLIDERS["transmitted_load"][2]  # 5000 lbf, the slider's top
    assert not explorer.is_base_value("transmitted_load", explorer.controls["value"].value)  # a varied case, solved
    assert explorer.sweep.label == "load 5000 lbf"


def test_study_remembers_sweeps_by_their_parameters(study):
    study.controls["parameter"].value = "mesh_damping_ratio"
    study.controls["value"].value = 0.2
    assert [c.label for c in study.solver_calls] == ["mesh damping ratio 0.20"]
    assert study.solver_calls[0].speeds == 8
    study.controls["value"].value = 0.1  # the base case
    assert study.solver_calls == []
    study.controls["value"].value = 0.2  # seen before
    assert study.solver_calls == [] and study.sweep.label == "mesh damping ratio 0.20"


@pytest.fixture
def damping_study(study):
    """The study explorer varying the mesh damping ratio at its base value, whichever tests ran before.

    The explorer is shared by the module's tests, and pytest-xdist sends them to
    the workers in any order: a test that set another parameter before would
    clamp these tests' damping values to that parameter's slider.
    """
    study.controls["parameter"].value = "mesh_damping_ratio"
    study.controls["value"].value = BASE_VALUES["mesh_damping_ratio"]
    return study


def readout_and_status_states(explorer):
    """Record every value the readout and the status take (observers see each one)."""
    seen = {"readout": [], "status": []}
    explorer.readout.observe(lambda change: seen["readout"].append(change["new"]), names="value")
    explorer.status.observe(lambda change: seen["status"].append(change["new"]), names="value")
    return seen


def test_a_slow_explorer_shows_that_it_computes(damping_study):
    from gearlib.explorers import BUSY_STATUS, STATUS_IDLE, status_html

    seen = readout_and_status_states(damping_study)
    damping_study.controls["value"].value = 0.12
    # the readout is never replaced by a "computing" line (issue 27): it changes to the new values only
    assert all("computing" not in value for value in seen["readout"]) and "main resonance" in seen["readout"][-1]
    # computing (dimmed), drawn with the branch swept up; then the branch swept down (a refinement), drawn
    assert seen["status"] == [BUSY_STATUS, STATUS_IDLE, status_html(damping_study.refine_status), STATUS_IDLE]
    assert "sweeping" in seen["readout"][-2] and "sweeping" not in seen["readout"][-1] and damping_study.sweep.direction == "both"
    assert not damping_study.busy and explorer_base().BUSY_CLASS not in damping_study.output._dom_classes


def explorer_base():
    """The module of the Explorer base class, whose globals the explorers' redraws use."""
    from gearlib.explorers import base

    return base


def test_a_fast_explorer_shows_busy_only_after_a_slow_redraw(explorer):
    seen = readout_and_status_states(explorer)
    explorer.last_seconds = 0.0  # as if the last redraw had been quick (this one's time depends on the machine's load)
    explorer.controls["speed"].value = 1200.0
    assert seen["status"] == []
    explorer.last_seconds = 1.0  # as if the last redraw had taken a second
    explorer.controls["speed"].value = 1000.0
    assert seen["status"][0] == explorer_base().BUSY_STATUS and seen["status"][-1] == explorer_base().STATUS_IDLE


def test_values_that_come_while_computing_are_coalesced(damping_study):
    """While a redraw computes, new values are only kept; the latest is computed once, after it."""
    computed = []
    compute = damping_study.compute
    busy_meanwhile = []

    def slow_compute(values):
        computed.append(values["value"])
        if len(computed) == 1:  # the browser delivers three more steps while this one runs
            for step in (0.27, 0.28, 0.29):
                damping_study.controls["value"].value = step
                busy_meanwhile.append(damping_study.busy)
        return compute(values)

    damping_study.compute = slow_compute
    try:
        requests, computations = damping_study.requests, damping_study.computations
        damping_study.controls["value"].value = 0.26
    finally:
        del damping_study.compute
    assert computed == [0.26, 0.29]  # 0.27 and 0.28 were never computed
    assert busy_meanwhile == [True, True, True]
    assert (damping_study.requests - requests, damping_study.computations - computations) == (4, 2)
    assert damping_study.sweep.label == "mesh damping ratio 0.29" and not damping_study.busy


def test_a_deferred_redraw_computes_only_the_latest_values(damping_study):
    jobs = []
    damping_study.dispatch = jobs.append
    try:
        computations = damping_study.computations
        for value in (0.16, 0.17, 0.18):
            damping_study.controls["value"].value = value
        assert len(jobs) == 1 and damping_study.busy and damping_study.computations == computations
        jobs.pop()()
    finally:
        damping_study.dispatch = explorer_base().run_in_thread_from_browser
    assert damping_study.computations == computations + 1 and not damping_study.busy
    assert damping_study.sweep.label == "mesh damping ratio 0.18"


def test_a_change_from_the_browser_computes_in_a_worker_thread(damping_study, monkeypatch):
    """In a kernel a browser's change runs in a thread, so the kernel receives the next ones meanwhile."""
    import threading
    import time

    w = explorer_base()
    release = threading.Event()
    computed = []
    compute = damping_study.compute

    def compute_in_worker(values):
        computed.append((values["value"], threading.current_thread() is threading.main_thread()))
        release.wait(30)  # the first computation runs until the test has made its changes
        return compute(values)

    monkeypatch.setattr(w, "_change_from_browser", lambda: True)
    damping_study.compute = compute_in_worker
    try:
        for value in (0.21, 0.22, 0.23):
            damping_study.controls["value"].value = value  # returns at once: the worker computes
        assert damping_study.busy
        release.set()
        deadline = time.monotonic() + 60
        while damping_study.busy and time.monotonic() < deadline:
            time.sleep(0.01)
    finally:
        release.set()
        del damping_study.compute
    assert not damping_study.busy
    assert computed == [(0.21, False), (0.23, False)]  # in the worker; 0.22 came while busy and was replaced
    assert damping_study.sweep.label == "mesh damping ratio 0.23"


def test_an_unexpected_error_leaves_the_explorer_usable(damping_study):
    def broken(values):
        raise RuntimeError("a bug")

    damping_study.compute = broken
    try:
        with pytest.raises(RuntimeError, match="a bug"):
            damping_study.controls["value"].value = 0.24
    finally:
        del damping_study.compute
    assert not damping_study.busy and damping_study.status.value == explorer_base().STATUS_IDLE
    damping_study.controls["value"].value = 0.25
    assert damping_study.sweep.label == "mesh damping ratio 0.25"


def test_comparison_accuracy_grades_solve_nothing():
    from gearlib.explorers import comparison_explorer

    explorer = comparison_explorer(points=6)
    explorer.controls["agma_quality"].value = 7
    explorer.controls["iso_grade"].value = 8
    assert explorer.solver_calls == [] and "none (all remembered)" in explorer.readout.value
    explorer.controls["load"].value = 2000.0
    assert len(explorer.solver_calls) == 1
    explorer.controls["load"].value = 1000.0
    assert explorer.solver_calls == []


def test_geometry_and_stiffness_redraw_well_within_a_second(explorer, stiffness):
    """A generous bound for a noisy 2-core machine; benchmarks/bench_widgets.py checks 0.3 s on an idle one."""
    import time

    times = []
    for e, name, values in ((explorer, "teeth_gear", (40, 60, 36)), (stiffness, "face_width", (1.5, 2.0, 1.0))):
        for value in values:
            start = time.perf_counter()
            e.controls[name].value = value
            e.render_png()  # what the explorer sends to the browser
            times.append(time.perf_counter() - start)
    assert float(np.median(times)) < 1.0, times


def _image(explorer):
    import io

    import matplotlib.image as mpimg

    return mpimg.imread(io.BytesIO(explorer.render_png()))


# The explorers whose redraw solves speed sweeps (seconds each, refined) take a few moves instead of every
# slider to both ends, their speed range among them, and end on that range.
SWEEPING_MOVES = {
    "comparison": (("load", 5000.0), ("speeds", (200.0, 25000.0)), ("agma_quality", 5), ("load", 100.0)),
    "study": (("value", 0.3), ("speeds", (3000.0, 9000.0)), ("parameter", "transmitted_load"), ("value", 5000.0),
              ("parameter", "tooth_stiffness_scale"), ("value", 2.0)),
}


@pytest.mark.parametrize("builder", ["geometry", "stiffness", "lubrication", "dynamics", "quiet_gears", "comparison", "study"])
def test_a_redrawn_figure_equals_a_new_explorers(builder):
    """An explorer updates its figure in place or draws it anew (issues 13, 26);
    after the sliders went to their ends and a combination that cannot be made, the image is
    pixel for pixel that of a new explorer built with the same values (drawn from scratch: the
    first drawing of an explorer that draws in place)."""
    from gearlib import explorers

    build = getattr(explorers, f"{builder}_explorer")
    moved = build()
    sliders = {k: c for k, c in moved.controls.items() if hasattr(c, "max") and isinstance(c.value, (int, float))}
    start = moved.values()
    moves = SWEEPING_MOVES.get(builder) or [(name, value) for name, slider in sliders.items() for value in (slider.max, slider.min)]
    messages = []
    for name, value in moves:
        moved.controls[name].value = value
        moved.render_png()
        messages.append(moved.message)
    if builder == "geometry":
        assert any(messages), "some extreme should be a pair that cannot be made (the message panels)"
    with moved.hold_updates():
        for name, value in start.items():
            moved.controls[name].value = value
        if builder in SWEEPING_MOVES:  # on another speed range than the first drawing's: its limits are not the first ones
            moved.controls["speeds"].value = dict(moves)["speeds"]
    name, slider = next(iter(sliders.items()))
    slider.value = (slider.value + slider.max) / 2 if isinstance(slider.value, float) else slider.value + 1
    fresh = build()
    # An explorer that draws in place (issue 26) draws the new one's picture anew, on cleared panels, as at its first drawing.
    fresh.draws_in_place = False
    with fresh.hold_updates():
        for key, value in moved.values().items():
            fresh.controls[key].value = value
    assert not moved.message
    np.testing.assert_array_equal(_image(moved), _image(fresh))


@pytest.mark.parametrize("builder", ["geometry", "lubrication"])
def test_save_buttons_write_the_figure_and_its_curves(builder, tmp_path, monkeypatch):
    """Issue 15: one button saves the current figure (PNG), one its curves (CSV), beside the notebook;
    a second save keeps the first file."""
    import matplotlib.image as mpimg
    import pandas as pd

    from gearlib import explorers

    monkeypatch.chdir(tmp_path)
    explorer = getattr(explorers, f"{builder}_explorer")()
    png, csv, saved = explorer.save_buttons.children
    png.click()
    png.click()
    csv.click()
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"{builder}-1.csv", f"{builder}-1.png", f"{builder}-2.png"]
    # issue 27: the message keeps both kinds' confirmations, the PNG's (the latest one) and then the CSV's
    assert f"{builder}-2.png" in saved.value and f"{builder}-1.csv" in saved.value and f"{builder}-1.png" not in saved.value
    image = mpimg.imread(tmp_path / f"{builder}-1.png")
    assert image.shape[1] == round(explorer.figure.get_figwidth() * 150)  # 150 dpi
    table = pd.read_csv(tmp_path / f"{builder}-1.csv")
    assert list(table.columns) == ["panel", "curve", "x", "y", "x_label", "y_label"]
    drawn = sum(len(line.get_xdata()) for ax in explorer.axes.values() for line in ax.get_lines() if line.get_visible())
    assert len(table) == drawn > 0 and table[["x", "y"]].notna().all().all()


def test_a_save_that_cannot_write_says_so(tmp_path):
    from gearlib import explorers

    explorer = explorers.geometry_explorer()
    png, _, saved = explorer.save_buttons.children
    explorer.save_png = lambda: (_ for _ in ()).throw(PermissionError(13, "Permission denied", str(tmp_path)))
    explorer.save_buttons = explorer._save_buttons()
    png, _, saved = explorer.save_buttons.children
    png.click()
    assert "could not save the figure" in saved.value and "Permission denied" in saved.value


def test_the_figure_goes_into_the_output_as_its_state_never_through_a_display(monkeypatch):
    """In a kernel, the explorer's image is the Output widget's ``outputs``; the widget never captures a display.

    A ``with output: display(...)`` sets the widget's ``msg_id``; nbclient, executing the
    book, then sends the widget's state back on the shell channel while it waits there
    for the cell's reply, and on a busy machine the reply was read only at the 120 s
    cell timeout (see gearlib.explorers.rendering.show_figure).
    """
    import IPython
    import ipywidgets as w

    from gearlib.explorers.rendering import show_figure

    output = w.Output()
    captured = []
    output.observe(lambda change: captured.append(change["new"]), names="msg_id")
    monkeypatch.setattr(IPython, "get_ipython", lambda: object())  # "in a kernel"
    show_figure(output, b"\x89PNG fake")
    (shown,) = output.outputs
    assert shown["output_type"] == "display_data" and shown["data"]["image/png"] == "iVBORyBmYWtl"
    assert captured == [] and output.msg_id == ""


def test_encode_png_keeps_every_pixel():
    """The explorers' own PNG encoder (issue 13) gives back the RGBA pixels it was given."""
    import io

    import matplotlib.image as mpimg

    from gearlib.explorers import encode_png

    rgba = np.random.default_rng(0).integers(0, 256, size=(7, 5, 4), dtype=np.uint8)
    decoded = mpimg.imread(io.BytesIO(encode_png(rgba, 1)))
    np.testing.assert_array_equal(np.round(decoded * 255).astype(np.uint8), rgba)


def test_deferred_collection_restores_the_collector():
    """Issue 13: the collector is off inside nested deferrals and on again after the last; off stays off."""
    import gc

    from gearlib.explorers.base import _DeferredCollection

    deferred = _DeferredCollection()
    was = gc.isenabled()
    try:
        gc.enable()
        with deferred:
            with deferred:
                assert not gc.isenabled()
            assert not gc.isenabled()
        assert gc.isenabled()
        gc.disable()
        with deferred:
            pass
        assert not gc.isenabled()
    finally:
        (gc.enable if was else gc.disable)()


# Issue 26: states each explorer that draws in place goes through (control values, one state a step): a higher
# contact ratio (more pairs, other zones and legend entries), a pair that cannot be made, and back.
IN_PLACE_MOVES = {
    "geometry": [{"addendum": 1.4, "pressure_angle": 14.5}, {"teeth_pinion": 8}, {"teeth_pinion": 36, "teeth_gear": 200},
                 {"pitch_system": "module"}, {"addendum": 1.0, "pressure_angle": 25.0, "speed": 10000.0}],
    "stiffness": [{"pressure_angle": 15.0, "teeth_pinion": 120, "teeth_gear": 200}, {"tip_relief": 2000.0},
                  {"teeth_pinion": 16, "pressure_angle": 30.0}, {"spacing_error": -1000.0, "load": 50.0}],
    "lubrication": [{"speed": 30000.0, "model": "buckingham"}, {"roughness": 64.0, "viscosity": 1.0},
                    {"model": "constant", "load": 10000.0}, {"speed": 100.0, "model": "none"}],
    "dynamics": [{"speed": 6000.0}, {"speed": 9000.0}, {"backlash": 0.0, "mesh_damping": 0.3}, {"speed": 2000.0, "load": 50.0}],
}


@pytest.mark.parametrize("builder", sorted(IN_PLACE_MOVES))
def test_an_updated_figure_equals_one_drawn_anew(builder):
    """An explorer that draws in place (issue 26), after each move, shows pixel for pixel what the same explorer
    shows when it clears its panels and draws them anew (``draws_in_place`` off), and saves the same curves."""
    from gearlib import explorers

    build = getattr(explorers, f"{builder}_explorer")
    in_place, anew = build(), build()
    assert type(in_place).draws_in_place
    anew.draws_in_place = False
    for values in IN_PLACE_MOVES[builder]:
        for explorer in (in_place, anew):
            with explorer.hold_updates():
                for name, value in values.items():
                    explorer.controls[name].value = value
        assert in_place.message == anew.message
        np.testing.assert_array_equal(_image(in_place), _image(anew), err_msg=str(values))
        assert in_place.figure_data().equals(anew.figure_data()), values


# ---------------------------------------------------------------------------
# Issue 27, "The explorers, live": nothing moves while computing, readouts from what the figure draws,
# names and units for people, sliders wide enough, the stiffness explorer within a 900 px window.
# ---------------------------------------------------------------------------

import re  # noqa: E402


def _blocks(markup: str) -> int:
    """Lines of an HTML value: its block elements and line breaks (a text alone is one)."""
    return max(1, len(re.findall(r"<(?:p|tr|br|div|li|h\d)\b", markup)))


def test_status_and_readout_keep_their_height_while_computing():
    """Issue 27: while computing, the status line appeared (28 px) and the readout collapsed to one "computing"
    line, so the figure below moved several times a redraw.  Now the status holds one line in both states, the
    readout keeps its content (greyed by a class) and only the picture dims."""
    from gearlib import explorers
    from gearlib.explorers import BUSY_CLASS, BUSY_READOUT_CLASS, BUSY_STATUS, STATUS_CLASS, STATUS_IDLE

    explorer = explorers.quiet_gears_explorer()  # may_be_slow: shows the busy state at every redraw
    idle = (explorer.status.value, explorer.readout.value)
    seen = []
    compute = explorer.compute

    def watched(values):
        seen.append((explorer.status.value, explorer.readout.value, set(explorer.readout._dom_classes), set(explorer.output._dom_classes)))
        return compute(values)

    explorer.compute = watched
    try:
        explorer.controls["speed"].value = explorer.controls["speed"].value + 500.0
    finally:
        del explorer.compute
    (status, readout, readout_classes, output_classes), = seen
    assert status == BUSY_STATUS and idle[0] == explorer.status.value == STATUS_IDLE
    assert _blocks(status) == _blocks(STATUS_IDLE) == 1 and status.count(STATUS_CLASS) == STATUS_IDLE.count(STATUS_CLASS) == 1
    assert readout == idle[1]  # the readout's content (so its height) stays while computing
    assert BUSY_READOUT_CLASS in readout_classes and BUSY_CLASS in output_classes
    assert BUSY_READOUT_CLASS not in explorer.readout._dom_classes and BUSY_CLASS not in explorer.output._dom_classes
    assert _blocks(explorer.readout.value) == _blocks(idle[1])  # the same rows for the new values
    # the rules come with the explorer (not with the busy status): the status line never wraps to two lines
    style = explorers.EXPLORER_STYLE
    assert f".{STATUS_CLASS} {{display: block; white-space: nowrap" in style and f".{BUSY_CLASS} {{opacity" in style


def test_the_study_readout_keeps_its_rows_from_quick_to_refined(damping_study):
    """The readout of the branch swept up and of the two-way sweep that follows have the same rows."""
    seen = readout_and_status_states(damping_study)
    damping_study.controls["value"].value = 0.14
    assert len(seen["readout"]) >= 2 and "sweeping" in seen["readout"][0]
    assert len({_blocks(value) for value in seen["readout"]}) == 1


def _synthetic_sweep(speed, factor, attracting):
    from gearlib.study import SweepResult

    n = speed.size
    return SweepResult(speed_rpm=speed, dynamic_factor=factor, dynamic_load=np.ones((n, 2)), tooth_load=None,
                       separation=np.zeros((n, 2), bool), converged=np.ones(n, bool), stable=np.asarray(attracting, bool),
                       static_load=1.0)


def test_the_study_readout_skips_solutions_that_are_not_stable():
    """Issue 27: at damping 0.01 the readout named "parametric resonance 1250 rpm, DF 5.195", a value flagged not
    stable that the figure does not draw, beside curves near 2.2.  A sweep with such a point: the finder over every
    point (SweepResult.peaks) names it; the readout, over the attracting solutions only, does not."""
    from gearlib.explorers import readout_peaks

    speed = np.linspace(1000.0, 8000.0, 71)
    factor = 1.5 + 4.0 * np.exp(-((speed - 4700.0) / 300.0) ** 2) + 0.7 * np.exp(-((speed - 2400.0) / 200.0) ** 2)
    spike = int(np.argmin(abs(speed - 2000.0)))
    factor[spike], attracting = 5.195, np.arange(speed.size) != spike
    sweep = _synthetic_sweep(speed, factor, attracting)
    named = {p.kind: p for p in sweep.peaks}
    assert named["parametric"].speed_rpm == 2000.0  # what the readout showed before
    peaks = readout_peaks(sweep)
    assert peaks["main"].speed_rpm == 4700.0 and peaks["parametric"].speed_rpm == 2400.0
    assert peaks["parametric"].dynamic_factor == pytest.approx(2.2, abs=0.01)


def test_a_peak_name_does_not_flip_on_a_tie():
    """Issue 27: two peaks 0.002 apart took turns as the "parametric resonance" (2960 and 1464 rpm) as the upper
    speed moved by 100 rpm.  Two candidates whose dynamic factors swap by 0.002: the highest-first rule swaps the
    name, the readout's tie-break (within 1 %: the more prominent) keeps it."""
    from gearlib.explorers import readout_peaks
    from gearlib.study import find_resonance_peaks

    speed = np.linspace(1000.0, 6000.0, 101)
    main = 4.0 * np.exp(-((speed - 4800.0) / 250.0) ** 2)
    broad = 1.0 * np.exp(-((speed - 2960.0) / 250.0) ** 2)  # prominent: 1 above the valleys on both sides
    narrow = 0.2 * np.exp(-((speed - 1464.0) / 60.0) ** 2)  # 0.2 above a shelf that starts higher at 1000 rpm
    shelf = 1.0 + 0.7 * (speed < 2000.0) + 0.4 * np.exp(-(speed - 1000.0) / 100.0)
    factor = shelf + main + narrow
    at_narrow, at_broad = np.argmin(abs(speed - 1464.0)), np.argmin(abs(speed - 2960.0))
    names = []
    for offset in (-0.002, 0.002):  # the broad peak 0.002 below the narrow one, then 0.002 above it
        curve = factor + broad * (factor[at_narrow] + offset - factor[at_broad]) / broad[at_broad]
        old = next(p.speed_rpm for p in find_resonance_peaks(speed, curve) if p.kind == "parametric")
        new = readout_peaks(_synthetic_sweep(speed, curve, np.ones(speed.size, bool)))["parametric"].speed_rpm
        names.append((old, new))
    (old_1, new_1), (old_2, new_2) = names
    assert old_1 != old_2  # the rule by height alone flips
    assert new_1 == new_2 == 2950.0  # the more prominent peak both times (the grid point nearest 2960 rpm)


def test_names_and_units_for_people():
    """Issue 27: dropdowns and legends say "mesh damping ratio 0.10", not ``mesh_damping_ratio = 0.1``; chapter 8's
    readout gives the relief in µin, the unit of its slider."""
    from gearlib import explorers

    study = explorers.study_explorer(points=12)
    labels = [label for label, _ in study.controls["parameter"].options]
    assert "mesh damping ratio" in labels and not any("_" in label for label in labels)
    assert explorers.option_values(study.controls["parameter"])[0] == "transmitted_load"
    legend = [t.get_text() for t in study.axes["sweep"].get_legend().get_texts()]
    assert "mesh damping ratio 0.10, swept up" in legend and not any("_" in t or " = " in t for t in legend)
    assert explorers.parameter_label("transmitted_load", 1000.0) == "load 1000 lbf"
    lubrication = explorers.lubrication_explorer()
    assert ("Benedict-Kelley", "benedict-kelley") in lubrication.controls["model"].options

    quiet = explorers.quiet_gears_explorer()
    quiet.controls["tip_relief"].value = 750.0
    assert "750 µin" in quiet.readout.value and "µm" not in quiet.readout.value


def test_sliders_fill_their_column_and_the_columns_share_the_width():
    """Issue 27: sliders of about 110 px (fixed 330 px, 145 px of it the description) moved the stiffness
    explorer's load from 386 to 1201 lbf in a 60 px drag.  Each slider fills its column; the columns grow with the
    page (at least 330 px each) and wrap below that."""
    from gearlib import explorers

    stiffness = explorers.stiffness_explorer()
    row = next(child for child in stiffness.widget.children if isinstance(child, type(stiffness.widget)) or child.__class__.__name__ == "HBox")
    columns = row.children
    assert len(columns) == 2 and all(c.layout.flex == "1 1 0" and c.layout.min_width == explorers.COLUMN_MIN_WIDTH for c in columns)
    assert row.layout.flex_flow == "row wrap"
    assert all(control.layout.width == "100%" for control in stiffness.controls.values())


def test_the_stiffness_explorer_fits_a_900_px_window():
    """Issue 27: the stiffness explorer was 1060 px tall (its figure 6 in, 600 px).  Its figure is now at most
    460 px tall live (100 dpi), which with its five rows of controls beside the readout (each control 28 px and its
    margins, the readout's six rows), the status line and the save buttons stays within 900 px."""
    from gearlib import explorers

    stiffness = explorers.stiffness_explorer()
    figure_px = stiffness.figure.get_figheight() * stiffness.figure.dpi
    controls_px = 32 * max(5, 4 + 6 * 22 / 32)  # the taller column: 5 sliders, or 4 and the readout's 6 rows
    assert figure_px <= 460 and figure_px + controls_px + 28 + 36 + 30 <= 900  # status line, buttons, style widget
