"""gearlib.quiet: the quiet-gears chapter's studies (beyond the report), and its explorer.

Sources: Harris (1958, the report's reference 6) for the claim that a tip
relief of about the teeth's deflection at a load makes the loaded static
transmission error nearly constant at that load (the "Harris map"); Liou,
Lin, Oswald and Townsend (NASA TM-105606, 1992) for varying the contact
ratio by the addendum.  The other values here are invariants of the model,
not published numbers.
"""

import warnings

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from gearlib import quiet  # noqa: E402
from gearlib.case import load_case  # noqa: E402
from gearlib.geometry import GearInputError  # noqa: E402
from gearlib.mesh import pairs_per_cycle  # noqa: E402

MICRO = 0.0254e-6  # m per µin
LBF = 4.4482216152605
SPEEDS = np.linspace(4000, 14000, 14)


@pytest.fixture(scope="module")
def rig():
    return load_case("nasa-gear-noise-rig")


@pytest.fixture(scope="module")
def baseline():
    return load_case("nasa-baseline")


def test_a_relief_of_about_the_deflection_lowers_the_peak_to_peak_transmission_error(rig):
    """Harris (1958): a relief of about the tooth-pair deflection at the design load lowers the p-p static TE there."""
    plain = rig.mesh_cycle() if rig.pinion_modification is None else quiet.relieved(rig, quiet.NO_RELIEF).mesh_cycle()
    deflection = float(plain.transmission_error.mean())
    table = quiet.harris_map(rig, [quiet.NO_RELIEF, quiet.TipRelief(deflection)], [rig.transmitted_load])
    none, relieved = table.te_peak_to_peak_m
    assert relieved < 0.5 * none


def test_harris_map_is_tidy_and_its_minimum_moves_with_the_relief(rig):
    loads = np.linspace(50, 800, 16) * LBF
    reliefs = [quiet.NO_RELIEF, quiet.TipRelief(500 * MICRO), quiet.TipRelief(1000 * MICRO)]
    table = quiet.harris_map(rig, reliefs, loads)
    assert len(table) == len(reliefs) * loads.size
    assert set(table.relief) == {r.label() for r in reliefs}
    assert (table.te_peak_to_peak_m >= 0).all() and table.fewest_pairs_loaded.min() >= 1
    none = table[table.relief == "no relief"]
    assert np.all(np.diff(none.te_peak_to_peak_m) > 0)  # unrelieved: the error grows with the load
    at_min = [float(rows.transmitted_load_N.iloc[int(np.argmin(rows.te_peak_to_peak_m))]) for _, rows in table.groupby("relief", sort=False)]
    assert at_min[0] == loads[0] and at_min[1] < at_min[2]  # a deeper relief has its minimum at a heavier load


def test_tip_relief_start_and_length_are_exclusive_and_checked(rig):
    with pytest.raises(ValueError, match="not both"):
        quiet.TipRelief(1e-5, length=1e-3, start_roll_angle=0.4)
    with pytest.raises(GearInputError, match="active profile"):
        quiet.TipRelief(1e-5, start_roll_angle=np.radians(5.0)).modification(rig.pair)
    assert quiet.NO_RELIEF.modification(rig.pair) is None
    assert quiet.TipRelief(1000 * MICRO, start_roll_angle=np.radians(24.5)).label() == "1000 µin linear from 24.5° roll"


def test_the_rig_preset_relief_is_the_same_as_its_tip_relief(rig):
    """The preset's relief (0.0010 in linear from 24.5 deg on both gears) as a TipRelief gives the preset's own cycle."""
    relief = quiet.TipRelief(1000 * MICRO, start_roll_angle=np.radians(24.5))
    ours = quiet.relieved(rig, relief).mesh_cycle()
    np.testing.assert_allclose(ours.transmission_error, rig.mesh_cycle().transmission_error, rtol=1e-12)


def test_relief_study_names_the_branch_of_every_peak(rig):
    table, sweeps = quiet.relief_study(rig, [quiet.NO_RELIEF, quiet.TipRelief(750 * MICRO)], SPEEDS, speed_range=(5000, 13000))
    assert list(table.index) == list(sweeps) == ["no relief", "750 µin linear"]
    for label, row in table.iterrows():
        assert row.envelope_branch in ("up", "down", "both")
        assert 5000 <= row.envelope_rpm <= 13000
        assert row.envelope >= max(row.up, row.down) - 1e-12 or row.envelope == pytest.approx(max(row.up, row.down))
        assert sweeps[label].direction == "both"


