"""The four-inertia torsional model and its periodic steady state (report §III.1).

Model (Eq. III.1): motor ``J_M``, pinion ``J_1``, gear ``J_2`` and load ``J_L``
on two torsional shafts, the gears coupled along the line of action by the
time-varying mesh stiffness ``K_g(t)`` and the mesh damping ``C_g``, with
friction torques on both gears and backlash.

Coordinates
-----------
The rigid-body rotation is removed by working in relative coordinates
``y = (q1, x, q2)``: the input shaft twist ``q1 = theta_M - theta_1``, the
mesh deflection ``x = R_b1 theta_1 - R_b2 theta_2`` (the report's
"relative dynamic displacement", positive when the drive flanks press), and
the output shaft twist ``q2 = theta_2 - theta_L``.  With ``D`` the map from
the four angles to ``y``, ``y'' = D J^-1 (F - C theta' - K theta)``, and the
shaft and mesh terms depend on ``y`` alone.

Torque balance
--------------
The input torque ``T_M = W R_b1`` is constant (§III.1.2).  The load torque
``T_L(t)`` fluctuates so that the mass-weighted rigid rotation has no
acceleration: ``T_M + T_f1 + (R_b1/R_b2) T_f2 - (R_b1/R_b2) T_L = 0`` at every
instant.  So the mean speed stays the nominal one, which the prescribed mesh
kinematics assume, and the load absorbs the friction torques; without
friction ``T_L = T_M R_b2 / R_b1``.

Contact cases (Eqs. III.3-III.10, pair by pair)
-----------------------------------------------
Each tooth pair ``i`` in mesh, of stiffness ``k_i`` and separation ``e_i``
(its teeth's profile deviations summed, :class:`MeshStiffnessCurve`), touches
while ``x > e_i`` and then carries ``W_i = k_i (x - e_i) + c_i x'``; the
mesh force is the sum (:mod:`gearlib.dynamics.contact`).  The mesh damping
``C_g`` (Eq. III.13) is shared in proportion to stiffness,
``c_i = C_g k_i / K_g``, so that with every pair in mesh touching the
damping is ``C_g``.  With every ``e_i = 0`` this is the report's law:
``x > 0``: ``W = K_g x + C_g x'``; ``-B_h <= x <= 0``: the teeth separate,
``W = 0``.  ``x < -B_h``: back-side contact of the whole mesh,
``W = K_g (x + B_h) + C_g x'``, a negative force.  (The printed Eq. III.9
writes ``K_g[(R_b2 theta_2 - R_b1 theta_1) - B_h]``, which has the wrong
sign for a force that pushes the pinion back.)  Friction acts only on the
drive side, each touching pair's with its own load
(:func:`pair_friction_factors`), so a relieved pair that has let go carries
none; a system given whole-mesh factors (:func:`friction_factors`) shares
the mesh force by stiffness, which is the same for perfect involutes.

Solution
--------
The mesh period is cut into the mesh cycle's ``n`` intervals (121 by
default), each with its stiffness and friction held constant, as the report
does (§III.1.2), and each interval into ``m`` substeps chosen from the
highest natural frequency.  Within a substep the equations are linear with
constant coefficients, so a matrix exponential advances them exactly.  The
period map is then affine while the contact case does not change, and the
default method finds its fixed point by one linear solve; when the teeth
separate it is piecewise affine and Newton's method on the period map
("shooting") converges on it.  The report's own iteration (average the
start and end states, repeat until Eq. III.2 holds) is offered as
``method="report"``.

Attractors
----------
Where the period-1 orbit is unstable (its largest Floquet multiplier, an
eigenvalue of the period map's Jacobian, is outside the unit circle: near a
parametric resonance), it is not what the gears do.
:func:`attractor_response` finds what they settle on: a period-k orbit
(Newton's method on the k-fold period map, with its own Floquet check) or,
failing every k, the envelope of a long recorded stretch ("not periodic");
:func:`bifurcation_type` names how the period-1 orbit lost stability (fold,
period doubling, torus), :func:`periodic_orbit` follows a period-k orbit
from a given state whatever its stability, and :func:`bifurcation_diagram`
runs the period map over a run of speeds (:mod:`gearlib.dynamics.attractor`).

Limits
------
The work of a solve is bounded, so that a system the solver cannot resolve
fails at once with a ``ValueError`` that names the parameters responsible
instead of running for hours: at most :data:`MAX_SUBSTEPS_PER_INTERVAL`
substeps per interval (a highest natural frequency far above the mesh
frequency, from a tiny inertia, a huge stiffness or a very low speed, needs
more) and at most :data:`MAX_SUBSTEP_EVALUATIONS` substeps advanced in one
call of :func:`steady_state` (intervals x substeps x mesh periods).  Every
loop of the solver has a fixed bound.  Results that are not finite raise a
``ValueError`` too.
"""

