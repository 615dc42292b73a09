"""The system of §III.1: inertias, shafts, damping, friction and the mesh stiffness curve; its load scaling.

The equations' matrices and generators, and what else every speed of a solve shares, are the system's
preparation (:attr:`GearSystem.preparation`, :mod:`gearlib.dynamics.preparation`).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass, field

import numpy as np

from .. import dynamics  # the package: its module settings are read at call time
from ..modal import ModalResult, inertia_matrix, natural_frequencies, stiffness_matrix
from .contact import sorted_thresholds
from .preparation import SystemPreparation


def shaft_damping(damping_ratio, shaft_stiffness, inertia_a, inertia_b):
    """Shaft damping coefficient ``C_s = 2 xi_s sqrt(K_s / (1/J_a + 1/J_b))``.

    Implements Eqs. (III.11)-(III.12).

    Parameters
    ----------
    damping_ratio : float
        Shaft damping ratio ``xi_s`` (report: 0.005). [-]
    shaft_stiffness : float
        Torsional stiffness. [N m/rad]
    inertia_a, inertia_b : float
        Inertias at the two ends. [kg m^2]

    Returns
    -------
    float
        [N m s/rad]
    """
    return 2.0 * damping_ratio * math.sqrt(shaft_stiffness / (1.0 / inertia_a + 1.0 / inertia_b))  # Eqs. (III.11)-(III.12)


def equivalent_mass(pinion_inertia, gear_inertia, base_radius_1, base_radius_2):
    """Equivalent mass of the gear pair along the line of action.

    ``m_e = J_1 J_2 / (R_b1^2 J_2 + R_b2^2 J_1)``: the two inertias reduced
    to their base circles and put in series. [kg]
    """
    return pinion_inertia * gear_inertia / (base_radius_1**2 * gear_inertia + base_radius_2**2 * pinion_inertia)


def mesh_damping(damping_ratio, mesh_stiffness, pinion_inertia, gear_inertia, base_radius_1, base_radius_2):
    """Mesh damping coefficient ``C_g = 2 xi sqrt(K_g m_e)``.

    Implements Eq. (III.13) re-derived: the printed
    ``2 xi [k_g R_b1^2 R_b2^2 J_1 J_2 / (R_b1^2 J_1 + R_b2^2 J_2)]^(1/2)`` has
    the units of N s m, not N s/m, and pairs each radius with the wrong
    inertia.  The critical damping of a spring ``K_g`` carrying the
    equivalent mass :func:`equivalent_mass` is ``2 sqrt(K_g m_e)``.

    Parameters
    ----------
    damping_ratio : float
        Mesh damping ratio ``xi`` (report: 0.03-0.17, §III.3 uses 0.10). [-]
    mesh_stiffness : float
        Average mesh stiffness (Eq. II.41), every pair in mesh
        (:attr:`MeshStiffnessCurve.mean`). [N/m]
    pinion_inertia, gear_inertia : float
        ``J_1``, ``J_2``. [kg m^2]
    base_radius_1, base_radius_2 : float
        ``R_b1``, ``R_b2``. [m]

    Returns
    -------
    float
        [N s/m]
    """
    return 2.0 * damping_ratio * math.sqrt(mesh_stiffness * equivalent_mass(pinion_inertia, gear_inertia, base_radius_1, base_radius_2))


# ---------------------------------------------------------------------------
# Mesh stiffness over one period
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class MeshStiffnessCurve:
    """A periodic mesh stiffness: ``n`` equal intervals over one mesh cycle, and its tooth pairs.

    Interval ``j`` covers the cycle fraction ``[j/n, (j+1)/n)``, where the
    reference pair a moves from A (fraction 0) towards C.

    Parameters
    ----------
    stiffness : ndarray, shape (n,)
        Mesh stiffness in each interval, ``> 0``: the sum of the pairs in
        mesh.  It sets the average stiffness (Eq. II.41), hence the modal
        analysis and the mesh damping (Eq. III.13), and the back-side
        contact force. [N/m]
    pair_stiffness : ndarray, shape (P, n) or None
        Stiffness ``k_i`` of each tooth pair that can be in mesh at once
        (``P`` from 1 to 3; rows a, b, ...), ``>= 0``, zero where the pair is
        out of mesh; each column sums to ``stiffness``.  None: the mesh acts
        as one pair of stiffness ``stiffness``. [N/m]
    pair_separation : ndarray, shape (P, n) or None
        Separation ``e_i`` of each pair: both teeth's profile deviations at its
        contact position summed, positive where material is removed; the pair
        touches only while the mesh deflection exceeds it (see
        :mod:`gearlib.dynamics.contact`).  Ignored where the pair is out of
        mesh.  None: zero for every pair (perfect involutes).  Needs
        ``pair_stiffness``. [m]

    Raises
    ------
    ValueError
        For a curve that is not 1-D with at least 4 finite positive values,
        pair arrays of another shape than (P, n) with P in 1..3, a negative or
        non-finite pair stiffness, pair stiffnesses that do not sum to
        ``stiffness``, or a non-finite separation.
    """

    stiffness: np.ndarray
    pair_stiffness: np.ndarray | None = None
    pair_separation: np.ndarray | None = None

    def __post_init__(self):
        k = np.asarray(self.stiffness, dtype=float)
        if k.ndim != 1 or k.size < 4:
            raise ValueError(f"mesh stiffness must be a 1-D curve over one mesh period with at least 4 values; got shape {k.shape}")
        if not np.all(np.isfinite(k)) or np.any(k <= 0):
            raise ValueError(f"mesh stiffness must be > 0 everywhere; got minimum {np.nanmin(k)} N/m")
        object.__setattr__(self, "stiffness", k)
        if self.pair_stiffness is not None:
            object.__setattr__(self, "pair_stiffness", _pair_array("pair_stiffness", self.pair_stiffness, k.size))
            pk = self.pair_stiffness
            if not np.all(np.isfinite(pk)) or np.any(pk < 0):
                bad = pk[~(np.isfinite(pk) & (pk >= 0))][0]
                raise ValueError(f"pair_stiffness must be finite and >= 0 N/m (0 where a pair is out of mesh); got {bad:.6g}")
            mismatch = np.abs(pk.sum(axis=0) - k) / k
            if mismatch.max() > PAIR_SUM_TOLERANCE:
                j = int(np.argmax(mismatch))
                raise ValueError(f"pair_stiffness must sum to the mesh stiffness in every interval (relative {PAIR_SUM_TOLERANCE:g}); "
                                 f"got {pk[:, j].sum():.6g} N/m against {k[j]:.6g} N/m in interval {j}")
        if self.pair_separation is not None:
            if self.pair_stiffness is None:
                raise ValueError("pair_separation needs pair_stiffness (which pair each separation belongs to); got pair_stiffness None")
            e = _pair_array("pair_separation", self.pair_separation, k.size)
            if e.shape != self.pair_stiffness.shape:
                raise ValueError(f"pair_separation must have the shape of pair_stiffness {self.pair_stiffness.shape}; got {e.shape}")
            if not np.all(np.isfinite(e)):
                raise ValueError(f"pair_separation must be finite; got {e[~np.isfinite(e)][0]} m")
            object.__setattr__(self, "pair_separation", e)

    @classmethod
    def from_cycle(cls, cycle) -> "MeshStiffnessCurve":
        """The curve of a :class:`gearlib.mesh.MeshCycle`, pair by pair.

        Every pair in mesh enters with its separation (the cycle's profile
        deviations): whether it touches is then decided by the dynamics.  The
        pairs are :attr:`gearlib.mesh.MeshCycle.in_mesh_pair_stiffness`, so
        :attr:`mean` is the cycle's
        :attr:`~gearlib.mesh.MeshCycle.mean_mesh_stiffness`, the mean a
        case's ``[mesh] stiffness`` sets.  With zero deviations every pair in
        mesh is loaded and the curve is the loaded pairs' one.
        """
        return cls(cycle.in_mesh_stiffness, cycle.in_mesh_pair_stiffness, np.where(cycle.in_mesh, cycle.pair_separation, 0.0))

    @classmethod
    def rectangular(cls, double: float, single: float, double_fraction: float, intervals: int = 121) -> "MeshStiffnessCurve":
        """A rectangular wave: ``double`` over the first ``double_fraction`` of the cycle, then ``single``. [N/m]"""
        if not 0.0 <= double_fraction <= 1.0:
            raise ValueError(f"double_fraction must be within [0, 1]; got {double_fraction}")
        fraction = np.arange(intervals) / intervals
        return cls(np.where(fraction < double_fraction, double, single))

    @classmethod
    def constant(cls, stiffness: float, intervals: int = 121) -> "MeshStiffnessCurve":
        """A constant stiffness (no parametric excitation). [N/m]"""
        return cls(np.full(intervals, float(stiffness)))

    @property
    def intervals(self) -> int:
        """Number of intervals ``n``."""
        return self.stiffness.size

    @functools.cached_property
    def mean(self) -> float:
        """Average stiffness over the cycle (Eq. II.41). [N/m]"""
        return float(self.stiffness.mean())

    @property
    def pairs(self) -> int:
        """Number of pair rows ``P`` (1 when the curve has no pair stiffness). [-]"""
        return 1 if self.pair_stiffness is None else self.pair_stiffness.shape[0]

    @property
    def contact_stiffness(self) -> np.ndarray:
        """``k_i`` of each pair for the contact law, shape (P, n): ``pair_stiffness``, or the curve as one pair. [N/m]"""
        return self.stiffness[None, :] if self.pair_stiffness is None else self.pair_stiffness

    @property
    def contact_separation(self) -> np.ndarray:
        """``e_i`` of each pair for the contact law, shape (P, n): ``pair_separation``, or zeros. [m]"""
        return np.zeros((self.pairs, self.intervals)) if self.pair_separation is None else self.pair_separation

    def pair_damping(self, mesh_damping: float) -> np.ndarray:
        """Each pair's share ``c_i = C_g k_i / K_g`` of the mesh damping ``C_g`` [N s/m], shape (P, n). [N s/m]

        In proportion to the pairs' stiffnesses in each interval, so that with
        every pair in mesh in contact the damping is ``C_g`` (Eq. III.13) as
        for the whole mesh.
        """
        return mesh_damping * (self.contact_stiffness / self.stiffness[None, :])

    @functools.cached_property
    def thresholds(self) -> np.ndarray:
        """Each interval's in-mesh separations, ascending, ``+inf`` padded, shape (n, P): the mode thresholds. [m]"""
        return sorted_thresholds(self.contact_stiffness, self.contact_separation)

    def scaled(self, factor: float) -> "MeshStiffnessCurve":
        """The same stiffness with every separation times ``factor`` (the solver's load scaling). [-]"""
        if self.pair_separation is None:
            return self
        return MeshStiffnessCurve(self.stiffness, self.pair_stiffness, self.pair_separation * factor)


