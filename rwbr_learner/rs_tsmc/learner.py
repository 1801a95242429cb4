"""RS-TSMC: constrained data-driven policy iteration by replay (controller ``rs-tsmc``).

It keeps the paper's structure (eqs. 9-24): an actor whose output is a gain correction kappa in
K (eq. 9), a critic that evaluates a policy from sampled data only (eq. 19's role) and policy
iteration, and changes what the critic and the actor are (docs/learner.md says why the printed
laws do not learn). One learner tick:

1. the actor (:mod:`~rwbr_learner.rs_tsmc.actor`) gives the current schedule's k at the live |s|
   envelope, and the safety shield (:mod:`~rwbr_learner.rs_tsmc.shield`) raises it to its floor;
   the result is published;
2. every ``refit_period`` s (on the grid of its multiples, once ``warmup`` s of data are in)
   the window of the last ``window`` s is evaluated by the replay critic
   (:mod:`~rwbr_learner.rs_tsmc.critic`) for every candidate of the family and the current
   policy, spread over ``eval_chunks`` ticks in :meth:`RsTsmcLearner.improve` (after the tick's
   output is out), and the selector (:mod:`~rwbr_learner.rs_tsmc.selector`) picks the policy;
3. between two iterations the *look-ahead* (``lookahead``) replays the next iteration's window
   on the data so far, ``lookahead.steps`` control periods per tick, under the hypotheses a
   refit now would replay, its models built again every ``lookahead.rebuild`` samples and at the
   tick before the iteration. The iteration goes on from a look-ahead run wherever that run's
   model agrees with the final one on the steps it replayed
   (:meth:`~rwbr_learner.rs_tsmc.replay.ReplayRun.rebase`) and replays the other hypotheses from
   the start, so the result, and the tick it comes at, are those without the look-ahead, to the
   bit (``tests/core/test_replay_lookahead.py``): it only moves work out of the iteration's
   ticks. New runs start only at a slot's first build and at the last tick before the
   iteration, whose models are the iteration's but for the tail (a hypothesis that moved in
   between moves with the data); that tick replays a share of the work left as one more chunk
   of the evaluation (``tests/core/test_replay_lookahead.py::
   test_every_iteration_goes_on_from_a_look_ahead_run``). Nothing is built while the samples
   so far do not decide the final window's control period (real-time stamps with jitter).

The paper's critic W_c (eq. 20) is fitted to the same window for telemetry
(:mod:`~rwbr_learner.rs_tsmc.paper_critic`). Tests: ``tests/core/test_learner_parts.py``,
``tests/core/test_learner.py``.
"""

from __future__ import annotations

import math
import time

import numpy as np

from rwbr_common.model import NOMINAL_PARAMS, RwbrParams
from rwbr_common.run_settings import COST, FALL_ANGLE
from rwbr_control.tsmc import KappaBounds, TsmcGains
from rwbr_learner.base import ControlSample, LearnerBase, LearnerOutput
from rwbr_learner.rs_tsmc.actor import Envelope, ScheduleFamily
from rwbr_learner.rs_tsmc.config import RsTsmcConfig
from rwbr_learner.rs_tsmc.critic import (
    FIRST_CHUNK,
    Candidates,
    CriticJob,
    ReplayCritic,
    Window,
    WindowModels,
)
from rwbr_learner.rs_tsmc.paper_critic import fit_paper_critic
from rwbr_learner.rs_tsmc.replay import ClosedLoop, ReplayRun
from rwbr_learner.rs_tsmc.replay_native import library
from rwbr_learner.rs_tsmc.selector import Selector
from rwbr_learner.rs_tsmc.shield import SafetyShield
from rwbr_sim.actuator import ActuatorLimits

#: samples after which a look-ahead build that could not be made is tried again
RETRY_SAMPLES = 10
#: the last tick's share of an iteration's work, in the weights of CriticJob's chunks
LAST_SHARE = 1.0

