"""Conversions between the core's records and the project's messages (no logic here)."""

from __future__ import annotations

import math

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from turboshaft_interfaces.msg import (
    AdaptiveOutput,
    EngineMeasurements,
    EngineState,
    HealthEstimate,
    HealthParameters,
)

from turboshaft.engine.health import NAMES as HEALTH_NAMES
from turboshaft.engine.stations import TABLE1
from turboshaft.signals import CHANNELS, ESTIMATED, MSG_FIELD, Measurements

#: the station temperatures and pressures of Table 1 (after H, Vx, Ng, Np): EngineState fields
_STATIONS = tuple(n for n in TABLE1 if n[0] in "Tp")
#: health parameter -> HealthParameters field (the message spells them in lower case)
_HEALTH = {n: n.lower() for n in HEALTH_NAMES}
#: the HealthParameters fields of the estimated deteriorations, in ESTIMATED order
ESTIMATED_FIELDS = tuple(_HEALTH[n] for n in ESTIMATED)
_MEAS = MSG_FIELD            # channel -> EngineMeasurements field, from the signal contract


def stamp(frame_index: int, dt: float) -> Time:
    """Simulated time of frame ``frame_index`` (frames of ``dt`` seconds), exactly."""
    ns = int(round(frame_index * dt * 1e9))
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def stamp_seconds(t: Time) -> float:
    return t.sec + t.nanosec * 1e-9


def health_msg(health: dict[str, float]) -> HealthParameters:
    return HealthParameters(**{_HEALTH[k]: float(v) for k, v in health.items() if k in _HEALTH})


def measurements_msg(m: Measurements, t: Time) -> EngineMeasurements:
    """The message of a frame (field by field, as the signal contract maps them)."""
    msg = EngineMeasurements(**{_MEAS[c]: float(v) for c, v in zip(CHANNELS, Measurements.from_mapping(m).as_array())})
    msg.header.stamp = t
    msg.header.frame_id = "engine"
    return msg


def measurements_from_msg(msg) -> Measurements:
    """The frame a message carries (its values as they are: a NaN stays a NaN for the check).
    A message of an earlier definition (a bag recorded before a channel was added, decoded by
    its own schema) lacks that field: the channel is NaN, and the adaptive model refuses the
    frame as it refuses any frame with a missing reading."""
    return Measurements([getattr(msg, _MEAS[c], float("nan")) for c in CHANNELS])


def state_msg(frame, t: Time) -> EngineState:
    s = frame.state
    msg = EngineState(altitude=float(s.H), forward_speed=float(s.Vx), climb_rate=float(frame.climb_rate),
                      gross_mass=float(frame.mass), delta_t=float(frame.delta_T),
                      ng_pct=float(s.Ng), np_pct=float(s.Np), fuel_flow=float(s.Wf), shaft_power=float(s.power),
                      shaft_torque=float(s.torque), smc=float(s.SMC), hpp=float(frame.HPP),
                      health=health_msg(s.health), sensor_faults=list(frame.sensor_faults))
    for name in _STATIONS:
        setattr(msg, name.lower(), float(getattr(s, name)))
    msg.header.stamp = t
    msg.header.frame_id = "engine"
    return msg


def health_estimate_msg(result, t: Time, method: str) -> HealthEstimate:
    """The slave's answer to one frame; ``sd`` NaN where the result gives none."""
    sd = {**dict.fromkeys(_HEALTH, math.nan), **getattr(result, "sd", {})}
    msg = HealthEstimate(health=health_msg(result.health), sd=health_msg(sd), estimated=list(ESTIMATED_FIELDS),
                         method=method, compute_time=float(result.compute_time),
                         in_envelope=bool(result.in_envelope))
    msg.header.stamp = t
    msg.header.frame_id = "engine"
    return msg


def output_msg(result, t: Time) -> AdaptiveOutput:
    msg = AdaptiveOutput(ng_pct=float(result.Ng), np_pct=float(result.Np), smc=float(result.SMC),
                         hpp=float(result.HPP), valid=bool(result.valid), held=bool(getattr(result, "held", False)),
                         sensor_faults=[st.describe(c) for c, st in getattr(result, "sensors", {}).items() if st.level])
    msg.header.stamp = t
    msg.header.frame_id = "engine"
    return msg


#: DiagnosticStatus levels of the sensor validation's (sensor_validation.OK, WARN, ERROR)
_SENSOR_LEVELS = (b"\x00", b"\x01", b"\x02")


def sensor_statuses(sensors: dict) -> list:
    """One DiagnosticStatus per channel of a result's ``sensors`` (SensorStatus): name
    ``adaptive_model/sensor/<channel>``, level OK / WARN (suspected) / ERROR (isolated), its
    message, and kind, bias [the channel's unit] and since [s] as values."""
    out = []
    for c, st in sensors.items():
        d = DiagnosticStatus(level=_SENSOR_LEVELS[st.level], name=f"adaptive_model/sensor/{c}", hardware_id="slave",
                             message=st.message or "ok")
        d.values = [KeyValue(key="kind", value=st.kind or "none"), KeyValue(key="bias", value=f"{st.bias:.6g}"),
                    KeyValue(key="since_s", value="" if st.since != st.since else f"{st.since:.2f}")]
        out.append(d)
    return out
