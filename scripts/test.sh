#!/usr/bin/env bash
# The test command: lint and format check (ruff), type check (mypy, configured in
# pyproject.toml), then the whole pytest suite.
#
# With no arguments the suite runs in two lanes at once, one per core: the tests that start real
# ROS 2 processes (`-m ros`, wall-clock bound: DDS discovery, 50 Hz loops) at normal priority, and
# every other test (`-m "not ros"`, CPU bound: the cores, sweeps, worker pools, builds) at nice 10,
# so a busy core lane never delays a real-time loop of the other. Each lane's lines are prefixed
# with its name; the command fails if either lane fails. RWBR_TEST_LANES=1 runs one lane instead.
# Extra arguments go to one pytest run of their own (e.g. scripts/test.sh -m "not ros").
set -euo pipefail
cd "$(dirname "$0")/.."
export AMENT_PREFIX_PATH="$(pwd)/.venv${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export ROS_LOG_DIR="${ROS_LOG_DIR:-$(mktemp -d)}"
export MPLBACKEND=Agg
.venv/bin/ruff check .
.venv/bin/ruff format --check .
.venv/bin/python -m mypy
pytest=(.venv/bin/python -m pytest -q -p no:cacheprovider)
if [ "$#" -gt 0 ] || [ "${RWBR_TEST_LANES:-2}" = 1 ]; then
    exec "${pytest[@]}" "$@"
fi
lane() {  # lane NAME NICE MARK: one pytest run, its lines prefixed with [NAME]
    local name=$1 niceness=$2 mark=$3
    set +e
    nice -n "$niceness" "${pytest[@]}" -m "$mark" 2>&1 | sed -u "s/^/[$name] /"
    local rc=${PIPESTATUS[0]}
    echo "[$name] exit status $rc"
    return "$rc"
}
start=$SECONDS
lane ros 0 "ros" &
ros_pid=$!
lane cores 10 "not ros" &
cores_pid=$!
rc=0
wait "$ros_pid" || rc=1
wait "$cores_pid" || rc=1
echo "both lanes done in $((SECONDS - start)) s: $([ "$rc" = 0 ] && echo passed || echo FAILED)"
exit "$rc"
