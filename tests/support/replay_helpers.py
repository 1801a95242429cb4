"""Shared by the replay tests: the replay models an episode builds."""

from __future__ import annotations

import copy

import pytest

import rwbr_learner.rs_tsmc.replay as replay
from rwbr_tools.episode import EpisodeConfig, run_episode


def episode_models(monkeypatch: pytest.MonkeyPatch, cfg: EpisodeConfig) -> list[replay.ReplayModel]:
    """Every replay model the episode ``cfg`` builds, as built (before any replay ran on it)."""
    seen: list[replay.ReplayModel] = []
    orig = replay.ReplayRun.__init__

    def spy(self: replay.ReplayRun, model: replay.ReplayModel, *args, **kwargs) -> None:
        seen.append(copy.deepcopy(model))
        orig(self, model, *args, **kwargs)

    monkeypatch.setattr(replay.ReplayRun, "__init__", spy)
    run_episode(cfg)
    monkeypatch.undo()
    return seen
