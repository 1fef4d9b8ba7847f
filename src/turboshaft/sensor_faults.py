"""Faults in the host's sensors: what a failing or drifting transducer does to its channel.

A fault is injected into one channel of the signal contract (:data:`turboshaft.signals.CHANNELS`)
at a time [s] and stays until it is cleared; kinds (:data:`KINDS`), ``value`` in the channel's
unit unless said, or ``sigma`` in standard deviations of the channel's own sensor noise
(:func:`turboshaft.signals.noise_sd`, of the true reading for the relative channels):

==========  ================================================================================
``bias``    a constant offset (``value`` [unit] or ``sigma``)
``drift``   an offset growing from zero at ``value`` [unit/s] (or ``sigma`` per second)
``stuck``   the reading frozen at what it read when the fault came
``noise``   the channel's noise multiplied by ``value`` [1] (> 1: a noisier transducer)
``dropout`` no reading (NaN: what a data-acquisition channel that lost its sensor sends)
``spikes``  intermittent outliers of ``value`` [unit] (or ``sigma``), either sign, on a share
            ``rate`` [1/frame] of the frames
==========  ================================================================================

The faults are in the *monitoring* channels, what the slave computer reads: the host's engine
control reads its own sensors, so a flight with a fault flies as the same flight without it and
the two can be compared frame by frame (a fault suite judges what the fault did to the
estimates, not to the engine). Every value is range-checked (:data:`LIMITS`). Spikes draw from
a stream of their own (the sensor seed's), so a fault changes no other channel's noise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from turboshaft.signals import CHANNELS, DEFAULT_NOISE, PHYSICAL_RANGE, UNITS, Measurements, noise_sd

#: the kinds of fault, and ``clear`` (the channel's fault, whatever it is, removed)
KINDS = ("bias", "drift", "stuck", "noise", "dropout", "spikes")
#: what each kind's ``value`` is, and the largest magnitude allowed (in the channel's unit: a
#: fraction of the channel's physical span; in standard deviations of its noise for ``sigma``)
VALUE_OF = {"bias": "offset [unit]", "drift": "rate [unit/s]", "noise": "factor [1]", "spikes": "outlier [unit]"}
#: |sigma| at most this (a 50-sigma bias is a failed sensor; beyond, say so with ``value``)
SIGMA_MAX = 100.0
#: a bias or spike at most this share of the channel's physical span; a drift this share per second
SPAN_SHARE = {"bias": 1.0, "spikes": 1.0, "drift": 0.01}
#: the noise factor's range
NOISE_FACTOR = (0.0, 100.0)
_IDX = {c: i for i, c in enumerate(CHANNELS)}


@dataclass(frozen=True)
class SensorFault:
    """One fault of one channel (see the module's table). ``rate``: spikes only, the share of
    frames [1/frame] that carry one (default 0.02: one a second at 20 frames a second)."""

    channel: str
    kind: str
    value: float | None = None
    sigma: float | None = None
    rate: float = 0.02

    def __post_init__(self):
        where = f"sensor fault on {self.channel}"
        if self.channel not in _IDX:
            raise ValueError(f"{where}: unknown channel (channels: {', '.join(CHANNELS)})")
        if self.kind not in KINDS:
            raise ValueError(f"{where}: unknown kind {self.kind!r} (kinds: {', '.join(KINDS)}, or clear)")
        if self.kind in ("stuck", "dropout"):
            if self.value is not None or self.sigma is not None:
                raise ValueError(f"{where}: {self.kind} takes no value (the reading freezes or goes)")
            return
        if (self.value is None) == (self.sigma is None):
            raise ValueError(f"{where}: {self.kind} needs one of value ({VALUE_OF[self.kind]}) or sigma "
                             "(standard deviations of the channel's noise)")
        if self.kind == "noise" and self.sigma is not None:
            raise ValueError(f"{where}: noise takes value, the factor on the channel's noise")
        for name, v in (("value", self.value), ("sigma", self.sigma), ("rate", self.rate)):
            if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v)):
                raise ValueError(f"{where}: {name} must be a finite number, got {v!r}")
        if self.kind == "noise":
            lo, hi = NOISE_FACTOR
            if not lo <= self.value <= hi:
                raise ValueError(f"{where}: the noise factor must be within {lo:g}..{hi:g}, got {self.value:g}")
        elif self.sigma is not None:
            if not abs(self.sigma) <= SIGMA_MAX:
                raise ValueError(f"{where}: |sigma| must be at most {SIGMA_MAX:g}, got {self.sigma:g}")
        else:
            lo, hi = PHYSICAL_RANGE[self.channel]
            most = SPAN_SHARE[self.kind] * (hi - lo)
            if not abs(self.value) <= most:
                raise ValueError(f"{where}: |value| must be at most {most:.6g} {UNITS[self.channel]}"
                                 f"{'/s' if self.kind == 'drift' else ''} (the channel reads {lo:g}..{hi:g}), "
                                 f"got {self.value:g}")
        if self.kind == "spikes" and not 0.0 < self.rate <= 1.0:
            raise ValueError(f"{where}: the spikes' rate must be a share of frames in (0, 1], got {self.rate:g}")

    def describe(self) -> str:
        """``T45 bias +5 K``, ``p3 drift +0.1 sigma/s``, ``Ng stuck``: one line, as published."""
        if self.kind in ("stuck", "dropout"):
            return f"{self.channel} {self.kind}"
        if self.kind == "noise":
            return f"{self.channel} noise x{self.value:g}"
        amount = f"{self.sigma:+g} sigma" if self.sigma is not None else f"{self.value:+g} {UNITS[self.channel]}"
        return f"{self.channel} {self.kind} {amount}{'/s' if self.kind == 'drift' else ''}" + (
            f" on {100 * self.rate:g} % of frames" if self.kind == "spikes" else "")


class SensorFaults:
    """The faults in force on the monitoring channels: :meth:`inject` and :meth:`clear` them;
    :meth:`apply` gives one frame's faulted reading. ``seed``: the spikes' stream (the sensor
    model's seed); ``noise``: the channels' noise levels (their standard deviations, for
    ``sigma``)."""

    def __init__(self, seed: int = 0, noise: dict | None = None):
        self.noise = dict(noise or DEFAULT_NOISE)
        self._rng = np.random.default_rng([seed, 7919])
        self.active: dict[str, tuple[SensorFault, float]] = {}    # channel -> (fault, since [s])
        self._stuck: dict[str, float] = {}

    def inject(self, fault: SensorFault, t: float) -> None:
        """``fault`` from time ``t`` [s] on, in place of any fault its channel had."""
        self.active[fault.channel] = (fault, float(t))
        self._stuck.pop(fault.channel, None)

    def clear(self, channel: str) -> None:
        if channel not in _IDX:
            raise ValueError(f"unknown channel {channel!r} (channels: {', '.join(CHANNELS)})")
        self.active.pop(channel, None)
        self._stuck.pop(channel, None)

    def describe(self) -> list[str]:
        """Each fault in force, one line with its onset: what the host publishes as truth."""
        return [f"{f.describe()} since {t0:g} s" for f, t0 in self.active.values()]

    def apply(self, reading: Measurements, truth: Measurements, t: float) -> Measurements:
        """The faulted frame at ``t`` [s] from the healthy ``reading`` (the sensors' noisy
        frame) and the ``truth`` it was read from (the reference of ``sigma`` and ``noise``)."""
        if not self.active:
            return reading
        x = reading.as_array().copy()
        true = truth.as_array()
        for ch, (f, t0) in self.active.items():
            i = _IDX[ch]
            sd = noise_sd(ch, true[i], self.noise)
            if f.kind == "stuck":
                x[i] = self._stuck.setdefault(ch, x[i])
            elif f.kind == "dropout":
                x[i] = math.nan
            elif f.kind == "noise":
                x[i] = true[i] + f.value * (x[i] - true[i])
            else:
                size = f.sigma * sd if f.sigma is not None else f.value
                if f.kind == "bias":
                    x[i] += size
                elif f.kind == "drift":
                    x[i] += size * max(0.0, t - t0)
                elif self._rng.random() < f.rate:          # spikes
                    x[i] += size * (1.0 if self._rng.random() < 0.5 else -1.0)
        return Measurements(x)
