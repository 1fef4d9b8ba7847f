"""The slave's own work is not its input's silence: a frame that takes longer than the stale
limit to estimate (a first frame that loaded or compiled the kernels) is not reported as "stale
input" by the check that runs right after it, while a real silence still is."""

from __future__ import annotations

import time

import pytest


@pytest.fixture
def slave_node(ros_domain_id):
    import rclpy

    from turboshaft.ros.slave import AdaptiveModelNode

    rclpy.init(args=["--ros-args", "-p", "method:=mrr-level"], domain_id=ros_domain_id)
    node = AdaptiveModelNode()
    try:
        yield node
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def _frame(t: float):
    from turboshaft.plant import coupled_trim
    from turboshaft.ros import convert
    from turboshaft.signals import Measurements

    state, _ = coupled_trim(300.0, 25.0)
    return convert.measurements_msg(Measurements.of_state(state).as_dict(), convert.stamp(round(t / 0.05), 0.05))


def test_a_slow_frame_is_not_stale_input_but_silence_is(slave_node, monkeypatch):
    from turboshaft.ros.slave import STALE_AFTER

    node = slave_node
    update = node.model.update

    def slow(frame):
        time.sleep(STALE_AFTER + 0.2)               # longer than the stale limit, shorter than a pause
        return update(frame)

    monkeypatch.setattr(node.model, "update", slow)
    node._last_check = time.monotonic()
    node._on_frame(_frame(0.0))
    assert node.frames == 1
    node._check_stale()                             # the timer, at once after the frame
    assert "stale input" not in node.status[1], node.status
    time.sleep(STALE_AFTER + 0.1)                   # now a real silence (the node running: checked)
    node._last_check = time.monotonic() - 0.1
    node._check_stale()
    assert node.status[1].startswith("stale input"), node.status


@pytest.mark.parametrize("validate", [True, False])
def test_the_validate_sensors_parameter_sets_the_slaves_validation(ros_domain_id, validate):
    """``validate_sensors:=false``: the slave's adaptive model has no sensor validation (every
    reading believed); the default has it."""
    import rclpy

    from turboshaft.ros.slave import AdaptiveModelNode

    args = ["--ros-args", "-p", "method:=mrr-level"] + ([] if validate else ["-p", "validate_sensors:=false"])
    rclpy.init(args=args, domain_id=ros_domain_id)
    node = AdaptiveModelNode()
    try:
        assert (node.model.sensors is not None) is validate
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
