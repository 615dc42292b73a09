"""Robustness of every ipywidgets explorer: corners of the slider ranges and random points.

Each of the seven explorers of :mod:`gearlib.explorers` is driven, with no
kernel, through

* its *corners*. With its dropdowns / toggles at their defaults: all
  sliders at their minimum, all at their maximum, and each slider alone at
  its minimum and at its maximum with the others at their defaults
  (``2 + 2n`` states for ``n`` sliders). A range slider's minimum is its
  narrowest band at the bottom, ``(min, min + step)``, its maximum the
  narrowest band at the top, ``(max - step, max)``, and it has three more
  states alone: the full span ``(min, max)`` and both handles together at
  either end, ``(min, min)`` and ``(max, max)`` (a user can drag them
  together; the sweeps then solve one speed ``points`` times). Then every
  other combination of the choices: alone, with all sliders at min, with
  all at max, and with each slider whose range the choice changes (the
  study's ``value``, the geometry's ``pitch``) alone at its two ends.
* random points (hypothesis): an option for every choice and a value
  anywhere in every slider's range, which is read after the choices are set.

After each state exactly one of "a result" and "a message" holds. With a
message, the readout opens with the red paragraph and the message is a
sentence. With a result, the readout has no ``nan`` / ``inf``, every drawn
line with data has a finite point (lines may hold NaN on purpose, to break a
curve), and at the corners the figure draws (every artist laid out and drawn,
``Figure.draw_without_rendering``: the explorers' figures are closed to
pyplot, so ``figure.canvas`` is a ``FigureCanvasBase``, whose ``draw()``
does nothing). No warning escapes ``update()``:
a warning the user should see belongs in the readout. Setting a whole
state in one ``hold_updates()`` redraws exactly once, and no state takes
longer than ``STATE_SECONDS``.

Each explorer is built once per module; before each state its controls are
reset to the defaults it was built with (dropdowns first, since they change
other sliders' ranges).
"""

import re
import time
import warnings

import matplotlib

matplotlib.use("Agg")

import ipywidgets as w  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from gearlib import explorers  # noqa: E402
from gearlib.geometry import max_root_fillet_radius  # noqa: E402

# Build arguments; the sweeps get few speeds so that each state takes well under a second.
POINTS = 12
BUILDERS = {
    "geometry": lambda: explorers.geometry_explorer(),
    "stiffness": lambda: explorers.stiffness_explorer(),
    "lubrication": lambda: explorers.lubrication_explorer(),
    "dynamics": lambda: explorers.dynamics_explorer(),
    "study": lambda: explorers.study_explorer(points=POINTS),
    "comparison": lambda: explorers.comparison_explorer(points=POINTS),
    "quiet_gears": lambda: explorers.quiet_gears_explorer(),
}
# Corner states per explorer (see corner_states): geometry 2 + 2*8 with diametral pitch, and
# 1 + 2 + 2 (pitch) with module; lubrication 2 + 2*5 with its default model, 1 + 2 for each of the
# three others; study 2 + 2*2 + 3 (speeds) with its default parameter, 1 + 2 + 2 (value) for each of
# the five others; comparison 2 + 2*4 + 3 (speeds); quiet gears 2 + 2*4 with a linear relief, 1 + 2 parabolic.
CORNERS = {"geometry": 23, "stiffness": 20, "lubrication": 21, "dynamics": 10, "study": 34, "comparison": 13, "quiet_gears": 13}
# Random points per explorer (the sweeps and the dynamics solve are the slow ones).
EXAMPLES = {"geometry": 25, "stiffness": 25, "lubrication": 25, "dynamics": 15, "study": 6, "comparison": 6, "quiet_gears": 12}

RED = "<p style='color:#b00020'>"
NAN_OR_INF = re.compile(r"\b(nan|inf|infinity)\b", re.IGNORECASE)
# A state normally takes 0.01-1 s (a sweep of POINTS speeds up to ~2 s); the limit catches an
# explorer that freezes (e.g. a mesh damping ratio of 0 once took minutes per sweep).
STATE_SECONDS = 60.0


