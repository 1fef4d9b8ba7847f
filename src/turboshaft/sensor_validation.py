"""Sensor validation: a stage of the adaptive loop that finds a failing sensor, says which, and
keeps it from teaching the estimator (issue 35). Shared by every estimator.

Each frame, before anything reads it (:meth:`SensorValidation.accommodate`), and after the
onboard model is solved (:meth:`SensorValidation.observe`):

- **each channel against itself** (no model): no reading (``dropout``, NaN); a reading that
  repeats exactly (``stuck``, :data:`STUCK_FRAMES` frames: a live sensor always has noise);
  a scatter of its second differences far above its noise (``noise``, :data:`NOISE_RATIO`);
  single frames far off the line through the frames before (``spikes``, :data:`SPIKE_Z`).
- **a channel's two sensors against each other** (Ng and its second pickup Ng2: a bias of Ng lies in
  the health's span, and only its twin finds it; which of the two moved, the gas path says:
  :mod:`turboshaft.sensor_pairs`); an Ng found faulty reads Ng2 in its place (:attr:`standing_in`).
- **the gas path, the torque and the metered fuel against the onboard model** (``bias``, ``drift``): the
  parity residual of the residuals r = ln(measured) - ln(model) of :data:`VCH`
  (:class:`turboshaft.estimation.parity.ParitySpace`), what no health and no day explains, in
  quasi-steady frames only (the fuel's only where it is steady: :data:`FUEL_WINDOW`). Clean
  flights leave it white with unit variance (measured before Wf on fig7, heavy, climb_hover,
  accel_decel: sd 1.00-1.09, the 40-frame window's chi-square 2.1 median, 18 at most); a window
  of :data:`WINDOW` frames (or the long one, :data:`LONG_WINDOW`) above :data:`DETECT` raises it.
  Which sensor: the parity space alone cannot always say (p44, T44 and T45 share a direction at
  every operating point; without Wf p3, T3 and T2 did too: :mod:`turboshaft.studies.detectability`),
  but one fault at a time can — against the health held from before the change (the residuals referred to it
  through J), a sensor's bias shows in its own residual only, a deterioration along J. Each
  sensor's hypothesis is scored by what of the change it leaves unexplained (a generalized
  likelihood ratio); one that explains it, with every other far behind (:data:`ISOLATE_MARGIN`),
  is isolated.

What is found is **accommodated**: a channel without a reading, stuck or noisy is left out (it
reads the onboard model's value of the last frame, and :attr:`SensorValidation.left_out` names it
so that no estimator nor the fuel match reads it); a biased or drifting one is left out too, its
bias followed from its reading against the model (taking it off instead was measured worse: the
comment beside the stage's constants); a spike is
replaced by the line. What the estimator learned between the fault's onset and its isolation is
undone: :attr:`SensorValidation.rewind` names the frame the adaptive loop takes its learning stages
back to. A fault detected but not
isolated is **suspected**: the estimates are then held (:attr:`SensorValidation.hold`), and said
so — a frozen estimate is better than a wrong one. Every channel's status
(:class:`SensorStatus`: OK, WARN suspected, ERROR isolated, with the kind, the estimated bias
and since when) goes out with each result.

What the channels allow, what was tried and what each kind of fault measured:
``docs/design/sensor-validation.md``.

Why one file of some 850 lines: the self-tests, the model-based test and the accommodation share
each channel's status and the frame's history; apart, each would reach into the others' state.
"""

from __future__ import annotations

import math
import operator
from collections import deque
from dataclasses import dataclass, replace

import numpy as np
from scipy.special import chdtri

from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.health import Health
from turboshaft.errors import TurboshaftError
from turboshaft.estimation.parity import CH, SPEEDS, ParitySpace, ln_gas, residual_covariance, sensitivities
from turboshaft.estimation.quasi_steady import QuasiSteady, TrailingSlope
from turboshaft.jit import kernel
from turboshaft.sensor_pairs import PAIR_CALM, PAIR_DETECT, SensorPair, which_moved
from turboshaft.signals import (
    BY_NAME,
    CHANNELS,
    DEFAULT_NOISE,
    ESTIMATED,
    ESTIMATED_OF,
    HEALTH_CLIP,
    SECOND,
    UNITS,
    VALIDATION_ONLY,
    noise_levels,
    noise_sd,
    noise_sds,
)

