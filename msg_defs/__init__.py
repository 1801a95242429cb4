"""The one contract of the rwbr graph: topic names, message types, QoS and conversions.

Every node, the recorder, the replay tool and the hardware bridge import names, types and QoS from
here, never spell them themselves. Only message types of ROS 2 common_interfaces are used, so any
ROS 2 install and any bag tool (rosbag2, rosbags, mcap-ros2-support) decodes what rwbr publishes.
"""

from msg_defs.topics import (
    CLOCK,
    CONTROL_TELEMETRY,
    DEFAULT_NAMESPACE,
    DIAGNOSTICS,
    GAIN_CORRECTION,
    IMU,
    LEARNER_TELEMETRY,
    SIM_TELEMETRY,
    TOPICS,
    WHEEL_EFFORT_CMD,
    WHEEL_STATE,
    QosSpec,
    TopicSpec,
    clock_topic,
    topic_by_name,
)

__all__ = [
    "CLOCK",
    "CONTROL_TELEMETRY",
    "DEFAULT_NAMESPACE",
    "DIAGNOSTICS",
    "GAIN_CORRECTION",
    "IMU",
    "LEARNER_TELEMETRY",
    "SIM_TELEMETRY",
    "TOPICS",
    "WHEEL_EFFORT_CMD",
    "WHEEL_STATE",
    "QosSpec",
    "TopicSpec",
    "clock_topic",
    "topic_by_name",
]
