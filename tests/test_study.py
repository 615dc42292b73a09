"""Tests of gearlib.study (report §III.3): sweeps, peaks, parameters, and the CLI [sweep]."""

import dataclasses
import json
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gearlib.case import load_case
from gearlib.cli import EXIT_BAD_INPUT, main
from gearlib.dynamics import steady_state
from gearlib.study import RECORDED_ENVELOPE_TOLERANCE, check_speeds, parameter_study, speed_sweep, vary

LBF = 4.4482216152605


@pytest.fixture(scope="module")
def case():
    return load_case("nasa-baseline")


@pytest.fixture(scope="module")
def system(case):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return case.gear_system()


@pytest.fixture(scope="module")
def sweep(system):
    """The upward sweep (the lower branch through a band of coexisting solutions): the report's curves."""
    return speed_sweep(system, np.linspace(500, 16000, 125), direction="up")


@settings(max_examples=300, deadline=None)
@given(st.lists(st.integers(-3, 3), min_size=3, max_size=40), st.sampled_from([0.0, 0.5, 1.0, 2.5]), st.booleans())
def test_prominent_maxima_are_scipy_find_peaks_with_prominence(samples, prominence, padded):
    """gearlib's own peak finder (study.prominent_maxima) gives scipy.signal.find_peaks' indices, flat
    tops (the small integers make many) and a -inf floor at the ends included."""
    from scipy.signal import find_peaks

    from gearlib.study import prominent_maxima

    x = np.array(samples, dtype=float)
    if padded:
        x = np.concatenate([[-np.inf], x, [-np.inf]])
    np.testing.assert_array_equal(prominent_maxima(x, prominence), find_peaks(x, prominence=prominence)[0])


