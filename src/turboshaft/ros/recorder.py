"""Recorder: subscribes to the project's topics and writes the serialized messages, as they
arrive, to an MCAP bag (see :mod:`.bag`). Chunks of 64 KiB: a recorder killed outright loses
at most its last unfinished chunk; SIGINT/SIGTERM finalize the file (summary and footer).

``OUT`` ending in ``.mcap`` is one file. Any other ``OUT`` is a rosbag2 bag directory:
``OUT/<name>_0.mcap`` and, when the recording is finalized, ``OUT/metadata.yaml`` as rosbag2
writes it (what ``ros2 bag play OUT`` and rosbags' rosbag2 reader look for).

Log times are the receive time on the node's clock (rosbag2's convention): system time, or
the simulated time of ``/clock`` with ``--ros-args -p use_sim_time:=true``.

Run: ``python -m turboshaft.ros.recorder bags/run.mcap`` or ``... bags/run``
"""

from __future__ import annotations

import argparse
import signal
import sys
import time
from pathlib import Path

import rclpy
from mcap.writer import CompressionType, Writer
from rclpy.node import Node

from turboshaft.ros import qos
from turboshaft.ros import topics as ros_topics
from turboshaft.ros.bag import schema_text
from turboshaft.ros.lifecycle import run_node


class _FlushingFile:
    """A binary file that hands every write to the OS at once (full writes, then flush), so each
    finished chunk survives the recorder being killed."""

    def __init__(self, f):
        self._f = f

    def write(self, data) -> int:
        n = self._f.write(data)
        self._f.flush()
        return n

    def tell(self) -> int:
        return self._f.tell()

    def close(self) -> None:
        self._f.close()


class RecorderNode(Node):
    def __init__(self, path: Path, topics=None, delay_ms: float = 0.0, namespaces=None):
        super().__init__("recorder")
        from std_msgs.msg import UInt64

        self._progress_msg = UInt64
        self.pub_progress = self.create_publisher(UInt64, ros_topics.relative(qos.PROGRESS_TOPIC), qos.PROGRESS)
        self._complete = 0
        self.delay_s = max(0.0, float(delay_ms)) / 1000.0   # fault injection: a slow disk
        self.bag_dir = None
        if path.suffix != ".mcap":
            self.bag_dir = path
            path.mkdir(parents=True, exist_ok=True)
            path = path / f"{path.name}_0.mcap"
        path.parent.mkdir(parents=True, exist_ok=True)
        self._first_ns = None
        self._last_ns = None
        self._file = _FlushingFile(open(path, "wb"))
        self.writer = Writer(self._file, chunk_size=64 * 1024, compression=CompressionType.ZSTD)
        self.writer.start(profile="ros2", library="turboshaft recorder")
        self.counts: dict[str, int] = {}
        self._channels = {}
        #: full name recorded -> the topic's name in the root namespace (its type and QoS)
        self.base: dict[str, str] = {}
        schemas: dict[str, int] = {}
        for topic in topics or qos.TOPICS:
            type_name, profile = qos.TOPICS[topic]
            if type_name not in schemas:
                schemas[type_name] = self.writer.register_schema(name=type_name, encoding="ros2msg",
                                                                 data=schema_text(type_name).encode("utf-8"))
            # recorded under the full name its subscription resolves to (this node's namespace),
            # or under each of ``namespaces`` (a twin's engines; the global topics once)
            if namespaces and topic not in ros_topics.GLOBAL:
                names = [ros_topics.namespaced(ns, topic) for ns in namespaces]
            else:
                names = [self.resolve_topic_name(ros_topics.relative(topic))]
            for full in names:
                self.base[full] = topic
                cid = self.writer.register_channel(topic=full, message_encoding="cdr", schema_id=schemas[type_name],
                                                   metadata={"offered_qos_profiles": ""})
                self._channels[full] = cid
                self.counts[full] = 0
                self.create_subscription(qos.message_class(type_name), full, self._make_callback(full), profile,
                                         raw=True)
        self._per_frame = [full for full, topic in self.base.items() if topic in qos.PER_FRAME]
        self.path = path
        self.get_logger().info(f"recording {len(self._channels)} topics to {path}")

    def _make_callback(self, topic: str):
        cid = self._channels[topic]

        clock = self.get_clock()

        def on_message(data: bytes) -> None:
            # receive time on the node's clock, as rosbag2 records: system time, or the
            # simulated /clock with use_sim_time (0 until the first /clock arrives)
            now = clock.now().nanoseconds
            if self._first_ns is None:
                self._first_ns = now
            self._last_ns = now
            self.writer.add_message(channel_id=cid, log_time=now, data=data, publish_time=now,
                                    sequence=self.counts[topic])
            self.counts[topic] += 1
            if self.delay_s:
                time.sleep(self.delay_s)
            if self.base[topic] in qos.PER_FRAME:
                complete = min(self.counts[t] for t in self._per_frame)
                if complete > self._complete:
                    self._complete = complete
                    self.pub_progress.publish(self._progress_msg(data=complete))

        return on_message

    def close(self) -> None:
        self.writer.finish()
        self._file.close()
        if self.bag_dir is not None:
            (self.bag_dir / "metadata.yaml").write_text(self.metadata_yaml())
        self.get_logger().info(f"closed {self.path}: " + ", ".join(f"{t} {n}" for t, n in self.counts.items()))

    def metadata_yaml(self) -> str:
        """rosbag2's metadata.yaml (format version 8) for the recorded file."""
        t0 = self._first_ns or 0
        dur = (self._last_ns or t0) - t0
        total = sum(self.counts.values())
        topics = []
        for topic, n in self.counts.items():
            type_name = qos.TOPICS[self.base[topic]][0]
            topics.append(f"""    - topic_metadata:
        name: {topic}
        type: {type_name}
        serialization_format: cdr
        offered_qos_profiles: ""
        type_description_hash: ""
      message_count: {n}""")
        name = self.path.name
        return f"""rosbag2_bagfile_information:
  version: 8
  storage_identifier: mcap
  duration:
    nanoseconds: {dur}
  starting_time:
    nanoseconds_since_epoch: {t0}
  message_count: {total}
  topics_with_message_count:
{chr(10).join(topics)}
  compression_format: ""
  compression_mode: ""
  relative_file_paths:
    - {name}
  files:
    - path: {name}
      starting_time:
        nanoseconds_since_epoch: {t0}
      duration:
        nanoseconds: {dur}
      message_count: {total}
  custom_data: ~
  ros_distro: jazzy
"""


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m turboshaft.ros.recorder")
    parser.add_argument("out")
    parser.add_argument("--delay-ms", type=float, default=0.0,
                        help="fault injection: sleep this long after writing each message (a slow disk)")
    parser.add_argument("--namespaces", nargs="+", metavar="NS",
                        help="record the graph of each of these namespaces (a twin's engines: /engine1 /engine2)")
    args, ros_args = parser.parse_known_args(argv)
    signal.signal(signal.SIGTERM, lambda *_: rclpy.try_shutdown())
    return run_node(lambda: RecorderNode(Path(args.out), delay_ms=args.delay_ms, namespaces=args.namespaces),
                    args=[sys.argv[0], *ros_args],
                    on_exit=lambda node: node.close())


if __name__ == "__main__":
    sys.exit(main())
