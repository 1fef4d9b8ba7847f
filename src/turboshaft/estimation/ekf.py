"""Extended Kalman filter on the onboard engine model: the baseline the paper calls too slow.

State x = [D_com, D_gas, D_pow] as a random walk; measurements z = [p3, p44, T44, T45]; the
measurement function h(x) is the onboard engine with health x solved at the frame's measured
flight condition and spool speeds (H, Vx, Ng, Np are inputs, not states), so every frame costs
one solve for h and three more for its Jacobian by forward differences (Kalman 1960; the
textbook form as in Simon, *Optimal State Estimation*, 2006, ch. 13):

    x- = x,  P- = P + Q                       # predict (random walk)
    H = dh/dx (finite differences)
    S = H P- H' + R                           # innovation covariance
    K = P- H' S^-1                            # gain
    x = x- + K (z - h(x-)),  P = (I - K H) P-  # update

It is a :class:`~turboshaft.estimation.interface.HealthEstimator` (``estimate`` one frame,
``reset``), so the adaptive model, the case studies and the slave node run it like the learned
estimators.
"""

from __future__ import annotations

import math

import numpy as np

from turboshaft.engine.engine import FlightCondition, TurboshaftEngine
from turboshaft.engine.health import Health
from turboshaft.errors import TurboshaftError
from turboshaft.estimation.interface import ESTIMATED, HealthEstimator
from turboshaft.signals import CHANNELS, DEFAULT_NOISE, GAS_CHANNELS, HEALTH_CLIP

MEASURED = GAS_CHANNELS
_IDX = [CHANNELS.index(c) for c in MEASURED]


class ExtendedKalmanFilter(HealthEstimator):
    """EKF estimating D_com, D_gas, D_pow from the eight sensor signals of a frame.

    ``q`` [1/frame]: standard deviation of the random-walk step of each health parameter;
    ``p0``: initial standard deviation; ``fd_step``: finite-difference step of the Jacobian.
    R comes from the sensor model's noise levels (:data:`turboshaft.sensors.DEFAULT_NOISE`).
    """

    name = "ekf"
    input_names_ = list(CHANNELS)
    output_names_ = list(ESTIMATED)
    n_outputs_ = 3
    n_features_in_ = 8

    def __init__(self, q: float = 2e-4, p0: float = 0.02, fd_step: float = 1e-4):
        self.q, self.p0, self.fd_step = q, p0, fd_step
        self.reset()

    def reset(self) -> None:
        """Back to a new engine: x = 0, P = p0^2 I, and the model engine's warm starts forgotten
        (so that a run's result does not depend on the runs before it in the same process)."""
        self.engine = TurboshaftEngine()
        self.x = np.zeros(3)
        self.P = np.eye(3) * self.p0**2
        self._cond_key = None
        self._cond = None
        self.n_solves = 0

    def estimate(self, x: np.ndarray) -> np.ndarray:
        return self.predict(x)

    def _h(self, d: np.ndarray, cond: FlightCondition, ng: float, np_: float) -> np.ndarray:
        s = self.engine.trim_at_speed(cond, ng, np_, health=Health(D_com=float(d[0]), D_gas=float(d[1]),
                                                                   D_pow=float(d[2])))
        self.n_solves += 1
        return np.array([s.p3, s.p44, s.T44, s.T45])

    def predict(self, frame: np.ndarray) -> np.ndarray:
        """Filter one frame (H, Vx, Ng, Np, p3, p44, T44, T45); returns the updated estimate."""
        f = np.asarray(frame, dtype=float)
        if f.shape != (8,) or not np.all(np.isfinite(f)):
            raise ValueError(f"EKF frame must be 8 finite values, got {f!r}")
        key = (round(f[0], 1), round(max(f[1], 0.0), 2))
        if key != self._cond_key:
            self._cond, self._cond_key = FlightCondition(f[0], max(f[1], 0.0)), key
        z = f[_IDX]
        # predict: x- = x, P- = P + Q
        P = self.P + np.eye(3) * self.q**2
        x = np.clip(self.x, -HEALTH_CLIP, HEALTH_CLIP)
        try:
            hx = self._h(x, self._cond, f[2], f[3])
            # H = dh/dx by forward differences
            Hj = np.empty((4, 3))
            for j in range(3):
                dx = np.zeros(3)
                dx[j] = self.fd_step
                Hj[:, j] = (self._h(x + dx, self._cond, f[2], f[3]) - hx) / self.fd_step
        except TurboshaftError:
            return self.x.copy()  # the model cannot be solved here: keep the last estimate
        R = np.diag([(DEFAULT_NOISE["p3"] * z[0]) ** 2, (DEFAULT_NOISE["p44"] * z[1]) ** 2,
                     DEFAULT_NOISE["T44"] ** 2, DEFAULT_NOISE["T45"] ** 2])
        # S = H P- H' + R
        S = Hj @ P @ Hj.T + R
        # K = P- H' S^-1
        K = np.linalg.solve(S, Hj @ P).T
        # x = x- + K (z - h(x-)),  P = (I - K H) P-
        self.x = x + K @ (z - hx)
        self.P = (np.eye(3) - K @ Hj) @ P
        return self.x.copy()

    def in_envelope(self, frame, margin: float = 0.0) -> bool:
        f = np.asarray(frame, dtype=float)
        return bool(-50 <= f[0] <= 1050 and -2.5 <= f[1] <= 52.5 and math.isfinite(f.sum()))