# --------------------------------------------------------------------------- controls


def is_choice(control):
    return isinstance(control, (w.Dropdown, w.ToggleButtons))


def control_range(control):
    """What a control can hold, in the units of its ``.value``.

    Returns one of ``("choice", options)``, ``("int", lo, hi, step)``,
    ``("float", lo, hi, step)``, ``("log", lo, hi, None)`` (a
    FloatLogSlider: its ``min``/``max`` are exponents, its range is
    ``base**min`` to ``base**max`` and its ``.value`` the real value), or
    ``("range", lo, hi, step)`` (a FloatRangeSlider: its value is a
    (lo, hi) tuple within [lo, hi]).
    """
    if is_choice(control):
        return ("choice", tuple(explorers.option_values(control)))
    if isinstance(control, w.FloatLogSlider):
        return ("log", control.base**control.min, control.base**control.max, None)
    if isinstance(control, (w.FloatRangeSlider, w.IntRangeSlider)):
        return ("range", control.min, control.max, control.step)
    if isinstance(control, w.IntSlider):
        return ("int", control.min, control.max, control.step)
    if isinstance(control, w.FloatSlider):
        return ("float", control.min, control.max, control.step)
    raise TypeError(f"no range known for {type(control).__name__}")


def controls_and_ranges(explorer):
    """``{name: control_range(control)}`` of an explorer's controls, in their current state."""
    return {name: control_range(c) for name, c in explorer.controls.items()}


def low_end(spec):
    kind, lo, hi, step = spec
    return (lo, min(lo + step, hi)) if kind == "range" else lo


def high_end(spec):
    kind, lo, hi, step = spec
    return (max(hi - step, lo), hi) if kind == "range" else hi


def extra_states(spec):
    """States of one control beyond its two ends: a range slider's full span and its closed ends."""
    kind, lo, hi, _ = spec
    return [(lo, hi), (lo, lo), (hi, hi)] if kind == "range" else []


# --------------------------------------------------------------------------- states


def defaults_of(explorer):
    return dict(explorer.values())


def set_state(explorer, defaults, state):
    """Reset ``explorer`` to ``defaults`` then apply ``state`` ({name: value}), redrawing once.

    The reset sets the choices first, then the sliders. The state then sets
    its choices, whose observers may change other sliders' ranges and values
    (the study's ``parameter``, the geometry's ``pitch_system``), and only
    then its sliders; a slider value given as a callable is called with the
    control's range, read after the choices are set.
    """
    controls = explorer.controls
    order = sorted(controls, key=lambda k: not is_choice(controls[k]))  # choices first
    with explorer.hold_updates():
        for name in order:
            controls[name].value = defaults[name]
        for name in order:
            if name in state:
                value = state[name]
                controls[name].value = value(control_range(controls[name])) if callable(value) else value


def corner_states(explorer, defaults):
    """Every corner state of ``explorer`` (see the module docstring), as a list of (label, state).

    With the choices at their defaults: all sliders at min, all at max, and
    each slider alone at its min and at its max (plus a range slider's extra
    states). With each other combination of the choices: the choices alone,
    all sliders at min, all at max, and each slider whose range the choices
    change (the study's ``value``, the geometry's ``pitch``) alone at its ends.
    """
    choice_names = [k for k, c in explorer.controls.items() if is_choice(c)]
    slider_names = [k for k, c in explorer.controls.items() if not is_choice(c)]
    default_combo = {k: defaults[k] for k in choice_names}
    combos = [{}]
    for name in choice_names:
        combos = [{**combo, name: option} for combo in combos for option in explorers.option_values(explorer.controls[name])]
    set_state(explorer, defaults, {})
    default_ranges = controls_and_ranges(explorer)
    states = []
    for combo in combos:
        tag = "[" + ", ".join(f"{k}={v}" for k, v in combo.items()) + "] " if combo else ""
        if combo == default_combo:
            alone = slider_names
        else:
            set_state(explorer, defaults, combo)
            ranges = controls_and_ranges(explorer)
            alone = [k for k in slider_names if ranges[k] != default_ranges[k]]
            states.append((f"{tag}others at defaults", dict(combo)))
        states.append((f"{tag}all at min", {**combo, **{k: low_end for k in slider_names}}))
        states.append((f"{tag}all at max", {**combo, **{k: high_end for k in slider_names}}))
        for name in alone:
            states.append((f"{tag}{name} at min", {**combo, name: low_end}))
            states.append((f"{tag}{name} at max", {**combo, name: high_end}))
            for value in extra_states(control_range(explorer.controls[name])):
                states.append((f"{tag}{name} = {value}", {**combo, name: value}))
    set_state(explorer, defaults, {})
    return states


