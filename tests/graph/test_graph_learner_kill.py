"""SIGKILL the learner mid-run (real time): the controller keeps balancing on plain TSMC, never
applies an expired correction, and applies corrections again once a new learner runs."""

from __future__ import annotations

import signal
from pathlib import Path

import pytest
from node_helpers import Collector, Spinner
from ros_helpers import RosSession
from sensor_msgs.msg import JointState

from msg_defs import CONTROL_TELEMETRY, GAIN_CORRECTION, IMU, SIM_TELEMETRY, WHEEL_EFFORT_CMD

pytestmark = [pytest.mark.ros, pytest.mark.slow]

HORIZON = 0.1


def _shm_threads(pid: int) -> list[str]:
    """Names of the Fast DDS shared-memory threads of process ``pid``."""
    names = [p.read_text().strip() for p in Path(f"/proc/{pid}/task").glob("*/comm")]
    return [n for n in names if n.startswith("dds.shm")]


def test_learner_killed_and_restarted(tmp_path):
    ros = RosSession(tmp_path)
    spin = None
    try:
        probe = ros.probe
        ctrl_tel = Collector(probe, JointState, CONTROL_TELEMETRY.name, depth=200)
        sim_tel = Collector(probe, JointState, SIM_TELEMETRY.name, depth=200)
        spin = Spinner(probe)
        # rt_priority as `rwbr up` gives it: the real-time loop must not stall while a learner
        # process starts on this 2-core machine
        rt = ["-p", "rt_priority:=50"]
        ctrl = ros.start_module(
            "rwbr_control.tsmc_node", ["--ros-args", "-p", "mode:=rs-tsmc", *rt]
        )
        learner_args = ["--ros-args", "-p", "mode:=rs-tsmc", "-p", f"kappa_horizon:={HORIZON}"]
        learner = ros.start_module("rwbr_learner.learner_node", learner_args, name="learner1")
        spin.spin_until(
            lambda: (
                probe.count_subscribers(IMU.name) >= 1
                and probe.count_publishers(GAIN_CORRECTION.name) >= 1
                and probe.count_subscribers(CONTROL_TELEMETRY.name) >= 2
            ),
            20,
            "controller and learner",
        )
        sim = ros.start_module(
            "rwbr_sim.sim_node", ["--ros-args", "-p", "disturbance.case:=1", *rt]
        )
        spin.spin_until(lambda: probe.count_subscribers(WHEEL_EFFORT_CMD.name) >= 1, 20, "sim")
        # UDP on 127.0.0.1, no shared memory: with it a loop stalled ~0.33 s when the new
        # learner joined (rwbr_common.dds_transport)
        assert not _shm_threads(ctrl.pid) and not _shm_threads(sim.pid)

        def valid_recent(n: int = 25) -> float:
            rows = ctrl_tel.named()[-n:]
            return sum(r["kappa_valid"] for _, r in rows) / max(1, len(rows))

        spin.spin_until(
            lambda: len(ctrl_tel.items) > 100 and valid_recent() > 0.9, 30, "corrections applied"
        )
        learner.send_signal(signal.SIGKILL)
        learner.wait(10)
        n_kill = len(ctrl_tel.items)
        spin.spin_until(lambda: len(ctrl_tel.items) > n_kill + 100, 30, "2 s more of control")
        after = [r for _, r in ctrl_tel.named()[n_kill:]]
        # no correction is applied later than its horizon after the telemetry it was computed
        # from: kappa_age is the controller's own (sample stamp - correction stamp). The probe's
        # view of the kill time is no bound: its telemetry can lag the controller's by 0.3 s on
        # 2 busy cores, so a correction sent just before the kill can look "late" to it.
        late = [
            (r["t"], r["kappa_age"])
            for r in after
            if r["kappa_valid"] > 0.5 and not r["kappa_age"] <= HORIZON + 1e-6
        ]
        assert not late, f"applied past their horizon after the learner died: (t, age) = {late[:5]}"
        assert all(r["kappa_valid"] < 0.5 for r in after[-50:])
        assert all(r["u_adp"] == 0.0 for r in after[-50:])
        assert after[-1]["rejected_kappa"] >= 1  # the expiry is counted

        learner2 = ros.start_module("rwbr_learner.learner_node", learner_args, name="learner2")
        spin.spin_until(lambda: valid_recent() > 0.9, 30, "corrections applied again")
        assert learner2.running()
        sims = [r for _, r in sim_tel.named()]
        assert sims and not any(r["fell"] > 0.5 for r in sims)
        assert max(abs(r["phi"]) for r in sims[len(sims) // 4 :]) < 0.2
        assert ctrl.running() and sim.running()
        for p in (sim, ctrl, learner2):
            assert p.stop(timeout=10) == 0, p.output()
    finally:
        if spin is not None:
            spin.close()
        ros.close()
