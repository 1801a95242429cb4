"""hil_bridge over real UDP sockets on 127.0.0.1 with a fake robot process running the real
RwbrPlant core; tsmc_controller and radp_learner run unchanged."""

from __future__ import annotations

import json
import math
import socket

import pytest
from diagnostic_msgs.msg import DiagnosticArray
from node_helpers import Collector, Spinner
from ros_helpers import REPO_ROOT, RosSession

from msg_defs import DIAGNOSTICS, GAIN_CORRECTION, IMU, WHEEL_EFFORT_CMD
from rwbr_sim.hil_protocol import (
    BadPacket,
    CommandPacket,
    Receiver,
    StatePacket,
    pack_command,
    pack_state,
    unpack_command,
    unpack_state,
)


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_protocol_round_trip_and_rejections():
    p = StatePacket(7, 123, 0.1, -0.2, 3.0, 40.0, 0.05)
    assert unpack_state(pack_state(p)) == p
    c = CommandPacket(1, 5, -0.3)
    assert unpack_command(pack_command(c)) == c
    for bad, reason in (
        (b"x" * 60, "malformed"),
        (pack_command(c), "malformed"),
        (pack_state(StatePacket(1, 0, math.nan, 0, 0, 0, 0)), "non_finite"),
    ):
        with pytest.raises(BadPacket) as e:
            unpack_state(bad)
        assert e.value.reason == reason
    r = Receiver(timeout_ns=50_000_000)
    r.accept(0xFFFFFFFF, 0, 1000)
    r.accept(0, 1, 1001)  # wrap-around is in order
    with pytest.raises(BadPacket, match="out_of_order"):
        r.accept(0, 2, 1002)
    with pytest.raises(BadPacket, match="stale"):
        r.accept(5, 0, 100_000_000)


@pytest.mark.ros
@pytest.mark.slow
def test_hil_bridge_balances_fake_robot(tmp_path):
    state_port, cmd_port = _free_port(), _free_port()
    ros = RosSession(tmp_path)
    spin = None
    try:
        probe = ros.probe
        diags = Collector(probe, DiagnosticArray, DIAGNOSTICS.name, depth=50)
        spin = Spinner(probe)
        ros.start_module(
            "rwbr_sim.hil_bridge",
            ["--ros-args", "-p", f"listen_port:={state_port}", "-p", f"robot_port:={cmd_port}"],
        )
        ros.start_module("rwbr_control.tsmc_node", [])
        ros.start_module("rwbr_learner.learner_node", [])
        spin.spin_until(
            lambda: (
                probe.count_subscribers(IMU.name) >= 1
                and probe.count_subscribers(WHEEL_EFFORT_CMD.name) >= 1
                and probe.count_publishers(GAIN_CORRECTION.name) >= 1
            ),
            20,
            "bridge, controller, learner",
        )
        out = tmp_path / "robot.json"
        robot = ros.start_script(
            REPO_ROOT / "tests" / "support" / "fake_robot.py",
            [str(state_port), str(cmd_port), "6", str(out)],
        )
        spin.spin_until(lambda: not robot.running(), 60, "the fake robot's episode")
        assert robot.wait(5) == 0, robot.output()
        res = json.loads(out.read_text())
        assert not res["fell"] and res["t"] >= 6.0 - 1e-6, res
        assert res["cmd"] > 200 and res["cmd_rejected"] == 0, res
        assert abs(res["final_phi"]) < 0.3 and res["max_phi_late"] < 0.5, res  # batch: 0.10, 0.20

        def bridge_values():
            for _, m in reversed(diags.items):
                for st in m.status:
                    if st.name.startswith("hil_bridge"):
                        return {kv.key: kv.value for kv in st.values}
            return {}

        spin.spin_until(lambda: "state_rejected_stale" in bridge_values(), 10, "diagnostics")
        v = bridge_values()
        for reason in ("malformed", "out_of_order", "stale"):
            assert int(v[f"state_rejected_{reason}"]) >= 1, v
    finally:
        if spin is not None:
            spin.close()
        ros.close()
