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
from turboshaft.engine.bleeds import bleeds
from turboshaft.engine.combustor import combustor
from turboshaft.engine.compressor import compressor, compressor_power
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.health import Health
from turboshaft.engine.matching import RESIDUALS, UNKNOWNS, Matching
from turboshaft.engine.mixer import mix
from turboshaft.engine.stations import EngineState
from turboshaft.engine.turbines import gas_generator_turbine, gg_flow_capacity, power_turbine
from turboshaft.engine.units import T_STD
from turboshaft.errors import EnvelopeError


@dataclass
class SolverState:
    """What an engine remembers between solves, to start the next one near its answer: the last
    steady solution (NGc %, Ps3/P2, P44/P41, Wf kg/s), the trim-at-speed chord Jacobian and the
    residuals that trim was left with (a frame-by-frame tracker stops short of zero), and the
    last temperatures found at stations 41, 42, 43 and 45 (start guesses of the enthalpy
    inversions). A cache only: results do not depend on it beyond the solver tolerances."""

    last_x: np.ndarray | None = None
    speed_jacobian: np.ndarray | None = None
    speed_residual: np.ndarray | None = None
    T_guess: list = field(default_factory=lambda: [None, None, None, None])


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

        def fun(x):
            v = list(base)
            for i, xi in zip(slots, x):
                v[i] = xi
            r = self.gas_path(cond, v[0], v[1], v[2], v[3], np_pct, lp, full=False, health=health,
                              gg_excess=gg_excess).residual
            return r[pick] if len(pick) != len(r) else r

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
        if not (pr > 1.0 and 0.0 < pr_gt < 1.0 and wf > 0.0 and ngc > 0.0):
            raise EnvelopeError(f"unphysical trial point NGc={ngc:.3f} %, Ps3/P2={pr:.4f}, "
                                f"P44/P41={pr_gt:.4f}, Wf={wf:.5f} kg/s")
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

    def front(self, cond: FlightCondition, ngc: float, pr: float, wf: float, T41=None,
              health: Health | None = None) -> "Front":
        """Compressor, bleeds and combustor at corrected speed ``ngc`` [%], pressure ratio ``pr``
        and fuel flow ``wf`` [kg/s], with the gas-generator turbine flow residual, which
        depends on nothing behind station 41 (its nozzle is choked, Eq. 28).

        ``T41`` gives the turbine inlet temperature: None for the combustor's own outlet
        temperature T41ss (no heat-sink lag: steady state), or a function
        ``T41(T41ss [K], W41 [kg/s], NGc [%])`` returning it [K] (the heat sink in a transient).
        ``health``: the condition to compute with (None: the engine's own)."""
        hl, maps, props = self.health_of(health), self.maps, self.gas
        c = compressor(cond.T2, cond.p2, ngc, pr, hl, maps, props)
        b = bleeds(c.W2, c.wa2c, ngc, maps)
        g = self.solver.T_guess
        cb = combustor(b.W31, c.T3, c.p3, c.h3, wf, maps, T4_guess=g[0], props=props)
        g[0] = cb.T4
        t41 = cb.T4 if T41 is None else T41(cb.T4, cb.W4, ngc)
        cap = gg_flow_capacity(t41, cb.p4, hl)
        h24 = props.stage4_bleed(cond.T2, c.T3, c.h2, c.h3)
        return Front(c, b, cb, (cb.W4 - cap) / cap, compressor_power(c.W2, b.W24, c.h2, c.h3, h24), t41, hl)

    def back(self, cond: FlightCondition, f: "Front", ngc: float, pr_gt: float, np_pct: float) -> "Back":
        """Gas-generator turbine, cooling re-entry and power turbine behind a :meth:`front`, at
        turbine pressure ratio ``pr_gt`` = P44/P41, with the power-turbine flow residual, with the
        health the front was computed with."""
        hl, maps, props = f.health, self.maps, self.gas
        cb, b, c = f.combustor, f.bleeds, f.compressor
        p44 = pr_gt * cb.p4
        g = self.solver.T_guess
        gt = gas_generator_turbine(f.T41, cb.p4, cb.far, p44, hl, maps, T_guess=g[1], props=props)
        W44, T44, far44 = props.mix43(cb.W4, gt.T_out, gt.h_out, cb.far, b.W_reentry_43, c.T3, T_guess=g[2])
        pt = power_turbine(T44, p44, far44, cond.p0, ngc, hl, maps, T_guess=g[3], props=props)
        g[1], g[2], g[3] = gt.T_out, T44, pt.T_out
        w_p = np_pct / 100.0 * k.NP_RATED
        P_pt = W44 * pt.dh - k.K_DAMP * (w_p - k.NP_RATED) * w_p        # Eq. (41) damping
        return Back(gt, pt, W44, T44, far44, (W44 - pt.flow_capacity) / pt.flow_capacity, cb.W4 * gt.dh, P_pt)
