"""A node's end loses none of its last messages: ``run_node`` waits for every reliable
subscriber's acknowledgement before it destroys the node (the host's last frame went missing
from a bag when the host ended at once after publishing it)."""

from __future__ import annotations

import subprocess
import sys

import pytest

pytestmark = pytest.mark.ros

COUNT, SIZE = 100, 20_000   # messages, and bytes each: enough that some are in flight at the end

_QOS = ("from rclpy.qos import QoSProfile, ReliabilityPolicy, HistoryPolicy\n"
        "q = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)\n")

_PUBLISHER = _QOS + f"""
import time, rclpy
from std_msgs.msg import String
from turboshaft.ros.lifecycle import run_node
def make():
    node = rclpy.create_node("ends_at_once")
    node.pub = node.create_publisher(String, "/last_words", q)
    return node
def work(node):
    t0 = time.monotonic()
    while node.pub.get_subscription_count() < 1 and time.monotonic() - t0 < 20:
        rclpy.spin_once(node, timeout_sec=0.05)
    time.sleep(0.5)
    for i in range({COUNT}):
        node.pub.publish(String(data=str(i).ljust({SIZE}, "x")))
raise SystemExit(run_node(make, work=work))
"""

_SUBSCRIBER = _QOS + f"""
import time, rclpy
from std_msgs.msg import String
rclpy.init()
node = rclpy.create_node("listens")
got = []
node.create_subscription(String, "/last_words", lambda m: got.append(int(m.data.rstrip("x"))), q)
t0 = time.monotonic()
while len(got) < {COUNT} and time.monotonic() - t0 < 30:
    rclpy.spin_once(node, timeout_sec=0.05)
print(len(got), len(set(got)))
"""


def test_a_node_ending_right_after_publishing_delivers_every_message(ros_domain_id):
    from turboshaft.ros.environment import ros_child_env

    env = ros_child_env(ros_domain_id)
    # without the wait, five such runs delivered 2, 5, 24, 50 and 50 of 50 messages
    for _ in range(3):
        sub = subprocess.Popen([sys.executable, "-c", _SUBSCRIBER], env=env, stdout=subprocess.PIPE, text=True)
        pub = subprocess.run([sys.executable, "-c", _PUBLISHER], env=env, capture_output=True, text=True,
                             timeout=60)
        out, _ = sub.communicate(timeout=60)
        assert pub.returncode == 0, pub.stderr
        assert "not acknowledged" not in pub.stderr
        assert out.split() == [str(COUNT), str(COUNT)]
