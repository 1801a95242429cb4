"""``rwbr up``: the whole graph as separate processes (what ``ros2 launch`` would do).

Starts ``tsmc_controller`` and ``radp_learner`` (and the recorder with ``record``), waits until
they are discovered, then starts ``plant_sim``; a monitor node in this process follows the
telemetry, prints a live status line and, at the end, a summary. Every process is stopped
(SIGINT, then SIGKILL after a timeout) at the end of the episode, on a fall, or on Ctrl-C.

With ``speed != 1`` (or ``sim_time``) the graph runs on sim time: the simulator publishes /clock,
every node has use_sim_time, and the simulator runs in lockstep with the controller and the
learner (it waits for the command and the correction of each instant), which reproduces the
batch episode of ``rwbr_tools.episode`` exactly at any speed the machine can keep up with.
"""

from __future__ import annotations

import importlib.util
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

from msg_defs import CONTROL_TELEMETRY, DIAGNOSTICS, GAIN_CORRECTION, IMU, SIM_TELEMETRY
from rwbr_common.ros_params import ros_args
from rwbr_control.modes import MODES

REPO_ROOT = Path(__file__).resolve().parents[1]
#: module of each node executable (the names of setup.py's console scripts)
MODULES = {
    "plant_sim": "rwbr_sim.sim_node",
    "tsmc_controller": "rwbr_control.tsmc_node",
    "radp_learner": "rwbr_learner.learner_node",
    "recorder": "rwbr_bag.recorder_node",
}


@dataclass
class UpOptions:
    """Settings of one ``rwbr up`` run."""

    case: int = 1
    controller: str = "rs-tsmc"
    duration: float = 50.0
    speed: float = 1.0
    sim_time: bool = False
    control_hz: float = 50.0
    learner_hz: float = 25.0
    sim_rate: float = 0.0  # 0: 200 Hz in real time, control_hz on sim time
    rt_priority: int = 50  # SCHED_FIFO of plant_sim and tsmc_controller in real time (0: off)
    record: Path | None = None
    json_path: Path | None = None
    domain_id: int | None = None
    status: bool = True
    log_dir: Path | None = None
    params_files: list[Path] = field(default_factory=list)
    extra: dict[str, dict[str, Any]] = field(default_factory=dict)  # node -> {param: value}
    start_timeout: float = 30.0

    def __post_init__(self) -> None:
        if self.controller not in MODES:
            raise ValueError(f"controller must be one of {MODES}, got {self.controller!r}")
        if self.case not in (0, 1, 2):
            raise ValueError(f"case must be 0, 1 or 2, got {self.case!r}")
        if not (self.duration > 0 and math.isfinite(self.duration)):
            raise ValueError(f"duration must be > 0, got {self.duration!r}")
        if not (0 <= self.rt_priority <= 99):
            raise ValueError(f"rt_priority must be in 0..99, got {self.rt_priority!r}")
        if not (self.speed >= 0 and math.isfinite(self.speed)):
            raise ValueError(f"speed must be >= 0 (0: as fast as possible), got {self.speed!r}")

    @property
    def on_sim_time(self) -> bool:
        return self.sim_time or self.speed != 1.0


def node_params(opts: UpOptions) -> dict[str, dict[str, Any]]:
    """The ROS parameters ``rwbr up`` gives each node."""
    sim_t = opts.on_sim_time
    sim: dict[str, Any] = {
        "disturbance.case": opts.case,
        "duration": opts.duration,
        "rate_hz": opts.sim_rate or (opts.control_hz if sim_t else 200.0),
        "publish_clock": sim_t,
        # hold t = 0 until controller (+ recorder) and the monitor (+ recorder) have matched
        "wait_subscribers": 1 + (opts.record is not None),
        "wait_telemetry_subscribers": 1 + (opts.record is not None),
    }
    if sim_t:
        sim.update(
            speed=opts.speed,
            lockstep_period=1.0 / opts.control_hz,
            lockstep_learner_period=1.0 / opts.learner_hz,
            start_timeout=opts.start_timeout,
        )
    out = {
        "plant_sim": sim,
        "tsmc_controller": {"mode": opts.controller, "control_hz": opts.control_hz},
        "radp_learner": {"mode": opts.controller, "learner_hz": opts.learner_hz},
    }
    if not sim_t and opts.rt_priority > 0:
        # the loop of robot and board: keep it on time when other processes burst
        out["plant_sim"]["rt_priority"] = opts.rt_priority
        out["tsmc_controller"]["rt_priority"] = opts.rt_priority
    if sim_t:
        out["tsmc_controller"]["use_sim_time"] = True
        out["radp_learner"]["use_sim_time"] = True
    for node, extra in opts.extra.items():
        out.setdefault(node, {}).update(extra)
    return out


