"""The parts of RS-TSMC on their public interfaces: actor family, safety shield, selector, replay
critic, the paper's critic (rules, not tuned numbers)."""

import dataclasses
import math

import numpy as np
import pytest

from rwbr_common.model import NOMINAL_PARAMS, RwbrParams
from rwbr_control.tsmc import KappaBounds, TsmcGains
from rwbr_learner.config import LearnerConfig
from rwbr_learner.rs_tsmc.actor import ActorConfig, Envelope, ScheduleFamily
from rwbr_learner.rs_tsmc.config import RsTsmcConfig
from rwbr_learner.rs_tsmc.critic import (
    Candidates,
    MotorReplayConfig,
    ReplayCritic,
    ReplayCriticConfig,
    StabilisingGravityConfig,
    Window,
)
from rwbr_learner.rs_tsmc.paper_critic import PaperCriticConfig, fit_paper_critic
from rwbr_learner.rs_tsmc.replay import ClosedLoop
from rwbr_learner.rs_tsmc.selector import NoLoweringConfig, Selector, SelectorConfig
from rwbr_learner.rs_tsmc.shield import (
    FloorConfig,
    LeanGuardConfig,
    PushTestConfig,
    RescueConfig,
    SafetyShield,
    ShieldConfig,
)
from rwbr_sim.actuator import PROFILES, ActuatorLimits
from rwbr_tools.episode import EpisodeConfig, run_episode

K = KappaBounds()


# --- actor --------------------------------------------------------------------------------------


def test_actor_grid_is_inside_K_and_falling_adds_the_falling_schedules():
    fam = ScheduleFamily(ActorConfig(), K)
    assert all(fam.contains(th) for th in fam.grid)
    assert np.any(fam.grid[:, 0] > fam.grid[:, 1])  # falling schedules
    rising = ScheduleFamily(ActorConfig(falling=False), K)
    assert np.all(rising.grid[:, 1] >= rising.grid[:, 0])
    falling = fam.grid[fam.grid[:, 0] > fam.grid[:, 1]]
    assert len(rising.grid) + len(falling) == len(fam.grid)
    # the levels span K, every breakpoint pair is used
    assert fam.grid[:, 0].min() == K.k_min[0] and fam.grid[:, 0].max() == K.k_max[0]
    assert len({tuple(r) for r in fam.grid[:, 2:]}) == len(ActorConfig().breakpoints) // 2


def test_actor_schedule_moves_from_lo_to_hi_between_its_breakpoints():
    fam = ScheduleFamily(ActorConfig(), K)
    th = np.array([0.8, -0.8, 0.2, 0.8])
    e = np.linspace(0.0, 2.0, 201)
    k = np.array([fam.kappa(x, th) for x in e])
    assert np.all(k[e <= 0.2] == 0.8) and np.all(k[e >= 0.8] == -0.8)
    assert np.all(np.diff(k) <= 0.0)  # monotone
    rows = fam.kappa(0.5, fam.grid)  # every candidate at once, inside K
    assert rows.shape == (len(fam.grid),) and np.all(np.abs(rows) <= 0.8 + 1e-12)
    assert fam.outputs(fam.grid)(np.full(len(fam.grid), 0.5)) == pytest.approx(rows)


def test_actor_envelope_is_the_ema_of_s_squared_and_remembers_it():
    env = Envelope(0.2, 10.0)
    for k in range(100):
        env.update(0.5, 0.04 * k, 0.04 * k)
    assert env.sqrt() == pytest.approx(0.5, rel=1e-6)
    assert env.at(0.0) == pytest.approx(0.2 * 0.25) and env.at(-1.0) == 0.0


# --- shield -------------------------------------------------------------------------------------


def _shield(**groups) -> SafetyShield:
    return SafetyShield(ShieldConfig(**groups), K, 0.04, 10.0)


