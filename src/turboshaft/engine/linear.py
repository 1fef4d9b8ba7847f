"""Small-perturbation linear models of the engine at a trim, against the report's Appendix B.

The report's four model families (NASA TM-100991 pdf pp. 67-76), input Wf:

* **2-DOF** (Figs B1, B3, B5): states NG, NP, no heat sink;
* **3-DOF** (Figs B7, B9, B11): NG, NP, T41, with the station-4.1 heat sink; the report prints
  them as z_dot = A z + b Wf, x = z + d Wf: its T41 state is T41 less its direct response to
  fuel, d Wf (the lead-lag's feed-through, Eq. 63);
* **5-DOF** (Figs B2, B4, B6): NG, NP, P3, P41, P45, the volume dynamics (:mod:`.volumes`);
* **6-DOF** (Figs B8, B10, B12): the 5 and T41, as the 3-DOF.

All are extracted as the report does: central differences of the rates of
:class:`.dynamics.EngineTransient` at the trim, every integration suppressed (the quasi-steady
gas path has no other state; the 5- and 6-DOF models differentiate the volume-dynamics
engine instead). This engine's heat-sink state is the metal temperature T_m
(:mod:`.heat_sink`), so its model is first found in (NG, NP, T_m) with the output T41 =
c x + e Wf, then carried exactly into the report's coordinates by z = (..., c x): A_z =
M A M^-1, b_z = M b, d = e, with M the identity whose last row is c. A similarity transform,
so the eigenvalues are the engine's own. (The report extracted its T41 row from Eq. 64 with
T41 held while the others were perturbed; the exact transform differs from that by the T41ss
dependence on T41 itself, a few per cent of the row.)

Units inside are SI (rad/s, K, kg/s); :func:`report_model` converts the report's rpm, degR
and lbm/s once, where it reads them.

The NP row is not the engine's alone: the report linearized with its test load (a dynamometer
trimmed by a collective input, p. 25), whose inertia and torque-speed slope it does not print.
``J_load`` [kg m^2] and ``load_slope`` [N m s/rad, d(load torque)/d(Np)] stand for them;
:func:`identify_load` finds the two from the report's 2-DOF NP row (A_NP,NG fixes the inertia,
then A_NP,NP the slope), so that b_NP and the NP rows of the larger models are predictions, not fits.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from importlib import resources

import numpy as np

from turboshaft.engine import constants as k
from turboshaft.engine import units as u
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.dynamics import EngineTransient
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.stations import EngineState
from turboshaft.engine.volumes import volume_rates

#: How the report's own models behave (found by measurement; the report prints neither): its
#: 1-D maps are straight-segment table lookups and its derivatives central differences of about
#: 1 %. At hover its gas-generator turbine sits 0.0006 below an f7 breakpoint, so a 1 % secant
#: across the kink (-427 Btu/lbm per unit P45/P41) is what its A_NG,P45 shows (-424), not the
#: local slope of either segment (-526) nor of a smooth interpolant (-339). Extracted that way
#: this engine meets the report at 140 of 141 judged elements and 30 of 30 eigenvalues.
REPORT_METHOD = {"maps": "linear", "rel_step": 1e-2}
#: what a model is judged on (issue #11): elements at least 5 % of their row's largest within
#: 15 %, eigenvalues within 10 %
ELEMENT_TOLERANCE = 0.15
EIGENVALUE_TOLERANCE = 0.10
#: the report's figures by model and Table B.1 trim
REPORT_FIGURES = {
    2: {"hover": "b01", "level 80 kt": "b03", "descent 80 kt": "b05"},
    3: {"hover": "b07", "level 80 kt": "b09", "descent 80 kt": "b11"},
    5: {"hover": "b02", "level 80 kt": "b04", "descent 80 kt": "b06"},
    6: {"hover": "b08", "level 80 kt": "b10", "descent 80 kt": "b12"},
}
STATES = {2: ("NG", "NP"), 3: ("NG", "NP", "T41"), 5: ("NG", "NP", "P3", "P41", "P45"),
          6: ("NG", "NP", "P3", "P41", "P45", "T41")}
#: SI per report unit, by state (rpm for the speeds, psia for the pressures, degR for T41)
_UNIT = {"NG": u.RPM, "NP": u.RPM, "T41": u.RANKINE, "P3": u.PSI, "P41": u.PSI, "P45": u.PSI}


@dataclass
class LinearModel:
    """z_dot = A z + b Wf, outputs x = z + d Wf; z = (Ng, Np[, T41]) in rad/s and K, Wf in kg/s."""

    A: np.ndarray          # (n, n) [1/s and the states' unit ratios]
    b: np.ndarray          # (n,) [state unit/s per kg/s]
    d: np.ndarray          # (n,) [state unit per kg/s]: direct response of the outputs to fuel
    states: tuple[str, ...]
    source: str

    @property
    def eigenvalues(self) -> np.ndarray:
        return np.sort(np.linalg.eigvals(self.A).real)

    def in_report_units(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(A, b, d) as the report prints them: rpm, degR, lbm/s."""
        s = np.array([_UNIT[n] for n in self.states])
        return self.A * s[None, :] / s[:, None], self.b / s * u.LBM, self.d / s * u.LBM


