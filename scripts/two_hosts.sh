#!/usr/bin/env bash
# Two hosts on one machine (as root): network namespaces "robot" (rwbr_robot_<pid>) and "pc"
# (rwbr_pc_<pid>) joined by a veth pair (10.203.<k>.1 / .2 on a /30), DDS between them only
# over the veth (see rwbr_tools/chaos/netns.py and docs/chaos.md).
#
#   sudo scripts/two_hosts.sh            make the pair, check iptables in both, remove it
#   sudo scripts/two_hosts.sh --keep     ... and keep it up until Ctrl-C (prints how to use it)
#   sudo scripts/two_hosts.sh chaos ...  run `rwbr chaos ...` (the graph split over the pair)
#
# Both namespaces are always removed at the end, also on an error or Ctrl-C.
set -euo pipefail
cd "$(dirname "$0")/.."
export AMENT_PREFIX_PATH="$(pwd)/.venv${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
export ROS_LOG_DIR="${ROS_LOG_DIR:-$(mktemp -d)}"
if [ "${1:-}" = chaos ]; then
    shift
    exec .venv/bin/python -m rwbr_tools.cli chaos "$@"
fi
exec .venv/bin/python -m rwbr_tools.chaos.netns "$@"