PAIR_SUM_TOLERANCE = 1e-9
"""Largest relative difference between the pair stiffnesses' sum and the mesh stiffness. [-]"""
MAX_PAIRS = 3
"""Most tooth pairs in mesh at once (contact ratio below 3). [-]"""


def _pair_array(name: str, value, intervals: int) -> np.ndarray:
    """``value`` as a float array of shape (P, intervals) with P in 1..MAX_PAIRS, or a one-line ValueError naming ``name``."""
    array = np.asarray(value, dtype=float)
    if array.ndim != 2 or not 1 <= array.shape[0] <= MAX_PAIRS or array.shape[1] != intervals:
        raise ValueError(f"{name} must have shape (P, {intervals}) with P from 1 to {MAX_PAIRS} pairs in mesh; got {array.shape}")
    return array


# ---------------------------------------------------------------------------
# The system
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class GearSystem:
    """Motor, two gears, load, two shafts, damping, friction and backlash.

    Parameters
    ----------
    pinion_base_radius, gear_base_radius : float
        ``R_b1``, ``R_b2``. [m]
    pinion_teeth : int
        Teeth of the driving gear; the mesh frequency is ``z1 n / 60``. [-]
    motor_inertia, pinion_inertia, gear_inertia, load_inertia : float
        ``J_M``, ``J_1``, ``J_2``, ``J_L``. [kg m^2]
    input_shaft_stiffness, output_shaft_stiffness : float
        ``K_s1``, ``K_s2``. [N m/rad]
    mesh : MeshStiffnessCurve
        Mesh stiffness over one mesh period.
    transmitted_load : float
        Static load along the line of action, ``W = T_M / R_b1``. [N]
    mesh_damping_ratio : float
        ``xi`` of Eq. (III.13), within [0, 1). [-]
    shaft_damping_ratio : float
        ``xi_s`` of Eqs. (III.11)-(III.12), within [0, 1). [-]
    backlash : float
        Normal backlash ``B_h``, ``>= 0``. [m]
    friction : tuple of ndarray or None
        ``(a_1, a_2)``: friction torque on the pinion and on the gear per unit
        load, in each interval.  Each shape (P, n), per unit load of each pair
        (:func:`pair_friction_factors`: a pair that has let go carries no
        friction), or shape (n,), per unit mesh load (:func:`friction_factors`,
        the load shared by stiffness). [m]
    roll_angles : ndarray or None
        Pinion roll angle of pair a at the start of each interval. [rad]
    tooth_path : tuple or None
        ``(roll_a, roll_b, in_mesh_b)`` to follow one pair from A to D.
    """

    pinion_base_radius: float
    gear_base_radius: float
    pinion_teeth: int
    motor_inertia: float
    pinion_inertia: float
    gear_inertia: float
    load_inertia: float
    input_shaft_stiffness: float
    output_shaft_stiffness: float
    mesh: MeshStiffnessCurve
    transmitted_load: float
    mesh_damping_ratio: float = 0.10
    shaft_damping_ratio: float = 0.005
    backlash: float = 0.0
    friction: tuple | None = field(default=None, repr=False)
    roll_angles: np.ndarray | None = field(default=None, repr=False)
    tooth_path: tuple | None = field(default=None, repr=False)

    def __post_init__(self):
        inertia_matrix(self.motor_inertia, self.pinion_inertia, self.gear_inertia, self.load_inertia)  # validates
        for name in ("pinion_base_radius", "gear_base_radius", "input_shaft_stiffness", "output_shaft_stiffness", "transmitted_load"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"{name} must be finite and > 0; got {value}")
        teeth = self.pinion_teeth
        if isinstance(teeth, bool) or not np.isfinite(teeth) or teeth < 1 or int(teeth) != teeth:
            raise ValueError(f"pinion_teeth must be a whole number >= 1; got {teeth}")
        for name in ("mesh_damping_ratio", "shaft_damping_ratio"):
            value = getattr(self, name)
            if not 0.0 <= value < 1.0:
                raise ValueError(f"{name} must be within [0, 1); got {value}")
        if not np.isfinite(self.backlash) or self.backlash < 0:
            raise ValueError(f"backlash must be >= 0 m; got {self.backlash}")
        if self.mesh.pair_separation is not None:
            in_mesh = self.mesh.pair_stiffness > 0
            lowest = float(self.mesh.pair_separation[in_mesh].min()) if in_mesh.any() else 0.0
            if lowest < -self.backlash:
                raise ValueError(f"pair_separation must be >= -backlash ({-self.backlash:.6g} m) for every pair in mesh, so that the "
                                 f"drive flanks let go before the back flanks strike; got {lowest:.6g} m")
        if self.friction is not None:
            a1, a2 = (np.asarray(a, dtype=float) for a in self.friction)
            shapes = ((self.mesh.intervals,), (self.mesh.pairs, self.mesh.intervals))
            if a1.shape not in shapes or a2.shape != a1.shape:
                raise ValueError(f"friction factors must each have shape {shapes[0]} (per unit mesh load) or {shapes[1]} "
                                 f"(per unit load of each pair); got {a1.shape} and {a2.shape}")
            if not (np.all(np.isfinite(a1)) and np.all(np.isfinite(a2))):
                raise ValueError("friction factors must be finite; got NaN or infinite values")
            object.__setattr__(self, "friction", (a1, a2))

    # -- built from gearlib objects ----------------------------------------
    @classmethod
    def from_pair(
        cls,
        pair,
        transmitted_load: float,
        *,
        motor_inertia: float,
        load_inertia: float,
        input_shaft_stiffness: float,
        output_shaft_stiffness: float,
        pinion_inertia: float | None = None,
        gear_inertia: float | None = None,
        mesh_stiffness=None,
        lubrication=None,
        mesh_damping_ratio: float = 0.10,
        shaft_damping_ratio: float = 0.005,
        backlash: float | None = None,
        positions: int = 121,
        **mesh_options,
    ) -> "GearSystem":
        """A system around a :class:`gearlib.geometry.GearPair`.

        Parameters
        ----------
        pair : GearPair
            The gears.
        transmitted_load : float
            Static load along the line of action. [N]
        motor_inertia, load_inertia : float
            [kg m^2]
        input_shaft_stiffness, output_shaft_stiffness : float
            [N m/rad]
        pinion_inertia, gear_inertia : float or None
            Default: as the gears give them, else the pitch-diameter disc. [kg m^2]
        mesh_stiffness : None, float, MeshStiffnessCurve or array_like
            None computes the curve (:func:`gearlib.mesh.mesh_cycle`); a
            number is a constant stiffness [N/m]; an array is a curve over
            one period.
        lubrication : dict or None
            Options for :func:`gearlib.lubrication.lubrication_cycle`
            (with ``speed_rpm``) to include friction; None for none.
        backlash : float or None
            Normal backlash; default the pair's. [m]
        positions : int
            Intervals per mesh period. [-]
        **mesh_options
            Passed to :func:`gearlib.mesh.mesh_cycle`.
        """
        from ..lubrication import lubrication_cycle
        from ..mesh import mesh_cycle
        from ..shafts import gear_inertia as default_inertia

        cycle = mesh_cycle(pair, transmitted_load, positions=positions, **mesh_options)
        if mesh_stiffness is None:
            curve = MeshStiffnessCurve.from_cycle(cycle)
        elif isinstance(mesh_stiffness, MeshStiffnessCurve):
            curve = mesh_stiffness
        elif np.ndim(mesh_stiffness) == 0:
            curve = MeshStiffnessCurve.constant(float(mesh_stiffness), positions)
        else:
            curve = MeshStiffnessCurve(np.asarray(mesh_stiffness, dtype=float))
        friction = None
        if lubrication is not None:
            options = dict(lubrication)
            lub = lubrication_cycle(cycle, options.pop("speed_rpm"), **options)
            if curve.intervals != positions:
                friction = None
            elif curve.pair_separation is not None and curve.pairs == lub.in_mesh.shape[0]:
                friction = pair_friction_factors(lub)  # each pair's, while it touches
            else:
                friction = friction_factors(lub, cycle)
        return cls(
            pinion_base_radius=pair.pinion.base_radius,
            gear_base_radius=pair.gear.base_radius,
            pinion_teeth=pair.pinion.teeth,
            motor_inertia=motor_inertia,
            pinion_inertia=default_inertia(pair.pinion) if pinion_inertia is None else pinion_inertia,
            gear_inertia=default_inertia(pair.gear) if gear_inertia is None else gear_inertia,
            load_inertia=load_inertia,
            input_shaft_stiffness=input_shaft_stiffness,
            output_shaft_stiffness=output_shaft_stiffness,
            mesh=curve,
            transmitted_load=transmitted_load,
            mesh_damping_ratio=mesh_damping_ratio,
            shaft_damping_ratio=shaft_damping_ratio,
            backlash=pair.normal_backlash if backlash is None else backlash,
            friction=friction,
            roll_angles=cycle.roll_angle if curve.intervals == positions else None,
            tooth_path=(
                cycle.roll_angle,
                cycle.pair_positions[1] / pair.pinion.base_radius,
                cycle.in_mesh[1],
            ) if curve.intervals == positions else None,
        )

    # -- derived ------------------------------------------------------------
    @property
    def base_radius_ratio(self) -> float:
        """``rho = R_b1 / R_b2``. [-]"""
        return self.pinion_base_radius / self.gear_base_radius

    @property
    def input_torque(self) -> float:
        """``T_M = W R_b1``. [N m]"""
        return self.transmitted_load * self.pinion_base_radius

    @property
    def equivalent_mass(self) -> float:
        """Equivalent mass along the line of action. [kg]"""
        return equivalent_mass(self.pinion_inertia, self.gear_inertia, self.pinion_base_radius, self.gear_base_radius)

    @functools.cached_property
    def mesh_damping(self) -> float:
        """``C_g`` (Eq. III.13 re-derived), with the average stiffness. [N s/m]"""
        return mesh_damping(self.mesh_damping_ratio, self.mesh.mean, self.pinion_inertia, self.gear_inertia, self.pinion_base_radius, self.gear_base_radius)

    @functools.cached_property
    def shaft_dampings(self) -> tuple[float, float]:
        """``C_s1``, ``C_s2`` (Eqs. III.11-III.12). [N m s/rad]"""
        return (
            shaft_damping(self.shaft_damping_ratio, self.input_shaft_stiffness, self.motor_inertia, self.pinion_inertia),
            shaft_damping(self.shaft_damping_ratio, self.output_shaft_stiffness, self.load_inertia, self.gear_inertia),
        )

    def modal(self, mesh_stiffness: float | None = None) -> ModalResult:
        """Natural frequencies and critical speeds with the average (or given) mesh stiffness (§III.2)."""
        k = self.mesh.mean if mesh_stiffness is None else mesh_stiffness
        return natural_frequencies(
            inertia_matrix(self.motor_inertia, self.pinion_inertia, self.gear_inertia, self.load_inertia),
            stiffness_matrix(self.input_shaft_stiffness, self.output_shaft_stiffness, k, self.pinion_base_radius, self.gear_base_radius),
            self.pinion_teeth,
        )

    def mesh_period(self, speed_rpm: float) -> float:
        """Mesh period ``60 / (z1 n)``. [s]"""
        if not math.isfinite(speed_rpm) or speed_rpm <= 0:
            raise ValueError(f"speed_rpm must be > 0; got {speed_rpm}")
        period = 60.0 / (self.pinion_teeth * speed_rpm)
        if not math.isfinite(period):
            raise ValueError(f"speed_rpm must be > 0 and large enough for a finite mesh period 60 / (z1 n); got {speed_rpm}")
        return period

    def lowest_speed_rpm(self) -> float:
        """The lowest pinion speed :meth:`substeps` admits (:data:`gearlib.dynamics.MAX_SUBSTEPS_PER_INTERVAL`). [rpm]"""
        samples = self._highest_natural_frequency * dynamics.SAMPLES_PER_PERIOD_OF_HIGHEST_MODE
        return 60.0 * samples / (self.pinion_teeth * self.mesh.intervals * dynamics.MAX_SUBSTEPS_PER_INTERVAL)

    def substeps(self, speed_rpm: float) -> int:
        """Substeps per interval: at least 20 samples per period of the highest mode.

        Raises
        ------
        ValueError
            When that needs more than :data:`MAX_SUBSTEPS_PER_INTERVAL`: the
            highest natural frequency (with the largest mesh stiffness) is
            too far above the mesh frequency.  The message names the inertia
            and stiffness that set the highest mode and the lowest speed the
            cap admits.
        """
        highest = self._highest_natural_frequency
        period = self.mesh_period(speed_rpm)
        interval = period / self.mesh.intervals
        needed = interval * highest * dynamics.SAMPLES_PER_PERIOD_OF_HIGHEST_MODE
        if not needed <= dynamics.MAX_SUBSTEPS_PER_INTERVAL:  # also NaN
            lowest_speed = speed_rpm * needed / dynamics.MAX_SUBSTEPS_PER_INTERVAL
            raise ValueError(
                f"at {speed_rpm:.4g} rpm the highest natural frequency {highest:.3g} Hz ({self._highest_mode_source()}) "
                f"over a mesh period of {period:.3g} s ({self.mesh.intervals} intervals of {interval:.3g} s) would need "
                f"{needed:.3g} substeps per interval ({dynamics.SAMPLES_PER_PERIOD_OF_HIGHEST_MODE} per period of the highest mode; "
                f"at most {dynamics.MAX_SUBSTEPS_PER_INTERVAL}, gearlib.dynamics.MAX_SUBSTEPS_PER_INTERVAL): check the inertias and "
                f"stiffnesses, or run at {lowest_speed:.3g} rpm or faster"
            )
        return max(1, math.ceil(interval * highest * dynamics.SAMPLES_PER_PERIOD_OF_HIGHEST_MODE))

    @functools.cached_property
    def _highest_natural_frequency(self) -> float:
        """Highest natural frequency with the largest mesh stiffness (sets the substeps). [Hz]"""
        return float(self.modal(float(self.mesh.stiffness.max())).natural_frequencies[-1])

    def _highest_mode_source(self) -> str:
        """The inertia and the spring with the largest ``k / J``: what sets the highest mode, in words."""
        k_g = float(self.mesh.stiffness.max())
        rb1, rb2 = self.pinion_base_radius, self.gear_base_radius
        springs = {
            "input shaft stiffness": (self.input_shaft_stiffness, "N m/rad"),
            "output shaft stiffness": (self.output_shaft_stiffness, "N m/rad"),
            "mesh stiffness": (k_g, "N/m"),
        }
        pairs = [
            ("motor inertia", self.motor_inertia, "input shaft stiffness", 1.0),
            ("pinion inertia", self.pinion_inertia, "input shaft stiffness", 1.0),
            ("pinion inertia", self.pinion_inertia, "mesh stiffness", np.square(rb1)),
            ("gear inertia", self.gear_inertia, "mesh stiffness", np.square(rb2)),
            ("gear inertia", self.gear_inertia, "output shaft stiffness", 1.0),
            ("load inertia", self.load_inertia, "output shaft stiffness", 1.0),
        ]
        with np.errstate(over="ignore", invalid="ignore"):
            ratio = np.nan_to_num([np.float64(springs[spring][0]) * arm / inertia for _, inertia, spring, arm in pairs], nan=np.inf)
        name, inertia, spring, _ = pairs[int(np.argmax(ratio))]
        value, unit = springs[spring]
        return f"set by the {name} {inertia:.3g} kg m^2 on the {spring} {value:.3g} {unit}"

    def static_deflection(self) -> float:
        """Mesh deflection under the static load with the average stiffness. [m]"""
        return self.transmitted_load / self.mesh.mean

    @functools.cached_property
    def preparation(self) -> SystemPreparation:
        """The speed-independent parts of its solves (:class:`gearlib.dynamics.preparation.SystemPreparation`):
        generators, their eigenbasis, the static contact modes and state, the pair laws.

        The system is their one owner: the preparation is made the first time a
        solve needs it and kept with the (frozen) system, so that every speed of a
        sweep shares it, and each part in it is computed once.  It is no field:
        equality, ``repr`` and :func:`dataclasses.replace` (which makes a new
        system, with a preparation of its own) ignore it.
        """
        return SystemPreparation(self)


