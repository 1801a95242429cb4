"""``hil_bridge``: replaces plant_sim for a real robot, over UDP (format: rwbr_sim.hil_protocol).

Receives the robot's state packets on ``listen_host:listen_port`` (a reader thread), rejects and
counts malformed, non-finite, out-of-order and stale ones, and publishes the accepted state as
sensor_msgs/Imu and sensor_msgs/JointState exactly like plant_sim (stamp: ROS time of receipt).
Every wheel torque command is validated and sent to ``robot_host:robot_port`` carrying the robot
time of the state it was computed from; a command for a state older than ``cmd_timeout`` is not
forwarded. The robot itself must drop to zero torque when commands stop (the fake robot of the
tests does, after 0.1 s). The controller and learner nodes run unchanged.
"""

from __future__ import annotations

import socket
import sys
import threading
from collections import Counter, OrderedDict
from collections.abc import Sequence
from typing import Any

from rclpy.node import Node
from sensor_msgs.msg import Imu, JointState

from msg_defs import DEFAULT_NAMESPACE, IMU, WHEEL_EFFORT_CMD, WHEEL_STATE
from msg_defs.conversions import RejectedMessage, effort_from_msg, imu_msg, wheel_state_msg
from msg_defs.diagnostics import OK, WARN, status_msg
from msg_defs.qos import to_rclpy
from rwbr_common.loop_stats import LoopStats
from rwbr_common.ros_node import create_diagnostics, monotonic, run_node
from rwbr_common.ros_params import BoundParams
from rwbr_sim.hil_params import HIL_SCHEMA
from rwbr_sim.hil_protocol import (
    BadPacket,
    CommandPacket,
    Receiver,
    pack_command,
    unpack_state,
)


class HilBridge(Node):
    """UDP <-> ROS adapter."""

    def __init__(self, **kwargs: Any) -> None:
        kwargs.setdefault("namespace", DEFAULT_NAMESPACE)
        super().__init__("hil_bridge", **kwargs)
        self.params = BoundParams(self, HIL_SCHEMA, None, frozen=tuple(HIL_SCHEMA.scalars))
        cfg = self.params.config
        self.counts: Counter[str] = Counter()
        self.stats = LoopStats(0.005)
        self.rx = Receiver(round(cfg["state_timeout"] * 1e9))
        self.robot_time: OrderedDict[int, tuple[int, float]] = OrderedDict()  # stamp -> robot t
        self.cmd_seq = 0
        self.lock = threading.Lock()
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind((cfg["listen_host"], cfg["listen_port"]))
        self.sock.settimeout(0.1)
        self.robot = (cfg["robot_host"], cfg["robot_port"])
        self.pub_imu = self.create_publisher(Imu, IMU.relative, to_rclpy(IMU.qos))
        self.pub_wheel = self.create_publisher(
            JointState, WHEEL_STATE.relative, to_rclpy(WHEEL_STATE.qos)
        )
        self.create_subscription(
            JointState, WHEEL_EFFORT_CMD.relative, self._on_cmd, to_rclpy(WHEEL_EFFORT_CMD.qos)
        )
        create_diagnostics(self, 1.0 / cfg["diagnostics_hz"], self._diagnostics)
        self._stop = threading.Event()
        self.thread = threading.Thread(target=self._read_loop, daemon=True)
        self.thread.start()

    def _read_loop(self) -> None:
        while not self._stop.is_set():
            try:
                data, _ = self.sock.recvfrom(2048)
            except TimeoutError:
                continue
            except OSError:
                return
            self.handle_datagram(data, self.get_clock().now().nanoseconds)

    def handle_datagram(self, data: bytes, rx_ns: int) -> bool:
        """Validate one state datagram and publish it; False (counted) if rejected."""
        try:
            p = unpack_state(data)
            self.rx.accept(p.seq, p.t_ns, rx_ns)
        except BadPacket as exc:
            self.counts["state_rejected"] += 1
            self.counts[f"state_rejected_{exc.reason}"] += 1
            return False
        self.counts["state_received"] += 1
        self.stats.tick(monotonic())
        with self.lock:
            self.robot_time[rx_ns] = (p.t_ns, monotonic())
            while len(self.robot_time) > 64:
                self.robot_time.popitem(last=False)
        self.pub_imu.publish(imu_msg(rx_ns, p.phi, p.phi_dot))
        self.pub_wheel.publish(wheel_state_msg(rx_ns, p.theta, p.theta_dot, p.tau_applied))
        return True

    def _on_cmd(self, msg: JointState) -> None:
        try:
            cmd = effort_from_msg(msg)
        except RejectedMessage as exc:
            self.counts[f"cmd_rejected_{exc.reason}"] += 1
            return
        with self.lock:
            entry = self.robot_time.get(cmd.stamp_ns)
        if entry is None:
            self.counts["cmd_rejected_unknown_state"] += 1
            return
        robot_t, rx_wall = entry
        age = monotonic() - rx_wall
        if age > self.params.config["cmd_timeout"]:
            self.counts["cmd_rejected_stale"] += 1
            return
        self.stats.latency(age)
        self.cmd_seq += 1
        self.sock.sendto(pack_command(CommandPacket(self.cmd_seq, robot_t, cmd.tau)), self.robot)
        self.counts["cmd_sent"] += 1

    def _diagnostics(self) -> list[Any]:
        values: dict[str, object] = dict(self.stats.summary())
        values.update(sorted(self.counts.items()))
        bad = self.counts["state_rejected"]
        level = WARN if bad else OK
        return [status_msg("hil_bridge: udp", level, f"{bad} packets rejected", values)]

    def shutdown(self) -> None:
        """Stop the reader thread and close the socket."""
        self._stop.set()
        self.thread.join(timeout=1.0)
        self.sock.close()


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``hil_bridge``."""
    return run_node(HilBridge, HIL_SCHEMA, __doc__ or "", argv)


if __name__ == "__main__":
    sys.exit(main())
