"""A matching's solves on the gas-path pass (:mod:`.matching`): its residual function, its
compiled Newton solve (with the state at the solution in the same call) and its Jacobian —
what every trim of :class:`~turboshaft.engine.engine.TurboshaftEngine` is built on."""

from __future__ import annotations

import numpy as np

from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.health import Health
from turboshaft.engine.matching import UNKNOWNS, Matching
from turboshaft.engine.pass_kernels import NB, NF, NS
from turboshaft.engine.passes import GasPathPasses, pass_error
from turboshaft.engine.solver import NewtonResult, newton_result
from turboshaft.engine.solves import matching_jacobian, matching_residual, solve_matching
from turboshaft.engine.stations import EngineState
from turboshaft.jit import OK, envelope_error


class MatchingSolves(GasPathPasses):
    """The solves of a matching on an engine's pass (the attributes
    :class:`~turboshaft.engine.engine.TurboshaftEngine` sets)."""

    def matching_args(self, matching: Matching, cond: FlightCondition, held: dict[str, float], np_pct: float = 100.0,
                      load_power: float | None = None, health: Health | None = None, gg_excess: float = 0.0,
                      T_metal: float = 0.0) -> tuple:
        """What the compiled solves of ``matching`` take ahead of their unknowns
        (:func:`~.solves.solve_matching`'s arguments up to ``guess``): ``held`` the values of the
        unknowns that are not free (names of :data:`UNKNOWNS`), ``load_power`` [W] the demand of
        a ``pt_power`` residual, ``gg_excess`` [W] what the gas-generator turbine gives beyond
        the compressor's need (0 in balance; J omega domega/dt while the spool accelerates,
        Eq. 45), ``T_metal`` [K] the station-4.1 heat sink's metal temperature (0: no heat sink;
        :mod:`.heat_sink`). One builder for every trim."""
        if len(held) + len(matching.free) != len(UNKNOWNS) or not all(n in UNKNOWNS for n in held):
            missing = set(UNKNOWNS) - set(matching.free) - set(held)
            raise ValueError(f"{', '.join(sorted(missing)) or 'the held unknowns'} neither free nor held")
        if matching.with_load and load_power is None:
            raise ValueError("the load-power residual needs load_power [W]")
        base = np.zeros(4)
        for i, n in enumerate(UNKNOWNS):
            if n in held:
                base[i] = held[n]
        return (self.maps.packed, self.gas.code, self.health_of(health).values, cond.T2, cond.p2, cond.p0, base,
                matching.slots, matching.picked, 4 if matching.with_load else 3, float(np_pct),
                float(load_power) if matching.with_load else 0.0, float(gg_excess), float(T_metal), self.solver.warm)

    def residuals(self, matching: Matching, cond: FlightCondition, held: dict[str, float], np_pct: float = 100.0,
                  load_power: float | None = None, health: Health | None = None, gg_excess: float = 0.0,
                  T_metal: float = 0.0):
        """The residual function x -> r of ``matching`` (``x`` the free unknowns in its order;
        the other arguments as :meth:`matching_args`'), for a caller's own use: the engine's
        solves run compiled (:meth:`solve`)."""
        args = self.matching_args(matching, cond, held, np_pct, load_power, health, gg_excess, T_metal)
        scratch = (np.empty(NF), np.empty(NB), np.empty(args[9]), np.empty(4))
        kernel_args = args[:9] + args[10:] + scratch

        def fun(x):
            r = np.empty(len(matching.residuals))
            status = matching_residual(kernel_args, np.asarray(x, dtype=float), r)
            if status != OK:
                v = args[6].copy()
                v[args[7]] = x
                raise pass_error(status, *v)
            return r

        return fun

    def solve(self, matching: Matching, cond: FlightCondition, held: dict[str, float], x0, np_pct: float = 100.0,
              load_power: float | None = None, health: Health | None = None, gg_excess: float = 0.0,
              tol: float = 1e-9, max_iter: int = 40, jacobian: np.ndarray | None = None,
              chord: bool = False) -> NewtonResult:
        """Newton's solve of ``matching`` from ``x0`` (its free unknowns), compiled
        (:func:`~.solves.newton_kernel`: ``jacobian`` a start chord, ``chord`` keeps it while its
        steps are taken in full); the other arguments as :meth:`matching_args`'."""
        return self._solve(matching, cond, held, x0, np_pct, load_power, health, gg_excess, tol, max_iter, jacobian,
                           chord)[0]

    def _solve(self, matching: Matching, cond: FlightCondition, held: dict[str, float], x0, np_pct: float = 100.0,
               load_power: float | None = None, health: Health | None = None, gg_excess: float = 0.0,
               tol: float = 1e-9, max_iter: int = 40, jacobian: np.ndarray | None = None, chord: bool = False,
               accept: float = 0.0, record: bool = True, T_metal: float = 0.0) -> tuple[NewtonResult, EngineState | None]:
        """:meth:`solve`, and with ``record`` the state at the solution (as :meth:`gas_path` gives
        it) where it converged or stopped with its residual below ``accept`` (else None): one
        compiled call. ``T_metal`` as :meth:`matching_args`'."""
        args = self.matching_args(matching, cond, held, np_pct, load_power, health, gg_excess, T_metal)
        n = len(matching.free)
        x, r = np.array(x0, dtype=float), np.empty(n)
        J = np.array(jacobian, dtype=float) if jacobian is not None else np.empty((n, n))
        sv = np.empty(NS)
        out, status = solve_matching(*args, x, r, J, matching._typical, float(tol), int(max_iter),
                                     jacobian is not None, bool(chord), float(accept) if record else -1.0, sv)
        res = newton_result(*out, x, r, J, matching.names, "the gas path")
        if status < 0:
            return res, None
        v = args[6].copy()
        v[matching.slots] = x
        if status != OK:
            raise pass_error(status, *v)
        return res, self._state(cond, v[0], v[1], v[2], np_pct, sv, self.health_of(health), True, res.n_iter,
                                res.residual_norm)

    def jacobian(self, matching: Matching, cond: FlightCondition, held: dict[str, float], x, np_pct: float = 100.0,
                 health: Health | None = None, load_power: float | None = None,
                 steps=None, T_metal: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """(residuals, their forward-difference Jacobian) of ``matching`` at ``x`` (its free
        unknowns), steps ``steps`` (default 1e-6 of each unknown's typical value), compiled; the
        other arguments as :meth:`matching_args`'."""
        args = self.matching_args(matching, cond, held, np_pct, load_power, health, T_metal=T_metal)
        n = len(matching.free)
        x = np.array(x, dtype=float)
        r, J = np.empty(n), np.empty((n, n))
        h = 1e-6 * matching.typical if steps is None else np.asarray(steps, dtype=float)
        status = matching_jacobian(*args, x, r, J, h)
        if status != OK:
            raise envelope_error(status, "the gas path's Jacobian")
        return r, J
