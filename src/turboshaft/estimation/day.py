"""The day as flights meet it: a filter on the ISA deviation [K] that holds a steady day to its
long mean and follows one that moves — a front, a valley, a climb through an inversion.

:class:`DayFilter` is a Kalman filter on the day's level T and rate dT/dt, in two modes:

- **steady** (the day's temperature piecewise constant, as the paper's points and most of a
  flight): the rate is held at zero and the level is the mean of the readings since the day last
  moved, with the memory (``memory`` [s]) of the change-detecting mean it replaces
  (:class:`~turboshaft.estimation.filters.ChangeDetectingMean`);
- **moving**: a two-sided CUSUM on the standardized innovations (``h``, ``k``, clipped at
  ``clip``, so no single reading raises it) detects that the readings left the level; the filter
  then opens a rate state (prior ``rate_sd`` [K/s]) driven by a white acceleration
  (``accel_sd`` [K/s^2/sqrt(Hz)]): a ramp is followed without the lag of a mean. It goes back to
  steady when no alarm came for ``hold`` [s] and for as long the rate has been known (its
  standard deviation under a tenth of the prior's) and within ``rate_z`` of it of zero — not at
  the first frame it looks so: a rate just opened is too uncertain to be told from zero, and
  leaving a 0.1 K/s descent's day for the mean every few seconds read the day's change as
  refinements (measured: the day 0.3 K behind at the descent's end).

While the day moves, every innovation is clipped at ``clip`` standard deviations before it
updates the state (a Huber-like bound: one wild T2 reading moves the day by at most clip x the gain
x its sd); while it is steady, the mean is the change-detecting mean's, frame for frame (one
reading moves it by 1/n), so a steady day's estimates are exactly what they were before the day
could move (the paper's nine points, measured: the same to the last printed digit). The readings'
scatter R is learned as the change-detecting mean learns its own (the first ``warmup`` frames,
then an exponential mean of clipped innovations), where the day is steady.

What the adaptive loop reads beside the level: :attr:`moving` (the day moves: a tracking
estimator holds its health, as through a manoeuvre), :attr:`started` and :attr:`onset` (this
frame found it moving, and how many frames ago the change began — Page's estimate, the frames
since the alarming sum left zero, extended for a ramp by the frames the mean took to lag by k
standard deviations: what was learned since is taken back), and :attr:`moved`, how far the level moved this frame
because the day changed (the whole update while moving, nothing while steady, where an update
is a refinement of one constant day). A tracking estimator refers each frame's health to the
best day known (``docs/design/tracking-gain.md``); it refers frames only by refinements, not
by the day's changes, or a warming day is read back into the health learned before it
(``docs/design/day.md``: the 15 K front moved D_com by 0.006 that way).

:class:`AirOrEngine` tells a change of the day the gain reads from the engine's (rule 6 of
``docs/design/day.md``): the gap between the gain's day and T2's own reading follows no air.

Why one file of some 330 lines: the day's filter and the test of whether what it found moving
was the air are one question — what the loop may take for the day — and read the same readings.
"""

from __future__ import annotations

import math

import numpy as np

from turboshaft.estimation.filter_state import FilterState
from turboshaft.signals import FRAME_DT

#: the least scatter [K] the steady day's change detector standardizes its innovations by: the
#: onboard model's day is solved to 0.01 K (its digits), and a model a trim's tolerance off moves
#: the gain's day by as much, which no sensor's noise covers once the sensors are some thirty
#: times the contract's. Measured, fig7 with every channel's noise x0.01 (E1 100 %, the new
#: engine's health held to the end): the deterioration's share of the gain's day, 0.21 K against
#: 0.01 K of scatter, was found moving 3 frames after it came, before rule 6 can judge a step (5
#: frames, :data:`MIN_STEP`); with rule 6 made to judge it, the health restarted and a second
#: later a 0.012 K move of the gain's day was found moving, and the restart taken back. With the
#: floor: 0.08 %, x0.03 0.05 % (was 48 %, one seed of two). The contract's sensors leave the day's
#: readings 0.3-1 K of scatter, x0.1 0.03-0.1 K: their figures are the same
DETECT_SD_FLOOR = 0.05


