"""Print the topic table of the graph as markdown: ``python -m msg_defs.table``."""

from __future__ import annotations

import sys

from msg_defs.topics import TOPICS, QosSpec


def qos_text(q: QosSpec) -> str:
    """Short QoS description, e.g. ``reliable, volatile, keep_last 10``."""
    return f"{q.reliability}, {q.durability}, {q.history} {q.depth}"


def markdown_table() -> str:
    """The markdown table of every topic of ``msg_defs.TOPICS`` (names relative to the graph's
    namespace, default ``rwbr``: ``imu`` is ``/rwbr/imu``)."""
    rows = [
        "| topic | type | rate | QoS | publisher | subscribers | content |",
        "|---|---|---|---|---|---|---|",
    ]
    for t in TOPICS:
        rate = f"{t.rate_hz:g} Hz" if t.rate_hz else "-"
        rows.append(
            f"| `{t.relative}` | `{t.type}` | {rate} | {qos_text(t.qos)} | {t.publisher} | "
            f"{', '.join(t.subscribers)} | {t.description} |"
        )
    return "\n".join(rows) + "\n"


def main() -> int:
    sys.stdout.write(markdown_table())
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
