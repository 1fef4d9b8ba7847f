"""Extended Kalman filter on the onboard engine model: the baseline the paper calls too slow.

State x = [D_com, D_gas, D_pow, dT] as a random walk — the three deteriorations and the day's
ISA deviation dT [K]; measurements z = [p3, p44, T44, T45, T3, T2]; the measurement function h(x)
is the onboard engine with health x[:3] solved at the frame's measured altitude, forward
speed and spool speeds on a day dT off ISA (H, Vx, Ng, Np are inputs, not states), its T2
the inlet's total temperature on that day. Without T2 a hot day and a deteriorated engine
look alike (H is measured, the temperature is not); with it the filter separates them. Every
frame costs one solve for h and four more for its Jacobian by forward differences (Kalman
1960; the textbook form as in Simon, *Optimal State Estimation*, 2006, ch. 13):

    predict():    x- = x,  P- = P + Q                       (random walk)
    update(z):    H = dh/dx (finite differences)
                  S = H P- H' + R                           (innovation covariance)
                  K = P- H' S^-1                            (gain)
                  x = x- + K (z - h(x-))
                  P = (I - K H) P- (I - K H)' + K R K'      (Joseph form: symmetric and positive
                                                             definite whatever the round-off)

as filterpy's filters are shaped (``predict()``, then ``update(z)``).

A day that changes under the helicopter (a front: 15 K in a minute) is more than the day's slow
random walk (``q_T``, 1e-3 K a frame) can follow, and the health took it: 111 % E1 after the air
warmed 15 K over 60 s in level cruise (measured). T2's innovation is the day's alone (no health
moves T2), so a two-sided CUSUM on it (k = 0.5, h = 8 standard deviations, innovations clipped
at 3) detects a day that moves and raises the day's random walk to ``q_T_moving`` (0.02 K a
frame) for ``moving_frames`` (40, 2 s) after each alarm: the same flight then left 0.24 % after
the ramp. On a steady day it never alarmed (the paper's points, 3 seeds each, and the hot day:
0 alarms, their estimates unchanged); at h = 5 or 4 it did, and cost E1 there. The measured channels
are the signal contract's residual channels (the gas path and T3) and T2, R their sensor noise from the contract.
It is a :class:`~turboshaft.estimation.interface.HealthEstimator` (``estimate`` one frame:
predict then update; ``reset``), so the adaptive model, the case studies and the slave node
run it like the learned estimators.
"""

from __future__ import annotations

import math

import numpy as np

from turboshaft.engine.chain import RECORD_INDEX, trims_at_speed
from turboshaft.engine.condition import FlightCondition, condition_key
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import NAMES
from turboshaft.errors import ConvergenceError, TurboshaftError
from turboshaft.estimation.filter_kernels import ekf_update
from turboshaft.estimation.interface import ESTIMATED, HealthEstimator
from turboshaft.signals import CHANNELS, HEALTH_CLIP, RESIDUAL_CHANNELS, in_flight_envelope, noise_levels
from turboshaft.thermo.atmosphere import delta_T_from_inlet

MEASURED = (*RESIDUAL_CHANNELS, "T2")
#: the innovation gate: the normalized innovation squared of a frame's six measurements beyond
#: which it is skipped (chi-square, 6 degrees of freedom: exceeded by chance once in 10^9 frames)
GATE = 56.0
#: how many frames in a row beyond the gate before they are taken as a real change
GATE_FRAMES = 10
_IDX = [CHANNELS.index(c) for c in MEASURED]
_H, _VX, _NG, _NP, _T2 = (CHANNELS.index(c) for c in ("H", "Vx", "Ng", "Np", "T2"))
#: the channels the filter reads (the rest of a frame, the metered fuel, it never looks at)
_READ = np.array(sorted({*_IDX, _H, _VX, _NG, _NP, _T2}))
_HEALTH = [NAMES.index(n) for n in ESTIMATED]           # the estimated among the six health values
_RECORD = [RECORD_INDEX[c] for c in RESIDUAL_CHANNELS]   # the measured gas path in a trim's values


