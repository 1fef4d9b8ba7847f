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


@pytest.fixture(scope="session")
def recorded_bag(tmp_path_factory, ros_domain_id_session):
    """One bag recorded by the graph as ``launch`` records it (lockstep, zstd chunks, six topics,
    summary and footer), in rosbag2's folder layout ``short/metadata.yaml`` + ``short/short_0.mcap``:
    8 s of hover with a deterioration at 2 s, 161 frames. Shared read-only by the bag, replay and
    layout tests (each writes only into its own tmp_path); returns the folder."""
    from turboshaft.ros.launch import run as launch

    d = tmp_path_factory.mktemp("recorded")
    (d / "short.toml").write_text("duration = 8.0\n[[events]]\nt = 2.0\nhealth = { D_com = -0.01 }\n")
    out = launch(str(d / "short.toml"), str(d / "short"), 0.0, domain_id=ros_domain_id_session, log_dir=str(d),
                 log=lambda *a: None, timeout=300)
    assert out["status"] == "ok", out
    assert out["exit_codes"] == {"slave": 0, "recorder": 0, "host": 0}
    return {"folder": d / "short", "file": d / "short" / "short_0.mcap", "results": out["results"],
            "frames": 161}    # 8 s at 20 Hz, both ends
