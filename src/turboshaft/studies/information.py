"""How well the sensors can tell the deteriorations apart at all: the Cramér-Rao bound of one
frame, and an estimator's own per-frame noise for comparison.

At an operating point (the coupled trim at H [m], Vx [m/s] with the health given), the engine
model is linearized: the measured p3, p44 [Pa], T44, T45 [K] as functions of
theta = (D_com, D_gas, D_pow, Ng, Np, H, Vx), the spool speeds and flight condition being
measured too (directly, with their own noise). With the sensor model's Gaussian noise
(:data:`turboshaft.sensors.DEFAULT_NOISE`) the Fisher information of one frame is
G^T R^-1 G; no unbiased estimator of the deteriorations has a smaller per-frame standard
deviation than the square roots of the first three diagonal entries of its inverse. An
estimator's own per-frame standard deviation is ||J_j * sigma|| from its Jacobian J with
respect to the eight channels (central differences at a tenth of each channel's noise).

Averaged over n independent frames the bound falls as 1 / sqrt(n): :func:`e1_floor` gives the
E1 (paper's definition) an estimator at the bound would show, in expectation, for a mean of n
frames.

**The day.** An estimator that reads the day from T2 (any estimator that holds off the level
line it was trained on) pays for it: :func:`window_bound` adds the day's ISA deviation to the
unknowns and T2 to the measurements, and a flight's time structure — the health is constant
since its last change (``health_frames``), the day over the whole flight (``day_frames``, the
frames before the change carrying another, unknown health). Measured with it (issue 20): the
gas path says almost nothing of the day (its own per-frame information on it is that of a
sensor of 9 to 2,700 K of noise, the health being unknown), so with it the day comes from T2
alone, and at a fixed spool speed one kelvin of it is 0.008-0.012 of D_com: that, not the
estimator, is what an E1 relative to a true -0.01 is limited by. T3 (T2 times the compressor's
temperature ratio) reads the day: with it (``channels``, by default the contract's
:data:`~turboshaft.signals.RESIDUAL_CHANNELS`) the day's bound over 40 s falls from 0.035 to 0.015 K
and the nine points' floor from 1.29 / 2.34 % (mean / worst) to 0.70 / 1.08 %.

**A drift.** :func:`drift_bound` is the floor of a window whose health moves along a line (its
level and rate unknown, every frame since the drift began): the floor of an estimator *told*
the drift is straight and when it started. On the suite's slow_drift (D_com 0 -> -0.02 and D_gas
0 -> -0.015 over 240 s), seed 0's operating points, measured: 2.12 % at 60-70 s, 0.82 % at
120-130 s, 0.46 % at 180-190 s — at 60 s the true D_gas is -0.004, and 2 % of it is 8e-5, the
bound's own standard deviation there (7.7e-5).

**The worst window.** A flight is judged by the mean over seeds of its worst window's E1, which
an estimator at the bound in every window shows above the largest of the windows' floors (the
mean of a maximum is not the maximum of the means): :func:`worst_window_floor` is that like-with-
like floor, 3-9 % above the largest window's on the suite. And what is judged is the window's
*mean* of per-frame estimates: an estimator at the bound at every frame (each frame's estimate from
the frames up to it; ``every_frame``, :func:`window_mean_moments`) shows 1-37 % more per window
than the bound on the window's end, which only an estimator undoing its earlier frames in its last
one reaches (descent_cruise's worst window 1.17 -> 1.29 %, accel_decel's 0.76 -> 0.88 %).

Why one file of some 390 lines: one problem, the Fisher information of the gas path, read from
one frame (:func:`information_bound`, :func:`frame_information`) to a window's health and day
(:func:`window_bound`, :func:`drift_bound`), a flight's windows (:func:`flight_floors`) and their
worst (:func:`worst_window_floor`); each reads the one before, and the report and the tests read
them together.
"""

from __future__ import annotations

import numpy as np

from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import Health
from turboshaft.estimation.interface import ESTIMATED
from turboshaft.evaluation.metrics import e1_components
from turboshaft.signals import CHANNELS, DEFAULT_NOISE, GAS_CHANNELS, RESIDUAL_CHANNELS, Measurements, noise_sd


