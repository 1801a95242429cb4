"""The MAVLink 2 link of rwbr_hw (pure cores): generated code is current, key files, every
rejection of LinkRx, the session tracker (sync, order, staleness, re-sync, loss accounting), and
a fuzz of the bridge's full datagram check (BoardReceiver) with hostile datagrams interleaved
with a real stream: none accepted, every real one accepted."""

from __future__ import annotations

import filecmp
import os
import random
import stat
from pathlib import Path

import pymavlink
import pytest

from rwbr_hw.board_emulator import FUZZ_MARK_PHI, Fuzzer
from rwbr_hw.keyfile import KeyFileError, load_key, write_key
from rwbr_hw.link import (
    BOARD_COMPONENT,
    BOARD_SYSTEM,
    NEW_STREAM_LIMIT,
    LinkError,
    LinkRx,
    LinkTx,
    signing_timestamp,
)
from rwbr_hw.mavlink import generate
from rwbr_hw.receiver import BoardReceiver
from rwbr_hw.session import SessionTracker, StateLimits

REPO = Path(__file__).resolve().parents[2]
KEY = bytes(range(32))
T0 = signing_timestamp(1.8e9)
BOARD = ("127.0.0.1", 47001)


def _tx(key=KEY, system=BOARD_SYSTEM, link_id=3, ts=T0):
    clock = [ts]
    tx = LinkTx(system, BOARD_COMPONENT, key, link_id, clock=lambda: clock[0])
    return tx, clock


def _rx(key=KEY, clock=None, **kw):
    """A receiver whose clock is ``clock[0]`` (the sender's) or fixed at T0."""
    now = (lambda: clock[0]) if clock is not None else (lambda: T0)
    return LinkRx(key, BOARD_SYSTEM, BOARD_COMPONENT, clock=now, **kw)


def _state(tx, t_us=1000, boot=7, phi=0.1, **kw):
    v = {"phi_dot": 0.0, "theta": 0.0, "theta_dot": 0.0, "tau": 0.0, **kw}
    return tx.pack(
        tx.encoder.rwbr_state_encode(
            t_us, boot, phi, v["phi_dot"], v["theta"], v["theta_dot"], v["tau"], 1
        )
    )


def _reason(rx, data):
    with pytest.raises(LinkError) as e:
        rx.decode(data)
    return e.value.reason


# --- generated code -------------------------------------------------------------------------


def test_generated_code_is_current(tmp_path):
    generate.generate(tmp_path)
    py = tmp_path / generate.PY_OUT
    assert py.read_bytes() == (REPO / generate.PY_OUT).read_bytes()
    new_c, old_c = tmp_path / generate.C_OUT, REPO / generate.C_OUT
    new_files = sorted(p.relative_to(new_c) for p in new_c.rglob("*") if p.is_file())
    old_files = sorted(p.relative_to(old_c) for p in old_c.rglob("*") if p.is_file())
    assert new_files == old_files
    for rel in new_files:
        a = [x for x in (new_c / rel).read_text().splitlines() if "MAVLINK_BUILD_DATE" not in x]
        b = [x for x in (old_c / rel).read_text().splitlines() if "MAVLINK_BUILD_DATE" not in x]
        assert a == b, (
            f"{rel} differs from a fresh mavgen run: run python -m rwbr_hw.mavlink.generate"
        )


def test_minimal_xml_is_pymavlinks_own():
    theirs = Path(pymavlink.__file__).parent / "dialects" / "v20" / "minimal.xml"
    assert filecmp.cmp(REPO / "rwbr_hw" / "mavlink" / "minimal.xml", theirs, shallow=False)


# --- key file ------------------------------------------------------------------------------


def test_key_file_round_trip_mode_and_refusals(tmp_path):
    p = tmp_path / "k.key"
    key = write_key(p)
    assert stat.S_IMODE(p.stat().st_mode) == 0o600
    assert load_key(p) == key and len(key) == 32
    with pytest.raises(KeyFileError, match="exists: not overwriting"):
        write_key(p)
    with pytest.raises(KeyFileError, match="cannot read key file"):
        load_key(tmp_path / "missing.key")
    os.chmod(p, 0o644)
    with pytest.raises(KeyFileError, match=r"accessible by group/others .*chmod 600"):
        load_key(p)
    bad = tmp_path / "bad.key"
    bad.write_text("abc\n")
    os.chmod(bad, 0o600)
    with pytest.raises(KeyFileError, match="64 hex digits"):
        load_key(bad)


