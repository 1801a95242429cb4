"""Everything the bridge checks about one datagram from the board, as a pure core (no rclpy):
source address, the link (rwbr_hw.link: framing, CRC, signature, replay, system id), physical
limits and the board's session (rwbr_hw.session). The bridge node publishes only what
:meth:`BoardReceiver.accept` returns as accepted; the fuzz tests drive this same object.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from rwbr_hw.link import ROLE_BOARD, LinkError, LinkRx
from rwbr_hw.mavlink import rwbr_dialect as dialect
from rwbr_hw.session import SessionTracker, StateLimits, Verdict

STATE, TELEMETRY, HEARTBEAT = "state", "telemetry", "heartbeat"


@dataclass(frozen=True)
class Received:
    """The outcome of one datagram: ``kind`` and ``msg`` if accepted, else ``reason``."""

    accepted: bool
    reason: str = ""
    kind: str = ""
    msg: Any = None
    seq: int = 0
    sign_ts: int = 0
    verdict: Verdict | None = None
    first_of_session: bool = False  # a (re-)sync: this sample started a session


class BoardReceiver:
    """Source check + LinkRx + limits + SessionTracker (see the module docstring)."""

    def __init__(
        self,
        rx: LinkRx,
        tracker: SessionTracker,
        limits: StateLimits,
        source: tuple[str, int],
        check_source_port: bool = True,
        telemetry: bool = False,
    ) -> None:
        self.rx = rx
        self.tracker = tracker
        self.limits = limits
        self.source = source
        self.check_source_port = check_source_port
        self.telemetry = telemetry  # controller split: the board's control telemetry is expected

    def _no(self, reason: str) -> Received:
        return Received(False, reason)

    def accept(self, data: bytes, addr: tuple[str, int], rx_ns: int) -> Received:
        """Judge one datagram received from ``addr`` at ``rx_ns``."""
        if addr[0] != self.source[0] or (self.check_source_port and addr[1] != self.source[1]):
            return self._no("source")
        try:
            frame = self.rx.decode(data)
        except LinkError as exc:
            return self._no(exc.reason)
        m = frame.msg
        mid = m.get_msgId()
        t = self.tracker
        if mid == dialect.MAVLINK_MSG_ID_RWBR_STATE:
            if self.limits.violation(m.phi, m.phi_dot, m.theta, m.theta_dot, m.tau_applied):
                return self._no("absurd")
            had = t.boot_id
            v = t.state(m.boot_id, m.t_us, rx_ns, frame.seq)
            if not v.accepted:
                return Received(False, v.reason, STATE, m, frame.seq, frame.sign_ts, v)
            first = v.resynced or had is None
            return Received(True, "", STATE, m, frame.seq, frame.sign_ts, v, first)
        if mid == dialect.MAVLINK_MSG_ID_RWBR_CONTROL_TELEMETRY and self.telemetry:
            vals = (m.x1, m.x2, m.s, m.zeta2, m.u_tsmc, m.u_adp, m.u, m.tau, m.V_c, m.V_c_effort)
            if not all(math.isfinite(x) for x in vals) or abs(m.tau) > self.limits.max_abs_tau:
                return self._no("absurd")
            v = t.other(TELEMETRY, m.boot_id, m.t_us, frame.seq)
            if not v.accepted:
                return Received(False, v.reason, TELEMETRY, m, frame.seq, frame.sign_ts, v)
            return Received(True, "", TELEMETRY, m, frame.seq, frame.sign_ts, v)
        if mid == dialect.MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT and m.role == ROLE_BOARD:
            if m.boot_id == t.boot_id:
                v = t.other(HEARTBEAT, m.boot_id, m.t_us, frame.seq)
                if not v.accepted:
                    return Received(False, v.reason, HEARTBEAT, m, frame.seq, frame.sign_ts, v)
            # a heartbeat of another boot announces a new session; its states confirm it
            return Received(True, "", HEARTBEAT, m, frame.seq, frame.sign_ts)
        return self._no("unexpected_message")
