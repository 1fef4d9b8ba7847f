"""MCAP bags as rosbag2's MCAP storage reads them: profile ``ros2``, one ``ros2msg`` schema per
type (the .msg text, then each dependency after a line of 80 ``=`` and ``MSG: pkg/Type``),
channels with ``cdr`` encoding. No rclpy here: schemas come from the installed .msg files."""

from __future__ import annotations

import os
import re
import sys
from contextlib import nullcontext
from pathlib import Path

from turboshaft.errors import TurboshaftError

_PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32", "uint32",
               "int64", "uint64", "string", "wstring", "duration", "time"}
SEPARATOR = "=" * 80


class BagError(TurboshaftError, ValueError):
    """A file that is not a bag, or a bag with nothing readable in it."""


def share_dir() -> Path:
    return Path(sys.prefix) / "share"


def msg_text(pkg: str, name: str) -> str:
    path = share_dir() / pkg / "msg" / f"{name}.msg"
    return path.read_text(encoding="utf-8")


def _field_types(text: str, pkg: str) -> list[tuple[str, str]]:
    deps = []
    for line in text.splitlines():
        code = line.split("#", 1)[0].strip()
        if not code or "=" in code.split()[0] or len(code.split()) < 2:
            continue
        typ = re.sub(r"(\[.*\]|<=\d+)$", "", code.split()[0])
        typ = re.sub(r"<=\d+", "", typ)
        if typ in _PRIMITIVES:
            continue
        if "/" in typ:
            p, n = typ.split("/")[0], typ.split("/")[-1]
        else:
            p, n = pkg, typ
        deps.append((p, n))
    return deps


def schema_text(type_name: str) -> str:
    """The ros2msg schema of ``pkg/msg/Type`` with all its dependencies, depth first."""
    pkg, _, name = type_name.split("/")
    main = msg_text(pkg, name)
    seen: list[tuple[str, str]] = []

    def visit(p: str, n: str) -> None:
        for dep in _field_types(msg_text(p, n), p):
            if dep not in seen:
                seen.append(dep)
                visit(*dep)

    visit(pkg, name)
    parts = [main.rstrip("\n")]
    for p, n in seen:
        parts.append(f"{SEPARATOR}\nMSG: {p}/{n}\n{msg_text(p, n).rstrip()}")
    return "\n".join(parts) + "\n"


def read_partial(path):
    """Yield (topic, schema name, message record) from a bag that may have been cut short (its
    recorder killed): records are read in order up to the last complete chunk; the truncated
    tail is ignored. Finalized bags read the same way. ``path``: a file name, or a binary file
    object open for reading."""
    from mcap.records import Channel, Message, Schema
    from mcap.stream_reader import StreamReader

    schemas, channels = {}, {}
    with (open(path, "rb") if isinstance(path, (str, os.PathLike)) else nullcontext(path)) as f:
        try:
            for rec in StreamReader(f, skip_magic=False, emit_chunks=False).records:
                if isinstance(rec, Schema):
                    schemas[rec.id] = rec
                elif isinstance(rec, Channel):
                    channels[rec.id] = rec
                elif isinstance(rec, Message) and rec.channel_id in channels:
                    ch = channels[rec.channel_id]
                    yield ch.topic, schemas.get(ch.schema_id), rec    # None: a schemaless channel
        except _torn_errors():
            return


MAGIC = b"\x89MCAP0\r\n"


def _torn_errors() -> tuple:
    """What the MCAP stream reader raises at a cut: its own errors, an end of file, and the
    struct.error of a record header cut after a chunk (381 of 748 cut points of one bag)."""
    import struct

    from mcap.exceptions import McapError

    return (McapError, EOFError, ValueError, KeyError, struct.error)


def resolve(path) -> Path:
    """The MCAP file of a bag: ``path`` itself, or the one ``.mcap`` file of a rosbag2 bag folder
    (``NAME/NAME_0.mcap`` beside ``metadata.yaml``, what ``launch --record bags/NAME`` writes).
    FileNotFoundError, saying what a bag is, otherwise; :class:`BagError` for a file that does
    not begin as an MCAP file does (empty, random, another format)."""
    p = Path(path)
    if p.is_file():
        with open(p, "rb") as f:
            head = f.read(len(MAGIC))
        if head != MAGIC:
            raise BagError(f"{p} is not an MCAP bag ({'empty' if not head else 'it does not begin with the MCAP magic'})")
        return p
    if p.is_dir():
        files = sorted(f for f in p.glob("*.mcap") if f.is_file())    # a folder named x.mcap is no bag
        if len(files) == 1:
            return resolve(files[0])
        if len(files) > 1:
            raise FileNotFoundError(f"{p} holds {len(files)} MCAP files ({', '.join(f.name for f in files)}): "
                                    "name the one to read")
    raise FileNotFoundError(f"no bag at {p} (a .mcap file, or a rosbag2 folder holding one)")


