"""How an estimator takes part in the adaptive loop: one protocol, two strategies.

Every frame of :class:`turboshaft.adaptive.AdaptiveModel` calls, in this order,

1. :meth:`~DirectEstimation.before` — the health the onboard model is solved with this frame;
2. :meth:`~DirectEstimation.day` — the day [K of ISA deviation] it is solved on, from the one
   the inlet reads;
3. :meth:`~DirectEstimation.correct` — what the estimator reads off the solved onboard model;
4. :meth:`~DirectEstimation.after` — this frame's :class:`Estimate` (the health published, the
   raw estimate, the estimator's time); :meth:`~DirectEstimation.unsolved` when the onboard
   model could not be solved.

- :class:`DirectEstimation` (the paper's, the baselines', the EKF's): measurements -> health ->
  filter, all in ``before``; the onboard model runs on this frame's filtered estimate.
- :class:`TrackingEstimation` (:class:`~turboshaft.estimation.tracking.TrackingEstimator`, the
  default ``mrr``): the onboard model runs on the health it holds; its residuals -> correction
  (``correct``) -> quasi-steady guard -> filter (``after``), kept for the next frame.

An estimator names its strategy (:attr:`HealthEstimator.strategy
<turboshaft.estimation.interface.HealthEstimator.strategy>`): a new kind of method is a
strategy class, not a new branch of the loop. ``check`` is the frame checks' test of a raw
estimate (:meth:`turboshaft.validation.FrameChecks.health`): it raises MeasurementError, and the
loop then restores what :meth:`state` saved. Why the tracking loop refers each frame's health to
the day: ``docs/design/tracking-gain.md``.

Why one file of some 360 lines: the protocol and its two strategies, and the tracking strategy's
rules for the day (the referral, the look-back when the day is found moving, the day through a
hold), which all act on one state that :meth:`TrackingEstimation.state` takes back whole.
"""

from __future__ import annotations

import math
import operator
import time
from collections import deque
from typing import Callable, NamedTuple

import numpy as np

from turboshaft.engine.health import Health
from turboshaft.estimation.day import AirOrEngine
from turboshaft.estimation.filters import make_filter
from turboshaft.estimation.quasi_steady import QuasiSteady
from turboshaft.signals import CHANNELS, ESTIMATED, ESTIMATED_OF, HEALTH_CLIP, VALIDATION_ONLY, noise_sd

#: the filter on the ISA deviation the inlet's T2 reads: the mean since the day last moved, up to
#: 60 s (1 K of sensor noise a frame becomes 0.03 K; a 2 s low-pass left 0.16 K, 0.2 % of HPP),
#: and a level and rate while it moves (:class:`turboshaft.estimation.day.DayFilter`)
INLET_FILTER = "day:8:60"
#: the same for a tracking estimator, whose health moves 0.0076 per kelvin its model's day is
#: wrong: up to 300 s of memory, innovations clipped at 3 standard deviations (docs/design/day.md)
TRACKING_INLET_FILTER = "day:12:300:3"
#: the filter on the day a gain tracks (its fourth unknown): as the inlet's
TRACKING_DAY_FILTER = TRACKING_INLET_FILTER
#: how far back [s] the health filter can be taken when the day is found moving: to the change's
#: onset by the day filter's CUSUM (at 0.1 K/s the alarm comes some 5 s after it)
DAY_LOOK_BACK = 10.0
#: a rate of the day [K/s] no air reaches (the suite's fronts and valleys: 0.1-0.5 K/s): a restart of
#: the health faster than a change of the day this fast explains is the engine's (measured on every
#: restart of the suite and the nine points, seed 0: the 52 within 6 s of a step 0.29-19 K/s, the
#: slow ones its refinements; of the rest, fig7's and table2_2's late refinements 0.7-8.8, a day's
#: change 0.50 at most, warming_cruise's)
AIR_RATE = 1.0
#: through a manoeuvre, where the health is held and the gas path is not read for the day, the day
#: is read from T2 alone: the line through the hold's readings, at its last frame, against the
#: inlet's level before the hold; taken once the two differ by HOLD_DAY_Z standard deviations
#: (a steady day's hold moves nothing: the paper's points hold at their steps) and the hold has
#: lasted HOLD_DAY_MIN [s]. valley_descent's air warms 0.1 K/s from its descent's start; through the
#: 8 s hold the model's day fell 0.85 K behind and the first frames after it took that for
#: deterioration (SMC 4.07 -> 2.95 % per frame, mrr, 5 seeds; at 3 sd a level-off where the day
#: does not change passed the test: docs/design/day.md, rule 5)
HOLD_DAY_Z = 4.0
HOLD_DAY_MIN = 1.0
#: a day found moving is the engine's when the gap between the gain's day and T2's own reading
#: moved by AIR_GAP_Z standard errors since the change's onset, against the AIR_GAP_BEFORE [s] of
#: frames ahead of it (:class:`turboshaft.estimation.day.AirOrEngine`; docs/design/day.md, rule 6)
AIR_GAP_Z = 4.0
AIR_GAP_BEFORE = 10.0
_NG, _NP, _T2 = CHANNELS.index("Ng"), CHANNELS.index("Np"), CHANNELS.index("T2")


