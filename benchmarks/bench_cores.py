"""Benchmark of the pure cores: wall time of one 50 s episode per controller and learner update
time (median, p99). Prints figures; asserts nothing.

    .venv/bin/python benchmarks/bench_cores.py [--repeat N] [--case 1|2] [--learner KEY=VALUE]

``--learner rs_tsmc.lookahead.steps=0`` times RS-TSMC without its look-ahead (the same results).
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import time

import numpy as np

from rwbr_common.settings import dotted_overrides
from rwbr_tools.episode import CONTROLLERS, run_episode
from rwbr_tools.episode_settings import load_episode_config


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3, help="episodes per controller (3)")
    ap.add_argument("--case", type=int, default=2, choices=(1, 2), help="disturbance case (2)")
    ap.add_argument(
        "--learner", action="append", default=[], metavar="KEY=VALUE", help="a learner setting"
    )
    ap.add_argument(
        "--controller", action="append", choices=CONTROLLERS, help="controller; repeat (all)"
    )
    args = ap.parse_args()
    given: dict[str, object] = {"case": args.case}
    try:
        if args.learner:
            given["learner"] = dotted_overrides(args.learner, "--learner")
        base = load_episode_config(None, given)
    except ValueError as exc:
        raise SystemExit(f"bench_cores: {exc}") from None
    print(
        f"one 50 s episode, case {args.case}, 50 Hz control / 25 Hz learner, "
        f"best and median of {args.repeat} (wall s, process CPU s)"
    )
    print(
        f"{'controller':<10} {'wall best':>10} {'wall med':>9} {'cpu med':>8} "
        f"{'update med ms':>14} {'update p99 ms':>14}"
    )
    for ctrl in args.controller or CONTROLLERS:
        walls, cpus, updates = [], [], []
        for _ in range(args.repeat):
            w0, c0 = time.perf_counter(), time.process_time()
            res = run_episode(dataclasses.replace(base, controller=ctrl))
            walls.append(time.perf_counter() - w0)
            cpus.append(time.process_time() - c0)
            ut = res.learner_series.get("update_time_ms")
            if ut is not None:
                updates.extend(ut[np.isfinite(ut)].tolist())
        med = f"{statistics.median(updates):14.3f}" if updates else f"{'-':>14}"
        p99 = f"{float(np.percentile(updates, 99)):14.3f}" if updates else f"{'-':>14}"
        print(
            f"{ctrl:<10} {min(walls):10.3f} {statistics.median(walls):9.3f} "
            f"{statistics.median(cpus):8.3f} {med} {p99}"
        )


if __name__ == "__main__":
    main()
