"""Loop-health diagnostics as diagnostic_msgs/DiagnosticArray (values are key/value strings)."""

from __future__ import annotations

import math
from collections.abc import Mapping

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from msg_defs.conversions import ns_to_time

OK, WARN, ERROR, STALE = (
    DiagnosticStatus.OK,
    DiagnosticStatus.WARN,
    DiagnosticStatus.ERROR,
    DiagnosticStatus.STALE,
)


def _fmt(v: object) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else str(v)
    return str(v)


def status_msg(
    name: str,
    level: int | bytes,
    message: str,
    values: Mapping[str, object],
    hardware_id: str = "rwbr",
) -> DiagnosticStatus:
    """One DiagnosticStatus; ``level`` is OK, WARN, ERROR or STALE."""
    st = DiagnosticStatus()
    st.level = level if isinstance(level, bytes) else bytes([level])
    st.name = name
    st.message = message
    st.hardware_id = hardware_id
    st.values = [KeyValue(key=str(k), value=_fmt(v)) for k, v in values.items()]
    return st


def diagnostic_array_msg(stamp_ns: int, statuses: list[DiagnosticStatus]) -> DiagnosticArray:
    """A stamped DiagnosticArray of ``statuses``."""
    msg = DiagnosticArray()
    msg.header.stamp = ns_to_time(stamp_ns)
    msg.status = list(statuses)
    return msg


def status_values(status: DiagnosticStatus) -> dict[str, str]:
    """The key/value pairs of one status as a dict of strings."""
    return {kv.key: kv.value for kv in status.values}


def level_of(status: DiagnosticStatus) -> int:
    """The level as an int (it is a ``bytes`` of length 1 in rclpy)."""
    lv = status.level
    return lv[0] if isinstance(lv, bytes | bytearray) else int(lv)
