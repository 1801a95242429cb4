"""The bridge's receiver state machine (pure): which boot of the board it follows, ordering,
staleness, physical plausibility, loss counting and re-sync. Times in ns (receipt) and us (board).

The board stamps every frame with its time since boot ``t_us`` and a random ``boot_id`` drawn at
each boot. The tracker follows one *session* (a boot id and its clock):

- a state of the session is accepted if its board time is newer than the last accepted one, and
  the board clock has not run ahead of the receiver's clock by more than ``max_lead_s``: its
  one-way offset (receipt minus board time) is at most ``max_lead_s`` below the smallest of the
  session (a frame claiming a far-future time is refused: it cannot push the session ahead of
  the real board and make its real samples look old). Measured against the session's offset,
  not the last sample's, a burst that a stalled sender delivers at once, with a lost frame in
  it, is not a clock step (tests/core/test_hw_link.py::test_a_late_burst_is_not_a_clock_step);
- it is ``stale`` if its one-way age (receive minus board time, minus the smallest such offset of
  the session) exceeds ``state_timeout_s``;
- samples of another boot id, or of the same one but stepped back by more than ``max_step_back_s``
  or ahead by more than ``max_lead_s``, are refused (``other_boot`` / ``clock_step``) and feed a
  *candidate* session (up to 8 are followed at once); ``confirm`` mutually consistent samples of
  a candidate (same boot id, board time advancing like the receiver's clock) make it the session
  (a re-sync: board rebooted, clock stepped). A single datagram can therefore never take the
  session over or lock it out.

Values beyond the physical limits (:class:`StateLimits`, parameters of the bridge) are refused
(``absurd``) before any of this. Lost frames are counted from the gaps in MAVLink's 8-bit
sequence number of the session's frames (``frames_lost`` = gaps minus late arrivals): only a
frame the session accepts moves the sequence on, and a late frame counts only if its number
was counted missing, so injected frames can neither make ``frames_lost`` negative nor inflate
it (tests/hostile/test_counters.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

MAX_CANDIDATES = 8  # chains followed at once: hostile datagrams cannot starve the real one
SEQ_HALF = 128  # MAVLink's 8-bit sequence: a number up to this far behind the newest is late


@dataclass(frozen=True)
class StateLimits:
    """Physically possible ranges of the robot's reported state (bridge parameters)."""

    max_abs_phi: float = math.pi / 2
    max_abs_phi_dot: float = 50.0
    max_abs_theta: float = 1e7
    max_abs_theta_dot: float = 2000.0
    max_abs_tau: float = 20.0

    def __post_init__(self) -> None:
        for k, v in vars(self).items():
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"state limit {k} must be finite and > 0, got {v!r}")

    def violation(
        self, phi: float, phi_dot: float, theta: float, theta_dot: float, tau: float
    ) -> str:
        """'' if plausible, else which value is not."""
        for name, v, lim in (
            ("phi", phi, self.max_abs_phi),
            ("phi_dot", phi_dot, self.max_abs_phi_dot),
            ("theta", theta, self.max_abs_theta),
            ("theta_dot", theta_dot, self.max_abs_theta_dot),
            ("tau_applied", tau, self.max_abs_tau),
        ):
            if not (math.isfinite(v) and abs(v) <= lim):
                return f"{name}={v!r} beyond {lim}"
        return ""


@dataclass
class _Chain:
    boot_id: int
    t_us: int
    rx_ns: int
    n: int = 1


@dataclass
class Verdict:
    """What the tracker made of one sample."""

    accepted: bool
    reason: str = ""  # counter key when refused
    resynced: bool = False  # this sample started a new session
    age_s: float = 0.0


