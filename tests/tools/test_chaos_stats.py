"""The pure statistics of ``rwbr chaos`` (rwbr_tools.chaos.stats) on hand-made records."""

from __future__ import annotations

import math

from rwbr_tools.chaos.stats import (
    ControlRow,
    KappaRow,
    check_stale,
    commands_during,
    first_stamp,
    last_before,
    missing_sequence,
    seconds_between,
    valid_fraction,
)

MS = 1_000_000


def _kappas() -> list[KappaRow]:
    # the learner's corrections every 40 ms, each valid for 100 ms, all with the same values
    return [KappaRow(k * 40 * MS, 0.1, 0.2, 0.1) for k in range(3)]


def test_fresh_corrections_are_not_stale():
    rows = [ControlRow(t * MS, True, 0.1, 0.2, (t % 40) * 1e-3) for t in range(0, 120, 20)]
    c = check_stale(rows, _kappas())
    assert (c.applied, c.stale, c.unmatched) == (6, 0, 0)
    assert math.isclose(c.max_age_s, 0.02)


def test_a_correction_applied_past_its_horizon_is_stale():
    # at 200 ms the controller applied the correction stamped 80 ms (age 120 ms > 100 ms)
    rows = [ControlRow(200 * MS, True, 0.1, 0.2, 0.12), ControlRow(220 * MS, False, 0.0, 0.0)]
    c = check_stale(rows, _kappas())
    assert (c.applied, c.stale, c.unmatched) == (1, 1, 0)
    assert math.isclose(c.max_age_s, 0.12)


def test_the_age_picks_the_exact_correction_not_the_freshest_with_those_values():
    # same values at 40 and 80 ms; the controller says it used the one of 40 ms at 160 ms
    rows = [ControlRow(160 * MS, True, 0.1, 0.2, 0.12)]
    assert check_stale(rows, _kappas()).stale == 1
    # without an age the freshest candidate (80 ms, age 80 ms) is taken: not stale
    assert check_stale([ControlRow(160 * MS, True, 0.1, 0.2)], _kappas()).stale == 0


def test_unreceived_corrections_are_unmatched_not_stale():
    rows = [ControlRow(100 * MS, True, 0.5, 0.5, 0.02), ControlRow(120 * MS, True, 0.1, 0.2, 0.0)]
    c = check_stale(rows, _kappas())
    assert (c.applied, c.stale, c.unmatched) == (2, 0, 2)


def test_times_fractions_and_counts():
    rows = [ControlRow(t * MS, t < 60 or t >= 200, 0.0, 0.0) for t in range(0, 300, 20)]
    assert first_stamp(rows, 10 * MS, valid=False) == 60 * MS
    assert first_stamp(rows, 60 * MS, valid=True) == 200 * MS
    assert first_stamp(rows, 60 * MS, valid=True, until_ns=200 * MS) is None
    assert seconds_between(60 * MS, 200 * MS) == 0.14
    assert seconds_between(None, 1) is None
    assert math.isclose(valid_fraction(rows, 0, 100 * MS), 0.6)
    assert math.isnan(valid_fraction(rows, 10**12, 2 * 10**12))
    cmds = [0, 20 * MS, 40 * MS, 300 * MS]
    assert commands_during(cmds, 20 * MS, 300 * MS) == 2
    assert last_before(cmds, 300 * MS) == 40 * MS
    assert last_before(cmds, 0) is None
    assert missing_sequence([3, 4, 6, 9]) == 3
    assert missing_sequence([]) == 0


def test_unmatched_corrections_are_judged_by_their_reported_age():
    rows = [ControlRow(300 * MS, True, 0.7, 0.7, 0.05), ControlRow(320 * MS, True, 0.7, 0.7, 0.15)]
    c = check_stale(rows, _kappas())
    assert (c.applied, c.stale, c.unmatched) == (2, 1, 2)
    assert math.isclose(c.max_age_s, 0.15)
