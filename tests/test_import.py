"""The numerical core must never pull in ROS."""

import subprocess
import sys


def test_import_turboshaft_leaves_rclpy_out():
    code = (
        "import sys, pkgutil, importlib, turboshaft\n"
        "assert 'rclpy' not in sys.modules, 'import turboshaft imported rclpy'\n"
        "names = [m.name for m in pkgutil.walk_packages(turboshaft.__path__, 'turboshaft.')\n"
        "         if not m.name.startswith('turboshaft.ros')]\n"
        "for n in names: importlib.import_module(n)\n"
        "bad = [m for m in sys.modules if m == 'rclpy' or m.startswith('rclpy.')]\n"
        "assert not bad, f'a core module imported rclpy: {bad[:3]}'\n"
        "print(len(names))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert int(out.stdout.strip()) >= 1


def test_errors_are_catchable_as_builtins():
    from turboshaft import ConvergenceError, DimensionError, EnvelopeError, ModelFileError

    assert issubclass(ConvergenceError, RuntimeError)
    assert issubclass(EnvelopeError, ValueError)
    assert issubclass(DimensionError, ValueError)
    assert issubclass(ModelFileError, ValueError)
