"""The parametric study (report §III.3): speed sweeps and two-parameter studies.

A sweep solves the periodic steady state at each speed with
:func:`gearlib.dynamics.steady_state`, following each branch of solutions
by continuation in steps of its own size (the grid only says where results
are reported); while the teeth stay in contact every speed is one linear
solve.  A separating mesh is nonlinear, and near its resonances several
stable periodic solutions can coexist: the sweep runs up and down
(:data:`DIRECTIONS`), follows each branch to its folds, looks from seeded
starts for branches neither run reaches, and finds the bands where
solutions coexist and the jump speeds (:class:`Jump`).  Results come back
as :class:`SweepResult` (and pandas tables through ``to_frame``).
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from ._lazy import LazyModule
from .dynamics import (RETRY_SETTLING_PERIODS, ConvergenceWarning, GearSystem, WorkCapError, linear_steady_states, one_blas_thread,
                       state_scales, static_state, steady_state, substep_steady_state)
from .dynamics.contact import X
from .dynamics.response import NOT_SETTLED

pd = LazyModule("pandas")  # tables only: pandas is imported where one is made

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
class Jump:
    """A jump of one sweep branch between two neighbouring speeds of the sweep.

    Attributes
    ----------
    speed_rpm : float
        Midpoint of the two speeds. [rpm]
    bracket_rpm : tuple of float
        The last speed on the branch and the first after the jump, in the
        sweep's direction. [rpm]
    direction : {"up", "down"}
        The sweep direction that jumps.
    dynamic_factor_before, dynamic_factor_after : float
        The branch's dynamic factor at the two speeds. [-]
    """

    speed_rpm: float
    bracket_rpm: tuple[float, float]
    direction: str
    dynamic_factor_before: float
    dynamic_factor_after: float


COEXISTENCE_TOLERANCE = 1e-3
"""Relative difference of the up and down branches' dynamic factors above which two periodic
solutions coexist at a speed.  Outside a band both branches converge to the one orbit, and
differ by the solver tolerance (about 1e-8). [-]"""


@dataclass(frozen=True)
class SweepResult:
    """Dynamic response over a range of speeds.

    A speed's solution is *attracting* (:attr:`attracting`) when it is a
    stable orbit of any period or a recorded attractor: what the gears settle
    on.  The envelope, the bands and the peaks are over attracting solutions.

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
    direction : {"up", "down", "both"}
        How it was swept.  For ``"both"`` the arrays above are the envelope:
        at each speed the row of the branch with the larger dynamic factor
        among the attracting ones (:attr:`attracting`); :attr:`branch` says
        which.
    up, down : SweepResult or None
        The two branches of a ``"both"`` sweep, on the same speeds.
    others : tuple of SweepResult
        Further branches of a ``"both"`` sweep that neither continuation
        reaches, found from seeded starts (:func:`seed_states`) and followed
        both ways: each on the speeds where it exists apart from the up and
        down branches (ascending), ``direction="seeded"``.  The envelope
        takes them into account.
    envelope_branch : ndarray of str or None
        For a ``"both"`` sweep, :attr:`branch` as the envelope was formed.
    back_side_contact : ndarray of bool, shape (s,), or None
        Whether the back flanks strike at each speed (a rattle across the
        backlash).
    continued : ndarray of bool, shape (s,), or None
        For a one-direction run: whether each speed's solution was reached
        by continuing the solution at the speed before it in the run's
        order (False at the first speed and after a jump).
    response_type : ndarray of str, shape (s,), or None
        What the gears do at each speed
        (:attr:`gearlib.dynamics.DynamicResponse.response_type`):
        ``"period-1"``, ``"period-k"`` where no period-1 orbit is stable and
        a stable orbit of ``k`` mesh periods is, ``"not periodic"`` where the
        envelope of a recorded attractor stands in.  The dynamic factor is
        the largest load over that motion.
    unstable : tuple of (ndarray, ndarray, ndarray)
        With ``speed_sweep(..., unstable=True)``: the parts of the branches
        between their folds, traced around each jump's fold by
        pseudo-arclength continuation
        (:func:`gearlib.dynamics.continuation.arclength_branch`), each as
        ``(speed_rpm, dynamic_factor, stable)`` in the order traced.  No run
        or integration reaches their unstable points; figures draw them
        dashed.
    initial_state : ndarray, shape (s, 7), or None
        Each speed's periodic state ``[y, y', 1]`` at the start of a mesh
        period (:attr:`DynamicResponse.initial_state`): a start for a
        continuation or for an independent integration on the orbit.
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
    direction: str = "up"
    up: SweepResult | None = field(default=None, repr=False)
    down: SweepResult | None = field(default=None, repr=False)
    initial_state: np.ndarray | None = field(default=None, repr=False)
    others: tuple = field(default=(), repr=False)
    envelope_branch: np.ndarray | None = field(default=None, repr=False)
    back_side_contact: np.ndarray | None = field(default=None, repr=False)
    continued: np.ndarray | None = field(default=None, repr=False)
    response_type: np.ndarray | None = field(default=None, repr=False)
    unstable: tuple = field(default=(), repr=False)

    @property
    def attracting(self) -> np.ndarray:
        """Whether each speed's solution is what the gears settle on: converged and stable, or a
        recorded attractor (``response_type`` "not periodic")."""
        return _attracting(self.converged, self.stable, self.response_type)

    @property
    def dynamic_factor_up(self) -> np.ndarray | None:
        """Dynamic factor of the branch swept up (None if not swept up). [-]"""
        return self.up.dynamic_factor if self.up is not None else (self.dynamic_factor if self.direction == "up" else None)

    @property
    def dynamic_factor_down(self) -> np.ndarray | None:
        """Dynamic factor of the branch swept down (None if not swept down). [-]"""
        return self.down.dynamic_factor if self.down is not None else (self.dynamic_factor if self.direction == "down" else None)

    @property
    def branch(self) -> np.ndarray:
        """Which branch each speed's row comes from: "up" or "down" where two solutions coexist
        (or only one branch is periodic), "both" where both find the one solution, "seeded" where
        the row is one of :attr:`others`; for a one-direction sweep, its direction."""
        if self.envelope_branch is not None:
            return self.envelope_branch
        if self.up is None or self.down is None:
            return np.full(self.speed_rpm.size, self.direction)
        periodic_up, periodic_down = self.up.attracting, self.down.attracting
        one = periodic_up & periodic_down & ~self.coexistence
        return np.where(one, "both", np.where(_takes_down(self.up, self.down), "down", "up"))

    def response_type_of(self, peak: Peak) -> str | None:
        """:attr:`response_type` at the speed of ``peak`` (one of :attr:`peaks`): what kind of motion it is."""
        if self.response_type is None:
            return None
        return str(self.response_type[int(np.flatnonzero(self.speed_rpm == peak.speed_rpm)[0])])

    def branch_of(self, peak: Peak) -> str:
        """:attr:`branch` at the speed of ``peak`` (one of :attr:`peaks`)."""
        return str(self.branch[int(np.flatnonzero(self.speed_rpm == peak.speed_rpm)[0])])

    @property
    def up_peak(self) -> tuple[float, float]:
        """Speed [rpm] and dynamic factor [-] of the highest point of the branch swept up
        (of this sweep itself if it was not swept both ways)."""
        upward = self.up if self.up is not None else self
        k = int(np.argmax(upward.dynamic_factor))
        return float(upward.speed_rpm[k]), float(upward.dynamic_factor[k])

    @property
    def coexistence(self) -> np.ndarray:
        """Speeds where two different periodic solutions coexist: both branches converged and
        stable, their dynamic factors more than :data:`COEXISTENCE_TOLERANCE` apart (relative);
        or a seeded branch (:attr:`others`) holds a stable solution there."""
        coexisting = self.runs_differ
        for other in self.others:
            coexisting = coexisting | (np.isin(self.speed_rpm, other.speed_rpm[other.attracting]))
        return coexisting

    @property
    def runs_differ(self) -> np.ndarray:
        """Speeds where the runs up and down end on different stable solutions: :attr:`coexistence`
        of the two continuations alone (the bands of :attr:`jumps`)."""
        if self.up is None or self.down is None:
            return np.zeros(self.speed_rpm.size, dtype=bool)
        up, down = self.up, self.down
        periodic = up.attracting & down.attracting
        apart = np.abs(up.dynamic_factor - down.dynamic_factor) > COEXISTENCE_TOLERANCE * np.maximum(up.dynamic_factor, down.dynamic_factor)
        return periodic & apart

    @property
    def bands(self) -> list[tuple[float, float]]:
        """Speed ranges ``(lowest, highest)`` of the sweep's speeds where two solutions coexist. [rpm]"""
        order = np.argsort(self.speed_rpm, kind="stable")
        both, speed = self.coexistence[order], self.speed_rpm[order]
        bands, first = [], None
        for k in range(speed.size):
            if both[k] and first is None:
                first = k
            if first is not None and (k == speed.size - 1 or not both[k + 1]):
                bands.append((float(speed[first]), float(speed[k])))
                first = None
        return bands

    @property
    def jumps(self) -> list[Jump]:
        """The jumps of each branch where it leaves a coexistence band, in ascending speed.

        Swept up, the branch followed through a band leaves it at the band's
        top; swept down, at its bottom.  A band that reaches the end of the
        speed range has no jump inside it.
        """
        if self.up is None or self.down is None:
            return []
        order = np.argsort(self.speed_rpm, kind="stable")
        both, speed = self.runs_differ[order], self.speed_rpm[order]
        up, down = self.up.dynamic_factor[order], self.down.dynamic_factor[order]
        jumps = []
        for k in range(speed.size - 1):
            if both[k] and not both[k + 1]:  # a band's top: the upward branch jumps
                jumps.append(Jump(float(0.5 * (speed[k] + speed[k + 1])), (float(speed[k]), float(speed[k + 1])), "up", float(up[k]), float(up[k + 1])))
            if not both[k] and both[k + 1]:  # a band's bottom: the downward branch jumps
                jumps.append(Jump(float(0.5 * (speed[k] + speed[k + 1])), (float(speed[k + 1]), float(speed[k])), "down", float(down[k + 1]), float(down[k])))
        return jumps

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
        """One row per speed: dynamic factor, separation, solver outcome, the kind of motion and (swept both ways) its branch."""
        frame = pd.DataFrame(
            {
                "speed_rpm": self.speed_rpm,
                "dynamic_factor": self.dynamic_factor,
                "separation": self.separated,
                "converged": self.converged,
                "stable": self.stable,
            }
        )
        if self.response_type is not None:
            frame["response_type"] = self.response_type
        if self.direction == "both":
            frame["branch"] = self.branch
        return frame

    def to_csv(self, path) -> None:
        """Write :meth:`to_frame` as CSV."""
        self.to_frame().to_csv(path, index=False)

    def to_dict(self) -> dict:
        """The JSON ``sweep`` object (SI, units in the keys).

        ``dynamic_factor`` is the envelope of the branches swept (the design
        value); ``dynamic_factor_up`` and ``dynamic_factor_down`` are the
        branches (null where not swept), ``jumps`` and
        ``coexistence_bands_rpm`` where they differ; ``branch`` says which
        branch each speed's envelope value comes from and
        ``seeded_branches`` holds the branches found from seeded starts;
        ``response_type`` says at each speed what kind of motion the
        envelope's value belongs to ("period-1", "period-k", "not
        periodic").  Each peak says which branch it lies on and its
        response type.
        """
        def listed(values):
            return None if values is None else np.asarray(values).tolist()
        return {
            "speed_rpm": self.speed_rpm.tolist(),
            "direction": self.direction,
            "dynamic_factor": self.dynamic_factor.tolist(),
            "dynamic_factor_up": listed(self.dynamic_factor_up),
            "dynamic_factor_down": listed(self.dynamic_factor_down),
            "separation": self.separated.tolist(),
            "converged": self.converged.tolist(),
            "stable": self.stable.tolist(),
            "complete": self.complete,
            "coexistence_bands_rpm": [list(band) for band in self.bands],
            "jumps": [{"speed_rpm": j.speed_rpm, "bracket_rpm": list(j.bracket_rpm), "direction": j.direction,
                       "dynamic_factor_before": j.dynamic_factor_before, "dynamic_factor_after": j.dynamic_factor_after} for j in self.jumps],
            "response_type": None if self.response_type is None else self.response_type.tolist(),
            "peaks": [{"speed_rpm": p.speed_rpm, "dynamic_factor": p.dynamic_factor, "kind": p.kind, "branch": self.branch_of(p),
                       "response_type": self.response_type_of(p)} for p in self.peaks],
            "branch": np.asarray(self.branch).tolist(),
            "seeded_branches": [{"speed_rpm": o.speed_rpm.tolist(), "dynamic_factor": o.dynamic_factor.tolist(), "stable": o.stable.tolist(),
                                 "response_type": None if o.response_type is None else o.response_type.tolist()} for o in self.others],
        }