@dataclass
class SessionTracker:
    """Follows one session of the board (see the module docstring)."""

    state_timeout_s: float = 0.1
    max_lead_s: float = 0.02
    max_step_back_s: float = 0.25
    confirm: int = 3
    boot_id: int | None = None
    last_t_us: int = 0
    last_rx_ns: int = 0
    min_offset_ns: int | None = None
    last_seq: int | None = None
    frames_missing: int = 0
    frames_late: int = 0
    seq_count: int = 0  # the newest accepted sequence number, unwrapped
    missing: set[int] = field(default_factory=set)  # unwrapped numbers counted missing
    resyncs: int = 0
    #: which rule refused the sample that confirmed the new session at the last re-sync:
    #: other_boot, step_back (same boot, clock stepped back) or lead (same boot, clock ahead)
    last_resync_rule: str = ""
    candidates: list[_Chain] = field(default_factory=list)
    kinds_last_t: dict[str, int] = field(default_factory=dict)

    def _consistent(self, t_us: int, rx_ns: int, last_t: int, last_rx: int) -> bool:
        dt_board = (t_us - last_t) * 1000
        return dt_board > 0 and dt_board <= (rx_ns - last_rx) + self.max_lead_s * 1e9

    def _within_lead(self, t_us: int, rx_ns: int) -> bool:
        """The board clock is not ahead of the receiver's by more than the lead (module
        docstring); before the session has an offset, against the last accepted sample."""
        if self.min_offset_ns is None:
            return self._consistent(t_us, rx_ns, self.last_t_us, self.last_rx_ns)
        return rx_ns - t_us * 1000 >= self.min_offset_ns - self.max_lead_s * 1e9

    def _feed_candidate(self, boot_id: int, t_us: int, rx_ns: int, rule: str) -> bool:
        """Extend the candidate chain this sample fits (or start one); True on a re-sync.
        ``rule``: why the session refused the sample (kept as ``last_resync_rule``)."""
        for c in self.candidates:
            if c.boot_id == boot_id and self._consistent(t_us, rx_ns, c.t_us, c.rx_ns):
                c.n += 1
                c.t_us, c.rx_ns = t_us, rx_ns
                break
        else:
            if len(self.candidates) >= MAX_CANDIDATES:  # drop the stalest chain
                self.candidates.remove(min(self.candidates, key=lambda x: x.rx_ns))
            c = _Chain(boot_id, t_us, rx_ns)
            self.candidates.append(c)
        if c.n < self.confirm:
            return False
        self.resyncs += self.boot_id is not None
        self.last_resync_rule = rule
        self.boot_id = boot_id
        self.last_t_us, self.last_rx_ns = t_us, rx_ns
        self.min_offset_ns = None
        self.last_seq = None
        self.missing = set()
        self.kinds_last_t = {}
        self.candidates = []
        return True

    def state(self, boot_id: int, t_us: int, rx_ns: int, seq: int) -> Verdict:
        """Judge a state sample (board time ``t_us``, received at ``rx_ns``, MAVLink ``seq``)."""
        resynced = False
        if boot_id != self.boot_id:
            if not self._feed_candidate(boot_id, t_us, rx_ns, "other_boot"):
                return Verdict(False, "other_boot" if self.boot_id is not None else "syncing")
            resynced = True
        elif t_us <= self.last_t_us:
            if (self.last_t_us - t_us) * 1e-6 > self.max_step_back_s:
                if not self._feed_candidate(boot_id, t_us, rx_ns, "step_back"):
                    return Verdict(False, "clock_step")
                resynced = True
            else:
                self.count_late(seq)
                return Verdict(False, "out_of_order")
        elif not self._within_lead(t_us, rx_ns):
            if not self._feed_candidate(boot_id, t_us, rx_ns, "lead"):
                return Verdict(False, "clock_step")
            resynced = True
        offset = rx_ns - t_us * 1000
        if self.min_offset_ns is None or offset < self.min_offset_ns:
            self.min_offset_ns = offset
        age = (offset - self.min_offset_ns) * 1e-9
        self.count_seq(seq)
        if age > self.state_timeout_s:
            return Verdict(False, "stale", age_s=age)
        self.last_t_us, self.last_rx_ns = t_us, rx_ns
        self.candidates = []
        return Verdict(True, resynced=resynced, age_s=age)

    def other(self, kind: str, boot_id: int, t_us: int, seq: int) -> Verdict:
        """Judge a non-state frame of the board (telemetry, heartbeat): same session, in order."""
        if boot_id != self.boot_id:
            return Verdict(False, "other_boot" if self.boot_id is not None else "syncing")
        last = self.kinds_last_t.get(kind, -1)
        if t_us <= last:
            self.count_late(seq)
            return Verdict(False, "out_of_order")
        if t_us > self.last_t_us + self.max_lead_s * 1e6 + 1e6:
            return Verdict(False, "clock_step")
        self.count_seq(seq)
        self.kinds_last_t[kind] = t_us
        return Verdict(True)

    @property
    def frames_lost(self) -> int:
        """Frames of the session that never arrived (gaps minus late arrivals)."""
        return self.frames_missing - self.frames_late

    def count_seq(self, seq: int) -> None:
        """Loss accounting of a frame the session accepted (MAVLink's 8-bit ``seq``): a forward
        gap counts the frames in it missing; an older ``seq`` is taken as late (count_late)."""
        if self.last_seq is None:
            self.last_seq = seq
            return
        gap = (seq - self.last_seq - 1) % 256
        if gap >= SEQ_HALF:  # older than the newest
            self.count_late(seq)
            return
        self.missing.update(range(self.seq_count + 1, self.seq_count + 1 + gap))
        self.frames_missing += gap
        self.seq_count += gap + 1
        self.last_seq = seq
        self.missing = {m for m in self.missing if m > self.seq_count - SEQ_HALF}

    def count_late(self, seq: int) -> None:
        """A frame older than the newest: late (one counted missing arrived after all) if its
        number was counted missing; otherwise a copy or a stranger, not counted."""
        if self.last_seq is None:
            return
        behind = (self.last_seq - seq) % 256
        n = self.seq_count - behind
        if 0 < behind < SEQ_HALF and n in self.missing:
            self.missing.discard(n)
            self.frames_late += 1
