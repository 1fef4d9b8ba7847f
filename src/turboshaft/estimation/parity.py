"""The onboard model's residuals and what the sensors can say beyond the health: the parity space.

At an operating point (flight condition, the measured spool speeds) the onboard model's gas
path y = (p3, p44, T44, T45, T3, T2) (:data:`CH`) depends on four unknowns — the three
deteriorations and the day — through J = d ln y / d (D_com, D_gas, D_pow, delta_T), and on the
measured speeds through J_op = d ln y / d (Ng, Np) (:func:`sensitivities`, one-sided differences
from the given health). The residuals r = ln(y_measured) - ln(y_model) have the sensors' noise
as covariance C (:func:`residual_covariance`). Six residuals and four unknowns leave two
dimensions that no health and no day can explain: the parity space (:class:`ParitySpace`,
whitened: unit noise per frame in each direction). A sensor's bias moves the residuals along its
own column — e_c for a gas-path channel, -J_op[:, k] for a speed the model is solved at — and
whatever of it leaves the span of J shows in the parity space, whoever estimates the health:
the health's and the day's errors are projected out. That is what makes a sensor fault
detectable at all; two faults are told apart (isolated) where their parity directions differ.

The same differences give the tracking gain's training targets (:mod:`turboshaft.training.tracking`)
and the sensor validation's directions (:mod:`turboshaft.validation`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.health import Health
from turboshaft.estimation.tracking import GAIN_RESIDUALS
from turboshaft.signals import DEFAULT_NOISE, ESTIMATED, RELATIVE

#: the residual channels, in this order everywhere the residuals are (the tracking gain's)
CH = GAIN_RESIDUALS
#: finite-difference steps: health [1] (D_com and D_gas down, D_pow up: into the deteriorated
#: side, where the maps are defined), the day [K], speeds [%]
HEALTH_STEP = 0.002
DAY_STEP = 0.5
SPEED_STEP = 0.1
#: the speed channels the onboard model is solved at (J_op's columns)
SPEEDS = ("Ng", "Np")


class Sensitivities(NamedTuple):
    J: np.ndarray        # (6, 4) d ln y / d (D_com, D_gas, D_pow [1], delta_T [K])
    J_op: np.ndarray     # (6, 2) d ln y / d (Ng, Np) [1/%]
    y: np.ndarray        # (6,) the model's residual channels at the point [Pa, K]
    T2: float            # the model's inlet temperature [K]


def ln_gas(state, channels=CH) -> np.ndarray:
    """ln of the residual channels of an engine state (:data:`CH` order, or ``channels``')."""
    return np.log([getattr(state, c) for c in channels])


def sensitivities(engine, cond: FlightCondition, ng: float, np_: float, health: Health | None = None,
                  channels=CH) -> Sensitivities:
    """J and J_op of the onboard ``engine`` at condition ``cond``, speeds ``ng``, ``np_`` [%]
    and ``health`` (default new): seven solves at the given speeds, the engine's warm start left
    at the point. ``channels``: the residual channels (any engine-state attribute, e.g. ``Wf``
    beside :data:`CH`). A TurboshaftError where the engine has no steady state there."""
    health = health or Health()
    base = engine.trim_at_speed(cond, ng, np_, health=health)
    y0 = ln_gas(base, channels)
    J = []
    for name in ESTIMATED:
        step = HEALTH_STEP if name == "D_pow" else -HEALTH_STEP
        moved = health.replace(**{name: getattr(health, name) + step})
        J.append((ln_gas(engine.trim_at_speed(cond, ng, np_, health=moved), channels) - y0) / step)
    warm = FlightCondition(cond.altitude, cond.speed, cond.delta_T + DAY_STEP)
    J.append((ln_gas(engine.trim_at_speed(warm, ng, np_, health=health), channels) - y0) / DAY_STEP)
    J_op = [(ln_gas(engine.trim_at_speed(cond, ng + SPEED_STEP, np_, health=health), channels) - y0) / SPEED_STEP,
            (ln_gas(engine.trim_at_speed(cond, ng, np_ + SPEED_STEP, health=health), channels) - y0) / SPEED_STEP]
    engine.trim_at_speed(cond, ng, np_, health=health)   # leave the warm start at the point
    return Sensitivities(np.array(J).T, np.array(J_op).T, np.exp(y0), base.T2)


def residual_covariance(y: np.ndarray, J_op: np.ndarray, noise: dict | None = None, channels=CH,
                        relative=RELATIVE) -> np.ndarray:
    """Covariance of r = ln(y_measured / y_model) from sensor noise: the gas-path sensors'
    (``relative`` ones as they are, absolute ones over the reading) and the measured Ng and Np
    the model is solved at, through ``J_op`` [1/%]. ``y`` in :data:`CH` order (or ``channels``'),
    their units (Pa, K)."""
    noise = noise or DEFAULT_NOISE
    sd = np.array([noise[c] if c in relative else noise[c] / v for c, v in zip(channels, y)])
    S_op = np.diag([noise["Ng"] ** 2, noise["Np"] ** 2])
    return np.diag(sd**2) + J_op @ S_op @ J_op.T


class ParitySpace:
    """The directions of the whitened residuals that the unknowns (columns of ``J``) cannot
    produce. ``cov``: the residuals' covariance. :meth:`z` of a residual vector is its parity
    residual (unit noise in each of its ``dim`` components); :meth:`direction` of a channel is
    where a unit bias of it lands there."""

    def __init__(self, J: np.ndarray, cov: np.ndarray, J_op: np.ndarray | None = None, channels=CH):
        self.L = np.linalg.cholesky(cov)
        A = np.linalg.solve(self.L, J)
        q, _ = np.linalg.qr(A, mode="complete")
        self.N = q[:, J.shape[1]:]                       # orthonormal complement of span(L^-1 J)
        self.dim = self.N.shape[1]
        self.J_op = J_op
        self.channels = tuple(channels)

    def z(self, r: np.ndarray) -> np.ndarray:
        """The parity residual of ``r`` (ln units, :data:`CH` order)."""
        return self.N.T @ np.linalg.solve(self.L, r)

    def column(self, channel: str) -> np.ndarray:
        """How a unit bias of ``channel`` moves the residuals: ln units per unit of ln reading
        for a residual channel, per % for a speed (the model is solved at the biased speed)."""
        if channel in self.channels:
            return np.eye(len(self.channels))[self.channels.index(channel)]
        if channel in SPEEDS and self.J_op is not None:
            return -self.J_op[:, SPEEDS.index(channel)]
        raise ValueError(f"no residual direction for {channel!r} (residuals of {', '.join(self.channels)}; speeds "
                         f"{', '.join(SPEEDS)})")

    def direction(self, channel: str) -> np.ndarray:
        """The parity residual of a unit bias of ``channel`` (see :meth:`column`)."""
        return self.z(self.column(channel))
