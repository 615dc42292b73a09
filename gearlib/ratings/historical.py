"""The empirical dynamic factors the report compares its simulation with (§III.4): the AGMA factors of Ross (1927,
Eq. III.17) and Wellauer (1959, Eq. III.18), and Buckingham's dynamic load (Eqs. III.19-III.23).

The formulas are defined in ft/min, in, lbf and psi; they take SI and convert inside.  The two AGMA factors
**divide the load** (``W_d = W / K_v``, :func:`gearlib.ratings.load_multiplier`); Buckingham's formula gives the
dynamic load itself.
"""

from __future__ import annotations

import numpy as np

from ..geometry import INCH
from ..lubrication import LBF
from . import BUCKINGHAM_ACCELERATION_CONSTANT, LBF_PER_IN, LBF_S2_PER_IN, ROSS_CONSTANT
from .common import feet_per_minute, non_negative, positive


# ---------------------------------------------------------------------------
# AGMA 1927 (Ross) and 1959 (Wellauer): Eqs. (III.17), (III.18)
# ---------------------------------------------------------------------------


def agma_ross_factor(pitch_line_velocity):
    """The AGMA 1927 dynamic factor of A. A. Ross, ``K_v = 78 / (78 + sqrt(v))``.

    Implements Eq. (III.17) of the report, with ``v`` the pitch line
    velocity in ft/min (converted here from m/s).

    Convention: **divides the load (Kv < 1)**: the dynamic load is
    ``W_d = W / K_v``.  ``K_v = 1`` at rest and falls with speed.  Use
    :func:`load_multiplier` with ``"divides"`` for ``W_d / W``.

    Parameters
    ----------
    pitch_line_velocity : array_like
        Pitch line velocity ``v``, ``>= 0``. [m/s]

    Returns
    -------
    ndarray
        ``K_v``, in ``(0, 1]``. [-]

    Raises
    ------
    ValueError
        If ``pitch_line_velocity`` is negative or not finite.

    Examples
    --------
    ``v = 1178.1 ft/min`` (the report's gears at 1000 rpm):
    ``78 / (78 + 34.32) = 0.6944``, a dynamic load of ``1/0.6944 = 1.440 W``.
    """
    v_fpm = feet_per_minute(pitch_line_velocity)
    return ROSS_CONSTANT / (ROSS_CONSTANT + np.sqrt(v_fpm))  # Eq. (III.17), v in ft/min


def agma_wellauer_factor(pitch_line_velocity):
    """The AGMA 1959 high-precision factor of E. J. Wellauer, ``K_v = sqrt(78 / (78 + sqrt(v)))``.

    Implements Eq. (III.18) of the report, with ``v`` in ft/min (converted
    here from m/s).  It is the square root of the Ross factor
    (:func:`agma_ross_factor`), for gears of higher precision.

    Convention: **divides the load (Kv < 1)**: ``W_d = W / K_v``.

    Parameters
    ----------
    pitch_line_velocity : array_like
        Pitch line velocity ``v``, ``>= 0``. [m/s]

    Returns
    -------
    ndarray
        ``K_v``, in ``(0, 1]``. [-]

    Raises
    ------
    ValueError
        If ``pitch_line_velocity`` is negative or not finite.
    """
    v_fpm = feet_per_minute(pitch_line_velocity)
    return np.sqrt(ROSS_CONSTANT / (ROSS_CONSTANT + np.sqrt(v_fpm)))  # Eq. (III.18), v in ft/min


# ---------------------------------------------------------------------------
# Buckingham: Eqs. (III.19)-(III.23)
# ---------------------------------------------------------------------------


