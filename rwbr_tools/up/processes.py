"""The node processes of ``rwbr up``: environment, start, stop, CPU time, and supervision."""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from rwbr_common.dds_transport import localhost_udp

REPO_ROOT = Path(__file__).resolve().parents[2]


def ros_environment(domain_id: int | None, log_dir: Path) -> dict[str, str]:
    """The environment of the graph's processes."""
    env = dict(os.environ)
    if domain_id is not None:
        env["ROS_DOMAIN_ID"] = str(domain_id)
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    env = localhost_udp(env)  # UDP on 127.0.0.1, not shared memory (rwbr_common.dds_transport)
    env.setdefault("ROS_LOG_DIR", str(log_dir / "ros"))
    env.setdefault("AMENT_PREFIX_PATH", sys.prefix)
    env["PYTHONUNBUFFERED"] = "1"
    paths = [str(REPO_ROOT), *[p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p]]
    env["PYTHONPATH"] = os.pathsep.join(dict.fromkeys(paths))
    return env


@dataclass
class Proc:
    """One node process."""

    name: str
    popen: subprocess.Popen[bytes]
    log: Path

    def stop(self, timeout: float = 5.0) -> int:
        """SIGINT, then SIGKILL after ``timeout``; returns the exit code."""
        if self.popen.poll() is None:
            self.popen.send_signal(signal.SIGINT)
            try:
                return self.popen.wait(timeout)
            except subprocess.TimeoutExpired:
                self.popen.kill()
        return self.popen.wait(10.0)


def start_proc(name: str, argv: list[str], env: dict[str, str], log_dir: Path) -> Proc:
    """Start ``argv`` in its own session (Ctrl-C reaches only ``rwbr up``), output to a log."""
    log = log_dir / f"{name}.log"
    with open(log, "wb") as fh:
        popen = subprocess.Popen(
            argv,
            env=env,
            stdout=fh,
            stderr=subprocess.STDOUT,
            cwd=str(REPO_ROOT),
            start_new_session=True,
        )
    return Proc(name, popen, log)


def cpu_seconds(pid: int) -> float:
    """utime + stime of process ``pid`` from /proc/<pid>/stat (NaN if unavailable)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError):
        return math.nan


def describe_exit(code: int) -> str:
    """How a process ended, from its return code: ``exited with code N`` or ``killed by SIG*``."""
    if code < 0:
        try:
            return f"killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exited with code {code}"


@dataclass
class Death:
    """A supervised process that ended while the graph was running."""

    name: str
    code: int
    restarted: bool

    @property
    def how(self) -> str:
        return describe_exit(self.code)


class Supervisor:
    """Watches every node process of the graph; brings back the ones it may restart.

    ``start(name)`` starts (or restarts) node ``name`` and returns its :class:`Proc`. A node in
    ``restart`` that dies is started again, at most ``max_restarts`` times.
    """

    def __init__(
        self,
        start: Callable[[str], Proc],
        restart: tuple[str, ...] = (),
        max_restarts: int = 3,
    ) -> None:
        self._start = start
        self.restart = restart
        self.max_restarts = max_restarts
        self.procs: dict[str, Proc] = {}
        self.restarts: dict[str, int] = {}
        self.dead: set[str] = set()

    def start(self, name: str) -> Proc:
        """Start node ``name`` under supervision."""
        proc = self._start(name)
        self.procs[name] = proc
        self.dead.discard(name)
        return proc

    def poll(self) -> list[Death]:
        """The nodes that ended since the last call (restarted where allowed)."""
        out = []
        for name, proc in list(self.procs.items()):
            code = proc.popen.poll()
            if code is None or name in self.dead:
                continue
            again = name in self.restart and self.restarts.get(name, 0) < self.max_restarts
            if again:
                self.restarts[name] = self.restarts.get(name, 0) + 1
                self.start(name)
            else:
                self.dead.add(name)
            out.append(Death(name, code, again))
        return out

    def alive(self, name: str) -> bool:
        """True if node ``name`` is running."""
        p = self.procs.get(name)
        return p is not None and p.popen.poll() is None

    def pids(self) -> dict[str, int]:
        """The pid of every node process started (the current one after a restart)."""
        return {name: p.popen.pid for name, p in self.procs.items()}

    def stop_all(self, order: list[str]) -> dict[str, int]:
        """Stop every process (in ``order`` first, then the rest); their exit codes."""
        names = [n for n in order if n in self.procs]
        names += [n for n in self.procs if n not in names]
        return {n: self.procs[n].stop() for n in names}
