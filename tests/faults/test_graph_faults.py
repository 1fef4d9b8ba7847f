"""A graph never shares its domain, and the launcher notices a dead node."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from turboshaft.ros.domain import DomainError, choose_domain, nodes_on, validate
from turboshaft.ros.environment import ros_child_env

pytestmark = pytest.mark.ros


def test_domain_ids_are_validated():
    assert validate(5) == 5 and validate(" 42 ") == 42
    for bad in (150, -1, "abc", 3.5, True, None):
        with pytest.raises(DomainError, match="ROS_DOMAIN_ID must be"):
            validate(bad)


def test_an_automatic_pick_takes_its_range_from_the_environment(monkeypatch):
    from turboshaft.ros import domain

    monkeypatch.delenv("ROS_DOMAIN_ID", raising=False)
    monkeypatch.setenv("TURBOSHAFT_DOMAIN_RANGE", " 93-95 ")
    assert domain.auto_range() == (93, 95)
    monkeypatch.setattr(domain, "nodes_on", lambda d, *a, **k: [] if d == 95 else ["/busy"])
    assert all(choose_domain(None, log=lambda *a: None, tries=200) == 95 for _ in range(3))
    for bad, words in (("93", "must be LO-HI"), ("a-b", "must be LO-HI"), ("90-150", "0-101"), ("95-93", "above")):
        monkeypatch.setenv("TURBOSHAFT_DOMAIN_RANGE", bad)
        with pytest.raises(DomainError, match=words):
            domain.auto_range()
    monkeypatch.delenv("TURBOSHAFT_DOMAIN_RANGE")
    assert domain.auto_range() == domain.AUTO_RANGE


def _pids_on_domain(domain_id: int, module: str) -> list[int]:
    pids = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            cmd = (d / "cmdline").read_bytes().split(b"\0")
            env = (d / "environ").read_bytes().split(b"\0")
        except OSError:
            continue
        if module.encode() in cmd and f"ROS_DOMAIN_ID={domain_id}".encode() in env:
            pids.append(int(d.name))
    return pids


@pytest.fixture
def occupied(ros_domain_id, tmp_path):
    """A slave node of this project running alone on the test's domain."""
    env = ros_child_env(ros_domain_id, extra={"ROS_LOG_DIR": str(tmp_path)})
    p = subprocess.Popen([sys.executable, "-m", "turboshaft.ros.slave"], env=env, stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 30
        while not nodes_on(ros_domain_id, 1.0, probes=3):
            assert time.monotonic() < deadline, "the slave did not come up"
        yield ros_domain_id
    finally:
        p.send_signal(signal.SIGINT)
        try:
            p.wait(timeout=10)
        except subprocess.TimeoutExpired:
            p.kill()


@pytest.mark.slow
def test_a_domain_in_use_is_refused_and_named(occupied, tmp_path, monkeypatch):
    """Two launches on one domain mixed their data silently (E1 45 %, both exit 0): now the
    second is refused before it starts anything — asked for, or from ROS_DOMAIN_ID — with the
    nodes it found, and the command exits non-zero."""
    with pytest.raises(DomainError, match=f"ROS_DOMAIN_ID={occupied} .*is in use: (/adaptive_model|1 node)"):
        choose_domain(occupied)
    monkeypatch.setenv("ROS_DOMAIN_ID", str(occupied))
    with pytest.raises(DomainError, match="ROS_DOMAIN_ID from the environment"):
        choose_domain(None)
    env = {**os.environ, "ROS_LOG_DIR": str(tmp_path)}
    r = subprocess.run([sys.executable, "-m", "turboshaft.cli", "launch", "--scenario", "table3_2"], env=env,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 6 and "in use" in r.stderr                # named, or "names not announced yet"
    monkeypatch.delenv("ROS_DOMAIN_ID")
    free = choose_domain(None)                                  # an automatic pick is verified free
    assert free != occupied


@pytest.mark.slow
def test_a_killed_slave_stops_the_graph_with_a_named_failure(ros_domain_id, tmp_path):
    """SIGKILL the slave in the middle of a wall-clock run: the launcher stops host and
    recorder within seconds (the host crawled for 600 s before) and exits 3, naming it."""
    env = {**os.environ, "ROS_LOG_DIR": str(tmp_path)}
    env.pop("ROS_DOMAIN_ID", None)
    bag = tmp_path / "cut.mcap"
    launcher = subprocess.Popen([sys.executable, "-m", "turboshaft.cli", "launch", "--scenario", "fig7", "--rtf", "1",
                                 "--domain-id", str(ros_domain_id), "--record", str(bag)], env=env,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not (bag.exists() and bag.stat().st_size > 20_000):   # the run is under way
            assert time.monotonic() < deadline and launcher.poll() is None, launcher.communicate()
            time.sleep(0.2)
        slaves = _pids_on_domain(ros_domain_id, "turboshaft.ros.slave")
        assert len(slaves) == 1
        os.kill(slaves[0], signal.SIGKILL)
        t_kill = time.monotonic()
        out, err = launcher.communicate(timeout=60)
        stopped_after = time.monotonic() - t_kill
    finally:
        if launcher.poll() is None:
            launcher.kill()
    assert launcher.returncode == 3, (out, err)
    assert "slave exited with code -9" in err
    assert stopped_after < 15.0                               # not the 40 s run, not the 600 s cap
    assert not _pids_on_domain(ros_domain_id, "turboshaft.ros.host")


@pytest.mark.slow
def test_nodes_die_with_a_killed_launcher_and_the_bag_is_finalized(ros_domain_id, tmp_path):
    """SIGKILL the launcher itself: slave, recorder and host used to keep running with the bag
    unfinalized; now each gets SIGINT from the kernel (PR_SET_PDEATHSIG) and stops, and the
    recorder finishes its bag."""
    from turboshaft.ros.bag import is_finalized

    env = {**os.environ, "ROS_LOG_DIR": str(tmp_path)}
    env.pop("ROS_DOMAIN_ID", None)
    bag = tmp_path / "orphan.mcap"
    launcher = subprocess.Popen([sys.executable, "-m", "turboshaft.cli", "launch", "--scenario", "fig7", "--rtf", "1",
                                 "--domain-id", str(ros_domain_id), "--record", str(bag)], env=env,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while not (bag.exists() and bag.stat().st_size > 20_000):
        assert time.monotonic() < deadline and launcher.poll() is None
        time.sleep(0.2)
    os.kill(launcher.pid, signal.SIGKILL)
    launcher.wait(timeout=10)
    deadline = time.monotonic() + 20
    left = None
    while time.monotonic() < deadline:
        left = [m for m in ("turboshaft.ros.host", "turboshaft.ros.slave", "turboshaft.ros.recorder")
                if _pids_on_domain(ros_domain_id, m)]
        if not left:
            break
        time.sleep(0.2)
    assert not left, f"still running after the launcher died: {left}"
    assert is_finalized(bag)


@pytest.mark.slow
def test_a_slow_recorder_loses_no_frame_in_lockstep(ros_domain_id, tmp_path):
    """A recorder that needs 3 ms per message (a slow disk) used to fall more than the writers'
    100-frame history behind a lockstep host and lose frames silently (785 of 801, exit 0); the
    host now stays within 20 frames of the recorder's progress: every frame of every topic is in
    the bag."""
    from turboshaft.ros.launch import run as launch

    bag = tmp_path / "slow.mcap"
    out = launch("table3_2", str(bag), 0.0, domain_id=ros_domain_id, log_dir=str(tmp_path), log=lambda *a: None,
                 timeout=300, recorder_args=("--delay-ms", "3"))
    assert out["status"] == "ok", out.get("reason")
    r = out["results"]
    assert r["frames_state"] == 801 and r["frames_estimate"] == 801 and r["missing_estimates"] == 0
    assert out["wall_s"] > 801 * 5 * 0.003                   # the host did wait for the recorder


@pytest.mark.slow
def test_hidden_nodes_do_not_make_a_domain_busy(ros_domain_id, tmp_path):
    """Any ros2 command leaves a hidden node on the domain (`/_ros2cli_daemon_...`, `/_ros2cli_NNN`,
    here one that subscribes to a project topic as `ros2 topic echo` does): ROS hides names that
    begin with an underscore, and the domain check ignores them (it refused with exit 6)."""
    code = ("import rclpy, time\n"
            "from std_msgs.msg import UInt64\n"
            f"rclpy.init(domain_id={ros_domain_id})\n"
            "n = rclpy.create_node('_ros2cli_daemon_test')\n"
            "n.create_subscription(UInt64, '/adaptive/health_probe', lambda m: None, 10)\n"
            "end = time.monotonic() + 25\n"
            "while time.monotonic() < end:\n"
            "    rclpy.spin_once(n, timeout_sec=0.1)\n")
    env = ros_child_env(ros_domain_id, extra={"ROS_LOG_DIR": str(tmp_path)})
    p = subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        time.sleep(3.0)
        assert p.poll() is None, p.stderr.read()
        assert nodes_on(ros_domain_id, 2.0, probes=2) == []
        assert choose_domain(ros_domain_id) == ros_domain_id
    finally:
        p.kill()
        p.wait(timeout=10)


def _cpu_seconds(pid: int) -> float:
    """The processor time [s] (user and system) a running process has used so far (Linux's /proc)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def test_the_slave_never_trains_starts_fast_cold_and_names_the_command_for_a_missing_baseline(ros_domain_id, tmp_path):
    """The slave imported the training layer and could solve the 121 x 64 grid inside its
    start-up. Now, with an empty cache: mrr is ready on under 3 s of the processor (1.7 s here,
    1.5 s of wall time on an idle machine; its wall time on a busy one is the other processes',
    3.8 s once with three test workers on two cores, so the work is what is bounded); a baseline
    without its model file refuses at once (exit 2) with the command that makes it, and nothing
    is trained."""
    cache = tmp_path / "cache"
    env = ros_child_env(ros_domain_id, extra={"ROS_LOG_DIR": str(tmp_path), "TURBOSHAFT_CACHE": str(cache)})
    t0 = time.monotonic()
    p = subprocess.Popen([sys.executable, "-m", "turboshaft.ros.slave"], env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True)
    try:
        for line in p.stdout:
            if "ready" in line:
                break
        cpu, ready = _cpu_seconds(p.pid), time.monotonic() - t0
    finally:
        p.send_signal(signal.SIGINT)
        p.communicate(timeout=20)
    assert cpu < 3.0 and ready < 30.0, (cpu, ready)
    r = subprocess.run([sys.executable, "-m", "turboshaft.ros.slave", "--ros-args", "-p", "method:=rr"], env=env,
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "turboshaft train --baselines rr" in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert not any(cache.glob("grid-*")) and not any(cache.glob("estimator-*"))


def test_a_signal_during_the_domain_probe_leaves_no_record_folder(tmp_path):
    """Issue 33 (13): SIGTERM while ``launch`` probed for a free domain (2-3 s) left the empty
    --record folder it had made; the folder is made once the domain is chosen."""
    record = tmp_path / "sub" / "x.mcap"
    p = subprocess.Popen([sys.executable, "-c",
                          "import sys, time\n"
                          "from turboshaft.ros import domain\n"
                          "real = domain.choose_domain\n"
                          "def slow(*a, **k):\n"
                          "    print('probing', flush=True); time.sleep(30); return real(*a, **k)\n"
                          "import turboshaft.ros.launch as launch\n"
                          "launch.choose_domain = slow\n"
                          f"launch.run('fig7', {str(record)!r})\n"],
                         stdout=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "probing"
        p.send_signal(signal.SIGTERM)
        p.wait(timeout=10)
    finally:
        if p.poll() is None:
            p.kill()
    assert not (tmp_path / "sub").exists()
