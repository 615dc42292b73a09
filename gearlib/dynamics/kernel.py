"""The period map, compiled: one mesh period of exact substeps, contact switches and the Jacobian.

A separating orbit is found by Newton on the period map, and each map is
``n m`` substeps (121 intervals x a few substeps for the report's system),
each a 7 x 7 matrix-vector product, a contact test and, every substep, a
7 x 7 product for the Jacobian.  In Python that loop costs about a
millisecond a period, all of it interpreter overhead; compiled with numba
it costs a few microseconds, so sweeps that separate cost little more than
those that do not.

The arithmetic is that of :mod:`gearlib.dynamics.contact`: the state is
advanced by the exact propagator of each substep's contact mode; a substep
that ends in another mode is split at each threshold it crosses (a pair's
separation or the back side), in order, each crossing located from the
Hermite cubic of the deflection and refined by Newton steps on the Taylor
series of the exact solution (bisection on the exact solution if that
fails), and the Jacobian is carried across the switch by the saltation
matrix.  Propagators of a contact case the caller has not supplied, and the
part-substep propagators of a switch, are matrix exponentials
(:func:`_expm`: balancing, then scaling and squaring of a Taylor series);
where no Jacobian is formed a switch advances only the state
(:func:`_exponential_action`).

Around the period map, the rest of a solve that runs once per period or
per speed is compiled too, because with relieved teeth nearly every speed
of a sweep needs it (a relieved pair lets go and touches again each
period): Newton's method on the period map with its line search
(:func:`shoot`), the static-mode propagators of a speed from the system's
eigenbasis (:func:`fill_modal_propagators`), and the forces and response
fields of the recorded period (:func:`recorded_forces`,
:func:`response_fields`).

Every function here is pure and takes only numpy arrays and numbers, so
that numba compiles it once and caches the machine code beside this file.
"""

from __future__ import annotations

import cmath
import math

import numpy as np
from numba import njit

from .contact import BACK_SIDE, X, mode_beyond, mode_of, pair_force, threshold_between


@njit(cache=True)
def _matvec(a, z, out):
    """``out = a z`` of a 7 x 7 matrix and a 7-vector (``out`` not ``z``); written out, the sums in the order of a loop over k."""
    z0, z1, z2, z3, z4, z5, z6 = z[0], z[1], z[2], z[3], z[4], z[5], z[6]
    for i in range(7):
        out[i] = a[i, 0] * z0 + a[i, 1] * z1 + a[i, 2] * z2 + a[i, 3] * z3 + a[i, 4] * z4 + a[i, 5] * z5 + a[i, 6] * z6


@njit(cache=True)
def _matmul(a, b):
    """``a b`` of 7 x 7 matrices, in a new array."""
    out = np.empty((7, 7))
    _matmul_into(a, b, out)
    return out


@njit(cache=True)
def _augmented_product(a, b, out):
    """``out = a b`` of augmented 7 x 7 maps (last row ``[0, ..., 0, 1]``), in place: rows 0-5 formed, row 6 of ``out`` kept.

    The last row of ``b`` is taken as ``[0, ..., 0, 1]``: the terms it adds
    are exact zeros (and ``a[i, 6]`` last, as in :func:`_matmul`), a quarter
    of the product's work.
    """
    for i in range(6):
        a0, a1, a2, a3, a4, a5 = a[i, 0], a[i, 1], a[i, 2], a[i, 3], a[i, 4], a[i, 5]
        for j in range(7):  # written out (a third faster than a loop over k), the sums in the same order
            out[i, j] = a0 * b[0, j] + a1 * b[1, j] + a2 * b[2, j] + a3 * b[3, j] + a4 * b[4, j] + a5 * b[5, j]
        out[i, 6] += a[i, 6]


@njit(cache=True)
def _matmul_into(a, b, out):
    """``out = a b`` of square matrices (7 x 7, or the 6 x 6 state block), without allocating (``out`` must be neither ``a`` nor ``b``)."""
    size = a.shape[0]
    for i in range(size):
        for j in range(size):
            s = 0.0
            for k in range(size):
                s += a[i, k] * b[k, j]
            out[i, j] = s


@njit(cache=True)
def _balancing(a):
    """Powers of two ``d`` that balance ``a`` (7 x 7): ``d_j a_ij / d_i`` has rows and columns of like size.

    The Parlett-Reinsch iteration (as LAPACK's ``dgebal`` without
    permutations), on the 1-norms of the off-diagonal parts.  The solver's
    generators mix deflections [m] and their rates [m/s]: entries range
    from 1 to 1e10 [1/s^2], so the 1-norm of ``A dt`` is some 1e5 times its
    spectral radius; balanced, the two are alike, and the exponential needs
    no squarings and few Taylor terms.  Powers of two make the similarity
    exact in floating point.
    """
    b = a.copy()
    d = np.ones(7)
    for _ in range(40):
        done = True
        for i in range(7):
            c = 0.0
            r = 0.0
            for j in range(7):
                if j != i:
                    c += abs(b[j, i])
                    r += abs(b[i, j])
            if c == 0.0 or r == 0.0:
                continue
            total = c + r
            f = 1.0
            while c < r / 2.0:
                f *= 2.0
                c *= 4.0
            while c > r * 2.0:
                f /= 2.0
                c /= 4.0
            if (c + r) / f < 0.95 * total:
                done = False
                d[i] *= f
                for j in range(7):
                    b[i, j] /= f
                    b[j, i] *= f
        if done:
            break
    return d


