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
from dataclasses import dataclass

import numpy as np

from rwbr_common.model import TRUE_PARAMS, RwbrParams
from rwbr_sim.disturbance import Disturbance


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

    def apply(self, tau: float, theta_dot: float) -> float:
        """Torque the motor can deliver for command ``tau`` at wheel speed ``theta_dot``."""
        tau = max(-self.max_torque, min(self.max_torque, tau))
        if math.isinf(self.max_wheel_speed):
            return tau
        # Speed-dependent limit in the direction that spins the wheel up (back-EMF).
        headroom = max(0.0, 1.0 - abs(theta_dot) / self.max_wheel_speed)
        if tau * theta_dot > 0.0:
            cap = self.max_torque if math.isfinite(self.max_torque) else abs(tau)
            tau = math.copysign(min(abs(tau), cap * headroom), tau)
        return tau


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
        n = max(1, math.ceil(dt / self.max_step - 1e-9))
        h = dt / n
        t0 = self.t
        # Disturbances at every RK4 stage time (t, t + h/2, t + h), vectorised once per interval.
        ts = t0 + 0.5 * h * np.arange(2 * n + 1)
        dist = self.disturbance
        d2_arr = dist.d2(ts)
        dd = (dist.d1(ts) - d2_arr).tolist()
        d2s = d2_arr.tolist()
        p = self.params
        jm = p.J - p.I2
        mg = p.M * p.g
        inv_i2 = 1.0 / p.I2
        q1, q2 = self.q_diag
        phi, phid, th, thd = self._s
        sin = math.sin
        cost = 0.0
        prev_c = q1 * phi * phi + q2 * phid * phid
        tau = tau_cmd
        peak_w = self.peak_wheel_speed
        for k in range(n):
            tau = self.limits.apply(tau_cmd, thd)
            da, db, dc = dd[2 * k], dd[2 * k + 1], dd[2 * k + 2]
            ea, eb, ec = d2s[2 * k], d2s[2 * k + 1], d2s[2 * k + 2]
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
            phi += h / 6.0 * (phid + 2.0 * v2 + 2.0 * v3 + v4)
            phid += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
            th += (
                h
                / 6.0
                * (thd + 2.0 * (thd + 0.5 * h * w1) + 2.0 * (thd + 0.5 * h * w2) + (thd + h * w3))
            )
            thd += h / 6.0 * (w1 + 2.0 * w2 + 2.0 * w3 + w4)
            c = q1 * phi * phi + q2 * phid * phid
            cost += 0.5 * h * (prev_c + c)
            prev_c = c
            if abs(thd) > peak_w:
                peak_w = abs(thd)
            if abs(phi) > self.fall_angle:
                self.fell = True
        self._s = [phi, phid, th, thd]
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