class Estimate(NamedTuple):
    """One frame's estimate: what the loop publishes."""

    health: dict       # D_com, D_gas, D_pow [1] after the filter, within +-HEALTH_CLIP
    raw: dict          # the estimator's D_com, D_gas, D_pow before the filter [1]
    time: float        # the estimator's time this frame [s]
    sd: dict | None = None   # one standard deviation of each of ``health`` [1]; None: not known


def _sd(v) -> dict | None:
    """A standard deviation (ESTIMATED order, an array) by name; None stays None (not known)."""
    return None if v is None else {n: float(x) for n, x in zip(ESTIMATED, v)}


def _clipped(d) -> dict[str, float]:
    """A health estimate (ESTIMATED order) within +-HEALTH_CLIP, by name: what is published and
    what the onboard model runs on, even where an estimator extrapolates."""
    return {n: min(max(float(v), -HEALTH_CLIP), HEALTH_CLIP) for n, v in zip(ESTIMATED, d)}


class DirectEstimation:
    """Measurements -> health -> filter: the estimator reads the frame; the onboard model runs on
    the filtered estimate. ``filter_spec``: :func:`~turboshaft.estimation.filters.make_filter`'s;
    ``frame_period`` [s]; ``check``: the test of a raw estimate (raises MeasurementError)."""

    #: the inlet's filter (:class:`turboshaft.estimation.onboard.Inlet`) and the decimals of a
    #: kelvin the onboard model's day is kept to (0.1 K is 0.14 % of HPP at fixed speeds)
    inlet_filter = INLET_FILTER
    #: the sensor validation doubts a channel (set by the adaptive loop; read by the tracking
    #: estimation only)
    in_doubt = False
    day_digits = 1

    def __init__(self, estimator, filter_spec, frame_period: float, check: Callable[[np.ndarray], None]):
        self.estimator = estimator
        self.filter = make_filter(filter_spec, frame_period)
        self.check = check
        self._estimate: Estimate | None = None

    def reset(self) -> None:
        self.estimator.reset()
        self.filter.reset()
        self._estimate = None

    def state(self) -> tuple:
        return self.estimator.state(), self.filter.state()

    def restore(self, state: tuple) -> None:
        self.estimator.restore(state[0])
        self.filter.restore(state[1])

    def before(self, x: np.ndarray) -> Health:
        t0 = time.perf_counter()
        y = self.estimator.estimate(x)
        dt = time.perf_counter() - t0
        self.check(y)
        raw = {n: float(v) for n, v in zip(ESTIMATED, y)}
        d = _clipped(self.filter(y))
        # the filter's standard error where it averages; else the estimator's own (the EKF's P)
        sd = self.filter.sd()
        self._estimate = Estimate(d, raw, dt, _sd(sd if sd is not None else self.estimator.sd()))
        return Health(**d)

    def day(self, read: float, reading: float | None = None, read_sd: float = 0.0) -> float:
        return read

    def correct(self, x: np.ndarray, state, health: Health, day: float) -> None:
        """Nothing: a direct estimator does not read the onboard model."""

    def after(self, x: np.ndarray) -> Estimate:
        return self._estimate

    def unsolved(self) -> Estimate:
        return self._estimate