def prominent_maxima(values, prominence: float) -> np.ndarray:
    """Indices of the local maxima of ``values`` whose prominence is at least ``prominence``.

    A local maximum is a sample higher than its neighbours; a flat top counts
    once, at its middle (the left one of two middle samples).  Its prominence
    is its height above the higher of the two lowest points between it and
    the nearest higher sample on each side (or the end of the array).  These
    are the definitions of ``scipy.signal.find_peaks`` with ``prominence``
    (and of topography), written here because importing ``scipy.signal``
    took 1.6 s, a third of the time of each chapter's first cell and of the
    command line's start (issue 13); ``tests/test_study.py`` checks that the
    two agree.

    Parameters
    ----------
    values : array_like, shape (n,)
        The samples; ``-inf`` is allowed (a floor at the ends). [any]
    prominence : float
        Least prominence kept. [same as values]

    Returns
    -------
    ndarray of int
        The maxima, in increasing order.
    """
    x = np.asarray(values, dtype=float)
    kept = []
    i, last = 1, x.size - 1
    while i < last:
        if x[i - 1] < x[i]:
            ahead = i + 1
            while ahead < last and x[ahead] == x[i]:
                ahead += 1
            if x[ahead] < x[i]:
                peak = (i + ahead - 1) // 2
                higher_left = np.flatnonzero(x[:peak] > x[peak])
                higher_right = np.flatnonzero(x[peak + 1:] > x[peak])
                left = x[(higher_left[-1] + 1 if higher_left.size else 0):peak + 1].min()
                right = x[peak:(peak + 1 + higher_right[0] if higher_right.size else x.size)].min()
                if x[peak] - max(left, right) >= prominence:
                    kept.append(peak)
                i = ahead
        i += 1
    return np.array(kept, dtype=int)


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
    index = prominent_maxima(np.concatenate([[-np.inf], df, [-np.inf]]), prominence) - 1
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


def check_speeds(speed_min: float, speed_max: float, points: int) -> np.ndarray:
    """Evenly spaced speeds, with clear errors for a bad range. [rpm]"""
    if not (np.isfinite(speed_min) and speed_min > 0):
        raise ValueError(f"speed_min must be > 0 rpm; got {speed_min}")
    if not speed_max > speed_min:
        raise ValueError(f"speed_max must exceed speed_min; got speed_min={speed_min}, speed_max={speed_max}")
    if isinstance(points, bool) or int(points) != points or points < 2:
        raise ValueError(f"points must be a whole number >= 2; got {points}")
    return np.linspace(speed_min, speed_max, int(points))


DIRECTIONS = ("up", "down", "both")
"""Directions of a speed sweep: continued upward, downward, or both ways."""


def speed_sweep(system: GearSystem, speeds_rpm, *, direction: str = "both", progress: bool = False, label: str = "",
                unstable: bool = False, **solver_options) -> SweepResult:
    """Steady-state response at each speed, continued along the speed axis, up, down or both ways.

    A separating mesh is a nonlinear system, and near its resonances
    several stable periodic solutions can coexist at one speed: a lower one
    reached sweeping up and an upper one reached sweeping down (the jump
    phenomenon of gear rigs), and branches that neither run reaches.  Each
    direction follows one branch by continuation: each step starts Newton
    on the secant prediction from the branch's last two orbits, and the
    steps are the branch's own, sized by how well the last was predicted
    (:data:`CONTINUATION_TARGET`), not the grid's; the grid only says where
    results are reported.  Where a branch ends (a fold, located to
    :data:`MIN_CONTINUATION_STEP` of the speed) the gears jump there, and
    the branch they land on is followed on.  While the teeth stay in
    contact a speed is one linear solve (one batched solve for all of
    them).

    Swept both ways, a seeded search then looks for the branches that
    neither continuation reaches: at a fixed lattice of speeds
    (:func:`seed_speeds`, every 20 % over the mesh mode's resonances) the
    period map starts from large mesh oscillations, free flight and
    back-side contact (:func:`seed_states`), every distinct stable orbit is
    kept and followed both ways over the grid (:attr:`SweepResult.others`),
    and the envelope is the largest dynamic factor over every stable
    solution found.  So a coarse grid and a fine one, and a range and a
    part of it, give the same envelope where they overlap.

    Parameters
    ----------
    system : GearSystem
        The system.
    speeds_rpm : array_like
        Speeds, ``> 0``; the results keep their order. [rpm]
    direction : {"both", "up", "down"}
        ``"up"`` solves in ascending speed, ``"down"`` in descending;
        ``"both"`` (default) does both and returns the envelope of their
        stable branches, with each branch in :attr:`SweepResult.up` and
        :attr:`SweepResult.down`.
    progress : bool
        Show a tqdm progress bar.
    label : str
        Name of the sweep, for tables.
    unstable : bool
        Also trace the unstable parts of the branches between their folds
        (:func:`unstable_parts`, :attr:`SweepResult.unstable`), for figures
        that draw them dashed; tens of milliseconds a fold.
    **solver_options
        Passed to :func:`gearlib.dynamics.steady_state`.

    Returns
    -------
    SweepResult
        Interrupting (``KeyboardInterrupt``) returns the speeds finished so
        far of the first branch, with ``complete=False``.

    Raises
    ------
    ValueError
        For bad speeds or direction, and where
        :func:`gearlib.dynamics.steady_state` raises at a speed (its message
        names the speed and the values responsible; the sweep's label is put
        in front).
    """
    *_, result = sweep_stages(system, speeds_rpm, direction=direction, progress=progress, label=label, **solver_options)
    if unstable and result.complete:
        result = dataclasses.replace(result, unstable=unstable_parts(system, result, **solver_options))
    return result


def unstable_parts(system: GearSystem, sweep: SweepResult, **solver_options) -> tuple:
    """The parts of a sweep's branches between their folds: :attr:`SweepResult.unstable`.

    From the last orbit before each jump of :attr:`SweepResult.jumps`, the
    branch is traced around its fold by pseudo-arclength continuation
    (:func:`gearlib.dynamics.continuation.arclength_branch`) until it is
    stable again (past its other fold, where the other run follows it) or
    leaves the sweep's range; a jump within a grid step of a part already
    traced is not traced again.  Each part is ``(speed_rpm, dynamic_factor,
    stable)``, the dynamic factor of each point's orbit
    (:func:`gearlib.dynamics.steady_state` started on it).
    """
    from .dynamics.continuation import arclength_branch

    if sweep.up is None or sweep.down is None:
        return ()
    parts, spans = [], []
    low, high = float(sweep.speed_rpm.min()), float(sweep.speed_rpm.max())
    grid_step = float(np.diff(np.sort(sweep.speed_rpm)).max()) if sweep.speed_rpm.size > 1 else 0.0
    with warnings.catch_warnings(), one_blas_thread():
        warnings.simplefilter("ignore", ConvergenceWarning)
        for jump in sweep.jumps:
            last = jump.bracket_rpm[0]
            if any(lo <= last <= hi for lo, hi in spans):
                continue
            run = sweep.up if jump.direction == "up" else sweep.down
            i = int(np.flatnonzero(run.speed_rpm == last)[0])
            orbit = steady_state(system, last, initial_state=run.initial_state[i], **solver_options)
            if not (orbit.converged and orbit.period_multiple == 1):
                continue
            arc = arclength_branch(system, orbit, 1 if jump.direction == "up" else -1, speed_range=(low, high))
            if arc.speed_rpm.size == 0:
                continue
            factors = np.array([steady_state(system, rpm, initial_state=z, settling_periods=0, **solver_options).dynamic_factor
                                for rpm, z in zip(arc.speed_rpm, arc.initial_state)])
            parts.append((np.concatenate([[last], arc.speed_rpm]), np.concatenate([[orbit.dynamic_factor], factors]),
                          np.concatenate([[orbit.stable], arc.stable])))
            spans.append((min(last, arc.speed_rpm.min()) - grid_step, max(last, arc.speed_rpm.max()) + grid_step))
    return tuple(parts)


