"""The rules that the batch episode, the nodes and the offline learner share: kappa validity
(rwbr_control.kappa_hold), V_c accumulation (rwbr_control.cost), the learner tick grid and
dedupe (rwbr_learner.tick_grid), and one way to read user values (rwbr_common.values)."""

from __future__ import annotations

import math

import pytest

from rwbr_common.settings import build_dataclass
from rwbr_common.values import to_bool, to_float, to_int
from rwbr_control.cost import CostAccumulator
from rwbr_control.kappa_hold import PLAIN_TSMC, KappaHold
from rwbr_control.tsmc import KappaBounds
from rwbr_learner.tick_grid import DUPLICATE, NEW, OUT_OF_ORDER, RESTART, LearnerClock
from rwbr_tools.episode import EpisodeConfig

MS = 1_000_000


def test_kappa_hold_applies_only_fresh_valid_corrections():
    hold = KappaHold(KappaBounds())
    assert hold.at(0) == (PLAIN_TSMC, False, None)  # nothing yet: plain TSMC
    assert hold.offer(0, (math.nan, 0.1), 0.1) == "non_finite"
    assert hold.offer(0, (0.1, 0.1), 0.0) == "malformed"
    assert hold.offer(0, (0.9, 0.1), 0.1) == "out_of_range"
    assert hold.offer(40 * MS, (0.3, -0.2), 0.1) is None
    assert hold.offer(20 * MS, (0.1, 0.1), 0.1) == "out_of_order"  # older than the held one
    assert hold.at(60 * MS) == ((0.3, -0.2), True, None)
    assert hold.at(140 * MS) == ((0.3, -0.2), True, None)  # exactly at the horizon: still valid
    assert hold.at(141 * MS) == (PLAIN_TSMC, False, "expired")  # reported once ...
    assert hold.at(160 * MS) == (PLAIN_TSMC, False, None)  # ... then plain TSMC silently
    assert hold.offer(160 * MS, (0.5, 0.5), 0.1) is None
    hold.bounds = KappaBounds(k_min=(-0.4, -0.4), k_max=(0.4, 0.4))  # K shrank under it
    assert hold.at(180 * MS) == (PLAIN_TSMC, False, "out_of_range")
    assert hold.current is None


def test_cost_accumulator_is_eq_11():
    c = CostAccumulator(q_diag=(2.0, 0.5), r=3.0)
    c.add_state_sample(0.1, -0.2, 0.02)
    c.add_effort(1.5, 0.02)
    c.add_state_integral(0.25)
    assert c.state == pytest.approx((2.0 * 0.01 + 0.5 * 0.04) * 0.02 + 0.25)
    assert c.effort == pytest.approx(3.0 * 2.25 * 0.02)
    assert c.total == pytest.approx(c.state + c.effort)


def test_learner_clock_grid_and_dedupe():
    clock = LearnerClock(0.04)
    ticks = []
    for k in range(11):  # 50 Hz telemetry: ticks at 0, 0.04, ..., 0.2
        t = k * 0.02
        assert clock.admit(t) == NEW
        if clock.due(t):
            ticks.append(round(t, 6))
    assert ticks == [0.0, 0.04, 0.08, 0.12, 0.16, 0.2]
    assert clock.admit(0.2) == DUPLICATE
    assert clock.admit(0.1) == OUT_OF_ORDER
    assert clock.admit(0.5) == NEW and clock.due(0.5)  # a gap: tick, next instant after it
    assert clock.next_t == pytest.approx(0.52)
    assert clock.admit(1.6) == NEW
    assert clock.admit(0.02) == RESTART  # more than 1 s older: the controller restarted...
    assert clock.due(0.02) is False  # ... and the grid restarts (next instant 0.04)
    assert clock.admit(0.04) == NEW and clock.due(0.04)
    with pytest.raises(ValueError, match="period must be finite and > 0"):
        LearnerClock(0.0)


def test_values_one_rule_for_yaml_cli_and_ros():
    assert to_float("x", "1e-3") == 0.001  # PyYAML reads 1e-3 as a string
    assert to_float("x", "-.inf") == -math.inf and to_float("x", "inf") == math.inf
    assert to_int("n", 3.0) == 3 and to_int("n", "7") == 7
    assert to_bool("b", "True") is True
    with pytest.raises(ValueError, match="x must be a number, got True"):
        to_float("x", True)
    with pytest.raises(ValueError, match="x must be a number, got 'nan'"):
        to_float("x", "nan")
    with pytest.raises(ValueError, match=r"n must be an integer, got 2\.5"):
        to_int("n", 2.5)


