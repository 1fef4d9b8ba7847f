"""The engine's stations, named as the paper's Table 1, and how they map onto the report's.

=========  ==========================================  ===========================
paper      meaning                                     NASA TM-100991 station
=========  ==========================================  ===========================
2          compressor inlet                            2 (= ambient, report Eq. 1-2;
                                                       here with ram rise from Vx)
3          compressor outlet (diffuser)                3
4          combustor outlet                            4.1 (the report's combustor-
                                                       outlet mixing volume)
41         gas-generator turbine inlet                 4.1 (same state as 4: no
                                                       nozzle-guide-vane cooling is
                                                       mixed in ahead of the rotor)
42         gas-generator turbine outlet                4.4
43         after the cooling-air re-entry              4.5 (mixed, Eq. 29, 44)
44         power-turbine inlet                         4.5 (same state as 43: no
                                                       inter-turbine duct loss)
45         power-turbine outlet                        4.9
46         after the re-entry behind the power         -- (bleed routing, see
           turbine                                     :mod:`.bleeds`)
8          exhaust nozzle outlet                       9 (p8 = ambient static Ps9,
                                                       T8 = T46 as the paper says)
=========  ==========================================  ===========================
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

TABLE1 = ("H", "Vx", "Ng", "Np", "T2", "p2", "T3", "p3", "T4", "p4", "T41", "p41", "T42", "p42",
          "T43", "p43", "T44", "p44", "T45", "p45", "T46", "p46", "T8", "p8")


#: the unit of each record of a state that is not a station temperature (K) or pressure (Pa)
UNITS = {"H": "m", "Vx": "m/s", "Ng": "%", "Np": "%", "Wf": "kg/s", "power": "W", "torque": "N m", "SMC": "1",
         "HPP": "W", "NGc": "%", "far": "1"}


def unit(name: str) -> str:
    """The unit of a state's record ``name`` (stations: T* in K, p* in Pa)."""
    if name in UNITS:
        return UNITS[name]
    return "K" if name.startswith("T") else "Pa" if name.startswith("p") else ""


@dataclass(slots=True)
class EngineState:
    """One solution of the engine: the 24 variables of the paper's Table 1 and the rest.

    Temperatures in K, pressures in Pa, speeds in % of rated (Ng: 44700 rpm, Np: 20900 rpm),
    flows in kg/s, power in W, torque in N m. (Slots: built every frame of the plant and at
    every onboard solve, a record of 42 fields is built in 1.0 us with them, 1.7 us without.)
    """

    H: float
    Vx: float
    Ng: float
    Np: float
    T2: float
    p2: float
    T3: float
    p3: float
    T4: float
    p4: float
    T41: float
    p41: float
    T42: float
    p42: float
    T43: float
    p43: float
    T44: float
    p44: float
    T45: float
    p45: float
    T46: float
    p46: float
    T8: float
    p8: float
    Wf: float                 # fuel flow [kg/s]
    power: float              # power-turbine shaft power [W]
    torque: float             # power-turbine shaft torque [N m]
    SMC: float                # compressor stall margin [1]
    ps3: float = 0.0          # compressor outlet static pressure [Pa]
    NGc: float = 0.0          # corrected gas-generator speed [%]
    W2: float = 0.0           # inlet air flow [kg/s]
    WA2c: float = 0.0         # corrected inlet air flow [kg/s]
    W41: float = 0.0          # gas-generator turbine flow [kg/s]
    W44: float = 0.0          # power-turbine flow [kg/s]
    W8: float = 0.0           # exhaust flow [kg/s]
    far: float = 0.0          # combustor fuel-air ratio [1]
    compressor_power: float = 0.0   # [W]
    gg_turbine_power: float = 0.0   # [W]
    gg_net_torque: float = 0.0      # gas-generator turbine minus compressor torque [N m]
    converged: bool = True
    iterations: int = 0
    residual_norm: float = 0.0
    warnings: list[str] = field(default_factory=list)
    health: dict[str, float] = field(default_factory=dict)

    def table1(self) -> dict[str, float]:
        """The 24 variables of the paper's Table 1."""
        return {name: getattr(self, name) for name in TABLE1}

    def as_dict(self) -> dict:
        return asdict(self)
