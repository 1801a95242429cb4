"""Where the tasks of a sweep run: local worker processes, or an existing Dask cluster.

Both executors run :func:`rwbr_tools.sweep.run_task` on each task and hand every result to
``on_done`` as it arrives (in completion order; the caller orders them by task index). Tasks are
pure functions of their arguments, so a task that is run again (a worker died and the task was
resubmitted) gives the same result, and the results do not depend on the executor.

- Local (``workers`` processes, ``concurrent.futures``): ``workers == 1`` runs in this process.
  If a worker process dies, the pool is rebuilt and the unfinished tasks are submitted again
  (at most :data:`MAX_POOL_RESTARTS` times).
- Dask (``scheduler`` = ``tcp://HOST:PORT`` of a running ``dask scheduler``): each task is one
  ``Client.submit`` with ``pure=False`` and a key naming it; the scheduler reruns the tasks of a
  worker that dies on the others. The workers need rwbr installed (same version).
"""

from __future__ import annotations

import os
import sys
import time
import uuid
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass

from rwbr_tools.sweep import Task, TaskResult, run_task

#: How often a local pool whose worker died is rebuilt before the sweep gives up.
MAX_POOL_RESTARTS = 3
#: Seconds to wait for the Dask scheduler to answer, and for a first worker.
CONNECT_TIMEOUT = 10.0


@dataclass(frozen=True)
class RunInfo:
    """How a sweep's tasks ran: ``wall_s`` covers the episode computations only (from the first
    submission to the last result), not start-up, connection or output."""

    executor: str  # "local" or "dask"
    workers: int
    wall_s: float
    tasks: int
    restarts: int = 0  # local pools rebuilt after a worker died


def default_workers() -> int:
    """Every core this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def run_local(
    tasks: Sequence[Task], workers: int, on_done: Callable[[TaskResult], None]
) -> RunInfo:
    """Run ``tasks`` on ``workers`` local processes (1: in this process)."""
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    t0 = time.perf_counter()
    if workers == 1 or len(tasks) <= 1:
        for task in tasks:
            on_done(run_task(task))
        return RunInfo("local", 1, time.perf_counter() - t0, len(tasks))
    pending = {t.index: t for t in tasks}
    workers = min(workers, len(tasks))  # no idle processes for a short sweep
    restarts = 0
    while pending:
        try:
            with ProcessPoolExecutor(max_workers=workers) as pool:
                futures = {pool.submit(run_task, t) for t in pending.values()}
                while futures:
                    finished, futures = wait(futures, return_when=FIRST_COMPLETED)
                    for fut in finished:
                        res = fut.result()
                        if pending.pop(res.index, None) is not None:
                            on_done(res)
        except BrokenProcessPool:
            restarts += 1
            if restarts > MAX_POOL_RESTARTS:
                raise RuntimeError(
                    f"worker processes died {restarts} times; {len(pending)} tasks unfinished"
                ) from None
            print(
                f"rwbr sweep: a worker process died; resubmitting {len(pending)} unfinished "
                "tasks to a new pool",
                file=sys.stderr,
            )
    return RunInfo("local", workers, time.perf_counter() - t0, len(tasks), restarts)


def run_dask(
    tasks: Sequence[Task], scheduler: str, on_done: Callable[[TaskResult], None]
) -> RunInfo:
    """Run ``tasks`` on the Dask cluster whose scheduler listens at ``scheduler``."""
    from distributed import Client, as_completed

    try:
        client = Client(scheduler, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError) as exc:
        raise ConnectionError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
    try:
        try:
            client.wait_for_workers(1, timeout=CONNECT_TIMEOUT)
        except TimeoutError:
            raise ConnectionError(f"the Dask scheduler at {scheduler} has no workers") from None
        workers = len(client.scheduler_info(n_workers=-1)["workers"])
        run = uuid.uuid4().hex[:8]
        t0 = time.perf_counter()
        futures = [
            client.submit(
                run_task,
                t,
                key=f"rwbr-sweep-{run}-{t.index}-case{t.case}-{t.controller}",
                pure=False,
                priority=len(tasks) - t.index,  # the long vectorised chunks first
            )
            for t in tasks
        ]
        try:
            for _, res in as_completed(futures, with_results=True):
                on_done(res)
        except RuntimeError as exc:
            if "deserializ" not in str(exc):
                raise
            raise ConnectionError(
                f"the Dask cluster at {scheduler} cannot load rwbr's tasks: install the same rwbr "
                "(./scripts/setup.sh) where the scheduler and the workers run"
            ) from None
        wall = time.perf_counter() - t0
    finally:
        client.close()
    return RunInfo("dask", workers, wall, len(tasks))
