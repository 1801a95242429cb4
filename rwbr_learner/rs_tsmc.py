"""RS-TSMC learner (default ``adp`` update): constrained data-driven policy iteration.

Why not eqs. 23-24 as printed: see docs/learner.md. In short, integrated at the learner's rate the
printed gradient laws move the weights by ~1e-4 in 50 s; solved by least squares they converge to
the clipped unconstrained optimum of a disturbance-free HJB, which falls in case 2. Our learner
keeps the paper's structure -- an actor whose output is a gain correction kappa in K (eq. 9), a
critic that evaluates the current policy from sampled data only (eq. 19's role), and policy
iteration -- but changes what the critic and the actor are:

* Critic: V_c of eq. 11 of any candidate policy, evaluated on the last ``window`` seconds of
  recorded data by replaying the lumped disturbance d* of eq. 4 reconstructed from the samples
  (``rwbr_learner.disturbance_replay``). All candidates see the same recorded d*, so their
  comparison is free of disturbance noise, and no exploration is needed. The part of d* that
  follows the robot's lean, a gravity mismatch gamma sin(x1), is not exogenous: where a one-sided
  lean shows it, gamma is fitted (:func:`fit_gravity`, an upper bound the data cannot rule out),
  kept, and replayed as a model (d* + gamma (sin x1 - sin x1_rec)), so a low-gain policy that
  would lean on a plant with more gravity than nominal is seen to lean. The gravity that drifts
  within a held-torque period (eq. 4 holds in continuous time only) is replayed as a model too
  (``hold_model``), and every candidate is scored over input-gain and gravity hypotheses
  (:meth:`RsTsmcLearner._hypotheses`). For reporting, the paper's
  critic W_c^T phi(X) (eq. 20) is also fitted to the same data by the integral Bellman equation.
* Actor: kappa = [k, k] with k = lo + (hi - lo) clip((e - e0) / (e1 - e0), 0, 1), a monotone
  schedule on the envelope e of |s|: the state-dependent correction that the reproduction notes
  found to pay. The gains may rise as |s| grows (lo < hi) or, with ``falling``, fall (lo > hi):
  the best fixed schedule on the paper plant's case 1 holds the highest gains near the sliding
  surface and the lowest once |s| grows (docs/learner.md, round 4). theta = (lo, hi, e0, e1)
  ranges over a grid inside K, so every output is in K by construction.
* Improvement: every ``refit_period`` seconds each candidate is scored by its worst relative
  regret (replayed V_c over the best candidate's) over the last ``memory`` evaluations; the
  best becomes the policy if it beats the current one by ``switch_margin`` (hysteresis); while
  the robot leans beyond ``lean_x1``, or did in the last ``lean_calm`` seconds, no candidate may
  lower the current correction.
* Safety floor: kappa_i >= f(|x1|), rising from kappa_min to 0 over ``safety_x1`` and on to the
  top of K over ``rescue_x1`` (:meth:`RsTsmcLearner.floor_points`), and raised by the lean
  guard: the gains are never lowered while the robot is far from upright, a shrinking of K that
  keeps the finite-time reaching of Assumption 2 where the reproduction found K alone does not
  (case 2's pulses). After a push (a step of the mean d*, :func:`push_step`, beyond
  ``guard_push``) the lean guard is off, and the floor moved out by ``push_floor``, for
  ``guard_push_hold`` seconds: a pushed lean is not gravity's, and raising the gains through it
  cost the plants whose gravity helps (rounds 6 and 7, docs/learner.md).
"""

from __future__ import annotations

import math
import time
from collections import deque

import numpy as np

from rwbr_common.model import NOMINAL_PARAMS, RwbrParams
from rwbr_control.tsmc import KappaBounds, TsmcGains
from rwbr_learner.base import ControlSample, LearnerBase, LearnerOutput
from rwbr_learner.basis_functions import critic_basis
from rwbr_learner.config import LearnerConfig
from rwbr_learner.disturbance_replay import ReplayRun, schedule_kappa

