"""Training the tracking gain (:mod:`turboshaft.estimation.tracking`) over the engine's
operating range.

The operating points are drawn with a scrambled Sobol design over :data:`DOMAIN` — the flight
condition (H, Vx, the day's ISA deviation) and the spool speeds the engine runs at (Ng from
descents at light mass to climbs at 8,000 kg on a hot day, Np where the governor lets it swing
in manoeuvres) — not over the helicopter's level line: the gain is a property of the engine at
an operating point, whatever flight put it there. At each point the nominal engine is solved at
the point's speeds (:meth:`~turboshaft.engine.engine.TurboshaftEngine.trim_at_speed`, as the
onboard model is) and perturbed in each health parameter and each speed (one-sided differences
of ln y, y the residual channels p3, p44, T44, T45, T3 and T2
(:data:`~turboshaft.estimation.tracking.GAIN_RESIDUALS`), steps :data:`HEALTH_STEP`, :data:`DAY_STEP`
and :data:`SPEED_STEP`): J (6 x 4: the health and the day) and J_op (6 x 2). The
weighted least-squares gain G = (J' W J)^-1 J' W, W^-1 = S_y + J_op S_op J_op' (the sensors'
noise of :data:`turboshaft.signals.DEFAULT_NOISE`, relative, and that of Ng and Np), is the
target, with the health's sensitivity to the day S = -(J_h' W J_h)^-1 J_h' W J_d
(the day held: what refers each frame's health to the flight's day; :func:`training_targets`): 27 outputs of
one MRR-LSSVR on the five inputs of :data:`GAIN_INPUTS`.

Each point also records the contraction of the loop, the spectral radius of I - G J with the
*learned* G at the perturbed health: where it reaches 1 the loop would not converge, and the
fit is refused (:func:`check_contraction`).
"""

from __future__ import annotations

import hashlib
import json
import time
from dataclasses import dataclass

import numpy as np

from turboshaft._version import __version__
from turboshaft.estimation.parity import DAY_STEP, HEALTH_STEP, SPEED_STEP, residual_covariance, sensitivities
from turboshaft.estimation.tracking import DAY_SENSITIVITY, GAIN_INPUTS, GAIN_RESIDUALS, KIND, UNKNOWNS, gain_names
from turboshaft.fileio import cache_dir, load_cache, to_stderr
from turboshaft.signals import ESTIMATED, FULL_SCALE, UNITS

#: the residual channels the gain is trained on (its columns), in this order everywhere here
CH = GAIN_RESIDUALS

#: the operating range drawn: name -> (low, high); H [m], Vx [m/s], delta_T [K], Ng [%], Np [%]
DOMAIN = {"H": (0.0, 1000.0), "Vx": (0.0, 50.0), "delta_T": (-20.0, 30.0), "Ng": (76.0, 100.0), "Np": (97.0, 103.0)}
#: the training settings, by cross-validation on the operating points (``train --tracking --select``,
#: :mod:`.tracking_search`: v 0.3-1.2, gamma 2^2-2^18, Q 100-600), fitting G and S as shipped:
#: v 0.45, gamma 2^4, Q 450, held-out G error 8.61 % and worst held-out contraction 0.457 (the
#: settings before, v 0.45, gamma 2^6, Q 300, chosen when the search fitted G alone: 8.72 % and
#: 0.538, over the 0.5 limit). Flown on the 16 suite flights x 5 seeds, the change moved no flight's
#: mean worst-window E1 by more than 0.11 point (within each flight's spread over the seeds), nor
#: HPP or SMC by more than 0.02 point; the paper's nine points 0.773 / 1.45 % both (10 seeds).
SETTINGS = {"n_points": 4096, "Q": 450, "gamma": 2.0**4, "v": 0.45, "seed": 1}


