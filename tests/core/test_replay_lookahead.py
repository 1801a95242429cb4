"""The look-ahead of RS-TSMC (rwbr_learner/rs_tsmc/learner.py, item 3 of its docstring): a replay
started on the data so far and moved onto the full window (ReplayRun.rebase) ends where a replay
of the full window from its start ends, to the bit; a model that differs on the steps already
replayed is refused; and an episode gives the same results with the look-ahead as without."""

from __future__ import annotations

import copy
import dataclasses

import numpy as np
import pytest
from replay_helpers import NO_LOOKAHEAD, episode_models

import rwbr_learner.rs_tsmc.critic as critic
import rwbr_learner.rs_tsmc.replay as replay
import rwbr_learner.rs_tsmc.replay_native as replay_native
from rwbr_common.model import NOMINAL_PARAMS
from rwbr_learner.rs_tsmc.config import LookaheadConfig
from rwbr_learner.rs_tsmc.critic import final_median
from rwbr_sim.actuator import PROFILES
from rwbr_tools.episode import EpisodeConfig, run_episode

STATE = ("x1", "x2", "env", "kap", "cost", "peak")


def _without_lookahead(cfg: EpisodeConfig) -> EpisodeConfig:
    return dataclasses.replace(cfg, learner=NO_LOOKAHEAD)


def _final_models(monkeypatch: pytest.MonkeyPatch, cfg: EpisodeConfig) -> list[replay.ReplayModel]:
    """The models of every full evaluation of an episode (run without the look-ahead)."""
    models = episode_models(monkeypatch, cfg)
    return [m for m in models if len(m.window.d_star) > 300]


def _cut(seq, k: int):
    return None if seq is None else list(seq)[:k]


def _prefix(m: replay.ReplayModel, k: int) -> replay.ReplayModel:
    """The model of the first ``k`` steps only: what a look-ahead builds on the data so far."""
    terms = []
    for t in m.plant:
        if isinstance(t, replay.InputGain):
            terms.append(replay.InputGain(t.beta, _cut(t.u_rec, k)))
        elif isinstance(t, replay.GravityMismatch):
            terms.append(replay.GravityMismatch(t.gamma, _cut(t.sin_rec, k)))
        elif isinstance(t, replay.HoldDrift):
            terms.append(replay.HoldDrift(t.coefficient, _cut(t.rec, k)))
    motor = None
    if m.motor is not None:
        mo = m.motor
        rec = {n: _cut(v, k) for n, v in mo.rec.items()}
        share = mo.speed_limit / mo.motor.max_wheel_speed
        # the critic's motor term is built from the nominal plant
        motor = replay.MotorEnvelope(
            mo.motor, NOMINAL_PARAMS, len(mo.h), mo.dt, rec, share, mo.cut_share
        )
    window = dataclasses.replace(m.window, d_star=np.asarray(m.window.d_star)[:k])
    pol = dataclasses.replace(m.policies, floor_shift=_cut(m.policies.floor_shift, k))
    return replay.ReplayModel(window, pol, m.loop, tuple(terms), motor)


def _same(a: replay.ReplayRun, b: replay.ReplayRun) -> None:
    for name in STATE:
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert np.array_equal(a.costs(), b.costs())
    if a.model.motor is not None:
        for name in ("h", "w", "peak_w", "cuts", "steps"):
            assert np.array_equal(getattr(a.model.motor, name), getattr(b.model.motor, name))


@pytest.mark.parametrize(("case", "motor"), [(1, "ideal"), (2, "ideal"), (1, "prototype")])
@pytest.mark.parametrize("native", [True, False])
def test_a_rebased_replay_ends_where_a_full_replay_ends(monkeypatch, case, motor, native):
    cfg = EpisodeConfig(case=case, controller="rs-tsmc", duration=16.0, limits=PROFILES[motor])
    models = _final_models(monkeypatch, cfg)
    assert models
    for m in models[-6:]:
        ref = replay.ReplayRun(copy.deepcopy(m), native=native)
        ref.run()
        k = len(m.window.d_star) - 137  # data so far: all but the last steps and the tail
        ahead = replay.ReplayRun(_prefix(copy.deepcopy(m), k), native=native)
        assert (ahead.native is not None) == native
        while not ahead.done:
            ahead.advance(41)  # the look-ahead's steps per tick
        assert ahead.k == k
        assert ahead.rebase(copy.deepcopy(m))
        while not ahead.done:
            ahead.advance(29)
        _same(ref, ahead)


def test_a_model_that_differs_on_the_replayed_steps_is_refused(monkeypatch):
    models = _final_models(monkeypatch, EpisodeConfig(case=1, controller="rs-tsmc", duration=14.0))
    m = models[-1]
    run = replay.ReplayRun(copy.deepcopy(m))
    run.advance(200)
    before = run.x1.copy()

    def with_d(i: int, delta: float) -> replay.ReplayModel:
        d = np.array(m.window.d_star, dtype=float)
        d[i] += delta
        return dataclasses.replace(copy.deepcopy(m), window=dataclasses.replace(m.window, d_star=d))

    assert not run.rebase(with_d(150, 1e-12))  # a recorded step it already replayed
    assert np.array_equal(run.x1, before) and run.k == 200  # nothing changed
    assert run.rebase(with_d(250, 1.0))  # a step still to come
    other = [t for t in m.plant if isinstance(t, replay.GravityMismatch)]
    if other:  # another gravity hypothesis is another replay
        terms = tuple(
            replay.GravityMismatch(t.gamma + 0.5, t.sin_rec)
            if isinstance(t, replay.GravityMismatch)
            else t
            for t in m.plant
        )
        assert not run.rebase(dataclasses.replace(copy.deepcopy(m), plant=terms))
    assert not run.rebase(_prefix(copy.deepcopy(m), 120))  # fewer steps than were replayed