# --- LinkRx ----------------------------------------------------------------------------------


def test_round_trip_signed_and_unsigned():
    tx, _ = _tx()
    f = _rx().decode(_state(tx, t_us=123, phi=0.25))
    assert f.signed and f.link_id == 3 and f.msg.t_us == 123
    assert f.msg.phi == pytest.approx(0.25)
    ptx = LinkTx(BOARD_SYSTEM, BOARD_COMPONENT, None)
    g = LinkRx(None, BOARD_SYSTEM, BOARD_COMPONENT, allow_unsigned=True).decode(_state(ptx))
    assert not g.signed
    with pytest.raises(ValueError, match="explicitly"):
        LinkRx(None, BOARD_SYSTEM, BOARD_COMPONENT)


def test_every_rejection_reason():
    tx, clock = _tx()
    rx = _rx()
    good = _state(tx)
    assert _reason(rx, b"") == "malformed"
    assert _reason(rx, b"\xfe" + good[1:]) == "malformed"  # MAVLink 1 start byte
    assert _reason(rx, good[:-1]) == "malformed"
    assert _reason(rx, good + b"\x00") == "malformed"
    flags = bytearray(good)
    flags[2] |= 0x02
    assert _reason(rx, bytes(flags)) == "malformed"
    crc = bytearray(good)
    crc[12] ^= 0x10  # a payload byte: the CRC no longer matches
    assert _reason(rx, bytes(crc)) == "bad_crc"
    other, _ = _tx(key=bytes(32))
    assert _reason(rx, _state(other)) == "bad_signature"
    sig = bytearray(good)
    sig[-1] ^= 1
    assert _reason(rx, bytes(sig)) == "bad_signature"
    plain = LinkTx(BOARD_SYSTEM, BOARD_COMPONENT, None)
    assert _reason(rx, _state(plain)) == "unsigned"
    wrong, _ = _tx(system=9)
    assert _reason(rx, _state(wrong)) == "wrong_system"
    rx.decode(good)
    assert _reason(rx, good) == "replay"  # the same frame again
    old, _ = _tx(link_id=9, ts=T0 - NEW_STREAM_LIMIT - 1)
    assert _reason(rx, _state(old)) == "old_stream"
    future, _ = _tx(link_id=10, ts=T0 + 21 * 1000)  # 0.21 s: beyond max_ahead_s (0.2 s)
    assert _reason(rx, _state(future)) == "future_timestamp"
    clock[0] += 10
    rx.decode(_state(tx))  # the real stream goes on


def test_reordered_frame_is_not_a_replay_but_a_copy_is():
    tx, clock = _tx()
    rx = _rx(clock=clock)
    a = _state(tx, t_us=1)
    clock[0] += 100
    b = _state(tx, t_us=2)
    rx.decode(b)
    assert rx.decode(a).msg.t_us == 1  # late, new timestamp: the session tracker judges order
    assert _reason(rx, a) == "replay"
    clock[0] += 60_000  # 0.6 s later: a is beyond the reorder window
    rx.decode(_state(tx, t_us=3))
    assert _reason(rx, b) == "replay"


def test_a_forged_huge_timestamp_cannot_lock_the_stream():
    """pymavlink 2.4.50 records a stream's timestamp before checking the signature; ours does
    not, so a forged frame with a huge timestamp does not make the real ones replays."""
    tx, clock = _tx()
    rx = _rx()
    rx.decode(_state(tx))
    forged = bytearray(_state(tx))
    forged[-12:-6] = (2**47).to_bytes(6, "little")  # timestamp far ahead, signature now wrong
    assert _reason(rx, bytes(forged)) == "bad_signature"
    clock[0] += 1
    assert rx.decode(_state(tx)).signed


# --- session tracker -----------------------------------------------------------------------


MS = 1_000_000


def _feed(tr, boot, t0_us, rx0_ns, n, seq0=0, period_us=5000):
    out = []
    for i in range(n):
        out.append(tr.state(boot, t0_us + i * period_us, rx0_ns + i * period_us * 1000, seq0 + i))
    return out


