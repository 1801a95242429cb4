"""Test publisher: known messages on the msg_defs topics with known counts and stamps.

Run as a script (``python tests/support/fixtures_publisher.py --help``). Publishes every
msg_defs topic except /diagnostics (the recorder publishes its own there) at ``rate_scale``
times its nominal
rate (/clock at 100 Hz) for ``duration`` seconds, after every publisher has matched a
subscription. Message ``i`` of a topic has stamp ``BASE_NS + i * period`` and values derived from
``i`` (see :func:`make_message`), so a reader can check every message by content. On exit it waits
for all messages to be acknowledged and writes a manifest JSON: per topic the list of
:func:`signature` of each message, in publish order.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from msg_defs import DIAGNOSTICS, TOPICS, TopicSpec
from msg_defs.fields import CONTROL_FIELDS, LEARNER_FIELDS, SIM_FIELDS

BASE_NS = 1_700_000_000_000_000_000
CLOCK_RATE_HZ = 100.0
NAMED_FIELDS = {
    "/rwbr/control/telemetry": CONTROL_FIELDS,
    "/rwbr/learner/telemetry": LEARNER_FIELDS,
    "/rwbr/sim/telemetry": SIM_FIELDS,
}


def default_topics() -> list[TopicSpec]:
    """Every msg_defs topic except /diagnostics."""
    return [t for t in TOPICS if t.name != DIAGNOSTICS.name]


def rate_of(spec: TopicSpec, scale: float = 1.0) -> float:
    return (spec.rate_hz or CLOCK_RATE_HZ) * scale


def stamp_of(spec: TopicSpec, i: int, scale: float = 1.0) -> int:
    return BASE_NS + round(i * 1e9 / rate_of(spec, scale))


def make_message(spec: TopicSpec, i: int, scale: float = 1.0) -> Any:
    """Message ``i`` of ``spec``: stamp and values are functions of ``i``."""
    from msg_defs import conversions as cv

    ns = stamp_of(spec, i, scale)
    if spec.type == "sensor_msgs/msg/Imu":
        return cv.imu_msg(ns, phi=0.001 * (i % 1000), phi_dot=0.01 * (i % 100))
    if spec.name == "/rwbr/wheel/joint_state":
        return cv.wheel_state_msg(ns, theta=0.1 * i, theta_dot=1.0 + i, tau=0.001 * i)
    if spec.name == "/rwbr/wheel/effort_cmd":
        return cv.effort_cmd_msg(ns, tau=0.002 * i)
    if spec.name in NAMED_FIELDS:
        fields = NAMED_FIELDS[spec.name]
        values = {f: i + k * 0.25 for k, f in enumerate(fields)}
        values["t"] = (ns - BASE_NS) * 1e-9
        return cv.named_vector_msg(ns, fields, values)
    if spec.type == "geometry_msgs/msg/Vector3Stamped":
        return cv.kappa_msg(ns, 0.001 * i, -0.001 * i, 0.2)
    if spec.type == "rosgraph_msgs/msg/Clock":
        from rosgraph_msgs.msg import Clock

        return Clock(clock=cv.ns_to_time(ns))
    raise ValueError(f"no test message for {spec.name}")


def signature(type_name: str, msg: Any) -> list[Any]:
    """Comparable content of a message; works on rclpy, rosbags and mcap_ros2 messages alike."""

    def t(stamp: Any) -> int:
        return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)

    def floats(xs: Any) -> list[float]:
        return [float(x) for x in xs]

    if type_name == "sensor_msgs/msg/Imu":
        o = msg.orientation
        return [t(msg.header.stamp), o.w, o.x, msg.angular_velocity.x]
    if type_name == "sensor_msgs/msg/JointState":
        return [
            t(msg.header.stamp),
            list(msg.name),
            floats(msg.position),
            floats(msg.velocity),
            floats(msg.effort),
        ]
    if type_name == "geometry_msgs/msg/Vector3Stamped":
        v = msg.vector
        return [t(msg.header.stamp), v.x, v.y, v.z]
    if type_name == "rosgraph_msgs/msg/Clock":
        return [t(msg.clock)]
    raise ValueError(type_name)


def same_signature(a: list[Any], b: list[Any]) -> bool:
    """Equal, treating NaN as equal to NaN."""

    def eq(x: Any, y: Any) -> bool:
        if isinstance(x, list) and isinstance(y, list):
            return len(x) == len(y) and all(eq(p, q) for p, q in zip(x, y, strict=True))
        if isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y):
            return True
        return x == y

    return eq(a, b)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--duration", type=float, default=2.0)
    p.add_argument("--rate-scale", type=float, default=1.0)
    p.add_argument("--topics", nargs="+", default=None)
    p.add_argument("--manifest", type=Path, default=None)
    p.add_argument("--wait-subscribers", type=float, default=10.0, help="timeout, s")
    p.add_argument(
        "--wait-recorder",
        action="store_true",
        help="also wait for the recorder's diagnostics to report every topic matched",
    )
    p.add_argument("--depth", type=int, default=None, help="publisher history depth override")
    p.add_argument("--ack-timeout", type=float, default=5.0, help="wait for acks at the end, s")
    args = p.parse_args(argv)

    import rclpy
    from rclpy.duration import Duration
    from rclpy.executors import SingleThreadedExecutor

    from msg_defs import topic_by_name
    from msg_defs.qos import to_rclpy

    specs = [topic_by_name(n) for n in args.topics] if args.topics else default_topics()
    rclpy.init()
    node = rclpy.create_node("fixtures_publisher")
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    pubs = {
        s.name: node.create_publisher(
            type(make_message(s, 0)), s.name, to_rclpy(s.qos, depth=args.depth)
        )
        for s in specs
    }
    deadline = time.monotonic() + args.wait_subscribers
    while any(pub.get_subscription_count() < 1 for pub in pubs.values()):
        if time.monotonic() > deadline:
            missing = [n for n, pub in pubs.items() if pub.get_subscription_count() < 1]
            print(f"no subscription on {missing}", file=sys.stderr, flush=True)
            return 3
        executor.spin_once(timeout_sec=0.02)

    if args.wait_recorder:
        # Writer-side matching is not reader-side matching: wait until the recorder says (in
        # its diagnostics) that each of its subscriptions has matched a publisher.
        from diagnostic_msgs.msg import DiagnosticArray

        seen: dict[str, int] = {}

        def on_diag(msg: DiagnosticArray) -> None:
            for st in msg.status:
                for kv in st.values:
                    if kv.key.startswith("matched "):
                        seen[kv.key[len("matched ") :]] = int(kv.value)

        node.create_subscription(DiagnosticArray, DIAGNOSTICS.name, on_diag, 10)
        while any(seen.get(s.name, 0) < 1 for s in specs):
            if time.monotonic() > deadline + args.wait_subscribers:
                print(f"recorder never matched: {seen}", file=sys.stderr, flush=True)
                return 3
            executor.spin_once(timeout_sec=0.05)

    sent: dict[str, list[list[Any]]] = {s.name: [] for s in specs}
    nxt = {s.name: 0 for s in specs}
    t0 = time.monotonic()
    end = t0 + args.duration
    print(f"publishing {len(specs)} topics for {args.duration} s", flush=True)
    while True:
        now = time.monotonic()
        if now >= end:
            break
        due_next = end
        for s in specs:
            period = 1.0 / rate_of(s, args.rate_scale)
            while t0 + nxt[s.name] * period <= now:
                msg = make_message(s, nxt[s.name], args.rate_scale)
                pubs[s.name].publish(msg)
                sent[s.name].append(signature(s.type, msg))
                nxt[s.name] += 1
            due_next = min(due_next, t0 + nxt[s.name] * period)
        delay = due_next - time.monotonic()
        if delay > 0:
            time.sleep(delay)
    elapsed = time.monotonic() - t0
    for pub in pubs.values():
        pub.wait_for_all_acked(Duration(seconds=args.ack_timeout))
    total = sum(len(v) for v in sent.values())
    if args.manifest:
        args.manifest.write_text(json.dumps({"elapsed_s": elapsed, "topics": sent}))
    print(f"published {total} messages in {elapsed:.3f} s", flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