def buckingham_effective_mass(inertia_1, inertia_2, pitch_radius_1, pitch_radius_2):
    """Buckingham's effective mass of a gear pair at the pitch line.

    The ``m`` of Eq. (III.23), which the report calls "the effective mass
    of the gears" (§III.4).  Derivation: let ``x = R1 theta1 - R2 theta2``
    be the relative displacement of the two pitch circles along the pitch
    line, and ``f`` the tooth force at the pitch line, pushing the gears
    apart.  Then ``J1 theta1'' = -f R1`` and ``J2 theta2'' = f R2``, so

    ``x'' = -f (R1^2/J1 + R2^2/J2) = -f (1/m1 + 1/m2)``, ``m_i = J_i / R_i^2``,

    i.e. the pair acts on the tooth force as one mass in series,

    ``m = m1 m2 / (m1 + m2)``.

    Buckingham reduces the inertias to the pitch radii because his loads
    are tangential loads at the pitch line; ISO 6336-1 reduces them to the
    base radii, along the line of action (:func:`iso_reduced_mass`).

    Parameters
    ----------
    inertia_1 : array_like
        Polar mass moment of inertia of gear 1 (with what turns with it), ``> 0``. [kg m^2]
    inertia_2 : array_like
        Polar mass moment of inertia of gear 2, ``> 0``. [kg m^2]
    pitch_radius_1 : array_like
        Pitch radius of gear 1 ``R1``, ``> 0``. [m]
    pitch_radius_2 : array_like
        Pitch radius of gear 2 ``R2``, ``> 0``. [m]

    Returns
    -------
    ndarray
        Effective mass ``m``. [kg]

    Raises
    ------
    ValueError
        If an input is not positive and finite.

    Examples
    --------
    The report's gears, ``J = 0.02947 lbf in s^2``, ``R = 2.25 in``:
    ``m_i = 0.02947 / 2.25^2 = 0.005821 lbf s^2/in`` and
    ``m = m_i / 2 = 0.002911 lbf s^2/in = 0.5097 kg``.
    """
    j1 = positive(inertia_1, "inertia_1", "kg m^2")
    j2 = positive(inertia_2, "inertia_2", "kg m^2")
    r1 = positive(pitch_radius_1, "pitch_radius_1", "m")
    r2 = positive(pitch_radius_2, "pitch_radius_2", "m")
    m1 = j1 / r1**2
    m2 = j2 / r2**2
    return m1 * m2 / (m1 + m2)


def buckingham_deformation_factor(profile_error, youngs_modulus_1, youngs_modulus_2, tooth_form_constant=0.111):
    """Buckingham's deformation factor ``C = k e E1 E2 / (E1 + E2)``.

    Implements Eq. (III.22), ``C = 0.111 e E1 E2 / (E1 + E2)``, with the
    tooth form constant ``k`` as a parameter.  The printed 0.111 is
    Buckingham's value for **20 deg full-depth** teeth (14.5 deg full depth:
    0.107; 20 deg stub: 0.115; see :data:`BUCKINGHAM_TOOTH_FORM_CONSTANTS`).

    ``C`` is the load per unit face width that deflects a pair of teeth by
    the effective profile error ``e``: the pair's deflection under a load
    ``w`` per unit face is ``w (1/E1 + 1/E2) / k``.  So ``k`` is a pure
    number and the formula holds in any consistent units; Buckingham quotes
    ``e`` in in, ``E`` in psi and ``C`` in lbf per inch of face width
    (``1 lbf/in = 175.127 N/m``).  Here everything is SI and ``C`` is in
    newtons per metre of face width.

    Parameters
    ----------
    profile_error : array_like
        Effective profile error ``e`` of the pair (Buckingham's "error in
        action", both gears together), ``>= 0``. [m]
    youngs_modulus_1 : array_like
        Young's modulus of gear 1 ``E1``, ``> 0``. [Pa]
    youngs_modulus_2 : array_like
        Young's modulus of gear 2 ``E2``, ``> 0``. [Pa]
    tooth_form_constant : array_like
        Buckingham's constant ``k``, ``> 0``; 0.111 as printed. [-]

    Returns
    -------
    ndarray
        Deformation factor ``C``, load per unit face width. [N/m]

    Raises
    ------
    ValueError
        If an input breaks the rule given above.

    Examples
    --------
    Steel on steel (``E = 30e6 psi``), ``e = 0.0005 in``:
    ``C = 0.111 x 0.0005 x 15e6 = 832.5 lbf/in = 1.458e5 N/m``.
    """
    error = non_negative(profile_error, "profile_error", "m")
    e1 = positive(youngs_modulus_1, "youngs_modulus_1", "Pa")
    e2 = positive(youngs_modulus_2, "youngs_modulus_2", "Pa")
    k = positive(tooth_form_constant, "tooth_form_constant", "")
    return k * error * e1 * e2 / (e1 + e2)  # Eq. (III.22); unit-free in k