def test_episode_settings_validate_seed_q_diag_and_numbers_from_yaml():
    cfg = build_dataclass(EpisodeConfig, {"noise_std": "1e-3", "seed": 4})
    assert cfg.noise_std == 0.001 and cfg.seed == 4
    with pytest.raises(ValueError, match="seed must be an integer >= 0"):
        EpisodeConfig(seed=-1)
    with pytest.raises(ValueError, match="q_diag must be two finite values >= 0"):
        EpisodeConfig(q_diag=(1.0, math.nan))
    with pytest.raises(ValueError, match=r"q_diag\[1\] must be a number"):
        build_dataclass(EpisodeConfig, {"q_diag": [1.0, "x"]})


def test_lockstep_waits_for_the_command_and_correction_of_each_instant():
    from rwbr_sim.pacing import Lockstep

    ls = Lockstep(ctrl_ns=20 * MS, learn_ns=40 * MS, cmd_timeout=1.0, kappa_timeout=0.2,
                  start_timeout=30.0)  # fmt: skip
    assert ls.blocked(5 * MS, -1, -1, 0.0) == (False, False)  # between control instants
    assert ls.blocked(0, -1, -1, 0.0) == (True, False)  # t = 0: waits for the other nodes
    assert ls.blocked(0, -1, -1, 0.03) == (True, True)  # ... asking for a re-send each 20 ms
    assert ls.blocked(0, 0, 0, 0.04) == (False, False)  # command and kappa of t = 0 arrived
    assert ls.blocked(40 * MS, 40 * MS, 0, 1.0) == (True, False)  # kappa of 40 ms missing
    assert ls.blocked(40 * MS, 40 * MS, 0, 1.21) == (False, False)  # gave up after 0.2 s ...
    assert ls.counts["lockstep_kappa_timeouts"] == 1 and not ls.learner_present
    assert ls.blocked(80 * MS, 80 * MS, 0, 1.3) == (False, False)  # ... learner taken as gone
    ls.kappa_seen()
    assert ls.blocked(120 * MS, 120 * MS, 0, 1.4) == (True, False)
    assert ls.blocked(140 * MS, 20 * MS, 0, 2.0) == (True, False)  # command of 140 ms missing
    assert ls.blocked(140 * MS, 20 * MS, 0, 3.01) == (False, False)  # after cmd_timeout
    assert ls.counts["lockstep_cmd_timeouts"] == 1 and not ls.controller_present
    assert ls.blocked(160 * MS, 20 * MS, 160 * MS, 3.02) == (False, False)  # gone: no wait
    ls.command_seen()
    assert ls.blocked(180 * MS, 20 * MS, 0, 3.03) == (True, False)


def test_pacer_runs_at_speed_and_drops_a_stall():
    from rwbr_sim.pacing import Pacer

    p = Pacer(speed=5.0, wall0=0.0, catch_up_s=0.2)
    assert p.may_step(0.5, 0.1) and not p.may_step(0.51, 0.1)  # 5x wall time at most
    assert p.may_step(0.5, 10.0)  # 10 s stall: far behind ...
    assert p.wall0 == pytest.approx(9.9)  # ... the lag is dropped, not burst
    assert not p.may_step(0.51, 10.0)
    assert Pacer(speed=0.0, wall0=0.0).may_step(1e6, 0.0)  # 0: as fast as lockstep allows


def test_control_grid_locks_to_the_sensor_and_restarts_after_a_gap():
    from rwbr_control.control_grid import ControlGrid

    g = ControlGrid(20 * MS, tol_ns=2 * MS)
    steps = [s for s in range(0, 100 * MS, 5 * MS) if g.due(s)[0]]  # 200 Hz sensor
    assert steps == [0, 20 * MS, 40 * MS, 60 * MS, 80 * MS]
    assert g.due(99 * MS) == (True, False)  # 1 ms early: within the tolerance
    assert g.due(300 * MS) == (True, True)  # a gap: step, grid restarted there
    assert g.due(315 * MS) == (False, False) and g.due(320 * MS) == (True, False)
    assert g.t(320 * MS) == pytest.approx(0.32)
