"""Build the ROS 2 interface package ``turboshaft_interfaces`` into a virtual environment.

Run with the venv's own interpreter: ``.venv/bin/python scripts/build_interfaces.py``.

The ROS 2 Jazzy wheels from PyPI carry CMake export files written on the wheel builder,
which name its include directories (``/opt/python/cp311-cp311/include/python3.11`` and the
numpy headers under it). Before configuring, this script rewrites those two paths to this
interpreter's include directory and ``numpy.get_include()`` (see ``docs/ros-wheels.md``).
Then it configures, builds and installs the package with CMake into the venv prefix, where
the wheels' bootstrapper already puts ``lib`` on the library path, so that
``from turboshaft_interfaces.msg import EngineMeasurements`` works with no variable set.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = "turboshaft_interfaces"

# Paths of the wheel builder (manylinux image) found in the wheels' CMake export files.
_FOREIGN_PY_INCLUDE = re.compile(r"/opt/python/cp3\d+-cp3\d+t?/include/python3\.\d+t?")
_FOREIGN_NUMPY_INCLUDE = re.compile(
    r"/opt/python/cp3\d+-cp3\d+t?/lib/python3\.\d+t?/site-packages/numpy/(?:_core|core)/include"
)


def fix_exported_include_paths(prefix: Path) -> int:
    """Rewrite the wheel builder's include paths in ``prefix/share/*/cmake/*.cmake``.

    Returns the number of files changed.
    """
    import numpy  # the venv's numpy: its headers are what the generated C code needs

    py_include = sysconfig.get_paths()["include"]
    np_include = numpy.get_include()
    changed = 0
    for path in sorted((prefix / "share").glob("*/cmake/*.cmake")):
        text = path.read_text(encoding="utf-8", errors="surrogateescape")
        if "/opt/python/" not in text:
            continue
        new = _FOREIGN_NUMPY_INCLUDE.sub(np_include, text)
        new = _FOREIGN_PY_INCLUDE.sub(py_include, new)
        if new != text:
            path.write_text(new, encoding="utf-8", errors="surrogateescape")
            changed += 1
    return changed


def run(cmd: list[str], env: dict[str, str], log) -> None:
    print("+", " ".join(cmd), flush=True)
    proc = subprocess.run(cmd, env=env, stdout=log, stderr=subprocess.STDOUT)
    if proc.returncode != 0:
        raise SystemExit(
            f"build_interfaces: command failed with exit code {proc.returncode}: {' '.join(cmd)}"
            f" (full output in {log.name})"
        )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build-dir", default=str(ROOT / "build" / PACKAGE))
    parser.add_argument("--clean", action="store_true", help="remove the build folder first")
    args = parser.parse_args(argv)

    prefix = Path(sys.prefix)
    if prefix == Path(sys.base_prefix):
        raise SystemExit("build_interfaces: run this with the virtual environment's python")
    source = ROOT / "ros_ws" / "src" / PACKAGE
    build = Path(args.build_dir)
    if args.clean and build.exists():
        shutil.rmtree(build)
    build.mkdir(parents=True, exist_ok=True)

    n = fix_exported_include_paths(prefix)
    print(f"build_interfaces: rewrote wheel-builder include paths in {n} CMake files", flush=True)

    env = dict(os.environ)
    env["AMENT_PREFIX_PATH"] = str(prefix)
    env["CMAKE_PREFIX_PATH"] = str(prefix)
    env["PATH"] = f"{prefix / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    generator = ["-G", "Ninja"] if shutil.which("ninja", path=env["PATH"]) else []
    log_path = build / "build.log"
    with open(log_path, "w", encoding="utf-8") as log:
        run(
            [
                "cmake", "-S", str(source), "-B", str(build), *generator,
                f"-DCMAKE_INSTALL_PREFIX={prefix}",
                f"-DPython3_EXECUTABLE={prefix / 'bin' / 'python'}",
                "-DBUILD_TESTING=OFF",
                "-DCMAKE_BUILD_TYPE=Release",
            ],
            env, log,
        )
        run(["cmake", "--build", str(build), "--parallel", "2"], env, log)
        run(["cmake", "--install", str(build)], env, log)
    print(f"build_interfaces: installed {PACKAGE} into {prefix}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
