"""The matching problems on the gas path: which unknowns are free and which residuals close them.

One gas-path pass returns four residuals for four unknowns (:data:`UNKNOWNS`, :data:`RESIDUALS`);
a :class:`Matching` names the ones a use solves — a trim by power all four, a trim by fuel or
at speed three, a transient step two (see :mod:`turboshaft.engine.engine`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

#: The matching unknowns, in the order a solution vector holds them, with their typical
#: magnitudes (Newton's scaling): NGc [%], Ps3/P2 [1], P44/P41 [1], Wf [kg/s].
UNKNOWNS = {"NGc": 90.0, "PR": 10.0, "PR_GT": 0.25, "Wf": 0.05}
#: The matching residuals, in the order a gas-path pass returns them, with what they say.
RESIDUALS = {"gg_flow": "gas-generator turbine flow continuity", "pt_flow": "power-turbine flow continuity",
             "gg_power": "gas-generator power balance", "pt_power": "power-turbine load power"}
#: A start point that converges at the report's hover trim (used for cold starts).
DEFAULT_GUESS = np.array([93.0, 12.0, 0.215, 0.06])


@dataclass(frozen=True)
class Matching:
    """One matching problem on the gas path: the unknowns it solves for (names of
    :data:`UNKNOWNS`, the rest held) and the residuals that close it (names of
    :data:`RESIDUALS`, as many)."""

    free: tuple[str, ...]
    residuals: tuple[str, ...]

    def __post_init__(self):
        if len(self.free) != len(self.residuals) or not set(self.free) <= set(UNKNOWNS) \
                or not set(self.residuals) <= set(RESIDUALS):
            raise ValueError(f"a matching needs as many residuals as unknowns, by name: {self}")

    @property
    def typical(self) -> np.ndarray:
        return self._typical.copy()

    @cached_property
    def _typical(self) -> np.ndarray:
        return np.array([UNKNOWNS[n] for n in self.free])

    @cached_property
    def names(self) -> tuple[str, ...]:
        """What each residual says (for error messages)."""
        return tuple(RESIDUALS[n] for n in self.residuals)

    @cached_property
    def slots(self) -> np.ndarray:
        """Where each free unknown sits in a full (NGc, PR, PR_GT, Wf) vector."""
        return np.array([list(UNKNOWNS).index(n) for n in self.free], dtype=np.int64)

    @cached_property
    def picked(self) -> np.ndarray:
        """Where each of its residuals sits among a pass's (:data:`RESIDUALS`)."""
        return np.array([list(RESIDUALS).index(n) for n in self.residuals], dtype=np.int64)

    @cached_property
    def with_load(self) -> bool:
        """Whether the load power closes it (the pass then computes four residuals)."""
        return "pt_power" in self.residuals

    def pick(self, x_full) -> np.ndarray:
        """The free unknowns out of a full (NGc, PR, PR_GT, Wf) vector."""
        return np.asarray(x_full, dtype=float)[self.slots]


TRIM_BY_POWER = Matching(("NGc", "PR", "PR_GT", "Wf"), ("gg_flow", "pt_flow", "gg_power", "pt_power"))
TRIM_BY_FUEL = Matching(("NGc", "PR", "PR_GT"), ("gg_flow", "pt_flow", "gg_power"))
TRIM_AT_SPEED = Matching(("PR", "PR_GT", "Wf"), ("gg_flow", "pt_flow", "gg_power"))
#: solved one residual after the other by the transient: the choked nozzle makes gg_flow depend
#: on PR alone (:class:`.dynamics.EngineTransient`)
TRANSIENT_STEP = Matching(("PR", "PR_GT"), ("gg_flow", "pt_flow"))
