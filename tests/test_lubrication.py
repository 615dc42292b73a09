"""Tests of gearlib.lubrication (report §II.5)."""

import math
import warnings

import numpy as np
import pytest

from gearlib.case import load_case, preset_pair
from gearlib.geometry import INCH
from gearlib.lubrication import (
    LUBRICANTS,
    REYN,
    ValidityWarning,
    aa_roughness,
    check_friction_model,
    composite_roughness,
    friction_benedict_kelley,
    friction_buckingham,
    friction_constant,
    lubricant_preset,
    lubrication_cycle,
    lubrication_regime,
    minimum_film_thickness,
    reduced_modulus,
    specific_film_thickness,
)
from gearlib.mesh import mesh_cycle

LBF = 4.4482216152605


@pytest.fixture(scope="module")
def cycle():
    return mesh_cycle(preset_pair(), 1000 * LBF)


def quiet_cycle(cycle, rpm, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ValidityWarning)
        return lubrication_cycle(cycle, rpm, **kw)


def test_buckingham_hand_values():
    # Eq. II.58, Vs in in/s: Vs = 10 in/s: 0.05 e^-1.25 + 0.002 sqrt(10) = 0.05 * 0.2865048 + 0.0063246 = 0.0206498.
    assert float(friction_buckingham(10 * INCH)) == pytest.approx(0.0206498, abs=1e-7)
    # Vs = 100 in/s: 0.05 e^-12.5 + 0.02 = 0.05 * 3.7267e-6 + 0.02 = 0.0200002.
    assert float(friction_buckingham(100 * INCH)) == pytest.approx(0.0200002, abs=1e-7)
    # At the pitch point the model's limit, 0.05; the sign of the sliding does not matter.
    assert float(friction_buckingham(0.0)) == 0.05
    assert float(friction_buckingham(-10 * INCH)) == float(friction_buckingham(10 * INCH))


def test_benedict_kelley_hand_value():
    # Eq. II.59 in its units: W = 1000 lb, F = 1 in, mu0 = 1e-6 reyn, Vs = 50 in/s, VR = 160 in/s:
    # 45.94 * 1000 / (1 * 1e-6 * 50 * 25600) = 45940 / 1.28 = 35890.6; log10 = 4.554982; f = 0.0127 * 4.554982 = 0.0578483.
    f = friction_benedict_kelley(1000 * LBF, INCH, 1e-6 * REYN, 50 * INCH, 160 * INCH)
    assert float(f) == pytest.approx(0.0578483, abs=1e-6)


def test_benedict_kelley_at_the_pitch_point_is_finite():
    # Vs = 0: held at the floor of 1 in/s -> same value as at 1 in/s, finite, no warning of division.
    with np.errstate(all="raise"):
        at_p = friction_benedict_kelley(1000 * LBF, INCH, 1e-6 * REYN, 0.0, 160 * INCH)
    at_floor = friction_benedict_kelley(1000 * LBF, INCH, 1e-6 * REYN, INCH, 160 * INCH)
    assert np.isfinite(at_p) and float(at_p) == pytest.approx(float(at_floor))
    # zero load gives zero friction, not log(0)
    assert float(friction_benedict_kelley(0.0, INCH, 1e-6 * REYN, INCH, 160 * INCH)) == 0.0


def test_benedict_kelley_warns_outside_its_lambda_range():
    with pytest.warns(ValidityWarning, match="1 <= lambda <= 2"):
        friction_benedict_kelley(1000 * LBF, INCH, 1e-6 * REYN, INCH, 160 * INCH, specific_film=[0.5, 1.2])
    with warnings.catch_warnings():
        warnings.simplefilter("error", ValidityWarning)
        friction_benedict_kelley(1000 * LBF, INCH, 1e-6 * REYN, INCH, 160 * INCH, specific_film=[1.2, 1.8])


def test_roughness():
    # Eq. II.57: sqrt(0.3^2 + 0.4^2) = 0.5 (AA). RMS inputs are divided by 1.11 (report §II.5.1).
    assert float(composite_roughness(0.3e-6, 0.4e-6)) == pytest.approx(0.5e-6)
    assert float(composite_roughness(0.333e-6, 0.444e-6, "RMS")) == pytest.approx(0.5e-6, rel=1e-9)
    assert float(aa_roughness(1.11e-6, "RMS")) == pytest.approx(1e-6)


def test_film_thickness_hand_value():
    """Dowson-Higginson by hand, SI, for a steel line contact.

    E' = 2 / (2 (1 - 0.09) / 2.07e11) = 2.274725e11 Pa; R = 0.01 m; u = 2 m/s; eta = 0.01 Pa s;
    alpha = 2e-8 1/Pa; w = 2e5 N/m.
    U = 0.01 * 2 / (2.274725e11 * 0.01) = 8.792271e-12;  G = 4549.45;  W = 2e5 / 2.274725e9 = 8.792271e-5.
    U^0.7 = exp(0.7 ln 8.792271e-12) = exp(0.7 * -25.457148) = exp(-17.820004) = 1.823353e-8;
    G^0.54 = exp(0.54 * 8.422762) = exp(4.548291) = 94.47085;  W^-0.13 = exp(0.13 * 9.339052) = exp(1.214077) = 3.367184.
    h = 2.65 * 0.01 * 1.823353e-8 * 94.47085 * 3.367184 = 1.537026e-7 m.
    (No published worked value could be checked offline; see the chapter.)
    """
    e = reduced_modulus(2.07e11, 0.3, 2.07e11, 0.3)
    assert e == pytest.approx(2.274725e11, rel=1e-6)
    h = minimum_film_thickness(0.01, 2e-8, 2.0, 0.01, e, 2e5)
    assert float(h) == pytest.approx(1.537026e-7, rel=1e-5)


