"""The monitor node of ``rwbr up``: follows sim, control and learner telemetry and diagnostics
from inside the ``rwbr up`` process."""

from __future__ import annotations

import math
import os
import time
from typing import Any

from msg_defs import (
    CONTROL_TELEMETRY,
    DEFAULT_NAMESPACE,
    DIAGNOSTICS,
    LEARNER_TELEMETRY,
    SIM_TELEMETRY,
)
from rwbr_common.dds_transport import KEYS as DDS_KEYS


class Monitor:
    """An rclpy node in this process that follows sim, control and learner telemetry."""

    def __init__(
        self, domain_id: int | None, env: dict[str, str], namespace: str = DEFAULT_NAMESPACE
    ) -> None:
        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray
        from rclpy.context import Context
        from rclpy.signals import SignalHandlerOptions
        from sensor_msgs.msg import JointState

        from msg_defs.qos import to_rclpy

        for k in ("ROS_LOG_DIR", *DDS_KEYS):  # this process's participant as the nodes' ones
            if k in env:
                os.environ[k] = env[k]
        self.context = Context()
        kw = {"domain_id": domain_id} if domain_id is not None else {}
        rclpy.init(context=self.context, signal_handler_options=SignalHandlerOptions.NO, **kw)
        self.namespace = namespace.strip("/")
        self.node = rclpy.create_node(
            f"rwbr_up_monitor_{os.getpid()}", namespace=self.namespace, context=self.context
        )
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
        n.create_subscription(JointState, SIM_TELEMETRY.relative, self._on_sim, 100)
        n.create_subscription(
            JointState, CONTROL_TELEMETRY.relative, self._on_ctrl, to_rclpy(CONTROL_TELEMETRY.qos)
        )
        n.create_subscription(JointState, LEARNER_TELEMETRY.relative, self._on_learner, 10)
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
            if st.hardware_id != self.namespace:  # another graph on this domain
                continue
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
