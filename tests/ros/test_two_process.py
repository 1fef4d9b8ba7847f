"""A publisher and a subscriber in two OS processes exchange EngineMeasurements."""

from __future__ import annotations

import pytest

from turboshaft.ros.doctor import exchange
from turboshaft.ros.smoke import FIELDS, frame_values

pytestmark = pytest.mark.ros


def test_subscriber_sees_the_values_sent(ros_domain_id):
    report = exchange(count=5, timeout=40.0, domain_id=ros_domain_id, seed=3)
    frames = report["frames"]
    assert len(frames) == 5
    for i, row in enumerate(frames):
        assert row["stamp_sec"] == i
        assert row["frame_id"] == "smoke-3"
        assert {k: row[k] for k in FIELDS} == frame_values(3, i)
    assert report["match"]


def test_other_domain_hears_nothing(ros_domain_id, tmp_path):
    """ROS_DOMAIN_ID isolates: a subscriber on another domain receives no frame."""
    import subprocess
    import sys

    from turboshaft.ros.environment import ros_child_env

    cmd = [sys.executable, "-m", "turboshaft.ros.smoke"]
    sub = subprocess.Popen(cmd + ["sub", "--count", "1", "--timeout", "6"], env=ros_child_env(ros_domain_id + 1),
                           stdout=subprocess.PIPE, text=True)
    pub = subprocess.Popen(cmd + ["pub", "--count", "3", "--timeout", "6"], env=ros_child_env(ros_domain_id),
                           stdout=subprocess.PIPE, text=True)
    out, _ = sub.communicate(timeout=30)
    pub.communicate(timeout=30)
    assert sub.returncode == 3 and out.strip() == ""
    assert pub.returncode == 3  # no subscriber ever matched on its own domain
