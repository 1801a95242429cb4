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


def test_a_graph_of_another_namespace_is_plotted_and_replayed(tmp_path, capsys):
    """A bag of `rwbr up --robots N` holds /rwbrK/... topics: --namespace picks the graph."""
    from rwbr_bag.reader import channels, iter_messages
    from rwbr_bag.writer import BagWriter

    bag = tmp_path / "fleet"
    w = BagWriter(bag)
    for ch in channels(BAG).values():
        w.add_topic(ch.topic.replace("/rwbr/", "/rwbr2/"), ch.type, ch.offered_qos_profiles)
    for m in iter_messages(BAG):
        w.write(m.topic.replace("/rwbr/", "/rwbr2/"), m.data, m.log_time_ns, m.publish_time_ns, 0)
    w.close()
    assert main(["plot", str(bag), "--out", str(tmp_path / "p"), "--namespace", "rwbr2"]) == 0
    assert any(p.suffix == ".png" for p in (tmp_path / "p").iterdir())
    assert main(["replay", str(bag), "--offline-learner", "--namespace", "rwbr2"]) == 0
    assert "REPRODUCED" in capsys.readouterr().out
    # the default graph is not in this bag: said plainly
    assert main(["replay", str(bag), "--offline-learner"]) == 2
    assert "no /rwbr/learner/kappa in the bag" in capsys.readouterr().out
