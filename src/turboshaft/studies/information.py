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
"""

from __future__ import annotations

import numpy as np

from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import Health
from turboshaft.estimation.interface import ESTIMATED
from turboshaft.evaluation.metrics import e1_components
from turboshaft.signals import CHANNELS, GAS_CHANNELS, noise_sd


def operating_point(H: float, Vx: float, health: dict):
    """The steady state of the coupled plant (engine at the rotor's power) and its channels."""
    from turboshaft.plant import coupled_trim

    st, _ = coupled_trim(H, Vx, Health(**health))
    return st, np.array([getattr(st, c) for c in CHANNELS])


def information_bound(H: float, Vx: float, health: dict) -> np.ndarray:
    """Per-frame Cramér-Rao bound [1] on the standard deviation of D_com, D_gas, D_pow."""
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
    return float(100 * np.mean([e1_components(e, truth).max() for e in est]))
