"""The host's start-up parameters are applied and checked (they were silently ignored)."""

from __future__ import annotations

import subprocess
import sys

import pytest

from turboshaft.ros.environment import ros_child_env

pytestmark = pytest.mark.ros


def _host(tmp_path, domain, *params, timeout=120):
    scen = tmp_path / "short.toml"
    scen.write_text("duration = 0.5\n")
    args = ["--ros-args", "-p", f"scenario:={scen}", "-p", "wait_subscribers:=0", "-p", "rtf:=50.0"]
    for prm in params:
        args += ["-p", prm]
    env = ros_child_env(domain, extra={"ROS_LOG_DIR": str(tmp_path)})
    return subprocess.run([sys.executable, "-m", "turboshaft.ros.host", *args], env=env, capture_output=True,
                          text=True, timeout=timeout)


def test_start_up_parameters_are_applied(tmp_path, ros_domain_id):
    r = _host(tmp_path, ros_domain_id, "health.d_com:=-0.02", "condition.altitude:=300.0")
    assert r.returncode == 0, r.stderr
    out = r.stdout + r.stderr
    assert "start-up parameters: health {'D_com': -0.02}; held {'altitude': 300.0}" in out
    assert "scenario done: 10 frames" in out


def test_a_start_up_sensor_fault_is_injected(tmp_path, ros_domain_id):
    r = _host(tmp_path, ros_domain_id, "fault.T45.bias:=5.0")
    assert r.returncode == 0, r.stderr
    assert "start-up sensor fault: T45 bias +5 K" in r.stdout + r.stderr


def test_start_up_mass_and_day_are_held(tmp_path, ros_domain_id):
    r = _host(tmp_path, ros_domain_id, "condition.mass:=8000.0", "condition.delta_T:=-10.0")
    assert r.returncode == 0, r.stderr
    out = r.stdout + r.stderr
    assert "held {'mass': 8000.0, 'delta_T': -10.0}" in out and "scenario done: 10 frames" in out


@pytest.mark.parametrize("param,message", [
    ("health.d_com:=0.5", "health.d_com"),
    ("condition.speed:=500.0", "condition.speed"),
    ("rtf:=-1.0", "rtf"),
    ("rtf:=.nan", "rtf"),
    ("condition.altitude:=.nan", "condition.altitude"),
    ("condition.mass:=-5.0", "condition.mass"),
    ("condition.mass:=30000.0", "condition.mass"),
    ("condition.delta_T:=75.0", "condition.delta_T"),
    ("fault.T45.bias:=1000000.0", "fault.T45.bias"),
    ("fault.Ng.stuck:=2.0", "fault.Ng.stuck"),
])
def test_out_of_range_start_up_parameters_are_refused(tmp_path, ros_domain_id, param, message):
    r = _host(tmp_path, ros_domain_id, param)
    assert r.returncode == 2, (r.returncode, r.stderr[-2000:])
    assert "cannot start" in r.stderr and message in r.stderr and "Traceback" not in r.stderr
