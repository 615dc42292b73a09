"""The parametric study (report §III.3): speed sweeps and two-parameter studies.

A sweep solves the periodic steady state at each speed with
:func:`gearlib.dynamics.steady_state`, in order, each speed starting Newton
from the previous speed's periodic state when the teeth separate
(continuation); while they stay in contact every speed is one linear solve.
Results come back as :class:`SweepResult` (and pandas tables through
``to_frame``).
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy.signal import find_peaks

from .dynamics import RETRY_SETTLING_PERIODS, ConvergenceWarning, GearSystem, _one_blas_thread, linear_steady_states, steady_state

PARAMETERS = (
    "transmitted_load",
    "mesh_damping_ratio",
    "tooth_stiffness_scale",
    "gear_inertia_scale",
    "shaft_stiffness",
    "diametral_pitch",
)
"""Parameters a two-parameter study can sweep against speed."""


@dataclass(frozen=True)
class Peak:
    """A resonance peak of the dynamic factor against speed.

    Attributes
    ----------
    speed_rpm : float
        Speed of the peak (the sweep point). [rpm]
    dynamic_factor : float
        Dynamic factor there. [-]
    kind : str
        ``"main"`` (the highest) or ``"parametric"`` (the next, near half the
        main resonance's speed), or ``"other"``.
    """

    speed_rpm: float
    dynamic_factor: float
    kind: str


@dataclass(frozen=True)
class SweepResult:
    """Dynamic response over a range of speeds.

    Attributes
    ----------
    speed_rpm : ndarray, shape (s,)
        Speeds solved (fewer than asked when interrupted). [rpm]
    dynamic_factor : ndarray, shape (s,)
        Dynamic factor at each speed. [-]
    dynamic_load : ndarray, shape (s, n)
        Dynamic mesh load at each speed and contact position. [N]
    tooth_load : ndarray, shape (s, p) or None
        Load of one tooth pair over its engagement A to D. [N]
    separation : ndarray of bool, shape (s, n)
        Where the teeth separate.
    converged, stable : ndarray of bool, shape (s,)
        Solver outcome at each speed.
    static_load : float
        Static load. [N]
    roll_angle, tooth_roll_angle : ndarray or None
        Pinion roll angles of the positions and of the tooth path. [rad]
    complete : bool
        False when the sweep was interrupted.
    label : str
        What the sweep is (e.g. "mesh_damping_ratio = 0.05").
    """

    speed_rpm: np.ndarray
    dynamic_factor: np.ndarray
    dynamic_load: np.ndarray
    tooth_load: np.ndarray | None
    separation: np.ndarray
    converged: np.ndarray
    stable: np.ndarray
    static_load: float
    roll_angle: np.ndarray | None = field(default=None, repr=False)
    tooth_roll_angle: np.ndarray | None = field(default=None, repr=False)
    complete: bool = True
    label: str = ""

    @property
    def separated(self) -> np.ndarray:
        """Whether the teeth separate at each speed."""
        return self.separation.any(axis=1)

    @property
    def peaks(self) -> list[Peak]:
        """Resonance peaks, highest first: the main one, then the parametric one below it."""
        return find_resonance_peaks(self.speed_rpm, self.dynamic_factor)

    def to_frame(self) -> pd.DataFrame:
        """Tidy table: one row per speed and contact position."""
        s, n = self.dynamic_load.shape
        position = np.tile(np.arange(1, n + 1), s)
        frame = pd.DataFrame(
            {
                "speed_rpm": np.repeat(self.speed_rpm, n),
                "position": position,
                "roll_angle_deg": np.tile(np.degrees(self.roll_angle), s) if self.roll_angle is not None else np.nan,
                "dynamic_load_N": self.dynamic_load.ravel(),
                "dynamic_load_ratio": self.dynamic_load.ravel() / self.static_load,
                "separation": self.separation.ravel(),
                "dynamic_factor": np.repeat(self.dynamic_factor, n),
            }
        )
        if self.label:
            frame.insert(0, "study", self.label)
        return frame

    def summary_frame(self) -> pd.DataFrame:
        """One row per speed: dynamic factor, separation and solver outcome."""
        return pd.DataFrame(
            {
                "speed_rpm": self.speed_rpm,
                "dynamic_factor": self.dynamic_factor,
                "separation": self.separated,
                "converged": self.converged,
                "stable": self.stable,
            }
        )

    def to_csv(self, path) -> None:
        """Write :meth:`to_frame` as CSV."""
        self.to_frame().to_csv(path, index=False)

    def to_dict(self) -> dict:
        """The JSON ``sweep`` object (SI, units in the keys)."""
        return {
            "speed_rpm": self.speed_rpm.tolist(),
            "dynamic_factor": self.dynamic_factor.tolist(),
            "separation": self.separated.tolist(),
            "converged": self.converged.tolist(),
            "complete": self.complete,
            "peaks": [{"speed_rpm": p.speed_rpm, "dynamic_factor": p.dynamic_factor, "kind": p.kind} for p in self.peaks],
        }


def find_resonance_peaks(speed_rpm, dynamic_factor, prominence: float = 0.02) -> list[Peak]:
    """Local maxima of the dynamic factor against speed, highest first.

    The highest is the main resonance; the highest of the others that lies
    between 0.3 and 0.7 of its speed is the principal parametric (or
    second-harmonic) resonance the report finds near half of it (§III.3.1).

    Parameters
    ----------
    speed_rpm, dynamic_factor : array_like
        The sweep. [rpm], [-]
    prominence : float
        Least prominence of a peak. [-]
    """
    speed = np.asarray(speed_rpm, dtype=float)
    df = np.asarray(dynamic_factor, dtype=float)
    if speed.size < 3:
        return []
    index, _ = find_peaks(np.concatenate([[-np.inf], df, [-np.inf]]), prominence=prominence)
    index = index - 1
    order = index[np.argsort(df[index])[::-1]]
    if order.size == 0:
        return []
    main = order[0]
    peaks = [Peak(float(speed[main]), float(df[main]), "main")]
    parametric = None
    for k in order[1:]:
        if parametric is None and 0.3 <= speed[k] / speed[main] <= 0.7:
            parametric = k
            peaks.append(Peak(float(speed[k]), float(df[k]), "parametric"))
        else:
            peaks.append(Peak(float(speed[k]), float(df[k]), "other"))
    return peaks


def check_speeds(speed_min: float, speed_max: float, points: int) -> np.ndarray:
    """Evenly spaced speeds, with clear errors for a bad range. [rpm]"""
    if not (np.isfinite(speed_min) and speed_min > 0):
        raise ValueError(f"speed_min must be > 0 rpm; got {speed_min}")
    if not speed_max > speed_min:
        raise ValueError(f"speed_max must exceed speed_min; got speed_min={speed_min}, speed_max={speed_max}")
    if isinstance(points, bool) or int(points) != points or points < 2:
        raise ValueError(f"points must be a whole number >= 2; got {points}")
    return np.linspace(speed_min, speed_max, int(points))


def speed_sweep(system: GearSystem, speeds_rpm, *, progress: bool = False, label: str = "", **solver_options) -> SweepResult:
    """Steady-state response at each speed, with continuation between speeds.

    Parameters
    ----------
    system : GearSystem
        The system.
    speeds_rpm : array_like
        Speeds, ``> 0``, in the order they are solved. [rpm]
    progress : bool
        Show a tqdm progress bar.
    label : str
        Name of the sweep, for tables.
    **solver_options
        Passed to :func:`gearlib.dynamics.steady_state`.

    Returns
    -------
    SweepResult
        Interrupting (``KeyboardInterrupt``) returns the speeds finished so
        far, with ``complete=False``.

    Raises
    ------
    ValueError
        For bad speeds, and where :func:`gearlib.dynamics.steady_state`
        raises at a speed (its message names the speed and the values
        responsible; the sweep's label is put in front).
    """
    speeds = np.atleast_1d(np.asarray(speeds_rpm, dtype=float))
    if speeds.size == 0 or np.any(~np.isfinite(speeds)) or np.any(speeds <= 0):
        raise ValueError(f"speeds must be > 0 rpm; got {speeds_rpm}")
    iterator = speeds
    if progress:
        from tqdm.auto import tqdm

        iterator = tqdm(speeds, desc=label or "speed sweep", unit="speed", leave=False)
    responses = []
    previous = None
    complete = True
    # The speeds whose teeth stay in contact: one batched linear solve for all of them.
    batched = solver_options.get("method", "shooting") == "shooting" and "initial_state" not in solver_options
    linear = linear_steady_states(system, speeds, substeps=solver_options.get("substeps")) if batched else [None] * speeds.size
    try:
        with warnings.catch_warnings(), _one_blas_thread():
            warnings.simplefilter("ignore", ConvergenceWarning)  # reported in the result instead
            for i, rpm in enumerate(iterator):
                start = previous.initial_state if previous is not None and previous.separated else None
                if start is None and linear[i] is not None:
                    responses.append(linear[i])
                    previous = linear[i]
                    continue
                try:
                    response = steady_state(system, rpm, initial_state=start, **solver_options)
                    if not response.periodic and start is not None and "settling_periods" not in solver_options:
                        # continuation with one settling period did not land on a stable orbit: settle longer
                        response = steady_state(system, rpm, initial_state=start, settling_periods=RETRY_SETTLING_PERIODS, **solver_options)
                    if not response.converged and start is not None:  # continuation failed: start afresh
                        response = steady_state(system, rpm, **solver_options)
                except ValueError as exc:
                    if not label or type(exc) is not ValueError:  # keep subclasses (CaseError) as they are
                        raise
                    raise ValueError(f"{label}: {exc}") from exc
                responses.append(response)
                previous = response
    except KeyboardInterrupt:
        complete = False
    if not responses:
        raise KeyboardInterrupt("sweep interrupted before the first speed finished")
    r0 = responses[0]
    tooth = None
    if all(r.tooth_load is not None for r in responses):
        tooth = np.array([r.tooth_load for r in responses])
    return SweepResult(
        speed_rpm=np.array([r.speed_rpm for r in responses]),
        dynamic_factor=np.array([r.dynamic_factor for r in responses]),
        dynamic_load=np.array([r.dynamic_load for r in responses]),
        tooth_load=tooth,
        separation=np.array([r.separation for r in responses]),
        converged=np.array([r.converged for r in responses]),
        stable=np.array([r.stable for r in responses]),
        static_load=r0.static_load,
        roll_angle=r0.roll_angle,
        tooth_roll_angle=r0.tooth_roll_angle,
        complete=complete,
        label=label,
    )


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
    from .shafts import Shaft, gear_inertia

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
    from .geometry import INCH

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
        ``main_dynamic_factor``, ``parametric_resonance_rpm`` and
        ``parametric_dynamic_factor`` (NaN where the sweep shows none).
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
        rows[label] = {
            "mean_mesh_stiffness_N_per_m": system.mesh.mean,
            "computed_mean_mesh_stiffness_N_per_m": case.computed_mean_mesh_stiffness,
            "stiffness_scale": case.stiffness_scale,
            "critical_speed_rpm": float(system.modal().critical_speeds[-1]),
            "main_resonance_rpm": main.speed_rpm if main else np.nan,
            "main_dynamic_factor": main.dynamic_factor if main else np.nan,
            "parametric_resonance_rpm": parametric.speed_rpm if parametric else np.nan,
            "parametric_dynamic_factor": parametric.dynamic_factor if parametric else np.nan,
        }
    return pd.DataFrame(rows).T, sweeps


def study_frame(results: dict[float, SweepResult], parameter: str) -> pd.DataFrame:
    """One row per parameter value and speed: the dynamic factor table of a study."""
    rows = []
    for value, sweep in results.items():
        frame = sweep.summary_frame()
        frame.insert(0, parameter, value)
        rows.append(frame)
    return pd.concat(rows, ignore_index=True)