TAYLOR_ERROR = 2.0**-56
"""Truncation error of the exponential's Taylor series, relative to its norm bound (below double rounding). [-]"""


@njit(cache=True)
def generator_balancing(a):
    """:func:`_balancing` of a generator; no scaling (ones) if it has a non-finite entry.

    Parameters
    ----------
    a : ndarray, shape (7, 7)
        An augmented generator of the system (C-ordered). [1/s]

    Returns
    -------
    ndarray, shape (7,)
        Powers of two ``d``: ``d_j a_ij / d_i`` is balanced. [-]
    """
    for i in range(7):
        for j in range(7):
            if not math.isfinite(a[i, j]):
                return np.ones(7)
    return _balancing(a)


@njit(cache=True)
def _balanced_norm(a, d):
    """The 1-norm of ``a`` balanced by ``d`` (:func:`_balancing`): ``max_j sum_i |a_ij d_j / d_i|``. [-]"""
    norm = 0.0
    for j in range(7):
        column = 0.0
        for i in range(7):
            column += abs(a[i, j] * d[j] / d[i])
        norm = max(norm, column)
    return norm


@njit(cache=True)
def _expm(a):
    """``exp(a)`` of a 7 x 7 matrix: balanced (:func:`_balancing`), then :func:`_expm_balanced`.

    A matrix with a non-finite entry gives NaN (the solver's finiteness
    check names the inputs).
    """
    for i in range(7):
        for j in range(7):
            if not math.isfinite(a[i, j]):  # an overflowed generator: the caller's finiteness check reports it
                return np.full((7, 7), np.nan)
    return _expm_balanced(a, _balancing(a))


@njit(cache=True)
def _expm_balanced(a, d):
    """``exp(a)`` of a 7 x 7 matrix with balancing ``d``: a Taylor series of ``b / 2^s`` (``b = D^-1 a D``,
    ``||b / 2^s||_1 <= 1/2``), squared ``s`` times, and ``D exp(b) D^-1``.

    The series is cut where its remainder bound ``theta^(q+1) / (q+1)!``
    (``theta`` the scaled 1-norm, at most 1/2) falls below
    :data:`TAYLOR_ERROR`: at most 15 terms, and 7-9 for the solver's
    substeps.  Any balancing gives the same exponential; a good one (of
    this or a like matrix, e.g. another generator of the same system)
    makes it cheaper and more accurate.
    """
    b = np.empty((7, 7))
    for i in range(7):
        for j in range(7):
            b[i, j] = a[i, j] * d[j] / d[i]
    norm = _balanced_norm(a, d)
    if not math.isfinite(norm):  # an overflowed generator: the caller's finiteness check reports it
        return np.full((7, 7), np.nan)
    squarings = 0
    if norm > 0.5:
        squarings = int(math.ceil(math.log2(norm / 0.5)))
    theta = norm / (2.0 ** squarings)
    for i in range(7):
        for j in range(7):
            b[i, j] /= 2.0 ** squarings
    result = np.eye(7)
    term = np.eye(7)
    spare = np.empty((7, 7))
    bound = theta
    for k in range(1, 30):
        _matmul_into(term, b, spare)
        for i in range(7):
            for j in range(7):
                term[i, j] = spare[i, j] / k
                result[i, j] += term[i, j]
        bound *= theta / (k + 1)
        if bound <= TAYLOR_ERROR:
            break
    for _ in range(squarings):
        _matmul_into(result, result, spare)
        result, spare = spare, result
    for i in range(7):
        for j in range(7):
            result[i, j] *= d[i] / d[j]
    return result


ACTION_NORM = 1.0
"""Largest balanced 1-norm of ``A t`` for which :func:`_exponential_action` sums the Taylor series of
``exp(A t) z`` directly (matrix-vector products); beyond it the matrix exponential is formed. [-]"""


@njit(cache=True)
def _exponential_action(a, t, z, d, out):
    """``out = exp(a t) z`` (7 x 7 ``a``, duration ``t``, balancing ``d`` of :func:`_balancing`).

    Where the balanced norm ``theta`` of ``a t`` is at most
    :data:`ACTION_NORM`, the Taylor series ``sum_k (a t)^k z / k!`` is
    summed until its remainder bound ``theta^(q+1) / (q+1)!`` falls below
    :data:`TAYLOR_ERROR` (relative to the balanced size of ``z``): a dozen
    matrix-vector products instead of the matrix exponential's dozen
    matrix products.  Otherwise :func:`_expm_balanced` times ``z``.
    """
    theta = _balanced_norm(a, d) * t
    if not theta <= ACTION_NORM:
        _matvec(_expm_balanced(a * t, d), z, out)
        return
    term, following = z.copy(), np.empty(7)
    out[:] = z
    bound = theta
    for k in range(1, 40):
        _matvec(a, term, following)
        for i in range(7):
            term[i] = following[i] * t / k
            out[i] += term[i]
        bound *= theta / (k + 1)
        if bound <= TAYLOR_ERROR:
            break


@njit(cache=True)
def _cubic(a, b, c, d, s):
    return ((a * s + b) * s + c) * s + d


