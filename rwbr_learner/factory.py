"""The one builder of a learner core for a controller mode (batch episode, nodes, offline
replay)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from rwbr_common.model import NOMINAL_PARAMS, RwbrParams
from rwbr_control.modes import MODES
from rwbr_control.tsmc import KappaBounds, TsmcGains
from rwbr_learner.base import Learner, NullLearner
from rwbr_learner.config import LearnerConfig
from rwbr_learner.radp import RadpActorCritic
from rwbr_learner.rs_tsmc import RsTsmcLearner
from rwbr_learner.s_tsmc import STsmcLearner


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
    if mode == "rs-tsmc" and cfg.update == "adp":
        return RsTsmcLearner(
            cfg, gains=gains, bounds=bounds, q_diag=q_diag, r=r, dt=learner_dt, nominal=nominal
        )
    if mode in ("rs-tsmc", "r-tsmc"):
        # R-TSMC [27]: robust ADP by off-policy least squares, cost on u_adp only, no
        # constraint in its optimisation (what reaches the robot is still inside K).
        update = cfg.update if mode == "rs-tsmc" else ("paper" if cfg.update == "paper" else "irl")
        return RadpActorCritic(
            cfg,
            gains=gains,
            bounds=bounds,
            q_diag=q_diag,
            r=r,
            dt=learner_dt,
            update=update,
            cost_on_total=(mode == "rs-tsmc"),
            constrained=(mode == "rs-tsmc"),
            mode=mode,
        )
    if mode == "s-tsmc":
        return STsmcLearner(cfg, gains=gains, bounds=bounds, r=r, dt=learner_dt)
    raise ValueError(f"unknown controller mode {mode!r}; use one of {MODES}")


def learner_from_settings(cfg: Mapping[str, Any]) -> Learner:
    """The learner core for a node's settings (keys of rwbr_learner.learner_params.LEARNER_SCHEMA:
    mode, learner, gains, bounds, q_diag, r, learner_hz, nominal)."""
    return make_learner(
        cfg["mode"],
        cfg["learner"],
        gains=cfg["gains"],
        bounds=cfg["bounds"],
        q_diag=cfg["q_diag"],
        r=cfg["r"],
        learner_dt=1.0 / cfg["learner_hz"],
        nominal=cfg["nominal"],
    )
