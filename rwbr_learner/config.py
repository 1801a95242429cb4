"""Settings of every learner core (:class:`LearnerConfig`), validated on construction."""

from __future__ import annotations

import math
from dataclasses import dataclass

#: Learner update rules: ``adp`` (ours, rs-tsmc default: policy iteration by replay), ``irl``
#: (off-policy integral RL by batch least squares, as robust ADP [27]; r-tsmc) and ``paper``
#: (eqs. 23-24 integrated as printed, errata fixed).
UPDATES: tuple[str, ...] = ("adp", "irl", "paper")


@dataclass(frozen=True)
class LearnerConfig:
    """Settings of every learner core (defaults: eq. 25 where the paper gives a value)."""

    update: str = "adp"
    lambda1: float = 0.2  # critic gain of eq. 23 (paper update)
    lambda2: float = 0.1  # actor gain of eq. 24 (paper update)
    explore_std: float = 0.3  # std of the exploration added to kappa (irl, paper updates)
    explore_until: float = 20.0  # s: exploration stops after this time (0: never explore)
    window: float = 10.0  # s of recorded data the policy evaluation uses (adp, irl)
    refit_period: float = 2.0  # s between two policy iterations (adp, irl)
    pi_iterations: int = 3  # policy-iteration sweeps per refit (irl)
    warmup: float = 2.0  # s of data before the first policy iteration (adp, irl)
    tail: float = 2.0  # s: adp replay continues past the data with d* held at its recent mean
    env_tau: float = 0.2  # s: time constant of the |s| envelope the adp actor schedules on
    eval_chunks: int = 4  # adp: learner ticks one policy evaluation is spread over
    switch_margin: float = 0.01  # adp: switch policy only if it is this much (relative) better
    safety_x1: tuple[float, float] = (0.35, 0.55)  # rad: kappa floor rises to 0 over this |x1|
    safety_kappa: float = 0.0  # adp: the kappa floor's value at safety_x1[1]
    rescue_x1: float = 0.2  # adp: rad, beyond safety_x1[1] the floor rises on to the top of K
    # over this much more |x1| (0: it stays at safety_kappa)
    memory: int = 3  # adp: a candidate scores its worst regret over this many evaluations
    gravity_fit: float = 2.5  # adp: s, moving average of the gravity-mismatch fit (0: off)
    lean_x1: float = 0.1  # rad: |x1| beyond which a sample counts as leaning
    lean_fraction: tuple[float, float] = (0.3, 0.7)  # adp: share of the window leaning
    # over which the gravity fit is weighed in from 0 to 1
    lean_both_sides: bool = True  # adp: that share counts leans on both sides (False: the
    # larger one-sided share)
    lean_calm: float = 1.0  # adp: s, a policy iteration may lower the correction only if
    # |x1| stayed within lean_x1 over this long before the tick (0: at the tick only)
    gravity_shrink: float = 1e-3  # adp: rad^2, ridge that shrinks the gravity fit towards 0
    gravity_max: float = 15.0  # adp: 1/s^2, the largest gravity mismatch the fit may return
    gain_spread: float = 0.15  # adp: input-gain hypotheses b - 1 in {-x, 0, +x} (0: off)
    gain_worst: bool = False  # adp: combine the hypotheses' regrets by max (else by mean)
    gravity_spread: float = 8.0  # adp: 1/s^2, the stabilising gravity mismatch hypothesis
    # replayed while the fit reads no destabilising one, fading out by gravity_fade (0: off)
    gravity_fade: float = 2.0  # adp: 1/s^2, fitted gravity at which that hypothesis is gone
    # (1 before round 5: the two-sided lean gate reads small gravity more often)
    spread_lean: tuple[float, float] = (0.1, 0.2)  # adp: share of the window beyond lean_x1
    # (either side) over which that hypothesis is weighed in from 0 to 1 ((0, 0): always)
    falling: bool = True  # adp: the actor's schedules may also lower the gains as |s| grows
    hold_model: bool = True  # adp: replay the gravity drift within a held-torque period
    lean_guard_tau: float = 1.0  # adp: s, running mean of x1 for the lean guard (0: off)
    lean_guard: tuple[float, float] = (0.12, 0.25)  # adp: rad, |mean x1| over which the
    # lean guard raises the safety floor from kappa_min to its top (as safety_x1 does for |x1|)
    guard_push: float = 4.0  # adp: 1/s^2, a step of the mean d* between the last two
    # guard_push_s windows beyond this is a push: the lean guard is off for guard_push_hold s
    # after it (a push, not gravity, leans the robot; 0: never off). Case 2's pulses read 5-8,
    # case 1's disturbance at most 2.2 (2.7 with 5x the sweep's pavement noise); round 7 of
    # docs/learner.md
    guard_push_s: float = 0.5  # adp: s, each of the two windows of that step
    guard_push_hold: float = 4.0  # adp: s, the lean guard stays off this long after a push
    push_floor: float = 0.15  # adp: rad, and the |x1| floor's points move out by this much
    fall_angle: float = 1.0471975511965976  # rad: replayed |x1| past this costs infinity
    ridge: float = 1e-3  # Tikhonov regularisation of every least-squares fit
    max_weight_norm: float = 1e3  # weights are scaled back to this norm (boundedness)
    seed: int = 0

    def __post_init__(self) -> None:
        if self.update not in UPDATES:
            raise ValueError(f"learner update must be one of {UPDATES}, got {self.update!r}")
        positive = (
            "lambda1",
            "lambda2",
            "window",
            "ridge",
            "max_weight_norm",
            "env_tau",
            "refit_period",
            "lean_x1",
            "gravity_max",
            "gravity_fade",
            "guard_push_s",
        )
        for name in positive:
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"learner {name} must be finite and > 0, got {v!r}")
        for name in ("explore_std", "explore_until"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"learner {name} must be finite and >= 0, got {v!r}")
        if self.eval_chunks < 1:
            raise ValueError(f"learner eval_chunks must be >= 1, got {self.eval_chunks!r}")
        if self.pi_iterations < 1:
            raise ValueError(f"learner pi_iterations must be >= 1, got {self.pi_iterations!r}")
        if self.memory < 1:
            raise ValueError(f"learner memory must be >= 1, got {self.memory!r}")
        f0, f1 = self.lean_fraction
        if not (0.0 <= f0 < f1 <= 1.0):
            raise ValueError(
                f"learner lean_fraction must be 0 <= lo < hi <= 1, got {self.lean_fraction!r}"
            )
        for name in (
            "warmup",
            "tail",
            "env_tau",
            "switch_margin",
            "fall_angle",
            "gravity_fit",
            "gravity_shrink",
            "gain_spread",
            "gravity_spread",
            "rescue_x1",
            "lean_guard_tau",
            "lean_calm",
            "guard_push",
            "guard_push_hold",
            "push_floor",
        ):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"learner {name} must be finite and >= 0, got {v!r}")
        s0, s1 = self.spread_lean
        if not (0.0 <= s0 <= s1 <= 1.0 and (s1 > s0 or s1 == 0.0)):
            raise ValueError(
                "learner spread_lean must be 0 <= lo < hi <= 1 (or 0, 0: always), "
                f"got {self.spread_lean!r}"
            )
        g0, g1 = self.lean_guard
        if not (0.0 <= g0 < g1):
            raise ValueError(f"learner lean_guard must be 0 <= lo < hi, got {self.lean_guard!r}")
        lo, hi = self.safety_x1
        if not (0.0 <= lo < hi):
            raise ValueError(f"learner safety_x1 must be 0 <= lo < hi, got {self.safety_x1!r}")