def sweep_stages(system: GearSystem, speeds_rpm, *, direction: str = "both", progress: bool = False, label: str = "",
                 **solver_options):
    """:func:`speed_sweep` one branch at a time: an iterator of its results as they grow.

    For ``direction="both"`` it yields the branch swept up (a one-direction
    :class:`SweepResult`, ``direction="up"``) as soon as it is solved (where
    it has speeds without a stable period-1 orbit, first with their unstable
    orbits, then again with the attractors the gears settle on there), then
    the two-way result that adds the branch swept down to it (the upward
    branch is not solved again), and then, where the seeded search finds
    branches that neither continuation reaches, the result with them
    (:attr:`SweepResult.others`).  The last is what :func:`speed_sweep`
    returns.
    For one direction it yields that result once.  The study explorer draws
    the first while the second is solved.  Parameters, results and errors
    are those of :func:`speed_sweep`; bad speeds or direction raise here,
    before the first branch.
    """
    speeds = np.atleast_1d(np.asarray(speeds_rpm, dtype=float))
    if speeds.size == 0 or np.any(~np.isfinite(speeds)) or np.any(speeds <= 0):
        raise ValueError(f"speeds must be > 0 rpm; got {speeds_rpm}")
    if direction not in DIRECTIONS:
        raise ValueError(f"direction must be one of {', '.join(map(repr, DIRECTIONS))}; got {direction!r}")
    return _stages(system, speeds, direction, progress, label, solver_options)


def _stages(system, speeds, direction, progress, label, solver_options):
    """The generator of :func:`sweep_stages` (its arguments checked)."""
    # The speeds whose teeth stay in contact: one batched linear solve for all of them, shared by both branches.
    batched = solver_options.get("method", "shooting") == "shooting" and "initial_state" not in solver_options
    lattice, lattice_linear = None, None  # the seeded search's speeds (seed_speeds), solved in the same batch
    if batched and direction == "both":
        lattice = seed_speeds(system, float(speeds.min()), float(speeds.max()))
    linear = linear_steady_states(system, speeds if lattice is None else np.concatenate([speeds, lattice]),
                                  substeps=solver_options.get("substeps")) if batched else [None] * speeds.size
    if lattice is not None:
        linear, lattice_linear = linear[:speeds.size], linear[speeds.size:]
    ascending = np.argsort(speeds, kind="stable")
    orders = {"up": ascending, "down": ascending[::-1]}
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=speeds.size * (2 if direction == "both" else 1), desc=label or "speed sweep", unit="speed", leave=False)
    branches, by_index = {}, {}
    first = None  # the first branch's (responses by speed index, continued flags by speed index)
    try:
        for name in ("up", "down") if direction == "both" else (direction,):
            quick = direction == "both" and name == "up"  # the first picture: without the attractors, which can take seconds
            responses, continued, complete = _branch(system, speeds, orders[name], linear, solver_options, label, bar, first,
                                                      linear_tried=batched, attractors=not quick)
            if quick and complete and not all(r.periodic for r in responses):
                back = np.argsort(orders[name])
                yield _sweep_result([responses[k] for k in back], label, name)  # unstable orbits where no period-1 one is stable
                responses, continued, complete = _branch(system, speeds, orders[name], linear, solver_options, label, None, first,
                                                          linear_tried=batched)
                quick = False
            if complete and first is None:
                first = _FirstBranch.of(orders[name], responses, continued)
            if not complete:
                if not branches and not responses:
                    raise KeyboardInterrupt("sweep interrupted before the first speed finished")
                if not branches:  # the first branch, cut short: what it has, in the order solved
                    yield _sweep_result(responses, label, name, complete=False)
                    return
                break  # the second branch, cut short: the first alone
            back = np.argsort(orders[name])
            by_index[name] = [responses[k] for k in back]
            branches[name] = dataclasses.replace(_sweep_result(by_index[name], label, name), continued=np.array(continued, dtype=bool)[back])
            if quick:  # all periodic: the first picture is the run up itself
                yield branches[name]
        if len(branches) == 2:
            yield _envelope(branches["up"], branches["down"], label)  # the two continuations; then the seeded search
            reversible = {name: _reversible(by_index[name], branches[name].continued, orders[name]) for name in ("up", "down")}
            runs = [_covering(by_index["up"][i], by_index["down"][i], reversible["up"][i], reversible["down"][i]) for i in range(speeds.size)]
            try:
                with warnings.catch_warnings(), one_blas_thread():
                    warnings.simplefilter("ignore", ConvergenceWarning)
                    seeded = _seeded_branches(system, speeds, runs, solver_options, lattice_linear)
            except ValueError as exc:
                if not label or type(exc) is not ValueError:
                    raise
                raise ValueError(f"{label}: {exc}") from exc
            except KeyboardInterrupt:
                return  # the two-way result without the seeded search was the last yielded
            others = []
            for branch in seeded:
                indices = sorted(branch, key=lambda i: speeds[i])
                others.append((np.array(indices), _sweep_result([branch[i] for i in indices], label, "seeded")))
            if others:
                yield _envelope(branches["up"], branches["down"], label, others)
    finally:
        if bar is not None:
            bar.close()
    if len(branches) == 1:
        only = next(iter(branches.values()))
        yield only if direction != "both" else dataclasses.replace(only, complete=False)


def _branch(system, speeds, order, linear, solver_options, label, bar, first=None, linear_tried=True, attractors=True) -> tuple[list, list, bool]:
    """One direction's responses in the order ``order`` solves them, whether each was continued, and whether it finished.

    ``continued[k]`` is True where ``responses[k]`` was reached by continuing
    ``responses[k - 1]`` (in one step or in smaller ones, or by the linear
    solve where both stay in contact), False where the branch jumped (a
    restart from the static state or a longer settling) and at the first speed.

    With ``first`` (a :class:`_FirstBranch`: the other direction, solved
    before), a speed is taken from the first branch where this one provably
    follows it: the previous speed's orbit is the first branch's orbit there,
    and the first branch reached that orbit by continuing from this speed's
    separating orbit (the same smooth piece of branch, which continuing back
    follows too).  Outside the bands of coexisting solutions that is half of
    the second branch's separating speeds.

    Without ``attractors`` a speed with no stable period-1 orbit keeps the
    unstable one (a quick first picture of a sweep; not the gears' motion).

    ``linear`` holds the batched linear solve's response at each speed
    (:func:`gearlib.dynamics.linear_steady_states`); with ``linear_tried``
    its None entries are speeds where that solve was tried and does not
    hold (then it is not tried again), otherwise speeds it was not tried at.
    """
    responses, continued = [], []
    trail, step = [], None  # the branch's last orbits (continuation steps included) and its step size [rpm]
    try:
        with warnings.catch_warnings(), one_blas_thread():
            warnings.simplefilter("ignore", ConvergenceWarning)  # reported in the result instead
            for k, i in enumerate(order):
                rpm = speeds[i]
                if first is not None and k > 0 and first.followed_back(order[k - 1], i, responses[-1]):
                    responses.append(first.responses[i])
                    continued.append(True)
                    trail = [responses[-2], responses[-1]] if len(responses) > 1 else [responses[-1]]
                    if bar is not None:
                        bar.update()
                    continue
                try:
                    if linear[i] is not None and (not responses or not responses[-1].separated):
                        response, stepped = linear[i], True  # in contact here and at the speed before: one linear solve
                        trail, step = [response], None
                        if attractors and not response.periodic:  # (a linear solve is stable, but for an unforced mode)
                            response, trail, stepped = _where_lost(system, response, responses[-1] if responses else None, solver_options)
                    elif not responses:
                        response, stepped = _solved(system, rpm, None, linear_tried, solver_options), True
                        trail, step = [response], None
                        if attractors and not response.periodic:
                            response, trail, stepped = _where_lost(system, response, None, solver_options)
                    else:
                        response, trail, step, stepped = _stepped_on(system, trail, rpm, step, linear[i], linear_tried, solver_options,
                                                                     attractors)
                except ValueError as exc:
                    if not label or type(exc) is not ValueError:  # keep subclasses (CaseError) as they are
                        raise
                    raise ValueError(f"{label}: {exc}") from exc
                continued.append(bool(responses) and stepped)
                responses.append(response)
                if bar is not None:
                    bar.update()
    except KeyboardInterrupt:
        return responses, continued, False
    return responses, continued, True


def _stepped_on(system, trail: list, rpm: float, step, linear, linear_tried, solver_options, attractors=True):
    """One step of a run (or of a seeded branch) from ``trail[-1]`` to ``rpm``: ``(response, trail, step, continued)``.

    From a stable period-1 orbit the branch is continued and jumps where it
    ends (:func:`_followed`); from an attractor of several periods, or a
    recorded one, that attractor is followed (:func:`_attractor_followed`).
    With ``attractors``, where no period-1 orbit is stable at ``rpm`` the
    loss of stability is located and the gears' attractor found there
    (:func:`_where_lost`); without, the unstable orbit is kept (a quick
    first picture).  ``trail`` returned ends with what the next step goes on
    from: the response, or the recorded attractor at the last lattice speed
    before ``rpm`` (:func:`_carried`).  ``continued`` is False where the
    step jumped or settled on an attractor.
    """
    if _on_period_1(trail[-1]):
        response, trail, step, jumped = _followed(system, trail, rpm, step, linear, linear_tried, solver_options, attractors)
    else:  # on an attractor at the speed before (or, without attractors, an unstable orbit): follow it
        response, trail, step, jumped = _attractor_followed(system, trail, rpm, step, solver_options, attractors)
    if attractors and not response.periodic and response.response_type == "period-1":  # no stable orbit: what the gears settle on
        lost = _loss_in(trail)  # where the continuation passed from a stable orbit to an unstable one
        before, first = lost if lost else (next((r for r in reversed(trail) if r.speed_rpm != rpm), None), response)
        response, trail, _ = _where_lost(system, response, before, solver_options, first)
        return response, trail, None, False
    carried = trail[-1] is not response and trail[-1].response_type == "not periodic"
    if not carried and (jumped or trail[-1] is not response):
        trail = [response]  # a new piece of branch starts here
    return response, trail, step, not jumped