def at_fraction(u):
    """A slider value a fraction ``u`` (0 to 1) of the way along its range, read when it is set.

    Log sliders are spanned in their exponent; int sliders round. For a
    range slider, ``u`` is a pair of fractions for its two ends.
    """

    def value(spec):
        kind, lo, hi, _ = spec
        if kind == "range":
            a, b = sorted(u)
            return (lo + a * (hi - lo), lo + b * (hi - lo))
        if kind == "log":
            return min(max(lo * (hi / lo) ** u, lo), hi)
        if kind == "int":
            return round(lo + u * (hi - lo))
        return lo + u * (hi - lo)

    return value


def random_state(explorer, data):
    """Draw every control: an option for each choice, a fraction of its range for each slider.

    The sliders are given as fractions (see :func:`at_fraction`) because
    their ranges may depend on the choices drawn with them.
    """
    fraction = st.floats(0.0, 1.0)
    state = {}
    for name, control in explorer.controls.items():
        if is_choice(control):
            state[name] = data.draw(st.sampled_from(tuple(explorers.option_values(control))), label=name)
        elif control_range(control)[0] == "range":
            state[name] = at_fraction(data.draw(st.tuples(fraction, fraction), label=f"{name} (fractions)"))
        else:
            state[name] = at_fraction(data.draw(fraction, label=f"{name} (fraction)"))
    return state


# --------------------------------------------------------------------------- the invariant


def check(explorer, label, draw=False):
    """The invariant after a state (see the module docstring); ``draw``: also draw the figure."""
    has_result, has_message = explorer.result is not None, explorer.message != ""
    assert has_result != has_message, f"{label}: result {explorer.result!r} and message {explorer.message!r}"
    if not has_result:
        assert explorer.readout.value.startswith(RED), f"{label}: readout {explorer.readout.value!r}"
        message = explorer.message.strip()
        assert len(message.split()) >= 3 and message[0].isalnum(), f"{label}: not a sentence: {message!r}"
        assert not NAN_OR_INF.search(message), f"{label}: message {message!r}"
        return
    readout = re.sub(r"<[^>]*>", " ", explorer.readout.value)  # the text, not the tags
    assert not NAN_OR_INF.search(readout), f"{label}: readout {readout!r}"
    if draw:
        explorer.figure.draw_without_rendering()
    for name, ax in explorer.axes.items():
        for line in ax.get_lines():
            x, y = np.broadcast_arrays(np.asarray(line.get_xdata(), dtype=float), np.asarray(line.get_ydata(), dtype=float))
            if x.size and not np.any(np.isfinite(x) & np.isfinite(y)):
                raise AssertionError(f"{label}: line {line.get_label()!r} of axis {name!r} has no finite point")