# Module settings.  They live here, in the package, and the submodules read
# them at call time as ``dynamics.NAME``, so that assigning
# ``gearlib.dynamics.NAME`` (as the error messages advise for the work caps)
# or monkeypatching it changes what the solver does.

METHODS = ("shooting", "report")
SETTLING_PERIODS = 30
"""Mesh periods of plain time stepping before Newton, from the linear orbit. [-]"""
CONTINUATION_SETTLING_PERIODS = 1
"""The same from a given ``initial_state`` (a nearby speed's orbit, in a sweep):
that start is already close, and one period carries it onto the attracting
orbit; :func:`gearlib.study.speed_sweep` retries with
:data:`RETRY_SETTLING_PERIODS` where the result is not periodic. [-]"""
RETRY_SETTLING_PERIODS = 10
STAGNATION_ITERATIONS, STAGNATION_FACTOR = 8, 0.9
"""Newton gives up when the periodicity residual has not fallen below 0.9 of its
best for 8 iterations in a row (near a jump, from a start on the other side of
it): the caller then starts afresh, instead of spending all ``max_iterations``. [-]"""
SAMPLES_PER_PERIOD_OF_HIGHEST_MODE = 20

MAX_SUBSTEPS_PER_INTERVAL = 2000
"""Most substeps per mesh interval that :meth:`GearSystem.substeps` and
``steady_state(substeps=...)`` accept. [-]

The default substeps are 20 per period of the highest natural frequency.
The presets need 14 (nasa-baseline) and 30 (metric-shifted) at 100 rpm, 276
and 595 at 5 rpm, and 1 at 20000 rpm; 2000 admits them down to about
0.7 and 1.5 rpm.  One mesh period at the cap is 121 x 2000 substeps, about
1.2 s of work.  A tiny inertia (1e-300 kg m^2) would need about 1e147, a
shaft stiffness of 1e20 N m/rad about 9e6 at 1000 rpm, a speed of
1e-300 rpm about 1e303: they raise a ValueError at once, where they used to
run for hours.  A module setting: assign a larger value to allow more.
"""

MAX_SUBSTEP_EVALUATIONS = 5_000_000
"""Most work one :func:`steady_state` call may do, in substeps advanced. [-]

Counted over every mesh period the solver evaluates (intervals x substeps
per period), each matrix exponential of a switching substep (where the
contact case changes) counting as :data:`SWITCH_EXPONENTIAL_COST`
substeps.  About 25 s at 5 us a substep (on one core; more where BLAS
threads compete for busy cores).  The largest work in the tests, benchmarks
and notebooks is 1.4e5, 1/35 of it (the report's iteration with
``max_iterations=200`` in the dynamics chapter; a shooting solve at 5 rpm
is 1.0e5, a separating one near resonance about 5e4).  A solve that would
need more raises a ValueError naming the intervals, the substeps and the
periods.  A module setting: assign a larger value to allow more.
"""

SWITCH_EXPONENTIAL_COST = 30
"""Substeps one 7 x 7 matrix exponential of a switching substep counts as in
:data:`MAX_SUBSTEP_EVALUATIONS` (scipy's ``expm`` takes about 30 times a
substep's matrix products). [-]"""

LOAD_SCALING_RANGE = (1e-3, 1e9)
"""Transmitted loads [N] solved as given.  Outside it the equations, which are
homogeneous in the load and the backlash, are solved for a load scaled by a
power of two into the range and the forces and deflections scaled back: an
astronomical load (1e100 N) would otherwise overflow or lose all precision in
the matrix exponentials.  The results inside the range are unchanged."""

TAYLOR_TERMS = 18
"""Terms of the Taylor series that locates a contact switch inside a substep. [-]

Within a substep ``|lambda| dt`` is at most about ``2 pi / 20`` (20 substeps
per period of the highest mode), so 18 terms leave a truncation error near
``0.32^19 / 19!``, far below rounding."""

LINEAR_RESIDUAL_TOLERANCE = 1e-7
"""Periodicity residual below which an in-contact orbit counts as converged:
:func:`steady_state`'s ``max(1e3 tolerance, 1e-8)`` at its default tolerance. [-]"""

MIN_PERIOD_PHASE, MAX_PERIOD_PHASE = 1e-3, 1e5
"""Range of ``max |lambda| T`` (fastest eigenvalue times the mesh period) in
which the batched linear solve is used; outside it (speeds far above every
natural frequency, where the period map is within 1e-3 of the identity and
``Phi - I`` would lose digits, or far below) each speed goes through
:func:`steady_state`'s substep solve. [-]"""

