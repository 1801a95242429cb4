"""Helpers for tests that run real ROS 2 processes over DDS (generic, reusable by any node test).

- :func:`ros_env` makes an environment with its own ``ROS_DOMAIN_ID`` (100..231, locked against
  other test processes), ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` and ``ROS_LOG_DIR`` in a
  tmp dir.
- :func:`start_module` / :func:`start_script` start Python as a subprocess with that environment,
  output to log files; :meth:`RosProcess.stop` sends SIGINT, then SIGKILL after a timeout.
- :class:`GraphProbe` is an in-process rclpy context on the same domain, to wait for discovery
  (publisher / subscription counts) with a timeout instead of fixed sleeps.
- :class:`RosSession` bundles the three and stops every process it started on exit.
"""

from __future__ import annotations

import itertools
import os
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rwbr_common.dds_transport import KEYS as DDS_KEYS
from rwbr_common.dds_transport import localhost_udp

REPO_ROOT = Path(__file__).resolve().parents[2]
DOMAIN_FIRST, DOMAIN_COUNT = 100, 132  # 100..231 (Fast DDS's port mapping ends at 232)
DISCOVERY_TIMEOUT_S = 10.0
_counter = itertools.count()


_held_locks: list[tuple[int, Any]] = []


def pick_domain_id() -> int:
    """A ROS domain id in 100..231 that no other test process on this machine holds.

    Each id is claimed with an exclusive lock on ``<tmp>/rwbr_ros_domain_<id>.lock``, kept for
    the life of this process, so two test runs side by side (another checkout, a CI run) never
    share a domain; different for each call of this process.
    """
    import fcntl
    import tempfile

    start = (os.getpid() * 7 + next(_counter) * 13) % DOMAIN_COUNT
    for k in range(DOMAIN_COUNT):
        domain = DOMAIN_FIRST + (start + k) % DOMAIN_COUNT
        path = Path(tempfile.gettempdir()) / f"rwbr_ros_domain_{domain}.lock"
        fh = open(path, "a")  # noqa: SIM115 (held open: the lock lives as long as the process)
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            fh.close()
            continue
        _held_locks.append((domain, fh))
        return domain
    # all held (by us and others): reuse the one this process claimed longest ago
    domain, fh = _held_locks.pop(0)
    _held_locks.append((domain, fh))
    return domain


def ros_env(
    tmp_path: Path, domain_id: int | None = None, extra: dict[str, str] | None = None
) -> dict[str, str]:
    """A copy of the environment isolating ROS traffic and logs for one test."""
    env = dict(os.environ)
    log_dir = Path(tmp_path) / "ros_log"
    log_dir.mkdir(parents=True, exist_ok=True)
    env["ROS_DOMAIN_ID"] = str(pick_domain_id() if domain_id is None else domain_id)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env = localhost_udp(env)  # UDP on 127.0.0.1, not shared memory (rwbr_common.dds_transport)
    env["ROS_LOG_DIR"] = str(log_dir)
    env["PYTHONUNBUFFERED"] = "1"
    env.setdefault("AMENT_PREFIX_PATH", sys.prefix)
    env.setdefault("VIRTUAL_ENV", sys.prefix)
    paths = [str(REPO_ROOT), *[p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p]]
    env["PYTHONPATH"] = os.pathsep.join(dict.fromkeys(paths))
    env.pop("ROS_LOCALHOST_ONLY", None)
    env.update(extra or {})
    return env


def wait_until(
    condition: Callable[[], bool], timeout: float, period: float = 0.02, what: str = ""
) -> None:
    """Poll ``condition`` until it holds; raise TimeoutError after ``timeout`` seconds."""
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise TimeoutError(f"timed out after {timeout:.1f} s waiting for {what or condition}")
        time.sleep(period)


@dataclass
class RosProcess:
    """A Python subprocess with its output in log files."""

    name: str
    popen: subprocess.Popen[bytes]
    stdout_path: Path
    stderr_path: Path

    @property
    def pid(self) -> int:
        return self.popen.pid

    def running(self) -> bool:
        return self.popen.poll() is None

    def send_signal(self, signum: int) -> None:
        """Send ``signum`` if still running."""
        if self.running():
            self.popen.send_signal(signum)

    def wait(self, timeout: float) -> int:
        """Wait for exit; raise subprocess.TimeoutExpired after ``timeout``."""
        return self.popen.wait(timeout=timeout)

    def stop(self, timeout: float = 10.0, signum: int = signal.SIGINT) -> int:
        """``signum`` (SIGINT), then SIGKILL if not gone after ``timeout``; the exit code."""
        if self.running():
            self.popen.send_signal(signum)
            try:
                return self.popen.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                pass
        return self.kill()

    def kill(self) -> int:
        """SIGKILL (if running) and reap."""
        if self.running():
            self.popen.kill()
        return self.popen.wait(timeout=10.0)

    def output(self) -> str:
        """stdout and stderr so far, for assertion messages."""
        out = self.stdout_path.read_text(errors="replace") if self.stdout_path.exists() else ""
        err = self.stderr_path.read_text(errors="replace") if self.stderr_path.exists() else ""
        return f"--- {self.name} stdout ---\n{out}\n--- {self.name} stderr ---\n{err}"


