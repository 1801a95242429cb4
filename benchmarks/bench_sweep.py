"""Benchmark of ``rwbr sweep``'s episodes against one plain C episode of the same model.

Prints, side by side: C ms/episode (benchmarks/c/episode.c, built here with gcc -O2), Python
scalar ms/episode, vectorised ms/episode at ``--plants`` plants, episodes/s per worker for each
controller (scalar and vectorised), and the speedup from 1 to 2 local worker processes (learner
episodes and vectorised chunks). Also checks that the C episode's V_c matches Python's. Asserts
nothing; the machine's load average is printed since other work shares the cores.

    .venv/bin/python benchmarks/bench_sweep.py [--case 1|2] [--plants 400] [--repeat 3]
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import resource
import shutil
import subprocess
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from rwbr_tools.batch_episode import run_batch_episode
from rwbr_tools.episode import CONTROLLERS, EpisodeConfig, run_episode
from rwbr_tools.sweep import Plant, SweepSpec, Task, draw_population, run_task
from rwbr_tools.sweep_exec import run_local

C_SOURCE = Path(__file__).parent / "c" / "episode.c"
KAPPA = (0.8, 0.8)


def c_episode(case: int, duration: float, repeats: int) -> dict[str, float] | None:
    """Build and run the C episode; its printed key/value pairs, or None without gcc."""
    gcc = shutil.which("gcc")
    if gcc is None:
        return None
    with tempfile.TemporaryDirectory() as tmp:
        exe = Path(tmp) / "episode"
        subprocess.run(
            [gcc, "-O2", "-std=c11", "-D_GNU_SOURCE", "-o", str(exe), str(C_SOURCE), "-lm"],
            check=True,
        )
        out = subprocess.run(
            [str(exe), str(case), str(duration), str(repeats), "0.1"],
            check=True,
            capture_output=True,
            text=True,
        ).stdout.split()
    return {k: float(v) for k, v in zip(out[::2], out[1::2], strict=True)}


def cpu_seconds() -> float:
    """CPU time (user + system) of this process and its finished children."""
    me, kids = (
        resource.getrusage(resource.RUSAGE_SELF),
        resource.getrusage(resource.RUSAGE_CHILDREN),
    )
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def best_of(repeat: int, fn: Callable[[], object]) -> float:
    """Best wall time of ``repeat`` calls of ``fn`` (s)."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--case", type=int, default=2, choices=(1, 2), help="disturbance case (2)")
    ap.add_argument("--plants", type=int, default=400, help="vectorised batch size (400)")
    ap.add_argument("--repeat", type=int, default=3, help="best of N timings (3)")
    ap.add_argument("--learner-plants", type=int, default=4, help="plants per learner timing (4)")
    ap.add_argument("--speedup-plants", type=int, default=8, help="plants per speedup run (8)")
    ap.add_argument("--speedup-only", action="store_true", help="only the 1 -> 2 worker speedup")
    args = ap.parse_args()
    case, duration = args.case, 50.0
    print(f"load average at start: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    spec = SweepSpec(plants=max(args.plants, args.learner_plants, args.speedup_plants))
    plants = draw_population(spec)
    base = dataclasses.replace(spec.base, duration=duration)

    def task(
        ctrl: str, ps: Sequence[Plant], kappa: tuple[float, float] | None = None, index: int = 0
    ) -> Task:
        return Task(index, case, ctrl, kappa, tuple(ps), base)

    if not args.speedup_only:
        costs(args, plants, task)
    speedup(args, plants, task)
    print(f"load average at end: {os.getloadavg()[0]:.2f}")


TaskMaker = Callable[..., Task]


def costs(args: argparse.Namespace, plants: Sequence[Plant], task: TaskMaker) -> None:
    """C vs Python scalar vs vectorised per episode; episodes/s per worker per controller."""
    case, duration = args.case, 50.0
    print(f"one 50 s TSMC episode, case {case}, 1 ms RK4, 50 Hz hold, true plant, phi0 = 0.1")
    # 1. C and Python scalar, same plant: cost and V_c
    ref = EpisodeConfig(case=case, controller="tsmc", duration=duration)
    py = run_episode(ref)
    py_ms = 1e3 * best_of(args.repeat, lambda: run_episode(ref))
    c = c_episode(case, duration, 20)
    if c is None:
        print("gcc not found: no C figures")
    else:
        rel = abs(c["V_c"] - py.V_c) / py.V_c
        print(f"  V_c: C {c['V_c']:.12f}  Python {py.V_c:.12f}  (relative difference {rel:.1e})")
        print(
            f"  C, d2 evaluated in the episode (a plain scalar episode): {c['ms_inline']:8.2f} ms"
        )
        print(
            f"  C, d2 from a table shared by all plants (as a batch):     {c['ms_shared']:8.2f} ms"
        )
    print(f"  Python scalar episode (RwbrPlant + Tsmc):                 {py_ms:8.2f} ms")

    # 2. vectorised at --plants plants of the sweep's default population
    batch = task("tsmc", plants[: args.plants])
    vec_s = best_of(max(1, args.repeat - 1), lambda: run_task(batch))
    vec_ms = 1e3 * vec_s / args.plants
    print(f"  vectorised, {args.plants} plants (population, half noisy): {vec_ms:8.2f} ms/episode")
    if c is not None:
        print(
            f"  vectorised / C: {vec_ms / c['ms_inline']:.2f} x the plain C episode, "
            f"{vec_ms / c['ms_shared']:.2f} x the shared-d2 C episode"
        )

    # 3. episodes/s per worker, each controller, on the population's first plants
    print(f"\nepisodes/s per worker (one process), case {case}, 50 s episodes:")
    print(f"{'controller':<20} {'scalar':>8} {'vectorised':>11}")
    few = plants[: args.learner_plants]
    for ctrl in [*CONTROLLERS, "const"]:
        kappa = KAPPA if ctrl == "const" else None
        cfgs = [task(ctrl, [p], kappa).config(p) for p in few]
        scalar = len(cfgs) / best_of(1, lambda cfgs=cfgs: [run_episode(cf) for cf in cfgs])
        vec = "-"
        if ctrl in ("tsmc", "const"):
            big = [task(ctrl, [p], kappa).config(p) for p in plants[: args.plants]]
            vec = f"{args.plants / best_of(1, lambda big=big: run_batch_episode(big)):11.1f}"
        label = f"const {KAPPA}" if ctrl == "const" else ctrl
        print(f"{label:<20} {scalar:8.2f} {vec:>11}")


def speedup(args: argparse.Namespace, plants: Sequence[Plant], task: TaskMaker) -> None:
    """Wall of the same tasks on 1 and on 2 local worker processes."""
    print("\nspeedup 1 -> 2 local worker processes (wall of the episode computations):")
    n = args.speedup_plants
    groups = {
        ctrl: [task(ctrl, [p], index=i) for i, p in enumerate(plants[:n])]
        for ctrl in CONTROLLERS
        if ctrl != "tsmc"
    }
    mixed = [(ctrl, p) for ctrl in list(groups) for p in plants[:n]]
    groups["all learners"] = [task(ctrl, [p], index=i) for i, (ctrl, p) in enumerate(mixed)]
    groups[f"vectorised, 2 x {args.plants}"] = [
        task("tsmc", plants[: args.plants], index=0),
        task("tsmc", plants[: args.plants], index=1),
    ]
    print(
        f"{'episodes':<24} {'tasks':>5} {'1 worker s':>11} {'2 workers s':>12} {'speedup':>8} "
        f"{'cores used 1 / 2':>17}"
    )
    for name, tasks in groups.items():
        walls, cores = [], []
        for w in (1, 2):
            cpu0 = cpu_seconds()
            walls.append(run_local(tasks, w, lambda _r: None).wall_s)
            cores.append((cpu_seconds() - cpu0) / walls[-1])
        print(
            f"{name:<24} {len(tasks):>5} {walls[0]:11.2f} {walls[1]:12.2f} "
            f"{walls[0] / walls[1]:8.2f} {cores[0]:8.2f} / {cores[1]:.2f}"
        )
    print(
        "cores used = CPU seconds of this process and its workers / wall: below 2 with 2 workers "
        "means other work held the cores"
    )


if __name__ == "__main__":
    main()