def test_film_thickness_scaling():
    # exponents: h ~ u^0.7, ~ eta^0.7, ~ w^-0.13 (a check that can fail if a group is mis-formed)
    e = reduced_modulus(2.07e11, 0.3, 2.07e11, 0.3)
    h0 = minimum_film_thickness(0.01, 2e-8, 2.0, 0.01, e, 2e5)
    assert minimum_film_thickness(0.01, 2e-8, 4.0, 0.01, e, 2e5) / h0 == pytest.approx(2**0.7)
    assert minimum_film_thickness(0.02, 2e-8, 2.0, 0.01, e, 2e5) / h0 == pytest.approx(2**0.7)
    assert minimum_film_thickness(0.01, 2e-8, 2.0, 0.01, e, 4e5) / h0 == pytest.approx(2**-0.13)


def test_regimes():
    # Report §II.5.1 limits, made consecutive: boundary < 1 <= mixed < 5 <= EHD < 10 <= hydrodynamic.
    assert lubrication_regime([0.5, 1.0, 4.9, 5.0, 9.9, 10.0, 50]).tolist() == [
        "boundary", "mixed", "mixed", "EHD", "EHD", "hydrodynamic", "hydrodynamic",
    ]
    assert float(specific_film_thickness(1e-6, 0.5e-6)) == 2.0


def test_friction_torques_change_sign_at_the_pitch_point(cycle):
    pair = cycle.pair
    for model in ("buckingham", "benedict-kelley", "constant"):
        lub = quiet_cycle(cycle, 3000, model=model)
        # pair a alone on B-C: before P the torque on the pinion is positive (friction drives it),
        # after P negative; the gear the other way.
        single = ~lub.in_mesh[1]
        s = cycle.position
        t1, t2 = lub.friction_torques()
        before = single & (s < pair.pitch_point - 1e-6)
        after = single & (s > pair.pitch_point + 1e-6)
        assert before.any() and after.any()
        assert np.all(t1[before] > 0) and np.all(t1[after] < 0), model
        assert np.all(t2[before] < 0) and np.all(t2[after] > 0), model
        assert np.all(np.isfinite(lub.friction_coefficient)) and np.all(np.isfinite(t1))


def test_torques_are_linear_in_the_load(cycle):
    lub = quiet_cycle(cycle, 3000, model="buckingham")
    t1, t2 = lub.friction_torques()
    d1, d2 = lub.friction_torques(2 * lub.static_load)
    np.testing.assert_allclose(d1, 2 * t1)
    np.testing.assert_allclose(d2, 2 * t2)


def test_no_friction_model(cycle):
    lub = lubrication_cycle(cycle, 3000, model="none")
    assert np.all(lub.friction_coefficient == 0)
    assert np.all(lub.friction_torques()[0] == 0)


def test_film_grows_with_speed(cycle):
    slow = quiet_cycle(cycle, 1000, model="none")
    fast = quiet_cycle(cycle, 10000, model="none")
    on = slow.in_mesh
    np.testing.assert_allclose(fast.film_thickness[on] / slow.film_thickness[on], 10**0.7, rtol=1e-9)


def test_presets_are_cited():
    for name, oil in LUBRICANTS.items():
        assert oil.source and "PLACEHOLDER" not in oil.source, name
        assert oil.viscosity > 0 and oil.pressure_viscosity > 0


def test_bad_inputs(cycle):
    with pytest.raises(ValueError, match="viscosity must be > 0"):
        minimum_film_thickness(-1.0, 2e-8, 2.0, 0.01, 2e11, 2e5)
    with pytest.raises(ValueError, match="roughness must be >= 0"):
        composite_roughness(-1e-6, 1e-6)
    with pytest.raises(ValueError, match="unknown oil preset 'castor'; valid presets: mineral-gear-oil, synthetic-turbine-oil"):
        lubricant_preset("castor")
    with pytest.raises(ValueError, match="unknown friction_model 'coulomb'; valid models: buckingham, benedict-kelley, constant, none"):
        check_friction_model("coulomb")
    with pytest.raises(ValueError, match="unknown friction_model"):
        lubrication_cycle(cycle, 1000, model="coulomb")
    with pytest.raises(ValueError, match="friction_coefficient must be >= 0"):
        friction_constant(-0.1)
    with pytest.raises(ValueError, match="roughness kind"):
        composite_roughness(1e-6, 1e-6, "Rz")


def test_case_json_lubrication_object():
    case = load_case("nasa-baseline")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ValidityWarning)
        data = case.to_dict()
    lub = data["lubrication"]
    n = data["stiffness"]["positions"]
    for key in ("film_thickness_m", "lambda", "regime", "friction_coefficient"):
        assert len(lub[key]) == n, key
    assert set(lub["regime"]) <= {"boundary", "mixed", "EHD", "hydrodynamic"}
    assert all(math.isfinite(v) for v in lub["friction_coefficient"])


def test_buckingham_minimum_is_the_formula_minimum():
    """Eq. (II.58) falls from 0.05 at Vs = 0 to one minimum, then rises as 0.002 sqrt(Vs)."""
    from gearlib.lubrication import buckingham_minimum, friction_buckingham

    vs, f = buckingham_minimum()
    grid = np.linspace(0.0, 5.0, 50001)   # m/s
    assert f == pytest.approx(friction_buckingham(grid).min(), rel=1e-9)
    assert vs == pytest.approx(grid[np.argmin(friction_buckingham(grid))], abs=1e-3)
    assert friction_buckingham(0.0) == pytest.approx(0.05)