def report_model(trim: str, dof: int = 2) -> LinearModel:
    """The report's ``dof``-state model (2, 3, 5 or 6) at ``trim`` (a Table B.1 name), in SI."""
    if dof not in REPORT_FIGURES:
        raise ValueError(f"the report's models have 2, 3, 5 or 6 states, not {dof!r}")
    if trim not in REPORT_FIGURES[dof]:
        raise ValueError(f"unknown trim {trim!r}; one of {', '.join(REPORT_FIGURES[dof])}")
    fig = REPORT_FIGURES[dof][trim]
    path = resources.files("turboshaft.data.t700") / "linear" / f"{fig}.csv"
    with path.open() as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    v = {(r["matrix"], r["row"], r["col"]): float(r["value"]) for r in rows}
    names = STATES[dof]
    s = np.array([_UNIT[n] for n in names])
    A = np.array([[v[("A", i, j)] for j in names] for i in names]) * s[:, None] / s[None, :]
    b = np.array([v[("b", i, "")] for i in names]) * s / u.LBM
    d = np.array([v.get(("d", i, ""), 0.0) for i in names]) * s / u.LBM
    return LinearModel(A, b, d, names, f"TM-100991 Fig. B{int(fig[1:])}")


def linearize(engine: TurboshaftEngine, trim: EngineState, cond: FlightCondition, J_load: float = 0.0,
              load_slope: float = 0.0, dof: int = 2, tct41: float = k.TCT41, rel_step: float = 1e-4) -> LinearModel:
    """The ``dof``-state model by central differences at ``trim`` (an equilibrium: the load
    torque is the trim's shaft torque, plus ``load_slope`` x the Np perturbation): 2 and 3
    (with the heat sink, ``tct41`` its Eq. 51 constant) on the quasi-steady gas path, 5 and 6
    (with the heat sink) on the engine with its volume dynamics (:mod:`.volumes`)."""
    if dof not in STATES:
        raise ValueError(f"dof must be 2, 3, 5 or 6, got {dof!r}")
    heat = dof in (3, 6)
    wf0, q0 = trim.Wf, trim.torque
    w0, p0 = trim.Ng / 100.0 * k.NG_RATED, trim.Np / 100.0 * k.NP_RATED
    if dof in (2, 3):
        tr = EngineTransient(engine, trim, cond, J_load=J_load, heat_sink=heat, tct41=tct41)
        x0 = np.array([w0, p0] + ([trim.T41] if heat else []))

        def f(x, wf):
            r = tr.rates(x[0], x[1], wf, q0 + load_slope * (x[1] - p0), cond, Tm=x[2] if heat else None)
            return np.array([r.dNg, r.dNp] + ([r.dTm, r.T41] if heat else []))
    else:
        x0 = np.array([w0, p0, trim.p3, trim.p41, trim.p44] + ([trim.T41] if heat else []))

        def f(x, wf):
            r = volume_rates(engine, cond, x[0], x[1], x[2], x[3], x[4], wf, q0 + load_slope * (x[1] - p0),
                             J_load, Tm=x[5] if heat else None, tct41=tct41)
            return np.array([r.dNg, r.dNp, r.dP3, r.dP41, r.dP45] + ([r.dTm, r.T41] if heat else []))

    n = len(x0)
    D = np.empty((len(f(x0, wf0)), n + 1))
    for j in range(n + 1):
        h = rel_step * (x0[j] if j < n else wf0)
        xp, xm, wp, wm = x0.copy(), x0.copy(), wf0, wf0
        if j < n:
            xp[j] += h
            xm[j] -= h
        else:
            wp, wm = wf0 + h, wf0 - h
        D[:, j] = (f(xp, wp) - f(xm, wm)) / (2 * h)
    A, b = D[:n, :n], D[:n, n]
    d = np.zeros(n)
    if heat:  # into the report's coordinates: the last state T41 - e Wf = c x (M: identity, last row c)
        M = np.eye(n)
        M[-1] = D[n, :n]
        A = M @ A @ np.linalg.inv(M)
        b = M @ b
        d[-1] = D[n, n]
    return LinearModel(A, b, d, STATES[dof], "turboshaft")


