"""Items 8 and 12: counters and reports that tell the truth.

- ``frames_lost`` never goes negative (nor above the frames really lost) with injected frames;
- ``kappa_valid_fraction`` never exceeds 1 (the monitor takes only 0/1 flags);
- a healthy link is OK in /diagnostics after its first states (the session's "syncing" is not
  a fault), WARN only in a report after a refused datagram;
- a bag with garbage after its footer is reported as such, and recovered;
- ``rwbr up`` ends a run whose plant telemetry stopped (a dead link) and reports the board's
  own fall."""

from __future__ import annotations

import json
import math
import random
import socket
import time
from types import SimpleNamespace

import pytest
from bag_helpers import bag_writer, imu
from hw_helpers import free_udp_port
from hypothesis import given, settings
from hypothesis import strategies as st

from msg_defs.diagnostics import ERROR, OK, WARN, level_of
from rwbr_bag.info import bag_info
from rwbr_bag.recover import recover_bag
from rwbr_hw.session import SessionTracker
from rwbr_tools.up.monitor import TimeGate
from rwbr_tools.up.options import UpOptions
from rwbr_tools.up.run import end_reason

MS = 1_000_000


@settings(max_examples=200, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    loss=st.floats(0.0, 0.3),
    injected=st.lists(
        st.tuples(st.integers(0, 255), st.sampled_from(["past", "future", "heartbeat"])),
        max_size=60,
    ),
)
def test_frames_lost_is_never_negative_with_injected_frames(seed, loss, injected):
    rng = random.Random(seed)
    tr = SessionTracker()
    dropped = 0
    inject = list(injected)
    for i in range(600):
        t_us, rx = i * 5000, i * 5 * MS
        if i > 3 and rng.random() < loss:
            dropped += 1
        elif i == 5:  # the board's heartbeat shares the sequence numbers
            tr.other("heartbeat", 7, t_us, i % 256)
        else:
            tr.state(7, t_us, rx + rng.randint(0, 3 * MS), i % 256)
        if inject and rng.random() < 0.2:  # a frame of the session's boot, refused by it
            seq, kind = inject.pop()
            if kind == "past":  # at or before the session's newest time: refused as late
                tr.state(7, max(0, tr.last_t_us - rng.randint(0, 200_000)), rx, seq)
            elif kind == "future":
                tr.state(7, t_us + rng.randint(10**6, 10**9), rx, seq)
            else:
                tr.other("heartbeat", 7, 0, seq)
    # unguarded: injected older sequence numbers counted as late frames, frames_lost < 0
    assert 0 <= tr.frames_lost <= dropped
    assert tr.frames_late <= tr.frames_missing


def test_kappa_valid_fraction_stays_within_zero_and_one():
    from msg_defs.conversions import RejectedMessage, named_vector_msg
    from rwbr_tools.up.monitor import admit_record

    with pytest.raises(RejectedMessage, match="kappa_valid"):
        admit_record(named_vector_msg(0, ("t", "kappa_valid"), {"t": 1.0, "kappa_valid": 7.0}), ())
    gate = TimeGate(rate=1.0, slack=1.0)
    assert gate.admit(0.0, 100.0) == "" and gate.admit(0.5, 100.5) == ""
    assert gate.admit(1e9, 100.6) == "future"  # one message cannot end the run as "completed"
    assert gate.admit(0.4, 100.7) == "out_of_order" and gate.admit(0.6, 100.7) == ""
    assert gate.admit(math.nan, 100.8) == "non_finite" and gate.last_t == 0.6