@njit(cache=True)
def _first_root_in_unit_interval(a, b, c, d, fallback):
    """The smallest root in [0, 1] of ``a s^3 + b s^2 + c s + d``, or ``fallback``.

    The cubic's critical points split [0, 1] into monotone pieces; the first
    piece whose ends change sign holds the root, found by bisection-safeguarded
    Newton steps (the exact solution refines it next).
    """
    knots = np.empty(4)
    count = 1
    knots[0] = 0.0
    disc = b * b - 3.0 * a * c
    if a != 0.0 and disc >= 0.0:
        r = math.sqrt(disc)
        t1, t2 = (-b - r) / (3.0 * a), (-b + r) / (3.0 * a)
        lo_t, hi_t = min(t1, t2), max(t1, t2)
        if 0.0 < lo_t < 1.0:
            knots[count] = lo_t
            count += 1
        if 0.0 < hi_t < 1.0:
            knots[count] = hi_t
            count += 1
    elif a == 0.0 and b != 0.0 and 0.0 < -c / (2.0 * b) < 1.0:
        knots[count] = -c / (2.0 * b)
        count += 1
    knots[count] = 1.0
    count += 1
    for piece in range(count - 1):
        lo, hi = knots[piece], knots[piece + 1]
        p_lo, p_hi = _cubic(a, b, c, d, lo), _cubic(a, b, c, d, hi)
        if p_lo == 0.0:
            return lo
        if p_lo * p_hi > 0.0:
            continue
        s = lo if p_hi == p_lo else lo - p_lo * (hi - lo) / (p_hi - p_lo)
        for _ in range(30):
            value = _cubic(a, b, c, d, s)
            if value == 0.0:
                break
            if (value > 0.0) == (p_lo > 0.0):
                lo = s
            else:
                hi = s
            slope = (3.0 * a * s + 2.0 * b) * s + c
            step = s - value / slope if slope != 0.0 else 0.5 * (lo + hi)
            s = step if lo < step < hi else 0.5 * (lo + hi)
            if hi - lo < 1e-14:
                break
        return s
    return fallback


MAX_CROSSINGS_PER_SUBSTEP = 8
"""Most threshold crossings resolved within one substep (two a pair and the back side, for three pairs). [-]"""


@njit(cache=True)
def _crossing(generator0, z, z_end, dt, target, taylor_terms, refinements, exponential_cost, balance, with_matrix):
    """Where in a substep of ``dt`` [s] from ``z`` the deflection first reaches ``target`` [m] under ``generator0``.

    ``z_end`` is the end state of the substep without the switch.  The
    instant is located from the Hermite cubic of the deflection, refined by
    Newton steps on the Taylor series of the exact solution (bisection on
    the exact solution if that fails).  Returns the instant ``tau`` [s],
    ``exp(generator0 tau)`` (the identity unless ``with_matrix``: a period
    map without its Jacobian needs only the state), the state there and
    the work done, in substep equivalents (one per Newton refinement,
    ``exponential_cost`` per matrix exponential).  ``balance`` is a
    balancing of the system's generators (:func:`_balancing`).
    """
    x0, x1 = z[X] - target, z_end[X] - target
    v0, v1 = z[3 + X] * dt, z_end[3 + X] * dt
    a, b, c, d = 2 * x0 - 2 * x1 + v0 + v1, -3 * x0 + 3 * x1 - 2 * v0 - v1, v0, x0
    tau = dt * _first_root_in_unit_interval(a, b, c, d, x0 / (x0 - x1) if x0 != x1 else 0.5)
    tolerance = 1e-12 * max(abs(x0), abs(x1), abs(target), 1e-300)
    # The Taylor series of x(tau) and x'(tau) from the Krylov vectors A^k z.
    x_terms, v_terms = np.empty(taylor_terms), np.empty(taylor_terms)
    vector, following = z.copy(), np.empty(7)
    factorial = 1.0
    for k in range(taylor_terms):
        if k > 0:
            factorial *= k
            _matvec(generator0, vector, following)
            vector[:] = following
        x_terms[k], v_terms[k] = vector[X] / factorial, vector[3 + X] / factorial
    work = 0
    error = 0.0
    for iteration in range(refinements + 1):
        x, v, power = 0.0, 0.0, 1.0
        for k in range(taylor_terms):
            x += x_terms[k] * power
            v += v_terms[k] * power
            power *= tau
        error = x - target
        if iteration == refinements or abs(error) <= tolerance or v == 0.0:
            break
        work += 1
        tau = min(max(tau - error / v, 0.0), dt)
    if abs(error) > 1e-6 * max(abs(x0), abs(x1)):  # grazing or a poor start: bisect on the exact solution
        lo, hi = 0.0, dt
        side = x0 if x0 != 0.0 else -x1
        trial = np.empty(7)
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            _exponential_action(generator0, mid, z, balance, trial)
            work += exponential_cost
            if (trial[X] - target) * side > 0.0:
                lo = mid
            else:
                hi = mid
        tau = hi
    z_star = np.empty(7)
    if not with_matrix:
        _exponential_action(generator0, tau, z, balance, z_star)
        return tau, np.eye(7), z_star, work + exponential_cost
    e1 = _expm_balanced(generator0 * tau, balance)
    _matvec(e1, z, z_star)
    return tau, e1, z_star, work + exponential_cost


