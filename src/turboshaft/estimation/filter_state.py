"""What every filter of the adaptive loop shares: its whole state in its attributes, taken and
given back (:class:`FilterState`). Its own module so that the filters of
:mod:`turboshaft.estimation.filters` and the day's (:mod:`turboshaft.estimation.day`) build on it
without importing each other."""

from __future__ import annotations

import numpy as np


class FilterState:
    """What the adaptive loop may take back: a filter's whole state, and restored. A filter of
    the loop never updates an array or a list of its state in place — each frame binds new
    ones — so the state is a shallow copy of its attributes (a deep copy cost 40 us a frame, a
    copy of every array 15 us; kept every frame for a manoeuvre's look-back)."""

    def state(self) -> dict:
        return dict(self.__dict__)

    def restore(self, state: dict) -> None:
        self.__dict__.update(state)

    def sd(self) -> np.ndarray | None:
        """One standard deviation of each judged output as an estimate of its level [the
        outputs' unit], where the filter knows the scatter of what it averages; None where it
        does not (a low-pass, no filter: the estimator's own, if it has one, stands)."""
        return None

    def skip(self):
        """A frame with nothing to learn from (the health held through a manoeuvre): the output
        stands (a filter that follows a drift carries it on: ``ChangeDetectingMean.skip``)."""
        return self.y

    def forget_trend(self) -> None:
        """Forget any drift followed so far (the day changed under it); nothing for a filter
        that follows none."""

    def hold_trend(self, held: bool) -> None:
        """Follow no drift while ``held`` (a sensor left out); nothing for a filter that follows
        none."""
