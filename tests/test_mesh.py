"""Tests of gearlib.mesh (report §II.4): mesh stiffness, load sharing, transmission error."""

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gearlib.case import preset_pair
from gearlib.geometry import INCH, GearInputError, GearPair, SpurGear
from gearlib.mesh import mesh_cycle, pairs_per_cycle, static_load_sharing
from gearlib.modification import ProfileModification, pair_separation, symmetric_tip_relief
from gearlib.stiffness import iso_pair_stiffness, pair_compliance

LBF = 4.4482216152605
LBF_PER_IN = LBF / INCH
LOAD = 1000 * LBF


def two_pair_formula(qa, qb, both, w, ea, eb):
    """The report's two-pair load sharing, solved (Eq. II.51 re-derived, gearlib.mesh's module docstring):
    Wa = (Qb W + Eb - Ea) / (Qa + Qb), clipped to [0, W]; W alone where pair b is out of mesh;
    transmission error Qa Wa + Ea of a loaded pair (Eq. II.42).  This was gearlib's solve_load_sharing."""
    shared_a = (qb * w + eb - ea) / (qa + qb)
    load_a = np.where(both, np.clip(shared_a, 0.0, w), w)
    load_b = w - load_a
    return load_a, load_b, np.where(load_a > 0, qa * load_a + ea, qb * load_b + eb)


def relief_on_both(pair, amount, length=None):
    """The same linear tip relief on both gears (over the double-contact length D - C by default)."""
    modification = symmetric_tip_relief(pair, amount, length)
    return {"pinion_modification": modification, "gear_modification": modification}


def hcr_pair(addendum=1.35, dedendum=1.6, teeth=40):
    """A high contact ratio pair: 40/40 teeth, 8 DP, 20 deg, long addendum (contact ratio 2.23)."""
    gear = SpurGear.from_diametral_pitch(teeth, 8, addendum_coefficient=addendum, dedendum_coefficient=dedendum)
    return GearPair(dataclasses.replace(gear, name="pinion"), gear)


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
    c = mesh_cycle(pair, LOAD, spacing_error=100e-6 * INCH, **relief_on_both(pair, 300e-6 * INCH))
    both = c.loaded.all(axis=0)
    np.testing.assert_allclose(c.pair_separation[1, both] - c.pair_separation[0, both] - 100e-6 * INCH,
                               (pair_separation(pair, c.pair_positions[1], c.pinion_modification, c.gear_modification)
                                - pair_separation(pair, c.pair_positions[0], c.pinion_modification, c.gear_modification))[both], atol=1e-15)
    te = c.load / np.where(c.in_mesh, c.pair_stiffness, 1.0) + c.pair_separation
    np.testing.assert_allclose(te[0, both], te[1, both], rtol=1e-10)
    np.testing.assert_allclose(c.transmission_error[both], te[0, both], rtol=1e-10)


def test_large_tip_relief_leaves_a_single_pair():
    pair = preset_pair()
    c = mesh_cycle(pair, LOAD, **relief_on_both(pair, 0.004 * INCH))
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
    c = mesh_cycle(pair, load, positions=31, spacing_error=spacing_um * 1e-6, **relief_on_both(pair, relief_um * 1e-6))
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


def test_static_load_sharing_unloads_a_pair_with_a_large_separation():
    # Qa = Qb = 1, W = 1, pair a 3 units shorter (error 3): Wa = (1 + 0 - 3) / 2 < 0 -> 0 (Eq. II.51).
    load, te = static_load_sharing([[1.0], [1.0]], [[3.0], [0.0]], [[True], [True]], 1.0)
    assert load[0, 0] == 0.0 and load[1, 0] == 1.0 and te[0] == pytest.approx(1.0)


