"""Mesh stiffness, load sharing and static transmission error (report §II.4).

One mesh cycle is one base pitch of motion along the line of action.  The
*reference pair* ``a`` enters at A and moves to C during the cycle; the pair
ahead of it, ``b``, moves from C on and leaves at D.  So A-B is double
contact (a and b), B-C single (a alone); C-D, the second double zone of
Figure II.13, is where pair ``a`` is the pair ahead in the next cycle.

Load sharing (Eqs. II.42-II.55, re-derived)
-------------------------------------------
With pair compliances ``Q`` (deflection per load, Eq. II.49), combined
profile errors ``Ep = Ep1 + Ep2`` (positive where material is removed,
Eq. II.48) and the spacing error ``Es`` of pair b relative to pair a
(Eq. II.47), equal transmission error for both loaded pairs (Eq. II.50)

    Qa Wa + Ep_a = Qb Wb + Ep_b + Es_b,      Wa + Wb = W      (II.44, II.51)

gives

    Wa = (Qb W + Ep_b + Es_b - Ep_a) / (Qa + Qb)
    Wb = (Qa W + Ep_a - Ep_b - Es_b) / (Qa + Qb)

The printed Eqs. (II.51)-(II.52) put ``Wb`` inside the expression for ``Wa``
(and ``Wa`` in ``Wb``) and carry a stray ``E``; the solved form above reduces
to Eq. (II.55) without errors.  A share that comes out negative means that
pair does not touch: it is set to zero and the other pair carries ``W``.
The static transmission error is ``Et = Q W_i + E_i`` of a loaded pair.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from .geometry import GearInputError, GearPair
from .stiffness import FILLET_ANGLE_DEG, ToothModel, pair_compliance

DEFAULT_POSITIONS = 121
"""Contact positions per mesh cycle, as in the report (§III.3.1). [-]"""

CONTACT_LOADS = ("transmitted", "shared")


def solve_load_sharing(compliance_a, compliance_b, in_contact_b, total_load, error_a=0.0, error_b=0.0):
    """Load on each of two tooth pairs from their compliances and errors.

    Implements the re-derived Eqs. (II.51)-(II.55) (module docstring).

    Parameters
    ----------
    compliance_a, compliance_b : array_like
        Pair compliances ``Qa``, ``Qb``. [m/N]
    in_contact_b : array_like of bool
        Whether pair b is within the path of contact (double contact zone).
    total_load : float
        Transmitted load ``W`` along the line of action, ``> 0``. [N]
    error_a, error_b : array_like
        Combined separation errors of the pairs, ``Ep_a`` and ``Ep_b + Es_b``:
        positive where material is missing. [m]

    Returns
    -------
    load_a, load_b : ndarray
        Loads of the two pairs; they sum to ``total_load``. [N]
    transmission_error : ndarray
        Static transmission error along the line of action. [m]
    """
    qa, qb = np.asarray(compliance_a, float), np.asarray(compliance_b, float)
    ea, eb = np.broadcast_arrays(np.asarray(error_a, float), np.asarray(error_b, float))
    both = np.asarray(in_contact_b, bool)
    w = float(total_load)
    shared_a = (qb * w + eb - ea) / (qa + qb)  # solved Eq. (II.51)
    load_a = np.where(both, np.clip(shared_a, 0.0, w), w)
    load_b = w - load_a  # Eq. (II.44)
    te = np.where(load_a > 0, qa * load_a + ea, qb * load_b + eb)
    return load_a, load_b, te


def tip_relief(pair: GearPair, amplitude: float, relief_length: float | None = None, positions=None):
    """Linear tip relief on both gears as a combined profile error ``Ep``.

    Material is removed from each tip: the pinion's tip meets the line of
    action near D, the gear's near A.  The relief grows linearly from zero at
    ``relief_length`` inside the end of the path to ``amplitude`` at the end.

    Parameters
    ----------
    pair : GearPair
        The gear pair.
    amplitude : float
        Relief at the tip, measured along the line of action, ``>= 0``. [m]
    relief_length : float or None
        Length of the relieved part of the path; default the double-contact
        length ``D - C``. [m]
    positions : array_like or None
        Where to evaluate, distances from ``T1``; default the path grid of
        :func:`mesh_cycle`. [m]

    Returns
    -------
    ndarray
        Profile error at ``positions``. [m]
    """
    if amplitude < 0:
        raise ValueError(f"amplitude must be >= 0 m; got {amplitude}")
    pts = pair.line_of_action_points
    length = pts["D"] - pts["C"] if relief_length is None else relief_length
    if length <= 0:
        raise ValueError(f"relief_length must be > 0 m; got {length}")
    s = pair.contact_positions(DEFAULT_POSITIONS) if positions is None else np.asarray(positions, float)
    pinion_tip = np.clip((s - (pts["D"] - length)) / length, 0.0, 1.0)
    gear_tip = np.clip(((pts["A"] + length) - s) / length, 0.0, 1.0)
    return amplitude * (pinion_tip + gear_tip)


@dataclass(frozen=True)
class MeshCycle:
    """Mesh stiffness and load sharing over one mesh cycle.

    Attributes
    ----------
    pair : GearPair
        The gear pair.
    transmitted_load : float
        Load along the line of action. [N]
    position : ndarray, shape (n,)
        Position of the reference pair ``a`` (distance from ``T1``), from A
        over one base pitch (the last point, C, is left out: it repeats A). [m]
    pair_stiffness : ndarray, shape (2, n)
        Stiffness of pairs a and b; zero for b outside the path. [N/m]
    load : ndarray, shape (2, n)
        Loads of pairs a and b. [N]
    transmission_error : ndarray, shape (n,)
        Static transmission error along the line of action (Eq. II.42). [m]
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
        Mean mesh stiffness of the model before the scale (Eq. II.41);
        None: not recorded, the same as :attr:`mean_mesh_stiffness` when
        the scale is 1. [N/m]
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
        """Which pairs carry load, shape (2, n)."""
        return self.load > 0

    @property
    def in_mesh(self) -> np.ndarray:
        """Which pairs are on the path of contact, shape (2, n): a always, b until it leaves at D."""
        return np.vstack([np.ones(self.position.size, bool), self.pair_stiffness[1] > 0])

    @property
    def pair_positions(self) -> np.ndarray:
        """Positions of pairs a and b (b one base pitch ahead, not clipped at D), shape (2, n). [m]"""
        return np.vstack([self.position, self.position + self.pair.base_pitch])

    def along_path(self, values):
        """One pair's values over its whole engagement, A to D.

        Over the cycle pair a runs from A to C and pair b from C on; laid end
        to end they are one pair's history.

        Parameters
        ----------
        values : array_like, shape (2, n)
            Per-pair values (pair a, pair b) at the cycle positions.

        Returns
        -------
        position, value : ndarray
            Distance from ``T1`` [m] and the values, in order from A to D.
        """
        keep = self.in_mesh
        return self.pair_positions[keep], np.asarray(values)[keep]

    @property
    def mesh_stiffness(self) -> np.ndarray:
        """Mesh stiffness: the sum of the loaded pairs' stiffnesses. [N/m]"""
        return np.where(self.loaded, self.pair_stiffness, 0.0).sum(axis=0)

    @property
    def mean_mesh_stiffness(self) -> float:
        """Average mesh stiffness over the cycle positions (Eq. II.41). [N/m]"""
        return float(self.mesh_stiffness.mean())

    @property
    def computed_mean_mesh_stiffness(self) -> float:
        """Mean mesh stiffness of gearlib's model before :attr:`stiffness_scale` (Eq. II.41). [N/m]"""
        if self.computed_mean is not None:
            return self.computed_mean
        return self.mean_mesh_stiffness / self.stiffness_scale

    @property
    def load_share(self) -> np.ndarray:
        """Shares of the transmitted load of pairs a and b, shape (2, n). [-]"""
        return self.load / self.transmitted_load

    def to_frame(self) -> pd.DataFrame:
        """The cycle as a table, one row per position, SI units in the column names."""
        return pd.DataFrame(
            {
                "roll_angle_deg": np.degrees(self.roll_angle),
                "position_m": self.position,
                "mesh_stiffness_N_per_m": self.mesh_stiffness,
                "pair_a_stiffness_N_per_m": self.pair_stiffness[0],
                "pair_b_stiffness_N_per_m": self.pair_stiffness[1],
                "load_share_a": self.load_share[0],
                "load_share_b": self.load_share[1],
                "static_transmission_error_m": self.transmission_error,
            }
        )

    def to_dict(self) -> dict:
        """The JSON ``stiffness`` object: SI, units in the keys.

        ``mesh_stiffness_N_per_m``, ``mean_mesh_stiffness_N_per_m`` and
        ``single_pair_stiffness_N_per_m`` are the scaled values (what the
        dynamics uses); ``computed_mean_mesh_stiffness_N_per_m`` is the mean
        of gearlib's model before the scale, and ``scale`` the factor.
        """
        return {
            "transmitted_load_N": self.transmitted_load,
            "positions": int(self.position.size),
            "roll_angle_deg": np.degrees(self.roll_angle).tolist(),
            "mesh_stiffness_N_per_m": self.mesh_stiffness.tolist(),
            "mean_mesh_stiffness_N_per_m": self.mean_mesh_stiffness,
            "computed_mean_mesh_stiffness_N_per_m": self.computed_mean_mesh_stiffness,
            "scale": self.stiffness_scale,
            "path_roll_angle_deg": np.degrees(self.path_roll_angle).tolist(),
            "single_pair_stiffness_N_per_m": self.path_stiffness.tolist(),
            "load_share": self.load_share[0].tolist(),
            "static_transmission_error_m": self.transmission_error.tolist(),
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
    contact_load: str = "transmitted",
    stiffness_scale: float = 1.0,
) -> MeshCycle:
    """Mesh stiffness, load sharing and transmission error over one cycle.

    Parameters
    ----------
    pair : GearPair
        The gear pair; its contact ratio must lie in [1, 2).
    transmitted_load : float
        Load along the line of action (pinion torque over ``Rb1``), ``> 0``. [N]
    positions : int
        Positions per mesh cycle and along one pair's path (report: 121). [-]
    segments, fillet_segments, fillet_angle_deg
        Tooth discretisation, see :meth:`gearlib.stiffness.ToothModel.from_gear`.
    profile_error : float or array_like, shape (positions,)
        Combined profile error ``Ep1 + Ep2`` of one pair along its own path,
        sampled on :attr:`MeshCycle.path_position` (A to D); positive where
        material is removed (Eq. II.48).  See :func:`tip_relief`. [m]
    spacing_error : float or array_like, shape (positions,)
        Spacing error ``Es`` of the pair ahead (b) against the reference pair,
        at each cycle position (Eq. II.47). [m]
    contact_load : {"transmitted", "shared"}
        Load in the contact compliance (Eq. II.37): the transmitted load, as
        the report does, or each pair's own share (iterated).
    stiffness_scale : float
        Factor on every pair stiffness of the model, ``> 0`` (the compliances
        are divided by it before the loads are shared): the curve keeps its
        shape and its mean becomes ``stiffness_scale`` times the model's.
        :class:`gearlib.case.Case` sets it so that the mean is a case's
        ``[mesh] stiffness``.  Without profile and spacing errors the load
        shares do not depend on it; with errors the stiffer (or softer) pairs
        share the load anew, and the contact compliance (Eq. II.37) stays the
        one of the model's loads. [-]

    Returns
    -------
    MeshCycle
        Its :attr:`MeshCycle.computed_mean` is the model's mean before the scale.
    """
    ratio = pair.contact_ratio
    if not 1.0 <= ratio < 2.0:
        raise GearInputError(
            "contact_ratio",
            f"{ratio:.3f} is outside [1, 2): the mesh model covers low contact ratio gears only "
            "(report §II.3); high contact ratio support is not implemented yet",
        )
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
    pb = pair.base_pitch
    path = np.linspace(pts["A"], pts["D"], positions)
    ep_path = _as_error_array("profile_error", profile_error, positions)
    es = _as_error_array("spacing_error", spacing_error, positions)
    s_a = pts["A"] + pb * np.arange(positions) / positions
    s_b = s_a + pb
    in_b = s_b <= pts["D"] * (1 + 1e-12)
    s_b_clipped = np.minimum(s_b, pts["D"])
    error_a = np.interp(s_a, path, ep_path)
    error_b = np.interp(s_b_clipped, path, ep_path) + es

    w = float(transmitted_load)
    load_a = np.full(positions, w)
    load_b = np.zeros(positions)
    iterations = 1 if contact_load == "transmitted" else 6
    for _ in range(iterations):
        if contact_load == "transmitted":
            contact = np.full(2 * positions, w)
        else:  # each pair's own load, floored so an unloaded pair stays finite
            contact = np.maximum(np.concatenate([load_a, load_b]), 0.01 * w)
        q = pair_compliance(pair, np.concatenate([s_a, s_b_clipped]), contact, models=models).total
        q_a, q_b = q[:positions], q[positions:]
        load_a, load_b, te = solve_load_sharing(q_a, q_b, in_b, w, error_a, error_b)
    # the model's mean (Eq. II.41): the loaded pairs' stiffnesses summed, averaged over the cycle
    computed_mean = float((np.where(load_a > 0, 1.0 / q_a, 0.0) + np.where(in_b & (load_b > 0), 1.0 / q_b, 0.0)).mean())
    scale = float(stiffness_scale)
    if scale != 1.0:
        q_a, q_b = q_a / scale, q_b / scale
        load_a, load_b, te = solve_load_sharing(q_a, q_b, in_b, w, error_a, error_b)

    path_pc = pair_compliance(pair, path, w, models=models)
    return MeshCycle(
        pair=pair,
        transmitted_load=w,
        position=s_a,
        pair_stiffness=np.vstack([1.0 / q_a, np.where(in_b, 1.0 / q_b, 0.0)]),
        load=np.vstack([load_a, load_b]),
        transmission_error=te,
        path_position=path,
        path_stiffness=path_pc.stiffness * scale,
        path_components={name: value / scale for name, value in path_pc.components.items()},
        tooth_models=models,
        stiffness_scale=scale,
        computed_mean=computed_mean,
    )