def pair_friction_factors(lubrication) -> tuple[np.ndarray, np.ndarray]:
    """Friction torques per unit load of each tooth pair, on the pinion and the gear.

    Each pair's friction torque is its coefficient times its own load times
    its arm, signed as in
    :meth:`gearlib.lubrication.LubricationCycle.friction_torques`, so that a
    pair that has let go (a relieved tip, ``x <= e_i``) carries none.  With
    every pair in mesh touching and sharing the load by stiffness (perfect
    involutes), the sum over the pairs is :func:`friction_factors`' torque.

    Returns
    -------
    a1, a2 : ndarray, shape (P, n)
        Torque on the pinion and on the gear per newton of each pair's load. [m]
    """
    signed = np.where(lubrication.in_mesh, lubrication.friction_coefficient, 0.0) * np.sign(lubrication.sliding_velocity)
    return -(signed * lubrication.arm_pinion), signed * lubrication.arm_gear


def friction_factors(lubrication, cycle) -> tuple[np.ndarray, np.ndarray]:
    """Friction torques per unit dynamic mesh load, on the pinion and the gear.

    The dynamic load divides between the pairs in mesh in proportion to their
    stiffness (equal deflection); each pair's friction torque is then its
    coefficient times its load times its arm, signed as in
    :meth:`gearlib.lubrication.LubricationCycle.friction_torques`.

    Returns
    -------
    a1, a2 : ndarray, shape (n,)
        Torque on the pinion and on the gear per newton of mesh load. [m]
    """
    pairs = np.where(cycle.loaded, cycle.pair_stiffness, 0.0)
    share = pairs / pairs.sum(axis=0)
    return tuple((share * per_pair).sum(axis=0) for per_pair in pair_friction_factors(lubrication))