class ExtendedKalmanFilter(HealthEstimator):
    """EKF estimating D_com, D_gas, D_pow (and the day's ISA deviation) from a frame's signals.

    ``q`` [1/frame]: standard deviation of the random-walk step of each health parameter;
    ``q_T`` [K/frame]: that of the ISA deviation; ``p0``, ``p0_T`` [K]: initial standard
    deviations (the ISA deviation starts at what the first frame's T2 says); ``fd_step``,
    ``fd_step_T`` [K]: finite-difference steps of the Jacobian. R comes from the sensor model's
    noise levels (:data:`turboshaft.signals.DEFAULT_NOISE`). ``q_T_moving`` [K/frame] (0: off),
    ``day_h``, ``day_k`` [standard deviations], ``moving_frames``: the moving day's detector and
    random walk (module note).
    """

    name = "ekf"
    input_names_ = list(CHANNELS)
    output_names_ = list(ESTIMATED)
    n_outputs_ = 3
    n_features_in_ = len(CHANNELS)

    def __init__(self, q: float = 2e-4, p0: float = 0.02, fd_step: float = 1e-4, q_T: float = 1e-3,
                 p0_T: float = 1.0, fd_step_T: float = 0.01, q_T_moving: float = 0.02, day_h: float = 8.0,
                 day_k: float = 0.5, moving_frames: int = 40):
        self.q, self.p0, self.fd_step = q, p0, fd_step
        self.q_T, self.p0_T, self.fd_step_T = q_T, p0_T, fd_step_T
        self.q_T_moving, self.day_h, self.day_k, self.moving_frames = q_T_moving, day_h, day_k, moving_frames
        self._Q = np.diag([q**2] * 3 + [q_T**2])
        self._Q_moving = np.diag([q**2] * 3 + [max(q_T, q_T_moving)**2])
        self._steps = np.array([fd_step] * 3 + [fd_step_T])
        # the five trims' health rows before x is added: 0, then each health's step on its own row
        self._stepped = np.zeros((5, len(NAMES)))
        self._stepped[1 + np.arange(3), _HEALTH] = self._steps[:3]
        self.reset()

    def reset(self) -> None:
        """Back to a new engine: x = 0 (the ISA deviation from the next frame's T2), P = p0^2 I,
        and the model engine's warm starts forgotten (so that a run's result does not depend
        on the runs before it in the same process)."""
        self.engine = TurboshaftEngine()
        self.x: np.ndarray | None = None
        self.P = np.diag([self.p0**2] * 3 + [self.p0_T**2])
        self._conds: dict = {}
        self.n_solves = 0
        self.gated = 0          # frames in a row skipped by the innovation gate
        self._day_sums = (0.0, 0.0)   # the two-sided CUSUM of T2's standardized innovation
        self.moving = 0               # frames left with the day's faster random walk
        self.day_alarms = 0

    @property
    def delta_T(self) -> float:
        """The filter's estimate of the day's ISA deviation [K] (NaN before the first frame)."""
        return math.nan if self.x is None else float(self.x[3])

    def estimate(self, frame: np.ndarray) -> np.ndarray:
        """One frame (CHANNELS order): :meth:`predict` then :meth:`update`; the updated D_com,
        D_gas, D_pow."""
        self.predict()
        return self.update(frame)

    def _cond(self, H: float, V: float, dT: float) -> FlightCondition:
        key = (*condition_key(H, V), dT)
        c = self._conds.get(key)
        if c is None:
            if len(self._conds) > 16:
                self._conds.clear()
            c = self._conds[key] = FlightCondition(H, max(V, 0.0), dT)
        return c

    def _measure(self, x: np.ndarray, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """h(x) and its Jacobian dh/dx by forward differences: the onboard engine at ``x`` and
        with each of its four components moved by its step, five trims at the frame's measured
        speeds in one compiled call (:func:`~turboshaft.engine.chain.trims_at_speed`: the same
        solves, one after the other, as five calls of ``trim_at_speed``; 0.29 ms a frame less)."""
        c0 = self._cond(f[_H], f[_VX], float(x[3]))
        c1 = self._cond(f[_H], f[_VX], float(x[3] + self._steps[3]))
        healths = self._stepped.copy()       # the steps, then x on every row: x + step as before
        for j, col in enumerate(_HEALTH):    # a column at a time: a fancy index's read-modify-write cost 3 us
            healths[:, col] += x[j]
        y = np.empty((5, len(MEASURED)))
        y[:, :-1] = trims_at_speed(self.engine, [c0, c0, c0, c0, c1], f[_NG], f[_NP], healths)[:, _RECORD]
        y[:, -1] = (c0.T2,) * 4 + (c1.T2,)
        self.n_solves += 5
        hx = y[0]
        return hx, ((y[1:] - hx) / self._steps[:, None]).T

    def predict(self) -> None:
        """The time update of the random walk: P- = P + Q (x- = x). Before the first frame the
        state is not known yet (its ISA deviation comes from that frame's T2): nothing to do."""
        if self.x is not None:
            if self.moving:
                self.moving -= 1
            self.P = self.P + (self._Q_moving if self.moving else self._Q)

    def update(self, frame: np.ndarray) -> np.ndarray:
        """The measurement update with one frame (CHANNELS order: H, Vx, Ng, Np are the model's
        inputs, the measured channels its outputs); returns the updated D_com, D_gas, D_pow.
        The first frame sets the ISA deviation from its T2 and starts from P0 + Q."""
        f = np.asarray(frame, dtype=float)
        if f.shape != (len(CHANNELS),) or not np.isfinite(f[_READ]).all():
            raise ValueError(f"EKF frame must be {len(CHANNELS)} values ({', '.join(CHANNELS)}), finite in those it "
                             f"reads, got {f!r}")
        if self.x is None:
            try:
                dT0 = delta_T_from_inlet(f[_H], max(f[_VX], 0.0), f[_T2])
            except TurboshaftError:
                dT0 = 0.0
            self.x = np.array([0.0, 0.0, 0.0, dT0])
            self.P = self.P + self._Q
        z = f[_IDX]
        P = self.P
        x = self.x.copy()
        x[:3] = np.minimum(np.maximum(x[:3], -HEALTH_CLIP), HEALTH_CLIP)      # np.clip, without its wrapper
        try:
            hx, Hj = self._measure(x, f)
        except TurboshaftError:
            return self.x[:3].copy()  # the model cannot be solved here: keep the last estimate
        measured = MEASURED
        if self.left_out:                 # a failed sensor the validation left out: no measurement of it
            keep = [i for i, c in enumerate(MEASURED) if c not in self.left_out]
            z, hx, Hj, measured = z[keep], hx[keep], Hj[keep], tuple(MEASURED[i] for i in keep)
        sd, relative = noise_levels(measured)
        x_new, P_new = np.empty(4), np.empty((4, 4))
        nis, e_last, status = ekf_update(x, P, hx, np.ascontiguousarray(Hj), z, sd, relative, x_new, P_new)
        if status:
            raise ConvergenceError(f"EKF: the innovation covariance is not positive definite at {dict(zip(measured, z))}")
        if self.q_T_moving and measured[-1] == "T2":
            self._watch_day(e_last)
        if self._gate(nis):
            return self.x[:3].copy()
        self.x, self.P = x_new, P_new
        return self.x[:3].copy()

    def _watch_day(self, e: float) -> None:
        """T2's standardized innovation ``e`` into a two-sided CUSUM: a day that moves (its
        innovation's mean off zero) raises the day's random walk to ``q_T_moving`` for
        ``moving_frames`` frames, so the day, not the health, takes it."""
        e = min(max(e, -3.0), 3.0)
        gp, gm = self._day_sums
        gp, gm = max(0.0, gp + e - self.day_k), max(0.0, gm - e - self.day_k)
        if gp > self.day_h or gm > self.day_h:
            self.moving, gp, gm = self.moving_frames, 0.0, 0.0
            self.day_alarms += 1
        self._day_sums = (gp, gm)

    def _gate(self, nis: float) -> bool:
        """Innovation gating (Bar-Shalom et al., *Estimation with Applications to Tracking and
        Navigation*, 2001, sec. 5.7): True where this frame is skipped, its normalized innovation
        squared nu' S^-1 nu beyond :data:`GATE` — an outlier no health change the filter expects
        explains. A change that persists is not an outlier: after :data:`GATE_FRAMES` frames in a
        row beyond the gate the frame is taken, and those after it (the filter learns a real step
        half a second late, and is never captured by a handful of bad frames). ``nis``: the frame's
        nu' S^-1 nu."""
        if nis <= GATE or self.gated >= GATE_FRAMES:
            self.gated = 0 if nis <= GATE else self.gated
            return False
        self.gated += 1
        return True

    def sd(self) -> np.ndarray:
        """The root of the covariance's diagonal for D_com, D_gas, D_pow [1]: the filter's own
        uncertainty after the last update (its process noise ``q`` sets how far it settles)."""
        return np.sqrt(np.diag(self.P)[:3])

    def in_envelope(self, frame, margin: float = 0.0) -> bool:
        f = np.asarray(frame, dtype=float)
        return bool(math.isfinite(f[_READ].sum()) and in_flight_envelope(f[_H], f[_VX]))