@njit(cache=True)
def _switching_step(generators, thresholds, backlash, mode, z, z_end, dt, taylor_terms, refinements, exponential_cost, balance, jacobian):
    """A substep in which the contact mode changes: split it at each threshold crossed, in order.

    ``generators`` (modes, 7, 7) and ``thresholds`` (P,) are the interval's;
    ``z_end`` is the end state without a switch, in mode ``mode``.  The
    substep is split at the first threshold between ``mode`` and the end's
    mode (:func:`_crossing`); the state crosses into the mode on the far
    side of that threshold (past every pair whose separation equals it),
    the rest of the substep is advanced in the new mode, and if that ends in
    yet another mode the rest is split again, at most
    :data:`MAX_CROSSINGS_PER_SUBSTEP` times (then the state is kept as it
    is and the next substep starts in its mode).  The Jacobian carries the
    saltation matrix ``S = I + (f+ - f-) e_x^T / x'`` of each switch.

    Returns the end state, the substep's Jacobian (the identity without
    ``jacobian``: then only the state is advanced, by matrix-vector
    products) and the work done, in substep equivalents.  ``balance`` is a
    balancing of the system's generators (:func:`_balancing`).
    """
    jac = np.eye(7)
    current, start, end = mode, z.copy(), z_end.copy()
    remaining = dt
    work = 0
    propagator = np.eye(7)  # of the last piece, applied after the loop
    for _ in range(MAX_CROSSINGS_PER_SUBSTEP):
        end_mode = mode_of(end[X], thresholds, backlash)
        if end_mode == current or remaining <= 0.0:
            break
        rising = end_mode > current
        target = threshold_between(current if rising else current - 1, thresholds, backlash)
        tau, e1, z_star, cost = _crossing(generators[current], start, end, remaining, target, taylor_terms, refinements,
                                          exponential_cost, balance, jacobian)
        work += cost
        following = mode_beyond(target, rising, thresholds, backlash)
        if jacobian:
            velocity = z_star[3 + X]
            salt = np.eye(7)
            if abs(velocity) > 0.0:
                jump = np.empty(7)
                _matvec(generators[following] - generators[current], z_star, jump)
                for i in range(7):
                    salt[i, X] += jump[i] / velocity
            jac = _matmul(salt, _matmul(e1, jac))
        current, start, remaining = following, z_star, remaining - tau
        work += exponential_cost
        if jacobian:
            propagator = _expm_balanced(generators[current] * remaining, balance)
            _matvec(propagator, start, end)
        else:
            _exponential_action(generators[current], remaining, start, balance, end)
    if not jacobian:
        return end, jac, work
    return end, _matmul(propagator, jac), work


@njit(cache=True)
def period_map(z0, tables, ready, generators, balance, thresholds, schedule, m, dt, backlash, linear_only, jacobian, record,
               states, modes, end_states, taylor_terms, refinements, exponential_cost):
    """Advance one mesh period of ``n`` intervals x ``m`` substeps.

    Parameters
    ----------
    z0 : ndarray, shape (7,)
        Start state ``[y, y', 1]``.
    tables : ndarray, shape (modes, n, 7, 7)
        Substep propagators of each contact mode and interval; filled here
        (from ``generators``) where ``ready`` is False, and marked ready.
    ready : ndarray of bool, shape (modes, n)
    generators : ndarray, shape (modes, n, 7, 7)
        The augmented generators of each contact mode (``P + 2`` of them,
        :mod:`gearlib.dynamics.contact`). [1/s]
    balance : ndarray, shape (7,)
        A balancing of the generators (:func:`generator_balancing`): one
        serves them all (the same units, entries of like sizes), for the
        exponentials of the tables filled here and of the switches.
    thresholds : ndarray, shape (n, P)
        Each interval's separations of the pairs in mesh, ascending, ``+inf``
        for the pairs out of mesh. [m]
    schedule : ndarray of int, shape (n,)
        The mode of each interval when ``linear_only``.
    m : int
        Substeps per interval.
    dt : float
        Substep duration. [s]
    backlash : float
        Backlash along the line of action. [m]
    linear_only, jacobian, record : bool
        Keep each interval in its ``schedule`` mode throughout; form the
        Jacobian; write ``states``/``modes`` at every substep start and
        ``end_states`` at every interval end.
    states : ndarray, shape (n m, 7); modes : ndarray of int, shape (n m,);
    end_states : ndarray, shape (n, 7)
        Outputs of ``record`` (untouched otherwise).
    taylor_terms, refinements : int
        Terms of the switch's Taylor series and its Newton refinements.
    exponential_cost : int
        Work of one matrix exponential, in substep equivalents.

    Returns
    -------
    z_end : ndarray, shape (7,)
    jac : ndarray, shape (7, 7)
        ``d z_end / d z0`` (the identity when ``jacobian`` is False).
    work : int
        Substep equivalents spent on switches (beyond the ``n m`` substeps).
    """
    n = tables.shape[1]
    z = z0.copy()
    z_next = np.empty(7)
    jac = np.eye(7)
    spare = np.eye(7)  # the Jacobian's next value (both keep the augmented last row)
    work = 0
    sample = 0
    for j in range(n):
        for _ in range(m):
            mode = schedule[j] if linear_only else mode_of(z[X], thresholds[j], backlash)
            if record:
                states[sample] = z
                modes[sample] = mode
            sample += 1
            if not ready[mode, j]:
                tables[mode, j] = _expm_balanced(generators[mode, j] * dt, balance)
                ready[mode, j] = True
                work += exponential_cost
            e = tables[mode, j]
            _matvec(e, z, z_next)
            if not linear_only and mode_of(z_next[X], thresholds[j], backlash) != mode:
                z_next, e, cost = _switching_step(generators[:, j], thresholds[j], backlash, mode, z, z_next, dt,
                                                  taylor_terms, refinements, exponential_cost, balance, jacobian)
                work += cost
            if jacobian:
                _augmented_product(e, jac, spare)
                jac, spare = spare, jac
            z[:] = z_next
        if record:
            end_states[j] = z
    return z, jac, work


