"""The simulated sweep beside a speed-only formula, and its dependence on the backlash (report §III.4).

The comparison chapter draws gearlib's envelope with the AGMA formulas of
1927 and 1959, Buckingham's dynamic load and today's standards.  Where the
simulation lies above a formula, :func:`above_formula` says what in the
model puts it there: the branch, whether the teeth separate or the back
flanks strike, and which mode and harmonic of the mesh frequency the speed
sits on (:func:`gearlib.study.name_peaks`).  The backlash is an assumed
input of the report's system (preset ``nasa-baseline``); :func:`backlash_study`
sweeps other values and :func:`backlash_effect` tabulates what changes.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .._lazy import LazyModule
from .results import Peak, SweepResult, name_peaks
from .sweep import speed_sweep

pd = LazyModule("pandas")  # tables only: pandas is imported where one is made

__all__ = [
    "above_formula",
    "backlash_study",
    "backlash_effect",
]


def above_formula(sweep: SweepResult, formula, critical_speeds, speeds_rpm) -> pd.DataFrame:
    """The envelope against a speed-only formula at chosen speeds, and what the model does there.

    Parameters
    ----------
    sweep : SweepResult
        A two-way speed sweep.
    formula : array_like, shape (s,)
        The formula's load multiplier on the sweep's speeds (``load_ratio`` of
        :meth:`gearlib.case.Case.ratings`: the dynamic load over the static
        load). [-]
    critical_speeds : array_like
        Critical speeds, lowest first (:attr:`gearlib.modal.ModalResult.critical_speeds`). [rpm]
    speeds_rpm : array_like
        The speeds; each is taken at the nearest speed of the sweep. [rpm]

    Returns
    -------
    pandas.DataFrame
        One row per speed: ``speed_rpm`` (the grid speed) [rpm];
        ``envelope`` (the mesh-force factor, the report's dynamic factor),
        ``tooth_load_factor`` (the largest load on one tooth over the static
        load, or NaN without a tooth path) and ``formula`` [-]; ``exceeds``
        (the envelope lies above the formula); ``branch``
        (:attr:`SweepResult.branch`); ``coexist`` (two stable solutions
        there); ``separated`` (the drive flanks part somewhere in the mesh
        cycle); ``back_side`` (the back flanks strike); ``mode`` and
        ``harmonic`` (the mode and the harmonic of the mesh frequency the
        speed meets most nearly, :func:`gearlib.study.name_peaks`) [-];
        ``on_peak`` (the speed is one of :attr:`SweepResult.peaks`);
        ``name`` (the naming in words).
    """
    formula = np.asarray(formula, dtype=float)
    if formula.shape != sweep.speed_rpm.shape:
        raise ValueError(f"formula must have one value per sweep speed ({sweep.speed_rpm.size}); got shape {formula.shape}")
    peak_speeds = {p.speed_rpm for p in sweep.peaks}
    tooth = sweep.tooth_load_factor
    rows = []
    for rpm in np.atleast_1d(speeds_rpm):
        k = int(np.argmin(np.abs(sweep.speed_rpm - rpm)))
        at = float(sweep.speed_rpm[k])
        named = name_peaks(sweep, critical_speeds, [Peak(at, float(sweep.dynamic_factor[k]), "speed")])[0]
        rows.append({
            "speed_rpm": at,
            "envelope": float(sweep.dynamic_factor[k]),
            "tooth_load_factor": float("nan") if tooth is None else float(tooth[k]),
            "formula": float(formula[k]),
            "exceeds": bool(sweep.dynamic_factor[k] > formula[k]),
            "branch": str(sweep.branch[k]),
            "coexist": bool(sweep.coexistence[k]),
            "separated": bool(sweep.separated[k]),
            "back_side": bool(sweep.back_side_contact is not None and sweep.back_side_contact[k]),
            "mode": named.mode,
            "harmonic": named.harmonic,
            "on_peak": at in peak_speeds,
            "name": named.name,
        })
    table = pd.DataFrame(rows)
    return table.astype({"mode": "Int64", "harmonic": "Int64"})   # None above every critical speed


def backlash_study(system, speeds_rpm, backlashes) -> dict[float, SweepResult]:
    """Two-way speed sweeps of one system at several normal backlashes.

    Parameters
    ----------
    system : gearlib.dynamics.GearSystem
        The system; only its ``backlash`` changes.
    speeds_rpm : array_like
        The speed grid (:func:`gearlib.study.speed_sweep`). [rpm]
    backlashes : sequence of float
        Normal backlashes ``B_h``, each ``>= 0``. [m]

    Returns
    -------
    dict
        ``{backlash [m]: SweepResult}``, in the order given.
    """
    return {float(b): speed_sweep(dataclasses.replace(system, backlash=float(b)), speeds_rpm) for b in backlashes}


def backlash_effect(sweeps: dict[float, SweepResult], reference: float, module: float, tolerance: float = 1e-6) -> pd.DataFrame:
    """What a change of backlash changes in a sweep: the envelope's peak, the back-flank strikes, the largest change.

    Parameters
    ----------
    sweeps : dict
        ``{backlash [m]: SweepResult}`` on one speed grid (:func:`backlash_study`).
    reference : float
        The backlash the others are compared with, a key of ``sweeps``. [m]
    module : float
        The gears' module, to state each backlash in modules. [m]
    tolerance : float
        Envelope differences up to this count as none. [-]

    Returns
    -------
    pandas.DataFrame
        One row per backlash, in the order given: ``backlash_m`` [m];
        ``backlash_modules`` [-]; ``peak_rpm`` and ``peak`` (the envelope's
        highest peak) [rpm], [-]; ``back_side_speeds`` (how many grid speeds
        have the back flanks strike); ``changed_speeds`` (how many grid
        speeds' envelope differs from the reference's by more than
        ``tolerance``); ``largest_change`` (the largest such difference, signed)
        [-] and ``largest_change_rpm`` [rpm]; ``separated_speeds`` (grid speeds
        where the drive flanks part).
    """
    if reference not in sweeps:
        raise ValueError(f"reference must be one of the swept backlashes {sorted(sweeps)}; got {reference}")
    base = sweeps[reference]
    rows = []
    for backlash, sweep in sweeps.items():
        if not np.array_equal(sweep.speed_rpm, base.speed_rpm):
            raise ValueError("every sweep must be on the reference's speed grid")
        change = sweep.dynamic_factor - base.dynamic_factor
        k = int(np.argmax(np.abs(change)))
        top = sweep.peaks[0]
        back = sweep.back_side_contact
        rows.append({
            "backlash_m": float(backlash),
            "backlash_modules": float(backlash / module),
            "peak_rpm": float(top.speed_rpm),
            "peak": float(top.dynamic_factor),
            "back_side_speeds": 0 if back is None else int(np.count_nonzero(back)),
            "changed_speeds": int(np.count_nonzero(np.abs(change) > tolerance)),
            "largest_change": float(change[k]),
            "largest_change_rpm": float(sweep.speed_rpm[k]),
            "separated_speeds": int(np.count_nonzero(sweep.separated)),
        })
    return pd.DataFrame(rows)