def test_sync_order_stale():
    tr = SessionTracker(confirm=3)
    v = _feed(tr, 7, 0, 0, 3)
    assert [x.reason for x in v[:2]] == ["syncing", "syncing"] and v[2].accepted
    assert tr.boot_id == 7 and tr.resyncs == 0
    assert tr.state(7, 10_000, 10 * MS, 3).reason == "out_of_order"  # the same board time again
    assert tr.state(7, 15_000, 15 * MS, 4).accepted
    assert tr.state(7, 20_000, 200 * MS, 5).reason == "stale"  # 180 ms late on the way


def test_one_datagram_cannot_lock_the_session():
    tr = SessionTracker()
    _feed(tr, 7, 0, 0, 3)
    # a far-future board time, a far-past one, another boot id: each refused once...
    assert tr.state(7, 10**12, 15 * MS, 200).reason == "clock_step"
    assert tr.state(7, 10, 16 * MS, 201).reason == "out_of_order"
    assert tr.state(99, 10**9, 17 * MS, 202).reason == "other_boot"
    # ...and the real samples go on being accepted
    assert all(v.accepted for v in _feed(tr, 7, 15_000, 20 * MS, 20, seq0=3))
    assert tr.boot_id == 7 and tr.resyncs == 0
    # a board time just inside max_lead ahead delays the real samples by at most that much
    assert tr.state(7, 115_000 + 20_000, 120 * MS, 23).accepted
    late = _feed(tr, 7, 120_000, 121 * MS, 8, seq0=24)
    assert sum(not v.accepted for v in late) <= 4 and late[-1].accepted


def test_resync_after_reboot_and_after_clock_step():
    tr = SessionTracker(confirm=3)
    _feed(tr, 7, 0, 0, 10)
    v = _feed(tr, 8, 0, 100 * MS, 3)  # rebooted: new boot id, clock from 0
    assert [x.reason for x in v[:2]] == ["other_boot"] * 2
    assert v[2].accepted and v[2].resynced and tr.boot_id == 8 and tr.resyncs == 1
    assert tr.last_resync_rule == "other_boot"  # the rule the bridge's log names
    # the same boot id, clock stepped ahead by 10 s, then back by 10 s
    v = _feed(tr, 8, 10_000_000, 200 * MS, 5, seq0=10)
    assert [x.reason for x in v[:2]] == ["clock_step"] * 2
    assert v[2].resynced and tr.resyncs == 2 and all(x.accepted for x in v[2:])
    assert tr.last_resync_rule == "lead"
    v = _feed(tr, 8, 5000, 300 * MS, 3, seq0=20)
    assert v[2].accepted and v[2].resynced and tr.resyncs == 3
    assert tr.last_resync_rule == "step_back"


def test_a_late_burst_is_not_a_clock_step():
    """A 50 Hz stream whose sender stalls for 100 ms and then sends what it owes at once, with a
    frame lost in the burst: no re-sync, every frame that arrived accepted (the check against the
    last sample alone called the frame after the lost one a clock step)."""
    tr = SessionTracker(confirm=3)
    _feed(tr, 7, 0, 0, 10, period_us=20_000)  # 0..180 ms, received on time
    burst_rx = 290 * MS  # frames of 200..280 ms arrive together at 290 ms; 220 ms is lost
    burst = enumerate((200, 240, 260, 280))
    verdicts = [tr.state(7, t * 1000, burst_rx + i * 10_000, 10 + i) for i, t in burst]
    assert all(v.accepted for v in verdicts), [v.reason for v in verdicts]
    assert tr.resyncs == 0
    # a frame claiming to be 50 ms ahead of the receiver's clock is still refused
    v = tr.state(7, 380_000, burst_rx + 50_000 + 10 * MS, 20)
    assert not v.accepted and v.reason == "clock_step"


def test_loss_counting_with_reordering():
    tr = SessionTracker()
    rng = random.Random(1)
    sent, dropped = [], 0
    for i in range(2000):
        if rng.random() < 0.1 and i > 3:
            dropped += 1
            continue
        sent.append((i, i * 5000, i * 5 * MS + rng.randint(0, 12 * MS)))  # jitter: reorders
    sent.sort(key=lambda s: s[2])
    for i, t_us, rx in sent:
        tr.state(7, t_us, rx, i % 256)
    assert tr.frames_late > 0
    assert tr.frames_lost == dropped


