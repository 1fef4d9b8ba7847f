"""The twin-engine graph (issue 39, item 2): ``launch --engines 2`` — one host flying both
engines of the rotor with the ECU's load sharing, one slave per engine under ``/engine1`` and
``/engine2``, one bag — and each slave estimates its own engine's health."""

from __future__ import annotations

import pytest

from turboshaft.ros import topics

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def test_two_engines_two_slaves_one_bag_each_slave_its_own_engine(tmp_path, ros_domain_id):
    from pathlib import Path

    from mcap.reader import make_reader

    from turboshaft.ros.launch import run as launch
    from turboshaft.ros.results import read_topics

    scen = Path(__file__).resolve().parents[2] / "examples" / "twin.toml"      # the guide's example
    bag = tmp_path / "twin.mcap"
    out = launch(str(scen), str(bag), 0.0, domain_id=ros_domain_id, log_dir=str(tmp_path), log=lambda *a: None,
                 timeout=300, engines=2)
    assert out["status"] == "ok", out
    assert out["exit_codes"] == {"slave1": 0, "slave2": 0, "recorder": 0, "host": 0}
    with open(bag, "rb") as f:
        names = {c.topic for c in make_reader(f).get_summary().channels.values()}
    per_engine = (topics.MEASUREMENTS, topics.STATE, topics.HEALTH, topics.OUTPUT)
    assert names == {"/clock", "/diagnostics", *(topics.namespaced(f"/engine{i}", t) for i in (1, 2) for t in per_engine)}
    truth = {"/engine1": (-0.01, -0.02, 0.03), "/engine2": (-0.02, -0.01, 0.01)}
    for ns, r in out["results"].items():
        assert r["frames_estimate"] == 801 and r["missing_estimates"] == 0
        assert tuple(r["D_true"].values()) == pytest.approx(truth[ns])
        assert r["E1_max_pct"] < 5.0, (ns, r["D_est"])      # its own engine's, not the other's
        assert r["HPP"] == pytest.approx(r["HPP_r"], rel=0.01)
    # the load shared: the two engines' shaft power within 1 % of each other's once matched
    a, b = (read_topics(str(bag), [topics.STATE], ns)[topics.STATE] for ns in ("/engine1", "/engine2"))
    for x, y in list(zip(a, b))[300:]:
        assert abs(x.shaft_power - y.shaft_power) / (x.shaft_power + y.shaft_power) < 0.005
        assert abs(x.np_pct - y.np_pct) < 0.01
