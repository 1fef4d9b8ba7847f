"""``launch --only``: one node alone for a partner started elsewhere — a slave that a live
replay and then a host each feed (both answered in lockstep, every frame), on the domain the
slave took; what cannot be asked of one node is refused."""

from __future__ import annotations

import signal
import subprocess
import sys
import threading
import time

import pytest

# its module fixtures built once, on one worker (make test runs with --dist loadgroup)
pytestmark = [pytest.mark.ros, pytest.mark.slow, pytest.mark.xdist_group("only_roles")]


def cli(*args, timeout=300):
    return subprocess.run([sys.executable, "-m", "turboshaft.cli", *args], capture_output=True, text=True,
                          timeout=timeout)


def test_a_slave_alone_answers_a_replay_and_then_a_host(recorded_bag, ros_domain_id, tmp_path, stop_all):
    slave = subprocess.Popen([sys.executable, "-m", "turboshaft.cli", "launch", "--only", "slave", "--domain-id",
                              str(ros_domain_id)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines: list[str] = []
    reader = threading.Thread(target=lambda: lines.extend(slave.stdout), daemon=True)
    reader.start()
    try:
        deadline = time.monotonic() + 90.0   # the domain probe, then the node's start
        while not any("ready" in ln for ln in lines) and time.monotonic() < deadline and slave.poll() is None:
            time.sleep(0.2)
        time.sleep(1.0)                      # subscribed 0.1 s after it is ready
        assert slave.poll() is None and any("ready" in ln for ln in lines), lines
        r = cli("replay", str(recorded_bag["file"]), "--rtf", "0", "--domain-id", str(ros_domain_id))
        assert r.returncode == 0, (r.stdout, r.stderr)
        n = recorded_bag["frames"]
        assert f"{n} answered, 0 not within" in r.stdout
        (tmp_path / "short.toml").write_text("duration = 4.0\n")
        h = cli("launch", "--only", "host", "--domain-id", str(ros_domain_id), "--scenario",
                str(tmp_path / "short.toml"))
        assert h.returncode == 0, (h.stdout, h.stderr)
        assert "scenario done: 80 frames" in h.stdout + h.stderr
    finally:
        slave.send_signal(signal.SIGINT)
        slave.wait(timeout=30)
        stop_all([slave])
        reader.join(timeout=10)
    out = "".join(lines)
    assert slave.returncode == 0, out
    assert f"ROS_DOMAIN_ID={ros_domain_id}" in out and "taken as a new run" in out


def test_only_refuses_what_needs_the_graph():
    r = cli("launch", "--only", "slave", "--record", "bags/x.mcap", timeout=60)
    assert r.returncode == 2 and "--only runs one node without a recorder" in r.stderr
    r = cli("launch", "--only", "host", "--scenario", "no_such_flight", "--domain-id", "5", timeout=60)
    assert r.returncode == 2 and "no_such_flight" in r.stderr
