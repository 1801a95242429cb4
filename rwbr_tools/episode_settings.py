"""``EpisodeConfig`` from a YAML file and command-line overrides (``rwbr experiment --config``).

The YAML mirrors :class:`rwbr_tools.episode.EpisodeConfig`: top-level scalars (case, duration,
phi0, noise_std, seed, ...) and one mapping per nested dataclass (gains, bounds, learner,
true_params, nominal_params, limits). Every default is the dataclass default, i.e. the paper's
value where it gives one. Unknown keys and bad values raise ValueError naming the key.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from rwbr_common.settings import build_dataclass, load_yaml_mapping
from rwbr_tools.episode import EpisodeConfig


def load_episode_config(
    path: Path | str | None,
    overrides: dict[str, Any] | None = None,
    base: EpisodeConfig | None = None,
) -> EpisodeConfig:
    """EpisodeConfig from a YAML file (or none) and then ``overrides`` (CLI flags)."""
    cfg = base if base is not None else EpisodeConfig()
    if path is not None:
        cfg = build_dataclass(EpisodeConfig, load_yaml_mapping(path), base=cfg)
    if overrides:
        cfg = build_dataclass(EpisodeConfig, overrides, base=cfg)
    return cfg
