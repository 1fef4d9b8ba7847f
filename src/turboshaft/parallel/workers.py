"""Local worker processes that end with the process that started them.

A :class:`~concurrent.futures.ProcessPoolExecutor`'s workers wait on their call queue; when
their parent is killed outright (``kill -9``, the OOM killer) nothing tells them, and they stay
alive, reparented to init (two of them for over a minute after ``train --tracking`` was killed,
measured). :func:`process_pool` gives each worker, on Linux, a parent-death signal
(``prctl(PR_SET_PDEATHSIG, SIGKILL)``, see prctl(2)), and checks the parent is still the one that
asked (it may have died before the call).
"""

from __future__ import annotations

import os
import signal
import sys

_PR_SET_PDEATHSIG = 1


def die_with_parent(parent: int) -> None:
    """Pool initializer: this process is killed when ``parent`` (its parent's pid) dies."""
    if sys.platform.startswith("linux"):
        import ctypes

        try:
            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent:        # the parent died before the signal was armed
        os._exit(1)


def process_pool(workers: int, spawn: bool = False):
    """A ProcessPoolExecutor of ``workers`` processes (``spawn``: started fresh, not forked)
    whose workers end with this process."""
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context

    return ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn") if spawn else None,
                               initializer=die_with_parent, initargs=(os.getpid(),))
