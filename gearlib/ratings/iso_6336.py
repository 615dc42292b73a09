"""The dynamic factor of ISO 6336-1:2006, clause 6, Method B: the reduced mass of the pair, the resonance speed,
the speed ranges (subcritical, main resonance, intermediate, supercritical) and ``K_v`` in each, with the ``C_v``
coefficients; it **multiplies the load** (``W_d = K_v W``).  The mesh stiffness is in N/(mm um) and the reduced
mass per unit face width in kg/mm, as the standard quotes them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import require
from . import ISO_MAIN_RESONANCE_UPPER, ISO_REGIMES, ISO_SUPERCRITICAL_LOWER
from .common import as_float, float_or_array, non_negative, positive, warn_unless_valid


def iso_reduced_mass(inertia_1, inertia_2, base_radius_1, base_radius_2, face_width):
    """Reduced mass of a gear pair per unit face width, ISO 6336-1 Method B.

    ``m_red = m1* m2* / (m1* + m2*)`` with ``m_i* = J_i / (b r_bi^2)``: the
    two gear inertias reduced to the line of action (base radii) and put in
    series, per unit face width (the same derivation as
    :func:`buckingham_effective_mass`, with base radii).

    Parameters
    ----------
    inertia_1 : array_like
        Polar mass moment of inertia of the pinion ``J1``, ``> 0``. [kg m^2]
    inertia_2 : array_like
        Polar mass moment of inertia of the wheel ``J2``, ``> 0``. [kg m^2]
    base_radius_1 : array_like
        Base radius of the pinion ``r_b1``, ``> 0``. [m]
    base_radius_2 : array_like
        Base radius of the wheel ``r_b2``, ``> 0``. [m]
    face_width : array_like
        Face width ``b``, ``> 0``. [m]

    Returns
    -------
    ndarray
        ``m_red``, in the standard's unit. [kg/mm]

    Raises
    ------
    ValueError
        If an input is not positive and finite.
    """
    j1 = positive(inertia_1, "inertia_1", "kg m^2")
    j2 = positive(inertia_2, "inertia_2", "kg m^2")
    r1 = positive(base_radius_1, "base_radius_1", "m")
    r2 = positive(base_radius_2, "base_radius_2", "m")
    b = positive(face_width, "face_width", "m")
    m1 = j1 / (b * r1**2)  # kg/m
    m2 = j2 / (b * r2**2)
    return m1 * m2 / (m1 + m2) * 1e-3  # kg/m -> kg/mm


def iso_reduced_mass_solid(
    mean_diameter_1, base_diameter_1, gear_ratio, density_1=7850.0, density_2=None, bore_ratio_1=0.0, bore_ratio_2=0.0
):
    """Reduced mass of a pair of disc gears from their geometry, ISO 6336-1:2006 Eq. (30).

    ::

        m_red = (pi/8) (d_m1/d_b1)^2 d_m1^2 / [1/((1 - q1^4) rho1) + 1/((1 - q2^4) rho2 u^2)]

    with ``d_m = (d_a + d_f)/2`` the mean tooth diameter (Eq. (31)) and
    ``q = d_i / d_m`` the bore ratio (Eq. (32); as printed, the standard
    takes the pinion's bore in both ratios, which is taken here as a
    misprint: each gear's own bore is used).  It follows from
    :func:`iso_reduced_mass` for discs of diameter ``d_m`` with
    ``d_m2 = u d_m1`` and ``d_b2 = u d_b1``.

    Parameters
    ----------
    mean_diameter_1 : array_like
        Mean tooth diameter of the pinion ``d_m1``, ``> 0``. [m]
    base_diameter_1 : array_like
        Base diameter of the pinion ``d_b1``, ``> 0``. [m]
    gear_ratio : array_like
        ``u = z2 / z1``, ``> 0``. [-]
    density_1 : array_like
        Density of the pinion ``rho1``, ``> 0``. [kg/m^3]
    density_2 : array_like or None
        Density of the wheel; None for the pinion's. [kg/m^3]
    bore_ratio_1 : array_like
        Bore over mean diameter of the pinion ``q1``, in ``[0, 1)``. [-]
    bore_ratio_2 : array_like
        Bore over mean diameter of the wheel ``q2``, in ``[0, 1)``. [-]

    Returns
    -------
    ndarray
        ``m_red``. [kg/mm]

    Raises
    ------
    ValueError
        If an input breaks the rule given above.
    """
    dm = positive(mean_diameter_1, "mean_diameter_1", "m")
    db = positive(base_diameter_1, "base_diameter_1", "m")
    u = positive(gear_ratio, "gear_ratio", "")
    rho1 = positive(density_1, "density_1", "kg/m^3")
    rho2 = rho1 if density_2 is None else positive(density_2, "density_2", "kg/m^3")
    q1 = as_float(bore_ratio_1, "bore_ratio_1")
    q2 = as_float(bore_ratio_2, "bore_ratio_2")
    require((q1 >= 0) & (q1 < 1), "bore_ratio_1", "in [0, 1)", q1)
    require((q2 >= 0) & (q2 < 1), "bore_ratio_2", "in [0, 1)", q2)
    reduced = (np.pi / 8.0) * (dm / db) ** 2 * dm**2 / (
        1.0 / ((1.0 - q1**4) * rho1) + 1.0 / ((1.0 - q2**4) * rho2 * u**2)
    )  # Eq. (30), kg/m
    return reduced * 1e-3  # kg/mm


def iso_dynamic_coefficients(total_contact_ratio):
    """The coefficients ``C_v1 ... C_v7`` of ISO 6336-1:2006 Method B.

    As functions of the total contact ratio ``eps_gamma`` (for spur gears
    ``eps_gamma = eps_alpha``):

    ======  =====================  ================================
    coeff.  1 < eps_gamma <= 2     eps_gamma > 2
    ======  =====================  ================================
    C_v1    0.32                   0.32
    C_v2    0.34                   0.57 / (eps_gamma - 0.3)
    C_v3    0.23                   0.096 / (eps_gamma - 1.56)
    C_v4    0.90                   (0.57 - 0.05 eps_gamma) / (eps_gamma - 1.44)
    C_v5    0.47                   0.47
    C_v6    0.47                   0.12 / (eps_gamma - 1.74)
    ======  =====================  ================================

    and ``C_v7 = 0.75`` for ``eps_gamma <= 1.5``, ``0.125 sin(pi (eps_gamma - 2))
    + 0.875`` for ``1.5 < eps_gamma <= 2.5``, 1 above.

    Parameters
    ----------
    total_contact_ratio : array_like
        ``eps_gamma = eps_alpha + eps_beta``, ``>= 1``. [-]

    Returns
    -------
    dict
        ``{"C_v1": ..., ..., "C_v7": ...}``, arrays. [-]

    Raises
    ------
    ValueError
        If ``total_contact_ratio`` is below 1.
    """
    eps = as_float(total_contact_ratio, "total_contact_ratio")
    require(eps >= 1, "total_contact_ratio", ">= 1", eps)
    high = eps > 2.0
    with np.errstate(divide="ignore", invalid="ignore"):
        coefficients = {
            "C_v1": np.full_like(eps, 0.32),
            "C_v2": np.where(high, 0.57 / (eps - 0.3), 0.34),
            "C_v3": np.where(high, 0.096 / (eps - 1.56), 0.23),
            "C_v4": np.where(high, (0.57 - 0.05 * eps) / (eps - 1.44), 0.90),
            "C_v5": np.full_like(eps, 0.47),
            "C_v6": np.where(high, 0.12 / (eps - 1.74), 0.47),
            "C_v7": np.where(eps <= 1.5, 0.75, np.where(eps <= 2.5, 0.125 * np.sin(np.pi * (eps - 2.0)) + 0.875, 1.0)),
        }
    return coefficients


@dataclass(frozen=True)
class IsoDynamicFactor:
    """Result of :func:`iso_6336_dynamic_factor` (ISO 6336-1:2006 Method B).

    Convention: ``kv`` **multiplies the load (Kv >= 1)**: ``W_d = K_v W``
    (above resonance it may fall below 1).

    Attributes
    ----------
    kv : float or ndarray
        Dynamic factor ``K_v``. [-]
    resonance_ratio : float or ndarray
        ``N = n1 / n_E1``. [-]
    resonance_speed_rpm : float or ndarray
        Resonance running speed of the pinion ``n_E1``. [rpm]
    regime : str or ndarray of str
        ``"subcritical"`` (``N <= N_S``), ``"main resonance"``
        (``N_S < N <= 1.15``), ``"intermediate"`` (``1.15 < N < 1.5``) or
        ``"supercritical"`` (``N >= 1.5``).
    lower_resonance_limit : float or ndarray
        ``N_S``, the lower end of the main resonance range. [-]
    inputs : dict
        The inputs used, SI or the standard's units, units in the keys.
    derived : dict
        Intermediate values: specific load, single stiffness, effective
        deviations, ``B_p``, ``B_f``, ``B_k`` and ``C_v1 ... C_v7``.
    """

    kv: float | np.ndarray
    resonance_ratio: float | np.ndarray
    resonance_speed_rpm: float | np.ndarray
    regime: str | np.ndarray
    lower_resonance_limit: float | np.ndarray
    inputs: dict
    derived: dict

    def to_dict(self) -> dict:
        """A JSON-ready dict (floats or lists; units in the keys)."""

        def plain(value):
            if isinstance(value, np.ndarray):
                return value.tolist()
            if isinstance(value, np.generic):
                return value.item()
            return value

        return {
            "kv": plain(self.kv),
            "kv_convention": "multiplies the load (Kv >= 1): W_d = Kv W",
            "resonance_ratio": plain(self.resonance_ratio),
            "resonance_speed_rpm": plain(self.resonance_speed_rpm),
            "regime": plain(self.regime),
            "lower_resonance_limit": plain(self.lower_resonance_limit),
            "inputs": {key: plain(value) for key, value in self.inputs.items()},
            "derived": {key: plain(value) for key, value in self.derived.items()},
        }


def iso_6336_dynamic_factor(
    speed_rpm,
    teeth_1,
    teeth_2,
    mesh_stiffness,
    face_width,
    tangential_load,
    base_pitch_deviation,
    profile_form_deviation,
    transverse_contact_ratio,
    *,
    reduced_mass=None,
    inertia_1=None,
    inertia_2=None,
    base_radius_1=None,
    base_radius_2=None,
    single_stiffness=None,
    tip_relief=0.0,
    application_factor=1.0,
    overlap_ratio=0.0,
    running_in_pitch=0.0,
    running_in_profile=0.0,
):
    """Dynamic factor ``K_v`` of ISO 6336-1:2006, Method B, for an external gear pair.

    Implements ISO 6336-1:2006 clause 6 (equation numbers as cited by the
    public implementations named in the module docstring):

    * resonance running speed of the pinion (Eq. (6)),
      ``n_E1 = 30000/(pi z1) sqrt(c_gamma_alpha / m_red)`` rpm, with
      ``c_gamma_alpha`` in N/(mm um) and ``m_red`` in kg/mm (so that
      ``sqrt(c/m)`` is ``1e-3`` times the natural frequency in rad/s, and
      ``n_E1`` the speed at which the mesh frequency ``z1 n1/60`` meets it);
      ``m_red`` from the inertias (:func:`iso_reduced_mass`) or given;
    * resonance ratio ``N = n1 / n_E1`` (Eq. (9));
    * lower limit of the main resonance range (Eqs. (11), (12)),
      ``N_S = 0.5 + 0.35 sqrt(F_t K_A / b / 100)`` for
      ``F_t K_A / b < 100 N/mm``, else ``N_S = 0.85``;
    * ``B_p = c' f_pb,eff / (K_A F_t / b)``, ``B_f = c' f_f_alpha,eff /
      (K_A F_t / b)``, ``B_k = |1 - c' C_a / (K_A F_t / b)|`` (Eqs. (15)-(17)),
      with ``f_eff = f - y`` (Eqs. (18), (19), running-in allowance ``y``,
      0 by default, the effective deviation not below 0);
    * subcritical, ``N <= N_S`` (Eqs. (13), (14)):
      ``K_v = N K + 1``, ``K = C_v1 B_p + C_v2 B_f + C_v3 B_k``;
    * main resonance, ``N_S < N <= 1.15`` (Eq. (20)):
      ``K_v = C_v1 B_p + C_v2 B_f + C_v4 B_k + 1``;
    * supercritical, ``N >= 1.5`` (Eq. (21)):
      ``K_v = C_v5 B_p + C_v6 B_f + C_v7``;
    * intermediate, ``1.15 < N < 1.5`` (Eq. (22)): linear in ``N`` between
      the values at ``N = 1.15`` and ``N = 1.5``,
      ``K_v = K_v(1.5) + (K_v(1.15) - K_v(1.5)) (1.5 - N) / 0.35``;

    with ``C_v1 ... C_v7`` from :func:`iso_dynamic_coefficients`.  ``K_v``
    is not clamped: in the supercritical range it may be below 1.

    Convention: **multiplies the load (Kv >= 1)**: ``W_d = K_v W``.

    Parameters
    ----------
    speed_rpm : array_like
        Pinion speed ``n1``, ``>= 0``. [rpm]
    teeth_1 : array_like
        Number of teeth of the pinion ``z1``, ``> 0``. [-]
    teeth_2 : array_like
        Number of teeth of the wheel ``z2``, ``> 0`` (recorded; the
        reduced mass carries the wheel). [-]
    mesh_stiffness : array_like
        Mean mesh stiffness per unit face width ``c_gamma_alpha``, ``> 0``
        (:func:`gearlib.stiffness_iso.iso_mesh_stiffness`; about 20 for
        steel spur gears). [N/(mm um)]
    face_width : array_like
        Face width ``b``, ``> 0``. [m]
    tangential_load : array_like
        Nominal transverse tangential load at the reference circle ``F_t``,
        ``> 0``. [N]
    base_pitch_deviation : array_like
        Transverse base pitch deviation ``f_pb`` (the larger of the two
        gears), ``>= 0``; see :func:`iso_1328_pitch_deviation`. [um]
    profile_form_deviation : array_like
        Profile form deviation ``f_f_alpha`` (the larger of the two gears),
        ``>= 0``; see :func:`iso_1328_profile_deviation`. [um]
    transverse_contact_ratio : array_like
        ``eps_alpha``, ``>= 1``. [-]
    reduced_mass : array_like or None
        ``m_red`` per unit face width, ``> 0``; None to compute it from
        ``inertia_1``, ``inertia_2``, ``base_radius_1``, ``base_radius_2``
        (give either, not both). [kg/mm]
    inertia_1, inertia_2 : array_like or None
        Polar mass moments of inertia of pinion and wheel. [kg m^2]
    base_radius_1, base_radius_2 : array_like or None
        Base radii of pinion and wheel (``r cos(alpha)``). [m]
    single_stiffness : array_like or None
        Single stiffness ``c'``, ``> 0``; None for
        ``c_gamma_alpha / (0.75 eps_alpha + 0.25)``, the inverse of
        ISO 6336-1:2006 Eq. (91). [N/(mm um)]
    tip_relief : array_like
        Tip relief ``C_a``, ``>= 0``; 0 for none (then ``B_k = 1``). [um]
    application_factor : array_like
        Application factor ``K_A``, ``> 0``. [-]
    overlap_ratio : array_like
        ``eps_beta``, ``>= 0``; 0 for spur gears, so ``eps_gamma = eps_alpha``. [-]
    running_in_pitch : array_like
        Running-in allowance ``y_p`` of the base pitch deviation, ``>= 0``;
        0 (no running-in) by default. [um]
    running_in_profile : array_like
        Running-in allowance ``y_f`` of the profile form deviation,
        ``>= 0``; 0 by default. [um]

    Returns
    -------
    IsoDynamicFactor
        ``kv``, ``resonance_ratio``, ``resonance_speed_rpm``, ``regime``,
        ``lower_resonance_limit``, the ``inputs`` and the ``derived``
        values.

    Raises
    ------
    ValueError
        If a parameter breaks the rule given above (a negative speed, a
        face width of zero, ...), or the reduced mass is given both ways or
        neither.

    Warns
    -----
    ValidityWarning
        Where the pair runs in the main resonance range: the standard asks
        that it be avoided and Method B's value there is only a rough one
        (use Method A).

    Examples
    --------
    The report's gears (36/36 teeth, 8 DP, 1 in face, ``J = 0.02947 lbf in
    s^2``): ``m_red = 0.02273 kg/mm``; with ``c_gamma_alpha = 20``,
    ``n_E1 = 30000/(36 pi) sqrt(20/0.02273) = 7868 rpm``.
    """
    speed = non_negative(speed_rpm, "speed_rpm", "rpm", " (give the magnitude of the speed)")
    z1 = positive(teeth_1, "teeth_1", "")
    z2 = positive(teeth_2, "teeth_2", "")
    c_gamma = positive(mesh_stiffness, "mesh_stiffness", "N/(mm um)")
    b_m = positive(face_width, "face_width", "m")
    f_t = positive(tangential_load, "tangential_load", "N")
    f_pb = non_negative(base_pitch_deviation, "base_pitch_deviation", "um")
    f_fa = non_negative(profile_form_deviation, "profile_form_deviation", "um")
    eps_alpha = as_float(transverse_contact_ratio, "transverse_contact_ratio")
    require(eps_alpha >= 1, "transverse_contact_ratio", ">= 1", eps_alpha)
    eps_beta = non_negative(overlap_ratio, "overlap_ratio", "")
    c_a = non_negative(tip_relief, "tip_relief", "um")
    k_a = positive(application_factor, "application_factor", "")
    y_p = non_negative(running_in_pitch, "running_in_pitch", "um")
    y_f = non_negative(running_in_profile, "running_in_profile", "um")

    geometry = (inertia_1, inertia_2, base_radius_1, base_radius_2)
    if reduced_mass is not None:
        if any(g is not None for g in geometry):
            raise ValueError(
                "reduced_mass must be given alone or computed from inertia_1, inertia_2, base_radius_1 and "
                "base_radius_2; got both"
            )
        m_red = positive(reduced_mass, "reduced_mass", "kg/mm")
    else:
        if any(g is None for g in geometry):
            names = ("inertia_1", "inertia_2", "base_radius_1", "base_radius_2")
            missing = [n for n, g in zip(names, geometry) if g is None]
            raise ValueError(
                "reduced_mass, or inertia_1, inertia_2, base_radius_1 and base_radius_2 together, must be given; "
                f"missing {', '.join(missing)}"
            )
        m_red = iso_reduced_mass(inertia_1, inertia_2, base_radius_1, base_radius_2, b_m)

    if single_stiffness is None:
        c_single = c_gamma / (0.75 * eps_alpha + 0.25)  # inverse of Eq. (91)
    else:
        c_single = positive(single_stiffness, "single_stiffness", "N/(mm um)")

    n_e1 = 30000.0 / (np.pi * z1) * np.sqrt(c_gamma / m_red)  # Eq. (6), rpm
    ratio = speed / n_e1  # Eq. (9)
    line_load = f_t * k_a / (b_m * 1e3)  # F_t K_A / b, N/mm
    n_s = np.where(line_load < 100.0, 0.5 + 0.35 * np.sqrt(line_load / 100.0), 0.85)  # Eqs. (11), (12)

    f_pb_eff = np.maximum(f_pb - y_p, 0.0)  # Eq. (18)
    f_fa_eff = np.maximum(f_fa - y_f, 0.0)  # Eq. (19)
    b_p = c_single * f_pb_eff / line_load  # Eq. (15)
    b_f = c_single * f_fa_eff / line_load  # Eq. (16)
    b_k = np.abs(1.0 - c_single * c_a / line_load)  # Eq. (17)

    cv = iso_dynamic_coefficients(eps_alpha + eps_beta)
    k_sub = cv["C_v1"] * b_p + cv["C_v2"] * b_f + cv["C_v3"] * b_k  # Eq. (13)
    kv_sub = ratio * k_sub + 1.0  # Eq. (14)
    kv_main = cv["C_v1"] * b_p + cv["C_v2"] * b_f + cv["C_v4"] * b_k + 1.0  # Eq. (20)
    kv_super = cv["C_v5"] * b_p + cv["C_v6"] * b_f + cv["C_v7"]  # Eq. (21)
    kv_inter = kv_super + (kv_main - kv_super) * (ISO_SUPERCRITICAL_LOWER - ratio) / (
        ISO_SUPERCRITICAL_LOWER - ISO_MAIN_RESONANCE_UPPER
    )  # Eq. (22)

    sub = ratio <= n_s
    main = ~sub & (ratio <= ISO_MAIN_RESONANCE_UPPER)
    inter = ~sub & ~main & (ratio < ISO_SUPERCRITICAL_LOWER)
    kv = np.select([sub, main, inter], [kv_sub, kv_main, kv_inter], kv_super)
    regime = np.select([sub, main, inter], list(ISO_REGIMES[:3]), ISO_REGIMES[3])
    warn_unless_valid(
        ~main,
        "the gear pair runs in the main resonance range of ISO 6336-1 (N_S < N <= 1.15), which the standard "
        "asks to avoid; Method B's K_v there is only a rough value (use Method A) (resonance ratio N shown)",
        ratio,
    )

    inputs = {
        "speed_rpm": float_or_array(speed),
        "teeth_1": float_or_array(z1),
        "teeth_2": float_or_array(z2),
        "mesh_stiffness_N_per_mm_um": float_or_array(c_gamma),
        "single_stiffness_N_per_mm_um": float_or_array(c_single),
        "face_width_m": float_or_array(b_m),
        "tangential_load_N": float_or_array(f_t),
        "application_factor": float_or_array(k_a),
        "reduced_mass_kg_per_mm": float_or_array(m_red),
        "base_pitch_deviation_um": float_or_array(f_pb),
        "profile_form_deviation_um": float_or_array(f_fa),
        "running_in_pitch_um": float_or_array(y_p),
        "running_in_profile_um": float_or_array(y_f),
        "tip_relief_um": float_or_array(c_a),
        "transverse_contact_ratio": float_or_array(eps_alpha),
        "overlap_ratio": float_or_array(eps_beta),
    }
    derived = {
        "specific_load_N_per_mm": float_or_array(line_load),
        "effective_base_pitch_deviation_um": float_or_array(f_pb_eff),
        "effective_profile_form_deviation_um": float_or_array(f_fa_eff),
        "B_p": float_or_array(b_p),
        "B_f": float_or_array(b_f),
        "B_k": float_or_array(b_k),
        "total_contact_ratio": float_or_array(eps_alpha + eps_beta),
        **{name: float_or_array(value) for name, value in cv.items()},
    }
    regime = regime.item() if np.ndim(regime) == 0 else regime
    return IsoDynamicFactor(
        kv=float_or_array(kv),
        resonance_ratio=float_or_array(ratio),
        resonance_speed_rpm=float_or_array(n_e1),
        regime=regime,
        lower_resonance_limit=float_or_array(n_s),
        inputs=inputs,
        derived=derived,
    )
