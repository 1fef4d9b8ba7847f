"""The node graph: host, slave and recorder in separate processes."""

from __future__ import annotations

import math
import subprocess
import sys
import threading
import time

import pytest

from turboshaft.ros.launch import run as launch
from turboshaft.ros.pacing import FIRST_FRAME_MARK
from turboshaft.ros.results import results_from_bag

pytestmark = pytest.mark.ros


@pytest.mark.slow
def test_lockstep_fig7_every_frame_estimated_and_bag_readable(tmp_path, ros_domain_id):
    bag = tmp_path / "fig7.mcap"
    out = launch("fig7", str(bag), 0.0, domain_id=ros_domain_id, log_dir=str(tmp_path), log=lambda *a: None,
                 timeout=300)
    assert out["exit_codes"] == {"slave": 0, "recorder": 0, "host": 0}
    r = out["results"]
    assert r["frames_state"] == 801 and r["frames_estimate"] == 801 and r["missing_estimates"] == 0
    assert r["E1_max_pct"] <= 2.0 and r["E2_max_pct"] <= 0.3        # the paper's E1 claim, seed 0
    assert r["D_true"] == {"d_com": -0.01, "d_gas": -0.02, "d_pow": 0.03}

    # an independent reader with the schemas embedded in the bag: rosbags
    from rosbags.highlevel import AnyReader

    with AnyReader([bag]) as reader:
        conns = {c.topic: c for c in reader.connections}
        assert conns["/engine/measurements"].msgtype == "turboshaft_interfaces/msg/EngineMeasurements"
        stamps = []
        for conn, _t, raw in reader.messages(connections=[conns["/adaptive/health"]]):
            msg = reader.deserialize(raw, conn.msgtype)
            stamps.append(msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec)
        assert len(stamps) == 801 and stamps == sorted(stamps)
        assert all(b - a == 50_000_000 for a, b in zip(stamps, stamps[1:]))   # no gaps, 50 ms apart
        # the ninth channel, T2, reaches the bag: fig7 is a standard day on the ground
        t2 = [reader.deserialize(raw, conn.msgtype).t2
              for conn, _t, raw in reader.messages(connections=[conns["/engine/measurements"]])]
        assert len(t2) == 801 and abs(sum(t2) / len(t2) - 288.15) < 0.2
        # one clock per run: the diagnostics are stamped in simulated time too (they were wall time)
        diag = [reader.deserialize(raw, conn.msgtype).header.stamp
                for conn, _t, raw in reader.messages(connections=[conns["/diagnostics"]])]
        assert diag and all(0 <= s.sec <= 40 for s in diag)
    # and the mcap library itself, checking every chunk's CRC
    from mcap.reader import make_reader

    with open(bag, "rb") as f:
        summary = make_reader(f, validate_crcs=True).get_summary()
        assert summary.statistics.message_count > 4 * 801


@pytest.mark.slow
@pytest.mark.parametrize("method,e1_max,compute_min", [("ekf", 2.0, 1e-4), ("mrr-level", 2.0, 1e-5)])
def test_the_slave_runs_any_registered_method(tmp_path, ros_domain_id, method, e1_max, compute_min):
    """method:=ekf — the model-based baseline — and mrr-level (a learned map from the sensors to
    the health, its onboard model in steady balance; the default mrr is the test above) in the
    node graph, lockstep Fig. 7: every frame estimated, the estimates labelled with the method,
    E1 within the paper's 2 % (seed 0: ekf 1.4 %, mrr-level 0.9 %), the onboard model's SMC and
    HPP over the last 5 s within 0.5 % of the engine's."""
    from turboshaft.ros.results import read_topics

    bag = tmp_path / f"{method}.mcap"
    out = launch("fig7", str(bag), 0.0, domain_id=ros_domain_id, log_dir=str(tmp_path), log=lambda *a: None,
                 timeout=300, method=method)
    assert out["exit_codes"] == {"slave": 0, "recorder": 0, "host": 0}
    r = out["results"]
    assert r["frames_estimate"] == 801 and r["missing_estimates"] == 0
    assert r["E1_max_pct"] <= e1_max and r["E2_max_pct"] <= 0.5
    health = read_topics(str(bag), ["/adaptive/health"])["/adaptive/health"]
    assert {m.method for m in health} == {method}
    # ekf: five engine solves and the update a frame, not a kernel's time (in process, fig7: min 200 us, median 248)
    assert min(m.compute_time for m in health) > compute_min