@njit(cache=True)
def _residual_size(z_end, z, scale):
    """``max |z_end - z| / scale`` over the six state entries; NaN if any is (as ``np.max``). [-]"""
    size = 0.0
    for i in range(6):
        value = abs(z_end[i] - z[i]) / scale[i]
        if math.isnan(value):
            return math.nan
        size = max(size, value)
    return size


@njit(cache=True)
def _newton_step(jac, z_end, z):
    """The Newton step ``s`` of the period map: ``(J - I) s = -(z_end - z)`` over the six state entries.

    Gaussian elimination with partial pivoting; where ``J - I`` is exactly
    singular (a pivot of zero, as LAPACK's ``dgesv`` reports it) the
    minimum-norm least-squares step (``np.linalg.lstsq``, singular values
    below ``6 eps`` of the largest dropped, as numpy's default): see
    :func:`gearlib.dynamics.periodic.solve_or_least_squares`.  A non-finite
    ``J`` or residual (an overflow) gives a NaN step.
    """
    a = np.empty((6, 6))
    b = np.empty(6)
    for i in range(6):
        for j in range(6):
            a[i, j] = jac[i, j]
        a[i, i] -= 1.0
        b[i] = z[i] - z_end[i]
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):  # an overflowed period map: a NaN step, which no
        return np.full(6, np.nan)                                  # line search accepts (the caller then reports it)
    lu, rhs = a.copy(), b.copy()
    for column in range(6):
        pivot = column
        for row in range(column + 1, 6):
            if abs(lu[row, column]) > abs(lu[pivot, column]):
                pivot = row
        if lu[pivot, column] == 0.0:
            return np.linalg.lstsq(a, b, rcond=6 * 2.220446049250313e-16)[0]
        if pivot != column:
            for j in range(6):
                lu[column, j], lu[pivot, j] = lu[pivot, j], lu[column, j]
            rhs[column], rhs[pivot] = rhs[pivot], rhs[column]
        for row in range(column + 1, 6):
            factor = lu[row, column] / lu[column, column]
            for j in range(column, 6):
                lu[row, j] -= factor * lu[column, j]
            rhs[row] -= factor * rhs[column]
    step = np.empty(6)
    for row in range(5, -1, -1):
        total = rhs[row]
        for j in range(row + 1, 6):
            total -= lu[row, j] * step[j]
        step[row] = total / lu[row, row]
    return step