OK, WARN, ERROR = 0, 1, 2
LEVELS = ("OK", "WARN", "ERROR")
#: frames a reading must repeat exactly to be stuck
STUCK_FRAMES = 10
#: a channel's second-difference scatter over :data:`NOISE_FRAMES` frames this many times its
#: noise's (robust: the median of their sizes) is a noisy sensor
NOISE_RATIO = 2.5
NOISE_FRAMES = 100
#: a reading this many of its standard deviations off the line through the last
#: :data:`SPIKE_BASE` readings is a spike; three in :data:`NOISE_FRAMES` frames make the channel spiky
SPIKE_Z = 7.0
SPIKE_BASE = 6
#: at most this many readings in a row of a spiky channel are replaced by its line: a spike is a lone
#: outlier, and the line through replaced readings is an extrapolation of itself (a 5x noisier T3 taken
#: for spikes: its line ran 57 K off in 8 frames, and every frame after was refused as impossible)
SPIKE_RUN = 3
#: a frame's parity residual counts at most this [sigma] in the windows: a 5-sigma T45 bias is 3.7 a
#: frame, five frames of T44 40 % high are 180 each — a burst of five the change detector undoes
#: (issue 33) stays below DETECT, eight or more are held
Z_CLIP = 5.0
#: a change is isolated only once it has lasted PERSIST frames and the last half of them still show it
PERSIST = 20
#: the channels the model-based test compares with the onboard model: the residual channels, the
#: torque and the metered fuel flow (eight residuals, four unknowns: a parity space of PARITY_DIM
#: dimensions; without Wf and the torque two, in which the channels of p44-T44-T45 and of p3-T3-T2
#: share a direction each; the torque parts p44 from T44 and T45)
VCH = (*CH, "torque", "Wf")
PARITY_DIM = len(VCH) - len(ESTIMATED) - 1
#: the parity test: window lengths [frames], the chi-square (PARITY_DIM degrees of freedom) it raises
#: at: the value a clean window passes once in 5e8 (40 with two degrees of freedom, as before Wf)
WINDOW, LONG_WINDOW = 40, 400
# (scipy.special's inverse survival function, not scipy.stats': its import alone put 16,000 objects
# more in the slave's heap, and Python's full collection of them stopped one frame for 0.1 s)
DETECT = float(chdtri(PARITY_DIM, math.exp(-20.0)))
#: the fuel is steady, and its residual read, where the slope of the last FUEL_WINDOW [s] of Ng stays
#: below FUEL_RATE [%/s] (its noise: 0.005 %/s) and that of the last GAS_WINDOW [s] of the measured
#: power-turbine temperatures (the mean of T44 and T45) below GAS_RATE [K/s] (its noise: 0.1 K/s);
#: elsewhere the Wf residual is the one the gas path predicts, and the test is the gas path's alone.
#: Fuel runs ahead of the gas path in a transient: after the fault suite's deterioration step the
#: spool accelerated at 0.25 %/s for 2.5 s, well within quasi-steady (0.8 %/s), and the metered fuel
#: stood 0.6-0.8 % above the onboard model's at the same gas path (its noise 0.5 %): a false alarm
#: 1.75 s after it (level, seed 0: chi-square 69 in 2 s).
#: And the host's metal soaks heat while its gas warms (TM-100991's heat sink, Eqs. 48-53; the
#: onboard model of mrr has none): a day warming by 0.25 K/s warmed T41 by 0.6 K/s and held the
#: fuel 0.15-0.3 % high for the minute (warming_cruise: p3 suspected in 5 of 5 seeds). The measured
#: temperatures, not the model's: the model's T41 moves with the health a sensor fault teaches it,
#: and gated the fuel out where it was needed (p3 5-sigma biases isolated in 5-10 s instead of 2)
FUEL_WINDOW, FUEL_RATE = 2.0, 0.05
GAS_WINDOW, GAS_RATE = 3.0, 0.3
#: isolation: the winner leaves at most ISOLATE_FIT of the change unexplained (chi-square), every
#: other hypothesis at least ISOLATE_MARGIN more. A change seen over many frames (a pressure's bias,
#: found after seconds) carries the linear model's own misfit, which grows with the frames: there the
#: winner may leave up to FIT_SHARE of the change unexplained if the next leaves MARGIN_RATIO times
#: what it leaves (a 10-sigma p44 bias: 4-9 % left, the next 10 times more; it waited 20 s for 30)
ISOLATE_FIT = 30.0
ISOLATE_MARGIN = 25.0
FIT_SHARE = 0.15
MARGIN_RATIO = 4.0
#: the whitened residuals' size [sigma] beyond which the onboard model's health is too far off for
#: the linear parity test (mrr: 2.5 median, 4 at the 95th percentile; mrr-level off its training
#: line 54-108): the residuals are then taken against the model at the least-squares health
LINEAR = 10.0
#: the largest bias a hypothesis may need, in standard deviations of the channel's noise
BIAS_MAX = 60.0
#: an isolated bias followed back to within this many standard deviations, having been twice as large,
#: is gone: the channel is OK again (the fault cleared, the sensor replaced; a drift isolated young is not)
CLEARED = 1.5
#: the frames before a change that judge it are those whose health was within this of the health
#: held then [1] (a deterioration step 13 s before a T44 bias kept it from isolation for 8 s)
PRE_HEALTH = 2e-3
# An isolated bias is accommodated by leaving its channel out (it reads the onboard model's value,
# the others give the health) and taking the estimator back to the frame the fault began
# (:attr:`SensorValidation.rewind`), not by taking the bias off: the parity space estimates a bias
# too loosely for the health (a 10-sigma p3 bias taken off: E1 after 3-10 %; left out without going
# back, 68-82 %: the onboard model's fuel match kept what it had learned; T3's biases and drift in
# the fault suite, 3 flights x 3 seeds: taken off 2.4-4.8 %, worst 16.6; left out 0.29-0.40 %, worst
# 0.75, as a dropout's).
#: frames between refreshes of the parity space (or sooner, when Ng moved by REFRESH_NG [%])
REFRESH, REFRESH_NG = 100, 2.0
#: the channels the model-based test names: those it compares. Not the speeds: a 5-sigma bias
#: of Ng leaves 0.02-0.08 sigma a frame in the parity space (Wf or not), of Np nothing
#: (studies.detectability), so a change that looks like one is the engine out of balance, not the sensor
JUDGED = VCH
_IDX = {c: i for i, c in enumerate(CHANNELS)}
_NG, _NP, _T44, _T45 = _IDX["Ng"], _IDX["Np"], _IDX["T44"], _IDX["T45"]
_VCH_OF = operator.attrgetter(*VCH)              # an engine state's values of the validated channels, at once
_CH_IDX = np.array([_IDX[c] for c in VCH])
_WF = VCH.index("Wf")
#: the channels read by two sensors (:data:`~turboshaft.signals.SECOND`), (first, second, their
#: indices), and every channel of a pair: those the pair's test follows, not the gas path's
_PAIRS = tuple((a, b, _IDX[a], _IDX[b]) for a, b in SECOND.items())
_PAIRED = frozenset((*SECOND, *SECOND.values()))
#: the history kept: two long windows (frames); a fault's onset is never further back
HISTORY = _ZRING = 2 * LONG_WINDOW
#: the least-squares line through SPIKE_BASE readings, evaluated one frame on (weights), and the
#: standard deviation of its miss of a white-noise reading, in the noise's sigma
_K = np.arange(SPIKE_BASE) - (SPIKE_BASE - 1) / 2
_LINE = 1.0 / SPIKE_BASE + _K * ((SPIKE_BASE + 1) / 2) / float(_K @ _K)
_LINE_SD = math.sqrt(1.0 + float(_LINE @ _LINE))
#: where the last SPIKE_BASE readings sit in the ring, by the count of readings modulo its length
_LINE_AT = (np.arange(NOISE_FRAMES)[:, None] - SPIKE_BASE + np.arange(SPIKE_BASE)[None, :]) % NOISE_FRAMES


