"""Profile modifications a designer enters, and each tooth pair's separation (beyond the report).

The report models perfect involutes; its successors (NASA's DANST, the
memoranda of Lin, Oswald and Townsend on profile modification) add the
deviations that make gears quiet: tip and root relief, a profile slope
error and a measured profile.  This module holds them per gear and turns
them into each tooth pair's *separation* ``e`` along the line of action,
which :func:`gearlib.mesh.mesh_cycle` shares the load with.

Positions and roll angles
-------------------------
* A deviation is measured along the line of action (normal to the
  involute), **positive where material is removed** (the report's
  Eq. II.48, as :func:`gearlib.mesh.mesh_cycle`'s ``profile_error``).
* Each gear's deviation is a function of that gear's own *roll angle*
  ``beta = sqrt(r^2 - Rb^2) / Rb`` (Eq. II.2), measured from its base
  circle's tangency point (its interference point ``T``).
* A contact at distance ``s`` from ``T1`` along the line of action lies at
  pinion roll angle ``s / Rb1`` and gear roll angle ``(T1T2 - s) / Rb2``.
  The pinion's tip meets the line of action at D, its start of active
  profile at A; the gear's tip at A, its start of active profile at D.
* The *active profile* of a gear is the part that touches the mate: from
  its start of active profile (SAP) to its tip, in roll angle
  :func:`active_profile`.

Relief shapes
-------------
A relief grows from zero at its start to its ``amount`` at the end of the
active profile it relieves (the tip for tip relief, the SAP for root
relief), linearly or parabolically in roll angle (:func:`relief_curve`)::

    linear:     amount * u          u = (beta - start) / (end - start), in [0, 1]
    parabolic:  amount * u**2

Its start is given as a roll angle of that gear [rad], a diameter [m], or
a length along the line of action [m] measured from the end it relieves
(from the tip for tip relief, from the SAP for root relief); all three
become a roll angle (:func:`relief_start_roll_angle`), so they give the
same curve.

How deep a relief may be
------------------------
A relief may remove at most half the tooth's thickness at the end it
relieves, measured normal to the profile: a flank moved by ``delta`` along
the normal turns the involute by ``delta / Rb``, which thins the circular
thickness at radius ``r`` by ``delta / cos(alpha_r)`` per flank, so with
both flanks relieved alike the tooth is gone at
``delta = t(r) cos(alpha_r) / 2`` (:func:`maximum_relief`).  Real reliefs
are a few per cent of that (tens of micrometres on millimetre teeth).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .geometry import GearInputError, GearPair, SpurGear, pressure_angle_at_radius, roll_angle

RELIEF_SHAPES = ("linear", "parabolic")
"""Shapes of a relief: the exponent of :func:`relief_curve` is 1 or 2."""

START_GIVEN_AS = ("roll_angle", "diameter", "length")
"""How a relief's start is given: a roll angle [rad], a diameter [m], or a length along the line of action [m]."""

TABLE_ABSCISSAE = ("roll_angle", "diameter")
"""What a measured deviation table is tabulated over: roll angle [rad] or diameter [m]."""

GEARS = ("pinion", "gear")

_EDGE = 1e-9
"""Relative slack on the ends of the active profile for starts and table points given on them. [-]"""


def _finite(value) -> bool:
    try:
        return bool(np.isfinite(float(value)))
    except (TypeError, ValueError, OverflowError):
        return False


# ---------------------------------------------------------------------------
# Pure functions
# ---------------------------------------------------------------------------


def relief_curve(roll_angle, start, end, amount, shape: str = "linear"):
    """Relief of one flank against its roll angle.

    Zero from the start inwards, ``amount`` at ``end``, monotonic between,
    and held at ``amount`` beyond ``end``.  ``end`` may lie on either side
    of ``start`` (tip relief: ``end > start``; root relief: ``end < start``).

    Parameters
    ----------
    roll_angle : array_like
        Roll angles of the gear where the relief is wanted. [rad]
    start, end : float
        Roll angle where the relief starts (zero) and where it is ``amount``. [rad]
    amount : float
        Relief at ``end``, along the line of action, ``>= 0``. [m]
    shape : {"linear", "parabolic"}
        Linear or parabolic (quadratic, tangent to the involute at the start) in roll angle.

    Returns
    -------
    ndarray
        Material removed, along the line of action. [m]
    """
    exponent = RELIEF_SHAPES.index(shape) + 1
    span = end - start
    if span == 0:
        return np.zeros_like(np.asarray(roll_angle, dtype=float))
    fraction = np.clip((np.asarray(roll_angle, dtype=float) - start) / span, 0.0, 1.0)
    return amount * fraction**exponent


