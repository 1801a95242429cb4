"""Loop statistics (pure)."""

from __future__ import annotations

import math

import pytest

from rwbr_common.loop_stats import LoopStats, percentile


def test_percentile():
    assert math.isnan(percentile([], 50))
    assert percentile([3.0, 1.0, 2.0], 50) == 2.0
    assert percentile([0.0, 10.0], 99) == pytest.approx(9.9)


def test_jitter_and_deadline_misses():
    s = LoopStats(0.02)
    for t in (0.0, 0.02, 0.0405, 0.06, 0.1):  # the last interval (40 ms) misses its deadline
        s.tick(t)
    out = s.summary()
    assert out["ticks"] == 5 and out["deadline_misses"] == 1
    assert out["jitter_ms_max"] == pytest.approx(20.0)
    s.restart()
    s.tick(5.0)  # a pause is not a miss
    assert s.deadline_misses == 1
    s.latency(0.001)
    assert s.summary()["latency_ms_p50"] == pytest.approx(1.0)
    with pytest.raises(ValueError, match="period must be > 0"):
        LoopStats(0.0)
