"""The engine's solves compiled: a matching's Newton solve (:func:`solve_matching`, every trim)
and the transient's two flow balances, one after the other (:func:`flow_balances`), each one
kernel from Python down to the table look-ups: damped Newton-Raphson with a finite-difference
Jacobian and a backtracking line search (:func:`newton_kernel`), and a secant in one unknown
(:func:`secant_kernel`), over the compiled pass (:mod:`.pass_kernels`).

A residual returns a status (:mod:`turboshaft.jit`) beside its values: one other than OK says
a trial point left the physics' range (a negative pressure, a temperature beyond the gas
tables), and the line search treats it as "too far" and shortens the step.

The solvers call the engine's residuals by name (:func:`matching_residual`,
:func:`flow_residual`) rather than taking one as an argument: Numba passes a kernel argument
as a function pointer, and a kernel holding one cannot be cached — every process would compile
the solves again, 15 s here. :mod:`.solver` turns their outcomes into result objects.

Why one file of some 310 lines: for that reason the Newton, its Jacobian and the secant must
sit with the residuals they call, and the three solves built on them (a trim's, the fuel step's,
the transient's) are a few lines each.
"""

from __future__ import annotations

import math

import numpy as np

from turboshaft.engine import constants as k
from turboshaft.engine.pass_kernels import (
    B_RPT,
    F_RGG,
    NB,
    NF,
    back_kernel,
    front_kernel,
    gas_path_kernel,
    state_kernel,
)
from turboshaft.engine.solver import (
    CONVERGED,
    LEFT_RANGE,
    LINE_SEARCH,
    NOT_CONVERGED,
    START_INVALID,
    ZERO_SLOPE,
    _direction,
    _max_abs,
)
from turboshaft.jit import OK, TRIAL_POINT, kernel

#: a transient's secant solves: the unknowns' typical magnitudes (Ps3/P2, P44/P41) and the
#: iteration limit
FLOW_TYPICAL = (10.0, 0.25)
FLOW_MAX_ITER = 30


@kernel
def matching_residual(args, x, r):
    """The residuals of one matching at its free unknowns ``x`` into ``r``: ``args`` as
    :func:`solve_matching` packs them."""
    maps, gas, hl, T2, p2, p0, base, slots, pick, np_pct, load_power, gg_excess, T_metal, guess, f, b, rf, v = args
    for i in range(len(base)):
        v[i] = base[i]
    for i in range(len(slots)):
        v[slots[i]] = x[i]
    status = gas_path_kernel(maps, gas, hl, T2, p2, p0, v[0], v[1], v[2], v[3], np_pct, load_power, gg_excess,
                             T_metal, guess, f, b, rf)
    if status != OK:
        return status
    for i in range(len(pick)):
        r[i] = rf[pick[i]]
    return OK


@kernel
def fd_jacobian_kernel(args, x, r0, steps, J, scratch):
    """Forward differences of :func:`matching_residual` at ``x`` (residuals ``r0`` there) with ``steps`` into ``J``;
    a status (the first failed evaluation's)."""
    n = len(x)
    for j in range(n):
        xp = x.copy()
        xp[j] += steps[j]
        status = matching_residual(args, xp, scratch)
        if status != OK:
            return status
        for i in range(len(r0)):
            J[i, j] = (scratch[i] - r0[i]) / steps[j]
    return OK


