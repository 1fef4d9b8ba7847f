"""The flight condition an engine runs at: ambient (ISA with an offset) and the inlet's ram rise."""

from __future__ import annotations

from dataclasses import dataclass, field

from turboshaft.thermo.atmosphere import inlet_conditions


@dataclass(frozen=True)
class FlightCondition:
    """Ambient and inlet conditions for the engine.

    ``altitude`` [m], ``speed`` [m/s] (forward speed Vx), ``delta_T`` [K] ISA offset,
    ``ram_recovery`` [1]: fraction of the isentropic ram pressure rise recovered by the inlet
    (1; the report's Table B.1 trims use 0, P2 = ambient).
    """

    altitude: float = 0.0
    speed: float = 0.0
    delta_T: float = 0.0
    ram_recovery: float = 1.0
    T0: float = field(init=False)
    p0: float = field(init=False)
    T2: float = field(init=False)
    p2: float = field(init=False)

    def __post_init__(self):
        T0, p0, T2, p2 = inlet_conditions(self.altitude, self.delta_T, self.speed, self.ram_recovery)
        d = self.__dict__                 # a frozen dataclass's fields set once, here
        d["T0"], d["p0"], d["T2"], d["p2"] = T0, p0, T2, p2


def condition_key(altitude: float, speed: float) -> tuple[float, float]:
    """``altitude`` [m] to 0.1 m and ``speed`` [m/s] (a negative one as 0) to 0.01 m/s: the key
    under which an estimator keeps a frame's :class:`FlightCondition`. Rounded as numpy rounds
    (times 10^d, to the nearest even, over 10^d) in plain floats: a frame's readings are numpy
    scalars, whose own ``round`` cost 3 us each, three a frame."""
    return round(float(altitude) * 10.0) / 10.0, round(max(float(speed), 0.0) * 100.0) / 100.0
