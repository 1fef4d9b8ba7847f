"""A transient step compiled: the rotor dynamics' rates (Eqs. 45-48) around the quasi-steady
gas path (:func:`~.solves.flow_balances`) and their explicit one-step integration, one kernel
for a whole step of :class:`~.dynamics.EngineTransient`: Euler's (first order, y + h f(t, y):
one evaluation) or Heun's (second order, the explicit trapezoid: the predictor y + h k1, then
y + h (k1 + k2) / 2: two evaluations).

What a transient remembers between evaluations lives in the arrays of :class:`Memory`
(:func:`memory`): the last flow solution and its secant slopes, each slot's last two solutions
(a step's start, Heun's predictor, the step's end: the start guess extrapolates from them), the
last solved point (a step's end is the next step's start: not solved twice) with its front,
back and residuals, and the count of gas-path passes.
"""

from __future__ import annotations

import numpy as np

from turboshaft.engine import constants as k
from turboshaft.engine.compressor import corrected_speed_pct
from turboshaft.engine.heat_sink import times_kernel
from turboshaft.engine.pass_kernels import B_PGT, B_PPT, F_PC, F_T4, F_T41, F_W4, NB, NF, record_kernel
from turboshaft.engine.solver import CONVERGED
from turboshaft.engine.solves import flow_balances
from turboshaft.jit import HEAT_SINK, OK, kernel

#: the integration schemes
METHODS = ("euler", "heun")
#: slots of an evaluation within a step
START, PREDICTOR, END = 0, 1, 2
#: where a memory's ``ints`` keep: whether each slot has a history, whether a point is cached,
#: the passes so far, and a failure (which balance, 1 or 2; 0 none)
I_HIST, I_CACHED, I_EVAL, I_FAILED = 0, 3, 4, 5
#: a failure's record in ``failure``: the secant's outcome, x, residual, slope, passes, status
N_FAILURE = 6


def memory(x: np.ndarray) -> tuple:
    """A transient's memory, starting from the flow solution ``x`` (Ps3/P2, P44/P41): (x, slopes,
    history [slot, older/newer, unknown], cached point (w_gg, w_pt, wf, T_metal), front, back,
    residuals, ints, failure)."""
    return (np.array(x, dtype=float), np.zeros(2), np.zeros((3, 2, 2)), np.zeros(4), np.empty(NF), np.empty(NB),
            np.zeros(2), np.zeros(6, dtype=np.int64), np.zeros(N_FAILURE))