class DayFilter(FilterState):
    """One value a frame (``x``, a 1-element array of the day's reading [K]); returns the level
    [K] as a 1-element array. Parameters: see the module; ``dt`` [s] the frame period."""

    def __init__(self, dt: float = FRAME_DT, h: float = 12.0, k: float = 0.5, memory: float = 300.0,
                 clip: float = 3.0, rate_sd: float = 0.5, accel_sd: float = 0.02, hold: float = 5.0,
                 rate_z: float = 2.0, scatter_memory: float = 10.0, warmup: int = 20):
        for name, v in (("dt", dt), ("h", h), ("memory", memory), ("rate_sd", rate_sd), ("hold", hold),
                        ("scatter_memory", scatter_memory)):
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be > 0, got {v!r}")
        for name, v in (("k", k), ("accel_sd", accel_sd), ("rate_z", rate_z)):
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{name} must be >= 0, got {v!r}")
        if not (math.isfinite(clip) and clip > k):
            raise ValueError(f"clip must be a number above k = {k}, got {clip!r}")
        self.dt, self.h, self.k, self.clip = float(dt), float(h), float(k), float(clip)
        self.n_max = max(1, int(round(memory / dt)))
        self.tau = float(memory)
        self.rate_var0 = float(rate_sd) ** 2
        q = float(accel_sd) ** 2
        # white acceleration over a frame: the level's and rate's process noise [K^2, K^2/s, K^2/s^2]
        self._Q = q * np.array([[dt**3 / 3, dt**2 / 2], [dt**2 / 2, dt]])
        self._F = np.array([[1.0, dt], [0.0, 1.0]])
        self.hold_frames = max(1, int(round(hold / dt)))
        self.rate_z = float(rate_z)
        self.b = dt / scatter_memory
        self.warmup = int(warmup)
        self.reset()

    def reset(self) -> None:
        self.x: np.ndarray | None = None     # level [K], rate [K/s]
        self.P: np.ndarray | None = None     # their covariance (moving mode)
        self.var: float | None = None        # the readings' scatter R [K^2]
        self.n = 0                           # the frames the level is worth (the mean's count, up to n_max)
        self.w2 = 1.0                        # steady mode: the sum of the mean's squared weights
        self.gp = self.gm = 0.0
        self.moving = False
        self.quiet = 0                       # frames since the last alarm (moving mode)
        self.calm = 0                        # frames in a row with the rate known and near zero (moving mode)
        self.moved = 0.0                     # the level's change this frame that the day made [K]
        self.started = False                 # this frame found the day moving (steady -> moving)
        self.onset = 0                       # then: the frames since the change began (Page's, for a ramp)
        self._since = (0, 0)                 # the frames since each sum (up, down) last stood at 0
        self._from = (0.0, 0.0)              # the level each sum left 0 from [K]
        self.alarms = 0
        self.frames = 0
        self._first: tuple = ()
        self.y: np.ndarray | None = None

    @property
    def rate(self) -> float:
        """The day's rate [K/s] (0 while steady)."""
        return 0.0 if self.x is None else float(self.x[1])

    def _level_var(self) -> float:
        """The level's variance [K^2]: the mean's (the scatter through its weights) or the
        Kalman filter's."""
        return float(self.P[0, 0]) if self.moving else self.var * self.w2

    def sd(self) -> np.ndarray | None:
        """One standard deviation of the level [K]; None until the scatter is known."""
        if self.var is None:
            return None
        return np.array([math.sqrt(max(self._level_var(), 0.0))])

    def shift(self, delta: float) -> None:
        """The day changed by ``delta`` [K] where the readings did not show it (read otherwise:
        T2 through a manoeuvre): the level moves by it, and what the sums held is forgotten."""
        if self.x is None:
            return
        self.x = np.array([float(self.x[0]) + delta, float(self.x[1])])
        self.y = np.array([float(self.x[0])])
        self._first = tuple(v + delta for v in self._first)
        self.gp = self.gm = 0.0
        self._since, self._from = (0, 0), (float(self.x[0]),) * 2

    def rearm(self) -> None:
        """Forget what the change detector's sums hold (not the level): the readings they summed
        were read against a model whose health has changed since, and a change of the engine is
        not the air's (:meth:`turboshaft.estimation.strategy.TrackingEstimation.after`)."""
        if self.x is None:
            return
        self.gp = self.gm = 0.0
        self._since, self._from = (0, 0), (float(self.x[0]),) * 2

    def __call__(self, x) -> np.ndarray:
        z = float(x[0]) if type(x) is np.ndarray and x.shape == (1,) else float(np.asarray(x, float).reshape(-1)[0])
        self.frames += 1
        self.moved = 0.0
        self.started = False
        if self.var is None:                  # the first frames: their mean, and their scatter
            self._first = (*self._first, z)
            self.n = len(self._first)
            self.w2 = 1.0 / self.n
            level = float(np.mean(self._first))
            self.x = np.array([level, 0.0])
            if self.n >= self.warmup:
                self.var = max(float(np.var(np.array(self._first), ddof=1)), 1e-30)
                self._first = ()
            self.y = np.array([level])
            return self.y
        level_before = float(self.x[0])
        if self.moving:
            x_p = self._F @ self.x
            P_p = self._F @ self.P @ self._F.T + self._Q
            S = P_p[0, 0] + self.var
        else:
            x_p, P_p = self.x, None
            R = max(self.var, DETECT_SD_FLOOR * DETECT_SD_FLOOR)
            S = R * self.w2 + R
        sd = math.sqrt(S)
        e = (z - (float(x_p[0]) if self.moving else level_before)) / sd      # steady: x_p is x, its level level_before
        ec = min(max(e, -self.clip), self.clip)
        self.gp = max(0.0, self.gp + ec - self.k)
        self.gm = max(0.0, self.gm - ec - self.k)
        since = (self._since[0] + 1 if self.gp > 0 else 0, self._since[1] + 1 if self.gm > 0 else 0)
        self._from = tuple(level_before if n == 1 else f for n, f in zip(since, self._from))
        self._since = since
        start_level = level_before
        if self.gp > self.h or self.gm > self.h:
            self.alarms += 1
            side = 0 if self.gp > self.h else 1
            # the change began before its sum left 0: on a ramp the sum starts once the mean lags by
            # k standard deviations, and (clip aside) m = sqrt(2 h sd / r) frames later it passes h,
            # so the ramp began k m^2 / (2 h) frames before the sum left 0. Noise resets the sum late
            # (a 0.5 K/s front, measured: m = 9 frames, the front 29 frames before the alarm), so
            # twice that and a second: to learn a few seconds less costs little, a wrong health much
            m = self._since[side]
            self.onset = int(round(2.0 * (m + self.k * m * m / (2.0 * self.h)) + 1.0 / self.dt))
            start_level = self._from[side]
            self._since = (0, 0)
            self.gp = self.gm = 0.0
            self.quiet = 0
            if not self.moving:               # the day moves: open the rate, and the level to the readings
                self.moving = self.started = True
                P_p = np.array([[self.var, 0.0], [0.0, self.rate_var0]])
            else:                             # moving, and the readings left it again: the rate changed
                P_p = np.array([[max(P_p[0, 0], self.var), P_p[0, 1]], [P_p[1, 0], max(P_p[1, 1], self.rate_var0)]])
            S = P_p[0, 0] + self.var
            sd = math.sqrt(S)
        if self.moving:
            K = P_p[:, 0] / S
            self.x = x_p + K * (ec * sd)      # the innovation clipped: no one reading moves it far
            self.P = P_p - np.outer(K, P_p[0, :])
            # the day's change: this frame's move, and on the frame it is found moving, the mean's
            # move since the change began (it took the change for refinements until the alarm)
            self.moved = float(self.x[0]) - (start_level if self.started else level_before)
            self.quiet += 1
            self.n = max(1, min(self.n_max, int(round(self.var / max(float(self.P[0, 0]), 1e-30)))))
            rate_sd = math.sqrt(max(float(self.P[1, 1]), 0.0))
            # calm: the rate known (its sd down to a tenth of the prior's) and within rate_z sd of zero
            calm = rate_sd <= 0.1 * math.sqrt(self.rate_var0) and abs(float(self.x[1])) <= self.rate_z * rate_sd
            self.calm = self.calm + 1 if calm else 0
            if self.quiet >= self.hold_frames and self.calm >= self.hold_frames:
                # steady again: the rate back to zero; the level a mean worth as many frames
                self.moving = False
                self.w2 = 1.0 / self.n
                self.x = np.array([float(self.x[0]), 0.0])
        else:
            # the mean since the day last moved (the change-detecting mean's, and its scatter's update)
            s3 = 3.0 * math.sqrt(self.var)
            r = min(max(z - level_before, -s3), s3)
            self.var = self.var + self.b * (r * r - self.var)
            self.n = min(self.n + 1, self.n_max)
            a = 1.0 / self.n
            self.x = np.array([level_before + (z - level_before) * a, 0.0])
            self.w2 = (1.0 - a) ** 2 * self.w2 + a * a
        self.y = np.array([float(self.x[0])])
        return self.y


