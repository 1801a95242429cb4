"""Several graphs on one ROS domain: ``rwbr up --robots 2`` runs two robots in the namespaces
rwbr1 and rwbr2 (each its own simulator, controller, learner and /NS/clock on sim time); no
cross-talk: each reproduces the batch episode on its own, and the one bag holds each graph's
topics under its full names with exactly one graph's worth of messages each."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from ros_helpers import REPO_ROOT, ros_env

from msg_defs import CONTROL_TELEMETRY, IMU, TOPICS
from rwbr_tools.episode import EpisodeConfig, run_episode

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def test_topic_names_follow_the_namespace():
    assert IMU.name == "/rwbr/imu" and IMU.relative == "imu"
    assert IMU.in_namespace("rwbr2") == "/rwbr2/imu"
    globals_ = {t.name for t in TOPICS if t.is_global}
    assert globals_ == {"/diagnostics", "/clock"}


def test_two_robots_on_one_domain_no_cross_talk(tmp_path):
    from rosbags.highlevel import AnyReader

    env = ros_env(tmp_path)
    bag, out = tmp_path / "bag", tmp_path / "fleet.json"
    logs = tmp_path / "logs"
    cmd = [sys.executable, "-m", "rwbr_tools.up.cli", "--robots", "2", "--case", "2",
           "--duration", "12", "--speed", "2", "--domain-id", env["ROS_DOMAIN_ID"],
           "--record", str(bag), "--json", str(out), "--log-dir", str(logs)]  # fmt: skip
    proc = subprocess.run(
        cmd, env=env, cwd=REPO_ROOT, capture_output=True, text=True, timeout=240, check=False
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    fleet = json.loads(out.read_text())
    ref = run_episode(EpisodeConfig(case=2, controller="rs-tsmc", duration=12.0))
    for robot in fleet["robots"]:
        assert robot["completed"] and not robot["fell"], robot
        # another graph's commands or corrections would change the run: it is the batch episode
        assert robot["V_c"] == pytest.approx(ref.V_c, rel=0.02), (robot["namespace"], ref.V_c)
    with AnyReader([bag]) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        stamps: dict[str, set[int]] = {}
        for conn, _t, raw in reader.messages():
            if conn.topic.endswith(CONTROL_TELEMETRY.relative):
                st = reader.deserialize(raw, conn.msgtype).header.stamp
                stamps.setdefault(conn.topic, set()).add(st.sec * 10**9 + st.nanosec)
    for ns in ("rwbr1", "rwbr2"):
        # one telemetry sample per control period of this graph (12 s at 50 Hz); a few are
        # re-sent by lockstep waits, but another graph's would double the count
        topic = CONTROL_TELEMETRY.in_namespace(ns)
        assert len(stamps[topic]) in (600, 601), (ns, len(stamps[topic]))
        assert counts[topic] < 1.2 * 601, (ns, counts[topic])
        assert 600 <= counts[IMU.in_namespace(ns)] < 1.2 * 601
        assert f"/{ns}/clock" in counts
    assert not any(t.startswith("/rwbr/") for t in counts), sorted(counts)
