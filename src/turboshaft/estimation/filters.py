"""The filters on the estimates before they correct the onboard model (the loop of the paper's
Fig. 5): a first-order low-pass, and the change-detecting mean (CUSUM) the learned estimators
use; :func:`make_filter` builds either from its spec (the CLI's ``--filter``, the slave's
``filter`` parameter, the registry's defaults). Each keeps its whole state in its attributes
(:class:`FilterState`), so the adaptive loop can take back what a manoeuvre's first frames taught.
Why the change detector's options, and what each bought: ``docs/design/change-detector.md``.

Why one file of some 380 lines: the filters and the one spec parser that builds them; the
change detector's options (onset, trend, revert) share its state and its frame.
"""

from __future__ import annotations

import math

import numpy as np

from turboshaft.errors import EstimatorError
from turboshaft.estimation.day import DayFilter
from turboshaft.estimation.filter_kernels import cusum_frame, line_frame, mean_frame
from turboshaft.estimation.filter_state import FilterState
from turboshaft.signals import FRAME_DT


class LowPassFilter(FilterState):
    """First-order low-pass on the estimates, y_k = y_k-1 + a (x_k - y_k-1),
    a = dt / (tau + dt): time constant ``tau`` [s] at frames ``dt`` [s] apart; ``tau`` = 0
    passes estimates through. The first frame after a reset starts the filter at its value."""

    def __init__(self, tau: float, dt: float = FRAME_DT):
        if not (math.isfinite(tau) and tau >= 0):
            raise ValueError(f"smoothing time constant must be >= 0 s, got {tau!r}")
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"frame period must be > 0 s, got {dt!r}")
        self.tau, self.dt = float(tau), float(dt)
        self.a = dt / (tau + dt)
        self.y: np.ndarray | None = None

    def reset(self) -> None:
        self.y = None

    def __call__(self, x: np.ndarray) -> np.ndarray:
        if self.y is None or self.a == 1.0:
            self.y = np.array(x, dtype=float)
        else:
            self.y = self.y + self.a * (x - self.y)
        return self.y


#: revert: how soon [s] after a restart a second alarm may undo it (a burst of bad frames lasts a
#: handful of frames; a change of the health stays)
REVERT_WINDOW = 2.0
#: revert: how close (standard deviations of the two means' difference) the level after the second
#: alarm must be to the one before the first
REVERT_Z = 3.0
#: revert: or how much of the way back from the burst's level to the one before, at least
REVERT_SHARE = 0.75
#: revert: a frame whose innovation passes this many standard deviations is wild (a burst's)
REVERT_WILD = 3.0