def check_frames(path, topics=None) -> dict[str, int]:
    """{topic: messages} of a finalized bag's ``topics`` (default: the measurement frames) after
    checking that it is a project bag: each topic present, recorded with this package's message
    definition (schema name and text), and not empty. :class:`BagError` otherwise, naming what
    the bag holds instead (a std_msgs/String bag on /engine/measurements was "replayed" as 50
    frames)."""
    from mcap.reader import make_reader

    from turboshaft.ros import qos
    from turboshaft.ros import topics as names

    wanted = tuple(topics or (names.MEASUREMENTS,))
    with open(path, "rb") as f:
        try:
            summary = make_reader(f).get_summary()
        except _torn_errors() as exc:
            raise BagError(f"{path}: its summary cannot be read ({type(exc).__name__}): run turboshaft bag recover") from None
    if summary is None:
        raise BagError(f"{path} has no summary section: run turboshaft bag recover on it first")
    by_topic = {c.topic: c for c in summary.channels.values()}
    counts = summary.statistics.channel_message_counts if summary.statistics else {}
    found = {}
    for topic in wanted:
        ch = by_topic.get(topic)
        if ch is None:
            raise BagError(f"{path} holds no {topic} (its topics: {', '.join(sorted(by_topic)) or 'none'}): "
                           "not a turboshaft bag")
        expected = qos.TOPICS[topic][0]
        schema = summary.schemas.get(ch.schema_id)
        if schema is None or schema.name != expected:
            raise BagError(f"{path}: {topic} holds {schema.name if schema else 'schemaless messages'}, not {expected}")
        if schema.data.decode(errors="replace") != schema_text(expected):
            raise BagError(f"{path}: {topic} was recorded with another definition of {expected} than this "
                           "package's (an older or newer turboshaft_interfaces): its fields would be misread")
        found[topic] = counts.get(ch.id, 0)
        if not found[topic]:
            raise BagError(f"{path}: {topic} is empty: no frames to replay")
    return found


def is_finalized(path) -> bool:
    """True when the bag ends with the MCAP footer magic (its recorder finished it)."""
    p = Path(path)
    if p.stat().st_size < 2 * len(MAGIC):
        return False
    with open(p, "rb") as f:
        head = f.read(len(MAGIC))
        f.seek(-len(MAGIC), 2)
        return head == MAGIC and f.read(len(MAGIC)) == MAGIC


def recover(src, dst, log=print) -> dict:
    """Rewrite a bag whose recorder was killed (no footer, maybe a torn last chunk) as a
    finalized bag with every complete record it holds: the same schemas, channels (with their
    metadata) and messages in order. ``dst`` must not be ``src``; it appears only when complete."""
    from mcap.records import Channel, Message, Schema
    from mcap.stream_reader import StreamReader
    from mcap.writer import CompressionType, Writer

    from turboshaft.fileio import atomic_output

    src, dst = resolve(src), Path(dst)
    counts = {"schemas": 0, "channels": 0, "messages": 0, "complete": True}
    with open(src, "rb") as fin, atomic_output(dst, "wb", inputs=[src]) as fout:
        w = Writer(fout, chunk_size=64 * 1024, compression=CompressionType.ZSTD)
        w.start(profile="ros2", library="turboshaft bag recover")
        schema_ids, channel_ids = {}, {}
        try:
            for rec in StreamReader(fin, skip_magic=False, emit_chunks=False).records:
                if isinstance(rec, Schema) and rec.id not in schema_ids:
                    schema_ids[rec.id] = w.register_schema(name=rec.name, encoding=rec.encoding, data=rec.data)
                    counts["schemas"] += 1
                elif isinstance(rec, Channel) and rec.id not in channel_ids:
                    channel_ids[rec.id] = w.register_channel(topic=rec.topic, message_encoding=rec.message_encoding,
                                                             schema_id=schema_ids.get(rec.schema_id, 0),
                                                             metadata=dict(rec.metadata))
                    counts["channels"] += 1
                elif isinstance(rec, Message) and rec.channel_id in channel_ids:
                    w.add_message(channel_ids[rec.channel_id], log_time=rec.log_time, data=rec.data,
                                  publish_time=rec.publish_time, sequence=rec.sequence)
                    counts["messages"] += 1
        except _torn_errors():
            counts["complete"] = False           # the torn tail of a killed recorder
        if not counts["messages"]:
            raise BagError(f"{src} holds no readable MCAP messages: nothing to recover")
        w.finish()
    log(f"recovered {counts['messages']} messages on {counts['channels']} channels from {src} into {dst}")
    return counts