class TrackingEstimation:
    """The onboard model's residuals -> correction -> quasi-steady guard -> filter
    (:mod:`turboshaft.estimation.tracking`). The onboard model runs on the health this holds (the
    last learned estimate); a gain that tracks the day also sets the day it runs on; through a
    manoeuvre (:class:`~turboshaft.estimation.quasi_steady.QuasiSteady`) the health is held."""

    inlet_filter = TRACKING_INLET_FILTER
    #: the sensor validation suspects or has isolated a channel this frame (the adaptive loop sets
    #: it): a gap that moves then is the sensor's to explain, and rule 6 does not act (the fault
    #: suite's T3 noise x5, seed 1: found by the validation 0.3 s after it began, the day found
    #: moving 0.65 s after that and taken for the engine's; 13 frames were learned from the noisy
    #: T3 before the day was found moving again)
    in_doubt = False
    #: a tracking estimator's health moves 0.0076 per kelvin of the model's day: 0.01 K
    day_digits = 2

    def __init__(self, estimator, filter_spec, frame_period: float, check: Callable[[np.ndarray], None]):
        self.estimator = estimator
        self.check = check
        self.tracks_day = estimator.tracks_day
        self.refers_day = estimator.refers_day
        # a gain that refers the health to the day: the filter carries, beside the health, the
        # day each frame's health was referred to
        self.filter = make_filter(filter_spec, frame_period, carry=1 if self.refers_day else 0)
        self.quasi_steady = QuasiSteady(frame_period)
        self._hold_min = max(2, int(round(HOLD_DAY_MIN / frame_period)))
        self._day_filter = make_filter(TRACKING_DAY_FILTER, frame_period)
        channels = tuple(estimator.channels)
        self._channels_of = (operator.attrgetter(*channels) if len(channels) > 1
                             else lambda state: (getattr(state, channels[0]),))
        self._learned = deque(maxlen=max(1, int(round(DAY_LOOK_BACK / frame_period))))
        self._air_or_engine = AirOrEngine(self._learned.maxlen, max(1, int(round(AIR_GAP_BEFORE / frame_period))),
                                          AIR_GAP_Z)
        self.dt = float(frame_period)
        self.reset()

    def reset(self) -> None:
        self.estimator.reset()
        self.filter.reset()
        self.quasi_steady.reset()
        self._day_filter.reset()
        self._air_or_engine.reset()
        self._gap_left_out = frozenset()      # the channels left out when the gap's frames were read
        self._learned.clear()                   # the health filter's states before each frame learned, and the day then
        self._day: float | None = None      # the onboard model's day (a gain that tracks it)
        self._moved = 0.0                   # how far the day's changes (not its refinements) took it [K]
        # after a change of the day: the share of the health filter's mean that frames from before
        # it still hold, and the refinements since that those frames must not be referred by [K]
        self._w_before, self._not_theirs = 0.0, 0.0
        self._tracked = np.zeros(len(ESTIMATED))    # the onboard model's health
        self._S = np.zeros(len(ESTIMATED))          # its sensitivity to the day [1/K] (the last frame's)
        self._read = None                           # this frame's (y, S, time)
        # through a hold: the day's change T2 alone reads [K] (0: none found), the sums of the line
        # through the hold's readings (None: no hold), the inlet's level and its sd [K] (this frame's
        # and the last learned frame's) and this frame's reading [K]
        self._air = 0.0
        self._hold_line: tuple | None = None
        self._inlet = self._inlet_before = (0.0, 0.0)
        self._reading = None

    def state(self) -> tuple:
        return (self.estimator.state(), self.filter.state(), self._day, self._tracked.copy(), self._S.copy(),
                self._moved, self._w_before, self._not_theirs, self._day_filter.state(),
                (self._air, self._hold_line, self._inlet, self._inlet_before),
                (self._air_or_engine.state(), self._gap_left_out))

    def restore(self, state: tuple) -> None:
        self.estimator.restore(state[0])
        self.filter.restore(state[1])
        self._day, self._tracked, self._S, self._moved = state[2], state[3].copy(), state[4].copy(), state[5]
        self._w_before, self._not_theirs = state[6], state[7]
        self._day_filter.restore(state[8])      # the day goes back with what was referred to it
        self._air, self._hold_line, self._inlet, self._inlet_before = state[9]
        self._air_or_engine.restore(state[10][0])
        self._gap_left_out = state[10][1]

    def before(self, x: np.ndarray) -> Health:
        return Health(**dict(zip(ESTIMATED, self._tracked)))

    def day(self, read: float, reading: float | None = None, read_sd: float = 0.0) -> float:
        """The day the gain tracks, started from the first frame's reading (else the reading
        ``read`` [K], the inlet's). Through a manoeuvre, the change of the day that this frame's
        own T2 ``reading`` [K] and those before it in the hold read (:data:`HOLD_DAY_Z`) is added;
        ``read_sd`` [K]: the inlet's standard deviation."""
        if not self.tracks_day:
            return read
        if self._day is None:
            self._day = read
        self._inlet, self._reading = (float(read), float(read_sd)), reading
        return self._day + self._air

    def correct(self, x: np.ndarray, state, health: Health, day: float) -> None:
        """One weighted least-squares step from the model's health (and ``day`` [K], the day
        it was solved on) on the residuals of ``state``; checked."""
        t0 = time.perf_counter()
        D_model = np.array((*ESTIMATED_OF(health), day) if self.tracks_day else ESTIMATED_OF(health), dtype=float)
        model_values = np.array(self._channels_of(state), dtype=float)
        y, S = self.estimator.correct_all(x, model_values, D_model)
        dt = time.perf_counter() - t0
        self.check(y[:3])
        self._read = (y, S, dt)

    def after(self, x: np.ndarray) -> Estimate:
        """The estimate filtered and kept as the next frame's health, in quasi-steady operation
        only; through a manoeuvre the health is held (or put back by the guard). A gain that
        refers the health to the day: the frame's health is taken on the best day known now,
        D + S (day_best - day_frame), and the filter carries day_best beside it."""
        y, S, dt = self._read
        steady = self.quasi_steady.guard(self.filter, x[_NG], x[_NP])
        # a sensor an estimator reads left out: no drift line (one only the validation reads, Wf or the
        # torque missing from a recording, changes no estimate, and holds nothing)
        self.filter.hold_trend(bool(self.estimator.left_out - VALIDATION_ONLY))
        if not steady:
            self._learned.clear()       # the guard put the filter back itself
            if self.tracks_day:
                self._air_in_hold(x)
        elif self.tracks_day:
            self._hold_line = None
            self._inlet_before = self._inlet
            if self._air:
                self._shift_day()
            df = self._day_filter
            day_before, moved_before = self._day, self._moved
            kept = df.state()
            reading = self._reading
            if self.estimator.left_out != self._gap_left_out:
                # another set of channels read: another gain's day, a gap not to be compared with
                # the one before (T3 left out: the gain's day is then T2's alone)
                self._gap_left_out = frozenset(self.estimator.left_out)
                self._air_or_engine.reset()
            self._air_or_engine.push(float(y[3]) - reading if reading is not None else math.nan)
            self._day = float(df(y[3:4])[0])
            if getattr(df, "started", False) and not self.in_doubt and self._air_or_engine.engine(df.onset):
                # the day found moving where T2 saw it stand: the engine changed, and the gain read
                # part of it as the day (rule 6): the day filter as before this frame, its sums
                # forgotten, and the health learns on
                df.restore(kept)
                df.rearm()
                self._day = day_before
            self._moved += getattr(df, "moved", 0.0)
            # a refinement of the day since it changed concerns the frames learned since, not before
            refined = (self._day - self._moved) - (day_before - moved_before)
            self._not_theirs += self._w_before * refined
            if getattr(df, "started", False):
                # the day was found moving: what was learned since its change began is taken back,
                # and what the day's estimate did since then was the change, not a refinement
                # (the steady mean followed the first of it: counted as refinements, they re-referred
                # the frames from before by what was the air's change: 0.2-0.3 K, 4-10 % of E1, at
                # inversion_descent's layers)
                back = min(max(1, df.onset), len(self._learned))
                if back:
                    state, day_then = self._learned[-back]
                    self.filter.restore(state)
                    self._moved = self._day - day_then
                self._learned.clear()
                self._day_changed()
            # a day that moves is the air's manoeuvre: the health is held, the model follows the day
            steady = not getattr(df, "moving", False)
        if steady:
            if self.tracks_day:                 # what a day found moving takes back
                self._learned.append((self.filter.state(), self._day - self._moved))
            alarms, reverts = getattr(self.filter, "alarms", 0), getattr(self.filter, "reverts", 0)
            tracked_before = self._tracked
            if self.refers_day:
                self._S = S
                self.filter(np.append(y[:3] + S * (self._day - y[3]), self._day - self._moved))
                self._dilute(alarms)
                self._tracked = self._referred()
            else:
                self._tracked = self.filter(y[:3])
            restarted = getattr(self.filter, "alarms", 0) != alarms and getattr(self.filter, "reverts", 0) == reverts
            if self.tracks_day and restarted and self._faster_than_air(self._tracked - tracked_before):
                # the engine changed (a restart not undone, faster than the air): the gain's day was
                # read against the old health since the change began — that is no move of the air
                # (table2_1, seed 13: the step at 5 s found the day moving 0.5 s after its restart,
                # which took the restart back and held the old health to 14 s; 98 % E1 to the end
                # with the onboard heat sink). Not after a slow restart: a day that moves makes the
                # health drift and restart, and the day's detection must not lose its sums for it
                # (rearmed at every restart, inversion_descent's E1 over 15 seeds 1.34 -> 1.56 %)
                getattr(self._day_filter, "rearm", lambda: None)()
        elif self.filter.y is not None:
            # held: time passes for the filter (a drift it follows goes on), nothing is learned
            self.filter.skip()
            self._tracked = self._referred() if self.refers_day else np.array(self.filter.y, float)
        self._tracked = np.minimum(np.maximum(self._tracked, -HEALTH_CLIP), HEALTH_CLIP)     # np.clip, without its wrapper
        return Estimate(dict(zip(ESTIMATED, map(float, self._tracked))), dict(zip(ESTIMATED, map(float, y[:3]))), dt,
                        self._sd(None if steady else y[:3] - self._tracked))

    def _faster_than_air(self, jump: np.ndarray) -> bool:
        """Whether a restart's ``jump`` of the health [1] is faster than the air: the change of the
        day that would explain it (its projection on the sensitivity S, health per kelvin) over the
        frames since the change began, above :data:`AIR_RATE` [K/s]. False for a gain that gives no
        S (a file without the day's sensitivity): nothing to tell the two apart by, and a rearm at
        every restart cost the day's detection (the comment in :meth:`after`)."""
        S = self._S
        ss = float(S @ S)
        if ss <= 0.0:
            return False
        age = max(1, int(getattr(self.filter, "n", 1))) * self.dt
        return abs(float(jump @ S)) / ss / age > AIR_RATE

    def _air_in_hold(self, x: np.ndarray) -> None:
        """A held frame: its own T2 reading onto the line through the hold's, and the change of the
        day the line's level reads against the inlet's before the hold (:data:`HOLD_DAY_Z`)."""
        z = self._reading
        if z is None or not math.isfinite(z):
            return
        n, st, stt, sz, stz = self._hold_line or (0, 0.0, 0.0, 0.0, 0.0)
        t = float(n)                                    # this frame's place in the hold
        n, st, stt, sz, stz = n + 1, st + t, stt + t * t, sz + z, stz + t * z
        self._hold_line = (n, st, stt, sz, stz)
        if n < self._hold_min:
            return
        det = n * stt - st * st
        a, b = (stt * sz - st * stz) / det, (n * stz - st * sz) / det
        sd = noise_sd("T2", float(x[_T2]))
        var = sd * sd * (stt - 2.0 * t * st + t * t * n) / det      # of the line's level a + b t
        level, level_sd = self._inlet_before
        change = a + b * t - level
        if self._air or abs(change) > HOLD_DAY_Z * math.sqrt(var + level_sd * level_sd):
            self._air = change

    def _shift_day(self) -> None:
        """The hold is over and T2 read the day changed through it: the day moves by that much,
        a change (the frames learned before it were referred to the day then), and the gain's
        day filter with it."""
        air, self._air = self._air, 0.0
        self._day += air
        self._moved += air
        self._day_filter.shift(air)
        self._day_changed()

    def _day_changed(self) -> None:
        """After a change of the day (found moving, or read through a hold): every frame the
        health filter holds is from before it, and a line across it is no drift."""
        self._w_before, self._not_theirs = 1.0, 0.0
        self.filter.forget_trend()

    def unsolved(self) -> Estimate:
        """No model, no residual: the health held, nothing learned."""
        d = dict(zip(ESTIMATED, self._tracked))
        return Estimate(d, dict(d), 0.0, self._sd())

    def _sd(self, unheard: np.ndarray | None = None) -> dict | None:
        """The health's standard deviation: the filter's standard error of its mean and, for a
        gain that refers the health to the day, the day's own (its filter's) through the
        sensitivity S: every frame's health is referred to the same best day, so its error is
        common to them all and does not average out (without it, D_com's sd was 0.36 of its
        spread over ten seeds at the paper's first point). ``unheard``: through a manoeuvre, where
        the health is held, how far this frame's correction would move it — added, so a held
        estimate the residuals disagree with is not published as a confident one."""
        sd = self.filter.sd()
        if sd is None:
            return None
        sd = np.asarray(sd[:3], float)
        if unheard is not None:
            sd = np.hypot(sd, unheard)
        if self.refers_day:
            sd_day = self._day_filter.sd()
            if sd_day is not None:
                sd = np.hypot(sd, self._S * float(sd_day[0]))
        return _sd(sd)

    def _referred(self) -> np.ndarray:
        """The filter's mean D_mean, averaged over frames whose day was day_carried, referred to
        today's best day: D_mean + S (day_best - day_carried)."""
        f = self.filter
        carried = getattr(f, "carried", None)
        day_then = np.asarray(f.y[3:4] if carried is None else carried[:, 0], float)
        return np.asarray(f.y[:3], float) + self._S * (self._day - self._moved - self._not_theirs - day_then)

    def _dilute(self, alarms_before: int) -> None:
        """A frame learned after the day changed: the frames from before it hold less of the
        filter's mean (the mean's weight of the new frame, 1/n), and so less of the refinements
        kept from them; a restart of the filter leaves none of them."""
        f = self.filter
        if not self._w_before:
            return
        if getattr(f, "alarms", 0) != alarms_before:
            self._w_before, self._not_theirs = 0.0, 0.0
            return
        keep = 1.0 - 1.0 / max(1, getattr(f, "n", 1))
        self._w_before *= keep
        self._not_theirs *= keep
