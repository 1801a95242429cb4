"""The replay critic of RS-TSMC: V_c of every candidate policy from recorded data, under plant
hypotheses, combined into one relative regret per candidate.

Rules (each a group of :class:`ReplayCriticConfig`):

* **d* reconstruction and tail.** d*_k = (x2_{k+1} - x2_k)/dt - u_k (eq. 4 solved for d*) over the
  learner's window; the replay (:mod:`rwbr_learner.rs_tsmc.replay`) continues ``tail`` s past the
  data with d* held at its mean over the last ``tail_mean`` s, so that a policy cannot look cheap
  by leaving the robot tilted at the window's end.
* **Hold model** (``hold_model``): the gravity drift within a held control period
  (:class:`~rwbr_learner.rs_tsmc.replay.HoldDrift`) with the nominal coefficient
  M_N g / (J_N - I2_N) dt / 2; a departure from eq. 4, which holds in continuous time only.
* **Gravity fit** (``gravity_fit``): gamma of d* = gamma sin(x1) + ..., the stiffness a lean
  needed (:func:`fit_gravity`), fitted where the window leant, kept as the largest value seen
  (a plant parameter does not change) and replayed as
  :class:`~rwbr_learner.rs_tsmc.replay.GravityMismatch`.
* **Input-gain hypotheses** (``gain_hypotheses``): b - 1 in {0, -spread, +spread} (eq. 4's input
  gain, not identifiable in closed loop), regrets combined by mean (or the worst).
* **The motor** (``motor``): with a real wheel motor (rwbr_sim.actuator), each candidate's
  wheel speed and torque are replayed through the motor's envelope
  (:class:`~rwbr_learner.rs_tsmc.replay.MotorEnvelope`), and a candidate the motor cannot follow
  (its wheel near the no-load speed, its torque cut often) is refused. While the fit reads
  less than ``motor.heavy_fade``, every candidate is also replayed under a heavier plant,
  gamma + ``motor.heavy_gravity`` (1 - gamma / heavy_fade): the fit reads gravity only once
  the robot has leant, and with a real motor a lean under low gains on a heavy plant costs
  the torque margin before the fit can see it (``test_critic_heavy_gravity_*``).
* **Stabilising gravity** (``stabilising_gravity``): while the fit reads less than ``fade``, a
  further hypothesis gamma - spread (1 - gamma / fade), weighed in by the window's share of
  samples beyond ``lean_x1`` (ramped over ``lean_share``); regrets combined by mean.

A candidate's score for this window is its relative regret (replayed V_c over the best
candidate's V_c under the same hypothesis), combined over the hypotheses. Tests:
``tests/core/test_learner_parts.py::test_critic_*``, ``tests/core/test_learner.py`` (the replay on
closed-loop data, ``test_gravity_fit_*``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from rwbr_common.model import RwbrParams
from rwbr_learner.checks import non_negative, positive
from rwbr_learner.rs_tsmc.replay import (
    BuildMemo,
    CandidatePolicies,
    ClosedLoop,
    GravityMismatch,
    HoldDrift,
    InputGain,
    MotorEnvelope,
    RecordedWindow,
    ReplayModel,
    ReplayRun,
    ReplayTerm,
    Steps,
)
from rwbr_sim.actuator import ActuatorLimits


@dataclass(frozen=True)
class GravityFitConfig:
    """The gravity-mismatch fit."""

    average: float = 2.5  # s: moving average the fit runs on (0: off)
    lean_fraction: tuple[float, float] = (0.3, 0.7)  # share of the window leaning over which
    # the fit is weighed in from 0 to 1
    both_sides: bool = True  # that share counts leans on both sides (false: the larger side)
    shrink: float = 1e-3  # rad^2 per sample: ridge that pulls the fit towards 0
    gamma_max: float = 15.0  # 1/s^2: the largest mismatch the fit may return

    def __post_init__(self) -> None:
        non_negative("average", self.average)
        non_negative("shrink", self.shrink)
        positive("gamma_max", self.gamma_max)
        f0, f1 = self.lean_fraction
        if not (0.0 <= f0 < f1 <= 1.0):
            raise ValueError(f"lean_fraction must be 0 <= lo < hi <= 1, got {self.lean_fraction!r}")


@dataclass(frozen=True)
class GainHypothesesConfig:
    """The input-gain hypotheses."""

    spread: float = 0.15  # b - 1 in {0, -spread, +spread} (0: off)
    worst: bool = False  # combine their regrets by the worst (false: by the mean)

    def __post_init__(self) -> None:
        non_negative("spread", self.spread)


@dataclass(frozen=True)
class StabilisingGravityConfig:
    """The stabilising-gravity hypothesis."""

    spread: float = 8.0  # 1/s^2: how much weaker than nominal gravity it assumes (0: off)
    fade: float = 2.0  # 1/s^2: fitted gravity at which it is gone
    lean_share: tuple[float, float] = (0.1, 0.2)  # share of the window beyond lean_x1 over
    # which it is weighed in from 0 to 1 ((0, 0): always)

    def __post_init__(self) -> None:
        non_negative("spread", self.spread)
        positive("fade", self.fade)
        s0, s1 = self.lean_share
        if not (0.0 <= s0 <= s1 <= 1.0 and (s1 > s0 or s1 == 0.0)):
            raise ValueError(
                f"lean_share must be 0 <= lo < hi <= 1 (or 0, 0: always), got {self.lean_share!r}"
            )


@dataclass(frozen=True)
class MotorReplayConfig:
    """The wheel motor in the replay."""

    on: bool = True  # replay the motor's envelope (with a real motor; the ideal one has none)
    speed_share: float = 0.8  # a candidate whose wheel reaches this share of w0 is refused
    cut_share: float = 0.02  # ... or whose torque the envelope cuts on more than this share
    #: 1/s^2: the heavier-plant hypothesis gamma + heavy_gravity (1 - gamma / heavy_fade),
    #: replayed with a real motor while the fit reads less than heavy_fade (0: off)
    heavy_gravity: float = 3.0
    heavy_fade: float = 2.0  # 1/s^2

    def __post_init__(self) -> None:
        if not (math.isfinite(self.speed_share) and 0.0 < self.speed_share <= 1.0):
            raise ValueError(f"speed_share must be in (0, 1], got {self.speed_share!r}")
        if not (math.isfinite(self.cut_share) and 0.0 <= self.cut_share <= 1.0):
            raise ValueError(f"cut_share must be in [0, 1], got {self.cut_share!r}")
        non_negative("heavy_gravity", self.heavy_gravity)
        positive("heavy_fade", self.heavy_fade)


@dataclass(frozen=True)
class ReplayCriticConfig:
    """Settings of the replay critic, one group per rule."""

    tail: float = 2.0  # s: the replay goes on past the data with d* held at its recent mean
    tail_mean: float = 0.2  # s: that mean is over the last this much of the data
    hold_model: bool = True  # replay the gravity drift within a held-torque period
    gravity_fit: GravityFitConfig = field(default_factory=GravityFitConfig)
    gain_hypotheses: GainHypothesesConfig = field(default_factory=GainHypothesesConfig)
    stabilising_gravity: StabilisingGravityConfig = field(default_factory=StabilisingGravityConfig)
    motor: MotorReplayConfig = field(default_factory=MotorReplayConfig)

    def __post_init__(self) -> None:
        non_negative("tail", self.tail)
        positive("tail_mean", self.tail_mean)


def fit_gravity(
    d_star: np.ndarray,
    x1: np.ndarray,
    dt: float,
    average: float,
    lean_x1: float,
    lean_fraction: tuple[float, float],
    shrink: float,
    gamma_max: float,
    both_sides: bool = False,
) -> float:
    """The gravity mismatch gamma of d* = gamma sin(x1) + ... that a lean of the robot shows.

    Eq. 4's d* holds (M - M_N) g sin(x1) / (J - I2), which a policy changes through x1. On
    moving averages over ``average`` seconds (that drown the fast part of the disturbance)
    gamma is fitted by ridge regression of d* on sin(x1) (``shrink`` rad^2 per sample pulls it
    to 0 when the robot hardly leant). In closed loop the averaged d* is minus the averaged
    input, so the fit measures the static stiffness the controller needed at the lean: the
    largest destabilising gravity the data cannot rule out, which is how the replay uses it.
    It counts only in proportion to how much the robot leant: 0 below the share
    ``lean_fraction[0]`` of samples beyond ``lean_x1``, fully above ``lean_fraction[1]``; the
    larger one-sided share, or with ``both_sides`` the leans on both sides (a low-gain policy
    on a plant with more gravity than nominal can lean one way, then the other). Clipped to
    [0, gamma_max] (a stabilising mismatch is not relied on).
    """
    n = max(1, round(average / dt))
    if both_sides:
        lean = float(np.mean(np.abs(x1) > lean_x1))
    else:
        lean = max(float(np.mean(x1 > lean_x1)), float(np.mean(x1 < -lean_x1)))
    f0, f1 = lean_fraction
    weight = min(1.0, max(0.0, (lean - f0) / (f1 - f0)))
    if len(d_star) <= n or weight == 0.0:
        return 0.0
    cd = np.concatenate(([0.0], np.cumsum(d_star)))
    cs = np.concatenate(([0.0], np.cumsum(np.sin(x1))))
    ld = (cd[n:] - cd[:-n]) / n
    ls = (cs[n:] - cs[:-n]) / n
    g = float(np.dot(ld, ls) / (np.dot(ls, ls) + shrink * len(ls)))
    return min(gamma_max, max(0.0, weight * g))


def with_tail(per_step: np.ndarray, n_tail: int, m: int) -> np.ndarray:
    """A recorded per-step sequence continued for ``n_tail`` steps at the mean of its last
    ``m`` values (the replay's tail)."""
    return np.concatenate((per_step, np.full(n_tail, float(np.mean(per_step[-m:])))))


def final_median(dts: np.ndarray, more: int) -> float | None:
    """The median of ``dts`` and ``more`` values not yet known, if it does not depend on them:
    the entries of the sorted ``dts`` that the final median can fall on are all equal to the
    bit (with the control period's float noise, the usual case); None otherwise."""
    n = len(dts) + more
    if more < 0 or len(dts) == 0:
        return None
    lo, hi = (n - 1) // 2, n // 2  # np.median's middle ranks of the final values
    if hi >= len(dts):
        return None
    srt = np.sort(dts)
    cand = srt[max(0, lo - more) : hi + 1]
    first = cand[:1].view(np.int64)
    return float(cand[0]) if bool(np.all(cand.view(np.int64) == first)) else None


def relative_regret(costs: np.ndarray) -> np.ndarray:
    """Replayed cost of every candidate over the best one of the same replay (1 = the best;
    infinity for one that fell), so that windows of different disturbance weigh alike."""
    finite = costs[np.isfinite(costs)]
    best = float(np.min(finite)) if finite.size else math.inf
    if not (math.isfinite(best) and best > 0.0):
        return np.where(np.isfinite(costs), 1.0, np.inf)
    return np.where(np.isfinite(costs), costs / best, np.inf)


@dataclass(frozen=True)
class Window:
    """The learner's recorded window: samples per control period."""

    t: np.ndarray
    x1: np.ndarray
    x2: np.ndarray
    u: np.ndarray  # the applied u (held over each period)
    w: np.ndarray | None = None  # the wheel speed (None: not measured, the ideal motor)
    phi_d: np.ndarray | None = None  # the wheel-speed loop's reference roll
    tau: np.ndarray | None = None  # the applied torque


@dataclass(frozen=True)
class Evaluation:
    """A finished evaluation: per candidate, the combined relative regret and the V_c
    replayed under the first hypothesis (the fitted gravity, nominal input gain)."""

    regret: np.ndarray
    costs: np.ndarray


#: the share of a full chunk's replay that an evaluation's first chunk does (its tick also builds
#: the models, about half a chunk's time here)
FIRST_CHUNK = 0.5


class CriticJob:
    """One evaluation in progress, advanced in chunks over learner ticks: one replay per plant
    hypothesis, each of every distinct candidate."""

    def __init__(
        self,
        runs: list[ReplayRun],
        hypotheses: np.ndarray,
        n_betas: int,
        worst: bool,
        index: np.ndarray | None = None,
        chunks: int = 1,
    ) -> None:
        self.runs = runs  # per hypothesis (row of ``hypotheses``)
        self.hypotheses = hypotheses  # rows (beta, gamma)
        self.n_betas = n_betas
        self.worst = worst
        self.index = index  # per candidate, its replayed column (None: one column each)
        steps = runs[0].steps if runs else 0
        per_chunk = max(1, math.ceil(steps / chunks))
        #: chunks to go: the evaluation is done after the same chunk, however far a run was
        #: replayed before it started (:meth:`ReplayRun.rebase`), so the policy it selects
        #: comes at the same tick
        self.chunks_left = max(1, math.ceil(steps / per_chunk))
        n = self.chunks_left
        #: each chunk's weight in the work: the first one's tick also builds the evaluation
        self.weights = [1.0] * n
        if n > 1:
            self.weights[0] = FIRST_CHUNK

    @property
    def steps(self) -> int:
        """Control periods in each replay."""
        return self.runs[0].steps if self.runs else 0

    @property
    def done(self) -> bool:
        return self.chunks_left == 0

    def advance_chunk(self) -> None:
        """Replay the next chunk: of what is left of each replay, this chunk's weight over the
        weights of the chunks left (all of it in the last one)."""
        if self.chunks_left == 0:
            return
        w = self.weights[len(self.weights) - self.chunks_left :]
        for run in self.runs:
            run.advance(math.ceil((run.steps - run.k) * w[0] / sum(w)))
        self.chunks_left -= 1

    def result(self) -> Evaluation:
        """The combined regrets (call when :attr:`done`): relative regret per hypothesis, then
        the input-gain hypotheses by mean (the worst with ``gain_hypotheses.worst``), then the
        gravity hypotheses by mean."""
        costs = np.concatenate([run.costs() for run in self.runs]).reshape(len(self.hypotheses), -1)
        if self.index is not None:
            costs = costs[:, self.index]
        regret = np.array([relative_regret(c) for c in costs])
        by_g = regret.reshape(-1, self.n_betas, regret.shape[1])
        per_g = np.max(by_g, axis=1) if self.worst else np.mean(by_g, axis=1)
        return Evaluation(np.mean(per_g, axis=0), costs[0])


@dataclass(frozen=True)
class Candidates:
    """What an evaluation replays on a window besides its data: the candidate policies (rows
    of ``theta``), ``outputs(theta_rows)`` the replayed policy (the actor's
    :meth:`~rwbr_learner.rs_tsmc.actor.ScheduleFamily.outputs`), ``distinct(theta_rows)`` the
    rows that differ and where each row maps (the actor's
    :meth:`~rwbr_learner.rs_tsmc.actor.ScheduleFamily.distinct`: each distinct policy is
    replayed once), the envelope's weight and its value at the window's start, the learner's
    period ``every_dt``, the shield's floor, ``floor_shift(t, n_tail)`` its moved floor per step
    (:meth:`~rwbr_learner.rs_tsmc.shield.SafetyShield.floor_shift`) and ``headroom`` its
    headroom floor (:meth:`~rwbr_learner.rs_tsmc.shield.SafetyShield.headroom`)."""

    theta: np.ndarray
    outputs: Callable[[np.ndarray], Callable[[np.ndarray], np.ndarray]]
    distinct: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
    env_alpha: float
    env_0: float
    every_dt: float
    floor: tuple[tuple[float, ...], tuple[float, ...]] | None = None
    floor_shift: Callable[[np.ndarray, int], np.ndarray | None] | None = None
    headroom: tuple[tuple[float, float], float, float] | None = None


@dataclass(frozen=True)
class WindowModels:
    """The replay models of one window: one per plant hypothesis (row of ``hypotheses``)."""

    models: list[ReplayModel]
    hypotheses: np.ndarray
    index: np.ndarray  # per candidate, its distinct column


def hypothesis_key(model: ReplayModel) -> tuple[float, ...]:
    """The plant hypothesis a model replays (its input-gain and gravity-mismatch values)."""
    key: list[float] = []
    for term in model.plant:
        if isinstance(term, InputGain):
            key.append(float(term.beta[0]) if len(term.beta) else 0.0)
        elif isinstance(term, GravityMismatch):
            key.append(float(term.gamma[0]) if len(term.gamma) else 0.0)
    return tuple(key)


class ReplayCritic:
    """Evaluates candidate policies on a recorded window (module docstring)."""

    def __init__(
        self,
        cfg: ReplayCriticConfig,
        loop: ClosedLoop,
        nominal: RwbrParams,
        lean_x1: float,
        motor: ActuatorLimits | None = None,
    ) -> None:
        self.cfg = cfg
        self.loop = loop
        self.lean_x1 = lean_x1
        self.nominal = nominal
        #: the wheel motor the replay models (None: the ideal motor, or ``motor.on`` false)
        self.motor = motor if motor is not None and not motor.off and cfg.motor.on else None
        #: M_N g / (J_N - I2_N) (1/s^2): the gravity eq. 4 cancels at each sample, which drifts
        #: within the period while the torque is held (:class:`HoldDrift`)
        self.hold_gain = nominal.M * nominal.g / (nominal.J - nominal.I2) if cfg.hold_model else 0.0
        self.reset()

    def reset(self) -> None:
        """Forget the fitted gravity."""
        self.gamma = 0.0

    def betas(self) -> tuple[float, ...]:
        """The input-gain hypotheses beta = b - 1."""
        spread = self.cfg.gain_hypotheses.spread
        return (0.0, -spread, spread) if spread > 0.0 else (0.0,)

    def hypotheses(self, lean_share: float, gamma: float | None = None) -> np.ndarray:
        """The models (beta, gamma) every candidate is replayed under (rows): the input-gain
        hypotheses under the fitted gravity (``gamma``, None: :attr:`gamma`) and, while that
        is below ``fade``, under the stabilising one too, weighed in by ``lean_share`` (the
        window's share of samples beyond ``lean_x1``), and with a real motor, while it is below
        ``motor.heavy_fade``, under a heavier plant."""
        if gamma is None:
            gamma = self.gamma
        betas = self.betas()
        gammas = [gamma]
        st = self.cfg.stabilising_gravity
        # fading out as the fit reads destabilising gravity (no switch: a switch is a cliff)
        fade = st.spread * (1.0 - gamma / st.fade)
        s0, s1 = st.lean_share
        if s1 > 0.0:
            fade *= min(1.0, max(0.0, (lean_share - s0) / (s1 - s0)))
        if fade > 0.0:
            gammas.append(gamma - fade)
        mc = self.cfg.motor
        if self.motor is not None and mc.heavy_gravity > 0.0:  # a real motor in the replay
            heavy = mc.heavy_gravity * (1.0 - gamma / mc.heavy_fade)
            if heavy > 0.0:
                gammas.append(gamma + heavy)
        return np.array([(b, g) for g in gammas for b in betas], dtype=float)

    def _motor_rec(self, window: Window, n_tail: int, m: int) -> dict[str, Steps] | None:
        """The recorded columns the motor's replay term reads, per step, the tail included
        (None: no motor modelled, or a window that did not record the wheel)."""
        if self.motor is None or window.w is None or window.phi_d is None or window.tau is None:
            return None
        cols = {"x1": window.x1, "x2": window.x2, "u": window.u, "w": window.w}
        cols |= {"phi_d": window.phi_d, "tau": window.tau}
        if not all(np.all(np.isfinite(v)) for v in cols.values()):
            return None
        return {
            k: with_tail(np.asarray(v[:-1], float), n_tail, m).tolist() for k, v in cols.items()
        }

    def _fitted(self, d_star: np.ndarray, x1: np.ndarray, dt: float) -> float:
        """The gravity a window's d* and x1 show (0 with the fit off)."""
        c = self.cfg.gravity_fit
        if c.average <= 0.0:
            return 0.0
        return fit_gravity(
            d_star,
            x1,
            dt,
            c.average,
            self.lean_x1,
            c.lean_fraction,
            c.shrink,
            c.gamma_max,
            c.both_sides,
        )

    def fit(self, d_star: np.ndarray, x1: np.ndarray, dt: float) -> float:
        """Update the fitted gravity from a window's d* and x1 (kept as the largest seen)."""
        if self.cfg.gravity_fit.average > 0.0:
            g = self._fitted(d_star, x1, dt)
            self.gamma = max(self.gamma, g)  # a plant parameter: once seen, kept
        return self.gamma

    def models(
        self,
        window: Window,
        cand: Candidates,
        final: bool = True,
        t_end: float | None = None,
    ) -> WindowModels | None:
        """The replay models of the candidates on ``window``, one per hypothesis; None if the
        window has a gap (the replay would be wrong). ``final``: the evaluation's models (the
        gravity fit is kept, the tail appended); false: a look-ahead's on the data so far (the
        fit only read, no tail), whose runs the evaluation may go on with
        (:meth:`~rwbr_learner.rs_tsmc.replay.ReplayRun.rebase`); its control period is the
        median the final window will have if its newest sample is at ``t_end``
        (:func:`final_median`), and None while the data so far do not decide it (samples
        stamped with jitter, in real time: then no look-ahead run could be continued)."""
        t, x1, x2, u = window.t, window.x1, window.x2, window.u
        dts = np.diff(t)
        if len(dts) == 0:
            return None
        dt_c = float(np.median(dts))
        if not final and t_end is not None and dt_c > 0.0:
            known = final_median(dts, round((t_end - float(t[-1])) / dt_c))
            if known is None:
                return None  # the final window's period is not known yet: no run would last
            dt_c = known
        if not (dt_c > 0.0) or np.any(dts > 3.0 * dt_c):
            return None
        every = max(1, round(cand.every_dt / dt_c))
        d_star = np.diff(x2) / dts - u[:-1]  # eq. 4 solved for d* (u held over each period)
        n_tail = round(self.cfg.tail / dt_c) if final else 0
        m = max(1, round(self.cfg.tail_mean / dt_c))
        d_tail = with_tail(d_star, n_tail, m)
        if final:
            self.fit(d_star, x1[:-1], dt_c)
            gamma = self.gamma
        else:
            gamma = max(self.gamma, self._fitted(d_star, x1[:-1], dt_c))
        hyps = self.hypotheses(float(np.mean(np.abs(x1) > self.lean_x1)), gamma)
        unique, index = cand.distinct(cand.theta)
        n_c = len(unique)
        shared: list[ReplayTerm] = []
        recs: tuple[list[float], list[float]] | None = None
        if hyps.any():  # all zero: d* as recorded
            recs = (
                with_tail(u[:-1], n_tail, m).tolist(),
                with_tail(np.sin(x1[:-1]), n_tail, m).tolist(),
            )
        if self.hold_gain != 0.0:
            rec = with_tail(np.cos(x1[:-1]) * x2[:-1], n_tail, m).tolist()
            shared.append(HoldDrift(self.hold_gain * dt_c / 2.0, rec))
        floor, floor_shift = cand.floor, cand.floor_shift
        shift = floor_shift(t[:-1], n_tail) if (floor is not None and floor_shift) else None
        motor_rec = self._motor_rec(window, n_tail, m)
        mc = self.cfg.motor
        recorded = RecordedWindow(float(x1[0]), float(x2[0]), d_tail, dt_c, every)
        policies = CandidatePolicies(
            cand.outputs(unique), n_c, cand.env_alpha, cand.env_0, floor, shift, cand.headroom
        )
        models = []
        for beta, g in hyps:
            terms: list[ReplayTerm] = []
            if recs is not None:
                terms.append(InputGain(np.full(n_c, beta), recs[0]))
                terms.append(GravityMismatch(np.full(n_c, g), recs[1]))
            terms += shared
            motor = None
            if self.motor is not None and motor_rec is not None:
                motor = MotorEnvelope(
                    self.motor, self.nominal, n_c, dt_c, motor_rec, mc.speed_share, mc.cut_share
                )
            models.append(ReplayModel(recorded, policies, self.loop, tuple(terms), motor))
        return WindowModels(models, hyps, index)

    @staticmethod
    def runs_for(
        built: WindowModels,
        pool: dict[tuple[float, ...], ReplayRun] | None = None,
        fresh: bool = True,
    ) -> list[ReplayRun]:
        """A run per model of ``built``: the run of ``pool`` of the same hypothesis if it goes
        on with it (:meth:`~rwbr_learner.rs_tsmc.replay.ReplayRun.rebase`), else a new one,
        which takes that run's place in ``pool`` (with ``fresh`` false: none, the model is
        left out)."""
        pool = {} if pool is None else pool
        memo = BuildMemo()
        runs = []
        for model in built.models:
            key = hypothesis_key(model)
            run = pool.get(key)
            if run is None or not run.rebase(model, memo):
                if not fresh:
                    continue
                run = pool[key] = ReplayRun(model, memo=memo)
            runs.append(run)
        return runs

    def evaluate(
        self,
        window: Window,
        cand: Candidates,
        chunks: int = 1,
        ahead: Sequence[ReplayRun] = (),
    ) -> CriticJob | None:
        """Start the evaluation of the candidates on ``window``, to be advanced in ``chunks``
        pieces; None if the window has a gap. A hypothesis's replay goes on from a run of
        ``ahead`` (a look-ahead's) whose model agrees with the final one on the steps it
        replayed, else starts from the window's start: the results are the same either way,
        to the bit."""
        built = self.models(window, cand)
        if built is None:
            return None
        runs = self.runs_for(built, {hypothesis_key(run.model): run for run in ahead})
        worst = self.cfg.gain_hypotheses.worst
        return CriticJob(runs, built.hypotheses, len(self.betas()), worst, built.index, chunks)
