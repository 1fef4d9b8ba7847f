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
    and scipy's result objects). :attr:`message` is written when it is read: a tracking trim
    stops short of its tolerance every frame, and formatting why cost 5 us of each."""

    x: np.ndarray
    success: bool
    n_iter: int
    residual_norm: float          # max-norm of the scaled residuals
    residual: np.ndarray
    jacobian: np.ndarray | None
    n_eval: int
    outcome: int = CONVERGED
    names: Sequence[str] | None = None     # what each residual is
    why: str = ""                          # the message, where it was known when the result was made

    @property
    def message(self) -> str:
        if self.why or self.outcome == CONVERGED:
            return self.why or "converged"
        worst = int(np.argmax(np.abs(self.residual)))
        label, value = (self.names[worst] if self.names else f"residual {worst}"), self.residual[worst]
        if self.outcome == LINE_SEARCH:
            return f"line search failed: {label} stuck at {value:.3e}"
        return f"no convergence in {self.n_iter} iterations: {label} = {value:.3e}"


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
    """The :class:`NewtonResult` of a :func:`newton_kernel` outcome; it keeps ``x``, ``r`` and
    ``J`` (the caller's own, made for the solve); ``names`` say what each residual is, ``where``
    what was solved (for messages)."""
    if outcome == START_INVALID:
        return NewtonResult(x, False, 0, math.inf, np.full(len(x), np.nan), None, n_eval, outcome,
                            why=f"start point invalid: {envelope_error(status, where)}")
    if outcome == LEFT_RANGE:
        return NewtonResult(x, False, n_iter, norm, r, None, n_eval, outcome,
                            why=f"left the valid range: {envelope_error(status, where)}")
    return NewtonResult(x, outcome == CONVERGED, n_iter, norm, r, J if have_J else None, n_eval, outcome, names)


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
