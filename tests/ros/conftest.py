import signal
import subprocess

import pytest


def _stop(procs, timeout: float = 15.0) -> None:
    """Interrupt every process still running, killing it if it does not stop in time."""
    for p in procs:
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
            try:
                p.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


@pytest.fixture
def stop_all():
    return _stop
