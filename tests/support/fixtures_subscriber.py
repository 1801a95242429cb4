"""Test subscriber: records what arrives on given topics (raw bytes) with DDS timestamps.

Run as a script. Subscribes with ``raw=True`` to ``--topics`` (QoS from msg_defs, depth 1000),
and writes JSON ``{topic: [[received_ns, source_ns, sha1_hex, size, head_hex], ...]}`` to
``--out`` when every ``--expect`` count is reached, when nothing new arrived for ``--idle``
seconds after the first message, after ``--timeout``, or on SIGINT.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import signal
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--topics", nargs="+", required=True)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--expect", type=str, default="{}", help="JSON {topic: count}")
    p.add_argument("--idle", type=float, default=3.0)
    p.add_argument("--timeout", type=float, default=60.0)
    args = p.parse_args(argv)

    import importlib

    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.signals import SignalHandlerOptions

    from msg_defs import topic_by_name
    from msg_defs.qos import to_rclpy

    stop = {"flag": False}
    signal.signal(signal.SIGINT, lambda *_: stop.update(flag=True))
    signal.signal(signal.SIGTERM, lambda *_: stop.update(flag=True))
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node("fixtures_subscriber")
    got: dict[str, list[list[Any]]] = {t: [] for t in args.topics}
    expect: dict[str, int] = json.loads(args.expect)
    last = {"t": 0.0}

    def cb_for(topic: str) -> Any:
        bucket = got[topic]

        def cb(data: bytes, info: dict[str, Any]) -> None:
            bucket.append(
                [
                    info.get("received_timestamp") or time.time_ns(),
                    info.get("source_timestamp") or 0,
                    hashlib.sha1(data).hexdigest(),
                    len(data),
                    data[:16].hex(),
                ]
            )
            last["t"] = time.monotonic()

        return cb

    for name in args.topics:
        spec = topic_by_name(name)
        pkg, kind, typ = spec.type.split("/")
        msg_type = getattr(importlib.import_module(f"{pkg}.{kind}"), typ)
        node.create_subscription(
            msg_type, name, cb_for(name), to_rclpy(spec.qos, depth=1000), raw=True
        )
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    deadline = time.monotonic() + args.timeout
    print("subscribed", flush=True)
    while not stop["flag"] and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
        if expect and all(len(got.get(t, [])) >= n for t, n in expect.items()):
            break
        if last["t"] and time.monotonic() - last["t"] > args.idle:
            break
    args.out.write_text(json.dumps(got))
    print(f"received {sum(len(v) for v in got.values())}", flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
