"""Timing of the real-time graph (prints, not a test).

    PYTHONPATH=. .venv/bin/python benchmarks/bench_graph.py [--duration 60] [--controller rs-tsmc]

Runs plant_sim, tsmc_controller and learner in real time through ``rwbr up`` and prints
the loop figures the nodes publish on /diagnostics (control period jitter, sensor-stamp-to-
command latency, deadline misses, learner tick compute time) and the CPU share of every node
from /proc/<pid>/stat. Goals: jitter p99 <= 0.5 ms, latency p99 <= 1 ms, no deadline misses,
the whole graph below 20 % of one core.
"""

from __future__ import annotations

import argparse
import os
import sys

from rwbr_tools.up.options import UpOptions
from rwbr_tools.up.run import run_up


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--controller", default="rs-tsmc")
    ap.add_argument("--case", type=int, default=1)
    ap.add_argument("--domain-id", type=int, default=os.getpid() % 100 + 100)
    ap.add_argument(
        "--sim-loop",
        choices=("thread", "timer"),
        default="thread",
        help="plant_sim real-time stepping (parameter loop)",
    )
    args = ap.parse_args()
    s = run_up(
        UpOptions(
            case=args.case,
            controller=args.controller,
            duration=args.duration,
            domain_id=args.domain_id,
            status=False,
            extra={"plant_sim": {"loop": args.sim_loop}},
        )
    )
    t = s["timing"]
    c, sim, lrn = t.get("tsmc_controller", {}), t.get("plant_sim", {}), t.get("learner", {})

    def row(name: str, d: dict, key: str) -> str:
        vals = [d.get(f"{key}_{q}", float("nan")) for q in ("p50", "p99", "max")]
        return f"{name:<44s} " + " / ".join(f"{v:7.3f}" for v in vals) + " ms"

    print(
        f"graph: {args.controller}, case {args.case}, {args.duration:g} s real time, "
        f"fell={s['fell']}, V_c={s['V_c']:.4f}"
    )
    print(f"{'figure':<44s} p50 / p99 / max")
    print(row("control period jitter (controller)", c, "jitter_ms"))
    print(row("sensor stamp -> command published (ctrl)", c, "latency_ms"))
    print(row("state published -> command received (sim)", sim, "latency_ms"))
    print(row("sim step period jitter", sim, "jitter_ms"))
    print(row("learner tick compute time", lrn, "compute_ms"))
    print(
        f"deadline misses: controller {c.get('deadline_misses')}, "
        f"sim {sim.get('deadline_misses')}, learner {lrn.get('deadline_misses')}"
    )
    cpu = s.get("cpu_percent", {})
    for name, v in cpu.items():
        print(f"CPU {name:<20s} {v:6.2f} % of one core")
    print(f"CPU whole graph          {sum(cpu.values()):6.2f} % of one core")
    return 0


if __name__ == "__main__":
    sys.exit(main())
