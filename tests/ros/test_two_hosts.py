"""Host and slave on two "computers": network namespaces joined by a veth pair."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time

import pytest

from turboshaft.ros.environment import ros_child_env
from turboshaft.ros.results import results_from_bag

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def _ip(*args):
    return subprocess.run(["ip", *args], capture_output=True, text=True, timeout=20)


def _netns_allowed() -> str | None:
    if shutil.which("ip") is None:
        return "no ip command (iproute2)"
    probe = f"tsprobe{os.getpid()}"
    r = _ip("netns", "add", probe)
    if r.returncode != 0:
        return f"ip netns not permitted here: {r.stderr.strip()}"
    _ip("netns", "del", probe)
    return None


@pytest.fixture
def two_hosts():
    reason = _netns_allowed()
    if reason:
        pytest.skip(reason)
    tag = f"{os.getpid() % 100000}"
    ns = (f"tsa{tag}", f"tsb{tag}")
    veth = (f"tva{tag}", f"tvb{tag}")
    sub = 200 + os.getpid() % 50
    addr = (f"10.{sub}.0.1", f"10.{sub}.0.2")
    try:
        for n in ns:
            assert _ip("netns", "add", n).returncode == 0
        assert _ip("link", "add", veth[0], "type", "veth", "peer", "name", veth[1]).returncode == 0
        for n, v, a in zip(ns, veth, addr):
            _ip("link", "set", v, "netns", n)
            _ip("-n", n, "addr", "add", f"{a}/24", "dev", v)
            _ip("-n", n, "link", "set", "lo", "up")
            _ip("-n", n, "link", "set", v, "up")
        yield ns, addr
    finally:
        for n in ns:
            _ip("netns", "del", n)


def test_fig7_across_a_veth_link(two_hosts, tmp_path, ros_domain_id, stop_all):
    (ns_a, ns_b), (ip_a, ip_b) = two_hosts
    base = ros_child_env(ros_domain_id, localhost_only=False, extra={"ROS_LOG_DIR": str(tmp_path)})
    env_a = {**base, "ROS_STATIC_PEERS": ip_b}
    env_b = {**base, "ROS_STATIC_PEERS": ip_a}
    bag = tmp_path / "two_hosts.mcap"

    def start(ns, env, *args):
        return subprocess.Popen(["ip", "netns", "exec", ns, "env", "-i",
                                 *[f"{k}={v}" for k, v in env.items()], sys.executable, "-m", *args],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    slave = start(ns_b, env_b, "turboshaft.ros.slave", "--ros-args", "-p", "wait_subscribers:=2")
    rec = start(ns_a, env_a, "turboshaft.ros.recorder", str(bag))
    host = start(ns_a, env_a, "turboshaft.ros.host", "--ros-args", "-p", "scenario:=fig7", "-p", "rtf:=0.0",
                 "-p", "wait_subscribers:=2")
    try:
        host.wait(timeout=240)
        time.sleep(0.5)
    finally:
        stop_all((rec, slave, host))
    assert host.returncode == 0
    r = results_from_bag(str(bag))
    assert r["frames_state"] == 801 and r["frames_estimate"] == 801    # the estimates crossed the link
    assert r["E1_max_pct"] <= 6.0 and r["E2_max_pct"] <= 1.0