def maximum_relief(gear: SpurGear, radius) -> np.ndarray:
    """Deepest relief that leaves a tooth at ``radius``: half its thickness, normal to the profile. [m]

    ``t(r) cos(alpha_r) / 2`` with ``t`` the circular thickness (Eq. II.12)
    and ``alpha_r`` the pressure angle at ``r`` (module docstring, How deep a relief may be).

    Parameters
    ----------
    gear : SpurGear
        The gear.
    radius : array_like
        Radius on its involute. [m]
    """
    radius = np.asarray(radius, dtype=float)
    return 0.5 * gear.thickness_at(radius) * np.cos(pressure_angle_at_radius(radius, gear.base_radius))


def active_profile(pair: GearPair, which: str) -> tuple[float, float]:
    """Roll angles of a gear's start of active profile and of its tip. [rad]

    The pinion's active profile runs from A to D on the line of action, the
    gear's from D to A (module docstring, Positions and roll angles).

    Parameters
    ----------
    pair : GearPair
        The gear pair.
    which : {"pinion", "gear"}
        Which gear.
    """
    if which == "pinion":
        return pair.start_of_contact / pair.pinion.base_radius, pair.end_of_contact / pair.pinion.base_radius
    if which == "gear":
        length = pair.line_of_action_length
        return (length - pair.end_of_contact) / pair.gear.base_radius, (length - pair.start_of_contact) / pair.gear.base_radius
    raise ValueError(f"which must be one of {GEARS}; got {which!r}")


def roll_angles_at(pair: GearPair, position):
    """Pinion and gear roll angles of a contact at ``position`` on the line of action.

    Parameters
    ----------
    pair : GearPair
        The gear pair.
    position : array_like
        Distance of the contact point from ``T1``. [m]

    Returns
    -------
    pinion, gear : ndarray
        Roll angles ``s / Rb1`` and ``(T1T2 - s) / Rb2`` (Eq. II.2). [rad]
    """
    s = np.asarray(position, dtype=float)
    return s / pair.pinion.base_radius, (pair.line_of_action_length - s) / pair.gear.base_radius


# ---------------------------------------------------------------------------
# What a designer enters
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Relief:
    """A tip or root relief of one gear.

    Parameters
    ----------
    amount : float
        Material removed at the end of the active profile it relieves (tip
        or start of active profile), along the line of action, ``>= 0``;
        0 for none. [m]
    start : float or None
        Where it starts, in the unit ``start_given_as`` says; required when
        ``amount > 0``.
    start_given_as : {"roll_angle", "diameter", "length"}
        ``start`` is a roll angle of this gear [rad], a diameter [m], or a
        length along the line of action from the end it relieves [m].
    shape : {"linear", "parabolic"}
        Shape in roll angle (:func:`relief_curve`).
    """

    amount: float = 0.0
    start: float | None = None
    start_given_as: str = "roll_angle"
    shape: str = "linear"

    def check(self, name: str, gear: str | None = None) -> None:
        """Raise :class:`GearInputError` naming ``<name>``, ``<name>_start`` or ``<name>_shape`` where a rule is broken."""
        if not (_finite(self.amount) and self.amount >= 0):
            raise GearInputError(name, f"must be a finite length >= 0; got {self.amount!r} m", gear)
        if self.shape not in RELIEF_SHAPES:
            raise GearInputError(f"{name}_shape", f"must be one of {', '.join(RELIEF_SHAPES)}; got {self.shape!r}", gear)
        if self.start_given_as not in START_GIVEN_AS:
            raise GearInputError(f"{name}_start", f"must be given as one of {', '.join(START_GIVEN_AS)}; got {self.start_given_as!r}", gear)
        if self.start is None:
            if self.amount > 0:
                raise GearInputError(f"{name}_start", f"must be given with {name} = {self.amount:.4g} m (a roll angle, a diameter or a length)", gear)
            return
        if not _finite(self.start) or (self.start_given_as != "roll_angle" and self.start < 0):
            unit = "rad" if self.start_given_as == "roll_angle" else "m"
            raise GearInputError(f"{name}_start", f"must be a finite {self.start_given_as.replace('_', ' ')}{' >= 0' if unit == 'm' else ''}; got {self.start!r} {unit}", gear)

    @property
    def active(self) -> bool:
        """True when it removes material (``amount > 0``)."""
        return self.amount > 0