def _ramp_onset(a: np.ndarray) -> tuple[int, float]:
    """Where a ramp in the series ``a`` (one value a frame, unit noise) most likely began, and its
    log-likelihood ratio against no change (times two): the k that maximizes (sum of (j - k) a(j))^2 /
    sum of (j - k)^2 over j >= k, a(j) = s (j - k) from k on, 0 before (a drift's change point). A
    CUSUM finds a drift late, where its sum turns: the fault suite's p44 drift (hot and heavy, seed
    1) began at 40 s, its CUSUM onset was 50.7 s, and the estimate had learned 0.002 of D_gas from
    it by then (E1 after the isolation 12 %); the ramp's onset, 36.7 s, where the history began."""
    n = len(a)
    if n < 3:
        return 0, 0.0
    j = np.arange(n, dtype=float)
    sa = np.cumsum(a[::-1])[::-1]                       # sum of a(j) for j >= k
    sja = np.cumsum((j * a)[::-1])[::-1]                # sum of j a(j) for j >= k
    m = n - j - 1                                       # the last frame's distance from k
    ss = m * (m + 1) * (2 * m + 1) / 6.0                # sum of (j - k)^2 for j >= k
    num = sja - j * sa
    llr = np.where(ss > 0, num**2 / np.where(ss > 0, ss, 1.0), 0.0) * (num > 0)
    k = int(np.argmax(llr))
    return k, float(llr[k])


def _at_health(pre: list, D_ref: np.ndarray) -> list:
    """The frames before a change at the health ``D_ref`` held then, within PRE_HEALTH (an earlier
    deterioration, still being learned, is another engine: referred through J it would read as a
    change of its own); the last WINDOW of them if none is."""
    return [f for f in pre if float(np.max(np.abs(f[2][:3] - D_ref[:3]))) <= PRE_HEALTH] or pre[-WINDOW:]


def _decisive(fit: float, margin: float, total: float) -> bool:
    """Whether an answer leaving ``fit`` of a change unexplained (chi-square), the next ``margin``
    more, of ``total`` in all, is taken: ISOLATE_FIT and ISOLATE_MARGIN, or for a change seen over
    many frames FIT_SHARE of it with MARGIN_RATIO times the fit to the next (the constants' comment)."""
    if fit < ISOLATE_FIT and margin > ISOLATE_MARGIN:
        return True
    return fit <= FIT_SHARE * total and margin > max(ISOLATE_MARGIN, MARGIN_RATIO * fit)


def _norm(v: np.ndarray) -> float:
    """np.linalg.norm of a vector, as it computes it (sqrt of v.dot(v)), without its wrapper."""
    return math.sqrt(float(v.dot(v)))


@dataclass(frozen=True)
class SensorStatus:
    """One channel's validation: ``level`` OK / WARN (suspected) / ERROR (isolated)."""

    level: int = OK
    kind: str = ""                 # bias, drift, stuck, noise, dropout, spikes ("" when OK)
    bias: float = 0.0              # the estimated bias taken off [the channel's unit]
    since: float = math.nan        # frame time [s] it was found
    message: str = ""

    def describe(self, channel: str) -> str:
        """``T45 ERROR bias +9.8 K since 25.5 s``: one line, as published."""
        amount = f" {self.bias:+.4g} {UNITS[channel]}" if self.kind in ("bias", "drift") else ""
        return f"{channel} {LEVELS[self.level]} {self.kind}{amount} since {self.since:.2f} s"