@pytest.mark.ros
def test_a_healthy_link_is_ok_after_its_first_states(context, tmp_path):
    from rwbr_hw.bridge_node import HilBridge
    from rwbr_hw.keyfile import write_key
    from rwbr_hw.link import BOARD_COMPONENT, BOARD_SYSTEM, LinkTx

    key = tmp_path / "k.key"
    secret = write_key(key)
    board = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    board.bind(("127.0.0.1", 0))
    listen = free_udp_port()
    port = board.getsockname()[1]
    args = ("-p", f"key_file:={key}", "-p", f"listen_port:={listen}", "-p", f"robot_port:={port}")
    node = HilBridge(context=context(*args))
    tx = LinkTx(BOARD_SYSTEM, BOARD_COMPONENT, secret, link_id=2)
    t0 = time.monotonic()

    def states(n: int) -> None:
        for _ in range(n):
            t_us = round((time.monotonic() - t0) * 1e6)
            m = tx.encoder.rwbr_state_encode(t_us, 4, 0.01, 0.0, 0, 0, 0, 1)
            board.sendto(tx.pack(m), ("127.0.0.1", listen))
            time.sleep(0.005)

    try:
        states(20)
        end = time.monotonic() + 5
        while node.counts["state_received"] < 15 and time.monotonic() < end:
            time.sleep(0.01)
        assert node.link_up and node.counts["rx_rejected_syncing"] >= 2
        (st,) = node._diagnostics()
        assert level_of(st) == OK[0], st.message  # unguarded: WARN for the whole run
        board.sendto(b"\xfd" + bytes(30), ("127.0.0.1", listen))  # one bad datagram
        states(5)
        (st,) = node._diagnostics()
        assert level_of(st) == WARN[0] and "1 datagrams rejected since" in st.message
        states(5)
        (st,) = node._diagnostics()
        assert level_of(st) == OK[0]
        # the board's heartbeats say it takes none of the bridge's frames: a link up one way
        for rejected in (7, 9):
            node._heartbeat()  # a frame of ours to the board
            t_us = round((time.monotonic() - t0) * 1e6)
            hb = tx.encoder.rwbr_link_heartbeat_encode(t_us, 4, 5, rejected, 0, 0)
            board.sendto(tx.pack(hb), ("127.0.0.1", listen))
            states(3)
            (st,) = node._diagnostics()
        assert level_of(st) == ERROR[0] and "takes none of our frames" in st.message
    finally:
        node.shutdown()
        node.destroy_node()
        board.close()


def test_garbage_after_the_footer_is_reported_as_such_and_recovered(tmp_path):
    bag = tmp_path / "bag"
    w = bag_writer(bag)
    for i in range(50):
        w.write("/rwbr/imu", imu(i * 5 * MS, i), i * 5 * MS)
    w.close()
    (path,) = sorted(bag.glob("*.mcap"))
    with open(path, "ab") as f:
        f.write(b"garbage" * 100)
    info = bag_info(bag)
    problems = [p for f in info.files for p in f.problems]
    end = path.stat().st_size - 700
    assert problems == [
        f"700 B after the footer (the file ends at offset {end}): not part of the bag"
    ]
    assert not any("no footer" in p for p in problems)  # unguarded: "incomplete: no footer"
    assert info.message_count == 50
    report = recover_bag(bag)
    assert report.messages_kept == 50 and bag_info(bag).complete


def test_rwbr_up_ends_on_plant_silence_and_counts_the_boards_own_fall(tmp_path):
    from rwbr_hw.up_hw import HwOptions, HwPlan

    opts = UpOptions(duration=20.0, silence_timeout=2.0)
    mon = SimpleNamespace(sim={"t": 3.0, "fell": 0.0}, sim_last_wall=100.0, diag={})
    assert end_reason(opts, mon, set(), 101.0, 90.0, 1000.0) == ""
    # a dead link: the bridge publishes nothing (unguarded: the run went on to its wall limit)
    assert end_reason(opts, mon, set(), 102.5, 90.0, 1000.0) == "silence"
    assert end_reason(opts, mon, set(), 101.0, None, 1000.0) == ""  # not started yet
    mon.sim["fell"] = 1.0
    assert end_reason(opts, mon, set(), 101.0, 90.0, 1000.0) == "fell"
    plan = HwPlan(HwOptions(emulate=True), opts, tmp_path)
    plan.stats.write_text(json.dumps({"fell": True, "t": 4.2}))
    summary = {"fell": False, "completed": True}  # what the bridge's telemetry showed
    plan.complete(summary, SimpleNamespace(diag={}))
    assert summary["fell"] and not summary["completed"]  # unguarded: fell false, completed true
