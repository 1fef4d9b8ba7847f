"""Quasi-steady operation, read from the measured spool speeds: where the health estimate is held.

Deterioration does not change within a manoeuvre, but a steady-state onboard model read during
one does: while a spool accelerates, its turbine and its load are out of balance and the gas
path is not the steady one at those speeds. :class:`QuasiSteady` estimates both spools' rates
by least squares over the last :data:`WINDOW` [s] of frames (:class:`TrailingSlope`) and calls
the engine quasi-steady when both stay below :data:`RATE_LIMIT` and have done so for
:data:`SETTLE` [s]; when a manoeuvre is first seen, what the estimate filter learned in the
:data:`LOOK_AHEAD` [s] before is taken back (:meth:`QuasiSteady.guard`).

The error against the rates, and how the limits were chosen on the flight suite:
``docs/design/quasi-steady.md``.
"""

from __future__ import annotations

import math

import numpy as np

from turboshaft.signals import FRAME_DT

#: the window [s] of the rate estimates
WINDOW = 0.5
#: the largest |dNg/dt| and |dNp/dt| [%/s] of quasi-steady operation
RATE_LIMIT = 0.8
#: how long [s] the rates must have stayed below the limit
SETTLE = 2.0
#: after a manoeuvre whose rates stayed above the limit this long [s] (a level-off, the end of a
#: climb or a descent; the governor's answer to a deterioration step lasts less), the rates must
#: stay below it for SETTLE_LONG [s] before the estimate learns again: 2 s after descent_cruise's
#: level-off the gas path had not settled, and the change detector restarted its mean on a false
#: alarm 1.0-1.6 s after the hold (docs/design/quasi-steady.md)
LONG_BUSY = 2.0
SETTLE_LONG = 4.0
#: how far back [s] the estimate filter is put when a manoeuvre is seen (the rates are seen
#: late: a manoeuvre's first frames pass the window before their slope does, and one of them
#: restarted the change detector on a transient)
LOOK_AHEAD = 0.5


class TrailingSlope:
    """The least-squares slope of the last ``window`` [s] of a signal sampled every ``dt`` [s]
    (its unit per second; NaN until the window is full): with ``degree`` 1, a straight line's, the
    rate half a window before the newest sample; with ``degree`` 2, the derivative at the newest
    sample of the parabola fitted to the window (no lag behind a rate that changes steadily, at
    more noise: 2.8 times the signal's noise per second over 1 s, against the line's 1.9 over
    0.5 s). A ring buffer with the weights rolled to match: one dot product a frame."""

    def __init__(self, window: float, dt: float = FRAME_DT, degree: int = 1):
        for name, v in (("window", window), ("dt", dt)):
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be > 0, got {v!r}")
        if degree not in (1, 2):
            raise ValueError(f"degree must be 1 (a line) or 2 (a parabola), got {degree!r}")
        self.n = max(2 * degree + 1, int(round(window / dt)) + 1)
        if degree == 1:
            t = (np.arange(self.n) - (self.n - 1) / 2) * dt
            w = t / np.dot(t, t)              # slope = w . samples, oldest first
        else:                                 # the parabola's derivative at the newest sample (t = 0)
            t = (np.arange(self.n) - (self.n - 1)) * dt
            w = np.linalg.pinv(np.vander(t, 3, increasing=True))[1]
        # with the newest sample at slot i, the weights rolled to match
        self._w = np.array([np.roll(w, i + 1) for i in range(self.n)])
        self.reset()

    def reset(self) -> None:
        self._buf = np.zeros(self.n)
        self._count = 0
        self.slope = math.nan

    def state(self) -> tuple:
        """What :meth:`restore` takes back (the buffer is updated in place: a copy)."""
        return self._buf.copy(), self._count, self.slope

    def restore(self, state: tuple) -> None:
        buf, self._count, self.slope = state
        self._buf = buf.copy()

    def __call__(self, value: float) -> float:
        i = self._count % self.n
        self._buf[i] = value
        self._count += 1
        self.slope = float(self._w[i] @ self._buf) if self._count >= self.n else math.nan
        return self.slope


class QuasiSteady:
    """Fed one frame's Ng and Np [%] at a time; ``steady`` says whether to learn from it.

    ``dt`` [s]: the frame period; ``window``, ``rate_limit``, ``settle``, ``long_busy``,
    ``settle_long``: see the module.
    """

    def __init__(self, dt: float = FRAME_DT, window: float = WINDOW, rate_limit: float = RATE_LIMIT,
                 settle: float = SETTLE, look_ahead: float = LOOK_AHEAD, long_busy: float = LONG_BUSY,
                 settle_long: float = SETTLE_LONG):
        for name, v in (("dt", dt), ("window", window), ("rate_limit", rate_limit), ("long_busy", long_busy)):
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be > 0, got {v!r}")
        for name, v in (("settle", settle), ("settle_long", settle_long)):
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{name} must be >= 0 s, got {v!r}")
        self._slopes = (TrailingSlope(window, dt), TrailingSlope(window, dt))
        self.n = self._slopes[0].n
        self.rate_limit = float(rate_limit)
        self.settle_frames = int(round(settle / dt))
        self.long_busy_frames = max(1, int(round(long_busy / dt)))
        self.settle_long_frames = int(round(settle_long / dt))
        self.look_ahead = max(0, int(round(look_ahead / dt)))
        self.reset()

    def reset(self) -> None:
        for sl in self._slopes:
            sl.reset()
        self._count = 0
        self._calm = 0
        self._busy = 0                          # frames of the rates above the limit, in a row
        self._need = self.settle_frames         # calm frames this calm stretch needs before it is steady
        self.rates = (math.nan, math.nan)
        self.steady = False
        self.held = 0                           # frames held since the last reset
        self._pending: list = []                # the filter's states before each of the last look_ahead frames

    def guard(self, filt, ng: float, np_: float) -> bool:
        """Run the detector on a frame and keep ``filt`` (the estimate filter, a
        :class:`~turboshaft.estimation.interface.FilterState`) to it: returns
        True where the frame is to be learned from. On the frame a manoeuvre is first seen, the
        filter is put back to its state of ``look_ahead`` frames before (what it learned from the
        manoeuvre's first frames, before their slope showed, is forgotten); then it is held."""
        steady = self(ng, np_)
        if not steady:
            if self._pending:
                filt.restore(self._pending[0])              # the oldest kept state
                self._pending.clear()
            return False
        self._pending.append(filt.state())
        if len(self._pending) > self.look_ahead:
            self._pending.pop(0)
        return True

    def __call__(self, ng: float, np_: float) -> bool:
        """Add a frame; True where it is quasi-steady (learn from it), False to hold."""
        rg, rp = self._slopes[0](ng), self._slopes[1](np_)
        self._count += 1
        if self._count < self.n:                # the first half second: no rate yet, held
            self.steady = False
        else:
            self.rates = (rg, rp)
            calm = abs(rg) <= self.rate_limit and abs(rp) <= self.rate_limit
            if calm:
                if not self._calm:              # a manoeuvre just ended: how long it was sets the settle
                    self._need = self.settle_long_frames if self._busy >= self.long_busy_frames else self.settle_frames
                self._calm += 1
                self._busy = 0
            else:
                self._calm = 0
                self._busy += 1
            # settled for long enough, or calm ever since the first rate (a run that starts steady)
            self.steady = self._calm > self._need or self._calm == self._count - self.n + 1
        if not self.steady:
            self.held += 1
        return self.steady
