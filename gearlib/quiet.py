"""Quiet gears (beyond the report): tip relief and contact ratio against transmission error and dynamic load.

The studies of the chapter ``notebooks/08_quiet_gears.ipynb``.  The report
models perfect involutes of contact ratio below 2; its successors (NASA's
DANST and the memoranda of Lin, Oswald, Townsend and Liou) asked how much
tip relief, from where, and how high a contact ratio make gears quiet.
Each function here takes a :class:`gearlib.case.Case`, changes one thing
(the tip relief of both gears, the load, the addendum) with
:func:`dataclasses.replace`, and calls :func:`gearlib.mesh.mesh_cycle`
(through :meth:`Case.mesh_cycle`) or :func:`gearlib.study.speed_sweep`.

* :func:`harris_map`: peak-to-peak loaded static transmission error against
  load for several reliefs (Harris's map, report reference 6).
* :func:`relief_study`: the dynamic factor against speed, both branches,
  for several reliefs.
* :func:`best_relief`: the relief amount (and length) whose envelope peak
  over an operating speed range is lowest, on a grid.
* :func:`contact_ratio_variant` and :func:`contact_ratio_study`: the same
  system with other contact ratios, made by the addendum.
* :func:`relief_load_effect`: the report's remark 8 (the dynamic factor falls
  as the load rises) with a relief present.

Every dynamic number is named by its branch (``"up"``, ``"down"`` or
``"both"``, :attr:`gearlib.study.SweepResult.branch`); the design value is
the envelope of both.  SI units throughout, as the rest of the core.

A relief here is the same on both gears (:class:`TipRelief`): an amount at
the tip, and where it starts, as a length along the line of action from the
tip (default :func:`gearlib.modification.default_relief_length`, the tip's
extra-contact zone ``D - C``) or as a roll angle of each gear.
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .mesh import check_contact_ratio, pairs_per_cycle
from .modification import ProfileModification, Relief, check_against_pair, default_relief_length, symmetric_tip_relief
from .study import SweepResult, speed_sweep

MICROINCH = 0.0254e-6
"""One microinch. [m]"""


@dataclass(frozen=True)
class TipRelief:
    """A tip relief given to both gears alike.

    Parameters
    ----------
    amount : float
        Material removed at the tip, along the line of action, ``>= 0``; 0 for none. [m]
    length : float or None
        Where it starts: a length along the line of action from the tip
        (default :func:`gearlib.modification.default_relief_length`). [m]
    start_roll_angle : float or None
        Where it starts as a roll angle of each gear, instead of ``length``
        (as the NASA gear noise rig's 24.5 deg). [rad]
    shape : {"linear", "parabolic"}
        Its shape in roll angle (:func:`gearlib.modification.relief_curve`).
    """

    amount: float = 0.0
    length: float | None = None
    start_roll_angle: float | None = None
    shape: str = "linear"

    def __post_init__(self):
        if self.length is not None and self.start_roll_angle is not None:
            raise ValueError(f"give the relief's start as a length or as a roll angle, not both; got length {self.length!r} m "
                             f"and roll angle {self.start_roll_angle!r} rad")

    def modification(self, pair) -> ProfileModification | None:
        """The :class:`~gearlib.modification.ProfileModification` of either gear of ``pair``; None for no relief.

        Raises
        ------
        GearInputError
            A start off a gear's active profile, or a relief deeper than the tooth.
        """
        if self.amount == 0:
            return None
        if self.start_roll_angle is None:
            modification = symmetric_tip_relief(pair, self.amount, self.length, self.shape)
        else:
            modification = ProfileModification(tip_relief=Relief(self.amount, self.start_roll_angle, "roll_angle", self.shape))
        for which in ("pinion", "gear"):
            check_against_pair(modification, pair, which)
        return modification

    def label(self) -> str:
        """``"1000 µin linear from 24.5°"``: the amount in µin, the shape and the start, in the report's units."""
        if self.amount == 0:
            return "no relief"
        start = (f" from {np.degrees(self.start_roll_angle):.3g}° roll" if self.start_roll_angle is not None
                 else "" if self.length is None else f" over {self.length / 0.0254:.3g} in")
        return f"{self.amount / MICROINCH:.0f} µin {self.shape}{start}"


NO_RELIEF = TipRelief()


def relieved(case, relief: TipRelief, **changes):
    """A copy of ``case`` with ``relief`` on both gears (and any other :class:`~gearlib.case.Case` fields changed).

    Parameters
    ----------
    case : gearlib.case.Case
        The base case; its own modifications are replaced.
    relief : TipRelief
        The relief of both gears.
    **changes
        Further fields, e.g. ``transmitted_load`` [N].
    """
    pair = changes.get("pair", case.pair)
    modification = relief.modification(pair)
    return dataclasses.replace(case, pinion_modification=modification, gear_modification=modification, **changes)


def peak_in_range(sweep: SweepResult, speed_range=None) -> dict:
    """The highest dynamic factor of each branch of a sweep within a speed range, and where it is.

    Parameters
    ----------
    sweep : SweepResult
        A sweep, best both ways.
    speed_range : (float, float) or None
        Lowest and highest speed counted; None: the whole sweep. [rpm]

    Returns
    -------
    dict
        ``envelope``, ``envelope_rpm`` and ``envelope_branch`` (the design
        value, its speed and the branch it is on: ``"up"``, ``"down"``,
        ``"both"`` or ``"seeded"``), ``envelope_response_type`` (what the
        gears do there: ``"period-1"``, ``"period-k"``, ``"not periodic"``);
        ``up``, ``up_rpm``, ``down``, ``down_rpm`` (each branch's own peak,
        over its attractors where no period-1 orbit is stable; for a one-way
        sweep its own).

    Raises
    ------
    ValueError
        When no speed of the sweep lies in the range.
    """
    speed = sweep.speed_rpm
    lo, hi = (-np.inf, np.inf) if speed_range is None else speed_range
    inside = (speed >= lo) & (speed <= hi)
    if not inside.any():
        raise ValueError(f"speed_range must hold a speed of the sweep ({speed.min():.0f}-{speed.max():.0f} rpm); got {speed_range}")
    index = np.flatnonzero(inside)

    def top(values):
        k = index[int(np.argmax(values[index]))]
        return float(values[k]), float(speed[k]), k

    envelope, envelope_rpm, k = top(sweep.dynamic_factor)
    up = sweep.up if sweep.up is not None else sweep
    down = sweep.down if sweep.down is not None else sweep
    up_peak, up_rpm, _ = top(up.dynamic_factor)
    down_peak, down_rpm, _ = top(down.dynamic_factor)
    kind = None if sweep.response_type is None else str(sweep.response_type[k])
    return {"envelope": envelope, "envelope_rpm": envelope_rpm, "envelope_branch": str(sweep.branch[k]), "envelope_response_type": kind,
            "up": up_peak, "up_rpm": up_rpm, "down": down_peak, "down_rpm": down_rpm}


def _sweep(case, speeds_rpm, label: str) -> SweepResult:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # validity notes of the friction model
        system = case.gear_system()
    return speed_sweep(system, speeds_rpm, direction="both", label=label)


# ---------------------------------------------------------------------------
# Static: the Harris map
# ---------------------------------------------------------------------------


def harris_map(case, reliefs, loads) -> pd.DataFrame:
    """Peak-to-peak loaded static transmission error against load, for several reliefs (Harris's map).

    Harris (1958, the report's reference 6) drew the static transmission
    error of relieved gears against load: a relief that matches the teeth's
    deflection at one load makes the transmission error nearly constant
    there, at the cost of larger errors at lighter and heavier loads.

    Parameters
    ----------
    case : gearlib.case.Case
        The gears (its ``[stiffness]`` and ``[mesh] stiffness`` as given).
    reliefs : sequence of TipRelief
        The reliefs, each on both gears.
    loads : array_like
        Transmitted loads along the line of action, ``> 0``. [N]

    Returns
    -------
    pandas.DataFrame
        One row per relief and load: ``relief`` (:meth:`TipRelief.label`),
        ``amount_m``, ``length_m`` (the start as a length from the tip, the
        default resolved; NaN when given as a roll angle), ``shape``,
        ``transmitted_load_N``, ``te_peak_to_peak_m``, ``te_mean_m`` [m] and
        ``fewest_pairs_loaded`` (the fewest pairs carrying load at any position) [-].
    """
    rows = []
    for relief in reliefs:
        base = relieved(case, relief)
        length = (np.nan if relief.start_roll_angle is not None
                  else default_relief_length(case.pair) if relief.length is None else relief.length)
        for load in np.atleast_1d(np.asarray(loads, dtype=float)):
            cycle = dataclasses.replace(base, transmitted_load=float(load)).mesh_cycle()
            rows.append({"relief": relief.label(), "amount_m": relief.amount, "length_m": float(length) if relief.amount else np.nan,
                         "shape": relief.shape, "transmitted_load_N": float(load),
                         "te_peak_to_peak_m": cycle.transmission_error_peak_to_peak, "te_mean_m": float(cycle.transmission_error.mean()),
                         "fewest_pairs_loaded": int(cycle.pairs_in_contact.min())})
    return pd.DataFrame(rows)


# ---------------------------------------------------------------------------
# Dynamic: the dynamic factor against speed for several reliefs, and the best relief
# ---------------------------------------------------------------------------


def relief_study(case, reliefs, speeds_rpm, *, speed_range=None) -> tuple[pd.DataFrame, dict]:
    """The dynamic factor against speed, swept up and down, for several reliefs on both gears.

    Parameters
    ----------
    case : gearlib.case.Case
        The system at its design load.
    reliefs : sequence of TipRelief
        The reliefs.
    speeds_rpm : array_like
        Speeds of every sweep. [rpm]
    speed_range : (float, float) or None
        Operating range the peaks are taken over; None: the whole grid. [rpm]

    Returns
    -------
    table : pandas.DataFrame
        One row per relief (index :meth:`TipRelief.label`): ``amount_m``,
        ``shape``, ``te_peak_to_peak_m`` (static, at the case's load) and the
        columns of :func:`peak_in_range`.
    sweeps : dict
        ``{label: SweepResult}``.
    """
    rows, sweeps = {}, {}
    for relief in reliefs:
        variant = relieved(case, relief)
        label = relief.label()
        sweeps[label] = _sweep(variant, speeds_rpm, label)
        rows[label] = {"amount_m": relief.amount, "shape": relief.shape,
                       "te_peak_to_peak_m": variant.mesh_cycle().transmission_error_peak_to_peak,
                       **peak_in_range(sweeps[label], speed_range)}
    return pd.DataFrame(rows).T.infer_objects(), sweeps


@dataclass(frozen=True)
class BestRelief:
    """The grid search of :func:`best_relief`.

    Attributes
    ----------
    scores : pandas.DataFrame
        One row per grid point: ``amount_m``, ``length_m``, ``shape``,
        ``score`` (the envelope's highest dynamic factor over the operating
        range, the design value) [-], ``score_rpm`` (where) [rpm] and
        ``branch`` (the branch it is on), ``up`` (the branch swept up's own
        peak there) [-].
    amount, length : float
        The best grid point's relief amount and length from the tip. [m]
    score : float
        Its score, the grid's lowest. [-]
    score_rpm : float
        The speed of its peak. [rpm]
    branch : str
        The branch of its peak.
    speed_range : tuple
        The operating range. [rpm]
    sweeps : dict
        ``{(amount, length): SweepResult}``.
    """

    scores: pd.DataFrame
    amount: float
    length: float
    score: float
    score_rpm: float
    branch: str
    speed_range: tuple
    sweeps: dict = dataclasses.field(repr=False)


def best_relief(case, amounts, speeds_rpm, *, lengths=None, shape: str = "linear", speed_range=None) -> BestRelief:
    """The tip relief that minimizes the design dynamic factor over an operating speed range, on a grid.

    Each grid point is a relief on both gears; its score is the highest
    dynamic factor of the envelope of every stable solution over ``speed_range``
    (:func:`peak_in_range`), at the case's load.  The best is the grid's
    lowest score: a grid search, so the optimum is known to the grid's
    spacing.

    Parameters
    ----------
    case : gearlib.case.Case
        The system at its design load.
    amounts : array_like
        Relief amounts, ``>= 0``. [m]
    speeds_rpm : array_like
        Speeds of every sweep. [rpm]
    lengths : array_like or None
        Relief lengths from the tip; None: the default length only. [m]
    shape : {"linear", "parabolic"}
        The relief's shape.
    speed_range : (float, float) or None
        Operating range; None: the whole grid. [rpm]

    Returns
    -------
    BestRelief
    """
    lengths = [default_relief_length(case.pair)] if lengths is None else [float(v) for v in np.atleast_1d(lengths)]
    rows, sweeps = [], {}
    for length in lengths:
        for amount in np.atleast_1d(np.asarray(amounts, dtype=float)):
            relief = TipRelief(float(amount), length, shape=shape)
            sweep = _sweep(relieved(case, relief), speeds_rpm, relief.label())
            sweeps[(float(amount), length)] = sweep
            peak = peak_in_range(sweep, speed_range)
            rows.append({"amount_m": float(amount), "length_m": length, "shape": shape, "score": peak["envelope"],
                         "score_rpm": peak["envelope_rpm"], "branch": peak["envelope_branch"], "up": peak["up"]})
    scores = pd.DataFrame(rows)
    best = scores.loc[scores.score.idxmin()]
    speeds = np.asarray(speeds_rpm, dtype=float)
    used = (float(speeds.min()), float(speeds.max())) if speed_range is None else tuple(float(v) for v in speed_range)
    return BestRelief(scores, float(best.amount_m), float(best.length_m), float(best.score), float(best.score_rpm), str(best.branch), used, sweeps)


# ---------------------------------------------------------------------------
# Contact ratio, by the addendum
# ---------------------------------------------------------------------------


def _with_addendum(case, coefficient: float):
    """Both gears with addendum ``coefficient`` / P and the base clearance; bodies, inertias and centre distance kept."""
    pair = case.pair
    gears = []
    for gear in (pair.pinion, pair.gear):
        clearance = gear.dedendum_coefficient - gear.addendum_coefficient
        gears.append(dataclasses.replace(gear, addendum_coefficient=coefficient, dedendum_coefficient=coefficient + clearance, tip_diameter=None))
    return dataclasses.replace(pair, pinion=gears[0], gear=gears[1])


def contact_ratio_variant(case, contact_ratio: float, *, bracket=(0.7, 1.6)):
    """The same system with another contact ratio, made by the addendum of both gears.

    The addendum coefficient of both gears (the addendum over the module,
    alike on both) is solved for the asked contact ratio; each dedendum
    keeps the base case's clearance (dedendum minus addendum), so the
    working depth follows.  Teeth, pitch, pressure angle, face width, centre
    distance, bodies, shafts and damping stay.  A given ``[mesh] stiffness``
    belongs to the base teeth: the variant carries the base case's factor
    (given over computed mean) onto its own computed curve, as
    :func:`gearlib.study.vary` does for the diametral pitch.  Profile
    modifications are dropped (they belong to the base teeth).

    Parameters
    ----------
    case : gearlib.case.Case
        The base case.
    contact_ratio : float
        Asked contact ratio, in [1, 3). [-]
    bracket : (float, float)
        Addendum coefficients searched. [-]

    Returns
    -------
    gearlib.case.Case

    Raises
    ------
    ValueError
        A contact ratio the bracket cannot reach (or outside [1, 3)).
    """
    from scipy.optimize import brentq

    base = dataclasses.replace(case, pinion_modification=None, gear_modification=None)

    def miss(coefficient):
        return _with_addendum(base, coefficient).contact_ratio - contact_ratio

    lo, hi = bracket
    try:
        ends = miss(lo), miss(hi)
    except ValueError as exc:
        raise ValueError(f"contact_ratio {contact_ratio:g}: the addendum bracket {bracket} does not make gears: {exc}") from exc
    if ends[0] * ends[1] > 0:
        raise ValueError(f"contact_ratio must lie between {ends[0] + contact_ratio:.3f} and {ends[1] + contact_ratio:.3f} for "
                         f"addendum coefficients {lo:g} to {hi:g}; got {contact_ratio:g}")
    coefficient = brentq(miss, lo, hi, xtol=1e-10)
    pair = _with_addendum(base, coefficient)
    check_contact_ratio(pair)
    variant = dataclasses.replace(base, pair=pair, mesh_stiffness=None)
    if case.mesh_stiffness is None:
        return variant
    return dataclasses.replace(variant, mesh_stiffness=base.stiffness_scale * variant.computed_mean_mesh_stiffness)


def contact_ratio_study(case, contact_ratios, speeds_rpm, *, speed_range=None) -> tuple[pd.DataFrame, dict, dict]:
    """Static and dynamic behaviour of the same system at several contact ratios (:func:`contact_ratio_variant`).

    Parameters
    ----------
    case : gearlib.case.Case
        The base case (no relief: the variants are perfect involutes).
    contact_ratios : sequence of float
        Asked contact ratios. [-]
    speeds_rpm : array_like
        Speeds of every sweep. [rpm]
    speed_range : (float, float) or None
        Range the dynamic peaks are taken over; None: the whole grid. [rpm]

    Returns
    -------
    table : pandas.DataFrame
        One row per asked contact ratio (index ``"CR <asked>"``): ``asked``,
        ``contact_ratio`` (what the geometry gives), ``addendum_coefficient``,
        ``pair_rows`` (pairs per cycle, 2 or 3), ``fewest_pairs_loaded``,
        ``most_pairs_loaded``, ``mean_mesh_stiffness_N_per_m``,
        ``stiffness_ripple`` (peak-to-peak over mean) [-],
        ``te_peak_to_peak_m``, ``largest_share`` (the largest static share of
        one pair) [-], ``critical_speed_rpm`` (the mesh mode) and the columns
        of :func:`peak_in_range`.
    cycles : dict
        ``{label: MeshCycle}``, the static cycles.
    sweeps : dict
        ``{label: SweepResult}``.
    """
    rows, cycles, sweeps = {}, {}, {}
    for asked in contact_ratios:
        variant = contact_ratio_variant(case, float(asked))
        label = f"CR {asked:g}"
        cycle = variant.mesh_cycle()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            system = variant.gear_system()
        sweep = speed_sweep(system, speeds_rpm, direction="both", label=label)
        cycles[label], sweeps[label] = cycle, sweep
        stiffness = cycle.mesh_stiffness
        rows[label] = {
            "asked": float(asked), "contact_ratio": variant.pair.contact_ratio,
            "addendum_coefficient": variant.pair.pinion.addendum_coefficient, "pair_rows": pairs_per_cycle(variant.pair),
            "fewest_pairs_loaded": int(cycle.pairs_in_contact.min()), "most_pairs_loaded": int(cycle.pairs_in_contact.max()),
            "mean_mesh_stiffness_N_per_m": cycle.mean_mesh_stiffness, "stiffness_ripple": float(np.ptp(stiffness) / stiffness.mean()),
            "te_peak_to_peak_m": cycle.transmission_error_peak_to_peak, "largest_share": float(cycle.load_share.max()),
            "critical_speed_rpm": float(system.modal().critical_speeds[-1]),
            **peak_in_range(sweep, speed_range),
        }
    return pd.DataFrame(rows).T.infer_objects(), cycles, sweeps


# ---------------------------------------------------------------------------
# The report's remark 8 with a relief
# ---------------------------------------------------------------------------


def relief_load_effect(case, reliefs, loads, speeds_rpm, *, speed_range=None) -> pd.DataFrame:
    """The dynamic factor's peak against the load, for each relief (the report's remark 8 with a relief).

    The relief is fixed in size (designed for one load); the load changes.
    Without relief the report finds the dynamic factor falling as the load
    rises; a relief matched to the design load is too deep at lighter loads
    (the Harris map), so there the factor may rise instead.

    Parameters
    ----------
    case : gearlib.case.Case
        The system.
    reliefs : sequence of TipRelief
        The reliefs (:data:`NO_RELIEF` for none).
    loads : array_like
        Transmitted loads along the line of action. [N]
    speeds_rpm : array_like
        Speeds of every sweep. [rpm]
    speed_range : (float, float) or None
        Range the peaks are taken over; None: the whole grid. [rpm]

    Returns
    -------
    pandas.DataFrame
        One row per relief and load: ``relief`` (label), ``amount_m``,
        ``transmitted_load_N``, ``te_peak_to_peak_m`` and the columns of
        :func:`peak_in_range`.
    """
    rows = []
    for relief in reliefs:
        for load in np.atleast_1d(np.asarray(loads, dtype=float)):
            variant = relieved(case, relief, transmitted_load=float(load))
            sweep = _sweep(variant, speeds_rpm, f"{relief.label()}, {load:.4g} N")
            rows.append({"relief": relief.label(), "amount_m": relief.amount, "transmitted_load_N": float(load),
                         "te_peak_to_peak_m": variant.mesh_cycle().transmission_error_peak_to_peak, **peak_in_range(sweep, speed_range)})
    return pd.DataFrame(rows)
