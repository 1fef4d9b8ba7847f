"""The frame's checks: what no engine's readings can be, refused before they teach anything.

The adaptive model (:mod:`turboshaft.adaptive`) runs them on every frame through its first
stage, :class:`FrameChecks`, in this order:

1. :func:`read_frame` — without a model: every value finite; each within what a working sensor
   reads (:data:`~turboshaft.signals.PHYSICAL_RANGE`); the channels in the order a running
   engine keeps (:data:`~turboshaft.signals.ORDERED`: T3 above T2, p3 above p44, T44 above T45);
   and the day T2 implies one the host can fly (:data:`DAY_LIMITS` with :data:`DAY_READ_MARGIN`).
2. :func:`consistency_fault` — against the onboard model at the measured speeds: each gas-path
   channel within what any health inside +-HEALTH_CLIP explains (:data:`CONSISTENCY_BAND`).
3. :func:`health_fault` — the estimator's own reading of the frame: a health within +-LIMIT.

Beside them, :meth:`FrameChecks.envelope` flags (does not refuse) a frame outside where the
estimator was built: the flight condition outside the paper's H <= 1000 m, Vx <= 50 m/s with
50 m and 2.5 m/s of margin, a channel outside its training range by more than 5 % of the range
and four standard deviations of its sensor noise, or a day outside the days it was built for.

Each failure is a :class:`~turboshaft.errors.MeasurementError` that says what and why; the
adaptive model then leaves everything it holds as before the frame (issue 33: five frames of
T3 = 200 K took the default estimator's D_com to -2.00 and kept it there). This is the stage
where sensor validation (a sensor's drift or bias isolated from the rest) plugs in.
"""

from __future__ import annotations

import math
import operator

import numpy as np

from turboshaft.control.scenario import LIMITS
from turboshaft.engine.health import LIMIT
from turboshaft.errors import EnvelopeError, MeasurementError
from turboshaft.signals import (
    CHANNELS,
    ENVELOPE,
    ESTIMATED,
    HEALTH_CLIP,
    OPTIONAL,
    RESIDUAL_CHANNELS,
    UNITS,
    Measurements,
    in_flight_envelope,
    physical_fault,
)
from turboshaft.thermo.atmosphere import delta_T_from_inlet

_H, _VX, _T2 = (CHANNELS.index(c) for c in ("H", "Vx", "T2"))
_GAS_AT = tuple(CHANNELS.index(c) for c in RESIDUAL_CHANNELS)
_GAS_OF = operator.attrgetter(*RESIDUAL_CHANNELS)        # an engine state's values of them, at once
#: the days a frame's T2 may read [K of ISA deviation]: the host's (a scenario's range), and the
#: margin beyond it [K] (five standard deviations of T2's sensor noise)
DAY_LIMITS = LIMITS["delta_T"]
DAY_READ_MARGIN = 5.0
#: how far [fraction of the onboard model's value] each gas-path channel may lie from the onboard
#: model at the measured speeds (RESIDUAL_CHANNELS order: p3, p44, T44, T45, T3). Measured: moving
#: every health over the corners of +-HEALTH_CLIP (the onboard model's own box) at H, Vx = 0, 0;
#: 300, 25; 1000, 50 moves p3 35 %, p44 58 %, T44 76 %, T45 61 %, T3 11 % at most; a manoeuvre or a
#: deterioration step the model has not learned yet, inside that (the flight suite's worst, clean:
#: 7, 11, 15, 13, 2.3 % at fig7's step). Each rounded up with room: a frame beyond is a sensor fault.
CONSISTENCY_BAND = {"p3": 0.45, "p44": 0.7, "T44": 0.9, "T45": 0.75, "T3": 0.15}
_BAND_AT = tuple(CONSISTENCY_BAND[c] for c in RESIDUAL_CHANNELS)
#: how far [K] the day read from T2 may lie outside the days an estimator was built for before its
#: estimates are flagged as extrapolated (the filtered reading is within 0.2 K after 2 s)
DAY_MARGIN = 2.0


def read_frame(frame) -> tuple[np.ndarray, float]:
    """The frame as an array in CHANNELS order and the ISA deviation [K] its T2 reads, after the
    checks that need no model: every value finite, each within what a working sensor reads, the
    channels in the order a running engine keeps (:data:`~turboshaft.signals.ORDERED`), and the
    day T2 implies one the host can fly (:data:`turboshaft.control.scenario.LIMITS`, widened by
    :data:`DAY_READ_MARGIN`). A MeasurementError otherwise."""
    x = Measurements.from_mapping(frame).as_array()
    return x, check_frame(x)


def check_frame(x: np.ndarray) -> float:
    """:func:`read_frame`'s checks of a parsed frame ``x`` (CHANNELS order); the day [K] T2 reads."""
    # an optional channel without a reading (NaN) is no reason to refuse: no estimator reads it
    v = x.tolist()
    if not math.isfinite(sum(v)):         # a finite sum: every value finite (the frame's usual case)
        bad = [(c, a) for c, a in zip(CHANNELS, v) if not math.isfinite(a) and not (c in OPTIONAL and a != a)]
        if bad:
            c, a = bad[0]
            raise MeasurementError(f"measurement {c} is not finite ({a}); frame refused, last estimate kept")
    fault = physical_fault(x)
    if fault:
        raise MeasurementError(f"physically impossible measurement: {fault}; frame refused, last estimate kept")
    H, Vx, T2 = x[_H], max(x[_VX], 0.0), x[_T2]
    lo, hi = DAY_LIMITS[0] - DAY_READ_MARGIN, DAY_LIMITS[1] + DAY_READ_MARGIN
    try:
        day = delta_T_from_inlet(H, Vx, T2)
    except EnvelopeError:
        day = math.nan
    if not lo <= day <= hi:
        reads = f"a day of ISA{day:+.1f} K" if math.isfinite(day) else "no day"
        raise MeasurementError(f"physically impossible measurement: T2 = {T2:.6g} K at H = {H:.6g} m reads {reads} "
                               f"(a day is ISA{DAY_LIMITS[0]:+g}..{DAY_LIMITS[1]:+g} K); frame refused, last estimate kept")
    return day


