"""Explicit one-step integrators of dy/dt = f(t, y): the engine's transients use them.

``f(t, y, stage)`` returns dy/dt as an array; ``stage`` numbers the evaluations within a step
(0 at its start, 1 at Heun's predicted end) so that a caller can warm-start each from the
same stage of the step before. Written once here so that the engine's rates function is all a
transient has to define.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

Rates = Callable[[float, np.ndarray, int], np.ndarray]


def euler(f: Rates, t: float, y: np.ndarray, h: float) -> np.ndarray:
    """First order: y + h f(t, y) (one evaluation)."""
    return y + h * f(t, y, 0)


def heun(f: Rates, t: float, y: np.ndarray, h: float) -> np.ndarray:
    """Second order (explicit trapezoid): predictor y + h k1, then y + h (k1 + k2) / 2 (two
    evaluations)."""
    k1 = f(t, y, 0)
    k2 = f(t + h, y + h * k1, 1)
    return y + 0.5 * h * (k1 + k2)


METHODS = {"euler": euler, "heun": heun}
