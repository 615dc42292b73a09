"""Tables of sweeps and studies (report §III.3): pandas DataFrames, pandas imported when a table is made.

The stable branches of a two-way sweep (:func:`branch_table`), the maximum
dynamic load against the transmitted load (:func:`load_effect`), where in
the mesh cycle the load is highest (:func:`highest_load_positions`), and a
parameter study's dynamic factors (:func:`study_frame`).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .._lazy import LazyModule
from .results import ENVELOPE_FIELDS, SweepResult

pd = LazyModule("pandas")  # tables only: pandas is imported where one is made

__all__ = [
    "contact_losses",
    "branch_table",
    "study_frame",
    "load_effect",
    "highest_load_positions",
]


def contact_losses(separation) -> int:
    """How many times the drive flanks let go in one mesh period: the runs of separated intervals, around the cycle.

    Parameters
    ----------
    separation : array_like of bool, shape (n,)
        Where the teeth separate over one mesh period
        (:attr:`gearlib.dynamics.DynamicResponse.separation`).
    """
    apart = np.asarray(separation, dtype=bool)
    if apart.all():
        return 1
    return int(np.count_nonzero(apart & ~np.roll(apart, 1)))


def branch_table(sweep: SweepResult, critical_speed_rpm: float) -> pd.DataFrame:
    """One row per stable branch of a two-way ``sweep`` other than the run-up's: where it lies and where it comes from.

    The pieces of the run-down's branch where it differs from the run-up's
    (:attr:`SweepResult.runs_differ`, ``found_by`` "swept down") and the
    branches found from seeded starts (:attr:`SweepResult.others`,
    "seeded").  A branch that separating teeth bend down from a resonance
    lies below it: the ``harmonic`` is the ``k`` of the mode's critical
    speed over ``k`` (the ``k``-th harmonic of the mesh stiffness meeting
    the mode's natural frequency) next above the branch's highest speed, 0
    for a branch that reaches above the critical speed itself.

    Parameters
    ----------
    sweep : SweepResult
    critical_speed_rpm : float
        The mode's critical speed, e.g. the mesh mode's
        (``system.modal().critical_speeds[-1]``). [rpm]

    Returns
    -------
    pandas.DataFrame
        ``found_by``, ``speed_min_rpm``, ``speed_max_rpm``,
        ``peak_dynamic_factor``, ``peak_speed_rpm``, ``harmonic``,
        ``back_side_contact`` (the back flanks strike somewhere on it) and
        ``contact_losses`` (per mesh period at its peak,
        :func:`contact_losses`), highest peak first.
    """
    pieces = []
    if sweep.down is not None:
        order = np.argsort(sweep.speed_rpm, kind="stable")
        differ = sweep.runs_differ[order]
        # swept down, the run reaches each speed from the one above it; where it jumped to get there, a new piece begins
        jumped = np.zeros(differ.size, dtype=bool) if sweep.down.continued is None else ~sweep.down.continued[order]
        piece = []
        for k in range(differ.size):
            if piece and (not differ[k] or jumped[k - 1]):
                pieces.append(("swept down", _rows(sweep.down, order[piece])))
                piece = []
            if differ[k]:
                piece.append(k)
        if piece:
            pieces.append(("swept down", _rows(sweep.down, order[piece])))
    pieces += [("seeded", other) for other in sweep.others]
    rows = []
    for found_by, branch in pieces:
        k = int(np.argmax(branch.dynamic_factor))
        top = float(branch.speed_rpm.max())
        rows.append({
            "found_by": found_by,
            "speed_min_rpm": float(branch.speed_rpm.min()),
            "speed_max_rpm": top,
            "peak_dynamic_factor": float(branch.dynamic_factor[k]),
            "peak_speed_rpm": float(branch.speed_rpm[k]),
            "harmonic": int(critical_speed_rpm // top) if top < critical_speed_rpm else 0,
            "back_side_contact": bool(branch.back_side_contact is not None and branch.back_side_contact.any()),
            "contact_losses": contact_losses(branch.separation[k]),
        })
    columns = ["found_by", "speed_min_rpm", "speed_max_rpm", "peak_dynamic_factor", "peak_speed_rpm", "harmonic", "back_side_contact",
               "contact_losses"]
    table = pd.DataFrame(rows, columns=columns)
    return table.sort_values("peak_dynamic_factor", ascending=False, ignore_index=True)


def _rows(sweep: SweepResult, indices) -> SweepResult:
    """The one-direction ``sweep`` at ``indices`` only."""
    picked = {name: getattr(sweep, name)[indices] for name in ENVELOPE_FIELDS + ("speed_rpm",) if getattr(sweep, name) is not None}
    return dataclasses.replace(sweep, **picked)


def study_frame(results: dict[float, SweepResult], parameter: str) -> pd.DataFrame:
    """One row per parameter value and speed: the dynamic factor table of a study."""
    rows = []
    for value, sweep in results.items():
        frame = sweep.summary_frame()
        frame.insert(0, parameter, value)
        rows.append(frame)
    return pd.concat(rows, ignore_index=True)


def load_effect(loads: dict[float, SweepResult], speeds_rpm) -> pd.DataFrame:
    """The maximum dynamic load against the transmitted load at chosen speeds (Figure III.7, §III.3.2).

    The report plots "the maximum dynamic load on the system as a function of
    the transmitted loads for different speeds".  The maximum dynamic load at
    a speed is the largest mesh force over the contact positions of one mesh
    period (:attr:`SweepResult.dynamic_load`), that is the dynamic factor times
    the static load.

    Parameters
    ----------
    loads : dict
        ``{transmitted load [N]: SweepResult}`` of :func:`parameter_study`
        over ``"transmitted_load"``, all on one speed grid.
    speeds_rpm : array_like
        The speeds of the curves; each is taken at the nearest speed of the
        grid (the table says which). [rpm]

    Returns
    -------
    pandas.DataFrame
        One row per speed and load, in the order given: ``speed_rpm`` (the
        grid speed), ``transmitted_load_N``, ``up_N`` and ``down_N`` (the
        maximum dynamic load on the branch swept up and on the branch swept
        down; for a one-way sweep both are its own), ``envelope_N`` (the
        larger periodic one, the design value) and ``coexist`` (the two
        branches differ there). [N]
    """
    rows = []
    for rpm in np.atleast_1d(speeds_rpm):
        for load, sweep in loads.items():
            k = int(np.argmin(np.abs(sweep.speed_rpm - rpm)))
            up = sweep.up if sweep.up is not None else sweep
            down = sweep.down if sweep.down is not None else sweep
            rows.append({
                "speed_rpm": float(sweep.speed_rpm[k]),
                "transmitted_load_N": float(load),
                "up_N": float(up.dynamic_load[k].max()),
                "down_N": float(down.dynamic_load[k].max()),
                "envelope_N": float(sweep.dynamic_load[k].max()),
                "coexist": bool(sweep.coexistence[k]),
            })
    return pd.DataFrame(rows)


def highest_load_positions(sweep: SweepResult, speeds_rpm) -> pd.DataFrame:
    """Where in the mesh cycle the dynamic load is highest, at chosen speeds (§III.3.1, Figures III.5-III.6).

    Positions are numbered as the report numbers them: 1 to n over one mesh
    cycle (the report's 121), 1 at the start of contact A, on the envelope
    (the rows of :attr:`SweepResult.dynamic_load`).

    Parameters
    ----------
    sweep : SweepResult
        A speed sweep.
    speeds_rpm : array_like
        Speeds; each is taken at the nearest speed of the sweep. [rpm]

    Returns
    -------
    pandas.DataFrame
        One row per speed: ``speed_rpm`` (the sweep's speed), ``position``
        (1 to ``positions``), ``positions`` (n), ``roll_angle_deg`` (the
        pinion roll angle of that position) and ``dynamic_factor``.
    """
    n = sweep.dynamic_load.shape[1]
    rows = []
    for rpm in np.atleast_1d(speeds_rpm):
        k = int(np.argmin(np.abs(sweep.speed_rpm - rpm)))
        j = int(np.argmax(sweep.dynamic_load[k]))
        rows.append({"speed_rpm": float(sweep.speed_rpm[k]), "position": j + 1, "positions": n,
                     "roll_angle_deg": float(np.degrees(sweep.roll_angle[j])) if sweep.roll_angle is not None else np.nan,
                     "dynamic_factor": float(sweep.dynamic_factor[k])})
    return pd.DataFrame(rows)
