"""The gas-path pass compiled: :class:`~.passes.GasPathPasses`' front, back and residuals as
kernels over the packed maps (:attr:`~.maps.T700Maps.packed`), the gas model's code and the
health's values. Each writes what it computes into an array (the ``F_*`` and ``B_*`` indices
below), updates the enthalpy inversions' warm starts in ``guess`` and returns a status
(:mod:`turboshaft.jit`); the Python interface builds the component records from the arrays.
"""

from __future__ import annotations

import math

import numpy as np

from turboshaft.engine import constants as k
from turboshaft.engine.bleeds import bleeds_kernel
from turboshaft.engine.combustor import combustor_kernel
from turboshaft.engine.compressor import compressor_kernel, compressor_power
from turboshaft.engine.gas_model import mix43, stage4_bleed
from turboshaft.engine.heat_sink import gas_temperature_kernel, times_kernel
from turboshaft.engine.map_kernels import line_cache
from turboshaft.engine.mixer import mix_streams
from turboshaft.engine.turbines import gg_capacity, gg_turbine_kernel, power_turbine_kernel
from turboshaft.engine.units import T_STD
from turboshaft.jit import HEAT_SINK, OK, TRIAL_POINT, kernel

#: where a front's kernel leaves each quantity: the compressor's (CompressorResult's order),
#: the bleeds' (Bleeds'), the combustor's (CombustorResult's), then the gas-generator turbine's
#: flow residual, the compressor's power [W] and the turbine's inlet temperature T41 [K]
(F_WA2C, F_W2, F_T3, F_P3, F_PS3, F_H2, F_H3, F_SMC, F_CIN, F_B1, F_B2, F_B3, F_W24, F_W3BT, F_W31, F_W43, F_W46,
 F_WOB, F_FAR, F_ETA, F_T4, F_P4, F_W4, F_RGG, F_PC, F_T41) = range(26)
NF = 26
#: ... and a back's: the two turbines (TurbineResult's order each), then W44 [kg/s], T44 [K],
#: far44, the power turbine's flow residual, the gas-generator turbine's power and the power
#: turbine's (damping included) [W]
B_GT, B_PT = 0, 6
B_W44, B_T44, B_FAR44, B_RPT, B_PGT, B_PPT = range(12, 18)
NB = 18
#: ... and a state record's (:class:`~.stations.EngineState`'s fields from Ng to gg_net_torque,
#: in its order), then whether the compressor, the gas-generator and the power turbine stayed
#: in their maps (1 or 0)
NS = 40
S_P44 = 15
S_CIN, S_GTIN, S_PTIN = 37, 38, 39


def warm_starts() -> np.ndarray:
    """A pass's warm starts, none yet: the temperatures [K] last found at stations 41, 42, 43
    and 45 (0: none), then the compressor's last speed line (:func:`~.map_kernels.line_cache`:
    NaN, none)."""
    return np.concatenate([np.zeros(4), line_cache()])


@kernel
def front_kernel(maps, gas, hl, T2, p2, ngc, pr, wf, T_metal, tct41, guess, out):
    """:meth:`GasPathPasses.front` compiled: the quantities into ``out`` (``F_*``), ``guess[0]``
    and the speed line's cache (``guess[4:]``) updated; returns a status. ``maps``
    :attr:`~.maps.T700Maps.packed`, ``gas`` the gas model's code, ``hl``
    :attr:`~.health.Health.values`, ``T_metal`` 0 for no heat sink, ``guess`` :func:`warm_starts`."""
    wa2c, W2, T3, p3, ps3, h2, h3, smc, in_map, status = compressor_kernel(T2, p2, ngc, pr, hl, maps, gas, guess[4:])
    if status != OK:
        return status
    out[F_WA2C], out[F_W2], out[F_T3], out[F_P3], out[F_PS3] = wa2c, W2, T3, p3, ps3
    out[F_H2], out[F_H3], out[F_SMC], out[F_CIN] = h2, h3, smc, 1.0 if in_map else 0.0
    B1, B2, B3, W24, W3bt, W31, W43, W46, Wob = bleeds_kernel(W2, wa2c, ngc, maps)
    out[F_B1], out[F_B2], out[F_B3], out[F_W24], out[F_W3BT] = B1, B2, B3, W24, W3bt
    out[F_W31], out[F_W43], out[F_W46], out[F_WOB] = W31, W43, W46, Wob
    far, eta, T4, p4, W4, status = combustor_kernel(W31, T3, p3, h3, wf, maps, gas, guess[0])
    if status != OK:
        return status
    out[F_FAR], out[F_ETA], out[F_T4], out[F_P4], out[F_W4] = far, eta, T4, p4, W4
    guess[0] = T4
    t41 = T4
    if T_metal > 0.0:
        if not (W4 > 0.0 and T4 > 0.0):
            return HEAT_SINK
        tau1, tau_c = times_kernel(maps, W4, ngc, T4, tct41)
        t41 = gas_temperature_kernel(T4, T_metal, tau1, tau_c)
    cap = gg_capacity(t41, p4, hl[2])
    h24, status = stage4_bleed(gas, T2, T3, h2, h3)
    if status != OK:
        return status
    out[F_RGG] = (W4 - cap) / cap
    out[F_PC] = compressor_power(W2, W24, h2, h3, h24)
    out[F_T41] = t41
    return OK


