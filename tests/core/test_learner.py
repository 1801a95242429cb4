"""Learner cores: Riccati convergence of the data-driven iteration, bounded weights, K, the
telemetry contract, the RS-TSMC replay's plant model on closed-loop data and its fit."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from msg_defs.fields import LEARNER_FIELDS
from rwbr_common.model import NOMINAL_PARAMS, TRUE_PARAMS
from rwbr_control.modes import MODES
from rwbr_control.tsmc import KappaBounds, Tsmc, TsmcGains
from rwbr_learner.base import ControlSample
from rwbr_learner.basis_functions import kappa_from_u_adp, u_adp_interval
from rwbr_learner.config import (
    ExplorationConfig,
    IrlUpdateConfig,
    LearnerConfig,
    RadpConfig,
    STsmcConfig,
)
from rwbr_learner.factory import make_learner
from rwbr_learner.radp import RadpActorCritic
from rwbr_learner.rs_tsmc import fit_gravity, push_step
from rwbr_learner.rs_tsmc.actor import ScheduleFamily
from rwbr_learner.rs_tsmc.config import RsTsmcConfig
from rwbr_learner.rs_tsmc.replay import (
    CandidatePolicies,
    ClosedLoop,
    GravityMismatch,
    HoldDrift,
    InputGain,
    RecordedWindow,
    ReplayModel,
    ReplayRun,
)
from rwbr_learner.rs_tsmc.shield import PushTestConfig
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
    cfg = RadpConfig(
        update="irl",
        irl=IrlUpdateConfig(window=60.0, refit_period=2.0, pi_iterations=4, ridge=1e-9),
        explore=ExplorationConfig(std=0.0),
    )
    lrn = RadpActorCritic(
        cfg, gains=TsmcGains(), bounds=KappaBounds(), dt=0.04, cost_on_total=True, constrained=False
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
    radp = RadpConfig(update=update, max_weight_norm=50.0)
    cfg = EpisodeConfig(
        case=2,
        controller="rs-tsmc-paper",
        duration=15.0,
        learner=LearnerConfig(rs_tsmc_paper=radp),
    )
    res = run_episode(cfg)
    for key in ("Wc_norm", "Wa_norm"):
        v = res.learner_series[key]
        assert np.all(np.isfinite(v)) and v.max() <= 50.0 + 1e-9


def test_paper_update_barely_moves_the_weights():
    # The reproduction notes' finding, kept visible: eqs. 23-24 as printed hardly learn.
    res = run_episode(EpisodeConfig(case=1, controller="rs-tsmc-paper", duration=20.0))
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
    mode=st.sampled_from(["rs-tsmc", "r-tsmc", "s-tsmc", "rs-tsmc-paper"]),
)
def test_every_learner_output_is_inside_K(data, mode):
    bounds = KappaBounds()
    fast = IrlUpdateConfig(warmup=0.0, refit_period=0.04)
    cfg = LearnerConfig(
        rs_tsmc=RsTsmcConfig(warmup=0.0, refit_period=0.04),
        r_tsmc=RadpConfig(update="irl", irl=fast),
    )
    lrn = make_learner(mode, cfg)
    t = 0.0
    for s in sorted(data, key=lambda x: x.t):
        lrn.observe(s)
        t = max(t, s.t)
        out = lrn.tick(t)
        assert bounds.contains(out.kappa)
        assert tuple(out.telemetry) == lrn.telemetry_keys


@pytest.mark.parametrize("mode", MODES)
def test_every_learner_declares_the_telemetry_it_produces(mode):
    # the contract the node publishes: LEARNER_FIELDS first, then the learner's own, exactly
    # the keys of the batch episode's learner series
    res = run_episode(EpisodeConfig(case=2, controller=mode, duration=3.0))
    lrn = make_learner(mode)
    assert lrn.telemetry_keys[: len(LEARNER_FIELDS)] == LEARNER_FIELDS
    assert set(res.learner_series) == set(lrn.telemetry_keys)
    kappa = np.column_stack((res.learner_series["d_alpha1"], res.learner_series["d_beta1"]))
    assert np.all(np.abs(kappa) <= 0.8)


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
    from rwbr_learner.rs_tsmc.critic import (
        GainHypothesesConfig,
        GravityFitConfig,
        ReplayCriticConfig,
        StabilisingGravityConfig,
    )
    from rwbr_learner.rs_tsmc.selector import NoLoweringConfig, SelectorConfig
    from rwbr_learner.rs_tsmc.shield import FloorConfig, LeanGuardConfig

    with pytest.raises(ValueError, match="update"):
        RadpConfig(update="magic")
    with pytest.raises(ValueError, match="window"):
        RsTsmcConfig(window=-1.0)
    with pytest.raises(ValueError, match="window"):
        IrlUpdateConfig(window=0.0)
    with pytest.raises(ValueError, match="td_gain"):
        STsmcConfig(td_gain=math.nan)
    with pytest.raises(ValueError, match="lean_fraction"):
        GravityFitConfig(lean_fraction=(0.7, 0.3))
    with pytest.raises(ValueError, match="calm"):
        NoLoweringConfig(calm=-1.0)
    with pytest.raises(ValueError, match="memory"):
        SelectorConfig(memory=0)
    with pytest.raises(ValueError, match="average"):
        GravityFitConfig(average=math.nan)
    with pytest.raises(ValueError, match="spread"):
        GainHypothesesConfig(spread=-0.1)
    with pytest.raises(ValueError, match="band"):
        LeanGuardConfig(band=(0.3, 0.1))
    with pytest.raises(ValueError, match="tau"):
        LeanGuardConfig(tau=math.inf)
    with pytest.raises(ValueError, match="span"):
        PushTestConfig(span=0.0)
    for name in ("threshold", "hold", "floor_shift"):
        with pytest.raises(ValueError, match=name):
            PushTestConfig(**{name: -1.0})
    with pytest.raises(ValueError, match="x1"):
        FloorConfig(x1=(0.5, 0.3))
    with pytest.raises(ValueError, match="fade"):
        StabilisingGravityConfig(fade=0.0)
    for bad in ((0.3, 0.1), (0.1, 1.5), (math.nan, 0.2), (0.2, 0.2)):
        with pytest.raises(ValueError, match="lean_share"):
            StabilisingGravityConfig(lean_share=bad)
    with pytest.raises(ValueError, match="tail"):
        ReplayCriticConfig(tail=-1.0)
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


def _replay(x1, x2, d_star, theta, plant=(), floor=None, shift=None, fall=1.0) -> np.ndarray:
    """V_c of the constant-schedule rows ``theta`` replayed on ``d_star`` (20 ms periods,
    learner every 2nd period), with ``plant`` terms."""
    family = ScheduleFamily(RsTsmcConfig().actor, KappaBounds())
    model = ReplayModel(
        RecordedWindow(float(x1[0]), float(x2[0]), d_star, DT, 2),
        CandidatePolicies(family.outputs(theta), len(theta), 0.2, 0.0, floor, shift),
        ClosedLoop(TsmcGains(), (1.0, 1.0), 1.0, fall),
        tuple(plant),
    )
    return ReplayRun(model).run()


def test_replay_with_the_gravity_model_predicts_another_policy():
    # Data recorded with high gains on a plant with 6 1/s^2 more gravity than nominal; the
    # replay of the lowest gains misses the lean they cause unless gamma is modelled.
    gamma, e = 6.0, _exogenous(500)
    x1, x2, u, _ = _closed_loop(0.8, gamma, e)
    _, _, _, truth = _closed_loop(-0.8, gamma, e[:-1])
    d_star = np.diff(x2) / DT - u[:-1]
    theta = np.array([[-0.8, -0.8, 0.6, 1.6]] * 2)
    grav = GravityMismatch(np.array([0.0, gamma]), np.sin(x1[:-1]))
    exogenous, modelled = _replay(x1, x2, d_star, theta, [grav])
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


def test_gravity_fit_counts_leans_on_both_sides_if_asked():
    e = _exogenous(500)
    t = DT * np.arange(500)
    lean = np.where(t < 5.0, -0.3, 0.3) + 0.05 * np.sin(2.0 * t)
    args = (6.0 * np.sin(lean) + e, lean, DT, 2.0, 0.1, (0.3, 0.7), 1e-3, 15.0)
    one_sided = fit_gravity(*args)  # half the window on each side: weighed in by 1/2
    both = fit_gravity(*args, both_sides=True)
    assert both == pytest.approx(6.0, rel=0.15)
    assert one_sided == pytest.approx(both / 2.0, rel=0.05)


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
    # the default threshold with margin on both sides: case 1's disturbance (with the sweep's
    # pavement noise, 0.01, and 5 times that) never reads as a push, each case-2 pulse does
    # within 0.5 s of its start
    thr = PushTestConfig().threshold
    for noise in (0.0, 0.01, 0.05):
        assert _push_readings(1, noise)[1].max() < 0.7 * thr
    t, vals = _push_readings(2)
    for start, _, _ in CASE2_PULSES:
        assert vals[(t > start) & (t < start + 0.5)].max() > 1.2 * thr
        assert vals[(t > start - 4.0) & (t < start)].max() < thr  # and none before it


def test_the_replay_moves_the_floor_where_it_was_moved():
    # the same data replayed with the floor's points moved out by 0.15 rad over its first half
    # costs a low-gain candidate otherwise than unmoved, and moving it by 0 changes nothing
    e = _exogenous(400) + np.where(np.arange(400) < 200, 8.0, 0.0)  # leans past 0.35 rad
    x1, x2, u, _ = _closed_loop(-0.8, 0.0, e)
    d_star = np.diff(x2) / DT - u[:-1]
    theta = np.array([[-0.8, -0.8, 0.6, 1.6]])
    floor = ((0.35, 0.55, 0.75), (-0.8, 0.0, 0.8))
    costs = []
    for shift in (None, np.zeros(len(d_star)), np.where(np.arange(len(d_star)) < 200, 0.15, 0.0)):
        costs.append(float(_replay(x1, x2, d_star, theta, (), floor, shift, 1.2)[0]))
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
    c = _replay(x1, x2, d_star, theta, [InputGain(np.tile(betas, 2), u[:-1])])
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
    plant = [
        InputGain(np.full(2, beta), u[:-1]),
        GravityMismatch(np.full(2, gamma), np.sin(x1[:-1])),
    ]
    hold = HoldDrift(p.M * p.g / (p.J - p.I2) * DT / 2.0, np.cos(x1[:-1]) * x2[:-1])
    real = [
        run_episode(EpisodeConfig(case=1, controller="tsmc", const_kappa=(k, k))).V_c for k in ks
    ]
    with_hold = _replay(x1, x2, d_star, theta, [*plant, hold])
    without = _replay(x1, x2, d_star, theta, plant)
    assert with_hold == pytest.approx(real, rel=0.02)
    assert without[1] < 0.95 * real[1]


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


def test_iterations_fall_on_the_refit_grid():
    # the first policy iteration once warmup s of data are in, the next ones at multiples of
    # refit_period, whatever the warm-up: warmup 2.5 s gives 2.52, 4, 6, 8 s (not 4.52, 6.52)
    samples = _telemetry(1, 10.0)
    cfg = LearnerConfig(rs_tsmc=RsTsmcConfig(warmup=2.5))
    lrn = make_learner("rs-tsmc", cfg)
    changed = []
    last = 0.0
    for k, smp in enumerate(samples):
        lrn.observe(smp)
        if k % 2 == 0:
            it = lrn.tick(smp.t).telemetry["iteration"]
            if it != last:
                changed.append(round(smp.t, 2))
                last = it
    # each iteration is done eval_chunks (4) ticks of 0.04 s after its grid instant
    assert changed == pytest.approx([2.68, 4.16, 6.16, 8.16])


def test_sample_window_keeps_and_reads_the_rows():
    """SampleWindow against a list of every row: what it keeps (``keep`` s, at most MAX_ROWS)
    and what recent, last and since read, through compactions and growth of its array; a read
    is a copy that later samples do not change."""
    from rwbr_learner.rs_tsmc.learner import SampleWindow

    class Small(SampleWindow):
        MAX_ROWS = 64

    rng = np.random.default_rng(4)
    win, small = SampleWindow(1.0, capacity=4), Small(1e9, capacity=4)
    rows: list[tuple[float, ...]] = []
    t = 0.0
    first = None
    for i in range(600):
        t += float(rng.choice([0.02, 0.01, 0.05]))
        x1, x2, s, u, w, phi_d, tau = rng.normal(size=7).tolist()
        smp = ControlSample(t, x1, x2, s, 0.0, 0.0, u, 0.0, u, theta_dot=w, phi_d=phi_d, tau=tau)
        win.add(smp)
        small.add(smp)
        rows.append((smp.t, smp.x1, smp.x2, smp.s, smp.u, smp.theta_dot, smp.phi_d, smp.tau))
        kept = np.array([r for r in rows if r[0] >= t - 1.0])
        assert len(win) == len(kept) and win.newest() == rows[-1]
        assert win.span() == kept[-1, 0] - kept[0, 0]
        assert np.array_equal(win.last(0.3), kept[kept[:, 0] >= t - 0.3])
        assert np.array_equal(win.since(t - 0.5), kept[kept[:, 0] >= t - 0.5])
        before = kept[kept[:, 0] <= t - 0.2]  # recent: and the newest sample at or before
        start = len(before) - 1 if len(before) else 0
        assert np.array_equal(win.recent(0.2), kept[start:])
        assert len(small) <= Small.MAX_ROWS and small.newest() == rows[-1]
        if i == 10:
            first = win.recent(10.0)
    assert first is not None and np.array_equal(first, np.array(rows[:11]))
    assert SampleWindow(1.0).newest() is None and len(SampleWindow(1.0).recent(1.0)) == 0