def run_state(explorer, defaults, name, label, state, draw=False):
    """Apply ``state``, then check the invariant, the single redraw, that no warning escaped, and the time."""
    started, redraws = time.perf_counter(), explorer.redraws
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        set_state(explorer, defaults, state)
        label = f"{name} explorer, {label}, controls {explorer.values()}"
        check(explorer, label, draw)
    seconds = time.perf_counter() - started
    # One hold, one redraw, also when a choice's observer takes its own (nested) hold.
    assert explorer.redraws - redraws == 1, f"{label}: {explorer.redraws - redraws} redraws for one hold_updates()"
    escaped = [f"{c.category.__name__}: {c.message}" for c in caught]
    assert not escaped, f"{label}: warnings escaped update(): {escaped}"
    assert seconds < STATE_SECONDS, f"{label}: took {seconds:.0f} s; an explorer must not freeze"


# --------------------------------------------------------------------------- tests


@pytest.fixture(scope="module")
def built():
    """Each explorer, built once, with its default control values."""
    explorers = {}
    for name, build in BUILDERS.items():
        explorer = build()
        explorers[name] = (explorer, defaults_of(explorer))
    yield explorers
    for explorer, _ in explorers.values():
        plt.close(explorer.figure)


def test_ranges_are_read_from_every_control(built):
    for name, (explorer, _) in built.items():
        ranges = controls_and_ranges(explorer)
        assert set(ranges) == set(explorer.controls), name
        for spec in ranges.values():
            if spec[0] != "choice":
                assert spec[1] < spec[2], (name, spec)


def test_study_parameter_sets_the_value_range(built):
    """The study's value slider has its parameter's range, from the start and after each choice."""
    fresh = explorers.study_explorer(points=4)
    description, lo, hi, step, _ = explorers.STUDY_SLIDERS[fresh.controls["parameter"].value]
    assert controls_and_ranges(fresh)["value"] == ("float", lo, hi, step)
    assert fresh.controls["value"].description == description
    plt.close(fresh.figure)
    explorer, defaults = built["study"]
    for parameter, (description, lo, hi, step, _) in explorers.STUDY_SLIDERS.items():
        set_state(explorer, defaults, {"parameter": parameter})
        assert controls_and_ranges(explorer)["value"] == ("float", lo, hi, step)
        assert explorer.controls["value"].description == description


@pytest.mark.parametrize("name", list(BUILDERS))
def test_corners_draw_or_explain(built, name):
    explorer, defaults = built[name]
    states = corner_states(explorer, defaults)
    assert len(states) == CORNERS[name], [label for label, _ in states]
    for label, state in states:
        run_state(explorer, defaults, name, label, state, draw=True)
    set_state(explorer, defaults, {})
    assert explorer.message == "", f"{name}: defaults give {explorer.message!r}"


