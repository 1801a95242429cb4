"""UDP packet format between the hardware bridge and the robot (pure, no rclpy).

All fields little-endian, one packet per datagram.

State, robot -> bridge (60 bytes): ``<4sB3xIqddddd``
    magic b"RWBS", version 1, 3 pad bytes, seq (uint32, +1 per packet), t_ns (int64, robot
    clock), phi (rad), phi_dot (rad/s), theta (rad), theta_dot (rad/s), tau_applied (N m).
Command, bridge -> robot (28 bytes): ``<4sB3xIqd``
    magic b"RWBC", version 1, 3 pad bytes, seq (uint32), t_ns (int64: robot time of the state
    the command was computed from), tau (N m).

A receiver rejects (and counts) a datagram of the wrong size, magic or version (``malformed``),
non-finite values (``non_finite``), a sequence number not above the last accepted one
(``out_of_order``, with uint32 wrap-around) and, for states, a packet whose one-way age exceeds
the timeout (``stale``; the age is measured against the smallest receive-minus-send offset seen,
so the two clocks need not be synchronised).
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass

VERSION = 1
STATE_FMT = struct.Struct("<4sB3xIqddddd")
CMD_FMT = struct.Struct("<4sB3xIqd")
STATE_MAGIC = b"RWBS"
CMD_MAGIC = b"RWBC"


class BadPacket(ValueError):
    """A datagram that must be dropped; ``reason`` is a short key for counters."""

    def __init__(self, reason: str, detail: str) -> None:
        super().__init__(f"{reason}: {detail}")
        self.reason = reason


@dataclass(frozen=True)
class StatePacket:
    seq: int
    t_ns: int
    phi: float
    phi_dot: float
    theta: float
    theta_dot: float
    tau_applied: float


@dataclass(frozen=True)
class CommandPacket:
    seq: int
    t_ns: int
    tau: float


def pack_state(p: StatePacket) -> bytes:
    return STATE_FMT.pack(
        STATE_MAGIC,
        VERSION,
        p.seq & 0xFFFFFFFF,
        p.t_ns,
        p.phi,
        p.phi_dot,
        p.theta,
        p.theta_dot,
        p.tau_applied,
    )


def pack_command(p: CommandPacket) -> bytes:
    return CMD_FMT.pack(CMD_MAGIC, VERSION, p.seq & 0xFFFFFFFF, p.t_ns, p.tau)


def _check(data: bytes, fmt: struct.Struct, magic: bytes) -> tuple:
    if len(data) != fmt.size:
        raise BadPacket("malformed", f"{len(data)} bytes, expected {fmt.size}")
    fields = fmt.unpack(data)
    if fields[0] != magic or fields[1] != VERSION:
        raise BadPacket("malformed", f"magic {fields[0]!r} version {fields[1]}")
    if not all(math.isfinite(v) for v in fields[4:]):
        raise BadPacket("non_finite", "non-finite value")
    return fields


def unpack_state(data: bytes) -> StatePacket:
    f = _check(data, STATE_FMT, STATE_MAGIC)
    return StatePacket(*f[2:])


def unpack_command(data: bytes) -> CommandPacket:
    f = _check(data, CMD_FMT, CMD_MAGIC)
    return CommandPacket(*f[2:])


def seq_newer(seq: int, last: int | None) -> bool:
    """True if ``seq`` is after ``last`` (uint32 serial-number arithmetic)."""
    return last is None or 0 < ((seq - last) & 0xFFFFFFFF) < 0x80000000


@dataclass
class Receiver:
    """Ordering and staleness checks of a packet stream (times in ns)."""

    timeout_ns: int
    last_seq: int | None = None
    min_offset: int | None = None

    def accept(self, seq: int, t_ns: int, rx_ns: int) -> None:
        """Raise BadPacket(out_of_order | stale) or record the packet as accepted."""
        if not seq_newer(seq, self.last_seq):
            raise BadPacket("out_of_order", f"seq {seq} after {self.last_seq}")
        offset = rx_ns - t_ns
        if self.min_offset is None or offset < self.min_offset:
            self.min_offset = offset
        age = offset - self.min_offset
        if age > self.timeout_ns:
            raise BadPacket("stale", f"{age * 1e-6:.1f} ms old")
        self.last_seq = seq
