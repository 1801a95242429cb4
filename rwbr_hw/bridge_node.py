"""``hil_bridge``: the graph's side of a real robot, over a signed MAVLink 2 link on UDP.

Receives the board's frames on ``listen_host:listen_port`` (a reader thread) and checks each
datagram: source address (``robot_host:robot_port``), MAVLink 2 framing and CRC, signature and
replay (rwbr_hw.link), system id, physically possible values (``limits.*``) and the board's
session: boot id, ordering, staleness, re-sync after a reboot or a clock step (rwbr_hw.session).
Every refusal is counted (``rx_rejected_<reason>`` in /diagnostics) and nothing refused is
published. An accepted state is published as sensor_msgs/Imu and JointState exactly like
plant_sim (stamp: ROS time of receipt), and the robot's reported state as the robot telemetry on
/rwbr/sim/telemetry (t, phi, ..., fell, V_c_state) so that ``rwbr up`` and the recorder work
unchanged.

Split ``plant``: every wheel torque command (from tsmc_controller) is validated and sent to the
board with the board time of the state it was computed from; a command for a state older than
``cmd_timeout``, or while the link is lost, is not sent (the board's watchdog then zeroes the
torque). One writer per command path: while more than one publisher is matched on
``wheel/effort_cmd`` (or, controller split, on ``learner/kappa``) nothing of that topic is
forwarded (``*_rejected_second_writer``) and /diagnostics says ERROR naming the writers: DDS
without SROS2 cannot tell whose message is whose, and a command the robot cannot attribute is
not sent (docs/nodes.md, "What the graph trusts"). Split ``controller``: the board runs the TSMC;
its control telemetry is published on /rwbr/control/telemetry (the contract of tsmc_controller)
and every gain correction of /rwbr/learner/kappa is forwarded with its stamp in board time (the
board applies it only while valid).

No valid state for ``link_timeout``: the link is lost -- logged, counted, /diagnostics at once
with level ERROR; it is back with the next valid state. A failed ``sendto`` is counted and logged
(the bridge keeps running). Every parameter (ports, hosts, key file) is checked at start: a bad
one is one line on stderr and exit code 2.
"""

from __future__ import annotations

import random
import socket
import sys
import threading
import time
from collections.abc import Sequence
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Vector3Stamped
from rclpy.node import Node
from sensor_msgs.msg import Imu, JointState

from msg_defs import (
    CONTROL_TELEMETRY,
    DEFAULT_NAMESPACE,
    DIAGNOSTICS,
    GAIN_CORRECTION,
    IMU,
    SIM_TELEMETRY,
    WHEEL_EFFORT_CMD,
    WHEEL_STATE,
)
from msg_defs.conversions import (
    RejectedMessage,
    effort_from_msg,
    imu_msg,
    kappa_from_msg,
    named_vector_msg,
    time_to_ns,
    wheel_state_msg,
)
from msg_defs.diagnostics import ERROR, OK, WARN, diagnostic_array_msg, status_msg
from msg_defs.fields import CONTROL_FIELDS, SIM_FIELDS
from msg_defs.qos import to_rclpy
from rwbr_common.counts import Counts
from rwbr_common.loop_stats import LoopStats
from rwbr_common.ros_node import (
    WriterWatch,
    create_diagnostics,
    monotonic,
    run_node,
    steady_clock,
)
from rwbr_common.ros_params import BoundParams, StartupError
from rwbr_hw.bridge_core import BoardRecords, LinkEvent, LinkHealth, RobotRecords, StateSample
from rwbr_hw.bridge_params import HIL_SCHEMA, resolve_host
from rwbr_hw.keyfile import load_key
from rwbr_hw.link import (
    BOARD_COMPONENT,
    BOARD_SYSTEM,
    BRIDGE_COMPONENT,
    BRIDGE_SYSTEM,
    ROLE_BRIDGE,
    SPLITS,
    LinkRx,
    LinkTx,
)
from rwbr_hw.receiver import STATE, TELEMETRY, BoardReceiver
from rwbr_hw.session import SessionTracker