def test_shield_floor_rises_to_the_top_of_K_near_a_fall():
    sh = _shield()
    # (|x1|, kappa): kappa_min up to 0.35 rad, 0 (plain TSMC) at 0.55, the top of K at 0.75
    assert sh.floor_points() == ((0.35, 0.55, 0.75), (-0.8, 0.0, 0.8))
    got = [sh.apply(-0.8, x, False) for x in (0.2, 0.45, 0.65, -0.75, 1.0)]
    assert [k[0] for k, _, _ in got] == pytest.approx([-0.8, -0.4, 0.4, 0.8, 0.8])
    assert [b for _, b, _ in got] == ["actor", "floor", "rescue", "rescue", "rescue"]
    assert sh.apply(0.8, 0.65, False)[1] == "actor"  # above the floor: the actor's
    no_rescue = _shield(rescue=RescueConfig(x1=0.0))
    assert no_rescue.apply(-0.8, 1.0, False)[0] == pytest.approx((0.0, 0.0))
    off = _shield(floor=FloorConfig(on=False))
    assert off.apply(-0.8, 1.0, False)[:2] == ((-0.8, -0.8), "actor")


def _held(sh: SafetyShield, x1: float, seconds: float) -> tuple[tuple[float, float], str]:
    for _ in range(round(seconds / 0.04)):
        sh.observe(x1)
    k, bound, _ = sh.apply(-0.8, x1, False)
    return k, bound


def test_shield_lean_guard_raises_the_floor_on_a_held_lean_only():
    # |x1| = 0.3 is below the |x1| floor; held on one side for 3 s, the guard raises kappa to
    # the floor's top (0); a brief or a small lean does not, nor a guard that is off
    assert _held(_shield(), 0.3, 3.0) == ((pytest.approx(0.0, abs=1e-6),) * 2, "lean_guard")
    assert _held(_shield(), -0.3, 3.0)[0] == pytest.approx((0.0, 0.0), abs=1e-6)
    assert max(_held(_shield(), 0.3, 0.1)[0]) < -0.7
    assert _held(_shield(), 0.1, 3.0) == ((-0.8, -0.8), "actor")
    assert _held(_shield(lean_guard=LeanGuardConfig(tau=0.0)), 0.3, 3.0)[0] == (-0.8, -0.8)


def _pushed_run(sh: SafetyShield, seconds: float, x1: float = 0.3, push_at: float = 1.5):
    """A robot held at roll x1 while d* steps by 6 1/s^2 at ``push_at``: (t, pushed, kappa)
    per tick."""
    rows, out, x2 = [], [], 0.0
    for k in range(round(seconds / 0.04)):
        t = 0.04 * k
        rows.append((t, x1, x2, 0.0, 0.0))
        x2 += 0.04 * (6.0 if t >= push_at else 0.0)
        arr = np.array(rows)

        def recent(s: float, arr=arr) -> np.ndarray:
            i = max(int(np.searchsorted(arr[:, 0], arr[-1, 0] - s, side="right")) - 1, 0)
            return arr[i:]

        sh.observe(x1)
        pushed = sh.pushed(t, recent)
        out.append((t, pushed, sh.apply(-0.8, x1, pushed)[0]))
    return out


def test_shield_push_test_turns_the_guard_off_and_moves_the_floor_for_its_hold():
    run = _pushed_run(_shield(), 7.5)
    at = {round(t, 2): (p, k) for t, p, k in run}
    assert not at[1.4][0] and at[2.0][0]  # the push is seen within half a second
    assert at[3.0] == (True, (-0.8, -0.8))  # guard off: the pushed lean keeps the low gains
    assert at[7.44][0] is False and at[7.44][1] == pytest.approx((0.0, 0.0), abs=1e-6)
    never = _pushed_run(_shield(push=PushTestConfig(threshold=0.0)), 3.0)
    assert not any(p for _, p, _ in never) and never[-1][2] == pytest.approx((0.0, 0.0), abs=1e-6)
    # at 0.45 rad the floor is -0.4; after a push its points move out by floor_shift (0.15)
    no_guard = LeanGuardConfig(tau=0.0)
    assert _pushed_run(_shield(lean_guard=no_guard), 3.0, 0.45)[-1][2] == (-0.8, -0.8)
    before = _pushed_run(_shield(lean_guard=no_guard), 1.0, 0.45)[-1][2]
    assert before == pytest.approx((-0.4, -0.4))


