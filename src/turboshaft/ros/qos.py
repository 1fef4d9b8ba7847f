"""Quality-of-service profiles of every topic, in one place (the topic table of docs/guide/ros.md).

Everything the estimator needs or produces is reliable with a deep queue (100 frames, 5 s: what
a reliable writer keeps for a reader that has to be sent a frame again) and **volatile**, as ROS
tools and drivers expect: a subscription matches any reliable publisher — rclpy's and
``ros2 topic pub``'s default (reliable, volatile, 10 deep), or another node's transient-local
one — and a late reader (``ros2 topic echo --once``) gets the newest frame, not the oldest one
kept. Nothing is latched: a run is complete because the host publishes frame 0 only once the
slave and the recorder have matched it, and the lockstep keeps it within reach of them
(:mod:`turboshaft.ros.pacing`), not because a history is replayed to late joiners. Diagnostics
are reliable with a short queue (only the latest matters); /clock likewise, volatile (a
``use_sim_time`` node subscribes best-effort, which a reliable writer serves).
"""

import importlib

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from turboshaft.ros import topics

FRAMES = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                    durability=DurabilityPolicy.VOLATILE)
DIAGNOSTICS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
CLOCK = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                   durability=DurabilityPolicy.VOLATILE)

TOPICS = {
    topics.CLOCK: ("rosgraph_msgs/msg/Clock", CLOCK),
    topics.MEASUREMENTS: ("turboshaft_interfaces/msg/EngineMeasurements", FRAMES),
    topics.STATE: ("turboshaft_interfaces/msg/EngineState", FRAMES),
    topics.HEALTH: ("turboshaft_interfaces/msg/HealthEstimate", FRAMES),
    topics.OUTPUT: ("turboshaft_interfaces/msg/AdaptiveOutput", FRAMES),
    topics.DIAGNOSTICS: ("diagnostic_msgs/msg/DiagnosticArray", DIAGNOSTICS),
}


#: The recorder's progress (std_msgs/UInt64: frames of which it holds every topic). In a
#: lockstep run the host stays within ``recorder_lag`` frames of it, so the recorder is never
#: more than that behind the writers' 100-deep history and cannot lose a frame. Not recorded.
PROGRESS_TOPIC = topics.PROGRESS
PROGRESS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
#: topics that carry one message per frame (what the recorder's progress counts)
PER_FRAME = topics.PER_FRAME


def message_class(type_name: str):
    """The Python class of ``pkg/msg/Type`` (e.g. the entries of :data:`TOPICS`)."""
    pkg, _, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.msg"), name)
