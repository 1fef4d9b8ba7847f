"""``turboshaft replay BAG``: publish a bag's recorded /engine/measurements and /clock again (at
the recorded pace times ``rtf``) so that a slave re-estimates live; with ``--offline --out NEW``,
run the adaptive model on the bag directly, as fast as it goes, and write a new bag: the
original host topics copied byte for byte, and fresh /adaptive/health and /adaptive/output."""

from __future__ import annotations

import math
import os
import time
from pathlib import Path

from turboshaft.ros import qos, topics
from turboshaft.ros.bag import schema_text
from turboshaft.ros.ordering import MAX_JUMP, FrameOrder

HOST_TOPICS = topics.HOST
#: what a replay leaves out, in the slave's own terms (:mod:`turboshaft.ros.ordering`)
OUT_OF_ORDER = f"repeated, stamped before the one ahead of them, or over {MAX_JUMP:g} s ahead"


def in_time_order() -> FrameOrder:
    """The slave's frame gate for a bag: one run, so a silence never starts a new one."""
    return FrameOrder(new_run_after=math.inf)


def offline(bag: str, out: str, model_file: str | None = None, log=print) -> dict:
    from mcap.reader import make_reader
    from mcap.writer import CompressionType, Writer
    from rclpy.serialization import deserialize_message, serialize_message

    from turboshaft.adaptive import AdaptiveModel
    from turboshaft.errors import MeasurementError
    from turboshaft.fileio import atomic_output
    from turboshaft.ros import convert
    from turboshaft.ros.bag import check_frames, is_finalized, recover, resolve

    bag = str(resolve(bag))
    if Path(out).exists() and Path(out).resolve() == Path(bag).resolve():
        pass  # refused below by atomic_output, before anything is read
    elif not is_finalized(bag):
        fixed = Path(out).with_name(Path(bag).stem + ".recovered.mcap")
        recover(bag, fixed, log=log)
        log(f"{bag} was not finalized (its recorder was killed?): replaying the recovered copy {fixed}")
        bag = str(fixed)
    check_frames(bag)
    model = AdaptiveModel(model_file)
    t0 = time.perf_counter()
    counts = {"frames": 0, "refused": 0, "out_of_order": 0}
    order = in_time_order()
    with open(bag, "rb") as fin, atomic_output(out, "wb", inputs=[bag]) as fout:
        reader = make_reader(fin)
        w = Writer(fout, chunk_size=64 * 1024, compression=CompressionType.ZSTD)
        w.start(profile="ros2", library="turboshaft replay")
        channels = {}
        for topic, (type_name, _) in qos.TOPICS.items():
            if topic == topics.DIAGNOSTICS:
                continue
            sid = w.register_schema(name=type_name, encoding="ros2msg", data=schema_text(type_name).encode())
            channels[topic] = w.register_channel(topic=topic, message_encoding="cdr", schema_id=sid,
                                                 metadata={"offered_qos_profiles": ""})
        meas_cls = qos.message_class(qos.TOPICS[topics.MEASUREMENTS][0])
        seq = {t: 0 for t in channels}
        for _schema, channel, message in reader.iter_messages(topics=list(HOST_TOPICS)):
            w.add_message(channels[channel.topic], log_time=message.log_time, data=message.data,
                          publish_time=message.publish_time, sequence=seq[channel.topic])
            seq[channel.topic] += 1
            if channel.topic != topics.MEASUREMENTS:
                continue
            msg = deserialize_message(message.data, meas_cls)
            if order.check(msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9, 0.0) is not None:
                counts["out_of_order"] += 1       # estimated once, in time order, as the slave does
                continue
            try:
                r = model.update(convert.measurements_from_msg(msg))
            except MeasurementError as exc:
                counts["refused"] += 1
                r = model.held(f"frame refused: {exc}")     # as the slave publishes it
                if r is None:
                    continue
            counts["frames"] += 1
            for topic, out_msg in ((topics.HEALTH, convert.health_estimate_msg(r, msg.header.stamp, model.method)),
                                   (topics.OUTPUT, convert.output_msg(r, msg.header.stamp))):
                w.add_message(channels[topic], log_time=message.log_time, data=serialize_message(out_msg),
                              publish_time=message.publish_time, sequence=seq[topic])
                seq[topic] += 1
        w.finish()
    wall = time.perf_counter() - t0
    counts.update(wall_s=wall, frames_per_s=counts["frames"] / wall if wall else 0.0)
    log(f"replayed {counts['frames']} frames offline in {wall:.2f} s ({counts['frames_per_s']:.0f} frames/s); "
        f"wrote {out}")
    if counts["out_of_order"]:
        log(f"replay: {counts['out_of_order']} frames out of order ({OUT_OF_ORDER}) were copied but not estimated "
            "(the adaptive model runs forward in time)")
    return counts