def node_argv(name: str, params: dict[str, Any], params_files: list[Path]) -> list[str]:
    """``python -m <module> --ros-args [--params-file F ...] -p k:=v ...`` for node ``name``."""
    argv = [sys.executable, "-m", MODULES[name], "--ros-args"]
    for f in params_files:
        argv += ["--params-file", str(f)]
    return argv + ros_args(params)


def ros_environment(domain_id: int | None, log_dir: Path) -> dict[str, str]:
    """The environment of the graph's processes."""
    env = dict(os.environ)
    if domain_id is not None:
        env["ROS_DOMAIN_ID"] = str(domain_id)
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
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


class Monitor:
    """An rclpy node in this process that follows sim, control and learner telemetry."""

    def __init__(self, domain_id: int | None, env: dict[str, str]) -> None:
        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray
        from rclpy.context import Context
        from rclpy.signals import SignalHandlerOptions
        from sensor_msgs.msg import JointState

        from msg_defs.qos import to_rclpy

        for k in ("ROS_AUTOMATIC_DISCOVERY_RANGE", "ROS_LOG_DIR"):
            os.environ.setdefault(k, env[k])
        self.context = Context()
        kw = {"domain_id": domain_id} if domain_id is not None else {}
        rclpy.init(context=self.context, signal_handler_options=SignalHandlerOptions.NO, **kw)
        self.node = rclpy.create_node(f"rwbr_up_monitor_{os.getpid()}", context=self.context)
        from rclpy.executors import SingleThreadedExecutor

        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.sim: dict[str, float] = {}
        self.ctrl: dict[str, float] = {}
        self.ctrl_hist: list[tuple[float, float, float]] = []  # t, V_c_effort, kappa_valid
        self.learner: dict[str, float] = {}
        self.diag: dict[str, dict[str, str]] = {}
        self.sim_first_wall: float | None = None
        n = self.node
        n.create_subscription(JointState, SIM_TELEMETRY.name, self._on_sim, 100)
        n.create_subscription(
            JointState, CONTROL_TELEMETRY.name, self._on_ctrl, to_rclpy(CONTROL_TELEMETRY.qos)
        )
        from msg_defs import LEARNER_TELEMETRY

        n.create_subscription(JointState, LEARNER_TELEMETRY.name, self._on_learner, 10)
        n.create_subscription(DiagnosticArray, DIAGNOSTICS.name, self._on_diag, 50)

    @staticmethod
    def _values(msg: Any) -> dict[str, float]:
        return {str(a): float(b) for a, b in zip(msg.name, msg.position, strict=False)}

    def _on_sim(self, msg: Any) -> None:
        self.sim = self._values(msg)
        if self.sim_first_wall is None:
            self.sim_first_wall = time.monotonic()

    def _on_ctrl(self, msg: Any) -> None:
        v = self._values(msg)
        self.ctrl = v
        self.ctrl_hist.append((v["t"], v.get("V_c_effort", math.nan), v["kappa_valid"]))

    def _on_learner(self, msg: Any) -> None:
        self.learner = self._values(msg)

    def _on_diag(self, msg: Any) -> None:
        for st in msg.status:
            self.diag[st.name] = {kv.key: kv.value for kv in st.values}

    def spin(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=max(0.0, min(0.05, end - time.monotonic())))

    def wait_for(self, cond: Any, timeout: float, what: str) -> None:
        end = time.monotonic() + timeout
        while not cond():
            if time.monotonic() > end:
                raise TimeoutError(f"timed out after {timeout:.0f} s waiting for {what}")
            self.executor.spin_once(timeout_sec=0.05)

    def close(self) -> None:
        import rclpy

        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def _num(s: str | None) -> float:
    try:
        return float(s) if s is not None else math.nan
    except ValueError:
        return math.nan


