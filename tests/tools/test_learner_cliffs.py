"""No cliffs: the paper plant's Table II ratios (RS-TSMC V_c over TSMC V_c, cases 1 and 2, 50/25
Hz, 50 s) move by at most 0.03 when any setting of the RS-TSMC learner moves by +-25 %."""

from __future__ import annotations

import dataclasses
from concurrent.futures import ProcessPoolExecutor

import pytest

from rwbr_learner.config import LearnerConfig
from rwbr_learner.rs_tsmc.config import RsTsmcConfig
from rwbr_tools.episode import EpisodeConfig, run_episode

#: Every numeric setting the default learner (rs_tsmc) reads, dotted into its group, with its
#: value moved by -25 % and +25 %. Integers round to the nearest whole value that differs; the
#: floor's top (0 by default) moves by +-25 % of the width of K (0.4); ranges move both ends.
BASE = RsTsmcConfig()


def _get(cfg: object, path: str) -> object:
    for part in path.split("."):
        cfg = getattr(cfg, part)
    return cfg


def _replace(cfg: object, path: str, value: object) -> object:
    head, _, rest = path.partition(".")
    new = _replace(getattr(cfg, head), rest, value) if rest else value
    return dataclasses.replace(cfg, **{head: new})  # type: ignore[type-var]


def _moved(name: str, f: float) -> object:
    v = _get(BASE, name)
    if isinstance(v, tuple):
        return (v[0] * f, v[1] * f)
    if name == "shield.floor.top":
        return v + (f - 1.0) * 1.6  # type: ignore[operator]
    if isinstance(v, int):
        return max(1, round(v * f)) if round(v * f) != v else v + (1 if f > 1 else -1)
    return v * f  # type: ignore[operator]


SETTINGS = (
    "window",
    "refit_period",
    "warmup",
    "critic.tail",
    "actor.env_tau",
    "eval_chunks",
    "selector.switch_margin",
    "shield.floor.x1",
    "shield.floor.top",
    "shield.rescue.x1",
    "selector.memory",
    "critic.gravity_fit.average",
    "lean_x1",
    "critic.gravity_fit.lean_fraction",
    "critic.gravity_fit.shrink",
    "critic.gravity_fit.gamma_max",
    "critic.gain_hypotheses.spread",
    "critic.stabilising_gravity.spread",
    "critic.stabilising_gravity.fade",
    "critic.stabilising_gravity.lean_share",
    "shield.lean_guard.tau",
    "shield.lean_guard.band",
    "selector.no_lowering.calm",
    "shield.push.threshold",
    "shield.push.span",
    "shield.push.hold",
    "shield.push.floor_shift",
)
VARIANTS = [(n, f) for n in SETTINGS for f in (0.75, 1.25)]


def _v_c(job: tuple[int, str, dict[str, object]]) -> float:
    case, controller, changes = job
    rs = BASE
    for name, value in changes.items():
        rs = _replace(rs, name, value)
    cfg = EpisodeConfig(case=case, controller=controller, learner=LearnerConfig(rs_tsmc=rs))
    res = run_episode(cfg)
    assert not res.fell
    return res.V_c


@pytest.mark.slow
@pytest.mark.timeout(900)  # about 120 s on 2 loaded cores (one RS-TSMC episode a variant)
def test_table_ii_ratios_have_no_cliffs():
    # TSMC once per case (it has no learner), then RS-TSMC's default and every moved setting
    jobs: list[tuple[int, str, dict[str, object]]] = [(case, "tsmc", {}) for case in (1, 2)]
    jobs += [(case, "rs-tsmc", {}) for case in (1, 2)]
    jobs += [(case, "rs-tsmc", {n: _moved(n, f)}) for n, f in VARIANTS for case in (1, 2)]
    with ProcessPoolExecutor(max_workers=2) as pool:
        v_c = list(pool.map(_v_c, jobs))
    tsmc = {1: v_c[0], 2: v_c[1]}
    ratios = [v / tsmc[job[0]] for job, v in zip(jobs[2:], v_c[2:], strict=True)]
    base = {1: ratios[0], 2: ratios[1]}
    moved = {
        (job[0], next(iter(job[2].items()))): r for job, r in zip(jobs[4:], ratios[2:], strict=True)
    }
    worst = {
        key: round(r - base[key[0]], 4) for key, r in moved.items() if abs(r - base[key[0]]) > 0.03
    }
    assert not worst, f"ratios moved by more than 0.03 from {base}: {worst}"
