"""The example bag in bags/fixtures (3 s of `rwbr up --case 2 --controller rs-tsmc --speed 5
--record`): it stays readable by rosbags, our tools read it, and the learner core reproduces the
corrections it recorded."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

from msg_defs import CONTROL_TELEMETRY, GAIN_CORRECTION, IMU
from rwbr_tools.cli import main

BAG = Path(__file__).resolve().parents[2] / "bags" / "fixtures" / "rs_tsmc_case2_3s"


def test_fixture_bag_reads_with_rosbags():
    from rosbags.rosbag2 import Reader

    with Reader(BAG) as reader:
        counts = Counter(c.topic for c, _, _ in reader.messages())
    assert counts[IMU.name] >= 150 and counts[CONTROL_TELEMETRY.name] >= 150
    assert counts[GAIN_CORRECTION.name] >= 75


def test_fixture_bag_info_plot_and_offline_learner(tmp_path, capsys):
    assert main(["bag", "info", str(BAG)]) == 0
    assert "/rwbr/learner/kappa" in capsys.readouterr().out
    assert main(["plot", str(BAG), "--out", str(tmp_path)]) == 0
    assert any(p.suffix == ".png" for p in tmp_path.iterdir())
    # the learner core fed the recorded telemetry computes the recorded corrections again
    assert main(["replay", str(BAG), "--offline-learner"]) == 0
    assert "REPRODUCED" in capsys.readouterr().out
