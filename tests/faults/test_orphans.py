"""Issue 33 (12): ``kill -9`` of a command left its pool workers alive, reparented, for over a
minute. A pool's workers now die with the process that started them."""

import os
import signal
import subprocess
import sys
import textwrap
import time

PARENT = textwrap.dedent("""
    import time
    from turboshaft.parallel.progress import map_with_progress

    def slow(x):
        time.sleep(60)
        return x

    if __name__ == "__main__":
        map_with_progress(slow, range(4), "jobs", log=None, workers=2)
""")


def _running(pid: int) -> bool:
    """Alive and not a zombie (a killed orphan waits as one until init reaps it)."""
    try:
        with open(f"/proc/{pid}/status") as f:
            return not any(line.startswith("State:") and "Z" in line.split()[1] for line in f)
    except FileNotFoundError:
        return False


def test_pool_workers_die_with_a_parent_killed_outright(tmp_path):
    script = tmp_path / "parent.py"
    script.write_text(PARENT)
    p = subprocess.Popen([sys.executable, str(script)])
    deadline = time.monotonic() + 30
    kids: list[int] = []
    while len(kids) < 2 and time.monotonic() < deadline:
        time.sleep(0.2)
        out = subprocess.run(["pgrep", "-P", str(p.pid)], capture_output=True, text=True).stdout
        kids = [int(k) for k in out.split()]
    assert len(kids) >= 2, "the pool did not start"
    os.kill(p.pid, signal.SIGKILL)
    p.wait()
    deadline = time.monotonic() + 5
    while any(_running(k) for k in kids) and time.monotonic() < deadline:
        time.sleep(0.1)
    alive = [k for k in kids if _running(k)]
    for k in alive:
        os.kill(k, signal.SIGKILL)
    assert not alive