@dataclass(frozen=True)
class MeasuredDeviation:
    """A measured profile deviation of one gear, tabulated over roll angle or diameter.

    Between the points it is interpolated linearly; beyond the first and the
    last point it keeps their values.

    Parameters
    ----------
    abscissa : sequence of float
        Roll angles [rad] or diameters [m], strictly increasing or strictly decreasing.
    deviation : sequence of float
        Deviation at each point, positive where material is removed. [m]
    abscissa_is : {"roll_angle", "diameter"}
        What ``abscissa`` holds.
    """

    abscissa: tuple
    deviation: tuple
    abscissa_is: str = "roll_angle"

    def __post_init__(self):
        object.__setattr__(self, "abscissa", tuple(float(v) for v in np.ravel(self.abscissa)))
        object.__setattr__(self, "deviation", tuple(float(v) for v in np.ravel(self.deviation)))

    def check(self, gear: str | None = None) -> None:
        """Raise :class:`GearInputError` naming ``deviation_<abscissa>`` or ``deviation`` where a rule is broken."""
        if self.abscissa_is not in TABLE_ABSCISSAE:
            raise GearInputError("deviation_table", f"must be tabulated over one of {', '.join(TABLE_ABSCISSAE)}; got {self.abscissa_is!r}", gear)
        name = f"deviation_{self.abscissa_is}"
        x, y = np.array(self.abscissa), np.array(self.deviation)
        if x.size < 2:
            raise GearInputError(name, f"must hold at least 2 points; got {x.size}", gear)
        if y.size != x.size:
            raise GearInputError("deviation", f"must hold one value per point of {name} ({x.size}); got {y.size}", gear)
        if not np.all(np.isfinite(x)):
            raise GearInputError(name, f"must be finite; got {list(x[~np.isfinite(x)])[:3]}", gear)
        if not np.all(np.isfinite(y)):
            raise GearInputError("deviation", f"must be finite; got {list(y[~np.isfinite(y)])[:3]}", gear)
        step = np.diff(x)
        if not (np.all(step > 0) or np.all(step < 0)):
            where = int(np.argmax(step * np.sign(step[0] or 1.0) <= 0))
            shown = [self._shown(v) for v in x[where : where + 2]]
            raise GearInputError(name, f"must be strictly monotonic; got {shown[0]} then {shown[1]} (points {where + 1} and {where + 2})", gear)

    def _shown(self, value: float) -> str:
        """An abscissa for a message: roll angles in deg, diameters in mm."""
        return f"{np.degrees(value):.4g} deg" if self.abscissa_is == "roll_angle" else f"{value * 1e3:.5g} mm"

    def roll_angles(self, gear: SpurGear) -> np.ndarray:
        """The table's abscissae as roll angles of ``gear`` (Eq. II.2). [rad]"""
        x = np.array(self.abscissa)
        return x if self.abscissa_is == "roll_angle" else roll_angle(x / 2, gear.base_radius)


