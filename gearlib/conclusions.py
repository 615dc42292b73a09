"""The report's concluding remarks (Chapter IV), checked on computed sweeps.

Each function takes the sweeps that bear on one remark and returns a
:class:`Verdict`: whether gearlib's results support it, the numbers, and a
one-line text made from them.  The discussion chapter prints them and the
test suite asserts them (``tests/test_conclusions.py``), so the book's
verdicts and the tests cannot drift apart.

A separating mesh has two stable solutions over a band of speeds below its
main resonance (:func:`gearlib.study.speed_sweep`), so a claim about "the
dynamic factor" is read three ways, as the report's figures compare whole
curves over speed:

- the **peak swept up** (the lower branch, the curve a run-up follows and the
  report's iteration from the static state finds);
- the **peak of the envelope** (the upper branch where the two coexist: the
  design value);
- the response **at equal speeds below the main resonance**, where it is
  single-valued: below the lowest band of all the variants compared.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .study import SweepResult, name_peaks

LBF = 4.4482216152605  # [N]


@dataclass(frozen=True)
class Verdict:
    """What gearlib's results say about one remark.

    Attributes
    ----------
    remark : str
        The remark's number(s) in Chapter IV.
    holds : bool
        Whether the results support it.
    text : str
        One line, with the numbers.
    numbers : dict
        The numbers the verdict rests on.
    """

    remark: str
    holds: bool
    text: str
    numbers: dict = field(default_factory=dict, repr=False)

    def __str__(self) -> str:
        return f"{'supports' if self.holds else 'does not reproduce'}: {self.text}"


def up_peak(sweep: SweepResult) -> tuple[float, float]:
    """Speed [rpm] and dynamic factor [-] of the highest point of the branch swept up (:attr:`SweepResult.up_peak`)."""
    return sweep.up_peak


def envelope_peak(sweep: SweepResult) -> tuple[float, float]:
    """Speed [rpm] and dynamic factor [-] of the highest point of the envelope."""
    k = int(np.argmax(sweep.dynamic_factor))
    return float(sweep.speed_rpm[k]), float(sweep.dynamic_factor[k])


def single_valued_speeds(results: dict) -> np.ndarray:
    """Speeds of the sweeps (all on one grid) below every band of coexisting solutions and
    below 0.8 of every upward main resonance: where each variant's response is one curve. [rpm]"""
    sweeps = list(results.values())
    speed = sweeps[0].speed_rpm
    limit = min(min([low for low, _ in s.bands], default=np.inf) for s in sweeps)
    limit = min(limit, 0.8 * min(up_peak(s)[0] for s in sweeps))
    return speed[speed < limit]


def mean_below_resonance(results: dict) -> dict:
    """Mean envelope dynamic factor of each variant over :func:`single_valued_speeds`. [-]"""
    speeds = single_valued_speeds(results)
    return {value: float(s.dynamic_factor[np.isin(s.speed_rpm, speeds)].mean()) for value, s in results.items()}


def _falls(values) -> bool:
    values = list(values)
    return all(a > b for a, b in zip(values, values[1:]))


def _rises(values) -> bool:
    values = list(values)
    return all(a < b for a, b in zip(values, values[1:]))


def _listed(values, digits=2) -> str:
    return ", ".join(f"{v:.{digits}f}" for v in values)


def remark_4_and_12(pitch: dict) -> tuple[Verdict, Verdict]:
    """4: "the loading is significantly affected by the contact ratio"; 12: finer pitch (higher
    contact ratio), lower dynamic factor.  ``pitch``: ``{diametral pitch [1/in]: sweep}``."""
    up = [up_peak(s)[1] for s in pitch.values()]
    env = [envelope_peak(s)[1] for s in pitch.values()]
    pitches = f"{min(pitch):g} and {max(pitch):g}"
    numbers = {"diametral_pitch": list(pitch), "up_peaks": up, "envelope_peaks": env}
    four = Verdict("4", up[0] - up[-1] > 0.2,
                   f"swept up, the peak dynamic factor falls from {up[0]:.2f} to {up[-1]:.2f} between Pd {pitches} "
                   f"({100 * (1 - up[-1] / up[0]):.0f} %); the upper branch's peak from {env[0]:.2f} to {env[-1]:.2f} "
                   f"({100 * (1 - env[-1] / env[0]):.0f} %)", numbers)
    twelve = Verdict("12", _falls(up) and _falls(env),
                     f"at each finer pitch both peaks fall: swept up {_listed(up)}, upper branch {_listed(env)}", numbers)
    return four, twelve