class ChangeDetectingMean(FilterState):
    """Mean of the estimates since the last detected change (CUSUM), for deteriorations that
    are piecewise constant or drift slowly.

    Per output j, with m_j the mean so far and s_j a robust running estimate of the per-frame
    scatter of the estimates, the two-sided CUSUM of the standardized innovations
    e = (x_j - m_j) / s_j,

        g+ = max(0, g+ + e - k),   g- = max(0, g- - e - k),

    raises an alarm when either passes ``h`` (Page 1954; a delay of h / (delta - k) frames for a
    shift of delta standard deviations; k = 0.5, h = 8 on three outputs of white noise, measured:
    12 false alarms in 12,000 frames, none at h = 12 with innovations clipped at 3). An alarm on any output restarts every mean at the
    current frame; otherwise m <- m + (x - m) / min(n, n_max), the plain mean since the
    restart up to ``memory`` [s] of frames, an exponential memory of that length beyond, so a
    slow drift is still followed. The scatter s_j is learned from innovations clipped at
    3 s_j (an exponential mean over ``scatter_memory`` [s]), seeded from the first frames.

    :meth:`sd` is the output's standard error: s_j times the root of the sum of the squared
    weights the output gives the frames (1/n for the plain mean; for the exponential memory
    the recursion w2 <- (1 - a)^2 w2 + a^2, a = 1/n_max, which tends to a / (2 - a); for the
    line's level its weights' sum of squares), so frames taken as independent — what a
    frame's estimate is for an estimator read from white sensor noise.

    ``trend``: a slow drift is followed without lag. Beside the mean, a weighted least-squares
    line through the frames since the restart (weights the mean's memory, exponential over
    ``memory``) gives a level and a slope per output; where the slope differs from zero by more
    than ``trend_z`` of its standard deviation (the scatter s_j through the weights, sandwich
    form) after at least ``trend_min`` [s] of frames, the output is the line's level now, not the
    mean, and the innovations are taken against it (so the CUSUM does not alarm on a ramp the
    line follows). Why: the mean of ``memory`` seconds lags a ramp by about the ramp's change in
    ``memory`` — D_com 0 -> -0.02 over 600 s is 1e-3 in 30 s, the whole of issue 20's bar — and
    its alarms every few tens of seconds restart it from few frames. A constant health almost
    never passes the test, and then the output is the mean, as without ``trend``.

    ``carry``: the last ``carry`` components of each frame are carried, not judged: averaged
    with the same weights as the others (the mean's, and the line's where an output trends) but
    never tested for a change or a trend, and never the cause of a restart. What each judged
    output was averaged with is :attr:`carried` (outputs x carry): the adaptive loop carries the
    day each frame's health was referred to, so that the mean can be referred to today's day
    (:meth:`turboshaft.estimation.strategy.TrackingEstimation.after`; docs/design/tracking-gain.md).
    """

    def __init__(self, dt: float = FRAME_DT, h: float = 8.0, k: float = 0.5, memory: float = 30.0,
                 scatter_memory: float = 10.0, warmup: int = 20, clip: float | None = None, onset: bool = False,
                 trend: bool = False, trend_z: float = 4.0, trend_min: float = 10.0, carry: int = 0,
                 revert: bool = False, revert_window: float = REVERT_WINDOW):
        for name, v in (("dt", dt), ("h", h), ("memory", memory), ("scatter_memory", scatter_memory)):
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be > 0, got {v!r}")
        if not (math.isfinite(k) and k >= 0):
            raise ValueError(f"k must be >= 0, got {k!r}")
        self.dt, self.h, self.k = float(dt), float(h), float(k)
        self.n_max = max(1, int(round(memory / dt)))
        self.b = dt / scatter_memory
        self.warmup = int(warmup)
        if clip is not None and not (math.isfinite(clip) and clip > k):
            raise ValueError(f"clip must be a number above k = {k}, got {clip!r}")
        self.clip = None if clip is None else float(clip)
        # onset: an alarm restarts the mean at the mean of the frames since the alarming sum last
        # stood at zero (Page's estimate of when the change began), not at the one frame that
        # raised it: a restart then costs no single-frame noise (needed where one frame's
        # scatter is large against the mean's: a tracking estimator's D_gas, 2e-3 a frame)
        self.onset = bool(onset)
        self.trend = bool(trend)
        # revert (with onset): a restart that a second alarm soon undoes, back to the level before
        # it, was a burst of bad frames: the state before it is taken back (:meth:`_back_to_before`)
        if revert and not onset:
            raise ValueError("revert needs onset (it compares the level an alarm restarts at with the one before)")
        self.revert = bool(revert)
        self.revert_frames = max(1, int(round(revert_window / dt)))
        if not (math.isfinite(trend_z) and trend_z > 0 and math.isfinite(trend_min) and trend_min > 0):
            raise ValueError(f"trend_z and trend_min must be > 0, got {trend_z!r}, {trend_min!r}")
        self.trend_z, self.trend_min = float(trend_z), max(3, int(round(trend_min / dt)))
        self.carry = int(carry)
        if self.carry < 0:
            raise ValueError(f"carry must be >= 0, got {carry!r}")
        self.lam = 1.0 - 1.0 / self.n_max      # the line's forgetting factor per frame
        self.tau = memory                      # reported as the filter's time scale
        self.reset()

    def reset(self) -> None:
        self.y: np.ndarray | None = None
        self.n = 0
        self.frames = 0
        self.var: np.ndarray | None = None
        self.gp = self.gm = None
        self._sums = None       # onset: per output and side, the sum of every output since its sum left 0
        self._line = None       # trend: the weighted sums of the line through the frames since the restart
        self.trending = None    # trend: per output, whether the line's level is the output
        self.carried: np.ndarray | None = None   # carry: per judged output, what it was averaged with
        self.alarms = 0
        self.reverts = 0
        self._before = None      # revert: (the state before the last restart's burst, the frame of the restart)
        self._run_start = None   # revert: the state before the latest run of wild frames began
        self._wild = False
        self._first: list[np.ndarray] = []
        self.w2 = 1.0           # the sum of the squared weights of the frames in the mean
        self._m = 0             # the judged outputs
        self._v_level = None    # trend: the sum of the squared weights of the line's level
        self.trend_held = False  # trend: no line followed for now (:meth:`hold_trend`)

    def sd(self) -> np.ndarray | None:
        """The standard error of each judged output (the class's note); None until the scatter
        is known (the first ``warmup`` frames after a reset)."""
        if self.var is None:
            return None
        m = self._m
        w2 = np.full(m, self.w2)
        if self.trending is not None and self._v_level is not None:
            w2 = np.where(self.trending, self._v_level, w2)
        return np.sqrt(self.var[:m] * w2)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        x = np.array(x, dtype=float)
        m = len(x) - self.carry                # the judged outputs; the rest carried
        if m < 1:
            raise ValueError(f"a frame of {len(x)} values cannot carry {self.carry}")
        self.frames += 1
        self._m = m
        if self.y is None:
            self.y, self.n, self.w2 = x, 1, 1.0
            self.gp, self.gm = np.zeros(m), np.zeros(m)
            self._first = [x]
            return self._out(m)
        if self.var is None:                   # seed the scatter from the first frames
            self._first = [*self._first, x]
            self.n += 1
            self.y = self.y + (x - self.y) / self.n
            self.w2 = 1.0 / self.n
            if len(self._first) >= self.warmup:
                self.var = np.maximum(np.var(np.array(self._first), axis=0, ddof=1), 1e-30)
                self._first = []
            return self._out(m)
        sums = self._sums if self._sums is not None else (np.zeros((2 * m, len(x))), np.zeros(2 * m))
        s, wildest, gp, gm, S, N, alarm = cusum_frame(x, self.y, self.var, self.gp, self.gm, sums[0], sums[1], m,
                                                      self.k, self.clip or 0.0, self.h, self.onset)
        if self.revert:
            self._mark_wild(wildest)
        self.gp, self.gm = gp, gm
        if self.onset:
            self._sums = (S, N)
        if alarm:
            self.alarms += 1
            if self.onset:
                g = np.concatenate([self.gp, self.gm])
                S, N = self._sums
                j = int(np.argmax(g))
                level, n = S[j] / N[j], int(N[j])
                if self._back_to_before(level[:m], n):
                    return self._out(m)
                if self.revert:      # the state from before the bad frames began, if they are a burst
                    self._before = None if self._run_start is None else (self._run_start, self.frames, level[:m])
                self.y, self.n, self.w2 = level, n, 1.0 / n
                self._sums = None
            else:
                self.y, self.n, self.w2 = x, 1, 1.0
            self.gp, self.gm = np.zeros(m), np.zeros(m)
            self._line = None
            self.trending = None
            return self._out(m)
        self.n = min(self.n + 1, self.n_max)
        a = 1.0 / self.n
        self.var, self.y = mean_frame(x, self.y, self.var, s, self.b, a)
        self.w2 = (1.0 - a) ** 2 * self.w2 + a * a
        if self.trend and not self.trend_held:
            return self._follow_trend(x, m)
        return self._out(m)

    def _mark_wild(self, wildest: float) -> None:
        """``revert``: at the first of a run of wild frames (an innovation beyond REVERT_WILD
        standard deviations: ``wildest``, the largest of this frame's), keep the state from before
        it — what a burst would be undone to."""
        wild = wildest > REVERT_WILD
        if wild and not self._wild:
            start = self.state()
            start.pop("_before", None)
            start.pop("_run_start", None)
            self._run_start = start
        self._wild = wild

    def _back_to_before(self, level: np.ndarray, n: int) -> bool:
        """``revert``: True where an alarm within :attr:`revert_frames` of the last restart finds
        the level it restarts at back where it stood before the wild frames that led to that
        restart (within :data:`REVERT_Z` of the two means' scatter, every judged output): the
        restart was a burst of bad frames, not a change — the state from before the burst is taken
        back and the burst forgotten (with the few good frames after it)."""
        if not self.revert or self._before is None:
            return False
        before, at, burst = self._before
        self._before = None
        if self.frames - at > self.revert_frames:
            return False
        m = len(level)
        was = before["y"][:m]
        sd = np.sqrt(before["var"][:m] / n + before["var"][:m] / max(1, before["n"]))
        # back: within the means' scatter, or at least REVERT_SHARE of the way back from the burst's
        # level (a tracking loop's first estimates after a burst carry its linearization's error)
        if not np.all(np.abs(level - was) <= np.maximum(REVERT_Z * sd, (1.0 - REVERT_SHARE) * np.abs(burst - was))):
            return False
        frames, alarms, reverts = self.frames, self.alarms, self.reverts
        self.restore(before)
        self.frames, self.alarms, self.reverts = frames, alarms, reverts + 1
        self._before = self._run_start = None
        self._wild = False
        return True

    def _out(self, m: int, level: np.ndarray | None = None) -> np.ndarray:
        """The output (the judged outputs, then the carried means), and :attr:`carried`: per
        judged output, the carried components averaged as that output was (the line's level where
        it trends)."""
        if not self.carry:
            return self.y
        mean_c = self.y[m:]
        if level is None or self.trending is None or not self.trending.any():
            self.carried = np.empty((m, len(mean_c)))
            self.carried[:] = mean_c
        else:
            self.carried = np.where(self.trending[:, None], level[m:][None, :], mean_c[None, :])
        return self.y

    def forget_trend(self) -> None:
        """Start the line again from the next frame (``trend``): what came before is not the
        same drift (the day changed under it, and its frames are referred to another day)."""
        self._line = None
        self.trending = None
        self._v_level = None

    def hold_trend(self, held: bool) -> None:
        """``trend``: while ``held``, no drift line is followed (the one followed so far is
        forgotten on the first such frame; the output is the mean from the line's level). The
        adaptive loop holds it while a sensor is left out: what that channel told is then learned
        slowly (the gain, learned on every channel, contracts weakly there), and a line through
        that direction ran away with the loop that fed it — p44 left out in a climb, 13 % E1 by the
        flight's end (docs/design/sensor-validation.md)."""
        if held and not self.trend_held:
            self.forget_trend()
        self.trend_held = bool(held)

    def skip(self) -> np.ndarray:
        """A frame with nothing to learn from (the health held through a manoeuvre): time passes.
        Where an output trends, its line is carried on to now — every frame of it one frame older,
        none added — so a drift is followed through the hold and the line's rate stays per frame of
        time, not per frame learned; elsewhere the mean stands. Returns the output."""
        m = self._m
        if not self.trend or self.trend_held or self._line is None or self.trending is None or not self.trending.any():
            return self.y
        s0, s1, s2, sy, say, q0, q1, q2, n = self._aged()
        self._line = [s0, s1, s2, sy, say, q0, q1, q2, n]
        det = s0 * s2 - s1 * s1
        if det <= 0.0:
            return self.y
        level = (s2 * sy - s1 * say) / det
        self._v_level = (s2 * s2 * q0 - 2 * s1 * s2 * q1 + s1 * s1 * q2) / det**2
        self.y = np.concatenate((np.where(self.trending, level[:m], self.y[:m]), self.y[m:]))
        return self._out(m, level)

    def _aged(self) -> list:
        """The line's sums with every frame one frame older (a -> a + 1), none added."""
        lam = self.lam
        _, _, _, sy, say, _, _, _, n = self._line
        s0, s1, s2, q0, q1, q2 = self._aged_scalars()
        return [s0, s1, s2, lam * sy, lam * (say + sy), q0, q1, q2, n]

    def _aged_scalars(self) -> tuple:
        """The line's sums common to every output (of w, w a, w a^2, w^2, w^2 a, w^2 a^2), every
        frame one frame older; :meth:`_aged` and ``line_frame`` age the per-output ones."""
        lam = self.lam
        s0, s1, s2, _, _, q0, q1, q2, _ = self._line
        l2 = lam * lam
        return (lam * s0, lam * (s1 + s0), lam * (s2 + 2 * s1 + s0),
                l2 * q0, l2 * (q1 + q0), l2 * (q2 + 2 * q1 + q0))

    def _follow_trend(self, x: np.ndarray, m: int) -> np.ndarray:
        """Add frame ``x`` to the line; where the slope of a judged output is significant, its
        level becomes the output. Returns the output."""
        if self._line is None:
            # ages a >= 0 of the frames (0: now); weights w = lam^a and their squares:
            # sums of w, w a, w a^2 (the same for every output), w x, w a x; of w^2, w^2 a, w^2 a^2
            self._line = [0.0, 0.0, 0.0, np.zeros_like(x), np.zeros_like(x), 0.0, 0.0, 0.0, 0]
        # every frame one older (a -> a + 1), then the new one at age 0 (the scalar sums here, the
        # per-output ones and the fit in line_frame)
        _, _, _, sy, say, _, _, _, n = self._line
        lam = self.lam
        s0, s1, s2, q0, q1, q2 = self._aged_scalars()
        s0, q0 = s0 + 1.0, q0 + 1.0
        det = s0 * s2 - s1 * s1
        fit = n + 1 >= self.trend_min and det > 0.0
        # the slope's variance, weights w: (X'WX)^-1 X'W^2X (X'WX)^-1 times the scatter
        coef = (s1 * s1 * q0 - 2 * s0 * s1 * q1 + s0 * s0 * q2) / det**2 if fit else 0.0
        sy, say, out, trending, level = line_frame(x, sy, say, lam, self.y, self.var, m, s0, s1, s2,
                                                   det if fit else 1.0, coef, self.trend_z, fit)
        self._line = [s0, s1, s2, sy, say, q0, q1, q2, n + 1]
        if not fit:
            self.trending = np.zeros(m, bool)
            self._v_level = None
            return self._out(m)
        self.trending = trending
        # the level's weights: (s2 - s1 a) w / det; the sum of their squares
        self._v_level = (s2 * s2 * q0 - 2 * s1 * s2 * q1 + s1 * s1 * q2) / det**2
        self.y = out
        return self._out(m, level)