@dataclass(frozen=True)
class ProfileModification:
    """The profile deviations of one gear (all its teeth alike).

    The deviations add up: tip relief, root relief, slope error and the
    measured table.  Positive is material removed, along the line of action.

    Parameters
    ----------
    tip_relief : Relief
        Relief at the tip (its ``amount`` is at the tip circle).
    root_relief : Relief
        Relief at the root end of the active profile (its ``amount`` is at
        the start of active profile in the pair).
    slope_error : float
        Profile slope error: the deviation grows linearly in roll angle from
        zero at the start of active profile to ``slope_error`` at the tip
        (positive: more material removed towards the tip). [m]
    measured : MeasuredDeviation or None
        A measured deviation table.
    """

    tip_relief: Relief = field(default_factory=Relief)
    root_relief: Relief = field(default_factory=Relief)
    slope_error: float = 0.0
    measured: MeasuredDeviation | None = None

    def __post_init__(self):
        self.check()

    def check(self, gear: str | None = None) -> None:
        """The rules that do not need the gear pair (the pair's are in :func:`gear_deviation`)."""
        self.tip_relief.check("tip_relief", gear)
        self.root_relief.check("root_relief", gear)
        if not _finite(self.slope_error):
            raise GearInputError("slope_error", f"must be a finite length; got {self.slope_error!r} m", gear)
        if self.measured is not None:
            self.measured.check(gear)

    @property
    def is_zero(self) -> bool:
        """True when it removes nothing anywhere."""
        no_table = self.measured is None or not any(self.measured.deviation)
        return not self.tip_relief.active and not self.root_relief.active and self.slope_error == 0 and no_table


NO_MODIFICATION = ProfileModification()
"""A perfect involute."""


# ---------------------------------------------------------------------------
# Resolving them against the pair
# ---------------------------------------------------------------------------


def _gear_of(pair: GearPair, which: str) -> SpurGear:
    if which not in GEARS:
        raise ValueError(f"which must be one of {GEARS}; got {which!r}")
    return pair.pinion if which == "pinion" else pair.gear


def relief_start_roll_angle(relief: Relief, pair: GearPair, which: str, name: str = "tip_relief") -> float:
    """A relief's start as a roll angle of its gear, checked against the active profile. [rad]

    Parameters
    ----------
    relief : Relief
        The relief, with a start.
    pair : GearPair
        The gear pair.
    which : {"pinion", "gear"}
        The gear it belongs to.
    name : {"tip_relief", "root_relief"}
        Which relief it is: a length is measured from the tip or from the start of active profile.

    Raises
    ------
    GearInputError
        ``<name>_start`` outside the active profile (between the start of
        active profile and the tip).
    """
    gear = _gear_of(pair, which)
    sap, tip = active_profile(pair, which)
    given = relief.start_given_as
    if given == "roll_angle":
        start, shown = float(relief.start), f"{np.degrees(relief.start):.4g} deg roll angle"
    elif given == "diameter":
        radius = relief.start / 2
        if radius < gear.base_radius:
            raise GearInputError(f"{name}_start", f"diameter {relief.start * 1e3:.5g} mm lies inside the base circle (diameter {2 * gear.base_radius * 1e3:.5g} mm)", which)
        start, shown = float(roll_angle(radius, gear.base_radius)), f"diameter {relief.start * 1e3:.5g} mm"
    else:
        step = relief.start / gear.base_radius
        start = tip - step if name == "tip_relief" else sap + step
        shown = f"length {relief.start * 1e3:.4g} mm from the {'tip' if name == 'tip_relief' else 'start of active profile'}"
    slack = _EDGE * max(abs(tip), 1.0)
    if not sap - slack <= start <= tip + slack:
        radii = np.hypot(1.0, np.array([sap, tip])) * gear.base_radius
        raise GearInputError(
            f"{name}_start",
            f"must lie on the active profile, roll angle {np.degrees(sap):.4g} to {np.degrees(tip):.4g} deg "
            f"(diameter {2 * radii[0] * 1e3:.5g} to {2 * radii[1] * 1e3:.5g} mm); got {shown} "
            f"(roll angle {np.degrees(start):.4g} deg)",
            which,
        )
    return float(np.clip(start, sap, tip))


