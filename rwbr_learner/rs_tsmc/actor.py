"""The actor family of RS-TSMC: monotone schedules of the gain correction on the |s| envelope.

Rule: kappa = [k, k] with

    k = lo + (hi - lo) clip((e - e0) / (e1 - e0), 0, 1),   e = sqrt(EMA of s^2 over env_tau)

a correction that depends on how far the state is from the sliding surface of eq. 5. It stands
for the paper's actor u_adp = W_a^T varphi(X) (eq. 21) and its output kappa in K (eq. 9): theta =
(lo, hi, e0, e1) ranges over a grid with lo and hi on ``levels`` values across K and (e0, e1) on
``breakpoints``, so every output is in K by construction. The gains may rise as |s| grows (lo <
hi), stay (lo = hi) or, with ``falling``, fall (lo > hi). Tests:
``tests/core/test_learner_parts.py::test_actor_*``.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from rwbr_control.tsmc import KappaBounds


@dataclass(frozen=True)
class ActorConfig:
    """Settings of the schedule family."""

    env_tau: float = 0.2  # s: time constant of the |s| envelope the schedules read
    falling: bool = True  # schedules may also lower the gains as |s| grows (lo > hi)
    levels: int = 5  # values of lo and of hi across K
    #: (e0, e1) pairs, flattened: the envelope values between which a schedule moves lo -> hi
    breakpoints: tuple[float, ...] = (0.05, 0.3, 0.2, 0.8, 0.6, 1.6, 1.2, 2.5)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.env_tau) and self.env_tau > 0):
            raise ValueError(f"env_tau must be finite and > 0, got {self.env_tau!r}")
        if self.levels < 2:
            raise ValueError(f"levels must be >= 2, got {self.levels!r}")
        b = self.breakpoints
        if len(b) < 2 or len(b) % 2:
            raise ValueError(f"breakpoints must be pairs e0, e1 (an even count), got {b!r}")
        for e0, e1 in zip(b[::2], b[1::2], strict=True):
            if not (math.isfinite(e0) and math.isfinite(e1) and 0.0 <= e0 < e1):
                raise ValueError(f"breakpoints need 0 <= e0 < e1 in each pair, got {b!r}")


def schedule_kappa(
    env: NDArray[np.float64],
    lo: NDArray[np.float64],
    hi: NDArray[np.float64],
    e0: NDArray[np.float64],
    e1: NDArray[np.float64],
) -> NDArray[np.float64]:
    """k(e) = lo + (hi - lo) clip((e - e0) / (e1 - e0), 0, 1), on floats or arrays."""
    w = np.clip((env - e0) / (e1 - e0), 0.0, 1.0)
    return lo + (hi - lo) * w


@dataclass(frozen=True)
class ScheduleOutputs:
    """The schedules of many policies, one entry per policy: called with the envelope, the
    correction lo + rise min(max((e - e0) / width, 0), 1) (the replay's kernel reads the
    arrays)."""

    lo: NDArray[np.float64]
    rise: NDArray[np.float64]  # hi - lo
    e0: NDArray[np.float64]
    width: NDArray[np.float64]  # e1 - e0

    def __call__(self, env_sqrt: NDArray[np.float64]) -> NDArray[np.float64]:
        mx, mn = np.maximum, np.minimum
        return self.lo + self.rise * mn(mx((env_sqrt - self.e0) / self.width, 0.0), 1.0)


class ScheduleFamily:
    """The candidate policies theta = (lo, hi, e0, e1) and their output."""

    #: the policy before the first iteration: kappa = 0, plain TSMC
    INITIAL: tuple[float, float, float, float] = (0.0, 0.0, 0.6, 1.6)

    def __init__(self, cfg: ActorConfig, bounds: KappaBounds) -> None:
        self.cfg = cfg
        self.bounds = bounds
        kmin, kmax = max(bounds.k_min), min(bounds.k_max)
        levels = np.linspace(kmin, kmax, cfg.levels)
        pairs = list(zip(cfg.breakpoints[::2], cfg.breakpoints[1::2], strict=True))
        rows = [
            (lo, hi, e0, e1)
            for lo in levels
            for hi in levels
            if cfg.falling or hi >= lo
            for (e0, e1) in pairs
        ]
        #: one candidate per row
        self.grid = np.array(rows, dtype=float)
        #: the last :meth:`distinct` answer, by the bits of the rows it was asked for
        self._distinct: tuple[tuple[object, ...], np.ndarray, np.ndarray] | None = None

    def initial(self) -> np.ndarray:
        """The policy before any iteration (plain TSMC)."""
        return np.array(self.INITIAL, dtype=float)

    def kappa(self, env_sqrt: float | np.ndarray, theta: np.ndarray) -> np.ndarray:
        """The correction of each policy (rows of ``theta``, or one theta) at envelope
        ``env_sqrt`` (the square root of the EMA of s^2)."""
        th = np.atleast_2d(theta)
        out = schedule_kappa(np.asarray(env_sqrt), th[:, 0], th[:, 1], th[:, 2], th[:, 3])
        return out if theta.ndim == 2 else out[0]

    def outputs(self, theta: NDArray[np.float64]) -> ScheduleOutputs:
        """The correction of every policy (rows of ``theta``) as a function of the envelope
        (one entry per row): what the critic's replay applies, columns bound once."""
        lo, hi, e0, e1 = (np.array(theta[:, i]) for i in range(4))
        return ScheduleOutputs(lo, hi - lo, e0, e1 - e0)  # schedule_kappa's, computed once

    def distinct(self, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The rows of ``theta`` that give different outputs, and for each row of ``theta`` the
        index of its distinct row (a constant, lo = hi, is the same whatever its breakpoints):
        the critic replays each distinct policy once. The last answer is kept (read-only):
        the critic asks again for the same rows at every build until the policy changes."""
        memo = self._distinct
        if memo is not None and memo[0] == (theta.shape, theta.dtype.str, theta.tobytes()):
            return memo[1], memo[2]
        key = np.where((theta[:, 0] == theta[:, 1])[:, None], theta * [1, 1, 0, 0], theta)
        _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
        order = np.argsort(first)  # the distinct rows in their first order
        rank = np.empty_like(order)
        rank[order] = np.arange(len(order))
        unique, index = theta[first[order]], rank[inverse.reshape(-1)]
        for a in (unique, index):
            a.flags.writeable = False
        self._distinct = ((theta.shape, theta.dtype.str, theta.tobytes()), unique, index)
        return unique, index

    def contains(self, theta: np.ndarray) -> bool:
        """True if every output of ``theta`` lies in K (lo and hi inside the bounds)."""
        b = self.bounds
        return bool(
            theta.shape == (4,)
            and np.all(np.isfinite(theta))
            and b.contains((theta[0], theta[0]))
            and b.contains((theta[1], theta[1]))
        )

    def alpha(self, dt: float) -> float:
        """Weight of one learner period in the envelope's EMA."""
        return min(1.0, dt / self.cfg.env_tau)


class Envelope:
    """The live |s| envelope: the EMA of s^2 updated once per learner tick, with its recent
    history (the replay starts each candidate from the envelope at its window's start)."""

    def __init__(self, alpha: float, window: float) -> None:
        self.alpha = alpha
        self.window = window  # s: history is kept for the replay's window and 1 s more
        self.value = 0.0
        self.history: deque[tuple[float, float]] = deque()

    def update(self, s: float, t_sample: float, t: float) -> None:
        """One tick at time ``t`` with the latest sample's s (taken at ``t_sample``)."""
        a = self.alpha
        self.value = (1.0 - a) * self.value + a * s * s
        self.history.append((t_sample, self.value))
        while self.history and self.history[0][0] < t - self.window - 1.0:
            self.history.popleft()

    def at(self, t0: float) -> float:
        """The envelope as it was at time ``t0`` (0 before the first tick)."""
        best = 0.0
        for tt, e in self.history:
            if tt > t0:
                break
            best = e
        return best

    def sqrt(self) -> float:
        """sqrt of the envelope: what the schedules read."""
        return math.sqrt(self.value)