def _stamp_ns(data: bytes) -> int:
    """The first field's time of a CDR message whose first field is a Header or a Time (the
    frames and /clock): int32 sec, uint32 nanosec after the 4-byte encapsulation header."""
    import struct

    order = "<" if data[1] & 1 else ">"               # 0x0001: CDR little-endian, 0x0000: big-endian
    sec, nsec = struct.unpack_from(f"{order}iI", data, 4)
    return sec * 1_000_000_000 + nsec


def live(bag: str, rtf: float = 1.0, log=print, wait_subscriber: float = 10.0, answer_timeout: float = 2.0) -> int:
    """Publish the recorded host topics again, raw. ``rtf`` > 0 paces them by the frames' own
    stamps (simulated time; a lockstep bag's log times are the recorder's wall clock, not the
    flight's) at ``rtf`` x real time; ``rtf`` 0 is lockstep: each frame waits (up to
    ``answer_timeout`` [s]) for a slave's estimate of it, so none is dropped from a queue. Waits
    up to ``wait_subscriber`` [s] for a subscriber, and publishes nothing when none came. Returns
    0, or 3 when no one subscribed or (in lockstep) frames went unanswered, saying which."""
    import rclpy
    from mcap.reader import make_reader
    from turboshaft_interfaces.msg import HealthEstimate

    rclpy.init()
    node = rclpy.create_node("turboshaft_replay")
    pubs = {t: node.create_publisher(qos.message_class(qos.TOPICS[t][0]), t, qos.TOPICS[t][1])
            for t in (topics.CLOCK, topics.MEASUREMENTS)}
    answered: set[int] = set()
    node.create_subscription(HealthEstimate, topics.HEALTH,
                             lambda m: answered.add(m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec),
                             qos.FRAMES)
    n, unanswered, subscribed, skipped, order = 0, 0, False, 0, in_time_order()
    try:
        deadline = time.monotonic() + wait_subscriber
        while pubs[topics.MEASUREMENTS].get_subscription_count() == 0 and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
        subscribed = pubs[topics.MEASUREMENTS].get_subscription_count() > 0
        if not subscribed:
            # frames published to no one are lost: stop here rather than play the whole bag to nobody
            log(f"replay: nobody subscribed to {topics.MEASUREMENTS} within {wait_subscriber:g} s on ROS_DOMAIN_ID="
                f"{os.environ.get('ROS_DOMAIN_ID', '0')}: nothing was published. Start a slave first (turboshaft "
                "launch --only slave, in another terminal) and give its domain: turboshaft replay BAG --domain-id N")
            return 3
        with open(bag, "rb") as f:
            first = None
            t_start = time.monotonic()
            for _s, channel, message in make_reader(f).iter_messages(topics=list(pubs)):
                stamp = _stamp_ns(message.data)
                if channel.topic == topics.MEASUREMENTS and order.check(stamp * 1e-9, 0.0) is not None:
                    skipped += 1                 # out of order: not published again
                    continue
                first = stamp if first is None else first
                if rtf > 0:
                    due = t_start + (stamp - first) * 1e-9 / rtf
                    while time.monotonic() < due:
                        rclpy.spin_once(node, timeout_sec=max(0.0, min(0.01, due - time.monotonic())))
                pubs[channel.topic].publish(message.data)   # the stored bytes, not re-serialized
                if channel.topic != topics.MEASUREMENTS:
                    continue
                n += 1
                if rtf == 0 and subscribed:
                    end = time.monotonic() + answer_timeout
                    while stamp not in answered and time.monotonic() < end:
                        rclpy.spin_once(node, timeout_sec=0.005)
                    unanswered += stamp not in answered
        rclpy.spin_once(node, timeout_sec=0.2)
        subscribed = subscribed or pubs[topics.MEASUREMENTS].get_subscription_count() > 0
        log(f"published {n} measurement frames from {bag}" + (f" in lockstep: {n - unanswered} answered, "
                                                              f"{unanswered} not within {answer_timeout:g} s"
                                                              if rtf == 0 and subscribed else ""))
        if skipped:
            log(f"replay: {skipped} frames out of order ({OUT_OF_ORDER}) were not published")
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 3 if unanswered else 0