def _where_lost(system, unstable, before, solver_options, first=None):
    """:func:`_entered` for a run: ``(attractor, trail, continued)``, the trail to go on from (the recorded attractor at its
    last lattice speed, or the attractor), and False (an attractor is not continued: a second run does not reuse it)."""
    response, chain = _entered(system, unstable, before, solver_options, first)
    return response, [chain if chain is not None else response], False


@dataclass(frozen=True)
class _FirstBranch:
    """The branch a two-way sweep solved first, by speed index, for the second to follow where it may."""

    responses: list  # DynamicResponse by speed index
    continued: list  # bool by speed index: reached by continuing from the previous speed of its order

    @classmethod
    def of(cls, order, responses, continued) -> "_FirstBranch":
        by_index, flags = [None] * len(order), [False] * len(order)
        for i, response, flag in zip(order, responses, continued):
            by_index[i], flags[i] = response, flag
        return cls(by_index, flags)

    def followed_back(self, previous: int, index: int, last) -> bool:
        """Whether continuing ``last`` (the second branch's orbit at speed ``previous``) to speed ``index``
        reaches the first branch's orbit there.

        True where ``last`` is the first branch's orbit at ``previous``
        (to 1e-9), which the first branch reached by continuing from its
        separating, periodic orbit at ``index``.
        """
        mine, theirs = self.responses[previous], self.responses[index]
        if not (self.continued[previous] and theirs.separated and theirs.periodic and mine.separated):
            return False
        return last is mine or bool(np.allclose(last.initial_state, mine.initial_state, rtol=1e-9, atol=0.0))


@dataclass(frozen=True)
class Solutions:
    """The periodic solutions found at one speed (:func:`solutions_at`).

    Attributes
    ----------
    from_static : DynamicResponse
        The solution :func:`gearlib.dynamics.steady_state` reaches from the static state; where that
        period-1 orbit is not stable, the attractor the gears settle on from there
        (:func:`gearlib.dynamics.attractor_response`: a period-k orbit or a recorded envelope).
    others : tuple of (DynamicResponse, str)
        Other attracting solutions, each with how it was reached (e.g. "sweeping down from 9000 rpm").
    """

    from_static: object
    others: tuple = ()

    @property
    def coexisting(self) -> bool:
        """Whether more than one periodic solution was found."""
        return bool(self.others)

    @property
    def design(self):
        """The periodic solution with the largest dynamic factor (the design value)."""
        candidates = [self.from_static] if self.from_static.attracting or not self.others else []
        return max(candidates + [r for r, _ in self.others], key=lambda r: r.dynamic_factor)

    def to_dict(self) -> dict:
        """``other_solutions`` of the JSON ``response`` object."""
        return {
            "coexisting_solutions": self.coexisting,
            "other_solutions": [{"dynamic_factor": r.dynamic_factor, "reached_by": how, "separation": bool(r.separated),
                                 "stable": bool(r.stable), "converged": bool(r.converged)} for r, how in self.others],
        }


SOLUTION_SEARCH_SPAN = (0.5, 2.0)
"""Speeds, as multiples of the speed asked, from which :func:`solutions_at` sweeps up and down to it. [-]"""
SOLUTION_SEARCH_POINTS = 20
"""Speeds of each of those sweeps (2.6-5 % of the speed apart; a continuation step that fails is
retried in smaller steps, so on the report's system 16, 25 and 40 points find the same solutions
at 4800-7200 rpm).  Not fewer: where both ends are in contact, a sweep takes the linear solution at
each, and with two points the run down from 2x the speed would not pass through the resonance where
its branch separates (on nasa-baseline at 5959 rpm it then missed the upper solution, 4.61). [-]"""


def solutions_at(system: GearSystem, speed_rpm: float, *, from_static=None, **solver_options) -> Solutions:
    """The periodic solutions at one speed: from the static state, and by sweeping up and down to it.

    Inside a band of coexisting solutions the static state reaches one of
    them; the other is found by following its branch: sweeping up from
    ``0.5 x`` the speed and down from ``2 x`` (:data:`SOLUTION_SEARCH_SPAN`,
    :data:`SOLUTION_SEARCH_POINTS` speeds each), as a rig run up or down to
    that speed would (not below the lowest speed the solver resolves,
    :meth:`GearSystem.lowest_speed_rpm`); and from seeded starts
    (:func:`seed_states`) within the sweeps' search domain
    (:data:`SEARCH_DOMAIN`).  Solutions whose dynamic factors differ by more
    than :data:`COEXISTENCE_TOLERANCE` (relative) are distinct.

    Parameters
    ----------
    system : GearSystem
    speed_rpm : float
        Pinion speed, ``> 0``. [rpm]
    from_static : DynamicResponse or None
        The solution from the static state at this speed, if already solved
        (``steady_state(system, speed_rpm, **solver_options)``): the
        dynamics explorer draws it first, then looks for the others. [-]
    **solver_options
        Passed to :func:`gearlib.dynamics.steady_state`.

    Returns
    -------
    Solutions
    """
    if from_static is None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            from_static = steady_state(system, speed_rpm, **solver_options)
    if not from_static.periodic:  # no stable period-1 orbit from the static state: what the gears settle on from there
        from_static = _attractor(system, from_static, None, solver_options)
    found = [from_static]
    others = []
    lowest = system.lowest_speed_rpm() * (1.0 + 1e-9)  # the search never asks for a speed the solver cannot resolve
    for name, factor in (("up", SOLUTION_SEARCH_SPAN[0]), ("down", SOLUTION_SEARCH_SPAN[1])):
        begin = max(factor * speed_rpm, lowest)
        if name == "up" and begin >= speed_rpm:
            continue  # at the lowest speed the solver resolves: nothing to sweep up from
        speeds = np.linspace(begin, speed_rpm, SOLUTION_SEARCH_POINTS)
        order = np.argsort(speeds) if name == "up" else np.argsort(speeds)[::-1]
        linear = linear_steady_states(system, speeds, substeps=solver_options.get("substeps"))
        responses, _, _ = _branch(system, speeds, order, linear, solver_options, "", None)
        reached = responses[-1]
        if reached.attracting and all(abs(reached.dynamic_factor - r.dynamic_factor) > COEXISTENCE_TOLERANCE * max(reached.dynamic_factor, r.dynamic_factor)
                                    for r in found):
            found.append(reached)
            others.append((reached, f"sweeping {name} from {begin:.0f} rpm" if begin >= 100 else f"sweeping {name} from {begin:.3g} rpm"))
    critical = float(np.max(system.modal().critical_speeds))
    seeded = speed_rpm >= SEARCH_DOMAIN[0] * critical  # below, no resonance of the mesh mode to hold another branch (as a sweep)
    for response, name in _seeded_solutions(system, float(speed_rpm), [r for r in found if r.periodic], solver_options) if seeded else ():
        if all(abs(response.dynamic_factor - r.dynamic_factor) > COEXISTENCE_TOLERANCE * max(response.dynamic_factor, r.dynamic_factor)
               for r in found):
            found.append(response)
            others.append((response, f"from a seeded start ({name})"))
    return Solutions(from_static, tuple(others))


def _seeded_solutions(system, rpm: float, reached: list, solver_options) -> list:
    """The attracting solutions at ``rpm`` reached from :func:`seed_states` that are not in ``reached``: ``[(response, seed name), ...]``.

    Each seed is advanced :data:`SEED_SCREEN_PERIODS` periods; one that is
    not then within :data:`SEED_SETTLED_DISTANCE` of a period-1 orbit known
    here is solved (Newton on the period map).  A stable orbit is kept where
    it is new (:func:`_is_known`); where Newton converges on an unstable
    period-1 orbit, the attractor the seed settles on (:func:`_attractor`)
    is kept where it is new.  Where Newton does not converge at all, Newton
    on the two-fold period map from the seed (a rattle across the backlash
    is often of period 2) is kept where it gives a new stable orbit: cheaper
    than the full search for the seed's attractor, which at the presets'
    default damping found only known orbits from such seeds.  ``reached`` is not changed.
    """
    from .dynamics.attractor import periodic_orbit
    from .dynamics.periodic import settled_states

    known, new = list(reached), []
    seeds = seed_states(system, rpm)
    with warnings.catch_warnings(), one_blas_thread():
        warnings.simplefilter("ignore", ConvergenceWarning)
        orbits = [r for r in known if _on_period_1(r)]
        screened = settled_states(system, rpm, [state for state, _ in seeds], SEED_SCREEN_PERIODS,
                                  orbits=[r.initial_state for r in orbits], distance=SEED_SETTLED_DISTANCE)
        for (_, name), state in zip(seeds, screened):
            if state is None or any(_state_distance(system, state, r.initial_state, rpm) < SEED_SETTLED_DISTANCE for r in orbits):
                continue
            found = steady_state(system, rpm, initial_state=state, **{"settling_periods": 0, **solver_options})
            if found.converged and not found.stable:  # an unstable orbit near this seed: what the seed settles on instead
                found = _attractor(system, found, None, solver_options, start=state)
            elif not found.converged:  # no period-1 orbit near this seed: a period-2 one (a rattle across the backlash, say)?
                found = periodic_orbit(system, rpm, period_multiple=2, initial_state=state,
                                       **_orbit_options(solver_options))
            if found.attracting and not _is_known(system, found, known):
                known.append(found)
                orbits = [r for r in known if _on_period_1(r)]
                new.append((found, name))
    return new


RECORDED_ENVELOPE_TOLERANCE = 0.02
"""Relative difference of two recorded envelopes' dynamic factors (``response_type`` "not periodic")
within which they are taken for the same attractor: a recording from another start of the same
quasi-periodic or chaotic motion differs by some thousandths. [-]"""


