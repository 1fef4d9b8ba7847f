"""Two engines on one rotor (issue 39, item 2): the twin is the one-engine plant where its engines
are alike (that plant is a symmetric twin), one shaft speed, the T700 ECU's load sharing matching
the torques of two engines that differ, and each engine's adaptive model estimating its own
health from its own sensors."""

from __future__ import annotations

import numpy as np
import pytest

from turboshaft.control.scenario import Scenario
from turboshaft.plant import Plant
from turboshaft.sensors import SensorModel
from turboshaft.twin import LoadSharing, TwinPlant

_FLIGHT = {"duration": 30.0, "initial": {"altitude": 300.0, "speed": 25.0}}
_APART = [{"t": 5.0, "engine": 1, "health": {"D_com": -0.01, "D_gas": -0.02, "D_pow": 0.03}},
          {"t": 5.0, "engine": 2, "health": {"D_com": -0.02, "D_gas": -0.01, "D_pow": 0.01}}]


def test_alike_engines_fly_as_the_one_engine_plant_does():
    sc = Scenario.from_dict({**_FLIGHT, "duration": 10.0, "events": [{"t": 2.0, "health": {"D_gas": -0.02}}]})
    twin = TwinPlant(sc, sensors=(SensorModel(seed=3), SensorModel(seed=3)))
    one = Plant(sc, SensorModel(seed=3))
    for f, g in zip(twin.run(), one.run()):
        for e in f.engines:
            assert e.state.Np == pytest.approx(g.state.Np, rel=1e-9) and e.state.Ng == pytest.approx(g.state.Ng, rel=1e-9)
            assert e.state.power == pytest.approx(g.state.power, rel=1e-9)
            assert e.measurements.as_array() == pytest.approx(g.measurements.as_array(), rel=1e-9)
    assert f.t == pytest.approx(10.0) and f.trims == (0.0, 0.0)


def test_an_engine_s_own_events_and_the_flight_s_are_checked():
    sc = Scenario.from_dict({**_FLIGHT, "events": _APART})
    assert sc.for_engine(1).health_events == [(5.0, _APART[0]["health"])]
    assert sc.for_engine(2).health_events == [(5.0, _APART[1]["health"])]
    for bad, match in (({"t": 1.0, "engine": 3, "health": {"D_com": -0.01}}, "engine must be one of 1, 2"),
                       ({"t": 1.0, "engine": 2, "ramp": {"speed": 30.0, "duration": 5.0}}, "helicopter's flight"),
                       ({"t": 5.0, "engine": 1, "health": {"D_com": -0.02}}, "two events set D_com")):
        with pytest.raises(ValueError, match=match):
            Scenario.from_dict({**_FLIGHT, "events": [*_APART, bad]})


@pytest.mark.parametrize("sharing", [LoadSharing(), None])
def test_one_shaft_speed_and_the_ecu_s_load_sharing_matches_the_torques(sharing):
    """Measured: without the load-share trim the deteriorated pair's torques settle 7 % apart
    (engine 1 carrying 51.8 % of the power); with it within 0.1 %."""
    twin = TwinPlant(Scenario.from_dict({**_FLIGHT, "events": _APART}), load_sharing=sharing)
    frames = [f for f in twin.run() if f.t > 15.0]
    for f in frames:
        a, b = f.engines
        assert abs(a.state.Np - b.state.Np) < 0.01          # one shaft: [%]
        assert a.state.power + b.state.power == pytest.approx(2 * a.HPP, rel=0.02)   # together they fly it
    mismatch = np.abs([f.torque_mismatch for f in frames])
    if sharing is None:
        assert mismatch.min() > 0.03
    else:
        assert mismatch.max() < 0.005 and abs(frames[-1].power_split - 0.5) < 0.0025


@pytest.mark.slow
@pytest.mark.parametrize("method", ["mrr", "ekf"])
def test_each_engine_s_adaptive_model_estimates_its_own_health(method):
    """Measured (mean estimate over the last 5 s, E1 the paper's): mrr 0.34 % and 0.79 %, ekf 1.18 %
    and 2.01 %; the onboard HPP within 0.02 % of each engine's shaft power."""
    from turboshaft.adaptive import AdaptiveModel
    from turboshaft.evaluation import metrics
    from turboshaft.signals import ESTIMATED
    from turboshaft.training.baselines import build

    twin = TwinPlant(Scenario.from_dict({**_FLIGHT, "duration": 40.0, "events": _APART}))
    models = [AdaptiveModel(build(method), method=method) for _ in range(2)]
    est, hpp = [[], []], [[], []]
    for f in twin.run():
        for i, (am, fr) in enumerate(zip(models, f.engines)):
            r = am.update(fr.measurements)
            if f.t > 35.0 + 1e-9:
                est[i].append([r.health[n] for n in ESTIMATED]), hpp[i].append((r.HPP, fr.state.power))
    for i, e in enumerate(twin.engines):
        truth = [e.health.as_dict()[n] for n in ESTIMATED]
        assert metrics.e1_max_pct(np.mean(est[i], axis=0), truth) < 3.0
        h = np.mean(hpp[i], axis=0)
        assert abs(h[0] - h[1]) / h[1] < 0.01
    # and the two engines' estimates are their own, not each other's
    assert abs(np.mean(est[0], axis=0)[0] - np.mean(est[1], axis=0)[0]) > 0.005