def summarize(opts: UpOptions, mon: Monitor, wall: float) -> dict[str, Any]:
    """The summary object of one run (``--json``)."""
    period = 1.0 / opts.control_hz
    hist = [h for h in mon.ctrl_hist if h[0] <= opts.duration - 0.5 * period + 1e-9]
    v_eff = hist[-1][1] if hist else math.nan
    v_state = mon.sim.get("V_c_state", math.nan)
    sim_t = mon.sim.get("t", math.nan)
    fell = bool(mon.sim.get("fell", 0.0) > 0.5)
    timing: dict[str, dict[str, float]] = {}
    counts: dict[str, dict[str, float]] = {}
    for name, vals in sorted(mon.diag.items()):
        node = name.split(":")[0]
        timing[node] = {
            k: _num(v)
            for k, v in vals.items()
            if k.endswith(("_ms", "_p50", "_p99", "_max"))
            or k in ("deadline_misses", "real_time_factor")
        }
        counts[node] = {
            k: _num(v)
            for k, v in vals.items()
            if "rejected" in k or "stale" in k or "timeouts" in k or k.endswith("_received")
        }
    kv = [h[2] for h in hist]
    return {
        "case": opts.case,
        "controller": opts.controller,
        "duration": opts.duration,
        "sim_time": opts.on_sim_time,
        "speed": opts.speed,
        "t_end": sim_t,
        "completed": bool(sim_t >= opts.duration - 1e-6),
        "V_c": v_state + v_eff,
        "V_c_state": v_state,
        "V_c_effort": v_eff,
        "V_c_controller": mon.ctrl.get("V_c", math.nan),
        "fell": fell,
        "kappa_valid_fraction": sum(kv) / len(kv) if kv else math.nan,
        "control_samples": len(hist),
        "learner_iterations": mon.learner.get("iteration", math.nan),
        "wall_time_s": wall,
        "real_time_factor": sim_t / wall if wall > 0 else math.nan,
        "timing": timing,
        "counts": counts,
    }


def status_line(opts: UpOptions, mon: Monitor, wall: float) -> str:
    s, c = mon.sim, mon.ctrl
    t = s.get("t", 0.0)
    v = s.get("V_c_state", math.nan) + c.get("V_c_effort", math.nan)
    kv = mon.ctrl_hist[-50:]
    frac = sum(h[2] for h in kv) / len(kv) if kv else math.nan
    return (
        f"t={t:7.2f}/{opts.duration:g} s  phi={s.get('phi', math.nan):+.4f} rad  "
        f"tau={c.get('tau', math.nan):+.4f} N m  V_c={v:.4f}  kappa_valid={frac:4.0%}  "
        f"fell={'YES' if s.get('fell', 0) > 0.5 else 'no'}  x{(t / wall if wall else 0):.2f}"
    )


