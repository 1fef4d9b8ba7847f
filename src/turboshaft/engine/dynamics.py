"""Engine transients: gas-generator and power-turbine rotor dynamics (NASA TM-100991
Eqs. 45-47) around a quasi-steady gas path.

The states are the two spool speeds. At each evaluation the gas path is solved for the
pressures that satisfy the two flow-continuity residuals at the current speeds and fuel flow
(the paper's once-pass-through solution; the report's real-time frame drops the volume
dynamics the same way, pdf p.26), warm-started from the previous frame with the previous
Jacobian as a chord. Then

    J_GG dw_g/dt = (P_GT - P_C) / w_g,              (Eq. 45)
    (J_PT + J_load) dw_p/dt = Q_PT - Q_load,        (Eqs. 41, 46, 47)

with Q_PT including the report's damping term. ``J_load`` is the rotor inertia reflected to
the power-turbine shaft (from the helicopter's drive train). Integration is Heun's method
(second order; ``method="euler"`` for the first-order, one-solve-per-step variant), with
sub-steps of at most ``max_substep``; the flow residuals are solved to ``tol`` (1e-7).

Not modelled yet: the station-4.1 heat-sink lag (Eqs. 48-53), so T41 responds instantly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from turboshaft.engine import constants as k
from turboshaft.engine.compressor import corrected_speed_pct
from turboshaft.engine.engine import FlightCondition, GasPath, TurboshaftEngine
from turboshaft.engine.solver import newton
from turboshaft.engine.stations import EngineState
from turboshaft.errors import ConvergenceError

_FLOW_NAMES = ("gas-generator turbine flow continuity", "power-turbine flow continuity")


@dataclass
class SpoolRates:
    dNg: float        # gas-generator spool acceleration [rad/s^2]
    dNp: float        # power-turbine spool acceleration [rad/s^2]
    path: GasPath     # the gas path solved at this point
    x: np.ndarray     # solved (Ps3/P2, P44/P41)


class EngineTransient:
    """Advance an engine in time from a trimmed state.

    ``engine`` supplies maps and health (changing ``engine.health`` takes effect at the next
    step: a deterioration event); ``J_load`` [kg m^2] is the load inertia reflected to the
    power-turbine shaft.
    """

    def __init__(self, engine: TurboshaftEngine, trimmed: EngineState, cond: FlightCondition,
                 J_load: float = 0.0, max_substep: float = 0.05, tol: float = 1e-7,
                 method: str = "heun"):
        if J_load < 0 or not math.isfinite(J_load):
            raise ValueError(f"J_load must be a finite non-negative inertia in kg m^2, got {J_load!r}")
        if method not in ("heun", "euler"):
            raise ValueError(f"method must be 'heun' or 'euler', got {method!r}")
        self.method = method
        self.engine = engine
        self.cond = cond
        self.J_load = float(J_load)
        self.max_substep = float(max_substep)
        self.tol = tol
        self.Ng = trimmed.Ng / 100.0 * k.NG_RATED     # rad/s
        self.Np = trimmed.Np / 100.0 * k.NP_RATED     # rad/s
        self.Wf = trimmed.Wf
        self.time = 0.0
        self._x = np.array([trimmed.ps3 / trimmed.p2, trimmed.p44 / trimmed.p41])
        self._jac: np.ndarray | None = None
        self.state = trimmed
        self.n_eval = 0  # gas-path passes so far (for benchmarks)
        self._history: dict[int, tuple] = {}

    def rates(self, Ng: float, Np: float, wf: float, load_torque: float, cond: FlightCondition,
              slot: int | None = None) -> SpoolRates:
        """Spool accelerations at speeds ``Ng``, ``Np`` [rad/s], fuel flow ``wf`` [kg/s] and load
        torque ``load_torque`` [N m] on the power-turbine shaft.

        ``slot`` names the place of this evaluation within a step (start, predictor, end): the
        start guess extrapolates linearly from that slot's last two solutions, which in a
        smooth transient leaves one chord iteration to do."""
        eng = self.engine
        ngc = corrected_speed_pct(Ng, cond.T2)
        np_pct = 100.0 * Np / k.NP_RATED

        last: list[GasPath] = []

        def fun(x):
            gp = eng.gas_path(cond, ngc, x[0], x[1], wf, np_pct, full=False)
            last[:] = [gp]
            return gp.residual[:2]

        x0 = self._x
        hist = self._history.get(slot) if slot is not None else None
        if hist is not None and len(hist) == 2:
            x0 = 2.0 * hist[1] - hist[0]
        res = newton(fun, x0, (10.0, 0.25), tol=self.tol, jacobian=self._jac, chord=True,
                     names=_FLOW_NAMES, max_iter=30)
        if not res.success:
            res = newton(fun, self._x, (10.0, 0.25), tol=self.tol, names=_FLOW_NAMES, max_iter=50)
        if not res.success:
            raise ConvergenceError(
                f"gas path did not converge at t={self.time:.3f} s (NGc {ngc:.2f} %, Wf {wf:.5f} kg/s): {res.message}")
        self._x, self._jac = res.x, res.jacobian
        self.n_eval += res.n_eval
        if slot is not None:
            self._history[slot] = (self._history.get(slot, (res.x,))[-1], res.x)
        gp = last[0] if last and np.array_equal(last[0].residual[:2], res.residual) else \
            eng.gas_path(cond, ngc, res.x[0], res.x[1], wf, np_pct, full=False)
        dNg = (gp.gg_power - gp.compressor_power) / Ng / k.J_GG
        dNp = (gp.pt_power / Np - load_torque) / (k.J_PT + self.J_load)
        return SpoolRates(dNg, dNp, gp, res.x)

    def step(self, dt: float, wf: float, load_torque: float, cond: FlightCondition | None = None) -> EngineState:
        """Advance by ``dt`` [s] with fuel flow ``wf`` [kg/s] and load torque ``load_torque`` [N m]
        held over the step; returns the engine state at the end of the step."""
        if not (dt > 0 and math.isfinite(dt)):
            raise ValueError(f"time step must be a positive number of seconds, got {dt!r}")
        if not (wf > 0 and math.isfinite(wf)):
            raise ValueError(f"fuel flow must be a positive number of kg/s, got {wf!r}")
        if not math.isfinite(load_torque):
            raise ValueError(f"load torque must be finite, got {load_torque!r}")
        cond = cond or self.cond
        self.cond = cond
        n = max(1, math.ceil(dt / self.max_substep - 1e-9))
        h = dt / n
        for _ in range(n):
            r1 = self.rates(self.Ng, self.Np, wf, load_torque, cond, slot=0)
            if self.method == "euler":
                self.Ng += h * r1.dNg
                self.Np += h * r1.dNp
            else:
                r2 = self.rates(self.Ng + h * r1.dNg, self.Np + h * r1.dNp, wf, load_torque, cond, slot=1)
                self.Ng += 0.5 * h * (r1.dNg + r2.dNg)
                self.Np += 0.5 * h * (r1.dNp + r2.dNp)
            self.time += h
        self.Wf = wf
        # the state reported at the end of the step: one more solve at the new speeds
        self.rates(self.Ng, self.Np, wf, load_torque, cond, slot=2)
        ngc = corrected_speed_pct(self.Ng, cond.T2)
        st = self.engine.gas_path(cond, ngc, self._x[0], self._x[1], wf, 100.0 * self.Np / k.NP_RATED).state
        st = replace(st, health=self.engine.health.as_dict())
        self.state = st
        return st