class SensorValidation:
    """The stage (see the module). ``frame_period`` [s]; ``noise``: the channels' noise levels."""

    def __init__(self, frame_period: float = 0.05, noise: dict | None = None):
        self.dt = frame_period
        self.noise = dict(noise or DEFAULT_NOISE)
        sd, relative = self._levels = noise_levels(CHANNELS, self.noise)
        self._sd_abs, self._sd_rel = np.where(relative, 0.0, sd), np.where(relative, sd, 0.0)
        self.reset()

    def reset(self) -> None:
        self.status = {c: SensorStatus() for c in CHANNELS}
        self._derive()
        self._suspected = False
        self._n = 0
        self._t = 0.0
        m = len(CHANNELS)
        self._buf = np.full((m, NOISE_FRAMES), np.nan)   # accepted readings, a ring (column n % NOISE_FRAMES)
        self._count = 0
        self._last_raw = np.full(m, np.nan)
        self._repeat = np.zeros(m, int)
        self._spikes = {c: deque(maxlen=8) for c in CHANNELS}
        self._pending: set[str] = set()
        # the readings in a row replaced by the line (SPIKE_RUN): not in state(), a refused frame counts
        # too, or a replacement the checks refuse would be offered again every frame
        self._replaced = 0
        self._line_now = np.full(len(CHANNELS), np.nan)   # this frame's line through each channel
        self._model: dict[str, float] = {}           # the onboard model's channels, last frame
        self._ps: ParitySpace | None = None
        self._ps_at = (-10**9, math.nan)
        self._ps_out: tuple[str, ...] = ()           # the compared channels left out when the space was made
        self._frames: deque = deque(maxlen=_ZRING)   # (r, z, the unknowns the model ran on, frame number)
        self.rewind: int | None = None               # the frame an isolated fault began: learn again from it
        self._quiet = False                          # a full window has passed without a change
        self._zring = np.zeros((_ZRING, PARITY_DIM))
        self._clear_history()
        self._Dv: np.ndarray | None = None           # the stage's own health, where the estimator's is far off
        self._qs = QuasiSteady(self.dt)
        self._ng_slow = TrailingSlope(FUEL_WINDOW, self.dt)
        self._gas_slow = TrailingSlope(GAS_WINDOW, self.dt)
        self._ref: np.ndarray | None = None          # the unknowns held from before a change
        self._isolated_bias: dict[str, float] = {}
        self._peak: dict[str, float] = {}            # the largest size an isolated bias had [its unit]
        self._followed: dict[str, int] = {}          # frames a left-out bias has been followed
        self._raw = np.full(m, np.nan)               # this frame's readings as they came
        self._pairs = [SensorPair(a, b, self._pair_sd(a, b), HISTORY) for a, b, *_ in _PAIRS]
        self._pair_d = np.full(len(_PAIRS), np.nan)   # this frame's first - second of each pair [unit]
        self._pair_onset: dict[str, int] = {}        # a pair's disagreement suspected: the frame it began
        self._pair_ref: np.ndarray | None = None     # the unknowns before it (what is held)

    def _pair_sd(self, a: str, b: str) -> float:
        """The noise of a pair's difference [unit] (sensors of absolute noise: a speed's)."""
        if BY_NAME[a].relative or BY_NAME[b].relative:
            raise ValueError(f"{a} and {b}: a pair of sensors is compared at absolute noise (theirs is relative)")
        return math.hypot(noise_sd(a, 1.0, self.noise), noise_sd(b, 1.0, self.noise))

    def state(self) -> tuple:
        """What a refused frame's :meth:`accommodate` touched (a refused frame never reaches
        :meth:`observe`)."""
        return (dict(self.status), self._n, self._t, self._buf.copy(), self._count, self._last_raw.copy(),
                self._repeat.copy(), {c: list(d) for c, d in self._spikes.items()}, set(self._pending))

    def restore(self, state: tuple) -> None:
        (status, self._n, self._t, buf, self._count, last_raw, repeat, spikes, pending) = state
        self.status, self._buf, self._last_raw, self._repeat = dict(status), buf.copy(), last_raw.copy(), repeat.copy()
        self._spikes = {c: deque(v, maxlen=8) for c, v in spikes.items()}
        self._pending = set(pending)
        self._derive()

    def _derive(self) -> None:
        """What the channels' statuses imply, kept beside them (a level or kind changes only in
        :meth:`_set` and :meth:`restore`; a bias becoming a drift changes none of these):
        ``_selfish`` the channels whose own test holds them (dropout, stuck), ``_biased`` the one
        whose bias is followed, :attr:`left_out` the channels that read the onboard model's value
        instead of their own."""
        st = self.status
        self._selfish = np.array([st[c].kind in ("dropout", "stuck") for c in CHANNELS])
        self._biased: str | None = next((c for c, s in st.items() if s.kind in ("bias", "drift") and s.level == ERROR
                                         and c not in _PAIRED), None)
        #: the channels found faulty whose second sensor reads in their place (:data:`SECOND`)
        self.standing_in: frozenset[str] = frozenset(a for a, b, *_ in _PAIRS
                                                     if st[a].level == ERROR and st[b].level == OK)
        # a second sensor is read by nothing but this stage: left out of nothing
        self.left_out: frozenset[str] = frozenset(c for c, s in st.items() if s.level == ERROR and (
            s.kind in ("dropout", "stuck", "noise", "bias", "drift")) and c not in self.standing_in
            and c not in SECOND.values())

    @property
    def frame(self) -> int:
        """The number of the frame last accommodated (what :attr:`rewind` names)."""
        return self._n

    @property
    def hold(self) -> bool:
        """Whether the estimates are to be held: a fault suspected but not isolated, or the flight
        condition or a speed the onboard model runs at not read (isolated there)."""
        return self._suspected or bool(self._pair_onset) or any(
            self.status[c].level == ERROR and c not in self.standing_in for c in ("H", "Vx", "Ng", "Np"))

    @property
    def reference(self) -> np.ndarray | None:
        """While a fault is suspected: the health (D_com, D_gas, D_pow) before it, what is held."""
        if self._suspected and self._ref is not None:
            return self._ref[:len(ESTIMATED)]
        if self._pair_onset and self._pair_ref is not None:
            return self._pair_ref[:len(ESTIMATED)]
        return None

    @property
    def faulty(self) -> bool:
        """Whether any channel is suspected or isolated."""
        return any(st.level for st in self.status.values())

    # -- before the estimator --------------------------------------------------------------
    def accommodate(self, x: np.ndarray, t: float | None = None) -> np.ndarray:
        """The frame with what is found taken care of: the self-tests run on the raw readings,
        then every channel in ERROR is left out or despiked."""
        self._n += 1
        self._t = self._n * self.dt if t is None else t
        x = np.array(x, float)
        self._raw = x
        spike = self._self_tests(x)
        if not self.faulty and not spike.any():
            self._keep(x)
            return x
        out = x.copy()
        for c, st in self.status.items():
            i = _IDX[c]
            if c in self.standing_in:         # its second sensor reads in its place
                out[i] = x[_IDX[SECOND[c]]]
            elif st.level == ERROR and st.kind in ("dropout", "stuck", "noise"):
                out[i] = self._model.get(c, self._last_good(i))   # NaN before any: the adaptive loop fills it
            elif st.level == ERROR and st.kind in ("bias", "drift"):
                out[i] = self._model.get(c, x[i] - st.bias)
        out[spike] = self._line_now[spike]
        self._keep(out)
        return out

    def _keep(self, x: np.ndarray) -> None:
        self._buf[:, self._count % NOISE_FRAMES] = x
        self._count += 1

    def _last_good(self, i: int) -> float:
        return float(self._buf[i, (self._count - 1) % NOISE_FRAMES]) if self._count else math.nan

    def _line(self) -> np.ndarray:
        """Each channel's value this frame on the line through its last SPIKE_BASE readings."""
        return self._buf[:, _LINE_AT[self._count % NOISE_FRAMES]] @ _LINE

    def _self_tests(self, x: np.ndarray) -> np.ndarray:
        """The tests of every channel against itself; returns which readings are spikes."""
        m = len(x)
        nan, same, look = np.empty(m, bool), np.empty(m, bool), np.empty(m, bool)
        moving, looks = _channel_tests(x, self._last_raw, self._repeat, self._selfish, STUCK_FRAMES, nan, same, look)
        for i in np.flatnonzero(look) if looks else ():
            c = CHANNELS[i]
            st = self.status[c]
            if nan[i]:
                if st.kind != "dropout":
                    self._set(c, ERROR, "dropout", message=f"{c}: no reading")
            elif st.kind == "dropout" or (st.kind == "stuck" and not same[i]):
                self._set(c, OK)
            elif self._repeat[i] + 1 >= STUCK_FRAMES and moving >= 3 and st.kind != "stuck":
                self._set(c, ERROR, "stuck", message=f"{c}: the reading {x[i]:.6g} repeats exactly "
                          f"({STUCK_FRAMES} frames) while the others move")
        spike = np.zeros(m, bool)
        if self._count < SPIKE_BASE:
            return spike
        self._line_now = self._line()          # once a frame: the spike test and its replacement
        sd, off = np.empty(m), np.empty(m, bool)
        n_off = _spike_offsets(x, nan, self._line_now, self._sd_abs, self._sd_rel, SPIKE_Z * _LINE_SD, sd, off)
        # last frame's lone outlier, back on the line now: a spike (still off: the reading moved)
        for c in self._pending:
            if not off[_IDX[c]]:
                self._confirm_spike(c)
        self._pending = set()
        replaced = 0
        if n_off == 1:          # one channel alone off its line (a real change moves several)
            c = CHANNELS[int(np.argmax(off))]
            self._pending = {c}
            # a channel found spiky: its outliers replaced at once, a run of them up to SPIKE_RUN (then
            # the reading is taken, and the line goes through readings again)
            if self.status[c].kind == "spikes" and self._replaced < SPIKE_RUN:
                spike = off
                replaced = self._replaced + 1
        self._replaced = replaced
        if self._count >= NOISE_FRAMES and self._n % 20 == 0:
            # robust: the median of |second differences| (0.6745 sqrt(6) sigma for white noise), so that a
            # real step or a manoeuvre's few large ones do not count
            ratios = self._scatters(NOISE_FRAMES)
            for i in np.flatnonzero(sd > 0):
                c, ratio = CHANNELS[i], ratios[i]
                if ratio > NOISE_RATIO and self.status[c].level == OK:
                    self._set(c, ERROR, "noise", message=f"{c}: scatter {ratio:.1f} x its noise")
                    self._noisy_since(c, self._n - NOISE_FRAMES)    # within the window the test read
        return spike

    def _confirm_spike(self, c: str) -> None:
        self._spikes[c].append(self._n - 1)
        recent = [n for n in self._spikes[c] if self._n - n < NOISE_FRAMES]
        i = _IDX[c]
        if len(recent) >= 3 and self.status[c].level == OK and self._count >= WINDOW:
            # the scatter since the outliers began (a noisier sensor is noisy in every frame since;
            # over a fixed window, clean frames from before it hid a 5x noise, named spikes)
            ratio = self._scatters(max(WINDOW // 2, min(WINDOW, self._n - min(recent) + 2)))[i]
            if ratio > NOISE_RATIO:        # outliers everywhere: a noisier sensor, not spikes
                self._set(c, ERROR, "noise", message=f"{c}: scatter {ratio:.1f} x its noise")
                self._noisy_since(c, min(recent))                   # its first outlier
                return
        if len(recent) >= 3 and self.status[c].level == OK:
            self._set(c, ERROR, "spikes", message=f"{c}: {len(recent)} readings over {SPIKE_Z:g} sigma off "
                      f"the line in {NOISE_FRAMES * self.dt:g} s (each replaced by the line)")

    def _noisy_since(self, c: str, n0: int) -> None:
        """Channel ``c`` found noisy: what the estimator learned from frame ``n0`` on (where the noise
        can have begun) read the noisy readings, and is learned again from the others
        (:meth:`_learned_from`). Without it, the p44 noise x5 fault's first second, before the test
        fired, left 6.5 % E1 to the end of the flight (the fault suite, seed 0, every flight)."""
        self._learned_from(c, max(int(n0), self._n - HISTORY + 1, 1))

    def _learned_from(self, c: str, n0: int) -> None:
        """A fault of ``c`` found to have begun at frame ``n0``: the adaptive loop's learning stages
        go back to it (:attr:`rewind`) — unless no estimator reads ``c`` (:data:`VALIDATION_ONLY`:
        nothing was learned from it, and a rewind would only forget good frames; a torque found
        noisy 5 s into descent_cruise's descent rewound the loop by those 5 s, seed 10)."""
        if c not in VALIDATION_ONLY:
            self.rewind = n0 if self.rewind is None else min(self.rewind, n0)

    def _scatters(self, n: int) -> np.ndarray:
        """Each channel's scatter over its last ``n`` accepted readings in its noise's sigma (0
        where it has none): robust (the median size of their second differences, 0.6745 sqrt(6)
        sigma for white noise), so that a real step or a manoeuvre's few large ones do not count.
        Each second difference is taken in the sigma of its own middle reading: a channel whose
        noise is a share of its reading (the pressures, the fuel, the torque) and whose reading fell
        within the window was read, in the newest reading's sigma, as noisier than it is (the
        torque falling 60 % in a descent's first 2 s: 2.8 x its noise, a false alarm at seed 10)."""
        a = self._ordered()[:, -n:]
        sd = noise_sds(CHANNELS, a[:, 1:-1].T, self._levels).T
        has = sd[:, -1] > 0
        out = np.zeros(len(CHANNELS))
        d2 = np.abs(np.diff(a[has], 2, axis=1)) / sd[has]
        out[has] = np.median(d2, axis=1) / (0.6745 * math.sqrt(6.0))
        return out

    def _ordered(self) -> np.ndarray:
        k = self._count % NOISE_FRAMES
        return np.concatenate([self._buf[:, k:], self._buf[:, :k]], axis=1)

    # -- after the onboard model -----------------------------------------------------------
    def observe(self, x: np.ndarray, state, engine, cond, health, day: float, T_metal: float = 0.0) -> None:
        """The model-based test on frame ``x`` (accommodated) against the onboard ``state``,
        solved by ``engine`` at ``cond`` with ``health`` (and ``day`` [K], the heat sink's metal at
        ``T_metal`` [K], 0: none)."""
        values = _VCH_OF(state)
        self._model = dict(zip(VCH, map(float, values)))
        self._model.update(Ng=float(x[_NG]), Np=float(x[_NP]))
        for a, b, ia, _ in _PAIRS:          # a second sensor's model: the first's reading
            self._model[b] = float(x[ia])
        if _PAIRS:
            self._pair_tests()
        steady = self._qs(x[_NG], x[_NP])
        # NaN (a window not yet full): not steady
        fuel_steady = (abs(self._ng_slow(x[_NG])) < FUEL_RATE
                       and abs(self._gas_slow(0.5 * (x[_T44] + x[_T45]))) < GAS_RATE)
        out = tuple(c for c in VCH if c in self.left_out)
        if out != self._ps_out:
            # a channel left out reads the model's own value: its residual says nothing, and a
            # deterioration, which moves it in the engine, would look like a sensor fault there (a
            # T45 dead from the first frame: the 2 s step held the estimate for the whole flight).
            # The space is made again without it, and what was summed in the old one is let go
            self._ps = None
            self._clear_history()
        if self._ps is None or self._n - self._ps_at[0] >= REFRESH or abs(x[_NG] - self._ps_at[1]) > REFRESH_NG:
            try:
                s = sensitivities(engine, cond, x[_NG], x[_NP], health, channels=VCH)
            except TurboshaftError:
                return
            cov = residual_covariance(s.y, s.J_op, self.noise, VCH)
            # a left-out channel's residual among the unknowns: the parity space of the others
            J_ps = np.column_stack([s.J, *(np.eye(len(VCH))[VCH.index(c)] for c in out)]) if out else s.J
            self._ps = ParitySpace(J_ps, cov, s.J_op, VCH)
            self._ps_out = out
            self._J = s.J
            self._Linv = np.linalg.inv(self._ps.L)
            W = np.linalg.inv(cov)
            self._G = np.linalg.solve(s.J.T @ W @ s.J, s.J.T @ W)
            # the Wf residual the gas path's residuals predict (their least-squares unknowns through J)
            gas, wf = slice(0, _WF), _WF
            W6 = np.linalg.inv(cov[gas, gas])
            self._wf_of_gas = s.J[wf] @ np.linalg.solve(s.J[gas].T @ W6 @ s.J[gas], s.J[gas].T @ W6)
            self._ps_at = (self._n, float(x[_NG]))
        if not steady:
            return
        meas = np.log(x[_CH_IDX])
        if meas[_WF] != meas[_WF]:       # no fuel reading, nor a stand-in (an optional channel): not read
            meas[_WF], fuel_steady = math.log(state.Wf), False
        r = meas - np.log(values)            # ln_gas(state, VCH), from the values read above
        D = np.array((*ESTIMATED_OF(health), day), dtype=float)
        if _norm(self._Linv @ r) > LINEAR or self._Dv is not None:
            # the estimator's model is far off the gas path (a direct estimator off its training):
            # its second-order terms would leak into the parity space. The residuals are taken
            # against the model at a health of the stage's own, one least-squares step a frame
            if self._Dv is None:
                self._Dv = D + self._G @ r
            D = self._Dv.copy()
            D[:3] = np.minimum(np.maximum(D[:3], -HEALTH_CLIP), HEALTH_CLIP)
            try:
                fit = engine.trim_at_speed(FlightCondition(cond.altitude, cond.speed, float(D[3])), x[_NG], x[_NP],
                                           tol=1e-7, max_iter=2, accept=1e-4, T_metal=T_metal,
                                           health=Health(**dict(zip(ESTIMATED, map(float, D[:3])))))
            except TurboshaftError:
                self._Dv = None
                return
            r = meas - ln_gas(fit, VCH)
            self._Dv = D + self._G @ r
            if float(np.linalg.norm(self._Linv @ (meas - ln_gas(state, VCH)))) <= LINEAR / 2:
                self._Dv = None          # the estimator's own model explains the gas path again
        if not fuel_steady:
            r[_WF] = float(self._wf_of_gas @ r[:_WF])
        z = self._pad(self._ps.N.T @ (self._Linv @ r))
        size = _norm(z)
        if size > Z_CLIP:            # one wild frame (a burst the checks let through) weighs as Z_CLIP
            z = z * (Z_CLIP / size)
        self._push(r, z, D)
        self._decide()
        if self._pair_onset:
            self._isolate_pairs()

    def _push(self, r, z, D) -> None:
        """A quasi-steady frame into the history, and the windows' running sums."""
        k = self._zn % _ZRING
        for w in (WINDOW, LONG_WINDOW):
            if self._zn >= w:
                self._zsum[w] -= self._zring[(self._zn - w) % _ZRING]
            self._zsum[w] += z
        self._zring[k] = z
        self._zn += 1
        self._frames.append((r, z, D, self._n, self._pair_d.copy()))

    def _window(self, w: int) -> np.ndarray | None:
        """The mean parity residual of the last ``w`` quasi-steady frames (None: fewer yet)."""
        return self._zsum[w] / w if min(self._zn, len(self._frames)) >= w else None

    def _decide(self) -> None:
        stats = [(w, w * float(m @ m)) for w in (WINDOW, LONG_WINDOW) for m in [self._window(w)] if m is not None]
        fired = [(w, s) for w, s in stats if s > DETECT]
        if stats and stats[0][0] == WINDOW and stats[0][1] <= DETECT:
            self._quiet = True
        if self._biased is not None:     # follow the isolated bias
            self._follow_left_out(self._biased)
            return
        if not fired:
            if self._suspected and stats and max(s for _, s in stats) < DETECT / 4:
                self._suspected, self._ref = False, None
                for c in [c for c, st in self.status.items() if st.level == WARN]:
                    self._set(c, OK)
            return
        self._isolate(list(self._frames), fired[0][0])

    def _isolate(self, frames: list, w: int) -> None:
        """Score each sensor's hypothesis on the change since its onset against the frames before,
        the unknowns held at their values before it. Up to three onsets are tried: the start of the
        window that fired (a fast detection), and where the cumulative parity residual along the
        window's mean turns, plain and Page's (change points of a CUSUM: a slow one, whose window
        began after it); the earliest that explains the change is taken."""
        z = np.array([f[1] for f in frames])
        m = z[-w:].mean(axis=0)
        size = float(np.linalg.norm(m))
        along = z @ (m / (size + 1e-300))
        onsets = {max(1, len(frames) - w)}
        # where the CUSUM along the mean turns, and where Page's does (less half the shift a frame):
        # the first finds a drift's start; before a step the first is a random walk whose lowest point
        # can lie anywhere (a 3-sigma p44 bias: at the history's first frames, 13 s before the fault,
        # and the rewind went only to the window's start, after the estimator had learned it: E1 26 %)
        for S in (np.cumsum(along), np.cumsum(along - size / 2)):
            k = int(np.argmin(S[:-1])) + 1 if len(S) > 1 else 0
            if WINDOW // 2 <= k <= len(frames) - 5:
                onsets.add(k)
        tried = [self._scores(frames, k0) for k0 in sorted(onsets)]
        # a change isolates against a clean past only: a sensor wrong from the first frame (no quiet
        # window yet) has no before to be told from, and is suspected (its estimate held)
        winners = [t for t in tried if self._quiet and self._explains(t) and self._lasting(frames, t)]
        ranked, scores, fit, margin, D_ref, k0 = (winners or sorted(tried, key=lambda t: t[2]))[0]
        best, second = ranked[0], ranked[1]
        if winners:
            self._suspected, self._ref = False, None
            for c in [c for c, st in self.status.items() if st.level == WARN]:
                self._set(c, OK)
            self._set(best, ERROR, "bias", bias=self._to_unit(best, scores[best][1]),
                      message=f"{best}: biased (isolated; the next best, {second}, leaves {margin:.0f} more unexplained)")
            self._isolated_bias[best] = self.status[best].bias
            self._followed.pop(best, None)
            # what the estimator learned since the fault began was the fault: undone from its onset, or from
            # where a ramp would have begun if that is earlier (a drift's start, which no step test finds:
            # going back further than a step's onset undoes nothing the fault did not teach)
            self._learned_from(best, frames[min(k0, _ramp_onset(along)[0])][3])
            self._clear_history()
            return
        self._suspected = True
        if self._ref is None:
            self._ref = tried[0][4]          # the earliest onset's: what is held is from before it
        named = [x for x in ranked[:3] if x != "none"]
        for c in named:
            if self.status[c].level == OK:
                self._set(c, WARN, "bias", bias=self._to_unit(c, scores[c][1]),
                          message=f"sensor fault detected, not isolated: {', '.join(named)} explain it alike; "
                          "estimates held at their values before it")

    @staticmethod
    def _explains(trial) -> bool:
        """Whether the trial's best hypothesis explains the change, every other far behind."""
        _, scores, fit, margin, _, _ = trial
        return _decisive(fit, margin, scores["none"][0])

    def _referred(self, frames: list, D_ref: np.ndarray) -> np.ndarray:
        """The whitened residuals of ``frames`` referred to the unknowns ``D_ref`` through J, one row each."""
        return np.array([np.linalg.solve(self._ps.L, f[0] + self._J @ (f[2] - D_ref)) for f in frames])

    def _lasting(self, frames: list, trial) -> bool:
        """Whether the winner's change has lasted PERSIST frames and is there in the last half of
        them still (its parity direction, three standard deviations): a burst is not a bias."""
        ranked, scores, _, _, _, k0 = trial
        c = ranked[0]
        if c == "none" or len(frames) - k0 < PERSIST:
            return False
        v = self._pad(self._ps.direction(c))
        late = np.array([f[1] for f in frames[-PERSIST // 2:]]).mean(axis=0)
        along = float(v @ late) / float(np.linalg.norm(v))
        return along * math.copysign(1.0, scores[c][1]) > 3.0 / math.sqrt(PERSIST // 2)

    def _scores(self, frames: list, k0: int):
        """(hypotheses ranked, their (unexplained chi-square, bias), the best's fit, its margin,
        the unknowns before) of the change at frame ``k0``."""
        post, pre = frames[k0:], frames[max(0, k0 - LONG_WINDOW):k0]
        ps = self._ps
        D_ref = np.mean([f[2] for f in pre[-WINDOW:]], axis=0) if self._ref is None else self._ref
        pre = _at_health(pre, D_ref)
        d = self._referred(post, D_ref).mean(axis=0) - self._referred(pre, D_ref).mean(axis=0)
        scale = 1.0 / len(post) + 1.0 / len(pre)
        total = float(d @ d) / scale
        scores = {"none": (total, 0.0)}
        for c in JUDGED:
            if c in self._ps_out:              # left out: no hypothesis of its own to test
                continue
            a = np.linalg.solve(ps.L, ps.column(c))
            b = float(a @ d) / float(a @ a)
            # a sensor that could explain the change only with an absurd bias is no candidate (Np moves
            # T45 like a T45 bias does, by 1 K per 5 % of Np)
            if abs(self._to_unit(c, b)) > BIAS_MAX * noise_sd(c, self._model.get(c, 1.0), self.noise):
                continue
            scores[c] = (total - float(a @ d) ** 2 / float(a @ a) / scale, b)
        ranked = sorted(scores, key=lambda c: scores[c][0])
        if ranked[0] == "none":
            ranked = ranked[1:] + ["none"]
        fit = scores[ranked[0]][0]
        margin = scores[ranked[1]][0] - fit if len(ranked) > 1 else math.inf
        return ranked, scores, fit, margin, D_ref, k0

    def _follow_left_out(self, c: str) -> None:
        """An isolated bias of a channel left out, followed by its reading against the onboard model
        (run on the health the other channels give): a running mean over WINDOW frames, settled
        after two."""
        raw, model = float(self._last_raw[_IDX[c]]), self._model.get(c, math.nan)
        if not (math.isfinite(raw) and math.isfinite(model)):
            return
        self._followed[c] = n = self._followed.get(c, 0) + 1
        bias = self.status[c].bias + (raw - model - self.status[c].bias) / min(n, WINDOW)
        self._new_bias(c, bias, settled=n > 2 * WINDOW)

    # -- a channel read by two sensors (turboshaft.sensor_pairs) ----------------------------
    def _pair_tests(self) -> None:
        """Each pair's two readings of this frame against each other: a disagreement beyond
        their noise is suspected (both WARN, the estimates held at the health before its onset)
        until the gas path tells which sensor moved (:meth:`_isolate_pairs`); one isolated has
        its bias followed against the other, which reads in its place if it is the first."""
        for k, ((a, b, ia, ib), pair) in enumerate(zip(_PAIRS, self._pairs)):
            d = float(self._raw[ia] - self._raw[ib])
            self._pair_d[k] = d
            if d != d:
                continue
            sa, sb = self.status[a], self.status[b]
            if sa.level == ERROR or sb.level == ERROR:
                for c, st in ((a, sa), (b, sb)):
                    if st.level == ERROR and st.kind in ("bias", "drift"):
                        self._follow_left_out(c)
                        if self.status[c].level == OK:           # it reads right again
                            pair.reset()
                continue
            stat = pair.push(d, self._n)
            if a not in self._pair_onset and stat > PAIR_DETECT:
                n0 = pair.onset()
                self._pair_onset[a] = n0
                pre = [f[2] for f in self._frames if f[3] < n0][-WINDOW:]
                self._pair_ref = np.mean(pre, axis=0) if pre else None
                shift = pair.mean_since(n0)
                for c in (a, b):
                    self._set(c, WARN, "bias", bias=shift if c == a else -shift,
                              message=f"{a} and {b} disagree by {shift:+.3g} {UNITS[a]} since frame {n0}: one of "
                              "them is faulty (the gas path against the health before it will say which); "
                              "estimates held at their values before it")
            elif a in self._pair_onset and stat < PAIR_CALM * PAIR_DETECT:
                del self._pair_onset[a]
                for c in (a, b):
                    if self.status[c].level == WARN:
                        self._set(c, OK)

    def _isolate_pairs(self) -> None:
        """A pair's disagreement told apart once :data:`PERSIST` quasi-steady frames since its
        onset (and as many before) are in the history: the first sensor moved if the gas path's
        residuals, referred to the health held before it, moved by the model's speed sensitivity
        times the difference; the second if they did not (:func:`~turboshaft.sensor_pairs.which_moved`,
        decided as the gas path's test decides, :meth:`_explains`)."""
        frames = list(self._frames)
        for k, ((a, b, ia, ib), pair) in enumerate(zip(_PAIRS, self._pairs)):
            n0 = self._pair_onset.get(a)
            if n0 is None:
                continue
            seen = [f for f in frames if f[4][k] == f[4][k]]
            post = [f for f in seen if f[3] >= n0]
            pre = [f for f in seen if f[3] < n0][-LONG_WINDOW:]
            if len(post) < PERSIST or len(pre) < PERSIST:
                continue
            D_ref = np.mean([f[2] for f in pre[-WINDOW:]], axis=0)
            pre = _at_health(pre, D_ref)
            first, second, moved = which_moved(self._referred(post, D_ref), self._referred(pre, D_ref),
                                               np.array([f[4][k] for f in post]), np.array([f[4][k] for f in pre]),
                                               np.linalg.solve(self._ps.L, self._ps.column(a)))
            fit, other, c = (first, second, a) if first < second else (second, first, b)
            margin = other - fit
            if not _decisive(fit, margin, other):
                continue
            del self._pair_onset[a]
            pair.reset()
            partner = b if c == a else a
            self._set(partner, OK)
            # a noisier sensor parts from its twin too: its scatter since the onset says which kind
            # (the fault suite's Ng2 noise x5 was named a bias in 6 of 9 runs)
            ratio = float(self._scatters(min(NOISE_FRAMES, max(WINDOW // 2, self._n - n0 + 1)))[_IDX[c]])
            if ratio > NOISE_RATIO:
                self._set(c, ERROR, "noise", message=f"{c}: scatter {ratio:.1f} x its noise (isolated against "
                          f"{partner})")
                if c == a:
                    self._noisy_since(c, n0)
                    self._clear_history()
                    return
                continue
            self._set(c, ERROR, "bias", bias=moved if c == a else -moved,
                      message=f"{c}: biased (isolated against {partner}: the gas path "
                      + ("moved with it" if c == a else "did not move with it")
                      + f"; the other answer leaves {margin:.0f} more unexplained)")
            self._isolated_bias[c] = self.status[c].bias
            self._followed.pop(c, None)
            if c == a:          # the model ran on it since the onset: what the estimator learned then was the fault
                self._learned_from(c, n0)
                self._clear_history()
                return

    def _new_bias(self, c: str, bias: float, settled: bool) -> None:
        """The bias taken off ``c`` is now ``bias`` [its unit]: one that keeps moving once
        ``settled``, by more than three times its noise, is a drift; one back within
        :data:`CLEARED`, having been twice that, is gone — both read on the settled mean only: the
        first frames' mean is of few frames (a p3 drift isolated at 2.6 sigma read 3.2 sigma over two
        frames and 1.5 over eight, was cleared 0.4 s after its isolation, and the estimate learned
        the drift for 20 s more: climb, seed 1, E1 after 6.2 %)."""
        st = self.status[c]
        sd = noise_sd(c, self._model.get(c, 1.0), self.noise)
        peak = self._peak[c] = max(self._peak.get(c, 0.0), abs(bias) if settled else 0.0)
        if settled and abs(bias) <= CLEARED * sd and peak >= 2 * CLEARED * sd:   # it reads right again (repaired, cleared)
            self._isolated_bias.pop(c, None)
            self._peak.pop(c, None)
            self._followed.pop(c, None)
            self._set(c, OK)
            return
        if not settled or c not in self._isolated_bias:
            self._isolated_bias[c] = bias
        moved = abs(bias - self._isolated_bias[c]) > 3.0 * sd
        self.status[c] = replace(st, bias=bias, kind="drift" if moved or st.kind == "drift" else st.kind,
                                 message=f"{c}: {'drifting' if moved else 'biased'} (isolated, "
                                 f"left out), {bias:+.4g} taken off")

    @staticmethod
    def _pad(z: np.ndarray) -> np.ndarray:
        """A parity residual in PARITY_DIM components (zeros for those a left-out channel took)."""
        return z if len(z) == PARITY_DIM else np.concatenate([z, np.zeros(PARITY_DIM - len(z))])

    def _clear_history(self) -> None:
        self._frames.clear()
        self._zn = 0
        self._zsum = {w: np.zeros(PARITY_DIM) for w in (WINDOW, LONG_WINDOW)}

    def _to_unit(self, c: str, b: float) -> float:
        """A bias in the residuals' units (ln, or % for a speed) in the channel's unit."""
        if c in SPEEDS:
            return b
        m = self._model.get(c, math.nan)
        return m * (math.exp(b) - 1.0)

    def _set(self, c: str, level: int, kind: str = "", bias: float = 0.0, message: str = "") -> None:
        self.status[c] = SensorStatus(level, kind if level else "", bias, self._t if level else math.nan, message)
        self._derive()

    def report(self) -> dict[str, SensorStatus]:
        """Every channel's status now."""
        return dict(self.status)


@kernel
def _channel_tests(x, last_raw, repeat, selfish, stuck_frames, nan, same, look):
    """The per-channel part of the self-tests, compiled: which readings are missing (``nan``)
    and repeat the last raw one exactly (``same``), the repeat counts and last raw readings
    updated in place, which channels to look at (``look``: missing, stuck as long as
    ``stuck_frames``, or held by their own test, ``selfish``); returns how many moved and how
    many to look at."""
    moving = 0
    looks = 0
    for i in range(len(x)):
        nan[i] = x[i] != x[i]
        same[i] = x[i] == last_raw[i]
        repeat[i] = repeat[i] + 1 if same[i] else 0
        if not nan[i]:
            last_raw[i] = x[i]
        if not same[i] and not nan[i]:
            moving += 1
        look[i] = nan[i] or repeat[i] + 1 >= stuck_frames or selfish[i]
        if look[i]:
            looks += 1
    return moving, looks


@kernel
def _spike_offsets(x, nan, line, sd_abs, sd_rel, limit, sd, off):
    """Each reading's noise sd (``sd``: 0 where missing; absolute plus relative to the reading)
    and whether it lies more than ``limit`` sd off its channel's line (``off``), compiled; returns
    how many are off."""
    big = 1.7976931348623157e308         # numpy.nan_to_num's stand-in for an infinite reading
    n_off = 0
    for i in range(len(x)):
        v = x[i]
        if nan[i]:
            sd[i] = 0.0
        else:
            v = big if v == np.inf else (-big if v == -np.inf else v)
            sd[i] = sd_abs[i] + sd_rel[i] * abs(v)
        off[i] = sd[i] > 0 and abs(x[i] - line[i]) > limit * sd[i] and not nan[i]
        if off[i]:
            n_off += 1
    return n_off

