"""Unit strings of case files (gearlib.units): a number and a unit, never an expression."""

import decimal
import fractions
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gearlib import units as u

# Strings a fuzzer sent (issue 12): each must be a UnitError, never another exception,
# never evaluated, never a hang.
MALFORMED = [
    "(25 mm", "25 mm)", "_", "25 mm / 0", "1/0 mm", "10**400 mm", "9**9**9 mm",
    "__import__('os') mm", "25 %", "1,5 mm", "[1] mm", "25 mm 3", "25 mm; 3", "mm",
    "", "   ", "25 m**9", "1e400 mm", "nan mm", "inf mm", "25 mm mm mm **", "25 mm/", "25 */mm",
    "0¼", "1 m²", "2 ⅓in",  # found by hypothesis: pint's tokenizer asserted on "¼"
]


@pytest.mark.parametrize("text", MALFORMED)
def test_malformed_unit_strings_are_unit_errors(text):
    with pytest.raises(u.UnitError, match=r"cannot read|expected"):
        u.to_si(text, u.LENGTH, "SI")


@pytest.mark.parametrize("text", ["25 dimensionless", "25 s", "25 N", "25 rpm"])
def test_units_of_another_dimension_are_refused(text):
    with pytest.raises(u.UnitError, match="is not a unit of length"):
        u.to_si(text, u.LENGTH, "SI")


@pytest.mark.parametrize(
    "text, si",
    [
        ("25.4 mm", 0.0254),
        ("1 in", 0.0254),
        ("16 microinch", 16 * 0.0254e-6),
        ("0.4 um", 0.4e-6),
        ("0.4 µm", 0.4e-6),
        ("  2.5e-2 m ", 0.025),
        ("1 furlong", 201.1684),  # 660 US survey ft; a length, if an odd one: accepted, and the summary shows how it was read
    ],
)
def test_lengths(text, si):
    assert u.to_si(text, u.LENGTH, "US") == pytest.approx(si, rel=1e-6)


@pytest.mark.parametrize("text", ["16.6667 Hz", "16.6667 rev/s", "16.6667 rps", "1000.002 rpm", "1000.002 1/min", "104.7200 rad/s"])
def test_speeds_in_hz_rev_per_s_rpm_and_rad_per_s_mean_what_they_say(text):
    # 16.6667 revolutions per second is 1000 rpm; pint alone reads Hz as rad/s (159 rpm).
    assert u.to_si(text, u.SPEED, "SI") == pytest.approx(1000.0, rel=1e-5)


def test_compound_units_of_the_presets():
    assert u.to_si("0.02947 lbf*in*s**2", u.MASS_INERTIA, "US") == pytest.approx(0.02947 * 4.4482216152605 * 0.0254)
    assert u.to_si("0.02947 lbf in s^2", u.MASS_INERTIA, "US") == pytest.approx(0.02947 * 4.4482216152605 * 0.0254)
    assert u.to_si("2e-8 1/Pa", u.PRESSURE_VISCOSITY, "SI") == pytest.approx(2e-8)
    assert u.to_si("8 1/in", u.DIAMETRAL_PITCH, "US") == pytest.approx(8.0)
    assert u.to_si("210 GPa", u.PRESSURE, "SI") == pytest.approx(210e9)
    assert u.to_si("20 deg", u.ANGLE, "SI") == pytest.approx(math.radians(20))


@pytest.mark.parametrize("value", [np.int64(3), np.float32(3.0), decimal.Decimal("3"), fractions.Fraction(3, 1), 3, 3.0])
def test_any_real_number_type_is_a_number(value):
    assert u.to_si(value, u.LENGTH, "SI") == pytest.approx(3.0)


@pytest.mark.parametrize("value", [True, None, [1], {"a": 1}, complex(1, 1), 10**400, float("nan"), decimal.Decimal("1e400")])
def test_non_numbers_and_non_finite_numbers_are_refused(value):
    with pytest.raises(u.UnitError, match="expected"):
        u.to_si(value, u.LENGTH, "SI")


