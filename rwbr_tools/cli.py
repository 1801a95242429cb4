"""The ``rwbr`` command: one entry point, a subcommand per tool.

Each tool module provides ``register(subparsers)``, which adds its subcommand(s) and sets
``func`` on the parser to a callable ``(argparse.Namespace) -> int``. Modules are imported lazily
so that ``rwbr experiment`` never imports rclpy.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from typing import NoReturn

#: Modules that register subcommands, in the order ``--help`` lists them.
TOOL_MODULES: tuple[str, ...] = (
    "rwbr_tools.experiment_cli",
    "rwbr_tools.sweep_cli",
    "rwbr_tools.up.cli",
    "rwbr_tools.chaos.cli",
    "rwbr_hw.cli",
    "rwbr_bag.cli",
)


def one_line_errors(parser: argparse.ArgumentParser) -> None:
    """Make ``parser`` report a bad flag in one line on stderr (no usage dump), exit code 2."""

    def error(message: str) -> NoReturn:
        print(f"{parser.prog}: {message} (see {parser.prog} --help)", file=sys.stderr)
        sys.exit(2)

    parser.error = error  # type: ignore[method-assign]


def build_parser() -> argparse.ArgumentParser:
    """The ``rwbr`` parser with every available subcommand."""
    parser = argparse.ArgumentParser(
        prog="rwbr",
        description="Reaction wheel bicycle robot balancing with RS-TSMC: batch experiments, "
        "the ROS 2 graph, and MCAP bag tools.",
    )
    one_line_errors(parser)  # e.g. an unknown flag after any subcommand
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in TOOL_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name != name:  # a real missing dependency inside the module: say so
                raise
            continue
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the ``rwbr`` command line; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except (FileNotFoundError, ValueError) as exc:  # a wrong path or a bad value: say it plainly
        print(f"rwbr {args.command}: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
