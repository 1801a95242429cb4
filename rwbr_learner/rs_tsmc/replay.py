"""Policy evaluation by replay of the recorded lumped disturbance (the RS-TSMC critic's engine).

Eq. 4 writes the feedback-transformed plant as x1' = x2, x2' = u + d*, with d* lumping every
uncertainty and disturbance. From the controller's sampled telemetry alone (x2 and the applied u,
held over each control period) the critic reconstructs

    d*_k = (x2_{k+1} - x2_k) / dt - u_k                                   (eq. 4, solved for d*)

and :class:`ReplayRun` evaluates V_c of eq. 11 for every candidate policy at once by integrating
eq. 4 driven by that recorded sequence, with the TSMC of eq. 5 in the loop
(:func:`rwbr_control.tsmc.sliding_law` on arrays, one entry per candidate), the learner's hold and
one-period delay, the actor's schedules and the shield's floor. All candidates see the same
recorded d*, so their comparison is nearly free of disturbance noise (common random numbers).

What the replay knows of the plant beyond eq. 4 is its :class:`ReplayModel`'s ``plant``: a tuple of
:class:`ReplayTerm` objects, each adding a term to x2' that follows the replayed state, and each
zero for the recorded policy (so the recorded policy replays exactly whatever the hypothesis):

* :class:`InputGain`: beta (u - u_rec), eq. 4's input gain b = 1 + beta;
* :class:`GravityMismatch`: gamma (sin x1 - sin x1_rec), a gravity mismatch of eq. 2;
* :class:`HoldDrift`: c (cos x1 x2 - (cos x1 x2)_rec), the gravity that drifts within a held
  control period (eq. 4 holds in continuous time only).

A term may keep state of its own (advanced in :meth:`ReplayTerm.rate`, called once per step in
step order): an actuator envelope with the wheel speed it integrates is one more such term.

:meth:`ReplayRun.advance` runs the C kernel of :mod:`rwbr_learner.rs_tsmc.replay_native` where
it covers the model (these terms, the actor's schedules, the shield's floors), with the numpy
loop's results to the last bit; :meth:`ReplayRun.advance_numpy` is that loop, the reference
(``tests/core/test_replay_kernel.py``).
Tests: ``tests/core/test_learner.py``
(``test_replay_with_the_gravity_model_predicts_another_policy``,
``test_input_gain_hypotheses_replay_the_recorded_policy_exactly``,
``test_hold_model_makes_the_replay_predict_the_true_plant``,
``test_the_replay_moves_the_floor_where_it_was_moved``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from rwbr_common.model import RwbrParams
from rwbr_common.run_settings import COST, FALL_ANGLE
from rwbr_control.tsmc import TsmcGains, sliding_law
from rwbr_learner.headroom import margin_floor, torque_margin
from rwbr_learner.rs_tsmc.actor import ScheduleOutputs
from rwbr_learner.rs_tsmc.replay_native import prepare
from rwbr_sim.actuator import ActuatorLimits
from rwbr_sim.elementwise import ARRAY

#: a per-step sequence of the replay (recorded, one entry per step)
Steps = Sequence[float] | NDArray[np.float64]

#: the arrays of :class:`~rwbr_learner.rs_tsmc.actor.ScheduleOutputs`
SCHEDULE_ARRAYS = ("lo", "rise", "e0", "width")


def same_bits(a: object, b: object) -> bool:
    """True if two floats or float arrays are equal to the bit (-0.0 and 0.0 differ, a NaN
    equals only itself): what the replay computes from them is then the same to the bit."""
    x = np.ascontiguousarray(a, dtype=np.float64)
    y = np.ascontiguousarray(b, dtype=np.float64)
    return x.shape == y.shape and x.tobytes() == y.tobytes()


class BuildMemo:
    """What the runs of one window's models share, worked out once: the per-step sequences as
    lists and as arrays, and which of them agree on a prefix (keyed by the objects' ids; the
    memo keeps the objects alive, so an id is not reused while it is in use). The models'
    per-step sequences are not changed once built."""

    def __init__(self) -> None:
        self._keep: list[object] = []
        self._lists: dict[int, list[float]] = {}
        self._arrays: dict[int, np.ndarray] = {}
        self._prefix: dict[tuple[int, int, int], bool] = {}

    def as_list(self, seq: Steps) -> list[float]:
        """``seq`` as a list of floats (the numpy loop indexes lists fastest)."""
        key = id(seq)
        if key not in self._lists:
            self._keep.append(seq)
            self._lists[key] = np.asarray(seq, float).tolist()
        return self._lists[key]

    def as_array(self, seq: Steps) -> np.ndarray:
        """``seq`` as a contiguous float64 array (read-only for the kernel)."""
        key = id(seq)
        if key not in self._arrays:
            self._keep.append(seq)
            self._arrays[key] = np.ascontiguousarray(seq, dtype=np.float64)
        return self._arrays[key]

    def agreed(self, a: object, b: object, k: int, check: Callable[[], bool]) -> bool:
        """``check()``, once per pair of objects and ``k`` (parts the models share)."""
        key = (id(a), id(b), -1 - k)
        if key not in self._prefix:
            self._keep += [a, b]
            self._prefix[key] = check()
        return self._prefix[key]

    def same_prefix(self, a: Steps | None, b: Steps | None, k: int) -> bool:
        """:func:`same_prefix`, once per pair of sequences and ``k``."""
        key = (id(a), id(b), k)
        if key not in self._prefix:
            self._keep += [a, b]
            self._prefix[key] = same_prefix(a, b, k)
        return self._prefix[key]


def same_prefix(a: Steps | None, b: Steps | None, k: int, memo: BuildMemo | None = None) -> bool:
    """True if two per-step sequences agree to the bit on their first ``k`` steps (None: 0.0
    at every step, as the floor's shift is read)."""
    if a is b and a is not None:
        return len(a) >= k
    if memo is not None:
        return memo.same_prefix(a, b, k)
    x = np.zeros(k) if a is None else np.asarray(a[:k], dtype=np.float64)
    y = np.zeros(k) if b is None else np.asarray(b[:k], dtype=np.float64)
    return len(x) == len(y) == k and same_bits(x, y)


class ReplayTerm(Protocol):
    """One part of the replay's plant model: a term of x2' beyond eq. 4's u + d*_rec."""

    def rate(
        self, k: int, x1: NDArray[np.float64], x2: NDArray[np.float64], u: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """The term at replayed step ``k`` for the candidates' states and inputs (one entry
        per candidate); called once per step, in order."""
        ...


@dataclass(frozen=True)
class InputGain:
    """beta (u - u_rec): a plant whose eq. 4 input gain is 1 + beta (one beta per candidate)."""

    beta: np.ndarray
    u_rec: Sequence[float]  # the recorded u per step

    def rate(
        self, k: int, x1: NDArray[np.float64], x2: NDArray[np.float64], u: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        return self.beta * (u - self.u_rec[k])

    def agrees(self, other: object, k: int, memo: BuildMemo | None = None) -> bool:
        """The same term on the first ``k`` steps (:meth:`ReplayModel.agrees`)."""
        return (
            isinstance(other, InputGain)
            and same_bits(self.beta, other.beta)
            and same_prefix(self.u_rec, other.u_rec, k, memo)
        )


@dataclass(frozen=True)
class GravityMismatch:
    """gamma (sin x1 - sin x1_rec): (M - M_N) g sin(x1) / (J - I2) of eq. 2's mismatch."""

    gamma: NDArray[np.float64]
    sin_rec: Sequence[float]  # the recorded sin(x1) per step

    def rate(
        self, k: int, x1: NDArray[np.float64], x2: NDArray[np.float64], u: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        return self.gamma * (np.sin(x1) - self.sin_rec[k])

    def agrees(self, other: object, k: int, memo: BuildMemo | None = None) -> bool:
        """The same term on the first ``k`` steps (:meth:`ReplayModel.agrees`)."""
        return (
            isinstance(other, GravityMismatch)
            and same_bits(self.gamma, other.gamma)
            and same_prefix(self.sin_rec, other.sin_rec, k, memo)
        )


@dataclass(frozen=True)
class HoldDrift:
    """coefficient (cos x1 x2 - recorded): the controller cancels the gravity M_N g sin(x1_k)
    of the sample instant and holds the torque for a period while the gravity goes on changing,
    so x2 gains about (M_N g / (J_N - I2_N)) cos(x1) x2 dt / 2 per second more than eq. 4 says."""

    coefficient: float
    rec: Sequence[float]  # the recorded cos(x1) x2 per step

    def rate(
        self, k: int, x1: NDArray[np.float64], x2: NDArray[np.float64], u: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        return self.coefficient * (np.cos(x1) * x2 - self.rec[k])

    def agrees(self, other: object, k: int, memo: BuildMemo | None = None) -> bool:
        """The same term on the first ``k`` steps (:meth:`ReplayModel.agrees`)."""
        return (
            isinstance(other, HoldDrift)
            and same_bits(self.coefficient, other.coefficient)
            and same_prefix(self.rec, other.rec, k, memo)
        )


class MotorEnvelope:
    """The wheel motor in the replay: each candidate's wheel speed, commanded torque and what
    the motor's envelope (rwbr_sim.actuator) cuts of it.

    The candidate commands tau = M_N g sin(x1 + phi_d) - (J_N - I2_N)(u + phi_d'') (eq. 4
    inverted, with the recorded reference phi_d); against the recorded applied torque tau_rec
    only the difference matters: tau - tau_rec = M_N g (sin(x1 + phi_d) - sin(x1_rec + phi_d))
    - (J_N - I2_N)(u - u_rec). Its wheel speed follows eq. 1's wheel row,
    I2 (phi'' + theta'') = tau + d2, as the recorded speed plus the difference:
    w = w_rec + (1/I2_N) int (tau - tau_rec) dt - (x2 - x2_rec) (the same phi_d). The envelope
    at w cuts tau, and the cut comes back into x2' as -(cut) / (J_N - I2_N). The recorded
    policy replays exactly (no difference, and what it applied was inside the envelope).

    A candidate is refused (:meth:`refused`, infinite cost) if its predicted |w| reaches
    ``speed_share`` of the no-load speed or the envelope cuts its torque on more than
    ``cut_share`` of the steps: the learner never selects a schedule the motor cannot follow.
    """

    def __init__(
        self,
        motor: ActuatorLimits,
        nominal: RwbrParams,
        count: int,
        dt: float,
        rec: dict[str, Steps],
        speed_share: float,
        cut_share: float,
    ) -> None:
        self.motor = motor
        self.mg = nominal.M * nominal.g
        self.jm = nominal.J - nominal.I2
        self.inv_i2 = 1.0 / nominal.I2
        self.dt = dt
        self.rec = rec  # per step: x1, x2, u, w, phi_d, tau (recorded, the tail included)
        self.speed_limit = speed_share * motor.max_wheel_speed
        self.cut_share = cut_share
        self.h = np.zeros(count)  # (1/I2) int (tau - tau_rec) dt
        self.w = np.full(count, float(rec["w"][0]))  # the predicted wheel speed
        self.peak_w = np.zeros(count)
        self.cuts = np.zeros(count)
        self.steps = 0

    def rate(
        self, k: int, x1: NDArray[np.float64], x2: NDArray[np.float64], u: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        r = self.rec
        phi_d = r["phi_d"][k]
        self.w = r["w"][k] + self.h - (x2 - r["x2"][k])
        tau = (
            r["tau"][k]
            + self.mg * (np.sin(x1 + phi_d) - np.sin(r["x1"][k] + phi_d))
            - (self.jm * (u - r["u"][k]))
        )
        lo, hi = self.motor.envelope(self.w, ARRAY)
        sat = np.maximum(lo, np.minimum(hi, tau))
        cut: NDArray[np.float64] = sat - tau
        self.cuts += np.abs(cut) > 1e-9
        self.h += self.dt * self.inv_i2 * (sat - r["tau"][k])
        np.maximum(self.peak_w, np.abs(self.w), out=self.peak_w)
        self.steps += 1
        return -cut / self.jm

    def agrees(self, other: object, k: int, memo: BuildMemo | None = None) -> bool:
        """The same motor and recorded columns on the first ``k`` steps (its state aside)."""
        if not isinstance(other, MotorEnvelope) or self.motor != other.motor:
            return False
        scalars = ("mg", "jm", "inv_i2", "dt", "speed_limit", "cut_share")
        if not all(same_bits(getattr(self, n), getattr(other, n)) for n in scalars):
            return False

        def rec_agrees() -> bool:
            return self.rec.keys() == other.rec.keys() and all(
                same_prefix(self.rec[n], other.rec[n], k, memo) for n in self.rec
            )

        return rec_agrees() if memo is None else memo.agreed(self.rec, other.rec, k, rec_agrees)

    def take_state(self, other: MotorEnvelope) -> None:
        """Go on from ``other``'s state, its arrays taken over (a run moved onto this term:
        :meth:`ReplayRun.rebase`)."""
        self.h, self.w, self.peak_w, self.cuts = other.h, other.w, other.peak_w, other.cuts
        self.steps = other.steps

    def refused(self) -> NDArray[np.bool_]:
        """The candidates the motor cannot follow (boolean per column)."""
        share = self.cuts / max(1, self.steps)
        return (self.peak_w >= self.speed_limit) | (share > self.cut_share)


@dataclass(frozen=True)
class RecordedWindow:
    """The data a replay is driven by."""

    x1_0: float  # state at the window's start
    x2_0: float
    d_star: np.ndarray  # reconstructed d* per control period (a tail included)
    dt: float  # control period
    every: int  # control periods per learner tick (how often the policy's kappa is recomputed)

    def agrees(self, other: RecordedWindow, k: int, memo: BuildMemo | None = None) -> bool:
        """The same start, period and d* on the first ``k`` steps."""
        return (
            same_bits((self.x1_0, self.x2_0, self.dt), (other.x1_0, other.x2_0, other.dt))
            and self.every == other.every
            and same_prefix(self.d_star, other.d_star, k, memo)
        )


@dataclass(frozen=True)
class CandidatePolicies:
    """What is replayed: the actor's outputs, their envelope and the shield's floor."""

    kappa: Callable[[np.ndarray], np.ndarray]  # envelope -> correction, one entry per candidate
    count: int
    env_alpha: float  # weight of one learner period in the envelope's EMA
    env_0: float  # the envelope (EMA of s^2) at the window's start
    floor: tuple[tuple[float, ...], tuple[float, ...]] | None = None  # (|x1|, kappa) points
    floor_shift: np.ndarray | None = None  # per step, how far out the floor's points were
    #: the shield's headroom floor (torque-margin band, k at its ends), None: off
    headroom: tuple[tuple[float, float], float, float] | None = None

    def agrees(self, other: CandidatePolicies, k: int, memo: BuildMemo | None = None) -> bool:
        """The same policies, envelope and floors on the first ``k`` steps."""
        a, b = self.kappa, other.kappa
        if isinstance(a, ScheduleOutputs) and isinstance(b, ScheduleOutputs):
            same_kappa = all(same_bits(getattr(a, n), getattr(b, n)) for n in SCHEDULE_ARRAYS)
        else:
            same_kappa = a is b
        return (
            same_kappa
            and self.count == other.count
            and same_bits((self.env_alpha, self.env_0), (other.env_alpha, other.env_0))
            and (self.floor is None) == (other.floor is None)
            and (self.floor is None or same_bits(self.floor, other.floor))
            and same_prefix(self.floor_shift, other.floor_shift, k, memo)
            and self.headroom == other.headroom
        )


@dataclass(frozen=True)
class ClosedLoop:
    """The controller and the cost of eq. 11."""

    gains: TsmcGains
    q_diag: tuple[float, float] = COST.q_diag
    r: float = COST.r
    fall_angle: float = FALL_ANGLE  # rad: a candidate whose |x1| passes it costs inf


@dataclass(frozen=True)
class ReplayModel:
    """Everything one replay needs."""

    window: RecordedWindow
    policies: CandidatePolicies
    loop: ClosedLoop
    plant: tuple[ReplayTerm, ...] = field(default_factory=tuple)
    motor: MotorEnvelope | None = None  # the wheel motor (None: the ideal one)

    def agrees(self, other: ReplayModel, k: int, memo: BuildMemo | None = None) -> bool:
        """True if a replay of ``other`` computes, on its first ``k`` steps, exactly what a
        replay of this model does: the same inputs to the bit on those steps (a run's state
        after k steps depends on nothing else, so a run may go on with ``other``:
        :meth:`ReplayRun.rebase`). A plant term without an ``agrees`` method never agrees."""
        memo = BuildMemo() if memo is None else memo
        if not (
            memo.agreed(
                self.window, other.window, k, lambda: self.window.agrees(other.window, k, memo)
            )
            and memo.agreed(
                self.policies,
                other.policies,
                k,
                lambda: self.policies.agrees(other.policies, k, memo),
            )
            and self.loop == other.loop
            and len(self.plant) == len(other.plant)
            and (self.motor is None) == (other.motor is None)
        ):
            return False
        for a, b in zip(self.plant, other.plant, strict=True):
            check = getattr(a, "agrees", None)
            if check is None or not check(b, k, memo):
                return False
        return self.motor is None or self.motor.agrees(other.motor, k, memo)


class ReplayRun:
    """A replay of every candidate that can be advanced in pieces (:meth:`advance`), so a
    real-time learner can spread it over ticks. The kappa of a candidate is recomputed every
    ``every`` control periods (the learner's rate) from the replayed |s| envelope, raised to the
    floor, and applied from the next period on, as in the real loop. V_c is eq. 11 on the replayed
    states (rectangle rule per period); a candidate whose |x1| passes ``fall_angle`` costs
    infinity."""

    def __init__(
        self, model: ReplayModel, native: bool = True, memo: BuildMemo | None = None
    ) -> None:
        """``native``: advance with the C kernel where it covers the model
        (:mod:`rwbr_learner.rs_tsmc.replay_native`; the same results to the last bit), else
        with the numpy loop of :meth:`advance_numpy`; ``memo``: shared with the runs of the
        other models of the same window."""
        self.model = model
        c = model.policies.count
        w = model.window
        memo = BuildMemo() if memo is None else memo
        self._bind_sequences(model, memo)
        self.x1 = np.full(c, float(w.x1_0))
        self.x2 = np.full(c, float(w.x2_0))
        self.env = np.full(c, float(model.policies.env_0))
        self.kap = np.zeros(c)
        self.cost = np.zeros(c)
        self.peak = np.zeros(c)
        self.pending: np.ndarray | None = None
        self.k = 0
        self.native = prepare(model, self, memo) if native else None

    def _bind_sequences(self, model: ReplayModel, memo: BuildMemo) -> None:
        self.d = memo.as_list(model.window.d_star)
        shift = model.policies.floor_shift
        self.shift = None if shift is None else memo.as_list(shift)

    @property
    def done(self) -> bool:
        """True once every step of the window has been replayed."""
        return self.k >= len(self.d)

    @property
    def steps(self) -> int:
        """Control periods in the replay."""
        return len(self.d)

    def costs(self) -> np.ndarray:
        """V_c of every candidate (infinity for one that fell or that the motor cannot follow);
        call when :attr:`done`."""
        out = self.cost.copy()
        out[self.peak > self.model.loop.fall_angle] = np.inf
        if self.model.motor is not None:
            out[self.model.motor.refused()] = np.inf
        return out

    def rebase(self, model: ReplayModel, memo: BuildMemo | None = None) -> bool:
        """Go on with ``model`` from the steps already replayed, if it agrees with this run's
        model on them (:meth:`ReplayModel.agrees`): a replay started on the data so far is
        continued on the full window, with the results of a replay of the full window from its
        start, to the bit (tests/core/test_replay_lookahead.py). False (and nothing changed)
        if it does not agree or has fewer steps than were replayed."""
        memo = BuildMemo() if memo is None else memo
        if len(model.window.d_star) < self.k or not self.model.agrees(model, self.k, memo):
            return False
        if model.motor is not None and self.model.motor is not None:
            model.motor.take_state(self.model.motor)
        self.model = model
        self._bind_sequences(model, memo)
        if self.native is not None:
            self.native.rebind(model, memo)
        return True

    def advance(self, steps: int) -> None:
        """Replay the next ``steps`` control periods (with the C kernel if it was bound)."""
        if self.native is None:
            self.advance_numpy(steps)
            return
        end = min(len(self.d), self.k + steps)
        self.native.advance(self.k, end)
        self.k = end

    def advance_numpy(self, steps: int) -> None:
        """Replay the next ``steps`` control periods in numpy (the kernel's reference)."""
        m = self.model
        w, pol, loop = m.window, m.policies, m.loop
        g, dt, every, ea = loop.gains, w.dt, w.every, pol.env_alpha
        hdt = 0.5 * dt
        floor, shift, kappa_of, terms, d = pol.floor, self.shift, pol.kappa, m.plant, self.d
        motor = m.motor
        if motor is not None:
            terms = (*terms, motor)
        q1w, q2w = loop.q_diag
        r = loop.r
        x1, x2, env, kap, cost, peak = self.x1, self.x2, self.env, self.kap, self.cost, self.peak
        pending = self.pending
        maximum, sqrt, interp, absolute = np.maximum, np.sqrt, np.interp, np.abs
        end = min(len(d), self.k + steps)
        for k in range(self.k, end):
            if pending is not None:
                kap = pending
                pending = None
            ax1 = absolute(x1)
            s, _, _, _, _, u = sliding_law(x1, x2, (kap, kap), g, ARRAY)
            if k % every == 0:
                env = (1.0 - ea) * env + ea * s * s
                pending = kappa_of(sqrt(env))
                if floor is not None:
                    x = ax1 if shift is None else ax1 - shift[k]
                    pending = maximum(pending, interp(x, *floor))
                if motor is not None and pol.headroom is not None:  # the shield's rule
                    band, k_lo, k_hi = pol.headroom
                    m_k = torque_margin(x1 + motor.rec["phi_d"][k], motor.w, motor.motor, motor.mg)
                    pending = maximum(pending, margin_floor(m_k, band, k_lo, k_hi))
            rate = u + d[k]
            for term in terms:
                rate += term.rate(k, x1, x2, u)
            x2n = x2 + dt * rate
            cost += (q1w * x1 * x1 + q2w * x2 * x2 + r * u * u) * dt  # eq. 11, rectangle rule
            maximum(peak, ax1, out=peak)
            x1 = x1 + hdt * (x2 + x2n)
            x2 = x2n
        self.x1, self.x2, self.env, self.kap = x1, x2, env, kap
        self.pending = pending
        self.k = end

    def run(self) -> np.ndarray:
        """Replay what is left and return :meth:`costs`."""
        self.advance(len(self.d) - self.k)
        return self.costs()