def check_against_pair(modification: ProfileModification, pair: GearPair, which: str) -> None:
    """The rules that need the pair: starts on the active profile, reliefs not deeper than the tooth, the table on the profile.

    Raises
    ------
    GearInputError
        Naming the key (``tip_relief``, ``root_relief_start``,
        ``deviation_diameter``, ...) and ``which`` gear.
    """
    gear = _gear_of(pair, which)
    modification.check(which)
    sap, tip = active_profile(pair, which)
    for name, relief, at in (("tip_relief", modification.tip_relief, tip), ("root_relief", modification.root_relief, sap)):
        if relief.start is not None:
            relief_start_roll_angle(relief, pair, which, name)
        if not relief.active:
            continue
        radius = float(np.hypot(1.0, at)) * gear.base_radius
        deepest = float(maximum_relief(gear, radius))
        if relief.amount > deepest:
            raise GearInputError(
                name,
                f"must be at most half the tooth's thickness normal to the profile at the "
                f"{'tip' if name == 'tip_relief' else 'start of active profile'} ({deepest * 1e6:.4g} µm); got {relief.amount * 1e6:.4g} µm",
                which,
            )
    if modification.measured is not None:
        x = modification.measured.roll_angles(gear)
        slack = _EDGE * max(abs(tip), 1.0)
        outside = (x < sap - slack) | (x > tip + slack)
        if np.any(outside):
            table = modification.measured
            shown = table._shown(np.array(table.abscissa)[outside][0])
            radii = np.hypot(1.0, np.array([sap, tip])) * gear.base_radius
            raise GearInputError(
                f"deviation_{table.abscissa_is}",
                f"must lie on the active profile, roll angle {np.degrees(sap):.4g} to {np.degrees(tip):.4g} deg "
                f"(diameter {2 * radii[0] * 1e3:.5g} to {2 * radii[1] * 1e3:.5g} mm); got {shown}",
                which,
            )
    for name, relief in (("tip_relief", modification.tip_relief), ("root_relief", modification.root_relief)):
        if relief.active and relief_start_roll_angle(relief, pair, which, name) == (tip if name == "tip_relief" else sap):
            given = {"roll_angle": "_start", "diameter": "_start_diameter", "length": "_start_length"}[relief.start_given_as]
            end = "the tip" if name == "tip_relief" else "the start of active profile"
            raise GearInputError(f"{name}{given}", f"must leave the relief a length: it starts at {end}, so the "
                                 f"{relief.amount * 1e6:.4g} µm {name.replace('_', ' ')} would remove nothing", which)
    _check_total_depth(modification, pair, which)


def _depth(value: float) -> str:
    """A depth of material for a message: µm up to a millimetre, mm beyond."""
    return f"{value * 1e6:.4g} µm" if abs(value) < 1e-3 else f"{value * 1e3:.5g} mm"


def _adds(deviation: float) -> str:
    """What a deviation does, for a message: "adds 3 µm" (negative) or "removes 2 µm"."""
    return f"adds {_depth(-deviation)}" if deviation < 0 else f"removes {_depth(abs(deviation))}"


PROFILE_CHECK_POINTS = 241
"""Roll angles over the active profile (and the measured table's points) at which the modifications' sum is
checked against the tooth's half thickness (:func:`check_against_pair`). [-]"""


def _shares(modification: ProfileModification, pair: GearPair, which: str, roll: float) -> dict[str, float]:
    """What each part of ``modification`` (tip_relief, root_relief, slope_error, deviation: the case keys) removes at one
    roll angle of its gear, for a message naming the part responsible. [m]"""
    parts = {
        "tip_relief": ProfileModification(tip_relief=modification.tip_relief),
        "root_relief": ProfileModification(root_relief=modification.root_relief),
        "slope_error": ProfileModification(slope_error=modification.slope_error),
        "deviation": ProfileModification(measured=modification.measured),
    }
    at = np.array([roll], dtype=float)
    return {name: float(_summed(part, pair, which, at)[0]) for name, part in parts.items()}


