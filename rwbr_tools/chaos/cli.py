"""``rwbr chaos``: fault scenarios on the real two-host graph (see docs/chaos.md).

The command (as root) makes the two hosts (rwbr_tools.chaos.netns), runs itself again on the
robot side (``ip netns exec``: the harness and its probe are a robot-side process), which runs
each scenario (rwbr_tools.chaos.scenarios) and writes the JSON, and removes both hosts again,
also on an error or Ctrl-C. One line per scenario: the fault, time to detect, time to recover,
fell or not, messages lost, stale corrections applied.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

INNER = "--inner-hosts-pid"


def register(subparsers: Any) -> None:
    """Add the ``chaos`` subcommand."""
    from rwbr_tools.chaos.scenarios import SCENARIOS

    p = subparsers.add_parser(
        "chaos",
        help="fault scenarios on the graph split over two network namespaces (root)",
        description="Run each scenario on the real graph, the robot (plant_sim, "
        "tsmc_controller, recorder) and the PC (learner) in two network namespaces "
        "joined by a veth pair; print one line per scenario and write the JSON.",
    )
    p.add_argument("--json", type=Path, default=None, metavar="PATH", help="write the results")
    p.add_argument(
        "--scenario",
        action="append",
        default=[],
        choices=tuple(SCENARIOS),
        help="run this scenario (repeatable; default: all, in the order listed)",
    )
    p.add_argument(
        "--duration",
        type=float,
        default=3.0,
        help="s of balancing before each fault and after its recovery",
    )
    p.add_argument(
        "--loss-window",
        type=float,
        default=30.0,
        help="s of packet loss in loss_10 / loss_30 (the issue's 30 s; shorter for tests)",
    )
    p.add_argument("--cut-window", type=float, default=5.0, help="s the link is cut in link_cut")
    p.add_argument("--case", type=int, default=1, choices=(0, 1, 2), help="disturbance case")
    p.add_argument("--keep-logs", type=Path, default=None, metavar="DIR", help="node logs, bags")
    p.add_argument("--domain-id", type=int, default=42, help="ROS_DOMAIN_ID (inside the hosts)")
    p.add_argument(INNER, type=int, default=None, help=argparse.SUPPRESS)
    p.set_defaults(func=run)


def _fmt(v: Any) -> str:
    return "-" if v is None else f"{v:.3f} s"


def scenario_line(r: dict[str, Any]) -> str:
    """The one-line report of one scenario."""
    lost = ", ".join(f"{k} {v}" for k, v in r.get("lost", {}).items())
    fell = "FELL" + (" (expected)" if r.get("expected_fall") else "") if r["fell"] else "no fall"
    if "error" in r:
        return f"{r['name']}: ERROR {r['error']}"
    return (
        f"{r['name']}: {r['fault']}; detect {_fmt(r.get('detect_s'))}, recover "
        f"{_fmt(r.get('recover_s'))}; {fell}; lost: {lost}; stale corrections applied "
        f"{r['stale_applied']}"
    )


def run(args: argparse.Namespace) -> int:
    """Outer (root namespace) or inner (robot side) part of ``rwbr chaos``."""
    from rwbr_tools.chaos.netns import HostSetupError, TwoHosts, check_privileges

    try:
        from rwbr_tools.chaos.scenarios import ChaosSettings

        ChaosSettings(args.duration, args.loss_window, args.cut_window)
        check_privileges()
    except (ValueError, HostSetupError) as exc:
        print(f"rwbr chaos: {exc}", file=sys.stderr)
        return 2
    if getattr(args, "inner_hosts_pid", None) is not None:
        return run_inner(args)
    hosts = TwoHosts.for_pid()
    argv = [*hosts.exec_prefix("robot"), sys.executable, "-m", "rwbr_tools.chaos.cli",
            *sys_args(args), INNER, str(os.getpid())]  # fmt: skip
    proc = None

    def on_term(signum: int, frame: Any) -> None:
        raise KeyboardInterrupt

    old = signal.signal(signal.SIGTERM, on_term)
    old_int = signal.signal(signal.SIGINT, signal.default_int_handler)  # even if inherited ignored
    try:
        with hosts:
            proc = subprocess.Popen(argv, env=hosts.env("robot"))
            try:
                return proc.wait()
            except KeyboardInterrupt:
                proc.send_signal(signal.SIGTERM)  # the inner run stops its graph, writes the JSON
                try:
                    proc.wait(60)
                except (subprocess.TimeoutExpired, KeyboardInterrupt):
                    proc.kill()
                return 130
    except HostSetupError as exc:
        print(f"rwbr chaos: {exc}", file=sys.stderr)
        return 2
    finally:
        signal.signal(signal.SIGTERM, old)
        signal.signal(signal.SIGINT, old_int)
        if proc is not None and proc.poll() is None:
            proc.kill()


def sys_args(args: argparse.Namespace) -> list[str]:
    """The command line of the inner run (the same options)."""
    out = ["--duration", repr(args.duration), "--loss-window", repr(args.loss_window),
           "--cut-window", repr(args.cut_window), "--case", str(args.case),
           "--domain-id", str(args.domain_id)]  # fmt: skip
    for name in args.scenario:
        out += ["--scenario", name]
    if args.json is not None:
        out += ["--json", str(args.json.resolve())]
    if args.keep_logs is not None:
        out += ["--keep-logs", str(args.keep_logs.resolve())]
    return out


def run_inner(args: argparse.Namespace) -> int:
    """Run the scenarios (on the robot side of the hosts of ``--inner-hosts-pid``)."""
    from rwbr_tools.chaos.netns import TwoHosts
    from rwbr_tools.chaos.probe import ChaosProbe
    from rwbr_tools.chaos.scenarios import SCENARIOS, ChaosSettings, Context
    from rwbr_tools.up.processes import ros_environment

    def on_signal(signum: int, frame: Any) -> None:
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)
    hosts = TwoHosts.for_pid(args.inner_hosts_pid)  # not ours to remove: up stays False
    log_root = args.keep_logs or Path(tempfile.mkdtemp(prefix="rwbr_chaos_"))
    log_root.mkdir(parents=True, exist_ok=True)
    settings = ChaosSettings(args.duration, args.loss_window, args.cut_window, args.case,
                             args.domain_id, log_root)  # fmt: skip
    env = hosts.env("robot", ros_environment(args.domain_id, log_root))
    for k in ("FASTDDS_BUILTIN_TRANSPORTS", "ROS_STATIC_PEERS", "ROS_AUTOMATIC_DISCOVERY_RANGE",
              "ROS_LOG_DIR"):  # fmt: skip
        os.environ[k] = env[k]  # the probe in this process talks over the veth too
    probe = ChaosProbe(args.domain_id, env, "rwbr")
    ctx = Context(hosts, probe, settings)
    results: list[dict[str, Any]] = []
    names = args.scenario or list(SCENARIOS)
    interrupted = False
    try:
        for name in names:
            try:
                r = SCENARIOS[name](ctx)
            except (RuntimeError, TimeoutError, OSError) as exc:
                r = {"name": name, "error": str(exc).splitlines()[0], "fell": None,
                     "expected_fall": name == "controller_kill", "stale_applied": None}  # fmt: skip
            results.append(r)
            print(scenario_line(r), flush=True)
    except KeyboardInterrupt:
        interrupted = True
        print("rwbr chaos: interrupted", file=sys.stderr)
    finally:
        probe.close()
    summary = {"scenarios": results, "interrupted": interrupted, "log_dir": str(log_root),
               "hosts": {"robot": hosts.robot.__dict__, "pc": hosts.pc.__dict__}}  # fmt: skip
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(summary, indent=2, default=_json_default))
    ok = all(
        "error" not in r and r["stale_applied"] == 0 and bool(r["fell"]) == r["expected_fall"]
        for r in results
    )
    return 130 if interrupted else (0 if ok else 1)


def _json_default(v: Any) -> Any:
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return str(v)


def main(argv: list[str] | None = None) -> int:
    """``python -m rwbr_tools.chaos.cli ...`` (the same as ``rwbr chaos ...``)."""
    parser = argparse.ArgumentParser(prog="rwbr")
    register(parser.add_subparsers(dest="command"))
    return run(parser.parse_args(["chaos", *(sys.argv[1:] if argv is None else argv)]))


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
