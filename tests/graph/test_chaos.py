"""``rwbr chaos`` on the real two-host graph (network namespaces joined by a veth pair, as root):
every scenario in one run (loss windows shortened to 4 s, 2 s of balancing around each fault),
asserting on its JSON: no fall except the expected one, no stale correction applied, detection
within the issue's bounds, recovery, balancing held. And the harness itself: the hosts are
removed after the run, a non-root user gets a one-line error."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys

import pytest
from ros_helpers import REPO_ROOT, ros_env

from rwbr_tools.chaos.netns import TwoHosts
from rwbr_tools.chaos.scenarios import BAD_PARAMS

pytestmark = [pytest.mark.ros, pytest.mark.slow]

needs_root = pytest.mark.skipif(
    os.geteuid() != 0 or not (shutil.which("ip") and shutil.which("iptables")),
    reason="rwbr chaos needs root, ip and iptables (.ci/run installs them)",
)


@pytest.fixture(scope="module")
def chaos(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("chaos")
    out = tmp / "chaos.json"
    cmd = [sys.executable, "-m", "rwbr_tools.cli", "chaos", "--json", str(out),
           "--loss-window", "4", "--cut-window", "2", "--duration", "2",
           "--keep-logs", str(tmp / "logs")]  # fmt: skip
    res = subprocess.run(
        cmd, env=ros_env(tmp), cwd=REPO_ROOT, capture_output=True, text=True, timeout=400
    )
    assert out.exists(), res.stdout + res.stderr
    data = json.loads(out.read_text())
    return {r["name"]: r for r in data["scenarios"]}, res


@needs_root
def test_every_scenario_ran_and_printed_its_line(chaos):
    by_name, res = chaos
    assert set(by_name) == {"learner_kill", "loss_10", "loss_30", "link_cut", "controller_input",
                            "controller_kill", "bad_params", "recorder_kill"}  # fmt: skip
    for name, r in by_name.items():
        assert "error" not in r, r
        assert f"{name}: " in res.stdout
        assert r["fell"] == r["expected_fall"], r  # no fall except where it is the outcome
        assert r["stale_applied"] == 0, r
        # every applied correction was found among those the probe received, except on a lossy
        # link and after the learner's restart (the probe may match the new learner's writer
        # later than the controller does); those are judged by the age the controller reports
        if name not in ("loss_10", "loss_30", "recorder_kill", "learner_kill"):
            assert r["corrections_unmatched"] == 0, r
    assert [n for n, r in by_name.items() if r["expected_fall"]] == ["controller_kill"]
    assert res.returncode == 0, res.stdout + res.stderr


@needs_root
def test_learner_killed_falls_back_within_three_periods_and_resumes(chaos):
    r = chaos[0]["learner_kill"]
    assert r["detect_s"] is not None and 0 < r["detect_s"] <= r["detect_bound_s"] == 0.12
    assert r["restarted"] and r["weights_saved_before_kill"] and r["weights_loaded"]
    assert r["recover_s"] is not None  # corrections applied again by the new learner
    assert r["valid_fraction_after"] > 0.9
    assert r["max_abs_phi_after_fault"] < 0.3


@needs_root
@pytest.mark.parametrize("name", ["loss_10", "loss_30", "link_cut"])
def test_link_faults_keep_balancing_with_fresh_corrections_only(chaos, name):
    r = chaos[0][name]
    assert r["max_abs_phi_after_fault"] < 0.3
    assert r["recover_s"] is not None and r["valid_fraction_after"] > 0.9
    if name == "link_cut":  # nothing crosses: plain TSMC within the horizon + one period
        assert r["detect_s"] is not None and r["detect_s"] <= 0.12
        assert r["valid_fraction_during"] < 0.1
    else:
        assert r["corrections_applied"] > 0


@needs_root
def test_controller_input_fault_stops_commands_within_two_periods(chaos):
    r = chaos[0]["controller_input"]
    assert r["relay_replies"] == [True, True, True]
    assert r["detect_s"] <= r["detect_bound_s"] == 0.04
    assert r["commands_in_fault"] == 0
    assert r["zero_torque_after_s"] is not None  # the plant's own watchdog
    assert r["state_rejected_non_finite"] > 0
    assert r["diagnostics"] and "state stale" in r["diagnostics"][0]
    assert r["recover_s"] is not None and r["recover_s"] < 0.1


@needs_root
def test_controller_killed_zero_torque_fall_named(chaos):
    r = chaos[0]["controller_kill"]
    assert r["fell"] and r["expected_fall"]
    assert r["zero_torque_after_last_cmd_s"] <= r["zero_torque_bound_s"] + 0.01
    assert "tsmc_controller killed by SIGKILL" in r["named"]


@needs_root
def test_bad_parameters_refused_with_reasons_nodes_keep_running(chaos):
    r = chaos[0]["bad_params"]
    assert r["refused"] == r["requested"] == len(BAD_PARAMS)
    assert all(x["unchanged"] for x in r["replies"]), r["replies"]
    assert {x["node"] for x in r["replies"]} == {"plant_sim", "tsmc_controller", "learner"}
    assert all(r["alive"].values()) and not r["fell"]


@needs_root
def test_recorder_killed_bag_recovered_up_to_the_last_chunk(chaos):
    r = chaos[0]["recorder_kill"]
    assert r["before_last_chunk"] > 50
    assert r["lost_before_last_chunk"] == 0
    assert r["bag_messages_kept"] > 0


@needs_root
def test_hosts_removed_after_the_run(chaos):
    names = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
    assert "rwbr_robot_" not in names and "rwbr_pc_" not in names, names


@needs_root
def test_two_hosts_loss_rules_and_teardown():
    hosts = TwoHosts.for_pid(os.getpid() + 500_000)
    with hosts:
        hosts.set_loss(0.3)
        rules = subprocess.run([*hosts.exec_prefix("pc"), "iptables", "-S", "INPUT"],
                               capture_output=True, text=True).stdout  # fmt: skip
        assert "--probability 0.2999" in rules and hosts.pc.veth in rules
        hosts.heal()
        rules = subprocess.run([*hosts.exec_prefix("pc"), "iptables", "-S", "INPUT"],
                               capture_output=True, text=True).stdout  # fmt: skip
        assert "DROP" not in rules
        with pytest.raises(ValueError, match="probability"):
            hosts.set_loss(1.5)
    names = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
    assert hosts.robot.netns not in names and hosts.pc.netns not in names


@pytest.mark.skipif(os.geteuid() != 0 or not shutil.which("setpriv"), reason="needs root")
def test_not_root_is_a_one_line_error(tmp_path):
    cmd = ["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups",
           sys.executable, "-m", "rwbr_tools.cli", "chaos", "--scenario", "loss_10"]  # fmt: skip
    res = subprocess.run(cmd, env=ros_env(tmp_path), cwd=REPO_ROOT, capture_output=True,
                         text=True, timeout=60)  # fmt: skip
    assert res.returncode == 2, res.stderr
    assert res.stderr.strip() == "rwbr chaos: needs root (network namespaces and iptables)"


def test_link_check_sees_the_publishers_of_a_graph(tmp_path):
    env = ros_env(tmp_path)
    check = [sys.executable, "-m", "rwbr_tools.chaos.link_check", "--timeout", "20",
             "--topics", "imu"]  # fmt: skip
    none = subprocess.run([*check[:4], "1"], env=env, cwd=REPO_ROOT, capture_output=True,
                          text=True, timeout=60)  # fmt: skip
    assert none.returncode == 1 and "/rwbr/control/telemetry: 0 publisher(s)" in none.stdout
    sim = subprocess.Popen([sys.executable, "-m", "rwbr_sim.sim_node"], env=env, cwd=REPO_ROOT,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
    try:
        res = subprocess.run(check, env=env, cwd=REPO_ROOT, capture_output=True, text=True,
                             timeout=60)  # fmt: skip
    finally:
        sim.terminate()
        sim.wait(10)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "/rwbr/imu: 1 publisher(s)" in res.stdout
