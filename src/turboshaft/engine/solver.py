"""Damped Newton-Raphson with a finite-difference Jacobian and a backtracking line search.

The residual function may raise :class:`~turboshaft.errors.EnvelopeError` when a trial point
leaves the physics' range (a negative pressure, a temperature beyond the gas tables); the
line search treats that as "too far" and shortens the step.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from turboshaft.errors import EnvelopeError


@dataclass
class NewtonResult:
    """Outcome of :func:`newton` (x, success, n_iter, residual_norm as python-control's and
    scipy's result objects)."""

    x: np.ndarray
    success: bool
    n_iter: int
    residual_norm: float          # max-norm of the scaled residuals
    residual: np.ndarray
    jacobian: np.ndarray | None
    message: str
    n_eval: int


def fd_jacobian(fun, x, r0, steps) -> tuple[np.ndarray, int]:
    n = len(x)
    J = np.empty((len(r0), n))
    for j in range(n):
        xp = x.copy()
        xp[j] += steps[j]
        J[:, j] = (fun(xp) - r0) / steps[j]
    return J, n


def newton(fun: Callable[[np.ndarray], np.ndarray], x0: Sequence[float], typical: Sequence[float],
           tol: float = 1e-9, max_iter: int = 40, jacobian: np.ndarray | None = None,
           max_relative_step: float = 0.5, names: Sequence[str] | None = None,
           chord: bool = False) -> NewtonResult:
    """Solve fun(x) = 0 (residuals already scaled to order 1).

    ``typical`` gives each unknown's magnitude: it sets finite-difference steps (1e-6 of it)
    and caps a Newton step at ``max_relative_step`` of it. ``jacobian`` is an optional start
    Jacobian (a chord from a previous solve); it is recomputed whenever the step it gives
    fails to reduce the residual. With ``chord=True`` a Jacobian is kept across iterations
    while its steps are accepted in full (cheap per iteration, linear convergence: for warm
    transient steps); otherwise it is rebuilt every iteration (quadratic convergence).
    """
    x = np.array(x0, dtype=float)
    typical = np.abs(np.asarray(typical, dtype=float))
    fd = 1e-6 * typical
    cap = max_relative_step * typical
    n_eval = 0
    try:
        r = fun(x)
        n_eval += 1
    except EnvelopeError as exc:
        return NewtonResult(x, False, 0, np.inf, np.full(len(x), np.nan), None, f"start point invalid: {exc}", n_eval)
    norm = float(np.max(np.abs(r)))
    J = jacobian
    fresh = False
    for it in range(1, max_iter + 1):
        if norm < tol:
            return NewtonResult(x, True, it - 1, norm, r, J, "converged", n_eval)
        if J is None:
            try:
                J, ne = fd_jacobian(fun, x, r, fd)
            except EnvelopeError as exc:
                return NewtonResult(x, False, it, norm, r, None, f"left the valid range: {exc}", n_eval)
            n_eval += ne
            fresh = True
        try:
            dx = np.linalg.solve(J, -r)
        except np.linalg.LinAlgError:
            dx = np.linalg.lstsq(J, -r, rcond=None)[0]
        big = np.max(np.abs(dx) / cap)
        if big > 1.0:
            dx /= big
        alpha, accepted = 1.0, False
        while alpha > 1e-3:
            xt = x + alpha * dx
            try:
                rt = fun(xt)
                n_eval += 1
                nt = float(np.max(np.abs(rt)))
            except EnvelopeError:
                nt = np.inf
            if np.isfinite(nt) and nt < (1.0 - 1e-4 * alpha) * norm:
                accepted = True
                break
            alpha *= 0.5
        if not accepted:
            if not fresh:  # the chord Jacobian is stale: refresh it and retry this iteration
                J = None
                continue
            worst = int(np.argmax(np.abs(r)))
            label = names[worst] if names else f"residual {worst}"
            return NewtonResult(x, False, it, norm, r, J,
                                f"line search failed: {label} stuck at {r[worst]:.3e}", n_eval)
        x, r, norm = xt, rt, nt
        fresh = False
        if alpha < 1.0 or not chord:  # rebuild the Jacobian next time
            J = None
    ok = norm < tol
    worst = int(np.argmax(np.abs(r)))
    label = names[worst] if names else f"residual {worst}"
    return NewtonResult(x, ok, max_iter, norm, r, J,
                        "converged" if ok else f"no convergence in {max_iter} iterations: {label} = {r[worst]:.3e}",
                        n_eval)


@dataclass
class ScalarResult:
    x: float
    fx: float
    slope: float
    success: bool
    n_eval: int
    message: str


def secant(fun: Callable[[float], float], x0: float, slope: float | None, typical: float, tol: float,
           max_iter: int = 30) -> ScalarResult:
    """Solve fun(x) = 0 in one unknown: Newton steps with a secant-updated slope (``slope``: a
    chord from an earlier solve, or None to difference one), steps capped at half ``typical``
    and halved while they do not reduce |fun|. The residual may raise EnvelopeError on trial
    points outside the physics' range; that shortens the step."""
    n = 0
    try:
        fx = fun(x0)
        n += 1
    except EnvelopeError as exc:
        return ScalarResult(x0, math.inf, slope or 0.0, False, n, f"start point invalid: {exc}")
    x = x0
    h = 1e-6 * typical
    for _ in range(max_iter):
        if abs(fx) < tol:
            return ScalarResult(x, fx, slope, True, n, "converged")
        if not slope:
            try:
                slope = (fun(x + h) - fx) / h
                n += 1
            except EnvelopeError:
                slope = (fx - fun(x - h)) / h
                n += 1
            if slope == 0.0:
                return ScalarResult(x, fx, 0.0, False, n, "zero slope")
        dx = -fx / slope
        cap = 0.5 * typical
        if abs(dx) > cap:
            dx = math.copysign(cap, dx)
        for _half in range(12):
            xt = x + dx
            try:
                ft = fun(xt)
                n += 1
            except EnvelopeError:
                dx *= 0.5
                continue
            if abs(ft) < abs(fx):
                break
            dx *= 0.5
        else:
            if slope is not None:  # the chord was stale: difference a fresh slope and retry
                slope = None
                continue
            return ScalarResult(x, fx, 0.0, False, n, f"no decrease of |residual| from {fx:.3e}")
        if xt != x:
            slope = (ft - fx) / (xt - x) or slope
        x, fx = xt, ft
    ok = abs(fx) < tol
    return ScalarResult(x, fx, slope or 0.0, ok, n, "converged" if ok else f"residual {fx:.3e} after {max_iter} steps")