def _is_known(system, response, known: list) -> bool:
    """Whether ``response`` (attracting) is one of the solutions ``known`` at its speed.

    A period-1 orbit is known when a known period-1 orbit's state is within
    :data:`SAME_ORBIT_DISTANCE`; an attractor of several periods when a known
    one of the same kind has a dynamic factor within
    :data:`COEXISTENCE_TOLERANCE` (period-k) or
    :data:`RECORDED_ENVELOPE_TOLERANCE` (not periodic), relative.
    """
    rpm = response.speed_rpm
    if _on_period_1(response):
        return any(_on_period_1(r) and _state_distance(system, response.initial_state, r.initial_state, rpm) < SAME_ORBIT_DISTANCE
                   for r in known)
    tolerance = RECORDED_ENVELOPE_TOLERANCE if response.response_type == "not periodic" else COEXISTENCE_TOLERANCE
    return any(r.response_type == response.response_type
               and abs(r.dynamic_factor - response.dynamic_factor) <= tolerance * max(r.dynamic_factor, response.dynamic_factor)
               for r in known)


def _next_on_branch(system, trail: list, rpm: float, step, solver_options):
    """A seeded branch followed from ``trail[-1]`` to ``rpm``: ``(response, trail, step)``, the response None where it ends.

    A step of a run (:func:`_stepped_on`): continued, jumping where its
    branch ends (located, so that the grid does not move the jump), an
    attractor followed or carried, a loss of stability located.  The
    response is None where the gears settle on nothing bounded.
    """
    response, trail, step, _ = _stepped_on(system, trail, rpm, step, None, False, solver_options)
    return (response if response.attracting else None), trail, step


CONTINUATION_DISTANCE = 0.5
"""Largest distance between a continuation step's predicted start and the orbit it converges to, in
the convergence scales of the state (the static deflection, and that times the mesh frequency):
beyond it the step has left the branch it follows (Newton found another orbit), and it is retried
shorter.  Along a branch the secant predictor misses by 0.005-0.08 at steps of 100 rpm on the
report's system; a jump to another orbit misses by 5 to 15. [-]"""
CONTINUATION_TARGET = 0.05
"""The predictor's miss that the step size aims at: after each step the next is scaled by
``sqrt(CONTINUATION_TARGET / miss)``, within 1/2 and 2. [-]"""
MIN_CONTINUATION_STEP = 1e-3
"""Smallest continuation step, as a fraction of the speed: where a step this short still fails,
the branch ends there (a fold of the response curve), and the sweep jumps; a loss of stability is
bracketed as closely.  The end is then placed on the lattice :data:`LANDING_LATTICE`
(:func:`_lattice_edge`). [-]"""
JOIN_STEP = 1e-3
"""A period-k branch is taken to join an orbit of a shorter period (leaving its band) where a continuation
step no longer than this fraction of the speed reaches it; a longer step that lands on one is retried
shorter, since it can reach another branch's orbit (on nasa-baseline at mesh damping 0.025, a period-2
branch continued in one step from 1585 to 1430 rpm landed on the run up's orbit of 2.6, not on the
period-1 orbit of 3.3 that it joins at 1516 rpm). [-]"""
LANDING_OFFSET = 2e-3
"""How far beyond a located fold, as a fraction of the speed, the gears' landing is sought: far enough
that the branch's own ghost does not hold them. [-]"""
LANDING_LATTICE = 1.0001
"""The lattice ``LANDING_LATTICE**k`` rpm on which a branch's end (a fold) and a loss of stability are
placed (:func:`_lattice_edge`), and beyond which a landing is sought (:func:`_beyond`).  Where several
attractors coexist, which one the gears land on after a fold can change with the start's last digits:
on nasa-baseline at mesh damping 0.02, landings 0.05 % and 0.1 % beyond one fold reached different
orbits, and a fold located to 0.1 % by halving steps (as at first) moved the landing with the grid's
speeds.  On the lattice, the fold's last orbit and the landing's speed are the same whatever steps
reached them: about 4 more solves a fold. [-]"""


def _rounded(system, orbit):
    """``orbit`` with its state rounded to :data:`gearlib.dynamics.attractor.STEP_OFF_QUANTUM` of the state's scales:
    the start of a landing, which after a chaotic transient can hang on the last digits of a solved orbit."""
    from .dynamics.attractor import STEP_OFF_QUANTUM

    quantum = STEP_OFF_QUANTUM * state_scales(system, orbit.speed_rpm)
    state = orbit.initial_state.copy()
    state[:6] = np.round(state[:6] / quantum) * quantum
    return dataclasses.replace(orbit, initial_state=state)


def _beyond(speed: float, rpm: float, offset: float = LANDING_OFFSET) -> float:
    """The first speed of the lattice :data:`LANDING_LATTICE` at least ``offset`` (a fraction) beyond ``speed``,
    towards ``rpm``. [rpm]"""
    target = speed * (1.0 + math.copysign(offset, rpm - speed))
    k = math.log(target) / math.log(LANDING_LATTICE)
    return LANDING_LATTICE ** (math.ceil(k) if rpm > speed else math.floor(k))
MAX_CONTINUATION_STEPS = 400
"""Most steps one continuation between two reported speeds may take (a bound on the work). [-]"""


CONTINUATION_RELATIVE = 0.1
"""For a large orbit, the largest predictor miss a continuation step accepts, as a fraction of the orbit's
size (:func:`_amplitude`, in the same scales): a rattle across the backlash tens of static deflections
wide changes by more than :data:`CONTINUATION_DISTANCE` in any step short enough to follow it, while a
jump to another orbit misses by about the orbit's own size.  The step aims at a tenth of it. [-]"""


def _amplitude(system, response) -> float:
    """Size of ``response``'s orbit: the largest entry of its state at the start of a mesh period, in the state's convergence scales. [-]"""
    return float(np.max(np.abs(response.initial_state[:6]) / state_scales(system, response.speed_rpm)))


def _allowed_miss(system, orbit) -> float:
    """The largest predictor miss a continuation step from ``orbit`` accepts: :data:`CONTINUATION_DISTANCE`, or
    :data:`CONTINUATION_RELATIVE` of a large orbit's size (:func:`_amplitude`). [-]"""
    return max(CONTINUATION_DISTANCE, CONTINUATION_RELATIVE * _amplitude(system, orbit))


def _loses_stability_without_turning(system, orbit) -> bool:
    """Whether the unstable period-1 ``orbit``'s critical Floquet multiplier left the unit circle other than through +1
    (a period doubling or a torus, where its branch goes on), not as at a fold."""
    from .dynamics.attractor import bifurcation_type, critical_multiplier

    return bifurcation_type(critical_multiplier(system, orbit)) != "fold"


def _secant(trail: list, rpm: float) -> np.ndarray:
    """The orbit's state at ``rpm`` extrapolated linearly in speed from the branch's last two (the last alone after one)."""
    last = trail[-1]
    if len(trail) < 2 or trail[-2].speed_rpm == last.speed_rpm:
        return last.initial_state
    before = trail[-2]
    ratio = (rpm - last.speed_rpm) / (last.speed_rpm - before.speed_rpm)
    if not 0.0 < ratio <= 4.0:
        return last.initial_state
    return last.initial_state + ratio * (last.initial_state - before.initial_state)


def _continued(system, trail: list, rpm: float, step, solver_options):
    """The branch followed from ``trail[-1]`` to ``rpm`` in steps of its own size: ``(response, trail, step)``.

    The steps are not the sweep's: each is sized from how well the last was
    predicted (:data:`CONTINUATION_TARGET`), so a coarse grid follows a
    branch as a fine one does.  A step is accepted where Newton, started on
    the secant prediction from the branch's last two orbits, converges to an
    orbit within :data:`CONTINUATION_DISTANCE` of it (or, for a large orbit,
    :data:`CONTINUATION_RELATIVE` of its size); otherwise it is halved.  The orbit may be unstable: a branch that loses its stability
    without turning (a period doubling, a torus) goes on, and the caller
    looks for what the gears do there (:func:`_attractor`).  Where even :data:`MIN_CONTINUATION_STEP` fails the branch has
    ended (a fold): the response is None, ``trail[-1]`` the last orbit on it.
    ``step`` is the step size to try first [rpm], None for the whole way.
    A stable period-k orbit (``trail[-1]``) is continued on its k-fold
    period map the same way; where that lands on a stable orbit of a
    shorter period, the branch has left its band, and that orbit is
    followed on from there to ``rpm`` (every response returned is at ``rpm``).
    """
    last = trail[-1]
    total = rpm - last.speed_rpm
    if total == 0.0:
        return last, trail, step
    direction = math.copysign(1.0, total)
    size = abs(total) if step is None else min(abs(total), step)
    multiple = last.period_multiple if last.periodic else 1  # a stable period-k orbit is followed on its k-fold period map
    for _ in range(MAX_CONTINUATION_STEPS):
        here = trail[-1].speed_rpm
        remaining = abs(rpm - here)
        size = min(size, remaining)
        if remaining - size < 0.25 * size:  # no sliver of a step at the end
            size = remaining
        speed = rpm if size == remaining else here + direction * size
        response, miss, joined = _continuation_step(system, trail, speed, multiple, solver_options)
        if joined:  # a stable orbit of a shorter period
            if miss < math.inf and size <= JOIN_STEP * here:  # the period-k branch has left its band, joining that orbit
                if speed == rpm:
                    return response, [response], None
                return _continued(system, [response], rpm, None, solver_options)  # followed on from where it was joined
            miss = math.inf  # where it joins is located by shorter steps: a long one can reach another orbit
        if miss < math.inf:  # on the branch (one that loses its stability without turning is followed on)
            trail = _extended(trail, response)
            target = CONTINUATION_TARGET * _allowed_miss(system, trail[-2]) / CONTINUATION_DISTANCE  # a tenth of the allowed miss
            size *= min(2.0, max(0.5, math.sqrt(target / max(miss, 1e-12))))
            if speed == rpm:
                return response, trail, size
            continue
        size *= 0.5
        if size < MIN_CONTINUATION_STEP * here:  # the branch ends (a fold): its last orbit on the lattice
            def on_branch(previous, at):
                found, found_miss, found_joined = _continuation_step(system, [previous], at, multiple, solver_options)
                return found_miss < math.inf and not found_joined, found
            good, _ = _lattice_edge(trail[-1], speed, on_branch)
            return None, ([good] if good is not None else trail), None
    return None, trail, None