@pytest.mark.parametrize("preset", ["nasa-baseline", "nasa-baseline-computed"])
def test_peaks_of_the_baseline(preset):
    """Main resonance below the mesh-mode critical speed, a second peak near half of it (report §III.3.1).

    The report (§III.3): critical speed 8688 rpm; "the major peak occurs at
    the natural frequency", the second at the principal parametric resonance,
    "about half". Measured on the 125-speed grid: nasa-baseline (the report's
    3.5355e6 lb/in, critical speed 8688.7 rpm) peaks at 7375 rpm (DF 3.48),
    15 % below, and nasa-baseline-computed (2.765e6 lb/in, 7684 rpm) at
    6500 rpm (DF 3.50), 15 % below: near resonance the teeth separate, which
    softens the mesh and bends the peak to lower speed.  Tolerance: within
    20 % below each system's own linear critical speed.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        system = load_case(preset).gear_system()
    both = speed_sweep(system, np.linspace(500, 16000, 125))
    sweep = both.up  # the upward sweep: the report's curve
    main_peak, parametric = [p for p in sweep.peaks if p.kind in ("main", "parametric")]
    critical = system.modal().critical_speeds[-1]
    assert 0.80 * critical <= main_peak.speed_rpm <= critical
    assert 0.4 <= parametric.speed_rpm / main_peak.speed_rpm <= 0.65
    assert main_peak.dynamic_factor > parametric.dynamic_factor > 1.5
    assert both.converged.all() and both.stable.all()
    # Swept down, the response stays on an upper branch below the main resonance: the envelope's peak
    # (measured: 5.92 at 4750 rpm, 5.87 at 4250 rpm) lies on it, in the band, well below the upward peak.
    envelope_peak = both.peaks[0]
    low, high = both.bands[0]
    assert low <= envelope_peak.speed_rpm <= high < main_peak.speed_rpm
    assert envelope_peak.dynamic_factor > 1.5 * main_peak.dynamic_factor


def test_sweep_equals_single_speed_solves(system):
    speeds = np.array([2000.0, 6500.0, 7000.0, 12000.0])
    swept = speed_sweep(system, speeds, direction="up")  # from 2000 rpm every speed is reached as from the static state
    single = [steady_state(system, rpm).dynamic_factor for rpm in speeds]
    np.testing.assert_allclose(swept.dynamic_factor, single, rtol=1e-8)


def _patch_in_every_room(monkeypatch, name, replacement):
    """Set ``name`` to ``replacement(real)`` in every room of gearlib.study that reads it (the solver functions
    each room imports from gearlib.dynamics): a patch on the package alone would not reach the code."""
    import gearlib.study.branches
    import gearlib.study.seeded
    import gearlib.study.sweep

    patched = 0
    for room in (gearlib.study.sweep, gearlib.study.branches, gearlib.study.seeded):
        if hasattr(room, name):
            monkeypatch.setattr(room, name, replacement(getattr(room, name)))
            patched += 1
    assert patched, name


def test_interrupted_sweep_returns_what_is_done(system, monkeypatch):
    calls = {"n": 0}

    def interrupting(real):
        def solve(*args, **kwargs):
            calls["n"] += 1
            if calls["n"] == 4:
                raise KeyboardInterrupt
            return real(*args, **kwargs)
        return solve

    # both ways a sweep solves a speed: steady_state, and the substep solve where the batched linear one did not hold
    _patch_in_every_room(monkeypatch, "steady_state", interrupting)
    _patch_in_every_room(monkeypatch, "substep_steady_state", interrupting)
    # every speed through steady_state (not the batched linear solve), so the 4th call interrupts
    _patch_in_every_room(monkeypatch, "linear_steady_states", lambda real: lambda system, speeds, substeps=None: [None] * len(speeds))
    result = speed_sweep(system, np.linspace(1000, 5000, 10))
    assert not result.complete
    # 3 solves; a continuation between two speeds may take more than one step (its own step size),
    # so the 4th solve comes at the 2nd or 3rd speed: what is done is the speeds before it, in order
    assert 1 <= result.speed_rpm.size <= 3
    np.testing.assert_allclose(result.speed_rpm, np.linspace(1000, 5000, 10)[:result.speed_rpm.size])


def test_frames_and_csv(sweep, tmp_path):
    frame = sweep.to_frame()
    assert len(frame) == sweep.speed_rpm.size * sweep.dynamic_load.shape[1]
    assert {"speed_rpm", "position", "dynamic_load_N", "separation"} <= set(frame)
    path = tmp_path / "sweep.csv"
    sweep.to_csv(path)
    assert path.read_text().splitlines()[0].startswith("speed_rpm,position")
    d = sweep.to_dict()
    assert len(d["speed_rpm"]) == len(d["dynamic_factor"]) == len(d["separation"])
    assert d["peaks"][0]["kind"] == "main"


def test_diametral_pitch_keeps_diameter_and_changes_contact_ratio(case):
    fine = vary(case, "diametral_pitch", 12.0)
    # 4.5 in pitch diameter at 12 teeth/in: 54 teeth; contact ratio grows with the teeth (§III.3.5)
    assert fine.pair.pinion.teeth == 54
    assert fine.pair.pinion.pitch_radius == pytest.approx(case.pair.pinion.pitch_radius)
    assert fine.pair.contact_ratio > case.pair.contact_ratio


def test_bad_inputs(case):
    with pytest.raises(ValueError, match="speed_max must exceed speed_min"):
        check_speeds(5000, 1000, 10)
    with pytest.raises(ValueError, match="points must be a whole number >= 2; got 1"):
        check_speeds(1000, 5000, 1)
    with pytest.raises(ValueError, match="unknown study parameter 'temperature'; valid parameters: transmitted_load"):
        vary(case, "temperature", 1.0)


SWEEP_CASE = """
units = "US"
[pinion]
teeth = 36
diametral_pitch = 8
[gear]
teeth = 36
diametral_pitch = 8
[sweep]
speed_min = 1000
speed_max = 9000
points = 9
"""


def test_cli_sweep_json_and_out(tmp_path, capsys):
    path = tmp_path / "sweep.toml"
    path.write_text(SWEEP_CASE)
    assert main(["run", str(path), "--json", "--out", str(tmp_path / "out")]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data["sweep"]["speed_rpm"]) == 9
    assert {"speed_rpm", "dynamic_factor"} <= set(data["sweep"]["peaks"][0])
    assert (tmp_path / "out" / "sweep-sweep.csv").is_file()
    assert (tmp_path / "out" / "sweep-sweep.png").stat().st_size > 1000


@pytest.mark.parametrize(
    "extra, location, words",
    [
        ("speed_min = 5000\nspeed_max = 1000\npoints = 5\n", "[sweep]", "speed_max must exceed speed_min"),
        ("speed_min = 1000\nspeed_max = 5000\npoints = 1\n", "[sweep]", "points must be a whole number >= 2"),
        ('speed_min = 1000\nspeed_max = 5000\npoints = 5\nparameter = "temperature"\n', "[sweep] parameter", "transmitted_load"),
        ('speed_min = 1000\nspeed_max = 5000\npoints = 5\nparameter = "transmitted_load"\n', "[sweep] values", "list of values"),
    ],
)
def test_cli_sweep_errors(extra, location, words, tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(SWEEP_CASE.split("[sweep]")[0] + "[sweep]\n" + extra)
    assert main(["run", str(path)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert location in err and words in err, err


def test_extreme_systems_raise_quickly_through_sweeps(system, case):
    """Issue 12: a sweep over a system the solver cannot resolve raises at once, the label in front."""
    import dataclasses
    import time

    start = time.perf_counter()
    tiny = dataclasses.replace(system, pinion_inertia=1e-300)
    with pytest.raises(ValueError, match=r"^light pinion: at 500 rpm the highest natural frequency .* pinion inertia 1e-300 kg m\^2"):
        speed_sweep(tiny, np.linspace(500, 20000, 50), label="light pinion")
    with pytest.raises(ValueError, match=r"^at 1e-300 rpm the highest natural frequency"):
        speed_sweep(system, [1e-300, 1000.0])
    with pytest.raises(ValueError, match=r"1e\+20"):
        parameter_study(case, "shaft_stiffness", [1e20], np.linspace(500, 20000, 50))
    assert time.perf_counter() - start < 15.0


@pytest.mark.quiet  # its "idle" time must be idle: no test of another worker runs meanwhile
def test_sweep_stays_fast_while_two_busy_processes_hold_the_cores(system):
    # Issue 13: with a multithreaded BLAS a sweep of 7x7 numerics ran 20-40x slower while two other
    # processes were busy; gearlib holds BLAS to one thread around its own calls (threadpoolctl).
    import subprocess
    import sys
    import time

    speeds = np.linspace(2000, 9000, 60)

    def best_time():
        times = []
        for _ in range(2):
            start = time.perf_counter()
            speed_sweep(system, speeds)
            times.append(time.perf_counter() - start)
        return min(times)

    def loaded_time():
        busy = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(2)]
        try:
            time.sleep(0.3)  # let them take the cores
            return best_time()
        finally:
            for process in busy:
                process.kill()
                process.wait()

    # Idle and loaded in turn, three times, and the best of each: a burst of some other program's
    # work on this shared machine then spoils one round, not the comparison.  The contention this
    # guards against made the loaded sweep 20-40 times slower in every round.
    # Three runnable processes on two cores leave the sweep two thirds of a core at best (1.5x), and
    # other programs on the shared machine add to that (3.2-3.5x seen at load 2-3): the limit, 5x, is
    # well above both and well below the 20x at which the contention began.
    rounds = [(best_time(), loaded_time()) for _ in range(3)]
    idle, loaded = min(r[0] for r in rounds), min(r[1] for r in rounds)
    assert loaded <= 5.0 * idle, f"sweep took {loaded:.3f} s with two busy processes, {idle:.3f} s idle"


def test_batched_linear_solve_agrees_with_the_substep_solve(system, monkeypatch):
    # Issue 13: the batched in-contact solve (one eigendecomposition per interval for every speed)
    # gives today's substep-by-substep results to 1e-9 where the teeth stay in contact.
    import gearlib.dynamics as dynamics
    from gearlib.dynamics import periodic  # steady_state looks linear_solutions up there

    speeds = np.array([600.0, 1500.0, 2500.0, 11000.0, 19000.0])
    batched = dynamics.linear_steady_states(system, speeds)
    assert all(r is not None for r in batched)
    monkeypatch.setattr(periodic, "linear_solutions", lambda system, speeds, substeps=None: [None] * len(speeds))
    for rpm, fast in zip(speeds, batched):
        slow = dynamics.steady_state(system, rpm)
        assert fast.dynamic_factor == pytest.approx(slow.dynamic_factor, rel=1e-9)
        np.testing.assert_allclose(fast.dynamic_load, slow.dynamic_load, rtol=0, atol=1e-9 * slow.static_load)
        np.testing.assert_allclose(fast.load_samples, slow.load_samples, rtol=0, atol=1e-9 * slow.static_load)
        assert fast.peak_factor == pytest.approx(slow.peak_factor, rel=1e-9)
        assert (fast.converged, fast.stable, fast.separated, fast.substeps) == (slow.converged, slow.stable, slow.separated, slow.substeps)


# ---------------------------------------------------------------------------
# Issue 14: the multi-valued response - both branches, their bands, jumps and envelope
# ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def two_way(system):
    """Both branches over the resonance region, on a 125-speed grid (about 60 rpm apart)."""
    return speed_sweep(system, np.linspace(2500, 9000, 110), direction="both")


def test_the_second_branch_takes_the_first_only_where_it_follows_it(system, two_way, monkeypatch):
    """Issue 13: a two-way sweep's downward branch reuses the upward orbit where continuing back
    reaches it (study.sweep._FirstBranch).  It equals the downward branch solved alone, to 1e-8, at every
    speed where that one is periodic (the band's ends included), with fewer solves."""
    from gearlib.study import sweep_stages

    speeds = two_way.speed_rpm
    solves = []

    def counting(solve):
        def counted(*args, **kwargs):
            solves.append(args[1])
            return solve(*args, **kwargs)
        return counted

    _patch_in_every_room(monkeypatch, "steady_state", counting)
    _patch_in_every_room(monkeypatch, "substep_steady_state", counting)

    def solved(direction):
        solves.clear()
        if direction != "both":
            return speed_sweep(system, speeds, direction=direction), len(solves)
        stages = sweep_stages(system, speeds, direction=direction)
        next(stages)
        result = next(stages)  # the two continuations, before the seeded search for further branches
        return result, len(solves)

    (alone, down_solves), (_, up_solves), (both, both_solves) = solved("down"), solved("up"), solved("both")
    periodic = alone.converged & alone.stable
    assert np.array_equal(periodic, both.down.converged & both.down.stable)
    np.testing.assert_allclose(both.down.dynamic_factor[periodic], alone.dynamic_factor[periodic], rtol=1e-8)
    assert np.abs(both.down.dynamic_factor - both.up.dynamic_factor).max() > 1.0  # the band is in the grid
    assert both_solves < 0.9 * (up_solves + down_solves), (both_solves, up_solves, down_solves)


def test_a_band_of_coexisting_solutions_below_the_main_resonance(two_way):
    """A separating mesh softens: swept down, the response stays on an upper branch well below the
    speed where the upward sweep jumps up (the jump phenomenon of gear rigs).  Measured (issue 14):
    on nasa-baseline's computed stiffness, up 1.81 and down 4.89 at 5000 rpm."""
    assert len(two_way.bands) >= 1
    low, high = max(two_way.bands, key=lambda band: band[1] - band[0])
    assert high - low > 500.0
    inside = (two_way.speed_rpm >= low) & (two_way.speed_rpm <= high)
    assert np.all(two_way.dynamic_factor_down[inside] > 1.2 * two_way.dynamic_factor_up[inside])
    # each branch is a periodic (converged, Floquet-stable) solution throughout the band
    for branch in (two_way.up, two_way.down):
        assert branch.converged[inside].all() and branch.stable[inside].all()


def test_branches_agree_outside_the_bands(two_way):
    """Outside the bands there is one periodic solution, and both directions find it."""
    outside = ~two_way.coexistence & two_way.up.converged & two_way.down.converged & two_way.up.stable & two_way.down.stable
    assert outside.sum() > 50
    np.testing.assert_allclose(two_way.dynamic_factor_up[outside], two_way.dynamic_factor_down[outside], rtol=1e-6)


def test_envelope_is_never_below_either_periodic_branch(two_way):
    periodic_up = two_way.up.converged & two_way.up.stable
    periodic_down = two_way.down.converged & two_way.down.stable
    assert np.all(two_way.dynamic_factor[periodic_up] >= two_way.dynamic_factor_up[periodic_up])
    assert np.all(two_way.dynamic_factor[periodic_down] >= two_way.dynamic_factor_down[periodic_down])
    # each envelope row is one branch's whole row, and `branch` says which ("both": they agree)
    for k, name in enumerate(two_way.branch):
        rows = [two_way.up.dynamic_load[k], two_way.down.dynamic_load[k]] if name == "both" else [getattr(two_way, name).dynamic_load[k]]
        assert any(np.array_equal(two_way.dynamic_load[k], row) for row in rows)
        if name == "both":
            np.testing.assert_allclose(rows[0], rows[1], rtol=1e-6)


def test_jumps_at_the_band_edges(two_way):
    """Swept up, the branch jumps up at a band's top; swept down, it falls at the band's bottom."""
    low, high = max(two_way.bands, key=lambda band: band[1] - band[0])
    by_direction = {jump.direction: jump for jump in two_way.jumps if low <= jump.speed_rpm + 100 and jump.speed_rpm - 100 <= high}
    up, down = by_direction["up"], by_direction["down"]
    assert up.bracket_rpm[0] == high and up.bracket_rpm[1] > high
    assert up.dynamic_factor_after > 1.2 * up.dynamic_factor_before
    assert down.bracket_rpm[0] == low and down.bracket_rpm[1] < low
    assert down.dynamic_factor_after < 0.8 * down.dynamic_factor_before
    payload = two_way.to_dict()
    assert {j["direction"] for j in payload["jumps"]} >= {"up", "down"}
    assert payload["dynamic_factor"] == two_way.dynamic_factor.tolist()
    assert payload["peaks"][0]["branch"] == "down"  # the design value lies on the upper (downward) branch


def test_upper_branch_orbit_checked_by_an_independent_integration(system, two_way):
    """The upper-branch orbit is a periodic solution of the equations (solve_ivp started on it stays on
    it, to 1e-6) and an attracting one (started 2 % off it, the integration comes back towards it)."""
    from gearlib.dynamics import reference_response

    low, high = max(two_way.bands, key=lambda band: band[1] - band[0])
    k = int(np.argmin(np.abs(two_way.speed_rpm - 0.5 * (low + high))))
    rpm, orbit = two_way.speed_rpm[k], two_way.down.initial_state[k]
    upper, lower = two_way.dynamic_factor_down[k], two_way.dynamic_factor_up[k]
    on = reference_response(system, rpm, periods=4, initial_state=orbit).max() / system.transmitted_load
    assert on == pytest.approx(upper, rel=1e-6)
    off = orbit.copy()
    off[:6] += 0.02 * (orbit[:6] - two_way.up.initial_state[k][:6])  # 2 % of the way towards the lower orbit
    # (rtol 1e-8: these compare differences of 1e-3 and more)
    first = reference_response(system, rpm, periods=1, initial_state=off, rtol=1e-8).max() / system.transmitted_load
    later = reference_response(system, rpm, periods=12, initial_state=off, rtol=1e-8).max() / system.transmitted_load
    assert abs(later - upper) < 0.5 * abs(first - upper)
    assert abs(later - upper) < 0.1 * (upper - lower)


def test_one_direction_sweeps_and_bad_direction(system):
    speeds = np.linspace(4000, 7000, 12)
    up = speed_sweep(system, speeds[::-1], direction="up")  # solved ascending, returned in the order given
    np.testing.assert_array_equal(up.speed_rpm, speeds[::-1])
    assert up.direction == "up" and up.jumps == [] and up.bands == [] and up.dynamic_factor_down is None
    both = speed_sweep(system, speeds[::-1])
    np.testing.assert_allclose(both.up.dynamic_factor, up.dynamic_factor, rtol=1e-12)
    with pytest.raises(ValueError, match="direction must be one of 'up', 'down', 'both'; got 'sideways'"):
        speed_sweep(system, speeds, direction="sideways")


def test_a_single_speed_inside_a_band_reports_both_solutions(system, two_way):
    from gearlib.study import solutions_at

    low, high = max(two_way.bands, key=lambda band: band[1] - band[0])
    k = int(np.argmin(np.abs(two_way.speed_rpm - 0.5 * (low + high))))
    inside = solutions_at(system, two_way.speed_rpm[k])
    assert inside.coexisting and len(inside.others) == 1
    other, how = inside.others[0]
    assert how.startswith("sweeping down from")
    assert other.dynamic_factor == pytest.approx(two_way.dynamic_factor_down[k], rel=1e-6)
    assert inside.from_static.dynamic_factor == pytest.approx(two_way.dynamic_factor_up[k], rel=1e-6)
    assert inside.design is other and inside.to_dict()["other_solutions"][0]["dynamic_factor"] == other.dynamic_factor
    outside = solutions_at(system, 0.5 * low)
    assert not outside.coexisting and outside.design is outside.from_static


def test_sweep_stages_give_the_upward_branch_first_then_the_same_two_way_sweep(system):
    """study.sweep_stages (what the study explorer draws first, then completes): the branch swept up, then
    the two-way result (and the seeded search's, where it finds more), the last exactly speed_sweep's, its
    upward branch not solved again; bad input raises at once."""
    from gearlib.study import sweep_stages

    speeds = np.linspace(4000, 8000, 24)
    stages = sweep_stages(system, speeds)
    upward = next(stages)
    assert upward.direction == "up" and upward.complete
    both = next(stages)
    rest = list(stages)  # the seeded search's result, where it finds further branches
    assert len(rest) <= 1
    if rest:
        assert rest[0].others and not both.others
        both = rest[0]
    reference = speed_sweep(system, speeds)
    assert both.direction == "both" and both.bands == reference.bands
    np.testing.assert_array_equal(both.dynamic_factor, reference.dynamic_factor)
    np.testing.assert_array_equal(both.up.dynamic_factor, upward.dynamic_factor)
    (down,) = list(sweep_stages(system, speeds, direction="down"))
    np.testing.assert_array_equal(down.dynamic_factor, speed_sweep(system, speeds, direction="down").dynamic_factor)
    with pytest.raises(ValueError, match="direction must be one of"):
        sweep_stages(system, speeds, direction="sideways")


FINE_GRID = np.linspace(500, 16000, 401)  # 38.75 rpm apart; the coarse grids below are subsets of it


@pytest.mark.parametrize("damping_ratio", [0.02, 0.025, 0.03, 0.04, 0.05, 0.10, 0.20])
def test_the_envelope_does_not_depend_on_the_grid_or_the_range(system, damping_ratio):
    """Issue 24, finding 1: on nasa-baseline at a mesh damping ratio of 0.05 the 125-speed chapter-5 grid
    reported 1.33 at 2125 rpm where a 100 rpm grid found a stable solution of about 7.0 (the continuation's
    step was the grid).  Now a coarse grid's (51 and 101 speeds) and a sub-range's envelopes equal the
    fine grid's (401 speeds) at every speed they share, to the solver's tolerance, for mesh damping ratios
    0.02-0.20.  At 0.02-0.03 the model holds several coexisting period-k and non-periodic attractors below
    4000 rpm, reached through chains of folds and period doublings: this holds because every fold, join
    and loss of stability is located (study.branches.MIN_CONTINUATION_STEP, JOIN_STEP), landings and entries are
    sought at lattice speeds (study.branches.LANDING_LATTICE, CARRY_SPACING), and the start off an unstable orbit
    is rounded (dynamics.attractor.STEP_OFF_QUANTUM), so that no result depends on the path to it."""
    damped = dataclasses.replace(system, mesh_damping_ratio=damping_ratio)
    fine = speed_sweep(damped, FINE_GRID)
    for speeds in (FINE_GRID[::8], FINE_GRID[::4], FINE_GRID[(FINE_GRID >= 1000) & (FINE_GRID <= 4600)],
                   FINE_GRID[(FINE_GRID >= 5000) & (FINE_GRID <= 9000)]):
        other = speed_sweep(damped, speeds)
        shared = np.isin(FINE_GRID, speeds)
        # a recorded envelope (no periodic orbit stable there) is a sample of its attractor: study.seeded.RECORDED_ENVELOPE_TOLERANCE
        recorded = (other.response_type == "not periodic") | (fine.response_type[shared] == "not periodic")
        tolerance = np.where(recorded, RECORDED_ENVELOPE_TOLERANCE, 1e-6)
        difference = np.abs(other.dynamic_factor - fine.dynamic_factor[shared])
        bad = difference > tolerance * fine.dynamic_factor[shared]
        assert not bad.any(), (f"{speeds.size} speeds, {speeds[0]:.0f}-{speeds[-1]:.0f} rpm: at {speeds[bad]} rpm "
                               f"{other.dynamic_factor[bad]} against the fine grid's {fine.dynamic_factor[shared][bad]}")


def test_every_branch_reports_the_speeds_asked_for(system):
    """A period-k branch continued towards a reported speed that joined a stable orbit of a shorter period on the way
    returned that orbit, at the speed where it joined, as the response at the reported speed (on nasa-baseline at mesh
    damping 0.03 over 1000-4600 rpm, a seeded branch reported an orbit of 7745 rpm, dynamic factor 62.9, at 4569 rpm,
    and the envelope took it).  Every response of every branch is now at its own row's speed."""
    damped = dataclasses.replace(system, mesh_damping_ratio=0.03)
    speeds = FINE_GRID[(FINE_GRID >= 1000) & (FINE_GRID <= 4600)]
    sweep = speed_sweep(damped, speeds)
    np.testing.assert_array_equal(sweep.speed_rpm, speeds)
    np.testing.assert_array_equal(sweep.up.speed_rpm, speeds)
    np.testing.assert_array_equal(sweep.down.speed_rpm, speeds)
    assert sweep.others
    for other in sweep.others:
        assert np.isin(other.speed_rpm, speeds).all(), other.speed_rpm[~np.isin(other.speed_rpm, speeds)]
    assert sweep.dynamic_factor.max() < 20.0


@given(good=st.floats(1000.0, 1234.0), bad=st.floats(1234.6, 1300.0))
@settings(max_examples=50, deadline=None)
def test_a_branch_end_placed_on_the_lattice_does_not_depend_on_its_bracket(good, bad):
    """study.branches._lattice_edge places where a property ends (a fold, a loss of stability) on the lattice
    LANDING_LATTICE**k rpm: whatever bracket the continuation found it in, the same lattice speed (the last where
    it holds), in about log2 of the lattice speeds between probes."""
    from types import SimpleNamespace

    from gearlib.study.branches import LANDING_LATTICE, _lattice_edge

    edge = 1234.5678
    probes = []

    def probe(previous, speed):
        probes.append(speed)
        return speed < edge, SimpleNamespace(speed_rpm=speed)

    last, first = _lattice_edge(SimpleNamespace(speed_rpm=good), bad, probe)
    expected = LANDING_LATTICE ** np.floor(np.log(edge) / np.log(LANDING_LATTICE))
    assert last.speed_rpm == pytest.approx(expected, rel=1e-12)
    assert first is None or first.speed_rpm == pytest.approx(expected * LANDING_LATTICE, rel=1e-12)
    assert len(probes) <= 2 + np.log2(np.log(bad / good) / np.log(LANDING_LATTICE) + 1)
    backwards, _ = _lattice_edge(SimpleNamespace(speed_rpm=bad * 1.1), good, lambda previous, speed: (speed > edge, SimpleNamespace(speed_rpm=speed)))
    assert backwards.speed_rpm == pytest.approx(expected * LANDING_LATTICE, rel=1e-12)
