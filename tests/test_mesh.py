"""Tests of gearlib.mesh (report §II.4): mesh stiffness, load sharing, transmission error."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gearlib.case import preset_pair
from gearlib.geometry import INCH, GearInputError, GearPair, SpurGear
from gearlib.mesh import mesh_cycle, solve_load_sharing, tip_relief
from gearlib.stiffness import iso_pair_stiffness

LBF = 4.4482216152605
LBF_PER_IN = LBF / INCH
LOAD = 1000 * LBF


@pytest.fixture(scope="module")
def report_cycle():
    return mesh_cycle(preset_pair(), LOAD)


def test_mean_mesh_stiffness_near_the_report(report_cycle):
    """Report §III.3 uses a mean tooth stiffness of 3.5355e6 lb/in for these gears.

    gearlib gives 2.765e6 lb/in, 22 % lower, and 6 % below ISO 6336-1's
    c_gamma_alpha (2.94e6 lb/in).  Tolerance 25 % against the report: its
    text does not give the foundation section, the fillet, or the load in
    the contact term (Figure II.9 is lost), and its printed bending sum
    (II.30) differs from the consistent one; each moves the result by
    10-20 %.  Against ISO the tolerance is 10 %.
    """
    mean = report_cycle.mean_mesh_stiffness / LBF_PER_IN
    assert mean == pytest.approx(3.5355e6, rel=0.25)
    _, iso_mesh = iso_pair_stiffness(report_cycle.pair, LOAD)
    assert report_cycle.mean_mesh_stiffness == pytest.approx(iso_mesh, rel=0.10)


def test_double_zone_stiffer_than_single(report_cycle):
    double = report_cycle.loaded.all(axis=0)
    k = report_cycle.mesh_stiffness
    assert double.any() and (~double).any()
    assert k[double].min() > 1.5 * k[~double].max()


def test_zones_follow_the_geometry(report_cycle):
    pair = report_cycle.pair
    pts = pair.line_of_action_points
    double = report_cycle.loaded.all(axis=0)
    s = report_cycle.position
    np.testing.assert_array_equal(double, s <= pts["B"] + 1e-12)


def test_symmetric_pair_gives_mirror_symmetric_curves(report_cycle):
    k = report_cycle.path_stiffness
    np.testing.assert_allclose(k, k[::-1], rtol=1e-9)
    for name, value in report_cycle.path_components.items():
        np.testing.assert_allclose(value, value[::-1], rtol=1e-9, err_msg=name)


def test_no_errors_reduces_to_II_55(report_cycle):
    c = report_cycle
    both = c.loaded.all(axis=0)
    qa = 1 / c.pair_stiffness[0]
    qb = 1 / np.where(both, c.pair_stiffness[1], 1.0)  # placeholder where b is out of mesh
    # Eq. II.55: Wa = Qb W / (Qa + Qb) in double contact, W alone in single contact.
    expected = np.where(both, qb / (qa + qb), 1.0)
    np.testing.assert_allclose(c.load_share[0], expected, rtol=1e-12)


def test_equal_transmission_error_on_loaded_pairs():
    pair = preset_pair()
    relief = tip_relief(pair, 300e-6 * INCH)
    c = mesh_cycle(pair, LOAD, profile_error=relief, spacing_error=100e-6 * INCH)
    both = c.loaded.all(axis=0)
    ea = np.interp(c.position, c.path_position, relief)
    eb = np.interp(np.minimum(c.position + pair.base_pitch, c.path_position[-1]), c.path_position, relief) + 100e-6 * INCH
    te_a = c.load[0] / c.pair_stiffness[0] + ea
    te_b = c.load[1] / np.where(both, c.pair_stiffness[1], 1.0) + eb
    np.testing.assert_allclose(te_a[both], te_b[both], rtol=1e-10)
    np.testing.assert_allclose(c.transmission_error[both], te_a[both], rtol=1e-10)


def test_large_tip_relief_leaves_a_single_pair():
    pair = preset_pair()
    c = mesh_cycle(pair, LOAD, profile_error=tip_relief(pair, 0.004 * INCH))
    # At A the entering pair's gear tip is relieved by far more than the deflection: it carries nothing.
    assert c.load_share[0][0] == 0.0 and c.load_share[1][0] == 1.0
    assert c.mesh_stiffness[0] == pytest.approx(c.pair_stiffness[1][0])


@settings(max_examples=30, deadline=None)
@given(
    z1=st.integers(18, 60),
    z2=st.integers(18, 120),
    load=st.floats(10.0, 50_000.0),
    relief_um=st.floats(0.0, 40.0),
    spacing_um=st.floats(-20.0, 20.0),
)
def test_load_shares_sum_to_the_load(z1, z2, load, relief_um, spacing_um):
    pair = GearPair(SpurGear.from_diametral_pitch(z1, 8, name="pinion"), SpurGear.from_diametral_pitch(z2, 8))
    c = mesh_cycle(pair, load, positions=31, profile_error=tip_relief(pair, relief_um * 1e-6, positions=np.linspace(pair.start_of_contact, pair.end_of_contact, 31)), spacing_error=spacing_um * 1e-6)
    np.testing.assert_allclose(c.load.sum(axis=0), load, rtol=1e-12)
    assert np.all(c.load >= 0)
    assert np.all(c.mesh_stiffness > 0) and np.all(np.isfinite(c.transmission_error))


@settings(max_examples=15, deadline=None)
@given(width_in=st.floats(0.3, 3.0))
def test_stiffness_grows_nearly_in_proportion_to_face_width(width_in):
    def mean(width):
        gear = SpurGear.from_diametral_pitch(36, 8, face_width_in=width)
        return mesh_cycle(GearPair(gear, gear), LOAD, positions=21).mean_mesh_stiffness

    ratio = mean(2 * width_in) / mean(width_in)
    # All terms scale with 1/F except the contact term (F^0.8), and the wide/narrow
    # rule (F/h > 5, Eq. II.24) may switch between the two widths: between 1.7 and 2.3.
    assert 1.7 < ratio < 2.3


def test_shared_contact_load_is_close_to_transmitted(report_cycle):
    shared = mesh_cycle(report_cycle.pair, LOAD, contact_load="shared")
    # W^0.1: halving the load on a pair raises its contact compliance by 2^0.1 = 7 %.
    assert shared.mean_mesh_stiffness == pytest.approx(report_cycle.mean_mesh_stiffness, rel=0.05)
    assert shared.mean_mesh_stiffness < report_cycle.mean_mesh_stiffness


def test_frame_and_dict(report_cycle):
    frame = report_cycle.to_frame()
    assert len(frame) == 121
    assert {"roll_angle_deg", "mesh_stiffness_N_per_m", "load_share_a", "static_transmission_error_m"} <= set(frame)
    d = report_cycle.to_dict()
    assert len(d["roll_angle_deg"]) == len(d["single_pair_stiffness_N_per_m"]) == 121


def test_solve_load_sharing_clamps_negative_shares():
    # Qa = Qb = 1, W = 1, pair a 3 units shorter (error 3): Wa = (1 + 0 - 3) / 2 < 0 -> 0.
    wa, wb, te = solve_load_sharing(1.0, 1.0, True, 1.0, error_a=3.0, error_b=0.0)
    assert wa == 0.0 and wb == 1.0 and te == pytest.approx(1.0)


def test_bad_inputs():
    pair = preset_pair()
    with pytest.raises(ValueError, match="transmitted_load must be > 0"):
        mesh_cycle(pair, -5.0)
    with pytest.raises(ValueError, match="profile_error must be a scalar or an array of 121"):
        mesh_cycle(pair, LOAD, profile_error=np.zeros(50))
    with pytest.raises(ValueError, match="spacing_error"):
        mesh_cycle(pair, LOAD, spacing_error=np.zeros(3))
    with pytest.raises(ValueError, match="segments must be a whole number >= 1; got 0"):
        mesh_cycle(pair, LOAD, segments=0)
    with pytest.raises(ValueError, match="positions"):
        mesh_cycle(pair, LOAD, positions=2)
    # A high contact ratio pair (fine pitch, long addendum): clear error until supported.
    fine = SpurGear.from_diametral_pitch(80, 20, addendum_coefficient=1.3, dedendum_coefficient=1.6)
    hcr = GearPair(fine, fine)
    assert hcr.contact_ratio >= 2
    with pytest.raises(GearInputError, match="outside \\[1, 2\\)"):
        mesh_cycle(hcr, LOAD)


def test_stiffness_scale_multiplies_every_pair_stiffness(report_cycle):
    """stiffness_scale (what a case's [mesh] stiffness sets): one factor on the model's pair stiffnesses."""
    scaled = mesh_cycle(preset_pair(), LOAD, stiffness_scale=1.25)
    assert report_cycle.stiffness_scale == 1.0
    assert report_cycle.computed_mean_mesh_stiffness == report_cycle.mean_mesh_stiffness
    np.testing.assert_allclose(scaled.pair_stiffness, 1.25 * report_cycle.pair_stiffness, rtol=1e-12)
    np.testing.assert_allclose(scaled.path_stiffness, 1.25 * report_cycle.path_stiffness, rtol=1e-12)
    for name, value in scaled.path_components.items():
        np.testing.assert_allclose(value, report_cycle.path_components[name] / 1.25, rtol=1e-12, err_msg=name)
    assert scaled.mean_mesh_stiffness == pytest.approx(1.25 * report_cycle.mean_mesh_stiffness, rel=1e-12)
    assert scaled.computed_mean_mesh_stiffness == pytest.approx(report_cycle.mean_mesh_stiffness, rel=1e-12)
    d = scaled.to_dict()
    assert d["scale"] == 1.25 and d["computed_mean_mesh_stiffness_N_per_m"] == pytest.approx(report_cycle.mean_mesh_stiffness, rel=1e-12)


def test_stiffness_scale_shares_the_load_anew_with_errors():
    """With tip relief the stiffer pairs share the load anew: the loads are those of the solved Eq. (II.51)
    with the scaled compliances, and they still sum to the load."""
    pair = preset_pair()
    relief = tip_relief(pair, 10e-6)
    base = mesh_cycle(pair, LOAD, profile_error=relief)
    scaled = mesh_cycle(pair, LOAD, profile_error=relief, stiffness_scale=2.0)
    np.testing.assert_allclose(scaled.load.sum(axis=0), LOAD, rtol=1e-12)
    assert not np.allclose(scaled.load, base.load)  # relief matters more against stiffer teeth
    both = base.pair_stiffness[1] > 0
    err = np.interp(base.pair_positions, base.path_position, relief)
    qa, qb = 1 / scaled.pair_stiffness[0], 1 / np.where(both, scaled.pair_stiffness[1], 1.0)
    load_a, _, te = solve_load_sharing(qa, qb, both, LOAD, err[0], err[1])
    np.testing.assert_allclose(scaled.load[0], load_a, rtol=1e-9)
    np.testing.assert_allclose(scaled.transmission_error, te, rtol=1e-9)
    assert scaled.computed_mean_mesh_stiffness == pytest.approx(base.mean_mesh_stiffness, rel=1e-12)