def _continuation_step(system, trail: list, speed: float, multiple: int, solver_options):
    """One step of :func:`_continued` from ``trail[-1]`` to ``speed``: ``(response, miss, joined)``.

    Newton on the secant prediction (on the ``multiple``-fold period map);
    ``miss`` is the distance from the prediction to the orbit found, inf
    where the step is not on the branch (not converged, beyond
    :func:`_allowed_miss`, or unstable by a multiplier through +1: past a
    fold); ``joined`` where a period-k solve found a stable orbit of a
    shorter period (``miss`` then only says how far it is).
    """
    start = _secant(trail, speed)
    if multiple == 1:
        response = steady_state(system, speed, initial_state=start, **solver_options)
    else:
        from .dynamics.attractor import periodic_orbit

        response = periodic_orbit(system, speed, period_multiple=multiple, initial_state=start, **_orbit_options(solver_options))
    miss = _state_distance(system, response.initial_state, start, speed) if response.converged else math.inf
    if miss > _allowed_miss(system, trail[-1]):
        miss = math.inf
    joined = multiple > 1 and response.periodic and response.period_multiple != multiple
    if not joined and miss < math.inf and not (response.stable or (multiple == 1 and _loses_stability_without_turning(system, response))):
        miss = math.inf  # unstable by a multiplier through +1: past a fold, on the branch between (not followed)
    return response, miss, joined


def _orbit_options(solver_options: dict) -> dict:
    """The options of :func:`gearlib.dynamics.steady_state` that :func:`gearlib.dynamics.attractor.periodic_orbit` takes too."""
    return {name: solver_options[name] for name in ("substeps", "tolerance") if name in solver_options}


def _lattice_edge(good, bad_speed: float, probe):
    """Where a property ends between ``good`` (a response where it holds) and ``bad_speed`` (where it does
    not), on the lattice :data:`LANDING_LATTICE`: ``(last response where it holds, first where it does not)``.

    ``probe(previous, speed)`` gives ``(holds, response)`` at ``speed`` from the response ``previous``.  The
    lattice speeds from ``good`` up to ``bad_speed`` are bisected (one probe each halving), and where none of
    them holds, the lattice speed at or behind ``good`` is probed (None, None where it does not hold there
    either).  So the edge found does not depend on the steps that bracketed it, only on the branch.  The
    second entry is None where the first lattice speed past the edge was not probed (it lies at or beyond
    ``bad_speed``).
    """
    log_ratio = math.log(LANDING_LATTICE)
    here, forward = good.speed_rpm, bad_speed > good.speed_rpm
    k_here, k_bad = math.log(here) / log_ratio, math.log(bad_speed) / log_ratio
    good_k = math.floor(k_here) if forward else math.ceil(k_here)  # at or behind good: probed only where it is needed
    bad_k = math.ceil(k_bad) if forward else math.floor(k_bad)
    on_lattice, bad = False, None
    for _ in range(64):  # bisection over lattice indices: a bounded loop
        if abs(bad_k - good_k) <= 1:
            break
        middle = (good_k + bad_k) // 2
        if middle == good_k:  # (floor division towards good_k's side)
            middle += 1 if forward else -1
        holds, found = probe(good, LANDING_LATTICE ** middle)
        if holds:
            good_k, good, on_lattice = middle, found, True
        else:
            bad_k, bad = middle, found
    if not on_lattice:  # every lattice speed ahead of good failed: the one at or behind it
        holds, anchor = probe(good, LANDING_LATTICE ** good_k)
        if not holds:
            return None, None
        good = anchor
    return good, bad


def _extended(trail: list, response) -> list:
    """The continuation's trail after an accepted step to ``response``: the last two orbits, and, while the
    branch is unstable, where it lost its stability (:func:`_loss_in`), for the caller to locate."""
    lost = _loss_in(trail) if not response.stable and not trail[-1].stable else []
    return [*lost, *([trail[-1]] if not lost or trail[-1] is not lost[-1] else []), response]


def _loss_in(trail: list) -> list:
    """``[last stable orbit, first unstable one]`` where the continuation's ``trail`` holds where its branch lost its
    stability without turning (:func:`_extended`), else ``[]``."""
    if len(trail) >= 2 and _on_period_1(trail[0]) and trail[1].converged and not trail[1].stable:
        return trail[:2]
    return []


SEED_SPACING = 1.2
"""Ratio of neighbouring seed speeds: a sweep starts the period map from :func:`seed_states` at the
speeds ``SEED_SPACING**k`` rpm (every 20 % of speed, :func:`seed_speeds`), looking for branches
its two continuations do not reach. [-]"""
SEED_AMPLITUDES = (6.0, 12.0, 24.0)
"""Amplitudes of the seeded mesh oscillations, in static deflections (dynamic factors of about 7 to 25):
a branch's orbits are reached from a start of about their own amplitude. [-]"""
SEED_FLIGHT_AMPLITUDE = 6.0
"""Amplitude of the free-flight and back-side seeds, in static deflections. [-]"""
SEED_SCREEN_PERIODS = 8
"""Mesh periods a seeded start is advanced before it is compared with the orbits known at its speed:
a start within :data:`SEED_SETTLED_DISTANCE` of one of them by then is on its way there. [-]"""
SEED_SETTLED_DISTANCE = 0.2
"""See :data:`SEED_SCREEN_PERIODS`; in the state's convergence scales. [-]"""
SAME_ORBIT_DISTANCE = 1e-3
"""Two periodic orbits at one speed whose states at the start of a mesh period are closer than this
(in the state's convergence scales) are the same orbit: the solver finds an orbit to about 1e-8. [-]"""


def seed_states(system: GearSystem, speed_rpm: float) -> list:
    """The starts from which a sweep looks for more periodic solutions at one speed: ``[(state, name), ...]``.

    Large oscillations of the mesh mode about the static state, of
    :data:`SEED_AMPLITUDES` static deflections: fully loaded (``x`` at its
    largest, at rest), which swings into free flight half a mesh-mode
    period later; in free flight (the teeth apart by
    :data:`SEED_FLIGHT_AMPLITUDE` less one static deflection, at rest); and
    the back flanks pressed that far beyond the backlash (back-side
    contact).  The
    shaft twists start at their static values, so that mainly the mesh mode
    moves.  (Seeds moving at the static deflection, opening or closing,
    found no branch that these miss on the presets at mesh damping ratios
    0.02, 0.05 and 0.1.)
    """
    static = static_state(system)
    x_static = static[X]
    states = []
    for amplitude in SEED_AMPLITUDES:
        z = static.copy()
        z[X] = x_static * (1.0 + amplitude)
        states.append((z, f"loaded, {amplitude:g} static deflections"))
    z = static.copy()
    z[X] = x_static * (1.0 - SEED_FLIGHT_AMPLITUDE)
    states.append((z, f"free flight, {SEED_FLIGHT_AMPLITUDE:g} static deflections"))
    z = static.copy()
    z[X] = -system.backlash - SEED_FLIGHT_AMPLITUDE * x_static
    states.append((z, "back-side contact"))
    return states


SEARCH_DOMAIN = (0.05, 2.5)
"""Speeds where a sweep looks for further branches, as multiples of the mesh mode's critical speed
(the highest): its superharmonic resonances (down to about 1/8 of it, bent down by separation to
about half their speed) up to past its principal parametric resonance (twice it); within
:data:`SEARCH_REACH` of the sweep's range, and always the range itself. [-]"""
SEARCH_REACH = 2.5
"""How far beyond a sweep's range, as a factor on its ends, the seeded search looks for branches that
reach into it. [-]"""


def seed_speeds(system: GearSystem, speed_min: float, speed_max: float) -> np.ndarray:
    """The speeds at which a sweep over ``speed_min``-``speed_max`` starts :func:`seed_states`. [rpm]

    The lattice ``SEED_SPACING**k`` rpm over the search domain
    (:data:`SEARCH_DOMAIN`, :data:`SEARCH_REACH`), fixed in absolute speed
    and not on the sweep's grid: a coarse grid and a fine one, and a range
    and a part of it, start the same seeds where they overlap.
    """
    critical = float(np.max(system.modal().critical_speeds))
    low = min(speed_min, max(SEARCH_DOMAIN[0] * critical, speed_min / SEARCH_REACH))
    high = max(speed_max, min(SEARCH_DOMAIN[1] * critical, speed_max * SEARCH_REACH))
    first, last = math.ceil(math.log(low) / math.log(SEED_SPACING)), math.floor(math.log(high) / math.log(SEED_SPACING))
    return SEED_SPACING ** np.arange(first, last + 1, dtype=float)


def _state_distance(system, a: np.ndarray, b: np.ndarray, rpm: float) -> float:
    return float(np.max(np.abs(a[:6] - b[:6]) / state_scales(system, rpm)))


def _reversible(responses: list, continued, order) -> np.ndarray:
    """Where a run (``responses`` by speed index, solved in ``order``) reached a speed by continuing stable period-1
    orbits all the way from its first speed: one smooth piece of branch, which a run the other way follows too.
    (Past a jump it need not: the branch landed on goes on beyond the landing, where the run never was; and through
    an attractor's band a period-k branch that a run up joins from below can end in a period doubling run down.)"""
    reversible = np.zeros(len(responses), dtype=bool)
    reversible[order[0]] = True  # nothing before the first speed
    for previous, i in zip(order[:-1], order[1:]):
        reversible[i] = (reversible[previous] and bool(continued[i]) and _on_period_1(responses[i])
                         and _on_period_1(responses[previous]))
    return reversible


def _covering(up, down, up_continued: bool, down_continued: bool) -> dict:
    """The runs' attracting responses at one speed that go on over the speeds above it and below it: ``{+1: [...], -1: [...]}``.

    A run goes on from a speed in its own direction; and towards the speeds it came from where it reached
    this one by continuing period-1 orbits from its first speed (:func:`_reversible`: one smooth piece of
    branch).  A seeded branch that joins one of these, followed the same way, is followed on by it.
    """
    covering = {+1: [], -1: []}
    for response, direction, continued in ((up, +1, up_continued), (down, -1, down_continued)):
        if response.attracting:
            covering[direction].append(response)
            if continued:
                covering[-direction].append(response)
    return covering


