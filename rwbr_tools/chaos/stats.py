"""Pure statistics of one ``rwbr chaos`` scenario, from what a probe on the robot side received
(no rclpy): stale corrections applied, fallback and recovery times, commands during an input
fault, messages lost, the fall.

Times are integer nanoseconds of the robots' clock (real time: every process on the machine
shares it), so stamps of the controller's telemetry, of the learner's corrections and the
harness's fault times compare directly.

A correction is *stale* at a control instant stamped ``t`` when ``|t - stamp| > horizon``
(rwbr_control.kappa_hold's rule). The controller's telemetry says whether a correction was
applied (``kappa_valid``), which values (``d_alpha1``, ``d_beta1``) and how old it was
(``kappa_age``, so its stamp is ``t - kappa_age``). Each applied correction is looked up among
the corrections the probe received (same values, that stamp within 1 us) and judged by *that
message's own* stamp and horizon, independently of the controller's decision. Without
``kappa_age`` (NaN) the freshest received correction with those values and a stamp not after
``t`` is taken: the smallest possible age, so a step counted stale was certainly stale. An
applied correction that matches no received one (the probe lost it on a lossy link while the
controller got it) is counted as ``unmatched`` and judged by the age the controller reports
against the horizon of the received corrections (the learner gives all the same one).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class ControlRow:
    """One control step as the controller's telemetry reports it."""

    stamp_ns: int
    kappa_valid: bool
    d_alpha1: float
    d_beta1: float
    kappa_age: float = math.nan  # s since the applied correction's stamp (NaN: not reported)


@dataclass(frozen=True)
class KappaRow:
    """One gain correction as received: stamp, values, validity horizon (s)."""

    stamp_ns: int
    d_alpha1: float
    d_beta1: float
    horizon_s: float


@dataclass(frozen=True)
class StaleCheck:
    """Applied corrections checked against their horizon."""

    applied: int  # control steps that applied a correction
    stale: int  # ... of which the correction was older than its horizon
    unmatched: int  # ... of which no received correction had those values
    max_age_s: float  # the largest age of an applied correction (matched ones)


def check_stale(control: Sequence[ControlRow], kappas: Sequence[KappaRow]) -> StaleCheck:
    """Count the control steps that applied a stale correction (see the module docstring)."""
    by_value: dict[tuple[float, float], list[KappaRow]] = {}
    for k in sorted(kappas, key=lambda k: k.stamp_ns):
        by_value.setdefault((k.d_alpha1, k.d_beta1), []).append(k)
    stamps = {v: [k.stamp_ns for k in rows] for v, rows in by_value.items()}
    horizon = max((k.horizon_s for k in kappas), default=None)
    applied = stale = unmatched = 0
    max_age = 0.0
    for row in control:
        if not row.kappa_valid:
            continue
        applied += 1
        k = _applied_correction(row, by_value, stamps)
        if k is None:
            unmatched += 1
            if math.isfinite(row.kappa_age) and horizon is not None:
                max_age = max(max_age, row.kappa_age)
                stale += row.kappa_age > horizon + 1e-9
            continue
        age = (row.stamp_ns - k.stamp_ns) * 1e-9
        max_age = max(max_age, age)
        if abs(row.stamp_ns - k.stamp_ns) > round(k.horizon_s * 1e9):
            stale += 1
    return StaleCheck(applied, stale, unmatched, max_age)


def _applied_correction(
    row: ControlRow,
    by_value: dict[tuple[float, float], list[KappaRow]],
    stamps: dict[tuple[float, float], list[int]],
) -> KappaRow | None:
    key = (row.d_alpha1, row.d_beta1)
    ks, rows = stamps.get(key, []), by_value.get(key, [])
    if math.isfinite(row.kappa_age):
        want = row.stamp_ns - round(row.kappa_age * 1e9)
        i = bisect.bisect_left(ks, want - 1000)
        return rows[i] if i < len(ks) and ks[i] <= want + 1000 else None
    i = bisect.bisect_right(ks, row.stamp_ns) - 1
    return rows[i] if i >= 0 else None


def first_stamp(
    rows: Sequence[ControlRow], after_ns: int, valid: bool, until_ns: int | None = None
) -> int | None:
    """Stamp of the first control step at or after ``after_ns`` (before ``until_ns``) whose
    ``kappa_valid`` is ``valid``; None if there is none."""
    for r in rows:
        in_window = r.stamp_ns >= after_ns and (until_ns is None or r.stamp_ns < until_ns)
        if in_window and r.kappa_valid == valid:
            return r.stamp_ns
    return None


def seconds_between(start_ns: int | None, end_ns: int | None) -> float | None:
    """``end - start`` in seconds, None if either is missing."""
    if start_ns is None or end_ns is None:
        return None
    return (end_ns - start_ns) * 1e-9


def valid_fraction(rows: Sequence[ControlRow], from_ns: int, to_ns: int) -> float:
    """Share of the control steps in ``[from_ns, to_ns)`` that applied a correction (NaN: none)."""
    sel = [r.kappa_valid for r in rows if from_ns <= r.stamp_ns < to_ns]
    return sum(sel) / len(sel) if sel else math.nan


def last_before(times_ns: Sequence[int], before_ns: int) -> int | None:
    """The largest of ``times_ns`` (sorted) below ``before_ns``; None if none."""
    i = bisect.bisect_left(times_ns, before_ns) - 1
    return times_ns[i] if i >= 0 else None


def first_at_or_after(times_ns: Sequence[int], after_ns: int) -> int | None:
    """The smallest of ``times_ns`` (sorted) at or after ``after_ns``; None if none."""
    i = bisect.bisect_left(times_ns, after_ns)
    return times_ns[i] if i < len(times_ns) else None


def commands_during(cmd_rx_ns: Sequence[int], start_ns: int, end_ns: int) -> int:
    """Commands received in ``[start_ns, end_ns)`` (``cmd_rx_ns`` sorted)."""
    return bisect.bisect_left(cmd_rx_ns, end_ns) - bisect.bisect_left(cmd_rx_ns, start_ns)


def lost_count(sent_ids: Sequence[int], received_ids: Sequence[int]) -> int:
    """How many of the ids a sender reports having sent in the window never arrived."""
    return len(set(sent_ids) - set(received_ids))


def missing_sequence(ids: Sequence[int]) -> int:
    """Gaps in a run of consecutive integers (e.g. learner iterations) seen by a receiver."""
    if not ids:
        return 0
    s = sorted(set(ids))
    return (s[-1] - s[0] + 1) - len(s)


def max_abs(values: Sequence[float]) -> float:
    """max |v| (0 for none)."""
    return max((abs(v) for v in values), default=0.0)