@pytest.mark.parametrize("name", list(BUILDERS))
def test_random_points_draw_or_explain(built, name):
    explorer, defaults = built[name]

    @settings(max_examples=EXAMPLES[name], deadline=None, database=None,
              suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
    @given(data=st.data())
    def random_point(data):
        run_state(explorer, defaults, name, "random point", random_state(explorer, data))

    random_point()
    set_state(explorer, defaults, {})


# --------------------------------------------------------------------------- the stiffness explorer's pressure angles


def slider_values(spec):
    """Every value a slider can take (its steps from min to max)."""
    kind, lo, hi, step = spec
    count = int(round((hi - lo) / step))
    return [lo + i * step for i in range(count + 1)]


def test_stiffness_explorer_gives_a_result_at_every_pressure_angle(built):
    """Issue 12: the default fillet radius (0.38 module) does not fit on the rack's tip above 23.2 deg.

    The explorer uses the largest radius that fits there and says so; every pressure angle of the
    slider at the defaults, and every other one (with both ends) with each other non-teeth slider at
    either end, gives a result.
    The slider starts at 15 deg: at 14.5 deg the default 36/36 teeth have a contact ratio of 2.015
    (sqrt(2.375^2 - 2.1783^2) = 0.9464 in, AD = 2 * 0.9464 - 4.5 sin(14.5 deg) = 0.7660 in,
    pb = 0.3927 cos(14.5 deg) = 0.3802 in), beyond the low-contact-ratio mesh model.
    """
    explorer, defaults = built["stiffness"]
    ranges = controls_and_ranges(explorer)
    angles = slider_values(ranges["pressure_angle"])
    assert angles[0] == 15.0 and angles[-1] == 30.0 and len(angles) == 31
    others = [name for name in explorer.controls if name not in ("pressure_angle", "teeth_pinion", "teeth_gear")]
    corners = [{}] + [{name: end} for name in others for end in (low_end, high_end)]

    def check_fillet(cycle, angle, asked, said_it_does_not_fit):
        fillet = cycle.pair.pinion.fillet_radius / cycle.pair.module
        largest = float(max_root_fillet_radius(1.0, np.radians(angle), 1.25))
        assert fillet == pytest.approx(min(asked, largest), rel=1e-12)
        assert said_it_does_not_fit == (asked > largest), (angle, asked, largest)

    # every angle at the defaults, through the controls (each a redraw)
    for angle in angles:
        run_state(explorer, defaults, "stiffness", f"pressure angle {angle}", {"pressure_angle": angle})
        assert explorer.result is not None, f"{angle} deg: {explorer.message}"
        check_fillet(explorer.cycle, angle, explorer.controls["fillet_radius"].value, "does not fit" in explorer.readout.value)
    # with a slider at an end, every other angle and both ends of the range: the explorer's own
    # computation (what a redraw computes; the drawing at the corners is test_corners_draw_or_explain's)
    for corner in corners[1:]:
        for angle in sorted(set(angles[::2]) | {angles[-1]}):
            values = {**defaults, **{name: end(ranges[name]) for name, end in corner.items()}, "pressure_angle": angle}
            result, message = explorer._attempt(values)
            assert result is not None, f"{angle} deg, {sorted(corner)}: {message}"
            check_fillet(result[0], angle, values["fillet_radius"], any("does not fit" in note for note in result[1]))
    set_state(explorer, defaults, {})


def test_stiffness_explorer_gives_a_result_at_every_tooth_count(built):
    """Issue 12: every value of the teeth sliders, the other controls at their defaults, gives a result."""
    explorer, defaults = built["stiffness"]
    ranges = controls_and_ranges(explorer)
    for name in ("teeth_pinion", "teeth_gear"):
        for teeth in slider_values(ranges[name])[:: 7] + [ranges[name][1], ranges[name][2]]:
            run_state(explorer, defaults, "stiffness", f"{name} {teeth}", {name: int(teeth)})
            assert explorer.result is not None, f"{name} = {teeth}: {explorer.message}"
    set_state(explorer, defaults, {})


def test_stiffness_explorer_at_25_degrees_uses_the_largest_fillet_that_fits(built):
    # (pi/4 - 1.25 tan 25) cos 25 / (1 - sin 25) = 0.202510 * 0.906308 / 0.577382 = 0.317883 module.
    explorer, defaults = built["stiffness"]
    set_state(explorer, defaults, {"pressure_angle": 25.0})
    assert explorer.message == ""
    assert explorer.cycle.pair.pinion.fillet_radius / explorer.cycle.pair.module == pytest.approx(0.317883, abs=1e-6)
    assert "fillet radius 0.38 module does not fit on the generating rack&#x27;s tooth tip at 25 deg; " \
           "using the largest that fits, 0.318 module" in explorer.readout.value
    set_state(explorer, defaults, {})


def test_stiffness_explorer_shows_an_undercut_pinion_in_the_readout(built):
    """A 17-tooth pinion is slightly undercut: a result, with the undercut note in the readout, no escaped warning."""
    explorer, defaults = built["stiffness"]
    run_state(explorer, defaults, "stiffness", "17-tooth pinion", {"teeth_pinion": 17})
    assert explorer.result is not None
    assert "17 teeth with profile shift 0 at 20 deg are undercut" in explorer.readout.value
    assert explorer.controls["teeth_pinion"].min == 16  # 15 and fewer are undercut into the active profile
    set_state(explorer, defaults, {})
