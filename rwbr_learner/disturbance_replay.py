"""Data-driven policy evaluation by replay of the recorded lumped disturbance (our RS-TSMC critic).

Eq. 4 writes the feedback-transformed plant as x1' = x2, x2' = u + d*, with d* lumping every
uncertainty and disturbance. From the controller's sampled telemetry alone (x2 and the applied u,
held over each control period) the learner reconstructs the sequence

    d*_k = (x2_{k+1} - x2_k) / dt - u_k                                   (eq. 4, solved for d*)

and evaluates V_c of eq. 11 for any candidate gain-correction policy by integrating eq. 4 driven
by that recorded d* sequence, with the TSMC of eq. 5 in the loop and the learner's own hold and
one-period delay. It never uses the plant model or its parameters: only eq. 4's structure (the
nominal input gain 1 that the feedback transformation is designed to give) and data. Treated as
exogenous, d* ignores its dependence on the policy (input-gain and gravity mismatch); ``model``
adds a hypothesis (beta, gamma) per column: d* + beta (u - u_rec) + gamma (sin x1 - sin x1_rec),
exact for a plant whose d* is beta u + gamma sin(x1) + an exogenous rest (the recorded policy is
replayed exactly whatever the hypothesis).

Everything is vectorised over candidates: one call evaluates all of them on the same data, which
makes the comparison of policies nearly free of disturbance noise (common random numbers).
"""

from __future__ import annotations

import numpy as np

from rwbr_control.tsmc import TsmcGains


def odd_pow_v(x: np.ndarray, q: int, p: int) -> np.ndarray:
    """Vectorised real odd root power sign(x) |x|^(q/p)."""
    return np.sign(x) * np.abs(x) ** (q / p)


def schedule_kappa(
    env: np.ndarray, lo: np.ndarray, hi: np.ndarray, e0: np.ndarray, e1: np.ndarray
) -> np.ndarray:
    """kappa(e) = lo + (hi - lo) clip((e - e0) / (e1 - e0), 0, 1): the actor's family."""
    w = np.clip((env - e0) / (e1 - e0), 0.0, 1.0)
    return lo + (hi - lo) * w


