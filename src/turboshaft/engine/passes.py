"""One gas-path pass of the engine: stations 2 to 8 for guessed unknowns, and the residuals.

:class:`GasPathPasses` holds the pass — :meth:`~GasPathPasses.front` (compressor, bleeds,
combustor, the gas-generator turbine's choked-nozzle flow residual), :meth:`~GasPathPasses.back`
(gas-generator turbine, cooling re-entry, power turbine), :meth:`~GasPathPasses.gas_path` (both,
with the power balances), :meth:`~GasPathPasses.state_from` (the full state record) and
:meth:`~GasPathPasses.residuals` (a matching's x -> r). :class:`~turboshaft.engine.engine.TurboshaftEngine`
adds the solves on top. The warm starts of the enthalpy inversions live in :class:`SolverState`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from turboshaft.engine import constants as k
from turboshaft.engine.bleeds import Bleeds, bleeds_kernel
from turboshaft.engine.combustor import CombustorResult, combustor_kernel
from turboshaft.engine.compressor import CompressorResult, compressor_kernel, compressor_power
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.gas_model import mix43, stage4_bleed
from turboshaft.engine.health import Health
from turboshaft.engine.heat_sink import gas_temperature_kernel, times_kernel
from turboshaft.engine.matching import RESIDUALS, UNKNOWNS, Matching
from turboshaft.engine.mixer import mix
from turboshaft.engine.stations import EngineState
from turboshaft.engine.turbines import TurbineResult, gg_capacity, gg_turbine_kernel, power_turbine_kernel
from turboshaft.engine.units import T_STD
from turboshaft.errors import EnvelopeError
from turboshaft.jit import HEAT_SINK, OK, TRIAL_POINT, envelope_error, kernel


@dataclass
class SolverState:
    """What an engine remembers between solves, to start the next one near its answer: the last
    steady solution (NGc %, Ps3/P2, P44/P41, Wf kg/s), the trim-at-speed chord Jacobian and the
    residuals that trim was left with (a frame-by-frame tracker stops short of zero), and the
    last temperatures found at stations 41, 42, 43 and 45 (start guesses of the enthalpy
    inversions [K], 0 for none yet). A cache only: results do not depend on it beyond the solver
    tolerances."""

    last_x: np.ndarray | None = None
    speed_jacobian: np.ndarray | None = None
    speed_residual: np.ndarray | None = None
    T_guess: np.ndarray = field(default_factory=lambda: np.zeros(4))


@dataclass
class Front:
    """Stations 2 to 41 of one pass (see :meth:`TurboshaftEngine.front`)."""

    compressor: object
    bleeds: object
    combustor: object
    r_gg_flow: float          # gas-generator turbine flow residual [1]
    compressor_power: float   # [W]
    T41: float                # gas-generator turbine inlet temperature [K] (the combustor's
                              # outlet T41ss less what the heat sink takes, see heat_sink)
    health: Health            # the health this pass was computed with
    values: np.ndarray        # all of it as the compiled kernels hold it (F_* indices)


@dataclass
class Back:
    """Stations 41 to 45 of one pass (see :meth:`TurboshaftEngine.back`)."""

    gg_turbine: object
    power_turbine: object
    W44: float
    T44: float
    far44: float
    r_pt_flow: float          # power-turbine flow residual [1]
    gg_power: float           # [W]
    pt_power: float           # damping included [W]


@dataclass
class GasPath:
    """Everything one gas-path pass computes (internal to the engine; see EngineState)."""

    residual: np.ndarray
    state: EngineState | None
    gg_power: float          # gas-generator turbine power [W]
    pt_power: float          # power-turbine shaft power, damping included [W]
    compressor_power: float  # [W]


class GasPathPasses:
    """The gas-path pass of an engine with ``health``, ``maps``, ``gas`` properties and a
    ``solver`` (:class:`SolverState`) — the attributes :class:`~turboshaft.engine.engine.TurboshaftEngine` sets."""

    def health_of(self, health: Health | None) -> Health:
        """The condition a solve computes with: ``health`` when given, else the engine's own (the
        one place that default is resolved)."""
        return health if health is not None else self.health

    def residuals(self, matching: Matching, cond: FlightCondition, held: dict[str, float], np_pct: float = 100.0,
                  load_power: float | None = None, health: Health | None = None, gg_excess: float = 0.0):
        """The residual function x -> r of ``matching``: ``x`` the free unknowns in its order,
        ``held`` the values of the others (names of :data:`UNKNOWNS`), ``load_power`` [W] the
        demand of a ``pt_power`` residual, ``gg_excess`` [W] what the
        gas-generator turbine gives beyond the compressor's need (0 in balance; J omega domega/dt
        while the spool accelerates, Eq. 45). One builder for every trim (and the names the
        transient's solves report)."""
        order = list(UNKNOWNS)
        missing = set(order) - set(matching.free) - set(held)
        if missing:
            raise ValueError(f"{', '.join(sorted(missing))} neither free nor held")
        if "pt_power" in matching.residuals and load_power is None:
            raise ValueError("the load-power residual needs load_power [W]")
        pick = [list(RESIDUALS).index(n) for n in matching.residuals]
        base = [held.get(n, 0.0) for n in order]
        slots = [order.index(n) for n in matching.free]
        lp = load_power if "pt_power" in matching.residuals else None
        maps, code, hl = self.maps.packed, self.gas.code, self.health_of(health).values
        T2, p2, p0, np_pct, excess = cond.T2, cond.p2, cond.p0, float(np_pct), float(gg_excess)
        f, b = np.empty(NF), np.empty(NB)
        n_r = 3 if lp is None else 4

        def fun(x):
            v = list(base)
            for i, xi in zip(slots, x):
                v[i] = float(xi)
            r = np.empty(n_r)
            status = gas_path_kernel(maps, code, hl, T2, p2, p0, v[0], v[1], v[2], v[3], np_pct,
                                     0.0 if lp is None else float(lp), excess, self.solver.T_guess, f, b, r)
            if status != OK:
                raise _pass_error(status, *v)
            return r[pick] if len(pick) != n_r else r

        return fun

    def gas_path(self, cond: FlightCondition, ngc: float, pr: float, pr_gt: float, wf: float,
                 np_pct: float = 100.0, load_power: float | None = None, full: bool = True,
                 health: Health | None = None, gg_excess: float = 0.0, **solve_info) -> GasPath:
        """One pass through the engine for guessed unknowns, with ``health`` (None: the engine's
        own) and ``gg_excess`` [W] (the gas-generator
        turbine's power beyond the compressor's, as :meth:`residuals` says); residuals are scaled to ~1.

        With ``full=False`` (inside solver iterations) the stations behind the power turbine
        and the state record are skipped; ``state`` is then None.
        """
        if not full:
            fv, bv, r = np.empty(NF), np.empty(NB), np.empty(3 if load_power is None else 4)
            status = gas_path_kernel(self.maps.packed, self.gas.code, self.health_of(health).values, cond.T2,
                                     cond.p2, cond.p0, float(ngc), float(pr), float(pr_gt), float(wf),
                                     float(np_pct), 0.0 if load_power is None else float(load_power),
                                     float(gg_excess), self.solver.T_guess, fv, bv, r)
            if status != OK:
                raise _pass_error(status, ngc, pr, pr_gt, wf)
            return GasPath(r, None, float(bv[B_PGT]), float(bv[B_PPT]), float(fv[F_PC]))
        if not (pr > 1.0 and 0.0 < pr_gt < 1.0 and wf > 0.0 and ngc > 0.0):
            raise _pass_error(TRIAL_POINT, ngc, pr, pr_gt, wf)
        f = self.front(cond, ngc, pr, wf, health=health)
        bk = self.back(cond, f, ngc, pr_gt, np_pct)
        P_c, P_gt, P_pt = f.compressor_power, bk.gg_power, bk.pt_power
        r = [f.r_gg_flow, bk.r_pt_flow, (P_gt - P_c - gg_excess) / P_c]
        if load_power is not None:
            r.append((P_pt - load_power) / max(P_c, 1.0))
        state = self.state_from(cond, ngc, pr, pr_gt, wf, np_pct, f, bk, **solve_info) if full else None
        return GasPath(np.array(r), state, P_gt, P_pt, P_c)

    def state_from(self, cond: FlightCondition, ngc: float, pr: float, pr_gt: float, wf: float, np_pct: float,
                   f: "Front", bk: "Back", converged: bool = True, iterations: int = 0,
                   residual_norm: float = 0.0) -> EngineState:
        """The full state record of a solved pass, complete when built: adds the stations behind
        the power turbine, reports every map left, and carries the health in force and how the
        solve ended (``converged``, ``iterations``, ``residual_norm``)."""
        c, b, cb = f.compressor, f.bleeds, f.combustor
        gt, pt, W44, T44, far44 = bk.gg_turbine, bk.power_turbine, bk.W44, bk.T44, bk.far44
        P_c, P_gt, P_pt = f.compressor_power, bk.gg_power, bk.pt_power
        T2, p2, ps9 = cond.T2, cond.p2, cond.p0
        p44 = pr_gt * cb.p4
        w_p = np_pct / 100.0 * k.NP_RATED
        warn: list[str] = []
        if not c.in_map:
            warn.append(f"compressor outside the f1 map (NGc {ngc:.1f} %, Ps3/P2 {pr:.2f})")
        if not gt.in_map:
            warn.append(f"gas-generator turbine outside the f7 map (P44/P41 {pr_gt:.3f})")
        if not pt.in_map:
            warn.append(f"power turbine outside the f8/f9 maps (Ps9/P45 {ps9 / p44:.3f})")
        W46, T46, _ = mix(W44, pt.T_out, far44, b.W_reentry_46, c.T3)
        w_g = ngc / 100.0 * k.NG_RATED * math.sqrt(T2 / T_STD)
        return EngineState(
            H=cond.altitude, Vx=cond.speed, Ng=100.0 * w_g / k.NG_RATED, Np=np_pct,
            T2=T2, p2=p2, T3=c.T3, p3=c.p3, T4=cb.T4, p4=cb.p4, T41=f.T41, p41=cb.p4,
            T42=gt.T_out, p42=p44, T43=T44, p43=p44, T44=T44, p44=p44, T45=pt.T_out, p45=pt.p_out,
            T46=T46, p46=pt.p_out, T8=T46, p8=ps9, Wf=wf, power=P_pt, torque=P_pt / w_p, SMC=c.smc,
            ps3=c.ps3, NGc=ngc, W2=c.W2, WA2c=c.wa2c, W41=cb.W4, W44=W44, W8=W46, far=cb.far,
            compressor_power=P_c, gg_turbine_power=P_gt, gg_net_torque=(P_gt - P_c) / w_g,
            converged=converged, iterations=iterations, residual_norm=residual_norm, warnings=warn,
            health=f.health.as_dict(),
        )

    def front(self, cond: FlightCondition, ngc: float, pr: float, wf: float, T_metal: float = 0.0,
              tct41: float = 0.0, health: Health | None = None) -> "Front":
        """Compressor, bleeds and combustor at corrected speed ``ngc`` [%], pressure ratio ``pr``
        and fuel flow ``wf`` [kg/s], with the gas-generator turbine flow residual, which
        depends on nothing behind station 41 (its nozzle is choked, Eq. 28).

        ``T_metal`` [K] and ``tct41`` (Eq. 51's constant, :data:`~.constants.TCT41`) put the heat
        sink between the combustor and the turbine (a transient, :mod:`.heat_sink`); 0: the
        combustor's own outlet temperature T41ss reaches the turbine (steady state).
        ``health``: the condition to compute with (None: the engine's own)."""
        hl = self.health_of(health)
        out = np.empty(NF)
        status = front_kernel(self.maps.packed, self.gas.code, hl.values, cond.T2, cond.p2, float(ngc), float(pr),
                              float(wf), float(T_metal), float(tct41), self.solver.T_guess, out)
        if status != OK:
            raise envelope_error(status, f"gas path at NGc {ngc:.2f} %, Ps3/P2 {pr:.4f}, Wf {wf:.5f} kg/s")
        v = out.tolist()
        return Front(CompressorResult(*v[:8], bool(v[8])), Bleeds(*v[9:18]), CombustorResult(*v[18:23]),
                     v[F_RGG], v[F_PC], v[F_T41], hl, out)

    def back(self, cond: FlightCondition, f: "Front", ngc: float, pr_gt: float, np_pct: float) -> "Back":
        """Gas-generator turbine, cooling re-entry and power turbine behind a :meth:`front`, at
        turbine pressure ratio ``pr_gt`` = P44/P41, with the power-turbine flow residual, with the
        health the front was computed with."""
        out = np.empty(NB)
        status = back_kernel(self.maps.packed, self.gas.code, f.health.values, cond.p0, float(ngc), float(pr_gt),
                             float(np_pct), f.values, self.solver.T_guess, out)
        if status != OK:
            raise envelope_error(status, f"gas path at NGc {ngc:.2f} %, P44/P41 {pr_gt:.4f}")
        v = out.tolist()
        return Back(TurbineResult(*v[:4], bool(v[4]), v[5]), TurbineResult(*v[6:10], bool(v[10]), v[11]),
                    *v[12:18])


def _pass_error(status: int, ngc: float, pr: float, pr_gt: float, wf: float) -> EnvelopeError:
    if status == TRIAL_POINT:
        return EnvelopeError(f"unphysical trial point NGc={ngc:.3f} %, Ps3/P2={pr:.4f}, "
                             f"P44/P41={pr_gt:.4f}, Wf={wf:.5f} kg/s")
    return envelope_error(status, f"gas path at NGc {ngc:.2f} %, Ps3/P2 {pr:.4f}, P44/P41 {pr_gt:.4f}, "
                                  f"Wf {wf:.5f} kg/s")


# --- the compiled pass -----------------------------------------------------------------------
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


@kernel
def front_kernel(maps, gas, hl, T2, p2, ngc, pr, wf, T_metal, tct41, guess, out):
    """:meth:`GasPathPasses.front` compiled: the quantities into ``out`` (``F_*``), ``guess[0]``
    updated; returns a status. ``maps`` :attr:`~.maps.T700Maps.packed`, ``gas`` the gas model's
    code, ``hl`` :attr:`~.health.Health.values`, ``T_metal`` 0 for no heat sink."""
    wa2c, W2, T3, p3, ps3, h2, h3, smc, in_map, status = compressor_kernel(T2, p2, ngc, pr, hl, maps, gas)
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
def gas_path_kernel(maps, gas, hl, T2, p2, p0, ngc, pr, pr_gt, wf, np_pct, load_power, gg_excess, guess,
                    f, b, r):
    """One pass's residuals into ``r`` (:data:`~.matching.RESIDUALS`; the load power's only when
    ``r`` has four, ``load_power`` [W]), the front and back into ``f`` and ``b``; a status."""
    if not (pr > 1.0 and 0.0 < pr_gt < 1.0 and wf > 0.0 and ngc > 0.0):
        return TRIAL_POINT
    status = front_kernel(maps, gas, hl, T2, p2, ngc, pr, wf, 0.0, 0.0, guess, f)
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
