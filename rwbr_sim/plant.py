"""Roll dynamics of the RWBR (eq. 1), integrated with RK4.

    J phi'' + I2 theta'' - M g sin(phi) = d1
    I2 phi'' + I2 theta'' = tau + d2

Solved for the accelerations (subtracting the two rows gives eq. 3 with true parameters):

    phi''   = (M g sin(phi) - tau + d1 - d2) / (J - I2)
    theta'' = (tau + d2) / I2 - phi''

The torque command is held between control samples (zero-order hold) and integrated with a
fixed RK4 step of at most ``max_step`` (1 ms by default). Optional actuator limits model a DC
motor: the torque available in the direction that spins the wheel up falls linearly to zero at
``max_wheel_speed``; ``max_torque`` caps |tau|. Both are off (infinite) in the paper's study.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from rwbr_common.model import TRUE_PARAMS, RwbrParams
from rwbr_sim.disturbance import Disturbance
from rwbr_sim.elementwise import SCALAR, Num, Ops


@dataclass(frozen=True)
class PlantState:
    """Roll angle phi (rad), roll rate (rad/s), wheel angle theta (rad), wheel speed (rad/s)."""

    phi: float
    phi_dot: float
    theta: float = 0.0
    theta_dot: float = 0.0


@dataclass(frozen=True)
class ActuatorLimits:
    """Torque and wheel-speed limits; ``math.inf`` means off (the paper's study)."""

    max_torque: float = math.inf
    max_wheel_speed: float = math.inf

    def __post_init__(self) -> None:
        if not (self.max_torque > 0.0 and self.max_wheel_speed > 0.0):
            raise ValueError("actuator limits must be > 0 (use inf to switch a limit off)")

    @property
    def off(self) -> bool:
        """True if both limits are off: the motor delivers every command as is."""
        return math.isinf(self.max_torque) and math.isinf(self.max_wheel_speed)

    def apply(self, tau: Num, theta_dot: Num, ops: Ops = SCALAR) -> Num:
        """Torque the motor can deliver for command ``tau`` at wheel speed ``theta_dot``
        (floats with ``ops=SCALAR``, arrays with ``ops=ARRAY``)."""
        tau = ops.maximum(-self.max_torque, ops.minimum(self.max_torque, tau))
        if math.isinf(self.max_wheel_speed):
            return tau
        # Speed-dependent limit in the direction that spins the wheel up (back-EMF).
        headroom = ops.maximum(0.0, 1.0 - abs(theta_dot) / self.max_wheel_speed)
        cap = self.max_torque if math.isfinite(self.max_torque) else abs(tau)
        limited = ops.copysign(ops.minimum(abs(tau), cap * headroom), tau)
        return ops.where(tau * theta_dot > 0.0, limited, tau)


@dataclass
class StepResult:
    """What one held-command interval produced."""

    state: PlantState
    t: float
    tau_applied: float
    x_cost: float  # integral of X^T Q X over the interval with Q = diag(q1, q2), trapezoid rule
    fell: bool


class RwbrPlant:
    """The RWBR roll plant of eq. 1 with true parameters, disturbances and fall detection."""

    def __init__(
        self,
        params: RwbrParams = TRUE_PARAMS,
        disturbance: Disturbance | None = None,
        state: PlantState | None = None,
        limits: ActuatorLimits | None = None,
        max_step: float = 1e-3,
        fall_angle: float = math.pi / 3,
        q_diag: tuple[float, float] = (1.0, 1.0),
    ) -> None:
        if not (max_step > 0.0 and math.isfinite(max_step)):
            raise ValueError(f"max_step must be > 0, got {max_step!r}")
        if not (0.0 < fall_angle <= math.pi):
            raise ValueError(f"fall_angle must be in (0, pi], got {fall_angle!r}")
        self.params = params
        self.disturbance = disturbance if disturbance is not None else Disturbance(case=0)
        self.limits = limits if limits is not None else ActuatorLimits()
        self.max_step = max_step
        self.fall_angle = fall_angle
        self.q_diag = q_diag
        self.t = 0.0
        self._s = list(astuple_state(state if state is not None else PlantState(0.1, 0.0)))
        self.fell = False
        self.peak_tau = 0.0
        self.peak_wheel_speed = 0.0

    @property
    def state(self) -> PlantState:
        """Current state."""
        return PlantState(*self._s)

    def reset(self, state: PlantState, t: float = 0.0) -> None:
        """Put the plant back to ``state`` at time ``t`` and clear the fall flag and peaks."""
        self._s = list(astuple_state(state))
        self.t = t
        self.fell = False
        self.peak_tau = 0.0
        self.peak_wheel_speed = 0.0

    def step(self, tau_cmd: float, dt: float) -> StepResult:
        """Hold ``tau_cmd`` for ``dt`` seconds; RK4 steps of at most ``max_step``."""
        if not math.isfinite(tau_cmd):
            raise ValueError(f"torque command must be finite, got {tau_cmd!r}")
        if not dt > 0.0:
            raise ValueError(f"dt must be > 0, got {dt!r}")
        n, h = substeps(dt, self.max_step)
        t0 = self.t
        # Disturbances at every RK4 stage time (t, t + h/2, t + h), vectorised once per interval.
        ts = stage_times(t0, n, h)
        dist = self.disturbance
        d2_arr = dist.d2(ts)
        dd = (dist.d1(ts) - d2_arr).tolist()
        p = self.params
        coeffs = (p.M * p.g, p.J - p.I2, 1.0 / p.I2)
        s, tau, cost, peak_w, fell = rk4_hold(
            self._s,
            tau_cmd,
            dd,
            d2_arr.tolist(),
            n,
            h,
            coeffs,
            self.q_diag,
            self.fall_angle,
            self.limits,
            self.peak_wheel_speed,
            self.fell,
            SCALAR,
        )
        self._s = list(s)
        self.fell = fell
        self.t = t0 + dt
        self.peak_wheel_speed = peak_w
        self.peak_tau = max(self.peak_tau, abs(tau))
        return StepResult(self.state, self.t, tau, cost, self.fell)


def astuple_state(s: PlantState) -> tuple[float, float, float, float]:
    """The state as a plain tuple (phi, phi_dot, theta, theta_dot), validated finite."""
    vals = (float(s.phi), float(s.phi_dot), float(s.theta), float(s.theta_dot))
    if not all(math.isfinite(v) for v in vals):
        raise ValueError(f"plant state must be finite, got {vals}")
    return vals


def substeps(dt: float, max_step: float) -> tuple[int, float]:
    """Number and length of the RK4 steps that cover a held interval ``dt``."""
    n = max(1, math.ceil(dt / max_step - 1e-9))
    return n, dt / n


def stage_times(t0: float, n: int, h: float) -> np.ndarray:
    """The 2n + 1 RK4 stage times t0 + i h/2 of one held interval (where d1, d2 are sampled)."""
    return t0 + 0.5 * h * np.arange(2 * n + 1)


def rk4_hold(
    state: Sequence[Num],
    tau_cmd: Num,
    dd: Sequence[Num],
    d2: Sequence[Num],
    n: int,
    h: float,
    coeffs: tuple[Num, Num, Num],
    q_diag: tuple[float, float],
    fall_angle: float,
    limits: ActuatorLimits,
    peak_w: Num,
    fell: Any,
    ops: Ops,
) -> tuple[tuple[Num, Num, Num, Num], Num, Num, Num, Any]:
    """Eq. 1 under a torque command held for ``n`` RK4 steps of ``h`` (the zero-order hold).

    The one implementation of the plant's integration: :class:`RwbrPlant` calls it with floats
    and ``ops=SCALAR``, :class:`rwbr_sim.batch_plant.BatchPlant` with arrays (one entry per plant)
    and ``ops=ARRAY``. ``state`` is (phi, phi_dot, theta, theta_dot); ``dd[i]`` = d1 - d2 and
    ``d2[i]`` at the stage time t0 + i h/2, i = 0..2n; ``coeffs`` = (M g, J - I2, 1 / I2) of the
    true plant. Returns the new state, the last applied torque, the integral of X^T Q X over the
    interval (trapezoid on the RK4 steps), the running peak |theta_dot| and the fall flag (set
    once |phi| passes ``fall_angle`` at any step; the interval is still completed).
    """
    mg, jm, inv_i2 = coeffs
    q1, q2 = q_diag
    sin, maximum = ops.sin, ops.maximum
    phi, phid, th, thd = state
    cost = 0.0
    prev_c = q1 * phi * phi + q2 * phid * phid
    tau = tau_cmd
    limited = not limits.off
    for k in range(n):
        if limited:
            tau = limits.apply(tau_cmd, thd, ops)
        da, db, dc = dd[2 * k], dd[2 * k + 1], dd[2 * k + 2]
        ea, eb, ec = d2[2 * k], d2[2 * k + 1], d2[2 * k + 2]
        # stage 1
        a1 = (mg * sin(phi) - tau + da) / jm
        w1 = (tau + ea) * inv_i2 - a1
        # stage 2
        p2 = phi + 0.5 * h * phid
        v2 = phid + 0.5 * h * a1
        a2 = (mg * sin(p2) - tau + db) / jm
        w2 = (tau + eb) * inv_i2 - a2
        # stage 3
        p3 = phi + 0.5 * h * v2
        v3 = phid + 0.5 * h * a2
        a3 = (mg * sin(p3) - tau + db) / jm
        w3 = (tau + eb) * inv_i2 - a3
        # stage 4
        p4 = phi + h * v3
        v4 = phid + h * a3
        a4 = (mg * sin(p4) - tau + dc) / jm
        w4 = (tau + ec) * inv_i2 - a4
        phi = phi + h / 6.0 * (phid + 2.0 * v2 + 2.0 * v3 + v4)
        phid = phid + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        th = th + (
            h
            / 6.0
            * (thd + 2.0 * (thd + 0.5 * h * w1) + 2.0 * (thd + 0.5 * h * w2) + (thd + h * w3))
        )
        thd = thd + h / 6.0 * (w1 + 2.0 * w2 + 2.0 * w3 + w4)
        c = q1 * phi * phi + q2 * phid * phid
        cost = cost + 0.5 * h * (prev_c + c)
        prev_c = c
        peak_w = maximum(peak_w, abs(thd))
        fell = fell | (abs(phi) > fall_angle)
    return (phi, phid, th, thd), tau, cost, peak_w, fell