def _publish_frames(domain_id, frames, tmp_path, stamps=None, between=None):
    """Run a publisher of EngineMeasurements and a listener in this process, both with rclpy's
    default QoS (reliable, volatile, 10 deep: what ``ros2 topic pub`` and ``ros2 topic echo``
    use), as an external driver would; returns what the slave (another process) answered on
    /adaptive/health and /diagnostics. ``stamps`` [s]: the
    frames' stamps (default 0.05 s apart; a frame whose stamp is not the largest so far, or more
    than 60 s after the one before, is not waited for); ``between(i)``: called before frame i."""
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from turboshaft_interfaces.msg import EngineMeasurements, HealthEstimate

    from turboshaft.ros import convert, qos
    from turboshaft.ros.graph import wait_for_slave

    rclpy.init(domain_id=domain_id)
    node = rclpy.create_node("fault_injector")
    health, diags = [], []
    node.create_subscription(HealthEstimate, "/adaptive/health", lambda m: health.append(m), 10)
    node.create_subscription(DiagnosticArray, "/diagnostics", lambda m: diags.append((time.monotonic(), m)),
                             qos.DIAGNOSTICS)
    pub = node.create_publisher(EngineMeasurements, "/engine/measurements", 10)
    try:
        if not wait_for_slave(node, pub):
            raise RuntimeError("no slave answered on /adaptive/health within 30 s")
        stamps = stamps or [i * 0.05 for i in range(len(frames))]
        top, expected = None, 0
        for i, (m, t) in enumerate(zip(frames, stamps)):
            if between:
                between(i)
            pub.publish(convert.measurements_msg(m, convert.stamp(round(t / 0.05), 0.05)))
            if top is None or top < t <= top + 60.0:
                top, expected = t, expected + 1
            end = time.monotonic() + 5
            while len(health) < expected and time.monotonic() < end:
                rclpy.spin_once(node, timeout_sec=0.02)
        t_stop = time.monotonic()
        end = t_stop + 2.5
        while time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.05)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return health, diags, t_stop