class ReplayRun:
    """A replay of ``d_star`` for every candidate (rows of ``theta`` = [lo, hi, e0, e1]) that can
    be advanced in pieces (:meth:`advance`), so a real-time learner can spread it over ticks.
    ``floor`` replays the learner's safety floor on kappa as a function of |x1| (its |x1|
    points moved out by ``floor_shift[k]`` at step k, if given).

    The kappa of a candidate is recomputed every ``every`` control periods (the learner's rate)
    from the replayed |s| envelope and applied from the next period on, as in the real loop. A
    candidate whose replayed |x1| passes ``fall_angle`` costs infinity.
    """

    def __init__(
        self,
        x1_0: float,
        x2_0: float,
        d_star: np.ndarray,
        dt: float,
        every: int,
        gains: TsmcGains,
        theta: np.ndarray,
        env_alpha: float,
        env_0: float,
        q_diag: tuple[float, float],
        r: float,
        fall_angle: float,
        floor: tuple[tuple[float, ...], tuple[float, ...]] | None = None,
        model: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None,
        hold: tuple[float, np.ndarray] | None = None,
        floor_shift: np.ndarray | None = None,
    ) -> None:
        #: the gravity drift within a held period (coefficient, recorded cos(x1) x2 per step):
        #: the replay adds coefficient (cos(x1) x2 - recorded) to the recorded d*
        self.hold = None if hold is None else (float(hold[0]), list(hold[1]))
        c = theta.shape[0]
        #: model hypotheses (beta, gamma per column; u and sin x1 recorded per step): the replay
        #: adds beta (u - u_rec) + gamma (sin x1 - sin x1_rec) to the recorded d*
        self.model = None
        if model is not None:
            beta, gamma, u_rec, s_rec = model
            self.model = (
                np.asarray(beta, float),
                np.asarray(gamma, float),
                list(u_rec),
                list(s_rec),
            )
        #: the learner's safety floor on kappa, piecewise linear in |x1| through the points
        #: (|x1| values, kappa values), replayed as applied
        self.floor = floor
        #: per step, how far out the floor's |x1| points were moved then (a push, see
        #: RsTsmcLearner._pushed); None: not moved
        self.floor_shift = None if floor_shift is None else list(floor_shift)
        self.theta = theta
        self.d = d_star.tolist()
        self.dt, self.every, self.gains = dt, every, gains
        self.env_alpha, self.q_diag, self.r, self.fall_angle = env_alpha, q_diag, r, fall_angle
        self.x1 = np.full(c, float(x1_0))
        self.x2 = np.full(c, float(x2_0))
        self.env = np.full(c, float(env_0))
        self.kap = np.zeros(c)
        self.cost = np.zeros(c)
        self.peak = np.zeros(c)
        self.pending: np.ndarray | None = None
        self.k = 0

    @property
    def done(self) -> bool:
        """True once every sample of ``d_star`` has been replayed."""
        return self.k >= len(self.d)

    def costs(self) -> np.ndarray:
        """V_c of every candidate (infinity for one that fell); call when :attr:`done`."""
        out = self.cost.copy()
        out[self.peak > self.fall_angle] = np.inf
        return out

    def advance(self, steps: int) -> None:
        """Replay the next ``steps`` control periods."""
        lo, hi, e0, e1 = (self.theta[:, i] for i in range(4))
        g = self.gains
        r0, r1 = g.q0 / g.p0, g.q1 / g.p1
        a0, b0, a1, b1 = g.alpha0, g.beta0, g.alpha1, g.beta1
        floor, dt, every, ea, r = g.x1_floor, self.dt, self.every, self.env_alpha, self.r
        q1w, q2w = self.q_diag
        x1, x2, env, kap, cost, peak = self.x1, self.x2, self.env, self.kap, self.cost, self.peak
        pending = self.pending
        abs_, maximum, copysign, sqrt, sin = np.abs, np.maximum, np.copysign, np.sqrt, np.sin
        model, hold, cos = self.model, self.hold, np.cos
        d = self.d
        end = min(len(self.d), self.k + steps)
        for k in range(self.k, end):
            if pending is not None:
                kap = pending
                pending = None
            ax1 = abs_(x1)
            s = x2 + a0 * x1 + b0 * copysign(ax1**r0, x1)
            dpow = r0 * maximum(ax1, floor) ** (r0 - 1.0) * x2
            z2 = copysign(abs_(s) ** r1, s)
            u = -(a0 * x2 + b0 * dpow) - (a1 + kap) * s - (b1 + kap) * z2
            if k % every == 0:
                env = (1.0 - ea) * env + ea * s * s
                pending = schedule_kappa(sqrt(env), lo, hi, e0, e1)
                if self.floor is not None:
                    shift = 0.0 if self.floor_shift is None else self.floor_shift[k]
                    pending = maximum(pending, np.interp(ax1 - shift, *self.floor))
            if model is None:
                x2n = x2 + dt * (u + d[k])
            else:
                beta, gamma, u_rec, s_rec = model
                x2n = x2 + dt * (u + d[k] + beta * (u - u_rec[k]) + gamma * (sin(x1) - s_rec[k]))
            if hold is not None:
                x2n = x2n + dt * hold[0] * (cos(x1) * x2 - hold[1][k])
            cost = cost + (q1w * x1 * x1 + q2w * x2 * x2 + r * u * u) * dt
            x1 = x1 + 0.5 * dt * (x2 + x2n)
            x2 = x2n
            peak = maximum(peak, ax1)
        self.x1, self.x2, self.env, self.kap, self.cost, self.peak = x1, x2, env, kap, cost, peak
        self.pending = pending
        self.k = end


def replay_cost(*args: object) -> np.ndarray:
    """V_c of each candidate replayed on ``d_star`` in one go (arguments of :class:`ReplayRun`)."""
    run = ReplayRun(*args)  # type: ignore[arg-type]
    run.advance(len(run.d))
    return run.costs()
