"""Recorder, recovery and replay against real processes over DDS (no mocks).

A fixture publisher process publishes known messages on the msg_defs topics; the recorder
process records them; rosbags (Reader on the directory, AnyReader on the bare .mcap) and
mcap-ros2-support read the bag back independently.
"""

from __future__ import annotations

import hashlib
import json
import signal
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from fixtures_publisher import same_signature, signature
from ros_helpers import REPO_ROOT, RosSession, json_arg, wait_until

from msg_defs import DIAGNOSTICS, IMU

pytestmark = pytest.mark.ros

PUBLISHER = REPO_ROOT / "tests" / "support" / "fixtures_publisher.py"
SUBSCRIBER = REPO_ROOT / "tests" / "support" / "fixtures_subscriber.py"


def _rwbr(env: dict[str, str], *args: str, timeout: float = 60.0) -> subprocess.CompletedProcess:
    """``rwbr args...``; past ``timeout`` it is stopped with SIGABRT, so that the Python fault
    handler prints where every thread of it hung (a CI replay once hung silently), and the
    test fails with that in its message."""
    cmd = [sys.executable, "-m", "rwbr_tools.cli", *args]
    env = {**env, "PYTHONFAULTHANDLER": "1"}
    with subprocess.Popen(
        cmd, env=env, cwd=REPO_ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    ) as proc:
        try:
            out, err = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGABRT)
            out, err = proc.communicate(timeout=30)
            pytest.fail(f"rwbr {' '.join(args)} still running after {timeout} s:\n{err[-6000:]}")
    return subprocess.CompletedProcess(cmd, proc.returncode, out, err)


def _rosbags_signatures(bag: Path) -> dict[str, list[list[Any]]]:
    """Per topic, signatures of the messages as rosbags' directory Reader decodes them."""
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    out: dict[str, list[list[Any]]] = {}
    with Reader(bag) as reader:
        for conn, _t, raw in reader.messages():
            if conn.topic == DIAGNOSTICS.name:
                continue
            msg = store.deserialize_cdr(raw, conn.msgtype)
            out.setdefault(conn.topic, []).append(signature(conn.msgtype, msg))
    return out


def _assert_matches(got: list[list[Any]], want: list[list[Any]], topic: str) -> None:
    for i, (g, w) in enumerate(zip(got, want, strict=False)):
        assert same_signature(g, w), f"{topic} message {i}: bag {g} != published {w}"


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Any:
    """Record 2 s of the fixture publisher; yields (bag dir, manifest, ROS session)."""
    tmp = tmp_path_factory.mktemp("recorded")
    ros = RosSession(tmp)
    try:
        bag = tmp / "bag"
        rec = ros.start_module("rwbr_bag.recorder_node", ["-o", str(bag), "--flush-period", "0.5"])
        manifest = tmp / "manifest.json"
        pub = ros.start_script(
            PUBLISHER,
            [
                "--duration",
                "2.0",
                "--manifest",
                str(manifest),
                "--wait-subscribers",
                "20",
                "--wait-recorder",
            ],
        )
        assert pub.wait(timeout=60) == 0, pub.output()
        assert rec.stop(timeout=20) == 0, rec.output()
        yield bag, json.loads(manifest.read_text()), ros, rec
    finally:
        ros.close()