def _seeded_branches(system, speeds, runs: list, solver_options, lattice_linear=None) -> list:
    """Branches that the two continuations of a sweep do not reach, found from seeded starts.

    ``runs[i]`` holds the attracting responses of the two runs (up and
    down) at ``speeds[i]`` that go on above and below it (:func:`_covering`).  At each
    seed speed (:func:`seed_speeds`) each of :func:`seed_states` is advanced
    :data:`SEED_SCREEN_PERIODS` periods; one that is not then settling onto
    the orbit reached from the static state there, or onto one found from
    another seed, is solved (Newton on the period map), and each distinct
    stable orbit is followed both ways over the sweep's speeds
    (:func:`_next_on_branch`: as a run goes, through its folds and
    attractors) until it joins a branch already known (:func:`_is_known`):
    a run's that goes on the same way from there, or a seeded one that goes
    on from there (one that was cut short there is taken over), or the
    gears settle on nothing bounded.
    ``lattice_linear``: the batched linear solve at the seed speeds, where
    the sweep has done it with its own.  Returns one ``{index: response}``
    per new branch.
    """
    ascending = np.argsort(speeds, kind="stable")
    branches = []
    lattice = seed_speeds(system, float(speeds.min()), float(speeds.max()))
    batched = solver_options.get("method", "shooting") == "shooting"
    if lattice_linear is not None:  # solved with the sweep's own speeds
        linear = lattice_linear
    elif batched:
        linear = linear_steady_states(system, lattice, substeps=solver_options.get("substeps"))
    else:
        linear = [None] * lattice.size
    for rpm, from_static in zip(lattice, linear):
        rpm = float(rpm)
        if from_static is None:
            from_static = _solved(system, rpm, None, batched, solver_options)
        reached = [from_static] if from_static.periodic else []
        for found, _name in _seeded_solutions(system, rpm, reached, solver_options):
            branch = {}
            above = ascending[speeds[ascending] >= rpm]
            below = ascending[speeds[ascending] < rpm][::-1]
            for indices, direction in ((above, +1), (below, -1)):
                trail, step = [found], None
                for position, j in enumerate(indices):
                    j = int(j)
                    response, trail, step = _next_on_branch(system, trail, float(speeds[j]), step, solver_options)
                    if response is None:
                        break  # the branch ends (a fold)
                    if _is_known(system, response, runs[j][direction]):
                        break  # it joins a run's branch, which follows it from here on
                    joined = [other for other in branches if j in other and _is_known(system, response, [other[j]])]
                    if joined:  # it joins a seeded branch: that one follows it on, unless it was cut short here
                        following = int(indices[position + 1]) if position + 1 < len(indices) else None
                        if following is None or any(following in other for other in joined):
                            break
                        continue
                    branch[j] = response
            if branch:
                branches.append(branch)
    return branches


def _attractor(system, orbit, before, solver_options, start=None):
    """What the gears settle on where ``orbit``, the period-1 orbit found at its speed, is not stable.

    :func:`gearlib.dynamics.attractor_response`, started on the unstable
    orbit where ``orbit`` converged (it moves off it along its critical
    Floquet vector: the gears, arriving from the speed before, are near it),
    otherwise from the motion at the speed before (``before``, a response of
    the same branch); from ``start`` where one is given (a seeded start).
    Where the search stops at its work cap before the motion settles (a
    nearly undamped mesh), the orbit, ``response_type`` ``"not settled"``.
    """
    from .dynamics.attractor import AttractorWorkCapError, attractor_response

    if start is None:
        start = orbit.initial_state if before is None or orbit.converged else before.initial_state
    options = {name: value for name, value in solver_options.items() if name != "settling_periods"}
    try:
        return attractor_response(system, orbit.speed_rpm, initial_state=start, orbit=orbit, **options)
    except AttractorWorkCapError as exc:  # a motion that does not settle (a nearly undamped mesh): no attractor, said so
        return dataclasses.replace(orbit, response_type=NOT_SETTLED, period_multiple=max(exc.periods, 1))


def _attractor_followed(system, trail: list, rpm: float, step, solver_options, attractors=True):
    """The branch at ``rpm`` where the gears were on the attractor ``trail[-1]`` before: ``(response, trail, step, jumped)``.

    A period-k orbit is continued on its k-fold period map (:func:`_continued`,
    by :func:`gearlib.dynamics.attractor.periodic_orbit` in steps of its own
    size), the branch's trail and step size kept; that solve lands on a stable
    orbit of a shorter period where the branch leaves the band (a period-1
    orbit is a fixed point of the k-fold map too), which is followed on.
    Where the period-k branch ends (a fold, or its own period doubling,
    located to :data:`MIN_CONTINUATION_STEP` of the speed) the gears move on
    from there: what they settle on just beyond it (:func:`_settled_on`) is
    followed on to ``rpm``, as a run follows a landing after a fold
    (:func:`_followed`), so that the speeds asked for do not move the jump.
    A recorded attractor is carried on through the speed lattice
    (:func:`_carried`); the trail returned then ends with the attractor at
    the last lattice speed before ``rpm``, from which the next speed goes on.
    Without ``attractors`` (a quick first picture, from an unstable
    period-1 orbit) the period-1 orbit at ``rpm`` is solved, stable or not.
    After a motion that did not settle (``response_type`` "not settled", a
    nearly undamped mesh) no new search is made: the motion is "not
    settled" here too unless Newton finds a stable orbit from its state
    (each search to the work cap took a quarter of a second).
    """
    jumped = False
    for _ in range(MAX_JUMPS):
        last = trail[-1]
        if last.response_type == "not periodic":
            response, chain = _carried(system, last, rpm, solver_options)
            return response, [chain], None, jumped
        if _on_period_1(last):  # landed on a stable period-1 orbit: a run's continuation from there
            response, trail, step, again = _followed(system, trail, rpm, step, None, False, solver_options)
            return response, trail, step, jumped or again
        if not (last.periodic and last.period_multiple > 1):
            break
        followed, trail, step = _continued(system, trail, rpm, step, solver_options)
        if followed is not None:
            return followed, trail, step, jumped
        jumped = True  # the period-k branch ends at trail[-1]
        last = trail[-1]
        beyond = _beyond(last.speed_rpm, rpm)
        if (beyond - rpm) * (rpm - last.speed_rpm) >= 0.0:  # it ends within the last sliver before rpm
            break
        landing = _settled_on(system, _rounded(system, last), beyond, solver_options)
        if not landing.attracting:
            break
        trail, step = [landing], None
    if not attractors:  # a quick first picture: the period-1 orbit from the unstable one, no attractor searched
        response = steady_state(system, rpm, initial_state=trail[-1].initial_state, **solver_options)
        return response, [response], None, False
    if trail[-1].response_type == NOT_SETTLED:  # no search settled at the speed before: none is made again unless Newton
        response = steady_state(system, rpm, initial_state=trail[-1].initial_state, **solver_options)  # finds a stable orbit
        if not response.periodic:
            response = dataclasses.replace(response, response_type=NOT_SETTLED, period_multiple=trail[-1].period_multiple)
        return response, [response], None, True
    response = _settled_on(system, trail[-1], rpm, solver_options)
    return response, [_chain_of(response) or response], None, True


CARRY_SPACING = 1.01
"""Ratio of the speeds through which a recorded attractor (no periodic orbit stable) is carried from one
reported speed to the next: ``CARRY_SPACING**k`` rpm, fixed in absolute speed, so that the motion a run
arrives with at a speed does not depend on the grid. [-]"""


def _carried(system, last, rpm: float, solver_options):
    """A recorded attractor ``last`` carried to ``rpm`` through the lattice ``CARRY_SPACING**k``: ``(response, chain)``.

    At each lattice speed between the two the motion goes on from the one before (:func:`_carried_on`:
    onto the stable period-1 orbit near its state, or :data:`CARRY_PERIODS` mesh periods further along);
    at ``rpm`` the gears settle from there (:func:`_settled_on`).  ``chain`` is the motion at the last
    lattice speed, ``response`` the one at ``rpm`` reached from it.
    """
    low, high = sorted((last.speed_rpm, rpm))
    first, end = math.floor(math.log(low) / math.log(CARRY_SPACING)) + 1, math.ceil(math.log(high) / math.log(CARRY_SPACING)) - 1
    lattice = CARRY_SPACING ** np.arange(first, end + 1, dtype=float)
    lattice = lattice[(lattice > low) & (lattice < high)]
    if rpm < last.speed_rpm:
        lattice = lattice[::-1]
    chain = last
    for speed in lattice:
        chain = _carried_on(system, chain, float(speed), solver_options)
    return _settled_on(system, chain, rpm, solver_options), chain


CARRY_PERIODS = 50
"""Mesh periods a carried motion is advanced at each lattice speed (:func:`_carried_on`): a run through a band
of non-periodic motion at 1 % of speed in 50 mesh periods.  (A full attractor search at every lattice speed
cost seconds a reported speed at light damping.) [-]"""


def _carried_on(system, before, speed: float, solver_options):
    """The motion ``before`` (a recorded attractor, or the motion carried so far) carried on to the lattice speed ``speed``.

    The stable period-1 orbit from its state where Newton finds one; otherwise the state advanced
    :data:`CARRY_PERIODS` mesh periods at ``speed``: a light record of the motion (``response_type``
    "not periodic", its state at ``speed``; its other fields are ``before``'s), from which the next
    speed goes on.  Where that advance would pass the work cap (a very low speed), the full search
    (:func:`_settled_on`).
    """
    from .dynamics.periodic import settled_states
    from .dynamics.response import NOT_PERIODIC

    response = steady_state(system, speed, initial_state=before.initial_state, **solver_options)
    if response.periodic:
        return response
    try:
        (state,) = settled_states(system, speed, [before.initial_state], CARRY_PERIODS)
    except WorkCapError:
        return _settled_on(system, before, speed, solver_options)
    return dataclasses.replace(before, speed_rpm=speed, initial_state=state, response_type=NOT_PERIODIC, converged=False, stable=False)


