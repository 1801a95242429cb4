"""Benchmark of the pure cores: wall time of one 50 s episode per controller and learner update
time (median, p99). Prints figures; asserts nothing.

    .venv/bin/python benchmarks/bench_cores.py [--repeat N] [--case 1|2]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from rwbr_tools.episode import CONTROLLERS, EpisodeConfig, run_episode


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3, help="episodes per controller (3)")
    ap.add_argument("--case", type=int, default=2, choices=(1, 2), help="disturbance case (2)")
    args = ap.parse_args()
    print(
        f"one 50 s episode, case {args.case}, 50 Hz control / 25 Hz learner, "
        f"best and median of {args.repeat} (wall s, process CPU s)"
    )
    print(
        f"{'controller':<10} {'wall best':>10} {'wall med':>9} {'cpu med':>8} "
        f"{'update med ms':>14} {'update p99 ms':>14}"
    )
    for ctrl in CONTROLLERS:
        walls, cpus, updates = [], [], []
        for _ in range(args.repeat):
            w0, c0 = time.perf_counter(), time.process_time()
            res = run_episode(EpisodeConfig(case=args.case, controller=ctrl))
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