@kernel
def newton_kernel(args, x, r, J, typical, tol, max_iter, have_J, max_relative_step, chord):
    """Solve a matching's residuals(x) = 0 (:func:`matching_residual`, residuals already scaled to order 1) from the start point in ``x``; the
    solution is left in ``x``, its residuals in ``r``, the last Jacobian in ``J``.

    ``typical`` gives each unknown's magnitude: it sets finite-difference steps (1e-6 of it)
    and caps a Newton step at ``max_relative_step`` of it. ``have_J``: ``J`` holds a start
    Jacobian (a chord from a previous solve); it is recomputed whenever the step it gives fails
    to reduce the residual. With ``chord`` a Jacobian is kept across iterations while its steps
    are accepted in full (cheap per iteration, linear convergence: for warm transient steps);
    otherwise it is rebuilt every iteration (quadratic convergence).

    Returns (outcome, iterations, residual norm, evaluations, whether ``J`` is current, the
    residual's failing status where the outcome is START_INVALID or LEFT_RANGE)."""
    n = len(x)
    typ = np.abs(typical)
    fd = 1e-6 * typ
    cap = max_relative_step * typ
    n_eval = 0
    status = matching_residual(args, x, r)
    if status != OK:
        return START_INVALID, 0, np.inf, n_eval, False, status
    n_eval += 1
    norm = _max_abs(r)
    fresh = False
    rt = np.empty(len(r))
    xt = np.empty(n)
    for it in range(1, max_iter + 1):
        if norm < tol:
            return CONVERGED, it - 1, norm, n_eval, have_J, OK
        if not have_J:
            status = fd_jacobian_kernel(args, x, r, fd, J, rt)
            if status != OK:
                return LEFT_RANGE, it, norm, n_eval, False, status
            n_eval += n
            have_J = True
            fresh = True
        dx = _direction(J, r)
        big = 0.0
        for i in range(n):
            big = max(big, abs(dx[i]) / cap[i])
        if big > 1.0:
            dx /= big
        alpha, accepted, nt = 1.0, False, np.inf
        while alpha > 1e-3:
            for i in range(n):
                xt[i] = x[i] + alpha * dx[i]
            nt = np.inf
            if matching_residual(args, xt, rt) == OK:
                n_eval += 1
                nt = _max_abs(rt)
            if math.isfinite(nt) and nt < (1.0 - 1e-4 * alpha) * norm:
                accepted = True
                break
            alpha *= 0.5
        if not accepted:
            if not fresh:  # the chord Jacobian is stale: refresh it and retry
                have_J = False
                continue
            return LINE_SEARCH, it, norm, n_eval, have_J, OK
        x[:] = xt
        r[:] = rt
        norm = nt
        fresh = False
        if alpha < 1.0 or not chord:  # rebuild the Jacobian next time
            have_J = False
    return (CONVERGED if norm < tol else NOT_CONVERGED), max_iter, norm, n_eval, have_J, OK


@kernel
def solve_matching(maps, gas, hl, T2, p2, p0, base, slots, pick, n_residuals, np_pct, load_power, gg_excess,
                   T_metal, guess, x, r, J, typical, tol, max_iter, have_J, chord, accept, s):
    """Newton's solve of a matching (:mod:`.matching`): the unknowns (NGc %, Ps3/P2, P44/P41,
    Wf kg/s) held at ``base`` but for those at ``slots``, solved from ``x`` (:func:`newton_kernel`,
    its ``r``, ``J``, ``typical``, ``tol``, ``max_iter``, ``have_J``, ``chord``); ``pick`` the
    residuals (of the pass's ``n_residuals``: 4 with the load power ``load_power`` [W]) that
    close it. ``maps``, ``gas``, ``hl``: the packed maps, the gas model's code, the health's
    values; ``T2`` [K], ``p2``, ``p0`` [Pa] the flight condition's inlet and ambient; ``T_metal``
    [K] the heat sink's metal temperature (0: none, the gas generator's turbine sees T41ss).

    Then the state record of the solution into ``s`` (:func:`~.pass_kernels.state_kernel`) where
    it converged, or stopped with its residual below ``accept`` (0: never; a frame-by-frame
    tracker's criterion; negative: no record at all). Returns what :func:`newton_kernel` returns and the record's status
    (-1: no record)."""
    f, b, rf, v = np.empty(NF), np.empty(NB), np.empty(n_residuals), np.empty(4)
    args = (maps, gas, hl, T2, p2, p0, base, slots, pick, np_pct, load_power, gg_excess, T_metal, guess, f, b, rf, v)
    out = newton_kernel(args, x, r, J, typical, tol, max_iter, have_J, 0.5, chord)
    record = -1
    if accept >= 0.0 and (out[0] == CONVERGED or out[2] < accept):
        for i in range(len(base)):
            v[i] = base[i]
        for i in range(len(slots)):
            v[slots[i]] = x[i]
        record = state_kernel(maps, gas, hl, T2, p2, p0, v[0], v[1], v[2], v[3], np_pct, load_power, gg_excess,
                              T_metal, guess, f, b, rf, s)
    return out, record