@kernel
def back_kernel(maps, gas, hl, p0, ngc, pr_gt, np_pct, f, guess, out):
    """:meth:`GasPathPasses.back` compiled behind the front ``f`` (``F_*``): the quantities into
    ``out`` (``B_*``), ``guess[1:4]`` updated; returns a status. ``p0`` [Pa] ambient static."""
    p4, W4, far, T41 = f[F_P4], f[F_W4], f[F_FAR], f[F_T41]
    p44 = pr_gt * p4
    cap, dh, T42, _, gt_in, h42, status = gg_turbine_kernel(T41, p4, far, p44, hl, maps, gas, guess[1])
    if status != OK:
        return status
    W44, T44, far44, status = mix43(gas, W4, T42, h42, far, f[F_W43], f[F_T3], guess[2])
    if status != OK:
        return status
    cap_pt, dh_pt, T45, p45, pt_in, h45, status = power_turbine_kernel(T44, p44, far44, p0, ngc, hl, maps, gas,
                                                                        guess[3])
    if status != OK:
        return status
    guess[1], guess[2], guess[3] = T42, T44, T45
    out[0], out[1], out[2], out[3], out[4], out[5] = cap, dh, T42, p44, 1.0 if gt_in else 0.0, h42
    out[6], out[7], out[8], out[9], out[10], out[11] = cap_pt, dh_pt, T45, p45, 1.0 if pt_in else 0.0, h45
    w_p = np_pct / 100.0 * k.NP_RATED
    P_pt = W44 * dh_pt - k.K_DAMP * (w_p - k.NP_RATED) * w_p        # Eq. (41) damping
    out[B_W44], out[B_T44], out[B_FAR44] = W44, T44, far44
    out[B_RPT] = (W44 - cap_pt) / cap_pt
    out[B_PGT] = W4 * dh
    out[B_PPT] = P_pt
    return OK


@kernel
def gas_path_kernel(maps, gas, hl, T2, p2, p0, ngc, pr, pr_gt, wf, np_pct, load_power, gg_excess, T_metal, guess,
                    f, b, r):
    """One pass's residuals into ``r`` (:data:`~.matching.RESIDUALS`; the load power's only when
    ``r`` has four, ``load_power`` [W]), the front and back into ``f`` and ``b``; a status.
    ``T_metal`` [K]: the heat sink's metal temperature (0: no heat sink, T41 = T41ss), Eq. 51 at
    the report's constant :data:`~.constants.TCT41`."""
    if not (pr > 1.0 and 0.0 < pr_gt < 1.0 and wf > 0.0 and ngc > 0.0):
        return TRIAL_POINT
    status = front_kernel(maps, gas, hl, T2, p2, ngc, pr, wf, T_metal, k.TCT41, guess, f)
    if status != OK:
        return status
    status = back_kernel(maps, gas, hl, p0, ngc, pr_gt, np_pct, f, guess, b)
    if status != OK:
        return status
    P_c = f[F_PC]
    r[0] = f[F_RGG]
    r[1] = b[B_RPT]
    r[2] = (b[B_PGT] - P_c - gg_excess) / P_c
    if len(r) > 3:
        r[3] = (b[B_PPT] - load_power) / max(P_c, 1.0)
    return OK


@kernel
def record_kernel(T2, p2, p0, ngc, pr_gt, wf, np_pct, f, b, s):
    """A solved pass's state record into ``s`` (``NS``: :class:`~.stations.EngineState`'s fields
    from Ng to gg_net_torque, then the three in-map flags), from its front ``f`` and back ``b``:
    adds the re-entry behind the power turbine (real gas, adiabatic). ``T2`` [K], ``p2``, ``p0``
    [Pa] inlet and ambient; a status."""
    p4 = f[F_P4]
    p44 = pr_gt * p4
    T45, p45 = b[B_PT + 2], b[B_PT + 3]
    W44, far44 = b[B_W44], b[B_FAR44]
    W46, T46, _, status = mix_streams(W44, T45, far44, f[F_W46], f[F_T3], 0.0, 0.0)
    if status != OK:
        return status
    w_p = np_pct / 100.0 * k.NP_RATED
    w_g = ngc / 100.0 * k.NG_RATED * math.sqrt(T2 / T_STD)
    P_c, P_gt, P_pt = f[F_PC], b[B_PGT], b[B_PPT]
    T44 = b[B_T44]
    values = (100.0 * w_g / k.NG_RATED, np_pct, T2, p2, f[F_T3], f[F_P3], f[F_T4], p4, f[F_T41], p4,
              b[B_GT + 2], p44, T44, p44, T44, p44, T45, p45, T46, p45, T46, p0, wf, P_pt, P_pt / w_p, f[F_SMC],
              f[F_PS3], ngc, f[F_W2], f[F_WA2C], f[F_W4], W44, W46, f[F_FAR], P_c, P_gt, (P_gt - P_c) / w_g,
              f[F_CIN], b[B_GT + 4], b[B_PT + 4])
    for i in range(NS):
        s[i] = values[i]
    return OK


@kernel
def state_kernel(maps, gas, hl, T2, p2, p0, ngc, pr, pr_gt, wf, np_pct, load_power, gg_excess, T_metal, guess, f, b, r,
                 s):
    """:func:`gas_path_kernel` and then :func:`record_kernel`: one pass, its residuals in ``r``
    and its state record in ``s``; a status."""
    status = gas_path_kernel(maps, gas, hl, T2, p2, p0, ngc, pr, pr_gt, wf, np_pct, load_power, gg_excess, T_metal,
                             guess, f, b, r)
    if status != OK:
        return status
    return record_kernel(T2, p2, p0, ngc, pr_gt, wf, np_pct, f, b, s)