def make_filter(spec: str | float | None, dt: float = FRAME_DT, carry: int = 0):
    """A filter from its spec: ``"none"``, ``"lowpass:TAU"`` (TAU [s]), a number (the same as
    lowpass), or ``"cusum"`` (:class:`ChangeDetectingMean`; ``"cusum:H"`` sets its threshold,
    ``"cusum:H:MEMORY"`` its memory [s] too, ``"cusum:H:MEMORY:CLIP"`` clips each standardized
    innovation at +-CLIP first, so that an alarm needs ceil(H / (CLIP - k)) frames in a row;
    ``"cusum:H:MEMORY:CLIP:onset"`` restarts the mean at the change's onset, not its last frame;
    ``...:trend`` follows a significant drift with a line, ``...:onset,trend`` both; ``revert``
    with ``onset`` undoes a restart a burst of bad frames caused); ``"day"`` or
    ``"day:H:MEMORY:CLIP:RATE_SD:ACCEL_SD:HOLD"`` the day's filter that follows a day that moves
    (:class:`turboshaft.estimation.day.DayFilter`, one output). ``carry``:
    the last components of each frame carried, not judged (:class:`ChangeDetectingMean`; a
    low-pass filters them as the others, which is the same)."""
    if spec is None or spec == "none":
        return LowPassFilter(0.0, dt)
    if isinstance(spec, (int, float)):
        return LowPassFilter(float(spec), dt)
    name, _, arg = str(spec).partition(":")
    try:
        if name == "lowpass":
            return LowPassFilter(float(arg or 1.0), dt)
        if name == "day":
            fields = [float(v) for v in arg.split(":")] if arg else []
            keys = ("h", "memory", "clip", "rate_sd", "accel_sd", "hold")
            if len(fields) > len(keys):
                raise ValueError(f"a day filter takes at most {len(keys)} fields ({':'.join(keys)}), got {len(fields)}")
            return DayFilter(dt, **dict(zip(keys, fields)))
        if name == "cusum":
            h, _, rest = arg.partition(":")
            memory, _, rest = rest.partition(":")
            clip, _, flags = rest.partition(":")
            flags = set(flags.split(",")) - {""}
            if flags - {"onset", "trend", "revert"}:
                raise ValueError(f"the fifth field is any of 'onset', 'trend', 'revert' (comma-separated) or "
                                 f"nothing, got {','.join(sorted(flags))!r}")
            return ChangeDetectingMean(dt, h=float(h or 8.0), memory=float(memory or 30.0),
                                       clip=float(clip) if clip else None, onset="onset" in flags,
                                       trend="trend" in flags, carry=carry, revert="revert" in flags)
    except ValueError as exc:
        raise EstimatorError(f"bad filter spec {spec!r}: {exc}") from None
    raise EstimatorError(f"unknown filter {spec!r}: none, lowpass:TAU, cusum[:H...] or day[:H...]")