@kernel
def flow_residual(args, which, x):
    """(residual, status) of a transient's flow balance ``which`` at its unknown ``x``: 0 the
    gas-generator turbine's at Ps3/P2 = ``x`` (the front into ``f``), 1 the power turbine's at
    P44/P41 = ``x`` behind the front in ``f`` (the back into ``b``); ``args`` as
    :func:`flow_balances` packs them."""
    maps, gas, hl, T2, p2, p0, ngc, np_pct, wf, T_metal, tct41, guess, f, b = args
    if which == 0:
        status = front_kernel(maps, gas, hl, T2, p2, ngc, x, wf, T_metal, tct41, guess, f)
        return (f[F_RGG], OK) if status == OK else (0.0, status)
    if not 0.0 < x < 1.0:
        return 0.0, TRIAL_POINT
    status = back_kernel(maps, gas, hl, p0, ngc, x, np_pct, f, guess, b)
    return (b[B_RPT], OK) if status == OK else (0.0, status)


@kernel
def secant_kernel(args, which, x0, slope, typical, tol, max_iter):
    """Solve flow residual ``which`` (:func:`flow_residual`) = 0 in its one unknown: Newton steps with a secant-updated slope (``slope``: a
    chord from an earlier solve, or 0 to difference one), steps capped at half ``typical``
    and halved while they do not reduce its magnitude. A trial point outside the physics' range (a
    status other than OK) shortens the step.

    Returns (outcome, x, fn(x), slope, evaluations, the failing status of an invalid start or
    of a backward difference that failed too)."""
    n = 0
    fx, status = flow_residual(args, which, x0)
    if status != OK:
        return START_INVALID, x0, np.inf, slope, n, status
    n += 1
    x = x0
    h = 1e-6 * typical
    for _ in range(max_iter):
        if abs(fx) < tol:
            return CONVERGED, x, fx, slope, n, OK
        if slope == 0.0:
            fp, status = flow_residual(args, which, x + h)
            if status == OK:
                slope = (fp - fx) / h
            else:
                fm, status = flow_residual(args, which, x - h)
                if status != OK:
                    return LEFT_RANGE, x, fx, 0.0, n, status
                slope = (fx - fm) / h
            n += 1
            if slope == 0.0:
                return ZERO_SLOPE, x, fx, 0.0, n, OK
        dx = -fx / slope
        cap = 0.5 * typical
        if abs(dx) > cap:
            dx = math.copysign(cap, dx)
        decreased = False
        xt, ft = x, fx
        for _half in range(12):
            xt = x + dx
            ft, status = flow_residual(args, which, xt)
            if status != OK:
                dx *= 0.5
                continue
            n += 1
            if abs(ft) < abs(fx):
                decreased = True
                break
            dx *= 0.5
        if not decreased:   # the chord was stale: difference a fresh slope and retry
            slope = 0.0
            continue
        if xt != x:
            s = (ft - fx) / (xt - x)
            slope = s if s != 0.0 else slope
        x, fx = xt, ft
    return (CONVERGED if abs(fx) < tol else NOT_CONVERGED), x, fx, slope, n, OK