#: The columns of a :class:`SampleWindow` row.
WINDOW_COLUMNS = ("t", "x1", "x2", "s", "u", "theta_dot", "phi_d", "tau")


class SampleWindow:
    """The recent samples (:data:`WINDOW_COLUMNS`), ``keep`` s of them, as rows of one float64
    array: appended at its end, dropped from its start, moved to the front when the end is
    reached (grown only when more than half of it is kept), so that reading a window is a slice
    rather than a list of tuples turned into an array. Every read returns a copy: a later sample
    may move the rows (tests/core/test_learner.py::test_sample_window_keeps_and_reads_the_rows)."""

    #: the most rows kept, whatever the sample rate (the oldest go first beyond it)
    MAX_ROWS = 1 << 17

    def __init__(self, keep: float, capacity: int = 256) -> None:
        self.keep = keep
        self._buf = np.empty((max(2, capacity), len(WINDOW_COLUMNS)))
        self._lo = self._hi = 0  # the rows kept are _buf[_lo:_hi]
        self.added = 0  # samples added since the start

    def __len__(self) -> int:
        return self._hi - self._lo

    def add(self, smp: ControlSample) -> None:
        self.added += 1
        if self._hi == len(self._buf):
            if len(self) >= self.MAX_ROWS:
                self._lo = self._hi - self.MAX_ROWS // 2
            n = len(self)
            if 2 * n > len(self._buf):
                grown = np.empty((2 * len(self._buf), len(WINDOW_COLUMNS)))
                grown[:n] = self._buf[self._lo : self._hi]
                self._buf = grown
            else:
                self._buf[:n] = self._buf[self._lo : self._hi]
            self._lo, self._hi = 0, n
        self._buf[self._hi] = (
            smp.t,
            smp.x1,
            smp.x2,
            smp.s,
            smp.u,
            smp.theta_dot,
            smp.phi_d,
            smp.tau,
        )
        self._hi += 1
        t = self._buf[self._lo : self._hi, 0]
        self._lo += int(np.searchsorted(t, smp.t - self.keep, side="left"))

    def newest(self) -> tuple[float, ...] | None:
        """The last sample's row, None before the first."""
        return tuple(self._buf[self._hi - 1].tolist()) if self._hi > self._lo else None

    def span(self) -> float:
        """Seconds from the oldest sample kept to the newest."""
        return float(self._buf[self._hi - 1, 0] - self._buf[self._lo, 0]) if len(self) else 0.0

    def recent(self, seconds: float) -> np.ndarray:
        """The samples of the last ``seconds`` and the one just before, oldest first (rows)."""
        t = self._buf[self._lo : self._hi, 0]
        if len(t) == 0:
            return np.empty((0, len(WINDOW_COLUMNS)))
        # from the newest sample at or before the newest's time less ``seconds`` (none: all)
        i = int(np.searchsorted(t, t[-1] - seconds, side="right")) - 1
        return self._buf[self._lo + max(i, 0) : self._hi].copy()

    def last(self, seconds: float) -> np.ndarray:
        """The samples of the last ``seconds`` (rows)."""
        t = self._buf[self._lo : self._hi, 0]
        rows: np.ndarray = self._buf[self._lo : self._hi][t >= t[-1] - seconds]
        return rows

    def since(self, t0: float) -> np.ndarray:
        """The samples taken at ``t0`` or later (rows)."""
        t = self._buf[self._lo : self._hi, 0]
        rows: np.ndarray = self._buf[self._lo : self._hi][t >= t0]
        return rows


def window_of(data: np.ndarray) -> Window:
    """The critic's :class:`Window` of sample rows (:data:`WINDOW_COLUMNS`)."""
    t_, x1_, x2_, _, u_, w_, phi_d_, tau_ = data.T
    return Window(t_, x1_, x2_, u_, w_, phi_d_, tau_)


