"""A bag cut anywhere (a recorder killed, a disk full, a copy interrupted) recovers to every
complete message before the cut: the reader's errors at a cut — its own, an end of file, a record
header cut short (struct.error: 381 of 748 cut points of one bag) — end the read, not the command."""

from __future__ import annotations

import numpy as np
import pytest

from turboshaft.ros.bag import read_partial, recover

# its module fixtures built once, on one worker (make test runs with --dist loadgroup)
pytestmark = pytest.mark.xdist_group("bag_cuts")


def _bag(path, n=400):
    """A finalized MCAP with ``n`` messages on two channels, in small chunks (so many cut points
    fall just after a chunk)."""
    from mcap.writer import CompressionType, Writer

    with open(path, "wb") as f:
        w = Writer(f, chunk_size=1024, compression=CompressionType.ZSTD)
        w.start(profile="ros2", library="test")
        sid = w.register_schema(name="std_msgs/msg/UInt64", encoding="ros2msg", data=b"uint64 data")
        chans = [w.register_channel(topic=t, message_encoding="cdr", schema_id=sid) for t in ("/a", "/b")]
        for i in range(n):
            w.add_message(chans[i % 2], log_time=i, publish_time=i, sequence=i,
                          data=b"\x00\x01\x00\x00" + i.to_bytes(8, "little"))
        w.finish()


def test_any_prefix_of_a_bag_recovers_its_complete_messages(tmp_path):
    src = tmp_path / "full.mcap"
    _bag(src)
    data = src.read_bytes()
    assert len(list(read_partial(str(src)))) == 400
    counts = []
    for cut in sorted(set(np.linspace(9, len(data), 250).astype(int))):
        p = tmp_path / "cut.mcap"
        p.write_bytes(data[:cut])
        got = [int.from_bytes(rec.data[4:], "little") for _t, _s, rec in read_partial(str(p))]
        assert got == list(range(len(got)))                 # in order, none invented, none skipped
        if got:
            out = recover(p, tmp_path / f"rec{cut}.mcap", log=lambda *a: None)
            assert out["messages"] == len(got)
            assert len(list(read_partial(str(tmp_path / f"rec{cut}.mcap")))) == len(got)
        counts.append(len(got))
    assert counts == sorted(counts) and counts[-1] == 400   # more bag, never fewer messages


def test_files_that_are_not_bags_are_said_so(tmp_path, capsys):
    """Empty or random files: `bag info` said "NOT finalized (bag recover repairs it)" with exit 0,
    `bag recover` and live `replay` gave tracebacks. Now each says it is not an MCAP bag, exit 2
    (the commands run in this process, as the console script runs them: a traceback would fail
    the test)."""
    from turboshaft.cli import main

    (tmp_path / "empty.mcap").write_bytes(b"")
    (tmp_path / "random.mcap").write_bytes(np.random.default_rng(0).bytes(5000))
    for name in ("empty.mcap", "random.mcap"):
        f = str(tmp_path / name)
        for args in (["bag", "info", f], ["bag", "recover", f, str(tmp_path / "out.mcap")],
                     ["replay", f, "--offline", "--out", str(tmp_path / "o.mcap")], ["replay", f]):
            rc = main(args)
            err = capsys.readouterr().err
            assert rc == 2 and "is not an MCAP bag" in err, (args, rc, err)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["empty.mcap", "random.mcap"]


def test_a_folder_named_like_a_bag_inside_a_folder_is_no_bag(tmp_path, capsys):
    """Issue 33 (13): `bag info DIR` with a folder x.mcap inside ended in IsADirectoryError."""
    from turboshaft.cli import main

    (tmp_path / "run" / "x.mcap").mkdir(parents=True)
    rc = main(["bag", "info", str(tmp_path / "run")])
    err = capsys.readouterr().err
    assert rc == 2 and "no bag at" in err and "Traceback" not in err, (rc, err)


@pytest.mark.slow
@pytest.mark.ros
def test_a_recorded_bag_recovers_at_every_97th_byte(tmp_path, recorded_bag):
    """A bag the graph recorded, cut at every 97th byte (header, schemas, channels, chunks,
    message indexes, summary, footer): each prefix reads to exactly the messages complete in it,
    in order; every fifth is recovered to a finalized bag holding the same messages."""
    import io

    from mcap.reader import make_reader

    data = recorded_bag["file"].read_bytes()
    full = [(t, rec.log_time, rec.data) for t, _s, rec in read_partial(io.BytesIO(data))]
    with open(recorded_bag["file"], "rb") as f:
        assert len(full) == make_reader(f).get_summary().statistics.message_count > 800
    cuts = sorted({*range(0, len(data), 97), len(data)})
    last = 0
    for i, cut in enumerate(cuts):
        got = [(t, rec.log_time, rec.data) for t, _s, rec in read_partial(io.BytesIO(data[:cut]))]
        assert got == full[:len(got)] and len(got) >= last, cut
        last = len(got)
        if got and i % 5 == 0:
            (tmp_path / "cut.mcap").write_bytes(data[:cut])
            out = recover(tmp_path / "cut.mcap", tmp_path / "rec.mcap", log=lambda *a: None)
            back = [(t, rec.log_time, rec.data) for t, _s, rec in read_partial(str(tmp_path / "rec.mcap"))]
            assert out["messages"] == len(got) and back == got, cut
    assert last == len(full)


