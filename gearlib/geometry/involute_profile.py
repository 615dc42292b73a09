"""The involute profile: involute functions and the tooth along its involute (report §II.2, §II.3.1).

The involute function and its inverse (Eq. II.13), the involute's roll
angle, polar angle and points (Eqs. II.1-II.3), the pitch and base radii
(Eq. II.4), and the tooth's thickness, half angle, chordal thickness,
profile coordinates and load angle at any radius (Eqs. II.12-II.17).  Pure
functions in SI that broadcast over numpy arrays.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "involute",
    "inverse_involute",
    "pressure_angle_at_radius",
    "roll_angle",
    "involute_polar_angle",
    "involute_curve",
    "pitch_radius",
    "base_radius",
    "reference_tooth_thickness",
    "tooth_half_angle",
    "tooth_thickness",
    "chordal_thickness",
    "profile_point_coordinates",
    "load_angle",
]


# ---------------------------------------------------------------------------
# Involute functions (Eqs. II.1-II.3, II.13)
# ---------------------------------------------------------------------------


def involute(angle):
    """Involute function ``inv(x) = tan(x) - x``.

    Implements Eq. (II.13) of the report.

    Parameters
    ----------
    angle : array_like
        Pressure angle. [rad]

    Returns
    -------
    ndarray
        Involute polar angle. [rad]
    """
    angle = np.asarray(angle, dtype=float)
    return np.tan(angle) - angle  # Eq. (II.13)


def inverse_involute(value, *, tol: float = 1e-14, max_iter: int = 50):
    """Angle whose involute is ``value`` (Newton's method).

    Parameters
    ----------
    value : array_like
        Involute function value, ``>= 0``. [rad]

    Returns
    -------
    ndarray
        The pressure angle ``x`` with ``tan(x) - x == value``. [rad]
    """
    value = np.asarray(value, dtype=float)
    if np.any(value < 0) or not np.all(np.isfinite(value)):
        raise ValueError(f"inverse_involute needs finite values >= 0; got {value}")
    # Cube-root start from tan(x) - x ~ x**3 / 3 for small x, capped below pi/2.
    angle = np.minimum(np.cbrt(3.0 * value), 1.5)
    for _ in range(max_iter):
        step = (involute(angle) - value) / np.tan(angle) ** 2  # d inv/dx = tan^2
        step = np.where(angle > 0, step, 0.0)
        angle = np.clip(angle - step, 0.0, np.pi / 2 - 1e-9)
        if np.all(np.abs(step) < tol):
            break
    return angle


def pressure_angle_at_radius(radius, base_radius):
    """Pressure angle of an involute at a given radius, ``arccos(Rb / r)``.

    The report's Eq. (II.12) prints ``theta_i = arccos(Rp / Ri)``; that is
    undefined for points below the pitch circle.  The pressure angle at a
    profile point is ``arccos(Rb / Ri)`` (errata page).

    Parameters
    ----------
    radius : array_like
        Radius of the profile point, ``>= base_radius``. [m]
    base_radius : array_like
        Base circle radius. [m]

    Returns
    -------
    ndarray
        Pressure angle at ``radius``. [rad]
    """
    ratio = np.asarray(base_radius, dtype=float) / np.asarray(radius, dtype=float)
    return np.arccos(np.clip(ratio, -1.0, 1.0))


def roll_angle(radius, base_radius):
    """Roll angle of the involute at a given radius.

    Implements Eq. (II.2): the unwound string ``sqrt(r^2 - Rb^2)`` equals
    the base-circle arc ``Rb * beta``.

    Parameters
    ----------
    radius : array_like
        Radius of the involute point, ``>= base_radius``. [m]
    base_radius : array_like
        Base circle radius. [m]

    Returns
    -------
    ndarray
        Roll angle ``beta``. [rad]
    """
    radius = np.asarray(radius, dtype=float)
    return np.sqrt(np.maximum(radius**2 - base_radius**2, 0.0)) / base_radius  # Eq. (II.2)


def involute_polar_angle(radius, base_radius):
    """Polar angle of the involute point at a given radius.

    Implements Eq. (II.3) as derived from Eqs. (II.1)-(II.2):
    ``theta = beta - arctan(beta) = inv(arccos(Rb / r))``.  The printed
    Eq. (II.3) lost the minus sign between the two terms (errata page).

    Parameters
    ----------
    radius : array_like
        Radius of the involute point, ``>= base_radius``. [m]
    base_radius : array_like
        Base circle radius. [m]

    Returns
    -------
    ndarray
        Polar angle measured from the start of the involute on the base
        circle. [rad]
    """
    beta = roll_angle(radius, base_radius)
    return beta - np.arctan(beta)  # Eq. (II.3), with the minus sign restored


def involute_curve(base_radius, roll_angles):
    """Cartesian points of an involute unwound counter-clockwise from (Rb, 0).

    Parameters
    ----------
    base_radius : float
        Base circle radius. [m]
    roll_angles : array_like
        Roll angles ``beta`` of the points (Eq. II.2). [rad]

    Returns
    -------
    x, y : ndarray
        Coordinates of the involute points. [m]
    """
    beta = np.asarray(roll_angles, dtype=float)
    x = base_radius * (np.cos(beta) + beta * np.sin(beta))
    y = base_radius * (np.sin(beta) - beta * np.cos(beta))
    return x, y


# ---------------------------------------------------------------------------
# Radii and tooth thickness (Eq. II.4, II.12-II.17)
# ---------------------------------------------------------------------------


def pitch_radius(teeth, module):
    """Reference pitch radius ``Rp = z m / 2``.

    Parameters
    ----------
    teeth : array_like
        Number of teeth ``z``. [-]
    module : array_like
        Module ``m`` (pitch diameter per tooth; ``m = 1 / Pd``). [m]

    Returns
    -------
    ndarray
        Pitch radius. [m]
    """
    return np.asarray(teeth, dtype=float) * np.asarray(module, dtype=float) / 2.0


def base_radius(pitch_radius, pressure_angle):
    """Base circle radius ``Rb = Rp cos(phi)``.

    Implements Eq. (II.4).

    Parameters
    ----------
    pitch_radius : array_like
        Pitch radius ``Rp``. [m]
    pressure_angle : array_like
        Pressure angle ``phi`` at the pitch circle. [rad]

    Returns
    -------
    ndarray
        Base radius ``Rb``. [m]
    """
    return np.asarray(pitch_radius, dtype=float) * np.cos(pressure_angle)  # Eq. (II.4)


def reference_tooth_thickness(module, pressure_angle, profile_shift=0.0):
    """Circular tooth thickness on the reference pitch circle.

    ``t_p = m (pi/2 + 2 x tan(phi))`` for a gear generated by a rack with a
    profile shift ``x``; for ``x = 0`` it is half the circular pitch, as the
    report assumes in §II.3.1.

    Parameters
    ----------
    module : array_like
        Module. [m]
    pressure_angle : array_like
        Reference pressure angle. [rad]
    profile_shift : array_like
        Profile shift coefficient ``x``. [-]

    Returns
    -------
    ndarray
        Tooth thickness ``t_p`` along the pitch circle. [m]
    """
    return np.asarray(module, dtype=float) * (
        np.pi / 2.0 + 2.0 * np.asarray(profile_shift, dtype=float) * np.tan(pressure_angle)
    )


def tooth_half_angle(radius, pitch_radius, pitch_tooth_thickness, pressure_angle, base_radius):
    """Angle between the tooth centre line and the radius to a profile point.

    Implements Eq. (II.14): ``psi_i = t_p / (2 Rp) + inv(phi) - inv(theta_i)``
    with ``theta_i = arccos(Rb / Ri)`` (see :func:`pressure_angle_at_radius`).

    Parameters
    ----------
    radius : array_like
        Radius ``Ri`` of the profile point. [m]
    pitch_radius : float
        Pitch radius ``Rp``. [m]
    pitch_tooth_thickness : float
        Circular tooth thickness ``t_p`` at the pitch radius. [m]
    pressure_angle : float
        Pressure angle ``phi`` at the pitch radius. [rad]
    base_radius : float
        Base radius. [m]

    Returns
    -------
    ndarray
        Half angle ``psi_i``. [rad]
    """
    theta = pressure_angle_at_radius(radius, base_radius)
    return (
        pitch_tooth_thickness / (2.0 * pitch_radius) + involute(pressure_angle) - involute(theta)
    )  # Eq. (II.14)


def tooth_thickness(radius, pitch_radius, pitch_tooth_thickness, pressure_angle, base_radius):
    """Circular tooth thickness at any radius of the involute.

    Implements Eq. (II.12): ``t_i = 2 Ri [t_p / (2 Rp) + inv(phi) - inv(theta_i)]``.

    Parameters
    ----------
    radius : array_like
        Radius ``Ri`` of the profile point. [m]
    pitch_radius : float
        Pitch radius ``Rp``. [m]
    pitch_tooth_thickness : float
        Circular tooth thickness ``t_p`` at ``pitch_radius``. [m]
    pressure_angle : float
        Pressure angle at ``pitch_radius``. [rad]
    base_radius : float
        Base radius. [m]

    Returns
    -------
    ndarray
        Arc tooth thickness ``t_i`` at ``radius``. [m]
    """
    radius = np.asarray(radius, dtype=float)
    psi = tooth_half_angle(radius, pitch_radius, pitch_tooth_thickness, pressure_angle, base_radius)
    return 2.0 * radius * psi  # Eq. (II.12)


def chordal_thickness(radius, half_angle):
    """Chordal tooth thickness ``h_i = 2 Ri sin(psi_i)``.

    Implements Eq. (II.16).

    Parameters
    ----------
    radius : array_like
        Radius of the profile point. [m]
    half_angle : array_like
        Tooth half angle ``psi_i`` (Eq. II.14). [rad]

    Returns
    -------
    ndarray
        Chordal thickness. [m]
    """
    return 2.0 * np.asarray(radius, dtype=float) * np.sin(half_angle)  # Eq. (II.16)


def profile_point_coordinates(radius, half_angle):
    """Coordinates of a profile point in the tooth frame.

    Implements Eq. (II.17): ``X_i = Ri cos(psi_i)`` along the tooth centre
    line, ``Y_i = Ri sin(psi_i)`` across it (half the chordal thickness).

    Parameters
    ----------
    radius : array_like
        Radius of the profile point. [m]
    half_angle : array_like
        Tooth half angle ``psi_i``. [rad]

    Returns
    -------
    x, y : ndarray
        Radial (centre-line) and transverse coordinates. [m]
    """
    radius = np.asarray(radius, dtype=float)
    return radius * np.cos(half_angle), radius * np.sin(half_angle)  # Eq. (II.17)


def load_angle(radius, half_angle, base_radius):
    """Angle of the transmitted load to the normal of the tooth centre line.

    Implements Eq. (II.15), ``beta_i = theta_i - psi_i``.  The load acts
    along the profile normal, tangent to the base circle; it makes the
    local pressure angle ``theta_i`` with the tangent to the circle at the
    point, and that tangent is turned by ``psi_i`` from the transverse (Y)
    direction of the tooth.  So ``W cos(beta)`` bends the tooth and
    ``W sin(beta)`` compresses it, as Eq. (II.19) uses them.

    Parameters
    ----------
    radius : array_like
        Radius of the load point. [m]
    half_angle : array_like
        Tooth half angle ``psi_i`` at the load point. [rad]
    base_radius : float
        Base radius. [m]

    Returns
    -------
    ndarray
        Load angle ``beta_i``. [rad]
    """
    return pressure_angle_at_radius(radius, base_radius) - half_angle  # Eq. (II.15)
