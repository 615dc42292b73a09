"""The pair: a pinion in mesh with a gear, and its path of contact (report §II.2, §II.4.1).

The operating pressure angle of a tight mesh, the radii of curvature of the
profiles, and the sliding and rolling velocities along the line of action
(Eqs. II.5-II.11), as pure functions; and :class:`GearPair`, which checks
that two :class:`~gearlib.geometry.gear.SpurGear` mesh, and derives the
centre distance, the backlash, the points A B P C D of the line of action
(Figure II.13), the contact ratio and zones, and the roll angles.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..plausibility import shown_apart
from .checks import GearInputError, GeometryWarning, check, is_finite_number, short_value
from .gear import SpurGear
from .involute_profile import involute, inverse_involute

__all__ = ["TIGHT_MESH_TOLERANCE", "operating_pressure_angle", "radii_of_curvature", "sliding_velocity", "rolling_velocity", "GearPair"]

TIGHT_MESH_TOLERANCE = 1e-4
"""How far a given centre distance may lie below the tight-mesh distance and
still be taken as tight mesh, as a fraction of the module. [-]

Published gear data round the profile shifts (often to four decimals) and
give a round centre distance; the tight-mesh distance computed from the
rounded shifts can then come out a fraction of a micrometre above the
published one (the FZG type C gears: 91.50008 mm against 91.5 mm).  A
distance that falls short by at most ``TIGHT_MESH_TOLERANCE * module`` is
taken as the tight-mesh distance (zero backlash from the centre distance),
with a :class:`GeometryWarning`; a larger shortfall is a real interference
and an error.  1e-4 module is 0.1 µm at 1 mm module, far below any
manufacturing tolerance, and it holds the rounding of ``x`` to four decimals:
``d a / d x = m sin(phi) / sin(phi_w)`` (about 0.9 m at 20 deg), so rounding
each shift by at most 5e-5 moves ``a`` by at most about 9e-5 module.
"""


# ---------------------------------------------------------------------------
# Mesh kinematics (Eqs. II.5-II.11)
# ---------------------------------------------------------------------------


def operating_pressure_angle(teeth_1, teeth_2, pressure_angle, profile_shift_1, profile_shift_2):
    """Operating pressure angle of a tight (zero-backlash) mesh.

    ``inv(phi_w) = inv(phi) + 2 tan(phi) (x1 + x2) / (z1 + z2)``.

    Parameters
    ----------
    teeth_1, teeth_2 : int
        Numbers of teeth. [-]
    pressure_angle : float
        Reference pressure angle. [rad]
    profile_shift_1, profile_shift_2 : float
        Profile shift coefficients. [-]

    Returns
    -------
    float
        Operating pressure angle. [rad]
    """
    value = involute(pressure_angle) + 2.0 * np.tan(pressure_angle) * (
        profile_shift_1 + profile_shift_2
    ) / (teeth_1 + teeth_2)
    return float(inverse_involute(value))


def radii_of_curvature(position, line_of_action_length):
    """Radii of curvature of both profiles at a contact point.

    Implements Eqs. (II.8)-(II.10): ``Rc1 + Rc2 = (Rp1 + Rp2) sin(phi)``,
    which is the tangency length ``T1T2``, with ``Rc1 = sqrt(r1^2 - Rb1^2)``
    the distance from ``T1``.

    Parameters
    ----------
    position : array_like
        Distance of the contact point from ``T1`` along the line of action
        (``= Rc1``). [m]
    line_of_action_length : float
        Tangency length ``T1T2 = a sin(phi_w)``. [m]

    Returns
    -------
    rc1, rc2 : ndarray
        Radii of curvature of the pinion and gear profiles. [m]
    """
    rc1 = np.asarray(position, dtype=float)  # Eq. (II.9)
    return rc1, line_of_action_length - rc1  # Eqs. (II.8), (II.10)


def sliding_velocity(position, pitch_radius_1, pitch_radius_2, pressure_angle, pitch_line_velocity):
    """Sliding velocity of the pinion profile over the gear profile.

    Implements Eq. (II.11):
    ``Vs = V (Rp1 + Rp2) / (Rp1 Rp2) [sqrt(r1^2 - Rb1^2) - Rp1 sin(phi)]``,
    which follows from Eq. (II.5) ``Vs = Rc1 w1 - Rc2 w2`` with Eqs.
    (II.6)-(II.10).  Pitch radii and pressure angle are the operating ones.
    Negative in the approach (A to P), zero at P, positive in the recess.

    Parameters
    ----------
    position : array_like
        Distance of the contact point from ``T1`` (``Rc1``). [m]
    pitch_radius_1, pitch_radius_2 : float
        Operating pitch radii. [m]
    pressure_angle : float
        Operating pressure angle. [rad]
    pitch_line_velocity : float
        Pitch line velocity ``V``. [m/s]

    Returns
    -------
    ndarray
        Sliding velocity. [m/s]
    """
    position = np.asarray(position, dtype=float)
    return (
        pitch_line_velocity
        * (pitch_radius_1 + pitch_radius_2)
        / (pitch_radius_1 * pitch_radius_2)
        * (position - pitch_radius_1 * np.sin(pressure_angle))
    )  # Eq. (II.11)


def rolling_velocity(position, pitch_radius_1, pitch_radius_2, pressure_angle, pitch_line_velocity):
    """Mean rolling (entrainment) velocity of the two profiles.

    ``u = (Rc1 w1 + Rc2 w2) / 2``, the companion of Eq. (II.5) used by EHD
    film thickness formulas.

    Parameters
    ----------
    position : array_like
        Distance of the contact point from ``T1`` (``Rc1``). [m]
    pitch_radius_1, pitch_radius_2 : float
        Operating pitch radii. [m]
    pressure_angle : float
        Operating pressure angle. [rad]
    pitch_line_velocity : float
        Pitch line velocity ``V``. [m/s]

    Returns
    -------
    ndarray
        Rolling velocity. [m/s]
    """
    rc1, rc2 = radii_of_curvature(
        position, (pitch_radius_1 + pitch_radius_2) * np.sin(pressure_angle)
    )
    return 0.5 * pitch_line_velocity * (rc1 / pitch_radius_1 + rc2 / pitch_radius_2)



# ---------------------------------------------------------------------------
# The pair
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class GearPair:
    """A pinion (gear 1, driving) in mesh with a gear (gear 2, driven).

    Parameters
    ----------
    pinion : SpurGear
        Driving gear 1.
    gear : SpurGear
        Driven gear 2.
    center_distance : float or None
        Operating centre distance; default: the tight (zero-backlash)
        distance for the profile shifts.  A distance below the tight one by
        at most :data:`TIGHT_MESH_TOLERANCE` module (published data with
        rounded profile shifts) is taken as tight mesh, with a
        :class:`GeometryWarning`. [m]
    backlash_allowance : float
        Normal backlash from tooth thinning, measured along the line of
        action; the backlash from an enlarged centre distance is added to
        it in :attr:`normal_backlash`. [m]
    """

    pinion: SpurGear
    gear: SpurGear
    center_distance: float | None = None
    backlash_allowance: float = 0.0

    def __post_init__(self):
        p, g = self.pinion, self.gear
        check(
            np.isclose(p.module, g.module, rtol=1e-9),
            "module",
            f"pinion and gear must have the same module/diametral pitch; got "
            f"{p.module * 1e3:.4g} mm and {g.module * 1e3:.4g} mm",
        )
        check(
            np.isclose(p.pressure_angle, g.pressure_angle, rtol=1e-9),
            "pressure_angle",
            f"pinion and gear must have the same pressure angle; got "
            f"{np.degrees(p.pressure_angle):.4g} and {np.degrees(g.pressure_angle):.4g} deg",
        )
        check(
            is_finite_number(self.backlash_allowance) and self.backlash_allowance >= 0,
            "backlash",
            f"must be a finite length >= 0; got {short_value(self.backlash_allowance)} m",
        )
        a_tight = self.tight_center_distance
        if self.center_distance is not None:
            check(
                is_finite_number(self.center_distance) and self.center_distance > 0,
                "center_distance",
                f"must be a finite length > 0; got {short_value(self.center_distance)} m",
            )
            tolerance = TIGHT_MESH_TOLERANCE * self.module
            check(
                a_tight - self.center_distance <= tolerance,
                "center_distance",
                f"{self.center_distance * 1e3:.7g} mm is below the tight-mesh distance "
                f"{a_tight * 1e3:.7g} mm by {(a_tight - self.center_distance) * 1e3:.4g} mm, more than the "
                f"tolerance of {TIGHT_MESH_TOLERANCE:g} module ({tolerance * 1e3:.4g} mm): the teeth would jam",
            )
            if self._center_distance_note is not None:
                warnings.warn(self._center_distance_note, GeometryWarning, stacklevel=3)
        a = self.operating_center_distance
        check(
            a < p.tip_radius + g.tip_radius,
            "center_distance",
            f"{a * 1e3:.7g} mm is not less than the sum of the tip radii, {(p.tip_radius + g.tip_radius) * 1e3:.7g} mm: "
            "the teeth never touch",
        )
        for tip_gear, root_gear, label in ((p, g, "pinion"), (g, p, "gear")):
            clearance = a - tip_gear.tip_radius - root_gear.root_radius
            check(
                clearance > 0,
                "center_distance",
                f"the {label} tips hit the mating root (tip-to-root clearance {clearance * 1e3:.3g} mm)",
            )
        # Involute interference: contact must stay on each gear's involute, i.e. above the
        # form circles (where the generated involute begins; above the base circle when
        # undercut, see generated_form_point), and inside the tangency points T1, T2.
        for driver, label, mate, along in (
            (p, "pinion", "gear", self.start_of_contact),
            (g, "gear", "pinion", self.line_of_action_length - self.end_of_contact),
        ):
            form_along = np.sqrt(max(driver.form_radius**2 - driver.base_radius**2, 0.0))
            if along >= form_along * (1 - 1e-9):
                continue
            contact_radius = np.sqrt(driver.base_radius**2 + max(along, 0.0) ** 2)
            where = (
                f"the {mate}'s tip reaches {(form_along - along) * 1e3:.3g} mm along the line of action "
                f"below the {label}'s form circle of radius {driver.form_radius * 1e3:.6g} mm"
            )
            if along <= 0:
                where += f" (and {-along * 1e3:.3g} mm inside its base circle)"
            else:
                where += f" (contact would begin at radius {contact_radius * 1e3:.6g} mm)"
            if driver.is_undercut:
                parameter = "teeth" if driver.profile_shift == 0 else "profile_shift"
                raise GearInputError(
                    parameter,
                    f"{driver.teeth} teeth with profile shift {driver.profile_shift:.4g} are undercut into the "
                    f"active profile: {where}; {driver.undercut_remedy}, or shorten the {mate}'s addendum",
                    label,
                )
            raise GearInputError("teeth", f"tips interfere: {where}")
        check(
            self.contact_ratio >= 1.0,
            "contact_ratio",
            f"{shown_apart(self.contact_ratio, 1.0)} is below 1: the teeth lose contact between pairs; "
            "increase the addendum, the teeth, or reduce the centre distance",
        )

    @property
    def _center_distance_note(self) -> str | None:
        """The note for a given centre distance taken as tight mesh, or None."""
        if self.center_distance is None:
            return None
        a_tight = self.tight_center_distance
        shortfall = a_tight - self.center_distance
        if shortfall <= 1e-9 * a_tight:  # round-off of the same number
            return None
        return (
            f"center_distance {self.center_distance * 1e3:.7g} mm is {shortfall * 1e6:.3g} µm below the tight-mesh "
            f"distance {a_tight * 1e3:.7g} mm for the profile shifts (within the tolerance of "
            f"{TIGHT_MESH_TOLERANCE:g} module); taken as tight mesh ({a_tight * 1e3:.7g} mm, no backlash from "
            "the centre distance)"
        )

    @property
    def notes(self) -> list[str]:
        """The :class:`GeometryWarning` texts of the pair and its gears (empty when there are none)."""
        note = self._center_distance_note
        return self.pinion.notes + self.gear.notes + ([] if note is None else [note])

    @classmethod
    def from_teeth(cls, teeth_1: int, teeth_2: int, module: float, **gear_kwargs) -> "GearPair":
        """Pair of two gears that differ only in their number of teeth (SI inputs)."""
        return cls(
            SpurGear(teeth_1, module, name="pinion", **gear_kwargs),
            SpurGear(teeth_2, module, name="gear", **gear_kwargs),
        )

    # -- centre distance and operating pitch --------------------------------
    @property
    def module(self) -> float:
        """Common module. [m]"""
        return self.pinion.module

    @property
    def gear_ratio(self) -> float:
        """``z2 / z1``. [-]"""
        return self.gear.teeth / self.pinion.teeth

    @property
    def reference_center_distance(self) -> float:
        """``(z1 + z2) m / 2``. [m]"""
        return self.pinion.pitch_radius + self.gear.pitch_radius

    @cached_property
    def tight_pressure_angle(self) -> float:
        """Operating pressure angle of the zero-backlash mesh. [rad]"""
        p, g = self.pinion, self.gear
        return operating_pressure_angle(p.teeth, g.teeth, p.pressure_angle, p.profile_shift, g.profile_shift)

    @property
    def tight_center_distance(self) -> float:
        """Centre distance of the zero-backlash mesh for the profile shifts. [m]"""
        phi = self.pinion.pressure_angle
        return self.reference_center_distance * np.cos(phi) / np.cos(self.tight_pressure_angle)

    @property
    def operating_center_distance(self) -> float:
        """Centre distance in use. [m]

        The given one, or the tight-mesh distance when none is given or the
        given one lies below it within :data:`TIGHT_MESH_TOLERANCE`.
        """
        if self.center_distance is None:
            return self.tight_center_distance
        return max(self.center_distance, self.tight_center_distance)

    @property
    def operating_pressure_angle(self) -> float:
        """Operating pressure angle ``arccos(Rb1 + Rb2) / a``. [rad]"""
        return float(np.arccos((self.pinion.base_radius + self.gear.base_radius) / self.operating_center_distance))

    @property
    def operating_pitch_radii(self) -> tuple[float, float]:
        """Operating pitch radii ``Rb / cos(phi_w)``. [m]"""
        c = np.cos(self.operating_pressure_angle)
        return self.pinion.base_radius / c, self.gear.base_radius / c

    @property
    def geometric_backlash(self) -> float:
        """Normal backlash that the centre distance alone creates. [m]

        Circular pitch on the operating pitch circle minus both tooth
        thicknesses there (Eq. II.12), times ``cos(phi_w)``.
        """
        p, g = self.pinion, self.gear
        rw1, rw2 = self.operating_pitch_radii
        pitch_w = 2 * np.pi * rw1 / p.teeth
        gap = pitch_w - float(p.thickness_at(rw1)) - float(g.thickness_at(rw2))
        return max(gap, 0.0) * np.cos(self.operating_pressure_angle)

    @property
    def normal_backlash(self) -> float:
        """Total backlash along the line of action. [m]"""
        return self.backlash_allowance + self.geometric_backlash

    # -- line of action (Figure II.13) ---------------------------------------
    @property
    def base_pitch(self) -> float:
        """Base pitch ``2 pi Rb1 / z1``. [m]"""
        return 2 * np.pi * self.pinion.base_radius / self.pinion.teeth

    @property
    def line_of_action_length(self) -> float:
        """Tangency length ``T1T2 = a sin(phi_w)`` (= Rc1 + Rc2, Eq. II.8). [m]"""
        return self.operating_center_distance * np.sin(self.operating_pressure_angle)

    @property
    def start_of_contact(self) -> float:
        """Point A, distance from ``T1``: the gear's tip circle on the line of action. [m]"""
        g = self.gear
        return self.line_of_action_length - np.sqrt(g.tip_radius**2 - g.base_radius**2)

    @property
    def end_of_contact(self) -> float:
        """Point D, distance from ``T1``: the pinion's tip circle on the line of action. [m]"""
        p = self.pinion
        return float(np.sqrt(p.tip_radius**2 - p.base_radius**2))

    @property
    def pitch_point(self) -> float:
        """Point P, distance from ``T1``: ``Rb1 tan(phi_w)``. [m]"""
        return self.pinion.base_radius * np.tan(self.operating_pressure_angle)

    @property
    def path_of_contact(self) -> float:
        """Length ``AD`` of the path of contact. [m]"""
        return self.end_of_contact - self.start_of_contact

    @property
    def contact_ratio(self) -> float:
        """Transverse contact ratio ``AD / base pitch``. [-]"""
        return self.path_of_contact / self.base_pitch

    @property
    def line_of_action_points(self) -> dict[str, float]:
        """Points A, B, P, C, D as distances from ``T1``. [m]

        ``B = D - pb`` and ``C = A + pb`` (Figure II.13): a pair at B is one
        base pitch behind the pair leaving at D, a pair at C one base pitch
        ahead of the pair entering at A.  For contact ratios of 2 or more
        ``B`` lies past ``C``, and the single-contact zone vanishes (high
        contact ratio gears); :attr:`contact_zones` gives the zones for any
        contact ratio.
        """
        a, d, pb = self.start_of_contact, self.end_of_contact, self.base_pitch
        return {"A": a, "B": d - pb, "P": self.pitch_point, "C": a + pb, "D": d}

    @property
    def contact_zones(self) -> list[tuple[float, float, int]]:
        """Zones of the path A to D and how many tooth pairs are in contact while a pair is in each.

        A pair at ``s`` shares the load with the pairs ``k`` base pitches
        ahead and behind that are on the path, so the count changes at every
        ``A + k pb`` and ``D - k pb``.  Contact ratio 1.7: ``[(A, B, 2),
        (B, C, 1), (C, D, 2)]``; from 2 to 3 the zones alternate between 3
        and 2 pairs.

        Returns
        -------
        list of (start, end, pairs)
            Distances from ``T1`` [m] and the number of pairs in contact [-].
        """
        a, d, pb = self.start_of_contact, self.end_of_contact, self.base_pitch
        reach = int(np.floor(self.contact_ratio)) + 1
        steps = np.arange(1, reach + 1) * pb
        edges = np.concatenate([[a, d], a + steps, d - steps])
        edges = np.unique(edges[(edges >= a) & (edges <= d)])
        zones = []
        for start, end in zip(edges[:-1], edges[1:]):
            if end - start <= 1e-12 * pb:
                continue
            middle = 0.5 * (start + end) + np.arange(-reach, reach + 1) * pb
            zones.append((float(start), float(end), int(np.count_nonzero((middle >= a) & (middle <= d)))))
        return zones

    @property
    def path_points(self) -> dict[str, float]:
        """Points A, B, P, C, D measured from A along the line of action. [m]"""
        a = self.start_of_contact
        return {k: v - a for k, v in self.line_of_action_points.items()}

    @property
    def roll_angles(self) -> dict[str, float]:
        """Pinion roll angles at A, B, P, C, D (distance from T1 over Rb1, Eq. II.2). [rad]"""
        rb1 = self.pinion.base_radius
        return {k: v / rb1 for k, v in self.line_of_action_points.items()}

    def contact_radii(self, position):
        """Radii of the contact point on the pinion and the gear.

        Parameters
        ----------
        position : array_like
            Distance of the contact point from ``T1``. [m]

        Returns
        -------
        r1, r2 : ndarray
            Radii on the pinion and on the gear. [m]
        """
        rc1, rc2 = self.radii_of_curvature(position)
        return np.hypot(self.pinion.base_radius, rc1), np.hypot(self.gear.base_radius, rc2)

    def radii_of_curvature(self, position):
        """Profile radii of curvature at a contact point (Eqs. II.8-II.10). [m]"""
        return radii_of_curvature(position, self.line_of_action_length)

    def pitch_line_velocity(self, pinion_speed_rpm: float) -> float:
        """Pitch line velocity on the operating pitch circle. [m/s]

        Parameters
        ----------
        pinion_speed_rpm : float
            Pinion speed. [rpm]
        """
        return self.operating_pitch_radii[0] * pinion_speed_rpm * 2 * np.pi / 60.0

    def sliding_velocity(self, position, pinion_speed_rpm: float):
        """Sliding velocity along the path (Eq. II.11). [m/s]

        Parameters
        ----------
        position : array_like
            Distance of the contact point from ``T1``. [m]
        pinion_speed_rpm : float
            Pinion speed. [rpm]
        """
        rw1, rw2 = self.operating_pitch_radii
        return sliding_velocity(position, rw1, rw2, self.operating_pressure_angle, self.pitch_line_velocity(pinion_speed_rpm))

    def rolling_velocity(self, position, pinion_speed_rpm: float):
        """Mean rolling velocity along the path. [m/s]"""
        rw1, rw2 = self.operating_pitch_radii
        return rolling_velocity(position, rw1, rw2, self.operating_pressure_angle, self.pitch_line_velocity(pinion_speed_rpm))

    def contact_positions(self, count: int = 121):
        """Evenly spaced contact positions from A to D, distances from ``T1``. [m]"""
        if count < 2:
            raise ValueError(f"count must be >= 2; got {count}")
        return np.linspace(self.start_of_contact, self.end_of_contact, count)

    def to_dict(self) -> dict:
        """Geometry summary in SI, with the unit in every key."""

        def gear_dict(g: SpurGear) -> dict:
            return {
                "teeth": g.teeth,
                "module_m": g.module,
                "diametral_pitch_per_in": g.diametral_pitch,
                "pressure_angle_deg": float(np.degrees(g.pressure_angle)),
                "profile_shift": g.profile_shift,
                "face_width_m": g.face_width,
                "pitch_radius_m": g.pitch_radius,
                "base_radius_m": g.base_radius,
                "tip_radius_m": g.tip_radius,
                "root_radius_m": g.root_radius,
                "form_radius_m": g.form_radius,
                "root_fillet_radius_m": g.fillet_radius,
                "tooth_thickness_at_pitch_m": g.pitch_tooth_thickness,
                "tip_thickness_m": g.tip_thickness,
            }

        return {
            "pinion": gear_dict(self.pinion),
            "gear": gear_dict(self.gear),
            "geometry": {
                "contact_ratio": self.contact_ratio,
                "gear_ratio": self.gear_ratio,
                "base_pitch_m": self.base_pitch,
                "center_distance_m": self.operating_center_distance,
                "operating_pressure_angle_deg": float(np.degrees(self.operating_pressure_angle)),
                "line_of_action_length_m": self.line_of_action_length,
                "path_of_contact_m": self.path_of_contact,
                "normal_backlash_m": self.normal_backlash,
                "path_m": self.path_points,
                "roll_angle_deg": {k: float(np.degrees(v)) for k, v in self.roll_angles.items()},
            },
        }