def test_error_messages_quote_a_short_excerpt():
    with pytest.raises(u.UnitError) as info:
        u.to_si("25 " + "x" * 10_000, u.LENGTH, "SI")
    assert len(str(info.value)) < 200
    assert u.excerpt(1e300) == "1e+300"
    assert len(u.excerpt(10**400)) <= u.EXCERPT_LENGTH


@settings(max_examples=300, deadline=None)
@given(st.text(max_size=40))
def test_any_text_parses_or_is_a_unit_error(text):
    # Property: no input string raises anything but UnitError, and a result is finite.
    try:
        value = u.to_si(text, u.LENGTH, "SI")
    except u.UnitError:
        return
    assert math.isfinite(value)


@settings(max_examples=200, deadline=None)
@given(st.floats(allow_nan=False, allow_infinity=False, min_value=-1e300, max_value=1e300),
       st.sampled_from(["mm", "in", "um", "m", "ft"]))
def test_number_and_unit_round_trip(number, unit):
    text = f"{number!r} {unit}"
    expected = u.ureg.Quantity(number, unit).to("m").magnitude
    if expected == 0 and number != 0:  # underflows in SI: refused, never a silent zero
        with pytest.raises(u.UnitError, match="underflows"):
            u.to_si(text, u.LENGTH, "SI")
    elif math.isfinite(expected):
        assert u.to_si(text, u.LENGTH, "SI") == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("text", ["1e-400 mm", "1e-320 nm", 5e-324])  # 5e-324 in -> 0 m
def test_values_that_underflow_to_zero_are_refused(text):
    # Issue 12 fuzz corpus: "1e-400 mm" read as 0 would be a silent zero backlash.
    with pytest.raises(u.UnitError, match="underflows"):
        u.to_si(text, u.LENGTH, "US" if isinstance(text, float) else "SI")


def test_common_factors_are_pints_own():
    # gearlib.units.COMMON_FACTORS reads these units without pint: each factor must be the one pint converts with,
    # both for the unit as a bare unit (pint's parser) and as written in a string (gearlib's parse_unit), each on a
    # fresh registry (pint caches a factor per pair of units).
    u.unit_registry.cache_clear()
    try:
        for (unit, core), factor in u.COMMON_FACTORS.items():
            ureg = u.unit_registry()
            assert ureg.Quantity(1.0, ureg.parse_units(unit)).to(core).magnitude == factor, (unit, core)
        u.unit_registry.cache_clear()
        for (unit, core), factor in u.COMMON_FACTORS.items():
            if unit:
                assert u.ureg.Quantity(1.0, u.parse_unit(unit)).to(core).magnitude == factor, (unit, core)
    finally:
        u.unit_registry.cache_clear()


QUANTITIES = [q for q in vars(u).values() if isinstance(q, u.Quantity)]
MAGNITUDES = [1.0, -3.0, 0.02947, 36, 30e6, 0.283, 10081, 3.5355e6, 1e-300, 5e-324, 1.7e308, 0.1 + 0.2]


@pytest.mark.parametrize("quantity", QUANTITIES, ids=lambda q: q.name)
def test_values_read_without_pint_are_the_same_floats_as_with_it(quantity, monkeypatch):
    # Bit for bit: every bare number, and every string in a unit of COMMON_FACTORS, against pint alone.
    def read(value, system):
        try:
            return u.to_si(value, quantity, system)
        except u.UnitError as exc:
            return str(exc)

    values = [(m, s) for m in MAGNITUDES for s in u.UNIT_SYSTEMS]
    values += [(f"{m!r} {unit}", "SI") for m in MAGNITUDES for (unit, core) in u.COMMON_FACTORS if unit and core == quantity.si_unit]
    fast = [read(v, s) for v, s in values]
    monkeypatch.setattr(u, "COMMON_FACTORS", {})
    assert fast == [read(v, s) for v, s in values]


def test_importing_units_and_reading_bare_numbers_imports_no_pint():
    import subprocess
    import sys

    code = ("import sys\nfrom gearlib import units as u\n"
            "assert u.to_si(1.0, u.LENGTH, 'US') == 0.0254 and u.to_si('16 microinch', u.LENGTH, 'US') > 0\n"
            "print('pint' in sys.modules)")
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip() == "False"
