"""Tests of gearlib.modal (report §III.2)."""

import numpy as np
import pytest

from gearlib.case import preset_pair
from gearlib.modal import inertia_matrix, natural_frequencies, stiffness_matrix, two_inertia_frequency

LBF, INCH = 4.4482216152605, 0.0254
LB_IN_S2 = LBF * INCH  # kg m^2
LB_IN_RAD = LBF * INCH  # N m/rad
LB_PER_IN = LBF / INCH  # N/m


def report_system(mesh_stiffness_lb_in=3.5355e6):
    """Report §III.3: J_gear 0.02947, J_motor = J_load 0.08841 lb in s^2, K_s 10081 lb in/rad,
    mesh 3.5355e6 lb/in, base radius 2.25 cos 20 in, 36 teeth."""
    rb = preset_pair().pinion.base_radius
    j = inertia_matrix(0.08841 * LB_IN_S2, 0.02947 * LB_IN_S2, 0.02947 * LB_IN_S2, 0.08841 * LB_IN_S2)
    k = stiffness_matrix(10081 * LB_IN_RAD, 10081 * LB_IN_RAD, mesh_stiffness_lb_in * LB_PER_IN, rb, rb)
    return j, k


def test_critical_speeds_of_the_report_system():
    """Report §III.3: 'the first three system critical speeds were 89.6 rpm, 179.1 rpm, and 8688 rpm'."""
    j, k = report_system()
    modal = natural_frequencies(j, k, 36)
    assert modal.critical_speeds[0] == pytest.approx(89.6, abs=0.05)
    assert modal.critical_speeds[1] == pytest.approx(179.1, abs=0.05)
    assert modal.critical_speeds[2] == pytest.approx(8688, abs=1.0)  # printed to the rpm (gearlib: 8688.7)
    assert modal.rigid_body_frequency == pytest.approx(0.0, abs=1e-3)


def test_printed_matrix_does_not_give_the_report_speeds():
    """The matrix as printed (K_g R_b1 on the diagonal) misses 8688 rpm: the correction is needed."""
    j, k = report_system()
    rb = preset_pair().pinion.base_radius
    kg = 3.5355e6 * LB_PER_IN
    printed = k.copy()
    printed[1, 1] += kg * rb - kg * rb**2
    printed[2, 2] += kg * rb - kg * rb**2
    w2 = np.linalg.eigvals(np.linalg.solve(j, printed)).real
    speeds = 60 * np.sqrt(np.abs(w2)) / (2 * np.pi) / 36
    assert not np.any(np.isclose(speeds, 8688, rtol=0.01))


def test_two_inertia_closed_form():
    # Two gears on a mesh spring only (shafts negligible, end inertias huge... use the 2-DOF directly):
    # J1 = 0.01, J2 = 0.04 kg m^2, Rb1 = 0.05, Rb2 = 0.1 m, k = 1e8 N/m:
    # m_e = J1 J2 / (Rb1^2 J2 + Rb2^2 J1) = 4e-4 / (1e-4 + 1e-4) = 2 kg; f = sqrt(1e8 / 2) / 2 pi = 1125.395 Hz.
    assert two_inertia_frequency(0.01, 0.04, 0.05, 0.1, 1e8) == pytest.approx(1125.395, rel=1e-6)
    # The four-inertia model with tiny shafts approaches it as its highest mode.
    j = inertia_matrix(1.0, 0.01, 0.04, 1.0)
    k = stiffness_matrix(1e-3, 1e-3, 1e8, 0.05, 0.1)
    modal = natural_frequencies(j, k, 20)
    assert modal.natural_frequencies[-1] == pytest.approx(1125.395, rel=1e-6)


def test_mode_shapes_normalised():
    j, k = report_system()
    modal = natural_frequencies(j, k, 36)
    assert modal.mode_shapes.shape == (4, 3)
    np.testing.assert_allclose(np.abs(modal.mode_shapes).max(axis=0), 1.0)
    # mass-orthogonality of the eigenvectors
    phi = modal.mode_shapes
    off = phi.T @ j @ phi
    assert np.all(np.abs(off - np.diag(np.diag(off))) < 1e-9 * np.abs(np.diag(off)).max())


def test_bad_inputs():
    with pytest.raises(ValueError, match="pinion inertia must be > 0"):
        inertia_matrix(1.0, 0.0, 1.0, 1.0)
    with pytest.raises(ValueError, match="mesh_stiffness must be > 0"):
        stiffness_matrix(1.0, 1.0, -5.0, 0.05, 0.05)