@dataclass
class GainData:
    """The operating points and their sensitivities."""

    X: np.ndarray        # (n, 5) GAIN_INPUTS: H [m], Vx [m/s], Ng [%], Np [%], T2 [K]
    J: np.ndarray        # (n, 6, 4) d ln y / d (D_com, D_gas, D_pow [1], delta_T [K])
    J_op: np.ndarray     # (n, 6, 2) d ln y / d (Ng, Np) [1/%]
    y: np.ndarray        # (n, 6) the nominal residual channels: p3 [Pa], p44 [Pa], T44, T45, T3, T2 [K]
    delta_T: np.ndarray  # (n,) the day [K]
    key: str


_ENGINE: dict = {}


def sensitivity(point) -> list[float] | None:
    """J, J_op, y, T2 at one operating point (H, Vx, delta_T, Ng, Np) of the nominal engine,
    flattened (:func:`turboshaft.estimation.parity.sensitivities`); None where the engine has no
    steady state there (a corner beyond the maps)."""
    from turboshaft.engine.condition import FlightCondition
    from turboshaft.engine.engine import TurboshaftEngine
    from turboshaft.errors import TurboshaftError

    H, Vx, dT, ng, np_ = (float(v) for v in point)
    engine = _ENGINE.setdefault("engine", TurboshaftEngine())
    try:
        J, J_op, y, T2 = sensitivities(engine, FlightCondition(H, Vx, dT), ng, np_)
    except (TurboshaftError, ValueError):
        return None
    return [*J.ravel(), *J_op.ravel(), *y, T2]


def gains(data: GainData) -> np.ndarray:
    """The weighted least-squares gain at every point: (n, 4, 6)."""
    return _weighted_solutions(data)[0]


def _weighted_solutions(data: GainData) -> tuple[np.ndarray, np.ndarray]:
    """G and S = dD/d delta_T [1/K] (the day held: the conditional least-squares health's
    sensitivity to the day it is read on) at every point, from one weighting W per point."""
    G = np.empty((len(data.X), len(UNKNOWNS), len(CH)))
    S = np.empty((len(data.X), len(ESTIMATED)))
    h = len(ESTIMATED)
    for i, (J, J_op, y) in enumerate(zip(data.J, data.J_op, data.y)):
        W = np.linalg.inv(residual_covariance(y, J_op))
        G[i] = np.linalg.solve(J.T @ W @ J, J.T @ W)
        Jh = J[:, :h]
        S[i] = -np.linalg.solve(Jh.T @ W @ Jh, Jh.T @ W @ J[:, h])
    return G, S


def training_targets(data: GainData) -> np.ndarray:
    """What the gain model learns at every point: G's 24 entries (row-major), then S's 3."""
    G, S = _weighted_solutions(data)
    return np.column_stack([G.reshape(len(G), -1), S])


def _key(n: int, seed: int) -> str:
    from turboshaft.training.data import _source_hash

    spec = {"domain": DOMAIN, "n": n, "seed": seed, "steps": [HEALTH_STEP, SPEED_STEP], "version": __version__,
            "channels": list(CH), "unknowns": list(UNKNOWNS), "day_step": DAY_STEP,
            "source": _source_hash()}
    return hashlib.sha256(json.dumps(spec, sort_keys=True).encode()).hexdigest()[:16]


def design(n: int, seed: int, box: dict = DOMAIN) -> np.ndarray:
    """``n`` points of a scrambled Sobol sequence over ``box`` (name -> (low, high), its order):
    by default operating points (H, Vx, delta_T, Ng, Np) over :data:`DOMAIN`."""
    from scipy.stats import qmc

    lo, hi = (np.array([box[k][i] for k in box]) for i in (0, 1))
    return lo + qmc.Sobol(len(box), seed=seed).random(n) * (hi - lo)


