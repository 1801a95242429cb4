"""Build real bags for the bag tests: messages serialized by rosbags (an independent CDR
serializer), written with the project's :class:`rwbr_bag.writer.BagWriter`."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from rosbags.typesys import Stores, get_typestore

from msg_defs import TOPICS
from msg_defs.qos import to_yaml_dict
from rwbr_bag.writer import BagWriter

STORE = get_typestore(Stores.ROS2_JAZZY)
T = STORE.types


def stamp(ns: int):
    return T["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9)


def named(ns: int, fields: tuple[str, ...], values: dict[str, float]) -> bytes:
    """A ``sensor_msgs/JointState`` named vector, CDR."""
    msg = T["sensor_msgs/msg/JointState"](
        header=T["std_msgs/msg/Header"](stamp=stamp(ns), frame_id=""),
        name=list(fields),
        position=np.array([values.get(f, math.nan) for f in fields], dtype=np.float64),
        velocity=np.array([], dtype=np.float64),
        effort=np.array([], dtype=np.float64),
    )
    return bytes(STORE.serialize_cdr(msg, "sensor_msgs/msg/JointState"))


def imu(ns: int, i: int) -> bytes:
    """A ``sensor_msgs/Imu`` with ``angular_velocity.x = i``, CDR."""
    vec, quat = T["geometry_msgs/msg/Vector3"], T["geometry_msgs/msg/Quaternion"]
    cov = np.zeros(9, dtype=np.float64)
    m = T["sensor_msgs/msg/Imu"](
        header=T["std_msgs/msg/Header"](stamp=stamp(ns), frame_id="base_link"),
        orientation=quat(x=0.0, y=0.0, z=0.0, w=1.0),
        orientation_covariance=cov,
        angular_velocity=vec(x=float(i), y=0.0, z=0.0),
        angular_velocity_covariance=cov,
        linear_acceleration=vec(x=0.0, y=0.0, z=0.0),
        linear_acceleration_covariance=cov,
    )
    return bytes(STORE.serialize_cdr(m, "sensor_msgs/msg/Imu"))


def bag_writer(path: Path, **kw: object) -> BagWriter:
    """A BagWriter with every msg_defs topic declared."""
    w = BagWriter(path, **kw)  # type: ignore[arg-type]
    for t in TOPICS:
        w.add_topic(t.name, t.type, [to_yaml_dict(t.qos)])
    return w
