"""Waiting for a node graph to be complete before sending frames."""

from __future__ import annotations

import time

import rclpy

from turboshaft.ros import topics


def wait_for_slave(node, measurements_publisher, timeout: float = 30.0, settle: float = 0.5) -> bool:
    """Spin ``node`` until a slave subscribes to its measurements and publishes estimates, then
    let the matching settle for ``settle`` s. Returns whether the slave was found in time."""
    deadline = time.monotonic() + timeout
    while (measurements_publisher.get_subscription_count() == 0 or node.count_publishers(topics.HEALTH) == 0) \
            and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.05)
    found = measurements_publisher.get_subscription_count() > 0 and node.count_publishers(topics.HEALTH) > 0
    end = time.monotonic() + settle
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.05)
    return found