@settings(max_examples=200, deadline=None)
@given(
    k=st.lists(st.floats(1e7, 1e10), min_size=3, max_size=3),  # one pair: about 1e8-1e9 N/m
    e_um=st.lists(st.floats(-50.0, 50.0), min_size=3, max_size=3),
    on=st.lists(st.booleans(), min_size=3, max_size=3),
    load=st.floats(1.0, 1e6),
)
def test_three_pair_shares_sum_to_the_load_and_are_not_negative(k, e_um, on, load):
    """The pair-by-pair law (gearlib.mesh): W_i = k_i (delta - e_i) where positive; sum W_i = W (Eq. II.44)."""
    on = [True] + on[1:]  # one pair at least is in mesh
    k, e, on = np.array(k)[:, None], np.array(e_um)[:, None] * 1e-6, np.array(on)[:, None]
    shares, delta = static_load_sharing(k, e, on, load)
    assert shares.sum() == pytest.approx(load, rel=1e-12)
    assert np.all(shares >= 0) and np.all(shares[~on] == 0)
    loaded = shares[:, 0] > 0
    np.testing.assert_allclose(shares[loaded, 0], (k * (delta - e))[loaded, 0], rtol=1e-9)
    assert np.all(e[on & ~loaded[:, None]] >= delta[0] - 1e-15)  # the unloaded pairs in mesh do not touch


@settings(max_examples=100, deadline=None)
@given(
    qa=st.floats(1e-10, 1e-8), qb=st.floats(1e-10, 1e-8),
    ea_um=st.floats(-30.0, 30.0), eb_um=st.floats(-30.0, 30.0), both=st.booleans(), load=st.floats(10.0, 1e5),
)
def test_two_pairs_give_the_report_formula(qa, qb, ea_um, eb_um, both, load):
    """For two pairs with errors the law gives the re-derived Eq. (II.51)'s loads to 1e-12 relative."""
    ea, eb = ea_um * 1e-6, eb_um * 1e-6
    shares, delta = static_load_sharing([[1 / qa], [1 / qb]], [[ea], [eb]], [[True], [both]], load)
    load_a, load_b, te = two_pair_formula(qa, qb, both, load, ea, eb)
    assert shares[0, 0] == pytest.approx(float(load_a), rel=1e-12, abs=1e-12 * load)
    assert shares[1, 0] == pytest.approx(float(load_b), rel=1e-12, abs=1e-12 * load)
    assert delta[0] == pytest.approx(float(te), rel=1e-12)


def test_zero_deviations_reproduce_the_two_pair_formula():
    """With all deviations zero and contact ratio < 2 the cycle is the old two-pair one (solved Eq. II.51 with no
    errors, i.e. Eq. II.55), computed here from the compliances, to 1e-9; explicit zero modifications change nothing."""
    pair = preset_pair()
    plain = mesh_cycle(pair, LOAD)
    zero = ProfileModification()
    explicit = mesh_cycle(pair, LOAD, pinion_modification=zero, gear_modification=zero)
    pts, pb = pair.line_of_action_points, pair.base_pitch
    s_a = pts["A"] + pb * np.arange(121) / 121
    both = s_a + pb <= pts["D"] * (1 + 1e-12)
    q = pair_compliance(pair, np.concatenate([s_a, np.minimum(s_a + pb, pts["D"])]), LOAD).total
    qa, qb = q[:121], q[121:]
    load_a, load_b, te = two_pair_formula(qa, qb, both, LOAD, 0.0, 0.0)
    for cycle in (plain, explicit):
        assert cycle.pairs == 2
        np.testing.assert_allclose(cycle.load, np.vstack([load_a, load_b]), rtol=1e-9, atol=1e-9 * LOAD)
        np.testing.assert_allclose(cycle.transmission_error, te, rtol=1e-9)
        np.testing.assert_allclose(cycle.pair_stiffness, np.vstack([1 / qa, np.where(both, 1 / qb, 0.0)]), rtol=1e-9)
        np.testing.assert_array_equal(cycle.in_mesh, np.vstack([np.ones(121, bool), both]))
        np.testing.assert_array_equal(cycle.pair_separation, 0.0)
        kept = np.where(np.vstack([load_a, load_b]) > 0, np.vstack([1 / qa, 1 / qb]), 0.0).sum(axis=0).mean()
        assert cycle.mean_mesh_stiffness == pytest.approx(kept, rel=1e-9)
    np.testing.assert_array_equal(explicit.load, plain.load)


