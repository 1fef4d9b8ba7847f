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
from dataclasses import dataclass

import numpy as np

from turboshaft.engine import constants as k
from turboshaft.engine.compressor import corrected_speed_pct
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.gas_model import GAS_MODELS
from turboshaft.engine.health import Health
from turboshaft.engine.maps import T700Maps, load_t700_maps
from turboshaft.engine.matching import DEFAULT_GUESS, TRIM_AT_SPEED, TRIM_BY_FUEL, TRIM_BY_POWER
from turboshaft.engine.matching_solve import MatchingSolves
from turboshaft.engine.pass_kernels import B_PPT, B_PT, B_T44, F_P3, F_P4, F_SMC, F_T3, NB, NF
from turboshaft.engine.passes import SolverState
from turboshaft.engine.solves import along_fuel_kernel
from turboshaft.engine.stations import EngineState
from turboshaft.engine.units import P_STD, T_STD
from turboshaft.errors import ConvergenceError, EnvelopeError
from turboshaft.jit import OK, envelope_error

#: the power [W] of the trim a cold solve marches from (:meth:`TurboshaftEngine._continuation`):
#: the report's hover trim, 911.1 shp at sea level, static (``report_tables.TABLE_B1``), to 0.1 kW
ANCHOR_POWER = 679.4e3


@dataclass(frozen=True)
class FuelStep:
    """What :meth:`TurboshaftEngine.along_fuel` gives: the gas path at another fuel flow (the
    measured channels p3, p44 [Pa], T44, T45, T3 [K]; the power turbine's ``power`` [W], the
    compressor's ``SMC`` [1]; the fuel flow ``Wf`` [kg/s])."""

    p3: float
    p44: float
    T44: float
    T45: float
    T3: float
    power: float
    SMC: float
    Wf: float