def test_shield_tells_the_replay_where_the_floor_was_moved():
    sh = _shield()
    t = 0.02 * np.arange(200)
    assert sh.floor_shift(t, 10) is None  # no push seen
    _pushed_run(sh, 3.0)
    shift = sh.floor_shift(t, 10)
    assert shift is not None and len(shift) == 210
    assert set(np.unique(shift)) == {0.0, 0.15} and shift[0] == 0.0 and shift[-1] == 0.15


# --- selector -----------------------------------------------------------------------------------


def _selector(**kw) -> Selector:
    return Selector(SelectorConfig(**kw), ScheduleFamily(ActorConfig(), K), 0.1)


def _regret(fam_grid: np.ndarray, best: tuple[float, ...], value: float = 1.0) -> np.ndarray:
    r = np.full(len(fam_grid) + 1, 2.0)
    r[np.flatnonzero(np.all(fam_grid == best, axis=1))] = value
    return r


HIGH = np.array([0.8, 0.8, 0.05, 0.3])
LOW = (-0.8, -0.8, 0.05, 0.3)


def test_selector_takes_the_best_candidate_by_more_than_its_margin():
    sel = _selector()
    grid = sel.family.grid
    choice = sel.select(_regret(grid, LOW), np.ones(len(grid) + 1), HIGH, 0.0, 0.0)
    assert choice.theta.tolist() == list(LOW) and choice.improvement == pytest.approx(0.5)
    # within the margin of the current policy's score: kept
    sel = _selector(switch_margin=0.1)
    r = _regret(grid, LOW, 1.9)
    r[np.flatnonzero(np.all(grid == HIGH, axis=1))] = 2.0
    assert sel.select(r, np.ones(len(grid) + 1), HIGH, 0.0, 0.0).theta.tolist() == HIGH.tolist()


def test_selector_memory_scores_the_worst_of_the_recent_evaluations():
    for memory, expect in ((3, HIGH.tolist()), (1, list(LOW))):
        sel = _selector(memory=memory)
        grid = sel.family.grid
        bad = np.ones(len(grid) + 1)
        bad[np.flatnonzero(np.all(grid == LOW, axis=1))] = 5.0  # low gains did badly once
        sel.select(bad, np.ones(len(grid) + 1), HIGH, 0.0, 0.0)
        got = sel.select(_regret(grid, LOW), np.ones(len(grid) + 1), HIGH, 0.0, 0.0)
        assert got.theta.tolist() == expect


def test_selector_does_not_lower_the_gains_while_or_soon_after_a_lean():
    sel = _selector()
    grid = sel.family.grid
    ones = np.ones(len(grid) + 1)
    assert sel.select(_regret(grid, LOW), ones, HIGH, 0.3, 0.0).theta.tolist() == HIGH.tolist()
    sel.reset()
    assert sel.select(_regret(grid, LOW), ones, HIGH, 0.02, 0.0).theta.tolist() == list(LOW)
    off = _selector(no_lowering=NoLoweringConfig(on=False))
    assert off.select(_regret(grid, LOW), ones, HIGH, 0.3, 0.0).theta.tolist() == list(LOW)


# --- critic -------------------------------------------------------------------------------------


def _critic(**kw) -> ReplayCritic:
    loop = ClosedLoop(TsmcGains())
    return ReplayCritic(ReplayCriticConfig(**kw), loop, NOMINAL_PARAMS, 0.1)


def test_critic_stabilising_hypothesis_fades_out_as_gravity_is_fitted():
    crit = _critic()
    gammas = []
    for g in (0.0, 0.5, 1.0, 2.0, 4.0):
        crit.gamma = g
        h = crit.hypotheses(0.5)  # a window that leant (a pulse): weighed in fully
        assert sorted(set(h[:, 0])) == pytest.approx([-0.15, 0.0, 0.15])
        gammas.append(sorted(set(h[:, 1])))
    # spread 8, fade 2: gamma - 8 (1 - gamma / 2), gone from gamma = 2 on
    assert gammas == [[-8.0, 0.0], [-5.5, 0.5], [-3.0, 1.0], [2.0], [4.0]]