@pytest.mark.ros
def test_bags_of_other_schemas_are_refused_and_repeated_frames_not_reestimated(tmp_path, recorded_bag):
    """A std_msgs/String bag on /engine/measurements was "replayed" (50 frames, rc 0), a bag
    without it gave 0 frames and rc 0, duplicated or reversed frames were re-estimated
    silently. Now the first two exit 2 naming what the bag holds; the third estimates each frame
    once, in time order, and says how many it passed over."""
    import subprocess
    import sys

    from mcap.reader import make_reader
    from mcap.writer import CompressionType, Writer

    from turboshaft.ros import topics

    def cli(*args):
        return subprocess.run([sys.executable, "-m", "turboshaft.cli", *args], capture_output=True, text=True,
                              timeout=300)

    def write(path, messages, schema=None):
        with open(path, "wb") as f:
            w = Writer(f, compression=CompressionType.ZSTD)
            w.start(profile="ros2", library="test")
            chans = {}
            for topic, sname, stext, log_time, payload in messages:
                if topic not in chans:
                    sid = w.register_schema(name=sname, encoding="ros2msg", data=stext)
                    chans[topic] = w.register_channel(topic=topic, message_encoding="cdr", schema_id=sid)
                w.add_message(chans[topic], log_time=log_time, publish_time=log_time, data=payload)
            w.finish()

    string = [(topics.MEASUREMENTS, "std_msgs/msg/String", b"string data", i, b"\x00\x01\x00\x00\x02\x00\x00\x00a\x00")
              for i in range(50)]
    write(tmp_path / "string.mcap", string)
    write(tmp_path / "other.mcap", [("/chatter", *s[1:]) for s in string])
    for name, message in (("string.mcap", "holds std_msgs/msg/String, not turboshaft_interfaces/msg/EngineMeasurements"),
                          ("other.mcap", "holds no /engine/measurements (its topics: /chatter)")):
        for args in (["replay", str(tmp_path / name), "--offline", "--out", str(tmp_path / "o.mcap")],
                     ["replay", str(tmp_path / name)]):
            r = cli(*args)
            assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr, (args, r.stderr)
            assert not (tmp_path / "o.mcap").exists()

    # the recorded bag's frames, then frames 100-129 again and 100 back to 91 (reversed)
    with open(recorded_bag["file"], "rb") as f:
        reader = make_reader(f)
        msgs = [(ch.topic, sc.name, sc.data, m.log_time, m.data)
                for sc, ch, m in reader.iter_messages(topics=list(topics.HOST))]
    frames = [m for m in msgs if m[0] == topics.MEASUREMENTS][:161]
    assert len(frames) == 161
    write(tmp_path / "clean.mcap", frames)
    write(tmp_path / "messy.mcap", frames + frames[100:130] + frames[100:90:-1])
    out = {}
    for name in ("clean", "messy"):
        r = cli("replay", str(tmp_path / f"{name}.mcap"), "--offline", "--out", str(tmp_path / f"{name}.out.mcap"))
        assert r.returncode == 0, r.stderr
        out[name] = r.stdout + r.stderr
        with open(tmp_path / f"{name}.out.mcap", "rb") as f:
            out[name + "_health"] = [_estimate(m.data) for _s, ch, m in make_reader(f).iter_messages(topics=[topics.HEALTH])]
    assert "replayed 161 frames" in out["clean"] and "passed" not in out["clean"]
    assert "replayed 161 frames" in out["messy"] and "40 frames out of order (repeated, stamped before" in out["messy"]
    assert len(out["messy_health"]) == 161
    assert out["messy_health"] == out["clean_health"]                   # the same estimates, bit for bit


def _estimate(data: bytes) -> tuple:
    """A HealthEstimate's stamp, estimate and envelope flag (not its wall-clock compute time)."""
    from rclpy.serialization import deserialize_message
    from turboshaft_interfaces.msg import HealthEstimate

    m = deserialize_message(data, HealthEstimate)
    h = m.health
    return (m.header.stamp.sec, m.header.stamp.nanosec, h.d_com, h.d_gas, h.d_pow, m.in_envelope)
