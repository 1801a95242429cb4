"""Loop-timing statistics (pure Python, no rclpy): period jitter, latency, deadline misses.

Samples are kept in a bounded window for percentiles; counts and maxima cover the whole run.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field


def percentile(values: list[float], q: float) -> float:
    """The ``q``-th percentile (0..100) with linear interpolation; NaN for no values."""
    if not values:
        return math.nan
    xs = sorted(values)
    pos = (len(xs) - 1) * q / 100.0
    lo = math.floor(pos)
    hi = min(lo + 1, len(xs) - 1)
    return xs[lo] + (xs[hi] - xs[lo]) * (pos - lo)


@dataclass
class Series:
    """A bounded window of samples plus whole-run count and maximum."""

    window: int = 5000
    count: int = 0
    max: float = math.nan
    _xs: deque[float] = field(default_factory=deque, repr=False)

    def add(self, x: float) -> None:
        if not math.isfinite(x):
            return
        self.count += 1
        self.max = x if not (self.max >= x) else self.max
        self._xs.append(x)
        while len(self._xs) > self.window:
            self._xs.popleft()

    def values(self) -> list[float]:
        return list(self._xs)

    def summary(self, prefix: str, scale: float = 1.0) -> dict[str, float]:
        """``{prefix_p50, prefix_p99, prefix_max}`` scaled by ``scale``."""
        xs = self.values()
        return {
            f"{prefix}_p50": percentile(xs, 50) * scale,
            f"{prefix}_p99": percentile(xs, 99) * scale,
            f"{prefix}_max": self.max * scale,
        }


@dataclass
class LoopStats:
    """Timing of a periodic loop with nominal ``period_s``.

    ``tick(t)`` records a loop instant (monotonic seconds): the period error |dt - period| goes
    into ``jitter``; an interval longer than ``period * (1 + deadline_slack)`` is a deadline miss.
    ``latency(x)`` and ``compute(x)`` record sensor-to-command latency and compute time (s).
    """

    period_s: float
    deadline_slack: float = 0.5
    window: int = 5000
    ticks: int = 0
    deadline_misses: int = 0
    jitter: Series = field(init=False)
    latency_s: Series = field(init=False)
    compute_s: Series = field(init=False)
    _last: float | None = field(default=None, init=False, repr=False)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.period_s) and self.period_s > 0):
            raise ValueError(f"period must be > 0, got {self.period_s!r}")
        self.jitter = Series(self.window)
        self.latency_s = Series(self.window)
        self.compute_s = Series(self.window)

    def tick(self, t: float) -> None:
        """Record a loop instant ``t`` (monotonic seconds)."""
        self.ticks += 1
        if self._last is not None:
            dt = t - self._last
            self.jitter.add(abs(dt - self.period_s))
            if dt > self.period_s * (1.0 + self.deadline_slack):
                self.deadline_misses += 1
        self._last = t

    def restart(self) -> None:
        """Forget the last instant (after a pause, so the gap is not counted as a miss)."""
        self._last = None

    def latency(self, x: float) -> None:
        self.latency_s.add(x)

    def compute(self, x: float) -> None:
        self.compute_s.add(x)

    def summary(self) -> dict[str, float]:
        """Figures in milliseconds (``*_ms``) plus counts, for diagnostics and reports."""
        out: dict[str, float] = {"ticks": self.ticks, "deadline_misses": self.deadline_misses}
        out.update(self.jitter.summary("jitter_ms", 1e3))
        out.update(self.latency_s.summary("latency_ms", 1e3))
        out.update(self.compute_s.summary("compute_ms", 1e3))
        return out
