"""A sensor fault through the node graph (issue 35): injected by a scenario event on the host, its
truth in /engine/state, found by the slave and reported per sensor on /diagnostics — read back from
the recorded bag with an independent reader."""

from __future__ import annotations

import pytest

from turboshaft.ros.launch import run as launch

pytestmark = pytest.mark.ros

SCENARIO = """
name = "t45_bias"
duration = 32.0
[initial]
altitude = 300.0
speed = 25.0
[[events]]
t = 2.0
health = { D_com = -0.015, D_gas = -0.02, D_pow = 0.015 }
[[events]]
t = 25.0
sensor = { channel = "T45", kind = "bias", sigma = 10.0 }
"""


@pytest.mark.slow
def test_a_biased_thermocouple_is_found_and_reported_per_sensor(tmp_path, ros_domain_id):
    scenario = tmp_path / "t45.toml"
    scenario.write_text(SCENARIO)
    bag = tmp_path / "t45.mcap"
    out = launch(str(scenario), str(bag), 0.0, domain_id=ros_domain_id, log_dir=str(tmp_path), log=lambda *a: None,
                 timeout=300)
    assert out["status"] == "ok", out["reason"]
    r = out["results"]          # the result table: what was injected, what was found
    assert r["sensor_faults_injected"][0].startswith("T45 bias +10 sigma since 25")
    assert len(r["sensor_faults_found"]) == 1 and r["sensor_faults_found"][0].startswith("T45 ERROR")
    from turboshaft.ros.results import format_results

    assert "sensors: injected T45 bias" in format_results(r)
    from rosbags.highlevel import AnyReader

    with AnyReader([bag]) as reader:
        conns = {c.topic: c for c in reader.connections}
        faults = [(m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, list(m.sensor_faults))
                  for conn, _t, raw in reader.messages(connections=[conns["/engine/state"]])
                  for m in [reader.deserialize(raw, conn.msgtype)]]
        assert all(not f for t, f in faults if t < 24.99) and faults[-1][1][0].startswith("T45 bias +10 sigma since 25")
        sensor = []
        for conn, _t, raw in reader.messages(connections=[conns["/diagnostics"]]):
            m = reader.deserialize(raw, conn.msgtype)
            for st in m.status:
                if st.name.startswith("adaptive_model/sensor/"):
                    sensor.append((m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, st.name.rsplit("/", 1)[1],
                                   st.level, {kv.key: kv.value for kv in st.values}))
    assert {c for _, c, _, _ in sensor} >= {"T45", "p3", "T2", "Ng"}          # every sensor has its status
    before = [lv for t, c, lv, _ in sensor if t < 24.99]
    assert before and set(before) == {0}                                      # all OK before the fault
    isolated = [(t, v) for t, c, lv, v in sensor if c == "T45" and lv == 2]
    assert isolated, ("T45 never ERROR", [(t, c, lv) for t, c, lv, _ in sensor if c == "T45"][-5:])
    t, values = isolated[0]
    assert 25.0 <= t <= 27.5 and values["kind"] in ("bias", "drift")
    assert 6.5 < float(isolated[-1][1]["bias"]) < 13.5        # followed to the 10 K injected
    assert {c for tt, c, lv, _ in sensor if lv and tt >= t} == {"T45"}         # nothing else blamed