def remark_5(case, sweep: SweepResult) -> Verdict:
    """5: "tooth separation ... occurs in the double contact region"."""
    pts = case.pair.line_of_action_points
    double = sweep.roll_angle * case.pair.pinion.base_radius <= pts["B"] + 1e-12
    share = float(sweep.separation[:, double].sum() / max(sweep.separation.sum(), 1))
    return Verdict("5", bool(sweep.separation.any()) and share >= 0.8,
                   f"{100 * share:.0f} % of the separated points (on the envelope) lie in the double-contact zone", {"share": share})


def remark_6(sweep: SweepResult, critical_speeds=None) -> Verdict:
    """6: the dynamic load rises with speed to a natural frequency and falls rapidly beyond it.

    With ``critical_speeds`` [rpm] the verdict also tests where the peaks are
    (:func:`gearlib.study.name_peaks`): the highest peak swept up (the
    report's curve) must be the first harmonic of the mesh frequency meeting
    the highest mode (the mesh mode), within 25 % below its critical speed
    (a separating mesh bends it down), and the envelope's highest peak is
    named beside it.
    """
    speed, peak = envelope_peak(sweep)
    top = max([high for _, high in sweep.bands], default=speed)
    above = sweep.dynamic_factor[sweep.speed_rpm > 1.3 * top]
    below = sweep.dynamic_factor[sweep.speed_rpm < 0.5 * speed]
    highest_above = float(above.max()) if above.size else float("nan")
    holds = above.size > 0 and below.size > 0 and peak > below.max() and highest_above < 0.6 * peak
    text = (f"the envelope peaks at {peak:.2f} near {speed:.0f} rpm; beyond 1.3 times the top of the band "
            f"({1.3 * top:.0f} rpm) it is at most {highest_above:.2f}")
    numbers = {"peak": peak, "peak_speed_rpm": speed, "highest_above": highest_above}
    if critical_speeds is not None:
        critical = np.asarray(critical_speeds, dtype=float)
        upward = sweep.up if sweep.up is not None else sweep
        up_named = name_peaks(upward, critical, upward.peaks[:1])[0]
        env_named = name_peaks(sweep, critical, sweep.peaks[:1])[0]
        at_mode = up_named.mode == critical.size and up_named.harmonic == 1 and 0.75 <= up_named.critical_ratios[-1] <= 1.05
        holds = holds and at_mode
        text += (f"; swept up the highest peak, {up_named.dynamic_factor:.2f} at {up_named.speed_rpm:.0f} rpm, is {up_named.name}; "
                 f"the envelope's, is {env_named.name}")
        numbers |= {"up_peak": up_named, "envelope_peak": env_named}
    return Verdict("6", bool(holds), text, numbers)


def damping_peaks(damping: dict) -> dict:
    """The peaks of each sweep of a damping study, the numbers the chapters print about damping.

    ``damping``: ``{mesh damping ratio: two-way sweep}``, on one grid.  For each
    ratio: ``up`` the highest point of the branch swept up (speed [rpm],
    dynamic factor [-]); ``down`` the highest of the branch swept down; ``envelope``
    the highest of the envelope of every stable solution, with its branch; and
    ``band`` the widest band of two solutions [rpm] (0 without one).  The
    parametric study's damping player and the discussion's Exercise 1 print
    these, so they cannot disagree.
    """
    table = {}
    for value, s in damping.items():
        k = int(np.argmax(s.dynamic_factor))
        down = s.down if s.down is not None else s
        j = int(np.argmax(down.dynamic_factor))
        table[value] = {"up": up_peak(s), "down": (float(down.speed_rpm[j]), float(down.dynamic_factor[j])),
                        "envelope": (float(s.speed_rpm[k]), float(s.dynamic_factor[k]), str(s.branch[k])),
                        "band": max((hi - lo for lo, hi in s.bands), default=0.0)}
    return table


def remark_7(case, sweep: SweepResult) -> Verdict:
    """7: "the dynamic factor is largest for contact points near the tooth tip"."""
    k = int(np.argmax(sweep.dynamic_factor))
    rb = case.pair.pinion.base_radius
    pts = case.pair.line_of_action_points
    roll = sweep.tooth_roll_angle * rb
    j = int(np.argmax(sweep.tooth_load[k]))
    near_tip = _near_tip(roll[j], pts)
    degrees = np.degrees(np.array([roll[j], pts["A"], pts["B"], pts["C"], pts["D"]]) / rb)
    return Verdict("7", bool(near_tip),
                   f"at the envelope's peak ({sweep.speed_rpm[k]:.0f} rpm) the largest tooth load is at {degrees[0]:.1f} deg "
                   f"of roll, on a path A {degrees[1]:.1f}, B {degrees[2]:.1f}, C {degrees[3]:.1f}, D {degrees[4]:.1f} deg",
                   {"roll_deg": float(degrees[0])})


