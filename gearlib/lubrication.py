"""Lubrication and friction (report §II.5).

Film thickness along the path of contact, the specific film thickness
``lambda`` and the lubrication regime, the friction coefficient models of
the report, and the friction torques that the dynamic model uses.

SI throughout; the empirical friction formulas are defined in inch-pound
units and convert inside, as each docstring says.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from .geometry import INCH, GearPair

LBF = 4.4482216152605
"""One pound-force in newtons. [N]"""

REYN = LBF / INCH**2
"""One reyn (lbf s/in^2) in Pa s. [Pa s]"""

RMS_PER_AA = 1.11
"""RMS roughness over arithmetic-average roughness (report §II.5.1). [-]"""

REGIMES = ("boundary", "mixed", "EHD", "hydrodynamic")
REGIME_LIMITS = (1.0, 5.0, 10.0)
"""Upper limits of lambda for boundary, mixed and EHD lubrication (report §II.5.1). [-]

The report gives boundary for lambda < 1, mixed for 1 < lambda < 5, EHD for
1 < lambda < 10 and hydrodynamic for lambda > 10.  Its mixed and EHD ranges
overlap; gearlib makes them consecutive: mixed 1-5, EHD 5-10.
"""

FRICTION_MODELS = ("buckingham", "benedict-kelley", "constant", "none")

BENEDICT_KELLEY_RANGE = (1.0, 2.0)
"""Range of lambda in which the Benedict-Kelley formula holds (report §II.5.2). [-]"""


class ValidityWarning(UserWarning):
    """A correlation is used outside the range where it was fitted."""


# ---------------------------------------------------------------------------
# Lubricants
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Lubricant:
    """A lubricant's properties at its working (inlet) temperature.

    Parameters
    ----------
    name : str
        Name.
    viscosity : float
        Dynamic viscosity at atmospheric pressure ``eta_0``. [Pa s]
    pressure_viscosity : float
        Barus pressure-viscosity coefficient ``alpha``. [1/Pa]
    temperature : float or None
        Temperature the values hold at. [degC]
    source : str
        Where the values come from.
    """

    name: str
    viscosity: float
    pressure_viscosity: float
    temperature: float | None = None
    source: str = ""

    def __post_init__(self):
        if not np.isfinite(self.viscosity) or self.viscosity <= 0:
            raise ValueError(f"viscosity must be > 0 Pa s; got {self.viscosity}")
        if not np.isfinite(self.pressure_viscosity) or self.pressure_viscosity < 0:
            raise ValueError(f"pressure_viscosity must be >= 0 1/Pa; got {self.pressure_viscosity}")


LUBRICANTS: dict[str, Lubricant] = {
    "mineral-gear-oil": Lubricant(
        name="heavy machine (mineral) oil at 60 degC",
        viscosity=34e-3,
        pressure_viscosity=20.5e-9,
        temperature=60.0,
        source="Stachowiak and Batchelor, Engineering Tribology, Table 2.3 ('heavy machine oil'), 60 degC",
    ),
    "synthetic-turbine-oil": Lubricant(
        name="synthetic turbine oil (MIL-PRF-23699 polyol ester) at 100 degC",
        viscosity=5.0e-6 * 930.0,
        pressure_viscosity=1.0e-8,
        temperature=100.0,
        source=(
            "MIL-PRF-23699F (1997) §1.1: nominal 5 cSt at 100 degC; density 930 kg/m^3 at 100 degC "
            "assumed (typical polyol ester); alpha = 1.0e-8 m^2/N for a formulated advanced ester near "
            "99 degC after Hamrock, Fundamentals of Fluid Film Lubrication, NASA RP-1255 (1991), "
            "recalled, not checked against the table"
        ),
    ),
}
"""Lubricant presets a case file can name (``[lubrication] oil = "..."``)."""

DEFAULT_LUBRICANT = "synthetic-turbine-oil"


def lubricant_preset(name: str) -> Lubricant:
    """A lubricant preset by name, with an error listing the valid names."""
    if name not in LUBRICANTS:
        raise ValueError(f"unknown oil preset {name!r}; valid presets: {', '.join(LUBRICANTS)}")
    return LUBRICANTS[name]


# ---------------------------------------------------------------------------
# Film thickness and regime (Eqs. II.56-II.57)
# ---------------------------------------------------------------------------


def _positive(name: str, value, allow_zero: bool = False):
    array = np.asarray(value, dtype=float)
    bad = (array < 0) if allow_zero else (array <= 0)
    if np.any(~np.isfinite(array)) or np.any(bad):
        rule = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{name} must be {rule}; got {value}")
    return array


def aa_roughness(roughness, kind: str = "AA"):
    """Arithmetic-average roughness from an AA or an RMS value.

    The report (§II.5.1) uses AA values and gives ``RMS = 1.11 AA``.

    Parameters
    ----------
    roughness : array_like
        Surface roughness, ``>= 0``. [m]
    kind : {"AA", "RMS"}
        What ``roughness`` is.

    Returns
    -------
    ndarray
        AA roughness. [m]
    """
    value = _positive("roughness", roughness, allow_zero=True)
    if kind == "AA":
        return value
    if kind == "RMS":
        return value / RMS_PER_AA
    raise ValueError(f"roughness kind must be 'AA' or 'RMS'; got {kind!r}")


def composite_roughness(roughness_1, roughness_2, kind: str = "AA"):
    """Composite roughness ``S'' = sqrt(S1^2 + S2^2)`` (AA).

    Implements Eq. (II.57).

    Parameters
    ----------
    roughness_1, roughness_2 : array_like
        Roughness of the two surfaces. [m]
    kind : {"AA", "RMS"}
        Whether the inputs are AA or RMS values; RMS is converted to AA.

    Returns
    -------
    ndarray
        Composite AA roughness. [m]
    """
    return np.hypot(aa_roughness(roughness_1, kind), aa_roughness(roughness_2, kind))  # Eq. (II.57)


def reduced_modulus(youngs_modulus_1, poisson_ratio_1, youngs_modulus_2, poisson_ratio_2):
    """Reduced modulus ``E'`` with ``2/E' = (1 - nu1^2)/E1 + (1 - nu2^2)/E2``. [Pa]"""
    return 2.0 / ((1 - poisson_ratio_1**2) / youngs_modulus_1 + (1 - poisson_ratio_2**2) / youngs_modulus_2)


def reduced_radius(radius_1, radius_2):
    """Reduced radius of curvature ``R = R1 R2 / (R1 + R2)`` of two convex profiles. [m]"""
    r1, r2 = np.asarray(radius_1, dtype=float), np.asarray(radius_2, dtype=float)
    return r1 * r2 / (r1 + r2)


DOWSON_HIGGINSON_RANGE = {"G": (1000.0, 5000.0), "W": (1e-5, 1e-3)}
"""Ranges of the material and load groups over which the formula was fitted. [-]"""

FILM_CHECK_SHARE = 0.1
"""Smallest share of the transmitted load whose film :func:`lubrication_cycle` checks against
:data:`DOWSON_HIGGINSON_RANGE`. [-]

