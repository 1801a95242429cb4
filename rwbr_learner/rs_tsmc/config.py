"""Settings of RS-TSMC (:class:`RsTsmcConfig`): the policy iteration's own, one group per part.

YAML, flags and ROS parameters follow the nesting: ``learner.rs_tsmc.critic.tail``,
``--learner rs_tsmc.shield.lean_guard.tau=0``. Each part's rules and how to switch it off:
docs/learner.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from rwbr_learner.rs_tsmc.actor import ActorConfig
from rwbr_learner.rs_tsmc.critic import ReplayCriticConfig
from rwbr_learner.rs_tsmc.paper_critic import PaperCriticConfig
from rwbr_learner.rs_tsmc.selector import SelectorConfig
from rwbr_learner.rs_tsmc.shield import ShieldConfig


@dataclass(frozen=True)
class LookaheadConfig:
    """The look-ahead: the next evaluation's window replayed while its data come in."""

    steps: int = 40  # control periods of each replay per learner tick (0: off)
    rebuild: int = 50  # new samples before its models are built again on the data so far

    def __post_init__(self) -> None:
        if not (0 <= self.steps <= 100_000):
            raise ValueError(f"steps must be in [0, 100000], got {self.steps!r}")
        if not (1 <= self.rebuild <= 100_000):
            raise ValueError(f"rebuild must be in [1, 100000], got {self.rebuild!r}")


@dataclass(frozen=True)
class RsTsmcConfig:
    """Settings of RS-TSMC: the iteration schedule and one group per part."""

    window: float = 10.0  # s of recorded data each evaluation replays
    refit_period: float = 2.0  # s between two policy iterations (on its grid from t = 0)
    warmup: float = 2.0  # s of data before the first policy iteration
    eval_chunks: int = 4  # learner ticks one evaluation is spread over
    lookahead: LookaheadConfig = field(default_factory=LookaheadConfig)
    lean_x1: float = 0.1  # rad: |x1| beyond which a sample counts as leaning (every part)
    critic: ReplayCriticConfig = field(default_factory=ReplayCriticConfig)
    actor: ActorConfig = field(default_factory=ActorConfig)
    selector: SelectorConfig = field(default_factory=SelectorConfig)
    shield: ShieldConfig = field(default_factory=ShieldConfig)
    paper_critic: PaperCriticConfig = field(default_factory=PaperCriticConfig)

    def __post_init__(self) -> None:
        for name in ("window", "refit_period", "lean_x1"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be finite and > 0, got {v!r}")
        if not (math.isfinite(self.warmup) and self.warmup >= 0):
            raise ValueError(f"warmup must be finite and >= 0, got {self.warmup!r}")
        if self.eval_chunks < 1:
            raise ValueError(f"eval_chunks must be >= 1, got {self.eval_chunks!r}")