def run_up(opts: UpOptions, out: TextIO = sys.stderr) -> dict[str, Any]:
    """Run the graph for one episode; returns the summary (also written to ``json_path``)."""
    log_dir = opts.log_dir or Path(tempfile.mkdtemp(prefix="rwbr_up_"))
    log_dir.mkdir(parents=True, exist_ok=True)
    env = ros_environment(opts.domain_id, log_dir)
    params = node_params(opts)
    procs: list[Proc] = []
    mon = Monitor(
        opts.domain_id
        if opts.domain_id is not None
        else (int(env["ROS_DOMAIN_ID"]) if "ROS_DOMAIN_ID" in env else None),
        env,
    )
    summary: dict[str, Any] = {}
    start = time.monotonic()

    def on_term(signum: int, frame: Any) -> None:
        raise KeyboardInterrupt

    old_term = signal.signal(signal.SIGTERM, on_term)
    interrupted = False
    try:
        for name in ("tsmc_controller", "radp_learner"):
            procs.append(
                start_proc(name, node_argv(name, params[name], opts.params_files), env, log_dir)
            )
        if opts.record is not None:
            if importlib.util.find_spec("rwbr_bag.recorder_node") is None:
                print("rwbr up: rwbr_bag is not available: not recording", file=out)
            else:
                argv = [sys.executable, "-m", MODULES["recorder"], "--output", str(opts.record)]
                if opts.on_sim_time:
                    argv += ["--ros-args", "-p", "use_sim_time:=true"]
                procs.append(start_proc("recorder", argv, env, log_dir))
        n = mon.node

        def ready() -> bool:
            for p in procs:
                if p.popen.poll() is not None:
                    raise RuntimeError(f"{p.name} exited early:\n{p.log.read_text()[-2000:]}")
            return (
                n.count_publishers(CONTROL_TELEMETRY.name) >= 1
                and n.count_subscribers(CONTROL_TELEMETRY.name) >= 2
                and n.count_publishers(GAIN_CORRECTION.name) >= 1
                and n.count_subscribers(IMU.name) >= 1
            )

        mon.wait_for(ready, opts.start_timeout, "the controller and the learner")
        sim = start_proc(
            "plant_sim",
            node_argv("plant_sim", params["plant_sim"], opts.params_files),
            env,
            log_dir,
        )
        procs.insert(0, sim)
        cpu0 = {p.name: (cpu_seconds(p.popen.pid), time.monotonic()) for p in procs}
        speed = opts.speed if opts.on_sim_time else 1.0
        wall_limit = opts.start_timeout + (opts.duration / speed if speed > 0 else 600.0) * 3 + 30
        last_status = 0.0
        tty = out.isatty() if hasattr(out, "isatty") else False
        t_start: float | None = None
        while True:
            mon.spin(0.05)
            now = time.monotonic()
            if t_start is None and mon.sim_first_wall is not None:
                t_start = mon.sim_first_wall
            wall = now - (t_start or now)
            if opts.status and now - last_status > 0.5:
                last_status = now
                line = status_line(opts, mon, wall)
                out.write(("\r" + line) if tty else (line + "\n"))
                out.flush()
            if mon.sim.get("t", -1.0) >= opts.duration - 1e-6:
                break
            if mon.sim.get("fell", 0.0) > 0.5:
                print("\nrwbr up: the robot fell", file=out)
                break
            if sim.popen.poll() is not None:
                print(f"\nrwbr up: plant_sim exited ({sim.popen.returncode})", file=out)
                break
            if now - start > wall_limit:
                print("\nrwbr up: wall-time limit reached", file=out)
                break
        mon.spin(0.3)  # the last telemetry of the controller
        wall = time.monotonic() - (t_start or start)
        summary = summarize(opts, mon, wall)
        summary["cpu_percent"] = {
            p.name: 100.0
            * (cpu_seconds(p.popen.pid) - cpu0[p.name][0])
            / (time.monotonic() - cpu0[p.name][1])
            for p in procs
        }
    except KeyboardInterrupt:
        interrupted = True
        print("\nrwbr up: interrupted, stopping", file=out)
        summary = summarize(opts, mon, time.monotonic() - start)
    finally:
        codes = {}
        for p in procs:  # sim first (no more commands needed), recorder last (drains)
            codes[p.name] = p.stop()
        mon.close()
        signal.signal(signal.SIGTERM, old_term)
        summary["exit_codes"] = codes
        summary["interrupted"] = interrupted
        summary["log_dir"] = str(log_dir)
    if opts.status:
        out.write("\n")
    if opts.json_path is not None:
        opts.json_path.parent.mkdir(parents=True, exist_ok=True)
        opts.json_path.write_text(json.dumps(summary, indent=2, default=str))
    return summary