# ---------------------------------------------------------------------------
# Magnitudes of a system: its static state, its scales and its load scale
# ---------------------------------------------------------------------------


def static_state(system: GearSystem) -> np.ndarray:
    """Equilibrium under the mean loads, ``[y, y', 1]`` (7 values) [m, m/s, -]: the average stiffness and the mean friction.

    Starting a transient here leaves the lightly damped shaft modes nearly
    at rest, since the friction torques' mean is already balanced.  (Computed
    once per system, :attr:`GearSystem.preparation`; a copy is returned.)
    """
    return system.preparation.static_state.copy()


def state_scales(system: GearSystem, speed_rpm: float) -> np.ndarray:
    """Typical magnitudes of the state's six entries at ``speed_rpm``, the scales of the solver's convergence tests.

    y [m]: the static state's (plus a thousandth of the static deflection); y' [m/s]: those times the mesh
    frequency ``2 pi / T`` [rad/s].  A distance between two states in these scales (the largest entry of their
    difference over them) is how :mod:`gearlib.study` tells orbits apart.

    Returns
    -------
    ndarray, shape (6,)
    """
    y0 = system.preparation.static_magnitudes
    omega = 2 * np.pi / system.mesh_period(speed_rpm)
    return np.concatenate([y0, y0 * omega])


