"""One gas-path pass of the engine: stations 2 to 8 for guessed unknowns, and the residuals.

:class:`GasPathPasses` holds the pass — :meth:`~GasPathPasses.front` (compressor, bleeds,
combustor, the gas-generator turbine's choked-nozzle flow residual), :meth:`~GasPathPasses.back`
(gas-generator turbine, cooling re-entry, power turbine), :meth:`~GasPathPasses.gas_path` (both,
with the power balances), :meth:`~GasPathPasses.state_from` (the full state record) and
the state records. :class:`~.matching_solve.MatchingSolves` adds a matching's solves on top, and
:class:`~turboshaft.engine.engine.TurboshaftEngine` the trims. The warm starts of the enthalpy inversions live in :class:`SolverState`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from turboshaft.engine.bleeds import Bleeds
from turboshaft.engine.combustor import CombustorResult
from turboshaft.engine.compressor import CompressorResult
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.health import Health
from turboshaft.engine.pass_kernels import (
    B_PGT,
    B_PPT,
    F_PC,
    F_RGG,
    F_T41,
    NB,
    NF,
    NS,
    S_CIN,
    S_GTIN,
    S_P44,
    S_PTIN,
    back_kernel,
    front_kernel,
    gas_path_kernel,
    record_kernel,
    state_kernel,
    warm_starts,
)
from turboshaft.engine.stations import EngineState
from turboshaft.engine.turbines import TurbineResult
from turboshaft.errors import EnvelopeError
from turboshaft.jit import OK, TRIAL_POINT, envelope_error


@dataclass
class SolverState:
    """What an engine remembers between solves, to start the next one near its answer: the last
    steady solution (NGc %, Ps3/P2, P44/P41, Wf kg/s), the trim-at-speed chord Jacobian and the
    residuals that trim was left with (a frame-by-frame tracker stops short of zero), and the
    pass's warm starts (``warm``, :func:`~.pass_kernels.warm_starts`: the last temperatures found
    at stations 41, 42, 43 and 45, the start guesses of the enthalpy inversions, and the last
    compressor speed line built). A cache only: results do not depend on it beyond the solver
    tolerances."""

    last_x: np.ndarray | None = None
    speed_jacobian: np.ndarray | None = None
    speed_residual: np.ndarray | None = None
    warm: np.ndarray = field(default_factory=lambda: warm_starts())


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
    values: np.ndarray        # all of it as the compiled kernels hold it (B_* indices)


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

    def gas_path(self, cond: FlightCondition, ngc: float, pr: float, pr_gt: float, wf: float,
                 np_pct: float = 100.0, load_power: float | None = None, full: bool = True,
                 health: Health | None = None, gg_excess: float = 0.0, **solve_info) -> GasPath:
        """One pass through the engine for guessed unknowns, with ``health`` (None: the engine's
        own) and ``gg_excess`` [W] (the gas-generator
        turbine's power beyond the compressor's, as :meth:`~.matching_solve.MatchingSolves.matching_args` says);
        residuals are scaled to ~1.

        With ``full=False`` (inside solver iterations) the stations behind the power turbine
        and the state record are skipped; ``state`` is then None.
        """
        hl = self.health_of(health)
        fv, bv, r = np.empty(NF), np.empty(NB), np.empty(3 if load_power is None else 4)
        args = (self.maps.packed, self.gas.code, hl.values, cond.T2, cond.p2, cond.p0, float(ngc), float(pr),
                float(pr_gt), float(wf), float(np_pct), 0.0 if load_power is None else float(load_power),
                float(gg_excess), 0.0, self.solver.warm, fv, bv, r)
        sv = np.empty(NS) if full else None
        status = state_kernel(*args, sv) if full else gas_path_kernel(*args)
        if status != OK:
            raise pass_error(status, ngc, pr, pr_gt, wf)
        if not full:
            return GasPath(r, None, float(bv[B_PGT]), float(bv[B_PPT]), float(fv[F_PC]))
        state = self._state(cond, ngc, pr, pr_gt, np_pct, sv, hl, **solve_info)
        return GasPath(r, state, state.gg_turbine_power, state.power, state.compressor_power)

    def state_from(self, cond: FlightCondition, ngc: float, pr: float, pr_gt: float, wf: float, np_pct: float,
                   f: "Front", bk: "Back", converged: bool = True, iterations: int = 0,
                   residual_norm: float = 0.0) -> EngineState:
        """The full state record of a solved pass (its :meth:`front` and :meth:`back`), complete
        when built: adds the stations behind the power turbine, reports every map left, and
        carries the health in force and how the solve ended (``converged``, ``iterations``,
        ``residual_norm``)."""
        sv = np.empty(NS)
        status = record_kernel(cond.T2, cond.p2, cond.p0, float(ngc), float(pr_gt), float(wf), float(np_pct),
                               f.values, bk.values, sv)
        if status != OK:
            raise pass_error(status, ngc, pr, pr_gt, wf)
        return self._state(cond, ngc, pr, pr_gt, np_pct, sv, f.health, converged, iterations, residual_norm)

    @staticmethod
    def _state(cond: FlightCondition, ngc: float, pr: float, pr_gt: float, np_pct: float, sv: np.ndarray,
               health: Health, converged: bool = True, iterations: int = 0, residual_norm: float = 0.0) -> EngineState:
        """The :class:`EngineState` of a record kernel's ``sv`` (``S_*``)."""
        v = sv.tolist()
        warn: list[str] = []
        if not v[S_CIN]:
            warn.append(f"compressor outside the f1 map (NGc {ngc:.1f} %, Ps3/P2 {pr:.2f})")
        if not v[S_GTIN]:
            warn.append(f"gas-generator turbine outside the f7 map (P44/P41 {pr_gt:.3f})")
        if not v[S_PTIN]:
            warn.append(f"power turbine outside the f8/f9 maps (Ps9/P45 {cond.p0 / v[S_P44]:.3f})")
        return EngineState(cond.altitude, cond.speed, *v[:S_CIN], converged=converged, iterations=iterations,
                           residual_norm=residual_norm, warnings=warn, health=health.as_dict())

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
                              float(wf), float(T_metal), float(tct41), self.solver.warm, out)
        if status != OK:
            raise envelope_error(status, f"gas path at NGc {ngc:.2f} %, Ps3/P2 {pr:.4f}, Wf {wf:.5f} kg/s")
        return self.front_from(out, hl)

    @staticmethod
    def front_from(out: np.ndarray, health: Health) -> "Front":
        """The :class:`Front` a front kernel left in ``out`` (``F_*``), computed with ``health``."""
        v = out.tolist()
        return Front(CompressorResult(*v[:8], bool(v[8])), Bleeds(*v[9:18]), CombustorResult(*v[18:23]),
                     v[F_RGG], v[F_PC], v[F_T41], health, out)

    def back(self, cond: FlightCondition, f: "Front", ngc: float, pr_gt: float, np_pct: float) -> "Back":
        """Gas-generator turbine, cooling re-entry and power turbine behind a :meth:`front`, at
        turbine pressure ratio ``pr_gt`` = P44/P41, with the power-turbine flow residual, with the
        health the front was computed with."""
        out = np.empty(NB)
        status = back_kernel(self.maps.packed, self.gas.code, f.health.values, cond.p0, float(ngc), float(pr_gt),
                             float(np_pct), f.values, self.solver.warm, out)
        if status != OK:
            raise envelope_error(status, f"gas path at NGc {ngc:.2f} %, P44/P41 {pr_gt:.4f}")
        return self.back_from(out)

    @staticmethod
    def back_from(out: np.ndarray) -> "Back":
        """The :class:`Back` a back kernel left in ``out`` (``B_*``)."""
        v = out.tolist()
        return Back(TurbineResult(*v[:4], bool(v[4]), v[5]), TurbineResult(*v[6:10], bool(v[10]), v[11]),
                    *v[12:18], out)


def pass_error(status: int, ngc: float, pr: float, pr_gt: float, wf: float) -> EnvelopeError:
    if status == TRIAL_POINT:
        return EnvelopeError(f"unphysical trial point NGc={ngc:.3f} %, Ps3/P2={pr:.4f}, "
                             f"P44/P41={pr_gt:.4f}, Wf={wf:.5f} kg/s")
    return envelope_error(status, f"gas path at NGc {ngc:.2f} %, Ps3/P2 {pr:.4f}, P44/P41 {pr_gt:.4f}, "
                                  f"Wf {wf:.5f} kg/s")
