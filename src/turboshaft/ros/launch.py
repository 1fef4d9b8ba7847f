"""``turboshaft launch``: host, slave and recorder as separate OS processes, with a clean
environment each, on a private ROS_DOMAIN_ID; Ctrl-C/SIGTERM are forwarded; they are stopped
in order (host done -> recorder and slave interrupted), their exit codes reported, and the
result table (true against estimated health, SMC, HPP over the last 5 s) printed from the bag.
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

from turboshaft.ros.environment import ros_child_env


def rss_mib(pid: int) -> float:
    """Resident memory of a process [MiB] from /proc (NaN where unavailable)."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return float("nan")


def _start(module: str, args: list[str], env: dict, log_dir: Path, name: str) -> subprocess.Popen:
    out = open(log_dir / f"{name}.log", "w")
    return subprocess.Popen([sys.executable, "-m", module, *args], env=env, stdout=out, stderr=subprocess.STDOUT)


def run(scenario: str = "fig7", record: str | None = None, rtf: float = 0.0, domain_id: int | None = None,
        seed: int = 0, log_dir: str | None = None, timeout: float = 600.0, method: str = "mrr", log=print) -> dict:
    domain_id = random.randint(10, 99) if domain_id is None else domain_id
    logs = Path(log_dir or os.environ.get("ROS_LOG_DIR") or "build/ros_log") / f"launch-{os.getpid()}"
    logs.mkdir(parents=True, exist_ok=True)
    env = ros_child_env(domain_id, extra={"ROS_LOG_DIR": str(logs)})
    procs: dict[str, subprocess.Popen] = {}
    stopping = {"flag": False}

    def forward(signum, _frame):
        stopping["flag"] = True
        for p in procs.values():
            if p.poll() is None:
                p.send_signal(signal.SIGINT)

    old = {s: signal.signal(s, forward) for s in (signal.SIGINT, signal.SIGTERM)}
    t0 = time.monotonic()
    try:
        procs["slave"] = _start("turboshaft.ros.slave", ["--ros-args", "-p", f"wait_subscribers:={2 if record else 1}",
                                                         "-p", f"method:={method}"], env, logs, "slave")
        waiters = 1
        if record:
            procs["recorder"] = _start("turboshaft.ros.recorder", [record], env, logs, "recorder")
            waiters += 1
        procs["host"] = _start("turboshaft.ros.host", ["--ros-args", "-p", f"scenario:={scenario}", "-p",
                                                       f"rtf:={float(rtf)}", "-p", f"seed:={seed}", "-p",
                                                       f"wait_subscribers:={waiters}"], env, logs, "host")
        log(f"launched host, slave{', recorder' if record else ''} on ROS_DOMAIN_ID={domain_id} (logs in {logs})")
        peak = {n: 0.0 for n in procs}
        end = time.monotonic() + timeout
        while procs["host"].poll() is None and time.monotonic() < end:
            for n, p in procs.items():
                peak[n] = max(peak[n], rss_mib(p.pid) if p.poll() is None else 0.0)
            time.sleep(0.2)
        if procs["host"].poll() is None:
            log(f"host still running after {timeout:.0f} s: stopping everything")
            procs["host"].send_signal(signal.SIGINT)
        time.sleep(0.5)  # the last messages reach the recorder
        for name in ("recorder", "slave", "host"):
            p = procs.get(name)
            if p is not None and p.poll() is None:
                p.send_signal(signal.SIGINT)
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        for p in procs.values():
            if p.poll() is None:
                p.kill()
                p.wait()
    codes = {n: p.returncode for n, p in procs.items()}
    log("exit codes: " + ", ".join(f"{n} {c}" for n, c in codes.items()))
    out = {"domain_id": domain_id, "exit_codes": codes, "wall_s": time.monotonic() - t0, "logs": str(logs),
           "interrupted": stopping["flag"], "peak_rss_mib": peak}
    if record:
        from turboshaft.ros.results import results_from_bag

        path = Path(record)
        if path.is_dir():                       # a rosbag2 bag directory
            path = path / f"{path.name}_0.mcap"
        if path.is_file():
            out["results"] = results_from_bag(str(path))
    return out
