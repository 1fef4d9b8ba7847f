"""The matched T700-class turboshaft engine: steady state (trim) and transients.

One gas-path pass (:meth:`TurboshaftEngine.gas_path`) runs compressor, bleeds, combustor,
gas-generator turbine, cooling re-entry, power turbine, re-entry and exhaust for guessed
values of the unknowns and returns the matching residuals:

* r_gg_flow  — flow continuity at the gas-generator turbine: combustor outflow against its
  choked-nozzle capacity (Eq. 28);
* r_pt_flow  — flow continuity at the power turbine: inflow against its capacity (Eq. 34);
* r_gg_power — gas-generator power balance: turbine power against compressor power (Eq. 45
  at equilibrium);
* r_pt_power — power-turbine output against the demanded load (Eq. 47 at equilibrium).

Which unknowns are free and which residuals close the system is a :class:`Matching`, one
per use, all built on the same pass: a trim by power solves all four (unknowns NGc, Ps3/P2,
P44/P41, Wf: :data:`TRIM_BY_POWER`), a trim by fuel and a trim at speed three
(:data:`TRIM_BY_FUEL`, :data:`TRIM_AT_SPEED`), and a transient step holds the spool speeds
and the fuel and solves the two flow residuals for the pressures (:data:`TRANSIENT_STEP`: the
paper's quasi-steady gas path; the report's real-time frame makes the same volume-dynamics
approximation, pdf p.26), then integrates the rotor dynamics, Eqs. (45)-(47).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from turboshaft.engine import constants as k
from turboshaft.engine.bleeds import bleeds
from turboshaft.engine.combustor import combustor
from turboshaft.engine.compressor import compressor, compressor_power, corrected_speed_pct
from turboshaft.engine.gas_model import GAS_MODELS
from turboshaft.engine.health import Health
from turboshaft.engine.maps import T700Maps, load_t700_maps
from turboshaft.engine.mixer import mix
from turboshaft.engine.solver import newton
from turboshaft.engine.stations import EngineState
from turboshaft.engine.turbines import gas_generator_turbine, gg_flow_capacity, power_turbine
from turboshaft.engine.units import P_STD, T_STD
from turboshaft.errors import ConvergenceError, EnvelopeError
from turboshaft.thermo.atmosphere import isa, ram_inlet

#: The matching unknowns, in the order a solution vector holds them, with their typical
#: magnitudes (Newton's scaling): NGc [%], Ps3/P2 [1], P44/P41 [1], Wf [kg/s].
UNKNOWNS = {"NGc": 90.0, "PR": 10.0, "PR_GT": 0.25, "Wf": 0.05}
#: The matching residuals, in the order a gas-path pass returns them, with what they say.
RESIDUALS = {"gg_flow": "gas-generator turbine flow continuity", "pt_flow": "power-turbine flow continuity",
             "gg_power": "gas-generator power balance", "pt_power": "power-turbine load power"}
#: A start point that converges at the report's hover trim (used for cold starts).
DEFAULT_GUESS = np.array([93.0, 12.0, 0.215, 0.06])


@dataclass(frozen=True)
class Matching:
    """One matching problem on the gas path: the unknowns it solves for (names of
    :data:`UNKNOWNS`, the rest held) and the residuals that close it (names of
    :data:`RESIDUALS`, as many)."""

    free: tuple[str, ...]
    residuals: tuple[str, ...]

    def __post_init__(self):
        if len(self.free) != len(self.residuals) or not set(self.free) <= set(UNKNOWNS) \
                or not set(self.residuals) <= set(RESIDUALS):
            raise ValueError(f"a matching needs as many residuals as unknowns, by name: {self}")

    @property
    def typical(self) -> np.ndarray:
        return np.array([UNKNOWNS[n] for n in self.free])

    @property
    def names(self) -> tuple[str, ...]:
        """What each residual says (for error messages)."""
        return tuple(RESIDUALS[n] for n in self.residuals)

    def pick(self, x_full) -> np.ndarray:
        """The free unknowns out of a full (NGc, PR, PR_GT, Wf) vector."""
        return np.array([x_full[list(UNKNOWNS).index(n)] for n in self.free], dtype=float)


TRIM_BY_POWER = Matching(("NGc", "PR", "PR_GT", "Wf"), ("gg_flow", "pt_flow", "gg_power", "pt_power"))
TRIM_BY_FUEL = Matching(("NGc", "PR", "PR_GT"), ("gg_flow", "pt_flow", "gg_power"))
TRIM_AT_SPEED = Matching(("PR", "PR_GT", "Wf"), ("gg_flow", "pt_flow", "gg_power"))
#: solved one residual after the other by the transient: the choked nozzle makes gg_flow depend
#: on PR alone (:class:`.dynamics.EngineTransient`)
TRANSIENT_STEP = Matching(("PR", "PR_GT"), ("gg_flow", "pt_flow"))


@dataclass(frozen=True)
class FlightCondition:
    """Ambient and inlet conditions for the engine.

    ``altitude`` [m], ``speed`` [m/s] (forward speed Vx), ``delta_T`` [K] ISA offset,
    ``ram_recovery`` [1]: fraction of the isentropic ram pressure rise recovered by the inlet
    (1; the report's Table B.1 trims use 0, P2 = ambient).
    """

    altitude: float = 0.0
    speed: float = 0.0
    delta_T: float = 0.0
    ram_recovery: float = 1.0
    T0: float = field(init=False)
    p0: float = field(init=False)
    T2: float = field(init=False)
    p2: float = field(init=False)

    def __post_init__(self):
        atm = isa(self.altitude, self.delta_T)
        T2, p2 = ram_inlet(atm.T, atm.p, self.speed, self.ram_recovery)
        object.__setattr__(self, "T0", atm.T)
        object.__setattr__(self, "p0", atm.p)
        object.__setattr__(self, "T2", T2)
        object.__setattr__(self, "p2", p2)


@dataclass
class SolverState:
    """What an engine remembers between solves, to start the next one near its answer: the last
    steady solution (NGc %, Ps3/P2, P44/P41, Wf kg/s), the trim-at-speed chord Jacobian, and the
    last temperatures found at stations 41, 42, 43 and 45 (start guesses of the enthalpy
    inversions). A cache only: results do not depend on it beyond the solver tolerances."""

    last_x: np.ndarray | None = None
    speed_jacobian: np.ndarray | None = None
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


class TurboshaftEngine:
    """A T700-GE-700-class engine built on the maps of NASA TM-100991.

    ``health`` is the engine's own condition (six map modifiers), used by every solve that is
    not given another: the host's plant, the slave's onboard model and the EKF pass the health
    they mean with each call (``health=``) instead of writing it here. The same class serves
    the host (the "real" engine) and the slave (the onboard model corrected with estimated
    health). Warm starts live in ``solver`` (:class:`SolverState`); :meth:`reset` forgets them.
    ``gas`` names the gas properties (:mod:`.gas_model`): "report" (default: the report's
    station fits, no calibrated constant) or "real" (real gas, two constants calibrated on
    Table B.1); ``turboshaft engine-report`` measures the two against the report.
    """

    def __init__(self, health: Health | None = None, maps: T700Maps | None = None, gas: str = "report"):
        if gas not in GAS_MODELS:
            raise ValueError(f"unknown gas model {gas!r}; one of {', '.join(GAS_MODELS)}")
        self.health = health or Health()
        self.maps = maps or load_t700_maps()
        self.gas = GAS_MODELS[gas]
        self.solver = SolverState()

    def reset(self) -> None:
        """Forget every warm start (a new solve then starts cold)."""
        self.solver = SolverState()

    # ------------------------------------------------------------------ one pass
    def residuals(self, matching: Matching, cond: FlightCondition, held: dict[str, float], np_pct: float = 100.0,
                  load_power: float | None = None, health: Health | None = None):
        """The residual function x -> r of ``matching``: ``x`` the free unknowns in its order,
        ``held`` the values of the others (names of :data:`UNKNOWNS`), ``load_power`` [W] the
        demand of a ``pt_power`` residual. One builder for every trim (and the names the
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
            r = self.gas_path(cond, v[0], v[1], v[2], v[3], np_pct, lp, full=False, health=health).residual
            return r[pick] if len(pick) != len(r) else r

        return fun

    def gas_path(self, cond: FlightCondition, ngc: float, pr: float, pr_gt: float, wf: float,
                 np_pct: float = 100.0, load_power: float | None = None, full: bool = True,
                 health: Health | None = None, **solve_info) -> GasPath:
        """One pass through the engine for guessed unknowns, with ``health`` (None: the engine's
        own); residuals are scaled to ~1.

        With ``full=False`` (inside solver iterations) the stations behind the power turbine
        and the state record are skipped; ``state`` is then None.
        """
        if not (pr > 1.0 and 0.0 < pr_gt < 1.0 and wf > 0.0 and ngc > 0.0):
            raise EnvelopeError(f"unphysical trial point NGc={ngc:.3f} %, Ps3/P2={pr:.4f}, "
                                f"P44/P41={pr_gt:.4f}, Wf={wf:.5f} kg/s")
        f = self.front(cond, ngc, pr, wf, health=health)
        bk = self.back(cond, f, ngc, pr_gt, np_pct)
        P_c, P_gt, P_pt = f.compressor_power, bk.gg_power, bk.pt_power
        r = [f.r_gg_flow, bk.r_pt_flow, (P_gt - P_c) / P_c]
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
        hl, maps, props = health if health is not None else self.health, self.maps, self.gas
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

    # ------------------------------------------------------------------ steady state
    def trim(self, cond: FlightCondition, power: float | None = None, wf: float | None = None,
             np_pct: float = 100.0, guess: np.ndarray | None = None, tol: float = 1e-9,
             health: Health | None = None) -> EngineState:
        """Steady state at ``power`` [W] delivered by the power turbine, or at fuel flow ``wf``
        [kg/s], with the power turbine at ``np_pct`` [%] and the condition ``health`` (None:
        the engine's own).

        Starts from ``guess`` (NGc %, Ps3/P2, P44/P41, Wf), else the last solution of this
        engine, else a cold start; a failed cold start continues from the report's hover trim
        in steps. Raises :class:`ConvergenceError` naming the residual that failed.
        """
        if (power is None) == (wf is None):
            raise ValueError("give exactly one of power [W] or wf [kg/s]")
        if power is not None and (not math.isfinite(power) or power <= 0.0):
            raise ValueError(f"load power must be a positive number of watts, got {power!r}")
        if wf is not None and (not math.isfinite(wf) or wf <= 0.0):
            raise ValueError(f"fuel flow must be a positive number of kg/s, got {wf!r}")
        if not (math.isfinite(np_pct) and 50.0 <= np_pct <= 130.0):
            raise EnvelopeError(f"power-turbine speed {np_pct!r} % is outside 50-130 %")
        starts = [s for s in (guess, self.solver.last_x) if s is not None] + [DEFAULT_GUESS]
        last = None
        for x0 in starts:
            res = self._solve_steady(cond, power, wf, np_pct, np.asarray(x0, float), tol, health)
            if res.success:
                return self._finish(cond, res, power, wf, np_pct, health)
            last = res
        res = self._continuation(cond, power, wf, np_pct, tol, health)
        if res is not None and res.success:
            return self._finish(cond, res, power, wf, np_pct, health)
        res = res or last
        raise ConvergenceError(
            f"engine trim did not converge at H={cond.altitude:.0f} m, Vx={cond.speed:.1f} m/s, "
            + (f"power={power / 1e3:.1f} kW" if power is not None else f"Wf={wf:.5f} kg/s")
            + f": {res.message} (max scaled residual {res.residual_norm:.2e}, tolerance {tol:.0e})")

    def trim_at_speed(self, cond: FlightCondition, ng_pct: float, np_pct: float = 100.0,
                      guess: np.ndarray | None = None, tol: float = 1e-9, max_iter: int | None = None,
                      accept: float | None = None, health: Health | None = None) -> EngineState:
        """Steady state at a given gas-generator speed ``ng_pct`` [%] and power-turbine speed
        ``np_pct`` [%] with the condition ``health`` (None: the engine's own): unknowns Ps3/P2,
        P44/P41 and Wf; the delivered power is an output. This is how the onboard model follows
        measured speeds.

        ``max_iter`` and ``accept`` make it a frame-by-frame tracker: at most ``max_iter`` chord
        iterations from the last solution, and a result whose scaled residual is below
        ``accept`` is returned (``converged`` False, ``residual_norm`` set) — the rest of the
        correction is done in the next frames, like the report's one-pass real-time schemes."""
        for name, v in (("Ng", ng_pct), ("Np", np_pct)):
            if not (math.isfinite(v) and 30.0 <= v <= 130.0):
                raise EnvelopeError(f"{name} = {v!r} % is outside 30-130 %")
        ngc = corrected_speed_pct(ng_pct / 100.0 * k.NG_RATED, cond.T2)
        sv = self.solver
        start = guess if guess is not None else (
            sv.last_x if sv.last_x is not None else self.speed_guess(cond, ngc, health))
        m = TRIM_AT_SPEED
        x0 = m.pick(start)
        fun = self.residuals(m, cond, {"NGc": ngc}, np_pct, health=health)
        # consecutive frames sit close together: keep the last Jacobian as a chord
        res = newton(fun, x0, m.typical, tol=tol, names=m.names, jacobian=sv.speed_jacobian, chord=True,
                     max_iter=max_iter or 40)
        tracked = not res.success and accept is not None and res.residual_norm < accept
        if tracked:
            res.success = True
        if not res.success:
            res = newton(fun, x0, m.typical, tol=tol, names=m.names)
        if not res.success and guess is None:
            res = newton(fun, m.pick(self.speed_guess(cond, ngc, health)), m.typical, tol=tol, names=m.names)
        sv.speed_jacobian = res.jacobian if res.success else None
        if not res.success:
            raise ConvergenceError(f"engine trim at Ng={ng_pct:.2f} % did not converge at H={cond.altitude:.0f} m, "
                                   f"Vx={cond.speed:.1f} m/s: {res.message}")
        pr, pr_gt, wf = res.x
        sv.last_x = np.array([ngc, pr, pr_gt, wf])
        return self.gas_path(cond, ngc, pr, pr_gt, wf, np_pct, health=health, converged=not tracked,
                             iterations=res.n_iter, residual_norm=res.residual_norm).state

    def speed_guess(self, cond: FlightCondition, ngc: float, health: Health | None = None) -> np.ndarray:
        """A cold start (NGc %, Ps3/P2, P44/P41, Wf kg/s) at corrected speed ``ngc`` [%], read
        off the map rather than fixed: the compressor at its speed line's knee (where the
        steady operating line runs from idle to maximum power), the fuel for a fuel-air ratio
        of 0.015 and the gas-generator turbine at P44/P41 = 0.27 (both mid-range on the line), or
        higher where that would put P45 below 1.25 x ambient."""
        pr, wa2c = self.maps.compressor.knee(ngc)
        hl = health if health is not None else self.health
        W2 = wa2c * (1.0 + hl.D_com) * (cond.p2 / P_STD) / math.sqrt(cond.T2 / T_STD)
        # at low power the power turbine needs P45 a little above ambient: keep the guess there
        p41 = 0.95 * pr * cond.p2 / k.K_PS3
        return np.array([ngc, pr, min(0.6, max(0.27, 1.25 * cond.p0 / p41)), 0.015 * 0.85 * W2])

    def _solve_steady(self, cond, power, wf, np_pct, x0, tol, health=None):
        if power is not None:
            m = TRIM_BY_POWER
            fun = self.residuals(m, cond, {}, np_pct, power, health=health)
            return newton(fun, m.pick(x0), m.typical, tol=tol, names=m.names)
        m = TRIM_BY_FUEL
        fun = self.residuals(m, cond, {"Wf": wf}, np_pct, health=health)
        res = newton(fun, m.pick(x0), m.typical, tol=tol, names=m.names)
        res.x = np.append(res.x, wf)
        return res

    def _continuation(self, cond, power, wf, np_pct, tol, health=None, steps: int = 8):
        """March from the report's hover trim (sea level, static, 679.4 kW) to the target."""
        anchor = FlightCondition(0.0, 0.0, 0.0, cond.ram_recovery)
        res = self._solve_steady(anchor, 679.4e3, None, 100.0, DEFAULT_GUESS, tol, health)
        if not res.success:
            return res
        x = res.x
        p_target = power if power is not None else None
        for i in range(1, steps + 1):
            s = i / steps
            ci = FlightCondition(s * cond.altitude, s * cond.speed, s * cond.delta_T, cond.ram_recovery)
            npi = 100.0 + s * (np_pct - 100.0)
            if p_target is not None:
                res = self._solve_steady(ci, 679.4e3 + s * (p_target - 679.4e3), None, npi, x, tol, health)
            else:
                res = self._solve_steady(ci, None, x[3] + s * (wf - x[3]), npi, x, tol, health)
            if not res.success:
                return res
            x = res.x
        return res

    def _finish(self, cond, res, power, wf, np_pct, health=None) -> EngineState:
        x = res.x
        self.solver.last_x = x.copy()
        return self.gas_path(cond, x[0], x[1], x[2], x[3], np_pct, power, health=health, iterations=res.n_iter,
                             residual_norm=res.residual_norm).state
