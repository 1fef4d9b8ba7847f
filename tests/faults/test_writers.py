"""Outputs never destroy inputs and never leave half a file under the final name."""

import os
import signal
import subprocess
import sys
import time

import pytest

from turboshaft.fileio import OutputError, atomic_output


def test_output_equal_to_an_input_is_refused_by_inode(tmp_path):
    src = tmp_path / "bag.mcap"
    src.write_bytes(b"precious")
    link = tmp_path / "alias.mcap"
    os.link(src, link)                                    # another name, the same file
    for target in (src, link, tmp_path / "." / "bag.mcap"):
        with pytest.raises(OutputError, match="is the input"):
            with atomic_output(target, "wb", inputs=[src]):
                pass
    assert src.read_bytes() == b"precious"


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    out = tmp_path / "run.csv"
    out.write_text("old\n")
    with pytest.raises(RuntimeError):
        with atomic_output(out) as f:
            f.write("half")
            raise RuntimeError("solver died")
    assert out.read_text() == "old\n" and sorted(p.name for p in tmp_path.iterdir()) == ["run.csv"]
    with atomic_output(out) as f:
        f.write("new\n")
    assert out.read_text() == "new\n"


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_a_read_only_folder_is_an_output_error(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    with pytest.raises(OutputError, match="cannot write"):
        with atomic_output(ro / "x.csv"):
            pass


def test_a_full_disk_is_an_output_error_and_leaves_nothing(tmp_path):
    """ENOSPC in the middle of a write (what a full disk raises) becomes an OutputError that
    says so, the temporary file is removed and nothing appears under the final name."""
    import errno

    with pytest.raises(OutputError, match="No space left on device; nothing was written there"):
        with atomic_output(tmp_path / "x.bin", "wb") as f:
            f.write(b"x" * 100)
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
    assert list(tmp_path.iterdir()) == []


def test_a_full_disk_keeps_what_a_streamed_output_wrote(tmp_path):
    """keep_partial: the bytes that reached the disk stay, under a name that says so."""
    import errno

    with pytest.raises(OutputError, match=r"No space left on device; what was written before it \(100 bytes.*"
                       r"is in .*x\.partial\.csv"):
        with atomic_output(tmp_path / "x.csv", "wb", keep_partial=True) as f:
            f.write(b"x" * 100)
            f.flush()
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.partial.csv"]
    assert (tmp_path / "x.partial.csv").read_bytes() == b"x" * 100


def _limited_file_size(limit: int):
    """preexec_fn: files of the child may not grow beyond ``limit`` bytes (EFBIG, as a full disk
    gives ENOSPC), its SIGXFSZ ignored so that the write fails instead of killing it."""
    import resource

    def apply():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return apply


def test_simulate_on_a_full_disk_keeps_every_frame_written(tmp_path):
    """simulate --out on a full disk said "nothing was written there" and dropped every frame."""
    out = tmp_path / "run.csv"
    r = subprocess.run([sys.executable, "-m", "turboshaft.cli", "simulate", "--scenario", "fig7", "--out", str(out)],
                       capture_output=True, text=True, timeout=300, preexec_fn=_limited_file_size(120_000))
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert "what was written before it (120,000 bytes" in r.stderr and "run.partial.csv" in r.stderr, r.stderr
    lines = (tmp_path / "run.partial.csv").read_text().splitlines()
    assert lines[0].startswith("t_s,") and len(lines) > 100
    assert [float(x.split(",")[0]) for x in lines[1:-1]] == pytest.approx([0.05 * i for i in range(len(lines) - 2)])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.partial.csv"]


@pytest.mark.slow
@pytest.mark.ros
def test_a_recorder_on_a_full_disk_still_gives_the_results(tmp_path):
    """The recorder stopped on a full disk and launch said the bag "could not be recovered"
    (the copy beside it needed space too); `bag recover` to another disk recovered 1179 messages.
    Now launch recovers into the cache folder, says where, and prints the results from it."""
    small = tmp_path / "small"
    small.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=200k", "tmpfs", str(small)],
                      capture_output=True).returncode != 0:
        pytest.skip("cannot mount a small tmpfs here (not root, or no CAP_SYS_ADMIN)")
    try:
        env = {**os.environ, "TURBOSHAFT_CACHE": str(tmp_path / "cache")}
        r = subprocess.run([sys.executable, "-m", "turboshaft.cli", "launch", "--scenario", "fig7", "--record",
                            str(small / "b.mcap")], capture_output=True, text=True, timeout=600, env=env)
    finally:
        subprocess.run(["umount", str(small)], capture_output=True)
    text = r.stdout + r.stderr
    assert r.returncode == 3 and "No space left on device" in text and "Traceback" not in text, text
    kept = list((tmp_path / "cache" / "recovered").glob("b-*.recovered.mcap"))
    assert len(kept) == 1 and f"results from {kept[0]}" in text, text
    assert "E1_max" in text and "frames: " in text