class TurboshaftEngine(MatchingSolves):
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
                      accept: float | None = None, health: Health | None = None,
                      gg_accel: float = 0.0, T_metal: float = 0.0) -> EngineState:
        """Steady state at a given gas-generator speed ``ng_pct`` [%] and power-turbine speed
        ``np_pct`` [%] with the condition ``health`` (None: the engine's own): unknowns Ps3/P2,
        P44/P41 and Wf; the delivered power is an output. This is how the onboard model follows
        measured speeds.
        ``gg_accel`` [%/s]: the gas generator's measured acceleration dNg/dt — its turbine then
        gives the compressor's power and J_GG omega domega/dt more (Eq. 45), the gas path of a
        spool that is speeding up or slowing down at that speed; 0: in balance.
        ``T_metal`` [K]: the station-4.1 heat sink's metal temperature (:mod:`.heat_sink`): the gas
        generator's turbine then sees the gas the metal leaves it, as in a transient after a
        change of power; 0: no heat sink (the metal at the gas's temperature, as in a trim).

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
        w_g = ng_pct / 100.0 * k.NG_RATED
        excess = k.J_GG * w_g * gg_accel / 100.0 * k.NG_RATED
        held = {"NGc": ngc}
        # consecutive frames sit close together: keep the last Jacobian as a chord; a result below
        # ``accept`` is a tracked one (its state then says converged False)
        res, state = self._solve(m, cond, held, x0, np_pct, health=health, gg_excess=excess, tol=tol,
                                 jacobian=sv.speed_jacobian, chord=True, max_iter=max_iter or 40,
                                 accept=0.0 if accept is None else float(accept), T_metal=T_metal)
        tracked = not res.success and state is not None
        if tracked:
            res.success = True
            state.converged = False
        if not res.success:
            res, state = self._solve(m, cond, held, x0, np_pct, health=health, gg_excess=excess, tol=tol,
                                     T_metal=T_metal)
        if not res.success and guess is None:
            res, state = self._solve(m, cond, held, m.pick(self.speed_guess(cond, ngc, health)), np_pct,
                                     health=health, gg_excess=excess, tol=tol, T_metal=T_metal)
        sv.speed_jacobian = res.jacobian if res.success else None
        sv.speed_residual = res.residual if res.success else None
        if not res.success:
            raise ConvergenceError(f"engine trim at Ng={ng_pct:.2f} % did not converge at H={cond.altitude:.0f} m, "
                                   f"Vx={cond.speed:.1f} m/s: {res.message}")
        pr, pr_gt, wf = res.x
        sv.last_x = np.array([ngc, pr, pr_gt, wf])
        return state

    def along_fuel(self, cond: FlightCondition, state: EngineState, step: float = 0.01,
                   health: Health | None = None, corrected: bool = True, T_metal: float = 0.0) -> "FuelStep":
        """The engine at the spool speeds of ``state`` (a :meth:`trim_at_speed` solution with
        ``health``) burning (1 + ``step``) times its fuel flow: the two flow balances kept, the
        gas generator's power balance let go, as in a transient where the extra fuel
        accelerates the spool (Eq. 45) — the gas path's sensitivity to fuel at fixed speeds, for
        matching the fuel to a measured gas path (:mod:`turboshaft.estimation.fuel`).

        From the trim's own Jacobian J (differenced here when the trim left none): the pressures
        predicted along dx = -J_flow,x^-1 J_flow,Wf dWf (one pass without the stations behind the
        power turbine); ``corrected``: then one chord correction of the flow residuals there back
        to those the trim was left with (a tracking trim stops at 1e-4), so that the step is
        parallel to the trim's own error instead of carrying it — a second pass. A chord is
        seldom fresh: a cold-start trim's moved p3 5.6 % too far, within 1 % corrected; in flight
        the predicted residuals are off by 1e-4-3e-4 at a 1 % step, the same as there. ``T_metal``
        [K]: the heat sink's metal temperature the trim was solved with (0: none)."""
        if not (math.isfinite(step) and 0.0 < abs(step) < 0.5):
            raise ValueError(f"the fuel step must be a fraction between 0 and 0.5, got {step!r}")
        m = TRIM_AT_SPEED
        x = np.array([state.ps3 / state.p2, state.p44 / state.p41, state.Wf])
        J = self.solver.speed_jacobian
        if J is None:
            _, J = self.jacobian(m, cond, {"NGc": state.NGc}, x, state.Np, health=health, T_metal=T_metal)
        wf = state.Wf * (1.0 + step)
        r_trim = self.solver.speed_residual
        r0, r1 = (0.0, 0.0) if r_trim is None else (float(r_trim[0]), float(r_trim[1]))
        hl = self.health_of(health)
        f, b = np.empty(NF), np.empty(NB)
        status, _, pr_gt = along_fuel_kernel(self.maps.packed, self.gas.code, hl.values, cond.T2, cond.p2, cond.p0,
                                             float(state.NGc), float(state.Np), x, float(state.Wf), float(wf),
                                             np.ascontiguousarray(J, dtype=float), r0, r1, 2 if corrected else 1,
                                             float(T_metal), self.solver.warm, f, b)
        if status == -1:
            raise ConvergenceError("the flow balances' Jacobian is singular at this trim: no fuel sensitivity")
        if status != OK:
            raise envelope_error(status, f"the gas path at {1 + step:.3f} times the trim's fuel")
        return FuelStep(p3=float(f[F_P3]), p44=float(pr_gt * f[F_P4]), T44=float(b[B_T44]), T45=float(b[B_PT + 2]),
                        T3=float(f[F_T3]), power=float(b[B_PPT]), SMC=float(f[F_SMC]), Wf=wf)

    def speed_guess(self, cond: FlightCondition, ngc: float, health: Health | None = None) -> np.ndarray:
        """A cold start (NGc %, Ps3/P2, P44/P41, Wf kg/s) at corrected speed ``ngc`` [%], read
        off the map rather than fixed: the compressor at its speed line's knee (where the
        steady operating line runs from idle to maximum power), the fuel for a fuel-air ratio
        of 0.015 and the gas-generator turbine at P44/P41 = 0.27 (both mid-range on the line), or
        higher where that would put P45 below 1.25 x ambient."""
        pr, wa2c = self.maps.compressor.knee(ngc)
        hl = self.health_of(health)
        W2 = wa2c * (1.0 + hl.D_com) * (cond.p2 / P_STD) / math.sqrt(cond.T2 / T_STD)
        # at low power the power turbine needs P45 a little above ambient: keep the guess there
        p41 = 0.95 * pr * cond.p2 / k.K_PS3
        return np.array([ngc, pr, min(0.6, max(0.27, 1.25 * cond.p0 / p41)), 0.015 * 0.85 * W2])

    def _solve_steady(self, cond, power, wf, np_pct, x0, tol, health=None, record=True):
        """A trim by power or by fuel from ``x0`` (all four unknowns): the solve, with the state at
        its solution as ``res.state`` (None where it failed, or without ``record``)."""
        if power is not None:
            m = TRIM_BY_POWER
            res, res.state = self._solve(m, cond, {}, m.pick(x0), np_pct, power, health=health, tol=tol,
                                         record=record)
            return res
        m = TRIM_BY_FUEL
        res, res.state = self._solve(m, cond, {"Wf": wf}, m.pick(x0), np_pct, health=health, tol=tol, record=record)
        res.x = np.append(res.x, wf)
        return res

    def _continuation(self, cond, power, wf, np_pct, tol, health=None, steps: int = 8):
        """March from the report's hover trim (sea level, static, :data:`ANCHOR_POWER`) to the target."""
        anchor = FlightCondition(0.0, 0.0, 0.0, cond.ram_recovery)
        res = self._solve_steady(anchor, ANCHOR_POWER, None, 100.0, DEFAULT_GUESS, tol, health, record=False)
        if not res.success:
            return res
        x = res.x
        p_target = power if power is not None else None
        for i in range(1, steps + 1):
            s = i / steps
            ci = FlightCondition(s * cond.altitude, s * cond.speed, s * cond.delta_T, cond.ram_recovery)
            npi = 100.0 + s * (np_pct - 100.0)
            last = i == steps            # the target: its state is the trim's
            if p_target is not None:
                res = self._solve_steady(ci, ANCHOR_POWER + s * (p_target - ANCHOR_POWER), None, npi, x, tol, health,
                                         record=last)
            else:
                res = self._solve_steady(ci, None, x[3] + s * (wf - x[3]), npi, x, tol, health, record=last)
            if not res.success:
                return res
            x = res.x
        return res

    def _finish(self, cond, res, power, wf, np_pct, health=None) -> EngineState:
        self.solver.last_x = res.x.copy()
        return res.state
