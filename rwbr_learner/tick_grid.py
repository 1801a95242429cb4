"""When a learner ticks, on the time of the controller's telemetry, and which samples it takes.

One rule for the batch episode, the learner node (``trigger: samples``) and the offline
learner replay: learner instants lie on the grid of period ``1/learner_hz`` from t = 0 of the
telemetry's own time ``t``; the sample that reaches the next instant triggers the tick. A sample
with the time of the last one is a re-send (a lockstep wait): ``duplicate``. An older one is
``out_of_order`` unless it is more than ``restart_gap`` older, which means the controller
restarted its clock: ``restart``, and the grid starts again.
"""

from __future__ import annotations

import math

#: Verdicts of :meth:`LearnerClock.admit`.
NEW, DUPLICATE, OUT_OF_ORDER, RESTART = "new", "duplicate", "out_of_order", "restart"


class LearnerClock:
    """The learner's tick grid on telemetry time, with the dedupe rule above."""

    def __init__(self, period: float, restart_gap: float = 1.0, tol: float = 1e-6) -> None:
        if not (math.isfinite(period) and period > 0):
            raise ValueError(f"learner period must be finite and > 0, got {period!r}")
        self.period = period
        self.restart_gap = restart_gap
        self.tol = tol
        self.next_t: float | None = None
        self.last_t = -math.inf

    def admit(self, t: float) -> str:
        """Classify a sample at time ``t``: NEW (and remember it), DUPLICATE, OUT_OF_ORDER or
        RESTART (remember it, grid restarted). Only NEW and RESTART samples go to the learner."""
        if t == self.last_t:
            return DUPLICATE
        verdict = NEW
        if t < self.last_t:
            if t > self.last_t - self.restart_gap:
                return OUT_OF_ORDER
            self.next_t = None
            verdict = RESTART
        self.last_t = t
        return verdict

    def due(self, t: float) -> bool:
        """True if the admitted sample at ``t`` is a learner instant (then the grid moves on)."""
        p = self.period
        if self.next_t is None:
            self.next_t = math.ceil(t / p - self.tol) * p
        if t < self.next_t - self.tol:
            return False
        self.next_t += p
        if t - self.next_t > p:  # a gap in the telemetry: next instant after t
            self.next_t = math.ceil(t / p + self.tol) * p
        return True
