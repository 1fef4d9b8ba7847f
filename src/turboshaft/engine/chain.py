"""Trims at speed in a row, one compiled call: what an estimator's Jacobian by finite differences
asks of the onboard model every frame (the EKF: the engine at its health, then at each of the
three deteriorations and the day moved by a step, at the frame's measured spool speeds).

:meth:`TurboshaftEngine.trim_at_speed <turboshaft.engine.engine.TurboshaftEngine.trim_at_speed>`
called k times costs k times its Python: the flight condition's and the health's objects, the
matching's arguments, the result and the state record — some 25 us a call around a 15 us
kernel (measured, the EKF's 5 trims a frame). :func:`trims_at_speed` makes the same solves in
one kernel (:func:`chain_kernel`): each from the solution and the chord Jacobian the one before
it left, as the k calls would, so that every number is the same to the last bit. Where a solve
of the row does not converge on its chord (a start far off), the rest of the row is left to
``trim_at_speed`` itself, with its fall-backs (a fresh Jacobian, a cold start) and its errors.
"""

from __future__ import annotations

import math
from dataclasses import fields
from typing import TYPE_CHECKING

import numpy as np

from turboshaft.engine import constants as k
from turboshaft.engine.compressor import corrected_speed_pct
from turboshaft.engine.health import LIMIT, NAMES, Health
from turboshaft.engine.matching import TRIM_AT_SPEED
from turboshaft.engine.pass_kernels import NS, S_CIN
from turboshaft.engine.solver import CONVERGED
from turboshaft.engine.solves import solve_matching
from turboshaft.engine.stations import EngineState
from turboshaft.errors import EnvelopeError
from turboshaft.jit import OK, kernel

if TYPE_CHECKING:
    from turboshaft.engine.condition import FlightCondition
    from turboshaft.engine.engine import TurboshaftEngine

#: where each field of :class:`~turboshaft.engine.stations.EngineState` sits in a state record
#: (``NS`` values: the record kernel's, without the state's altitude and speed)
RECORD_INDEX = {f.name: i - 2 for i, f in enumerate(fields(EngineState)) if 2 <= i < S_CIN + 2}
#: a trim at speed's iteration limit on its chord (as ``trim_at_speed``'s default)
MAX_ITER = 40


@kernel
def chain_kernel(maps, gas, healths, T2s, p2s, p0s, ngcs, slots, pick, np_pct, guess, x, r, J, have_J, typical,
                 tol, max_iter, records):
    """Trims at speed ``ngcs[i]`` [% corrected] with health row ``healths[i]`` (six values) on the
    inlet ``T2s[i]`` [K], ``p2s[i]``, ambient ``p0s[i]`` [Pa], one after the other: each a chord
    Newton solve (:func:`~.solves.solve_matching`) from ``x`` and ``J`` (``have_J``: it holds
    one) as the solve before left them, its state record into ``records[i]``; ``r`` its residuals.

    Returns (the solves done, whether ``J`` holds a Jacobian): fewer than the rows where one did
    not converge or its record failed; ``x``, ``r``, ``J`` are then as the last good one left
    them."""
    base = np.zeros(4)
    x0, r0, J0 = x.copy(), r.copy(), J.copy()
    for i in range(len(T2s)):
        base[0] = ngcs[i]
        h = healths[i]
        hl = (h[0], h[1], h[2], h[3], h[4], h[5])
        x0[:] = x
        r0[:] = r
        J0[:, :] = J
        out, status = solve_matching(maps, gas, hl, T2s[i], p2s[i], p0s[i], base, slots, pick, 3, np_pct, 0.0, 0.0,
                                     0.0, guess, x, r, J, typical, tol, max_iter, have_J, True, 0.0, records[i])
        if out[0] != CONVERGED or status != OK:
            x[:] = x0
            r[:] = r0
            J[:, :] = J0
            return i, have_J
        have_J = out[4]
    return len(T2s), have_J


def trims_at_speed(engine: TurboshaftEngine, conds: list[FlightCondition], ng_pct: float, np_pct: float,
                   healths: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """The states' values (a row each, columns :data:`RECORD_INDEX`) of ``engine.trim_at_speed(conds[i],
    ng_pct, np_pct, health=Health(*healths[i]))`` for every row i in turn — the same solves, the
    same warm starts left behind, in one compiled call. ``ng_pct``, ``np_pct`` [%]; ``healths``
    rows of the six health values (:data:`~turboshaft.engine.health.NAMES` order); ``tol`` the
    trims' tolerance. Raises as ``trim_at_speed`` does (EnvelopeError, ConvergenceError,
    ValueError for a health beyond +-LIMIT)."""
    healths = np.ascontiguousarray(healths, dtype=float)
    if healths.ndim != 2 or healths.shape != (len(conds), len(NAMES)):
        raise ValueError(f"one row of {len(NAMES)} health values per condition, got shape {healths.shape}")
    if healths.size and not np.abs(healths).max() <= LIMIT:      # a NaN fails it too
        raise ValueError(f"health values must be finite and within +-{LIMIT}, got {healths!r}")
    for name, v in (("Ng", ng_pct), ("Np", np_pct)):
        if not (math.isfinite(v) and 30.0 <= v <= 130.0):
            raise EnvelopeError(f"{name} = {v!r} % is outside 30-130 %")
    m = TRIM_AT_SPEED
    w_g = ng_pct / 100.0 * k.NG_RATED
    # the inlet's values of each condition once (the EKF's row: four of one, one of another)
    inlet: dict[int, tuple] = {}
    for c in conds:
        if id(c) not in inlet:
            inlet[id(c)] = (corrected_speed_pct(w_g, c.T2), c.T2, c.p2, c.p0)
    ngcs, T2s, p2s, p0s = np.array([inlet[id(c)] for c in conds]).T.copy() if conds else (np.empty(0),) * 4
    sv = engine.solver
    records = np.empty((len(conds), NS))
    done = 0
    if conds:
        start = sv.last_x if sv.last_x is not None else engine.speed_guess(conds[0], ngcs[0], Health(*healths[0]))
        x = np.array(m.pick(start), dtype=float)
        have_J = sv.speed_jacobian is not None
        J = np.array(sv.speed_jacobian, dtype=float) if have_J else np.zeros((3, 3))
        r = np.zeros(3)
        done, have_J = chain_kernel(engine.maps.packed, engine.gas.code, healths, T2s, p2s, p0s, ngcs, m.slots,
                                    m.picked, float(np_pct), sv.warm,
                                    x, r, J, have_J, m._typical, float(tol), MAX_ITER, records)
        if done:        # the engine as the last converged trim of the row leaves it
            sv.last_x = np.array([ngcs[done - 1], *x])
            sv.speed_jacobian = J if have_J else None
            sv.speed_residual = r
    for i in range(done, len(conds)):       # off the chord: trim_at_speed's own fall-backs and errors
        st = engine.trim_at_speed(conds[i], ng_pct, np_pct, tol=tol, health=Health(*healths[i]))
        records[i, :S_CIN] = [getattr(st, n) for n in RECORD_INDEX]
    return records[:, :S_CIN]