# --- fuzz of the bridge's whole datagram check ---------------------------------------------


def test_fuzz_receiver_refuses_every_hostile_datagram():
    """30,000 hostile datagrams of every kind interleaved with a real board stream: no crash,
    no hostile one accepted, every real state accepted (a replay or far-future time never
    locks the link out)."""
    rng = random.Random(2)
    clock = [T0]
    board = LinkTx(BOARD_SYSTEM, BOARD_COMPONENT, KEY, 5, clock=lambda: clock[0])
    rx = LinkRx(KEY, BOARD_SYSTEM, BOARD_COMPONENT, clock=lambda: clock[0])
    recv = BoardReceiver(rx, SessionTracker(), StateLimits(), BOARD)
    fuzz = Fuzzer(KEY, random.Random(3))
    fuzz.insider.clock = fuzz.stranger.clock = fuzz.wrong.clock = lambda: clock[0]
    fuzz.ahead.clock = lambda: clock[0] + 3600 * 10**5
    real_ok = real_n = hostile = 0
    rx_ns = 0
    t_us = 0
    while hostile < 30_000:
        t_us += 5000
        rx_ns += 5 * MS
        clock[0] += 500
        frame = _state(board, t_us=t_us, boot=11, phi=0.01 * rng.random())
        fuzz.remember(frame)
        r = recv.accept(frame, BOARD, rx_ns)
        real_n += 1
        real_ok += r.accepted
        for _ in range(rng.randint(1, 12)):
            _, data = fuzz.make(11, t_us)
            if rng.random() < 0.05:
                data = bytes(rng.getrandbits(8) for _ in range(rng.randint(0, 64))) + data
            addr = BOARD if rng.random() > 0.03 else ("127.0.0.1", 50000)
            r = recv.accept(data, addr, rx_ns + rng.randint(0, 4 * MS))
            hostile += 1
            assert not (
                r.accepted
                and r.kind == "state"
                and r.msg.phi == pytest.approx(FUZZ_MARK_PHI, abs=1e-6)
            ), (r, fuzz.sent)
            assert not r.accepted or r.kind != "state", (r.reason, r.msg)
    assert real_n - real_ok <= 3  # the first samples confirm the session
    assert min(fuzz.sent.values()) > 1000, fuzz.sent  # every kind was tried


def test_receiver_refuses_other_sources_absurd_values_and_unexpected_messages():
    tx, clock = _tx()
    limits = StateLimits(max_abs_phi=0.5, max_abs_phi_dot=5.0)
    recv = BoardReceiver(_rx(), SessionTracker(confirm=1), limits, BOARD)
    assert recv.accept(_state(tx, t_us=1), ("127.0.0.1", 47002), 0).reason == "source"
    assert recv.accept(_state(tx, t_us=1), ("127.0.0.2", 47001), 0).reason == "source"
    clock[0] += 1
    assert recv.accept(_state(tx, t_us=1, phi=0.6), BOARD, 0).reason == "absurd"  # a limit
    clock[0] += 1
    assert recv.accept(_state(tx, t_us=1, phi_dot=-2e30), BOARD, 0).reason == "absurd"
    clock[0] += 1
    ok = recv.accept(_state(tx, t_us=1, phi=0.4), BOARD, 0)
    assert ok.accepted and ok.first_of_session
    clock[0] += 1
    cmd = tx.pack(tx.encoder.rwbr_torque_cmd_encode(1, 7, 0.1))  # the board never sends one
    assert recv.accept(cmd, BOARD, 1).reason == "unexpected_message"
    tel = [0.0] * 12
    clock[0] += 1
    t = tx.pack(tx.encoder.rwbr_control_telemetry_encode(2, 7, *tel, 0, 0))
    assert recv.accept(t, BOARD, 2).reason == "unexpected_message"  # plant split: not expected
    loose = BoardReceiver(_rx(), SessionTracker(), limits, BOARD, check_source_port=False)
    assert loose.accept(_state(tx, t_us=9), ("127.0.0.1", 50000), 0).reason == "syncing"
    with pytest.raises(ValueError, match="max_abs_tau must be finite and > 0"):
        StateLimits(max_abs_tau=0.0)