def buckingham_dynamic_load(
    transmitted_load,
    pitch_line_velocity,
    face_width,
    pitch_radius_1,
    pitch_radius_2,
    effective_mass,
    deformation_factor,
):
    """Buckingham's dynamic tooth load ``W_d = W + sqrt(f_a (2 f_2 - f_a))``.

    Implements Eqs. (III.19)-(III.23) of the report, in the report's (and
    Buckingham's) units inside; inputs and output are SI::

        f_1 = 0.00025 [(R1 + R2) / (R1 R2)] m V^2     (III.23)
        f_2 = F C + W                                 (III.21)
        f_a = f_1 f_2 / (f_1 + f_2)                   (III.20)
        W_d = W + [f_a (2 f_2 - f_a)]^(1/2)           (III.19)

    with ``R`` in in, ``m`` in lbf s^2/in, ``V`` in ft/min, ``F`` in in,
    ``C`` in lbf/in (per inch of face), ``W`` and the ``f`` in lbf.
    ``f_1`` is the load that accelerates the effective mass, ``f_2`` the
    load that deforms the teeth by the error plus the transmitted load,
    and ``f_a`` the acceleration load the two allow together.  The result
    is the dynamic load itself, so no convention applies: ``W_d / W >= 1``
    is what :func:`load_multiplier` gives for the factors.

    Units of Eq. (III.23).  With ``v = V/5`` in in/s (1 ft/min = 0.2 in/s),
    ``f_1 = (0.00025 x 25) m v^2 (1/R1 + 1/R2) = m v^2 (1/R1 + 1/R2) / 160``:
    a mass times a squared velocity over a length, i.e. a force, with a
    pure number 1/160.  The printed form is therefore dimensionally
    consistent; its constant 0.00025 is tied to ft/min, inches and a mass
    in **lbf s^2/in** (not pounds mass: with ``m`` in lbm the load would be
    386 times too large).  The printed form is kept, converting the SI
    inputs into those units.

    Parameters
    ----------
    transmitted_load : array_like
        Transmitted load ``W``, Buckingham's tangential load at the pitch
        line, ``> 0``. [N]
    pitch_line_velocity : array_like
        Pitch line velocity ``V``, ``>= 0``. [m/s]
    face_width : array_like
        Face width ``F``, ``> 0``. [m]
    pitch_radius_1 : array_like
        Pitch radius of gear 1 ``R1``, ``> 0``. [m]
    pitch_radius_2 : array_like
        Pitch radius of gear 2 ``R2``, ``> 0``. [m]
    effective_mass : array_like
        Effective mass ``m`` at the pitch line (:func:`buckingham_effective_mass`), ``> 0``. [kg]
    deformation_factor : array_like
        Deformation factor ``C`` per unit face width
        (:func:`buckingham_deformation_factor`), ``>= 0``. [N/m]

    Returns
    -------
    ndarray
        Dynamic load ``W_d``, ``>= W``. [N]

    Raises
    ------
    ValueError
        If an input breaks the rule given above (for example a face width
        of zero).

    Examples
    --------
    The report's gears at 5000 rpm (``V = 5890.5 ft/min``), ``W = 1000 cos 20
    = 939.7 lbf``, ``F = 1 in``, ``m = 0.002911 lbf s^2/in``,
    ``C = 832.5 lbf/in`` (``e = 0.0005 in``): ``f_1 = 0.00025 x 0.8889 x
    0.002911 x 5890.5^2 = 22.4 lbf``, ``f_2 = 1772.2 lbf``,
    ``f_a = 22.2 lbf``, ``W_d = 939.7 + 279.4 = 1219 lbf = 1.297 W``.
    """
    w = positive(transmitted_load, "transmitted_load", "N") / LBF  # lbf
    v = feet_per_minute(pitch_line_velocity)  # ft/min
    f = positive(face_width, "face_width", "m") / INCH  # in
    r1 = positive(pitch_radius_1, "pitch_radius_1", "m") / INCH  # in
    r2 = positive(pitch_radius_2, "pitch_radius_2", "m") / INCH  # in
    m = positive(effective_mass, "effective_mass", "kg") / LBF_S2_PER_IN  # lbf s^2/in
    c = non_negative(deformation_factor, "deformation_factor", "N/m") / LBF_PER_IN  # lbf/in
    f1 = BUCKINGHAM_ACCELERATION_CONSTANT * ((r1 + r2) / (r1 * r2)) * m * v**2  # Eq. (III.23), lbf
    f2 = f * c + w  # Eq. (III.21), lbf
    fa = f1 * f2 / (f1 + f2)  # Eq. (III.20), lbf (f2 >= W > 0)
    dynamic = w + np.sqrt(fa * (2.0 * f2 - fa))  # Eq. (III.19), lbf
    return dynamic * LBF