#: Breakpoints (e0, e1) of the actor's schedule on the |s| envelope.
BREAKPOINTS: tuple[tuple[float, float], ...] = ((0.05, 0.3), (0.2, 0.8), (0.6, 1.6), (1.2, 2.5))
LEVELS: int = 5  # kappa levels per gain across K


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
    ``lean_fraction[0]`` of samples beyond ``lean_x1``, fully above ``lean_fraction[1]``;
    the larger one-sided share, or with ``both_sides`` (the learner's ``lean_both_sides``, on
    since round 5) the leans on both sides: a low-gain policy on a plant with more gravity than
    nominal can lean one way, then the other, which a one-sided share misses (docs/learner.md).
    Clipped to [0, gamma_max] (a stabilising mismatch is not relied on).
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


def push_step(t: np.ndarray, x2: np.ndarray, u: np.ndarray, span: float) -> float:
    """The step of the mean lumped disturbance d* (eq. 4) from the window of ``span`` seconds
    before the last one to the last one, from samples (t, x2, applied u) ending at the last
    sample: a push (case 2's pulses) steps d* by its size within a few samples, while gravity
    and case 1's disturbance move a mean over ``span`` slowly. 0 with less than two windows of
    data or with a gap in them (a stalled loop steps the reconstructed d* too). The mean over
    a window is exact under eq. 4 with u held over each period:
    (x2_end - x2_start) / T - (sum of u_k dt_k) / T."""
    if len(t) < 3 or t[-1] - t[0] < 2.0 * span:
        return 0.0
    dt = np.diff(t)
    if np.max(dt) > 3.0 * float(np.median(dt)):
        return 0.0  # a gap (a stalled loop, lost samples) is not a push; the replay refuses it too

    def mean_d(i0: int, i1: int) -> float:
        span_t = t[i1] - t[i0]
        if i1 - i0 < 1 or not span_t > 0.0:
            return 0.0
        return float((x2[i1] - x2[i0]) / span_t - np.dot(u[i0:i1], dt[i0:i1]) / span_t)

    n = len(t) - 1
    mid = int(np.searchsorted(t, t[-1] - span, side="right")) - 1
    first = int(np.searchsorted(t, t[-1] - 2.0 * span, side="right")) - 1
    return mean_d(mid, n) - mean_d(max(first, 0), mid)


def with_tail(per_step: np.ndarray, n_tail: int, m: int) -> np.ndarray:
    """A recorded per-step sequence continued for ``n_tail`` steps at the mean of its last
    ``m`` values (the replay's tail, see :meth:`RsTsmcLearner._iterate`)."""
    return np.concatenate((per_step, np.full(n_tail, float(np.mean(per_step[-m:])))))


def relative_regret(costs: np.ndarray) -> np.ndarray:
    """Replayed cost of every candidate over the best one of the same replay (1 = the best;
    infinity for one that fell), so that windows of different disturbance weigh alike."""
    finite = costs[np.isfinite(costs)]
    best = float(np.min(finite)) if finite.size else math.inf
    if not (math.isfinite(best) and best > 0.0):
        return np.where(np.isfinite(costs), 1.0, np.inf)
    return np.where(np.isfinite(costs), costs / best, np.inf)


def candidate_grid(bounds: KappaBounds, falling: bool = True) -> np.ndarray:
    """Actor parameters theta = (lo, hi, e0, e1), lo and hi on a grid inside K: schedules whose
    gains rise as |s| grows (lo < hi), constants (lo = hi) and, with ``falling``, schedules
    whose gains fall (lo > hi)."""
    kmin = max(bounds.k_min)
    kmax = min(bounds.k_max)
    levels = np.linspace(kmin, kmax, LEVELS)
    rows = [
        (lo, hi, e0, e1)
        for lo in levels
        for hi in levels
        if falling or hi >= lo
        for (e0, e1) in BREAKPOINTS
    ]
    return np.array(rows, dtype=float)