STABILITY_TOLERANCE = 1e-7
"""A periodic solution is stable when every Floquet multiplier is below
``1 + STABILITY_TOLERANCE``.  A neutral mode (a shaft of almost no
stiffness leaves the load free to turn) has a multiplier of exactly 1, which
the period map's product of propagators reproduces only to about 1e-9; an
unstable orbit near a parametric resonance has multipliers of 1.01 and more. [-]"""

MARGINAL_MULTIPLIER = 1e-6
"""Floquet multipliers within this of 1 (a mode hardly damped, e.g. a shaft of
almost no stiffness) are left to :func:`steady_state`'s substep solve, whose
stability verdict the batched modal product cannot match to the last digits. [-]"""

EIGEN_RECONSTRUCTION_TOLERANCE = 1e-10
"""Largest relative error ``|V diag(lambda) V^-1 - A| / |A|`` of an interval's
eigendecomposition for the batched linear solve to use it; beyond it (a nearly
defective generator) the solve falls back to matrix exponentials. [-]"""

ATTRACTOR_SETTLING_PERIODS = 2000
"""Most mesh periods :func:`attractor_response` iterates the period map to let the motion settle on its
attractor before it gives up on a periodic orbit.  From the static state the relieved nasa-baseline of
benchmarks/bench_pair_contact.py reaches its period-2 orbit within 1 % in 117 to 554 periods at
15200-16500 rpm, where the period-1 orbit's critical multiplier is only 1.006-1.034 in modulus. [-]"""
ATTRACTOR_CHECK_PERIODS = 20
"""Mesh periods between :func:`attractor_response`'s checks whether the motion repeats after ``k`` periods. [-]"""
ATTRACTOR_RECORDED_PERIODS = 100
"""Mesh periods :func:`attractor_response` records for a motion that is not periodic (its envelope). [-]"""
MAX_PERIOD_MULTIPLE = 8
"""Largest ``max_period_multiple`` :func:`attractor_response` accepts: orbits of up to this many mesh periods. [-]"""

# The submodules, after the settings (they import this package).
from .contact import BACK_SIDE, CONTACT, SEPARATED, X  # noqa: E402
from .system import (GearSystem, MeshStiffnessCurve, equivalent_mass, friction_factors, mesh_damping, pair_friction_factors,  # noqa: E402
                     shaft_damping, state_scales, static_state)
from .response import DynamicResponse  # noqa: E402
from .propagation import WorkCapError, linear_steady_states, one_blas_thread  # noqa: E402
from .periodic import ConvergenceWarning, steady_state, substep_steady_state  # noqa: E402
from .reference import ReferenceMotion, reference_motion, reference_response  # noqa: E402
from .attractor import (BifurcationDiagram, attractor_response, bifurcation_diagram, bifurcation_type, loaded_pairs,  # noqa: E402
                        periodic_orbit)

# The public names, in the order of the original single module (autodoc documents
# them in this order; those without a docstring are left out of the page).
__all__ = [
    "METHODS",
    "SETTLING_PERIODS",
    "CONTINUATION_SETTLING_PERIODS",
    "RETRY_SETTLING_PERIODS",
    "STAGNATION_ITERATIONS",
    "STAGNATION_FACTOR",
    "SAMPLES_PER_PERIOD_OF_HIGHEST_MODE",
    "MAX_SUBSTEPS_PER_INTERVAL",
    "MAX_SUBSTEP_EVALUATIONS",
    "SWITCH_EXPONENTIAL_COST",
    "LOAD_SCALING_RANGE",
    "ConvergenceWarning",
    "shaft_damping",
    "equivalent_mass",
    "mesh_damping",
    "MeshStiffnessCurve",
    "GearSystem",
    "friction_factors",
    "pair_friction_factors",
    "CONTACT",
    "SEPARATED",
    "BACK_SIDE",
    "X",
    "TAYLOR_TERMS",
    "LINEAR_RESIDUAL_TOLERANCE",
    "MIN_PERIOD_PHASE",
    "MAX_PERIOD_PHASE",
    "STABILITY_TOLERANCE",
    "MARGINAL_MULTIPLIER",
    "EIGEN_RECONSTRUCTION_TOLERANCE",
    "linear_steady_states",
    "DynamicResponse",
    "steady_state",
    "substep_steady_state",
    "static_state",
    "state_scales",
    "one_blas_thread",
    "WorkCapError",
    "reference_response",
    "ReferenceMotion",
    "reference_motion",
    "ATTRACTOR_SETTLING_PERIODS",
    "ATTRACTOR_CHECK_PERIODS",
    "ATTRACTOR_RECORDED_PERIODS",
    "MAX_PERIOD_MULTIPLE",
    "bifurcation_type",
    "attractor_response",
    "periodic_orbit",
    "loaded_pairs",
    "BifurcationDiagram",
    "bifurcation_diagram",
]
