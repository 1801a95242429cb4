"""Learner cores: Riccati convergence of the data-driven iteration, bounded weights, K, the
RS-TSMC replay's gravity model and its fit."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rwbr_common.model import NOMINAL_PARAMS, TRUE_PARAMS
from rwbr_control.tsmc import KappaBounds, Tsmc, TsmcGains
from rwbr_learner.base import ControlSample
from rwbr_learner.basis_functions import kappa_from_u_adp, u_adp_interval
from rwbr_learner.config import LearnerConfig
from rwbr_learner.disturbance_replay import ReplayRun
from rwbr_learner.factory import make_learner
from rwbr_learner.radp import RadpActorCritic
from rwbr_learner.rs_tsmc import RsTsmcLearner, fit_gravity, push_step
from rwbr_sim.disturbance import CASE2_PULSES
from rwbr_tools.episode import EpisodeConfig, run_episode

SQRT3 = math.sqrt(3.0)


def _linear_data(duration: float = 30.0, dt: float = 0.02, seed: int = 0):
    """Double integrator x1' = x2, x2' = u under a stabilising policy plus probing noise."""
    rng = np.random.default_rng(seed)
    x1, x2 = 0.5, 0.0
    freqs = rng.uniform(0.5, 8.0, 8)
    phases = rng.uniform(0, 2 * np.pi, 8)
    out = []
    h = dt / 20
    for k in range(int(duration / dt)):
        t = k * dt
        u = -x1 - 2.0 * x2 + 0.5 * float(np.sin(freqs * t + phases).sum())
        out.append(ControlSample(t, x1, x2, 0.0, 0.0, 0.0, 0.0, u, u))
        for _ in range(20):  # exact enough: u held, fine steps
            x1 += h * x2 + 0.5 * h * h * u
            x2 += h * u
    return out


def test_off_policy_iteration_converges_to_riccati_on_a_linear_plant():
    # With u_tsmc = 0 and no constraint, eq. 19 in least squares is policy iteration for
    # x' = A x + B u, cost x^T x + u^2: P = [[sqrt3, 1], [1, sqrt3]], u* = -x1 - sqrt3 x2.
    cfg = LearnerConfig(
        update="irl", window=60.0, refit_period=2.0, explore_std=0.0, pi_iterations=4, ridge=1e-9
    )
    lrn = RadpActorCritic(
        cfg,
        gains=TsmcGains(),
        bounds=KappaBounds(),
        dt=0.04,
        update="irl",
        cost_on_total=True,
        constrained=False,
    )
    lrn.load_state_dict({"w_c": [0.0] * 6, "w_a": [-1.0, -2.0] + [0.0] * 6})
    data = _linear_data()
    for i, s in enumerate(data):
        lrn.observe(s)
        if i % 2 == 0:
            lrn.tick(s.t)
    w_c, w_a = lrn.w_c, lrn.w_a
    # V = sqrt3 x1^2 + sqrt3 x2^2 + 2 x1 x2 on the basis [x1^2, x2^2, x1 x2, ...]
    np.testing.assert_allclose(w_c[:3], [SQRT3, SQRT3, 2.0], rtol=0.05, atol=0.05)
    np.testing.assert_allclose(w_a[:2], [-1.0, -SQRT3], rtol=0.05, atol=0.05)
    # Higher-order terms are weakly excited; what matters is the policy over the visited states.
    from rwbr_learner.basis_functions import actor_basis

    err = [abs(w_a @ actor_basis(s.x1, s.x2) + s.x1 + SQRT3 * s.x2) for s in data]
    scale = max(abs(s.x1 + SQRT3 * s.x2) for s in data)
    assert max(err) < 0.05 * scale and abs(lrn.rho) < 0.05


@pytest.mark.parametrize("update", ["paper", "irl"])
def test_weights_stay_bounded_on_case_2(update):
    cfg = EpisodeConfig(
        case=2,
        controller="rs-tsmc",
        duration=15.0,
        learner=LearnerConfig(update=update, max_weight_norm=50.0),
    )
    res = run_episode(cfg)
    for key in ("Wc_norm", "Wa_norm"):
        v = res.learner_series[key]
        assert np.all(np.isfinite(v)) and v.max() <= 50.0 + 1e-9


def test_paper_update_barely_moves_the_weights():
    # The reproduction notes' finding, kept visible: eqs. 23-24 as printed hardly learn.
    res = run_episode(
        EpisodeConfig(
            case=1, controller="rs-tsmc", duration=20.0, learner=LearnerConfig(update="paper")
        )
    )
    assert res.learner_series["Wa_norm"][-1] < 1e-2


samples = st.builds(
    ControlSample,
    t=st.floats(0, 100),
    x1=st.floats(-1.5, 1.5),
    x2=st.floats(-20, 20),
    s=st.floats(-20, 20),
    zeta1=st.floats(-20, 20),
    zeta2=st.floats(-20, 20),
    u_tsmc=st.floats(-50, 50),
    u_adp=st.floats(-50, 50),
    u=st.floats(-50, 50),
)


@settings(max_examples=60, deadline=None)
@given(
    data=st.lists(samples, min_size=1, max_size=40),
    mode=st.sampled_from(["rs-tsmc", "r-tsmc", "s-tsmc"]),
)
def test_every_learner_output_is_inside_K(data, mode):
    bounds = KappaBounds()
    lrn = make_learner(mode, LearnerConfig(warmup=0.0, refit_period=0.04))
    t = 0.0
    for s in sorted(data, key=lambda x: x.t):
        lrn.observe(s)
        t = max(t, s.t)
        out = lrn.tick(t)
        assert bounds.contains(out.kappa)


def test_nan_samples_are_rejected_and_counted():
    lrn = make_learner("rs-tsmc")
    good = ControlSample(0.0, 0.1, 0.0, 0.3, 0.3, 0.3, -1.0, 0.0, -1.0)
    bad = ControlSample(0.02, math.nan, 0.0, 0.3, 0.3, 0.3, -1.0, 0.0, -1.0)
    old = ControlSample(-1.0, 0.1, 0.0, 0.3, 0.3, 0.3, -1.0, 0.0, -1.0)
    assert lrn.observe(good) and not lrn.observe(bad) and not lrn.observe(old)
    assert lrn.tick(0.04).telemetry["samples_rejected"] == 2.0


@given(u=st.floats(-100, 100), s=st.floats(-10, 10))
def test_kappa_mapping_reproduces_u_adp_inside_the_interval(u, s):
    b = KappaBounds()
    z2 = math.copysign(abs(s) ** (17 / 19), s)
    k = kappa_from_u_adp(u, s, z2, b.k_min, b.k_max)
    assert b.contains(k)
    lo, hi = u_adp_interval(s, z2, b.k_min, b.k_max)
    achieved = -(k[0] * s + k[1] * z2)
    assert achieved == pytest.approx(min(hi, max(lo, u)), abs=1e-9)


def test_bad_learner_settings_are_refused():
    with pytest.raises(ValueError, match="update"):
        LearnerConfig(update="magic")
    with pytest.raises(ValueError, match="window"):
        LearnerConfig(window=-1.0)
    with pytest.raises(ValueError, match="lean_fraction"):
        LearnerConfig(lean_fraction=(0.7, 0.3))
    with pytest.raises(ValueError, match="lean_calm"):
        LearnerConfig(lean_calm=-1.0)
    with pytest.raises(ValueError, match="memory"):
        LearnerConfig(memory=0)
    with pytest.raises(ValueError, match="gravity_fit"):
        LearnerConfig(gravity_fit=math.nan)
    with pytest.raises(ValueError, match="gain_spread"):
        LearnerConfig(gain_spread=-0.1)
    with pytest.raises(ValueError, match="lean_guard"):
        LearnerConfig(lean_guard=(0.3, 0.1))
    with pytest.raises(ValueError, match="lean_guard_tau"):
        LearnerConfig(lean_guard_tau=math.inf)
    with pytest.raises(ValueError, match="guard_push_s"):
        LearnerConfig(guard_push_s=0.0)
    for name in ("guard_push", "guard_push_hold", "push_floor"):
        with pytest.raises(ValueError, match=name):
            LearnerConfig(**{name: -1.0})
    with pytest.raises(ValueError, match="gravity_spread"):
        LearnerConfig(gravity_spread=-1.0)
    with pytest.raises(ValueError, match="gravity_fade"):
        LearnerConfig(gravity_fade=0.0)
    for bad in ((0.3, 0.1), (0.1, 1.5), (math.nan, 0.2), (0.2, 0.2)):
        with pytest.raises(ValueError, match="spread_lean"):
            LearnerConfig(spread_lean=bad)
    with pytest.raises(ValueError, match="mode"):
        make_learner("pid")
    lrn = make_learner("rs-tsmc")
    with pytest.raises(ValueError, match="outside K"):
        lrn.load_state_dict({"theta": [2.0, 3.0, 0.1, 0.2]})
    with pytest.raises(ValueError, match="gravity"):
        lrn.load_state_dict({"theta": [0.0, 0.0, 0.6, 1.6], "gravity": [-3.0]})


DT = 0.02
CASE1_LIKE = (1.0, 3.0, 7.0, 11.0)  # rad/s: a zero-mean exogenous rest of d*


def _exogenous(n: int) -> np.ndarray:
    t = DT * np.arange(n)
    return 0.5 * np.sin(np.multiply.outer(t, CASE1_LIKE)).sum(axis=1)


def _closed_loop(kappa: float, gamma: float, e: np.ndarray, x1_0: float = 0.15):
    """x2' = u + gamma sin(x1) + e with the TSMC of eq. 5 (kappa from the second period on, as
    a learner's output arrives), the replay's own discretisation; x1, x2, u per period, V_c."""
    ctrl = Tsmc()
    x1, x2, cost = x1_0, 0.0, 0.0
    rows = []
    for k, ek in enumerate(e):
        u = ctrl.compute(x1, x2, (kappa, kappa) if k else (0.0, 0.0)).u
        rows.append((x1, x2, u))
        x2n = x2 + DT * (u + gamma * math.sin(x1) + ek)
        cost += (x1 * x1 + x2 * x2 + u * u) * DT
        x1 += 0.5 * DT * (x2 + x2n)
        x2 = x2n
    x1s, x2s, us = (np.array(c) for c in zip(*rows, strict=True))
    return x1s, x2s, us, cost


def test_replay_with_the_gravity_model_predicts_another_policy():
    # Data recorded with high gains on a plant with 6 1/s^2 more gravity than nominal; the
    # replay of the lowest gains misses the lean they cause unless gamma is modelled.
    gamma, e = 6.0, _exogenous(500)
    x1, x2, u, _ = _closed_loop(0.8, gamma, e)
    _, _, _, truth = _closed_loop(-0.8, gamma, e[:-1])
    d_star = np.diff(x2) / DT - u[:-1]
    theta = np.array([[-0.8, -0.8, 0.6, 1.6]] * 2)
    model = (np.zeros(2), np.array([0.0, gamma]), u[:-1], np.sin(x1[:-1]))
    run = ReplayRun(x1[0], x2[0], d_star, DT, 2, TsmcGains(), theta, 0.2, 0.0, (1.0, 1.0), 1.0,
                    1.0, None, model)  # fmt: skip
    run.advance(len(d_star))
    exogenous, modelled = run.costs()
    assert modelled == pytest.approx(truth, rel=1e-3)
    assert exogenous < 0.5 * truth  # the exogenous replay misses the lean


def test_gravity_fit_reads_a_lean_and_ignores_no_lean():
    e = _exogenous(500)
    t = DT * np.arange(500)
    lean = 0.3 + 0.05 * np.sin(2.0 * t)
    # quasi-static lean: the controller holds u = -(gamma sin x1 + e), so d* = gamma sin x1 + e
    fit = fit_gravity(6.0 * np.sin(lean) + e, lean, DT, 4.0, 0.1, (0.3, 0.7), 1e-3, 15.0)
    assert fit == pytest.approx(6.0, rel=0.1)
    upright = 0.05 * np.sin(3.0 * t)
    assert (
        fit_gravity(6.0 * np.sin(upright) + e, upright, DT, 4.0, 0.1, (0.3, 0.7), 1e-3, 15.0) == 0.0
    )
    # a stabilising mismatch is not relied on; a lean on half the window counts half
    assert fit_gravity(-6.0 * np.sin(lean) + e, lean, DT, 4.0, 0.1, (0.3, 0.7), 1e-3, 15.0) == 0.0
    half = np.where(t < 5.0, lean, 0.0)
    g = fit_gravity(6.0 * np.sin(half) + e, half, DT, 4.0, 0.1, (0.3, 0.7), 1e-3, 15.0)
    assert 0.0 < g < 0.6 * 6.0


def _held_lean(lrn, x1: float, seconds: float) -> tuple[float, float]:
    """Feed a learner a robot held still at roll x1 with a policy of the lowest gains."""
    lrn.theta = np.array([-0.8, -0.8, 0.6, 1.6])
    lrn.last_slot = math.inf  # no policy iteration: only the live floor acts
    out = (0.0, 0.0)
    for k in range(round(seconds / 0.04)):
        t = 0.04 * k
        lrn.observe(ControlSample(t, x1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
        out = lrn.tick(t).kappa
    return out


def test_lean_guard_raises_the_floor_on_a_held_lean_only():
    # |x1| = 0.3 is below the |x1| floor (0.35-0.55 rad); held for 3 s on one side, the lean
    # guard raises kappa to the floor's top (0, plain TSMC); a brief or a small lean does not
    assert _held_lean(make_learner("rs-tsmc"), 0.3, 3.0) == pytest.approx((0.0, 0.0), abs=1e-6)
    assert _held_lean(make_learner("rs-tsmc"), -0.3, 3.0) == pytest.approx((0.0, 0.0), abs=1e-6)
    assert max(_held_lean(make_learner("rs-tsmc"), 0.3, 0.1)) < -0.7
    assert max(_held_lean(make_learner("rs-tsmc"), 0.1, 3.0)) == pytest.approx(-0.8)
    off = make_learner("rs-tsmc", LearnerConfig(lean_guard_tau=0.0))
    assert max(_held_lean(off, 0.3, 3.0)) == pytest.approx(-0.8)


def test_push_step_reads_a_step_of_the_mean_disturbance():
    # x2' = u + d* (eq. 4) with u held per period: d* steps from 0.5 to 6.5 at 2 s
    t = DT * np.arange(151)
    u = np.sin(3.0 * t)
    d = np.where(t < 2.0, 0.5, 6.5)
    x2 = np.concatenate(([0.0], np.cumsum(DT * (u[:-1] + d[:-1]))))
    assert push_step(t[:126], x2[:126], u[:126], 0.5) == pytest.approx(6.0, abs=1e-9)
    steady = np.concatenate(([0.0], np.cumsum(DT * (u[:-1] + 6.5))))
    assert push_step(t, steady, u, 0.5) == pytest.approx(0.0, abs=1e-9)
    smooth = np.concatenate(([0.0], np.cumsum(DT * (u[:-1] + _exogenous(151)[:-1]))))
    assert abs(push_step(t, smooth, u, 0.5)) < 1.0  # case 1's kind of disturbance: no push
    assert push_step(t[:40], x2[:40], u[:40], 0.5) == 0.0  # less than two windows of data
    gap = np.delete(np.arange(126), np.arange(90, 100))  # 0.2 s of samples missing
    assert push_step(t[gap], x2[gap], u[gap], 0.5) == 0.0  # a stalled loop is not a push


def _push_readings(case: int, noise_std: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """push_step over the last 1 s at every other sample of a TSMC episode on the paper's
    plant: (times, readings)."""
    s = run_episode(EpisodeConfig(case=case, controller="tsmc", noise_std=noise_std)).series
    t, x2, u = s["t"], s["x2"], s["u"]
    ks = np.arange(60, len(t), 2)
    vals = []
    for k in ks:
        i = max(int(np.searchsorted(t, t[k] - 1.0 - 1e-9)) - 1, 0)
        vals.append(push_step(t[i : k + 1], x2[i : k + 1], u[i : k + 1], 0.5))
    return t[ks], np.abs(vals)


def test_the_default_push_threshold_tells_case_2_pulses_from_case_1():
    # the default guard_push with margin on both sides: case 1's disturbance (with the sweep's
    # pavement noise, 0.01, and 5 times that) never reads as a push, each case-2 pulse does
    # within 0.5 s of its start
    thr = LearnerConfig().guard_push
    for noise in (0.0, 0.01, 0.05):
        assert _push_readings(1, noise)[1].max() < 0.7 * thr
    t, vals = _push_readings(2)
    for start, _, _ in CASE2_PULSES:
        assert vals[(t > start) & (t < start + 0.5)].max() > 1.2 * thr
        assert vals[(t > start - 4.0) & (t < start)].max() < thr  # and none before it


def _pushed_lean(
    lrn, push_at: float, seconds: float, x1: float = 0.3
) -> tuple[tuple[float, float], float]:
    """A robot held at roll x1 with the lowest gains while d* steps by 6 1/s^2 at
    ``push_at``: the last kappa and whether the guard was off at the end."""
    lrn.theta = np.array([-0.8, -0.8, 0.6, 1.6])
    lrn.last_slot = math.inf
    out, x2 = (0.0, 0.0), 0.0
    for k in range(round(seconds / 0.04)):
        t = 0.04 * k
        lrn.observe(ControlSample(t, x1, x2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
        res = lrn.tick(t)
        out = res.kappa
        x2 += 0.04 * (6.0 if t >= push_at else 0.0)
    return out, res.telemetry["guard_pushed"]


def test_lean_guard_is_off_for_guard_push_hold_after_a_push():
    # guard_push (4, the default): pushed at 1.5 s by a step of 6, the lean is the push's, and
    # the guard stays off until 5.5 s
    push = LearnerConfig()
    kappa, pushed = _pushed_lean(make_learner("rs-tsmc", push), 1.5, 3.0)
    assert kappa == pytest.approx((-0.8, -0.8)) and pushed == 1.0
    # the push lasts (d* stays 6 above its start): no new step, the guard is back after 4 s
    kappa, pushed = _pushed_lean(make_learner("rs-tsmc", push), 1.5, 7.5)
    assert kappa == pytest.approx((0.0, 0.0), abs=1e-6) and pushed == 0.0
    # guard_push 0: never off
    never = make_learner("rs-tsmc", LearnerConfig(guard_push=0.0))
    assert _pushed_lean(never, 1.5, 3.0)[0] == pytest.approx((0.0, 0.0), abs=1e-6)
    # at 0.45 rad the |x1| floor is -0.4 (0.35-0.55 rad: -0.8 to 0); after a push its points
    # move out by push_floor (0.15 rad), so it is -0.8 until the push's period ends
    no_guard = LearnerConfig(lean_guard_tau=0.0)
    kappa, pushed = _pushed_lean(make_learner("rs-tsmc", no_guard), 1.5, 3.0, 0.45)
    assert kappa == pytest.approx((-0.8, -0.8)) and pushed == 1.0
    kappa, _ = _pushed_lean(
        make_learner("rs-tsmc", LearnerConfig(lean_guard_tau=0.0, guard_push=0.0)), 1.5, 3.0, 0.45
    )
    assert kappa == pytest.approx((-0.4, -0.4))


def test_the_replay_moves_the_floor_where_it_was_moved():
    # the same data replayed with the floor's points moved out by 0.15 rad over its first half
    # costs a low-gain candidate otherwise than unmoved, and moving it by 0 changes nothing
    e = _exogenous(400) + np.where(np.arange(400) < 200, 8.0, 0.0)  # leans past 0.35 rad
    x1, x2, u, _ = _closed_loop(-0.8, 0.0, e)
    d_star = np.diff(x2) / DT - u[:-1]
    theta = np.array([[-0.8, -0.8, 0.6, 1.6]])
    floor = ((0.35, 0.55, 0.75), (-0.8, 0.0, 0.8))
    args = (x1[0], x2[0], d_star, DT, 2, TsmcGains(), theta, 0.2, 0.0, (1.0, 1.0), 1.0, 1.2, floor)
    costs = []
    for shift in (None, np.zeros(len(d_star)), np.where(np.arange(len(d_star)) < 200, 0.15, 0.0)):
        run = ReplayRun(*args, None, None, shift)
        run.advance(len(d_star))
        costs.append(float(run.costs()[0]))
    assert np.max(np.abs(x1)) > 0.4
    assert costs[1] == costs[0] and abs(costs[2] - costs[0]) > 1e-3 * costs[0]


def test_input_gain_hypotheses_replay_the_recorded_policy_exactly():
    # beta (u - u_rec) vanishes for the recorded policy: its replayed cost is the same under
    # every input-gain hypothesis, while another policy's cost depends on the hypothesis
    e = _exogenous(500)
    x1, x2, u, _ = _closed_loop(0.4, 0.0, e)
    d_star = np.diff(x2) / DT - u[:-1]
    betas = np.array([0.0, -0.15, 0.15])
    theta = np.array([[0.4, 0.4, 0.6, 1.6]] * 3 + [[-0.8, -0.8, 0.6, 1.6]] * 3)
    model = (np.tile(betas, 2), np.zeros(6), u[:-1], np.sin(x1[:-1]))
    run = ReplayRun(x1[0], x2[0], d_star, DT, 2, TsmcGains(), theta, 0.2, 0.0, (1.0, 1.0), 1.0,
                    1.0, None, model)  # fmt: skip
    run.advance(len(d_star))
    c = run.costs()
    assert c[1] == pytest.approx(c[0], rel=1e-9) and c[2] == pytest.approx(c[0], rel=1e-9)
    assert abs(c[4] - c[3]) > 1e-3 * c[3] and abs(c[5] - c[3]) > 1e-3 * c[3]


def test_hold_model_makes_the_replay_predict_the_true_plant():
    # Data of plain TSMC on the paper's plant (case 1, 50 s); replayed with the plant's own
    # input gain and gravity mismatch, constant corrections are predicted within 2 % of their
    # real V_c only with the gravity drift within a held period modelled (without it, the
    # lowest gains are rated about 10 % too cheap).
    p, n = TRUE_PARAMS, NOMINAL_PARAMS
    rec = run_episode(EpisodeConfig(case=1, controller="tsmc")).series
    x1, x2, u = rec["x1"], rec["x2"], rec["u"]
    d_star = np.diff(x2) / DT - u[:-1]
    ks = np.array([0.8, -0.8])
    theta = np.column_stack([ks, ks, [0.6, 0.6], [1.6, 1.6]])
    beta = (n.J - n.I2) / (p.J - p.I2) - 1.0
    gamma = (p.M - n.M) * p.g / (p.J - p.I2)
    model = (np.full(2, beta), np.full(2, gamma), u[:-1], np.sin(x1[:-1]))
    hold = (p.M * p.g / (p.J - p.I2) * DT / 2.0, np.cos(x1[:-1]) * x2[:-1])
    real = [
        run_episode(EpisodeConfig(case=1, controller="tsmc", const_kappa=(k, k))).V_c for k in ks
    ]
    costs = {}
    for name, h in (("hold", hold), ("no hold", None)):
        run = ReplayRun(x1[0], x2[0], d_star, DT, 2, TsmcGains(), theta, 0.2, 0.0, (1.0, 1.0),
                        1.0, 1.0, None, model, h)  # fmt: skip
        run.advance(len(d_star))
        costs[name] = run.costs()
    assert costs["hold"] == pytest.approx(real, rel=0.02)
    assert costs["no hold"][1] < 0.95 * real[1]


def _telemetry(case: int, seconds: float) -> list[ControlSample]:
    s = run_episode(EpisodeConfig(case=case, controller="tsmc", duration=seconds)).series
    cols = ("t", "x1", "x2", "s", "s", "s", "u_tsmc", "u_adp", "u")
    return [ControlSample(*(float(s[c][k]) for c in cols)) for k in range(len(s["t"]))]


def test_a_deferred_policy_iteration_gives_what_an_immediate_one_gives():
    # A node runs improve() right after publishing; the batch episode and the offline replay
    # let the next tick run it, when two more samples are in. Both must give the same kappa.
    samples = _telemetry(2, 14.0)
    outs = []
    for immediate in (True, False):
        lrn = make_learner("rs-tsmc")
        kappas = []
        for k, smp in enumerate(samples):
            lrn.observe(smp)
            if k % 2 == 0:
                out = lrn.tick(smp.t)
                kappas.append((out.kappa, out.telemetry["replay_cost"]))
                if immediate:
                    lrn.improve()
        outs.append(kappas)
    assert outs[0] == outs[1]  # same corrections, same replayed costs (nan before the first)
    assert len({k for k, _ in outs[0]}) > 3  # it learned something on the way


def _select_lowest(lrn: RsTsmcLearner) -> np.ndarray:
    """Theta after one selection, from the highest constant gains, whose replay favours the
    lowest constant gains."""
    lrn.theta = np.array([0.8, 0.8, 0.05, 0.3])
    lrn.regret_hist.clear()
    regret = np.full(len(lrn.grid) + 1, 2.0)
    regret[np.flatnonzero(np.all(lrn.grid == [-0.8, -0.8, 0.05, 0.3], axis=1))] = 1.0
    lrn._select(regret, regret)
    return lrn.theta


def _choose(lrn: RsTsmcLearner, x1: float) -> np.ndarray:
    """:func:`_select_lowest` with the robot at roll x1 at the tick."""
    lrn._tick_lean, lrn.env = abs(x1), 0.0
    return _select_lowest(lrn)


def test_gains_are_not_lowered_while_the_robot_leans():
    lrn = make_learner("rs-tsmc")
    assert isinstance(lrn, RsTsmcLearner)
    assert _choose(lrn, 0.3).tolist() == [0.8, 0.8, 0.05, 0.3]  # leaning: kept
    assert _choose(lrn, -0.3).tolist() == [0.8, 0.8, 0.05, 0.3]
    assert _choose(lrn, 0.02).tolist() == [-0.8, -0.8, 0.05, 0.3]  # upright: lowered


def _choose_after(lrn: RsTsmcLearner, lean_until: float) -> np.ndarray:
    """Theta after a selection at t = 2 s that favours the lowest gains, the robot having
    leant at x1 = 0.2 until ``lean_until`` and been upright since."""
    lrn.last_slot = math.inf  # no policy iteration of its own
    for k in range(101):
        t = 0.02 * k
        lrn.observe(ControlSample(t, 0.2 if t < lean_until else 0.0, *(0.0,) * 7))
        if k % 2 == 0:
            lrn.tick(t)
    return _select_lowest(lrn)


def test_gains_are_not_lowered_within_lean_calm_of_a_lean():
    # upright at the tick, but it leant 0.5 s before: not calm yet (lean_calm 1 s)
    lrn = make_learner("rs-tsmc")
    assert isinstance(lrn, RsTsmcLearner)
    assert _choose_after(lrn, 1.5).tolist() == [0.8, 0.8, 0.05, 0.3]
    lrn = make_learner("rs-tsmc")
    assert _choose_after(lrn, 0.5).tolist() == [-0.8, -0.8, 0.05, 0.3]  # 1.5 s of calm
    # lean_calm 0: only the tick's x1 counts, as before round 5
    lrn = make_learner("rs-tsmc", LearnerConfig(lean_calm=0.0))
    assert _choose_after(lrn, 1.5).tolist() == [-0.8, -0.8, 0.05, 0.3]


def test_gravity_fit_counts_leans_on_both_sides_if_asked():
    e = _exogenous(500)
    t = DT * np.arange(500)
    lean = np.where(t < 5.0, -0.3, 0.3) + 0.05 * np.sin(2.0 * t)
    args = (6.0 * np.sin(lean) + e, lean, DT, 2.0, 0.1, (0.3, 0.7), 1e-3, 15.0)
    one_sided = fit_gravity(*args)  # half the window on each side: weighed in by 1/2
    both = fit_gravity(*args, both_sides=True)
    assert both == pytest.approx(6.0, rel=0.15)
    assert one_sided == pytest.approx(both / 2.0, rel=0.05)


def test_the_stabilising_gravity_hypothesis_fades_out_as_gravity_is_fitted():
    lrn = make_learner("rs-tsmc")
    assert isinstance(lrn, RsTsmcLearner)
    gammas = []
    for g in (0.0, 0.5, 1.0, 2.0, 4.0):
        lrn.gamma = g
        h = lrn._hypotheses(0.5)  # a window that leant (a pulse): weighed in fully
        assert sorted(set(h[:, 0])) == pytest.approx([-0.15, 0.0, 0.15])
        gammas.append(sorted(set(h[:, 1])))
    # gravity_spread 8, gravity_fade 2: gamma - 8 (1 - gamma / 2), gone from gamma = 2 on
    assert gammas == [[-8.0, 0.0], [-5.5, 0.5], [-3.0, 1.0], [2.0], [4.0]]


def test_the_stabilising_gravity_hypothesis_is_weighed_in_only_where_the_robot_leant():
    lrn = make_learner("rs-tsmc")
    assert isinstance(lrn, RsTsmcLearner)
    gammas = []
    for share in (0.0, 0.1, 0.15, 0.2, 0.6):  # spread_lean (0.1, 0.2)
        gammas.append(sorted(set(lrn._hypotheses(share)[:, 1].round(9))))
    assert gammas == [[0.0], [0.0], [-4.0, 0.0], [-8.0, 0.0], [-8.0, 0.0]]
    always = make_learner("rs-tsmc", LearnerConfig(spread_lean=(0.0, 0.0)))
    assert isinstance(always, RsTsmcLearner)
    assert sorted(set(always._hypotheses(0.0)[:, 1])) == [-8.0, 0.0]


def test_the_safety_floor_rises_to_the_top_of_K_near_a_fall():
    lrn = make_learner("rs-tsmc")
    assert isinstance(lrn, RsTsmcLearner)
    # (|x1|, kappa): kappa_min up to 0.35 rad, 0 (plain TSMC) at 0.55, the top of K at 0.75
    assert lrn.floor_points() == ((0.35, 0.55, 0.75), (-0.8, 0.0, 0.8))
    floor = [lrn._safety_floor(x)[0] for x in (0.2, 0.45, 0.55, 0.65, -0.75, 1.0)]
    assert floor == pytest.approx([-0.8, -0.4, 0.0, 0.4, 0.8, 0.8])
    off = make_learner("rs-tsmc", LearnerConfig(rescue_x1=0.0))
    assert isinstance(off, RsTsmcLearner)
    assert off._safety_floor(1.0)[0] == pytest.approx(0.0)