def operating_point(H: float, Vx: float, health: dict):
    """The steady state of the coupled plant (engine at the rotor's power) and its channels."""
    from turboshaft.plant import coupled_trim

    st, _ = coupled_trim(H, Vx, Health(**health))
    return st, Measurements.of_state(st).as_array().copy()


def information_bound(H: float, Vx: float, health: dict) -> np.ndarray:
    """Per-frame Cramér-Rao bound [1] on the standard deviation of D_com, D_gas, D_pow from the
    paper's eight channels (its gas path p3, p44, T44, T45; what its estimators read)."""
    st, x0 = operating_point(H, Vx, health)
    eng = TurboshaftEngine()
    d0 = np.array([health.get(k, 0.0) for k in ESTIMATED])

    def gas(d, ng, np_, h, vx):
        s = eng.trim_at_speed(FlightCondition(h, vx), ng, np_, tol=1e-10,
                              health=Health(**dict(zip(ESTIMATED, map(float, d)))))
        return np.array([getattr(s, c) for c in GAS_CHANNELS])

    theta0 = np.r_[d0, st.Ng, st.Np, H, Vx]
    steps = np.array([1e-4, 1e-4, 1e-4, 0.01, 0.01, 1.0, 0.1])

    def f(theta):
        return gas(theta[:3], *theta[3:])

    G = np.zeros((len(GAS_CHANNELS) + 4, len(theta0)))
    f0 = f(theta0)
    for j, h in enumerate(steps):
        e = np.zeros(len(theta0))
        e[j] = h
        if j >= 5 and theta0[j] - h < 0:     # H, Vx at 0: one-sided
            G[: len(GAS_CHANNELS), j] = (f(theta0 + e) - f0) / h
        else:
            G[: len(GAS_CHANNELS), j] = (f(theta0 + e) - f(theta0 - e)) / (2 * h)
    for i in range(4):                   # Ng, Np, H, Vx are measured directly
        G[len(GAS_CHANNELS) + i, 3 + i] = 1.0
    z_names = (*GAS_CHANNELS, "Ng", "Np", "H", "Vx")
    sig = np.array([noise_sd(n, x0[CHANNELS.index(n)]) for n in z_names])
    fisher = G.T @ (G / sig[:, None] ** 2)
    return np.sqrt(np.diag(np.linalg.inv(fisher))[:3])


#: the unknowns of :func:`window_bound`'s linearization, then the nuisances measured directly each frame
_THETA = (*ESTIMATED, "delta_T", "Ng", "Np", "H", "Vx")
#: finite-difference steps: health [1], day [K], Ng, Np [%], H [m], Vx [m/s]
_STEPS = (1e-4, 1e-4, 1e-4, 0.05, 0.01, 0.01, 1.0, 0.1)


def gas_path_jacobian(H: float, Vx: float, delta_T: float, Ng: float, Np: float, health: dict,
                      engine: TurboshaftEngine | None = None, channels=RESIDUAL_CHANNELS) -> tuple[np.ndarray, np.ndarray]:
    """The onboard model (steady, at the spool speeds) linearized: ``(z0, J)``, z = (ln y for y in
    ``channels`` — by default p3, p44, T44, T45, T3 —, then T2 [K]) and J = dz / d theta for theta = (D_com, D_gas, D_pow [1], delta_T [K],
    Ng, Np [%], H [m], Vx [m/s]) (:data:`_THETA`), by central differences (one-sided at H or Vx = 0).
    At H [m], Vx [m/s], delta_T [K] (the ISA deviation), Ng, Np [%] and ``health`` (D_* [1])."""
    eng = engine or TurboshaftEngine()
    theta0 = np.array([*(health.get(k, 0.0) for k in ESTIMATED), delta_T, Ng, Np, H, Vx], float)

    def z(theta):
        cond = FlightCondition(theta[6], theta[7], theta[3])
        s = eng.trim_at_speed(cond, theta[4], theta[5], tol=1e-10,
                              health=Health(**dict(zip(ESTIMATED, map(float, theta[:3])))))
        return np.array([*np.log([getattr(s, c) for c in channels]), cond.T2])

    z0 = z(theta0)
    J = np.zeros((len(z0), len(theta0)))
    for j, h in enumerate(_STEPS):
        e = np.zeros(len(theta0))
        e[j] = h
        if j >= 6 and theta0[j] - h < 0:
            J[:, j] = (z(theta0 + e) - z0) / h
        else:
            J[:, j] = (z(theta0 + e) - z(theta0 - e)) / (2 * h)
    return z0, J