def _start(
    name: str, argv: Sequence[str], env: dict[str, str], log_dir: Path, cwd: Path | None = None
) -> RosProcess:
    log_dir = Path(log_dir)
    log_dir.mkdir(parents=True, exist_ok=True)
    stem = f"{name}.{next(_counter)}"
    out_path, err_path = log_dir / f"{stem}.out", log_dir / f"{stem}.err"
    with open(out_path, "wb") as out, open(err_path, "wb") as err:
        popen = subprocess.Popen(
            list(argv), env=env, stdout=out, stderr=err, cwd=str(cwd or REPO_ROOT)
        )
    return RosProcess(name, popen, out_path, err_path)


def start_module(
    module: str, args: Sequence[str], env: dict[str, str], log_dir: Path, name: str | None = None
) -> RosProcess:
    """``python -m module args...`` with ``env``."""
    return _start(
        name or module.rsplit(".", 1)[-1], [sys.executable, "-m", module, *args], env, log_dir
    )


def start_script(
    script: str | Path,
    args: Sequence[str],
    env: dict[str, str],
    log_dir: Path,
    name: str | None = None,
) -> RosProcess:
    """``python script args...`` with ``env``."""
    return _start(name or Path(script).stem, [sys.executable, str(script), *args], env, log_dir)


class GraphProbe:
    """An rclpy context and node in this process, on the domain of ``env``, to watch the graph."""

    def __init__(self, env: dict[str, str], name: str = "test_graph_probe") -> None:
        import rclpy
        from rclpy.context import Context
        from rclpy.signals import SignalHandlerOptions

        keys = ("ROS_LOG_DIR", "ROS_DOMAIN_ID", *DDS_KEYS)
        saved = {k: os.environ.get(k) for k in keys}
        try:
            for k in keys:
                if k in env:
                    os.environ[k] = env[k]
                else:
                    os.environ.pop(k, None)
            self.context = Context()
            rclpy.init(
                context=self.context,
                domain_id=int(env["ROS_DOMAIN_ID"]),
                signal_handler_options=SignalHandlerOptions.NO,
            )
            self.node = rclpy.create_node(f"{name}_{os.getpid()}", context=self.context)
        finally:
            for k, v in saved.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v

    def count_publishers(self, topic: str) -> int:
        return self.node.count_publishers(topic)

    def count_subscribers(self, topic: str) -> int:
        return self.node.count_subscribers(topic)

    def wait_for_publishers(
        self, topic: str, count: int = 1, timeout: float = DISCOVERY_TIMEOUT_S
    ) -> None:
        """Wait until ``topic`` has at least ``count`` publishers."""
        wait_until(
            lambda: self.count_publishers(topic) >= count,
            timeout,
            what=f"{count} publisher(s) on {topic}",
        )

    def wait_for_subscribers(
        self, topic: str, count: int = 1, timeout: float = DISCOVERY_TIMEOUT_S
    ) -> None:
        """Wait until ``topic`` has at least ``count`` subscriptions."""
        wait_until(
            lambda: self.count_subscribers(topic) >= count,
            timeout,
            what=f"{count} subscription(s) on {topic}",
        )

    def close(self) -> None:
        import rclpy

        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


@dataclass
class RosSession:
    """One test's ROS world: environment, graph probe, and the processes it started."""

    tmp_path: Path
    env: dict[str, str] = field(default_factory=dict)
    processes: list[RosProcess] = field(default_factory=list)
    _probe: GraphProbe | None = None

    def __post_init__(self) -> None:
        if not self.env:
            self.env = ros_env(self.tmp_path)
        self.log_dir = Path(self.tmp_path) / "proc_logs"

    @property
    def probe(self) -> GraphProbe:
        if self._probe is None:
            self._probe = GraphProbe(self.env)
        return self._probe

    def start_module(self, module: str, args: Sequence[str], name: str | None = None) -> RosProcess:
        proc = start_module(module, args, self.env, self.log_dir, name)
        self.processes.append(proc)
        return proc

    def start_script(
        self, script: str | Path, args: Sequence[str], name: str | None = None
    ) -> RosProcess:
        proc = start_script(script, args, self.env, self.log_dir, name)
        self.processes.append(proc)
        return proc

    def __enter__(self) -> RosSession:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Stop every process still running (SIGINT, then SIGKILL), close the probe."""
        for proc in self.processes:
            if proc.running():
                proc.stop(timeout=5.0)
        if self._probe is not None:
            self._probe.close()
            self._probe = None
        fastdds_shm_clean()


@contextmanager
def ros_session(tmp_path: Path) -> Iterator[RosSession]:
    """``with ros_session(tmp_path) as ros:`` ... every process is stopped on exit."""
    session = RosSession(Path(tmp_path))
    try:
        yield session
    finally:
        session.close()


def fastdds_shm_clean() -> None:
    """Remove shared-memory segments of dead Fast DDS processes (if the tool is installed)."""
    tool = shutil.which("fastdds")
    if tool:
        subprocess.run([tool, "shm", "clean"], capture_output=True, timeout=10, check=False)


def json_arg(obj: Any) -> str:
    """Compact JSON for passing structured arguments to a subprocess."""
    import json

    return json.dumps(obj, separators=(",", ":"))
