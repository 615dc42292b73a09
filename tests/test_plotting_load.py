"""Figure III.7 in the report's form (issue 15): maximum dynamic load against transmitted load, one curve per speed.

Self-regression of the figure against the sweeps it draws: the plotted points are the maxima of the
sweeps' mesh loads (§III.3.2, "the maximum dynamic load on the system as a function of the
transmitted loads for different speeds"), on each branch.  Its smallest text is checked with the
other figures' (tests/test_plotting.py).
"""

import warnings

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import gearlib.figures as gf  # noqa: E402
from gearlib.case import load_case  # noqa: E402
from gearlib.study import highest_load_positions, load_effect, parameter_study  # noqa: E402

LBF = 4.4482216152605


@pytest.fixture(scope="module")
def loads():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return parameter_study(load_case("nasa-baseline"), "transmitted_load", np.array([500, 1000, 4000]) * LBF, np.linspace(3000, 8000, 21))


def test_plotted_points_are_the_sweep_maxima(loads):
    speeds = (3000, 5500, 7000)
    figure = gf.figure_load_effect(loads, speeds)
    try:
        lines = {line.get_label(): line for line in figure.axes[0].get_lines()}
        checked_down = 0
        for rpm in speeds:
            k = int(np.argmin(np.abs(next(iter(loads.values())).speed_rpm - rpm)))
            grid_rpm = next(iter(loads.values())).speed_rpm[k]
            up = np.array([s.up.dynamic_load[k].max() for s in loads.values()]) / LBF
            down = np.array([s.down.dynamic_load[k].max() for s in loads.values()]) / LBF
            differ = any(s.coexistence[k] for s in loads.values())
            name = f"{grid_rpm:.0f} rpm" + (", swept up" if differ else "")
            np.testing.assert_allclose(lines[name].get_xdata(), np.array(list(loads)) / LBF)
            np.testing.assert_allclose(lines[name].get_ydata(), up, rtol=1e-12)
            if differ:
                np.testing.assert_allclose(lines[f"{grid_rpm:.0f} rpm, swept down"].get_ydata(), down, rtol=1e-12)
                checked_down += 1
            else:
                assert f"{grid_rpm:.0f} rpm, swept down" not in lines
        assert checked_down >= 1  # 5500 rpm lies in the band of two solutions of nasa-baseline
    finally:
        plt.close(figure)


def test_load_effect_table_is_the_dynamic_factor_times_the_load(loads):
    table = load_effect(loads, [6000])
    for (_, row), (load, sweep) in zip(table.iterrows(), loads.items()):
        k = int(np.argmin(np.abs(sweep.speed_rpm - 6000)))
        assert row.envelope_N == pytest.approx(sweep.dynamic_factor[k] * load, rel=1e-12)
        assert row.envelope_N == pytest.approx(max(row.up_N, row.down_N), rel=1e-12) or not (sweep.up.stable[k] and sweep.down.stable[k])


def test_highest_load_positions_number_the_mesh_cycle(loads):
    sweep = loads[1000 * LBF]
    where = highest_load_positions(sweep, [3000, 8000])
    n = sweep.dynamic_load.shape[1]
    assert (where.positions == n).all() and n == 121  # the report's 121 positions per mesh cycle (§III.3.1)
    for (_, row), rpm in zip(where.iterrows(), (3000, 8000)):
        k = int(np.argmin(np.abs(sweep.speed_rpm - rpm)))
        assert row.position == int(np.argmax(sweep.dynamic_load[k])) + 1 and 1 <= row.position <= n


def test_contour_marks_the_double_contact_zone(loads):
    case = load_case("nasa-baseline")
    figure = gf.figure_response_contour(loads[1000 * LBF], case.pair)
    try:
        marks = [t.get_text() for t in figure.axes[0].texts]
        assert {"A", "B", "C"} <= set(marks)
    finally:
        plt.close(figure)
