"""Which incoming frames the slave estimates: the host's own run, in time order.

The host stamps its frames with simulated time, one frame every 50 ms, always forward. Anything
else on ``/engine/measurements`` — a repeated frame, one stamped before the last, one stamped
far ahead (a foreign publisher's 100,000 s) — would move the adaptive model's filters backwards
or leave the real frames behind it looking old, so it is refused with a reason the node puts on
``/diagnostics``. A run that starts again (a replay, a restarted host: stamps from zero) after
``new_run_after`` seconds of silence is accepted as a new run. No rclpy here: plain numbers.
"""

from __future__ import annotations

from dataclasses import dataclass

from turboshaft.signals import FRAME_DT

#: the largest forward step between consecutive frames taken for the same run [s of frame time]
#: (frames are 0.05 s apart; a slave that lost 100 frames of history is 5 s behind)
MAX_JUMP = 60.0


@dataclass
class FrameOrder:
    """Accept frames whose stamps move forward by at most ``max_jump`` [s]; after
    ``new_run_after`` [s of wall time] without a frame, accept any stamp as the start of a new run."""

    new_run_after: float = 1.0      # s, wall time
    max_jump: float = MAX_JUMP      # s, frame time
    last: float | None = None       # s, stamp of the last accepted frame
    last_wall: float | None = None  # s, wall time of the last frame received
    refused: int = 0
    new_runs: int = 0
    new_run: bool = False           # the frame just accepted started a new run

    def check(self, stamp: float, wall: float) -> str | None:
        """None to estimate the frame stamped ``stamp`` [s] received at ``wall`` [s], else why not."""
        quiet = self.last_wall is not None and wall - self.last_wall > self.new_run_after
        self.last_wall, self.new_run = wall, False
        if self.last is None:
            self.last = stamp
            return None
        if quiet and (stamp <= self.last or stamp - self.last > self.max_jump):
            self.new_runs, self.new_run = self.new_runs + 1, True
            self.last = stamp
            return None
        if stamp <= self.last:
            reason = ("a repeated frame" if stamp == self.last else
                      f"a frame stamped {self.last - stamp:.3f} s before the last one")
        elif stamp - self.last > self.max_jump:
            reason = f"a frame stamped {stamp - self.last:,.1f} s after the last one (frames are {FRAME_DT:g} s apart)"
        else:
            self.last = stamp
            return None
        self.refused += 1
        return reason + " (another publisher on the topic, or a replay over a running host?)"
