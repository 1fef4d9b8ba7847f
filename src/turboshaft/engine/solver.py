"""What the engine's solves return: the outcome codes of the compiled Newton and secant
solves (:mod:`.solves`), their result objects (``x``, ``success``, ``n_iter``,
``residual_norm``, as python-control's and scipy's result objects) and the messages that
explain a failure, and two small kernels the solves share.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from turboshaft.jit import envelope_error, kernel

# outcomes of a solve (what :func:`newton_kernel` and :func:`secant_kernel` return first)
CONVERGED = 0
START_INVALID = 1      # the residual failed at the start point
LEFT_RANGE = 2         # a finite-difference step left the valid range
LINE_SEARCH = 3        # no step along Newton's direction reduced the residual
NOT_CONVERGED = 4      # the iteration limit was reached
ZERO_SLOPE = 5         # the secant's slope vanished


@dataclass
class NewtonResult:
    """Outcome of :func:`newton_kernel` (x, success, n_iter, residual_norm as python-control's
    and scipy's result objects)."""

    x: np.ndarray
    success: bool
    n_iter: int
    residual_norm: float          # max-norm of the scaled residuals
    residual: np.ndarray
    jacobian: np.ndarray | None
    message: str
    n_eval: int


@dataclass
class ScalarResult:
    x: float
    fx: float
    slope: float
    success: bool
    n_eval: int
    message: str


@kernel
def _max_abs(r):
    m = 0.0
    for v in r:
        a = abs(v)
        if a > m or a != a:
            m = a
    return m


@kernel
def _direction(J, r):
    """Newton's step -J^-1 r (least squares where J is singular): numpy.linalg's, LAPACK's
    dgesv as the interpreted code calls it, so that compiled and interpreted solves agree to
    the last bit (a solve written out here differed by up to 7e-12, and the estimates flown on
    it, whose tracking trims stop at 1e-4, by up to 1e-7)."""
    try:
        return np.linalg.solve(J, -r)
    except Exception:  # noqa: BLE001 - a singular matrix (all numba can raise here)
        return np.linalg.lstsq(J, -r)[0]


def newton_result(outcome, n_iter, norm, n_eval, have_J, status, x, r, J, names: Sequence[str] | None,
                  where: str) -> NewtonResult:
    """The :class:`NewtonResult` of a :func:`newton_kernel` outcome (copies of ``x``, ``r``,
    ``J``); ``names`` say what each residual is, ``where`` what was solved (for messages)."""
    x, r = x.copy(), r.copy()
    jac = J.copy() if have_J else None
    if outcome == START_INVALID:
        return NewtonResult(x, False, 0, math.inf, np.full(len(x), np.nan), None,
                            f"start point invalid: {envelope_error(status, where)}", n_eval)
    if outcome == LEFT_RANGE:
        return NewtonResult(x, False, n_iter, norm, r, None, f"left the valid range: {envelope_error(status, where)}",
                            n_eval)
    worst = int(np.argmax(np.abs(r)))
    label = names[worst] if names else f"residual {worst}"
    if outcome == LINE_SEARCH:
        return NewtonResult(x, False, n_iter, norm, r, jac, f"line search failed: {label} stuck at {r[worst]:.3e}",
                            n_eval)
    ok = outcome == CONVERGED
    return NewtonResult(x, ok, n_iter, norm, r, jac,
                        "converged" if ok else f"no convergence in {n_iter} iterations: {label} = {r[worst]:.3e}",
                        n_eval)


def scalar_result(outcome, x, fx, slope, n_eval, status, where: str) -> ScalarResult:
    """The :class:`ScalarResult` of a :func:`secant_kernel` outcome (``where``: what was solved)."""
    if outcome == START_INVALID:
        return ScalarResult(x, math.inf, slope, False, n_eval, f"start point invalid: {envelope_error(status, where)}")
    if outcome == LEFT_RANGE:
        raise envelope_error(status, where)
    if outcome == ZERO_SLOPE:
        return ScalarResult(x, fx, 0.0, False, n_eval, "zero slope")
    ok = outcome == CONVERGED
    return ScalarResult(x, fx, slope, ok, n_eval, "converged" if ok else f"residual {fx:.3e} after the iteration limit")
