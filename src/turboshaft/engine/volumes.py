"""The engine with its volume dynamics (NASA TM-100991 Eqs. 42-44, pdf p. 10): the model
behind the report's 5- and 6-DOF linear models (Figs B2, B4, B6; B8, B10, B12).

The transient (:mod:`.dynamics`) keeps the report's real-time simplification: the pressures
between the components settle at once (the quasi-steady gas path, pdf p. 12). Here they are
states. With P3, P41, P45 given, every flow follows from a component without iteration:

* the compressor at Ps3/P2 = KPS3 P3 / P2 delivers WA3 - WA3bt to station 3 (Eqs. 4-17);
* the combustor passes WA31 = sqrt(P3 (P3 - P41) / (Kd T3)) (Eq. 18, its pressure-loss law
  read the other way);
* the choked gas-generator nozzle passes W41 = KWGT P41 / sqrt(theta41) (Eq. 28);
* the power turbine passes W45 = f9(Ps9/P45) P45 / sqrt(theta45) (Eqs. 33-34);

and each volume fills with the difference,

    dP3/dt  = Kv3  T3  (WA3 - WA3bt - WA31),         (Eq. 42)
    dP41/dt = Kv41 T41 (WA31 + Wf - W41),            (Eq. 43)
    dP45/dt = Kv45 T45 (W41 + Kb1 B3 WA2 - W45),     (Eq. 44)

with T45 the report's power-turbine inlet (the paper's T44), while the spools and the heat
sink follow Eqs. 45-53 as in the transient. At a trim every flow balances, so a trim of the
quasi-steady engine is an equilibrium of this one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from turboshaft.engine import constants as k
from turboshaft.engine import heat_sink as hs
from turboshaft.engine.bleeds import bleeds
from turboshaft.engine.combustor import combustor
from turboshaft.engine.compressor import compressor, compressor_power, corrected_speed_pct
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.turbines import gas_generator_turbine, gg_flow_capacity, power_turbine
from turboshaft.errors import EnvelopeError


@dataclass
class VolumeRates:
    """Time derivatives of the full-dynamics state, SI (rad/s^2, Pa/s, K/s), and T41 [K]."""

    dNg: float
    dNp: float
    dP3: float
    dP41: float
    dP45: float
    dTm: float
    T41: float


def volume_rates(engine: TurboshaftEngine, cond: FlightCondition, Ng: float, Np: float, p3: float, p41: float,
                 p45: float, wf: float, load_torque: float, J_load: float = 0.0, Tm: float | None = None,
                 tct41: float = k.TCT41, health=None) -> VolumeRates:
    """Rates at spool speeds ``Ng``, ``Np`` [rad/s], total pressures ``p3``, ``p41``, ``p45``
    [Pa] (compressor outlet, gas-generator turbine inlet, power-turbine inlet), fuel flow
    ``wf`` [kg/s], load torque ``load_torque`` [N m] on a power-turbine shaft carrying
    ``J_load`` [kg m^2] more, and heat-sink metal temperature ``Tm`` [K] (None: no heat sink),
    with ``health`` (None: the engine's own)."""
    hl, maps, props = engine.health_of(health), engine.maps, engine.gas
    if not (p3 > p41 > p45 > 0.0):
        raise EnvelopeError(f"pressures must fall through the engine, got P3 {p3:.0f}, P41 {p41:.0f}, "
                            f"P45 {p45:.0f} Pa")
    ngc = corrected_speed_pct(Ng, cond.T2)
    c = compressor(cond.T2, cond.p2, ngc, k.K_PS3 * p3 / cond.p2, hl, maps, props)
    b = bleeds(c.W2, c.wa2c, ngc, maps)
    WA31 = math.sqrt(p3 * (p3 - p41) / (k.K_D * c.T3))                         # Eq. (18)
    cb = combustor(WA31, c.T3, c.p3, c.h3, wf, maps, props=props)              # cb.p4 == p41
    if Tm is None:
        T41 = cb.T4
    else:
        times = hs.time_constants(maps, cb.W4, ngc, cb.T4, tct41)
        T41 = hs.gas_temperature(cb.T4, Tm, times)
    W41 = gg_flow_capacity(T41, p41, hl)                                        # Eq. (28)
    gt = gas_generator_turbine(T41, p41, cb.far, p45, hl, maps, props=props)
    W44, T44, far44 = props.mix43(W41, gt.T_out, gt.h_out, cb.far, b.W_reentry_43, c.T3)
    pt = power_turbine(T44, p45, far44, cond.p0, ngc, hl, maps, props=props)
    W45 = pt.flow_capacity                                                      # Eqs. (33)-(34)
    P_c = compressor_power(c.W2, b.W24, c.h2, c.h3, props.stage4_bleed(cond.T2, c.T3, c.h2, c.h3))
    P_gt = W41 * gt.dh
    P_pt = W45 * pt.dh - k.K_DAMP * (Np - k.NP_RATED) * Np                      # Eq. (41)
    return VolumeRates(
        dNg=(P_gt - P_c) / Ng / k.J_GG,
        dNp=(P_pt / Np - load_torque) / (k.J_PT + J_load),
        dP3=k.K_V3 * c.T3 * (b.W31 - WA31),                                     # Eq. (42)
        dP41=k.K_V41 * T41 * (WA31 + wf - W41),                                 # Eq. (43)
        dP45=k.K_V45 * T44 * (W44 - W45),                                       # Eq. (44)
        dTm=0.0 if Tm is None else hs.metal_rate(T41, Tm, times),
        T41=T41,
    )
