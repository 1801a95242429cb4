"""No cliffs: the paper plant's Table II ratios (RS-TSMC V_c over TSMC V_c, cases 1 and 2, 50/25
Hz, 50 s) move by at most 0.03 when any setting of the RS-TSMC learner moves by +-25 %."""

from __future__ import annotations

import dataclasses
from concurrent.futures import ProcessPoolExecutor

import pytest

from rwbr_learner.config import LearnerConfig
from rwbr_tools.episode import EpisodeConfig, run_episode

#: Every setting the default (adp) learner reads, with its value moved by -25 % and +25 %.
#: Integers round to the nearest whole value that differs; safety_kappa (0 by default) moves by
#: +-25 % of the width of K (0.4); the ranges safety_x1, lean_fraction, lean_guard and
#: spread_lean move both ends.
BASE = LearnerConfig()


def _moved(name: str, f: float) -> object:
    v = getattr(BASE, name)
    if name in ("safety_x1", "lean_fraction", "lean_guard", "spread_lean"):
        return (v[0] * f, v[1] * f)
    if name == "safety_kappa":
        return v + (f - 1.0) * 1.6
    if isinstance(v, int):
        return max(1, round(v * f)) if round(v * f) != v else v + (1 if f > 1 else -1)
    return v * f


SETTINGS = (
    "window",
    "refit_period",
    "warmup",
    "tail",
    "env_tau",
    "eval_chunks",
    "switch_margin",
    "safety_x1",
    "safety_kappa",
    "rescue_x1",
    "memory",
    "gravity_fit",
    "lean_x1",
    "lean_fraction",
    "gravity_shrink",
    "gravity_max",
    "gain_spread",
    "gravity_spread",
    "gravity_fade",
    "spread_lean",
    "lean_guard_tau",
    "lean_guard",
    "lean_calm",
    "guard_push",
    "guard_push_s",
    "guard_push_hold",
    "push_floor",
    "fall_angle",
)
VARIANTS = [(n, f) for n in SETTINGS for f in (0.75, 1.25)]


def _ratio(job: tuple[int, dict[str, object]]) -> float:
    case, changes = job
    tsmc = run_episode(EpisodeConfig(case=case, controller="tsmc")).V_c
    cfg = EpisodeConfig(case=case, learner=dataclasses.replace(BASE, **changes))
    res = run_episode(cfg)
    assert not res.fell
    return res.V_c / tsmc


@pytest.mark.slow
def test_table_ii_ratios_have_no_cliffs():
    jobs = [(case, {}) for case in (1, 2)]
    jobs += [(case, {n: _moved(n, f)}) for n, f in VARIANTS for case in (1, 2)]
    with ProcessPoolExecutor(max_workers=2) as pool:
        ratios = list(pool.map(_ratio, jobs))
    base = {1: ratios[0], 2: ratios[1]}
    moved = {
        (job[0], next(iter(job[1].items()))): r for job, r in zip(jobs[2:], ratios[2:], strict=True)
    }
    worst = {
        key: round(r - base[key[0]], 4) for key, r in moved.items() if abs(r - base[key[0]]) > 0.03
    }
    assert not worst, f"ratios moved by more than 0.03 from {base}: {worst}"