def gain_data(n: int = SETTINGS["n_points"], seed: int = SETTINGS["seed"], workers: int | None = None,
              use_cache: bool = True, log=None) -> GainData:
    """The sensitivities at ``n`` Sobol points (cached under the code's hash), on ``workers``
    processes, progress shown with ``log``."""
    from turboshaft.parallel.progress import map_with_progress

    key = _key(n, seed)
    path = cache_dir() / f"gain-{key}.npz"
    cached = load_cache(path, ("X", "J", "J_op", "y", "delta_T"), log=log or to_stderr) if use_cache else None
    if cached is not None:
        return GainData(cached["X"], cached["J"], cached["J_op"], cached["y"], cached["delta_T"], key)
    points = design(n, seed)
    rows = map_with_progress(sensitivity, points, "operating points", log, workers, every=5.0, unit="points",
                             chunksize=16)
    ok = np.array([r is not None for r in rows])
    if ok.mean() < 0.95:
        raise RuntimeError(f"only {ok.sum()} of {n} operating points have a steady state: the domain "
                           f"{DOMAIN} reaches beyond the engine's maps")
    data = as_gain_data(points[ok], [r for r in rows if r is not None], key)
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez(tmp, X=data.X, J=data.J, J_op=data.J_op, y=data.y, delta_T=data.delta_T)
    tmp.replace(path)
    return data


def as_gain_data(points: np.ndarray, rows, key: str = "") -> GainData:
    """GainData from operating points (H, Vx, delta_T, Ng, Np) and their :func:`sensitivity` rows."""
    P, R = np.atleast_2d(np.asarray(points, float)), np.atleast_2d(np.asarray(rows, float))
    m, u = len(CH), len(UNKNOWNS)
    X = np.column_stack([P[:, 0], P[:, 1], P[:, 3], P[:, 4], R[:, m * u + 3 * m]])
    return GainData(X, R[:, :m * u].reshape(-1, m, u), R[:, m * u:m * u + 2 * m].reshape(-1, m, 2),
                    R[:, m * u + 2 * m:m * u + 3 * m], P[:, 2], key)


def fit_gain(data: GainData, Q: int = SETTINGS["Q"], v: float = SETTINGS["v"], gamma: float = SETTINGS["gamma"],
             rows=None):
    """MRR-LSSVR from the operating point to the 24 entries of G and the 3 of S
    (:func:`training_targets`; on ``rows`` of the data, all by default)."""
    from turboshaft.learning import MRRLSSVR

    rows = np.arange(len(data.X)) if rows is None else rows
    X, G = data.X[rows], training_targets(data)[rows]
    lo, hi = X.min(axis=0), X.max(axis=0)
    return MRRLSSVR(Q=int(Q), gamma=float(gamma), v=float(v), input_ranges=list(zip(lo, hi))).fit(
        X, G, input_names=list(GAIN_INPUTS), output_names=[*gain_names(), *DAY_SENSITIVITY],
        input_units=[UNITS[c] for c in GAIN_INPUTS],
        output_units=["1"] * (G.shape[1] - len(DAY_SENSITIVITY)) + ["1/K"] * len(DAY_SENSITIVITY))


def contraction(model, data: GainData, rows=None) -> np.ndarray:
    """Spectral radius of I - G_learned J at each point: below 1 the loop converges there, and
    the smaller, the faster (0: one step)."""
    rows = np.arange(len(data.X)) if rows is None else rows
    k = len(UNKNOWNS) * len(CH)
    G = model.predict(data.X[rows])[:, :k].reshape(len(rows), len(UNKNOWNS), len(CH))
    M = np.eye(len(UNKNOWNS)) - G @ data.J[rows]
    return np.abs(np.linalg.eigvals(M)).max(axis=1)


def check_contraction(model, data: GainData, limit: float = 0.5) -> float:
    """The worst contraction over the points; refuse a gain that would not converge fast."""
    rho = contraction(model, data)
    if rho.max() >= limit:
        i = int(np.argmax(rho))
        raise RuntimeError(f"the learned gain converges too slowly at {dict(zip(GAIN_INPUTS, data.X[i].round(2)))}: "
                           f"spectral radius of I - G J {rho[i]:.3f} (limit {limit})")
    return float(rho.max())


def gain_errors(model, data: GainData, rows) -> dict:
    """Held-out relative error of the learned G (each entry against the mean size of that
    entry) and the loop's contraction there."""
    G = gains(data)[rows].reshape(len(rows), -1)
    err = np.abs(model.predict(data.X[rows])[:, :G.shape[1]] - G) / np.abs(G).mean(axis=0)
    rho = contraction(model, data, rows)
    return {"G_rel_mean": float(err.mean()), "G_rel_p95": float(np.percentile(err, 95)),
            "contraction_max": float(rho.max()), "contraction_mean": float(rho.mean())}


