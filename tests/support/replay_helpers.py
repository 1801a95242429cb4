"""Shared by the replay tests: the replay models an episode builds."""

from __future__ import annotations

import copy
import dataclasses

import pytest

import rwbr_learner.rs_tsmc.replay as replay
from rwbr_learner.config import LearnerConfig
from rwbr_learner.rs_tsmc.config import LookaheadConfig, RsTsmcConfig
from rwbr_tools.episode import EpisodeConfig, run_episode

#: the learner without the look-ahead: every evaluation builds its full window's models
NO_LOOKAHEAD = LearnerConfig(rs_tsmc=RsTsmcConfig(lookahead=LookaheadConfig(steps=0)))


def episode_models(monkeypatch: pytest.MonkeyPatch, cfg: EpisodeConfig) -> list[replay.ReplayModel]:
    """Every replay model the episode ``cfg`` builds with the look-ahead off (each evaluation's
    full window, tail included, and no look-ahead prefix), as built (before any replay ran on
    it)."""
    seen: list[replay.ReplayModel] = []
    orig = replay.ReplayRun.__init__

    def spy(self: replay.ReplayRun, model: replay.ReplayModel, *args, **kwargs) -> None:
        seen.append(copy.deepcopy(model))
        orig(self, model, *args, **kwargs)

    monkeypatch.setattr(replay.ReplayRun, "__init__", spy)
    run_episode(dataclasses.replace(cfg, learner=NO_LOOKAHEAD))
    monkeypatch.undo()
    return seen
