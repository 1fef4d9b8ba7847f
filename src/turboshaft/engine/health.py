"""Engine health parameters: six fractional modifiers applied as map scalers.

-0.01 means a 1 % change. The paper (Li et al. 2013, section 3.2) estimates three of them and
names them; its sign convention is kept for all six:

=============  =============================================  ==================  ===============
name           what it scales                                 map                 paper's range
=============  =============================================  ==================  ===============
``D_com``      compressor corrected flow (loss < 0)           f1, and the surge   0 to -0.03
                                                              line's flows
``D_com_eff``  compressor efficiency (loss < 0): the map's    f2
               temperature rise is divided by (1 + D)
``D_gas_flow`` gas-generator turbine flow capacity            Eq. (28) KWGT
``D_gas``      gas-generator turbine efficiency (loss < 0):   f7                  0 to -0.03
               the enthalpy drop at a given pressure ratio
               is multiplied by (1 + D)
``D_pow``      power-turbine flow capacity (erosion opens     f9                  0 to +0.03
               the nozzle: > 0)
``D_pow_eff``  power-turbine efficiency (loss < 0)            f8
=============  =============================================  ==================  ===============
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass
from functools import cached_property

NAMES = ("D_com", "D_com_eff", "D_gas_flow", "D_gas", "D_pow", "D_pow_eff")   # the fields of Health, in order
#: The three parameters the paper estimates.
PAPER_NAMES = ("D_com", "D_gas", "D_pow")
#: A modifier beyond +-20 % is not deterioration any more but a different engine.
LIMIT = 0.2
_VALUES_OF = operator.attrgetter(*NAMES)


@dataclass(frozen=True)
class Health:
    """The six health parameters in force (all 0: a new engine)."""

    D_com: float = 0.0
    D_com_eff: float = 0.0
    D_gas_flow: float = 0.0
    D_gas: float = 0.0
    D_pow: float = 0.0
    D_pow_eff: float = 0.0

    def __post_init__(self):
        if all(isinstance(v, (int, float)) and -LIMIT <= v <= LIMIT for v in _VALUES_OF(self)):
            return                       # the usual case, in one pass (NaN and inf fail the bounds)
        for name in NAMES:
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"health parameter {name} must be a finite number, got {v!r}")
            if abs(v) > LIMIT:
                raise ValueError(f"health parameter {name} = {v} is beyond +-{LIMIT} (a fraction: -0.01 means 1 %)")

    @classmethod
    def from_mapping(cls, values: dict) -> "Health":
        """Build from ``{"D_com": -0.02, ...}``; an unknown name is refused."""
        unknown = set(values) - set(NAMES)
        if unknown:
            raise ValueError(f"unknown health parameter(s) {sorted(unknown)}; known: {', '.join(NAMES)}")
        return cls(**{k: float(v) for k, v in values.items()})

    @cached_property
    def values(self) -> tuple[float, ...]:
        """The six values in the order of :data:`NAMES` (as the compiled kernels take them)."""
        return tuple(float(getattr(self, n)) for n in NAMES)

    def as_dict(self) -> dict[str, float]:
        return dict(zip(NAMES, _VALUES_OF(self)))   # (dataclasses.asdict deep-copies: 40 us a call)

    def replace(self, **changes) -> "Health":
        return Health.from_mapping({**self.as_dict(), **changes})