def test_tip_relief_of_the_pair_deflection_lowers_the_transmission_error_ripple():
    """A tip relief of about the tooth-pair deflection at the design load flattens the loaded static transmission
    error: Harris (1958), "Dynamic loads on the teeth of spur gears", Proc. IMechE 172, and his map of the static
    transmission error against load, where the ripple has its minimum at the load whose deflection the relief
    matches; the NASA memoranda on profile modification (Lin, Oswald and Townsend, NASA TM-102349, 1989) show
    the same.  On the nasa-baseline pair at its design load the relief is the largest transmission error."""
    pair = preset_pair()
    plain = mesh_cycle(pair, LOAD)
    deflection = plain.transmission_error.max()
    relieved = mesh_cycle(pair, LOAD, **relief_on_both(pair, deflection))
    assert relieved.transmission_error_peak_to_peak < 0.5 * plain.transmission_error_peak_to_peak
    np.testing.assert_allclose(relieved.load.sum(axis=0), LOAD, rtol=1e-12)


def test_high_contact_ratio_pair_has_three_pairs_in_contact_over_part_of_the_cycle():
    hcr = hcr_pair()
    assert 2.2 < hcr.contact_ratio < 2.5
    c = mesh_cycle(hcr, LOAD)
    assert c.pairs == pairs_per_cycle(hcr) == 3
    assert c.load.shape == c.pair_stiffness.shape == c.in_mesh.shape == c.pair_separation.shape == (3, 121)
    count = c.pairs_in_contact
    assert set(np.unique(count)) == {2, 3}
    pts = hcr.line_of_action_points
    # three pairs while pair c (two base pitches ahead) is on the path: s + 2 pb <= D
    np.testing.assert_array_equal(count == 3, c.position + 2 * hcr.base_pitch <= pts["D"] * (1 + 1e-12))
    np.testing.assert_allclose(c.load.sum(axis=0), LOAD, rtol=1e-12)
    s, k = c.along_path(c.pair_stiffness)
    assert np.all(np.diff(s) > 0) and s[0] == pytest.approx(pts["A"]) and s[-1] <= pts["D"]
    low = mesh_cycle(hcr_pair(1.0, 1.25), LOAD)  # the same gears with standard addenda: contact ratio 1.71
    assert low.pairs == 2 and low.pair.contact_ratio < 2
    assert c.mean_mesh_stiffness > low.mean_mesh_stiffness
    # geometry agrees: the zones alternate between three and two pairs
    assert [n for _, _, n in hcr.contact_zones] == [3, 2, 3, 2, 3]


def test_contact_ratio_of_three_or_more_is_refused():
    fine = SpurGear.from_diametral_pitch(150, 20, 12.0, addendum_coefficient=1.5, dedendum_coefficient=1.85)
    pair = GearPair(dataclasses.replace(fine, name="pinion"), fine)
    assert pair.contact_ratio >= 3
    with pytest.raises(GearInputError, match=r"^contact_ratio: must be within \[1, 3\) .*; got 3\.967"):
        mesh_cycle(pair, LOAD)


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
    with pytest.raises(ValueError, match=r"spacing_error must be a scalar, 121 values or shape \(1, 121\)"):
        mesh_cycle(pair, LOAD, spacing_error=np.zeros((2, 121)))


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
    relief = relief_on_both(pair, 10e-6)
    base = mesh_cycle(pair, LOAD, **relief)
    scaled = mesh_cycle(pair, LOAD, stiffness_scale=2.0, **relief)
    np.testing.assert_allclose(scaled.load.sum(axis=0), LOAD, rtol=1e-12)
    assert not np.allclose(scaled.load, base.load)  # relief matters more against stiffer teeth
    both = base.in_mesh[1]
    err = scaled.pair_separation
    qa, qb = 1 / scaled.pair_stiffness[0], 1 / np.where(both, scaled.pair_stiffness[1], 1.0)
    load_a, _, te = two_pair_formula(qa, qb, both, LOAD, err[0], err[1])
    np.testing.assert_allclose(scaled.load[0], load_a, rtol=1e-9)
    np.testing.assert_allclose(scaled.transmission_error, te, rtol=1e-9)
    assert scaled.computed_mean_mesh_stiffness == pytest.approx(base.mean_mesh_stiffness, rel=1e-12)
    assert scaled.mean_mesh_stiffness == pytest.approx(2.0 * base.mean_mesh_stiffness, rel=1e-12)  # the loads move, the mean does not


