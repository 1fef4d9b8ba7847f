"""The full-ROS path: ros_ws/ built with colcon (as `make colcon` does), its installed entry
points run as the node graph, and the launch file's nodes checked against them."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

# its module fixtures built once, on one worker (make test runs with --dist loadgroup)
pytestmark = [pytest.mark.ros, pytest.mark.slow, pytest.mark.xdist_group("colcon")]

ROOT = Path(__file__).resolve().parents[2]
LAUNCH_FILE = ROOT / "ros_ws" / "src" / "turboshaft_ros" / "launch" / "turboshaft.launch.py"


@pytest.fixture(scope="module")
def install_base(tmp_path_factory):
    spec = importlib.util.spec_from_file_location("colcon_build", ROOT / "scripts" / "colcon_build.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.build(tmp_path_factory.mktemp("colcon"), log=lambda *a: None)


def launch_nodes(arguments: dict | None = None) -> list[dict]:
    """The Node(...) actions of the launch file, from running its generate_launch_description
    with recording stand-ins for the launch system (not on PyPI): package, executable, name, the
    names of the parameters it sets and its arguments; ``arguments`` collects the declared
    launch arguments (name -> default)."""
    import types

    nodes, declared = [], {} if arguments is None else arguments

    class Recorded:
        def __init__(self, *args, **kw):
            self.args, self.kw = args, kw

    class Node(Recorded):
        def __init__(self, **kw):
            super().__init__(**kw)
            nodes.append({"package": kw["package"], "executable": kw["executable"], "name": kw["name"],
                          "parameters": [k for d in kw.get("parameters") or [] for k in d],
                          "arguments": kw.get("arguments"), "namespace": kw.get("namespace")})

    class Declare(Recorded):
        def __init__(self, name, default_value=None, **kw):
            super().__init__(name, **kw)
            declared[name] = default_value

    fakes = {"launch": {"LaunchDescription": lambda actions: list(actions)}, "launch.actions": {"DeclareLaunchArgument": Declare},
             "launch.substitutions": {"LaunchConfiguration": Recorded}, "launch_ros": {},
             "launch_ros.actions": {"Node": Node}, "launch_ros.parameter_descriptions": {"ParameterValue": Recorded}}
    saved = {m: sys.modules.get(m) for m in fakes}
    try:
        for m, attrs in fakes.items():
            sys.modules[m] = types.SimpleNamespace(**attrs)
        spec = importlib.util.spec_from_file_location("turboshaft_launch_file", LAUNCH_FILE)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        mod.generate_launch_description()
    finally:
        for m, old in saved.items():
            if old is None:
                sys.modules.pop(m, None)
            else:
                sys.modules[m] = old
    return nodes


def test_the_launch_file_builds_the_graph_turboshaft_launch_builds():
    """One spec (turboshaft.ros.launch.node_parameters) for both: the same nodes, the same
    parameter names, the recorder given the bag, and a model_file argument for baselines."""
    from turboshaft.ros.launch import NODES, node_parameters

    args: dict = {}
    nodes = {n["executable"]: n for n in launch_nodes(args)}
    spec = node_parameters("fig7", 0.0, "mrr", "", record=True)
    assert set(nodes) == {NODES[n][1] for n in spec}
    for n, params in spec.items():
        assert nodes[NODES[n][1]]["parameters"] == list(params), n
    assert nodes["recorder"]["arguments"] is not None and nodes["engine_plant"]["arguments"] is None
    assert {"scenario", "rtf", "record", "method", "model_file", "use_sim_time", "namespace"} <= set(args)
    assert all(n["namespace"] is not None for n in nodes.values())     # every node in the one namespace


def test_the_install_tree_holds_every_entry_point_and_the_launch_file(install_base):
    from turboshaft.ros.launch import NODES, ROS_PACKAGE

    lib = install_base / ROS_PACKAGE / "lib" / ROS_PACKAGE
    assert sorted(p.name for p in lib.iterdir()) == sorted(entry for _, entry in NODES.values())
    assert (install_base / ROS_PACKAGE / "share" / ROS_PACKAGE / "launch" / LAUNCH_FILE.name).is_file()
    assert (install_base / "turboshaft_interfaces" / "share" / "turboshaft_interfaces" / "msg"
            / "EngineMeasurements.msg").is_file()


def test_sourcing_the_tree_puts_its_interfaces_first(install_base):
    from turboshaft.ros.environment import ros_child_env
    from turboshaft.ros.launch import sourced_env

    env = ros_child_env(None, extra=sourced_env(install_base))
    out = subprocess.run([sys.executable, "-c", "import turboshaft_interfaces.msg as m; print(m.__file__)"],
                         env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.strip().startswith(str(install_base)), out.stdout


def test_the_launch_file_starts_the_installed_nodes_with_parameters_they_declare(install_base):
    import rclpy

    from turboshaft.ros.launch import NODES, ROS_PACKAGE

    nodes = launch_nodes()
    entries = {entry: module for module, entry in NODES.values()}
    assert sorted(n["executable"] for n in nodes) == sorted(entries)
    assert {n["package"] for n in nodes} == {ROS_PACKAGE}
    # every parameter the launch file sets is one the node declares (build each node here)
    from turboshaft.ros.host import EnginePlantNode
    from turboshaft.ros.recorder import RecorderNode
    from turboshaft.ros.slave import AdaptiveModelNode

    makers = {"engine_plant": EnginePlantNode, "adaptive_model": AdaptiveModelNode,
              "recorder": lambda: RecorderNode(install_base.parent / "probe.mcap")}
    rclpy.init()
    try:
        for n in nodes:
            node = makers[n["executable"]]()
            try:
                assert node.get_name() == n["name"]
                declared = set(node._parameters)
                assert set(n["parameters"]) <= declared, (n["executable"], set(n["parameters"]) - declared)
            finally:
                if hasattr(node, "close"):
                    node.close()
                node.destroy_node()
    finally:
        rclpy.try_shutdown()


def test_the_installed_entry_points_run_a_lockstep_fig7_to_a_bag(install_base, tmp_path, ros_domain_id):
    from turboshaft.ros.launch import run as launch

    bag = tmp_path / "fig7"
    out = launch("fig7", str(bag), 0.0, domain_id=ros_domain_id, log_dir=str(tmp_path), log=lambda *a: None,
                 timeout=300, install_base=install_base, sim_time=True)
    assert out["status"] == "ok", out["reason"]
    for name, cmd in out["commands"].items():
        assert cmd[0].startswith(str(install_base)), (name, cmd)      # not python -m turboshaft...
    r = out["results"]
    assert r["frames_state"] == 801 and r["frames_estimate"] == 801 and r["missing_estimates"] == 0
    assert r["E1_max_pct"] <= 2.0
    assert (bag / "metadata.yaml").is_file()          # a rosbag2 bag directory, as ros2 bag play wants
