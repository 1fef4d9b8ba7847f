"""Sensor model: truth -> the measured signals, with Gaussian noise and bias.

The channels, their units and default noise levels are the signal contract's
(:mod:`turboshaft.signals`): 0.5 m, 0.1 m/s, 0.02 % for the speeds, 0.1 % of reading for
pressures, 1.0 K for the gas-path and inlet temperatures. Biases default to zero. Same seed,
same noise; ``noise=False`` gives the truth exactly. The paper's eight channels draw their
noise from the seed's stream exactly as before T2 was added (a run of an earlier version
reproduces bit for bit); each channel added since draws from a stream of its own of the same seed
(T2 from the first, as when it was the only one; T3 from the second), so adding one changes no
other channel's noise.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from turboshaft.jit import kernel
from turboshaft.signals import CHANNELS, DEFAULT_NOISE, LEGACY_CHANNELS, Measurements, noise_levels

#: the sensor-noise seeds a run takes (the host node's ``seed`` parameter is an int32 range)
SEED_RANGE = (0, 2**31 - 1)
#: frames of noise drawn at once (:meth:`SensorModel._draw`)
NOISE_BLOCK = 256


@dataclass
class SensorModel:
    """The sensors of one run: ``noise`` per channel (its unit, or a fraction of the reading for
    the pressures), ``bias`` per channel (its unit), the noise's ``seed``; ``enabled`` False: no
    noise. The noise and the biases are taken when the model is made (another run, another model)."""

    noise: dict[str, float] = field(default_factory=lambda: dict(DEFAULT_NOISE))
    bias: dict[str, float] = field(default_factory=dict)
    seed: int = 0
    enabled: bool = True

    def __post_init__(self):
        for d, what in ((self.noise, "noise"), (self.bias, "bias")):
            bad = set(d) - set(CHANNELS)
            if bad:
                raise ValueError(f"unknown sensor channel(s) in {what}: {sorted(bad)}; channels: {', '.join(CHANNELS)}")
            for k, v in d.items():
                if not np.isfinite(v) or (what == "noise" and v < 0):
                    raise ValueError(f"sensor {what} of {k} must be a finite{' non-negative' if what == 'noise' else ''} number")
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)) \
                or not SEED_RANGE[0] <= self.seed <= SEED_RANGE[1]:
            raise ValueError(f"sensor-noise seed must be an integer {SEED_RANGE[0]}..{SEED_RANGE[1]}, got {self.seed!r}")
        self._rng = np.random.default_rng(self.seed)
        self._rng_added = [np.random.default_rng([self.seed, 1 + i]) for i in range(len(CHANNELS) - LEGACY_CHANNELS)]
        # a channel without noise draws, but adds none (its level 0: z 0 = 0, exactly)
        self._levels = noise_levels(CHANNELS, {c: self.noise.get(c, 0.0) for c in CHANNELS})
        self._bias = np.array([self.bias.get(c, 0.0) for c in CHANNELS])
        self._z = np.empty((0, len(CHANNELS)))      # the draws of the frames to come, one row each
        self._next = 0

    def _draw(self) -> None:
        """The noise of the next :data:`NOISE_BLOCK` frames, drawn at once: a stream gives the same
        numbers drawn one frame at a time or a block at a time (the generator's normals are
        drawn one after another either way), so a run's noise is what it was when each frame
        drew its own — 0.26 us a frame, where four draws a frame took 1.9 us."""
        z = np.empty((NOISE_BLOCK, len(CHANNELS)))
        z[:, :LEGACY_CHANNELS] = self._rng.standard_normal(NOISE_BLOCK * LEGACY_CHANNELS).reshape(NOISE_BLOCK, -1)
        for i, r in enumerate(self._rng_added, LEGACY_CHANNELS):
            z[:, i] = r.standard_normal(NOISE_BLOCK)
        self._z, self._next = z, 0

    def measure(self, truth) -> Measurements:
        """The signals for one frame of truth (a Measurements or a mapping of CHANNELS)."""
        # drawn for every frame, so runs stay aligned
        if self._next == len(self._z):
            self._draw()
        z = self._z[self._next]
        self._next += 1
        true = Measurements.from_mapping(truth).as_array()
        x = np.empty(len(CHANNELS))
        sd, relative = self._levels
        reading_kernel(true, self._bias, z, sd, relative, bool(self.enabled), x)
        return Measurements.wrap(x)


@kernel
def reading_kernel(true, bias, z, sd, relative, noisy, out):
    """One frame's readings into ``out``: the ``true`` values plus each channel's ``bias`` and,
    when ``noisy``, ``z`` (standard normal draws) times its noise's standard deviation — ``sd``, or
    ``sd`` times the reading's size where ``relative`` (what :func:`~turboshaft.signals.noise_sds`
    gives, element by element in the same order of operations)."""
    for i in range(len(true)):
        x = true[i] + bias[i]
        if noisy:
            x = x + z[i] * (sd[i] * abs(true[i]) if relative[i] else sd[i])
        out[i] = x