def _settled_on(system, before, rpm: float, solver_options):
    """What the gears settle on at ``rpm`` from the motion ``before`` (at a nearby speed)."""
    response = steady_state(system, rpm, initial_state=before.initial_state, **solver_options)
    return response if response.periodic else _attractor(system, response, before, solver_options)


def _entered(system, unstable, before, solver_options, first=None):
    """Where the run loses its stable period-1 orbit: the attractor at ``unstable``'s speed, ``(response, chain)``.

    Where ``before`` is the stable period-1 orbit at the speed before and ``unstable`` a converged unstable
    one, the speed of the loss of stability is located between them (to :data:`MIN_CONTINUATION_STEP` of
    the speed, by halving; between ``before`` and ``first``, the first unstable orbit of a continuation
    that went on past the loss, where given), the attractor is found there, from the unstable orbit, and
    followed on to ``unstable``'s speed (:func:`_attractor_followed`), so that where the run enters the
    attractor does not depend on the grid.  ``chain`` is the motion a recorded attractor is carried on
    from (None otherwise).
    """
    rpm = unstable.speed_rpm
    if before is None or not _on_period_1(before) or not unstable.converged:
        response = _attractor(system, unstable, before, solver_options)
        return response, _chain_of(response)
    stable, lost = before, first if first is not None else unstable
    for _ in range(40):  # halving: a bounded loop
        if abs(lost.speed_rpm - stable.speed_rpm) <= MIN_CONTINUATION_STEP * lost.speed_rpm:
            break
        middle = 0.5 * (stable.speed_rpm + lost.speed_rpm)
        ratio = (middle - stable.speed_rpm) / (lost.speed_rpm - stable.speed_rpm)
        start = stable.initial_state + ratio * (lost.initial_state - stable.initial_state)
        found = steady_state(system, middle, initial_state=start, **solver_options)
        if not found.converged or _state_distance(system, found.initial_state, start, middle) > _allowed_miss(system, stable):
            break  # not the same branch between them: keep what is located
        if found.stable:
            stable = found
        else:
            lost = found
    def stays_stable(previous, at):
        found = steady_state(system, at, initial_state=previous.initial_state, **solver_options)
        on = found.converged and _state_distance(system, found.initial_state, previous.initial_state, at) <= _allowed_miss(system, previous)
        return on and found.stable, (found if on else None)

    edge, past = _lattice_edge(stable, lost.speed_rpm, stays_stable)  # the loss placed on the lattice (LANDING_LATTICE)
    if edge is not None and past is not None and past.converged and not past.stable:
        stable, lost = edge, past
    at = _beyond(lost.speed_rpm, rpm, 0.0)  # else the attractor is sought at the lattice speed past it
    if past is None and (at - lost.speed_rpm) * (rpm - at) > 0.0:
        moved = steady_state(system, at, initial_state=lost.initial_state, **solver_options)
        if moved.converged and not moved.stable and _state_distance(system, moved.initial_state, lost.initial_state, at) <= _allowed_miss(system, lost):
            lost = moved
    attractor = _attractor(system, lost, stable, solver_options)
    if lost.speed_rpm == rpm:
        return attractor, _chain_of(attractor)
    if attractor.attracting:  # followed on to rpm as a run follows an attractor
        response, trail, _, _ = _attractor_followed(system, [attractor], rpm, None, solver_options)
        if response.periodic or response.response_type != "period-1":
            carried = trail[-1] is not response and trail[-1].response_type == "not periodic"
            return response, (trail[-1] if carried else _chain_of(response))
    response = _attractor(system, unstable, before, solver_options)
    return response, _chain_of(response)


def _chain_of(response):
    """``response`` where it is a recorded attractor (a run carries it on from there, :func:`_carried`), else None."""
    return response if response.response_type == "not periodic" else None


def _on_period_1(response) -> bool:
    """Whether ``response`` is a stable period-1 orbit (not an attractor of several periods, nor none)."""
    return response.periodic and response.response_type == "period-1"


MAX_JUMPS = 8
"""Most jumps a branch may make between two reported speeds (a bound on the work). [-]"""


def _followed(system, trail: list, rpm: float, step, linear, linear_tried, solver_options, attractors=True):
    """What the gears do at ``rpm``, followed from ``trail[-1]``: ``(response, trail, step, jumped)``.

    The branch is continued (:func:`_continued`); where it ends (a fold)
    the gears jump there, just beyond the fold, not at the next reported
    speed: the landing (:func:`_jumped`) is continued on to ``rpm``, so that
    the speeds asked for do not move the jump; with ``attractors``, where
    no period-1 orbit is stable there, the attractor the gears land on is
    followed on (:func:`_attractor_followed`).  ``linear`` and
    ``linear_tried`` as :func:`_branch`'s, at ``rpm``.
    """
    jumped = False
    for _ in range(MAX_JUMPS):
        response, trail, step = _continued(system, trail, rpm, step, solver_options)
        if response is not None:
            return response, trail, step, jumped
        jumped = True
        last = trail[-1]
        beyond = _beyond(last.speed_rpm, rpm)
        if (beyond - rpm) * (rpm - last.speed_rpm) >= 0.0:  # the fold lies within the last sliver before rpm
            break
        landing = _jumped(system, _rounded(system, last), beyond, None, False, solver_options)
        if not landing.periodic and attractors:  # no stable period-1 orbit just beyond the fold: the attractor there
            landing = _attractor(system, landing, last, solver_options)
            if landing.attracting and not _on_period_1(landing):
                response, trail, step, _ = _attractor_followed(system, [landing], rpm, None, solver_options)
                return response, trail, step, True
        if not landing.periodic:  # no stable motion just beyond the fold: what is found at rpm itself
            break
        trail, step = [landing], None
    response = _jumped(system, trail[-1], rpm, linear, linear_tried, solver_options)
    return response, [response], None, True


def _jumped(system, last, rpm, linear, linear_tried, solver_options):
    """Where the gears go at ``rpm`` when the branch of ``last`` has ended before it (a jump).

    The last orbit's state, settled for :data:`RETRY_SETTLING_PERIODS` mesh
    periods at the new speed and then Newton: the motion the gears take when
    the orbit they were on disappears.  Where that finds no periodic
    solution, the solution from the static state (the batched linear solve's
    where it holds).
    """
    options = {"settling_periods": RETRY_SETTLING_PERIODS, **solver_options}
    settled = steady_state(system, rpm, initial_state=last.initial_state, **options)
    if settled.periodic:
        return settled
    fresh = linear if linear is not None else _solved(system, rpm, None, linear_tried, solver_options)
    return fresh if fresh.periodic or not settled.converged else settled


def _solved(system, rpm, start, linear_tried, solver_options):
    """:func:`gearlib.dynamics.steady_state` at ``rpm`` from ``start`` (None: the static state); from the static
    state without its linear solve when ``linear_tried`` (the batched linear solve has found it does not hold)."""
    if start is None and linear_tried:
        return substep_steady_state(system, rpm, **solver_options)
    return steady_state(system, rpm, initial_state=start, **solver_options)


def _sweep_result(responses, label, direction, complete=True) -> SweepResult:
    """A one-direction :class:`SweepResult` from its responses, in the order given."""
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
        direction=direction,
        initial_state=np.array([r.initial_state for r in responses]),
        back_side_contact=np.array([bool(r.back_side_contact) for r in responses]),
        response_type=np.array([r.response_type for r in responses], dtype="<U16"),
    )


def _takes_down(up: SweepResult, down: SweepResult) -> np.ndarray:
    """Where the envelope takes the downward branch's row: the larger dynamic factor among the periodic branches."""
    periodic_up, periodic_down = up.attracting, down.attracting
    return np.where(periodic_up == periodic_down, down.dynamic_factor > up.dynamic_factor, periodic_down)


def _envelope(up: SweepResult, down: SweepResult, label: str, others=()) -> SweepResult:
    """The two-way result: at each speed the row of the periodic branch with the larger dynamic factor.

    Where neither branch is attracting (:attr:`SweepResult.attracting`) both compete;
    the ``stable`` and ``converged`` flags then say so.  ``others`` are
    ``(indices, SweepResult)`` of seeded branches on some of the speeds;
    where one of them is periodic and above the row so far, it is taken.
    """
    result = _two_way(up, down, label)
    if not others:
        return result
    rows = {name: getattr(result, name).copy() for name in ENVELOPE_FIELDS if getattr(result, name) is not None}
    branch = np.array(result.branch, dtype=object)
    for indices, other in others:
        for k, i in enumerate(indices):
            if not other.attracting[k]:
                continue
            here = _attracting(rows["converged"][i], rows["stable"][i], rows["response_type"][i] if "response_type" in rows else None)
            if here and rows["dynamic_factor"][i] >= other.dynamic_factor[k]:
                continue
            for name, values in rows.items():
                values[i] = getattr(other, name)[k]
            branch[i] = "seeded"
    return dataclasses.replace(result, **rows, others=tuple(other for _, other in others), envelope_branch=branch.astype(str))


def _attracting(converged, stable, response_type=None):
    """:attr:`SweepResult.attracting` of these outcomes (arrays, or one speed's values)."""
    periodic = np.logical_and(converged, stable)
    return periodic if response_type is None else periodic | (np.asarray(response_type) == "not periodic")


def _two_way(up: SweepResult, down: SweepResult, label: str) -> SweepResult:
    """:func:`_envelope` of the two continuations alone."""
    take_down = _takes_down(up, down)

    def pick(a, b):
        if a is None or b is None:
            return None
        mask = take_down.reshape((-1,) + (1,) * (np.ndim(a) - 1))
        return np.where(mask, b, a)
    return dataclasses.replace(up, **{name: pick(getattr(up, name), getattr(down, name)) for name in ENVELOPE_FIELDS},
                               label=label, direction="both", up=up, down=down)


ENVELOPE_FIELDS = ("dynamic_factor", "dynamic_load", "tooth_load", "separation", "converged", "stable", "initial_state", "back_side_contact",
                   "response_type")
"""The :class:`SweepResult` arrays an envelope takes, speed by speed, from the branch it picks."""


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
