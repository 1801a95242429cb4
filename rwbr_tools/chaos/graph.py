"""The rwbr graph split over the two hosts of rwbr_tools.chaos.netns, in real time.

robot: plant_sim, tsmc_controller, recorder (and the imu_relay shim where a scenario needs it);
pc: learner. Each node is the real node process that ``rwbr up`` starts (same command line,
rwbr_tools.up.options), prefixed with ``ip netns exec`` and given its side's DDS environment;
every node is supervised (rwbr_tools.up.processes.Supervisor). This process (the harness) runs
on the robot side and follows the graph with a :class:`ChaosProbe`.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rwbr_tools.chaos.netns import TwoHosts
from rwbr_tools.chaos.probe import ChaosProbe
from rwbr_tools.up.options import UpOptions, graph_remaps, node_command, node_params
from rwbr_tools.up.processes import Proc, Supervisor, ros_environment, start_proc
from rwbr_tools.up.run import STOP_ORDER, _graph_ready

#: the side each node runs on
SIDE = {
    "plant_sim": "robot",
    "tsmc_controller": "robot",
    "recorder": "robot",
    "imu_relay": "robot",
    "learner": "pc",
}
RELAY_MODULE = "rwbr_tools.chaos.relay"


@dataclass
class TwoHostGraph:
    """One run of the graph across the two hosts (``start`` ... ``stop``)."""

    hosts: TwoHosts
    opts: UpOptions
    log_dir: Path
    probe: ChaosProbe
    relay: bool = False  # plant_sim publishes imu_raw, the relay forwards it to imu
    events: list[dict[str, Any]] = field(default_factory=list)
    sup: Supervisor | None = None

    def _start(self, name: str) -> Proc:
        side = SIDE[name]
        if name == "imu_relay":
            argv = [sys.executable, "-m", RELAY_MODULE, "--ros-args", *graph_remaps(self.opts)]
        else:
            argv = node_command(name, self.opts, node_params(self.opts, self.log_dir))
            if name == "plant_sim" and self.relay:
                argv += ["-r", "imu:=imu_raw"]
        env = self.hosts.env(side, ros_environment(self.opts.domain_id, self.log_dir))
        return start_proc(name, [*self.hosts.exec_prefix(side), *argv], env, self.log_dir)

    def start(self, timeout: float = 60.0) -> None:
        """Start every node, wait until the graph has matched across the link, start the plant."""
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.sup = Supervisor(self._start, restart=self.opts.restart)
        self.sup.start("tsmc_controller")
        self.sup.start("learner")
        if self.opts.record is not None:
            self.sup.start("recorder")
        if self.relay:
            self.sup.start("imu_relay")
        mon = self.probe
        mon.wait_for(lambda: _graph_ready(mon, self.sup), timeout, "the graph across the link")
        self.sup.start("plant_sim")

    def spin(self, seconds: float) -> None:
        """Follow the graph for ``seconds`` (supervising: deaths are recorded as events)."""
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.probe.spin(min(0.05, max(0.0, end - time.monotonic())))
            self.supervise()

    def spin_until(self, cond: Any, timeout: float) -> bool:
        """Follow the graph until ``cond()`` or ``timeout`` s; returns ``cond()``."""
        end = time.monotonic() + timeout
        while not cond() and time.monotonic() < end:
            self.probe.spin(0.05)
            self.supervise()
        return bool(cond())

    def supervise(self) -> None:
        assert self.sup is not None
        for d in self.sup.poll():
            action = "restarted" if d.restarted else "not restarted"
            self.events.append(
                {"wall_ns": time.time_ns(), "node": d.name, "how": d.how, "action": action}
            )

    def pid(self, name: str) -> int:
        assert self.sup is not None
        return self.sup.procs[name].popen.pid

    def alive(self, name: str) -> bool:
        return self.sup is not None and self.sup.alive(name)

    def log(self, name: str) -> str:
        path = self.log_dir / f"{name}.log"
        return path.read_text(errors="replace") if path.exists() else ""

    def stop(self) -> dict[str, int]:
        """Stop every node (recorder last); their exit codes."""
        if self.sup is None:
            return {}
        return self.sup.stop_all([*STOP_ORDER, "imu_relay"])
