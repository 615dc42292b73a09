"""Two-parameter studies (report §III.3.2-III.3.5): one parameter against speed.

A case varied in one of :data:`PARAMETERS` (:func:`vary`) and swept in speed
for each value (:func:`parameter_study`), and several cases swept alike and
compared by what sets their resonances (:func:`compare_systems`).
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np

from .._lazy import LazyModule
from .results import SweepResult
from .sweep import speed_sweep

pd = LazyModule("pandas")  # tables only: pandas is imported where one is made

__all__ = [
    "PARAMETERS",
    "vary",
    "check_parameter",
    "parameter_study",
    "compare_systems",
]


PARAMETERS = (
    "transmitted_load",
    "mesh_damping_ratio",
    "tooth_stiffness_scale",
    "gear_inertia_scale",
    "shaft_stiffness",
    "diametral_pitch",
)
"""Parameters a two-parameter study can sweep against speed."""


def vary(case, parameter: str, value: float):
    """A copy of a case with one study parameter changed (§III.3.2-III.3.5).

    Parameters
    ----------
    case : gearlib.case.Case
        The base case.
    parameter : str
        One of :data:`PARAMETERS`:
        ``transmitted_load`` [N]; ``mesh_damping_ratio`` [-];
        ``tooth_stiffness_scale`` (multiplies Young's modulus of both gears,
        so the tooth stiffness, [-]); ``gear_inertia_scale`` (multiplies both
        gear inertias, [-]); ``shaft_stiffness`` (both shafts, [N m/rad]);
        ``diametral_pitch`` [1/in] with the pitch diameters and the face
        width fixed, so the teeth follow and the contact ratio changes
        (§III.3.5).
    value : float
        The parameter's value.

    Returns
    -------
    gearlib.case.Case

    Notes
    -----
    A case with ``[mesh] stiffness`` (:attr:`gearlib.case.Case.mesh_stiffness`)
    keeps that mean mesh stiffness in every variant of the same gears: the
    load, damping, shaft and inertia variants scale their own computed curve
    to it.  Two parameters change the teeth, and so the stiffness:

    - ``tooth_stiffness_scale`` multiplies the given mean: a variant's mean
      is ``value`` times ``[mesh] stiffness`` exactly (the given stiffness is
      the base, the scale still scales it; the curve's shape is the one
      computed with the scaled modulus).
    - ``diametral_pitch`` makes other teeth, for which the given stiffness
      says nothing: the variant carries the base case's factor
      (``[mesh] stiffness`` over the base gears' computed mean) onto its own
      computed curve, so the stiffness follows the teeth and the contact
      ratio as gearlib's model says (§III.3.5), on the given stiffness's
      footing.
    """
    from ..shafts import Shaft, gear_inertia

    check_parameter(parameter)
    if not np.isfinite(value) or value <= 0 and parameter != "mesh_damping_ratio":
        raise ValueError(f"{parameter} must be > 0; got {value}")
    replace = dataclasses.replace
    pair = case.pair
    if parameter == "transmitted_load":
        return replace(case, transmitted_load=float(value))
    if parameter == "mesh_damping_ratio":
        return replace(case, mesh_damping_ratio=float(value))
    if parameter == "shaft_stiffness":
        return replace(case, input_shaft=Shaft(float(value)), output_shaft=Shaft(float(value)))
    if parameter == "tooth_stiffness_scale":
        gears = [replace(g, youngs_modulus=g.youngs_modulus * value, inertia=gear_inertia(g)) for g in (pair.pinion, pair.gear)]
        given = None if case.mesh_stiffness is None else case.mesh_stiffness * float(value)
        return replace(case, pair=replace(pair, pinion=gears[0], gear=gears[1]), mesh_stiffness=given)
    if parameter == "gear_inertia_scale":
        motor = case.motor_inertia if case.motor_inertia is not None else 3 * gear_inertia(pair.pinion)
        load = case.load_inertia if case.load_inertia is not None else 3 * gear_inertia(pair.gear)
        gears = [replace(g, inertia=gear_inertia(g) * value) for g in (pair.pinion, pair.gear)]
        return replace(case, pair=replace(pair, pinion=gears[0], gear=gears[1]), motor_inertia=motor, load_inertia=load)
    # diametral pitch: pitch diameters and face width fixed, the teeth follow
    from ..geometry import INCH

    gears = []
    for g in (pair.pinion, pair.gear):
        teeth = int(round(g.pitch_radius * 2 / INCH * value))
        gears.append(replace(g, teeth=teeth, module=INCH / value, inertia=gear_inertia(g)))
    motor = case.motor_inertia if case.motor_inertia is not None else 3 * gear_inertia(pair.pinion)
    load = case.load_inertia if case.load_inertia is not None else 3 * gear_inertia(pair.gear)
    variant = replace(case, pair=replace(pair, pinion=gears[0], gear=gears[1]), motor_inertia=motor, load_inertia=load, mesh_stiffness=None)
    if case.mesh_stiffness is None:
        return variant
    return replace(variant, mesh_stiffness=case.stiffness_scale * variant.computed_mean_mesh_stiffness)


def check_parameter(parameter: str) -> str:
    """Return ``parameter`` if it is a study parameter, else raise listing them."""
    if parameter not in PARAMETERS:
        raise ValueError(f"unknown study parameter {parameter!r}; valid parameters: {', '.join(PARAMETERS)}")
    return parameter


def parameter_study(case, parameter: str, values, speeds_rpm, *, progress: bool = False) -> dict[float, SweepResult]:
    """Sweep speed for each value of one parameter (Figures III.7-III.11).

    Parameters
    ----------
    case : gearlib.case.Case
        The base case (its friction is evaluated at its own speed).
    parameter : str
        One of :data:`PARAMETERS` (see :func:`vary`).
    values : array_like
        Values of the parameter.
    speeds_rpm : array_like
        Speeds. [rpm]
    progress : bool
        Show progress bars.

    Returns
    -------
    dict
        ``{value: SweepResult}`` in the order of ``values``.

    Raises
    ------
    ValueError
        For a bad parameter or value, and where a sweep raises; the message
        starts with the parameter and its value.
    """
    check_parameter(parameter)
    results = {}
    for value in np.atleast_1d(values):
        label = f"{parameter} = {value:g}"
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                system = vary(case, parameter, float(value)).gear_system()
        except ValueError as exc:
            if type(exc) is not ValueError:  # keep subclasses (CaseError) as they are
                raise
            raise ValueError(f"{label}: {exc}") from exc
        results[float(value)] = speed_sweep(system, speeds_rpm, progress=progress, label=label)
    return results


def compare_systems(cases: dict, speeds_rpm, *, progress: bool = False) -> tuple[pd.DataFrame, dict[str, SweepResult]]:
    """The same speed sweep on several cases, and what sets their resonances.

    For the report's system beside gearlib's computed-stiffness one (presets
    ``nasa-baseline`` and ``nasa-baseline-computed``, Figure III.4).

    Parameters
    ----------
    cases : dict
        ``{label: gearlib.case.Case}``.
    speeds_rpm : array_like
        Speeds of every sweep. [rpm]
    progress : bool
        Show progress bars.

    Returns
    -------
    table : pandas.DataFrame
        One row per label: ``mean_mesh_stiffness_N_per_m`` (what the
        dynamics uses), ``computed_mean_mesh_stiffness_N_per_m`` (gearlib's
        model), ``stiffness_scale`` [-], ``critical_speed_rpm`` (the mesh
        mode, the highest of the three, §III.2), ``main_resonance_rpm`` and
        ``main_dynamic_factor`` (of the envelope of every stable solution),
        ``parametric_resonance_rpm`` and ``parametric_dynamic_factor``;
        ``up_resonance_rpm`` and ``up_dynamic_factor`` (the highest point
        swept up); ``band_low_rpm`` and ``band_high_rpm`` (the widest band of
        coexisting solutions); ``jump_up_rpm`` and ``jump_down_rpm`` (where
        the upward and downward sweeps jump).  NaN where the sweep shows none.
    sweeps : dict
        ``{label: SweepResult}``.
    """
    rows, sweeps = {}, {}
    for label, case in cases.items():
        system = case.gear_system()
        sweep = speed_sweep(system, speeds_rpm, progress=progress, label=str(label))
        peaks = {p.kind: p for p in reversed(sweep.peaks)}  # the highest of each kind
        main, parametric = peaks.get("main"), peaks.get("parametric")
        sweeps[label] = sweep
        up_speed, up_factor = sweep.up_peak
        band = max(sweep.bands, key=lambda b: b[1] - b[0], default=(np.nan, np.nan))
        jumps = {j.direction: j.speed_rpm for j in sweep.jumps if band[0] - 1e-9 <= j.bracket_rpm[0] <= band[1] + 1e-9}
        rows[label] = {
            "mean_mesh_stiffness_N_per_m": system.mesh.mean,
            "computed_mean_mesh_stiffness_N_per_m": case.computed_mean_mesh_stiffness,
            "stiffness_scale": case.stiffness_scale,
            "critical_speed_rpm": float(system.modal().critical_speeds[-1]),
            "main_resonance_rpm": main.speed_rpm if main else np.nan,
            "main_dynamic_factor": main.dynamic_factor if main else np.nan,
            "parametric_resonance_rpm": parametric.speed_rpm if parametric else np.nan,
            "parametric_dynamic_factor": parametric.dynamic_factor if parametric else np.nan,
            "up_resonance_rpm": up_speed,
            "up_dynamic_factor": up_factor,
            "band_low_rpm": band[0],
            "band_high_rpm": band[1],
            "jump_up_rpm": jumps.get("up", np.nan),
            "jump_down_rpm": jumps.get("down", np.nan),
        }
    return pd.DataFrame(rows).T, sweeps
