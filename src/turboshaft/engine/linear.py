"""Small-perturbation linear models of the engine at a trim, against the report's Appendix B.

The 2-DOF model (NASA TM-100991 Figs B1, B3, B5: states NG, NP, input Wf) is extracted as the
report does: central differences of the spool accelerations of :class:`.dynamics.EngineTransient`
at the trim, with every integration suppressed (the quasi-steady gas path has no other state).
Units inside are SI (rad/s, kg/s); :func:`report_model` converts the report's rpm and lbm/s
once, where it reads them.

The NP row is not the engine's alone: the report linearized with its test load (a dynamometer
trimmed by a collective input, p. 25), whose inertia and torque-speed slope it does not print.
``J_load`` [kg m^2] and ``load_slope`` [N m s/rad, d(load torque)/d(Np)] stand for them;
:func:`identify_load` finds the two from the report's NP row (A_NP,NG fixes the inertia, then
A_NP,NP the slope), so that b_NP is a prediction, not a fit. The 3- and 6-DOF models (heat
sink) and the 5- and 6-DOF models (volume dynamics P3, P41, P45) need states this engine does
not have yet.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from importlib import resources

import numpy as np

from turboshaft.engine import constants as k
from turboshaft.engine import units as u
from turboshaft.engine.dynamics import EngineTransient
from turboshaft.engine.engine import FlightCondition, TurboshaftEngine
from turboshaft.engine.stations import EngineState

STATES = ("NG", "NP")
#: the report's 2-DOF figures by Table B.1 trim
REPORT_FIGURES = {"hover": "b01", "level 80 kt": "b03", "descent 80 kt": "b05"}


@dataclass
class LinearModel:
    """x_dot = A x + b Wf, x = (Ng, Np) [rad/s], Wf [kg/s]."""

    A: np.ndarray          # (2, 2) [1/s]
    b: np.ndarray          # (2,) [rad/s^2 per kg/s]
    source: str

    @property
    def eigenvalues(self) -> np.ndarray:
        return np.sort(np.linalg.eigvals(self.A).real)

    def in_report_units(self) -> tuple[np.ndarray, np.ndarray]:
        """(A [1/s], b [rpm/s per lbm/s]) as the report prints them."""
        return self.A.copy(), self.b / u.RPM * u.LBM


def report_model(trim: str) -> LinearModel:
    """The report's 2-DOF model at ``trim`` (a key of REPORT_FIGURES), in SI."""
    if trim not in REPORT_FIGURES:
        raise ValueError(f"unknown trim {trim!r}; one of {', '.join(REPORT_FIGURES)}")
    fig = REPORT_FIGURES[trim]
    path = resources.files("turboshaft.data.t700") / "linear" / f"{fig}.csv"
    with path.open() as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    v = {(r["matrix"], r["row"], r["col"]): float(r["value"]) for r in rows}
    A = np.array([[v[("A", i, j)] for j in STATES] for i in STATES])
    b = np.array([v[("b", i, "")] for i in STATES]) * u.RPM / u.LBM
    return LinearModel(A, b, f"TM-100991 Fig. B{int(fig[1:])}")


def linearize(engine: TurboshaftEngine, trim: EngineState, cond: FlightCondition, J_load: float = 0.0,
              load_slope: float = 0.0, rel_step: float = 1e-4) -> LinearModel:
    """Central differences of the spool accelerations at ``trim`` (an equilibrium: the load
    torque is the trim's shaft torque, plus ``load_slope`` x the Np perturbation)."""
    tr = EngineTransient(engine, trim, cond, J_load=J_load)
    w0, p0, wf0, q0 = tr.Ng, tr.Np, trim.Wf, trim.torque

    def rates(w, p, wf):
        r = tr.rates(w, p, wf, q0 + load_slope * (p - p0), cond)
        return np.array([r.dNg, r.dNp])

    x0 = np.array([w0, p0])
    A = np.empty((2, 2))
    for j in range(2):
        h = rel_step * x0[j]
        xp, xm = x0.copy(), x0.copy()
        xp[j] += h
        xm[j] -= h
        A[:, j] = (rates(*xp, wf0) - rates(*xm, wf0)) / (2 * h)
    h = rel_step * wf0
    b = (rates(w0, p0, wf0 + h) - rates(w0, p0, wf0 - h)) / (2 * h)
    return LinearModel(A, b, "turboshaft")


def identify_load(engine: TurboshaftEngine, trim: EngineState, cond: FlightCondition,
                  report: LinearModel) -> tuple[float, float]:
    """(J_load [kg m^2], load_slope [N m s/rad]) that make this engine's A_NP,NG and A_NP,NP
    equal the report's: the NP row scales as 1/(J_PT + J_load), A_NP,NP adds -slope/J."""
    m = linearize(engine, trim, cond)             # J_load 0, no slope: the engine's own torque derivatives
    J = k.J_PT * m.A[1, 0] / report.A[1, 0]
    dq_dnp = m.A[1, 1] * k.J_PT                   # d(PT torque)/d(Np) with the damping term
    slope = dq_dnp - report.A[1, 1] * J
    return J - k.J_PT, slope