def test_peak_in_range_refuses_a_range_without_speeds(rig):
    _, sweeps = quiet.relief_study(rig, [quiet.NO_RELIEF], SPEEDS[:3])
    with pytest.raises(ValueError, match="speed_range"):
        quiet.peak_in_range(sweeps["no relief"], (20000, 30000))


def test_best_relief_is_the_minimum_of_its_grid(rig):
    amounts = np.array([0, 500, 1000]) * MICRO
    best = quiet.best_relief(rig, amounts, SPEEDS, speed_range=(5000, 13000))
    assert len(best.scores) == amounts.size == len(best.sweeps)
    assert best.score == best.scores.score.min()
    assert best.amount in amounts and best.amount > 0  # some relief beats none at the design load
    assert best.branch in ("up", "down", "both") and best.speed_range == (5000.0, 13000.0)


@pytest.mark.parametrize("asked", [1.4, 1.7, 2.0, 2.4])
def test_contact_ratio_variant_hits_the_asked_ratio(baseline, asked):
    """Liou, Lin, Oswald and Townsend (NASA TM-105606) vary the contact ratio by the addendum; so does gearlib."""
    variant = quiet.contact_ratio_variant(baseline, asked)
    assert variant.pair.contact_ratio == pytest.approx(asked, abs=1e-6)
    assert variant.pair.center_distance == baseline.pair.center_distance
    assert variant.pair.pinion.teeth == baseline.pair.pinion.teeth
    if asked > 2:
        assert pairs_per_cycle(variant.pair) == 3
        assert variant.mesh_cycle().load.shape[0] == 3


def test_contact_ratio_variant_refuses_an_unreachable_ratio(baseline):
    with pytest.raises(ValueError, match="contact_ratio"):
        quiet.contact_ratio_variant(baseline, 2.9)


def test_contact_ratio_study_three_pairs_share_the_load(baseline):
    table, cycles, sweeps = quiet.contact_ratio_study(baseline, (1.5, 2.4), SPEEDS)
    high = table.loc["CR 2.4"]
    assert high.pair_rows == 3 and high.most_pairs_loaded == 3 and high.fewest_pairs_loaded == 2
    np.testing.assert_allclose(cycles["CR 2.4"].load.sum(axis=0), baseline.transmitted_load, rtol=1e-9)
    assert table.loc["CR 1.5"].fewest_pairs_loaded == 1 and table.loc["CR 1.5"].largest_share == pytest.approx(1.0)
    assert set(sweeps) == {"CR 1.5", "CR 2.4"}


def test_relief_load_effect_rows(rig):
    loads = np.array([200.0, 386.0]) * LBF
    table = quiet.relief_load_effect(rig, [quiet.NO_RELIEF, quiet.TipRelief(1000 * MICRO)], loads, SPEEDS)
    assert len(table) == 4 and set(table.relief) == {"no relief", "1000 µin linear"}
    assert (table.envelope >= 1.0).all()


# --- the explorer ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def explorer():
    from gearlib.explorers import quiet_gears_explorer

    return quiet_gears_explorer()


def test_explorer_starts_at_the_rig_relief_and_draws_both_panels(explorer):
    assert explorer.controls["tip_relief"].value == 1000 and explorer.controls["start"].value == 24.5
    assert explorer.result is not None and not explorer.message
    te = explorer.axes["transmission_error"].get_lines()
    assert len(te) == 2  # with and without the relief
    relieved, plain = (np.ptp(line.get_ydata()) for line in (te[1], te[0]))
    assert relieved < plain
    assert any(line.get_label() == "pair a" for line in explorer.axes["dynamic_load"].get_lines())
    assert "dynamic factor" in explorer.readout.value


def test_explorer_refuses_a_start_below_the_active_profile(explorer):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        explorer.controls["start"].value = explorer.controls["start"].min
    assert explorer.result is None and "active profile" in explorer.message
    assert "No valid gear pair" in explorer.readout.value
    explorer.controls["start"].value = 24.5
    assert explorer.result is not None


def test_explorer_without_relief_draws_one_static_curve(explorer):
    explorer.controls["tip_relief"].value = 0.0
    try:
        shown = [line for line in explorer.axes["transmission_error"].get_lines() if line.get_visible()]
        assert len(shown) == 1  # the relieved curve is kept hidden (the explorer draws in place)
    finally:
        explorer.controls["tip_relief"].value = 1000.0
