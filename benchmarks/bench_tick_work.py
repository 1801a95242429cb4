"""Work per RS-TSMC learner tick, counted rather than timed: the replay's column-steps (one
candidate column advanced one control period) and the model builds of each tick of a 50 s
episode, so that scheduling choices can be compared on this noisy machine; the kernel's measured
time per column-step turns them into milliseconds. Prints figures; asserts nothing.

    .venv/bin/python benchmarks/bench_tick_work.py [--case 1|2] [--variant "KEY=VALUE ..."]

Each ``--variant`` adds a row of other learner settings (the first row is the default learner),
e.g. ``--variant rs_tsmc.lookahead.steps=0``.
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np

import rwbr_learner.rs_tsmc.critic as critic
import rwbr_learner.rs_tsmc.learner as learner
import rwbr_learner.rs_tsmc.replay as replay
from rwbr_common.settings import dotted_overrides
from rwbr_tools.episode import run_episode
from rwbr_tools.episode_settings import load_episode_config

ORIGINAL = (replay.ReplayRun.advance, critic.ReplayCritic.models, learner.RsTsmcLearner.tick)


class Counter:
    """Column-steps, kernel seconds and model builds, per learner tick (spies on the core, put
    back by :meth:`close`)."""

    def __init__(self) -> None:
        self.ticks: list[tuple[int, int]] = []
        self.cols = 0
        self.builds = 0
        self.kernel_s = 0.0
        advance, models, tick = ORIGINAL
        me = self

        def spy_advance(run: replay.ReplayRun, steps: int) -> None:
            k0, t0 = run.k, time.perf_counter()
            advance(run, steps)
            me.kernel_s += time.perf_counter() - t0
            me.cols += (run.k - k0) * len(run.x1)

        def spy_models(crit: critic.ReplayCritic, *args, **kwargs):  # type: ignore[no-untyped-def]
            me.builds += 1
            return models(crit, *args, **kwargs)

        def spy_tick(lrn: learner.RsTsmcLearner, t: float):  # type: ignore[no-untyped-def]
            out = tick(lrn, t)
            me.ticks.append((me.cols, me.builds))
            me.cols = me.builds = 0
            return out

        replay.ReplayRun.advance = spy_advance  # type: ignore[method-assign]
        critic.ReplayCritic.models = spy_models  # type: ignore[method-assign]
        learner.RsTsmcLearner.tick = spy_tick  # type: ignore[method-assign]

    def close(self) -> None:
        replay.ReplayRun.advance, critic.ReplayCritic.models, learner.RsTsmcLearner.tick = (  # type: ignore[method-assign]
            ORIGINAL
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--case", type=int, default=1, choices=(1, 2), help="disturbance case (1)")
    ap.add_argument(
        "--variant",
        action="append",
        default=[],
        metavar="'KEY=VALUE ...'",
        help="learner settings of one more row; repeat",
    )
    args = ap.parse_args()
    print(f"RS-TSMC, one 50 s episode, case {args.case}, the paper's plant; per learner tick:")
    print(
        f"{'variant':<44} {'V_c':>9} {'Mcol total':>10} {'kcol p99':>9} {'kcol max':>9} "
        f"{'builds max':>10} {'ns/col':>7} {'ms p99':>7} {'ticks >3ms':>10}"
    )
    for variant in ["", *args.variant]:
        keys = variant.split()
        given: dict[str, object] = {"case": args.case}
        try:
            if keys:
                given["learner"] = dotted_overrides(keys, "--variant")
            cfg = load_episode_config(None, given)
        except ValueError as exc:
            raise SystemExit(f"bench_tick_work: {exc}") from None
        count = Counter()
        try:
            res = run_episode(dataclasses.replace(cfg, controller="rs-tsmc"))
        finally:
            count.close()
        cols = np.array([c for c, _ in count.ticks], dtype=float)
        builds = np.array([b for _, b in count.ticks])
        ns = count.kernel_s / max(1.0, cols.sum()) * 1e9
        est = cols * ns * 1e-6  # ms of replay per tick at the measured rate
        print(
            f"{variant or 'default':<44} {res.V_c:9.4f} {cols.sum() / 1e6:10.2f} "
            f"{np.percentile(cols, 99) / 1e3:9.1f} {cols.max() / 1e3:9.1f} {builds.max():10d} "
            f"{ns:7.1f} {np.percentile(est, 99):7.2f} {int(np.sum(est > 3.0)):10d}"
        )


if __name__ == "__main__":
    main()
