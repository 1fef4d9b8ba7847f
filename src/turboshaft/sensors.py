"""Sensor model: truth -> the eight measured signals, with Gaussian noise and bias.

Channels (the paper's parameter selection): H [m], Vx [m/s], Ng [%], Np [%], p3 [Pa],
p44 [Pa], T44 [K], T45 [K]. Default noise standard deviations are of the order of flight-test
instrumentation (an assumption, not from the paper, which only says "white noise"):
0.5 m, 0.1 m/s, 0.02 % for the speeds, 0.1 % of reading for pressures, 1.0 K for the
gas-path temperatures. Biases default to zero. Same seed, same noise; ``noise=False`` gives
the truth exactly.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

CHANNELS = ("H", "Vx", "Ng", "Np", "p3", "p44", "T44", "T45")
#: standard deviation per channel; pressures as a fraction of the reading
DEFAULT_NOISE = {"H": 0.5, "Vx": 0.1, "Ng": 0.02, "Np": 0.02, "p3": 0.001, "p44": 0.001, "T44": 1.0, "T45": 1.0}
RELATIVE = ("p3", "p44")
#: What a working sensor of each channel can read at all (SI; speeds in %): a value outside is
#: an input fault, not an operating point — a broken or disconnected sensor.
PHYSICAL_RANGE = {"H": (-500.0, 9000.0), "Vx": (-20.0, 120.0), "Ng": (1.0, 130.0), "Np": (1.0, 150.0),
                  "p3": (5e3, 5e6), "p44": (5e3, 2e6), "T44": (150.0, 2000.0), "T45": (150.0, 2000.0)}


def noise_sd(channel: str, value: float, noise: dict | None = None) -> float:
    """Standard deviation of the default sensor noise of ``channel`` at reading ``value``
    (in the channel's unit)."""
    sd = (noise or DEFAULT_NOISE)[channel]
    return sd * abs(value) if channel in RELATIVE else sd


def physical_fault(x) -> str | None:
    """None, or what is physically impossible in a frame (CHANNELS order)."""
    bad = [f"{c} = {v:.6g} (a working sensor reads {lo:g} to {hi:g})"
           for c, v in zip(CHANNELS, x) for lo, hi in [PHYSICAL_RANGE[c]] if not lo <= v <= hi]
    return "; ".join(bad) if bad else None


@dataclass
class SensorModel:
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
        self._rng = np.random.default_rng(self.seed)

    def measure(self, truth: dict[str, float]) -> dict[str, float]:
        """The eight signals for one frame of truth (keys as CHANNELS)."""
        z = self._rng.standard_normal(len(CHANNELS))  # drawn every frame, so runs stay aligned
        out = {}
        for i, ch in enumerate(CHANNELS):
            v = float(truth[ch]) + self.bias.get(ch, 0.0)
            if self.enabled:
                sd = self.noise.get(ch, 0.0)
                v += z[i] * noise_sd(ch, truth[ch], self.noise) if sd else 0.0
            out[ch] = v
        return out
