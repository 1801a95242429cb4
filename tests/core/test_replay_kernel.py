"""The replay's C kernel (rwbr_learner/rs_tsmc/replay_kernel.c) gives the numpy loop's results to
the last bit, on the replays a real episode asks for: the ideal motor, the prototype motor (its
envelope and the headroom floor), case 2 (the push test's moved floor), in one piece or in
chunks; a model it does not cover runs in the numpy loop."""

from __future__ import annotations

import copy
import dataclasses

import numpy as np
import pytest
from kernel_helpers import library_is_off_with
from replay_helpers import episode_models

import rwbr_learner.rs_tsmc.replay as replay
from rwbr_learner.rs_tsmc.replay_native import library
from rwbr_sim.actuator import PROFILES
from rwbr_tools.episode import EpisodeConfig

STATE = ("x1", "x2", "env", "kap", "cost", "peak")
MOTOR = ("h", "w", "peak_w", "cuts", "steps")


def _same(a: replay.ReplayRun, b: replay.ReplayRun) -> None:
    for name in STATE:
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert (a.pending is None) == (b.pending is None)
    if a.pending is not None:
        assert np.array_equal(a.pending, b.pending)
    if a.model.motor is not None:
        for name in MOTOR:
            assert np.array_equal(getattr(a.model.motor, name), getattr(b.model.motor, name)), name
    assert np.array_equal(a.costs(), b.costs())


def test_the_kernel_is_built_here():
    assert library() is not None  # gcc is here (and in CI): the learner runs the kernel


@pytest.mark.parametrize(
    ("case", "motor"), [(1, "ideal"), (1, "prototype"), (2, "ideal"), (2, "prototype")]
)
def test_kernel_equals_the_numpy_loop_bit_for_bit(monkeypatch, case, motor):
    cfg = EpisodeConfig(case=case, controller="rs-tsmc", duration=24.0)
    cfg = dataclasses.replace(cfg, limits=PROFILES[motor])
    models = episode_models(monkeypatch, cfg)
    assert len(models) >= 3
    for m in models:
        ref = replay.ReplayRun(copy.deepcopy(m), native=False)
        assert ref.native is None
        ref.run()
        fast = replay.ReplayRun(copy.deepcopy(m))
        assert fast.native is not None
        if motor == "prototype":
            assert fast.model.motor is not None and fast.model.policies.headroom is not None
        while not fast.done:  # in the learner's chunks
            fast.advance(37)
        _same(ref, fast)
    # a pending correction carried over a chunk boundary, and the floor's shift in case 2 (with
    # the prototype motor the robot falls at case 2's first pulse, before a push is replayed)
    assert any(m.window.every > 1 for m in models)
    if case == 2 and motor == "ideal":
        assert any(m.policies.floor_shift is not None for m in models)


def test_a_term_the_kernel_does_not_know_runs_in_numpy(monkeypatch):
    (m, *_) = episode_models(monkeypatch, EpisodeConfig(case=1, controller="rs-tsmc", duration=6.0))

    @dataclasses.dataclass(frozen=True)
    class Drag:  # a user's own plant term: -c x2
        c: float

        def rate(self, k, x1, x2, u):  # type: ignore[no-untyped-def]
            return -self.c * x2

    own = dataclasses.replace(m, plant=(*m.plant, Drag(0.5)))
    run = replay.ReplayRun(own)
    assert run.native is None
    costs = run.run()
    base = replay.ReplayRun(m).run()
    assert np.all(np.isfinite(costs)) and not np.array_equal(costs, base)


def test_the_kernel_can_be_switched_off():
    assert library_is_off_with("rwbr_learner.rs_tsmc.replay_native", "RWBR_REPLAY_KERNEL")


def test_a_per_step_array_shorter_than_the_replay_is_refused_not_read_past(monkeypatch):
    (m, *_) = episode_models(monkeypatch, EpisodeConfig(case=1, controller="rs-tsmc", duration=6.0))
    gain = next(t for t in m.plant if isinstance(t, replay.InputGain))
    short = dataclasses.replace(gain, u_rec=list(gain.u_rec)[:-5])
    bad = dataclasses.replace(m, plant=tuple(short if t is gain else t for t in m.plant))
    with pytest.raises(ValueError, match="per-step array"):
        replay.ReplayRun(bad)
    with pytest.raises(IndexError):  # the numpy loop refuses it too, when it gets there
        replay.ReplayRun(bad, native=False).run()