@njit(cache=True)
def shoot(z_start, tables, ready, generators, balance, thresholds, schedule, m, dt, backlash, scale, tolerance, accepted,
          max_iterations, settling_periods, halvings, stagnation_factor, stagnation_iterations, work, budget,
          taylor_terms, refinements, exponential_cost):
    """Settle, then Newton's method with a backtracking line search on the period map, from ``z_start``.

    The compiled loop of :func:`gearlib.dynamics.periodic._shoot` (whose
    docstring gives the method): ``settling_periods`` periods of plain time
    stepping, then Newton steps on the periodicity residual
    ``max |z(T) - z(0)| / scale`` (saltation-corrected Jacobian of
    :func:`period_map`), each with up to ``halvings`` trial steps (the full
    step, then halved), until the residual is below ``tolerance``; no
    progress (not below ``stagnation_factor`` times the best) for
    ``stagnation_iterations`` steps, or a line search that fails, ends the
    search, converged if below ``accepted``.

    Each period costs ``n m`` substeps plus the switches' work (substep
    equivalents, as :func:`period_map` counts it), charged to ``work``;
    before going past ``budget`` the search stops, with ``capped`` set.

    Parameters
    ----------
    z_start : ndarray, shape (7,)
        The start ``[y, y', 1]``. [m, m/s, -]
    tables, ready, generators, balance, thresholds, schedule, m, dt, backlash
        As :func:`period_map`'s.
    scale : ndarray, shape (7,)
        Magnitudes of ``y`` and ``y'`` for the residual. [m, m/s]
    tolerance, accepted : float
        Residual that ends the search converged, and the larger one accepted when it stops early. [-]
    max_iterations, settling_periods, halvings : int
        Limit of Newton steps, periods of plain time stepping first, trial steps of a line search.
    stagnation_factor : float
        A step makes progress when the residual falls below this times the best so far. [-]
    stagnation_iterations : int
        Steps without progress that end the search.
    work : int
        The account so far. [substeps]
    budget : float
        Most substeps the whole solve may advance.
    taylor_terms, refinements, exponential_cost : int
        As :func:`period_map`'s.

    Returns
    -------
    z0 : ndarray, shape (7,)
        The last iterate (the periodic state when ``converged``).
    iterations : int
        Newton iterations (1 when the start is already periodic).
    converged : bool
    capped : bool
        The work budget stopped the search (the other outputs are then incomplete).
    z_end, jac : ndarray
        The period map from ``z0``: end state (7,) and Jacobian (7, 7).
    states, modes, end_states : ndarray
        Its recording (as :func:`period_map` writes it with ``record``).
    work : int
        The account after the search. [substeps]
    periods : int
        Mesh periods advanced.
    """
    n = tables.shape[1]
    unrecorded_states, unrecorded_modes, unrecorded_ends = np.empty((0, 7)), np.empty(0, dtype=np.int64), np.empty((0, 7))
    states, modes, end_states = np.empty((n * m, 7)), np.empty(n * m, dtype=np.int64), np.empty((n, 7))
    trial_states, trial_modes, trial_ends = np.empty((n * m, 7)), np.empty(n * m, dtype=np.int64), np.empty((n, 7))
    account = np.array([work, 0])  # substeps charged, periods advanced

    def advanced(z, jacobian, record, states, modes, end_states):
        """One period from ``z``, charged to ``account``: ``(z_end, jac, capped)`` (capped: the budget stopped it)."""
        if account[0] + n * m > budget:
            return z, np.eye(7), True
        account[0] += n * m
        account[1] += 1
        z_end, jac, cost = period_map(z, tables, ready, generators, balance, thresholds, schedule, m, dt, backlash, False,
                                      jacobian, record, states, modes, end_states, taylor_terms, refinements, exponential_cost)
        if account[0] + cost > budget:
            return z_end, jac, True
        account[0] += cost
        return z_end, jac, False

    z = z_start.copy()
    for _ in range(settling_periods):
        z, _, capped = advanced(z, False, False, unrecorded_states, unrecorded_modes, unrecorded_ends)
        if capped:
            return z, 0, False, True, z, np.eye(7), states, modes, end_states, account[0], account[1]
    z[6] = 1.0
    z_end, jac, capped = advanced(z, True, True, states, modes, end_states)
    if capped:
        return z, 0, False, True, z_end, jac, states, modes, end_states, account[0], account[1]
    size = _residual_size(z_end, z, scale)
    best, stalled = size, 0
    for iteration in range(1, max_iterations + 1):
        if size < tolerance:
            return z, iteration, True, False, z_end, jac, states, modes, end_states, account[0], account[1]
        if size < stagnation_factor * best:
            best, stalled = size, 0
        else:
            stalled += 1
            if stalled >= stagnation_iterations:
                return z, iteration, size < accepted, False, z_end, jac, states, modes, end_states, account[0], account[1]
        step = _newton_step(jac, z_end, z)
        factor = 1.0
        improved = False
        for _ in range(halvings):
            trial = z.copy()
            for i in range(6):
                trial[i] += factor * step[i]
            trial_end, trial_jac, capped = advanced(trial, True, True, trial_states, trial_modes, trial_ends)
            if capped:
                return z, iteration, False, True, z_end, jac, states, modes, end_states, account[0], account[1]
            trial_size = _residual_size(trial_end, trial, scale)
            if trial_size < size:
                improved = True
                break
            factor *= 0.5
        if not improved:
            # Not even the smallest trial step lowers the residual: see periodic._shoot.
            return z, iteration, size < accepted, False, z_end, jac, states, modes, end_states, account[0], account[1]
        z, z_end, jac, size = trial, trial_end, trial_jac, trial_size
        states, trial_states = trial_states, states
        modes, trial_modes = trial_modes, modes
        end_states, trial_ends = trial_ends, end_states
    return z, max_iterations, size < tolerance, False, z_end, jac, states, modes, end_states, account[0], account[1]


@njit(cache=True)
def fill_modal_propagators(tables, ready, schedule, rates, columns, even_rows, odd_rows, dt):
    """Each interval's substep propagator in its static mode from its eigenbasis, in place, marked in ``ready``:
    ``tables[schedule[j], j] = sum_r Re(g c) e^T + Im(g c) o^T`` with ``g = exp(rates[j, r] dt)``,
    ``c = columns[j, r]``, ``e = even_rows[j, r]`` and ``o = odd_rows[j, r]``.

    That sum is ``Re(V_j diag(exp(lambda_j dt)) V_j^-1)`` with each pair
    of conjugate eigenvalues (and eigenvectors) taken once, as
    :attr:`gearlib.dynamics.preparation.ContactEigenbasis.conjugate_terms`
    gives them: ``rates`` (n, R) complex [1/s], ``columns`` (n, R, 7)
    complex, ``even_rows`` and ``odd_rows`` (n, R, 7) real; ``dt`` the
    substep [s].  A pair costs what one complex term does, so this is about
    half the arithmetic of the whole complex product, for all ``n``
    intervals at once and without numpy's per-call overhead on 7 x 7 blocks.
    """
    for j in range(schedule.size):
        out = tables[schedule[j], j]
        out[:, :] = 0.0
        for r in range(rates.shape[1]):
            g = cmath.exp(rates[j, r] * dt)
            for a in range(7):
                scaled = g * columns[j, r, a]
                for b in range(7):
                    out[a, b] += scaled.real * even_rows[j, r, b] + scaled.imag * odd_rows[j, r, b]
        ready[schedule[j], j] = True


# ---------------------------------------------------------------------------
# One recorded period's forces and response fields (one pass over the samples)
# ---------------------------------------------------------------------------


