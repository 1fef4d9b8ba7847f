"""Namespaces (issue 39, item 2): the nodes use relative topic names, so ``launch --namespace``
moves a whole graph under one name (``/engine1/engine/measurements``) with ``/clock`` and
``/diagnostics`` global, the bag records the full names, and the result table is read per graph
— a bag holding two engines' graphs gives one table each."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from turboshaft.ros import topics


def test_names_relative_namespaced_and_checked():
    assert topics.relative(topics.MEASUREMENTS) == "engine/measurements"
    assert topics.relative(topics.CLOCK) == "/clock" and topics.relative(topics.DIAGNOSTICS) == "/diagnostics"
    assert topics.namespaced("/engine1", topics.HEALTH) == "/engine1/adaptive/health"
    assert topics.namespaced("engine2/", topics.STATE) == "/engine2/engine/state"
    assert topics.namespaced("", topics.STATE) == topics.STATE == topics.namespaced("/", topics.STATE)
    assert topics.namespaced("/engine1", topics.CLOCK) == "/clock"
    for bad in ("1engine", "/engine-1", "a//b"):
        with pytest.raises(ValueError, match="namespace"):
            topics.normalize_namespace(bad)


def _copy_under(src, dst, namespaces):
    """A bag holding ``src``'s graph once under each of ``namespaces`` (its global topics once)."""
    from mcap.reader import make_reader
    from mcap.writer import Writer

    with open(src, "rb") as f, open(dst, "wb") as g:
        r = make_reader(f)
        w = Writer(g)
        w.start(profile="ros2", library="test")
        schemas, chans = {}, {}
        for schema, channel, message in r.iter_messages():
            if schema.id not in schemas:
                schemas[schema.id] = w.register_schema(schema.name, schema.encoding, schema.data)
            names = [channel.topic] if channel.topic in topics.GLOBAL else \
                [topics.namespaced(ns, "/" + channel.topic.split("/", 2)[2]) for ns in namespaces]
            for name in names:
                if name not in chans:
                    chans[name] = w.register_channel(name, channel.message_encoding, schemas[schema.id])
                w.add_message(chans[name], message.log_time, message.data, message.publish_time)
        w.finish()


@pytest.mark.ros
@pytest.mark.slow
def test_a_namespaced_graph_records_its_full_names_and_two_graphs_give_two_tables(tmp_path, ros_domain_id):
    from mcap.reader import make_reader

    from turboshaft.ros.launch import run as launch
    from turboshaft.ros.results import bag_namespaces, results_from_bag

    scen = tmp_path / "short.toml"
    scen.write_text("duration = 6.0\n[[events]]\nt = 1.0\nhealth = { D_gas = -0.01 }\n")
    bag = tmp_path / "ns.mcap"
    out = launch(str(scen), str(bag), 0.0, domain_id=ros_domain_id, log_dir=str(tmp_path), log=lambda *a: None,
                 timeout=300, namespace="/engine1")
    assert out["status"] == "ok", out
    assert all("__ns:=/engine1" in " ".join(cmd) for cmd in out["commands"].values())
    with open(bag, "rb") as f:
        names = {c.topic for c in make_reader(f).get_summary().channels.values()}
    assert names == {"/clock", "/diagnostics", *(topics.namespaced("/engine1", t) for t in
                                                   (topics.MEASUREMENTS, topics.STATE, topics.HEALTH, topics.OUTPUT))}
    assert out["results"]["frames_estimate"] == 121 and out["results"]["missing_estimates"] == 0
    assert bag_namespaces(str(bag)) == ["/engine1"]

    two = tmp_path / "two.mcap"
    _copy_under(bag, two, ["/engine1", "/engine2"])
    assert bag_namespaces(str(two)) == ["/engine1", "/engine2"]
    with pytest.raises(ValueError, match="/engine1, /engine2"):
        results_from_bag(str(two))
    r = subprocess.run([sys.executable, "-m", "turboshaft.cli", "results", str(two)], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    assert "graph /engine1:" in r.stdout and "graph /engine2:" in r.stdout and r.stdout.count("E1_max") == 2
    r = subprocess.run([sys.executable, "-m", "turboshaft.cli", "results", str(two), "--namespace", "/engine2",
                        "--json"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["D_true"]["d_gas"] == pytest.approx(-0.01)
