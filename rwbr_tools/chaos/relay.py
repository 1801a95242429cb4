"""``imu_relay``: the fault-injection shim of ``rwbr chaos`` between plant_sim and the controller.

plant_sim publishes its IMU on ``imu_raw`` (``-r imu:=imu_raw``); the relay forwards each sample
to ``imu`` unchanged while its parameter ``fault`` is ``none``, forwards nothing while it is
``stall``, and forwards the sample with a NaN roll angle and rate while it is ``nan``. Each change
of ``fault`` prints one JSON line (``{"fault": ..., "wall_ns": ...}``) so the harness knows when
the fault began; a ``fault`` outside those three is refused with a reason.
"""

from __future__ import annotations

import json
import math
import sys
import time
from typing import Any

FAULTS = ("none", "stall", "nan")


def main(argv: list[str] | None = None) -> int:
    """Run the relay until SIGINT/SIGTERM."""
    import rclpy
    from rcl_interfaces.msg import SetParametersResult
    from rclpy.executors import ExternalShutdownException
    from sensor_msgs.msg import Imu

    from msg_defs import DEFAULT_NAMESPACE, IMU
    from msg_defs.qos import to_rclpy

    rclpy.init(args=sys.argv if argv is None else argv)
    node = rclpy.create_node("imu_relay", namespace=DEFAULT_NAMESPACE)
    node.declare_parameter("fault", "none")
    state = {"fault": "none"}

    def on_set(params: list[Any]) -> Any:
        for p in params:
            if p.name == "fault" and p.value not in FAULTS:
                return SetParametersResult(successful=False, reason=f"fault must be in {FAULTS}")
        for p in params:
            if p.name == "fault":
                state["fault"] = p.value
                print(json.dumps({"fault": p.value, "wall_ns": time.time_ns()}), flush=True)
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(on_set)
    qos = to_rclpy(IMU.qos)
    pub = node.create_publisher(Imu, IMU.relative, qos)

    def on_imu(msg: Imu) -> None:
        fault = state["fault"]
        if fault == "stall":
            return
        if fault == "nan":
            msg.orientation.x = math.nan
            msg.orientation.w = math.nan
            msg.angular_velocity.x = math.nan
        pub.publish(msg)

    node.create_subscription(Imu, f"{IMU.relative}_raw", on_imu, qos)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
