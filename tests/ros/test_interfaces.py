"""Every message of turboshaft_interfaces round-trips through rclpy.serialization, and every
field of every .msg file says its unit."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

pytestmark = pytest.mark.ros

MSG_DIR = Path(__file__).resolve().parents[2] / "ros_ws" / "src" / "turboshaft_interfaces" / "msg"
TYPES = ("HealthParameters", "EngineMeasurements", "EngineState", "HealthEstimate", "AdaptiveOutput")


def _fill(msg, counter=[0]):
    """Give every field a distinct non-default value (recursing into nested messages)."""
    for name, typ in msg.get_fields_and_field_types().items():
        counter[0] += 1
        value = getattr(msg, name)
        if typ == "double":
            setattr(msg, name, 1000.0 * counter[0] + 0.25)
        elif typ in ("int32", "uint32"):
            setattr(msg, name, counter[0])
        elif typ == "boolean":
            setattr(msg, name, True)
        elif typ == "string":
            setattr(msg, name, f"value-{counter[0]}")
        elif typ == "sequence<string>":
            setattr(msg, name, ["d_com", "d_gas", "d_pow"])
        elif hasattr(value, "get_fields_and_field_types"):
            _fill(value)
        else:
            raise AssertionError(f"test does not know how to fill {name}: {typ}")
    return msg


@pytest.mark.parametrize("type_name", TYPES)
def test_round_trip(type_name):
    import turboshaft_interfaces.msg as msgs
    from rclpy.serialization import deserialize_message, serialize_message

    cls = getattr(msgs, type_name)
    msg = _fill(cls())
    if hasattr(msg, "header"):
        msg.header.stamp.sec = 1234
        msg.header.stamp.nanosec = 500_000_000
        msg.header.frame_id = "engine"
    data = serialize_message(msg)
    assert isinstance(data, bytes) and len(data) > 8
    back = deserialize_message(data, cls)
    assert back == msg
    assert back is not msg
    # A different value must break equality: the comparison above is not vacuous.
    first_double = next(n for n, t in cls.get_fields_and_field_types().items() if t == "double")
    setattr(back, first_double, math.pi)
    assert back != msg


@pytest.mark.parametrize("type_name", TYPES)
def test_every_field_documents_its_unit(type_name):
    text = (MSG_DIR / f"{type_name}.msg").read_text()
    for line in text.splitlines():
        code = line.split("#", 1)[0].strip()
        if not code or code.startswith("std_msgs/Header"):
            continue
        comment = line.split("#", 1)[1] if "#" in line else ""
        typ, name = code.split()[:2]
        assert re.fullmatch(r"[a-z][a-z0-9_]*", name), f"{type_name}.{name} is not snake_case"
        if typ.startswith(("float", "int", "uint")):
            assert re.search(r"\[[^\]]+\]", comment), f"{type_name}.{name} has no [unit] in its comment"


def test_messages_with_header_put_it_first():
    for type_name in TYPES:
        fields = [ln.split("#")[0].split() for ln in (MSG_DIR / f"{type_name}.msg").read_text().splitlines()]
        fields = [f for f in fields if f]
        if any(f[0] == "std_msgs/Header" for f in fields):
            assert fields[0] == ["std_msgs/Header", "header"], type_name


def test_echo_layout_matches_ros2_topic_echo():
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    from turboshaft_interfaces.msg import HealthEstimate

    from turboshaft.ros.echo import format_message

    m = HealthEstimate(method="mrr", estimated=["d_com", "d_gas"], compute_time=1.5e-05, in_envelope=True)
    m.header.stamp.sec = 5
    m.header.frame_id = "engine"
    m.health.d_com = -0.01
    text = format_message(m)
    assert text.startswith("header:\n  stamp:\n    sec: 5\n    nanosec: 0\n  frame_id: engine\nhealth:\n  d_com: -0.01")
    assert "estimated:\n- d_com\n- d_gas\nmethod: mrr\ncompute_time: 1.5e-05\nin_envelope: true" in text
    arr = DiagnosticArray(status=[DiagnosticStatus(level=b"\x01", name="a", message="m",
                                                   values=[KeyValue(key="k", value="v"), KeyValue(key="n", value="63"),
                                                           KeyValue(key="e", value="")])])
    t = format_message(arr)
    # as ros2 topic echo prints them: a byte as its quoted escape, numeric-looking and empty
    # strings quoted (they read back as the strings they are)
    assert 'status:\n- level: "\\x01"\n  name: a\n  message: m' in t, t
    assert "- key: n\n    value: '63'" in t and "- key: e\n    value: ''" in t
    arr.status[0].level = b"\x00"
    assert 'level: "\\0"' in format_message(arr)
    import yaml

    back = yaml.safe_load(t)                       # and it is YAML that reads back as the message
    assert back["status"][0]["values"][1] == {"key": "n", "value": "63"} and back["status"][0]["level"] == "\x01"
    m.compute_time = float("nan")
    assert "compute_time: .nan" in format_message(m)


def test_a_measurement_frame_survives_the_message_and_its_bytes():
    """Frame -> EngineMeasurements -> CDR bytes -> message -> frame, bit for bit (NaN too)."""
    import numpy as np
    from rclpy.serialization import deserialize_message, serialize_message
    from turboshaft_interfaces.msg import EngineMeasurements

    from turboshaft.ros import convert
    from turboshaft.signals import CHANNELS, Measurements

    x = np.linspace(1.5, 9.5, len(CHANNELS))
    x[4] = math.nan
    m = Measurements(x)
    msg = convert.measurements_msg(m, convert.stamp(3, 0.05))
    back = convert.measurements_from_msg(deserialize_message(serialize_message(msg), EngineMeasurements))
    assert back == m and isinstance(back, Measurements)
    assert msg.t2 == x[CHANNELS.index("T2")]            # the ninth channel, T2, in its own field
    assert convert.stamp_seconds(msg.header.stamp) == pytest.approx(0.15, abs=1e-12)


def _plain(msg):
    """A message as plain values (what its YAML must read back as): nested messages as dicts,
    sequences as lists, a byte as the character it holds."""
    if hasattr(msg, "get_fields_and_field_types"):
        return {n: _plain(getattr(msg, n)) for n in msg.get_fields_and_field_types()}
    if isinstance(msg, (bytes, bytearray)):
        return bytes(msg).decode("latin-1")
    if isinstance(msg, (list, tuple)) or hasattr(msg, "ndim"):
        return [_plain(v) for v in msg]
    return msg.item() if hasattr(msg, "item") else msg


def _same(a, b) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a):
        return math.isnan(b)
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    return a == b and type(a) is type(b) or (isinstance(a, float) and isinstance(b, int) and a == b)


@pytest.mark.parametrize("topic", ["/clock", "/engine/measurements", "/engine/state", "/adaptive/health",
                                   "/adaptive/output", "/diagnostics"])
def test_echo_yaml_reads_back_as_the_message(topic):
    """The echo of every topic's message parses with a YAML parser to the message's own values:
    floats (NaN, inf, tiny), strings that look like numbers or booleans, bytes, nested messages."""
    import yaml
    from diagnostic_msgs.msg import DiagnosticStatus, KeyValue

    from turboshaft.ros import qos
    from turboshaft.ros.echo import format_message

    cls = qos.message_class(qos.TOPICS[topic][0])
    msg = cls()
    values = iter([1.5e-05, -0.01, float("nan"), float("inf"), 300.0, 1e300, -2.5, 7.0])
    for name, kind in msg.get_fields_and_field_types().items():
        if kind == "double":
            setattr(msg, name, next(values, 0.125))
    if hasattr(msg, "header"):
        msg.header.frame_id = "63"
        msg.header.stamp.sec = 12
    if topic == "/adaptive/health":
        msg.method, msg.estimated, msg.in_envelope = "true", ["d_com", "1e3"], False
    if topic == "/diagnostics":
        msg.status = [DiagnosticStatus(level=b"\x00", name="adaptive_model", message="a: b",
                                       values=[KeyValue(key="frames", value="79"), KeyValue(key="x", value="")]),
                      DiagnosticStatus(level=b"\x02", name="engine_plant", message="no")]
    back = yaml.safe_load(format_message(msg))
    assert _same(_plain(msg), back), (format_message(msg), back)