#: the fewest frames a step of the gap is judged on: a sensor whose noise grew moves the gap's mean
#: in its first frames too (T3's five times its own: 4 frames after it began, the day found
#: moving and the gap's last 3 off by 4 standard errors), and only its scatter tells it from a
#: step, which takes frames to show
MIN_STEP = 5


class AirOrEngine:
    """Whether a change of the day a gain found is the air's or the engine's (rule 6 of
    ``docs/design/day.md``).

    The gain's day (its fourth unknown, read from the gas path and T2) and T2's own reading of the
    ISA deviation both follow the air; the gap between them does not. A change of the engine the
    gain has not learned yet reads partly as a change of its day (the model runs on the old
    health), and moves the gap. Fed each frame's gap [K] (:meth:`push`, the frames the gain's
    day filter reads, NaN where T2 gave none), :meth:`engine` says whether the gap's mean over the
    last n frames (any n up to the change's onset) differs from its mean over the ``before``
    frames ahead of them by more than ``z`` standard errors, the gap's scatter taken from those
    frames (with fewer than ``min_before`` of them it says nothing: False), and its scatter since
    no more than ``scatter_ratio`` times its variance before.

    Why: with precise sensors the gain's day is precise too, and a deterioration step's share of
    it was found moving before the health restarted; the health was then held as through a move of
    the air, the model stayed wrong, and so did the gain's day, to the end of the flight (fig7 with
    the gas path's and T2's noise at a tenth of the contract's: E1 102 %). T2 had seen no change.
    With the contract's noise the gap's scatter is T2's (1 K), and a day found moving is the air's
    unless T2 contradicts it by z standard errors.
    """

    def __init__(self, look_back: int, before: int, z: float = 4.0, min_before: int = 40, scatter_ratio: float = 3.0):
        if look_back < 1 or before < 1 or not (math.isfinite(z) and z > 0) or not scatter_ratio > 0:
            raise ValueError(f"look_back and before must be >= 1 frame, z and scatter_ratio > 0, got {look_back}, "
                             f"{before}, {z}, {scatter_ratio}")
        self.look_back, self.before, self.z, self.min_before = int(look_back), int(before), float(z), int(min_before)
        self.scatter_ratio = float(scatter_ratio)
        self.size = self.look_back + self.before
        self.reset()

    def reset(self) -> None:
        self._buf = np.full(self.size, np.nan)
        self._k = 0

    def state(self) -> tuple:
        return self._buf.copy(), self._k

    def restore(self, state: tuple) -> None:
        buf, self._k = state
        self._buf = buf.copy()

    def push(self, gap: float) -> None:
        """This frame's gap [K]: the gain's day less T2's reading of it (NaN: no reading)."""
        self._buf[self._k % self.size] = gap
        self._k += 1

    def engine(self, onset: int) -> bool:
        """Whether the gap's last n frames left its mean before them, for some n from
        :data:`MIN_STEP` up to ``onset`` (1 .. look_back): the change detector's onset counts
        frames of its slow start too, and the engine's share of the gap can be in the last few of
        them only. A gap that got noisier (the last n frames, or the onset's frames each side of
        the split about its own mean, more than ``scatter_ratio`` times as scattered as before)
        moved for no change of the engine but a sensor's noise: False. (A sensor the validation
        already doubts is the loop's to judge:
        :attr:`turboshaft.estimation.strategy.TrackingEstimation.in_doubt`.)"""
        onset = max(1, min(int(onset), self.look_back))
        m = min(self._k, self.size)
        if m <= self.min_before:
            return False
        gaps = self._buf[np.arange(self._k - m, self._k) % self.size]
        for n in range(min(MIN_STEP, onset), min(onset, m - 1) + 1):     # a step stays: MIN_STEP frames
            recent = gaps[m - n:]
            recent = recent[np.isfinite(recent)]
            prior = gaps[:m - n]
            prior = prior[np.isfinite(prior)][-self.before:]
            if len(recent) < 1 or len(prior) < self.min_before:
                continue
            var = float(np.var(prior, ddof=1))
            se = math.sqrt(var * (1.0 / len(recent) + 1.0 / len(prior)))
            if not (se > 0.0 and abs(float(np.mean(recent)) - float(np.mean(prior))) > self.z * se):
                continue
            # the mean moved: by a step (the onset's frames, each side of the split about its own
            # mean, as scattered as before), or by more noise
            ahead = gaps[m - onset:m - n]
            ahead = ahead[np.isfinite(ahead)]
            dof = len(recent) + len(ahead) - 1 - (len(ahead) > 0)
            if dof < 2:
                return True
            scatter = (float(((recent - recent.mean()) ** 2).sum())
                       + (float(((ahead - ahead.mean()) ** 2).sum()) if len(ahead) else 0.0)) / dof
            if scatter <= self.scatter_ratio * var and float(np.var(recent, ddof=1)) <= self.scatter_ratio * var:
                return True
        return False