def identify_load(engine: TurboshaftEngine, trim: EngineState, cond: FlightCondition,
                  report: LinearModel) -> tuple[float, float]:
    """(J_load [kg m^2], load_slope [N m s/rad]) that make this engine's A_NP,NG and A_NP,NP
    equal the report's 2-DOF ones: the NP row scales as 1/(J_PT + J_load), A_NP,NP adds -slope/J."""
    m = linearize(engine, trim, cond)             # J_load 0, no slope: the engine's own torque derivatives
    J = k.J_PT * m.A[1, 0] / report.A[1, 0]
    dq_dnp = m.A[1, 1] * k.J_PT                   # d(PT torque)/d(Np) with the damping term
    slope = dq_dnp - report.A[1, 1] * J
    return J - k.J_PT, slope


def compare(ours: LinearModel, ref: LinearModel, significant: float = 0.05) -> list[dict]:
    """Element by element in the report's units: name, ours, the report's, relative error, and
    whether the element is at least ``significant`` of its row's largest in the report (the
    ones a linear model is judged on; the rest are differences of near-cancelling terms)."""
    (A, b, d), (Ar, br, dr) = ours.in_report_units(), ref.in_report_units()
    rows = []
    for i, ni in enumerate(ref.states):
        row_max = np.max(np.abs(Ar[i]))
        for j, nj in enumerate(ref.states):
            rows.append(_element(f"A_{ni},{nj}", A[i, j], Ar[i, j], row_max, significant))
        rows.append(_element(f"b_{ni}", b[i], br[i], abs(br[i]), significant))
        if np.any(dr):
            rows.append(_element(f"d_{ni}", d[i], dr[i], np.max(np.abs(dr)), significant))
    return rows


def _element(name, mine, theirs, scale, significant) -> dict:
    err = (float(mine) - float(theirs)) / abs(theirs) if theirs else None
    return {"element": name, "turboshaft": float(mine), "report": float(theirs),
            "error": err, "significant": bool(theirs) and bool(abs(theirs) >= significant * scale)}