def _near_tip(distance, pts) -> np.ndarray:
    """Whether points at ``distance`` from T1 [m] lie in the outer half of a double-contact zone (A to the
    middle of AB, or the middle of CD to D): near a tooth's tip (the gear's at A, the pinion's at D)."""
    distance = np.asarray(distance)
    return (distance > pts["C"] + 0.5 * (pts["D"] - pts["C"])) | (distance < pts["A"] + 0.5 * (pts["B"] - pts["A"]))


def static_tooth_load(case, sweep: SweepResult) -> np.ndarray:
    """The static load of one tooth pair at each position of ``sweep``'s tooth path (A to D,
    :attr:`SweepResult.tooth_roll_angle`), from the case's static load sharing. [N]"""
    cycle = case.mesh_cycle()
    position, load = cycle.along_path(cycle.load)
    order = np.argsort(position)
    return np.interp(sweep.tooth_roll_angle * case.pair.pinion.base_radius, position[order], load[order])


def remark_7_readings(case, sweep: SweepResult) -> tuple[Verdict, Verdict]:
    """7 read both ways the report's Figure III.5 can mean "the dynamic factor" at a contact position.

    The report (§III.3.1): Figure III.5's vertical axis is "the dynamic factor, defined by the ratio
    of the dynamic load to the static load", at each of its contact positions.  Along one tooth
    pair's engagement (A to D) that ratio is read two ways: the tooth's dynamic load over the static
    load ``W`` (the tooth-load factor's reading), or over the static load *that tooth carries at
    that position* (its share of ``W``, small where a pair enters or leaves the mesh).  Each
    verdict says where the largest value lies at every speed of the envelope, and holds when it
    lies near a tooth tip (:func:`_near_tip`) at the envelope's peak and at most speeds.

    Returns
    -------
    (Verdict, Verdict)
        Over ``W``; over the static tooth load.
    """
    rb = case.pair.pinion.base_radius
    pts = case.pair.line_of_action_points
    distance = sweep.tooth_roll_angle * rb
    static = np.maximum(static_tooth_load(case, sweep), 1e-3 * sweep.static_load)
    peak = int(np.argmax(sweep.dynamic_factor))
    path = "on a path A {:.1f}, B {:.1f}, C {:.1f}, D {:.1f} deg".format(*np.degrees([pts[k] / rb for k in "ABCD"]))
    verdicts = []
    for name, ratio in (("over the static load W", sweep.tooth_load / sweep.static_load),
                        ("over the static load of the tooth at that position", sweep.tooth_load / static[None, :])):
        where = np.argmax(ratio, axis=1)
        tip = _near_tip(distance[where], pts)
        share = float(tip.mean())
        at_peak = float(np.degrees(distance[where[peak]] / rb))
        verdicts.append(Verdict("7", bool(tip[peak]) and share > 0.5,
                                f"read {name}, the largest value lies near a tooth tip at {100 * share:.0f} % of the speeds; at the "
                                f"envelope's peak ({sweep.speed_rpm[peak]:.0f} rpm) at {at_peak:.1f} deg of roll ({ratio[peak].max():.2f}), {path}",
                                {"share_near_tip": share, "roll_deg_at_peak": at_peak, "largest_at_peak": float(ratio[peak].max())}))
    return verdicts[0], verdicts[1]


def remark_8(loads: dict) -> Verdict:
    """8: "the applied load has a minor effect upon the dynamic factor. However, the dynamic factor
    decreases with applied load".  ``loads``: ``{transmitted load [N]: sweep}``."""
    up = [up_peak(s)[1] for s in loads.values()]
    env = [envelope_peak(s)[1] for s in loads.values()]
    spread_up, spread_env = max(up) / min(up) - 1, max(env) / min(env) - 1
    minor, falls = spread_up < 0.1, _falls(up)
    values = ", ".join(f"{v / LBF:g}" for v in loads)
    return Verdict("8", minor and falls,
                   f"for {values} lbf the peak swept up is {_listed(up, 3)} (spread {100 * spread_up:.1f} %, "
                   f"{'falling' if falls else 'not falling'} steadily); the upper branch's peak {_listed(env)} "
                   f"(spread {100 * spread_env:.0f} %, {'falling' if _falls(env) else 'not falling'})",
                   {"up_peaks": up, "envelope_peaks": env})