@pytest.mark.parametrize(("case", "motor"), [(1, "ideal"), (2, "ideal"), (1, "prototype")])
def test_an_episode_is_the_same_with_the_look_ahead(monkeypatch, case, motor):
    cfg = EpisodeConfig(case=case, controller="rs-tsmc", duration=24.0, limits=PROFILES[motor])
    moved = []
    orig = replay.ReplayRun.rebase

    def spy(self: replay.ReplayRun, model: replay.ReplayModel, *args, **kwargs) -> bool:
        ok = orig(self, model, *args, **kwargs)
        moved.append((ok, self.k))
        return ok

    monkeypatch.setattr(replay.ReplayRun, "rebase", spy)
    on = run_episode(cfg)
    monkeypatch.undo()
    off = run_episode(_without_lookahead(cfg))
    assert on.V_c == off.V_c
    for key, series in off.learner_series.items():
        if key != "update_time_ms":
            assert np.array_equal(series, on.learner_series[key], equal_nan=True), key
    assert sum(ok and k > 0 for ok, k in moved) >= 10  # it did go on from look-ahead runs


def test_the_look_ahead_runs_the_numpy_loop_without_the_kernel(monkeypatch):
    monkeypatch.setattr(replay_native, "library", lambda: None)  # as without gcc
    cfg = EpisodeConfig(case=1, controller="rs-tsmc", duration=14.0)
    on = run_episode(cfg)
    off = run_episode(_without_lookahead(cfg))
    assert on.V_c == off.V_c
    assert np.array_equal(on.learner_series["kappa_actor"], off.learner_series["kappa_actor"])


def test_the_final_median_is_known_only_where_the_data_decide_it():
    noise = np.array([0.02, 0.020000000000000018, 0.019999999999999574])
    dts = np.r_[np.full(300, noise[1]), np.full(10, noise[2]), np.full(5, noise[0])]
    assert final_median(dts, 50) == noise[1]  # 50 more values of any kind cannot move it
    assert np.median(np.r_[dts, np.full(50, 9.0)]) == noise[1]
    balanced = np.r_[np.full(100, noise[1]), np.full(100, noise[2])]
    assert final_median(balanced, 4) is None
    assert final_median(dts, 10_000) is None  # the unknown values outnumber it
    assert final_median(np.array([]), 3) is None


def test_a_bad_look_ahead_setting_is_refused():
    with pytest.raises(ValueError, match="steps"):
        LookaheadConfig(steps=-1)
    with pytest.raises(ValueError, match="rebuild"):
        LookaheadConfig(rebuild=0)


def test_no_look_ahead_model_is_built_while_the_window_period_is_open():
    """With samples stamped in real time (jitter), the final window's median period is not known
    before it is complete, so a look-ahead run could never be continued: none is built."""
    from rwbr_control.tsmc import KappaBounds, TsmcGains
    from rwbr_learner.rs_tsmc.actor import ActorConfig, ScheduleFamily
    from rwbr_learner.rs_tsmc.critic import Candidates, ReplayCritic, ReplayCriticConfig, Window

    def critic() -> ReplayCritic:
        loop = replay.ClosedLoop(TsmcGains())
        return ReplayCritic(ReplayCriticConfig(), loop, NOMINAL_PARAMS, 0.1)

    fam = ScheduleFamily(ActorConfig(), KappaBounds())
    cand = Candidates(fam.grid, fam.outputs, fam.distinct, 0.2, 0.0, 0.04)
    t = 0.02 * np.arange(300)
    w = Window(t, 0.2 * np.cos(t), -0.2 * np.sin(t), -0.2 * np.cos(t))
    t_end = float(t[-1]) + 1.0
    assert critic().models(w, cand, final=False, t_end=t_end) is not None  # a clean grid
    jitter = np.random.default_rng(1).uniform(-1e-4, 1e-4, len(t))
    jittered = dataclasses.replace(w, t=t + jitter)
    assert critic().models(jittered, cand, final=False, t_end=t_end) is None
    assert critic().models(jittered, cand) is not None  # the evaluation itself reads it


def test_every_iteration_goes_on_from_a_look_ahead_run(monkeypatch):
    """The last tick before an iteration starts a run for each hypothesis the pool lacks (its
    models are the iteration's but for the tail) and replays a share of it: every iteration
    after the first goes on from a look-ahead run for every hypothesis, none from step 0, in
    both cases on the paper's plant (the hypotheses move in the last samples of a few windows)."""
    starts: list[list[int]] = []
    evaluate = critic.ReplayCritic.evaluate

    def spy(self: critic.ReplayCritic, *args, **kwargs) -> critic.CriticJob | None:
        job = evaluate(self, *args, **kwargs)
        if job is not None:
            starts.append([run.k for run in job.runs])  # where each replay starts
        return job

    monkeypatch.setattr(critic.ReplayCritic, "evaluate", spy)
    for case in (1, 2):
        starts.clear()
        run_episode(EpisodeConfig(case=case, controller="rs-tsmc", duration=20.0))
        assert len(starts) >= 9
        assert all(k > 0 for ks in starts[1:] for k in ks), (case, starts)
