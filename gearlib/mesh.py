"""Mesh stiffness, load sharing and static transmission error (report §II.4).

One mesh cycle is one base pitch of motion along the line of action.  The
*reference pair* ``a`` enters at A and moves to C = A + pb during the cycle;
the pairs ahead of it, ``b`` at ``s + pb`` and (for contact ratios of 2 or
more) ``c`` at ``s + 2 pb``, are in mesh while they are at or before D.  So
a cycle has ``P = 2`` rows of pairs below contact ratio 2 and ``P = 3``
from 2 up to 3 (:func:`pairs_per_cycle`).  For contact ratios in [1, 2),
A-B is double contact (a and b), B-C single (a alone); C-D, the second
double zone of Figure II.13, is where pair ``a`` is the pair ahead in the
next cycle.

The static contact law, pair by pair
------------------------------------
Pair ``i`` in mesh, with stiffness ``k_i = 1 / Q_i`` (Eq. II.49) and
separation ``e_i`` (its teeth's combined profile deviation along the line of
action, positive where material is removed, Eq. II.48, plus its spacing
error, Eq. II.47), carries

    W_i = k_i (delta - e_i)   where that is positive, else 0,

and the loaded static transmission error ``delta`` (Eq. II.42) is the root
of ``sum_i W_i(delta) = W`` (Eq. II.44).  The sum is piecewise linear and
increasing in ``delta``, so :func:`static_load_sharing` solves it exactly.
This is the static limit of the dynamic model's per-pair contact.

For two pairs both loaded it is the report's Eqs. (II.42)-(II.55),
re-derived: equal transmission error for both loaded pairs (Eq. II.50)

    Qa Wa + Ep_a = Qb Wb + Ep_b + Es_b,      Wa + Wb = W      (II.44, II.51)

gives

    Wa = (Qb W + Ep_b + Es_b - Ep_a) / (Qa + Qb)
    Wb = (Qa W + Ep_a - Ep_b - Es_b) / (Qa + Qb)

The printed Eqs. (II.51)-(II.52) put ``Wb`` inside the expression for ``Wa``
(and ``Wa`` in ``Wb``) and carry a stray ``E``; the solved form above reduces
to Eq. (II.55) without errors.  A share that comes out negative means that
pair does not touch: it carries nothing and the other pair carries ``W``;
the law above does that by itself, for any number of pairs.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._lazy import LazyModule
from ._checks import require
from .geometry import GearInputError, GearPair
from .plausibility import shown_apart
from .modification import ProfileModification, deviation_curve, pair_separation
from .stiffness import FILLET_ANGLE_DEG, ToothModel, pair_compliance

pd = LazyModule("pandas")  # tables only: pandas is imported where one is made

DEFAULT_POSITIONS = 121
"""Contact positions per mesh cycle, as in the report (§III.3.1). [-]"""

CONTACT_LOADS = ("transmitted", "shared")

CONTACT_RATIO_RANGE = (1.0, 3.0)
"""Contact ratios the mesh model covers, ``[1, 3)``: up to three pairs in contact. [-]"""

PAIR_LETTERS = "abc"
"""Names of the pairs of a cycle: the reference pair a and the pairs ahead, b and c."""

_ON_PATH = 1e-12
"""Relative slack at D: a pair exactly at D is still in mesh (the cycle's end points). [-]"""


def check_contact_ratio(pair: GearPair) -> float:
    """The pair's contact ratio, if the mesh model covers it: ``1 <= ratio < 3``. [-]

    Raises
    ------
    GearInputError
        ``contact_ratio`` outside ``[1, 3)``.
    """
    ratio = pair.contact_ratio
    low, high = CONTACT_RATIO_RANGE
    if not low <= ratio < high:
        raise GearInputError(
            "contact_ratio",
            f"must be within [{low:g}, {high:g}) (at most three tooth pairs in contact); got {shown_apart(ratio, low if ratio < low else high)}",
        )
    return ratio


def pairs_per_cycle(pair: GearPair) -> int:
    """Rows ``P`` of a mesh cycle: the reference pair and every pair ahead that reaches D or before it (2 or 3). [-]"""
    pts = pair.line_of_action_points
    ahead = int(np.floor((pts["D"] * (1 + _ON_PATH) - pts["A"]) / pair.base_pitch))
    # At most 2 ahead: the model covers contact ratios below 3 (check_contact_ratio).  The slack at D is relative
    # to T1D, which for large gears is many base pitches: a contact ratio 1e-11 below 3 counted a fourth pair.
    return max(2, 1 + min(ahead, 2))


def static_load_sharing(pair_stiffness, pair_separation, in_mesh, total_load):
    """Static loads of the tooth pairs in mesh, and the loaded static transmission error.

    Pair ``i`` carries ``k_i (delta - e_i)`` where that is positive and
    nothing otherwise; ``delta`` solves ``sum_i W_i = W`` exactly (module
    docstring).  With the pairs sorted by separation, ``delta`` is
    ``(W + sum_j k_j e_j) / sum_j k_j`` over the ``m`` closest pairs, for the
    largest ``m`` whose own separation lies below it.  For two pairs this is
    the re-derived Eq. (II.51).

    Parameters
    ----------
    pair_stiffness : array_like, shape (P, n)
        Stiffness ``k_i`` of each pair, ``> 0`` where in mesh. [N/m]
    pair_separation : array_like, shape (P, n)
        Separation ``e_i`` of each pair: positive where material is missing. [m]
    in_mesh : array_like of bool, shape (P, n)
        Which pairs are on the path of contact; at least one in each column.
    total_load : float
        Transmitted load ``W`` along the line of action, ``> 0``. [N]

    Returns
    -------
    load : ndarray, shape (P, n)
        Load of each pair, ``>= 0``; the columns sum to ``total_load``. [N]
    transmission_error : ndarray, shape (n,)
        Loaded static transmission error ``delta`` along the line of action (Eq. II.42). [m]
    """
    on = np.asarray(in_mesh, dtype=bool)
    k, e, on = np.broadcast_arrays(np.asarray(pair_stiffness, dtype=float), np.asarray(pair_separation, dtype=float), on)
    w = float(total_load)
    require(np.isfinite(w) and w > 0, "total_load", "finite and > 0 N", w)
    require(on.any(axis=0), "in_mesh", "true for at least one pair at every position", on.sum(axis=0))
    require(~on | (np.isfinite(k) & (k > 0)), "pair_stiffness", "finite and > 0 N/m where the pair is in mesh", k)
    require(~on | np.isfinite(e), "pair_separation", "finite where the pair is in mesh", e)
    closest = np.min(np.where(on, e, np.inf), axis=0)
    e = np.where(on, e - closest, 0.0)  # from the closest pair: a pair loaded alone carries W to round-off
    e_on = np.where(on, e, np.inf)
    order = np.argsort(e_on, axis=0, kind="stable")
    k_sorted = np.take_along_axis(np.where(on, k, 0.0), order, axis=0)
    e_sorted = np.take_along_axis(e_on, order, axis=0)
    stiffness_sum = np.cumsum(k_sorted, axis=0)
    moment_sum = np.cumsum(k_sorted * np.where(np.isfinite(e_sorted), e_sorted, 0.0), axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        candidate = (w + moment_sum) / stiffness_sum  # delta with the m closest pairs loaded
    touching = np.count_nonzero(candidate > e_sorted, axis=0)  # the first pair always touches
    delta = np.take_along_axis(candidate, (touching - 1)[None, :], axis=0)[0]
    load = np.where(on, k * np.maximum(delta - e, 0.0), 0.0)  # Eq. (II.44) per pair
    return load, delta + closest


def in_mesh_pair_stiffness(pair_stiffness, in_mesh) -> np.ndarray:
    """Each pair's stiffness where it is in mesh, touching or not, zero elsewhere, shape (P, n). [N/m]

    These are the pairs the dynamic model holds: its per-pair contact law
    decides at each instant which of them touch
    (:meth:`gearlib.dynamics.MeshStiffnessCurve.from_cycle`).  Their sum is the
    mesh stiffness with every pair in mesh touching, and its mean over the
    cycle (Eq. II.41, :func:`mean_mesh_stiffness`) is the mean the dynamics,
    the modal analysis (§III.2) and the mesh damping (Eq. III.13) use.  With
    perfect involutes every pair in mesh carries load, and this is the
    loaded pairs' stiffness.

    Parameters
    ----------
    pair_stiffness : array_like, shape (P, n)
        Stiffness ``k_i`` of each pair. [N/m]
    in_mesh : array_like of bool, shape (P, n)
        Which pairs are on the path of contact.
    """
    return np.where(in_mesh, pair_stiffness, 0.0)


def mean_mesh_stiffness(pair_stiffness, in_mesh) -> float:
    """Mean mesh stiffness over the cycle positions, every pair in mesh summed (Eq. II.41). [N/m]

    The one definition of the mean: :attr:`MeshCycle.mean_mesh_stiffness`,
    the mean a case's ``[mesh] stiffness`` scales to
    (:attr:`gearlib.case.Case.stiffness_scale`), and the mean of the dynamics'
    curve, :attr:`gearlib.dynamics.MeshStiffnessCurve.mean`, are all this.
    The report's Eq. (II.41) averages the pair stiffnesses over the mesh
    positions of true involutes (§III.1), where every pair in mesh is loaded.

    Parameters
    ----------
    pair_stiffness : array_like, shape (P, n)
        Stiffness ``k_i`` of each pair. [N/m]
    in_mesh : array_like of bool, shape (P, n)
        Which pairs are on the path of contact.
    """
    return float(in_mesh_pair_stiffness(pair_stiffness, in_mesh).sum(axis=0).mean())  # Eq. (II.41)


@dataclass(frozen=True)
class MeshCycle:
    """Mesh stiffness and static load sharing over one mesh cycle.

    ``P`` is the number of pair rows (:func:`pairs_per_cycle`: 2 below
    contact ratio 2, 3 from 2 to 3), ``n`` the number of positions.  Row 0 is
    the reference pair a, rows 1 and 2 the pairs one and two base pitches
    ahead (b, c).

    Attributes
    ----------
    pair : GearPair
        The gear pair.
    transmitted_load : float
        Load along the line of action. [N]
    position : ndarray, shape (n,)
        Position of the reference pair ``a`` (distance from ``T1``), from A
        over one base pitch (the last point, C, is left out: it repeats A). [m]
    pair_stiffness : ndarray, shape (P, n)
        Stiffness ``k_i`` of each pair; zero where it is not in mesh. [N/m]
    load : ndarray, shape (P, n)
        Static load of each pair (:func:`static_load_sharing`). [N]
    transmission_error : ndarray, shape (n,)
        Loaded static transmission error ``delta`` along the line of action (Eq. II.42). [m]
    path_position : ndarray, shape (p,)
        One pair's own path, A to D, distance from ``T1``. [m]
    path_stiffness : ndarray, shape (p,)
        Stiffness of one pair along its own path (Eq. II.40). [N/m]
    path_components : dict of ndarray
        Compliance components of the pair along its own path, both teeth. [m/N]
    tooth_models : tuple of ToothModel
        The segmented pinion and gear teeth.
    stiffness_scale : float
        Factor by which every pair stiffness of gearlib's model was
        multiplied (1: the model as computed; see :func:`mesh_cycle`). [-]
    computed_mean : float or None
        :attr:`mean_mesh_stiffness` of the model before the scale (Eq. II.41);
        None: not recorded, the same as :attr:`mean_mesh_stiffness` when
        the scale is 1. [N/m]
    in_mesh : ndarray of bool, shape (P, n)
        Which pairs are on the path of contact: a always, b and c while at or before D.
        None (only when built by hand): pair a always, the others where their stiffness is > 0.
    pair_separation : ndarray, shape (P, n)
        Separation ``e_i`` of each pair: both teeth's profile deviations at
        its contact position plus its spacing error; 0 where not in mesh.
        None (only when built by hand): zero. [m]
    pinion_modification, gear_modification : ProfileModification or None
        The profile modifications the separations came from.
    """

    pair: GearPair
    transmitted_load: float
    position: np.ndarray
    pair_stiffness: np.ndarray
    load: np.ndarray
    transmission_error: np.ndarray
    path_position: np.ndarray
    path_stiffness: np.ndarray
    path_components: dict = field(repr=False)
    tooth_models: tuple = field(default=(), repr=False)
    stiffness_scale: float = 1.0
    computed_mean: float | None = None
    in_mesh: np.ndarray | None = None
    pair_separation: np.ndarray | None = None
    pinion_modification: ProfileModification | None = None
    gear_modification: ProfileModification | None = None

    def __post_init__(self):
        if self.in_mesh is None:
            on = np.asarray(self.pair_stiffness) > 0
            on[0] = True
            object.__setattr__(self, "in_mesh", on)
        if self.pair_separation is None:
            object.__setattr__(self, "pair_separation", np.zeros_like(np.asarray(self.pair_stiffness, dtype=float)))

    @property
    def pairs(self) -> int:
        """Number of pair rows ``P`` (2 or 3). [-]"""
        return int(np.shape(self.pair_stiffness)[0])

    @property
    def roll_angle(self) -> np.ndarray:
        """Pinion roll angle of pair a at each cycle position (Eq. II.2). [rad]"""
        return self.position / self.pair.pinion.base_radius

    @property
    def path_roll_angle(self) -> np.ndarray:
        """Pinion roll angle along one pair's path, A to D. [rad]"""
        return self.path_position / self.pair.pinion.base_radius

    @property
    def normalized_path_deformation(self) -> dict:
        """One pair's deformation per unit load along its path A to D, by component and in ``"total"``,
        normalized by ``E F`` (pinion's modulus, the narrower face) as in Figures II.10-II.12:
        ``q E F / W``. [-]"""
        norm = self.pair.pinion.youngs_modulus * min(self.pair.pinion.face_width, self.pair.gear.face_width)
        components = {name: value * norm for name, value in self.path_components.items()}
        return components | {"total": sum(components.values())}

    @property
    def loaded(self) -> np.ndarray:
        """Which pairs carry load, shape (P, n)."""
        return self.load > 0

    @property
    def pairs_in_contact(self) -> np.ndarray:
        """Number of loaded pairs at each position, shape (n,). [-]"""
        return self.loaded.sum(axis=0)

    @property
    def pair_positions(self) -> np.ndarray:
        """Positions of the pairs (row i one base pitch ahead of row i - 1, not clipped at D), shape (P, n). [m]"""
        return self.position[None, :] + self.pair.base_pitch * np.arange(self.pairs)[:, None]

    def along_path(self, values):
        """One pair's values over its whole engagement, A to D.

        Over the cycle pair a runs from A to C, pair b from C on, and pair c
        (contact ratio 2 or more) from C + pb on; laid end to end they are one
        pair's history.

        Parameters
        ----------
        values : array_like, shape (P, n)
            Per-pair values at the cycle positions.

        Returns
        -------
        position, value : ndarray
            Distance from ``T1`` [m] and the values, in order from A to D.
        """
        keep = self.in_mesh
        return self.pair_positions[keep], np.asarray(values)[keep]

    @property
    def mesh_stiffness(self) -> np.ndarray:
        """Static mesh stiffness: the sum of the statically loaded pairs' stiffnesses. [N/m]

        Where a relieved (or otherwise separated) pair does not touch under
        the static load, it is left out; its mean is
        :attr:`loaded_mean_mesh_stiffness`.  The dynamics hold every pair in
        mesh (:attr:`in_mesh_stiffness`); with perfect involutes the two are
        the same.
        """
        return np.where(self.loaded, self.pair_stiffness, 0.0).sum(axis=0)

    @property
    def in_mesh_pair_stiffness(self) -> np.ndarray:
        """Each pair's stiffness where it is in mesh, touching or not, shape (P, n) (:func:`in_mesh_pair_stiffness`). [N/m]"""
        return in_mesh_pair_stiffness(self.pair_stiffness, self.in_mesh)

    @property
    def in_mesh_stiffness(self) -> np.ndarray:
        """Mesh stiffness with every pair in mesh touching: the dynamics' curve (:attr:`gearlib.dynamics.MeshStiffnessCurve.stiffness`). [N/m]"""
        return self.in_mesh_pair_stiffness.sum(axis=0)

    @property
    def mean_mesh_stiffness(self) -> float:
        """The system's mean mesh stiffness: every pair in mesh, averaged over the cycle (Eq. II.41, :func:`mean_mesh_stiffness`). [N/m]

        The mean the dynamics, the modal analysis and the mesh damping use,
        and the one a case's ``[mesh] stiffness`` sets.  With a profile
        modification that lets a pair go under the static load it is above
        :attr:`loaded_mean_mesh_stiffness`.
        """
        return mean_mesh_stiffness(self.pair_stiffness, self.in_mesh)

    @property
    def loaded_mean_mesh_stiffness(self) -> float:
        """Mean of the static mesh stiffness :attr:`mesh_stiffness` (the statically loaded pairs only) over the cycle. [N/m]"""
        return float(self.mesh_stiffness.mean())

    @property
    def computed_mean_mesh_stiffness(self) -> float:
        """:attr:`mean_mesh_stiffness` of gearlib's model before :attr:`stiffness_scale` (Eq. II.41). [N/m]"""
        if self.computed_mean is not None:
            return self.computed_mean
        return self.mean_mesh_stiffness / self.stiffness_scale

    @property
    def load_share(self) -> np.ndarray:
        """Shares of the transmitted load of each pair, shape (P, n). [-]"""
        return self.load / self.transmitted_load

    @property
    def transmission_error_peak_to_peak(self) -> float:
        """Peak-to-peak loaded static transmission error over the cycle. [m]"""
        return float(np.ptp(self.transmission_error))

    def deviation_curves(self, points: int = 121) -> dict:
        """Each gear's profile deviation over its active profile (:func:`gearlib.modification.deviation_curve`).

        Returns
        -------
        dict
            ``{"pinion": (roll_angle, diameter, deviation), "gear": (...)}`` in [rad], [m], [m].
        """
        return {
            "pinion": deviation_curve(self.pinion_modification, self.pair, "pinion", points),
            "gear": deviation_curve(self.gear_modification, self.pair, "gear", points),
        }

    def to_frame(self) -> pd.DataFrame:
        """The cycle as a table, one row per position, SI units in the column names.

        ``mesh_stiffness_N_per_m`` is the static one (:attr:`mesh_stiffness`),
        ``in_mesh_stiffness_N_per_m`` the dynamics' (:attr:`in_mesh_stiffness`).
        """
        per_pair = {}
        for i, letter in enumerate(PAIR_LETTERS[: self.pairs]):
            per_pair[f"pair_{letter}_stiffness_N_per_m"] = self.pair_stiffness[i]
        for i, letter in enumerate(PAIR_LETTERS[: self.pairs]):
            per_pair[f"load_share_{letter}"] = self.load_share[i]
        for i, letter in enumerate(PAIR_LETTERS[: self.pairs]):
            per_pair[f"pair_{letter}_separation_m"] = self.pair_separation[i]
        return pd.DataFrame(
            {
                "roll_angle_deg": np.degrees(self.roll_angle),
                "position_m": self.position,
                "mesh_stiffness_N_per_m": self.mesh_stiffness,
                "in_mesh_stiffness_N_per_m": self.in_mesh_stiffness,
                **per_pair,
                "static_transmission_error_m": self.transmission_error,
            }
        )

    def to_dict(self) -> dict:
        """The JSON ``stiffness`` object: SI, units in the keys.

        Every stiffness is scaled (what the dynamics uses).
        ``mean_mesh_stiffness_N_per_m`` is the system's mean mesh stiffness
        (:attr:`mean_mesh_stiffness`: a case's ``[mesh] stiffness`` when it
        gives one, the modal analysis's), the mean of
        ``in_mesh_stiffness_N_per_m`` (every pair in mesh, the dynamics'
        curve); ``computed_mean_mesh_stiffness_N_per_m`` is that mean of
        gearlib's model before the scale, and ``scale`` the factor.
        ``mesh_stiffness_N_per_m`` is the static mesh stiffness (the pairs
        the static load keeps in contact) and
        ``loaded_mean_mesh_stiffness_N_per_m`` its mean; with perfect
        involutes both curves and both means are the same.
        ``load_share`` is pair a's; ``pair_load_N``, ``pair_separation_m``
        and ``pair_in_mesh`` hold one list per pair (a, b, c).
        ``profile_deviation`` gives each gear's deviation over its active
        profile, start of active profile to tip.
        """
        curves = self.deviation_curves()
        return {
            "transmitted_load_N": self.transmitted_load,
            "positions": int(self.position.size),
            "pairs": self.pairs,
            "roll_angle_deg": np.degrees(self.roll_angle).tolist(),
            "mesh_stiffness_N_per_m": self.mesh_stiffness.tolist(),
            "in_mesh_stiffness_N_per_m": self.in_mesh_stiffness.tolist(),
            "mean_mesh_stiffness_N_per_m": self.mean_mesh_stiffness,
            "loaded_mean_mesh_stiffness_N_per_m": self.loaded_mean_mesh_stiffness,
            "computed_mean_mesh_stiffness_N_per_m": self.computed_mean_mesh_stiffness,
            "scale": self.stiffness_scale,
            "path_roll_angle_deg": np.degrees(self.path_roll_angle).tolist(),
            "single_pair_stiffness_N_per_m": self.path_stiffness.tolist(),
            "load_share": self.load_share[0].tolist(),
            "pair_load_N": self.load.tolist(),
            "pair_in_mesh": self.in_mesh.tolist(),
            "pair_separation_m": self.pair_separation.tolist(),
            "static_transmission_error_m": self.transmission_error.tolist(),
            "static_transmission_error_peak_to_peak_m": self.transmission_error_peak_to_peak,
            "profile_deviation": {
                which: {"roll_angle_deg": np.degrees(roll).tolist(), "diameter_m": diameter.tolist(), "deviation_m": deviation.tolist()}
                for which, (roll, diameter, deviation) in curves.items()
            },
        }


def _as_error_array(name: str, value, size: int) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    if array.ndim == 0:
        array = np.full(size, float(array))
    if array.shape != (size,):
        raise ValueError(f"{name} must be a scalar or an array of {size} values (one per position); got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite; got {array}")
    return array


def _spacing_rows(spacing_error, pairs: int, size: int) -> np.ndarray:
    """The spacing error of each pair ahead, shape (pairs - 1, size), from a scalar, (size,) or (pairs - 1, size)."""
    array = np.asarray(spacing_error, dtype=float)
    if array.ndim == 2:
        if array.shape != (pairs - 1, size):
            raise ValueError(f"spacing_error must be a scalar, {size} values or shape ({pairs - 1}, {size}) (one row per pair ahead); got shape {array.shape}")
        if not np.all(np.isfinite(array)):
            raise ValueError(f"spacing_error must be finite; got {array}")
        return array
    return np.broadcast_to(_as_error_array("spacing_error", array, size), (pairs - 1, size))


def mesh_cycle(
    pair: GearPair,
    transmitted_load: float,
    *,
    positions: int = DEFAULT_POSITIONS,
    segments: int = 20,
    fillet_segments: int = 10,
    fillet_angle_deg: float = FILLET_ANGLE_DEG,
    profile_error=0.0,
    spacing_error=0.0,
    pinion_modification: ProfileModification | None = None,
    gear_modification: ProfileModification | None = None,
    contact_load: str = "transmitted",
    stiffness_scale: float = 1.0,
) -> MeshCycle:
    """Mesh stiffness, static load sharing and transmission error over one cycle.

    Each pair's separation is the sum of the two gears' profile
    modifications at its contact position
    (:func:`gearlib.modification.pair_separation`), ``profile_error`` there,
    and, for the pairs ahead, ``spacing_error``; the loads follow from the
    pair-by-pair static law (:func:`static_load_sharing`).

    Parameters
    ----------
    pair : GearPair
        The gear pair; its contact ratio must lie in [1, 3).
    transmitted_load : float
        Load along the line of action (pinion torque over ``Rb1``), ``> 0``. [N]
    positions : int
        Positions per mesh cycle and along one pair's path (report: 121). [-]
    segments, fillet_segments, fillet_angle_deg
        Tooth discretisation, see :meth:`gearlib.stiffness.ToothModel.from_gear`.
    profile_error : float or array_like, shape (positions,)
        Combined profile error ``Ep1 + Ep2`` of one pair along its own path,
        sampled on :attr:`MeshCycle.path_position` (A to D); positive where
        material is removed (Eq. II.48).  Added to the modifications. [m]
    spacing_error : float or array_like, shape (positions,) or (P - 1, positions)
        Spacing error ``Es`` of the pairs ahead (b, and c) against the
        reference pair, at each cycle position (Eq. II.47); one row applies
        to every pair ahead. [m]
    pinion_modification, gear_modification : ProfileModification or None
        Each gear's profile modification (:mod:`gearlib.modification`).
    contact_load : {"transmitted", "shared"}
        Load in the contact compliance (Eq. II.37): the transmitted load, as
        the report does, or each pair's own share (iterated).
    stiffness_scale : float
        Factor on every pair stiffness of the model, ``> 0`` (the compliances
        are divided by it before the loads are shared): the curve keeps its
        shape and its mean (:attr:`MeshCycle.mean_mesh_stiffness`, every
        pair in mesh) becomes ``stiffness_scale`` times the model's.
        :class:`gearlib.case.Case` sets it so that the mean is a case's
        ``[mesh] stiffness``.  Without deviations the load shares do not
        depend on it; with deviations the stiffer (or softer) pairs share
        the load anew, and the contact compliance (Eq. II.37) stays the one
        of the model's loads. [-]

    Returns
    -------
    MeshCycle
        Its :attr:`MeshCycle.computed_mean` is the model's mean before the scale.

    Raises
    ------
    GearInputError
        ``contact_ratio`` outside [1, 3), or a modification that breaks a rule
        (:func:`gearlib.modification.check_against_pair`).
    """
    check_contact_ratio(pair)
    if not np.isfinite(transmitted_load) or transmitted_load <= 0:
        raise ValueError(f"transmitted_load must be > 0 N; got {transmitted_load}")
    if isinstance(positions, bool) or int(positions) != positions or positions < 4:
        raise ValueError(f"positions must be a whole number >= 4; got {positions!r}")
    if isinstance(stiffness_scale, bool) or not (np.isfinite(stiffness_scale) and stiffness_scale > 0):
        raise ValueError(f"stiffness_scale must be finite and > 0; got {stiffness_scale!r}")
    if contact_load not in CONTACT_LOADS:
        raise ValueError(f"contact_load must be one of {CONTACT_LOADS}; got {contact_load!r}")
    positions = int(positions)
    models = (
        ToothModel.from_gear(pair.pinion, segments, fillet_segments, fillet_angle_deg),
        ToothModel.from_gear(pair.gear, segments, fillet_segments, fillet_angle_deg),
    )
    pts = pair.line_of_action_points
    rows = pairs_per_cycle(pair)
    path = np.linspace(pts["A"], pts["D"], positions)
    ep_path = _as_error_array("profile_error", profile_error, positions)
    es = _spacing_rows(spacing_error, rows, positions)
    s_a = pts["A"] + pair.base_pitch * np.arange(positions) / positions
    s = s_a[None, :] + pair.base_pitch * np.arange(rows)[:, None]
    in_mesh = s <= pts["D"] * (1 + _ON_PATH)
    in_mesh[0] = True
    s_clipped = np.minimum(s, pts["D"])
    separation = np.interp(s_clipped, path, ep_path) + pair_separation(pair, s_clipped, pinion_modification, gear_modification)
    separation[1:] += es
    separation = np.where(in_mesh, separation, 0.0)

    w = float(transmitted_load)
    load = np.where(np.arange(rows)[:, None] == 0, w, 0.0) * np.ones(positions)
    iterations = 1 if contact_load == "transmitted" else 6
    for _ in range(iterations):
        if contact_load == "transmitted":
            contact = np.full(rows * positions, w)
        else:  # each pair's own load, floored so an unloaded pair stays finite
            contact = np.maximum(load.ravel(), 0.01 * w)
        q = pair_compliance(pair, s_clipped.ravel(), contact, models=models).total.reshape(rows, positions)
        stiffness = np.where(in_mesh, 1.0 / q, 0.0)
        load, te = static_load_sharing(stiffness, separation, in_mesh, w)
    computed_mean = mean_mesh_stiffness(stiffness, in_mesh)  # the model's mean (Eq. II.41), every pair in mesh
    scale = float(stiffness_scale)
    if scale != 1.0:
        stiffness = stiffness * scale
        load, te = static_load_sharing(stiffness, separation, in_mesh, w)

    path_pc = pair_compliance(pair, path, w, models=models)
    return MeshCycle(
        pair=pair,
        transmitted_load=w,
        position=s_a,
        pair_stiffness=stiffness,
        load=load,
        transmission_error=te,
        path_position=path,
        path_stiffness=path_pc.stiffness * scale,
        path_components={name: value / scale for name, value in path_pc.components.items()},
        tooth_models=models,
        stiffness_scale=scale,
        computed_mean=computed_mean,
        in_mesh=in_mesh,
        pair_separation=separation,
        pinion_modification=pinion_modification,
        gear_modification=gear_modification,
    )