def _cli(*args, **kw):
    return subprocess.run([sys.executable, "-m", "turboshaft.cli", *args], capture_output=True, text=True, **kw)


@pytest.mark.parametrize("dt", ["5", "1e-9", "nan", "-0.05"])
def test_simulate_refuses_frame_times_it_cannot_integrate(tmp_path, dt):
    r = _cli("simulate", "--scenario", "fig6", "--out", str(tmp_path / "x.csv"), "--dt", dt)
    assert r.returncode == 2 and "--dt must be between" in r.stderr
    assert not (tmp_path / "x.csv").exists()


def test_simulate_interrupted_keeps_every_frame_computed(tmp_path, ctrl_c_reaches_it):
    """Ctrl-C in a long run: the CSV holds the frames computed so far (it held nothing)."""
    out = tmp_path / "long.csv"
    scen = tmp_path / "long.toml"
    scen.write_text("duration = 3000.0\n")
    p = subprocess.Popen([sys.executable, "-m", "turboshaft.cli", "simulate", "--scenario", str(scen), "--out",
                          str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         preexec_fn=ctrl_c_reaches_it)
    deadline = time.monotonic() + 120          # until frames are being written (a fixed 6 s caught it
    while time.monotonic() < deadline:         # still importing on a loaded machine)
        # 100 frames' rows are some 60 kB (a row is ~600 bytes): wait for more than that is written
        if any(f.name != "long.toml" and f.stat().st_size > 90_000 for f in tmp_path.iterdir()):
            break
        time.sleep(0.1)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130 and "interrupted at t =" in err
    lines = out.read_text().splitlines()
    assert len(lines) > 100 and lines[0].startswith("t_s,")
    assert sorted(x.name for x in tmp_path.iterdir()) == ["long.csv", "long.toml"]


@pytest.mark.ros
def test_replay_never_truncates_its_input_and_explains_bad_bags(tmp_path):
    """`replay BAG --offline --out BAG` truncated the bag to 0 bytes; a missing or non-MCAP
    bag gave a traceback."""
    bag = tmp_path / "run.mcap"
    bag.write_bytes(b"\x89MCAP0\r\n" + b"not really a bag" * 10)
    before = bag.read_bytes()
    r = _cli("replay", str(bag), "--offline", "--out", str(tmp_path / "." / "run.mcap"))
    assert r.returncode == 2 and "is the input" in r.stderr and bag.read_bytes() == before
    r = _cli("replay", str(tmp_path / "missing.mcap"), "--offline", "--out", str(tmp_path / "new.mcap"))
    assert r.returncode == 2 and "no bag at" in r.stderr and "Traceback" not in r.stderr
    r = _cli("replay", str(bag), "--offline", "--out", str(tmp_path / "new.mcap"))
    assert r.returncode == 2 and "holds no readable MCAP messages" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "new.mcap").exists()