def _check_total_depth(modification: ProfileModification, pair: GearPair, which: str) -> None:
    """Refuse modifications whose sum removes more than half the tooth's thickness anywhere on the active profile.

    The key named is the part that removes most there (``tip_relief``, ``root_relief``, ``slope_error`` or
    ``deviation``); the message gives every part's share.
    """
    gear = _gear_of(pair, which)
    sap, tip = active_profile(pair, which)
    roll = np.linspace(sap, tip, PROFILE_CHECK_POINTS)
    if modification.measured is not None:
        roll = np.union1d(roll, np.clip(modification.measured.roll_angles(gear), sap, tip))
    total = _summed(modification, pair, which, roll)
    radius = np.hypot(1.0, roll) * gear.base_radius
    deepest = maximum_relief(gear, radius)
    worst = int(np.argmax(total - deepest))
    if total[worst] <= deepest[worst]:
        return
    shares = {name: share for name, share in _shares(modification, pair, which, roll[worst]).items() if share != 0.0}
    key = max(shares, key=shares.get)
    listed = ", ".join(f"{name} {_depth(share)}" for name, share in shares.items())
    raise GearInputError(
        key,
        f"the modifications must remove at most half the tooth's thickness normal to the profile; at roll angle "
        f"{np.degrees(roll[worst]):.4g} deg (diameter {2 * radius[worst] * 1e3:.5g} mm) that is {_depth(deepest[worst])}, "
        f"and they remove {_depth(total[worst])} ({listed})",
        which,
    )


def gear_deviation(modification: ProfileModification | None, pair: GearPair, which: str, roll_angle_of_gear):
    """One gear's profile deviation at its own roll angles.

    The sum of its tip relief, root relief, slope error (zero at the start
    of active profile, ``slope_error`` at the tip) and measured table.

    Parameters
    ----------
    modification : ProfileModification or None
        The gear's deviations; None for a perfect involute.
    pair : GearPair
        The gear pair (the active profile depends on the mate).
    which : {"pinion", "gear"}
        The gear.
    roll_angle_of_gear : array_like
        Roll angles of that gear. [rad]

    Returns
    -------
    ndarray
        Material removed, along the line of action. [m]

    Raises
    ------
    GearInputError
        See :func:`check_against_pair`.
    """
    roll = np.asarray(roll_angle_of_gear, dtype=float)
    if modification is None:
        return np.zeros_like(roll)
    check_against_pair(modification, pair, which)
    return _summed(modification, pair, which, roll)


def _summed(modification: ProfileModification, pair: GearPair, which: str, roll: np.ndarray) -> np.ndarray:
    """:func:`gear_deviation` of a modification already checked against the pair. [m]"""
    gear = _gear_of(pair, which)
    sap, tip = active_profile(pair, which)
    total = np.zeros_like(roll)
    tip_relief, root_relief = modification.tip_relief, modification.root_relief
    if tip_relief.active:
        start = relief_start_roll_angle(tip_relief, pair, which, "tip_relief")
        total = total + relief_curve(roll, start, tip, tip_relief.amount, tip_relief.shape)
    if root_relief.active:
        start = relief_start_roll_angle(root_relief, pair, which, "root_relief")
        total = total + relief_curve(roll, start, sap, root_relief.amount, root_relief.shape)
    if modification.slope_error:
        total = total + modification.slope_error * (roll - sap) / (tip - sap)
    if modification.measured is not None:
        x, y = modification.measured.roll_angles(gear), np.array(modification.measured.deviation)
        order = np.argsort(x)
        total = total + np.interp(roll, x[order], y[order])
    return total


def pair_separation(pair: GearPair, position, pinion_modification=None, gear_modification=None):
    """Separation of a tooth pair at a contact position: both teeth's deviations there.

    ``e(s) = dev_pinion(s / Rb1) + dev_gear((T1T2 - s) / Rb2)``: the gap a
    pair must close, along the line of action, before it carries load
    (positive where material is removed, Eq. II.48).

    Parameters
    ----------
    pair : GearPair
        The gear pair.
    position : array_like
        Distance of the contact point from ``T1``, on the path A to D. [m]
    pinion_modification, gear_modification : ProfileModification or None
        Each gear's deviations; None for a perfect involute.

    Returns
    -------
    ndarray
        The separation at each position. [m]
    """
    pinion_roll, gear_roll = roll_angles_at(pair, position)
    return gear_deviation(pinion_modification, pair, "pinion", pinion_roll) + gear_deviation(gear_modification, pair, "gear", gear_roll)