class HilBridge(Node):
    """MAVLink 2 (UDP) <-> ROS adapter around the link (LinkRx, LinkTx, SessionTracker,
    BoardReceiver) and the bridge's core (rwbr_hw.bridge_core).

    Threads: the reader thread (:meth:`_read_loop`) alone checks datagrams, owns the session
    tracker and the records, and publishes the states and telemetry; the executor runs the
    command and correction callbacks, the heartbeat, the link watchdog and diagnostics. They
    share only :class:`LinkHealth` and :class:`Counts` (each locked inside), the link's
    transmitter (under ``tx_lock``: both send) and the last command's torque (one float).
    """

    def __init__(self, **kwargs: Any) -> None:
        kwargs.setdefault("namespace", DEFAULT_NAMESPACE)
        super().__init__("hil_bridge", **kwargs)
        self.params = BoundParams(self, HIL_SCHEMA, None, frozen=tuple(HIL_SCHEMA.defaults()))
        cfg = self.params.config
        self.split = cfg["split"]
        key = None
        if cfg["key_file"]:
            key = load_key(cfg["key_file"])  # KeyFileError (a ValueError): exit 2
        elif not cfg["allow_unsigned"]:
            raise StartupError(
                "no key_file: give key_file:=PATH (make one with `rwbr hw keygen PATH`) "
                "or allow_unsigned:=true for an unsigned link"
            )
        self.signed = key is not None
        self.robot = (resolve_host("robot_host", cfg["robot_host"]), cfg["robot_port"])
        listen = (resolve_host("listen_host", cfg["listen_host"]), cfg["listen_port"])
        self.rx = LinkRx(
            key,
            BOARD_SYSTEM,
            BOARD_COMPONENT,
            allow_unsigned=key is None,
            max_ahead_s=cfg["max_sign_ahead"],
        )
        self.boot_id = random.getrandbits(32)
        # one link id across restarts: a restarted bridge signs on in the board's stream of
        # the last one (its wall clock has moved on), so the board's streams never run out
        self.tx = LinkTx(BRIDGE_SYSTEM, BRIDGE_COMPONENT, key, link_id=cfg["link_id"])
        self.tracker = SessionTracker(
            state_timeout_s=cfg["state_timeout"],
            max_lead_s=cfg["max_lead"],
            confirm=cfg["confirm"],
        )
        self.limits = cfg["limits"]
        self.receiver = BoardReceiver(
            self.rx,
            self.tracker,
            self.limits,
            self.robot,
            cfg["check_source_port"],
            telemetry=self.split == "controller",
        )
        self.counts = Counts()
        self._rejected_reported = 0  # rx_rejected (syncing aside) at the last report
        self._board_reported = (0, 0, 0)  # board accepted, board heartbeats, frames sent then
        self.stats = LoopStats(0.005)
        self.tx_lock = threading.Lock()
        self.t0_mono = monotonic()
        self.health = LinkHealth()
        self.last_send_error = ""
        self.robot_records = RobotRecords(
            cfg["q_diag"], cfg["fall_angle"], cfg["telemetry_hz"], cfg["motor"]
        )
        self.board_records = BoardRecords()

        try:
            self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            self.sock.bind(listen)
        except OSError as exc:
            raise StartupError(
                f"cannot listen on {listen[0]}:{listen[1]}: {exc.strerror or exc}"
            ) from None
        self.sock.settimeout(0.1)
        self.pub_imu = self.create_publisher(Imu, IMU.relative, to_rclpy(IMU.qos))
        self.pub_wheel = self.create_publisher(
            JointState, WHEEL_STATE.relative, to_rclpy(WHEEL_STATE.qos)
        )
        self.pub_robot = self.create_publisher(
            JointState, SIM_TELEMETRY.relative, to_rclpy(SIM_TELEMETRY.qos)
        )
        self.pub_diag_now = self.create_publisher(
            DiagnosticArray, DIAGNOSTICS.name, to_rclpy(DIAGNOSTICS.qos)
        )
        if self.split == "plant":
            sub = self.create_subscription(
                JointState, WHEEL_EFFORT_CMD.relative, self._on_cmd, to_rclpy(WHEEL_EFFORT_CMD.qos)
            )
        else:
            self.pub_ctrl = self.create_publisher(
                JointState, CONTROL_TELEMETRY.relative, to_rclpy(CONTROL_TELEMETRY.qos)
            )
            sub = self.create_subscription(
                Vector3Stamped,
                GAIN_CORRECTION.relative,
                self._on_kappa,
                to_rclpy(GAIN_CORRECTION.qos),
            )
        self.writers = WriterWatch(self, sub)  # the one input the board acts on
        create_diagnostics(self, 1.0 / cfg["diagnostics_hz"], self._diagnostics)
        self.create_timer(1.0 / cfg["heartbeat_hz"], self._heartbeat, clock=steady_clock())
        self.create_timer(0.005, self._check_link, clock=steady_clock())
        self.get_logger().info(
            f"split {self.split}, {'signed' if self.signed else 'UNSIGNED'} link, listening on "
            f"{listen[0]}:{listen[1]}, board at {self.robot[0]}:{self.robot[1]}"
        )
        self._stop = threading.Event()
        self.thread = threading.Thread(target=self._read_loop, daemon=True)
        self.thread.start()

    # --- receiving ----------------------------------------------------------------------------

    def _read_loop(self) -> None:
        while not self._stop.is_set():
            try:
                data, addr = self.sock.recvfrom(2048)
            except TimeoutError:
                continue
            except OSError:
                if self._stop.is_set():
                    return
                self.counts.add("rx_socket_errors")
                time.sleep(0.01)
                continue
            try:
                self.handle_datagram(data, addr, self.get_clock().now().nanoseconds)
            except Exception as exc:
                self._reject("internal", f"{type(exc).__name__}: {exc}")

    @property
    def link_up(self) -> bool:
        """True while valid states arrive (LinkHealth)."""
        return self.health.link_up

    def _reject(self, reason: str, detail: str = "") -> bool:
        self.counts.reject("rx", reason)
        if reason == "internal":
            self.get_logger().error(f"datagram handling failed: {detail}")
        return False

    def handle_datagram(self, data: bytes, addr: tuple[str, int], rx_ns: int) -> bool:
        """Check one datagram (rwbr_hw.receiver) and publish what it carries; False (counted)
        if refused."""
        self.counts.add("rx_datagrams")
        old_boot = self.tracker.boot_id
        r = self.receiver.accept(data, addr, rx_ns)
        if not r.accepted:
            coming = r.kind == STATE and r.reason in ("other_boot", "clock_step", "syncing")
            self.health.refused(rx_ns, coming)
            return self._reject(r.reason)
        with self.tx_lock:
            self.tx.observe_timestamp(r.sign_ts)
        if r.kind == STATE:
            if r.first_of_session:
                self._on_resync(old_boot, r.msg.boot_id, rx_ns)
            self._on_state(r.msg, rx_ns, old_boot)
        elif r.kind == TELEMETRY:
            self._on_board_telemetry(r.msg, rx_ns)
        else:
            self._on_board_heartbeat(r.msg)
        return True

    def _on_state(self, m: Any, rx_ns: int, old_boot: int | None) -> None:
        self.counts.add("state_received")
        mono = monotonic()
        self.stats.tick(mono)
        lost = self.health.state(rx_ns, m.boot_id, m.t_us, mono)
        if lost and old_boot is not None:
            self._event(self.health.restored(rx_ns))
        # the wheel first, as plant_sim does (a controller with a real motor needs both)
        self.pub_wheel.publish(wheel_state_msg(rx_ns, m.theta, m.theta_dot, m.tau_applied))
        self.pub_imu.publish(imu_msg(rx_ns, m.phi, m.phi_dot))
        values = self.robot_records.on_state(m, self.counts)
        if values is not None:
            self.pub_robot.publish(named_vector_msg(rx_ns, SIM_FIELDS, values))

    def _on_resync(self, old_boot: int | None, boot: int, rx_ns: int) -> None:
        ev = self._event(self.health.resynced(old_boot, rx_ns))
        if old_boot is None:
            return
        self.counts.add("resyncs")
        self.robot_records.new_session()
        self.board_records.new_session()
        self._heartbeat()  # the rebooted board learns at once that the PC is there
        self.get_logger().warn(
            f"board session {old_boot:#010x} -> {boot:#010x} (reboot or clock step, "
            f"by {self.receiver.tracker.last_resync_rule}): re-synced "
            f"{ev.figure * 1e3:.1f} ms after its first sample, "
            f"{self.health.last_resync_gap * 1e3:.1f} ms without state"
        )

    def _on_board_telemetry(self, m: Any, rx_ns: int) -> None:
        self.counts.add("telemetry_received")
        self.health.board_telemetry(rx_ns, m.boot_id, m.t_us, monotonic())
        self.robot_records.tau_cmd = m.tau_cmd  # the board's law, before its motor's envelope
        values = self.board_records.on_telemetry(
            m, rx_ns, self.counts["kappa_rejected"], self.counts["rx_rejected"]
        )
        self.pub_ctrl.publish(named_vector_msg(rx_ns, CONTROL_FIELDS, values))

    def _on_board_heartbeat(self, m: Any) -> None:
        if m.boot_id != self.tracker.boot_id:
            self.counts.add("board_boot_announced")  # a new session: its states confirm it
            return
        self.counts.add("board_heartbeats")
        self.counts.set("board_rx_rejected", m.rx_rejected)
        self.counts.set("board_rx_accepted", m.rx_accepted)
        if m.split >= len(SPLITS) or SPLITS[m.split] != self.split:
            self.counts.add("board_split_mismatch")

    # --- sending ------------------------------------------------------------------------------

    def _send(self, msg: Any) -> bool:
        try:
            with self.tx_lock:  # the reader thread sends too (a heartbeat on re-sync)
                self.sock.sendto(self.tx.pack(msg), self.robot)
        except OSError as exc:
            self.counts.add("send_errors")
            text = exc.strerror or str(exc)
            if text != self.last_send_error:  # log each new kind of error once
                self.last_send_error = text
                self.get_logger().error(f"sendto {self.robot[0]}:{self.robot[1]} failed: {text}")
            return False
        self.counts.add("frames_sent")
        return True

    def _one_writer(self, what: str) -> bool:
        """False (counted) while more than one publisher is matched on the input topic."""
        if self.writers.count() > 1:
            self.counts.reject(what, "second_writer")
            return False
        return True

    def _lookup(self, stamp_ns: int, what: str) -> StateSample | None:
        if not self._one_writer(what):
            return None
        s, up = self.health.lookup(stamp_ns)
        if not up:
            self.counts.reject(what, "link_lost")
            return None
        if s is None or s.boot_id != self.tracker.boot_id:
            self.counts.reject(what, "unknown_state")
            return None
        return s

    def _on_cmd(self, msg: JointState) -> None:
        try:
            cmd = effort_from_msg(msg, self.limits.max_abs_tau)
        except RejectedMessage as exc:
            self.counts.reject("cmd", exc.reason)
            return
        s = self._lookup(cmd.stamp_ns, "cmd")
        if s is None:
            return
        age = monotonic() - s.rx_mono
        if age > self.params.config["cmd_timeout"]:
            self.counts.reject("cmd", "stale")
            return
        self.stats.latency(age)
        self.robot_records.tau_cmd = cmd.tau
        if self._send(self.tx.encoder.rwbr_torque_cmd_encode(s.t_us, s.boot_id, cmd.tau)):
            self.counts.add("cmd_sent")

    def _on_kappa(self, msg: Vector3Stamped) -> None:
        cfg = self.params.config
        b = cfg["bounds"]
        try:
            k = kappa_from_msg(msg, b.k_min, b.k_max, cfg["max_kappa_horizon"])
        except RejectedMessage as exc:
            self.counts.reject("kappa", exc.reason)
            return
        s = self._lookup(time_to_ns(msg.header.stamp), "kappa")
        if s is None:
            return
        m = self.tx.encoder.rwbr_kappa_encode(s.t_us, s.boot_id, k.d_alpha1, k.d_beta1, k.horizon_s)
        if self._send(m):
            self.counts.add("kappa_sent")

    def _heartbeat(self) -> None:
        t_us = round((monotonic() - self.t0_mono) * 1e6)
        accepted = self.counts["state_received"] + self.counts["telemetry_received"]
        m = self.tx.encoder.rwbr_link_heartbeat_encode(
            t_us,
            self.boot_id,
            accepted,
            self.counts["rx_rejected"],
            ROLE_BRIDGE,
            SPLITS.index(self.split),
        )
        self._send(m)

    # --- link health --------------------------------------------------------------------------

    def _event(self, ev: LinkEvent) -> LinkEvent:
        self.counts.add(f"event_{ev.kind}")
        return ev

    def _check_link(self) -> None:
        now = self.get_clock().now().nanoseconds
        ev = self.health.check(now, monotonic(), self.params.config["link_timeout"])
        if ev is None:
            return
        self.counts.add("link_lost")
        self._event(ev)
        self.get_logger().error(
            f"link lost: no valid state from {self.robot[0]}:{self.robot[1]} for "
            f"{ev.figure * 1e3:.0f} ms; commands stop"
        )
        statuses = self._diagnostics()
        for st in statuses:  # tagged with the graph, as create_diagnostics does
            st.hardware_id = self.get_namespace().strip("/")
        self.pub_diag_now.publish(diagnostic_array_msg(now, statuses))

    def _diagnostics(self) -> list[Any]:
        t = self.tracker
        link = self.health.figures()
        c = self.counts.snapshot()
        values: dict[str, object] = {
            "link_up": link["link_up"],
            "signed": self.signed,
            "split": self.split,
            "board_boot_id": f"{t.boot_id:#010x}" if t.boot_id is not None else "none",
            "frames_missing": t.frames_missing,
            "frames_late": t.frames_late,
            "frames_lost": t.frames_lost,
            "last_link_lost_delay_s": link["last_link_lost_delay_s"],
            "last_resync_gap_s": link["last_resync_gap_s"],
            "last_resync_delay_s": link["last_resync_delay_s"],
        }
        values.update(self.stats.summary())
        values.update(sorted(c.items()))
        values["events"] = link["events"]
        writers = self.writers.names()
        values["writers"] = ",".join(writers)
        total = c["rx_rejected"]
        # the first states of a session are refused as "syncing" until confirmed: not a fault
        bad = total - c["rx_rejected_syncing"]
        new_bad, self._rejected_reported = bad - self._rejected_reported, bad
        topic = "wheel/effort_cmd" if self.split == "plant" else "learner/kappa"
        # the board's own heartbeats say whether it takes our frames (a link up one way only)
        board = (c["board_rx_accepted"], c["board_heartbeats"], c["frames_sent"])
        seen = [now - then for now, then in zip(board, self._board_reported, strict=True)]
        self._board_reported = board
        deaf = seen[1] > 0 and seen[2] > 0 and seen[0] == 0
        if len(writers) > 1:
            level, text = ERROR, f"{len(writers)} writers on {topic}: {writers}; not forwarded"
        elif not link["link_up"]:
            level, text = ERROR, "link lost" if t.boot_id is not None else "waiting for the board"
        elif deaf:
            level, text = (
                ERROR,
                f"the board takes none of our frames ({c['board_rx_rejected']} refused)",
            )
        elif c["send_errors"]:
            level, text = WARN, f"{c['send_errors']} send errors"
        elif new_bad:
            level, text = WARN, f"link up, {new_bad} datagrams rejected since the last report"
        else:
            level, text = OK, f"link up, {total} datagrams rejected in all"
        return [status_msg("hil_bridge: link", level, text, values)]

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