def test_critic_stabilising_hypothesis_is_weighed_in_only_where_the_robot_leant():
    crit = _critic()
    got = [sorted(set(crit.hypotheses(s)[:, 1].round(9))) for s in (0.0, 0.1, 0.15, 0.2, 0.6)]
    assert got == [[0.0], [0.0], [-4.0, 0.0], [-8.0, 0.0], [-8.0, 0.0]]
    always = _critic(stabilising_gravity=StabilisingGravityConfig(lean_share=(0.0, 0.0)))
    assert sorted(set(always.hypotheses(0.0)[:, 1])) == [-8.0, 0.0]
    off = _critic(stabilising_gravity=StabilisingGravityConfig(spread=0.0))
    assert len(off.hypotheses(0.6)) == 3


def test_critic_heavy_gravity_hypothesis_only_with_a_real_motor_and_fading_out():
    motor = PROFILES["prototype"]
    loop = ClosedLoop(TsmcGains())
    crit = ReplayCritic(ReplayCriticConfig(), loop, NOMINAL_PARAMS, 0.1, motor)
    gammas = []
    for g in (0.0, 1.0, 2.0, 4.0):
        crit.gamma = g
        gammas.append(sorted(set(crit.hypotheses(0.0)[:, 1])))  # a calm window: no stabilising
    # heavy_gravity 3, heavy_fade 2: gamma + 3 (1 - gamma / 2), gone from gamma = 2 on
    assert gammas == [[0.0, 3.0], [1.0, 2.5], [2.0], [4.0]]
    crit.gamma = 0.0
    assert len(crit.hypotheses(0.0)) == 6  # three input gains under each gravity
    assert len(_critic().hypotheses(0.0)) == 3  # the ideal motor: none
    off = ReplayCriticConfig(motor=MotorReplayConfig(heavy_gravity=0.0))
    assert len(ReplayCritic(off, loop, NOMINAL_PARAMS, 0.1, motor).hypotheses(0.0)) == 3
    with pytest.raises(ValueError, match="heavy_gravity"):
        MotorReplayConfig(heavy_gravity=-1.0)
    with pytest.raises(ValueError, match="heavy_fade"):
        MotorReplayConfig(heavy_fade=0.0)


def test_critic_heavy_gravity_hypothesis_keeps_the_gains_up_on_a_heavy_plant():
    """A plant of the +-15 % box, M +10 %, J -11 % (development seed 101, plant 94), with a
    0.8 N m / 450 rad/s motor: the fit reads no gravity before the robot has leant, and without
    the heavier-plant hypothesis the replay picks low gains and RS-TSMC costs more than TSMC."""
    true = RwbrParams(J=0.03281819054431221, I2=0.0036406593257640725, M=0.28038670625485856)
    base = EpisodeConfig(
        case=1,
        phi0=0.10288244077949721,
        true_params=true,
        limits=ActuatorLimits(max_torque=0.8, max_wheel_speed=450.0),
    )
    tsmc = run_episode(dataclasses.replace(base, controller="tsmc"))
    on = run_episode(dataclasses.replace(base, controller="rs-tsmc"))
    crit = ReplayCriticConfig(motor=MotorReplayConfig(heavy_gravity=0.0))
    off_cfg = LearnerConfig(rs_tsmc=RsTsmcConfig(critic=crit))
    off = run_episode(dataclasses.replace(base, controller="rs-tsmc", learner=off_cfg))
    assert not (on.fell or off.fell or tsmc.fell)
    assert on.V_c < 0.97 * tsmc.V_c < off.V_c


def _window(gamma: float, kappa: float, n: int = 400) -> Window:
    """Closed-loop samples of x2' = u + gamma sin(x1) + e under the TSMC with kappa (from the
    second period on, as a learner's output arrives; the replay's own discretisation)."""
    from rwbr_control.tsmc import Tsmc

    ctrl, dt = Tsmc(), 0.02
    x1, x2, rows = 0.3, 0.0, []
    for k in range(n):
        t = dt * k
        u = ctrl.compute(x1, x2, (kappa, kappa) if k else (0.0, 0.0)).u
        rows.append((t, x1, x2, u))
        x2n = x2 + dt * (u + gamma * math.sin(x1) + 0.5 * math.sin(3.0 * t))
        x1 += 0.5 * dt * (x2 + x2n)
        x2 = x2n
    t, a, b, u = (np.array(c) for c in zip(*rows, strict=True))
    return Window(t, a, b, u)