def consistency_fault(x: np.ndarray, model: np.ndarray) -> str | None:
    """None, or which gas-path channels of a frame (CHANNELS order) no health within
    +-HEALTH_CLIP can explain: each of :data:`~turboshaft.signals.RESIDUAL_CHANNELS` against
    ``model`` (the onboard model's value of each, solved at the frame's flight condition and
    spool speeds with the health it holds), beyond :data:`CONSISTENCY_BAND` of it."""
    v = x.tolist()              # five numbers: plain floats (numpy's calls cost more than the arithmetic)
    off = [(c, v[i], m, d, b)
           for c, i, m, b in zip(RESIDUAL_CHANNELS, _GAS_AT, model, _BAND_AT) if (d := abs(v[i] / m - 1.0)) > b]
    if not off:
        return None
    return "; ".join(f"{c} = {a:.6g} {UNITS[c]} where the onboard model at these speeds gives {m:.6g} "
                     f"({100 * d:.0f} % off, beyond the {100 * b:.0f} % any health within +-{HEALTH_CLIP:g} "
                     "explains)" for c, a, m, d, b in off)


def health_fault(y: np.ndarray) -> str | None:
    """None, or what of an estimator's raw estimate (ESTIMATED order) lies beyond +-LIMIT: a
    health no engine has (:data:`turboshaft.engine.health.LIMIT`), so the frame's readings
    are not an engine's."""
    bad = [f"{n} = {v:.3g}" for n, v in zip(ESTIMATED, y) if not abs(v) <= LIMIT]
    return None if not bad else (f"the readings imply {', '.join(bad)}, beyond the +-{LIMIT:g} of any "
                                 "deteriorated engine: a sensor is off")


class FrameChecks:
    """The adaptive loop's first stage: the checks above, and the envelope flags, for one
    ``estimator`` (its training ranges, widened by ``envelope_margin`` x range). Stateless today;
    a stage like the others (``reset``, ``state``, ``restore``), so that checks that remember
    (a sensor's drift) plug in here."""

    def __init__(self, estimator, envelope_margin: float = 0.05):
        self.estimator = estimator
        self.envelope_margin = envelope_margin

    def reset(self) -> None:
        """Nothing to forget."""

    def state(self) -> None:
        return None

    def restore(self, state) -> None:
        """Nothing to restore."""

    read = staticmethod(read_frame)

    def envelope(self, x: np.ndarray, day: float, day_sd: float) -> tuple[bool, list[str]]:
        """(inside, what lies outside and why) of frame ``x`` read on ``day`` [K of ISA
        deviation] known to ``day_sd`` [K]: the flight condition, the estimator's channels, and
        the day against the days it was built for (:data:`DAY_MARGIN` and four ``day_sd``)."""
        H, Vx, est, margin = x[_H], x[_VX], self.estimator, self.envelope_margin
        inside = bool(in_flight_envelope(H, Vx) and est.in_envelope(x, margin=margin))
        outside = [] if inside else _outside(H, Vx) + est.outside(x, margin=margin)
        built = est.day_range
        allowed = DAY_MARGIN + 4.0 * day_sd
        if built is not None and not (built[0] - allowed <= day <= built[1] + allowed):
            inside = False
            outside.append(f"the day: ISA{day:+.1f} K from T2 (the estimator was built for ISA{built[0]:+g}.."
                           f"{built[1]:+g} K; beyond {allowed:.1f} K of it a hot or cold day reads as deterioration)")
        return inside, outside

    def consistent(self, x: np.ndarray, state) -> None:
        """The frame against the onboard model's ``state`` at its speeds (:func:`consistency_fault`)."""
        fault = consistency_fault(x, _GAS_OF(state))
        if fault:
            raise MeasurementError(f"inconsistent measurement: {fault}; frame refused, last estimate kept")

    @staticmethod
    def health(y: np.ndarray) -> None:
        """An estimator's raw estimate within +-LIMIT (:func:`health_fault`)."""
        fault = health_fault(y)
        if fault:
            raise MeasurementError(f"inconsistent measurement: {fault}; frame refused, last estimate kept")


def _outside(H: float, Vx: float) -> list[str]:
    """The flight condition's part of an envelope report (empty inside the paper's envelope)."""
    if in_flight_envelope(H, Vx):
        return []
    return [f"flight condition H = {H:.6g} m, Vx = {Vx:.6g} m/s (trained H {ENVELOPE['H'][0]:g}..{ENVELOPE['H'][1]:g} m, "
            f"Vx {ENVELOPE['Vx'][0]:g}..{ENVELOPE['Vx'][1]:g} m/s)"]