def fit_tct41(engine_trims, loads, bounds=(0.02, 1.0)) -> tuple[float, float]:
    """TCT41 of Eq. (51) that brings this engine's 3-DOF T41 rows (A_T41,NG, A_T41,T41, b_T41,
    d_T41) closest to the report's at the given trims, in relative least squares. ``engine_trims``
    maps a Table B.1 name to (engine, state, cond); ``loads`` maps it to (J_load, slope).
    Returns (TCT41 in the report's lbm/(s degR^0.5) x s, rms relative error): a check of the
    report's printed 0.29 and of how Eq. 51 is read."""
    from scipy.optimize import minimize_scalar

    refs = {t: report_model(t, 3) for t in engine_trims}

    def cost(tct):
        errs = []
        for t, (eng, st, cond) in engine_trims.items():
            m = linearize(eng, st, cond, *loads[t], dof=3, tct41=tct * u.LBM / u.RANKINE**0.5)
            r = refs[t]
            for mine, theirs in ((m.A[2, 0], r.A[2, 0]), (m.A[2, 2], r.A[2, 2]), (m.b[2], r.b[2]), (m.d[2], r.d[2])):
                errs.append((mine - theirs) / theirs)
        return float(np.mean(np.square(errs)))

    res = minimize_scalar(cost, bounds=bounds, method="bounded", options={"xatol": 1e-4})
    return float(res.x), float(np.sqrt(res.fun))


def judge(trim: str, dof: int, gas: str | None = None, maps: str = "pchip", rel_step: float = 1e-4) -> dict:
    """The engine's ``dof``-state model at the Table B.1 trim ``trim`` beside the report's, element
    by element and by eigenvalue, with the verdicts of :data:`ELEMENT_TOLERANCE` and
    :data:`EIGENVALUE_TOLERANCE` (``gas``: a gas model name, None for the default; ``maps``: the
    maps' interpolation, "pchip" (default: the engine's C1 variant, whose small-step derivatives
    are local slopes of smooth maps) or the report's "linear" lookups (the engine as it runs, see
    :data:`turboshaft.engine.maps.DEFAULT_KIND`); ``rel_step``: the central
    differences' relative perturbation; :data:`REPORT_METHOD` is how the report extracted its
    models)."""
    from turboshaft.engine.maps import load_t700_maps
    from turboshaft.engine.report_tables import report_condition, trim_b1

    kw = {} if gas is None else {"gas": gas}
    eng, st = trim_b1(trim, TurboshaftEngine(maps=load_t700_maps(maps), **kw))
    cond = report_condition()
    J_load, slope = identify_load(eng, st, cond, report_model(trim, 2))
    ref = report_model(trim, dof)
    ours = linearize(eng, st, cond, J_load=J_load, load_slope=slope, dof=dof, rel_step=rel_step)
    rows = compare(ours, ref)
    fitted = ("A_NP,NG", "A_NP,NP") if dof == 2 else ("A_NP,NP",)   # the load's slope sets A_NP,NP in both
    for r in rows:
        if r["element"] in fitted:
            r["note"] = "fitted (the report's load)"
    ev, er = ours.eigenvalues, ref.eigenvalues
    ev_err = [(float(a) - float(b)) / abs(float(b)) for a, b in zip(ev, er)]
    # the printed 6-DOF hover matrix has an unstable mode (A_T41,T41 = +778.5), the other two a
    # complex pair: the figures' own spectra are then not the engine's, and are not judged
    spectrum = np.linalg.eigvals(ref.A)
    real_stable = bool(np.all(np.abs(spectrum.imag) < 1e-9) and np.all(spectrum.real < 0))
    judged = [r for r in rows if r["significant"] and "note" not in r]
    return {"trim": trim, "dof": dof, "source": ref.source, "elements": rows,
            "eigenvalues": {"turboshaft": ev.tolist(), "report": er.tolist(), "error": ev_err,
                            "report_real_and_stable": real_stable,
                            "report_complex": [str(np.round(z, 3)) for z in spectrum if abs(z.imag) > 1e-9]},
            "worst_element": max(judged, key=lambda r: abs(r["error"]))["element"] if judged else None,
            "elements_within": int(sum(abs(r["error"]) <= ELEMENT_TOLERANCE for r in judged)), "elements_judged": len(judged),
            "eigenvalues_within": int(np.sum(np.abs(ev_err) <= EIGENVALUE_TOLERANCE)) if real_stable else 0,
            "eigenvalues_judged": len(ev) if real_stable else 0,
            "load": {"J_load_kg_m2": J_load, "slope_N_m_s_per_rad": slope}}