def solver_load_scale(system: GearSystem) -> float:
    """The factor the solvers divide the load by: 1, or the power of two that brings the transmitted load into
    :data:`gearlib.dynamics.LOAD_SCALING_RANGE`. [-]

    Raises
    ------
    ValueError
        Where the backlash divided by it is not finite.
    """
    low, high = dynamics.LOAD_SCALING_RANGE
    load = system.transmitted_load
    if low <= load <= high:
        return 1.0
    exponent = int(np.clip(round(math.log2(load / math.sqrt(low * high))), -1000, 1000))
    scale = 2.0**exponent
    if not np.isfinite(system.backlash / scale):
        raise ValueError(f"backlash {system.backlash:.3g} m and transmitted_load {load:.3g} N are too far apart for double precision")
    return scale


def load_scaled(system: GearSystem) -> tuple:
    """``(load_scale, solved)``: :func:`solver_load_scale` [-], and the system the solvers solve: its load and backlash
    divided by it, its separations scaled with them (the system itself where the scale is 1)."""
    load_scale = solver_load_scale(system)
    if load_scale == 1.0:
        return load_scale, system
    return load_scale, dataclasses.replace(system, transmitted_load=system.transmitted_load / load_scale,
                                           backlash=system.backlash / load_scale, mesh=system.mesh.scaled(1.0 / load_scale))
