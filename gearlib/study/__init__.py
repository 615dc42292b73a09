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

Its rooms (modules):

* :mod:`gearlib.study.sweep`: :func:`speed_sweep`, :func:`sweep_stages`,
  :func:`unstable_parts` and :func:`solutions_at`: the runs over the
  speeds, up, down and both ways.
* :mod:`gearlib.study.results`: :class:`SweepResult`, its peaks, bands and
  jumps, and the envelope of a two-way sweep.
* :mod:`gearlib.study.branches`: one branch followed from speed to speed:
  continuation steps, folds and landings, lattice edges, attractors.
* :mod:`gearlib.study.seeded`: the seeded search for branches neither run
  reaches.
* :mod:`gearlib.study.tables`: tables of sweeps and studies.
* :mod:`gearlib.study.parameters`: two-parameter studies (:func:`vary`,
  :func:`parameter_study`, :func:`compare_systems`).
* :mod:`gearlib.study.formulas`: a sweep beside a speed-only formula
  (:func:`above_formula`) and at other backlashes (:func:`backlash_study`,
  :func:`backlash_effect`).

Every public name of the rooms that users import is importable from
``gearlib.study`` itself.  A module setting (:data:`JOIN_STEP`, ...) lives in
the room that reads it: assign or monkeypatch it there
(``gearlib.study.branches.JOIN_STEP``).
"""

from .results import (COEXISTENCE_TOLERANCE, ENVELOPE_FIELDS, Jump, NamedPeak, Peak, SweepResult, figure_peaks, find_resonance_peaks,
                      name_peaks, peak_prominence, prominent_maxima)
from .branches import (CARRY_PERIODS, CARRY_SPACING, CONTINUATION_DISTANCE, CONTINUATION_RELATIVE, CONTINUATION_TARGET, JOIN_STEP,
                       LANDING_LATTICE, LANDING_OFFSET, MAX_CONTINUATION_STEPS, MAX_JUMPS, MIN_CONTINUATION_STEP)
from .seeded import (RECORDED_ENVELOPE_TOLERANCE, SAME_ORBIT_DISTANCE, SEARCH_DOMAIN, SEARCH_REACH, SEED_AMPLITUDES, SEED_FLIGHT_AMPLITUDE,
                     SEED_SCREEN_PERIODS, SEED_SETTLED_DISTANCE, SEED_SPACING, seed_speeds, seed_states)
from .sweep import (DIRECTIONS, SOLUTION_SEARCH_POINTS, SOLUTION_SEARCH_SPAN, Solutions, check_speeds, solutions_at, speed_sweep,
                    sweep_stages, unstable_parts)
from .tables import branch_table, contact_losses, highest_load_positions, load_effect, study_frame
from .parameters import PARAMETERS, check_parameter, compare_systems, parameter_study, vary
from .formulas import above_formula, backlash_effect, backlash_study

# The public names, in the order of the original single module (autodoc documents them in this order; the
# constants keep their docstrings in their rooms, where autodoc of this package does not read them).
__all__ = [
    "PARAMETERS",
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
    "contact_losses",
    "branch_table",
    "check_speeds",
    "DIRECTIONS",
    "speed_sweep",
    "unstable_parts",
    "sweep_stages",
    "Solutions",
    "SOLUTION_SEARCH_SPAN",
    "SOLUTION_SEARCH_POINTS",
    "solutions_at",
    "RECORDED_ENVELOPE_TOLERANCE",
    "CONTINUATION_DISTANCE",
    "CONTINUATION_TARGET",
    "MIN_CONTINUATION_STEP",
    "JOIN_STEP",
    "LANDING_OFFSET",
    "LANDING_LATTICE",
    "MAX_CONTINUATION_STEPS",
    "CONTINUATION_RELATIVE",
    "SEED_SPACING",
    "SEED_AMPLITUDES",
    "SEED_FLIGHT_AMPLITUDE",
    "SEED_SCREEN_PERIODS",
    "SEED_SETTLED_DISTANCE",
    "SAME_ORBIT_DISTANCE",
    "seed_states",
    "SEARCH_DOMAIN",
    "SEARCH_REACH",
    "seed_speeds",
    "CARRY_SPACING",
    "CARRY_PERIODS",
    "MAX_JUMPS",
    "ENVELOPE_FIELDS",
    "vary",
    "check_parameter",
    "parameter_study",
    "compare_systems",
    "study_frame",
    "load_effect",
    "highest_load_positions",
    "above_formula",
    "backlash_study",
    "backlash_effect",
]