def test_the_mean_holds_every_pair_in_mesh():
    """Issue 24: the mean (Eq. II.41) is the one the dynamics use, every pair in mesh summed whether it touches or
    not.  A relief deeper than the teeth deflect lets pairs go under the static load: the static mesh stiffness
    (loaded pairs) drops there, the mean does not; the dynamics' curve is the cycle's in-mesh one, its mean the
    cycle's mean to the last bit; a scale multiplies that mean exactly."""
    from gearlib.dynamics import MeshStiffnessCurve
    from gearlib.mesh import in_mesh_pair_stiffness, mean_mesh_stiffness

    pair = preset_pair()
    plain = mesh_cycle(pair, LOAD)
    relieved = mesh_cycle(pair, LOAD, **relief_on_both(pair, 0.0010 * INCH))
    assert not np.array_equal(relieved.loaded, relieved.in_mesh)  # some pairs in mesh let go
    np.testing.assert_array_equal(plain.loaded, plain.in_mesh)  # perfect involutes: every pair in mesh is loaded
    for cycle in (plain, relieved):
        in_mesh = np.where(cycle.in_mesh, cycle.pair_stiffness, 0.0)
        np.testing.assert_array_equal(cycle.in_mesh_pair_stiffness, in_mesh)
        np.testing.assert_array_equal(in_mesh_pair_stiffness(cycle.pair_stiffness, cycle.in_mesh), in_mesh)
        assert cycle.mean_mesh_stiffness == mean_mesh_stiffness(cycle.pair_stiffness, cycle.in_mesh) == float(in_mesh.sum(axis=0).mean())
        assert cycle.loaded_mean_mesh_stiffness == float(cycle.mesh_stiffness.mean())
        curve = MeshStiffnessCurve.from_cycle(cycle)
        np.testing.assert_array_equal(curve.stiffness, cycle.in_mesh_stiffness)
        assert curve.mean == cycle.mean_mesh_stiffness
    # the transmitted load in the contact compliance (Eq. II.37): a relief changes no pair stiffness, so not the mean
    np.testing.assert_array_equal(relieved.in_mesh_stiffness, plain.in_mesh_stiffness)
    assert relieved.mean_mesh_stiffness == plain.mean_mesh_stiffness == plain.loaded_mean_mesh_stiffness
    assert relieved.loaded_mean_mesh_stiffness < 0.95 * relieved.mean_mesh_stiffness
    d = relieved.to_dict()
    assert d["mean_mesh_stiffness_N_per_m"] == pytest.approx(np.mean(d["in_mesh_stiffness_N_per_m"]), rel=1e-12)
    assert d["loaded_mean_mesh_stiffness_N_per_m"] == pytest.approx(np.mean(d["mesh_stiffness_N_per_m"]), rel=1e-12)
    frame = relieved.to_frame()
    np.testing.assert_array_equal(frame["in_mesh_stiffness_N_per_m"], relieved.in_mesh_stiffness)
    np.testing.assert_array_equal(frame["mesh_stiffness_N_per_m"], relieved.mesh_stiffness)
    for scale in (0.5, 1.7):
        scaled = mesh_cycle(pair, LOAD, stiffness_scale=scale, **relief_on_both(pair, 0.0010 * INCH))
        assert scaled.mean_mesh_stiffness == pytest.approx(scale * relieved.mean_mesh_stiffness, rel=1e-12)
        assert scaled.computed_mean_mesh_stiffness == relieved.mean_mesh_stiffness


def test_a_contact_ratio_just_below_three_has_three_pairs_per_cycle():
    """Issue 25: a contact ratio 1e-11 below 3 failed with an array-shape message.  The slack that keeps a pair
    exactly at D in mesh is relative to T1D, which on large gears is many base pitches: (D (1 + 1e-12) - A) / p_b
    then reached 3 and a fourth pair was counted.  The model covers contact ratios below 3 (three pairs at most)."""
    from types import SimpleNamespace

    from gearlib.mesh import pairs_per_cycle

    for a_over_pitch in (0.5, 10.0, 100.0, 1e4):
        pitch = 0.007
        points = {"A": a_over_pitch * pitch, "D": (a_over_pitch + 3 - 1e-11) * pitch}
        assert pairs_per_cycle(SimpleNamespace(line_of_action_points=points, base_pitch=pitch)) == 3
        points = {"A": a_over_pitch * pitch, "D": (a_over_pitch + 1.6) * pitch}
        assert pairs_per_cycle(SimpleNamespace(line_of_action_points=points, base_pitch=pitch)) == 2