A relieved tip eases its pair into and out of contact, so over a few
positions a pair carries a sliver of the load and its load group falls far
below the fitted range.  Such a pair's film hardly matters (``h ~ W^-0.13``,
and its friction force ``f W`` is a tenth of the mesh's at most), so the
check, and its warning, cover the pairs that carry at least a tenth.
"""


def _film_groups(viscosity, pressure_viscosity, rolling_velocity, reduced_radius, reduced_modulus, load_per_width):
    eta = _positive("viscosity", viscosity)
    alpha = _positive("pressure_viscosity", pressure_viscosity, allow_zero=True)
    u = _positive("rolling_velocity", rolling_velocity)
    r = _positive("reduced_radius", reduced_radius)
    e = _positive("reduced_modulus", reduced_modulus)
    w = _positive("load_per_width", load_per_width)
    return r, eta * u / (e * r), alpha * e, w / (e * r)


def check_film_validity(material_group, load_group, stacklevel: int = 3) -> None:
    """Warn when the Dowson-Higginson groups lie outside :data:`DOWSON_HIGGINSON_RANGE`."""
    g, w = np.asarray(material_group), np.asarray(load_group)
    (g_lo, g_hi), (w_lo, w_hi) = DOWSON_HIGGINSON_RANGE["G"], DOWSON_HIGGINSON_RANGE["W"]
    if g.size and (np.any(g < g_lo) or np.any(g > g_hi) or np.any(w < w_lo) or np.any(w > w_hi)):
        warnings.warn(
            f"Dowson-Higginson film thickness used outside its fitted range "
            f"(G = {g.min():.4g}-{g.max():.4g} for {g_lo:g}-{g_hi:g}, W = {w.min():.3g}-{w.max():.3g} for {w_lo:g}-{w_hi:g})",
            ValidityWarning,
            stacklevel=stacklevel,
        )


def minimum_film_thickness(viscosity, pressure_viscosity, rolling_velocity, reduced_radius, reduced_modulus, load_per_width, *, warn: bool = True):
    """Minimum EHD film thickness of a line contact (Dowson and Higginson).

    ``h_min = 2.65 R U^0.70 G^0.54 W^-0.13`` with ``U = eta_0 u / (E' R)``,
    ``G = alpha E'`` and ``W = w / (E' R)``, ``u`` the mean rolling
    (entrainment) velocity ``(u1 + u2)/2`` and ``w`` the load per unit
    length, after Dowson and Higginson, *Elasto-Hydrodynamic Lubrication*
    (1977), the report's reference [17].

    Validity: isothermal, fully flooded, Newtonian, smooth line contact,
    with the groups within :data:`DOWSON_HIGGINSON_RANGE`; outside it warns
    (:class:`ValidityWarning`).

    Parameters
    ----------
    viscosity : array_like
        Dynamic viscosity at atmospheric pressure ``eta_0``. [Pa s]
    pressure_viscosity : array_like
        Pressure-viscosity coefficient ``alpha``. [1/Pa]
    rolling_velocity : array_like
        Mean rolling velocity ``u``, ``> 0``. [m/s]
    reduced_radius : array_like
        Reduced radius of curvature ``R``. [m]
    reduced_modulus : array_like
        Reduced modulus ``E'``. [Pa]
    load_per_width : array_like
        Load per unit face width ``w``. [N/m]
    warn : bool
        Check the validity range.

    Returns
    -------
    ndarray
        Minimum film thickness. [m]
    """
    r, speed_group, material_group, load_group = _film_groups(
        viscosity, pressure_viscosity, rolling_velocity, reduced_radius, reduced_modulus, load_per_width
    )
    if warn:
        check_film_validity(material_group, load_group)
    return 2.65 * r * speed_group**0.70 * material_group**0.54 * load_group ** (-0.13)


def specific_film_thickness(film_thickness, composite_roughness):
    """Specific film thickness ``lambda = h_min / S''``.

    Implements Eq. (II.56).

    Parameters
    ----------
    film_thickness : array_like
        Minimum film thickness. [m]
    composite_roughness : array_like
        Composite AA roughness (Eq. II.57), ``> 0``. [m]

    Returns
    -------
    ndarray
        ``lambda``. [-]
    """
    return np.asarray(film_thickness, dtype=float) / _positive("composite_roughness", composite_roughness)  # Eq. (II.56)


def lubrication_regime(specific_film):
    """Lubrication regime for each ``lambda`` (report §II.5.1, see :data:`REGIME_LIMITS`).

    Parameters
    ----------
    specific_film : array_like
        Specific film thickness ``lambda``. [-]

    Returns
    -------
    ndarray of str
        ``"boundary"``, ``"mixed"``, ``"EHD"`` or ``"hydrodynamic"``.
    """
    index = np.digitize(np.asarray(specific_film, dtype=float), REGIME_LIMITS)
    return np.asarray(REGIMES)[index]


# ---------------------------------------------------------------------------
# Friction coefficient models (Eqs. II.58-II.59)
# ---------------------------------------------------------------------------


def friction_buckingham(sliding_velocity):
    """Buckingham's friction coefficient ``f = 0.05 exp(-0.125 Vs) + 0.002 sqrt(Vs)``.

    Implements Eq. (II.58).  Its constants assume ``Vs`` in in/s (report
    §II.5.2); the function takes m/s and converts.  It depends on the speed
    of sliding, not its sign; at the pitch point (``Vs = 0``) it gives its
    limit, 0.05.

    Parameters
    ----------
    sliding_velocity : array_like
        Sliding velocity. [m/s]

    Returns
    -------
    ndarray
        Friction coefficient. [-]
    """
    vs = np.abs(np.asarray(sliding_velocity, dtype=float)) / INCH  # in/s
    return 0.05 * np.exp(-0.125 * vs) + 0.002 * np.sqrt(vs)  # Eq. (II.58)


def buckingham_minimum() -> tuple[float, float]:
    """The smallest value of Buckingham's coefficient (Eq. II.58) and the sliding speed where it lies.

    ``df/dVs = -0.00625 exp(-0.125 Vs) + 0.001 / sqrt(Vs)`` vanishes once
    for ``Vs > 0``; below that speed the coefficient falls from its limit
    0.05 at ``Vs = 0``, above it it rises as ``0.002 sqrt(Vs)``.

    Returns
    -------
    sliding_velocity : float
        The sliding speed of the minimum. [m/s]
    coefficient : float
        The minimum friction coefficient. [-]
    """
    from scipy.optimize import brentq

    vs = brentq(lambda v: -0.00625 * np.exp(-0.125 * v) + 0.001 / np.sqrt(v), 1.0, 100.0, xtol=1e-12)  # in/s
    return vs * INCH, float(friction_buckingham(vs * INCH))


def friction_benedict_kelley(
    load,
    face_width,
    viscosity,
    sliding_velocity,
    rolling_velocity,
    *,
    min_sliding_velocity: float = INCH,
    specific_film=None,
):
    """Benedict and Kelley's friction coefficient, as the report prints it.

    Implements Eq. (II.59): ``f = 0.0127 log10(45.94 W / (F mu_0 Vs VR^2))``
    with its constants in the report's units: ``W`` in lb, ``F`` in in,
    ``mu_0`` in reyn (lbf s/in^2), ``Vs`` and ``VR`` in in/s.  The function
    takes SI and converts.  The report's 45.94 is Benedict and Kelley's
    3.17e8 (viscosity in cP) with the viscosity in reyn:
    3.17e8 x 1.4504e-7 reyn/cP = 45.98.  In their formula ``VR`` is the
    *sum* of the two rolling velocities, ``u1 + u2``.

    The formula grows without bound as ``Vs -> 0`` at the pitch point; below
    ``min_sliding_velocity`` the sliding speed is held at that value, so the
    coefficient keeps the value it has there.  A negative logarithm (very
    light load, fast sliding) gives 0.

    It holds for ``1 <= lambda <= 2`` (report §II.5.2); with
    ``specific_film`` given, values outside warn (:class:`ValidityWarning`).

    Parameters
    ----------
    load : array_like
        Normal load on the contact. [N]
    face_width : float
        Face width in contact. [m]
    viscosity : float
        Dynamic viscosity ``mu_0``. [Pa s]
    sliding_velocity : array_like
        Sliding velocity. [m/s]
    rolling_velocity : array_like
        Sum of the rolling velocities ``VR = u1 + u2``. [m/s]
    min_sliding_velocity : float
        Floor on the sliding speed, default 1 in/s. [m/s]
    specific_film : array_like or None
        ``lambda`` along the path, for the validity check. [-]

    Returns
    -------
    ndarray
        Friction coefficient. [-]
    """
    _positive("min_sliding_velocity", min_sliding_velocity)
    w = _positive("load", load, allow_zero=True) / LBF
    f_in = _positive("face_width", face_width) / INCH
    mu = _positive("viscosity", viscosity) / REYN
    vs = np.maximum(np.abs(np.asarray(sliding_velocity, dtype=float)), min_sliding_velocity) / INCH
    vr = _positive("rolling_velocity", rolling_velocity) / INCH
    if specific_film is not None:
        lam = np.asarray(specific_film, dtype=float)
        lo, hi = BENEDICT_KELLEY_RANGE
        if np.any(lam < lo) or np.any(lam > hi):
            warnings.warn(
                f"Benedict-Kelley friction (Eq. II.59) holds for {lo:g} <= lambda <= {hi:g}; "
                f"lambda here is {np.min(lam):.3g}-{np.max(lam):.3g}",
                ValidityWarning,
                stacklevel=2,
            )
    with np.errstate(divide="ignore"):
        argument = 45.94 * w / (f_in * mu * vs * vr**2)
        f = 0.0127 * np.log10(argument)  # Eq. (II.59)
    return np.where(w > 0, np.maximum(f, 0.0), 0.0)


def friction_constant(coefficient, shape=()):
    """A constant friction coefficient, broadcast to ``shape``. [-]"""
    if not np.isfinite(coefficient) or coefficient < 0:
        raise ValueError(f"friction_coefficient must be >= 0; got {coefficient}")
    return np.full(shape, float(coefficient))


def check_friction_model(model: str) -> str:
    """Return ``model`` if it is a known friction model, else raise listing them."""
    if model not in FRICTION_MODELS:
        raise ValueError(f"unknown friction_model {model!r}; valid models: {', '.join(FRICTION_MODELS)}")
    return model


# ---------------------------------------------------------------------------
# Along the mesh cycle
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class LubricationCycle:
    """Film, regime and friction of each tooth pair over one mesh cycle.

    Arrays have shape ``(P, n)``, one row per pair of the
    :class:`gearlib.mesh.MeshCycle` (pair a in row 0, the pairs ahead, b and
    for contact ratios of 2 or more c, below it) at the positions of the :class:`gearlib.mesh.MeshCycle` they come from.  Where a
    pair is out of mesh, its film thickness is NaN-free zero and its friction 0.

    Attributes
    ----------
    speed_rpm : float
        Pinion speed. [rpm]
    film_thickness : ndarray
        Minimum film thickness (Dowson-Higginson). [m]
    specific_film : ndarray
        ``lambda`` (Eq. II.56). [-]
    regime : ndarray of str
        Lubrication regime ("" out of mesh).
    friction_coefficient : ndarray
        Friction coefficient of the chosen model. [-]
    sliding_velocity : ndarray
        Sliding velocity, pinion over gear (Eq. II.11). [m/s]
    arm_pinion, arm_gear : ndarray
        Moment arms of the friction force about each gear centre: the
        profiles' radii of curvature (Eqs. II.8-II.10). [m]
    in_mesh : ndarray of bool
        Whether each pair is on the path of contact.
    static_load : ndarray
        The static loads of the pairs the coefficients were computed with. [N]
    cycle : gearlib.mesh.MeshCycle
        The mesh cycle this lubrication belongs to.
    """

    speed_rpm: float
    model: str
    lubricant: Lubricant
    composite_roughness: float
    film_thickness: np.ndarray
    specific_film: np.ndarray
    regime: np.ndarray
    friction_coefficient: np.ndarray
    sliding_velocity: np.ndarray
    arm_pinion: np.ndarray
    arm_gear: np.ndarray
    in_mesh: np.ndarray
    static_load: np.ndarray = field(repr=False)
    cycle: object = field(default=None, repr=False)

    def friction_torques(self, load=None):
        """Friction torques on the pinion and the gear for given pair loads.

        The friction force ``f W`` on a pair opposes the sliding of the
        pinion's flank over the gear's: on the pinion it acts against the
        sign of the sliding velocity, on the gear with it.  Its arm about
        each centre is that profile's radius of curvature.  Torques are
        positive in each gear's own sense of rotation, so both change sign
        at the pitch point: in the approach friction drives the pinion and
        brakes the gear, in the recess it brakes the pinion and drives the
        gear.  The coefficient stays the one computed with the static load;
        the torque is linear in the load passed in, so the dynamic model can
        call this with its dynamic loads.

        Parameters
        ----------
        load : array_like, shape (P, n), optional
            Loads of the pairs (a, b and c), as the cycle's rows; default the static loads. [N]

        Returns
        -------
        pinion, gear : ndarray, shape (n,)
            Friction torque on each gear. [N m]
        """
        w = self.static_load if load is None else np.asarray(load, dtype=float)
        force = np.where(self.in_mesh, self.friction_coefficient * w, 0.0) * np.sign(self.sliding_velocity)
        return -(force * self.arm_pinion).sum(axis=0), (force * self.arm_gear).sum(axis=0)

    def to_dict(self) -> dict:
        """The JSON ``lubrication`` object for pair a along the cycle (SI, units in the keys)."""
        return {
            "speed_rpm": self.speed_rpm,
            "friction_model": self.model,
            "oil": self.lubricant.name,
            "viscosity_Pa_s": self.lubricant.viscosity,
            "pressure_viscosity_per_Pa": self.lubricant.pressure_viscosity,
            "composite_roughness_m": self.composite_roughness,
            "film_thickness_m": self.film_thickness[0].tolist(),
            "lambda": self.specific_film[0].tolist(),
            "regime": self.regime[0].tolist(),
            "friction_coefficient": self.friction_coefficient[0].tolist(),
            "friction_torque_pinion_N_m": self.friction_torques()[0].tolist(),
            "friction_torque_gear_N_m": self.friction_torques()[1].tolist(),
        }


def lubrication_cycle(
    cycle,
    speed_rpm: float,
    *,
    lubricant: Lubricant | str = DEFAULT_LUBRICANT,
    roughness_pinion: float = 0.4e-6,
    roughness_gear: float = 0.4e-6,
    roughness_kind: str = "AA",
    model: str = "benedict-kelley",
    friction_coefficient: float = 0.05,
) -> LubricationCycle:
    """Film thickness, regime and friction over a mesh cycle.

    Parameters
    ----------
    cycle : gearlib.mesh.MeshCycle
        The mesh cycle (positions and static pair loads).
    speed_rpm : float
        Pinion speed, ``> 0``. [rpm]
    lubricant : Lubricant or str
        The oil, or the name of a preset in :data:`LUBRICANTS`.
    roughness_pinion, roughness_gear : float
        Surface roughness of each gear; default 0.4 um AA (16 uin), a
        ground gear. [m]
    roughness_kind : {"AA", "RMS"}
        Whether the roughness values are AA or RMS.
    model : {"buckingham", "benedict-kelley", "constant", "none"}
        Friction coefficient model.
    friction_coefficient : float
        Coefficient of the ``"constant"`` model. [-]

    Returns
    -------
    LubricationCycle
    """
    check_friction_model(model)
    oil = lubricant if isinstance(lubricant, Lubricant) else lubricant_preset(lubricant)
    _positive("speed_rpm", speed_rpm)
    pair: GearPair = cycle.pair
    in_mesh = cycle.in_mesh
    s = np.minimum(cycle.pair_positions, pair.end_of_contact)
    rc1, rc2 = pair.radii_of_curvature(s)
    vs = pair.sliding_velocity(s, speed_rpm)
    u = pair.rolling_velocity(s, speed_rpm)
    p, g = pair.pinion, pair.gear
    face = min(p.face_width, g.face_width)
    load = np.where(in_mesh, cycle.load, 0.0)
    film_load = np.maximum(load, 0.01 * cycle.transmitted_load)  # an unloaded pair still has a finite film
    e_red = reduced_modulus(p.youngs_modulus, p.poisson_ratio, g.youngs_modulus, g.poisson_ratio)
    radius = reduced_radius(rc1, rc2)
    h = minimum_film_thickness(oil.viscosity, oil.pressure_viscosity, u, radius, e_red, film_load / face, warn=False)
    loaded = in_mesh & (load > 0)
    carrying = loaded & (load >= FILM_CHECK_SHARE * cycle.transmitted_load)
    check_film_validity(np.full(carrying.sum(), oil.pressure_viscosity * e_red), (load / face / (e_red * radius))[carrying])
    roughness = float(composite_roughness(roughness_pinion, roughness_gear, roughness_kind))
    lam = specific_film_thickness(h, roughness)
    if model == "buckingham":
        f = friction_buckingham(vs)
    elif model == "benedict-kelley":
        f = friction_benedict_kelley(load, face, oil.viscosity, vs, 2.0 * u, specific_film=lam[loaded])
    elif model == "constant":
        f = friction_constant(friction_coefficient, vs.shape)
    else:
        f = np.zeros_like(vs)
    return LubricationCycle(
        speed_rpm=float(speed_rpm),
        model=model,
        lubricant=oil,
        composite_roughness=roughness,
        film_thickness=np.where(in_mesh, h, 0.0),
        specific_film=np.where(in_mesh, lam, 0.0),
        regime=np.where(in_mesh, lubrication_regime(lam), ""),
        friction_coefficient=np.where(in_mesh, f, 0.0),
        sliding_velocity=vs,
        arm_pinion=rc1,
        arm_gear=rc2,
        in_mesh=in_mesh,
        static_load=load,
        cycle=cycle,
    )


def friction_extremes(lub: LubricationCycle) -> dict:
    """Where one pair's friction coefficient is largest and smallest from A to D.

    Read on the positions the cycle was computed at (those a figure of the
    coefficient along the path draws, :meth:`gearlib.mesh.MeshCycle.along_path`),
    so a position is exact to one step of that grid.

    Parameters
    ----------
    lub : LubricationCycle
        The lubrication of one cycle.

    Returns
    -------
    dict
        ``largest`` and ``smallest``, the coefficients [-];
        ``largest_roll_deg``, the pinion roll angle of the largest [deg];
        ``largest_point``, the named point (A, B, P, C or D) within one grid
        step of it, or ``""``; ``smallest_roll_deg``, the roll angles of the
        smallest before P and after P [deg]; ``smallest_from_pitch_deg``, how
        far each lies from P (approach, recess) [deg]; ``smallest_sliding``,
        the sliding speed at the smallest [m/s]; ``at_ends``, the coefficients
        at A and at D [-]; ``pitch_roll_deg``, P's roll angle [deg];
        ``step_deg``, the grid step [deg].
    """
    cycle = lub.cycle
    pair = cycle.pair
    s, f = cycle.along_path(lub.friction_coefficient)
    _, vs = cycle.along_path(lub.sliding_velocity)
    roll = np.degrees(s / pair.pinion.base_radius)
    points = {k: float(np.degrees(v)) for k, v in pair.roll_angles.items()}
    pitch = points["P"]
    step = float(np.max(np.diff(roll)))
    k_max = int(np.argmax(f))
    named = min(points, key=lambda k: abs(points[k] - roll[k_max]))
    before, after = roll < pitch, roll >= pitch
    k_before = int(np.flatnonzero(before)[np.argmin(f[before])])
    k_after = int(np.flatnonzero(after)[np.argmin(f[after])])
    k_min = k_before if f[k_before] <= f[k_after] else k_after
    return {
        "largest": float(f[k_max]),
        "largest_roll_deg": float(roll[k_max]),
        "largest_point": named if abs(points[named] - roll[k_max]) <= step else "",
        "smallest": float(f[k_min]),
        "smallest_roll_deg": (float(roll[k_before]), float(roll[k_after])),
        "smallest_from_pitch_deg": (float(pitch - roll[k_before]), float(roll[k_after] - pitch)),
        "smallest_sliding": float(abs(vs[k_min])),
        "at_ends": (float(f[0]), float(f[-1])),
        "pitch_roll_deg": pitch,
        "step_deg": step,
    }