class RsTsmcLearner(LearnerBase):
    """The RS-TSMC learner core: see the module docstring."""

    mode = "rs-tsmc"
    motor_floor_on_output = False  # its safety shield applies the headroom floor (and replays it)
    extra_keys = (
        "theta_lo",
        "theta_hi",
        "theta_e0",
        "theta_e1",
        "replay_cost",
        "improvement",
        "gravity",
        "guard_pushed",
        "kappa_actor",
        "kappa_floor",
    )

    def __init__(
        self,
        cfg: RsTsmcConfig,
        *,
        gains: TsmcGains,
        bounds: KappaBounds,
        q_diag: tuple[float, float] = COST.q_diag,
        r: float = COST.r,
        dt: float = 0.04,
        nominal: RwbrParams = NOMINAL_PARAMS,
        motor: ActuatorLimits | None = None,
        mg: float = 0.0,
        headroom: object = None,
        fall_angle: float = FALL_ANGLE,
    ) -> None:
        """``mg`` and ``headroom`` (the other learners' motor floor) are not used: the shield
        applies its own headroom floor (``cfg.shield.headroom``) with M_N g from ``nominal``."""
        self.cfg = cfg
        self.family = ScheduleFamily(cfg.actor, bounds)
        loop = ClosedLoop(gains, q_diag, r, fall_angle)
        self.critic = ReplayCritic(cfg.critic, loop, nominal, cfg.lean_x1, motor)
        self.selector = Selector(cfg.selector, self.family, cfg.lean_x1)
        self.shield = SafetyShield(cfg.shield, bounds, dt, cfg.window, motor, nominal.M * nominal.g)
        library()  # the replay's C kernel built (once, cached) now, not in a real-time tick
        super().__init__(gains=gains, bounds=bounds, q_diag=q_diag, r=r, dt=dt)

    # --- Learner protocol -----------------------------------------------------------------

    def reset(self) -> None:
        super().reset()
        self.samples = SampleWindow(self.cfg.window + 1.0)
        self.envelope = Envelope(self.family.alpha(self.dt), self.cfg.window)
        self.critic.reset()
        self.selector.reset()
        self.shield.reset()
        self.theta = self.family.initial()  # plain TSMC until the first iteration
        self._tick_lean = 0.0  # max |x1| over the last no_lowering.calm s at the last tick
        self._refit: Window | None = None  # the window the pending iteration evaluates
        self.last_slot = -math.inf
        self._pending: str | None = None
        self.last_improve_ms = 0.0
        self._job: CriticJob | None = None
        self._job_window: Window | None = None
        self._ahead: list[ReplayRun] = []  # the look-ahead's runs, one per hypothesis
        #: every look-ahead run of the slot by hypothesis, the ones no longer predicted kept
        #: where they stopped (the final hypotheses may come back to them)
        self._pool: dict[tuple[float, ...], ReplayRun] = {}
        self._ahead_slot = -1  # the iteration they are for
        self._ahead_seen = 0  # SampleWindow.added when their models were built
        self.last_cost = math.nan
        self.improvement = 0.0
        self.w_c = np.zeros(7)

    @property
    def gamma(self) -> float:
        """The gravity mismatch the critic has fitted (1/s^2)."""
        return self.critic.gamma

    def _take(self, sample: ControlSample) -> None:
        self.samples.add(sample)

    def tick(self, t: float) -> LearnerOutput:
        """Act with the current policy; the policy iteration this tick triggers runs in
        :meth:`improve` (called by a node right after publishing, or at the next tick at the
        latest), so the correction is out before the heavy work and the result is the same."""
        self.improve()
        t0 = time.perf_counter()
        newest = self.samples.newest()
        x1, w, phi_d = 0.0, math.nan, 0.0
        if newest is not None:
            t_s, x1, _, s, _, w, phi_d = newest[:7]
            self.envelope.update(s, t_s, t)
            self.shield.observe(x1)
        self._tick_lean = self._recent_lean()
        k = float(self.family.kappa(self.envelope.sqrt(), self.theta))
        pushed = self.shield.pushed(t, self.samples.recent)
        kappa, bound, floor = self.shield.apply(k, x1, pushed, w, phi_d)
        # Policy iterations on the grid of multiples of refit_period (the first once warmup
        # seconds of data are in), so the warm-up does not shift every later iteration against
        # the disturbance (tests/core/test_learner.py::test_iterations_fall_on_the_refit_grid).
        slot = math.floor(t / self.cfg.refit_period + 1e-9)
        warm = self.samples.span() >= self.cfg.warmup and len(self.samples) > 10
        refit = slot > self.last_slot and warm
        if refit:
            self.last_slot = slot
            # the data of this tick: improve() may run after more samples came in
            self._refit = window_of(self.samples.last(self.cfg.window))
        self._pending = "refit" if refit else "advance"
        self.last_update_ms = (time.perf_counter() - t0) * 1e3 + self.last_improve_ms
        return self._output(
            t,
            kappa,
            bound,
            Wc_norm=float(np.linalg.norm(self.w_c[:6])),
            Wa_norm=float(np.linalg.norm(self.theta)),
            theta_lo=float(self.theta[0]),
            theta_hi=float(self.theta[1]),
            theta_e0=float(self.theta[2]),
            theta_e1=float(self.theta[3]),
            replay_cost=self.last_cost,
            improvement=self.improvement,
            gravity=self.critic.gamma,
            guard_pushed=float(self.shield.push_end() > t),
            kappa_actor=k,
            kappa_floor=floor,
        )

    def improve(self) -> None:
        """The policy-iteration work the last tick triggered (a no-op if already done)."""
        pending, self._pending = self._pending, None
        if pending is None:
            return
        t0 = time.perf_counter()
        if pending == "refit":
            self._iterate()
        elif self._job is not None:
            self._advance_job()
        else:
            self._look_ahead()
        self.last_improve_ms = (time.perf_counter() - t0) * 1e3

    def state_dict(self) -> dict[str, list[float]]:
        return {
            "theta": self.theta.tolist(),
            "w_c": self.w_c.tolist(),
            "iteration": [float(self.iteration)],
            "gravity": [float(self.critic.gamma)],
        }

    def load_state_dict(self, state: dict[str, list[float]]) -> None:
        theta = np.asarray(state["theta"], dtype=float)
        if theta.shape != (4,) or not np.all(np.isfinite(theta)):
            raise ValueError(f"rs-tsmc weights need a finite theta of 4 values, got {theta}")
        if not self.family.contains(theta):
            raise ValueError(f"rs-tsmc theta {theta.tolist()} puts kappa outside K")
        gmax = self.cfg.critic.gravity_fit.gamma_max
        gamma = float(state.get("gravity", [0.0])[0])
        if not (math.isfinite(gamma) and 0.0 <= gamma <= gmax):
            raise ValueError(f"rs-tsmc gravity {gamma} must be in [0, {gmax}]")
        self.theta = theta
        if "w_c" in state:
            self.w_c = np.asarray(state["w_c"], dtype=float)
        self.iteration = int(state.get("iteration", [0])[0])
        self.critic.gamma = gamma

    # --- internals ------------------------------------------------------------------------

    def _recent_lean(self) -> float:
        """The largest |x1| over the last ``no_lowering.calm`` s of samples (the last
        sample's with calm 0): the selector's no-lowering rule reads it."""
        rows = self.samples.recent(self.cfg.selector.no_lowering.calm)
        return float(np.max(np.abs(rows[:, 1]))) if len(rows) else 0.0

    def _candidates(self, w: Window) -> Candidates:
        """What the critic replays on window ``w``: the family and the current policy."""
        return Candidates(
            np.vstack((self.family.grid, self.theta[None, :])),
            self.family.outputs,
            self.family.distinct,
            self.family.alpha(self.dt),
            self.envelope.at(float(w.t[0])),
            self.dt,
            self.shield.replay_floor(),
            self.shield.floor_shift,
            self.shield.headroom(),
        )

    def _iterate(self) -> None:
        w = self._refit
        if w is None:
            return
        ahead = list(self._pool.values())
        self._ahead, self._pool = [], {}
        job = self.critic.evaluate(w, self._candidates(w), self.cfg.eval_chunks, ahead)
        if job is None:  # a gap in the samples: no evaluation
            return
        self._job, self._job_window = job, w
        self._advance_job()

    def _look_ahead(self) -> None:
        """Between iterations: the next one's window replayed on the data so far (module
        docstring, item 3)."""
        c = self.cfg.lookahead
        if c.steps == 0 or not math.isfinite(self.last_slot):
            return  # off, or before the first iteration (its window is short)
        slot = int(self.last_slot) + 1
        if slot != self._ahead_slot:
            self._ahead, self._pool, self._ahead_slot, self._ahead_seen = [], {}, slot, 0
        t_slot = slot * self.cfg.refit_period
        newest = self.samples.newest()
        # the last tick before the iteration: its models get every sample there is
        last = newest is not None and newest[0] + self.dt >= t_slot - 1e-6
        new = self.samples.added - self._ahead_seen
        if not (new >= c.rebuild or (last and new > 0)) or (
            not last and not all(run.done for run in self._ahead)
        ):
            for run in self._ahead:
                run.advance(c.steps)
            return
        # the window the iteration at that slot reads if its newest sample is at the slot
        data = self.samples.since(t_slot - self.cfg.window)
        self._ahead_seen = self.samples.added
        w = window_of(data)
        built = None
        if len(data) > 2:
            built = self.critic.models(w, self._candidates(w), final=False, t_end=t_slot)
        if built is None:  # a gap, or the window's period is not known yet: try again soon
            self._ahead = []
            self._ahead_seen -= max(0, c.rebuild - RETRY_SAMPLES)
            return
        if len(self._pool) > 4 * len(built.models):  # bounded: the oldest ones go
            for key in list(self._pool)[: len(self._pool) - 4 * len(built.models)]:
                del self._pool[key]
        # new runs only at the slot's first build and at the last tick, whose models are the
        # iteration's but for the tail: a hypothesis that moved in between moves with the data
        # (the gravity fit, the lean share), and a run started then would not last to the
        # iteration; the runs a build leaves stay in the pool, where they stopped
        self._ahead = self.critic.runs_for(built, self._pool, fresh=last or not self._pool)
        if last:  # no later tick before the iteration: its steps now
            # with the slot's sample in, the models are the iteration's but for the tail: a
            # share of what is left; else (a sample short) only the usual steps
            complete = newest is not None and newest[0] >= t_slot - 1e-6
            self._last_share(built, complete)

    def _last_share(self, built: WindowModels, complete: bool) -> None:
        """The last tick's replay: ``lookahead.steps``; with ``complete`` data more for a run
        that far from the iteration's end (one that this build started), so the work left is
        shared as if this tick were one more full chunk of the evaluation (:data:`LAST_SHARE`:
        its chunks then replay about an eighth less than with it a half chunk)."""
        recorded = built.models[0].window
        final = len(recorded.d_star) + round(self.cfg.critic.tail / recorded.dt)
        shares = LAST_SHARE + FIRST_CHUNK + self.cfg.eval_chunks - 1
        for run in self._ahead:
            left = max(0, final - run.k)
            share = math.ceil(left * LAST_SHARE / shares) if complete else 0
            run.advance(max(self.cfg.lookahead.steps, share))

    def _advance_job(self) -> None:
        job = self._job
        if job is None:
            return
        job.advance_chunk()
        if not job.done:
            return
        self._job = None
        ev = job.result()
        choice = self.selector.select(
            ev.regret, ev.costs, self.theta, self._tick_lean, self.envelope.sqrt()
        )
        self.theta, self.last_cost, self.improvement = choice.theta, choice.cost, choice.improvement
        self.iteration += 1
        w = self._job_window
        if w is not None and self.cfg.paper_critic.on:
            fit = fit_paper_critic(
                self.cfg.paper_critic, w.t, w.x1, w.x2, w.u, self.q_diag, self.r, self.dt
            )
            if fit is not None:
                self.w_c, self.residual = fit
