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


def check_output_path(path: Path | None, what: str) -> None:
    """Refuse, before any work, an output file path that cannot be written (ValueError)."""
    if path is None:
        return
    if path.is_dir():
        raise ValueError(f"{what} {path} is a directory, not a file")
    parent = path.parent if str(path.parent) else Path(".")
    probe = parent
    while not probe.exists():  # the first existing ancestor must be a writable directory
        probe = probe.parent
    if not probe.is_dir():
        raise ValueError(f"{what} {path}: {probe} is not a directory")
    import os

    if not os.access(probe, os.W_OK):
        raise ValueError(f"{what} {path}: {probe} is not writable")


def check_output_dir(path: Path | None, what: str) -> None:
    """Refuse, before any work, an output directory that cannot be made or written."""
    if path is None:
        return
    if path.exists() and not path.is_dir():
        raise ValueError(f"{what} {path} exists and is not a directory")
    check_output_path(path / "probe", what)