@njit(cache=True)
def recorded_forces(states, end_states, stiffness, damping, separation, backlash, m):
    """The mesh force at every substep start and each pair's force at each interval end of a recorded period.

    Parameters
    ----------
    states : ndarray, shape (n m, 7)
        The state at every substep start. [m, m/s, -]
    end_states : ndarray, shape (n, 7)
        The state at each interval end (before the stiffness steps).
    stiffness, damping, separation : ndarray, shape (P, n)
        Each pair's ``k_i`` [N/m], ``c_i`` [N s/m] and ``e_i`` [m] in each interval.
    backlash : float
        ``B_h``. [m]
    m : int
        Substeps per interval.

    Returns
    -------
    loads : ndarray, shape (n m,)
        The mesh force, the pairs' forces summed as numpy's ``sum(axis=0)`` does (from zero, pair by pair). [N]
    end_pair_loads : ndarray, shape (P, n)
        Each pair's force at each interval end, with the interval's own law. [N]
    """
    pairs, n = stiffness.shape
    loads = np.empty(n * m)
    end_pair_loads = np.empty((pairs, n))
    for j in range(n):
        for k in range(m):
            s = j * m + k
            total = 0.0
            for i in range(pairs):
                total += pair_force(states[s, X], states[s, 3 + X], stiffness[i, j], damping[i, j], separation[i, j], backlash)
            loads[s] = total
        for i in range(pairs):
            end_pair_loads[i, j] = pair_force(end_states[j, X], end_states[j, 3 + X], stiffness[i, j], damping[i, j], separation[i, j],
                                               backlash)
    return loads, end_pair_loads


@njit(cache=True)
def response_fields(states, modes, loads, end_pair_loads, thresholds, separation, follow_tooth, tooth_b, m, dt):
    """The fields of one :class:`gearlib.dynamics.DynamicResponse` from its recorded period, in one pass.

    Parameters
    ----------
    states : ndarray, shape (n m, 7)
        The state at every substep start (column ``X`` is the deflection). [m, m/s, -]
    modes : ndarray of int, shape (n m,)
        The contact mode at every substep start.
    loads : ndarray, shape (n m,)
        The mesh force at every substep start. [N]
    end_pair_loads : ndarray, shape (P, n)
        Each pair's force at each interval end. [N]
    thresholds : ndarray, shape (n, P)
        Each interval's mode thresholds, ascending (column 0: the smallest separation). [m]
    separation : ndarray, shape (P, n)
        Each pair's ``e_i`` in each interval. [m]
    follow_tooth : bool
        Whether to follow one tooth pair over its engagement (pair a, then pair b in ``tooth_b``).
    tooth_b : ndarray of int, shape (b,)
        The intervals in which pair b continues the followed tooth's engagement.
    m : int
        Substeps per interval.
    dt : float
        The substep. [s]

    Returns
    -------
    dynamic_load : ndarray, shape (n,)
        The pairs' interval-end forces summed (from zero, pair by pair). [N]
    apart : ndarray of bool, shape (n,)
        Intervals with ``x`` at or below the smallest separation at a substep.
    tooth_load : ndarray, shape (n + b,), or (0,) without ``follow_tooth``
        Pair a's interval-end forces, then pair b's in ``tooth_b``. [N]
    tooth_apart : ndarray of bool, shape (n + b,), or (0,) without ``follow_tooth``
        Likewise whether the pair lets go (``x <= e_i`` at a substep).
    largest_end, largest_sample : float
        ``dynamic_load.max()`` and ``loads.max()`` (NaN if any is NaN). [N]
    back_side : bool
        Whether any substep starts on the back side.
    time : ndarray, shape (n m,)
        Substep start times ``s dt``. [s]
    """
    pairs, n = end_pair_loads.shape
    dynamic_load = np.zeros(n)
    for i in range(pairs):
        for j in range(n):
            dynamic_load[j] += end_pair_loads[i, j]
    apart = np.zeros(n, dtype=np.bool_)
    pair_apart = np.zeros((pairs, n), dtype=np.bool_)
    for j in range(n):
        for k in range(m):
            x = states[j * m + k, X]
            if x <= thresholds[j, 0]:
                apart[j] = True
            for i in range(pairs):
                if x <= separation[i, j]:
                    pair_apart[i, j] = True
    followed = n + tooth_b.size if follow_tooth else 0
    tooth_load = np.empty(followed)
    tooth_apart = np.empty(followed, dtype=np.bool_)
    if follow_tooth:
        tooth_load[:n] = end_pair_loads[0]
        tooth_apart[:n] = pair_apart[0]
        for q in range(tooth_b.size):
            tooth_load[n + q] = end_pair_loads[1, tooth_b[q]]
            tooth_apart[n + q] = pair_apart[1, tooth_b[q]]
    back_side = False
    for s in range(modes.size):
        if modes[s] == BACK_SIDE:
            back_side = True
            break
    time = np.empty(n * m)
    for s in range(n * m):
        time[s] = s * dt
    return dynamic_load, apart, tooth_load, tooth_apart, np.max(dynamic_load), np.max(loads), back_side, time


@njit(cache=True)
def periodicity_residual(z0, z_end, jacobian, scale):
    """Whether a period map's result is finite, and its periodicity residual.

    Parameters
    ----------
    z0, z_end : ndarray, shape (7,)
        The state at the period's start and end.
    jacobian : ndarray, shape (7, 7)
        The period map's Jacobian.
    scale : ndarray, shape (7,)
        The state's scales.

    Returns
    -------
    finite : bool
        Whether ``z0``, ``z_end`` and ``jacobian`` are all finite; if not, the residual is NaN (not computed).
    residual : float
        ``max_i |z_end_i - z0_i| / scale_i`` over ``i < 6``. [-]
    """
    if not (np.all(np.isfinite(z0)) and np.all(np.isfinite(z_end)) and np.all(np.isfinite(jacobian))):
        return False, np.nan
    return True, np.max(np.abs(z_end[:6] - z0[:6]) / scale[:6])


