"""Check the link to the other machine: which publishers of a graph this machine can see.

    python -m rwbr_tools.chaos.link_check [--namespace rwbr] [--timeout 10] [--topics imu ...]

Run it on the PC while the robot side runs (or on the robot while the learner runs), with the
same DDS environment as the nodes (ROS_DOMAIN_ID, ROS_AUTOMATIC_DISCOVERY_RANGE,
ROS_STATIC_PEERS, FASTDDS_BUILTIN_TRANSPORTS). It waits up to ``--timeout`` s until every topic
asked for has a publisher, prints one line per topic (publishers / subscribers matched) and
exits 0 if all have one, 1 if not (discovery does not cross the link).
"""

from __future__ import annotations

import argparse
import os
import sys
import time

from msg_defs import DEFAULT_NAMESPACE, TOPICS

#: what each side publishes that the other one needs
DEFAULT_TOPICS = ("control/telemetry", "learner/kappa")


def main(argv: list[str] | None = None) -> int:
    """Wait for the publishers, print the counts; exit 0 when every topic has one."""
    p = argparse.ArgumentParser(prog="link_check", description=__doc__.split("\n")[0])
    p.add_argument("--namespace", default=DEFAULT_NAMESPACE, help="the graph's namespace")
    p.add_argument("--timeout", type=float, default=10.0, help="s to wait for the publishers")
    p.add_argument(
        "--topics",
        nargs="+",
        default=list(DEFAULT_TOPICS),
        metavar="TOPIC",
        help=f"topics relative to the namespace (default: {' '.join(DEFAULT_TOPICS)})",
    )
    args = p.parse_args(argv)
    known = {t.relative.strip("/"): t for t in TOPICS}
    bad = [t for t in args.topics if t.strip("/") not in known]
    if bad:
        print(f"link_check: unknown topic(s) {bad}; known: {sorted(known)}", file=sys.stderr)
        return 2
    names = [known[t.strip("/")].in_namespace(args.namespace) for t in args.topics]
    import rclpy

    rclpy.init()
    node = rclpy.create_node(f"rwbr_link_check_{os.getpid()}")
    try:
        end = time.monotonic() + args.timeout
        while time.monotonic() < end and not all(node.count_publishers(n) for n in names):
            rclpy.spin_once(node, timeout_sec=0.1)
        ok = True
        for n in names:
            pubs, subs = node.count_publishers(n), node.count_subscribers(n)
            ok &= pubs > 0
            print(f"{n}: {pubs} publisher(s), {subs} subscriber(s){'' if pubs else '  <- none'}")
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0 if ok else 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
