"""Learner configuration and the factory that builds the core for a controller mode."""

from __future__ import annotations

import math
from dataclasses import dataclass

from rwbr_control.tsmc import KappaBounds, TsmcGains
from rwbr_learner.base import Learner, NullLearner
from rwbr_sim.params import NOMINAL_PARAMS, RwbrParams

#: Learner update rules of rs-tsmc: ``adp`` (ours, default) or ``paper`` (eqs. 23-24 as printed).
UPDATES: tuple[str, ...] = ("adp", "paper")


@dataclass(frozen=True)
class LearnerConfig:
    """Settings of every learner core (defaults: eq. 25 where the paper gives a value)."""

    update: str = "adp"
    lambda1: float = 0.2  # critic gain of eq. 23 (paper update)
    lambda2: float = 0.1  # actor gain of eq. 24 (paper update)
    explore_std: float = 0.4  # std of the exploration added to kappa while exploring
    explore_until: float = 30.0  # s: exploration stops after this time (0: never explore)
    horizon: float = 1.0  # s: cost horizon the critic evaluates (adp update)
    discount: float = 0.96  # per learner tick (adp update)
    window: float = 40.0  # s of data kept for the batch least squares (adp update)
    refit_every: int = 5  # learner ticks between two policy evaluations (adp update)
    ridge: float = 1e-3  # Tikhonov regularisation of every least-squares fit
    max_weight_norm: float = 1e3  # weights are scaled back to this norm (boundedness)
    seed: int = 0

    def __post_init__(self) -> None:
        if self.update not in UPDATES:
            raise ValueError(f"learner update must be one of {UPDATES}, got {self.update!r}")
        positive = ("lambda1", "lambda2", "horizon", "window", "ridge", "max_weight_norm")
        for name in positive:
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"learner {name} must be finite and > 0, got {v!r}")
        for name in ("explore_std", "explore_until"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"learner {name} must be finite and >= 0, got {v!r}")
        if not (0.0 < self.discount <= 1.0):
            raise ValueError(f"learner discount must be in (0, 1], got {self.discount!r}")
        if self.refit_every < 1:
            raise ValueError(f"learner refit_every must be >= 1, got {self.refit_every!r}")


def make_learner(
    mode: str,
    cfg: LearnerConfig | None = None,
    *,
    gains: TsmcGains | None = None,
    bounds: KappaBounds | None = None,
    q_diag: tuple[float, float] = (1.0, 1.0),
    r: float = 1.0,
    learner_dt: float = 0.04,
    nominal: RwbrParams = NOMINAL_PARAMS,
) -> Learner:
    """The learner core for controller ``mode`` (tsmc, rs-tsmc, r-tsmc, s-tsmc)."""
    cfg = cfg if cfg is not None else LearnerConfig()
    gains = gains if gains is not None else TsmcGains()
    bounds = bounds if bounds is not None else KappaBounds()
    if mode == "tsmc":
        return NullLearner()
    if mode in ("rs-tsmc", "r-tsmc"):
        from rwbr_learner.radp import RadpLearner

        return RadpLearner(
            cfg, gains=gains, bounds=bounds, q_diag=q_diag, r=r, dt=learner_dt,
            cost_on_total=(mode == "rs-tsmc"), constrained=(mode == "rs-tsmc"), mode=mode,
        )
    if mode == "s-tsmc":
        from rwbr_learner.s_tsmc import STsmcLearner

        return STsmcLearner(cfg, gains=gains, bounds=bounds, r=r, dt=learner_dt)
    raise ValueError(f"unknown controller mode {mode!r}; use tsmc, rs-tsmc, r-tsmc or s-tsmc")