@kernel
def rates_kernel(maps, gas, hl, T2, p2, p0, J_load, tct41, tol, heat, w_gg, w_pt, wf, load_torque, Tm, slot, mem,
                 guess, out):
    """The spool accelerations [rad/s^2] and the heat sink's metal rate [K/s] into ``out`` (dNg,
    dNp, dTm, T41) at speeds ``w_gg``, ``w_pt`` [rad/s], fuel ``wf`` [kg/s], load torque
    ``load_torque`` [N m] and metal temperature ``Tm`` [K] (``heat`` False: no heat sink), the
    gas path solved (or reused: the same point as the last) with ``mem``'s warm starts; ``slot``
    the evaluation's place in a step (-1: none). A status: OK, a kernel status, or -1 where a
    flow balance did not converge (``mem``'s failure says which and how)."""
    x, slopes, hist, key, f, b, fx, ints, failure = mem
    ngc = corrected_speed_pct(w_gg, T2)
    np_pct = 100.0 * w_pt / k.NP_RATED
    T_metal = Tm if heat else 0.0
    if not (ints[I_CACHED] == 1 and key[0] == w_gg and key[1] == w_pt and key[2] == wf and key[3] == T_metal):
        x0a, x0b = x[0], x[1]
        if slot >= 0 and ints[I_HIST + slot] == 1:
            x0a = 2.0 * hist[slot, 1, 0] - hist[slot, 0, 0]
            x0b = 2.0 * hist[slot, 1, 1] - hist[slot, 0, 1]
        ints[I_CACHED] = 0
        a, c = flow_balances(maps, gas, hl, T2, p2, p0, ngc, np_pct, wf, T_metal, tct41, x0a, x0b, slopes[0],
                             slopes[1], tol, guess, f, b)
        for which in range(2):
            o = a if which == 0 else c
            if o[0] != CONVERGED:
                ints[I_FAILED] = which + 1
                failure[0], failure[1], failure[2], failure[3], failure[4], failure[5] = o
                return -1
        ints[I_EVAL] += a[4] + c[4]
        slopes[0], slopes[1] = a[3], c[3]
        x[0], x[1] = a[1], c[1]
        fx[0], fx[1] = a[2], c[2]
        key[0], key[1], key[2], key[3] = w_gg, w_pt, wf, T_metal
        ints[I_CACHED] = 1
    if slot >= 0:
        for j in range(2):
            hist[slot, 0, j] = hist[slot, 1, j] if ints[I_HIST + slot] == 1 else x[j]
            hist[slot, 1, j] = x[j]
        ints[I_HIST + slot] = 1
    out[0] = (b[B_PGT] - f[F_PC]) / w_gg / k.J_GG                     # Eq. (45)
    out[1] = (b[B_PPT] / w_pt - load_torque) / (k.J_PT + J_load)      # Eqs. (41), (46), (47)
    out[2] = 0.0
    out[3] = f[F_T41]
    if heat:
        W4, T4 = f[F_W4], f[F_T4]
        if not (W4 > 0.0 and T4 > 0.0):
            return HEAT_SINK
        tau1, _ = times_kernel(maps, W4, ngc, T4, tct41)
        out[2] = (f[F_T41] - Tm) / tau1                                # Eq. (48)
    return OK


@kernel
def step_kernel(maps, gas, hl, T2, p2, p0, J_load, tct41, tol, heat, hold_np, heun, y, n, h, wf, load_torque,
                mem, guess, s):
    """``n`` sub-steps of ``h`` [s] from the state ``y`` (w_gg, w_pt [rad/s], T_metal [K]; left
    at the step's end) with the fuel ``wf`` [kg/s] at the n + 1 sub-step boundaries, Heun's
    scheme (``heun``) or Euler's, Np held (``hold_np``: its integration suppressed); then the
    end's state record into ``s`` (:func:`~.pass_kernels.record_kernel`). A status, as
    :func:`rates_kernel`'s."""
    k1, k2, yp = np.empty(4), np.empty(4), np.empty(3)
    m = 3 if heat else 2
    for i in range(n):
        status = rates_kernel(maps, gas, hl, T2, p2, p0, J_load, tct41, tol, heat, y[0], y[1], wf[i], load_torque,
                              y[2], START, mem, guess, k1)
        if status != OK:
            return status
        if hold_np:
            k1[1] = 0.0
        if heun:
            for j in range(m):
                yp[j] = y[j] + h * k1[j]
            status = rates_kernel(maps, gas, hl, T2, p2, p0, J_load, tct41, tol, heat, yp[0], yp[1], wf[i + 1],
                                  load_torque, yp[2], PREDICTOR, mem, guess, k2)
            if status != OK:
                return status
            if hold_np:
                k2[1] = 0.0
            for j in range(m):
                y[j] = y[j] + 0.5 * h * (k1[j] + k2[j])
        else:
            for j in range(m):
                y[j] = y[j] + h * k1[j]
    # the state reported at the end of the step: one more solve at the new state
    status = rates_kernel(maps, gas, hl, T2, p2, p0, J_load, tct41, tol, heat, y[0], y[1], wf[n], load_torque,
                          y[2], END, mem, guess, k1)
    if status != OK:
        return status
    ngc = corrected_speed_pct(y[0], T2)
    return record_kernel(T2, p2, p0, ngc, mem[0][1], wf[n], 100.0 * y[1] / k.NP_RATED, mem[4], mem[5], s)