def frame_information(H: float, Vx: float, jacobian, noise: dict | None = None,
                      channels=RESIDUAL_CHANNELS) -> np.ndarray:
    """One frame's Fisher information (4 x 4) on (D_com, D_gas, D_pow [1], delta_T [K]) at the
    operating point of ``jacobian`` (:func:`gas_path_jacobian` over ``channels``, H [m], Vx [m/s]
    its flight condition): the gas-path channels and T2 with the sensors' noise (``noise``; None:
    the contract's), the speeds and the flight condition measured once a frame and marginalized."""
    z0, J = jacobian
    m = len(channels)
    if len(z0) != m + 1:
        raise ValueError(f"the jacobian has {len(z0) - 1} gas-path channels, not those of {channels}")
    values = np.exp(z0[:m])
    noise = {**DEFAULT_NOISE, **(noise or {})}
    sd_z = np.array([*(noise_sd(c, v, noise) / v for c, v in zip(channels, values)), noise_sd("T2", z0[m], noise)])
    # the speeds' noise is absolute (their reading does not enter it), the flight condition's too
    sd_nu = np.array([noise_sd(c, v, noise) for c, v in zip(("Ng", "Np", "H", "Vx"), (0.0, 0.0, H, Vx))])
    J_nu = J[:, 4:]
    S = np.diag(np.maximum(sd_z, 1e-12) ** 2) + J_nu @ np.diag(sd_nu**2) @ J_nu.T
    A = J[:, :4]                                   # on (D_com, D_gas, D_pow, delta_T)
    return A.T @ np.linalg.solve(S, A)


def drift_bound(M: np.ndarray, drift_frames: int, window: tuple[int, int], before_frames: int = 0) -> np.ndarray:
    """Cramér-Rao bound [1] on the standard deviation of the *window mean* of D_com, D_gas,
    D_pow when the health drifts along a line: D(i) = D0 + r i over the ``drift_frames`` frames
    since the drift began (D0 and the rate r unknown), the day an unknown constant read like the
    rest, ``before_frames`` frames before the drift carrying another unknown health. ``window``:
    the judged frames (first, last) counted from the drift's start, within the drift frames (an
    estimator may use them all: the bound of a causal one is no lower). ``M``: one frame's
    information (:func:`frame_information`), taken as constant along the drift. It is a floor for
    an estimator told that the drift is a line and when it began — one that is not told can only
    do worse."""
    a, b = (int(v) for v in window)
    n = int(drift_frames)
    if not (0 <= a <= b < n):
        raise ValueError(f"the window {window} must lie within the {n} drift frames")
    i = np.arange(n, dtype=float)
    s0, s1, s2 = float(n), float(i.sum()), float((i * i).sum())
    Mh, Mhd, Md = M[:3, :3], M[:3, 3:], M[3:, 3:]
    F = np.zeros((10, 10))                          # (D0, r, D before, the day)
    F[0:3, 0:3], F[0:3, 3:6], F[3:6, 3:6] = s0 * Mh, s1 * Mh, s2 * Mh
    F[0:3, 9:], F[3:6, 9:], F[9:, 9:] = s0 * Mhd, s1 * Mhd, (s0 + before_frames) * Md
    F[6:9, 6:9], F[6:9, 9:] = (before_frames * Mh, before_frames * Mhd) if before_frames else (np.eye(3), 0.0)
    F = np.triu(F) + np.triu(F, 1).T
    c = np.zeros((3, 10))
    c[:, 0:3], c[:, 3:6] = np.eye(3), 0.5 * (a + b) * np.eye(3)
    return np.sqrt(np.diag(c @ np.linalg.solve(F, c.T)))


