"""MCAP bags as rosbag2's MCAP storage reads them: profile ``ros2``, one ``ros2msg`` schema per
type (the .msg text, then each dependency after a line of 80 ``=`` and ``MSG: pkg/Type``),
channels with ``cdr`` encoding. No rclpy here: schemas come from the installed .msg files."""

from __future__ import annotations

import re
import sys
from pathlib import Path

_PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32", "uint32",
               "int64", "uint64", "string", "wstring", "duration", "time"}
SEPARATOR = "=" * 80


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


def read_partial(path: str):
    """Yield (topic, schema name, message record) from a bag that may have been cut short (its
    recorder killed): records are read in order up to the last complete chunk; the truncated
    tail is ignored. Finalized bags read the same way."""
    from mcap.exceptions import McapError
    from mcap.records import Channel, Message, Schema
    from mcap.stream_reader import StreamReader

    schemas, channels = {}, {}
    with open(path, "rb") as f:
        try:
            for rec in StreamReader(f, skip_magic=False, emit_chunks=False).records:
                if isinstance(rec, Schema):
                    schemas[rec.id] = rec
                elif isinstance(rec, Channel):
                    channels[rec.id] = rec
                elif isinstance(rec, Message):
                    ch = channels[rec.channel_id]
                    yield ch.topic, schemas[ch.schema_id], rec
        except (McapError, EOFError, ValueError):
            return