class RsTsmcLearner(LearnerBase):
    """The RS-TSMC learner core (update ``adp``): see the module docstring."""

    mode = "rs-tsmc"

    def __init__(
        self,
        cfg: LearnerConfig,
        *,
        gains: TsmcGains,
        bounds: KappaBounds,
        q_diag: tuple[float, float] = (1.0, 1.0),
        r: float = 1.0,
        dt: float = 0.04,
        nominal: RwbrParams = NOMINAL_PARAMS,
    ) -> None:
        self.grid = candidate_grid(bounds, cfg.falling)
        #: M_N g / (J_N - I2_N) (1/s^2): the gravity that eq. 4 cancels at each sample and that
        #: drifts within the period while the torque is held (see :meth:`_hold_term`)
        self.hold_gain = nominal.M * nominal.g / (nominal.J - nominal.I2) if cfg.hold_model else 0.0
        super().__init__(cfg, gains=gains, bounds=bounds, q_diag=q_diag, r=r, dt=dt)
        #: the safety floor's points per gain and for the replay (settings are fixed)
        self._floors = (self.floor_points(0), self.floor_points(1), self.floor_points())

    # --- Learner protocol -----------------------------------------------------------------

    def reset(self) -> None:
        super().reset()
        self.samples: deque[tuple[float, float, float, float, float]] = deque()
        self.env_hist: deque[tuple[float, float]] = deque()
        self.lean_ema = 0.0
        #: [start, end] of the periods after a push (guard_push), the last one the latest
        self.push_spans: deque[list[float]] = deque()
        self._tick_lean = 0.0  # max |x1| over the last lean_calm seconds at the last tick
        self._refit_data = np.zeros((0, 5))  # the window the pending iteration evaluates
        self.theta = np.array([0.0, 0.0, 0.6, 1.6])  # plain TSMC until the first iteration
        self.env = 0.0
        self.last_slot = -math.inf
        self._pending: str | None = None
        self.last_improve_ms = 0.0
        self._job: ReplayRun | None = None
        self._job_steps = 0
        self._job_data: tuple[np.ndarray, ...] = ()
        self.last_cost = math.nan
        self.regret_hist: deque[np.ndarray] = deque()
        self.gamma = 0.0
        self._n_hyp = 1
        self.improvement = 0.0
        self.w_c = np.zeros(7)

    def _take(self, sample: ControlSample) -> None:
        self.samples.append((sample.t, sample.x1, sample.x2, sample.s, sample.u))
        horizon = self.cfg.window + 1.0
        while self.samples and self.samples[0][0] < sample.t - horizon:
            self.samples.popleft()

    def tick(self, t: float) -> LearnerOutput:
        """Act with the current policy; the policy iteration this tick triggers runs in
        :meth:`improve` (called by a node right after publishing, or at the next tick at the
        latest), so the correction is out before the heavy work and the result is the same."""
        self.improve()
        t0 = time.perf_counter()
        if self.samples:
            _, x1, _, s, _ = self.samples[-1]
            a = min(1.0, self.dt / self.cfg.env_tau)
            self.env = (1.0 - a) * self.env + a * s * s
            self.lean_ema = (1.0 - self._lean_alpha()) * self.lean_ema + self._lean_alpha() * x1
            self.env_hist.append((self.samples[-1][0], self.env))
            while self.env_hist and self.env_hist[0][0] < t - self.cfg.window - 1.0:
                self.env_hist.popleft()
        else:
            x1 = 0.0
        self._tick_lean = self._recent_lean()
        k = float(schedule_kappa(np.array(math.sqrt(self.env)), *self.theta))
        pushed = self._pushed(t)
        if pushed:  # a push's lean: no lean guard, and the |x1| floor starts later
            floor = self._safety_floor(x1, 0.0, self.cfg.push_floor)
        else:
            floor = self._safety_floor(x1, self.lean_ema)
        kappa = self.bounds.clamp((max(k, floor[0]), max(k, floor[1])))
        data_span = (self.samples[-1][0] - self.samples[0][0]) if self.samples else 0.0
        # Policy iterations on the grid of multiples of refit_period (the first once warmup
        # seconds of data are in): how long the warm-up is does not shift every later iteration
        # against the disturbance (warmup 2.5 s gave iterations at 2.5, 4.5, ...: a cliff).
        slot = math.floor(t / self.cfg.refit_period + 1e-9)
        refit = slot > self.last_slot and data_span >= self.cfg.warmup and len(self.samples) > 10
        if refit:
            self.last_slot = slot
            # the data of this tick: improve() may run after more samples came in
            self._refit_data = self._window()
        self._pending = "refit" if refit else "advance"
        self.last_update_ms = (time.perf_counter() - t0) * 1e3 + self.last_improve_ms
        return LearnerOutput(kappa, self._telemetry(t))

    def improve(self) -> None:
        """The policy-iteration work the last tick triggered (a no-op if already done)."""
        pending, self._pending = self._pending, None
        if pending is None:
            return
        t0 = time.perf_counter()
        if pending == "refit":
            self._iterate()
        else:
            self._advance_job()
        self.last_improve_ms = (time.perf_counter() - t0) * 1e3

    def state_dict(self) -> dict[str, list[float]]:
        return {
            "theta": self.theta.tolist(),
            "w_c": self.w_c.tolist(),
            "iteration": [float(self.iteration)],
            "gravity": [float(self.gamma)],
        }

    def load_state_dict(self, state: dict[str, list[float]]) -> None:
        theta = np.asarray(state["theta"], dtype=float)
        if theta.shape != (4,) or not np.all(np.isfinite(theta)):
            raise ValueError(f"rs-tsmc weights need a finite theta of 4 values, got {theta}")
        if not (
            self.bounds.contains((theta[0], theta[0]))
            and self.bounds.contains((theta[1], theta[1]))
        ):
            raise ValueError(f"rs-tsmc theta {theta.tolist()} puts kappa outside K")
        self.theta = theta
        if "w_c" in state:
            self.w_c = np.asarray(state["w_c"], dtype=float)
        self.iteration = int(state.get("iteration", [0])[0])
        gamma = float(state.get("gravity", [0.0])[0])
        if not (math.isfinite(gamma) and 0.0 <= gamma <= self.cfg.gravity_max):
            raise ValueError(f"rs-tsmc gravity {gamma} must be in [0, {self.cfg.gravity_max}]")
        self.gamma = gamma

    # --- internals ------------------------------------------------------------------------

    def _recent(self, seconds: float) -> list[tuple[float, float, float, float, float]]:
        """The samples of the last ``seconds`` (and the one just before), newest first."""
        out = []
        if self.samples:
            t_end = self.samples[-1][0] - seconds
            for smp in reversed(self.samples):
                out.append(smp)
                if smp[0] <= t_end:
                    break
        return out

    def _recent_lean(self) -> float:
        """The largest |x1| over the last ``lean_calm`` seconds of samples (the last sample's
        with ``lean_calm`` 0): the no-lowering rule of :meth:`_select` reads it."""
        return max((abs(smp[1]) for smp in self._recent(self.cfg.lean_calm)), default=0.0)

    def _pushed(self, t: float) -> bool:
        """True while the lean guard is off after a push: a step of the mean d* larger than
        ``guard_push`` (:func:`push_step`; 4 by default, 0: never) within the last
        ``guard_push_hold`` seconds.

        The guard (round 2) is for a plant with more gravity than nominal that leans slowly
        under low gains; in case 2's pulses it raised the gains for the whole lean, which on
        the plants whose gravity is weaker than nominal (there the lowest gains are the best
        in the pulses too) cost 5-10 % per pulse (docs/learner.md, round 6). A push is told
        from gravity by how fast d* steps; near a fall the |x1| floor still raises the gains."""
        c = self.cfg
        if c.guard_push > 0.0 and self.samples:
            arr = np.array(self._recent(2.0 * c.guard_push_s + 1e-9)[::-1])
            if abs(push_step(arr[:, 0], arr[:, 2], arr[:, 4], c.guard_push_s)) > c.guard_push:
                if t < self._push_end():
                    self.push_spans[-1][1] = t + c.guard_push_hold
                else:
                    self.push_spans.append([t, t + c.guard_push_hold])
            while self.push_spans and self.push_spans[0][1] < t - c.window - 1.0:
                self.push_spans.popleft()
        return t < self._push_end()

    def _push_end(self) -> float:
        """When the latest period after a push ends (-inf: none)."""
        return self.push_spans[-1][1] if self.push_spans else -math.inf

    def _lean_alpha(self) -> float:
        """Weight of one learner tick in the running mean of x1 (0: the lean guard is off)."""
        tau = self.cfg.lean_guard_tau
        return min(1.0, self.dt / tau) if tau > 0.0 else 0.0

    def _safety_floor(
        self, x1: float, lean: float = 0.0, shift: float = 0.0
    ) -> tuple[float, float]:
        """kappa_i >= this, from |x1| (:meth:`floor_points`, its |x1| points moved out by
        ``shift``) and the lean guard."""
        floor = [float(np.interp(abs(x1) - shift, *self._floors[i])) for i in (0, 1)]
        if self._lean_alpha() > 0.0:  # lean guard: a one-sided mean of x1 raises the floor too
            g0, g1 = self.cfg.lean_guard
            held = min(abs(lean), abs(x1)) if lean * x1 > 0.0 else 0.0  # still leaning that way
            w = min(1.0, max(0.0, (held - g0) / (g1 - g0)))
            b, top = self.bounds, self.cfg.safety_kappa
            floor = [
                max(f, b.k_min[i] + (min(top, b.k_max[i]) - b.k_min[i]) * w)
                for i, f in enumerate(floor)
            ]
        return (floor[0], floor[1])

    def floor_points(self, i: int | None = None) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """The safety floor on kappa_i as points (|x1|, kappa) of a piecewise-linear function:
        kappa_min up to safety_x1[0], rising to ``safety_kappa`` at safety_x1[1] (gains are not
        lowered while the robot is far from upright), then to the top of K at safety_x1[1] +
        ``rescue_x1`` (near a fall the gains are raised: plain TSMC falls on some plants of the
        box that the highest gains keep up). ``i`` None: equal gains, the tighter bounds (the
        replay's)."""
        b = self.bounds
        k_min = max(b.k_min) if i is None else b.k_min[i]
        k_max = min(b.k_max) if i is None else b.k_max[i]
        lo_x, hi_x = self.cfg.safety_x1
        top = min(self.cfg.safety_kappa, k_max)
        if self.cfg.rescue_x1 <= 0.0:
            return ((lo_x, hi_x), (k_min, top))
        return ((lo_x, hi_x, hi_x + self.cfg.rescue_x1), (k_min, top, k_max))

    def _window(self) -> np.ndarray:
        data = np.array(self.samples)
        t_end = data[-1, 0]
        return data[data[:, 0] >= t_end - self.cfg.window]

    def _iterate(self) -> None:
        data = self._refit_data
        t, x1, x2, _, u = data.T
        dts = np.diff(t)
        dt_c = float(np.median(dts))
        if not (dt_c > 0.0) or np.any(dts > 3.0 * dt_c):  # a gap: the replay would be wrong
            return
        every = max(1, round(self.dt / dt_c))
        d_star = np.diff(x2) / dts - u[:-1]  # eq. 4 solved for d* (u held over each period)
        env0 = self._env_at(t[0])
        alpha = min(1.0, self.dt / self.cfg.env_tau)
        # Tail: d* held at its recent mean for ``tail`` seconds past the data, so that a policy
        # cannot look cheap by leaving the robot tilted at the window's end (truncation bias).
        n_tail = round(self.cfg.tail / dt_c)
        m = max(1, round(0.2 / dt_c))
        d_star = with_tail(d_star, n_tail, m)
        u_rec = with_tail(u[:-1], n_tail, m)
        s_rec = with_tail(np.sin(x1[:-1]), n_tail, m)
        cand = np.vstack((self.grid, self.theta[None, :]))
        # Gravity mismatch gamma (eq. 4's d* holds (M - M_N) g sin(x1) / (J - I2), which the
        # policy changes through x1): fitted where the data shows it, replayed as a model.
        if self.cfg.gravity_fit > 0.0:
            c = self.cfg
            g = fit_gravity(
                d_star[: len(u) - 1],
                x1[:-1],
                dt_c,
                c.gravity_fit,
                c.lean_x1,
                c.lean_fraction,
                c.gravity_shrink,
                c.gravity_max,
                c.lean_both_sides,
            )
            self.gamma = max(self.gamma, g)  # a plant parameter: once seen, kept
        hyps = self._hypotheses(float(np.mean(np.abs(x1) > self.cfg.lean_x1)))
        self._n_hyp = len(hyps)
        n_c = len(cand)
        cand = np.vstack([cand] * len(hyps))
        beta = np.repeat(hyps[:, 0], n_c)
        gamma = np.repeat(hyps[:, 1], n_c)
        model = (beta, gamma, u_rec, s_rec) if hyps.any() else None  # None: d* as recorded
        hold = self._hold_term(x1, x2, dt_c, n_tail, m)
        shift = self._floor_shift(t[:-1], n_tail)
        # The evaluation is spread over ``eval_chunks`` learner ticks (same data snapshot), so
        # that no single tick of the 25 Hz loop carries the whole replay.
        self._job = ReplayRun(
            x1[0],
            x2[0],
            d_star,
            dt_c,
            every,
            self.gains,
            cand,
            alpha,
            env0,
            self.q_diag,
            self.r,
            self.cfg.fall_angle,
            self._floors[2],
            model,
            hold,
            shift,
        )
        self._job_steps = math.ceil(len(d_star) / self.cfg.eval_chunks)
        self._job_data = (t, x1, x2, u)
        self._advance_job()

    def _floor_shift(self, t: np.ndarray, n_tail: int) -> np.ndarray | None:
        """Per replayed step, how far out the live floor's |x1| points were then
        (``push_floor`` within a push's period, :meth:`_pushed`), so that the replay applies
        the floor as it was applied; None if no period falls in the window."""
        if not self.push_spans or self.cfg.push_floor == 0.0:
            return None
        dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
        steps = np.concatenate((t, t[-1] + dt * np.arange(1, n_tail + 1)))  # the tail's too
        on = np.zeros(len(steps), dtype=bool)
        for start, end in self.push_spans:
            on |= (steps >= start) & (steps < end)
        return np.where(on, self.cfg.push_floor, 0.0) if on.any() else None

    def _betas(self) -> tuple[float, ...]:
        """The input-gain hypotheses beta = b - 1 (``gain_spread``)."""
        spread = self.cfg.gain_spread
        return (0.0, -spread, spread) if spread > 0.0 else (0.0,)

    def _hypotheses(self, lean_share: float) -> np.ndarray:
        """The models (beta, gamma) every candidate is replayed under (rows), whose relative
        regrets are combined into its score.

        Input gain: eq. 4's input gain is 1 only for the nominal plant, and b - 1 cannot be
        identified in closed loop (docs/learner.md), so beta = b - 1 takes {0, -spread,
        +spread} (``gain_spread``). Gravity: the fitted destabilising mismatch ``self.gamma``
        and, while that is below ``gravity_fade``, also a stabilising one, gamma -
        ``gravity_spread`` (1 - gamma / gravity_fade): gravity weaker than nominal, which the
        fit cannot see (it reads only the stiffness a lean needed), so that the policy is
        chosen for both sides of the box of eq. 2 and not only for the nominal gravity; it is
        weighed in by ``lean_share``, the share of the window's samples beyond ``lean_x1``
        (ramped over ``spread_lean``): in case 2's pulses, where it pays, not in calm windows.
        """
        betas = self._betas()
        gammas = [self.gamma]
        # fading out as the fit reads destabilising gravity (a hard switch at 0 was a cliff:
        # a fit of 0.5 on the paper plant dropped the hypothesis and changed the policy)
        fade = self.cfg.gravity_spread * (1.0 - self.gamma / self.cfg.gravity_fade)
        # ... and only where the window shows leans (the pulses of case 2, where it pays):
        # in calm windows it chose higher gains than pay on the plants whose gravity is not
        # weaker than nominal (round 4, docs/learner.md)
        s0, s1 = self.cfg.spread_lean
        if s1 > 0.0:
            fade *= min(1.0, max(0.0, (lean_share - s0) / (s1 - s0)))
        if fade > 0.0:
            gammas.append(self.gamma - fade)
        return np.array([(b, g) for g in gammas for b in betas], dtype=float)

    def _hold_term(
        self, x1: np.ndarray, x2: np.ndarray, dt_c: float, n_tail: int, m: int
    ) -> tuple[float, np.ndarray] | None:
        """The replay's model of the gravity drift within a control period (a departure from
        eq. 4, which holds in continuous time only). The controller inverts eq. 4 with the
        gravity M_N g sin(x1_k) of the sample instant and the torque is then held for dt, while
        the gravity goes on changing: x2 gains about (M_N g / (J_N - I2_N)) cos(x1) x2 dt / 2 per
        second more than eq. 4 says. That part of the reconstructed d* follows the state, so a
        replay that treats it as exogenous mis-rates every policy whose roll rate differs from
        the recorded one (on the paper plant it rated the lowest gains 10 % too cheap). Returned
        as (coefficient, recorded cos(x1) x2 per step, tail included) for
        :class:`~rwbr_learner.disturbance_replay.ReplayRun`; None when ``hold_model`` is off."""
        if self.hold_gain == 0.0:
            return None
        rec = with_tail(np.cos(x1[:-1]) * x2[:-1], n_tail, m)
        return (self.hold_gain * dt_c / 2.0, rec)

    def _advance_job(self) -> None:
        job = self._job
        if job is None:
            return
        job.advance(self._job_steps)
        if not job.done:
            return
        self._job = None
        costs = job.costs().reshape(self._n_hyp, -1)
        regret = np.array([relative_regret(c) for c in costs])
        # Regrets of the input-gain hypotheses combine by mean (max with gain_worst), then
        # those of the gravity hypotheses by mean.
        n_b = len(self._betas())
        by_g = regret.reshape(-1, n_b, regret.shape[1])
        per_g = np.max(by_g, axis=1) if self.cfg.gain_worst else np.mean(by_g, axis=1)
        agg = np.mean(per_g, axis=0)
        self._select(agg, costs[0])
        self._fit_critic(*self._job_data)

    def _select(self, regret: np.ndarray, all_costs: np.ndarray) -> None:
        """Pick the policy from the replayed costs (last entry: the current policy). A
        candidate's score is its worst relative regret over the last ``memory`` evaluations,
        so a policy that did badly on a recent window is not taken back at once (dithering
        between a low-gain policy and the lean it causes on a plant with more gravity)."""
        self.regret_hist.append(regret[:-1])
        while len(self.regret_hist) > self.cfg.memory:
            self.regret_hist.popleft()
        score = np.max(np.array(self.regret_hist), axis=0)
        cand = self.grid
        same = np.flatnonzero(np.all(cand == self.theta[None, :], axis=1))
        current = float(score[same[0]]) if same.size else float(regret[-1])
        # Robustness prior for ties (a window without large |s| says nothing about hi): prefer
        # the candidate with the higher gains at large |s|.
        tie = score * (1.0 + 1e-3 * (self.bounds.k_max[0] - cand[:, 1]) + 1e-4 * cand[:, 2])
        # No lowering mid-lean: while the robot leans beyond lean_x1, or did within the last
        # lean_calm seconds, only a candidate that gives at least the current correction at
        # the current envelope may take over. A window that holds the onset of a lean (or of a
        # pulse) cannot tell a lean that gravity deepens from one it eases, and lowering the
        # gains then let high-gravity plants lean again (the relapses of issue 9); the gains
        # are lowered in calm instead. lean_calm (round 5): a robot that passes upright at the
        # tick while swinging back from a lean is not calm (a tick-only check let a plant with
        # gamma 11 go to the lowest gains 4 s in, where they fall if held).
        # (the last tick's, not the last sample's: improve() may run before or after the next
        # samples came in, and the choice must not depend on which; the envelope is the last
        # tick's either way, as ticks update it after running improve())
        if self._tick_lean > self.cfg.lean_x1:
            e = np.array(math.sqrt(self.env))
            now = float(schedule_kappa(e, *self.theta))
            ks = schedule_kappa(e, cand[:, 0], cand[:, 1], cand[:, 2], cand[:, 3])
            tie = np.where(ks < now - 1e-9, np.inf, tie)
        best = int(np.argmin(tie))
        if np.isfinite(tie[best]) and (
            not np.isfinite(current) or score[best] < current * (1.0 - self.cfg.switch_margin)
        ):
            self.improvement = float(1.0 - score[best] / current) if np.isfinite(current) else 1.0
            self.theta = cand[best].copy()
            self.last_cost = float(all_costs[best])
        else:
            self.improvement = 0.0
            self.last_cost = float(all_costs[-1])
        self.iteration += 1

    def _env_at(self, t0: float) -> float:
        best = 0.0
        for tt, e in self.env_hist:
            if tt > t0:
                break
            best = e
        return best

    def _fit_critic(self, t: np.ndarray, x1: np.ndarray, x2: np.ndarray, u: np.ndarray) -> None:
        """Eq. 19's evaluation step for the paper's critic basis (eq. 20), by least squares on
        intervals of one learner period, with an average-cost offset rho (d* never dies out)."""
        every = max(1, round(self.dt / float(np.median(np.diff(t)))))
        idx = np.arange(0, len(t) - every, every)
        if len(idx) < 10:
            return
        q1, q2 = self.q_diag
        c = (q1 * x1 * x1 + q2 * x2 * x2 + self.r * u * u)[:-1] * np.diff(t)
        csum = np.concatenate(([0.0], np.cumsum(c)))
        rows, rhs = [], []
        for i in idx:
            j = i + every
            dphi = critic_basis(x1[j], x2[j]) - critic_basis(x1[i], x2[i])
            rows.append(np.concatenate((dphi, [t[j] - t[i]])))
            rhs.append(-(csum[j] - csum[i]))
        A, b = np.array(rows), np.array(rhs)
        reg = self.cfg.ridge * np.eye(A.shape[1])
        w = np.linalg.solve(A.T @ A + reg, A.T @ b)
        norm = float(np.linalg.norm(w[:6]))
        if norm > self.cfg.max_weight_norm:
            w[:6] *= self.cfg.max_weight_norm / norm
        self.w_c = w
        self.residual = float(np.sqrt(np.mean((A @ w - b) ** 2)))

    def _telemetry(self, t: float) -> dict[str, float]:
        return {
            "t": t,
            "Wc_norm": float(np.linalg.norm(self.w_c[:6])),
            "Wa_norm": float(np.linalg.norm(self.theta)),
            "residual": self.residual,
            "update_time_ms": self.last_update_ms,
            "iteration": float(self.iteration),
            "exploring": 0.0,
            "samples_rejected": float(self.gate.rejected),
            "theta_lo": float(self.theta[0]),
            "theta_hi": float(self.theta[1]),
            "theta_e0": float(self.theta[2]),
            "theta_e1": float(self.theta[3]),
            "replay_cost": self.last_cost,
            "improvement": self.improvement,
            "gravity": self.gamma,
            "guard_pushed": float(self._push_end() > t),
        }