def window_bound(H: float, Vx: float, health: dict, health_frames: int, day_frames: int, delta_T: float = 0.0,
                 Ng: float | None = None, Np: float | None = None, noise: dict | None = None,
                 jacobian=None, channels=RESIDUAL_CHANNELS) -> tuple[np.ndarray, float]:
    """Cramér-Rao bound [1] on the standard deviation of D_com, D_gas, D_pow estimated from
    ``health_frames`` frames with that health and ``day_frames`` >= health_frames frames of the
    same day, the day read from T2 like everything else (not given); and the bound on the day
    itself [K]. The frames before the health's change carry an unknown other health (their T2 and
    what their gas path says of the day count). At the operating point H [m], Vx [m/s], delta_T [K]
    with spool speeds Ng, Np [%] (None: the coupled plant's trim there, at ISA + delta_T's health
    given); ``noise``: the sensors' standard deviations (None: the contract's), e.g. to ask what a
    better T2 sensor would buy; ``channels``: the gas-path channels measured besides T2 (those of
    :data:`~turboshaft.signals.RESIDUAL_CHANNELS`, or e.g. the paper's four); ``jacobian``: a
    (z0, J) of :func:`gas_path_jacobian` over those channels, to reuse."""
    if not (1 <= health_frames <= day_frames):
        raise ValueError(f"need 1 <= health_frames ({health_frames}) <= day_frames ({day_frames})")
    if jacobian is None:
        if Ng is None or Np is None:
            from turboshaft.plant import coupled_trim

            st, _ = coupled_trim(H, Vx, Health(**health), delta_T=delta_T)
            Ng, Np = st.Ng, st.Np
        jacobian = gas_path_jacobian(H, Vx, delta_T, Ng, Np, health, channels=channels)
    M = frame_information(H, Vx, jacobian, noise, channels)
    return _health_day_bound(M, int(health_frames), int(day_frames))


def _health_day_bound(M: np.ndarray, health_frames: int, day_frames: int) -> tuple[np.ndarray, float]:
    """:func:`window_bound` from one frame's information ``M`` (4 x 4)."""
    n_h, n_o = health_frames, day_frames - health_frames
    F = np.zeros((7, 7))                           # (D of the window, D before it, the day)
    for rows, n in ((np.r_[0:3, 6], n_h), (np.r_[3:6, 6], n_o)):
        F[np.ix_(rows, rows)] += n * M
    if n_o == 0:                                   # no frames before: the other health is not in the problem
        F[3:6, 3:6] = np.eye(3)
    C = np.linalg.inv(F)
    return np.sqrt(np.diag(C)[:3]), float(np.sqrt(C[6, 6]))