def test_critical_speeds_of_the_nasa_baseline_preset():
    """The preset (report §III.3 inertias and shafts, gearlib's mean mesh stiffness) keeps the report's
    two shaft-dominated critical speeds, 89.6 and 179.1 rpm (printed to 0.1 rpm)."""
    import warnings

    from gearlib.case import load_case

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        system = load_case("nasa-baseline").gear_system()
    speeds = system.modal().critical_speeds
    assert speeds[0] == pytest.approx(89.6, abs=0.05)
    assert speeds[1] == pytest.approx(179.1, abs=0.05)


def test_extreme_values_never_give_nan_or_a_linalg_error():
    """Issue 12: any finite inertias and stiffnesses give finite frequencies or a clear ValueError, quickly."""
    import itertools
    import time

    inertias = (1e-300, 1e-10, 1e-2, 1e10, 1e300)
    stiffnesses = (1e-300, 1e3, 1e300)
    start = time.perf_counter()
    failed = 0
    for j in itertools.product(inertias, repeat=4):
        for ks, kg in itertools.product(stiffnesses, repeat=2):
            try:
                modal = natural_frequencies(inertia_matrix(*j), stiffness_matrix(ks, ks, kg, 0.05, 0.05), 36)
            except ValueError as exc:
                assert "double precision" in str(exc) and "check the inertias" in str(exc), str(exc)
                failed += 1
                continue
            for values in (modal.natural_frequencies, modal.mode_shapes, modal.critical_speeds, [modal.rigid_body_frequency]):
                assert np.all(np.isfinite(values)), (j, ks, kg)
    assert 0 < failed < 5**4 * 9  # some combinations are beyond double precision, most are not
    assert time.perf_counter() - start < 30.0


def test_overflowing_matrices_raise():
    with pytest.raises(ValueError, match="stiffness matrix overflows double precision"):
        stiffness_matrix(1.0, 1.0, 1e300, 1e200, 1e200)
    with pytest.raises(ValueError, match="base_radius_1 must be finite and > 0 m; got nan"):
        stiffness_matrix(1.0, 1.0, 1e8, float("nan"), 0.05)
    with pytest.raises(ValueError, match="must be finite"):
        natural_frequencies(np.diag([1.0, 1.0, np.inf, 1.0]), np.eye(4), 36)
    # LAPACK fails on this one (a LinAlgError before): a ValueError naming the values
    with pytest.raises(ValueError, match=r"cannot be computed in double precision .* check the inertias .* orders of magnitude apart"):
        natural_frequencies(inertia_matrix(1e-300, 1e-300, 1e-300, 1e-300), stiffness_matrix(1e-300, 1e-300, 1e20, 0.05, 0.05), 36)


# A linear tip relief of 0.0010 in from 24.5 deg of roll (the nasa-gear-noise-rig preset's, tests/test_case_inputs.py's):
# on the §III.3 gears at 1000 lbf it is deeper than the teeth deflect, so the relieved tips let go under the static load.
TIP_RELIEF = '\ntip_relief = "0.0010 in"\ntip_relief_start = "24.5 deg"\ntip_relief_shape = "linear"\n'


@pytest.mark.parametrize("relieved", [("pinion",), ("pinion", "gear")], ids=["pinion only", "both gears"])
def test_critical_speeds_of_the_nasa_baseline_preset_with_tip_relief(relieved):
    """Report §III.3: 'the first three system critical speeds were 89.6 rpm, 179.1 rpm, and 8688 rpm', with the
    report's mean mesh stiffness 3.5355e6 lb/in.  [mesh] stiffness is the mean the modal analysis uses whatever the
    profile modification (issue 24): a relief does not move the critical speeds of a given mean (before the fix, the
    scale was fitted to the loaded pairs only and the mesh mode moved to 9171 rpm, pinion only, and 9770 rpm, both)."""
    import warnings

    from gearlib.case import loads_case, preset_text

    text = preset_text("nasa-baseline") + "".join(f"\n[{which}.modification]{TIP_RELIEF}" for which in relieved)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        case = loads_case(text, "nasa-baseline with tip relief")
        cycle = case.mesh_cycle()
        system = case.gear_system()
    assert not np.array_equal(cycle.loaded, cycle.in_mesh)  # a relieved pair in mesh carries no static load
    speeds = system.modal().critical_speeds
    assert speeds[0] == pytest.approx(89.6, abs=0.05)
    assert speeds[1] == pytest.approx(179.1, abs=0.05)
    assert speeds[2] == pytest.approx(8688, abs=1.0)  # printed to the rpm (gearlib: 8688.7)