def test_round_trip_every_message_in_order(recorded: Any) -> None:
    bag, manifest, _ros, rec = recorded
    sent: dict[str, list[list[Any]]] = manifest["topics"]
    assert sum(len(v) for v in sent.values()) > 1000

    # rosbags directory reader (metadata.yaml + .mcap): counts, order, stamps, content
    got = _rosbags_signatures(bag)
    for topic, want in sent.items():
        assert len(got.get(topic, [])) == len(want), (topic, rec.output())
        _assert_matches(got[topic], want, topic)

    # metadata.yaml agrees
    from rwbr_bag.metadata import read_metadata

    meta = read_metadata(bag)
    for topic, want in sent.items():
        assert meta.topic(topic).message_count == len(want)
    assert meta.topic(DIAGNOSTICS.name).message_count >= 1  # the recorder's own diagnostics

    # rosbags AnyReader on the bare .mcap file
    from rosbags.highlevel import AnyReader

    mcaps = sorted(bag.glob("*.mcap"))
    assert len(mcaps) == 1
    any_got: dict[str, list[list[Any]]] = {}
    with AnyReader([mcaps[0]]) as reader:
        for conn, _t, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            if conn.topic == DIAGNOSTICS.name:
                keys = {kv.key for kv in msg.status[0].values}
                assert "received" in keys and f"written {IMU.name}" in keys
                continue
            any_got.setdefault(conn.topic, []).append(signature(conn.msgtype, msg))
    for topic, want in sent.items():
        assert len(any_got[topic]) == len(want)
        _assert_matches(any_got[topic], want, topic)

    # mcap-ros2-support's decoder, and the MCAP-level timestamps
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    ros2_got: dict[str, list[list[Any]]] = {}
    last_log: dict[str, int] = {}
    with open(mcaps[0], "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for schema, channel, message, ros_msg in reader.iter_decoded_messages():
            topic = channel.topic
            assert message.publish_time <= message.log_time  # sent before received
            assert message.log_time >= last_log.get(topic, 0)
            last_log[topic] = message.log_time
            if topic != DIAGNOSTICS.name:
                ros2_got.setdefault(topic, []).append(signature(schema.name, ros_msg))
    for topic, want in sent.items():
        assert len(ros2_got[topic]) == len(want)
        _assert_matches(ros2_got[topic], want, topic)


def test_info_lists_counts(recorded: Any) -> None:
    bag, manifest, ros, _rec = recorded
    res = _rwbr(ros.env, "bag", "info", str(bag))
    assert res.returncode == 0, res.stderr
    for topic, want in manifest["topics"].items():
        line = next(ln for ln in res.stdout.splitlines() if f"Topic: {topic} " in ln)
        assert f"Count: {len(want):>7}" in line, line
    assert "WARNING" not in res.stdout


def test_sigkill_then_recover_keeps_a_prefix(tmp_path: Path) -> None:
    with RosSession(tmp_path) as ros:
        bag = tmp_path / "killed"
        rec = ros.start_module(
            "rwbr_bag.recorder_node",
            ["-o", str(bag), "--flush-period", "0.2", "--chunk-size", "16384"],
        )
        manifest = tmp_path / "manifest.json"
        pub = ros.start_script(
            PUBLISHER,
            [
                "--duration",
                "4.0",
                "--manifest",
                str(manifest),
                "--ack-timeout",
                "1.0",
                "--wait-recorder",
            ],
        )
        mcap = bag / "killed_0.mcap"
        wait_until(
            lambda: mcap.exists() and mcap.stat().st_size > 40_000, 30, what="chunks on disk"
        )
        assert pub.running(), "publisher finished before the kill: nothing would be lost"
        rec.send_signal(signal.SIGKILL)
        rec.wait(timeout=10)
        assert pub.wait(timeout=60) == 0, pub.output()
        assert not (bag / "metadata.yaml").exists()

        info = _rwbr(ros.env, "bag", "info", str(bag))  # exit 1: readable but incomplete
        assert info.returncode == 1 and "WARNING" in info.stdout, info.stdout + info.stderr
        assert "incomplete: no footer" in info.stdout, info.stdout

        res = _rwbr(ros.env, "bag", "recover", str(bag))
        assert res.returncode == 0, res.stderr
        assert "kept" in res.stdout

    sent: dict[str, list[list[Any]]] = json.loads(manifest.read_text())["topics"]
    got = _rosbags_signatures(bag)
    kept = sum(len(v) for v in got.values())
    published = sum(len(v) for v in sent.values())
    assert 0 < kept < published
    assert f"kept {kept + len(_diag_messages(bag))} messages" in res.stdout
    for topic, msgs in got.items():
        assert len(msgs) <= len(sent[topic])
        _assert_matches(msgs, sent[topic][: len(msgs)], topic)  # a prefix, same order/content


def _diag_messages(bag: Path) -> list[bytes]:
    from rwbr_bag.reader import iter_messages

    return [m.data for m in iter_messages(bag, [DIAGNOSTICS.name])]


def _replay_once(recorded: Any, tmp: Path) -> tuple[list[float], float, float]:
    """Replay the recorded bag to a subscriber process: the sorted spacing errors (s), and the
    time spans (s) of the messages as received and as recorded."""
    from rwbr_bag.reader import iter_messages

    bag, _manifest, ros, _rec = recorded
    msgs = list(iter_messages(bag))
    topics = sorted({m.topic for m in msgs})
    expect = {t: sum(1 for m in msgs if m.topic == t) for t in topics}
    tmp.mkdir(parents=True, exist_ok=True)
    out = tmp / "sub.json"
    sub = ros.start_script(
        SUBSCRIBER,
        ["--topics", *topics, "--out", str(out), "--expect", json_arg(expect), "--timeout", "60"],
    )
    for t in topics:
        ros.probe.wait_for_subscribers(t)
    res = _rwbr(ros.env, "replay", str(bag), "--wait-for-subscribers", "10", "--nice", "-10")
    assert res.returncode == 0, res.stdout + res.stderr
    assert sub.wait(timeout=60) == 0, sub.output()
    got: dict[str, list[list[Any]]] = json.loads(out.read_text())

    # same bytes, same order, per topic (DDS may pad a payload with zeros to a multiple of 4)
    for t in topics:
        want = [m.data for m in msgs if m.topic == t]
        assert len(got[t]) == len(want), t
        for i, (g, data) in enumerate(zip(got[t], want, strict=True)):
            padded = data + b"\0" * (-len(data) % 4)
            ok = {hashlib.sha1(data).hexdigest(), hashlib.sha1(padded).hexdigest()}
            assert g[2] in ok, f"{t} message {i}: {g[3]} bytes received, {len(data)} recorded"
    # spacing: receive-time gaps at the subscriber vs log-time gaps in the bag
    index = dict.fromkeys(topics, 0)
    recv, sent = [], []
    for m in msgs:
        recv.append(got[m.topic][index[m.topic]][0])
        sent.append(got[m.topic][index[m.topic]][1])
        index[m.topic] += 1
    errors = sorted(
        abs((recv[k] - recv[k - 1]) - (msgs[k].log_time_ns - msgs[k - 1].log_time_ns)) * 1e-9
        for k in range(1, len(msgs))
    )
    send_errors = sorted(
        abs((sent[k] - sent[k - 1]) - (msgs[k].log_time_ns - msgs[k - 1].log_time_ns)) * 1e-9
        for k in range(1, len(msgs))
    )
    p99 = errors[int(0.99 * (len(errors) - 1))]
    print(
        f"replay spacing error p99: {p99 * 1e3:.3f} ms at the subscriber, "
        f"{send_errors[int(0.99 * (len(errors) - 1))] * 1e3:.3f} ms at the sender; {res.stdout}"
    )
    span_recv = (max(recv) - min(recv)) * 1e-9
    span_bag = (msgs[-1].log_time_ns - msgs[0].log_time_ns) * 1e-9
    return errors, span_recv, span_bag


def test_replay_reproduces_messages_and_timing(recorded: Any, tmp_path: Path) -> None:
    # every message, same bytes, same order (checked inside); and the bag's pace: the replay
    # neither bursts nor drags (its p99 spacing error is printed, `pytest -s`, not asserted: it
    # depends on the load of the host)
    errors, span_recv, span_bag = _replay_once(recorded, tmp_path / "a")
    assert abs(span_recv - span_bag) < 0.1 * span_bag + 0.2, (span_recv, span_bag)
    assert errors[len(errors) // 2] < 0.005, f"median spacing error {errors[len(errors) // 2]}"