@kernel
def flow_balances(maps, gas, hl, T2, p2, p0, ngc, np_pct, wf, T_metal, tct41, pr, pr_gt, slope_pr, slope_gt, tol,
                  guess, f, b):
    """A transient's gas path at corrected speed ``ngc`` [%], power-turbine speed ``np_pct`` [%],
    fuel ``wf`` [kg/s] and heat-sink metal ``T_metal`` [K] (0: none; ``tct41`` Eq. 51's
    constant): the gas-generator nozzle is choked, so its flow residual depends on Ps3/P2 alone
    and the two flow residuals are solved one after the other, each by the secant from ``pr``
    and ``pr_gt`` with the chords ``slope_pr``, ``slope_gt`` (0: none). The front and back at
    the solution are left in ``f`` and ``b`` (a secant's last evaluation is its solution).
    Returns both secants' outcomes (:func:`~.solver.secant_kernel`'s, the second's zero where
    the first failed)."""
    args = (maps, gas, hl, T2, p2, p0, ngc, np_pct, wf, T_metal, tct41, guess, f, b)
    a = secant_kernel(args, 0, pr, slope_pr, FLOW_TYPICAL[0], tol, FLOW_MAX_ITER)
    if a[0] != CONVERGED:
        return a, (CONVERGED, pr_gt, 0.0, slope_gt, 0, OK)
    c = secant_kernel(args, 1, pr_gt, slope_gt, FLOW_TYPICAL[1], tol, FLOW_MAX_ITER)
    return a, c


@kernel
def matching_jacobian(maps, gas, hl, T2, p2, p0, base, slots, pick, n_residuals, np_pct, load_power, gg_excess,
                      T_metal, guess, x, r, J, steps):
    """The residuals of a matching at ``x`` into ``r`` and their forward differences with
    ``steps`` into ``J`` (arguments as :func:`solve_matching`'s); a status."""
    args = (maps, gas, hl, T2, p2, p0, base, slots, pick, np_pct, load_power, gg_excess, T_metal, guess,
            np.empty(NF), np.empty(NB), np.empty(n_residuals), np.empty(4))
    status = matching_residual(args, x, r)
    if status != OK:
        return status
    return fd_jacobian_kernel(args, x, r, steps, J, np.empty(len(r)))


@kernel
def _flow_step(a, b, c, d, det, r0, r1):
    """J_flow,x^-1 r for the flow balances' 2 x 2 Jacobian [[a, b], [c, d]] of determinant
    ``det`` (by hand: the fuel step's two solves)."""
    return (d * r0 - b * r1) / det, (a * r1 - c * r0) / det


@kernel
def along_fuel_kernel(maps, gas, hl, T2, p2, p0, ngc, np_pct, x, wf0, wf, J, r0, r1, passes, T_metal, guess, f, b):
    """:meth:`~turboshaft.engine.engine.TurboshaftEngine.along_fuel` compiled: the flow balances'
    unknowns ``x`` (Ps3/P2, P44/P41) of a trim at fuel ``wf0`` moved along
    dx = -J_flow,x^-1 J_flow,Wf dWf to fuel ``wf`` [kg/s] (``J`` the trim's 3 x 3 Jacobian), then
    ``passes`` - 1 chord corrections of the flow residuals back to ``r0``, ``r1`` (those the trim
    was left with); the last pass's front and back in ``f`` and ``b``. Returns (status, Ps3/P2,
    P44/P41); the status -1 where the flow balances' Jacobian is singular."""
    a, bb, c, d = J[0, 0], J[0, 1], J[1, 0], J[1, 1]
    det = a * d - bb * c
    if not (np.isfinite(det) and abs(det) > 0.0):
        return -1, x[0], x[1]
    u0, u1 = _flow_step(a, bb, c, d, det, J[0, 2] * (wf - wf0), J[1, 2] * (wf - wf0))
    xp0, xp1 = x[0] - u0, x[1] - u1
    for i in range(passes):
        status = front_kernel(maps, gas, hl, T2, p2, ngc, xp0, wf, T_metal, k.TCT41, guess, f)
        if status != OK:
            return status, xp0, xp1
        status = back_kernel(maps, gas, hl, p0, ngc, xp1, np_pct, f, guess, b)
        if status != OK:
            return status, xp0, xp1
        if i + 1 < passes:       # back onto the trim's own flow residuals
            u0, u1 = _flow_step(a, bb, c, d, det, f[F_RGG] - r0, b[B_RPT] - r1)
            xp0, xp1 = xp0 - u0, xp1 - u1
    return OK, xp0, xp1