def window_mean_moments(var_frames: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The judged statistic is the *mean* of a window's per-frame estimates, and an estimator
    efficient at every frame (each frame's estimate at the bound of the frames up to it, ``var_frames``
    [1], frames x 3, oldest first) has cov(frame s, frame t) = var(frame max(s, t)): its errors are
    nested, a later estimate's error uncorrelated with what the later frames add. Returns the
    variance of the window's mean, sum_j (2 j + 1) var_j / W^2 (2 j + 1 pairs have frame j as the later),
    and the per-frame variance averaged over the window: the covariance of an earlier window's
    mean with this one's."""
    v = np.asarray(var_frames, float)
    W = len(v)
    return (2.0 * np.arange(W) + 1.0) @ v / (W * W), v.mean(axis=0)


def flight_floors(run, noise: dict | None = None, channels=RESIDUAL_CHANNELS) -> list[dict]:
    """The E1 floor [%] of every judged window of a plant run (``studies.cases.PlantRun``, the
    windows of :func:`turboshaft.evaluation.flights.windows`): :func:`window_bound` at the window's
    mean operating point and true health, with every frame since the health's last change and
    every frame since the day the engine meets last changed (a ramp, a climb through layers) —
    the most an estimator could have used, whatever it does in manoeuvres. A window whose health
    drifts along a straight line since the drift began gets :func:`drift_bound` (the line's level
    and rate unknown, every frame of the drift to the window's end used; ``"drift": True``); one
    that is not within one straight drift has no floor (NaN). ``noise``, ``channels`` as in
    window_bound."""
    from turboshaft.evaluation.flights import windows

    sc, t = run.scenario, run.t
    day = np.array([sc.flight(float(ti)).delta_T for ti in t])     # the day met [K]; before a move, another
    out = []
    for a, b in windows(sc):
        m = (t >= a - 1e-9) & (t <= b + 1e-9)
        if not m.any():
            continue
        k = int(np.flatnonzero(m)[-1])
        D = run.D_r[m].mean(axis=0)
        row = {"from": float(a), "to": float(b), "D_true": dict(zip(ESTIMATED, map(float, D)))}
        n_d = k - int(np.r_[-1, np.flatnonzero(np.abs(day[: k + 1] - day[k]) > 1e-9)][-1])
        if np.ptp(run.D_r[m], axis=0).max() > 1e-12:
            out.append({**row, **_drift_floor(run, m, k, n_d, D, noise, channels)})
            continue
        changed = np.flatnonzero(np.abs(run.D_r[: k + 1] - run.D_r[k]).max(axis=1) > 1e-12)
        n_h = k - (int(changed[-1]) if len(changed) else -1)
        H, Vx, health, jac = _window_point(run, m, b, D, channels)
        M = frame_information(H, Vx, jac, noise, channels)
        sd, sd_day = _health_day_bound(M, min(n_h, n_d), n_d)
        # each frame of the window at the bound of the frames up to it (``every_frame``)
        back = np.arange(int(m.sum()) - 1, -1, -1)
        var = np.array([_health_day_bound(M, max(1, min(n_h, n_d) - j), max(1, n_d - j))[0] ** 2 for j in back])
        var_mean, var_avg = window_mean_moments(var)
        out.append({**row, "E1_floor_pct": e1_floor(sd, D, 1), "health_frames": int(n_h), "day_frames": int(n_d),
                    "sd": sd.tolist(), "day_sd_K": sd_day, "since": int(k - n_h),
                    "E1_floor_mean_pct": e1_floor(np.sqrt(var_mean), D, 1), "sd_mean": np.sqrt(var_mean).tolist(),
                    "var_avg": var_avg.tolist()})
    return out


def worst_window_floor(rows: list[dict], draws: int = 20000, seed: int = 0, every_frame: bool = False) -> float:
    """The floor [%] of a flight's *worst* window, like with like: the expected largest E1 over the
    windows of :func:`flight_floors`' ``rows`` that an estimator at the bound in every window
    shows — the mean over seeds of the worst window is what a flight is judged by, and it is
    above the largest of the windows' own floors (the mean of a maximum is not the maximum of the
    means: 3-9 % on the suite). Monte Carlo (``draws``, ``seed``): in the windows that share a
    health since the same change (``since``), the estimates are nested — the later one reads
    every frame the earlier one did and more — so the earlier one's error is the later one's plus
    an independent part of the difference of their variances (an efficient estimator's error is
    uncorrelated with what more data add); windows of different healths, and drifting ones, are
    independent. Windows without a floor (NaN) are left out; NaN when none has one.

    ``every_frame``: the estimator at the bound at every frame of every window, not only at each
    window's end, the statistic judged being the window's mean of its frames' estimates
    (:func:`window_mean_moments`; an estimator at the end's bound in the window's mean must undo its
    earlier frames in its last one). A window's mean then has ``sd_mean``, and its covariance with
    a later window's mean is that window's ``var_avg``; the windows of one health are drawn
    jointly (per deterioration, as above)."""
    rng = np.random.default_rng(seed)
    groups: dict = {}
    for i, w in enumerate(rows):
        if not np.isfinite(w["E1_floor_pct"]):
            continue
        groups.setdefault(("drift", i) if w.get("drift") else w["since"], []).append(w)
    if not groups:
        return float("nan")
    worst = np.zeros(draws)
    for ws in groups.values():
        if every_frame:
            ws = sorted(ws, key=lambda w: w["health_frames"])           # the earliest first
            n = len(ws)
            e = np.zeros((draws, n, 3))
            for c in range(3):
                cov = np.empty((n, n))
                for i in range(n):
                    cov[i, i] = ws[i]["sd_mean"][c] ** 2
                    for j in range(i + 1, n):
                        cov[i, j] = cov[j, i] = ws[j]["var_avg"][c]
                lam, vec = np.linalg.eigh(cov)
                e[:, :, c] = rng.standard_normal((draws, n)) @ (vec * np.sqrt(np.maximum(lam, 0.0))).T
            for i, w in enumerate(ws):
                truth = np.array([w["D_true"][k] for k in ESTIMATED])
                worst = np.maximum(worst, 100.0 * e1_components(truth + e[:, i], np.broadcast_to(truth, (draws, 3)))
                                   .max(axis=1))
            continue
        e, var = np.zeros((draws, 3)), np.zeros(3)
        for w in sorted(ws, key=lambda w: -w["health_frames"]):       # the most frames first
            sd = np.asarray(w["sd"], float)
            e = e + rng.standard_normal((draws, 3)) * np.sqrt(np.maximum(sd * sd - var, 0.0))
            var = np.maximum(var, sd * sd)
            truth = np.array([w["D_true"][n] for n in ESTIMATED])
            worst = np.maximum(worst, 100.0 * e1_components(truth + e, np.broadcast_to(truth, e.shape)).max(axis=1))
    return float(worst.mean())


def drift_start(D: np.ndarray, k: int) -> int | None:
    """The first frame of the straight drift of the health rows ``D`` (frames x 3) that ends at
    frame ``k``: every frame-to-frame step from it to ``k`` the same (None when the health does
    not move at ``k``)."""
    inc = np.diff(D[: k + 1], axis=0)
    if not len(inc) or np.abs(inc[-1]).max() <= 1e-15:
        return None
    same = np.all(np.abs(inc - inc[-1]) <= 1e-9 * np.abs(inc[-1]).max() + 1e-15, axis=1)
    j = len(inc) - 1
    while j >= 0 and same[j]:
        j -= 1
    return j + 1


def _window_point(run, m: np.ndarray, t_end: float, D: np.ndarray, channels):
    """A judged window's mean operating point: H [m], Vx [m/s], the health ``D`` as a dict, and
    the gas path's jacobian there (on the day at ``t_end`` [s], the window's mean speeds)."""
    H, Vx = float(run.H_r[m].mean()), float(run.Vx_r[m].mean())
    health = dict(zip(ESTIMATED, map(float, D)))
    jac = gas_path_jacobian(H, Vx, run.scenario.flight(t_end).delta_T, float(run.Ng_r[m].mean()),
                            float(run.Np_r[m].mean()), health, channels=channels)
    return H, Vx, health, jac


def _drift_floor(run, m: np.ndarray, k: int, n_d: int, D: np.ndarray, noise, channels) -> dict:
    """The floor of a window whose health drifts (:func:`drift_bound`); NaN when the window is
    not within one straight drift."""
    first = int(np.flatnonzero(m)[0])
    start = drift_start(run.D_r, k)
    if start is None or first < start:
        return {"E1_floor_pct": float("nan"), "E1_floor_mean_pct": float("nan"), "health_frames": 0,
                "day_frames": int(n_d)}
    n = k - start + 1
    H, Vx, _, jac = _window_point(run, m, float(run.t[k]), D, channels)
    M = frame_information(H, Vx, jac, noise, channels)
    sd = drift_bound(M, n, (first - start, k - start), before_frames=max(0, n_d - n))
    floor = e1_floor(sd, D, 1)
    return {"E1_floor_pct": floor, "E1_floor_mean_pct": floor, "health_frames": int(n), "day_frames": int(n_d),
            "sd": sd.tolist(), "sd_mean": sd.tolist(), "var_avg": (sd * sd).tolist(), "drift": True}


def estimator_noise(estimator, x0: np.ndarray) -> np.ndarray:
    """Per-frame standard deviation [1] of a HealthEstimator's D_com, D_gas, D_pow at channels
    ``x0`` (CHANNELS order) from its local Jacobian and the sensor noise."""
    sig = np.array([noise_sd(c, x0[i]) for i, c in enumerate(CHANNELS)])
    J = np.zeros((3, len(CHANNELS)))
    for i in range(len(CHANNELS)):
        dx = np.zeros(len(CHANNELS))
        dx[i] = 0.1 * sig[i]
        J[:, i] = (estimator.estimate(x0 + dx) - estimator.estimate(x0 - dx)) / (2 * dx[i])
    return np.sqrt(((J * sig) ** 2).sum(axis=1))


def e1_floor(sd_frame: np.ndarray, truth, frames: int, draws: int = 20000, seed: int = 0) -> float:
    """Expected E1 [%] of an unbiased estimator with per-frame standard deviation ``sd_frame``
    averaged over ``frames`` independent frames (Monte Carlo)."""
    rng = np.random.default_rng(seed)
    truth = np.asarray(truth, dtype=float)
    est = truth + rng.standard_normal((draws, 3)) * np.asarray(sd_frame) / np.sqrt(frames)
    return float(100 * np.mean(e1_components(est, np.broadcast_to(truth, est.shape)).max(axis=1)))