@njit(cache=True)
def spectral_radius_bound(jacobian, squarings):
    """An upper bound of the spectral radius of ``jacobian[:6, :6]`` (the largest Floquet multiplier). [-]

    ``rho(J) <= ||B^(2^k)||_1^(2^-k)`` for ``B = D^-1 J D`` with any
    diagonal ``D`` (here :func:`_balancing`'s) and any ``k``, and the bound
    tends to ``rho(J)`` as ``k`` grows (Gelfand's formula): with ``k`` =
    ``squarings`` = 20 it exceeds ``rho`` by a factor ``kappa^(2^-20)``, about
    ``1 + 1e-5`` for an eigenvector condition ``kappa`` of 1e6.  Each
    squaring is of the matrix divided by its norm (so nothing under- or
    overflows), and its rounding enters the bound divided by ``2^k``: the
    computed bound is within some ``20 eps`` of the exact one.  A bound
    below 1 proves the orbit stable without the eigenvalues; only near or
    above 1 are they needed (:func:`gearlib.dynamics.periodic.largest_floquet_multiplier`).
    """
    a = np.zeros((7, 7))
    for i in range(6):
        for j in range(6):
            a[i, j] = jacobian[i, j]
    d = _balancing(a)  # row and column 6 are zero: left unscaled
    b, spare = np.empty((6, 6)), np.empty((6, 6))
    for i in range(6):
        for j in range(6):
            b[i, j] = jacobian[i, j] * d[j] / d[i]
    log_bound, weight = 0.0, 1.0
    for step in range(squarings + 1):
        norm = 0.0
        for j in range(6):
            column = 0.0
            for i in range(6):
                column += abs(b[i, j])
            norm = max(norm, column)
        if norm == 0.0:  # B^(2^step) = 0: nilpotent
            return 0.0
        if not math.isfinite(norm):
            return math.inf
        log_bound += weight * math.log(norm)
        if step == squarings:
            break
        for i in range(6):
            for j in range(6):
                b[i, j] /= norm
        _matmul_into(b, b, spare)
        b, spare = spare, b
        weight /= 2.0
    return math.exp(log_bound)


@njit(cache=True)
def _finite_array(values):
    for value in values:
        if not np.isfinite(value):
            return False
    return True


@njit(cache=True)
def all_finite(first, second, third):
    """Whether every value of three 1-D arrays is finite (without numpy's temporaries)."""
    return _finite_array(first) and _finite_array(second) and _finite_array(third)


def exponential(a: np.ndarray) -> np.ndarray:
    """``exp(a)`` of a 7 x 7 matrix, by the compiled :func:`_expm`. [-]"""
    return _expm(np.ascontiguousarray(a, dtype=float))


def warm_up() -> None:
    """Compile (or load from numba's cache) the compiled functions (:func:`period_map`, :func:`shoot`, the response pass) now, on a one-interval problem.

    The first compilation takes some seconds; later processes load the
    cached machine code in well under a second.  Test sessions and worker
    pools call this first, so that no timed call pays for it.
    """
    generators = np.zeros((4, 1, 7, 7))
    generators[:, 0, X, 3 + X] = 1.0
    z0 = np.zeros(7)
    z0[X], z0[3 + X], z0[6] = 1.0, -1.0, 1.0
    period_map(z0, np.zeros((4, 1, 7, 7)), np.zeros((4, 1), dtype=np.bool_), generators, np.ones(7), np.array([[0.0, 0.5]]),
               np.array([3], dtype=np.int64), 2, 1.5, 0.1, False, True, True,
               np.empty((2, 7)), np.empty(2, dtype=np.int64), np.empty((1, 7)), 18, 4, 30)
    shoot(z0, np.zeros((4, 1, 7, 7)), np.zeros((4, 1), dtype=np.bool_), generators, np.ones(7), np.array([[0.0, 0.5]]),
          np.array([3], dtype=np.int64), 2, 1.5, 0.1, np.ones(7), 1e-10, 1e-7, 2, 1, 2, 0.9, 2, 0, 1e9, 18, 4, 30)
    fill_modal_propagators(np.zeros((4, 1, 7, 7)), np.zeros((4, 1), dtype=np.bool_), np.array([3], dtype=np.int64),
                           np.ones((1, 4), dtype=complex), np.ones((1, 4, 7), dtype=complex), np.ones((1, 4, 7)), np.ones((1, 4, 7)), 1.5)
    exponential(np.zeros((7, 7)))
    states, modes, laws = np.zeros((2, 7)), np.zeros(2, dtype=np.int64), np.ones((2, 1))
    loads, ends = recorded_forces(states, np.zeros((1, 7)), laws, laws, laws, 0.1, 2)
    response_fields(states, modes, loads, ends, np.zeros((1, 2)), laws, False, np.zeros(1, dtype=np.int64), 2, 1.0)
    periodicity_residual(np.zeros(7), np.zeros(7), np.eye(7), np.ones(7))
    spectral_radius_bound(np.eye(7), 2)
    all_finite(np.zeros(2), np.zeros(2), np.zeros((2, 7))[:, X])
