"""Build ``ros_ws/`` with colcon, as a machine with a full ROS 2 Jazzy install would.

Run with the venv's own interpreter: ``.venv/bin/python scripts/colcon_build.py`` (or
``make colcon``). Both packages are built: ``turboshaft_interfaces`` (ament_cmake, the
messages) and ``turboshaft_ros`` (ament_python: the entry points ``engine_plant``,
``adaptive_model``, ``recorder`` and the launch file). Here the "ROS install" is the venv's
Jazzy wheels: the venv prefix goes on ``AMENT_PREFIX_PATH`` and ``CMAKE_PREFIX_PATH`` (the
wheels' CMake files were made usable by ``scripts/build_interfaces.py`` when the venv was
built), and CMake gets this interpreter. On a machine with ROS 2 Jazzy the same workspace
builds with ``source /opt/ros/jazzy/setup.bash && colcon build`` in ``ros_ws/``.

Output: ``build/colcon/{build,install,log}``; ``source build/colcon/install/setup.bash`` then
puts the entry points' packages first on the paths, and ``turboshaft launch --install-base
build/colcon/install`` runs the node graph from them.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("turboshaft_interfaces", "turboshaft_ros")


def build(out: Path, clean: bool = False, log=print) -> Path:
    """colcon build of ros_ws into ``out``; returns the install base. Raises SystemExit with the
    tail of colcon's output when the build fails."""
    prefix = Path(sys.prefix)
    if prefix == Path(sys.base_prefix):
        raise SystemExit("colcon_build: run this with the virtual environment's python")
    colcon = prefix / "bin" / "colcon"
    if not colcon.is_file():
        raise SystemExit(f"colcon_build: {colcon} not found: the venv lacks the 'colcon' extra (make venv)")
    if clean and out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True, exist_ok=True)
    env = {k: v for k, v in os.environ.items() if not k.startswith(("AMENT_", "COLCON_"))}
    env.update(AMENT_PREFIX_PATH=str(prefix), CMAKE_PREFIX_PATH=str(prefix),
               PATH=f"{prefix / 'bin'}{os.pathsep}{env.get('PATH', '')}")
    cmd = [str(colcon), "--log-base", str(out / "log"), "build",
           "--base-paths", str(ROOT / "ros_ws" / "src"),
           "--build-base", str(out / "build"), "--install-base", str(out / "install"),
           "--event-handlers", "console_direct-",
           "--cmake-args", f"-DPython3_EXECUTABLE={prefix / 'bin' / 'python'}", "-DBUILD_TESTING=OFF",
           "-DCMAKE_BUILD_TYPE=Release"]
    log("+ " + " ".join(cmd))
    t0 = time.monotonic()
    proc = subprocess.run(cmd, env=env, cwd=out, capture_output=True, text=True)
    if proc.returncode != 0:
        tail = "\n".join((proc.stdout + proc.stderr).splitlines()[-40:])
        raise SystemExit(f"colcon_build: colcon build failed (exit code {proc.returncode}); logs in "
                         f"{out / 'log'}\n{tail}")
    log(f"colcon_build: built {', '.join(PACKAGES)} in {time.monotonic() - t0:.0f} s into {out / 'install'}")
    return out / "install"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "build" / "colcon"), help="build folder (default build/colcon)")
    parser.add_argument("--clean", action="store_true", help="remove the build folder first")
    args = parser.parse_args(argv)
    build(Path(args.out), clean=args.clean)
    return 0


if __name__ == "__main__":
    sys.exit(main())
