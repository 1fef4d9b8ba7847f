"""The one place that holds the Jazzy ending of a node's ``main`` (ros2/demos style):
init, make the node, run it, and on Ctrl-C or an external shutdown destroy it and shut down.

Nodes spin on rclpy's single-threaded executor: a node's callbacks run one at a time, so its
state needs no lock. (The experimental EventsExecutor of rclpy 7.1 was measured here: its
``spin()`` and ``spin_until_future_complete()`` never return, and through ``spin_once`` it was
no faster on the lockstep benchmark, 568 against 663 frames/s.)

A node's last messages are not lost when it ends: before it is destroyed, ``run_node`` waits
(up to ``ACK_WAIT``) until every reliable subscriber has acknowledged what each of its
publishers sent. A reliable writer destroyed with data still unacknowledged drops them: a
sample lost on the way, or not yet read, is never sent again. Measured here: a node publishing
50 messages of 20 kB and ending at once delivered 2-50 of them in five runs; the host's last
frame (its /clock, measurements and state) went missing from a bag in CI while the slave, which
had read them, answered it."""

from __future__ import annotations

import time
from collections.abc import Callable

import rclpy
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException

#: the longest a node's end waits for its subscribers' acknowledgements, in s: a reliable
#: writer repeats unacknowledged data at its heartbeat (Fast DDS: every 3 s; 0.1 s in the
#: project's profile, ros/discovery.xml), and a subscriber that died never answers
ACK_WAIT = 5.0


def _sent_all(node) -> bool:
    """Wait until every reliable subscriber acknowledged each publisher's data (``ACK_WAIT``
    at most, over all publishers); False if some data stayed unacknowledged."""
    if not rclpy.ok(context=node.context):
        return True        # shut down from outside (Ctrl-C): nothing can be sent any more
    deadline = time.monotonic() + ACK_WAIT
    acked = True
    for pub in list(node.publishers):
        left = deadline - time.monotonic()
        try:
            acked = pub.wait_for_all_acked(Duration(nanoseconds=max(0, int(left * 1e9)))) and acked
        except Exception:  # a publisher already destroyed, a context gone: nothing more to send
            return acked
    return acked


def run_node(make: Callable[[], object], work: Callable[[object], None] | None = None, args=None,
             on_exit: Callable[[object], None] | None = None) -> int:
    """``make()`` builds the node after ``rclpy.init(args)``; ``work(node)`` runs it (spin by
    default); ``on_exit(node)`` runs before the node is destroyed (e.g. to finalize a file)."""
    import sys

    from rclpy.exceptions import ParameterException

    rclpy.init(args=args)
    node = None
    code = 0
    try:
        node = make()
        (work or rclpy.spin)(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ValueError, ParameterException) as exc:   # bad parameters or inputs at start-up: say so, no traceback
        print(f"{sys.argv[0]}: cannot start: {exc}", file=sys.stderr, flush=True)
        code = 2
    finally:
        if node is not None:
            if on_exit is not None:
                on_exit(node)
            if not _sent_all(node):
                print(f"{sys.argv[0]}: some messages were not acknowledged within {ACK_WAIT:.0f} s "
                      "(a subscriber gone?)", file=sys.stderr, flush=True)
            node.destroy_node()
        rclpy.try_shutdown()
    return code
