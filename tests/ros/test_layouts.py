"""The Foxglove and PlotJuggler layouts in docs/layouts/ plot only what the project's bags hold:
every topic they name is one the graph records, and every field path resolves in that topic's
message type (read from the message classes the interface package generates)."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

pytestmark = pytest.mark.ros
LAYOUTS = Path(__file__).resolve().parents[2] / "docs" / "layouts"


def resolves(topic: str, fields: list[str]) -> bool:
    """Whether ``fields`` (a path of nested field names) exists in ``topic``'s message type."""
    from turboshaft.ros.qos import TOPICS, message_class

    if topic not in TOPICS:
        return False
    cls = message_class(TOPICS[topic][0])
    for i, f in enumerate(fields):
        types = cls.get_fields_and_field_types()
        if f not in types:
            return False
        if i < len(fields) - 1:
            kind = types[f]
            if "/" not in kind:              # a primitive with more path after it
                return False
            pkg, name = kind.split("/")
            cls = message_class(f"{pkg}/msg/{name}")
    return True


def test_the_foxglove_layout_plots_fields_of_recorded_topics():
    doc = json.loads((LAYOUTS / "foxglove.json").read_text())
    plots = {k: v for k, v in doc["configById"].items() if k.startswith("Plot!")}
    paths = [p["value"] for v in plots.values() for p in v["paths"]]
    assert len(plots) >= 6 and len(paths) >= 12
    bad = [p for p in paths if not resolves(p.split(".")[0], p.split(".")[1:])]
    assert bad == []
    placed = json.dumps(doc["layout"])
    assert all(k in placed for k in doc["configById"])          # every panel is on the screen
    assert not resolves("/engine/state", ["health", "d_nope"])    # the check can fail


def test_the_plotjuggler_layout_plots_fields_of_recorded_topics():
    from turboshaft.ros.qos import TOPICS

    root = ET.parse(LAYOUTS / "plotjuggler.xml").getroot()
    names = [c.get("name") for c in root.iter("curve")]
    assert len(names) >= 12

    def split(name: str):
        topic = max((t for t in TOPICS if name.startswith(t + "/")), key=len, default=None)
        return (topic, name[len(topic) + 1:].split("/")) if topic else (None, [])

    bad = [n for n in names if not resolves(*split(n))]
    assert bad == []