@pytest.mark.slow
def test_slave_faults_are_diagnosed_and_the_last_estimate_held(tmp_path, ros_domain_id):
    from turboshaft.engine.health import Health
    from turboshaft.plant import coupled_trim
    from turboshaft.ros.environment import ros_child_env

    s, _ = coupled_trim(300.0, 25.0, Health(D_com=-0.02, D_gas=-0.01, D_pow=0.03))
    from turboshaft.signals import Measurements

    good = Measurements.of_state(s).as_dict()
    frames = [good, {**good, "T45": math.nan}, {**good, "p3": math.inf}, {**good, "H": 3000.0}, good]
    env = ros_child_env(ros_domain_id, extra={"ROS_LOG_DIR": str(tmp_path)})
    # mrr-level: a map from one frame's sensors, right from the first frame (the default mrr holds
    # the health it started with for its first half second, until the spools' rates are known)
    slave = subprocess.Popen([sys.executable, "-m", "turboshaft.ros.slave", "--ros-args", "-p", "method:=mrr-level"],
                             env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        health, diags, t_stop = _publish_frames(ros_domain_id, frames, tmp_path)
    finally:
        slave.send_signal(2)
        log, _ = slave.communicate(timeout=20)
    assert slave.returncode == 0, log
    assert len(health) == 5                                   # an answer for every frame, none lost
    first, nan_frame, inf_frame = health[0].health, health[1].health, health[2].health
    # a NaN is a channel without its sensor (issue 35): it reads the onboard model's value and the
    # frame is estimated; an infinite reading is refused, the last estimate held
    assert abs(nan_frame.d_com - first.d_com) < 1e-3 and inf_frame.d_gas == nan_frame.d_gas
    assert first.d_com == pytest.approx(-0.02, abs=0.003)
    assert any(st.name == "adaptive_model/sensor/T45" and st.level == b"\x02" and "no reading" in st.message
               for _, arr in diags for st in arr.status)
    levels = [(t, st.level, st.message) for t, arr in diags for st in arr.status]
    assert any(lv == b"\x02" and "not finite" in msg for _, lv, msg in levels)          # ERROR on NaN/inf
    assert any(lv == b"\x01" and "outside the trained envelope" in msg for _, lv, msg in levels)
    stale = [t for t, lv, msg in levels if "stale input" in msg]
    assert stale and stale[0] - t_stop <= 1.6                  # stale within ~1 s of the last frame
    assert "frame refused" in log


@pytest.mark.slow
@pytest.mark.parametrize("method", ["mrr", "ekf"])
def test_impossible_readings_published_to_the_slave_never_capture_its_estimate(tmp_path, ros_domain_id, method):
    """Issue 33 (1) through the graph: a node publishes a steady flight's noisy frames with five
    of T3 = 200 K and, later, five of T2 = 155 K. Every one is refused and flagged (ERROR on
    /diagnostics, the held estimate marked out of the envelope); no published health is ever
    beyond +-HEALTH_CLIP (within +-LIMIT); 1 s after each burst the estimate is within 1e-3 of
    the adaptive model's, in process, on the same frames without the bad ones."""
    import numpy as np

    from turboshaft.adaptive import AdaptiveModel
    from turboshaft.engine.health import LIMIT, Health
    from turboshaft.plant import coupled_trim
    from turboshaft.ros.environment import ros_child_env
    from turboshaft.sensors import SensorModel
    from turboshaft.signals import HEALTH_CLIP, Measurements

    s, _ = coupled_trim(300.0, 25.0, Health(D_com=-0.01, D_gas=-0.02, D_pow=0.015))
    sensors = SensorModel(seed=5)
    clean = [sensors.measure(Measurements.of_state(s)) for _ in range(150)]
    bad = set(range(60, 65)) | set(range(105, 110))
    frames = [m.replace(T3=200.0) if 60 <= i < 65 else m.replace(T2=155.0) if 105 <= i < 110 else m
              for i, m in enumerate(clean)]
    env = ros_child_env(ros_domain_id, extra={"ROS_LOG_DIR": str(tmp_path)})
    slave = subprocess.Popen([sys.executable, "-m", "turboshaft.ros.slave", "--ros-args", "-p", f"method:={method}"],
                             env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        # the second burst more than a second after the first: an unchanged status is sent once a second
        health, diags, _ = _publish_frames(ros_domain_id, [f.as_dict() for f in frames], tmp_path,
                                           between=lambda i: time.sleep(1.2) if i == 105 else None)
    finally:
        slave.send_signal(2)
        log, _ = slave.communicate(timeout=20)
    assert slave.returncode == 0, log
    assert len(health) == len(frames)
    got = np.array([[m.health.d_com, m.health.d_gas, m.health.d_pow] for m in health])
    assert np.abs(got).max() <= HEALTH_CLIP <= LIMIT
    assert [i for i, m in enumerate(health) if not m.in_envelope] == sorted(bad)
    am = AdaptiveModel(method=method)
    ref = {i: am.update(m).health for i, m in enumerate(clean) if i not in bad}
    for after in (85, 130):                      # 1 s after each burst
        want = np.array([ref[after][k] for k in ("D_com", "D_gas", "D_pow")])
        assert np.abs(got[after] - want).max() < 1e-3, (after, got[after], want)
    errors = [st.message for _, arr in diags for st in arr.status if st.level == b"\x02"]
    assert any("T3 = 200 K is not above T2" in m for m in errors), errors
    assert any("T2 = 155 K" in m and "reads no day" in m for m in errors), errors


@pytest.mark.slow
def test_a_paused_slave_does_not_blame_its_input_and_foreign_stamps_are_diagnosed(tmp_path, ros_domain_id):
    """After SIGSTOP/SIGCONT the slave said "stale input"; a flood of frames stamped 100,000 s
    ahead or repeating old stamps went by without a /diagnostics word and moved the filters. Now
    the pause is named as the node's own, and out-of-order frames are refused with a WARN while
    the run's frames go on being estimated."""
    import signal as sig

    from turboshaft.plant import coupled_trim
    from turboshaft.ros.environment import ros_child_env
    from turboshaft.signals import Measurements

    s, _ = coupled_trim(300.0, 25.0)
    good = Measurements.of_state(s).as_dict()
    stamps = [0.0, 0.05, 0.10, 100_000.0, 100_000.05, 0.10, 0.05, 0.15, 0.20, 0.25]
    env = ros_child_env(ros_domain_id, extra={"ROS_LOG_DIR": str(tmp_path)})
    slave = subprocess.Popen([sys.executable, "-m", "turboshaft.ros.slave"], env=env,
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)

    def pause(i):
        if i == 8:                                 # stop the slave for 2.5 s between two frames
            slave.send_signal(sig.SIGSTOP)
            time.sleep(2.5)
            slave.send_signal(sig.SIGCONT)

    try:
        health, diags, t_stop = _publish_frames(ros_domain_id, [good] * len(stamps), tmp_path, stamps=stamps,
                                           between=pause)
    finally:
        slave.send_signal(2)
        log, _ = slave.communicate(timeout=20)
    assert slave.returncode == 0, log
    got = [round(m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, 3) for m in health]
    assert got == [0.0, 0.05, 0.1, 0.15, 0.2, 0.25]           # the run's frames, each once, in order
    messages = [st.message for _, arr in diags for st in arr.status]
    assert any("frames out of order" in m and "99,999.9 s after the last" in m for m in messages), messages
    assert "a repeated frame" in log and "0.050 s before the last one" in log   # (one WARN a second on /diagnostics)
    assert any("node paused" in m for m in messages), messages
    assert not any("stale input" in st.message for t, arr in diags for st in arr.status if t < t_stop), messages
    assert log.count("not estimated") == 4


@pytest.mark.slow
def test_bag_of_a_killed_recorder_is_still_readable(tmp_path, ros_domain_id, stop_all):
    import signal

    from mcap_ros2.decoder import DecoderFactory

    from turboshaft.ros.bag import read_partial
    from turboshaft.ros.environment import ros_child_env

    env = ros_child_env(ros_domain_id, extra={"ROS_LOG_DIR": str(tmp_path)})
    bag = tmp_path / "killed.mcap"
    py = [sys.executable, "-m"]
    rec = subprocess.Popen(py + ["turboshaft.ros.recorder", str(bag)], env=env)
    slave = subprocess.Popen(py + ["turboshaft.ros.slave"], env=env)
    host = subprocess.Popen(py + ["turboshaft.ros.host", "--ros-args", "-p", "scenario:=fig7", "-p", "rtf:=0.0",
                                  "-p", "wait_subscribers:=2"], env=env)
    try:
        deadline = time.monotonic() + 60
        while (not bag.exists() or bag.stat().st_size < 150_000) and time.monotonic() < deadline:
            time.sleep(0.2)
        rec.send_signal(signal.SIGKILL)
        rec.wait(timeout=10)
    finally:
        stop_all((host, slave, rec))
    assert rec.returncode == -signal.SIGKILL
    decoded = []
    for topic, schema, record in read_partial(str(bag)):
        if topic == "/engine/measurements":
            decoded.append(DecoderFactory().decoder_for("cdr", schema)(record.data))
    assert len(decoded) > 50
    assert 80.0 < decoded[0].ng_pct < 100.0 and decoded[0].header.stamp.sec == 0

    # the killed recorder's bag is not finalized: rosbags and mcap's own reader refuse it ...
    from mcap.reader import make_reader
    from rosbags.highlevel import AnyReader

    from turboshaft.ros.bag import is_finalized, recover

    assert not is_finalized(bag)
    # ... and `turboshaft bag recover` rewrites it as one they read, every complete message kept
    fixed = tmp_path / "fixed.mcap"
    r = subprocess.run([sys.executable, "-m", "turboshaft.cli", "bag", "recover", str(bag), str(fixed)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert is_finalized(fixed)
    partial_counts = {}
    for topic, _s, _r in read_partial(str(bag)):
        partial_counts[topic] = partial_counts.get(topic, 0) + 1
    with AnyReader([fixed]) as reader:
        counts = {}
        for conn, _t, raw in reader.messages():
            counts[conn.topic] = counts.get(conn.topic, 0) + 1
            if conn.topic == "/engine/measurements" and counts[conn.topic] == 1:
                assert reader.deserialize(raw, conn.msgtype).header.stamp.sec == 0
    assert counts == partial_counts
    with open(fixed, "rb") as f:
        assert make_reader(f, validate_crcs=True).get_summary().statistics.message_count == sum(counts.values())
    with pytest.raises(Exception):
        recover(bag, bag)                                  # never over its own input


@pytest.mark.slow
def test_offline_replay_reproduces_the_live_estimates(tmp_path, ros_domain_id, recorded_bag):
    from turboshaft.ros.replay import offline

    bag, live, frames = recorded_bag["file"], recorded_bag["results"], recorded_bag["frames"]
    counts = offline(str(bag), str(tmp_path / "offline.mcap"), log=lambda *a: None)
    again = results_from_bag(str(tmp_path / "offline.mcap"))
    assert counts["frames"] == frames and again["frames_estimate"] == frames
    for k in ("d_com", "d_gas", "d_pow"):
        assert again["D_est"][k] == pytest.approx(live["D_est"][k], abs=1e-12)
    # live replay: nobody listening is said and exits 3; in lockstep a live slave answers every frame
    from turboshaft.ros.environment import ros_child_env

    env = ros_child_env(ros_domain_id, extra={"ROS_LOG_DIR": str(tmp_path)})
    alone = subprocess.run([sys.executable, "-m", "turboshaft.cli", "replay", str(bag), "--rtf", "50"], env=env,
                           capture_output=True, text=True, timeout=120)
    assert alone.returncode == 3 and "nobody subscribed" in alone.stdout + alone.stderr
    slave = subprocess.Popen([sys.executable, "-m", "turboshaft.ros.slave"], env=env, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
    try:
        rep = subprocess.run([sys.executable, "-m", "turboshaft.cli", "replay", str(bag), "--rtf", "0"], env=env,
                             capture_output=True, text=True, timeout=300)
    finally:
        slave.send_signal(2)
        slave.wait(timeout=20)
    assert rep.returncode == 0, rep.stdout + rep.stderr
    assert f"published {frames} measurement frames" in rep.stdout, rep.stdout
    assert f"{frames} answered, 0 not" in rep.stdout, rep.stdout


@pytest.mark.slow
def test_bench_ros_reports_latency_rate_and_memory(ros_domain_id):
    from turboshaft.bench.ros import run

    # the test's own domain: a random free one can be taken by another worker's graph after the probe;
    # one round of the two slaves (the command alternates two: the same figures, twice the graphs)
    r = run(n_frames=60, log=lambda *a: None, domain_id=ros_domain_id, rounds=1)
    assert r["frames_lost"] == 0 and r["latency_ms"]["frames"] == 40
    assert 0 < r["latency_ms"]["median"] <= r["latency_ms"]["p99"]
    assert r["lockstep_frames_per_s"] > 0 and r["baseline_frames_per_s"] > 0
    assert r["latency_ratio_to_baseline"] > 0 and r["baseline_method"] == "mrr-level"
    assert all(v > 10 for v in r["graph_peak_rss_mib"].values())


@pytest.mark.slow
def test_slave_killed_and_restarted_resumes_estimating(tmp_path, ros_domain_id, stop_all):
    import signal

    from turboshaft.ros.environment import ros_child_env
    from turboshaft.ros.results import read_topics

    env = ros_child_env(ros_domain_id, extra={"ROS_LOG_DIR": str(tmp_path)})
    py = [sys.executable, "-m"]
    bag = tmp_path / "restart.mcap"
    rec = subprocess.Popen(py + ["turboshaft.ros.recorder", str(bag)], env=env)
    slave = subprocess.Popen(py + ["turboshaft.ros.slave"], env=env)
    host = subprocess.Popen(py + ["turboshaft.ros.host", "--ros-args", "-p", "scenario:=table3_2", "-p", "rtf:=2.0",
                                  "-p", "wait_subscribers:=2"], env=env, stderr=subprocess.PIPE, text=True)
    procs = [rec, slave, host]
    try:
        # timed from the run's start, not the processes': on a busy machine the graph took 6 s to
        # come up, the host began with the second slave and the outage fell before the first frame;
        # and at rtf 2 the second slave has 17 s of wall time to come up (a busy machine took 6 s)
        assert any(FIRST_FRAME_MARK in line for line in host.stderr), "the host never started its run"
        threading.Thread(target=host.stderr.read, daemon=True).start()     # the rest of its log, drained
        time.sleep(3.0)                       # into the run: some 6 s of its 40 at rtf 2
        slave.send_signal(signal.SIGKILL)
        slave.wait(timeout=10)
        time.sleep(1.0)
        slave2 = subprocess.Popen(py + ["turboshaft.ros.slave"], env=env)
        procs.append(slave2)
        host.wait(timeout=120)
        time.sleep(0.5)
    finally:
        stop_all(procs)
    assert host.returncode == 0
    msgs = read_topics(str(bag), ["/adaptive/health", "/engine/state"])
    stamps = sorted({m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in msgs["/adaptive/health"]})
    t_end = max(m.header.stamp.sec for m in msgs["/engine/state"])
    assert t_end >= 39
    assert stamps and stamps[-1] >= 39.9            # the new slave estimated the last frames
    gaps = [b - a for a, b in zip(stamps, stamps[1:])]
    assert max(gaps) > 0.5                          # the outage is visible
    late = [m for m in msgs["/adaptive/health"] if m.header.stamp.sec >= 35]
    assert abs(sum(m.health.d_com for m in late) / len(late) + 0.03) < 0.002


@pytest.mark.slow
def test_parameters_change_the_running_plant_and_bad_values_are_refused(tmp_path, ros_domain_id):
    import signal

    import rclpy
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient
    from turboshaft_interfaces.msg import EngineMeasurements, EngineState

    from turboshaft.ros import qos
    from turboshaft.ros.environment import ros_child_env

    env = ros_child_env(ros_domain_id, extra={"ROS_LOG_DIR": str(tmp_path)})
    host = subprocess.Popen([sys.executable, "-m", "turboshaft.ros.host", "--ros-args", "-p", "scenario:=fig6",
                             "-p", "rtf:=2.0", "-p", "wait_subscribers:=0"], env=env)
    rclpy.init(domain_id=ros_domain_id)
    node = rclpy.create_node("param_tester")
    states = []
    node.create_subscription(EngineState, "/engine/state", lambda m: states.append(m), qos.FRAMES)
    client = AsyncParameterClient(node, "engine_plant")
    try:
        assert client.wait_for_services(timeout_sec=30.0)

        def set_(params):
            fut = client.set_parameters(params)
            rclpy.spin_until_future_complete(node, fut, timeout_sec=10.0)
            return fut.result().results

        bad = set_([Parameter("health.d_gas", value=-0.5)])          # the descriptor's range refuses it
        assert not bad[0].successful and "health.d_gas" in bad[0].reason and "range" in bad[0].reason
        for name in ("rtf", "condition.altitude", "health.d_com"):    # NaN was accepted and killed the host
            bad = set_([Parameter(name, value=float("nan"))])
            assert not bad[0].successful, name
        for name, value, words in (("condition.mass", 0.0, "range"), ("condition.mass", 20000.0, "range"),
                                   ("condition.delta_T", 60.0, "range")):
            bad = set_([Parameter(name, value=value)])
            assert not bad[0].successful and name in bad[0].reason and words in bad[0].reason, (name, value)
        # d_gas_flow: a health parameter fig6's event at 5 s does not set (it sets the paper's three)
        ok = set_([Parameter("health.d_gas_flow", value=-0.02), Parameter("condition.speed", value=20.0),
                   Parameter("condition.mass", value=7500.0), Parameter("condition.delta_T", value=4.0)])
        assert all(r.successful for r in ok)

        def arrived(m):
            return (m.health.d_gas_flow == -0.02 and m.forward_speed == 20.0 and m.gross_mass == 7500.0
                    and m.delta_t == 4.0)           # each flown to at its rate (CONDITION_RATES): 8-11 s simulated

        end = time.monotonic() + 10
        while time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.1)
            if states and arrived(states[-1]):
                break
        assert arrived(states[-1])
        # a sensor fault through its parameter: the monitoring channel biased, the truth says so
        meas = []
        node.create_subscription(EngineMeasurements, "/engine/measurements", lambda m: meas.append(m), qos.FRAMES)
        assert set_([Parameter("fault.T45.bias", value=5.0)])[0].successful
        for name, value in (("fault.T45.bias", 1e6), ("fault.T45.stuck", 2.0), ("fault.T45.noise", -1.0)):
            bad = set_([Parameter(name, value=value)])
            assert not bad[0].successful and name in bad[0].reason, (name, value)
        end = time.monotonic() + 10
        while time.monotonic() < end and not (states and states[-1].sensor_faults):
            rclpy.spin_once(node, timeout_sec=0.1)
        assert states[-1].sensor_faults[0].startswith("T45 bias +5 K since")
        since = states[-1].header.stamp
        end = time.monotonic() + 10
        while time.monotonic() < end and len([m for m in meas if _after(m, since)]) < 30:
            rclpy.spin_once(node, timeout_sec=0.1)
        truth = {(s.header.stamp.sec, s.header.stamp.nanosec): s.t45 for s in states}
        d = [m.t45 - truth[k] for m in meas if _after(m, since)
             for k in [(m.header.stamp.sec, m.header.stamp.nanosec)] if k in truth]
        assert len(d) >= 20 and abs(sum(d) / len(d) - 5.0) < 0.8        # 1 K of noise a frame
        assert set_([Parameter("fault.T45.stuck", value=1.0)])[0].successful      # one fault a channel
        fut = client.get_parameters(["fault.T45.bias", "fault.T45.stuck"])
        rclpy.spin_until_future_complete(node, fut, timeout_sec=10.0)
        assert [v.double_value for v in fut.result().values] == [0.0, 1.0]
        assert set_([Parameter("fault.T45.stuck", value=0.0)])[0].successful
        # the health parameters tell what is in force: fig6's event set D_com = -0.03 at t = 5 s
        end = time.monotonic() + 15
        while time.monotonic() < end and (not states or states[-1].header.stamp.sec < 7):
            rclpy.spin_once(node, timeout_sec=0.1)
        fut = client.get_parameters(["health.d_com", "health.d_gas"])
        rclpy.spin_until_future_complete(node, fut, timeout_sec=10.0)
        d_com, d_gas = (v.double_value for v in fut.result().values)
        assert d_com == states[-1].health.d_com == -0.03 and d_gas == states[-1].health.d_gas
        # a warmer day: the inlet is 4 K warmer than ISA at sea level (no ram rise at 20 m/s beyond 0.2 K)
        assert states[-1].t2 == pytest.approx(288.15 + 4.0, abs=0.5)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        host.send_signal(signal.SIGINT)
        host.wait(timeout=20)


def _after(msg, stamp) -> bool:
    return (msg.header.stamp.sec, msg.header.stamp.nanosec) > (stamp.sec, stamp.nanosec)


@pytest.mark.slow
def test_rosbag2_directory_layout_reads_with_the_rosbag2_reader(tmp_path, recorded_bag):
    from rosbags.rosbag2 import Reader

    bag_dir, frames = recorded_bag["folder"], recorded_bag["frames"]   # launch --record short: rosbag2's layout
    assert (bag_dir / "metadata.yaml").is_file() and (bag_dir / "short_0.mcap").is_file()
    with Reader(bag_dir) as reader:        # reads metadata.yaml, then the MCAP storage
        counts = {c.topic: c.msgcount for c in reader.connections}
        assert counts["/engine/measurements"] == frames and counts["/adaptive/health"] == frames
        assert reader.message_count == sum(counts.values())
    # the project's own bag tools take the folder as they take a file (they said "no bag at")
    info = subprocess.run([sys.executable, "-m", "turboshaft.cli", "bag", "info", str(bag_dir)], capture_output=True,
                          text=True, timeout=120)
    assert info.returncode == 0 and "finalized" in info.stdout and f"{frames} messages" in info.stdout, info.stdout
    again = tmp_path / "again.mcap"
    rep = subprocess.run([sys.executable, "-m", "turboshaft.cli", "replay", str(bag_dir), "--offline", "--out",
                          str(again)], capture_output=True, text=True, timeout=300)
    assert rep.returncode == 0 and again.is_file(), rep.stderr
