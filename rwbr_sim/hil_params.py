"""ROS parameters of ``hil_bridge`` (the UDP bridge to a real robot)."""

from __future__ import annotations

from rwbr_common.ros_params import (
    COMMON_SCALARS,
    NodeSchema,
    Scalar,
    positive,
)

HIL_SCHEMA = NodeSchema(
    node="hil_bridge",
    groups={},
    scalars={
        "robot_host": Scalar("127.0.0.1", "robot address for torque commands"),
        "robot_port": Scalar(47001, "robot UDP port for torque commands"),
        "listen_host": Scalar("127.0.0.1", "address to receive state packets on"),
        "listen_port": Scalar(47000, "UDP port to receive state packets on"),
        "state_timeout": Scalar(
            0.1,
            "s: a state packet older than this (robot clock) is stale",
            positive("state_timeout"),
        ),
        "cmd_timeout": Scalar(
            0.1, "s: commands older than this are not forwarded", positive("cmd_timeout")
        ),
        "poll_hz": Scalar(1000.0, "socket poll rate", positive("poll_hz")),
        **COMMON_SCALARS,
    },
)
