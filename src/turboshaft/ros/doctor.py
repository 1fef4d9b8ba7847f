"""``turboshaft doctor``: check that rclpy, the interface package and two-process DDS work here."""

from __future__ import annotations

import json
import subprocess
import sys
import time

from turboshaft.ros.environment import ros_child_env
from turboshaft.ros.smoke import FIELDS, frame_values


def exchange(count: int = 5, timeout: float = 30.0, domain_id: int | None = None, seed: int = 0) -> dict:
    """Publish ``count`` EngineMeasurements frames from one OS process to another.

    Returns a report with the frames received, whether they equal what was sent, and the
    wall time. Raises ``RuntimeError`` with both processes' output when a side fails.
    """
    from turboshaft.ros.domain import choose_domain

    domain_id = choose_domain(domain_id, log=lambda *a: None)
    env = ros_child_env(domain_id)
    cmd = [sys.executable, "-m", "turboshaft.ros.smoke"]
    opts = ["--count", str(count), "--timeout", str(timeout)]
    t0 = time.monotonic()
    sub = subprocess.Popen(cmd + ["sub", *opts], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    pub = subprocess.Popen(cmd + ["pub", *opts, "--seed", str(seed)], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        sub_out, sub_err = sub.communicate(timeout=timeout + 15)
        pub_out, pub_err = pub.communicate(timeout=15)
    finally:
        for p in (sub, pub):
            if p.poll() is None:
                p.kill()
                p.wait()
    elapsed = time.monotonic() - t0
    rows = [json.loads(line) for line in sub_out.splitlines() if line.startswith("{")]
    if sub.returncode != 0 or pub.returncode != 0:
        raise RuntimeError(
            f"two-process exchange failed on ROS_DOMAIN_ID={domain_id}: subscriber exit {sub.returncode}, "
            f"publisher exit {pub.returncode}, {len(rows)}/{count} frames received.\n"
            f"subscriber stderr:\n{sub_err}\npublisher stderr:\n{pub_err}"
        )
    sent = [frame_values(seed, i) for i in range(count)]
    got = [{k: r[k] for k in FIELDS} for r in rows[:count]]
    return {"domain_id": domain_id, "frames": rows, "match": got == sent, "seconds": elapsed}


def run(args) -> int:
    checks = []

    def check(name, fn):
        try:
            detail = fn()
            checks.append((name, True, detail))
        except Exception as exc:  # the doctor reports every failure and goes on
            checks.append((name, False, f"{type(exc).__name__}: {exc}"))

    def _numpy():
        import numpy
        import scipy

        return f"numpy {numpy.__version__}, scipy {scipy.__version__}"

    def _rclpy():
        out = subprocess.run(
            [sys.executable, "-c", "import rclpy, rclpy.serialization; print(rclpy.__file__)"],
            env=ros_child_env(), capture_output=True, text=True, timeout=60,
        )
        if out.returncode:
            raise RuntimeError(out.stderr.strip().splitlines()[-1] if out.stderr else "import failed")
        return out.stdout.strip()

    def _interfaces():
        code = (
            "from turboshaft_interfaces.msg import EngineMeasurements, EngineState, HealthEstimate, AdaptiveOutput;"
            "print('EngineMeasurements, EngineState, HealthEstimate, AdaptiveOutput')"
        )
        out = subprocess.run([sys.executable, "-c", code], env=ros_child_env(), capture_output=True, text=True, timeout=60)
        if out.returncode:
            raise RuntimeError(out.stderr.strip().splitlines()[-1] if out.stderr else "import failed")
        return out.stdout.strip()

    def _exchange():
        rep = exchange(count=5, timeout=30.0, domain_id=getattr(args, "domain_id", None))
        if not rep["match"]:
            raise RuntimeError("frames arrived but their values differ from what was sent")
        return f"5/5 frames, values equal, {rep['seconds']:.1f} s, ROS_DOMAIN_ID={rep['domain_id']}"

    check("numpy / scipy", _numpy)
    check("rclpy", _rclpy)
    check("turboshaft_interfaces", _interfaces)
    check("two-process DDS exchange", _exchange)
    width = max(len(n) for n, _, _ in checks)
    for name, ok, detail in checks:
        print(f"{'ok  ' if ok else 'FAIL'}  {name:<{width}}  {detail}")
    return 0 if all(ok for _, ok, _ in checks) else 1
