"""The gain correction in force at a control instant: eq. 9's kappa with its validity horizon.

One rule for the batch episode and the controller node (and the board firmware mirrors it):

- a correction is *offered* with the stamp of the sample it was computed from, kappa and a
  validity horizon z; it is refused (and the reason returned) if it is non-finite, has z <= 0,
  lies outside K, or is older than the correction held;
- at a control instant stamped ``t``, the held correction applies while ``|t - stamp| <= z``;
  otherwise (none yet, expired, or K changed so that it no longer contains it) plain TSMC runs:
  kappa = 0, not valid. A stale correction is never applied.

Times are integer nanoseconds, so the batch episode and the node decide identically.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from rwbr_control.tsmc import KappaBounds

PLAIN_TSMC: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class Correction:
    """kappa = [d_alpha1, d_beta1] computed at ``stamp_ns``, valid for ``horizon_s`` seconds."""

    stamp_ns: int
    kappa: tuple[float, float]
    horizon_s: float

    def expired(self, now_ns: int) -> bool:
        """True once ``now_ns`` is more than the horizon away from the stamp (either side)."""
        return abs(now_ns - self.stamp_ns) > round(self.horizon_s * 1e9)


class KappaHold:
    """Holds the latest accepted correction and says what applies at each control instant."""

    def __init__(self, bounds: KappaBounds) -> None:
        self.bounds = bounds
        self.current: Correction | None = None
        self._expiry_reported = False

    def offer(self, stamp_ns: int, kappa: tuple[float, float], horizon_s: float) -> str | None:
        """Take a new correction; returns None if accepted, else the reason it was refused
        (``non_finite``, ``malformed``, ``out_of_range``, ``out_of_order``)."""
        if not all(math.isfinite(v) for v in (*kappa, horizon_s)):
            return "non_finite"
        if horizon_s <= 0.0:
            return "malformed"
        if not self.bounds.contains(kappa):
            return "out_of_range"
        if self.current is not None and stamp_ns < self.current.stamp_ns:
            return "out_of_order"
        self.current = Correction(int(stamp_ns), (float(kappa[0]), float(kappa[1])), horizon_s)
        self._expiry_reported = False
        return None

    def at(self, stamp_ns: int) -> tuple[tuple[float, float], bool, str | None]:
        """(kappa, valid, event) for a control instant stamped ``stamp_ns``.

        ``event`` is ``expired`` the first time the held correction is found expired and
        ``out_of_range`` when K no longer contains it (it is then dropped); otherwise None.
        """
        c = self.current
        if c is None:
            return PLAIN_TSMC, False, None
        if c.expired(stamp_ns):
            event = None if self._expiry_reported else "expired"
            self._expiry_reported = True
            return PLAIN_TSMC, False, event
        if not self.bounds.contains(c.kappa):  # K changed since it arrived
            self.current = None
            return PLAIN_TSMC, False, "out_of_range"
        return c.kappa, True, None

    def clear(self) -> None:
        """Forget the held correction (plain TSMC until a new one arrives)."""
        self.current = None