def remark_9(damping: dict, with_friction: SweepResult, without_friction: SweepResult) -> Verdict:
    """9: damping and friction lower the dynamic factor, most of all near the natural frequencies.
    ``damping``: ``{mesh damping ratio: sweep}``, lightest first.

    Judged on the branch swept up, the curve the report's iteration from the
    static state computes: its peak against its response far above resonance
    (the last five speeds).  The envelope over every stable solution is
    reported beside it: with light damping it also holds rattles across the
    backlash far above resonance (branches found from seeded starts), which
    more damping removes.
    """
    light, heavy = damping[min(damping)], damping[max(damping)]
    light_up, heavy_up = (s.up if s.up is not None else s for s in (light, heavy))
    at_peak = up_peak(light)[1] - up_peak(heavy)[1]
    far = float(np.abs(light_up.dynamic_factor[-5:] - heavy_up.dynamic_factor[-5:]).max())
    envelope_at_peak = envelope_peak(light)[1] - envelope_peak(heavy)[1]
    envelope_far = float(np.abs(light.dynamic_factor[-5:] - heavy.dynamic_factor[-5:]).max())
    friction = envelope_peak(with_friction)[1] - envelope_peak(without_friction)[1]
    return Verdict("9", at_peak > 0.5 and at_peak > 10 * far,
                   f"damping ratio {min(damping):g} -> {max(damping):g} lowers the peak swept up by {at_peak:.2f} "
                   f"and the response swept up far above resonance by {far:.3f} (the envelope of every stable solution: "
                   f"its peak by {envelope_at_peak:.2f}, far above resonance by {envelope_far:.3f}); friction "
                   f"{'lowers' if friction < 0 else 'raises'} the envelope's peak by {abs(friction):.2f}",
                   {"at_peak": at_peak, "far": far, "envelope_at_peak": envelope_at_peak, "envelope_far": envelope_far,
                    "friction": friction})


def remark_10(stiffness: dict) -> tuple[Verdict, Verdict, Verdict]:
    """10: "the higher the stiffness, the lower the dynamic factor.  Also, the greater the
    stiffness, the higher the rotating speed of peak response".  ``stiffness``: ``{scale: sweep}``,
    ascending.  Returns the verdicts on the peak speed, on the dynamic factor at equal speeds
    below resonance, and on the peak dynamic factors."""
    up = [up_peak(s) for s in stiffness.values()]
    env = [envelope_peak(s) for s in stiffness.values()]
    below = mean_below_resonance(stiffness)
    limit = single_valued_speeds(stiffness).max()
    scales = ", ".join(f"x{v:g}" for v in stiffness)
    speed = Verdict("10", _rises(s for s, _ in up) and _rises(s for s, _ in env),
                    f"for tooth stiffness {scales} the peak swept up moves {', '.join(f'{s:.0f}' for s, _ in up)} rpm, "
                    f"the upper branch's {', '.join(f'{s:.0f}' for s, _ in env)} rpm",
                    {"up_peak_speeds": [s for s, _ in up], "envelope_peak_speeds": [s for s, _ in env]})
    at_equal_speeds = Verdict("10", _falls(below.values()),
                              f"at equal speeds up to {limit:.0f} rpm the mean dynamic factor falls with stiffness "
                              f"({_listed(below.values())})", {"below": list(below.values())})
    peaks = Verdict("10", _falls(f for _, f in up) and _falls(f for _, f in env),
                    f"the peak dynamic factors swept up are {_listed((f for _, f in up), 3)} and on the upper branch "
                    f"{_listed((f for _, f in env), 3)}", {"up_peaks": [f for _, f in up], "envelope_peaks": [f for _, f in env]})
    return speed, at_equal_speeds, peaks


def remark_11(shafts: dict, inertia: dict) -> tuple[Verdict, Verdict, Verdict]:
    """11: "shaft moment of inertia has a minimal effect upon the dynamic factor.  However, the
    greater the inertia, the greater the dynamic effect".  ``shafts``: ``{shaft stiffness: sweep}``;
    ``inertia``: ``{gear inertia scale: sweep}``, ascending.  Returns the verdicts on the shafts,
    on the gear inertia at equal speeds below resonance, and on the gear inertia's peaks."""
    shaft_peaks = [envelope_peak(s)[1] for s in shafts.values()]
    spread = max(shaft_peaks) / min(shaft_peaks) - 1
    minimal = Verdict("11", spread < 0.01, f"shaft stiffness {min(shafts):.0f} to {max(shafts):.0f} N m/rad changes the envelope's "
                      f"peak by {100 * spread:.1f} % ({_listed(shaft_peaks, 3)})", {"shaft_peaks": shaft_peaks})
    up = [up_peak(s)[1] for s in inertia.values()]
    env = [envelope_peak(s)[1] for s in inertia.values()]
    below = mean_below_resonance(inertia)
    limit = single_valued_speeds(inertia).max()
    scales = ", ".join(f"x{v:g}" for v in inertia)
    at_equal_speeds = Verdict("11", _rises(below.values()),
                              f"for gear inertia {scales}, at equal speeds up to {limit:.0f} rpm the mean dynamic factor "
                              f"rises ({_listed(below.values())})", {"below": list(below.values())})
    peaks = Verdict("11", _rises(up) and _rises(env),
                    f"the peak dynamic factors for gear inertia {scales} are {_listed(up, 3)} swept up and {_listed(env, 3)} "
                    f"on the upper branch", {"up_peaks": up, "envelope_peaks": env})
    return minimal, at_equal_speeds, peaks
