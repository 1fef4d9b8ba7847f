"""The slave's frame gate (no rclpy): the host's run in time order, nothing else."""

from turboshaft.ros.ordering import FrameOrder


def test_forward_frames_pass_and_repeats_reversals_and_far_jumps_are_refused():
    g = FrameOrder(new_run_after=1.0)
    wall = 0.0
    for i in range(10):
        wall += 0.01
        assert g.check(i * 0.05, wall) is None
    assert "repeated" in g.check(0.45, wall + 0.01)
    assert "0.150 s before the last" in g.check(0.30, wall + 0.02)
    assert "100,000.0 s after the last" in g.check(100_000.45, wall + 0.03)      # the injected frames
    assert g.check(0.50, wall + 0.04) is None                                     # the real ones go on
    assert g.refused == 3 and g.last == 0.50 and g.new_runs == 0


def test_a_run_that_starts_again_after_a_silence_is_a_new_run():
    g = FrameOrder(new_run_after=1.0)
    for i in range(20):
        g.check(i * 0.05, i * 0.01)
    assert g.check(0.0, 0.19 + 0.5) is not None         # too soon: still the old run's repeat
    assert g.check(0.0, 0.69 + 1.5) is None and g.new_run and g.new_runs == 1
    assert g.check(0.05, 2.2) is None and not g.new_run
    assert g.check(5000.0, 2.2 + 3.0) is None and g.new_run   # a later run after a silence, far ahead
