"""When the host publishes its next frame: the lockstep bookkeeping, apart from the node.

In lockstep (rtf 0) frame n+1 goes out once frame n has been estimated and, with a recorder,
once the recorder holds every topic of the frames up to ``recorder_lag`` behind; a watchdog
goes on after ``timeout`` seconds without either. At the end the host waits up to
``timeout`` for the last estimate. :class:`Pacing` holds those counts and times; the node
(:mod:`turboshaft.ros.host`) owns the timers and calls it. No rclpy here: tested alone
(``tests/ros/test_host_rules.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

#: the host logs ``PROGRESS_MARK <t> of <duration> s simulated`` every PROGRESS_EVERY wall seconds;
#: the launcher reads the last such line from the host's log for its own progress line
PROGRESS_MARK = "progress:"
#: ... and ``FIRST_FRAME_MARK frame 0 at t = ...`` once the graph is complete and the run begins
FIRST_FRAME_MARK = "graph complete:"
PROGRESS_EVERY = 5.0


@dataclass
class Pacing:
    """The lockstep state of one run: ``n`` the last frame published, ``answered`` the last
    frame estimated, ``recorded`` how many frames the recorder holds (frames 0 .. recorded-1),
    ``recorder_lag`` (-1: no recorder), ``timeout`` [s], times on the caller's monotonic clock [s]."""

    recorder_lag: int = -1
    timeout: float = 2.0
    n: int = 0
    answered: int = -1
    recorded: int = 0
    last_advance: float | None = None
    ending_at: float | None = None

    def on_estimate(self, frame: int) -> None:
        self.answered = max(self.answered, frame)

    def on_progress(self, frames: int) -> None:
        self.recorded = max(self.recorded, frames)

    def behind(self) -> bool:
        """Frame n not yet estimated, or the recorder more than recorder_lag frames behind it."""
        if self.answered < self.n:
            return True
        return self.recorder_lag >= 0 and self.recorded < self.n - self.recorder_lag

    def advanced(self, now: float) -> None:
        """Frame n + 1 is out."""
        self.n += 1
        self.last_advance = now

    def overdue(self, now: float) -> str | None:
        """None, or (after ``timeout`` without an advance) what the run is waiting for."""
        if self.ending_at is not None or self.last_advance is None or now - self.last_advance < self.timeout:
            return None
        if self.answered < self.n:
            return f"no estimate for frame {self.n} within {self.timeout} s; going on"
        return f"the recorder holds {self.recorded} frames at frame {self.n} after {self.timeout} s; going on"

    def begin_end(self, now: float) -> None:
        """The last frame is out: its estimate has ``timeout`` to arrive."""
        self.ending_at = now + self.timeout

    @property
    def ending(self) -> bool:
        return self.ending_at is not None

    def ended(self, now: float) -> bool:
        return self.ending_at is not None and (self.answered >= self.n or now >= self.ending_at)
