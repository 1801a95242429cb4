"""When the controller steps: a grid of control instants locked to the sensor's stamps.

The first sample starts the grid; the sample that reaches the next instant (within ``tol_ns``
early) triggers a step at once, like a board whose loop runs on the IMU's data-ready interrupt.
A gap in the samples longer than a period restarts the grid at the sample that ends it. The
batch episode steps at every multiple of the period by construction; the controller node uses
this so that, fed the simulator's stamps, it steps at exactly the same instants.
"""

from __future__ import annotations


class ControlGrid:
    """Control instants of period ``period_ns`` on sensor stamps (integer nanoseconds)."""

    def __init__(self, period_ns: int, tol_ns: int = 0) -> None:
        if period_ns <= 0:
            raise ValueError(f"control period must be > 0 ns, got {period_ns!r}")
        self.period_ns = period_ns
        self.tol_ns = min(period_ns // 4, max(0, tol_ns))
        self.next_ns: int | None = None
        self.t0_ns: int | None = None

    def due(self, stamp_ns: int) -> tuple[bool, bool]:
        """(step, restarted) for a new sample stamped ``stamp_ns``: whether it is a control
        instant, and whether a gap restarted the grid there."""
        if self.next_ns is None:
            self.next_ns = self.t0_ns = stamp_ns
        if stamp_ns < self.next_ns - self.tol_ns:
            return False, False
        self.next_ns += self.period_ns
        if stamp_ns - self.next_ns > self.period_ns:  # a gap in the samples: restart here
            self.next_ns = stamp_ns + self.period_ns
            return True, True
        return True, False

    def t(self, stamp_ns: int) -> float:
        """Seconds since the grid started (the telemetry's ``t``)."""
        return (stamp_ns - (self.t0_ns or 0)) * 1e-9
