"""rclpy plumbing shared by every rwbr node: start-up, executor loop, diagnostics, clean stop.

Nodes stay thin adapters: each builds its core objects from :mod:`rwbr_common.ros_params` and
converts messages with :mod:`msg_defs.conversions`.
"""

from __future__ import annotations

import contextlib
import gc
import sys
import time
from collections.abc import Callable, Sequence
from typing import Any

from msg_defs import DIAGNOSTICS
from msg_defs.qos import to_rclpy
from rwbr_common.ros_params import NodeSchema


def help_text(schema: NodeSchema, doc: str) -> str:
    """``--help`` text: the module docstring and every parameter with its default."""
    lines = [
        doc.strip(),
        "",
        f"usage: {schema.node} [--ros-args -p NAME:=VALUE ... --params-file FILE.yaml]",
        "",
        "parameters (default):",
    ]
    for key, v in schema.defaults().items():
        lines.append(f"  {key} = {v!r}")
    return "\n".join(lines) + "\n"


def make_executor(kind: str, context: Any = None) -> Any:
    """An EventsExecutor (``events``) or a SingleThreadedExecutor (``single``)."""
    if kind == "events":
        from rclpy.experimental import EventsExecutor

        return EventsExecutor(context=context)
    from rclpy.executors import SingleThreadedExecutor

    return SingleThreadedExecutor(context=context)


def steady_clock() -> Any:
    """A steady (monotonic) rclpy clock, for timers that must not follow sim time."""
    from rclpy.clock import Clock, ClockType

    return Clock(clock_type=ClockType.STEADY_TIME)


def create_diagnostics(node: Any, period_s: float, collect: Callable[[], list[Any]]) -> Any:
    """Publish ``collect()`` (a list of DiagnosticStatus) on /diagnostics every ``period_s``
    of wall time; the stamp is the node clock (sim time when use_sim_time), each status's
    hardware_id the node's namespace (the graph it belongs to, e.g. ``rwbr1``)."""
    from diagnostic_msgs.msg import DiagnosticArray

    from msg_defs.diagnostics import diagnostic_array_msg

    pub = node.create_publisher(DiagnosticArray, DIAGNOSTICS.name, to_rclpy(DIAGNOSTICS.qos))
    graph = node.get_namespace().strip("/")  # /diagnostics is global: say whose status it is

    def tick() -> None:
        stamp = node.get_clock().now().nanoseconds
        statuses = collect()
        for st in statuses:
            st.hardware_id = graph
        pub.publish(diagnostic_array_msg(stamp, statuses))

    return node.create_timer(period_s, tick, clock=steady_clock())


class WriterWatch:
    """Who writes on one input topic of a node. ROS 2 without SROS2 authenticates no one: any
    participant on the domain may publish on any topic (docs/nodes.md, "What the graph
    trusts"). A node that expects one writer watches the count of publishers matched with its
    subscription (cheap enough to ask on every message) and names them in its report (a graph
    query, once per report)."""

    def __init__(self, node: Any, subscription: Any) -> None:
        self.node = node
        self.subscription = subscription

    def count(self) -> int:
        """Publishers matched with the subscription now."""
        return int(self.subscription.get_publisher_count())

    def names(self) -> list[str]:
        """``namespace/node`` of every publisher on the topic (sorted)."""
        infos = self.node.get_publishers_info_by_topic(self.subscription.topic_name)
        return sorted(f"{i.node_namespace.rstrip('/')}/{i.node_name}" for i in infos)


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return text[0] if text else type(exc).__name__


def run_node(
    factory: Callable[[], Any], schema: NodeSchema, doc: str, argv: Sequence[str] | None = None
) -> int:
    """``main()`` of a node: ``--help``, rclpy.init (``--ros-args`` incl. ``--params-file``),
    the spin loop (``while rclpy.ok(): spin_once``), ``node.shutdown()`` and a clean exit.

    Every start-up error -- an unreadable params file, a bad or unknown parameter
    (:class:`StartupError`, ValueError), a file or port the node cannot use (OSError) -- is one
    line on stderr and exit code 2, never a traceback. SIGINT and SIGTERM end the loop (rclpy's
    signal handlers shut the context down) and the node's ``shutdown()`` still runs; a SIGINT
    that arrives while the node is still being built ends it cleanly too
    (tests/nodes/test_node_lifecycle.py).
    """
    args = list(sys.argv if argv is None else argv)
    user = args[1 : args.index("--ros-args")] if "--ros-args" in args else args[1:]
    if "-h" in user or "--help" in user:
        sys.stdout.write(help_text(schema, doc))
        return 0
    import rclpy
    from rclpy.executors import ExternalShutdownException

    try:
        rclpy.init(args=args)
    except RuntimeError as exc:  # rcl's own: e.g. "Couldn't parse params file"
        print(f"{schema.node}: cannot start: {_first_line(exc)}", file=sys.stderr)
        return 2
    node = None
    try:
        try:
            node = factory()
        except (ValueError, OSError) as exc:
            print(f"{schema.node}: cannot start: {_first_line(exc)}", file=sys.stderr)
            return 2
        except KeyboardInterrupt:  # SIGINT while starting: stop as from the loop
            return 0
        try:
            apply_rt_priority(schema.node, int(node.params.config.get("rt_priority", 0)))
            executor = make_executor(node.params.config["executor"])
            executor.add_node(node)
            # Everything built at start-up is permanent: keep it out of the cyclic GC, whose
            # full collections otherwise pause the loop for milliseconds.
            gc.collect()
            gc.freeze()
        except KeyboardInterrupt:  # SIGINT once the node is up but before the loop: the same
            return 0  # clean stop (tests/nodes/test_node_lifecycle.py, signals)
        while rclpy.ok():
            try:
                executor.spin_once(timeout_sec=0.1)
            except (KeyboardInterrupt, ExternalShutdownException):
                break
            except Exception:
                # a signal that shuts the context down between rclpy.ok() and the wait set
                # makes rcl refuse the wait set (RCLError): the same clean stop
                if rclpy.ok():
                    raise
                break
        return 0
    finally:
        if node is not None:
            try:
                node.shutdown()
            finally:
                node.destroy_node()
        rclpy.try_shutdown()


def apply_rt_priority(name: str, priority: int) -> bool:
    """Run this process (all its threads) under SCHED_FIFO at ``priority`` (0: leave it alone).

    A control loop that a CPU burst of another process (a node starting, a test) can delay by
    100 ms lets an open-loop-unstable robot fall; real-time scheduling keeps the loop on time.
    Returns False (with a warning) where the OS refuses it.
    """
    import os

    if priority <= 0:
        return False
    try:
        # every thread of the process: DDS's receive threads deliver the samples the loop waits on
        tids = (
            [int(t) for t in os.listdir("/proc/self/task")]
            if os.path.isdir("/proc/self/task")
            else [0]
        )
        for tid in tids:
            with contextlib.suppress(ProcessLookupError):  # a thread that ended meanwhile
                os.sched_setscheduler(tid, os.SCHED_FIFO, os.sched_param(priority))
    except (PermissionError, OSError, AttributeError) as exc:
        print(f"{name}: rt_priority {priority} refused ({exc}); normal scheduling", file=sys.stderr)
        return False
    return True


def monotonic() -> float:
    """Monotonic wall seconds (loop timing is always measured in wall time)."""
    return time.monotonic()
