"""Turn the plain-data QoS of ``msg_defs.topics`` into rclpy profiles (imports rclpy lazily)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from msg_defs.topics import QosSpec

if TYPE_CHECKING:  # pragma: no cover
    from rclpy.qos import QoSProfile


def to_rclpy(spec: QosSpec, depth: int | None = None) -> QoSProfile:
    """Return an rclpy QoSProfile for ``spec``; ``depth`` overrides the history depth."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(
        reliability={
            "reliable": ReliabilityPolicy.RELIABLE,
            "best_effort": ReliabilityPolicy.BEST_EFFORT,
        }[spec.reliability],
        durability={
            "volatile": DurabilityPolicy.VOLATILE,
            "transient_local": DurabilityPolicy.TRANSIENT_LOCAL,
        }[spec.durability],
        history={"keep_last": HistoryPolicy.KEEP_LAST, "keep_all": HistoryPolicy.KEEP_ALL}[
            spec.history
        ],
        depth=spec.depth if depth is None else depth,
    )


def to_yaml_dict(spec: QosSpec) -> dict[str, object]:
    """The QoS as rosbag2 writes it into ``offered_qos_profiles`` (Jazzy field names)."""
    never = {"sec": 9223372036, "nsec": 854775807}
    return {
        "history": spec.history,
        "depth": spec.depth,
        "reliability": spec.reliability,
        "durability": spec.durability,
        "deadline": dict(never),
        "lifespan": dict(never),
        "liveliness": "automatic",
        "liveliness_lease_duration": dict(never),
        "avoid_ros_namespace_conventions": False,
    }