def _evaluate(crit: ReplayCritic, w: Window, theta: np.ndarray):
    fam = ScheduleFamily(ActorConfig(), K)
    job = crit.evaluate(w, Candidates(theta, fam.outputs, fam.distinct, 0.2, 0.0, 0.04), 4)
    assert job is not None
    for _ in range(4):
        assert not job.done
        job.advance_chunk()
    assert job.done and all(run.done for run in job.runs)
    return job.result()


def test_critic_ranks_candidates_by_relative_regret_under_every_hypothesis():
    w = _window(0.0, 0.4)
    theta = np.array([[0.4, 0.4, 0.6, 1.6], [-0.8, -0.8, 0.6, 1.6], [0.8, 0.8, 0.6, 1.6]])
    ev = _evaluate(_critic(), w, theta)
    assert ev.regret.shape == (3,) and ev.costs.shape == (3,)
    assert ev.regret.min() >= 1.0 and np.all(np.isfinite(ev.regret))
    # no hypotheses and no hold model: the recorded policy replays its own cost (rectangle rule)
    bare = _critic(hold_model=False, tail=0.0)
    bare_ev = _evaluate(bare, _window(0.0, 0.4), theta)
    true_cost = float(np.sum((w.x1**2 + w.x2**2 + w.u**2)[:-1]) * 0.02)
    assert bare_ev.costs[0] == pytest.approx(true_cost, rel=1e-9)
    gap = Window(np.delete(w.t, [100, 101, 102, 103]), w.x1[:-4], w.x2[:-4], w.u[:-4])
    fam = ScheduleFamily(ActorConfig(), K)
    cand = Candidates(theta, fam.outputs, fam.distinct, 0.2, 0.0, 0.04)
    assert _critic().evaluate(gap, cand) is None


def test_critic_fits_the_gravity_a_lean_needs_and_keeps_the_largest():
    crit = _critic()
    lean = 0.3 + 0.02 * np.sin(np.arange(500) * 0.05)
    assert crit.fit(6.0 * np.sin(lean), lean, 0.02) == pytest.approx(6.0, rel=0.05)
    assert crit.fit(np.zeros(500), np.zeros(500), 0.02) == pytest.approx(6.0, rel=0.05)
    crit.reset()
    assert crit.gamma == 0.0


# --- the paper's critic -------------------------------------------------------------------------


def test_paper_critic_fits_the_integral_bellman_equation_on_its_intervals():
    # W_c (phi(X_j) - phi(X_i)) + rho (t_j - t_i) = -int cost on intervals of one learner
    # period: the residual reported is the fit's, and below that of no critic at all
    w_ = _window(0.0, 0.0)
    fit = fit_paper_critic(PaperCriticConfig(), w_.t, w_.x1, w_.x2, w_.u, (1.0, 1.0), 1.0, 0.04)
    assert fit is not None
    w, residual = fit
    assert w.shape == (7,) and np.all(np.isfinite(w))
    idx = np.arange(0, len(w_.t) - 2, 2)
    from rwbr_learner.rs_tsmc.paper_critic import critic_rows

    phi = critic_rows(w_.x1, w_.x2)
    c = np.concatenate(([0.0], np.cumsum((w_.x1**2 + w_.x2**2 + w_.u**2)[:-1] * 0.02)))
    lhs = (phi[idx + 2] - phi[idx]) @ w[:6] + w[6] * (w_.t[idx + 2] - w_.t[idx])
    err = lhs + (c[idx + 2] - c[idx])
    assert residual == pytest.approx(float(np.sqrt(np.mean(err**2))), rel=1e-9)
    assert residual < float(np.sqrt(np.mean((c[idx + 2] - c[idx]) ** 2)))
    # bounded, and nothing to fit on fewer than 10 intervals
    capped = fit_paper_critic(
        PaperCriticConfig(max_weight_norm=1e-3), w_.t, w_.x1, w_.x2, w_.u, (1.0, 1.0), 1.0, 0.04
    )
    assert capped is not None and np.linalg.norm(capped[0][:6]) == pytest.approx(1e-3)
    t = w_.t[:15]
    assert fit_paper_critic(PaperCriticConfig(), t, t, t, t, (1.0, 1.0), 1.0, 0.04) is None
