"""The one place that holds the Jazzy ending of a node's ``main`` (ros2/demos style):
init, make the node, run it, and on Ctrl-C or an external shutdown destroy it and shut down.

Nodes spin on rclpy's single-threaded executor: a node's callbacks run one at a time, so its
state needs no lock. (The experimental EventsExecutor of rclpy 7.1 was measured here: its
``spin()`` and ``spin_until_future_complete()`` never return, and through ``spin_once`` it was
no faster on the lockstep benchmark, 568 against 663 frames/s.)"""

from __future__ import annotations

from collections.abc import Callable

import rclpy
from rclpy.executors import ExternalShutdownException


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
            node.destroy_node()
        rclpy.try_shutdown()
    return code
