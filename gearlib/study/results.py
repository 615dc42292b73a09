"""The result of a speed sweep (report §III.3): :class:`SweepResult`, its peaks, bands and jumps.

The responses of one run over the speeds make a one-direction
:class:`SweepResult` (:func:`one_way_result`); a two-way sweep's result is
the envelope of its branches (:func:`two_way_result`): at each speed the
row of the attracting branch with the larger dynamic factor.  The
resonance peaks (:class:`Peak`, :func:`find_resonance_peaks`), the bands
where solutions coexist (:data:`COEXISTENCE_TOLERANCE`) and the jumps
(:class:`Jump`) are read from the result.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from .._lazy import LazyModule

pd = LazyModule("pandas")  # tables only: pandas is imported where one is made

__all__ = [
    "Peak",
    "NamedPeak",
    "name_peaks",
    "figure_peaks",
    "Jump",
    "COEXISTENCE_TOLERANCE",
    "SweepResult",
    "prominent_maxima",
    "peak_prominence",
    "find_resonance_peaks",
    "one_way_result",
    "two_way_result",
    "ENVELOPE_FIELDS",
]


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
    def mesh_force_factor(self) -> np.ndarray:
        """:attr:`dynamic_factor`, the report's definition (§III.3.1): at each speed the largest total
        mesh force over the contact positions over the static load. [-]"""
        return self.dynamic_factor

    @property
    def tooth_load_factor(self) -> np.ndarray | None:
        """At each speed the largest load on one tooth pair over its engagement A to D
        (:attr:`tooth_load`) over the static load; None without a tooth path.  At most
        :attr:`mesh_force_factor` (two pairs share the mesh force in double contact). [-]"""
        return None if self.tooth_load is None else self.tooth_load.max(axis=1) / self.static_load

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
                if peak_prominence(x, peak) >= prominence:
                    kept.append(peak)
                i = ahead
        i += 1
    return np.array(kept, dtype=int)


def peak_prominence(values, peak: int) -> float:
    """The prominence of the maximum ``values[peak]`` (as :func:`prominent_maxima` measures it).

    Its height above the higher of the two lowest points between it and the
    nearest higher sample on each side (or the end of the array).

    Parameters
    ----------
    values : array_like, shape (n,)
        The samples; ``-inf`` is allowed. [any]
    peak : int
        Index of a local maximum.

    Returns
    -------
    float
        The prominence. [same as values]
    """
    x = np.asarray(values, dtype=float)
    higher_left = np.flatnonzero(x[:peak] > x[peak])
    higher_right = np.flatnonzero(x[peak + 1:] > x[peak])
    left = x[(higher_left[-1] + 1 if higher_left.size else 0):peak + 1].min()
    right = x[peak:(peak + 1 + higher_right[0] if higher_right.size else x.size)].min()
    return float(x[peak] - max(left, right))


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


BRANCH_WORDS = {"up": "swept up only (the lower branch)", "down": "swept down only (the upper branch)",
                "both": "one solution (swept up and down alike)", "seeded": "a branch found from a seeded start"}
"""How :func:`name_peaks` names each value of :attr:`SweepResult.branch`."""


@dataclass(frozen=True)
class NamedPeak:
    """A resonance peak named from the data (:func:`name_peaks`).

    Attributes
    ----------
    speed_rpm, dynamic_factor : float
        The peak (:class:`Peak`). [rpm], [-]
    branch : str
        :attr:`SweepResult.branch` there: "up", "down", "both" or "seeded".
    response_type : str or None
        What kind of motion it is (:attr:`SweepResult.response_type`).
    critical_ratios : tuple of float
        The speed over each critical speed, lowest mode first. [-]
    mode : int or None
        The mode (1 = lowest) whose natural frequency a harmonic of the mesh frequency
        meets most nearly; None where the speed is above 1.5 times every critical speed. [-]
    harmonic : int or None
        ``n`` of ``f_mesh = f_mode / n`` (``f_mesh = speed x teeth / 60``): the mesh
        stiffness's ``n``-th harmonic excites that mode. [-]
    mismatch : float
        ``n x speed / critical speed - 1`` for that mode: how far the peak lies from the
        harmonic's speed (negative: below it). [-]
    band : tuple of float or None
        The band of speeds where two solutions coexist that holds the peak. [rpm]
    name : str
        All of it in words.
    label : str
        A short form for a figure's annotation (two lines).
    """

    speed_rpm: float
    dynamic_factor: float
    branch: str
    response_type: str | None
    critical_ratios: tuple
    mode: int | None
    harmonic: int | None
    mismatch: float
    band: tuple | None
    name: str
    label: str = ""


def name_peaks(sweep: SweepResult, critical_speeds, peaks=None) -> list[NamedPeak]:
    """Name each resonance peak of a sweep by what it is: the mode, the harmonic of the mesh frequency, the branch.

    A pinion speed ``n`` [rpm] gives the mesh frequency ``f_mesh = n z_1 / 60``;
    a critical speed is the speed whose mesh frequency equals a natural
    frequency (:mod:`gearlib.modal`), so ``f_mode / f_mesh`` is the critical
    speed over the speed.  The nearest integer ``n >= 1`` to it is the harmonic
    of the mesh stiffness that meets the mode there (the report's "principal
    parametric resonance" at about half the natural frequency is ``n = 2``);
    the mode chosen is the one it meets most nearly (smallest relative
    mismatch).  A peak inside a band of coexisting solutions whose branch
    ends there (a fold) is said to be so: a softening mesh bends its
    resonances down in speed, so such a peak lies below its harmonic's speed.

    Parameters
    ----------
    sweep : SweepResult
        The sweep (two-way or one direction).
    critical_speeds : array_like
        Critical speeds, lowest first (:attr:`gearlib.modal.ModalResult.critical_speeds`). [rpm]
    peaks : list of Peak or None
        The peaks to name (default :attr:`SweepResult.peaks`).

    Returns
    -------
    list of NamedPeak
        In the order of ``peaks``.
    """
    critical = np.asarray(critical_speeds, dtype=float)
    peaks = sweep.peaks if peaks is None else peaks
    bands = sweep.bands
    named = []
    for peak in peaks:
        k = int(np.flatnonzero(sweep.speed_rpm == peak.speed_rpm)[0])
        branch = str(sweep.branch[k])
        kind = None if sweep.response_type is None else str(sweep.response_type[k])
        ratios = critical / peak.speed_rpm  # f_mode / f_mesh
        band = next(((lo, hi) for lo, hi in bands if lo <= peak.speed_rpm <= hi), None)
        folds = band is not None and branch == "down" and peak.speed_rpm == band[0]
        mode = harmonic = None
        mismatch = float("nan")
        best = np.inf
        for m, r in enumerate(ratios):
            if r < 1 / 1.5:
                continue
            # a branch that folds has been bent down in speed (softening): its harmonic's speed lies above it
            n = max(1, int(np.floor(r)) if folds else int(round(r)))
            miss = n / r - 1
            if abs(miss) < best:
                best, mode, harmonic, mismatch = abs(miss), m + 1, n, float(miss)
        if mode is None and critical.size == 0:
            what = "no critical speed given"
        elif mode is None:
            what = f"above every critical speed ({peak.speed_rpm / critical.max():.2f} of the highest)"
        else:
            what = (f"mode {mode}, harmonic {harmonic} of the mesh frequency (f_mesh = f_{mode}/{harmonic}; "
                    f"{peak.speed_rpm:.0f} rpm is {peak.speed_rpm / critical[mode - 1]:.2f} of the {critical[mode - 1]:.0f} rpm critical speed, "
                    f"{100 * mismatch:+.0f} % from {critical[mode - 1] / harmonic:.0f} rpm)")
        where = BRANCH_WORDS.get(branch, branch)
        if band is not None:
            end = ("at the band's lower end, where the upper branch folds: the resonance bent down in speed by separation" if folds
                   else "inside the band")
            where += f", {end} (two solutions {band[0]:.0f}-{band[1]:.0f} rpm)"
        short = {"up": "swept up", "down": "upper branch", "both": "", "seeded": "seeded branch"}.get(branch, branch)
        head = "above the critical speeds" if mode is None else f"f_mesh = f_{mode}/{harmonic}"
        label = f"{head}{', ' + short if short else ''}{', bent down' if folds else ''}\n{peak.speed_rpm:.0f} rpm, DF {peak.dynamic_factor:.2f}"
        named.append(NamedPeak(float(peak.speed_rpm), float(peak.dynamic_factor), branch, kind,
                               tuple(float(peak.speed_rpm / c) for c in critical), mode, harmonic, mismatch,
                               None if band is None else (float(band[0]), float(band[1])), f"{what}; {where}", label))
    return named


def figure_peaks(sweep: SweepResult, critical_speeds) -> list[NamedPeak]:
    """The peaks Figure III.4 names (:func:`name_peaks`): the envelope's highest, the highest of the
    branch swept up (the curve the report computed), and the envelope's highest where the second
    harmonic of the mesh frequency meets a mode (the report's "principal parametric resonance" near
    half the natural frequency), each once, in that order."""
    named = name_peaks(sweep, critical_speeds)
    chosen = named[:1]
    if sweep.up is not None:
        up = sweep.up.peaks
        chosen += name_peaks(sweep.up, critical_speeds, up[:1])
    chosen += [p for p in named if p.harmonic == 2][:1]
    unique, seen = [], set()
    for p in chosen:
        if p.speed_rpm not in seen:
            unique.append(p)
            seen.add(p.speed_rpm)
    return unique


def one_way_result(responses, label, direction, complete=True) -> SweepResult:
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


def two_way_result(up: SweepResult, down: SweepResult, label: str, others=()) -> SweepResult:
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
    """:func:`two_way_result` of the two continuations alone."""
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
