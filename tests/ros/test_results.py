"""The result table is the host's own frames, matched frame by frame: foreign messages (another
publisher on the domain, a replay, forged stamps, duplicates) are counted and left out, and the
bag's order and log times do not matter. (40 frames stamped 100,000 s gave a plausible wrong
table with exit 0.)"""

from __future__ import annotations

import pytest

pytestmark = pytest.mark.ros


def _bag(path, n: int, foreign: bool, reverse: bool = False):
    from mcap.writer import CompressionType, Writer
    from rclpy.serialization import serialize_message
    from turboshaft_interfaces.msg import AdaptiveOutput, EngineMeasurements, EngineState, HealthEstimate

    from turboshaft.ros import topics
    from turboshaft.ros.bag import schema_text
    from turboshaft.ros.convert import stamp

    types = {topics.STATE: "turboshaft_interfaces/msg/EngineState",
             topics.HEALTH: "turboshaft_interfaces/msg/HealthEstimate",
             topics.OUTPUT: "turboshaft_interfaces/msg/AdaptiveOutput",
             topics.MEASUREMENTS: "turboshaft_interfaces/msg/EngineMeasurements"}
    records = []

    def add(topic, msg, k):
        records.append((topic, serialize_message(msg), k))

    def frame(k, d_est, smc=0.3, hpp=4.0e5, t=None):
        t = t or stamp(k, 0.05)
        s = EngineState(smc=0.3, hpp=4.0e5)
        s.health.d_com, s.header.stamp = -0.01, t
        h = HealthEstimate(in_envelope=True, compute_time=3e-5)
        h.health.d_com, h.header.stamp = d_est, t
        o = AdaptiveOutput(smc=smc, hpp=hpp, valid=True)
        o.header.stamp = t
        m = EngineMeasurements(altitude=0.0)
        m.header.stamp = t
        return s, h, o, m

    for k in range(n):
        s, h, o, m = frame(k, -0.01)
        add(topics.STATE, s, k), add(topics.HEALTH, h, k), add(topics.OUTPUT, o, k), add(topics.MEASUREMENTS, m, k)
    if foreign:
        from builtin_interfaces.msg import Time

        for j in range(40):                  # a stranger's frames, stamped far in the future
            s, h, o, m = frame(0, 0.05, smc=0.9, hpp=9e6, t=Time(sec=100_000 + j))
            add(topics.HEALTH, h, n + j), add(topics.OUTPUT, o, n + j), add(topics.MEASUREMENTS, m, n + j)
        for k in (n - 3, n - 2, n - 1):      # a second answer to real frames, with other values
            _s, h, o, _m = frame(k, 0.05, smc=0.9, hpp=9e6)
            add(topics.HEALTH, h, n + 50 + k), add(topics.OUTPUT, o, n + 50 + k)
        s, _h, _o, _m = frame(0, 0.0, t=Time(sec=0, nanosec=25_000_000))      # between two frames
        add(topics.STATE, s, n + 99)
    if reverse:
        records.reverse()
    with open(path, "wb") as f:
        w = Writer(f, compression=CompressionType.ZSTD)
        w.start(profile="ros2", library="test")
        chans = {}
        for topic, name in types.items():
            sid = w.register_schema(name=name, encoding="ros2msg", data=schema_text(name).encode())
            chans[topic] = w.register_channel(topic=topic, message_encoding="cdr", schema_id=sid)
        for i, (topic, data, k) in enumerate(records):
            log = (len(records) - i) if reverse else i
            w.add_message(chans[topic], log_time=log, publish_time=log, data=data)
        w.finish()


def test_results_are_the_hosts_frames_matched_frame_by_frame(tmp_path):
    from turboshaft.ros.results import format_results, results_from_bag

    _bag(tmp_path / "clean.mcap", 200, foreign=False)
    _bag(tmp_path / "dirty.mcap", 200, foreign=True, reverse=True)
    clean = results_from_bag(str(tmp_path / "clean.mcap"), expected_frames=200)
    dirty = results_from_bag(str(tmp_path / "dirty.mcap"), expected_frames=200)
    assert clean["foreign"] == dict.fromkeys(clean["foreign"], 0)
    for r in (clean, dirty):
        assert r["frames_state"] == 200 and r["frames_estimate"] == 200 and r["missing_estimates"] == 0
        assert r["D_est"]["d_com"] == pytest.approx(-0.01, abs=1e-15) and r["E1_max_pct"] == pytest.approx(0.0)
        assert r["SMC"] == pytest.approx(0.3) and r["HPP"] == pytest.approx(4.0e5)
    assert dirty["foreign"] == {"/engine/state": 1, "/adaptive/health": 43, "/adaptive/output": 43,
                                "/engine/measurements": 40}
    assert "FOREIGN messages" in format_results(dirty) and "FOREIGN" not in format_results(clean)


@pytest.mark.ros
def test_the_results_command_gives_launchs_table_of_a_recorded_and_a_replayed_bag(recorded_bag, tmp_path):
    """``turboshaft results`` on the bag ``launch`` recorded prints the table ``launch`` printed;
    on the same bag re-estimated offline, the new estimates against the same truth; --plot draws."""
    import json
    import subprocess
    import sys

    def results(bag, *extra):
        r = subprocess.run([sys.executable, "-m", "turboshaft.cli", "results", str(bag), "--json", *extra],
                           capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr[-2000:]
        return json.loads(r.stdout)

    launched = recorded_bag["results"]
    got = results(recorded_bag["folder"], "--plot", str(tmp_path / "fig" / "run.png"))   # the rosbag2 folder
    assert got == json.loads(json.dumps(launched))
    # the slave's own uncertainty of its last estimate, published beside it (6 s after the step)
    assert all(0.0 < v < 2e-3 for v in got["D_sd"].values()), got["D_sd"]
    assert (tmp_path / "fig" / "run.png").stat().st_size > 10_000
    again = tmp_path / "again.mcap"
    r = subprocess.run([sys.executable, "-m", "turboshaft.cli", "replay", str(recorded_bag["file"]), "--offline",
                        "--out", str(again)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    replayed = results(again)
    assert replayed["D_true"] == launched["D_true"] and replayed["frames_state"] == launched["frames_state"]
    assert replayed["frames_estimate"] == launched["frames_estimate"]
    assert replayed["E1_max_pct"] == pytest.approx(launched["E1_max_pct"], abs=0.05)
    bad = subprocess.run([sys.executable, "-m", "turboshaft.cli", "results", str(tmp_path / "nope.mcap")],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "no bag at" in bad.stderr