def check_added_material(pair: GearPair, pinion_modification=None, gear_modification=None, points: int = PROFILE_CHECK_POINTS) -> None:
    """Refuse modifications that add more material to a tooth pair than the backlash leaves room for.

    A pair's separation (:func:`pair_separation`, negative where material is
    added) must be ``>= -backlash`` all along the path of contact, so that
    the drive flanks let go before the back flanks strike (the dynamic
    model's rule, :class:`gearlib.dynamics.GearSystem`).

    Raises
    ------
    GearInputError
        Naming the key of the gear and the part (``deviation``,
        ``slope_error``, ...) that adds most at the worst position; its
        ``gear`` is that gear.
    """
    position = pair.contact_positions(points)
    rolls = dict(zip(GEARS, roll_angles_at(pair, position)))
    modifications = {"pinion": pinion_modification, "gear": gear_modification}
    deviations = {}  # each gear's deviation along the path (checked once: pair_separation would check each again)
    for which, modification in modifications.items():
        if modification is None:
            deviations[which] = np.zeros_like(rolls[which])
        else:
            check_against_pair(modification, pair, which)
            deviations[which] = _summed(modification, pair, which, rolls[which])
    separation = deviations["pinion"] + deviations["gear"]  # pair_separation's sum
    worst = int(np.argmin(separation))
    backlash = pair.normal_backlash
    if separation[worst] >= -backlash:
        return
    own = {which: float(deviations[which][worst]) for which in GEARS}
    which = min(own, key=own.get)
    shares = _shares(modifications[which], pair, which, rolls[which][worst])
    key = min(shares, key=shares.get)
    raise GearInputError(
        key,
        f"the two gears' modifications must add at most the normal backlash ({_depth(backlash)}: [mesh] backlash, and centre_distance) of material to a tooth pair, so that "
        f"the drive flanks let go before the back flanks strike; at {_depth(position[worst] - pair.start_of_contact)} along the "
        f"path of contact from its start (pinion roll angle {np.degrees(rolls['pinion'][worst]):.4g} deg) they add "
        f"{_depth(-separation[worst])} (the pinion {_adds(own['pinion'])}, the gear {_adds(own['gear'])})",
        which,
    )


def deviation_curve(modification: ProfileModification | None, pair: GearPair, which: str, points: int = 121):
    """A gear's deviation over its active profile, start of active profile to tip.

    Parameters
    ----------
    modification : ProfileModification or None
        The gear's deviations.
    pair : GearPair
        The gear pair.
    which : {"pinion", "gear"}
        The gear.
    points : int
        Number of points, ``>= 2``. [-]

    Returns
    -------
    roll_angle, diameter, deviation : ndarray
        Roll angle [rad], diameter [m] and deviation [m] at each point.
    """
    if points < 2:
        raise ValueError(f"points must be >= 2; got {points}")
    sap, tip = active_profile(pair, which)
    roll = np.linspace(sap, tip, int(points))
    gear = _gear_of(pair, which)
    return roll, 2 * gear.base_radius * np.hypot(1.0, roll), gear_deviation(modification, pair, which, roll)


def default_relief_length(pair: GearPair) -> float:
    """Length of the tip's last extra-contact zone, ``(eps - floor(eps)) pb``: ``D - C`` below contact ratio 2. [m]

    Over it the pair leaving at the tip shares the load with one pair more
    than the fewest in contact; a tip relief over this length eases the pair
    in and out (the report's §II.4 double-contact length for low contact
    ratio gears).  A whole-number contact ratio gives one base pitch.
    """
    ratio = pair.contact_ratio
    fraction = ratio - np.floor(ratio)
    return float((fraction if fraction > 1e-9 else 1.0) * pair.base_pitch)


def symmetric_tip_relief(pair: GearPair, amount: float, length: float | None = None, shape: str = "linear") -> ProfileModification:
    """A tip relief of ``amount`` over ``length`` of the path from the tip, for either gear of ``pair``.

    Parameters
    ----------
    pair : GearPair
        The gear pair.
    amount : float
        Relief at the tip, along the line of action, ``>= 0``. [m]
    length : float or None
        Length along the line of action from the tip where it starts;
        default :func:`default_relief_length`. [m]
    shape : {"linear", "parabolic"}
        Its shape.
    """
    length = default_relief_length(pair) if length is None else length
    return ProfileModification(tip_relief=Relief(amount, length, "length", shape))
