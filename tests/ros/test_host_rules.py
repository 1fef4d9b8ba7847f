"""The host node's parameter rules and lockstep pacing, without rclpy."""

import math

import pytest

from turboshaft.control.scenario import get
from turboshaft.plant import Plant
from turboshaft.ros.host_parameters import RULES, check, condition_change, held_at_start, unsolvable
from turboshaft.ros.pacing import Pacing


@pytest.mark.parametrize("name,good,bad", [
    ("rtf", [0.0, 1.0, 50.0, 1], [-1.0, math.nan, math.inf, True, "1"]),   # an integer is its float
    ("lockstep_timeout", [0.01, 2.0], [0.0, -3.0]),
    ("condition.altitude", [-1.0, 0.0, 6000.0], [6000.5, math.nan]),
    ("condition.mass", [4819.0, 9979.0], [4000.0, 12000.0]),
    ("condition.delta_T", [-50.0, 30.0], [-60.0]),
    ("health.d_com", [-0.2, 0.0, 0.2], [0.25, math.nan]),
])
def test_each_rule_accepts_its_range_and_names_it_otherwise(name, good, bad):
    assert name in RULES
    for v in good:
        assert check(name, v) is None, (name, v)
    for v in bad:
        err = check(name, v)
        assert err and err.startswith("must be ") and repr(v) in err, (name, v, err)
    assert check("seed", 5) is None                  # no rule: read-only parameters are not checked here


def test_start_up_holds_and_what_a_change_does():
    sc = get("fig7")
    assert held_at_start(sc, -1.0, -1.0, sc.mass, sc.delta_T) == {}
    assert held_at_start(sc, 300.0, -1.0, 7000.0, sc.delta_T) == {"altitude": 300.0, "mass": 7000.0}
    assert condition_change("condition.speed", -1.0) == {"speed": None}       # follow the scenario again
    assert condition_change("condition.mass", 7000.0) == {"mass": 7000.0}


def test_a_change_the_plant_cannot_fly_is_refused_with_the_reason():
    plant = Plant(get("fig7"))
    assert unsolvable(plant, {"rtf": 2.0}) is None
    assert unsolvable(plant, {"condition.altitude": 500.0, "health.d_com": -0.02}) is None
    why = unsolvable(plant, {"condition.altitude": 6000.0, "condition.mass": 9979.0, "condition.delta_T": 50.0})
    assert why and why.startswith("the plant has no steady state at 6000 m")


def test_lockstep_waits_for_the_estimate_and_the_recorder_and_names_what_it_waited_for():
    p = Pacing(recorder_lag=2, timeout=1.0, last_advance=0.0)
    assert p.behind()                                # frame 0 out, not estimated
    p.on_estimate(0)
    assert not p.behind()                            # the recorder may lag 2 frames
    for t in (0.1, 0.2, 0.3):
        p.on_estimate(p.n)
        p.advanced(t)
    p.on_estimate(p.n)
    assert p.n == 3 and p.behind()                   # recorder at 0 frames, 3 - 2 = 1 needed
    p.on_progress(1)
    assert not p.behind()
    assert p.overdue(0.5) is None
    p.advanced(0.5)
    assert "no estimate for frame 4 within 1.0 s" in p.overdue(1.6)
    p.on_estimate(4)
    assert "the recorder holds 1 frames at frame 4" in p.overdue(1.6)
    p.on_estimate(3)                                 # late answers never move it back
    assert p.answered == 4
    p.begin_end(2.0)
    assert p.ending and p.overdue(9.0) is None and p.ended(2.1)   # frame 4 answered: the end at once
    q = Pacing(timeout=1.0, n=7, answered=6)
    q.begin_end(0.0)
    assert not q.ended(0.5) and q.ended(1.0)         # the last estimate gets the timeout, no more


def test_each_sensor_fault_parameter_injects_its_fault_or_clears_it():
    from turboshaft.ros.host_parameters import FAULT_PARAMS, fault_description, fault_of
    from turboshaft.sensor_faults import KINDS, SensorFault
    from turboshaft.signals import CHANNELS

    assert set(FAULT_PARAMS) == {f"fault.{c}.{k}" for c in CHANNELS for k in KINDS}
    assert fault_of("fault.T45.bias", 5.0) == SensorFault("T45", "bias", value=5.0)
    assert fault_of("fault.p3.drift", -50.0) == SensorFault("p3", "drift", value=-50.0)
    assert fault_of("fault.Ng.stuck", 1.0) == SensorFault("Ng", "stuck")
    assert fault_of("fault.T2.dropout", 0.0) is None and fault_of("fault.T3.noise", 1.0) is None
    assert "[K/s]" in fault_description("fault.T44.drift") and "1: no reading" in fault_description("fault.T2.dropout")
    for name, v in (("fault.Ng.stuck", 0.5), ("fault.T45.bias", 1e6), ("fault.T45.bias", math.nan),
                    ("fault.T45.noise", -2.0), ("fault.T45.bias", True)):
        assert check(name, v), (name, v)
    assert check("fault.T45.bias", -5.0) is None and check("fault.T45.bias", 5) is None   # ros2 param set ... 5