def train(out_path, data: GainData | None = None, log=print, selection: dict | None = None, **settings) -> dict:
    """Fit the gain with :data:`SETTINGS` (overridden by ``settings``) on the whole design, check
    it, save it as a model file (with ``selection``, the cross-validation that chose the settings:
    :mod:`turboshaft.training.tracking_search`); returns what was measured."""
    from turboshaft.learning import save_model

    s = {**SETTINGS, **settings}
    data = data or gain_data(s["n_points"], s["seed"], log=log)
    t0 = time.perf_counter()
    model = fit_gain(data, s["Q"], s["v"], s["gamma"])
    fit_s = time.perf_counter() - t0
    rho = check_contraction(model, data)
    extra = {"kind": KIND, "residual_channels": list(CH), "unknowns": list(UNKNOWNS), "settings": s, "domain": DOMAIN,
             "envelope": {"delta_T_K": list(DOMAIN["delta_T"])}, "data_key": data.key,
             "contraction_max": rho, "fit_seconds": fit_s}
    if selection is not None:
        extra["selection"] = {"chosen": selection["chosen"], "on_edge": selection["on_edge"], "rows": selection["rows"]}
    path = save_model(model, out_path, extra=extra)
    log(f"tracking gain: {len(data.X)} operating points, Q = {s['Q']}, v = {s['v']}: fitted in {fit_s:.1f} s, "
        f"worst contraction {rho:.3f}; wrote {path}")
    return {"path": str(path), "fit_seconds": fit_s, "contraction_max": rho, "points": len(data.X)}


#: the health drawn beside the operating range for PS over it: D_com, D_gas [1] down, D_pow up,
#: to the training grid's full scale
RANGE_HEALTH = {"D_com": (-FULL_SCALE, 0.0), "D_gas": (-FULL_SCALE, 0.0), "D_pow": (0.0, FULL_SCALE)}


def range_state(point) -> list[float] | None:
    """The PS candidates and T2 (their units) of the engine at one operating point with a
    health, (H, Vx, delta_T, Ng, Np, D_com, D_gas, D_pow); None where it has no steady state."""
    from turboshaft.engine.condition import FlightCondition
    from turboshaft.engine.engine import TurboshaftEngine
    from turboshaft.engine.health import Health
    from turboshaft.errors import TurboshaftError
    from turboshaft.training.data import CANDIDATES

    H, Vx, dT, ng, np_, *d = (float(v) for v in point)
    engine = _ENGINE.setdefault("engine", TurboshaftEngine())
    try:
        st = engine.trim_at_speed(FlightCondition(H, Vx, dT), ng, np_, health=Health(**dict(zip(ESTIMATED, d))))
    except (TurboshaftError, ValueError):
        return None
    values = st.as_dict()
    return [float(values[n]) for n in (*CANDIDATES, "T2")]


def range_states(n: int = 1024, seed: int = 2, workers: int | None = None, log=None) -> tuple[dict, np.ndarray]:
    """``n`` steady states over the engine's operating range (:data:`DOMAIN`) and the health
    (:data:`RANGE_HEALTH`), a scrambled Sobol design over both: (the PS candidates and T2 by
    name, the health n x 3), the states without a steady state left out."""
    from turboshaft.parallel.progress import map_with_progress
    from turboshaft.training.data import CANDIDATES

    points = design(n, seed, {**DOMAIN, **RANGE_HEALTH})
    rows = map_with_progress(range_state, points, "operating-range states", log, workers, every=5.0, unit="states",
                             chunksize=16)
    ok = [i for i, r in enumerate(rows) if r is not None]
    if len(ok) < 0.9 * n:
        raise RuntimeError(f"only {len(ok)} of {n} operating-range states have a steady state")
    V = np.array([rows[i] for i in ok])
    return {name: V[:, j] for j, name in enumerate((*CANDIDATES, "T2"))}, points[ok][:, len(DOMAIN):]
